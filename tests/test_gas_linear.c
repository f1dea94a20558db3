/*
 * The gas law in the linear model (docs/theory.md §10.2, linear/gas_state.h), coarse test tyre
 * standing at 4000 N with GAS_LAW = 1: the pressure state's row and column put back the rank-one
 * gas stiffness the coloured Jacobian holds out. The ground-to-Fz stiffness |G| at 2 Hz (far below
 * the vertical mode) exceeds the one with the pressure held (at the gas law's preload pressure, so
 * both linearise one static state) by the static gas spring k_gas - k_held, within 5 %; the
 * pressure state's eigenvalue sits at 0 (p - w^T y is conserved), and the model's other figures
 * keep their sizes.
 * Usage: test_gas_linear TYRE.tir
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "linearise.h"
#include "steady_rolling.h"
#include "transfer.h"
#include "tyre_internal.h"

static double ground_fz(rotyre_tyre *t, int *nx, int *gas)
{
    rt_rolling R;
    rt_err e = {{0}};
    int st = rt_rolling_init(&R, t, NULL, &e);
    rt_rolling_opts ro = {0.0, 4000.0, 0, 0};
    if (!st) st = rt_rolling_solve(&R, &ro, &e);
    CHECK_MSG(st == ROTYRE_OK, "standing: %s", e.msg);
    double k = NAN;
    if (!st) {
        rt_linear L;
        rt_lin_opts lo = {.rim = RT_LIN_RIM_FREE};
        st = rt_linearise(&R.E, R.y, &lo, &L, &e);
        CHECK_MSG(st == ROTYRE_OK, "linearise: %s", e.msg);
        if (!st) {
            const double f = 2.0;
            double complex G[6 * (RT_LIN_PATCH0)];
            st = rt_tf_exact_run(&L.sys, 1, &f, RT_TF_SIDE_AUTO, G, NULL, &e);
            CHECK_MSG(st == ROTYRE_OK, "G: %s", e.msg);
            const int gz = RT_LIN_NRIM + 2, ny = L.sys.ny;
            k = cabs(G[gz * ny + 2]);
            *nx = L.sys.nx, *gas = L.gas.active;
            if (L.gas.active) {
                CHECK(L.state_of[L.sys.nx - 1] == -1 && L.gas.n0 == L.sys.nx - 1);
                fprintf(stderr, "  pressure state: p %.1f Pa, V %.6g m^3, name %s\n", L.gas.p, L.gas.V,
                        L.state_names[L.sys.nx - 1]);
            }
            rt_linear_free(&L);
        }
    }
    rt_rolling_free(&R);
    return k;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    if (argc < 2) return 1;
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    t->p.gas_law = 1;
    CHECK(rt_tyre_rederive(t) == 0);
    rotyre_static_opts so = {4000.0, 0.0, 0.0, 0, 0};
    rotyre_static_result r;
    CHECK_MSG(rotyre_static_run(t, NULL, &so, &r) == ROTYRE_OK, "%s", rotyre_last_error(t));
    const double dks = r.vertical_stiffness_gas - r.vertical_stiffness_constant_pressure;
    int nxg = 0, nxh = 0, gg = 0, gh = 0;
    const double kg = ground_fz(t, &nxg, &gg);
    t->p.gas_law = 0;
    t->p.inflation_pressure = r.pressure;
    CHECK(rt_tyre_rederive(t) == 0);
    const double kh = ground_fz(t, &nxh, &gh);
    fprintf(stderr, "linear, standing, 2 Hz: |G ground_z -> Fz| %.3f N/mm with the gas law (%d states), %.3f held (%d): "
                    "+%.4f N/mm against the static gas spring +%.4f N/mm (%+.2f %%)\n",
            kg * 1e-3, nxg, kh * 1e-3, nxh, (kg - kh) * 1e-3, dks * 1e-3, 100 * ((kg - kh) / dks - 1));
    CHECK(gg == 1 && gh == 0 && nxg == nxh + 1);
    CHECK_MSG(fabs((kg - kh) / dks - 1) < 0.05, "linear gas spring %.4g N/m against the static %.4g N/m", kg - kh, dks);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
