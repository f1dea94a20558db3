/*
 * The linear model of the rolling tyre (issue 6, docs/theory.md §17.1), coarse test mesh,
 * 4000 N, standing and at 20 m/s:
 *  - sizes, names, a consistent sparse model;
 *  - the finite-difference step check: every matrix (A, B, Bp, C, D, Dp) changes by less than
 *    1e-4 of its norm when all steps are halved;
 *  - invariants of a flat road: moving the road along x, y or turning it about z changes
 *    nothing (B, D columns exactly zero), and at s -> 0 lifting the rim is lowering the road,
 *    G(0)[rim_z] = -G(0)[ground_z] for Fz (to 1e-3, the FD error of A times its conditioning);
 *    the patch points together are the ground (the hats sum to one over the footprint);
 *  - exact vs modal transfer functions (modes 0-350 Hz, dynamic residual K = 8 up to 250 Hz)
 *    within 1 % in 0.5-250 Hz, per input-output pair relative to its largest magnitude there,
 *    for rim_z, ground_z and a patch height into Fx and Fz.
 * Usage: test_linearise TYRE.tir
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "eig_band.h"
#include "linearise.h"
#include "steady_rolling.h"
#include "test_mesh.h"
#include "transfer.h"
#include "tyre_internal.h"

#define LOAD 4000.0

static const char *mat_name[6] = {"A", "B", "Bp", "C", "D", "Dp"};

static void step_check(rt_euler *E, const double *y, const rt_lin_opts *o, const rt_linear *L1)
{
    rt_lin_opts o2 = *o;
    o2.step_scale = 0.5;
    rt_linear L2;
    rt_err e = {{0}};
    CHECK_MSG(rt_linearise(E, y, &o2, &L2, &e) == ROTYRE_OK, "%s", e.msg);
    const rt_csc *m1[6] = {&L1->sys.A, &L1->sys.B, &L1->sys.Bp, &L1->sys.C, &L1->sys.D, &L1->sys.Dp};
    const rt_csc *m2[6] = {&L2.sys.A, &L2.sys.B, &L2.sys.Bp, &L2.sys.C, &L2.sys.D, &L2.sys.Dp};
    fprintf(stderr, "  step check (all steps halved), relative change in norm:");
    for (int k = 0; k < 6; ++k) {
        const double d = rt_csc_relative_difference(m1[k], m2[k]);
        fprintf(stderr, " %s %.2g", mat_name[k], d);
        CHECK_MSG(d < 1e-4, "%s changes by %.3g", mat_name[k], d);
    }
    fprintf(stderr, "\n");
    rt_linear_free(&L2);
}

static int column_is_zero(const rt_csc *m, int c) { return m->p[c + 1] == m->p[c]; }

static int input_index(const rt_linear *L, const char *name)
{
    for (int k = 0; k < L->sys.nu; ++k)
        if (!strcmp(L->input_names[k], name)) return k;
    return -1;
}

/* max over f of |Gm - Ge| / max |Ge| for (input, output) */
static double pair_error(const rt_linear *L, int nf, const double complex *Ge, const double complex *Gm, int in, int out)
{
    const int ny = L->sys.ny, nu = L->sys.nu;
    double gmax = 0, dmax = 0;
    for (int k = 0; k < nf; ++k) {
        const size_t q = (size_t)k * ny * nu + (size_t)in * ny + out;
        gmax = fmax(gmax, cabs(Ge[q]));
        dmax = fmax(dmax, cabs(Gm[q] - Ge[q]));
    }
    return gmax > 0 ? dmax / gmax : 0.0;
}

static void check_case(rotyre_tyre *t, double V)
{
    fprintf(stderr, "%.1f m/s, %.0f N\n", V, LOAD);
    rt_rolling R;
    rt_err e = {{0}};
    int st = rt_rolling_init(&R, t, NULL, &e);
    rt_rolling_opts ro = {V, LOAD, 0, 0};
    if (!st) st = rt_rolling_solve(&R, &ro, &e);
    CHECK_MSG(st == ROTYRE_OK, "steady state: %s", e.msg);
    if (st) return;
    rt_lin_opts o = {.rim = RT_LIN_RIM_FREE, .patch_nx = 5, .patch_ny = 3};
    rt_linear L;
    st = rt_linearise(&R.E, R.y, &o, &L, &e);
    CHECK_MSG(st == ROTYRE_OK, "linearise: %s", e.msg);
    if (st) {
        rt_rolling_free(&R);
        return;
    }
    const rt_lti *s = &L.sys;
    fprintf(stderr, "  %d states, %d inputs, %d outputs; nnz A %lld B %lld Bp %lld C %lld; footprint %.1f x %.1f mm\n",
            s->nx, s->nu, s->ny, (long long)s->A.p[s->nx], (long long)s->B.p[s->nu], (long long)s->Bp.p[s->nu],
            (long long)s->C.p[s->nx], 1e3 * L.footprint_length, 1e3 * L.footprint_width);
    CHECK(s->nu == RT_LIN_PATCH0 + 15 && s->ny == 6);
    CHECK(!strcmp(L.input_names[2], "rim_z") && !strcmp(L.input_names[8], "ground_z") &&
          !strcmp(L.input_names[RT_LIN_PATCH0 + 14], "patch_4_2") && !strcmp(L.output_names[2], "Fz"));
    CHECK(!strcmp(L.state_names[s->nx - 1], "rim_spin"));
    CHECK_NEAR(L.y0[2], LOAD, 1e-3 * LOAD);
    CHECK(s->B.p[3] > s->B.p[2] && s->D.p[3] > s->D.p[2]); /* the rim's z acts */
    step_check(&R.E, R.y, &o, &L);

    /* a flat road: its translations in the plane and its turn about the normal do nothing */
    const int gx = input_index(&L, "ground_x"), gy = input_index(&L, "ground_y"), grz = input_index(&L, "ground_rz");
    CHECK(column_is_zero(&s->B, gx) && column_is_zero(&s->B, gy));
    CHECK(column_is_zero(&s->D, gx) && column_is_zero(&s->D, gy) && column_is_zero(&s->D, grz));
    /* the bristle deflections are states in road axes: turning the road about its normal turns
     * their forces where they are deflected (rolling), not at rest (theory §17.1) */
    if (V == 0) CHECK(column_is_zero(&s->B, grz));
    fprintf(stderr, "  ground_rz acts on %lld rows (bristles in road axes)\n", (long long)(s->B.p[grz + 1] - s->B.p[grz]));

    /* static gain: lifting the rim = lowering the road (s small, not 0: a near-singular A at rest) */
    const int rz = input_index(&L, "rim_z"), gz = input_index(&L, "ground_z");
    const int pc = RT_LIN_PATCH0 + 7; /* the patch's centre point */
    const double f0 = 0.01;
    double complex *G0 = malloc((size_t)s->ny * s->nu * sizeof *G0);
    rt_tf_stats ts;
    CHECK(rt_tf_exact_run(s, 1, &f0, RT_TF_SIDE_AUTO, G0, &ts, &e) == ROTYRE_OK);
    const double kz = -creal(G0[rz * 6 + 2]);
    fprintf(stderr, "  G(0.01 Hz): rim_z -> Fz %.1f N/mm, ground_z -> Fz %.1f N/mm, patch centre -> Fz %.1f N/mm\n",
            -1e-3 * kz, 1e-3 * creal(G0[gz * 6 + 2]), 1e-3 * creal(G0[pc * 6 + 2]));
    CHECK(kz > 1e5 && kz < 5e5);
    /* the same up to the finite-difference error of A (2e-6 of its norm) times the conditioning
     * of the static problem (contact against belt and sidewall stiffness, 1e2-1e3); standing
     * also the bristles, which integrate slip with no restoring term (A singular): the limit
     * s -> 0 keeps what the two paths of the tread tips left in them. Measured 1.8e-4 standing,
     * 9.8e-5 at 20 m/s (coarse), 2e-3 standing on the shipped mesh */
    const double rel = cabs(G0[rz * 6 + 2] + G0[gz * 6 + 2]) / kz;
    fprintf(stderr, "  |G(rim_z) + G(ground_z)| / |G| for Fz: %.2g\n", rel);
    CHECK_MSG(rel < 1e-3, "rim %.6g vs ground %.6g", creal(G0[rz * 6 + 2]), creal(G0[gz * 6 + 2]));
    /* the patch spans the footprint: its points together are the ground (flat over the patch) */
    double complex psum = 0;
    for (int k = RT_LIN_PATCH0; k < s->nu; ++k) psum += G0[k * 6 + 2];
    fprintf(stderr, "  sum of the patch points -> Fz %.1f N/mm (ground_z %.1f)\n", 1e-3 * creal(psum),
            1e-3 * creal(G0[gz * 6 + 2]));
    CHECK(cabs(psum - G0[gz * 6 + 2]) < 0.05 * kz);
    fprintf(stderr, "\n");
    free(G0);

    /* exact vs modal, 0-250 Hz */
    const int n = s->nx, cap = 600;
    rt_sparse As = {n, s->A.p, s->A.i, s->A.x};
    rt_eig_opts eo = {.fmin_hz = 0, .fmax_hz = 350, .max_modes = cap, .max_decay = 0.15 * 2 * M_PI * 350};
    double complex *lam = malloc(cap * sizeof *lam), *Vv = malloc((size_t)cap * n * sizeof *Vv);
    int nm = 0;
    rt_eig_stats es;
    st = rt_eig_band(&As, &eo, &nm, lam, Vv, &es, &e);
    CHECK_MSG(st == ROTYRE_OK, "modes: %s", e.msg);
    /* from 0.5 Hz: standing, A is singular (the bristles' integrators), G(0) not defined */
    const int NF = 126, blk = s->ny * s->nu;
    double f[126];
    for (int k = 0; k < NF; ++k) f[k] = k ? 2.0 * k : 0.5;
    double complex *Ge = malloc((size_t)NF * blk * sizeof *Ge), *Gm = malloc((size_t)NF * blk * sizeof *Gm);
    if (!st) st = rt_tf_exact_run(s, NF, f, RT_TF_SIDE_AUTO, Ge, &ts, &e);
    CHECK_MSG(st == ROTYRE_OK, "exact: %s", e.msg);
    rt_tf_modal m;
    rt_tf_modal_opts mo = {.residual_points = 8, .residual_fmax_hz = 250};
    if (!st) st = rt_tf_modal_build(&m, s, nm, lam, Vv, NULL, &mo, &e);
    CHECK_MSG(st == ROTYRE_OK, "modal: %s", e.msg);
    if (!st) {
        CHECK(rt_tf_modal_eval(&m, NF, f, Gm, &e) == ROTYRE_OK);
        const int ins[3] = {rz, gz, pc}, outs[2] = {0, 2};
        fprintf(stderr, "  %d modes in 0-350 Hz (%d shifts); exact vs modal (K = 8), max over 0-250 Hz:", nm, es.shifts);
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 2; ++b) {
                const double d = pair_error(&L, NF, Ge, Gm, ins[a], outs[b]);
                fprintf(stderr, " %s->%s %.2g", L.input_names[ins[a]], L.output_names[outs[b]], d);
                CHECK_MSG(d < 0.01, "%s -> %s: %.3g", L.input_names[ins[a]], L.output_names[outs[b]], d);
            }
        fprintf(stderr, "\n");
        rt_tf_modal_free(&m);
    }
    free(lam), free(Vv), free(Ge), free(Gm);
    rt_linear_free(&L);
    rt_rolling_free(&R);
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    CHECK(test_set_coarse_mesh(t) == ROTYRE_OK);
    check_case(t, 0.0);
    check_case(t, 20.0);
    rotyre_tyre_free(t);
    CHECK_DONE();
}

