/*
 * The phase-delayed road patch (linear/patch_road.c, docs/theory.md §18.4) on the coarse tyre's
 * linear model at 20 m/s with a 13 x 3 patch (dx = 10 mm: the node-to-node delay dx / v is
 * 0.5 ms = 5 samples at 10 kHz):
 *  1. rotyre_linear_patch_road: point (i, j) sees lane j's leading-edge signal delayed by
 *     (nx-1-i) dx / v (to round-off, against the road function evaluated directly);
 *  2. the spectrum of a road record straight in the frequency domain (lane transfers times the
 *     lanes' DFT, rotyre_linear_road_spectrum) equals the DFT of the implicit linear time-domain
 *     response to the same, zero-padded, record (the acceptance's "numerical agreement");
 *  3. the ISO 8608 PSD route: errors, and the PSD of a single-lane-coherent road equals |sum H|^2
 *     times the road PSD.
 *   test_patch_road TYRE.tir
 */
#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "road.h"
#include "rotyre/rotyre.h"

/* a rough road as a sum of sines with lateral phase: z = sum a_m cos(k_m s + p_m + b_m y) */
#define NCOMP 40
typedef struct road_fn {
    double a[NCOMP], k[NCOMP], p[NCOMP], b[NCOMP];
} road_fn;

static int road_height(void *user, double t, double x, double y, double *z, double grad[2], double *mu)
{
    (void)t;
    const road_fn *r = user;
    double h = 0, gx = 0, gy = 0;
    for (int m = 0; m < NCOMP; ++m) {
        const double ph = r->k[m] * x + r->p[m] + r->b[m] * y;
        h += r->a[m] * cos(ph), gx -= r->a[m] * r->k[m] * sin(ph), gy -= r->a[m] * r->b[m] * sin(ph);
    }
    *z = h;
    if (grad) grad[0] = gx, grad[1] = gy;
    if (mu) *mu = 1.0;
    return 0;
}

static uint64_t st_ = 0x853C49E6748FEA9BULL;
static double unif(void)
{
    st_ ^= st_ >> 12, st_ ^= st_ << 25, st_ ^= st_ >> 27;
    return ((double)((st_ * 2685821657736338717ULL) >> 11) + 0.5) * 0x1.0p-53;
}

int main(int argc, char **argv)
{
    if (argc < 2) return 2;
    rotyre_tyre *t = rotyre_tyre_new();
    rotyre_linear *m = rotyre_linear_new();
    rotyre_road *road = rotyre_road_new();
    CHECK(rotyre_tyre_load(t, argv[1]) >= 0);
    rotyre_linearise_opts lo = {.load = 4000, .speed = 20, .patch_nx = 13, .patch_ny = 3, .patch_length = 0.12, .patch_width = 0.08};
    CHECK_MSG(rotyre_linearise(m, t, &lo) == ROTYRE_OK, "%s", rotyre_last_error(m));
    rotyre_linear_info info;
    rotyre_linear_get_info(m, &info);
    CHECK(info.patch_nx == 13 && info.patch_ny == 3 && fabs(info.patch_dx - 0.01) < 1e-12);
    const int nx = 13, nyl = 3, np = nx * nyl, ny = info.ny;
    const double v = info.speed, dt = 1e-4, tau = info.patch_dx / v;
    const int dstep = (int)lround(tau / dt);
    CHECK(fabs(tau / dt - dstep) < 1e-9 && dstep == 5);

    road_fn rf;
    for (int c = 0; c < NCOMP; ++c) { /* wavelengths 0.1-4 m: 5-200 Hz at 20 m/s; 0.2 mm rms */
        const double lambda = 0.1 * pow(40.0, unif());
        rf.k[c] = 2 * M_PI / lambda, rf.a[c] = 0.2e-3 * sqrt(2.0 / NCOMP) * sqrt(lambda / 0.5);
        rf.p[c] = 2 * M_PI * unif(), rf.b[c] = (unif() - 0.5) * 2 * M_PI / 0.3;
    }
    CHECK(rotyre_road_set_height_function(road, road_height, &rf, 1e-4) == ROTYRE_OK);
    const double s0 = 3.0, y0 = 0.01;

    /* 1. delays: u_ij(t_k) = Z_j(t_k - (nx-1-i) tau), Z_j(t) = road(s0 + a_lead + v t, y0 + b_j) */
    {
        const long n = 200;
        double *u = malloc((size_t)n * np * sizeof *u), worst = 0;
        CHECK(rotyre_linear_patch_road(m, road, s0, y0, dt, n, u) == ROTYRE_OK);
        for (long k = 0; k < n; ++k)
            for (int j = 0; j < nyl; ++j)
                for (int i = 0; i < nx; ++i) {
                    const double tk = k * dt - (nx - 1 - i) * tau, a_lead = 0.5 * (nx - 1) * info.patch_dx;
                    double z;
                    road_height(&rf, 0, s0 + a_lead + v * tk, y0 + (j - 0.5 * (nyl - 1)) * info.patch_dy, &z, NULL, NULL);
                    worst = fmax(worst, fabs(u[(size_t)k * np + i + nx * j] - z));
                }
        CHECK_MSG(worst < 1e-15, "patch heights off the delayed lane signal by %g m", worst);
        free(u);
        /* indices: input of point (i, j) is named patch_i_j */
        CHECK(rotyre_linear_patch_input(m, 12, 2) == rotyre_linear_input_index(m, "patch_12_2"));
        CHECK(rotyre_linear_patch_input(m, 13, 0) == -1);
    }

    /* 2. frequency domain against the DFT of the time-domain response */
    {
        const long nrec = 3000, pad = 5000, N = nrec + pad; /* 0.3 s of road, 0.5 s to die out */
        const int nfreq = (int)(260.0 * N * dt) + 1;       /* to 260 Hz */
        double *Yr = malloc((size_t)nfreq * ny * sizeof *Yr), *Yi = malloc((size_t)nfreq * ny * sizeof *Yi);
        rotyre_tf_opts to = {ROTYRE_TF_MODAL, 0, 0, 0};
        CHECK_MSG(rotyre_linear_road_spectrum(m, &to, road, s0, y0, dt, nrec, pad, nfreq, Yr, Yi) == ROTYRE_OK, "%s",
                  rotyre_last_error(m));
        /* the same record in the time domain: lanes windowed to the record, delayed by whole samples */
        double *z = malloc((size_t)nrec * nyl * sizeof *z), *u = calloc((size_t)N * np, sizeof *u);
        double *y = malloc((size_t)N * ny * sizeof *y);
        int inputs[39];
        for (int j = 0; j < nyl; ++j)
            for (int i = 0; i < nx; ++i) inputs[i + nx * j] = rotyre_linear_patch_input(m, i, j);
        for (long k = 0; k < nrec; ++k)
            for (int j = 0; j < nyl; ++j) {
                const double a_lead = 0.5 * (nx - 1) * info.patch_dx;
                road_height(&rf, 0, s0 + a_lead + v * k * dt, y0 + (j - 0.5 * (nyl - 1)) * info.patch_dy, &z[k * nyl + j],
                            NULL, NULL);
            }
        for (long k = 0; k < N; ++k)
            for (int j = 0; j < nyl; ++j)
                for (int i = 0; i < nx; ++i) {
                    const long kk = k - (long)(nx - 1 - i) * dstep;
                    u[(size_t)k * np + i + nx * j] = kk >= 0 && kk < nrec ? z[kk * nyl + j] : 0.0;
                }
        rotyre_linsim_opts so = {ROTYRE_TF_EXACT, dt, 0, 0};
        CHECK_MSG(rotyre_linear_sim(m, &so, N, np, inputs, u, y, NULL) == ROTYRE_OK, "%s", rotyre_last_error(m));
        double *x = fftw_alloc_real((size_t)N);
        fftw_complex *X = fftw_alloc_complex((size_t)N / 2 + 1);
        fftw_plan p = fftw_plan_dft_r2c_1d((int)N, x, X, FFTW_ESTIMATE);
        const char *names[2] = {"Fz", "Fx"};
        for (int o = 0; o < 2; ++o) {
            const int q = rotyre_linear_output_index(m, names[o]);
            /* the response must have died out by the end of the padding (else the DFT is not
               the linear convolution's): last 10 % of the record against its peak, 1e-3 (what
               is left then changes the comparison below by about that, against 1e-2) */
            double peak = 0, tail = 0;
            for (long k = 0; k < N; ++k) {
                x[k] = y[(size_t)k * ny + q];
                peak = fmax(peak, fabs(x[k]));
                if (k > N - N / 10) tail = fmax(tail, fabs(x[k]));
            }
            CHECK_MSG(tail < 1e-3 * peak, "%s: response not died out (%g of its peak)", names[o], tail / peak);
            fftw_execute(p);
            double num = 0, den = 0, worst = 0;
            int kw = 0;
            for (int k = 1; k < nfreq; ++k) {
                const double complex Yf = Yr[(size_t)k * ny + q] + I * Yi[(size_t)k * ny + q];
                num += pow(cabs(X[k] - Yf), 2), den += pow(cabs(X[k]), 2);
                if (cabs(X[k] - Yf) > worst) worst = cabs(X[k] - Yf), kw = k;
            }
            const double rel = sqrt(num / den);
            printf("%s: |DFT(time domain) - frequency domain| / |DFT| = %.2e over 1-260 Hz (worst bin %.1f Hz)\n",
                   names[o], rel, kw / (N * dt));
            /* the difference is the implicit scheme's O((w dt)^2) and the modal G's ~1e-3 (theory
               §18.4): measured 3.6e-3 (Fz), 3.1e-3 (Fx); a wrong delay or sign is O(1), and the
               free-rim model before the transport followed the spin (an unstable real mode) 0.25 */
            CHECK_MSG(rel < 1e-2, "%s: frequency domain off the time domain by %g", names[o], rel);
        }
        fftw_destroy_plan(p);
        fftw_free(x), fftw_free(X);
        free(Yr), free(Yi), free(z), free(u), free(y);
    }

    /* 3. the ISO 8608 route: with full lateral coherence the lanes are one signal, so the PSD
          is |sum_j H_j|^2 G_d(f / v) / v; with none, sum_j |H_j|^2 G_d / v */
    {
        rotyre_road *iso = rotyre_road_new();
        rt_iso8608 ip;
        rt_iso8608_defaults(&ip, 'A');
        ip.length = 40.0, ip.dx = 0.01, ip.n_max = 20.0;
        const double fq[3] = {20.0, 87.0, 150.0};
        double Hr[3 * 6 * 3], Hi[3 * 6 * 3], S[3 * 6];
        CHECK(rotyre_linear_lane_tf(m, NULL, 3, fq, Hr, Hi, NULL) == ROTYRE_OK);
        const int q = rotyre_linear_output_index(m, "Fz");
        for (int coh = 0; coh < 2; ++coh) {
            ip.coherence = coh ? RT_COH_FULL : RT_COH_NONE;
            CHECK(rt_road_set_iso8608(iso, &ip) == ROTYRE_OK);
            CHECK_MSG(rotyre_linear_road_psd(m, NULL, iso, 3, fq, S) == ROTYRE_OK, "%s", rotyre_last_error(m));
            for (int k = 0; k < 3; ++k) {
                double complex sum = 0;
                double sq = 0;
                for (int j = 0; j < nyl; ++j) {
                    const size_t h = ((size_t)k * ny + q) * nyl + j;
                    sum += Hr[h] + I * Hi[h], sq += Hr[h] * Hr[h] + Hi[h] * Hi[h];
                }
                const double gd = rt_iso8608_gd(&ip, fq[k] / v) / v, want = (coh ? pow(cabs(sum), 2) : sq) * gd;
                CHECK_MSG(fabs(S[(size_t)k * ny + q] / want - 1.0) < 1e-12, "PSD %g, want %g (coherence %s, %g Hz)",
                          S[(size_t)k * ny + q], want, coh ? "full" : "none", fq[k]);
            }
        }
        rotyre_road_free(iso);
    }

    /* 4. errors */
    {
        double S[6], f = 50;
        CHECK(rotyre_linear_road_psd(m, NULL, road, 1, &f, S) == ROTYRE_E_ARG); /* not ISO 8608 */
        CHECK(strstr(rotyre_last_error(m), "not ISO 8608") != NULL);
        rotyre_linear *m0 = rotyre_linear_new();
        rotyre_linearise_opts l0 = {.load = 4000, .speed = 20};
        CHECK(rotyre_linearise(m0, t, &l0) == ROTYRE_OK);
        double u[4];
        CHECK(rotyre_linear_patch_road(m0, road, 0, 0, dt, 1, u) == ROTYRE_E_STATE); /* no patch */
        CHECK(strstr(rotyre_last_error(m0), "no road patch") != NULL);
        rotyre_linear_free(m0);
    }
    rotyre_road_free(road);
    rotyre_linear_free(m);
    rotyre_tyre_free(t);
    return check_failures ? 1 : 0;
}
