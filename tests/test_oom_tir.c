/*
 * Out of memory in the .tir reader (issue 21): rotyre_tyre_load of the coarse test tyre into a
 * fresh handle, and of the shipped 205/55 R16 into a handle that holds the coarse tyre, with
 * every one of its allocations failed in turn (262 each when written), that one alone and
 * all from it on. Each must return E_NOMEM with an out-of-memory message, leak nothing
 * and, when it fails, leave the handle's previous tyre as it was (its description and
 * warnings unchanged); past the last allocation it loads the same tyre as a clean run.
 * Usage: test_oom_tir SOURCE_DIR
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "oom_sweep.h"
#include "rotyre/rotyre.h"

typedef struct load_case {
    rotyre_tyre *t;
    const char *path;        /* the file loaded under the failing allocator */
    const char *before_path; /* loaded first, outside the count (NULL: a fresh handle) */
    char *json_before, *json_after; /* descriptions of the handle before the load and of a clean load */
} load_case;

/* the handle's JSON description, or its status when it has none (an empty handle) */
static char *describe(const rotyre_tyre *t)
{
    const long n = rotyre_tyre_describe_json(t, NULL, 0);
    char *s = malloc(n > 0 ? (size_t)n + 1 : 32);
    if (!s) return NULL;
    if (n < 0) snprintf(s, 32, "(status %ld)", n);
    else if (rotyre_tyre_describe_json(t, s, (size_t)n + 1) != n) s[0] = '\0';
    return s;
}

/* the handle as the sweep expects it before each run */
static int reset(load_case *c)
{
    rotyre_tyre_free(c->t);
    c->t = rotyre_tyre_new();
    return c->t && (!c->before_path || rotyre_tyre_load(c->t, c->before_path) >= 0) ? 0 : -1;
}

static int run_load(void *user, char *msg, size_t size)
{
    load_case *c = user;
    const int st = rotyre_tyre_load(c->t, c->path);
    snprintf(msg, size, "%s", rotyre_last_error(c->t));
    return st;
}

static int after_load(void *user, int status, char *msg, size_t size)
{
    load_case *c = user;
    char *now = describe(c->t);
    const char *want = status < 0 ? c->json_before : c->json_after;
    const int ok = now && want && !strcmp(now, want) && !rotyre_warnings(c->t)[0];
    if (!ok)
        snprintf(msg, size, "status %d, but the handle holds %s", status,
                 status < 0 ? "another tyre than before" : "another tyre than a clean load gives");
    free(now);
    return ok && !reset(c) ? 0 : -1;
}

static int sweep_load(const char *path, const char *before_path, int every)
{
    load_case c = {NULL, path, before_path, NULL, NULL};
    if (reset(&c)) return 1;
    c.json_before = describe(c.t);
    rotyre_tyre *clean = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(clean, path) == ROTYRE_OK, "%s", rotyre_last_error(clean));
    c.json_after = describe(clean);
    rotyre_tyre_free(clean);
    int bad = 0;
    for (int all_after = 0; all_after < 2; ++all_after) {
        const oom_call call = {path, run_load, after_load, &c};
        const oom_opts o = {every, all_after};
        bad += oom_sweep(&call, &o);
    }
    rotyre_tyre_free(c.t);
    free(c.json_before), free(c.json_after);
    return bad;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    char coarse[1024], shipped[1024];
    snprintf(coarse, sizeof coarse, "%s/data/tyres/test_coarse.tir", argv[1]);
    snprintf(shipped, sizeof shipped, "%s/data/tyres/205_55R16.tir", argv[1]);
    /* the reader is cheap: every allocation, in every build */
    CHECK(sweep_load(coarse, NULL, 1) == 0);
    CHECK(sweep_load(shipped, coarse, 1) == 0);
    CHECK_DONE();
}
