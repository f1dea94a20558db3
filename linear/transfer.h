/*
 * Transfer functions of the linear model (docs/theory.md §17.2):
 *     G(s) = C (sI - A)^-1 (B + s Bp) + D + s Dp,   s = i w = i 2 pi f,
 * of an rt_lti (linear/lti.h), exactly and by modal superposition.
 *
 * Layout: G at one frequency is a complex ny x nu matrix, column-major; a list of nf
 * frequencies gives nf of them one after the other:
 *     G[(size_t)k * ny * nu + (size_t)j * ny + i] = G_ij(i 2 pi f_hz[k]).
 * Arrays are allocated by the caller.
 *
 * Exact: per frequency one complex sparse LU (UMFPACK, linear/sparse_lu.h) of s I - A on the
 * pattern of A plus its diagonal (the symbolic analysis is done once per rt_tf_exact, and once
 * more for each s = 0), or, when A has kinematic rows (the tyre's models), of the Schur
 * complement with the velocities eliminated (linear/kinematic_lu.h), then min(nu, ny) solves: with nu <= ny  (sI - A) X = B + s Bp and
 * G = C X + D + s Dp; otherwise (sI - A)^T Z = C^T and G = Z^T (B + s Bp) + D + s Dp.
 * Cost per frequency: one numeric factorisation (rt_tf_stats.lu_flops; 65-85 ms at n = 20 000
 * for a banded test chain, bench/linear_tf: UMFPACK's per-column overhead; seconds for the
 * shipped tyre's fill) plus min(nu, ny) pairs of triangular sweeps (~ 8 (nnz L + nnz U) flops
 * each; UMFPACK's iterative refinement adds up to two more and products with the matrix).
 *
 * Modal: from eigenpairs (lambda_k, v_k) in a band, one of each conjugate pair (Im > 0; real
 * eigenvalues once), as rt_eig_band (linear/eig_band.h) returns them,
 *     G_m(s) = sum_k [ C v_k w_k^H (B + s Bp) / (s - lambda_k) + conjugate term ] + D + s Dp + R
 * with left eigenvectors w_k, W^H V = I, and the static residual R = Re[G(s0) - G_m0(s0)]
 * (G_m0: the sum without R): s0 = 0, or s0 = i w_ref when A is singular. Cost per frequency
 * O(nmodes nu ny), independent of nx. Optionally (residual_points = K > 0) a residual with
 * a frequency dependence instead: E = G - G_m0 sampled exactly at K points (K = 1: R0 + s R1;
 * K >= 2: Chebyshev points of w^2 in [0, w_r^2], interpolated), R(s) = P(-s^2) + s Q(-s^2)
 * (P, Q: the even and odd parts, polynomials of degree K - 1); it converges geometrically in K
 * where the static residual cannot (modes just above the band, collocated point inputs and
 * outputs, gyroscopic and damping terms of the out-of-band modes), at the cost of K exact
 * evaluations.
 */
#ifndef RT_TRANSFER_H
#define RT_TRANSFER_H

#include <complex.h>
#include <stdint.h>

#include "kinematic_lu.h"
#include "lti.h"
#include "pole_residual.h"
#include "rt_error.h"
#include "sparse_lu.h"

/** Which system rt_tf_exact solves: AUTO takes the inputs' side when nu <= ny. */
enum { RT_TF_SIDE_AUTO = 0, RT_TF_SIDE_INPUTS = 1, RT_TF_SIDE_OUTPUTS = 2 };

/** Most nodes of the dynamic residual (rt_tf_modal_opts.residual_points). */
#define RT_TF_MAX_RES 32

/** What the exact evaluation took, summed over calls (for benchmarks and reports). */
typedef struct rt_tf_stats {
    int side;              /* RT_TF_SIDE_INPUTS (nu right-hand sides) or RT_TF_SIDE_OUTPUTS (ny, transposed) */
    int factorisations;    /* complex numeric LUs of s I - A */
    long solves;           /* right-hand sides solved */
    double lu_nnz;         /* entries of L + U (last factorisation) */
    double lu_flops;       /* flops of the last numeric factorisation (UMFPACK's count) */
    double seconds_factor; /* wall time in the numeric factorisations */
    double seconds_solve;  /* wall time in the solves and the products with B, Bp, C */
} rt_tf_stats;

/** Exact evaluation of one model; keeps the pattern of sI - A and its symbolic analysis. */
typedef struct rt_tf_exact {
    const rt_lti *sys;      /* not owned: must stay valid and unchanged while in use */
    int n, nu, ny, side;
    int64_t *p, *i, *dpos;  /* pattern of A plus the whole diagonal (rows ascending); (c, c) position */
    double *a;              /* A's values on that pattern (0 on added diagonal entries) */
    double *z;              /* s I - A on that pattern, re, im pairs */
    int64_t *cp, *cj;       /* C by rows (CSR) */
    double *cx;
    double *d, *dp;         /* D, Dp dense, ny x nu column-major */
    double complex *rhs, *sol;
    double complex s_lu;    /* s of the factorisation in lu (valid when have_lu) */
    int have_lu;
    int singular;           /* the last factorisation failed on a singular s I - A */
    rt_lu lu;               /* s != 0 */
    rt_lu lu0;              /* s = 0, with its own analysis (freed after use): where A has zero
                             * diagonal entries (x' = v rows) the pivots chosen for s != 0 are zero
                             * there, and a numeric LU on that analysis costs ~500 times more */
    rt_lu *cur;             /* the one of the last factorisation */
    rt_kin_lu kin;          /* A with kinematic rows (the tyre's): A - s I with the velocities
                             * eliminated (linear/kinematic_lu.h) instead of lu, lu0; the
                             * environment's ROTYRE_EULER_LU=full keeps the full LU */
    int use_kin;
    rt_tf_stats st;
} rt_tf_exact;

/** Check the model (rt_lti_check) and set up; side: RT_TF_SIDE_*. */
int rt_tf_exact_init(rt_tf_exact *x, const rt_lti *s, int side, rt_err *e);
void rt_tf_exact_free(rt_tf_exact *x);

/** G(s) at one complex s (ny x nu). ROTYRE_E_SOLVER when s I - A is singular (s on an eigenvalue). */
int rt_tf_exact_at(rt_tf_exact *x, double complex s, double complex *G, rt_err *e);

/** G(i 2 pi f_hz[k]) for k < nf, layout as above. */
int rt_tf_exact_eval(rt_tf_exact *x, int nf, const double *f_hz, double complex *G, rt_err *e);

/** One-shot: init, eval, free. st optional. */
int rt_tf_exact_run(const rt_lti *s, int nf, const double *f_hz, int side, double complex *G, rt_tf_stats *st,
                    rt_err *e);

/**
 * rt_tf_exact_run on `jobs` threads (linear/transfer_jobs.c), each with its own factorisations:
 * frequency k on thread k mod jobs. The result is the one thread's to the last bit. st (optional)
 * sums the threads' counts and seconds (thread seconds, not wall). On failure, the message of
 * the lowest failed frequency.
 */
int rt_tf_exact_run_jobs(const rt_lti *s, int nf, const double *f_hz, int side, int jobs, double complex *G,
                         rt_tf_stats *st, rt_err *e);

/**
 * Options of the modal model; a zero field takes its default. "scale" below is
 * max(max_k |lambda_k|, 1e-300).
 */
typedef struct rt_tf_modal_opts {
    /* Where the residual is matched: 0: s0 = 0, or, when A is singular (a mode with |lambda| <=
     * singular_tol scale, or the LU of -A fails), s0 = i 1e-3 scale (moved down while an
     * eigenvalue lies within 0.5 |s0| of it); > 0: s0 = i 2 pi ref_hz; < 0: no residual (R = 0). */
    double ref_hz;
    double singular_tol; /* 0: 1e-6 */
    double real_tol;     /* |Im lambda| <= real_tol scale: a real eigenvalue, no conjugate term; 0: 1e-8 */
    double cluster_tol;  /* eigenvalues closer than cluster_tol scale (chained) get their left
                          * eigenvectors biorthonormalised together; 0: 1e-6 */
    /* Residual with a frequency dependence (replaces the static one; ref_hz and singular_tol
     * are then unused), R(s) = P(-s^2) + s Q(-s^2) from K = residual_points exact evaluations:
     * K = 1: first order, R = R0 + s R1 (a D and a Dp correction: the out-of-band modes'
     *        stiffness and their damping / gyroscopic part), matched at s = i w_r, w_r = 2 pi
     *        residual_fmax_hz or, when that is 0, the small automatic w_ref of ref_hz = 0;
     * K >= 2: w_j^2 = w_r^2 (1 + cos((2j+1) pi / 2K)) / 2, w_r = 2 pi residual_fmax_hz (> 0
     *        required), P, Q polynomials of degree K - 1 in w^2; for |s| > w_r continued as
     *        P(w_r^2) + s Q(w_r^2) (continuous at s = i w_r).
     * All w_j > 0: no evaluation at s = 0, so a singular A needs no special care. */
    int residual_points;
    double residual_fmax_hz;
    /* Residual with fixed poles (replaces both of the above when > 0; linear/pole_residual.h):
     * R0 + s R1 + residual_poles conjugate pole pairs at -residual_decay + i 2 pi (j + 1/2) 1.3
     * f_r / residual_poles, f_r = residual_fmax_hz (> 0 required), fitted by least squares to the
     * exact residual at 4 residual_poles frequencies (k + 1/2) f_r / (4 residual_poles). Time-domain
     * ready (rt_linsim_modes.poles): the modal linear simulation's residual. */
    int residual_poles;
    double residual_decay; /* [1/s]; 0: 800 */
    int jobs; /* threads for the dynamic residual's exact evaluations (rt_tf_exact_run_jobs: the
               * same model for any number, to the last bit); 0 or 1: one */
} rt_tf_modal_opts;

/** The modal model: everything G_m(s) needs, independent of nx. */
typedef struct rt_tf_modal {
    int nu, ny, nmodes;
    double complex *lambda;  /* nmodes, as given */
    unsigned char *real;     /* 1: real eigenvalue (one term); 0: the conjugate term is added */
    double complex *cv;      /* ny per mode: C v_k */
    double complex *wb, *wbp;/* nu per mode: w_k^H B, w_k^H Bp (W^H V = I) */
    double *d, *dp;          /* D, Dp dense, ny x nu */
    double *r;               /* the static residual R, ny x nu (zero without correction) */
    double complex s_ref;    /* where R was matched */
    int corrected;           /* 1: a residual (static or dynamic) was matched */
    int singular;            /* static residual: 1 when A was taken as singular, so s_ref = i w_ref, not 0 */
    int nres;                /* dynamic residual: K nodes (0: static R) */
    double w_res;            /* its range [rad/s] */
    double *xres, *bres;     /* nodes w_j^2 and barycentric weights, K each */
    double *pres, *qres;     /* P(w_j^2) and Q(w_j^2), ny x nu per node */
    rt_pole_residual pr;     /* the residual with fixed poles (npole 0: none) */
    /* build report */
    int factorisations;      /* complex LUs (left eigenvectors and the residual) */
    int clustered;           /* modes biorthonormalised in clusters of two or more */
    double max_left_residual;/* max |A^T w - conj(lambda) w| / (|A|_1 |w|) over the w_k (computed or given) */
    double max_eig_cond;     /* max |w_k| |v_k| (= 1 / cos of their angle): eigenvalue condition */
    double seconds;          /* wall time of the build */
} rt_tf_modal;

/**
 * Build the modal model of s from nmodes eigenpairs: lambda[k] (Im >= 0; Im < -real_tol scale
 * is refused), V (n complex per mode, column k for lambda[k], any normalisation). W: left
 * eigenvectors (n per mode, w_k^H A = lambda_k w_k^H, e.g. conj of rt_eig_band's vectors on
 * A^T in the same order) or NULL to compute them: for each mode one complex LU of
 * lambda_k I - A and two solves (lambda_k I - A)^H x = v_k, x/|x| (inverse iteration; v_k
 * is a start vector with a guaranteed component w_k^H v_k != 0 for a simple eigenvalue), then
 * W^H V = I per cluster of close eigenvalues. Modes must be eigenvalues of A (not checked);
 * when A is singular its eigenvalues at 0 must be among them. o optional.
 */
int rt_tf_modal_build(rt_tf_modal *m, const rt_lti *s, int nmodes, const double complex *lambda,
                      const double complex *V, const double complex *W, const rt_tf_modal_opts *o, rt_err *e);
void rt_tf_modal_free(rt_tf_modal *m);

/**
 * The left eigenvectors rt_tf_modal_build computes (W = NULL there), stored: W (n complex per
 * mode, caller-allocated) with W^H V = I, e.g. for rt_linsim_modes (linear/linsim.h), whose
 * static residual R is rt_tf_modal.r. Cost: one complex LU of lambda_k I - A per mode. o
 * optional (cluster_tol); max_residual optional: max |A^T w - conj(lambda) w| / (|A|_1 |w|).
 */
int rt_tf_left_vectors(const rt_lti *s, int nmodes, const double complex *lambda, const double complex *V,
                       double complex *W, const rt_tf_modal_opts *o, double *max_residual, rt_err *e);

/**
 * Left eigenvectors W found otherwise (rt_eig_left_vectors: the band search on A^T) made
 * biorthonormal to V as rt_tf_left_vectors leaves them (W^H V = I, clusters of close
 * eigenvalues together), in place. max_residual (optional): the largest |A^T w - conj(lambda) w|
 * relative.
 */
int rt_tf_left_biorthonormalise(const rt_lti *s, int nmodes, const double complex *lambda, const double complex *V,
                                double complex *W, const rt_tf_modal_opts *o, double *max_residual, rt_err *e);

/** G_m(s) at one s (ny x nu); ROTYRE_E_ARG when s is one of the poles. */
int rt_tf_modal_at(const rt_tf_modal *m, double complex s, double complex *G, rt_err *e);

/** G_m(i 2 pi f_hz[k]) for k < nf, layout as above. */
int rt_tf_modal_eval(const rt_tf_modal *m, int nf, const double *f_hz, double complex *G, rt_err *e);

#endif
