/*
 * Welch spectral estimates (FFTW): auto-spectra Pxx, Pyy and the complex cross-spectrum Pxy
 * of two equally sampled signals, averaged over windowed, overlapping segments.
 *
 * Scaling is MATLAB's pwelch/cpsd "psd" scaling, one-sided for real signals:
 *   P(f_k) = c_k / (fs * U * K) * sum_segments conj(X_k) * Y_k,   U = sum_j w_j^2,
 * with c_k = 2 for 0 < f_k < fs/2 and c_k = 1 at DC and (even nfft) Nyquist, so that
 * sum_k Pxx(f_k) * df (df = fs/nfft) equals the mean square of the (windowed) signal:
 * integrating Pxx over f gives the variance. Units: [x]^2 / [fs].
 *
 * Cross-spectrum convention: Pxy = E[conj(X) Y] (Bendat & Piersol G_xy), so the H1
 * transfer estimate from x (input) to y (output) is H1 = Pxy / Pxx and the magnitude
 * squared coherence is |Pxy|^2 / (Pxx Pyy). (MATLAB's tfestimate forms the same quotient.)
 *
 * FFTW planning is not thread-safe; plans are made with FFTW_ESTIMATE in rt_welch_new.
 * Running an existing plan (rt_welch_run) is re-entrant for different rt_welch objects.
 */
#ifndef RT_WELCH_H
#define RT_WELCH_H

#include <complex.h>
#include <stddef.h>

#include "rt_error.h"

typedef enum rt_window {
    RT_WINDOW_HANN = 0,    /* 0.5 - 0.5 cos(2 pi j / (L-1)), MATLAB hann(L) */
    RT_WINDOW_HAMMING,     /* 0.54 - 0.46 cos(2 pi j / (L-1)), MATLAB hamming(L) */
    RT_WINDOW_RECT         /* all ones */
} rt_window;

typedef struct rt_welch_opts {
    size_t nwin;      /* segment (window) length, >= 2 */
    size_t nfft;      /* FFT length >= nwin (zero padding); 0 = nwin */
    size_t noverlap;  /* samples shared by consecutive segments, < nwin */
    double fs;        /* sampling rate [samples per unit of the abscissa], > 0 */
    rt_window window;
    int periodic;     /* 1: periodic window (denominator L instead of L-1) */
    int detrend_mean; /* 1: subtract each segment's mean before windowing (pwelch: 0) */
} rt_welch_opts;

typedef struct rt_welch rt_welch;

/** Plan an estimator (window, FFT plan, work buffers). */
int rt_welch_new(const rt_welch_opts *o, rt_welch **out, rt_err *e);
void rt_welch_free(rt_welch *w);

/** Number of one-sided frequencies: nfft/2 + 1. */
size_t rt_welch_nfreq(const rt_welch *w);
/** Frequencies f_k = k fs / nfft, k = 0..nfreq-1. */
void rt_welch_freqs(const rt_welch *w, double *f);
/** Segments used for n samples: floor((n - noverlap) / (nwin - noverlap)), 0 if n < nwin. */
size_t rt_welch_nseg(const rt_welch *w, size_t n);

/**
 * Estimate from n samples of x (and y, may be NULL). Any of pxx, pyy, pxy may be NULL
 * (pyy, pxy need y). Outputs have rt_welch_nfreq() entries. Errors: too few samples,
 * non-finite input.
 */
int rt_welch_run(rt_welch *w, const double *x, const double *y, size_t n, double *pxx, double *pyy,
                 double complex *pxy, rt_err *e);

/** One-shot auto-spectrum: plans, runs, frees. f may be NULL. */
int rt_welch_psd(const double *x, size_t n, const rt_welch_opts *o, double *f, double *pxx, rt_err *e);

/** One-shot auto- and cross-spectra of x and y. f, pxx, pyy may be NULL. */
int rt_welch_csd(const double *x, const double *y, size_t n, const rt_welch_opts *o, double *f,
                 double *pxx, double *pyy, double complex *pxy, rt_err *e);

/**
 * The H1 transfer estimate from input x to output y and the magnitude-squared coherence
 * (MATLAB's tfestimate and mscohere with the same options): H1 = Pxy / Pxx,
 * coh = |Pxy|^2 / (Pxx Pyy). f, coh may be NULL. A bin where Pxx or Pyy is 0 gets H1 = 0,
 * coh = 0. Errors as rt_welch_run.
 */
int rt_welch_tfestimate(const double *x, const double *y, size_t n, const rt_welch_opts *o, double *f,
                        double complex *h1, double *coh, rt_err *e);

#endif
