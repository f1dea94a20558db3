/*
 * The fast model's reduced carcass (docs/theory.md §19): the shell linearised about a loaded
 * static state of the rig, its positions spanned by an M-orthonormal basis of static shapes
 * (the responses to unit loads on the tread elements near the road) and block-Krylov vectors
 * K^-1 M of them, and the reduced stiffness, damping, contact tangent and spindle rows.
 */
#ifndef RT_FAST_BASIS_H
#define RT_FAST_BASIS_H

#include "rig.h"

typedef struct rt_fast_opts {
    double active_gap;  /* tread elements whose tip is within this gap of the road at the build
                           state (penetration > -active_gap) carry the contact [m]; default 0.012 */
    int krylov_blocks;  /* K^-1 M blocks after the static shapes; default 4 */
    double shape_tol;   /* of a block's shapes, each at unit M-norm, the directions whose Gram
                           eigenvalues are above shape_tol^2 are kept; default 0.03 */
    int transport_shapes; /* 1: d/dtheta of the static shapes too (the transport's closure, for rolling
                             manoeuvres: toe's Mz, theory §19.3; about 100 vectors more); default 0 */
} rt_fast_opts;

/** The defaults above. */
void rt_fast_opts_default(rt_fast_opts *o);

typedef struct rt_fast_basis {
    int nx;             /* structural positions of the shell, 3 per free node */
    int m;              /* basis vectors */
    double *phi;        /* nx x m, column-major, M-orthonormal (Phi^T M Phi = I); NULL when read
                           from a cache (fast_cache.h: only phin below is stepped with) */
    double *kr, *cr;    /* m x m, column-major: -Phi^T M dA/dx Phi, -Phi^T M dA/dv Phi of the
                           carcass (shell and pressure, no contact) at the build state */
    double *kc, *cc;    /* the same of the contact at the build state (the iteration matrix) */
    int nall;           /* all nodes of the mesh */
    double *x0, *f0;    /* the build state: positions and contact forces, 3 per node (all nodes) */
    double spindle0[6]; /* spindle force and moment at the build state, carrier axes [N, N m] */
    double *sx, *sv;    /* 6 x m, column-major: their derivatives by eta and by eta' */
    int nact;           /* active tread elements */
    int *act;           /* their indices (mesh tread order) */
    int nnode;          /* nodes of their cells */
    int *node;          /* all-node indices */
    double *phin;       /* 3 nnode x m, column-major: the rows of Phi at those nodes */
    double pitch[2];    /* tread-element pitch around and across (rt_rig_tread_pitch) [m] */
    double axle_height; /* of the build state [m] */
    double load;        /* its vertical load [N] */
    int nstatic;        /* basis vectors from the static shapes (the rest are Krylov) */
    double centre[3];   /* the wheel centre of the build state [m] */
    double *pin;        /* m x 6, column-major: Phi^T M r_k of the carrier's rigid motions, the
                           translations along x, y, z and the rotations about them through the
                           wheel centre (the carrier's accelerations load the carcass by
                           -pin [a; alpha], theory §19.4) */
    double build_s;     /* wall seconds of the build */
} rt_fast_basis;

/**
 * The rig a basis is built on: the tyre t on road (inner friction on, as in the transient),
 * inflated and statically loaded to `load` [N]. On failure the rig is freed.
 */
int rt_fast_rig_preload(rt_rig *rig, rotyre_tyre *t, const rt_road *road, double load, rt_err *e);

/**
 * Build the basis at the rig's current static equilibrium (rig->y; axle fixed, rim not
 * rotating). The rig's model is used for evaluations and left at that state. Returns
 * ROTYRE_OK, or a status with the reason in e.
 */
int rt_fast_basis_build(rt_rig *rig, const rt_fast_opts *o, rt_fast_basis *B, rt_err *e);

void rt_fast_basis_free(rt_fast_basis *B);

#endif
