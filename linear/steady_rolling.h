/*
 * Steady free rolling on a flat road in the Eulerian description (docs/theory.md §15.6):
 * the direct path from the static preload, with continuation in speed. Unknowns: the
 * Eulerian states, the rim spin (closed by My = 0, free rolling) and the axle height
 * (closed by Fz = load, an outer secant around the Newton solve).
 */
#ifndef RT_STEADY_ROLLING_H
#define RT_STEADY_ROLLING_H

#include "eulerian.h"
#include "rig.h"

typedef struct rt_rolling_opts {
    double speed;        /* road speed [m/s] */
    double load;         /* vertical load [N] */
    int speed_steps;     /* continuation steps from rest (0: one per 4 m/s, at least 2) */
    double load_tol;     /* relative tolerance on Fz (0: 1e-4) */
} rt_rolling_opts;

typedef struct rt_rolling {
    rt_rig rig;          /* the tyre, the static preload; its model switched to a free rim */
    rt_euler E;
    rt_road *own_road;   /* flat road when the caller gives none */
    double *y;           /* the Eulerian steady state (E.n) */
    int ready;           /* switched to the free-rim Eulerian layout at this load */
    double load;
    /* results */
    double speed, omega0, axle_height, residual;
    double Fx, Fy, Fz, My;        /* spindle, carrier axes [N, N m] */
    double effective_radius;      /* speed / Omega0 [m] */
    double rolling_resistance;    /* -Fx / Fz with My = 0 */
    int newton, outer, continuation;
} rt_rolling;

/** Inflate the tyre on a flat road (road: NULL = flat). */
int rt_rolling_init(rt_rolling *R, rotyre_tyre *t, const rt_road *road, rt_err *e);
void rt_rolling_free(rt_rolling *R);

/**
 * Static preload, then continuation in speed to the steady free rolling of o. Called again on
 * a solved R with the same load, it continues from the last speed (a speed list).
 */
int rt_rolling_solve(rt_rolling *R, const rt_rolling_opts *o, rt_err *e);

#endif
