/*
 * Tread and contact (docs/theory.md §6): brush elements on the crown cells, each with a
 * smooth normal law against the road (Hunt-Crossley damping) and a 2-D LuGre/elastoplastic
 * bristle in the road plane (static and sliding friction, Stribeck speed). The road is only
 * sampled through roads/road.h, so any road type and a moving ground body work.
 */
#ifndef RT_CONTACT_H
#define RT_CONTACT_H

#include "mesh.h"
#include "road.h"
#include "road_patch.h"
#include "tyre_params.h"

/** Largest bristle relaxation rate [1/s] (off contact): 20 us time constant. */
#define RT_BRISTLE_RATE_MAX 5e4

/** Per-element results of the last evaluation (for footprint, pressure map, outputs). */
typedef struct rt_tread_state {
    double fn;        /* normal force [N] */
    double ft[3];     /* tangential force on the tyre, world [N] */
    double p[3];      /* tread tip position, world [m] */
    double pen;       /* penetration [m] (> 0 in contact) */
    double slip[2];   /* slip velocity in the road plane (road-frame x, y) [m/s] */
} rt_tread_state;

typedef struct rt_contact_totals {
    double force[3];  /* sum of contact forces on the tyre, world [N] */
    int in_contact;   /* elements with penetration > 0 */
    double fn_sum;        /* sum of the normal forces [N] */
    double fn_point[3];   /* sum of normal force times tread-tip position (contact centroid) [N m] */
    double fn_normal[3];  /* sum of normal force times road normal [N] */
} rt_contact_totals;

/**
 * Contact forces of all tread elements, added to f (node layout of mesh.h), and the bristle
 * rates zbdot (2 per element, road-frame x/y deflection rate). zb: bristle deflections.
 * hints: one per element (warm start of the road search). st: per-element output or NULL.
 * Returns ROTYRE_OK or the road's status (a point outside a road whose border says error).
 */
int tread_contact_forces(const rt_mesh *m, const rt_tyre_params *p, const rt_road *road,
                         const rt_road_patch *patch, const rt_ground_state *gs, double t, const double *x, const double *v,
                         const double *zb, rt_road_hint *hints, double *f, double *zbdot,
                         rt_tread_state *st, rt_contact_totals *tot);

/**
 * The fast model's contact (docs/theory.md §19): the elements elem[0..nelem) only, each
 * bristle stepped by backward Euler over h > 0 from zb_old (2 per listed element) with the
 * slip and rate of this evaluation; zb_new receives the stepped deflections, which the forces
 * use. hints, st: one per listed element (or NULL). Forces are added to f (all-node layout).
 */
int tread_contact_step(const rt_mesh *m, const rt_tyre_params *p, const rt_road *road, const rt_ground_state *gs,
                       double t, int nelem, const int *elem, const double *x, const double *v, const double *zb_old,
                       double h, rt_road_hint *hints, double *f, double *zb_new, rt_tread_state *st,
                       rt_contact_totals *tot);

/**
 * Footprint length and width (world x, y) of n evaluated elements: st[k] of element idx[k]
 * (idx NULL: k), over the tips whose pressure is at least 2 % of the peak (below is the
 * smoothing tail), each standing for its pitch.
 */
void tread_footprint_extent(int n, const rt_tread_state *st, const rt_tread_elem *elems, const int *idx, double pitch_x,
                            double pitch_y, double *len, double *wid);

#endif
