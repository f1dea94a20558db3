/* A residual with fixed poles, fitted by linear least squares (docs/theory.md §17.2.3). */
#include "pole_residual.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"

void rt_pole_residual_poles(int npole, double decay, double f_span_hz, double complex *pole)
{
    for (int j = 0; j < npole; ++j) pole[j] = CMPLX(-decay, 2 * M_PI * (j + 0.5) * f_span_hz / npole);
}

/* the 2 + 2 npole real basis functions at s: 1, s, and per pole 1/(s-p) + 1/(s-conj p),
 * i (1/(s-p) - 1/(s-conj p)) (coefficients a, b: C = a + i b) */
static void basis(int npole, const double complex *pole, double complex s, double complex *b)
{
    b[0] = 1, b[1] = s;
    for (int j = 0; j < npole; ++j) {
        const double complex u = 1.0 / (s - pole[j]), v = 1.0 / (s - conj(pole[j]));
        b[2 + 2 * j] = u + v, b[3 + 2 * j] = I * (u - v);
    }
}

void rt_pole_residual_free(rt_pole_residual *pr)
{
    free(pr->pole), free(pr->r0), free(pr->r1), free(pr->c);
    memset(pr, 0, sizeof *pr);
}

int rt_pole_residual_fit(rt_pole_residual *pr, int npole, const double complex *pole, int ny, int nu, int nf,
                         const double *f_hz, const double complex *R, rt_err *e)
{
    memset(pr, 0, sizeof *pr);
    const int nb = 2 + 2 * npole, m = 2 * nf;
    if (npole < 1 || npole > RT_POLE_RESIDUAL_MAX || ny < 1 || nu < 1 || m < nb || !pole || !f_hz || !R)
        return rt_err_set(e, ROTYRE_E_ARG, "pole residual: %d poles from %d frequencies (need 1..%d and nf >= %d)",
                          npole, nf, RT_POLE_RESIDUAL_MAX, 1 + npole);
    const size_t blk = (size_t)ny * nu;
    double *a = malloc((size_t)m * nb * sizeof *a), *rhs = malloc((size_t)m * blk * sizeof *rhs);
    double scale[2 + 2 * RT_POLE_RESIDUAL_MAX];
    double complex b[2 + 2 * RT_POLE_RESIDUAL_MAX];
    pr->pole = malloc((size_t)npole * sizeof *pr->pole);
    pr->r0 = malloc(blk * sizeof *pr->r0), pr->r1 = malloc(blk * sizeof *pr->r1);
    pr->c = malloc((size_t)npole * blk * sizeof *pr->c);
    int st = ROTYRE_OK;
    if (!a || !rhs || !pr->pole || !pr->r0 || !pr->r1 || !pr->c) {
        st = rt_err_set(e, ROTYRE_E_NOMEM, "pole residual: out of memory");
        goto done;
    }
    memcpy(pr->pole, pole, (size_t)npole * sizeof *pole);
    pr->npole = npole, pr->ny = ny, pr->nu = nu;
    /* rows: Re at the nf frequencies, then Im */
    for (int k = 0; k < nf; ++k) {
        if (!isfinite(f_hz[k])) {
            st = rt_err_set(e, ROTYRE_E_ARG, "pole residual: frequency %d is not finite", k);
            goto done;
        }
        basis(npole, pole, CMPLX(0, 2 * M_PI * f_hz[k]), b);
        for (int c = 0; c < nb; ++c) a[(size_t)c * m + k] = creal(b[c]), a[(size_t)c * m + nf + k] = cimag(b[c]);
    }
    for (int c = 0; c < nb; ++c) { /* unit columns: 1, s and the poles' terms differ by orders of magnitude */
        double s2 = 0;
        for (int r = 0; r < m; ++r) s2 += a[(size_t)c * m + r] * a[(size_t)c * m + r];
        scale[c] = sqrt(s2);
        if (!(scale[c] > 0)) {
            st = rt_err_set(e, ROTYRE_E_ARG, "pole residual: basis function %d vanishes at the frequencies", c);
            goto done;
        }
        for (int r = 0; r < m; ++r) a[(size_t)c * m + r] /= scale[c];
    }
    for (size_t q = 0; q < blk; ++q)
        for (int k = 0; k < nf; ++k) {
            const double complex v = R[(size_t)k * blk + q];
            if (!isfinite(creal(v)) || !isfinite(cimag(v))) {
                st = rt_err_set(e, ROTYRE_E_ARG, "pole residual: sample %d of entry %zu is not finite", k, q);
                goto done;
            }
            rhs[q * m + k] = creal(v), rhs[q * m + nf + k] = cimag(v);
        }
    const lapack_int info = LAPACKE_dgels(LAPACK_COL_MAJOR, 'N', m, nb, (lapack_int)blk, a, m, rhs, m);
    if (info) {
        st = rt_err_set(e, ROTYRE_E_SOLVER, "pole residual: LAPACK dgels info %d (%d frequencies, %d poles)", (int)info,
                        nf, npole);
        goto done;
    }
    for (size_t q = 0; q < blk; ++q) {
        const double *x = rhs + q * m;
        pr->r0[q] = x[0] / scale[0], pr->r1[q] = x[1] / scale[1];
        for (int j = 0; j < npole; ++j)
            pr->c[(size_t)j * blk + q] = CMPLX(x[2 + 2 * j] / scale[2 + 2 * j], x[3 + 2 * j] / scale[3 + 2 * j]);
    }
done:
    free(a), free(rhs);
    if (st) rt_pole_residual_free(pr);
    return st;
}

void rt_pole_residual_add(const rt_pole_residual *pr, double complex s, double complex *G)
{
    const size_t blk = (size_t)pr->ny * pr->nu;
    for (size_t q = 0; q < blk; ++q) G[q] += pr->r0[q] + s * pr->r1[q];
    for (int j = 0; j < pr->npole; ++j) {
        const double complex u = 1.0 / (s - pr->pole[j]), v = 1.0 / (s - conj(pr->pole[j]));
        const double complex *c = pr->c + (size_t)j * blk;
        for (size_t q = 0; q < blk; ++q) G[q] += c[q] * u + conj(c[q]) * v;
    }
}
