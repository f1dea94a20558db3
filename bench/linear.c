/*
 * bench/linear: the NVH route of the linear tyre end to end (issue 22, docs/theory.md §15-§17),
 * at a load and speed on a flat road, one core unless said:
 *   static          inflation and the static preload (core/static_solve.c)
 *   steady          steady free rolling from the preload (bordered Newton, velocities eliminated)
 *   next speed      the sweep's next point, +5 m/s from the steady state
 *   linearise       A, B, B', C, D, D' (rim 6, ground 6, 9 x 5 patch heights; spindle 6)
 *   modes           all modes of A in 0-350 Hz (ARPACK shift-invert)
 *   exact G         at 100 frequencies in 5-350 Hz, one complex LU each, on --jobs threads
 *   reduced G       build (modal: left eigenvectors of A^T at the modes' shifts by transposed
 *                   solves of their kept factorisations, as the product does; --left-transposed
 *                   from a band search on A^T of their own, --left-inverse by inverse iteration,
 *                   one LU per mode; dynamic residual K = 8 to 350 Hz) and
 *                   evaluation at 1000 frequencies; its largest error against exact G over the
 *                   100 frequencies, every input, per output of that output's peak
 *   linsim          the reduced time-domain model of rotyre linsim --method modal and the STI
 *                   linear mode (rt_linear_modal_linsim: its build, then 5 s at 10 kHz, ground_z)
 *   campbell        (--campbell) `rotyre campbell --jobs N` (worker processes): steady state
 *                   (each speed from the preload), linear model and modes in 1-350 Hz at 0, 5,
 *                   ..., 40 m/s; with --coarse rotyre_campbell_run on --jobs threads
 * Peak memory: the process's resident peak after each figure. Prints a table; --json one JSON
 * object. Not a test.
 *   linear [--json] [--tyre FILE.tir] [--load N] [--speed V] [--jobs N] [--coarse] [--campbell]
 *          [--left-transposed | --left-inverse] [--residual-points K (8)] [--system-malloc]
 * (--system-malloc: glibc's default allocator policy instead of the programs' one,
 * base/malloc_policy.h, for the before/after of that policy in one session)
 */
#include <complex.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <sys/wait.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "malloc_policy.h"
#include "eig_band.h"
#include "linearise.h"
#include "linear_handle.h"
#include "linsim.h"
#include "rotyre/rotyre.h"
#include "steady_rolling.h"
#include "transfer.h"
#include "tyre_internal.h"

#define NF_EXACT 100
#define NF_REDUCED 1000
#define MODE_CAP 1500

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double peak_mb(void)
{
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    return (double)u.ru_maxrss / 1024.0;
}

typedef struct figure {
    const char *key, *what, *target;
    double s, mb;
    int done;
} figure;

enum { F_STATIC, F_STEADY, F_LIN, F_MODES, F_EXACT, F_RBUILD, F_REVAL, F_LSBUILD, F_LINSIM, F_NEXT, F_CAMPBELL, F_N };

static figure fig[F_N] = {
    {"static_s", "static preload (inflation, 4000 N)", "<= 8 s", 0, 0, 0},
    {"steady_s", "steady free rolling from the preload", "<= 10 s", 0, 0, 0},
    {"linearise_s", "linearisation (9 x 5 patch)", "<= 2 s", 0, 0, 0},
    {"modes_s", "modes 0-350 Hz", "<= 5 s", 0, 0, 0},
    {"exact_G_100_s", "exact G, 100 frequencies", "<= 100 s on 2 cores", 0, 0, 0},
    {"reduced_G_build_s", "reduced G build", "<= 10 s", 0, 0, 0},
    {"reduced_G_1000_s", "reduced G, 1000 frequencies", "<= 0.1 s", 0, 0, 0},
    {"linsim_build_s", "reduced model build (linsim, STI)", "-", 0, 0, 0},
    {"linsim_5s_s", "reduced model 5 s at 10 kHz", "<= 0.5 s", 0, 0, 0},
    {"steady_next_speed_s", "next speed of a sweep (+5 m/s)", "<= 3 s", 0, 0, 0},
    {"campbell_9_s", "Campbell 0-40 m/s, 9 speeds", "<= 60 s on 2 cores", 0, 0, 0},
};

static void record(int k, double t0)
{
    fig[k].s = now() - t0, fig[k].mb = peak_mb(), fig[k].done = 1;
}

/* the tyre of the file, on the coarse interface-test mesh (tests/test_mesh.h) when asked */
static rotyre_tyre *load_tyre(const char *path, int coarse, rt_err *e)
{
    rotyre_tyre *t = rotyre_tyre_new();
    if (!t) return NULL;
    if (rotyre_tyre_load(t, path) < 0) {
        rt_err_set(e, ROTYRE_E_ARG, "%s", rotyre_last_error(t));
        rotyre_tyre_free(t);
        return NULL;
    }
    if (coarse) {
        t->p.nc = 24, t->p.nl_bead = 1, t->p.nl_sidewall = 2, t->p.nl_shoulder = 1, t->p.nl_crown = 4;
        if (rt_tyre_rederive(t)) {
            rotyre_tyre_free(t);
            return NULL;
        }
    }
    return t;
}

/* ---- Campbell: the product's `rotyre campbell --jobs` (worker processes), 1-350 Hz; with
 * --coarse (a mesh made in memory) rotyre_campbell_run on `jobs` threads --------------------- */
#ifdef ROTYRE_CLI
extern char **environ;

static int campbell_cli(const char *tyre, double load, int jobs, int *modes, rt_err *e)
{
    char dir[] = "/tmp/rotyre-bench-campbell-XXXXXX";
    if (!mkdtemp(dir)) return rt_err_set(e, ROTYRE_E_IO, "campbell: no temporary folder");
    char ld[64], jb[16], log[64], csv[96];
    snprintf(ld, sizeof ld, "%.17g", load), snprintf(jb, sizeof jb, "%d", jobs);
    snprintf(log, sizeof log, "%s/log.txt", dir), snprintf(csv, sizeof csv, "%s/campbell.csv", dir);
    char *argv[] = {(char *)ROTYRE_CLI, "campbell", "--tyre", (char *)tyre, "--load", ld, "--speeds",
                    "0,5,10,15,20,25,30,35,40", "--fmin", "1", "--fmax", "350", "--jobs", jb, "--out", dir, NULL};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid;
    int status = -1;
    const int sp = posix_spawn(&pid, ROTYRE_CLI, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (sp == 0) waitpid(pid, &status, 0);
    if (sp || !WIFEXITED(status) || WEXITSTATUS(status))
        return rt_err_set(e, ROTYRE_E_SOLVER, "campbell: %s failed (see %s)", ROTYRE_CLI, log);
    FILE *f = fopen(csv, "r");
    int lines = 0;
    for (int c; f && (c = fgetc(f)) != EOF;) lines += c == '\n';
    if (f) fclose(f);
    *modes = lines > 0 ? lines - 1 : 0; /* less the header */
    return ROTYRE_OK;
}
#endif

static int campbell(const char *tyre, int coarse, double load, int jobs, int *modes, rt_err *e)
{
#ifdef ROTYRE_CLI
    if (!coarse) return campbell_cli(tyre, load, jobs, modes, e);
#endif
    const double speeds[9] = {0, 5, 10, 15, 20, 25, 30, 35, 40};
    rotyre_tyre *t = load_tyre(tyre, coarse, e);
    if (!t) return ROTYRE_E_ARG;
    rotyre_modes_opts o = {0, 1.0, 350.0, 0, load, 0, 0, NULL, jobs};
    rotyre_modes_result res[9];
    const int st = rotyre_campbell_run(t, &o, speeds, 9, res);
    *modes = 0;
    for (int k = 0; !st && k < 9; ++k) *modes += res[k].n;
    if (st) rt_err_set(e, st, "%s", rotyre_last_error(t));
    rotyre_tyre_free(t);
    return st;
}

int main(int argc, char **argv)
{
    /* the programs' allocator policy (base/malloc_policy.h); --system-malloc measures without */
    int system_malloc = 0;
    for (int i = 1; i < argc; ++i) system_malloc |= !strcmp(argv[i], "--system-malloc");
    if (!system_malloc) rt_malloc_policy_for_programs();
    const char *tyre = ROTYRE_DEFAULT_TYRE;
    double load = 4000, speed = 20;
    int json = 0, coarse = 0, jobs = 2, do_campbell = 0, left = 0; /* 0 kept shifts, 1 own A^T search, 2 inverse */
    int res_points = 8; /* the dynamic residual's nodes, as rotyre tf --method modal */
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "--coarse")) coarse = 1;
        else if (!strcmp(argv[i], "--campbell")) do_campbell = 1;
        else if (!strcmp(argv[i], "--left-transposed")) left = 1;
        else if (!strcmp(argv[i], "--left-inverse")) left = 2;
        else if (!strcmp(argv[i], "--residual-points") && i + 1 < argc) res_points = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--system-malloc")) continue;
        else if (!strcmp(argv[i], "--tyre") && i + 1 < argc) tyre = argv[++i];
        else if (!strcmp(argv[i], "--load") && i + 1 < argc) load = atof(argv[++i]);
        else if (!strcmp(argv[i], "--speed") && i + 1 < argc) speed = atof(argv[++i]);
        else if (!strcmp(argv[i], "--jobs") && i + 1 < argc) jobs = atoi(argv[++i]);
        else {
            fprintf(stderr, "usage: linear [--json] [--tyre FILE.tir] [--load N] [--speed V] [--jobs N] [--coarse] "
                            "[--campbell] [--left-transposed | --left-inverse] [--residual-points K] [--system-malloc]\n");
            return 2;
        }
    }
    if (jobs < 1 || jobs > 16) jobs = 2;
    rt_err e = {{0}};
    rotyre_tyre *t = load_tyre(tyre, coarse, &e);
    if (!t) {
        fprintf(stderr, "linear: %s\n", e.msg);
        return 1;
    }
    /* static preload, steady rolling */
    double t0 = now();
    rt_rolling R;
    int st = rt_rolling_init(&R, t, NULL, &e);
    if (!st) st = rt_rolling_preload(&R, load, &e);
    record(F_STATIC, t0);
    if (st) {
        fprintf(stderr, "linear: static preload: %s\n", e.msg);
        return 1;
    }
    t0 = now();
    rt_rolling_opts ro = {speed, load, 0, 0};
    st = rt_rolling_solve(&R, &ro, &e);
    record(F_STEADY, t0);
    if (st) {
        fprintf(stderr, "linear: steady state: %s\n", e.msg);
        return 1;
    }
    const int steady_newton = R.newton, steady_fact = R.factorisations;
    const double residual = R.residual, spin = R.omega0, rrc = R.rolling_resistance;
    /* linearisation */
    rt_lin_opts lo = {.rim = RT_LIN_RIM_FREE, .patch_nx = 9, .patch_ny = 5};
    rt_linear L;
    t0 = now();
    st = rt_linearise(&R.E, R.y, &lo, &L, &e);
    record(F_LIN, t0);
    if (st) {
        fprintf(stderr, "linear: linearise: %s\n", e.msg);
        return 1;
    }
    const rt_lti *s = &L.sys;
    const int n = s->nx;
    /* modes */
    rt_sparse As = {n, s->A.p, s->A.i, s->A.x};
    rt_eig_opts eo = {.fmin_hz = 0, .fmax_hz = 350, .max_modes = MODE_CAP, .max_decay = 0.15 * 2 * M_PI * 350};
    double complex *lam = malloc(MODE_CAP * sizeof *lam), *V = malloc((size_t)MODE_CAP * n * sizeof *V);
    int nm = 0;
    rt_eig_stats es;
    memset(&es, 0, sizeof es);
    t0 = now();
    rt_eig_kept *kept = NULL;
    st = rt_eig_band_kept(&As, &eo, &nm, lam, V, &es, &kept, &e);
    record(F_MODES, t0);
    if (st) fprintf(stderr, "linear: modes: %s\n", e.msg);
    /* exact G at 100 frequencies on `jobs` threads */
    const size_t blk = (size_t)s->ny * s->nu;
    double fe[NF_EXACT], *fr = malloc(NF_REDUCED * sizeof *fr);
    for (int k = 0; k < NF_EXACT; ++k) fe[k] = 5.0 + 345.0 * k / (NF_EXACT - 1);
    for (int k = 0; k < NF_REDUCED; ++k) fr[k] = 0.5 + 349.5 * k / (NF_REDUCED - 1);
    double complex *Ge = malloc(NF_EXACT * blk * sizeof *Ge), *Gr = malloc(NF_REDUCED * blk * sizeof *Gr);
    double complex *Gc = malloc(NF_EXACT * blk * sizeof *Gc);
    rt_tf_stats ts;
    memset(&ts, 0, sizeof ts);
    t0 = now();
    const int st_ex = rt_tf_exact_run_jobs(s, NF_EXACT, fe, RT_TF_SIDE_AUTO, jobs, Ge, &ts, &e);
    record(F_EXACT, t0);
    if (st_ex) fprintf(stderr, "linear: exact G: %s\n", e.msg);
    /* reduced G: the modal model with its dynamic residual */
    rt_tf_modal m;
    memset(&m, 0, sizeof m);
    double complex *W = malloc((size_t)MODE_CAP * n * sizeof *W);
    int st_r = st || !W;
    double max_err = NAN, left_s = NAN;
    if (!st_r) {
        rt_tf_modal_opts mo = {.residual_points = res_points, .residual_fmax_hz = 350, .jobs = jobs};
        t0 = now();
        /* the left eigenvectors as the product takes them: A^T at the modes' kept shifts (no
         * factorisation); --left-transposed: a band search on A^T of their own; --left-inverse:
         * inverse iteration, one LU per mode (rt_tf_left_vectors) */
        if (left < 2) {
            rt_eig_stats ls;
            st_r = rt_eig_left_vectors(&As, &eo, left ? NULL : kept, nm, lam, W, &ls, &e);
            if (!st_r) st_r = rt_tf_left_biorthonormalise(s, nm, lam, V, W, &mo, NULL, &e);
        } else {
            st_r = rt_tf_left_vectors(s, nm, lam, V, W, &mo, NULL, &e);
        }
        rt_eig_kept_free(kept), kept = NULL;
        left_s = now() - t0;
        if (!st_r) st_r = rt_tf_modal_build(&m, s, nm, lam, V, W, &mo, &e);
        record(F_RBUILD, t0);
        if (!st_r) {
            t0 = now();
            st_r = rt_tf_modal_eval(&m, NF_REDUCED, fr, Gr, &e);
            record(F_REVAL, t0);
        }
        if (!st_r) st_r = rt_tf_modal_eval(&m, NF_EXACT, fe, Gc, &e);
        if (st_r) fprintf(stderr, "linear: reduced G: %s\n", e.msg);
    }
    if (!st_ex && !st_r) {
        max_err = 0;
        for (int o = 0; o < s->ny; ++o) {
            double peak = 0, d = 0;
            for (int k = 0; k < NF_EXACT; ++k)
                for (int j = 0; j < s->nu; ++j) {
                    const size_t q = (size_t)k * blk + (size_t)j * s->ny + o;
                    peak = fmax(peak, cabs(Ge[q])), d = fmax(d, cabs(Gc[q] - Ge[q]));
                }
            if (peak > 0) max_err = fmax(max_err, d / peak);
        }
    }
    /* linsim: the reduced model, 5 s at 10 kHz, ground_z a sum of sines (deterministic) */
    const int gz = RT_LIN_NRIM + 2;
    const double h = 1e-4;
    const int64_t ns = 50000;
    double *u = calloc((size_t)ns * s->nu, sizeof *u), *y = malloc((size_t)ns * s->ny * sizeof *y);
    for (int64_t k = 0; k < ns; ++k) {
        double z = 0;
        for (int q = 1; q <= 50; ++q) z += 1e-5 * sin(2 * M_PI * 6.0 * q * k * h + q * q) / sqrt(q);
        u[(size_t)k * s->nu + gz] = z;
    }
    if (!st) {
        /* the product's reduced time-domain model (rotyre linsim --method modal, the STI linear
         * mode): its own modes, left vectors and residual with poles, then 5 s of steps */
        rt_linsim *sim = NULL;
        const rotyre_linsim_opts lso = {ROTYRE_TF_MODAL, h, 0, 0};
        t0 = now();
        int st_s = rt_linear_modal_linsim(s, &lso, &sim, NULL, &e);
        record(F_LSBUILD, t0);
        t0 = now();
        if (!st_s) st_s = rt_linsim_run(sim, ns, u, y, &e);
        record(F_LINSIM, t0);
        if (st_s) fprintf(stderr, "linear: modal linsim: %s\n", e.msg), fig[F_LINSIM].done = fig[F_LSBUILD].done = 0;
        rt_linsim_free(sim);
    }
    /* the sweep's next speed */
    t0 = now();
    rt_rolling_opts rn = {speed + 5, load, 0, 0};
    const int st_n = rt_rolling_solve(&R, &rn, &e);
    record(F_NEXT, t0);
    if (st_n) fprintf(stderr, "linear: next speed: %s\n", e.msg), fig[F_NEXT].done = 0;
    int camp_modes = 0;
    if (do_campbell) {
        t0 = now();
        const int st_c = campbell(tyre, coarse, load, jobs, &camp_modes, &e);
        record(F_CAMPBELL, t0);
        if (st_c) fprintf(stderr, "linear: campbell: %s\n", e.msg), fig[F_CAMPBELL].done = 0;
    }
    const double peak = peak_mb();
    if (json) {
        printf("{\"mesh\": \"%s\", \"states\": %d, \"inputs\": %d, \"speed_mps\": %g, \"load_N\": %g, \"jobs\": %d, "
               "\"steady_newton\": %d, \"steady_factorisations\": %d, \"steady_residual\": %.3g, \"spin_radps\": %.9g, "
               "\"rolling_resistance\": %.6g, \"modes\": %d, \"mode_shifts\": %d, \"mode_solves\": %ld, "
               "\"exact_G_lu_entries\": %.4g",
               coarse ? "coarse" : "shipped", n, s->nu, speed, load, jobs, steady_newton, steady_fact, residual, spin,
               rrc, nm, es.shifts, es.op_applies, ts.lu_nnz);
        for (int k = 0; k < F_N; ++k)
            if (fig[k].done) printf(", \"%s\": %.4g, \"%.*s_peak_MB\": %.0f", fig[k].key, fig[k].s,
                                    (int)strlen(fig[k].key) - 2, fig[k].key, fig[k].mb);
        printf(", \"reduced_G_max_error\": %.3g, \"peak_memory_MB\": %.0f}\n", max_err, peak);
    } else {
        printf("linear model, %s mesh, %g N at %g m/s: %d states, %d inputs, %d outputs; %d job(s)\n",
               coarse ? "coarse" : "shipped", load, speed, n, s->nu, s->ny, jobs);
        printf("  steady: residual %.2g, spin %.6f rad/s, RRC %.5f, %d Newton, %d factorisations\n", residual, spin, rrc,
               steady_newton, steady_fact);
        printf("  %-40s %10s %9s  %s\n", "figure", "wall [s]", "peak MB", "target");
        for (int k = 0; k < F_N; ++k) {
            if (!fig[k].done) {
                printf("  %-40s %10s %9s  %s\n", fig[k].what, "-", "-", fig[k].target);
                continue;
            }
            printf("  %-40s %10.3f %9.0f  %s\n", fig[k].what, fig[k].s, fig[k].mb, fig[k].target);
        }
        printf("  modes: %d in 0-350 Hz from %d shifts (%d LUs, %ld solves, %d restarts, nev up to %d, residual "
               "%.2g); exact G: %d LUs of %.3g entries, %.1f s in them, %.1f s in the solves (thread seconds)\n",
               nm, es.shifts, es.factorisations, es.op_applies, es.arpack_iters, es.nev_max, es.max_residual,
               ts.factorisations, ts.lu_nnz, ts.seconds_factor, ts.seconds_solve);
        printf("  reduced G build: left eigenvectors %.2f s, modal build %.2f s (%d complex LUs: the dynamic residual)\n",
               left_s, m.seconds, m.factorisations);
        printf("  reduced G against exact, 100 frequencies 5-350 Hz, every input: largest error %.3g of an output's "
               "peak (target <= 0.01); left eigenvectors %s\n", max_err,
               left == 0   ? "of A^T at the modes' kept shifts"
               : left == 1 ? "from a band search on A^T"
                           : "by inverse iteration (one LU per mode)");
        if (do_campbell) printf("  campbell: %d modes in all\n", camp_modes);
        printf("  peak memory %.0f MB (target <= 4096)\n", peak);
    }
    rt_eig_kept_free(kept);
    free(lam), free(V), free(W), free(fr), free(Ge), free(Gr), free(Gc), free(u), free(y);
    rt_tf_modal_free(&m);
    rt_linear_free(&L);
    rt_rolling_free(&R);
    rotyre_tyre_free(t);
    return 0;
}
