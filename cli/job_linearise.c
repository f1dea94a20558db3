/* rotyre linearise: the linear state-space model at steady free rolling, written to model.mat. */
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
    fprintf(f, "usage: rotyre linearise [--load N] [--speed M_PER_S] [--tyre FILE.tir] [--patch NXxNY]\n"
               "                        [--patch-size LxW] [--rim free|driven] [--inner-friction frozen|states]\n"
               "                        [--grid-phases K] [--check] [--out DIR]\n\n"
               "Steady free rolling on a flat road (rotyre steady), then the linear model of the deviations,\n"
               "dx/dt = A x + B u + B' du/dt, y = C x + D u + D' du/dt, by finite differences (docs/theory.md\n"
               "§17.1). Inputs: rim x, y, z, rx, ry, rz (carrier axes; ry is the carrier pitch with a free rim,\n"
               "the rim rotation with --rim driven), ground x, y, z, rx, ry, rz, and NX x NY road-patch heights\n"
               "(default the property file's [LINEARISATION] patch; --patch NXxNY over 1.25 x the footprint\n"
               "or --patch-size; --patch 0x0: none). Outputs: Fx Fy Fz Mx My Mz.\n"
               "--inner-friction states keeps the inner-friction perturbations as states (linearised at the\n"
               "steady strain rates; default frozen, see docs/theory.md §17.5).\n"
               "--grid-phases K (rolling): the mean of K linearisations with the grid turned k/K of a slot\n"
               "against the road, one parallel system of K x the states (docs/theory.md §18.3; default the\n"
               "property file's [LINEARISATION] GRID_PHASES, 1 when absent; standing always 1).\n"
               "--check linearises again with every step halved and reports the change of each matrix.\n"
               "Writes DIR/model.mat (A, B, Bp, C, D, Dp sparse, names, x0, y0, operating_point) and\n"
               "DIR/summary.json (default out/linearise).\n");
}

static int parse_pair(const char *s, char sep, double *a, double *b)
{
    char *end;
    *a = strtod(s, &end);
    if (end == s || *end != sep) return -1;
    const char *q = end + 1;
    *b = strtod(q, &end);
    return end == q || *end ? -1 : 0;
}

static int write_summary(const char *out, const char *tyre_file, const rotyre_linearise_opts *o,
                         const rotyre_linear_info *in, const cli_result *res)
{
    cli_file js;
    if (cli_summary_open(&js, "linearise", out, res)) return -1;
    cli_json_str(&js, "tyre", tyre_file, 0);
    cli_json_num(&js, "load_N", o->load, 0);
    cli_json_num(&js, "speed_mps", o->speed, 0);
    cli_json_str(&js, "rim", o->rim_driven ? "driven" : "free", 0);
    cli_json_str(&js, "inner_friction", o->inner_friction ? "states" : "frozen", 0);
    cli_json_num(&js, "grid_phases", in->grid_phases, 0);
    cli_json_num(&js, "states", in->nx, 0);
    cli_json_num(&js, "inputs", in->nu, 0);
    cli_json_num(&js, "outputs", in->ny, 0);
    cli_json_num(&js, "nnz_A", (double)in->nnz_A, 0);
    cli_json_num(&js, "omega0_rad_s", in->omega0, 0);
    cli_json_num(&js, "axle_height_m", in->axle_height, 0);
    cli_json_num(&js, "steady_residual", in->steady_residual, 0);
    cli_json_num(&js, "footprint_length_m", in->footprint_length, 0);
    cli_json_num(&js, "footprint_width_m", in->footprint_width, 0);
    cli_json_num(&js, "patch_nx", in->patch_nx, 0);
    cli_json_num(&js, "patch_ny", in->patch_ny, 0);
    cli_json_num(&js, "patch_dx_m", in->patch_dx, 0);
    cli_json_num(&js, "patch_dy_m", in->patch_dy, 0);
    if (in->step_checked) {
        static const char *k[6] = {"step_change_A", "step_change_B", "step_change_Bp", "step_change_C",
                                   "step_change_D", "step_change_Dp"};
        for (int q = 0; q < 6; ++q) cli_json_num(&js, k[q], in->step_change[q], 0);
    }
    cli_json_num(&js, "wall_steady_s", in->wall_steady_s, 0);
    cli_json_num(&js, "wall_linearise_s", in->wall_linearise_s, 1);
    return cli_summary_close(&js, out);
}

int job_linearise(int argc, char **argv)
{
    const char *tyre_file = cli_default_tyre(), *out = "out/linearise", *patch = NULL, *size = NULL, *rim = "free",
               *fric = "frozen";
    rotyre_linearise_opts o = {.speed = 20.0};
    double phases = 0, load = NAN; /* 0: the property file's; NAN: FNOMIN */
    const cli_optdef defs[] = {
        {"--tyre", CLI_STR, &tyre_file}, {"--out", CLI_STR, &out},      {"--load", CLI_NUM, &load},
        {"--speed", CLI_NUM, &o.speed},  {"--patch", CLI_STR, &patch},  {"--patch-size", CLI_STR, &size},
        {"--rim", CLI_STR, &rim},        {"--check", CLI_FLAG, &o.step_check}, {"--inner-friction", CLI_STR, &fric},
        {"--grid-phases", CLI_NUM, &phases},
    };
    const int pr = cli_parse("linearise", argc, argv, defs, (int)(sizeof defs / sizeof defs[0]), help);
    if (pr) return pr == 1 ? 0 : 2;
    int a = -1, b = -1; /* default: the property file's patch */
    char tail;
    /* integers, not strtod ("0x0" would read as hexadecimal) */
    if (patch && (sscanf(patch, "%dx%d%c", &a, &b, &tail) != 2 || a < 0 || b < 0 || a > 100 || b > 100 ||
                  (a > 0) != (b > 0))) {
        fprintf(stderr, "rotyre linearise: --patch NXxNY, e.g. 9x5 (0x0: none), not '%s'\n", patch);
        return 2;
    }
    o.patch_nx = a, o.patch_ny = b;
    if (!cli_grid_phases_ok(phases)) {
        fprintf(stderr, "rotyre linearise: --grid-phases K, a whole number 1 to 64\n");
        return 2;
    }
    o.grid_phases = (int)phases;
    if (size && (parse_pair(size, 'x', &o.patch_length, &o.patch_width) || !(o.patch_length > 0) ||
                 !(o.patch_width > 0))) {
        fprintf(stderr, "rotyre linearise: --patch-size LxW in metres, e.g. 0.2x0.18\n");
        return 2;
    }
    if (strcmp(rim, "free") && strcmp(rim, "driven")) {
        fprintf(stderr, "rotyre linearise: --rim free|driven\n");
        return 2;
    }
    o.rim_driven = !strcmp(rim, "driven");
    if (strcmp(fric, "frozen") && strcmp(fric, "states")) {
        fprintf(stderr, "rotyre linearise: --inner-friction frozen|states\n");
        return 2;
    }
    o.inner_friction = !strcmp(fric, "states");
    if (cli_load_ok("linearise", "--load", load)) return 2;
    if (!(o.speed >= 0)) {
        fprintf(stderr, "rotyre linearise: --speed M_PER_S (>= 0)\n");
        return 2;
    }
    rotyre_tyre *t = cli_open_tyre("linearise", tyre_file, out);
    if (!t) return 1;
    o.load = isnan(load) ? cli_nominal_load(t) : load;
    rotyre_linear *m = rotyre_linear_new();
    cli_result res;
    cli_result_init(&res);
    if (!m) cli_result_fail(&res, ROTYRE_E_NOMEM, "out of memory");
    else cli_result_status(&res, rotyre_linearise(m, t, &o), rotyre_last_error(m));
    char path[4400];
    snprintf(path, sizeof path, "%s/model.mat", out);
    if (!cli_result_failed(&res)) cli_result_status(&res, rotyre_linear_save(m, path), rotyre_last_error(m));
    rotyre_linear_info in;
    memset(&in, 0, sizeof in);
    if (m) rotyre_linear_get_info(m, &in);
    cli_result_report(&res, "linearise");
    if (write_summary(out, tyre_file, &o, &in, &res) || cli_result_failed(&res)) {
        rotyre_linear_free(m);
        rotyre_tyre_free(t);
        return 1;
    }
    printf("linear model at %g m/s, %g N: %d states, %d inputs, %d outputs, %lld entries in A; steady residual %.2g\n"
           "  grid phases %d; steady state %.1f s, linearisation %.1f s\n",
           o.speed, o.load, in.nx, in.nu, in.ny, in.nnz_A, in.steady_residual, in.grid_phases, in.wall_steady_s, in.wall_linearise_s);
    if (in.step_checked)
        printf("  step check (steps halved): A %.2g, B %.2g, B' %.2g, C %.2g, D %.2g, D' %.2g of the norm\n",
               in.step_change[0], in.step_change[1], in.step_change[2], in.step_change[3], in.step_change[4],
               in.step_change[5]);
    printf("results in %s/ (model.mat, summary.json)\n", out);
    rotyre_linear_free(m);
    rotyre_tyre_free(t);
    return 0;
}
