/* Linear simulation: generalized-alpha with one sparse LU, and modal exponential integration
 * (docs/theory.md §17.3). */
#include "linsim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <umfpack.h>

#include "rotyre/rotyre.h"
#include "sparse_lu.h"

struct rt_linsim {
    int modal, nx, nu, ny, nm, du;
    double h, rho, am, af, ga, c, c1;
    /* full implicit: z = x - Bp u, z' = A z + Bt u */
    rt_csc B, Bp, Bt, C, M; /* Bt = B + A Bp, M = I - c A */
    /* P R M Q = L U (UMFPACK's factors, copied out: the per-step solve is two plain sparse
       triangular sweeps with no allocation and no refinement) */
    int64_t *Lp, *Up, *Pr, *Qc; /* L by rows (unit diagonal last), U by columns (diagonal last) */
    int32_t *Lj, *Ui;           /* 32-bit indices: the sweeps are memory-bound */
    double *Lx, *Ux, *rs;       /* rs: the row scale to multiply by */
    double lu_entries, lu_flops;
    double *z, *zd, *m, *rhs, *w; /* nx each */
    /* both */
    double *Dt, *Dp;    /* ny x nu column-major: D + C Bp (implicit) or D + R (modal); Dp */
    double *D;          /* ny x nu: D itself (the outputs' change with u at a fixed state x) */
    double *ua, *d, *v; /* nu each: interpolated input, the derivative recursion's d and v */
    /* modal */
    double complex *E, *p1, *p2; /* nm: e^{lambda h}, h phi1(lambda h), h phi2(lambda h) */
    double complex *P, *Pp;      /* nm x nu: W^H B, W^H Bp (column-major) */
    double complex *Cv;          /* ny x nm: C V */
    double *wt;                  /* nm: 2 (pair) or 1 (real eigenvalue) */
    double complex *lambda_of;   /* nm: the eigenvalues (steps of any length) */
    double complex *q, *beta, *beta1;
};

void rt_linsim_opts_default(rt_linsim_opts *o)
{
    o->rho_inf = 0.5;
    o->du = RT_LINSIM_DU_SCHEME;
}

static void alpha_params(double rho, double *am, double *af, double *ga)
{
    *am = (3.0 - rho) / (2.0 * (1.0 + rho));
    *af = 1.0 / (1.0 + rho);
    *ga = 0.5 + *am - *af;
}

void rt_linsim_symbols(const rt_linsim_opts *o, double h, double w, double complex *s_state, double complex *s_du)
{
    rt_linsim_opts def;
    if (!o) rt_linsim_opts_default(&def), o = &def;
    double am, af, ga;
    alpha_params(o->rho_inf, &am, &af, &ga);
    const double complex z = cexp(I * w * h);
    const double complex s = (am * z + 1.0 - am) * (z - 1.0) / (h * (1.0 - ga + ga * z) * (1.0 - af + af * z));
    if (s_state) *s_state = s;
    if (s_du) *s_du = o->du == RT_LINSIM_DU_CENTRAL ? I * sin(w * h) / h : s;
}

/* ---- small sparse helpers ---- */

static int csc_copy(rt_csc *dst, const rt_csc *src, rt_err *e)
{
    const int64_t nnz = src->p ? src->p[src->ncols] : 0;
    int st = rt_csc_alloc(dst, src->nrows, src->ncols, nnz, e);
    if (st) return st;
    if (src->p) {
        memcpy(dst->p, src->p, ((size_t)src->ncols + 1) * sizeof *dst->p);
        if (nnz) memcpy(dst->i, src->i, (size_t)nnz * sizeof *dst->i);
        if (nnz) memcpy(dst->x, src->x, (size_t)nnz * sizeof *dst->x);
    }
    return ROTYRE_OK;
}

static int cmp_i64(const void *a, const void *b)
{
    const int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

/* out = B + A Bp (nx x nu), rows sorted per column. */
static int csc_add_mul(rt_csc *out, const rt_csc *A, const rt_csc *Bp, const rt_csc *B, rt_err *e)
{
    const int nx = A->nrows, nu = B->ncols;
    int64_t *mark = malloc((size_t)(nx > 0 ? nx : 1) * sizeof *mark);
    double *acc = malloc((size_t)(nx > 0 ? nx : 1) * sizeof *acc);
    if (!mark || !acc) {
        free(mark), free(acc);
        return rt_err_set(e, ROTYRE_E_NOMEM, "linear simulation: out of memory (B + A Bp, n = %d)", nx);
    }
    for (int r = 0; r < nx; ++r) mark[r] = -1;
    int64_t nnz = 0;
    for (int j = 0; j < nu; ++j) {
        for (int64_t q = B->p[j]; q < B->p[j + 1]; ++q)
            if (mark[B->i[q]] != j) mark[B->i[q]] = j, ++nnz;
        for (int64_t q = Bp->p[j]; q < Bp->p[j + 1]; ++q) {
            const int64_t k = Bp->i[q];
            for (int64_t t = A->p[k]; t < A->p[k + 1]; ++t)
                if (mark[A->i[t]] != j) mark[A->i[t]] = j, ++nnz;
        }
    }
    int st = rt_csc_alloc(out, nx, nu, nnz, e);
    if (st) {
        free(mark), free(acc);
        return st;
    }
    for (int r = 0; r < nx; ++r) mark[r] = -1;
    int64_t w = 0;
    for (int j = 0; j < nu; ++j) {
        const int64_t start = w;
        out->p[j] = start;
        for (int64_t q = B->p[j]; q < B->p[j + 1]; ++q) {
            const int64_t r = B->i[q];
            if (mark[r] != j) mark[r] = j, acc[r] = 0, out->i[w++] = r;
            acc[r] += B->x[q];
        }
        for (int64_t q = Bp->p[j]; q < Bp->p[j + 1]; ++q) {
            const int64_t k = Bp->i[q];
            for (int64_t t = A->p[k]; t < A->p[k + 1]; ++t) {
                const int64_t r = A->i[t];
                if (mark[r] != j) mark[r] = j, acc[r] = 0, out->i[w++] = r;
                acc[r] += A->x[t] * Bp->x[q];
            }
        }
        qsort(out->i + start, (size_t)(w - start), sizeof *out->i, cmp_i64);
        for (int64_t q = start; q < w; ++q) out->x[q] = acc[out->i[q]];
    }
    out->p[nu] = w;
    free(mark), free(acc);
    return ROTYRE_OK;
}

/* M = I - c A with every diagonal entry stored (A's rows sorted per column). */
static int csc_shift(rt_csc *M, const rt_csc *A, double c, rt_err *e)
{
    const int n = A->ncols;
    int st = rt_csc_alloc(M, n, n, (n > 0 ? A->p[n] : 0) + n, e);
    if (st) return st;
    int64_t w = 0;
    for (int j = 0; j < n; ++j) {
        M->p[j] = w;
        int diag = 0;
        for (int64_t q = A->p[j]; q < A->p[j + 1]; ++q) {
            const int64_t r = A->i[q];
            if (!diag && r > j) M->i[w] = j, M->x[w++] = 1.0, diag = 1;
            M->i[w] = r, M->x[w] = -c * A->x[q] + (r == j ? 1.0 : 0.0), ++w;
            if (r == j) diag = 1;
        }
        if (!diag) M->i[w] = j, M->x[w++] = 1.0;
    }
    M->p[n] = w;
    return ROTYRE_OK;
}

/* dense ny x nu copy of a sparse matrix, added into out */
static void csc_add_dense(const rt_csc *S, double *out)
{
    for (int j = 0; j < S->ncols; ++j)
        for (int64_t q = S->p[j]; q < S->p[j + 1]; ++q) out[(int64_t)j * S->nrows + S->i[q]] += S->x[q];
}

/* ---- handle ---- */

void rt_linsim_free(rt_linsim *sim)
{
    if (!sim) return;
    rt_csc_free(&sim->B), rt_csc_free(&sim->Bp), rt_csc_free(&sim->Bt), rt_csc_free(&sim->C), rt_csc_free(&sim->M);
    free(sim->Lp), free(sim->Lj), free(sim->Up), free(sim->Ui), free(sim->Pr), free(sim->Qc);
    free(sim->Lx), free(sim->Ux), free(sim->rs);
    free(sim->z), free(sim->zd), free(sim->m), free(sim->rhs), free(sim->w);
    free(sim->Dt), free(sim->Dp), free(sim->D), free(sim->ua), free(sim->d), free(sim->v);
    free(sim->E), free(sim->p1), free(sim->p2), free(sim->P), free(sim->Pp), free(sim->Cv), free(sim->wt), free(sim->lambda_of);
    free(sim->q), free(sim->beta), free(sim->beta1);
    free(sim);
}

static void *zalloc(size_t n, size_t size, int *fail)
{
    void *p = calloc(n ? n : 1, size);
    if (!p) *fail = 1;
    return p;
}

/* the common part: checks, options, Dp, the small work vectors */
static int create_common(rt_linsim **out, const rt_lti *s, double h, const rt_linsim_opts *o, rt_err *e)
{
    *out = NULL;
    if (!s) return rt_err_set(e, ROTYRE_E_ARG, "linear simulation: no model");
    int st = rt_lti_check(s, e);
    if (st) return rt_err_prefix(e, st, "linear simulation");
    if (!(h > 0) || !isfinite(h)) return rt_err_set(e, ROTYRE_E_ARG, "linear simulation: step h = %g (must be > 0)", h);
    rt_linsim_opts def;
    if (!o) rt_linsim_opts_default(&def), o = &def;
    if (!(o->rho_inf >= 0.0 && o->rho_inf <= 1.0))
        return rt_err_set(e, ROTYRE_E_ARG, "linear simulation: rho_inf = %g (must be in [0, 1])", o->rho_inf);
    if (o->du != RT_LINSIM_DU_SCHEME && o->du != RT_LINSIM_DU_CENTRAL)
        return rt_err_set(e, ROTYRE_E_ARG, "linear simulation: unknown derivative option %d", o->du);
    rt_linsim *sim = calloc(1, sizeof *sim);
    if (!sim) return rt_err_set(e, ROTYRE_E_NOMEM, "linear simulation: out of memory");
    sim->nx = s->nx, sim->nu = s->nu, sim->ny = s->ny;
    sim->h = h, sim->rho = o->rho_inf, sim->du = o->du;
    alpha_params(sim->rho, &sim->am, &sim->af, &sim->ga);
    sim->c = h * sim->ga * sim->af / sim->am;
    sim->c1 = sim->c * (sim->am / sim->ga - 1.0);
    int fail = 0;
    const size_t nyu = (size_t)s->ny * (size_t)s->nu;
    sim->Dt = zalloc(nyu, sizeof *sim->Dt, &fail);
    sim->Dp = zalloc(nyu, sizeof *sim->Dp, &fail);
    sim->D = zalloc(nyu, sizeof *sim->D, &fail);
    sim->ua = zalloc((size_t)s->nu, sizeof *sim->ua, &fail);
    sim->d = zalloc((size_t)s->nu, sizeof *sim->d, &fail);
    sim->v = zalloc((size_t)s->nu, sizeof *sim->v, &fail);
    if (fail) {
        rt_linsim_free(sim);
        return rt_err_set(e, ROTYRE_E_NOMEM, "linear simulation: out of memory");
    }
    csc_add_dense(&s->D, sim->Dt);
    csc_add_dense(&s->D, sim->D);
    csc_add_dense(&s->Dp, sim->Dp);
    *out = sim;
    return ROTYRE_OK;
}

/* Factor M = I - c A (rt_lu: UMFPACK) and copy the factors out. */
static int factor(rt_linsim *sim, rt_err *e)
{
    const int64_t n = sim->nx;
    rt_lu lu;
    rt_lu_init(&lu);
    int st = rt_lu_factor(&lu, n, sim->M.p, sim->M.i, sim->M.x, e);
    if (st) {
        rt_lu_free(&lu);
        return st;
    }
    sim->lu_entries = lu.lnz + lu.unz, sim->lu_flops = lu.flops;
    int64_t lnz, unz, nr, nc, nzud, recip;
    if (umfpack_dl_get_lunz(&lnz, &unz, &nr, &nc, &nzud, lu.numeric) != UMFPACK_OK || nzud < n) {
        rt_lu_free(&lu);
        return rt_err_set(e, ROTYRE_E_SOLVER, "sparse LU (n = %lld): the factors are not available or singular",
                          (long long)n);
    }
    int fail = 0;
    sim->Lp = zalloc((size_t)n + 1, sizeof *sim->Lp, &fail), sim->Up = zalloc((size_t)n + 1, sizeof *sim->Up, &fail);
    int64_t *lj = zalloc((size_t)lnz, sizeof *lj, &fail), *ui = zalloc((size_t)unz, sizeof *ui, &fail);
    sim->Lx = zalloc((size_t)lnz, sizeof *sim->Lx, &fail), sim->Ux = zalloc((size_t)unz, sizeof *sim->Ux, &fail);
    sim->Pr = zalloc((size_t)n, sizeof *sim->Pr, &fail), sim->Qc = zalloc((size_t)n, sizeof *sim->Qc, &fail);
    sim->rs = zalloc((size_t)n, sizeof *sim->rs, &fail);
    double *dx = zalloc((size_t)n, sizeof *dx, &fail);
    if (fail) {
        free(dx), free(lj), free(ui);
        rt_lu_free(&lu);
        return rt_err_set(e, ROTYRE_E_NOMEM, "linear simulation: out of memory for the LU factors (%.3g entries)",
                          (double)(lnz + unz));
    }
    st = (int)umfpack_dl_get_numeric(sim->Lp, lj, sim->Lx, sim->Up, ui, sim->Ux, sim->Pr, sim->Qc, dx, &recip, sim->rs,
                                     lu.numeric);
    rt_lu_free(&lu);
    free(dx);
    if (st == UMFPACK_OK) {
        sim->Lj = malloc((size_t)(lnz ? lnz : 1) * sizeof *sim->Lj),
        sim->Ui = malloc((size_t)(unz ? unz : 1) * sizeof *sim->Ui);
        if (sim->Lj && sim->Ui) {
            for (int64_t q = 0; q < lnz; ++q) sim->Lj[q] = (int32_t)lj[q];
            for (int64_t q = 0; q < unz; ++q) sim->Ui[q] = (int32_t)ui[q];
        }
    }
    free(lj), free(ui);
    if (st != UMFPACK_OK)
        return rt_err_set(e, ROTYRE_E_SOLVER, "sparse LU (n = %lld): reading the factors failed (status %d)",
                          (long long)n, st);
    if (!sim->Lj || !sim->Ui)
        return rt_err_set(e, ROTYRE_E_NOMEM, "linear simulation: out of memory for the LU factors (%.3g entries)",
                          (double)(lnz + unz));
    for (int64_t i = 0; i < n; ++i) {
        if (!(sim->rs[i] != 0.0)) sim->rs[i] = 1.0;
        if (!recip) sim->rs[i] = 1.0 / sim->rs[i];
    }
    for (int64_t j = 0; j < n; ++j) /* the diagonal closes each column of U, each row of L */
        if (sim->Up[j + 1] == sim->Up[j] || sim->Ui[sim->Up[j + 1] - 1] != j || sim->Ux[sim->Up[j + 1] - 1] == 0.0 ||
            sim->Lp[j + 1] == sim->Lp[j] || sim->Lj[sim->Lp[j + 1] - 1] != j)
            return rt_err_set(e, ROTYRE_E_SOLVER, "sparse LU (n = %lld): unexpected factor layout at %lld",
                              (long long)n, (long long)j);
    return ROTYRE_OK;
}

/* x = M^-1 b through P R M Q = L U; w is work (n); b is kept */
static void lu_solve(const rt_linsim *sim, const double *b, double *x, double *w)
{
    const int64_t n = sim->nx;
    const int64_t *Lp = sim->Lp, *Up = sim->Up;
    const int32_t *Lj = sim->Lj, *Ui = sim->Ui;
    const double *Lx = sim->Lx, *Ux = sim->Ux;
    for (int64_t k = 0; k < n; ++k) { /* L w = P R b */
        const int64_t pk = sim->Pr[k];
        double s = b[pk] * sim->rs[pk];
        const int64_t end = Lp[k + 1] - 1;
        for (int64_t q = Lp[k]; q < end; ++q) s -= Lx[q] * w[Lj[q]];
        w[k] = s;
    }
    for (int64_t j = n - 1; j >= 0; --j) { /* U v = w (in place) */
        const int64_t end = Up[j + 1] - 1;
        const double vj = w[j] / Ux[end];
        w[j] = vj;
        if (vj != 0.0)
            for (int64_t q = Up[j]; q < end; ++q) w[Ui[q]] -= Ux[q] * vj;
    }
    for (int64_t k = 0; k < n; ++k) x[sim->Qc[k]] = w[k];
}

int rt_linsim_create(rt_linsim **out, const rt_lti *s, double h, const rt_linsim_opts *o, rt_err *e)
{
    if (!out) return rt_err_set(e, ROTYRE_E_ARG, "linear simulation: no handle pointer");
    *out = NULL;
    rt_linsim *sim;
    int st = create_common(&sim, s, h, o, e);
    if (st) return st;
    const int nx = s->nx;
    st = csc_copy(&sim->B, &s->B, e);
    if (!st) st = csc_copy(&sim->Bp, &s->Bp, e);
    if (!st) st = csc_copy(&sim->C, &s->C, e);
    if (!st) st = csc_add_mul(&sim->Bt, &s->A, &s->Bp, &s->B, e);
    if (!st) st = csc_shift(&sim->M, &s->A, sim->c, e);
    if (st) {
        rt_linsim_free(sim);
        return st;
    }
    /* Dt = D + C Bp */
    for (int j = 0; j < s->nu; ++j)
        for (int64_t q = s->Bp.p[j]; q < s->Bp.p[j + 1]; ++q) {
            const int64_t r = s->Bp.i[q];
            for (int64_t t = s->C.p[r]; t < s->C.p[r + 1]; ++t)
                sim->Dt[(int64_t)j * s->ny + s->C.i[t]] += s->C.x[t] * s->Bp.x[q];
        }
    int fail = 0;
    sim->z = zalloc((size_t)nx, sizeof(double), &fail);
    sim->zd = zalloc((size_t)nx, sizeof(double), &fail);
    sim->m = zalloc((size_t)nx, sizeof(double), &fail);
    sim->rhs = zalloc((size_t)nx, sizeof(double), &fail);
    sim->w = zalloc((size_t)nx, sizeof(double), &fail);
    if (fail) {
        rt_linsim_free(sim);
        return rt_err_set(e, ROTYRE_E_NOMEM, "linear simulation: out of memory (n = %d)", nx);
    }
    for (int64_t q = 0; q < sim->M.p[nx]; ++q)
        if (!isfinite(sim->M.x[q])) {
            rt_linsim_free(sim);
            return rt_err_set(e, ROTYRE_E_ARG, "linear simulation: A has a non-finite entry");
        }
    if (nx > 0) {
        st = factor(sim, e);
        if (st) {
            const double c = sim->c;
            rt_linsim_free(sim);
            return rt_err_prefix(e, st, "linear simulation: I - %.4g A", c);
        }
    }
    rt_csc_free(&sim->M); /* the factors are all the steps need */
    *out = sim;
    return ROTYRE_OK;
}

/* h phi1(z) = h (e^z - 1)/z and h phi2(z) = h (e^z - 1 - z)/z^2, z = lambda h. */
static void phi12(double complex z, double h, double complex *p1, double complex *p2)
{
    if (cabs(z) < 0.5) {
        /* phi1 = sum z^j/(j+1)!, phi2 = sum z^j/(j+2)!: 20 terms leave < 0.5^20/21! */
        double complex s1 = 0, s2 = 0, t = 1;
        double f1 = 1, f2 = 2; /* (j+1)!, (j+2)! */
        for (int j = 0; j < 20; ++j) {
            s1 += t / f1, s2 += t / f2;
            t *= z, f1 *= j + 2, f2 *= j + 3;
        }
        *p1 = h * s1, *p2 = h * s2;
    } else {
        const double complex ez = cexp(z);
        *p1 = h * (ez - 1.0) / z;
        *p2 = h * (ez - 1.0 - z) / (z * z);
    }
}

/* dst += src, refusing non-finite entries (a residual correction given by the caller) */
static int add_finite(double *dst, const double *src, size_t n, const char *what, rt_err *e)
{
    for (size_t q = 0; q < n; ++q)
        if (!isfinite(src[q])) return rt_err_set(e, ROTYRE_E_ARG, "linear simulation (modal): %s has a non-finite entry", what);
    for (size_t q = 0; q < n; ++q) dst[q] += src[q];
    return ROTYRE_OK;
}

int rt_linsim_create_modal(rt_linsim **out, const rt_lti *s, const rt_linsim_modes *md, double h,
                           const rt_linsim_opts *o, rt_err *e)
{
    if (!out) return rt_err_set(e, ROTYRE_E_ARG, "linear simulation: no handle pointer");
    *out = NULL;
    if (!md) return rt_err_set(e, ROTYRE_E_ARG, "linear simulation (modal): no modes");
    const int nmodes = md->nmodes, np = md->npoles;
    if (nmodes < 0 || np < 0)
        return rt_err_set(e, ROTYRE_E_ARG, "linear simulation (modal): %d modes, %d residual poles", nmodes, np);
    if (nmodes > 0 && (!md->lambda || !md->V || !md->W))
        return rt_err_set(e, ROTYRE_E_ARG, "linear simulation (modal): eigenvalues or eigenvectors missing");
    if (np > 0 && (!md->poles || !md->pole_res))
        return rt_err_set(e, ROTYRE_E_ARG, "linear simulation (modal): residual poles or their residues missing");
    for (int j = 0; j < np; ++j)
        if (!(creal(md->poles[j]) < 0) || !(cimag(md->poles[j]) > 0) || !isfinite(creal(md->poles[j])) ||
            !isfinite(cimag(md->poles[j])))
            return rt_err_set(e, ROTYRE_E_ARG,
                              "linear simulation (modal): residual pole %d = %g%+gi (need Re < 0, Im > 0, finite)", j,
                              creal(md->poles[j]), cimag(md->poles[j]));
    rt_linsim *sim;
    int st = create_common(&sim, s, h, o, e);
    if (st) return st;
    const int nx = s->nx, nu = s->nu, ny = s->ny;
    const int nm = nmodes + np * ny; /* the residual's poles: one coordinate per pole and output */
    sim->modal = 1, sim->nm = nm;
    int fail = 0;
    sim->E = zalloc((size_t)nm, sizeof *sim->E, &fail);
    sim->p1 = zalloc((size_t)nm, sizeof *sim->p1, &fail);
    sim->p2 = zalloc((size_t)nm, sizeof *sim->p2, &fail);
    sim->wt = zalloc((size_t)nm, sizeof *sim->wt, &fail);
    sim->lambda_of = zalloc((size_t)nm, sizeof *sim->lambda_of, &fail);
    sim->P = zalloc((size_t)nm * (size_t)nu, sizeof *sim->P, &fail);
    sim->Pp = zalloc((size_t)nm * (size_t)nu, sizeof *sim->Pp, &fail);
    sim->Cv = zalloc((size_t)ny * (size_t)nm, sizeof *sim->Cv, &fail);
    sim->q = zalloc((size_t)nm, sizeof *sim->q, &fail);
    sim->beta = zalloc((size_t)nm, sizeof *sim->beta, &fail);
    sim->beta1 = zalloc((size_t)nm, sizeof *sim->beta1, &fail);
    double *re = zalloc((size_t)nx, sizeof *re, &fail), *im = zalloc((size_t)nx, sizeof *im, &fail);
    double *cr = zalloc((size_t)ny, sizeof *cr, &fail), *ci = zalloc((size_t)ny, sizeof *ci, &fail);
    if (fail) {
        free(re), free(im), free(cr), free(ci);
        rt_linsim_free(sim);
        return rt_err_set(e, ROTYRE_E_NOMEM, "linear simulation (modal): out of memory (%d modes)", nm);
    }
    for (int k = 0; k < nmodes; ++k) {
        const double complex lam = md->lambda[k];
        const double complex *v = md->V + (int64_t)k * nx, *w = md->W + (int64_t)k * nx;
        if (!isfinite(creal(lam)) || !isfinite(cimag(lam)) || cimag(lam) < 0) {
            st = rt_err_set(e, ROTYRE_E_ARG,
                            "linear simulation (modal): eigenvalue %d = %g%+gi (give each pair once, with Im > 0)", k,
                            creal(lam), cimag(lam));
            break;
        }
        double complex wv = 0;
        for (int i = 0; i < nx; ++i) wv += conj(w[i]) * v[i];
        if (!(cabs(wv - 1.0) <= 1e-6)) {
            st = rt_err_set(e, ROTYRE_E_ARG, "linear simulation (modal): mode %d: w^H v = %g%+gi (must be 1)", k,
                            creal(wv), cimag(wv));
            break;
        }
        sim->wt[k] = cimag(lam) > 0 ? 2.0 : 1.0;
        sim->lambda_of[k] = lam;
        sim->E[k] = cexp(lam * h);
        phi12(lam * h, h, &sim->p1[k], &sim->p2[k]);
        /* C v */
        for (int i = 0; i < nx; ++i) re[i] = creal(v[i]), im[i] = cimag(v[i]);
        memset(cr, 0, (size_t)ny * sizeof *cr), memset(ci, 0, (size_t)ny * sizeof *ci);
        rt_csc_gemv(&s->C, 1.0, re, cr);
        rt_csc_gemv(&s->C, 1.0, im, ci);
        for (int i = 0; i < ny; ++i) sim->Cv[(int64_t)k * ny + i] = cr[i] + I * ci[i];
        /* w^H B, w^H Bp */
        for (int j = 0; j < nu; ++j) {
            double complex sb = 0, sp = 0;
            for (int64_t q = s->B.p[j]; q < s->B.p[j + 1]; ++q) sb += conj(w[s->B.i[q]]) * s->B.x[q];
            for (int64_t q = s->Bp.p[j]; q < s->Bp.p[j + 1]; ++q) sp += conj(w[s->Bp.i[q]]) * s->Bp.x[q];
            sim->P[(int64_t)j * nm + k] = sb, sim->Pp[(int64_t)j * nm + k] = sp;
        }
        if (!isfinite(creal(sim->E[k])) || !isfinite(cimag(sim->E[k])) || !isfinite(creal(sim->p2[k]))) {
            st = rt_err_set(e, ROTYRE_E_ARG,
                            "linear simulation (modal): mode %d: e^{lambda h} overflows (lambda = %g%+gi)", k,
                            creal(lam), cimag(lam));
            break;
        }
    }
    free(re), free(im), free(cr), free(ci);
    for (int j = 0; j < np && !st; ++j) /* the residual's poles: Cv = e_i, P = its row of the residue */
        for (int i = 0; i < ny && !st; ++i) {
            const int k = nmodes + j * ny + i;
            const double complex p = md->poles[j];
            sim->wt[k] = 2.0, sim->lambda_of[k] = p, sim->E[k] = cexp(p * h);
            phi12(p * h, h, &sim->p1[k], &sim->p2[k]);
            sim->Cv[(int64_t)k * ny + i] = 1.0;
            for (int c = 0; c < nu; ++c) {
                const double complex r = md->pole_res[(size_t)j * ny * nu + (size_t)c * ny + i];
                if (!isfinite(creal(r)) || !isfinite(cimag(r)))
                    st = rt_err_set(e, ROTYRE_E_ARG, "linear simulation (modal): residue of pole %d not finite", j);
                sim->P[(int64_t)c * nm + k] = r;
            }
        }
    if (!st && md->R) st = add_finite(sim->Dt, md->R, (size_t)ny * (size_t)nu, "R", e);
    if (!st && md->R) st = add_finite(sim->D, md->R, (size_t)ny * (size_t)nu, "R", e); /* the left-out modes: quasi-static */
    if (!st && md->R1) st = add_finite(sim->Dp, md->R1, (size_t)ny * (size_t)nu, "R1", e);
    if (st) {
        rt_linsim_free(sim);
        return st;
    }
    *out = sim;
    return ROTYRE_OK;
}

void rt_linsim_get_info(const rt_linsim *sim, rt_linsim_info *info)
{
    memset(info, 0, sizeof *info);
    if (!sim) return;
    info->modal = sim->modal;
    info->nx = sim->nx, info->nu = sim->nu, info->ny = sim->ny, info->nmodes = sim->nm;
    info->h = sim->h, info->rho_inf = sim->rho;
    info->alpha_m = sim->am, info->alpha_f = sim->af, info->gamma = sim->ga, info->c = sim->c;
    info->lu_entries = sim->lu_entries, info->factor_flops = sim->lu_flops;
}

/* ---- run ---- */

/* The scheme's own du/dt (RT_LINSIM_DU_SCHEME) advanced from the sample u0 to the next, u1:
 * u_k = u_{k-1} + h ((1 - gamma) d_{k-1} + gamma d_k);
 * alpha_m d_k + (1 - alpha_m) d_{k-1} = (1 - alpha_f) v_{k-1} + alpha_f v_k */
static void scheme_derivative(const rt_linsim *sim, const double *u0, const double *u1, double *d, double *v)
{
    const double am = sim->am, af = sim->af, ga = sim->ga, h = sim->h;
    for (int j = 0; j < sim->nu; ++j) {
        const double dn = ((u1[j] - u0[j]) / h - (1.0 - ga) * d[j]) / ga;
        v[j] = (am * dn + (1.0 - am) * d[j] - (1.0 - af) * v[j]) / af;
        d[j] = dn;
    }
}

/* du/dt at sample k into sim->v (central, or the scheme's recursion advanced from k-1 to k). */
static void derivative(rt_linsim *sim, int64_t k, int64_t n, const double *u)
{
    const int nu = sim->nu;
    const double h = sim->h;
    const double *uk = u + k * nu;
    if (k == 0 || n < 3) {
        for (int j = 0; j < nu; ++j) {
            double v = 0;
            if (n >= 3 && k == 0) v = (-3.0 * uk[j] + 4.0 * uk[nu + j] - uk[2 * nu + j]) / (2 * h);
            else if (n == 2) v = (u[nu + j] - u[j]) / h;
            sim->v[j] = sim->d[j] = v;
        }
        return;
    }
    if (sim->modal || sim->du == RT_LINSIM_DU_CENTRAL) {
        for (int j = 0; j < nu; ++j)
            sim->v[j] = k + 1 < n ? (uk[nu + j] - uk[j - nu]) / (2 * h)
                                  : (3.0 * uk[j] - 4.0 * uk[j - nu] + uk[j - 2 * nu]) / (2 * h);
        return;
    }
    scheme_derivative(sim, uk - nu, uk, sim->d, sim->v);
}

/* y = Dt u + Dp v (+ what the caller added before) */
static void feedthrough(const rt_linsim *sim, const double *uk, double *y)
{
    rt_linsim_feedthrough(sim, uk, sim->v, y);
}

static int finite_row(const double *y, int ny)
{
    for (int i = 0; i < ny; ++i)
        if (!isfinite(y[i])) return 0;
    return 1;
}

/* One generalized-alpha step of z, zd from the input uk to uk1 (sim's work vectors). */
static void implicit_advance(rt_linsim *sim, double *z, double *zd, const double *uk, const double *uk1)
{
    const int nx = sim->nx, nu = sim->nu;
    const double h = sim->h, af = sim->af, ga = sim->ga, c = sim->c, c1 = sim->c1;
    double *m = sim->m, *rhs = sim->rhs;
    for (int j = 0; j < nu; ++j) sim->ua[j] = (1.0 - af) * uk[j] + af * uk1[j];
    /* (I - c A) z_{k+alpha_f} = z_k + c1 z'_k + c Bt u(t_k + alpha_f h) */
    if (c1 != 0.0)
        for (int i = 0; i < nx; ++i) rhs[i] = z[i] + c1 * zd[i];
    else memcpy(rhs, z, (size_t)nx * sizeof *rhs);
    rt_csc_gemv(&sim->Bt, c, sim->ua, rhs);
    lu_solve(sim, rhs, m, sim->w);
    const double ia = 1.0 / af, g1 = 1.0 - 1.0 / ga, ihg = 1.0 / (h * ga);
    for (int i = 0; i < nx; ++i) {
        const double dz = (m[i] - z[i]) * ia;
        zd[i] = g1 * zd[i] + dz * ihg;
        z[i] += dz;
    }
}

static int run_implicit(rt_linsim *sim, int64_t n, const double *u, double *y, rt_err *e)
{
    const int nx = sim->nx, nu = sim->nu, ny = sim->ny;
    const double h = sim->h;
    double *z = sim->z, *zd = sim->zd;
    /* x(0) = 0: z0 = -Bp u0, z'(0) = A z0 + (B + A Bp) u0 = B u0 */
    memset(z, 0, (size_t)nx * sizeof *z), memset(zd, 0, (size_t)nx * sizeof *zd);
    rt_csc_gemv(&sim->Bp, -1.0, u, z);
    rt_csc_gemv(&sim->B, 1.0, u, zd);
    derivative(sim, 0, n, u);
    memset(y, 0, (size_t)ny * sizeof *y);
    rt_csc_gemv(&sim->C, 1.0, z, y);
    feedthrough(sim, u, y);
    for (int64_t k = 0; k + 1 < n; ++k) {
        const double *uk = u + k * nu, *uk1 = uk + nu;
        implicit_advance(sim, z, zd, uk, uk1);
        double *yk = y + (k + 1) * ny;
        memset(yk, 0, (size_t)ny * sizeof *yk);
        rt_csc_gemv(&sim->C, 1.0, z, yk);
        derivative(sim, k + 1, n, u);
        feedthrough(sim, uk1, yk);
        if (!finite_row(yk, ny))
            return rt_err_set(e, ROTYRE_E_SOLVER,
                              "linear simulation: the response is not finite at step %lld (t = %g s)", (long long)k + 1,
                              (double)(k + 1) * h);
    }
    return ROTYRE_OK;
}

static void project(const rt_linsim *sim, const double *uk, double complex *out)
{
    const int nm = sim->nm;
    for (int k = 0; k < nm; ++k) out[k] = 0;
    for (int j = 0; j < sim->nu; ++j) {
        const double a = uk[j];
        if (a == 0.0) continue;
        const double complex *p = sim->P + (int64_t)j * nm;
        for (int k = 0; k < nm; ++k) out[k] += p[k] * a;
    }
}

static int run_modal(rt_linsim *sim, int64_t n, const double *u, double *y, rt_err *e)
{
    const int nm = sim->nm, nu = sim->nu, ny = sim->ny;
    const double ih = 1.0 / sim->h;
    double complex *q = sim->q, *beta = sim->beta, *beta1 = sim->beta1;
    for (int k = 0; k < nm; ++k) q[k] = 0;
    project(sim, u, beta);
    derivative(sim, 0, n, u);
    memset(y, 0, (size_t)ny * sizeof *y);
    feedthrough(sim, u, y);
    for (int64_t k = 0; k + 1 < n; ++k) {
        const double *uk = u + k * nu, *uk1 = uk + nu;
        project(sim, uk1, beta1);
        /* q' = lambda q + beta(t) + gamma on the step: beta linear, gamma = W^H Bp (du / h) */
        for (int t = 0; t < nm; ++t) q[t] = sim->E[t] * q[t] + sim->p1[t] * beta[t] + sim->p2[t] * (beta1[t] - beta[t]);
        for (int j = 0; j < nu; ++j) {
            const double du = (uk1[j] - uk[j]) * ih;
            if (du == 0.0) continue;
            const double complex *pp = sim->Pp + (int64_t)j * nm;
            for (int t = 0; t < nm; ++t) q[t] += sim->p1[t] * pp[t] * du;
        }
        double complex *sw = beta;
        beta = beta1, beta1 = sw;
        double *yk = y + (k + 1) * ny;
        memset(yk, 0, (size_t)ny * sizeof *yk);
        for (int t = 0; t < nm; ++t) {
            const double complex *cv = sim->Cv + (int64_t)t * ny;
            const double complex qt = q[t];
            const double w = sim->wt[t];
            for (int i = 0; i < ny; ++i) yk[i] += w * creal(cv[i] * qt);
        }
        derivative(sim, k + 1, n, u);
        feedthrough(sim, uk1, yk);
        if (!finite_row(yk, ny))
            return rt_err_set(e, ROTYRE_E_SOLVER,
                              "linear simulation (modal): the response is not finite at step %lld (t = %g s)",
                              (long long)k + 1, (double)(k + 1) * sim->h);
    }
    return ROTYRE_OK;
}

int rt_linsim_run(rt_linsim *sim, int64_t nsteps, const double *u, double *y, rt_err *e)
{
    if (!sim) return rt_err_set(e, ROTYRE_E_ARG, "linear simulation: no handle");
    if (nsteps < 1) return rt_err_set(e, ROTYRE_E_ARG, "linear simulation: %lld samples", (long long)nsteps);
    if ((sim->nu > 0 && !u) || (sim->ny > 0 && !y))
        return rt_err_set(e, ROTYRE_E_ARG, "linear simulation: no input or output array");
    for (int64_t q = 0; q < nsteps * sim->nu; ++q)
        if (!isfinite(u[q]))
            return rt_err_set(e, ROTYRE_E_ARG, "linear simulation: input %lld at sample %lld is not finite",
                              (long long)(q % sim->nu), (long long)(q / sim->nu));
    double none = 0; /* stands in for an empty input or output array */
    if (sim->nu == 0) u = &none;
    if (sim->ny == 0) y = &none;
    return sim->modal ? run_modal(sim, nsteps, u, y, e) : run_implicit(sim, nsteps, u, y, e);
}

/* ---- step by step ---- */

int rt_linsim_state_alloc(rt_linsim_state *s, const rt_linsim *sim, rt_err *e)
{
    memset(s, 0, sizeof *s);
    if (!sim) return rt_err_set(e, ROTYRE_E_ARG, "linear simulation state: no handle");
    int fail = 0;
    s->nx = sim->nx, s->nu = sim->nu;
    s->z = zalloc((size_t)sim->nx, sizeof *s->z, &fail), s->zd = zalloc((size_t)sim->nx, sizeof *s->zd, &fail);
    s->u = zalloc((size_t)sim->nu, sizeof *s->u, &fail), s->d = zalloc((size_t)sim->nu, sizeof *s->d, &fail);
    s->v = zalloc((size_t)sim->nu, sizeof *s->v, &fail);
    if (sim->modal) {
        s->nm = sim->nm;
        s->q = zalloc((size_t)sim->nm, sizeof *s->q, &fail), s->beta = zalloc((size_t)sim->nm, sizeof *s->beta, &fail);
    }
    if (fail) {
        rt_linsim_state_free(s);
        return rt_err_set(e, ROTYRE_E_NOMEM, "linear simulation state: out of memory (n = %d)", sim->nx);
    }
    return ROTYRE_OK;
}

void rt_linsim_state_free(rt_linsim_state *s)
{
    if (!s) return;
    free(s->z), free(s->zd), free(s->u), free(s->d), free(s->v), free(s->q), free(s->beta);
    memset(s, 0, sizeof *s);
}

void rt_linsim_state_copy(rt_linsim_state *dst, const rt_linsim_state *src)
{
    memcpy(dst->z, src->z, (size_t)src->nx * sizeof *dst->z);
    memcpy(dst->zd, src->zd, (size_t)src->nx * sizeof *dst->zd);
    memcpy(dst->u, src->u, (size_t)src->nu * sizeof *dst->u);
    memcpy(dst->d, src->d, (size_t)src->nu * sizeof *dst->d);
    memcpy(dst->v, src->v, (size_t)src->nu * sizeof *dst->v);
    if (src->nm) memcpy(dst->q, src->q, (size_t)src->nm * sizeof *dst->q);
    if (src->nm) memcpy(dst->beta, src->beta, (size_t)src->nm * sizeof *dst->beta);
}

static int stepping_handle(const rt_linsim *sim, const rt_linsim_state *s, rt_err *e)
{
    if (!sim || !s || !s->z) return rt_err_set(e, ROTYRE_E_ARG, "linear simulation step: no handle or state");
    if (sim->modal || sim->du != RT_LINSIM_DU_SCHEME)
        return rt_err_set(e, ROTYRE_E_ARG,
                          "linear simulation step: only the full implicit integrator with its own derivative steps");
    if (s->nx != sim->nx || s->nu != sim->nu)
        return rt_err_set(e, ROTYRE_E_ARG, "linear simulation step: a state of another model (%d, %d states, inputs)",
                          s->nx, s->nu);
    return ROTYRE_OK;
}

int rt_linsim_state_set(const rt_linsim *sim, rt_linsim_state *s, const double *x0, const double *xd0,
                        const double *u0, const double *ud0, rt_err *e)
{
    int st = stepping_handle(sim, s, e);
    if (st) return st;
    const int nx = sim->nx, nu = sim->nu;
    for (int i = 0; i < nx; ++i) s->z[i] = x0 ? x0[i] : 0.0, s->zd[i] = xd0 ? xd0[i] : 0.0;
    for (int j = 0; j < nu; ++j) s->u[j] = u0 ? u0[j] : 0.0, s->d[j] = s->v[j] = ud0 ? ud0[j] : 0.0;
    rt_csc_gemv(&sim->Bp, -1.0, s->u, s->z);
    rt_csc_gemv(&sim->Bp, -1.0, s->v, s->zd);
    for (int i = 0; i < nx; ++i)
        if (!isfinite(s->z[i]) || !isfinite(s->zd[i]))
            return rt_err_set(e, ROTYRE_E_ARG, "linear simulation state: state %d is not finite", i);
    return ROTYRE_OK;
}

int rt_linsim_step(rt_linsim *sim, rt_linsim_state *s, const double *u1, double *y1, rt_err *e)
{
    int st = stepping_handle(sim, s, e);
    if (st) return st;
    for (int j = 0; j < sim->nu; ++j)
        if (!isfinite(u1[j])) return rt_err_set(e, ROTYRE_E_ARG, "linear simulation step: input %d is not finite", j);
    implicit_advance(sim, s->z, s->zd, s->u, u1);
    scheme_derivative(sim, s->u, u1, s->d, s->v);
    memcpy(s->u, u1, (size_t)sim->nu * sizeof *s->u);
    if (y1) {
        memset(y1, 0, (size_t)sim->ny * sizeof *y1);
        rt_csc_gemv(&sim->C, 1.0, s->z, y1);
        rt_linsim_feedthrough(sim, s->u, s->v, y1);
        if (!finite_row(y1, sim->ny))
            return rt_err_set(e, ROTYRE_E_SOLVER, "linear simulation step: the response is not finite");
    }
    return ROTYRE_OK;
}

void rt_linsim_state_cz(const rt_linsim *sim, const rt_linsim_state *s, double *cz, double *czd)
{
    if (cz) memset(cz, 0, (size_t)sim->ny * sizeof *cz), rt_csc_gemv(&sim->C, 1.0, s->z, cz);
    if (czd) memset(czd, 0, (size_t)sim->ny * sizeof *czd), rt_csc_gemv(&sim->C, 1.0, s->zd, czd);
}

void rt_linsim_feedthrough(const rt_linsim *sim, const double *u, const double *v, double *y)
{
    const int nu = sim->nu, ny = sim->ny;
    for (int j = 0; j < nu; ++j) {
        const double *dt = sim->Dt + (int64_t)j * ny, *dp = sim->Dp + (int64_t)j * ny;
        for (int i = 0; i < ny; ++i) y[i] += dt[i] * u[j] + dp[i] * v[j];
    }
}

void rt_linsim_direct(const rt_linsim *sim, const double *du, const double *dv, double *y)
{
    const int nu = sim->nu, ny = sim->ny;
    for (int j = 0; j < nu; ++j) {
        const double *d = sim->D + (int64_t)j * ny, *dp = sim->Dp + (int64_t)j * ny;
        const double a = du ? du[j] : 0.0, b = dv ? dv[j] : 0.0;
        if (a != 0.0 || b != 0.0)
            for (int i = 0; i < ny; ++i) y[i] += d[i] * a + dp[i] * b;
    }
}

/* ---- modal, step by step (any step length: exact for an input linear over the step) ---- */

static int modal_handle(const rt_linsim *sim, const rt_linsim_state *s, rt_err *e)
{
    if (!sim || !s || !s->u) return rt_err_set(e, ROTYRE_E_ARG, "modal linear step: no handle or state");
    if (!sim->modal || s->nm != sim->nm || s->nu != sim->nu)
        return rt_err_set(e, ROTYRE_E_ARG, "modal linear step: not a modal handle, or a state of another one");
    return ROTYRE_OK;
}

int rt_linsim_state_rest_modal(const rt_linsim *sim, rt_linsim_state *s, const double *u0, rt_err *e)
{
    int st = modal_handle(sim, s, e);
    if (st) return st;
    for (int j = 0; j < sim->nu; ++j) s->u[j] = u0 ? u0[j] : 0.0, s->d[j] = s->v[j] = 0.0;
    project(sim, s->u, s->beta);
    /* each mode at rest: lambda q + w^H B u0 = 0 */
    for (int k = 0; k < sim->nm; ++k) {
        const double complex lam = sim->lambda_of[k];
        if (cabs(lam) < 1e-12 && cabs(s->beta[k]) > 0)
            return rt_err_set(e, ROTYRE_E_SOLVER, "modal linear step: mode %d has lambda = 0 and is driven at rest", k);
        s->q[k] = cabs(lam) < 1e-12 ? 0.0 : -s->beta[k] / lam;
    }
    return ROTYRE_OK;
}

int rt_linsim_modal_step(rt_linsim *sim, rt_linsim_state *s, double dt, const double *u1, double *y1, rt_err *e)
{
    int st = modal_handle(sim, s, e);
    if (st) return st;
    if (!(dt > 0) || !isfinite(dt)) return rt_err_set(e, ROTYRE_E_ARG, "modal linear step: step %g s", dt);
    const int nm = sim->nm, nu = sim->nu;
    for (int j = 0; j < nu; ++j)
        if (!isfinite(u1[j])) return rt_err_set(e, ROTYRE_E_ARG, "modal linear step: input %d is not finite", j);
    double complex *b1 = sim->beta1;
    project(sim, u1, b1);
    for (int j = 0; j < nu; ++j) s->v[j] = (u1[j] - s->u[j]) / dt;
    for (int k = 0; k < nm; ++k) {
        double complex p1, p2;
        const double complex z = sim->lambda_of[k] * dt;
        phi12(z, dt, &p1, &p2);
        double complex g = 0; /* W^H Bp du/dt */
        for (int j = 0; j < nu; ++j)
            if (s->v[j] != 0.0) g += sim->Pp[(int64_t)j * nm + k] * s->v[j];
        s->q[k] = cexp(z) * s->q[k] + p1 * (s->beta[k] + g) + p2 * (b1[k] - s->beta[k]);
    }
    memcpy(s->beta, b1, (size_t)nm * sizeof *b1);
    memcpy(s->u, u1, (size_t)nu * sizeof *u1);
    if (y1) {
        rt_linsim_state_output(sim, s, y1);
        if (!finite_row(y1, sim->ny)) return rt_err_set(e, ROTYRE_E_SOLVER, "modal linear step: the response is not finite");
    }
    return ROTYRE_OK;
}

void rt_linsim_state_output(const rt_linsim *sim, const rt_linsim_state *s, double *y)
{
    const int ny = sim->ny;
    memset(y, 0, (size_t)ny * sizeof *y);
    if (sim->modal) {
        for (int k = 0; k < sim->nm; ++k) {
            const double complex *cv = sim->Cv + (int64_t)k * ny;
            for (int i = 0; i < ny; ++i) y[i] += sim->wt[k] * creal(cv[i] * s->q[k]);
        }
    } else {
        rt_csc_gemv(&sim->C, 1.0, s->z, y);
    }
    rt_linsim_feedthrough(sim, s->u, s->v, y);
}
