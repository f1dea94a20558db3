/* Transfer functions, exact and modal (docs/theory.md §17.2). */
#include "transfer.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"
#include "wall_clock.h"

/* the residual poles (docs/theory.md §17.2.3): real parts where the transported tread and bristle
 * families lie (-600 to -1100 1/s); shipped tyre, all 117 inputs, frequency domain: -500 / -800 /
 * -1200 gave 0.90 / 0.37 / 0.43 % of an output's peak with 7 pairs; imaginary parts spread to 1.3 x
 * the band's top */
#define TF_POLE_DECAY 800.0
#define TF_POLE_SPAN 1.3

static void dense_of(const rt_csc *m, double *a) /* a zeroed, nrows x ncols column-major */
{
    for (int c = 0; c < m->ncols; ++c)
        for (int64_t q = m->p[c]; q < m->p[c + 1]; ++q) a[(size_t)c * m->nrows + m->i[q]] += m->x[q];
}

/* ---- exact ------------------------------------------------------------------------------- */

void rt_tf_exact_free(rt_tf_exact *x)
{
    rt_lu_free(&x->lu), rt_lu_free(&x->lu0);
    rt_kin_lu_free(&x->kin);
    free(x->p), free(x->i), free(x->dpos), free(x->a), free(x->z);
    free(x->cp), free(x->cj), free(x->cx), free(x->d), free(x->dp), free(x->rhs), free(x->sol);
    memset(x, 0, sizeof *x);
}

int rt_tf_exact_init(rt_tf_exact *x, const rt_lti *s, int side, rt_err *e)
{
    memset(x, 0, sizeof *x);
    rt_lu_init(&x->lu), rt_lu_init(&x->lu0);
    rt_kin_lu_init(&x->kin);
    x->cur = &x->lu;
    if (!s) return rt_err_set(e, ROTYRE_E_ARG, "transfer function: no model");
    if (side < RT_TF_SIDE_AUTO || side > RT_TF_SIDE_OUTPUTS)
        return rt_err_set(e, ROTYRE_E_ARG, "transfer function: side %d is not RT_TF_SIDE_*", side);
    int st = rt_lti_check(s, e);
    if (st) return rt_err_prefix(e, st, "transfer function");
    const int n = s->nx, nu = s->nu, ny = s->ny;
    x->sys = s, x->n = n, x->nu = nu, x->ny = ny;
    x->side = side ? side : (nu <= ny ? RT_TF_SIDE_INPUTS : RT_TF_SIDE_OUTPUTS);
    x->st.side = x->side;
    const rt_csc *A = &s->A;
    int64_t missing = 0;
    for (int c = 0; c < n; ++c) {
        int has = 0;
        for (int64_t q = A->p[c]; q < A->p[c + 1]; ++q) has |= A->i[q] == c;
        missing += !has;
    }
    const int64_t nnz = (n ? A->p[n] : 0) + missing, cnz = s->C.p ? s->C.p[n] : 0;
    x->p = malloc(((size_t)n + 1) * sizeof *x->p);
    x->i = malloc((size_t)(nnz ? nnz : 1) * sizeof *x->i);
    x->dpos = malloc((size_t)(n ? n : 1) * sizeof *x->dpos);
    x->a = malloc((size_t)(nnz ? nnz : 1) * sizeof *x->a);
    x->z = malloc(2 * (size_t)(nnz ? nnz : 1) * sizeof *x->z);
    x->cp = calloc((size_t)ny + 1, sizeof *x->cp);
    x->cj = malloc((size_t)(cnz ? cnz : 1) * sizeof *x->cj);
    x->cx = malloc((size_t)(cnz ? cnz : 1) * sizeof *x->cx);
    x->d = calloc((size_t)ny * nu + 1, sizeof *x->d);
    x->dp = calloc((size_t)ny * nu + 1, sizeof *x->dp);
    x->rhs = malloc((size_t)(n ? n : 1) * sizeof *x->rhs);
    x->sol = malloc((size_t)(n ? n : 1) * sizeof *x->sol);
    if (!x->p || !x->i || !x->dpos || !x->a || !x->z || !x->cp || !x->cj || !x->cx || !x->d || !x->dp || !x->rhs ||
        !x->sol) {
        rt_tf_exact_free(x);
        return rt_err_set(e, ROTYRE_E_NOMEM, "transfer function: out of memory (n = %d, %lld entries)", n,
                          (long long)nnz);
    }
    /* A's columns (rows ascending, rt_lti_check) with the diagonal merged in */
    int64_t k = 0;
    for (int c = 0; c < n; ++c) {
        x->p[c] = k, x->dpos[c] = -1;
        for (int64_t q = A->p[c]; q < A->p[c + 1]; ++q) {
            if (x->dpos[c] < 0 && A->i[q] > c) x->dpos[c] = k, x->i[k] = c, x->a[k++] = 0;
            if (A->i[q] == c) x->dpos[c] = k;
            x->i[k] = A->i[q], x->a[k++] = A->x[q];
        }
        if (x->dpos[c] < 0) x->dpos[c] = k, x->i[k] = c, x->a[k++] = 0;
    }
    x->p[n] = k;
    /* C by rows */
    const rt_csc *C = &s->C;
    for (int64_t q = 0; q < cnz; ++q) x->cp[C->i[q] + 1]++;
    for (int r = 0; r < ny; ++r) x->cp[r + 1] += x->cp[r];
    int64_t *next = malloc((size_t)(ny > 0 ? ny : 1) * sizeof *next);
    if (!next) {
        rt_tf_exact_free(x);
        return rt_err_set(e, ROTYRE_E_NOMEM, "transfer function: out of memory");
    }
    for (int r = 0; r < ny; ++r) next[r] = x->cp[r];
    for (int c = 0; c < n; ++c)
        for (int64_t q = C->p[c]; q < C->p[c + 1]; ++q) {
            const int64_t w = next[C->i[q]]++;
            x->cj[w] = c, x->cx[w] = C->x[q];
        }
    free(next);
    dense_of(&s->D, x->d), dense_of(&s->Dp, x->dp);
    /* the tyre's kinematic rows: factor with the velocities eliminated */
    const int64_t nk = rt_kin_lu_rows(n, A->p, A->i, A->x);
    if (nk > 0) {
        st = rt_kin_lu_values(&x->kin, n, nk, A->p, A->i, A->x, e);
        if (st) {
            rt_tf_exact_free(x);
            return rt_err_prefix(e, st, "transfer function");
        }
        x->use_kin = 1;
    }
    return ROTYRE_OK;
}

/* the kinematic path of ex_factor: A - s I with the velocities eliminated */
static int ex_factor_kin(rt_tf_exact *x, double complex s, rt_err *e)
{
    if (x->have_lu && x->s_lu == s) return ROTYRE_OK;
    x->have_lu = 0;
    const double t0 = rt_wall_seconds();
    const int st = rt_kin_lu_factor(&x->kin, s, 1, e);
    x->st.seconds_factor += rt_wall_seconds() - t0;
    if (st) {
        x->singular = x->kin.lu.singular;
        return rt_err_prefix(e, st, "transfer function: LU of s I - A at s = %g%+g i (f = %g Hz)%s", creal(s), cimag(s),
                             cimag(s) / (2 * M_PI), x->singular ? " (s is an eigenvalue of A)" : "");
    }
    ++x->st.factorisations;
    x->st.lu_nnz = x->kin.lu.lnz + x->kin.lu.unz, x->st.lu_flops = x->kin.lu.flops;
    x->s_lu = s, x->have_lu = 1;
    return ROTYRE_OK;
}

/* factor s I - A unless that is the current factorisation (s = 0 in lu0, see transfer.h) */
static int ex_factor(rt_tf_exact *x, double complex s, rt_err *e)
{
    x->singular = 0;
    if (x->use_kin) return ex_factor_kin(x, s, e);
    /* the values (also when the factorisation is reused: UMFPACK's refinement reads them) */
    const int64_t nnz = x->p[x->n];
    for (int64_t q = 0; q < nnz; ++q) x->z[2 * q] = -x->a[q], x->z[2 * q + 1] = 0;
    for (int c = 0; c < x->n; ++c) x->z[2 * x->dpos[c]] += creal(s), x->z[2 * x->dpos[c] + 1] += cimag(s);
    if (s != 0 && x->have_lu && x->s_lu == s) {
        x->cur = &x->lu;
        return ROTYRE_OK;
    }
    rt_lu *lu = s == 0 ? &x->lu0 : &x->lu;
    if (lu == &x->lu) x->have_lu = 0;
    x->cur = lu;
    const double t0 = rt_wall_seconds();
    const int st = rt_lu_factor_complex(lu, x->n, x->p, x->i, x->z, e);
    x->st.seconds_factor += rt_wall_seconds() - t0;
    if (st) {
        x->singular = lu->singular;
        return rt_err_prefix(e, st, "transfer function: LU of s I - A at s = %g%+g i (f = %g Hz)%s", creal(s), cimag(s),
                             cimag(s) / (2 * M_PI), lu->singular ? " (s is an eigenvalue of A)" : "");
    }
    ++x->st.factorisations;
    x->st.lu_nnz = lu->lnz + lu->unz, x->st.lu_flops = lu->flops;
    if (lu == &x->lu) x->s_lu = s, x->have_lu = 1;
    return ROTYRE_OK;
}

/* solve with the current factorisation (ex_factor put its values in z) */
static int ex_solve(rt_tf_exact *x, int transpose, rt_err *e)
{
    ++x->st.solves;
    if (!x->use_kin) return rt_lu_solve(x->cur, x->z, (const double *)x->rhs, (double *)x->sol, transpose, e);
    /* (s I - A)^-1 = -(A - s I)^-1, and so for the transposes */
    const int st = rt_kin_lu_solve(&x->kin, (const double *)x->rhs, (double *)x->sol, transpose, e);
    if (!st)
        for (int r = 0; r < x->n; ++r) x->sol[r] = -x->sol[r];
    return st;
}

/* sol = 0 when rhs = 0 (saves the solve) */
static int rhs_zero(const rt_tf_exact *x)
{
    for (int r = 0; r < x->n; ++r)
        if (x->rhs[r] != 0) return 0;
    return 1;
}

int rt_tf_exact_at(rt_tf_exact *x, double complex s, double complex *G, rt_err *e)
{
    if (!x || !x->sys) return rt_err_set(e, ROTYRE_E_STATE, "transfer function: not initialised");
    if (!isfinite(creal(s)) || !isfinite(cimag(s))) return rt_err_set(e, ROTYRE_E_ARG, "transfer function: s not finite");
    const rt_lti *S = x->sys;
    const int n = x->n, nu = x->nu, ny = x->ny;
    if (!nu || !ny) return ROTYRE_OK;
    for (int j = 0; j < nu; ++j)
        for (int r = 0; r < ny; ++r) G[(size_t)j * ny + r] = x->d[(size_t)j * ny + r] + s * x->dp[(size_t)j * ny + r];
    if (!n) return ROTYRE_OK;
    int st = ex_factor(x, s, e);
    if (st) return st;
    const double t0 = rt_wall_seconds();
    const rt_csc *B = &S->B, *Bp = &S->Bp;
    if (x->side == RT_TF_SIDE_INPUTS) {
        for (int j = 0; j < nu && !st; ++j) {
            memset(x->rhs, 0, (size_t)n * sizeof *x->rhs);
            for (int64_t q = B->p[j]; q < B->p[j + 1]; ++q) x->rhs[B->i[q]] += B->x[q];
            for (int64_t q = Bp->p[j]; q < Bp->p[j + 1]; ++q) x->rhs[Bp->i[q]] += s * Bp->x[q];
            if (rhs_zero(x)) continue;
            st = ex_solve(x, 0, e);
            for (int r = 0; r < ny && !st; ++r) {
                double complex g = 0;
                for (int64_t q = x->cp[r]; q < x->cp[r + 1]; ++q) g += x->cx[q] * x->sol[x->cj[q]];
                G[(size_t)j * ny + r] += g;
            }
        }
    } else {
        for (int r = 0; r < ny && !st; ++r) {
            memset(x->rhs, 0, (size_t)n * sizeof *x->rhs);
            for (int64_t q = x->cp[r]; q < x->cp[r + 1]; ++q) x->rhs[x->cj[q]] += x->cx[q];
            if (rhs_zero(x)) continue;
            st = ex_solve(x, 1, e);
            for (int j = 0; j < nu && !st; ++j) {
                double complex g = 0, gp = 0;
                for (int64_t q = B->p[j]; q < B->p[j + 1]; ++q) g += x->sol[B->i[q]] * B->x[q];
                for (int64_t q = Bp->p[j]; q < Bp->p[j + 1]; ++q) gp += x->sol[Bp->i[q]] * Bp->x[q];
                G[(size_t)j * ny + r] += g + s * gp;
            }
        }
    }
    x->st.seconds_solve += rt_wall_seconds() - t0;
    if (s == 0 && !x->use_kin) rt_lu_free(&x->lu0), rt_lu_init(&x->lu0), x->cur = &x->lu;
    if (st) return rt_err_prefix(e, st, "transfer function at s = %g%+g i", creal(s), cimag(s));
    return ROTYRE_OK;
}

int rt_tf_exact_eval(rt_tf_exact *x, int nf, const double *f_hz, double complex *G, rt_err *e)
{
    if (!x || !x->sys) return rt_err_set(e, ROTYRE_E_STATE, "transfer function: not initialised");
    if (nf < 0 || (nf > 0 && (!f_hz || !G))) return rt_err_set(e, ROTYRE_E_ARG, "transfer function: bad frequency list");
    const size_t blk = (size_t)x->ny * x->nu;
    for (int k = 0; k < nf; ++k) {
        if (!isfinite(f_hz[k]))
            return rt_err_set(e, ROTYRE_E_ARG, "transfer function: frequency %d is not finite", k);
        const int st = rt_tf_exact_at(x, CMPLX(0, 2 * M_PI * f_hz[k]), G + (size_t)k * blk, e);
        if (st) return st;
    }
    return ROTYRE_OK;
}

int rt_tf_exact_run(const rt_lti *s, int nf, const double *f_hz, int side, double complex *G, rt_tf_stats *st,
                    rt_err *e)
{
    rt_tf_exact x;
    int status = rt_tf_exact_init(&x, s, side, e);
    if (!status) status = rt_tf_exact_eval(&x, nf, f_hz, G, e);
    if (st) *st = x.st;
    rt_tf_exact_free(&x);
    return status;
}

/* ---- modal ------------------------------------------------------------------------------- */

void rt_tf_modal_free(rt_tf_modal *m)
{
    free(m->lambda), free(m->real), free(m->cv), free(m->wb), free(m->wbp);
    free(m->d), free(m->dp), free(m->r), free(m->xres), free(m->bres), free(m->pres), free(m->qres);
    rt_pole_residual_free(&m->pr);
    memset(m, 0, sizeof *m);
}

static double znorm(int n, const double complex *v)
{
    double s = 0;
    for (int k = 0; k < n; ++k) s += creal(v[k]) * creal(v[k]) + cimag(v[k]) * cimag(v[k]);
    return sqrt(s);
}

static double complex zdotc(int n, const double complex *x, const double complex *y) /* x^H y */
{
    double complex s = 0;
    for (int k = 0; k < n; ++k) s += conj(x[k]) * y[k];
    return s;
}

/* |A^T w - conj(lambda) w| / (|A|_1 |w|)  (A real: A^H = A^T) */
static double left_residual(const rt_csc *A, double norm1, double complex lam, const double complex *w)
{
    double s = 0;
    for (int c = 0; c < A->ncols; ++c) {
        double complex y = -conj(lam) * w[c];
        for (int64_t q = A->p[c]; q < A->p[c + 1]; ++q) y += A->x[q] * w[A->i[q]];
        s += creal(y) * creal(y) + cimag(y) * cimag(y);
    }
    return sqrt(s) / (fmax(norm1, 1e-300) * fmax(znorm(A->ncols, w), 1e-300));
}

/*
 * x ~ w_k by inverse iteration on A^T about conj(lambda): (lambda I - A)^H x = v, twice (three
 * times when the shift had to move off lambda because the LU found lambda I - A singular).
 */
static int left_vector(rt_tf_exact *x, double complex lam, double scale, const double complex *v, double complex *w,
                       rt_err *e)
{
    const int n = x->n;
    int st = ex_factor(x, lam, e), steps = 2;
    if (st && x->singular) {
        const double complex sig = lam + 1e-10 * scale * CMPLX(M_SQRT1_2, M_SQRT1_2);
        st = ex_factor(x, sig, e), steps = 3;
    }
    if (st) return rt_err_prefix(e, st, "left eigenvector for lambda = %g%+g i", creal(lam), cimag(lam));
    const double nv = znorm(n, v);
    if (!(nv > 0)) return rt_err_set(e, ROTYRE_E_ARG, "modal transfer function: zero eigenvector for lambda = %g%+g i",
                                     creal(lam), cimag(lam));
    for (int r = 0; r < n; ++r) x->rhs[r] = v[r] / nv;
    for (int it = 0; it < steps; ++it) {
        if ((st = ex_solve(x, 2, e)))
            return rt_err_prefix(e, st, "left eigenvector for lambda = %g%+g i", creal(lam), cimag(lam));
        const double ns = znorm(n, x->sol);
        if (!(ns > 0) || !isfinite(ns))
            return rt_err_set(e, ROTYRE_E_SOLVER, "modal transfer function: inverse iteration for lambda = %g%+g i broke down",
                              creal(lam), cimag(lam));
        for (int r = 0; r < n; ++r) x->rhs[r] = x->sol[r] / ns;
    }
    memcpy(w, x->rhs, (size_t)n * sizeof *w);
    return ROTYRE_OK;
}

static int find_root(int *par, int k)
{
    while (par[k] != k) k = par[k] = par[par[k]];
    return k;
}

/* G += P(x) + s Q(x), x = -s^2 (|s| <= w_res) or w_res^2, barycentric on the Chebyshev nodes */
static void add_dynamic_residual(const rt_tf_modal *m, double complex s, double complex *G)
{
    const size_t blk = (size_t)m->ny * m->nu;
    const int K = m->nres;
    const double complex x = cabs(s) <= m->w_res ? -s * s : m->w_res * m->w_res;
    double complex den = 0, c[RT_TF_MAX_RES];
    int hit = -1;
    for (int j = 0; j < K && hit < 0; ++j) {
        if (x == m->xres[j]) hit = j;
        else den += c[j] = m->bres[j] / (x - m->xres[j]);
    }
    for (size_t q = 0; q < blk; ++q) {
        double complex p = 0, r = 0;
        if (hit >= 0) p = m->pres[(size_t)hit * blk + q], r = m->qres[(size_t)hit * blk + q];
        else {
            for (int j = 0; j < K; ++j) p += c[j] * m->pres[(size_t)j * blk + q], r += c[j] * m->qres[(size_t)j * blk + q];
            p /= den, r /= den;
        }
        G[q] += p + s * r;
    }
}

/* G_m(s) without (use_r = 0) or with the residual */
static int modal_at(const rt_tf_modal *m, double complex s, int use_r, double complex *G, rt_err *e)
{
    const int nu = m->nu, ny = m->ny;
    const size_t blk = (size_t)ny * nu;
    const int static_r = use_r && !m->nres && !m->pr.npole;
    for (size_t q = 0; q < blk; ++q) G[q] = m->d[q] + s * m->dp[q] + (static_r ? m->r[q] : 0);
    if (use_r && m->nres) add_dynamic_residual(m, s, G);
    if (use_r && m->pr.npole) {
        for (int j = 0; j < m->pr.npole; ++j)
            if (s == m->pr.pole[j] || s == conj(m->pr.pole[j]))
                return rt_err_set(e, ROTYRE_E_ARG, "modal transfer function: s = %g%+g i is a residual pole", creal(s),
                                  cimag(s));
        rt_pole_residual_add(&m->pr, s, G);
    }
    for (int k = 0; k < m->nmodes; ++k) {
        const double complex lam = m->lambda[k];
        if (s == lam || (!m->real[k] && s == conj(lam)))
            return rt_err_set(e, ROTYRE_E_ARG, "modal transfer function: s = %g%+g i is a pole", creal(s), cimag(s));
        const double complex al = 1.0 / (s - lam), be = m->real[k] ? 0 : 1.0 / (s - conj(lam));
        const double complex *c = m->cv + (size_t)k * ny, *b = m->wb + (size_t)k * nu, *bp = m->wbp + (size_t)k * nu;
        for (int j = 0; j < nu; ++j) {
            const double complex r1 = al * (b[j] + s * bp[j]), r2 = be * (conj(b[j]) + s * conj(bp[j]));
            double complex *g = G + (size_t)j * ny;
            /* the products written out: C's complex multiply guards against infinities and NaN
             * through a library call (__muldc3), four times slower here; the values are finite */
            const double r1r = creal(r1), r1i = cimag(r1), r2r = creal(r2), r2i = cimag(r2);
            for (int i = 0; i < ny; ++i) {
                const double cr = creal(c[i]), ci = cimag(c[i]);
                double gr = cr * r1r - ci * r1i, gi = cr * r1i + ci * r1r;
                if (!m->real[k]) gr += cr * r2r + ci * r2i, gi += cr * r2i - ci * r2r; /* conj(c) r2 */
                g[i] += CMPLX(gr, gi);
            }
        }
    }
    return ROTYRE_OK;
}

int rt_tf_modal_at(const rt_tf_modal *m, double complex s, double complex *G, rt_err *e)
{
    if (!m || !m->d) return rt_err_set(e, ROTYRE_E_STATE, "modal transfer function: not built");
    return modal_at(m, s, 1, G, e);
}

int rt_tf_modal_eval(const rt_tf_modal *m, int nf, const double *f_hz, double complex *G, rt_err *e)
{
    if (!m || !m->d) return rt_err_set(e, ROTYRE_E_STATE, "modal transfer function: not built");
    if (nf < 0 || (nf > 0 && (!f_hz || !G)))
        return rt_err_set(e, ROTYRE_E_ARG, "modal transfer function: bad frequency list");
    const size_t blk = (size_t)m->ny * m->nu;
    for (int k = 0; k < nf; ++k) {
        if (!isfinite(f_hz[k]))
            return rt_err_set(e, ROTYRE_E_ARG, "modal transfer function: frequency %d is not finite", k);
        const int st = modal_at(m, CMPLX(0, 2 * M_PI * f_hz[k]), 1, G + (size_t)k * blk, e);
        if (st) return st;
    }
    return ROTYRE_OK;
}

/* W^H V = I on one cluster (members mem[], c of them): X (n x c, columns ~ left eigenvectors) is
 * replaced by X M^-H, M = X^H V_c, in place */
static int biorth(int n, int c, const int *mem, const double complex *V, double complex *X, double complex *M,
                  double complex *T, rt_err *e)
{
    /* M[a][b] = x_a^H v_b (row-major c x c); W^H = M^-1 X^H, w_a = sum_b x_b conj(Minv[a][b]) */
    for (int a = 0; a < c; ++a)
        for (int b = 0; b < c; ++b) M[a * c + b] = zdotc(n, X + (size_t)a * n, V + (size_t)mem[b] * n);
    if (c == 1) {
        const double nx = znorm(n, X), nv = znorm(n, V + (size_t)mem[0] * n);
        if (!(cabs(M[0]) > 1e-12 * nx * nv))
            return rt_err_set(e, ROTYRE_E_SOLVER,
                              "modal transfer function: left and right eigenvectors orthogonal (|w^H v| = %.2g |w||v|): "
                              "a defective eigenvalue, or not an eigenpair",
                              cabs(M[0]) / (nx * nv));
        const double complex f = conj(1.0 / M[0]);
        for (int r = 0; r < n; ++r) X[r] *= f;
        return ROTYRE_OK;
    }
    lapack_int *ipiv = malloc((size_t)c * sizeof *ipiv);
    double complex *Minv = calloc((size_t)c * c, sizeof *Minv);
    if (!ipiv || !Minv) {
        free(ipiv), free(Minv);
        return rt_err_set(e, ROTYRE_E_NOMEM, "modal transfer function: out of memory");
    }
    for (int a = 0; a < c; ++a) Minv[a * c + a] = 1;
    const lapack_int info = LAPACKE_zgesv(LAPACK_ROW_MAJOR, c, c, (lapack_complex_double *)M, c, ipiv,
                                          (lapack_complex_double *)Minv, c);
    free(ipiv);
    if (info) {
        free(Minv);
        return rt_err_set(e, ROTYRE_E_SOLVER,
                          "modal transfer function: a cluster of %d close eigenvalues has no biorthonormal left "
                          "eigenvectors (LAPACK zgesv info %d): defective",
                          c, (int)info);
    }
    for (int r = 0; r < n; ++r) {
        for (int a = 0; a < c; ++a) {
            double complex s = 0;
            for (int b = 0; b < c; ++b) s += X[(size_t)b * n + r] * conj(Minv[a * c + b]);
            T[a] = s;
        }
        for (int a = 0; a < c; ++a) X[(size_t)a * n + r] = T[a];
    }
    free(Minv);
    return ROTYRE_OK;
}

/*
 * Left eigenvectors of the modes, cluster by cluster (chained |lambda_a - lambda_b| <=
 * clus_tol scale): given (Win) or by inverse iteration, then W^H V = I per cluster. Into Wout
 * (optional, n per mode) and, with m, the projections w_k^H B, w_k^H Bp; stats: max left
 * residual, max |w||v|, modes in clusters of two or more.
 */
static int left_pass(rt_tf_exact *x, const rt_lti *s, int nmodes, const double complex *lambda,
                     const double complex *V, const double complex *Win, double complex *Wout, double scale,
                     double clus_tol, rt_tf_modal *m, double *max_res, double *max_cond, int *clustered, rt_err *e)
{
    const int n = s->nx, nu = s->nu;
    const double complex *W = Win;
    int st = ROTYRE_OK;
    int *par = malloc((size_t)(nmodes ? nmodes : 1) * sizeof *par);
    int *mem = malloc((size_t)(nmodes ? nmodes : 1) * sizeof *mem);
    double complex *X = NULL, *M = NULL, *T = NULL;
    *max_res = 0, *max_cond = 0, *clustered = 0;
    if (!par || !mem) {
        st = rt_err_set(e, ROTYRE_E_NOMEM, "left eigenvectors: out of memory (%d modes)", nmodes);
        goto done;
    }
    /* clusters of close eigenvalues (chained) */
    for (int k = 0; k < nmodes; ++k) par[k] = k;
    for (int a = 0; a < nmodes; ++a)
        for (int b = a + 1; b < nmodes; ++b)
            if (cabs(lambda[a] - lambda[b]) <= clus_tol * scale) {
                const int ra = find_root(par, a), rb = find_root(par, b);
                if (ra != rb) par[rb < ra ? ra : rb] = rb < ra ? rb : ra;
            }
    int cmax = 1;
    {
        int *cnt = calloc((size_t)(nmodes ? nmodes : 1), sizeof *cnt);
        if (!cnt) {
            st = rt_err_set(e, ROTYRE_E_NOMEM, "left eigenvectors: out of memory");
            goto done;
        }
        for (int k = 0; k < nmodes; ++k) cnt[find_root(par, k)]++;
        for (int k = 0; k < nmodes; ++k) {
            if (cnt[k] > cmax) cmax = cnt[k];
            if (cnt[k] > 1) *clustered += cnt[k];
        }
        free(cnt);
    }
    X = malloc((size_t)cmax * (n ? n : 1) * sizeof *X);
    M = malloc((size_t)cmax * cmax * sizeof *M);
    T = malloc((size_t)cmax * sizeof *T);
    if (nmodes && (!X || !M || !T)) {
        st = rt_err_set(e, ROTYRE_E_NOMEM, "left eigenvectors: out of memory for %d vectors of %d", cmax, n);
        goto done;
    }
    double norm1 = 0;
    for (int c = 0; c < n; ++c) {
        double cs = 0;
        for (int64_t q = s->A.p[c]; q < s->A.p[c + 1]; ++q) cs += fabs(s->A.x[q]);
        norm1 = fmax(norm1, cs);
    }
    /* left eigenvectors cluster by cluster, projected on B and Bp */
    for (int root = 0; root < nmodes && !st; ++root) {
        if (find_root(par, root) != root) continue;
        int c = 0;
        for (int k = root; k < nmodes; ++k)
            if (find_root(par, k) == root) mem[c++] = k;
        for (int a = 0; a < c && !st; ++a) {
            const int k = mem[a];
            double complex *w = X + (size_t)a * n;
            if (W) memcpy(w, W + (size_t)k * n, (size_t)n * sizeof *w);
            else st = left_vector(x, lambda[k], scale, V + (size_t)k * n, w, e);
            if (!st) *max_res = fmax(*max_res, left_residual(&s->A, norm1, lambda[k], w));
        }
        if (!st) st = biorth(n, c, mem, V, X, M, T, e);
        for (int a = 0; a < c && !st; ++a) {
            const int k = mem[a];
            const double complex *w = X + (size_t)a * n;
            *max_cond = fmax(*max_cond, znorm(n, w) * znorm(n, V + (size_t)k * n));
            if (Wout) memcpy(Wout + (size_t)k * n, w, (size_t)n * sizeof *w);
            if (!m) continue;
            double complex *b = m->wb + (size_t)k * nu, *bp = m->wbp + (size_t)k * nu;
            for (int j = 0; j < nu; ++j) {
                for (int64_t q = s->B.p[j]; q < s->B.p[j + 1]; ++q) b[j] += conj(w[s->B.i[q]]) * s->B.x[q];
                for (int64_t q = s->Bp.p[j]; q < s->Bp.p[j + 1]; ++q) bp[j] += conj(w[s->Bp.i[q]]) * s->Bp.x[q];
            }
        }
    }
done:
    free(par), free(mem), free(X), free(M), free(T);
    return st;
}

/* left_pass for the public entries: Win NULL computes W by inverse iteration, else W (= Win,
 * in place: left_pass reads a cluster's vectors before it writes them) is biorthonormalised */
static int left_vectors_run(const rt_lti *s, int nmodes, const double complex *lambda, const double complex *V,
                            const double complex *Win, double complex *W, const rt_tf_modal_opts *o,
                            double *max_residual, rt_err *e)
{
    if (!s || nmodes < 0 || (nmodes > 0 && (!lambda || !V || !W)))
        return rt_err_set(e, ROTYRE_E_ARG, "left eigenvectors: bad arguments");
    const double clus_tol = o && o->cluster_tol > 0 ? o->cluster_tol : 1e-6;
    double scale = 0;
    for (int k = 0; k < nmodes; ++k) {
        if (!isfinite(creal(lambda[k])) || !isfinite(cimag(lambda[k])))
            return rt_err_set(e, ROTYRE_E_ARG, "left eigenvectors: eigenvalue %d not finite", k);
        scale = fmax(scale, cabs(lambda[k]));
    }
    if (!(scale > 0)) scale = 1;
    rt_tf_exact x;
    int st = rt_tf_exact_init(&x, s, RT_TF_SIDE_AUTO, e);
    if (st) return st;
    double res = 0, cond = 0;
    int clustered = 0;
    st = left_pass(&x, s, nmodes, lambda, V, Win, W, scale, clus_tol, NULL, &res, &cond, &clustered, e);
    if (max_residual) *max_residual = res;
    rt_tf_exact_free(&x);
    return st;
}

int rt_tf_left_biorthonormalise(const rt_lti *s, int nmodes, const double complex *lambda, const double complex *V,
                                double complex *W, const rt_tf_modal_opts *o, double *max_residual, rt_err *e)
{
    return left_vectors_run(s, nmodes, lambda, V, W, W, o, max_residual, e);
}

int rt_tf_left_vectors(const rt_lti *s, int nmodes, const double complex *lambda, const double complex *V,
                       double complex *W, const rt_tf_modal_opts *o, double *max_residual, rt_err *e)
{
    return left_vectors_run(s, nmodes, lambda, V, NULL, W, o, max_residual, e);
}

/* a small reference frequency: 1e-3 scale, halved while an eigenvalue lies within half of it */
static double auto_wref(int nmodes, const double complex *lambda, double scale)
{
    double wr = 1e-3 * scale;
    for (int tries = 0; tries < 60; ++tries, wr *= 0.5) {
        double dmin = INFINITY;
        for (int k = 0; k < nmodes; ++k)
            dmin = fmin(dmin, fmin(cabs(CMPLX(0, wr) - lambda[k]), cabs(CMPLX(0, wr) - conj(lambda[k]))));
        if (dmin >= 0.5 * wr) break;
    }
    return wr;
}

/* the residual's samples at s = i 2 pi f[k]: exact G (on `jobs` threads, each with its own
 * factorisations: the same G for any number, to the last bit) less the modes, nf blocks of
 * ny x nu in *E (malloc'd; NULL on failure) */
static int residual_samples(rt_tf_modal *m, const rt_lti *s, int nf, const double *f, int jobs, double complex *work,
                            double complex **E, rt_err *e)
{
    const size_t blk = (size_t)m->ny * m->nu;
    *E = malloc((size_t)nf * blk * sizeof **E);
    if (!*E) return rt_err_set(e, ROTYRE_E_NOMEM, "modal transfer function: out of memory");
    rt_tf_stats ns;
    memset(&ns, 0, sizeof ns);
    int st = rt_tf_exact_run_jobs(s, nf, f, RT_TF_SIDE_AUTO, jobs > 1 ? jobs : 1, *E, &ns, e);
    m->factorisations += ns.factorisations;
    for (int k = 0; k < nf && !st; ++k) {
        st = modal_at(m, CMPLX(0, 2 * M_PI * f[k]), 0, work, e);
        if (st) rt_err_prefix(e, st, "at %g Hz", f[k]);
        for (size_t q = 0; q < blk && !st; ++q) (*E)[(size_t)k * blk + q] -= work[q];
    }
    if (st) free(*E), *E = NULL;
    return st;
}

int rt_tf_modal_build(rt_tf_modal *m, const rt_lti *s, int nmodes, const double complex *lambda,
                      const double complex *V, const double complex *W, const rt_tf_modal_opts *o, rt_err *e)
{
    const double t0 = rt_wall_seconds();
    memset(m, 0, sizeof *m);
    if (!s) return rt_err_set(e, ROTYRE_E_ARG, "modal transfer function: no model");
    if (nmodes < 0 || (nmodes > 0 && (!lambda || !V)))
        return rt_err_set(e, ROTYRE_E_ARG, "modal transfer function: bad mode arrays");
    const rt_tf_modal_opts o0 = {0};
    if (!o) o = &o0;
    const double sing_tol = o->singular_tol > 0 ? o->singular_tol : 1e-6;
    const double real_tol = o->real_tol > 0 ? o->real_tol : 1e-8;
    const double clus_tol = o->cluster_tol > 0 ? o->cluster_tol : 1e-6;
    if (!isfinite(o->ref_hz)) return rt_err_set(e, ROTYRE_E_ARG, "modal transfer function: ref_hz not finite");
    const int K = o->residual_points, NP = o->residual_poles;
    const double pole_decay = o->residual_decay > 0 ? o->residual_decay : TF_POLE_DECAY;
    if (NP < 0 || NP > RT_POLE_RESIDUAL_MAX || (NP > 0 && !(o->residual_fmax_hz > 0)) || !isfinite(o->residual_decay) ||
        o->residual_decay < 0)
        return rt_err_set(e, ROTYRE_E_ARG,
                          "modal transfer function: residual_poles %d (0..%d) with residual_fmax_hz %g (> 0) and "
                          "residual_decay %g (>= 0)",
                          NP, RT_POLE_RESIDUAL_MAX, o->residual_fmax_hz, o->residual_decay);
    if (K < 0 || K > RT_TF_MAX_RES || !isfinite(o->residual_fmax_hz) || o->residual_fmax_hz < 0 ||
        (K >= 2 && !(o->residual_fmax_hz > 0)))
        return rt_err_set(e, ROTYRE_E_ARG,
                          "modal transfer function: residual_points %d (0..%d) with residual_fmax_hz %g (>= 0; > 0 "
                          "for 2 or more points)",
                          K, RT_TF_MAX_RES, o->residual_fmax_hz);

    rt_tf_exact x;
    int st = rt_tf_exact_init(&x, s, RT_TF_SIDE_AUTO, e);
    if (st) return st;
    const int n = s->nx, nu = s->nu, ny = s->ny;
    double scale = 0;
    for (int k = 0; k < nmodes; ++k) {
        if (!isfinite(creal(lambda[k])) || !isfinite(cimag(lambda[k]))) {
            rt_tf_exact_free(&x);
            return rt_err_set(e, ROTYRE_E_ARG, "modal transfer function: eigenvalue %d not finite", k);
        }
        scale = fmax(scale, cabs(lambda[k]));
    }
    if (!(scale > 0)) scale = 1;
    m->nu = nu, m->ny = ny, m->nmodes = nmodes;
    const size_t blk = (size_t)ny * nu;
    m->lambda = malloc((size_t)(nmodes ? nmodes : 1) * sizeof *m->lambda);
    m->real = calloc((size_t)(nmodes ? nmodes : 1), 1);
    m->cv = calloc((size_t)ny * nmodes + 1, sizeof *m->cv);
    m->wb = calloc((size_t)nu * nmodes + 1, sizeof *m->wb);
    m->wbp = calloc((size_t)nu * nmodes + 1, sizeof *m->wbp);
    m->d = malloc((blk + 1) * sizeof *m->d);
    m->dp = malloc((blk + 1) * sizeof *m->dp);
    m->r = calloc(blk + 1, sizeof *m->r);
    double complex *G1 = malloc((blk + 1) * sizeof *G1), *G2 = malloc((blk + 1) * sizeof *G2);
    if (!m->lambda || !m->real || !m->cv || !m->wb || !m->wbp || !m->d || !m->dp || !m->r || !G1 || !G2) {
        st = rt_err_set(e, ROTYRE_E_NOMEM, "modal transfer function: out of memory (%d modes)", nmodes);
        goto done;
    }
    memcpy(m->d, x.d, (blk + 1) * sizeof *m->d);
    memcpy(m->dp, x.dp, (blk + 1) * sizeof *m->dp);
    for (int k = 0; k < nmodes; ++k) {
        m->lambda[k] = lambda[k];
        const double im = cimag(lambda[k]);
        if (im < -real_tol * scale) {
            st = rt_err_set(e, ROTYRE_E_ARG,
                            "modal transfer function: eigenvalue %d = %g%+g i: pass the one of each conjugate pair "
                            "with Im > 0 (the conjugate is added)",
                            k, creal(lambda[k]), im);
            goto done;
        }
        m->real[k] = fabs(im) <= real_tol * scale;
    }
    /* C v_k */
    for (int k = 0; k < nmodes; ++k) {
        const double complex *v = V + (size_t)k * n;
        double complex *c = m->cv + (size_t)k * ny;
        for (int r = 0; r < ny; ++r)
            for (int64_t q = x.cp[r]; q < x.cp[r + 1]; ++q) c[r] += x.cx[q] * v[x.cj[q]];
    }
    st = left_pass(&x, s, nmodes, lambda, V, W, NULL, scale, clus_tol, m, &m->max_left_residual, &m->max_eig_cond,
                   &m->clustered, e);
    if (st) goto done;
    /* the residual: with fixed poles, fitted to the exact one at 4 NP frequencies */
    if (NP && blk) {
        const int nf = 4 * NP;
        double fk[4 * RT_POLE_RESIDUAL_MAX];
        double complex pole[RT_POLE_RESIDUAL_MAX];
        for (int k = 0; k < nf; ++k) fk[k] = o->residual_fmax_hz * (k + 0.5) / nf;
        rt_pole_residual_poles(NP, pole_decay, TF_POLE_SPAN * o->residual_fmax_hz, pole);
        double complex *Gn = NULL;
        st = residual_samples(m, s, nf, fk, o->jobs, G2, &Gn, e);
        if (!st) st = rt_pole_residual_fit(&m->pr, NP, pole, ny, nu, nf, fk, Gn, e);
        free(Gn);
        if (st) {
            rt_err_prefix(e, st, "modal transfer function: the residual with poles");
            goto done;
        }
        memcpy(m->r, m->pr.r0, blk * sizeof *m->r); /* R0, also the static part */
        m->s_ref = CMPLX(0, 2 * M_PI * o->residual_fmax_hz), m->corrected = 1;
    }
    /* the residual: dynamic */
    else if (K && blk) {
        m->xres = malloc((size_t)K * sizeof *m->xres), m->bres = malloc((size_t)K * sizeof *m->bres);
        m->pres = malloc((size_t)K * blk * sizeof *m->pres), m->qres = malloc((size_t)K * blk * sizeof *m->qres);
        if (!m->xres || !m->bres || !m->pres || !m->qres) {
            st = rt_err_set(e, ROTYRE_E_NOMEM, "modal transfer function: out of memory");
            goto done;
        }
        m->nres = K, m->w_res = 2 * M_PI * o->residual_fmax_hz;
        if (K == 1 && !(m->w_res > 0)) m->w_res = auto_wref(nmodes, lambda, scale);
        double fj[RT_TF_MAX_RES];
        for (int j = 0; j < K; ++j) {
            const double th = (2 * j + 1) * M_PI / (2 * K);
            m->xres[j] = K == 1 ? m->w_res * m->w_res : m->w_res * m->w_res * 0.5 * (1 + cos(th));
            m->bres[j] = (j % 2 ? -1 : 1) * sin(th);
            fj[j] = sqrt(m->xres[j]) / (2 * M_PI);
        }
        /* the nodes' residual: exact G less the modes */
        double complex *Gn = NULL;
        if ((st = residual_samples(m, s, K, fj, o->jobs, G2, &Gn, e))) {
            rt_err_prefix(e, st, "modal transfer function: the dynamic residual's nodes");
            goto done;
        }
        for (int j = 0; j < K; ++j) {
            const double wj = sqrt(m->xres[j]);
            for (size_t q = 0; q < blk; ++q) {
                m->pres[(size_t)j * blk + q] = creal(Gn[(size_t)j * blk + q]);
                m->qres[(size_t)j * blk + q] = cimag(Gn[(size_t)j * blk + q]) / wj;
            }
        }
        free(Gn);
        m->s_ref = CMPLX(0, m->w_res), m->corrected = 1;
    }
    /* the residual: static */
    else if (o->ref_hz >= 0 && blk) {
        for (int k = 0; k < nmodes; ++k) m->singular |= cabs(lambda[k]) <= sing_tol * scale;
        double complex s0 = 0;
        if (o->ref_hz > 0) s0 = CMPLX(0, 2 * M_PI * o->ref_hz);
        else if (!m->singular) {
            st = rt_tf_exact_at(&x, 0, G1, e);
            if (st && x.singular) m->singular = 1, st = ROTYRE_OK;
            if (st) goto done;
        }
        if (o->ref_hz == 0 && m->singular) s0 = CMPLX(0, auto_wref(nmodes, lambda, scale));
        if (s0 != 0 || m->singular) st = rt_tf_exact_at(&x, s0, G1, e);
        if (!st) st = modal_at(m, s0, 0, G2, e);
        if (st) {
            rt_err_prefix(e, st, "modal transfer function: the residual at s = %g i", cimag(s0));
            goto done;
        }
        for (size_t q = 0; q < blk; ++q) m->r[q] = creal(G1[q] - G2[q]);
        m->s_ref = s0, m->corrected = 1;
    }
done:
    m->factorisations += x.st.factorisations;
    rt_tf_exact_free(&x);
    free(G1), free(G2);
    if (st) rt_tf_modal_free(m);
    else m->seconds = rt_wall_seconds() - t0;
    return st;
}
