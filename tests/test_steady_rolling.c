/*
 * Steady free rolling on a flat road in the Eulerian description (issue 6), coarse test mesh:
 * from the static preload by continuation in speed, Newton on the Eulerian residual with the
 * spin closed by My = 0 and the axle height by Fz = load. Checks: a true fixed point
 * (relative residual < 1e-8), the closures (Fz to 1e-4, My to round-off), the effective
 * rolling radius against the belt-inextensibility rule Re ~ R - deflection/3, a rolling
 * resistance growing with speed; and the linear model's loaded modes at walking speed
 * (fore-aft and vertical found and named).
 * Usage: test_steady_rolling TYRE.tir
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rolling_modes.h"
#include "steady_rolling.h"
#include "test_mesh.h"
#include "tyre_internal.h"

#define LOAD 4000.0

static int roll(rotyre_tyre *t, double V, rt_rolling *R)
{
    rt_err e = {{0}};
    int st = rt_rolling_init(R, t, NULL, &e);
    rt_rolling_opts o = {V, LOAD, 0, 0};
    if (!st) st = rt_rolling_solve(R, &o, &e);
    CHECK_MSG(st == ROTYRE_OK, "%g m/s: %s", V, e.msg);
    if (st) return st;
    const double R0 = R->rig.inflated_radius, defl = R0 - R->axle_height, rule = R0 - defl / 3.0;
    fprintf(stderr,
            "%5.1f m/s: residual %.2g, spin %.5g rad/s, Re %.5f m (R - d/3 = %.5f), axle %.5f m, Fz %.3f N, Fx %.3f N, "
            "My %.2g N m, RRC %.5f; %d Newton, %d factorisations, %d continuation steps\n",
            V, R->residual, R->omega0, R->effective_radius, rule, R->axle_height, R->Fz, R->Fx, R->My,
            R->rolling_resistance, R->newton, R->factorisations, R->continuation);
    CHECK_MSG(R->residual < 1e-8, "residual %.3g", R->residual);
    CHECK_NEAR(R->Fz, LOAD, 1e-4 * LOAD);
    CHECK(fabs(R->My) < 1e-9 * LOAD * R0);
    /* the belt hardly stretches: the rolling radius sits a third of the deflection below R */
    CHECK_NEAR(R->effective_radius, rule, 2e-3);
    CHECK(R->effective_radius > R->axle_height && R->effective_radius < R0);
    CHECK(R->rolling_resistance > 0);
    return ROTYRE_OK;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    CHECK(test_set_coarse_mesh(t) == ROTYRE_OK);

    rt_rolling slow, fast;
    CHECK(roll(t, 0.5, &slow) == ROTYRE_OK);
    /* the viscoelastic losses grow with the strain rates: more resistance at speed */
    if (roll(t, 20.0, &fast) == ROTYRE_OK) CHECK(fast.rolling_resistance > 5 * slow.rolling_resistance);

    /* the linearisation's finite-difference error: the state matrix at 20 m/s with the
     * coloured-difference steps halved changes by less than 1e-4 of its norm */
    if (fast.ready) {
        rt_euler *E = &fast.E;
        const int pin = E->pin_rim;
        E->pin_rim = 0;
        rt_err ej = {{0}};
        CHECK(rt_euler_jacobian(E, fast.y, &ej) == ROTYRE_OK);
        double *A1 = malloc((size_t)E->nnz * sizeof *A1);
        memcpy(A1, E->Ax, (size_t)E->nnz * sizeof *A1);
        for (int c = 0; c < E->J.ncols; ++c) E->J.h[c] *= 0.5;
        CHECK(rt_euler_jacobian(E, fast.y, &ej) == ROTYRE_OK);
        for (int c = 0; c < E->J.ncols; ++c) E->J.h[c] *= 2.0;
        E->pin_rim = pin;
        double dn = 0, an = 0;
        const rt_model *md = E->md;
        for (int c = 0; c < E->n; ++c) {
            if (c >= md->off_ef && c < md->off_mw) continue; /* friction fields: not states of the linear model */
            for (int64_t q = E->Ap[c]; q < E->Ap[c + 1]; ++q) {
                const int64_t r = E->Ai[q];
                if (r >= md->off_ef && r < md->off_mw) continue;
                dn += (E->Ax[q] - A1[q]) * (E->Ax[q] - A1[q]);
                an += A1[q] * A1[q];
            }
        }
        fprintf(stderr, "state matrix, steps halved: |A(h/2) - A(h)|_F / |A(h)|_F = %.3g\n", sqrt(dn / an));
        CHECK_MSG(sqrt(dn / an) < 1e-4, "finite-difference error %.3g", sqrt(dn / an));
        free(A1);
    }

    /* loaded modes at 0.5 m/s: the fore-aft (belt rotation against the free rim) and vertical modes */
    enum { MAXM = 100 };
    static rt_rolling_mode m[MAXM];
    int nm = 0;
    rt_eig_stats es;
    rt_err e = {{0}};
    CHECK_MSG(rt_rolling_modes(&slow.E, slow.y, 5.0, 130.0, MAXM, m, &nm, &es, NULL, &e) == ROTYRE_OK, "%s", e.msg);
    double f_fa = 0, f_v = 0;
    for (int k = 0; k < nm; ++k) {
        fprintf(stderr, "  %8.2f Hz  zeta %.4f  %s\n", m[k].freq_hz, m[k].damping_ratio, m[k].name);
        if (!strcmp(m[k].name, "fore-aft") && !f_fa) f_fa = m[k].freq_hz;
        if (!strcmp(m[k].name, "vertical") && !f_v) f_v = m[k].freq_hz;
    }
    /* the coarse mesh is stiffer than the shipped one (transient spectra: 31.6 and 75.7 Hz) */
    CHECK_MSG(f_fa > 25 && f_fa < 50, "fore-aft %.2f Hz", f_fa);
    CHECK_MSG(f_v > 65 && f_v < 100, "vertical %.2f Hz", f_v);
    rt_rolling_free(&slow);
    rt_rolling_free(&fast);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
