/*
 * The two paths to steady free rolling (issue 6, docs/theory.md §15.6) reach the same state:
 * (a) direct: static preload, continuation in speed, Newton; (b) transient: static preload, a
 * free roll of the Lagrangian tyre (0.3 s at 20 m/s), stopped at a whole number of grid steps
 * of rim angle, mapped into the Eulerian slots, Newton. Coarse mesh, 4000 N, 20 m/s. Both
 * are fixed points of the same residual to 1e-8; they must agree in spin, axle height, loads
 * and every position to what that residual allows (1e-6 relative, 1e-7 m).
 * Usage: test_steady_paths TYRE.tir
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "steady_rolling.h"
#include "test_mesh.h"
#include "tyre_internal.h"

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    CHECK(test_set_coarse_mesh(t) == ROTYRE_OK);
    const rt_rolling_opts o = {20.0, 4000.0, 0, 1e-6};
    rt_rolling A, B;
    rt_err e = {{0}};
    CHECK(rt_rolling_init(&A, t, NULL, &e) == ROTYRE_OK);
    CHECK_MSG(rt_rolling_solve(&A, &o, &e) == ROTYRE_OK, "direct: %s", e.msg);
    CHECK(rt_rolling_init(&B, t, NULL, &e) == ROTYRE_OK);
    double r0 = NAN;
    CHECK_MSG(rt_rolling_solve_transient(&B, &o, 0.3, &r0, &e) == ROTYRE_OK, "transient: %s", e.msg);
    fprintf(stderr, "direct:    residual %.2g, spin %.9g rad/s, axle %.9f m, Fz %.6f N, Fx %.6f N, %d Newton\n", A.residual,
            A.omega0, A.axle_height, A.Fz, A.Fx, A.newton);
    fprintf(stderr, "transient: mapped state's residual %.2g; after Newton %.2g, spin %.9g rad/s, axle %.9f m, Fz %.6f N, "
            "Fx %.6f N, %d Newton\n", r0, B.residual, B.omega0, B.axle_height, B.Fz, B.Fx, B.newton);
    CHECK(A.residual < 1e-8 && B.residual < 1e-8);
    CHECK_NEAR(B.omega0, A.omega0, 1e-6 * A.omega0);
    CHECK_NEAR(B.axle_height, A.axle_height, 1e-7);
    CHECK_NEAR(B.Fz, A.Fz, 1e-5 * A.Fz);
    CHECK_NEAR(B.Fx, A.Fx, 1e-3 * fabs(A.Fx) + 1e-3);
    const rt_model *md = &A.rig.md;
    double dx = 0;
    for (int q = md->off_x; q < md->off_v; ++q) dx = fmax(dx, fabs(A.y[q] - B.y[q]));
    fprintf(stderr, "largest position difference %.3g m\n", dx);
    CHECK(dx < 1e-7);
    rt_rolling_free(&A);
    rt_rolling_free(&B);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
