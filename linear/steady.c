/* Newton on the Eulerian residual (docs/theory.md §15.3). */
#include "steady.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sparse_lu.h"
#include "rotyre/rotyre.h"

#define STEADY_REUSE_RATIO 0.3

typedef struct newton_ws {
    rt_lu lu;
    double *F, *dy, *rhs, *yt, *Ft;
    char *frozen;
} newton_ws;

static void ws_free(newton_ws *w)
{
    rt_lu_free(&w->lu);
    free(w->F), free(w->dy), free(w->rhs), free(w->yt), free(w->Ft), free(w->frozen);
}

/* frozen rows become identity rows: their unknowns do not move */
static int freeze_rows(rt_euler *E, const char *frozen, rt_err *e)
{
    for (int c = 0; c < E->n; ++c) {
        int diag = !frozen[c];
        for (int64_t q = E->Ap[c]; q < E->Ap[c + 1]; ++q) {
            const int64_t r = E->Ai[q];
            if (!frozen[r]) continue;
            E->Ax[q] = r == c ? 1.0 : 0.0;
            if (r == c) diag = 1;
        }
        if (!diag) return rt_err_set(e, ROTYRE_E_STATE, "steady state: state %d has no diagonal entry", c);
    }
    return ROTYRE_OK;
}

/* one Newton solve at the current operating point; returns 0 when converged */
/* the largest relative block residual among the blocks with unknowns (a frozen block's
 * residual cannot be changed by Newton; it is reported, not iterated on) */
static double active_residual(const rt_euler *E, const newton_ws *w, const double *F, double block[4])
{
    rt_euler_relative_residual(E, F, block);
    const rt_model *md = E->md;
    const int first[4] = {md->off_x, md->off_v, md->off_ef, md->off_zb};
    double worst = 0;
    for (int b = 0; b < 4; ++b) {
        const int k = first[b];
        if (k < E->n && !w->frozen[k]) worst = fmax(worst, block[b]);
    }
    return worst;
}

static int newton(rt_euler *E, double *y, const rt_steady_opts *o, newton_ws *w, rt_steady_report *r, rt_err *e)
{
    const int n = E->n;
    rt_euler_rhs(E, y, w->F);
    double res = active_residual(E, w, w->F, r->block);
    /* modified Newton: the factorisation is kept while each iteration cuts the residual at
     * least STEADY_REUSE_RATIO times (as in statics, §10); a kept one that does not descend
     * is replaced before giving up */
    int fresh = 0, have = 0;
    double ratio = 1.0;
    for (int it = 0; it < o->maxit; ++it) {
        r->residual = res;
        if (res <= o->tol) return ROTYRE_OK;
        int st;
        if (!have || ratio > STEADY_REUSE_RATIO) {
            st = rt_euler_jacobian(E, y, e);
            if (!st) st = freeze_rows(E, w->frozen, e);
            if (st) return st;
            st = rt_lu_factor(&w->lu, n, E->Ap, E->Ai, E->Ax, e);
            ++r->factorisations;
            if (st) return rt_err_prefix(e, st, "steady state: the Eulerian Jacobian");
            have = fresh = 1;
        } else {
            fresh = 0;
        }
        for (int k = 0; k < n; ++k) w->rhs[k] = w->frozen[k] ? 0.0 : -w->F[k];
        st = rt_lu_solve(&w->lu, E->Ax, w->rhs, w->dy, 0, e);
        if (st) return st;
        /* backtracking on the relative residual */
        double lam = 1.0, rt = INFINITY, blk[4];
        for (int bt = 0; bt < 8; ++bt, lam *= 0.5) {
            for (int k = 0; k < n; ++k) w->yt[k] = y[k] + lam * w->dy[k];
            const int ms = rt_euler_rhs(E, w->yt, w->Ft);
            rt = ms < 0 ? INFINITY : active_residual(E, w, w->Ft, blk);
            if (rt < res) break;
        }
        ++r->newton;
        if (!(rt < res) && !fresh) {
            ratio = 1.0; /* a kept factorisation: try a fresh one */
            continue;
        }
        if (!(rt < res)) return ROTYRE_E_SOLVER; /* no descent: the caller may continue in spin */
        ratio = rt / res;
        memcpy(y, w->yt, (size_t)n * sizeof *y);
        memcpy(w->F, w->Ft, (size_t)n * sizeof *w->F);
        memcpy(r->block, blk, sizeof blk);
        res = rt;
    }
    r->residual = res;
    return res <= o->tol ? ROTYRE_OK : ROTYRE_E_SOLVER;
}

int rt_steady_solve(rt_euler *E, double *y, const rt_steady_opts *opts, rt_steady_report *r, rt_err *e)
{
    rt_steady_opts o = {1e-10, 30, 0, 0, 0};
    if (opts) {
        o = *opts;
        if (!(o.tol > 0)) o.tol = 1e-10;
        if (o.maxit <= 0) o.maxit = 30;
    }
    rt_steady_report rep;
    memset(&rep, 0, sizeof rep);
    const int n = E->n;
    const rt_model *md = E->md;
    newton_ws w;
    memset(&w, 0, sizeof w);
    rt_lu_init(&w.lu);
    w.F = malloc((size_t)n * sizeof *w.F), w.dy = malloc((size_t)n * sizeof *w.dy);
    w.rhs = malloc((size_t)n * sizeof *w.rhs);
    w.yt = malloc((size_t)n * sizeof *w.yt), w.Ft = malloc((size_t)n * sizeof *w.Ft);
    w.frozen = calloc((size_t)n, 1);
    double *y0 = malloc((size_t)n * sizeof *y0);
    if (!w.F || !w.dy || !w.rhs || !w.yt || !w.Ft || !w.frozen || !y0) {
        ws_free(&w), free(y0);
        return rt_err_set(e, ROTYRE_E_NOMEM, "steady state: out of memory");
    }
    if (o.freeze_friction)
        for (int k = md->off_ef; k < md->off_zb; ++k) w.frozen[k] = 1;
    if (o.freeze_bristles)
        for (int k = md->off_zb; k < md->off_rim; ++k) w.frozen[k] = 1;
    if (o.freeze_rim)
        for (int k = md->off_rim; k < n; ++k) w.frozen[k] = 1;
    memcpy(y0, y, (size_t)n * sizeof *y);
    int st = newton(E, y, &o, &w, &rep, e);
    if (st == ROTYRE_E_SOLVER && E->omega0 != 0.0 && !E->free_rim) { /* a free rim's caller continues itself */
        /* continuation in the spin: from rest to the target in growing steps */
        const double target = E->omega0, speed = E->speed;
        memcpy(y, y0, (size_t)n * sizeof *y);
        int steps = 4;
        for (int attempt = 0; attempt < 3 && st; ++attempt, steps *= 3) {
            memcpy(y, y0, (size_t)n * sizeof *y);
            st = ROTYRE_OK;
            for (int k = 1; k <= steps && !st; ++k) {
                rt_euler_set_operating(E, target * k / steps, speed * k / steps);
                rt_euler_stream_velocities(E, y);
                st = newton(E, y, &o, &w, &rep, e);
                ++rep.continuation_steps;
            }
        }
        rt_euler_set_operating(E, target, speed);
        if (st) memcpy(y, y0, (size_t)n * sizeof *y); /* nothing better than the start */
    }
    if (!st) {
        /* the final figures over every block, frozen ones included */
        rt_euler_rhs(E, y, w.F);
        rep.residual = rt_euler_relative_residual(E, w.F, rep.block);
    }
    if (st && st != ROTYRE_E_SOLVER) {
        /* a hard failure (singular, out of memory) keeps its message */
    } else if (st) {
        st = rt_err_set(e, ROTYRE_E_SOLVER,
                        "steady state at %g rad/s, %g m/s: Newton stalled at relative residual %.3g (positions %.2g, "
                        "velocities %.2g, friction %.2g, bristles %.2g) after %d iterations",
                        E->omega0, E->speed, rep.residual, rep.block[0], rep.block[1], rep.block[2], rep.block[3],
                        rep.newton);
    }
    if (r) *r = rep;
    ws_free(&w);
    free(y0);
    return st;
}
