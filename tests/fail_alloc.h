/*
 * A failing allocator for the out-of-memory tests (tests/oom.cmake), as KLU's coverage test
 * does (KLU/Tcov): malloc, calloc, realloc, strdup and strndup of the test and of rotyre's
 * static libraries are replaced through the GNU ld option --wrap by wrappers that count the
 * calls and fail the k-th one, so that a test can sweep k over every allocation of a call.
 * Shared libraries (SUNDIALS, SuiteSparse, libc itself) keep the real allocator.
 *
 * The wrappers also keep the set of blocks they handed out and that were not freed, so a
 * test sees a leak in any build; under ASan, LeakSanitizer sees the shared libraries' too.
 */
#ifndef ROTYRE_TEST_FAIL_ALLOC_H
#define ROTYRE_TEST_FAIL_ALLOC_H

#include <stddef.h>

/* Count the allocations from now on and fail the k-th (k >= 1; 0: none fails), and, with
 * all_after, every one after it too (KLU's test; otherwise only the k-th fails). */
void fail_alloc_start(long k, int all_after);

/* Stop failing; returns the number of allocations since fail_alloc_start. */
long fail_alloc_stop(void);

/* Allocations failed since fail_alloc_start. */
long fail_alloc_failed(void);

/* Where the first failed allocation since fail_alloc_start was called from, as
 * "file+0xoffset" for addr2line -f -e file 0xoffset ("" if none failed). */
const char *fail_alloc_site(char *buf, size_t size);

/* The call-stack context of each allocation counted by the last run with k = 0 (the call
 * site and its two callers, hashed), fail_alloc_stop() of them; they let a sweep pick the
 * first and the last allocation of each context instead of every k. NULL if not recorded. */
const unsigned long *fail_alloc_contexts(void);

/* Blocks from the wrapped allocators not yet freed (through the wrapped free). */
long fail_alloc_live(void);

#endif
