/* The linear model stepped by a host on a fixed internal grid (docs/theory.md §18.8). */
#include "lin_stepper.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"

/* a host time closer than this many grid steps to a grid point is on it */
#define ON_GRID 1e-9

static void point_free(rt_lin_point *p)
{
    rt_linsim_state_free(&p->S);
    free(p->u), free(p->cz0), free(p->czd0), free(p->cz1), free(p->czd1), free(p->v0), free(p->v1);
    memset(p, 0, sizeof *p);
}

static int point_alloc(rt_lin_point *p, const rt_linsim *sim, int nx, int nu, int ny, rt_err *e)
{
    memset(p, 0, sizeof *p);
    int st = rt_linsim_state_alloc(&p->S, sim, e);
    if (st) return st;
    const size_t su = (size_t)(nu ? nu : 1), sy = (size_t)(ny ? ny : 1);
    p->u = calloc(su, sizeof *p->u), p->v0 = calloc(su, sizeof *p->v0), p->v1 = calloc(su, sizeof *p->v1);
    p->cz0 = calloc(sy, sizeof *p->cz0), p->czd0 = calloc(sy, sizeof *p->czd0);
    p->cz1 = calloc(sy, sizeof *p->cz1), p->czd1 = calloc(sy, sizeof *p->czd1);
    if (!p->u || !p->v0 || !p->v1 || !p->cz0 || !p->czd0 || !p->cz1 || !p->czd1) {
        point_free(p);
        return rt_err_set(e, ROTYRE_E_NOMEM, "linear stepper: out of memory (%d states)", nx);
    }
    return ROTYRE_OK;
}

void rt_lin_stepper_free(rt_lin_stepper *ls)
{
    if (!ls) return;
    rt_linsim_free(ls->sim);
    point_free(&ls->pt[0]), point_free(&ls->pt[1]);
    rt_linsim_state_free(&ls->work);
    free(ls->ug);
    memset(ls, 0, sizeof *ls);
}

/* the point's interpolation data at theta = 0 (on the grid point S) */
static void point_on_grid(const rt_lin_stepper *ls, rt_lin_point *p)
{
    rt_linsim_state_cz(ls->sim, &p->S, p->cz0, p->czd0);
    memcpy(p->v0, p->S.v, (size_t)ls->nu * sizeof *p->v0);
    p->theta = 0;
}

int rt_lin_stepper_start(rt_lin_stepper *ls, rt_linsim *sim, double t0, const double *u0, const double *x0,
                         rt_err *e)
{
    memset(ls, 0, sizeof *ls);
    if (!sim) return rt_err_set(e, ROTYRE_E_ARG, "linear stepper: no simulation");
    ls->sim = sim;
    rt_linsim_info in;
    rt_linsim_get_info(sim, &in);
    ls->nx = in.nx, ls->nu = in.nu, ls->ny = in.ny, ls->h = in.h, ls->t0 = t0;
    if (!isfinite(t0)) {
        rt_lin_stepper_free(ls);
        return rt_err_set(e, ROTYRE_E_ARG, "linear stepper: start time %g", t0);
    }
    int st = point_alloc(&ls->pt[0], sim, ls->nx, ls->nu, ls->ny, e);
    if (!st) st = point_alloc(&ls->pt[1], sim, ls->nx, ls->nu, ls->ny, e);
    if (!st) st = rt_linsim_state_alloc(&ls->work, sim, e);
    if (!st && !(ls->ug = calloc((size_t)(ls->nu ? ls->nu : 1), sizeof *ls->ug)))
        st = rt_err_set(e, ROTYRE_E_NOMEM, "linear stepper: out of memory");
    rt_lin_point *a = &ls->pt[0];
    ls->modal = in.modal;
    if (!st) st = ls->modal ? rt_linsim_state_rest_modal(sim, &a->S, u0, e) : rt_linsim_state_set(sim, &a->S, x0, NULL, u0, NULL, e);
    if (st) {
        rt_lin_stepper_free(ls);
        return st;
    }
    a->t = t0, a->k = 0;
    memcpy(a->u, a->S.u, (size_t)ls->nu * sizeof *a->u);
    point_on_grid(ls, a);
    ls->acc = 0, ls->pending = 0;
    return ROTYRE_OK;
}

static double grid_time(const rt_lin_stepper *ls, int64_t k)
{
    return ls->t0 + (double)k * ls->h;
}

/* the input at time tg on the host step from (ta, ua) to (t, u) (continued past t) */
static void host_input(const rt_lin_stepper *ls, double ta, const double *ua, double t, const double *u, double tg,
                       double *out)
{
    const double w = t > ta ? (tg - ta) / (t - ta) : 1.0;
    for (int j = 0; j < ls->nu; ++j) out[j] = ua[j] + w * (u[j] - ua[j]);
}

/* cubic Hermite between (a, a') at theta = 0 and (b, b') at 1, rates per unit time, step h */
static double hermite(double th, double h, double a, double ad, double b, double bd)
{
    if (th == 0.0) return a;
    return (1 + 2 * th) * (1 - th) * (1 - th) * a + th * (1 - th) * (1 - th) * h * ad + th * th * (3 - 2 * th) * b +
           th * th * (th - 1) * h * bd;
}

static void output_at(const rt_lin_stepper *ls, const rt_lin_point *p, const double *u, double *y)
{
    if (ls->modal) { /* no grid: the state is at the point's time, with its own input */
        rt_linsim_state_output(ls->sim, &p->S, y);
        double *du = ls->ug;
        for (int j = 0; j < ls->nu; ++j) du[j] = u[j] - p->S.u[j];
        rt_linsim_direct(ls->sim, du, NULL, y);
        return;
    }
    const double th = p->theta;
    for (int i = 0; i < ls->ny; ++i) y[i] = hermite(th, ls->h, p->cz0[i], p->czd0[i], p->cz1[i], p->czd1[i]);
    double *v = ls->ug; /* scratch: the interpolated du/dt (evaluate is const to the caller) */
    for (int j = 0; j < ls->nu; ++j) v[j] = (1 - th) * p->v0[j] + th * p->v1[j];
    rt_linsim_feedthrough(ls->sim, u, v, y);
}

/* modal: the host step integrated exactly for its input linear over it, any length */
static int advance_modal(rt_lin_stepper *ls, const rt_lin_point *a, rt_lin_point *p, double t, const double *u,
                         rt_err *e)
{
    p->theta = 0;
    if (!(t > a->t)) return ROTYRE_OK;
    ++ls->steps;
    return rt_linsim_modal_step(ls->sim, &p->S, t - a->t, u, NULL, e);
}

/* the grid points up to t (within ON_GRID), inputs on the host step's line; between grid
 * points the next one tentatively, on the step's slope continued */
static int advance_grid(rt_lin_stepper *ls, const rt_lin_point *a, rt_lin_point *p, double t, const double *u,
                        rt_err *e)
{
    int st = ROTYRE_OK;
    while (!st && grid_time(ls, p->k + 1) <= t + ON_GRID * ls->h) {
        host_input(ls, a->t, a->u, t, u, grid_time(ls, p->k + 1), ls->ug);
        st = rt_linsim_step(ls->sim, &p->S, ls->ug, NULL, e);
        ++p->k, ++ls->steps;
    }
    if (st) return st;
    point_on_grid(ls, p);
    const double th = (t - grid_time(ls, p->k)) / ls->h;
    if (!(th > ON_GRID)) return ROTYRE_OK;
    rt_linsim_state_copy(&ls->work, &p->S);
    host_input(ls, a->t, a->u, t, u, grid_time(ls, p->k + 1), ls->ug);
    st = rt_linsim_step(ls->sim, &ls->work, ls->ug, NULL, e);
    ++ls->steps;
    if (st) return st;
    rt_linsim_state_cz(ls->sim, &ls->work, p->cz1, p->czd1);
    memcpy(p->v1, ls->work.v, (size_t)ls->nu * sizeof *p->v1);
    p->theta = th;
    return ROTYRE_OK;
}

int rt_lin_stepper_advance(rt_lin_stepper *ls, double t, const double *u, double *y, rt_err *e)
{
    if (!ls->sim) return rt_err_set(e, ROTYRE_E_STATE, "linear stepper: not started");
    const rt_lin_point *a = &ls->pt[ls->acc];
    rt_lin_point *p = &ls->pt[1 - ls->acc];
    if (!(t >= a->t) || !isfinite(t))
        return rt_err_set(e, ROTYRE_E_ARG, "linear stepper: t = %.9g s is before the accepted time %.9g s", t, a->t);
    for (int j = 0; j < ls->nu; ++j)
        if (!isfinite(u[j])) return rt_err_set(e, ROTYRE_E_ARG, "linear stepper: input %d is %g at t = %.9g s", j, u[j], t);
    ls->pending = 0;
    rt_linsim_state_copy(&p->S, &a->S);
    p->k = a->k;
    const int st = ls->modal ? advance_modal(ls, a, p, t, u, e) : advance_grid(ls, a, p, t, u, e);
    if (st) return rt_err_prefix(e, st, "linear stepper: t = %.9g s", t);
    p->t = t;
    memcpy(p->u, u, (size_t)ls->nu * sizeof *p->u);
    ls->pending = 1;
    if (y) {
        output_at(ls, p, u, y);
        for (int i = 0; i < ls->ny; ++i)
            if (!isfinite(y[i]))
                return rt_err_set(e, ROTYRE_E_SOLVER, "linear stepper: output %d is not finite at t = %.9g s", i, t);
    }
    return ROTYRE_OK;
}

void rt_lin_stepper_evaluate(const rt_lin_stepper *ls, const double *u, const double *dv, double *y)
{
    const rt_lin_point *p = &ls->pt[ls->pending ? 1 - ls->acc : ls->acc];
    output_at(ls, p, p->u, y);
    /* x = z + Bp u is held, not z: a rim moved at a fixed tyre state changes the outputs by D */
    double *du = ls->ug;
    for (int j = 0; j < ls->nu; ++j) du[j] = u[j] - p->u[j];
    rt_linsim_direct(ls->sim, du, dv, y);
}

void rt_lin_stepper_accept(rt_lin_stepper *ls)
{
    if (!ls->pending) return;
    ls->acc = 1 - ls->acc;
    ls->pending = 0;
}

double rt_lin_stepper_time(const rt_lin_stepper *ls)
{
    return ls->pt[ls->acc].t;
}

double rt_lin_stepper_current_time(const rt_lin_stepper *ls)
{
    return ls->pt[ls->pending ? 1 - ls->acc : ls->acc].t;
}

