/* MATLAB .mat files through libmatio (format and guarantees: mat_file.h). */
#include "mat_file.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <matio.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "rotyre/rotyre.h"

/* Level 5 stores element sizes in 32 bits; MATLAB documents 2 GiB per variable for -v7. */
#define MAT5_MAX_BYTES ((uint64_t)INT32_MAX - 65536u)
#define MAT5_HEADER_BYTES 128
#define MAT5_MI_MATRIX 14u
#define MAT5_MI_COMPRESSED 15u
#define MATLAB_NAME_MAX 63

struct rt_mat_file {
    mat_t *mat;
    int fd; /* our descriptor on the temporary file (fsync, the size check) */
    char *path, *tmp;
    int status; /* first failure (sticky), ROTYRE_OK while all went well */
    rt_err first;
    char **names; /* variables written, in order */
    int nnames, cap;
};

struct rt_mat_reader {
    mat_t *mat;
    char *path;
};

/* ------------------------------------------------------------------ checks */

/* iskeyword in MATLAB R2023b */
static const char *const matlab_keywords[] = {
    "break",  "case", "catch",     "classdef", "continue",   "else",   "elseif", "end",    "for", "function",
    "global", "if",   "otherwise", "parfor",   "persistent", "return", "spmd",   "switch", "try", "while",
};

/* NULL when `s` is a valid MATLAB identifier, else why not. */
static const char *name_problem(const char *s)
{
    if (!s) return "no name given (NULL)";
    if (!*s) return "empty name";
    size_t n = strlen(s);
    if (n > MATLAB_NAME_MAX) return "longer than 63 characters";
    if (!((s[0] >= 'A' && s[0] <= 'Z') || (s[0] >= 'a' && s[0] <= 'z'))) return "does not start with a letter";
    for (size_t i = 1; i < n; ++i) {
        char c = s[i];
        if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'))
            return "has a character other than letters, digits and '_'";
    }
    for (size_t k = 0; k < sizeof matlab_keywords / sizeof matlab_keywords[0]; ++k)
        if (!strcmp(s, matlab_keywords[k])) return "is a MATLAB keyword";
    return NULL;
}

/* Printable name for messages (never NULL). */
static const char *shown(const char *s)
{
    return s ? s : "(null)";
}

/* ------------------------------------------------------------------ writer state */

/* Record the first failure on the handle (sticky) and return it. */
static int fail(rt_mat_file *f, rt_err *e, int status, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static int fail(rt_mat_file *f, rt_err *e, int status, const char *fmt, ...)
{
    char msg[RT_ERR_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (f && f->status == ROTYRE_OK) {
        f->status = status;
        rt_err_set(&f->first, status, "%s", msg);
    }
    return rt_err_set(e, status, "%s", msg);
}

/* Common entry check of every write call: a usable handle, a valid, new name. */
static int begin_var(rt_mat_file *f, const char *name, rt_err *e)
{
    if (!f) return rt_err_set(e, ROTYRE_E_ARG, "mat file: no handle (NULL)");
    if (f->status != ROTYRE_OK)
        return rt_err_set(e, ROTYRE_E_STATE, "%s: not writing '%s': an earlier call failed (%s)", f->path, shown(name),
                          f->first.msg);
    const char *why = name_problem(name);
    if (why)
        return fail(f, e, ROTYRE_E_ARG, "%s: variable name '%s' is not a valid MATLAB name: %s", f->path, shown(name),
                    why);
    for (int i = 0; i < f->nnames; ++i)
        if (!strcmp(f->names[i], name))
            return fail(f, e, ROTYRE_E_ARG, "%s: variable '%s' written twice", f->path, name);
    return ROTYRE_OK;
}

/* Write and free v (which carries `name`), remember the name. */
static int put_var(rt_mat_file *f, const char *name, matvar_t *v, rt_err *e)
{
    if (!v)
        return fail(f, e, ROTYRE_E_NOMEM, "%s: variable '%s': matio could not build it (out of memory?)", f->path,
                    name);
    if (f->nnames == f->cap) {
        int cap = f->cap ? 2 * f->cap : 16;
        char **nn = realloc(f->names, (size_t)cap * sizeof *nn);
        if (!nn) {
            Mat_VarFree(v);
            return fail(f, e, ROTYRE_E_NOMEM, "%s: out of memory", f->path);
        }
        f->names = nn;
        f->cap = cap;
    }
    char *copy = strdup(name);
    if (!copy) {
        Mat_VarFree(v);
        return fail(f, e, ROTYRE_E_NOMEM, "%s: out of memory", f->path);
    }
    int rc = Mat_VarWrite(f->mat, v, MAT_COMPRESSION_ZLIB);
    Mat_VarFree(v);
    if (rc) {
        free(copy);
        return fail(f, e, ROTYRE_E_IO, "%s: variable '%s': matio could not write it (matio error %d)", f->path, name,
                    rc);
    }
    f->names[f->nnames++] = copy;
    return ROTYRE_OK;
}

static int check_dims(rt_mat_file *f, const char *name, int nrows, int ncols, rt_err *e)
{
    if (nrows < 0 || ncols < 0)
        return fail(f, e, ROTYRE_E_ARG, "%s: variable '%s': negative size %d x %d", f->path, name, nrows, ncols);
    return ROTYRE_OK;
}

static int check_bytes(rt_mat_file *f, const char *name, uint64_t bytes, rt_err *e)
{
    if (bytes > MAT5_MAX_BYTES)
        return fail(f, e, ROTYRE_E_UNSUPPORTED,
                    "%s: variable '%s': %.3g GB is more than a MAT level 5 variable can hold (2 GiB)", f->path, name,
                    (double)bytes / 1e9);
    return ROTYRE_OK;
}

/* NULL when s is printable ASCII. */
static const char *text_problem(const char *s)
{
    if (!s) return "no text given (NULL)";
    for (const unsigned char *p = (const unsigned char *)s; *p; ++p)
        if (*p < 0x20 || *p > 0x7e) return "has a character outside printable ASCII";
    return NULL;
}

/* A char row vector matvar. The text goes in as UTF-16 code units, MATLAB's own char
   layout: matio 1.5.23 sizes MAT_T_UINT8 text inside compressed variables as if it were
   16-bit and then writes 8-bit, which corrupts cell arrays of strings longer than 4. */
static matvar_t *char_var(const char *name, const char *s)
{
    size_t n = strlen(s);
    size_t dims[2] = {n ? 1u : 0u, n};
    uint16_t *u = malloc((n ? n : 1) * sizeof *u);
    if (!u) return NULL;
    for (size_t i = 0; i < n; ++i) u[i] = (unsigned char)s[i];
    matvar_t *v = Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT16, 2, dims, u, 0); /* matio copies */
    free(u);
    return v;
}

/* ------------------------------------------------------------------ writing */

static void free_file(rt_mat_file *f)
{
    if (!f) return;
    for (int i = 0; i < f->nnames; ++i) free(f->names[i]);
    free(f->names);
    free(f->path);
    free(f->tmp);
    free(f);
}

int rt_mat_open(rt_mat_file **out, const char *path, rt_err *e)
{
    if (!out) return rt_err_set(e, ROTYRE_E_ARG, "mat file: no handle pointer (NULL)");
    *out = NULL;
    if (!path || !*path) return rt_err_set(e, ROTYRE_E_ARG, "mat file: no path given");
    struct stat st;
    if (stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode)) return rt_err_set(e, ROTYRE_E_IO, "%s: cannot write: is a directory", path);
        if (!S_ISREG(st.st_mode)) return rt_err_set(e, ROTYRE_E_IO, "%s: cannot write: not a regular file", path);
    }
    rt_mat_file *f = calloc(1, sizeof *f);
    size_t n = strlen(path);
    if (f) {
        f->fd = -1;
        f->path = strdup(path);
        f->tmp = malloc(n + 64);
    }
    if (!f || !f->path || !f->tmp) {
        free_file(f);
        return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", path);
    }
    /* A fresh name next to path (same file system, so the final rename is atomic). O_EXCL
       guards against leftovers and other writers; 0666 lets the umask decide permissions. */
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    uint64_t salt = (uint64_t)(uintptr_t)f ^ ((uint64_t)ts.tv_nsec << 20) ^ (uint64_t)ts.tv_sec;
    for (int attempt = 0; attempt < 100 && f->fd < 0; ++attempt) {
        snprintf(f->tmp, n + 64, "%s.partial-%ld-%llx", path, (long)getpid(),
                 (unsigned long long)((salt + (uint64_t)attempt * 0x9e3779b97f4a7c15ull) & 0xffffffffull));
        f->fd = open(f->tmp, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (f->fd < 0 && errno != EEXIST) {
            int err = errno;
            free_file(f);
            return rt_err_set(e, ROTYRE_E_IO, "%s: cannot create the file: %s", path, strerror(err));
        }
    }
    if (f->fd < 0) {
        free_file(f);
        return rt_err_set(e, ROTYRE_E_IO, "%s: cannot create a temporary file next to it", path);
    }
    f->mat = Mat_CreateVer(f->tmp, NULL, MAT_FT_MAT5);
    if (!f->mat) {
        int err = errno;
        close(f->fd);
        unlink(f->tmp);
        free_file(f);
        return rt_err_set(e, ROTYRE_E_IO, "%s: matio cannot create the file (%s)", path,
                          err ? strerror(err) : "unknown");
    }
    *out = f;
    return ROTYRE_OK;
}

int rt_mat_sparse(rt_mat_file *f, const char *name, int nrows, int ncols, const int64_t *colptr, const int64_t *rowidx,
                  const double *val, rt_err *e)
{
    int st = begin_var(f, name, e);
    if (st) return st;
    if ((st = check_dims(f, name, nrows, ncols, e))) return st;
    if (!colptr) return fail(f, e, ROTYRE_E_ARG, "%s: sparse '%s': no column pointers (NULL)", f->path, name);
    if (colptr[0] != 0)
        return fail(f, e, ROTYRE_E_ARG, "%s: sparse '%s': colptr[0] is %lld, not 0", f->path, name,
                    (long long)colptr[0]);
    for (int j = 0; j < ncols; ++j)
        if (colptr[j + 1] < colptr[j])
            return fail(f, e, ROTYRE_E_ARG, "%s: sparse '%s': column pointers decrease at column %d (%lld after %lld)",
                        f->path, name, j, (long long)colptr[j + 1], (long long)colptr[j]);
    int64_t nnz = colptr[ncols];
    if (nnz > INT32_MAX)
        return fail(f, e, ROTYRE_E_UNSUPPORTED,
                    "%s: sparse '%s': %lld entries, more than a MAT level 5 sparse matrix can index (2^31 - 1)",
                    f->path, name, (long long)nnz);
    if (nnz > 0 && (!rowidx || !val))
        return fail(f, e, ROTYRE_E_ARG, "%s: sparse '%s': %lld entries but no row indices or values (NULL)", f->path,
                    name, (long long)nnz);
    for (int j = 0; j < ncols; ++j)
        for (int64_t k = colptr[j]; k < colptr[j + 1]; ++k) {
            if (rowidx[k] < 0 || rowidx[k] >= nrows)
                return fail(f, e, ROTYRE_E_ARG, "%s: sparse '%s': column %d: row index %lld outside 0..%d", f->path,
                            name, j, (long long)rowidx[k], nrows - 1);
            if (k > colptr[j] && rowidx[k] <= rowidx[k - 1])
                return fail(f, e, ROTYRE_E_ARG,
                            "%s: sparse '%s': column %d: row indices not strictly increasing (%lld after %lld)",
                            f->path, name, j, (long long)rowidx[k], (long long)rowidx[k - 1]);
        }
    if ((st = check_bytes(f, name, (uint64_t)nnz * 12u + ((uint64_t)ncols + 1u) * 4u, e))) return st;

    mat_uint32_t *ir = malloc((size_t)(nnz > 0 ? nnz : 1) * sizeof *ir);
    mat_uint32_t *jc = malloc(((size_t)ncols + 1u) * sizeof *jc);
    if (!ir || !jc) {
        free(ir);
        free(jc);
        return fail(f, e, ROTYRE_E_NOMEM, "%s: sparse '%s': out of memory", f->path, name);
    }
    for (int64_t k = 0; k < nnz; ++k) ir[k] = (mat_uint32_t)rowidx[k];
    for (int j = 0; j <= ncols; ++j) jc[j] = (mat_uint32_t)colptr[j];
    static const double no_values[1] = {0.0};
    mat_sparse_t sp = {
        .nzmax = (mat_uint32_t)(nnz > 0 ? nnz : 1), /* MATLAB will not load nzmax 0 */
        .ir = ir,
        .nir = (mat_uint32_t)nnz,
        .jc = jc,
        .njc = (mat_uint32_t)ncols + 1u,
        .ndata = (mat_uint32_t)nnz,
        .data = (void *)(nnz > 0 ? val : no_values),
    };
    size_t dims[2] = {(size_t)nrows, (size_t)ncols};
    matvar_t *v = Mat_VarCreate(name, MAT_C_SPARSE, MAT_T_DOUBLE, 2, dims, &sp, MAT_F_DONT_COPY_DATA);
    st = put_var(f, name, v, e);
    free(ir);
    free(jc);
    return st;
}

int rt_mat_dense(rt_mat_file *f, const char *name, int nrows, int ncols, const double *colmajor, rt_err *e)
{
    int st = begin_var(f, name, e);
    if (st) return st;
    if ((st = check_dims(f, name, nrows, ncols, e))) return st;
    size_t n = (size_t)nrows * (size_t)ncols;
    if (n > 0 && !colmajor) return fail(f, e, ROTYRE_E_ARG, "%s: matrix '%s': no data (NULL)", f->path, name);
    if ((st = check_bytes(f, name, (uint64_t)n * 8u, e))) return st;
    static const double none[1] = {0.0};
    size_t dims[2] = {(size_t)nrows, (size_t)ncols};
    matvar_t *v =
        Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, (void *)(n ? colmajor : none), MAT_F_DONT_COPY_DATA);
    return put_var(f, name, v, e);
}

int rt_mat_dense_complex(rt_mat_file *f, const char *name, int nrows, int ncols, const double complex *colmajor,
                         rt_err *e)
{
    int st = begin_var(f, name, e);
    if (st) return st;
    if ((st = check_dims(f, name, nrows, ncols, e))) return st;
    size_t n = (size_t)nrows * (size_t)ncols;
    if (n > 0 && !colmajor) return fail(f, e, ROTYRE_E_ARG, "%s: matrix '%s': no data (NULL)", f->path, name);
    if ((st = check_bytes(f, name, (uint64_t)n * 16u, e))) return st;
    double *re = malloc((n ? n : 1) * sizeof *re), *im = malloc((n ? n : 1) * sizeof *im);
    if (!re || !im) {
        free(re);
        free(im);
        return fail(f, e, ROTYRE_E_NOMEM, "%s: matrix '%s': out of memory", f->path, name);
    }
    for (size_t i = 0; i < n; ++i) {
        re[i] = creal(colmajor[i]);
        im[i] = cimag(colmajor[i]);
    }
    if (!n) re[0] = im[0] = 0.0;
    mat_complex_split_t z = {re, im};
    size_t dims[2] = {(size_t)nrows, (size_t)ncols};
    matvar_t *v = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &z, MAT_F_DONT_COPY_DATA | MAT_F_COMPLEX);
    st = put_var(f, name, v, e);
    free(re);
    free(im);
    return st;
}

int rt_mat_string(rt_mat_file *f, const char *name, const char *s, rt_err *e)
{
    int st = begin_var(f, name, e);
    if (st) return st;
    const char *why = text_problem(s);
    if (why) return fail(f, e, ROTYRE_E_ARG, "%s: string '%s': %s", f->path, name, why);
    if ((st = check_bytes(f, name, (uint64_t)strlen(s) * 2u, e))) return st;
    return put_var(f, name, char_var(name, s), e);
}

int rt_mat_strings(rt_mat_file *f, const char *name, int n, const char *const *s, rt_err *e)
{
    int st = begin_var(f, name, e);
    if (st) return st;
    if (n < 0) return fail(f, e, ROTYRE_E_ARG, "%s: strings '%s': negative count %d", f->path, name, n);
    if (n > 0 && !s) return fail(f, e, ROTYRE_E_ARG, "%s: strings '%s': no strings (NULL)", f->path, name);
    uint64_t bytes = 0;
    for (int i = 0; i < n; ++i) {
        const char *why = text_problem(s[i]);
        if (why) return fail(f, e, ROTYRE_E_ARG, "%s: strings '%s': entry %d: %s", f->path, name, i + 1, why);
        bytes += 2u * strlen(s[i]) + 64u;
    }
    if ((st = check_bytes(f, name, bytes, e))) return st;
    size_t dims[2] = {(size_t)n, 1};
    matvar_t *cell = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
    if (!cell) return fail(f, e, ROTYRE_E_NOMEM, "%s: strings '%s': out of memory", f->path, name);
    for (int i = 0; i < n; ++i) {
        matvar_t *c = char_var(NULL, s[i]);
        if (!c) {
            Mat_VarFree(cell);
            return fail(f, e, ROTYRE_E_NOMEM, "%s: strings '%s': out of memory", f->path, name);
        }
        Mat_VarSetCell(cell, i, c);
    }
    return put_var(f, name, cell, e);
}

int rt_mat_struct_scalars(rt_mat_file *f, const char *name, int n, const char *const *fields, const double *values,
                          rt_err *e)
{
    int st = begin_var(f, name, e);
    if (st) return st;
    if (n < 0) return fail(f, e, ROTYRE_E_ARG, "%s: struct '%s': negative field count %d", f->path, name, n);
    if (n > 0 && (!fields || !values))
        return fail(f, e, ROTYRE_E_ARG, "%s: struct '%s': no fields or values (NULL)", f->path, name);
    for (int i = 0; i < n; ++i) {
        const char *why = name_problem(fields[i]);
        if (why)
            return fail(f, e, ROTYRE_E_ARG, "%s: struct '%s': field name '%s' is not a valid MATLAB name: %s", f->path,
                        name, shown(fields[i]), why);
        for (int k = 0; k < i; ++k)
            if (!strcmp(fields[k], fields[i]))
                return fail(f, e, ROTYRE_E_ARG, "%s: struct '%s': field '%s' given twice", f->path, name, fields[i]);
    }
    size_t dims[2] = {1, 1};
    matvar_t *sv = Mat_VarCreateStruct(name, 2, dims, (const char **)fields, (unsigned)n);
    if (!sv) return fail(f, e, ROTYRE_E_NOMEM, "%s: struct '%s': out of memory", f->path, name);
    for (int i = 0; i < n; ++i) {
        matvar_t *fv =
            Mat_VarCreate(NULL, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, (void *)&values[i], MAT_F_DONT_COPY_DATA);
        if (!fv) {
            Mat_VarFree(sv);
            return fail(f, e, ROTYRE_E_NOMEM, "%s: struct '%s': out of memory", f->path, name);
        }
        Mat_VarSetStructFieldByIndex(sv, (size_t)i, 0, fv);
    }
    return put_var(f, name, sv, e);
}

/* The element tags after the 128-byte header must tile the file exactly, one per variable. */
static int check_layout(rt_mat_file *f, rt_err *e)
{
    struct stat st;
    if (fstat(f->fd, &st) != 0)
        return rt_err_set(e, ROTYRE_E_IO, "%s: cannot check the written file: %s", f->path, strerror(errno));
    uint64_t size = (uint64_t)st.st_size, pos = MAT5_HEADER_BYTES;
    unsigned char hdr[MAT5_HEADER_BYTES];
    char why[160] = "";
    int count = 0;
    if (size < MAT5_HEADER_BYTES || pread(f->fd, hdr, sizeof hdr, 0) != (ssize_t)sizeof hdr) {
        snprintf(why, sizeof why, "%llu bytes, no complete header", (unsigned long long)size);
    } else {
        uint16_t version, endian, want_endian = ('M' << 8) | 'I';
        memcpy(&version, hdr + 124, 2);
        memcpy(&endian, hdr + 126, 2);
        if (version != 0x0100 || endian != want_endian) snprintf(why, sizeof why, "not a native MAT level 5 header");
    }
    while (!*why && pos < size) {
        uint32_t tag[2];
        if (size - pos < 8 || pread(f->fd, tag, sizeof tag, (off_t)pos) != (ssize_t)sizeof tag) break;
        uint64_t len = tag[1];
        if (tag[0] == MAT5_MI_MATRIX)
            len = (len + 7u) & ~(uint64_t)7u;
        else if (tag[0] != MAT5_MI_COMPRESSED)
            break;
        pos += 8u + len;
        ++count;
    }
    if (!*why && (pos != size || count != f->nnames))
        snprintf(why, sizeof why, "%llu bytes that do not hold the %d variables written", (unsigned long long)size,
                 f->nnames);
    if (*why)
        return rt_err_set(e, ROTYRE_E_IO,
                          "%s: write failed: the file on disk is incomplete (%s; disk full or file too large?)",
                          f->path, why);
    return ROTYRE_OK;
}

/* The variables must read back under the names written, in order. */
static int check_names(rt_mat_file *f, rt_err *e)
{
    mat_t *m = Mat_Open(f->tmp, MAT_ACC_RDONLY);
    if (!m) return rt_err_set(e, ROTYRE_E_IO, "%s: write failed: matio cannot read the file back", f->path);
    int k = 0, st = ROTYRE_OK;
    matvar_t *v;
    while (st == ROTYRE_OK && (v = Mat_VarReadNextInfo(m)) != NULL) {
        if (k >= f->nnames || !v->name || strcmp(v->name, f->names[k]))
            st = rt_err_set(e, ROTYRE_E_IO, "%s: write failed: variable %d reads back as '%s', not '%s'", f->path,
                            k + 1, v->name ? v->name : "(no name)", k < f->nnames ? f->names[k] : "(nothing)");
        ++k;
        Mat_VarFree(v);
    }
    Mat_Close(m);
    if (st == ROTYRE_OK && k != f->nnames)
        st = rt_err_set(e, ROTYRE_E_IO, "%s: write failed: %d of %d variables read back", f->path, k, f->nnames);
    return st;
}

/* Best effort: make the rename itself durable. */
static void sync_parent_dir(const char *path)
{
    const char *slash = strrchr(path, '/');
    char *dir = slash ? strndup(path, (size_t)(slash - path) + (slash == path)) : strdup(".");
    if (!dir) return;
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
    free(dir);
}

void rt_mat_discard(rt_mat_file *f)
{
    if (!f) return;
    if (f->mat) Mat_Close(f->mat);
    if (f->fd >= 0) close(f->fd);
    unlink(f->tmp);
    free_file(f);
}

int rt_mat_close(rt_mat_file *f, rt_err *e)
{
    if (!f) return ROTYRE_OK;
    if (f->status != ROTYRE_OK) {
        int st = rt_err_set(e, f->status, "%s (nothing written)", f->first.msg);
        rt_mat_discard(f);
        return st;
    }
    int st = ROTYRE_OK;
    int rc = Mat_Close(f->mat);
    f->mat = NULL;
    if (rc) st = rt_err_set(e, ROTYRE_E_IO, "%s: write failed: matio error %d on close", f->path, rc);
    if (!st && fsync(f->fd) != 0) st = rt_err_set(e, ROTYRE_E_IO, "%s: write failed: %s", f->path, strerror(errno));
    if (!st) st = check_layout(f, e);
    if (close(f->fd) != 0 && !st) st = rt_err_set(e, ROTYRE_E_IO, "%s: write failed: %s", f->path, strerror(errno));
    f->fd = -1;
    if (!st) st = check_names(f, e);
    if (!st && rename(f->tmp, f->path) != 0)
        st = rt_err_set(e, ROTYRE_E_IO, "%s: cannot move the finished file into place: %s", f->path, strerror(errno));
    if (st) {
        unlink(f->tmp);
    } else {
        sync_parent_dir(f->path);
    }
    free_file(f);
    return st;
}

/* ------------------------------------------------------------------ reading */

int rt_mat_reader_open(rt_mat_reader **out, const char *path, rt_err *e)
{
    if (!out) return rt_err_set(e, ROTYRE_E_ARG, "mat file: no handle pointer (NULL)");
    *out = NULL;
    if (!path || !*path) return rt_err_set(e, ROTYRE_E_ARG, "mat file: no path given");
    struct stat st;
    if (stat(path, &st) != 0) return rt_err_set(e, ROTYRE_E_IO, "%s: cannot open: %s", path, strerror(errno));
    if (!S_ISREG(st.st_mode)) return rt_err_set(e, ROTYRE_E_IO, "%s: not a regular file", path);
    FILE *probe = fopen(path, "rb");
    if (!probe) return rt_err_set(e, ROTYRE_E_IO, "%s: cannot open: %s", path, strerror(errno));
    fclose(probe);
    rt_mat_reader *r = calloc(1, sizeof *r);
    if (!r || !(r->path = strdup(path))) {
        free(r);
        return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", path);
    }
    r->mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (!r->mat) {
        free(r->path);
        free(r);
        return rt_err_set(e, ROTYRE_E_INPUT, "%s: not a MAT file (or a version matio cannot read)", path);
    }
    *out = r;
    return ROTYRE_OK;
}

void rt_mat_reader_close(rt_mat_reader *r)
{
    if (!r) return;
    Mat_Close(r->mat);
    free(r->path);
    free(r);
}

int rt_mat_has(rt_mat_reader *r, const char *name)
{
    if (!r || !name) return 0;
    matvar_t *v = Mat_VarReadInfo(r->mat, name);
    if (!v) return 0;
    Mat_VarFree(v);
    return 1;
}

static const char *class_name(const matvar_t *v)
{
    switch (v->class_type) {
    case MAT_C_CELL: return "a cell array";
    case MAT_C_STRUCT: return "a struct";
    case MAT_C_CHAR: return "a char array";
    case MAT_C_SPARSE:
        return v->isComplex ? "a complex sparse matrix" : v->isLogical ? "a logical sparse matrix" : "a sparse matrix";
    case MAT_C_DOUBLE: return v->isComplex ? "a complex double matrix" : "a double matrix";
    case MAT_C_SINGLE: return "a single matrix";
    case MAT_C_INT8:
    case MAT_C_UINT8:
    case MAT_C_INT16:
    case MAT_C_UINT16:
    case MAT_C_INT32:
    case MAT_C_UINT32:
    case MAT_C_INT64:
    case MAT_C_UINT64: return "an integer array";
    default: return "an unsupported MATLAB class";
    }
}

/* Read `name` whole; a clear message when it is missing or unreadable. */
static int read_var(rt_mat_reader *r, const char *name, matvar_t **out, rt_err *e)
{
    *out = NULL;
    if (!r) return rt_err_set(e, ROTYRE_E_ARG, "mat file: no reader (NULL)");
    if (!name) return rt_err_set(e, ROTYRE_E_ARG, "%s: no variable name (NULL)", r->path);
    matvar_t *v = Mat_VarRead(r->mat, name);
    if (!v) {
        int there = rt_mat_has(r, name);
        return rt_err_set(e, ROTYRE_E_INPUT,
                          there ? "%s: variable '%s' cannot be read (damaged file?)" : "%s: no variable '%s'", r->path,
                          name);
    }
    if (v->rank != 2) {
        int rank = v->rank;
        Mat_VarFree(v);
        return rt_err_set(e, ROTYRE_E_INPUT, "%s: '%s' has %d dimensions, expected 2", r->path, name, rank);
    }
    if (v->dims[0] > INT_MAX || v->dims[1] > INT_MAX || (v->dims[0] && v->dims[1] > SIZE_MAX / v->dims[0])) {
        Mat_VarFree(v);
        return rt_err_set(e, ROTYRE_E_INPUT, "%s: '%s' is too large", r->path, name);
    }
    *out = v;
    return ROTYRE_OK;
}

static int wrong_class(rt_mat_reader *r, const char *name, matvar_t *v, const char *want, rt_err *e)
{
    int st = rt_err_set(e, ROTYRE_E_INPUT, "%s: '%s' is %s, expected %s", r->path, name, class_name(v), want);
    Mat_VarFree(v);
    return st;
}

void rt_mat_csc_free(rt_mat_csc *m)
{
    if (!m) return;
    free(m->colptr);
    free(m->rowidx);
    free(m->val);
    memset(m, 0, sizeof *m);
}

int rt_mat_read_sparse(rt_mat_reader *r, const char *name, rt_mat_csc *m, rt_err *e)
{
    if (!m) return rt_err_set(e, ROTYRE_E_ARG, "mat file: no output matrix (NULL)");
    memset(m, 0, sizeof *m);
    matvar_t *v;
    int st = read_var(r, name, &v, e);
    if (st) return st;
    if (v->class_type != MAT_C_SPARSE || v->isComplex || v->isLogical || v->data_type != MAT_T_DOUBLE)
        return wrong_class(r, name, v, "a real sparse double matrix", e);
    int nrows = (int)v->dims[0], ncols = (int)v->dims[1];
    const mat_sparse_t *sp = v->data;
    const char *bad = NULL;
    if (!sp || !sp->jc || sp->njc != (mat_uint32_t)ncols + 1u) bad = "column pointers missing or of the wrong length";
    int64_t nnz = bad ? 0 : sp->jc[ncols];
    if (!bad && sp->jc[0] != 0) bad = "first column pointer is not 0";
    for (int j = 0; !bad && j < ncols; ++j)
        if (sp->jc[j + 1] < sp->jc[j]) bad = "column pointers decrease";
    if (!bad && nnz > 0 && (!sp->ir || !sp->data || sp->nir < nnz || sp->ndata < nnz))
        bad = "fewer row indices or values than the column pointers say";
    for (int j = 0; !bad && j < ncols; ++j)
        for (int64_t k = sp->jc[j]; !bad && k < sp->jc[j + 1]; ++k) {
            if (sp->ir[k] >= (mat_uint32_t)nrows)
                bad = "a row index is out of range";
            else if (k > sp->jc[j] && sp->ir[k] <= sp->ir[k - 1])
                bad = "row indices not strictly increasing in a column";
        }
    if (bad) {
        st = rt_err_set(e, ROTYRE_E_INPUT, "%s: sparse '%s' is damaged: %s", r->path, name, bad);
        Mat_VarFree(v);
        return st;
    }
    m->colptr = malloc(((size_t)ncols + 1u) * sizeof *m->colptr);
    m->rowidx = malloc((size_t)(nnz > 0 ? nnz : 1) * sizeof *m->rowidx);
    m->val = malloc((size_t)(nnz > 0 ? nnz : 1) * sizeof *m->val);
    if (!m->colptr || !m->rowidx || !m->val) {
        rt_mat_csc_free(m);
        Mat_VarFree(v);
        return rt_err_set(e, ROTYRE_E_NOMEM, "%s: sparse '%s': out of memory", r->path, name);
    }
    m->nrows = nrows;
    m->ncols = ncols;
    for (int j = 0; j <= ncols; ++j) m->colptr[j] = sp->jc[j];
    for (int64_t k = 0; k < nnz; ++k) m->rowidx[k] = sp->ir[k];
    if (nnz > 0) memcpy(m->val, sp->data, (size_t)nnz * sizeof *m->val);
    Mat_VarFree(v);
    return ROTYRE_OK;
}

/* Shared by the real and complex dense readers. */
static int read_double(rt_mat_reader *r, const char *name, int want_complex, int *nrows, int *ncols, double **re,
                       double complex **z, rt_err *e)
{
    matvar_t *v;
    int st = read_var(r, name, &v, e);
    if (st) return st;
    if (v->class_type != MAT_C_DOUBLE || v->data_type != MAT_T_DOUBLE || (v->isComplex && !want_complex))
        return wrong_class(r, name, v, want_complex ? "a double matrix" : "a real double matrix", e);
    size_t n = v->dims[0] * v->dims[1];
    const double *vr = NULL, *vi = NULL;
    if (v->isComplex) {
        const mat_complex_split_t *c = v->data;
        if (c) {
            vr = c->Re;
            vi = c->Im;
        }
    } else {
        vr = v->data;
    }
    if (n > 0 && (!vr || (v->isComplex && !vi))) {
        Mat_VarFree(v);
        return rt_err_set(e, ROTYRE_E_INPUT, "%s: '%s' has no data (damaged file?)", r->path, name);
    }
    if (want_complex) {
        double complex *out = malloc((n ? n : 1) * sizeof *out);
        if (!out) goto nomem;
        for (size_t i = 0; i < n; ++i) out[i] = CMPLX(vr[i], vi ? vi[i] : 0.0);
        *z = out;
    } else {
        double *out = malloc((n ? n : 1) * sizeof *out);
        if (!out) goto nomem;
        if (n) memcpy(out, vr, n * sizeof *out);
        *re = out;
    }
    *nrows = (int)v->dims[0];
    *ncols = (int)v->dims[1];
    Mat_VarFree(v);
    return ROTYRE_OK;
nomem:
    Mat_VarFree(v);
    return rt_err_set(e, ROTYRE_E_NOMEM, "%s: '%s': out of memory", r->path, name);
}

int rt_mat_read_dense(rt_mat_reader *r, const char *name, int *nrows, int *ncols, double **colmajor, rt_err *e)
{
    if (!nrows || !ncols || !colmajor) return rt_err_set(e, ROTYRE_E_ARG, "mat file: NULL output");
    *colmajor = NULL;
    return read_double(r, name, 0, nrows, ncols, colmajor, NULL, e);
}

int rt_mat_read_dense_complex(rt_mat_reader *r, const char *name, int *nrows, int *ncols, double complex **colmajor,
                              rt_err *e)
{
    if (!nrows || !ncols || !colmajor) return rt_err_set(e, ROTYRE_E_ARG, "mat file: NULL output");
    *colmajor = NULL;
    return read_double(r, name, 1, nrows, ncols, NULL, colmajor, e);
}

/* Append code point c as UTF-8. */
static size_t put_utf8(char *o, uint32_t c)
{
    if (c < 0x80) {
        o[0] = (char)c;
        return 1;
    }
    if (c < 0x800) {
        o[0] = (char)(0xc0 | (c >> 6));
        o[1] = (char)(0x80 | (c & 0x3f));
        return 2;
    }
    if (c < 0x10000) {
        o[0] = (char)(0xe0 | (c >> 12));
        o[1] = (char)(0x80 | ((c >> 6) & 0x3f));
        o[2] = (char)(0x80 | (c & 0x3f));
        return 3;
    }
    o[0] = (char)(0xf0 | (c >> 18));
    o[1] = (char)(0x80 | ((c >> 12) & 0x3f));
    o[2] = (char)(0x80 | ((c >> 6) & 0x3f));
    o[3] = (char)(0x80 | (c & 0x3f));
    return 4;
}

/* A char row vector as a malloc'd UTF-8 string; NULL with *why set when it is not one. */
static char *char_text(const matvar_t *v, const char **why)
{
    *why = NULL;
    if (v->class_type != MAT_C_CHAR) {
        *why = "not a char array";
        return NULL;
    }
    if (v->rank != 2 || (v->dims[0] > 1 && v->dims[1] > 0)) {
        *why = "not a char row vector";
        return NULL;
    }
    size_t n = v->dims[0] * v->dims[1];
    if (n > (SIZE_MAX - 1) / 4) {
        *why = "too long";
        return NULL;
    }
    char *s = malloc(4 * n + 1), *o = s;
    if (!s) {
        *why = "out of memory";
        return NULL;
    }
    if (n && !v->data) *why = "no data";
    switch (v->data_type) {
    case MAT_T_UINT8:
    case MAT_T_INT8:
    case MAT_T_UTF8:
        for (size_t i = 0; !*why && i < n; ++i) *o++ = ((const char *)v->data)[i];
        break;
    case MAT_T_UINT16:
    case MAT_T_INT16:
    case MAT_T_UTF16: {
        const uint16_t *u = v->data;
        for (size_t i = 0; !*why && i < n; ++i) {
            uint32_t c = u[i];
            if (c >= 0xd800 && c < 0xdc00 && i + 1 < n && u[i + 1] >= 0xdc00 && u[i + 1] < 0xe000) {
                c = 0x10000 + ((c - 0xd800) << 10) + (u[i + 1] - 0xdc00u);
                ++i;
            } else if (c >= 0xd800 && c < 0xe000) {
                *why = "broken UTF-16 text";
                break;
            }
            o += put_utf8(o, c);
        }
        break;
    }
    default: *why = "text in an unsupported encoding";
    }
    if (!*why && memchr(s, 0, (size_t)(o - s))) *why = "text with a NUL character";
    if (*why) {
        free(s);
        return NULL;
    }
    *o = '\0';
    return s;
}

int rt_mat_read_string(rt_mat_reader *r, const char *name, char **s, rt_err *e)
{
    if (!s) return rt_err_set(e, ROTYRE_E_ARG, "mat file: NULL output");
    *s = NULL;
    matvar_t *v;
    int st = read_var(r, name, &v, e);
    if (st) return st;
    if (v->class_type != MAT_C_CHAR) return wrong_class(r, name, v, "a char row vector", e);
    const char *why;
    *s = char_text(v, &why);
    Mat_VarFree(v);
    if (!*s) return rt_err_set(e, ROTYRE_E_INPUT, "%s: '%s': %s", r->path, name, why);
    return ROTYRE_OK;
}

void rt_mat_strings_free(int n, char **s)
{
    if (!s) return;
    for (int i = 0; i < n; ++i) free(s[i]);
    free(s);
}

int rt_mat_read_strings(rt_mat_reader *r, const char *name, int *n, char ***s, rt_err *e)
{
    if (!n || !s) return rt_err_set(e, ROTYRE_E_ARG, "mat file: NULL output");
    *n = 0;
    *s = NULL;
    matvar_t *v;
    int st = read_var(r, name, &v, e);
    if (st) return st;
    if (v->class_type != MAT_C_CELL) return wrong_class(r, name, v, "a cell array of char row vectors", e);
    size_t cnt = v->dims[0] * v->dims[1];
    if (v->dims[0] > 1 && v->dims[1] > 1) {
        st = rt_err_set(e, ROTYRE_E_INPUT, "%s: '%s' is a %zu x %zu cell array, expected a vector", r->path, name,
                        v->dims[0], v->dims[1]);
        Mat_VarFree(v);
        return st;
    }
    char **out = calloc(cnt ? cnt : 1, sizeof *out);
    if (!out) {
        Mat_VarFree(v);
        return rt_err_set(e, ROTYRE_E_NOMEM, "%s: '%s': out of memory", r->path, name);
    }
    for (size_t i = 0; i < cnt; ++i) {
        matvar_t *c = Mat_VarGetCell(v, (int)i);
        const char *why = "missing";
        out[i] = c ? char_text(c, &why) : NULL;
        if (!out[i]) {
            st = rt_err_set(e, ROTYRE_E_INPUT, "%s: '%s': entry %zu: %s", r->path, name, i + 1, why);
            rt_mat_strings_free((int)i, out);
            Mat_VarFree(v);
            return st;
        }
    }
    Mat_VarFree(v);
    *n = (int)cnt;
    *s = out;
    return ROTYRE_OK;
}

/* The field of a 1 x 1 struct as a real double scalar. */
static int scalar_field(rt_mat_reader *r, const char *name, const char *field, matvar_t *fv, double *value, rt_err *e)
{
    if (!fv || fv->class_type != MAT_C_DOUBLE || fv->data_type != MAT_T_DOUBLE || fv->isComplex || fv->rank != 2 ||
        fv->dims[0] != 1 || fv->dims[1] != 1 || !fv->data)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s: '%s.%s' is not a real double scalar", r->path, name, field);
    *value = *(const double *)fv->data;
    return ROTYRE_OK;
}

static int read_struct(rt_mat_reader *r, const char *name, matvar_t **out, rt_err *e)
{
    int st = read_var(r, name, out, e);
    if (st) return st;
    matvar_t *v = *out;
    if (v->class_type != MAT_C_STRUCT) {
        *out = NULL;
        return wrong_class(r, name, v, "a 1 x 1 struct", e);
    }
    if (v->dims[0] != 1 || v->dims[1] != 1) {
        *out = NULL;
        st = rt_err_set(e, ROTYRE_E_INPUT, "%s: '%s' is a %zu x %zu struct array, expected 1 x 1", r->path, name,
                        v->dims[0], v->dims[1]);
        Mat_VarFree(v);
        return st;
    }
    return ROTYRE_OK;
}

int rt_mat_read_struct_scalars(rt_mat_reader *r, const char *name, int *n, char ***fields, double **values, rt_err *e)
{
    if (!n || !fields || !values) return rt_err_set(e, ROTYRE_E_ARG, "mat file: NULL output");
    *n = 0;
    *fields = NULL;
    *values = NULL;
    matvar_t *v;
    int st = read_struct(r, name, &v, e);
    if (st) return st;
    unsigned nf = Mat_VarGetNumberOfFields(v);
    char *const *fn = Mat_VarGetStructFieldnames(v);
    char **fo = calloc(nf ? nf : 1, sizeof *fo);
    double *vo = malloc((nf ? nf : 1) * sizeof *vo);
    if (!fo || !vo) {
        st = rt_err_set(e, ROTYRE_E_NOMEM, "%s: '%s': out of memory", r->path, name);
        goto fail;
    }
    for (unsigned i = 0; i < nf; ++i) {
        const char *fname = fn && fn[i] ? fn[i] : "?";
        if ((st = scalar_field(r, name, fname, Mat_VarGetStructFieldByIndex(v, i, 0), &vo[i], e))) goto fail;
        if (!(fo[i] = strdup(fname))) {
            st = rt_err_set(e, ROTYRE_E_NOMEM, "%s: '%s': out of memory", r->path, name);
            goto fail;
        }
    }
    Mat_VarFree(v);
    *n = (int)nf;
    *fields = fo;
    *values = vo;
    return ROTYRE_OK;
fail:
    rt_mat_strings_free((int)nf, fo);
    free(vo);
    Mat_VarFree(v);
    return st;
}

int rt_mat_read_struct_field(rt_mat_reader *r, const char *name, const char *field, double *value, rt_err *e)
{
    if (!field || !value) return rt_err_set(e, ROTYRE_E_ARG, "mat file: NULL field or output");
    matvar_t *v;
    int st = read_struct(r, name, &v, e);
    if (st) return st;
    matvar_t *fv = Mat_VarGetStructFieldByName(v, field, 0);
    if (!fv)
        st = rt_err_set(e, ROTYRE_E_INPUT, "%s: struct '%s' has no field '%s'", r->path, name, field);
    else
        st = scalar_field(r, name, field, fv, value, e);
    Mat_VarFree(v);
    return st;
}

/* ------------------------------------------------------------------ model.mat */

static int check_csc_size(const char *path, const char *what, const rt_mat_csc_view *m, int nrows, int ncols, rt_err *e)
{
    if (m->nrows != nrows || m->ncols != ncols)
        return rt_err_set(e, ROTYRE_E_ARG, "%s: %s is %d x %d, expected %d x %d", path, what, m->nrows, m->ncols, nrows,
                          ncols);
    return ROTYRE_OK;
}

int rt_mat_write_linear_model(const char *path, const rt_mat_linear_model *m, rt_err *e)
{
    if (!m) return rt_err_set(e, ROTYRE_E_ARG, "linear model file: no model (NULL)");
    const char *p = path ? path : "(no path)";
    if (m->nx < 0 || m->nu < 0 || m->ny < 0 || m->nop < 0)
        return rt_err_set(e, ROTYRE_E_ARG, "%s: negative model size", p);
    int st;
    if ((st = check_csc_size(p, "A", &m->A, m->nx, m->nx, e)) ||
        (st = check_csc_size(p, "B", &m->B, m->nx, m->nu, e)) ||
        (st = check_csc_size(p, "Bp", &m->Bp, m->nx, m->nu, e)) ||
        (st = check_csc_size(p, "C", &m->C, m->ny, m->nx, e)) ||
        (st = check_csc_size(p, "D", &m->D, m->ny, m->nu, e)) ||
        (st = check_csc_size(p, "Dp", &m->Dp, m->ny, m->nu, e)))
        return st;
    rt_mat_file *f;
    if ((st = rt_mat_open(&f, path, e))) return st;
    const struct {
        const char *name;
        const rt_mat_csc_view *m;
    } mats[6] = {{"A", &m->A}, {"B", &m->B}, {"Bp", &m->Bp}, {"C", &m->C}, {"D", &m->D}, {"Dp", &m->Dp}};
    /* each call is skipped once one failed; rt_mat_close then reports the first failure */
    rt_mat_string(f, "rotyre_format", RT_MAT_LINEAR_MODEL_FORMAT, e);
    for (int i = 0; i < 6; ++i)
        if (rt_mat_sparse(f, mats[i].name, mats[i].m->nrows, mats[i].m->ncols, mats[i].m->colptr, mats[i].m->rowidx,
                          mats[i].m->val, e))
            break;
    if (!f->status) rt_mat_strings(f, "state_names", m->nx, m->state_names, e);
    if (!f->status) rt_mat_strings(f, "input_names", m->nu, m->input_names, e);
    if (!f->status) rt_mat_strings(f, "output_names", m->ny, m->output_names, e);
    if (!f->status) rt_mat_dense(f, "x0", m->nx, 1, m->x0, e);
    if (!f->status) rt_mat_dense(f, "y0", m->ny, 1, m->y0, e);
    if (!f->status) rt_mat_struct_scalars(f, "operating_point", m->nop, m->op_fields, m->op_values, e);
    if (!f->status && m->tyre_file) rt_mat_string(f, "tyre_file", m->tyre_file, e);
    return rt_mat_close(f, e);
}
