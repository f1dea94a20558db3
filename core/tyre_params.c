/* .tir reader for the shell tyre: a table of keys (block, name, dimension, range) -> fields. */
#include "tyre_params.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "rotyre/rotyre.h"
#include "teim.h"

const char *const RT_ZONE_NAMES[RT_NZONES] = {"BEAD", "SIDEWALL", "SHOULDER", "CROWN"};

static const char *const KNOWN_BLOCKS[] = {"MODEL", "DIMENSION", "OPERATING_CONDITIONS", "VERTICAL",
                                           "CROSS_SECTION", "RUBBER", "PLIES", "ZONES", "TREAD",
                                           "FRICTION", "DAMPING", "RIM", "DISCRETISATION", "SOLVER",
                                           "LINEARISATION", "CAVITY", "FAST", NULL};

#define REQ 1
#define OPT 0
#define F(field) offsetof(rt_tyre_params, field)

typedef struct real_key {
    const char *block, *key;
    rt_dim dim;
    int required;
    double def, lo, hi;
    size_t off;
} real_key;

/* Ranges are physical plausibility limits for road-vehicle tyres, not calibration targets:
 * they catch typos (a modulus in MPa written as Pa, a negative thickness) without
 * forbidding unusual tyres. */
static const real_key REAL_KEYS[] = {
    {"DIMENSION", "UNLOADED_RADIUS", RT_LENGTH, REQ, 0, 0.1, 2.0, F(unloaded_radius)},
    {"DIMENSION", "WIDTH", RT_LENGTH, REQ, 0, 0.03, 1.5, F(width)},
    {"DIMENSION", "ASPECT_RATIO", RT_DIMLESS, REQ, 0, 0.1, 1.5, F(aspect_ratio)},
    {"DIMENSION", "RIM_RADIUS", RT_LENGTH, REQ, 0, 0.05, 1.5, F(rim_radius)},
    {"DIMENSION", "RIM_WIDTH", RT_LENGTH, REQ, 0, 0.02, 1.5, F(rim_width)},
    {"OPERATING_CONDITIONS", "INFLPRES", RT_PRESSURE, REQ, 0, 2e4, 1.5e6, F(inflation_pressure)},
    {"OPERATING_CONDITIONS", "NOMPRES", RT_PRESSURE, OPT, -1, 2e4, 1.5e6, F(nominal_pressure)},
    {"OPERATING_CONDITIONS", "GAS_POLYTROPIC_INDEX", RT_DIMLESS, OPT, 1.4, 1.0, 1.67, F(gas_polytropic_index)},
    {"OPERATING_CONDITIONS", "AMBIENT_PRESSURE", RT_PRESSURE, OPT, 101325.0, 1e4, 2e5, F(ambient_pressure)},
    {"CAVITY", "SOUND_SPEED", RT_VELOCITY, OPT, 343.2, 150.0, 600.0, F(cavity_sound_speed)},
    {"CAVITY", "DAMPING_RATIO", RT_DIMLESS, OPT, 0.01, 1e-4, 0.3, F(cavity_damping_ratio)},
    {"VERTICAL", "FNOMIN", RT_FORCE, REQ, 0, 10.0, 2e5, F(nominal_load)},
    {"CROSS_SECTION", "BEAD_RADIUS", RT_LENGTH, REQ, 0, 0.05, 1.6, F(bead_radius)},
    {"CROSS_SECTION", "BEAD_WIDTH", RT_LENGTH, REQ, 0, 0.02, 1.5, F(bead_width)},
    {"CROSS_SECTION", "BEAD_ANGLE", RT_ANGLE, OPT, 0.35, -1.2, 1.2, F(bead_angle)},
    {"CROSS_SECTION", "MAX_WIDTH", RT_LENGTH, REQ, 0, 0.03, 1.5, F(max_width)},
    {"CROSS_SECTION", "MAX_WIDTH_RADIUS", RT_LENGTH, REQ, 0, 0.05, 2.0, F(max_width_radius)},
    {"CROSS_SECTION", "BELT_WIDTH", RT_LENGTH, REQ, 0, 0.02, 1.5, F(belt_width)},
    {"CROSS_SECTION", "CROWN_RADIUS", RT_LENGTH, REQ, 0, 0.05, 100.0, F(crown_radius)},
    {"CROSS_SECTION", "TREAD_THICKNESS", RT_LENGTH, REQ, 0, 0.001, 0.1, F(tread_thickness)},
    {"CROSS_SECTION", "BEAD_ZONE_LENGTH", RT_LENGTH, REQ, 0, 0.001, 0.5, F(bead_zone_length)},
    {"CROSS_SECTION", "SHOULDER_ZONE_LENGTH", RT_LENGTH, REQ, 0, 0.001, 0.5, F(shoulder_zone_length)},
    {"CROSS_SECTION", "HERMITE_TENSION", RT_DIMLESS, OPT, 1.0, 0.2, 3.0, F(hermite_tension)},
    {"RUBBER", "MODULUS", RT_PRESSURE, REQ, 0, 1e5, 1e9, F(rubber_modulus)},
    {"RUBBER", "POISSON", RT_DIMLESS, OPT, 0.45, 0.0, 0.4999, F(rubber_poisson)},
    {"RUBBER", "DENSITY", RT_DENSITY, REQ, 0, 500, 3000, F(rubber_density)},
    {"TREAD", "WIDTH", RT_LENGTH, REQ, 0, 0.02, 1.5, F(tread_width)},
    {"TREAD", "RUBBER_THICKNESS", RT_LENGTH, REQ, 0, 0.0, 0.1, F(tread_rubber_thickness)},
    {"TREAD", "NORMAL_STIFFNESS", RT_DIM(-3, 1, 0, 0, 0), REQ, 0, 1e6, 1e13, F(tread_normal_stiffness)},
    {"TREAD", "NORMAL_DAMPING", RT_DIM(-1, 0, 0, 1, 0), OPT, 0, 0, 100, F(tread_normal_damping)},
    {"TREAD", "SHEAR_STIFFNESS", RT_DIM(-3, 1, 0, 0, 0), REQ, 0, 1e5, 1e13, F(tread_shear_stiffness)},
    {"TREAD", "SHEAR_DAMPING", RT_DIM(-3, 1, 0, 1, 0), OPT, 0, 0, 1e10, F(tread_shear_damping)},
    {"TREAD", "CONTACT_SMOOTHING", RT_LENGTH, OPT, 2e-4, 1e-7, 0.01, F(contact_smoothing)},
    {"FRICTION", "MU_STATIC", RT_DIMLESS, REQ, 0, 0.0, 5.0, F(mu_static)},
    {"FRICTION", "MU_SLIDING", RT_DIMLESS, REQ, 0, 0.0, 5.0, F(mu_sliding)},
    {"FRICTION", "STRIBECK_VELOCITY", RT_VELOCITY, OPT, 1.0, 1e-4, 100, F(stribeck_velocity)},
    {"FRICTION", "VISCOUS", RT_DIM(-1, 0, 0, 1, 0), OPT, 0.0, 0.0, 10.0, F(friction_viscous)},
    {"FRICTION", "SLIP_VELOCITY_SMOOTHING", RT_VELOCITY, OPT, 1e-3, 1e-6, 1.0, F(slip_velocity_smoothing)},
    {"DAMPING", "MEMBRANE_DAMPING_TIME", RT_TIME, OPT, 0, 0, 0.1, F(membrane_damping_time)},
    {"DAMPING", "BENDING_DAMPING_TIME", RT_TIME, OPT, 0, 0, 0.1, F(bending_damping_time)},
    {"DAMPING", "INNER_FRICTION_RATIO", RT_DIMLESS, OPT, 0, 0, 10.0, F(inner_friction_ratio)},
    {"DAMPING", "INNER_FRICTION_STRAIN", RT_DIMLESS, OPT, 1e-3, 1e-7, 0.1, F(inner_friction_strain)},
    {"DAMPING", "RUBBER_RELAXATION_TIME_1", RT_TIME, OPT, 0, 0, 10.0, F(rubber_relaxation_time[0])},
    {"DAMPING", "RUBBER_RELAXATION_RATIO_1", RT_DIMLESS, OPT, 0, 0, 100.0, F(rubber_relaxation_ratio[0])},
    {"DAMPING", "RUBBER_RELAXATION_TIME_2", RT_TIME, OPT, 0, 0, 10.0, F(rubber_relaxation_time[1])},
    {"DAMPING", "RUBBER_RELAXATION_RATIO_2", RT_DIMLESS, OPT, 0, 0, 100.0, F(rubber_relaxation_ratio[1])},
    {"DAMPING", "RUBBER_RELAXATION_TIME_3", RT_TIME, OPT, 0, 0, 10.0, F(rubber_relaxation_time[2])},
    {"DAMPING", "RUBBER_RELAXATION_RATIO_3", RT_DIMLESS, OPT, 0, 0, 100.0, F(rubber_relaxation_ratio[2])},
    {"RIM", "MASS", RT_MASS, REQ, 0, 0.1, 500, F(rim_mass)},
    {"RIM", "IYY", RT_INERTIA, REQ, 0, 1e-4, 500, F(rim_inertia)},
    {"DISCRETISATION", "GRID_PHASE", RT_DIMLESS, OPT, 0.0, 0.0, 1.0, F(grid_phase)},
    {"SOLVER", "RTOL", RT_DIMLESS, OPT, 1e-4, 1e-12, 0.1, F(rtol)},
    {"SOLVER", "ATOL_POSITION", RT_LENGTH, OPT, 1e-7, 1e-15, 1e-2, F(atol_position)},
    {"SOLVER", "ATOL_VELOCITY", RT_VELOCITY, OPT, 1e-4, 1e-15, 10.0, F(atol_velocity)},
    {"SOLVER", "MAX_STEP", RT_TIME, OPT, 0, 0, 1.0, F(max_step)},
    {"LINEARISATION", "PATCH_LENGTH", RT_LENGTH, OPT, 0.2, 0.01, 2.0, F(patch_length)},
    {"LINEARISATION", "PATCH_WIDTH", RT_LENGTH, OPT, 0.16, 0.01, 2.0, F(patch_width)},
    {"LINEARISATION", "FD_REL_STEP", RT_DIMLESS, OPT, 1e-6, 1e-12, 1e-2, F(fd_rel_step)},
    {"LINEARISATION", "LOAD", RT_FORCE, OPT, 0.0, 0.0, 2e5, F(linear_load)},
    {"LINEARISATION", "SPEED", RT_VELOCITY, OPT, -1.0, -1.0, 200.0, F(linear_speed)},
    {"LINEARISATION", "TIME_STEP", RT_TIME, OPT, 1e-4, 1e-6, 1e-2, F(linear_time_step)},
    {"FAST", "LOAD", RT_FORCE, OPT, 0.0, 0.0, 2e5, F(fast_load)},
    {"FAST", "SPEED", RT_VELOCITY, OPT, -1.0, -1.0, 200.0, F(fast_speed)},
    {"FAST", "TIME_STEP", RT_TIME, OPT, 1e-4, 1e-6, 1e-3, F(fast_time_step)},
};

typedef struct int_key {
    const char *block, *key;
    int required, def, lo, hi;
    size_t off;
} int_key;

static const int_key INT_KEYS[] = {
    {"MODEL", "USE_MODE", OPT, 1, 0, 999999, F(use_mode)},
    {"MODEL", "MEMBRANE_BENDING_COUPLING", OPT, 0, 0, 1, F(membrane_bending_coupling)},
    {"OPERATING_CONDITIONS", "GAS_LAW", OPT, 0, 0, 1, F(gas_law)},
    {"CAVITY", "ACOUSTICS", OPT, 0, 0, 1, F(cavity_acoustics)},
    {"DISCRETISATION", "NC", REQ, 0, 12, 2000, F(nc)},
    {"DISCRETISATION", "NL_BEAD", REQ, 0, 1, 100, F(nl_bead)},
    {"DISCRETISATION", "NL_SIDEWALL", REQ, 0, 1, 200, F(nl_sidewall)},
    {"DISCRETISATION", "NL_SHOULDER", REQ, 0, 1, 100, F(nl_shoulder)},
    {"DISCRETISATION", "NL_CROWN", REQ, 0, 2, 200, F(nl_crown)},
    {"DISCRETISATION", "TREAD_SUB_C", OPT, 1, 1, 16, F(tread_sub_c)},
    {"DISCRETISATION", "TREAD_SUB_L", OPT, 1, 1, 16, F(tread_sub_l)},
    {"SOLVER", "MAX_STEPS", OPT, 5000000, 100, 2000000000, F(max_steps)},
    {"LINEARISATION", "PATCH_NX", OPT, 21, 2, 1000, F(patch_nx)},
    {"LINEARISATION", "PATCH_NY", OPT, 5, 1, 200, F(patch_ny)},
    {"LINEARISATION", "GRID_PHASES", OPT, 1, 1, 64, F(grid_phases)},
    {"FAST", "TRANSPORT_SHAPES", OPT, -1, -1, 1, F(fast_transport_shapes)},
};

typedef struct ply_key {
    const char *key;
    rt_dim dim;
    int required;
    double def, lo, hi;
    size_t off;
} ply_key;

#define P(field) offsetof(rt_ply, field)
static const ply_key PLY_KEYS[] = {
    {"CORD_MODULUS", RT_PRESSURE, REQ, 0, 1e7, 1e12, P(cord_modulus)},
    {"CORD_COMPRESSION_RATIO", RT_DIMLESS, OPT, 0.05, 1e-4, 1.0, P(cord_compression_ratio)},
    {"CORD_VOLUME_FRACTION", RT_DIMLESS, REQ, 0, 0.01, 0.8, P(cord_volume_fraction)},
    {"CORD_ANGLE", RT_ANGLE, REQ, 0, -M_PI, M_PI, P(cord_angle)},
    {"THICKNESS", RT_LENGTH, REQ, 0, 1e-5, 0.02, P(thickness)},
    {"CORD_DENSITY", RT_DENSITY, REQ, 0, 500, 20000, P(cord_density)},
};

static int key_line(rt_teim *t, const char *block, const char *sub, const char *key)
{
    const rt_tkey *k = rt_teim_find(t, block, sub, key);
    return k ? k->line : rt_teim_block_line(t, block, sub);
}

static int read_zones_list(rt_teim *t, const char *sub, unsigned *mask, rt_err *e)
{
    char list[256];
    int st = rt_teim_string(t, "PLIES", sub, "ZONES", REQ, NULL, list, sizeof list, e);
    if (st) return st;
    *mask = 0;
    char *save = NULL; /* strtok_r: tyres are loaded on several threads (strtok's state is global) */
    for (char *tok = strtok_r(list, " ,;\t", &save); tok; tok = strtok_r(NULL, " ,;\t", &save)) {
        int z = -1;
        for (int i = 0; i < RT_NZONES; ++i)
            if (!strcasecmp(tok, RT_ZONE_NAMES[i])) z = i;
        if (z < 0)
            return rt_err_set(e, ROTYRE_E_INPUT,
                              "%s:%d: ZONES: unknown zone '%s' in (%s) (zones: BEAD SIDEWALL SHOULDER CROWN)",
                              t->path, key_line(t, "PLIES", sub, "ZONES"), tok, sub);
        *mask |= 1u << z;
    }
    if (!*mask)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: ZONES: empty zone list in (%s)", t->path,
                          key_line(t, "PLIES", sub, "ZONES"), sub);
    return ROTYRE_OK;
}

static int read_plies(rt_teim *t, rt_tyre_params *p, rt_err *e)
{
    const char *subs[RT_MAX_PLIES + 1];
    int n = rt_teim_subblocks(t, "PLIES", subs, RT_MAX_PLIES + 1);
    if (n == 0)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: [PLIES]: at least one (PLY) sub-block is required", t->path,
                          rt_teim_block_line(t, "PLIES", NULL));
    if (n > RT_MAX_PLIES)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: [PLIES]: more than %d plies", t->path,
                          rt_teim_block_line(t, "PLIES", subs[RT_MAX_PLIES]), RT_MAX_PLIES);
    p->nplies = n;
    for (int i = 0; i < n; ++i) {
        rt_ply *ply = &p->ply[i];
        snprintf(ply->name, sizeof ply->name, "%.31s", subs[i]);
        int st = read_zones_list(t, subs[i], &ply->zone_mask, e);
        if (st) return st;
        for (size_t k = 0; k < sizeof PLY_KEYS / sizeof PLY_KEYS[0]; ++k) {
            const ply_key *pk = &PLY_KEYS[k];
            st = rt_teim_real(t, "PLIES", subs[i], pk->key, pk->dim, pk->required, pk->def, pk->lo, pk->hi,
                              (double *)((char *)ply + pk->off), e);
            if (st) return st;
        }
    }
    return ROTYRE_OK;
}

static int read_zone_rubber(rt_teim *t, rt_tyre_params *p, rt_err *e)
{
    for (int z = 0; z < RT_NZONES; ++z) {
        int st = rt_teim_real(t, "ZONES", RT_ZONE_NAMES[z], "INNER_RUBBER_THICKNESS", RT_LENGTH, OPT, 0.0, 0.0,
                              0.05, &p->zone[z].inner_thickness, e);
        if (!st)
            st = rt_teim_real(t, "ZONES", RT_ZONE_NAMES[z], "OUTER_RUBBER_THICKNESS", RT_LENGTH, OPT, 0.0, 0.0,
                              0.05, &p->zone[z].outer_thickness, e);
        if (st) return st;
    }
    /* a sub-block of [ZONES] that is not a zone is a typo, not something to ignore */
    const char *subs[32];
    int n = rt_teim_subblocks(t, "ZONES", subs, 32);
    for (int i = 0; i < n; ++i) {
        int ok = 0;
        for (int z = 0; z < RT_NZONES; ++z)
            if (!strcasecmp(subs[i], RT_ZONE_NAMES[z])) ok = 1;
        if (!ok)
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: (%s): unknown zone in [ZONES] (zones: BEAD SIDEWALL SHOULDER CROWN)",
                              t->path, rt_teim_block_line(t, "ZONES", subs[i]), subs[i]);
    }
    return ROTYRE_OK;
}

static int read_model(rt_teim *t, rt_tyre_params *p, rt_err *e)
{
    char s[64];
    int st = rt_teim_string(t, "MODEL", NULL, "MODEL", OPT, "SHELL", s, sizeof s, e);
    if (st) return st;
    if (!strcasecmp(s, "SHELL") || !strcasecmp(s, "NONLINEAR")) p->model = RT_MODEL_SHELL;
    else if (!strcasecmp(s, "LINEAR")) p->model = RT_MODEL_LINEAR;
    else if (!strcasecmp(s, "FAST")) p->model = RT_MODEL_FAST;
    else
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: MODEL: '%s' is not SHELL, LINEAR or FAST", t->path,
                          key_line(t, "MODEL", NULL, "MODEL"), s);
    st = rt_teim_string(t, "MODEL", NULL, "ROAD_SOURCE", OPT, "FILE", s, sizeof s, e);
    if (st) return st;
    if (!strcasecmp(s, "FILE")) p->road_source = RT_ROAD_SOURCE_FILE;
    else if (!strcasecmp(s, "HOST")) p->road_source = RT_ROAD_SOURCE_HOST;
    else
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: ROAD_SOURCE: '%s' is not FILE or HOST", t->path,
                          key_line(t, "MODEL", NULL, "ROAD_SOURCE"), s);
    /* the linear mode's model file, relative to the property file */
    char name[512];
    st = rt_teim_string(t, "LINEARISATION", NULL, "MODEL_FILE", OPT, "", name, sizeof name, e);
    if (st) return st;
    p->linear_model_file[0] = 0;
    if (name[0]) {
        const char *slash = strrchr(t->path, '/');
        const int w = name[0] == '/' || !slash
                          ? snprintf(p->linear_model_file, sizeof p->linear_model_file, "%s", name)
                          : snprintf(p->linear_model_file, sizeof p->linear_model_file, "%.*s/%s",
                                     (int)(slash - t->path), t->path, name);
        if (w < 0 || (size_t)w >= sizeof p->linear_model_file)
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: MODEL_FILE: path too long", t->path,
                              key_line(t, "LINEARISATION", NULL, "MODEL_FILE"));
    }
    /* the fast tyre's cache directory: as given (a host's working directory by default, where
     * its outputs go); '' writes no cache */
    st = rt_teim_string(t, "FAST", NULL, "CACHE_DIR", OPT, ".", p->fast_cache_dir, sizeof p->fast_cache_dir, e);
    if (st) return st;
    st = rt_teim_string(t, "LINEARISATION", NULL, "INTEGRATOR", OPT, "IMPLICIT", s, sizeof s, e);
    if (st) return st;
    if (!strcasecmp(s, "IMPLICIT")) p->linear_modal = 0;
    else if (!strcasecmp(s, "MODAL")) p->linear_modal = 1;
    else
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: INTEGRATOR: '%s' is not IMPLICIT or MODAL", t->path,
                          key_line(t, "LINEARISATION", NULL, "INTEGRATOR"), s);
    /* informative keys the STI hosts read themselves; accepted so they raise no warning */
    static const char *const host_keys[] = {"PROPERTY_FILE_FORMAT", "FUNCTION_NAME", "TYRESIDE", NULL};
    for (const char *const *k = host_keys; *k; ++k) {
        st = rt_teim_string(t, "MODEL", NULL, *k, OPT, "", s, sizeof s, e);
        if (st) return st;
    }
    return ROTYRE_OK;
}

/* Cross-parameter checks; reports the key at fault through *key (block/key for the line). */
static int check_params(const rt_tyre_params *p, const char **block, const char **key, rt_err *e)
{
#define FAIL(b, k, ...) (*block = (b), *key = (k), rt_err_set(e, ROTYRE_E_INPUT, __VA_ARGS__))
    if (p->rim_radius >= p->unloaded_radius)
        return FAIL("DIMENSION", "RIM_RADIUS", "RIM_RADIUS: rim radius %g m is not below UNLOADED_RADIUS %g m",
                    p->rim_radius, p->unloaded_radius);
    if (p->bead_radius < p->rim_radius)
        return FAIL("CROSS_SECTION", "BEAD_RADIUS", "BEAD_RADIUS: %g m is below RIM_RADIUS %g m", p->bead_radius,
                    p->rim_radius);
    double crown_mid = p->unloaded_radius - p->tread_thickness;
    if (p->max_width_radius <= p->bead_radius || p->max_width_radius >= crown_mid)
        return FAIL("CROSS_SECTION", "MAX_WIDTH_RADIUS",
                    "MAX_WIDTH_RADIUS: %g m must lie between BEAD_RADIUS %g m and the crown mid-surface %g m",
                    p->max_width_radius, p->bead_radius, crown_mid);
    if (p->max_width <= p->bead_width || p->max_width <= p->belt_width)
        return FAIL("CROSS_SECTION", "MAX_WIDTH", "MAX_WIDTH: %g m must exceed BEAD_WIDTH %g m and BELT_WIDTH %g m",
                    p->max_width, p->bead_width, p->belt_width);
    if (p->crown_radius <= 0.5 * p->belt_width)
        return FAIL("CROSS_SECTION", "CROWN_RADIUS", "CROWN_RADIUS: %g m must exceed half the BELT_WIDTH (%g m)",
                    p->crown_radius, 0.5 * p->belt_width);
    if (p->tread_width < p->belt_width * 0.5 || p->tread_width > p->max_width)
        return FAIL("TREAD", "WIDTH", "WIDTH: tread width %g m must lie between half the belt width and MAX_WIDTH %g m",
                    p->tread_width, p->max_width);
    if (p->mu_sliding > p->mu_static)
        return FAIL("FRICTION", "MU_SLIDING", "MU_SLIDING: %g exceeds MU_STATIC %g", p->mu_sliding, p->mu_static);
    if (p->nominal_pressure > 0 && fabs(p->nominal_pressure - p->inflation_pressure) > 2.0 * p->nominal_pressure)
        return FAIL("OPERATING_CONDITIONS", "INFLPRES", "INFLPRES: %g Pa is far from NOMPRES %g Pa",
                    p->inflation_pressure, p->nominal_pressure);
    unsigned covered = 0;
    for (int i = 0; i < p->nplies; ++i) covered |= p->ply[i].zone_mask;
    for (int z = 0; z < RT_NZONES; ++z)
        if (!(covered & (1u << z)))
            return FAIL("PLIES", "ZONES", "ZONES: no ply covers the %s zone (the shell would have no cords there)",
                        RT_ZONE_NAMES[z]);
    return ROTYRE_OK;
#undef FAIL
}

int rt_tyre_params_check(const rt_tyre_params *p, rt_err *e)
{
    const char *b, *k;
    return check_params(p, &b, &k, e);
}

int rt_tyre_params_nl(const rt_tyre_params *p)
{
    return 2 * (p->nl_bead + p->nl_sidewall + p->nl_shoulder) + p->nl_crown + 1;
}

int rt_tyre_params_read(const char *path, rt_tyre_params *out, rt_buf *warnings, rt_err *e)
{
    rt_teim *t = NULL;
    int st = rt_teim_read(path, &t, e);
    if (st) return st;
    st = rt_tyre_params_from_teim(t, out, warnings, e);
    rt_teim_free(t);
    return st;
}

int rt_tyre_params_parse(const char *text, size_t len, const char *name, rt_tyre_params *out, rt_buf *warnings,
                         rt_err *e)
{
    rt_teim *t = NULL;
    int st = rt_teim_parse(text, len, name, &t, e);
    if (st) return st;
    st = rt_tyre_params_from_teim(t, out, warnings, e);
    rt_teim_free(t);
    return st;
}

int rt_tyre_params_from_teim(rt_teim *t, rt_tyre_params *out, rt_buf *warnings, rt_err *e)
{
    const char *path = t->path;
    int st;
    rt_tyre_params *p = calloc(1, sizeof *p);
    if (!p) return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", path);
    snprintf(p->source, sizeof p->source, "%s", path);
    st = rt_teim_check_blocks(t, KNOWN_BLOCKS, e);
    if (!st) st = read_model(t, p, e);
    for (size_t i = 0; !st && i < sizeof REAL_KEYS / sizeof REAL_KEYS[0]; ++i) {
        const real_key *k = &REAL_KEYS[i];
        st = rt_teim_real(t, k->block, NULL, k->key, k->dim, k->required, k->def, k->lo, k->hi,
                          (double *)((char *)p + k->off), e);
    }
    for (size_t i = 0; !st && i < sizeof INT_KEYS / sizeof INT_KEYS[0]; ++i) {
        const int_key *k = &INT_KEYS[i];
        st = rt_teim_int(t, k->block, NULL, k->key, k->required, k->def, k->lo, k->hi, (int *)((char *)p + k->off), e);
    }
    if (!st) st = read_plies(t, p, e);
    if (!st) st = read_zone_rubber(t, p, e);
    if (!st && p->nominal_pressure < 0) p->nominal_pressure = p->inflation_pressure;
    if (!st && p->cavity_acoustics) p->gas_law = 1; /* the cavity's gas is the gas law's, slice by slice */
    if (!st) {
        const char *blk = NULL, *key = NULL;
        st = check_params(p, &blk, &key, e);
        if (st) {
            char msg[RT_ERR_LEN];
            snprintf(msg, sizeof msg, "%s", e->msg);
            rt_err_set(e, st, "%s:%d: %s", t->path, key_line(t, blk, NULL, key), msg);
        }
    }
    if (!st && warnings) rt_teim_unused_warnings(t, warnings);
    if (!st) *out = *p;
    free(p);
    return st;
}
