/*
 * Stepping simulation for hosts that drive the rim call by call (STI plugin, co-simulation):
 * accepted / pending states, kinematic interpolation between calls, side-effect-free
 * evaluation (docs/theory.md §14).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rig.h"
#include "host_state.h"
#include "rot3.h"
#include "rotyre/rotyre.h"
#include "rt_object.h"
#include "transient.h"
#include "tyre_internal.h"
#include "wall_clock.h"

/* first step of a reproducible restart, relative to the last step of the accepted advance */
#define RT_SIM_RESTART_STEP 0.1

struct rotyre_sim {
    rt_object obj;
    int started;
    rotyre_tyre *tyre;
    rotyre_road *own_road;     /* flat road when the caller gives none */
    rt_rig rig;
    rt_transient *tr;
    int n;
    /* kinematics: the integrator moves the rim from k0 (at t0) to k1 (at t1) */
    rotyre_wheel_state k0, k1;
    double t0, t1;
    int fixed;                 /* evaluation / statics: the carrier is exactly kfix */
    rotyre_wheel_state kfix;
    /* ground body: own segment once the host sets it */
    int ground_set;
    rt_ground ground;
    rt_ground_state g_acc, g_next;
    /* accepted and pending states */
    double t_acc, *y_acc;
    rotyre_wheel_state k_acc;
    rotyre_wheel_output out_acc;
    int pending;
    double t_pend, *y_pend;
    rotyre_wheel_state k_pend;
    rt_ground_state g_pend;
    rotyre_wheel_output out_pend;
    int at_pending;            /* the integrator's state is y_pend (else y_acc) */
    int reproducible;          /* every advance restarts from the accepted state (default) */
    double h_acc, h_pend;      /* first step of the next advance (part of the accepted state) */
    rt_road_hint *hint_save;
    rt_road_hint rim_hint;     /* the rim-in-road check's road search (its own: forces never see it) */
    double wall0, wall_start;
};

static void to_rim_state(const rotyre_wheel_state *k, rt_rim_state *s)
{
    memcpy(s->c, k->c, sizeof s->c);
    memcpy(s->R, k->R, sizeof s->R);
    memcpy(s->v, k->v, sizeof s->v);
    memcpy(s->w, k->w, sizeof s->w);
    s->phi = k->rim_angle, s->phid = k->spin;
}

/* the carrier seen by the model: fixed, or interpolated over [t0, t1] */
static void sim_carrier(void *user, double t, rt_rim_state *s)
{
    const rotyre_sim *sim = user;
    if (sim->fixed) {
        to_rim_state(&sim->kfix, s);
        return;
    }
    const rotyre_wheel_state *a = &sim->k0, *b = &sim->k1;
    const double h = sim->t1 - sim->t0;
    double u = h > 0 ? (t - sim->t0) / h : 1.0;
    u = fmin(1.0, fmax(0.0, u));
    for (int k = 0; k < 3; ++k) {
        rt_hermite(a->c[k], a->v[k], b->c[k], b->v[k], h, u, &s->c[k], &s->v[k]);
        s->w[k] = (1 - u) * a->w[k] + u * b->w[k];
    }
    rt_rot_interp(a->R, b->R, u, s->R);
    rt_hermite(a->rim_angle, a->spin, b->rim_angle, b->spin, h, u, &s->phi, &s->phid);
}

static int check_wheel_state(rotyre_sim *sim, const rotyre_wheel_state *k, const char *who)
{
    if (!k) return rt_err_set(&sim->obj.err, ROTYRE_E_ARG, "%s: NULL wheel state", who);
    const double *d = (const double *)k;
    for (size_t i = 0; i < sizeof *k / sizeof(double); ++i)
        if (!isfinite(d[i])) return rt_err_set(&sim->obj.err, ROTYRE_E_ARG, "%s: wheel state value %zu is not finite", who, i);
    /* orthonormal, right-handed carrier axes */
    double RtR[9];
    rt_rot_tmul(k->R, k->R, RtR);
    double dev = 0;
    for (int i = 0; i < 9; ++i) dev = fmax(dev, fabs(RtR[i] - (i % 4 == 0 ? 1.0 : 0.0)));
    const double *R = k->R;
    const double det = R[0] * (R[4] * R[8] - R[7] * R[5]) - R[3] * (R[1] * R[8] - R[7] * R[2]) +
                       R[6] * (R[1] * R[5] - R[4] * R[2]);
    if (dev > 1e-6 || det < 0)
        return rt_err_set(&sim->obj.err, ROTYRE_E_ARG,
                          "%s: the carrier rotation is not orthonormal and right-handed (|R^T R - I| = %.3g, det %.6g)",
                          who, dev, det);
    return ROTYRE_OK;
}

/*
 * The rim is rigid and has no contact of its own: a pose that puts its lowest point (at the
 * radius where the tyre meets it, in the wheel plane) into the road is outside what the shell
 * tyre describes (the tread would have to pass through the rim), and its forces would be
 * nonsense. Refused, so a host hears it instead of getting forces.
 */
static int check_rim_clear(rotyre_sim *sim, const rt_road *road, double rb, double t, const rotyre_wheel_state *k,
                           const rt_ground_state *gs, const char *who)
{
    const double *ya = &k->R[3]; /* the spin axis in world components */
    /* downwards in the wheel plane: -(e_z - (e_z . y) y), normalised */
    double d[3] = {ya[2] * ya[0], ya[2] * ya[1], ya[2] * ya[2] - 1.0};
    const double dn = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (dn < 1e-6 || !road) return ROTYRE_OK; /* spin axis vertical: no lowest point */
    const double p[3] = {k->c[0] + rb * d[0] / dn, k->c[1] + rb * d[1] / dn, k->c[2] + rb * d[2] / dn};
    rt_contact_sample c;
    if (rt_road_contact(road, gs, t, p, &sim->rim_hint, &c) != ROTYRE_OK || c.gap >= 0.0)
        return ROTYRE_OK; /* clear, or no road there (the contact reports that) */
    return rt_err_set(&sim->obj.err, ROTYRE_E_ARG,
                      "%s: the wheel centre at (%.4f, %.4f, %.4f) m puts the rim %.1f mm into the road at t = %.9g s "
                      "(its lowest point at the bead radius %.4f m): the shell tyre cannot be carried by a rim in the "
                      "road",
                      who, k->c[0], k->c[1], k->c[2], -1e3 * c.gap, t, rb);
}

/* outputs of the model's last evaluation */
static void collect(const rotyre_sim *sim, double t, rotyre_wheel_output *o)
{
    const rt_model *md = &sim->rig.md;
    memset(o, 0, sizeof *o);
    o->t = t;
    memcpy(o->F, md->spindle.F, sizeof o->F);
    memcpy(o->M, md->spindle.M, sizeof o->M);
    memcpy(o->Fw, md->spindle.Fw, sizeof o->Fw);
    memcpy(o->Mw, md->spindle.Mw, sizeof o->Mw);
    o->spin = md->rim.phid, o->rim_angle = md->rim.phi;
    rt_wheel_output_contact(&md->contact, md->rim.c, o);
}

rotyre_sim *rotyre_sim_new(void)
{
    rotyre_sim *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    rt_object_init(&s->obj);
    rt_ground_init(&s->ground);
    s->reproducible = 1;
    return s;
}

void rotyre_sim_free(rotyre_sim *s)
{
    if (!s) return;
    rt_transient_free(s->tr);
    if (s->started) rt_rig_free(&s->rig);
    rotyre_road_free(s->own_road);
    rt_ground_fini(&s->ground);
    free(s->y_acc), free(s->y_pend), free(s->hint_save);
    rt_object_fini(&s->obj);
    free(s);
}

/* static equilibrium with the carrier at k (free nodes moved rigidly with it from kprev) */
static int static_at(rotyre_sim *s, const rotyre_wheel_state *kprev, const rotyre_wheel_state *k, double tol)
{
    rt_model *md = &s->rig.md;
    double D[9];
    rt_rot_mul(k->R, (double[9]){kprev->R[0], kprev->R[3], kprev->R[6], kprev->R[1], kprev->R[4], kprev->R[7],
                                  kprev->R[2], kprev->R[5], kprev->R[8]},
               D); /* R_k R_prev^T */
    for (int f = 0; f < md->mesh.nfree; ++f) {
        double *x = &s->rig.y[md->off_x + 3 * f], r[3], q[3];
        for (int a = 0; a < 3; ++a) r[a] = x[a] - kprev->c[a];
        for (int a = 0; a < 3; ++a) q[a] = D[a] * r[0] + D[3 + a] * r[1] + D[6 + a] * r[2];
        for (int a = 0; a < 3; ++a) x[a] = k->c[a] + q[a];
    }
    s->kfix = *k;
    int it = 0;
    return rt_static_equilibrium(&s->rig.S, md, s->t_acc, s->rig.y, tol, 40, &it, &s->obj.err);
}


int rotyre_sim_start(rotyre_sim *s, rotyre_tyre *tyre, rotyre_road *road, double t0, const rotyre_wheel_state *k0,
                     int free_rim, rotyre_wheel_output *out)
{
    if (!s) return ROTYRE_E_ARG;
    rt_err *e = &s->obj.err;
    if (s->started) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_sim_start: already started");
    if (!tyre || !tyre->loaded) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_sim_start: no tyre loaded");
    if (!isfinite(t0)) return rt_err_set(e, ROTYRE_E_ARG, "rotyre_sim_start: start time is not finite");
    int st = check_wheel_state(s, k0, "rotyre_sim_start");
    if (st) return st;
    s->wall0 = rt_wall_seconds();
    s->tyre = tyre;
    if (!road) {
        if (!s->own_road) s->own_road = rotyre_road_new(); /* kept over a refused start */
        road = s->own_road;
        if (!road) return rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_sim_start: out of memory");
    }
    /* a refused pose leaves the handle as it was: the caller may start again */
    st = check_rim_clear(s, road, tyre->p.bead_radius, t0, k0, s->ground_set ? &s->g_next : NULL, "rotyre_sim_start");
    if (st) return st;
    st = rt_rig_init(&s->rig, tyre, road, 1, e);
    if (st) return st;
    s->started = 1;
    rt_model *md = &s->rig.md;
    md->carrier = sim_carrier, md->carrier_user = s;
    if (s->ground_set) {
        s->g_acc = s->g_next;
        st = rt_ground_set_segment(&s->ground, t0, &s->g_acc, t0, &s->g_acc, e);
        if (st) return st;
        md->ground = &s->ground;
    }
    s->t_acc = t0;
    /* inflate clear of the road: the host pose lifted by 10 cm along world z */
    rotyre_wheel_state up = *k0;
    up.c[2] += 0.10;
    s->fixed = 1, s->kfix = up;
    rt_model_initial_state(md, t0, s->rig.y);
    const double P = tyre->p.inflation_pressure;
    const double tol = 1e-6 * P * md->mesh.cells[md->mesh.ncells / 2].area;
    md->gas_pvn = 0.0;
    for (int k = 1; k <= 4 && !st; ++k) {
        md->pressure = P * k / 4.0;
        int it = 0;
        st = rt_static_equilibrium(&s->rig.S, md, t0, s->rig.y, tol, 30, &it, e);
    }
    /* GAS_LAW: the gas mass of the inflated tyre, for the static lowering and the dynamics (§10.2) */
    if (!st && tyre->p.gas_law) rt_model_gas_fix(md, t0, s->rig.y);
    /* lower onto the road in steps of at most 1.5 mm (each a static equilibrium) */
    const int nsteps = (int)ceil(0.10 / 1.5e-3);
    rotyre_wheel_state prev = up;
    for (int k = 1; k <= nsteps && !st; ++k) {
        rotyre_wheel_state kk = *k0;
        kk.c[2] = k0->c[2] + 0.10 * (1.0 - (double)k / nsteps);
        kk.v[0] = kk.v[1] = kk.v[2] = 0, kk.w[0] = kk.w[1] = kk.w[2] = 0, kk.spin = 0;
        st = static_at(s, &prev, &kk, tol);
        if (st) rt_err_prefix(e, st, "rotyre_sim_start: static equilibrium %.4g m above the start pose",
                              0.10 * (1.0 - (double)k / nsteps));
        prev = kk;
    }
    if (st) return st;
    /* dynamics: rim states for a free rim, steady-motion velocities */
    if (free_rim) {
        md->spin = RT_SPIN_FREE;
        const int nold = md->n;
        double *y2 = NULL;
        if (!(st = rt_model_layout(md, e))) {
            y2 = calloc((size_t)md->n, sizeof *y2);
            if (!y2) st = rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_sim_start: out of memory");
        }
        if (st) return st;
        memcpy(y2, s->rig.y, (size_t)nold * sizeof *y2);
        y2[md->off_rim] = k0->rim_angle, y2[md->off_rim + 1] = k0->spin;
        free(s->rig.y);
        s->rig.y = y2;
    }
    s->n = md->n;
    rt_model_motion_velocities(md, s->rig.y, k0->c, k0->v, k0->w, k0->spin);
    s->y_acc = malloc((size_t)s->n * sizeof *s->y_acc);
    s->y_pend = malloc((size_t)s->n * sizeof *s->y_pend);
    s->hint_save = malloc((size_t)(md->mesh.ntread > 0 ? md->mesh.ntread : 1) * sizeof *s->hint_save);
    if (!s->y_acc || !s->y_pend || !s->hint_save) return rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_sim_start: out of memory");
    s->kfix = *k0;
    s->k0 = s->k1 = *k0;
    s->t0 = s->t1 = t0;
    s->fixed = 0;
    st = rt_transient_init(&s->tr, md, t0, s->rig.y, e);
    if (st) return st;
    memcpy(s->y_acc, s->rig.y, (size_t)s->n * sizeof *s->y_acc);
    s->k_acc = *k0;
    rt_model_rhs(md, t0, s->y_acc, NULL);
    collect(s, t0, &s->out_acc);
    s->pending = 0, s->at_pending = 0;
    s->h_acc = 1e-5;
    s->wall_start = rt_wall_seconds() - s->wall0;
    if (out) *out = s->out_acc;
    return ROTYRE_OK;
}

static int same_state(const rotyre_wheel_state *a, const rotyre_wheel_state *b) { return !memcmp(a, b, sizeof *a); }

int rotyre_sim_advance(rotyre_sim *s, double t, const rotyre_wheel_state *k, rotyre_wheel_output *out)
{
    if (!s) return ROTYRE_E_ARG;
    rt_err *e = &s->obj.err;
    if (!s->started || !s->tr) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_sim_advance: not started");
    int st = check_wheel_state(s, k, "rotyre_sim_advance");
    if (st) return st;
    if (!isfinite(t) || t < s->t_acc)
        return rt_err_set(e, ROTYRE_E_STATE, "rotyre_sim_advance: t = %.9g s is before the last accepted time %.9g s",
                          t, s->t_acc);
    if (s->pending && t == s->t_pend && same_state(k, &s->k_pend) &&
        (!s->ground_set || !memcmp(&s->g_pend, &s->g_next, sizeof s->g_pend))) {
        if (out) *out = s->out_pend;
        return ROTYRE_OK;
    }
    if (t == s->t_acc) { /* no time to integrate: the accepted state with the rim at k */
        s->pending = 0;
        return rotyre_sim_evaluate(s, k, out);
    }
    rt_model *md = &s->rig.md;
    st = check_rim_clear(s, md->road, md->p->bead_radius, t, k, s->ground_set ? &s->g_next : NULL, "rotyre_sim_advance");
    if (st) return st;
    s->pending = 0;
    s->k0 = s->k_acc, s->t0 = s->t_acc;
    s->k1 = *k, s->t1 = t;
    if (s->ground_set) {
        st = rt_ground_set_segment(&s->ground, s->t_acc, &s->g_acc, t, &s->g_next, e);
        if (st) return st;
        md->ground = &s->ground;
    }
    md->input_epoch++; /* new motion functions: the preconditioner's cached point is stale */
    /* from the accepted state: reproducible stepping restarts the integrator there every
     * time (the result is then a function of the accepted state and the inputs only: host
     * corrector iterations and rejected steps see the same tyre); otherwise only when it
     * moved on to a discarded result */
    if (s->reproducible) {
        /* the restart is of order 1: a first step of a tenth of the last one keeps its error
         * (which shows as numerical damping of the tyre's vibration) small: on the coarse
         * test tyre's 40 Hz poster at RTOL 1e-4 the gap to one continuous run fell from 5.2 %
         * to 2.1 % of the Fz swing (first step = last step: 5.2 %; IDA's own choice: 3.5 %) */
        st = rt_transient_restart(s->tr, s->t_acc, s->y_acc, RT_SIM_RESTART_STEP * s->h_acc, e);
        if (st) return st;
    } else if (s->at_pending) {
        st = rt_transient_reset(s->tr, s->t_acc, s->y_acc, e);
        if (st) return st;
    }
    s->at_pending = 0;
    if ((st = rt_transient_set_stop(s->tr, t, e))) return st;
    st = rt_transient_advance(s->tr, t, e);
    s->at_pending = 1; /* even on failure the integrator has left the accepted state */
    if (st) return st;
    memcpy(s->y_pend, rt_transient_state(s->tr), (size_t)s->n * sizeof *s->y_pend);
    s->t_pend = t, s->k_pend = *k, s->g_pend = s->g_next;
    s->h_pend = rt_transient_next_step(s->tr);
    collect(s, t, &s->out_pend);
    s->pending = 1;
    if (out) *out = s->out_pend;
    return ROTYRE_OK;
}

int rotyre_sim_evaluate(rotyre_sim *s, const rotyre_wheel_state *k, rotyre_wheel_output *out)
{
    if (!s) return ROTYRE_E_ARG;
    rt_err *e = &s->obj.err;
    if (!s->started || !s->tr) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_sim_evaluate: not started");
    int st = check_wheel_state(s, k, "rotyre_sim_evaluate");
    if (st) return st;
    rt_model *md = &s->rig.md;
    const double t = s->pending ? s->t_pend : s->t_acc;
    const double *y = s->pending ? s->y_pend : s->y_acc;
    const rt_ground_state *gs = !s->ground_set ? NULL : s->pending ? &s->g_pend : &s->g_acc;
    if ((st = check_rim_clear(s, md->road, md->p->bead_radius, t, k, gs, "rotyre_sim_evaluate"))) return st;
    /* the road-search warm starts are the only thing an evaluation writes that a later step
     * reads: keep them */
    memcpy(s->hint_save, md->hints, (size_t)md->mesh.ntread * sizeof *s->hint_save);
    s->kfix = *k, s->fixed = 1;
    const int rs = rt_model_rhs(md, t, y, NULL);
    s->fixed = 0;
    rotyre_wheel_output o;
    collect(s, t, &o);
    memcpy(md->hints, s->hint_save, (size_t)md->mesh.ntread * sizeof *s->hint_save);
    if (rs < 0) return rt_err_set(e, ROTYRE_E_SOLVER, "rotyre_sim_evaluate: the road is undefined under a tread element");
    if (out) *out = o;
    return ROTYRE_OK;
}

int rotyre_sim_accept(rotyre_sim *s)
{
    if (!s) return ROTYRE_E_ARG;
    if (!s->started) return rt_err_set(&s->obj.err, ROTYRE_E_STATE, "rotyre_sim_accept: not started");
    if (!s->pending) return ROTYRE_OK;
    memcpy(s->y_acc, s->y_pend, (size_t)s->n * sizeof *s->y_acc);
    s->t_acc = s->t_pend, s->k_acc = s->k_pend, s->out_acc = s->out_pend, s->h_acc = s->h_pend;
    if (s->ground_set) s->g_acc = s->g_pend;
    s->pending = 0;
    s->at_pending = 0; /* the integrator's state is the accepted one: it continues from there */
    return ROTYRE_OK;
}

double rotyre_sim_time(const rotyre_sim *s) { return s ? s->t_acc : NAN; }

int rotyre_sim_set_reproducible(rotyre_sim *s, int on)
{
    if (!s) return ROTYRE_E_ARG;
    s->reproducible = on != 0;
    return ROTYRE_OK;
}

int rotyre_sim_set_ground(rotyre_sim *s, const rotyre_ground_state *g)
{
    if (!s || !g) return ROTYRE_E_ARG;
    rt_ground_state gs;
    memcpy(gs.pos, g->pos, sizeof gs.pos);
    memcpy(gs.R, g->R, sizeof gs.R);
    memcpy(gs.vel, g->vel, sizeof gs.vel);
    memcpy(gs.omega, g->omega, sizeof gs.omega);
    rt_ground chk;
    rt_ground_init(&chk);
    const int st = rt_ground_set_state(&chk, &gs, &s->obj.err);
    rt_ground_fini(&chk);
    if (st) return rt_err_prefix(&s->obj.err, st, "rotyre_sim_set_ground");
    s->g_next = gs;
    if (!s->ground_set && s->started) s->g_acc = gs; /* first state given during the run: no jump from identity */
    s->ground_set = 1;
    return ROTYRE_OK;
}

int rotyre_sim_stats(const rotyre_sim *s, rotyre_run_stats *st)
{
    if (!s || !st) return ROTYRE_E_ARG;
    memset(st, 0, sizeof *st);
    if (!s->tr) return ROTYRE_OK;
    rt_solver_stats ss;
    rt_transient_stats(s->tr, &ss);
    rt_solver_stats_to_run(&ss, st);
    st->simulated_s = s->t_acc;
    st->states = s->n;
    st->wall_s = rt_wall_seconds() - s->wall0, st->preload_wall_s = s->wall_start;
    return ROTYRE_OK;
}
