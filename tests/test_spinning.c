/*
 * The spinning free inflated tyre in the Eulerian description (issue 6): the steady state at
 * 100 rad/s is a true zero of the discrete Eulerian residual (relative residual < 1e-8) and
 * the tyre grows under the centrifugal load; the radial modes R2..R4 of its linear model
 * split into forward and backward branches with 2 (n - 1) Omega <= 2 pi (F - B) <= 2 (n + 1)
 * Omega, and (shipped mesh) their geometric mean stays within 2 % of the standing frequency.
 * Usage: test_spinning TYRE.tir [--mesh coarse|shipped]
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "eulerian.h"
#include "rolling_modes.h"
#include "rig.h"
#include "steady.h"
#include "test_mesh.h"
#include "tyre_internal.h"

#define OMEGA 100.0
#define FMIN 20.0
#define FMAX 320.0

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
    double blk[RT_EULER_BLOCKS];
    const double res0 = rt_euler_relative_residual(&E, F, blk);
    fprintf(stderr, "nc %d x nl %d, %d states; inflated state streamed at %g rad/s: relative residual %.3g\n",
            md->mesh.nc, md->mesh.nl, E.n, OMEGA, res0);
    rt_steady_opts o = {1e-10, 30, 1, 0, 0, NULL, NULL};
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

    /* modes: the same Eulerian model standing (Omega0 = 0, the inflated state) and spinning */
    enum { MAXM = 400 };
    static rt_rolling_mode m0[MAXM], m1[MAXM];
    int n0 = 0, n1 = 0;
    rt_eig_stats es;
    double *ys = malloc((size_t)E.n * sizeof *ys);
    memcpy(ys, rig.y, (size_t)E.n * sizeof *ys);
    CHECK_MSG(rt_rolling_modes(&E, ys, FMIN, FMAX, MAXM, m1, &n1, &es, NULL, &e) == ROTYRE_OK, "%s", e.msg);
    fprintf(stderr, "spinning: %d modes in %g-%g Hz (%d shifts, %d factorisations)\n", n1, FMIN, FMAX, es.shifts,
            es.factorisations);
    rt_euler_free(&E);
    rt_rig_free(&rig);
    /* the standing reference: a fresh inflation, Omega0 = 0 */
    CHECK(rt_rig_init(&rig, t, NULL, 1, &e) == ROTYRE_OK);
    CHECK_MSG(rt_rig_inflate(&rig, &e) == ROTYRE_OK, "%s", e.msg);
    rt_euler E0;
    CHECK_MSG(rt_euler_init(&E0, &rig.md, &rig.line, &e) == ROTYRE_OK, "%s", e.msg);
    rt_euler_set_operating(&E0, 0.0, 0.0);
    CHECK_MSG(rt_rolling_modes(&E0, rig.y, FMIN, FMAX, MAXM, m0, &n0, &es, NULL, &e) == ROTYRE_OK, "%s", e.msg);
    fprintf(stderr, "standing: %d modes\n", n0);
    for (int k = 0; k < n1; ++k)
        if (m1[k].structural >= 0.5)
            fprintf(stderr, "  spin %8.2f Hz  zeta %.4f  %-16s (n %d, in-plane %.2f, structural %.2f)\n", m1[k].freq_hz,
                    m1[k].damping_ratio, m1[k].name, m1[k].cls.harmonic, m1[k].cls.symmetric, m1[k].structural);
    for (int k = 0; k < n0; ++k)
        if (m0[k].structural >= 0.5)
            fprintf(stderr, "  rest %8.2f Hz  zeta %.4f  %-16s\n", m0[k].freq_hz, m0[k].damping_ratio, m0[k].name);
    /* R2..R4: forward/backward branches, the split within the kinematic bound, the geometric
     * mean close to the standing frequency */
    for (int nh = 2; nh <= 4; ++nh) {
        double fF = 0, fB = 0, fS = 0;
        char want[16];
        snprintf(want, sizeof want, "R%d", nh);
        for (int k = n1 - 1; k >= 0; --k) {
            if (m1[k].structural < 0.5 || strcmp(m1[k].cls.name, want)) continue;
            if (m1[k].direction > 0) fF = m1[k].freq_hz;
            if (m1[k].direction < 0) fB = m1[k].freq_hz;
        }
        for (int k = n0 - 1; k >= 0; --k)
            if (m0[k].structural >= 0.5 && !strcmp(m0[k].cls.name, want)) fS = m0[k].freq_hz;
        const double split = 2 * M_PI * (fF - fB), gm = sqrt(fF * fB);
        fprintf(stderr, "R%d: standing %.2f Hz, forward %.2f, backward %.2f: 2 pi (F - B) = %.1f rad/s in [%.0f, %.0f]; "
                        "sqrt(F B) / standing - 1 = %+.4f\n",
                nh, fS, fF, fB, split, 2 * (nh - 1) * OMEGA, 2 * (nh + 1) * OMEGA, fS > 0 ? gm / fS - 1 : NAN);
        CHECK_MSG(fF > 0 && fB > 0 && fS > 0, "R%d branches not found", nh);
        CHECK_MSG(split >= 2 * (nh - 1) * OMEGA && split <= 2 * (nh + 1) * OMEGA, "R%d split %.1f rad/s", nh, split);
        /* the geometric mean is a converged-mesh figure: asserted on the shipped mesh only (the
         * coarse 24 x 13 mesh is an interface check, not converged) */
        if (!coarse) CHECK_MSG(fabs(gm / fS - 1) < 0.02, "R%d geometric mean %.2f vs standing %.2f Hz", nh, gm, fS);
    }
    free(ys);
    rt_euler_free(&E0);
    free(F);
    rt_rig_free(&rig);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
