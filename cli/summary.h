/*
 * A job's output folder and its summary.json. The summary is removed when the job starts and
 * written last (under summary.json.part, renamed when complete), and it says how the job
 * ended: "outcome" complete, failed or interrupted, "status" the status name (OK, E_IO, ...,
 * INTERRUPTED) and on failure "message". So a summary always belongs to the files beside
 * it, and no "OK" outlives a rerun that failed or was stopped (issue 21).
 */
#ifndef ROTYRE_CLI_SUMMARY_H
#define ROTYRE_CLI_SUMMARY_H

#include "out_file.h"
#include "rotyre/rotyre.h"

/** Status of a job stopped by SIGINT / SIGTERM (beyond the library's statuses). */
#define CLI_INTERRUPTED 0x100

/** How a job ended: the first failure is kept. */
typedef struct cli_result {
    int status; /* ROTYRE_OK, ROTYRE_WARNING, a library error, CLI_INTERRUPTED */
    char message[4600];
    int printed; /* the message is on stderr already (a file's failure is printed when it happens) */
} cli_result;

void cli_result_init(cli_result *r);
int cli_result_failed(const cli_result *r);
/** Record a failure unless one is recorded already. */
void cli_result_fail(cli_result *r, int status, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/** A library status with its handle's message (no effect for OK and WARNING). */
void cli_result_status(cli_result *r, int status, const char *message);
/** Create DIR/NAME (cli_file_open); a failure becomes the job's (E_IO). 0, or -1. */
int cli_result_open(cli_result *r, cli_file *f, const char *job, const char *dir, const char *name);
/** Close an output file; a write failure becomes the job's (E_IO). 0, or -1. */
int cli_result_close(cli_result *r, cli_file *f);
/** An interrupt caught (cli_interrupt.h) becomes the job's outcome, "what" saying where it stopped. */
void cli_result_interrupted(cli_result *r, const char *what);
/** "OK", "E_IO", ..., "INTERRUPTED". */
const char *cli_status_name(int status);
/** Print "rotyre JOB: message" for a failure not printed yet. */
void cli_result_report(const cli_result *r, const char *job);
/** The exit status: 0 complete, 1 failed, 128 + the signal when interrupted. */
int cli_result_exit(const cli_result *r);

/**
 * Before a job writes anything: create the folder (and parents), make sure it is one, remove
 * the summary of an earlier run and check that a file can be created there. -1, the reason
 * printed, when the folder cannot take the results.
 */
int cli_outdir_prepare(const char *job, const char *dir);

/** Open DIR/summary.json.part and write its head: job, outcome, status and, on failure, message. */
int cli_summary_open(cli_file *js, const char *job, const char *dir, const cli_result *r);
/** Close the object, write it out and move it into place as DIR/summary.json. 0, or -1 (printed). */
int cli_summary_close(cli_file *js, const char *dir);
/** A summary of the head and one string key (the input that failed), for jobs that stop early. */
int cli_summary_short(const char *job, const char *dir, const cli_result *r, const char *key, const char *value);

/** `"key": value` lines: finite numbers or null; strings JSON-escaped. */
void cli_json_num(cli_file *f, const char *key, double v, int last);
void cli_json_str(cli_file *f, const char *key, const char *v, int last);
/** A JSON string literal (quoted, escaped). */
void cli_json_quoted(cli_file *f, const char *v);
void cli_json_stats(cli_file *f, const rotyre_run_stats *st, int last);

#endif
