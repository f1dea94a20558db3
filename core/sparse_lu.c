/* UMFPACK behind a small interface (docs/theory.md §9.4, §15.4). */
#include "sparse_lu.h"

#include <stdlib.h>
#include <string.h>
#include <umfpack.h>

#include "fill_ordering.h"
#include "rotyre/rotyre.h"

void rt_lu_init(rt_lu *lu) { memset(lu, 0, sizeof *lu); }

static void drop_numeric(rt_lu *lu)
{
    if (!lu->numeric) return;
    if (lu->is_complex) umfpack_zl_free_numeric(&lu->numeric);
    else umfpack_dl_free_numeric(&lu->numeric);
    lu->numeric = NULL;
}

static void drop_symbolic(rt_lu *lu)
{
    drop_numeric(lu);
    if (!lu->symbolic) return;
    if (lu->is_complex) umfpack_zl_free_symbolic(&lu->symbolic);
    else umfpack_dl_free_symbolic(&lu->symbolic);
    lu->symbolic = NULL;
}

void rt_lu_free(rt_lu *lu)
{
    drop_symbolic(lu);
    memset(lu, 0, sizeof *lu);
}

static const char *umf_status(double s)
{
    switch ((int)s) {
    case UMFPACK_WARNING_singular_matrix: return "the matrix is singular";
    case UMFPACK_ERROR_out_of_memory: return "out of memory";
    case UMFPACK_ERROR_invalid_matrix: return "invalid matrix (pattern)";
    case UMFPACK_ERROR_different_pattern: return "the pattern changed since the analysis";
    default: return "UMFPACK error";
    }
}

/* UMFPACK's failures as a status: out of memory is ROTYRE_E_NOMEM, the rest a solver failure */
static int umf_rotyre_status(int st) { return st == UMFPACK_ERROR_out_of_memory ? ROTYRE_E_NOMEM : ROTYRE_E_SOLVER; }

/* the symbolic analysis, in the nested-dissection pre-order when asked (UMFPACK's own when the
 * partitioner fails; out of memory for the permutation is an error, not another ordering) */
static int analyse(rt_lu *lu, int64_t n, const int64_t *Ap, const int64_t *Ai, const double *Ax, int cplx,
                   double *control, rt_err *e)
{
    double info[UMFPACK_INFO];
    int64_t *perm = NULL;
    if (lu->nested_dissection) {
        if (!(perm = malloc((size_t)n * sizeof *perm)))
            return rt_err_set(e, ROTYRE_E_NOMEM, "sparse LU (n = %lld): out of memory for the ordering", (long long)n);
        const int nd = rt_nd_ordering(n, Ap, Ai, perm);
        if (nd == RT_ND_NO_MEMORY) {
            free(perm);
            return rt_err_set(e, ROTYRE_E_NOMEM, "sparse LU (n = %lld): out of memory for the ordering", (long long)n);
        }
        if (nd) free(perm), perm = NULL;
    }
    if (perm) control[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_SYMMETRIC;
    const int st = cplx ? umfpack_zl_qsymbolic(n, n, Ap, Ai, Ax, NULL, perm, &lu->symbolic, control, info)
                        : umfpack_dl_qsymbolic(n, n, Ap, Ai, Ax, perm, &lu->symbolic, control, info);
    free(perm);
    if (st != UMFPACK_OK) {
        lu->symbolic = NULL;
        return rt_err_set(e, umf_rotyre_status(st), "sparse LU (n = %lld): analysis failed: %s (status %d)",
                          (long long)n, umf_status(st), st);
    }
    lu->n = n, lu->Ap = Ap, lu->Ai = Ai;
    return ROTYRE_OK;
}

static int factor(rt_lu *lu, int64_t n, const int64_t *Ap, const int64_t *Ai, const double *Ax, int cplx, rt_err *e)
{
    if (lu->symbolic && (lu->n != n || lu->Ap != Ap || lu->Ai != Ai || lu->is_complex != cplx)) drop_symbolic(lu);
    drop_numeric(lu);
    double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
    if (cplx) umfpack_zl_defaults(control);
    else umfpack_dl_defaults(control);
    lu->is_complex = cplx;
    int st;
    if (!lu->symbolic && (st = analyse(lu, n, Ap, Ai, Ax, cplx, control, e))) return st;
    st = cplx ? umfpack_zl_numeric(Ap, Ai, Ax, NULL, lu->symbolic, &lu->numeric, control, info)
              : umfpack_dl_numeric(Ap, Ai, Ax, lu->symbolic, &lu->numeric, control, info);
    lu->singular = st == UMFPACK_WARNING_singular_matrix;
    if (st != UMFPACK_OK) {
        drop_numeric(lu);
        return rt_err_set(e, umf_rotyre_status(st), "sparse LU (n = %lld): factorisation failed: %s (status %d)",
                          (long long)n, umf_status(st), st);
    }
    lu->flops = info[UMFPACK_FLOPS], lu->lnz = info[UMFPACK_LNZ], lu->unz = info[UMFPACK_UNZ];
    ++lu->factorisations;
    return ROTYRE_OK;
}

int rt_lu_factor(rt_lu *lu, int64_t n, const int64_t *Ap, const int64_t *Ai, const double *Ax, rt_err *e)
{
    return factor(lu, n, Ap, Ai, Ax, 0, e);
}

int rt_lu_factor_complex(rt_lu *lu, int64_t n, const int64_t *Ap, const int64_t *Ai, const double *Axz, rt_err *e)
{
    return factor(lu, n, Ap, Ai, Axz, 1, e);
}

int rt_lu_solve(rt_lu *lu, const double *Ax, const double *b, double *x, int transpose, rt_err *e)
{
    if (!lu->numeric) return rt_err_set(e, ROTYRE_E_STATE, "sparse LU: solve without a factorisation");
    double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
    int sys = UMFPACK_A;
    if (transpose == 1) sys = UMFPACK_Aat;
    if (transpose == 2) sys = UMFPACK_At;
    int st;
    if (lu->is_complex) umfpack_zl_defaults(control);
    else umfpack_dl_defaults(control);
    if (lu->no_refinement) control[UMFPACK_IRSTEP] = 0;
    if (lu->is_complex)
        st = umfpack_zl_solve(sys, lu->Ap, lu->Ai, Ax, NULL, x, NULL, b, NULL, lu->numeric, control, info);
    else
        st = umfpack_dl_solve(transpose ? UMFPACK_At : UMFPACK_A, lu->Ap, lu->Ai, Ax, x, b, lu->numeric, control, info);
    if (st != UMFPACK_OK)
        return rt_err_set(e, umf_rotyre_status(st), "sparse LU: solve failed: %s (status %d)", umf_status(st), st);
    return ROTYRE_OK;
}
