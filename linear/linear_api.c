/*
 * The public handle of the linear model (rotyre_linear, include/rotyre/rotyre.h): built by
 * linearising the tyre at its steady free rolling (linear/linearise.c), or read back from a
 * model.mat (linear/mat_file.h); transfer functions exact or modal (linear/transfer.h).
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eig_band.h"
#include "linear_handle.h"
#include "linearise.h"
#include "linsim.h"
#include "lti_bank.h"
#include "mat_file.h"
#include "rotyre/rotyre.h"
#include "steady_rolling.h"
#include "transfer.h"
#include "tyre_internal.h"
#include "wall_clock.h"

static void free_names(char **s, int n)
{
    if (!s) return;
    for (int k = 0; k < n; ++k) free(s[k]);
    free(s);
}

static void clear(rotyre_linear *m)
{
    free_names(m->state_names, m->sys.nx), free_names(m->input_names, m->sys.nu);
    free_names(m->output_names, m->sys.ny);
    rt_lti_free(&m->sys);
    free(m->x0), free(m->tyre_file);
    m->state_names = m->input_names = m->output_names = NULL;
    m->x0 = NULL, m->tyre_file = NULL;
    m->have = 0, m->nop = 0;
    memset(&m->info, 0, sizeof m->info);
}

rotyre_linear *rotyre_linear_new(void)
{
    rotyre_linear *m = calloc(1, sizeof *m);
    if (m) rt_object_init(&m->obj);
    return m;
}

void rotyre_linear_free(rotyre_linear *m)
{
    if (!m) return;
    clear(m);
    rt_object_fini(&m->obj);
    free(m);
}

static void op_add(rotyre_linear *m, const char *name, double v)
{
    if (m->nop >= RT_LINEAR_NOP) return;
    strncpy(m->op_names[m->nop], name, sizeof m->op_names[0] - 1);
    m->op_values[m->nop++] = v;
}

/* the linearised model into the handle (takes L's arrays) */
static void adopt(rotyre_linear *m, rt_linear *L)
{
    m->sys = L->sys;
    m->state_names = L->state_names, m->input_names = L->input_names, m->output_names = L->output_names;
    m->x0 = L->x0;
    memcpy(m->y0, L->y0, sizeof m->y0);
    L->state_names = L->input_names = L->output_names = NULL;
    L->x0 = NULL;
    memset(&L->sys, 0, sizeof L->sys);
    m->have = 1;
}

/*
 * The K phase models as one (theory §18.3): their parallel bank, the states named
 * "p<k>:<name>", x0 stacked and y0 the mean. L[0] keeps the input and output names.
 */
static int adopt_bank(rotyre_linear *m, rt_linear *L, int K, rt_err *e)
{
    const rt_lti **s = malloc((size_t)K * sizeof *s);
    if (!s) return rt_err_set(e, ROTYRE_E_NOMEM, "grid-phase bank: out of memory");
    for (int k = 0; k < K; ++k) s[k] = &L[k].sys;
    rt_lti bank;
    int st = rt_lti_bank_mean(s, K, &bank, e);
    free(s);
    if (st) return st;
    char **names = calloc((size_t)bank.nx, sizeof *names);
    double *x0 = malloc((size_t)bank.nx * sizeof *x0);
    st = names && x0 ? ROTYRE_OK : rt_err_set(e, ROTYRE_E_NOMEM, "grid-phase bank: out of memory");
    for (int k = 0, r = 0; !st && k < K; ++k)
        for (int i = 0; !st && i < L[k].sys.nx; ++i, ++r) {
            const char *nm = L[k].state_names[i];
            const size_t len = strlen(nm) + 16;
            if (!(names[r] = malloc(len))) st = rt_err_set(e, ROTYRE_E_NOMEM, "grid-phase bank: out of memory");
            else snprintf(names[r], len, "p%d:%s", k, nm);
            x0[r] = L[k].x0[i];
        }
    if (st) {
        free_names(names, bank.nx), free(x0);
        rt_lti_free(&bank);
        return st;
    }
    m->sys = bank;
    m->state_names = names, m->x0 = x0;
    m->input_names = L[0].input_names, m->output_names = L[0].output_names;
    L[0].input_names = L[0].output_names = NULL;
    for (int q = 0; q < 6; ++q) {
        m->y0[q] = 0.0;
        for (int k = 0; k < K; ++k) m->y0[q] += L[k].y0[q] / K;
    }
    m->have = 1;
    return ROTYRE_OK;
}

/* the steady state at phase: from prev (the previous phase, solved) when given, the direct
 * path from the static preload when not or when that fails */
static int steady_at_phase(rotyre_tyre *t, const rotyre_linearise_opts *o, double phase, const rt_rolling *prev,
                           rt_rolling *R, rt_err *e)
{
    int st = rt_rolling_init_at_phase(R, t, phase, e);
    if (st) return st;
    if (prev) {
        st = rt_rolling_solve_turned(R, t, prev, 3, e);
        if (!st) return ROTYRE_OK;
        rt_rolling_free(R);
        if (st != ROTYRE_E_SOLVER) return rt_err_prefix(e, st, "steady state at grid phase %g", phase);
        if ((st = rt_rolling_init_at_phase(R, t, phase, e))) return st;
    }
    rt_rolling_opts ro = {o->speed, o->load, 0, 0};
    st = rt_rolling_solve(R, &ro, e);
    if (st) {
        rt_rolling_free(R);
        return rt_err_prefix(e, st, "steady state at grid phase %g", phase);
    }
    return ROTYRE_OK;
}

/* the finite-difference check: all steps halved (§17.1), the change of each matrix into in */
static int step_check(rt_rolling *R, const rt_lin_opts *lo, const rt_linear *L, rotyre_linear_info *in, rt_err *e)
{
    rt_lin_opts l2 = *lo;
    l2.step_scale = 0.5;
    rt_linear L2;
    const int st = rt_linearise(&R->E, R->y, &l2, &L2, e);
    if (st) return st;
    const rt_csc *a[6] = {&L->sys.A, &L->sys.B, &L->sys.Bp, &L->sys.C, &L->sys.D, &L->sys.Dp};
    const rt_csc *b[6] = {&L2.sys.A, &L2.sys.B, &L2.sys.Bp, &L2.sys.C, &L2.sys.D, &L2.sys.Dp};
    for (int k = 0; k < 6; ++k) in->step_change[k] = rt_csc_relative_difference(a[k], b[k]);
    in->step_checked = 1;
    rt_linear_free(&L2);
    return ROTYRE_OK;
}

int rotyre_linearise(rotyre_linear *m, rotyre_tyre *t, const rotyre_linearise_opts *o)
{
    if (!m || !t || !o) return ROTYRE_E_ARG;
    rt_err *e = &m->obj.err;
    clear(m);
    if (!t->loaded) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_linearise: no tyre loaded");
    if (!(o->load > 0) || !(o->speed >= 0) || !isfinite(o->load) || !isfinite(o->speed))
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_linearise: load %g N (> 0) and speed %g m/s (>= 0)", o->load, o->speed);
    if (o->grid_phases < 0 || o->grid_phases > ROTYRE_MAX_GRID_PHASES)
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_linearise: %d grid phases (0: the property file's, 1 to %d)",
                          o->grid_phases, ROTYRE_MAX_GRID_PHASES);
    /* standing, the transient sits at one grid phase: the model does too (§18.3) */
    const int K = o->speed > 0 ? (o->grid_phases > 0 ? o->grid_phases : t->p.grid_phases) : 1;
    rt_linear *L = calloc((size_t)K, sizeof *L);
    if (!L) return rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_linearise: out of memory");
    /* the patch: from the property file's [LINEARISATION] when patch_nx < 0 */
    const int from_file = o->patch_nx < 0;
    /* designated: a positional list had put the friction flag into input_step (a 1 m input
     * step with --inner-friction states) and FD_REL_STEP into the flag */
    rt_lin_opts lo = {.rim = o->rim_driven ? RT_LIN_RIM_DRIVEN : RT_LIN_RIM_FREE,
                      .patch_nx = from_file ? t->p.patch_nx : o->patch_nx,
                      .patch_ny = from_file ? t->p.patch_ny : o->patch_ny,
                      .patch_length = o->patch_length > 0 ? o->patch_length : from_file ? t->p.patch_length : 0,
                      .patch_width = o->patch_width > 0 ? o->patch_width : from_file ? t->p.patch_width : 0,
                      .input_step = t->p.fd_rel_step,
                      .inner_friction = o->inner_friction ? 1 : 0};
    rotyre_linear_info *in = &m->info;
    double axle = 0, omega0 = 0, radius = 0, residual = 0, foot_l = 0, foot_w = 0, pressure = 0, camber = 0, toe = 0;
    double c0[2] = {0, 0}, speed = 0;
    /* two rigs in turn: each phase starts from the previous one (the rigs point into themselves,
     * so they stay where they are) */
    rt_rolling *rig = calloc(2, sizeof *rig);
    int st = rig ? ROTYRE_OK : rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_linearise: out of memory"), done = 0;
    int have_prev = 0;
    for (; done < K && !st; ++done) {
        rt_rolling *R = &rig[done % 2], *prev = have_prev ? &rig[(done + 1) % 2] : NULL;
        const double phase = fmod(t->p.grid_phase + (double)done / K, 1.0);
        double w0 = rt_wall_seconds();
        st = steady_at_phase(t, o, phase, prev, R, e);
        if (prev) rt_rolling_free(prev);
        have_prev = 0;
        if (st) break;
        in->wall_steady_s += rt_wall_seconds() - w0;
        w0 = rt_wall_seconds();
        st = rt_linearise(&R->E, R->y, &lo, &L[done], e);
        if (!st && done == 0 && o->step_check) st = step_check(R, &lo, &L[0], in, e);
        in->wall_linearise_s += rt_wall_seconds() - w0;
        if (!st && done == 0 && K > 1 && L[0].npatch) {
            /* the other phases read the same road points */
            const rt_road_patch *q = &L[0].patch;
            lo.patch_length = q->nx > 1 ? q->dx * (q->nx - 1) : 0.0;
            lo.patch_width = q->ny > 1 ? q->dy * (q->ny - 1) : 0.0;
            lo.fixed_patch_centre = 1, lo.patch_centre[0] = q->c[0], lo.patch_centre[1] = q->c[1];
        }
        if (!st) {
            axle += R->axle_height / K, omega0 += R->omega0 / K, radius += R->effective_radius / K;
            residual = fmax(residual, R->residual), speed = R->speed;
            foot_l += L[done].footprint_length / K, foot_w += L[done].footprint_width / K;
            pressure = R->rig.md.pressure, camber = R->rig.line.camber, toe = R->rig.line.toe;
            c0[0] = R->rig.line.c0[0], c0[1] = R->rig.line.c0[1];
            have_prev = 1; /* the next phase starts from this one */
        } else {
            rt_linear_free(&L[done]);
            rt_rolling_free(R);
        }
    }
    if (have_prev) rt_rolling_free(&rig[(done + 1) % 2]);
    free(rig);
    if (!st) {
        const rt_linear *L0 = &L[0];
        in->nx = K * L0->sys.nx, in->nu = L0->sys.nu, in->ny = L0->sys.ny;
        in->speed = speed, in->load = o->load, in->omega0 = omega0, in->axle_height = axle;
        in->rolling_radius = radius, in->steady_residual = residual;
        in->footprint_length = foot_l, in->footprint_width = foot_w;
        in->patch_nx = L0->patch.nx, in->patch_ny = L0->patch.ny, in->patch_dx = L0->patch.dx, in->patch_dy = L0->patch.dy;
        /* the patch centre from the wheel centre (the carrier's position in the linearisation) */
        in->patch_x = L0->patch.c[0] - c0[0], in->patch_y = L0->patch.c[1] - c0[1];
        in->rim_driven = L0->rim == RT_LIN_RIM_DRIVEN;
        in->grid_phases = K;
        op_add(m, "speed_mps", speed), op_add(m, "load_N", o->load), op_add(m, "Omega0_rad_s", omega0);
        op_add(m, "pressure_Pa", pressure), op_add(m, "camber_rad", camber);
        op_add(m, "toe_rad", toe), op_add(m, "axle_height_m", axle);
        op_add(m, "rolling_radius_m", radius), op_add(m, "rim_driven", in->rim_driven);
        op_add(m, "patch_nx", L0->patch.nx), op_add(m, "patch_ny", L0->patch.ny);
        op_add(m, "patch_dx_m", L0->patch.dx), op_add(m, "patch_dy_m", L0->patch.dy);
        op_add(m, "patch_x_m", in->patch_x), op_add(m, "patch_y_m", in->patch_y);
        op_add(m, "steady_residual", residual), op_add(m, "inner_friction_states", lo.inner_friction);
        op_add(m, "grid_phases", K);
        /* the tyre file goes into model.mat: without it the model would be saved incomplete */
        if (t->p.source[0] && !(m->tyre_file = malloc(strlen(t->p.source) + 1)))
            st = rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
        if (m->tyre_file) strcpy(m->tyre_file, t->p.source);
        if (!st && K == 1) adopt(m, &L[0]);
        else if (!st) st = adopt_bank(m, L, K, e);
        in->nnz_A = st ? 0 : m->sys.A.p[m->sys.nx];
    }
    for (int k = 0; k < done; ++k) rt_linear_free(&L[k]);
    free(L);
    if (st) {
        clear(m);
        return rt_err_prefix(e, st, "rotyre_linearise");
    }
    return ROTYRE_OK;
}

static rt_mat_csc_view view(const rt_csc *c) { return (rt_mat_csc_view){c->nrows, c->ncols, c->p, c->i, c->x}; }

int rotyre_linear_save(rotyre_linear *m, const char *path)
{
    if (!m || !path) return ROTYRE_E_ARG;
    rt_err *e = &m->obj.err;
    if (!m->have) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_linear_save: no model (linearise or load one first)");
    const char *fields[RT_LINEAR_NOP];
    for (int k = 0; k < m->nop; ++k) fields[k] = m->op_names[k];
    const rt_lti *s = &m->sys;
    rt_mat_linear_model lm = {s->nx, s->nu, s->ny, view(&s->A), view(&s->B), view(&s->Bp), view(&s->C), view(&s->D),
                              view(&s->Dp), (const char *const *)m->state_names, (const char *const *)m->input_names,
                              (const char *const *)m->output_names, m->x0, m->y0, m->nop, fields, m->op_values,
                              m->tyre_file};
    const int st = rt_mat_write_linear_model(path, &lm, e);
    return st ? rt_err_prefix(e, st, "rotyre_linear_save") : ROTYRE_OK;
}

static int csc_take(rt_mat_csc *mc, rt_csc *c)
{
    c->nrows = mc->nrows, c->ncols = mc->ncols, c->p = mc->colptr, c->i = mc->rowidx, c->x = mc->val;
    memset(mc, 0, sizeof *mc);
    return ROTYRE_OK;
}

int rotyre_linear_load(rotyre_linear *m, const char *path)
{
    if (!m || !path) return ROTYRE_E_ARG;
    rt_err *e = &m->obj.err;
    clear(m);
    rt_mat_reader *r;
    int st = rt_mat_reader_open(&r, path, e);
    if (st) return rt_err_prefix(e, st, "rotyre_linear_load");
    char *fmt = NULL;
    st = rt_mat_read_string(r, "rotyre_format", &fmt, e);
    if (!st && strcmp(fmt, RT_MAT_LINEAR_MODEL_FORMAT))
        st = rt_err_set(e, ROTYRE_E_INPUT, "%s: rotyre_format is '%s', expected '%s'", path, fmt,
                        RT_MAT_LINEAR_MODEL_FORMAT);
    free(fmt);
    static const char *mn[6] = {"A", "B", "Bp", "C", "D", "Dp"};
    rt_csc *dst[6] = {&m->sys.A, &m->sys.B, &m->sys.Bp, &m->sys.C, &m->sys.D, &m->sys.Dp};
    for (int k = 0; k < 6 && !st; ++k) {
        rt_mat_csc mc;
        st = rt_mat_read_sparse(r, mn[k], &mc, e);
        if (!st) csc_take(&mc, dst[k]);
    }
    int n1 = 0, n2 = 0, n3 = 0, rr, cc;
    if (!st) st = rt_mat_read_strings(r, "state_names", &n1, &m->state_names, e);
    if (!st) st = rt_mat_read_strings(r, "input_names", &n2, &m->input_names, e);
    if (!st) st = rt_mat_read_strings(r, "output_names", &n3, &m->output_names, e);
    m->sys.nx = m->sys.A.nrows, m->sys.nu = m->sys.B.ncols, m->sys.ny = m->sys.C.nrows;
    if (!st && (n1 != m->sys.nx || n2 != m->sys.nu || n3 != m->sys.ny))
        st = rt_err_set(e, ROTYRE_E_INPUT, "%s: %d/%d/%d names for %d states, %d inputs, %d outputs", path, n1, n2, n3,
                        m->sys.nx, m->sys.nu, m->sys.ny);
    double *y0 = NULL;
    if (!st) st = rt_mat_read_dense(r, "x0", &rr, &cc, &m->x0, e);
    if (!st) st = rt_mat_read_dense(r, "y0", &rr, &cc, &y0, e);
    if (!st && rr * cc != m->sys.ny) st = rt_err_set(e, ROTYRE_E_INPUT, "%s: y0 has %d entries", path, rr * cc);
    if (!st) memcpy(m->y0, y0, (size_t)(m->sys.ny < 6 ? m->sys.ny : 6) * sizeof *y0);
    free(y0);
    if (!st) {
        int nf = 0;
        char **fields = NULL;
        double *vals = NULL;
        st = rt_mat_read_struct_scalars(r, "operating_point", &nf, &fields, &vals, e);
        for (int k = 0; !st && k < nf; ++k) op_add(m, fields[k], vals[k]);
        if (!st) rt_mat_strings_free(nf, fields);
        free(vals);
    }
    rt_mat_reader_close(r);
    if (!st) st = rt_lti_check(&m->sys, e);
    if (st) {
        /* keep the sizes consistent for clear() */
        clear(m);
        return rt_err_prefix(e, st, "rotyre_linear_load %s", path);
    }
    m->have = 1;
    rotyre_linear_info *in = &m->info;
    in->nx = m->sys.nx, in->nu = m->sys.nu, in->ny = m->sys.ny, in->nnz_A = m->sys.A.p[m->sys.nx];
    for (int k = 0; k < m->nop; ++k) {
        const char *f = m->op_names[k];
        const double v = m->op_values[k];
        if (!strcmp(f, "speed_mps")) in->speed = v;
        else if (!strcmp(f, "load_N")) in->load = v;
        else if (!strcmp(f, "Omega0_rad_s")) in->omega0 = v;
        else if (!strcmp(f, "axle_height_m")) in->axle_height = v;
        else if (!strcmp(f, "rolling_radius_m")) in->rolling_radius = v;
        else if (!strcmp(f, "rim_driven")) in->rim_driven = (int)v;
        else if (!strcmp(f, "patch_nx")) in->patch_nx = (int)v;
        else if (!strcmp(f, "patch_ny")) in->patch_ny = (int)v;
        else if (!strcmp(f, "patch_dx_m")) in->patch_dx = v;
        else if (!strcmp(f, "patch_dy_m")) in->patch_dy = v;
        else if (!strcmp(f, "patch_x_m")) in->patch_x = v;
        else if (!strcmp(f, "patch_y_m")) in->patch_y = v;
        else if (!strcmp(f, "steady_residual")) in->steady_residual = v;
        else if (!strcmp(f, "grid_phases")) in->grid_phases = (int)v;
    }
    if (in->grid_phases < 1) in->grid_phases = 1; /* models written before the bank */
    return ROTYRE_OK;
}

int rotyre_linear_get_info(const rotyre_linear *m, rotyre_linear_info *info)
{
    if (!m || !info) return ROTYRE_E_ARG;
    *info = m->info;
    return m->have ? ROTYRE_OK : ROTYRE_E_STATE;
}

const char *rotyre_linear_input_name(const rotyre_linear *m, int k)
{
    return m && m->have && k >= 0 && k < m->sys.nu ? m->input_names[k] : NULL;
}

const char *rotyre_linear_output_name(const rotyre_linear *m, int k)
{
    return m && m->have && k >= 0 && k < m->sys.ny ? m->output_names[k] : NULL;
}

static int name_index(char *const *names, int n, const char *name)
{
    for (int k = 0; names && name && k < n; ++k)
        if (!strcmp(names[k], name)) return k;
    return -1;
}

int rotyre_linear_input_index(const rotyre_linear *m, const char *name)
{
    return m && m->have ? name_index(m->input_names, m->sys.nu, name) : -1;
}

int rotyre_linear_output_index(const rotyre_linear *m, const char *name)
{
    return m && m->have ? name_index(m->output_names, m->sys.ny, name) : -1;
}

/* every mode of A in 0-band Hz (lam, V malloc'd); kept (optional): the search's factorisations,
 * for left_from_kept */
static int modes_of(const rt_lti *sys, double band, double decay, int cap, int *nm, double complex **lam,
                    double complex **V, rt_eig_kept **kept, rt_err *e)
{
    const int n = sys->nx;
    *nm = 0;
    *lam = malloc((size_t)cap * sizeof **lam), *V = malloc((size_t)cap * n * sizeof **V);
    if (!*lam || !*V) {
        free(*lam), free(*V);
        *lam = *V = NULL;
        return rt_err_set(e, ROTYRE_E_NOMEM, "modes: out of memory for %d modes of %d states", cap, n);
    }
    rt_sparse As = {n, sys->A.p, sys->A.i, sys->A.x};
    rt_eig_opts eo = {.fmin_hz = 0, .fmax_hz = band, .max_modes = cap, .max_decay = decay};
    rt_eig_stats es;
    const int st = kept ? rt_eig_band_kept(&As, &eo, nm, *lam, *V, &es, kept, e) : rt_eig_band(&As, &eo, nm, *lam, *V, &es, e);
    if (st) free(*lam), free(*V), *lam = *V = NULL;
    return st;
}

/* the left eigenvectors from modes_of's kept factorisations, biorthonormal to V as
 * rt_tf_left_vectors gives them (malloc'd), or NULL when that search fails to pair every mode:
 * inverse iteration (one LU per mode) takes over */
static double complex *left_from_kept(const rt_lti *sys, rt_eig_kept *kept, double band, double decay, int cap, int nm,
                                      const double complex *lam, const double complex *V)
{
    double complex *W = nm > 0 ? malloc((size_t)nm * sys->nx * sizeof *W) : NULL;
    if (!W) return NULL;
    rt_sparse As = {sys->nx, sys->A.p, sys->A.i, sys->A.x};
    rt_eig_opts eo = {.fmin_hz = 0, .fmax_hz = band, .max_modes = cap, .max_decay = decay};
    rt_err le = {{0}};
    if (rt_eig_left_vectors(&As, &eo, kept, nm, lam, W, NULL, &le) ||
        rt_tf_left_biorthonormalise(sys, nm, lam, V, W, NULL, NULL, &le))
        free(W), W = NULL;
    return W;
}

/* modal: every mode of A up to modal_fmax_hz (default 1.4 x the top frequency, at least 350
 * Hz), dynamic residual (8 points) up to the top frequency */
static int tf_modal(const rt_lti *sys, const rotyre_tf_opts *o, int nf, const double *f, double complex *G,
                    rotyre_tf_stats *ts, rt_err *e)
{
    double ftop = 0;
    for (int k = 0; k < nf; ++k) ftop = fmax(ftop, f[k]);
    const double band = o->modal_fmax_hz > 0 ? o->modal_fmax_hz : fmax(350.0, 1.4 * ftop);
    double complex *lam, *V;
    int nm = 0;
    double t0 = rt_wall_seconds();
    const int cap = o->max_modes > 0 ? o->max_modes : 800;
    const double decay = 0.15 * 2 * M_PI * band;
    rt_eig_kept *kept = NULL;
    int st = modes_of(sys, band, decay, cap, &nm, &lam, &V, &kept, e);
    ts->wall_modes_s = rt_wall_seconds() - t0;
    ts->modes = nm;
    if (!st) {
        rt_tf_modal md;
        rt_tf_modal_opts mo = {.residual_points = 8, .residual_fmax_hz = ftop > 0 ? ftop : band,
                               .jobs = o->jobs > 0 ? o->jobs : 1};
        t0 = rt_wall_seconds();
        double complex *W = left_from_kept(sys, kept, band, decay, cap, nm, lam, V);
        rt_eig_kept_free(kept), kept = NULL;
        st = rt_tf_modal_build(&md, sys, nm, lam, V, W, &mo, e);
        free(W);
        ts->wall_build_s = rt_wall_seconds() - t0;
        if (!st) {
            t0 = rt_wall_seconds();
            st = rt_tf_modal_eval(&md, nf, f, G, e);
            ts->wall_eval_s = rt_wall_seconds() - t0;
            rt_tf_modal_free(&md);
        }
        free(lam), free(V);
    }
    return st;
}

int rotyre_linear_tf(rotyre_linear *m, const rotyre_tf_opts *opts, int nf, const double *f_hz, double *G_re,
                     double *G_im, rotyre_tf_stats *stats)
{
    if (!m || nf < 1 || !f_hz || !G_re || !G_im) return ROTYRE_E_ARG;
    rt_err *e = &m->obj.err;
    if (!m->have) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_linear_tf: no model");
    rotyre_tf_opts o = opts ? *opts : (rotyre_tf_opts){0};
    rotyre_tf_stats ts;
    memset(&ts, 0, sizeof ts);
    for (int k = 0; k < nf; ++k)
        if (!(f_hz[k] >= 0) || !isfinite(f_hz[k]))
            return rt_err_set(e, ROTYRE_E_ARG, "rotyre_linear_tf: frequency %d is %g Hz", k, f_hz[k]);
    const size_t blk = (size_t)m->sys.ny * m->sys.nu;
    double complex *G = malloc((size_t)nf * blk * sizeof *G);
    if (!G) return rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_linear_tf: out of memory");
    const double t0 = rt_wall_seconds();
    /* a grid-phase bank (§18.3): the mean of its members' G, member by member (K solves of
     * 1/K the size; K members' modes, not K times as many modes of K times the size) */
    const int K = m->info.grid_phases > 1 ? m->info.grid_phases : 1;
    double complex *Gk = K > 1 ? malloc((size_t)nf * blk * sizeof *Gk) : G;
    int st = Gk ? ROTYRE_OK : rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_linear_tf: out of memory");
    if (K > 1) memset(G, 0, (size_t)nf * blk * sizeof *G);
    for (int k = 0; k < K && !st; ++k) {
        rt_lti member;
        const rt_lti *sys = &m->sys;
        if (K > 1) {
            if ((st = rt_lti_bank_member(&m->sys, K, k, &member, e))) break;
            sys = &member;
        }
        rotyre_tf_stats tk;
        memset(&tk, 0, sizeof tk);
        const double t1 = rt_wall_seconds();
        if (o.method == ROTYRE_TF_MODAL) {
            st = tf_modal(sys, &o, nf, f_hz, Gk, &tk, e);
        } else {
            rt_tf_stats xs;
            st = rt_tf_exact_run_jobs(sys, nf, f_hz, RT_TF_SIDE_AUTO, o.jobs > 0 ? o.jobs : 1, Gk, &xs, e);
            tk.wall_eval_s = rt_wall_seconds() - t1;
        }
        ts.modes += tk.modes, ts.wall_modes_s += tk.wall_modes_s, ts.wall_build_s += tk.wall_build_s;
        ts.wall_eval_s += tk.wall_eval_s;
        if (K > 1) {
            for (size_t q = 0; !st && q < (size_t)nf * blk; ++q) G[q] += Gk[q] / K;
            rt_lti_free(&member);
        }
    }
    if (K > 1) free(Gk);
    ts.wall_s = rt_wall_seconds() - t0;
    if (!st)
        for (size_t q = 0; q < (size_t)nf * blk; ++q) G_re[q] = creal(G[q]), G_im[q] = cimag(G[q]);
    free(G);
    if (stats) *stats = ts;
    return st ? rt_err_prefix(e, st, "rotyre_linear_tf") : ROTYRE_OK;
}

/* the modal linear simulation's residual poles: 5 / 7 pairs fitted 1.3 / 0.37 % of an output's
 * peak (shipped tyre, 10 m/s, all inputs, 24 frequencies 5-350 Hz between the fit's) */
#define LINSIM_RESIDUAL_POLES 7

int rt_linear_modal_linsim(const rt_lti *sys, const rotyre_linsim_opts *opts, rt_linsim **sim,
                           rotyre_tf_stats *ts, rt_err *e)
{
    const double band = opts->modal_fmax_hz > 0 ? opts->modal_fmax_hz : 350.0;
    double complex *lam = NULL, *V = NULL, *W = NULL;
    int nm = 0;
    double t1 = rt_wall_seconds();
    /* the modes of the usual strip (damping ratios to 0.15 at the top of the band); the heavily
     * damped tread and bristle modes beyond it are not quasi-static in the band, so the rest is
     * the residual with fixed poles (theory §17.3: shipped tyre, 10 m/s, against the implicit
     * simulation, Fz / Fx rms error 0.03 / 0.04 % on a road, 0.4 / 1.1 % on ground_z, where
     * the 0.5 strip with a first-order residual gave 31 / 14 % and 17 / 12 % after a 630 s build) */
    const int cap = opts->max_modes > 0 ? opts->max_modes : 800;
    const double decay = 0.15 * 2 * M_PI * band;
    rt_eig_kept *kept = NULL;
    int st = modes_of(sys, band, decay, cap, &nm, &lam, &V, &kept, e);
    if (ts) ts->wall_modes_s = rt_wall_seconds() - t1, ts->modes = nm;
    rt_tf_modal md;
    memset(&md, 0, sizeof md);
    t1 = rt_wall_seconds();
    /* left eigenvectors once, then the residual of the modes left out: R0 + s R1 (a D and a D'
     * correction) and 7 pole pairs, fitted to the exact residual at 28 frequencies in the band */
    rt_tf_modal_opts mo = {.residual_poles = LINSIM_RESIDUAL_POLES, .residual_fmax_hz = band};
    if (!st && !(W = left_from_kept(sys, kept, band, decay, cap, nm, lam, V))) {
        if (!(W = malloc((size_t)nm * sys->nx * sizeof *W)))
            st = rt_err_set(e, ROTYRE_E_NOMEM, "modal linear simulation: out of memory");
        if (!st) st = rt_tf_left_vectors(sys, nm, lam, V, W, NULL, NULL, e);
    }
    rt_eig_kept_free(kept);
    if (!st) st = rt_tf_modal_build(&md, sys, nm, lam, V, W, &mo, e);
    rt_linsim_modes mb = {nm, lam, V, W, md.pr.r0, md.pr.r1, md.pr.npole, md.pr.pole, md.pr.c};
    if (!st) st = rt_linsim_create_modal(sim, sys, &mb, opts->dt, NULL, e);
    if (ts) ts->wall_build_s = rt_wall_seconds() - t1;
    rt_tf_modal_free(&md);
    free(lam), free(V), free(W);
    return st;
}

int rotyre_linear_sim(rotyre_linear *m, const rotyre_linsim_opts *opts, long nsteps, int nin, const int *inputs,
                      const double *u, double *y, rotyre_tf_stats *stats)
{
    if (!m || !opts || nsteps < 3 || nin < 1 || !inputs || !u || !y) return ROTYRE_E_ARG;
    rt_err *e = &m->obj.err;
    if (!m->have) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_linear_sim: no model");
    if (!(opts->dt > 0) || !isfinite(opts->dt))
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_linear_sim: time step %g s (> 0)", opts->dt);
    const int nu = m->sys.nu, ny = m->sys.ny;
    for (int k = 0; k < nin; ++k)
        if (inputs[k] < 0 || inputs[k] >= nu)
            return rt_err_set(e, ROTYRE_E_ARG, "rotyre_linear_sim: input index %d of %d inputs", inputs[k], nu);
    rotyre_tf_stats ts;
    memset(&ts, 0, sizeof ts);
    /* the full input history (the model's inputs; the others stay 0) */
    double *uu = calloc((size_t)nsteps * nu, sizeof *uu);
    if (!uu) return rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_linear_sim: out of memory for %ld steps", nsteps);
    for (long k = 0; k < nsteps; ++k)
        for (int q = 0; q < nin; ++q) uu[(size_t)k * nu + inputs[q]] = u[(size_t)k * nin + q];
    const double t0 = rt_wall_seconds();
    rt_linsim *sim = NULL;
    int st;
    if (opts->method == ROTYRE_TF_MODAL)
        st = rt_linear_modal_linsim(&m->sys, opts, &sim, &ts, e);
    else
        st = rt_linsim_create(&sim, &m->sys, opts->dt, NULL, e);
    double *yy = st ? NULL : malloc((size_t)nsteps * ny * sizeof *yy);
    if (!st && !yy) st = rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_linear_sim: out of memory");
    const double t2 = rt_wall_seconds();
    if (!st) st = rt_linsim_run(sim, nsteps, uu, yy, e);
    ts.wall_eval_s = rt_wall_seconds() - t2;
    if (!st) memcpy(y, yy, (size_t)nsteps * ny * sizeof *y);
    ts.wall_s = rt_wall_seconds() - t0;
    rt_linsim_free(sim);
    free(uu), free(yy);
    if (stats) *stats = ts;
    return st ? rt_err_prefix(e, st, "rotyre_linear_sim") : ROTYRE_OK;
}
