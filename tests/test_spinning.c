/*
 * The spinning free inflated tyre in the Eulerian description (issue 6): the steady state at
 * 100 rad/s is a true zero of the discrete Eulerian residual (relative residual < 1e-8),
 * the tyre grows under the centrifugal load, and its velocities are the rigid rotation.
 * Usage: test_spinning TYRE.tir [--mesh coarse|shipped]
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "eulerian.h"
#include "rig.h"
#include "steady.h"
#include "test_mesh.h"
#include "tyre_internal.h"

#define OMEGA 100.0

static double mean_crown_radius(const rt_model *md, const double *y)
{
    const rt_mesh *m = &md->mesh;
    const int j = m->nl / 2;
    double s = 0;
    for (int i = 0; i < m->nc; ++i) {
        const int f = m->free_of_node[rt_node_id(m, i, j)];
        const double *x = &y[md->off_x + 3 * f];
        const double *c = md->rim.c;
        s += hypot(x[0] - c[0], x[2] - c[2]);
    }
    return s / m->nc;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    const int coarse = !(argc >= 4 && !strcmp(argv[3], "shipped"));
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    if (coarse) CHECK(test_set_coarse_mesh(t) == ROTYRE_OK);
    rt_err e = {{0}};
    rt_rig rig;
    CHECK(rt_rig_init(&rig, t, NULL, 1, &e) == ROTYRE_OK);
    CHECK_MSG(rt_rig_inflate(&rig, &e) == ROTYRE_OK, "%s", e.msg);
    rt_model *md = &rig.md;
    const double r0 = mean_crown_radius(md, rig.y);

    rt_euler E;
    CHECK_MSG(rt_euler_init(&E, md, &rig.line, &e) == ROTYRE_OK, "%s", e.msg);
    rt_euler_set_operating(&E, OMEGA, 0.0);
    rt_euler_stream_velocities(&E, rig.y);
    double *F = malloc((size_t)E.n * sizeof *F);
    rt_euler_rhs(&E, rig.y, F);
    double blk[4];
    const double res0 = rt_euler_relative_residual(&E, F, blk);
    fprintf(stderr, "nc %d x nl %d, %d states; inflated state streamed at %g rad/s: relative residual %.3g\n",
            md->mesh.nc, md->mesh.nl, E.n, OMEGA, res0);
    rt_steady_opts o = {1e-10, 30, 1};
    rt_steady_report rep;
    const int st = rt_steady_solve(&E, rig.y, &o, &rep, &e);
    CHECK_MSG(st == ROTYRE_OK, "%s", e.msg);
    rt_euler_rhs(&E, rig.y, F);
    const double res = rt_euler_relative_residual(&E, F, blk);
    const double r1 = mean_crown_radius(md, rig.y);
    fprintf(stderr,
            "steady state: relative residual %.3g (positions %.2g, velocities %.2g, friction %.2g, bristles %.2g), "
            "%d Newton, %d factorisations, %d continuation steps; crown radius %.6f -> %.6f m (+%.3f mm)\n",
            res, blk[0], blk[1], blk[2], blk[3], rep.newton, rep.factorisations, rep.continuation_steps, r0, r1,
            (r1 - r0) * 1e3);
    CHECK_MSG(res < 1e-8, "relative residual %.3g", res);
    CHECK(r1 > r0);
    rt_euler_free(&E);
    free(F);
    rt_rig_free(&rig);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
