/*
 * The fast tyre (docs/theory.md §19): the reduced carcass of an operating point
 * (fast_operator.h) with the tread and contact of the shell kept nonlinear element by element
 * (core/contact.c), stepped at a fixed step by BDF2 (the first step by backward Euler), the
 * bristles by backward Euler, with one factorisation of each iteration matrix reused for every
 * step. The axle stands at the operating point; the road (its ground body: a poster, the road
 * moving under a rolling tyre) brings the motion.
 */
#ifndef RT_FAST_MODEL_H
#define RT_FAST_MODEL_H

#include <lapacke.h>

#include "fast_operator.h"
#include "model.h"

/*
 * One iteration matrix M = I - c (A + G Kg) (the spin's row the identity's when it is given):
 * its LU, the contact tangent Kg (m x N, the zeta rows) it was made with, and X = M^-1 G (N x m),
 * with which the iterations after a step's first update the residual by its contact part only
 * (theory §19.4).
 */
typedef struct rt_fast_iter {
    double *lu;               /* N x N */
    lapack_int *piv;
    double *kg;               /* m x N, column-major */
    double *x;                /* N x m, column-major */
} rt_fast_iter;

typedef struct rt_fast_model {
    const rt_fast_op *O;
    const rt_fast_basis *B;
    const rt_model *md;       /* mesh and parameters (read only) */
    const rt_road *road;      /* the road the tyre runs on (not owned) */
    double h;                 /* step [s] */
    double t;
    double *q, *q1, *q2;      /* reduced state at t, t - h and t - 2 h (N each) */
    double *zb;               /* bristle deflections, 2 per active element, at t */
    double spindle[6];        /* spindle force and moment, carrier axes, at t */
    /* the carrier's pose relative to the operating point's: a slot at x (operating point's world
     * frame) is at centre + d + Q (x - centre), centre the operating point's wheel centre
     * (rt_fast_model_set_carrier; at init Q = I, d = 0, at rest) */
    double carrier_Q[9];      /* rotation, column-major */
    double carrier_d[3];      /* displacement of the wheel centre [m] */
    double carrier_v[3];      /* its velocity [m/s] */
    double carrier_w[3];      /* the carrier's angular velocity, world [rad/s] */
    double carrier_a[3];      /* its accelerations, world: the wheel centre's [m/s^2] and the */
    double carrier_alpha[3];  /* angular one [rad/s^2]; they load the carcass (-pin, theory §19.4) */
    double road_vel[3];       /* the road's motion under the carrier, world [m/s] (the operating
                                 point's at init; 0 when a host moves the carrier over the road) */
    const rt_ground_state *ground; /* the ground body at the next step's time (NULL: the road's own) */
    int spin_prescribed;      /* rolling: the rim's spin is given (a driven rim): spin_dev below */
    double spin_dev;          /* that spin beyond the operating point's [rad/s] */
    long lu_gen, lu_next;     /* which factorisations iter[] hold (snapshots copy them when it differs) */
    rt_contact_totals contact;
    rt_tread_state *tread;    /* per active element, at t */
    long steps, iterations, refreshes; /* refreshes: of the iteration matrix at a moved footprint */
    /* work */
    double *x, *v, *f;        /* all-node positions, velocities, contact forces */
    double *zb_new, *zb_in, *g, *gl, *res, *u, *qi, *qn, *zn;
    double *rn, *vn;          /* the active nodes' position and velocity images of the iterate */
    rt_fast_iter iter[2];     /* the backward-Euler and the BDF2 iteration matrices */
    double *gp, *dq;          /* m: the contact's g of the last iterate; N: the last update */
    rt_road_hint *hints;
} rt_fast_model;

/** A fast model at the operating point O (time t0, at rest there) on road, stepping by h. */
int rt_fast_model_init(rt_fast_model *F, const rt_fast_op *O, const rt_model *md, const rt_road *road, double t0,
                       double h, rt_err *e);
void rt_fast_model_free(rt_fast_model *F);

/**
 * The carrier's pose from now on, relative to the operating point's (see carrier_Q): the
 * contact's kinematics follow it exactly; the carcass stays linear in the carrier's frame and
 * the carrier's accelerations do not load it (a steady camber, toe or height). Q NULL: identity;
 * d, v, w NULL: zero.
 */
void rt_fast_model_set_carrier(rt_fast_model *F, const double Q[9], const double d[3], const double v[3],
                               const double w[3]);

/** The carrier's accelerations (world; NULL: zero) from now on. */
void rt_fast_model_set_carrier_accel(rt_fast_model *F, const double a[3], const double alpha[3]);

/**
 * A rolling operating point's rim spin given (on: a driven rim, F->spin_dev its deviation from
 * the operating point's, set before each step) or a state with the rim's inertia (off, the
 * default). Refactors the iteration matrices. Returns ROTYRE_OK or ROTYRE_E_SOLVER.
 */
int rt_fast_model_prescribe_spin(rt_fast_model *F, int on, rt_err *e);

/** A copy of the model's state (the stepper's accepted and pending points). */
typedef struct rt_fast_snap {
    double t;
    long steps;
    double *q, *q1, *q2, *zb;
    double spindle[6];
    rt_contact_totals contact;
    rt_fast_iter iter[2];
    long lu_gen;              /* -1: no factorisation copied yet */
} rt_fast_snap;

int rt_fast_snap_init(rt_fast_snap *S, const rt_fast_model *F);
void rt_fast_snap_free(rt_fast_snap *S);
/** S = the model's state (the factorisations copied only when they differ). */
void rt_fast_model_save(const rt_fast_model *F, rt_fast_snap *S);
/** The model's state = S. */
void rt_fast_model_restore(rt_fast_model *F, const rt_fast_snap *S);

/** Advance by one step h. Returns ROTYRE_OK, the road's status, or ROTYRE_E_SOLVER. */
int rt_fast_model_step(rt_fast_model *F, rt_err *e);

/**
 * Static equilibrium of a standing operating point with the axle moved up by dz (the carrier
 * otherwise at the operating point's pose; bristles at rest; the ground as at F->t). Sets the
 * state (at rest) and the outputs.
 */
int rt_fast_model_static(rt_fast_model *F, double dz, rt_err *e);

/**
 * Static equilibrium of a standing operating point with the carrier at its pose (bristles at
 * rest; the ground as at F->t). Sets the state (at rest) and the outputs.
 */
int rt_fast_model_rest(rt_fast_model *F, rt_err *e);

/** The contact and outputs of the current state (nothing stepped); the road's status. */
int rt_fast_model_evaluate(rt_fast_model *F, rt_err *e);

/** Footprint length and width [m] of the last evaluation (as rotyre_static_run measures them). */
void rt_fast_model_footprint(const rt_fast_model *F, double *len, double *wid);

#endif
