/*
 * LU of A - sigma I with the velocities eliminated (docs/theory.md §15.4). The tyre's Eulerian
 * matrices (the steady Newton matrix, the state matrix of the linear model) start with the
 * kinematic rows x' = v - Omega0 D x: for k < nk, row k holds d_k = A[k, nk + k] (1, or 1 up to
 * the finite-difference Jacobian's error: accepted in (0.5, 2)) and no other entry in the
 * velocity columns nk .. 2 nk - 1. With M = A - sigma I, (A - sigma I) y = b gives the
 * velocities explicitly, y_V = D^-1 (b_X - M_XW y_W) (W: every column but the velocities), and
 * the rest is the Schur complement
 *
 *     S(sigma) y_W = b_R - M_RV D^-1 b_X,    S(sigma) = S0 + sigma S1 + sigma^2 S2,
 *     S0 = A_RW - A_RV D^-1 A_XW,   S1 = -I_z + E D^-1 A_XW + A_RV D^-1 E,   S2 = -D^-1 on the positions
 *
 * (R: every row but the kinematic ones; reduced index k for position k and for velocity row
 * nk + k, i - nk for the internal states i >= 2 nk). One LU of S, of size n - nk, instead of
 * one of A - sigma I: on the shipped mesh 6 x fewer flops and 2.8 x less fill (§15.4). The
 * pattern of S and its symbolic analysis are kept while A's pattern stays; a new sigma or new
 * values only recombine S0, S1, S2.
 */
#ifndef RT_KINEMATIC_LU_H
#define RT_KINEMATIC_LU_H

#include <complex.h>
#include <stdint.h>

#include "rt_error.h"
#include "sparse_lu.h"

typedef struct rt_kin_lu {
    int64_t n, nk, nr;           /* sizes: A, the kinematic rows, S (n - nk) */
    const int64_t *Ap, *Ai;      /* A's pattern (not owned; must stay valid); rows ascending */
    const double *Ax;            /* A's values of the last rt_kin_lu_values (not owned) */
    int64_t *Sp, *Si;            /* S's pattern, CSC nr x nr, rows ascending, diagonal present */
    double *S0, *S1, *S2;        /* S's coefficient matrices on that pattern */
    double *Sx;                  /* S(sigma): real, or re, im pairs */
    int64_t *dpos;               /* position of S's diagonal entry per column */
    double complex sigma;
    int is_complex, have_lu;
    rt_lu lu;
    double *inv_d;               /* 1 / A[k, nk + k] (1 up to the finite differences' error) */
    double *w, *w2;              /* work: a solve's vectors, the scatter map; the refinement's */
    int refine;                  /* one step of iterative refinement on A - sigma I per solve
                                  * (default 1; 0 where an outer iteration corrects: Newton) */
} rt_kin_lu;

/**
 * The largest nk <= n / 2 such that A (n x n CSC, rows ascending) has the kinematic structure
 * above, or 0 when it has none.
 */
int64_t rt_kin_lu_detect(int64_t n, const int64_t *Ap, const int64_t *Ai, const double *Ax);

/**
 * The nk the linear route factors with: rt_kin_lu_detect's, or 0 (the LU of the whole matrix,
 * the reference) when the environment sets ROTYRE_EULER_LU=full.
 */
int64_t rt_kin_lu_rows(int64_t n, const int64_t *Ap, const int64_t *Ai, const double *Ax);

void rt_kin_lu_init(rt_kin_lu *K);
void rt_kin_lu_free(rt_kin_lu *K);

/**
 * Take A's values (pattern Ap, Ai with nk kinematic rows; a new pattern is analysed anew):
 * S0, S1, S2 are formed, the factorisation is dropped. ROTYRE_E_ARG when A lacks the structure.
 */
int rt_kin_lu_values(rt_kin_lu *K, int64_t n, int64_t nk, const int64_t *Ap, const int64_t *Ai, const double *Ax,
                     rt_err *e);

/** Factor S(sigma): real arithmetic when is_complex is 0 (sigma must then be real). */
int rt_kin_lu_factor(rt_kin_lu *K, double complex sigma, int is_complex, rt_err *e);

/**
 * Solve (A - sigma I) x = b (transpose 0), its transpose (1) or conjugate transpose (2) with
 * the last factorisation; vectors of n reals, or n re, im pairs when complex. b and x may
 * not alias.
 */
int rt_kin_lu_solve(rt_kin_lu *K, const double *b, double *x, int transpose, rt_err *e);

#endif
