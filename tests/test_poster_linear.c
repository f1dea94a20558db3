/*
 * Linear vs nonlinear on the poster (issue 6): the ground body moves z = 0.1 mm sin(2 pi f t)
 * under the tyre at 4000 N, rim rotationally free, axle fixed at the steady state's height,
 * standing and rolling at 20 m/s, f = 20, 60, 100, 200 Hz. The nonlinear transient
 * (rotyre_roll_run) is run twice, with and without the excitation, from the same start; their
 * difference removes the start-up transient of both (the spin-up of a free rim, the settling
 * of the tread), and a least-squares fit of a cos + b sin + c + d t over whole periods of the
 * last part gives the steady complex amplitude. The linear model (rt_linearise at the steady
 * state, G exact at f, input ground_z) must match it: amplitude within 5 % and phase within
 * 10 degrees for Fz and Fx where the nonlinear response is above its noise (the fit residual
 * times 10).
 * Usage: test_poster_linear TYRE.tir [--mesh coarse|shipped] [--speeds 0,20]
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "linearise.h"
#include "rotyre/rotyre.h"
#include "steady_rolling.h"
#include "test_mesh.h"
#include "transfer.h"
#include "tyre_internal.h"

#define LOAD 4000.0
#define AMP 1e-4
#define RATE 10000.0

typedef struct series {
    long n, cap;
    double *t, *fx, *fz;
} series;

static int on_sample(void *user, const rotyre_sample *s)
{
    series *q = user;
    if (q->n >= q->cap) return 0;
    q->t[q->n] = s->t, q->fx[q->n] = s->F[0], q->fz[q->n] = s->F[2];
    q->n++;
    return 0;
}

/* least squares y ~ a cos wt + b sin wt + c + d t over samples [k0, n); returns Y = a - i b, the
 * residual rms in *noise */
static double complex fit(const series *s, const double *y, long k0, double w, double *noise)
{
    double M[4][4] = {{0}}, r[4] = {0};
    for (long k = k0; k < s->n; ++k) {
        const double t = s->t[k], b[4] = {cos(w * t), sin(w * t), 1.0, t - s->t[k0]};
        for (int i = 0; i < 4; ++i) {
            r[i] += b[i] * y[k];
            for (int j = 0; j < 4; ++j) M[i][j] += b[i] * b[j];
        }
    }
    /* Gauss elimination with partial pivoting, 4 x 4 */
    int p[4] = {0, 1, 2, 3};
    for (int c = 0; c < 4; ++c) {
        int best = c;
        for (int i = c + 1; i < 4; ++i)
            if (fabs(M[p[i]][c]) > fabs(M[p[best]][c])) best = i;
        const int tmp = p[c];
        p[c] = p[best], p[best] = tmp;
        for (int i = c + 1; i < 4; ++i) {
            const double f = M[p[i]][c] / M[p[c]][c];
            for (int j = c; j < 4; ++j) M[p[i]][j] -= f * M[p[c]][j];
            r[p[i]] -= f * r[p[c]];
        }
    }
    double x[4];
    for (int c = 3; c >= 0; --c) {
        double s2 = r[p[c]];
        for (int j = c + 1; j < 4; ++j) s2 -= M[p[c]][j] * x[j];
        x[c] = s2 / M[p[c]][c];
    }
    double e2 = 0;
    for (long k = k0; k < s->n; ++k) {
        const double t = s->t[k];
        const double m = x[0] * cos(w * t) + x[1] * sin(w * t) + x[2] + x[3] * (t - s->t[k0]);
        e2 += (y[k] - m) * (y[k] - m);
    }
    *noise = sqrt(e2 / (double)(s->n - k0));
    return x[0] - I * x[1];
}

static int run(rotyre_tyre *t, double V, double axle, double amp, double f, double settle, double dur, series *s)
{
    rotyre_road *road = rotyre_road_new();
    if (amp > 0) CHECK(rotyre_road_ground_sine(road, amp, f, 0.0) == ROTYRE_OK);
    rotyre_roll_opts o;
    memset(&o, 0, sizeof o);
    o.speed = V, o.axle_height = axle, o.duration = dur, o.rate = RATE, o.free_rim = 1, o.settle = settle;
    s->n = 0;
    const int st = rotyre_roll_run(t, road, &o, on_sample, s, NULL);
    CHECK_MSG(st >= 0, "roll at %g m/s, %g Hz: %s", V, f, rotyre_last_error(t));
    rotyre_road_free(road);
    return st;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    int shipped = 0, no_friction = 0, lin_friction = 0;
    double speeds[4] = {0, 20};
    int nspeeds = 2;
    for (int i = 2; i < argc; ++i) {
        if (!strcmp(argv[i], "--mesh") && i + 1 < argc) shipped = !strcmp(argv[++i], "shipped");
        else if (!strcmp(argv[i], "--no-inner-friction")) no_friction = 1;
        else if (!strcmp(argv[i], "--linear-friction")) lin_friction = 1;
        else if (!strcmp(argv[i], "--speeds") && i + 1 < argc) {
            nspeeds = 0;
            for (char *p = strtok(argv[++i], ","); p && nspeeds < 4; p = strtok(NULL, ",")) speeds[nspeeds++] = atof(p);
        }
    }
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    if (!shipped) CHECK(test_set_coarse_mesh(t) == ROTYRE_OK);
    if (no_friction) { /* diagnosis: what the frozen inner friction of the linear model costs */
        t->p.inner_friction_ratio = 0;
        CHECK(rt_tyre_rederive(t) == ROTYRE_OK);
    }
    double freqs[4] = {20, 60, 100, 200};
    int nfreq = 4;
    for (int i = 2; i < argc; ++i)
        if (!strcmp(argv[i], "--freqs") && i + 1 < argc) {
            nfreq = 0;
            for (char *p = strtok(argv[++i], ","); p && nfreq < 4; p = strtok(NULL, ",")) freqs[nfreq++] = atof(p);
        }
    series a = {0, 0, NULL, NULL, NULL}, b = a;
    a.cap = b.cap = (long)(RATE * 0.5) + 10;
    a.t = malloc(a.cap * sizeof(double)), a.fx = malloc(a.cap * sizeof(double)), a.fz = malloc(a.cap * sizeof(double));
    b.t = malloc(b.cap * sizeof(double)), b.fx = malloc(b.cap * sizeof(double)), b.fz = malloc(b.cap * sizeof(double));
    double *dx = malloc(a.cap * sizeof(double)), *dz = malloc(a.cap * sizeof(double));
    for (int sv = 0; sv < nspeeds; ++sv) {
        const double V = speeds[sv];
        rt_rolling R;
        rt_err e = {{0}};
        int st = rt_rolling_init(&R, t, NULL, &e);
        rt_rolling_opts ro = {V, LOAD, 0, 0};
        if (!st) st = rt_rolling_solve(&R, &ro, &e);
        CHECK_MSG(st == ROTYRE_OK, "steady state at %g m/s: %s", V, e.msg);
        if (st) continue;
        rt_linear L;
        rt_lin_opts lo = {.rim = RT_LIN_RIM_FREE, .inner_friction = lin_friction};
        st = rt_linearise(&R.E, R.y, &lo, &L, &e);
        CHECK_MSG(st == ROTYRE_OK, "linearise: %s", e.msg);
        const double axle = R.axle_height;
        double complex G[4 * 6 * RT_LIN_PATCH0];
        if (!st) st = rt_tf_exact_run(&L.sys, nfreq, freqs, RT_TF_SIDE_AUTO, G, NULL, &e);
        CHECK_MSG(st == ROTYRE_OK, "G: %s", e.msg);
        rt_rolling_free(&R);
        if (st) continue;
        fprintf(stderr, "%.0f m/s, axle %.5f m (steady Fz %.1f N)\n", V, axle, L.y0[2]);
        fprintf(stderr, "   f Hz |  Fz lin N/mm  nl N/mm   ratio  dphase  |  Fx lin N/mm  nl N/mm   ratio  dphase\n");
        const int gz = RT_LIN_NRIM + 2;
        for (int q = 0; q < nfreq; ++q) {
            const double f = freqs[q], w = 2 * M_PI * f;
            /* the excitation starts with the run: its start transient decays with the modes'
             * damping (vertical, zeta ~ 0.05 standing: 1 / (zeta w) = 36 ms), so 0.4 s pass
             * (11 decay times, e^-11) before the fit over whole periods, at least 30 ms */
            const double settle = 0.36;
            const double per = 1.0 / f, fitlen = fmax(0.03, 4 * per);
            const double dur = ceil((0.04 + fitlen) / per) * per;
            if (run(t, V, axle, AMP, f, settle, dur, &a) < 0 || run(t, V, axle, 0.0, f, settle, dur, &b) < 0) continue;
            const long n = a.n < b.n ? a.n : b.n;
            for (long k = 0; k < n; ++k) dx[k] = a.fx[k] - b.fx[k], dz[k] = a.fz[k] - b.fz[k];
            a.n = n;
            long k0 = 0;
            while (k0 < n && a.t[k0] < dur - fitlen - 1e-9) ++k0;
            double mz = 0, mx = 0;
            for (long k = k0; k < n; ++k) mz += b.fz[k], mx += b.fx[k];
            fprintf(stderr, "  (unexcited run over the fit window: mean Fz %.1f N, Fx %.1f N; steady state %.1f, %.1f)\n",
                    mz / (n - k0), mx / (n - k0), L.y0[2], L.y0[0]);
            double nzs, nxs;
            const double complex Yz = fit(&a, dz, k0, w, &nzs), Yx = fit(&a, dx, k0, w, &nxs);
            const double complex U = -I * AMP; /* z = AMP sin(w t) = Re(-i AMP e^{i w t}) */
            const double complex Gz = Yz / U, Gx = Yx / U;
            const double complex Lz = G[q * 6 * L.sys.nu + gz * 6 + 2], Lx = G[q * 6 * L.sys.nu + gz * 6 + 0];
            const double rz = cabs(Gz) / cabs(Lz), rx = cabs(Gx) / cabs(Lx);
            const double pz = remainder(carg(Gz) - carg(Lz), 2 * M_PI) * 180 / M_PI;
            const double px = remainder(carg(Gx) - carg(Lx), 2 * M_PI) * 180 / M_PI;
            const int z_ok = cabs(Yz) > 10 * nzs, x_ok = cabs(Yx) > 10 * nxs;
            fprintf(stderr, "  %5.0f | %10.2f %9.2f %7.3f %7.1f%s | %10.2f %9.2f %7.3f %7.1f%s\n", f, 1e-3 * cabs(Lz),
                    1e-3 * cabs(Gz), rz, pz, z_ok ? "" : " (noise)", 1e-3 * cabs(Lx), 1e-3 * cabs(Gx), rx, px,
                    x_ok ? "" : " (noise)");
            fprintf(stderr, "        fit noise: Fz %.3g N, Fx %.3g N (amplitudes %.3g, %.3g N)\n", nzs, nxs, cabs(Yz), cabs(Yx));
            if (z_ok) {
                CHECK_MSG(fabs(rz - 1) <= 0.05, "%g m/s, %g Hz: Fz amplitude ratio %.3f", V, f, rz);
                CHECK_MSG(fabs(pz) <= 10, "%g m/s, %g Hz: Fz phase %.1f deg", V, f, pz);
            }
            if (x_ok) {
                CHECK_MSG(fabs(rx - 1) <= 0.05, "%g m/s, %g Hz: Fx amplitude ratio %.3f", V, f, rx);
                CHECK_MSG(fabs(px) <= 10, "%g m/s, %g Hz: Fx phase %.1f deg", V, f, px);
            }
        }
        rt_linear_free(&L);
    }
    free(a.t), free(a.fx), free(a.fz), free(b.t), free(b.fx), free(b.fz), free(dx), free(dz);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
