/*
 * The tyre behind an STI instance (docs/sti.md "Linear mode"): the SHELL model's rotyre_sim,
 * or in linear mode the linear model and its rotyre_linear_stepper. Both have the same
 * start / advance / evaluate / accept calls, so the job-flag logic (sti_instance.c) does not
 * know which one runs.
 *
 * The linear model is read from [LINEARISATION] MODEL_FILE (a model.mat of rotyre linearise)
 * or, without one, linearised at the first start: steady free rolling at LOAD (FNOMIN) and
 * SPEED (the host's forward speed at the start when not given), the rim free or driven as
 * ISWTCH says, the road patch of the property file. It is kept for re-initialisations.
 *
 * The fast tyre (docs/theory.md §19) is built at the first start in the same way from [FAST]
 * LOAD and SPEED (0: standing, for poster rigs; < 0: the host's forward speed at the start),
 * or read from its cache in [FAST] CACHE_DIR, and kept for re-initialisations.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "sti_internal.h"

/* why the linear model could not be had (cut at STI_MSG_MAX on purpose) */
static void engine_msg(sti_instance *inst, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void engine_msg(sti_instance *inst, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(inst->engine_msg, sizeof inst->engine_msg, fmt, ap);
    va_end(ap);
}

void sti_engine_free(sti_instance *inst)
{
    rotyre_sim_free(inst->sim);
    rotyre_linear_stepper_free(inst->lstep);
    rotyre_linear_free(inst->lin);
    rotyre_fast_stepper_free(inst->fstep);
    rotyre_fast_free(inst->fm);
    inst->sim = NULL, inst->lstep = NULL, inst->lin = NULL, inst->fstep = NULL, inst->fm = NULL;
}

/* the simulation or stepper of one mode, not started */
typedef struct engine {
    rotyre_sim *sim;
    rotyre_linear_stepper *lstep;
    rotyre_fast_stepper *fstep;
} engine;

static int new_engine(int mode, engine *g)
{
    g->sim = mode == STI_MODE_SHELL ? rotyre_sim_new() : NULL;
    g->lstep = mode == STI_MODE_LINEAR ? rotyre_linear_stepper_new() : NULL;
    g->fstep = mode == STI_MODE_FAST ? rotyre_fast_stepper_new() : NULL;
    return g->sim || g->lstep || g->fstep ? 0 : -1;
}

static int mode_of(const sti_instance *inst)
{
    return inst->fast ? STI_MODE_FAST : inst->linear ? STI_MODE_LINEAR : STI_MODE_SHELL;
}

int sti_engine_renew(sti_instance *inst)
{
    engine g;
    if (new_engine(mode_of(inst), &g)) return -1; /* the instance keeps what it had */
    rotyre_sim_free(inst->sim);
    rotyre_linear_stepper_free(inst->lstep);
    rotyre_fast_stepper_free(inst->fstep);
    inst->sim = g.sim, inst->lstep = g.lstep, inst->fstep = g.fstep;
    return 0;
}

int sti_engine_replace(sti_instance *inst, int mode, rotyre_linear *lin)
{
    engine g;
    if (new_engine(mode, &g)) return -1;
    sti_engine_free(inst);
    inst->linear = mode == STI_MODE_LINEAR, inst->fast = mode == STI_MODE_FAST;
    inst->sim = g.sim, inst->lstep = g.lstep, inst->fstep = g.fstep, inst->lin = lin;
    return 0;
}

/* the host's forward speed: the wheel-centre velocity along the carrier's x axis */
static double forward_speed(const rotyre_wheel_state *k)
{
    return k->v[0] * k->R[0] + k->v[1] * k->R[1] + k->v[2] * k->R[2];
}

int sti_engine_read_model(const char *lin_file, int free_rim, rotyre_linear **out, char *why, size_t why_size)
{
    *out = NULL;
    rotyre_linear *m = rotyre_linear_new();
    if (!m) {
        snprintf(why, why_size, "out of memory");
        return ROTYRE_E_NOMEM;
    }
    const int driven = !free_rim;
    int st = rotyre_linear_load(m, lin_file);
    rotyre_linear_info in;
    if (st < 0) {
        snprintf(why, why_size, "[LINEARISATION] MODEL_FILE: %s", rotyre_last_error(m));
    } else if (rotyre_linear_get_info(m, &in) >= 0 && in.rim_driven != driven) {
        snprintf(why, why_size,
                 "MODEL_FILE %s has a %s rim, ISWTCH (units digit) selects a %s rim: linearise with --rim %s", lin_file,
                 in.rim_driven ? "driven" : "free", driven ? "driven" : "free", driven ? "driven" : "free");
        st = ROTYRE_E_INPUT;
    }
    if (st < 0) {
        rotyre_linear_free(m);
        return st;
    }
    *out = m;
    return ROTYRE_OK;
}

/* without a model file: linearised once, at the property file's operating point */
static int linearise_model(sti_instance *inst, const rotyre_wheel_state *k)
{
    if (inst->lin) return ROTYRE_OK;
    rotyre_linear *m = rotyre_linear_new();
    if (!m) {
        engine_msg(inst, "out of memory");
        return ROTYRE_E_NOMEM;
    }
    rotyre_linearise_opts o;
    memset(&o, 0, sizeof o);
    o.load = inst->lin_load;
    o.speed = inst->lin_speed >= 0 ? inst->lin_speed : fabs(forward_speed(k));
    o.rim_driven = !inst->free_rim;
    o.patch_nx = -1; /* the property file's [LINEARISATION] patch */
    const int st = rotyre_linearise(m, inst->tyre, &o);
    if (st < 0) {
        engine_msg(inst, "linearising at %.6g N, %.6g m/s: %s", o.load, o.speed, rotyre_last_error(m));
        rotyre_linear_free(m);
        return st;
    }
    inst->lin = m;
    return ROTYRE_OK;
}

/* the fast tyre, built once at [FAST] LOAD and SPEED (the host's speed when SPEED < 0), or read
 * from its cache */
static int fast_model(sti_instance *inst, const rotyre_wheel_state *k)
{
    if (inst->fm) return ROTYRE_OK;
    rotyre_fast *f = rotyre_fast_new();
    if (!f) {
        engine_msg(inst, "out of memory");
        return ROTYRE_E_NOMEM;
    }
    rotyre_fast_opts o;
    rotyre_fast_opts_default(&o);
    o.load = inst->fast_load;
    o.speed = inst->fast_speed >= 0 ? inst->fast_speed : fabs(forward_speed(k));
    if (o.speed < 0.5) o.speed = 0.0; /* a host at rest: the standing tyre (a poster rig) */
    o.cache_dir = inst->fast_cache_dir[0] ? inst->fast_cache_dir : NULL;
    const int st = rotyre_fast_build(f, inst->tyre, &o);
    if (st < 0) {
        engine_msg(inst, "building the fast tyre at %.6g N, %.6g m/s: %s", o.load, o.speed, rotyre_last_error(f));
        rotyre_fast_free(f);
        return st;
    }
    inst->fm = f;
    return ROTYRE_OK;
}

int sti_engine_start(sti_instance *inst, double t, const rotyre_wheel_state *k, rotyre_wheel_output *out)
{
    if (inst->fast) {
        inst->engine_msg[0] = 0;
        int st = fast_model(inst, k);
        if (st < 0) return st;
        const rotyre_road *road = inst->road_path[0] || inst->host_road ? inst->road : NULL;
        return rotyre_fast_stepper_start(inst->fstep, inst->fm, road, t, k, inst->free_rim, out);
    }
    if (!inst->linear) return rotyre_sim_start(inst->sim, inst->tyre, inst->road, t, k, inst->free_rim, out);
    inst->engine_msg[0] = 0;
    int st = linearise_model(inst, k);
    if (st < 0) return st;
    const rotyre_road *road = inst->road_path[0] || inst->host_road ? inst->road : NULL;
    const rotyre_linsim_opts o = {inst->lin_modal ? ROTYRE_TF_MODAL : ROTYRE_TF_EXACT, inst->lin_step, 0, 0};
    return rotyre_linear_stepper_start(inst->lstep, inst->lin, road, t, k, &o, out);
}

int sti_engine_advance(sti_instance *inst, double t, const rotyre_wheel_state *k, rotyre_wheel_output *out)
{
    if (inst->fast) return rotyre_fast_stepper_advance(inst->fstep, t, k, out);
    return inst->linear ? rotyre_linear_stepper_advance(inst->lstep, t, k, out) : rotyre_sim_advance(inst->sim, t, k, out);
}

int sti_engine_evaluate(sti_instance *inst, const rotyre_wheel_state *k, rotyre_wheel_output *out)
{
    if (inst->fast) return rotyre_fast_stepper_evaluate(inst->fstep, k, out);
    return inst->linear ? rotyre_linear_stepper_evaluate(inst->lstep, k, out) : rotyre_sim_evaluate(inst->sim, k, out);
}

int sti_engine_accept(sti_instance *inst)
{
    if (inst->fast) return rotyre_fast_stepper_accept(inst->fstep);
    return inst->linear ? rotyre_linear_stepper_accept(inst->lstep) : rotyre_sim_accept(inst->sim);
}

double sti_engine_time(const sti_instance *inst)
{
    if (inst->fast) return rotyre_fast_stepper_time(inst->fstep);
    return inst->linear ? rotyre_linear_stepper_time(inst->lstep) : rotyre_sim_time(inst->sim);
}

int sti_engine_set_ground(sti_instance *inst, const rotyre_ground_state *g)
{
    if (inst->fast) return rotyre_fast_stepper_set_ground(inst->fstep, g);
    return inst->linear ? rotyre_linear_stepper_set_ground(inst->lstep, g) : rotyre_sim_set_ground(inst->sim, g);
}

const char *sti_engine_error(const sti_instance *inst)
{
    if ((inst->linear || inst->fast) && inst->engine_msg[0]) return inst->engine_msg;
    if (inst->fast) return rotyre_last_error(inst->fstep);
    return inst->linear ? rotyre_last_error(inst->lstep) : rotyre_last_error(inst->sim);
}

const char *sti_engine_warnings(const sti_instance *inst)
{
    if (inst->fast) return rotyre_warnings(inst->fstep);
    return inst->linear ? rotyre_warnings(inst->lstep) : rotyre_warnings(inst->sim);
}
