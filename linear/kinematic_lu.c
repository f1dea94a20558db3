/* LU of A - sigma I with the velocities eliminated (docs/theory.md §15.4). */
#include "kinematic_lu.h"

#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"

/* reduced index of a column of W (every column but the velocities) and its column in A */
static inline int64_t wcol(const rt_kin_lu *K, int64_t w) { return w < K->nk ? w : w + K->nk; }
/* reduced index of a row of R (every row but the kinematic ones), r >= nk */
static inline int64_t rrow(const rt_kin_lu *K, int64_t r) { return r - K->nk; }

/* rows k < nk each hold one entry in the columns nk .. 2 nk - 1, at nk + k, in (0.5, 2) */
static int is_kinematic(int64_t nk, const int64_t *Ap, const int64_t *Ai, const double *Ax)
{
    for (int64_t k = 0; k < nk; ++k) {
        const int64_t col = nk + k;
        int64_t seen = 0;
        for (int64_t q = Ap[col]; q < Ap[col + 1] && Ai[q] < nk; ++q) {
            if (Ai[q] != k || !(Ax[q] > 0.5 && Ax[q] < 2.0)) return 0;
            ++seen;
        }
        if (seen != 1) return 0;
    }
    return 1;
}

int64_t rt_kin_lu_detect(int64_t n, const int64_t *Ap, const int64_t *Ai, const double *Ax)
{
    /* candidates: A[0, c] in (0.5, 2) with 0 < c <= n / 2, the largest valid one */
    for (int64_t c = n / 2; c >= 1; --c)
        if (Ap[c] < Ap[c + 1] && Ai[Ap[c]] == 0 && Ax[Ap[c]] > 0.5 && Ax[Ap[c]] < 2.0 && is_kinematic(c, Ap, Ai, Ax))
            return c;
    return 0;
}

int64_t rt_kin_lu_rows(int64_t n, const int64_t *Ap, const int64_t *Ai, const double *Ax)
{
    const char *v = getenv("ROTYRE_EULER_LU");
    return v && !strcmp(v, "full") ? 0 : rt_kin_lu_detect(n, Ap, Ai, Ax);
}

void rt_kin_lu_init(rt_kin_lu *K)
{
    memset(K, 0, sizeof *K);
    rt_lu_init(&K->lu);
    K->refine = 1;
}

static void drop_pattern(rt_kin_lu *K)
{
    rt_lu_free(&K->lu);
    free(K->Sp), free(K->Si), free(K->S0), free(K->S1), free(K->S2), free(K->Sx), free(K->dpos), free(K->w);
    free(K->inv_d), free(K->w2);
    K->Sp = K->Si = K->dpos = NULL;
    K->S0 = K->S1 = K->S2 = K->Sx = K->w = K->w2 = K->inv_d = NULL;
    K->have_lu = 0;
}

void rt_kin_lu_free(rt_kin_lu *K)
{
    drop_pattern(K);
    memset(K, 0, sizeof *K);
}

static int cmp_i64(const void *a, const void *b)
{
    const int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

/* the rows of reduced column w of S: A's column in R, the kinematic rows' velocity columns, and
 * for a position its own velocity column; the diagonal. Marked in mark[], listed in list[]. */
static int64_t column_rows(const rt_kin_lu *K, int64_t w, char *mark, int64_t *list)
{
    const int64_t nk = K->nk, c = wcol(K, w);
    int64_t m = 0;
#define ADD(r)                                                                                                         \
    do {                                                                                                               \
        const int64_t r_ = (r);                                                                                        \
        if (!mark[r_]) mark[r_] = 1, list[m++] = r_;                                                                   \
    } while (0)
    ADD(w);
    for (int64_t q = K->Ap[c]; q < K->Ap[c + 1]; ++q) {
        const int64_t r = K->Ai[q];
        if (r >= nk) {
            ADD(rrow(K, r));
            continue;
        }
        ADD(r); /* S1: E A_XW puts row r of A_XW on reduced row r */
        for (int64_t p = K->Ap[nk + r]; p < K->Ap[nk + r + 1]; ++p)
            if (K->Ai[p] >= nk) ADD(rrow(K, K->Ai[p])); /* S0: A_RV A_XW */
    }
    if (w < nk)
        for (int64_t p = K->Ap[nk + w]; p < K->Ap[nk + w + 1]; ++p)
            if (K->Ai[p] >= nk) ADD(rrow(K, K->Ai[p])); /* S1: A_RV E */
#undef ADD
    return m;
}

static int build_pattern(rt_kin_lu *K, rt_err *e)
{
    const int64_t nr = K->nr;
    char *mark = calloc((size_t)nr, 1);
    int64_t *list = malloc((size_t)nr * sizeof *list);
    K->Sp = malloc(((size_t)nr + 1) * sizeof *K->Sp);
    K->dpos = malloc((size_t)nr * sizeof *K->dpos);
    K->w = malloc(8 * (size_t)K->n * sizeof *K->w); /* a solve's vectors; the scatter map */
    K->w2 = malloc(8 * (size_t)K->n * sizeof *K->w2); /* the refinement's vectors */
    int64_t cap = 2 * (K->Ap[K->n] + nr), nnz = 0;
    K->Si = malloc((size_t)cap * sizeof *K->Si);
    int st = ROTYRE_OK;
    if (!mark || !list || !K->Sp || !K->dpos || !K->w || !K->w2 || !K->Si) {
        st = rt_err_set(e, ROTYRE_E_NOMEM, "kinematic LU (n = %lld): out of memory", (long long)K->n);
        goto done;
    }
    for (int64_t w = 0; w < nr; ++w) {
        K->Sp[w] = nnz;
        const int64_t m = column_rows(K, w, mark, list);
        qsort(list, (size_t)m, sizeof *list, cmp_i64);
        if (nnz + m > cap) {
            cap = 2 * cap + m;
            int64_t *t = realloc(K->Si, (size_t)cap * sizeof *K->Si);
            if (!t) {
                st = rt_err_set(e, ROTYRE_E_NOMEM, "kinematic LU (n = %lld): out of memory", (long long)K->n);
                goto done;
            }
            K->Si = t;
        }
        for (int64_t a = 0; a < m; ++a) {
            if (list[a] == w) K->dpos[w] = nnz;
            K->Si[nnz++] = list[a];
            mark[list[a]] = 0;
        }
    }
    K->Sp[nr] = nnz;
    K->S0 = malloc((size_t)(nnz ? nnz : 1) * sizeof *K->S0);
    K->S1 = malloc((size_t)(nnz ? nnz : 1) * sizeof *K->S1);
    K->S2 = malloc((size_t)(nnz ? nnz : 1) * sizeof *K->S2);
    K->Sx = malloc(2 * (size_t)(nnz ? nnz : 1) * sizeof *K->Sx);
    K->inv_d = malloc((size_t)K->nk * sizeof *K->inv_d);
    if (!K->S0 || !K->S1 || !K->S2 || !K->Sx || !K->inv_d)
        st = rt_err_set(e, ROTYRE_E_NOMEM, "kinematic LU (n = %lld, %lld entries): out of memory", (long long)K->n,
                        (long long)nnz);
done:
    free(mark), free(list);
    return st;
}

/* S0, S1, S2 from A's values: column by column through a scatter map of the column's rows */
static void form_coefficients(rt_kin_lu *K, int64_t *pos)
{
    const int64_t nk = K->nk, nr = K->nr;
    const int64_t *Ap = K->Ap, *Ai = K->Ai;
    const double *Ax = K->Ax;
    const int64_t nnz = K->Sp[nr];
    memset(K->S0, 0, (size_t)nnz * sizeof *K->S0);
    memset(K->S1, 0, (size_t)nnz * sizeof *K->S1);
    memset(K->S2, 0, (size_t)nnz * sizeof *K->S2);
    for (int64_t w = 0; w < nr; ++w) {
        for (int64_t q = K->Sp[w]; q < K->Sp[w + 1]; ++q) pos[K->Si[q]] = q;
        const int64_t c = wcol(K, w);
        for (int64_t q = Ap[c]; q < Ap[c + 1]; ++q) {
            const int64_t r = Ai[q];
            if (r >= nk) {
                K->S0[pos[rrow(K, r)]] += Ax[q];
                continue;
            }
            const double a = Ax[q] * K->inv_d[r]; /* D^-1 A_XW */
            K->S1[pos[r]] += a;
            for (int64_t p = Ap[nk + r]; p < Ap[nk + r + 1]; ++p)
                if (Ai[p] >= nk) K->S0[pos[rrow(K, Ai[p])]] -= Ax[p] * a;
        }
        if (w < nk) {
            for (int64_t p = Ap[nk + w]; p < Ap[nk + w + 1]; ++p)
                if (Ai[p] >= nk) K->S1[pos[rrow(K, Ai[p])]] += Ax[p] * K->inv_d[w];
            K->S2[K->dpos[w]] = -K->inv_d[w];
        } else {
            K->S1[K->dpos[w]] -= 1.0;
        }
    }
}

int rt_kin_lu_values(rt_kin_lu *K, int64_t n, int64_t nk, const int64_t *Ap, const int64_t *Ai, const double *Ax,
                     rt_err *e)
{
    if (!(nk > 0 && 2 * nk <= n) || rt_kin_lu_detect(n, Ap, Ai, Ax) != nk)
        return rt_err_set(e, ROTYRE_E_ARG, "kinematic LU: the matrix (n = %lld) has not the %lld kinematic rows it should",
                          (long long)n, (long long)nk);
    if (!K->Sp || K->n != n || K->nk != nk || K->Ap != Ap || K->Ai != Ai) {
        drop_pattern(K);
        K->n = n, K->nk = nk, K->nr = n - nk, K->Ap = Ap, K->Ai = Ai;
        const int st = build_pattern(K, e);
        if (st) {
            drop_pattern(K);
            K->Ap = K->Ai = NULL;
            return st;
        }
    }
    K->Ax = Ax;
    K->have_lu = 0;
    for (int64_t k = 0; k < nk; ++k) K->inv_d[k] = 1.0 / Ax[Ap[nk + k]]; /* the first row of column nk + k is k */
    form_coefficients(K, (int64_t *)K->w); /* room for nr positions */
    return ROTYRE_OK;
}

int rt_kin_lu_factor(rt_kin_lu *K, double complex sigma, int is_complex, rt_err *e)
{
    if (!K->Sp || !K->Ax) return rt_err_set(e, ROTYRE_E_STATE, "kinematic LU: factor before the values");
    if (!is_complex && cimag(sigma) != 0)
        return rt_err_set(e, ROTYRE_E_ARG, "kinematic LU: a complex shift needs complex arithmetic");
    const int64_t nnz = K->Sp[K->nr];
    const double complex s2 = sigma * sigma;
    if (is_complex) {
        for (int64_t q = 0; q < nnz; ++q) {
            const double complex v = K->S0[q] + sigma * K->S1[q] + s2 * K->S2[q];
            K->Sx[2 * q] = creal(v), K->Sx[2 * q + 1] = cimag(v);
        }
    } else {
        const double s = creal(sigma);
        for (int64_t q = 0; q < nnz; ++q) K->Sx[q] = K->S0[q] + s * K->S1[q] + s * s * K->S2[q];
    }
    K->sigma = sigma, K->is_complex = is_complex, K->have_lu = 0;
    const int st = is_complex ? rt_lu_factor_complex(&K->lu, K->nr, K->Sp, K->Si, K->Sx, e)
                              : rt_lu_factor(&K->lu, K->nr, K->Sp, K->Si, K->Sx, e);
    if (st) return st;
    K->have_lu = 1;
    return ROTYRE_OK;
}

/* complex views of the solve's vectors (real ones are widened) */
static void load(const rt_kin_lu *K, const double *b, double complex *z)
{
    for (int64_t k = 0; k < K->n; ++k) z[k] = K->is_complex ? CMPLX(b[2 * k], b[2 * k + 1]) : b[k];
}

/* S y = r (or its transposes); real arithmetic through the real buffers rr, yy (nr each) */
static int reduced_solve(rt_kin_lu *K, const double complex *r, double complex *y, int transpose, rt_err *e)
{
    /* no refinement of S alone: UMFPACK's takes 4-5 solves' time (shipped mesh, complex: 64.5
     * against 11.7 ms) and the whole-system step below (refine), or the caller's outer
     * iteration, corrects the reduced solve's round-off as well as the elimination's */
    K->lu.no_refinement = 1;
    if (K->is_complex) return rt_lu_solve(&K->lu, K->Sx, (const double *)r, (double *)y, transpose, e);
    double *rr = (double *)(K->w + 6 * K->n), *yy = rr + K->n;
    for (int64_t k = 0; k < K->nr; ++k) rr[k] = creal(r[k]);
    const int st = rt_lu_solve(&K->lu, K->Sx, rr, yy, transpose, e);
    if (st) return st;
    for (int64_t k = 0; k < K->nr; ++k) y[k] = yy[k];
    return ROTYRE_OK;
}

static int solve_once(rt_kin_lu *K, const double *b, double *x, int transpose, rt_err *e)
{
    const int64_t n = K->n, nk = K->nk, nr = K->nr;
    const int64_t *Ap = K->Ap, *Ai = K->Ai;
    const double *Ax = K->Ax;
    const double complex s = transpose == 2 ? conj(K->sigma) : K->sigma;
    /* K->w (8 n doubles): b, r, y as n complex each, then the real path's two buffers */
    double complex *bz = (double complex *)K->w, *r = bz + n, *y = r + n;
    load(K, b, bz);
    int st;
    if (transpose == 0) {
        /* r = b_R - A_RV D^-1 b_X + sigma E D^-1 b_X */
        for (int64_t i = 0; i < nr; ++i) r[i] = bz[i + nk];
        for (int64_t k = 0; k < nk; ++k) {
            const double complex bk = bz[k] * K->inv_d[k];
            r[k] += s * bk;
            for (int64_t p = Ap[nk + k]; p < Ap[nk + k + 1]; ++p)
                if (Ai[p] >= nk) r[rrow(K, Ai[p])] -= Ax[p] * bk;
        }
        if ((st = reduced_solve(K, r, y, 0, e))) return st;
        /* y_V = D^-1 (b_X - A_XW y_W + sigma y_x); x = (y_x, y_V, y_z) */
        double complex *xv = r; /* r is spent: the velocities */
        for (int64_t k = 0; k < nk; ++k) xv[k] = bz[k] + s * y[k];
        for (int64_t w = 0; w < nr; ++w) {
            const int64_t c = wcol(K, w);
            for (int64_t q = Ap[c]; q < Ap[c + 1] && Ai[q] < nk; ++q) xv[Ai[q]] -= Ax[q] * y[w];
        }
        for (int64_t k = 0; k < nk; ++k) xv[k] *= K->inv_d[k];
        for (int64_t k = 0; k < n; ++k) {
            const double complex v = k < nk ? y[k] : k < 2 * nk ? xv[k - nk] : y[k - nk];
            if (K->is_complex) x[2 * k] = creal(v), x[2 * k + 1] = cimag(v);
            else x[k] = creal(v);
        }
    } else {
        /* rhs_w = b_W - A_XW^T D^-1 b_V + sigma E^T D^-1 b_V; b_V[k] = b[nk + k] */
        for (int64_t k = 0; k < nk; ++k) bz[nk + k] *= K->inv_d[k];
        for (int64_t w = 0; w < nr; ++w) {
            const int64_t c = wcol(K, w);
            double complex v = bz[c];
            for (int64_t q = Ap[c]; q < Ap[c + 1] && Ai[q] < nk; ++q) v -= Ax[q] * bz[nk + Ai[q]];
            if (w < nk) v += s * bz[nk + w];
            r[w] = v;
        }
        if ((st = reduced_solve(K, r, y, transpose, e))) return st;
        /* y_X = D^-1 (b_V - A_RV^T y_R + sigma y_R[k]); x = (y_X, y_R); bz holds D^-1 b_V */
        for (int64_t k = 0; k < n; ++k) {
            double complex v;
            if (k < nk) {
                v = s * y[k];
                for (int64_t p = Ap[nk + k]; p < Ap[nk + k + 1]; ++p)
                    if (Ai[p] >= nk) v -= Ax[p] * y[rrow(K, Ai[p])];
                v = bz[nk + k] + v * K->inv_d[k];
            } else {
                v = y[k - nk];
            }
            if (K->is_complex) x[2 * k] = creal(v), x[2 * k + 1] = cimag(v);
            else x[k] = creal(v);
        }
    }
    return ROTYRE_OK;
}

/* r = b - op(A - sigma I) x (op: transpose 0, 1, 2), complex */
static void residual(const rt_kin_lu *K, const double complex *b, const double complex *x, int transpose,
                     double complex *r)
{
    const int64_t n = K->n;
    const double complex s = transpose == 2 ? conj(K->sigma) : K->sigma;
    for (int64_t k = 0; k < n; ++k) r[k] = b[k] + s * x[k];
    for (int64_t c = 0; c < n; ++c)
        for (int64_t q = K->Ap[c]; q < K->Ap[c + 1]; ++q) {
            if (transpose) r[c] -= K->Ax[q] * x[K->Ai[q]];
            else r[K->Ai[q]] -= K->Ax[q] * x[c];
        }
}

int rt_kin_lu_solve(rt_kin_lu *K, const double *b, double *x, int transpose, rt_err *e)
{
    if (!K->have_lu) return rt_err_set(e, ROTYRE_E_STATE, "kinematic LU: solve without a factorisation");
    int st = solve_once(K, b, x, transpose, e);
    if (st || !K->refine) return st;
    /* one step of iterative refinement on the whole system: the elimination's own round-off
     * (the reduced solve is refined by UMFPACK on S only) */
    const int64_t n = K->n;
    double complex *bz = (double complex *)K->w2, *xz = bz + n, *rz = xz + n, *dz = rz + n;
    load(K, b, bz);
    load(K, x, xz);
    residual(K, bz, xz, transpose, rz);
    double *rr = (double *)rz, *dd = (double *)dz;
    if (!K->is_complex)
        for (int64_t k = 0; k < n; ++k) rr[k] = creal(rz[k]); /* in place: rr[k] overwrites only rz[k / 2], already read */
    if ((st = solve_once(K, rr, dd, transpose, e))) return st;
    for (int64_t k = 0; k < (K->is_complex ? 2 * n : n); ++k) x[k] += dd[k];
    return ROTYRE_OK;
}
