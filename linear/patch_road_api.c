/*
 * The road patch of the public linear model (include/rotyre/rotyre.h, docs/theory.md §18.4):
 * patch inputs from a road, lane transfers, the spectrum of a road record and the PSD on an
 * ISO 8608 road, all on linear/patch_road.c.
 */
#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "libguard.h"
#include "linear_handle.h"
#include "patch_road.h"
#include "road.h"

int rotyre_linear_patch_input(const rotyre_linear *m, int i, int j)
{
    if (!m || !m->have || i < 0 || j < 0 || i >= m->info.patch_nx || j >= m->info.patch_ny) return -1;
    char name[48];
    snprintf(name, sizeof name, "patch_%d_%d", i, j);
    return rotyre_linear_input_index(m, name);
}

/* the model's lanes, or an error that says why there are none */
static int lanes_of(rotyre_linear *m, rt_patch_lanes *L, const char *where)
{
    rt_err *e = &m->obj.err;
    if (!m->have) return rt_err_set(e, ROTYRE_E_STATE, "%s: no model", where);
    *L = (rt_patch_lanes){m->info.patch_nx, m->info.patch_ny, m->info.patch_dx, m->info.patch_dy, m->info.speed};
    if (L->nx < 1 || L->ny < 1)
        return rt_err_set(e, ROTYRE_E_STATE, "%s: the model has no road patch (rotyre linearise --patch NXxNY)", where);
    for (int j = 0; j < L->ny; ++j)
        for (int i = 0; i < L->nx; ++i)
            if (rotyre_linear_patch_input(m, i, j) < 0)
                return rt_err_set(e, ROTYRE_E_STATE, "%s: patch input patch_%d_%d missing", where, i, j);
    if (!(L->speed > 0))
        return rt_err_set(e, ROTYRE_E_STATE, "%s: the model is standing (speed %g m/s): no phase delays", where,
                          L->speed);
    return ROTYRE_OK;
}

int rotyre_linear_patch_road(rotyre_linear *m, const rotyre_road *road, double s0, double y0, double dt, long nsteps,
                             double *u)
{
    if (!m || !road || !u || nsteps < 1 || !(dt > 0) || !isfinite(s0) || !isfinite(y0)) return ROTYRE_E_ARG;
    rt_patch_lanes L;
    int st = lanes_of(m, &L, "rotyre_linear_patch_road");
    if (st) return st;
    st = rt_patch_road_heights(road, &L, s0, y0, dt, nsteps, u, &m->obj.err);
    return st ? rt_err_prefix(&m->obj.err, st, "rotyre_linear_patch_road") : ROTYRE_OK;
}

/* G of every output to the patch inputs at nf frequencies, as patch_road.h wants it */
static int patch_columns(rotyre_linear *m, const rotyre_tf_opts *opts, const rt_patch_lanes *L, int nf,
                         const double *f, double complex *Gp, rotyre_tf_stats *stats)
{
    const int nu = m->sys.nu, ny = m->sys.ny, np = L->nx * L->ny;
    double *Gre = malloc((size_t)nf * nu * ny * sizeof *Gre), *Gim = malloc((size_t)nf * nu * ny * sizeof *Gim);
    if (!Gre || !Gim) {
        free(Gre), free(Gim);
        return rt_err_set(&m->obj.err, ROTYRE_E_NOMEM, "lane transfers: out of memory for %d frequencies", nf);
    }
    const int st = rotyre_linear_tf(m, opts, nf, f, Gre, Gim, stats);
    for (int k = 0; !st && k < nf; ++k)
        for (int q = 0; q < ny; ++q)
            for (int j = 0; j < L->ny; ++j)
                for (int i = 0; i < L->nx; ++i) {
                    const size_t in = (size_t)rotyre_linear_patch_input(m, i, j);
                    const size_t g = ((size_t)k * nu + in) * ny + q;
                    Gp[((size_t)k * ny + q) * np + i + L->nx * j] = Gre[g] + I * Gim[g];
                }
    free(Gre), free(Gim);
    return st;
}

int rotyre_linear_lane_tf(rotyre_linear *m, const rotyre_tf_opts *opts, int nf, const double *f_hz, double *H_re,
                          double *H_im, rotyre_tf_stats *stats)
{
    if (!m || nf < 1 || !f_hz || !H_re || !H_im) return ROTYRE_E_ARG;
    rt_patch_lanes L;
    int st = lanes_of(m, &L, "rotyre_linear_lane_tf");
    if (st) return st;
    const int ny = m->sys.ny, np = L.nx * L.ny;
    double complex *Gp = malloc((size_t)nf * ny * np * sizeof *Gp), *H = malloc((size_t)nf * ny * L.ny * sizeof *H);
    if (!Gp || !H) st = rt_err_set(&m->obj.err, ROTYRE_E_NOMEM, "rotyre_linear_lane_tf: out of memory");
    if (!st) st = patch_columns(m, opts, &L, nf, f_hz, Gp, stats);
    if (!st) {
        rt_patch_lane_tf(&L, nf, f_hz, ny, Gp, H);
        for (size_t q = 0; q < (size_t)nf * ny * L.ny; ++q) H_re[q] = creal(H[q]), H_im[q] = cimag(H[q]);
    }
    free(Gp), free(H);
    return st;
}

int rotyre_linear_road_spectrum(rotyre_linear *m, const rotyre_tf_opts *opts, const rotyre_road *road, double s0,
                                double y0, double dt, long nsteps, long pad, int nfreq, double *Y_re, double *Y_im)
{
    if (!m || !road || !Y_re || !Y_im || nsteps < 2 || pad < 0 || !(dt > 0) || nfreq < 1) return ROTYRE_E_ARG;
    rt_err *e = &m->obj.err;
    rt_patch_lanes L;
    int st = lanes_of(m, &L, "rotyre_linear_road_spectrum");
    if (st) return st;
    const long N = nsteps + pad;
    if (nfreq > N / 2 + 1)
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_linear_road_spectrum: %d frequencies, a record of %ld has %ld", nfreq,
                          N, N / 2 + 1);
    const int ny = m->sys.ny;
    double *z = malloc((size_t)nsteps * L.ny * sizeof *z), *lane = fftw_alloc_real((size_t)N);
    fftw_complex *Z = fftw_alloc_complex((size_t)(N / 2 + 1) * L.ny);
    double *f = malloc((size_t)nfreq * sizeof *f);
    double *Hre = malloc((size_t)nfreq * ny * L.ny * sizeof *Hre), *Him = malloc((size_t)nfreq * ny * L.ny * sizeof *Him);
    fftw_plan plan = NULL;
    if (!z || !lane || !Z || !f || !Hre || !Him) {
        st = rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_linear_road_spectrum: out of memory for %ld samples", N);
        goto done;
    }
    if ((st = rt_patch_lane_signals(road, &L, s0, y0, dt, nsteps, z, e))) goto done;
    rt_fftw_planner_safe();
    plan = fftw_plan_dft_r2c_1d((int)N, lane, Z, FFTW_ESTIMATE);
    if (!plan) {
        st = rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_linear_road_spectrum: no FFT plan for %ld samples", N);
        goto done;
    }
    for (int j = 0; j < L.ny; ++j) {
        for (long k = 0; k < N; ++k) lane[k] = k < nsteps ? z[(size_t)k * L.ny + j] : 0.0;
        fftw_execute_dft_r2c(plan, lane, Z + (size_t)j * (N / 2 + 1));
    }
    /* the lane transfers at the DFT's frequencies in one call (a modal G builds its modes once);
       only when s = 0 is a pole (a standing model) again without f = 0, whose Y then stays 0 */
    for (int k = 0; k < nfreq; ++k) f[k] = k / (N * dt);
    for (int q = 0; q < nfreq * ny; ++q) Y_re[q] = Y_im[q] = 0.0;
    int k0 = 0;
    const rt_err keep = *e;
    st = rotyre_linear_lane_tf(m, opts, nfreq, f, Hre, Him, NULL);
    if (st && nfreq > 1) {
        *e = keep, k0 = 1;
        st = rotyre_linear_lane_tf(m, opts, nfreq - 1, f + 1, Hre, Him, NULL);
    }
    if (st) goto done;
    for (int k = k0; k < nfreq; ++k)
        for (int q = 0; q < ny; ++q) {
            double complex y = 0;
            for (int j = 0; j < L.ny; ++j) {
                const size_t h = ((size_t)(k - k0) * ny + q) * L.ny + j;
                y += (Hre[h] + I * Him[h]) * Z[(size_t)j * (N / 2 + 1) + k];
            }
            Y_re[(size_t)k * ny + q] = creal(y), Y_im[(size_t)k * ny + q] = cimag(y);
        }
done:
    if (plan) fftw_destroy_plan(plan);
    free(z), fftw_free(lane), fftw_free(Z), free(f), free(Hre), free(Him);
    return st ? rt_err_prefix(e, st, "rotyre_linear_road_spectrum") : ROTYRE_OK;
}

int rotyre_linear_road_psd(rotyre_linear *m, const rotyre_tf_opts *opts, const rotyre_road *road, int nf,
                           const double *f_hz, double *S)
{
    if (!m || !road || nf < 1 || !f_hz || !S) return ROTYRE_E_ARG;
    rt_err *e = &m->obj.err;
    rt_patch_lanes L;
    int st = lanes_of(m, &L, "rotyre_linear_road_psd");
    if (st) return st;
    const rt_iso8608 *iso = rt_road_iso8608_params(road);
    if (!iso)
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_linear_road_psd: the road is %s, not ISO 8608",
                          rt_road_kind_name(rt_road_get_kind(road)));
    const int ny = m->sys.ny;
    double *Hre = malloc((size_t)nf * ny * L.ny * sizeof *Hre), *Him = malloc((size_t)nf * ny * L.ny * sizeof *Him);
    double complex *H = malloc((size_t)nf * ny * L.ny * sizeof *H);
    if (!Hre || !Him || !H) st = rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_linear_road_psd: out of memory");
    if (!st) st = rotyre_linear_lane_tf(m, opts, nf, f_hz, Hre, Him, NULL);
    if (!st) {
        for (size_t q = 0; q < (size_t)nf * ny * L.ny; ++q) H[q] = Hre[q] + I * Him[q];
        st = rt_patch_road_psd(&L, iso, nf, f_hz, ny, H, S, e);
    }
    free(Hre), free(Him), free(H);
    return st ? rt_err_prefix(e, st, "rotyre_linear_road_psd") : ROTYRE_OK;
}
