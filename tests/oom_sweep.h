/*
 * Out-of-memory sweeps over one library call with the failing allocator (tests/fail_alloc.h):
 * for each k the call runs with its k-th allocation failed and must return a negative status
 * with an out-of-memory message, leave nothing allocated and not crash.
 */
#ifndef ROTYRE_TEST_OOM_SWEEP_H
#define ROTYRE_TEST_OOM_SWEEP_H

#include <stddef.h>

typedef struct oom_call {
    const char *name;
    /* the call under test: its status, its message copied into msg; it (or after) frees what it made */
    int (*run)(void *user, char *msg, size_t size);
    /* optional, after every run, outside the count: 0 when the state the run left is right
     * (e.g. a failed load left the handle as it was), else -1 with the reason in msg */
    int (*after)(void *user, int status, char *msg, size_t size);
    void *user;
} oom_call;

typedef struct oom_opts {
    int every;      /* 1: every k; 0: the first and the last allocation of each call-stack context */
    int all_after;  /* 1: the k-th and every later allocation fail (KLU's test); 0: the k-th only */
} oom_opts;

/*
 * Count the allocations of one clean run of c (which must succeed), then sweep k over them
 * as o says. Prints one line per failed check (with the failed allocation's call site for
 * addr2line) and a summary; returns the number of failed checks.
 */
int oom_sweep(const oom_call *c, const oom_opts *o);

/* "--every" in argv[1..argc-1]: the full sweep */
int oom_every(int argc, char **argv);

#endif
