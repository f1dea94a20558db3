/* The tyre handle (struct rotyre_tyre): parameters and what is derived from them. */
#ifndef RT_TYRE_INTERNAL_H
#define RT_TYRE_INTERNAL_H

#include "cross_section.h"
#include "laminate.h"
#include "rotyre/rotyre.h"
#include "rt_object.h"
#include "tyre_params.h"

/** Figures derived from the parameters (what check-tyre reports). */
typedef struct rt_tyre_derived {
    rt_laminate lam[RT_NZONES];
    double zone_area[RT_NZONES];  /* shell surface area per zone [m^2] */
    double zone_mass[RT_NZONES];  /* shell mass per zone [kg] */
    double tread_mass;            /* tread rubber [kg] */
    double total_mass;            /* shell + tread [kg] */
    double free_mass;             /* mass carried by the free (non-bead) nodes [kg] */
    double belt_mass;             /* crown + shoulder shell and tread [kg] */
    double iyy;                   /* mass moment of inertia about the spin axis [kg m^2] */
    int nl, nodes, free_nodes, dof;
} rt_tyre_derived;

/** Arrays behind the pointers of the last rotyre_static_result. */
typedef struct rt_static_store {
    int curve_n, foot_n;
    double *curve_d, *curve_F;
    double *foot_x, *foot_y, *foot_p;
} rt_static_store;

struct rotyre_tyre {
    rt_object obj;
    int loaded;
    rt_tyre_params p;
    rt_cross_section cs;
    rt_tyre_derived d;
    rt_static_store store;
    rotyre_mode *modes_store;     /* behind the last rotyre_modes_result (linear/) */
    double *shapes_store;         /* their shape lines (rotyre_mode.shape) */
    int shapes_nc, shapes_nl;
};

/** Compute cross section, laminates and masses from p into a fresh derived set. */
int rt_tyre_derive(const rt_tyre_params *p, rt_cross_section *cs, rt_tyre_derived *d, rt_err *e);

/** Re-derive a loaded tyre after its parameters were changed in place (tests: other meshes). */
int rt_tyre_rederive(rotyre_tyre *t);

#endif
