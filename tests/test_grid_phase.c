/*
 * The grid phase (docs/theory.md §18.3), coarse test tyre, 4000 N, 20 m/s:
 *  - GRID_PHASE turns the grid: at phase 1 node i sits where node i+1 sits at phase 0
 *    (to round-off);
 *  - the steady state at phase 0.5 reached from the phase-0 one (rt_rolling_solve_turned:
 *    fields moved to the turned slots, Newton; on this grid by way of phase 0.25, the one
 *    jump stalls) is the direct path's at phase 0.5: fixed points
 *    of one residual to 1e-8 agree as in test_steady_paths (1e-6 relative, 1e-7 m); from
 *    phase 0 it also reaches phase 0.25, where the direct path's speed continuation stalls
 *    on this coarse grid;
 *  - rotyre_linearise with grid_phases 2 is the mean of the phase-0 and phase-0.5 models:
 *    G(ground_z -> Fx, Fz) at 20 and 87 Hz within 1e-5 of |G| (the two steady states agree to
 *    1e-8 in residual; Fx is the sensitive output: the two phases' Fx differ by a factor
 *    of ~3 on this grid), with 2 x the states; with a road patch, every phase reads the
 *    phase-0 patch; standing it stays one model; G of the bank as one system (block-diagonal
 *    A) is the member-by-member mean rotyre_linear_tf gives, to 1e-9 (round-off of two LUs);
 *  - the linear stepper runs the bank (its spin: the mean of the phases' spins): at the
 *    linearisation point it stays there (Fz within 0.5 N, spin within 1e-9 relative).
 *    model.mat keeps it (the same G read back);
 * With --convergence (make validation, the shipped tyre, 30 min): the bank converges in K.
 * At 17.0898 Hz, K = 4 against 8: Fx / ground z within 3 % (measured 1.3 %), Fz within 0.5 %
 * (0.1 %); one phase is off by more than 10 % in Fx (measured 23 %: the scatter the bank removes).
 * Usage: test_grid_phase TYRE.tir OUTDIR [--convergence]
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "linear_handle.h"
#include "mesh.h"
#include "rotyre/rotyre.h"
#include "steady_rolling.h"
#include "transfer.h"
#include "tyre_internal.h"

static void mesh_turns(rotyre_tyre *t)
{
    rt_tyre_params p = t->p;
    rt_mesh m0, m1;
    rt_err e = {{0}};
    p.grid_phase = 0.0;
    CHECK(rt_mesh_build(&p, &t->cs, &m0, &e) == ROTYRE_OK);
    p.grid_phase = 1.0;
    CHECK(rt_mesh_build(&p, &t->cs, &m1, &e) == ROTYRE_OK);
    double d = 0;
    for (int j = -1; j <= m0.nl; ++j)
        for (int i = 0; i < m0.nc; ++i)
            for (int a = 0; a < 3; ++a)
                d = fmax(d, fabs(m1.X[3 * rt_node_id(&m1, i, j) + a] - m0.X[3 * rt_node_id(&m0, i + 1, j) + a]));
    fprintf(stderr, "phase 1 against phase 0 one node on: largest difference %.2g m\n", d);
    CHECK(d < 1e-14);
    rt_mesh_free(&m0), rt_mesh_free(&m1);
}

static void solve_direct(rotyre_tyre *t, double phase, rt_rolling *R)
{
    const rt_rolling_opts o = {20.0, 4000.0, 0, 1e-6};
    rt_err e = {{0}};
    CHECK(rt_rolling_init_at_phase(R, t, phase, &e) == ROTYRE_OK);
    CHECK_MSG(rt_rolling_solve(R, &o, &e) == ROTYRE_OK, "direct at phase %g: %s", phase, e.msg);
}

static int solve_turned(rotyre_tyre *t, double phase, const rt_rolling *R0, rt_rolling *R)
{
    rt_err e = {{0}};
    CHECK(rt_rolling_init_at_phase(R, t, phase, &e) == ROTYRE_OK);
    const int st = rt_rolling_solve_turned(R, t, R0, 3, &e);
    CHECK_MSG(st == ROTYRE_OK, "from phase %g to %g: %s", R0->rig.md.mesh.phase, phase, e.msg);
    return st;
}

static void steady_from_another_phase(rotyre_tyre *t)
{
    rt_rolling A, B, C, D;
    solve_direct(t, 0.0, &A);
    solve_direct(t, 0.5, &B);
    solve_turned(t, 0.5, &A, &C);
    fprintf(stderr, "phase 0:   spin %.9g rad/s, axle %.9f m, Fx %.4f N\n", A.omega0, A.axle_height, A.Fx);
    fprintf(stderr, "phase 0.5: direct spin %.9g, axle %.9f, Fx %.4f, %d Newton; from phase 0 spin %.9g, axle %.9f, "
            "Fx %.4f, %d Newton\n", B.omega0, B.axle_height, B.Fx, B.newton, C.omega0, C.axle_height, C.Fx, C.newton);
    CHECK(B.residual < 1e-8 && C.residual < 1e-8);
    CHECK_NEAR(C.omega0, B.omega0, 1e-6 * B.omega0);
    CHECK_NEAR(C.axle_height, B.axle_height, 1e-7);
    CHECK_NEAR(C.Fz, B.Fz, 1e-5 * B.Fz);
    CHECK_NEAR(C.Fx, B.Fx, 1e-3 * fabs(B.Fx) + 1e-3);
    double dx = 0;
    for (int q = B.rig.md.off_x; q < B.rig.md.off_v; ++q) dx = fmax(dx, fabs(B.y[q] - C.y[q]));
    fprintf(stderr, "largest position difference %.3g m\n", dx);
    CHECK(dx < 1e-7);
    if (solve_turned(t, 0.25, &A, &D) == ROTYRE_OK) {
        fprintf(stderr, "phase 0.25 from phase 0: residual %.2g, Fz %.3f N, Fx %.4f N, %d Newton\n", D.residual, D.Fz,
                D.Fx, D.newton);
        CHECK(D.residual < 1e-8 && fabs(D.Fz - 4000.0) < 0.4);
    }
    rt_rolling_free(&A), rt_rolling_free(&B), rt_rolling_free(&C), rt_rolling_free(&D);
}

/* G(ground_z -> Fx, Fz) at f[0..1] */
static void g_ground(rotyre_linear *m, const double f[2], double complex G[2][2])
{
    rotyre_linear_info in;
    CHECK(rotyre_linear_get_info(m, &in) == ROTYRE_OK);
    const size_t blk = (size_t)in.ny * in.nu;
    double *re = malloc(2 * blk * sizeof *re), *im = malloc(2 * blk * sizeof *im);
    CHECK(re && im);
    CHECK_MSG(rotyre_linear_tf(m, NULL, 2, f, re, im, NULL) == ROTYRE_OK, "%s", rotyre_last_error(m));
    const int j = rotyre_linear_input_index(m, "ground_z"), ox = rotyre_linear_output_index(m, "Fx"),
              oz = rotyre_linear_output_index(m, "Fz");
    for (int k = 0; k < 2; ++k) {
        const size_t b = k * blk + (size_t)j * in.ny;
        G[k][0] = re[b + ox] + I * im[b + ox], G[k][1] = re[b + oz] + I * im[b + oz];
    }
    free(re), free(im);
}

static void bank_is_the_mean(rotyre_tyre *t, const char *outdir)
{
    rotyre_linear *m0 = rotyre_linear_new(), *m5 = rotyre_linear_new(), *mb = rotyre_linear_new();
    rotyre_linearise_opts o = {.load = 4000, .speed = 20, .grid_phases = 1};
    CHECK_MSG(rotyre_linearise(m0, t, &o) == ROTYRE_OK, "%s", rotyre_last_error(m0));
    t->p.grid_phase = 0.5;
    CHECK_MSG(rotyre_linearise(m5, t, &o) == ROTYRE_OK, "%s", rotyre_last_error(m5));
    t->p.grid_phase = 0.0;
    o.grid_phases = 2;
    CHECK_MSG(rotyre_linearise(mb, t, &o) == ROTYRE_OK, "%s", rotyre_last_error(mb));
    rotyre_linear_info a, b;
    CHECK(rotyre_linear_get_info(m0, &a) == ROTYRE_OK && rotyre_linear_get_info(mb, &b) == ROTYRE_OK);
    CHECK(b.nx == 2 * a.nx && b.nu == a.nu && b.grid_phases == 2 && a.grid_phases == 1);
    const double f[2] = {20, 87};
    double complex G0[2][2], G5[2][2], Gb[2][2];
    g_ground(m0, f, G0), g_ground(m5, f, G5), g_ground(mb, f, Gb);
    for (int k = 0; k < 2; ++k)
        for (int q = 0; q < 2; ++q) {
            const double complex mean = 0.5 * (G0[k][q] + G5[k][q]);
            const double rel = cabs(Gb[k][q] - mean) / cabs(mean);
            fprintf(stderr, "%s/ground_z at %g Hz: phase 0 %.1f, phase 0.5 %.1f, bank %.1f N/m (%.2g from the mean)\n",
                    q ? "Fz" : "Fx", f[k], cabs(G0[k][q]), cabs(G5[k][q]), cabs(Gb[k][q]), rel);
            CHECK(rel < 1e-5);
        }
    /* rotyre_linear_tf evaluates a bank member by member; the bank as one system (what the
     * time-domain paths run) has the same G */
    {
        const size_t blk = (size_t)b.ny * b.nu;
        double complex *Gs = malloc(2 * blk * sizeof *Gs);
        rt_tf_stats xs;
        rt_err e = {{0}};
        CHECK(Gs && rt_tf_exact_run(&mb->sys, 2, f, RT_TF_SIDE_AUTO, Gs, &xs, &e) == ROTYRE_OK);
        const int j = rotyre_linear_input_index(mb, "ground_z"), ox = rotyre_linear_output_index(mb, "Fx"),
                  oz = rotyre_linear_output_index(mb, "Fz");
        for (int k = 0; k < 2; ++k) {
            const double complex gx = Gs[k * blk + (size_t)j * b.ny + ox], gz = Gs[k * blk + (size_t)j * b.ny + oz];
            fprintf(stderr, "the bank as one system at %g Hz: Fx %.1f, Fz %.1f N/m\n", f[k], cabs(gx), cabs(gz));
            CHECK(cabs(gx - Gb[k][0]) < 1e-9 * cabs(Gb[k][0]) && cabs(gz - Gb[k][1]) < 1e-9 * cabs(Gb[k][1]));
        }
        free(Gs);
    }
    /* model.mat keeps the bank: read back, the same G */
    {
        char path[1024];
        snprintf(path, sizeof path, "%s/grid-phase-bank.mat", outdir);
        rotyre_linear *ml = rotyre_linear_new();
        CHECK_MSG(rotyre_linear_save(mb, path) == ROTYRE_OK, "%s", rotyre_last_error(mb));
        CHECK_MSG(rotyre_linear_load(ml, path) == ROTYRE_OK, "%s", rotyre_last_error(ml));
        rotyre_linear_info c;
        CHECK(rotyre_linear_get_info(ml, &c) == ROTYRE_OK && c.grid_phases == 2 && c.nx == b.nx);
        double complex Gl[2][2];
        g_ground(ml, f, Gl);
        for (int k = 0; k < 2; ++k)
            for (int q = 0; q < 2; ++q) CHECK(Gl[k][q] == Gb[k][q]);
        rotyre_linear_free(ml);
    }
    /* the stepper on the bank: at the linearisation point it stays there */
    rotyre_linear_stepper *s = rotyre_linear_stepper_new();
    rotyre_wheel_state k = {.c = {0, 0, b.axle_height}, .R = {1, 0, 0, 0, 1, 0, 0, 0, 1}, .v = {20, 0, 0},
                            .spin = b.omega0};
    rotyre_wheel_output out;
    const int st = rotyre_linear_stepper_start(s, mb, NULL, 0.0, &k, NULL, &out);
    CHECK_MSG(st >= 0, "%s", rotyre_last_error(s));
    for (int n = 1; n <= 10; ++n) {
        k.c[0] = 20 * 1e-4 * n;
        CHECK_MSG(rotyre_linear_stepper_advance(s, 1e-4 * n, &k, &out) >= 0, "%s", rotyre_last_error(s));
        CHECK(rotyre_linear_stepper_accept(s) >= 0);
    }
    fprintf(stderr, "stepper on the bank after 1 ms: Fz %.4f N, spin %.9g rad/s (model %.9g)\n", out.F[2], out.spin,
            b.omega0);
    CHECK(fabs(out.F[2] - 4000.0) < 0.5 && fabs(out.spin - b.omega0) < 1e-9 * b.omega0);
    rotyre_linear_stepper_free(s);
    rotyre_linear_free(m0), rotyre_linear_free(m5), rotyre_linear_free(mb);
}

static void patch_and_standing(rotyre_tyre *t)
{
    rotyre_linear *m1 = rotyre_linear_new(), *mb = rotyre_linear_new(), *ms = rotyre_linear_new();
    rotyre_linearise_opts o = {.load = 4000, .speed = 20, .patch_nx = 3, .patch_ny = 3, .grid_phases = 1};
    CHECK_MSG(rotyre_linearise(m1, t, &o) == ROTYRE_OK, "%s", rotyre_last_error(m1));
    o.grid_phases = 3;
    CHECK_MSG(rotyre_linearise(mb, t, &o) == ROTYRE_OK, "%s", rotyre_last_error(mb));
    rotyre_linear_info a, b, c;
    CHECK(rotyre_linear_get_info(m1, &a) == ROTYRE_OK && rotyre_linear_get_info(mb, &b) == ROTYRE_OK);
    CHECK(b.nx == 3 * a.nx && b.nu == a.nu && b.nu == 12 + 9);
    CHECK(b.patch_nx == 3 && b.patch_dx == a.patch_dx && b.patch_dy == a.patch_dy && b.patch_x == a.patch_x);
    o.speed = 0, o.patch_nx = o.patch_ny = 0;
    CHECK_MSG(rotyre_linearise(ms, t, &o) == ROTYRE_OK, "%s", rotyre_last_error(ms));
    CHECK(rotyre_linear_get_info(ms, &c) == ROTYRE_OK && c.grid_phases == 1);
    fprintf(stderr, "patch 3x3: %d states, the bank of 3 %d, patch step %.4f m in both; standing: %d phase\n", a.nx, b.nx,
            b.patch_dx, c.grid_phases);
    rotyre_linear_free(m1), rotyre_linear_free(mb), rotyre_linear_free(ms);
}

/* the shipped tyre's bank at 20 m/s converges in the number of phases (theory §18.3) */
static void converges_in_phases(rotyre_tyre *t)
{
    const double f[2] = {17.0898, 17.0898};
    double complex G[3][2][2];
    const int K[3] = {1, 4, 8};
    for (int q = 0; q < 3; ++q) {
        rotyre_linear *m = rotyre_linear_new();
        rotyre_linearise_opts o = {.load = 4000, .speed = 20, .grid_phases = K[q]};
        CHECK_MSG(rotyre_linearise(m, t, &o) == ROTYRE_OK, "%s", rotyre_last_error(m));
        g_ground(m, f, G[q]);
        fprintf(stderr, "K = %d: Fx / ground z %.1f N/m, Fz / ground z %.1f N/m at %g Hz\n", K[q], cabs(G[q][0][0]),
                cabs(G[q][0][1]), f[0]);
        rotyre_linear_free(m);
    }
    CHECK(cabs(G[1][0][0] - G[2][0][0]) < 0.03 * cabs(G[2][0][0]));
    CHECK(cabs(G[1][0][1] - G[2][0][1]) < 0.005 * cabs(G[2][0][1]));
    CHECK(cabs(G[0][0][0] - G[2][0][0]) > 0.10 * cabs(G[2][0][0]));
}

int main(int argc, char **argv)
{
    CHECK(argc >= 3);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    if (argc >= 4 && !strcmp(argv[3], "--convergence")) {
        converges_in_phases(t);
        rotyre_tyre_free(t);
        CHECK_DONE();
    }
    mesh_turns(t);
    steady_from_another_phase(t);
    bank_is_the_mean(t, argv[2]);
    patch_and_standing(t);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
