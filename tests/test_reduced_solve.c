/*
 * The reduced linear solver (docs/theory.md §9.2, §9.4) solves IDA's Newton system
 * (cj I - dg/dy) x = b: the coarse tyre loaded to 4000 N on the flat road (contact, inner
 * friction, bristles all active), its velocities and bristle states perturbed so that slip and
 * stick both occur, set up at cj = 1e4 (a 100 us backward-Euler step), and for random b the
 * residual b - (cj x - G x), G x by a central difference of the forces along x, is small
 * against b. What limits it is finite-difference error (the set-up's forward sweep at 1e-7
 * of a typical size per state, the check's central one): measured 2026-12-22, per block
 * positions 4e-14, velocities 6e-6, inner friction 3e-7, bristles up to 1.5e-5 of |b|. 1e-4
 * leaves margin without hiding an elimination error: leaving out the solve's A_v b_x term
 * (theory §9.2) gives 10. The solve runs twice on the same b: a factorisation's solves are
 * repeatable to the bit.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sundials/sundials_context.h>

#include "check.h"
#include "model.h"
#include "reduced.h"
#include "rig.h"
#include "road.h"

static double frand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffff) / 32768.0 - 1.0; /* [-1, 1) */
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    rt_err e = {{0}};
    rt_road *road = rt_road_new(); /* flat */
    CHECK(road != NULL);
    rt_rig rig;
    CHECK(rt_rig_init(&rig, t, road, 1, &e) == ROTYRE_OK);
    CHECK_MSG(rt_rig_inflate(&rig, &e) == ROTYRE_OK, "%s", e.msg);
    CHECK_MSG(rt_rig_static_load(&rig, 4000.0, 0, NULL, NULL, NULL, &e) == ROTYRE_OK, "%s", e.msg);
    rt_model *md = &rig.md;
    const int n = md->n;
    CHECK(md->use_friction && md->off_rim > md->off_zb);
    double *y = malloc((size_t)n * sizeof *y);
    memcpy(y, rig.y, (size_t)n * sizeof *y);
    unsigned seed = 7u;
    for (int k = md->off_v; k < md->off_ef; ++k) y[k] += 0.05 * frand(&seed); /* m/s */
    for (int k = md->off_zb; k < md->off_rim; ++k) y[k] += 2e-5 * frand(&seed); /* m of bristle deflection */

    SUNContext ctx;
    CHECK(SUNContext_Create(NULL, &ctx) == 0);
    SUNLinearSolver S = NULL;
    CHECK_MSG(rt_reduced_solver(&S, md, NULL, ctx, &e) == ROTYRE_OK && S, "%s", e.msg);
    const double cj = 1e4;
    CHECK(rt_reduced_setup_at(S, 0.0, y, cj) == 0);

    double *b = malloc((size_t)n * sizeof *b), *x = malloc((size_t)n * sizeof *x), *x2 = malloc((size_t)n * sizeof *x2);
    double *yp = malloc((size_t)n * sizeof *yp), *ym = malloc((size_t)n * sizeof *ym);
    double *gp = malloc((size_t)n * sizeof *gp), *gm = malloc((size_t)n * sizeof *gm);
    /* block sizes of b: what IDA's Newton residuals look like (m/s, m/s^2, state rates) */
    const double scale[4] = {1e-4, 1.0, 1e-2, 1e-4};
    double worst = 0.0;
    for (int trial = 0; trial < 3; ++trial) {
        for (int k = 0; k < n; ++k) {
            const int blk = k < md->off_v ? 0 : k < md->off_ef ? 1 : k < md->off_zb ? 2 : k < md->off_rim ? 3 : 1;
            b[k] = scale[blk] * frand(&seed);
        }
        CHECK(rt_reduced_solve(S, b, x) == 0);
        CHECK(rt_reduced_solve(S, b, x2) == 0);
        CHECK(memcmp(x, x2, (size_t)n * sizeof *x) == 0);
        /* G x by a central difference along x, the step 1e-8 m on the largest position change */
        double xmax = 0.0;
        for (int k = md->off_x; k < md->off_v; ++k) xmax = fmax(xmax, fabs(x[k]));
        const double eps = 1e-8 / (xmax > 0 ? xmax : 1.0);
        for (int k = 0; k < n; ++k) yp[k] = y[k] + eps * x[k], ym[k] = y[k] - eps * x[k];
        CHECK(rt_model_rhs(md, 0.0, yp, gp) >= 0);
        CHECK(rt_model_rhs(md, 0.0, ym, gm) >= 0);
        double rb[4] = {0}, bb[4] = {0};
        for (int k = 0; k < n; ++k) {
            const int blk = k < md->off_v ? 0 : k < md->off_ef ? 1 : k < md->off_zb ? 2 : k < md->off_rim ? 3 : 1;
            const double r = b[k] - (cj * x[k] - (gp[k] - gm[k]) / (2.0 * eps));
            rb[blk] += r * r, bb[blk] += b[k] * b[k];
        }
        fprintf(stderr, "trial %d: relative residual positions %.2e, velocities %.2e, inner friction %.2e, bristles %.2e\n",
                trial, sqrt(rb[0] / bb[0]), sqrt(rb[1] / bb[1]), sqrt(rb[2] / bb[2]), sqrt(rb[3] / bb[3]));
        for (int q = 0; q < 4; ++q) worst = fmax(worst, sqrt(rb[q] / bb[q]));
    }
    CHECK_MSG(worst < 1e-4, "reduced solve: relative residual %.3g", worst);
    SUNLinSolFree(S);
    SUNContext_Free(&ctx);
    free(y), free(b), free(x), free(x2), free(yp), free(ym), free(gp), free(gm);
    rt_rig_free(&rig);
    rt_road_free(road);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
