/* The tyre handle: load, derive, describe. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tyre_internal.h"

rotyre_tyre *rotyre_tyre_new(void)
{
    rotyre_tyre *t = calloc(1, sizeof *t);
    if (t) rt_object_init(&t->obj);
    return t;
}

void rotyre_tyre_free(rotyre_tyre *t)
{
    if (!t) return;
    rt_cross_section_free(&t->cs);
    free(t->store.curve_d), free(t->store.curve_F), free(t->store.foot_x), free(t->store.foot_y), free(t->store.foot_p);
    free(t->modes_store);
    free(t->shapes_store);
    rt_object_fini(&t->obj);
    free(t);
}

int rt_tyre_derive(const rt_tyre_params *p, rt_cross_section *cs, rt_tyre_derived *d, rt_err *e)
{
    memset(d, 0, sizeof *d);
    int st = rt_cross_section_build(p, cs, e);
    if (st) return st;
    for (int z = 0; z < RT_NZONES; ++z) rt_laminate_build(p, (rt_zone)z, &d->lam[z]);
    const int nl = cs->nl;
    for (int j = 0; j + 1 < nl; ++j) {
        const double ds = cs->s[j + 1] - cs->s[j];
        const double rbar = 0.5 * (cs->r[j] + cs->r[j + 1]);
        const double area = 2.0 * M_PI * rbar * ds;
        const int z = cs->zone[j];
        /* tread rubber over the part of the interval inside the tread band */
        const double a = fmax(cs->s[j], cs->tread_s0), b = fmin(cs->s[j + 1], cs->tread_s1);
        const double tread_area = b > a ? 2.0 * M_PI * rbar * (b - a) : 0.0;
        const double mt = tread_area * p->tread_rubber_thickness * p->rubber_density;
        const double ms = area * d->lam[z].mass_per_area;
        d->zone_area[z] += area;
        d->zone_mass[z] += ms;
        d->tread_mass += mt;
        /* lumped: half of the interval to each end node; bead rows (j = 0, nl-1) sit on the rim */
        double free_share = 1.0;
        if (j == 0 || j + 1 == nl - 1) free_share = 0.5;
        if (nl == 2) free_share = 0.0;
        d->free_mass += free_share * (ms + mt);
        if (z == RT_ZONE_CROWN || z == RT_ZONE_SHOULDER) d->belt_mass += ms + mt;
        /* radius of the tread mass: outside the shell by half the tread rubber */
        const double rt = rbar + p->tread_thickness - 0.5 * p->tread_rubber_thickness;
        d->iyy += ms * rbar * rbar + mt * rt * rt;
    }
    d->total_mass = d->tread_mass;
    for (int z = 0; z < RT_NZONES; ++z) d->total_mass += d->zone_mass[z];
    d->nl = nl;
    d->nodes = p->nc * nl;
    d->free_nodes = p->nc * (nl - 2);
    d->dof = 3 * d->free_nodes;
    return ROTYRE_OK;
}

int rt_tyre_rederive(rotyre_tyre *t)
{
    rt_cross_section cs = {0};
    rt_tyre_derived *d = malloc(sizeof *d);
    if (!d) return rt_err_set(&t->obj.err, ROTYRE_E_NOMEM, "tyre: out of memory");
    const int st = rt_tyre_derive(&t->p, &cs, d, &t->obj.err);
    if (!st) {
        rt_cross_section_free(&t->cs);
        t->cs = cs;
        t->d = *d;
    }
    free(d);
    return st;
}

int rotyre_tyre_load(rotyre_tyre *t, const char *path)
{
    if (!t) return ROTYRE_E_ARG;
    if (!path) return rt_err_set(&t->obj.err, ROTYRE_E_ARG, "rotyre_tyre_load: NULL path");
    rt_tyre_params *p = malloc(sizeof *p);
    rt_tyre_derived *d = malloc(sizeof *d);
    rt_buf warn;
    rt_buf_init(&warn);
    int st = (!p || !d) ? rt_err_set(&t->obj.err, ROTYRE_E_NOMEM, "%s: out of memory", path) : ROTYRE_OK;
    if (!st) st = rt_tyre_params_read(path, p, &warn, &t->obj.err);
    if (!st && warn.oom) st = rt_err_set(&t->obj.err, ROTYRE_E_NOMEM, "%s: out of memory for the warnings", path);
    rt_cross_section cs = {0};
    if (!st) {
        st = rt_tyre_derive(p, &cs, d, &t->obj.err);
        if (st) rt_err_prefix(&t->obj.err, st, "%s", path);
    }
    if (!st) {
        /* commit only now: a failed load leaves the previous tyre intact */
        rt_cross_section_free(&t->cs);
        t->p = *p;
        t->cs = cs;
        t->d = *d;
        t->loaded = 1;
        rt_buf_free(&t->obj.warnings);
        t->obj.warnings = warn;
        rt_err_clear(&t->obj.err);
        st = warn.len ? ROTYRE_WARNING : ROTYRE_OK;
    } else {
        rt_buf_free(&warn);
    }
    free(p);
    free(d);
    return st;
}

static void json_sym3(rt_buf *b, const char *name, const double M[9])
{
    rt_buf_printf(b, "\"%s\": [[", name);
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            rt_buf_json_number(b, M[3 * r + c]);
            if (c < 2) rt_buf_printf(b, ", ");
        }
        rt_buf_printf(b, r < 2 ? "], [" : "]]");
    }
}

static void describe_json(const rotyre_tyre *t, rt_buf *b)
{
    const rt_tyre_params *p = &t->p;
    const rt_tyre_derived *d = &t->d;
    rt_buf_printf(b, "{\n  \"source\": ");
    rt_buf_json_string(b, p->source);
    rt_buf_printf(b, ",\n  \"model\": \"%s\",\n  \"road_source\": \"%s\",\n  \"units\": \"SI (m, N, kg, s, rad, Pa)\",\n",
                  p->model == RT_MODEL_SHELL ? "SHELL" : p->model == RT_MODEL_FAST ? "FAST" : "LINEAR",
                  p->road_source == RT_ROAD_SOURCE_HOST ? "HOST" : "FILE");
    rt_buf_printf(b, "  \"linear_model_file\": ");
    rt_buf_json_string(b, p->linear_model_file);
    rt_buf_printf(b, ",\n  \"linear_load_N\": ");
    rt_buf_json_number(b, p->linear_load > 0 ? p->linear_load : p->nominal_load);
    rt_buf_printf(b, ",\n  \"linear_speed_mps\": ");
    rt_buf_json_number(b, p->linear_speed);
    rt_buf_printf(b, ",\n  \"fast_load_N\": ");
    rt_buf_json_number(b, p->fast_load > 0 ? p->fast_load : p->nominal_load);
    rt_buf_printf(b, ",\n  \"fast_speed_mps\": ");
    rt_buf_json_number(b, p->fast_speed);
    rt_buf_printf(b, ",\n  \"fast_time_step_s\": ");
    rt_buf_json_number(b, p->fast_time_step);
    rt_buf_printf(b, ",\n  \"fast_transport_shapes\": %d", p->fast_transport_shapes);
    rt_buf_printf(b, ",\n  \"fast_cache_dir\": ");
    rt_buf_json_string(b, p->fast_cache_dir);
    rt_buf_printf(b, ",\n  \"linear_time_step_s\": ");
    rt_buf_json_number(b, p->linear_time_step);
    rt_buf_printf(b, ",\n  \"linear_integrator\": \"%s\"", p->linear_modal ? "MODAL" : "IMPLICIT");
    rt_buf_printf(b, ",\n");
    rt_buf_printf(b, "  \"parameters\": {\n");
#define NUM(key, v)                        \
    do {                                   \
        rt_buf_printf(b, "    \"%s\": ", key); \
        rt_buf_json_number(b, v);          \
        rt_buf_printf(b, ",\n");           \
    } while (0)
    NUM("unloaded_radius_m", p->unloaded_radius);
    NUM("width_m", p->width);
    NUM("aspect_ratio", p->aspect_ratio);
    NUM("rim_radius_m", p->rim_radius);
    NUM("rim_width_m", p->rim_width);
    NUM("inflation_pressure_Pa", p->inflation_pressure);
    NUM("nominal_pressure_Pa", p->nominal_pressure);
    NUM("nominal_load_N", p->nominal_load);
    NUM("bead_radius_m", p->bead_radius);
    NUM("bead_width_m", p->bead_width);
    NUM("max_width_m", p->max_width);
    NUM("max_width_radius_m", p->max_width_radius);
    NUM("belt_width_m", p->belt_width);
    NUM("crown_radius_m", p->crown_radius);
    NUM("tread_thickness_m", p->tread_thickness);
    NUM("rubber_modulus_Pa", p->rubber_modulus);
    NUM("rubber_density_kg_per_m3", p->rubber_density);
    NUM("tread_width_m", p->tread_width);
    NUM("tread_normal_stiffness_N_per_m3", p->tread_normal_stiffness);
    NUM("tread_shear_stiffness_N_per_m3", p->tread_shear_stiffness);
    NUM("mu_static", p->mu_static);
    NUM("mu_sliding", p->mu_sliding);
    NUM("stribeck_velocity_m_per_s", p->stribeck_velocity);
    NUM("gas_polytropic_index", p->gas_polytropic_index);
    NUM("ambient_pressure_Pa", p->ambient_pressure);
    NUM("cavity_acoustics", p->cavity_acoustics);
    NUM("cavity_sound_speed_m_per_s", p->cavity_sound_speed);
    NUM("cavity_damping_ratio", p->cavity_damping_ratio);
    NUM("membrane_damping_time_s", p->membrane_damping_time);
    NUM("bending_damping_time_s", p->bending_damping_time);
    NUM("inner_friction_ratio", p->inner_friction_ratio);
    NUM("rubber_relaxation_time_1_s", p->rubber_relaxation_time[0]);
    NUM("rubber_relaxation_ratio_1", p->rubber_relaxation_ratio[0]);
    NUM("rubber_relaxation_time_2_s", p->rubber_relaxation_time[1]);
    NUM("rubber_relaxation_ratio_2", p->rubber_relaxation_ratio[1]);
    NUM("rubber_relaxation_time_3_s", p->rubber_relaxation_time[2]);
    NUM("rubber_relaxation_ratio_3", p->rubber_relaxation_ratio[2]);
    NUM("rim_mass_kg", p->rim_mass);
    NUM("rim_iyy_kg_m2", p->rim_inertia);
    NUM("rtol", p->rtol);
    rt_buf_printf(b, "    \"nc\": %d, \"nl_bead\": %d, \"nl_sidewall\": %d, \"nl_shoulder\": %d, \"nl_crown\": %d,\n",
                  p->nc, p->nl_bead, p->nl_sidewall, p->nl_shoulder, p->nl_crown);
    rt_buf_printf(b, "    \"tread_sub_c\": %d, \"tread_sub_l\": %d,\n", p->tread_sub_c, p->tread_sub_l);
    rt_buf_printf(b, "    \"plies\": [");
    for (int i = 0; i < p->nplies; ++i) {
        const rt_ply *ply = &p->ply[i];
        rt_buf_printf(b, "%s\n      {\"name\": ", i ? "," : "");
        rt_buf_json_string(b, ply->name);
        rt_buf_printf(b, ", \"zones\": [");
        int first = 1;
        for (int z = 0; z < RT_NZONES; ++z)
            if (ply->zone_mask & (1u << z)) {
                rt_buf_printf(b, "%s\"%s\"", first ? "" : ", ", RT_ZONE_NAMES[z]);
                first = 0;
            }
        rt_buf_printf(b, "], \"cord_modulus_Pa\": ");
        rt_buf_json_number(b, ply->cord_modulus);
        rt_buf_printf(b, ", \"cord_angle_deg\": ");
        rt_buf_json_number(b, ply->cord_angle * 180.0 / M_PI);
        rt_buf_printf(b, ", \"thickness_m\": ");
        rt_buf_json_number(b, ply->thickness);
        rt_buf_printf(b, ", \"cord_volume_fraction\": ");
        rt_buf_json_number(b, ply->cord_volume_fraction);
        rt_buf_printf(b, ", \"cord_compression_ratio\": ");
        rt_buf_json_number(b, ply->cord_compression_ratio);
        rt_buf_printf(b, "}");
    }
    rt_buf_printf(b, "\n    ]\n  },\n  \"derived\": {\n");
    NUM("tyre_mass_kg", d->total_mass);
    NUM("tread_mass_kg", d->tread_mass);
    NUM("belt_mass_kg", d->belt_mass);
    NUM("free_node_mass_kg", d->free_mass);
    NUM("tyre_iyy_kg_m2", d->iyy);
    NUM("meridian_length_m", t->cs.length);
    NUM("mid_surface_max_width_m", 2.0 * t->cs.max_half_width);
    rt_buf_printf(b, "    \"mesh\": {\"nc\": %d, \"nl\": %d, \"nodes\": %d, \"free_nodes\": %d, \"structural_dof\": %d},\n",
                  p->nc, d->nl, d->nodes, d->free_nodes, d->dof);
    rt_buf_printf(b, "    \"zones\": {");
    for (int z = 0; z < RT_NZONES; ++z) {
        const rt_laminate *L = &d->lam[z];
        rt_buf_printf(b, "%s\n      \"%s\": {\"arc_length_m\": ", z ? "," : "", RT_ZONE_NAMES[z]);
        rt_buf_json_number(b, t->cs.zone_length[z]);
        rt_buf_printf(b, ", \"area_m2\": ");
        rt_buf_json_number(b, d->zone_area[z]);
        rt_buf_printf(b, ", \"mass_kg\": ");
        rt_buf_json_number(b, d->zone_mass[z]);
        rt_buf_printf(b, ", \"thickness_m\": ");
        rt_buf_json_number(b, L->thickness);
        rt_buf_printf(b, ", \"mass_per_area_kg_per_m2\": ");
        rt_buf_json_number(b, L->mass_per_area);
        rt_buf_printf(b, ",\n        ");
        json_sym3(b, "A_N_per_m", L->A);
        rt_buf_printf(b, ",\n        ");
        json_sym3(b, "B_N", L->B);
        rt_buf_printf(b, ",\n        ");
        json_sym3(b, "D_N_m", L->D);
        rt_buf_printf(b, ",\n        ");
        json_sym3(b, "D_neutral_N_m", L->Dn);
        rt_buf_printf(b, "}");
    }
    rt_buf_printf(b, "\n    }\n  }\n}\n");
#undef NUM
}

static void describe_text(const rotyre_tyre *t, rt_buf *b)
{
    const rt_tyre_params *p = &t->p;
    const rt_tyre_derived *d = &t->d;
    rt_buf_printf(b, "tyre property file  %s\nmodel               %s\n\n", p->source,
                  p->model == RT_MODEL_SHELL  ? "SHELL (nonlinear structural shell)"
                  : p->model == RT_MODEL_FAST ? "FAST (reduced shell, nonlinear contact)"
                                              : "LINEAR (linearised model)");
    rt_buf_printf(b, "%-28s %14s  %s\n", "parameter", "value", "unit");
#define ROW(name, v, unit) rt_buf_printf(b, "%-28s %14.6g  %s\n", name, (double)(v), unit)
    ROW("unloaded radius", p->unloaded_radius, "m");
    ROW("section width", p->width, "m");
    ROW("aspect ratio", p->aspect_ratio, "-");
    ROW("rim radius", p->rim_radius, "m");
    ROW("rim width", p->rim_width, "m");
    ROW("inflation pressure", p->inflation_pressure, "Pa");
    ROW("nominal load", p->nominal_load, "N");
    ROW("belt width", p->belt_width, "m");
    ROW("tread width", p->tread_width, "m");
    ROW("tread thickness", p->tread_thickness, "m");
    ROW("rubber modulus", p->rubber_modulus, "Pa");
    ROW("tread normal stiffness", p->tread_normal_stiffness, "N/m^3");
    ROW("tread shear stiffness", p->tread_shear_stiffness, "N/m^3");
    ROW("friction static/sliding", p->mu_static, "-");
    ROW("", p->mu_sliding, "-");
    ROW("rim mass", p->rim_mass, "kg");
    ROW("rim Iyy", p->rim_inertia, "kg m^2");
    rt_buf_printf(b, "\nplies (inside to outside)\n%-14s %-30s %10s %8s %9s %6s\n", "name", "zones", "E_cord[Pa]",
                  "angle[deg]", "t[mm]", "Vf");
    for (int i = 0; i < p->nplies; ++i) {
        const rt_ply *ply = &p->ply[i];
        char zl[64] = "";
        for (int z = 0; z < RT_NZONES; ++z)
            if (ply->zone_mask & (1u << z)) {
                strcat(zl, RT_ZONE_NAMES[z]);
                strcat(zl, " ");
            }
        rt_buf_printf(b, "%-14s %-30s %10.3g %8.1f %9.3f %6.2f\n", ply->name, zl, ply->cord_modulus,
                      ply->cord_angle * 180 / M_PI, ply->thickness * 1e3, ply->cord_volume_fraction);
    }
    rt_buf_printf(b, "\nderived shell properties per zone\n%-9s %8s %8s %9s %10s %10s %10s %10s %10s %10s\n", "zone",
                  "arc[mm]", "t[mm]", "mass[kg]", "A11[N/m]", "A22[N/m]", "A12[N/m]", "A66[N/m]", "D11[Nm]",
                  "D22[Nm]");
    for (int z = 0; z < RT_NZONES; ++z) {
        const rt_laminate *L = &d->lam[z];
        rt_buf_printf(b, "%-9s %8.1f %8.2f %9.3f %10.4g %10.4g %10.4g %10.4g %10.4g %10.4g\n", RT_ZONE_NAMES[z],
                      t->cs.zone_length[z] * 1e3, L->thickness * 1e3, d->zone_mass[z], L->A[0], L->A[4], L->A[1],
                      L->A[8], L->D[0], L->D[4]);
    }
    /* the coupling the shell drops (docs/theory.md §2, issue 23) and the bending stiffness about
       the neutral surface it implies */
    rt_buf_printf(b, "\nmembrane-bending coupling and neutral-surface bending (reported; the shell uses D)\n"
                     "%-9s %10s %10s %10s %10s %10s %10s %10s\n",
                  "zone", "B11[N]", "B22[N]", "B12[N]", "D*11[Nm]", "D*22[Nm]", "D11/D*11", "D22/D*22");
    for (int z = 0; z < RT_NZONES; ++z) {
        const rt_laminate *L = &d->lam[z];
        rt_buf_printf(b, "%-9s %10.4g %10.4g %10.4g %10.4g %10.4g %10.3g %10.3g\n", RT_ZONE_NAMES[z], L->B[0], L->B[4],
                      L->B[1], L->Dn[0], L->Dn[4], L->D[0] / L->Dn[0], L->D[4] / L->Dn[4]);
    }
    /* the rubber part, Er dA/dEr, which the Maxwell branches relax (docs/theory.md §5c) */
    rt_buf_printf(b, "\nrubber part of the laminate (Er dA/dEr: what the rubber's Maxwell branches relax)\n"
                     "%-9s %10s %10s %10s %10s %10s %10s\n",
                  "zone", "Ar11[N/m]", "Ar22[N/m]", "Ar12[N/m]", "Ar66[N/m]", "Dr11[Nm]", "Dr22[Nm]");
    for (int z = 0; z < RT_NZONES; ++z) {
        const rt_laminate *L = &d->lam[z];
        rt_buf_printf(b, "%-9s %10.4g %10.4g %10.4g %10.4g %10.4g %10.4g\n", RT_ZONE_NAMES[z], L->Ar[0], L->Ar[4],
                      L->Ar[1], L->Ar[8], L->Dr[0], L->Dr[4]);
    }
    int nmw = 0;
    for (int k = 0; k < RT_MAX_MAXWELL; ++k)
        if (p->rubber_relaxation_time[k] > 0 && p->rubber_relaxation_ratio[k] > 0) {
            if (!nmw++) rt_buf_printf(b, "rubber Maxwell branches: ");
            rt_buf_printf(b, "%stau %.4g s (%.4g Hz), g %.3g", nmw > 1 ? "; " : "", p->rubber_relaxation_time[k],
                          1.0 / (2 * M_PI * p->rubber_relaxation_time[k]), p->rubber_relaxation_ratio[k]);
        }
    rt_buf_printf(b, nmw ? "\n" : "rubber Maxwell branches: none\n");
    /* the gas: its law and the cavity's air (docs/theory.md §10.1-§10.3) */
    if (p->cavity_acoustics)
        rt_buf_printf(b, "gas: the cavity's air as an annular duct (%d slices), sound speed %.4g m/s, first mode's damping "
                         "ratio %.3g; gas law (p + %.6g Pa) V^%.3g constant\n",
                      p->nc, p->cavity_sound_speed, p->cavity_damping_ratio, p->ambient_pressure, p->gas_polytropic_index);
    else if (p->gas_law)
        rt_buf_printf(b, "gas: gas law (p + %.6g Pa) V^%.3g constant, one pressure\n", p->ambient_pressure,
                      p->gas_polytropic_index);
    else
        rt_buf_printf(b, "gas: the inflation pressure held (GAS_LAW 0, ACOUSTICS 0)\n");
    rt_buf_printf(b, "\n");
    ROW("tyre mass", d->total_mass, "kg");
    ROW("  of which tread rubber", d->tread_mass, "kg");
    ROW("  belt (crown+shoulder)", d->belt_mass, "kg");
    ROW("tyre Iyy", d->iyy, "kg m^2");
    ROW("meridian length", t->cs.length, "m");
    rt_buf_printf(b, "%-28s %14s  nc %d x nl %d = %d nodes, %d free, %d structural DOF\n", "mesh", "", p->nc, d->nl,
                  d->nodes, d->free_nodes, d->dof);
#undef ROW
}

long rotyre_tyre_describe_json(const rotyre_tyre *t, char *buf, size_t size)
{
    if (!t) return ROTYRE_E_ARG;
    if (!t->loaded) return ROTYRE_E_STATE;
    rt_buf b;
    rt_buf_init(&b);
    describe_json(t, &b);
    long n = rt_buf_export(&b, buf, size);
    rt_buf_free(&b);
    return n;
}

long rotyre_tyre_describe_text(const rotyre_tyre *t, char *buf, size_t size)
{
    if (!t) return ROTYRE_E_ARG;
    if (!t->loaded) return ROTYRE_E_STATE;
    rt_buf b;
    rt_buf_init(&b);
    describe_text(t, &b);
    long n = rt_buf_export(&b, buf, size);
    rt_buf_free(&b);
    return n;
}
