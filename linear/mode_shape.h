/*
 * Names a tyre mode from its shape (docs/theory.md §12): the displacement of every grid node
 * is split into radial, tangential and lateral parts in the rim frame, Fourier-analysed
 * around the circumference, and split into the parts symmetric and antisymmetric about the
 * tyre's mid-plane. The dominant harmonic n and the in-plane / out-of-plane share give the
 * name: "R<n>" (in-plane, symmetric: radial-tangential belt mode of order n, with "R1" the
 * belt translation), "rotation" (n = 0, tangential), "breathing" (n = 0, radial),
 * "lateral" (n = 0 out-of-plane), "yaw/camber" (n = 1 out-of-plane), "L<n>" (out-of-plane,
 * n >= 2). A mode whose cross-section shape changes sign across the crown gets ".2", etc.
 */
#ifndef RT_MODE_SHAPE_H
#define RT_MODE_SHAPE_H

#include "mesh.h"

typedef struct rt_mode_class {
    int harmonic;          /* dominant circumferential order n */
    double inplane;        /* share of the mass-weighted energy in radial + tangential motion */
    double symmetric;      /* share of the energy symmetric about the mid-plane (in-plane sense) */
    double radial;         /* share in radial motion */
    int meridional;        /* 1 + sign changes of the crown-region cross-section shape */
    char name[40];
} rt_mode_class;

/**
 * Classify a real mode shape u (3 per free node, world axes) of the mesh in the rim frame
 * given by the carrier rotation R (column-major, carrier -> world) and the rim angle phi.
 */
void rt_mode_classify(const rt_mesh *m, const double R[9], double phi, const double *u, rt_mode_class *c);

#endif
