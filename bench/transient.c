/*
 * bench/transient: speed of the nonlinear transient on one core for the default mesh.
 *   cleat   the paper's 4 mm x 200 mm trapeze at 10 m/s, 4000 N, free rim
 *   poster  pink-noise poster (+-1 mm), standing, output at 10 kHz
 * Prints wall seconds per simulated second of the transient (the inflation and static
 * preload before it are reported apart: they are done once per run, not per simulated
 * second), steps, Jacobian set-ups, rhs evaluations, GMRES iterations and failures, the mean
 * step and the state blocks that set it, and the peak memory; --json prints one
 * JSON object. The poster's signal is pink noise 5-500 Hz of peak 1 mm (cli/poster_signal.c, seed
 * 1, what `rotyre poster --signal pink` uses). --poster-duration S shortens the shell's poster
 * run (default 1 s); the fast model's poster is --fast-poster-duration S (default 1 s, the
 * issue's figure); --tyre FILE selects another property file.
 * The fast model (issue 24, docs/theory.md §19) runs the same two events after the shell: its
 * basis build and operating points are reported apart (once per tyre, per operating point),
 * its wall s per simulated s beside the shell's and their ratio; --json adds "fast" with
 * "cleat", "poster" and "basis_build_s" (and the rolling basis's, which has the transport's
 * shapes as a rolling fast tyre's has, theory §19.3). Its poster stands on a fixed rim (the shell's rim is
 * free; Fz does not see the rim's rotation standing); its cleat starts from the steady free
 * rolling at 10 m/s instead of the shell's 0.05 s settling from the static preload.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "fast_model.h"
#include "malloc_policy.h"
#include "poster_signal.h"
#include "rig.h"
#include "rotyre/rotyre.h"
#include "steady_rolling.h"
#include "tyre_internal.h"
#include "wall_clock.h"

#ifndef ROTYRE_SOURCE_DIR
#define ROTYRE_SOURCE_DIR "."
#endif

typedef struct result {
    const char *name;
    rotyre_run_stats st;
    int status;
    char msg[512];
} result;

static double peak_mb(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss / 1024.0;
}

/* Wall time per simulated second if every step took one residual and one reduced solve at
 * this run's mean costs and step count: the floor of any Newton-type implicit step (§9.5). */
static double floor_per_simulated_s(const rotyre_run_stats *st)
{
    if (st->simulated_s <= 0 || !st->residual_calls || !st->linear_solves) return 0.0;
    const double per_step = st->wall_residual_s / st->residual_calls + st->wall_solve_s / st->linear_solves;
    return st->steps / st->simulated_s * per_step;
}

static void run(result *r, const char *tyre_file, rotyre_road *road, const rotyre_roll_opts *o)
{
    rotyre_tyre *t = rotyre_tyre_new();
    r->status = rotyre_tyre_load(t, tyre_file);
    if (r->status >= 0) r->status = rotyre_roll_run(t, road, o, NULL, NULL, &r->st);
    snprintf(r->msg, sizeof r->msg, "%s", r->status < 0 ? rotyre_last_error(t) : "");
    rotyre_tyre_free(t);
}

/* the fast model's figures of one event */
typedef struct fast_result {
    int status;
    double op_s;       /* its operating point: steady state and projection [s] */
    double wall_s, simulated_s;
    long steps, iterations, refreshes;
    int states;
} fast_result;

typedef struct fast_results {
    int status;
    char msg[512];
    double preload_s, basis_build_s, rolling_basis_build_s;
    int basis, active, rolling_basis; /* the standing basis (poster) and the rolling one (cleat, with the transport's shapes) */
    fast_result cleat, poster;
} fast_results;

/* step F from its time for T simulated seconds at its step */
static int fast_run(rt_fast_model *F, double T, fast_result *r, rt_err *e)
{
    const double w0 = rt_wall_seconds(), t0 = F->t;
    const long n = (long)(T / F->h + 0.5);
    int st = ROTYRE_OK;
    for (long k = 0; k < n && !st; ++k) st = rt_fast_model_step(F, e);
    r->wall_s = rt_wall_seconds() - w0;
    r->simulated_s = F->t - t0;
    r->steps = F->steps, r->iterations = F->iterations, r->refreshes = F->refreshes;
    r->states = F->O->N + 2 * F->B->nact;
    return r->status = st;
}

/* the fast model on the shell's two events: the basis standing at 4000 N, the poster on it, the
 * steady free rolling at 10 m/s and the cleat 4 x 200 mm (leading edge at 1.0 m, the carrier at
 * x = 0, the road moving at -10 m/s: at tau = 0.1 s the axle is over road x = 1.0 m) */
static void fast_runs(fast_results *R, const char *tyre_file, rotyre_road *poster, rotyre_road *cleat, double poster_T)
{
    memset(R, 0, sizeof *R);
    rt_err e = {{0}};
    rotyre_tyre *t = rotyre_tyre_new();
    rotyre_road *flat = rotyre_road_new();
    rt_rig rig;
    rt_fast_basis B;
    rt_fast_op O;
    rt_rolling Rr;
    memset(&rig, 0, sizeof rig), memset(&B, 0, sizeof B), memset(&O, 0, sizeof O), memset(&Rr, 0, sizeof Rr);
    int st = rotyre_tyre_load(t, tyre_file) < 0 ? ROTYRE_E_ARG : ROTYRE_OK;
    if (st) snprintf(e.msg, sizeof e.msg, "%.500s", rotyre_last_error(t));
    double w0 = rt_wall_seconds();
    if (!st) st = rt_fast_rig_preload(&rig, t, (const rt_road *)flat, 4000.0, &e);
    R->preload_s = rt_wall_seconds() - w0;
    rt_fast_opts fo;
    rt_fast_opts_default(&fo);
    if (!st) st = rt_fast_basis_build(&rig, &fo, &B, &e);
    R->basis_build_s = B.build_s, R->basis = B.m, R->active = B.nact;
    /* poster: standing */
    rt_fast_model F;
    memset(&F, 0, sizeof F);
    w0 = rt_wall_seconds();
    if (!st) st = rt_fast_op_standing(&O, &B, &rig, &e);
    R->poster.op_s = rt_wall_seconds() - w0;
    if (!st) st = rt_fast_model_init(&F, &O, &rig.md, (const rt_road *)poster, 0.0, 1e-4, &e);
    if (!st) st = fast_run(&F, poster_T, &R->poster, &e);
    rt_fast_model_free(&F);
    rt_fast_op_free(&O);
    /* cleat: rolling at 10 m/s, from tau = 0.05 s (0.05 s before the shell's t = 0) for 0.15 s, on
     * the basis a rolling fast tyre is built with (the transport's shapes too, theory §19.3) */
    rt_fast_basis_free(&B);
    fo.transport_shapes = 1;
    if (!st) st = rt_fast_basis_build(&rig, &fo, &B, &e);
    R->rolling_basis_build_s = B.build_s, R->rolling_basis = B.m;
    w0 = rt_wall_seconds();
    if (!st) st = rt_rolling_init(&Rr, t, NULL, &e);
    rt_rolling_opts ro = {10.0, 4000.0, 0, 0};
    if (!st) st = rt_rolling_solve(&Rr, &ro, &e);
    if (!st) st = rt_fast_op_rolling(&O, &B, &Rr, &e);
    R->cleat.op_s = rt_wall_seconds() - w0;
    if (!st) st = rt_fast_model_init(&F, &O, &Rr.rig.md, (const rt_road *)cleat, 0.0, 1e-4, &e);
    if (!st) st = fast_run(&F, 0.15, &R->cleat, &e);
    rt_fast_model_free(&F);
    rt_fast_op_free(&O);
    rt_rolling_free(&Rr);
    rt_fast_basis_free(&B);
    rt_rig_free(&rig);
    rotyre_road_free(flat);
    rotyre_tyre_free(t);
    R->status = st;
    snprintf(R->msg, sizeof R->msg, "%.500s", st ? e.msg : "");
}

int main(int argc, char **argv)
{
    rt_malloc_policy_for_programs(); /* base/malloc_policy.h */
    int json = 0;
    double poster_T = 1.0, fast_poster_T = 1.0;
    const char *tyre = ROTYRE_SOURCE_DIR "/data/tyres/205_55R16.tir";
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "--poster-duration") && i + 1 < argc) poster_T = atof(argv[++i]);
        else if (!strcmp(argv[i], "--fast-poster-duration") && i + 1 < argc) fast_poster_T = atof(argv[++i]);
        else if (!strcmp(argv[i], "--tyre") && i + 1 < argc) tyre = argv[++i];
        else {
            fprintf(stderr, "usage: bench/transient [--json] [--poster-duration S] [--fast-poster-duration S] [--tyre FILE]\n");
            return 2;
        }
    }
    result res[2] = {{"cleat 10 m/s", {0}, 0, ""}, {"poster pink 10 kHz", {0}, 0, ""}};
    /* cleat: leading edge at x = 0.5 m, 0.05 s settling, 0.1 s over and after the cleat */
    rotyre_road *road = rotyre_road_new();
    if (rotyre_road_load(road, ROTYRE_SOURCE_DIR "/data/roads/cleat_4x200.rdf") < 0) {
        fprintf(stderr, "%s\n", rotyre_last_error(road));
        return 1;
    }
    rotyre_roll_opts o = {0};
    o.speed = 10, o.load = 4000, o.x0 = 0.45, o.duration = 0.1, o.rate = 10000, o.free_rim = 1, o.settle = 0.05;
    run(&res[0], tyre, road, &o);
    rotyre_road *cleat_road = road;
    /* poster: pink noise 5-500 Hz, peak 1 mm, flat road on the moving ground body (long enough for
     * both models' runs) */
    road = rotyre_road_new();
    const signal_opts so = {SIG_PINK, 1e-3, 0, 5, 500, 0, 10000, fmax(poster_T, fast_poster_T), 1};
    int n = 0;
    double *z = poster_signal(&so, &n);
    if (!z || rotyre_road_ground_signal(road, 0.0, 1e-4, z, n) < 0) {
        fprintf(stderr, "bench/transient: the poster's signal\n");
        return 1;
    }
    free(z);
    memset(&o, 0, sizeof o);
    o.speed = 0, o.load = 4000, o.duration = poster_T, o.rate = 10000, o.free_rim = 1, o.settle = 0.0;
    run(&res[1], tyre, road, &o);
    const double mem = peak_mb();
    fast_results fr;
    fast_runs(&fr, tyre, road, cleat_road, fast_poster_T);
    rotyre_road_free(road);
    rotyre_road_free(cleat_road);
    const double shell_ws[2] = {res[0].st.simulated_s > 0 ? (res[0].st.wall_s - res[0].st.preload_wall_s) / res[0].st.simulated_s : 0.0,
                                res[1].st.simulated_s > 0 ? (res[1].st.wall_s - res[1].st.preload_wall_s) / res[1].st.simulated_s : 0.0};
    const fast_result *fe[2] = {&fr.cleat, &fr.poster};
    if (json) {
        printf("{");
        for (int i = 0; i < 2; ++i) {
            const rotyre_run_stats *st = &res[i].st;
            const double tw = st->wall_s - st->preload_wall_s;
            printf("%s\"%s\": {\"status\": %d, \"wall_s\": %.4g, \"preload_wall_s\": %.4g, \"simulated_s\": %.4g, "
                   "\"wall_per_simulated_s\": %.4g, \"steps\": %ld, \"jacobian_setups\": %ld, \"rhs_evals\": %ld, "
                   "\"newton_iters\": %ld, \"newton_fails\": %ld, \"error_test_fails\": %ld, \"krylov_iters\": %ld, "
                   "\"krylov_fails\": %ld, \"mean_step_s\": %.4g, \"error_share\": {\"positions\": %.3g, "
                   "\"velocities\": %.3g, \"inner_friction\": %.3g, \"bristles\": %.3g, \"rim\": %.3g, \"rubber\": %.3g, \"cavity\": %.3g}, "
                   "\"wall_residuals_s\": %.4g, \"wall_setups_s\": %.4g, \"wall_solves_s\": %.4g, "
                   "\"residual_calls\": %ld, \"linear_solves\": %ld, \"floor_wall_per_simulated_s\": %.4g, "
                   "\"states\": %d}",
                   i ? ", " : "", i ? "poster" : "cleat", res[i].status, st->wall_s, st->preload_wall_s, st->simulated_s,
                   st->simulated_s > 0 ? tw / st->simulated_s : 0.0, st->steps, st->jacobian_evals, st->residual_evals,
                   st->newton_iters, st->newton_fails, st->error_test_fails, st->krylov_iters, st->krylov_fails,
                   st->steps ? st->simulated_s / st->steps : 0.0, st->local_error_share[0], st->local_error_share[1],
                   st->local_error_share[2], st->local_error_share[3], st->local_error_share[4], st->local_error_share[5],
                   st->local_error_share[6], st->wall_residual_s,
                   st->wall_setup_s, st->wall_solve_s, st->residual_calls, st->linear_solves,
                   floor_per_simulated_s(st), st->states);
        }
        printf(", \"peak_memory_MB\": %.1f, \"target_wall_per_simulated_s\": 10", mem);
        printf(", \"fast\": {\"status\": %d, \"basis_build_s\": %.4g, \"preload_wall_s\": %.4g, \"basis_vectors\": %d, "
               "\"active_elements\": %d, \"rolling_basis_build_s\": %.4g, \"rolling_basis_vectors\": %d", fr.status,
               fr.basis_build_s, fr.preload_s, fr.basis, fr.active, fr.rolling_basis_build_s, fr.rolling_basis);
        for (int i = 0; i < 2; ++i) {
            const fast_result *f = fe[i];
            const double ws = f->simulated_s > 0 ? f->wall_s / f->simulated_s : 0.0;
            printf(", \"%s\": {\"status\": %d, \"operating_point_s\": %.4g, \"wall_s\": %.4g, \"simulated_s\": %.4g, "
                   "\"wall_per_simulated_s\": %.4g, \"steps\": %ld, \"newton_iters\": %ld, \"refreshes\": %ld, "
                   "\"states\": %d, \"shell_over_fast\": %.4g}",
                   i ? "poster" : "cleat", f->status, f->op_s, f->wall_s, f->simulated_s, ws, f->steps, f->iterations,
                   f->refreshes, f->states, ws > 0 ? shell_ws[i] / ws : 0.0);
        }
        printf("}}\n");
    } else {
        printf("transient speed, one core (target <= 10 wall s per simulated s, goal <= 5)\n");
        printf("%-20s %8s %8s %10s %11s %7s %7s %9s %7s %7s %7s %7s %9s %6s %6s %6s %6s\n", "run", "status",
               "sim [s]", "wall/sim", "preload [s]", "steps", "setups", "rhs", "newton", "fails", "gmres", "gm.fail",
               "step [us]", "err x", "err v", "err ef", "err z");
        for (int i = 0; i < 2; ++i) {
            const rotyre_run_stats *st = &res[i].st;
            const double tw = st->wall_s - st->preload_wall_s;
            printf("%-20s %8s %8.4f %10.1f %11.1f %7ld %7ld %9ld %7ld %7ld %7ld %7ld %9.1f %6.2f %6.2f %6.2f %6.2f\n",
                   res[i].name,
                   rotyre_status_name(res[i].status), st->simulated_s, st->simulated_s > 0 ? tw / st->simulated_s : 0.0,
                   st->preload_wall_s, st->steps, st->jacobian_evals, st->residual_evals, st->newton_iters,
                   st->newton_fails, st->krylov_iters, st->krylov_fails,
                   st->steps ? 1e6 * st->simulated_s / st->steps : 0.0, st->local_error_share[0],
                   st->local_error_share[1], st->local_error_share[2], st->local_error_share[3]);
            if (res[i].status < 0) printf("  %s\n", res[i].msg);
        }
        printf("\nwhere the transient's wall time goes (per step [ms] and share of the transient)\n");
        printf("%-20s %16s %16s %16s %12s %10s %10s %12s\n", "run", "residuals", "set-ups", "solves", "rest",
               "1 res [ms]", "1 sol [ms]", "floor w/sim");
        for (int i = 0; i < 2; ++i) {
            const rotyre_run_stats *st = &res[i].st;
            const double tw = st->wall_s - st->preload_wall_s, ns = st->steps > 0 ? (double)st->steps : 1.0;
            if (tw <= 0) continue;
            const double rest = tw - st->wall_residual_s - st->wall_setup_s - st->wall_solve_s;
            printf("%-20s %7.1f (%4.1f%%) %7.1f (%4.1f%%) %7.1f (%4.1f%%) %5.1f (%3.0f%%) %10.2f %10.2f %12.1f\n",
                   res[i].name, 1e3 * st->wall_residual_s / ns, 100 * st->wall_residual_s / tw,
                   1e3 * st->wall_setup_s / ns, 100 * st->wall_setup_s / tw, 1e3 * st->wall_solve_s / ns,
                   100 * st->wall_solve_s / tw, 1e3 * rest / ns, 100 * rest / tw,
                   st->residual_calls ? 1e3 * st->wall_residual_s / st->residual_calls : 0.0,
                   st->linear_solves ? 1e3 * st->wall_solve_s / st->linear_solves : 0.0, floor_per_simulated_s(st));
        }
        printf("peak memory %.1f MB; wall/sim is the transient alone (settling included), preload apart;\n"
               "gmres / gm.fail: Krylov iterations and unconverged solves; err x / v / ef / z: the shares of the\n"
               "positions, velocities, inner friction and bristles in IDA's local error estimate, what sets the\n"
               "step; floor w/sim: wall s per simulated s with one residual and one solve per step at this\n"
               "step count (docs/theory.md 9.5)\n",
               mem);
    }
    if (!json) {
        printf("\nfast model (docs/theory.md 19), one core: %d active elements; standing basis %d vectors, built in %.1f s "
               "(after a %.1f s preload); rolling basis (with the transport's shapes) %d vectors, %.1f s\n", fr.active,
               fr.basis, fr.basis_build_s, fr.preload_s, fr.rolling_basis, fr.rolling_basis_build_s);
        printf("%-20s %8s %8s %10s %10s %8s %7s %9s %12s %10s\n", "run", "status", "sim [s]", "wall/sim", "shell w/s",
               "ratio", "steps", "iter/step", "refreshes", "op. [s]");
        for (int i = 0; i < 2; ++i) {
            const fast_result *f = fe[i];
            const double ws = f->simulated_s > 0 ? f->wall_s / f->simulated_s : 0.0;
            printf("%-20s %8s %8.4f %10.2f %10.1f %8.1f %7ld %9.2f %12ld %10.1f\n", res[i].name, rotyre_status_name(f->status),
                   f->simulated_s, ws, shell_ws[i], ws > 0 ? shell_ws[i] / ws : 0.0, f->steps,
                   f->steps ? (double)f->iterations / f->steps : 0.0, f->refreshes, f->op_s);
        }
        if (fr.status) printf("  %s\n", fr.msg);
        printf("op.: the operating point (rolling: the steady free rolling at 10 m/s and its projection); the fast\n"
               "poster's rim is fixed, its cleat starts from the steady state (the shell's from 0.05 s of settling)\n");
    }
    return 0;
}
