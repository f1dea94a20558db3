/*
 * The public linear stepper (include/rotyre/rotyre.h, docs/theory.md §18.8): the host's
 * kinematics as the linear model's inputs (deviations from its operating point carried
 * along the start), the road under the patch points, and the outputs back as a wheel output.
 * The stepping itself is lin_stepper.c.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host_state.h"
#include "lin_stepper.h"
#include "linear_handle.h"
#include "road.h"
#include "rot3.h"
#include "sparse_lu.h"

#define DEFAULT_STEP 1e-4

/* the host kinematics the model's deviations are taken against, and what comes with a time */
typedef struct lin_track {
    double psi_raw, psi;   /* driven: the host's rim angle as given and unwrapped */
    double dspin, dphi;    /* free: spin deviation and its integral (the rim angle beyond Omega0 t) */
    double rates[6];       /* the host's rim rates as input rates (differencing calls change them) */
} lin_track;

struct rotyre_linear_stepper {
    rt_object obj;
    rotyre_linear *m;
    const rt_road *road;
    rt_lin_stepper ls;
    int started;
    int nu, ny, driven, nspin;      /* ny: the model's outputs; nspin: the free rim's spin states (one per grid
                                      * phase, §18.3; 0: driven) */
    int in_rim[6], in_ground[6], np, *in_patch;
    double t0, V, omega0, axle_height, patch_x, patch_y, patch_dx, patch_dy;
    int patch_nx, patch_ny;
    double c0[3], Rref[9];           /* reference carrier at t0 in the start's road frame */
    rt_ground_state g0, gnext;       /* ground at the start; given for the next advance */
    int ground_given;                /* a ground state came before the start */
    lin_track acc, pend;
    double psi0;                     /* driven: the rim angle at the start (unwrapped origin) */
    double *u, *dv, *y;              /* nu, nu, ny + 1 (a free rim's spin deviation last) */
    rt_road_hint *hint;              /* per patch point */
};

rotyre_linear_stepper *rotyre_linear_stepper_new(void)
{
    rotyre_linear_stepper *s = calloc(1, sizeof *s);
    if (s) rt_object_init(&s->obj);
    return s;
}

static void reset(rotyre_linear_stepper *s)
{
    rt_lin_stepper_free(&s->ls);
    free(s->in_patch), free(s->u), free(s->dv), free(s->y), free(s->hint);
    s->in_patch = NULL, s->u = s->dv = s->y = NULL, s->hint = NULL;
    s->started = 0;
}

void rotyre_linear_stepper_free(rotyre_linear_stepper *s)
{
    if (!s) return;
    reset(s);
    rt_object_fini(&s->obj);
    free(s);
}


/* the ground at the start: given, else the road's own at t0, else the world */
static void ground_at_start(const rotyre_linear_stepper *s, double t0, rt_ground_state *g)
{
    if (s->ground_given) {
        *g = s->gnext;
        return;
    }
    if (s->road) {
        rt_ground_state_at(rt_road_ground_const(s->road), t0, g);
        return;
    }
    memset(g, 0, sizeof *g);
    g->R[0] = g->R[4] = g->R[8] = 1.0;
}

/* a: R^T b (3-vectors) */
static void tmulv(const double R[9], const double b[3], double a[3])
{
    for (int i = 0; i < 3; ++i) a[i] = R[3 * i] * b[0] + R[3 * i + 1] * b[1] + R[3 * i + 2] * b[2];
}

static void mulv(const double R[9], const double b[3], double a[3])
{
    for (int i = 0; i < 3; ++i) a[i] = R[i] * b[0] + R[i + 3] * b[1] + R[i + 6] * b[2];
}

/* the carrier of k in the start's road frame */
static void to_road0(const rotyre_linear_stepper *s, const rotyre_wheel_state *k, double c[3], double R[9])
{
    double d[3] = {k->c[0] - s->g0.pos[0], k->c[1] - s->g0.pos[1], k->c[2] - s->g0.pos[2]};
    tmulv(s->g0.R, d, c);
    rt_rot_tmul(s->g0.R, k->R, R);
}

/* reference carrier position at t (start's road frame) */
static void reference_at(const rotyre_linear_stepper *s, double t, double c[3])
{
    for (int i = 0; i < 3; ++i) c[i] = s->c0[i] + s->V * (t - s->t0) * s->Rref[i];
}

/* unwrapped host rim angle at t from the accepted one (a host may wrap it to one turn) */
static double unwrap(const lin_track *a, double raw)
{
    return a->psi + remainder(raw - a->psi_raw, 2 * M_PI);
}

/* The host's rim velocities as the rates of the rim inputs: the wheel centre's velocity beyond
 * V along the heading and the carrier's angular velocity, in the reference axes; a driven rim's
 * angle input also the spin beyond Omega0. */
static void rim_rates(const rotyre_linear_stepper *s, const rotyre_wheel_state *k, double r[6])
{
    double v[3], w[3], dv[3];
    tmulv(s->g0.R, k->v, v);
    tmulv(s->g0.R, k->w, w);
    for (int i = 0; i < 3; ++i) v[i] -= s->V * s->Rref[i];
    tmulv(s->Rref, v, dv);
    tmulv(s->Rref, w, v);
    r[0] = dv[0], r[1] = dv[1], r[2] = dv[2], r[3] = v[0], r[5] = v[2];
    r[4] = v[1] + (s->driven ? k->spin - s->omega0 : 0.0);
}

/*
 * The model's inputs u for the host at t with the rim at k (ground gs): rim deviations in the
 * reference axes, the ground's from its start, the road under the patch points on the
 * reference path. pitch: the carrier's pitch from the reference (a driven model has no input
 * for it: its rim angle takes it, and the outputs are turned by it).
 */
static int inputs_at(rotyre_linear_stepper *s, double t, const rotyre_wheel_state *k, const rt_ground_state *gs,
                     const lin_track *tr, double *u, double *pitch)
{
    rt_err *e = &s->obj.err;
    memset(u, 0, (size_t)s->nu * sizeof *u);
    double c[3], R[9], cr[3], d[3], dl[3], Rrel[9], r[3];
    to_road0(s, k, c, R);
    reference_at(s, t, cr);
    for (int i = 0; i < 3; ++i) d[i] = c[i] - cr[i];
    tmulv(s->Rref, d, dl);
    rt_rot_tmul(s->Rref, R, Rrel);
    rt_rot_log(Rrel, r);
    for (int i = 0; i < 3; ++i) u[s->in_rim[i]] = dl[i];
    u[s->in_rim[3]] = r[0], u[s->in_rim[5]] = r[2];
    *pitch = r[1];
    if (s->driven)
        u[s->in_rim[4]] = r[1] + (tr->psi - s->psi0 - s->omega0 * (t - s->t0));
    else
        u[s->in_rim[4]] = r[1];
    /* the ground's displacement and rotation from its start, in the reference axes */
    double dg[3] = {gs->pos[0] - s->g0.pos[0], gs->pos[1] - s->g0.pos[1], gs->pos[2] - s->g0.pos[2]}, q[3], Rg[9];
    tmulv(s->g0.R, dg, q);
    tmulv(s->Rref, q, dl);
    for (int i = 0; i < 3; ++i) u[s->in_ground[i]] = dl[i];
    for (int i = 0; i < 3; ++i) /* Rg = R_g R_g0^T, about world axes */
        for (int j = 0; j < 3; ++j)
            Rg[3 * j + i] = gs->R[i] * s->g0.R[j] + gs->R[i + 3] * s->g0.R[j + 3] + gs->R[i + 6] * s->g0.R[j + 6];
    rt_rot_log(Rg, r);
    tmulv(s->g0.R, r, q);
    tmulv(s->Rref, q, dl);
    for (int i = 0; i < 3; ++i) u[s->in_ground[3 + i]] = dl[i];
    if (!s->road || !s->np) return ROTYRE_OK;
    /* the road under the patch points, carried along the reference path */
    const double *hx = s->Rref, *hy = s->Rref + 3;
    for (int j = 0; j < s->patch_ny; ++j)
        for (int i = 0; i < s->patch_nx; ++i) {
            const double a = s->patch_x + (i - 0.5 * (s->patch_nx - 1)) * s->patch_dx;
            const double b = s->patch_y + (j - 0.5 * (s->patch_ny - 1)) * s->patch_dy;
            const double x = cr[0] + a * hx[0] + b * hy[0], y = cr[1] + a * hx[1] + b * hy[1];
            const int p = i + s->patch_nx * j;
            rt_road_sample smp;
            const int st = rt_road_sample_at(s->road, t, x, y, &s->hint[p], &smp);
            if (st < 0 || !isfinite(smp.z))
                return rt_err_set(e, st < 0 ? st : ROTYRE_E_INPUT,
                                  "t = %.9g s: no road height under patch point (%d, %d) at (%.4g, %.4g) m: off the road",
                                  t, i, j, x, y);
            u[s->in_patch[p]] = smp.z;
        }
    return ROTYRE_OK;
}

/* the wheel output from the model's outputs y (deviations) at t for the host's k */
static void wheel_output(const rotyre_linear_stepper *s, double t, const rotyre_wheel_state *k, const double *y,
                         double pitch, const lin_track *tr, const double *u, rotyre_wheel_output *out)
{
    memset(out, 0, sizeof *out);
    out->t = t;
    double F[3], M[3];
    for (int i = 0; i < 3; ++i) F[i] = s->m->y0[i] + y[i], M[i] = s->m->y0[3 + i] + y[3 + i];
    if (s->driven && pitch != 0.0) {
        /* the model's axes are the carrier's without its pitch: turn into the carrier's */
        const double c = cos(pitch), sn = sin(pitch);
        const double fx = c * F[0] - sn * F[2], fz = sn * F[0] + c * F[2];
        const double mx = c * M[0] - sn * M[2], mz = sn * M[0] + c * M[2];
        F[0] = fx, F[2] = fz, M[0] = mx, M[2] = mz;
    }
    memcpy(out->F, F, sizeof F), memcpy(out->M, M, sizeof M);
    mulv(k->R, F, out->Fw), mulv(k->R, M, out->Mw);
    if (s->driven) {
        out->spin = k->spin, out->rim_angle = k->rim_angle;
    } else {
        out->spin = s->omega0 + tr->dspin;
        out->rim_angle = remainder(s->psi0 + s->omega0 * (t - s->t0) + tr->dphi, 2 * M_PI);
    }
    /* a linear model has no contact detail: the load and the point below the wheel centre */
    const double z_road = s->np ? u[s->in_patch[(s->patch_nx / 2) + s->patch_nx * (s->patch_ny / 2)]] : 0.0;
    out->normal_force = out->F[2];
    out->loaded_radius = s->axle_height + u[s->in_rim[2]] - z_road;
    const double *zw = s->g0.R + 6; /* road normal in world */
    for (int i = 0; i < 3; ++i) out->contact_point[i] = k->c[i] - out->loaded_radius * zw[i], out->road_normal[i] = zw[i];
    out->contact_elements = 0;
}

/* the spin deviation of a free rim: the extra output row of the stepper's model */
static double spin_of(const rotyre_linear_stepper *s, const double *y)
{
    return s->nspin ? y[s->ny] : 0.0;
}

/* the free rim's spin: "rim_spin", or "p<k>:rim_spin" in a grid-phase bank */
static int is_spin_state(const char *name)
{
    if (!name) return 0;
    const char *c = strchr(name, ':');
    return !strcmp(c ? c + 1 : name, "rim_spin");
}

/*
 * The model the stepper runs: m's, with a free rim's spin state as one more output row
 * (y_ny = x_spin: C row e_spin, no direct part; a grid-phase bank: the mean of its phases'
 * spins), so that both integrators give it as they give the loads. C, D, Dp are new (freed with rt_csc_free); A, B, Bp are m's.
 */
static int stepper_system(const rotyre_linear_stepper *s, rt_lti *out)
{
    rt_err *e = (rt_err *)&s->obj.err;
    const rt_lti *sys = &s->m->sys;
    *out = *sys;
    memset(&out->C, 0, sizeof out->C), memset(&out->D, 0, sizeof out->D), memset(&out->Dp, 0, sizeof out->Dp);
    const int extra = s->nspin > 0;
    char *const *names = s->m->state_names;
    const int ny = sys->ny + extra;
    out->ny = ny;
    const rt_csc *src[3] = {&sys->C, &sys->D, &sys->Dp};
    rt_csc *dst[3] = {&out->C, &out->D, &out->Dp};
    for (int q = 0; q < 3; ++q) {
        const rt_csc *a = src[q];
        const int64_t nnz = a->p[a->ncols] + (q == 0 ? s->nspin : 0);
        int st = rt_csc_alloc(dst[q], ny, a->ncols, nnz, e);
        if (st) {
            for (int r = 0; r < q; ++r) rt_csc_free(dst[r]);
            return st;
        }
        int64_t w = 0;
        for (int j = 0; j < a->ncols; ++j) {
            dst[q]->p[j] = w;
            for (int64_t t = a->p[j]; t < a->p[j + 1]; ++t) dst[q]->i[w] = a->i[t], dst[q]->x[w++] = a->x[t];
            if (q == 0 && extra && is_spin_state(names[j])) dst[q]->i[w] = ny - 1, dst[q]->x[w++] = 1.0 / s->nspin;
        }
        dst[q]->p[a->ncols] = w;
    }
    return ROTYRE_OK;
}

/* A x0 = -B u0: the linear tyre at rest at the start's inputs; 1 when A is singular (x0 = 0) */
static int equilibrium(rotyre_linear_stepper *s, const double *u0, double *x0)
{
    const rt_lti *sys = &s->m->sys;
    rt_err *e = &s->obj.err;
    const int nx = sys->nx;
    memset(x0, 0, (size_t)nx * sizeof *x0);
    int any = 0;
    for (int j = 0; j < s->nu; ++j) any |= u0[j] != 0.0;
    if (!any || !nx) return 0;
    double *b = calloc((size_t)nx, sizeof *b);
    if (!b) return rt_err_set(e, ROTYRE_E_NOMEM, "linear stepper: out of memory");
    rt_csc_gemv(&sys->B, -1.0, u0, b);
    rt_lu lu;
    rt_lu_init(&lu);
    rt_err tmp;
    rt_err_clear(&tmp);
    int st = rt_lu_factor(&lu, nx, sys->A.p, sys->A.i, sys->A.x, &tmp);
    if (!st) st = rt_lu_solve(&lu, sys->A.x, b, x0, 0, &tmp);
    const int singular = st && lu.singular;
    rt_lu_free(&lu);
    free(b);
    if (singular) {
        memset(x0, 0, (size_t)nx * sizeof *x0);
        rt_buf_printf(&s->obj.warnings, "start: A is singular, the linear tyre starts from its steady state (x = 0); ");
        return 1;
    }
    if (st) return rt_err_set(e, st, "linear stepper: the start's equilibrium: %s", tmp.msg);
    for (int i = 0; i < nx; ++i)
        if (!isfinite(x0[i])) return rt_err_set(e, ROTYRE_E_SOLVER, "linear stepper: the start's equilibrium is not finite");
    return 0;
}

/* the model's input indices by name */
static int find_inputs(rotyre_linear_stepper *s)
{
    rt_err *e = &s->obj.err;
    rotyre_linear *m = s->m;
    static const char *const rim_free[6] = {"rim_x", "rim_y", "rim_z", "rim_rx", "carrier_pitch", "rim_rz"};
    static const char *const rim_drv[6] = {"rim_x", "rim_y", "rim_z", "rim_rx", "rim_rotation", "rim_rz"};
    static const char *const gr[6] = {"ground_x", "ground_y", "ground_z", "ground_rx", "ground_ry", "ground_rz"};
    for (int k = 0; k < 6; ++k) {
        const char *rn = s->driven ? rim_drv[k] : rim_free[k];
        if ((s->in_rim[k] = rotyre_linear_input_index(m, rn)) < 0 || (s->in_ground[k] = rotyre_linear_input_index(m, gr[k])) < 0)
            return rt_err_set(e, ROTYRE_E_INPUT, "linear stepper: the model has no input %s",
                              s->in_rim[k] < 0 ? rn : gr[k]);
    }
    s->np = s->patch_nx * s->patch_ny;
    if (s->road && s->np < 1)
        return rt_err_set(e, ROTYRE_E_INPUT,
                          "linear stepper: a road needs a model with a road patch (rotyre linearise --patch NXxNY)");
    if (s->road && !(s->V > 0))
        return rt_err_set(e, ROTYRE_E_INPUT, "linear stepper: the model is standing (0 m/s): it cannot roll over a road");
    if (!s->road) s->np = 0;
    if (s->np) {
        if (!(s->in_patch = malloc((size_t)s->np * sizeof *s->in_patch)) || !(s->hint = calloc((size_t)s->np, sizeof *s->hint)))
            return rt_err_set(e, ROTYRE_E_NOMEM, "linear stepper: out of memory");
        for (int j = 0; j < s->patch_ny; ++j)
            for (int i = 0; i < s->patch_nx; ++i)
                if ((s->in_patch[i + s->patch_nx * j] = rotyre_linear_patch_input(m, i, j)) < 0)
                    return rt_err_set(e, ROTYRE_E_INPUT, "linear stepper: patch input patch_%d_%d missing", i, j);
    }
    s->nspin = 0;
    if (!s->driven) {
        for (int i = 0; i < m->sys.nx && m->state_names; ++i) s->nspin += is_spin_state(m->state_names[i]);
        if (!s->nspin) return rt_err_set(e, ROTYRE_E_INPUT, "linear stepper: a free-rim model without the rim_spin state");
    }
    return ROTYRE_OK;
}

int rotyre_linear_stepper_start(rotyre_linear_stepper *s, rotyre_linear *m, const rotyre_road *road, double t0,
                                const rotyre_wheel_state *k0, const rotyre_linsim_opts *opts, rotyre_wheel_output *out)
{
    if (!s) return ROTYRE_E_ARG;
    rt_err *e = &s->obj.err;
    rt_buf_clear(&s->obj.warnings);
    reset(s);
    if (!m || !m->have) return rt_err_set(e, ROTYRE_E_ARG, "rotyre_linear_stepper_start: no linear model");
    int st = rt_wheel_state_check(e, k0, t0);
    if (st) return rt_err_prefix(e, st, "rotyre_linear_stepper_start");
    rotyre_linsim_opts o = {ROTYRE_TF_EXACT, DEFAULT_STEP, 0, 0};
    if (opts) o = *opts;
    if (!(o.dt > 0)) o.dt = DEFAULT_STEP;
    if (!isfinite(o.dt) || o.dt > 0.01 || (o.method != ROTYRE_TF_EXACT && o.method != ROTYRE_TF_MODAL))
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_linear_stepper_start: internal step %g s (0 < step <= 0.01), method %d",
                          o.dt, o.method);
    s->m = m, s->road = road;
    const rotyre_linear_info *in = &m->info;
    s->nu = m->sys.nu, s->ny = m->sys.ny, s->driven = in->rim_driven;
    s->V = in->speed, s->omega0 = in->omega0, s->axle_height = in->axle_height;
    s->patch_nx = in->patch_nx, s->patch_ny = in->patch_ny, s->patch_dx = in->patch_dx, s->patch_dy = in->patch_dy;
    s->patch_x = in->patch_x, s->patch_y = in->patch_y;
    if (s->ny < 6) return rt_err_set(e, ROTYRE_E_INPUT, "rotyre_linear_stepper_start: the model has %d outputs (6 needed)", s->ny);
    st = find_inputs(s);
    if (!st && (!(s->u = calloc((size_t)s->nu, sizeof *s->u)) || !(s->dv = calloc((size_t)s->nu, sizeof *s->dv)) ||
                !(s->y = calloc((size_t)s->ny + 1, sizeof *s->y))))
        st = rt_err_set(e, ROTYRE_E_NOMEM, "linear stepper: out of memory");
    if (st) {
        reset(s);
        return rt_err_prefix(e, st, "rotyre_linear_stepper_start");
    }
    /* the reference: the host's start in the road frame, heading level, the model's axle height */
    ground_at_start(s, t0, &s->g0);
    s->gnext = s->g0;
    double c[3], R[9];
    to_road0(s, k0, c, R);
    double hx[3] = {R[0], R[1], 0.0};
    const double nh = hypot(hx[0], hx[1]);
    if (!(nh > 1e-6)) {
        reset(s);
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_linear_stepper_start: the carrier's x axis points along the road normal");
    }
    hx[0] /= nh, hx[1] /= nh;
    const double Rref[9] = {hx[0], hx[1], 0, -hx[1], hx[0], 0, 0, 0, 1};
    memcpy(s->Rref, Rref, sizeof Rref);
    s->c0[0] = c[0], s->c0[1] = c[1], s->c0[2] = s->axle_height;
    s->t0 = t0;
    s->psi0 = k0->rim_angle;
    memset(&s->acc, 0, sizeof s->acc);
    s->acc.psi_raw = s->acc.psi = k0->rim_angle;
    rim_rates(s, k0, s->acc.rates);
    double pitch;
    st = inputs_at(s, t0, k0, &s->g0, &s->acc, s->u, &pitch);
    double *x0 = st ? NULL : calloc((size_t)(m->sys.nx ? m->sys.nx : 1), sizeof *x0);
    if (!st && !x0) st = rt_err_set(e, ROTYRE_E_NOMEM, "linear stepper: out of memory");
    int warn = 0;
    if (!st && o.method == ROTYRE_TF_EXACT) { /* modal: each mode at rest by itself */
        st = equilibrium(s, s->u, x0);
        if (st > 0) warn = 1, st = 0;
    }
    rt_linsim *sim = NULL;
    rt_lti sys;
    const int have_sys = !st && !stepper_system(s, &sys);
    if (!st && !have_sys) st = ROTYRE_E_NOMEM;
    if (!st)
        st = o.method == ROTYRE_TF_MODAL ? rt_linear_modal_linsim(&sys, &o, &sim, NULL, e)
                                         : rt_linsim_create(&sim, &sys, o.dt, NULL, e);
    if (have_sys) rt_csc_free(&sys.C), rt_csc_free(&sys.D), rt_csc_free(&sys.Dp);
    if (!st) st = rt_lin_stepper_start(&s->ls, sim, t0, s->u, x0, e);
    free(x0);
    if (st) {
        reset(s);
        return rt_err_prefix(e, st, "rotyre_linear_stepper_start");
    }
    s->started = 1;
    rt_lin_stepper_evaluate(&s->ls, s->u, NULL, s->y);
    s->acc.dspin = spin_of(s, s->y);
    s->pend = s->acc;
    /* far from the operating point: the linear model is not the tyre there */
    double vr[3];
    tmulv(s->g0.R, k0->v, vr);
    const double vf = vr[0] * hx[0] + vr[1] * hx[1];
    if (fabs(vf - s->V) > 0.02 * s->V + 0.05)
        rt_buf_printf(&s->obj.warnings, "start: the host's forward speed %.4g m/s, the model's %.4g m/s; ", vf, s->V), warn = 1;
    if (fabs(c[2] - s->axle_height) > 0.005)
        rt_buf_printf(&s->obj.warnings, "start: wheel centre %.4g m above the road, the model's axle height %.4g m; ",
                      c[2], s->axle_height), warn = 1;
    if (out) {
        rt_lin_stepper_evaluate(&s->ls, s->u, NULL, s->y);
        wheel_output(s, t0, k0, s->y, pitch, &s->acc, s->u, out);
    }
    return warn ? ROTYRE_WARNING : ROTYRE_OK;
}

static int started(rotyre_linear_stepper *s, const char *where)
{
    if (!s) return ROTYRE_E_ARG;
    if (!s->started) return rt_err_set(&s->obj.err, ROTYRE_E_STATE, "%s: not started", where);
    return ROTYRE_OK;
}

int rotyre_linear_stepper_advance(rotyre_linear_stepper *s, double t, const rotyre_wheel_state *k,
                                  rotyre_wheel_output *out)
{
    int st = started(s, "rotyre_linear_stepper_advance");
    if (st) return st;
    rt_err *e = &s->obj.err;
    if ((st = rt_wheel_state_check(e, k, t))) return rt_err_prefix(e, st, "rotyre_linear_stepper_advance");
    const double ta = rt_lin_stepper_time(&s->ls);
    if (t < ta)
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_linear_stepper_advance: t = %.9g s is before the accepted time %.9g s",
                          t, ta);
    lin_track tr = s->acc;
    if (s->driven) tr.psi_raw = k->rim_angle, tr.psi = unwrap(&s->acc, k->rim_angle);
    rim_rates(s, k, tr.rates);
    double pitch;
    st = inputs_at(s, t, k, &s->gnext, &tr, s->u, &pitch);
    if (!st) st = rt_lin_stepper_advance(&s->ls, t, s->u, s->y, e);
    if (st) return rt_err_prefix(e, st, "rotyre_linear_stepper_advance");
    if (!s->driven) { /* the rim angle beyond Omega0 t: the spin deviation integrated (trapezoid) */
        tr.dspin = spin_of(s, s->y);
        tr.dphi = s->acc.dphi + 0.5 * (s->acc.dspin + tr.dspin) * (t - ta);
    }
    s->pend = tr;
    if (out) wheel_output(s, t, k, s->y, pitch, &tr, s->u, out);
    return ROTYRE_OK;
}

int rotyre_linear_stepper_evaluate(rotyre_linear_stepper *s, const rotyre_wheel_state *k, rotyre_wheel_output *out)
{
    int st = started(s, "rotyre_linear_stepper_evaluate");
    if (st) return st;
    rt_err *e = &s->obj.err;
    const double t = rt_lin_stepper_current_time(&s->ls);
    if ((st = rt_wheel_state_check(e, k, t))) return rt_err_prefix(e, st, "rotyre_linear_stepper_evaluate");
    if (!out) return ROTYRE_E_ARG;
    const lin_track *cur = s->ls.pending ? &s->pend : &s->acc;
    lin_track tr = *cur;
    if (s->driven) tr.psi_raw = k->rim_angle, tr.psi = unwrap(cur, k->rim_angle);
    double pitch;
    /* the ground of the current time: the one given for the pending step, else the accepted */
    st = inputs_at(s, t, k, &s->gnext, &tr, s->u, &pitch);
    if (st) return rt_err_prefix(e, st, "rotyre_linear_stepper_evaluate");
    /* the state held, the rim where k has it and moving as k says */
    double rates[6];
    rim_rates(s, k, rates);
    memset(s->dv, 0, (size_t)s->nu * sizeof *s->dv);
    for (int q = 0; q < 6; ++q) s->dv[s->in_rim[q]] = rates[q] - cur->rates[q];
    rt_lin_stepper_evaluate(&s->ls, s->u, s->dv, s->y);
    wheel_output(s, t, k, s->y, pitch, &tr, s->u, out);
    return ROTYRE_OK;
}

int rotyre_linear_stepper_accept(rotyre_linear_stepper *s)
{
    int st = started(s, "rotyre_linear_stepper_accept");
    if (st) return st;
    if (s->ls.pending) {
        rt_lin_stepper_accept(&s->ls);
        s->acc = s->pend;
    }
    return ROTYRE_OK;
}

double rotyre_linear_stepper_time(const rotyre_linear_stepper *s)
{
    return s && s->started ? rt_lin_stepper_time(&s->ls) : NAN;
}

int rotyre_linear_stepper_set_ground(rotyre_linear_stepper *s, const rotyre_ground_state *g)
{
    if (!s || !g) return ROTYRE_E_ARG;
    const int st = rt_ground_state_take(&s->obj.err, "rotyre_linear_stepper_set_ground", g, &s->gnext);
    if (st) return st;
    if (!s->started) s->ground_given = 1;
    return ROTYRE_OK;
}
