/* Golden-tyre and geometric enveloping of a road into a height grid (rotyre.h, theory §18.6). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "envelope.h"
#include "road.h"
#include "rotyre/rotyre.h"
#include "tyre_internal.h"

/* the options with their defaults filled in, and the grid they span */
static int grid_of(rotyre_tyre *t, const rotyre_envelope_opts *o, rotyre_envelope_opts *q, rotyre_envelope_result *r)
{
    rt_err *e = &t->obj.err;
    *q = *o;
    if (!(q->speed > 0)) q->speed = 5.0;
    if (!(q->width > 0)) q->width = 0.2;
    if (!(q->dx > 0)) q->dx = 2e-3;
    if (!(q->dy > 0)) q->dy = 1e-2;
    if (!(q->fn_min > 0)) q->fn_min = 0.5;
    if (!(q->settle > 0)) q->settle = 0.1;
    if (!(q->x_end > q->x_start) || !isfinite(q->x_start) || !isfinite(q->x_end) || !isfinite(q->y0))
        return rt_err_set(e, ROTYRE_E_ARG, "envelope: the travel %g .. %g m is empty", q->x_start, q->x_end);
    memset(r, 0, sizeof *r);
    r->nx = (int)floor((q->x_end - q->x_start) / q->dx) + 1;
    r->ny = (int)floor(q->width / q->dy) + 1;
    if (r->nx < 2 || r->ny < 1 || (double)r->nx * r->ny > 5e7)
        return rt_err_set(e, ROTYRE_E_ARG, "envelope: a grid of %d x %d cells", r->nx, r->ny);
    r->dx = q->dx, r->dy = q->dy, r->x0 = q->x_start, r->y0 = q->y0 - 0.5 * (r->ny - 1) * q->dy;
    return ROTYRE_OK;
}

typedef struct env_ctx {
    rt_envelope E;
    double fn_min;
    double footprint; /* the longest stretch along x the elements in contact spanned in a sample */
    long samples;
} env_ctx;

static int collect(void *user, const rotyre_sample *s)
{
    env_ctx *c = user;
    rt_envelope_add(&c->E, s->contact_points, s->n_contact_points, c->fn_min);
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < s->n_contact_points; ++k) {
        const double *p = &s->contact_points[4 * k];
        if (p[3] >= c->fn_min && isfinite(p[0])) lo = fmin(lo, p[0]), hi = fmax(hi, p[0]);
    }
    if (hi > lo) c->footprint = fmax(c->footprint, hi - lo);
    ++c->samples;
    return 0;
}

int rotyre_envelope_run(rotyre_tyre *golden, rotyre_road *road, const rotyre_envelope_opts *opts,
                        const char *rgd_path, rotyre_envelope_result *res)
{
    if (!golden || !road || !opts || !rgd_path || !res) return ROTYRE_E_ARG;
    rt_err *e = &golden->obj.err;
    rotyre_envelope_opts o;
    int st = grid_of(golden, opts, &o, res);
    if (st) return st;
    env_ctx c = {{0}, o.fn_min, 0.0, 0};
    if ((st = rt_envelope_init(&c.E, res->nx, res->ny, res->x0, res->y0, res->dx, res->dy, e))) return st;
    rotyre_roll_opts ro;
    memset(&ro, 0, sizeof ro);
    ro.speed = o.speed, ro.x0 = o.x_start;
    ro.load = o.load > 0 ? o.load : golden->p.nominal_load;
    ro.duration = (o.x_end - o.x_start) / o.speed;
    ro.rate = o.speed / o.dx; /* a sample per grid step of travel */
    ro.free_rim = 1, ro.settle = o.settle, ro.contact_points = 1;
    st = rotyre_roll_run(golden, road, &ro, collect, &c, &res->run);
    res->samples = c.samples;
    double *z = NULL;
    if (!st) {
        z = malloc((size_t)res->nx * res->ny * sizeof *z);
        if (!z) st = rt_err_set(e, ROTYRE_E_NOMEM, "envelope: out of memory");
    }
    if (!st) {
        /* a gap longer than the golden tyre's footprint is not one it bridged (it would have
           dropped into it): such gaps are filled from the lanes beside */
        const long touched = rt_envelope_heights(&c.E, c.footprint, z, e);
        if (touched < 0) st = (int)touched;
        else res->touched_cells = touched;
    }
    if (!st) st = rt_grid_write_arrays(rgd_path, res->nx, res->ny, res->x0, res->y0, res->dx, res->dy, z, 0, e);
    free(z);
    rt_envelope_free(&c.E);
    return st ? rt_err_prefix(e, st, "rotyre_envelope_run") : ROTYRE_OK;
}

int rotyre_envelope_geometric(rotyre_tyre *golden, rotyre_road *road, const rotyre_envelope_opts *opts,
                              const char *rgd_path, rotyre_envelope_result *res, double *radius, double *flat)
{
    if (!golden || !road || !opts || !rgd_path || !res) return ROTYRE_E_ARG;
    rt_err *e = &golden->obj.err;
    rotyre_envelope_opts o;
    int st = grid_of(golden, opts, &o, res);
    if (st) return st;
    /* the golden tyre's outline at the load: loaded radius and footprint length */
    rotyre_static_opts so = {o.load > 0 ? o.load : golden->p.nominal_load, 0, 0, 2, 0};
    rotyre_static_result sr;
    if ((st = rotyre_static_run(golden, NULL, &so, &sr)) < 0) return rt_err_prefix(e, st, "rotyre_envelope_geometric");
    const double R = sr.axle_height, L = sr.footprint_length;
    if (radius) *radius = R;
    if (flat) *flat = L;
    double *z = malloc((size_t)res->nx * res->ny * sizeof *z), *lane = malloc((size_t)res->nx * sizeof *lane);
    if (!z || !lane) st = rt_err_set(e, ROTYRE_E_NOMEM, "envelope: out of memory");
    for (int j = 0; !st && j < res->ny; ++j) {
        for (int i = 0; !st && i < res->nx; ++i) {
            const double x = res->x0 + i * res->dx, y = res->y0 + j * res->dy;
            if (rotyre_road_eval(road, x, y, &lane[i], NULL, NULL) < 0 || !isfinite(lane[i]))
                st = rt_err_set(e, ROTYRE_E_INPUT, "envelope: no road height at (%g, %g) m", x, y);
        }
        if (!st) rt_profile_closing(lane, res->nx, res->dx, R, L, &z[(size_t)res->nx * j]);
    }
    if (!st) st = rt_grid_write_arrays(rgd_path, res->nx, res->ny, res->x0, res->y0, res->dx, res->dy, z, 0, e);
    res->touched_cells = (long)res->nx * res->ny;
    free(z), free(lane);
    return st ? rt_err_prefix(e, st, "rotyre_envelope_geometric") : ROTYRE_OK;
}
