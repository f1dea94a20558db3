/* Tests that run the default tyre on another mesh: change the counts in place, re-derive. */
#ifndef ROTYRE_TEST_MESH_H
#define ROTYRE_TEST_MESH_H

#include "tyre_internal.h"

static inline int test_set_mesh(rotyre_tyre *t, int nc, int bead, int sidewall, int shoulder, int crown)
{
    t->p.nc = nc, t->p.nl_bead = bead, t->p.nl_sidewall = sidewall, t->p.nl_shoulder = shoulder, t->p.nl_crown = crown;
    return rt_tyre_rederive(t);
}

/* the coarse interface-test mesh (not converged): 24 around, NL 1/2/1/4 */
static inline int test_set_coarse_mesh(rotyre_tyre *t) { return test_set_mesh(t, 24, 1, 2, 1, 4); }

#endif
