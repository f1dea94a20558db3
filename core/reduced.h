/*
 * Reduced direct linear solver for IDA (docs/theory.md §9.2). The Newton matrix
 * J = cj I - dg/dy of the tyre has the structure of a second-order system plus internal
 * states with block-diagonal self-coupling (inner friction per cell, bristles per tread
 * element). Velocities (dv = cj dx - b_x) and internal states (a 2x2 or 3x3 solve each) are
 * eliminated, leaving one sparse LU system in the positions (and the rim angle). Its
 * matrix is assembled from one combined finite-difference sweep along (dx, dv) = (h, cj h),
 * half the columns of the full Jacobian.
 */
#ifndef RT_REDUCED_H
#define RT_REDUCED_H

#include <sundials/sundials_linearsolver.h>

#include "model.h"

/**
 * The solver (*out), seen by IDA as a direct solver on a 1x1 stand-in matrix: the IDA Jacobian
 * callback must call rt_reduced_setup_at(t, y, cj) (finite differences, assembly, LU).
 * Returns a status (e says why).
 */
int rt_reduced_solver(SUNLinearSolver *out, rt_model *md, void *ida, SUNContext ctx, rt_err *e);

/** Set up at (t, y) with the given cj, and solve J x = b (also used by tests; ida may be NULL). */
int rt_reduced_setup_at(SUNLinearSolver S, double t, const double *y, double cj);
int rt_reduced_solve(SUNLinearSolver S, const double *b, double *x);

/**
 * Set-up and solve return SUNLinearSolver flags, and SUNLinSolLastFlag(S) is the last one; a
 * failure also keeps its ROTYRE_* status and message "reduced solver: ..." (the LU's reason
 * included) until rt_reduced_clear_failure: rt_reduced_failure returns that status (0: none
 * since) and sets *msg (may be NULL).
 */
int rt_reduced_failure(SUNLinearSolver S, const char **msg);
void rt_reduced_clear_failure(SUNLinearSolver S);

/** rhs evaluations spent by the solver (Jacobian sweeps and directional derivatives). */
long rt_reduced_rhs_evals(SUNLinearSolver S);
long rt_reduced_setups(SUNLinearSolver S);
/** Wall time [s] spent so far in rt_reduced_setup_at and in rt_reduced_solve, and the solves. */
void rt_reduced_wall(SUNLinearSolver S, double *setup_s, double *solve_s, long *solves);

#endif
