/*
 * The linear state-space model of the tyre (docs/theory.md §17), deviations from the steady
 * state:  dx/dt = A x + B u + Bp du/dt,   y = C x + D u + Dp du/dt
 * (Bp, Dp are the paper's B', D'), so  G(s) = C (sI - A)^-1 (B + s Bp) + D + s Dp.
 * Matrices real sparse CSC with 0-based int64 indices, row indices increasing per column.
 */
#ifndef RT_LTI_H
#define RT_LTI_H

#include <stdint.h>

#include "rt_error.h"

typedef struct rt_csc {
    int nrows, ncols;
    int64_t *p;   /* ncols + 1 */
    int64_t *i;   /* p[ncols] */
    double *x;
} rt_csc;

typedef struct rt_lti {
    int nx, nu, ny;
    rt_csc A, B, Bp, C, D, Dp; /* nx x nx, nx x nu, nx x nu, ny x nx, ny x nu, ny x nu */
} rt_lti;

/** An empty nrows x ncols matrix with room for nnz entries (p[] zeroed). */
int rt_csc_alloc(rt_csc *m, int nrows, int ncols, int64_t nnz, rt_err *e);
void rt_csc_free(rt_csc *m);
/** y += alpha M x (dense x, y). */
void rt_csc_gemv(const rt_csc *m, double alpha, const double *x, double *y);
/** y += alpha M^T x. */
void rt_csc_gemv_t(const rt_csc *m, double alpha, const double *x, double *y);
/** From dense column-major data, keeping |a| > drop (drop = 0: every nonzero). */
int rt_csc_from_dense(rt_csc *m, int nrows, int ncols, const double *a, double drop, rt_err *e);

void rt_lti_free(rt_lti *s);
/** Sizes consistent, indices in range and increasing per column; ROTYRE_E_ARG with why. */
int rt_lti_check(const rt_lti *s, rt_err *e);

#endif
