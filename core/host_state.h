/*
 * What a host hands a stepping tyre (rotyre_sim, the linear and the fast stepper), checked, and
 * the contact part of what it gets back: shared by core/sim.c, linear/ and fast/.
 */
#ifndef RT_HOST_STATE_H
#define RT_HOST_STATE_H

#include "contact.h"
#include "road.h"
#include "rotyre/rotyre.h"
#include "rt_error.h"

/** The rim state k at time t finite (a status and the reason in e). */
int rt_wheel_state_check(rt_err *e, const rotyre_wheel_state *k, double t);

/** g finite: copied into dst (ROTYRE_OK), else dst untouched (ROTYRE_E_ARG, "who: not finite"). */
int rt_ground_state_take(rt_err *e, const char *who, const rotyre_ground_state *g, rt_ground_state *dst);

/** The contact outputs of o (contact point, road normal, normal force, loaded radius from the
 * wheel centre c, elements in contact) from the contact's totals; NaN without contact. */
void rt_wheel_output_contact(const rt_contact_totals *c, const double centre[3], rotyre_wheel_output *o);

#endif
