/*
 * Golden-tyre enveloping (docs/theory.md §18.6): the road as a tyre
 * actually touches it. A nonlinear tyre (the 'golden tyre', its own property file) rolls over
 * the road; every tread element in contact marks the road height under its tip in a regular
 * grid. Cells no element touched are gaps the tyre could not reach (a crack, the corners at a
 * cleat's foot, or just between the elements' landing points): along the heading, a gap between
 * two touched cells of a row no longer than the golden tyre's footprint is bridged linearly (the
 * tyre spanned it); what is left comes from the nearest filled rows across (a lane the
 * elements seldom landed in is not extrapolated from its few touches); columns nothing reached
 * are held along the rows. The linear model then reads this grid instead of the raw road.
 *
 * The fast geometric alternative: the closing of each lane's profile with a disc (the rigid
 * wheel of radius R; optionally a flat of length L at its bottom, the footprint): the lowest
 * surface a rigid tread outline resting on the road can trace. No tyre run.
 */
#ifndef RT_ENVELOPE_H
#define RT_ENVELOPE_H

#include "rt_error.h"

typedef struct rt_envelope {
    int nx, ny;
    double x0, y0, dx, dy;
    double *zsum;   /* nx * ny sums of touched heights, [i + nx j] */
    int *count;     /* touches per cell */
} rt_envelope;

int rt_envelope_init(rt_envelope *E, int nx, int ny, double x0, double y0, double dx, double dy, rt_err *e);
void rt_envelope_free(rt_envelope *E);

/** Mark n contact points (x, y, z, fn; 4 per point) with fn >= fn_min in their nearest cells. */
void rt_envelope_add(rt_envelope *E, const double *pts, int n, double fn_min);

/**
 * The enveloped heights z[i + nx j]: the mean touched height of touched cells; gaps along a row
 * between two touched cells at most bridge_max apart (<= 0: any) bridged linearly; then every
 * column's unknown cells linear in y between the nearest known rows (held beyond them); columns
 * with nothing known bridged and held along the rows. Returns the number of touched cells (0:
 * ROTYRE_E_STATE in e).
 */
long rt_envelope_heights(const rt_envelope *E, double bridge_max, double *z, rt_err *e);

/**
 * Closing of the profile z[0..n-1] (spacing dx) with a structuring outline b(xi) >= 0, b(0) = 0:
 * a flat of length `flat` with circular ends of radius R: out(x) = min over xi of
 * [ max over eta of (z(x + xi + eta) - b(eta)) + b(xi) ]  (dilation, then erosion), i.e.
 * the lowest envelope of the outline resting on the profile. out >= z; out = z on a flat road.
 */
void rt_profile_closing(const double *z, int n, double dx, double R, double flat, double *out);

#endif
