#include "rig_output.h"

#include "spectrum_peak.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_util.h"
#include "interrupt.h"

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
    return cli_open_tyre_as(job, file, out, "tyre");
}

rotyre_tyre *cli_open_tyre_as(const char *job, const char *file, const char *out, const char *key)
{
    if (out && cli_outdir_prepare(job, out)) return NULL;
    rotyre_tyre *t = rotyre_tyre_new();
    const int st = t ? rotyre_tyre_load(t, file) : ROTYRE_E_NOMEM;
    if (st >= 0) {
        if (st == ROTYRE_WARNING) fprintf(stderr, "%s", rotyre_warnings(t));
        return t;
    }
    cli_result r;
    cli_result_init(&r);
    cli_result_status(&r, st, t ? rotyre_last_error(t) : "out of memory");
    fprintf(stderr, "rotyre %s: %s\n", job, r.message);
    if (out) cli_summary_short(job, out, &r, key, file); /* the summary says why there is nothing */
    rotyre_tyre_free(t);
    return NULL;
}

double cli_nominal_load(const rotyre_tyre *t)
{
    static const char key[] = "\"nominal_load_N\": ";
    char js[1 << 16];
    rotyre_tyre_describe_json(t, js, sizeof js);
    const char *k = strstr(js, key);
    return k ? atof(k + strlen(key)) : 4000.0;
}

int cli_series_open(cli_series *s, const char *job, const char *dir, double t_end)
{
    memset(s, 0, sizeof *s);
    if (cli_file_open(&s->csv, job, dir, "timeseries.csv")) return -1;
    s->t_end = t_end;
    s->wall0 = rt_wall_seconds();
    s->tty = cli_is_tty();
    s->Fz_min = s->Fx_min = INFINITY, s->Fz_max = s->Fx_max = -INFINITY;
    cli_file_puts(&s->csv, "t_s,Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm,spin_rad_per_s,x_m,ground_z_m,contact_elements\n");
    return 0;
}

/* the kept Fz and spin (spectra); out of memory ends the keeping, not the run */
static void keep_sample(cli_series *s, const rotyre_sample *p)
{
    if (s->n > s->cap) {
        const long cap = s->cap ? 2 * s->cap : 4096;
        double *a = realloc(s->fz, (size_t)cap * sizeof *a), *b = a ? realloc(s->spin, (size_t)cap * sizeof *b) : NULL;
        if (a) s->fz = a;
        if (b) s->spin = b;
        if (a && b) s->cap = cap;
        else s->keep = 0;
    }
    if (s->keep) {
        s->fz[s->n - 1] = p->F[2], s->spin[s->n - 1] = p->spin;
        if (s->n == 2) s->rate = 1.0 / (p->t - s->t_first);
    }
}

int cli_series_sample(void *user, const rotyre_sample *p)
{
    cli_series *s = user;
    if (cli_interrupted()) return 1; /* stop before the line: the CSV holds s->n samples */
    cli_file_printf(&s->csv, "%.7g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d\n", p->t, p->F[0], p->F[1], p->F[2],
                    p->M[0], p->M[1], p->M[2], p->spin, p->centre[0], p->ground_z, p->contact_elements);
    if (cli_file_flush(&s->csv)) return 1; /* a full disk: no use computing on */
    s->n++;
    s->t_last = p->t;
    s->Fz_min = fmin(s->Fz_min, p->F[2]), s->Fz_max = fmax(s->Fz_max, p->F[2]);
    s->Fx_min = fmin(s->Fx_min, p->F[0]), s->Fx_max = fmax(s->Fx_max, p->F[0]);
    if (s->keep) keep_sample(s, p);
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

void cli_series_finish(cli_series *s, cli_result *r)
{
    if (s->tty) fprintf(stderr, "\n");
    cli_result_close(r, &s->csv);
    char at[128];
    snprintf(at, sizeof at, "after %ld samples (t = %.6g s)", s->n, s->n ? s->t_last : 0.0);
    cli_result_interrupted(r, at);
}

void cli_series_free(cli_series *s)
{
    free(s->fz), free(s->spin);
    s->fz = s->spin = NULL;
}

int cli_write_plank(cli_result *r, const char *job, const char *path, double height, double start, double length,
                    double bevel)
{
    cli_file f;
    if (cli_result_open(r, &f, job, NULL, path)) return -1;
    cli_file_printf(&f, "[MDI_HEADER]\nFILE_TYPE = 'rdf'\nFILE_VERSION = 5.0\nFILE_FORMAT = 'ASCII'\n[UNITS]\n"
                        "LENGTH = 'meter'\nFORCE = 'newton'\nANGLE = 'degree'\nMASS = 'kg'\nTIME = 'second'\n"
                        "[MODEL]\nMETHOD = '2D'\nROAD_TYPE = 'PLANK'\n[PARAMETERS]\nHEIGHT = %.9g\nSTART = %.9g\n"
                        "LENGTH = %.9g\nBEVEL_EDGE_LENGTH = %.9g\nDIRECTION = 0.0\n",
                    height, start, length, bevel);
    return cli_result_close(r, &f);
}

/* s as one sh word: in single quotes, a quote as '\'' (an --out with a quote must not run
   a command); -1 if it does not fit */
static int shell_quote(const char *s, char *out, size_t cap)
{
    size_t k = 0;
    if (cap < 3) return -1;
    out[k++] = '\'';
    for (; *s; ++s) {
        if (k + 6 >= cap) return -1;
        if (*s == '\'') memcpy(out + k, "'\\''", 4), k += 4;
        else out[k++] = *s;
    }
    out[k++] = '\'', out[k] = '\0';
    return 0;
}

int cli_gnuplot(cli_result *r, const char *job, const char *dir, const char *script_name, const char *script)
{
    if (r->status == ROTYRE_E_IO) return -1; /* a file it would plot may be cut (or /dev/full) */
    cli_file f;
    if (cli_result_open(r, &f, job, dir, script_name)) return -1;
    cli_file_puts(&f, script);
    if (cli_result_close(r, &f)) return -1;
    if (!cli_have_gnuplot()) return 0;
    char cmd[9000] = "cd ";
    if (shell_quote(dir, cmd + 3, sizeof cmd - 3)) return 0; /* a path too long to plot in */
    const size_t n = strlen(cmd);
    snprintf(cmd + n, sizeof cmd - n, " && gnuplot '%s' 2>/dev/null", script_name); /* names are ours */
    (void)!system(cmd); /* no PNG is no error: the data files are the results */
    return 0;
}
