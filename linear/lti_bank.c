/* The mean of K linear systems as one parallel bank (linear/lti_bank.h, theory §18.3). */
#include "lti_bank.h"

#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"

/* blocks[k] placed at row offset roff[k] and column offset coff[k], scaled by scale */
static int csc_place(rt_csc *out, int nrows, int ncols, const rt_csc *const *blocks, int K, const int *roff,
                     const int *coff, double scale, rt_err *e)
{
    int64_t nnz = 0;
    for (int k = 0; k < K; ++k) nnz += blocks[k]->p[blocks[k]->ncols];
    int st = rt_csc_alloc(out, nrows, ncols, nnz, e);
    if (st) return st;
    /* the blocks sharing a column are stacked with increasing row offsets: rows stay sorted */
    int64_t w = 0;
    for (int c = 0; c < ncols; ++c) {
        out->p[c] = w;
        for (int k = 0; k < K; ++k) {
            const rt_csc *b = blocks[k];
            const int cb = c - coff[k];
            if (cb < 0 || cb >= b->ncols) continue;
            for (int64_t q = b->p[cb]; q < b->p[cb + 1]; ++q) out->i[w] = b->i[q] + roff[k], out->x[w++] = scale * b->x[q];
        }
    }
    out->p[ncols] = w;
    return ROTYRE_OK;
}

/* the mean of K matrices of one size, through a dense sum (D, Dp: ny x nu, small) */
static int csc_mean(rt_csc *out, const rt_csc *const *m, int K, rt_err *e)
{
    const int nr = m[0]->nrows, nc = m[0]->ncols;
    double *a = calloc((size_t)nr * nc + 1, sizeof *a);
    if (!a) return rt_err_set(e, ROTYRE_E_NOMEM, "system bank: out of memory");
    for (int k = 0; k < K; ++k)
        for (int c = 0; c < nc; ++c)
            for (int64_t q = m[k]->p[c]; q < m[k]->p[c + 1]; ++q) a[(size_t)c * nr + m[k]->i[q]] += m[k]->x[q] / K;
    const int st = rt_csc_from_dense(out, nr, nc, a, 0.0, e);
    free(a);
    return st;
}

int rt_lti_bank_mean(const rt_lti *const *s, int K, rt_lti *out, rt_err *e)
{
    memset(out, 0, sizeof *out);
    if (K < 1 || !s) return rt_err_set(e, ROTYRE_E_ARG, "system bank: %d systems", K);
    int nx = 0;
    for (int k = 0; k < K; ++k) {
        if (s[k]->nu != s[0]->nu || s[k]->ny != s[0]->ny)
            return rt_err_set(e, ROTYRE_E_ARG, "system bank: system %d has %d inputs and %d outputs, system 0 %d and %d", k,
                              s[k]->nu, s[k]->ny, s[0]->nu, s[0]->ny);
        nx += s[k]->nx;
    }
    const int nu = s[0]->nu, ny = s[0]->ny;
    int *off = malloc((size_t)K * sizeof *off), *zero = calloc((size_t)K, sizeof *zero);
    const rt_csc **b = malloc((size_t)K * sizeof *b);
    int st = off && zero && b ? ROTYRE_OK : rt_err_set(e, ROTYRE_E_NOMEM, "system bank: out of memory");
    if (!st) {
        off[0] = 0;
        for (int k = 1; k < K; ++k) off[k] = off[k - 1] + s[k - 1]->nx;
        out->nx = nx, out->nu = nu, out->ny = ny;
        for (int k = 0; k < K; ++k) b[k] = &s[k]->A;
        st = csc_place(&out->A, nx, nx, b, K, off, off, 1.0, e);
        for (int k = 0; k < K; ++k) b[k] = &s[k]->B;
        if (!st) st = csc_place(&out->B, nx, nu, b, K, off, zero, 1.0, e);
        for (int k = 0; k < K; ++k) b[k] = &s[k]->Bp;
        if (!st) st = csc_place(&out->Bp, nx, nu, b, K, off, zero, 1.0, e);
        for (int k = 0; k < K; ++k) b[k] = &s[k]->C;
        if (!st) st = csc_place(&out->C, ny, nx, b, K, zero, off, 1.0 / K, e);
        for (int k = 0; k < K; ++k) b[k] = &s[k]->D;
        if (!st) st = csc_mean(&out->D, b, K, e);
        for (int k = 0; k < K; ++k) b[k] = &s[k]->Dp;
        if (!st) st = csc_mean(&out->Dp, b, K, e);
    }
    if (st) rt_lti_free(out);
    free(off), free(zero), free(b);
    return st;
}

/* rows [r0, r0 + nr) and columns [c0, c0 + nc) of X, scaled; -1 when rows outside the range
 * hold entries in those columns and strict is set */
static int csc_block(const rt_csc *X, int r0, int nr, int c0, int nc, double scale, int strict, rt_csc *out, rt_err *e)
{
    int64_t nnz = 0;
    for (int c = c0; c < c0 + nc; ++c)
        for (int64_t q = X->p[c]; q < X->p[c + 1]; ++q) {
            const int r = (int)X->i[q];
            if (r >= r0 && r < r0 + nr) ++nnz;
            else if (strict) return -1;
        }
    int st = rt_csc_alloc(out, nr, nc, nnz, e);
    if (st) return st;
    int64_t w = 0;
    for (int c = 0; c < nc; ++c) {
        out->p[c] = w;
        for (int64_t q = X->p[c0 + c]; q < X->p[c0 + c + 1]; ++q) {
            const int r = (int)X->i[q];
            if (r >= r0 && r < r0 + nr) out->i[w] = r - r0, out->x[w++] = scale * X->x[q];
        }
    }
    out->p[nc] = w;
    return ROTYRE_OK;
}

int rt_lti_bank_member(const rt_lti *s, int K, int k, rt_lti *out, rt_err *e)
{
    memset(out, 0, sizeof *out);
    if (K < 1 || k < 0 || k >= K || s->nx % K)
        return rt_err_set(e, ROTYRE_E_ARG, "system bank: system %d of %d from %d states", k, K, s->nx);
    const int nb = s->nx / K, r0 = k * nb;
    out->nx = nb, out->nu = s->nu, out->ny = s->ny;
    int st = csc_block(&s->A, r0, nb, r0, nb, 1.0, 1, &out->A, e);
    if (st < 0) return rt_err_set(e, ROTYRE_E_ARG, "system bank: A is not block-diagonal in %d blocks", K);
    if (!st) st = csc_block(&s->B, r0, nb, 0, s->nu, 1.0, 0, &out->B, e);
    if (!st) st = csc_block(&s->Bp, r0, nb, 0, s->nu, 1.0, 0, &out->Bp, e);
    if (!st) st = csc_block(&s->C, 0, s->ny, r0, nb, (double)K, 0, &out->C, e);
    if (!st) st = csc_block(&s->D, 0, s->ny, 0, s->nu, 1.0, 0, &out->D, e);
    if (!st) st = csc_block(&s->Dp, 0, s->ny, 0, s->nu, 1.0, 0, &out->Dp, e);
    if (st) rt_lti_free(out);
    return st;
}
