/*
 * rotyre demo: the whole chain on the default tyre into one folder with report.md (issues 7, 22):
 * static, steady rolling at 20 m/s, modes, Campbell, the linear model's G, and the linear
 * model against the nonlinear tyre on the poster, a sine road and the cleat. Two worker
 * processes (2 cores). The linear route (static, steady, modes, Campbell, the linear model and
 * its transfer functions) runs on the tyre's own mesh (seconds each since issue 22), and so do
 * the comparisons: their nonlinear transient references are the fast tyre of the same mesh
 * (compare --model fast; docs/theory.md §19, issue 24), since the shell's transient there runs
 * about 600 x slower than real time. --coarse FILE puts the shell on that tyre instead (the
 * linear side stays on --tyre); `make validation` runs the shell on the shipped mesh itself.
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_util.h"
#include "interrupt.h"
#include "jobs.h"
#include "rig_output.h"
#include "rotyre/rotyre.h"

#define MAXARG 32

static void help(FILE *f)
{
    fprintf(f, "usage: rotyre demo [--tyre FILE.tir] [--coarse FILE.tir] [--out DIR] [--jobs N] [--report FILE.md]\n"
               "                   [--validation] [--resume]\n\n"
               "The whole chain on the default tyre (or --tyre) into DIR (default out/demo), with report.md:\n"
               "on --tyre the static load, steady rolling at 20 m/s, the modes there, a Campbell table (0,\n"
               "20 m/s), the linear model and its transfer functions; then the linear model of --tyre\n"
               "against the nonlinear tyre on a pink-noise poster (standing), over a 1 mm sine road and over\n"
               "the 4 x 200 mm cleat at 10 m/s (raw and enveloped road). The nonlinear reference is the fast\n"
               "tyre of --tyre (the shell reduced about each operating point, docs/theory.md §19; cached in\n"
               "DIR/fast-cache), or with --coarse FILE the shell on that tyre (e.g. data/tyres/test_coarse.tir,\n"
               "the same tyre on 24 x 13 nodes; give the tyre itself for the shell on its own mesh, as make\n"
               "validation does). With two meshes the comparisons also show what the meshes differ by.\n"
               "--jobs N (default the\n"
               "available cores): 1 runs the steps one after the other in this process (also --serial), 2 or\n"
               "more run them as two chains of about equal length on two worker processes, whose output goes\n"
               "to DIR/demo_a.log and DIR/demo_b.log. A few minutes on 2 cores.\n"
               "--report: write the report there instead of DIR/report.md (make validation: docs/validation.md,\n"
               "with --coarse the shipped tyre itself).\n"
               "--validation: also the acceptance cases of issue 7 (the poster and the sine road at 20 m/s, the\n"
               "cleat with --split) and a table of the acceptance lines in the report (make validation).\n"
               "--resume: keep every step whose summary.json is there, newer than the tyre files and names no\n"
               "failure; run the rest (a validation on the shipped mesh takes longer than a working session).\n");
}

enum { BOTH, DEMO_ONLY, VALIDATION_ONLY };

typedef struct step {
    const char *title;
    int (*fn)(int, char **);
    int only; /* BOTH, DEMO_ONLY or VALIDATION_ONLY (--validation: the acceptance cases of issue 7) */
    const char *product; /* a file of the step's folder that later steps read (not committed with the
                            validation: too large), so --resume keeps the step only if it is there */
    const char *argv[MAXARG];
} step;

/* a step's argument list with {T} the tyre and {O} the out folder filled in, and {N} the
   comparisons' nonlinear reference: the fast tyre on the tyre's mesh (coarse NULL; its cache in
   {O}/fast-cache), else the shell on the coarse tyre with the linear model from the tyre */
static int expand_args(const step *s, const char *tyre, const char *coarse, const char *out, char buf[][4400],
                       char **argv)
{
    int argc = 0;
    for (int k = 0; argc < MAXARG - 6 && s->argv[k]; ++k) {
        const char *a = s->argv[k];
        if (!strcmp(a, "{N}")) {
            const char *fast[6] = {"--tyre", tyre, "--model", "fast", "--fast-cache", NULL};
            const char *shell[4] = {"--tyre", coarse, "--linear-tyre", tyre};
            const int n = coarse ? 4 : 6;
            for (int q = 0; q < n; ++q) {
                if (!coarse && q == 5) snprintf(buf[argc], 4400, "%s/fast-cache", out);
                else snprintf(buf[argc], 4400, "%s", coarse ? shell[q] : fast[q]);
                argv[argc] = buf[argc], ++argc;
            }
            continue;
        }
        if (!strcmp(a, "{T}")) snprintf(buf[argc], 4400, "%s", tyre);
        else if (!strncmp(a, "{O}", 3)) snprintf(buf[argc], 4400, "%s%s", out, a + 3);
        else snprintf(buf[argc], 4400, "%s", a);
        argv[argc] = buf[argc], ++argc;
    }
    argv[argc] = NULL;
    return argc;
}

/* dir/name read whole (NULL if unreadable): the steps' summaries, for --resume and the report */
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

static int have(const char *dir, const char *name)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return access(path, R_OK) == 0;
}

static double mtime(const char *path)
{
    struct stat st;
    return stat(path, &st) ? NAN : (double)st.st_mtime;
}

/* --resume: the step's summary.json is there and complete, names no failure, and is newer than
   both tyre files (a run cut short leaves none, or one whose outcome is failed or interrupted;
   summaries from before the outcome key: an E_ status, or cut by a job killed while writing) */
static int step_done(int argc, char **argv, const char *product, const char *tyre, const char *coarse)
{
    const char *dir = NULL;
    for (int k = 0; k + 1 < argc; ++k)
        if (!strcmp(argv[k], "--out")) dir = argv[k + 1];
    if (!dir) return 0;
    char path[4500];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    const double t = mtime(path);
    if (!(t >= mtime(tyre) && t >= mtime(coarse ? coarse : tyre))) return 0;
    if (product && !have(dir, product)) return 0;
    char *js = slurp(dir, "summary.json");
    size_t n = js ? strlen(js) : 0;
    while (n && isspace((unsigned char)js[n - 1])) --n;
    /* written to its closing brace (some jobs open it at their start, so a run cut short can
       leave it empty or cut) and naming no failure */
    const int ok = n && js[n - 1] == '}' && !strstr(js, "\"status\": \"E_") &&
                   (!strstr(js, "\"outcome\": ") || strstr(js, "\"outcome\": \"complete\""));
    free(js);
    return ok;
}

/* run one job with its argument list (or, with --resume, keep the result it left) */
static int run_step(const step *s, const char *tyre, const char *coarse, const char *out, int resume)
{
    char buf[MAXARG][4400];
    char *argv[MAXARG + 1];
    const int argc = expand_args(s, tyre, coarse, out, buf, argv);
    if (resume && step_done(argc, argv, s->product, tyre, coarse)) {
        printf("== %s: kept from an earlier run (--resume)\n", s->title);
        fflush(stdout);
        return 0;
    }
    printf("== %s\n", s->title);
    fflush(stdout);
    const double w0 = rt_wall_seconds();
    const int rc = s->fn(argc, argv);
    printf("== %s: %s in %.0f s\n", s->title, rc ? "FAILED" : "done", rt_wall_seconds() - w0);
    fflush(stdout);
    return rc;
}

/* two workers of about equal wall time (the demo on 2 cores, 2026-12-24: A about 215 s, B about
   290 s, the shipped tyre's linear simulation of the 2 s poster the longest step); --validation
   adds the acceptance cases of issue 7 (poster and road at 20 m/s, the split cleat) and puts the
   20 m/s poster, the longest run, on worker A */
static const step CHAIN_A[] = {
    {"static load", job_static, BOTH, NULL, {"static", "--tyre", "{T}", "--load", "4000", "--out", "{O}/static", NULL}},
    {"steady rolling at 20 m/s", job_steady, BOTH, NULL,
     {"steady", "--tyre", "{T}", "--load", "4000", "--speed", "20", "--out", "{O}/steady", NULL}},
    {"modes at 20 m/s", job_modes, BOTH, NULL,
     {"modes", "--tyre", "{T}", "--load", "4000", "--speed", "20", "--fmax", "250", "--out", "{O}/modes", NULL}},
    {"Campbell table", job_campbell, BOTH, NULL,
     {"campbell", "--tyre", "{T}", "--load", "4000", "--speeds", "0,20", "--out", "{O}/campbell", NULL}},
    {"road at 10 m/s: nonlinear roll against the linear patch model", job_compare, BOTH, NULL,
     {"compare", "road", "{N}", "--speeds", "10", "--duration", "0.3", "--out", "{O}/compare-road", NULL}},
    {"cleat: nonlinear against linear, raw and enveloped", job_compare, DEMO_ONLY, NULL,
     {"compare", "cleat", "{N}", "--out", "{O}/compare-cleat", NULL}},
    {"road at 20 m/s: nonlinear roll against the linear patch model", job_compare, VALIDATION_ONLY, NULL,
     {"compare", "road", "{N}", "--speeds", "20", "--duration", "0.3", "--out", "{O}/compare-road-20", NULL}},
    {"poster at 20 m/s: nonlinear H1 against linear G", job_compare, VALIDATION_ONLY, NULL,
     {"compare", "poster", "{N}", "--speeds", "20", "--duration", "2", "--grid-phases", "4", "--out",
      "{O}/compare-poster-20", NULL}},
};
static const step CHAIN_B[] = {
    {"linear model at 20 m/s", job_linearise, BOTH, "model.mat",
     {"linearise", "--tyre", "{T}", "--load", "4000", "--speed", "20", "--out", "{O}/linear", NULL}},
    {"transfer functions", job_tf, BOTH, NULL,
     {"tf", "--model", "{O}/linear/model.mat", "--inputs", "ground_z,patch_10_2", "--outputs", "Fx,Fz", "--fmin", "1",
      "--fmax", "250", "--nf", "250", "--method", "modal", "--out", "{O}/tf", NULL}},
    {"poster standing: nonlinear H1 against linear G", job_compare, BOTH, NULL,
     {"compare", "poster", "{N}", "--speeds", "0", "--duration", "2", "--out", "{O}/compare-poster", NULL}},
    {"cleat: nonlinear against linear, raw and enveloped, with the split of the enveloped error", job_compare,
     VALIDATION_ONLY, NULL, {"compare", "cleat", "{N}", "--split", "--out", "{O}/compare-cleat", NULL}},
};

typedef struct chain_opts {
    const char *tyre, *coarse, *out;
    int validation, resume, serial;
} chain_opts;

static int run_chain(const step *s, int n, const chain_opts *o)
{
    int failed = 0;
    for (int k = 0; k < n && !cli_interrupted(); ++k) /* interrupted: the step stopped, the chain stops */
        if (s[k].only != (o->validation ? DEMO_ONLY : VALIDATION_ONLY))
            failed |= run_step(&s[k], o->tyre, o->coarse, o->out, o->resume) != 0;
    return failed;
}

/* ---- the report ---- */


/* the number after "key": from p on (NAN if absent) */
static double num(const char *p, const char *key)
{
    if (!p) return NAN;
    char pat[96];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *q = strstr(p, pat);
    if (!q) return NAN;
    char *end;
    const double v = strtod(q + strlen(pat), &end);
    return end == q + strlen(pat) ? NAN : v; /* null */
}

static const char *link_prefix = ""; /* from the report's folder to the output folder */

static void image(cli_file *r, const char *out, const char *name, const char *caption)
{
    if (have(out, name)) cli_file_printf(r, "\n![%s](%s%s)\n", caption, link_prefix, name);
    else cli_file_printf(r, "\n(%s: no figure, gnuplot missing or the step failed)\n", caption);
}

/* the object of one poster peak from p (its text up to the closing brace, at most n - 1 characters) */
static const char *peak_object(const char *p, char *obj, size_t n)
{
    const char *end = strchr(p, '}');
    const size_t len = end ? (size_t)(end - p) : strlen(p);
    snprintf(obj, n, "%.*s", (int)(len < n ? len : n - 1), p);
    return end;
}

/* the poster peaks of one compare poster summary: every output with the acceptance check of issue 7
   (checked: coherence above 0.9; within: 2 % in frequency and 1.5 dB in level); counts the checked
   and the holding peaks */
static void poster_table(cli_file *r, const char *s, int *checked, int *within)
{
    if (r)
        cli_file_printf(r, "| output | G peak [Hz] | H1 peak [Hz] | frequency | level vs G [dB] | coherence | "
                   "level vs linear H1 [dB] | within 2 %% and 1.5 dB |\n|---|---|---|---|---|---|---|---|\n");
    *checked = *within = 0;
    for (const char *p = s ? strstr(s, "{\"output\"") : NULL; p; p = strstr(p + 1, "{\"output\"")) {
        char obj[2048];
        if (!peak_object(p, obj, sizeof obj)) break;
        const int c = strstr(obj, "\"checked\": true") != NULL, w = strstr(obj, "\"within_2pct_1p5db\": true") != NULL;
        *checked += c, *within += c && w;
        const double fl = num(obj, "f_linear_hz"), fn = num(obj, "f_nonlinear_hz");
        if (!r) continue;
        if (strstr(obj, "G_max_over_Fz"))
            cli_file_printf(r, "| %.2s | no resonance: max of G %.1e of Fz's | | | | | | skipped |\n", obj + 12,
                    num(obj, "G_max_over_Fz"));
        else if (isnan(fn))
            cli_file_printf(r, "| %.2s | %.2f | no peak | | | | | not checked |\n", obj + 12, fl);
        else
            cli_file_printf(r, "| %.2s | %.2f | %.2f | %+.1f %% | %+.2f | %.3f | %+.2f | %s |\n", obj + 12, fl, fn,
                    100 * (fn / fl - 1), num(obj, "level_diff_db"), num(obj, "coherence"),
                    num(obj, "level_diff_h1_db"), c ? (w ? "yes" : "**no**") : "not checked (coherence)");
    }
}

static void poster_section(cli_file *r, const char *out, const char *dir, const char *label, const char *mesh)
{
    char path[160]; /* relative to the output folder */
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *s = slurp(out, path);
    cli_file_printf(r, "\n## Poster %s: nonlinear H1 against the linear G (+-1 mm pink noise, %s)\n\n", label, mesh);
    if (!s) cli_file_printf(r, "(not run, or the step failed: `%s/`)\n", dir);
    int checked, within;
    const double K = num(s, "grid_phases");
    if (K > 1)
        cli_file_printf(r, "The linear model is the mean over %.0f grid phases (`--grid-phases`, `docs/theory.md` §18.3).\n\n",
                K);
    if (s) poster_table(r, s, &checked, &within);
    free(s);
    const char *v = strstr(dir, "-20") ? "v20" : "v0";
    snprintf(path, sizeof path, "%s/%s/poster.png", dir, v);
    image(r, out, path, "poster overlay");
}

static void road_section(cli_file *r, const char *out, const char *dir, const char *mesh)
{
    char path[160]; /* relative to the output folder */
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *s = slurp(out, path);
    const double v = num(s, "speed_mps");
    cli_file_printf(r, "\n## Road: 1 mm sine (0.5 m) at %.0f m/s, nonlinear roll against the linear patch model (%s)\n\n"
               "| road frequency | Fz amplitude nonlinear | linear / nonlinear | phase difference |\n|---|---|---|---|\n"
               "| %.1f Hz | %.1f N | %.3f | %+.1f deg |\n",
            v, mesh, num(s, "road_frequency_hz"), num(s, "Fz_amplitude_nonlinear_N"), num(s, "Fz_amplitude_ratio"),
            num(s, "Fz_phase_diff_deg"));
    free(s);
    snprintf(path, sizeof path, "%s/v%.0f/road.png", dir, v);
    image(r, out, path, "road forces");
}

static void cleat_section(cli_file *r, const char *out, const char *mesh, int coarse_mesh)
{
    char *s = slurp(out, "compare-cleat/summary.json");
    cli_file_printf(r, "\n## Cleat 4 x 200 mm at 10 m/s: nonlinear against linear (%s)\n\n| road fed to the linear "
               "model | rms error Fx [N] | rms error Fz [N] |\n|---|---|---|\n| raw | %.1f | %.1f |\n"
               "| golden-tyre envelope | %.1f | %.1f |\n| geometric closing | %.1f | %.1f |\n",
            mesh, num(s, "rms_error_raw_Fx_N"), num(s, "rms_error_raw_Fz_N"), num(s, "rms_error_enveloped_Fx_N"),
            num(s, "rms_error_enveloped_Fz_N"), num(s, "rms_error_geometric_Fx_N"), num(s, "rms_error_geometric_Fz_N"));
    if (s && strstr(s, "rms_split_envelope_Fx_N"))
        cli_file_printf(r, "\nSplit of the enveloped error (`--split`, theory §18.7): nonlinear on the raw road against "
                   "nonlinear on the envelope %.1f / %.1f N (Fx / Fz); nonlinear against linear, both on the envelope "
                   "%.1f / %.1f N.\n",
                num(s, "rms_split_envelope_Fx_N"), num(s, "rms_split_envelope_Fz_N"),
                num(s, "rms_split_linearisation_Fx_N"), num(s, "rms_split_linearisation_Fz_N"));
    free(s);
    if (coarse_mesh)
        cli_file_printf(r, "\nOn the coarse mesh the nonlinear tyre's 24-node polygon adds a node-passing oscillation (127 Hz "
                   "at 10 m/s) that no linear model has; on the shipped mesh the enveloped road halves the Fz error "
                   "(`docs/theory.md` §18.7).\n");
    image(r, out, "compare-cleat/cleat.png", "cleat forces");
}

static const char *verdict(int holds) { return holds ? "holds" : "**fails**"; }

/* issue 7's acceptance lines as measured by this run (the STI and bench lines are tests and bench/) */
static void acceptance_table(cli_file *r, const char *out)
{
    cli_file_printf(r, "\n## Acceptance (issue 7), as measured by this run\n\n| line | measured | |\n|---|---|---|\n");
    const char *posters[] = {"compare-poster", "compare-poster-20"}, *roads[] = {"compare-road", "compare-road-20"};
    char path[160];
    for (int k = 0; k < 2; ++k) {
        snprintf(path, sizeof path, "%s/summary.json", posters[k]);
        char *s = slurp(out, path);
        int checked, within;
        poster_table(NULL, s, &checked, &within);
        if (s)
            cli_file_printf(r, "| poster %s: peaks with coherence above 0.9 within 2 %% and 1.5 dB | %d of %d | %s |\n",
                    k ? "20 m/s" : "standing", within, checked,
                    checked ? verdict(within == checked) : "no peak with coherence above 0.9");
        else cli_file_printf(r, "| poster %s | not run | |\n", k ? "20 m/s" : "standing");
        free(s);
    }
    for (int k = 0; k < 2; ++k) {
        snprintf(path, sizeof path, "%s/summary.json", roads[k]);
        char *s = slurp(out, path);
        const double q = num(s, "Fz_amplitude_ratio");
        cli_file_printf(r, "| road %s m/s: linear / nonlinear Fz amplitude within 10 %% | %.3f | %s |\n", k ? "20" : "10", q,
                s ? verdict(fabs(q - 1) <= 0.1) : "not run");
        free(s);
    }
    char *s = slurp(out, "compare-cleat/summary.json");
    const double qx = num(s, "rms_error_enveloped_Fx_N") / num(s, "rms_error_raw_Fx_N"),
                 qz = num(s, "rms_error_enveloped_Fz_N") / num(s, "rms_error_raw_Fz_N");
    cli_file_printf(r, "| cleat: enveloped rms error at most half the raw one (Fx, Fz) | %.2f, %.2f | %s |\n", qx, qz,
            s ? verdict(qx <= 0.5 && qz <= 0.5) : "not run");
    free(s);
}

/* report.md (or --report); -1, printed, if it cannot be written */
static int write_report(const chain_opts *o, const char *report, double wall)
{
    const char *out = o->out, *tyre = o->tyre, *coarse = o->coarse;
    const char *mesh = !coarse               ? "the tyre's own mesh, nonlinear: the fast tyre"
                       : strcmp(tyre, coarse) ? "linear on the tyre's mesh, nonlinear on the coarse mesh"
                                              : "the tyre's own mesh, nonlinear: the shell";
    char path[4400];
    snprintf(path, sizeof path, "%s/report.md", out);
    if (report) snprintf(path, sizeof path, "%s", report);
    cli_file report_file, *r = &report_file;
    if (cli_file_open(r, "demo", NULL, path)) return -1;
    char nl[4800];
    if (!coarse)
        snprintf(nl, sizeof nl, "the comparisons' nonlinear transient references are the fast tyre of `%s` (the shell's "
                 "carcass reduced about each comparison's operating point, its tread and contact nonlinear: "
                 "`docs/theory.md` §19; held against the shell in `tests/test_fast_*`: static stiffness and footprint, "
                 "the standing poster's peaks, the cleat at 10 m/s, camber and toe; the shell's own comparisons on this "
                 "mesh are `make validation`'s, `docs/validation.md`)", tyre);
    else
        snprintf(nl, sizeof nl, "the comparisons' nonlinear transient references are the shell on `%s`%s", coarse,
                 strcmp(tyre, coarse) ? " (two meshes of the same tyre, so the comparisons also show what the meshes "
                                        "differ by)" : "");
    cli_file_printf(r, "# rotyre %s: the default tyre end to end\n\nTyre `%s` for the linear route (static load, steady "
               "rolling, modes, Campbell, the linear model and its transfer functions) and for the linear side of every "
               "comparison; %s. rotyre %s, %.0f s wall on %s "
               "(`rotyre demo%s%s`)%s. Method: `docs/theory.md`.\n",
            o->validation ? "validation" : "demo", tyre, nl,
            rotyre_version(), wall,
            o->serial ? "one process" : "two worker processes", o->validation ? " --validation" : "",
            o->resume ? " --resume" : "", o->resume ? ", not counting the steps kept from earlier runs" : "");
    if (o->validation) acceptance_table(r, out);
    char *s = slurp(out, "static/summary.json");
    cli_file_printf(r, "\n## Static load (4000 N, 2.5 bar)\n\n| vertical stiffness | deflection | footprint length x width |\n"
               "|---|---|---|\n| %.1f N/mm | %.2f mm | %.0f x %.0f mm |\n",
            num(s, "vertical_stiffness_N_per_mm"), 1e3 * num(s, "deflection_m"), 1e3 * num(s, "footprint_length_m"),
            1e3 * num(s, "footprint_width_m"));
    free(s);
    image(r, out, "static/stiffness.png", "load-deflection");
    image(r, out, "static/footprint.png", "contact pressure");
    s = slurp(out, "steady/summary.json");
    cli_file_printf(r, "\n## Steady free rolling at 20 m/s (Eulerian fixed point)\n\n| residual | effective rolling radius | "
               "rolling resistance coefficient | footprint |\n|---|---|---|---|\n| %.1e | %.2f mm | %.4f | %.0f x %.0f mm |\n",
            num(s, "residual"), 1e3 * num(s, "effective_rolling_radius_m"), num(s, "rolling_resistance"),
            1e3 * num(s, "footprint_length_m"), 1e3 * num(s, "footprint_width_m"));
    free(s);
    s = slurp(out, "modes/modes.csv");
    cli_file_printf(r, "\n## Modes at 20 m/s, to 250 Hz\n\n| f [Hz] | damping ratio | name |\n|---|---|---|\n");
    if (s) {
        char *line = strchr(s, '\n');
        for (int k = 0; line && k < 24; ++k) {
            char *next = strchr(line + 1, '\n');
            if (next) *next = 0;
            double f, z;
            int h, d;
            char name[64] = "";
            if (sscanf(line + 1, "%lf,%lf,%d,%d,%63[^\n]", &f, &z, &h, &d, name) == 5)
                cli_file_printf(r, "| %.2f | %.3f | %s |\n", f, z, name);
            line = next;
        }
    }
    free(s);
    image(r, out, "campbell/campbell.png", "Campbell diagram");
    s = slurp(out, "campbell/campbell_tracked.csv");
    if (s) cli_file_printf(r, "\nFore-aft and vertical mode per speed (`campbell_tracked.csv`):\n\n```\n%s```\n", s);
    free(s);
    cli_file_printf(r, "\n## Transfer functions of the linear model at 20 m/s\n\nGround (poster) and one road-patch point "
               "to the spindle forces, modal with the dynamic residual.\n");
    image(r, out, "tf/bode.png", "Bode diagram");
    poster_section(r, out, "compare-poster", "standing", mesh);
    if (o->validation) poster_section(r, out, "compare-poster-20", "at 20 m/s", mesh);
    road_section(r, out, "compare-road", mesh);
    if (o->validation) road_section(r, out, "compare-road-20", mesh);
    cleat_section(r, out, mesh, coarse && strcmp(tyre, coarse) != 0);
    return cli_file_close(r);
}

int job_demo(int argc, char **argv)
{
    const char *tyre = cli_default_tyre(), *out = "out/demo", *report = NULL;
    const char *coarse = NULL; /* the comparisons' nonlinear shell tyre; NULL: the fast tyre of --tyre */
    int serial = 0, validation = 0, resume = 0;
    double jobs = cli_available_cores();
    const cli_optdef defs[] = {
        {"--tyre", CLI_STR, &tyre},          {"--coarse", CLI_STR, &coarse},   {"--out", CLI_STR, &out},
        {"--serial", CLI_FLAG, &serial},     {"--report", CLI_STR, &report},   {"--validation", CLI_FLAG, &validation},
        {"--resume", CLI_FLAG, &resume},     {"--jobs", CLI_NUM, &jobs}};
    const int pr = cli_parse("demo", argc, argv, defs, (int)(sizeof defs / sizeof defs[0]), help);
    if (pr) return pr == 1 ? 0 : 2;
    if (cli_jobs_ok("demo", jobs)) return 2;
    if (jobs == 1) serial = 1;
    if (cli_outdir_prepare("demo", out)) return 1;
    cli_interrupt_catch(); /* the workers inherit it: each step stops at its next sample */
    const double w0 = rt_wall_seconds();
    const int na = (int)(sizeof CHAIN_A / sizeof CHAIN_A[0]), nb = (int)(sizeof CHAIN_B / sizeof CHAIN_B[0]);
    const chain_opts o = {tyre, coarse, out, validation, resume, serial};
    int failed = 0;
    if (serial) {
        failed = run_chain(CHAIN_A, na, &o) | run_chain(CHAIN_B, nb, &o);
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
                if (!freopen(log, resume ? "a" : "w", stdout) || !freopen(log, "a", stderr)) _exit(1);
                const int rc = w ? run_chain(CHAIN_B, nb, &o) : run_chain(CHAIN_A, na, &o);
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
    if (write_report(&o, report, rt_wall_seconds() - w0)) failed = 1;
    const int sig = cli_interrupted();
    printf("rotyre demo: %s in %.0f s; report %s%s\n",
           sig ? "interrupted" : failed ? "a step FAILED (see the logs)" : "done", rt_wall_seconds() - w0,
           report ? report : out, report ? "" : "/report.md");
    return sig ? 128 + sig : failed ? 1 : 0;
}
