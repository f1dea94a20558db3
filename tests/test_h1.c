/*
 * The H1 estimator with coherence (base/welch.c rt_welch_tfestimate) and the resonance peak
 * picker (base/resonance_peaks.c), on a digital resonator whose frequency response is known
 * exactly: y = H x + noise with white x, at the poster's defaults (10 kHz, Hamming 4096,
 * overlap 2048). Checks what docs/theory.md §18 states about the estimator: H1 is unbiased by
 * output noise, the coherence is S / (S + N), and at a resonance narrower than a few bins the
 * window's own smoothing lowers the peak by sigma_f^2 / (zeta f_n)^2 (sigma_f^2 = 0.266 bins^2
 * for Hamming).
 */
#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "check.h"
#include "resonance_peaks.h"
#include "rotyre/rotyre.h"
#include "welch.h"

static uint64_t st_ = 0x2545F4914F6CDD1DULL;
static double unif(void)
{
    st_ ^= st_ >> 12, st_ ^= st_ << 25, st_ ^= st_ >> 27;
    return ((double)((st_ * 2685821657736338717ULL) >> 11) + 0.5) * 0x1.0p-53;
}
static double gauss(void) { return sqrt(-2.0 * log(unif())) * cos(2.0 * M_PI * unif()); }

/* resonator with poles r e^{+-i th}: y[n] = g x[n] + 2 r cos(th) y[n-1] - r^2 y[n-2] */
typedef struct resonator {
    double g, a1, a2;
} resonator;

static resonator resonator_make(double fn, double zeta, double fs)
{
    const double wn = 2.0 * M_PI * fn, T = 1.0 / fs;
    const double r = exp(-zeta * wn * T), th = wn * T * sqrt(1.0 - zeta * zeta);
    resonator q = {1.0, -2.0 * r * cos(th), r * r};
    q.g = 1.0 + q.a1 + q.a2; /* unit gain at DC */
    return q;
}

static double complex resonator_h(const resonator *q, double f, double fs)
{
    const double complex z1 = cexp(-I * 2.0 * M_PI * f / fs);
    return q->g / (1.0 + q->a1 * z1 + q->a2 * z1 * z1);
}

/* the exact peak of |H| by golden-section search in [a, b] */
static size_t rt_welch_nseg_for(size_t n, size_t L, size_t ov) { return (n - ov) / (L - ov); }

static double resonator_peak(const resonator *q, double fs, double a, double b)
{
    const double gr = 0.5 * (sqrt(5.0) - 1.0);
    double c = b - gr * (b - a), d = a + gr * (b - a);
    for (int it = 0; it < 200; ++it) {
        if (cabs(resonator_h(q, c, fs)) > cabs(resonator_h(q, d, fs))) b = d;
        else a = c;
        c = b - gr * (b - a), d = a + gr * (b - a);
    }
    return 0.5 * (a + b);
}

int main(void)
{
    rt_err e = {{0}};
    const double fs = 1e4, fn = 80.0, zeta = 0.05;
    const resonator q = resonator_make(fn, zeta, fs);
    const double f_true = resonator_peak(&q, fs, 50.0, 110.0), h_true = cabs(resonator_h(&q, f_true, fs));

    /* 1. the peak picker on the exact curve sampled at the Welch bins (2.44 Hz): the parabola
          in log-magnitude through three bins of a resonance 3.3 bins wide (half-power) */
    {
        const size_t nf = 2049;
        double f[2049], m[2049];
        double worst_f = 0.0, worst_db = 0.0;
        for (int shift = 0; shift < 8; ++shift) { /* the peak at 8 positions between two bins */
            const double df = fs / 4096.0, off = shift * df / 8.0;
            for (size_t k = 0; k < nf; ++k) f[k] = k * df + off, m[k] = cabs(resonator_h(&q, f[k], fs));
            rt_peak p[4];
            const int np = rt_resonance_peaks(f, m, nf, 5.0, 250.0, 1.0, p, 4);
            CHECK_MSG(np == 1, "%d peaks in 5-250 Hz, want 1", np);
            if (np < 1) continue;
            worst_f = fmax(worst_f, fabs(p[0].f / f_true - 1.0));
            worst_db = fmax(worst_db, fabs(20.0 * log10(p[0].mag / h_true)));
        }
        /* a Lorentzian's log is not a parabola: measured 0.12 % and 0.10 dB, bounds twice that
           and far inside the poster acceptance (2 %, 1.5 dB) */
        CHECK_MSG(worst_f < 2.6e-3, "refined peak frequency off by %g", worst_f);
        CHECK_MSG(worst_db < 0.2, "refined peak level off by %g dB", worst_db);
        printf("peak picker on the exact curve at 2.44 Hz bins: frequency %.2e, level %.3f dB\n", worst_f, worst_db);
    }

    /* 2. prominence: a 0.5 dB ripple is no resonance at 1 dB, and the curve's ends are none */
    {
        double f[200], m[200];
        for (int k = 0; k < 200; ++k) f[k] = k, m[k] = (1.0 + 0.03 * sin(k * 0.5)) / (1.0 + 0.001 * k);
        rt_peak p[8];
        CHECK(rt_resonance_peaks(f, m, 200, 0.0, 200.0, 1.0, p, 8) == 0);
        CHECK(rt_resonance_peaks(f, m, 200, 0.0, 200.0, 0.1, p, 8) > 0);
        m[57] = NAN, m[58] = -1.0; /* unusable samples are skipped, never peaks */
        const int np = rt_resonance_peaks(f, m, 200, 0.0, 200.0, 0.1, p, 8);
        for (int i = 0; i < np && i < 8; ++i) CHECK(p[i].k != 57 && p[i].k != 58);
    }

    /* 3. H1 and coherence from white noise through the resonator plus output noise */
    {
        const size_t n = (size_t)1 << 21, L = 4096, nf = L / 2 + 1; /* 210 s, 1023 segments */
        const double sig_n = 0.2;
        double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *f = malloc(nf * sizeof *f),
               *coh = malloc(nf * sizeof *coh), *mag = malloc(nf * sizeof *mag);
        double complex *h1 = malloc(nf * sizeof *h1);
        double y1 = 0.0, y2 = 0.0;
        for (size_t i = 0; i < n; ++i) {
            x[i] = gauss();
            const double yi = q.g * x[i] - q.a1 * y1 - q.a2 * y2;
            y2 = y1, y1 = yi;
            y[i] = yi + sig_n * gauss();
        }
        rt_welch_opts o = {.nwin = L, .noverlap = L / 2, .fs = fs, .window = RT_WINDOW_HAMMING};
        CHECK(rt_welch_tfestimate(x, y, n, &o, f, h1, coh, &e) == ROTYRE_OK);
        /* away from the resonance (|H| changes slowly over the window's kernel) H1 is H and the
           coherence S / (S + N) within 4 standard deviations of their scatter over K segments
           (Bendat & Piersol: |H1| relative sqrt((1 - g) / (2 K g)), coherence
           sqrt(2) g (1 - g) / sqrt(K), g the coherence; K = 1023 overlapping segments count as
           about K / 1.4 independent ones for Hamming at 50 %); up to 220 Hz, where the coherence is
           above 0.35 (at low coherence the estimate's distribution is skewed and the large-K
           formula understates it: 5 sd seen at g = 0.14) */
        const double K = (double)rt_welch_nseg_for(n, L, L / 2) / 1.4;
        double worst_h = 0.0, worst_coh = 0.0;
        for (size_t k = 0; k < nf; ++k) {
            mag[k] = cabs(h1[k]);
            if (f[k] < 5.0 || (f[k] > 40.0 && f[k] < 160.0) || f[k] > 220.0) continue;
            const double complex h = resonator_h(&q, f[k], fs);
            const double s = creal(h * conj(h)), g = s / (s + sig_n * sig_n);
            worst_h = fmax(worst_h, cabs(h1[k] / h - 1.0) / sqrt((1.0 - g) / (2.0 * K * g)));
            worst_coh = fmax(worst_coh, fabs(coh[k] - g) / (sqrt(2.0) * g * (1.0 - g) / sqrt(K)));
        }
        CHECK_MSG(worst_h < 4.0, "H1 off H by %g standard deviations", worst_h);
        CHECK_MSG(worst_coh < 4.0, "coherence off S/(S+N) by %g standard deviations", worst_coh);
        /* at the resonance the estimate is the window-smoothed H: the peak lies sigma_f^2 /
           (zeta f_n)^2 = 0.266 bins^2 / (4 Hz)^2 = 9.9 % (0.91 dB) low to first order; the
           frequency is unbiased (the kernel is symmetric) */
        rt_peak p[4];
        const int np = rt_resonance_peaks(f, mag, nf, 5.0, 250.0, 1.0, p, 4);
        CHECK_MSG(np == 1, "%d peaks in H1, want 1", np);
        if (np >= 1) {
            const double bias_db = 20.0 * log10(p[0].mag / h_true), df = fs / L;
            const double want_db = 20.0 * log10(1.0 - 0.266 * df * df / pow(zeta * fn, 2));
            printf("H1 peak %.3f Hz (exact %.3f), level %.3f dB against |H| (first-order window bias %.3f dB)\n",
                   p[0].f, f_true, bias_db, want_db);
            CHECK_MSG(fabs(p[0].f / f_true - 1.0) < 4e-3, "H1 peak at %g Hz, exact %g", p[0].f, f_true);
            CHECK_MSG(fabs(bias_db - want_db) < 0.25, "H1 peak bias %g dB, predicted %g", bias_db, want_db);
        }
        printf("H1 off the resonance: %.2f sd; coherence off S/(S+N): %.2f sd (5-40, 160-220 Hz)\n", worst_h, worst_coh);
        /* errors: too few samples for one segment */
        CHECK(rt_welch_tfestimate(x, y, L - 1, &o, f, h1, coh, &e) == ROTYRE_E_ARG);
        free(x), free(y), free(f), free(coh), free(mag), free(h1);
    }
    return check_failures ? 1 : 0;
}
