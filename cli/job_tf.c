/* rotyre tf: transfer functions of the linear model (exact and/or modal): CSV, Bode PNG, summary. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_util.h"
#include "jobs.h"
#include "rig_output.h"
#include "rotyre/rotyre.h"

#define MAX_SEL 32

static void help(FILE *f)
{
    fprintf(f, "usage: rotyre tf [--model DIR/model.mat | --tyre FILE.tir --load N --speed M_PER_S]\n"
               "                 [--inputs a,b,..] [--outputs a,b,..] [--fmin HZ] [--fmax HZ] [--nf N]\n"
               "                 [--method exact|modal|both] [--jobs N] [--out DIR]\n\n"
               "G(i w) = C (i w I - A)^-1 (B + i w B') + D + i w D' of the linear model (rotyre linearise), at\n"
               "NF frequencies from FMIN to FMAX (default 351 from 0 to 350 Hz), for the input and output names\n"
               "given (default inputs rim_z,ground_z, outputs Fx,Fz). exact: a sparse complex solve per\n"
               "frequency; modal: the modes of A up to max(350, 1.4 FMAX) Hz with a dynamic residual; both:\n"
               "the two and their largest difference. --jobs: threads over the frequencies (exact; default the\n"
               "available cores; the result is the same). Writes DIR (default out/tf): tf.csv (f_Hz, then per\n"
               "pair magnitude and phase in degrees), summary.json, bode.png (gnuplot).\n");
}

static int split(char *s, char **out, int cap)
{
    int n = 0;
    for (char *p = strtok(s, ","); p && n < cap; p = strtok(NULL, ",")) out[n++] = p;
    return n;
}

int job_tf(int argc, char **argv)
{
    const char *tyre_file = cli_default_tyre(), *out = "out/tf", *model = NULL, *method = "exact";
    const char *ins = "rim_z,ground_z", *outs = "Fx,Fz";
    double fmin = 0, ftop = 350, load = NAN, speed = 20, nfd = 351; /* load NAN: FNOMIN */
    double jobsd = cli_available_cores();
    const cli_optdef defs[] = {
        {"--tyre", CLI_STR, &tyre_file}, {"--model", CLI_STR, &model},   {"--out", CLI_STR, &out},
        {"--inputs", CLI_STR, &ins},     {"--outputs", CLI_STR, &outs},  {"--method", CLI_STR, &method},
        {"--fmin", CLI_NUM, &fmin},      {"--fmax", CLI_NUM, &ftop},     {"--nf", CLI_NUM, &nfd},
        {"--load", CLI_NUM, &load},      {"--speed", CLI_NUM, &speed},   {"--jobs", CLI_NUM, &jobsd},
    };
    const int pr = cli_parse("tf", argc, argv, defs, (int)(sizeof defs / sizeof defs[0]), help);
    if (pr) return pr == 1 ? 0 : 2;
    if (strcmp(method, "exact") && strcmp(method, "modal") && strcmp(method, "both")) {
        fprintf(stderr, "rotyre tf: --method exact|modal|both\n");
        return 2;
    }
    if (!(nfd >= 1 && nfd <= 1e6) || nfd != floor(nfd)) {
        fprintf(stderr, "rotyre tf: --nf N, 1 to 1000000\n");
        return 2;
    }
    if (cli_jobs_ok("tf", jobsd)) return 2;
    const int nf = (int)nfd;
    char ins_buf[512], outs_buf[256];
    snprintf(ins_buf, sizeof ins_buf, "%s", ins);
    snprintf(outs_buf, sizeof outs_buf, "%s", outs);
    if (!(fmin >= 0) || !(ftop >= fmin) || (nf > 1 && !(ftop > fmin))) {
        fprintf(stderr, "rotyre tf: need 0 <= fmin < fmax (fmin %g, fmax %g)\n", fmin, ftop);
        return 2;
    }
    if (cli_load_ok("tf", "--load", load)) return 2;
    rotyre_linear *m = rotyre_linear_new();
    if (!m) return 1;
    int st;
    if (model) {
        if (cli_outdir_prepare("tf", out)) {
            rotyre_linear_free(m);
            return 1;
        }
        st = rotyre_linear_load(m, model);
    } else {
        rotyre_tyre *t = cli_open_tyre("tf", tyre_file, out);
        if (!t) {
            rotyre_linear_free(m);
            return 1;
        }
        rotyre_linearise_opts lo = {.load = isnan(load) ? cli_nominal_load(t) : load, .speed = speed, .patch_nx = 9,
                                    .patch_ny = 5};
        st = rotyre_linearise(m, t, &lo);
        rotyre_tyre_free(t);
    }
    if (st) {
        cli_result r;
        cli_result_init(&r);
        cli_result_status(&r, st, rotyre_last_error(m));
        cli_result_report(&r, "tf");
        cli_summary_short("tf", out, &r, model ? "model" : "tyre", model ? model : tyre_file);
        rotyre_linear_free(m);
        return 1;
    }
    rotyre_linear_info in;
    rotyre_linear_get_info(m, &in);
    char *in_names[MAX_SEL], *out_names[MAX_SEL];
    const int ni = split(ins_buf, in_names, MAX_SEL), no = split(outs_buf, out_names, MAX_SEL);
    int iin[MAX_SEL], iout[MAX_SEL];
    for (int k = 0; k < ni; ++k)
        if ((iin[k] = rotyre_linear_input_index(m, in_names[k])) < 0) {
            fprintf(stderr, "rotyre tf: no input '%s' in the model (inputs: rim_x .. rim_rz, ground_x .. ground_rz, "
                            "patch_I_J)\n", in_names[k]);
            rotyre_linear_free(m);
            return 2;
        }
    for (int k = 0; k < no; ++k)
        if ((iout[k] = rotyre_linear_output_index(m, out_names[k])) < 0) {
            fprintf(stderr, "rotyre tf: no output '%s' (outputs: Fx Fy Fz Mx My Mz)\n", out_names[k]);
            rotyre_linear_free(m);
            return 2;
        }
    double *f = malloc((size_t)nf * sizeof *f);
    const size_t blk = (size_t)in.ny * in.nu;
    const int both = !strcmp(method, "both"), modal = !strcmp(method, "modal");
    double *Gr = malloc((size_t)nf * blk * sizeof *Gr), *Gi = malloc((size_t)nf * blk * sizeof *Gi);
    double *Mr = both ? malloc((size_t)nf * blk * sizeof *Mr) : NULL, *Mi = both ? malloc((size_t)nf * blk * sizeof *Mi) : NULL;
    if (!f || !Gr || !Gi || (both && (!Mr || !Mi))) {
        fprintf(stderr, "rotyre tf: out of memory\n");
        free(f), free(Gr), free(Gi), free(Mr), free(Mi);
        rotyre_linear_free(m);
        return 1;
    }
    for (int k = 0; k < nf; ++k) f[k] = nf > 1 ? fmin + (ftop - fmin) * k / (nf - 1) : fmin;
    rotyre_tf_opts to = {modal ? ROTYRE_TF_MODAL : ROTYRE_TF_EXACT, 0, 0, (int)jobsd};
    rotyre_tf_stats s1, s2;
    memset(&s1, 0, sizeof s1);
    memset(&s2, 0, sizeof s2);
    st = rotyre_linear_tf(m, &to, nf, f, Gr, Gi, &s1);
    if (!st && both) {
        to.method = ROTYRE_TF_MODAL;
        st = rotyre_linear_tf(m, &to, nf, f, Mr, Mi, &s2);
    }
    double maxdiff = 0;
    if (!st && both)
        for (int a = 0; a < ni; ++a)
            for (int b = 0; b < no; ++b) {
                double gmax = 0, dmax = 0;
                for (int k = 0; k < nf; ++k) {
                    const size_t q = (size_t)k * blk + (size_t)iin[a] * in.ny + iout[b];
                    gmax = fmax(gmax, hypot(Gr[q], Gi[q]));
                    dmax = fmax(dmax, hypot(Gr[q] - Mr[q], Gi[q] - Mi[q]));
                }
                if (gmax > 0) maxdiff = fmax(maxdiff, dmax / gmax);
            }
    cli_result res;
    cli_result_init(&res);
    cli_result_status(&res, st, rotyre_last_error(m));
    cli_file csv;
    if (!st && !cli_result_open(&res, &csv, "tf", out, "tf.csv")) {
        cli_file_printf(&csv, "f_Hz");
        for (int a = 0; a < ni; ++a)
            for (int b = 0; b < no; ++b) {
                const int rot = iin[a] % 6 >= 3 && iin[a] < 12, mom = iout[b] >= 3;
                const char *unit = rot ? (mom ? "N m/rad" : "N/rad") : (mom ? "N m/m" : "N/m");
                cli_file_printf(&csv, ",|%s/%s| [%s],phase %s/%s [deg]", out_names[b], in_names[a], unit, out_names[b], in_names[a]);
                if (both) cli_file_printf(&csv, ",modal |%s/%s| [%s],modal phase %s/%s [deg]", out_names[b], in_names[a], unit,
                                  out_names[b], in_names[a]);
            }
        cli_file_printf(&csv, "\n");
        for (int k = 0; k < nf; ++k) {
            cli_file_printf(&csv, "%.6g", f[k]);
            for (int a = 0; a < ni; ++a)
                for (int b = 0; b < no; ++b) {
                    const size_t q = (size_t)k * blk + (size_t)iin[a] * in.ny + iout[b];
                    cli_file_printf(&csv, ",%.9g,%.6g", hypot(Gr[q], Gi[q]), atan2(Gi[q], Gr[q]) * 180 / M_PI);
                    if (both) cli_file_printf(&csv, ",%.9g,%.6g", hypot(Mr[q], Mi[q]), atan2(Mi[q], Mr[q]) * 180 / M_PI);
                }
            cli_file_printf(&csv, "\n");
        }
        cli_result_close(&res, &csv);
        /* Bode plot: magnitudes (log) and phases of the pairs */
        char script[4096];
        int w = snprintf(script, sizeof script,
                         "set terminal pngcairo size 1000,800\nset output 'bode.png'\nset datafile separator ','\n"
                         "set multiplot layout 2,1\nset logscale y\nset ylabel '|G|'\nset grid\nplot ");
        int col = 2;
        for (int a = 0; a < ni && w < (int)sizeof script - 200; ++a)
            for (int b = 0; b < no && w < (int)sizeof script - 200; ++b) {
                w += snprintf(script + w, sizeof script - w, "%s'tf.csv' every ::1 using 1:%d with lines title '%s/%s'",
                              (a || b) ? ", " : "", col, out_names[b], in_names[a]);
                col += both ? 4 : 2;
            }
        w += snprintf(script + w, sizeof script - w, "\nunset logscale y\nset ylabel 'phase [deg]'\nset xlabel 'f [Hz]'\nplot ");
        col = 3;
        for (int a = 0; a < ni && w < (int)sizeof script - 200; ++a)
            for (int b = 0; b < no && w < (int)sizeof script - 200; ++b) {
                w += snprintf(script + w, sizeof script - w, "%s'tf.csv' every ::1 using 1:%d with lines notitle",
                              (a || b) ? ", " : "", col);
                col += both ? 4 : 2;
            }
        snprintf(script + w, sizeof script - w, "\nunset multiplot\n");
        cli_gnuplot(&res, "tf", out, "bode.gp", script);
    }
    cli_result_report(&res, "tf");
    cli_file js;
    int summary_failed = cli_summary_open(&js, "tf", out, &res);
    if (!summary_failed) {
        cli_json_str(&js, "method", method, 0);
        cli_json_num(&js, "speed_mps", in.speed, 0);
        cli_json_num(&js, "load_N", in.load, 0);
        cli_json_num(&js, "states", in.nx, 0);
        cli_json_num(&js, "frequencies", nf, 0);
        cli_json_num(&js, "wall_s", s1.wall_s, 0);
        if (s1.modes) cli_json_num(&js, "modes", s1.modes, 0);
        if (both) {
            cli_json_num(&js, "modes", s2.modes, 0);
            cli_json_num(&js, "wall_modal_s", s2.wall_s, 0);
            cli_json_num(&js, "wall_modal_eval_s", s2.wall_eval_s, 0);
        }
        cli_json_num(&js, "max_relative_difference_modal", both ? maxdiff : 0, 1);
        summary_failed = cli_summary_close(&js, out);
    }
    st = cli_result_failed(&res) || summary_failed;
    if (!st) {
        printf("transfer functions at %d frequencies, %g-%g Hz (%d states): %s %.2f s", nf, fmin, ftop, in.nx,
               modal ? "modal" : "exact", s1.wall_s);
        if (both)
            printf(", modal %.2f s (%d modes; evaluation %.3f s); largest modal-exact difference %.2e of the peak", s2.wall_s,
                   s2.modes, s2.wall_eval_s, maxdiff);
        printf("\nresults in %s/ (tf.csv, summary.json, bode.png)\n", out);
    }
    free(f), free(Gr), free(Gi), free(Mr), free(Mi);
    rotyre_linear_free(m);
    return st ? 1 : 0;
}
