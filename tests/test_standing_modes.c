/*
 * Validation (label "validation", `make validation`): the default tyre standing at 4000 N on
 * a flat road, axle fixed at the preloaded height, rim rotationally free. At t = 0 the rim
 * gets an angular impulse and the ground body a 4 ms half-sine bump of 1 mm; the free decay
 * is recorded at 10 kHz for 0.4 s. Issue 4 ranges, read from the transient spectra:
 *   fore-aft (in-plane rotation) mode, peak of the rim-spin spectrum: 30-45 Hz;
 *   first vertical mode, peak of the Fz spectrum: 75-95 Hz.
 * With --refine it also runs 1.5x around and 1.5x across and checks that both frequencies
 * change by less than 1 % (the default-mesh criterion); that takes about an hour.
 * Usage: test_standing_modes SOURCE_DIR [--refine]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rotyre/rotyre.h"
#include "spectrum_peak.h"
#include "test_mesh.h"
#include "tyre_internal.h"

#define RATE 10000.0
#define DURATION 0.4
#define NMAX 4200

typedef struct series {
    int n;
    double t[NMAX], fz[NMAX], spin[NMAX], fx[NMAX];
} series;

static int on_sample(void *user, const rotyre_sample *s)
{
    series *q = user;
    if (q->n < NMAX) q->t[q->n] = s->t, q->fz[q->n] = s->F[2], q->spin[q->n] = s->spin, q->fx[q->n] = s->F[0], q->n++;
    return 0;
}

/* fore-aft and vertical frequencies of the current mesh */
static int standing_modes(rotyre_tyre *t, double *f_foreaft, double *f_vertical, const char *label)
{
    rotyre_road *road = rotyre_road_new();
    /* ground bump: half sine, 1 mm, 4 ms wide, starting at t = 1 ms (energy up to ~250 Hz) */
    const int nz = (int)(DURATION * RATE) + 2;
    double *z = calloc((size_t)nz, sizeof *z);
    for (int k = 0; k < nz; ++k) {
        const double tk = k / RATE - 1e-3;
        if (tk > 0 && tk < 4e-3) z[k] = 1e-3 * sin(M_PI * tk / 4e-3);
    }
    int st = rotyre_road_ground_signal(road, 0.0, 1.0 / RATE, z, nz);
    free(z);
    if (st < 0) return st;
    rotyre_roll_opts o = {0};
    o.load = 4000, o.duration = DURATION, o.rate = RATE, o.free_rim = 1, o.rim_impulse = 0.2;
    static series q;
    q.n = 0;
    rotyre_run_stats rs;
    st = rotyre_roll_run(t, road, &o, on_sample, &q, &rs);
    rotyre_road_free(road);
    if (st < 0) {
        fprintf(stderr, "%s: %s\n", label, rotyre_last_error(t));
        return st;
    }
    rt_err e = {{0}};
    double a1, a2;
    /* skip the bump itself (first 6 ms): the spectra are of the free decay */
    const int k0 = (int)(6e-3 * RATE);
    st = rt_spectrum_peak(q.spin + k0, (size_t)(q.n - k0), RATE, 10.0, 70.0, 0.02, f_foreaft, &a1, &e);
    if (!st) st = rt_spectrum_peak(q.fz + k0, (size_t)(q.n - k0), RATE, 50.0, 150.0, 0.02, f_vertical, &a2, &e);
    double fx_peak = 0;
    if (!st) rt_spectrum_peak(q.fx + k0, (size_t)(q.n - k0), RATE, 10.0, 70.0, 0.02, &fx_peak, NULL, &e);
    fprintf(stderr, "%s: nc %d x nl %d: fore-aft %.2f Hz (spin; Fx %.2f Hz), vertical %.2f Hz (Fz), %.0f x real time, %ld steps\n",
            label, t->p.nc, t->d.nl, *f_foreaft, fx_peak, *f_vertical, rs.wall_s / rs.simulated_s, rs.steps);
    if (st) fprintf(stderr, "%s: %s\n", label, e.msg);
    return st;
}

int main(int argc, char **argv)
{
    const char *src = argc > 1 ? argv[1] : "..";
    const int refine = argc > 2 && !strcmp(argv[2], "--refine");
    char tir[4096];
    snprintf(tir, sizeof tir, "%s/data/tyres/205_55R16.tir", src);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK(rotyre_tyre_load(t, tir) >= 0);
    double fa0 = 0, fv0 = 0;
    CHECK(standing_modes(t, &fa0, &fv0, "shipped mesh") == ROTYRE_OK);
    CHECK_MSG(fa0 > 30.0 && fa0 < 45.0, "fore-aft %.2f Hz", fa0);
    CHECK_MSG(fv0 > 75.0 && fv0 < 95.0, "vertical %.2f Hz", fv0);
    if (refine) {
        const int nc = t->p.nc, b = t->p.nl_bead, s = t->p.nl_sidewall, sh = t->p.nl_shoulder, c = t->p.nl_crown;
        double fa1 = 0, fv1 = 0, fa2 = 0, fv2 = 0;
        CHECK(test_set_mesh(t, (3 * nc) / 2, b, s, sh, c) == ROTYRE_OK);
        CHECK(standing_modes(t, &fa1, &fv1, "1.5x around") == ROTYRE_OK);
        CHECK(test_set_mesh(t, nc, (3 * b + 1) / 2, (3 * s + 1) / 2, (3 * sh + 1) / 2, (3 * c + 1) / 2) == ROTYRE_OK);
        CHECK(standing_modes(t, &fa2, &fv2, "1.5x across") == ROTYRE_OK);
        fprintf(stderr, "| mode | shipped [Hz] | 1.5x around [Hz] | 1.5x across [Hz] |\n|---|---|---|---|\n");
        fprintf(stderr, "| fore-aft | %.2f | %.2f (%+.2f %%) | %.2f (%+.2f %%) |\n", fa0, fa1, 100 * (fa1 / fa0 - 1), fa2,
                100 * (fa2 / fa0 - 1));
        fprintf(stderr, "| vertical | %.2f | %.2f (%+.2f %%) | %.2f (%+.2f %%) |\n", fv0, fv1, 100 * (fv1 / fv0 - 1), fv2,
                100 * (fv2 / fv0 - 1));
        CHECK(fabs(fa1 / fa0 - 1) < 0.01 && fabs(fa2 / fa0 - 1) < 0.01);
        CHECK(fabs(fv1 / fv0 - 1) < 0.01 && fabs(fv2 / fv0 - 1) < 0.01);
    }
    rotyre_tyre_free(t);
    CHECK_DONE();
}
