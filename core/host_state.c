/* A host's states checked, and the contact part of the wheel output (core/host_state.h). */
#include "host_state.h"

#include <math.h>
#include <string.h>

int rt_wheel_state_check(rt_err *e, const rotyre_wheel_state *k, double t)
{
    if (!k) return rt_err_set(e, ROTYRE_E_ARG, "no rim state");
    if (!isfinite(t)) return rt_err_set(e, ROTYRE_E_ARG, "time %g", t);
    const double *a[4] = {k->c, k->v, k->w, k->R};
    const int n[4] = {3, 3, 3, 9};
    for (int q = 0; q < 4; ++q)
        for (int i = 0; i < n[q]; ++i)
            if (!isfinite(a[q][i])) return rt_err_set(e, ROTYRE_E_ARG, "t = %.9g s: the rim state is not finite", t);
    if (!isfinite(k->rim_angle) || !isfinite(k->spin))
        return rt_err_set(e, ROTYRE_E_ARG, "t = %.9g s: rim angle or spin not finite", t);
    return ROTYRE_OK;
}

int rt_ground_state_take(rt_err *e, const char *who, const rotyre_ground_state *g, rt_ground_state *dst)
{
    const double *a[4] = {g->pos, g->R, g->vel, g->omega};
    const int n[4] = {3, 9, 3, 3};
    for (int q = 0; q < 4; ++q)
        for (int i = 0; i < n[q]; ++i)
            if (!isfinite(a[q][i])) return rt_err_set(e, ROTYRE_E_ARG, "%s: not finite", who);
    memcpy(dst->pos, g->pos, sizeof dst->pos);
    memcpy(dst->R, g->R, sizeof dst->R);
    memcpy(dst->vel, g->vel, sizeof dst->vel);
    memcpy(dst->omega, g->omega, sizeof dst->omega);
    return ROTYRE_OK;
}

void rt_wheel_output_contact(const rt_contact_totals *c, const double centre[3], rotyre_wheel_output *o)
{
    o->contact_elements = c->in_contact;
    o->normal_force = c->fn_sum;
    if (c->fn_sum > 0) {
        double nn = 0, d2 = 0;
        for (int k = 0; k < 3; ++k) {
            o->contact_point[k] = c->fn_point[k] / c->fn_sum;
            nn += c->fn_normal[k] * c->fn_normal[k];
        }
        for (int k = 0; k < 3; ++k) {
            o->road_normal[k] = c->fn_normal[k] / sqrt(nn);
            d2 += (o->contact_point[k] - centre[k]) * (o->contact_point[k] - centre[k]);
        }
        o->loaded_radius = sqrt(d2);
    } else {
        for (int k = 0; k < 3; ++k) o->contact_point[k] = o->road_normal[k] = NAN;
        o->loaded_radius = NAN;
    }
}
