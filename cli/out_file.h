/*
 * An output file of a job, every write checked: the first failure is kept with its reason,
 * so that a full disk or a folder that cannot be written ends the job with an error and a
 * non-zero exit instead of a cut file and "results in" (issue 21).
 */
#ifndef ROTYRE_CLI_OUT_FILE_H
#define ROTYRE_CLI_OUT_FILE_H

#include <stdio.h>

typedef struct cli_file {
    FILE *f;
    char path[4400];
    const char *job; /* "rotyre JOB: ..." in the messages */
    int opened;      /* it was created (a failure is then a write failure) */
    int err;         /* errno of the first failure, 0 while all is well */
    int reported;    /* the failure was printed */
} cli_file;

/** Create (truncate) DIR/NAME, or NAME when dir is NULL. -1, the reason printed, if it cannot. */
int cli_file_open(cli_file *o, const char *job, const char *dir, const char *name);

/** A file in memory (open_memstream): parts of a summary gathered before it is written. After
 *  cli_file_close *text (malloc'd, the caller frees it) holds what was written. */
int cli_file_memory(cli_file *o, const char *job, char **text, size_t *len);

/** Write; after a failure further writes are skipped (the file is lost anyway). */
void cli_file_printf(cli_file *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void cli_file_puts(cli_file *o, const char *s);

/** Push the buffered text to the file (a sample sink: a failure stops the run). 0, or -1 once failed. */
int cli_file_flush(cli_file *o);

/** Close. 0, or -1 with "rotyre JOB: PATH: write failed: reason" printed, if any write or the close failed. */
int cli_file_close(cli_file *o);

/** "PATH: write failed: reason" (or "cannot create"), for a summary's message. */
void cli_file_error(const cli_file *o, char *msg, size_t n);

#endif
