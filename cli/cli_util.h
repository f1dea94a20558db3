/* Small helpers shared by the CLI jobs: option parsing and output folders. */
#ifndef ROTYRE_CLI_UTIL_H
#define ROTYRE_CLI_UTIL_H

#include <stdio.h>

/** argv[i] equals name; if it takes a value, *val = argv[++i] (error if missing). */
int cli_opt(int argc, char **argv, int *i, const char *name, const char **val);

/** Parse a finite double (subnormals too); prints "rotyre <job>: --opt: 'x' is not a number" on failure. */
int cli_double(const char *job, const char *opt, const char *s, double *out);

/* Bounds of a sampled record (a transient's time series, a poster signal): past them a typo
   such as --rate 1e12 would write 2e9 CSV lines or run for months (docs/user-guide.md). */
#define CLI_MAX_DURATION_S 1000.0 /* simulated time of a record, and of the settling before it */
#define CLI_MAX_RATE_HZ 1e6
#define CLI_MAX_SAMPLES 1e7       /* duration x rate: a CSV of about 1.3 GB */

/** 0 < duration <= 1000 s, 0 < rate <= 1 MHz, duration x rate <= 1e7, 0 <= settle <= 1000 s;
 *  otherwise prints which bound and returns -1 (a usage error). */
int cli_record_ok(const char *job, double duration, double rate, double settle);

/** A given load [N] (NAN: not given) must be finite and > 0; prints and returns -1 if not. */
int cli_load_ok(const char *job, const char *opt, double load);

/** A --seed: a whole number 0 .. 4294967295 into *out; prints and returns -1 if not. */
int cli_seed(const char *job, double seed, unsigned *out);
/** A --grid-phases value: a whole number 0 (the property file's) to ROTYRE_MAX_GRID_PHASES. */
int cli_grid_phases_ok(double k);

/** Parse "a,b" into two doubles. */
int cli_pair(const char *job, const char *opt, const char *s, double *a, double *b);

/** One option of a job's table for cli_parse. */
typedef enum { CLI_STR, CLI_NUM, CLI_FLAG } cli_kind;
typedef struct cli_optdef {
    const char *name; /* "--out" */
    cli_kind kind;
    void *dst;        /* const char ** (CLI_STR), double * (CLI_NUM), int * set to 1 (CLI_FLAG) */
} cli_optdef;

/**
 * Parse argv[1..] against the table (n entries); --help / -h prints help to stdout.
 * Returns 0 (parsed), 1 (help printed: exit 0) or 2 (bad option or value, message printed).
 */
int cli_parse(const char *job, int argc, char **argv, const cli_optdef *defs, int n, void (*help)(FILE *));

/** Create a folder (and parents) if missing; -1 with errno set if it cannot (a file in the way of a parent:
 * ENOTDIR; a path too long: ENAMETOOLONG). A file at the last component is not detected here: the caller
 * checks that the result is a folder (cli_outdir_prepare). */
int cli_mkdir_p(const char *path);

/** Is `gnuplot` on PATH? */
int cli_have_gnuplot(void);

/** Is stderr a terminal (progress output)? */
int cli_is_tty(void);

/** The cores this process may run on (sched_getaffinity; at least 1): the default of --jobs. */
int cli_available_cores(void);

/** --jobs N a whole number 1 to 256? 0, or 1 after "rotyre JOB: --jobs N, 1 to 256" on stderr. */
int cli_jobs_ok(const char *job, double jobs);

#endif
