/*
 * Linearisation of the Eulerian tyre at a steady state into the state-space model
 * (docs/theory.md §17.1, linear/lti.h):
 *     dx/dt = A x + B u + Bp du/dt,   y = C x + D u + Dp du/dt,
 * every quantity a deviation from the steady state.
 *
 * States: the Eulerian states (positions, velocities, bristles) without the inner-friction
 * fields (frozen at their steady values, §15.5); with a free rim also the rim angle beyond
 * Omega0 t and the rim spin (closed by the rim's inertia, I dspin/dt = My).
 *
 * Inputs, in this order (SI; carrier axes for the rim, road = world axes for the ground):
 *   0-2   rim_x, rim_y, rim_z         wheel-centre displacement [m]
 *   3     rim_rx                      carrier rotation about x (camber) [rad]
 *   4     free rim:   carrier_pitch   carrier rotation about y; the rim keeps its angle to it [rad]
 *         driven rim: rim_rotation    rim angle about the carrier y axis (its rate: the spin) [rad]
 *   5     rim_rz                      carrier rotation about z (toe/steer) [rad]
 *   6-8   ground_x, ground_y, ground_z   ground-body (road) displacement [m]
 *   9-11  ground_rx, ground_ry, ground_rz  ground-body rotation about the world axes [rad]
 *   12..  patch_<i>_<j>               road-patch heights (roads/road_patch.h), i along the
 *                                     heading, j across, i fastest [m]
 * Each input's time derivative enters through Bp (and Dp): the rim's and the ground's
 * velocities, and the patch's height rates.
 * Outputs: Fx, Fy, Fz [N], Mx, My, Mz [N m]: the force and moment on the wheel at its
 * centre, carrier axes (rt_model spindle).
 *
 * Finite differences (§17.1): A is the Eulerian Jacobian (one-sided coloured differences,
 * steps 1e-7 of each state's typical size, core/jacobian.c), C's rows from the same
 * evaluations (the perturbed forces at the rim-attached nodes); B, Bp, D, Dp by central
 * differences of the residual and the spindle loads, steps 1e-6 m, 1e-6 rad, 1e-6 m/s,
 * 1e-6 rad/s (rt_lin_opts.input_step). rt_lin_opts.step_scale scales all of them (the step check).
 */
#ifndef RT_LINEARISE_H
#define RT_LINEARISE_H

#include "eulerian.h"
#include "gas_state.h"
#include "lti.h"
#include "road_patch.h"

enum { RT_LIN_NRIM = 6, RT_LIN_NGROUND = 6, RT_LIN_NOUT = 6, RT_LIN_PATCH0 = 12 };

typedef enum rt_lin_rim {
    RT_LIN_RIM_FREE = 0,   /* rim angle and spin are states (the steady state's free rolling) */
    RT_LIN_RIM_DRIVEN = 1  /* the rim angle is an input, its rate the spin (an STI host's rim) */
} rt_lin_rim;

typedef struct rt_lin_opts {
    rt_lin_rim rim;
    int patch_nx, patch_ny;            /* road-patch points (0 or 0: no patch inputs) */
    double patch_length, patch_width;  /* its spans [m]; 0: the footprint's extent times 1.25 */
    double step_scale;                 /* 0: 1 */
    double input_step;                 /* central-difference step of the inputs in their SI unit (0:
                                        * 1e-6; the property file's [LINEARISATION] FD_REL_STEP) */
    int inner_friction;                /* 0: the inner-friction fields stay frozen (§15.5); 1: their
                                        * perturbations are states too (linearised at the steady
                                        * strain rates: stuck where the material is at rest) */
    int fixed_patch_centre;            /* 1: the patch centred on patch_centre, not on the footprint
                                        * (the phases of a grid-phase bank share one patch, §18.3) */
    double patch_centre[2];            /* world x, y [m] */
} rt_lin_opts;

typedef struct rt_linear {
    rt_lti sys;
    rt_lin_rim rim;
    int *state_of;                 /* nx: the Eulerian state behind each linear state */
    char **state_names, **input_names, **output_names;
    double *x0;                    /* nx: the steady state */
    double y0[RT_LIN_NOUT];        /* the spindle loads there */
    rt_road_patch patch;           /* the patch inputs' grid (nx = ny = 0: none) */
    int npatch;
    double omega0, speed;
    double footprint_length, footprint_width; /* extent of the elements in contact [m] */
    rt_lin_gas gas;                /* the gas law's pressure state (the last; state_of -1), if active */
} rt_linear;

/**
 * The Eulerian state matrix at the steady state y: the Jacobian with the rim angle as a state
 * (E->pin_rim off during the call), restricted to the linear model's states (driven: without
 * the rim angle and spin; inner_friction 0: without the inner-friction fields), and with the
 * gas law the pressure state last (gas: its terms, may be NULL; linear/gas_state.h). state_of
 * (malloc'd, A->nrows entries) maps them to E's states, -1 for the pressure.
 */
int rt_lin_state_matrix(rt_euler *E, const double *y, rt_lin_rim rim, int inner_friction, rt_csc *A, int **state_of,
                        rt_lin_gas *gas, rt_err *e);

/** Linearise at the steady state y of E (free-rim layout, as rt_rolling leaves it, or driven). */
int rt_linearise(rt_euler *E, const double *y, const rt_lin_opts *o, rt_linear *L, rt_err *e);
void rt_linear_free(rt_linear *L);

/** ||X1 - X2||_F / ||X1||_F of two matrices of the same size (0 when both are zero). */
double rt_csc_relative_difference(const rt_csc *X1, const rt_csc *X2);

#endif
