/*
 * Out of memory in the .tir reader (issue 21): rotyre_tyre_load of the coarse test tyre into a
 * fresh handle, of the shipped 205/55 R16 into a handle that holds the coarse tyre, and of the
 * coarse tyre with two unknown keys (two warnings) into a fresh handle, with every one of its
 * allocations failed in turn (some 270 each when written), that one alone and all from it on.
 * Each must return E_NOMEM with an out-of-memory message, leak nothing and, when it fails,
 * leave the handle's previous tyre as it was (its description and warnings unchanged); past
 * the last allocation it loads the same tyre, with the same warnings, as a clean run.
 * Usage: test_oom_tir SOURCE_DIR
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "oom_sweep.h"
#include "rotyre/rotyre.h"

typedef struct load_case {
    rotyre_tyre *t;
    const char *path;        /* the file loaded under the failing allocator */
    const char *before_path; /* loaded first, outside the count (NULL: a fresh handle) */
    char *json_before, *json_after; /* descriptions of the handle before the load and of a clean load */
    char *warn_before, *warn_after; /* its warnings before, and those of a clean load */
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
    const char *warn = status < 0 ? c->warn_before : c->warn_after;
    const int ok = now && want && warn && !strcmp(now, want) && !strcmp(rotyre_warnings(c->t), warn);
    if (!ok)
        snprintf(msg, size, "status %d, but the handle holds %s", status,
                 status < 0 ? "another tyre than before" : "another tyre than a clean load gives");
    free(now);
    const int again = reset(c); /* also after a wrong one: the next k starts from the same handle */
    return ok && !again ? 0 : -1;
}

static int sweep_load(const char *path, const char *before_path, int every)
{
    load_case c = {NULL, path, before_path, NULL, NULL, NULL, NULL};
    if (reset(&c)) return 1;
    c.json_before = describe(c.t);
    c.warn_before = strdup(rotyre_warnings(c.t));
    rotyre_tyre *clean = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(clean, path) >= 0, "%s", rotyre_last_error(clean));
    c.json_after = describe(clean);
    c.warn_after = strdup(rotyre_warnings(clean));
    rotyre_tyre_free(clean);
    int bad = 0;
    for (int all_after = 0; all_after < 2; ++all_after) {
        const oom_call call = {path, run_load, after_load, &c};
        const oom_opts o = {every, all_after};
        bad += oom_sweep(&call, &o);
    }
    rotyre_tyre_free(c.t);
    free(c.json_before), free(c.json_after), free(c.warn_before), free(c.warn_after);
    return bad;
}

/* the coarse tyre with two unknown keys in [MODEL] (warnings, not errors), into a temporary file */
static int with_unknown_keys(const char *coarse, char *path, size_t size)
{
    snprintf(path, size, "/tmp/rotyre_oom_tir_XXXXXX");
    const int fd = mkstemp(path);
    FILE *in = fopen(coarse, "r"), *out = fd >= 0 ? fdopen(fd, "w") : NULL;
    int ok = in && out;
    char line[1024];
    while (ok && fgets(line, sizeof line, in)) {
        fputs(line, out);
        if (!strncmp(line, "[MODEL]", 7)) fputs("OOM_TEST_KEY_A = 1\nOOM_TEST_KEY_B = 2\n", out);
    }
    if (in) fclose(in);
    if (out && fclose(out)) ok = 0;
    return ok ? 0 : -1;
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
    char warned[64];
    CHECK(with_unknown_keys(coarse, warned, sizeof warned) == 0);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, warned) == ROTYRE_WARNING && strstr(rotyre_warnings(t), "OOM_TEST_KEY_B"), "%s",
              rotyre_warnings(t));
    rotyre_tyre_free(t);
    CHECK(sweep_load(warned, NULL, 1) == 0);
    remove(warned);
    CHECK_DONE();
}
