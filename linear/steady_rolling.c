/* Steady free rolling: static preload, continuation in speed, Newton with the axle height bordered (§15.6). */
#include "steady_rolling.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"
#include "steady.h"

/* relative residual of the first stage, the inner friction frozen (shipped tyre, 20 -> 25 /
 * 30 / 35 / 40 m/s: 1e-2 / 1e-3 / 1e-5 gave 2.03 / 2.07 / 2.09 s at 25 and 2.73 / 2.73 / 3.31 s
 * at 40, against 3.97 and 6.45 s without the stage) */
#define ROLLING_FROZEN_TOL 1e-3

int rt_rolling_init(rt_rolling *R, rotyre_tyre *t, const rt_road *road, rt_err *e)
{
    memset(R, 0, sizeof *R);
    rt_steady_cache_init(&R->cache);
    if (!road) {
        R->own_road = rt_road_new();
        if (!R->own_road) return rt_err_set(e, ROTYRE_E_NOMEM, "steady rolling: out of memory");
        road = R->own_road;
    }
    int st = rt_rig_init(&R->rig, t, road, 1, e);
    if (!st) st = rt_rig_inflate(&R->rig, e);
    if (st) {
        rt_rig_free(&R->rig);
        rt_road_free(R->own_road);
        R->own_road = NULL;
    }
    return st;
}

void rt_rolling_free(rt_rolling *R)
{
    rt_steady_cache_free(&R->cache);
    rt_euler_free(&R->E);
    rt_rig_free(&R->rig);
    rt_road_free(R->own_road);
    free(R->y), free(R->y_pre);
    memset(R, 0, sizeof *R);
}

/* the border of the steady problem: the axle height, closed by Fz = load */
static void set_axle_height(void *user, double h)
{
    rt_rolling *R = user;
    R->rig.line.c0[2] = h;
}

static double spindle_fz(void *user)
{
    const rt_rolling *R = user;
    return R->rig.md.spindle.F[2];
}

int rt_rolling_solve_load(rt_rolling *R, double load, double tol, double *h, rt_err *e)
{
    rt_model *md = &R->rig.md;
    /* rigid predictor: the free nodes follow the rim to the start height */
    const double dz = *h - R->rig.line.c0[2];
    for (int f = 0; f < md->mesh.nfree; ++f) R->y[md->off_x + 3 * f + 2] += dz;
    R->rig.line.c0[2] = *h;
    /* at rest the inner-friction and bristle rate equations hold for any state (no strain
     * rate, no slip, no transport): those states stay as they are (§15.3) */
    const int rest = R->E.omega0 == 0.0;
    rt_steady_border bd = {h, set_axle_height, spindle_fz, R, load, load, 1e-6, tol, 0.0};
    rt_steady_report rep;
    if (!rest) {
        /* the inner-friction fields hardly depend on the speed (a rate-independent law, §5b),
         * but a Newton step on everything overshoots them where the strain rate turns: first
         * Newton with them frozen to a loose tolerance, then on everything (§15.6) */
        rt_steady_border b1 = bd;
        b1.tol_rel = ROLLING_FROZEN_TOL;
        rt_steady_opts s1 = {ROLLING_FROZEN_TOL, 40, 1, 0, 0, &R->cache, &b1};
        const int st1 = rt_steady_solve(&R->E, R->y, &s1, &rep, e);
        R->newton += rep.newton;
        R->factorisations += rep.factorisations;
        /* a stall here leaves the best state reached (Newton only accepts descent) */
        if (st1 && st1 != ROTYRE_E_SOLVER)
            return rt_err_prefix(e, st1, "steady rolling: Newton with the inner friction frozen");
    }
    rt_steady_opts so = {1e-10, 40, rest, rest, rest, &R->cache, &bd};
    const int st = rt_steady_solve(&R->E, R->y, &so, &rep, e);
    R->newton += rep.newton;
    R->factorisations += rep.factorisations;
    R->residual = rep.residual;
    R->rig.line.c0[2] = *h;
    if (st == ROTYRE_E_SOLVER)
        return rt_err_set(e, st, "%s; Fz %.6g N for %g N (relative %.2g)", e->msg, md->spindle.F[2], load, bd.residual);
    return st;
}

void rt_rolling_results(rt_rolling *R, double speed, double h)
{
    rt_model *md = &R->rig.md;
    rt_euler_rhs(&R->E, R->y, R->E.g);
    const rt_spindle *sp = &md->spindle;
    R->omega0 = R->E.omega0;
    R->speed = speed;
    R->axle_height = h;
    R->Fx = sp->F[0], R->Fy = sp->F[1], R->Fz = sp->F[2], R->My = sp->M[1];
    R->effective_radius = R->omega0 > 0 ? speed / R->omega0 : NAN;
    R->rolling_resistance = R->Fz != 0 ? -R->Fx / R->Fz : NAN;
    double ctr[2];
    rt_footprint_extent(md, R->rig.line.toe, &R->footprint_length, &R->footprint_width, ctr);
}

int rt_rolling_preload(rt_rolling *R, double load, rt_err *e)
{
    if (!(load > 0) || !isfinite(load)) return rt_err_set(e, ROTYRE_E_ARG, "steady rolling: load %g N", load);
    if (R->ready) {
        if (load == R->load) return ROTYRE_OK;
        return rt_err_set(e, ROTYRE_E_STATE, "steady rolling: another load needs a fresh start");
    }
    rt_rig *rig = &R->rig;
    rt_model *md = &rig->md;
    int st = rt_rig_static_load(rig, load, 0, NULL, NULL, NULL, e);
    if (st) return rt_err_prefix(e, st, "steady rolling: static preload");
    /* the free-rim layout: rim angle (pinned) and spin appended */
    const int rim_old = md->off_rim;
    md->spin = RT_SPIN_FREE;
    rt_model_layout(md, e);
    R->y = calloc((size_t)md->n, sizeof *R->y);
    if (!R->y) return rt_err_set(e, ROTYRE_E_NOMEM, "steady rolling: out of memory");
    memcpy(R->y, rig->y, (size_t)rim_old * sizeof *R->y);
    st = rt_euler_init(&R->E, md, &rig->line, e);
    if (st) return st;
    R->ready = 1;
    R->load = load;
    R->speed = 0.0;
    R->axle_height = rig->axle_height;
    R->effective_radius = md->p->unloaded_radius - (rig->inflated_radius - rig->axle_height) / 3.0;
    /* the static state is the steady state at rest */
    rt_euler_set_operating(&R->E, 0.0, 0.0);
    R->at_rest_unpolished = 1;
    if (!(R->y_pre = malloc((size_t)md->n * sizeof *R->y_pre)))
        return rt_err_set(e, ROTYRE_E_NOMEM, "steady rolling: out of memory");
    memcpy(R->y_pre, R->y, (size_t)md->n * sizeof *R->y_pre);
    R->h_pre = R->axle_height, R->re_pre = R->effective_radius;
    return ROTYRE_OK;
}

int rt_rolling_restart(rt_rolling *R, rt_err *e)
{
    if (!R->ready || !R->y_pre) return rt_err_set(e, ROTYRE_E_STATE, "steady rolling: restart before a preload");
    memcpy(R->y, R->y_pre, (size_t)R->E.n * sizeof *R->y);
    R->speed = 0.0, R->omega0 = 0.0;
    R->axle_height = R->h_pre, R->effective_radius = R->re_pre;
    R->rig.line.c0[2] = R->h_pre;
    rt_euler_set_operating(&R->E, 0.0, 0.0);
    R->at_rest_unpolished = 1;
    R->cache.valid = 0;
    return ROTYRE_OK;
}

int rt_rolling_solve(rt_rolling *R, const rt_rolling_opts *o, rt_err *e)
{
    if (!(o->load > 0) || !(o->speed >= 0) || !isfinite(o->speed))
        return rt_err_set(e, ROTYRE_E_ARG, "steady rolling: load %g N, speed %g m/s", o->load, o->speed);
    const double tol = o->load_tol > 0 ? o->load_tol : 1e-9;
    rt_rig *rig = &R->rig;
    rt_model *md = &rig->md;
    int st = rt_rolling_preload(R, o->load, e);
    if (st) return st;
    /* continue from the last steady state (the preload, or the last speed of a list) */
    double Vgood = R->speed, h = R->axle_height;
    double re = R->effective_radius > 0 ? R->effective_radius : md->p->unloaded_radius;
    if (o->speed == 0.0 && R->at_rest_unpolished) {
        /* polish the static equilibrium into a fixed point of the Eulerian residual */
        st = rt_rolling_solve_load(R, o->load, tol, &h, e);
        if (st) return rt_err_prefix(e, st, "steady rolling at rest");
    }
    /* one step from the last state (the velocities streamed, v = Omega0 D x, the axle height
     * bordered): measured on the shipped tyre, rest to 20 m/s in one step; a failed step is
     * halved */
    const int steps = o->speed_steps > 0 ? o->speed_steps : 1;
    /* continuation in speed; a step that fails is retried from the last converged state with
     * half the increment (the stick/slip and contact-boundary laws are only piecewise smooth) */
    double *ygood = malloc((size_t)md->n * sizeof *ygood);
    if (!ygood) return rt_err_set(e, ROTYRE_E_NOMEM, "steady rolling: out of memory");
    memcpy(ygood, R->y, (size_t)md->n * sizeof *ygood);
    double hgood = h, dV = (o->speed - Vgood) / steps;
    int halvings = 0;
    while (fabs(o->speed - Vgood) > 1e-12 * (1.0 + o->speed) && !st) {
        const double V = dV > 0 ? fmin(o->speed, Vgood + dV) : fmax(o->speed, Vgood + dV);
        const double w = re > 0 ? V / re : 0.0;
        R->y[md->off_rim] = 0.0;
        R->y[md->off_rim + 1] = w * R->E.kappa1;
        rt_euler_set_operating(&R->E, w, V);
        rt_euler_stream_velocities(&R->E, R->y);
        ++R->continuation;
        st = rt_rolling_solve_load(R, o->load, tol, &h, e);
        if (st == ROTYRE_E_SOLVER) rt_err_prefix(e, st, "steady rolling at %g m/s", V);
        if (st == ROTYRE_E_SOLVER && halvings < 6) {
            /* back to the last converged state, half the increment */
            memcpy(R->y, ygood, (size_t)md->n * sizeof *R->y);
            h = hgood;
            R->rig.line.c0[2] = h;
            dV *= 0.5;
            ++halvings;
            st = ROTYRE_OK;
            continue;
        }
        if (st) {
            st = rt_err_prefix(e, st, "steady rolling at %g m/s (continuation from %g m/s, %d halvings)", V, Vgood,
                               halvings);
            break;
        }
        R->omega0 = R->E.omega0;
        if (R->omega0 > 0) re = V / R->omega0;
        memcpy(ygood, R->y, (size_t)md->n * sizeof *ygood);
        Vgood = V, hgood = h;
        R->at_rest_unpolished = 0;
    }
    free(ygood);
    if (st) return st;
    if (o->speed == 0.0) R->at_rest_unpolished = 0;
    /* the spindle loads of the final state (a zero-speed request evaluates the static one) */
    rt_rolling_results(R, o->speed, h); /* Omega0: the transport spin, which follows the rim */
    return ROTYRE_OK;
}

/* footprint extent along the heading and across, and the contact centre (world x, y) */
void rt_footprint_extent(const rt_model *md, double heading, double *len, double *wid, double ctr[2])
{
    const double ch = cos(heading), sh = sin(heading);
    double amin = 1e30, amax = -1e30, bmin = 1e30, bmax = -1e30;
    const rt_contact_totals *t = &md->contact;
    ctr[0] = t->fn_sum > 0 ? t->fn_point[0] / t->fn_sum : md->rim.c[0];
    ctr[1] = t->fn_sum > 0 ? t->fn_point[1] / t->fn_sum : md->rim.c[1];
    for (int k = 0; k < md->mesh.ntread; ++k) {
        if (!(md->tread[k].pen > 0)) continue;
        const double X = md->tread[k].p[0] - ctr[0], Y = md->tread[k].p[1] - ctr[1];
        const double a = ch * X + sh * Y, b = -sh * X + ch * Y;
        amin = fmin(amin, a), amax = fmax(amax, a), bmin = fmin(bmin, b), bmax = fmax(bmax, b);
    }
    *len = amax > amin ? amax - amin : 0.0;
    *wid = bmax > bmin ? bmax - bmin : 0.0;
}
