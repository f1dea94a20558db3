/*
 * The integrator's error weights do not depend on where along the road the tyre is or how far
 * its rim has turned (docs/theory.md §9.1): the inflated coarse tyre with a free rim, its state
 * moved by 1000 m forward and 50 m sideways and its rim turned by 100 rad, has the same weights
 * to round-off. With IDA's own weights 1/(rtol |y| + atol) the positions' would be 4 orders of
 * magnitude looser there (rtol * 1000 m = 0.1 m) and the rim angle's 3 orders. Heights and
 * velocities keep the road frame's |y| (the footprint's penetrations and slip velocities need
 * it), so a common velocity does change theirs: checked too. Also checked: the weights are
 * positive and, for the fore-aft positions, what rtol times the distance from the node mean plus
 * atol gives.
 */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "model.h"
#include "transient.h"
#include "tyre_internal.h"

int main(void)
{
    rotyre_tyre *t = rotyre_tyre_new();
    if (rotyre_tyre_load(t, "../data/tyres/test_coarse.tir") < 0) return 1;
    const rt_tyre_params p = t->p;
    rt_err e = {{0}};
    rt_model md;
    CHECK(rt_model_init(&md, &t->p, &t->cs, &e) == 0);
    md.use_contact = 0, md.spin = RT_SPIN_FREE;
    rt_model_layout(&md, &e);
    rt_carrier_line line = {{0, 0, 0.3}, {0, 0, 0}, 0, 0, 0, 0};
    md.carrier = rt_carrier_line_eval, md.carrier_user = &line;
    const int n = md.n, nf = md.mesh.nfree;
    double *y = calloc((size_t)n, sizeof *y), *ym = calloc((size_t)n, sizeof *ym);
    double *w = calloc((size_t)n, sizeof *w), *wm = calloc((size_t)n, sizeof *wm);
    rt_model_initial_state(&md, 0, y);
    for (int f = 0; f < nf; ++f) y[md.off_v + 3 * f] = 0.01 * y[md.off_x + 3 * f + 2]; /* some velocity field */
    rt_transient *tr = NULL;
    CHECK_MSG(rt_transient_init(&tr, &md, 0, y, &e) == 0, "%s", e.msg);
    if (!tr) return 1;
    rt_transient_error_weights(tr, y, w);
    for (int k = 0; k < n; ++k) ym[k] = y[k];
    for (int f = 0; f < nf; ++f) ym[md.off_x + 3 * f] += 1000.0, ym[md.off_x + 3 * f + 1] += 50.0;
    ym[md.off_rim] += 100.0;
    rt_transient_error_weights(tr, ym, wm);
    double worst = 0.0;
    int positive = 1;
    for (int k = 0; k < n; ++k) worst = fmax(worst, fabs(wm[k] / w[k] - 1.0)), positive &= w[k] > 0 && wm[k] > 0;
    CHECK(positive);
    CHECK_MSG(worst < 1e-9, "weights change by %.3g under a horizontal translation and a rim turn", worst);
    /* a common velocity of 20 m/s: the velocities' weights follow |v| in the road frame */
    for (int f = 0; f < nf; ++f) ym[md.off_v + 3 * f] += 20.0;
    rt_transient_error_weights(tr, ym, wm);
    const int iv = md.off_v;
    CHECK_NEAR(1.0 / wm[iv], p.rtol * fabs(ym[iv]) + p.atol_velocity, 1e-15);
    /* the fore-aft positions' weights from the distance to the node mean */
    double mx = 0.0;
    for (int f = 0; f < nf; ++f) mx += y[md.off_x + 3 * f] / nf;
    double dev = 0.0;
    for (int f = 0; f < nf; ++f) {
        const double want = 1.0 / (p.rtol * fabs(y[md.off_x + 3 * f] - mx) + p.atol_position);
        dev = fmax(dev, fabs(w[md.off_x + 3 * f] / want - 1.0));
    }
    CHECK_MSG(dev < 1e-12, "position weights off by %.3g", dev);
    rt_transient_free(tr);
    rt_model_free(&md);
    free(y), free(ym), free(w), free(wm);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
