/*
 * The allocator policy of rotyre's own programs (the rotyre command line, the benchmarks):
 * large blocks from the heap and freed memory kept there (docs/theory.md §15.4). UMFPACK
 * allocates and frees its numeric workspace (100-200 MB on the shipped mesh) at every
 * factorisation; glibc serves such blocks by mmap and returns them on free, so each
 * factorisation touches fresh pages, and on the 2-core VM the page faults cost more than the
 * arithmetic (a complex LU of the shipped state matrix 1.09 -> 0.48 s). The library never
 * calls this: a plugin must not change its host's allocator (hosts can set the same with
 * GLIBC_TUNABLES=glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=2147483647:glibc.malloc.arena_max=1).
 */
#ifndef RT_MALLOC_POLICY_H
#define RT_MALLOC_POLICY_H

/** Call first in main, before any thread exists. Returns 0, or -1 if glibc refused a setting. */
int rt_malloc_policy_for_programs(void);

#endif
