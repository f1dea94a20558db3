/*
 * Out of memory in the linearisation (issue 21), coarse test tyre at its steady free rolling
 * (4000 N, solved once outside the count). The call swept is rt_linearise, which makes the
 * whole linear model once (the state matrix, the patch inputs, B, B', C, D, D', the names):
 * free rim with a 3 x 3 road patch, 2224 allocations when written (2188 of them the state
 * and input names), and driven rim with the inner-friction states (3076). With allocation k
 * failed (alone, or with all after it) it must return E_NOMEM with an out-of-memory message,
 * leak nothing, not crash and leave the steady state usable: past the last allocation it
 * gives the clean run's model to the bit.
 * In CI k runs over the first and the last allocation of each call-stack context; with
 * --every (label validation) over every k, and the public rotyre_linearise (standing, the
 * steady state and the Eulerian model included) over the first and last of each context.
 * Usage: test_oom_linearise TYRE.tir SPEED [--every]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "linearise.h"
#include "oom_sweep.h"
#include "rotyre/rotyre.h"
#include "steady_rolling.h"
#include "tyre_internal.h"

typedef struct lin_case {
    rt_rolling *R;
    rt_lin_opts o;
    rt_linear L, clean;
    int have_clean;
} lin_case;

static int same_csc(const rt_csc *a, const rt_csc *b)
{
    if (a->nrows != b->nrows || a->ncols != b->ncols || a->p[a->ncols] != b->p[b->ncols]) return 0;
    const size_t nz = (size_t)a->p[a->ncols];
    return !memcmp(a->p, b->p, ((size_t)a->ncols + 1) * sizeof *a->p) && !memcmp(a->i, b->i, nz * sizeof *a->i) &&
           !memcmp(a->x, b->x, nz * sizeof *a->x);
}

static int same_model(const rt_linear *a, const rt_linear *b)
{
    const rt_lti *s = &a->sys, *t = &b->sys;
    if (s->nx != t->nx || s->nu != t->nu || s->ny != t->ny) return 0;
    for (int k = 0; k < s->nx; ++k)
        if (strcmp(a->state_names[k], b->state_names[k])) return 0;
    for (int k = 0; k < s->nu; ++k)
        if (strcmp(a->input_names[k], b->input_names[k])) return 0;
    return same_csc(&s->A, &t->A) && same_csc(&s->B, &t->B) && same_csc(&s->Bp, &t->Bp) && same_csc(&s->C, &t->C) &&
           same_csc(&s->D, &t->D) && same_csc(&s->Dp, &t->Dp) && !memcmp(a->y0, b->y0, sizeof a->y0);
}

static int run_linearise(void *user, char *msg, size_t size)
{
    lin_case *c = user;
    rt_err e = {{0}};
    const int st = rt_linearise(&c->R->E, c->R->y, &c->o, &c->L, &e);
    snprintf(msg, size, "%s", e.msg);
    return st;
}

static int after_linearise(void *user, int status, char *msg, size_t size)
{
    lin_case *c = user;
    int bad = 0;
    if (status >= 0 && c->have_clean) {
        bad = !same_model(&c->L, &c->clean);
        if (bad) snprintf(msg, size, "the model differs from the clean run's");
        rt_linear_free(&c->L);
    } else if (status >= 0) {
        c->clean = c->L, c->have_clean = 1; /* the first run, before the sweeps */
        memset(&c->L, 0, sizeof c->L);
    }
    return bad ? -1 : 0;
}

static int sweep_linearise(rt_rolling *R, const char *name, const rt_lin_opts *o, int every, int modes)
{
    lin_case c = {.R = R, .o = *o};
    char msg[1024], why[256];
    const int st = run_linearise(&c, msg, sizeof msg);
    int bad = after_linearise(&c, st, why, sizeof why) || st < 0;
    CHECK_MSG(!bad, "%s: %s", name, msg);
    for (int all_after = 0; !bad && all_after < modes; ++all_after) {
        const oom_call call = {name, run_linearise, after_linearise, &c};
        const oom_opts oo = {every, all_after};
        bad += oom_sweep(&call, &oo);
    }
    rt_linear_free(&c.clean);
    return bad;
}

/* the public call, standing (the cheapest steady state), a fresh linear handle each time */
static int run_public(void *user, char *msg, size_t size)
{
    rotyre_tyre *t = user;
    rotyre_linear *m = rotyre_linear_new();
    if (!m) {
        snprintf(msg, size, "rotyre_linear_new: NULL (out of memory)");
        return ROTYRE_E_NOMEM;
    }
    const rotyre_linearise_opts o = {.load = 4000, .speed = 0, .patch_nx = 3, .patch_ny = 3};
    const int st = rotyre_linearise(m, t, &o);
    snprintf(msg, size, "%s", rotyre_last_error(m));
    rotyre_linear_free(m);
    return st;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 3);
    const int every = oom_every(argc, argv);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) == ROTYRE_OK, "%s", rotyre_last_error(t));
    rt_err e = {{0}};
    rt_rolling R;
    CHECK_MSG(rt_rolling_init(&R, t, NULL, &e) == ROTYRE_OK, "%s", e.msg);
    const rt_rolling_opts ro = {atof(argv[2]), 4000, 0, 0};
    CHECK_MSG(rt_rolling_solve(&R, &ro, &e) == ROTYRE_OK, "%s", e.msg);
    const rt_lin_opts patch = {.rim = RT_LIN_RIM_FREE, .patch_nx = 3, .patch_ny = 3};
    const rt_lin_opts driven = {.rim = RT_LIN_RIM_DRIVEN, .inner_friction = 1};
    CHECK(sweep_linearise(&R, "rt_linearise (free rim, 3 x 3 patch)", &patch, every, 2) == 0);
    CHECK(sweep_linearise(&R, "rt_linearise (driven rim, inner friction)", &driven, every, every ? 1 : 2) == 0);
    rt_rolling_free(&R);
    if (every) {
        const oom_call call = {"rotyre_linearise (standing, 3 x 3 patch)", run_public, NULL, t};
        const oom_opts o = {0, 0};
        CHECK(oom_sweep(&call, &o) == 0);
    }
    rotyre_tyre_free(t);
    CHECK_DONE();
}
