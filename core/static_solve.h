/*
 * Static equilibrium of the tyre at fixed rim kinematics: Newton on the free node positions
 * (velocities, bristles and inner friction at rest) with the coloured-FD stiffness and UMFPACK,
 * with backtracking on the force norm (docs/theory.md §10).
 */
#ifndef RT_STATIC_SOLVE_H
#define RT_STATIC_SOLVE_H

#include "jacobian.h"
#include "model.h"
#include "sparse_lu.h"

typedef struct rt_static_solver {
    rt_jac J;
    int nx;
    int64_t *Kp, *Ki;   /* CSC of dA/dx (accelerations by positions), nx x nx */
    double *Kx;
    int64_t *map;       /* position in J.val of each K entry */
    rt_lu lu;           /* of K; kept across calls while it still converges (modified Newton) */
    double *g, *r, *dx, *ytrial;
    int newton_total, factorisations;
} rt_static_solver;

int rt_static_init(rt_static_solver *S, rt_model *md, rt_err *e);
void rt_static_free(rt_static_solver *S);

/**
 * Solve for equilibrium at time t starting from y (positions updated in place).
 * tol: force tolerance per node [N]. Returns ROTYRE_OK or ROTYRE_E_SOLVER with the reason.
 */
int rt_static_equilibrium(rt_static_solver *S, rt_model *md, double t, double *y, double tol, int maxit,
                          int *iters, rt_err *e);

#endif
