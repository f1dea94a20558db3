/* The fast tyre's basis and operating point on disk (docs/theory.md §19.8). */
#include "fast_cache.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rotyre/rotyre.h"

#define MAGIC "rotyre fast tyre"
#define FORMAT 1

uint64_t rt_fast_key_add(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 0x100000001b3ULL;
    return h;
}

/* one array: a 4-character tag, its element count and size, the elements */
static int put(FILE *f, const char *tag, const void *p, int64_t n, int size)
{
    if (fwrite(tag, 1, 4, f) != 4 || fwrite(&n, sizeof n, 1, f) != 1 || fwrite(&size, sizeof size, 1, f) != 1) return -1;
    return n > 0 && fwrite(p, (size_t)size, (size_t)n, f) != (size_t)n ? -1 : 0;
}

/* the array of tag with exactly n elements of size in a new allocation (NULL when n is 0);
 * *st: 0, -1 (not that array), -2 (out of memory) */
static void *get(FILE *f, const char *tag, int64_t n, int size, int *st)
{
    char t[4];
    int64_t cnt;
    int sz;
    *st = -1;
    if (fread(t, 1, 4, f) != 4 || memcmp(t, tag, 4) || fread(&cnt, sizeof cnt, 1, f) != 1 || fread(&sz, sizeof sz, 1, f) != 1 ||
        cnt != n || sz != size)
        return NULL;
    *st = 0;
    if (n == 0) return NULL;
    void *p = malloc((size_t)n * (size_t)size);
    if (!p) {
        *st = -2;
        return NULL;
    }
    if (fread(p, (size_t)size, (size_t)n, f) != (size_t)n) {
        free(p);
        *st = -1;
        return NULL;
    }
    return p;
}

/* a fixed-size member (no allocation) */
static int get_fixed(FILE *f, const char *tag, void *dst, int64_t n, int size)
{
    int st;
    void *p = get(f, tag, n, size, &st);
    if (!st && n > 0) memcpy(dst, p, (size_t)n * (size_t)size);
    free(p);
    return st;
}

typedef struct dims {
    int nx, m, nall, nact, nnode, nstatic, nr, N, has_tn, nt;
} dims;

int rt_fast_cache_save(const char *path, uint64_t key, const rt_fast_basis *B, const rt_fast_op *O, rt_err *e)
{
    char tmp[4200];
    if (snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid()) >= (int)sizeof tmp)
        return rt_err_set(e, ROTYRE_E_ARG, "fast cache: path too long: %s", path);
    FILE *f = fopen(tmp, "wb");
    if (!f) return rt_err_set(e, ROTYRE_E_IO, "fast cache: cannot write %s: %s", tmp, strerror(errno));
    const int na2 = 2 * B->nact;
    const dims d = {B->nx, B->m, B->nall, B->nact, B->nnode, B->nstatic, O->nr, O->N, O->tn != NULL, O->tp[na2]};
    const int64_t mm = (int64_t)B->m * B->m, NN = (int64_t)O->N * O->N, nall3 = 3 * (int64_t)B->nall;
    const int format = FORMAT;
    const double bscal[4] = {B->axle_height, B->load, B->build_s, O->omega0};
    int bad = fwrite(MAGIC, 1, sizeof MAGIC, f) != sizeof MAGIC;
    bad |= put(f, "FORM", &format, 1, sizeof format) | put(f, "KEY ", &key, 1, sizeof key) | put(f, "DIMS", &d, 1, sizeof d);
    /* the basis itself is not kept: the model needs its rows at the active nodes only (and
     * building another operating point needs the build) */
    bad |= put(f, "PHI ", NULL, 0, 8) | put(f, "KR  ", B->kr, mm, 8) | put(f, "CR  ", B->cr, mm, 8);
    bad |= put(f, "KC  ", B->kc, mm, 8) | put(f, "CC  ", B->cc, mm, 8) | put(f, "BX0 ", B->x0, nall3, 8);
    bad |= put(f, "BF0 ", B->f0, nall3, 8) | put(f, "SP0 ", B->spindle0, 6, 8) | put(f, "SX  ", B->sx, 6 * (int64_t)B->m, 8);
    bad |= put(f, "SV  ", B->sv, 6 * (int64_t)B->m, 8) | put(f, "ACT ", B->act, B->nact, sizeof(int));
    bad |= put(f, "NODE", B->node, B->nnode, sizeof(int)) | put(f, "PHIN", B->phin, 3 * (int64_t)B->nnode * B->m, 8);
    bad |= put(f, "PTCH", B->pitch, 2, 8) | put(f, "CNTR", B->centre, 3, 8) | put(f, "PIN ", B->pin, 6 * (int64_t)B->m, 8);
    bad |= put(f, "SCAL", bscal, 4, 8);
    bad |= put(f, "A   ", O->A, NN, 8) | put(f, "AC  ", O->Ac, NN, 8) | put(f, "OX0 ", O->x0, nall3, 8);
    bad |= put(f, "OV0 ", O->v0, nall3, 8) | put(f, "OF0 ", O->f0, nall3, 8) | put(f, "ZB0 ", O->zb0, na2, 8);
    bad |= put(f, "OUT0", O->out0, 6, 8) | put(f, "OCTR", O->centre, 3, 8) | put(f, "C   ", O->C, 6 * (int64_t)O->N, 8);
    bad |= put(f, "TN  ", O->tn, d.has_tn ? 3 * (int64_t)B->nnode * B->m : 0, 8) | put(f, "SPD ", &O->speed, 1, 8);
    bad |= put(f, "RVEL", O->road_vel, 3, 8) | put(f, "TP  ", O->tp, na2 + 1, sizeof(int));
    bad |= put(f, "TI  ", O->ti, d.nt, sizeof(int)) | put(f, "TW  ", O->tw, d.nt, 8) | put(f, "TC  ", O->tc, na2, 8);
    bad |= put(f, "END ", &key, 1, sizeof key);
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path)) {
        const int err = errno;
        remove(tmp);
        return rt_err_set(e, ROTYRE_E_IO, "fast cache: writing %s failed: %s", path, strerror(err));
    }
    return ROTYRE_OK;
}

int rt_fast_cache_load(const char *path, uint64_t key, rt_fast_basis *B, rt_fast_op *O, rt_err *e)
{
    memset(B, 0, sizeof *B), memset(O, 0, sizeof *O);
    FILE *f = fopen(path, "rb");
    if (!f) return rt_err_set(e, ROTYRE_E_IO, "fast cache: cannot read %s: %s", path, strerror(errno));
    char magic[sizeof MAGIC];
    int format = 0, st = 0;
    uint64_t k = 0, kend = 0;
    dims d;
    memset(&d, 0, sizeof d);
    if (fread(magic, 1, sizeof magic, f) != sizeof magic || memcmp(magic, MAGIC, sizeof magic)) st = -1;
    if (!st) st = get_fixed(f, "FORM", &format, 1, sizeof format);
    if (!st && format != FORMAT) st = -1;
    if (!st) st = get_fixed(f, "KEY ", &k, 1, sizeof k);
    if (!st && k != key) {
        fclose(f);
        return rt_err_set(e, ROTYRE_E_INPUT, "fast cache %s: built from another tyre file or options (key %016llx, "
                          "wanted %016llx)", path, (unsigned long long)k, (unsigned long long)key);
    }
    if (!st) st = get_fixed(f, "DIMS", &d, 1, sizeof d);
    if (!st && (d.nx < 1 || d.m < 1 || d.nall < 1 || d.nact < 1 || d.nnode < 1 || d.nr < 0 || d.nr > 1 ||
                d.N != 2 * d.m + d.nr || d.nt < 0 || d.nt > 10 * d.nact))
        st = -1;
    const int64_t mm = (int64_t)d.m * d.m, NN = (int64_t)d.N * d.N, nall3 = 3 * (int64_t)d.nall, na2 = 2 * (int64_t)d.nact;
    double bscal[4] = {0, 0, 0, 0};
    B->nx = d.nx, B->m = d.m, B->nall = d.nall, B->nact = d.nact, B->nnode = d.nnode, B->nstatic = d.nstatic;
#define GET(tag, ptr, n, size) \
    if (!st) ptr = get(f, tag, n, size, &st)
    GET("PHI ", B->phi, 0, 8);
    GET("KR  ", B->kr, mm, 8);
    GET("CR  ", B->cr, mm, 8);
    GET("KC  ", B->kc, mm, 8);
    GET("CC  ", B->cc, mm, 8);
    GET("BX0 ", B->x0, nall3, 8);
    GET("BF0 ", B->f0, nall3, 8);
    if (!st) st = get_fixed(f, "SP0 ", B->spindle0, 6, 8);
    GET("SX  ", B->sx, 6 * (int64_t)d.m, 8);
    GET("SV  ", B->sv, 6 * (int64_t)d.m, 8);
    GET("ACT ", B->act, d.nact, sizeof(int));
    GET("NODE", B->node, d.nnode, sizeof(int));
    GET("PHIN", B->phin, 3 * (int64_t)d.nnode * d.m, 8);
    if (!st) st = get_fixed(f, "PTCH", B->pitch, 2, 8);
    if (!st) st = get_fixed(f, "CNTR", B->centre, 3, 8);
    GET("PIN ", B->pin, 6 * (int64_t)d.m, 8);
    if (!st) st = get_fixed(f, "SCAL", bscal, 4, 8);
    B->axle_height = bscal[0], B->load = bscal[1], B->build_s = bscal[2];
    O->B = B, O->m = d.m, O->nr = d.nr, O->N = d.N, O->omega0 = bscal[3];
    GET("A   ", O->A, NN, 8);
    GET("AC  ", O->Ac, NN, 8);
    GET("OX0 ", O->x0, nall3, 8);
    GET("OV0 ", O->v0, nall3, 8);
    GET("OF0 ", O->f0, nall3, 8);
    GET("ZB0 ", O->zb0, na2, 8);
    if (!st) st = get_fixed(f, "OUT0", O->out0, 6, 8);
    if (!st) st = get_fixed(f, "OCTR", O->centre, 3, 8);
    GET("C   ", O->C, 6 * (int64_t)d.N, 8);
    GET("TN  ", O->tn, d.has_tn ? 3 * (int64_t)d.nnode * d.m : 0, 8);
    if (!st) st = get_fixed(f, "SPD ", &O->speed, 1, 8);
    if (!st) st = get_fixed(f, "RVEL", O->road_vel, 3, 8);
    GET("TP  ", O->tp, na2 + 1, sizeof(int));
    GET("TI  ", O->ti, d.nt, sizeof(int));
    GET("TW  ", O->tw, d.nt, 8);
    GET("TC  ", O->tc, na2, 8);
#undef GET
    if (!st) st = get_fixed(f, "END ", &kend, 1, sizeof kend);
    if (!st && kend != key) st = -1;
    /* indices in range: a damaged file must not index out of the mesh */
    for (int a = 0; !st && a < d.nact; ++a) st = B->act[a] < 0 ? -1 : 0;
    for (int a = 0; !st && a < d.nnode; ++a) st = B->node[a] < 0 || B->node[a] >= d.nall ? -1 : 0;
    if (!st && (O->tp[0] != 0 || O->tp[na2] != d.nt)) st = -1;
    for (int64_t r = 0; !st && r < na2; ++r) st = O->tp[r] > O->tp[r + 1] ? -1 : 0;
    for (int q = 0; !st && q < d.nt; ++q) st = O->ti[q] < 0 || O->ti[q] >= na2 ? -1 : 0;
    fclose(f);
    if (st) {
        rt_fast_basis_free(B);
        rt_fast_op_free(O);
        if (st == -2) return rt_err_set(e, ROTYRE_E_NOMEM, "fast cache %s: out of memory", path);
        return rt_err_set(e, ROTYRE_E_INPUT, "fast cache %s: not a fast tyre of this rotyre, or damaged", path);
    }
    return ROTYRE_OK;
}
