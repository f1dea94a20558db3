/*
 * The public handle of the linear model (struct rotyre_linear), private to linear/: shared by
 * linear_api.c (build, save, load, G, simulation) and patch_road_api.c (the road patch).
 */
#ifndef RT_LINEAR_HANDLE_H
#define RT_LINEAR_HANDLE_H

#include "lti.h"
#include "rotyre/rotyre.h"
#include "rt_object.h"

#define RT_LINEAR_NOP 16

struct rotyre_linear {
    rt_object obj;
    int have;
    rt_lti sys;
    char **state_names, **input_names, **output_names;
    double *x0, y0[6];
    int nop;
    char op_names[RT_LINEAR_NOP][32];
    double op_values[RT_LINEAR_NOP];
    char *tyre_file;
    rotyre_linear_info info;
};

#endif
