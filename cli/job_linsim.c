/* rotyre linsim: the linear model's time response to a poster or road-patch input signal. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_util.h"
#include "jobs.h"
#include "poster_signal.h"
#include "rig_output.h"
#include "rotyre/rotyre.h"

static void help(FILE *f)
{
    fprintf(f, "usage: rotyre linsim --model DIR/model.mat [--input NAME] [--signal sine|sweep|pink|pulse]\n"
               "                     [--peak M] [--freq HZ] [--f0 HZ] [--f1 HZ] [--width S] [--seed N]\n"
               "                     [--duration S] [--rate HZ] [--method implicit|modal] [--out DIR]\n"
               "       rotyre linsim --model DIR/model.mat --road FILE [--x0 M] [--y0 M] [--duration S] [--rate HZ] ...\n\n"
               "Time response of the linear model (rotyre linearise) from its steady state to one input\n"
               "signal (default ground_z, the poster; any input name of the model, e.g. patch_4_2), the\n"
               "poster signals of rotyre poster (default pink noise, peak 1 mm, 5-250 Hz, 1 s at 10 kHz).\n"
               "implicit: generalized-alpha with one sparse LU (docs/theory.md §17.3); modal: the modes of\n"
               "A to 350 Hz, exact per step, with the residual with fixed poles for the rest (§17.2.3;\n"
               "about 35 s to build on the shipped tyre, then 5 s at 10 kHz in 0.1 s). Writes DIR\n"
               "(default out/linsim):\n"
               "linsim.csv (t, the input, Fx..Mz deviations from the steady state), summary.json,\n"
               "linsim.png (gnuplot).\n"
               "--road: the model's road-patch inputs from a road file instead (a rolling model with a patch):\n"
               "every patch point samples the road under it as the wheel centre moves from (--x0, --y0) at the\n"
               "model's speed, so the node-to-node delays dx / v are exact (docs/theory.md §18.4); the input\n"
               "column is the road under the patch centre.\n");
}

/* linsim.csv (the input and the output deviations) and its plot */
static void write_csv(const char *out, const char *input, int k_in, const rotyre_linear_info *in, const rotyre_linear *m,
                      int n, double rate, const double *z, const double *y, cli_result *res)
{
    cli_file csv;
    if (cli_result_open(res, &csv, "linsim", out, "linsim.csv")) return;
    cli_file_printf(&csv, "t [s],%s [%s]", input, k_in >= 0 && k_in % 6 >= 3 && k_in < 12 ? "rad" : "m");
    for (int q = 0; q < in->ny; ++q)
        cli_file_printf(&csv, ",%s [%s]", rotyre_linear_output_name(m, q), q < 3 ? "N" : "N m");
    cli_file_puts(&csv, "\n");
    for (int k = 0; k < n; ++k) {
        cli_file_printf(&csv, "%.7g,%.7g", k / rate, z[k]);
        for (int q = 0; q < in->ny; ++q) cli_file_printf(&csv, ",%.7g", y[(size_t)k * in->ny + q]);
        cli_file_puts(&csv, "\n");
    }
    if (cli_result_close(res, &csv)) return;
    cli_gnuplot(res, "linsim", out, "linsim.gp",
                "set terminal pngcairo size 1000,700\nset output 'linsim.png'\nset datafile separator ','\n"
                "set multiplot layout 2,1\nset grid\nset ylabel 'force [N]'\n"
                "plot 'linsim.csv' every ::1 using 1:5 with lines title 'Fz', '' every ::1 using 1:3 with lines "
                "title 'Fx'\nset ylabel 'input'\nset xlabel 't [s]'\n"
                "plot 'linsim.csv' every ::1 using 1:2 with lines notitle\nunset multiplot\n");
}

int job_linsim(int argc, char **argv)
{
    const char *out = "out/linsim", *model = NULL, *input = "ground_z", *kind = "pink", *method = "implicit";
    const char *road_file = NULL;
    double x0 = 0, y0 = 0;
    signal_opts sig = {SIG_PINK, 1e-3, 20, 5, 250, 0.01, 10000, 1.0, 1};
    double seed = 1;
    const cli_optdef defs[] = {
        {"--model", CLI_STR, &model},    {"--out", CLI_STR, &out},        {"--input", CLI_STR, &input},
        {"--signal", CLI_STR, &kind},    {"--method", CLI_STR, &method},  {"--peak", CLI_NUM, &sig.peak},
        {"--freq", CLI_NUM, &sig.freq},  {"--f0", CLI_NUM, &sig.f0},      {"--f1", CLI_NUM, &sig.f1},
        {"--width", CLI_NUM, &sig.width}, {"--duration", CLI_NUM, &sig.duration}, {"--rate", CLI_NUM, &sig.rate},
        {"--seed", CLI_NUM, &seed},      {"--road", CLI_STR, &road_file}, {"--x0", CLI_NUM, &x0},
        {"--y0", CLI_NUM, &y0},
    };
    const int pr = cli_parse("linsim", argc, argv, defs, (int)(sizeof defs / sizeof defs[0]), help);
    if (pr) return pr == 1 ? 0 : 2;
    static const char *kinds[4] = {"sine", "sweep", "pink", "pulse"};
    int kk = 0;
    while (kk < 4 && strcmp(kind, kinds[kk])) ++kk;
    if (kk == 4 || (strcmp(method, "implicit") && strcmp(method, "modal"))) {
        fprintf(stderr, "rotyre linsim: --signal sine|sweep|pink|pulse, --method implicit|modal\n");
        return 2;
    }
    if (cli_seed("linsim", seed, &sig.seed)) return 2;
    sig.kind = kk == 0 ? SIG_SINE : kk == 1 ? SIG_SWEEP : kk == 2 ? SIG_PINK : SIG_PULSE;
    const int modal = !strcmp(method, "modal");
    if (!model) {
        fprintf(stderr, "rotyre linsim: give --model DIR/model.mat (from rotyre linearise)\n");
        return 2;
    }
    if (!(sig.rate > 0) || !(sig.duration > 0) || sig.duration * sig.rate > 1e8) {
        fprintf(stderr, "rotyre linsim: --rate and --duration must be > 0 (at most 1e8 samples)\n");
        return 2;
    }
    if (cli_outdir_prepare("linsim", out)) return 1;
    rotyre_linear *m = rotyre_linear_new();
    int st = m ? rotyre_linear_load(m, model) : ROTYRE_E_NOMEM;
    if (st) {
        cli_result r;
        cli_result_init(&r);
        cli_result_status(&r, st, m ? rotyre_last_error(m) : "out of memory");
        cli_result_report(&r, "linsim");
        cli_summary_short("linsim", out, &r, "model", model);
        rotyre_linear_free(m);
        return 1;
    }
    rotyre_linear_info in;
    rotyre_linear_get_info(m, &in);
    int n = 0, nin = 1, k_in = -1;
    double *z = NULL, *u = NULL;
    int *inputs = NULL;
    if (road_file) {
        /* the patch inputs from the road under the moving wheel */
        rotyre_road *road = rotyre_road_new();
        st = road ? rotyre_road_load(road, road_file) : ROTYRE_E_NOMEM;
        if (st < 0) {
            fprintf(stderr, "rotyre linsim: %s\n", road ? rotyre_last_error(road) : "out of memory");
            rotyre_road_free(road);
            rotyre_linear_free(m);
            return 1;
        }
        n = (int)llround(sig.duration * sig.rate);
        nin = in.patch_nx * in.patch_ny;
        u = nin > 0 ? malloc((size_t)n * nin * sizeof *u) : NULL;
        z = malloc((size_t)n * sizeof *z);
        inputs = nin > 0 ? malloc((size_t)nin * sizeof *inputs) : NULL;
        for (int j = 0; inputs && j < in.patch_ny; ++j)
            for (int i = 0; i < in.patch_nx; ++i) inputs[i + in.patch_nx * j] = rotyre_linear_patch_input(m, i, j);
        st = nin > 0 && u && z && inputs
                 ? rotyre_linear_patch_road(m, road, x0 + in.patch_x, y0 + in.patch_y, 1.0 / sig.rate, n, u)
                 : nin > 0 ? ROTYRE_E_NOMEM : ROTYRE_E_STATE;
        rotyre_road_free(road);
        if (st < 0) {
            fprintf(stderr, "rotyre linsim: %s\n", nin > 0 ? rotyre_last_error(m) : "the model has no road patch");
            free(u), free(z), free(inputs);
            rotyre_linear_free(m);
            return 1;
        }
        const int ic = in.patch_nx / 2 + in.patch_nx * (in.patch_ny / 2);
        for (int k = 0; k < n; ++k) z[k] = u[(size_t)k * nin + ic];
        input = "road_z_centre";
    } else {
        k_in = rotyre_linear_input_index(m, input);
        if (k_in < 0) {
            fprintf(stderr, "rotyre linsim: no input '%s' in %s\n", input, model);
            rotyre_linear_free(m);
            return 2;
        }
        z = poster_signal(&sig, &n);
        if (!z || n < 3) {
            fprintf(stderr, "rotyre linsim: could not make the signal (check its options)\n");
            free(z);
            rotyre_linear_free(m);
            return 2;
        }
    }
    double *y = malloc((size_t)n * in.ny * sizeof *y);
    rotyre_linsim_opts lo = {modal ? ROTYRE_TF_MODAL : ROTYRE_TF_EXACT, 1.0 / sig.rate, 0, 0};
    rotyre_tf_stats ts;
    memset(&ts, 0, sizeof ts);
    st = !y ? ROTYRE_E_NOMEM
         : road_file ? rotyre_linear_sim(m, &lo, n, nin, inputs, u, y, &ts)
                     : rotyre_linear_sim(m, &lo, n, 1, &k_in, z, y, &ts);
    cli_result res;
    cli_result_init(&res);
    cli_result_status(&res, st, rotyre_last_error(m));
    if (!st) write_csv(out, input, k_in, &in, m, n, sig.rate, z, y, &res);
    double rms[6] = {0};
    if (!st)
        for (int q = 0; q < in.ny && q < 6; ++q) {
            for (int k = 0; k < n; ++k) rms[q] += y[(size_t)k * in.ny + q] * y[(size_t)k * in.ny + q];
            rms[q] = sqrt(rms[q] / n);
        }
    cli_result_report(&res, "linsim");
    cli_file js;
    int summary_failed = cli_summary_open(&js, "linsim", out, &res);
    if (!summary_failed) {
        cli_json_str(&js, "model", model, 0);
        cli_json_str(&js, "input", input, 0);
        if (road_file) cli_json_str(&js, "road", road_file, 0), cli_json_num(&js, "patch_inputs", nin, 0);
        cli_json_str(&js, "method", modal ? "modal" : "implicit", 0);
        cli_json_num(&js, "samples", n, 0);
        cli_json_num(&js, "rate_Hz", sig.rate, 0);
        cli_json_num(&js, "rms_Fx_N", rms[0], 0);
        cli_json_num(&js, "rms_Fz_N", rms[2], 0);
        if (modal) cli_json_num(&js, "modes", ts.modes, 0);
        cli_json_num(&js, "wall_s", ts.wall_s, 0);
        cli_json_num(&js, "wall_steps_s", ts.wall_eval_s, 1);
        summary_failed = cli_summary_close(&js, out);
    }
    if (!cli_result_failed(&res) && !summary_failed)
        printf("linear response to %s, %d samples at %g Hz (%s): rms Fx %.3g N, Fz %.3g N; %.2f s (steps %.2f s)\n"
               "results in %s/ (linsim.csv, summary.json, linsim.png)\n",
               input, n, sig.rate, modal ? "modal" : "implicit", rms[0], rms[2], ts.wall_s, ts.wall_eval_s, out);
    st = cli_result_failed(&res) || summary_failed;
    free(z), free(y), free(u), free(inputs);
    rotyre_linear_free(m);
    return st ? 1 : 0;
}
