/*
 * `rotyre cleat | poster --model fast` (issue 24) on the coarse test tyre (interface tests):
 *  (1) the first cleat run builds the fast tyre and writes its cache into the --out folder, the
 *      second reads it (summary.json: fast_from_cache 0, then 1) and writes the same
 *      timeseries.csv byte for byte; the cleat loads the tyre (Fz swing above 500 N);
 *  (2) a property file with MODEL = 'FAST' runs the fast tyre without --model, with the same
 *      results as --model fast on the SHELL file (the build does not depend on MODEL);
 *  (3) a standing poster (sine 30 Hz) with --model fast: Fz swings about the preload;
 *  (4) a rim impulse on the fast tyre is refused with a message (exit status 1).
 * Usage: test_cli_fast ROTYRE TYRE.tir SCRATCH
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "check.h"

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    const long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) free(b), b = NULL;
    if (b) b[n] = 0;
    fclose(f);
    return b;
}

static double json_num(const char *js, const char *key)
{
    char k[128];
    snprintf(k, sizeof k, "\"%s\": ", key);
    const char *p = js ? strstr(js, k) : NULL;
    return p ? strtod(p + strlen(k), NULL) : -1e300;
}

static int run(const char *cmd)
{
    fprintf(stderr, "$ %s\n", cmd);
    const int r = system(cmd);
    return WIFEXITED(r) ? WEXITSTATUS(r) : -1;
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: test_cli_fast ROTYRE TYRE.tir SCRATCH\n");
        return 2;
    }
    const char *cli = argv[1], *tir = argv[2], *scr = argv[3];
    char cmd[16384], path[4200], tir_fast[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s/cf1' '%s/cf2' '%s/cf3' '%s/cf4' '%s/cf5'", scr, scr, scr, scr, scr);
    CHECK(run(cmd) == 0);
    /* (1) */
    const char *cleat = "cleat --model fast --duration 0.06 --settle 0.02 --start 0.15";
    snprintf(cmd, sizeof cmd, "'%s' %s --tyre '%s' --out '%s/cf1' > /dev/null", cli, cleat, tir, scr);
    CHECK(run(cmd) == 0);
    snprintf(path, sizeof path, "%s/cf1/summary.json", scr);
    char *js1 = slurp(path);
    snprintf(path, sizeof path, "%s/cf1/timeseries.csv", scr);
    char *ts1 = slurp(path);
    CHECK(js1 && strstr(js1, "\"model\": \"fast\""));
    CHECK(json_num(js1, "fast_from_cache") == 0);
    const double swing = json_num(js1, "Fz_max_N") - json_num(js1, "Fz_min_N");
    fprintf(stderr, "cleat on the fast tyre: Fz %.1f .. %.1f N\n", json_num(js1, "Fz_min_N"), json_num(js1, "Fz_max_N"));
    CHECK(swing > 500);
    CHECK(run(cmd) == 0);
    snprintf(path, sizeof path, "%s/cf1/summary.json", scr);
    char *js2 = slurp(path);
    snprintf(path, sizeof path, "%s/cf1/timeseries.csv", scr);
    char *ts2 = slurp(path);
    CHECK(json_num(js2, "fast_from_cache") == 1);
    CHECK_MSG(ts1 && ts2 && !strcmp(ts1, ts2), "the run from the cache differs from the built one's");
    /* (2) */
    snprintf(tir_fast, sizeof tir_fast, "%s/cli_fast_model.tir", scr);
    snprintf(cmd, sizeof cmd, "sed \"s/^MODEL  *= *'SHELL'/MODEL = 'FAST'/\" '%s' > '%s' && grep -q \"^MODEL = 'FAST'\" '%s'", tir,
             tir_fast, tir_fast);
    CHECK(run(cmd) == 0);
    snprintf(cmd, sizeof cmd, "'%s' cleat --duration 0.06 --settle 0.02 --start 0.15 --tyre '%s' --out '%s/cf2' > /dev/null",
             cli, tir_fast, scr);
    CHECK(run(cmd) == 0);
    snprintf(path, sizeof path, "%s/cf2/summary.json", scr);
    char *js3 = slurp(path);
    snprintf(path, sizeof path, "%s/cf2/timeseries.csv", scr);
    char *ts3 = slurp(path);
    CHECK(js3 && strstr(js3, "\"model\": \"fast\""));
    CHECK_MSG(ts1 && ts3 && !strcmp(ts1, ts3), "MODEL = 'FAST' differs from --model fast");
    /* (3) */
    snprintf(cmd, sizeof cmd, "'%s' poster --model fast --signal sine --freq 30 --duration 0.1 --settle 0 --tyre '%s' --out '%s/cf3' > /dev/null",
             cli, tir, scr);
    CHECK(run(cmd) == 0);
    snprintf(path, sizeof path, "%s/cf3/summary.json", scr);
    char *js4 = slurp(path);
    fprintf(stderr, "poster on the fast tyre: Fz %.1f .. %.1f N\n", json_num(js4, "Fz_min_N"), json_num(js4, "Fz_max_N"));
    CHECK(json_num(js4, "Fz_min_N") < 3900 && json_num(js4, "Fz_max_N") > 4100 && json_num(js4, "Fz_min_N") > 0);
    /* (4) */
    snprintf(cmd, sizeof cmd, "'%s' poster --model fast --signal pulse --rim-impulse 0.2 --duration 0.01 --tyre '%s' --out '%s/cf4' 2> '%s/cf4.err' > /dev/null",
             cli, tir, scr, scr);
    const int r4 = run(cmd);
    snprintf(path, sizeof path, "%s/cf4.err", scr);
    char *err4 = slurp(path);
    fprintf(stderr, "rim impulse: exit %d: %s", r4, err4 ? err4 : "");
    CHECK(r4 == 1 && err4 && strstr(err4, "rim impulse"));
    free(js1), free(js2), free(js3), free(js4), free(ts1), free(ts2), free(ts3), free(err4);
    CHECK_DONE();
}
