/*
 * SIGINT and SIGTERM for the jobs that write a record sample by sample (roll, cleat, poster,
 * compare, demo): the first one sets a flag, the job stops at its next sample and writes a
 * summary that says interrupted; a second one ends the process at once (the summary was
 * removed when the job started, so nothing stale is left to mislead).
 */
#ifndef ROTYRE_CLI_INTERRUPT_H
#define ROTYRE_CLI_INTERRUPT_H

/** Catch SIGINT and SIGTERM from now on (idempotent). */
void cli_interrupt_catch(void);

/** The signal caught (SIGINT or SIGTERM), 0 if none. */
int cli_interrupted(void);

#endif
