/*
 * Issue 24's rolling-resistance line: the fast tyre built at 20 m/s and 4000 N on the tyre of
 * argument 1, free rim, rolled 0.1 s to settle and 0.15 s recorded on the flat road
 * (rotyre_fast_roll_run, what `rotyre roll --model fast` runs), against the shell's transient on
 * the same run (rotyre_roll_run, the axle at the static preload's height): the rolling
 * resistance coefficients -mean Fx / mean Fz over the second half of the record within 10 %.
 * Also: the fast tyre's own stays within 1 % of its operating point's (the Eulerian steady
 * rolling it was built at, whose RRC the shell's transient settles to: test_rolling_resistance).
 * Measured 2026-12-24: fast 0.007538, shell 0.007613 (-1.0 %).
 * Usage: test_fast_rrc TYRE.tir  (validation: the shell's 0.25 s take 2-5 min)
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fast_handle.h"
#include "wall_clock.h"

#define SPEED 20.0
#define LOAD 4000.0
#define SETTLE 0.1
#define DURATION 0.15
#define RATE 5000.0

typedef struct mean {
    double fx, fz;
    long n;
} mean;

/* the second half of the record */
static int add_sample(void *user, const rotyre_sample *s)
{
    mean *m = user;
    if (s->t >= 0.5 * DURATION - 1e-9) m->fx += s->F[0], m->fz += s->F[2], m->n++;
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_fast_rrc TYRE.tir\n");
        return 2;
    }
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    rotyre_road *road = rotyre_road_new();
    rotyre_roll_opts o;
    memset(&o, 0, sizeof o);
    o.speed = SPEED, o.load = LOAD, o.duration = DURATION, o.rate = RATE, o.free_rim = 1, o.settle = SETTLE;
    /* the fast tyre */
    rotyre_fast *f = rotyre_fast_new();
    rotyre_fast_opts fo;
    rotyre_fast_opts_default(&fo);
    fo.load = LOAD, fo.speed = SPEED;
    int st = rotyre_fast_build(f, t, &fo);
    CHECK_MSG(st == ROTYRE_OK, "%s", rotyre_last_error(f));
    if (st != ROTYRE_OK) return 1;
    const double rrc_op = -f->O.out0[0] / f->O.out0[2];
    mean mf = {0, 0, 0};
    rotyre_run_stats sf;
    st = rotyre_fast_roll_run(f, road, &o, add_sample, &mf, &sf);
    CHECK_MSG(st >= 0 && mf.n > 0, "%s", rotyre_last_error(f));
    const double rrc_fast = -(mf.fx / mf.n) / (mf.fz / mf.n);
    fprintf(stderr, "fast tyre at %.0f m/s: RRC %.6f (Fx %.2f N, Fz %.1f N; its operating point's %.6f), %.2f wall s per "
            "simulated s\n", SPEED, rrc_fast, mf.fx / mf.n, mf.fz / mf.n, rrc_op, sf.wall_s / sf.simulated_s);
    CHECK_MSG(fabs(rrc_fast / rrc_op - 1) < 0.01, "the fast tyre drifts from its operating point: %.6f against %.6f",
              rrc_fast, rrc_op);
    /* the shell */
    mean ms = {0, 0, 0};
    rotyre_run_stats ss;
    const double w0 = rt_wall_seconds();
    st = rotyre_roll_run(t, road, &o, add_sample, &ms, &ss);
    CHECK_MSG(st >= 0 && ms.n > 0, "shell: %s", rotyre_last_error(t));
    const double rrc_shell = -(ms.fx / ms.n) / (ms.fz / ms.n);
    fprintf(stderr, "shell at %.0f m/s: RRC %.6f (Fx %.2f N, Fz %.1f N), %.0f s wall\n", SPEED, rrc_shell, ms.fx / ms.n,
            ms.fz / ms.n, rt_wall_seconds() - w0);
    fprintf(stderr, "fast against shell: %+.1f %%\n", 100 * (rrc_fast / rrc_shell - 1));
    CHECK_MSG(fabs(rrc_fast / rrc_shell - 1) <= 0.10, "RRC fast %.6f, shell %.6f", rrc_fast, rrc_shell);
    rotyre_fast_free(f);
    rotyre_road_free(road);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
