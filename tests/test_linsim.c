/*
 * rt_linsim (linear/linsim.c, docs/theory.md §17.3) on synthetic sparse systems with known
 * answers:
 *  (a) a base-excited damped oscillator (B, Bp, C, D, Dp all nonzero): step and sine
 *      responses against the analytic solution; second-order convergence in h for
 *      rho_inf = 1 (trapezoid), 0.5, 0 and both derivative options; the modal integrator
 *      exact (roundoff) for the step, second order for the sine.
 *  (b) steady sine response of a chain with stiff internal states, Bp and Dp: equals the
 *      discrete system G(s_e) (rt_linsim_symbols) to 1e-8, and differs from G(i w) (dense
 *      zgesv) by no more than the frequency-warping bound |s_e - i w| max |G'|.
 *  (c) stiff states (-1e4, -1e5, -1e6 1/s) driven by a step: the trapezoid rings (sign
 *      alternation, ratio (2 + h lambda)/(2 - h lambda)); generalized-alpha rho_inf = 0.5
 *      damps it below the bound (k + 1) rho^k of its amplification.
 *  (d) modal (all modes, dgeev) vs full implicit: difference O(h^2); a truncated basis with
 *      the static residual gets the static gain exactly.
 *  (e) bad arguments; timing (printed only): 5 s at 10 kHz, n ~ 20000, 12 inputs, 6 outputs.
 */
#include <complex.h>
#include <lapacke.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "linsim.h"
#include "rotyre/rotyre.h"
#include "wall_clock.h"

static uint64_t rng = 88172645463325252ull;
static double urand(void) /* [0, 1) */
{
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

/* ---- triplets -> CSC (duplicates summed, rows ascending) --------------------------------- */

typedef struct trip {
    int nr, nc, cnt, cap;
    int *r, *c;
    double *v;
} trip;

static void trip_init(trip *t, int nr, int nc)
{
    memset(t, 0, sizeof *t);
    t->nr = nr, t->nc = nc;
}

static void trip_add(trip *t, int r, int c, double v)
{
    if (t->cnt == t->cap) {
        t->cap = t->cap ? 2 * t->cap : 256;
        t->r = realloc(t->r, (size_t)t->cap * sizeof *t->r);
        t->c = realloc(t->c, (size_t)t->cap * sizeof *t->c);
        t->v = realloc(t->v, (size_t)t->cap * sizeof *t->v);
        if (!t->r || !t->c || !t->v) abort();
    }
    t->r[t->cnt] = r, t->c[t->cnt] = c, t->v[t->cnt++] = v;
}

static int cmp_rc_n;
static const trip *cmp_t;
static int cmp_idx(const void *a, const void *b)
{
    const int x = *(const int *)a, y = *(const int *)b;
    const long kx = (long)cmp_t->c[x] * cmp_rc_n + cmp_t->r[x], ky = (long)cmp_t->c[y] * cmp_rc_n + cmp_t->r[y];
    return (kx > ky) - (kx < ky);
}

static void trip_csc(trip *t, rt_csc *m)
{
    rt_err e;
    int *idx = malloc((size_t)(t->cnt ? t->cnt : 1) * sizeof *idx);
    if (!idx) abort();
    for (int k = 0; k < t->cnt; ++k) idx[k] = k;
    cmp_rc_n = t->nr, cmp_t = t;
    qsort(idx, (size_t)t->cnt, sizeof *idx, cmp_idx);
    if (rt_csc_alloc(m, t->nr, t->nc, t->cnt, &e)) abort();
    int64_t w = 0;
    int col = 0;
    m->p[0] = 0;
    for (int q = 0; q < t->cnt; ++q) {
        const int k = idx[q];
        while (col < t->c[k]) m->p[++col] = w;
        if (w > m->p[col] && m->i[w - 1] == t->r[k]) m->x[w - 1] += t->v[k];
        else m->i[w] = t->r[k], m->x[w++] = t->v[k];
    }
    while (col < t->nc) m->p[++col] = w;
    free(idx);
    free(t->r), free(t->c), free(t->v);
    memset(t, 0, sizeof *t);
}

/* an LTI from six triplet lists */
typedef struct sysb {
    trip A, B, Bp, C, D, Dp;
} sysb;

static void sysb_init(sysb *b, int nx, int nu, int ny)
{
    trip_init(&b->A, nx, nx), trip_init(&b->B, nx, nu), trip_init(&b->Bp, nx, nu);
    trip_init(&b->C, ny, nx), trip_init(&b->D, ny, nu), trip_init(&b->Dp, ny, nu);
}

static void sysb_build(sysb *b, rt_lti *s)
{
    memset(s, 0, sizeof *s);
    s->nx = b->A.nr, s->nu = b->B.nc, s->ny = b->C.nr;
    trip_csc(&b->A, &s->A), trip_csc(&b->B, &s->B), trip_csc(&b->Bp, &s->Bp);
    trip_csc(&b->C, &s->C), trip_csc(&b->D, &s->D), trip_csc(&b->Dp, &s->Dp);
    rt_err e;
    if (rt_lti_check(s, &e)) {
        fprintf(stderr, "bad test model: %s\n", e.msg);
        abort();
    }
}

static void csc_dense(const rt_csc *m, double *a) /* column-major, zeroed first */
{
    memset(a, 0, (size_t)m->nrows * (size_t)m->ncols * sizeof *a);
    for (int c = 0; c < m->ncols; ++c)
        for (int64_t q = m->p[c]; q < m->p[c + 1]; ++q) a[(int64_t)c * m->nrows + m->i[q]] += m->x[q];
}

/* ---- dense transfer function G(s) = C (sI - A)^-1 (B + s Bp) + D + s_du Dp ---------------- */

/* G (ny x nu, column-major); dG (optional): dG/ds (with s_du = s). */
static void dense_G(const rt_lti *s, double complex sv, double complex s_du, double complex *G, double complex *dG)
{
    const int n = s->nx, nu = s->nu, ny = s->ny;
    double *a = malloc(sizeof(double) * (size_t)n * n), *b = malloc(sizeof(double) * (size_t)n * nu),
           *bp = malloc(sizeof(double) * (size_t)n * nu), *c = malloc(sizeof(double) * (size_t)ny * n),
           *d = malloc(sizeof(double) * (size_t)ny * nu), *dp = malloc(sizeof(double) * (size_t)ny * nu);
    double complex *M = malloc(sizeof(double complex) * (size_t)n * n),
                   *X = malloc(sizeof(double complex) * (size_t)n * 2 * nu);
    lapack_int *ipiv = malloc(sizeof(lapack_int) * (size_t)(n ? n : 1));
    if (!a || !b || !bp || !c || !d || !dp || !M || !X || !ipiv) abort();
    csc_dense(&s->A, a), csc_dense(&s->B, b), csc_dense(&s->Bp, bp);
    csc_dense(&s->C, c), csc_dense(&s->D, d), csc_dense(&s->Dp, dp);
    for (int k = 0; k < n * n; ++k) M[k] = -a[k];
    for (int k = 0; k < n; ++k) M[k * n + k] += sv;
    for (int k = 0; k < n * nu; ++k) X[k] = b[k] + sv * bp[k];
    if (LAPACKE_zgesv(LAPACK_COL_MAJOR, n, nu, (lapack_complex_double *)M, n, ipiv, (lapack_complex_double *)X, n))
        abort();
    /* dG: C (sI-A)^-1 [Bp - X] + Dp */
    if (dG) {
        for (int k = 0; k < n * nu; ++k) X[n * nu + k] = bp[k] - X[k];
        if (LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'N', n, nu, (lapack_complex_double *)M, n, ipiv,
                           (lapack_complex_double *)(X + n * nu), n))
            abort();
    }
    for (int j = 0; j < nu; ++j)
        for (int i = 0; i < ny; ++i) {
            double complex g = d[j * ny + i] + s_du * dp[j * ny + i], dg = dp[j * ny + i];
            for (int k = 0; k < n; ++k) {
                g += c[k * ny + i] * X[j * n + k];
                if (dG) dg += c[k * ny + i] * X[n * nu + j * n + k];
            }
            G[j * ny + i] = g;
            if (dG) dG[j * ny + i] = dg;
        }
    free(a), free(b), free(bp), free(c), free(d), free(dp), free(M), free(X), free(ipiv);
}

/* ---- modal basis from dgeev: one of each pair (Im > 0), real ones once, W^H V = I ---------- */

typedef struct basis {
    int nm;
    double complex *lam, *V, *W;
    double *R;
} basis;

static void basis_free(basis *b) { free(b->lam), free(b->V), free(b->W), free(b->R); }

/* all eigenpairs with |lambda| <= lam_max (0: all); R = G(0) - G_modal(0) */
static void modal_basis(const rt_lti *s, double lam_max, basis *bs)
{
    const int n = s->nx, nu = s->nu, ny = s->ny;
    double *a = malloc(sizeof(double) * (size_t)n * n), *vl = malloc(sizeof(double) * (size_t)n * n),
           *vr = malloc(sizeof(double) * (size_t)n * n), *wr = malloc(sizeof(double) * (size_t)n),
           *wi = malloc(sizeof(double) * (size_t)n);
    if (!a || !vl || !vr || !wr || !wi) abort();
    csc_dense(&s->A, a);
    if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'V', 'V', n, a, n, wr, wi, vl, n, vr, n)) abort();
    bs->lam = malloc(sizeof(double complex) * (size_t)n);
    bs->V = malloc(sizeof(double complex) * (size_t)n * n);
    bs->W = malloc(sizeof(double complex) * (size_t)n * n);
    bs->R = calloc((size_t)ny * nu, sizeof(double));
    if (!bs->lam || !bs->V || !bs->W || !bs->R) abort();
    bs->nm = 0;
    for (int j = 0; j < n; ++j) {
        const int pair = wi[j] != 0;
        if (wi[j] < 0) continue;
        const double complex lam = wr[j] + I * wi[j];
        if (lam_max > 0 && cabs(lam) > lam_max) {
            if (pair) ++j;
            continue;
        }
        double complex *v = bs->V + (size_t)bs->nm * n, *w = bs->W + (size_t)bs->nm * n;
        for (int i = 0; i < n; ++i) {
            v[i] = vr[j * n + i] + (pair ? I * vr[(j + 1) * n + i] : 0);
            w[i] = vl[j * n + i] + (pair ? I * vl[(j + 1) * n + i] : 0);
        }
        double complex wv = 0;
        for (int i = 0; i < n; ++i) wv += conj(w[i]) * v[i];
        for (int i = 0; i < n; ++i) w[i] /= conj(wv);
        bs->lam[bs->nm++] = lam;
        if (pair) ++j;
    }
    /* R = G(0) - sum_k wt Re(C v w^H B / (-lambda)) - D */
    double complex *G0 = malloc(sizeof(double complex) * (size_t)ny * nu);
    double *c = malloc(sizeof(double) * (size_t)ny * n), *b = malloc(sizeof(double) * (size_t)n * nu),
           *d = malloc(sizeof(double) * (size_t)ny * nu);
    if (!G0 || !c || !b || !d) abort();
    dense_G(s, 0, 0, G0, NULL);
    csc_dense(&s->C, c), csc_dense(&s->B, b), csc_dense(&s->D, d);
    for (int j = 0; j < nu; ++j)
        for (int i = 0; i < ny; ++i) {
            double r = creal(G0[j * ny + i]) - d[j * ny + i];
            for (int k = 0; k < bs->nm; ++k) {
                double complex cv = 0, wb = 0;
                for (int q = 0; q < n; ++q) cv += c[q * ny + i] * bs->V[(size_t)k * n + q];
                for (int q = 0; q < n; ++q) wb += conj(bs->W[(size_t)k * n + q]) * b[j * n + q];
                r -= (cimag(bs->lam[k]) > 0 ? 2.0 : 1.0) * creal(cv * wb / (-bs->lam[k]));
            }
            bs->R[j * ny + i] = r;
        }
    free(G0), free(c), free(b), free(d);
    free(a), free(vl), free(vr), free(wr), free(wi);
}

static int modal_sim(rt_linsim **sim, const rt_lti *s, const basis *bs, double h, const rt_linsim_opts *o)
{
    rt_linsim_modes md = {bs->nm, bs->lam, bs->V, bs->W, bs->R, NULL, 0, NULL, NULL};
    rt_err e;
    int st = rt_linsim_create_modal(sim, s, &md, h, o, &e);
    if (st) fprintf(stderr, "modal create: %s\n", e.msg);
    return st;
}

static double *run_sim(rt_linsim *sim, const rt_lti *s, int64_t n, const double *u)
{
    double *y = malloc(sizeof(double) * (size_t)n * (size_t)s->ny);
    rt_err e;
    if (!y) abort();
    int st = rt_linsim_run(sim, n, u, y, &e);
    if (st) fprintf(stderr, "run: %s\n", e.msg);
    CHECK(st == ROTYRE_OK);
    return y;
}

static double *simulate(const rt_lti *s, double h, double rho, int du, int64_t n, const double *u)
{
    rt_linsim_opts o = {rho, du};
    rt_linsim *sim;
    rt_err e;
    int st = rt_linsim_create(&sim, s, h, &o, &e);
    if (st) fprintf(stderr, "create: %s\n", e.msg);
    CHECK(st == ROTYRE_OK);
    if (st) return NULL;
    double *y = run_sim(sim, s, n, u);
    rt_linsim_free(sim);
    return y;
}

/* ---- (a) base-excited oscillator: F = k (x - u) + c (x' - u'), outputs F and x ------------ */

static const double OSC_M = 1.0, OSC_F = 20.0, OSC_Z = 0.05;

static void osc_model(rt_lti *s)
{
    const double w0 = 2 * M_PI * OSC_F, k = OSC_M * w0 * w0, c = 2 * OSC_Z * OSC_M * w0;
    sysb b;
    sysb_init(&b, 2, 1, 2);
    trip_add(&b.A, 0, 1, 1.0), trip_add(&b.A, 1, 0, -k / OSC_M), trip_add(&b.A, 1, 1, -c / OSC_M);
    trip_add(&b.B, 1, 0, k / OSC_M), trip_add(&b.Bp, 1, 0, c / OSC_M);
    trip_add(&b.C, 0, 0, k), trip_add(&b.C, 0, 1, c), trip_add(&b.D, 0, 0, -k), trip_add(&b.Dp, 0, 0, -c);
    trip_add(&b.C, 1, 0, 1.0);
    sysb_build(&b, s);
}

/* exact response to u = 1 (kind 0: from t = 0, x(0) = 0) or u = sin(w t) (kind 1) */
static void osc_exact(int kind, double w, double t, double *F, double *x)
{
    const double w0 = 2 * M_PI * OSC_F, k = OSC_M * w0 * w0, c = 2 * OSC_Z * OSC_M * w0;
    const double complex l1 = -OSC_Z * w0 + I * w0 * sqrt(1 - OSC_Z * OSC_Z), l2 = conj(l1);
    const double a10 = -k / OSC_M, a11 = -c / OSC_M;
    /* particular solution xp(t), x(t) = xp(t) - e^{At} xp(0) */
    double xp0[2], xpt[2], u, du;
    if (kind == 0) {
        xp0[0] = xpt[0] = 1.0, xp0[1] = xpt[1] = 0.0, u = 1.0, du = 0.0;
    } else {
        /* (iw - A) X = B + iw Bp, xp = Im(X e^{iwt}) */
        const double complex s = I * w, b1 = k / OSC_M + s * c / OSC_M;
        const double complex det = s * (s - a11) - a10; /* det [[s, -1], [-a10, s - a11]] */
        const double complex X0 = b1 / det, X1 = s * b1 / det;
        xp0[0] = cimag(X0), xp0[1] = cimag(X1);
        xpt[0] = cimag(X0 * cexp(s * t)), xpt[1] = cimag(X1 * cexp(s * t));
        u = sin(w * t), du = w * cos(w * t);
    }
    /* e^{At} = [l1 e^{l2 t} - l2 e^{l1 t}]/(l1 - l2) I + (e^{l1 t} - e^{l2 t})/(l1 - l2) A */
    const double e0 = creal((l1 * cexp(l2 * t) - l2 * cexp(l1 * t)) / (l1 - l2));
    const double e1 = creal((cexp(l1 * t) - cexp(l2 * t)) / (l1 - l2));
    const double h0 = e0 * xp0[0] + e1 * xp0[1];
    const double h1 = e0 * xp0[1] + e1 * (a10 * xp0[0] + a11 * xp0[1]);
    const double X = xpt[0] - h0, V = xpt[1] - h1;
    *F = k * (X - u) + c * (V - du);
    *x = X;
}

static double osc_error(const rt_lti *s, int kind, double w, double h, double T, double rho, int du, int modal)
{
    const int64_t n = (int64_t)llround(T / h) + 1;
    double *u = malloc(sizeof(double) * (size_t)n);
    if (!u) abort();
    for (int64_t k = 0; k < n; ++k) u[k] = kind == 0 ? 1.0 : sin(w * (double)k * h);
    double *y;
    if (modal) {
        basis bs;
        modal_basis(s, 0, &bs);
        rt_linsim_opts o = {rho, du};
        rt_linsim *sim;
        CHECK(modal_sim(&sim, s, &bs, h, &o) == ROTYRE_OK);
        y = run_sim(sim, s, n, u);
        rt_linsim_free(sim);
        basis_free(&bs);
    } else {
        y = simulate(s, h, rho, du, n, u);
    }
    const double w0 = 2 * M_PI * OSC_F, k = OSC_M * w0 * w0;
    double err = 0;
    for (int64_t q = 0; y && q < n; ++q) {
        double F, x;
        osc_exact(kind, w, (double)q * h, &F, &x);
        const double ef = fabs(y[2 * q] - F) / k, ex = fabs(y[2 * q + 1] - x); /* F scaled to a displacement */
        if (ef > err) err = ef;
        if (ex > err) err = ex;
    }
    free(u), free(y);
    return err;
}

static void test_oscillator(void)
{
    rt_lti s;
    osc_model(&s);
    const double T = 0.25, w = 2 * M_PI * 13.0;
    const double rhos[3] = {1.0, 0.5, 0.0};
    printf("(a) oscillator %.0f Hz, zeta %.2f: max error over 0..%.2f s (F / k and x; unit input)\n", OSC_F, OSC_Z, T);
    for (int kind = 0; kind < 2; ++kind)
        for (int r = 0; r < 3; ++r)
            for (int du = 0; du < 2; ++du) {
                if (kind == 0 && du == 1) continue; /* u' = 0: the same */
                double e[4];
                for (int j = 0; j < 4; ++j) e[j] = osc_error(&s, kind, w, 1e-3 / (1 << j), T, rhos[r], du, 0);
                printf("  %s rho %.1f du %s: h = 1, 1/2, 1/4, 1/8 ms: %.3e %.3e %.3e %.3e  ratios %.3f %.3f %.3f\n",
                       kind ? "sine" : "step", rhos[r], du ? "central" : "scheme", e[0], e[1], e[2], e[3], e[0] / e[1],
                       e[1] / e[2], e[2] / e[3]);
                CHECK_MSG(e[2] / e[3] > 3.8 && e[2] / e[3] < 4.2, "rate %g", e[2] / e[3]);
                CHECK_MSG(e[1] / e[2] > 3.6 && e[1] / e[2] < 4.4, "rate %g", e[1] / e[2]);
                CHECK(e[3] < 1e-3); /* 0.1 % of the unit input at h = 1/8 ms */
            }
    /* modal: exact for the step (the piecewise-linear input is exact), 2nd order for the sine */
    const double es = osc_error(&s, 0, w, 1e-3, T, 0.5, 1, 1);
    double em[3];
    for (int j = 0; j < 3; ++j) em[j] = osc_error(&s, 1, w, 1e-3 / (1 << j), T, 0.5, 1, 1);
    printf("  modal: step %.2e (exact); sine h = 1, 1/2, 1/4 ms %.3e %.3e %.3e ratios %.3f %.3f\n", es, em[0], em[1],
           em[2], em[0] / em[1], em[1] / em[2]);
    CHECK(es < 1e-12);
    CHECK(em[1] / em[2] > 3.8 && em[1] / em[2] < 4.2);
    rt_lti_free(&s);
}

/* ---- a chain of masses with stiff internal states, Bp and Dp ------------------------------- */
/* nmass masses in a chain, mass 0 tied to input 0 (a "rim" displacement) by k0, c0 (B, Bp);
 * stiff states s_j' = lam_j (s_j - g_j u_1) push on mass j with kappa_j s_j ("bristles"
 * driven by a "road" input 1); outputs: the force at the rim F = k0 (x0 - u0) + c0 (v0 - u0')
 * (C, D, Dp), and the last mass's displacement plus the stiff states. */
static void chain_model(rt_lti *s, int nmass, int nstiff, const double *lam_stiff)
{
    const int nx = 2 * nmass + nstiff;
    sysb b;
    sysb_init(&b, nx, 2, 2);
    const double m = 0.1, kc = 2e5, k0 = 4e5, c0 = 8.0, cr = 4e-5; /* Rayleigh: c = cr k + 20 m */
    for (int i = 0; i < nmass; ++i) {
        trip_add(&b.A, i, nmass + i, 1.0);
        const double kl = i == 0 ? k0 : kc, kr = i + 1 < nmass ? kc : 0.3 * kc;
        const double cl = i == 0 ? c0 : cr * kc, crr = cr * kr;
        trip_add(&b.A, nmass + i, i, -(kl + kr) / m);
        trip_add(&b.A, nmass + i, nmass + i, -(cl + crr + 20 * m) / m);
        if (i > 0) trip_add(&b.A, nmass + i, i - 1, kc / m), trip_add(&b.A, nmass + i, nmass + i - 1, cr * kc / m);
        if (i + 1 < nmass)
            trip_add(&b.A, nmass + i, i + 1, kc / m), trip_add(&b.A, nmass + i, nmass + i + 1, cr * kc / m);
    }
    trip_add(&b.B, nmass, 0, k0 / m), trip_add(&b.Bp, nmass, 0, c0 / m);
    trip_add(&b.C, 0, 0, k0), trip_add(&b.C, 0, nmass, c0), trip_add(&b.D, 0, 0, -k0), trip_add(&b.Dp, 0, 0, -c0);
    trip_add(&b.C, 1, nmass - 1, 1.0);
    for (int j = 0; j < nstiff; ++j) {
        const int sj = 2 * nmass + j, mj = (j * 3) % nmass;
        const double g = 1e-3 * (1 + j), kap = 2e4;
        trip_add(&b.A, sj, sj, lam_stiff[j % 3]);
        trip_add(&b.B, sj, 1, -lam_stiff[j % 3] * g);
        trip_add(&b.A, nmass + mj, sj, kap / m);
        trip_add(&b.C, 1, sj, 1.0);
    }
    sysb_build(&b, s);
}

/* phasor of y_k (channel ch of ny) over the last L periods of M samples: y ~ Im(Y e^{i w t}) */
static double complex phasor(const double *y, int ny, int ch, int64_t n, int M, int L, double w, double h)
{
    double complex acc = 0;
    const int64_t k0 = n - 1 - (int64_t)M * L; /* the last sample's derivative is one-sided: left out */
    for (int64_t k = k0; k < n - 1; ++k) acc += y[k * ny + ch] * cexp(-I * w * (double)k * h);
    return I * 2.0 * acc / (double)(M * L);
}

static void test_frequency_response(void)
{
    const double lam_stiff[3] = {-1e4, -1e5, -1e6};
    rt_lti s;
    chain_model(&s, 10, 6, lam_stiff);
    const double h = 1e-4;
    const int Ms[4] = {200, 80, 40, 25}; /* 50, 125, 250, 400 Hz at 10 kHz */
    const double rhos[2] = {1.0, 0.5};
    printf("(b) steady sine response vs G (chain n = %d, h = %g s)\n", s.nx, h);
    for (int r = 0; r < 2; ++r)
        for (int du = 0; du < 2; ++du)
            for (int f = 0; f < 4; ++f) {
                const int M = Ms[f], L = 10;
                const double w = 2 * M_PI / (M * h);
                const int64_t n = 40000; /* 4 s: transients below 1e-12 */
                double *u = calloc((size_t)n * 2, sizeof *u);
                if (!u) abort();
                for (int64_t k = 0; k < n; ++k) u[2 * k] = sin(w * (double)k * h), u[2 * k + 1] = 0.5 * u[2 * k];
                double *y = simulate(&s, h, rhos[r], du, n, u);
                if (!y) abort();
                rt_linsim_opts o = {rhos[r], du};
                double complex se, sdu, Gd[4], G[4], dG[4];
                rt_linsim_symbols(&o, h, w, &se, &sdu);
                dense_G(&s, se, sdu, Gd, NULL);
                dense_G(&s, I * w, I * w, G, NULL);
                /* warping bound: |G(s_e) - G(iw)| <= |s_e - iw| max over the segment |G'|, plus
                   the derivative's own error |s_du - s_e| |Dp| (Dp is -c0 on F) */
                double gmax[2] = {0, 0};
                for (int q = 0; q <= 20; ++q) {
                    dense_G(&s, I * w + (se - I * w) * q / 20.0, 0, G, dG);
                    for (int i = 0; i < 2; ++i) {
                        const double gi = cabs(dG[i] + 0.5 * dG[2 + i]);
                        if (gi > gmax[i]) gmax[i] = gi;
                    }
                }
                dense_G(&s, I * w, I * w, G, NULL);
                for (int ch = 0; ch < 2; ++ch) {
                    const double complex Y = phasor(y, 2, ch, n, M, L, w, h);
                    const double complex Gdc = Gd[ch] + 0.5 * Gd[2 + ch], Gc = G[ch] + 0.5 * G[2 + ch];
                    const double bound = 1.1 * cabs(se - I * w) * gmax[ch] + (ch == 0 ? cabs(sdu - se) * 8.0 : 0.0);
                    const double ed = cabs(Y - Gdc) / cabs(Gc), ec = cabs(Y - Gc) / cabs(Gc);
                    printf("  rho %.1f du %-7s f %5.1f Hz ch %d: |G| %.4e  |Y - G(s_e)|/|G| %.1e  |Y - G(iw)|/|G| %.2e"
                           "  (bound %.2e, phase err %+.3f deg)\n",
                           rhos[r], du ? "central" : "scheme", 1.0 / (M * h), ch, cabs(Gc), ed, ec, bound / cabs(Gc),
                           (carg(Y) - carg(Gc)) * 180 / M_PI);
                    CHECK_MSG(ed < 1e-8, "discrete equivalence %g", ed);
                    CHECK_MSG(cabs(Y - Gc) <= bound, "warping %g > bound %g", cabs(Y - Gc), bound);
                }
                free(u), free(y);
            }
    rt_lti_free(&s);
}

/* ---- (c) stiff states driven by a step ------------------------------------------------------ */

/* spectral radius of the generalized-alpha amplification for y' = lambda y: the roots of
   (am Z + 1 - am)(Z - 1) = z (1 - ga + ga Z)(1 - af + af Z), z = h lambda */
static double ga_radius(double rho, double z)
{
    const double am = (3 - rho) / (2 * (1 + rho)), af = 1 / (1 + rho), ga = 0.5 + am - af;
    const double a = am - z * ga * af, b = (1 - am) - am - z * (ga * (1 - af) + (1 - ga) * af),
                 c = -(1 - am) - z * (1 - ga) * (1 - af);
    const double complex d = csqrt(b * b - 4 * a * c);
    const double r1 = cabs((-b + d) / (2 * a)), r2 = cabs((-b - d) / (2 * a));
    return r1 > r2 ? r1 : r2;
}

/* oscillator (50 Hz, zeta 0.05) pushed by three stiff states s_j' = lam_j (s_j - u);
   outputs: sum s_j (analytic) and x + sum s_j */
static void stiff_model(rt_lti *s, const double *lam)
{
    const double w0 = 2 * M_PI * 50, zeta = 0.05, kap = 0.2 * w0 * w0;
    sysb b;
    sysb_init(&b, 5, 1, 2);
    trip_add(&b.A, 0, 1, 1.0), trip_add(&b.A, 1, 0, -w0 * w0), trip_add(&b.A, 1, 1, -2 * zeta * w0);
    for (int j = 0; j < 3; ++j) {
        trip_add(&b.A, 2 + j, 2 + j, lam[j]), trip_add(&b.B, 2 + j, 0, -lam[j]);
        trip_add(&b.A, 1, 2 + j, kap);
        trip_add(&b.C, 0, 2 + j, 1.0), trip_add(&b.C, 1, 2 + j, 1.0);
    }
    trip_add(&b.C, 1, 0, 1.0);
    sysb_build(&b, s);
}

/* exact s(t) of s' = lam (s - u), u the ramp 0 -> 1 on [0, h] then 1 */
static double stiff_exact(double lam, double h, double t)
{
    if (t <= 0) return 0;
    const double z = lam * h;
    const double phi1 = expm1(z) / z;
    if (t <= h) { /* -lam t^2 phi2(lam t) / h */
        const double zt = lam * t;
        return -(expm1(zt) - zt) / (zt * h) * t;
    }
    return 1.0 - phi1 * exp(lam * (t - h));
}

static void test_stiff_step(void)
{
    const double lam[3] = {-1e4, -1e5, -1e6}, h = 1e-4;
    const int64_t n = 400;
    rt_lti s;
    stiff_model(&s, lam);
    double *u = malloc(sizeof(double) * (size_t)n);
    if (!u) abort();
    for (int64_t k = 0; k < n; ++k) u[k] = k ? 1.0 : 0.0;
    /* exact reference for the coupled output: the modal integrator with every mode (exact for
       piecewise-linear input; checked against the analytic oscillator in (a)) */
    basis bs;
    modal_basis(&s, 0, &bs);
    rt_linsim *ms;
    rt_linsim_opts mo = {0.5, RT_LINSIM_DU_CENTRAL};
    CHECK(modal_sim(&ms, &s, &bs, h, &mo) == ROTYRE_OK);
    double *yr = run_sim(ms, &s, n, u);
    rt_linsim_free(ms);
    basis_free(&bs);
    double *yt = simulate(&s, h, 1.0, RT_LINSIM_DU_SCHEME, n, u), *ya = simulate(&s, h, 0.5, RT_LINSIM_DU_SCHEME, n, u);
    if (!yt || !ya) abort();
    printf("(c) step into stiff states lambda = -1e4, -1e5, -1e6 1/s, h = %g s (h lambda = -1, -10, -100)\n", h);
    /* stiff output: the exact value and the reference agree */
    double eref = 0;
    for (int64_t k = 0; k < n; ++k) {
        double ex = 0;
        for (int j = 0; j < 3; ++j) ex += stiff_exact(lam[j], h, (double)k * h);
        if (fabs(yr[2 * k] - ex) > eref) eref = fabs(yr[2 * k] - ex);
    }
    printf("  modal reference vs analytic stiff states: %.1e\n", eref);
    CHECK(eref < 1e-12);
    /* trapezoid: after the ramp each state's error is exactly (s_1 - 1) R^{k-1}, R = (2 + h lam)/(2 - h lam),
       s_1 = -h lam / (2 - h lam): it rings at Nyquist, slowly for h lam = -100 (R = -0.9608) */
    double dev = 0, ring_t = 0, ring_a = 0, worst_ratio = 0;
    const double rho_max =
        fmax(fmax(ga_radius(0.5, h * lam[0]), ga_radius(0.5, h * lam[1])), ga_radius(0.5, h * lam[2]));
    int alternations = 0;
    for (int64_t k = 1; k < n; ++k) {
        double pred = 0, ex = 0;
        for (int j = 0; j < 3; ++j) {
            const double z = h * lam[j], R = (2 + z) / (2 - z), s1 = -z / (2 - z);
            pred += 1.0 + (s1 - 1.0) * pow(R, (double)(k - 1));
            ex += stiff_exact(lam[j], h, (double)k * h);
        }
        if (fabs(yt[2 * k] - pred) > dev) dev = fabs(yt[2 * k] - pred);
        const double et = yt[2 * k] - ex, ea = ya[2 * k] - ex;
        if (k >= 30 && k < 100) {
            if (fabs(et) > ring_t) ring_t = fabs(et);
            if (fabs(ea) > ring_a) ring_a = fabs(ea);
            const double etn = yt[2 * (k + 1)] - stiff_exact(lam[0], h, (double)(k + 1) * h) -
                               stiff_exact(lam[1], h, (double)(k + 1) * h) -
                               stiff_exact(lam[2], h, (double)(k + 1) * h);
            if (etn * et < 0) ++alternations;
        }
        /* generalized-alpha: a 2-term recurrence per state with roots |r| <= rho(h lam); the error
           after the ramp is at most the step (3) times 2 (k + 1) rho_max^(k-1) */
        const double bound = 3.0 * 2.0 * (double)(k + 1) * pow(rho_max, (double)(k - 1));
        if (fabs(ea) / bound > worst_ratio) worst_ratio = fabs(ea) / bound;
    }
    printf("  trapezoid: error = the predicted (s_1 - 1) R^(k-1) to %.1e; max |error| over steps 30..99: %.2e"
           " (sign alternates %d of 70)\n",
           dev, ring_t, alternations);
    printf("  generalized-alpha rho_inf 0.5 (rho(h lam) <= %.3f): max |error| over steps 30..99: %.2e;"
           " error / (6 (k+1) rho^(k-1)) <= %.3f\n",
           rho_max, ring_a, worst_ratio);
    CHECK(dev < 1e-12);
    CHECK(alternations == 70);
    CHECK(ring_t > 1e-3);
    CHECK(worst_ratio <= 1.0);
    CHECK(ring_a < 1e-6);
    /* coupled output: the Nyquist content |e_{k+1} - 2 e_k + e_{k-1}| / 4 of the error */
    double nyq_t = 0, nyq_a = 0, emax_a = 0;
    for (int64_t k = 30; k < n - 1; ++k) {
        const double *r = yr + 1;
        const double ntk =
            fabs((yt[2 * k + 3] - r[2 * k + 2]) - 2 * (yt[2 * k + 1] - r[2 * k]) + (yt[2 * k - 1] - r[2 * k - 2])) / 4;
        const double nak =
            fabs((ya[2 * k + 3] - r[2 * k + 2]) - 2 * (ya[2 * k + 1] - r[2 * k]) + (ya[2 * k - 1] - r[2 * k - 2])) / 4;
        if (ntk > nyq_t) nyq_t = ntk;
        if (nak > nyq_a) nyq_a = nak;
        if (fabs(ya[2 * k + 1] - r[2 * k]) > emax_a) emax_a = fabs(ya[2 * k + 1] - r[2 * k]);
    }
    /* bound: the smooth (50 Hz) error has second differences / 4 of at most (w0 h)^2 / 4 of itself
       (20 % margin), the stiff part at most the step bound above at k = 30 */
    printf("  coupled output, Nyquist content of the error after step 30: trapezoid %.2e, generalized-alpha %.2e"
           " (its error %.2e)\n",
           nyq_t, nyq_a, emax_a);
    CHECK(nyq_t > 1e-3);
    const double w0h = 2 * M_PI * 50 * h;
    CHECK(nyq_a <= 1.2 * 0.25 * w0h * w0h * emax_a + 6.0 * 31.0 * pow(rho_max, 29.0));
    free(u), free(yr), free(yt), free(ya);
    rt_lti_free(&s);
}

/* ---- (d) modal with every mode vs full implicit; truncated basis with the static residual ---- */

static double signal(int ch, double t)
{
    if (ch == 0)
        return 1e-3 * (sin(2 * M_PI * 37 * t) + 0.5 * sin(2 * M_PI * 141 * t + 1) + 0.3 * sin(2 * M_PI * 263 * t));
    return t < 0.005 ? 0.0 : t < 0.015 ? 1e-3 * (t - 0.005) / 0.01 : 1e-3; /* ramp and hold: two kinks */
}

static void test_modal_vs_implicit(void)
{
    const double lam_stiff[3] = {-1e4, -1e5, -1e6};
    rt_lti s;
    chain_model(&s, 10, 6, lam_stiff);
    basis bs;
    modal_basis(&s, 0, &bs);
    double rmax = 0, gmax = 0;
    {
        double complex G0[4];
        dense_G(&s, 0, 0, G0, NULL);
        for (int q = 0; q < 4; ++q) rmax = fmax(rmax, fabs(bs.R[q])), gmax = fmax(gmax, cabs(G0[q]));
    }
    printf("(d) modal (all %d modes of n = %d) vs generalized-alpha rho 0.5; |R| / |G(0)| = %.1e\n", bs.nm, s.nx,
           rmax / gmax);
    CHECK(rmax < 1e-9 * gmax);
    const double T = 0.1;
    double d[2];
    for (int j = 0; j < 2; ++j) {
        const double h = 1e-4 / (1 << j);
        const int64_t n = (int64_t)llround(T / h) + 1;
        double *u = malloc(sizeof(double) * (size_t)n * 2);
        if (!u) abort();
        for (int64_t k = 0; k < n; ++k) u[2 * k] = signal(0, (double)k * h), u[2 * k + 1] = signal(1, (double)k * h);
        rt_linsim_opts o = {0.5, RT_LINSIM_DU_CENTRAL};
        rt_linsim *ms;
        CHECK(modal_sim(&ms, &s, &bs, h, &o) == ROTYRE_OK);
        double *ym = run_sim(ms, &s, n, u);
        rt_linsim_free(ms);
        double *yi = simulate(&s, h, 0.5, RT_LINSIM_DU_CENTRAL, n, u);
        if (!yi) abort();
        double dm = 0, ymax[2] = {0, 0};
        for (int64_t k = 0; k < n; ++k)
            for (int c = 0; c < 2; ++c) ymax[c] = fmax(ymax[c], fabs(ym[2 * k + c]));
        for (int64_t k = 0; k < n; ++k)
            for (int c = 0; c < 2; ++c) dm = fmax(dm, fabs(ym[2 * k + c] - yi[2 * k + c]) / ymax[c]);
        d[j] = dm;
        free(u), free(ym), free(yi);
    }
    printf("  max |y_modal - y_implicit| / max |y|: h = 0.1 ms %.2e, 0.05 ms %.2e (ratio %.2f)\n", d[0], d[1],
           d[0] / d[1]);
    CHECK(d[0] < 5e-2); /* the chain's top modes (450 Hz, w h = 0.28) drift in phase by ~0.5 % of a cycle per cycle */
    CHECK(d[0] / d[1] > 3.5 && d[0] / d[1] < 4.5);
    basis_free(&bs);
    /* truncated to |lambda| <= 2 pi 300: the static gain still exact through R */
    modal_basis(&s, 2 * M_PI * 300, &bs);
    {
        const double h = 1e-4;
        const int64_t n = 20000;
        double *u = malloc(sizeof(double) * (size_t)n * 2);
        if (!u) abort();
        for (int64_t k = 0; k < n; ++k)
            u[2 * k] = signal(1, (double)k * h), u[2 * k + 1] = 2 * signal(1, (double)k * h);
        rt_linsim *ms;
        CHECK(modal_sim(&ms, &s, &bs, h, NULL) == ROTYRE_OK);
        double *ym = run_sim(ms, &s, n, u);
        rt_linsim_free(ms);
        double complex G0[4];
        dense_G(&s, 0, 0, G0, NULL);
        double es = 0;
        for (int c = 0; c < 2; ++c) {
            const double yst = 1e-3 * creal(G0[c] + 2 * G0[2 + c]);
            es = fmax(es, fabs(ym[2 * (n - 1) + c] - yst) / fabs(yst));
        }
        printf("  truncated basis (%d modes below 300 Hz) + R: static gain after 2 s off by %.1e\n", bs.nm, es);
        CHECK(es < 1e-9);
        free(u), free(ym);
    }
    basis_free(&bs);
    rt_lti_free(&s);
}

/* ---- (e) bad arguments ------------------------------------------------------------------------ */

static void test_bad_arguments(void)
{
    rt_lti s;
    osc_model(&s);
    rt_linsim *sim = (rt_linsim *)&s; /* must be reset to NULL on failure */
    rt_err e;
    rt_linsim_opts o;
    rt_linsim_opts_default(&o);
    CHECK(o.rho_inf == 0.5 && o.du == RT_LINSIM_DU_SCHEME);
    CHECK(rt_linsim_create(&sim, &s, 0.0, NULL, &e) == ROTYRE_E_ARG && !sim && strstr(e.msg, "step"));
    CHECK(rt_linsim_create(&sim, &s, NAN, NULL, &e) == ROTYRE_E_ARG);
    o.rho_inf = 1.5;
    CHECK(rt_linsim_create(&sim, &s, 1e-3, &o, &e) == ROTYRE_E_ARG && strstr(e.msg, "rho_inf"));
    o.rho_inf = 0.5, o.du = 7;
    CHECK(rt_linsim_create(&sim, &s, 1e-3, &o, &e) == ROTYRE_E_ARG && strstr(e.msg, "derivative"));
    CHECK(rt_linsim_create(&sim, NULL, 1e-3, NULL, &e) == ROTYRE_E_ARG);
    s.B.nrows = 3;
    CHECK(rt_linsim_create(&sim, &s, 1e-3, NULL, &e) == ROTYRE_E_ARG && strstr(e.msg, "B is 3 x 1"));
    s.B.nrows = 2;
    /* I - c A singular: A = diag(1/c) for the trapezoid at h = 2 */
    {
        sysb b;
        rt_lti t;
        sysb_init(&b, 2, 1, 1);
        trip_add(&b.A, 0, 0, 1.0), trip_add(&b.A, 1, 1, 1.0), trip_add(&b.B, 0, 0, 1.0), trip_add(&b.C, 0, 0, 1.0);
        sysb_build(&b, &t);
        rt_linsim_opts tr = {1.0, RT_LINSIM_DU_SCHEME};
        const int st = rt_linsim_create(&sim, &t, 2.0, &tr, &e);
        printf("(e) singular I - c A: %s\n", e.msg);
        CHECK(st == ROTYRE_E_SOLVER && !sim);
        rt_lti_free(&t);
    }
    CHECK(rt_linsim_create(&sim, &s, 1e-3, NULL, &e) == ROTYRE_OK);
    double u[4] = {0, 1, NAN, 1}, y[8];
    CHECK(rt_linsim_run(sim, 0, u, y, &e) == ROTYRE_E_ARG);
    CHECK(rt_linsim_run(sim, 4, u, y, &e) == ROTYRE_E_ARG && strstr(e.msg, "sample 2"));
    CHECK(rt_linsim_run(sim, 2, u, y, &e) == ROTYRE_OK);
    CHECK(rt_linsim_run(sim, 1, u, y, &e) == ROTYRE_OK && y[0] == 0.0 && y[1] == 0.0);
    rt_linsim_info info;
    rt_linsim_get_info(sim, &info);
    CHECK(!info.modal && info.nx == 2 && fabs(info.c - 1e-3 * (2.0 / 3) * (2.0 / 3) / (2.5 / 3)) < 1e-15);
    rt_linsim_free(sim);
    rt_linsim_free(NULL);
    /* no states: y = 2 u + 0.5 du/dt, both integrators */
    {
        sysb b;
        rt_lti t;
        sysb_init(&b, 0, 1, 1);
        trip_add(&b.D, 0, 0, 2.0), trip_add(&b.Dp, 0, 0, 0.5);
        sysb_build(&b, &t);
        const double uu[4] = {0, 1e-3, 2e-3, 3e-3};
        double yy[4];
        rt_linsim_modes none = {0, NULL, NULL, NULL, NULL, NULL, 0, NULL, NULL};
        for (int mod = 0; mod < 2; ++mod) {
            const int st = mod ? rt_linsim_create_modal(&sim, &t, &none, 1e-3, NULL, &e)
                               : rt_linsim_create(&sim, &t, 1e-3, NULL, &e);
            CHECK(st == ROTYRE_OK);
            if (st) continue;
            CHECK(rt_linsim_run(sim, 4, uu, yy, &e) == ROTYRE_OK);
            for (int k = 0; k < 4; ++k) CHECK_NEAR(yy[k], 2 * uu[k] + 0.5, 1e-12);
            rt_linsim_free(sim);
        }
        rt_lti_free(&t);
    }
    /* modal: Im < 0, w^H v != 1 */
    double complex lam = -1 - 10 * I, V[2] = {1, 0}, W[2] = {1, 0};
    rt_linsim_modes md = {1, &lam, V, W, NULL, NULL, 0, NULL, NULL};
    CHECK(rt_linsim_create_modal(&sim, &s, &md, 1e-3, NULL, &e) == ROTYRE_E_ARG && strstr(e.msg, "Im > 0"));
    lam = -1 + 10 * I, W[0] = 2;
    CHECK(rt_linsim_create_modal(&sim, &s, &md, 1e-3, NULL, &e) == ROTYRE_E_ARG && strstr(e.msg, "w^H v"));
    W[0] = 1;
    CHECK(rt_linsim_create_modal(&sim, &s, &md, 1e-3, NULL, &e) == ROTYRE_OK);
    rt_linsim_free(sim);
    rt_lti_free(&s);
}

/* ---- timing: n ~ 20000, 12 inputs, 6 outputs, 5 s at 10 kHz (printed, never asserted) -------- */

/* A periodic nc x nw grid of masses (scalar displacement: "belt"), neighbour springs and a
 * foundation, Rayleigh damping; the two bead rows tied by springs and dampers to 6 rim inputs
 * (one per sector: B, Bp); nstiff stiff states (-1e4 .. -1e6 1/s) in a "contact patch" driven
 * by 6 ground inputs and pushing on their nodes; outputs: the 6 sector forces (C, D, Dp). */
static void big_model(rt_lti *s, int nc, int nw, int nstiff)
{
    const int nn = nc * nw, nx = 2 * nn + nstiff;
    sysb b;
    sysb_init(&b, nx, 12, 6);
    const double m = 1e-3, kn = m * 1e7, kf = m * 6.3e4, kb = 50 * kn, cb = 2e-5 * kb, a = 20.0, bk = 2e-5;
    for (int c = 0; c < nc; ++c)
        for (int w = 0; w < nw; ++w) {
            const int i = c * nw + w, vi = nn + i;
            trip_add(&b.A, i, vi, 1.0);
            double kd = kf;
            const int nb[4] = {((c + 1) % nc) * nw + w, ((c + nc - 1) % nc) * nw + w, w + 1 < nw ? i + 1 : -1,
                               w > 0 ? i - 1 : -1};
            for (int q = 0; q < 4; ++q)
                if (nb[q] >= 0) {
                    kd += kn;
                    trip_add(&b.A, vi, nb[q], kn / m), trip_add(&b.A, vi, nn + nb[q], bk * kn / m);
                }
            double cd = a * m + bk * kd;
            if (w == 0 || w == nw - 1) {
                const int sec = c * 6 / nc;
                kd += kb, cd += cb;
                trip_add(&b.B, vi, sec, kb / m), trip_add(&b.Bp, vi, sec, cb / m);
                trip_add(&b.C, sec, i, kb), trip_add(&b.C, sec, vi, cb);
                trip_add(&b.D, sec, sec, -kb), trip_add(&b.Dp, sec, sec, -cb);
            }
            trip_add(&b.A, vi, i, -kd / m), trip_add(&b.A, vi, vi, -cd / m);
        }
    for (int j = 0; j < nstiff; ++j) {
        const int sj = 2 * nn + j, node = (j % 40) * nw + 10 + (j / 40) % (nw - 20);
        const double lam = -pow(10.0, 4.0 + 2.0 * urand());
        trip_add(&b.A, sj, sj, lam), trip_add(&b.B, sj, 6 + j % 6, -lam * 1e-3);
        trip_add(&b.A, nn + node, sj, 10 * kn / m);
    }
    sysb_build(&b, s);
}

static void test_timing(void)
{
    rt_lti s;
    big_model(&s, 150, 60, 2000);
    const double h = 1e-4;
    const int64_t nfull = 50000;
    int64_t n = 10000; /* 1 s measured, 5 s extrapolated (the cost per step is constant) */
    const char *env = getenv("ROTYRE_LINSIM_STEPS");
    if (env && atol(env) > 1) n = atol(env);
    double *u = malloc(sizeof(double) * (size_t)n * 12), *y = malloc(sizeof(double) * (size_t)n * 6);
    if (!u || !y) abort();
    for (int64_t k = 0; k < n; ++k)
        for (int j = 0; j < 12; ++j) u[k * 12 + j] = 1e-4 * sin(2 * M_PI * (10 + 17 * j) * (double)k * h + j);
    rt_err e;
    rt_linsim *sim;
    double t0 = rt_wall_seconds();
    int st = rt_linsim_create(&sim, &s, h, NULL, &e);
    const double tf = rt_wall_seconds() - t0;
    CHECK(st == ROTYRE_OK);
    if (st) {
        fprintf(stderr, "%s\n", e.msg);
        return;
    }
    rt_linsim_info info;
    rt_linsim_get_info(sim, &info);
    t0 = rt_wall_seconds();
    CHECK(rt_linsim_run(sim, n, u, y, &e) == ROTYRE_OK);
    const double tr = rt_wall_seconds() - t0;
    rt_linsim_free(sim);
    printf("timing: n = %d (nnz A %lld), 12 inputs, 6 outputs, h = 0.1 ms, %.3g s simulated"
           " (ROTYRE_LINSIM_STEPS=50000 for all 5 s)\n",
           s.nx, (long long)s.A.p[s.nx], (double)n * h);
    printf("  full implicit: factorisation %.2f s (LU %.2e entries, %.2e flop); %lld steps %.2f s (%.3f ms/step)"
           " -> 5 s at 10 kHz: %.1f s\n",
           tf, info.lu_entries, info.factor_flops, (long long)n, tr, 1e3 * tr / (double)n,
           tf + tr * (double)nfull / (double)n);
    /* modal: 200 synthetic modes (the cost does not depend on their values) */
    const int nm = 200, nx = s.nx;
    double complex *lam = malloc(sizeof *lam * nm), *V = malloc(sizeof *V * (size_t)nx * nm),
                   *W = malloc(sizeof *W * (size_t)nx * nm);
    if (!lam || !V || !W) abort();
    for (int k = 0; k < nm; ++k) {
        const double f = 20 + 330.0 * k / nm;
        lam[k] = 2 * M_PI * f * (-0.03 + I);
        double complex wv = 0;
        for (int i = 0; i < nx; ++i) {
            V[(size_t)k * nx + i] = urand() - 0.5 + I * (urand() - 0.5);
            W[(size_t)k * nx + i] = urand() - 0.5 + I * (urand() - 0.5);
            wv += conj(W[(size_t)k * nx + i]) * V[(size_t)k * nx + i];
        }
        for (int i = 0; i < nx; ++i) W[(size_t)k * nx + i] /= conj(wv);
    }
    rt_linsim_modes md = {nm, lam, V, W, NULL, NULL, 0, NULL, NULL};
    t0 = rt_wall_seconds();
    st = rt_linsim_create_modal(&sim, &s, &md, h, NULL, &e);
    const double tm0 = rt_wall_seconds() - t0;
    CHECK(st == ROTYRE_OK);
    if (!st) {
        t0 = rt_wall_seconds();
        CHECK(rt_linsim_run(sim, n, u, y, &e) == ROTYRE_OK);
        const double tm = rt_wall_seconds() - t0;
        printf("  modal, %d modes: set-up %.2f s; %lld steps %.2f s -> 5 s at 10 kHz: %.2f s\n", nm, tm0, (long long)n,
               tm, tm0 + tm * (double)nfull / (double)n);
        rt_linsim_free(sim);
    }
    free(lam), free(V), free(W), free(u), free(y);
    rt_lti_free(&s);
}

int main(void)
{
    test_oscillator();
    test_frequency_response();
    test_stiff_step();
    test_modal_vs_implicit();
    test_bad_arguments();
    test_timing();
    CHECK_DONE();
}
