/* rotyre modes: the modes of the spinning free tyre from its Eulerian linear model. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_util.h"
#include "jobs.h"
#include "rig_output.h"
#include "rotyre/rotyre.h"

static void help(FILE *f)
{
    fprintf(f, "usage: rotyre modes (--load N [--speed M_PER_S] | --unloaded [--spin RAD_PER_S]) [--tyre FILE.tir]\n"
               "                    [--fmin HZ] [--fmax HZ] [--out DIR]\n\n"
               "The modes of the tyre's linear model (the Eulerian description at a steady state) in the band\n"
               "(default 1-350 Hz): frequency, damping ratio and a name from the shape (R<n>, L<n>, rotation,\n"
               "lateral, yaw/camber, breathing; on the road fore-aft and vertical; 'forward' / 'backward' for\n"
               "waves running with / against the rotation).\n"
               "  --load N [--speed V]    free rolling on a flat road at that load and speed (default 0: standing)\n"
               "  --unloaded [--spin W]   the inflated tyre on its rim, no road, spinning at W rad/s\n"
               "Writes to DIR (default out/modes):\n"
               "  summary.json  modes: [{freq_hz, damping_ratio, name}], the operating point, steady_residual\n"
               "  modes.csv     the same table\n");
}

int job_modes(int argc, char **argv)
{
    const char *tyre_file = cli_default_tyre(), *out = "out/modes", *v;
    rotyre_modes_opts o = {0, 1.0, 350.0, 0, 0, 0};
    int unloaded = 0;
    for (int i = 1; i < argc; ++i) {
        int r;
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            help(stdout);
            return 0;
        } else if (!strcmp(argv[i], "--unloaded")) {
            unloaded = 1;
        } else if ((r = cli_opt(argc, argv, &i, "--load", &v))) {
            if (r < 0 || cli_double("modes", "--load", v, &o.load)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--speed", &v))) {
            if (r < 0 || cli_double("modes", "--speed", v, &o.speed)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--tyre", &v))) {
            if (r < 0) return 2;
            tyre_file = v;
        } else if ((r = cli_opt(argc, argv, &i, "--out", &v))) {
            if (r < 0) return 2;
            out = v;
        } else if ((r = cli_opt(argc, argv, &i, "--spin", &v))) {
            if (r < 0 || cli_double("modes", "--spin", v, &o.spin)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--fmin", &v))) {
            if (r < 0 || cli_double("modes", "--fmin", v, &o.fmin_hz)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--fmax", &v))) {
            if (r < 0 || cli_double("modes", "--fmax", v, &o.fmax_hz)) return 2;
        } else {
            fprintf(stderr, "rotyre modes: unknown option %s (see --help)\n", argv[i]);
            return 2;
        }
    }
    if (unloaded == (o.load > 0)) {
        fprintf(stderr, "rotyre modes: give either --load N (on the road) or --unloaded (see --help)\n");
        return 2;
    }
    if (unloaded && o.speed != 0) {
        fprintf(stderr, "rotyre modes: --speed is for the road (--load); the unloaded tyre takes --spin\n");
        return 2;
    }
    if (!unloaded && o.spin != 0) {
        fprintf(stderr, "rotyre modes: --spin is for --unloaded; on the road the spin is the free-rolling one\n");
        return 2;
    }
    if (!(o.fmin_hz > 0) || !(o.fmax_hz > o.fmin_hz)) {
        fprintf(stderr, "rotyre modes: the band %g-%g Hz needs 0 < fmin < fmax\n", o.fmin_hz, o.fmax_hz);
        return 2;
    }
    rotyre_tyre *t = cli_open_tyre("modes", tyre_file, out);
    if (!t) return 1;
    int st;
    rotyre_modes_result r;
    const double w0 = cli_wall();
    st = rotyre_modes_run(t, &o, &r);
    const double wall = cli_wall() - w0;
    FILE *js = cli_open_out(out, "summary.json");
    if (js) {
        fprintf(js, "{\n");
        cli_json_str(js, "job", "modes", 0);
        cli_json_str(js, "tyre", tyre_file, 0);
        cli_json_str(js, "status", rotyre_status_name(st), 0);
        if (st) cli_json_str(js, "message", rotyre_last_error(t), 0);
        cli_json_str(js, "operating_point", unloaded ? "unloaded, fixed rim, spinning" : "free rolling on a flat road", 0);
        cli_json_num(js, "spin_rad_s", unloaded ? o.spin : r.steady.omega0, 0);
        if (!unloaded) {
            cli_json_num(js, "load_N", o.load, 0);
            cli_json_num(js, "speed_mps", o.speed, 0);
            cli_json_num(js, "effective_rolling_radius_m", r.steady.effective_radius, 0);
            cli_json_num(js, "rolling_resistance", r.steady.rolling_resistance, 0);
            cli_json_num(js, "axle_height_m", r.steady.axle_height, 0);
        }
        cli_json_num(js, "fmin_hz", o.fmin_hz, 0);
        cli_json_num(js, "fmax_hz", o.fmax_hz, 0);
        cli_json_num(js, "steady_residual", r.steady_residual, 0);
        cli_json_num(js, "crown_radius_growth_m", r.crown_radius_growth, 0);
        cli_json_num(js, "states", r.states, 0);
        cli_json_num(js, "wall_steady_s", r.wall_steady_s, 0);
        cli_json_num(js, "wall_modes_s", r.wall_modes_s, 0);
        cli_json_num(js, "wall_s", wall, 0);
        fprintf(js, "  \"modes\": [");
        for (int k = 0; k < r.n; ++k)
            fprintf(js, "%s\n    {\"freq_hz\": %.6g, \"damping_ratio\": %.6g, \"name\": \"%s\"}", k ? "," : "",
                    r.modes[k].freq_hz, r.modes[k].damping_ratio, r.modes[k].name);
        fprintf(js, "\n  ]\n}\n");
        fclose(js);
    }
    FILE *c = cli_open_out(out, "modes.csv");
    if (c) {
        fprintf(c, "freq_Hz,damping_ratio,harmonic,direction,name\n");
        for (int k = 0; k < r.n; ++k)
            fprintf(c, "%.6g,%.6g,%d,%d,%s\n", r.modes[k].freq_hz, r.modes[k].damping_ratio, r.modes[k].harmonic,
                    r.modes[k].direction, r.modes[k].name);
        fclose(c);
    }
    if (st) {
        fprintf(stderr, "rotyre modes: %s\n", rotyre_last_error(t));
        rotyre_tyre_free(t);
        return 1;
    }
    if (unloaded)
        printf("%d modes in %g-%g Hz at %g rad/s (steady residual %.2g; %.1f s)\n", r.n, o.fmin_hz, o.fmax_hz, o.spin,
               r.steady_residual, wall);
    else
        printf("%d modes in %g-%g Hz rolling at %g m/s, %g N (spin %.4g rad/s; steady residual %.2g; %.1f s)\n", r.n,
               o.fmin_hz, o.fmax_hz, o.speed, o.load, r.steady.omega0, r.steady_residual, wall);
    for (int k = 0; k < r.n; ++k)
        printf("  %8.2f Hz  zeta %.4f  %s\n", r.modes[k].freq_hz, r.modes[k].damping_ratio, r.modes[k].name);
    printf("results in %s/\n", out);
    rotyre_tyre_free(t);
    return 0;
}
