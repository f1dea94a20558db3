/*
 * The public fast stepper (include/rotyre/rotyre.h; docs/theory.md §19.8): a host's rim
 * kinematics as the fast model's carrier pose, the model stepped on a fixed grid, the outputs
 * as a wheel output. The grid and the host times as in the linear stepper (lin_stepper.h):
 * accepted is the model at the last grid point not after the accepted host time with that host
 * sample; advance steps from it every time (a rejected step costs nothing to undo), the grid
 * points inside the host step taking the host's motion interpolated (positions cubic Hermite,
 * rotations along their logarithm), and the output at a host time between grid points is
 * interpolated from a tentative step on the host's motion continued.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fast_handle.h"
#include "fast_model.h"
#include "host_state.h"
#include "road.h"
#include "rot3.h"
#include "vec3.h"
#include "wall_clock.h"

/* a host time closer than this many steps to a grid point is on it */
#define ON_GRID 1e-6

/* one host sample in the model's terms */
typedef struct host_sample {
    double t;
    double c[3], v[3];   /* wheel centre and its velocity, world */
    double R[9];         /* the host's carrier axes */
    double Q[9];         /* the model's carrier: R, or rolling, R without its pitch */
    double w[3];         /* the model carrier's angular velocity */
    double spin_dev;     /* driven rolling rim: the material's spin in Q beyond Omega0 */
    double spin_host;    /* the host's rim spin relative to its carrier, and the rim angle */
    double rim_angle;
} host_sample;

/* what the host gets back, and the free rim's angle */
typedef struct out_state {
    double y[6];         /* spindle loads, the model carrier's axes */
    rt_contact_totals contact;
    double spin_dev;     /* the model's spin state (free rim) */
    double phi;          /* free rim: the rim angle beyond Omega0 t, at the output's time */
    double phi_grid;     /* the same at the grid point of the state (where the next run starts) */
} out_state;

struct rotyre_fast_stepper {
    rt_object obj;
    const rotyre_fast *fm;
    const rt_road *road;
    rotyre_road *own_flat;
    rt_fast_model F;
    rt_fast_snap snap[3];        /* accepted, pending, scratch (evaluate) */
    int acc, pend, started, pending, rolling, free_rim;
    double t0, h, psi0;          /* psi0: the rim angle at the start */
    host_sample ha, hp;          /* the accepted and pending host samples */
    out_state oa, op;
    rt_ground_state ga, gnext, gcur; /* ground at the accepted time, for the next advance, at a step */
    int ground_given;
    long steps, iterations, refreshes;
    double wall;
};

rotyre_fast_stepper *rotyre_fast_stepper_new(void)
{
    rotyre_fast_stepper *s = calloc(1, sizeof *s);
    if (s) rt_object_init(&s->obj);
    return s;
}

static void reset(rotyre_fast_stepper *s)
{
    rt_fast_model_free(&s->F);
    for (int k = 0; k < 3; ++k) rt_fast_snap_free(&s->snap[k]);
    rotyre_road_free(s->own_flat);
    s->own_flat = NULL;
    s->started = s->pending = 0;
}

void rotyre_fast_stepper_free(rotyre_fast_stepper *s)
{
    if (!s) return;
    reset(s);
    rt_object_fini(&s->obj);
    free(s);
}


/* the ground at time t: between the accepted one and the one given for the next advance
 * (cubic Hermite in position, rotation along its logarithm), or the road's own */
static const rt_ground_state *ground_at(rotyre_fast_stepper *s, double t, double tp)
{
    if (!s->ground_given) return NULL;
    const rt_ground_state *a = &s->ga, *b = &s->gnext;
    const double ta = s->ha.t, dt = tp - ta;
    const double u = dt > 0 ? (t - ta) / dt : 1.0;
    for (int i = 0; i < 3; ++i) {
        rt_hermite(a->pos[i], a->vel[i], b->pos[i], b->vel[i], dt, u, &s->gcur.pos[i], &s->gcur.vel[i]);
        s->gcur.omega[i] = a->omega[i] + u * (b->omega[i] - a->omega[i]);
    }
    rt_rot_interp(a->R, b->R, u, s->gcur.R);
    return &s->gcur;
}

/* the road's normal at the carrier (the ground's z axis) */
static void road_normal(const rotyre_fast_stepper *s, double n[3])
{
    rt_ground_state g;
    if (s->ground_given) g = s->gnext;
    else rt_ground_state_at(rt_road_ground_const(s->road), s->ha.t, &g);
    n[0] = g.R[6], n[1] = g.R[7], n[2] = g.R[8];
}

/* the host's rim k at t as the model's carrier */
static void sample_of(const rotyre_fast_stepper *s, double t, const rotyre_wheel_state *k, host_sample *h)
{
    h->t = t;
    memcpy(h->c, k->c, sizeof h->c), memcpy(h->v, k->v, sizeof h->v), memcpy(h->R, k->R, sizeof h->R);
    h->spin_host = k->spin, h->rim_angle = k->rim_angle;
    const double *y = &k->R[3];
    const double wy = dot3(k->w, y);
    if (!s->rolling) {
        memcpy(h->Q, k->R, sizeof h->Q), memcpy(h->w, k->w, sizeof h->w);
        h->spin_dev = 0.0;
        return;
    }
    /* the wheel plane's axes without the carrier's pitch: y the spin axis, z toward the road's
     * normal in the wheel plane (the Eulerian deformation stands under the carrier, theory §19.8) */
    double n[3], z[3], x[3];
    road_normal(s, n);
    const double ny = dot3(n, y);
    for (int i = 0; i < 3; ++i) z[i] = n[i] - ny * y[i];
    const double nz = sqrt(dot3(z, z));
    if (nz > 1e-9) {
        for (int i = 0; i < 3; ++i) z[i] /= nz;
    } else {
        memcpy(z, &k->R[6], sizeof z);
    }
    cross3(y, z, x);
    for (int i = 0; i < 3; ++i) h->Q[i] = x[i], h->Q[3 + i] = y[i], h->Q[6 + i] = z[i];
    for (int i = 0; i < 3; ++i) h->w[i] = k->w[i] - wy * y[i];
    h->spin_dev = k->spin + wy - s->fm->O.omega0;
}

/* the carrier at time t between the host samples a (accepted) and b, continued beyond b */
static void carrier_at(rotyre_fast_stepper *s, const host_sample *a, const host_sample *b, double t)
{
    const double dt = b->t - a->t;
    const double u = dt > 0 ? (t - a->t) / dt : 1.0;
    double d[3], v[3], acc[3], w[3], al[3], Q[9];
    for (int i = 0; i < 3; ++i) {
        double p, pv;
        if (dt > 0) {
            rt_hermite(a->c[i], a->v[i], b->c[i], b->v[i], dt, u, &p, &pv);
            acc[i] = ((12 * u - 6) * (a->c[i] - b->c[i]) + (6 * u - 4) * dt * a->v[i] + (6 * u - 2) * dt * b->v[i]) / (dt * dt);
            al[i] = (b->w[i] - a->w[i]) / dt;
        } else {
            p = b->c[i], pv = b->v[i], acc[i] = al[i] = 0.0;
        }
        d[i] = p - s->fm->O.centre[i], v[i] = pv;
        w[i] = a->w[i] + u * (b->w[i] - a->w[i]);
    }
    rt_rot_interp(a->Q, b->Q, u, Q);
    rt_fast_model_set_carrier(&s->F, Q, d, v, w);
    rt_fast_model_set_carrier_accel(&s->F, acc, al);
    s->F.spin_dev = a->spin_dev + u * (b->spin_dev - a->spin_dev);
}

/* the model's outputs now */
static void collect(const rotyre_fast_stepper *s, out_state *o, double phi)
{
    memcpy(o->y, s->F.spindle, sizeof o->y);
    o->contact = s->F.contact;
    o->spin_dev = s->rolling ? s->F.q[2 * s->F.O->m] : 0.0;
    o->phi = o->phi_grid = phi;
}

/* the wheel output for the host at k from o (the model carrier's axes Q) */
static void wheel_output(const rotyre_fast_stepper *s, double t, const rotyre_wheel_state *k, const host_sample *h,
                         const out_state *o, rotyre_wheel_output *out)
{
    memset(out, 0, sizeof *out);
    out->t = t;
    matv3(h->Q, o->y, out->Fw), matv3(h->Q, &o->y[3], out->Mw);
    mattv3(k->R, out->Fw, out->F), mattv3(k->R, out->Mw, out->M);
    if (s->free_rim) {
        const double wy = dot3(k->w, &k->R[3]);
        out->spin = s->fm->O.omega0 + o->spin_dev - wy;
        out->rim_angle = remainder(s->psi0 + s->fm->O.omega0 * (t - s->t0) + o->phi, 2 * M_PI);
    } else {
        out->spin = k->spin, out->rim_angle = k->rim_angle;
    }
    rt_wheel_output_contact(&o->contact, k->c, out);
}

static double grid_time(const rotyre_fast_stepper *s, long n) { return s->t0 + (double)n * s->h; }
static long grid_index(const rotyre_fast_stepper *s, double t) { return lround((t - s->t0) / s->h); }

/* one grid step to the model's next grid point, the carrier on the host's motion a -> b */
static int grid_step(rotyre_fast_stepper *s, const host_sample *a, const host_sample *b, double *phi)
{
    const double t1 = grid_time(s, grid_index(s, s->F.t) + 1);
    carrier_at(s, a, b, t1);
    s->F.ground = ground_at(s, t1, b->t);
    const double sd0 = s->rolling ? s->F.q[2 * s->F.O->m] : 0.0;
    const long it0 = s->F.iterations, rf0 = s->F.refreshes;
    const int st = rt_fast_model_step(&s->F, &s->obj.err);
    s->steps++, s->iterations += s->F.iterations - it0, s->refreshes += s->F.refreshes - rf0;
    if (!st && s->free_rim) *phi += 0.5 * (sd0 + s->F.q[2 * s->F.O->m]) * s->h;
    return st;
}

/*
 * From the accepted state to the host sample b: the grid points up to b's time into snapshot
 * `into`, the output at b's time into o. The model is left at some state (every run restores
 * the accepted one first).
 */
static int run_to(rotyre_fast_stepper *s, const host_sample *b, int into, out_state *o)
{
    const double w0 = rt_wall_seconds();
    rt_fast_model_restore(&s->F, &s->snap[s->acc]);
    const host_sample *a = &s->ha;
    double phi = s->oa.phi_grid;
    int st = ROTYRE_OK;
    while (!st && grid_time(s, grid_index(s, s->F.t) + 1) <= b->t + ON_GRID * s->h) st = grid_step(s, a, b, &phi);
    if (!st) {
        rt_fast_model_save(&s->F, &s->snap[into]);
        collect(s, o, phi);
        const double th = (b->t - s->F.t) / s->h;
        if (th > ON_GRID) {
            /* the output between grid points: a tentative step on the host's motion continued */
            out_state o1;
            double phi1 = phi;
            st = grid_step(s, a, b, &phi1);
            if (!st) {
                collect(s, &o1, phi1);
                for (int i = 0; i < 6; ++i) o->y[i] += th * (o1.y[i] - o->y[i]);
                o->spin_dev += th * (o1.spin_dev - o->spin_dev);
                o->phi += th * (o1.phi - o->phi);
                if (th > 0.5) o->contact = o1.contact;
            }
        }
    }
    s->wall += rt_wall_seconds() - w0;
    return st;
}

int rotyre_fast_stepper_start(rotyre_fast_stepper *s, const rotyre_fast *f, const rotyre_road *road, double t0,
                              const rotyre_wheel_state *k0, int free_rim, rotyre_wheel_output *out)
{
    if (!s) return ROTYRE_E_ARG;
    rt_err *e = &s->obj.err;
    rt_buf_clear(&s->obj.warnings);
    reset(s);
    if (!f || !f->have) return rt_err_set(e, ROTYRE_E_ARG, "rotyre_fast_stepper_start: no fast tyre");
    int st = rt_wheel_state_check(e, k0, t0);
    if (st) return rt_err_prefix(e, st, "rotyre_fast_stepper_start");
    s->fm = f, s->rolling = f->O.nr > 0, s->free_rim = !!free_rim && s->rolling;
    /* a standing fast tyre holds its rim (no spin state): on a poster Fz does not see the rim's
     * rotation, and Fx is zero by symmetry (said below) */
    const int rim_held = !!free_rim && !s->rolling;
    if (!road && !(road = s->own_flat = rotyre_road_new())) return rt_err_set(e, ROTYRE_E_NOMEM, "fast stepper: out of memory");
    s->road = (const rt_road *)road;
    s->t0 = t0, s->h = f->time_step, s->psi0 = k0->rim_angle;
    if (!s->ground_given) rt_ground_state_at(rt_road_ground_const(s->road), t0, &s->gnext);
    s->ga = s->gnext;
    st = rt_fast_model_init(&s->F, &f->O, &f->md, s->road, t0, s->h, e);
    for (int k = 0; !st && k < 3; ++k)
        if (rt_fast_snap_init(&s->snap[k], &s->F)) st = rt_err_set(e, ROTYRE_E_NOMEM, "fast stepper: out of memory");
    if (!st) {
        /* the road stands in the world; the host moves the carrier over it */
        memset(s->F.road_vel, 0, sizeof s->F.road_vel);
        if (s->rolling && !s->free_rim) st = rt_fast_model_prescribe_spin(&s->F, 1, e);
    }
    if (st) {
        reset(s);
        return rt_err_prefix(e, st, "rotyre_fast_stepper_start");
    }
    sample_of(s, t0, k0, &s->ha);
    carrier_at(s, &s->ha, &s->ha, t0);
    rt_fast_model_set_carrier_accel(&s->F, NULL, NULL);
    s->F.ground = ground_at(s, t0, t0);
    int warn = 0;
    if (!s->rolling) {
        /* standing: static equilibrium at the host's pose */
        st = rt_fast_model_rest(&s->F, e);
    } else {
        /* rolling: the operating point's steady state carried to the host */
        st = rt_fast_model_evaluate(&s->F, e);
        const double vf = dot3(k0->v, s->ha.Q);
        if (fabs(vf - f->O.speed) > 0.02 * f->O.speed + 0.05)
            rt_buf_printf(&s->obj.warnings, "start: the host's forward speed %.4g m/s, the fast tyre's %.4g m/s; ", vf,
                          f->O.speed), warn = 1;
    }
    if (!st) {
        double n[3];
        road_normal(s, n);
        const double hgt = dot3(k0->c, n) - dot3(s->ga.pos, n);
        if (fabs(hgt - f->B.axle_height) > 0.005)
            rt_buf_printf(&s->obj.warnings, "start: wheel centre %.4g m above the road's origin plane, the fast tyre's "
                          "axle height %.4g m (linear about the load: theory §19.6); ", hgt, f->B.axle_height), warn = 1;
        if (rim_held)
            rt_buf_printf(&s->obj.warnings, "start: the standing fast tyre holds its rim (a free rim needs a rolling one: "
                          "no fore-aft rim mode); "), warn = 1;
        if (!s->rolling && fabs(k0->spin) > 0.1)
            rt_buf_printf(&s->obj.warnings, "start: the rim spins at %.4g rad/s on a standing fast tyre (its rim stands); ",
                          k0->spin), warn = 1;
    }
    if (st) {
        reset(s);
        return rt_err_prefix(e, st, "rotyre_fast_stepper_start");
    }
    s->acc = 0, s->pend = 1;
    rt_fast_model_save(&s->F, &s->snap[s->acc]);
    collect(s, &s->oa, 0.0);
    s->op = s->oa, s->hp = s->ha;
    s->started = 1;
    if (out) wheel_output(s, t0, k0, &s->ha, &s->oa, out);
    return warn ? ROTYRE_WARNING : ROTYRE_OK;
}

static int started(rotyre_fast_stepper *s, const char *where)
{
    if (!s) return ROTYRE_E_ARG;
    if (!s->started) return rt_err_set(&s->obj.err, ROTYRE_E_STATE, "%s: not started", where);
    return ROTYRE_OK;
}

int rotyre_fast_stepper_advance(rotyre_fast_stepper *s, double t, const rotyre_wheel_state *k, rotyre_wheel_output *out)
{
    int st = started(s, "rotyre_fast_stepper_advance");
    if (st) return st;
    rt_err *e = &s->obj.err;
    if ((st = rt_wheel_state_check(e, k, t))) return rt_err_prefix(e, st, "rotyre_fast_stepper_advance");
    if (t < s->ha.t)
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_fast_stepper_advance: t = %.9g s is before the accepted time %.9g s", t,
                          s->ha.t);
    host_sample b;
    sample_of(s, t, k, &b);
    out_state o;
    if ((st = run_to(s, &b, s->pend, &o))) {
        s->pending = 0;
        return rt_err_prefix(e, st, "rotyre_fast_stepper_advance");
    }
    s->hp = b, s->op = o, s->pending = 1;
    if (out) wheel_output(s, t, k, &b, &o, out);
    return ROTYRE_OK;
}

int rotyre_fast_stepper_evaluate(rotyre_fast_stepper *s, const rotyre_wheel_state *k, rotyre_wheel_output *out)
{
    int st = started(s, "rotyre_fast_stepper_evaluate");
    if (st) return st;
    rt_err *e = &s->obj.err;
    const double t = s->pending ? s->hp.t : s->ha.t;
    if ((st = rt_wheel_state_check(e, k, t))) return rt_err_prefix(e, st, "rotyre_fast_stepper_evaluate");
    if (!out) return ROTYRE_E_ARG;
    host_sample b;
    sample_of(s, t, k, &b);
    out_state o;
    /* the current step recomputed with the rim at k into the scratch snapshot */
    if ((st = run_to(s, &b, 2, &o))) return rt_err_prefix(e, st, "rotyre_fast_stepper_evaluate");
    wheel_output(s, t, k, &b, &o, out);
    return ROTYRE_OK;
}

int rotyre_fast_stepper_accept(rotyre_fast_stepper *s)
{
    int st = started(s, "rotyre_fast_stepper_accept");
    if (st) return st;
    if (!s->pending) return ROTYRE_OK;
    const int a = s->acc;
    s->acc = s->pend, s->pend = a;
    s->ha = s->hp, s->oa = s->op;
    if (s->ground_given) s->ga = s->gnext;
    s->pending = 0;
    return ROTYRE_OK;
}

double rotyre_fast_stepper_time(const rotyre_fast_stepper *s)
{
    return s && s->started ? s->ha.t : NAN;
}

int rotyre_fast_stepper_set_ground(rotyre_fast_stepper *s, const rotyre_ground_state *g)
{
    if (!s || !g) return ROTYRE_E_ARG;
    const int st = rt_ground_state_take(&s->obj.err, "rotyre_fast_stepper_set_ground", g, &s->gnext);
    if (st) return st;
    if (!s->started) s->ga = s->gnext; /* the start's ground */
    s->ground_given = 1;
    return ROTYRE_OK;
}

int rotyre_fast_stepper_stats(const rotyre_fast_stepper *s, rotyre_run_stats *stats)
{
    if (!s || !stats) return ROTYRE_E_ARG;
    memset(stats, 0, sizeof *stats);
    stats->steps = s->steps, stats->newton_iters = s->iterations, stats->jacobian_evals = s->refreshes;
    stats->wall_s = s->wall, stats->states = s->started ? s->F.O->N : 0;
    stats->simulated_s = s->started ? s->ha.t - s->t0 : 0.0;
    return ROTYRE_OK;
}
