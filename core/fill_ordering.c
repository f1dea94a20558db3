/* Nested-dissection ordering through CHOLMOD, UMFPACK's column pre-order (core/sparse_lu.c). */
#include "fill_ordering.h"

#include <cholmod.h>

#include "libguard.h"
#include <stdlib.h>

/* upper triangle of pattern(A + A^T), CSC without duplicates, for CHOLMOD's symmetric
 * (stype = 1) input: the transpose gives, per column c, the rows r < c of row c of A */
static int symmetric_upper(int64_t n, const int64_t *Ap, const int64_t *Ai, int64_t **Sp, int64_t **Si)
{
    int64_t *Tp = calloc((size_t)n + 1, sizeof *Tp), *Ti = malloc((size_t)(Ap[n] > 0 ? Ap[n] : 1) * sizeof *Ti);
    int64_t *mark = malloc((size_t)n * sizeof *mark), *p = malloc(((size_t)n + 1) * sizeof *p);
    int64_t *ix = malloc((size_t)(2 * Ap[n] + n + 1) * sizeof *ix);
    if (!Tp || !Ti || !mark || !p || !ix) {
        free(Tp), free(Ti), free(mark), free(p), free(ix);
        return -1;
    }
    /* transpose pattern */
    for (int64_t q = 0; q < Ap[n]; ++q) Tp[Ai[q] + 1]++;
    for (int64_t c = 0; c < n; ++c) Tp[c + 1] += Tp[c];
    for (int64_t c = 0; c < n; ++c) mark[c] = Tp[c];
    for (int64_t c = 0; c < n; ++c)
        for (int64_t q = Ap[c]; q < Ap[c + 1]; ++q) Ti[mark[Ai[q]]++] = c;
    for (int64_t c = 0; c < n; ++c) mark[c] = -1;
    int64_t k = 0;
    for (int64_t c = 0; c < n; ++c) {
        p[c] = k;
        for (int64_t q = Ap[c]; q < Ap[c + 1]; ++q)
            if (Ai[q] <= c && mark[Ai[q]] != c) mark[Ai[q]] = c, ix[k++] = Ai[q];
        for (int64_t q = Tp[c]; q < Tp[c + 1]; ++q)
            if (Ti[q] <= c && mark[Ti[q]] != c) mark[Ti[q]] = c, ix[k++] = Ti[q];
    }
    p[n] = k;
    free(Tp), free(Ti), free(mark);
    *Sp = p, *Si = ix;
    return 0;
}

int rt_nd_ordering(int64_t n, const int64_t *Ap, const int64_t *Ai, int64_t *perm)
{
    int64_t *Sp = NULL, *Si = NULL;
    int64_t *cparent = malloc((size_t)n * sizeof *cparent), *cmember = malloc((size_t)n * sizeof *cmember);
    SuiteSparse_long ncomp = 0;
    int oom = !cparent || !cmember || symmetric_upper(n, Ap, Ai, &Sp, &Si);
    if (!oom) {
        cholmod_common cm;
        cholmod_l_start(&cm);
        cm.print = 0;
        cm.error_handler = NULL;
        cholmod_sparse A = {0};
        A.nrow = (size_t)n, A.ncol = (size_t)n, A.nzmax = (size_t)Sp[n];
        A.p = Sp, A.i = Si, A.x = NULL;
        A.stype = 1, A.itype = CHOLMOD_LONG, A.xtype = CHOLMOD_PATTERN, A.dtype = CHOLMOD_DOUBLE;
        A.sorted = 0, A.packed = 1;
        /* METIS seeds and draws libc rand(): keep the host's generator and other tyres' draws
         * out of it, so the ordering is the same on every thread and the host's sequence too */
        rt_rand_guard g;
        rt_libc_rand_enter(&g);
        ncomp = cholmod_l_nested_dissection(&A, NULL, 0, perm, cparent, cmember, &cm);
        rt_libc_rand_leave(&g);
        oom = cm.status == CHOLMOD_OUT_OF_MEMORY;
        cholmod_l_finish(&cm);
    }
    free(Sp), free(Si), free(cparent), free(cmember);
    return ncomp > 0 ? RT_ND_OK : oom ? RT_ND_NO_MEMORY : RT_ND_FAILED;
}
