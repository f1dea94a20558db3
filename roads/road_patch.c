/* The road patch: a world-fixed, piecewise-bilinear height and rate perturbation (§17.4). */
#include "road_patch.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int rt_road_patch_init(rt_road_patch *p, int nx, int ny, double length, double width, const double centre[2],
                       double heading, rt_err *e)
{
    memset(p, 0, sizeof *p);
    if (nx < 1 || ny < 1 || nx > 1000 || ny > 1000)
        return rt_err_set(e, ROTYRE_E_ARG, "road patch: %d x %d points (1 to 1000 each)", nx, ny);
    if (!(length >= 0) || !(width >= 0) || !isfinite(length) || !isfinite(width) || (nx > 1 && length <= 0) ||
        (ny > 1 && width <= 0))
        return rt_err_set(e, ROTYRE_E_ARG, "road patch: length %g m and width %g m must be > 0 for more than one point",
                          length, width);
    if (!isfinite(centre[0]) || !isfinite(centre[1]) || !isfinite(heading))
        return rt_err_set(e, ROTYRE_E_ARG, "road patch: centre and heading must be finite");
    p->nx = nx, p->ny = ny;
    p->c[0] = centre[0], p->c[1] = centre[1];
    p->heading = heading;
    p->dx = nx > 1 ? length / (nx - 1) : (ny > 1 ? width / (ny - 1) : 1.0);
    p->dy = ny > 1 ? width / (ny - 1) : p->dx;
    p->dz = calloc((size_t)nx * ny, sizeof *p->dz);
    p->rate = calloc((size_t)nx * ny, sizeof *p->rate);
    if (!p->dz || !p->rate) {
        rt_road_patch_free(p);
        return rt_err_set(e, ROTYRE_E_NOMEM, "road patch: out of memory for %d x %d points", nx, ny);
    }
    return ROTYRE_OK;
}

void rt_road_patch_free(rt_road_patch *p)
{
    free(p->dz), free(p->rate);
    memset(p, 0, sizeof *p);
}

void rt_road_patch_point(const rt_road_patch *p, int i, int j, double xy[2])
{
    const double a = (i - 0.5 * (p->nx - 1)) * p->dx, b = (j - 0.5 * (p->ny - 1)) * p->dy;
    const double ch = cos(p->heading), sh = sin(p->heading);
    xy[0] = p->c[0] + ch * a - sh * b;
    xy[1] = p->c[1] + sh * a + ch * b;
}

void rt_road_patch_eval(const rt_road_patch *p, double x, double y, double *dh, double grad[2], double *rate)
{
    *dh = 0.0, grad[0] = grad[1] = 0.0, *rate = 0.0;
    const double ch = cos(p->heading), sh = sin(p->heading);
    const double X = x - p->c[0], Y = y - p->c[1];
    /* grid coordinates (fractional point indices) */
    const double s = (ch * X + sh * Y) / p->dx + 0.5 * (p->nx - 1);
    const double q = (-sh * X + ch * Y) / p->dy + 0.5 * (p->ny - 1);
    if (!(s > -1.0 && s < p->nx && q > -1.0 && q < p->ny)) return;
    const int i0 = (int)floor(s), j0 = (int)floor(q);
    const double fs = s - i0, fq = q - j0;
    double h = 0, hs = 0, hq = 0, r = 0;
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
            const int i = i0 + a, j = j0 + b;
            if (i < 0 || i >= p->nx || j < 0 || j >= p->ny) continue; /* zero beyond the grid */
            const double ws = a ? fs : 1.0 - fs, wq = b ? fq : 1.0 - fq;
            const double dws = a ? 1.0 : -1.0, dwq = b ? 1.0 : -1.0;
            const double z = p->dz[i + p->nx * j];
            h += ws * wq * z, hs += dws * wq * z, hq += ws * dwq * z;
            r += ws * wq * p->rate[i + p->nx * j];
        }
    /* d/ds = dx d/da along the heading, d/dq = dy d/db across: back to world axes */
    const double ga = hs / p->dx, gb = hq / p->dy;
    *dh = h;
    grad[0] = ch * ga - sh * gb;
    grad[1] = sh * ga + ch * gb;
    *rate = r;
}

void rt_road_patch_apply(const rt_road_patch *p, const double pw[3], rt_contact_sample *c)
{
    double dh, g2[2], r;
    rt_road_patch_eval(p, pw[0], pw[1], &dh, g2, &r);
    if (dh == 0.0 && g2[0] == 0.0 && g2[1] == 0.0 && r == 0.0) return;
    const double g[3] = {g2[0], g2[1], 0.0};
    const double gn = g[0] * c->n[0] + g[1] * c->n[1];
    double n[3], nn = 0;
    for (int k = 0; k < 3; ++k) n[k] = c->n[k] - (g[k] - gn * c->n[k]), nn += n[k] * n[k];
    nn = sqrt(nn);
    c->gap -= dh * c->n[2];
    for (int k = 0; k < 3; ++k) c->n[k] = n[k] / nn;
    c->v[2] += r;
}
