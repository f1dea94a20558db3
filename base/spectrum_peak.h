/*
 * The dominant frequency of a transient record in a band: the zero-padded periodogram
 * (rectangular window, so a free decay is not distorted by a taper) of the record minus
 * its final value, its largest bin in [fmin, fmax], refined by a parabola through the
 * log-magnitudes of that bin and its neighbours.
 */
#ifndef RT_SPECTRUM_PEAK_H
#define RT_SPECTRUM_PEAK_H

#include <stddef.h>

#include "rt_error.h"

/**
 * x: n samples at fs [Hz]; df: frequency resolution of the padded spectrum [Hz] (sets nfft).
 * On success *f_peak is the peak frequency and *amp its spectral magnitude.
 */
int rt_spectrum_peak(const double *x, size_t n, double fs, double fmin, double fmax, double df, double *f_peak,
                     double *amp, rt_err *e);

#endif
