/*
 * The stand-alone test rig (docs/user-guide.md): inflation, static loading on a road, and
 * transient rolling with the axle held at the preloaded height (roll, cleat, poster).
 */
#ifndef RT_RIG_H
#define RT_RIG_H

#include "model.h"
#include "rotyre/rotyre.h"
#include "static_solve.h"
#include "tyre_internal.h"

typedef struct rt_rig {
    rotyre_tyre *tyre;
    rt_model md;
    rt_static_solver S;
    rt_carrier_line line;
    double *y;
    double inflated_radius;   /* tread radius after inflation [m] */
    double axle_height;       /* current static axle height [m] */
    double gas_error;         /* with the gas law (md.gas_pvn > 0): the largest |p V^n / gas_pvn - 1|
                               * of the static equilibria */
    int newton;
} rt_rig;

int rt_rig_init(rt_rig *rig, rotyre_tyre *t, const rt_road *road, int with_friction, rt_err *e);
void rt_rig_free(rt_rig *rig);

/** Inflate from the mould shape (pressure ramp), axle high above the road. */
int rt_rig_inflate(rt_rig *rig, rt_err *e);

/** Fix the gas mass at the current state: md.gas_pvn = p V^n with V the enclosed volume now; from
 *  then on the statics and the dynamics of the rig's model follow the gas law. */
void rt_rig_gas_fix(rt_rig *rig);

/** Static equilibrium with the axle at height h (warm start from the current state). */
int rt_rig_static_at(rt_rig *rig, double h, double *Fz, rt_err *e);

/** Find the axle height for vertical load L from the inflated state; curve optional. */
int rt_rig_static_load(rt_rig *rig, double L, int curve_max, double *curve_d, double *curve_F, int *curve_n,
                       rt_err *e);

/** Tread-element pitch around (at the inflated tread radius) and across the crown [m]: what one
 *  element in contact stands for in a footprint's extent. */
void rt_rig_tread_pitch(const rt_rig *rig, double pitch[2]);

#endif
