/*
 * The fast model's operating point (docs/theory.md §19.3): the carcass linearised there in the
 * first-order form q' = A q + G (f_c - f_c0) of the reduced state q = [eta | zeta | spin], eta
 * the positions and zeta the (material) velocities on the basis of fast_basis.h, spin the free
 * rim's spin beyond the operating point's (rolling only), with
 *   - standing (rt_fast_op_standing): the Lagrangian tangent of the basis build, A = [0 I; -Kr -Cr];
 *   - rolling (rt_fast_op_rolling): the Eulerian state matrix of the steady free rolling
 *     (linear/linearise.h, transport and gyroscopic terms in it) projected on the basis by
 *     Phi^T M, the contact's tangent taken out;
 * the contact forces f_c of the active tread elements evaluated nonlinearly (core/contact.c) at
 * the slots' positions and material velocities, and their bristles transported through the slots
 * at the operating point's spin.
 */
#ifndef RT_FAST_OPERATOR_H
#define RT_FAST_OPERATOR_H

#include "fast_basis.h"
#include "steady_rolling.h"

typedef struct rt_fast_op {
    const rt_fast_basis *B;
    int m, nr, N;         /* basis vectors, rim states (0 standing, 1 rolling: the spin), N = 2 m + nr */
    double *A, *Ac;       /* N x N column-major: the carcass, and the contact's tangent at the operating point */
    double *x0, *v0;      /* all-node positions and material velocities at the operating point */
    double *f0;           /* contact forces there, 3 per node */
    double *zb0;          /* bristle deflections there, 2 per active element */
    double out0[6];       /* spindle force and moment there, carrier axes */
    double centre[3];     /* the wheel centre there, world [m] */
    double *C;            /* 6 x N: their derivatives by q */
    double omega0;        /* transport spin [rad/s] (0 standing) */
    /* rolling: 3 nnode x m, the transport of the positions at the active nodes that the basis
     * leaves out, Omega0 (D Phi - Phi Phi^T M D Phi) at their rows: the contact's material
     * velocities are v0 + Phi_n zeta + tn eta (NULL standing; theory §19.3) */
    double *tn;
    double speed;         /* road speed under the carrier [m/s] */
    double road_vel[3];   /* the road's motion under the carrier (world): -speed along the heading when
                             rolling, 0 standing; added to the road's own ground body (a poster's) */
    /* bristle transport D z of the active elements: row a (per component) = sum_k tw[k] z[ti[k]]
     * over the active elements in its stencil, plus tc[a] from the operating point's bristles of
     * the slots outside the active set */
    int *tp, *ti;
    double *tw, *tc;
} rt_fast_op;

/** The standing operating point of the basis build (rig at that state). */
int rt_fast_op_standing(rt_fast_op *O, const rt_fast_basis *B, rt_rig *rig, rt_err *e);

/**
 * The steady free rolling of R (rt_rolling_solve done) as operating point; the basis B is of the
 * same tyre and mesh (built standing at the same load). R's model is left at its steady state.
 */
int rt_fast_op_rolling(rt_fast_op *O, const rt_fast_basis *B, rt_rolling *R, rt_err *e);

void rt_fast_op_free(rt_fast_op *O);

#endif
