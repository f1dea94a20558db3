/*
 * The public handle of the linear model (struct rotyre_linear), private to linear/: shared by
 * linear_api.c (build, save, load, G, simulation) and patch_road_api.c (the road patch).
 */
#ifndef RT_LINEAR_HANDLE_H
#define RT_LINEAR_HANDLE_H

#include "linsim.h"
#include "lti.h"
#include "rotyre/rotyre.h"
#include "rt_object.h"

#define RT_LINEAR_NOP 24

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

/**
 * The modal linear simulation of sys (a model's system, possibly with more outputs) at step opts->dt:
 * the modes of A to opts->modal_fmax_hz (0: 350 Hz; damping ratios to 0.5 there), their left
 * vectors and the first-order residual of the rest (theory §17.3). ts optional (modes, walls).
 */
int rt_linear_modal_linsim(const rt_lti *sys, const rotyre_linsim_opts *opts, rt_linsim **sim,
                           rotyre_tf_stats *ts, rt_err *e);

#endif
