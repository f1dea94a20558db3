/*
 * The LU with the velocities eliminated (linear/kinematic_lu.c, docs/theory.md §15.4) solves
 * (A - sigma I) x = b, its transpose and its conjugate transpose as the full LU does:
 *   1. a random sparse matrix with kinematic rows (n = 130, 40 of them), real and complex shifts;
 *   2. the coarse tyre's Eulerian Jacobian rolling at 20 m/s from the static preload (the steady
 *      Newton matrix: spin column, pinned rim) and its linear model's state matrix A at
 *      s = 2 pi i 80 Hz (transfer functions, shift-invert).
 * The agreement is limited by the two LUs' round-off: relative difference of the solutions
 * below 1e-9 (condition numbers up to ~1e5 here, eps 1e-16). Also: detection refuses a
 * matrix without the structure, the reduced system is smaller than the full one, and G of the
 * state matrix at five frequencies agrees with the full LU's (below 1e-9 of each output's
 * peak) and is the same to the bit on 1 and 3 threads (rt_tf_exact_run_jobs).
 * Usage: test_kinematic_lu TYRE.tir
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "kinematic_lu.h"
#include "linearise.h"
#include "sparse_lu.h"
#include "steady_rolling.h"
#include "test_mesh.h"
#include "transfer.h"
#include "tyre_internal.h"

static uint64_t rng = 88172645463325252ull;
static double urand(void) /* xorshift64, in [-1, 1) */
{
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    return (double)(rng >> 11) / 4503599627370496.0 - 1.0;
}

/* A - sigma I on A's pattern plus the diagonal, complex pairs; pattern in (P, I) */
static void shifted(int64_t n, const int64_t *Ap, const int64_t *Ai, const double *Ax, double complex sigma,
                    int64_t *P, int64_t *Ix, double *Z)
{
    int64_t k = 0;
    for (int64_t c = 0; c < n; ++c) {
        P[c] = k;
        int diag = 0;
        for (int64_t q = Ap[c]; q < Ap[c + 1]; ++q) {
            if (!diag && Ai[q] > c) Ix[k] = c, Z[2 * k] = -creal(sigma), Z[2 * k + 1] = -cimag(sigma), ++k, diag = 1;
            Ix[k] = Ai[q], Z[2 * k] = Ax[q], Z[2 * k + 1] = 0;
            if (Ai[q] == c) Z[2 * k] -= creal(sigma), Z[2 * k + 1] -= cimag(sigma), diag = 1;
            ++k;
        }
        if (!diag) Ix[k] = c, Z[2 * k] = -creal(sigma), Z[2 * k + 1] = -cimag(sigma), ++k;
    }
    P[n] = k;
}

/* largest relative difference of the kinematic and the full solutions over transposes 0, 1, 2 */
static double compare(int64_t n, int64_t nk, const int64_t *Ap, const int64_t *Ai, const double *Ax,
                      double complex sigma, int cplx, const char *what)
{
    rt_err e = {{0}};
    const int64_t nnz = Ap[n] + n;
    int64_t *P = malloc(((size_t)n + 1) * sizeof *P), *Ix = malloc((size_t)nnz * sizeof *Ix);
    double *Z = malloc(2 * (size_t)nnz * sizeof *Z), *R = malloc((size_t)nnz * sizeof *R);
    double *b = malloc(2 * (size_t)n * sizeof *b), *x1 = malloc(2 * (size_t)n * sizeof *x1);
    double *x2 = malloc(2 * (size_t)n * sizeof *x2);
    shifted(n, Ap, Ai, Ax, sigma, P, Ix, Z);
    for (int64_t q = 0; q < P[n]; ++q) R[q] = Z[2 * q];
    rt_lu full;
    rt_lu_init(&full);
    int st = cplx ? rt_lu_factor_complex(&full, n, P, Ix, Z, &e) : rt_lu_factor(&full, n, P, Ix, R, &e);
    CHECK_MSG(!st, "%s: full LU: %s", what, e.msg);
    rt_kin_lu K;
    rt_kin_lu_init(&K);
    st = rt_kin_lu_values(&K, n, nk, Ap, Ai, Ax, &e);
    if (!st) st = rt_kin_lu_factor(&K, sigma, cplx, &e);
    CHECK_MSG(!st, "%s: kinematic LU: %s", what, e.msg);
    double worst = 0;
    for (int tr = 0; tr <= (cplx ? 2 : 1) && !st; ++tr) {
        const int m = cplx ? 2 : 1;
        for (int64_t k = 0; k < m * n; ++k) b[k] = urand();
        st = rt_lu_solve(&full, cplx ? Z : R, b, x1, tr, &e);
        if (!st) st = rt_kin_lu_solve(&K, b, x2, tr, &e);
        CHECK_MSG(!st, "%s: solve %d: %s", what, tr, e.msg);
        double dn = 0, xn = 0;
        for (int64_t k = 0; k < m * n; ++k) dn = fmax(dn, fabs(x1[k] - x2[k])), xn = fmax(xn, fabs(x1[k]));
        fprintf(stderr, "%-34s transpose %d: |x| %.3g, difference %.2g relative\n", what, tr, xn, dn / xn);
        worst = fmax(worst, dn / xn);
    }
    CHECK(K.nr == n - nk);
    fprintf(stderr, "%-34s LU entries: full %.3g, kinematic %.3g\n", what, full.lnz + full.unz, K.lu.lnz + K.lu.unz);
    rt_kin_lu_free(&K);
    rt_lu_free(&full);
    free(P), free(Ix), free(Z), free(R), free(b), free(x1), free(x2);
    return worst;
}

/* random kinematic matrix: rows k < nk hold 1 at nk + k and entries in positions and states only */
static void random_matrix(int64_t n, int64_t nk, int64_t **Ap, int64_t **Ai, double **Ax)
{
    double *dense = calloc((size_t)(n * n), sizeof *dense);
    for (int64_t r = 0; r < n; ++r)
        for (int64_t c = 0; c < n; ++c) {
            const int kin = r < nk;
            if (kin && c >= nk && c < 2 * nk) continue;
            if (urand() > -0.85) continue; /* about 7.5 % dense */
            dense[c * n + r] = urand();
        }
    for (int64_t k = 0; k < nk; ++k) dense[(nk + k) * n + k] = 1.0;
    for (int64_t r = nk; r < n; ++r) dense[r * n + r] += 3.0; /* well conditioned */
    *Ap = malloc(((size_t)n + 1) * sizeof **Ap);
    *Ai = malloc((size_t)(n * n) * sizeof **Ai);
    *Ax = malloc((size_t)(n * n) * sizeof **Ax);
    int64_t k = 0;
    for (int64_t c = 0; c < n; ++c) {
        (*Ap)[c] = k;
        for (int64_t r = 0; r < n; ++r)
            if (dense[c * n + r] != 0) (*Ai)[k] = r, (*Ax)[k++] = dense[c * n + r];
    }
    (*Ap)[n] = k;
    free(dense);
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    /* 1. random */
    {
        const int64_t n = 130, nk = 40;
        int64_t *Ap, *Ai;
        double *Ax;
        random_matrix(n, nk, &Ap, &Ai, &Ax);
        CHECK(rt_kin_lu_detect(n, Ap, Ai, Ax) == nk);
        CHECK(compare(n, nk, Ap, Ai, Ax, 0.0, 0, "random, sigma 0") < 1e-9);
        CHECK(compare(n, nk, Ap, Ai, Ax, 2.5, 0, "random, sigma 2.5") < 1e-9);
        CHECK(compare(n, nk, Ap, Ai, Ax, CMPLX(0.3, 1.7), 1, "random, sigma 0.3 + 1.7 i") < 1e-9);
        /* a velocity entry in a kinematic row: not kinematic any more */
        for (int64_t q = Ap[nk + 3]; q < Ap[nk + 4]; ++q)
            if (Ai[q] == 3) Ax[q] = 0.5;
        CHECK(rt_kin_lu_detect(n, Ap, Ai, Ax) == 0);
        rt_kin_lu K;
        rt_kin_lu_init(&K);
        rt_err e = {{0}};
        CHECK(rt_kin_lu_values(&K, n, nk, Ap, Ai, Ax, &e) == ROTYRE_E_ARG);
        fprintf(stderr, "refused: %s\n", e.msg);
        rt_kin_lu_free(&K);
        free(Ap), free(Ai), free(Ax);
    }
    /* 2. the coarse tyre rolling at 20 m/s */
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    CHECK(test_set_coarse_mesh(t) == ROTYRE_OK);
    rt_err e = {{0}};
    rt_rolling R;
    int st = rt_rolling_init(&R, t, NULL, &e);
    rt_rolling_opts o = {20.0, 4000.0, 0, 0};
    if (!st) st = rt_rolling_solve(&R, &o, &e);
    CHECK_MSG(!st, "steady rolling: %s", e.msg);
    if (!st) {
        rt_euler *E = &R.E;
        st = rt_euler_jacobian(E, R.y, &e);
        CHECK(!st);
        const int64_t nk = E->md->off_v;
        CHECK(E->md->off_x == 0 && rt_kin_lu_detect(E->n, E->Ap, E->Ai, E->Ax) == nk);
        CHECK(compare(E->n, nk, E->Ap, E->Ai, E->Ax, 0.0, 0, "Eulerian Jacobian, sigma 0") < 1e-9);
        rt_lin_opts lo = {.rim = RT_LIN_RIM_FREE, .patch_nx = 3, .patch_ny = 3};
        rt_linear L;
        st = rt_linearise(E, R.y, &lo, &L, &e);
        CHECK_MSG(!st, "linearise: %s", e.msg);
        if (!st) {
            const rt_csc *A = &L.sys.A;
            const int64_t nka = rt_kin_lu_detect(A->nrows, A->p, A->i, A->x);
            CHECK(nka == nk);
            CHECK(compare(A->nrows, nka, A->p, A->i, A->x, CMPLX(0, 2 * M_PI * 80), 1, "state matrix, s = 2 pi i 80 Hz") <
                  1e-9);
            /* G through the kinematic LU against the full LU, and on 1 and 3 threads (bit for bit) */
            const double f[5] = {5, 40, 87, 150, 300};
            const size_t blk = (size_t)L.sys.nu * L.sys.ny;
            double complex *G1 = malloc(5 * blk * sizeof *G1), *G3 = malloc(5 * blk * sizeof *G3);
            double complex *Gf = malloc(5 * blk * sizeof *Gf);
            CHECK(!rt_tf_exact_run_jobs(&L.sys, 5, f, RT_TF_SIDE_AUTO, 1, G1, NULL, &e));
            CHECK(!rt_tf_exact_run_jobs(&L.sys, 5, f, RT_TF_SIDE_AUTO, 3, G3, NULL, &e));
            CHECK(!memcmp(G1, G3, 5 * blk * sizeof *G1));
            setenv("ROTYRE_EULER_LU", "full", 1);
            CHECK(!rt_tf_exact_run(&L.sys, 5, f, RT_TF_SIDE_AUTO, Gf, NULL, &e));
            unsetenv("ROTYRE_EULER_LU");
            double worst = 0;
            for (int out = 0; out < L.sys.ny; ++out) {
                double peak = 0, d = 0;
                for (size_t q = (size_t)out; q < 5 * blk; q += (size_t)L.sys.ny)
                    peak = fmax(peak, cabs(Gf[q])), d = fmax(d, cabs(G1[q] - Gf[q]));
                worst = fmax(worst, d / peak);
            }
            fprintf(stderr, "G: kinematic against full LU, largest difference %.2g of an output's peak\n", worst);
            CHECK(worst < 1e-9);
            free(G1), free(G3), free(Gf);
            rt_linear_free(&L);
        }
    }
    rt_rolling_free(&R);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
