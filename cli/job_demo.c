/*
 * rotyre demo: the whole chain on the default tyre into one folder with report.md (issue 7):
 * static, steady rolling at 20 m/s, modes, Campbell, the linear model's G, and the linear
 * model against the nonlinear tyre on the poster, a sine road and the cleat. Two worker
 * processes (2 cores). The static load runs on the tyre's own mesh; everything after it on the
 * default tyre's coarse mesh (data/tyres/test_coarse.tir, the same tyre on 24 x 13 nodes) so that
 * the demo stays in minutes: on the shipped mesh one steady state at 20 m/s alone takes about
 * 400 s with two running. `make validation` runs the chain on the shipped mesh.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_util.h"
#include "jobs.h"
#include "rig_output.h"
#include "rotyre/rotyre.h"

#define MAXARG 32

static void help(FILE *f)
{
    fprintf(f, "usage: rotyre demo [--tyre FILE.tir] [--coarse FILE.tir] [--out DIR] [--serial] [--report FILE.md]\n\n"
               "The whole chain on the default tyre (or --tyre) into DIR (default out/demo), with report.md:\n"
               "static load (on --tyre), then on the coarse mesh of the same tyre (--coarse; give the tyre\n"
               "itself for the full mesh, as make validation does): steady rolling at 20 m/s, the modes\n"
               "there, a Campbell table (0, 20 m/s), the linear model's transfer functions, and the linear\n"
               "model against the nonlinear tyre on a pink-noise poster (standing), over a 1 mm sine road\n"
               "and over the 4 x 200 mm cleat at 10 m/s (raw and enveloped road). Two worker processes unless --serial;\n"
               "their output goes to DIR/demo_a.log and DIR/demo_b.log. A few minutes on 2 cores.\n"
               "--report: write the report there instead of DIR/report.md (make validation: docs/validation.md,\n"
               "with --coarse the shipped tyre itself).\n");
}

typedef struct step {
    const char *title;
    int (*fn)(int, char **);
    const char *argv[MAXARG];
} step;

/* run one job with its argument list; {T} stands for the tyre, {C} the coarse tyre, {O} the out folder */
static int run_step(const step *s, const char *tyre, const char *coarse, const char *out)
{
    char buf[MAXARG][4400];
    char *argv[MAXARG + 1];
    int argc = 0;
    for (; argc < MAXARG && s->argv[argc]; ++argc) {
        const char *a = s->argv[argc];
        if (!strcmp(a, "{T}")) snprintf(buf[argc], sizeof buf[argc], "%s", tyre);
        else if (!strcmp(a, "{C}")) snprintf(buf[argc], sizeof buf[argc], "%s", coarse);
        else if (!strncmp(a, "{O}", 3)) snprintf(buf[argc], sizeof buf[argc], "%s%s", out, a + 3);
        else snprintf(buf[argc], sizeof buf[argc], "%s", a);
        argv[argc] = buf[argc];
    }
    argv[argc] = NULL;
    printf("== %s\n", s->title);
    fflush(stdout);
    const double w0 = cli_wall();
    const int rc = s->fn(argc, argv);
    printf("== %s: %s in %.0f s\n", s->title, rc ? "FAILED" : "done", cli_wall() - w0);
    fflush(stdout);
    return rc;
}

static const step CHAIN_A[] = {
    {"static load", job_static, {"static", "--tyre", "{T}", "--load", "4000", "--out", "{O}/static", NULL}},
    {"steady rolling at 20 m/s", job_steady,
     {"steady", "--tyre", "{C}", "--load", "4000", "--speed", "20", "--out", "{O}/steady", NULL}},
    {"modes at 20 m/s", job_modes,
     {"modes", "--tyre", "{C}", "--load", "4000", "--speed", "20", "--fmax", "250", "--out", "{O}/modes", NULL}},
    {"Campbell table", job_campbell,
     {"campbell", "--tyre", "{C}", "--load", "4000", "--speeds", "0,20", "--out", "{O}/campbell", NULL}},
    {"road: nonlinear roll against the linear patch model (coarse mesh)", job_compare,
     {"compare", "road", "--tyre", "{C}", "--speeds", "10", "--duration", "0.3", "--out", "{O}/compare-road", NULL}},
};
static const step CHAIN_B[] = {
    {"linear model at 20 m/s", job_linearise,
     {"linearise", "--tyre", "{C}", "--load", "4000", "--speed", "20", "--out", "{O}/linear", NULL}},
    {"transfer functions", job_tf,
     {"tf", "--model", "{O}/linear/model.mat", "--inputs", "ground_z,patch_10_2", "--outputs", "Fx,Fz", "--fmin", "1",
      "--fmax", "250", "--nf", "250", "--method", "modal", "--out", "{O}/tf", NULL}},
    {"poster: nonlinear H1 against linear G (coarse mesh)", job_compare,
     {"compare", "poster", "--tyre", "{C}", "--speeds", "0", "--duration", "2", "--out", "{O}/compare-poster", NULL}},
    {"cleat: nonlinear against linear, raw and enveloped (coarse mesh)", job_compare,
     {"compare", "cleat", "--tyre", "{C}", "--out", "{O}/compare-cleat", NULL}},
};

static int run_chain(const step *s, int n, const char *tyre, const char *coarse, const char *out)
{
    int failed = 0;
    for (int k = 0; k < n; ++k) failed |= run_step(&s[k], tyre, coarse, out) != 0;
    return failed;
}

/* ---- the report ---- */

static char *slurp(const char *dir, const char *name)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    const long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (s) s[fread(s, 1, (size_t)n, f)] = 0;
    fclose(f);
    return s;
}

/* the number after "key": from p on (NAN if absent) */
static double num(const char *p, const char *key)
{
    if (!p) return NAN;
    char pat[96];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *q = strstr(p, pat);
    return q ? strtod(q + strlen(pat), NULL) : NAN;
}

static int have(const char *dir, const char *name)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return access(path, R_OK) == 0;
}

static const char *link_prefix = ""; /* from the report's folder to the output folder */

static void image(FILE *r, const char *out, const char *name, const char *caption)
{
    if (have(out, name)) fprintf(r, "\n![%s](%s%s)\n", caption, link_prefix, name);
    else fprintf(r, "\n(%s: no figure, gnuplot missing or the step failed)\n", caption);
}

static void write_report(const char *out, const char *report, const char *tyre, const char *coarse, double wall)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/report.md", out);
    if (report) snprintf(path, sizeof path, "%s", report);
    FILE *r = fopen(path, "w");
    if (!r) return;
    fprintf(r, "# rotyre %s: the default tyre end to end\n\nTyre `%s` for the static load; everything after it on "
               "`%s`. rotyre %s, %.0f s wall on two worker processes (`rotyre demo`). Method: `docs/theory.md`.\n",
            report ? "validation" : "demo", tyre, coarse, rotyre_version(), wall);
    char *s = slurp(out, "static/summary.json");
    fprintf(r, "\n## Static load (4000 N, 2.5 bar)\n\n| vertical stiffness | deflection | footprint length x width |\n"
               "|---|---|---|\n| %.1f N/mm | %.2f mm | %.0f x %.0f mm |\n",
            num(s, "vertical_stiffness_N_per_mm"), 1e3 * num(s, "deflection_m"), 1e3 * num(s, "footprint_length_m"),
            1e3 * num(s, "footprint_width_m"));
    free(s);
    image(r, out, "static/stiffness.png", "load-deflection");
    image(r, out, "static/footprint.png", "contact pressure");
    s = slurp(out, "steady/summary.json");
    fprintf(r, "\n## Steady free rolling at 20 m/s (Eulerian fixed point)\n\n| residual | effective rolling radius | "
               "rolling resistance coefficient | footprint |\n|---|---|---|---|\n| %.1e | %.2f mm | %.4f | %.0f x %.0f mm |\n",
            num(s, "residual"), 1e3 * num(s, "effective_rolling_radius_m"), num(s, "rolling_resistance"),
            1e3 * num(s, "footprint_length_m"), 1e3 * num(s, "footprint_width_m"));
    free(s);
    s = slurp(out, "modes/modes.csv");
    fprintf(r, "\n## Modes at 20 m/s, to 250 Hz\n\n| f [Hz] | damping ratio | name |\n|---|---|---|\n");
    if (s) {
        char *line = strchr(s, '\n');
        for (int k = 0; line && k < 24; ++k) {
            char *next = strchr(line + 1, '\n');
            if (next) *next = 0;
            double f, z;
            int h, d;
            char name[64] = "";
            if (sscanf(line + 1, "%lf,%lf,%d,%d,%63[^\n]", &f, &z, &h, &d, name) == 5)
                fprintf(r, "| %.2f | %.3f | %s |\n", f, z, name);
            line = next;
        }
    }
    free(s);
    image(r, out, "campbell/campbell.png", "Campbell diagram");
    s = slurp(out, "campbell/campbell_tracked.csv");
    if (s) fprintf(r, "\nFore-aft and vertical mode per speed (`campbell_tracked.csv`):\n\n```\n%s```\n", s);
    free(s);
    fprintf(r, "\n## Transfer functions of the linear model at 20 m/s\n\nGround (poster) and one road-patch point "
               "to the spindle forces, modal with the dynamic residual.\n");
    image(r, out, "tf/bode.png", "Bode diagram");
    s = slurp(out, "compare-poster/summary.json");
    fprintf(r, "\n## Poster: nonlinear H1 against the linear G (standing, +-1 mm pink noise, coarse mesh)\n\n"
               "| G peak [Hz] | H1 peak [Hz] | level vs G [dB] | coherence | level vs linear H1 [dB] |\n|---|---|---|---|---|\n");
    for (const char *p = s ? strstr(s, "{\"output\"") : NULL; p; p = strstr(p + 1, "{\"output\"")) {
        const char *end = strchr(p, '}');
        if (!end) break;
        if (strncmp(p, "{\"output\": \"Fz\"", 15)) continue;
        fprintf(r, "| %.2f | %.2f | %+.2f | %.3f | %+.2f |\n", num(p, "f_linear_hz"), num(p, "f_nonlinear_hz"),
                num(p, "level_diff_db"), num(p, "coherence"), num(p, "level_diff_h1_db"));
    }
    free(s);
    image(r, out, "compare-poster/v0/poster.png", "poster overlay");
    s = slurp(out, "compare-road/summary.json");
    fprintf(r, "\n## Road: 1 mm sine (0.5 m) at 10 m/s, nonlinear roll against the linear patch model (coarse mesh)\n\n"
               "| road frequency | Fz amplitude nonlinear | linear / nonlinear | phase difference |\n|---|---|---|---|\n"
               "| %.1f Hz | %.1f N | %.3f | %+.1f deg |\n",
            num(s, "road_frequency_hz"), num(s, "Fz_amplitude_nonlinear_N"), num(s, "Fz_amplitude_ratio"),
            num(s, "Fz_phase_diff_deg"));
    free(s);
    image(r, out, "compare-road/v10/road.png", "road forces");
    s = slurp(out, "compare-cleat/summary.json");
    fprintf(r, "\n## Cleat 4 x 200 mm at 10 m/s: nonlinear against linear (coarse mesh)\n\n| road fed to the linear "
               "model | rms error Fx [N] | rms error Fz [N] |\n|---|---|---|\n| raw | %.1f | %.1f |\n"
               "| golden-tyre envelope | %.1f | %.1f |\n| geometric closing | %.1f | %.1f |\n",
            num(s, "rms_error_raw_Fx_N"), num(s, "rms_error_raw_Fz_N"), num(s, "rms_error_enveloped_Fx_N"),
            num(s, "rms_error_enveloped_Fz_N"), num(s, "rms_error_geometric_Fx_N"), num(s, "rms_error_geometric_Fz_N"));
    free(s);
    if (strcmp(tyre, coarse))
        fprintf(r, "\nOn the coarse mesh the nonlinear tyre's 24-node polygon adds a node-passing oscillation (127 Hz "
                   "at 10 m/s) that no linear model has; on the shipped mesh the enveloped road halves the Fz error "
                   "(`docs/theory.md` §18.7).\n");
    image(r, out, "compare-cleat/cleat.png", "cleat forces");
    fclose(r);
}

int job_demo(int argc, char **argv)
{
    const char *tyre = cli_default_tyre(), *out = "out/demo", *report = NULL;
    static char coarse_default[4400];
    snprintf(coarse_default, sizeof coarse_default, "%s", cli_default_tyre());
    char *slash = strrchr(coarse_default, '/');
    if (slash) snprintf(slash + 1, sizeof coarse_default - (size_t)(slash + 1 - coarse_default), "test_coarse.tir");
    const char *coarse = coarse_default;
    int serial = 0;
    const cli_optdef defs[] = {
        {"--tyre", CLI_STR, &tyre},     {"--coarse", CLI_STR, &coarse},   {"--out", CLI_STR, &out},
        {"--serial", CLI_FLAG, &serial}, {"--report", CLI_STR, &report}};
    const int pr = cli_parse("demo", argc, argv, defs, (int)(sizeof defs / sizeof defs[0]), help);
    if (pr) return pr == 1 ? 0 : 2;
    if (cli_mkdir_p(out)) {
        fprintf(stderr, "rotyre demo: cannot create %s\n", out);
        return 1;
    }
    const double w0 = cli_wall();
    const int na = (int)(sizeof CHAIN_A / sizeof CHAIN_A[0]), nb = (int)(sizeof CHAIN_B / sizeof CHAIN_B[0]);
    int failed = 0;
    if (serial) {
        failed = run_chain(CHAIN_A, na, tyre, coarse, out) | run_chain(CHAIN_B, nb, tyre, coarse, out);
    } else {
        printf("rotyre demo: two workers, logs in %s/demo_a.log and %s/demo_b.log\n", out, out);
        fflush(stdout);
        pid_t pid[2];
        for (int w = 0; w < 2; ++w) {
            pid[w] = fork();
            if (pid[w] < 0) {
                fprintf(stderr, "rotyre demo: cannot start a worker process\n");
                return 1;
            }
            if (pid[w] == 0) {
                char log[4400];
                snprintf(log, sizeof log, "%s/demo_%c.log", out, w ? 'b' : 'a');
                if (!freopen(log, "w", stdout) || !freopen(log, "a", stderr)) _exit(1);
                const int rc = w ? run_chain(CHAIN_B, nb, tyre, coarse, out) : run_chain(CHAIN_A, na, tyre, coarse, out);
                fflush(stdout);
                _exit(rc ? 1 : 0);
            }
        }
        for (int w = 0; w < 2; ++w) {
            int status = 0;
            if (waitpid(pid[w], &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status)) failed = 1;
        }
    }
    /* a report elsewhere links its figures through the output folder's path below the report's */
    static char prefix[4400];
    if (report) {
        const char *rs = strrchr(report, '/');
        const size_t rl = rs ? (size_t)(rs - report + 1) : 0;
        snprintf(prefix, sizeof prefix, "%s/", strncmp(out, report, rl) ? out : out + rl);
        link_prefix = prefix;
    }
    write_report(out, report, tyre, coarse, cli_wall() - w0);
    printf("rotyre demo: %s in %.0f s; report %s%s\n", failed ? "a step FAILED (see the logs)" : "done",
           cli_wall() - w0, report ? report : out, report ? "" : "/report.md");
    return failed ? 1 : 0;
}
