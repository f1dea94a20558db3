/* Welch spectral estimator on FFTW r2c transforms; scaling and conventions in welch.h. */
#include "welch.h"

/* welch.h includes <complex.h> first, so fftw_complex is the C99 double complex */
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "libguard.h"
#include "rotyre/rotyre.h"

struct rt_welch {
    rt_welch_opts o;
    size_t nfreq;
    double *win;          /* nwin window samples */
    double u;             /* sum of window squares */
    double *buf;          /* nfft real input (zero padded) */
    fftw_complex *X, *Y;  /* nfreq spectra of the current segment */
    fftw_plan plan_x, plan_y;
};

static void make_window(rt_window type, int periodic, size_t n, double *w)
{
    /* symmetric windows divide by L-1 (MATLAB default for pwelch); periodic by L */
    double den = periodic ? (double)n : (double)(n - 1);
    for (size_t j = 0; j < n; ++j) {
        double c = cos(2.0 * M_PI * (double)j / den);
        switch (type) {
        case RT_WINDOW_HANN: w[j] = 0.5 - 0.5 * c; break;
        case RT_WINDOW_HAMMING: w[j] = 0.54 - 0.46 * c; break;
        default: w[j] = 1.0; break;
        }
    }
}

int rt_welch_new(const rt_welch_opts *o, rt_welch **out, rt_err *e)
{
    *out = NULL;
    if (!o) return rt_err_set(e, ROTYRE_E_ARG, "welch: NULL options");
    rt_welch_opts q = *o;
    if (q.nfft == 0) q.nfft = q.nwin;
    if (q.nwin < 2) return rt_err_set(e, ROTYRE_E_ARG, "welch: window length %zu < 2", q.nwin);
    if (q.nfft < q.nwin)
        return rt_err_set(e, ROTYRE_E_ARG, "welch: nfft %zu is shorter than the window (%zu)", q.nfft, q.nwin);
    if (q.noverlap >= q.nwin)
        return rt_err_set(e, ROTYRE_E_ARG, "welch: overlap %zu must be less than the window length %zu",
                          q.noverlap, q.nwin);
    if (!(q.fs > 0.0) || !isfinite(q.fs))
        return rt_err_set(e, ROTYRE_E_ARG, "welch: sampling rate must be finite and > 0");
    if (q.window != RT_WINDOW_HANN && q.window != RT_WINDOW_HAMMING && q.window != RT_WINDOW_RECT)
        return rt_err_set(e, ROTYRE_E_ARG, "welch: unknown window type %d", (int)q.window);
    if (q.nfft > (size_t)1 << 30) return rt_err_set(e, ROTYRE_E_ARG, "welch: nfft %zu too large", q.nfft);

    rt_welch *w = calloc(1, sizeof *w);
    if (!w) return rt_err_set(e, ROTYRE_E_NOMEM, "welch: out of memory");
    w->o = q;
    w->nfreq = q.nfft / 2 + 1;
    w->win = malloc(q.nwin * sizeof *w->win);
    w->buf = fftw_malloc(q.nfft * sizeof *w->buf);
    w->X = fftw_malloc(w->nfreq * sizeof *w->X);
    w->Y = fftw_malloc(w->nfreq * sizeof *w->Y);
    if (!w->win || !w->buf || !w->X || !w->Y) {
        rt_welch_free(w);
        return rt_err_set(e, ROTYRE_E_NOMEM, "welch: out of memory");
    }
    make_window(q.window, q.periodic, q.nwin, w->win);
    w->u = 0.0;
    for (size_t j = 0; j < q.nwin; ++j) w->u += w->win[j] * w->win[j];
    /* FFTW_ESTIMATE: no measuring, so buffers need not be filled and results are reproducible */
    rt_fftw_planner_safe();
    w->plan_x = fftw_plan_dft_r2c_1d((int)q.nfft, w->buf, w->X, FFTW_ESTIMATE);
    w->plan_y = fftw_plan_dft_r2c_1d((int)q.nfft, w->buf, w->Y, FFTW_ESTIMATE);
    if (!w->plan_x || !w->plan_y) {
        rt_welch_free(w);
        return rt_err_set(e, ROTYRE_E_NOMEM, "welch: FFTW could not plan a transform of length %zu", q.nfft);
    }
    *out = w;
    return ROTYRE_OK;
}

void rt_welch_free(rt_welch *w)
{
    if (!w) return;
    if (w->plan_x) fftw_destroy_plan(w->plan_x);
    if (w->plan_y) fftw_destroy_plan(w->plan_y);
    free(w->win);
    fftw_free(w->buf);
    fftw_free(w->X);
    fftw_free(w->Y);
    free(w);
}

size_t rt_welch_nfreq(const rt_welch *w) { return w->nfreq; }

void rt_welch_freqs(const rt_welch *w, double *f)
{
    for (size_t k = 0; k < w->nfreq; ++k) f[k] = (double)k * w->o.fs / (double)w->o.nfft;
}

size_t rt_welch_nseg(const rt_welch *w, size_t n)
{
    if (n < w->o.nwin) return 0;
    return (n - w->o.noverlap) / (w->o.nwin - w->o.noverlap);
}

/* Window one segment into buf (zero padded) and transform it. */
static void segment(rt_welch *w, const double *s, fftw_plan plan)
{
    size_t L = w->o.nwin;
    double mean = 0.0;
    if (w->o.detrend_mean) {
        for (size_t j = 0; j < L; ++j) mean += s[j];
        mean /= (double)L;
    }
    for (size_t j = 0; j < L; ++j) w->buf[j] = (s[j] - mean) * w->win[j];
    for (size_t j = L; j < w->o.nfft; ++j) w->buf[j] = 0.0;
    fftw_execute(plan);
}

int rt_welch_run(rt_welch *w, const double *x, const double *y, size_t n, double *pxx, double *pyy,
                 double complex *pxy, rt_err *e)
{
    if (!w || !x) return rt_err_set(e, ROTYRE_E_ARG, "welch: NULL input");
    if ((pyy || pxy) && !y) return rt_err_set(e, ROTYRE_E_ARG, "welch: Pyy/Pxy need a second signal");
    size_t K = rt_welch_nseg(w, n);
    if (K == 0)
        return rt_err_set(e, ROTYRE_E_ARG, "welch: %zu samples are fewer than one window (%zu)", n, w->o.nwin);
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(x[i]) || (y && !isfinite(y[i])))
            return rt_err_set(e, ROTYRE_E_ARG, "welch: sample %zu is not finite", i);
    size_t nf = w->nfreq, step = w->o.nwin - w->o.noverlap;
    if (pxx) memset(pxx, 0, nf * sizeof *pxx);
    if (pyy) memset(pyy, 0, nf * sizeof *pyy);
    if (pxy)
        for (size_t k = 0; k < nf; ++k) pxy[k] = 0.0;
    for (size_t s = 0; s < K; ++s) {
        const size_t off = s * step;
        segment(w, x + off, w->plan_x);
        if (y) segment(w, y + off, w->plan_y);
        for (size_t k = 0; k < nf; ++k) {
            double xr = creal(w->X[k]), xi = cimag(w->X[k]);
            if (pxx) pxx[k] += xr * xr + xi * xi;
            if (y) {
                double yr = creal(w->Y[k]), yi = cimag(w->Y[k]);
                if (pyy) pyy[k] += yr * yr + yi * yi;
                /* conj(X) * Y */
                if (pxy) pxy[k] += (xr * yr + xi * yi) + I * (xr * yi - xi * yr);
            }
        }
    }
    /* density scaling; one-sided: double all bins that have a negative-frequency twin */
    double scale = 1.0 / (w->o.fs * w->u * (double)K);
    for (size_t k = 0; k < nf; ++k) {
        int twin = k > 0 && !(w->o.nfft % 2 == 0 && k == nf - 1);
        double c = (twin ? 2.0 : 1.0) * scale;
        if (pxx) pxx[k] *= c;
        if (pyy) pyy[k] *= c;
        if (pxy) pxy[k] *= c;
    }
    return ROTYRE_OK;
}

int rt_welch_psd(const double *x, size_t n, const rt_welch_opts *o, double *f, double *pxx, rt_err *e)
{
    return rt_welch_csd(x, NULL, n, o, f, pxx, NULL, NULL, e);
}

int rt_welch_csd(const double *x, const double *y, size_t n, const rt_welch_opts *o, double *f,
                 double *pxx, double *pyy, double complex *pxy, rt_err *e)
{
    rt_welch *w;
    int st = rt_welch_new(o, &w, e);
    if (st) return st;
    if (f) rt_welch_freqs(w, f);
    st = rt_welch_run(w, x, y, n, pxx, pyy, pxy, e);
    rt_welch_free(w);
    return st;
}

int rt_welch_tfestimate(const double *x, const double *y, size_t n, const rt_welch_opts *o, double *f,
                        double complex *h1, double *coh, rt_err *e)
{
    rt_welch *w;
    int st = rt_welch_new(o, &w, e);
    if (st) return st;
    const size_t nf = rt_welch_nfreq(w);
    double *pxx = malloc(2 * nf * sizeof *pxx);
    if (!pxx) {
        rt_welch_free(w);
        return rt_err_set(e, ROTYRE_E_NOMEM, "welch: no memory for %zu frequencies", nf);
    }
    double *pyy = pxx + nf;
    if (f) rt_welch_freqs(w, f);
    st = rt_welch_run(w, x, y, n, pxx, pyy, h1, e);
    for (size_t k = 0; !st && k < nf; ++k) {
        const double complex pxy = h1[k];
        const int defined = pxx[k] > 0.0 && pyy[k] > 0.0;
        h1[k] = defined ? pxy / pxx[k] : 0.0;
        if (coh) coh[k] = defined ? creal(pxy * conj(pxy)) / (pxx[k] * pyy[k]) : 0.0;
    }
    free(pxx);
    rt_welch_free(w);
    return st;
}
