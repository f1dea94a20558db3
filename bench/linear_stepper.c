/*
 * bench/linear_stepper: the cost of the STI's linear mode (docs/sti.md "Linear mode",
 * docs/theory.md §18.8) against the shell tyre's stepping, one core, 10 m/s over a 1 mm sine
 * road (0.5 m wavelength), fixed axle, free rim, host steps of --host-step s with one
 * differencing call and one acceptance each:
 *   linear   the steady state and the linearisation (once), the stepper's start (the LU of
 *            I - c A and the equilibrium's LU of A), wall seconds per simulated second
 *   shell    rotyre_sim over --shell-duration s (0: skipped), wall seconds per simulated second
 * Prints a table; --json one JSON object. Not a test.
 *   linear_stepper [--json] [--modal] [--tyre FILE.tir] [--duration S] [--host-step S] [--shell-duration S]
 * --modal: the stepper's modal integrator (modes to 350 Hz; their computation counts in the start).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "malloc_policy.h"
#include "rotyre/rotyre.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void wheel_at(double t, double v, double h, double spin, rotyre_wheel_state *k)
{
    memset(k, 0, sizeof *k);
    k->c[0] = v * t, k->c[2] = h;
    k->R[0] = k->R[4] = k->R[8] = 1.0;
    k->v[0] = v;
    k->spin = spin, k->rim_angle = spin * t;
}

/* one stepping API: the linear stepper's or the shell tyre's */
typedef struct stepper_ops {
    int (*advance)(void *s, double t, const rotyre_wheel_state *k, rotyre_wheel_output *o);
    int (*evaluate)(void *s, const rotyre_wheel_state *k, rotyre_wheel_output *o);
    int (*accept)(void *s);
} stepper_ops;

static int lin_advance(void *s, double t, const rotyre_wheel_state *k, rotyre_wheel_output *o)
{
    return rotyre_linear_stepper_advance(s, t, k, o);
}
static int lin_evaluate(void *s, const rotyre_wheel_state *k, rotyre_wheel_output *o)
{
    return rotyre_linear_stepper_evaluate(s, k, o);
}
static int lin_accept(void *s)
{
    return rotyre_linear_stepper_accept(s);
}
static int shell_advance(void *s, double t, const rotyre_wheel_state *k, rotyre_wheel_output *o)
{
    return rotyre_sim_advance(s, t, k, o);
}
static int shell_evaluate(void *s, const rotyre_wheel_state *k, rotyre_wheel_output *o)
{
    return rotyre_sim_evaluate(s, k, o);
}
static int shell_accept(void *s)
{
    return rotyre_sim_accept(s);
}

/* n host steps as a host makes them: advance, one differencing call (DIS(3) + 1 um), accept;
 * the Fz range into lo, hi. Returns the wall time, or -1 on a failure. */
static double drive(const stepper_ops *ops, void *sim, long n, double dt, double V, double h, double spin, double *lo,
                    double *hi)
{
    const double t0 = now();
    for (long i = 1; i <= n; ++i) {
        rotyre_wheel_state k, kp;
        rotyre_wheel_output o, od;
        wheel_at(i * dt, V, h, spin, &k);
        kp = k;
        kp.c[2] += 1e-6;
        if (ops->advance(sim, i * dt, &k, &o) < 0 || ops->evaluate(sim, &kp, &od) < 0 || ops->accept(sim) < 0) return -1;
        *lo = fmin(*lo, o.F[2]), *hi = fmax(*hi, o.F[2]);
    }
    return now() - t0;
}

int main(int argc, char **argv)
{
    rt_malloc_policy_for_programs(); /* base/malloc_policy.h */
    const char *tyre = ROTYRE_DEFAULT_TYRE;
    double duration = 1.0, host_step = 1e-3, shell_duration = 0.05;
    int json = 0, modal = 0;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "--modal")) modal = 1;
        else if (!strcmp(argv[i], "--tyre") && i + 1 < argc) tyre = argv[++i];
        else if (!strcmp(argv[i], "--duration") && i + 1 < argc) duration = atof(argv[++i]);
        else if (!strcmp(argv[i], "--host-step") && i + 1 < argc) host_step = atof(argv[++i]);
        else if (!strcmp(argv[i], "--shell-duration") && i + 1 < argc) shell_duration = atof(argv[++i]);
        else {
            fprintf(stderr, "usage: linear_stepper [--json] [--modal] [--tyre FILE.tir] [--duration S] [--host-step S] "
                            "[--shell-duration S]\n");
            return 2;
        }
    }
    const double V = 10.0, load = 4000.0;
    char road_path[] = "/tmp/rotyre_bench_linear_stepper_XXXXXX";
    const int fd = mkstemp(road_path);
    FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!f) {
        fprintf(stderr, "linear_stepper: cannot write a road file\n");
        return 1;
    }
    fprintf(f, "[MDI_HEADER]\nFILE_TYPE = 'rdf'\nFILE_VERSION = 5.00\nFILE_FORMAT = 'ASCII'\n[UNITS]\nLENGTH = 'meter'\n"
               "FORCE = 'newton'\nANGLE = 'radian'\nMASS = 'kg'\nTIME = 'second'\n[MODEL]\nMETHOD = '2D'\n"
               "ROAD_TYPE = 'SINE'\n[PARAMETERS]\nAMPLITUDE = 0.001\nWAVE_LENGTH = 0.5\nSTART = 0.5\n"
               "LENGTH = 1000.0\nPHASE = 0.0\n");
    fclose(f);
    rotyre_tyre *t = rotyre_tyre_new();
    rotyre_road *road = rotyre_road_new();
    rotyre_linear *m = rotyre_linear_new();
    rotyre_linear_stepper *ls = rotyre_linear_stepper_new();
    int st = rotyre_tyre_load(t, tyre) < 0 || rotyre_road_load(road, road_path) < 0;
    remove(road_path);
    if (st) {
        fprintf(stderr, "linear_stepper: %s\n", rotyre_last_error(t));
        return 1;
    }
    double t0 = now();
    rotyre_linearise_opts lo = {.load = load, .speed = V, .patch_nx = -1, .patch_ny = -1};
    if (rotyre_linearise(m, t, &lo) < 0) {
        fprintf(stderr, "linear_stepper: %s\n", rotyre_last_error(m));
        return 1;
    }
    const double w_lin = now() - t0;
    rotyre_linear_info in;
    rotyre_linear_get_info(m, &in);
    const double h = in.axle_height, spin = V / in.rolling_radius;
    rotyre_wheel_state k;
    rotyre_wheel_output o;
    wheel_at(0, V, h, spin, &k);
    t0 = now();
    const rotyre_linsim_opts so = {modal ? ROTYRE_TF_MODAL : ROTYRE_TF_EXACT, 1e-4, 0, 0};
    if (rotyre_linear_stepper_start(ls, m, road, 0.0, &k, &so, &o) < 0) {
        fprintf(stderr, "linear_stepper: %s\n", rotyre_last_error(ls));
        return 1;
    }
    const double w_start = now() - t0;
    const long n = lround(duration / host_step);
    double fz_lo = INFINITY, fz_hi = -INFINITY;
    const stepper_ops lin_ops = {lin_advance, lin_evaluate, lin_accept};
    const double w_lin_steps = drive(&lin_ops, ls, n, host_step, V, h, spin, &fz_lo, &fz_hi);
    if (w_lin_steps < 0) {
        fprintf(stderr, "linear_stepper: %s\n", rotyre_last_error(ls));
        return 1;
    }
    /* the shell tyre on the same path */
    double w_shell = NAN;
    if (shell_duration > 0) {
        rotyre_sim *sim = rotyre_sim_new();
        wheel_at(0, V, h, spin, &k);
        const stepper_ops shell_ops = {shell_advance, shell_evaluate, shell_accept};
        double slo = INFINITY, shi = -INFINITY;
        const double w = rotyre_sim_start(sim, t, road, 0.0, &k, 1, &o) < 0
                             ? -1
                             : drive(&shell_ops, sim, lround(shell_duration / host_step), host_step, V, h, spin, &slo, &shi);
        if (w < 0) fprintf(stderr, "linear_stepper (shell): %s\n", rotyre_last_error(sim));
        else w_shell = w / shell_duration;
        rotyre_sim_free(sim);
    }
    const double per_s = w_lin_steps / duration;
    if (json) {
        printf("{\"tyre\": \"%s\", \"integrator\": \"%s\", \"states\": %d, \"host_step_s\": %g, \"duration_s\": %g, \"wall_linearise_s\": %.3f, "
               "\"wall_stepper_start_s\": %.3f, \"linear_wall_s_per_sim_s\": %.4g, \"shell_wall_s_per_sim_s\": %.4g, "
               "\"linear_Fz_swing_N\": %.2f}\n",
               tyre, modal ? "modal" : "implicit", in.nx, host_step, duration, w_lin, w_start, per_s, w_shell,
               fz_hi - fz_lo);
    } else {
        printf("STI linear mode vs shell tyre: %s, %d states, 10 m/s on a 1 mm sine, host steps %g s\n", tyre, in.nx,
               host_step);
        printf("  %-46s %10.2f s\n", "linearise (steady state + matrices), once", w_lin);
        printf("  %-46s %10.2f s\n", modal ? "stepper start (modes to 350 Hz, residual)" : "stepper start (LU of I - cA, equilibrium)",
               w_start);
        printf("  %-46s %10.4g s/s  (%g s, Fz swing %.1f N)\n", "linear mode: wall per simulated second", per_s, duration,
               fz_hi - fz_lo);
        if (shell_duration > 0)
            printf("  %-46s %10.4g s/s  (%g s)\n", "shell tyre: wall per simulated second", w_shell, shell_duration);
    }
    rotyre_linear_stepper_free(ls);
    rotyre_linear_free(m);
    rotyre_road_free(road);
    rotyre_tyre_free(t);
    return 0;
}
