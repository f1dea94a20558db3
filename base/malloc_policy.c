/* The allocator policy of rotyre's programs (malloc_policy.h). */
#include "malloc_policy.h"

#include <limits.h>
#include <malloc.h>

int rt_malloc_policy_for_programs(void)
{
    int ok = 1;
    ok &= mallopt(M_MMAP_MAX, 0) == 1;              /* large blocks from the heap, not mmap */
    ok &= mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1;  /* freed memory stays in the heap */
    ok &= mallopt(M_ARENA_MAX, 1) == 1;             /* threads too (their arenas would mmap
                                                     * blocks over 64 MB) */
    return ok ? 0 : -1;
}
