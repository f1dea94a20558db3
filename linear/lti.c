/* Sparse matrices of the linear model (docs/theory.md §17). */
#include "lti.h"

#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"

int rt_csc_alloc(rt_csc *m, int nrows, int ncols, int64_t nnz, rt_err *e)
{
    memset(m, 0, sizeof *m);
    if (nrows < 0 || ncols < 0 || nnz < 0) return rt_err_set(e, ROTYRE_E_ARG, "sparse matrix: negative size");
    m->nrows = nrows, m->ncols = ncols;
    m->p = calloc((size_t)ncols + 1, sizeof *m->p);
    m->i = malloc((size_t)(nnz > 0 ? nnz : 1) * sizeof *m->i);
    m->x = malloc((size_t)(nnz > 0 ? nnz : 1) * sizeof *m->x);
    if (!m->p || !m->i || !m->x) {
        rt_csc_free(m);
        return rt_err_set(e, ROTYRE_E_NOMEM, "sparse matrix %d x %d (%lld entries): out of memory", nrows, ncols,
                          (long long)nnz);
    }
    return ROTYRE_OK;
}

void rt_csc_free(rt_csc *m)
{
    free(m->p), free(m->i), free(m->x);
    memset(m, 0, sizeof *m);
}

void rt_csc_gemv(const rt_csc *m, double alpha, const double *x, double *y)
{
    for (int c = 0; c < m->ncols; ++c) {
        const double xc = alpha * x[c];
        if (xc == 0.0) continue;
        for (int64_t q = m->p[c]; q < m->p[c + 1]; ++q) y[m->i[q]] += m->x[q] * xc;
    }
}

void rt_csc_gemv_t(const rt_csc *m, double alpha, const double *x, double *y)
{
    for (int c = 0; c < m->ncols; ++c) {
        double s = 0;
        for (int64_t q = m->p[c]; q < m->p[c + 1]; ++q) s += m->x[q] * x[m->i[q]];
        y[c] += alpha * s;
    }
}

int rt_csc_from_dense(rt_csc *m, int nrows, int ncols, const double *a, double drop, rt_err *e)
{
    int64_t nnz = 0;
    for (int64_t k = 0; k < (int64_t)nrows * ncols; ++k)
        if (a[k] != 0.0 && (drop <= 0 || a[k] > drop || a[k] < -drop)) ++nnz;
    int st = rt_csc_alloc(m, nrows, ncols, nnz, e);
    if (st) return st;
    int64_t q = 0;
    for (int c = 0; c < ncols; ++c) {
        m->p[c] = q;
        for (int r = 0; r < nrows; ++r) {
            const double v = a[(int64_t)c * nrows + r];
            if (v != 0.0 && (drop <= 0 || v > drop || v < -drop)) m->i[q] = r, m->x[q++] = v;
        }
    }
    m->p[ncols] = q;
    return ROTYRE_OK;
}

void rt_lti_free(rt_lti *s)
{
    rt_csc_free(&s->A), rt_csc_free(&s->B), rt_csc_free(&s->Bp);
    rt_csc_free(&s->C), rt_csc_free(&s->D), rt_csc_free(&s->Dp);
    memset(s, 0, sizeof *s);
}

static int check_one(const rt_csc *m, const char *name, int nrows, int ncols, rt_err *e)
{
    if (m->nrows != nrows || m->ncols != ncols)
        return rt_err_set(e, ROTYRE_E_ARG, "linear model: %s is %d x %d, expected %d x %d", name, m->nrows, m->ncols,
                          nrows, ncols);
    if (!m->p) return ncols == 0 ? ROTYRE_OK : rt_err_set(e, ROTYRE_E_ARG, "linear model: %s has no column pointers", name);
    if (m->p[0] != 0) return rt_err_set(e, ROTYRE_E_ARG, "linear model: %s: p[0] = %lld", name, (long long)m->p[0]);
    for (int c = 0; c < ncols; ++c) {
        if (m->p[c + 1] < m->p[c])
            return rt_err_set(e, ROTYRE_E_ARG, "linear model: %s: column pointers decrease at %d", name, c);
        for (int64_t q = m->p[c]; q < m->p[c + 1]; ++q)
            if (m->i[q] < 0 || m->i[q] >= nrows || (q > m->p[c] && m->i[q] <= m->i[q - 1]))
                return rt_err_set(e, ROTYRE_E_ARG, "linear model: %s: row index %lld in column %d out of order or range",
                                  name, (long long)m->i[q], c);
    }
    return ROTYRE_OK;
}

int rt_lti_check(const rt_lti *s, rt_err *e)
{
    if (s->nx < 0 || s->nu < 0 || s->ny < 0) return rt_err_set(e, ROTYRE_E_ARG, "linear model: negative sizes");
    int st = check_one(&s->A, "A", s->nx, s->nx, e);
    if (!st) st = check_one(&s->B, "B", s->nx, s->nu, e);
    if (!st) st = check_one(&s->Bp, "Bp", s->nx, s->nu, e);
    if (!st) st = check_one(&s->C, "C", s->ny, s->nx, e);
    if (!st) st = check_one(&s->D, "D", s->ny, s->nu, e);
    if (!st) st = check_one(&s->Dp, "Dp", s->ny, s->nu, e);
    return st;
}
