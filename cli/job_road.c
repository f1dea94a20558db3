/*
 * rotyre road info|eval|profile: look at road files (.rdf, .crg, .rgd) from the shell.
 * Uses the roads interface (roads/road.h) for what the public API does not carry yet:
 * time-dependent surfaces (drum), CRG (u, v) access and the text description.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "cli_util.h"
#include "jobs.h"
#include "out_file.h"
#include "road.h"
#include "rotyre/rotyre.h"

#define JOB "road"

static void help_main(FILE *f)
{
    fprintf(f, "usage: rotyre road info FILE [--json]\n"
               "       rotyre road eval FILE --xy X,Y [--xy X,Y ...] [--uv U,V ...] [--t T]\n"
               "       rotyre road profile FILE --y Y --x0 A --x1 B --dx D -o OUT.csv [--t T] [--no-plot]\n"
               "       rotyre road <info|eval|profile> --help\n\n"
               "Road files: TeimOrbit .rdf (FLAT, PLANK, POT_HOLE, RAMP, ROOF, SINE, SINE_SWEEP, POLY_LINE,\n"
               "DRUM, ISO8608, CRG and GRID references), OpenCRG .crg, regular grids .rgd (docs/roads.md).\n"
               "The type is detected from the content. All values are SI (m, rad, s).\n");
}

static void help_info(FILE *f)
{
    fprintf(f, "usage: rotyre road info FILE [--json]\n\n"
               "Load a road file and print its type, extents (road frame, m; 'unbounded' where the\n"
               "surface has no end) and parameters in SI units, or one JSON object with --json\n"
               "(keys carry the unit as suffix, e.g. height_m; unbounded extents are null).\n"
               "Warnings (unknown keys) go to stderr. Exit status 0 ok, 1 bad file, 2 usage.\n");
}

static void help_eval(FILE *f)
{
    fprintf(f, "usage: rotyre road eval FILE --xy X,Y [--xy X,Y ...] [--uv U,V ...] [--t T]\n\n"
               "Evaluate the road at points of the road frame (--xy, metres) or, for OpenCRG roads,\n"
               "at reference-line coordinates (--uv, metres), at time T (default 0; only moving\n"
               "surfaces such as a drum depend on it). One line per point, in the order given:\n"
               "  x y z dzdx dzdy mu            (non-CRG roads)\n"
               "  x y z u v dzdx dzdy mu        (CRG roads; u v from the x/y -> u/v search for --xy)\n"
               "x, y, z, u, v in m; dzdx, dzdy, mu dimensionless. A point outside a road that has no\n"
               "height there prints nan and makes the exit status 1.\n");
}

static void help_profile(FILE *f)
{
    fprintf(f, "usage: rotyre road profile FILE --y Y --x0 A --x1 B --dx D -o OUT.csv [--t T] [--no-plot]\n\n"
               "Cut the road along x at lateral position Y from A to B in steps of D (metres) and\n"
               "write a CSV with the header 'x [m],y [m],z [m],dzdx [-],dzdy [-],mu [-]'. When gnuplot\n"
               "is on PATH (and --no-plot is not given) a PNG of z(x) is written next to it\n"
               "(OUT.png); the CSV is written either way.\n");
}

static rt_road *load(const char *file)
{
    rt_road *r = rt_road_new();
    if (!r) {
        fprintf(stderr, "rotyre road: out of memory\n");
        return NULL;
    }
    int st = rt_road_load(r, file);
    if (st < 0) {
        fprintf(stderr, "rotyre road: %s\n", rotyre_last_error(r));
        rt_road_free(r);
        return NULL;
    }
    if (st == ROTYRE_WARNING) fprintf(stderr, "%s", rotyre_warnings(r));
    return r;
}

static int is_help(const char *a) { return !strcmp(a, "--help") || !strcmp(a, "-h"); }

static int cmd_info(int argc, char **argv)
{
    const char *file = NULL;
    int json = 0;
    for (int i = 1; i < argc; ++i) {
        if (is_help(argv[i])) {
            help_info(stdout);
            return 0;
        } else if (!strcmp(argv[i], "--json")) {
            json = 1;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "rotyre road info: unknown option %s\n", argv[i]);
            return 2;
        } else if (!file) {
            file = argv[i];
        } else {
            fprintf(stderr, "rotyre road info: more than one file given\n");
            return 2;
        }
    }
    if (!file) {
        help_info(stderr);
        return 2;
    }
    rt_road *r = load(file);
    if (!r) return 1;
    rt_buf b;
    rt_buf_init(&b);
    int st = rt_road_describe(r, json, &b);
    if (st) fprintf(stderr, "rotyre road info: cannot describe the road (%s)\n", rotyre_status_name(st));
    else fputs(rt_buf_str(&b), stdout);
    rt_buf_free(&b);
    rt_road_free(r);
    return st ? 1 : 0;
}

typedef struct point {
    int uv; /* 0: x,y given; 1: u,v given */
    double a, b;
} point;

static int cmd_eval(int argc, char **argv)
{
    const char *file = NULL;
    double t = 0.0;
    point *pts = calloc((size_t)argc, sizeof *pts);
    int np = 0, rc = 0;
    if (!pts) return 1;
    for (int i = 1; i < argc && !rc; ++i) {
        const char *v = NULL;
        int o;
        if (is_help(argv[i])) {
            help_eval(stdout);
            free(pts);
            return 0;
        } else if ((o = cli_opt(argc, argv, &i, "--xy", &v)) || (o = cli_opt(argc, argv, &i, "--uv", &v))) {
            if (o < 0 || cli_pair("road eval", argv[i - 1], v, &pts[np].a, &pts[np].b)) rc = 2;
            else pts[np++].uv = !strcmp(argv[i - 1], "--uv");
        } else if ((o = cli_opt(argc, argv, &i, "--t", &v))) {
            if (o < 0 || cli_double("road eval", "--t", v, &t)) rc = 2;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "rotyre road eval: unknown option %s\n", argv[i]);
            rc = 2;
        } else if (!file) {
            file = argv[i];
        } else {
            fprintf(stderr, "rotyre road eval: more than one file given\n");
            rc = 2;
        }
    }
    if (!rc && (!file || np == 0)) {
        help_eval(stderr);
        rc = 2;
    }
    rt_road *r = rc ? NULL : load(file);
    if (!rc && !r) rc = 1;
    if (!rc) {
        const int crg = rt_road_get_kind(r) == RT_ROAD_CRG;
        rt_road_hint hint = {0};
        for (int k = 0; k < np; ++k) {
            double x = pts[k].a, y = pts[k].b, u = NAN, vv = NAN, z = NAN;
            rt_road_sample s;
            int st;
            if (pts[k].uv) {
                if (!crg) {
                    fprintf(stderr, "rotyre road eval: --uv needs an OpenCRG road; %s is %s\n", file,
                            rt_road_kind_name(rt_road_get_kind(r)));
                    rc = 2;
                    break;
                }
                u = pts[k].a, vv = pts[k].b;
                st = rt_road_eval_uv(r, u, vv, &x, &y, &z);
                int st2 = rt_road_sample_at(r, t, x, y, &hint, &s);
                if (!st) st = st2;
            } else {
                st = rt_road_sample_at(r, t, x, y, &hint, &s);
                z = s.z;
                if (crg && rt_road_xy_to_uv(r, x, y, &hint, &u, &vv)) u = vv = NAN;
            }
            if (st) {
                z = NAN;
                fprintf(stderr, "rotyre road eval: no height at point %d (%s)\n", k + 1, rotyre_status_name(st));
                rc = 1;
            }
            if (crg)
                printf("%.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g\n", x, y, z, u, vv, s.dzdx, s.dzdy, s.mu);
            else
                printf("%.10g %.10g %.10g %.10g %.10g %.10g\n", x, y, z, s.dzdx, s.dzdy, s.mu);
        }
    }
    rt_road_free(r);
    free(pts);
    return rc;
}

/* gnuplot single-quoted string: a quote is written twice */
static void gp_quote(FILE *g, const char *s)
{
    fputc('\'', g);
    for (; *s; ++s) {
        if (*s == '\'') fputc('\'', g);
        fputc(*s, g);
    }
    fputc('\'', g);
}

static int plot_png(const char *csv, const char *png, const char *title)
{
    FILE *g = popen("gnuplot", "w");
    if (!g) {
        fprintf(stderr, "rotyre road profile: cannot start gnuplot\n");
        return -1;
    }
    fprintf(g, "set terminal png size 1000,500\nset output ");
    gp_quote(g, png);
    fprintf(g, "\nset datafile separator ','\nset key top left\nset grid\n"
               "set xlabel 'x [m]'\nset ylabel 'z [mm]'\nset title ");
    gp_quote(g, title);
    fprintf(g, " noenhanced\nplot ");
    gp_quote(g, csv);
    fprintf(g, " using 1:($3*1000) skip 1 with lines lw 2 title 'z'\n");
    int st = pclose(g);
    if (st == -1 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        fprintf(stderr, "rotyre road profile: gnuplot failed (status %d); the CSV %s is written\n", st, csv);
        return -1;
    }
    return 0;
}

static int cmd_profile(int argc, char **argv)
{
    const char *file = NULL, *out = NULL;
    double y = NAN, x0 = NAN, x1 = NAN, dx = NAN, t = 0.0;
    int plot = 1, rc = 0;
    for (int i = 1; i < argc && !rc; ++i) {
        const char *v = NULL;
        int o;
        if (is_help(argv[i])) {
            help_profile(stdout);
            return 0;
        } else if ((o = cli_opt(argc, argv, &i, "--y", &v))) {
            rc = o < 0 || cli_double("road profile", "--y", v, &y) ? 2 : 0;
        } else if ((o = cli_opt(argc, argv, &i, "--x0", &v))) {
            rc = o < 0 || cli_double("road profile", "--x0", v, &x0) ? 2 : 0;
        } else if ((o = cli_opt(argc, argv, &i, "--x1", &v))) {
            rc = o < 0 || cli_double("road profile", "--x1", v, &x1) ? 2 : 0;
        } else if ((o = cli_opt(argc, argv, &i, "--dx", &v))) {
            rc = o < 0 || cli_double("road profile", "--dx", v, &dx) ? 2 : 0;
        } else if ((o = cli_opt(argc, argv, &i, "--t", &v))) {
            rc = o < 0 || cli_double("road profile", "--t", v, &t) ? 2 : 0;
        } else if ((o = cli_opt(argc, argv, &i, "-o", &v)) || (o = cli_opt(argc, argv, &i, "--output", &v))) {
            if (o < 0) rc = 2;
            else out = v;
        } else if (!strcmp(argv[i], "--no-plot")) {
            plot = 0;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "rotyre road profile: unknown option %s\n", argv[i]);
            rc = 2;
        } else if (!file) {
            file = argv[i];
        } else {
            fprintf(stderr, "rotyre road profile: more than one file given\n");
            rc = 2;
        }
    }
    if (rc) return rc;
    if (!file || !out || isnan(y) || isnan(x0) || isnan(x1) || isnan(dx)) {
        fprintf(stderr, "rotyre road profile: FILE, --y, --x0, --x1, --dx and -o are required\n");
        help_profile(stderr);
        return 2;
    }
    if (!(dx > 0.0) || !(x1 > x0)) {
        fprintf(stderr, "rotyre road profile: need --dx > 0 and --x1 > --x0\n");
        return 2;
    }
    const double steps = (x1 - x0) / dx;
    if (steps > 1e7) {
        fprintf(stderr, "rotyre road profile: %.0f points are too many (limit 1e7)\n", steps);
        return 2;
    }
    rt_road *r = load(file);
    if (!r) return 1;
    cli_file f;
    if (cli_file_open(&f, "road profile", NULL, out)) {
        rt_road_free(r);
        return 1;
    }
    cli_file_puts(&f, "x [m],y [m],z [m],dzdx [-],dzdy [-],mu [-]\n");
    const long n = (long)(steps + 1e-9) + 1;
    rt_road_hint hint = {0};
    long bad = 0;
    for (long k = 0; k < n; ++k) {
        const double x = x0 + (double)k * dx;
        rt_road_sample s;
        if (rt_road_sample_at(r, t, x, y, &hint, &s)) ++bad, s.z = NAN;
        cli_file_printf(&f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", x, y, s.z, s.dzdx, s.dzdy, s.mu);
    }
    if (cli_file_close(&f)) { /* the reason is printed */
        rt_road_free(r);
        return 1;
    }
    printf("wrote %s (%ld points)\n", out, n);
    if (bad) fprintf(stderr, "rotyre road profile: %ld points have no height (nan in the CSV)\n", bad);
    rc = 0;
    if (plot) {
        if (!cli_have_gnuplot()) {
            fprintf(stderr, "rotyre road profile: gnuplot is not on PATH: no PNG (the CSV is written)\n");
        } else {
            size_t len = strlen(out);
            char *png = malloc(len + 5);
            if (!png) {
                rc = 1;
            } else {
                strcpy(png, out);
                if (len > 4 && !strcmp(png + len - 4, ".csv")) png[len - 4] = '\0';
                strcat(png, ".png");
                char title[600];
                snprintf(title, sizeof title, "%s: %s, y = %g m", file, rt_road_kind_name(rt_road_get_kind(r)), y);
                if (plot_png(out, png, title)) rc = 1;
                else printf("wrote %s\n", png);
                free(png);
            }
        }
    }
    rt_road_free(r);
    return rc ? rc : (bad ? 1 : 0);
}

int job_road(int argc, char **argv)
{
    if (argc < 2) {
        help_main(stderr);
        return 2;
    }
    const char *sub = argv[1];
    if (is_help(sub)) {
        help_main(stdout);
        return 0;
    }
    if (!strcmp(sub, "info")) return cmd_info(argc - 1, argv + 1);
    if (!strcmp(sub, "eval")) return cmd_eval(argc - 1, argv + 1);
    if (!strcmp(sub, "profile")) return cmd_profile(argc - 1, argv + 1);
    fprintf(stderr, "rotyre " JOB ": unknown sub-command '%s' (info, eval, profile)\n", sub);
    return 2;
}
