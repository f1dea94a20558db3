/* rotyre campbell: modes of the rolling tyre over a list of speeds (table, CSV, PNG). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_util.h"
#include "jobs.h"
#include "workers.h"
#include "rig_output.h"
#include "rotyre/rotyre.h"

#define MAX_SPEEDS 32
#define CAMPBELL_MODES 400 /* rotyre_campbell_run's default max_modes */

static void help(FILE *f)
{
    fprintf(f, "usage: rotyre campbell [--load N] [--speeds V1,V2,...] [--tyre FILE.tir] [--fmin HZ] [--fmax HZ]\n"
               "                       [--jobs N] [--out DIR]\n\n"
               "Modes of the tyre rolling freely on a flat road (rotyre modes --load N --speed V) at each speed\n"
               "(default 0,10,20,30,40 m/s at the nominal load, band 5-130 Hz). Writes to DIR (default\n"
               "out/campbell): summary.json (campbell: [{speed_mps, spin_rad_s, modes: [...]}]),\n"
               "campbell.csv (speed_mps, freq_Hz, damping_ratio, name), campbell_tracked.csv (the lowest\n"
               "fore-aft and vertical mode per speed) and campbell.png (gnuplot). Each speed starts from the\n"
               "static preload; --jobs: worker processes over the speeds (default the available cores; the\n"
               "same table for any number).\n");
}

static int parse_speeds(const char *s, double *v, int *n)
{
    *n = 0;
    const char *p = s;
    while (*p && *n < MAX_SPEEDS) {
        char *end;
        const double x = strtod(p, &end);
        if (end == p || !isfinite(x) || x < 0) return -1;
        v[(*n)++] = x;
        p = *end == ',' ? end + 1 : end;
        if (*end && *end != ',') return -1;
    }
    return *n > 0 && !*p ? 0 : -1;
}

/* the lowest named fore-aft and the lowest named vertical mode (a higher in-plane mode of
   harmonic 0 or 1 can carry the same name); NAN: not found */
static void tracked(const rotyre_modes_result *r, const rotyre_mode **fa, const rotyre_mode **vert)
{
    *fa = *vert = NULL;
    for (int k = 0; k < r->n; ++k) {
        const rotyre_mode *m = &r->modes[k];
        if (!*fa && !strcmp(m->name, "fore-aft")) *fa = m;
        if (!*vert && !strcmp(m->name, "vertical")) *vert = m;
    }
}

/* campbell.csv, campbell_tracked.csv (the plot's lines) and the table on stdout */
static void write_tables(const char *out, const double *speeds, int ns, const rotyre_modes_result *res, cli_result *r)
{
    cli_file csv, tr;
    if (cli_result_open(r, &csv, "campbell", out, "campbell.csv") ||
        cli_result_open(r, &tr, "campbell", out, "campbell_tracked.csv")) {
        cli_result_close(r, &csv);
        return;
    }
    cli_file_puts(&csv, "speed_mps,freq_Hz,damping_ratio,name\n");
    cli_file_puts(&tr, "speed_mps,fore_aft_Hz,vertical_Hz\n");
    for (int s = 0; s < ns; ++s) {
        const rotyre_modes_result *m = &res[s];
        if (!m->modes) continue;
        printf("%5.1f m/s (spin %.4g rad/s, RRC %.4f):", speeds[s], m->steady.omega0, m->steady.rolling_resistance);
        for (int k = 0; k < m->n; ++k)
            cli_file_printf(&csv, "%g,%.6g,%.6g,%s\n", speeds[s], m->modes[k].freq_hz, m->modes[k].damping_ratio,
                            m->modes[k].name);
        const rotyre_mode *fa, *vert;
        tracked(m, &fa, &vert);
        for (int q = 0; q < 2; ++q) {
            const rotyre_mode *x = q ? vert : fa;
            if (x) printf("  %s %.2f Hz (zeta %.3f)", x->name, x->freq_hz, x->damping_ratio);
        }
        cli_file_printf(&tr, "%g,%.6g,%.6g\n", speeds[s], fa ? fa->freq_hz : NAN, vert ? vert->freq_hz : NAN);
        printf("  [%d modes]\n", m->n);
    }
    cli_result_close(r, &csv);
    cli_result_close(r, &tr);
}

static int write_summary(const char *out, const char *tyre_file, double load, const double *speeds, int ns,
                         const rotyre_modes_result *res, const cli_result *r, double wall)
{
    cli_file js;
    if (cli_summary_open(&js, "campbell", out, r)) return -1;
    cli_json_str(&js, "tyre", tyre_file, 0);
    cli_json_num(&js, "load_N", load, 0);
    cli_file_puts(&js, "  \"campbell\": [");
    for (int s = 0; s < ns; ++s) {
        const rotyre_modes_result *m = &res[s];
        cli_file_printf(&js, "%s\n    {\"speed_mps\": %g, \"status\": \"%s\"", s ? "," : "", speeds[s],
                        m->modes ? "OK" : "not reached");
        if (m->modes) {
            cli_file_printf(&js, ", \"spin_rad_s\": %.6g, \"rolling_resistance\": %.6g, \"steady_residual\": %.3g, "
                                 "\"modes\": [",
                            m->steady.omega0, m->steady.rolling_resistance, m->steady_residual);
            for (int k = 0; k < m->n; ++k) {
                cli_file_printf(&js, "%s{\"freq_hz\": %.6g, \"damping_ratio\": %.6g, \"name\": ", k ? ", " : "",
                                m->modes[k].freq_hz, m->modes[k].damping_ratio);
                cli_json_quoted(&js, m->modes[k].name);
                cli_file_puts(&js, "}");
            }
            cli_file_puts(&js, "]");
        }
        cli_file_puts(&js, "}");
    }
    cli_file_puts(&js, "\n  ],\n");
    cli_json_num(&js, "wall_s", wall, 1);
    return cli_summary_close(&js, out);
}

/* ---- worker processes (cli/workers.h): ARPACK keeps one loop per process, threads queue ---- */

typedef struct campbell_work {
    rotyre_tyre *t;
    const rotyre_modes_opts *o;
    const double *speeds;
    int ns, cap, st, first_failed;
    rotyre_modes_result *res;
    rotyre_mode *store;
    char *msg;
    size_t nmsg;
} campbell_work;

/* worker k of `jobs`: the speeds k, k + jobs, ... through rotyre_campbell_run (each from the
 * preload, so the same entries as one process computes); per speed the result and its modes,
 * or at the first failed speed its status and message */
static void campbell_child(void *user, int k, int jobs, cli_worker_out *w)
{
    const campbell_work *c = user;
    double sub[MAX_SPEEDS] = {0};
    int m = 0;
    for (int s = k; s < c->ns; s += jobs) sub[m++] = c->speeds[s];
    rotyre_modes_opts oc = *c->o;
    oc.jobs = 1;
    rotyre_modes_result res[MAX_SPEEDS];
    memset(res, 0, sizeof res);
    const int st = rotyre_campbell_run(c->t, &oc, sub, m, res);
    /* rotyre_campbell_run fills the entries before the first failed speed and zeroes the rest */
    int filled = 0;
    while (filled < m && (!st || res[filled].wall_steady_s > 0)) ++filled;
    for (int q = 0; q < filled; ++q) {
        const size_t nm = (size_t)res[q].n * sizeof *res[q].modes, n = sizeof res[q] + nm;
        char *b = malloc(n);
        if (!b) return; /* the parent reports the speeds lost */
        memcpy(b, &res[q], sizeof res[q]);
        if (nm) memcpy(b + sizeof res[q], res[q].modes, nm);
        const int gone = cli_worker_send(w, ROTYRE_OK, b, n);
        free(b);
        if (gone) return;
    }
    if (st && filled < m) {
        const char *msg = rotyre_last_error(c->t);
        cli_worker_send(w, st, msg, strlen(msg));
    }
}

/* speed s of a worker: into res[s] and store[s], unless an earlier speed failed (then, as in
 * rotyre_campbell_run, nothing after it counts) */
static void campbell_take(void *user, int s, int status, const void *data, size_t n)
{
    campbell_work *c = user;
    if (s > c->first_failed) return;
    if (status) {
        c->first_failed = s, c->st = status;
        snprintf(c->msg, c->nmsg, "%.*s", (int)(n < c->nmsg ? n : c->nmsg - 1), (const char *)data);
        return;
    }
    rotyre_modes_result r;
    const size_t nm = n >= sizeof r ? n - sizeof r : 0;
    if (n >= sizeof r) memcpy(&r, data, sizeof r);
    if (n < sizeof r || r.n < 0 || r.n > c->cap || nm != (size_t)r.n * sizeof *r.modes) {
        c->first_failed = s, c->st = ROTYRE_E_SOLVER;
        snprintf(c->msg, c->nmsg, "campbell: a worker sent a malformed result for %g m/s", c->speeds[s]);
        return;
    }
    rotyre_mode *m = &c->store[(size_t)s * c->cap];
    if (nm) memcpy(m, (const char *)data + sizeof r, nm);
    for (int q = 0; q < r.n; ++q) m[q].shape = NULL;
    r.modes = m;
    c->res[s] = r;
}

/* rotyre_campbell_run's table on `jobs` worker processes (the modes of speed s in store[s]);
 * 0, or the first failed speed's status with its message in msg. -1: no workers (fork or
 * pipe refused), nothing done */
static int campbell_processes(rotyre_tyre *t, const rotyre_modes_opts *o, const double *speeds, int ns, int jobs,
                              rotyre_modes_result *res, rotyre_mode *store, int cap, char *msg, size_t nmsg)
{
    campbell_work c = {t, o, speeds, ns, cap, ROTYRE_OK, ns, res, store, msg, nmsg};
    int first_lost;
    const int lost = cli_workers_run(ns, jobs, campbell_child, campbell_take, &c, &first_lost);
    if (lost < 0) return -1;
    if (lost && first_lost < c.first_failed) {
        c.first_failed = first_lost, c.st = ROTYRE_E_SOLVER;
        snprintf(msg, nmsg, "campbell: a worker ended before %g m/s", speeds[first_lost]);
    }
    for (int s = c.first_failed; s < ns; ++s) memset(&res[s], 0, sizeof res[s]); /* as rotyre_campbell_run */
    return c.st;
}

int job_campbell(int argc, char **argv)
{
    const char *tyre_file = cli_default_tyre(), *out = "out/campbell", *v;
    double speeds[MAX_SPEEDS] = {0, 10, 20, 30, 40}, load = NAN, fmin = 5, fmax = 130; /* load NAN: FNOMIN */
    double jobsd = cli_available_cores();
    int ns = 5;
    for (int i = 1; i < argc; ++i) {
        int r;
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            help(stdout);
            return 0;
        } else if ((r = cli_opt(argc, argv, &i, "--tyre", &v))) {
            if (r < 0) return 2;
            tyre_file = v;
        } else if ((r = cli_opt(argc, argv, &i, "--out", &v))) {
            if (r < 0) return 2;
            out = v;
        } else if ((r = cli_opt(argc, argv, &i, "--load", &v))) {
            if (r < 0 || cli_double("campbell", "--load", v, &load)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--fmin", &v))) {
            if (r < 0 || cli_double("campbell", "--fmin", v, &fmin)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--fmax", &v))) {
            if (r < 0 || cli_double("campbell", "--fmax", v, &fmax)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--jobs", &v))) {
            if (r < 0 || cli_double("campbell", "--jobs", v, &jobsd) || cli_jobs_ok("campbell", jobsd)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--speeds", &v))) {
            if (r < 0) return 2;
            if (parse_speeds(v, speeds, &ns)) {
                fprintf(stderr, "rotyre campbell: --speeds: '%s' is not a list of speeds >= 0 (at most %d)\n", v,
                        MAX_SPEEDS);
                return 2;
            }
        } else {
            fprintf(stderr, "rotyre campbell: unknown option %s (see --help)\n", argv[i]);
            return 2;
        }
    }
    if (cli_load_ok("campbell", "--load", load)) return 2;
    rotyre_tyre *t = cli_open_tyre("campbell", tyre_file, out);
    if (!t) return 1;
    if (isnan(load)) load = cli_nominal_load(t);
    const double w0 = rt_wall_seconds();
    rotyre_modes_opts o = {0, fmin, fmax, 0, load, 0, 0, NULL, (int)jobsd};
    rotyre_modes_result res[MAX_SPEEDS];
    memset(res, 0, sizeof res);
    cli_result r;
    cli_result_init(&r);
    /* worker processes for --jobs > 1 (threads would queue on ARPACK's one loop per process);
     * threads when processes cannot be had */
    const int jobs = (int)jobsd < ns ? (int)jobsd : ns;
    rotyre_mode *store = jobs > 1 ? malloc((size_t)ns * CAMPBELL_MODES * sizeof *store) : NULL;
    char msg[1024] = "";
    int st = -1;
    if (store) st = campbell_processes(t, &o, speeds, ns, jobs, res, store, CAMPBELL_MODES, msg, sizeof msg);
    if (st < 0) {
        st = rotyre_campbell_run(t, &o, speeds, ns, res);
        snprintf(msg, sizeof msg, "%s", rotyre_last_error(t));
    }
    cli_result_status(&r, st, msg);
    cli_result_report(&r, "campbell"); /* speeds reached before a failure are still listed */
    write_tables(out, speeds, ns, res, &r);
    cli_gnuplot(&r, "campbell", out, "campbell.gp",
                "set terminal pngcairo size 900,650\nset output 'campbell.png'\nset datafile separator ','\n"
                "set grid\nset xlabel 'speed [m/s]'\nset ylabel 'frequency [Hz]'\nset key outside right\n"
                "set title 'Campbell diagram (free rolling, linear model)'\n"
                "plot 'campbell_tracked.csv' every ::1 using 1:2 w lp pt 7 lw 2 t 'fore-aft', \\\n"
                "     '' every ::1 using 1:3 w lp pt 5 lw 2 t 'vertical', \\\n"
                "     'campbell.csv' every ::1 using 1:2 w p pt 1 lc 'gray' t 'all modes'\n");
    const int summary_failed = write_summary(out, tyre_file, load, speeds, ns, res, &r, rt_wall_seconds() - w0);
    if (!cli_result_failed(&r) && !summary_failed) printf("results in %s/\n", out);
    rotyre_tyre_free(t);
    free(store);
    return cli_result_failed(&r) || summary_failed ? 1 : 0;
}
