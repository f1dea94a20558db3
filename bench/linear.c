/*
 * bench/linear: the linear model of the tyre end to end on one core (issue 6, docs/theory.md
 * §15-§17), at a load and speed on a flat road:
 *   steady       steady free rolling (continuation from the static preload, Newton)
 *   linearise    A, B, B', C, D, D' (rim 6, ground 6, 9 x 5 patch heights; spindle 6)
 *   modes        all modes of A in 0-350 Hz (ARPACK shift-invert, UMFPACK complex)
 *   G exact      at nf frequencies in 0-350 Hz (one complex LU per frequency)
 *   G modal      build (left eigenvectors, dynamic residual K = 8 to 350 Hz) and evaluation
 *   linsim       5 s at 10 kHz of ground_z pink-ish input: full implicit (one LU) and modal
 * Targets of issue 6 (shipped mesh, one core): linearisation <= 10 s, modes <= 5 s,
 * exact G <= 5 s, modal G <= 0.1 s. Prints a table; --json one JSON object. Not a test.
 *   linear [--json] [--tyre FILE.tir] [--load N] [--speed V] [--nf N] [--coarse]
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "eig_band.h"
#include "linearise.h"
#include "linsim.h"
#include "rotyre/rotyre.h"
#include "steady_rolling.h"
#include "transfer.h"
#include "tyre_internal.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    const char *tyre = ROTYRE_DEFAULT_TYRE;
    double load = 4000, speed = 20;
    int json = 0, nf = 1000, coarse = 0;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "--coarse")) coarse = 1;
        else if (!strcmp(argv[i], "--tyre") && i + 1 < argc) tyre = argv[++i];
        else if (!strcmp(argv[i], "--load") && i + 1 < argc) load = atof(argv[++i]);
        else if (!strcmp(argv[i], "--speed") && i + 1 < argc) speed = atof(argv[++i]);
        else if (!strcmp(argv[i], "--nf") && i + 1 < argc) nf = atoi(argv[++i]);
        else {
            fprintf(stderr, "usage: linear [--json] [--tyre FILE.tir] [--load N] [--speed V] [--nf N] [--coarse]\n");
            return 2;
        }
    }
    rotyre_tyre *t = rotyre_tyre_new();
    if (rotyre_tyre_load(t, tyre) < 0) {
        fprintf(stderr, "linear: %s\n", rotyre_last_error(t));
        return 1;
    }
    if (coarse) { /* the interface-test mesh (tests/test_mesh.h) */
        t->p.nc = 24, t->p.nl_bead = 1, t->p.nl_sidewall = 2, t->p.nl_shoulder = 1, t->p.nl_crown = 4;
        if (rt_tyre_rederive(t)) return 1;
    }
    rt_err e = {{0}};
    double w_steady = 0, w_lin = 0, w_modes = 0, w_exact = 0, w_build = 0, w_modal = 0, w_sim = 0, w_simm = 0;
    double t0 = now();
    rt_rolling R;
    int st = rt_rolling_init(&R, t, NULL, &e);
    rt_rolling_opts ro = {speed, load, 0, 0};
    if (!st) st = rt_rolling_solve(&R, &ro, &e);
    w_steady = now() - t0;
    if (st) {
        fprintf(stderr, "linear: steady state: %s\n", e.msg);
        return 1;
    }
    rt_lin_opts lo = {.rim = RT_LIN_RIM_FREE, .patch_nx = 9, .patch_ny = 5};
    rt_linear L;
    t0 = now();
    st = rt_linearise(&R.E, R.y, &lo, &L, &e);
    w_lin = now() - t0;
    if (st) {
        fprintf(stderr, "linear: linearise: %s\n", e.msg);
        return 1;
    }
    const rt_lti *s = &L.sys;
    const int n = s->nx, cap = 1200;
    rt_sparse As = {n, s->A.p, s->A.i, s->A.x};
    rt_eig_opts eo = {.fmin_hz = 0, .fmax_hz = 350, .max_modes = cap, .max_decay = 0.15 * 2 * M_PI * 350};
    double complex *lam = malloc(cap * sizeof *lam), *V = malloc((size_t)cap * n * sizeof *V);
    int nm = 0;
    rt_eig_stats es;
    t0 = now();
    st = rt_eig_band(&As, &eo, &nm, lam, V, &es, &e);
    w_modes = now() - t0;
    if (st) fprintf(stderr, "linear: modes: %s\n", e.msg);
    double *f = malloc((size_t)nf * sizeof *f);
    for (int k = 0; k < nf; ++k) f[k] = 0.5 + 349.5 * k / (nf > 1 ? nf - 1 : 1);
    const size_t blk = (size_t)s->ny * s->nu;
    double complex *Ge = malloc((size_t)nf * blk * sizeof *Ge), *Gm = malloc((size_t)nf * blk * sizeof *Gm);
    rt_tf_stats ts;
    t0 = now();
    int st_ex = rt_tf_exact_run(s, nf, f, RT_TF_SIDE_AUTO, Ge, &ts, &e);
    w_exact = now() - t0;
    double maxdiff = NAN;
    rt_tf_modal m;
    memset(&m, 0, sizeof m);
    int st_m = st;
    if (!st) {
        rt_tf_modal_opts mo = {.residual_points = 8, .residual_fmax_hz = 350};
        t0 = now();
        st_m = rt_tf_modal_build(&m, s, nm, lam, V, NULL, &mo, &e);
        w_build = now() - t0;
        if (!st_m) {
            t0 = now();
            st_m = rt_tf_modal_eval(&m, nf, f, Gm, &e);
            w_modal = now() - t0;
        }
    }
    const int gz = RT_LIN_NRIM + 2;
    if (!st_ex && !st_m) {
        maxdiff = 0;
        for (int o = 0; o < s->ny; ++o) {
            double gmax = 0, dmax = 0;
            for (int k = 0; k < nf; ++k) {
                const size_t q = (size_t)k * blk + (size_t)gz * s->ny + o;
                gmax = fmax(gmax, cabs(Ge[q])), dmax = fmax(dmax, cabs(Gm[q] - Ge[q]));
            }
            if (gmax > 0) maxdiff = fmax(maxdiff, dmax / gmax);
        }
    }
    /* 5 s at 10 kHz, ground_z a sum of sines (deterministic) */
    const double h = 1e-4;
    const int64_t ns = 50000;
    double *u = calloc((size_t)ns * s->nu, sizeof *u), *y = malloc((size_t)ns * s->ny * sizeof *y);
    for (int64_t k = 0; k < ns; ++k) {
        double z = 0;
        for (int q = 1; q <= 50; ++q) z += 1e-5 * sin(2 * M_PI * 6.0 * q * k * h + q * q) / sqrt(q);
        u[(size_t)k * s->nu + gz] = z;
    }
    rt_linsim *sim = NULL;
    t0 = now();
    int st_s = rt_linsim_create(&sim, s, h, NULL, &e);
    if (!st_s) st_s = rt_linsim_run(sim, ns, u, y, &e);
    w_sim = now() - t0;
    if (st_s) fprintf(stderr, "linear: linsim: %s\n", e.msg);
    rt_linsim_free(sim);
    int st_sm = st_m;
    if (!st_m) {
        double complex *W = malloc((size_t)nm * n * sizeof *W);
        t0 = now();
        st_sm = rt_tf_left_vectors(s, nm, lam, V, W, NULL, NULL, &e);
        rt_linsim_modes md = {nm, lam, V, W, NULL, NULL}; /* timing: the cost does not depend on the residual */
        if (!st_sm) st_sm = rt_linsim_create_modal(&sim, s, &md, h, NULL, &e);
        if (!st_sm) st_sm = rt_linsim_run(sim, ns, u, y, &e);
        w_simm = now() - t0;
        if (st_sm) fprintf(stderr, "linear: modal linsim: %s\n", e.msg);
        rt_linsim_free(sim);
        free(W);
    }
    if (json) {
        printf("{\"mesh\": \"%s\", \"states\": %d, \"inputs\": %d, \"speed_mps\": %g, \"load_N\": %g, "
               "\"steady_s\": %.3f, \"linearise_s\": %.3f, \"modes_s\": %.3f, \"modes\": %d, \"exact_G_s\": %.3f, "
               "\"modal_build_s\": %.3f, \"modal_G_s\": %.4f, \"nf\": %d, \"modal_vs_exact\": %.3g, "
               "\"linsim_5s_s\": %.3f, \"linsim_modal_5s_s\": %.3f}\n",
               coarse ? "coarse" : "shipped", n, s->nu, speed, load, w_steady, w_lin, w_modes, nm, w_exact, w_build,
               w_modal, nf, maxdiff, w_sim, w_simm);
    } else {
        printf("linear model, %s mesh, %g N at %g m/s: %d states, %d inputs, %d outputs\n", coarse ? "coarse" : "shipped",
               load, speed, n, s->nu, s->ny);
        printf("  %-34s %9.2f s\n", "steady state", w_steady);
        printf("  %-34s %9.2f s   (target <= 10 s)\n", "linearisation", w_lin);
        printf("  %-34s %9.2f s   (target <= 5 s; %d modes, %d shifts)\n", "modes 0-350 Hz", w_modes, nm, es.shifts);
        printf("  %-34s %9.2f s   (target <= 5 s)\n", "exact G, frequencies:", w_exact);
        printf("  %-34s %9.2f s\n", "modal G build", w_build);
        printf("  %-34s %9.4f s   (target <= 0.1 s; ground_z, max diff %.2g of the peak)\n", "modal G evaluation",
               w_modal, maxdiff);
        printf("  %-34s %9.2f s\n", "linsim 5 s at 10 kHz, implicit", w_sim);
        printf("  %-34s %9.2f s\n", "linsim 5 s at 10 kHz, modal", w_simm);
        printf("  (%d frequencies in 0.5-350 Hz)\n", nf);
    }
    free(lam), free(V), free(f), free(Ge), free(Gm), free(u), free(y);
    rt_tf_modal_free(&m);
    rt_linear_free(&L);
    rt_rolling_free(&R);
    rotyre_tyre_free(t);
    return 0;
}
