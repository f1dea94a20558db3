/*
 * The road patch (docs/theory.md §17.4, §18.4): a small height perturbation
 * fixed in space under the wheel carrier, laid over whatever road the tyre rolls on. It is
 * what the linear model's patch inputs are: the road heights u_ij at nx x ny points of a grid
 * in the carrier's ground plane, and their rates du_ij/dt.
 *
 * Between the points the perturbation is the piecewise-bilinear interpolant of the nodal
 * values, continued by one grid step to zero outside the grid (every node carries a bilinear
 * hat of half-width dx, dy), so the patch surface is continuous everywhere.
 *
 * Applied to a contact sample of the base road at a world point p (in contact.c, after the
 * road query), with the patch's world-fixed height dh(p), gradient g and rate r:
 *     gap' = gap - dh n_z,   n' = normalise(n - (g - (g.n) n)),   v'_z = v_z + r,
 * first order in the perturbation, which is all the linearisation needs (exact for a level
 * road). The rate enters as a vertical velocity of the surface material, so it acts on the
 * penetration rate (normal damping) and, through the normal, on nothing else at first order.
 * A world-fixed shape needs no transport term: the road moving under the carrier does not
 * carry it along (that is the phase delay the inputs themselves hold).
 */
#ifndef RT_ROAD_PATCH_H
#define RT_ROAD_PATCH_H

#include "road.h"

typedef struct rt_road_patch {
    int nx, ny;          /* points along the heading and across */
    double c[2];         /* world x, y of the patch centre */
    double heading;      /* angle of the patch x axis from world x [rad] (the carrier's toe) */
    double dx, dy;       /* grid steps [m] (> 0) */
    double *dz;          /* nx * ny heights, dz[i + nx j], i along the heading [m] (owned) */
    double *rate;        /* nx * ny height rates [m/s] (owned) */
} rt_road_patch;

/**
 * A patch of nx x ny points spanning length x width (the outer points on the edges; one point
 * in a direction: width 0 there, step = the other span or 1 m), all heights and rates 0.
 */
int rt_road_patch_init(rt_road_patch *p, int nx, int ny, double length, double width, const double centre[2],
                       double heading, rt_err *e);
void rt_road_patch_free(rt_road_patch *p);

/** World x, y of point (i, j). */
void rt_road_patch_point(const rt_road_patch *p, int i, int j, double xy[2]);

/** Height, world gradient (dx, dy) and rate of the perturbation at world (x, y). */
void rt_road_patch_eval(const rt_road_patch *p, double x, double y, double *dh, double grad[2], double *rate);

/** Lay the patch over the contact sample c of the base road at the world point pw. */
void rt_road_patch_apply(const rt_road_patch *p, const double pw[3], rt_contact_sample *c);

#endif
