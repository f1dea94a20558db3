/*
 * Resonance peaks of a sampled magnitude curve |H(f)| (a transfer function or its estimate):
 * local maxima whose topographic prominence in dB is at least a threshold, with frequency and
 * level refined by a parabola through the log-magnitudes of the peak sample and its two
 * neighbours (docs/theory.md §18.2). Used to match the resonances of the linear model's G with
 * those of the nonlinear tyre's H1 estimate.
 */
#ifndef RT_RESONANCE_PEAKS_H
#define RT_RESONANCE_PEAKS_H

#include <stddef.h>

typedef struct rt_peak {
    double f;             /* refined frequency [Hz] */
    double mag;           /* refined magnitude (units of the curve) */
    double prominence_db; /* height above the higher of the two bounding minima [dB] */
    size_t k;             /* index of the sample at the maximum */
} rt_peak;

/**
 * Peaks of mag[0..n-1] at ascending f[0..n-1] with f in [f_lo, f_hi] and prominence at least
 * min_prom_db; the bounding minima are searched over the whole curve (a peak's base on each
 * side: the lowest sample before the curve rises above the peak again, or the curve's end).
 * Writes up to cap peaks in ascending frequency and returns how many there are (may exceed
 * cap). Samples that are not finite or not positive end a search like a higher sample would
 * not: they are skipped as bases and never peaks.
 */
int rt_resonance_peaks(const double *f, const double *mag, size_t n, double f_lo, double f_hi, double min_prom_db,
                       rt_peak *out, int cap);

#endif
