/*
 * Out of memory in the model build (issue 21), coarse test tyre. The call swept is the
 * cheapest that makes every piece of the nonlinear model once: the rig (mesh, model, static
 * solver with its Jacobian pattern), one static equilibrium (the stiffness's sparse LU and
 * its nested-dissection ordering), the transient (IDA, the reduced solver with its combined
 * pattern, or the full Jacobian for ROTYRE_LINEAR_SOLVER=full) and one transient step (the
 * reduced matrix's LU): 325 allocations with the krylov and reduced solvers, 375 with full,
 * when written. With allocation k failed (alone, or with all after it), each run must return
 * E_NOMEM with an out-of-memory message, leak nothing and not crash; past the last one it
 * gives the clean run's state to the bit.
 * In CI k runs over the first and the last allocation of each call-stack context (116 of
 * them; 91 with full), the reference solvers' with the k-th allocation alone. With --every
 * (label validation): every k, both ways, each solver; and the public rotyre_sim_start and
 * rotyre_static_run by contexts (a fresh tyre each; the clean run's forces to the bit).
 * Usage: test_oom_build TYRE.tir [--every]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "oom_sweep.h"
#include "rig.h"
#include "rotyre/rotyre.h"
#include "transient.h"

typedef struct build_case {
    rotyre_tyre *t;
    /* what a run made, freed by after_build (outside the count, so that it can compare) */
    rotyre_road *road;
    rt_rig rig;
    int have_rig;
    rt_transient *tr;
    double *y_clean; /* the state after the clean run's step */
} build_case;

/* the first quarter of the inflation: one static equilibrium (its LU and ordering) */
static int first_inflation_step(rt_rig *rig, rt_err *e)
{
    rt_model *md = &rig->md;
    const double P = rig->tyre->p.inflation_pressure;
    md->pressure = 0.25 * P;
    int it = 0;
    return rt_static_equilibrium(&rig->S, md, 0.0, rig->y, 1e-6 * P * md->mesh.cells[md->mesh.ncells / 2].area, 30,
                                 &it, e);
}

static int run_build(void *user, char *msg, size_t size)
{
    build_case *c = user;
    rt_err e = {{0}};
    if (!(c->road = rotyre_road_new())) {
        snprintf(msg, size, "rotyre_road_new: NULL (out of memory)");
        return ROTYRE_E_NOMEM;
    }
    int st = rt_rig_init(&c->rig, c->t, c->road, 1, &e);
    c->have_rig = !st;
    if (!st) st = first_inflation_step(&c->rig, &e);
    if (!st) st = rt_transient_init(&c->tr, &c->rig.md, 0.0, c->rig.y, &e);
    if (!st) st = rt_transient_advance(c->tr, 1e-6, &e);
    snprintf(msg, size, "%s", e.msg);
    return st;
}

static int after_build(void *user, int status, char *msg, size_t size)
{
    build_case *c = user;
    int bad = 0;
    if (status >= 0) {
        const size_t n = (size_t)c->rig.md.n;
        if (!c->y_clean && (c->y_clean = malloc(n * sizeof *c->y_clean))) /* the first run, before the sweeps */
            memcpy(c->y_clean, rt_transient_state(c->tr), n * sizeof *c->y_clean);
        bad = !c->y_clean || memcmp(c->y_clean, rt_transient_state(c->tr), n * sizeof *c->y_clean);
        if (bad) snprintf(msg, size, "the state after the step differs from the clean run's");
    }
    rt_transient_free(c->tr);
    if (c->have_rig) rt_rig_free(&c->rig);
    rotyre_road_free(c->road);
    c->tr = NULL, c->road = NULL, c->have_rig = 0;
    return bad ? -1 : 0;
}

/* modes: 1 the k-th allocation alone, 2 also all from it on */
static int sweep_build(rotyre_tyre *t, const char *solver, int every, int modes)
{
    if (solver) setenv("ROTYRE_LINEAR_SOLVER", solver, 1);
    else unsetenv("ROTYRE_LINEAR_SOLVER");
    char name[64];
    snprintf(name, sizeof name, "model build (%s)", solver ? solver : "krylov, the default");
    build_case c = {.t = t};
    char msg[1024], why[256];
    const int st = run_build(&c, msg, sizeof msg); /* the reference state */
    const int after_bad = after_build(&c, st, why, sizeof why);
    int bad = st < 0 || after_bad;
    CHECK_MSG(!bad, "%s: %s", name, msg);
    for (int all_after = 0; all_after < modes; ++all_after) {
        const oom_call call = {name, run_build, after_build, &c};
        const oom_opts o = {every, all_after};
        bad += oom_sweep(&call, &o);
    }
    free(c.y_clean);
    unsetenv("ROTYRE_LINEAR_SOLVER");
    return bad;
}

/* the public entry points on a fresh tyre each (rotyre_static_run keeps its arrays in it) */
typedef struct public_case {
    const char *path;
    int sim;              /* 1: rotyre_sim_start, 0: rotyre_static_run */
    rotyre_tyre *t;
    double F[3];          /* the run's forces (static: load, deflection, stiffness) */
    double F_clean[3];
    int have_clean;
} public_case;

static int fresh_tyre(public_case *c)
{
    rotyre_tyre_free(c->t);
    c->t = rotyre_tyre_new();
    return c->t && rotyre_tyre_load(c->t, c->path) == ROTYRE_OK ? 0 : -1;
}

static int run_sim_start(public_case *c, char *msg, size_t size)
{
    rotyre_sim *s = rotyre_sim_new();
    if (!s) {
        snprintf(msg, size, "rotyre_sim_new: NULL (out of memory)");
        return ROTYRE_E_NOMEM;
    }
    rotyre_wheel_state k;
    memset(&k, 0, sizeof k);
    k.c[2] = 0.30; /* about 4 kN on the coarse tyre */
    k.R[0] = k.R[4] = k.R[8] = 1.0;
    rotyre_wheel_output o;
    const int st = rotyre_sim_start(s, c->t, NULL, 0.0, &k, 0, &o);
    snprintf(msg, size, "%s", rotyre_last_error(s));
    if (st >= 0) memcpy(c->F, o.F, sizeof c->F);
    rotyre_sim_free(s);
    return st;
}

static int run_static(public_case *c, char *msg, size_t size)
{
    const rotyre_static_opts o = {4000.0, 0.0, 0.0, 0, 0};
    rotyre_static_result r;
    const int st = rotyre_static_run(c->t, NULL, &o, &r);
    snprintf(msg, size, "%s", rotyre_last_error(c->t));
    if (st >= 0) c->F[0] = r.load, c->F[1] = r.deflection, c->F[2] = r.vertical_stiffness;
    return st;
}

static int run_public(void *user, char *msg, size_t size)
{
    public_case *c = user;
    return c->sim ? run_sim_start(c, msg, size) : run_static(c, msg, size);
}

static int after_public(void *user, int status, char *msg, size_t size)
{
    public_case *c = user;
    int bad = 0;
    if (status >= 0) {
        if (!c->have_clean) memcpy(c->F_clean, c->F, sizeof c->F), c->have_clean = 1;
        bad = memcmp(c->F, c->F_clean, sizeof c->F) != 0;
        if (bad) snprintf(msg, size, "the results differ from the clean run's");
    }
    return fresh_tyre(c) || bad ? -1 : 0;
}

static int sweep_public(const char *path, int sim)
{
    public_case c = {.path = path, .sim = sim};
    char msg[1024], why[256];
    int bad = fresh_tyre(&c);
    const int st = run_public(&c, msg, sizeof msg); /* the reference results */
    bad |= after_public(&c, st, why, sizeof why) || st < 0;
    CHECK_MSG(!bad, "%s: %s", sim ? "rotyre_sim_start" : "rotyre_static_run", msg);
    for (int all_after = 0; all_after < 2; ++all_after) {
        const oom_call call = {sim ? "rotyre_sim_start" : "rotyre_static_run", run_public, after_public, &c};
        const oom_opts o = {0, all_after}; /* by contexts: each run takes the whole preload */
        bad += oom_sweep(&call, &o);
    }
    rotyre_tyre_free(c.t);
    return bad;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    const int every = oom_every(argc, argv);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) == ROTYRE_OK, "%s", rotyre_last_error(t));
    /* CI: the default solver both ways, the reference solvers with the k-th allocation alone */
    CHECK(sweep_build(t, NULL, every, 2) == 0);
    CHECK(sweep_build(t, "reduced", every, every ? 2 : 1) == 0);
    CHECK(sweep_build(t, "full", every, every ? 2 : 1) == 0);
    rotyre_tyre_free(t);
    if (every) {
        CHECK(sweep_public(argv[1], 1) == 0);
        CHECK(sweep_public(argv[1], 0) == 0);
    }
    CHECK_DONE();
}
