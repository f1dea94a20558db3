/* Output of the rig jobs: the tyre and its folder, CSV time series with progress, plots. */
#ifndef ROTYRE_CLI_RIG_OUTPUT_H
#define ROTYRE_CLI_RIG_OUTPUT_H

#include <stdio.h>

#include "out_file.h"
#include "rotyre/rotyre.h"
#include "summary.h"
#include "wall_clock.h"

/** Default tyre: the shipped 205/55 R16 (path fixed at build time). */
const char *cli_default_tyre(void);

/**
 * Prepare the output folder `out` (cli_outdir_prepare; NULL: none), then load the property
 * file for job `job`: prints the file's warnings, and on failure the reason, which then also
 * goes into a failed summary. NULL on failure.
 */
rotyre_tyre *cli_open_tyre(const char *job, const char *file, const char *out);
/** The same, the file named under `key` in the failed summary (a golden tyre: "golden"). */
rotyre_tyre *cli_open_tyre_as(const char *job, const char *file, const char *out, const char *key);

/** FNOMIN of the loaded tyre [N] (4000 N when the file has none). */
double cli_nominal_load(const rotyre_tyre *t);

/** Sample sink: writes the time-series CSV line by line (flushed, so a failure keeps it)
 *  and shows progress on a terminal. It stops the run (returns 1) when the CSV cannot be
 *  written or a SIGINT / SIGTERM was caught (interrupt.h). */
typedef struct cli_series {
    cli_file csv;
    double t_end, wall0;
    long n;
    int tty;
    double sum_F[3], sum_M[3], sum_spin; /* running sums over the samples after t_avg */
    double t_avg;
    long n_avg;
    double Fz_min, Fz_max, Fx_min, Fx_max;
    int keep;                 /* keep Fz and spin of every sample (for spectra) */
    double *fz, *spin, rate, t_first, t_last;
    long cap;
} cli_series;

int cli_series_open(cli_series *s, const char *job, const char *dir, double t_end);
int cli_series_sample(void *user, const rotyre_sample *smp);
/** Close the CSV; its write failure, else an interrupt, becomes r's. The kept samples stay. */
void cli_series_finish(cli_series *s, cli_result *r);
/** Free the kept samples. */
void cli_series_free(cli_series *s);

/**
 * Peak frequency of the spectrum of the kept Fz (which 0) or rim spin (which 1) in [f0, f1]
 * from 5 ms on (after a pulse); NAN if not kept or no peak.
 */
double cli_series_peak(const cli_series *s, int which, double f0, double f1);

/** The plank of `cleat` as a road file (ROAD_TYPE PLANK): the run can be repeated with roll.
 *  -1 (r's failure) if it cannot be written. */
int cli_write_plank(cli_result *r, const char *job, const char *path, double height, double start, double length,
                    double bevel);

/** Write the gnuplot script and run gnuplot on it (when installed; no PNG is no error).
 *  -1 (printed, and r's failure) if the script cannot be written. */
int cli_gnuplot(cli_result *r, const char *job, const char *dir, const char *script_name, const char *script);

#endif
