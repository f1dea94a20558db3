/*
 * The ground body that carries the road: fixed, set from outside every step (STI
 * extension), or prescribed vertical motion (poster rig) on top of a base pose.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "road.h"
#include "rot3.h"
#include "rotyre/rotyre.h"

static void identity_state(rt_ground_state *s)
{
    memset(s, 0, sizeof *s);
    s->R[0] = s->R[4] = s->R[8] = 1.0;
}

void rt_ground_init(rt_ground *g)
{
    memset(g, 0, sizeof *g);
    g->mode = RT_GROUND_FIXED;
    identity_state(&g->state);
}

void rt_ground_fini(rt_ground *g)
{
    free(g->z);
    g->z = NULL;
    g->n = 0;
}

int rt_ground_set_state(rt_ground *g, const rt_ground_state *s, rt_err *e)
{
    if (!g || !s) return rt_err_set(e, ROTYRE_E_ARG, "ground state: NULL argument");
    const double *v[4] = {s->pos, s->vel, s->omega, s->R};
    const int nv[4] = {3, 3, 3, 9};
    for (int a = 0; a < 4; ++a)
        for (int i = 0; i < nv[a]; ++i)
            if (!isfinite(v[a][i])) return rt_err_set(e, ROTYRE_E_ARG, "ground state: non-finite component");
    /* columns orthonormal (R^T R = I) and right-handed (det = +1) */
    const double *R = s->R;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double d = 0.0;
            for (int k = 0; k < 3; ++k) d += R[k + 3 * i] * R[k + 3 * j];
            if (fabs(d - (i == j ? 1.0 : 0.0)) > 1e-6)
                return rt_err_set(e, ROTYRE_E_ARG, "ground state: rotation is not orthonormal (column %d . column %d = %g)",
                                  i, j, d);
        }
    const double det = R[0] * (R[4] * R[8] - R[7] * R[5]) - R[3] * (R[1] * R[8] - R[7] * R[2]) +
                       R[6] * (R[1] * R[5] - R[4] * R[2]);
    if (fabs(det - 1.0) > 1e-6) return rt_err_set(e, ROTYRE_E_ARG, "ground state: rotation has det %g, not +1", det);
    g->state = *s;
    g->mode = RT_GROUND_EXTERNAL;
    return ROTYRE_OK;
}

int rt_ground_vertical_sine(rt_ground *g, double amp, double freq_hz, double phase, rt_err *e)
{
    if (!g) return rt_err_set(e, ROTYRE_E_ARG, "ground sine: NULL ground");
    if (!isfinite(amp) || !isfinite(freq_hz) || !isfinite(phase) || freq_hz < 0.0)
        return rt_err_set(e, ROTYRE_E_ARG, "ground sine: amplitude, phase must be finite and frequency >= 0");
    g->amp = amp;
    g->freq_hz = freq_hz;
    g->phase = phase;
    g->mode = RT_GROUND_VERTICAL_SINE;
    return ROTYRE_OK;
}

int rt_ground_vertical_signal(rt_ground *g, double t0, double dt, const double *z, int n, rt_err *e)
{
    if (!g || !z) return rt_err_set(e, ROTYRE_E_ARG, "ground signal: NULL argument");
    if (n < 2) return rt_err_set(e, ROTYRE_E_ARG, "ground signal: needs at least 2 samples, got %d", n);
    if (!isfinite(t0) || !(dt > 0.0) || !isfinite(dt))
        return rt_err_set(e, ROTYRE_E_ARG, "ground signal: t0 must be finite and dt > 0");
    for (int i = 0; i < n; ++i)
        if (!isfinite(z[i])) return rt_err_set(e, ROTYRE_E_ARG, "ground signal: sample %d is not finite", i);
    double *c = malloc((size_t)n * sizeof *c);
    if (!c) return rt_err_set(e, ROTYRE_E_NOMEM, "ground signal: out of memory");
    memcpy(c, z, (size_t)n * sizeof *c);
    free(g->z);
    g->z = c;
    g->n = n;
    g->t0 = t0;
    g->dt = dt;
    g->mode = RT_GROUND_VERTICAL_SIGNAL;
    return ROTYRE_OK;
}

/*
 * Cubic Hermite through the samples with central-difference slopes inside and zero slope
 * at both ends, so that holding the end values outside the signal stays C1 (a rig at rest
 * before and after the record).
 */
static void signal_at(const rt_ground *g, double t, double *z, double *v)
{
    const double u = (t - g->t0) / g->dt;
    if (!(u > 0.0)) {
        *z = g->z[0], *v = 0.0;
        return;
    }
    if (u >= (double)(g->n - 1)) {
        *z = g->z[g->n - 1], *v = 0.0;
        return;
    }
    int i = (int)u;
    if (i > g->n - 2) i = g->n - 2;
    const double tau = u - i, h = g->dt;
    const double *Z = g->z;
    const double m0 = i > 0 ? (Z[i + 1] - Z[i - 1]) / (2.0 * h) : 0.0;
    const double m1 = i + 2 < g->n ? (Z[i + 2] - Z[i]) / (2.0 * h) : 0.0;
    const double t2 = tau * tau, t3 = t2 * tau;
    *z = (2 * t3 - 3 * t2 + 1) * Z[i] + (t3 - 2 * t2 + tau) * h * m0 + (-2 * t3 + 3 * t2) * Z[i + 1] +
         (t3 - t2) * h * m1;
    *v = ((6 * t2 - 6 * tau) * Z[i] + (3 * t2 - 4 * tau + 1) * h * m0 + (-6 * t2 + 6 * tau) * Z[i + 1] +
          (3 * t2 - 2 * tau) * h * m1) / h;
}

int rt_ground_set_segment(rt_ground *g, double t0, const rt_ground_state *s0, double t1, const rt_ground_state *s1,
                          rt_err *e)
{
    if (!g || !s0 || !s1) return rt_err_set(e, ROTYRE_E_ARG, "ground segment: NULL argument");
    if (!isfinite(t0) || !isfinite(t1) || t1 < t0)
        return rt_err_set(e, ROTYRE_E_ARG, "ground segment: times %g .. %g", t0, t1);
    rt_ground tmp;
    rt_ground_init(&tmp);
    int st = rt_ground_set_state(&tmp, s0, e);
    if (!st) st = rt_ground_set_state(&tmp, s1, e);
    rt_ground_fini(&tmp);
    if (st) return st;
    g->state = *s0, g->state1 = *s1;
    g->seg_t0 = t0, g->seg_t1 = t1;
    g->mode = RT_GROUND_SEGMENT;
    return ROTYRE_OK;
}

static void segment_at(const rt_ground *g, double t, rt_ground_state *s)
{
    const double h = g->seg_t1 - g->seg_t0;
    double u = h > 0 ? (t - g->seg_t0) / h : 1.0;
    u = fmin(1.0, fmax(0.0, u));
    const rt_ground_state *a = &g->state, *b = &g->state1;
    for (int k = 0; k < 3; ++k) {
        rt_hermite(a->pos[k], a->vel[k], b->pos[k], b->vel[k], h, u, &s->pos[k], &s->vel[k]);
        s->omega[k] = (1 - u) * a->omega[k] + u * b->omega[k];
    }
    rt_rot_interp(a->R, b->R, u, s->R);
}

void rt_ground_state_at(const rt_ground *g, double t, rt_ground_state *s)
{
    switch (g->mode) {
    case RT_GROUND_FIXED: identity_state(s); return;
    case RT_GROUND_EXTERNAL: *s = g->state; return;
    case RT_GROUND_SEGMENT: segment_at(g, t, s); return;
    case RT_GROUND_VERTICAL_SINE: {
        /* the base pose from g->state, at rest, plus the world-vertical motion */
        *s = g->state;
        const double w = 2.0 * M_PI * g->freq_hz, a = w * t + g->phase;
        memset(s->vel, 0, sizeof s->vel);
        memset(s->omega, 0, sizeof s->omega);
        s->pos[2] += g->amp * sin(a);
        s->vel[2] = g->amp * w * cos(a);
        return;
    }
    case RT_GROUND_VERTICAL_SIGNAL: {
        *s = g->state;
        double z, v;
        signal_at(g, t, &z, &v);
        memset(s->vel, 0, sizeof s->vel);
        memset(s->omega, 0, sizeof s->omega);
        s->pos[2] += z;
        s->vel[2] = v;
        return;
    }
    }
    identity_state(s);
}
