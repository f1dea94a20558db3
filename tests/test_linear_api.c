/*
 * The public linear-model handle (rotyre_linear, issue 6), coarse test tyre at 4000 N, 20 m/s:
 *  - linearise, save to model.mat, load it back: the same sizes, names and transfer function
 *    (bit for bit: the file keeps every entry);
 *  - linear simulation, implicit (generalized-alpha, one LU) against modal (modes to 350 Hz,
 *    damping ratios to 0.5 at the top, first-order residual): 0.2 s of a sum of sines
 *    20-240 Hz on ground_z, 10 kHz; the two agree within 2 % of the peak in Fz and Fx after the
 *    first 20 ms (their start-up differs: the modal residual's D' term sees du/dt at once);
 *  - bad input: a missing file, a wrong input index, a zero time step, with messages.
 * Usage: test_linear_api TYRE.tir OUTDIR
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rotyre/rotyre.h"

int main(int argc, char **argv)
{
    CHECK(argc >= 3);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    rotyre_linear *m = rotyre_linear_new(), *m2 = rotyre_linear_new();
    rotyre_linearise_opts o = {.load = 4000, .speed = 20, .patch_nx = 3, .patch_ny = 3};
    CHECK_MSG(rotyre_linearise(m, t, &o) == ROTYRE_OK, "%s", rotyre_last_error(m));
    char path[1024];
    snprintf(path, sizeof path, "%s/api-model.mat", argv[2]);
    CHECK_MSG(rotyre_linear_save(m, path) == ROTYRE_OK, "%s", rotyre_last_error(m));
    CHECK_MSG(rotyre_linear_load(m2, path) == ROTYRE_OK, "%s", rotyre_last_error(m2));
    rotyre_linear_info a, b;
    CHECK(rotyre_linear_get_info(m, &a) == ROTYRE_OK && rotyre_linear_get_info(m2, &b) == ROTYRE_OK);
    CHECK(a.nx == b.nx && a.nu == b.nu && a.ny == b.ny && a.nnz_A == b.nnz_A && a.nu == 12 + 9);
    CHECK(b.speed == 20 && b.load == 4000 && b.omega0 == a.omega0 && b.patch_nx == 3);
    for (int k = 0; k < a.nu; ++k) CHECK(!strcmp(rotyre_linear_input_name(m, k), rotyre_linear_input_name(m2, k)));
    const double f[3] = {5, 87, 240};
    const size_t blk = (size_t)a.ny * a.nu;
    double *g1 = malloc(3 * blk * sizeof *g1), *g1i = malloc(3 * blk * sizeof *g1i);
    double *g2 = malloc(3 * blk * sizeof *g2), *g2i = malloc(3 * blk * sizeof *g2i);
    CHECK(rotyre_linear_tf(m, NULL, 3, f, g1, g1i, NULL) == ROTYRE_OK);
    CHECK(rotyre_linear_tf(m2, NULL, 3, f, g2, g2i, NULL) == ROTYRE_OK);
    CHECK(!memcmp(g1, g2, 3 * blk * sizeof *g1) && !memcmp(g1i, g2i, 3 * blk * sizeof *g1i));
    fprintf(stderr, "model.mat round trip: %d states, %d inputs; G identical at 5, 87, 240 Hz\n", b.nx, b.nu);

    /* the inner-friction perturbations as states: more states, and rolling (the steady strain
     * rates dominate, theory §17.5) G barely moves: measured 0.02 % in Fz and 0.03 % in Fx at
     * 20 Hz. 1 % bounds that; an option reaching the wrong member (it once set a 1 m input
     * step) is off by orders of magnitude */
    rotyre_linear *mf = rotyre_linear_new();
    rotyre_linearise_opts of = o;
    of.patch_nx = of.patch_ny = 0;
    of.inner_friction = 1;
    CHECK_MSG(rotyre_linearise(mf, t, &of) == ROTYRE_OK, "%s", rotyre_last_error(mf));
    rotyre_linear_info c;
    CHECK(rotyre_linear_get_info(mf, &c) == ROTYRE_OK && c.nx > a.nx && c.nu == 12);
    {
        const double f20 = 20;
        const int gf_in = rotyre_linear_input_index(mf, "ground_z"), gd_in = rotyre_linear_input_index(m, "ground_z");
        double gr[6 * 12], gi[6 * 12], hr[6 * 21], hi[6 * 21];
        CHECK(gf_in >= 0 && gd_in >= 0 && c.ny == 6 && a.ny == 6);
        CHECK(rotyre_linear_tf(mf, NULL, 1, &f20, gr, gi, NULL) == ROTYRE_OK);
        CHECK(rotyre_linear_tf(m, NULL, 1, &f20, hr, hi, NULL) == ROTYRE_OK);
        for (int q = 0; q < 3; q += 2) { /* Fx, Fz (column-major: output q of input j at j ny + q) */
            const double gf = hypot(gr[gf_in * c.ny + q], gi[gf_in * c.ny + q]);
            const double gd = hypot(hr[gd_in * a.ny + q], hi[gd_in * a.ny + q]);
            fprintf(stderr, "inner friction as states (%d states against %d): |G ground_z -> %s| at 20 Hz %.6g N/m "
                            "against %.6g frozen (%.3f %%)\n",
                    c.nx, a.nx, rotyre_linear_output_name(mf, q), gf, gd, 100 * (gf / gd - 1));
            CHECK(fabs(gf / gd - 1) < 0.01);
        }
    }
    rotyre_linear_free(mf);

    /* implicit against modal */
    const long n = 2000;
    const double dt = 1e-4;
    const int gz = rotyre_linear_input_index(m, "ground_z");
    CHECK(gz == 8);
    double *u = malloc(n * sizeof *u), *y1 = malloc(n * a.ny * sizeof *y1), *y2 = malloc(n * a.ny * sizeof *y2);
    for (long k = 0; k < n; ++k) {
        double z = 0;
        for (int q = 1; q <= 12; ++q) z += 1e-5 * sin(2 * M_PI * 20.0 * q * k * dt + q * q);
        u[k] = z;
    }
    rotyre_linsim_opts li = {ROTYRE_TF_EXACT, dt, 0, 0}, lm = {ROTYRE_TF_MODAL, dt, 0, 0};
    rotyre_tf_stats s1, s2;
    CHECK_MSG(rotyre_linear_sim(m2, &li, n, 1, &gz, u, y1, &s1) == ROTYRE_OK, "%s", rotyre_last_error(m2));
    CHECK_MSG(rotyre_linear_sim(m2, &lm, n, 1, &gz, u, y2, &s2) == ROTYRE_OK, "%s", rotyre_last_error(m2));
    const int outs[2] = {2, 0};
    for (int q = 0; q < 2; ++q) {
        const int o2 = outs[q];
        double pk = 0, d = 0;
        for (long k = 200; k < n; ++k) {
            pk = fmax(pk, fabs(y1[k * a.ny + o2]));
            d = fmax(d, fabs(y1[k * a.ny + o2] - y2[k * a.ny + o2]));
        }
        fprintf(stderr, "%s: implicit peak %.4g N, modal (%d modes) differs by %.3g N (%.2f %% of the peak)\n",
                rotyre_linear_output_name(m, o2), pk, s2.modes, d, 100 * d / pk);
        CHECK(pk > 0 && d < 0.02 * pk);
    }

    /* bad input */
    CHECK(rotyre_linear_load(m2, "/nonexistent/model.mat") < 0);
    fprintf(stderr, "missing file: %s\n", rotyre_last_error(m2));
    CHECK(strstr(rotyre_last_error(m2), "/nonexistent/model.mat") != NULL);
    const int bad = 99;
    CHECK(rotyre_linear_sim(m, &li, n, 1, &bad, u, y1, NULL) == ROTYRE_E_ARG);
    fprintf(stderr, "bad input index: %s\n", rotyre_last_error(m));
    rotyre_linsim_opts l0 = {ROTYRE_TF_EXACT, 0, 0, 0};
    CHECK(rotyre_linear_sim(m, &l0, n, 1, &gz, u, y1, NULL) == ROTYRE_E_ARG);
    CHECK(rotyre_linear_tf(m2, NULL, 3, f, g2, g2i, NULL) == ROTYRE_E_STATE); /* the failed load left no model */
    free(g1), free(g1i), free(g2), free(g2i), free(u), free(y1), free(y2);
    rotyre_linear_free(m), rotyre_linear_free(m2);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
