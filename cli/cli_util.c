#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */
#include "cli_util.h"

#include <errno.h>
#include <math.h>
#include <sched.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rotyre/rotyre.h"

int cli_opt(int argc, char **argv, int *i, const char *name, const char **val)
{
    if (strcmp(argv[*i], name)) return 0;
    if (val) {
        if (*i + 1 >= argc) {
            fprintf(stderr, "rotyre: option %s needs a value\n", name);
            return -1;
        }
        *val = argv[++*i];
    }
    return 1;
}

int cli_parse(const char *job, int argc, char **argv, const cli_optdef *defs, int n, void (*help)(FILE *))
{
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            help(stdout);
            return 1;
        }
        int k = 0;
        while (k < n && strcmp(argv[i], defs[k].name)) ++k;
        if (k == n) {
            fprintf(stderr, "rotyre %s: unknown option %s (see --help)\n", job, argv[i]);
            return 2;
        }
        if (defs[k].kind == CLI_FLAG) {
            *(int *)defs[k].dst = 1;
            continue;
        }
        const char *v;
        if (cli_opt(argc, argv, &i, defs[k].name, &v) < 0) return 2;
        if (defs[k].kind == CLI_STR) *(const char **)defs[k].dst = v;
        else if (cli_double(job, defs[k].name, v, (double *)defs[k].dst)) return 2;
    }
    return 0;
}

int cli_double(const char *job, const char *opt, const char *s, double *out)
{
    char *end;
    double v = strtod(s, &end); /* not errno: ERANGE comes with subnormals, overflow is infinite */
    if (end == s || *end || !isfinite(v)) {
        fprintf(stderr, "rotyre %s: %s: '%s' is not a number\n", job, opt, s);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_record_ok(const char *job, double duration, double rate, double settle)
{
    if (!(duration > 0 && duration <= CLI_MAX_DURATION_S)) {
        fprintf(stderr, "rotyre %s: --duration %g s: give 0 < S <= %g s\n", job, duration, CLI_MAX_DURATION_S);
        return -1;
    }
    if (!(rate > 0 && rate <= CLI_MAX_RATE_HZ)) {
        fprintf(stderr, "rotyre %s: --rate %g Hz: give 0 < HZ <= %g Hz\n", job, rate, CLI_MAX_RATE_HZ);
        return -1;
    }
    if (!(duration * rate <= CLI_MAX_SAMPLES)) {
        fprintf(stderr, "rotyre %s: --duration %g s at --rate %g Hz: %.3g samples, at most %g\n", job, duration, rate,
                duration * rate, CLI_MAX_SAMPLES);
        return -1;
    }
    if (!(settle >= 0 && settle <= CLI_MAX_DURATION_S)) {
        fprintf(stderr, "rotyre %s: --settle %g s: give 0 <= S <= %g s\n", job, settle, CLI_MAX_DURATION_S);
        return -1;
    }
    return 0;
}

int cli_load_ok(const char *job, const char *opt, double load)
{
    if (isnan(load) || load > 0) return 0; /* cli_double gives finite numbers only */
    fprintf(stderr, "rotyre %s: %s %g: a load must be > 0 N\n", job, opt, load);
    return -1;
}

int cli_seed(const char *job, double seed, unsigned *out)
{
    if (!(seed >= 0 && seed <= 4294967295.0 && seed == floor(seed))) {
        fprintf(stderr, "rotyre %s: --seed %g: a whole number 0 to 4294967295\n", job, seed);
        return -1;
    }
    *out = (unsigned)seed;
    return 0;
}

int cli_grid_phases_ok(double k) { return k >= 0 && k <= ROTYRE_MAX_GRID_PHASES && k == floor(k); }

int cli_pair(const char *job, const char *opt, const char *s, double *a, double *b)
{
    const char *comma = strchr(s, ',');
    if (!comma) {
        fprintf(stderr, "rotyre %s: %s: '%s' is not of the form A,B\n", job, opt, s);
        return -1;
    }
    char first[128];
    size_t n = (size_t)(comma - s);
    if (n >= sizeof first) n = sizeof first - 1;
    memcpy(first, s, n);
    first[n] = '\0';
    if (cli_double(job, opt, first, a)) return -1;
    return cli_double(job, opt, comma + 1, b);
}

int cli_mkdir_p(const char *path)
{
    char buf[4096];
    if (strlen(path) >= sizeof buf) {
        errno = ENAMETOOLONG;
        return -1;
    }
    strcpy(buf, path);
    for (char *p = buf + 1; *p; ++p)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) && errno != EEXIST) return -1;
            *p = '/';
        }
    if (mkdir(buf, 0777) && errno != EEXIST) return -1;
    return 0;
}

int cli_have_gnuplot(void)
{
    const char *path = getenv("PATH");
    if (!path) return 0;
    char dir[4096];
    while (*path) {
        const char *colon = strchr(path, ':');
        size_t n = colon ? (size_t)(colon - path) : strlen(path);
        if (n > 0 && n < sizeof dir - 10) {
            memcpy(dir, path, n);
            strcpy(dir + n, "/gnuplot");
            if (access(dir, X_OK) == 0) return 1;
        }
        path += n;
        if (*path == ':') ++path;
    }
    return 0;
}

int cli_is_tty(void) { return isatty(2); }

int cli_jobs_ok(const char *job, double jobs)
{
    if (jobs >= 1 && jobs <= 256 && jobs == floor(jobs)) return 0;
    fprintf(stderr, "rotyre %s: --jobs N, 1 to 256\n", job);
    return 1;
}

int cli_available_cores(void)
{
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0) {
        const int n = CPU_COUNT(&set);
        if (n > 0) return n;
    }
    const long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}
