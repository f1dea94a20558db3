/*
 * The fast model standing (docs/theory.md §19, issue 24), built on the tyre of argument 1 at
 * its nominal load, against the shell:
 *  (1) static: the vertical stiffness about the build state (+-0.5 mm of axle height) within
 *      3 % of the shell's, the footprint's length and width within 5 % (issue 24's static line);
 *      +-2 mm of axle height printed (the carcass is linear about the build state);
 *  (2) a ground pulse (half sine, 1 mm, 4 ms) on the fast model: its Fz returns to the static
 *      load and rings at the vertical mode: the spectrum's peak in 60-95 Hz within 2 % of the
 *      reduced tangent's vertical frequency;
 *  (3) the shell's transient on the same pulse: the fast model's Fz within 10 % of the shell's
 *      peak-to-peak (rms over the 0.25 s) and its peak frequency within 2 % (measured on the
 *      default tyre: 2.3 % and +1.3 %, the shell in 28 s).
 * Usage: test_fast_standing TYRE.tir
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fast_model.h"
#include "rig.h"
#include "spectrum_peak.h"
#include "transient.h"
#include "tyre_internal.h"
#include "wall_clock.h"

#define PULSE_RATE 10000.0
#define PULSE_T 0.25

/* the ground's pulse: half sine of 1 mm over 4 ms starting at 1 ms, sampled at PULSE_RATE */
static int pulse_ground(rt_ground *g, rt_err *e)
{
    const int n = (int)(PULSE_T * PULSE_RATE) + 2;
    double *z = calloc((size_t)n, sizeof *z);
    if (!z) return ROTYRE_E_NOMEM;
    for (int k = 0; k < n; ++k) {
        const double t = k / PULSE_RATE - 1e-3;
        if (t > 0 && t < 4e-3) z[k] = 1e-3 * sin(M_PI * t / 4e-3);
    }
    const int st = rt_ground_vertical_signal(g, 0.0, 1.0 / PULSE_RATE, z, n, e);
    free(z);
    return st;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_fast_standing TYRE.tir\n");
        return 2;
    }
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    rotyre_road *road = rotyre_road_new();
    rt_err e = {{0}};
    rt_rig rig;
    int st = rt_fast_rig_preload(&rig, t, (const rt_road *)road, t->p.nominal_load, &e);
    CHECK_MSG(!st, "%s", e.msg);
    if (st) return 1;
    rt_model *md = &rig.md;
    const double h0 = rig.axle_height;
    double *y0 = malloc((size_t)md->n * sizeof *y0);
    memcpy(y0, rig.y, (size_t)md->n * sizeof *y0);
    /* (1) the shell's stiffness and footprint about the build state */
    const double dh[5] = {-2e-3, -5e-4, 0.0, 5e-4, 2e-3};
    double Fs[5], Ff[5], len_s = 0, wid_s = 0, len_f = 0, wid_f = 0;
    for (int k = 0; k < 5 && !st; ++k) {
        memcpy(rig.y, y0, (size_t)md->n * sizeof *y0);
        rig.line.c0[2] = h0;
        st = rt_rig_static_at(&rig, h0 + dh[k], &Fs[k], &e);
        if (!st && dh[k] == 0.0) {
            double pitch[2];
            rt_rig_tread_pitch(&rig, pitch);
            tread_footprint_extent(md->mesh.ntread, md->tread, md->mesh.tread, NULL, pitch[0], pitch[1], &len_s, &wid_s);
        }
    }
    CHECK_MSG(!st, "%s", e.msg);
    memcpy(rig.y, y0, (size_t)md->n * sizeof *y0);
    rig.line.c0[2] = h0;
    rt_model_rhs(md, 0.0, rig.y, NULL);
    rt_fast_opts o;
    rt_fast_opts_default(&o);
    rt_fast_basis B;
    if (!st) st = rt_fast_basis_build(&rig, &o, &B, &e);
    CHECK_MSG(!st, "%s", e.msg);
    if (st) return 1;
    fprintf(stderr, "basis: %d vectors (%d static), %d active elements, %d nodes, built in %.1f s; load %.2f N\n", B.m,
            B.nstatic, B.nact, B.nnode, B.build_s, B.load);
    rt_fast_op O;
    st = rt_fast_op_standing(&O, &B, &rig, &e);
    CHECK_MSG(!st, "%s", e.msg);
    if (st) return 1;
    rt_fast_model F;
    st = rt_fast_model_init(&F, &O, md, (const rt_road *)road, 0.0, 1.0 / PULSE_RATE, &e);
    CHECK_MSG(!st, "%s", e.msg);
    for (int k = 0; k < 5 && !st; ++k) {
        st = rt_fast_model_static(&F, dh[k], &e);
        Ff[k] = F.spindle[2];
        if (!st && dh[k] == 0.0) rt_fast_model_footprint(&F, &len_f, &wid_f);
    }
    CHECK_MSG(!st, "%s", e.msg);
    const double ks = (Fs[1] - Fs[3]) / 1e-3, kf = (Ff[1] - Ff[3]) / 1e-3;
    fprintf(stderr, "static: shell %.2f N/mm, fast %.2f N/mm (%+.2f %%); footprint shell %.1f x %.1f mm, fast %.1f x %.1f mm\n",
            ks * 1e-3, kf * 1e-3, 100 * (kf / ks - 1), len_s * 1e3, wid_s * 1e3, len_f * 1e3, wid_f * 1e3);
    for (int k = 0; k < 5; ++k)
        fprintf(stderr, "  axle %+.1f mm: shell %.2f N, fast %.2f N (increment %+.2f %%)\n", dh[k] * 1e3, Fs[k], Ff[k],
                dh[k] == 0 ? 0.0 : 100 * ((Ff[k] - Ff[2]) / (Fs[k] - Fs[2]) - 1));
    CHECK_MSG(fabs(Ff[2] - Fs[2]) < 1e-3 * Fs[2], "the fast model's load at the build state %.3f N, shell %.3f N", Ff[2], Fs[2]);
    CHECK_MSG(fabs(kf / ks - 1) < 0.03, "vertical stiffness %.2f against %.2f N/mm", kf * 1e-3, ks * 1e-3);
    CHECK_MSG(fabs(len_f / len_s - 1) < 0.05 && fabs(wid_f / wid_s - 1) < 0.05, "footprint %.1f x %.1f against %.1f x %.1f mm",
              len_f * 1e3, wid_f * 1e3, len_s * 1e3, wid_s * 1e3);
    /* the reduced tangent's vertical frequency: the eigenvalue of (kr + kc) nearest the spectrum's peak */
    const int m = B.m;
    double *Ks = malloc((size_t)m * m * sizeof *Ks), *w = malloc((size_t)m * sizeof *w);
    for (int i = 0; i < m; ++i)
        for (int k = 0; k < m; ++k) Ks[(size_t)m * i + k] = 0.5 * (B.kr[(size_t)m * i + k] + B.kc[(size_t)m * i + k] + B.kr[(size_t)m * k + i] + B.kc[(size_t)m * k + i]);
    LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'U', m, Ks, m, w);
    fprintf(stderr, "reduced tangent, lowest frequencies [Hz]:");
    for (int i = 0; i < m && i < 10; ++i) fprintf(stderr, " %.2f", sqrt(fmax(w[i], 0.0)) / (2 * M_PI));
    fprintf(stderr, "; highest %.0f Hz\n", sqrt(fmax(w[m - 1], 0.0)) / (2 * M_PI));
    /* (2) the ground pulse on the fast model */
    rt_fast_model_free(&F);
    if (!st) st = pulse_ground(rt_road_ground((rt_road *)road), &e);
    if (!st) st = rt_fast_model_init(&F, &O, md, (const rt_road *)road, 0.0, 1.0 / PULSE_RATE, &e);
    const int nout = (int)(PULSE_T * PULSE_RATE);
    double *fz = calloc((size_t)nout + 1, sizeof *fz);
    const double wall0 = rt_wall_seconds();
    fz[0] = F.spindle[2];
    for (int k = 1; k <= nout && !st; ++k) {
        st = rt_fast_model_step(&F, &e);
        fz[k] = F.spindle[2];
    }
    const double wall = rt_wall_seconds() - wall0;
    CHECK_MSG(!st, "%s", e.msg);
    double fpk = 0.0, apk = 0.0;
    double *dfz = malloc((size_t)nout * sizeof *dfz);
    for (int k = 0; k < nout; ++k) dfz[k] = fz[k + 1] - B.load;
    rt_spectrum_peak(dfz, (size_t)nout, PULSE_RATE, 60.0, 95.0, 0.05, &fpk, &apk, &e);
    double fv = 0.0; /* nearest reduced frequency */
    for (int i = 0; i < m; ++i) {
        const double f = sqrt(fmax(w[i], 0.0)) / (2 * M_PI);
        if (fabs(f - fpk) < fabs(fv - fpk)) fv = f;
    }
    double fz_min = 1e30, fz_max = -1e30;
    for (int k = 0; k <= nout; ++k) fz_min = fmin(fz_min, fz[k]), fz_max = fmax(fz_max, fz[k]);
    fprintf(stderr, "pulse: %ld steps, %ld Newton iterations (%.2f per step), %.2f wall s per simulated s; Fz %.1f-%.1f N, "
                    "end %.2f N; peak %.2f Hz, reduced tangent %.2f Hz\n",
            F.steps, F.iterations, (double)F.iterations / F.steps, wall / PULSE_T, fz_min, fz_max, fz[nout], fpk, fv);
    CHECK_MSG(fabs(fz[nout] - B.load) < 0.01 * (fz_max - fz_min), "Fz at the end %.2f N, static %.2f N", fz[nout], B.load);
    CHECK_MSG(fabs(fpk / fv - 1) < 0.02, "pulse peak %.2f Hz, reduced tangent %.2f Hz", fpk, fv);
    /* (3) the shell on the same pulse */
    if (!st) {
        memcpy(rig.y, y0, (size_t)md->n * sizeof *y0);
        rig.line.c0[2] = h0;
        rt_transient *tr = NULL;
        const double w1 = rt_wall_seconds();
        st = rt_transient_init(&tr, md, 0.0, rig.y, &e);
        double *fs = calloc((size_t)nout + 1, sizeof *fs), sq = 0.0, smin = 1e30, smax = -1e30;
        rt_model_rhs(md, 0.0, rig.y, NULL);
        fs[0] = md->spindle.F[2];
        for (int k = 1; k <= nout && !st; ++k) {
            st = rt_transient_advance(tr, k / PULSE_RATE, &e);
            rt_model_rhs(md, k / PULSE_RATE, rt_transient_state(tr), NULL);
            fs[k] = md->spindle.F[2];
        }
        CHECK_MSG(!st, "%s", e.msg);
        for (int k = 0; k <= nout; ++k) {
            sq += (fz[k] - fs[k]) * (fz[k] - fs[k]);
            smin = fmin(smin, fs[k]), smax = fmax(smax, fs[k]);
        }
        const double rms = sqrt(sq / (nout + 1));
        for (int k = 0; k < nout; ++k) dfz[k] = fs[k + 1] - fs[0];
        double fsh = 0.0, ash = 0.0;
        rt_spectrum_peak(dfz, (size_t)nout, PULSE_RATE, 60.0, 95.0, 0.05, &fsh, &ash, &e);
        fprintf(stderr, "shell: Fz %.1f-%.1f N, peak %.2f Hz (%.1f wall s); fast - shell: rms %.2f N = %.2f %% of the "
                        "shell's peak-to-peak, peak %+.2f %%\n",
                smin, smax, fsh, rt_wall_seconds() - w1, rms, 100 * rms / (smax - smin), 100 * (fpk / fsh - 1));
        CHECK_MSG(rms < 0.10 * (smax - smin), "rms difference %.2f N, shell peak-to-peak %.2f N", rms, smax - smin);
        CHECK_MSG(fabs(fpk / fsh - 1) < 0.02, "peak %.2f Hz against the shell's %.2f Hz", fpk, fsh);
        free(fs);
        rt_transient_free(tr);
    }
    free(fz), free(dfz), free(Ks), free(w), free(y0);
    rt_fast_model_free(&F);
    rt_fast_op_free(&O);
    rt_fast_basis_free(&B);
    rt_rig_free(&rig);
    rotyre_road_free(road);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
