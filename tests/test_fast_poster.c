/*
 * The fast model on the standing poster (docs/theory.md §19.5, issue 24's poster line) against
 * the shell's: the default tyre at 4000 N, the ground by pink noise of peak 1 mm in 2-500 Hz
 * (the compare job's signal, seed 1, 2 s at 10 kHz), H1 = Pxy / Pxx of ground_z -> Fz (Welch,
 * Hamming 4096 / 2048). The shell's H1 is the one `rotyre compare poster` wrote for the
 * validation (docs/validation/compare-poster/v0/h1.csv, `make validation`: the same signal and
 * estimate). Every resonance peak of the shell's H1 in 2-250 Hz with at least 1 dB of prominence
 * and coherence above 0.9 has a peak of the fast model's H1 within 3 % and 1.5 dB.
 * Usage: test_fast_poster TYRE.tir SHELL_H1.csv
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fast_model.h"
#include "poster_signal.h"
#include "resonance_peaks.h"
#include "rig.h"
#include "tyre_internal.h"
#include "wall_clock.h"
#include "welch.h"

#define RATE 10000.0
#define MAXF 4096

/* f, |H1 Fz|, coherence Fz: columns 1, 2, 4 of the compare job's h1.csv */
static int read_shell_h1(const char *path, double *f, double *mag, double *coh)
{
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    char line[4096];
    int n = 0;
    if (!fgets(line, sizeof line, fp)) n = -1; /* header */
    while (n >= 0 && n < MAXF && fgets(line, sizeof line, fp)) {
        double a, b, c, d;
        if (sscanf(line, "%lf,%lf,%lf,%lf", &a, &b, &c, &d) == 4) f[n] = a, mag[n] = b, coh[n] = d, ++n;
    }
    fclose(fp);
    return n;
}

static double interp(const double *x, const double *y, int n, double xi)
{
    for (int k = 1; k < n; ++k)
        if (x[k] >= xi) return y[k - 1] + (y[k] - y[k - 1]) * (xi - x[k - 1]) / (x[k] - x[k - 1]);
    return y[n - 1];
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_fast_poster TYRE.tir SHELL_H1.csv\n");
        return 2;
    }
    static double fs_[MAXF], ms_[MAXF], cs_[MAXF];
    const int ns = read_shell_h1(argv[2], fs_, ms_, cs_);
    CHECK_MSG(ns > 100, "%s: %d rows", argv[2], ns);
    if (ns <= 100) return 1;
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    rotyre_road *road = rotyre_road_new();
    signal_opts so = {SIG_PINK, 1e-3, 0, 2.0, 500.0, 0, RATE, 2.0, 1};
    int nz = 0;
    double *z = poster_signal(&so, &nz);
    CHECK(z != NULL);
    if (!z) return 1;
    rt_err e = {{0}};
    rt_rig rig;
    int st = rt_fast_rig_preload(&rig, t, (const rt_road *)road, 4000.0, &e);
    rt_fast_opts o;
    rt_fast_opts_default(&o);
    rt_fast_basis B;
    memset(&B, 0, sizeof B);
    if (!st) st = rt_fast_basis_build(&rig, &o, &B, &e);
    rt_fast_op O;
    memset(&O, 0, sizeof O);
    if (!st) st = rt_fast_op_standing(&O, &B, &rig, &e);
    if (!st) st = rotyre_road_ground_signal(road, 0.0, 1.0 / RATE, z, nz) < 0 ? ROTYRE_E_ARG : ROTYRE_OK;
    /* 0.05 s at the signal's first value before it starts, then its samples */
    rt_fast_model F;
    memset(&F, 0, sizeof F);
    if (!st) st = rt_fast_model_init(&F, &O, &rig.md, (const rt_road *)road, -0.05, 1.0 / RATE, &e);
    double *fz = calloc((size_t)nz, sizeof *fz);
    const double w0 = rt_wall_seconds();
    for (int k = 0; k < 500 && !st; ++k) st = rt_fast_model_step(&F, &e);
    for (int k = 0; k < nz && !st; ++k) {
        if (k > 0) st = rt_fast_model_step(&F, &e);
        fz[k] = F.spindle[2];
    }
    CHECK_MSG(!st, "%s", e.msg);
    if (st) return 1;
    fprintf(stderr, "fast poster: %d vectors, %ld steps, %.2f iterations per step, %ld refreshes, %.2f wall s per "
                    "simulated s\n",
            B.m, F.steps, (double)F.iterations / F.steps, F.refreshes, (rt_wall_seconds() - w0) / (F.t + 0.05));
    rt_welch_opts wo = {4096, 0, 2048, RATE, RT_WINDOW_HAMMING, 0, 0};
    const size_t nf = wo.nwin / 2 + 1;
    double *f = malloc(nf * sizeof *f), *coh = malloc(nf * sizeof *coh), *mag = malloc(nf * sizeof *mag);
    double complex *h1 = malloc(nf * sizeof *h1);
    st = rt_welch_tfestimate(z, fz, (size_t)nz, &wo, f, h1, coh, &e);
    CHECK_MSG(!st, "%s", e.msg);
    for (size_t k = 0; k < nf; ++k) mag[k] = cabs(h1[k]);
    rt_peak ps[32], pf[32];
    const int nps = rt_resonance_peaks(fs_, ms_, (size_t)ns, 2.0, 250.0, 1.0, ps, 32);
    const int npf = rt_resonance_peaks(f, mag, nf, 2.0, 300.0, 0.5, pf, 32);
    int checked = 0;
    for (int i = 0; i < nps && i < 32; ++i) {
        const double c = interp(fs_, cs_, ns, ps[i].f);
        if (!(c > 0.9)) continue;
        int best = -1;
        for (int j = 0; j < npf && j < 32; ++j)
            if (best < 0 || fabs(pf[j].f - ps[i].f) < fabs(pf[best].f - ps[i].f)) best = j;
        const double df = best >= 0 ? pf[best].f / ps[i].f - 1 : NAN;
        const double ddb = best >= 0 ? 20 * log10(pf[best].mag / ps[i].mag) : NAN;
        fprintf(stderr, "  shell %7.2f Hz %10.4g N/m (coherence %.3f, prominence %.1f dB)  fast %7.2f Hz %10.4g N/m: "
                        "%+.2f %%, %+.2f dB\n",
                ps[i].f, ps[i].mag, c, ps[i].prominence_db, best >= 0 ? pf[best].f : NAN, best >= 0 ? pf[best].mag : NAN,
                100 * df, ddb);
        CHECK_MSG(fabs(df) <= 0.03 && fabs(ddb) <= 1.5, "peak at %.2f Hz: %+.2f %%, %+.2f dB", ps[i].f, 100 * df, ddb);
        ++checked;
    }
    CHECK_MSG(checked >= 3, "only %d peaks of the shell's H1 checked", checked);
    free(f), free(coh), free(mag), free(h1), free(fz), free(z);
    rt_fast_model_free(&F);
    rt_fast_op_free(&O);
    rt_fast_basis_free(&B);
    rt_rig_free(&rig);
    rotyre_road_free(road);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
