/*
 * Steady states of the Eulerian description (docs/theory.md §15.3): F(y) = 0 for the
 * Eulerian right-hand side of linear/eulerian.h by Newton with the Eulerian Jacobian and KLU.
 */
#ifndef RT_STEADY_H
#define RT_STEADY_H

#include "eulerian.h"

typedef struct rt_steady_opts {
    double tol;            /* relative residual (rt_euler_relative_residual) to reach; default 1e-10 */
    int maxit;             /* Newton iterations per continuation step; default 30 */
    int freeze_friction;   /* keep the inner-friction states as they are (see rt_steady_solve) */
    int freeze_bristles;   /* keep the bristle states as they are (at rest: no slip, no transport) */
    int freeze_rim;        /* keep the rim states (free rim at rest: the spin is 0 by symmetry) */
} rt_steady_opts;

typedef struct rt_steady_report {
    double residual;       /* relative residual reached (largest block, frozen blocks included) */
    double block[4];       /* per block: positions, velocities, inner friction, bristles */
    int newton;            /* iterations in all */
    int factorisations;
    int continuation_steps;
} rt_steady_report;

/**
 * Newton from y (positions, velocities, states; improved in place) to a zero of the Eulerian
 * residual at the operating point set in E. With freeze_friction the inner-friction states are
 * not unknowns: on a tyre whose material strain rates vanish (free, unloaded, spinning) their
 * rate equation is identically satisfied for any frozen state, and the steady problem is
 * singular in them; their residual is reported (rep.block[2]) but not iterated on. On failure, continuation in the spin
 * from the spin of y's velocities is tried. Returns ROTYRE_OK or ROTYRE_E_SOLVER with why.
 */
int rt_steady_solve(rt_euler *E, double *y, const rt_steady_opts *o, rt_steady_report *r, rt_err *e);

#endif
