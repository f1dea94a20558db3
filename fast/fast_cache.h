/*
 * The fast tyre on disk (docs/theory.md §19.8): its basis and operating point in one binary
 * file, tagged with a key of what they were built from (the property file's bytes, the build's
 * options and operating point, rotyre's version), so that a file of another tyre or build is
 * never taken for this one. The format is this machine's (doubles and ints as in memory): a
 * cache, not an exchange format.
 */
#ifndef RT_FAST_CACHE_H
#define RT_FAST_CACHE_H

#include <stdint.h>

#include "fast_operator.h"

/** FNV-1a 64 of n bytes, continuing from h (start with RT_FAST_KEY_SEED). */
#define RT_FAST_KEY_SEED 0xcbf29ce484222325ULL
uint64_t rt_fast_key_add(uint64_t h, const void *data, size_t n);

/** Write B and O (O->B is B) with the key to path (through a temporary file and a rename). */
int rt_fast_cache_save(const char *path, uint64_t key, const rt_fast_basis *B, const rt_fast_op *O, rt_err *e);

/**
 * Read path into B and O (O->B set to B). ROTYRE_OK; ROTYRE_E_IO when the file is absent or
 * unreadable; ROTYRE_E_INPUT when it is of another key or damaged (nothing is kept then).
 */
int rt_fast_cache_load(const char *path, uint64_t key, rt_fast_basis *B, rt_fast_op *O, rt_err *e);

#endif
