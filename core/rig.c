/* Test rig: inflate, load, roll. */
#include "rig.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>

#include "transient.h"
#include "wall_clock.h"

int rt_rig_init(rt_rig *rig, rotyre_tyre *t, const rt_road *road, int with_friction, rt_err *e)
{
    memset(rig, 0, sizeof *rig);
    rig->tyre = t;
    int st = rt_model_init(&rig->md, &t->p, &t->cs, e);
    if (st) return st;
    rig->md.road = road;
    rig->md.ground = NULL; /* rt_road_contact uses the road's own ground body */
    rig->md.use_friction = with_friction && t->p.inner_friction_ratio > 0;
    rig->md.carrier = rt_carrier_line_eval;
    rig->md.carrier_user = &rig->line;
    rig->line.c0[2] = t->p.unloaded_radius + 0.05; /* clear of the road */
    st = rt_model_layout(&rig->md, e);
    if (!st) st = rt_static_init(&rig->S, &rig->md, e);
    if (!st) {
        rig->y = calloc((size_t)rig->md.n, sizeof *rig->y);
        if (!rig->y) st = rt_err_set(e, ROTYRE_E_NOMEM, "rig: out of memory");
    }
    if (st) {
        rt_rig_free(rig);
        return st;
    }
    rt_model_initial_state(&rig->md, 0.0, rig->y);
    return ROTYRE_OK;
}

void rt_rig_free(rt_rig *rig)
{
    rt_static_free(&rig->S);
    rt_model_free(&rig->md);
    free(rig->y);
    memset(rig, 0, sizeof *rig);
}

/* force tolerance: 1e-6 of the pressure force on one cell, so far below any output */
static double force_tol(const rt_rig *rig)
{
    const rt_mesh *m = &rig->md.mesh;
    return 1e-6 * rig->tyre->p.inflation_pressure * m->cells[m->ncells / 2].area;
}

int rt_rig_inflate(rt_rig *rig, rt_err *e)
{
    const double P = rig->tyre->p.inflation_pressure;
    int it = 0;
    rig->md.gas_pvn = 0.0; /* inflation sets the pressure; the gas mass is fixed after it */
    for (int k = 1; k <= 4; ++k) {
        rig->md.pressure = P * k / 4.0;
        int st = rt_static_equilibrium(&rig->S, &rig->md, 0.0, rig->y, force_tol(rig), 30, &it, e);
        if (st) return rt_err_prefix(e, st, "inflation to %g Pa", rig->md.pressure);
        rig->newton += it;
    }
    /* tread radius: the lowest tread tip below the axle */
    double zmin = 1e30;
    for (int k = 0; k < rig->md.mesh.ntread; ++k) zmin = fmin(zmin, rig->md.tread[k].p[2]);
    rig->inflated_radius = rig->line.c0[2] - zmin;
    rig->axle_height = rig->line.c0[2];
    if (rig->tyre->p.gas_law) rt_rig_gas_fix(rig); /* the file's GAS_LAW: the gas mass of the inflated tyre */
    return ROTYRE_OK;
}

/* the enclosed volume at the state y (the model's evaluation there) */
static double rig_volume(rt_rig *rig)
{
    rt_model_rhs(&rig->md, 0.0, rig->y, NULL);
    return rig->md.volume;
}

void rt_rig_gas_fix(rt_rig *rig) { rt_model_gas_fix(&rig->md, 0.0, rig->y); }

int rt_rig_static_at(rt_rig *rig, double h, double *Fz, rt_err *e)
{
    /* move the free nodes rigidly with the axle: a good predictor, no spurious bead load */
    const double dz = h - rig->line.c0[2];
    for (int f = 0; f < rig->md.mesh.nfree; ++f) rig->y[rig->md.off_x + 3 * f + 2] += dz;
    rig->line.c0[2] = h;
    int it = 0;
    int st = rt_static_equilibrium(&rig->S, &rig->md, 0.0, rig->y, force_tol(rig), 40, &it, e);
    rig->newton += it;
    /* with the gas law the equilibrium's pressure is the gas law's (rt_static_equilibrium, §10.1) */
    if (!st && rig->md.gas_pvn > 0) rig->gas_error = fmax(rig->gas_error, rig->md.gas_error);
    if (st) return rt_err_prefix(e, st, "static equilibrium at axle height %.6g m", h);
    rig->axle_height = h;
    if (Fz) *Fz = rig->md.spindle.F[2];
    return ROTYRE_OK;
}

int rt_rig_static_load(rt_rig *rig, double L, int curve_max, double *curve_d, double *curve_F, int *curve_n,
                       rt_err *e)
{
    const double R = rig->inflated_radius;
    int n = 0;
    double d_prev = 0.0, F_prev = 0.0, F = 0.0, d = 0.0;
    /* displacement-controlled steps until the load is passed: 1.5 mm for a load-deflection
     * curve, else 4 mm (a preload: half the factorisations on the shipped tyre, §10), halved
     * back towards 1.5 mm from the last equilibrium when a step does not converge */
    const double fine = 1.5e-3;
    double step = curve_d ? fine : 4e-3;
    double *ylast = malloc((size_t)rig->md.n * sizeof *ylast), hlast = rig->line.c0[2];
    if (!ylast) return rt_err_set(e, ROTYRE_E_NOMEM, "static load: out of memory");
    memcpy(ylast, rig->y, (size_t)rig->md.n * sizeof *ylast);
    while (F < L) {
        d += step;
        if (d > 0.5 * (R - rig->tyre->p.rim_radius)) {
            free(ylast);
            return rt_err_set(e, ROTYRE_E_SOLVER,
                              "static load: %g N not reached at a deflection of %g m (half the sidewall height): the "
                              "load is impossible for this tyre",
                              L, d);
        }
        int st = rt_rig_static_at(rig, R - d, &F, e);
        if (st == ROTYRE_E_SOLVER && step > fine) {
            memcpy(rig->y, ylast, (size_t)rig->md.n * sizeof *ylast);
            rig->line.c0[2] = hlast;
            d -= step;
            step = fmax(fine, 0.5 * step);
            F = F_prev;
            continue;
        }
        if (st) {
            free(ylast);
            return st;
        }
        memcpy(ylast, rig->y, (size_t)rig->md.n * sizeof *ylast);
        hlast = rig->line.c0[2];
        if (curve_d && n < curve_max) curve_d[n] = d, curve_F[n] = F, ++n;
        if (F < L) d_prev = d, F_prev = F;
    }
    free(ylast);
    /* secant on the axle height to the target load (0.01 % is far below the output digits) */
    double da = d_prev, Fa = F_prev, db = d, Fb = F;
    for (int k = 0; k < 30 && fabs(F - L) > 1e-4 * L; ++k) {
        const double dn = db + (L - Fb) * (db - da) / (Fb - Fa);
        int st = rt_rig_static_at(rig, R - dn, &F, e);
        if (st) return st;
        da = db, Fa = Fb, db = dn, Fb = F;
    }
    if (curve_n) *curve_n = n;
    return ROTYRE_OK;
}

/* ---------------------------------------------------------------- public API: static */

/* dFz/d(deflection) at axle height h0: central difference of +-0.5 mm from the current state */
static int stiffness_at(rt_rig *rig, double h0, double *k, rt_err *e)
{
    const double dh = 5e-4;
    double Fm = 0.0, Fp = 0.0;
    int st = rt_rig_static_at(rig, h0 - dh, &Fp, e);
    if (!st) st = rt_rig_static_at(rig, h0 + dh, &Fm, e);
    *k = (Fp - Fm) / (2 * dh);
    return st;
}

static int store_arrays(rt_static_store *s, int ncurve, int nfoot)
{
    free(s->curve_d), free(s->curve_F), free(s->foot_x), free(s->foot_y), free(s->foot_p);
    memset(s, 0, sizeof *s);
    s->curve_d = calloc((size_t)ncurve + 1, sizeof(double));
    s->curve_F = calloc((size_t)ncurve + 1, sizeof(double));
    s->foot_x = calloc((size_t)nfoot + 1, sizeof(double));
    s->foot_y = calloc((size_t)nfoot + 1, sizeof(double));
    s->foot_p = calloc((size_t)nfoot + 1, sizeof(double));
    return s->curve_d && s->curve_F && s->foot_x && s->foot_y && s->foot_p ? 0 : -1;
}

void rt_rig_tread_pitch(const rt_rig *rig, double pitch[2])
{
    const rt_mesh *m = &rig->md.mesh;
    pitch[0] = 2.0 * M_PI * rig->inflated_radius / (m->nc * rig->tyre->p.tread_sub_c);
    /* lateral pitch: crown cell width over the lateral sub-division */
    const rt_cross_section *cs = &rig->tyre->cs;
    const int jm = cs->nl / 2;
    pitch[1] = (cs->s[jm + 1] - cs->s[jm]) / rig->tyre->p.tread_sub_l;
}

/* the contact pressures (stored) and the footprint extents, each element standing for its own pitch */
static void footprint(const rt_rig *rig, rt_static_store *s, double *len, double *wid)
{
    const rt_model *md = &rig->md;
    const rt_mesh *m = &md->mesh;
    s->foot_n = 0;
    for (int k = 0; k < m->ntread; ++k) {
        const double pr = md->tread[k].fn / m->tread[k].area;
        if (pr <= 0.0) continue;
        const double *p = md->tread[k].p;
        s->foot_x[s->foot_n] = p[0] - md->rim.c[0], s->foot_y[s->foot_n] = p[1] - md->rim.c[1];
        s->foot_p[s->foot_n++] = pr;
    }
    double pitch[2];
    rt_rig_tread_pitch(rig, pitch);
    tread_footprint_extent(m->ntread, md->tread, m->tread, NULL, pitch[0], pitch[1], len, wid);
}

int rotyre_static_run(rotyre_tyre *t, rotyre_road *road, const rotyre_static_opts *o, rotyre_static_result *r)
{
    if (!t || !o || !r) return ROTYRE_E_ARG;
    rt_err *e = &t->obj.err;
    if (!t->loaded) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_static_run: no tyre loaded");
    if (!(o->axle_height > 0) && !(o->load > 0))
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_static_run: give a load > 0 N or an axle height > 0 m");
    memset(r, 0, sizeof *r);
    rotyre_road *own = NULL;
    if (!road) {
        own = rotyre_road_new();
        if (!own) return rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_static_run: out of memory");
        road = own;
    }
    rt_rig rig;
    int st = rt_rig_init(&rig, t, road, 0, e);
    if (st) {
        rotyre_road_free(own);
        return st;
    }
    rig.line.camber = o->camber;
    rt_model_initial_state(&rig.md, 0.0, rig.y);
    const int cmax = 200;
    if (store_arrays(&t->store, cmax, rig.md.mesh.ntread)) {
        rt_rig_free(&rig);
        rotyre_road_free(own);
        return rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_static_run: out of memory");
    }
    rt_static_store *s = &t->store;
    st = rt_rig_inflate(&rig, e);
    const int gas_law = o->gas_law || t->p.gas_law;
    if (!st && gas_law && !(rig.md.gas_pvn > 0)) rt_rig_gas_fix(&rig); /* the gas mass of the inflated, unloaded tyre */
    double F = 0.0;
    if (!st) {
        if (o->axle_height > 0) {
            /* approach in steps so that Newton sees small contact changes */
            const double h1 = o->axle_height, d1 = rig.inflated_radius - h1;
            const int nsteps = d1 > 0 ? (int)ceil(d1 / 1.5e-3) : 1;
            for (int k = 1; k <= nsteps && !st; ++k) {
                st = rt_rig_static_at(&rig, rig.inflated_radius - d1 * k / nsteps, &F, e);
                if (!st && s->curve_n < cmax) s->curve_d[s->curve_n] = d1 * k / nsteps, s->curve_F[s->curve_n++] = F;
            }
        } else {
            st = rt_rig_static_load(&rig, o->load, cmax, s->curve_d, s->curve_F, &s->curve_n, e);
        }
    }
    if (!st) {
        /* stiffness around the equilibrium with the pressure held, then with the gas law, then back */
        const double h0 = rig.axle_height, P0 = rig.md.pressure;
        double *ysave = malloc((size_t)rig.md.n * sizeof *ysave);
        if (!ysave) st = rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
        if (!st) memcpy(ysave, rig.y, (size_t)rig.md.n * sizeof *ysave);
        const double pvn = rig.md.gas_pvn;
        r->pressure = P0;
        r->gas_polytropic_index = t->p.gas_polytropic_index;
        r->cavity_volume = st ? 0.0 : rig_volume(&rig);
        for (int gas = 0; gas < 2 && !st; ++gas) {
            memcpy(rig.y, ysave, (size_t)rig.md.n * sizeof *ysave);
            rig.md.pressure = P0;
            if (gas) rt_rig_gas_fix(&rig);
            else rig.md.gas_pvn = 0.0;
            double k = 0.0;
            st = stiffness_at(&rig, h0, &k, e);
            *(gas ? &r->vertical_stiffness_gas : &r->vertical_stiffness_constant_pressure) = k;
        }
        rig.md.gas_pvn = pvn;
        if (!st) {
            memcpy(rig.y, ysave, (size_t)rig.md.n * sizeof *ysave);
            rig.md.pressure = P0;
            st = rt_rig_static_at(&rig, h0, &F, e);
        }
        free(ysave);
        if (!st) {
            r->vertical_stiffness = gas_law ? r->vertical_stiffness_gas : r->vertical_stiffness_constant_pressure;
            r->gas_law_error = gas_law ? rig.gas_error : 0.0;
            r->gas_law = gas_law;
            r->load = F;
            r->axle_height = rig.axle_height;
            r->inflated_radius = rig.inflated_radius;
            r->deflection = rig.inflated_radius - rig.axle_height;
            footprint(&rig, s, &r->footprint_length, &r->footprint_width);
        }
    }
    r->newton_iterations = rig.newton;
    r->curve_n = s->curve_n, r->curve_deflection = s->curve_d, r->curve_load = s->curve_F;
    r->foot_n = s->foot_n, r->foot_x = s->foot_x, r->foot_y = s->foot_y, r->foot_pressure = s->foot_p;
    rt_rig_free(&rig);
    rotyre_road_free(own);
    return st;
}

/* ------------------------------------------------------------------ public API: roll */

/* an angular impulse on the free rim: a jump of its spin by impulse / Iyy, then a restart */
static int apply_rim_impulse(rt_transient *tr, rt_model *md, double impulse, rt_err *e)
{
    double *y = malloc((size_t)md->n * sizeof *y);
    if (!y) return rt_err_set(e, ROTYRE_E_NOMEM, "rim impulse: out of memory");
    memcpy(y, rt_transient_state(tr), (size_t)md->n * sizeof *y);
    y[md->off_rim + 1] += impulse / md->p->rim_inertia;
    const double t = rt_transient_time(tr);
    int st = rt_transient_reset(tr, t, y, e);
    if (!st) st = rt_model_rhs(md, t, y, NULL) < 0 ? ROTYRE_E_SOLVER : ROTYRE_OK;
    free(y);
    return st;
}

int rotyre_roll_run(rotyre_tyre *t, rotyre_road *road, const rotyre_roll_opts *o, rotyre_sample_fn fn, void *user,
                    rotyre_run_stats *stats)
{
    if (!t || !o) return ROTYRE_E_ARG;
    rt_err *e = &t->obj.err;
    if (stats) memset(stats, 0, sizeof *stats);
    if (!t->loaded) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_roll_run: no tyre loaded");
    if (!(o->duration > 0) || !(o->rate > 0) || !isfinite(o->speed) || o->settle < 0)
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_roll_run: duration and rate must be > 0, settle >= 0, speed finite");
    if (!(o->axle_height > 0) && !(o->load > 0))
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_roll_run: give a preload > 0 N or an axle height > 0 m");
    if (!isfinite(o->rim_impulse) || (o->rim_impulse != 0 && !o->free_rim))
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_roll_run: a rim impulse needs a free rim (and a finite value)");
    rotyre_road *own = NULL;
    if (!road) {
        own = rotyre_road_new();
        if (!own) return rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_roll_run: out of memory");
        road = own;
    }
    const double wall0 = rt_wall_seconds();
    rt_rig rig;
    int st = rt_rig_init(&rig, t, road, 1, e);
    if (st) {
        rotyre_road_free(own);
        return st;
    }
    /* static preload with the carrier where the run starts, ground at rest there */
    const double tstart = -o->settle;
    rig.line.camber = o->camber, rig.line.toe = o->toe;
    rig.line.c0[0] = o->x0 + o->speed * tstart; /* position at t = tstart for the static solve */
    rt_model_initial_state(&rig.md, 0.0, rig.y);  /* the mould shape where the carrier now is */
    st = rt_rig_inflate(&rig, e);
    if (!st) {
        if (o->axle_height > 0) {
            const double d1 = rig.inflated_radius - o->axle_height;
            const int nsteps = d1 > 0 ? (int)ceil(d1 / 1.5e-3) : 1;
            for (int k = 1; k <= nsteps && !st; ++k) st = rt_rig_static_at(&rig, rig.inflated_radius - d1 * k / nsteps, NULL, e);
        } else {
            st = rt_rig_static_load(&rig, o->load, 0, NULL, NULL, NULL, e);
        }
    }
    rt_transient *tr = NULL;
    const double wall_preload = rt_wall_seconds() - wall0;
    if (!st) {
        const double defl = rig.inflated_radius - rig.axle_height;
        /* effective rolling radius of a radial tyre: about R0 - defl/3 */
        const double Re = rig.inflated_radius - defl / 3.0;
        const double spin = o->spin != 0 ? o->spin : o->speed / Re;
        /* the carrier line is parametrised from t = 0: shift c0 so that c(tstart) stays put */
        rig.line.c0[0] = o->x0;
        rig.line.vel[0] = o->speed;
        rig.line.spin = spin;
        rig.line.phi0 = -spin * tstart; /* phi(tstart) = 0: the static shape is at rim angle 0 */
        rt_model *md = &rig.md;
        if (o->free_rim) {
            md->spin = RT_SPIN_FREE;
            /* re-layout adds the rim states; copy the static state across */
            double *y2 = NULL;
            const int nold = md->n;
            if (!(st = rt_model_layout(md, e))) {
                y2 = calloc((size_t)md->n, sizeof *y2);
                if (!y2) st = rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
            }
            if (!st) {
                memcpy(y2, rig.y, (size_t)nold * sizeof *y2);
                y2[md->off_rim] = 0.0, y2[md->off_rim + 1] = spin;
                free(rig.y);
                rig.y = y2;
            }
        }
        if (!st) {
            const double vc[3] = {o->speed, 0, 0}, w0[3] = {0, 0, 0};
            rt_model_motion_velocities(md, rig.y, md->rim.c, vc, w0, spin);
            st = rt_transient_init(&tr, md, tstart, rig.y, e);
        }
    }
    const double dt = 1.0 / o->rate;
    const long nout = (long)floor(o->duration * o->rate + 1e-9);
    double *cpts = NULL;
    if (!st && o->contact_points && !(cpts = malloc((size_t)4 * (rig.md.mesh.ntread > 0 ? rig.md.mesh.ntread : 1) * sizeof *cpts)))
        st = rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_roll_run: out of memory for the contact points");
    long k = o->settle > 0 ? -1 : 0;
    for (; !st && k <= nout; ++k) {
        const double tout = k < 0 ? 0.0 : k * dt;
        if (tout > rt_transient_time(tr)) st = rt_transient_advance(tr, tout, e);
        else st = rt_model_rhs(&rig.md, tout, rt_transient_state(tr), NULL) < 0 ? ROTYRE_E_SOLVER : ROTYRE_OK;
        if (!st && k == 0 && o->rim_impulse != 0) st = apply_rim_impulse(tr, &rig.md, o->rim_impulse, e);
        if (st) break;
        if (k < 0) continue;
        const rt_model *md = &rig.md;
        rotyre_sample smp;
        memset(&smp, 0, sizeof smp);
        smp.t = tout;
        memcpy(smp.F, md->spindle.F, sizeof smp.F);
        memcpy(smp.M, md->spindle.M, sizeof smp.M);
        smp.spin = md->rim.phid;
        smp.rim_angle = md->rim.phi;
        memcpy(smp.centre, md->rim.c, sizeof smp.centre);
        rt_ground_state gs;
        rt_ground_state_at(rt_road_ground_const(road), tout, &gs);
        smp.ground_z = gs.pos[2];
        smp.contact_elements = md->contact.in_contact;
        if (o->contact_points && cpts) {
            /* the road surface under each tip in contact: the tip moved back along +z by its
               penetration (the road's normal is near z wherever a tyre can roll) */
            int n = 0;
            for (int q = 0; q < md->mesh.ntread; ++q) {
                const rt_tread_state *ts = &md->tread[q];
                if (!(ts->pen > 0.0)) continue;
                double *c = &cpts[4 * n++];
                c[0] = ts->p[0], c[1] = ts->p[1], c[2] = ts->p[2] + ts->pen, c[3] = ts->fn;
            }
            smp.n_contact_points = n, smp.contact_points = cpts;
        }
        if (fn && fn(user, &smp)) break;
    }
    if (stats && tr) {
        rt_solver_stats ss;
        rt_transient_stats(tr, &ss);
        rt_solver_stats_to_run(&ss, stats);
        stats->simulated_s = rt_transient_time(tr) - tstart;
        stats->states = rig.md.n;
    }
    if (stats) stats->wall_s = rt_wall_seconds() - wall0, stats->preload_wall_s = wall_preload;
    free(cpts);
    rt_transient_free(tr);
    rt_rig_free(&rig);
    rotyre_road_free(own);
    return st;
}
