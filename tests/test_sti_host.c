/*
 * A C host for the STI plugin: it dlopen()s librotyre_sti.so, looks up TYR501 and drives it
 * through the Fortran ABI (everything by reference, CHARACTER*256 blank-padded strings with
 * hidden size_t lengths after the last argument, or after each string when the plugin is
 * built with ROTYRE_STI_LEN_AFTER_EACH), as an MBS solver does. Coarse test tyre
 * (data/tyres/test_coarse.tir: interface tests, not converged), fixed axle, driven rim,
 * rolling at a few m/s onto the 4 mm x 200 mm bevelled cleat of data/roads/cleat_4x200.rdf.
 *
 *   test_sti_host compare    LIB SRC SCRATCH  standard sequence (sizing, init, normal calls,
 *                                             differencing, step accepted, end) against the
 *                                             native rotyre_sim_* run of the same case
 *   test_sti_host difference LIB SRC SCRATCH  differencing and repeated calls leave results
 *                                             bit-identical; rejected host steps give the
 *                                             clean results; the same without JOBFLG 4
 *   test_sti_host multi      LIB SRC SCRATCH  four tyres (two property files) interleaved
 *                                             equal their single-instance runs
 *   test_sti_host errors     LIB SRC SCRATCH  bad inputs: documented IERR and message
 *   test_sti_host threads    LIB SRC SCRATCH  two tyres driven from two threads at once equal
 *                                             their single runs
 *   test_sti_host poster     LIB SRC SCRATCH  standing tyre, free rim, ground moving vertically
 *                                             through the extended entry, against the native
 *                                             rotyre_sim_* run with the same ground states
 *   test_sti_host poster_rig LIB SRC SCRATCH  the same against the poster rig of `rotyre
 *                                             poster` (rotyre_roll_run, ground signal on the road)
 *   test_sti_host host_road  LIB SRC SCRATCH  the road from the host's TYDEX ROAD routine
 *                                             (ROAD_SOURCE = 'HOST', ISWTCH 2xx) equals the
 *                                             road read from the file; its failures and misuse
 */
#include <dlfcn.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rotyre/rotyre.h"
#include "rotyre/rotyre_sti.h"
#include "sti_host_abi.h"
#include "wall_clock.h"

#define DT 1e-3

/* one rolling case: fixed axle height h, speed V, start x0, rim spin V / Re */
typedef struct roll_case {
    double h, V, x0, Re;
} roll_case;


static const char *src_dir, *scratch;
static char tir_a[4096], tir_b[4096], tir_tight[4096], road_cleat[4096];

static void wheel_at(const roll_case *rc, double t, wheel *w)
{
    memset(w, 0, sizeof *w);
    w->dis[0] = rc->x0 + rc->V * t, w->dis[2] = rc->h;
    w->tramat[0] = w->tramat[4] = w->tramat[8] = 1.0;
    w->vel[0] = rc->V;
    w->omegar = rc->V / rc->Re;
    w->angtwc = w->omegar * t;
}

/* ---- driving sequences ----------------------------------------------------------------- */

typedef struct seq_opts {
    int differencing; /* differencing calls (and a repeated normal call) every step */
    int reject;       /* every third step first at t + 0.7 dt (other pose), then at t */
    int no_accept;    /* never send JOBFLG 4: the plugin accepts on a later time */
} seq_opts;

typedef struct series {
    int n;
    double F[64][3], M[64][3];
    double varinf[64][ROTYRE_STI_NVARS];
    double wall_start, wall_steps;
} series;

static int sti_init(host *H, int id, const char *tir, const char *road)
{
    result r;
    call(H, ROTYRE_STI_SIZING, id, 1, 0.0, NULL, NULL, NULL, &r);
    if (r.ierr) return r.ierr;
    call(H, ROTYRE_STI_INIT, id, 1, 0.0, NULL, tir, road, &r);
    if (r.ierr) fprintf(stderr, "init: %s\n", r.tyrmod);
    return r.ierr;
}

static void keep(series *s, int i, const result *r)
{
    memcpy(s->F[i], r->F, sizeof r->F);
    memcpy(s->M[i], r->M, sizeof r->M);
    memcpy(s->varinf[i], r->varinf, sizeof r->varinf);
}

/* Step i (1-based) of one tyre: the host's calls for the step from t_{i-1} to t_i. */
static int sti_step(host *H, int id, const roll_case *rc, int i, const seq_opts *o, series *s)
{
    const double t = i * DT;
    wheel w;
    result r;
    if (o->reject && i % 3 == 0) { /* the host tries a longer step, rejects it, retries shorter */
        roll_case other = *rc;
        other.h -= 2e-4;
        wheel_at(&other, t + 0.7 * DT, &w);
        call(H, ROTYRE_STI_NORMAL, id, 1, t + 0.7 * DT, &w, NULL, NULL, &r);
        if (r.ierr) return fprintf(stderr, "step %d (rejected): %s\n", i, r.tyrmod), -1;
    }
    wheel_at(rc, t, &w);
    call(H, ROTYRE_STI_NORMAL, id, 1, t, &w, NULL, NULL, &r);
    if (r.ierr) return fprintf(stderr, "step %d: %s\n", i, r.tyrmod), -1;
    result keep_r = r;
    if (o->differencing) {
        for (int d = 0; d < 3; ++d) { /* perturb DIS(d+1), then VEL(1) */
            wheel wp = w;
            wp.dis[d] += 1e-6;
            call(H, ROTYRE_STI_DIFFERENCING, id, 1, t, &wp, NULL, NULL, &r);
            if (r.ierr) return fprintf(stderr, "step %d (differencing): %s\n", i, r.tyrmod), -1;
        }
        wheel wp = w;
        wp.vel[0] += 1e-4;
        call(H, ROTYRE_STI_DIFFERENCING, id, 1, t, &wp, NULL, NULL, &r);
        call(H, ROTYRE_STI_NORMAL, id, 1, t, &w, NULL, NULL, &r); /* corrector iteration: cached */
        if (r.ierr || memcmp(r.F, keep_r.F, sizeof r.F)) return fprintf(stderr, "repeated call differs\n"), -1;
    }
    if (!o->no_accept) {
        call(H, ROTYRE_STI_STEP_ACCEPTED, id, 1, t, &w, NULL, NULL, &r);
        if (r.ierr) return fprintf(stderr, "step %d (accept): %s\n", i, r.tyrmod), -1;
        if (memcmp(r.F, keep_r.F, sizeof r.F)) return fprintf(stderr, "accept changed the forces\n"), -1;
    }
    keep(s, i, &keep_r);
    s->n = i + 1;
    return 0;
}

static int sti_first(host *H, int id, const roll_case *rc, series *s)
{
    wheel w;
    result r;
    wheel_at(rc, 0.0, &w);
    call(H, ROTYRE_STI_NORMAL, id, 1, 0.0, &w, NULL, NULL, &r); /* starts: static equilibrium at this pose */
    if (r.ierr) return fprintf(stderr, "start: %s\n", r.tyrmod), -1;
    keep(s, 0, &r);
    s->n = 1;
    return 0;
}

/* A whole single-tyre run through TYR501. */
static int sti_run(host *H, int id, const char *tir, const char *road, const roll_case *rc, int nstep, const seq_opts *o,
                   series *s)
{
    memset(s, 0, sizeof *s);
    if (sti_init(H, id, tir, road)) return -1;
    double t0 = rt_wall_seconds();
    if (sti_first(H, id, rc, s)) return -1;
    s->wall_start = rt_wall_seconds() - t0;
    t0 = rt_wall_seconds();
    for (int i = 1; i <= nstep; ++i)
        if (sti_step(H, id, rc, i, o, s)) return -1;
    s->wall_steps = rt_wall_seconds() - t0;
    result r;
    call(H, ROTYRE_STI_END, id, 1, nstep * DT, NULL, NULL, NULL, &r);
    return r.ierr;
}

/* The same case through the native stepping API. */
static int native_run(const char *tir, const char *road_path, const roll_case *rc, int nstep, series *s)
{
    memset(s, 0, sizeof *s);
    rotyre_tyre *t = rotyre_tyre_new();
    rotyre_road *road = rotyre_road_new();
    rotyre_sim *sim = rotyre_sim_new();
    int st = rotyre_tyre_load(t, tir) < 0 || rotyre_road_load(road, road_path) < 0;
    for (int i = 0; !st && i <= nstep; ++i) {
        wheel w;
        wheel_at(rc, i * DT, &w);
        rotyre_wheel_state k;
        memset(&k, 0, sizeof k);
        memcpy(k.c, w.dis, sizeof k.c);
        memcpy(k.R, w.tramat, sizeof k.R);
        memcpy(k.v, w.vel, sizeof k.v); /* TRAMAT = I: carrier and world components agree */
        k.rim_angle = w.angtwc, k.spin = w.omegar;
        rotyre_wheel_output o;
        st = i == 0 ? rotyre_sim_start(sim, t, road, 0.0, &k, 0, &o) : rotyre_sim_advance(sim, i * DT, &k, &o);
        if (!st) st = rotyre_sim_accept(sim);
        if (st) fprintf(stderr, "native step %d: %s\n", i, rotyre_last_error(sim));
        memcpy(s->F[i], o.F, sizeof o.F);
        memcpy(s->M[i], o.M, sizeof o.M);
        s->n = i + 1;
    }
    rotyre_sim_free(sim);
    rotyre_road_free(road);
    rotyre_tyre_free(t);
    return st;
}

/* max |a - b| over the series, relative to the largest |b| (forces and moments apart) */
static double rel_diff(const series *a, const series *b)
{
    double dF = 0, dM = 0, sF = 1e-300, sM = 1e-300;
    for (int i = 0; i < b->n; ++i)
        for (int k = 0; k < 3; ++k) {
            dF = fmax(dF, fabs(a->F[i][k] - b->F[i][k]));
            dM = fmax(dM, fabs(a->M[i][k] - b->M[i][k]));
            sF = fmax(sF, fabs(b->F[i][k]));
            sM = fmax(sM, fabs(b->M[i][k]));
        }
    return a->n == b->n ? fmax(dF / sF, dM / sM) : INFINITY;
}

static int same(const series *a, const series *b)
{
    return a->n == b->n && !memcmp(a->F, b->F, sizeof a->F) && !memcmp(a->M, b->M, sizeof a->M);
}

static const roll_case CASE_A = {0.300, 5.0, 0.88, 0.311};

/* ---- the tests --------------------------------------------------------------------------- */

static void test_compare(host *H)
{
    enum { N = 30 };
    static series sti, nat;
    const seq_opts o = {1, 0, 0};
    CHECK(sti_run(H, 7, tir_a, road_cleat, &CASE_A, N, &o, &sti) == 0);
    double t0 = rt_wall_seconds();
    CHECK(native_run(tir_a, road_cleat, &CASE_A, N, &nat) == 0);
    const double wall_native = rt_wall_seconds() - t0;
    const double d = rel_diff(&sti, &nat);
    double fzmin = 1e30, fzmax = -1e30;
    for (int i = 0; i < nat.n; ++i) fzmin = fmin(fzmin, nat.F[i][2]), fzmax = fmax(fzmax, nat.F[i][2]);
    fprintf(stderr,
            "compare: %d steps of %g ms, Fz %.1f .. %.1f N over the cleat; max relative difference STI vs native "
            "%.3g (bit-identical: %s); STI start %.2f s, steps %.2f s; native run %.2f s\n",
            N, DT * 1e3, fzmin, fzmax, d, same(&sti, &nat) ? "yes" : "no", sti.wall_start, sti.wall_steps,
            wall_native);
    CHECK_MSG(d <= 1e-6, "STI and native runs differ by %.3g (relative)", d);
    CHECK_MSG(fzmax - fzmin > 50.0, "the cleat left no mark in Fz (%.1f .. %.1f N)", fzmin, fzmax);
    CHECK(H->count() == 0);

    /* VARINF: channels against FORCES/TORQUE and the kinematics */
    const double *v = sti.varinf[N];
    for (int k = 0; k < 3; ++k) {
        CHECK(v[ROTYRE_STI_VAR_FX_HUB - 1 + k] == sti.F[N][k]);
        CHECK(v[ROTYRE_STI_VAR_FX_HUB + 2 + k] == sti.M[N][k]);
    }
    const double *v0 = sti.varinf[0]; /* before the cleat: flat road */
    CHECK_NEAR(v0[ROTYRE_STI_VAR_FX_W + 1], sti.F[0][2], 1e-9 * fabs(sti.F[0][2])); /* TRAMAT = I, flat: Fz W = C */
    CHECK_NEAR(v0[ROTYRE_STI_VAR_FX_W - 1], sti.F[0][0], 1e-9 * fabs(sti.F[0][2]));
    CHECK_NEAR(v0[ROTYRE_STI_VAR_FX_ISO + 1], v0[ROTYRE_STI_VAR_FX_W + 1], 0.0);
    CHECK_NEAR(v0[ROTYRE_STI_VAR_FX_SAE + 1], -v0[ROTYRE_STI_VAR_FX_W + 1], 0.0);
    CHECK_NEAR(v0[ROTYRE_STI_VAR_NORMAL + 1], 1.0, 1e-9);
    CHECK_NEAR(v0[ROTYRE_STI_VAR_CAMBER - 1], 0.0, 1e-12);
    CHECK_NEAR(v0[ROTYRE_STI_VAR_SPIN - 1], CASE_A.V / CASE_A.Re, 1e-12);
    CHECK_NEAR(v0[ROTYRE_STI_VAR_VX - 1], CASE_A.V, 1e-12);
    CHECK_NEAR(v0[ROTYRE_STI_VAR_CLOSING_VEL - 1], 0.0, 1e-12);
    CHECK_NEAR(v0[ROTYRE_STI_VAR_LOADED_RADIUS - 1], CASE_A.h, 0.01);
    CHECK_NEAR(v0[ROTYRE_STI_VAR_CP], 0.0, 1e-3);       /* contact point y */
    CHECK_NEAR(v0[ROTYRE_STI_VAR_CP + 1], 0.0, 2e-3);   /* z: on the road */
    CHECK(v0[ROTYRE_STI_VAR_DEFLECTION - 1] > 0.005 && v0[ROTYRE_STI_VAR_DEFLECTION - 1] < 0.03);
    CHECK(v0[ROTYRE_STI_VAR_RE - 1] > 0.29 && v0[ROTYRE_STI_VAR_RE - 1] < 0.3165);
    CHECK(fabs(v0[ROTYRE_STI_VAR_LONG_SLIP - 1]) < 0.05 && fabs(v0[ROTYRE_STI_VAR_SLIP_ANGLE - 1]) < 1e-6);
    CHECK_NEAR(v0[ROTYRE_STI_VAR_MU - 1], 1.0, 1e-12);
    /* channel c (1-based) is v[c - 1] */
    fprintf(stderr, "VARINF at t = 0: Fz_W %.1f N, loaded radius %.4f m, deflection %.4f m, Re %.4f m, kappa %.4f\n",
            v0[2], v0[ROTYRE_STI_VAR_LOADED_RADIUS - 1], v0[ROTYRE_STI_VAR_DEFLECTION - 1], v0[ROTYRE_STI_VAR_RE - 1],
            v0[ROTYRE_STI_VAR_LONG_SLIP - 1]);
}

static void test_difference(host *H)
{
    enum { N = 18 };
    static series clean, diff, rej, noacc, noacc_rej;
    const seq_opts o_clean = {0, 0, 0}, o_diff = {1, 0, 0}, o_rej = {0, 1, 0}, o_noacc = {0, 0, 1},
                   o_noacc_rej = {1, 1, 1};
    CHECK(sti_run(H, 1, tir_a, road_cleat, &CASE_A, N, &o_clean, &clean) == 0);
    CHECK(sti_run(H, 1, tir_a, road_cleat, &CASE_A, N, &o_diff, &diff) == 0);
    CHECK(sti_run(H, 1, tir_a, road_cleat, &CASE_A, N, &o_rej, &rej) == 0);
    CHECK(sti_run(H, 1, tir_a, road_cleat, &CASE_A, N, &o_noacc, &noacc) == 0);
    CHECK(sti_run(H, 1, tir_a, road_cleat, &CASE_A, N, &o_noacc_rej, &noacc_rej) == 0);
    fprintf(stderr,
            "difference: relative differences to the clean run: differencing %.3g, rejected steps %.3g, without "
            "JOBFLG 4 %.3g, without JOBFLG 4 + rejected + differencing %.3g\n",
            rel_diff(&diff, &clean), rel_diff(&rej, &clean), rel_diff(&noacc, &clean), rel_diff(&noacc_rej, &clean));
    CHECK_MSG(same(&diff, &clean), "differencing calls changed the following normal results");
    CHECK_MSG(same(&rej, &clean), "rejected steps changed the results");
    CHECK_MSG(same(&noacc, &clean), "accepting on a later time (no JOBFLG 4) changed the results");
    CHECK_MSG(same(&noacc_rej, &clean), "rejected steps without JOBFLG 4 changed the results");
}

/* a second property file: the coarse tyre at 2.0 bar */
static int write_tyre_b(void)
{
    FILE *in = fopen(tir_a, "r"), *out = fopen(tir_b, "w");
    char line[1024];
    int ok = in && out;
    while (ok && fgets(line, sizeof line, in))
        fputs(!strncmp(line, "INFLPRES ", 9) ? "INFLPRES           = 2.0e5\n" : line, out);
    if (in) fclose(in);
    if (out) fclose(out);
    return ok ? 0 : -1;
}

static void test_multi(host *H)
{
    enum { N = 12, NT = 4 };
    CHECK(write_tyre_b() == 0);
    const char *tir[NT] = {tir_a, tir_b, tir_a, tir_b};
    const int id[NT] = {101, 102, 103, 104};
    const roll_case rc[NT] = {{0.300, 5.0, 0.88, 0.311}, {0.300, 5.0, 0.88, 0.311}, {0.302, 4.0, 0.90, 0.311},
                              {0.298, 6.0, 0.86, 0.311}};
    static series single[NT], multi[NT];
    const seq_opts o = {1, 0, 0};
    for (int k = 0; k < NT; ++k) CHECK(sti_run(H, 1, tir[k], road_cleat, &rc[k], N, &o, &single[k]) == 0);
    CHECK(H->count() == 0);
    for (int k = 0; k < NT; ++k) CHECK(sti_init(H, id[k], tir[k], road_cleat) == 0);
    CHECK(H->count() == NT);
    for (int k = 0; k < NT; ++k) CHECK(sti_first(H, id[k], &rc[k], &multi[k]) == 0);
    for (int i = 1; i <= N; ++i)
        for (int k = NT - 1; k >= 0; --k) CHECK(sti_step(H, id[k], &rc[k], i, &o, &multi[k]) == 0);
    for (int k = 0; k < NT; ++k) {
        result r;
        call(H, ROTYRE_STI_END, id[k], 1, N * DT, NULL, NULL, NULL, &r);
        CHECK(r.ierr == 0);
    }
    CHECK(H->count() == 0);
    for (int k = 0; k < NT; ++k) {
        fprintf(stderr, "multi: tyre %d (%s): Fz %.1f N at the end, relative difference to its single run %.3g\n",
                id[k], k % 2 ? "2.0 bar" : "2.5 bar", multi[k].F[N][2], rel_diff(&multi[k], &single[k]));
        CHECK_MSG(same(&multi[k], &single[k]), "tyre %d interleaved differs from its single run", id[k]);
    }
    /* the two property files give different tyres */
    CHECK(fabs(single[0].F[N][2] - single[1].F[N][2]) > 10.0);
}


/* ---- two host threads, one tyre each -------------------------------------------------- */

typedef struct thread_job {
    host *H;
    int id;
    const char *tir;
    roll_case rc;
    series s;
    int status;
} thread_job;

static void *thread_run(void *arg)
{
    thread_job *j = arg;
    const seq_opts o = {1, 0, 0};
    j->status = sti_run(j->H, j->id, j->tir, road_cleat, &j->rc, 10, &o, &j->s);
    return NULL;
}

static void test_threads(host *H)
{
    CHECK(write_tyre_b() == 0);
    static thread_job job[2];
    static series single[2];
    const seq_opts o = {1, 0, 0};
    job[0] = (thread_job){H, 201, tir_a, {0.300, 5.0, 0.88, 0.311}, {0}, -1};
    job[1] = (thread_job){H, 202, tir_b, {0.298, 6.0, 0.86, 0.311}, {0}, -1};
    for (int k = 0; k < 2; ++k) CHECK(sti_run(H, 1, job[k].tir, road_cleat, &job[k].rc, 10, &o, &single[k]) == 0);
    pthread_t th[2];
    for (int k = 0; k < 2; ++k) CHECK(pthread_create(&th[k], NULL, thread_run, &job[k]) == 0);
    for (int k = 0; k < 2; ++k) pthread_join(th[k], NULL);
    for (int k = 0; k < 2; ++k) {
        fprintf(stderr, "threads: tyre %d: status %d, relative difference to its single run %.3g\n", job[k].id,
                job[k].status, rel_diff(&job[k].s, &single[k]));
        CHECK(job[k].status == 0);
        CHECK_MSG(same(&job[k].s, &single[k]), "tyre %d run in a thread differs from its single run", job[k].id);
    }
    CHECK(H->count() == 0);
}

static int write_file(const char *path, const char *from, const char *key, const char *line_new)
{
    FILE *in = fopen(from, "r"), *out = fopen(path, "w");
    char line[1024];
    int ok = in && out;
    const size_t kl = strlen(key);
    while (ok && fgets(line, sizeof line, in))
        fputs(!strncmp(line, key, kl) && line[kl] == ' ' ? line_new : line, out);
    if (in) fclose(in);
    if (out) fclose(out);
    return ok ? 0 : -1;
}

#define EXPECT(r, code, text)                                                                                  \
    do {                                                                                                       \
        CHECK_MSG((r).ierr == (code) && strstr((r).tyrmod, text), "IERR %d (want %d), TYRMOD '%s' (want '%s')", \
                  (r).ierr, code, (r).tyrmod, text);                                                          \
        fprintf(stderr, "  IERR %d: %s\n", (r).ierr, (r).tyrmod);                                              \
    } while (0)

static void test_errors(host *H)
{
    result r;
    wheel w;
    char bad_tir[4096 + 32], linear_tir[4096 + 32], bad_road[4096 + 32], missing[4096 + 32];
    snprintf(bad_tir, sizeof bad_tir, "%s/sti_bad.tir", scratch);
    snprintf(linear_tir, sizeof linear_tir, "%s/sti_linear_missing_model.tir", scratch);
    snprintf(bad_road, sizeof bad_road, "%s/sti_bad.rdf", scratch);
    snprintf(missing, sizeof missing, "%s/no_such_tyre.tir", scratch);
    CHECK(write_file(bad_tir, tir_a, "INFLPRES", "INFLPRES           = -3.0e5\n") == 0);
    CHECK(write_file(bad_tir, tir_a, "MODEL", "MODEL              = 'LINEAR'\n") == 0); /* then the model file */
    CHECK(write_file(linear_tir, bad_tir, "FD_REL_STEP",
                     "FD_REL_STEP        = 1.0e-6\nMODEL_FILE         = 'no_such_model.mat'\n") == 0);
    CHECK(write_file(bad_tir, tir_a, "INFLPRES", "INFLPRES           = -3.0e5\n") == 0);
    CHECK(write_file(bad_road, road_cleat, "HEIGHT", "HEIGHT                  = four\n") == 0);

    /* sizing: the array sizes, TYRMOD blank-padded */
    {
        int ndev = 6, iswtch = 1, jobflg = 1, id = 1, ndeqvr = -1, ntypar = -1, nvars = -1, nwork = -1, niwork = -1,
            ierr = -1, zero = 0;
        double t = 0;
        char tyrmod[SLEN], s[SLEN];
        memset(s, ' ', SLEN);
        memset(tyrmod, 0, SLEN);
#ifdef ROTYRE_STI_LEN_AFTER_EACH
        H->tyr501(&ndev, &iswtch, &jobflg, &id, &t, NULL, NULL, NULL, NULL, NULL, NULL, &ndeqvr, NULL, &ntypar, NULL,
                  &zero, s, (size_t)SLEN, NULL, &zero, &zero, NULL, &zero, s, (size_t)SLEN, NULL, NULL, NULL, NULL,
                  tyrmod, (size_t)SLEN, &nvars, NULL, &nwork, NULL, &niwork, NULL, &ierr);
#else
        H->tyr501(&ndev, &iswtch, &jobflg, &id, &t, NULL, NULL, NULL, NULL, NULL, NULL, &ndeqvr, NULL, &ntypar, NULL,
                  &zero, s, NULL, &zero, &zero, NULL, &zero, s, NULL, NULL, NULL, NULL, tyrmod, &nvars, NULL, &nwork,
                  NULL, &niwork, NULL, &ierr, (size_t)SLEN, (size_t)SLEN, (size_t)SLEN);
#endif
        CHECK(ierr == 0 && ndeqvr == 0 && ntypar == ROTYRE_STI_NTYPAR && nvars == ROTYRE_STI_NVARS && nwork >= 1 &&
              niwork >= 1);
        CHECK(memchr(tyrmod, 0, SLEN) == NULL && tyrmod[SLEN - 1] == ' ');
    }
    fprintf(stderr, "errors:\n");
    call(H, ROTYRE_STI_INIT, 1, 1, 0.0, NULL, missing, road_cleat, &r);
    EXPECT(r, ROTYRE_STI_FATAL, "no_such_tyre.tir: cannot open");
    call(H, ROTYRE_STI_INIT, 1, 1, 0.0, NULL, bad_tir, road_cleat, &r);
    EXPECT(r, ROTYRE_STI_FATAL, "sti_bad.tir:");
    CHECK(strstr(r.tyrmod, "INFLPRES") != NULL);
    call(H, ROTYRE_STI_INIT, 1, 1, 0.0, NULL, "", road_cleat, &r);
    EXPECT(r, ROTYRE_STI_FATAL, "CHTDST is blank");
    call(H, ROTYRE_STI_INIT, 1, 1, 0.0, NULL, tir_a, bad_road, &r);
    EXPECT(r, ROTYRE_STI_FATAL, "sti_bad.rdf:");
    CHECK(strstr(r.tyrmod, "HEIGHT") != NULL);
    call(H, ROTYRE_STI_INIT, 1, 1, 0.0, NULL, linear_tir, "flat", &r); /* linear mode: the model file is read at init */
    EXPECT(r, ROTYRE_STI_FATAL, "no_such_model.mat");
    call(H, ROTYRE_STI_INIT, 1, 41, 0.0, NULL, tir_a, "flat", &r); /* tens digit 3 is the fast tyre */
    EXPECT(r, ROTYRE_STI_FATAL, "ISWTCH = 41");
    call(H, ROTYRE_STI_INIT, 1, -1, 0.0, NULL, tir_a, "flat", &r);
    EXPECT(r, ROTYRE_STI_FATAL, "mirrored");
    call(H, ROTYRE_STI_NORMAL, 1, 1, 0.0, NULL, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_FATAL, "not initialised");
    wheel_at(&CASE_A, 0.0, &w);
    call(H, ROTYRE_STI_NORMAL, 555, 1, 0.0, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_FATAL, "tyre id 555 is not initialised");
    double pos[3] = {0, 0, 0}, R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, vel[3] = {0, 0, 0}, om[3] = {0, 0, 0};
    CHECK(H->set_ground(555, pos, R, vel, om) == ROTYRE_STI_FATAL);

    /* a good init (flat road), then bad kinematics before and after the start */
    call(H, ROTYRE_STI_INIT, 1, 1, 0.0, NULL, tir_a, "  FLAT ", &r);
    CHECK_MSG(r.ierr == 0, "%s", r.tyrmod);
    CHECK(strstr(r.tyrmod, "road flat") != NULL);
    wheel_at(&CASE_A, 0.0, &w);
    w.dis[2] = NAN;
    call(H, ROTYRE_STI_NORMAL, 1, 1, 0.0, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "DIS(3) is nan");
    CHECK(r.F[0] == 0 && r.F[1] == 0 && r.F[2] == 0);
    wheel_at(&CASE_A, 0.0, &w);
    w.tramat[1] = 0.2;
    call(H, ROTYRE_STI_NORMAL, 1, 1, 0.0, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "TRAMAT (carrier to global, column-major) is not orthonormal");
    wheel_at(&CASE_A, 0.0, &w);
    w.tramat[8] = -1, w.tramat[4] = -1; /* a rotation by pi about x: fine */
    w.tramat[0] = -1;                   /* now a reflection */
    call(H, ROTYRE_STI_NORMAL, 1, 1, 0.0, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "reflection");
    wheel_at(&CASE_A, 0.0, &w);
    w.vel[1] = INFINITY;
    call(H, ROTYRE_STI_DIFFERENCING, 1, 1, 0.0, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "VEL(2) is inf");
    R[1] = 0.5;
    CHECK(H->set_ground(1, pos, R, vel, om) == ROTYRE_STI_ERROR);
    R[1] = 0;
    vel[2] = NAN;
    CHECK(H->set_ground(1, pos, R, vel, om) == ROTYRE_STI_ERROR);
    vel[2] = 0;
    /* the start, a step, then refused calls; the tyre goes on as if they had not been made */
    static series s1, s2;
    roll_case flat = CASE_A;
    flat.x0 = 0;
    CHECK(sti_first(H, 1, &flat, &s1) == 0);
    CHECK(s1.F[0][2] > 1000.0);
    const seq_opts o = {0, 0, 0};
    CHECK(sti_step(H, 1, &flat, 1, &o, &s1) == 0);
    wheel_at(&flat, 0.5 * DT, &w);
    call(H, ROTYRE_STI_NORMAL, 1, 1, 0.5 * DT, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "earlier than the last accepted time");
    wheel_at(&flat, 2 * DT, &w);
    w.omega[0] = NAN;
    call(H, ROTYRE_STI_NORMAL, 1, 1, 2 * DT, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "OMEGA(1) is nan");
    call(H, 42, 1, 1, 2 * DT, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_WARNING, "JOBFLG = 42");
    call(H, ROTYRE_STI_NO_EVALUATION, 1, 1, 2 * DT, &w, NULL, NULL, &r);
    CHECK(r.ierr == 0 && r.F[2] == s1.F[1][2]); /* the last result again */
    CHECK(sti_step(H, 1, &flat, 2, &o, &s1) == 0);
    /* a JOBFLG 4 without a usable pose accepts the pending result */
    wheel_at(&flat, 3 * DT, &w);
    call(H, ROTYRE_STI_NORMAL, 1, 1, 3 * DT, &w, NULL, NULL, &r);
    CHECK(r.ierr == 0);
    keep(&s1, 3, &r);
    s1.n = 4;
    w.dis[0] = NAN;
    call(H, ROTYRE_STI_STEP_ACCEPTED, 1, 1, 3 * DT, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_WARNING, "accepted the pending state at t = 0.003 s");
    wheel_at(&flat, 2 * DT, &w);
    call(H, ROTYRE_STI_NORMAL, 1, 1, 2 * DT, &w, NULL, NULL, &r); /* so 3 ms was accepted */
    EXPECT(r, ROTYRE_STI_ERROR, "earlier than the last accepted time 0.003 s");
    call(H, ROTYRE_STI_END, 1, 1, 2 * DT, NULL, NULL, NULL, &r);
    CHECK(r.ierr == 0);
    call(H, ROTYRE_STI_END, 1, 1, 2 * DT, NULL, NULL, NULL, &r); /* twice: harmless */
    CHECK(r.ierr == 0);
    /* the same steps without the refused calls */
    CHECK(sti_init(H, 2, tir_a, "") == 0);
    CHECK(sti_first(H, 2, &flat, &s2) == 0);
    CHECK(sti_step(H, 2, &flat, 1, &o, &s2) == 0);
    CHECK(sti_step(H, 2, &flat, 2, &o, &s2) == 0);
    CHECK(sti_step(H, 2, &flat, 3, &o, &s2) == 0);
    call(H, ROTYRE_STI_END, 2, 1, 2 * DT, NULL, NULL, NULL, &r);
    CHECK_MSG(same(&s1, &s2), "refused calls changed the tyre");
    /* the failed inits left an instance (id 1 ended above); everything ended */
    CHECK(H->count() == 0);
}


/* ---- what a careless host does (issue 21): each refused call leaves the tyre as it was ----- */

static void test_hardening(host *H)
{
    result r;
    wheel w;
    char linear_tir[4096 + 48];
    snprintf(linear_tir, sizeof linear_tir, "%s/sti_hardening_missing_model.tir", scratch);
    CHECK(write_file(linear_tir, tir_a, "MODEL",
                     "MODEL              = 'LINEAR'\n") == 0);
    char tmp[4096 + 64];
    snprintf(tmp, sizeof tmp, "%s.tmp", linear_tir);
    CHECK(write_file(tmp, linear_tir, "FD_REL_STEP",
                     "FD_REL_STEP        = 1.0e-6\nMODEL_FILE         = 'no_such_model.mat'\n") == 0);
    CHECK(rename(tmp, linear_tir) == 0);
    roll_case flat = CASE_A;
    flat.x0 = 0;
    const seq_opts o = {0, 0, 0};
    static series clean, s;
    /* the reference: a start and four steps with nothing else */
    CHECK(sti_init(H, 3, tir_a, "") == 0);
    CHECK(sti_first(H, 3, &flat, &clean) == 0);
    for (int i = 1; i <= 4; ++i) CHECK(sti_step(H, 3, &flat, i, &o, &clean) == 0);
    call(H, ROTYRE_STI_END, 3, 1, 0.0, NULL, NULL, NULL, &r);

    CHECK(sti_init(H, 3, tir_a, "") == 0);
    CHECK(sti_first(H, 3, &flat, &s) == 0);
    CHECK(sti_step(H, 3, &flat, 1, &o, &s) == 0);
    fprintf(stderr, "hardening:\n");
    /* item 4: an absurd TIME is refused at once, not integrated */
    wheel_at(&flat, 1e300, &w);
    double t0 = rt_wall_seconds();
    call(H, ROTYRE_STI_NORMAL, 3, 1, 1e300, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "one call integrates at most 1 s");
    CHECK_MSG(rt_wall_seconds() - t0 < 1.0, "TIME 1e300 took %.1f s", rt_wall_seconds() - t0);
    call(H, ROTYRE_STI_STEP_ACCEPTED, 3, 1, 1e300, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "one call integrates at most 1 s");
    /* JOBFLG 4 with nothing pending and no usable TIME: said, nothing accepted */
    wheel_at(&flat, 0.5 * DT, &w);
    call(H, ROTYRE_STI_STEP_ACCEPTED, 3, 1, 0.5 * DT, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_WARNING, "nothing pending: nothing accepted, the tyre stays at t = 0.001 s");
    wheel_at(&flat, DT, &w);
    call(H, ROTYRE_STI_STEP_ACCEPTED, 3, 1, NAN, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_WARNING, "an invalid pose and nothing pending: nothing accepted");
    /* JOBFLG 3 with a NaN TIME is refused before the accepted state is given up */
    wheel_at(&flat, DT, &w);
    call(H, ROTYRE_STI_REINIT, 3, 1, NAN, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "TIME is nan: not re-initialised, the tyre goes on from t = 0.001 s");
    w.dis[2] = NAN;
    call(H, ROTYRE_STI_REINIT, 3, 1, DT, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "DIS(3) is nan");
    CHECK(write_tyre_b() == 0); /* the same refusal when the call names other files */
    call(H, ROTYRE_STI_REINIT, 3, 1, DT, &w, tir_b, "", &r);
    EXPECT(r, ROTYRE_STI_ERROR, "DIS(3) is nan");
    /* the wheel centre so low that the rim is in the road: refused, no forces */
    wheel_at(&flat, 2 * DT, &w);
    w.dis[2] = 0.10;
    call(H, ROTYRE_STI_NORMAL, 3, 1, 2 * DT, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "puts the rim 115.0 mm into the road");
    CHECK(r.F[2] == 0.0);
    call(H, ROTYRE_STI_DIFFERENCING, 3, 1, DT, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "into the road");
    call(H, ROTYRE_STI_INIT, 4, 1, 0.0, NULL, tir_a, "", &r);
    w.dis[2] = -0.05;
    call(H, ROTYRE_STI_NORMAL, 4, 1, 0.0, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "puts the rim 265.0 mm into the road");
    call(H, ROTYRE_STI_END, 4, 1, 0.0, NULL, NULL, NULL, &r);
    {
        /* the library: a refused start leaves the handle ready for a start at a good pose */
        rotyre_tyre *t = rotyre_tyre_new();
        rotyre_sim *sim = rotyre_sim_new();
        rotyre_wheel_state k = {0};
        rotyre_wheel_output out;
        k.R[0] = k.R[4] = k.R[8] = 1.0;
        k.c[2] = -0.05;
        CHECK(rotyre_tyre_load(t, tir_a) >= 0);
        CHECK(rotyre_sim_start(sim, t, NULL, 0.0, &k, 0, &out) == ROTYRE_E_ARG);
        k.c[2] = flat.h;
        CHECK_MSG(rotyre_sim_start(sim, t, NULL, 0.0, &k, 0, &out) == ROTYRE_OK, "%s", rotyre_last_error(sim));
        CHECK(out.F[2] > 1000.0);
        rotyre_sim_free(sim);
        rotyre_tyre_free(t);
    }
    /* item 6: a failed re-init (JOBFLG 2, a LINEAR file without its model) keeps the live tyre */
    call(H, ROTYRE_STI_INIT, 3, 1, 0.0, NULL, linear_tir, "", &r);
    EXPECT(r, ROTYRE_STI_FATAL, "no_such_model.mat");
    /* the tyre goes on as if none of these calls had been made */
    for (int i = 2; i <= 4; ++i) CHECK(sti_step(H, 3, &flat, i, &o, &s) == 0);
    CHECK_MSG(same(&s, &clean), "refused calls changed the tyre (relative %.3g)", rel_diff(&s, &clean));
    call(H, ROTYRE_STI_END, 3, 1, 0.0, NULL, NULL, NULL, &r);
    CHECK(H->count() == 0);
}

/* ---- poster: the ground moves, through the extended entry ------------------------------- */

#define P_H 0.300     /* axle height [m] */
#define P_AMP 5e-4    /* ground displacement amplitude [m] */
#define P_FREQ 40.0   /* [Hz] */
#define P_DT 5e-4     /* host step [s] */
#define P_N 60        /* steps: 0.03 s */

static void ground_at(double t, rotyre_ground_state *g)
{
    memset(g, 0, sizeof *g);
    const double w = 2 * M_PI * P_FREQ;
    g->R[0] = g->R[4] = g->R[8] = 1.0;
    g->pos[2] = P_AMP * sin(w * t);
    g->vel[2] = P_AMP * w * cos(w * t);
}

/* The test tyre with tight solver tolerances: at the shipped RTOL 1e-4 the stepping API's
 * restart at every accepted host step (reproducible mode) and the rig's one continuous run
 * differ by some 5 % of the Fz swing (the restarts' low-order start damps the tyre's
 * vibration); at RTOL 1e-6 both are within 0.7 % of each other. */
static int write_tyre_tight(void)
{
    FILE *in = fopen(tir_a, "r"), *out = fopen(tir_tight, "w");
    char line[1024];
    int ok = in && out;
    while (ok && fgets(line, sizeof line, in)) {
        if (!strncmp(line, "RTOL ", 5))
            fputs("RTOL               = 1.0e-6\n", out);
        else if (!strncmp(line, "ATOL_POSITION ", 14))
            fputs("ATOL_POSITION      = 1.0e-9\n", out);
        else if (!strncmp(line, "ATOL_VELOCITY ", 14))
            fputs("ATOL_VELOCITY      = 1.0e-5\n", out);
        else
            fputs(line, out);
    }
    if (in) fclose(in);
    if (out) fclose(out);
    return ok ? 0 : -1;
}

static int poster_sti(host *H, series *s)
{
    const int id = 9;
    memset(s, 0, sizeof *s);
    result r;
    if (write_tyre_tight()) return -1;
    call(H, ROTYRE_STI_INIT, id, 2, 0.0, NULL, tir_tight, "flat", &r); /* ISWTCH 2: free rim */
    if (r.ierr) return fprintf(stderr, "poster init: %s\n", r.tyrmod), -1;
    wheel w;
    memset(&w, 0, sizeof w);
    w.dis[2] = P_H;
    w.tramat[0] = w.tramat[4] = w.tramat[8] = 1.0;
    for (int i = 0; i <= P_N; ++i) {
        const double t = i * P_DT;
        rotyre_ground_state g;
        ground_at(t, &g);
        if (H->set_ground(id, g.pos, g.R, g.vel, g.omega)) return fprintf(stderr, "set_ground refused\n"), -1;
        call(H, ROTYRE_STI_NORMAL, id, 2, t, &w, NULL, NULL, &r);
        if (r.ierr) return fprintf(stderr, "poster step %d: %s\n", i, r.tyrmod), -1;
        keep(s, i, &r);
        s->n = i + 1;
        result ra;
        call(H, ROTYRE_STI_DIFFERENCING, id, 2, t, &w, NULL, NULL, &ra);
        call(H, ROTYRE_STI_STEP_ACCEPTED, id, 2, t, &w, NULL, NULL, &ra);
        if (ra.ierr) return -1;
    }
    call(H, ROTYRE_STI_END, id, 2, P_N * P_DT, NULL, NULL, NULL, &r);
    return 0;
}

static int poster_native(series *s)
{
    memset(s, 0, sizeof *s);
    rotyre_tyre *t = rotyre_tyre_new();
    rotyre_sim *sim = rotyre_sim_new();
    int st = rotyre_tyre_load(t, tir_tight) < 0;
    rotyre_wheel_state k;
    memset(&k, 0, sizeof k);
    k.c[2] = P_H;
    k.R[0] = k.R[4] = k.R[8] = 1.0;
    for (int i = 0; !st && i <= P_N; ++i) {
        const double time = i * P_DT;
        rotyre_ground_state g;
        ground_at(time, &g);
        rotyre_wheel_output o;
        st = rotyre_sim_set_ground(sim, &g);
        if (!st) st = i == 0 ? rotyre_sim_start(sim, t, NULL, 0.0, &k, 1, &o) : rotyre_sim_advance(sim, time, &k, &o);
        if (!st) st = rotyre_sim_accept(sim);
        if (st) fprintf(stderr, "native poster step %d: %s\n", i, rotyre_last_error(sim));
        memcpy(s->F[i], o.F, sizeof o.F);
        memcpy(s->M[i], o.M, sizeof o.M);
        s->n = i + 1;
    }
    rotyre_sim_free(sim);
    rotyre_tyre_free(t);
    return st;
}

typedef struct rig_sink {
    series *s;
} rig_sink;

static int rig_sample(void *user, const rotyre_sample *p)
{
    series *s = ((rig_sink *)user)->s;
    const int i = (int)lround(p->t / P_DT);
    if (i >= 0 && i <= P_N && fabs(p->t - i * P_DT) < 1e-9) {
        memcpy(s->F[i], p->F, sizeof p->F);
        memcpy(s->M[i], p->M, sizeof p->M);
        if (i + 1 > s->n) s->n = i + 1;
    }
    return 0;
}

/* `rotyre poster` (cli/job_roll.c): rotyre_roll_run, fixed axle, free rim, no settling, the
 * ground signal on the road's ground body */
static int poster_rig(series *s)
{
    memset(s, 0, sizeof *s);
    rotyre_tyre *t = rotyre_tyre_new();
    rotyre_road *road = rotyre_road_new();
    int st = rotyre_tyre_load(t, tir_tight) < 0;
    enum { NS = 20 * P_N + 1 }; /* the signal at 20 samples per host step */
    static double z[NS];
    for (int i = 0; i < NS; ++i) {
        rotyre_ground_state g;
        ground_at(i * P_DT / 20, &g);
        z[i] = g.pos[2];
    }
    if (!st) st = rotyre_road_ground_signal(road, 0.0, P_DT / 20, z, NS);
    rotyre_roll_opts o;
    memset(&o, 0, sizeof o);
    o.axle_height = P_H, o.duration = P_N * P_DT, o.rate = 1.0 / P_DT, o.free_rim = 1, o.settle = 0;
    rig_sink k = {s};
    rotyre_run_stats stats;
    if (!st) st = rotyre_roll_run(t, road, &o, rig_sample, &k, &stats);
    if (st) fprintf(stderr, "poster rig: %s\n", rotyre_last_error(t));
    rotyre_road_free(road);
    rotyre_tyre_free(t);
    return st;
}

static void fz_range(const series *s, double *lo, double *hi)
{
    *lo = INFINITY, *hi = -INFINITY;
    for (int i = 0; i < s->n; ++i) *lo = fmin(*lo, s->F[i][2]), *hi = fmax(*hi, s->F[i][2]);
}

static void test_poster(host *H)
{
    static series sti, nat;
    CHECK(poster_sti(H, &sti) == 0);
    CHECK(poster_native(&nat) == 0);
    double lo, hi;
    fz_range(&sti, &lo, &hi);
    fprintf(stderr,
            "poster: ground %.1f mm at %g Hz, %d host steps of %g ms: Fz %.1f .. %.1f N; relative difference to the "
            "native run with the same ground states %.3g (bit-identical: %s)\n",
            P_AMP * 1e3, P_FREQ, P_N, P_DT * 1e3, lo, hi, rel_diff(&sti, &nat), same(&sti, &nat) ? "yes" : "no");
    CHECK_MSG(same(&sti, &nat), "the extended entry and the native API differ");
    /* the ground moves the tyre: some 200 N/mm on the coarse tyre, 0.5 mm up and down */
    CHECK_MSG(hi - lo > 100.0, "Fz varies by %.1f N only", hi - lo);
}

static void test_poster_rig(host *H)
{
    static series sti, rig;
    CHECK(poster_sti(H, &sti) == 0);
    CHECK(poster_rig(&rig) == 0);
    double lo, hi, rlo, rhi, d = 0;
    fz_range(&sti, &lo, &hi);
    fz_range(&rig, &rlo, &rhi);
    for (int i = 0; i < rig.n && i < sti.n; ++i) d = fmax(d, fabs(sti.F[i][2] - rig.F[i][2]));
    fprintf(stderr,
            "poster_rig: Fz STI %.1f .. %.1f N, poster rig %.1f .. %.1f N; max |dFz| %.2f N (%.2f %% of the STI "
            "range)\n",
            lo, hi, rlo, rhi, d, 100 * d / (hi - lo));
    CHECK(rig.n == sti.n);
    CHECK_MSG(d <= 0.02 * (hi - lo) + 1.0, "STI poster and poster rig differ by %.2f N", d);
}

/* ---- the host's road routine ------------------------------------------------------------- */

/* The host's road for test_host_road: the TYDEX prototype answering with the heights of a
 * road file read through rotyre's public API, and a record of how it was called. */
static struct {
    rotyre_road *road;
    const char *chrdst; /* what CHRDST(1:NCHRDS) must say */
    int idtyre;         /* and IDTYRE */
    int dflag;          /* DFLAG to answer: 1 gradient given, 0 heights only */
    long calls, init_calls, final_calls, bad_args, fail_from;
    int warn; /* answer IERR 1 */
} HR;

static void host_road(ROTYRE_STI_TYDEX_ROAD_ARGS)
{
    (void)time, (void)ropar, (void)nropar, (void)idroad, (void)ddz;
    const size_t n = (size_t)*nchrds;
    if (*idtyre != HR.idtyre || *iflag != 1 || *nprsur < 1 || len_chrdst != SLEN || n != strlen(HR.chrdst) ||
        memcmp(chrdst, HR.chrdst, n)) {
        if (!HR.bad_args)
            fprintf(stderr, "host road called with IDTYRE %d, IFLAG %d, NPRSUR %d, NCHRDS %d, length %zu, '%.*s'\n",
                    *idtyre, *iflag, *nprsur, *nchrds, len_chrdst, (int)n, chrdst);
        ++HR.bad_args;
    }
    if (*jflag == 1) ++HR.init_calls;
    if (*jflag == 99) ++HR.final_calls;
    ++HR.calls;
    double g[2], mu;
    *ierr = rotyre_road_eval(HR.road, xy[0], xy[1], z, g, &mu) ? 2 : 0;
    if (HR.fail_from && HR.calls >= HR.fail_from) *ierr = 3;
    if (HR.warn && !*ierr) *ierr = 1;
    *nroad = 3;
    *dflag = HR.dflag;
    if (HR.dflag) dz[0] = g[0], dz[1] = g[1];
    prsurf[0] = mu;
}

static void test_host_road(host *H)
{
    enum { N = 20 };
    static series file_run, host_run;
    const seq_opts o = {1, 0, 0};
    result r;
    char tir_host[4096 + 32];
    snprintf(tir_host, sizeof tir_host, "%s/sti_host_road.tir", scratch);
    CHECK(write_file(tir_host, tir_a, "MODEL",
                     "MODEL              = 'SHELL'\nROAD_SOURCE        = 'HOST'   $ the host's ROAD routine\n") == 0);
    HR.road = rotyre_road_new();
    CHECK(HR.road && rotyre_road_load(HR.road, road_cleat) == 0);
    HR.chrdst = "host cleat";

    /* the reference: the same cleat read by the plugin from the file */
    CHECK(sti_run(H, 11, tir_a, road_cleat, &CASE_A, N, &o, &file_run) == 0);
    /* the host road with gradients: every sample is the file road's, so bit-identical */
    H->road = (void (*)(void))host_road;
    H->chrdst = HR.chrdst;
    HR.idtyre = 12, HR.dflag = 1;
    CHECK(sti_run(H, 12, tir_host, HR.chrdst, &CASE_A, N, &o, &host_run) == 0);
    double fzmin = 1e30, fzmax = -1e30;
    for (int i = 0; i < file_run.n; ++i) fzmin = fmin(fzmin, file_run.F[i][2]), fzmax = fmax(fzmax, file_run.F[i][2]);
    fprintf(stderr,
            "host road (DFLAG 1): %ld calls (JFLAG 1: %ld, 99: %ld, bad arguments %ld); Fz %.1f .. %.1f N; "
            "against the file road %.3g relative (bit-identical: %s)\n",
            HR.calls, HR.init_calls, HR.final_calls, HR.bad_args, fzmin, fzmax, rel_diff(&host_run, &file_run),
            same(&host_run, &file_run) ? "yes" : "no");
    CHECK(same(&host_run, &file_run));
    CHECK(fzmax - fzmin > 50.0);
    CHECK(HR.init_calls == 1 && HR.final_calls == 1 && HR.bad_args == 0 && HR.calls > 1000);

    /* heights only (DFLAG 0): the plugin differences them (step 1 mm; its accuracy on smooth
     * roads is test_road_function's). The cleat's four bevel corners are kinks: within 1 mm of
     * them the difference quotient averages the slopes 0 and 1, so tread elements there get a
     * tilted normal. Measured 1.6e-3 of the largest force (1.57e-3 with the error weights of
     * theory §9.1); the check allows 3x that. */
    HR.idtyre = 13, HR.dflag = 0, HR.calls = 0;
    CHECK(sti_run(H, 13, tir_host, HR.chrdst, &CASE_A, N, &o, &host_run) == 0);
    const double d0 = rel_diff(&host_run, &file_run);
    fprintf(stderr, "host road (DFLAG 0): %ld calls; against the file road %.3g relative\n", HR.calls, d0);
    CHECK_MSG(d0 > 0 && d0 < 5e-3, "differenced host road differs by %.3g", d0);

    /* ISWTCH hundreds digit 2 selects the host road whatever the file says */
    HR.idtyre = 14, HR.init_calls = 0;
    call(H, ROTYRE_STI_INIT, 14, 201, 0.0, NULL, tir_a, HR.chrdst, &r);
    EXPECT(r, ROTYRE_STI_OK, "road from the host's ROAD routine");
    CHECK(HR.init_calls == 1);
    /* and 1 the file, whatever the file says (host routine still passed: not called) */
    HR.calls = 0;
    call(H, ROTYRE_STI_INIT, 14, 101, 0.0, NULL, tir_host, road_cleat, &r);
    EXPECT(r, ROTYRE_STI_OK, "cleat_4x200.rdf");
    CHECK(HR.calls == 0);
    call(H, ROTYRE_STI_END, 14, 1, 0.0, NULL, NULL, NULL, &r);
    CHECK(HR.bad_args == 0);

    fprintf(stderr, "host road errors:\n");
    call(H, ROTYRE_STI_INIT, 15, 301, 0.0, NULL, tir_a, "", &r);
    EXPECT(r, ROTYRE_STI_FATAL, "hundreds digit 3 selects no road source");
    HR.idtyre = 15;
    HR.fail_from = HR.calls + 1; /* the init call itself fails */
    call(H, ROTYRE_STI_INIT, 15, 1, 0.0, NULL, tir_host, HR.chrdst, &r);
    EXPECT(r, ROTYRE_STI_FATAL, "host ROAD routine, JFLAG 1");
    HR.fail_from = 0;
    call(H, ROTYRE_STI_INIT, 15, 1, 0.0, NULL, tir_host, HR.chrdst, &r);
    EXPECT(r, ROTYRE_STI_OK, "ROAD routine");
    /* the host road fails during the start: IERR 2 naming the point; the tyre stays usable */
    wheel w;
    wheel_at(&CASE_A, 0.0, &w);
    HR.fail_from = HR.calls + 200;
    call(H, ROTYRE_STI_NORMAL, 15, 1, 0.0, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_ERROR, "host ROAD routine at x = ");
    CHECK(strstr(r.tyrmod, "IERR 3") != NULL);
    HR.fail_from = 0;
    call(H, ROTYRE_STI_NORMAL, 15, 1, 0.0, &w, NULL, NULL, &r);
    CHECK_MSG(r.ierr == 0 && memcmp(r.F, file_run.F[0], sizeof r.F) == 0, "after the failure: IERR %d, Fz %.6g vs %.6g",
              r.ierr, r.F[2], file_run.F[0][2]);
    /* a warning of the host road: the result stands, IERR 1 names the point */
    HR.warn = 1;
    call(H, ROTYRE_STI_DIFFERENCING, 15, 1, 0.0, &w, NULL, NULL, &r);
    EXPECT(r, ROTYRE_STI_WARNING, "host ROAD routine warned (IERR 1) at x = ");
    CHECK(memcmp(r.F, file_run.F[0], sizeof r.F) == 0);
    HR.warn = 0;
    call(H, ROTYRE_STI_END, 15, 1, 0.0, NULL, NULL, NULL, &r);
    /* ROAD_SOURCE = 'HOST' but no routine */
    H->road = NULL;
    call(H, ROTYRE_STI_INIT, 16, 1, 0.0, NULL, tir_host, HR.chrdst, &r);
    EXPECT(r, ROTYRE_STI_FATAL, "the host passed no ROAD routine");
    call(H, ROTYRE_STI_END, 16, 1, 0.0, NULL, NULL, NULL, &r);
    CHECK(H->count() == 0);
    rotyre_road_free(HR.road);
}

int main(int argc, char **argv)
{
    if (argc < 5) {
        fprintf(stderr, "usage: %s compare|difference|multi|errors LIB SRC SCRATCH\n", argv[0]);
        return 2;
    }
    src_dir = argv[3], scratch = argv[4];
    snprintf(tir_a, sizeof tir_a, "%s/data/tyres/test_coarse.tir", src_dir);
    snprintf(tir_b, sizeof tir_b, "%s/sti_coarse_2bar_%s.tir", scratch, argv[1]); /* per part: ctest -j */
    snprintf(tir_tight, sizeof tir_tight, "%s/sti_coarse_tight_%s.tir", scratch, argv[1]);
    snprintf(road_cleat, sizeof road_cleat, "%s/data/roads/cleat_4x200.rdf", src_dir);
    host H;
    if (open_host(&H, argv[2])) return 1;
    const double t0 = rt_wall_seconds();
    if (!strcmp(argv[1], "compare"))
        test_compare(&H);
    else if (!strcmp(argv[1], "difference"))
        test_difference(&H);
    else if (!strcmp(argv[1], "multi"))
        test_multi(&H);
    else if (!strcmp(argv[1], "errors"))
        test_errors(&H);
    else if (!strcmp(argv[1], "threads"))
        test_threads(&H);
    else if (!strcmp(argv[1], "poster"))
        test_poster(&H);
    else if (!strcmp(argv[1], "poster_rig"))
        test_poster_rig(&H);
    else if (!strcmp(argv[1], "host_road"))
        test_host_road(&H);
    else if (!strcmp(argv[1], "hardening"))
        test_hardening(&H);
    else
        return 2;
    fprintf(stderr, "%s: %.1f s\n", argv[1], rt_wall_seconds() - t0);
    dlclose(H.dl);
    CHECK_DONE();
}
