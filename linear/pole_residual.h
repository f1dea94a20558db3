/*
 * A residual with fixed poles (docs/theory.md §17.2.3): what the modes left out of a modal model
 * add to G, written as
 *
 *     R(s) = R0 + s R1 + sum_j [ C_j / (s - p_j) + conj(C_j) / (s - conj(p_j)) ]
 *
 * with poles p_j = -decay + i 2 pi (j + 1/2) f_span / npole, fixed in advance, and the real
 * R0, R1 (ny x nu) and complex C_j (ny x nu) fitted by linear least squares to samples of the
 * residual on the imaginary axis. Unlike the dynamic residual's polynomial in s^2, every term
 * is a stable proper system, so the residual runs in the time domain: R0 as a D, R1 as a D', and
 * each pole as one first-order complex state per output (linear/linsim.h). The poles stand for
 * the heavily damped transported tread and bristle families beyond the modal strip (real parts
 * -600 to -1100 1/s, theory §16).
 */
#ifndef RT_POLE_RESIDUAL_H
#define RT_POLE_RESIDUAL_H

#include <complex.h>

#include "rt_error.h"

/** Most pole pairs. */
#define RT_POLE_RESIDUAL_MAX 32

typedef struct rt_pole_residual {
    int npole, ny, nu;
    double complex *pole; /* npole, Im > 0 (each stands with its conjugate) */
    double *r0, *r1;      /* ny x nu, column-major */
    double complex *c;    /* ny x nu per pole */
} rt_pole_residual;

/** Poles p_j = -decay + i 2 pi (j + 1/2) f_span_hz / npole, j < npole. */
void rt_pole_residual_poles(int npole, double decay, double f_span_hz, double complex *pole);

/**
 * Fit R0, R1 and the C_j at the npole given poles to nf samples R_k = R(i 2 pi f_hz[k]) (nf
 * blocks of ny x nu, column-major): for each entry, the least-squares solution of the 2 nf real
 * equations in its 2 + 2 npole real unknowns (LAPACK dgels, columns scaled to unit norm). Needs
 * 2 nf >= 2 + 2 npole and finite samples. pr is allocated (rt_pole_residual_free).
 */
int rt_pole_residual_fit(rt_pole_residual *pr, int npole, const double complex *pole, int ny, int nu, int nf,
                         const double *f_hz, const double complex *R, rt_err *e);

/** G += R(s) (ny x nu, column-major); s must not be a pole. */
void rt_pole_residual_add(const rt_pole_residual *pr, double complex s, double complex *G);

void rt_pole_residual_free(rt_pole_residual *pr);

#endif
