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

/* one row: touched cells their mean, the rest bridged linearly, held at the ends; touched cells */
static int bridge_row(const rt_envelope *E, int j, double *z)
{
    const int nx = E->nx;
    int last = -1, touched = 0;
    for (int i = 0; i < nx; ++i) {
        const long c = i + (long)nx * j;
        if (!E->count[c]) continue;
        z[c] = E->zsum[c] / E->count[c];
        ++touched;
        if (last < 0)
            for (int q = 0; q < i; ++q) z[q + (long)nx * j] = z[c]; /* held before the first */
        else
            for (int q = last + 1; q < i; ++q) /* bridged */
                z[q + (long)nx * j] = z[last + (long)nx * j] + (z[c] - z[last + (long)nx * j]) * (q - last) / (double)(i - last);
        last = i;
    }
    for (int q = last + 1; last >= 0 && q < nx; ++q) z[q + (long)nx * j] = z[last + (long)nx * j];
    return touched;
}

long rt_envelope_heights(const rt_envelope *E, double *z, rt_err *e)
{
    long touched = 0;
    int *row_ok = malloc((size_t)E->ny * sizeof *row_ok);
    if (!row_ok) return rt_err_set(e, ROTYRE_E_NOMEM, "envelope: out of memory");
    for (int j = 0; j < E->ny; ++j) touched += (row_ok[j] = bridge_row(E, j, z));
    if (touched == 0) {
        free(row_ok);
        return rt_err_set(e, ROTYRE_E_STATE, "envelope: no tread element touched the grid (%d x %d cells from x = %g m)",
                          E->nx, E->ny, E->x0);
    }
    for (int j = 0; j < E->ny; ++j) {
        if (row_ok[j]) continue;
        int best = -1; /* the nearest touched row */
        for (int q = 0; q < E->ny; ++q)
            if (row_ok[q] && (best < 0 || abs(q - j) < abs(best - j))) best = q;
        for (int i = 0; i < E->nx; ++i) z[i + (long)E->nx * j] = z[i + (long)E->nx * best];
    }
    free(row_ok);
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
