/*
 * A surface sampled from a function the caller supplies: an MBS host's road routine behind
 * the STI plugin, or any program that owns its road. The function gives the height and,
 * if it can, the gradient; otherwise the gradient is the central difference of the height
 * (error h^2/6 |z'''|, docs/roads.md "Function roads"). Surface material at rest.
 */
#include <math.h>

#include "road_internal.h"
#include "rotyre/rotyre.h"

int rt_surf_function(rt_surface *s, rt_road_height_fn fn, void *user, double gradient_step, rt_err *e)
{
    if (!fn) return rt_err_set(e, ROTYRE_E_ARG, "function road: no height function");
    if (!(gradient_step > 0.0) || !isfinite(gradient_step))
        return rt_err_set(e, ROTYRE_E_ARG, "function road: gradient step %g m must be finite and > 0", gradient_step);
    s->kind = RT_ROAD_FUNCTION;
    s->fn = fn;
    s->fn_user = user;
    s->fn_step = gradient_step;
    return ROTYRE_OK;
}

/* one call of the function; returns its status, z NaN when it fails or gives no finite height */
static int height_at(const rt_surface *s, double t, double x, double y, double *z, double grad[2], double *mu)
{
    *z = NAN;
    grad[0] = grad[1] = 0.0;
    *mu = 1.0;
    const int st = s->fn(s->fn_user, t, x, y, z, grad, mu);
    if (st < 0 || !isfinite(*z)) return -1;
    return st;
}

int rt_function_eval(const rt_surface *s, double t, double x, double y, rt_road_sample *o)
{
    double g[2], mu;
    const int st = height_at(s, t, x, y, &o->z, g, &mu);
    o->mu = mu;
    o->dzdx = o->dzdy = 0.0;
    if (st < 0) {
        o->z = NAN;
        return ROTYRE_E_INPUT;
    }
    if (st >= 1 && isfinite(g[0]) && isfinite(g[1])) {
        o->dzdx = g[0];
        o->dzdy = g[1];
        return ROTYRE_OK;
    }
    const double h = s->fn_step;
    double zp, zm, gd[2], mud;
    if (height_at(s, t, x + h, y, &zp, gd, &mud) < 0 || height_at(s, t, x - h, y, &zm, gd, &mud) < 0) goto undefined;
    o->dzdx = (zp - zm) / (2.0 * h);
    if (height_at(s, t, x, y + h, &zp, gd, &mud) < 0 || height_at(s, t, x, y - h, &zm, gd, &mud) < 0) goto undefined;
    o->dzdy = (zp - zm) / (2.0 * h);
    return ROTYRE_OK;
undefined:
    o->z = NAN;
    o->dzdx = o->dzdy = 0.0;
    return ROTYRE_E_INPUT;
}

int rotyre_road_set_height_function(rotyre_road *road, rotyre_road_height_fn fn, void *user, double gradient_step)
{
    return rt_road_set_function(road, fn, user, gradient_step);
}
