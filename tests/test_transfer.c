/*
 * Transfer functions (linear/transfer.c, docs/theory.md §17.2) on synthetic sparse models
 * with known answers: a chain of N masses with two degrees of freedom each (x, y), springs
 * between neighbours, to a moving ground and to moving end supports, Rayleigh damping (1-1.5 %
 * in the band) and gyroscopic coupling 2 Omega m between x and y, in state-space form
 * x = [q; v], n = 4 N, with 8 inputs (ground and support displacements: B and Bp; point
 * forces: B) and 6 outputs (reaction forces: C, D, Dp; a displacement and a velocity).
 *  (a) exact G against LAPACK zgesv on the dense complex matrix (1e-10), both solve sides
 *      (nu < ny and nu > ny) against each other; the modal model from LAPACK dgeev
 *      eigenpairs with all modes (= exact), and with the 0-350 Hz band plus the static
 *      residual against exact in 0-250 Hz (within 1 %); computed left eigenvectors against
 *      LAPACK's; a chain free in y (A singular: the residual is matched off s = 0).
 *  (b) n = 4000 with the modes from rt_eig_band (ARPACK path): modal vs exact; timings.
 *  (c) failures: bad side, NaN frequency, s on an eigenvalue, Im < 0 eigenvalue.
 * Timings are printed for information only.
 */
#include <complex.h>
#include <lapacke.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "eig_band.h"
#include "lti.h"
#include "rotyre/rotyre.h"
#include "transfer.h"
#include "wall_clock.h"

/* ---- triplets -> CSC (rows ascending, duplicates summed) --------------------------------- */

typedef struct trip {
    int cnt, cap;
    int *r, *c;
    double *v;
} trip;

static void trip_add(trip *t, int r, int c, double v)
{
    if (v == 0) return;
    if (t->cnt == t->cap) {
        t->cap = t->cap ? 2 * t->cap : 1024;
        t->r = realloc(t->r, (size_t)t->cap * sizeof *t->r);
        t->c = realloc(t->c, (size_t)t->cap * sizeof *t->c);
        t->v = realloc(t->v, (size_t)t->cap * sizeof *t->v);
        if (!t->r || !t->c || !t->v) abort();
    }
    t->r[t->cnt] = r, t->c[t->cnt] = c, t->v[t->cnt++] = v;
}

static void trip_free(trip *t) { free(t->r), free(t->c), free(t->v), memset(t, 0, sizeof *t); }

static void trip_csc(const trip *t, int nrows, int ncols, rt_csc *m)
{
    rt_err e;
    if (rt_csc_alloc(m, nrows, ncols, t->cnt, &e)) abort();
    for (int k = 0; k < t->cnt; ++k) m->p[t->c[k] + 1]++;
    for (int c = 0; c < ncols; ++c) m->p[c + 1] += m->p[c];
    int64_t *next = malloc(((size_t)ncols + 1) * sizeof *next);
    if (!next) abort();
    for (int c = 0; c < ncols; ++c) next[c] = m->p[c];
    for (int k = 0; k < t->cnt; ++k) m->i[next[t->c[k]]] = t->r[k], m->x[next[t->c[k]]++] = t->v[k];
    int64_t w = 0;
    for (int c = 0; c < ncols; ++c) {
        const int64_t a = m->p[c], b = m->p[c + 1], start = w;
        for (int64_t q = a + 1; q < b; ++q) /* insertion sort: a few entries per column */
            for (int64_t s = q; s > a && m->i[s - 1] > m->i[s]; --s) {
                const int64_t ti = m->i[s];
                const double tv = m->x[s];
                m->i[s] = m->i[s - 1], m->x[s] = m->x[s - 1], m->i[s - 1] = ti, m->x[s - 1] = tv;
            }
        for (int64_t q = a; q < b; ++q) {
            if (w > start && m->i[w - 1] == m->i[q]) m->x[w - 1] += m->x[q];
            else m->i[w] = m->i[q], m->x[w++] = m->x[q];
        }
        m->p[c] = start;
    }
    m->p[ncols] = w;
    free(next);
}

/* ---- the chain ------------------------------------------------------------------------- */

/* Supports: springs (and stiffness-proportional dampers) from a set of DOFs to a moving body. */
enum { SUP_GROUND_X, SUP_GROUND_Y, SUP_LEFT_X, SUP_LEFT_Y, SUP_RIGHT_X, SUP_RIGHT_Y, NSUP };
/* An input: a support's displacement (B and Bp), a point force (B) or a force dipole on
 * DOFs d, d + 2 (B). An output: a support's reaction (C, D, Dp), a displacement or a velocity. */
typedef enum { IN_SUPPORT, IN_FORCE, IN_DIPOLE } in_kind;
typedef enum { OUT_REACTION, OUT_Q, OUT_V } out_kind;
typedef struct io {
    int kind, idx; /* support index or DOF (2 i + 0 for x, 2 i + 1 for y of mass i) */
} io;

#define MAX_IO 8

typedef struct chain_opts {
    int N;
    double f_lo, f_hi;   /* x modes of the fixed-fixed chain about f_lo .. f_hi [Hz] */
    double zeta1, zeta2; /* Rayleigh damping ratio at f_lo and at f2 */
    double f2;
    double gyro_hz;      /* Omega / 2 pi */
    int free_y;          /* y: no springs to ground or supports (a rigid mode: A singular) */
    int nu, ny;
    io in[MAX_IO], out[MAX_IO];
} chain_opts;

/* masses 1 +- 25 %, springs +- 10 %; y: ground springs 0.81, chain 0.72 of x (y modes below x) */
static void chain_build(const chain_opts *o, rt_lti *s)
{
    const int N = o->N, nd = 2 * N, n = 2 * nd;
    memset(s, 0, sizeof *s);
    s->nx = n, s->nu = o->nu, s->ny = o->ny;
    double *m = malloc((size_t)nd * sizeof *m);
    for (int i = 0; i < N; ++i) m[2 * i] = m[2 * i + 1] = 1 + 0.25 * sin(1.7 * i + 0.3);
    const double w_lo = 2 * M_PI * o->f_lo, w_hi = 2 * M_PI * o->f_hi, w2 = 2 * M_PI * o->f2;
    /* zeta(w) = alpha / (2 w) + beta w / 2 through (w_lo, zeta1), (w2, zeta2) */
    const double beta = 2 * (o->zeta2 * w2 - o->zeta1 * w_lo) / (w2 * w2 - w_lo * w_lo);
    const double alpha = 2 * o->zeta1 * w_lo - beta * w_lo * w_lo;
    const double kgx = w_lo * w_lo, kx = (w_hi * w_hi - w_lo * w_lo) / 4;
    const double kgy = o->free_y ? 0 : 0.81 * kgx, ky = 0.72 * kx, kex = kx, key = o->free_y ? 0 : ky;
    /* supports: DOF range first, count, stride; spring per DOF */
    const int sup_first[NSUP] = {0, 1, 0, 1, nd - 2, nd - 1}, sup_cnt[NSUP] = {N, N, 1, 1, 1, 1};
    const double sup_k[NSUP] = {kgx, kgy, kex, key, kex, key};
    trip K = {0};
    for (int i = 0; i + 1 < N; ++i)
        for (int d = 0; d < 2; ++d) {
            const double k = (d ? ky : kx) * (1 + 0.1 * cos(0.9 * i));
            const int a = 2 * i + d, b = a + 2;
            trip_add(&K, a, a, k), trip_add(&K, b, b, k), trip_add(&K, a, b, -k), trip_add(&K, b, a, -k);
        }
    for (int u = 0; u < NSUP; ++u)
        for (int c = 0; c < sup_cnt[u]; ++c) trip_add(&K, sup_first[u] + 2 * c, sup_first[u] + 2 * c, sup_k[u]);
    /* state x = [q; v]: q' = v, v' = M^-1 (-K q - (alpha M + beta K + Gy) v + k (u + beta u') + F) */
    trip A = {0}, B = {0}, Bp = {0}, C = {0}, D = {0}, Dp = {0};
    for (int a = 0; a < nd; ++a) trip_add(&A, a, nd + a, 1.0);
    for (int k = 0; k < K.cnt; ++k) {
        const int a = K.r[k], b = K.c[k];
        trip_add(&A, nd + a, b, -K.v[k] / m[a]);
        trip_add(&A, nd + a, nd + b, -beta * K.v[k] / m[a]);
    }
    const double g = 2 * (2 * M_PI * o->gyro_hz);
    for (int i = 0; i < N; ++i) {
        trip_add(&A, nd + 2 * i, nd + 2 * i, -alpha), trip_add(&A, nd + 2 * i + 1, nd + 2 * i + 1, -alpha);
        trip_add(&A, nd + 2 * i, nd + 2 * i + 1, -g), trip_add(&A, nd + 2 * i + 1, nd + 2 * i, g);
    }
    for (int j = 0; j < o->nu; ++j) {
        const io *in = &o->in[j];
        if (in->kind == IN_SUPPORT) {
            const int u = in->idx;
            for (int c = 0; c < sup_cnt[u]; ++c) {
                const int a = sup_first[u] + 2 * c;
                trip_add(&B, nd + a, j, sup_k[u] / m[a]), trip_add(&Bp, nd + a, j, beta * sup_k[u] / m[a]);
            }
        } else if (in->kind == IN_FORCE) trip_add(&B, nd + in->idx, j, 1 / m[in->idx]);
        else trip_add(&B, nd + in->idx, j, 1 / m[in->idx]), trip_add(&B, nd + in->idx + 2, j, -1 / m[in->idx + 2]);
    }
    /* reaction on a support: sum k (q - u) + beta k (v - u') */
    for (int i = 0; i < o->ny; ++i) {
        const io *out = &o->out[i];
        if (out->kind == OUT_REACTION) {
            const int u = out->idx;
            for (int c = 0; c < sup_cnt[u]; ++c) {
                const int a = sup_first[u] + 2 * c;
                trip_add(&C, i, a, sup_k[u]), trip_add(&C, i, nd + a, beta * sup_k[u]);
            }
            for (int j = 0; j < o->nu; ++j)
                if (o->in[j].kind == IN_SUPPORT && o->in[j].idx == u)
                    trip_add(&D, i, j, -sup_cnt[u] * sup_k[u]), trip_add(&Dp, i, j, -beta * sup_cnt[u] * sup_k[u]);
        } else trip_add(&C, i, (out->kind == OUT_V ? nd : 0) + out->idx, 1.0);
    }
    trip_csc(&A, n, n, &s->A), trip_csc(&B, n, o->nu, &s->B), trip_csc(&Bp, n, o->nu, &s->Bp);
    trip_csc(&C, o->ny, n, &s->C), trip_csc(&D, o->ny, o->nu, &s->D), trip_csc(&Dp, o->ny, o->nu, &s->Dp);
    trip_free(&K), trip_free(&A), trip_free(&B), trip_free(&Bp), trip_free(&C), trip_free(&D), trip_free(&Dp);
    free(m);
    rt_err e;
    if (rt_lti_check(s, &e)) {
        fprintf(stderr, "chain model: %s\n", e.msg);
        abort();
    }
}

/* the chain's physics with the rim-like I/O: the six support displacements in, their reactions out */
static chain_opts chain_kinematic(int N, double f_hi, int free_y)
{
    chain_opts o = {N, 20, f_hi, 0.01, 0.015, 400, 3, free_y, NSUP, NSUP, {{0}}, {{0}}};
    for (int u = 0; u < NSUP; ++u) o.in[u] = (io){IN_SUPPORT, u}, o.out[u] = (io){OUT_REACTION, u};
    return o;
}

/*
 * Mixed I/O (8 inputs, 6 outputs): support displacements, point forces x at N/3 and y at 2N/3, a
 * force dipole at N/2; reactions, q_x and v_y. collocated: q_x at N/3 and v_y at 2N/3 (driving
 * point responses, the hardest case for modal truncation); else at 2N/3 and N/6.
 */
static chain_opts chain_mixed(int N, double f_hi, int collocated)
{
    chain_opts o = {N, 20, f_hi, 0.01, 0.015, 400, 3, 0, 8, 6, {{0}}, {{0}}};
    const int i3 = N / 3, i23 = 2 * N / 3;
    const io in[8] = {{IN_SUPPORT, SUP_GROUND_X}, {IN_SUPPORT, SUP_LEFT_X}, {IN_SUPPORT, SUP_LEFT_Y},
                      {IN_FORCE, 2 * i3},          {IN_FORCE, 2 * i23 + 1},  {IN_SUPPORT, SUP_RIGHT_X},
                      {IN_SUPPORT, SUP_GROUND_Y}, {IN_DIPOLE, 2 * (N / 2)}};
    const io out[6] = {{OUT_REACTION, SUP_GROUND_X}, {OUT_REACTION, SUP_LEFT_X}, {OUT_REACTION, SUP_LEFT_Y},
                       {OUT_Q, 2 * (collocated ? i3 : i23)}, {OUT_V, 2 * (collocated ? i23 : N / 6) + 1},
                       {OUT_REACTION, SUP_RIGHT_X}};
    memcpy(o.in, in, sizeof in), memcpy(o.out, out, sizeof out);
    return o;
}

static double *dense(const rt_csc *m)
{
    double *a = calloc((size_t)m->nrows * m->ncols + 1, sizeof *a);
    for (int c = 0; c < m->ncols; ++c)
        for (int64_t q = m->p[c]; q < m->p[c + 1]; ++q) a[(size_t)c * m->nrows + m->i[q]] = m->x[q];
    return a;
}

/* dense LAPACK reference: (iw I - A) X = B + iw Bp by zgesv, refined with long double residuals,
 * G = C X + D + iw Dp */
static void dense_reference(const rt_lti *s, int nf, const double *f, double complex *G)
{
    const int n = s->nx, nu = s->nu, ny = s->ny;
    double *A = dense(&s->A), *B = dense(&s->B), *Bp = dense(&s->Bp), *C = dense(&s->C), *D = dense(&s->D),
           *Dp = dense(&s->Dp);
    double complex *M = malloc((size_t)n * n * sizeof *M), *X = malloc((size_t)n * nu * sizeof *X),
                   *R = malloc((size_t)n * sizeof *R);
    lapack_int *ipiv = malloc((size_t)n * sizeof *ipiv);
    for (int k = 0; k < nf; ++k) {
        const double complex s0 = CMPLX(0, 2 * M_PI * f[k]);
        for (size_t q = 0; q < (size_t)n * n; ++q) M[q] = -A[q];
        for (int r = 0; r < n; ++r) M[(size_t)r * n + r] += s0;
        for (size_t q = 0; q < (size_t)n * nu; ++q) X[q] = B[q] + s0 * Bp[q];
        CHECK(LAPACKE_zgesv(LAPACK_COL_MAJOR, n, nu, M, n, ipiv, X, n) == 0);
        /* two steps of refinement with the residual in long double (M is now its LU) */
        for (int it = 0; it < 2; ++it)
            for (int j = 0; j < nu; ++j) {
                double complex *x = X + (size_t)j * n;
                for (int r = 0; r < n; ++r) {
                    long double complex acc = B[(size_t)j * n + r] + s0 * Bp[(size_t)j * n + r] - s0 * (long double complex)x[r];
                    for (int c = 0; c < n; ++c) acc += (long double)A[(size_t)c * n + r] * (long double complex)x[c];
                    R[r] = (double complex)acc;
                }
                CHECK(LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'N', n, 1, M, n, ipiv, R, n) == 0);
                for (int r = 0; r < n; ++r) x[r] += R[r];
            }
        double complex *g = G + (size_t)k * ny * nu;
        for (int j = 0; j < nu; ++j)
            for (int i = 0; i < ny; ++i) {
                double complex acc = D[(size_t)j * ny + i] + s0 * Dp[(size_t)j * ny + i];
                for (int r = 0; r < n; ++r) acc += C[(size_t)r * ny + i] * X[(size_t)j * n + r];
                g[(size_t)j * ny + i] = acc;
            }
    }
    free(A), free(B), free(Bp), free(C), free(D), free(Dp), free(M), free(X), free(R), free(ipiv);
}

/*
 * Deviation of G from the reference Gr over nf frequencies, per entry: |G_ij - Gr_ij| /
 * max(|Gr_ij(f)|, floor max_f |Gr_ij|) (floor = 0: plainly relative). Entries identically zero
 * are skipped. Returns the max, with the frequency index and entry.
 */
static double deviation(int nf, int ny, int nu, const double complex *G, const double complex *Gr, double floor_rel,
                        int *kf, int *ki, int *kj)
{
    double worst = 0;
    for (int j = 0; j < nu; ++j)
        for (int i = 0; i < ny; ++i) {
            double peak = 0;
            for (int k = 0; k < nf; ++k) peak = fmax(peak, cabs(Gr[(size_t)k * ny * nu + (size_t)j * ny + i]));
            if (peak == 0) continue;
            for (int k = 0; k < nf; ++k) {
                const size_t q = (size_t)k * ny * nu + (size_t)j * ny + i;
                const double d = cabs(G[q] - Gr[q]) / fmax(cabs(Gr[q]), floor_rel * peak);
                if (d > worst) {
                    worst = d;
                    if (kf) *kf = k, *ki = i, *kj = j;
                }
            }
        }
    return worst;
}

/* per frequency |G - Gr|_F / |Gr|_F, max over the list */
static double deviation_fro(int nf, int blk, const double complex *G, const double complex *Gr)
{
    double worst = 0;
    for (int k = 0; k < nf; ++k) {
        double a = 0, b = 0;
        for (int q = 0; q < blk; ++q) {
            const double complex d = G[(size_t)k * blk + q] - Gr[(size_t)k * blk + q];
            a += creal(d) * creal(d) + cimag(d) * cimag(d);
            b += pow(cabs(Gr[(size_t)k * blk + q]), 2);
        }
        if (b > 0) worst = fmax(worst, sqrt(a / b));
    }
    return worst;
}

/* eigenpairs of A by LAPACK dgeev: Im >= 0 (real ones once), Im <= 2 pi fmax; V, W n per mode */
static int dense_modes(const rt_csc *As, double fmax, double complex **lam, double complex **V, double complex **W)
{
    const int n = As->nrows;
    double *a = dense(As), *vl = malloc((size_t)n * n * sizeof *vl), *vr = malloc((size_t)n * n * sizeof *vr);
    double *wr = malloc((size_t)n * sizeof *wr), *wi = malloc((size_t)n * sizeof *wi);
    CHECK(LAPACKE_dgeev(LAPACK_COL_MAJOR, 'V', 'V', n, a, n, wr, wi, vl, n, vr, n) == 0);
    *lam = malloc((size_t)n * sizeof **lam);
    *V = malloc((size_t)n * n * sizeof **V);
    *W = malloc((size_t)n * n * sizeof **W);
    int m = 0;
    for (int j = 0; j < n; ++j) {
        if (wi[j] < 0) continue;
        if (wi[j] > 2 * M_PI * fmax) {
            if (wi[j] > 0) ++j;
            continue;
        }
        (*lam)[m] = CMPLX(wr[j], wi[j]);
        for (int r = 0; r < n; ++r) {
            const size_t q = (size_t)j * n + r, q1 = q + (wi[j] > 0 ? (size_t)n : 0);
            (*V)[(size_t)m * n + r] = wi[j] > 0 ? CMPLX(vr[q], vr[q1]) : vr[q];
            (*W)[(size_t)m * n + r] = wi[j] > 0 ? CMPLX(vl[q], vl[q1]) : vl[q];
        }
        ++m;
        if (wi[j] > 0) ++j;
    }
    free(a), free(vl), free(vr), free(wr), free(wi);
    return m;
}

static void linspace(int nf, double f0, double f1, double *f)
{
    for (int k = 0; k < nf; ++k) f[k] = f0 + (f1 - f0) * k / (nf > 1 ? nf - 1 : 1);
}

/* ---- (a) ------------------------------------------------------------------------------- */

static void test_exact_dense(void)
{
    fprintf(stderr, "(a) exact G vs dense LAPACK\n");
    const int NF = 8;
    double f[8] = {0, 3.7, 20.5, 61.0, 119.9, 250.0, 401.3, 1500.0};
    for (int variant = 0; variant < 2; ++variant) {
        chain_opts o = chain_mixed(60, 380, 0);
        o.nu = variant ? 8 : 5, o.ny = variant ? 3 : 6;
        rt_lti s;
        chain_build(&o, &s);
        const int blk = s.nu * s.ny;
        double complex *Gr = malloc((size_t)NF * blk * sizeof *Gr), *G1 = malloc((size_t)NF * blk * sizeof *G1),
                       *G2 = malloc((size_t)NF * blk * sizeof *G2), *G0 = malloc((size_t)NF * blk * sizeof *G0);
        dense_reference(&s, NF, f, Gr);
        rt_err e = {{0}};
        rt_tf_stats st1, st2, st0;
        int rc = rt_tf_exact_run(&s, NF, f, RT_TF_SIDE_INPUTS, G1, &st1, &e);
        CHECK_MSG(rc == ROTYRE_OK, "%s", e.msg);
        rc = rt_tf_exact_run(&s, NF, f, RT_TF_SIDE_OUTPUTS, G2, &st2, &e);
        CHECK_MSG(rc == ROTYRE_OK, "%s", e.msg);
        rc = rt_tf_exact_run(&s, NF, f, RT_TF_SIDE_AUTO, G0, &st0, &e);
        CHECK_MSG(rc == ROTYRE_OK, "%s", e.msg);
        CHECK(st0.side == (s.nu <= s.ny ? RT_TF_SIDE_INPUTS : RT_TF_SIDE_OUTPUTS));
        CHECK(st1.factorisations == NF && st2.factorisations == NF);
        /* relative per entry, floor 1e-6 of the entry's peak (entries that vanish at some f) */
        int kf = 0, ki = 0, kj = 0;
        const double d1 = deviation(NF, s.ny, s.nu, G1, Gr, 1e-6, &kf, &ki, &kj);
        fprintf(stderr, "  largest deviation from the reference at f = %g Hz in G%d%d = %.6e %+.6e i\n", f[kf], ki, kj,
                creal(Gr[kf * blk + kj * s.ny + ki]), cimag(Gr[kf * blk + kj * s.ny + ki]));
        const double d2 = deviation(NF, s.ny, s.nu, G2, Gr, 1e-6, NULL, NULL, NULL);
        const double d12 = deviation(NF, s.ny, s.nu, G1, G2, 1e-6, NULL, NULL, NULL);
        fprintf(stderr, "  n = %d, nu = %d, ny = %d (auto: %s side): vs dense: inputs side %.2e, outputs side %.2e; "
                        "sides %.2e; solves %ld / %ld\n",
                s.nx, s.nu, s.ny, st0.side == RT_TF_SIDE_INPUTS ? "inputs" : "outputs", d1, d2, d12, st1.solves,
                st2.solves);
        CHECK(d1 < 1e-10 && d2 < 1e-10 && d12 < 1e-10);
        free(Gr), free(G1), free(G2), free(G0);
        rt_lti_free(&s);
    }
}

/* relative deviation floor: errors count relative to max(|G_ij(f)|, FLOOR max_f |G_ij|), i.e.
 * plainly relative where an entry is within 40 dB of its peak in the range */
#define FLOOR 1e-2

/* modal from the given modes vs exact on [f0, f1] (nf points, Gex); returns the worst deviation */
static double modal_vs_exact(const char *label, const rt_lti *s, int nm, const double complex *lam,
                             const double complex *V, const double complex *W, const rt_tf_modal_opts *mo, double f0,
                             double f1, int nf, const double complex *Gex, rt_tf_modal *keep, double *fro)
{
    rt_tf_modal m;
    rt_err e = {{0}};
    int rc = rt_tf_modal_build(&m, s, nm, lam, V, W, mo, &e);
    CHECK_MSG(rc == ROTYRE_OK, "%s: %s", label, e.msg);
    if (rc) return INFINITY;
    double *f = malloc((size_t)nf * sizeof *f);
    linspace(nf, f0, f1, f);
    const int blk = s->ny * s->nu;
    double complex *G = malloc((size_t)nf * blk * sizeof *G);
    const double t0 = rt_wall_seconds();
    rc = rt_tf_modal_eval(&m, nf, f, G, &e);
    const double t_eval = rt_wall_seconds() - t0;
    CHECK_MSG(rc == ROTYRE_OK, "%s: %s", label, e.msg);
    int kf = 0, ki = 0, kj = 0;
    const double dv = deviation(nf, s->ny, s->nu, G, Gex, FLOOR, &kf, &ki, &kj);
    const double dfro = deviation_fro(nf, blk, G, Gex);
    char where[64];
    if (m.nres == 1) snprintf(where, sizeof where, "first order at %.3g Hz", m.w_res / (2 * M_PI));
    else if (m.nres) snprintf(where, sizeof where, "dynamic, %d points to %.0f Hz", m.nres, m.w_res / (2 * M_PI));
    else if (m.corrected) snprintf(where, sizeof where, "static at %.3g Hz%s", cimag(m.s_ref) / (2 * M_PI), m.singular ? ", A singular" : "");
    else snprintf(where, sizeof where, "none");
    fprintf(stderr,
            "  %-30s %3d modes: max dev %.2e (G%d%d at %6.2f Hz; Frobenius %.1e); residual %s; %d LUs, left res %.0e, "
            "cond <= %.0f, build %.3f s, eval %d freq %.4f s\n",
            label, nm, dv, ki, kj, f[kf], dfro, where, m.factorisations, m.max_left_residual, m.max_eig_cond, m.seconds,
            nf, t_eval);
    if (fro) *fro = dfro;
    if (keep) *keep = m;
    else rt_tf_modal_free(&m);
    free(f), free(G);
    return dv;
}

/* the modes of lam (LAPACK's order) with Im <= 2 pi fmax, copied */
static int pick_band(int n, int nall, const double complex *lam, const double complex *V, double fmax,
                     double complex *lb, double complex *Vb)
{
    int nb = 0;
    for (int k = 0; k < nall; ++k)
        if (cimag(lam[k]) <= 2 * M_PI * fmax) {
            lb[nb] = lam[k];
            memcpy(Vb + (size_t)nb * n, V + (size_t)k * n, (size_t)n * sizeof *V);
            ++nb;
        }
    return nb;
}

/*
 * kind 0: rim-like I/O (support displacements in, reactions out: G is a 6 x 6 dynamic
 * stiffness, the Frobenius norm per frequency is a consistent measure), kind 1: the same free in
 * y (A singular), kind 2: mixed I/O with collocated point force / response and a dipole.
 */
static void test_modal_dense(int kind)
{
    static const char *names[3] = {"rim-like I/O", "rim-like I/O, free in y (A singular)",
                                   "mixed I/O, collocated point forces and a dipole"};
    fprintf(stderr, "(a) modal vs exact, chain with %s, modes by LAPACK dgeev\n", names[kind]);
    const int free_y = kind == 1, hard = kind == 2;
    chain_opts o = hard ? chain_mixed(150, 380, 1) : chain_kinematic(150, 380, free_y);
    rt_lti s;
    chain_build(&o, &s);
    const int n = s.nx;
    double complex *lam, *V, *W;
    const int nall = dense_modes(&s.A, 1e9, &lam, &V, &W);
    double complex *lb = malloc((size_t)nall * sizeof *lb), *Vb = malloc((size_t)nall * n * sizeof *Vb);
    const int nb = pick_band(n, nall, lam, V, 350, lb, Vb);
    double fmin_mode = INFINITY, fmax_mode = 0;
    int nreal = 0;
    for (int k = 0; k < nall; ++k) {
        if (cimag(lam[k]) > 0) fmin_mode = fmin(fmin_mode, cimag(lam[k])), fmax_mode = fmax(fmax_mode, cimag(lam[k]));
        nreal += cimag(lam[k]) == 0;
    }
    fprintf(stderr, "  n = %d: %d modes (Im >= 0; %d real), oscillating ones %.1f - %.1f Hz; %d in 0-350 Hz\n", n, nall,
            nreal, fmin_mode / (2 * M_PI), fmax_mode / (2 * M_PI), nb);
    CHECK((free_y || fmin_mode > 2 * M_PI * 15) && fmax_mode < 2 * M_PI * 420 && fmax_mode > 2 * M_PI * 380);
    const int NF = 1001, blk = s.ny * s.nu;
    const double f0 = free_y ? 0.25 : 0, f1 = 250; /* a singular A: no exact G at 0 */
    double *f = malloc(NF * sizeof *f);
    linspace(NF, f0, f1, f);
    double complex *Gex = malloc((size_t)NF * blk * sizeof *Gex);
    rt_err e = {{0}};
    rt_tf_stats st;
    const double t0 = rt_wall_seconds();
    int rc = rt_tf_exact_run(&s, NF, f, RT_TF_SIDE_AUTO, Gex, &st, &e);
    const double t_ex = rt_wall_seconds() - t0;
    CHECK_MSG(rc == ROTYRE_OK, "%s", e.msg);
    fprintf(stderr, "  exact: %d frequencies %.3f s (%.2f ms each: LU %.2f ms, %ld solves %.2f ms; LU %.0f entries)\n",
            NF, t_ex, 1e3 * t_ex / NF, 1e3 * st.seconds_factor / NF, st.solves, 1e3 * st.seconds_solve / NF, st.lu_nnz);

    /* all modes: the expansion is exact, the residual ~ 0 */
    rt_tf_modal_opts none = {.ref_hz = -1};
    double d, fro;
    if (!hard) {
        d = modal_vs_exact("all modes, computed W", &s, nall, lam, V, NULL, NULL, f0, f1, NF, Gex, NULL, NULL);
        CHECK(d < 1e-8);
        d = modal_vs_exact("all modes, LAPACK's W", &s, nall, lam, V, W, NULL, f0, f1, NF, Gex, NULL, NULL);
        CHECK(d < 1e-8);
        d = modal_vs_exact("all modes, no residual", &s, nall, lam, V, NULL, &none, f0, f1, NF, Gex, NULL, NULL);
        CHECK(d < 1e-8);
    }
    /* the band with the static residual (docs/theory.md §17.2) */
    rt_tf_modal mb;
    double fro_band;
    const double dband =
        modal_vs_exact("0-350 Hz, static residual", &s, nb, lb, Vb, NULL, NULL, f0, f1, NF, Gex, &mb, &fro_band);
    fprintf(stderr,
            "  => modal (0-350 Hz, static residual) vs exact in %g-250 Hz: max deviation %.3f %% (|dG|_F / |G|_F per "
            "frequency)%s, %.3f %% per entry\n",
            f0, 100 * fro_band, hard ? " (not asserted: theory §17.2)" : "", 100 * dband);
    if (!hard) CHECK(fro_band < 0.01);
    CHECK(mb.corrected && mb.singular == free_y && !mb.nres);
    if (free_y) CHECK(cimag(mb.s_ref) > 0 && creal(mb.s_ref) == 0);
    else CHECK(mb.s_ref == 0);
    rt_tf_modal_free(&mb);
    modal_vs_exact("0-350 Hz, no residual", &s, nb, lb, Vb, NULL, &none, f0, f1, NF, Gex, NULL, &fro);
    CHECK(fro > 3 * fro_band); /* the residual is what makes it work */
    rt_tf_modal_opts at5 = {.ref_hz = 5}, first = {.residual_points = 1};
    modal_vs_exact("0-350 Hz, static at 5 Hz", &s, nb, lb, Vb, NULL, &at5, f0, f1, NF, Gex, NULL, &fro);
    CHECK(fro < 2 * fro_band);
    modal_vs_exact("0-350 Hz, first-order residual", &s, nb, lb, Vb, NULL, &first, f0, f1, NF, Gex, NULL, &fro);
    CHECK(fro < 2 * fro_band);
    /* the dynamic residual: geometric convergence in the number of points */
    double prev = INFINITY;
    for (int K = 4; K <= 8; K += 2) {
        rt_tf_modal_opts dyn = {.residual_points = K, .residual_fmax_hz = 250};
        char label[64];
        snprintf(label, sizeof label, "0-350 Hz, dynamic residual K=%d", K);
        d = modal_vs_exact(label, &s, nb, lb, Vb, NULL, &dyn, f0, f1, NF, Gex, NULL, NULL);
        CHECK(d < 0.5 * prev);
        prev = d;
    }
    fprintf(stderr, "  => with the dynamic residual (8 points): %.2e per entry\n", prev);
    CHECK(prev < 1e-4);
    free(lam), free(V), free(W), free(lb), free(Vb), free(f), free(Gex);
    rt_lti_free(&s);
}

/* two identical chains side by side (every eigenvalue double): the left eigenvectors of each
 * pair must be biorthonormalised together; the modal sum over all modes must equal exact */
static void stack2(const rt_csc *a, const rt_csc *b, int rowoff, rt_csc *out)
{ /* out = [a 0; 0 b] when rowoff > 0 (block diagonal), [a b] side by side in rows when rowoff = 0 */
    trip t = {0};
    for (int c = 0; c < a->ncols; ++c)
        for (int64_t q = a->p[c]; q < a->p[c + 1]; ++q) trip_add(&t, (int)a->i[q], c, a->x[q]);
    for (int c = 0; c < b->ncols; ++c)
        for (int64_t q = b->p[c]; q < b->p[c + 1]; ++q)
            trip_add(&t, (int)b->i[q] + rowoff, c + a->ncols, b->x[q]);
    trip_csc(&t, a->nrows + rowoff, a->ncols + b->ncols, out);
    trip_free(&t);
}

static void test_double_modes(void)
{
    fprintf(stderr, "(a) two identical chains: double eigenvalues\n");
    chain_opts o = chain_kinematic(40, 380, 0);
    o.nu = 3, o.ny = 3;
    rt_lti c1;
    chain_build(&o, &c1);
    const int n1 = c1.nx, n = 2 * n1;
    /* x = [x1; x2]: A = diag(A1, A1), B = [B1 0; 0 B1], C = [C1 2 C1] (inputs of both, outputs summed) */
    rt_lti s = {0};
    s.nx = n, s.nu = 2 * c1.nu, s.ny = c1.ny;
    stack2(&c1.A, &c1.A, n1, &s.A), stack2(&c1.B, &c1.B, n1, &s.B), stack2(&c1.Bp, &c1.Bp, n1, &s.Bp);
    rt_csc C2;
    rt_err e = {{0}};
    CHECK(rt_csc_alloc(&C2, c1.C.nrows, c1.C.ncols, c1.C.p[c1.C.ncols], &e) == 0);
    memcpy(C2.p, c1.C.p, ((size_t)c1.C.ncols + 1) * sizeof *C2.p);
    memcpy(C2.i, c1.C.i, (size_t)c1.C.p[c1.C.ncols] * sizeof *C2.i);
    for (int64_t q = 0; q < c1.C.p[c1.C.ncols]; ++q) C2.x[q] = 2 * c1.C.x[q];
    stack2(&c1.C, &C2, 0, &s.C), stack2(&c1.D, &c1.D, 0, &s.D), stack2(&c1.Dp, &c1.Dp, 0, &s.Dp);
    for (int64_t q = 0; q < s.D.p[s.D.ncols]; ++q)
        if (s.D.p[c1.nu] <= q) s.D.x[q] *= 2, s.Dp.x[q] *= 2;
    CHECK_MSG(rt_lti_check(&s, &e) == 0, "%s", e.msg);
    double complex *lam, *V, *W;
    const int nall = dense_modes(&s.A, 1e9, &lam, &V, &W);
    /* LAPACK's eigenvectors of a double eigenvalue sit in one chain each; mix them (any basis
     * of the eigenspace is as good), so that the pair must be taken together */
    int pairs = 0;
    double split = 0;
    unsigned char *done = calloc((size_t)nall, 1);
    for (int a = 0; a < nall; ++a) {
        int b = -1;
        for (int k = 0; k < nall; ++k)
            if (k != a && !done[k] && !done[a] && (b < 0 || cabs(lam[k] - lam[a]) < cabs(lam[b] - lam[a]))) b = k;
        if (b < 0 || cabs(lam[b] - lam[a]) > 1e-9 * cabs(lam[a])) continue;
        split = fmax(split, cabs(lam[b] - lam[a]) / cabs(lam[a]));
        done[a] = done[b] = 1, ++pairs;
        double complex *va = V + (size_t)a * n, *vb = V + (size_t)b * n;
        for (int r = 0; r < n; ++r) {
            const double complex x = va[r], y = vb[r];
            va[r] = x + 0.7 * y, vb[r] = y - 0.3 * x;
        }
    }
    free(done);
    fprintf(stderr, "  %d modes: %d double pairs (computed eigenvalues split by <= %.1e relative)\n", nall, pairs, split);
    CHECK(2 * pairs == nall);
    const int NF = 201, blk = s.ny * s.nu;
    double *f = malloc(NF * sizeof *f);
    linspace(NF, 0, 500, f);
    double complex *Gex = malloc((size_t)NF * blk * sizeof *Gex);
    CHECK(rt_tf_exact_run(&s, NF, f, RT_TF_SIDE_AUTO, Gex, NULL, &e) == ROTYRE_OK);
    rt_tf_modal m;
    double d = modal_vs_exact("all (double) modes, computed W", &s, nall, lam, V, NULL, NULL, 0, 500, NF, Gex, &m, NULL);
    fprintf(stderr, "  %d of them in clusters\n", m.clustered);
    CHECK(d < 1e-8 && m.clustered >= nall - 2);
    rt_tf_modal_free(&m);
    d = modal_vs_exact("all (double) modes, LAPACK's W", &s, nall, lam, V, W, NULL, 0, 500, NF, Gex, NULL, NULL);
    CHECK(d < 1e-8);
    /* rt_tf_left_vectors: W^H V = I (over all pairs of modes, not only within clusters) */
    double complex *Wl = malloc((size_t)nall * n * sizeof *Wl);
    double lres = 1;
    CHECK(rt_tf_left_vectors(&s, nall, lam, V, Wl, NULL, &lres, &e) == ROTYRE_OK);
    double worst = 0;
    for (int a = 0; a < nall; ++a)
        for (int b = 0; b < nall; ++b) {
            double complex g = 0;
            for (int r = 0; r < n; ++r) g += conj(Wl[(size_t)a * n + r]) * V[(size_t)b * n + r];
            worst = fmax(worst, cabs(g - (a == b)));
        }
    fprintf(stderr, "  rt_tf_left_vectors: |W^H V - I|_max = %.1e, left residual %.1e\n", worst, lres);
    CHECK(worst < 1e-9 && lres < 1e-14);
    d = modal_vs_exact("all (double) modes, that W", &s, nall, lam, V, Wl, NULL, 0, 500, NF, Gex, NULL, NULL);
    CHECK(d < 1e-8);
    free(Wl);
    rt_tf_modal_opts nocl = {.cluster_tol = 1e-30}; /* each pair taken apart: wrong */
    d = modal_vs_exact("the same without clusters", &s, nall, lam, V, NULL, &nocl, 0, 500, NF, Gex, NULL, NULL);
    CHECK(d > 1e-3);
    free(lam), free(V), free(W), free(f), free(Gex);
    rt_csc_free(&C2);
    rt_lti_free(&c1), rt_lti_free(&s);
}

/* ---- (b) ------------------------------------------------------------------------------- */

static void test_large(void)
{
    fprintf(stderr, "(b) n = 4000, modes 0-350 Hz by rt_eig_band (the chain's modes go on to 4.5 kHz)\n");
    chain_opts o = chain_kinematic(1000, 4500, 0);
    rt_lti s;
    chain_build(&o, &s);
    const int n = s.nx, cap = 400;
    rt_sparse As = {n, s.A.p, s.A.i, s.A.x};
    rt_eig_opts eo = {.fmin_hz = 0, .fmax_hz = 350, .max_modes = cap};
    double complex *lam = malloc(cap * sizeof *lam), *V = malloc((size_t)cap * n * sizeof *V);
    int nm = 0;
    rt_eig_stats es;
    rt_err e = {{0}};
    double t0 = rt_wall_seconds();
    int rc = rt_eig_band(&As, &eo, &nm, lam, V, &es, &e);
    const double t_eig = rt_wall_seconds() - t0;
    CHECK_MSG(rc == ROTYRE_OK, "%s", e.msg);
    CHECK(!es.truncated);
    fprintf(stderr, "  rt_eig_band: %d modes in 0-350 Hz, %.2f s (%d shifts)\n", nm, t_eig, es.shifts);
    const int NF = 251, blk = s.ny * s.nu;
    double *f = malloc(NF * sizeof *f);
    linspace(NF, 0, 250, f);
    double complex *Gex = malloc((size_t)NF * blk * sizeof *Gex);
    rt_tf_stats st;
    t0 = rt_wall_seconds();
    rc = rt_tf_exact_run(&s, NF, f, RT_TF_SIDE_AUTO, Gex, &st, &e);
    const double t_ex = rt_wall_seconds() - t0;
    CHECK_MSG(rc == ROTYRE_OK, "%s", e.msg);
    fprintf(stderr, "  exact: %d frequencies %.3f s (%.2f ms each: LU %.2f ms, %ld solves; LU %.0f entries, %.2g flops)\n",
            NF, t_ex, 1e3 * t_ex / NF, 1e3 * st.seconds_factor / NF, st.solves, st.lu_nnz, st.lu_flops);
    if (!rc && nm > 0) {
        double fs, f1st;
        const double ds = modal_vs_exact("eig_band modes, static", &s, nm, lam, V, NULL, NULL, 0, 250, NF, Gex, NULL, &fs);
        rt_tf_modal_opts first = {.residual_points = 1};
        const double d1 =
            modal_vs_exact("eig_band modes, first order", &s, nm, lam, V, NULL, &first, 0, 250, NF, Gex, NULL, &f1st);
        rt_tf_modal m;
        rt_tf_modal_opts dyn = {.residual_points = 8, .residual_fmax_hz = 250};
        const double d =
            modal_vs_exact("eig_band modes, dynamic K=8", &s, nm, lam, V, NULL, &dyn, 0, 250, NF, Gex, &m, NULL);
        fprintf(stderr,
                "  => modal vs exact in 0-250 Hz: static residual %.2f %% (Frobenius; %.2f %% per entry), first order "
                "%.2f %% (%.2f %%), dynamic %.1e per entry\n",
                100 * fs, 100 * ds, 100 * f1st, 100 * d1, d);
        CHECK(d < 1e-4);
        /* timing of the modal evaluation at 1000 frequencies (information) */
        double *f1 = malloc(1000 * sizeof *f1);
        double complex *G1 = malloc((size_t)1000 * blk * sizeof *G1);
        linspace(1000, 0, 350, f1);
        t0 = rt_wall_seconds();
        rc = rt_tf_modal_eval(&m, 1000, f1, G1, &e);
        CHECK(rc == ROTYRE_OK);
        fprintf(stderr, "  modal G at 1000 frequencies (%d modes, %d x %d): %.4f s; build %.3f s (%d LUs)\n", nm, s.ny,
                s.nu, rt_wall_seconds() - t0, m.seconds, m.factorisations);
        free(f1), free(G1);
        rt_tf_modal_free(&m);
    }
    free(lam), free(V), free(f), free(Gex);
    rt_lti_free(&s);
}

/* ---- (c) ------------------------------------------------------------------------------- */

static void test_failures(void)
{
    fprintf(stderr, "(c) failures\n");
    chain_opts o = chain_mixed(10, 380, 0);
    o.nu = 3, o.ny = 2;
    rt_lti s;
    chain_build(&o, &s);
    rt_err e = {{0}};
    double complex G[6];
    double fbad = NAN;
    CHECK(rt_tf_exact_run(&s, 1, &fbad, RT_TF_SIDE_AUTO, G, NULL, &e) == ROTYRE_E_ARG);
    fprintf(stderr, "  NaN frequency: %s\n", e.msg);
    double f1 = 10;
    CHECK(rt_tf_exact_run(&s, 1, &f1, 7, G, NULL, &e) == ROTYRE_E_ARG);
    fprintf(stderr, "  side 7: %s\n", e.msg);
    rt_tf_modal m;
    double complex lam = CMPLX(-1, -100), v[40] = {1};
    CHECK(rt_tf_modal_build(&m, &s, 1, &lam, v, NULL, NULL, &e) == ROTYRE_E_ARG);
    fprintf(stderr, "  Im < 0: %s\n", e.msg);
    s.B.nrows = 3;
    CHECK(rt_tf_exact_run(&s, 1, &f1, RT_TF_SIDE_AUTO, G, NULL, &e) == ROTYRE_E_ARG);
    fprintf(stderr, "  bad B: %s\n", e.msg);
    rt_lti_free(&s);
    /* s on an eigenvalue: an integrator x' = u, y = x; exact G at f = 0 is singular */
    rt_lti t = {0};
    t.nx = t.nu = t.ny = 1;
    const double zero = 0, one = 1;
    rt_csc_from_dense(&t.A, 1, 1, &zero, 0, &e), rt_csc_from_dense(&t.B, 1, 1, &one, 0, &e);
    rt_csc_from_dense(&t.Bp, 1, 1, &zero, 0, &e), rt_csc_from_dense(&t.C, 1, 1, &one, 0, &e);
    rt_csc_from_dense(&t.D, 1, 1, &zero, 0, &e), rt_csc_from_dense(&t.Dp, 1, 1, &zero, 0, &e);
    double f0 = 0;
    CHECK(rt_tf_exact_run(&t, 1, &f0, RT_TF_SIDE_AUTO, G, NULL, &e) == ROTYRE_E_SOLVER);
    fprintf(stderr, "  s on an eigenvalue: %s\n", e.msg);
    CHECK(rt_tf_exact_run(&t, 1, &f1, RT_TF_SIDE_AUTO, G, NULL, &e) == ROTYRE_OK);
    CHECK(cabs(G[0] - 1 / CMPLX(0, 2 * M_PI * f1)) < 1e-14);
    /* the integrator's modal model: the single mode at 0 (singular A): exact 1/s */
    double complex l0 = 0, v0 = 1;
    CHECK(rt_tf_modal_build(&m, &t, 1, &l0, &v0, NULL, NULL, &e) == ROTYRE_OK);
    CHECK(m.singular == 1 && m.real[0] == 1);
    CHECK(rt_tf_modal_eval(&m, 1, &f1, G, &e) == ROTYRE_OK);
    CHECK(cabs(G[0] - 1 / CMPLX(0, 2 * M_PI * f1)) < 1e-12);
    CHECK(rt_tf_modal_eval(&m, 1, &f0, G, &e) == ROTYRE_E_ARG);
    fprintf(stderr, "  modal at its pole: %s\n", e.msg);
    rt_tf_modal_free(&m);
    rt_lti_free(&t);
}

int main(void)
{
    test_exact_dense();
    test_modal_dense(0);
    test_modal_dense(1);
    test_modal_dense(2);
    test_double_modes();
    test_large();
    test_failures();
    CHECK_DONE();
}
