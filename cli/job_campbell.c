/* rotyre campbell: modes of the rolling tyre over a list of speeds (table, CSV, PNG). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_util.h"
#include "jobs.h"
#include "rig_output.h"
#include "rotyre/rotyre.h"

#define MAX_SPEEDS 32

static void help(FILE *f)
{
    fprintf(f, "usage: rotyre campbell [--load N] [--speeds V1,V2,...] [--tyre FILE.tir] [--fmin HZ] [--fmax HZ]\n"
               "                       [--out DIR]\n\n"
               "Modes of the tyre rolling freely on a flat road (rotyre modes --load N --speed V) at each speed\n"
               "(default 0,10,20,30,40 m/s at the nominal load, band 5-130 Hz). Writes to DIR (default\n"
               "out/campbell): summary.json (campbell: [{speed_mps, spin_rad_s, modes: [...]}]),\n"
               "campbell.csv (speed_mps, freq_Hz, damping_ratio, name), campbell_tracked.csv (the lowest\n"
               "fore-aft and vertical mode per speed) and campbell.png (gnuplot).\n");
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

int job_campbell(int argc, char **argv)
{
    const char *tyre_file = cli_default_tyre(), *out = "out/campbell", *v;
    double speeds[MAX_SPEEDS] = {0, 10, 20, 30, 40}, load = 0, fmin = 5, fmax = 130;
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
    rotyre_tyre *t = cli_open_tyre("campbell", tyre_file, out);
    if (!t) return 1;
    int st;
    if (load <= 0) load = cli_nominal_load(t);
    FILE *js = cli_open_out(out, "summary.json"), *csv = cli_open_out(out, "campbell.csv");
    if (!js || !csv) {
        if (js) fclose(js);
        if (csv) fclose(csv);
        rotyre_tyre_free(t);
        return 1;
    }
    fprintf(csv, "speed_mps,freq_Hz,damping_ratio,name\n");
    FILE *tr = cli_open_out(out, "campbell_tracked.csv"); /* the plot's lines (NaN: not found) */
    if (tr) fprintf(tr, "speed_mps,fore_aft_Hz,vertical_Hz\n");
    fprintf(js, "{\n");
    cli_json_str(js, "job", "campbell", 0);
    cli_json_str(js, "tyre", tyre_file, 0);
    cli_json_num(js, "load_N", load, 0);
    fprintf(js, "  \"campbell\": [");
    int failed = 0;
    const double w0 = rt_wall_seconds();
    rotyre_modes_opts o = {0, fmin, fmax, 0, load, 0, 0, NULL};
    rotyre_modes_result res[MAX_SPEEDS];
    st = rotyre_campbell_run(t, &o, speeds, ns, res);
    if (st) {
        fprintf(stderr, "rotyre campbell: %s\n", rotyre_last_error(t));
        failed = 1;
    }
    for (int s = 0; s < ns; ++s) {
        const rotyre_modes_result *r = &res[s];
        const int ok = r->modes != NULL;
        fprintf(js, "%s\n    {\"speed_mps\": %g, \"status\": \"%s\"", s ? "," : "", speeds[s], ok ? "OK" : "not reached");
        if (!ok) {
            fprintf(js, "}");
            continue;
        }
        fprintf(js, ", \"spin_rad_s\": %.6g, \"rolling_resistance\": %.6g, \"steady_residual\": %.3g, \"modes\": [",
                r->steady.omega0, r->steady.rolling_resistance, r->steady_residual);
        printf("%5.1f m/s (spin %.4g rad/s, RRC %.4f):", speeds[s], r->steady.omega0, r->steady.rolling_resistance);
        /* the tracked modes: the lowest named fore-aft and the lowest named vertical (a higher
         * in-plane mode of harmonic 0 or 1 can carry the same name) */
        int seen_fa = 0, seen_v = 0;
        double f_fa = NAN, f_v = NAN;
        for (int k = 0; k < r->n; ++k) {
            const rotyre_mode *m = &r->modes[k];
            fprintf(js, "%s{\"freq_hz\": %.6g, \"damping_ratio\": %.6g, \"name\": \"%s\"}", k ? ", " : "", m->freq_hz,
                    m->damping_ratio, m->name);
            fprintf(csv, "%g,%.6g,%.6g,%s\n", speeds[s], m->freq_hz, m->damping_ratio, m->name);
            int *seen = !strcmp(m->name, "fore-aft") ? &seen_fa : !strcmp(m->name, "vertical") ? &seen_v : NULL;
            if (seen && !*seen) {
                *seen = 1;
                *(seen == &seen_fa ? &f_fa : &f_v) = m->freq_hz;
                printf("  %s %.2f Hz (zeta %.3f)", m->name, m->freq_hz, m->damping_ratio);
            }
        }
        if (tr) fprintf(tr, "%g,%.6g,%.6g\n", speeds[s], f_fa, f_v);
        printf("  [%d modes]\n", r->n);
        fprintf(js, "]}");
    }
    fprintf(js, "\n  ],\n");
    cli_json_num(js, "wall_s", rt_wall_seconds() - w0, 1);
    fprintf(js, "}\n");
    fclose(js);
    fclose(csv);
    if (tr) fclose(tr);
    cli_gnuplot(out, "campbell.gp",
                "set terminal pngcairo size 900,650\nset output 'campbell.png'\nset datafile separator ','\n"
                "set grid\nset xlabel 'speed [m/s]'\nset ylabel 'frequency [Hz]'\nset key outside right\n"
                "set title 'Campbell diagram (free rolling, linear model)'\n"
                "plot 'campbell_tracked.csv' every ::1 using 1:2 w lp pt 7 lw 2 t 'fore-aft', \\\n"
                "     '' every ::1 using 1:3 w lp pt 5 lw 2 t 'vertical', \\\n"
                "     'campbell.csv' every ::1 using 1:2 w p pt 1 lc 'gray' t 'all modes'\n");
    printf("results in %s/\n", out);
    rotyre_tyre_free(t);
    return failed;
}
