/*
 * The transient's set-up errors (issue 21, review against SUNDIALS' examples), coarse test
 * tyre, the integrator started from the mould shape:
 *  - an unknown ROTYRE_LINEAR_SOLVER is an error that names the accepted values (it used to
 *    mean "reduced"); krylov, reduced, full, unset and empty start;
 *  - an IDASet* call that IDA refuses is a located error with IDA's reason (IDASetMaxStep of a
 *    negative MAX_STEP, bypassing the file's check, used to be skipped silently; a stop time
 *    behind the integrator's time, IDASetStopTime, returned a status without a message and
 *    the stepping API dropped it).
 * Usage: test_transient_errors TYRE.tir
 */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rig.h"
#include "rotyre/rotyre.h"
#include "transient.h"

/* rt_transient_init on a fresh rig of t with ROTYRE_LINEAR_SOLVER = solver (NULL: unset) */
static int init_with(rotyre_tyre *t, const char *solver, rt_err *e)
{
    if (solver) setenv("ROTYRE_LINEAR_SOLVER", solver, 1);
    else unsetenv("ROTYRE_LINEAR_SOLVER");
    rotyre_road *road = rotyre_road_new();
    rt_rig rig;
    int st = rt_rig_init(&rig, t, road, 1, e);
    if (!st) {
        rt_transient *tr = NULL;
        st = rt_transient_init(&tr, &rig.md, 0.0, rig.y, e);
        rt_transient_free(tr);
        rt_rig_free(&rig);
    }
    rotyre_road_free(road);
    unsetenv("ROTYRE_LINEAR_SOLVER");
    return st;
}

static void linear_solver_names(rotyre_tyre *t)
{
    rt_err e = {{0}};
    const char *good[] = {"krylov", "reduced", "full", ""};
    for (int k = 0; k < 4; ++k) CHECK_MSG(init_with(t, good[k], &e) == ROTYRE_OK, "'%s': %s", good[k], e.msg);
    CHECK_MSG(init_with(t, NULL, &e) == ROTYRE_OK, "unset: %s", e.msg);
    e.msg[0] = '\0';
    const int st = init_with(t, "klu", &e);
    CHECK_MSG(st == ROTYRE_E_ARG, "ROTYRE_LINEAR_SOLVER=klu: status %d (%s)", st, e.msg);
    CHECK_MSG(strstr(e.msg, "ROTYRE_LINEAR_SOLVER") && strstr(e.msg, "'klu'") && strstr(e.msg, "krylov") &&
                  strstr(e.msg, "reduced") && strstr(e.msg, "full"),
              "%s", e.msg);
    fprintf(stderr, "unknown linear solver: %s\n", e.msg);
}

static void refused_max_step(rotyre_tyre *t)
{
    rt_err e = {{0}};
    const double h = t->p.max_step;
    t->p.max_step = -1e-3; /* the file's range check would refuse it: as a host's bad value would reach IDA */
    const int st = init_with(t, NULL, &e);
    t->p.max_step = h;
    CHECK_MSG(st == ROTYRE_E_SOLVER, "MAX_STEP -1 ms: status %d (%s)", st, e.msg);
    CHECK_MSG(strstr(e.msg, "transient: IDASetMaxStep failed") && strstr(e.msg, "hmax"), "%s", e.msg);
    fprintf(stderr, "refused IDASetMaxStep: %s\n", e.msg);
}

static void stop_time_behind(rotyre_tyre *t)
{
    rt_err e = {{0}};
    rotyre_road *road = rotyre_road_new();
    rt_rig rig;
    CHECK_MSG(rt_rig_init(&rig, t, road, 1, &e) == ROTYRE_OK, "%s", e.msg);
    rt_transient *tr = NULL;
    CHECK_MSG(rt_transient_init(&tr, &rig.md, 0.0, rig.y, &e) == ROTYRE_OK, "%s", e.msg);
    CHECK_MSG(rt_transient_advance(tr, 2e-6, &e) == ROTYRE_OK, "%s", e.msg);
    CHECK(rt_transient_set_stop(tr, 1e-5, &e) == ROTYRE_OK);
    e.msg[0] = '\0';
    const int st = rt_transient_set_stop(tr, 1e-6, &e); /* behind the integrator's time */
    CHECK_MSG(st == ROTYRE_E_SOLVER, "status %d", st);
    CHECK_MSG(strstr(e.msg, "transient: IDASetStopTime failed") && strstr(e.msg, "behind"), "%s", e.msg);
    fprintf(stderr, "refused IDASetStopTime: %s\n", e.msg);
    rt_transient_free(tr);
    rt_rig_free(&rig);
    rotyre_road_free(road);
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) == ROTYRE_OK, "%s", rotyre_last_error(t));
    linear_solver_names(t);
    refused_max_step(t);
    stop_time_behind(t);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
