/*
 * linear/mat_file: .mat files written through matio read back bit for bit (sparse with an
 * explicitly stored pattern, dense real and complex, names, structs, empty matrices, the
 * model.mat layout), and every failure is reported with the path and leaves no file behind
 * (bad names and patterns, a missing or unwritable directory, a full disk simulated with
 * RLIMIT_FSIZE, a damaged file on reading).
 *
 * Usage: test_mat_file <scratch directory>
 */
#include <dirent.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <matio.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "mat_file.h"
#include "rotyre/rotyre.h"

static char dir[4096];

static const char *in_dir(const char *name)
{
    static char buf[2][4200];
    static int k = 0;
    k ^= 1;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Number of leftover temporary files (".partial-") in the scratch directory. */
static int partial_files(void)
{
    DIR *d = opendir(dir);
    int n = 0;
    if (!d) return -1;
    for (struct dirent *de; (de = readdir(d));)
        if (strstr(de->d_name, ".partial-")) ++n;
    closedir(d);
    return n;
}

static uint64_t lcg(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return *s >> 11;
}

/* A sparse matrix with about per_col entries per column, stored zeros and special values. */
typedef struct csc {
    int nrows, ncols;
    int64_t *colptr, *rowidx;
    double *val;
} csc;

static csc make_csc(int nrows, int ncols, int per_col, uint64_t seed)
{
    csc m = {nrows, ncols, calloc((size_t)ncols + 1, sizeof(int64_t)), NULL, NULL};
    size_t cap = (size_t)ncols * (size_t)(per_col + 2) + 1;
    m.rowidx = malloc(cap * sizeof *m.rowidx);
    m.val = malloc(cap * sizeof *m.val);
    unsigned char *used = calloc((size_t)nrows + 1, 1);
    const double special[] = {0.0, -0.0, DBL_MIN / 8, -DBL_MAX, INFINITY, -INFINITY, NAN, 1.0 / 3.0};
    int64_t k = 0;
    for (int j = 0; j < ncols; ++j) {
        int want = per_col - 2 + (int)(lcg(&seed) % 5); /* per_col +- 2 */
        if (want > nrows) want = nrows;
        memset(used, 0, (size_t)nrows);
        if (j < nrows && want > 0) used[j] = 1, --want; /* the diagonal, like a Jacobian */
        while (want > 0) {
            int i = (int)(lcg(&seed) % (uint64_t)nrows);
            if (!used[i]) used[i] = 1, --want;
        }
        for (int i = 0; i < nrows; ++i)
            if (used[i]) {
                m.rowidx[k] = i;
                uint64_t r = lcg(&seed);
                if (r % 13 == 0)
                    m.val[k] = special[r / 13 % 8];
                else {
                    uint64_t bits = (lcg(&seed) << 11) ^ lcg(&seed); /* any finite double */
                    double v;
                    memcpy(&v, &bits, sizeof v);
                    m.val[k] = isfinite(v) ? v : (double)r;
                }
                ++k;
            }
        m.colptr[j + 1] = k;
    }
    free(used);
    return m;
}

static void free_csc(csc *m)
{
    free(m->colptr);
    free(m->rowidx);
    free(m->val);
}

static int same_csc(const csc *a, const rt_mat_csc *b)
{
    if (a->nrows != b->nrows || a->ncols != b->ncols) return 0;
    int64_t nnz = a->colptr[a->ncols];
    return !memcmp(a->colptr, b->colptr, ((size_t)a->ncols + 1) * sizeof(int64_t)) &&
           !memcmp(a->rowidx, b->rowidx, (size_t)nnz * sizeof(int64_t)) &&
           !memcmp(a->val, b->val, (size_t)nnz * sizeof(double));
}

static int has(const rt_err *e, const char *s)
{
    return strstr(e->msg, s) != NULL;
}

/* ---------------------------------------------------------------- round trip */

static void test_round_trip(void)
{
    const char *path = in_dir("round_trip.mat");
    rt_err e = {{0}};
    csc big = make_csc(2000, 2000, 10, 1), wide = make_csc(6, 2000, 3, 2), tall = make_csc(2000, 6, 40, 3);
    int64_t zcol[6] = {0, 0, 0, 0, 0, 0};
    double dense[7 * 3];
    for (int i = 0; i < 21; ++i) dense[i] = sin(1.0 + i) * pow(10.0, i - 10);
    dense[4] = -0.0;
    dense[5] = NAN;
    double complex cz[4 * 5];
    for (int i = 0; i < 20; ++i) cz[i] = CMPLX(cos(0.3 * i), -sin(0.7 * i) / 3.0);
    const char *names[] = {"Fx [N]", "", "patch z(1,1) [m]", "a_very_long_name_with_spaces and ~!@#$%^&*()"};
    const char *fields[] = {"speed_mps", "load_N", "Omega0_rad_s", "x"};
    const double fvals[] = {20.0, 4000.0, 65.4321, -0.0};

    rt_mat_file *f = NULL;
    CHECK(rt_mat_open(&f, path, &e) == ROTYRE_OK);
    CHECK_MSG(!exists(path), "the file must not appear before rt_mat_close");
    CHECK(partial_files() == 1);
    CHECK(rt_mat_sparse(f, "A", big.nrows, big.ncols, big.colptr, big.rowidx, big.val, &e) == ROTYRE_OK);
    CHECK(rt_mat_sparse(f, "C", wide.nrows, wide.ncols, wide.colptr, wide.rowidx, wide.val, &e) == ROTYRE_OK);
    CHECK(rt_mat_sparse(f, "B", tall.nrows, tall.ncols, tall.colptr, tall.rowidx, tall.val, &e) == ROTYRE_OK);
    CHECK(rt_mat_sparse(f, "E0x5", 0, 5, zcol, NULL, NULL, &e) == ROTYRE_OK);
    CHECK(rt_mat_sparse(f, "E5x0", 5, 0, zcol, NULL, NULL, &e) == ROTYRE_OK);
    CHECK(rt_mat_sparse(f, "Z3x3", 3, 3, zcol, NULL, NULL, &e) == ROTYRE_OK);
    CHECK(rt_mat_sparse(f, "E0x0", 0, 0, zcol, NULL, NULL, &e) == ROTYRE_OK);
    CHECK(rt_mat_dense(f, "M", 7, 3, dense, &e) == ROTYRE_OK);
    CHECK(rt_mat_dense(f, "M0x4", 0, 4, NULL, &e) == ROTYRE_OK);
    CHECK(rt_mat_dense_complex(f, "G", 4, 5, cz, &e) == ROTYRE_OK);
    CHECK(rt_mat_dense_complex(f, "G0", 3, 0, NULL, &e) == ROTYRE_OK);
    CHECK(rt_mat_strings(f, "names", 4, names, &e) == ROTYRE_OK);
    CHECK(rt_mat_strings(f, "no_names", 0, NULL, &e) == ROTYRE_OK);
    CHECK(rt_mat_string(f, "title", "rotyre test", &e) == ROTYRE_OK);
    CHECK(rt_mat_string(f, "empty_title", "", &e) == ROTYRE_OK);
    CHECK(rt_mat_struct_scalars(f, "operating_point", 4, fields, fvals, &e) == ROTYRE_OK);
    CHECK(rt_mat_struct_scalars(f, "nothing", 0, NULL, NULL, &e) == ROTYRE_OK);
    CHECK_MSG(rt_mat_close(f, &e) == ROTYRE_OK, "%s", e.msg);
    CHECK(exists(path));
    CHECK(partial_files() == 0);

    rt_mat_reader *r = NULL;
    CHECK_MSG(rt_mat_reader_open(&r, path, &e) == ROTYRE_OK, "%s", e.msg);
    if (!r) return;
    rt_mat_csc m = {0};
    CHECK(rt_mat_read_sparse(r, "A", &m, &e) == ROTYRE_OK);
    CHECK_MSG(same_csc(&big, &m), "2000 x 2000 sparse differs after the round trip");
    printf("A: 2000 x 2000, %lld stored entries (incl. stored zeros, +-0, inf, NaN, subnormal)\n",
           (long long)big.colptr[2000]);
    rt_mat_csc_free(&m);
    CHECK(rt_mat_read_sparse(r, "C", &m, &e) == ROTYRE_OK);
    CHECK_MSG(same_csc(&wide, &m), "6 x 2000 sparse differs");
    rt_mat_csc_free(&m);
    CHECK(rt_mat_read_sparse(r, "B", &m, &e) == ROTYRE_OK);
    CHECK_MSG(same_csc(&tall, &m), "2000 x 6 sparse differs");
    rt_mat_csc_free(&m);
    const struct {
        const char *name;
        int nr, nc;
    } empties[] = {{"E0x5", 0, 5}, {"E5x0", 5, 0}, {"Z3x3", 3, 3}, {"E0x0", 0, 0}};
    for (int t = 0; t < 4; ++t) {
        CHECK(rt_mat_read_sparse(r, empties[t].name, &m, &e) == ROTYRE_OK);
        CHECK(m.nrows == empties[t].nr && m.ncols == empties[t].nc);
        for (int j = 0; m.colptr && j <= m.ncols; ++j) CHECK(m.colptr[j] == 0);
        rt_mat_csc_free(&m);
    }

    int nr = -1, nc = -1;
    double *d = NULL;
    CHECK(rt_mat_read_dense(r, "M", &nr, &nc, &d, &e) == ROTYRE_OK);
    CHECK(nr == 7 && nc == 3 && d && !memcmp(d, dense, sizeof dense));
    free(d);
    d = NULL;
    CHECK(rt_mat_read_dense(r, "M0x4", &nr, &nc, &d, &e) == ROTYRE_OK);
    CHECK(nr == 0 && nc == 4 && d);
    free(d);
    double complex *z = NULL;
    CHECK(rt_mat_read_dense_complex(r, "G", &nr, &nc, &z, &e) == ROTYRE_OK);
    CHECK(nr == 4 && nc == 5 && z && !memcmp(z, cz, sizeof cz));
    free(z);
    z = NULL;
    CHECK(rt_mat_read_dense_complex(r, "G0", &nr, &nc, &z, &e) == ROTYRE_OK);
    CHECK(nr == 3 && nc == 0);
    free(z);
    z = NULL;
    CHECK(rt_mat_read_dense_complex(r, "M", &nr, &nc, &z, &e) == ROTYRE_OK); /* real as complex */
    for (int i = 0; z && i < 21; ++i)
        CHECK(!memcmp(&dense[i], &(double){creal(z[i])}, sizeof(double)) && cimag(z[i]) == 0.0);
    free(z);
    d = NULL;
    CHECK(rt_mat_read_dense(r, "G", &nr, &nc, &d, &e) == ROTYRE_E_INPUT && has(&e, "complex"));
    CHECK(d == NULL);

    int n = -1;
    char **s = NULL;
    CHECK(rt_mat_read_strings(r, "names", &n, &s, &e) == ROTYRE_OK);
    CHECK(n == 4);
    for (int i = 0; s && i < 4 && i < n; ++i) CHECK_MSG(!strcmp(s[i], names[i]), "'%s' vs '%s'", s[i], names[i]);
    rt_mat_strings_free(n, s);
    CHECK(rt_mat_read_strings(r, "no_names", &n, &s, &e) == ROTYRE_OK && n == 0);
    rt_mat_strings_free(n, s);
    char *t = NULL;
    CHECK(rt_mat_read_string(r, "title", &t, &e) == ROTYRE_OK && t && !strcmp(t, "rotyre test"));
    free(t);
    CHECK(rt_mat_read_string(r, "empty_title", &t, &e) == ROTYRE_OK && t && !strcmp(t, ""));
    free(t);

    double *vals = NULL;
    CHECK(rt_mat_read_struct_scalars(r, "operating_point", &n, &s, &vals, &e) == ROTYRE_OK);
    CHECK(n == 4);
    for (int i = 0; s && vals && i < 4 && i < n; ++i)
        CHECK(!strcmp(s[i], fields[i]) && !memcmp(&vals[i], &fvals[i], sizeof(double)));
    rt_mat_strings_free(n, s);
    free(vals);
    CHECK(rt_mat_read_struct_scalars(r, "nothing", &n, &s, &vals, &e) == ROTYRE_OK && n == 0);
    rt_mat_strings_free(n, s);
    free(vals);
    double v = 0;
    CHECK(rt_mat_read_struct_field(r, "operating_point", "Omega0_rad_s", &v, &e) == ROTYRE_OK && v == 65.4321);
    CHECK(rt_mat_read_struct_field(r, "operating_point", "toe_rad", &v, &e) == ROTYRE_E_INPUT &&
          has(&e, "no field 'toe_rad'"));

    /* reading errors: absent variable, wrong classes */
    CHECK(rt_mat_has(r, "A") == 1 && rt_mat_has(r, "nope") == 0);
    CHECK(rt_mat_read_sparse(r, "nope", &m, &e) == ROTYRE_E_INPUT && has(&e, "no variable 'nope'") && has(&e, path));
    CHECK(rt_mat_read_sparse(r, "M", &m, &e) == ROTYRE_E_INPUT && has(&e, "'M' is a double matrix"));
    CHECK(m.colptr == NULL);
    CHECK(rt_mat_read_dense(r, "A", &nr, &nc, &d, &e) == ROTYRE_E_INPUT && has(&e, "sparse"));
    CHECK(rt_mat_read_strings(r, "operating_point", &n, &s, &e) == ROTYRE_E_INPUT && has(&e, "struct"));
    CHECK(rt_mat_read_string(r, "names", &t, &e) == ROTYRE_E_INPUT && has(&e, "cell"));
    CHECK(rt_mat_read_struct_field(r, "M", "x", &v, &e) == ROTYRE_E_INPUT);
    rt_mat_reader_close(r);

    /* matio's own view: an empty sparse matrix carries nzmax 1 (MATLAB will not load nzmax 0) */
    mat_t *mt = Mat_Open(path, MAT_ACC_RDONLY);
    CHECK(mt && Mat_GetVersion(mt) == MAT_FT_MAT5);
    matvar_t *mv = mt ? Mat_VarRead(mt, "Z3x3") : NULL;
    CHECK(mv && mv->class_type == MAT_C_SPARSE && ((mat_sparse_t *)mv->data)->nzmax == 1);
    Mat_VarFree(mv);
    mv = mt ? Mat_VarRead(mt, "A") : NULL;
    CHECK(mv && mv->compression == MAT_COMPRESSION_ZLIB);
    Mat_VarFree(mv);
    if (mt) Mat_Close(mt);
    struct stat st;
    CHECK(stat(path, &st) == 0);
    printf("round_trip.mat: %lld bytes\n", (long long)st.st_size);
    free_csc(&big);
    free_csc(&wide);
    free_csc(&tall);
}

/* ---------------------------------------------------------------- argument errors */

/* One bad call on a fresh file: the call and rt_mat_close fail with `want` in the message. */
#define EXPECT_BAD(call, want_status, want_text)                                                                       \
    do {                                                                                                               \
        rt_mat_file *f_ = NULL;                                                                                        \
        rt_err e_ = {{0}}, ec_ = {{0}};                                                                                \
        const char *p_ = in_dir("bad.mat");                                                                            \
        CHECK(rt_mat_open(&f_, p_, &e_) == ROTYRE_OK);                                                                 \
        rt_mat_file *f = f_;                                                                                           \
        rt_err *e = &e_;                                                                                               \
        int st_ = (call);                                                                                              \
        CHECK_MSG(st_ == (want_status), "%s -> %d (%s)", #call, st_, e_.msg);                                          \
        CHECK_MSG(has(&e_, want_text) && has(&e_, p_), "%s: message '%s' lacks '%s'", #call, e_.msg, want_text);       \
        CHECK(rt_mat_dense(f, "later", 1, 1, &(double){1.0}, &ec_) == ROTYRE_E_STATE);                                 \
        CHECK(rt_mat_close(f_, &ec_) == (want_status) && has(&ec_, want_text));                                        \
        CHECK(!exists(p_) && partial_files() == 0);                                                                    \
    } while (0)

static void test_bad_arguments(void)
{
    int64_t cp[4] = {0, 2, 3, 5}, ri[5] = {2, 0, 1, 0, 2};
    double vv[5] = {1, 2, 3, 4, 5};
    char long_name[80];
    memset(long_name, 'a', 64);
    long_name[64] = '\0';

    EXPECT_BAD(rt_mat_dense(f, "1abc", 1, 1, vv, e), ROTYRE_E_ARG, "'1abc' is not a valid MATLAB name");
    EXPECT_BAD(rt_mat_dense(f, "a b", 1, 1, vv, e), ROTYRE_E_ARG, "'a b' is not a valid MATLAB name");
    EXPECT_BAD(rt_mat_dense(f, "_x", 1, 1, vv, e), ROTYRE_E_ARG, "start with a letter");
    EXPECT_BAD(rt_mat_dense(f, "end", 1, 1, vv, e), ROTYRE_E_ARG, "keyword");
    EXPECT_BAD(rt_mat_dense(f, long_name, 1, 1, vv, e), ROTYRE_E_ARG, "63 characters");
    EXPECT_BAD(rt_mat_dense(f, "", 1, 1, vv, e), ROTYRE_E_ARG, "empty name");
    EXPECT_BAD(rt_mat_dense(f, NULL, 1, 1, vv, e), ROTYRE_E_ARG, "NULL");
    EXPECT_BAD(rt_mat_dense(f, "x\xc3\xa9", 1, 1, vv, e), ROTYRE_E_ARG, "not a valid MATLAB name");
    EXPECT_BAD((rt_mat_dense(f, "x", 1, 1, vv, e), rt_mat_dense(f, "x", 1, 1, vv, e)), ROTYRE_E_ARG,
               "'x' written twice");
    EXPECT_BAD(rt_mat_dense(f, "x", -1, 1, vv, e), ROTYRE_E_ARG, "negative size");
    EXPECT_BAD(rt_mat_dense(f, "x", 2, 2, NULL, e), ROTYRE_E_ARG, "no data");
    EXPECT_BAD(rt_mat_sparse(f, "S", 3, 3, cp, ri, vv, e), ROTYRE_E_ARG,
               "row indices not strictly increasing (0 after 2)");
    ri[0] = 0, ri[1] = 3;
    EXPECT_BAD(rt_mat_sparse(f, "S", 3, 3, cp, ri, vv, e), ROTYRE_E_ARG, "row index 3 outside 0..2");
    ri[1] = 1;
    cp[2] = 1;
    EXPECT_BAD(rt_mat_sparse(f, "S", 3, 3, cp, ri, vv, e), ROTYRE_E_ARG, "column pointers decrease at column 1");
    cp[2] = 3;
    cp[0] = 1;
    EXPECT_BAD(rt_mat_sparse(f, "S", 3, 3, cp, ri, vv, e), ROTYRE_E_ARG, "colptr[0] is 1");
    cp[0] = 0;
    EXPECT_BAD(rt_mat_sparse(f, "S", 3, 3, cp, NULL, vv, e), ROTYRE_E_ARG, "no row indices");
    EXPECT_BAD(rt_mat_string(f, "s", "caf\xc3\xa9", e), ROTYRE_E_ARG, "printable ASCII");
    EXPECT_BAD(rt_mat_string(f, "s", "tab\there", e), ROTYRE_E_ARG, "printable ASCII");
    EXPECT_BAD(rt_mat_strings(f, "s", 2, ((const char *[]){"ok", NULL}), e), ROTYRE_E_ARG, "entry 2");
    EXPECT_BAD(rt_mat_struct_scalars(f, "op", 2, ((const char *[]){"a", "a"}), vv, e), ROTYRE_E_ARG,
               "field 'a' given twice");
    EXPECT_BAD(rt_mat_struct_scalars(f, "op", 1, ((const char *[]){"speed m/s"}), vv, e), ROTYRE_E_ARG,
               "field name 'speed m/s' is not a valid MATLAB name");
}

/* ---------------------------------------------------------------- file system errors */

static void test_file_errors(void)
{
    rt_err e = {{0}};
    rt_mat_file *f = (rt_mat_file *)1;
    const char *p = in_dir("no-such-dir/model.mat");
    CHECK(rt_mat_open(&f, p, &e) == ROTYRE_E_IO && f == NULL);
    CHECK_MSG(has(&e, p) && has(&e, "No such file or directory"), "%s", e.msg);

    const char *plain = in_dir("plain-file");
    FILE *fp = fopen(plain, "w");
    CHECK(fp != NULL);
    if (fp) fclose(fp);
    p = in_dir("plain-file/model.mat");
    CHECK(rt_mat_open(&f, p, &e) == ROTYRE_E_IO && has(&e, p) && has(&e, "Not a directory"));

    CHECK(rt_mat_open(&f, dir, &e) == ROTYRE_E_IO && has(&e, "is a directory"));
    CHECK(rt_mat_open(&f, "/dev/null", &e) == ROTYRE_E_IO && has(&e, "not a regular file"));

    if (geteuid() != 0) { /* root writes anywhere: the permission case needs an ordinary user */
        const char *ro = in_dir("read-only");
        mkdir(ro, 0755);
        chmod(ro, 0555);
        p = in_dir("read-only/model.mat");
        CHECK(rt_mat_open(&f, p, &e) == ROTYRE_E_IO && has(&e, p) && has(&e, "Permission denied"));
        chmod(ro, 0755);
    } else {
        printf("running as root: the permission-denied case is skipped\n");
    }

    /* discard leaves nothing */
    p = in_dir("discarded.mat");
    CHECK(rt_mat_open(&f, p, &e) == ROTYRE_OK);
    CHECK(rt_mat_dense(f, "x", 1, 1, &(double){2.0}, &e) == ROTYRE_OK);
    rt_mat_discard(f);
    CHECK(!exists(p) && partial_files() == 0);
    rt_mat_discard(NULL);
    CHECK(rt_mat_close(NULL, &e) == ROTYRE_OK);
}

/* A full disk (RLIMIT_FSIZE): the close fails with the path, the earlier file is intact. */
static void test_disk_full(void)
{
    const char *p = in_dir("full.mat");
    rt_err e = {{0}};
    rt_mat_file *f;
    CHECK(rt_mat_open(&f, p, &e) == ROTYRE_OK);
    CHECK(rt_mat_string(f, "version", "old", &e) == ROTYRE_OK);
    CHECK(rt_mat_close(f, &e) == ROTYRE_OK);

    csc big = make_csc(3000, 3000, 12, 7);
    struct rlimit old, lim;
    getrlimit(RLIMIT_FSIZE, &old);
    void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
    const long limits[] = {100, 4096, 65536, 300000};
    for (int t = 0; t < 4; ++t) {
        CHECK(rt_mat_open(&f, p, &e) == ROTYRE_OK);
        lim = old;
        lim.rlim_cur = (rlim_t)limits[t];
        CHECK(setrlimit(RLIMIT_FSIZE, &lim) == 0);
        rt_mat_string(f, "version", "new", &e);
        rt_mat_sparse(f, "A", big.nrows, big.ncols, big.colptr, big.rowidx, big.val, &e);
        int st = rt_mat_close(f, &e);
        setrlimit(RLIMIT_FSIZE, &old);
        CHECK_MSG(st == ROTYRE_E_IO && has(&e, p) && has(&e, "write failed"), "limit %ld: %d '%s'", limits[t], st,
                  e.msg);
        if (t == 2) printf("disk full: %s\n", e.msg);
        CHECK(partial_files() == 0);
        rt_mat_reader *r;
        char *s = NULL;
        CHECK(rt_mat_reader_open(&r, p, &e) == ROTYRE_OK);
        CHECK(rt_mat_read_string(r, "version", &s, &e) == ROTYRE_OK && s && !strcmp(s, "old"));
        CHECK(rt_mat_has(r, "A") == 0);
        free(s);
        rt_mat_reader_close(r);
    }
    signal(SIGXFSZ, old_handler);
    free_csc(&big);
}

/* ---------------------------------------------------------------- reader errors */

static void test_reader_errors(void)
{
    rt_err e = {{0}};
    rt_mat_reader *r = (rt_mat_reader *)1;
    const char *p = in_dir("absent.mat");
    CHECK(rt_mat_reader_open(&r, p, &e) == ROTYRE_E_IO && r == NULL && has(&e, p) && has(&e, "No such file"));
    CHECK(rt_mat_reader_open(&r, dir, &e) == ROTYRE_E_IO && has(&e, "not a regular file"));
    p = in_dir("text.mat");
    FILE *fp = fopen(p, "w");
    if (fp) {
        fputs("this is not a MAT file\n", fp);
        fclose(fp);
    }
    CHECK(rt_mat_reader_open(&r, p, &e) == ROTYRE_E_INPUT && has(&e, "not a MAT file"));

    /* a damaged sparse matrix (written with matio directly): rows out of order, row out of range */
    p = in_dir("damaged.mat");
    mat_t *mt = Mat_CreateVer(p, NULL, MAT_FT_MAT5);
    CHECK(mt != NULL);
    if (!mt) return;
    mat_uint32_t ir[3] = {2, 0, 1}, jc[3] = {0, 2, 3};
    double dv[3] = {1, 2, 3};
    mat_sparse_t sp = {3, ir, 3, jc, 3, 3, dv};
    size_t dims[2] = {3, 2};
    matvar_t *v = Mat_VarCreate("S", MAT_C_SPARSE, MAT_T_DOUBLE, 2, dims, &sp, MAT_F_DONT_COPY_DATA);
    Mat_VarWrite(mt, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    ir[0] = 0, ir[1] = 7;
    v = Mat_VarCreate("T", MAT_C_SPARSE, MAT_T_DOUBLE, 2, dims, &sp, MAT_F_DONT_COPY_DATA);
    Mat_VarWrite(mt, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    size_t d3[3] = {2, 2, 2};
    double cube[8] = {0};
    v = Mat_VarCreate("K", MAT_C_DOUBLE, MAT_T_DOUBLE, 3, d3, cube, MAT_F_DONT_COPY_DATA);
    Mat_VarWrite(mt, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    Mat_Close(mt);
    CHECK(rt_mat_reader_open(&r, p, &e) == ROTYRE_OK);
    if (!r) return;
    rt_mat_csc m;
    CHECK(rt_mat_read_sparse(r, "S", &m, &e) == ROTYRE_E_INPUT && has(&e, "not strictly increasing"));
    CHECK(rt_mat_read_sparse(r, "T", &m, &e) == ROTYRE_E_INPUT && has(&e, "out of range"));
    int nr, nc;
    double *d = NULL;
    CHECK(rt_mat_read_dense(r, "K", &nr, &nc, &d, &e) == ROTYRE_E_INPUT && has(&e, "3 dimensions"));
    rt_mat_reader_close(r);
}

/* A file saved as v7.3 (HDF5), e.g. from MATLAB with -v7.3, reads the same. */
static void test_read_v73(void)
{
    const char *p = in_dir("v73.mat");
    mat_t *mt = Mat_CreateVer(p, NULL, MAT_FT_MAT73);
    if (!mt) {
        printf("matio without MAT 7.3 support: v7.3 reading not tested\n");
        return;
    }
    mat_uint32_t ir[3] = {0, 2, 1}, jc[3] = {0, 2, 3};
    double dv[3] = {1.5, -2, 3e-300};
    mat_sparse_t sp = {3, ir, 3, jc, 3, 3, dv};
    size_t dims[2] = {3, 2};
    matvar_t *v = Mat_VarCreate("S", MAT_C_SPARSE, MAT_T_DOUBLE, 2, dims, &sp, MAT_F_DONT_COPY_DATA);
    CHECK(Mat_VarWrite(mt, v, MAT_COMPRESSION_ZLIB) == 0);
    Mat_VarFree(v);
    size_t cd[2] = {2, 1}, sd[2] = {1, 2};
    matvar_t *cell = Mat_VarCreate("names", MAT_C_CELL, MAT_T_CELL, 2, cd, NULL, 0);
    Mat_VarSetCell(cell, 0, Mat_VarCreate(NULL, MAT_C_CHAR, MAT_T_UINT8, 2, sd, "Fx", 0));
    Mat_VarSetCell(cell, 1, Mat_VarCreate(NULL, MAT_C_CHAR, MAT_T_UINT8, 2, sd, "Fz", 0));
    CHECK(Mat_VarWrite(mt, cell, MAT_COMPRESSION_ZLIB) == 0);
    Mat_VarFree(cell);
    Mat_Close(mt);

    rt_err e = {{0}};
    rt_mat_reader *r;
    CHECK_MSG(rt_mat_reader_open(&r, p, &e) == ROTYRE_OK, "%s", e.msg);
    if (!r) return;
    rt_mat_csc m;
    CHECK_MSG(rt_mat_read_sparse(r, "S", &m, &e) == ROTYRE_OK, "%s", e.msg);
    CHECK(m.nrows == 3 && m.ncols == 2 && m.colptr && m.colptr[2] == 3 && m.rowidx[1] == 2 && m.val[2] == 3e-300);
    rt_mat_csc_free(&m);
    int n = 0;
    char **s = NULL;
    CHECK_MSG(rt_mat_read_strings(r, "names", &n, &s, &e) == ROTYRE_OK, "%s", e.msg);
    CHECK(n == 2 && s && !strcmp(s[0], "Fx") && !strcmp(s[1], "Fz"));
    rt_mat_strings_free(n, s);
    rt_mat_reader_close(r);
}

/* ---------------------------------------------------------------- model.mat */

static void test_linear_model(void)
{
    enum { NX = 4, NU = 2, NY = 3 };
    int64_t a_cp[NX + 1] = {0, 2, 4, 5, 7}, a_ri[7] = {0, 1, 0, 1, 2, 2, 3};
    double a_v[7] = {-1, 2, 0.0 /* stored zero */, -3, 1, 4, -5};
    int64_t b_cp[NU + 1] = {0, 1, 2}, b_ri[2] = {1, 3};
    double b_v[2] = {10, 20};
    int64_t z_cp[NX + 1] = {0};
    int64_t c_cp[NX + 1] = {0, 1, 1, 2, 3}, c_ri[3] = {0, 1, 2};
    double c_v[3] = {100, 200, 300};
    const char *sn[NX] = {"x1", "x2", "v1", "v2"}, *in[NU] = {"rim_z [m]", "road(1,1) [m]"},
               *on[NY] = {"Fx [N]", "Fy [N]", "Fz [N]"};
    double x0[NX] = {0.1, 0.2, 0.3, 0.4}, y0[NY] = {0, 0, 4000};
    const char *opf[3] = {"speed_mps", "load_N", "Omega0_rad_s"};
    double opv[3] = {20, 4000, 63.5};
    rt_mat_linear_model lm = {
        .nx = NX,
        .nu = NU,
        .ny = NY,
        .A = {NX, NX, a_cp, a_ri, a_v},
        .B = {NX, NU, b_cp, b_ri, b_v},
        .Bp = {NX, NU, z_cp, NULL, NULL},
        .C = {NY, NX, c_cp, c_ri, c_v},
        .D = {NY, NU, z_cp, NULL, NULL},
        .Dp = {NY, NU, z_cp, NULL, NULL},
        .state_names = sn,
        .input_names = in,
        .output_names = on,
        .x0 = x0,
        .y0 = y0,
        .nop = 3,
        .op_fields = opf,
        .op_values = opv,
        .tyre_file = "data/tyres/example.tir",
    };
    const char *p = in_dir("model.mat");
    rt_err e = {{0}};
    CHECK_MSG(rt_mat_write_linear_model(p, &lm, &e) == ROTYRE_OK, "%s", e.msg);

    rt_mat_reader *r;
    CHECK(rt_mat_reader_open(&r, p, &e) == ROTYRE_OK);
    if (!r) return;
    char *fmt = NULL;
    CHECK(rt_mat_read_string(r, "rotyre_format", &fmt, &e) == ROTYRE_OK && fmt &&
          !strcmp(fmt, RT_MAT_LINEAR_MODEL_FORMAT));
    free(fmt);
    rt_mat_csc m;
    CHECK(rt_mat_read_sparse(r, "A", &m, &e) == ROTYRE_OK && m.nrows == NX && m.ncols == NX && m.colptr[NX] == 7);
    CHECK(m.val && !memcmp(m.val, a_v, sizeof a_v) && !memcmp(m.rowidx, a_ri, sizeof a_ri));
    rt_mat_csc_free(&m);
    const char *mats[] = {"B", "Bp", "C", "D", "Dp"};
    const int rows[] = {NX, NX, NY, NY, NY}, cols[] = {NU, NU, NX, NU, NU};
    for (int i = 0; i < 5; ++i) {
        CHECK(rt_mat_read_sparse(r, mats[i], &m, &e) == ROTYRE_OK && m.nrows == rows[i] && m.ncols == cols[i]);
        rt_mat_csc_free(&m);
    }
    int n, nr, nc;
    char **s;
    CHECK(rt_mat_read_strings(r, "input_names", &n, &s, &e) == ROTYRE_OK && n == NU && !strcmp(s[1], in[1]));
    rt_mat_strings_free(n, s);
    CHECK(rt_mat_read_strings(r, "state_names", &n, &s, &e) == ROTYRE_OK && n == NX);
    rt_mat_strings_free(n, s);
    CHECK(rt_mat_read_strings(r, "output_names", &n, &s, &e) == ROTYRE_OK && n == NY);
    rt_mat_strings_free(n, s);
    double *d;
    CHECK(rt_mat_read_dense(r, "x0", &nr, &nc, &d, &e) == ROTYRE_OK && nr == NX && nc == 1 &&
          !memcmp(d, x0, sizeof x0));
    free(d);
    CHECK(rt_mat_read_dense(r, "y0", &nr, &nc, &d, &e) == ROTYRE_OK && nr == NY && nc == 1 && d[2] == 4000);
    free(d);
    double v;
    CHECK(rt_mat_read_struct_field(r, "operating_point", "load_N", &v, &e) == ROTYRE_OK && v == 4000);
    CHECK(rt_mat_has(r, "tyre_file"));
    rt_mat_reader_close(r);

    /* the stored order is the documented one */
    mat_t *mt = Mat_Open(p, MAT_ACC_RDONLY);
    const char *order[] = {"rotyre_format",
                           "A",
                           "B",
                           "Bp",
                           "C",
                           "D",
                           "Dp",
                           "state_names",
                           "input_names",
                           "output_names",
                           "x0",
                           "y0",
                           "operating_point",
                           "tyre_file"};
    int k = 0;
    for (matvar_t *mv; mt && (mv = Mat_VarReadNextInfo(mt)); ++k) {
        CHECK_MSG(k < 14 && !strcmp(mv->name, order[k]), "variable %d is '%s'", k, mv->name);
        Mat_VarFree(mv);
    }
    CHECK(k == 14);
    if (mt) Mat_Close(mt);

    /* size mismatches are refused before anything is written */
    lm.C.ncols = NX + 1;
    const char *p2 = in_dir("model_bad.mat");
    CHECK(rt_mat_write_linear_model(p2, &lm, &e) == ROTYRE_E_ARG && has(&e, "C is 3 x 5, expected 3 x 4"));
    lm.C.ncols = NX;
    lm.input_names = (const char *[]){"ok", "caf\xc3\xa9"};
    CHECK(rt_mat_write_linear_model(p2, &lm, &e) == ROTYRE_E_ARG && has(&e, "input_names") && has(&e, "entry 2"));
    CHECK(!exists(p2) && partial_files() == 0);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s <scratch directory>\n", argv[0]);
        return 2;
    }
    snprintf(dir, sizeof dir, "%s/mat_file-tmp", argv[1]);
    mkdir(dir, 0755);
    DIR *d = opendir(dir); /* start clean: files of an earlier run would hide failures */
    for (struct dirent *de; d && (de = readdir(d));)
        if (de->d_name[0] != '.') unlink(in_dir(de->d_name));
    if (d) closedir(d);
    test_round_trip();
    test_bad_arguments();
    test_file_errors();
    test_disk_full();
    test_reader_errors();
    test_read_v73();
    test_linear_model();
    CHECK_DONE();
}
