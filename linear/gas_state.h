/*
 * The gas law in the linear model (docs/theory.md §10.2): the pressure deviation as one more
 * state, last. The Eulerian Jacobian holds the pressure (core/jacobian.c), so with
 * p V^n = const the true state matrix is A_f + u w^T: u = dF/dp (the unit-pressure force over
 * the mass, velocity rows), w = dp/dy = -(n p / V) dV/dy (the positions, and a free rim's angle).
 * A rank-one dense term has no place in a sparse LU; as a state pi = w^T y (+ the inputs' share)
 *     dy/dt = A_f y + u pi + ...,    dpi/dt = w^T dy/dt,
 * one dense row and one dense column. pi - w^T y is conserved: one more eigenvalue, at 0.
 */
#ifndef RT_GAS_STATE_H
#define RT_GAS_STATE_H

#include "eulerian.h"
#include "lti.h"

typedef struct rt_lin_gas {
    int active;      /* the model follows the gas law: the pressure state is the last */
    int n0;          /* states without it */
    double p, V, n;  /* steady pressure [Pa], enclosed volume [m^3], polytropic index */
    double *w;       /* n0: dp/dy per linear state [Pa per state unit] */
} rt_lin_gas;

/**
 * With md->gas_pvn > 0: append the pressure state to A (n0 x n0 -> n0 + 1) and to state_of (-1
 * for it), and fill g (w, p, V); otherwise g->active = 0 and nothing changes. y: the steady
 * state, state_of[k]: E's state of linear state k. The model's last evaluation is left at y.
 */
int rt_lin_gas_augment(rt_euler *E, const double *y, rt_csc *A, int **state_of, rt_lin_gas *g, rt_err *e);

/** Row pi of a matrix M (n0 rows, CSC) for its columns: out[j] = sum_k w_k M[k, j]. */
void rt_lin_gas_row(const rt_lin_gas *g, const rt_csc *M, double *out);

void rt_lin_gas_free(rt_lin_gas *g);

#endif
