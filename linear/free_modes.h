/*
 * Undamped modes of the inflated, non-rotating tyre on a fixed rim (docs/theory.md §12):
 * K phi = omega^2 M phi with K the tangent stiffness at the inflated state (membrane,
 * bending, follower pressure; inner friction at rest, no contact) and M the lumped masses,
 * solved by ARPACK in shift-invert mode with a KLU factorisation of K - sigma M.
 */
#ifndef RT_FREE_MODES_H
#define RT_FREE_MODES_H

#include "mode_shape.h"
#include "rig.h"

typedef struct rt_free_mode {
    double freq_hz;
    rt_mode_class cls;
} rt_free_mode;

/**
 * All modes from 0 to fmax [Hz] of the rig's current (inflated, contact-free) state, at
 * most max_modes, ascending. shapes (optional): 3 nfree values per mode, mass-normalised,
 * world axes. Returns ROTYRE_OK, or ROTYRE_E_SOLVER with the reason.
 */
int rt_free_modes(rt_rig *rig, double fmax, int max_modes, rt_free_mode *modes, double *shapes, int *nmodes,
                  rt_err *e);

#endif
