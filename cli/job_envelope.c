/* rotyre envelope: the road as the golden tyre touches it (and the geometric closing), as grids. */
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
    fprintf(f,
            "usage: rotyre envelope --road FILE [--golden FILE.tir] [-o GRID.rgd] [--x0 M] [--x1 M] [--y0 M]\n"
            "                       [--width M] [--dx M] [--dy M] [--speed M/S] [--load N]\n"
            "                       [--method golden|geometric|both] [--out DIR]\n\n"
            "Envelopes a road for the linear model (docs/theory.md §18.6). golden: the golden tyre (default\n"
            "data/tyres/golden_245_40R18.tir) rolls over the road with the wheel centre from --x0 to --x1\n"
            "(default 0 .. 1 m) at --speed (5 m/s) and --load (its FNOMIN); the road heights under its tread\n"
            "elements in contact fill a grid of --dx x --dy (2 x 10 mm) over --width (0.2 m) about --y0, and\n"
            "the cells no element touched are bridged along x (gaps up to its footprint), the rest filled\n"
            "from the lanes beside. geometric: each lane closed with the golden tyre's rigid outline (its\n"
            "static footprint length as a flat, its loaded radius), no tyre run.\n"
            "Writes -o (default DIR/enveloped.rgd; geometric: DIR/geometric.rgd, both: the two) and in DIR\n"
            "(default out/envelope) summary.json, profile.csv and profile.png (the centre lane: raw road and\n"
            "the envelopes).\n");
}

/* profile.csv and .png: the centre lane, raw and enveloped */
static void write_profile(const char *out, rotyre_road *road, const char *gpath, const char *opath,
                          const rotyre_envelope_result *r, double y0, cli_result *res)
{
    rotyre_road *eg = gpath ? rotyre_road_new() : NULL, *eo = opath ? rotyre_road_new() : NULL;
    if (eg && rotyre_road_load(eg, gpath) < 0) rotyre_road_free(eg), eg = NULL;
    if (eo && rotyre_road_load(eo, opath) < 0) rotyre_road_free(eo), eo = NULL;
    cli_file cf;
    if (!cli_result_open(res, &cf, "envelope", out, "profile.csv")) {
        cli_file_puts(&cf, "x_m,raw_m,golden_m,geometric_m\n");
        for (int i = 0; i < r->nx; ++i) {
            const double x = r->x0 + i * r->dx;
            double z = NAN, zg = NAN, zo = NAN;
            rotyre_road_eval(road, x, y0, &z, NULL, NULL);
            if (eg) rotyre_road_eval(eg, x, y0, &zg, NULL, NULL);
            if (eo) rotyre_road_eval(eo, x, y0, &zo, NULL, NULL);
            cli_file_printf(&cf, "%.6g,%.6g,%.6g,%.6g\n", x, z, zg, zo);
        }
        if (!cli_result_close(res, &cf))
            cli_gnuplot(res, "envelope", out, "profile.gp",
                        "set terminal pngcairo size 1000,500\nset output 'profile.png'\nset datafile separator ','\n"
                        "set grid\nset xlabel 'x [m]'\nset ylabel 'height [mm]'\nset key top right\n"
                        "plot 'profile.csv' every ::1 using 1:($2*1e3) with lines lw 2 title 'raw road', "
                        "'' every ::1 using 1:($3*1e3) with lines lw 2 title 'golden tyre', "
                        "'' every ::1 using 1:($4*1e3) with lines lw 2 dt 2 title 'geometric closing'\n");
    }
    rotyre_road_free(eg), rotyre_road_free(eo);
}

int job_envelope(int argc, char **argv)
{
    char golden_default[4200];
    snprintf(golden_default, sizeof golden_default, "%s", cli_default_tyre());
    char *slash = strrchr(golden_default, '/');
    if (slash) snprintf(slash + 1, sizeof golden_default - (size_t)(slash + 1 - golden_default), "golden_245_40R18.tir");
    const char *golden = golden_default, *road_file = NULL, *grid = NULL, *out = "out/envelope", *method = "golden";
    rotyre_envelope_opts o;
    memset(&o, 0, sizeof o);
    o.x_start = 0.0, o.x_end = 1.0;
    double load = NAN; /* the golden tyre's FNOMIN */
    const cli_optdef defs[] = {
        {"--golden", CLI_STR, &golden}, {"--road", CLI_STR, &road_file}, {"-o", CLI_STR, &grid},
        {"--out", CLI_STR, &out},       {"--method", CLI_STR, &method},  {"--x0", CLI_NUM, &o.x_start},
        {"--x1", CLI_NUM, &o.x_end},    {"--y0", CLI_NUM, &o.y0},        {"--width", CLI_NUM, &o.width},
        {"--dx", CLI_NUM, &o.dx},       {"--dy", CLI_NUM, &o.dy},        {"--speed", CLI_NUM, &o.speed},
        {"--load", CLI_NUM, &load},
    };
    const int pr = cli_parse("envelope", argc, argv, defs, (int)(sizeof defs / sizeof defs[0]), help);
    if (pr) return pr == 1 ? 0 : 2;
    const int do_golden = !strcmp(method, "golden") || !strcmp(method, "both");
    const int do_geo = !strcmp(method, "geometric") || !strcmp(method, "both");
    if (!road_file || (!do_golden && !do_geo)) {
        fprintf(stderr, "rotyre envelope: give --road FILE; --method golden|geometric|both\n");
        return 2;
    }
    if (cli_load_ok("envelope", "--load", load)) return 2;
    o.load = isnan(load) ? 0 : load; /* 0: the library takes FNOMIN */
    rotyre_tyre *t = cli_open_tyre_as("envelope", golden, out, "golden");
    if (!t) return 1;
    rotyre_road *road = rotyre_road_new();
    cli_result r;
    cli_result_init(&r);
    if (!road) cli_result_fail(&r, ROTYRE_E_NOMEM, "out of memory");
    else cli_result_status(&r, rotyre_road_load(road, road_file), rotyre_last_error(road));
    char gpath[4300], opath[4300];
    snprintf(gpath, sizeof gpath, "%s", grid && do_golden ? grid : "");
    if (!gpath[0]) snprintf(gpath, sizeof gpath, "%s/enveloped.rgd", out);
    snprintf(opath, sizeof opath, "%s", grid && !do_golden ? grid : "");
    if (!opath[0]) snprintf(opath, sizeof opath, "%s/geometric.rgd", out);
    rotyre_envelope_result rg, ro;
    memset(&rg, 0, sizeof rg), memset(&ro, 0, sizeof ro);
    double R = NAN, L = NAN;
    const double w0 = rt_wall_seconds();
    if (!cli_result_failed(&r) && do_golden)
        cli_result_status(&r, rotyre_envelope_run(t, road, &o, gpath, &rg), rotyre_last_error(t));
    const double w_golden = rt_wall_seconds() - w0;
    if (!cli_result_failed(&r) && do_geo)
        cli_result_status(&r, rotyre_envelope_geometric(t, road, &o, opath, &ro, &R, &L), rotyre_last_error(t));
    const double w_geo = rt_wall_seconds() - w0 - w_golden;
    if (!cli_result_failed(&r)) write_profile(out, road, do_golden ? gpath : NULL, do_geo ? opath : NULL,
                                              do_golden ? &rg : &ro, o.y0, &r);
    cli_result_report(&r, "envelope");
    cli_file js;
    int summary_failed = cli_summary_open(&js, "envelope", out, &r);
    if (!summary_failed) {
        cli_json_str(&js, "golden", golden, 0);
        cli_json_str(&js, "road", road_file, 0);
        if (do_golden) {
            cli_json_str(&js, "golden_grid", gpath, 0);
            cli_json_num(&js, "nx", rg.nx, 0), cli_json_num(&js, "ny", rg.ny, 0);
            cli_json_num(&js, "touched_cells", (double)rg.touched_cells, 0);
            cli_json_num(&js, "samples", (double)rg.samples, 0);
            cli_json_num(&js, "wall_golden_s", w_golden, 0);
        }
        if (do_geo) {
            cli_json_str(&js, "geometric_grid", opath, 0);
            cli_json_num(&js, "outline_radius_m", R, 0), cli_json_num(&js, "outline_flat_m", L, 0);
            cli_json_num(&js, "wall_geometric_s", w_geo, 0);
        }
        cli_json_num(&js, "dx_m", do_golden ? rg.dx : ro.dx, 0);
        cli_json_num(&js, "dy_m", do_golden ? rg.dy : ro.dy, 1);
        summary_failed = cli_summary_close(&js, out);
    }
    if (!cli_result_failed(&r) && !summary_failed)
        printf("enveloped %s: %s%s%s; results in %s/\n", road_file, do_golden ? gpath : "", do_golden && do_geo ? ", " : "",
               do_geo ? opath : "", out);
    rotyre_road_free(road);
    rotyre_tyre_free(t);
    return cli_result_failed(&r) || summary_failed ? 1 : 0;
}
