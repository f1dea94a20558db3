/*
 * bench/linear_tf: cost of the transfer functions (linear/transfer.c, docs/theory.md §17.2) on
 * one core for a synthetic sparse model of the default tyre's size: a chain of masses with two
 * degrees of freedom (x, y), springs, Rayleigh damping and gyroscopic coupling, state-space
 * x = [q; v], n = 4 * masses (default 5000: n = 20 000); 18 inputs (6 support displacements
 * with B and Bp, 12 point forces), 6 outputs (support reactions with C, D, Dp). Its modes run
 * from 20 Hz to ~15 kHz, ~150 of them in 0-350 Hz.
 *   exact   G at nf frequencies in 0-350 Hz (one complex LU per frequency, 6 solves: the
 *           outputs' side)
 *   modes   rt_eig_band, 0-350 Hz
 *   modal   build (left eigenvectors: one LU per mode; static residual, and the dynamic one
 *           with 8 points to 250 Hz) and G at nf frequencies
 * Prints a table; --json prints one JSON object. Not a test (tests/test_transfer.c checks).
 *   linear_tf [--json] [--masses N] [--nf N]
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "malloc_policy.h"
#include "eig_band.h"
#include "lti.h"
#include "rotyre/rotyre.h"
#include "transfer.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* column-wise builder: entries appended column by column, rows ascending within a column */
typedef struct colb {
    rt_csc m;
    int64_t cap, nnz;
    int col;
} colb;

static int colb_init(colb *b, int nrows, int ncols, int64_t cap, rt_err *e)
{
    b->cap = cap, b->nnz = 0, b->col = 0;
    return rt_csc_alloc(&b->m, nrows, ncols, cap, e);
}

static void colb_put(colb *b, int c, int r, double v) /* c >= current column; rows ascending per column */
{
    while (b->col < c) b->m.p[++b->col] = b->nnz;
    if (b->nnz == b->cap) abort();
    b->m.i[b->nnz] = r, b->m.x[b->nnz++] = v;
}

static void colb_done(colb *b)
{
    while (b->col < b->m.ncols) b->m.p[++b->col] = b->nnz;
}

/* the chain: masses N, x modes ~20 Hz .. f_hi; y stiffness 0.72 (chain), 0.81 (ground) of x */
static int build(int N, double f_hi, rt_lti *s, rt_err *e)
{
    const int nd = 2 * N, n = 2 * nd, nu = 18, ny = 6;
    memset(s, 0, sizeof *s);
    s->nx = n, s->nu = nu, s->ny = ny;
    double *m = malloc((size_t)nd * sizeof *m), *kc = malloc((size_t)nd * sizeof *kc), *kd = calloc((size_t)nd, sizeof *kd);
    if (!m || !kc || !kd) return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    const double w_lo = 2 * M_PI * 20, w_hi = 2 * M_PI * f_hi, w2 = 2 * M_PI * 400, z1 = 0.01, z2 = 0.015;
    const double beta = 2 * (z2 * w2 - z1 * w_lo) / (w2 * w2 - w_lo * w_lo), alpha = 2 * z1 * w_lo - beta * w_lo * w_lo;
    const double kgx = w_lo * w_lo, kx = (w_hi * w_hi - w_lo * w_lo) / 4, g = 2 * (2 * M_PI * 3);
    for (int i = 0; i < N; ++i) m[2 * i] = m[2 * i + 1] = 1 + 0.25 * sin(1.7 * i + 0.3);
    /* kc[a]: spring between DOF a and a + 2; kd[a]: diagonal of K */
    for (int a = 0; a < nd; ++a) {
        const int i = a / 2, d = a % 2;
        kc[a] = i + 1 < N ? (d ? 0.72 : 1.0) * kx * (1 + 0.1 * cos(0.9 * i)) : 0;
        kd[a] += kc[a] + (d ? 0.81 : 1.0) * kgx;
        if (a + 2 < nd) kd[a + 2] += kc[a];
    }
    /* supports: 0 ground x (all x), 1 ground y (all y), 2 left x, 3 left y, 4 right x, 5 right y */
    const double ke[2] = {kx, 0.72 * kx};
    kd[0] += ke[0], kd[1] += ke[1], kd[nd - 2] += ke[0], kd[nd - 1] += ke[1];
    colb A, B, Bp, C, D, Dp;
    int st = colb_init(&A, n, n, (int64_t)nd * 8 + 16, e);
    if (!st) st = colb_init(&B, n, nu, 4 * (int64_t)nd, e);
    if (!st) st = colb_init(&Bp, n, nu, 4 * (int64_t)nd, e);
    if (!st) st = colb_init(&C, ny, n, 4 * (int64_t)nd, e);
    if (!st) st = colb_init(&D, ny, nu, 16, e);
    if (!st) st = colb_init(&Dp, ny, nu, 16, e);
    if (st) return st;
    /* A columns: q_b (rows nd + a: -K_ab / m_a), then v_b (row b: 1; rows nd + a: damping, gyro) */
    for (int b = 0; b < nd; ++b)
        for (int a = b - 2; a <= b + 2; a += 2) {
            if (a < 0 || a >= nd) continue;
            const double k = a == b ? kd[a] : -kc[a < b ? a : b];
            colb_put(&A, b, nd + a, -k / m[a]);
        }
    for (int b = 0; b < nd; ++b) {
        const int c = nd + b;
        colb_put(&A, c, b, 1.0);
        /* rows nd + a for a in b-2 .. b+2: stiffness-proportional damping, alpha, gyroscopic (x <-> y of one mass) */
        for (int a = b - 2; a <= b + 2; ++a) {
            if (a < 0 || a >= nd) continue;
            double v = 0;
            if (a == b) v = -alpha - beta * kd[a] / m[a];
            else if ((a - b) % 2 == 0) v = beta * kc[a < b ? a : b] / m[a];
            else if (a / 2 == b / 2) v = b % 2 ? -g : g; /* row x (a even) gets -g v_y; row y gets +g v_x */
            if (v != 0) colb_put(&A, c, nd + a, v);
        }
    }
    /* inputs 0..5: support displacements; 6..17: forces x and y at 6 points along the chain */
    const int sfirst[6] = {0, 1, 0, 1, nd - 2, nd - 1}, scnt[6] = {N, N, 1, 1, 1, 1};
    const double sk[6] = {kgx, 0.81 * kgx, ke[0], ke[1], ke[0], ke[1]};
    for (int j = 0; j < 6; ++j)
        for (int c = 0; c < scnt[j]; ++c) {
            const int a = sfirst[j] + 2 * c;
            colb_put(&B, j, nd + a, sk[j] / m[a]), colb_put(&Bp, j, nd + a, beta * sk[j] / m[a]);
        }
    for (int j = 6; j < nu; ++j) {
        const int a = 2 * ((j - 6) / 2 * N / 6 + N / 12) + (j - 6) % 2;
        colb_put(&B, j, nd + a, 1 / m[a]);
    }
    /* outputs: support reactions sum k (q - u) + beta k (v - u'); C built by columns */
    for (int c = 0; c < n; ++c) {
        const int a = c < nd ? c : c - nd;
        const double f = c < nd ? 1 : beta;
        for (int r = 0; r < 6; ++r) {
            const int in = (a - sfirst[r]) % 2 == 0 && a >= sfirst[r] && (a - sfirst[r]) / 2 < scnt[r];
            if (in) colb_put(&C, c, r, f * sk[r]);
        }
    }
    for (int j = 0; j < 6; ++j) colb_put(&D, j, j, -scnt[j] * sk[j]), colb_put(&Dp, j, j, -beta * scnt[j] * sk[j]);
    colb_done(&A), colb_done(&B), colb_done(&Bp), colb_done(&C), colb_done(&D), colb_done(&Dp);
    s->A = A.m, s->B = B.m, s->Bp = Bp.m, s->C = C.m, s->D = D.m, s->Dp = Dp.m;
    free(m), free(kc), free(kd);
    return rt_lti_check(s, e);
}

int main(int argc, char **argv)
{
    rt_malloc_policy_for_programs(); /* base/malloc_policy.h */
    int json = 0, N = 5000, nf = 1000;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "--masses") && i + 1 < argc) N = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--nf") && i + 1 < argc) nf = atoi(argv[++i]);
        else {
            fprintf(stderr, "usage: linear_tf [--json] [--masses N] [--nf N]\n");
            return 2;
        }
    }
    if (N < 12 || nf < 1) {
        fprintf(stderr, "linear_tf: --masses >= 12, --nf >= 1\n");
        return 2;
    }
    rt_err e = {{0}};
    rt_lti s;
    if (build(N, 15000, &s, &e)) {
        fprintf(stderr, "linear_tf: %s\n", e.msg);
        return 1;
    }
    const int n = s.nx, blk = s.ny * s.nu, cap = 1000;
    double *f = malloc((size_t)nf * sizeof *f);
    double complex *Ge = malloc((size_t)nf * blk * sizeof *Ge), *Gm = malloc((size_t)nf * blk * sizeof *Gm);
    double complex *lam = malloc(cap * sizeof *lam), *V = malloc((size_t)cap * n * sizeof *V);
    if (!f || !Ge || !Gm || !lam || !V) {
        fprintf(stderr, "linear_tf: out of memory\n");
        return 1;
    }
    for (int k = 0; k < nf; ++k) f[k] = 350.0 * k / (nf > 1 ? nf - 1 : 1);
    rt_tf_stats xs;
    double t0 = now();
    int rc = rt_tf_exact_run(&s, nf, f, RT_TF_SIDE_AUTO, Ge, &xs, &e);
    const double t_exact = now() - t0;
    if (rc) fprintf(stderr, "linear_tf: exact: %s\n", e.msg);
    rt_sparse As = {n, s.A.p, s.A.i, s.A.x};
    rt_eig_opts eo = {.fmin_hz = 0, .fmax_hz = 350, .max_modes = cap};
    rt_eig_stats es;
    int nm = 0;
    t0 = now();
    if (!rc && (rc = rt_eig_band(&As, &eo, &nm, lam, V, &es, &e))) fprintf(stderr, "linear_tf: modes: %s\n", e.msg);
    const double t_modes = now() - t0;
    double t_build[2] = {0, 0}, t_eval[2] = {0, 0}, dev[2] = {0, 0};
    int lus[2] = {0, 0};
    for (int v = 0; v < 2 && !rc; ++v) {
        rt_tf_modal_opts mo = {.residual_points = v ? 8 : 0, .residual_fmax_hz = v ? 250 : 0};
        rt_tf_modal m;
        t0 = now();
        if ((rc = rt_tf_modal_build(&m, &s, nm, lam, V, NULL, &mo, &e))) {
            fprintf(stderr, "linear_tf: modal: %s\n", e.msg);
            break;
        }
        t_build[v] = now() - t0, lus[v] = m.factorisations;
        t0 = now();
        rc = rt_tf_modal_eval(&m, nf, f, Gm, &e);
        t_eval[v] = now() - t0;
        /* deviation in 0-250 Hz: |dG|_F / |G|_F per frequency (G: 6 x 18, the 6 x 6 support block in N/m) */
        for (int k = 0; k < nf && !rc; ++k) {
            if (f[k] > 250) break;
            double a = 0, b = 0;
            for (int j = 0; j < 6; ++j)
                for (int i = 0; i < 6; ++i) {
                    const size_t q = (size_t)k * blk + (size_t)j * s.ny + i;
                    a += pow(cabs(Gm[q] - Ge[q]), 2), b += pow(cabs(Ge[q]), 2);
                }
            if (b > 0) dev[v] = fmax(dev[v], sqrt(a / b));
        }
        rt_tf_modal_free(&m);
    }
    if (json) {
        printf("{\"states\": %d, \"inputs\": %d, \"outputs\": %d, \"frequencies\": %d, \"status\": %d, ", n, s.nu, s.ny, nf, rc);
        printf("\"exact_s\": %.4g, \"exact_ms_per_frequency\": %.4g, \"exact_factor_s\": %.4g, \"exact_solve_s\": %.4g, "
               "\"lu_entries\": %.0f, \"lu_flops\": %.4g, \"solves\": %ld, ",
               t_exact, 1e3 * t_exact / nf, xs.seconds_factor, xs.seconds_solve, xs.lu_nnz, xs.lu_flops, xs.solves);
        printf("\"modes_s\": %.4g, \"modes\": %d, ", t_modes, nm);
        printf("\"modal_static_build_s\": %.4g, \"modal_static_eval_s\": %.4g, \"modal_static_dev\": %.4g, "
               "\"modal_dynamic_build_s\": %.4g, \"modal_dynamic_eval_s\": %.4g, \"modal_dynamic_dev\": %.4g, "
               "\"target_exact_s\": 5, \"target_modal_s\": 0.1}\n",
               t_build[0], t_eval[0], dev[0], t_build[1], t_eval[1], dev[1]);
    } else {
        printf("transfer functions, synthetic chain: n = %d states, %d inputs, %d outputs, %d frequencies 0-350 Hz\n", n,
               s.nu, s.ny, nf);
        printf("  %-34s %9.3f s  (%.2f ms per frequency: LU %.2f ms, %ld solves %.2f ms; L+U %.0f entries, %.3g flops)"
               "  target 5 s\n",
               "exact G", t_exact, 1e3 * t_exact / nf, 1e3 * xs.seconds_factor / nf, xs.solves,
               1e3 * xs.seconds_solve / nf, xs.lu_nnz, xs.lu_flops);
        printf("  %-34s %9.3f s  (%d modes)\n", "modes 0-350 Hz (rt_eig_band)", t_modes, nm);
        for (int v = 0; v < 2; ++v)
            printf("  modal G, %-25s %9.4f s  (build %.3f s, %d LUs; |dG|/|G| vs exact in 0-250 Hz %.2e)  target 0.1 s\n",
                   v ? "dynamic residual (8 pts)" : "static residual", t_eval[v], t_build[v], lus[v], dev[v]);
    }
    free(f), free(Ge), free(Gm), free(lam), free(V);
    rt_lti_free(&s);
    return rc ? 1 : 0;
}
