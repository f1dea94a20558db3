/*
 * Road description for people (aligned text) and programs (one JSON object): type,
 * source, extents in the road frame and the parameters, each with its SI unit (JSON keys
 * carry the unit as a suffix, e.g. "height_m"; unbounded extents are null).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "road_internal.h"
#include "rotyre/rotyre.h"

typedef struct desc {
    rt_buf *b;
    int json;
    int n; /* members written (JSON commas) */
} desc;

static void key(desc *d, const char *k, const char *unit)
{
    if (d->json) {
        char name[96];
        if (unit && unit[0]) snprintf(name, sizeof name, "%s_%s", k, unit);
        else snprintf(name, sizeof name, "%s", k);
        rt_buf_printf(d->b, "%s", d->n++ ? ", " : "");
        rt_buf_json_string(d->b, name);
        rt_buf_printf(d->b, ": ");
    } else {
        rt_buf_printf(d->b, "  %-26s ", k);
    }
}

/* unit names: JSON suffix and the text form */
typedef struct unit {
    const char *json, *text;
} unit;
static const unit U_NONE = {"", ""}, U_M = {"m", "m"}, U_RAD = {"rad", "rad"}, U_MPS = {"m_per_s", "m/s"},
                  U_S = {"s", "s"}, U_M3 = {"m3", "m^3"}, U_CPM = {"cycles_per_m", "cycles/m"},
                  U_RPM = {"rad_per_m", "rad/m"};

static void num(desc *d, const char *k, double v, unit u)
{
    key(d, k, u.json);
    if (d->json) rt_buf_json_number(d->b, v);
    else if (isfinite(v)) rt_buf_printf(d->b, "%.10g%s%s\n", v, u.text[0] ? " " : "", u.text);
    else rt_buf_printf(d->b, "%s\n", isinf(v) ? "unbounded" : "-");
}

static void integer(desc *d, const char *k, long v)
{
    key(d, k, NULL);
    if (d->json) rt_buf_printf(d->b, "%ld", v);
    else rt_buf_printf(d->b, "%ld\n", v);
}

static void str(desc *d, const char *k, const char *v)
{
    key(d, k, NULL);
    if (d->json) rt_buf_json_string(d->b, v);
    else rt_buf_printf(d->b, "%s\n", v);
}

/* extents of the surface in its own frame; infinite where unbounded */
static void extents(const rt_surface *s, double ex[4])
{
    ex[0] = ex[2] = -INFINITY;
    ex[1] = ex[3] = INFINITY;
    switch (s->kind) {
    case RT_ROAD_PLANK: ex[0] = s->p.plank.start, ex[1] = s->p.plank.start + s->p.plank.length; break;
    case RT_ROAD_POTHOLE:
        ex[0] = s->p.pothole.start, ex[1] = s->p.pothole.start + s->p.pothole.length;
        ex[2] = s->p.pothole.centre_y - 0.5 * s->p.pothole.width, ex[3] = s->p.pothole.centre_y + 0.5 * s->p.pothole.width;
        break;
    case RT_ROAD_RAMP: ex[0] = s->p.ramp.start, ex[1] = s->p.ramp.start + fabs(s->p.ramp.height) / s->p.ramp.slope; break;
    case RT_ROAD_ROOF: ex[0] = s->p.roof.start, ex[1] = s->p.roof.start + s->p.roof.length; break;
    case RT_ROAD_SINE: ex[0] = s->p.sine.start, ex[1] = s->p.sine.start + s->p.sine.length; break;
    case RT_ROAD_SINE_SWEEP: ex[0] = s->p.sweep.start, ex[1] = s->p.sweep.start + s->p.sweep.length; break;
    case RT_ROAD_POLYLINE:
        ex[0] = s->poly_x[0], ex[1] = s->poly_x[s->poly_n - 1];
        ex[2] = -0.5 * s->poly_w, ex[3] = 0.5 * s->poly_w;
        break;
    case RT_ROAD_GRID:
    case RT_ROAD_ISO8608:
        ex[0] = s->grid->x0, ex[1] = s->grid->x0 + (s->grid->nx - 1) * s->grid->dx;
        ex[2] = s->grid->y0, ex[3] = s->grid->y0 + (s->grid->ny - 1) * s->grid->dy;
        break;
    case RT_ROAD_DRUM: ex[0] = s->drum.centre_x - s->drum.radius, ex[1] = s->drum.centre_x + s->drum.radius; break;
    default: break;
    }
}

static void plank_params(desc *d, const rt_plank *p, const char *prefix)
{
    char k[64];
#define K(name) (snprintf(k, sizeof k, "%s%s", prefix, name), k)
    num(d, K("height"), p->height, U_M);
    if (!prefix[0]) num(d, K("start"), p->start, U_M);
    num(d, K("length"), p->length, U_M);
    num(d, K("bevel_edge_length"), p->bevel_length, U_M);
    if (!p->rounded) num(d, K("bevel_edge_height"), p->bevel_length > 0 ? p->bevel_height : 0.0, U_M);
    integer(d, K("edge_rounded"), p->rounded);
    num(d, K("direction"), p->direction, U_RAD);
    num(d, K("mu_factor"), p->mu_factor, U_NONE);
#undef K
}

static void grid_stats(desc *d, const rt_grid *g)
{
    integer(d, "nx", g->nx);
    integer(d, "ny", g->ny);
    num(d, "dx", g->dx, U_M);
    num(d, "dy", g->dy, U_M);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t k = 0; k < (size_t)g->nx * (size_t)g->ny; ++k) {
        lo = fmin(lo, g->z[k]);
        hi = fmax(hi, g->z[k]);
    }
    num(d, "z_min", lo, U_M);
    num(d, "z_max", hi, U_M);
}

int rt_road_describe(const rt_road *r, int json, rt_buf *out)
{
    if (!r || !out) return ROTYRE_E_ARG;
    const rt_surface *s = &r->s;
    desc d = {out, json, 0};
    if (json) rt_buf_printf(out, "{");
    str(&d, "type", rt_road_kind_name(s->kind));
    str(&d, "source", s->source[0] ? s->source : "(set in code)");
    if (s->data_file[0]) str(&d, "data_file", s->data_file);

    /* extents in the road frame: rotate the box when it is bounded */
    double ex[4];
    extents(s, ex);
    if (s->pl.rotation != 0.0) {
        if (isfinite(ex[0] + ex[1] + ex[2] + ex[3])) {
            double bx[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY};
            for (int i = 0; i < 4; ++i) {
                const double x = ex[i & 1], y = ex[2 + (i >> 1)];
                const double X = s->crot * x - s->srot * y, Y = s->srot * x + s->crot * y;
                bx[0] = fmin(bx[0], X), bx[1] = fmax(bx[1], X), bx[2] = fmin(bx[2], Y), bx[3] = fmax(bx[3], Y);
            }
            memcpy(ex, bx, sizeof ex);
        } else if (s->kind != RT_ROAD_FLAT) {
            ex[0] = ex[2] = -INFINITY, ex[1] = ex[3] = INFINITY;
        }
    }
    if (s->kind != RT_ROAD_CRG) {
        num(&d, "x_min", ex[0], U_M);
        num(&d, "x_max", ex[1], U_M);
        num(&d, "y_min", ex[2], U_M);
        num(&d, "y_max", ex[3], U_M);
    }
    num(&d, "offset", s->pl.offset, U_M);
    num(&d, "rotation_angle_xy_plane", s->pl.rotation, U_RAD);
    num(&d, "mu", s->pl.mu, U_NONE);

    switch (s->kind) {
    case RT_ROAD_FLAT: break;
    case RT_ROAD_PLANK: plank_params(&d, &s->p.plank, ""); break;
    case RT_ROAD_POTHOLE:
        num(&d, "depth", s->p.pothole.depth, U_M);
        num(&d, "start", s->p.pothole.start, U_M);
        num(&d, "length", s->p.pothole.length, U_M);
        num(&d, "width", s->p.pothole.width, U_M);
        num(&d, "center_y", s->p.pothole.centre_y, U_M);
        num(&d, "direction", s->p.pothole.direction, U_RAD);
        break;
    case RT_ROAD_RAMP:
        num(&d, "height", s->p.ramp.height, U_M);
        num(&d, "start", s->p.ramp.start, U_M);
        num(&d, "slope", s->p.ramp.slope, U_NONE);
        num(&d, "direction", s->p.ramp.direction, U_RAD);
        break;
    case RT_ROAD_ROOF:
        num(&d, "height", s->p.roof.height, U_M);
        num(&d, "start", s->p.roof.start, U_M);
        num(&d, "length", s->p.roof.length, U_M);
        num(&d, "direction", s->p.roof.direction, U_RAD);
        break;
    case RT_ROAD_SINE:
        num(&d, "amplitude", s->p.sine.amplitude, U_M);
        num(&d, "wave_length", s->p.sine.wavelength, U_M);
        num(&d, "start", s->p.sine.start, U_M);
        num(&d, "length", s->p.sine.length, U_M);
        num(&d, "phase", s->p.sine.phase, U_RAD);
        num(&d, "direction", s->p.sine.direction, U_RAD);
        break;
    case RT_ROAD_SINE_SWEEP:
        num(&d, "start", s->p.sweep.start, U_M);
        num(&d, "end", s->p.sweep.start + s->p.sweep.length, U_M);
        num(&d, "amplitude_at_start", s->p.sweep.amp_start, U_M);
        num(&d, "amplitude_at_end", s->p.sweep.amp_end, U_M);
        num(&d, "wave_length_at_start", s->p.sweep.wl_start, U_M);
        num(&d, "wave_length_at_end", s->p.sweep.wl_end, U_M);
        str(&d, "sweep_type", s->p.sweep.logarithmic ? "LOGARITHMIC" : "LINEAR");
        num(&d, "direction", s->p.sweep.direction, U_RAD);
        break;
    case RT_ROAD_POLYLINE:
        integer(&d, "points", s->poly_n);
        num(&d, "track_width", s->poly_w, U_M);
        break;
    case RT_ROAD_GRID:
        grid_stats(&d, s->grid);
        num(&d, "grid_mu", s->grid->mu, U_NONE);
        break;
    case RT_ROAD_ISO8608: {
        const rt_iso8608 *p = &s->iso;
        char cls[2] = {p->road_class, 0};
        if (p->gd_n0 > 0.0) str(&d, "class", "(G_d(n0) given)");
        else str(&d, "class", cls);
        num(&d, "gd_n0", p->gd_n0 > 0.0 ? p->gd_n0 : rt_iso8608_class_gd(p->road_class), U_M3);
        num(&d, "waviness", p->waviness, U_NONE);
        integer(&d, "seed", (long)p->seed);
        num(&d, "length", p->length, U_M);
        num(&d, "n_min", p->n_min, U_CPM);
        num(&d, "n_max", p->n_max, U_CPM);
        num(&d, "fade_length", p->fade, U_M);
        if (p->mode == RT_ISO_TWO_TRACK) {
            str(&d, "mode", "TWO_TRACK");
            num(&d, "track_width", p->track_width, U_M);
            str(&d, "coherence", p->coherence == RT_COH_AMMON ? "AMMON" : p->coherence == RT_COH_NONE ? "NONE" : "FULL");
            if (p->coherence == RT_COH_AMMON) {
                num(&d, "coherence_omega_p", p->coh_omega_p, U_RPM);
                num(&d, "coherence_p", p->coh_p, U_NONE);
                num(&d, "coherence_a", p->coh_a, U_NONE);
                num(&d, "coherence_w", p->coh_w, U_NONE);
            }
            num(&d, "rms_left", s->iso_rms[0], U_M);
            num(&d, "rms_right", s->iso_rms[1], U_M);
        } else {
            str(&d, "mode", "GRID");
            num(&d, "width", p->width, U_M);
            num(&d, "lateral_period", p->lateral_period > 0.0 ? p->lateral_period : fmax(2.0 * p->width, 8.0), U_M);
            num(&d, "rms", s->iso_rms[0], U_M);
        }
        grid_stats(&d, s->grid);
        break;
    }
    case RT_ROAD_DRUM: {
        const rt_drum *p = &s->drum;
        num(&d, "radius", p->radius, U_M);
        str(&d, "side", p->inner ? "INNER (tyre inside the drum)" : "OUTER (tyre on the drum)");
        num(&d, "x_coord_drum_center", p->centre_x, U_M);
        integer(&d, "number_cleats", p->n_cleats);
        if (p->n_cleats > 0) {
            plank_params(&d, &p->cleat, "cleat_");
            num(&d, "cleat_starting_angle", p->cleat_angle, U_RAD);
        }
        if (p->n_tv > 0) {
            integer(&d, "tv_rows", p->n_tv);
        } else {
            num(&d, "v", p->speed, U_MPS);
            num(&d, "acceleration_time", p->accel_time, U_S);
        }
        break;
    }
    case RT_ROAD_FUNCTION:
        num(&d, "gradient_step", s->fn_step, U_M);
        break;
    case RT_ROAD_CRG:
        if (json) {
            rt_buf_printf(out, ", \"crg\": {");
            rt_crg_describe_json(s->crg, out);
            rt_buf_printf(out, "}");
        } else {
            /* people get the grid facts; the full header is in the JSON form */
            double ub, ue, vmin, vmax, du;
            long nu, nv;
            rt_crg_extents(s->crg, &ub, &ue, &vmin, &vmax);
            rt_crg_grid_size(s->crg, &nu, &nv, &du);
            num(&d, "u_begin", ub, U_M);
            num(&d, "u_end", ue, U_M);
            num(&d, "v_min", vmin, U_M);
            num(&d, "v_max", vmax, U_M);
            integer(&d, "n_u", nu);
            integer(&d, "n_v", nv);
            num(&d, "du", du, U_M);
        }
        break;
    }
    if (json) rt_buf_printf(out, "}\n");
    return out->oom ? ROTYRE_E_NOMEM : ROTYRE_OK;
}
