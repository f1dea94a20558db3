/*
 * Linear simulation (docs/theory.md §17.3): the time-domain response of the linear model
 *     dx/dt = A x + B u + Bp du/dt,   y = C x + D u + Dp du/dt      (linear/lti.h)
 * to sampled inputs u(t_k), t_k = k h, k = 0 .. nsteps-1, from x(0) = 0 (the steady state:
 * every quantity is a deviation from it). Between samples u is the piecewise-linear
 * interpolant of the samples (so du/dt is constant on each step).
 *
 * Two integrators behind one handle:
 *
 * - Full implicit (rt_linsim_create): generalized-alpha for first-order systems
 *   (Jansen, Whiting & Hulbert 2000) with the spectral radius rho_inf at h lambda -> -inf
 *   as the one parameter; rho_inf = 1 is exactly the trapezoidal rule (Tustin). Second
 *   order, A-stable for every rho_inf in [0, 1], ONE sparse LU of (I - c h A) for the whole
 *   run and one solve per step. It integrates z = x - Bp u (z' = A z + (B + A Bp) u), so
 *   the Bp du/dt term needs no derivative of u and is exact for piecewise-linear u. With
 *   the scheme's own derivative estimate (RT_LINSIM_DU_SCHEME) the discrete system is
 *   exactly G(s_e) with s_e = rt_linsim_symbols(): the continuous transfer function at a
 *   warped complex frequency (for the trapezoid s_e = i (2/h) tan(w h/2)).
 *   The trapezoid is not L-stable: states with h lambda << -1 (the tyre's bristle fields,
 *   lambda down to -1e6 1/s, i.e. h lambda = -100 at 10 kHz) ring at Nyquist with
 *   amplification (2 + h lambda)/(2 - h lambda) ~ -0.96 per step after a step or kink in the
 *   input. rho_inf < 1 damps them at least by rho_inf per step (default 0.5) at the cost of
 *   a small numerical damping of the resolved modes (zeta_num = 1e-4 at 350 Hz, 10 kHz).
 *
 * - Modal (rt_linsim_create_modal): given eigenpairs of A (lambda_k, right v_k, left w_k,
 *   W^H V = I; a conjugate pair given once with Im > 0, real eigenvalues once) and a static
 *   residual R, each modal coordinate q_k' = lambda_k q_k + w_k^H (B u + Bp u') is
 *   advanced exactly for piecewise-linear u (exponential integrator with phi1, phi2), and
 *   y = sum_k 2 Re(C v_k q_k) + (D + R) u + Dp u' (weight 1 for a real lambda_k).
 *   No factorisation; the cost per step is O(nmodes (nu + ny)).
 *
 * The library never prints; errors come back as a status with the reason in e.
 * A handle is not shared between threads (rt_linsim_run uses its work vectors).
 */
#ifndef RT_LINSIM_H
#define RT_LINSIM_H

#include <complex.h>
#include <stdint.h>

#include "lti.h"
#include "rt_error.h"

/** How du/dt at the samples is formed for the output term Dp du/dt. */
enum {
    /** The scheme's own derivative: the generalized-alpha recursion applied to u, transfer
     *  s_e(e^{i w h}) exactly, so that y is the discrete system G(s_e) u. Causal. After a
     *  kink in u it rings like (-rho_inf)^k: undamped for the trapezoid (rho_inf = 1). For
     *  the modal integrator this is the same as RT_LINSIM_DU_CENTRAL. */
    RT_LINSIM_DU_SCHEME = 0,
    /** (u_{k+1} - u_{k-1}) / 2h: the mean of the piecewise-linear interpolant's slopes on
     *  the two sides of t_k; second order, never rings, needs the next sample. */
    RT_LINSIM_DU_CENTRAL = 1
};

typedef struct rt_linsim_opts {
    double rho_inf; /* full implicit: spectral radius at h lambda -> -inf, in [0, 1]; 1 = trapezoid */
    int du;         /* RT_LINSIM_DU_SCHEME or RT_LINSIM_DU_CENTRAL */
} rt_linsim_opts;

/** The defaults: rho_inf = 0.5, du = RT_LINSIM_DU_SCHEME. */
void rt_linsim_opts_default(rt_linsim_opts *o);

/** The modal basis of the modal integrator (not owned; read by rt_linsim_create_modal only). */
typedef struct rt_linsim_modes {
    int nmodes;
    const double complex *lambda; /* nmodes eigenvalues, Im >= 0 (a pair once, with Im > 0) */
    const double complex *V;      /* nx x nmodes right eigenvectors, column-major */
    const double complex *W;      /* nx x nmodes left eigenvectors, W^H V = I */
    const double *R;              /* ny x nu static residual correction, column-major; NULL: 0 */
    const double *R1;             /* ny x nu first-order residual, added to Dp (the left-out modes'
                                   * damping and gyroscopic part: rt_tf_modal with residual_points 1
                                   * gives R = pres, R1 = qres); NULL: 0 */
    int npoles;                   /* a residual with fixed poles (linear/pole_residual.h): each pole p_j
                                   * (Im > 0, with its conjugate) adds to output i the state
                                   * eta' = p_j eta + sum_c pole_res[j][i, c] u_c, y_i += 2 Re eta:
                                   * one more modal coordinate per pole and output */
    const double complex *poles;  /* npoles */
    const double complex *pole_res; /* ny x nu per pole, column-major */
} rt_linsim_modes;

typedef struct rt_linsim rt_linsim;

/**
 * A full implicit simulator of s at step h > 0 (o NULL: the defaults). Factorises
 * I - c A once (c = h gamma alpha_f / alpha_m: h/2 for the trapezoid, 0.533 h at
 * rho_inf = 0.5). s is copied from; it need not outlive the handle. Returns ROTYRE_OK,
 * ROTYRE_E_ARG (bad model or options), ROTYRE_E_NOMEM, or ROTYRE_E_SOLVER (I - c A
 * singular: A has the eigenvalue 1/c).
 */
int rt_linsim_create(rt_linsim **sim, const rt_lti *s, double h, const rt_linsim_opts *o, rt_err *e);

/**
 * A modal simulator (see above) of s with the basis m at step h > 0. Checks that
 * |w_k^H v_k - 1| <= 1e-6 and Im(lambda_k) >= 0. The data are copied from.
 */
int rt_linsim_create_modal(rt_linsim **sim, const rt_lti *s, const rt_linsim_modes *m, double h,
                           const rt_linsim_opts *o, rt_err *e);

/**
 * The response to u (nsteps x nu, row k = u(t_k), sample-major) from x(0) = 0 into y
 * (nsteps x ny, row k = y(t_k)); y_0 = D u_0 + Dp du/dt(0). Every run starts again from
 * x = 0, so one handle serves many input histories. du/dt(0) is the one-sided
 * second-order difference (-3 u_0 + 4 u_1 - u_2) / 2h (the input is taken to start at
 * t = 0); with RT_LINSIM_DU_CENTRAL the last sample uses the backward one. Returns
 * ROTYRE_OK, ROTYRE_E_ARG (sizes, non-finite input), ROTYRE_E_SOLVER (a failed solve, or a
 * non-finite response: an unstable model).
 */
int rt_linsim_run(rt_linsim *sim, int64_t nsteps, const double *u, double *y, rt_err *e);

void rt_linsim_free(rt_linsim *sim);

/*
 * Step by step (full implicit handles with RT_LINSIM_DU_SCHEME; modal handles below): a host that gives the
 * inputs one step at a time (the STI plugin, linear/linear_stepper.c) keeps the integrator's
 * state itself, so that it can go back to an accepted state. rt_linsim_step is exactly one
 * step of rt_linsim_run: from the same start, the same inputs give the same outputs.
 */
typedef struct rt_linsim_state {
    int nx, nu, nm;
    double *z, *zd; /* nx: z = x - Bp u and its rate (full implicit) */
    double *u;      /* nu: the input at the state's time */
    double *d, *v;  /* nu: the derivative recursion (v: du/dt there; modal: the last step's slope) */
    double complex *q, *beta; /* nm (modal handles): the modal coordinates, W^H B u */
} rt_linsim_state;

/** Room for a state of sim (all 0); ROTYRE_E_NOMEM. */
int rt_linsim_state_alloc(rt_linsim_state *s, const rt_linsim *sim, rt_err *e);
void rt_linsim_state_free(rt_linsim_state *s);
/** dst = src (both allocated for the same handle). */
void rt_linsim_state_copy(rt_linsim_state *dst, const rt_linsim_state *src);

/**
 * The state with x = x0 (NULL: 0), dx/dt = xd0 (NULL: 0), input u0 and du/dt = ud0 (NULL: 0).
 * An equilibrium at u0: x0 solving A x0 = -B u0, xd0 = ud0 = 0.
 */
int rt_linsim_state_set(const rt_linsim *sim, rt_linsim_state *s, const double *x0, const double *xd0,
                        const double *u0, const double *ud0, rt_err *e);

/** One step h from s with the input u1 at its end (s is advanced); y1 (NULL: none) = outputs there. */
int rt_linsim_step(rt_linsim *sim, rt_linsim_state *s, const double *u1, double *y1, rt_err *e);

/** cz = C z and czd = C dz/dt of a state (ny each; either may be NULL). */
void rt_linsim_state_cz(const rt_linsim *sim, const rt_linsim_state *s, double *cz, double *czd);

/** y += (D + C Bp) u + Dp v: the outputs' direct part for an input u and its rate v (ny). */
void rt_linsim_feedthrough(const rt_linsim *sim, const double *u, const double *v, double *y);

/** y += D du + Dp dv (either may be NULL): the outputs' change with the inputs at a fixed state x. */
void rt_linsim_direct(const rt_linsim *sim, const double *du, const double *dv, double *y);

/** Modal handles: each mode at rest at the input u0 (lambda q + w^H B u0 = 0), du/dt = 0. */
int rt_linsim_state_rest_modal(const rt_linsim *sim, rt_linsim_state *s, const double *u0, rt_err *e);

/**
 * Modal handles: a step of any length dt > 0 from s, the input linear from s's to u1 (exact
 * for that input: exponential integrator, as rt_linsim_run's modal steps); y1 (NULL: none).
 */
int rt_linsim_modal_step(rt_linsim *sim, rt_linsim_state *s, double dt, const double *u1, double *y1, rt_err *e);

/** The outputs of a state: C z (implicit) or sum 2 Re(C v q) (modal), + (D + ..) u + Dp v. */
void rt_linsim_state_output(const rt_linsim *sim, const rt_linsim_state *s, double *y);

typedef struct rt_linsim_info {
    int modal; /* 1: the modal integrator */
    int nx, nu, ny, nmodes;
    double h, rho_inf;
    double alpha_m, alpha_f, gamma;  /* generalized-alpha parameters */
    double c;                        /* the factorised matrix is I - c A */
    double lu_entries, factor_flops; /* of that factorisation (UMFPACK) */
} rt_linsim_info;

void rt_linsim_get_info(const rt_linsim *sim, rt_linsim_info *info);

/**
 * The discrete full implicit scheme's steady response to u = Re(U e^{i w t_k}) is
 * Re(Y e^{i w t_k}) with, exactly,
 *     Y = [C (s_state I - A)^-1 (B + s_state Bp) + D + s_du Dp] U,
 * s_state = s_e(e^{i w h}) = (alpha_m z + 1 - alpha_m)(z - 1) / (h (1 - gamma + gamma z)(1 - alpha_f + alpha_f z)),
 * z = e^{i w h}; s_du = s_state for RT_LINSIM_DU_SCHEME, i sin(w h)/h for RT_LINSIM_DU_CENTRAL.
 * Trapezoid: s_state = i (2/h) tan(w h/2) = i w (1 + (w h)^2/12 + ...). (o NULL: defaults.)
 */
void rt_linsim_symbols(const rt_linsim_opts *o, double h, double w, double complex *s_state, double complex *s_du);

#endif
