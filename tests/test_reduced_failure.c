/*
 * The reduced solver keeps its failures (issue 21, review against SUNDIALS' sunlinsol_klu.c),
 * coarse test tyre from the mould shape, its sparse LU made to run out of memory with the
 * failing allocator (tests/fail_alloc.h: every allocation from the first in the call on):
 *  - a transient step (GMRES with the reduced preconditioner, and the reduced solver as IDA's
 *    direct solver) returns E_NOMEM and its message carries the solver's reason, the LU's
 *    "out of memory" (it used to be E_SOLVER with IDA's "corrector convergence failed
 *    repeatedly": the LU's message was dropped and the failure retried as recoverable);
 *  - the solver itself: the set-up's flag is SUNLS_MEM_FAIL, SUNLinSolLastFlag says so, and
 *    rt_reduced_failure keeps the status and message past a later successful set-up until
 *    rt_reduced_clear_failure.
 * Usage: test_reduced_failure TYRE.tir
 */
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>

#include "check.h"
#include "fail_alloc.h"
#include "reduced.h"
#include "rig.h"
#include "rotyre/rotyre.h"
#include "transient.h"

static void transient_step(rotyre_tyre *t, const char *solver)
{
    setenv("ROTYRE_LINEAR_SOLVER", solver, 1);
    rt_err e = {{0}};
    rotyre_road *road = rotyre_road_new();
    rt_rig rig;
    CHECK_MSG(rt_rig_init(&rig, t, road, 1, &e) == ROTYRE_OK, "%s", e.msg);
    rt_transient *tr = NULL;
    CHECK_MSG(rt_transient_init(&tr, &rig.md, 0.0, rig.y, &e) == ROTYRE_OK, "%s", e.msg);
    fail_alloc_start(1, 1);
    const int st = rt_transient_advance(tr, 1e-6, &e);
    fail_alloc_stop();
    CHECK_MSG(fail_alloc_failed() > 0, "%s: the step allocated nothing", solver);
    CHECK_MSG(st == ROTYRE_E_NOMEM, "%s: status %d (%s)", solver, st, e.msg);
    CHECK_MSG(strstr(e.msg, "transient: IDA failed") && strstr(e.msg, "reduced solver: sparse LU") &&
                  strstr(e.msg, "out of memory"),
              "%s: %s", solver, e.msg);
    fprintf(stderr, "%s: %s\n", solver, e.msg);
    rt_transient_free(tr);
    rt_rig_free(&rig);
    rotyre_road_free(road);
    unsetenv("ROTYRE_LINEAR_SOLVER");
}

static void solver_keeps_failure(rotyre_tyre *t)
{
    rt_err e = {{0}};
    rotyre_road *road = rotyre_road_new();
    rt_rig rig;
    CHECK_MSG(rt_rig_init(&rig, t, road, 1, &e) == ROTYRE_OK, "%s", e.msg);
    SUNContext ctx;
    CHECK(SUNContext_Create(NULL, &ctx) == 0);
    SUNLinearSolver S = NULL;
    CHECK_MSG(rt_reduced_solver(&S, &rig.md, NULL, ctx, &e) == ROTYRE_OK, "%s", e.msg);
    const char *msg = NULL;
    CHECK(rt_reduced_failure(S, &msg) == 0 && msg && !msg[0]);
    fail_alloc_start(1, 1);
    int st = rt_reduced_setup_at(S, 0.0, rig.y, 1e4);
    fail_alloc_stop();
    CHECK_MSG(st == SUNLS_MEM_FAIL, "set-up flag %d", st);
    CHECK(SUNLinSolLastFlag(S) == SUNLS_MEM_FAIL);
    CHECK(rt_reduced_failure(S, &msg) == ROTYRE_E_NOMEM);
    CHECK_MSG(strstr(msg, "reduced solver: sparse LU") && strstr(msg, "out of memory"), "%s", msg);
    st = rt_reduced_setup_at(S, 0.0, rig.y, 1e4); /* memory again: it factors */
    CHECK_MSG(st == SUNLS_SUCCESS, "set-up flag %d", st);
    CHECK(SUNLinSolLastFlag(S) == SUNLS_SUCCESS);
    CHECK(rt_reduced_failure(S, &msg) == ROTYRE_E_NOMEM && strstr(msg, "out of memory"));
    rt_reduced_clear_failure(S);
    CHECK(rt_reduced_failure(S, &msg) == 0 && !msg[0]);
    SUNLinSolFree(S);
    SUNContext_Free(&ctx);
    rt_rig_free(&rig);
    rotyre_road_free(road);
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) == ROTYRE_OK, "%s", rotyre_last_error(t));
    transient_step(t, "krylov");
    transient_step(t, "reduced");
    solver_keeps_failure(t);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
