/* The public fast tyre (struct rotyre_fast; include/rotyre/rotyre.h): what its steppers read. */
#ifndef RT_FAST_HANDLE_H
#define RT_FAST_HANDLE_H

#include "fast_operator.h"
#include "rotyre/rotyre.h"
#include "rt_object.h"

struct rotyre_fast {
    rt_object obj;
    int have;
    rotyre_tyre *tyre;
    rt_model md;           /* the tyre's mesh and parameters (the contact's), never stepped */
    rt_fast_basis B;
    rt_fast_op O;
    rotyre_fast_info info;
    double time_step;      /* [FAST] TIME_STEP [s] */
    char cache_file[4200];
};

#endif
