/*
 * Sparse LU: UMFPACK, real or complex (packed re, im pairs). Used for the Eulerian and linear
 * models (docs/theory.md §15.4), whose matrices hold positions, velocities and internal
 * states with transport couplings; their LU has ~20 M entries on the shipped mesh, where
 * UMFPACK's multifrontal BLAS-3 kernel factors in 3 s what KLU's left-looking kernel needs
 * 60 s for (measured, theory §15.4); and for the transient's reduced matrix (§9.4), where
 * its dense-front solves take 3.1 ms against KLU's 5.2 ms. One symbolic analysis serves
 * every factorisation of the same pattern.
 */
#ifndef RT_SPARSE_LU_H
#define RT_SPARSE_LU_H

#include <stdint.h>

#include "rt_error.h"

typedef struct rt_lu {
    int64_t n;
    int is_complex;
    const int64_t *Ap, *Ai;  /* the pattern analysed (not owned; must stay valid) */
    void *symbolic, *numeric;
    double flops, lnz, unz;  /* of the last factorisation */
    int factorisations;
    int singular;            /* the last factorisation failed because the matrix is singular */
    /* options, set after rt_lu_init and before the first factorisation */
    int nested_dissection;   /* column pre-order by nested dissection (core/fill_ordering.c) with
                                UMFPACK's symmetric strategy, instead of its own choice */
    int no_refinement;       /* solves without iterative refinement (a preconditioner's) */
} rt_lu;

void rt_lu_init(rt_lu *lu);
void rt_lu_free(rt_lu *lu);

/** Factor the real n x n CSC matrix (the symbolic analysis is kept while Ap/Ai and n stay). */
int rt_lu_factor(rt_lu *lu, int64_t n, const int64_t *Ap, const int64_t *Ai, const double *Ax, rt_err *e);
/** Factor the complex matrix with values Axz = re, im pairs per entry. */
int rt_lu_factor_complex(rt_lu *lu, int64_t n, const int64_t *Ap, const int64_t *Ai, const double *Axz, rt_err *e);

/**
 * Solve A x = b (transpose = 0), A^T x = b (1) or A^H x = b (2, complex) with the last
 * factorisation; b and x may not alias. Complex vectors are re, im pairs. The matrix
 * values must be those passed to the factorisation (UMFPACK refines with them).
 */
int rt_lu_solve(rt_lu *lu, const double *Ax, const double *b, double *x, int transpose, rt_err *e);

#endif
