/* Golden-tyre and geometric enveloping (envelope.h, docs/theory.md §18.6). */
#include "envelope.h"

#include <math.h>
#include <stdlib.h>

#include "rotyre/rotyre.h"

int rt_envelope_init(rt_envelope *E, int nx, int ny, double x0, double y0, double dx, double dy, rt_err *e)
{
    *E = (rt_envelope){0};
    if (nx < 2 || ny < 1 || !(dx > 0) || !(dy > 0) || !isfinite(x0) || !isfinite(y0))
        return rt_err_set(e, ROTYRE_E_ARG, "envelope: grid %d x %d, steps %g, %g m", nx, ny, dx, dy);
    E->nx = nx, E->ny = ny, E->x0 = x0, E->y0 = y0, E->dx = dx, E->dy = dy;
    E->zsum = calloc((size_t)nx * ny, sizeof *E->zsum);
    E->count = calloc((size_t)nx * ny, sizeof *E->count);
    if (!E->zsum || !E->count) {
        rt_envelope_free(E);
        return rt_err_set(e, ROTYRE_E_NOMEM, "envelope: out of memory for %d x %d cells", nx, ny);
    }
    return ROTYRE_OK;
}

void rt_envelope_free(rt_envelope *E)
{
    free(E->zsum), free(E->count);
    E->zsum = NULL, E->count = NULL;
}

void rt_envelope_add(rt_envelope *E, const double *pts, int n, double fn_min)
{
    for (int k = 0; k < n; ++k) {
        const double *p = &pts[4 * k];
        if (!(p[3] >= fn_min) || !isfinite(p[2])) continue;
        const long i = lround((p[0] - E->x0) / E->dx), j = lround((p[1] - E->y0) / E->dy);
        if (i < 0 || i >= E->nx || j < 0 || j >= E->ny) continue;
        E->zsum[i + (long)E->nx * j] += p[2];
        E->count[i + (long)E->nx * j] += 1;
    }
}

/*
 * One line of the grid (n cells from `first`, `stride` apart): the unknown cells between two
 * known ones at most max_gap cells apart (0: any) interpolated linearly; with hold_ends, those
 * before the first and after the last known cell take its value. Filled cells become known.
 */
static void fill_line(double *z, unsigned char *known, long first, long stride, int n, int max_gap, int hold_ends)
{
    int last = -1;
    for (int k = 0; k < n; ++k) {
        const long c = first + k * stride;
        if (!known[c]) continue;
        const long a = first + last * stride;
        const int fill = last < 0 ? hold_ends : (k - last > 1 && (max_gap <= 0 || k - last <= max_gap));
        for (int q = last + 1; fill && q < k; ++q) {
            const long d = first + q * stride;
            z[d] = last < 0 ? z[c] : z[a] + (z[c] - z[a]) * (q - last) / (double)(k - last);
            known[d] = 1;
        }
        last = k;
    }
    for (int q = last + 1; hold_ends && last >= 0 && q < n; ++q) {
        z[first + q * stride] = z[first + last * stride];
        known[first + q * stride] = 1;
    }
}

long rt_envelope_heights(const rt_envelope *E, double bridge_max, double *z, rt_err *e)
{
    const long n = (long)E->nx * E->ny;
    long touched = 0;
    unsigned char *known = calloc((size_t)n, 1);
    if (!known) return rt_err_set(e, ROTYRE_E_NOMEM, "envelope: out of memory");
    for (long c = 0; c < n; ++c)
        if (E->count[c]) z[c] = E->zsum[c] / E->count[c], known[c] = 1, ++touched;
    if (touched == 0) {
        free(known);
        return rt_err_set(e, ROTYRE_E_STATE, "envelope: no tread element touched the grid (%d x %d cells from x = %g m)",
                          E->nx, E->ny, E->x0);
    }
    const long nx = E->nx;
    const int max_gap = bridge_max > 0 ? (int)fmax(1.0, fmin(floor(bridge_max / E->dx * (1 + 1e-12)), (double)E->nx)) : 0;
    for (int j = 0; j < E->ny; ++j) fill_line(z, known, nx * j, 1, E->nx, max_gap, 0); /* bridged along x */
    for (int i = 0; i < E->nx; ++i) fill_line(z, known, i, nx, E->ny, 0, 1);          /* then across */
    /* every column with a known cell is now complete, so every row has the same known columns */
    for (int j = 0; j < E->ny; ++j) fill_line(z, known, nx * j, 1, E->nx, 0, 1);
    free(known);
    return touched;
}

/* the outline's height above its lowest point at offset xi: flat, then a circle of radius R */
static double outline(double xi, double R, double flat)
{
    const double s = fabs(xi) - 0.5 * flat;
    if (s <= 0) return 0.0;
    if (s >= R) return INFINITY;
    return R - sqrt(R * R - s * s);
}

void rt_profile_closing(const double *z, int n, double dx, double R, double flat, double *out)
{
    /* half-width of the outline that can matter: where it rises above the profile's range */
    double zmin = INFINITY, zmax = -INFINITY;
    for (int k = 0; k < n; ++k) zmin = fmin(zmin, z[k]), zmax = fmax(zmax, z[k]);
    const double span = zmax - zmin, s = sqrt(fmax(span * (2 * R - span), 0.0));
    const int w = (int)ceil((0.5 * flat + fmin(s, R)) / dx);
    double *b = malloc((size_t)(2 * w + 1) * sizeof *b), *d = malloc((size_t)n * sizeof *d);
    if (!b || !d) { /* no memory: the raw profile (a closing is never below it) */
        for (int k = 0; k < n; ++k) out[k] = z[k];
        free(b), free(d);
        return;
    }
    for (int q = -w; q <= w; ++q) b[q + w] = outline(q * dx, R, flat);
    for (int k = 0; k < n; ++k) { /* dilation: the outline's bottom height resting on the profile at k */
        double m = -INFINITY;
        for (int q = -w; q <= w; ++q) {
            const int i = k + q;
            if (i >= 0 && i < n && isfinite(b[q + w])) m = fmax(m, z[i] - b[q + w]);
        }
        d[k] = m;
    }
    for (int k = 0; k < n; ++k) { /* erosion: the lowest outline surface over k */
        double m = INFINITY;
        for (int q = -w; q <= w; ++q) {
            const int i = k + q;
            if (i >= 0 && i < n && isfinite(b[q + w])) m = fmin(m, d[i] + b[q + w]);
        }
        out[k] = m;
    }
    free(b), free(d);
}
