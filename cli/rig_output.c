#include "rig_output.h"

#include "spectrum_peak.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_util.h"

#ifndef ROTYRE_DEFAULT_TYRE
#define ROTYRE_DEFAULT_TYRE "data/tyres/205_55R16.tir"
#endif

const char *cli_default_tyre(void)
{
    /* a tree-relative path wins when run from the repository; else the build-time path */
    if (access("data/tyres/205_55R16.tir", R_OK) == 0) return "data/tyres/205_55R16.tir";
    return ROTYRE_DEFAULT_TYRE;
}

rotyre_tyre *cli_open_tyre(const char *job, const char *file, const char *out)
{
    rotyre_tyre *t = rotyre_tyre_new();
    if (!t) return NULL;
    const int st = rotyre_tyre_load(t, file);
    if (st < 0) {
        fprintf(stderr, "rotyre %s: %s\n", job, rotyre_last_error(t));
        rotyre_tyre_free(t);
        return NULL;
    }
    if (st == ROTYRE_WARNING) fprintf(stderr, "%s", rotyre_warnings(t));
    if (out && cli_mkdir_p(out)) {
        fprintf(stderr, "rotyre %s: cannot create %s\n", job, out);
        rotyre_tyre_free(t);
        return NULL;
    }
    return t;
}

double cli_nominal_load(const rotyre_tyre *t)
{
    static const char key[] = "\"nominal_load_N\": ";
    char js[1 << 16];
    rotyre_tyre_describe_json(t, js, sizeof js);
    const char *k = strstr(js, key);
    return k ? atof(k + strlen(key)) : 4000.0;
}

FILE *cli_open_out(const char *dir, const char *name)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) fprintf(stderr, "rotyre: cannot write %s\n", path);
    return f;
}

int cli_series_open(cli_series *s, const char *dir, double t_end)
{
    memset(s, 0, sizeof *s);
    s->csv = cli_open_out(dir, "timeseries.csv");
    if (!s->csv) return -1;
    s->t_end = t_end;
    s->wall0 = rt_wall_seconds();
    s->tty = cli_is_tty();
    s->Fz_min = s->Fx_min = INFINITY, s->Fz_max = s->Fx_max = -INFINITY;
    fprintf(s->csv, "t_s,Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm,spin_rad_per_s,x_m,ground_z_m,contact_elements\n");
    return 0;
}

int cli_series_sample(void *user, const rotyre_sample *p)
{
    cli_series *s = user;
    fprintf(s->csv, "%.7g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d\n", p->t, p->F[0], p->F[1], p->F[2], p->M[0],
            p->M[1], p->M[2], p->spin, p->centre[0], p->ground_z, p->contact_elements);
    fflush(s->csv);
    s->n++;
    s->Fz_min = fmin(s->Fz_min, p->F[2]), s->Fz_max = fmax(s->Fz_max, p->F[2]);
    s->Fx_min = fmin(s->Fx_min, p->F[0]), s->Fx_max = fmax(s->Fx_max, p->F[0]);
    if (s->keep) {
        if (s->n > s->cap) {
            const long cap = s->cap ? 2 * s->cap : 4096;
            double *a = realloc(s->fz, (size_t)cap * sizeof *a), *b = a ? realloc(s->spin, (size_t)cap * sizeof *b) : NULL;
            if (a) s->fz = a;
            if (b) s->spin = b;
            if (a && b) s->cap = cap;
            else s->keep = 0; /* out of memory: no spectra, the run goes on */
        }
        if (s->keep) {
            s->fz[s->n - 1] = p->F[2], s->spin[s->n - 1] = p->spin;
            if (s->n == 2) s->rate = 1.0 / (p->t - s->t_first);
        }
    }
    if (s->n == 1) s->t_first = p->t;
    if (p->t >= s->t_avg) {
        for (int k = 0; k < 3; ++k) s->sum_F[k] += p->F[k], s->sum_M[k] += p->M[k];
        s->sum_spin += p->spin;
        s->n_avg++;
    }
    if (s->tty && (s->n % 50 == 0)) {
        const double w = rt_wall_seconds() - s->wall0;
        const double rem = p->t > 0 ? w * (s->t_end - p->t) / p->t : 0;
        fprintf(stderr, "\r  t = %.4f / %.4f s   wall %.1f s   remaining ~%.0f s   ", p->t, s->t_end, w, rem);
    }
    return 0;
}

double cli_series_peak(const cli_series *s, int which, double f0, double f1)
{
    if (!s->keep || s->n < 64 || !(s->rate > 0) || f1 > 0.5 * s->rate) return NAN;
    const long k0 = (long)(5e-3 * s->rate);
    double f = NAN;
    rt_err e;
    if (rt_spectrum_peak((which ? s->spin : s->fz) + k0, (size_t)(s->n - k0), s->rate, f0, f1, 0.02, &f, NULL, &e))
        return NAN;
    return f;
}

void cli_series_close(cli_series *s)
{
    free(s->fz), free(s->spin);
    s->fz = s->spin = NULL;
    if (s->tty) fprintf(stderr, "\n");
    if (s->csv) fclose(s->csv);
    s->csv = NULL;
}

int cli_gnuplot(const char *dir, const char *script_name, const char *script)
{
    FILE *f = cli_open_out(dir, script_name);
    if (!f) return -1;
    fputs(script, f);
    fclose(f);
    if (!cli_have_gnuplot()) return -1;
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "cd '%s' && gnuplot '%s' 2>/dev/null", dir, script_name);
    return system(cmd) == 0 ? 0 : -1;
}

void cli_json_num(FILE *f, const char *key, double v, int last)
{
    if (isfinite(v)) fprintf(f, "  \"%s\": %.10g%s\n", key, v, last ? "" : ",");
    else fprintf(f, "  \"%s\": null%s\n", key, last ? "" : ",");
}

void cli_json_str(FILE *f, const char *key, const char *v, int last)
{
    fprintf(f, "  \"%s\": \"", key);
    for (const char *p = v; *p; ++p) {
        if (*p == '"' || *p == '\\') fputc('\\', f);
        if ((unsigned char)*p >= 0x20) fputc(*p, f);
    }
    fprintf(f, "\"%s\n", last ? "" : ",");
}

void cli_json_stats(FILE *f, const rotyre_run_stats *st, int last)
{
    fprintf(f,
            "  \"solver\": {\"states\": %d, \"steps\": %ld, \"residual_evals\": %ld, \"jacobian_evals\": %ld, "
            "\"newton_iters\": %ld, \"newton_fails\": %ld, \"error_test_fails\": %ld, \"krylov_iters\": %ld, "
            "\"krylov_fails\": %ld, \"local_error_share\": {\"positions\": %.3g, \"velocities\": %.3g, "
            "\"inner_friction\": %.3g, \"bristles\": %.3g, \"rim\": %.3g}, \"wall_split_s\": {\"preload\": %.4g, "
            "\"residuals\": %.4g, \"setups\": %.4g, \"solves\": %.4g}, \"simulated_s\": %.6g, "
            "\"wall_s\": %.4g, \"wall_per_simulated_s\": %.4g}%s\n",
            st->states, st->steps, st->residual_evals, st->jacobian_evals, st->newton_iters, st->newton_fails,
            st->error_test_fails, st->krylov_iters, st->krylov_fails, st->local_error_share[0],
            st->local_error_share[1], st->local_error_share[2], st->local_error_share[3], st->local_error_share[4],
            st->preload_wall_s, st->wall_residual_s, st->wall_setup_s, st->wall_solve_s, st->simulated_s, st->wall_s,
            st->simulated_s > 0 ? st->wall_s / st->simulated_s : 0.0, last ? "" : ",");
}

FILE *cli_summary_open(const char *dir, const char *job, int status, const char *message)
{
    FILE *js = cli_open_out(dir, "summary.json");
    if (!js) return NULL;
    fprintf(js, "{\n");
    cli_json_str(js, "job", job, 0);
    cli_json_str(js, "status", rotyre_status_name(status), 0);
    if (status) cli_json_str(js, "message", message, 0);
    return js;
}
