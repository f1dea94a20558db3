/* Output of the rig jobs: folders, CSV time series with progress, JSON summaries, plots. */
#ifndef ROTYRE_CLI_RIG_OUTPUT_H
#define ROTYRE_CLI_RIG_OUTPUT_H

#include <stdio.h>

#include "rotyre/rotyre.h"
#include "wall_clock.h"

/** Default tyre: the shipped 205/55 R16 (path fixed at build time). */
const char *cli_default_tyre(void);

/**
 * Load the property file for job `job` and create the output folder `out` (NULL: none):
 * prints the file's warnings, and on failure the reason. NULL on failure.
 */
rotyre_tyre *cli_open_tyre(const char *job, const char *file, const char *out);

/** FNOMIN of the loaded tyre [N] (4000 N when the file has none). */
double cli_nominal_load(const rotyre_tyre *t);

/** Open out/name for writing; prints the reason on failure. */
FILE *cli_open_out(const char *dir, const char *name);

/** Sample sink: writes the time-series CSV line by line (flushed, so a failure keeps it)
 *  and shows progress on a terminal. */
typedef struct cli_series {
    FILE *csv;
    double t_end, wall0;
    long n;
    int tty;
    double sum_F[3], sum_M[3], sum_spin; /* running sums over the samples after t_avg */
    double t_avg;
    long n_avg;
    double Fz_min, Fz_max, Fx_min, Fx_max;
    int keep;                 /* keep Fz and spin of every sample (for spectra) */
    double *fz, *spin, rate, t_first;
    long cap;
} cli_series;

int cli_series_open(cli_series *s, const char *dir, double t_end);
int cli_series_sample(void *user, const rotyre_sample *smp);
void cli_series_close(cli_series *s);

/**
 * Peak frequency of the spectrum of the kept Fz (which 0) or rim spin (which 1) in [f0, f1]
 * from 5 ms on (after a pulse); NAN if not kept or no peak.
 */
double cli_series_peak(const cli_series *s, int which, double f0, double f1);

/** Run gnuplot on a script (when installed); returns 0 if a PNG was made. */
int cli_gnuplot(const char *dir, const char *script_name, const char *script);

/** Append `"key": value` pairs; finite numbers or null. */
void cli_json_num(FILE *f, const char *key, double v, int last);
void cli_json_str(FILE *f, const char *key, const char *v, int last);
/** Open DIR/summary.json and write its head: "{", job, status and (on failure) message. NULL: not opened. */
FILE *cli_summary_open(const char *dir, const char *job, int status, const char *message);
void cli_json_stats(FILE *f, const rotyre_run_stats *st, int last);

#endif
