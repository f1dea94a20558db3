/*
 * Rolling resistance of the rubber's Maxwell branches (docs/theory.md §5c, issue 23): the shipped
 * tyre with its Kelvin-Voigt laminate damping and the tread's Hunt-Crossley damping replaced by
 * the rubber's viscoelasticity: two Maxwell branches (10 Hz, g 0.5; 120 Hz, g 0.6) and, with them,
 * the Kelvin-Voigt time 1e-4 s on the rubber part only (its loss above the branches, which damps
 * the grid's kHz modes): a loss factor of 0.20-0.24 over 5-500 Hz. Steady free rolling at 4000 N,
 * 10 and 30 m/s. A loss factor that hardly varies with frequency gives a rolling resistance that
 * hardly varies with speed: issue 23's line RRC(30) / RRC(10) <= 1.4 (Kelvin-Voigt on the whole
 * laminate: 3.2). What is left of the speed dependence is the bristles' viscous damping and the
 * loss factor's own ripple.
 * Usage: test_rubber_rolling TYRE.tir
 */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "steady_rolling.h"
#include "tyre_internal.h"

static double roll(rotyre_tyre *t, double V)
{
    rt_rolling R;
    rt_err e = {{0}};
    int st = rt_rolling_init(&R, t, NULL, &e);
    rt_rolling_opts o = {V, 4000.0, 0, 0};
    if (!st) st = rt_rolling_solve(&R, &o, &e);
    CHECK_MSG(st == ROTYRE_OK, "%g m/s: %s", V, e.msg);
    double rrc = NAN;
    if (!st) {
        fprintf(stderr, "%4.0f m/s: residual %.2g, RRC %.5f, axle %.5f m, %d states\n", V, R.residual,
                R.rolling_resistance, R.axle_height, R.E.n);
        CHECK_MSG(R.residual < 1e-8, "residual %.3g", R.residual);
        CHECK(R.rig.md.mesh.nmw == 2);
        rrc = R.rolling_resistance;
    }
    rt_rolling_free(&R);
    return rrc;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    if (argc < 2) return 1;
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    t->p.membrane_damping_time = t->p.bending_damping_time = 1e-4; /* on the rubber part, with branches */
    t->p.tread_normal_damping = 0.0;
    t->p.rubber_relaxation_time[0] = 1.0 / (2 * M_PI * 10.0), t->p.rubber_relaxation_ratio[0] = 0.5;
    t->p.rubber_relaxation_time[1] = 1.0 / (2 * M_PI * 120.0), t->p.rubber_relaxation_ratio[1] = 0.6;
    CHECK(rt_tyre_rederive(t) == 0);
    const double r10 = roll(t, 10.0), r30 = roll(t, 30.0);
    fprintf(stderr, "RRC(30) / RRC(10) = %.3f\n", r30 / r10);
    CHECK_MSG(r10 > 0 && r30 >= r10 && r30 <= 1.4 * r10, "RRC %.5f at 10 m/s, %.5f at 30 m/s", r10, r30);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
