/*
 * The A-B-D law (docs/theory.md §4.1) on the shipped tyre: the standing loaded steady state
 * (the start of `rotyre modes --load` at 0 m/s, the Eulerian residual polished from the static
 * preload) converges. With the cords' switch blended over 1e-3 of strain, as without the law,
 * Newton stalled at 3.7e-6 (the curvature in the cord strain reaches 1e-2 in the footprint);
 * over RT_CORD_SMOOTHING_ABD = 3e-3 it reaches 1.1e-11. Also: the law makes the tyre softer
 * than mid-plane bending (218 against 247 N/mm statically), so its axle sits lower.
 */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "rotyre/rotyre.h"
#include "tyre_internal.h"

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    if (argc < 2) return 1;
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK(t && rotyre_tyre_load(t, argv[1]) == ROTYRE_OK);
    if (!t) return 1;
    t->p.membrane_bending_coupling = 1;
    CHECK(rt_tyre_rederive(t) == 0);
    rotyre_steady_opts o = {4000.0, 0.0, 0, 0.0};
    rotyre_steady_result r;
    const int st = rotyre_steady_run(t, &o, &r);
    CHECK_MSG(st == ROTYRE_OK, "%s", rotyre_last_error(t));
    printf("A-B-D law, standing at 4000 N: residual %.2g, axle %.5f m, Fz %.2f N, %d Newton iterations\n", r.residual,
           r.axle_height, r.Fz, r.newton);
    CHECK_MSG(r.residual <= 1e-9, "steady residual %.3g", r.residual);
    CHECK_MSG(fabs(r.Fz - 4000.0) < 0.4, "Fz %.3f N", r.Fz);
    /* softer than the shipped mid-plane law: its axle sits at 0.29898 m, this one at 0.29674 m */
    CHECK_MSG(r.axle_height < 0.2980, "axle %.5f m: not below the mid-plane law's 0.29898 m", r.axle_height);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
