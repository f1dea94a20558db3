/* The failing allocator of tests/fail_alloc.h: GNU ld --wrap wrappers with a call counter and
 * a set of the live blocks (open addressing on the pointer, its storage from the real
 * allocator so that it is neither counted nor failed). The set holds each pointer's
 * complement, which is no address: LeakSanitizer must not find the blocks through it. */
#define _GNU_SOURCE
#include "fail_alloc.h"

#include <dlfcn.h>
#include <execinfo.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void *__real_malloc(size_t n);
void *__real_calloc(size_t m, size_t n);
void *__real_realloc(void *p, size_t n);
void __real_free(void *p);
char *__real_strdup(const char *s);
char *__real_strndup(const char *s, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t m, size_t n);
void *__wrap_realloc(void *p, size_t n);
void __wrap_free(void *p);
char *__wrap_strdup(const char *s);
char *__wrap_strndup(const char *s, size_t n);

#define TOMB ((uintptr_t)1) /* a slot whose block was freed */

static struct {
    long calls, fail_at, failed;
    int all_after;
    void *site;
    uintptr_t *slot; /* 0 empty, TOMB, else a live block (hidden) */
    size_t cap, used, live;
    unsigned long *ctx; /* the counting run's context per allocation */
    size_t nctx, capctx;
} fa = {.fail_at = -1}; /* counting only from the first fail_alloc_start */

/* the library may allocate from threads of its own: one short lock around the counters */
static atomic_flag fa_lock = ATOMIC_FLAG_INIT;
static void lock(void)
{
    while (atomic_flag_test_and_set_explicit(&fa_lock, memory_order_acquire)) {}
}
static void unlock(void) { atomic_flag_clear_explicit(&fa_lock, memory_order_release); }

static size_t slot_of(uintptr_t p, size_t cap)
{
    return (size_t)(((p >> 4) * UINT64_C(0x9E3779B97F4A7C15)) >> 17) & (cap - 1);
}

static void set_insert(uintptr_t p);

static void set_grow(void)
{
    uintptr_t *old = fa.slot;
    const size_t oldcap = fa.cap;
    /* twice as large when half full of live blocks, else the same size without the freed slots */
    fa.cap = !oldcap ? 4096 : 4 * fa.live > oldcap ? 2 * oldcap : oldcap;
    fa.slot = __real_calloc(fa.cap, sizeof *fa.slot);
    if (!fa.slot) {
        fputs("fail_alloc: no memory for the table of live blocks\n", stderr);
        abort(); /* test infrastructure: nothing meaningful can follow */
    }
    fa.used = fa.live = 0;
    for (size_t i = 0; i < oldcap; ++i)
        if (old[i] > TOMB) set_insert(old[i]);
    __real_free(old);
}

static uintptr_t hidden(const void *p) { return ~(uintptr_t)p; }

static void set_insert(uintptr_t p)
{
    if (2 * (fa.used + 1) > fa.cap) set_grow();
    size_t i = slot_of(p, fa.cap);
    while (fa.slot[i] > TOMB) i = (i + 1) & (fa.cap - 1);
    if (fa.slot[i] == 0) ++fa.used;
    fa.slot[i] = p;
    ++fa.live;
}

static void set_remove(uintptr_t p)
{
    if (!fa.cap) return;
    for (size_t i = slot_of(p, fa.cap); fa.slot[i]; i = (i + 1) & (fa.cap - 1))
        if (fa.slot[i] == p) {
            fa.slot[i] = TOMB;
            --fa.live;
            return;
        }
}

/* the allocating call and its two callers, hashed (FNV-1a over the return addresses) */
static unsigned long context_of(void *site)
{
    void *frame[16];
    const int n = backtrace(frame, 16);
    int i = 0;
    while (i < n && frame[i] != site) ++i;
    if (i == n) return (unsigned long)(uintptr_t)site;
    unsigned long h = 14695981039346656037UL;
    for (int j = i; j < n && j < i + 3; ++j) h = (h ^ (unsigned long)(uintptr_t)frame[j]) * 1099511628211UL;
    return h;
}

static void record_context(void *site)
{
    if (fa.nctx == fa.capctx) {
        const size_t cap = fa.capctx ? 2 * fa.capctx : 4096;
        unsigned long *q = __real_realloc(fa.ctx, cap * sizeof *q);
        if (!q) {
            fputs("fail_alloc: no memory for the allocation contexts\n", stderr);
            abort();
        }
        fa.ctx = q, fa.capctx = cap;
    }
    fa.ctx[fa.nctx++] = context_of(site);
}

/* count one call; 1 when it is to fail */
static int fail_now(void *site)
{
    lock();
    if (fa.fail_at == 0) record_context(site);
    const long c = ++fa.calls;
    const int f = fa.fail_at > 0 && (c == fa.fail_at || (fa.all_after && c > fa.fail_at));
    if (f && !fa.failed++) fa.site = site;
    unlock();
    return f;
}

static void *track(void *p)
{
    if (!p) return p;
    lock();
    set_insert(hidden(p));
    unlock();
    return p;
}

static void untrack(void *p)
{
    if (!p) return;
    lock();
    set_remove(hidden(p));
    unlock();
}

void *__wrap_malloc(size_t n) { return fail_now(__builtin_return_address(0)) ? NULL : track(__real_malloc(n)); }

void *__wrap_calloc(size_t m, size_t n)
{
    return fail_now(__builtin_return_address(0)) ? NULL : track(__real_calloc(m, n));
}

void *__wrap_realloc(void *p, size_t n)
{
    if (fail_now(__builtin_return_address(0))) return NULL; /* p stays valid, as realloc leaves it */
    void *q = __real_realloc(p, n);
    if (q || n == 0) untrack(p); /* moved, or freed by a zero size */
    return track(q);
}

void __wrap_free(void *p)
{
    untrack(p);
    __real_free(p);
}

char *__wrap_strdup(const char *s) { return fail_now(__builtin_return_address(0)) ? NULL : track(__real_strdup(s)); }

char *__wrap_strndup(const char *s, size_t n)
{
    return fail_now(__builtin_return_address(0)) ? NULL : track(__real_strndup(s, n));
}

void fail_alloc_start(long k, int all_after)
{
    lock();
    fa.calls = 0, fa.failed = 0, fa.site = NULL, fa.nctx = 0;
    fa.fail_at = k, fa.all_after = all_after;
    unlock();
}

long fail_alloc_stop(void)
{
    lock();
    fa.fail_at = -1; /* neither failing nor recording */
    const long c = fa.calls;
    unlock();
    return c;
}

long fail_alloc_failed(void) { return fa.failed; }

const unsigned long *fail_alloc_contexts(void) { return fa.nctx ? fa.ctx : NULL; }

long fail_alloc_live(void)
{
    lock();
    const long n = (long)fa.live;
    unlock();
    return n;
}

const char *fail_alloc_site(char *buf, size_t size)
{
    Dl_info info;
    buf[0] = '\0';
    if (fa.site && dladdr(fa.site, &info) && info.dli_fname)
        snprintf(buf, size, "%s+%#lx", info.dli_fname,
                 (unsigned long)((uintptr_t)fa.site - (uintptr_t)info.dli_fbase - 1)); /* the call, not the return */
    return buf;
}
