/*
 * The road handle: life cycle, loading (type detected from the content), the surface
 * swap that keeps the old road on any error, placement, and the evaluation dispatch.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "road_internal.h"
#include "rotyre/rotyre.h"
#include "rt_file.h"

/* ---- surface life cycle ---- */

void rt_surf_init(rt_surface *s)
{
    memset(s, 0, sizeof *s);
    s->kind = RT_ROAD_FLAT;
    s->pl.offset = 0.0;
    s->pl.rotation = 0.0;
    s->pl.mu = 1.0;
    s->crot = 1.0;
    s->srot = 0.0;
}

void rt_surf_free(rt_surface *s)
{
    free(s->poly_x);
    free(s->poly_zl);
    free(s->poly_zr);
    rt_grid_free(s->grid);
    free(s->drum_t);
    free(s->drum_v);
    free(s->drum_s);
    rt_crg_free(s->crg);
    rt_surf_init(s);
}

int rt_surf_set_placement(rt_surface *s, const rt_road_placement *pl, rt_err *e)
{
    if (!pl) return rt_err_set(e, ROTYRE_E_ARG, "placement: NULL");
    if (!isfinite(pl->offset) || !isfinite(pl->rotation))
        return rt_err_set(e, ROTYRE_E_ARG, "placement: offset and rotation must be finite");
    if (!(pl->mu > 0.0) || !isfinite(pl->mu)) return rt_err_set(e, ROTYRE_E_ARG, "placement: mu must be finite and > 0");
    s->pl = *pl;
    s->crot = cos(pl->rotation);
    s->srot = sin(pl->rotation);
    return ROTYRE_OK;
}

void rt_road_install(rt_road *r, rt_surface *s)
{
    rt_surf_free(&r->s);
    r->s = *s;
    rt_surf_init(s); /* ownership moved: the caller's copy is empty */
    memset(&r->api_hint, 0, sizeof r->api_hint);
}

/* ---- handle ---- */

rt_road *rt_road_new(void)
{
    rt_road *r = calloc(1, sizeof *r);
    if (!r) return NULL;
    rt_object_init(&r->obj);
    rt_surf_init(&r->s);
    rt_ground_init(&r->ground);
    return r;
}

void rt_road_free(rt_road *r)
{
    if (!r) return;
    rt_surf_free(&r->s);
    rt_ground_fini(&r->ground);
    rt_object_fini(&r->obj);
    free(r);
}

rt_ground *rt_road_ground(rt_road *r) { return r ? &r->ground : NULL; }
const rt_ground *rt_road_ground_const(const rt_road *r) { return r ? &r->ground : NULL; }
rt_road_kind rt_road_get_kind(const rt_road *r) { return r->s.kind; }

const rt_iso8608 *rt_road_iso8608_params(const rt_road *r)
{
    return r && r->s.kind == RT_ROAD_ISO8608 ? &r->s.iso : NULL;
}
const rt_grid *rt_road_grid(const rt_road *r) { return r ? r->s.grid : NULL; }

const char *rt_road_kind_name(rt_road_kind k)
{
    switch (k) {
    case RT_ROAD_FLAT: return "FLAT";
    case RT_ROAD_PLANK: return "PLANK";
    case RT_ROAD_POTHOLE: return "POT_HOLE";
    case RT_ROAD_RAMP: return "RAMP";
    case RT_ROAD_ROOF: return "ROOF";
    case RT_ROAD_SINE: return "SINE";
    case RT_ROAD_SINE_SWEEP: return "SINE_SWEEP";
    case RT_ROAD_POLYLINE: return "POLY_LINE";
    case RT_ROAD_GRID: return "GRID";
    case RT_ROAD_ISO8608: return "ISO8608";
    case RT_ROAD_DRUM: return "DRUM";
    case RT_ROAD_CRG: return "CRG";
    case RT_ROAD_FUNCTION: return "FUNCTION";
    }
    return "?";
}

int rt_road_set_placement(rt_road *r, const rt_road_placement *pl)
{
    if (!r) return ROTYRE_E_ARG;
    return rt_surf_set_placement(&r->s, pl, &r->obj.err);
}

/* Build a surface with a builder and install it only when the builder succeeded. */
#define SETTER(fn, builder, type)                              \
    int fn(rt_road *r, const type *p)                          \
    {                                                          \
        if (!r) return ROTYRE_E_ARG;                           \
        rt_surface s;                                          \
        rt_surf_init(&s);                                      \
        int st = builder(&s, p, &r->obj.err);                  \
        if (st) {                                              \
            rt_surf_free(&s);                                  \
            return st;                                         \
        }                                                      \
        rt_road_install(r, &s);                                \
        rt_buf_clear(&r->obj.warnings);                        \
        return ROTYRE_OK;                                      \
    }

SETTER(rt_road_set_plank, rt_surf_plank, rt_plank)
SETTER(rt_road_set_pothole, rt_surf_pothole, rt_pothole)
SETTER(rt_road_set_ramp, rt_surf_ramp, rt_ramp)
SETTER(rt_road_set_roof, rt_surf_roof, rt_roof)
SETTER(rt_road_set_sine, rt_surf_sine, rt_sine)
SETTER(rt_road_set_sine_sweep, rt_surf_sine_sweep, rt_sine_sweep)
SETTER(rt_road_set_polyline, rt_surf_polyline, rt_polyline)
SETTER(rt_road_set_iso8608, rt_surf_iso8608, rt_iso8608)
SETTER(rt_road_set_drum, rt_surf_drum, rt_drum)

int rt_road_set_function(rt_road *r, rt_road_height_fn fn, void *user, double gradient_step)
{
    if (!r) return ROTYRE_E_ARG;
    rt_surface s;
    rt_surf_init(&s);
    int st = rt_surf_function(&s, fn, user, gradient_step, &r->obj.err);
    if (st) return st;
    rt_road_install(r, &s);
    rt_buf_clear(&r->obj.warnings);
    return ROTYRE_OK;
}

int rt_road_set_flat(rt_road *r)
{
    if (!r) return ROTYRE_E_ARG;
    rt_surface s;
    rt_surf_init(&s);
    rt_road_install(r, &s);
    rt_buf_clear(&r->obj.warnings);
    return ROTYRE_OK;
}

int rt_road_set_grid(rt_road *r, rt_grid *g)
{
    if (!r) {
        rt_grid_free(g);
        return ROTYRE_E_ARG;
    }
    rt_surface s;
    rt_surf_init(&s);
    int st = rt_surf_grid(&s, g, &r->obj.err);
    if (st) return st;
    rt_road_install(r, &s);
    rt_buf_clear(&r->obj.warnings);
    return ROTYRE_OK;
}

/* ---- loading ---- */

typedef enum file_kind { FILE_RDF, FILE_CRG, FILE_RGD } file_kind;

static int detect(const char *path, file_kind *k, rt_err *e)
{
    FILE *f;
    const int st = rt_open_regular(path, &f, NULL, e); /* a FIFO must not block the open */
    if (st) return st;
    char head[4097];
    size_t n = fread(head, 1, sizeof head - 1, f);
    int err = ferror(f);
    fclose(f);
    if (err) return rt_err_set(e, ROTYRE_E_IO, "%s: read error", path);
    head[n] = '\0';
    size_t i = 0;
    if (n >= 3 && (unsigned char)head[0] == 0xEF && (unsigned char)head[1] == 0xBB && (unsigned char)head[2] == 0xBF)
        i = 3; /* UTF-8 byte order mark */
    while (i < n && isspace((unsigned char)head[i])) ++i;
    if (!strncmp(head + i, "ROTYRE_RGD", 10)) {
        *k = FILE_RGD;
        return ROTYRE_OK;
    }
    /* OpenCRG: the first section is $CT; its other section keywords are distinctive */
    if (!strncasecmp(head + i, "$CT", 3) && !isalnum((unsigned char)head[i + 3]) && head[i + 3] != '_') {
        *k = FILE_CRG;
        return ROTYRE_OK;
    }
    for (size_t j = 0; j + 9 < n; ++j) /* CRG section keywords start a line */
        if (head[j] == '$' && (j == 0 || head[j - 1] == '\n') &&
            (!strncasecmp(head + j, "$ROAD_CRG", 9) || !strncasecmp(head + j, "$KD_DEFINITION", 14))) {
            *k = FILE_CRG;
            return ROTYRE_OK;
        }
    *k = FILE_RDF;
    return ROTYRE_OK;
}

int rt_road_load(rt_road *r, const char *path)
{
    if (!r) return ROTYRE_E_ARG;
    if (!path) return rt_err_set(&r->obj.err, ROTYRE_E_ARG, "rt_road_load: NULL path");
    if (strlen(path) >= RT_PATH_LEN)
        return rt_err_set(&r->obj.err, ROTYRE_E_ARG, "rt_road_load: path longer than %d characters", RT_PATH_LEN - 1);
    /* errors go to a scratch message first: the handle's message changes, nothing else */
    rt_err e;
    rt_err_clear(&e);
    file_kind k = FILE_RDF;
    int st = detect(path, &k, &e);
    rt_surface s;
    rt_surf_init(&s);
    rt_buf w;
    rt_buf_init(&w);
    if (!st) {
        if (k == FILE_RGD) {
            rt_grid *g;
            st = rt_grid_read(path, &g, &e);
            if (!st) st = rt_surf_grid(&s, g, &e);
        } else if (k == FILE_CRG) {
            rt_crg *c = NULL;
            st = rt_crg_load(path, &c, &e);
            if (!st) {
                s.kind = RT_ROAD_CRG;
                s.crg = c;
            } /* on failure rt_crg_load has released what it allocated */
        } else {
            st = rt_rdf_load(path, &s, &w, &e);
        }
    }
    if (!st && s.kind == RT_ROAD_CRG) {
        /* the CRG reader's own warnings belong to this load too */
        const char *cw = rt_crg_warnings(s.crg);
        if (cw && cw[0]) rt_buf_printf(&w, "%s%s", cw, cw[strlen(cw) - 1] == '\n' ? "" : "\n");
    }
    if (!st && w.oom) st = rt_err_set(&e, ROTYRE_E_NOMEM, "%s: out of memory for warnings", path);
    if (st) {
        rt_surf_free(&s);
        rt_buf_free(&w);
        r->obj.err = e;
        return st;
    }
    snprintf(s.source, sizeof s.source, "%s", path);
    rt_road_install(r, &s);
    rt_buf_free(&r->obj.warnings);
    r->obj.warnings = w;
    rt_err_clear(&r->obj.err);
    return w.len ? ROTYRE_WARNING : ROTYRE_OK;
}

/* ---- evaluation ---- */

int rt_surf_eval_local(const rt_surface *s, double t, double x, double y, rt_road_hint *h, rt_road_sample *o)
{
    o->v[0] = o->v[1] = o->v[2] = 0.0;
    switch (s->kind) {
    case RT_ROAD_FLAT:
        o->z = o->dzdx = o->dzdy = 0.0;
        o->mu = 1.0;
        return ROTYRE_OK;
    case RT_ROAD_PLANK: rt_plank_eval(s, x, y, o); return ROTYRE_OK;
    case RT_ROAD_POTHOLE: rt_pothole_eval(s, x, y, o); return ROTYRE_OK;
    case RT_ROAD_RAMP: rt_ramp_eval(s, x, y, o); return ROTYRE_OK;
    case RT_ROAD_ROOF: rt_roof_eval(s, x, y, o); return ROTYRE_OK;
    case RT_ROAD_SINE: rt_sine_eval(s, x, y, o); return ROTYRE_OK;
    case RT_ROAD_SINE_SWEEP: rt_sweep_eval(s, x, y, o); return ROTYRE_OK;
    case RT_ROAD_POLYLINE: rt_poly_eval(s, x, y, h, o); return ROTYRE_OK;
    case RT_ROAD_GRID:
    case RT_ROAD_ISO8608:
        rt_grid_eval(s->grid, x, y, &o->z, &o->dzdx, &o->dzdy);
        o->mu = s->grid->mu;
        return ROTYRE_OK;
    case RT_ROAD_DRUM: return rt_drum_eval(s, t, x, y, o);
    case RT_ROAD_FUNCTION: return rt_function_eval(s, t, x, y, o);
    case RT_ROAD_CRG: {
        o->mu = 1.0;
        int st = rt_crg_eval_xy(s->crg, x, y, h, &o->z, &o->dzdx, &o->dzdy);
        if (st) {
            o->z = NAN;
            o->dzdx = o->dzdy = 0.0;
        }
        return st;
    }
    }
    return ROTYRE_E_STATE;
}

int rt_road_sample_at(const rt_road *r, double t, double x, double y, rt_road_hint *hint, rt_road_sample *out)
{
    if (!r || !out) return ROTYRE_E_ARG;
    if (!isfinite(x) || !isfinite(y) || isnan(t)) {
        out->z = NAN;
        out->dzdx = out->dzdy = 0.0;
        out->mu = 1.0;
        out->v[0] = out->v[1] = out->v[2] = 0.0;
        return ROTYRE_E_ARG;
    }
    const rt_surface *s = &r->s;
    const double c = s->crot, sn = s->srot;
    const int rotated = sn != 0.0 || c != 1.0;
    double xl = x, yl = y;
    if (rotated) {
        /* the surface is turned by +rotation: sample it at the point turned back */
        xl = c * x + sn * y;
        yl = -sn * x + c * y;
    }
    int st = rt_surf_eval_local(s, t, xl, yl, hint, out);
    if (rotated) {
        const double gx = out->dzdx, gy = out->dzdy, vx = out->v[0], vy = out->v[1];
        out->dzdx = c * gx - sn * gy;
        out->dzdy = sn * gx + c * gy;
        out->v[0] = c * vx - sn * vy;
        out->v[1] = sn * vx + c * vy;
    }
    out->z += s->pl.offset;
    out->mu *= s->pl.mu;
    return st;
}

int rt_road_eval_uv(const rt_road *r, double u, double v, double *x, double *y, double *z)
{
    if (!r) return ROTYRE_E_ARG;
    if (r->s.kind != RT_ROAD_CRG) return ROTYRE_E_UNSUPPORTED;
    double xl, yl, zz;
    int st = rt_crg_uv_to_xy(r->s.crg, u, v, &xl, &yl);
    if (st) return st;
    st = rt_crg_eval_uv(r->s.crg, u, v, &zz);
    const double c = r->s.crot, sn = r->s.srot;
    if (x) *x = c * xl - sn * yl;
    if (y) *y = sn * xl + c * yl;
    if (z) *z = zz + r->s.pl.offset;
    return st;
}

int rt_road_xy_to_uv(const rt_road *r, double x, double y, rt_road_hint *hint, double *u, double *v)
{
    if (!r) return ROTYRE_E_ARG;
    if (r->s.kind != RT_ROAD_CRG) return ROTYRE_E_UNSUPPORTED;
    const double c = r->s.crot, sn = r->s.srot;
    return rt_crg_xy_to_uv(r->s.crg, c * x + sn * y, -sn * x + c * y, hint, u, v);
}

/* ---- public API ---- */

rotyre_road *rotyre_road_new(void) { return rt_road_new(); }
void rotyre_road_free(rotyre_road *road) { rt_road_free(road); }
int rotyre_road_load(rotyre_road *road, const char *path) { return rt_road_load(road, path); }

int rotyre_road_eval(rotyre_road *road, double x, double y, double *z, double grad[2], double *mu)
{
    if (!road) return ROTYRE_E_ARG;
    if (!isfinite(x) || !isfinite(y))
        return rt_err_set(&road->obj.err, ROTYRE_E_ARG, "rotyre_road_eval: point (%g, %g) is not finite", x, y);
    rt_road_sample s;
    int st = rt_road_sample_at(road, 0.0, x, y, &road->api_hint, &s);
    if (z) *z = s.z;
    if (grad) grad[0] = s.dzdx, grad[1] = s.dzdy;
    if (mu) *mu = s.mu;
    if (st && road->s.kind == RT_ROAD_FUNCTION)
        return rt_err_set(&road->obj.err, st, "rotyre_road_eval: the road's height function failed at (%g, %g)", x, y);
    if (st)
        return rt_err_set(&road->obj.err, st, "rotyre_road_eval: (%g, %g) is outside the %s road", x, y,
                          rt_road_kind_name(road->s.kind));
    return ROTYRE_OK;
}

long rotyre_road_describe_json(const rotyre_road *road, char *buf, size_t size)
{
    if (!road) return ROTYRE_E_ARG;
    rt_buf b;
    rt_buf_init(&b);
    int st = rt_road_describe(road, 1, &b);
    long n = st ? st : rt_buf_export(&b, buf, size);
    rt_buf_free(&b);
    return n;
}

int rotyre_road_ground_fixed(rotyre_road *road)
{
    if (!road) return ROTYRE_E_ARG;
    rt_ground_fini(&road->ground);
    rt_ground_init(&road->ground);
    return ROTYRE_OK;
}

int rotyre_road_ground_sine(rotyre_road *road, double amp, double freq_hz, double phase)
{
    if (!road) return ROTYRE_E_ARG;
    return rt_ground_vertical_sine(&road->ground, amp, freq_hz, phase, &road->obj.err);
}

int rotyre_road_ground_signal(rotyre_road *road, double t0, double dt, const double *z, int n)
{
    if (!road) return ROTYRE_E_ARG;
    return rt_ground_vertical_signal(&road->ground, t0, dt, z, n, &road->obj.err);
}
