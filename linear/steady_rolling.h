/*
 * Steady free rolling on a flat road in the Eulerian description (docs/theory.md §15.6):
 * the direct path from the static preload, with continuation in speed. Unknowns: the
 * Eulerian states, the rim spin (closed by My = 0, free rolling) and the axle height
 * (closed by Fz = load: a border of the Newton system).
 */
#ifndef RT_STEADY_ROLLING_H
#define RT_STEADY_ROLLING_H

#include "eulerian.h"
#include "rig.h"
#include "steady.h"

typedef struct rt_rolling_opts {
    double speed;        /* road speed [m/s] */
    double load;         /* vertical load [N] */
    int speed_steps;     /* continuation steps from the last state (0: one; halved on failure) */
    double load_tol;     /* relative tolerance on Fz (0: 1e-9) */
} rt_rolling_opts;

typedef struct rt_rolling {
    rt_rig rig;          /* the tyre, the static preload; its model switched to a free rim */
    rt_euler E;
    rt_steady_cache cache; /* Newton's factorisation, kept across continuation steps and speeds */
    rt_road *own_road;   /* flat road when the caller gives none */
    double *y;           /* the Eulerian steady state (E.n) */
    int ready;           /* switched to the free-rim Eulerian layout at this load */
    int at_rest_unpolished; /* y is the static preload, not yet a fixed point of the Eulerian residual */
    double load;
    double *y_pre, h_pre, re_pre; /* the static preload's state, axle height, rolling radius (rt_rolling_restart) */
    /* results */
    double speed, omega0, axle_height, residual;
    double Fx, Fy, Fz, My;        /* spindle, carrier axes [N, N m] */
    double effective_radius;      /* speed / Omega0 [m] */
    double rolling_resistance;    /* -Fx / Fz with My = 0 */
    double footprint_length, footprint_width; /* extent of the tread elements in contact [m] */
    int newton, continuation;
    int factorisations;           /* of the Newton matrix, in all */
} rt_rolling;

/** Inflate the tyre on a flat road (road: NULL = flat). */
int rt_rolling_init(rt_rolling *R, rotyre_tyre *t, const rt_road *road, rt_err *e);
void rt_rolling_free(rt_rolling *R);

/**
 * The static preload to `load` on R fresh from rt_rolling_init, and the switch to the free-rim
 * Eulerian layout (the steady state at rest, not yet polished). Nothing when R is preloaded to
 * that load already; ROTYRE_E_STATE for another load.
 */
int rt_rolling_preload(rt_rolling *R, double load, rt_err *e);

/**
 * Back to the static preload as rt_rolling_preload left it, Newton's kept factorisation
 * dropped (its analysis kept): the next rt_rolling_solve starts from the preload, so a speed's
 * steady state does not depend on what R solved before (a Campbell table on any number of
 * threads, theory §15.7). ROTYRE_E_STATE before a preload.
 */
int rt_rolling_restart(rt_rolling *R, rt_err *e);

/**
 * Static preload (rt_rolling_preload) unless done, then on to the steady free rolling of o in
 * speed_steps steps (0: one; a failed step is halved, up to 6 times). Called again on a solved
 * R with the same load, it continues from the last speed (a speed list).
 */
int rt_rolling_solve(rt_rolling *R, const rt_rolling_opts *o, rt_err *e);

/**
 * Newton on the Eulerian residual from R->y at the current operating point with the axle height
 * *h as one more unknown, closed by Fz = load to tol relative (bordered Newton, §15.6). For the
 * paths to a steady state (this file, steady_transient.c, steady_phase.c).
 */
int rt_rolling_solve_load(rt_rolling *R, double load, double tol, double *h, rt_err *e);

/** Extent of the tread elements in contact along the heading and across [m], and the normal-force
 *  centroid (world x, y), from the model's last evaluation. */
void rt_footprint_extent(const rt_model *md, double heading, double *len, double *wid, double ctr[2]);

/** Fill the result fields from the state R->y at road speed `speed` and axle height h. */
void rt_rolling_results(rt_rolling *R, double speed, double h);

/**
 * The other path (§15.6): static preload, a transient free roll at the preload's axle height
 * for `settle` seconds (stopped when the rim has turned a whole number of grid steps), the
 * Lagrangian state mapped into the Eulerian slots, then Newton with the axle height
 * bordered. R fresh from rt_rolling_init. map_residual (optional): the relative Eulerian
 * residual of the mapped state before Newton.
 */
int rt_rolling_solve_transient(rt_rolling *R, const rt_rolling_opts *o, double settle, double *map_residual, rt_err *e);

/**
 * The steady state of R0 (solved, free rim) on R's grid, which is R0's turned by another grid
 * phase (GRID_PHASE, §18.3): R0's fields moved to R's slots, then Newton with the axle height
 * bordered at R0's speed and load (linear/steady_phase.c). R fresh from rt_rolling_init.
 */
int rt_rolling_solve_from(rt_rolling *R, const rt_rolling *R0, rt_err *e);

/** rt_rolling_init with the tyre's grid turned to phase (in slots, §18.3); the tyre unchanged. */
int rt_rolling_init_at_phase(rt_rolling *R, rotyre_tyre *t, double phase, rt_err *e);

/**
 * rt_rolling_solve_from, where Newton stalls by way of the phase half-way (at most `halvings`
 * times deep). R fresh from rt_rolling_init_at_phase; on failure the caller frees R
 * (rt_rolling_free, also when it was freed here).
 */
int rt_rolling_solve_turned(rt_rolling *R, rotyre_tyre *t, const rt_rolling *R0, int halvings, rt_err *e);

#endif
