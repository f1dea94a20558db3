/* rotyre steady: steady free rolling on a flat road in the Eulerian description. */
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
    fprintf(f, "usage: rotyre steady --load N --speed M_PER_S [--path direct|transient] [--settle S] [--tyre FILE.tir]\n"
               "                     [--out DIR]\n\n"
               "Static preload on a flat road, then continuation in speed to the steady free-rolling state of\n"
               "the Eulerian description (a true fixed point: Newton on its residual, the spin closed by\n"
               "My = 0, the axle height by Fz = load). --path transient gets there instead from a free\n"
               "transient roll of S seconds (default 0.3) mapped into the Eulerian slots (docs/theory.md\n"
               "§15.6). Writes DIR/summary.json (default out/steady):\n"
               "  residual, omega0_rad_s, effective_rolling_radius_m, rolling_resistance, axle_height_m,\n"
               "  Fx_N, Fz_N, My_Nm, footprint_length_m, footprint_width_m, newton_iterations, continuation_steps, wall_s\n");
}

static int write_summary(const char *out, const char *tyre_file, const char *path, const rotyre_steady_opts *o,
                         const rotyre_steady_result *r, const cli_result *res)
{
    cli_file js;
    if (cli_summary_open(&js, "steady", out, res)) return -1;
    cli_json_str(&js, "tyre", tyre_file, 0);
    cli_json_num(&js, "load_N", o->load, 0);
    cli_json_num(&js, "speed_mps", o->speed, 0);
    cli_json_str(&js, "path", path, 0);
    cli_json_num(&js, "residual", r->residual, 0);
    cli_json_num(&js, "omega0_rad_s", r->omega0, 0);
    cli_json_num(&js, "effective_rolling_radius_m", r->effective_radius, 0);
    cli_json_num(&js, "rolling_resistance", r->rolling_resistance, 0);
    cli_json_num(&js, "axle_height_m", r->axle_height, 0);
    cli_json_num(&js, "Fx_N", r->Fx, 0);
    cli_json_num(&js, "Fz_N", r->Fz, 0);
    cli_json_num(&js, "My_Nm", r->My, 0);
    cli_json_num(&js, "footprint_length_m", r->footprint_length, 0);
    cli_json_num(&js, "footprint_width_m", r->footprint_width, 0);
    cli_json_num(&js, "newton_iterations", r->newton, 0);
    cli_json_num(&js, "continuation_steps", r->continuation_steps, 0);
    cli_json_num(&js, "wall_s", r->wall_s, 1);
    return cli_summary_close(&js, out);
}

int job_steady(int argc, char **argv)
{
    const char *tyre_file = cli_default_tyre(), *out = "out/steady", *v;
    rotyre_steady_opts o = {0, -1, 0, 0};
    const char *path = "direct";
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
            if (r < 0 || cli_double("steady", "--load", v, &o.load)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--speed", &v))) {
            if (r < 0 || cli_double("steady", "--speed", v, &o.speed)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--settle", &v))) {
            if (r < 0 || cli_double("steady", "--settle", v, &o.settle)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--path", &v))) {
            if (r < 0 || (strcmp(v, "direct") && strcmp(v, "transient"))) {
                fprintf(stderr, "rotyre steady: --path direct|transient\n");
                return 2;
            }
            path = v;
            o.transient_path = !strcmp(v, "transient");
        } else {
            fprintf(stderr, "rotyre steady: unknown option %s (see --help)\n", argv[i]);
            return 2;
        }
    }
    if (!(o.load > 0) || !(o.speed >= 0)) {
        fprintf(stderr, "rotyre steady: give --load N (> 0) and --speed M_PER_S (>= 0)\n");
        return 2;
    }
    rotyre_tyre *t = cli_open_tyre("steady", tyre_file, out);
    if (!t) return 1;
    rotyre_steady_result r;
    memset(&r, 0, sizeof r);
    cli_result res;
    cli_result_init(&res);
    cli_result_status(&res, rotyre_steady_run(t, &o, &r), rotyre_last_error(t));
    cli_result_report(&res, "steady");
    if (write_summary(out, tyre_file, path, &o, &r, &res) || cli_result_failed(&res)) {
        rotyre_tyre_free(t);
        return 1;
    }
    printf("steady free rolling at %g m/s, %g N: residual %.2g, spin %.5g rad/s, effective radius %.5f m, rolling "
           "resistance %.5f, axle %.5f m, Fx %.2f N, My %.2g N m, footprint %.0f x %.0f mm (%.1f s)\n",
           o.speed, o.load, r.residual, r.omega0, r.effective_radius, r.rolling_resistance, r.axle_height, r.Fx, r.My,
           1e3 * r.footprint_length, 1e3 * r.footprint_width, r.wall_s);
    printf("results in %s/\n", out);
    rotyre_tyre_free(t);
    return 0;
}
