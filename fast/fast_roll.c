/* The rig jobs' transient on the fast tyre (rotyre_fast_roll_run; docs/theory.md §19.8). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fast_handle.h"
#include "road.h"
#include "wall_clock.h"

/* the rig's carrier at t: the line from x0 at speed, R = Rz(toe) Rx(camber) (core/model.c) */
static void carrier(const rotyre_roll_opts *o, double h, double y0, double t, double spin, rotyre_wheel_state *k)
{
    memset(k, 0, sizeof *k);
    k->c[0] = o->x0 + o->speed * t, k->c[1] = y0, k->c[2] = h;
    k->v[0] = o->speed;
    const double cg = cos(o->camber), sg = sin(o->camber), ct = cos(o->toe), st = sin(o->toe);
    const double R[9] = {ct, st, 0, -st * cg, ct * cg, sg, st * sg, -ct * sg, cg};
    memcpy(k->R, R, sizeof R);
    k->spin = spin;
    k->rim_angle = remainder(spin * t, 2 * M_PI);
}

int rotyre_fast_roll_run(const rotyre_fast *f, rotyre_road *road, const rotyre_roll_opts *o, rotyre_sample_fn fn,
                         void *user, rotyre_run_stats *stats)
{
    if (!f) return ROTYRE_E_ARG;
    rt_err *e = (rt_err *)&f->obj.err;
    if (!f->have) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_fast_roll_run: the fast tyre is not built");
    if (!o || !(o->rate > 0) || !(o->duration >= 0) || !(o->settle >= 0) || !isfinite(o->speed) || !isfinite(o->x0))
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_fast_roll_run: rate, duration, settle, speed or x0 invalid");
    if (o->rim_impulse != 0 || o->contact_points)
        return rt_err_set(e, ROTYRE_E_UNSUPPORTED, "rotyre_fast_roll_run: %s is not in the fast tyre (use the shell)",
                          o->rim_impulse != 0 ? "a rim impulse" : "the contact points");
    const double V = f->O.speed;
    if (fabs(o->speed - V) > 0.01 * V + 1e-9)
        return rt_err_set(e, ROTYRE_E_ARG,
                          "rotyre_fast_roll_run: %.4g m/s, but the fast tyre was built %s%.4g m/s (it has one speed: "
                          "theory §19.6)", o->speed, V > 0 ? "rolling at " : "standing, ", V);
    if (o->axle_height <= 0 && fabs(o->load - f->B.load) > 0.005 * f->B.load)
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_fast_roll_run: preload %.6g N, the fast tyre's load %.6g N", o->load,
                          f->B.load);
    if (V == 0 && !o->free_rim && o->spin != 0)
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_fast_roll_run: a driven spin on a standing fast tyre");
    /* standing, the rim stands (the standing fast tyre has no spin state, free or not); rolling, a
     * free rim starts at the operating point's spin and a driven one turns at opts->spin or it */
    const int free_rim = o->free_rim && V > 0;
    const double h = o->axle_height > 0 ? o->axle_height : f->O.centre[2];
    const double spin = V == 0 ? 0.0 : !free_rim && o->spin != 0 ? o->spin : f->O.omega0;
    rotyre_fast_stepper *s = rotyre_fast_stepper_new();
    if (!s) return rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_fast_roll_run: out of memory");
    const double w0 = rt_wall_seconds(), dt = 1.0 / o->rate, t0 = -o->settle;
    const long nout = (long)floor(o->duration * o->rate + 1e-9);
    rotyre_wheel_state k;
    rotyre_wheel_output out;
    carrier(o, h, f->O.centre[1], t0, spin, &k);
    int st = rotyre_fast_stepper_start(s, f, road, t0, &k, free_rim, &out);
    if (st > 0) st = ROTYRE_OK; /* a warning: the start is away from the operating point */
    /* settling: host steps of the output's rate up to t = 0 */
    const long nset = (long)ceil(o->settle * o->rate - 1e-9);
    for (long i = 1; !st && i <= nset; ++i) {
        const double t = i == nset ? 0.0 : t0 + i * dt;
        carrier(o, h, f->O.centre[1], t, spin, &k);
        st = rotyre_fast_stepper_advance(s, t, &k, &out);
        if (!st) st = rotyre_fast_stepper_accept(s);
    }
    for (long i = 0; !st && i <= nout; ++i) {
        const double t = i * dt;
        carrier(o, h, f->O.centre[1], t, spin, &k);
        if (i > 0 || nset == 0) {
            if (t > rotyre_fast_stepper_time(s)) st = rotyre_fast_stepper_advance(s, t, &k, &out);
            if (!st) st = rotyre_fast_stepper_accept(s);
        }
        if (st) break;
        rotyre_sample smp;
        memset(&smp, 0, sizeof smp);
        smp.t = t;
        memcpy(smp.F, out.F, sizeof smp.F), memcpy(smp.M, out.M, sizeof smp.M);
        smp.spin = out.spin, smp.rim_angle = out.rim_angle;
        memcpy(smp.centre, k.c, sizeof smp.centre);
        if (road) {
            rt_ground_state gs;
            rt_ground_state_at(rt_road_ground_const((const rt_road *)road), t, &gs);
            smp.ground_z = gs.pos[2];
        }
        smp.contact_elements = out.contact_elements;
        if (fn && fn(user, &smp)) break;
    }
    if (st < 0) rt_err_set(e, st, "rotyre_fast_roll_run: %s", rotyre_last_error(s));
    if (stats) {
        rotyre_fast_stepper_stats(s, stats);
        stats->wall_s = rt_wall_seconds() - w0;
        stats->simulated_s = o->settle + o->duration;
    }
    rotyre_fast_stepper_free(s);
    return st < 0 ? st : ROTYRE_OK;
}
