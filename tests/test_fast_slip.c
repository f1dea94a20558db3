/*
 * The fast model with the carrier turned away from its operating point (docs/theory.md §19,
 * issue 24's camber and toe line): built at the steady free rolling at 10 m/s and the nominal
 * load, straight, with the transport shapes (theory §19.3), then run with the carrier
 * cambered by 2 deg, and apart yawed by 1 deg (toe: the road still moving along x, a slip
 * angle), at the operating point's axle height. Fy and Mz within 10 % of the shell's:
 *  - camber: the shell's steady free rolling at 2 deg (the Eulerian fixed point, Fz = load;
 *    the axle 0.1 mm lower). The fast model's mean over 0.7-0.8 s: camber settles slowly (its
 *    Fy is 45 N after 0.25 s and 61.4 N after 0.7 s). The shell's transient from its static
 *    preload showed 76.2 N after 0.25 s, still on its way to that fixed point;
 *  - toe: the Eulerian steady state has no slip angle (the road moves along the heading), so
 *    the shell's transient (rotyre_roll_run, same axle height, free rim, 0.05 s settling),
 *    both averaged over 0.20-0.25 s.
 * Measured 2026-12-24: camber Fy +0.5 %, Mz +4.2 %; toe Fy +2.6 %, Mz -1.7 %.
 * Usage: test_fast_slip TYRE.tir [--fast-only]
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fast_model.h"
#include "rig.h"
#include "steady_rolling.h"
#include "tyre_internal.h"
#include "wall_clock.h"

#define RATE 10000.0
#define SPEED 10.0
#define DURATION 0.25
#define AVERAGE 0.05
#define CAMBER_DURATION 0.8
#define CAMBER_AVERAGE 0.1

typedef struct mean_acc {
    double t0, fy, mz;
    int n;
} mean_acc;

static int keep_mean(void *user, const rotyre_sample *s)
{
    mean_acc *a = user;
    if (s->t >= a->t0) a->fy += s->F[1], a->mz += s->M[2], a->n++;
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_fast_slip TYRE.tir\n");
        return 2;
    }
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    const double load = t->p.nominal_load;
    rt_err e = {{0}};
    rotyre_road *flat = rotyre_road_new();
    rt_rig rig;
    int st = rt_fast_rig_preload(&rig, t, (const rt_road *)flat, load, &e);
    rt_fast_opts o;
    rt_fast_opts_default(&o);
    o.transport_shapes = 1; /* the transport's closure: toe's Mz needs it (theory §19.3) */
    rt_fast_basis B;
    memset(&B, 0, sizeof B);
    if (!st) st = rt_fast_basis_build(&rig, &o, &B, &e);
    rt_rolling R;
    memset(&R, 0, sizeof R);
    if (!st) st = rt_rolling_init(&R, t, NULL, &e);
    rt_rolling_opts ro = {SPEED, load, 0, 0};
    if (!st) st = rt_rolling_solve(&R, &ro, &e);
    rt_fast_op O;
    memset(&O, 0, sizeof O);
    if (!st) st = rt_fast_op_rolling(&O, &B, &R, &e);
    CHECK_MSG(!st, "%s", e.msg);
    if (st) return 1;
    const double h = R.axle_height;
    for (int c = 0; c < 2; ++c) {
        const double camber = c == 0 ? 2.0 * M_PI / 180 : 0.0, toe = c == 1 ? 1.0 * M_PI / 180 : 0.0;
        const double T = c == 0 ? CAMBER_DURATION : DURATION;
        /* the carrier's rotation Rz(toe) Rx(camber) (rt_carrier_line), column-major */
        const double cc = cos(camber), sc = sin(camber), ct = cos(toe), stt = sin(toe);
        const double Q[9] = {ct, stt, 0, -stt * cc, ct * cc, sc, stt * sc, -ct * sc, cc};
        rt_fast_model F;
        st = rt_fast_model_init(&F, &O, &R.rig.md, (const rt_road *)flat, 0.0, 1.0 / RATE, &e);
        rt_fast_model_set_carrier(&F, Q, NULL, NULL, NULL);
        double fy = 0, mz = 0, fz = 0;
        int n = 0;
        const double w0 = rt_wall_seconds();
        const double avg = c == 0 ? CAMBER_AVERAGE : AVERAGE;
        for (int k = 1; k <= (int)(T * RATE) && !st; ++k) {
            st = rt_fast_model_step(&F, &e);
            if (k * (1.0 / RATE) >= T - avg) fy += F.spindle[1], mz += F.spindle[5], fz += F.spindle[2], ++n;
        }
        CHECK_MSG(!st, "%s", e.msg);
        fy /= n, mz /= n, fz /= n;
        fprintf(stderr, "%s: fast Fy %.1f N, Mz %.2f N m, Fz %.1f N (%.2f iterations per step, %.2f wall s per simulated s)\n",
                c ? "toe 1 deg" : "camber 2 deg", fy, mz, fz, (double)F.iterations / F.steps, (rt_wall_seconds() - w0) / T);
        rt_fast_model_free(&F);
        if (argc > 2 && !strcmp(argv[2], "--fast-only")) continue; /* development */
        /* the shell: camber, its steady free rolling there */
        if (c == 0) {
            rt_rolling Rc;
            const double w1 = rt_wall_seconds();
            st = rt_rolling_init(&Rc, t, NULL, &e);
            Rc.rig.line.camber = camber;
            if (!st) st = rt_rolling_solve(&Rc, &ro, &e);
            CHECK_MSG(!st, "%s", e.msg);
            if (!st) {
                const double sfy = Rc.rig.md.spindle.F[1], smz = Rc.rig.md.spindle.M[2];
                fprintf(stderr, "camber 2 deg: shell steady Fy %.1f N, Mz %.2f N m, axle %.5f m (%.0f wall s); fast - shell: "
                                "Fy %+.1f %%, Mz %+.1f %%\n",
                        sfy, smz, Rc.axle_height, rt_wall_seconds() - w1, 100 * (fy / sfy - 1), 100 * (mz / smz - 1));
                CHECK_MSG(fabs(fy / sfy - 1) <= 0.10, "camber Fy %.1f against %.1f N", fy, sfy);
                CHECK_MSG(fabs(mz / smz - 1) <= 0.10, "camber Mz %.2f against %.2f N m", mz, smz);
            }
            rt_rolling_free(&Rc);
            st = ROTYRE_OK;
            continue;
        }
        /* toe: the shell's transient */
        rotyre_roll_opts so = {0};
        so.speed = SPEED, so.axle_height = h, so.camber = camber, so.toe = toe, so.duration = DURATION, so.rate = 1000;
        so.free_rim = 1, so.settle = 0.05;
        mean_acc acc = {DURATION - AVERAGE, 0, 0, 0};
        const double w1 = rt_wall_seconds();
        const int sst = rotyre_roll_run(t, flat, &so, keep_mean, &acc, NULL);
        CHECK_MSG(sst >= 0 && acc.n > 0, "shell: %s", rotyre_last_error(t));
        if (acc.n == 0) continue;
        acc.fy /= acc.n, acc.mz /= acc.n;
        fprintf(stderr, "%s: shell Fy %.1f N, Mz %.2f N m (%.0f wall s); fast - shell: Fy %+.1f %%, Mz %+.1f %%\n",
                c ? "toe 1 deg" : "camber 2 deg", acc.fy, acc.mz, rt_wall_seconds() - w1, 100 * (fy / acc.fy - 1),
                100 * (mz / acc.mz - 1));
        CHECK_MSG(fabs(fy / acc.fy - 1) <= 0.10, "Fy %.1f against %.1f N", fy, acc.fy);
        CHECK_MSG(fabs(mz / acc.mz - 1) <= 0.10, "Mz %.2f against %.2f N m", mz, acc.mz);
    }
    rt_fast_op_free(&O);
    rt_rolling_free(&R);
    rt_fast_basis_free(&B);
    rt_rig_free(&rig);
    rotyre_road_free(flat);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
