/* rotyre roll | cleat | poster: transient runs of the nonlinear tyre on the test rig. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_util.h"
#include "interrupt.h"
#include "jobs.h"
#include "poster_signal.h"
#include "rig_output.h"
#include "rotyre/rotyre.h"

typedef enum { JOB_ROLL, JOB_CLEAT, JOB_POSTER } roll_kind;

typedef struct roll_args {
    const char *tyre, *road, *out;
    rotyre_roll_opts o;
    int rim_free_set;
    double cleat_h, cleat_len, cleat_bevel, cleat_start;
    signal_opts sig;
    const char *signal_name;
    int model;              /* -1: the property file's [MODEL] MODEL; 0 shell, 1 fast */
    const char *fast_cache; /* the fast tyre's cache directory (default: the output folder) */
} roll_args;

static void help(roll_kind k, FILE *f)
{
    static const char *common =
        "  --tyre FILE     property file (default: the shipped 205/55 R16)\n"
        "  --load N        preload that sets the fixed axle height (default 4000)\n"
        "  --axle-height M fixed axle height instead of a preload\n"
        "  --camber DEG, --toe DEG\n"
        "  --duration S    simulated time after the settling phase\n"
        "  --rate HZ       output samples per second\n"
        "  --rim free|driven   rim rotation free (inertia from [RIM] IYY) or driven at --spin\n"
        "  --spin RAD/S    driven spin (default: speed / effective radius)\n"
        "  --settle S      time to reach steady rolling before t = 0 (not written)\n"
        "  --out DIR       output folder: summary.json, timeseries.csv, forces.png\n"
        "  --model shell|fast  the structural shell, or the fast tyre (the shell reduced about the\n"
        "                  preload and speed, built once and cached: docs/theory.md §19); default:\n"
        "                  [MODEL] MODEL of the property file (FAST: fast, otherwise the shell)\n"
        "  --fast-cache DIR    where the fast tyre's cache file is kept (default: the --out folder)\n";
    if (k == JOB_ROLL)
        fprintf(f, "usage: rotyre roll [--road FILE] [--speed M/S] [options]\n\nRoll over any road file "
                   "(.rdf, .crg, .rgd; default flat) at a constant speed with the axle\nheld at the preloaded height.\n%s"
                   "  --road FILE     road (default flat)\n  --speed M/S     (default 10)\n  --x0 M          start of the wheel centre (default 0)\n",
                common);
    else if (k == JOB_CLEAT)
        fprintf(f, "usage: rotyre cleat [--speed M/S] [--height M] [--length M] [--bevel M] [options]\n\n"
                   "Roll over a plank (default the paper's 4 mm x 200 mm trapeze with 4 mm 45-degree bevels)\n"
                   "at a speed (default 10 m/s), fixed axle height after the static preload.\n%s"
                   "  --height M, --length M (incl. bevels), --bevel M, --start M (leading edge, default 0.5)\n",
                common);
    else
        fprintf(f, "usage: rotyre poster [--signal sine|sweep|pink|pulse] [--peak M] [options]\n\n"
                   "Fixed axle, rotationally free rim, flat road on a ground body moving vertically.\n%s"
                   "  --signal KIND   sine (--freq HZ), sweep (--f0 --f1), pink (band --f0 --f1; default),\n"
                   "                  pulse (half sine of --width S, default 0.004, from t = 1 ms)\n"
                   "  --peak M        peak displacement (default 0.001)\n  --seed N        pink-noise seed\n"
                   "  --rim-impulse NMS  angular impulse on the free rim at t = 0 (fore-aft mode test)\n"
                   "  --speed M/S     optional rolling speed (default 0)\n"
                   "summary.json adds the spectral peaks of Fz (50-150 Hz) and of the rim spin (10-70 Hz).\n",
                common);
}

static int parse(roll_kind k, int argc, char **argv, roll_args *a)
{
    const char *job = k == JOB_ROLL ? "roll" : k == JOB_CLEAT ? "cleat" : "poster";
    a->tyre = cli_default_tyre();
    a->road = NULL;
    a->out = k == JOB_ROLL ? "out/roll" : k == JOB_CLEAT ? "out/cleat" : "out/poster";
    memset(&a->o, 0, sizeof a->o);
    a->o.load = 4000;
    a->o.speed = k == JOB_POSTER ? 0.0 : 10.0;
    a->o.duration = k == JOB_POSTER ? 1.0 : k == JOB_CLEAT ? 0.12 : 0.5;
    a->o.rate = k == JOB_POSTER ? 10000 : 5000;
    a->o.free_rim = 1;
    a->o.settle = k == JOB_POSTER ? 0.05 : 0.1;
    a->cleat_h = 0.004, a->cleat_len = 0.2, a->cleat_bevel = 0.004, a->cleat_start = 0.5;
    a->sig = (signal_opts){SIG_PINK, 1e-3, 50, 5, 500, 4e-3, 10000, 1.0, 1};
    a->model = -1, a->fast_cache = NULL;
    for (int i = 1; i < argc; ++i) {
        const char *v;
        int r;
        double d;
#define NUMOPT(name, dst)                                                       \
    if ((r = cli_opt(argc, argv, &i, name, &v))) {                              \
        if (r < 0 || cli_double(job, name, v, &d)) return 2;                    \
        dst = d;                                                                \
        continue;                                                               \
    }
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            help(k, stdout);
            return 1;
        }
        if ((r = cli_opt(argc, argv, &i, "--tyre", &v))) {
            if (r < 0) return 2;
            a->tyre = v;
            continue;
        }
        if ((r = cli_opt(argc, argv, &i, "--out", &v))) {
            if (r < 0) return 2;
            a->out = v;
            continue;
        }
        if (k == JOB_ROLL && (r = cli_opt(argc, argv, &i, "--road", &v))) {
            if (r < 0) return 2;
            a->road = v;
            continue;
        }
        if ((r = cli_opt(argc, argv, &i, "--model", &v))) {
            if (r < 0) return 2;
            if (!strcmp(v, "shell")) a->model = 0;
            else if (!strcmp(v, "fast")) a->model = 1;
            else {
                fprintf(stderr, "rotyre %s: --model: '%s' is not shell or fast\n", job, v);
                return 2;
            }
            continue;
        }
        if ((r = cli_opt(argc, argv, &i, "--fast-cache", &v))) {
            if (r < 0) return 2;
            a->fast_cache = v;
            continue;
        }
        if ((r = cli_opt(argc, argv, &i, "--rim", &v))) {
            if (r < 0) return 2;
            if (!strcmp(v, "free")) a->o.free_rim = 1;
            else if (!strcmp(v, "driven")) a->o.free_rim = 0;
            else {
                fprintf(stderr, "rotyre %s: --rim: '%s' is not free or driven\n", job, v);
                return 2;
            }
            continue;
        }
        if (k == JOB_POSTER && (r = cli_opt(argc, argv, &i, "--signal", &v))) {
            if (r < 0) return 2;
            if (!strcmp(v, "sine")) a->sig.kind = SIG_SINE;
            else if (!strcmp(v, "sweep")) a->sig.kind = SIG_SWEEP;
            else if (!strcmp(v, "pink")) a->sig.kind = SIG_PINK;
            else if (!strcmp(v, "pulse")) a->sig.kind = SIG_PULSE;
            else {
                fprintf(stderr, "rotyre poster: --signal: '%s' is not sine, sweep, pink or pulse\n", v);
                return 2;
            }
            continue;
        }
        NUMOPT("--speed", a->o.speed)
        NUMOPT("--load", a->o.load)
        NUMOPT("--axle-height", a->o.axle_height)
        NUMOPT("--duration", a->o.duration)
        NUMOPT("--rate", a->o.rate)
        NUMOPT("--spin", a->o.spin)
        NUMOPT("--settle", a->o.settle)
        NUMOPT("--x0", a->o.x0)
        if ((r = cli_opt(argc, argv, &i, "--camber", &v))) {
            if (r < 0 || cli_double(job, "--camber", v, &d)) return 2;
            a->o.camber = d * M_PI / 180.0;
            continue;
        }
        if ((r = cli_opt(argc, argv, &i, "--toe", &v))) {
            if (r < 0 || cli_double(job, "--toe", v, &d)) return 2;
            a->o.toe = d * M_PI / 180.0;
            continue;
        }
        if (k == JOB_CLEAT) {
            NUMOPT("--height", a->cleat_h)
            NUMOPT("--length", a->cleat_len)
            NUMOPT("--bevel", a->cleat_bevel)
            NUMOPT("--start", a->cleat_start)
        }
        if (k == JOB_POSTER) {
            NUMOPT("--peak", a->sig.peak)
            NUMOPT("--freq", a->sig.freq)
            NUMOPT("--f0", a->sig.f0)
            NUMOPT("--f1", a->sig.f1)
            NUMOPT("--width", a->sig.width)
            NUMOPT("--rim-impulse", a->o.rim_impulse)
            if ((r = cli_opt(argc, argv, &i, "--seed", &v))) {
                if (r < 0 || cli_double(job, "--seed", v, &d) || cli_seed(job, d, &a->sig.seed)) return 2;
                continue;
            }
        }
#undef NUMOPT
        fprintf(stderr, "rotyre %s: unknown option %s (see --help)\n", job, argv[i]);
        return 2;
    }
    if (k == JOB_POSTER && !a->o.free_rim && a->o.speed == 0) a->o.spin = 0;
    if (cli_load_ok(job, "--load", a->o.load) || cli_record_ok(job, a->o.duration, a->o.rate, a->o.settle)) return 2;
    if (a->o.axle_height < 0) {
        fprintf(stderr, "rotyre %s: --axle-height %g: an axle height must be > 0 m\n", job, a->o.axle_height);
        return 2;
    }
    return 0;
}

/* the poster's ground motion onto the road's ground body, and into signal.csv */
static int poster_ground(roll_args *a, rotyre_road *road, cli_result *res)
{
    a->sig.rate = a->o.rate;
    a->sig.duration = a->o.duration;
    int n = 0;
    double *z = poster_signal(&a->sig, &n);
    if (!z) {
        cli_result_fail(res, ROTYRE_E_ARG, "cannot build the signal (check its options)");
        return -1;
    }
    cli_result_status(res, rotyre_road_ground_signal(road, 0.0, 1.0 / a->sig.rate, z, n), rotyre_last_error(road));
    cli_file sf;
    if (!cli_result_failed(res) && !cli_result_open(res, &sf, "poster", a->out, "signal.csv")) {
        cli_file_puts(&sf, "t_s,ground_z_m\n");
        for (int i = 0; i < n; ++i) cli_file_printf(&sf, "%.7g,%.7g\n", i / a->sig.rate, z[i]);
        cli_result_close(res, &sf);
    }
    free(z);
    return cli_result_failed(res) ? -1 : 0;
}

/* tyre, road (the cleat's written first) and, for the poster, the ground signal */
static int load_inputs(roll_kind k, roll_args *a, rotyre_tyre *t, rotyre_road *road, char *road_path,
                       size_t road_path_n, cli_result *res)
{
    int st = rotyre_tyre_load(t, a->tyre);
    cli_result_status(res, st, rotyre_last_error(t));
    if (st < 0) return -1;
    if (st == ROTYRE_WARNING) fprintf(stderr, "%s", rotyre_warnings(t));
    if (k == JOB_CLEAT) {
        snprintf(road_path, road_path_n, "%s/cleat.rdf", a->out);
        if (cli_write_plank(res, "cleat", road_path, a->cleat_h, a->cleat_start, a->cleat_len, a->cleat_bevel))
            return -1;
        a->road = road_path;
    }
    if (a->road) {
        st = rotyre_road_load(road, a->road);
        cli_result_status(res, st, rotyre_last_error(road));
        if (st < 0) return -1;
        if (st == ROTYRE_WARNING) fprintf(stderr, "%s", rotyre_warnings(road));
    }
    return k == JOB_POSTER ? poster_ground(a, road, res) : 0;
}

static int write_summary(roll_kind k, const char *job, const roll_args *a, const cli_result *res, const cli_series *ser,
                         const rotyre_run_stats *stats, const rotyre_fast_info *fi)
{
    cli_file js;
    if (cli_summary_open(&js, job, a->out, res)) return -1;
    cli_json_str(&js, "tyre", a->tyre, 0);
    cli_json_str(&js, "road", a->road ? a->road : "flat", 0);
    cli_json_str(&js, "model", a->model == 1 ? "fast" : "shell", 0);
    cli_json_num(&js, "speed_m_per_s", a->o.speed, 0);
    cli_json_num(&js, "preload_N", a->o.load, 0);
    cli_json_num(&js, "samples", (double)ser->n, 0);
    const double na = ser->n_avg > 0 ? (double)ser->n_avg : NAN;
    cli_json_num(&js, "mean_Fx_N", ser->sum_F[0] / na, 0);
    cli_json_num(&js, "mean_Fz_N", ser->sum_F[2] / na, 0);
    cli_json_num(&js, "mean_My_Nm", ser->sum_M[1] / na, 0);
    cli_json_num(&js, "mean_spin_rad_per_s", ser->sum_spin / na, 0);
    cli_json_num(&js, "rolling_resistance_coefficient", -(ser->sum_F[0] / na) / (ser->sum_F[2] / na), 0);
    cli_json_num(&js, "Fz_min_N", ser->Fz_min, 0);
    cli_json_num(&js, "Fz_max_N", ser->Fz_max, 0);
    cli_json_num(&js, "Fx_min_N", ser->Fx_min, 0);
    cli_json_num(&js, "Fx_max_N", ser->Fx_max, 0);
    if (k == JOB_POSTER) {
        /* peaks of the response spectra: with a pulse and a rim impulse these are the
         * first vertical and the fore-aft mode (docs/theory.md §13) */
        cli_json_num(&js, "Fz_spectrum_peak_Hz", cli_series_peak(ser, 0, 50.0, 150.0), 0);
        cli_json_num(&js, "spin_spectrum_peak_Hz", cli_series_peak(ser, 1, 10.0, 70.0), 0);
    }
    if (fi) {
        cli_json_num(&js, "fast_basis_vectors", fi->basis_vectors, 0);
        cli_json_num(&js, "fast_active_elements", fi->active_elements, 0);
        cli_json_num(&js, "fast_basis_build_s", fi->build_s, 0);
        cli_json_num(&js, "fast_from_cache", fi->from_cache, 0);
    }
    cli_json_stats(&js, stats, 1);
    return cli_summary_close(&js, a->out);
}

/* [MODEL] MODEL = 'FAST' in the tyre's property file */
static int tyre_says_fast(const rotyre_tyre *t)
{
    char buf[8192]; /* the head of the description: the source path, then the model */
    return rotyre_tyre_describe_json(t, buf, sizeof buf) > 0 && strstr(buf, "\"model\": \"FAST\"") != NULL;
}

static int run(roll_kind k, int argc, char **argv)
{
    const char *job = k == JOB_ROLL ? "roll" : k == JOB_CLEAT ? "cleat" : "poster";
    roll_args a;
    int pr = parse(k, argc, argv, &a);
    if (pr == 1) return 0; /* --help */
    if (pr) return pr;
    if (cli_outdir_prepare(job, a.out)) return 1;
    cli_interrupt_catch();
    rotyre_tyre *t = rotyre_tyre_new();
    rotyre_road *road = rotyre_road_new();
    cli_result res;
    cli_result_init(&res);
    cli_series ser;
    memset(&ser, 0, sizeof ser);
    ser.Fz_min = ser.Fz_max = ser.Fx_min = ser.Fx_max = NAN; /* null in the summary if no run */
    rotyre_run_stats stats;
    memset(&stats, 0, sizeof stats);
    char road_path[4200] = "";
    rotyre_fast *fast = NULL;
    rotyre_fast_info fi;
    int have_fi = 0;
    if (!t || !road) cli_result_fail(&res, ROTYRE_E_NOMEM, "out of memory");
    else if (!load_inputs(k, &a, t, road, road_path, sizeof road_path, &res) &&
             !cli_series_open(&ser, job, a.out, a.o.duration)) {
        ser.t_avg = 0.5 * a.o.duration;
        ser.keep = k == JOB_POSTER; /* the spectra need the whole record */
        if (a.model < 0) a.model = tyre_says_fast(t);
        if (a.model == 1) {
            fast = rotyre_fast_new();
            rotyre_fast_opts fo;
            rotyre_fast_opts_default(&fo);
            fo.load = a.o.load, fo.speed = a.o.speed, fo.cache_dir = a.fast_cache ? a.fast_cache : a.out;
            int st = fast ? rotyre_fast_build(fast, t, &fo) : ROTYRE_E_NOMEM;
            if (st == ROTYRE_WARNING) fprintf(stderr, "rotyre %s: %s\n", job, rotyre_warnings(fast));
            if (st >= 0 && rotyre_fast_get_info(fast, &fi) >= 0) {
                have_fi = 1;
                fprintf(stderr, "fast tyre: %d vectors, %d tread elements in contact's reach, %s in %.1f s (%s)\n",
                        fi.basis_vectors, fi.active_elements, fi.from_cache ? "read from the cache" : "built",
                        fi.load_s, rotyre_fast_cache_file(fast));
                st = rotyre_fast_roll_run(fast, road, &a.o, cli_series_sample, &ser, &stats);
            }
            cli_result_status(&res, st, fast ? rotyre_last_error(fast) : "out of memory");
        } else {
            const int st = rotyre_roll_run(t, road, &a.o, cli_series_sample, &ser, &stats);
            cli_result_status(&res, st, rotyre_last_error(t));
        }
        cli_series_finish(&ser, &res);
        cli_gnuplot(&res, job, a.out, "forces.gp",
                    "set terminal pngcairo size 900,700\nset output 'forces.png'\nset datafile separator ','\n"
                    "set multiplot layout 2,1\nset grid\nset xlabel 't [s]'\nset ylabel 'Fx [N]'\n"
                    "plot 'timeseries.csv' every ::1 using 1:2 with lines lw 2 title 'Fx'\n"
                    "set ylabel 'Fz [N]'\nplot 'timeseries.csv' every ::1 using 1:4 with lines lw 2 lc 2 title 'Fz'\n"
                    "unset multiplot\n");
    } else if (!cli_result_failed(&res)) { /* the CSV could not be created (printed) */
        char msg[4600];
        cli_file_error(&ser.csv, msg, sizeof msg);
        cli_result_fail(&res, ROTYRE_E_IO, "%s", msg);
        res.printed = 1;
    }
    cli_result_report(&res, job);
    const int summary_failed = write_summary(k, job, &a, &res, &ser, &stats, have_fi ? &fi : NULL);
    cli_series_free(&ser);
    if (cli_result_failed(&res)) {
        if (ser.n) fprintf(stderr, "(the %ld samples computed are in %s/timeseries.csv)\n", ser.n, a.out);
    } else if (!summary_failed) {
        printf("%ld samples, %ld steps, %.1f s wall for %.3f s simulated (%.1f x real time); results in %s/\n", ser.n,
               stats.steps, stats.wall_s, stats.simulated_s,
               stats.simulated_s > 0 ? stats.wall_s / stats.simulated_s : 0, a.out);
    }
    rotyre_fast_free(fast);
    rotyre_road_free(road);
    rotyre_tyre_free(t);
    return summary_failed && !cli_result_failed(&res) ? 1 : cli_result_exit(&res);
}

int job_roll(int argc, char **argv) { return run(JOB_ROLL, argc, argv); }
int job_cleat(int argc, char **argv) { return run(JOB_CLEAT, argc, argv); }
int job_poster(int argc, char **argv) { return run(JOB_POSTER, argc, argv); }
