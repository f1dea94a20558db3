/* ARPACK shift-invert for the free-tyre modes (docs/theory.md §12). */
#include "free_modes.h"

#include <arpack.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "libguard.h"
#include "sparse_lu.h"

typedef struct shift_invert {
    int n;
    int64_t *Bp, *Bi;
    double *Bx, *rhs;
    rt_lu lu; /* nested-dissection pre-order, UMFPACK's refinement kept (the modes' accuracy) */
} shift_invert;

static void shift_invert_free(shift_invert *si)
{
    rt_lu_free(&si->lu);
    free(si->Bx), free(si->rhs);
}

/* B = A + sigma I with A = d(acceleration)/dx = -M^-1 K from the static solver's Jacobian */
static int shift_invert_factor(shift_invert *si, rt_static_solver *S, double sigma, rt_err *e)
{
    const int n = S->nx;
    memset(si, 0, sizeof *si);
    si->n = n;
    si->Bp = S->Kp, si->Bi = S->Ki;
    si->Bx = malloc((size_t)S->Kp[n] * sizeof *si->Bx);
    si->rhs = malloc((size_t)n * sizeof *si->rhs);
    if (!si->Bx || !si->rhs) return rt_err_set(e, ROTYRE_E_NOMEM, "free modes: out of memory");
    int diag = 0;
    for (int c = 0; c < n; ++c)
        for (int64_t q = S->Kp[c]; q < S->Kp[c + 1]; ++q) {
            si->Bx[q] = S->J.val[S->map[q]];
            if (S->Ki[q] == c) si->Bx[q] += sigma, ++diag;
        }
    if (diag != n) return rt_err_set(e, ROTYRE_E_SOLVER, "free modes: stiffness pattern lacks %d diagonal entries", n - diag);
    rt_lu_init(&si->lu);
    si->lu.nested_dissection = 1;
    if (rt_lu_factor(&si->lu, n, si->Bp, si->Bi, si->Bx, e))
        return rt_err_prefix(e, ROTYRE_E_SOLVER, "free modes: K - sigma M%s", si->lu.singular ? " is singular" : "");
    return ROTYRE_OK;
}

/* y = (K - sigma M)^-1 M x = -(A + sigma I)^-1 x */
static int shift_invert_apply(shift_invert *si, const double *x, double *y)
{
    for (int k = 0; k < si->n; ++k) si->rhs[k] = -x[k];
    rt_err e;
    return rt_lu_solve(&si->lu, si->Bx, si->rhs, y, 0, &e) ? -1 : 0;
}

typedef struct eig_pair {
    double lambda;
    int col;
} eig_pair;

static int by_lambda(const void *a, const void *b)
{
    const double x = ((const eig_pair *)a)->lambda, y = ((const eig_pair *)b)->lambda;
    return (x > y) - (x < y);
}

/* one ARPACK run for the nev eigenvalues nearest sigma; lambda/z sized nev, n*nev */
static int arpack_run(shift_invert *si, const double *mass, int nev, double sigma, double *lambda, double *z, int *nconv,
                      rt_err *e)
{
    const int n = si->n;
    const int ncv = nev * 2 + 20 < n ? nev * 2 + 20 : n;
    const int lworkl = ncv * (ncv + 8);
    double *resid = calloc((size_t)n, sizeof *resid), *v = malloc((size_t)n * ncv * sizeof *v);
    double *workd = malloc(3 * (size_t)n * sizeof *workd), *workl = malloc((size_t)lworkl * sizeof *workl);
    int *select = calloc((size_t)ncv, sizeof *select);
    if (!resid || !v || !workd || !workl || !select) {
        free(resid), free(v), free(workd), free(workl), free(select);
        return rt_err_set(e, ROTYRE_E_NOMEM, "free modes: out of memory (%d vectors of %d)", ncv, n);
    }
    int iparam[11] = {0}, ipntr[11] = {0};
    iparam[0] = 1;    /* exact shifts */
    iparam[2] = 3000; /* restarts */
    iparam[6] = 3;    /* shift-invert, generalised (B = M) */
    int ido = 0, info = 0, st = ROTYRE_OK;
    const double tol = 1e-10;
    rt_arpack_lock(); /* ARPACK's SAVE state: one loop at a time per process */
    for (;;) {
        dsaupd_c(&ido, "G", n, "LM", nev, tol, resid, ncv, v, n, iparam, ipntr, workd, workl, lworkl, &info);
        double *xin = &workd[ipntr[0] - 1], *yout = &workd[ipntr[1] - 1];
        if (ido == -1 || ido == 1) {
            if (shift_invert_apply(si, xin, yout)) {
                st = rt_err_set(e, ROTYRE_E_SOLVER, "free modes: KLU solve failed");
                break;
            }
        } else if (ido == 2) {
            for (int k = 0; k < n; ++k) yout[k] = mass[k] * xin[k];
        } else
            break;
    }
    if (!st && info < 0) st = rt_err_set(e, ROTYRE_E_SOLVER, "free modes: ARPACK dsaupd error %d", info);
    if (!st && info == 1)
        st = rt_err_set(e, ROTYRE_E_SOLVER, "free modes: ARPACK reached %d restarts with %d of %d modes converged",
                        iparam[2], iparam[4], nev);
    if (!st) {
        dseupd_c(1, "A", select, lambda, z, n, sigma, "G", n, "LM", nev, tol, resid, ncv, v, n, iparam, ipntr, workd,
                 workl, lworkl, &info);
        if (info < 0) st = rt_err_set(e, ROTYRE_E_SOLVER, "free modes: ARPACK dseupd error %d", info);
        *nconv = iparam[4];
    }
    rt_arpack_unlock();
    free(resid), free(v), free(workd), free(workl), free(select);
    return st;
}

int rt_free_modes(rt_rig *rig, double fmax_hz, int max_modes, rt_free_mode *modes, double *shapes, int *nmodes, rt_err *e)
{
    rt_model *md = &rig->md;
    rt_static_solver *S = &rig->S;
    const int n = S->nx;
    *nmodes = 0;
    if (!(fmax_hz > 0) || max_modes < 1) return rt_err_set(e, ROTYRE_E_ARG, "free modes: band 0-%g Hz, %d modes", fmax_hz, max_modes);
    if (md->gas_pvn > 0)
        return rt_err_set(e, ROTYRE_E_ARG, "free modes: the gas law (GAS_LAW = 1) is not in the modal stiffness yet: its "
                                           "rank-one term would be missing (docs/theory.md §10.2)");
    /* the Jacobian at the current state (velocities and internal states at rest) */
    memset(&rig->y[md->off_v], 0, (size_t)n * sizeof *rig->y);
    if (rt_jac_eval(&S->J, md, 0.0, rig->y, NULL) < 0)
        return rt_err_set(e, ROTYRE_E_SOLVER, "free modes: the stiffness could not be evaluated");
    /* a small negative shift keeps K - sigma M positive definite (no rigid modes on a fixed rim) */
    const double sigma = -pow(2.0 * M_PI * 1.0, 2);
    shift_invert si;
    int st = shift_invert_factor(&si, S, sigma, e);
    double *mass = malloc((size_t)n * sizeof *mass);
    if (!st && !mass) st = rt_err_set(e, ROTYRE_E_NOMEM, "free modes: out of memory");
    for (int f = 0; !st && f < md->mesh.nfree; ++f)
        for (int q = 0; q < 3; ++q) mass[3 * f + q] = md->mesh.mass[md->mesh.node_of_free[f]];
    /* grow the number of requested modes until the band is covered */
    int nev = max_modes < 40 ? max_modes : 40;
    double *lambda = NULL, *z = NULL;
    eig_pair *ord = NULL;
    int nconv = 0;
    while (!st) {
        free(lambda), free(z), free(ord);
        lambda = malloc((size_t)nev * sizeof *lambda);
        z = malloc((size_t)n * nev * sizeof *z);
        ord = malloc((size_t)nev * sizeof *ord);
        if (!lambda || !z || !ord) {
            st = rt_err_set(e, ROTYRE_E_NOMEM, "free modes: out of memory for %d modes", nev);
            break;
        }
        st = arpack_run(&si, mass, nev, sigma, lambda, z, &nconv, e);
        if (st) break;
        double lmax = 0;
        for (int k = 0; k < nconv; ++k) lmax = fmax(lmax, lambda[k]);
        const double fhigh = sqrt(fmax(lmax, 0.0)) / (2.0 * M_PI);
        if (fhigh > fmax_hz || nev >= max_modes || nev >= n / 2) break;
        nev = nev * 2 < max_modes ? nev * 2 : max_modes;
    }
    if (!st) {
        for (int k = 0; k < nconv; ++k) ord[k].lambda = lambda[k], ord[k].col = k;
        qsort(ord, (size_t)nconv, sizeof *ord, by_lambda);
        int m = 0;
        for (int k = 0; k < nconv && m < max_modes; ++k) {
            if (ord[k].lambda <= 0) {
                st = rt_err_set(e, ROTYRE_E_SOLVER,
                                "free modes: eigenvalue %g (1/s^2) is not positive: the inflated tyre is unstable",
                                ord[k].lambda);
                break;
            }
            const double f = sqrt(ord[k].lambda) / (2.0 * M_PI);
            if (f > fmax_hz) break;
            const double *u = &z[(size_t)n * ord[k].col];
            modes[m].freq_hz = f;
            rt_mode_classify(&md->mesh, md->rim.R, md->rim.phi, u, &modes[m].cls);
            if (shapes) memcpy(&shapes[(size_t)n * m], u, (size_t)n * sizeof *u);
            ++m;
        }
        *nmodes = m;
    }
    free(lambda), free(z), free(ord), free(mass);
    shift_invert_free(&si);
    return st;
}
