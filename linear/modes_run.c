/*
 * rotyre_modes_run (public API): the free inflated tyre spinning on its rim, its Eulerian
 * steady state and the modes of its linear model (docs/theory.md §15).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "eulerian.h"
#include "rig.h"
#include "rolling_modes.h"
#include "rotyre/rotyre.h"
#include "steady.h"
#include "tyre_internal.h"

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double crown_radius(const rt_model *md, const double *y)
{
    const rt_mesh *m = &md->mesh;
    const int j = m->nl / 2;
    double s = 0;
    for (int i = 0; i < m->nc; ++i) {
        const double *x = &y[md->off_x + 3 * m->free_of_node[rt_node_id(m, i, j)]];
        s += hypot(x[0] - md->rim.c[0], x[2] - md->rim.c[2]);
    }
    return s / m->nc;
}

int rotyre_modes_run(rotyre_tyre *t, const rotyre_modes_opts *opts, rotyre_modes_result *res)
{
    if (!t || !opts || !res) return ROTYRE_E_ARG;
    rt_err *e = &t->obj.err;
    memset(res, 0, sizeof *res);
    if (!t->loaded) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_modes_run: no tyre loaded");
    rotyre_modes_opts o = *opts;
    if (o.fmin_hz == 0 && o.fmax_hz == 0) o.fmin_hz = 1.0, o.fmax_hz = 350.0;
    if (o.max_modes <= 0) o.max_modes = 400;
    if (!isfinite(o.spin) || !(o.fmin_hz > 0) || !(o.fmax_hz > o.fmin_hz))
        return rt_err_set(e, ROTYRE_E_ARG,
                          "rotyre_modes_run: spin %g rad/s, band %g-%g Hz (need a finite spin and 0 < fmin < fmax)",
                          o.spin, o.fmin_hz, o.fmax_hz);
    rt_rig rig;
    int st = rt_rig_init(&rig, t, NULL, 1, e);
    if (st) return st;
    rt_euler E;
    memset(&E, 0, sizeof E);
    rt_rolling_mode *modes = malloc((size_t)o.max_modes * sizeof *modes);
    rotyre_mode *out = NULL;
    double w0 = wall();
    if (!modes) st = rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_modes_run: out of memory");
    if (!st) st = rt_rig_inflate(&rig, e);
    const double r0 = st ? 0.0 : crown_radius(&rig.md, rig.y);
    if (!st) st = rt_euler_init(&E, &rig.md, &rig.line, e);
    if (!st) {
        rt_euler_set_operating(&E, o.spin, 0.0);
        rt_euler_stream_velocities(&E, rig.y);
        rt_steady_opts so = {1e-10, 30, 1};
        rt_steady_report rep;
        st = rt_steady_solve(&E, rig.y, &so, &rep, e);
        if (st) rt_err_prefix(e, st, "rotyre_modes_run: steady state");
        res->steady_residual = rep.residual;
    }
    res->wall_steady_s = wall() - w0;
    int nm = 0;
    if (!st) {
        res->crown_radius_growth = crown_radius(&rig.md, rig.y) - r0;
        w0 = wall();
        rt_eig_stats es;
        st = rt_rolling_modes(&E, rig.y, o.fmin_hz, o.fmax_hz, o.max_modes, modes, &nm, &es, e);
        if (st) rt_err_prefix(e, st, "rotyre_modes_run: modes");
        res->wall_modes_s = wall() - w0;
        res->states = E.n - (rig.md.off_zb - rig.md.off_ef);
    }
    if (!st) {
        out = malloc((size_t)(nm > 0 ? nm : 1) * sizeof *out);
        if (!out) st = rt_err_set(e, ROTYRE_E_NOMEM, "rotyre_modes_run: out of memory");
    }
    int k = 0;
    for (int q = 0; !st && q < nm; ++q) {
        /* transported internal fields and grid-scale waves are not tyre modes */
        if (modes[q].structural < 0.5 || !modes[q].resolved) continue;
        rotyre_mode *m = &out[k++];
        memset(m, 0, sizeof *m);
        m->freq_hz = modes[q].freq_hz;
        m->damping_ratio = modes[q].damping_ratio;
        m->harmonic = modes[q].cls.harmonic;
        m->direction = modes[q].direction;
        memcpy(m->name, modes[q].name, sizeof m->name);
        m->name[sizeof m->name - 1] = 0;
    }
    if (!st) {
        free(t->modes_store);
        t->modes_store = out;
        res->n = k;
        res->modes = out;
    } else {
        free(out);
    }
    free(modes);
    rt_euler_free(&E);
    rt_rig_free(&rig);
    return st;
}
