/*
 * Loaded standing modes with the rubber's Maxwell branches (docs/theory.md §5c), coarse test tyre
 * at 4000 N, 60-150 Hz: the branches add 6 internal strains per node, and their thousands of
 * relaxation modes (near -1/tau_k) must not take the structural modes' place in the list. With
 * the recommended set the same modes are found and named as without branches (the same names as
 * often), each higher but by less than 10 % (the branches stiffen the rubber part dynamically, up
 * to 1.6 x at 80-150 Hz; measured up to +7.8 %, the fore-aft mode whose sidewall shear is rubber).
 * Usage: test_rubber_modes TYRE.tir
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "rolling_modes.h"
#include "steady_rolling.h"
#include "tyre_internal.h"

enum { MAXM = 60 };

static int standing_modes(rotyre_tyre *t, rt_rolling_mode *m)
{
    rt_rolling R;
    rt_err e = {{0}};
    int st = rt_rolling_init(&R, t, NULL, &e);
    rt_rolling_opts o = {0.0, 4000.0, 0, 0};
    if (!st) st = rt_rolling_solve(&R, &o, &e);
    CHECK_MSG(st == ROTYRE_OK, "standing: %s", e.msg);
    int nm = 0;
    if (!st) {
        st = rt_rolling_modes(&R.E, R.y, 60.0, 150.0, MAXM, m, &nm, NULL, NULL, &e);
        CHECK_MSG(st == ROTYRE_OK, "modes: %s", e.msg);
    }
    rt_rolling_free(&R);
    int n = 0; /* the listed ones, as rotyre modes lists them */
    for (int k = 0; k < nm; ++k)
        if (m[k].structural >= 0.5 && m[k].resolved) m[n++] = m[k];
    return n;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    if (argc < 2) return 1;
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    static rt_rolling_mode a[MAXM], b[MAXM];
    const int na = standing_modes(t, a);
    t->p.rubber_relaxation_time[0] = 1.0 / (2 * M_PI * 10.0), t->p.rubber_relaxation_ratio[0] = 0.5;
    t->p.rubber_relaxation_time[1] = 1.0 / (2 * M_PI * 120.0), t->p.rubber_relaxation_ratio[1] = 0.6;
    t->p.membrane_damping_time = t->p.bending_damping_time = 1e-4;
    CHECK(rt_tyre_rederive(t) == 0);
    const int nb = standing_modes(t, b);
    fprintf(stderr, "60-150 Hz: %d modes without branches, %d with\n", na, nb);
    CHECK_MSG(na == nb && na >= 6, "%d modes against %d", nb, na);
    /* the same names the same number of times; the k-th of a name against the k-th (modes of
     * near frequencies may swap their order: the fore-aft mode at 78 Hz, whose sidewall shear is
     * rubber, rises above the lateral one) */
    int used[MAXM] = {0};
    for (int k = 0; k < na; ++k) {
        int q = -1;
        for (int j = 0; j < nb && q < 0; ++j)
            if (!used[j] && !strcmp(a[k].name, b[j].name)) q = j;
        CHECK_MSG(q >= 0, "%s at %.2f Hz has no counterpart with branches", a[k].name, a[k].freq_hz);
        if (q < 0) continue;
        used[q] = 1;
        fprintf(stderr, "  %-12s %8.2f Hz zeta %.4f | with branches %8.2f Hz zeta %.4f (%+.1f %%)\n", a[k].name,
                a[k].freq_hz, a[k].damping_ratio, b[q].freq_hz, b[q].damping_ratio, 100 * (b[q].freq_hz / a[k].freq_hz - 1));
        /* the rubber part's storage modulus is up to 1.6 x its relaxed one at 80-150 Hz; a mode all
         * in rubber would rise by up to 26 %, these share it with cords and pressure */
        CHECK_MSG(b[q].freq_hz > a[k].freq_hz && b[q].freq_hz < 1.1 * a[k].freq_hz, "%s: %.2f Hz against %.2f",
                  a[k].name, b[q].freq_hz, a[k].freq_hz);
    }
    rotyre_tyre_free(t);
    CHECK_DONE();
}
