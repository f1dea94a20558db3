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

typedef struct rt_fast_model {
    const rt_fast_op *O;
    const rt_fast_basis *B;
    const rt_model *md;       /* mesh and parameters (read only) */
    const rt_road *road;      /* the road the tyre runs on (not owned) */
    double h;                 /* step [s] */
    double t;
    double *q, *q1;           /* reduced state at t and at t - h (N each) */
    double *zb;               /* bristle deflections, 2 per active element, at t */
    double spindle[6];        /* spindle force and moment, carrier axes, at t */
    double axle_shift;        /* a static vertical offset of the axle from the operating point [m] */
    rt_contact_totals contact;
    rt_tread_state *tread;    /* per active element, at t */
    long steps, iterations, refreshes; /* refreshes: of the iteration matrix at a moved footprint */
    /* work */
    double *x, *v, *f;        /* all-node positions, velocities, contact forces */
    double *zb_new, *zb_in, *g, *res, *u, *qi;
    double *lu1, *lu2;        /* N x N LUs of the backward-Euler and BDF2 iteration matrices */
    lapack_int *piv1, *piv2;
    rt_road_hint *hints;
} rt_fast_model;

/** A fast model at the operating point O (time t0, at rest there) on road, stepping by h. */
int rt_fast_model_init(rt_fast_model *F, const rt_fast_op *O, const rt_model *md, const rt_road *road, double t0,
                       double h, rt_err *e);
void rt_fast_model_free(rt_fast_model *F);

/** Advance by one step h. Returns ROTYRE_OK, the road's status, or ROTYRE_E_SOLVER. */
int rt_fast_model_step(rt_fast_model *F, rt_err *e);

/**
 * Static equilibrium of a standing operating point with the axle moved up by dz (bristles at
 * rest; the ground as at F->t). Sets the state (at rest) and the outputs.
 */
int rt_fast_model_static(rt_fast_model *F, double dz, rt_err *e);

/** Footprint length and width [m] of the last evaluation (as rotyre_static_run measures them). */
void rt_fast_model_footprint(const rt_fast_model *F, double *len, double *wid);

#endif
