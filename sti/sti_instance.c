/*
 * The job-flag logic of the STI plugin: what each JOBFLG does to a tyre instance.
 *
 *   1, 11  sizing             array sizes (no instance needed)
 *   2      init               read the .tir (CHTDST) and the road (CHRDST); the simulation
 *                             starts lazily at the first call that needs forces
 *   3      re-init            start again at TIME from the pose given (re-reads the files
 *                             if their names changed)
 *   0      normal             integrate from the last accepted state to TIME (pending)
 *   5      differencing       forces of the current state with the rim at the given pose;
 *                             changes nothing
 *   4      step accepted      commit the state at TIME
 *   6      initial conditions (MotionSolve) start if not started, else as 5; never frees
 *  -1      no evaluation      the last result again
 *  99      end                free the instance
 *  other   ignored            IERR 1 and a message
 *
 * Accepting without JOBFLG 4: until a tyre has seen JOBFLG 4, a normal call at a time
 * later than the pending result accepts that result first (the host moved on, so it kept
 * its step). Once JOBFLG 4 has been seen, only JOBFLG 4 accepts, and every normal call
 * integrates from the last accepted state. A call earlier than the pending time but not
 * earlier than the accepted time is a rejected host step: the pending result is dropped
 * and the tyre integrates again from the accepted state.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "sti_internal.h"

#define STI_ROTATION_TOL 1e-6
/* the longest simulated time one call may integrate [s]: a host step is micro- to milliseconds,
 * and 1 s of the shell tyre is minutes of wall time (docs/sti.md "Job flags and time") */
#define STI_MAX_CALL_SPAN 1.0

/* snprintf that may cut the text (messages are cut at STI_MSG_MAX on purpose) */
static void textf(char *dst, size_t size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void textf(char *dst, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(dst, size, fmt, ap);
    va_end(ap);
}

static void set_msg(sti_result *r, int ierr, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void set_msg(sti_result *r, int ierr, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->msg, sizeof r->msg, fmt, ap);
    va_end(ap);
    r->ierr = ierr;
}

static void keep_msg(sti_instance *inst, const sti_result *r)
{
    snprintf(inst->msg, sizeof inst->msg, "%s", r->msg);
}

int sti_check_rotation(const double R[9], double tol, char *why, size_t why_size)
{
    for (int i = 0; i < 9; ++i)
        if (!isfinite(R[i])) {
            snprintf(why, why_size, "element (%d,%d) is %g", i % 3 + 1, i / 3 + 1, R[i]);
            return -1;
        }
    double err = 0;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            double s = 0;
            for (int i = 0; i < 3; ++i) s += R[i + 3 * a] * R[i + 3 * b];
            err = fmax(err, fabs(s - (a == b ? 1.0 : 0.0)));
        }
    if (err > tol) {
        snprintf(why, why_size, "not orthonormal (max |R^T R - I| = %.3g > %.0e)", err, tol);
        return -1;
    }
    const double det = R[0] * (R[4] * R[8] - R[7] * R[5]) - R[3] * (R[1] * R[8] - R[7] * R[2]) +
                       R[6] * (R[1] * R[5] - R[4] * R[2]);
    if (det <= 0) {
        snprintf(why, why_size, "a reflection (det = %.6g), not a rotation", det);
        return -1;
    }
    return 0;
}

static int all_zero(const double *a, int n)
{
    for (int i = 0; i < n; ++i)
        if (a[i] != 0.0) return 0;
    return 1;
}

/* Rim kinematics from the STI arguments: DIS global, TRAMAT carrier->global, VEL and OMEGA
 * in carrier axes (rotated to global here), ANGTWC and OMEGAR about the carrier y axis. */
static int kinematics(const sti_call *c, rotyre_wheel_state *k, sti_result *r)
{
    static const char *const vname[3] = {"DIS", "VEL", "OMEGA"};
    const double *vec[3] = {c->dis, c->vel, c->omega};
    if (!isfinite(c->time)) {
        set_msg(r, ROTYRE_STI_ERROR, "TIME is %g", c->time);
        return -1;
    }
    for (int j = 0; j < 3; ++j) {
        if (!vec[j]) {
            set_msg(r, ROTYRE_STI_ERROR, "%s is missing (NULL)", vname[j]);
            return -1;
        }
        for (int i = 0; i < 3; ++i)
            if (!isfinite(vec[j][i])) {
                set_msg(r, ROTYRE_STI_ERROR, "t = %.9g s: %s(%d) is %g", c->time, vname[j], i + 1, vec[j][i]);
                return -1;
            }
    }
    if (!c->tramat) {
        set_msg(r, ROTYRE_STI_ERROR, "TRAMAT is missing (NULL)");
        return -1;
    }
    char why[160];
    if (sti_check_rotation(c->tramat, STI_ROTATION_TOL, why, sizeof why)) {
        set_msg(r, ROTYRE_STI_ERROR, "t = %.9g s: TRAMAT (carrier to global, column-major) is %s", c->time, why);
        return -1;
    }
    if (!isfinite(c->angtwc) || !isfinite(c->omegar)) {
        set_msg(r, ROTYRE_STI_ERROR, "t = %.9g s: %s is %g", c->time, isfinite(c->angtwc) ? "OMEGAR" : "ANGTWC",
                isfinite(c->angtwc) ? c->omegar : c->angtwc);
        return -1;
    }
    memset(k, 0, sizeof *k);
    const double *R = c->tramat;
    for (int i = 0; i < 3; ++i) {
        k->c[i] = c->dis[i];
        k->v[i] = R[i] * c->vel[0] + R[i + 3] * c->vel[1] + R[i + 6] * c->vel[2];
        k->w[i] = R[i] * c->omega[0] + R[i + 3] * c->omega[1] + R[i + 6] * c->omega[2];
    }
    memcpy(k->R, R, sizeof k->R);
    k->rim_angle = c->angtwc;
    k->spin = c->omegar;
    return 0;
}

static void put_output(sti_instance *inst, const rotyre_wheel_state *k, const rotyre_wheel_output *out,
                       sti_result *r)
{
    memcpy(r->F, out->F, sizeof r->F);
    memcpy(r->M, out->M, sizeof r->M);
    r->have_forces = 1;
    sti_varinf(inst, k, out, r->varinf);
    r->have_varinf = 1;
}

static int status_to_ierr(int st)
{
    return st < 0 ? ROTYRE_STI_ERROR : st > 0 ? ROTYRE_STI_WARNING : ROTYRE_STI_OK;
}

/* Hand a ground state from the extended entry to the simulation, once the accepted state
 * it starts from is settled (after any implicit accept): rotyre_sim_set_ground gives the
 * ground at the time of the next advance. */
static int apply_ground(sti_instance *inst, sti_result *r)
{
    if (!inst->ground_dirty) return 0;
    const int st = sti_engine_set_ground(inst, &inst->ground);
    if (st < 0) {
        set_msg(r, ROTYRE_STI_ERROR, "ground state: %s", sti_engine_error(inst));
        return -1;
    }
    inst->ground_dirty = 0;
    return 0;
}

/* A fresh rotyre_sim for the instance (after a failed start, or for a re-init). */
static int renew_sim(sti_instance *inst, sti_result *r)
{
    if (sti_engine_renew(inst)) { /* the instance keeps its engine, and its flags with it */
        set_msg(r, ROTYRE_STI_FATAL, "out of memory");
        return -1;
    }
    inst->started = inst->pending = inst->have_last = 0;
    inst->ground_dirty = inst->ground_set; /* the new simulation gets it before its start */
    return 0;
}

/* Inflation and static equilibrium at the host pose: the first accepted state. */
static int start(sti_instance *inst, double t, const rotyre_wheel_state *k, sti_result *r)
{
    if (apply_ground(inst, r)) return -1;
    rotyre_wheel_output out;
    const int st = sti_engine_start(inst, t, k, &out);
    if (st < 0) {
        set_msg(r, ROTYRE_STI_ERROR, "start at t = %.9g s (inflation, static equilibrium at the given pose): %s", t,
                sti_engine_error(inst));
        renew_sim(inst, r); /* rotyre_sim_start is not retried on a failed sim */
        r->ierr = ROTYRE_STI_ERROR;
        return -1;
    }
    inst->started = 1;
    inst->pending = 0;
    inst->last = out;
    inst->last_k = *k;
    inst->have_last = 1;
    put_output(inst, k, &out, r);
    if (st > 0) set_msg(r, ROTYRE_STI_WARNING, "start: %s", sti_engine_warnings(inst));
    return 0;
}

/* Integrate to t with the rim at k (pending result). */
static int advance(sti_instance *inst, double t, const rotyre_wheel_state *k, sti_result *r)
{
    const double ta = sti_engine_time(inst);
    if (t < ta) {
        set_msg(r, ROTYRE_STI_ERROR,
                "t = %.9g s is earlier than the last accepted time %.9g s: the tyre cannot go back beyond an accepted "
                "step",
                t, ta);
        return -1;
    }
    if (t - ta > STI_MAX_CALL_SPAN) {
        set_msg(r, ROTYRE_STI_ERROR,
                "t = %.9g s is %.6g s after the last accepted time %.9g s: one call integrates at most %g s (a host "
                "step, not a jump in time)",
                t, t - ta, ta, STI_MAX_CALL_SPAN);
        return -1;
    }
    if (inst->pending && !inst->explicit_accept && t > inst->t_pending) {
        sti_engine_accept(inst); /* the host moved on: it kept the pending step */
        inst->pending = 0;
    }
    if (apply_ground(inst, r)) return -1;
    rotyre_wheel_output out;
    /* t equal to the accepted time: the accepted state with the rim at k (nothing pending) */
    const int st = sti_engine_advance(inst, t, k, &out);
    inst->pending = st >= 0 && t > sti_engine_time(inst);
    inst->t_pending = t;
    if (st < 0) {
        set_msg(r, ROTYRE_STI_ERROR, "t = %.9g s: %s", t, sti_engine_error(inst));
        return -1;
    }
    inst->last = out;
    inst->last_k = *k;
    inst->have_last = 1;
    put_output(inst, k, &out, r);
    if (st > 0) set_msg(r, status_to_ierr(st), "t = %.9g s: %s", t, sti_engine_warnings(inst));
    return 0;
}

static void last_output(sti_instance *inst, sti_result *r)
{
    if (inst->have_last) put_output(inst, &inst->last_k, &inst->last, r);
}

/* ---- init ------------------------------------------------------------------------------ */

/* A number or string after "key": in the describe JSON (flat lookup; the keys used are unique). */
static double json_number(const char *json, const char *key, double dflt)
{
    char pat[96];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = strstr(json, pat);
    if (!p) return dflt;
    return strtod(p + strlen(pat), NULL);
}

static int json_string_is(const char *json, const char *key, const char *value)
{
    char pat[128];
    snprintf(pat, sizeof pat, "\"%s\": \"%s\"", key, value);
    return strstr(json, pat) != NULL;
}

/* A JSON string value after "key" (escapes \\ and \" undone) into out; "" when absent, -1 if too long. */
static int json_string(const char *json, const char *key, char *out, size_t size)
{
    char pat[96];
    snprintf(pat, sizeof pat, "\"%s\": \"", key);
    out[0] = 0;
    const char *p = strstr(json, pat);
    if (!p) return 0;
    p += strlen(pat);
    size_t n = 0;
    for (; *p && *p != '"'; ++p) {
        if (*p == '\\' && p[1]) ++p;
        if (n + 1 >= size) return -1;
        out[n++] = *p;
    }
    out[n] = 0;
    return 0;
}

static int is_flat(const char *road)
{
    return !road[0] || !strcasecmp(road, "flat");
}

static void do_init(sti_instance *inst, const sti_call *c, sti_result *r)
{
    const int sw = c->iswtch;
    if (sw < 0) {
        set_msg(r, ROTYRE_STI_FATAL, "ISWTCH = %d: mirrored tyres (negative ISWTCH) are not supported", sw);
        return;
    }
    const int road_digit = (sw / 100) % 10, model_digit = (sw / 10) % 10, free_rim = sw % 10 == 2;
    if (road_digit > 2) {
        set_msg(r, ROTYRE_STI_FATAL,
                "ISWTCH = %d: hundreds digit %d selects no road source (0 = [MODEL] ROAD_SOURCE of the property file, "
                "1 = the road file in CHRDST, 2 = the host's ROAD routine)",
                sw, road_digit);
        return;
    }
    if (model_digit > 3) {
        set_msg(r, ROTYRE_STI_FATAL,
                "ISWTCH = %d: tens digit %d selects no model (0 = [MODEL] MODEL of the property file, 1 = SHELL, "
                "2 = LINEAR, 3 = FAST)",
                sw, model_digit);
        return;
    }
    if (!c->tir[0]) {
        set_msg(r, ROTYRE_STI_FATAL, "no tyre property file: CHTDST is blank");
        return;
    }
    rotyre_tyre *tyre = rotyre_tyre_new();
    rotyre_road *road = rotyre_road_new();
    rotyre_linear *lin = NULL;
    char *json = NULL;
    if (!tyre || !road) {
        set_msg(r, ROTYRE_STI_FATAL, "out of memory");
        goto fail;
    }
    int st = rotyre_tyre_load(tyre, c->tir);
    if (st < 0) {
        set_msg(r, ROTYRE_STI_FATAL, "property file: %s", rotyre_last_error(tyre));
        goto fail;
    }
    char warn[STI_MSG_MAX] = "";
    if (st > 0) textf(warn, sizeof warn, "property file %s: %s", c->tir, rotyre_warnings(tyre));
    const long n = rotyre_tyre_describe_json(tyre, NULL, 0);
    json = n > 0 ? malloc((size_t)n + 1) : NULL;
    if (!json || rotyre_tyre_describe_json(tyre, json, (size_t)n + 1) != n) {
        set_msg(r, ROTYRE_STI_FATAL, "property file %s: cannot describe the tyre", c->tir);
        goto fail;
    }
    const int linear = model_digit == 2 || (model_digit == 0 && json_string_is(json, "model", "LINEAR"));
    const int fast = model_digit == 3 || (model_digit == 0 && json_string_is(json, "model", "FAST"));
    char lin_file[STI_PATH_MAX];
    if (json_string(json, "linear_model_file", lin_file, sizeof lin_file)) {
        set_msg(r, ROTYRE_STI_FATAL, "property file %s: [LINEARISATION] MODEL_FILE is too long", c->tir);
        goto fail;
    }
    const int host_road = road_digit == 2 || (road_digit == 0 && json_string_is(json, "road_source", "HOST"));
    if (host_road) {
        if (!c->host.fn) {
            set_msg(r, ROTYRE_STI_FATAL, "%s (%s): the host passed no ROAD routine (argument 18 is NULL)",
                    road_digit == 2 ? "ISWTCH hundreds digit 2 selects the host's road" : "ROAD_SOURCE = 'HOST'",
                    road_digit == 2 ? "ISWTCH" : c->tir);
            goto fail;
        }
        if (rotyre_road_set_height_function(road, sti_host_road_height, inst, STI_ROAD_GRADIENT_STEP) < 0) {
            set_msg(r, ROTYRE_STI_FATAL, "host road: %s", rotyre_last_error(road));
            goto fail;
        }
        /* the TYDEX road's first-initialisation call, at the wheel centre if the host gave it */
        char why[STI_MSG_MAX];
        const double x0 = c->dis && isfinite(c->dis[0]) ? c->dis[0] : 0.0;
        const double y0 = c->dis && isfinite(c->dis[1]) ? c->dis[1] : 0.0;
        const int rerr = sti_host_road_event(inst, 1, isfinite(c->time) ? c->time : 0.0, x0, y0, why, sizeof why);
        if (rerr >= ROTYRE_STI_ERROR) {
            set_msg(r, ROTYRE_STI_FATAL, "%s", why);
            goto fail;
        }
        if (rerr && !warn[0]) textf(warn, sizeof warn, "%s", why);
    } else if (!is_flat(c->road)) {
        st = rotyre_road_load(road, c->road);
        if (st < 0) {
            set_msg(r, ROTYRE_STI_FATAL, "road file: %s", rotyre_last_error(road));
            goto fail;
        }
        if (st > 0 && !warn[0]) textf(warn, sizeof warn, "road file %s: %s", c->road, rotyre_warnings(road));
    }
    /* linear mode's MODEL_FILE, read before the live model is touched */
    if (linear && lin_file[0]) {
        char why[STI_MSG_MAX];
        if (sti_engine_read_model(lin_file, free_rim, &lin, why, sizeof why) < 0) {
            set_msg(r, ROTYRE_STI_FATAL, "property file %s: %s", c->tir, why);
            goto fail;
        }
    }
    /* all read: replace the instance's model (a failed init above leaves it as it was) */
    if (sti_engine_replace(inst, fast ? STI_MODE_FAST : linear ? STI_MODE_LINEAR : STI_MODE_SHELL, lin)) {
        set_msg(r, ROTYRE_STI_FATAL, "out of memory");
        goto fail;
    }
    lin = NULL;
    rotyre_road_free(inst->road);
    rotyre_tyre_free(inst->tyre);
    inst->tyre = tyre;
    inst->road = road;
    tyre = NULL, road = NULL;
    snprintf(inst->lin_file, sizeof inst->lin_file, "%s", lin_file);
    inst->lin_load = json_number(json, "linear_load_N", 0.0);
    inst->lin_speed = json_number(json, "linear_speed_mps", -1.0);
    inst->lin_step = json_number(json, "linear_time_step_s", 0.0);
    inst->lin_modal = json_string_is(json, "linear_integrator", "MODAL");
    inst->fast_load = json_number(json, "fast_load_N", 0.0);
    inst->fast_speed = json_number(json, "fast_speed_mps", -1.0);
    if (json_string(json, "fast_cache_dir", inst->fast_cache_dir, sizeof inst->fast_cache_dir)) inst->fast_cache_dir[0] = 0;
    inst->loaded = 1;
    snprintf(inst->tir_path, sizeof inst->tir_path, "%s", c->tir);
    snprintf(inst->road_path, sizeof inst->road_path, "%s", is_flat(c->road) && !host_road ? "" : c->road);
    inst->host_road = host_road;
    inst->iswtch = sw;
    inst->free_rim = free_rim;
    inst->unloaded_radius = json_number(json, "unloaded_radius_m", 0.0);
    inst->started = inst->pending = inst->explicit_accept = inst->have_last = 0;
    inst->ground_set = inst->ground_dirty = 0;
    const char *mesh = strstr(json, "\"mesh\":");
    const int nc = mesh ? (int)json_number(mesh, "nc", 0) : 0, nl = mesh ? (int)json_number(mesh, "nl", 0) : 0;
    if (fast)
        snprintf(inst->model_desc, sizeof inst->model_desc, "rotyre %s FAST tyre (the %d x %d shell reduced), rim %s",
                 rotyre_version(), nc, nl, inst->free_rim ? "free (own inertia)" : "driven by the host");
    else if (linear)
        snprintf(inst->model_desc, sizeof inst->model_desc, "rotyre %s LINEAR model of the %d x %d shell tyre, rim %s",
                 rotyre_version(), nc, nl, inst->free_rim ? "free (own inertia)" : "driven by the host");
    else
        snprintf(inst->model_desc, sizeof inst->model_desc, "rotyre %s SHELL structural tyre, mesh %d x %d, rim %s",
                 rotyre_version(), nc, nl, inst->free_rim ? "free (own inertia)" : "driven by the host");
    free(json);
    r->typarr_radius = inst->unloaded_radius;
    if (warn[0])
        set_msg(r, ROTYRE_STI_WARNING, "%s", warn);
    else
        set_msg(r, ROTYRE_STI_OK, "%s; %s; road %s%s", inst->model_desc, c->tir,
                host_road ? "from the host's ROAD routine, CHRDST " : "",
                is_flat(c->road) && !host_road ? "flat" : c->road);
    return;
fail:
    free(json);
    rotyre_linear_free(lin);
    rotyre_road_free(road);
    rotyre_tyre_free(tyre);
}

/* ---- dispatch --------------------------------------------------------------------------- */

static void do_sizing(sti_result *r)
{
    r->sizing = 1;
    set_msg(r, ROTYRE_STI_OK, "rotyre %s: NTYPAR %d, NDEQVR %d, NVARS %d, NWORK %d, NIWORK %d", rotyre_version(),
            ROTYRE_STI_NTYPAR, ROTYRE_STI_NDEQVR, ROTYRE_STI_NVARS, ROTYRE_STI_NWORK, ROTYRE_STI_NIWORK);
}

static void do_model_call(sti_instance *inst, const sti_call *c, sti_result *r)
{
    rotyre_wheel_state k;
    const int jf = c->jobflg;
    if (jf == ROTYRE_STI_NO_EVALUATION) {
        last_output(inst, r);
        set_msg(r, ROTYRE_STI_OK, "%s", inst->model_desc);
        return;
    }
    if (jf == ROTYRE_STI_REINIT) {
        /* check the call before anything is given up: a refused re-init changes nothing (the
         * TIME first, so that a deferred start is checked too and the message says so) */
        const int deferred = c->tramat && all_zero(c->tramat, 9);
        if (!isfinite(c->time)) {
            set_msg(r, ROTYRE_STI_ERROR, "TIME is %g: not re-initialised, the tyre goes on from t = %.9g s", c->time,
                    sti_engine_time(inst));
            return;
        }
        if (!deferred && kinematics(c, &k, r)) return;
        const char *road_now = is_flat(c->road) && !inst->host_road ? "" : c->road;
        if (c->tir[0] && (strcmp(c->tir, inst->tir_path) || strcmp(road_now, inst->road_path))) {
            do_init(inst, c, r); /* other files: read them (a failure keeps the tyre) */
            if (r->ierr >= ROTYRE_STI_ERROR) return;
        }
        if (renew_sim(inst, r)) return;
        /* start now if the pose is given; otherwise at the next call that needs forces */
        if (deferred) {
            set_msg(r, ROTYRE_STI_OK, "%s: re-initialised, starts at the next evaluation", inst->model_desc);
            return;
        }
        if (start(inst, c->time, &k, r)) return;
        if (!r->ierr) set_msg(r, ROTYRE_STI_OK, "%s: re-initialised at t = %.9g s", inst->model_desc, c->time);
        return;
    }
    if (jf == ROTYRE_STI_STEP_ACCEPTED) {
        inst->explicit_accept = 1;
        if (!inst->started) {
            set_msg(r, ROTYRE_STI_OK, "%s: nothing to accept before the first evaluation", inst->model_desc);
            return;
        }
        sti_result rk;
        memset(&rk, 0, sizeof rk);
        const int valid = !kinematics(c, &k, &rk);
        if (valid && c->time >= sti_engine_time(inst)) {
            /* the accepted step is the one at TIME with this pose: the cached pending result
             * when the last normal call had them, else integrate to it now */
            if (advance(inst, c->time, &k, r)) return;
        } else if (inst->pending) {
            /* no usable TIME or pose on this call: the pending result is the step */
            set_msg(r, ROTYRE_STI_WARNING, "JOBFLG 4 with %s: accepted the pending state at t = %.9g s",
                    valid ? "a TIME before the accepted one" : "an invalid pose", inst->t_pending);
        } else {
            /* nothing pending and nothing this call can be: say so, the accepted state stays */
            last_output(inst, r);
            set_msg(r, ROTYRE_STI_WARNING, "JOBFLG 4 with %s and nothing pending: nothing accepted, the tyre stays at t = %.9g s",
                    valid ? "a TIME before the accepted one" : "an invalid pose", sti_engine_time(inst));
            return;
        }
        sti_engine_accept(inst);
        inst->pending = 0;
        last_output(inst, r);
        if (!r->ierr) set_msg(r, ROTYRE_STI_OK, "%s: accepted t = %.9g s", inst->model_desc, sti_engine_time(inst));
        return;
    }
    if (jf != ROTYRE_STI_NORMAL && jf != ROTYRE_STI_DIFFERENCING && jf != ROTYRE_STI_INITIAL_COND) {
        last_output(inst, r);
        set_msg(r, ROTYRE_STI_WARNING, "JOBFLG = %d is not a job flag rotyre knows: ignored", jf);
        return;
    }
    if (kinematics(c, &k, r)) return;
    if (!inst->started) {
        /* the first call that needs forces starts the simulation at its time and pose */
        if (start(inst, c->time, &k, r)) return;
        if (!r->ierr) set_msg(r, ROTYRE_STI_OK, "%s: started at t = %.9g s", inst->model_desc, c->time);
        return;
    }
    if (jf == ROTYRE_STI_NORMAL) {
        if (advance(inst, c->time, &k, r)) return;
        if (!r->ierr) set_msg(r, ROTYRE_STI_OK, "%s", inst->model_desc);
        return;
    }
    /* differencing, initial conditions once started: forces of the current state, no side effects */
    rotyre_wheel_output out;
    const int st = sti_engine_evaluate(inst, &k, &out);
    if (st < 0) {
        set_msg(r, ROTYRE_STI_ERROR, "t = %.9g s (differencing): %s", c->time, sti_engine_error(inst));
        return;
    }
    put_output(inst, &k, &out, r);
    set_msg(r, status_to_ierr(st), "%s", st ? sti_engine_warnings(inst) : inst->model_desc);
}

void sti_dispatch(const sti_call *c, sti_result *r)
{
    memset(r, 0, sizeof *r);
    const int jf = c->jobflg;
    if (jf == ROTYRE_STI_SIZING || jf == ROTYRE_STI_SIZING_ACTUAL) {
        do_sizing(r);
        return;
    }
    if (jf == ROTYRE_STI_END) {
        sti_instance *ending = sti_table_acquire(c->id, 0);
        if (ending && ending->loaded && ending->host_road && c->host.fn) {
            /* the TYDEX road's final call; its answer cannot change the end */
            char why[STI_MSG_MAX];
            ending->host = c->host;
            sti_host_road_event(ending, 99, isfinite(c->time) ? c->time : 0.0, 0.0, 0.0, why, sizeof why);
            ending->host.fn = NULL;
        }
        sti_table_release(ending);
        sti_table_remove(c->id);
        set_msg(r, ROTYRE_STI_OK, "rotyre: tyre %d ended", c->id);
        return;
    }
    sti_instance *inst = sti_table_acquire(c->id, jf == ROTYRE_STI_INIT);
    if (!inst) {
        if (jf == ROTYRE_STI_INIT)
            set_msg(r, ROTYRE_STI_FATAL, "out of memory");
        else
            set_msg(r, ROTYRE_STI_FATAL, "tyre id %d is not initialised (no JOBFLG 2 call before JOBFLG %d)", c->id,
                    jf);
        goto prefix;
    }
    /* the host road of this call (sampled only while it runs) */
    inst->host = c->host;
    inst->road_error[0] = inst->road_warning[0] = 0;
    if (c->string_error) {
        set_msg(r, ROTYRE_STI_FATAL, "%s is longer than %d characters", c->string_error, STI_PATH_MAX - 1);
    } else if (jf == ROTYRE_STI_INIT) {
        do_init(inst, c, r);
        if (r->ierr >= ROTYRE_STI_ERROR) textf(inst->init_error, sizeof inst->init_error, "%s", r->msg);
    } else if (!inst->loaded) {
        set_msg(r, ROTYRE_STI_FATAL, "tyre id %d is not initialised (its JOBFLG 2 call failed: %s)", c->id,
                inst->init_error);
    } else {
        do_model_call(inst, c, r);
    }
    if (inst) {
        if (r->ierr >= ROTYRE_STI_ERROR && inst->road_error[0]) {
            /* the host's road is the cause: say so first (TYRMOD is often 256 characters) */
            char tmp[STI_MSG_MAX];
            textf(tmp, sizeof tmp, "%s (during: %s)", inst->road_error, r->msg);
            memcpy(r->msg, tmp, sizeof tmp);
        } else if (r->ierr == ROTYRE_STI_OK && inst->road_warning[0]) {
            set_msg(r, ROTYRE_STI_WARNING, "%s", inst->road_warning);
        }
        inst->host.fn = NULL;
    }
prefix:
    if (r->ierr) {
        /* "rotyre TYR501 id 3 (JOBFLG 0): <why>" */
        char tmp[STI_MSG_MAX];
        textf(tmp, sizeof tmp, "rotyre TYR501 id %d (JOBFLG %d): %s", c->id, jf, r->msg);
        memcpy(r->msg, tmp, sizeof tmp);
    }
    if (inst) {
        keep_msg(inst, r);
        sti_table_release(inst);
    }
}

int sti_set_ground(int id, const double pos[3], const double R[9], const double vel[3], const double omega[3])
{
    sti_instance *inst = sti_table_acquire(id, 0);
    if (!inst || !inst->loaded) {
        sti_table_release(inst);
        return ROTYRE_STI_FATAL; /* no instance to keep a message in */
    }
    sti_result r;
    memset(&r, 0, sizeof r);
    static const char *const name[4] = {"pos", "R", "vel", "omega"};
    const double *arg[4] = {pos, R, vel, omega};
    const int len[4] = {3, 9, 3, 3};
    for (int a = 0; a < 4 && !r.ierr; ++a) {
        if (!arg[a]) {
            set_msg(&r, ROTYRE_STI_ERROR, "%s is missing (NULL)", name[a]);
            break;
        }
        for (int i = 0; i < len[a]; ++i)
            if (!isfinite(arg[a][i])) {
                set_msg(&r, ROTYRE_STI_ERROR, "%s(%d) is %g", name[a], i + 1, arg[a][i]);
                break;
            }
    }
    char why[160];
    if (!r.ierr && sti_check_rotation(R, STI_ROTATION_TOL, why, sizeof why))
        set_msg(&r, ROTYRE_STI_ERROR, "R (ground to global, column-major) is %s", why);
    if (!r.ierr) {
        /* handed to the simulation by the next call that integrates or starts */
        memcpy(inst->ground.pos, pos, sizeof inst->ground.pos);
        memcpy(inst->ground.R, R, sizeof inst->ground.R);
        memcpy(inst->ground.vel, vel, sizeof inst->ground.vel);
        memcpy(inst->ground.omega, omega, sizeof inst->ground.omega);
        inst->ground_set = inst->ground_dirty = 1;
    }
    if (r.ierr) textf(inst->msg, sizeof inst->msg, "rotyre_sti_set_ground id %d: %s", id, r.msg);
    sti_table_release(inst);
    return r.ierr;
}

int sti_message(int id, char *buf, size_t size)
{
    sti_instance *inst = sti_table_acquire(id, 0);
    if (!inst) return -1;
    const int n = (int)strlen(inst->msg);
    if (buf && size) snprintf(buf, size, "%s", inst->msg);
    sti_table_release(inst);
    return n;
}
