/* The phase-delayed road patch (patch_road.h, docs/theory.md §18.4). */
#include "patch_road.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"

double rt_patch_delay(const rt_patch_lanes *L, int i) { return (L->nx - 1 - i) * L->dx / L->speed; }

static double along(const rt_patch_lanes *L, int i) { return (i - 0.5 * (L->nx - 1)) * L->dx; }
static double across(const rt_patch_lanes *L, int j) { return (j - 0.5 * (L->ny - 1)) * L->dy; }

static int check_lanes(const rt_patch_lanes *L, rt_err *e)
{
    if (!L || L->nx < 1 || L->ny < 1)
        return rt_err_set(e, ROTYRE_E_ARG, "patch road: the model has no road patch (rotyre linearise --patch)");
    if (!(L->speed > 0) || !isfinite(L->speed))
        return rt_err_set(e, ROTYRE_E_ARG, "patch road: speed %g m/s; the phase delays need a rolling tyre (> 0)",
                          L->speed);
    if (!(L->dx > 0) || !(L->dy >= 0)) return rt_err_set(e, ROTYRE_E_ARG, "patch road: grid steps %g, %g m", L->dx, L->dy);
    return ROTYRE_OK;
}

/* height of the road at (s, y), hint per query point */
static int height(const rt_road *road, double s, double y, double t, rt_road_hint *hint, double *z, rt_err *e)
{
    rt_road_sample smp;
    const int st = rt_road_sample_at(road, 0.0, s, y, hint, &smp);
    if (st < 0 || !isfinite(smp.z))
        return rt_err_set(e, st < 0 ? st : ROTYRE_E_INPUT, "patch road: no road height at (%g, %g) m (t = %g s): off the road",
                          s, y, t);
    *z = smp.z;
    return ROTYRE_OK;
}

int rt_patch_road_heights(const rt_road *road, const rt_patch_lanes *L, double s0, double y0, double dt, long nsteps,
                          double *u, rt_err *e)
{
    int st = check_lanes(L, e);
    if (st) return st;
    const int np = L->nx * L->ny;
    rt_road_hint *hint = calloc((size_t)np, sizeof *hint);
    if (!hint) return rt_err_set(e, ROTYRE_E_NOMEM, "patch road: out of memory");
    for (long k = 0; k < nsteps && !st; ++k)
        for (int j = 0; j < L->ny && !st; ++j)
            for (int i = 0; i < L->nx && !st; ++i) {
                const int p = i + L->nx * j;
                st = height(road, s0 + along(L, i) + L->speed * k * dt, y0 + across(L, j), k * dt, &hint[p],
                            &u[(size_t)k * np + p], e);
            }
    free(hint);
    return st;
}

int rt_patch_lane_signals(const rt_road *road, const rt_patch_lanes *L, double s0, double y0, double dt, long nsteps,
                          double *z, rt_err *e)
{
    int st = check_lanes(L, e);
    if (st) return st;
    rt_road_hint *hint = calloc((size_t)L->ny, sizeof *hint);
    if (!hint) return rt_err_set(e, ROTYRE_E_NOMEM, "patch road: out of memory");
    const double lead = along(L, L->nx - 1);
    for (long k = 0; k < nsteps && !st; ++k)
        for (int j = 0; j < L->ny && !st; ++j)
            st = height(road, s0 + lead + L->speed * k * dt, y0 + across(L, j), k * dt, &hint[j], &z[(size_t)k * L->ny + j],
                        e);
    free(hint);
    return st;
}

void rt_patch_lane_tf(const rt_patch_lanes *L, int nf, const double *f, int nout, const double complex *Gp,
                      double complex *H)
{
    const int np = L->nx * L->ny;
    for (int k = 0; k < nf; ++k)
        for (int q = 0; q < nout; ++q)
            for (int j = 0; j < L->ny; ++j) {
                double complex h = 0;
                for (int i = 0; i < L->nx; ++i)
                    h += Gp[((size_t)k * nout + q) * np + i + L->nx * j] * cexp(-I * 2.0 * M_PI * f[k] * rt_patch_delay(L, i));
                H[((size_t)k * nout + q) * L->ny + j] = h;
            }
}

int rt_patch_road_psd(const rt_patch_lanes *L, const rt_iso8608 *road, int nf, const double *f, int nout,
                      const double complex *H, double *S, rt_err *e)
{
    int st = check_lanes(L, e);
    if (st) return st;
    if (!road) return rt_err_set(e, ROTYRE_E_ARG, "patch road PSD: no road");
    rt_iso8608 sep = *road; /* the coherence at each lane separation */
    for (int k = 0; k < nf; ++k) {
        const double n = f[k] / L->speed;
        for (int q = 0; q < nout; ++q) S[(size_t)k * nout + q] = 0.0;
        if (!(n >= road->n_min && n <= road->n_max) || !(n > 0)) continue;
        const double gt = rt_iso8608_gd(road, n) / L->speed; /* [m^2 / Hz] */
        for (int q = 0; q < nout; ++q) {
            const double complex *h = &H[((size_t)k * nout + q) * L->ny];
            double s = 0.0;
            for (int j = 0; j < L->ny; ++j)
                for (int l = 0; l < L->ny; ++l) {
                    sep.track_width = fabs(across(L, j) - across(L, l));
                    const double c = j == l ? 1.0 : sqrt(rt_iso8608_track_coherence(&sep, n));
                    s += creal(h[j] * c * conj(h[l]));
                }
            S[(size_t)k * nout + q] = s * gt;
        }
    }
    return ROTYRE_OK;
}
