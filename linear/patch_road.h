/*
 * The phase-delayed road patch (docs/theory.md §18.4): how a road
 * reaches the linear model's patch inputs when the tyre rolls at speed v.
 *
 * The patch points are fixed under the carrier, point (i, j) at a_i = (i - (nx-1)/2) dx along
 * the heading and b_j = (j - (ny-1)/2) dy across; the road moves under them at -v, so the
 * point sees the road at s = s0 + a_i + v t. Point i = nx-1 is the leading edge: lane j's
 * signal is Z_j(t) = road(s0 + a_{nx-1} + v t, y0 + b_j), and point i sees it delayed by
 * tau_i = (nx-1-i) dx / v:  u_ij(t) = Z_j(t - tau_i). In the frequency domain the delay is the
 * factor exp(-i w tau_i), so lane j's transfer to an output is
 *     H_j(i w) = sum_i G_(ij)(i w) exp(-i w tau_i),
 * the spectrum of a road's response Y(w) = sum_j H_j(i w) Z_j(w), and from lane spectra
 * S_jl(w) the output PSD S_y(w) = sum_jl H_j S_jl conj(H_l).
 */
#ifndef RT_PATCH_ROAD_H
#define RT_PATCH_ROAD_H

#include <complex.h>

#include "road.h"
#include "rt_error.h"

typedef struct rt_patch_lanes {
    int nx, ny;     /* points along the heading and across (lanes) */
    double dx, dy;  /* grid steps [m] */
    double speed;   /* road speed under the carrier [m/s] (> 0) */
} rt_patch_lanes;

/** Delay of point i behind the leading edge [s]. */
double rt_patch_delay(const rt_patch_lanes *L, int i);

/**
 * The patch heights over time from a road: u[k np + i + nx j] (np = nx ny) = road height at
 * (s0 + a_i + v t_k, y0 + b_j), t_k = k dt, k < nsteps, road time 0 (a moving ground body is
 * not followed). Each point samples the road itself, so the delays are exact. Errors: a point
 * off a road whose border mode says "error" (with the point and time).
 */
int rt_patch_road_heights(const rt_road *road, const rt_patch_lanes *L, double s0, double y0, double dt, long nsteps,
                          double *u, rt_err *e);

/** Lane j's leading-edge signal Z_j(t_k) (nsteps x ny, z[k ny + j]). */
int rt_patch_lane_signals(const rt_road *road, const rt_patch_lanes *L, double s0, double y0, double dt, long nsteps,
                          double *z, rt_err *e);

/**
 * Lane transfers from the patch columns of G: Gp[(k nout + q) np + p] = G of output q to patch
 * input p = i + nx j at f[k]; H[(k nout + q) ny + j] = sum_i Gp(i + nx j) exp(-i 2 pi f_k tau_i).
 */
void rt_patch_lane_tf(const rt_patch_lanes *L, int nf, const double *f, int nout, const double complex *Gp,
                      double complex *H);

/**
 * The output PSD of an ISO 8608 road at the lanes (one-sided, [output unit^2 / Hz]):
 * S[k nout + q] = sum_jl H_qj S_jl conj(H_ql) at f[k], with the temporal road PSD
 * G_d(n) / v at n = f / v and the lanes' cross-spectra sqrt(coh(n, |b_j - b_l|)) G_d(n) / v
 * (the road model's lateral coherence at that separation; real: no lateral phase). Frequencies
 * whose n lies outside the road's synthesised band [n_min, n_max] get S = 0.
 */
int rt_patch_road_psd(const rt_patch_lanes *L, const rt_iso8608 *road, int nf, const double *f, int nout,
                      const double complex *H, double *S, rt_err *e);

#endif
