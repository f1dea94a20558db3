/*
 * ISO 8608 random road synthesis with FFTW (no hand-written FFT), stored as a regular grid.
 *
 * Target (one-sided displacement PSD in cycles/m): G_d(n) = G_d(n0) (n / n0)^-w, n0 = 0.1.
 * Lines n_k = k / (N dx) inside [n_min, n_max] get the amplitude A_k = sqrt(2 G_d(n_k) dn)
 * and a uniform random phase, so z = sum_k A_k cos(2 pi n_k x + phi_k) has exactly the
 * target variance per line (random-phase method). The inverse real FFT evaluates the sum.
 *
 * Two tracks (y = -b/2 right, +b/2 left): the right track mixes the left track's phase
 * with an independent one, Z_R = A/2 (rho e^{i phi} + sqrt(1 - rho^2) e^{i psi}), so both
 * tracks have the same PSD and the magnitude-squared coherence is exactly rho(n)^2 =
 * gamma^2(n) of the chosen model (Ammon-type: [1 + (Omega b^a / Omega_p)^w_c]^-p, Omega = 2 pi n).
 *
 * 3D grid: an isotropic 2D spectrum G_2(n, m) ~ (n^2 + m^2)^-(w+1)/2, sampled on the FFT
 * grid (n_k, m_l) and renormalised per n_k so that sum_l G_2(n_k, m_l) dm = G_d(n_k): every
 * longitudinal cut has exactly the ISO 8608 PSD, and the cross-spectrum of two cuts a
 * distance b apart is sum_l G_2(n_k, m_l) cos(2 pi m_l b) dm (the lateral coherence follows
 * from the isotropic shape; for n >> 1/P it tends to x K_1(x), x = 2 pi n b). One 2D
 * complex-to-real FFT evaluates it.
 */
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "libguard.h"
#include "road_internal.h"
#include "rotyre/rotyre.h"

#define ISO_N0 0.1                  /* reference spatial frequency [cycles/m] */
#define ISO_MAX_FFT ((size_t)1 << 27) /* 2D FFT points: ~2 GiB of work arrays */

double rt_iso8608_class_gd(char c)
{
    if (c >= 'a' && c <= 'h') c = (char)(c - 'a' + 'A');
    if (c < 'A' || c > 'H') return 0.0;
    /* class means 16, 64, 256, ... 1e-6 m^3: a factor 4 per class */
    return 16e-6 * pow(4.0, (double)(c - 'A'));
}

void rt_iso8608_class_coherence(char c, double *omega_p, double *p)
{
    /* presets as used by Chrono's RandomSurfaceTerrain (after Ammon); none published for F-H */
    static const double OP[5] = {8.5, 5.3, 3.0, 1.6, 0.8}, PP[5] = {3.5, 2.2, 1.3, 0.8, 0.5};
    if (c >= 'a' && c <= 'h') c = (char)(c - 'a' + 'A');
    int i = (c >= 'A' && c <= 'E') ? c - 'A' : 4;
    *omega_p = OP[i];
    *p = PP[i];
}

void rt_iso8608_defaults(rt_iso8608 *p, char road_class)
{
    memset(p, 0, sizeof *p);
    p->road_class = road_class;
    p->gd_n0 = 0.0;
    p->waviness = 2.0;
    p->seed = 1;
    p->start = 0.0;
    p->length = 200.0;
    p->dx = 0.05;
    p->n_min = 0.01; /* ISO 8608's suggested band for on-road profiles: 0.01 - 10 cycles/m */
    p->n_max = 10.0;
    p->fade = 0.0;
    p->mode = RT_ISO_TWO_TRACK;
    p->track_width = 1.5;
    p->coherence = RT_COH_AMMON;
    rt_iso8608_class_coherence(road_class, &p->coh_omega_p, &p->coh_p);
    p->coh_a = 1.0;
    p->coh_w = 2.0;
    p->width = 4.0;
    p->dy = 0.05;
    p->lateral_period = 0.0;
}

double rt_iso8608_track_coherence(const rt_iso8608 *p, double n)
{
    switch (p->coherence) {
    case RT_COH_NONE: return 0.0;
    case RT_COH_FULL: return 1.0;
    default: break;
    }
    const double om = 2.0 * M_PI * n;
    return pow(1.0 + pow(om * pow(p->track_width, p->coh_a) / p->coh_omega_p, p->coh_w), -p->coh_p);
}

static double gd_n0(const rt_iso8608 *p)
{
    return p->gd_n0 > 0.0 ? p->gd_n0 : rt_iso8608_class_gd(p->road_class);
}

double rt_iso8608_gd(const rt_iso8608 *p, double n) { return gd_n0(p) * pow(n / 0.1, -p->waviness); }

int rt_iso8608_check(const rt_iso8608 *p, rt_err *e)
{
    if (!p) return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: NULL parameters");
    if (!(p->gd_n0 >= 0.0) || !isfinite(p->gd_n0)) return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: G_d(n0) must be >= 0");
    if (gd_n0(p) <= 0.0)
        return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: class '%c' is not A-H and no G_d(n0) is given",
                          p->road_class ? p->road_class : '?');
    if (!(p->waviness > 0.0 && p->waviness <= 10.0)) return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: waviness must be in (0, 10]");
    if (!isfinite(p->start)) return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: start must be finite");
    if (!(p->length > 0.0) || !isfinite(p->length)) return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: length must be > 0");
    if (!(p->dx > 0.0) || !(p->dx <= 0.5 * p->length))
        return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: dx must be > 0 and at most half the length");
    if (!(p->n_min > 0.0) || !(p->n_max > p->n_min) || !isfinite(p->n_max))
        return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: need 0 < n_min < n_max");
    if (p->n_max > 0.5 / p->dx * (1.0 + 1e-9))
        return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: n_max %g cycles/m is above the Nyquist frequency 1/(2 dx) = %g",
                          p->n_max, 0.5 / p->dx);
    if (!(p->fade >= 0.0) || 2.0 * p->fade > p->length)
        return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: fade length must be in [0, length/2]");
    if ((double)p->length / p->dx > 1e9) return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: length/dx too large");
    if (p->mode == RT_ISO_TWO_TRACK) {
        if (!(p->track_width > 0.0) || !isfinite(p->track_width))
            return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: track width must be > 0");
        if (p->coherence == RT_COH_AMMON &&
            (!(p->coh_omega_p > 0.0) || !(p->coh_p > 0.0) || !(p->coh_w > 0.0) || !isfinite(p->coh_a) ||
             !isfinite(p->coh_omega_p) || !isfinite(p->coh_p) || !isfinite(p->coh_w)))
            return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: coherence parameters omega_p, p, w must be > 0, a finite");
        if (p->coherence != RT_COH_AMMON && p->coherence != RT_COH_NONE && p->coherence != RT_COH_FULL)
            return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: unknown coherence model");
    } else if (p->mode == RT_ISO_GRID) {
        if (!(p->width > 0.0) || !isfinite(p->width) || !(p->dy > 0.0) || !(p->dy <= 0.5 * p->width))
            return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: grid width must be > 0 and dy in (0, width/2]");
        if (!(p->lateral_period >= 0.0) || (p->lateral_period > 0.0 && p->lateral_period < 2.0 * p->width))
            return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: lateral period must be >= 2 x width (or 0 = automatic)");
    } else {
        return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608: unknown mode");
    }
    return ROTYRE_OK;
}

/* ---- seeded generator (xoshiro256**, seeded by splitmix64): no global state ---- */

typedef struct rng {
    uint64_t s[4];
} rng;

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static void rng_seed(rng *r, uint64_t seed)
{
    for (int i = 0; i < 4; ++i) r->s[i] = splitmix64(&seed);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static uint64_t rng_next(rng *r)
{
    uint64_t *s = r->s;
    const uint64_t res = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return res;
}

/* uniform phase in [0, 2 pi) from the top 53 bits */
static double rng_phase(rng *r) { return 2.0 * M_PI * (double)(rng_next(r) >> 11) * 0x1.0p-53; }

/* Smallest n' >= n whose prime factors are 2, 3, 5, 7 (fast FFTW sizes). */
static size_t fft_size(size_t n)
{
    for (size_t m = n < 2 ? 2 : n;; ++m) {
        size_t q = m;
        const size_t f[4] = {2, 3, 5, 7};
        for (int i = 0; i < 4; ++i)
            while (q % f[i] == 0) q /= f[i];
        if (q == 1) return m;
    }
}

static double fade_factor(const rt_iso8608 *p, double xr, double len)
{
    if (p->fade <= 0.0) return 1.0;
    double d = fmin(xr, len - xr);
    return d >= p->fade ? 1.0 : 0.5 - 0.5 * cos(M_PI * fmax(d, 0.0) / p->fade);
}

static int synth_two_track(const rt_iso8608 *p, rt_grid *g, double rms[2], rt_err *e)
{
    const int nx = g->nx;
    size_t N = fft_size((size_t)fmax((double)nx, ceil(1.0 / (p->n_min * p->dx))));
    const size_t nf = N / 2 + 1;
    fftw_complex *ZL = fftw_malloc(nf * sizeof *ZL), *ZR = fftw_malloc(nf * sizeof *ZR);
    double *zl = fftw_malloc(N * sizeof *zl), *zr = fftw_malloc(N * sizeof *zr);
    fftw_plan plan = NULL;
    rt_fftw_planner_safe(); /* tyres may be initialised on several threads */
    if (ZL && ZR && zl && zr) plan = fftw_plan_dft_c2r_1d((int)N, ZL, zl, FFTW_ESTIMATE);
    if (!plan) {
        fftw_free(ZL), fftw_free(ZR), fftw_free(zl), fftw_free(zr);
        return rt_err_set(e, ROTYRE_E_NOMEM, "ISO 8608: out of memory for an FFT of %zu points", N);
    }
    rng r;
    rng_seed(&r, p->seed);
    const double dn = 1.0 / ((double)N * p->dx), G0 = gd_n0(p);
    for (size_t k = 0; k < nf; ++k) {
        ZL[k][0] = ZL[k][1] = ZR[k][0] = ZR[k][1] = 0.0;
        if (k == 0 || 2 * k == N) continue; /* no mean, no Nyquist line */
        const double phi = rng_phase(&r), psi = rng_phase(&r), n = (double)k * dn;
        if (n < p->n_min || n > p->n_max) continue;
        const double half_a = 0.5 * sqrt(2.0 * G0 * pow(n / ISO_N0, -p->waviness) * dn);
        const double rho = sqrt(fmin(fmax(rt_iso8608_track_coherence(p, n), 0.0), 1.0));
        const double q = sqrt(1.0 - rho * rho);
        ZL[k][0] = half_a * cos(phi), ZL[k][1] = half_a * sin(phi);
        ZR[k][0] = half_a * (rho * cos(phi) + q * cos(psi));
        ZR[k][1] = half_a * (rho * sin(phi) + q * sin(psi));
    }
    fftw_execute_dft_c2r(plan, ZL, zl);
    fftw_execute_dft_c2r(plan, ZR, zr);
    const double len = (double)(nx - 1) * p->dx;
    double s0 = 0.0, s1 = 0.0;
    for (int j = 0; j < nx; ++j) {
        const double f = fade_factor(p, j * p->dx, len);
        g->z[j] = f * zr[j];            /* row 0: y = -b/2, the right track */
        g->z[nx + j] = f * zl[j];       /* row 1: y = +b/2, the left track */
        s0 += g->z[nx + j] * g->z[nx + j];
        s1 += g->z[j] * g->z[j];
    }
    rms[0] = sqrt(s0 / nx); /* left */
    rms[1] = sqrt(s1 / nx); /* right */
    fftw_destroy_plan(plan);
    fftw_free(ZL), fftw_free(ZR), fftw_free(zl), fftw_free(zr);
    return ROTYRE_OK;
}

static int synth_grid(const rt_iso8608 *p, rt_grid *g, double rms[2], rt_err *e)
{
    const int nx = g->nx, ny = g->ny;
    const double P = p->lateral_period > 0.0 ? p->lateral_period : fmax(2.0 * p->width, 8.0);
    const size_t Nx = fft_size((size_t)fmax((double)nx, ceil(1.0 / (p->n_min * p->dx))));
    const size_t Ny = fft_size((size_t)fmax(2.0 * ny, ceil(P / p->dy)));
    if (Nx * Ny > ISO_MAX_FFT)
        return rt_err_set(e, ROTYRE_E_ARG, "ISO 8608 grid: a %zu x %zu FFT is too large (limit %zu points); "
                          "increase DX/DY or reduce LENGTH/WIDTH", Nx, Ny, ISO_MAX_FFT);
    const size_t nfx = Nx / 2 + 1;
    fftw_complex *Z = fftw_malloc(Ny * nfx * sizeof *Z);
    double *out = fftw_malloc(Ny * Nx * sizeof *out), *wt = malloc(Ny * sizeof *wt);
    fftw_plan plan = NULL;
    /* rows = lateral index (two-sided m), columns = longitudinal (one-sided n) */
    rt_fftw_planner_safe();
    if (Z && out && wt) plan = fftw_plan_dft_c2r_2d((int)Ny, (int)Nx, Z, out, FFTW_ESTIMATE);
    if (!plan) {
        fftw_free(Z), fftw_free(out), free(wt);
        return rt_err_set(e, ROTYRE_E_NOMEM, "ISO 8608 grid: out of memory for a %zu x %zu FFT", Nx, Ny);
    }
    memset(Z, 0, Ny * nfx * sizeof *Z);
    rng r;
    rng_seed(&r, p->seed);
    const double dn = 1.0 / ((double)Nx * p->dx), dm = 1.0 / ((double)Ny * p->dy), G0 = gd_n0(p);
    const double ex = -0.5 * (p->waviness + 1.0);
    for (size_t k = 1; k < nfx; ++k) {
        if (2 * k == Nx) continue;
        const double n = (double)k * dn;
        if (n < p->n_min || n > p->n_max) continue;
        double S = 0.0;
        for (size_t l = 0; l < Ny; ++l) {
            const double m = (double)(l <= Ny / 2 ? (long)l : (long)l - (long)Ny) * dm;
            wt[l] = pow(n * n + m * m, ex);
            S += wt[l];
        }
        const double line = 2.0 * G0 * pow(n / ISO_N0, -p->waviness) * dn; /* A^2 of the whole cut */
        for (size_t l = 0; l < Ny; ++l) {
            const double half_a = 0.5 * sqrt(line * wt[l] / S), phi = rng_phase(&r);
            Z[l * nfx + k][0] = half_a * cos(phi);
            Z[l * nfx + k][1] = half_a * sin(phi);
        }
    }
    fftw_execute(plan);
    const double len = (double)(nx - 1) * p->dx;
    double s = 0.0;
    for (int iy = 0; iy < ny; ++iy)
        for (int j = 0; j < nx; ++j) {
            const double v = fade_factor(p, j * p->dx, len) * out[(size_t)iy * Nx + (size_t)j];
            g->z[(size_t)iy * (size_t)nx + (size_t)j] = v;
            s += v * v;
        }
    rms[0] = rms[1] = sqrt(s / ((double)nx * ny));
    fftw_destroy_plan(plan);
    fftw_free(Z), fftw_free(out), free(wt);
    return ROTYRE_OK;
}

int rt_iso8608_synth(const rt_iso8608 *p, rt_grid **out, double rms[2], rt_err *e)
{
    *out = NULL;
    int st = rt_iso8608_check(p, e);
    if (st) return st;
    const int nx = (int)llround(p->length / p->dx) + 1;
    rt_grid *g;
    if (p->mode == RT_ISO_TWO_TRACK) {
        st = rt_grid_new(nx, 2, p->start, -0.5 * p->track_width, p->dx, p->track_width, &g, e);
    } else {
        const int ny = (int)llround(p->width / p->dy) + 1;
        st = rt_grid_new(nx, ny, p->start, -0.5 * (ny - 1) * p->dy, p->dx, p->dy, &g, e);
    }
    if (st) return rt_err_prefix(e, st, "ISO 8608");
    st = p->mode == RT_ISO_TWO_TRACK ? synth_two_track(p, g, rms, e) : synth_grid(p, g, rms, e);
    if (st) {
        rt_grid_free(g);
        return st;
    }
    *out = g;
    return ROTYRE_OK;
}

int rt_surf_iso8608(rt_surface *s, const rt_iso8608 *p, rt_err *e)
{
    rt_grid *g;
    double rms[2];
    int st = rt_iso8608_synth(p, &g, rms, e);
    if (st) return st;
    s->kind = RT_ROAD_ISO8608;
    s->grid = g;
    s->iso = *p;
    s->iso_rms[0] = rms[0];
    s->iso_rms[1] = rms[1];
    return ROTYRE_OK;
}
