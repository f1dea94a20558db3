/*
 * Issue 21, the command line as a careless user and a full disk meet it:
 *   test_hardening_cli CASE ROTYRE_EXE SOURCE_DIR SCRATCH_DIR
 * CASE:
 *   write_full      a CSV, the whole folder (a file-size limit) or stdout on a full disk: an
 *                   error and exit 1, no "results in", no OK summary
 *   out_not_dir     --out an existing regular file or a folder nothing can be created in
 *                   (/proc/self, works as root): an error and exit 1
 *   failed_rerun    a rerun that fails on a bad tyre (or model) leaves no "OK" summary
 *   interrupted     SIGINT / SIGTERM in a rerun: a summary saying interrupted whose sample
 *                   count is the CSV's, exit 130 / 143
 *   option_bounds   --load <= 0, absurd --duration / --rate, bad --seed: usage errors (2);
 *                   a subnormal is a number
 *   fifo            a FIFO as tyre or road file: refused at once, nothing blocks
 *   file_text       control bytes of a file are escaped in messages; a UTF-8 BOM and CR-only
 *                   line endings are accepted; 100 000 unknown keys: fast, the list capped
 *   json_escape     paths with a quote and a tab make valid JSON summaries
 * The scratch folder is in the build tree; the coarse tyre keeps every run to seconds.
 */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "json_check.h"
#include "slurp.h"

static const char *EXE, *SRC, *TMP;
static char COARSE[4096];

#define MAXARGS 40

/* ---- running rotyre ---- */

typedef struct run_opts {
    long fsize_limit; /* RLIMIT_FSIZE in bytes for the child (0: none) */
    const char *stdout_path; /* where the child's stdout goes (NULL: the log) */
    int log_fd;       /* >= 0: the log goes there (a pipe: the size limit would cut a log file) */
} run_opts;

/* start rotyre with the NULL-terminated args (after the program name), output to log */
static pid_t spawn(const char *const *args, const char *log, const run_opts *o)
{
    pid_t pid = fork();
    if (pid != 0) return pid;
    setpgid(0, 0); /* its own group: a timeout ends what it started too (gnuplot) */
    const int fd = o->log_fd >= 0 ? o->log_fd : open(log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    const int so = o->stdout_path ? open(o->stdout_path, O_WRONLY) : fd;
    if (fd < 0 || so < 0) _exit(126);
    dup2(so, 1), dup2(fd, 2);
    if (o->fsize_limit > 0) {
        /* writes past the limit fail with EFBIG, like a full disk, also as root */
        const struct rlimit rl = {(rlim_t)o->fsize_limit, (rlim_t)o->fsize_limit};
        signal(SIGXFSZ, SIG_IGN);
        if (setrlimit(RLIMIT_FSIZE, &rl)) _exit(126);
    }
    char *argv[MAXARGS + 2];
    int n = 0;
    argv[n++] = (char *)EXE;
    for (; args[n - 1] && n < MAXARGS; ++n) argv[n] = (char *)args[n - 1];
    argv[n] = NULL;
    execv(EXE, argv);
    _exit(127);
}

/* wait up to timeout_s; the exit status, 128 + signal if killed, -1 on a timeout (child killed) */
static int wait_for(pid_t pid, double timeout_s)
{
    const struct timespec tick = {0, 20000000};
    for (double t = 0; t < timeout_s; t += 0.02) {
        int st;
        const pid_t r = waitpid(pid, &st, WNOHANG);
        if (r == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        if (r < 0) return -2;
        nanosleep(&tick, NULL);
    }
    kill(-pid, SIGKILL);
    waitpid(pid, NULL, 0);
    return -1;
}

/* run rotyre, its stderr (and stdout) into *log (malloc'd, caller frees), exit status or -1 on a timeout */
static int run_opt(const char *const *args, double timeout_s, const run_opts *o, char **log)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/last.log", TMP);
    const int st = wait_for(spawn(args, path, o), timeout_s);
    char *s = slurp(path, NULL);
    if (log) *log = s ? s : calloc(1, 1);
    else free(s);
    return st;
}

static int run(const char *const *args, double timeout_s, char **log)
{
    const run_opts o = {0, NULL, -1};
    return run_opt(args, timeout_s, &o, log);
}

/* run under a file-size limit, the log through a pipe (its text is small: the pipe holds it) */
static int run_limited(const char *const *args, long limit, char **log)
{
    int p[2];
    CHECK(pipe(p) == 0);
    const run_opts o = {limit, NULL, p[1]};
    const int st = wait_for(spawn(args, NULL, &o), 300);
    close(p[1]);
    char *s = calloc(1, 65537);
    size_t n = 0;
    ssize_t k;
    while (s && n < 65536 && (k = read(p[0], s + n, 65536 - n)) > 0) n += (size_t)k;
    close(p[0]);
    *log = s;
    return st;
}

/* ---- files ---- */

static const char *tpath(const char *rel)
{
    static char buf[8][4200];
    static int k = 0;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof buf[k], "%s/%s", TMP, rel);
    return buf[k];
}

static void fresh_dir(const char *dir)
{
    char cmd[8400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", dir, dir);
    CHECK(system(cmd) == 0);
}

static void write_text(const char *path, const char *text, size_t n)
{
    FILE *f = fopen(path, "wb");
    CHECK(f != NULL);
    if (!f) return;
    CHECK(fwrite(text, 1, n, f) == n);
    CHECK(fclose(f) == 0);
}

static char *summary_of(const char *dir)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    return slurp(path, NULL);
}

/* the number after "key": in s (NAN if absent) */
static double json_num(const char *s, const char *key)
{
    char pat[128];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = s ? strstr(s, pat) : NULL;
    return p ? strtod(p + strlen(pat), NULL) : NAN;
}

static long count_lines(const char *path)
{
    char *s = slurp(path, NULL);
    long n = 0;
    for (const char *p = s; p && *p; ++p) n += *p == '\n';
    free(s);
    return n;
}

/* the coarse tyre with `from` (first occurrence) replaced by `to` */
static char *coarse_with(const char *from, const char *to)
{
    size_t n;
    char *s = slurp(COARSE, &n);
    if (!s) return NULL;
    char *p = strstr(s, from);
    if (!p) {
        free(s);
        return NULL;
    }
    const size_t a = (size_t)(p - s), nf = strlen(from), nt = strlen(to);
    char *r = malloc(n - nf + nt + 1);
    memcpy(r, s, a), memcpy(r + a, to, nt), memcpy(r + a + nt, p + nf, n - a - nf + 1);
    free(s);
    return r;
}

/* ---- cases ---- */

/* issue 21 item 3 */
static void case_write_full(void)
{
    /* roll: the time series on a full disk */
    const char *d = tpath("roll-full");
    fresh_dir(d);
    CHECK(symlink("/dev/full", tpath("roll-full/timeseries.csv")) == 0);
    char *log;
    const char *roll[] = {"roll", "--tyre", COARSE, "--duration", "0.002", "--settle", "0", "--out", d, NULL};
    int st = run(roll, 300, &log);
    CHECK_MSG(st == 1, "roll onto a full disk: exit %d, log:\n%s", st, log);
    CHECK_MSG(strstr(log, "timeseries.csv") && strstr(log, "No space left on device") && !strstr(log, "results in"),
              "log:\n%s", log);
    free(log);
    char *js = summary_of(d);
    CHECK_MSG(json_valid(js) && strstr(js, "\"outcome\": \"failed\"") && strstr(js, "\"status\": \"E_IO\"") &&
                  strstr(js, "timeseries.csv"),
              "summary: %s", js ? js : "(none)");
    free(js);

    /* static: one of its CSVs on a full disk */
    d = tpath("static-full");
    fresh_dir(d);
    CHECK(symlink("/dev/full", tpath("static-full/stiffness.csv")) == 0);
    const char *stat_args[] = {"static", "--tyre", COARSE, "--out", d, NULL};
    st = run(stat_args, 300, &log);
    CHECK_MSG(st == 1 && strstr(log, "stiffness.csv") && strstr(log, "No space left on device") &&
                  !strstr(log, "results in"),
              "static onto a full disk: exit %d, log:\n%s", st, log);
    free(log);
    js = summary_of(d);
    CHECK_MSG(json_valid(js) && strstr(js, "\"outcome\": \"failed\"") && strstr(js, "stiffness.csv"), "summary: %s",
              js ? js : "(none)");
    free(js);

    /* static: every file of the folder fails (a 100-byte file-size limit), the summary too */
    d = tpath("static-limit");
    fresh_dir(d);
    const char *lim_args[] = {"static", "--tyre", COARSE, "--out", d, NULL};
    st = run_limited(lim_args, 100, &log);
    CHECK_MSG(st == 1 && strstr(log, "File too large") && !strstr(log, "results in"),
              "static under a file-size limit: exit %d, log:\n%s", st, log);
    free(log);
    js = summary_of(d);
    CHECK_MSG(!js || !strstr(js, "\"OK\""), "summary under a file-size limit: %s", js);
    free(js);

    /* stdout on a full disk: check-tyre --json > /dev/full */
    const run_opts full_out = {0, "/dev/full", -1};
    const char *check[] = {"check-tyre", COARSE, "--json", NULL};
    st = run_opt(check, 60, &full_out, &log);
    CHECK_MSG(st == 1 && strstr(log, "standard output"), "check-tyre > /dev/full: exit %d, log:\n%s", st, log);
    free(log);

    /* road profile: the CSV on a full disk, with the reason */
    d = tpath("profile-full");
    fresh_dir(d);
    CHECK(symlink("/dev/full", tpath("profile-full/p.csv")) == 0);
    char road[4200];
    snprintf(road, sizeof road, "%s/data/roads/cleat_4x200.rdf", SRC);
    const char *prof[] = {"road", "profile", road, "--y", "0", "--x0", "0", "--x1", "1", "--dx", "0.01", "-o",
                          tpath("profile-full/p.csv"), "--no-plot", NULL};
    st = run(prof, 60, &log);
    CHECK_MSG(st == 1 && strstr(log, "No space left on device") && !strstr(log, "wrote"),
              "road profile onto a full disk: exit %d, log:\n%s", st, log);
    free(log);
}

/* issue 21 item 3: an output folder that is not one, or one nothing can be created in */
static void case_out_not_dir(void)
{
    const char *file = tpath("afile.txt");
    write_text(file, "x\n", 2);
    const char *jobs[][12] = {
        {"static", "--tyre", COARSE, "--out", file, NULL},
        {"roll", "--tyre", COARSE, "--duration", "0.002", "--settle", "0", "--out", file, NULL},
        {"static", "--tyre", COARSE, "--out", "/proc/self", NULL},
    };
    for (size_t k = 0; k < sizeof jobs / sizeof jobs[0]; ++k) {
        char *log;
        const int st = run(jobs[k], 300, &log);
        CHECK_MSG(st == 1 && !strstr(log, "results in"), "%s --out %s: exit %d, log:\n%s", jobs[k][0],
                  jobs[k][k == 1 ? 8 : 4], st, log);
        free(log);
    }
    char *s = slurp(file, NULL);
    CHECK(s && !strcmp(s, "x\n")); /* the file is left alone */
    free(s);
}

/* issue 21 item 5: a failed rerun leaves no "OK" summary from before */
static void case_failed_rerun(void)
{
    char *bad = coarse_with("UNLOADED_RADIUS    = 0.3165", "UNLOADED_RADIUS    = 0.31x65");
    CHECK(bad != NULL);
    const char *bad_tir = tpath("bad.tir");
    if (bad) write_text(bad_tir, bad, strlen(bad));
    free(bad);
    /* a real run first, then the failing rerun into the same folder */
    const char *d = tpath("rerun-static");
    fresh_dir(d);
    char *log;
    const char *ok_run[] = {"static", "--tyre", COARSE, "--out", d, NULL};
    CHECK(run(ok_run, 300, &log) == 0);
    free(log);
    char *js = summary_of(d);
    CHECK(js && strstr(js, "\"status\": \"OK\""));
    free(js);
    const char *bad_run[] = {"static", "--tyre", bad_tir, "--out", d, NULL};
    CHECK(run(bad_run, 300, &log) == 1);
    free(log);
    js = summary_of(d);
    CHECK_MSG(json_valid(js) && !strstr(js, "\"OK\"") && strstr(js, "\"outcome\": \"failed\"") &&
                  strstr(js, "\"status\": \"E_INPUT\"") && strstr(js, "UNLOADED_RADIUS"),
              "static rerun on a bad tyre, summary: %s", js ? js : "(none)");
    free(js);

    /* every job that reads a tyre or a model: an OK summary from before must not survive */
    char mat[4200];
    snprintf(mat, sizeof mat, "%s/nothing.mat", TMP);
    const char *jobs[][14] = {
        {"roll", "--tyre", bad_tir, "--duration", "0.002", NULL},
        {"cleat", "--tyre", bad_tir, NULL},
        {"poster", "--tyre", bad_tir, NULL},
        {"steady", "--tyre", bad_tir, "--load", "4000", "--speed", "10", NULL},
        {"modes", "--tyre", bad_tir, "--unloaded", NULL},
        {"campbell", "--tyre", bad_tir, NULL},
        {"linearise", "--tyre", bad_tir, NULL},
        {"tf", "--tyre", bad_tir, NULL},
        {"linsim", "--model", mat, NULL},
        {"envelope", "--golden", bad_tir, "--road", COARSE, NULL},
        {"compare", "poster", "--tyre", bad_tir, NULL},
        {"compare", "road", "--tyre", bad_tir, NULL},
        {"compare", "cleat", "--tyre", bad_tir, NULL},
    };
    for (size_t k = 0; k < sizeof jobs / sizeof jobs[0]; ++k) {
        const char *dir = tpath("rerun-job");
        fresh_dir(dir);
        char stale[4400];
        snprintf(stale, sizeof stale, "%s/summary.json", dir);
        write_text(stale, "{\n  \"status\": \"OK\"\n}\n", 20);
        const char *args[20];
        int n = 0;
        for (; jobs[k][n]; ++n) args[n] = jobs[k][n];
        args[n++] = "--out", args[n++] = dir, args[n] = NULL;
        const int st = run(args, 300, &log);
        js = summary_of(dir);
        CHECK_MSG(st == 1 && (!js || (json_valid(js) && !strstr(js, "\"OK\"") && strstr(js, "\"outcome\": \"failed\""))),
                  "%s %s on a bad input: exit %d, summary %s, log:\n%s", jobs[k][0], jobs[k][1], st, js ? js : "(none)",
                  log);
        free(js), free(log);
    }
}

/* the CSV's data rows once it has more than `rows` lines (0 on a timeout of 120 s) */
static int wait_rows(const char *csv, long rows)
{
    for (int k = 0; k < 6000; ++k) {
        if (count_lines(csv) > rows) return 1;
        const struct timespec tick = {0, 20000000};
        nanosleep(&tick, NULL);
    }
    return 0;
}

/* issue 21 item 5: an interrupted rerun says so, with the CSV's count */
static void case_interrupted(void)
{
    const char *d = tpath("interrupted");
    fresh_dir(d);
    char *log;
    const char *short_run[] = {"roll", "--tyre", COARSE, "--duration", "0.002", "--settle", "0", "--out", d, NULL};
    CHECK(run(short_run, 300, &log) == 0);
    free(log);
    char *js = summary_of(d);
    CHECK(js && json_num(js, "samples") == 11);
    free(js);
    const char *csv = tpath("interrupted/timeseries.csv");
    const int sigs[2] = {SIGINT, SIGTERM};
    for (int k = 0; k < 2; ++k) {
        const char *long_run[] = {"roll", "--tyre", COARSE, "--duration", "1", "--settle", "0", "--out", d, NULL};
        const run_opts o = {0, NULL, -1};
        const pid_t pid = spawn(long_run, tpath("interrupted.log"), &o);
        CHECK(wait_rows(csv, 30));
        kill(pid, sigs[k]);
        const int st = wait_for(pid, 120);
        CHECK_MSG(st == 128 + sigs[k], "roll stopped by signal %d: exit %d", sigs[k], st);
        js = summary_of(d);
        const long rows = count_lines(csv) - 1;
        char *text = slurp(csv, NULL);
        CHECK(text && text[strlen(text) - 1] == '\n'); /* no line cut */
        free(text);
        CHECK_MSG(json_valid(js) && strstr(js, "\"outcome\": \"interrupted\"") && !strstr(js, "\"OK\"") &&
                      json_num(js, "samples") == rows && rows >= 30,
                  "signal %d: %ld rows, summary %s", sigs[k], rows, js ? js : "(none)");
        free(js);
    }
}

/* issue 21 item 7: bounds of the options (the tyre is missing: a run that got past the checks fails with 1) */
static void case_option_bounds(void)
{
    const char *no = tpath("no-such.tir"), *d = tpath("bounds");
    const char *usage[][16] = {
        {"static", "--load", "-5", NULL},
        {"static", "--load", "0", NULL},
        {"roll", "--load", "-5", NULL},
        {"roll", "--duration", "1e12", NULL},
        {"roll", "--rate", "1e12", NULL},
        {"roll", "--duration", "100", "--rate", "1e6", NULL},
        {"cleat", "--settle", "1e9", NULL},
        {"poster", "--seed", "-1", NULL},
        {"poster", "--seed", "1.5", NULL},
        {"poster", "--seed", "5e9", NULL},
        {"poster", "--duration", "1e12", NULL},
        {"steady", "--load", "-5", "--speed", "10", NULL},
        {"campbell", "--load", "-5", NULL},
        {"linearise", "--load", "0", NULL},
        {"tf", "--load", "-5", NULL},
        {"compare", "poster", "--seed", "-1", NULL},
        {"compare", "poster", "--rate", "1e12", NULL},
        {"compare", "road", "--duration", "1e12", NULL},
        {"compare", "cleat", "--rate", "1e12", NULL},
        {"compare", "cleat", "--load", "-5", NULL},
        {"envelope", "--load", "-5", "--road", "x.rdf", NULL},
    };
    for (size_t k = 0; k < sizeof usage / sizeof usage[0]; ++k) {
        const char *args[24];
        int n = 0;
        for (; usage[k][n]; ++n) args[n] = usage[k][n];
        args[n++] = !strcmp(args[0], "envelope") ? "--golden" : "--tyre", args[n++] = no;
        args[n++] = "--out", args[n++] = d, args[n] = NULL;
        char *log;
        const int st = run(args, 60, &log);
        CHECK_MSG(st == 2 && strstr(log, usage[k][!strcmp(args[0], "compare") ? 2 : 1]),
                  "%s %s %s %s: exit %d, log:\n%s", args[0], args[1], args[2], args[3], st, log);
        free(log);
    }
    /* 1e-310 is a (subnormal) number: the run gets to the missing tyre */
    const char *sub[] = {"static", "--camber", "1e-310", "--tyre", no, "--out", d, NULL};
    char *log;
    const int st = run(sub, 60, &log);
    CHECK_MSG(st == 1 && !strstr(log, "not a number"), "--camber 1e-310: exit %d, log:\n%s", st, log);
    free(log);
}

/* issue 21 item 7: a FIFO blocks nothing */
static void case_fifo(void)
{
    const char *fifo = tpath("input.fifo");
    unlink(fifo);
    CHECK(mkfifo(fifo, 0666) == 0);
    const char *cases[][8] = {
        {"check-tyre", fifo, NULL},
        {"road", "info", fifo, NULL},
        {"static", "--tyre", fifo, "--out", tpath("fifo-out"), NULL},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        char *log;
        const int st = run(cases[k], 20, &log);
        CHECK_MSG(st == 1 && strstr(log, "not a regular file"), "%s on a FIFO: exit %d (-1: blocked), log:\n%s",
                  cases[k][0], st, log);
        free(log);
    }
    unlink(fifo);
}

/* issue 21 item 7: what a property file's text can hold */
static void case_file_text(void)
{
    /* an escape sequence in a value and in an unknown key's name */
    char *esc = coarse_with("UNLOADED_RADIUS    = 0.3165", "UNLOADED_RADIUS    = 0.3165\x1b[2J");
    const char *path = tpath("esc.tir");
    if (esc) write_text(path, esc, strlen(esc));
    free(esc);
    char *log;
    const char *check[] = {"check-tyre", path, NULL};
    int st = run(check, 60, &log);
    CHECK_MSG(st == 1 && !strchr(log, '\x1b') && strstr(log, "\\x1b[2J"), "escape in a value: exit %d, log:\n%s", st,
              log);
    free(log);
    esc = coarse_with("[DIMENSION]\n", "[DIMENSION]\nODD\x1b" "c\x07KEY = 1\n");
    if (esc) write_text(path, esc, strlen(esc));
    free(esc);
    st = run(check, 60, &log);
    CHECK_MSG(st == 0 && !strchr(log, '\x1b') && !strchr(log, '\x07') && strstr(log, "ODD\\x1bC\\x07KEY"),
              "escape in a key name: exit %d, log:\n%s", st, log);
    free(log);

    /* a UTF-8 byte-order mark; CR-only line endings (classic Mac) */
    size_t n;
    char *s = slurp(COARSE, &n), *t = malloc(n + 4);
    if (s && t) {
        memcpy(t, "\xEF\xBB\xBF", 3), memcpy(t + 3, s, n + 1);
        write_text(path, t, n + 3);
        st = run(check, 60, &log);
        CHECK_MSG(st == 0, "BOM: exit %d, log:\n%s", st, log);
        free(log);
        for (size_t k = 0; k < n; ++k) t[k] = s[k] == '\n' ? '\r' : s[k];
        write_text(path, t, n);
        st = run(check, 60, &log);
        CHECK_MSG(st == 0, "CR-only: exit %d, log:\n%s", st, log);
        free(log);
        t[0] = '%'; /* an error on line 1 of the CR-only file: a located message, not "line too long" */
        write_text(path, t, n);
        st = run(check, 60, &log);
        CHECK_MSG(st == 1 && strstr(log, ":1:") && !strstr(log, "longer than"), "CR-only error: exit %d, log:\n%s",
                  st, log);
        free(log);
    }
    free(s), free(t);

    /* 100 000 unknown keys: linear time, the first warnings and a count */
    const int nk = 100000;
    char *tir = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&tir, &len);
    for (int k = 0; k < nk; ++k) fprintf(m, "UNKNOWN_KEY_%d = 1.0\n", k);
    fclose(m);
    char *head = malloc(len + 32);
    snprintf(head, len + 32, "[DIMENSION]\n%s", tir);
    char *big = coarse_with("[DIMENSION]\n", head);
    free(head), free(tir);
    if (big) write_text(path, big, strlen(big));
    free(big);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    st = run(check, 120, &log);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    const double wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    long lines = 0;
    for (const char *p = log; *p; ++p) lines += *p == '\n';
    /* the quadratic duplicate check took 15 s here; a linear parse takes well under one */
    CHECK_MSG(st == 0 && wall < 5.0, "100000 unknown keys: exit %d in %.1f s", st, wall);
    CHECK_MSG(strstr(log, "UNKNOWN_KEY_0:") && strstr(log, "99950 more") && strstr(log, "UNKNOWN_KEY_49:") &&
                  !strstr(log, "UNKNOWN_KEY_50:") && lines < 200,
              "%ld lines of output:\n%.3000s", lines, log);
    free(log);
}

/* review item: paths written into JSON escaped */
static void case_json_escape(void)
{
    const char *odd = tpath("no\"such\ttyre.tir");
    const char *jobs[][8] = {
        {"compare", "cleat", "--tyre", odd, NULL},
        {"static", "--tyre", odd, NULL},
        {"roll", "--tyre", odd, NULL},
    };
    for (size_t k = 0; k < sizeof jobs / sizeof jobs[0]; ++k) {
        const char *d = tpath("json-escape");
        fresh_dir(d);
        const char *args[12];
        int n = 0;
        for (; jobs[k][n]; ++n) args[n] = jobs[k][n];
        args[n++] = "--out", args[n++] = d, args[n] = NULL;
        char *log;
        const int st = run(args, 60, &log);
        char *js = summary_of(d);
        CHECK_MSG(st == 1 && json_valid(js) && strstr(js, "no\\\"such\\ttyre.tir") && !strstr(log, "out of memory"),
                  "%s %s: exit %d, summary %s, log:\n%s", args[0], args[1], st, js ? js : "(none)", log);
        free(js), free(log);
    }
}

int main(int argc, char **argv)
{
    if (argc != 5) {
        fprintf(stderr, "usage: %s CASE ROTYRE_EXE SOURCE_DIR SCRATCH_DIR\n", argv[0]);
        return 2;
    }
    EXE = argv[2], SRC = argv[3], TMP = argv[4];
    snprintf(COARSE, sizeof COARSE, "%s/data/tyres/test_coarse.tir", SRC);
    fresh_dir(TMP);
    static const struct {
        const char *name;
        void (*fn)(void);
    } cases[] = {
        {"write_full", case_write_full},     {"out_not_dir", case_out_not_dir},     {"failed_rerun", case_failed_rerun},
        {"interrupted", case_interrupted},   {"option_bounds", case_option_bounds}, {"fifo", case_fifo},
        {"file_text", case_file_text},       {"json_escape", case_json_escape},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k)
        if (!strcmp(argv[1], cases[k].name)) {
            cases[k].fn();
            CHECK_DONE();
        }
    fprintf(stderr, "unknown case %s\n", argv[1]);
    return 2;
}
