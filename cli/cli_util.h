/* Small helpers shared by the CLI jobs: option parsing and output folders. */
#ifndef ROTYRE_CLI_UTIL_H
#define ROTYRE_CLI_UTIL_H

#include <stdio.h>

/** argv[i] equals name; if it takes a value, *val = argv[++i] (error if missing). */
int cli_opt(int argc, char **argv, int *i, const char *name, const char **val);

/** Parse a finite double; prints "rotyre <job>: --opt: 'x' is not a number" on failure. */
int cli_double(const char *job, const char *opt, const char *s, double *out);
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

/** Create a folder (and parents) if missing. */
int cli_mkdir_p(const char *path);

/** Is `gnuplot` on PATH? */
int cli_have_gnuplot(void);

/** Is stderr a terminal (progress output)? */
int cli_is_tty(void);

#endif
