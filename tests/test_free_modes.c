/*
 * Free-hanging inflated tyre on a fixed rim (issue 4): the radial belt modes R2-R6 of the
 * default tyre lie within 90-260 Hz and ascend with the order, and the shipped mesh is
 * converged for them (each changes by less than 1 % under 1.5x refinement around and
 * across). Modes from ARPACK shift-invert on the inflated tangent stiffness.
 * Usage: test_free_modes TYRE.tir [--no-refine]
 */
#include <math.h>
#include <string.h>

#include "check.h"
#include "free_modes.h"
#include "rig.h"
#include "test_mesh.h"
#include "tyre_internal.h"

#define MAXM 200

/* lowest frequency of each radial order Rn (n = 0..9), 0 when absent */
static int radial_modes(rotyre_tyre *t, double fr[10], const char *label)
{
    rt_err e = {{0}};
    rt_rig rig;
    int st = rt_rig_init(&rig, t, NULL, 0, &e);
    if (!st) st = rt_rig_inflate(&rig, &e);
    static rt_free_mode modes[MAXM];
    int nm = 0;
    if (!st) st = rt_free_modes(&rig, 300.0, MAXM, modes, NULL, &nm, &e);
    if (st) {
        fprintf(stderr, "%s: %s\n", label, e.msg);
        rt_rig_free(&rig);
        return st;
    }
    memset(fr, 0, 10 * sizeof *fr);
    fprintf(stderr, "%s: nc %d x nl %d, %d modes below 300 Hz\n", label, t->p.nc, t->d.nl, nm);
    for (int k = 0; k < nm; ++k) {
        const rt_mode_class *c = &modes[k].cls;
        fprintf(stderr, "  %7.2f Hz  %-12s n %d  in-plane %.2f  radial %.2f\n", modes[k].freq_hz, c->name, c->harmonic,
                c->symmetric, c->radial);
        if (c->name[0] == 'R' && c->meridional == 1 && c->harmonic < 10 && fr[c->harmonic] == 0)
            fr[c->harmonic] = modes[k].freq_hz;
    }
    rt_rig_free(&rig);
    return ROTYRE_OK;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    const int refine = !(argc >= 3 && !strcmp(argv[2], "--no-refine"));
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) == ROTYRE_OK, "%s", rotyre_last_error(t));
    const int nc = t->p.nc, b = t->p.nl_bead, s = t->p.nl_sidewall, sh = t->p.nl_shoulder, c = t->p.nl_crown;
    double f0[10];
    CHECK(radial_modes(t, f0, "shipped mesh") == ROTYRE_OK);
    for (int n = 2; n <= 6; ++n) {
        CHECK_MSG(f0[n] > 90.0 && f0[n] < 260.0, "R%d at %.1f Hz", n, f0[n]);
        if (n > 2) CHECK_MSG(f0[n] > f0[n - 1], "R%d %.1f Hz below R%d %.1f Hz", n, f0[n], n - 1, f0[n - 1]);
    }
    if (refine) {
        /* 1.5x around, 1.5x across (every zone count), each on its own */
        const int nl_ref[4] = {(3 * b + 1) / 2, (3 * s + 1) / 2, (3 * sh + 1) / 2, (3 * c + 1) / 2};
        double f1[10], f2[10];
        CHECK(test_set_mesh(t, (3 * nc) / 2, b, s, sh, c) == ROTYRE_OK);
        CHECK(radial_modes(t, f1, "1.5x around") == ROTYRE_OK);
        CHECK(test_set_mesh(t, nc, nl_ref[0], nl_ref[1], nl_ref[2], nl_ref[3]) == ROTYRE_OK);
        CHECK(radial_modes(t, f2, "1.5x across") == ROTYRE_OK);
        fprintf(stderr, "| mode | shipped [Hz] | 1.5x around [Hz] | 1.5x across [Hz] |\n|---|---|---|---|\n");
        for (int n = 2; n <= 6; ++n) {
            fprintf(stderr, "| R%d | %.2f | %.2f (%+.2f %%) | %.2f (%+.2f %%) |\n", n, f0[n], f1[n],
                    100 * (f1[n] / f0[n] - 1), f2[n], 100 * (f2[n] / f0[n] - 1));
            CHECK_MSG(fabs(f1[n] / f0[n] - 1) < 0.01, "R%d around: %.2f vs %.2f Hz", n, f1[n], f0[n]);
            CHECK_MSG(fabs(f2[n] / f0[n] - 1) < 0.01, "R%d across: %.2f vs %.2f Hz", n, f2[n], f0[n]);
        }
    }
    rotyre_tyre_free(t);
    CHECK_DONE();
}
