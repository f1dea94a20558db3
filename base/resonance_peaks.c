/* Resonance peaks of a magnitude curve (resonance_peaks.h, docs/theory.md §18.2). */
#include "resonance_peaks.h"

#include <math.h>

static int usable(double m) { return isfinite(m) && m > 0.0; }

static double db(double m) { return 20.0 * log10(m); }

/* lowest dB value from k going in direction step until a sample above mag[k] or the end */
static double base_db(const double *mag, size_t n, size_t k, int step)
{
    double lo = db(mag[k]);
    for (long i = (long)k + step; i >= 0 && i < (long)n; i += step) {
        if (!usable(mag[i])) continue;
        if (mag[i] > mag[k]) break;
        lo = fmin(lo, db(mag[i]));
    }
    return lo;
}

/* parabola through (f[k-1..k+1], log mag): vertex, kept inside the bracket */
static void refine(const double *f, const double *mag, size_t n, size_t k, rt_peak *p)
{
    p->f = f[k], p->mag = mag[k];
    if (k == 0 || k + 1 >= n || !usable(mag[k - 1]) || !usable(mag[k + 1])) return;
    const double x0 = f[k - 1] - f[k], x2 = f[k + 1] - f[k];
    const double y0 = log(mag[k - 1]), y1 = log(mag[k]), y2 = log(mag[k + 1]);
    /* y = y1 + b x + c x^2 through the three points */
    const double d0 = (y0 - y1) / x0, d2 = (y2 - y1) / x2;
    const double c = (d2 - d0) / (x2 - x0), b = d0 - c * x0;
    if (!(c < 0.0)) return;
    double xv = -b / (2.0 * c);
    if (xv < x0) xv = x0;
    if (xv > x2) xv = x2;
    p->f = f[k] + xv;
    p->mag = exp(y1 + b * xv + c * xv * xv);
}

int rt_resonance_peaks(const double *f, const double *mag, size_t n, double f_lo, double f_hi, double min_prom_db,
                       rt_peak *out, int cap)
{
    int count = 0;
    for (size_t k = 0; k < n; ++k) {
        if (!(f[k] >= f_lo && f[k] <= f_hi) || !usable(mag[k])) continue;
        /* a maximum: not below the previous usable sample, above the next one (plateaus
           count once, at their last sample) */
        long a = (long)k - 1, b = (long)k + 1;
        while (a >= 0 && !usable(mag[a])) --a;
        while (b < (long)n && !usable(mag[b])) ++b;
        if (a >= 0 && mag[a] > mag[k]) continue;
        if (b < (long)n && mag[b] >= mag[k]) continue;
        if (a < 0 || b >= (long)n) continue; /* the curve's ends are not resonances */
        const double prom = db(mag[k]) - fmax(base_db(mag, n, k, -1), base_db(mag, n, k, +1));
        if (!(prom >= min_prom_db)) continue;
        if (count < cap) {
            rt_peak *p = &out[count];
            refine(f, mag, n, k, p);
            p->prominence_db = prom;
            p->k = k;
        }
        ++count;
    }
    return count;
}
