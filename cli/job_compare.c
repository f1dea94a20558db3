/*
 * rotyre compare poster: the nonlinear tyre on a pink-noise poster against its linear model
 * (docs/theory.md §18): per speed, the linear model at the steady state (rotyre_linearise), the
 * nonlinear transient at the same axle height with the ground moving, the H1 estimate and
 * coherence of ground_z -> Fz, Fx (Welch, Hamming), the linear G at the same frequencies, the
 * linear model's own H1 from a linear simulation on the same signal (what the estimator alone
 * does to G), and the resonances of each matched.
 */
#include <complex.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_util.h"
#include "interrupt.h"
#include "jobs.h"
#include "workers.h"
#include "poster_signal.h"
#include "resonance_peaks.h"
#include "rig_output.h"
#include "rotyre/rotyre.h"
#include "welch.h"

#define MAX_SPEEDS 16
#define MAX_PEAKS 16
#define NOUT 2 /* Fz, Fx */

static const char *const OUT_NAME[NOUT] = {"Fz", "Fx"};

typedef struct poster_args {
    const char *tyre, *out, *speeds;
    const char *linear_tyre; /* the linear model's tyre (--linear-tyre; NULL: --tyre) */
    double load, duration, rate, peak, f0, f1, seed, settle, block, overlap, fmax, prominence;
    double grid_phases; /* rolling linear models: a bank of this many grid phases (0: the file's) */
    double jobs;        /* worker processes over the speeds */
    unsigned seed_n;    /* --seed, checked */
    const char *model, *fast_cache; /* the nonlinear reference (--model shell|fast) and the fast tyre's cache */
    const char *fast_dir;           /* NULL: the shell */
} poster_args;

static void help_poster(FILE *f)
{
    fprintf(f,
            "usage: rotyre compare poster [--tyre FILE.tir] [--load N] [--speeds V1,V2,..] [--duration S]\n"
            "                             [--rate HZ] [--peak M] [--f0 HZ] [--f1 HZ] [--seed N] [--settle S]\n"
            "                             [--block N] [--overlap N] [--fmax HZ] [--prominence DB]\n"
            "                             [--grid-phases K] [--linear-tyre FILE.tir] [--jobs N] [--out DIR]\n\n"
            "The nonlinear tyre on a poster rig (fixed axle, free rim, the ground moving by pink noise of\n"
            "peak --peak, default 0.001 m, band --f0..--f1, default 2-500 Hz) against the linear model at\n"
            "the same operating point, for each speed (default 0,20 m/s): H1 = Pxy/Pxx and coherence of\n"
            "ground_z -> Fz, Fx (Welch, Hamming window of --block samples, --overlap, defaults 4096, 2048\n"
            "at --rate 10000 Hz), the linear G (modal: the modes to 1.4 x --fmax, at least 350 Hz, and the\n"
            "dynamic residual) at the same frequencies, and the linear model's own H1 (the implicit linear\n"
            "simulation on the same signal). Every resonance of G below --fmax (250 Hz) with at least\n"
            "--prominence dB (1) is matched with the nearest peak of the nonlinear H1 (one to one, within\n"
            "10 %%). Writes DIR (default out/compare-poster):\n"
            "  summary.json   peaks: [{output, speed_mps, f_linear_hz, f_nonlinear_hz, level_diff_db,\n"
            "                 coherence, f_linear_h1_hz, level_diff_h1_db}], per speed the run figures\n"
            "  v<speed>/      timeseries.csv (nonlinear), h1.csv (f, then per output |H1|, phase, coherence,\n"
            "                 |G|, phase, |H1 linear|, phase), poster.png (overlay, like the paper's Figs 5-8)\n"
            "An output whose |G| stays below 1e-3 of Fz's is listed under skipped (standing, Fx is zero\n"
            "by symmetry). --grid-phases K: the rolling linear models as the mean over K grid phases\n"
            "(rotyre linearise --grid-phases, docs/theory.md §18.3; default the property file's).\n"
            "--linear-tyre FILE: the linear model from this tyre (e.g. the shipped mesh) while the nonlinear\n"
            "run stays on --tyre (e.g. its coarse mesh), each at its own steady state's axle height: not the\n"
            "same tyre, so the peaks differ by what the meshes differ by.\n"
            "--model shell|fast: the nonlinear reference, the shell (default) or the fast tyre (the shell\n"
            "reduced about each speed's operating point, docs/theory.md §19; cached in --fast-cache DIR,\n"
            "default the output folder).\n"
            "Simulated time per speed: --settle (0.3 s)\n"
            "+ --duration (2 s); the nonlinear run dominates the cost. --jobs N: the speeds on N worker\n"
            "processes (default the available cores, at most one per speed); the same files for any N.\n");
}

/* nonlinear samples: the CSV sink, and the ground motion and forces kept for the spectra */
typedef struct poster_record {
    cli_series ser;
    double *z, *fz, *fx;
    long n, cap;
} poster_record;

static int record_sample(void *user, const rotyre_sample *s)
{
    poster_record *r = user;
    if (cli_series_sample(&r->ser, s)) return 1; /* the CSV and the record hold the same samples */
    if (r->n >= r->cap) {
        const long cap = r->cap ? 2 * r->cap : 4096;
        double *z = realloc(r->z, cap * sizeof *z), *fz = z ? realloc(r->fz, cap * sizeof *fz) : NULL;
        double *fx = fz ? realloc(r->fx, cap * sizeof *fx) : NULL;
        if (z) r->z = z;
        if (fz) r->fz = fz;
        if (!fx) return 1; /* out of memory: stop the run, keep what there is */
        r->fx = fx, r->cap = cap;
    }
    r->z[r->n] = s->ground_z, r->fz[r->n] = s->F[2], r->fx[r->n] = s->F[0];
    ++r->n;
    return 0;
}

/* a cli_result's failure as (status, msg), the form the comparisons carry; 0 if none */
static int take_failure(const cli_result *r, char *msg, size_t msg_size)
{
    if (!cli_result_failed(r)) return 0;
    snprintf(msg, msg_size, "%s", r->message);
    return r->status;
}


/* --model shell|fast: the nonlinear reference; fast: its cache directory (--fast-cache, else the
 * job's output folder), shell: NULL. *bad on an unknown model (the message printed) */
static const char *fast_dir_of(const char *job, const char *model, const char *fast_cache, const char *out, int *bad)
{
    *bad = 0;
    if (!model || !strcmp(model, "shell")) return NULL;
    if (!strcmp(model, "fast")) return fast_cache ? fast_cache : out;
    fprintf(stderr, "rotyre %s: --model: '%s' is not shell or fast\n", job, model);
    *bad = 1;
    return NULL;
}

/* the nonlinear transient at the linear model's operating point: free rim, axle at the steady
   state's height, from x = 0 after `settle`; samples into rec (and DIR/timeseries.csv).
   0, or a failure (negative, CLI_INTERRUPTED) with its message */
static int nonlinear_run(rotyre_tyre *t, rotyre_road *road, double speed, double load, double axle_height,
                         double duration, double rate, double settle, const char *dir, poster_record *rec, double *wall,
                         const char *fast_dir, char *msg, size_t msg_size)
{
    if (cli_mkdir_p(dir)) {
        snprintf(msg, msg_size, "cannot create %s: %s", dir, strerror(errno));
        return ROTYRE_E_IO;
    }
    if (cli_series_open(&rec->ser, "compare", dir, duration)) {
        cli_file_error(&rec->ser.csv, msg, msg_size);
        return ROTYRE_E_IO;
    }
    rotyre_roll_opts ro;
    memset(&ro, 0, sizeof ro);
    ro.speed = speed, ro.load = load, ro.axle_height = axle_height, ro.duration = duration, ro.rate = rate;
    ro.free_rim = 1, ro.settle = settle;
    rotyre_run_stats rs;
    const double t0 = rt_wall_seconds();
    int st;
    cli_result r;
    cli_result_init(&r);
    if (fast_dir) {
        /* the fast tyre at this load and speed (built once, cached in fast_dir; theory §19) */
        rotyre_fast *f = rotyre_fast_new();
        rotyre_fast_opts fo;
        rotyre_fast_opts_default(&fo);
        fo.load = load, fo.speed = speed, fo.cache_dir = fast_dir;
        st = f ? rotyre_fast_build(f, t, &fo) : ROTYRE_E_NOMEM;
        if (st == ROTYRE_WARNING) fprintf(stderr, "rotyre compare: the fast tyre: %s\n", rotyre_warnings(f));
        if (st >= 0) st = rotyre_fast_roll_run(f, road, &ro, record_sample, rec, &rs);
        if (st < 0) cli_result_fail(&r, st, "nonlinear run (fast tyre): %s", f ? rotyre_last_error(f) : "out of memory");
        rotyre_fast_free(f);
    } else {
        st = rotyre_roll_run(t, road, &ro, record_sample, rec, &rs);
        if (st < 0) cli_result_fail(&r, st, "nonlinear run: %s", rotyre_last_error(t));
    }
    *wall = rt_wall_seconds() - t0;
    cli_series_finish(&rec->ser, &r);
    cli_series_free(&rec->ser);
    return take_failure(&r, msg, msg_size);
}

/* the axle height of the nonlinear run: the linear model's steady state's when both are the same
   tyre, else (--linear-tyre) the nonlinear tyre's own steady free rolling at (load, speed), so
   that each tyre starts from its own operating point. 0, or a failure with its message */
static int nonlinear_axle_height(rotyre_tyre *t, const rotyre_tyre *lt, double load, double speed, double linear_height,
                                 double *height, char *msg, size_t msg_size)
{
    *height = linear_height;
    if (lt == t) return 0;
    rotyre_steady_opts so = {.load = load, .speed = speed};
    rotyre_steady_result sr;
    const int st = rotyre_steady_run(t, &so, &sr);
    if (st < 0) {
        snprintf(msg, msg_size, "the nonlinear tyre's steady state: %s", rotyre_last_error(t));
        return st;
    }
    *height = sr.axle_height;
    return 0;
}

/* --linear-tyre: that tyre when it is another file than --tyre (*lt = t otherwise); 0, or 1 with
   the failure in the job's summary */
static int open_linear_tyre(const char *job, const char *tyre, const char *linear_tyre, const char *out,
                            rotyre_tyre *t, rotyre_tyre **lt)
{
    *lt = t;
    if (!linear_tyre || !strcmp(linear_tyre, tyre)) return 0;
    *lt = cli_open_tyre_as(job, linear_tyre, out, "linear_tyre");
    return *lt ? 0 : 1;
}

static double deg(double complex z) { return carg(z) * 180.0 / M_PI; }

static double interp(const double *f, const double *y, size_t n, double x)
{
    if (x <= f[0]) return y[0];
    for (size_t k = 1; k < n; ++k)
        if (f[k] >= x) return y[k - 1] + (y[k] - y[k - 1]) * (x - f[k - 1]) / (f[k] - f[k - 1]);
    return y[n - 1];
}

/*
 * Match the resonances of G (lin, nl_ peaks) one to one with the peaks of an H1 estimate:
 * pairs within 10 % (at least 1.5 bins of df) in order of increasing distance, each peak used
 * once; match[i] = index into est, or -1.
 */
static void match_peaks(const rt_peak *lin, int nl, const rt_peak *est, int ne, double df, int *match)
{
    int used[MAX_PEAKS] = {0};
    for (int i = 0; i < nl; ++i) match[i] = -1;
    for (;;) {
        int bi = -1, bj = -1;
        double bd = INFINITY;
        for (int i = 0; i < nl; ++i) {
            if (match[i] >= 0) continue;
            for (int j = 0; j < ne; ++j) {
                const double d = fabs(est[j].f - lin[i].f);
                if (!used[j] && d <= fmax(0.10 * lin[i].f, 1.5 * df) && d < bd) bd = d, bi = i, bj = j;
            }
        }
        if (bi < 0) return;
        match[bi] = bj, used[bj] = 1;
    }
}

typedef struct speed_result {
    double speed, axle_height, axle_height_nl, omega0, wall_linear_s, wall_nonlinear_s, wall_h1_s, wall_linsim_s;
    int status, segments, grid_phases;
    char message[4600];
} speed_result;

static void json_peak(cli_file *js, int *first, const char *out, double v, double flin, double glin, const rt_peak *nl,
                      double coh, const rt_peak *lh1)
{
    cli_file_printf(js, "%s\n    {\"output\": \"%s\", ", *first ? "" : ",", out);
    *first = 0;
    cli_json_num(js, "speed_mps", v, 0);
    cli_json_num(js, "f_linear_hz", flin, 0);
    cli_json_num(js, "G_linear_peak", glin, 0);
    cli_json_num(js, "f_nonlinear_hz", nl ? nl->f : NAN, 0);
    cli_json_num(js, "level_diff_db", nl ? 20.0 * log10(nl->mag / glin) : NAN, 0);
    cli_json_num(js, "coherence", nl ? coh : NAN, 0);
    cli_json_num(js, "f_linear_h1_hz", lh1 ? lh1->f : NAN, 0);
    cli_json_num(js, "level_diff_h1_db", nl && lh1 ? 20.0 * log10(nl->mag / lh1->mag) : NAN, 0);
    const int checked = nl && coh > 0.9;
    cli_file_printf(js, "\"checked\": %s, ", checked ? "true" : "false");
    cli_file_printf(js, "\"within_2pct_1p5db\": %s}",
            checked ? (fabs(nl->f / flin - 1.0) <= 0.02 && fabs(20.0 * log10(nl->mag / glin)) <= 1.5 ? "true" : "false")
                    : "null");
}

static int parse_speeds(const char *job, const char *list, double *speeds, int cap)
{
    char buf[512], *save = NULL;
    int ns = 0;
    snprintf(buf, sizeof buf, "%s", list);
    for (char *p = strtok_r(buf, ",", &save); p; p = strtok_r(NULL, ",", &save)) {
        if (ns == cap || cli_double(job, "--speeds", p, &speeds[ns]) || speeds[ns] < 0) {
            fprintf(stderr, "rotyre %s: --speeds: up to %d speeds >= 0, comma separated\n", job, cap);
            return -1;
        }
        ++ns;
    }
    return ns;
}

/* one speed: linear model, nonlinear run, spectra, peaks; appends peaks to js */
static int compare_speed(rotyre_tyre *t, rotyre_tyre *lt, const poster_args *a, double v, const char *dir, cli_file *js,
                         int *first, cli_file *skipped, int *nskip, speed_result *res)
{
    int st = 0;
    memset(res, 0, sizeof *res);
    res->speed = v;
    rotyre_linear *lin = rotyre_linear_new();
    rotyre_road *road = rotyre_road_new();
    poster_record rec;
    memset(&rec, 0, sizeof rec);
    double *z = NULL, *f = NULL, *coh = NULL, *mag = NULL, *fg = NULL, *Gre = NULL, *Gim = NULL, *ylin = NULL;
    double complex *h1 = NULL, *h1l = NULL;
    rt_welch_opts wo = {.nwin = (size_t)a->block, .noverlap = (size_t)a->overlap, .fs = a->rate,
                        .window = RT_WINDOW_HAMMING, .detrend_mean = 1};
    if (!lin || !road) {
        snprintf(res->message, sizeof res->message, "out of memory");
        st = ROTYRE_E_NOMEM;
        goto done;
    }
    /* 1. the linear model at the steady state (flat road, free rim, no patch) */
    double t0 = rt_wall_seconds();
    rotyre_linearise_opts lo = {.load = a->load, .speed = v, .grid_phases = (int)a->grid_phases};
    st = rotyre_linearise(lin, lt, &lo);
    if (st < 0) {
        snprintf(res->message, sizeof res->message, "linearise: %s", rotyre_last_error(lin));
        goto done;
    }
    rotyre_linear_info info;
    rotyre_linear_get_info(lin, &info);
    res->axle_height = info.axle_height, res->omega0 = info.omega0, res->grid_phases = info.grid_phases;
    res->wall_linear_s = rt_wall_seconds() - t0;
    const int iz = rotyre_linear_input_index(lin, "ground_z");
    const int io[NOUT] = {rotyre_linear_output_index(lin, "Fz"), rotyre_linear_output_index(lin, "Fx")};
    if (iz < 0 || io[0] < 0 || io[1] < 0) {
        snprintf(res->message, sizeof res->message, "the linear model has no ground_z input or Fz, Fx outputs");
        st = ROTYRE_E_STATE;
        goto done;
    }
    /* 2. the nonlinear poster at the steady state's axle height */
    signal_opts so = {SIG_PINK, a->peak, 0, a->f0, a->f1, 0, a->rate, a->duration, a->seed_n};
    int nz = 0;
    z = poster_signal(&so, &nz);
    if (!z) {
        snprintf(res->message, sizeof res->message, "cannot build the pink-noise signal");
        st = ROTYRE_E_ARG;
        goto done;
    }
    if ((st = rotyre_road_ground_signal(road, 0.0, 1.0 / a->rate, z, nz)) < 0) {
        snprintf(res->message, sizeof res->message, "%s", rotyre_last_error(road));
        goto done;
    }
    if ((st = nonlinear_axle_height(t, lt, a->load, v, info.axle_height, &res->axle_height_nl, res->message,
                                    sizeof res->message)) != 0 ||
        (st = nonlinear_run(t, road, v, a->load, res->axle_height_nl, a->duration, a->rate, a->settle, dir, &rec,
                            &res->wall_nonlinear_s, a->fast_dir, res->message, sizeof res->message)) != 0)
        goto done;
    /* the record's samples are the signal's, k / rate from t = 0 */
    const long n = rec.n < nz ? rec.n : nz;
    /* 3. H1 and coherence, nonlinear and linear (the linear model's response to the same z) */
    t0 = rt_wall_seconds();
    rt_err e = {{0}};
    const size_t nf = wo.nwin / 2 + 1;
    f = malloc(nf * sizeof *f), coh = malloc(NOUT * nf * sizeof *coh), mag = malloc(nf * sizeof *mag);
    h1 = malloc(NOUT * nf * sizeof *h1), h1l = malloc(NOUT * nf * sizeof *h1l);
    ylin = malloc((size_t)n * info.ny * sizeof *ylin);
    if (!f || !coh || !mag || !h1 || !h1l || !ylin) {
        snprintf(res->message, sizeof res->message, "out of memory");
        st = ROTYRE_E_NOMEM;
        goto done;
    }
    for (int q = 0; q < NOUT; ++q) {
        const double *y = q == 0 ? rec.fz : rec.fx;
        if ((st = rt_welch_tfestimate(rec.z, y, (size_t)n, &wo, f, h1 + q * nf, coh + q * nf, &e))) {
            snprintf(res->message, sizeof res->message, "%s", e.msg);
            goto done;
        }
    }
    res->segments = (int)((n - (long)wo.noverlap) / (long)(wo.nwin - wo.noverlap));
    res->wall_h1_s = rt_wall_seconds() - t0;
    t0 = rt_wall_seconds();
    rotyre_linsim_opts lso = {ROTYRE_TF_EXACT, 1.0 / a->rate, 0, 0}; /* implicit: one LU */
    if ((st = rotyre_linear_sim(lin, &lso, n, 1, &iz, z, ylin, NULL)) < 0) {
        snprintf(res->message, sizeof res->message, "linsim: %s", rotyre_last_error(lin));
        goto done;
    }
    res->wall_linsim_s = rt_wall_seconds() - t0;
    for (int q = 0; q < NOUT; ++q) {
        double *y = malloc((size_t)n * sizeof *y);
        if (!y) {
            st = ROTYRE_E_NOMEM;
            snprintf(res->message, sizeof res->message, "out of memory");
            goto done;
        }
        for (long k = 0; k < n; ++k) y[k] = ylin[(size_t)k * info.ny + io[q]];
        st = rt_welch_tfestimate(z, y, (size_t)n, &wo, NULL, h1l + q * nf, NULL, &e);
        free(y);
        if (st) {
            snprintf(res->message, sizeof res->message, "%s", e.msg);
            goto done;
        }
    }
    /* 4. G on the Welch bins (from bin 1: with a free rim s = 0 is a pole) and on a fine grid
          for the linear resonances; modal, one build */
    const double dfg = 0.05;
    const int nfine = (int)floor(a->fmax * 1.05 / dfg);
    int nbins = 1;
    while (nbins < (int)nf && f[nbins] <= a->f1) ++nbins;
    const int ng = nbins - 1 + nfine; /* G index: bin k at k - 1, fine point k at nbins - 1 + k */
    const size_t blk = (size_t)info.nu * info.ny;
    fg = malloc((size_t)ng * sizeof *fg);
    Gre = malloc((size_t)ng * blk * sizeof *Gre), Gim = malloc((size_t)ng * blk * sizeof *Gim);
    if (!fg || !Gre || !Gim) {
        st = ROTYRE_E_NOMEM;
        snprintf(res->message, sizeof res->message, "out of memory");
        goto done;
    }
    for (int k = 1; k < nbins; ++k) fg[k - 1] = f[k];
    for (int k = 0; k < nfine; ++k) fg[nbins - 1 + k] = (k + 1) * dfg;
    /* the modes to 1.4 x fmax (at least 350 Hz), where the peaks are compared; the bins above
       (to f1, 500 Hz) get the dynamic residual's continuation. Modes to 1.4 x f1 (700 Hz) took
       minutes and 5.6 GB on the shipped mesh (the damped tread families fill that strip) */
    rotyre_tf_opts to = {ROTYRE_TF_MODAL, fmax(350.0, 1.4 * a->fmax), 0, 0};
    if ((st = rotyre_linear_tf(lin, &to, ng, fg, Gre, Gim, NULL)) < 0) {
        snprintf(res->message, sizeof res->message, "tf: %s", rotyre_last_error(lin));
        goto done;
    }
    const int nu = info.nu, ny = info.ny;
#define G_AT(k, q) (Gre[(size_t)(k) * ny * nu + (size_t)iz * ny + io[q]] + I * Gim[(size_t)(k) * ny * nu + (size_t)iz * ny + io[q]])
    /* 5. h1.csv */
    cli_result files;
    cli_result_init(&files);
    cli_file cf;
    if (!cli_result_open(&files, &cf, "compare poster", dir, "h1.csv")) {
        cli_file_puts(&cf, "f_Hz");
        for (int q = 0; q < NOUT; ++q)
            cli_file_printf(&cf,
                            ",H1_%s_N_per_m,H1_%s_phase_deg,coherence_%s,G_%s_N_per_m,G_%s_phase_deg,H1lin_%s_N_per_m,"
                            "H1lin_%s_phase_deg",
                            OUT_NAME[q], OUT_NAME[q], OUT_NAME[q], OUT_NAME[q], OUT_NAME[q], OUT_NAME[q], OUT_NAME[q]);
        cli_file_puts(&cf, "\n");
        for (int k = 1; k < nbins; ++k) {
            cli_file_printf(&cf, "%.6g", f[k]);
            for (int q = 0; q < NOUT; ++q)
                cli_file_printf(&cf, ",%.6g,%.5g,%.5g,%.6g,%.5g,%.6g,%.5g", cabs(h1[q * nf + k]), deg(h1[q * nf + k]),
                                coh[q * nf + k], cabs(G_AT(k - 1, q)), deg(G_AT(k - 1, q)), cabs(h1l[q * nf + k]),
                                deg(h1l[q * nf + k]));
            cli_file_puts(&cf, "\n");
        }
        cli_result_close(&files, &cf);
    }
    if ((st = take_failure(&files, res->message, sizeof res->message)) != 0) goto done;
    /* 6. resonances of G (fine grid) matched with those of H1, nonlinear and linear */
    double gmax[NOUT] = {0, 0};
    double *gm = malloc((size_t)nfine * sizeof *gm), *ff = fg + nbins - 1;
    if (!gm) {
        st = ROTYRE_E_NOMEM;
        goto done;
    }
    for (int q = 0; q < NOUT; ++q)
        for (int k = 0; k < nfine; ++k) gmax[q] = fmax(gmax[q], cabs(G_AT(nbins - 1 + k, q)));
    for (int q = 0; q < NOUT; ++q) {
        /* standing, Fx of a vertical ground motion is zero by symmetry; the linear model's is
           below 1e-4 of its Fz (7e-5 coarse: finite-difference asymmetry, docs/theory.md §18.3) */
        if (gmax[q] < 1e-3 * gmax[0]) {
            cli_file_printf(skipped, "%s\n    {\"output\": \"%s\", \"speed_mps\": %g, \"G_max_over_Fz\": %.3g}",
                            *nskip ? "," : "", OUT_NAME[q], v, gmax[q] / gmax[0]);
            ++*nskip;
            continue;
        }
        for (int k = 0; k < nfine; ++k) gm[k] = cabs(G_AT(nbins - 1 + k, q));
        rt_peak pl[MAX_PEAKS], pn[MAX_PEAKS], ph[MAX_PEAKS];
        int npl = rt_resonance_peaks(ff, gm, (size_t)nfine, 1.0, a->fmax, a->prominence, pl, MAX_PEAKS);
        for (size_t k = 0; k < nf; ++k) mag[k] = cabs(h1[q * nf + k]);
        int npn = rt_resonance_peaks(f, mag, nf, 0.5, a->fmax * 1.2, 0.5 * a->prominence, pn, MAX_PEAKS);
        for (size_t k = 0; k < nf; ++k) mag[k] = cabs(h1l[q * nf + k]);
        int nph = rt_resonance_peaks(f, mag, nf, 0.5, a->fmax * 1.2, 0.5 * a->prominence, ph, MAX_PEAKS);
        npl = npl < MAX_PEAKS ? npl : MAX_PEAKS, npn = npn < MAX_PEAKS ? npn : MAX_PEAKS;
        nph = nph < MAX_PEAKS ? nph : MAX_PEAKS;
        int mn[MAX_PEAKS], mh[MAX_PEAKS];
        match_peaks(pl, npl, pn, npn, f[1], mn);
        match_peaks(pl, npl, ph, nph, f[1], mh);
        for (int i = 0; i < npl; ++i) {
            const double c = mn[i] >= 0 ? interp(f, coh + q * nf, nf, pn[mn[i]].f) : NAN;
            json_peak(js, first, OUT_NAME[q], v, pl[i].f, pl[i].mag, mn[i] >= 0 ? &pn[mn[i]] : NULL, c,
                      mh[i] >= 0 ? &ph[mh[i]] : NULL);
        }
    }
    free(gm);
#undef G_AT
    /* 7. the overlay plot */
    {
        char script[3000];
        snprintf(script, sizeof script,
                 "set terminal pngcairo size 1000,900\nset output 'poster.png'\nset datafile separator ','\n"
                 "set multiplot layout 3,1 title 'poster, %.4g m/s: nonlinear H1 vs linear G'\nset grid\n"
                 "set xrange [0:%g]\nset logscale y\nset ylabel '|Fz / z| [N/m]'\n"
                 "plot 'h1.csv' every ::1 using 1:2 with lines lw 2 title 'H1 nonlinear', "
                 "'' every ::1 using 1:5 with lines lw 2 title 'G linear', "
                 "'' every ::1 using 1:7 with lines dt 2 title 'H1 of the linear model'\n"
                 "set ylabel '|Fx / z| [N/m]'\n"
                 "plot 'h1.csv' every ::1 using 1:9 with lines lw 2 title 'H1 nonlinear', "
                 "'' every ::1 using 1:12 with lines lw 2 title 'G linear', "
                 "'' every ::1 using 1:14 with lines dt 2 title 'H1 of the linear model'\n"
                 "unset logscale y\nset yrange [0:1.05]\nset ylabel 'coherence'\nset xlabel 'f [Hz]'\n"
                 "plot 'h1.csv' every ::1 using 1:4 with lines lw 2 title 'Fz', '' every ::1 using 1:11 "
                 "with lines lw 2 title 'Fx'\nunset multiplot\n",
                 v, a->fmax * 1.2);
        cli_gnuplot(&files, "compare poster", dir, "poster.gp", script);
    }
    st = take_failure(&files, res->message, sizeof res->message);
done:
    res->status = st;
    free(rec.z), free(rec.fz), free(rec.fx), free(z), free(f), free(coh), free(mag), free(h1), free(h1l), free(ylin);
    free(fg), free(Gre), free(Gim);
    rotyre_road_free(road);
    rotyre_linear_free(lin);
    return st;
}

/* the summary: head, the peaks and the skipped outputs gathered per speed, the runs */
static int poster_summary(const poster_args *a, const cli_result *r, const char *peaks, const char *skipped,
                          const speed_result *res, int nrun, double wall)
{
    cli_file sf;
    if (cli_summary_open(&sf, "compare poster", a->out, r)) return -1;
    cli_json_str(&sf, "tyre", a->tyre, 0);
    cli_json_str(&sf, "linear_tyre", a->linear_tyre ? a->linear_tyre : a->tyre, 0);
    cli_json_str(&sf, "nonlinear_model", a->fast_dir ? "fast" : "shell", 0);
    cli_json_num(&sf, "load_N", a->load, 0);
    cli_json_num(&sf, "peak_m", a->peak, 0);
    cli_json_num(&sf, "duration_s", a->duration, 0);
    cli_json_num(&sf, "rate_hz", a->rate, 0);
    cli_json_num(&sf, "block", a->block, 0);
    cli_json_num(&sf, "overlap", a->overlap, 0);
    cli_json_str(&sf, "window", "hamming", 0);
    cli_file_printf(&sf, "  \"peaks\": [%s\n  ],\n  \"skipped\": [%s\n  ],\n  \"runs\": [", peaks ? peaks : "",
                    skipped ? skipped : "");
    for (int s = 0; s < nrun; ++s) {
        cli_file_printf(&sf, "%s\n    {", s ? "," : "");
        cli_json_num(&sf, "speed_mps", res[s].speed, 0);
        cli_json_str(&sf, "status", cli_status_name(res[s].status), 0);
        if (res[s].status) cli_json_str(&sf, "message", res[s].message, 0);
        cli_json_num(&sf, "axle_height_m", res[s].axle_height, 0);
        cli_json_num(&sf, "axle_height_nonlinear_m", res[s].axle_height_nl, 0);
        cli_json_num(&sf, "omega0_rad_per_s", res[s].omega0, 0);
        cli_json_num(&sf, "grid_phases", res[s].grid_phases, 0);
        cli_json_num(&sf, "segments", res[s].segments, 0);
        cli_json_num(&sf, "wall_linear_s", res[s].wall_linear_s, 0);
        cli_json_num(&sf, "wall_nonlinear_s", res[s].wall_nonlinear_s, 0);
        cli_json_num(&sf, "wall_h1_s", res[s].wall_h1_s, 0);
        cli_json_num(&sf, "wall_linsim_s", res[s].wall_linsim_s, 1);
        cli_file_puts(&sf, "}");
    }
    cli_file_puts(&sf, "\n  ],\n");
    cli_json_num(&sf, "wall_s", wall, 1);
    return cli_summary_close(&sf, a->out);
}

/* the job's outcome from the speeds run: interrupted, else failed if one failed */
static void speeds_outcome(cli_result *r, const int *status, const char *const *message, int nrun, int ns)
{
    for (int s = 0; s < nrun; ++s)
        if (status[s] == CLI_INTERRUPTED) cli_result_fail(r, CLI_INTERRUPTED, "%s", message[s]);
    for (int s = 0; s < nrun; ++s)
        if (status[s] < 0) cli_result_fail(r, ROTYRE_E_SOLVER, "a speed failed (see runs)");
    /* a signal between two speeds stops the loop with every run speed complete */
    if (nrun < ns && !cli_result_failed(r)) {
        char what[64];
        snprintf(what, sizeof what, "after %d of %d speeds", nrun, ns);
        cli_result_interrupted(r, what);
    }
}

/* ---- the speeds on worker processes (cli/workers.h) ---- */

/* what a poster speed adds to the summary: its result and its peaks' and skipped outputs' JSON */
typedef struct poster_speeds {
    rotyre_tyre *t, *lt; /* the nonlinear tyre, the linear model's */
    const poster_args *a;
    const double *speeds;
    int ns;
    speed_result *res;
    int *status, *first, *nskip;
    cli_file *pf, *kf;
} poster_speeds;

/* speed s as compare_poster runs it: its folder, compare_speed, the failure line */
static int poster_speed(poster_speeds *p, int s, cli_file *pf, int *first, cli_file *kf, int *nskip)
{
    char dir[4300];
    snprintf(dir, sizeof dir, "%s/v%g", p->a->out, p->speeds[s]);
    if (cli_is_tty()) fprintf(stderr, "compare poster: %g m/s\n", p->speeds[s]);
    return compare_speed(p->t, p->lt, p->a, p->speeds[s], dir, pf, first, kf, nskip, &p->res[s]);
}

/* a worker's speeds: each with its own peaks and skipped lists (first entries without the
 * comma), sent as [status][speed_result][nskip][peaks length][peaks][skipped] */
static void poster_child(void *user, int k, int jobs, cli_worker_out *w)
{
    poster_speeds *p = user;
    for (int s = k; s < p->ns && !cli_interrupted(); s += jobs) {
        char *pk = NULL, *sk = NULL;
        size_t npk = 0, nsk = 0;
        cli_file pf = {0}, kf = {0};
        int first = 1, nskip = 0;
        if (cli_file_memory(&pf, "compare poster", &pk, &npk) || cli_file_memory(&kf, "compare poster", &sk, &nsk))
            return;
        const int st = poster_speed(p, s, &pf, &first, &kf, &nskip);
        const int lost = cli_file_close(&pf) | cli_file_close(&kf);
        const uint64_t lp = npk;
        const size_t n = sizeof p->res[s] + sizeof nskip + sizeof lp + npk + nsk;
        char *b = lost ? NULL : malloc(n);
        if (b) {
            char *q = b;
            memcpy(q, &p->res[s], sizeof p->res[s]), q += sizeof p->res[s];
            memcpy(q, &nskip, sizeof nskip), q += sizeof nskip;
            memcpy(q, &lp, sizeof lp), q += sizeof lp;
            if (npk) memcpy(q, pk, npk), q += npk;
            if (nsk) memcpy(q, sk, nsk);
        }
        free(pk), free(sk);
        const int gone = !b || cli_worker_send(w, st, b, n);
        free(b);
        if (gone) return;
    }
}

/* a speed from a worker: its result, and its lists appended as compare_poster would write them */
static void poster_take(void *user, int s, int status, const void *data, size_t n)
{
    poster_speeds *p = user;
    const char *q = data;
    int nskip;
    uint64_t lp;
    const size_t head = sizeof p->res[s] + sizeof nskip + sizeof lp;
    if (n >= head) memcpy(&lp, q + sizeof p->res[s] + sizeof nskip, sizeof lp);
    if (n < head || lp > n - head) {
        memset(&p->res[s], 0, sizeof p->res[s]);
        p->res[s].speed = p->speeds[s];
        snprintf(p->res[s].message, sizeof p->res[s].message, "a worker sent a malformed result");
        p->status[s] = ROTYRE_E_SOLVER;
        return;
    }
    memcpy(&p->res[s], q, sizeof p->res[s]);
    memcpy(&nskip, q + sizeof p->res[s], sizeof nskip);
    p->res[s].message[sizeof p->res[s].message - 1] = 0;
    p->status[s] = status;
    const char *pk = q + head, *sk = pk + lp;
    const size_t nsk = n - head - lp;
    if (lp) cli_file_printf(p->pf, "%s%.*s", *p->first ? "" : ",", (int)lp, pk), *p->first = 0;
    if (nsk) cli_file_printf(p->kf, "%s%.*s", *p->nskip ? "," : "", (int)nsk, sk);
    *p->nskip += nskip;
}

static int compare_poster(int argc, char **argv)
{
    poster_args a = {.tyre = cli_default_tyre(), .out = "out/compare-poster", .speeds = "0,20", .load = NAN,
                     .duration = 2.0, .rate = 10000, .peak = 1e-3, .f0 = 2, .f1 = 500, .seed = 1, .settle = 0.3,
                     .block = 4096, .overlap = 2048, .fmax = 250, .prominence = 1.0, .grid_phases = 0,
                     .jobs = cli_available_cores()};
    const cli_optdef defs[] = {
        {"--tyre", CLI_STR, &a.tyre},      {"--out", CLI_STR, &a.out},           {"--speeds", CLI_STR, &a.speeds},
        {"--load", CLI_NUM, &a.load},      {"--duration", CLI_NUM, &a.duration}, {"--rate", CLI_NUM, &a.rate},
        {"--peak", CLI_NUM, &a.peak},      {"--f0", CLI_NUM, &a.f0},             {"--f1", CLI_NUM, &a.f1},
        {"--seed", CLI_NUM, &a.seed},      {"--settle", CLI_NUM, &a.settle},     {"--block", CLI_NUM, &a.block},
        {"--overlap", CLI_NUM, &a.overlap}, {"--fmax", CLI_NUM, &a.fmax},        {"--prominence", CLI_NUM, &a.prominence},
        {"--grid-phases", CLI_NUM, &a.grid_phases}, {"--jobs", CLI_NUM, &a.jobs},
        {"--linear-tyre", CLI_STR, &a.linear_tyre}, {"--model", CLI_STR, &a.model}, {"--fast-cache", CLI_STR, &a.fast_cache},
    };
    const int pr = cli_parse("compare poster", argc, argv, defs, (int)(sizeof defs / sizeof defs[0]), help_poster);
    if (pr) return pr == 1 ? 0 : 2;
    int bad;
    a.fast_dir = fast_dir_of("compare poster", a.model, a.fast_cache, a.out, &bad);
    if (bad) return 2;
    double speeds[MAX_SPEEDS];
    const int ns = parse_speeds("compare poster", a.speeds, speeds, MAX_SPEEDS);
    if (ns < 0) return 2;
    if (cli_load_ok("compare poster", "--load", a.load) || cli_seed("compare poster", a.seed, &a.seed_n) ||
        cli_record_ok("compare poster", a.duration, a.rate, a.settle))
        return 2;
    if (cli_jobs_ok("compare poster", a.jobs)) return 2;
    if (ns == 0 || !(a.block >= 64) || a.block != floor(a.block) || !(a.overlap >= 0) || !(a.overlap < a.block) ||
        a.overlap != floor(a.overlap) || !(a.peak > 0) || !(a.f1 > a.f0) || !(a.f0 > 0) || !(a.f1 <= 0.5 * a.rate) ||
        !(a.fmax > 0) || !(a.prominence > 0) || !cli_grid_phases_ok(a.grid_phases)) {
        fprintf(stderr, "rotyre compare poster: need speeds, --block >= 64, 0 <= --overlap < --block (whole numbers),\n"
                        "--peak, --prominence, --fmax > 0, 0 < --f0 < --f1 <= rate / 2, --grid-phases 0 to 64\n");
        return 2;
    }
    if (a.duration * a.rate < a.block) {
        fprintf(stderr, "rotyre compare poster: --duration %g s at %g Hz is shorter than one block of %g samples\n",
                a.duration, a.rate, a.block);
        return 2;
    }
    cli_interrupt_catch();
    rotyre_tyre *t = cli_open_tyre("compare poster", a.tyre, a.out), *lt = NULL;
    if (!t) return 1;
    if (open_linear_tyre("compare poster", a.tyre, a.linear_tyre, a.out, t, &lt)) {
        rotyre_tyre_free(t);
        return 1;
    }
    if (isnan(a.load)) a.load = cli_nominal_load(t);
    /* the peaks and the skipped outputs gather in memory; the summary is written last */
    cli_result r;
    cli_result_init(&r);
    char *peaks = NULL, *skipped = NULL;
    size_t np = 0, nk = 0;
    cli_file pf = {0}, kf = {0};
    speed_result res[MAX_SPEEDS];
    int first = 1, nskip = 0, nrun = 0, status[MAX_SPEEDS];
    const char *message[MAX_SPEEDS];
    const double wall0 = rt_wall_seconds();
    if (cli_file_memory(&pf, "compare poster", &peaks, &np) || cli_file_memory(&kf, "compare poster", &skipped, &nk))
        cli_result_fail(&r, ROTYRE_E_NOMEM, "out of memory");
    poster_speeds ps = {t, lt, &a, speeds, ns, res, status, &first, &nskip, &pf, &kf};
    const int jobs = (int)a.jobs < ns ? (int)a.jobs : ns;
    int lost = -1;
    if (jobs > 1 && !cli_result_failed(&r)) lost = cli_workers_run(ns, jobs, poster_child, poster_take, &ps, &nrun);
    if (lost > 0 && !cli_interrupted()) /* a worker died (not a signal): the speeds from nrun on are lost */
        cli_result_fail(&r, ROTYRE_E_SOLVER, "a worker process ended before %g m/s", speeds[nrun]);
    if (lost < 0) /* one process (or no workers to be had) */
        for (; nrun < ns && !cli_result_failed(&r) && !cli_interrupted(); ++nrun)
            status[nrun] = poster_speed(&ps, nrun, &pf, &first, &kf, &nskip);
    for (int s = 0; s < nrun; ++s) {
        message[s] = res[s].message;
        if (status[s] < 0) fprintf(stderr, "rotyre compare poster: %g m/s: %s\n", speeds[s], res[s].message);
    }
    if (pf.opened) cli_result_close(&r, &pf);
    if (kf.opened) cli_result_close(&r, &kf);
    speeds_outcome(&r, status, message, nrun, ns);
    const int summary_failed = poster_summary(&a, &r, peaks, skipped, res, nrun, rt_wall_seconds() - wall0);
    free(peaks), free(skipped);
    if (lt != t) rotyre_tyre_free(lt);
    rotyre_tyre_free(t);
    if (!cli_result_failed(&r) && !summary_failed)
        printf("compare poster: %d speed(s) in %.0f s; results in %s/\n", ns, rt_wall_seconds() - wall0, a.out);
    return summary_failed && !cli_result_failed(&r) ? 1 : cli_result_exit(&r);
}


/* ---- rotyre compare road ------------------------------------------------------------- */

typedef struct road_args {
    const char *tyre, *out, *speeds, *road;
    const char *linear_tyre; /* the linear model's tyre (--linear-tyre; NULL: --tyre) */
    double load, duration, rate, amplitude, wavelength, start, settle;
    double grid_phases; /* the linear model: a bank of this many grid phases (0: the file's) */
    double jobs;        /* worker processes over the speeds */
    const char *model, *fast_cache; /* the nonlinear reference (--model shell|fast) and the fast tyre's cache */
    const char *fast_dir;           /* NULL: the shell */
} road_args;

static void help_road(FILE *f)
{
    fprintf(f,
            "usage: rotyre compare road [--road FILE | --amplitude M --wavelength M] [--tyre FILE.tir] [--load N]\n"
            "                           [--speeds V1,V2,..] [--duration S] [--rate HZ] [--start M] [--settle S]\n"
            "                           [--grid-phases K] [--linear-tyre FILE.tir] [--jobs N] [--out DIR]\n\n"
            "The nonlinear tyre rolling over a road against its linear model fed by the phase-delayed road\n"
            "patch (the property file's [LINEARISATION] grid), at each speed (default 10,20 m/s): the\n"
            "nonlinear roll (free rim, axle at the steady state's height) and the linear simulation\n"
            "(implicit) of the patch heights under the same wheel path. Default road: a sine of --amplitude\n"
            "0.001 m and --wavelength 0.5 m from --start 0.3 m (written as road.rdf). Writes DIR (default\n"
            "out/compare-road): summary.json (per speed: the road frequency, the Fz and Fx amplitudes at\n"
            "it of both, their ratio and phase difference, the rms difference over the second half),\n"
            "v<speed>/road.csv (t, Fx, Fz nonlinear and linear), road.png, spectrum.csv/.png (|FFT|).\n"
            "--grid-phases K: the linear model as the mean over K grid phases (docs/theory.md §18.3;\n"
            "default the property file's GRID_PHASES). --jobs N: the speeds on N worker processes (default\n"
            "the available cores, at most one per speed); the same files for any N.\n"
            "--linear-tyre FILE: the linear model (and its patch) from this tyre, the nonlinear roll on\n"
            "--tyre, each at its own steady state's axle height (as compare poster).\n"
            "--model shell|fast, --fast-cache DIR: the nonlinear reference (as compare poster).\n");
}

/* least-squares a cos(w t) + b sin(w t) + c over samples [k0, k1): amplitude and phase of a cos + b sin */
static void fit_sine(const double *y, long k0, long k1, double dt, double w, double *amp, double *phase)
{
    double M[3][4] = {{0}};
    for (long k = k0; k < k1; ++k) {
        const double t = k * dt, r[3] = {cos(w * t), sin(w * t), 1.0};
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) M[i][j] += r[i] * r[j];
            M[i][3] += r[i] * y[k];
        }
    }
    for (int c = 0; c < 3; ++c) /* Gauss-Jordan on the 3 x 3 normal equations */
        for (int r = 0; r < 3; ++r) {
            if (r == c || M[c][c] == 0) continue;
            const double g = M[r][c] / M[c][c];
            for (int j = 0; j < 4; ++j) M[r][j] -= g * M[c][j];
        }
    const double a = M[0][3] / M[0][0], b = M[1][3] / M[1][1];
    *amp = hypot(a, b), *phase = atan2(-b, a); /* a cos + b sin = amp cos(w t + phase) */
}


/* the linear model's outputs (deviations, n x ny) on the patch heights of `road` under the wheel
   moving from x = 0 at the model's speed (centre of the patch at x = v t + patch_x) */
static int linear_on_road(rotyre_linear *lin, const rotyre_linear_info *info, const rotyre_road *road, long n,
                          double dt, double *y, char *msg, size_t msg_size)
{
    const int np = info->patch_nx * info->patch_ny;
    double *u = np > 0 ? malloc((size_t)n * np * sizeof *u) : NULL;
    int *inputs = np > 0 ? malloc((size_t)np * sizeof *inputs) : NULL;
    int st = ROTYRE_E_NOMEM;
    if (u && inputs) {
        for (int j = 0; j < info->patch_ny; ++j)
            for (int i = 0; i < info->patch_nx; ++i) inputs[i + info->patch_nx * j] = rotyre_linear_patch_input(lin, i, j);
        const rotyre_linsim_opts so = {ROTYRE_TF_EXACT, dt, 0, 0};
        st = rotyre_linear_patch_road(lin, road, info->patch_x, info->patch_y, dt, n, u);
        if (st >= 0) st = rotyre_linear_sim(lin, &so, n, np, inputs, u, y, NULL);
        if (st < 0) snprintf(msg, msg_size, "linear: %s", rotyre_last_error(lin));
    } else {
        snprintf(msg, msg_size, np > 0 ? "out of memory" : "the linear model has no road patch");
        if (np == 0) st = ROTYRE_E_STATE;
    }
    free(u), free(inputs);
    return st < 0 ? st : 0;
}

typedef struct road_result {
    double speed, f_road, amp_nl[2], amp_l[2], ph_nl[2], ph_l[2], rms_diff[2], rms_nl[2], wall_nl, wall_l;
    double axle_height, axle_height_nl; /* the linear model's, the nonlinear run's */
    int status;
    char message[4600];
} road_result;

static int compare_road_speed(rotyre_tyre *t, rotyre_tyre *lt, rotyre_road *road, const road_args *a, int sine,
                              double v, const char *dir, road_result *res)
{
    int st = 0;
    memset(res, 0, sizeof *res);
    res->speed = v;
    rotyre_linear *lin = rotyre_linear_new();
    poster_record rec;
    memset(&rec, 0, sizeof rec);
    double *y = NULL;
    if (!lin) {
        snprintf(res->message, sizeof res->message, "out of memory");
        return res->status = ROTYRE_E_NOMEM;
    }
    double t0 = rt_wall_seconds();
    rotyre_linearise_opts lo = {.load = a->load, .speed = v, .patch_nx = -1, .patch_ny = -1,
                                .grid_phases = (int)a->grid_phases};
    if ((st = rotyre_linearise(lin, lt, &lo)) < 0) {
        snprintf(res->message, sizeof res->message, "linearise: %s", rotyre_last_error(lin));
        goto done;
    }
    rotyre_linear_info info;
    rotyre_linear_get_info(lin, &info);
    res->axle_height = info.axle_height;
    /* the nonlinear roll from x = 0 at the steady state's axle height */
    if ((st = nonlinear_axle_height(t, lt, a->load, v, info.axle_height, &res->axle_height_nl, res->message,
                                    sizeof res->message)) != 0 ||
        (st = nonlinear_run(t, road, v, a->load, res->axle_height_nl, a->duration, a->rate, a->settle, dir, &rec,
                            &res->wall_nl, a->fast_dir, res->message, sizeof res->message)) != 0)
        goto done;
    /* the linear model on the patch heights under the same path */
    t0 = rt_wall_seconds();
    const long n = rec.n;
    const double dt = 1.0 / a->rate;
    y = malloc((size_t)n * info.ny * sizeof *y);
    if (!y) {
        st = ROTYRE_E_NOMEM;
        snprintf(res->message, sizeof res->message, "out of memory");
        goto done;
    }
    if ((st = linear_on_road(lin, &info, road, n, dt, y, res->message, sizeof res->message)) < 0) goto done;
    res->wall_l = rt_wall_seconds() - t0;
    const int iq[2] = {rotyre_linear_output_index(lin, "Fz"), rotyre_linear_output_index(lin, "Fx")};
    /* the second half of the record: after the start transient of the road's first wave */
    const long k0 = n / 2, k1 = n;
    cli_result io;
    cli_result_init(&io);
    cli_file cf;
    if (!cli_result_open(&io, &cf, "compare road", dir, "road.csv"))
        cli_file_puts(&cf, "t_s,Fx_nonlinear_N,Fz_nonlinear_N,Fx_linear_dev_N,Fz_linear_dev_N\n");
    double mean_nl[2] = {0, 0};
    for (long k = k0; k < k1; ++k) mean_nl[0] += rec.fz[k] / (k1 - k0), mean_nl[1] += rec.fx[k] / (k1 - k0);
    for (int o = 0; o < 2; ++o) {
        double *ynl = o == 0 ? rec.fz : rec.fx, *yl = malloc((size_t)n * sizeof *yl), se = 0, sn = 0, ml = 0;
        if (!yl) {
            cli_result_close(&io, &cf);
            st = ROTYRE_E_NOMEM;
            snprintf(res->message, sizeof res->message, "out of memory");
            goto done;
        }
        for (long k = 0; k < n; ++k) yl[k] = y[(size_t)k * info.ny + iq[o]];
        for (long k = k0; k < k1; ++k) ml += yl[k] / (k1 - k0);
        for (long k = k0; k < k1; ++k) {
            const double dn = ynl[k] - mean_nl[o], dl = yl[k] - ml;
            se += (dn - dl) * (dn - dl), sn += dn * dn;
        }
        res->rms_diff[o] = sqrt(se / (k1 - k0)), res->rms_nl[o] = sqrt(sn / (k1 - k0));
        if (sine) {
            res->f_road = v / a->wavelength;
            /* whole periods at the end */
            const long per = (long)floor((k1 - k0) * dt * res->f_road);
            const long kk0 = k1 - (long)lround(per / res->f_road / dt);
            fit_sine(ynl, kk0, k1, dt, 2 * M_PI * res->f_road, &res->amp_nl[o], &res->ph_nl[o]);
            fit_sine(yl, kk0, k1, dt, 2 * M_PI * res->f_road, &res->amp_l[o], &res->ph_l[o]);
        }
        if (o == 1)
            for (long k = 0; k < n; ++k)
                cli_file_printf(&cf, "%.6g,%.7g,%.7g,%.7g,%.7g\n", k * dt, rec.fx[k], rec.fz[k], yl[k],
                                y[(size_t)k * info.ny + iq[0]]);
        free(yl);
    }
    cli_result_close(&io, &cf);
    {
        char script[2000];
        snprintf(script, sizeof script,
                 "set terminal pngcairo size 1000,700\nset output 'road.png'\nset datafile separator ','\n"
                 "set multiplot layout 2,1 title 'road at %.4g m/s: nonlinear roll vs linear patch model'\nset grid\n"
                 "set ylabel 'Fz [N]'\nplot 'road.csv' every ::1 using 1:3 with lines lw 2 title 'nonlinear', '' every ::1 "
                 "using 1:($5+%.9g) with lines lw 2 title 'linear (+ the nonlinear mean)'\nset ylabel 'Fx [N]'\nset xlabel 't [s]'\n"
                 "plot 'road.csv' every ::1 using 1:2 with lines lw 2 title 'nonlinear', '' every ::1 using 1:($4+%.9g) "
                 "with lines lw 2 title 'linear (+ the nonlinear mean)'\nunset multiplot\n",
                 v, mean_nl[0], mean_nl[1]);
        cli_gnuplot(&io, "compare road", dir, "road.gp", script);
    }
    st = take_failure(&io, res->message, sizeof res->message);
done:
    res->status = st;
    free(rec.z), free(rec.fz), free(rec.fx), free(y);
    rotyre_linear_free(lin);
    return st;
}

/* the default road: a sine written into the output folder as road.rdf */
static int write_sine_road(const road_args *a, const char *path, cli_result *r)
{
    cli_file f;
    if (cli_result_open(r, &f, "compare road", NULL, path)) return -1;
    cli_file_printf(&f, "[MDI_HEADER]\nFILE_TYPE = 'rdf'\nFILE_VERSION = 5.0\nFILE_FORMAT = 'ASCII'\n[UNITS]\n"
                        "LENGTH = 'meter'\nFORCE = 'newton'\nANGLE = 'degree'\nMASS = 'kg'\nTIME = 'second'\n"
                        "[MODEL]\nMETHOD = '2D'\nROAD_TYPE = 'SINE'\n[PARAMETERS]\nAMPLITUDE = %.9g\nWAVE_LENGTH = %.9g\n"
                        "START = %.9g\n",
                    a->amplitude, a->wavelength, a->start);
    return cli_result_close(r, &f);
}

static void road_run_json(cli_file *sf, const road_result *r, int sine)
{
    cli_json_num(sf, "speed_mps", r->speed, 0);
    cli_json_str(sf, "status", cli_status_name(r->status), 0);
    if (r->status) cli_json_str(sf, "message", r->message, 0);
    if (sine) {
        cli_json_num(sf, "road_frequency_hz", r->f_road, 0);
        cli_json_num(sf, "Fz_amplitude_nonlinear_N", r->amp_nl[0], 0);
        cli_json_num(sf, "Fz_amplitude_linear_N", r->amp_l[0], 0);
        cli_json_num(sf, "Fz_amplitude_ratio", r->amp_l[0] / r->amp_nl[0], 0);
        cli_json_num(sf, "Fz_phase_diff_deg", remainder(r->ph_l[0] - r->ph_nl[0], 2 * M_PI) * 180 / M_PI, 0);
        cli_json_num(sf, "Fx_amplitude_nonlinear_N", r->amp_nl[1], 0);
        cli_json_num(sf, "Fx_amplitude_linear_N", r->amp_l[1], 0);
        cli_json_num(sf, "Fx_amplitude_ratio", r->amp_l[1] / r->amp_nl[1], 0);
        cli_json_num(sf, "Fx_phase_diff_deg", remainder(r->ph_l[1] - r->ph_nl[1], 2 * M_PI) * 180 / M_PI, 0);
    }
    cli_json_num(sf, "rms_diff_Fz_N", r->rms_diff[0], 0);
    cli_json_num(sf, "rms_Fz_nonlinear_N", r->rms_nl[0], 0);
    cli_json_num(sf, "rms_diff_Fx_N", r->rms_diff[1], 0);
    cli_json_num(sf, "rms_Fx_nonlinear_N", r->rms_nl[1], 0);
    cli_json_num(sf, "axle_height_m", r->axle_height, 0);
    cli_json_num(sf, "axle_height_nonlinear_m", r->axle_height_nl, 0);
    cli_json_num(sf, "wall_nonlinear_s", r->wall_nl, 0);
    cli_json_num(sf, "wall_linear_s", r->wall_l, 1);
}

static int road_summary(const road_args *a, int sine, const cli_result *r, const road_result *res, int nrun,
                        double wall)
{
    cli_file sf;
    if (cli_summary_open(&sf, "compare road", a->out, r)) return -1;
    cli_json_str(&sf, "tyre", a->tyre, 0);
    cli_json_str(&sf, "linear_tyre", a->linear_tyre ? a->linear_tyre : a->tyre, 0);
    cli_json_str(&sf, "nonlinear_model", a->fast_dir ? "fast" : "shell", 0);
    cli_json_str(&sf, "road", a->road, 0);
    cli_json_num(&sf, "load_N", a->load, 0);
    if (sine) cli_json_num(&sf, "amplitude_m", a->amplitude, 0), cli_json_num(&sf, "wavelength_m", a->wavelength, 0);
    cli_file_puts(&sf, "  \"runs\": [");
    for (int s = 0; s < nrun; ++s) {
        cli_file_printf(&sf, "%s\n    {", s ? "," : "");
        road_run_json(&sf, &res[s], sine);
        cli_file_puts(&sf, "}");
    }
    cli_file_puts(&sf, "\n  ],\n");
    cli_json_num(&sf, "wall_s", wall, 1);
    return cli_summary_close(&sf, a->out);
}

/* the road speeds on worker processes (cli/workers.h): each sends its road_result */
typedef struct road_speeds {
    rotyre_tyre *t, *lt; /* the nonlinear tyre, the linear model's */
    rotyre_road *road;
    const road_args *a;
    int sine, ns;
    const double *speeds;
    road_result *res;
    int *status;
} road_speeds;

/* speed s as compare_road runs it: its folder, compare_road_speed */
static int road_speed(road_speeds *p, int s)
{
    char dir[4300];
    snprintf(dir, sizeof dir, "%s/v%g", p->a->out, p->speeds[s]);
    if (cli_is_tty()) fprintf(stderr, "compare road: %g m/s\n", p->speeds[s]);
    return compare_road_speed(p->t, p->lt, p->road, p->a, p->sine, p->speeds[s], dir, &p->res[s]);
}

static void road_child(void *user, int k, int jobs, cli_worker_out *w)
{
    road_speeds *p = user;
    for (int s = k; s < p->ns && !cli_interrupted(); s += jobs) {
        const int st = road_speed(p, s);
        if (cli_worker_send(w, st, &p->res[s], sizeof p->res[s])) return;
    }
}

static void road_take(void *user, int s, int status, const void *data, size_t n)
{
    road_speeds *p = user;
    p->status[s] = status;
    if (n == sizeof p->res[s]) {
        memcpy(&p->res[s], data, n);
        p->res[s].message[sizeof p->res[s].message - 1] = 0;
        return;
    }
    memset(&p->res[s], 0, sizeof p->res[s]);
    p->res[s].speed = p->speeds[s];
    snprintf(p->res[s].message, sizeof p->res[s].message, "a worker sent a malformed result");
    p->status[s] = ROTYRE_E_SOLVER;
}

static int compare_road(int argc, char **argv)
{
    road_args a = {.tyre = cli_default_tyre(), .out = "out/compare-road", .speeds = "10,20", .road = NULL, .load = NAN,
                   .duration = 0.5, .rate = 10000, .amplitude = 1e-3, .wavelength = 0.5, .start = 0.3, .settle = 0.3,
                   .grid_phases = 0, .jobs = cli_available_cores()};
    const cli_optdef defs[] = {
        {"--tyre", CLI_STR, &a.tyre},         {"--out", CLI_STR, &a.out},         {"--speeds", CLI_STR, &a.speeds},
        {"--road", CLI_STR, &a.road},         {"--load", CLI_NUM, &a.load},       {"--duration", CLI_NUM, &a.duration},
        {"--rate", CLI_NUM, &a.rate},         {"--amplitude", CLI_NUM, &a.amplitude},
        {"--wavelength", CLI_NUM, &a.wavelength}, {"--start", CLI_NUM, &a.start}, {"--settle", CLI_NUM, &a.settle},
        {"--grid-phases", CLI_NUM, &a.grid_phases}, {"--jobs", CLI_NUM, &a.jobs},
        {"--linear-tyre", CLI_STR, &a.linear_tyre}, {"--model", CLI_STR, &a.model}, {"--fast-cache", CLI_STR, &a.fast_cache},
    };
    const int pr = cli_parse("compare road", argc, argv, defs, (int)(sizeof defs / sizeof defs[0]), help_road);
    if (pr) return pr == 1 ? 0 : 2;
    int bad;
    a.fast_dir = fast_dir_of("compare road", a.model, a.fast_cache, a.out, &bad);
    if (bad) return 2;
    double speeds[MAX_SPEEDS];
    const int ns = parse_speeds("compare road", a.speeds, speeds, MAX_SPEEDS);
    if (ns < 0) return 2;
    for (int s = 0; s < ns; ++s)
        if (!(speeds[s] > 0)) {
            fprintf(stderr, "rotyre compare road: speeds must be > 0 (the patch's delays)\n");
            return 2;
        }
    if (cli_load_ok("compare road", "--load", a.load) || cli_record_ok("compare road", a.duration, a.rate, a.settle) ||
        cli_jobs_ok("compare road", a.jobs))
        return 2;
    if (ns == 0 || !(a.wavelength > 0) || !isfinite(a.amplitude) || !isfinite(a.start) ||
        !cli_grid_phases_ok(a.grid_phases)) {
        fprintf(stderr, "rotyre compare road: need speeds, --wavelength > 0, --grid-phases 0 to 64\n");
        return 2;
    }
    cli_interrupt_catch();
    rotyre_tyre *t = cli_open_tyre("compare road", a.tyre, a.out), *lt = NULL;
    if (!t) return 1;
    if (open_linear_tyre("compare road", a.tyre, a.linear_tyre, a.out, t, &lt)) {
        rotyre_tyre_free(t);
        return 1;
    }
    if (isnan(a.load)) a.load = cli_nominal_load(t);
    cli_result r;
    cli_result_init(&r);
    char road_path[4200];
    const int sine = !a.road;
    if (sine) {
        snprintf(road_path, sizeof road_path, "%s/road.rdf", a.out);
        a.road = road_path;
        write_sine_road(&a, road_path, &r);
    }
    rotyre_road *road = rotyre_road_new();
    if (!road) cli_result_fail(&r, ROTYRE_E_NOMEM, "out of memory");
    else if (!cli_result_failed(&r)) cli_result_status(&r, rotyre_road_load(road, a.road), rotyre_last_error(road));
    road_result res[MAX_SPEEDS];
    int nrun = 0, status[MAX_SPEEDS];
    const char *message[MAX_SPEEDS];
    const double wall0 = rt_wall_seconds();
    road_speeds rs = {t, lt, road, &a, sine, ns, speeds, res, status};
    const int jobs = (int)a.jobs < ns ? (int)a.jobs : ns;
    int lost = -1;
    if (jobs > 1 && !cli_result_failed(&r)) lost = cli_workers_run(ns, jobs, road_child, road_take, &rs, &nrun);
    if (lost > 0 && !cli_interrupted()) /* a worker died (not a signal): the speeds from nrun on are lost */
        cli_result_fail(&r, ROTYRE_E_SOLVER, "a worker process ended before %g m/s", speeds[nrun]);
    if (lost < 0) /* one process (or no workers to be had) */
        for (; nrun < ns && !cli_result_failed(&r) && !cli_interrupted(); ++nrun) status[nrun] = road_speed(&rs, nrun);
    for (int s = 0; s < nrun; ++s) {
        message[s] = res[s].message;
        if (status[s] < 0) fprintf(stderr, "rotyre compare road: %g m/s: %s\n", speeds[s], res[s].message);
    }
    cli_result_report(&r, "compare road");
    speeds_outcome(&r, status, message, nrun, ns);
    const int summary_failed = road_summary(&a, sine, &r, res, nrun, rt_wall_seconds() - wall0);
    rotyre_road_free(road);
    if (lt != t) rotyre_tyre_free(lt);
    rotyre_tyre_free(t);
    if (!cli_result_failed(&r) && !summary_failed)
        printf("compare road: %d speed(s) in %.0f s; results in %s/\n", ns, rt_wall_seconds() - wall0, a.out);
    return summary_failed && !cli_result_failed(&r) ? 1 : cli_result_exit(&r);
}

/* ---- rotyre compare cleat ------------------------------------------------------------ */

static void help_cleat(FILE *f)
{
    fprintf(f,
            "usage: rotyre compare cleat [--tyre FILE.tir] [--golden FILE.tir] [--load N] [--speed M/S]\n"
            "                            [--height M] [--length M] [--bevel M] [--start M] [--rate HZ]\n"
            "                            [--settle S] [--split] [--grid-phases K] [--linear-tyre FILE.tir]\n"
            "                            [--out DIR]\n\n"
            "The paper's Figs 11 and 13: the nonlinear tyre over a plank (default the 4 mm x 200 mm trapeze\n"
            "with 4 mm bevels, leading edge at --start 0.5 m) at --speed (10 m/s), the axle at the steady\n"
            "state's height, against the linear model fed by the phase-delayed patch with the raw road,\n"
            "with the golden tyre's enveloped road (rotyre envelope, --golden default\n"
            "data/tyres/golden_245_40R18.tir) and with the geometric closing. The event: from the leading\n"
            "edge 0.15 m ahead of the wheel centre to the trailing edge 0.15 m behind it plus 30 ms. Writes\n"
            "DIR (default out/compare-cleat): summary.json (rms_error_raw_Fx_N, rms_error_raw_Fz_N,\n"
            "rms_error_enveloped_Fx_N, rms_error_enveloped_Fz_N, rms_error_geometric_*, over the event),\n"
            "cleat.csv, cleat.png, the roads (cleat.rdf, enveloped.rgd, geometric.rgd).\n"
            "--split: also roll the nonlinear tyre over the golden-tyre envelope (DIR/nonlinear-enveloped/),\n"
            "which splits the enveloped error into what the envelope changes for the nonlinear tyre\n"
            "(rms_split_envelope_*: nonlinear on the raw road against nonlinear on the envelope) and the\n"
            "linearisation on the same road (rms_split_linearisation_*: nonlinear against linear, both on\n"
            "the envelope).\n"
            "--grid-phases K: the linear model as the mean over K grid phases (docs/theory.md §18.3;\n"
            "default the property file's GRID_PHASES).\n"
            "--linear-tyre FILE: the linear model (and its patch) from this tyre, the nonlinear roll on\n"
            "--tyre, each at its own steady state's axle height (as compare poster).\n"
            "--model shell|fast, --fast-cache DIR: the nonlinear reference (as compare poster).\n");
}

/* the mean of y over [0, k0): a nonlinear run's steady level before the event */
static double mean_before(const double *y, long k0)
{
    double s = 0;
    for (long k = 0; k < k0; ++k) s += y[k];
    return k0 > 0 ? s / k0 : 0.0;
}

static double rms_window(const double *a, const double *b, long k0, long k1)
{
    double s = 0;
    for (long k = k0; k < k1; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
    return k1 > k0 ? sqrt(s / (k1 - k0)) : NAN;
}

static int compare_cleat(int argc, char **argv)
{
    char golden_default[4200];
    snprintf(golden_default, sizeof golden_default, "%s", cli_default_tyre());
    char *slash = strrchr(golden_default, '/');
    if (slash) snprintf(slash + 1, sizeof golden_default - (size_t)(slash + 1 - golden_default), "golden_245_40R18.tir");
    const char *tyre = cli_default_tyre(), *golden = golden_default, *out = "out/compare-cleat", *linear_tyre = NULL;
    double load = NAN, speed = 10, h = 0.004, len = 0.2, bevel = 0.004, start = 0.5, rate = 10000, settle = 0.1;
    double phases = 0; /* the linear model's grid phases (0: the property file's) */
    int split = 0;
    const char *model = NULL, *fast_cache = NULL;
    const cli_optdef defs[] = {
        {"--tyre", CLI_STR, &tyre},   {"--golden", CLI_STR, &golden}, {"--out", CLI_STR, &out},
        {"--load", CLI_NUM, &load},   {"--speed", CLI_NUM, &speed},   {"--height", CLI_NUM, &h},
        {"--length", CLI_NUM, &len},  {"--bevel", CLI_NUM, &bevel},   {"--start", CLI_NUM, &start},
        {"--rate", CLI_NUM, &rate},   {"--settle", CLI_NUM, &settle}, {"--split", CLI_FLAG, &split},
        {"--grid-phases", CLI_NUM, &phases}, {"--linear-tyre", CLI_STR, &linear_tyre},
        {"--model", CLI_STR, &model}, {"--fast-cache", CLI_STR, &fast_cache},
    };
    const int pr = cli_parse("compare cleat", argc, argv, defs, (int)(sizeof defs / sizeof defs[0]), help_cleat);
    if (pr) return pr == 1 ? 0 : 2;
    int bad;
    const char *fast_dir = fast_dir_of("compare cleat", model, fast_cache, out, &bad);
    if (bad) return 2;
    if (!(speed > 0) || !(len > 0) || !(start > 0.2) || !isfinite(h) || !cli_grid_phases_ok(phases)) {
        fprintf(stderr, "rotyre compare cleat: need --speed, --length > 0, --start > 0.2 m, --grid-phases 0 to 64\n");
        return 2;
    }
    if (cli_load_ok("compare cleat", "--load", load) || cli_record_ok("compare cleat", 1.0, rate, settle)) return 2;
    /* the record: the wheel centre from x = 0 to the trailing edge + 0.15 m, and 30 ms */
    const double duration = (start + len + 0.15) / speed + 0.03;
    if (!(duration <= CLI_MAX_DURATION_S && duration * rate <= CLI_MAX_SAMPLES)) {
        fprintf(stderr, "rotyre compare cleat: --speed %g m/s, --rate %g Hz: a record of %g s, %.3g samples (at most "
                        "%g s, %g)\n", speed, rate, duration, duration * rate, CLI_MAX_DURATION_S, CLI_MAX_SAMPLES);
        return 2;
    }
    cli_interrupt_catch();
    rotyre_tyre *t = cli_open_tyre("compare cleat", tyre, out), *g = NULL, *lt = NULL;
    if (!t || !(g = cli_open_tyre_as("compare cleat", golden, out, "golden")) ||
        open_linear_tyre("compare cleat", tyre, linear_tyre, out, t, &lt)) {
        rotyre_tyre_free(g), rotyre_tyre_free(t);
        return 1; /* the summary says which */
    }
    rotyre_road *raw = rotyre_road_new(), *env = rotyre_road_new(), *geo = rotyre_road_new();
    rotyre_linear *lin = rotyre_linear_new();
    poster_record rec, rec_env;
    memset(&rec, 0, sizeof rec);
    memset(&rec_env, 0, sizeof rec_env);
    double *y[3] = {NULL, NULL, NULL};
    char msg[4600] = "out of memory";
    int st = ROTYRE_E_NOMEM, summary_written = 0;
    cli_result io; /* the files written, and at the end the job's outcome */
    cli_result_init(&io);
    if (!raw || !env || !geo || !lin) goto done;
    if (isnan(load)) load = cli_nominal_load(t);
    char path[4300], gpath[4300], opath[4300];
    snprintf(path, sizeof path, "%s/cleat.rdf", out);
    if (cli_write_plank(&io, "compare cleat", path, h, start, len, bevel)) {
        st = take_failure(&io, msg, sizeof msg);
        goto done;
    }
    if ((st = rotyre_road_load(raw, path)) < 0) {
        snprintf(msg, sizeof msg, "%s", rotyre_last_error(raw));
        goto done;
    }
    /* the event: from the leading edge 0.15 m ahead of the wheel centre */
    const double x_a = start - 0.15, x_b = start + len + 0.15;
    /* the enveloped roads over the travel (the golden tyre from a little before) */
    rotyre_envelope_opts eo;
    memset(&eo, 0, sizeof eo);
    eo.load = load, eo.x_start = 0.0, eo.x_end = x_b + 0.3, eo.width = 0.24;
    rotyre_envelope_result er;
    snprintf(gpath, sizeof gpath, "%s/enveloped.rgd", out);
    snprintf(opath, sizeof opath, "%s/geometric.rgd", out);
    double R = NAN, L = NAN;
    const double w0 = rt_wall_seconds();
    if ((st = rotyre_envelope_run(g, raw, &eo, gpath, &er)) < 0 ||
        (st = rotyre_envelope_geometric(g, raw, &eo, opath, &er, &R, &L)) < 0) {
        snprintf(msg, sizeof msg, "envelope: %s", rotyre_last_error(g));
        goto done;
    }
    const double w_env = rt_wall_seconds() - w0;
    if ((st = rotyre_road_load(env, gpath)) < 0 || (st = rotyre_road_load(geo, opath)) < 0) {
        snprintf(msg, sizeof msg, "enveloped road: %s", rotyre_last_error(st < 0 && env ? env : geo));
        goto done;
    }
    /* the linear model at steady rolling, and the nonlinear roll at its axle height */
    rotyre_linearise_opts lo = {.load = load, .speed = speed, .patch_nx = -1, .patch_ny = -1, .grid_phases = (int)phases};
    if ((st = rotyre_linearise(lin, lt, &lo)) < 0) {
        snprintf(msg, sizeof msg, "linearise: %s", rotyre_last_error(lin));
        goto done;
    }
    rotyre_linear_info info;
    rotyre_linear_get_info(lin, &info);
    double w_nl = 0, h_nl = info.axle_height;
    if ((st = nonlinear_axle_height(t, lt, load, speed, info.axle_height, &h_nl, msg, sizeof msg)) != 0 ||
        (st = nonlinear_run(t, raw, speed, load, h_nl, duration, rate, settle, out, &rec, &w_nl, fast_dir, msg, sizeof msg)) != 0)
        goto done;
    double w_nl_env = 0;
    if (split) {
        char sdir[4300];
        snprintf(sdir, sizeof sdir, "%s/nonlinear-enveloped", out);
        if ((st = nonlinear_run(t, env, speed, load, h_nl, duration, rate, settle, sdir, &rec_env, &w_nl_env, fast_dir,
                                msg, sizeof msg)) != 0)
            goto done;
    }
    const long n = rec.n;
    const double dt = 1.0 / rate;
    const rotyre_road *roads[3] = {raw, env, geo};
    for (int r = 0; r < 3; ++r) {
        if (!(y[r] = malloc((size_t)n * info.ny * sizeof *y[r]))) {
            st = ROTYRE_E_NOMEM;
            snprintf(msg, sizeof msg, "out of memory");
            goto done;
        }
        if ((st = linear_on_road(lin, &info, roads[r], n, dt, y[r], msg, sizeof msg)) < 0) goto done;
    }
    /* errors over the event: the nonlinear forces less their level before the cleat */
    const long k0 = (long)ceil(x_a / speed / dt), k1 = n;
    const int iq[2] = {rotyre_linear_output_index(lin, "Fx"), rotyre_linear_output_index(lin, "Fz")};
    double *dn[2] = {malloc((size_t)n * sizeof(double)), malloc((size_t)n * sizeof(double))};
    double *dl[3][2];
    double err[3][2], base[2] = {0, 0}, split_env[2] = {NAN, NAN}, split_lin[2] = {NAN, NAN};
    for (int r = 0; r < 3; ++r)
        for (int o = 0; o < 2; ++o) dl[r][o] = malloc((size_t)n * sizeof(double));
    for (int o = 0; o < 2; ++o) {
        const double *ynl = o == 0 ? rec.fx : rec.fz;
        base[o] = mean_before(ynl, k0); /* before the event: steady rolling */
        for (long k = 0; dn[o] && k < n; ++k) dn[o][k] = ynl[k] - base[o];
        for (int r = 0; r < 3; ++r)
            for (long k = 0; dl[r][o] && k < n; ++k) dl[r][o][k] = y[r][(size_t)k * info.ny + iq[o]];
    }
    for (int r = 0; r < 3; ++r)
        for (int o = 0; o < 2; ++o) err[r][o] = dn[o] && dl[r][o] ? rms_window(dn[o], dl[r][o], k0, k1) : NAN;
    for (int o = 0; split && rec_env.n >= n && o < 2; ++o) { /* the nonlinear tyre on the envelope, less its own level */
        const double *ye = o == 0 ? rec_env.fx : rec_env.fz;
        const double be = mean_before(ye, k0);
        double se = 0, sl = 0;
        for (long k = k0; dn[o] && dl[1][o] && k < k1; ++k) {
            se += (dn[o][k] - (ye[k] - be)) * (dn[o][k] - (ye[k] - be));
            sl += ((ye[k] - be) - dl[1][o][k]) * ((ye[k] - be) - dl[1][o][k]);
        }
        if (k1 > k0 && dn[o] && dl[1][o]) split_env[o] = sqrt(se / (k1 - k0)), split_lin[o] = sqrt(sl / (k1 - k0));
    }
    const int split_rows = split && rec_env.n >= n;
    cli_file cf;
    if (!cli_result_open(&io, &cf, "compare cleat", out, "cleat.csv")) {
        cli_file_printf(&cf, "t_s,x_m,Fx_nonlinear_N,Fz_nonlinear_N,Fx_linear_raw_N,Fz_linear_raw_N,Fx_linear_enveloped_N,"
                             "Fz_linear_enveloped_N,Fx_linear_geometric_N,Fz_linear_geometric_N%s\n",
                        split_rows ? ",Fx_nonlinear_enveloped_N,Fz_nonlinear_enveloped_N" : "");
        for (long k = 0; k < n; ++k) {
            cli_file_printf(&cf, "%.6g,%.6g,%.7g,%.7g", k * dt, speed * k * dt, rec.fx[k], rec.fz[k]);
            for (int r = 0; r < 3; ++r)
                for (int o = 0; o < 2; ++o) cli_file_printf(&cf, ",%.7g", base[o] + y[r][(size_t)k * info.ny + iq[o]]);
            if (split_rows) cli_file_printf(&cf, ",%.7g,%.7g", rec_env.fx[k], rec_env.fz[k]);
            cli_file_puts(&cf, "\n");
        }
        cli_result_close(&io, &cf);
        char script[2800];
        const char *extra[2] = {
            split_rows ? ", '' every ::1 using 1:11 with lines dt 3 lw 2 lc rgb 'black' title 'nonlinear, on the envelope'" : "",
            split_rows ? ", '' every ::1 using 1:12 with lines dt 3 lw 2 lc rgb 'black' title 'nonlinear, on the envelope'" : ""};
        snprintf(script, sizeof script,
                 "set terminal pngcairo size 1000,800\nset output 'cleat.png'\nset datafile separator ','\n"
                 "set multiplot layout 2,1 title 'cleat %.3g x %.3g m at %.3g m/s: nonlinear vs linear'\nset grid\n"
                 "set xrange [%g:%g]\nset ylabel 'Fx [N]'\n"
                 "plot 'cleat.csv' every ::1 using 1:3 with lines lw 2 title 'nonlinear', '' every ::1 using 1:5 with lines "
                 "title 'linear, raw road', '' every ::1 using 1:7 with lines lw 2 title 'linear, golden-tyre envelope', "
                 "'' every ::1 using 1:9 with lines dt 2 title 'linear, geometric closing'%s\n"
                 "set ylabel 'Fz [N]'\nset xlabel 't [s]'\n"
                 "plot 'cleat.csv' every ::1 using 1:4 with lines lw 2 title 'nonlinear', '' every ::1 using 1:6 with lines "
                 "title 'linear, raw road', '' every ::1 using 1:8 with lines lw 2 title 'linear, golden-tyre envelope', "
                 "'' every ::1 using 1:10 with lines dt 2 title 'linear, geometric closing'%s\nunset multiplot\n",
                 h, len, speed, k0 * dt, (k1 - 1) * dt, extra[0], extra[1]);
        cli_gnuplot(&io, "compare cleat", out, "cleat.gp", script);
    }
    for (int o = 0; o < 2; ++o) free(dn[o]);
    for (int r = 0; r < 3; ++r)
        for (int o = 0; o < 2; ++o) free(dl[r][o]);
    cli_result_report(&io, "compare cleat");
    cli_file js;
    summary_written = 1;
    st = cli_summary_open(&js, "compare cleat", out, &io) ? ROTYRE_E_IO : io.status;
    if (js.opened) {
        cli_json_str(&js, "tyre", tyre, 0);
        cli_json_str(&js, "linear_tyre", linear_tyre ? linear_tyre : tyre, 0);
        cli_json_str(&js, "nonlinear_model", fast_dir ? "fast" : "shell", 0);
        cli_json_str(&js, "golden", golden, 0);
        cli_json_num(&js, "speed_mps", speed, 0), cli_json_num(&js, "load_N", load, 0);
        cli_json_num(&js, "axle_height_m", info.axle_height, 0);
        cli_json_num(&js, "axle_height_nonlinear_m", h_nl, 0);
        cli_json_num(&js, "cleat_height_m", h, 0), cli_json_num(&js, "cleat_length_m", len, 0);
        cli_json_num(&js, "event_start_s", k0 * dt, 0), cli_json_num(&js, "event_end_s", (k1 - 1) * dt, 0);
        cli_json_num(&js, "rms_error_raw_Fx_N", err[0][0], 0), cli_json_num(&js, "rms_error_raw_Fz_N", err[0][1], 0);
        cli_json_num(&js, "rms_error_enveloped_Fx_N", err[1][0], 0);
        cli_json_num(&js, "rms_error_enveloped_Fz_N", err[1][1], 0);
        cli_json_num(&js, "rms_error_geometric_Fx_N", err[2][0], 0);
        cli_json_num(&js, "rms_error_geometric_Fz_N", err[2][1], 0);
        if (split) {
            cli_json_num(&js, "rms_split_envelope_Fx_N", split_env[0], 0);
            cli_json_num(&js, "rms_split_envelope_Fz_N", split_env[1], 0);
            cli_json_num(&js, "rms_split_linearisation_Fx_N", split_lin[0], 0);
            cli_json_num(&js, "rms_split_linearisation_Fz_N", split_lin[1], 0);
            cli_json_num(&js, "wall_nonlinear_enveloped_s", w_nl_env, 0);
        }
        cli_json_num(&js, "golden_touched_cells", (double)er.touched_cells, 0);
        cli_json_num(&js, "geometric_radius_m", R, 0), cli_json_num(&js, "geometric_flat_m", L, 0);
        cli_json_num(&js, "wall_envelope_s", w_env, 0), cli_json_num(&js, "wall_nonlinear_s", w_nl, 1);
        if (cli_summary_close(&js, out) && !st) st = ROTYRE_E_IO;
    }
    if (st) goto done;
    printf("compare cleat: rms error over the event, Fx / Fz [N]: raw %.1f / %.1f, enveloped %.1f / %.1f, "
           "geometric %.1f / %.1f; results in %s/\n",
           err[0][0], err[0][1], err[1][0], err[1][1], err[2][0], err[2][1], out);
    if (split)
        printf("compare cleat: the enveloped error split, Fx / Fz [N]: the envelope for the nonlinear tyre %.1f / %.1f, "
               "the linearisation on the envelope %.1f / %.1f\n",
               split_env[0], split_env[1], split_lin[0], split_lin[1]);
done:
    if (!summary_written) { /* stopped before the figures: the summary says why */
        cli_result_fail(&io, st, "%s", msg);
        cli_result_report(&io, "compare cleat");
        cli_file short_js;
        if (!cli_summary_open(&short_js, "compare cleat", out, &io)) {
            cli_json_str(&short_js, "tyre", tyre, 0);
            cli_json_str(&short_js, "golden", golden, 1);
            cli_summary_close(&short_js, out);
        }
    }
    for (int r = 0; r < 3; ++r) free(y[r]);
    free(rec.z), free(rec.fz), free(rec.fx);
    free(rec_env.z), free(rec_env.fz), free(rec_env.fx);
    rotyre_linear_free(lin);
    rotyre_road_free(raw), rotyre_road_free(env), rotyre_road_free(geo);
    if (lt != t) rotyre_tyre_free(lt);
    rotyre_tyre_free(g), rotyre_tyre_free(t);
    return st == CLI_INTERRUPTED ? cli_result_exit(&io) : st ? 1 : 0;
}

static void help(FILE *f)
{
    fprintf(f, "usage: rotyre compare poster|road|cleat [options]   (rotyre compare KIND --help)\n\n"
               "Linear against nonlinear: poster (pink noise, H1 against G), road (a roll over a road against\n"
               "the linear model fed by the phase-delayed road patch), cleat (the plank, raw and enveloped).\n");
}

int job_compare(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        help(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    if (!strcmp(argv[1], "poster")) return compare_poster(argc - 1, argv + 1);
    if (!strcmp(argv[1], "road")) return compare_road(argc - 1, argv + 1);
    if (!strcmp(argv[1], "cleat")) return compare_cleat(argc - 1, argv + 1);
    fprintf(stderr, "rotyre compare: unknown comparison '%s' (poster, road, cleat)\n", argv[1]);
    return 2;
}
