/* Poster-rig excitation signals: sine, linear sine sweep, pink noise (FFTW shaped), half-sine pulse. */
#ifndef ROTYRE_CLI_POSTER_SIGNAL_H
#define ROTYRE_CLI_POSTER_SIGNAL_H

typedef enum { SIG_SINE, SIG_SWEEP, SIG_PINK, SIG_PULSE } signal_kind;

typedef struct signal_opts {
    signal_kind kind;
    double peak;        /* peak displacement [m] */
    double freq;        /* sine [Hz] */
    double f0, f1;      /* sweep, and the pink-noise band [Hz] */
    double width;       /* pulse: duration of the half sine [s] (it starts at 1 ms) */
    double rate;        /* samples per second */
    double duration;    /* [s] */
    unsigned seed;
} signal_opts;

/** Samples z[0..n-1] at k / rate (malloc'd); NULL on error. */
double *poster_signal(const signal_opts *o, int *n);

#endif
