/*
 * Validation (label "validation", `make validation`): the default tyre at 4000 N rolls
 * freely (rim rotation a state, no drive torque) at 20 m/s on a flat road with the axle at
 * the preloaded height. After 0.2 s of settling, the rolling-resistance coefficient
 * -Fx / Fz (Fx the longitudinal force on the wheel at the centre) averaged over 0.1 s lies in
 * 0.006-0.015 (issue 4), and it is settled: the means over the two halves of that window
 * (each about 1.5 periods of the fore-aft mode) agree within 10 %.
 */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "rotyre/rotyre.h"

#define NMAX 4000
typedef struct series {
    int n;
    double t[NMAX], fx[NMAX], fz[NMAX], my[NMAX];
} series;

static int on_sample(void *user, const rotyre_sample *s)
{
    series *q = user;
    if (q->n < NMAX) q->t[q->n] = s->t, q->fx[q->n] = s->F[0], q->fz[q->n] = s->F[2], q->my[q->n] = s->M[1], q->n++;
    return 0;
}

static double mean(const series *q, const double *v, double a, double b)
{
    double s = 0;
    int n = 0;
    for (int i = 0; i < q->n; ++i)
        if (q->t[i] >= a && q->t[i] < b) s += v[i], ++n;
    return n ? s / n : NAN;
}

int main(int argc, char **argv)
{
    const char *src = argc > 1 ? argv[1] : "..";
    char tir[4096];
    snprintf(tir, sizeof tir, "%s/data/tyres/205_55R16.tir", src);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK(rotyre_tyre_load(t, tir) >= 0);
    rotyre_roll_opts o = {0};
    o.speed = 20, o.load = 4000, o.duration = 0.1, o.rate = 2000, o.free_rim = 1, o.settle = 0.2;
    static series q;
    rotyre_run_stats st;
    int status = rotyre_roll_run(t, NULL, &o, on_sample, &q, &st);
    CHECK_MSG(status == ROTYRE_OK, "%s", rotyre_last_error(t));
    const double fx = mean(&q, q.fx, 0.0, 0.1), fz = mean(&q, q.fz, 0.0, 0.1), my = mean(&q, q.my, 0.0, 0.1);
    const double c1 = -mean(&q, q.fx, 0.0, 0.05) / mean(&q, q.fz, 0.0, 0.05);
    const double c2 = -mean(&q, q.fx, 0.05, 0.1) / mean(&q, q.fz, 0.05, 0.1);
    const double crr = -fx / fz;
    fprintf(stderr,
            "20 m/s, free rim: Fx %.1f N, Fz %.1f N, My %.2f N m, RRC %.5f (halves %.5f, %.5f); %.0f x real time "
            "(transient), %ld steps\n",
            fx, fz, my, crr, c1, c2, (st.wall_s - st.preload_wall_s) / st.simulated_s, st.steps);
    CHECK_MSG(crr > 0.006 && crr < 0.015, "rolling-resistance coefficient %.5f", crr);
    CHECK_MSG(fabs(c1 - c2) < 0.1 * crr, "not settled: %.5f then %.5f", c1, c2);
    /* free rim, steady: the beads pass (on average) no torque to the rim; compared with the
     * rolling-resistance moment Fx R a driven rim would need */
    CHECK_MSG(fabs(my) < 0.1 * fabs(fx) * 0.3, "My %.2f N m against Fx R = %.2f N m", my, fx * 0.3);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
