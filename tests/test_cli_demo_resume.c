/*
 * `rotyre demo --validation --resume`: the steps a long validation run has finished are kept,
 * a step whose summary names a failure is run again, and the report's acceptance table is
 * computed from the summaries.
 *   test_cli_demo_resume ROTYRE_EXE FIXTURE_DIR TYRE.tir OUT_DIR
 *
 * FIXTURE_DIR (tests/data/demo_resume) holds the summary.json of every step of a
 * `rotyre demo --validation` on the coarse tyre (2026-12-18, 358 s on two workers). Copied to
 * OUT_DIR they are newer than the tyre file, so ten steps are kept; the linear model's step runs
 * again (5 s on the coarse mesh) because its model.mat, which the transfer functions read and a
 * committed validation leaves out, is not there. Then the static step's summary is marked
 * E_SOLVER and only that step (one second) runs again; then cut in half, as a job killed while
 * writing it leaves it, and again only that step runs.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "slurp.h"

static int count(const char *s, const char *what)
{
    int n = 0;
    for (const char *p = s ? strstr(s, what) : NULL; p; p = strstr(p + 1, what)) ++n;
    return n;
}

/* run the demo on OUT_DIR with --resume, return its stdout (NULL, with a failed check, if it failed) */
static char *resume(const char *exe, const char *tyre, const char *out)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "'%s' demo --validation --resume --serial --tyre '%s' --coarse '%s' --out '%s' > '%s.log' 2>&1",
             exe, tyre, tyre, out, out);
    CHECK_MSG(system(cmd) == 0, "%s failed", cmd);
    snprintf(cmd, sizeof cmd, "%s.log", out);
    return slurp(cmd, NULL);
}

int main(int argc, char **argv)
{
    if (argc != 5) {
        fprintf(stderr, "usage: %s ROTYRE_EXE FIXTURE_DIR TYRE.tir OUT_DIR\n", argv[0]);
        return 2;
    }
    const char *exe = argv[1], *fixture = argv[2], *tyre = argv[3], *out = argv[4];
    char cmd[8192], path[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && cp -R '%s' '%s'", out, fixture, out);
    CHECK(system(cmd) == 0);

    /* 1: all kept but the linear model (no model.mat); the report from the fixture's summaries */
    char *log = resume(exe, tyre, out);
    CHECK_MSG(count(log, "kept from an earlier run") == 10 && count(log, "== linear model at 20 m/s: done in") == 1,
              "log:\n%s", log ? log : "(none)");
    CHECK(count(log, "== ") == 12); /* 10 kept, the linear model's start and end */
    free(log);
    snprintf(path, sizeof path, "%s/report.md", out);
    char *rep = slurp(path, NULL);
    CHECK(rep != NULL);
    CHECK(strstr(rep, "| poster standing: peaks with coherence above 0.9 within 2 % and 1.5 dB | 5 of 5 | holds |"));
    CHECK(strstr(rep, "| road 10 m/s: linear / nonlinear Fz amplitude within 10 % | 1.030 | holds |"));
    CHECK(strstr(rep, "| road 20 m/s: linear / nonlinear Fz amplitude within 10 % | 1.018 | holds |"));
    CHECK(strstr(rep, "| cleat: enveloped rms error at most half the raw one (Fx, Fz) | 0.86, 0.83 | **fails** |"));
    CHECK(strstr(rep, "| Fx | no resonance: max of G 7.8e-05 of Fz's | | | | | | skipped |")); /* standing */
    CHECK(strstr(rep, "| Fx | 36.50 | no peak | | | | | not checked |"));                      /* 20 m/s */
    free(rep);

    /* 2: a summary that names a failure: that step runs again, the others stay */
    snprintf(path, sizeof path, "%s/static/summary.json", out);
    char *st = slurp(path, NULL);
    char *ok = st ? strstr(st, "\"status\": \"OK\"") : NULL;
    CHECK(ok != NULL);
    if (ok) {
        FILE *f = fopen(path, "w");
        CHECK(f != NULL);
        if (f) fprintf(f, "%.*s\"status\": \"E_SOLVER\"%s", (int)(ok - st), st, ok + strlen("\"status\": \"OK\""));
        if (f) fclose(f);
    }
    free(st);
    log = resume(exe, tyre, out);
    CHECK_MSG(count(log, "kept from an earlier run") == 10 && count(log, "== static load: done in") == 1, "log:\n%s",
              log ? log : "(none)");
    free(log);
    st = slurp(path, NULL);
    CHECK(st && strstr(st, "\"status\": \"OK\""));

    /* 3: a summary cut short (a job that opens it at its start and was killed): run again */
    FILE *f = fopen(path, "w");
    CHECK(f != NULL);
    if (f && st) fprintf(f, "%.*s", (int)(strlen(st) / 2), st);
    if (f) fclose(f);
    free(st);
    log = resume(exe, tyre, out);
    CHECK_MSG(count(log, "kept from an earlier run") == 10 && count(log, "== static load: done in") == 1, "log:\n%s",
              log ? log : "(none)");
    free(log);
    CHECK_DONE();
}
