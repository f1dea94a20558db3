/*
 * Sparse LU for the Eulerian and linear models (docs/theory.md §15.4): UMFPACK, real or
 * complex (packed re, im pairs). These matrices hold positions, velocities and internal
 * states with transport couplings; their LU has ~20 M entries on the shipped mesh, where
 * UMFPACK's multifrontal BLAS-3 kernel factors in 3 s what KLU's left-looking kernel needs
 * 60 s for (measured, theory §15.4). One symbolic analysis serves every factorisation of
 * the same pattern.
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
