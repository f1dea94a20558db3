/*
 * Fill-reducing ordering for the sparse LU factorisations of the tyre (docs/theory.md §9.4):
 * nested dissection (CHOLMOD's METIS interface) of the symmetrised pattern, the natural
 * choice for a 2-D grid (AMD leaves about 1.5x more flops on the tyre's torus grid).
 */
#ifndef RT_FILL_ORDERING_H
#define RT_FILL_ORDERING_H

#include <stdint.h>

#include "rt_error.h"

/**
 * Nested-dissection permutation of the n x n CSC pattern (symmetrised): perm[k] is the k-th
 * row/column. Returns 0, or -1 when the partitioner fails (perm then undefined).
 */
int rt_nd_ordering(int64_t n, const int64_t *Ap, const int64_t *Ai, int64_t *perm);

/**
 * KLU symbolic analysis (klu_l_symbolic *) of the n x n CSC pattern with a nested-dissection
 * ordering; falls back to KLU's own AMD if the partitioner fails. common is a klu_l_common *.
 * Returns NULL with the reason in e.
 */
void *rt_klu_analyze_nd(int64_t n, int64_t *Ap, int64_t *Ai, void *common, rt_err *e);

#endif
