/* The out-of-memory sweep of tests/oom_sweep.h. */
#include "oom_sweep.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fail_alloc.h"
#include "rotyre/rotyre.h"

typedef struct ctx_k {
    unsigned long ctx;
    long k;
} ctx_k;

static int by_ctx_then_k(const void *a, const void *b)
{
    const ctx_k *x = a, *y = b;
    if (x->ctx != y->ctx) return x->ctx < y->ctx ? -1 : 1;
    return (x->k > y->k) - (x->k < y->k);
}

/* pick[k] = 1 for the k (1-based) to fail: all of them, or each context's first and last */
static char *pick_ks(long n, const unsigned long *ctx, int every, long *npicked, long *ncontexts)
{
    char *pick = calloc((size_t)n + 2, 1);
    ctx_k *s = malloc(((size_t)n + 1) * sizeof *s);
    if (!pick || !s) {
        free(pick), free(s);
        return NULL;
    }
    for (long k = 0; k < n; ++k) s[k].ctx = ctx ? ctx[k] : (unsigned long)k, s[k].k = k + 1;
    qsort(s, (size_t)n, sizeof *s, by_ctx_then_k);
    *ncontexts = 0;
    for (long i = 0; i < n; ++i) {
        const int first = i == 0 || s[i].ctx != s[i - 1].ctx, last = i == n - 1 || s[i].ctx != s[i + 1].ctx;
        *ncontexts += first;
        if (every || first || last) pick[s[i].k] = 1;
    }
    free(s);
    *npicked = 0;
    for (long k = 1; k <= n; ++k) *npicked += pick[k];
    return pick;
}

/* one run with allocation k failing; returns the number of failed checks */
static int sweep_one(const oom_call *c, const oom_opts *o, long k)
{
    char msg[1024] = "", why[512] = "", site[512];
    const long live0 = fail_alloc_live();
    fail_alloc_start(k, o->all_after);
    const int st = c->run(c->user, msg, sizeof msg);
    fail_alloc_stop();
    const long failed = fail_alloc_failed();
    fail_alloc_site(site, sizeof site);
    const int after_bad = c->after && c->after(c->user, st, why, sizeof why);
    const long leaked = fail_alloc_live() - live0;
    int bad = 0;
    if (failed && !(st == ROTYRE_E_NOMEM && strstr(msg, "out of memory"))) {
        fprintf(stderr, "%s: k = %ld (%s): status %d (%s), not E_NOMEM with 'out of memory': \"%s\"\n", c->name, k, site,
                st, rotyre_status_name(st), msg);
        ++bad;
    }
    if (!failed && st < 0) {
        fprintf(stderr, "%s: k = %ld: nothing failed, yet status %d: %s\n", c->name, k, st, msg);
        ++bad;
    }
    if (leaked) {
        fprintf(stderr, "%s: k = %ld (%s): %ld block(s) leaked (status %d: %s)\n", c->name, k, site, leaked, st, msg);
        ++bad;
    }
    if (after_bad) {
        fprintf(stderr, "%s: k = %ld (%s): %s\n", c->name, k, site, why);
        ++bad;
    }
    return bad;
}

int oom_sweep(const oom_call *c, const oom_opts *o)
{
    char msg[1024] = "", why[512] = "";
    const long live0 = fail_alloc_live();
    fail_alloc_start(0, 0);
    const int st = c->run(c->user, msg, sizeof msg);
    const long n = fail_alloc_stop();
    if (st < 0 || (c->after && c->after(c->user, st, why, sizeof why)) || fail_alloc_live() != live0) {
        fprintf(stderr, "%s: the clean run failed (status %d: %s; %s; %ld blocks kept)\n", c->name, st, msg, why,
                fail_alloc_live() - live0);
        return 1;
    }
    long npicked = 0, ncontexts = 0;
    char *pick = pick_ks(n, fail_alloc_contexts(), o->every, &npicked, &ncontexts);
    if (!pick) {
        fprintf(stderr, "%s: out of memory for the sweep\n", c->name);
        return 1;
    }
    int bad = 0;
    for (long k = 1; k <= n; ++k)
        if (pick[k]) bad += sweep_one(c, o, k);
    free(pick);
    /* one past the count: nothing fails, the run succeeds */
    bad += sweep_one(c, o, n + 1);
    fprintf(stderr, "%s: %ld allocations in %ld call-stack contexts, %ld failed in turn (%s, %s): %d failed check(s)\n",
            c->name, n, ncontexts, npicked, o->every ? "every k" : "first and last of each context",
            o->all_after ? "and all after" : "that one only", bad);
    return bad;
}

int oom_every(int argc, char **argv)
{
    for (int i = 1; i < argc; ++i)
        if (!strcmp(argv[i], "--every")) return 1;
    return 0;
}
