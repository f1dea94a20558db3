/*
 * The NVH route's numbers do not move when its linear algebra does (issue 22): on the coarse
 * mesh at 20 m/s and 4000 N, the steady state, the modes of A in 0-350 Hz and G(s) at seven
 * frequencies for every input and output agree with a reference computed before the
 * velocities were eliminated and before the axle height was bordered (commit 0e2779d: full
 * LUs, the secant on Fz run to 1e-10; tests/data/linear_coarse_ref.txt): the steady state
 * within 1e-6 of its largest entry (measured 1e-13), each eigenvalue within 1e-6 of its
 * modulus (4e-8), G within 5e-6 of each output's peak (7e-7; the bound is the linearisation's
 * round-off, below). Also: the left eigenvectors of A^T (rt_eig_left_vectors) at the band
 * search's kept shifts (transposed solves of its factorisations) and from a band search of
 * their own, each against inverse iteration (one LU per mode), biorthonormalised, and the
 * modal G built with each (round-off).
 * Usage: test_linear_reference TYRE.tir REF.txt       compare
 *        test_linear_reference TYRE.tir REF.txt --write   write the reference (run once, old code)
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

#define NF 7
static const double freqs[NF] = {5, 20, 50, 80, 120, 200, 300};
#define CAP 400

typedef struct figures {
    double spin, axle, F[4]; /* Fx, Fy, Fz, My */
    int n, nm, nu, ny;
    double *y;
    double complex *lam, *G;
} figures;

static int compute(rotyre_tyre *t, figures *f)
{
    rt_err e = {{0}};
    rt_rolling R;
    int st = rt_rolling_init(&R, t, NULL, &e);
    rt_rolling_opts o = {20.0, 4000.0, 0, 1e-10};
    if (!st) st = rt_rolling_solve(&R, &o, &e);
    CHECK_MSG(!st, "steady rolling: %s", e.msg);
    if (st) return st;
    f->spin = R.omega0, f->axle = R.axle_height;
    f->F[0] = R.Fx, f->F[1] = R.Fy, f->F[2] = R.Fz, f->F[3] = R.My;
    f->n = R.E.n;
    f->y = malloc((size_t)f->n * sizeof *f->y);
    memcpy(f->y, R.y, (size_t)f->n * sizeof *f->y);
    rt_lin_opts lo = {.rim = RT_LIN_RIM_FREE, .patch_nx = 3, .patch_ny = 3};
    rt_linear L;
    st = rt_linearise(&R.E, R.y, &lo, &L, &e);
    CHECK_MSG(!st, "linearise: %s", e.msg);
    if (st) return st;
    const rt_lti *s = &L.sys;
    rt_sparse A = {s->nx, s->A.p, s->A.i, s->A.x};
    rt_eig_opts eo = {.fmin_hz = 0, .fmax_hz = 350, .max_modes = CAP};
    f->lam = malloc(CAP * sizeof *f->lam);
    double complex *V = malloc((size_t)CAP * s->nx * sizeof *V);
    rt_eig_stats es;
    rt_eig_kept *kept = NULL;
    st = rt_eig_band_kept(&A, &eo, &f->nm, f->lam, V, &es, &kept, &e);
    CHECK_MSG(!st, "modes: %s", e.msg);
    /* the left eigenvectors two ways: the band search on A^T, and inverse iteration (one LU
     * per mode); the modal G of the one within round-off of the other's */
    for (int way = 0; !st && way < 2; ++way) {
        const int n = s->nx;
        const char *how = way ? "a band search of A^T" : "A^T at the kept shifts";
        double complex *W1 = malloc((size_t)f->nm * n * sizeof *W1), *W2 = malloc((size_t)f->nm * n * sizeof *W2);
        rt_eig_stats ls;
        st = rt_eig_left_vectors(&A, &eo, way ? NULL : kept, f->nm, f->lam, W1, &ls, &e);
        CHECK_MSG(!st, "left eigenvectors (%s): %s", how, e.msg);
        if (!way) CHECK_MSG(ls.factorisations == 0, "the kept shifts' left search factorised %d times", ls.factorisations);
        rt_tf_modal_opts mo = {.residual_points = 8, .residual_fmax_hz = 350};
        if (!st) st = rt_tf_left_vectors(s, f->nm, f->lam, V, W2, &mo, NULL, &e);
        CHECK_MSG(!st, "left eigenvectors (inverse iteration): %s", e.msg);
        /* biorthonormal to V, a simple eigenvalue's left eigenvector is unique */
        if (!st) st = rt_tf_left_biorthonormalise(s, f->nm, f->lam, V, W1, &mo, NULL, &e);
        CHECK_MSG(!st, "biorthonormalise: %s", e.msg);
        double wd = 0;
        for (int k = 0; !st && k < f->nm; ++k) {
            double d = 0, w = 0;
            for (int q = 0; q < n; ++q)
                d = fmax(d, cabs(W1[(size_t)k * n + q] - W2[(size_t)k * n + q])), w = fmax(w, cabs(W2[(size_t)k * n + q]));
            wd = fmax(wd, d / w);
        }
        fprintf(stderr, "left eigenvectors, %s against inverse iteration: largest difference %.2g\n", how, wd);
        CHECK(!st && wd < 1e-7);
        rt_tf_modal m1, m2;
        memset(&m1, 0, sizeof m1), memset(&m2, 0, sizeof m2);
        if (!st) st = rt_tf_modal_build(&m1, s, f->nm, f->lam, V, W1, &mo, &e);
        if (!st) st = rt_tf_modal_build(&m2, s, f->nm, f->lam, V, W2, &mo, &e);
        CHECK_MSG(!st, "modal G: %s", e.msg);
        const size_t blk = (size_t)s->nu * s->ny;
        double complex *G1 = malloc(NF * blk * sizeof *G1), *G2 = malloc(NF * blk * sizeof *G2);
        if (!st) st = rt_tf_modal_eval(&m1, NF, freqs, G1, &e);
        if (!st) st = rt_tf_modal_eval(&m2, NF, freqs, G2, &e);
        double worst = 0;
        for (int out = 0; !st && out < s->ny; ++out) {
            double peak = 0, d = 0;
            for (size_t q = (size_t)out; q < NF * blk; q += (size_t)s->ny)
                peak = fmax(peak, cabs(G2[q])), d = fmax(d, cabs(G1[q] - G2[q]));
            worst = fmax(worst, d / peak);
        }
        fprintf(stderr, "modal G with the left eigenvectors (%s) against inverse iteration: %.2g of an output's peak\n",
                how, worst);
        CHECK(!st && worst < 1e-8);
        /* the dynamic residual's nodes on 2 threads: the same model to the last bit */
        if (!st && !way) {
            rt_tf_modal m3;
            memset(&m3, 0, sizeof m3);
            rt_tf_modal_opts mo2 = mo;
            mo2.jobs = 2;
            st = rt_tf_modal_build(&m3, s, f->nm, f->lam, V, W1, &mo2, &e);
            CHECK_MSG(!st, "modal G, residual on 2 threads: %s", e.msg);
            double wj = 0;
            if (!st) st = rt_tf_modal_eval(&m3, NF, freqs, G2, &e);
            for (int out = 0; !st && out < s->ny; ++out) {
                double peak = 0, d = 0;
                for (size_t q = (size_t)out; q < NF * blk; q += (size_t)s->ny)
                    peak = fmax(peak, cabs(G1[q])), d = fmax(d, cabs(G1[q] - G2[q]));
                wj = fmax(wj, d / peak);
            }
            fprintf(stderr, "modal G, the residual's nodes on 2 threads against one: %.2g of an output's peak\n", wj);
            CHECK(!st && wj == 0); /* each node's G is one thread's computation, whichever thread */
            rt_tf_modal_free(&m3);
        }
        rt_tf_modal_free(&m1), rt_tf_modal_free(&m2);
        free(W1), free(W2), free(G1), free(G2);
    }
    rt_eig_kept_free(kept);
    free(V);
    f->nu = s->nu, f->ny = s->ny;
    f->G = malloc((size_t)NF * s->nu * s->ny * sizeof *f->G);
    if (!st) st = rt_tf_exact_run(s, NF, freqs, RT_TF_SIDE_AUTO, f->G, NULL, &e);
    CHECK_MSG(!st, "exact G: %s", e.msg);
    rt_linear_free(&L);
    rt_rolling_free(&R);
    return st;
}

static void write_ref(const char *path, const figures *f)
{
    FILE *o = fopen(path, "w");
    CHECK_MSG(o, "cannot write %s", path);
    if (!o) return;
    fprintf(o, "# test_linear_reference: coarse mesh, 205_55R16.tir, free rolling at 20 m/s, 4000 N (Fz to 1e-10)\n");
    fprintf(o, "steady %.17g %.17g %.17g %.17g %.17g %.17g\n", f->spin, f->axle, f->F[0], f->F[1], f->F[2], f->F[3]);
    fprintf(o, "y %d\n", f->n);
    for (int k = 0; k < f->n; ++k) fprintf(o, "%.17g\n", f->y[k]);
    fprintf(o, "modes %d\n", f->nm);
    for (int k = 0; k < f->nm; ++k) fprintf(o, "%.17g %.17g\n", creal(f->lam[k]), cimag(f->lam[k]));
    fprintf(o, "G %d %d %d\n", NF, f->nu, f->ny);
    for (int k = 0; k < NF * f->nu * f->ny; ++k) fprintf(o, "%.17g %.17g\n", creal(f->G[k]), cimag(f->G[k]));
    fclose(o);
}

static int read_ref(const char *path, figures *f)
{
    FILE *in = fopen(path, "r");
    CHECK_MSG(in, "cannot read %s", path);
    if (!in) return -1;
    char line[512];
    int ok = fgets(line, sizeof line, in) != NULL;
    ok = ok && fscanf(in, " steady %lf %lf %lf %lf %lf %lf", &f->spin, &f->axle, &f->F[0], &f->F[1], &f->F[2], &f->F[3]) == 6;
    ok = ok && fscanf(in, " y %d", &f->n) == 1 && f->n > 0 && f->n < 1000000;
    if (ok) f->y = malloc((size_t)f->n * sizeof *f->y);
    for (int k = 0; ok && k < f->n; ++k) ok = fscanf(in, "%lf", &f->y[k]) == 1;
    ok = ok && fscanf(in, " modes %d", &f->nm) == 1 && f->nm >= 0 && f->nm <= CAP;
    if (ok) f->lam = malloc((size_t)(f->nm + 1) * sizeof *f->lam);
    for (int k = 0; ok && k < f->nm; ++k) {
        double re, im;
        ok = fscanf(in, "%lf %lf", &re, &im) == 2;
        f->lam[k] = CMPLX(re, im);
    }
    int nf = 0;
    ok = ok && fscanf(in, " G %d %d %d", &nf, &f->nu, &f->ny) == 3 && nf == NF && f->nu > 0 && f->ny > 0;
    if (ok) f->G = malloc((size_t)NF * f->nu * f->ny * sizeof *f->G);
    for (int k = 0; ok && k < NF * f->nu * f->ny; ++k) {
        double re, im;
        ok = fscanf(in, "%lf %lf", &re, &im) == 2;
        f->G[k] = CMPLX(re, im);
    }
    fclose(in);
    CHECK_MSG(ok, "%s: not a reference file", path);
    return ok ? 0 : -1;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 3);
    const int write = argc > 3 && !strcmp(argv[3], "--write");
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    CHECK(test_set_coarse_mesh(t) == ROTYRE_OK);
    figures now = {0}, ref = {0};
    if (compute(t, &now)) CHECK_DONE();
    if (write) {
        write_ref(argv[2], &now);
        CHECK_DONE();
    }
    if (getenv("ROTYRE_TEST_DUMP")) write_ref(getenv("ROTYRE_TEST_DUMP"), &now); /* for a look at the differences */
    if (read_ref(argv[2], &ref)) CHECK_DONE();
    CHECK(now.n == ref.n && now.nu == ref.nu && now.ny == ref.ny);
    if (now.n != ref.n || now.nu != ref.nu || now.ny != ref.ny) CHECK_DONE();
    /* steady state */
    fprintf(stderr, "spin %.12g (ref %.12g), axle %.12g (%.12g), Fx %.9g (%.9g), Fz %.9g (%.9g)\n", now.spin, ref.spin,
            now.axle, ref.axle, now.F[0], ref.F[0], now.F[2], ref.F[2]);
    CHECK(fabs(now.spin - ref.spin) <= 1e-6 * fabs(ref.spin));
    CHECK(fabs(now.axle - ref.axle) <= 1e-6 * fabs(ref.axle));
    for (int k = 0; k < 3; k += 2) CHECK(fabs(now.F[k] - ref.F[k]) <= 1e-6 * fabs(ref.F[2]));
    double ymax = 0, dmax = 0;
    for (int k = 0; k < now.n; ++k) ymax = fmax(ymax, fabs(ref.y[k])), dmax = fmax(dmax, fabs(now.y[k] - ref.y[k]));
    fprintf(stderr, "steady state: largest difference %.3g of the largest entry\n", dmax / ymax);
    CHECK(dmax <= 1e-6 * ymax);
    /* modes: one to one, nearest */
    fprintf(stderr, "modes: %d (reference %d)\n", now.nm, ref.nm);
    CHECK(now.nm == ref.nm);
    double worst = 0;
    for (int k = 0; k < ref.nm; ++k) {
        double best = INFINITY;
        for (int j = 0; j < now.nm; ++j) best = fmin(best, cabs(now.lam[j] - ref.lam[k]) / cabs(ref.lam[k]));
        worst = fmax(worst, best);
    }
    fprintf(stderr, "modes: largest relative distance to the reference %.3g\n", worst);
    CHECK(worst <= 1e-6);
    /* G per output, of the output's peak over every input and frequency (the measure of the
     * reduced G's error, bench/linear): the cross-coupling pairs that vanish by symmetry are at
     * the round-off of the finite-difference linearisation (a 1e-15 perturbation of the steady
     * state moves A by 3e-9 and G by 1e-6 of an output's peak, 3e-4 of such a pair's own peak:
     * an element of the contact's stick/slip switch inside the differences), so 5e-6 */
    const size_t blk = (size_t)now.nu * now.ny;
    double gw = 0;
    for (int o = 0; o < now.ny; ++o) {
        double peak = 0, d = 0;
        for (int k = 0; k < NF; ++k)
            for (int j = 0; j < now.nu; ++j) {
                const size_t q = k * blk + (size_t)j * now.ny + o;
                peak = fmax(peak, cabs(ref.G[q]));
                d = fmax(d, cabs(now.G[q] - ref.G[q]));
            }
        fprintf(stderr, "G, output %d: largest difference %.3g of its peak %.4g\n", o, d / peak, peak);
        if (peak > 0) gw = fmax(gw, d / peak);
    }
    CHECK(gw <= 5e-6);
    free(now.y), free(now.lam), free(now.G), free(ref.y), free(ref.lam), free(ref.G);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
