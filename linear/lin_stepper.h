/*
 * The linear model stepped by a host (docs/theory.md §18.8): the host calls at times of its
 * own choosing, may repeat a step (rejected) and evaluates at the same time with other inputs
 * (differencing); the linear simulation (linsim.h) runs on a fixed grid t0 + k h with one LU.
 *
 * The input between two host samples is their linear interpolant, so each grid point inside
 * a host step gets its input from the step's two ends; a grid point beyond the last host time
 * is not accepted. The output at a host time t between grid points k and k + 1 is
 *     y(t) = Herm(C z_k, C z'_k; C z_{k+1}, C z'_{k+1}; theta) + (D + C Bp) u(t) + Dp v(theta),
 * theta = (t - t_k) / h, with the step to k + 1 taken tentatively on the host step's slope
 * continued: the state interpolated (cubic Hermite), the direct part of u(t) exact. On the grid
 * (theta = 0) this is exactly rt_linsim_run's output.
 *
 * Accepted: the state at the last grid point not after the accepted host time, and that host
 * sample. advance integrates from it every time (a rejected step costs nothing to undo).
 *
 * A modal simulation (rt_linsim_create_modal) needs no grid: each host step is integrated
 * exactly for its input linear over the step, whatever its length.
 */
#ifndef RT_LIN_STEPPER_H
#define RT_LIN_STEPPER_H

#include <stdint.h>

#include "linsim.h"

/* one host time: its grid state and what the output there is interpolated from */
typedef struct rt_lin_point {
    double t, theta;
    int64_t k;                 /* grid index of S */
    rt_linsim_state S;         /* at t0 + k h */
    double *u;                 /* nu: the host's input at t */
    double *cz0, *czd0, *cz1, *czd1; /* ny: C z, C z' at k and (tentatively) k + 1 */
    double *v0, *v1;           /* nu: du/dt of the derivative recursion at k and k + 1 */
} rt_lin_point;

typedef struct rt_lin_stepper {
    rt_linsim *sim;            /* owned */
    int nx, nu, ny;
    double h, t0;
    rt_lin_point pt[2];        /* accepted and pending (swapped on accept) */
    int acc, pending;          /* index of the accepted point; a pending result exists */
    int modal;                 /* a modal simulation: no grid, each host step integrated exactly */
    rt_linsim_state work;      /* the tentative step */
    double *ug;                /* nu */
    int64_t steps;             /* grid steps taken (tentative ones too) */
} rt_lin_stepper;

/**
 * Start at t0 with the input u0 and the state x0 (NULL: 0; an equilibrium at u0: A x0 = -B u0),
 * at rest (dx/dt = du/dt = 0). Takes sim (freed with the stepper, also on failure).
 */
int rt_lin_stepper_start(rt_lin_stepper *ls, rt_linsim *sim, double t0, const double *u0, const double *x0,
                         rt_err *e);
void rt_lin_stepper_free(rt_lin_stepper *ls);

/** From the accepted state to t >= its time, the input reaching u at t: pending; y (ny) there. */
int rt_lin_stepper_advance(rt_lin_stepper *ls, double t, const double *u, double *y, rt_err *e);

/**
 * Outputs of the current (pending, else accepted) point with the input u instead and its rate
 * changed by dv (NULL: unchanged), the state x held: y(u_cur) + D (u - u_cur) + Dp dv. No change.
 */
void rt_lin_stepper_evaluate(const rt_lin_stepper *ls, const double *u, const double *dv, double *y);

/** The pending point becomes the accepted one (no-op without one). */
void rt_lin_stepper_accept(rt_lin_stepper *ls);

/** Time of the accepted point; of the current one (pending, else accepted). */
double rt_lin_stepper_time(const rt_lin_stepper *ls);
double rt_lin_stepper_current_time(const rt_lin_stepper *ls);


#endif
