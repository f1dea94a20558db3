/*
 * Periodic circumferential difference operators for the Eulerian description
 * (docs/theory.md §15): d/dtheta on a closed line of n equally spaced samples, spacing
 * h = 2 pi / n [rad], as a 5-point stencil over offsets -2..+2.
 *
 *  CENTRAL4  (-f[i+2] + 8 f[i+1] - 8 f[i-1] + f[i-2]) / (12 h): 4th order, no numerical
 *            damping; positions and velocities.
 *  UPWIND3   3rd order, biased against the flow: for a flow towards increasing theta
 *            (spin > 0) (2 f[i+1] + 3 f[i] - 6 f[i-1] + f[i-2]) / (6 h), mirrored for spin < 0;
 *            internal-state fields with fronts (bristles entering the contact patch).
 */
#ifndef RT_CIRC_DIFF_H
#define RT_CIRC_DIFF_H

typedef enum rt_cdiff_kind { RT_CDIFF_CENTRAL4 = 0, RT_CDIFF_UPWIND3 = 1 } rt_cdiff_kind;

/** Stencil weights w[k + 2] for offsets k = -2..2, to be divided by h; flow_sign = sign of the spin. */
void rt_cdiff_stencil(rt_cdiff_kind kind, int flow_sign, double w[5]);

/**
 * The operator's symbol at the scaled wavenumber kh = n_harm h: D exp(i k theta) =
 * (re + i im) / h exp(i k theta), exact: re = 0, im = kh. Dispersion is im / kh - 1; UPWIND3
 * has re = (1 - cos kh)^2 / 3 >= 0 for its flow direction, so the transport term -Omega0 D damps.
 */
void rt_cdiff_symbol(rt_cdiff_kind kind, int flow_sign, double kh, double *re, double *im);

/**
 * out[i * out_stride] += scale * (D in)[i] for the periodic line in[i * in_stride],
 * i = 0..n-1 (n >= 5), spacing h.
 */
void rt_cdiff_apply(rt_cdiff_kind kind, int flow_sign, int n, double h, const double *in, int in_stride, double *out,
                    int out_stride, double scale);

#endif
