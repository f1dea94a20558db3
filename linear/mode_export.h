/*
 * Mode shapes for people (docs/theory.md §15.5): the lines that draw a mode (the crown
 * centre line in the wheel plane and the cross-section through the slot of largest
 * amplitude) and the MAT file with every shape (rotyre modes --shapes).
 */
#ifndef RT_MODE_EXPORT_H
#define RT_MODE_EXPORT_H

#include <complex.h>

#include "model.h"
#include "rolling_modes.h"

/** Doubles per mode that rt_mode_lines writes: 4 nc + 4 nl. */
int rt_mode_lines_size(const rt_mesh *m);

/**
 * The drawing lines of one mode u (3 per free node, world axes) at the steady state y:
 * 4 nc values (x, z of the crown centre row in carrier axes about the wheel centre, then dx,
 * dz), then 4 nl (y, r of the cross-section through the slot of largest amplitude, then dy,
 * dr); displacements are the real part of u e^{-i a} with a making it largest, scaled to a
 * largest |u| of 1.
 */
void rt_mode_lines(const rt_model *md, const double *y, const double complex *u, double *out);

/**
 * Write nm modes (their shapes: 3 nfree each) to a MAT file: reference (steady-state)
 * positions X (nfree x 3, carrier axes about the centre), node grid indices (nfree x 2: around,
 * across), shapes (3 nfree x nm complex, carrier axes, x y z per node), freq_hz, damping_ratio
 * (nm x 1) and names (cell nm x 1).
 */
int rt_mode_shapes_write(const char *path, const rt_model *md, const double *y, int nm, const rt_rolling_mode *modes,
                         const int *which, const double complex *shapes, rt_err *e);

#endif
