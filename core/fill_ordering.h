/*
 * Fill-reducing ordering for the sparse LU factorisations of the tyre (docs/theory.md §9.4):
 * nested dissection (CHOLMOD's METIS interface) of the symmetrised pattern, the natural
 * choice for a 2-D grid (AMD leaves about 1.5x more flops on the tyre's torus grid).
 */
#ifndef RT_FILL_ORDERING_H
#define RT_FILL_ORDERING_H

#include <stdint.h>


enum { RT_ND_OK = 0, RT_ND_FAILED = -1, RT_ND_NO_MEMORY = -2 };

/**
 * Nested-dissection permutation of the n x n CSC pattern (symmetrised): perm[k] is the k-th
 * row/column. Returns RT_ND_OK, RT_ND_NO_MEMORY, or RT_ND_FAILED when the partitioner fails
 * otherwise (perm then undefined).
 */
int rt_nd_ordering(int64_t n, const int64_t *Ap, const int64_t *Ai, int64_t *perm);

#endif
