/* Peak picking on a zero-padded periodogram. */
#include "spectrum_peak.h"

#include <math.h>
#include <stdlib.h>

#include "rotyre/rotyre.h"
#include "welch.h"

int rt_spectrum_peak(const double *x, size_t n, double fs, double fmin, double fmax, double df, double *f_peak,
                     double *amp, rt_err *e)
{
    if (n < 8 || !(fs > 0) || !(df > 0) || !(fmin >= 0) || !(fmax > fmin) || fmax > 0.5 * fs)
        return rt_err_set(e, ROTYRE_E_ARG, "spectrum peak: %zu samples at %g Hz, band %g-%g Hz, resolution %g Hz", n, fs,
                          fmin, fmax, df);
    size_t nfft = (size_t)ceil(fs / df);
    if (nfft < n) nfft = n;
    double *y = malloc(n * sizeof *y), *p = malloc((nfft / 2 + 1) * sizeof *p);
    if (!y || !p) {
        free(y), free(p);
        return rt_err_set(e, ROTYRE_E_NOMEM, "spectrum peak: out of memory");
    }
    /* the response settles to a static value: remove it so that the step does not mask the peak */
    for (size_t k = 0; k < n; ++k) y[k] = x[k] - x[n - 1];
    rt_welch_opts o = {n, nfft, 0, fs, RT_WINDOW_RECT, 0, 0};
    int st = rt_welch_psd(y, n, &o, NULL, p, e);
    if (!st) {
        const double dfr = fs / (double)nfft;
        size_t k0 = (size_t)ceil(fmin / dfr), k1 = (size_t)floor(fmax / dfr), kb = k0;
        if (k0 < 1) k0 = 1, kb = 1;
        for (size_t k = k0; k <= k1; ++k)
            if (p[k] > p[kb]) kb = k;
        double shift = 0.0;
        if (kb > k0 && kb < k1 && p[kb - 1] > 0 && p[kb + 1] > 0 && p[kb] > 0) {
            const double a = log(p[kb - 1]), b = log(p[kb]), c = log(p[kb + 1]);
            const double den = a - 2 * b + c;
            if (den < 0) shift = 0.5 * (a - c) / den;
        }
        *f_peak = (kb + shift) * dfr;
        if (amp) *amp = sqrt(p[kb]);
        if (kb == k0 || kb == k1)
            st = rt_err_set(e, ROTYRE_E_SOLVER, "spectrum peak: the largest value in %g-%g Hz is at the band edge (%g Hz)",
                            fmin, fmax, *f_peak);
    }
    free(y), free(p);
    return st;
}
