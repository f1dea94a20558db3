/*
 * The fast model rolling (docs/theory.md §19, issue 24) on the tyre of argument 1 at 10 m/s and
 * its nominal load, free rim, against the shell:
 *  (1) on the flat road it stays at the steady free rolling it was built at: after 0.02 s its
 *      Fx and Fz are within 0.1 % of Fz of the operating point's (the steady state is a fixed
 *      point of the reduced equations: what is left is the integrator's and the bristle
 *      transport's start);
 *  (2) the cleat 4 x 200 mm of bench/transient (data/roads/cleat_4x200.rdf, leading edge at
 *      0.5 m, the axle at 0.45 m at t = 0) over 0.1 s at 10 kHz, against the shell's transient
 *      (rotyre_roll_run, 0.05 s settling as in the bench): the rms differences of Fx and Fz each
 *      at most 10 % of the shell's peak-to-peak (issue 24's cleat line).
 * Usage: test_fast_rolling TYRE.tir CLEAT.rdf [--fast-only]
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
#define X0 0.45
#define DURATION 0.1

typedef struct trace {
    int n, cap;
    double *fx, *fz;
} trace;

static int keep_sample(void *user, const rotyre_sample *s)
{
    trace *tr = user;
    if (tr->n < tr->cap) tr->fx[tr->n] = s->F[0], tr->fz[tr->n] = s->F[2], tr->n++;
    return 0;
}

/* rms of a - b over n samples, and the peak-to-peak of b */
static void compare(const double *a, const double *b, int n, double *rms, double *p2p)
{
    double s = 0.0, lo = 1e300, hi = -1e300;
    for (int k = 0; k < n; ++k) s += (a[k] - b[k]) * (a[k] - b[k]), lo = fmin(lo, b[k]), hi = fmax(hi, b[k]);
    *rms = sqrt(s / n), *p2p = hi - lo;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_fast_rolling TYRE.tir CLEAT.rdf\n");
        return 2;
    }
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    const double load = t->p.nominal_load;
    rt_err e = {{0}};
    /* the basis: standing at the load */
    rotyre_road *flat = rotyre_road_new();
    rt_rig rig;
    int st = rt_fast_rig_preload(&rig, t, (const rt_road *)flat, load, &e);
    rt_fast_opts o;
    rt_fast_opts_default(&o);
    o.transport_shapes = 1; /* what the product builds rolling (rotyre_fast_build, [FAST] TRANSPORT_SHAPES -1) */
    rt_fast_basis B;
    memset(&B, 0, sizeof B);
    if (!st) st = rt_fast_basis_build(&rig, &o, &B, &e);
    CHECK_MSG(!st, "%s", e.msg);
    if (st) return 1;
    fprintf(stderr, "basis: %d vectors, %d active elements, %.1f s\n", B.m, B.nact, B.build_s);
    /* the operating point: steady free rolling */
    double w0 = rt_wall_seconds();
    rt_rolling R;
    st = rt_rolling_init(&R, t, NULL, &e);
    rt_rolling_opts ro = {SPEED, load, 0, 0};
    if (!st) st = rt_rolling_solve(&R, &ro, &e);
    CHECK_MSG(!st, "%s", e.msg);
    if (st) return 1;
    fprintf(stderr, "steady rolling: Fx %.2f N, Fz %.2f N, RRC %.5f, axle %.5f m (%.1f s)\n", R.Fx, R.Fz,
            R.rolling_resistance, R.axle_height, rt_wall_seconds() - w0);
    w0 = rt_wall_seconds();
    rt_fast_op O;
    st = rt_fast_op_rolling(&O, &B, &R, &e);
    CHECK_MSG(!st, "%s", e.msg);
    if (st) return 1;
    fprintf(stderr, "operating point: %d states, Fx %.2f Fz %.2f N (%.1f s)\n", O.N, O.out0[0], O.out0[2],
            rt_wall_seconds() - w0);
    rt_model *md = &R.rig.md;
    /* (1) the flat road */
    rt_fast_model F;
    st = rt_fast_model_init(&F, &O, md, (const rt_road *)flat, 0.0, 1.0 / RATE, &e);
    for (int k = 0; k < (int)(0.02 * RATE) && !st; ++k) st = rt_fast_model_step(&F, &e);
    CHECK_MSG(!st, "%s", e.msg);
    fprintf(stderr, "flat road after %.3f s: Fx %.3f N, Fz %.3f N (operating point %.3f, %.3f N); %.2f iterations per step\n",
            F.t, F.spindle[0], F.spindle[2], O.out0[0], O.out0[2], (double)F.iterations / (F.steps ? F.steps : 1));
    CHECK_MSG(fabs(F.spindle[0] - O.out0[0]) < 1e-3 * load && fabs(F.spindle[2] - O.out0[2]) < 1e-3 * load,
              "flat road: Fx %.3f, Fz %.3f against %.3f, %.3f N", F.spindle[0], F.spindle[2], O.out0[0], O.out0[2]);
    rt_fast_model_free(&F);
    /* (2) the cleat: the road moves under the carrier (at x = 0) at -SPEED, so road x = world x +
     * SPEED tau; the shell's axle is at X0 + SPEED t: tau = t + X0 / SPEED */
    rotyre_road *cleat = rotyre_road_new();
    CHECK_MSG(rotyre_road_load(cleat, argv[2]) >= 0, "%s", rotyre_last_error(cleat));
    const int n = (int)(DURATION * RATE + 0.5) + 1;
    double *fx = calloc((size_t)n, sizeof *fx), *fz = calloc((size_t)n, sizeof *fz);
    const double tau0 = X0 / SPEED, pre = 0.02;
    if (!st) st = rt_fast_model_init(&F, &O, md, (const rt_road *)cleat, tau0 - pre, 1.0 / RATE, &e);
    w0 = rt_wall_seconds();
    const int npre = (int)(pre * RATE + 0.5);
    for (int k = 0; k < npre && !st; ++k) st = rt_fast_model_step(&F, &e);
    for (int k = 0; k < n && !st; ++k) {
        if (k > 0) st = rt_fast_model_step(&F, &e);
        fx[k] = F.spindle[0], fz[k] = F.spindle[2];
    }
    const double wall_fast = rt_wall_seconds() - w0;
    CHECK_MSG(!st, "%s", e.msg);
    fprintf(stderr, "fast cleat: %ld steps, %.2f iterations per step, %ld refreshes, %.2f wall s per simulated s\n",
            F.steps, (double)F.iterations / F.steps, F.refreshes, wall_fast / (F.t - (tau0 - pre)));
    if (argc > 3 && !strcmp(argv[3], "--fast-only")) { /* development: the fast model alone */
        for (int k = 0; k < n; k += 50) fprintf(stderr, "  t %.4f  Fx fast %8.1f   Fz fast %8.1f\n", k / RATE, fx[k], fz[k]);
        return check_failures ? 1 : 0;
    }
    /* the shell */
    trace sh = {0, n, calloc((size_t)n, sizeof(double)), calloc((size_t)n, sizeof(double))};
    rotyre_roll_opts so = {0};
    so.speed = SPEED, so.load = load, so.x0 = X0, so.duration = DURATION, so.rate = RATE, so.free_rim = 1, so.settle = 0.05;
    rotyre_run_stats ss;
    w0 = rt_wall_seconds();
    const int sst = rotyre_roll_run(t, cleat, &so, keep_sample, &sh, &ss);
    CHECK_MSG(sst >= 0 && sh.n == n, "shell: %s (%d samples of %d)", rotyre_last_error(t), sh.n, n);
    fprintf(stderr, "shell cleat: %.1f wall s\n", rt_wall_seconds() - w0);
    if (sh.n == n) {
        double rx, px, rz, pz;
        compare(fx, sh.fx, n, &rx, &px);
        compare(fz, sh.fz, n, &rz, &pz);
        for (int k = 0; k < n; k += 50)
            fprintf(stderr, "  t %.4f  Fx fast %8.1f shell %8.1f   Fz fast %8.1f shell %8.1f\n", k / RATE, fx[k], sh.fx[k],
                    fz[k], sh.fz[k]);
        fprintf(stderr, "cleat: Fx rms difference %.1f N = %.1f %% of the shell's peak-to-peak %.1f N; Fz %.1f N = %.1f %% of %.1f N\n",
                rx, 100 * rx / px, px, rz, 100 * rz / pz, pz);
        CHECK_MSG(rx <= 0.10 * px, "Fx: rms %.1f N, peak-to-peak %.1f N", rx, px);
        CHECK_MSG(rz <= 0.10 * pz, "Fz: rms %.1f N, peak-to-peak %.1f N", rz, pz);
    }
    free(sh.fx), free(sh.fz), free(fx), free(fz);
    rt_fast_model_free(&F);
    rt_fast_op_free(&O);
    rt_rolling_free(&R);
    rt_fast_basis_free(&B);
    rt_rig_free(&rig);
    rotyre_road_free(cleat);
    rotyre_road_free(flat);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
