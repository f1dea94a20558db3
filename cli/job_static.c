/* rotyre static: inflate, then load on a flat road; stiffness curve, footprint, pressure map. */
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
    fprintf(f, "usage: rotyre static [--tyre FILE.tir] [--load N | --axle-height M] [--camber DEG] [--gas-law]\n"
               "                     [--out DIR]\n\n"
               "Inflate the tyre on its rim, then load it on a flat road to the vertical load (default: FNOMIN of\n"
               "the file) or hold the axle at a height. The inflation pressure is held, or with --gas-law the gas\n"
               "mass is fixed at inflation (p V^n constant, n = GAS_POLYTROPIC_INDEX). The vertical stiffness is\n"
               "printed both ways at the equilibrium. Writes to DIR (default out/static):\n"
               "  summary.json   load_N, deflection_m, vertical_stiffness_N_per_mm (the run's pressure law),\n"
               "                 vertical_stiffness_constant_pressure_N_per_mm, vertical_stiffness_gas_N_per_mm,\n"
               "                 gas_law, pressure_Pa, cavity_volume_m3, gas_law_error, footprint_length_m,\n"
               "                 footprint_width_m, inflated_radius_m, axle_height_m\n"
               "  stiffness.csv  load-deflection curve;  footprint.csv  contact pressure per tread element\n"
               "  stiffness.png, footprint.png  (when gnuplot is installed)\n");
}

/* summary.json: the figures of the loaded tyre (r says whether they are complete) */
static int write_summary(const char *out, const char *tyre_file, const cli_result *res, const rotyre_static_result *r,
                         int gas_law, double wall)
{
    cli_file js;
    if (cli_summary_open(&js, "static", out, res)) return -1;
    cli_json_str(&js, "tyre", tyre_file, 0);
    cli_json_num(&js, "load_N", r->load, 0);
    cli_json_num(&js, "deflection_m", r->deflection, 0);
    cli_json_num(&js, "vertical_stiffness_N_per_mm", r->vertical_stiffness * 1e-3, 0);
    cli_json_num(&js, "vertical_stiffness_constant_pressure_N_per_mm", r->vertical_stiffness_constant_pressure * 1e-3, 0);
    cli_json_num(&js, "vertical_stiffness_gas_N_per_mm", r->vertical_stiffness_gas * 1e-3, 0);
    cli_json_num(&js, "gas_law", gas_law, 0);
    cli_json_num(&js, "pressure_Pa", r->pressure, 0);
    cli_json_num(&js, "cavity_volume_m3", r->cavity_volume, 0);
    cli_json_num(&js, "gas_law_error", r->gas_law_error, 0);
    cli_json_num(&js, "footprint_length_m", r->footprint_length, 0);
    cli_json_num(&js, "footprint_width_m", r->footprint_width, 0);
    cli_json_num(&js, "inflated_radius_m", r->inflated_radius, 0);
    cli_json_num(&js, "axle_height_m", r->axle_height, 0);
    cli_json_num(&js, "newton_iterations", r->newton_iterations, 0);
    cli_json_num(&js, "wall_s", wall, 1);
    return cli_summary_close(&js, out);
}

/* stiffness.csv and footprint.csv; a write failure goes into res */
static void write_tables(const char *out, const rotyre_static_result *r, cli_result *res)
{
    cli_file c;
    if (!cli_result_open(res, &c, "static", out, "stiffness.csv")) {
        cli_file_puts(&c, "deflection_m,load_N\n");
        for (int k = 0; k < r->curve_n; ++k) cli_file_printf(&c, "%.6g,%.6g\n", r->curve_deflection[k], r->curve_load[k]);
        cli_result_close(res, &c);
    }
    if (!cli_result_open(res, &c, "static", out, "footprint.csv")) {
        cli_file_puts(&c, "x_m,y_m,pressure_Pa\n");
        for (int k = 0; k < r->foot_n; ++k)
            cli_file_printf(&c, "%.6g,%.6g,%.6g\n", r->foot_x[k], r->foot_y[k], r->foot_pressure[k]);
        cli_result_close(res, &c);
    }
}

static void plot(const char *out, cli_result *res)
{
    cli_gnuplot(res, "static", out, "stiffness.gp",
                "set terminal pngcairo size 800,600\nset output 'stiffness.png'\nset datafile separator ','\n"
                "set key off\nset grid\nset xlabel 'deflection [mm]'\nset ylabel 'vertical load [N]'\n"
                "set title 'Load-deflection, flat road'\n"
                "plot 'stiffness.csv' every ::1 using ($1*1000):2 with linespoints lw 2\n");
    cli_gnuplot(res, "static", out, "footprint.gp",
                "set terminal pngcairo size 800,600\nset output 'footprint.png'\nset datafile separator ','\n"
                "set size ratio -1\nset xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset cblabel 'pressure [kPa]'\n"
                "set title 'Contact pressure'\nset palette rgbformulae 33,13,10\n"
                "plot 'footprint.csv' every ::1 using ($1*1000):($2*1000):($3/1000) with points pt 5 ps 1.2 "
                "palette notitle\n");
}

int job_static(int argc, char **argv)
{
    const char *tyre_file = cli_default_tyre(), *out = "out/static", *v;
    double load = NAN, height = NAN, camber = 0; /* NAN: not given */
    int gas_law = 0;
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
            if (r < 0 || cli_double("static", "--load", v, &load)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--axle-height", &v))) {
            if (r < 0 || cli_double("static", "--axle-height", v, &height)) return 2;
        } else if ((r = cli_opt(argc, argv, &i, "--camber", &v))) {
            if (r < 0 || cli_double("static", "--camber", v, &camber)) return 2;
        } else if (!strcmp(argv[i], "--gas-law")) {
            gas_law = 1;
        } else {
            fprintf(stderr, "rotyre static: unknown option %s (see --help)\n", argv[i]);
            return 2;
        }
    }
    if (cli_load_ok("static", "--load", load)) return 2;
    if (!isnan(height) && !(height > 0)) {
        fprintf(stderr, "rotyre static: --axle-height %g: an axle height must be > 0 m\n", height);
        return 2;
    }
    rotyre_tyre *t = cli_open_tyre("static", tyre_file, out);
    if (!t) return 1;
    if (isnan(height)) height = 0;
    if (isnan(load)) load = height > 0 ? 0 : cli_nominal_load(t); /* FNOMIN from the file */
    rotyre_static_opts o = {load, height, camber * M_PI / 180.0, 0, gas_law};
    rotyre_static_result r;
    memset(&r, 0, sizeof r);
    const double w0 = rt_wall_seconds();
    cli_result res;
    cli_result_init(&res);
    cli_result_status(&res, rotyre_static_run(t, NULL, &o, &r), rotyre_last_error(t));
    const double wall = rt_wall_seconds() - w0;
    write_tables(out, &r, &res);
    if (!cli_result_failed(&res)) plot(out, &res);
    cli_result_report(&res, "static");
    gas_law = gas_law || r.gas_law; /* the option, or the file's GAS_LAW */
    if (write_summary(out, tyre_file, &res, &r, gas_law, wall) || cli_result_failed(&res)) {
        rotyre_tyre_free(t);
        return 1;
    }
    printf("load %.1f N  deflection %.2f mm  vertical stiffness %.1f N/mm  footprint %.1f x %.1f mm  (%.1f s)\n", r.load,
           r.deflection * 1e3, r.vertical_stiffness * 1e-3, r.footprint_length * 1e3, r.footprint_width * 1e3, wall);
    printf("vertical stiffness %.1f N/mm with the pressure held, %.1f N/mm with the gas law (n %.2f); pressure %.0f Pa, "
           "cavity %.5f m^3%s\n",
           r.vertical_stiffness_constant_pressure * 1e-3, r.vertical_stiffness_gas * 1e-3,
           r.gas_polytropic_index, r.pressure, r.cavity_volume, gas_law ? " (gas law from inflation)" : "");
    printf("results in %s/\n", out);
    rotyre_tyre_free(t);
    return 0;
}
