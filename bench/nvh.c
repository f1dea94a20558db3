/*
 * bench/nvh: the poster transfer function two ways (docs/theory.md §18.3), one core:
 *   G route   the steady state and the linearisation (rotyre_linearise, no patch) and G modal at the
 *             Welch bins up to 250 Hz (modes to 350 Hz with the dynamic residual, one build)
 *   H1 route  the nonlinear transient on the poster (pink noise +-1 mm, --duration s of record at
 *             10 kHz after 0.3 s settling) and the H1 estimate (Hamming 4096, overlap 2048)
 * and the ratio of their wall times (issue 7's goal: >= 1000). --exact adds G exact at the same
 * bins. Prints a table; --json one JSON object. Not a test.
 *   nvh [--json] [--tyre FILE.tir] [--load N] [--speed V] [--duration S] [--exact]
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "malloc_policy.h"
#include "poster_signal.h"
#include "rotyre/rotyre.h"
#include "welch.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct rec {
    double *z, *fz;
    long n, cap;
} rec;

static int keep(void *user, const rotyre_sample *s)
{
    rec *r = user;
    if (r->n >= r->cap) return 1;
    r->z[r->n] = s->ground_z, r->fz[r->n] = s->F[2];
    ++r->n;
    return 0;
}

int main(int argc, char **argv)
{
    rt_malloc_policy_for_programs(); /* base/malloc_policy.h */
    const char *tyre = ROTYRE_DEFAULT_TYRE;
    double load = 4000, speed = 0, duration = 2.0;
    int json = 0, exact = 0;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "--exact")) exact = 1;
        else if (!strcmp(argv[i], "--tyre") && i + 1 < argc) tyre = argv[++i];
        else if (!strcmp(argv[i], "--load") && i + 1 < argc) load = atof(argv[++i]);
        else if (!strcmp(argv[i], "--speed") && i + 1 < argc) speed = atof(argv[++i]);
        else if (!strcmp(argv[i], "--duration") && i + 1 < argc) duration = atof(argv[++i]);
        else {
            fprintf(stderr, "usage: nvh [--json] [--tyre FILE.tir] [--load N] [--speed V] [--duration S] [--exact]\n");
            return 2;
        }
    }
    const double rate = 1e4;
    rotyre_tyre *t = rotyre_tyre_new();
    rotyre_linear *m = rotyre_linear_new();
    rotyre_road *road = rotyre_road_new();
    if (rotyre_tyre_load(t, tyre) < 0) {
        fprintf(stderr, "nvh: %s\n", rotyre_last_error(t));
        return 1;
    }
    /* G route */
    double t0 = now();
    rotyre_linearise_opts lo = {.load = load, .speed = speed};
    if (rotyre_linearise(m, t, &lo) < 0) {
        fprintf(stderr, "nvh: %s\n", rotyre_last_error(m));
        return 1;
    }
    const double w_lin = now() - t0;
    rotyre_linear_info info;
    rotyre_linear_get_info(m, &info);
    const int nbins = (int)(250.0 * 4096 / rate); /* bins 1 .. 102: 2.44-249 Hz */
    double *f = malloc(nbins * sizeof *f), *Gr = malloc((size_t)nbins * info.nu * info.ny * sizeof *Gr),
           *Gi = malloc((size_t)nbins * info.nu * info.ny * sizeof *Gi);
    for (int k = 0; k < nbins; ++k) f[k] = (k + 1) * rate / 4096;
    t0 = now();
    rotyre_tf_opts to = {ROTYRE_TF_MODAL, 0, 0, 0};
    if (rotyre_linear_tf(m, &to, nbins, f, Gr, Gi, NULL) < 0) {
        fprintf(stderr, "nvh: %s\n", rotyre_last_error(m));
        return 1;
    }
    const double w_modal = now() - t0;
    double w_exact = NAN;
    if (exact) {
        t0 = now();
        if (rotyre_linear_tf(m, NULL, nbins, f, Gr, Gi, NULL) < 0) {
            fprintf(stderr, "nvh: %s\n", rotyre_last_error(m));
            return 1;
        }
        w_exact = now() - t0;
    }
    /* H1 route */
    signal_opts so = {SIG_PINK, 1e-3, 0, 2, 500, 0, rate, duration, 1};
    int nz = 0;
    double *z = poster_signal(&so, &nz);
    rec r = {malloc(nz * sizeof(double)), malloc(nz * sizeof(double)), 0, nz};
    if (!z || !r.z || !r.fz || rotyre_road_ground_signal(road, 0.0, 1.0 / rate, z, nz) < 0) {
        fprintf(stderr, "nvh: cannot set up the poster signal\n");
        return 1;
    }
    rotyre_roll_opts ro;
    memset(&ro, 0, sizeof ro);
    ro.speed = speed, ro.load = load, ro.axle_height = info.axle_height, ro.duration = duration, ro.rate = rate;
    ro.free_rim = 1, ro.settle = 0.3;
    rotyre_run_stats rs;
    t0 = now();
    if (rotyre_roll_run(t, road, &ro, keep, &r, &rs) < 0) {
        fprintf(stderr, "nvh: %s\n", rotyre_last_error(t));
        return 1;
    }
    rt_welch_opts wo = {.nwin = 4096, .noverlap = 2048, .fs = rate, .window = RT_WINDOW_HAMMING, .detrend_mean = 1};
    double complex *h1 = malloc(2049 * sizeof *h1);
    rt_err e = {{0}};
    if (rt_welch_tfestimate(r.z, r.fz, (size_t)r.n, &wo, NULL, h1, NULL, &e)) {
        fprintf(stderr, "nvh: %s\n", e.msg);
        return 1;
    }
    const double w_h1 = now() - t0;
    const double w_g = w_lin + w_modal, ratio = w_h1 / w_g;
    const long nseg = (r.n - 2048) / 2048;
    if (json) {
        char ex[32] = "null";
        if (exact) snprintf(ex, sizeof ex, "%.3f", w_exact);
        printf("{\"tyre\": \"%s\", \"speed_mps\": %g, \"states\": %d, \"bins\": %d, \"segments\": %ld, "
               "\"record_s\": %g, \"wall_linearise_s\": %.3f, \"wall_G_modal_s\": %.3f, \"wall_G_exact_s\": %s, "
               "\"wall_H1_route_s\": %.3f, \"ratio_H1_over_G\": %.2f, \"g_route_s\": %.3f, \"h1_route_s\": %.3f, "
               "\"ratio\": %.2f}\n",
               tyre, speed, info.nx, nbins, nseg, duration, w_lin, w_modal, ex, w_h1, ratio, w_g, w_h1, ratio);
    } else {
        printf("poster transfer Fz/ground_z, %s at %g m/s (%d states), %d bins to 250 Hz\n", tyre, speed, info.nx, nbins);
        printf("  %-44s %10.2f s\n", "G route: steady state + linearisation", w_lin);
        printf("  %-44s %10.2f s\n", "G route: G modal at the bins", w_modal);
        if (exact) printf("  %-44s %10.2f s\n", "(G exact at the bins)", w_exact);
        printf("  %-44s %10.2f s  (%g s record, %ld segments)\n", "H1 route: nonlinear poster + H1", w_h1, duration, nseg);
        printf("  %-44s %10.1f   (goal >= 1000)\n", "ratio H1 route / G route", ratio);
    }
    free(f), free(Gr), free(Gi), free(z), free(r.z), free(r.fz), free(h1);
    rotyre_road_free(road);
    rotyre_linear_free(m);
    rotyre_tyre_free(t);
    return 0;
}
