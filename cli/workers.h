/*
 * A job's items on worker processes (fork): worker k of `jobs` runs the items k, k + jobs, ...
 * and sends each item's status and bytes back through a pipe; the parent takes them in item
 * order, so the outcome does not depend on the number of workers or on their timing.
 * Processes, not threads: ARPACK keeps one reverse-communication loop per process (its SAVE'd
 * state), so threads queue on every modes search (docs/theory.md §15.6).
 */
#ifndef ROTYRE_CLI_WORKERS_H
#define ROTYRE_CLI_WORKERS_H

#include <stddef.h>

typedef struct cli_worker_out cli_worker_out; /* a worker's end of its pipe */

/* in a worker: item `item`'s status and n bytes; -1 when the parent is gone (stop working) */
int cli_worker_send(cli_worker_out *w, int status, const void *data, size_t n);

/* in a worker: run the items k, k + jobs, ... (in that order) and send each */
typedef void (*cli_worker_fn)(void *user, int k, int jobs, cli_worker_out *w);

/* in the parent: item `item`'s status and bytes (valid during the call) */
typedef void (*cli_take_fn)(void *user, int item, int status, const void *data, size_t n);

/*
 * Runs nitems items on `jobs` workers (jobs <= nitems). Returns -1 when the workers could not
 * be started (pipe or fork refused: nothing was run, run the items in this process), else the
 * number of items lost: take is called for the items 0 .. *first_lost - 1, and the first item
 * that did not come back (its worker stopped sending or died) ends the run there.
 */
int cli_workers_run(int nitems, int jobs, cli_worker_fn work, cli_take_fn take, void *user, int *first_lost);

#endif
