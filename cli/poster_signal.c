#include "poster_signal.h"

#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "libguard.h"

/* xorshift64*: a reproducible stream per seed (no global state) */
static double uniform(uint64_t *s)
{
    *s ^= *s >> 12, *s ^= *s << 25, *s ^= *s >> 27;
    return ((*s * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

double *poster_signal(const signal_opts *o, int *n_out)
{
    const int n = (int)floor(o->duration * o->rate) + 1;
    if (n < 2) return NULL;
    double *z = malloc((size_t)n * sizeof *z);
    if (!z) return NULL;
    const double dt = 1.0 / o->rate;
    if (o->kind == SIG_SINE) {
        for (int k = 0; k < n; ++k) z[k] = o->peak * sin(2 * M_PI * o->freq * k * dt);
    } else if (o->kind == SIG_PULSE) {
        /* half sine: energy up to about 1 / width */
        for (int k = 0; k < n; ++k) {
            const double t = k * dt - 1e-3;
            z[k] = (t > 0 && t < o->width) ? o->peak * sin(M_PI * t / o->width) : 0.0;
        }
    } else if (o->kind == SIG_SWEEP) {
        const double T = o->duration, c = (o->f1 - o->f0) / T;
        for (int k = 0; k < n; ++k) {
            const double t = k * dt;
            z[k] = o->peak * sin(2 * M_PI * (o->f0 * t + 0.5 * c * t * t));
        }
    } else {
        /* random phases, amplitude ~ 1/sqrt(f) in [f0, f1]: pink (equal power per octave) */
        const int nf = n / 2 + 1;
        fftw_complex *Z = fftw_malloc((size_t)nf * sizeof *Z);
        if (!Z) {
            free(z);
            return NULL;
        }
        rt_fftw_planner_safe();
        fftw_plan pl = fftw_plan_dft_c2r_1d(n, Z, z, FFTW_ESTIMATE);
        uint64_t s = 0x9E3779B97F4A7C15ull ^ (uint64_t)o->seed;
        for (int k = 0; k < nf; ++k) {
            const double f = k * o->rate / n;
            const double ph = 2 * M_PI * uniform(&s);
            Z[k] = (f >= o->f0 && f <= o->f1 && k > 0) ? (cos(ph) + I * sin(ph)) / sqrt(f) : 0.0;
        }
        fftw_execute(pl);
        fftw_destroy_plan(pl);
        fftw_free(Z);
        double mx = 0;
        for (int k = 0; k < n; ++k) mx = fmax(mx, fabs(z[k]));
        for (int k = 0; k < n; ++k) z[k] *= o->peak / (mx > 0 ? mx : 1);
    }
    *n_out = n;
    return z;
}
