/*
 * The public fast tyre (include/rotyre/rotyre.h; docs/theory.md §19.8): the basis and operating
 * point built from a tyre, or read from their cache file.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fast_cache.h"
#include "fast_handle.h"
#include "road.h"
#include "rt_file.h"
#include "steady_rolling.h"
#include "tyre_internal.h"
#include "wall_clock.h"

void rotyre_fast_opts_default(rotyre_fast_opts *o)
{
    memset(o, 0, sizeof *o);
    o->speed = -1.0;
    o->transport_shapes = -1;
}

rotyre_fast *rotyre_fast_new(void)
{
    rotyre_fast *f = calloc(1, sizeof *f);
    if (f) rt_object_init(&f->obj);
    return f;
}

static void reset(rotyre_fast *f)
{
    rt_fast_op_free(&f->O);
    rt_fast_basis_free(&f->B);
    if (f->have) rt_model_free(&f->md);
    f->have = 0;
    f->cache_file[0] = 0;
    memset(&f->info, 0, sizeof f->info);
}

void rotyre_fast_free(rotyre_fast *f)
{
    if (!f) return;
    reset(f);
    rt_object_fini(&f->obj);
    free(f);
}

/* the cache key: what the build depends on (the property file's bytes, the options, the
 * operating point, this rotyre) */
static int cache_key(const rotyre_tyre *t, const rt_fast_opts *o, double load, double speed, uint64_t *key, rt_err *e)
{
    unsigned char *data = NULL;
    size_t len = 0;
    int st = rt_read_file(t->p.source, (size_t)64 << 20, &data, &len, e);
    if (st) return rt_err_prefix(e, st, "fast tyre: the cache key");
    uint64_t h = RT_FAST_KEY_SEED;
    const char *v = rotyre_version();
    h = rt_fast_key_add(h, v, strlen(v) + 1);
    h = rt_fast_key_add(h, data, len);
    const double d[5] = {o->active_gap, o->shape_tol, load, speed, (double)o->krylov_blocks};
    h = rt_fast_key_add(h, d, sizeof d);
    h = rt_fast_key_add(h, &o->transport_shapes, sizeof o->transport_shapes);
    free(data);
    *key = h;
    return ROTYRE_OK;
}

/* the cache directory and its parents made where missing; 0, or -1 with errno */
static int make_dirs(const char *dir)
{
    char p[4200];
    if (snprintf(p, sizeof p, "%s", dir) >= (int)sizeof p) return errno = ENAMETOOLONG, -1;
    for (char *c = p + 1; *c; ++c) {
        if (*c != '/') continue;
        *c = 0;
        if (mkdir(p, 0777) && errno != EEXIST) return -1;
        *c = '/';
    }
    return mkdir(p, 0777) && errno != EEXIST ? -1 : 0;
}

/* the basis at load and the operating point at speed (0: standing) */
static int build(rotyre_fast *f, rotyre_tyre *t, const rt_fast_opts *o, double load, double speed, rt_err *e)
{
    rotyre_road *flat = rotyre_road_new();
    if (!flat) return rt_err_set(e, ROTYRE_E_NOMEM, "fast tyre: out of memory");
    rt_rig rig;
    int st = rt_fast_rig_preload(&rig, t, (const rt_road *)flat, load, e);
    if (st) {
        rotyre_road_free(flat);
        return rt_err_prefix(e, st, "fast tyre: the static preload to %.6g N", load);
    }
    st = rt_fast_basis_build(&rig, o, &f->B, e);
    if (!st && speed == 0.0) st = rt_fast_op_standing(&f->O, &f->B, &rig, e);
    rt_rig_free(&rig);
    if (!st && speed > 0.0) {
        rt_rolling R;
        st = rt_rolling_init(&R, t, NULL, e);
        const rt_rolling_opts ro = {speed, load, 0, 0};
        if (!st) st = rt_rolling_solve(&R, &ro, e);
        if (st) st = rt_err_prefix(e, st, "fast tyre: the steady rolling at %.6g m/s", speed);
        if (!st) st = rt_fast_op_rolling(&f->O, &f->B, &R, e);
        rt_rolling_free(&R);
    }
    rotyre_road_free(flat);
    return st;
}

int rotyre_fast_build(rotyre_fast *f, rotyre_tyre *t, const rotyre_fast_opts *opts)
{
    if (!f) return ROTYRE_E_ARG;
    rt_err *e = &f->obj.err;
    rt_buf_clear(&f->obj.warnings);
    reset(f);
    if (!t || !t->loaded) return rt_err_set(e, ROTYRE_E_STATE, "rotyre_fast_build: no tyre loaded");
    rotyre_fast_opts uo;
    rotyre_fast_opts_default(&uo);
    if (opts) uo = *opts;
    const rt_tyre_params *p = &t->p;
    const double load = uo.load > 0 ? uo.load : p->fast_load > 0 ? p->fast_load : p->nominal_load;
    const double speed = uo.speed >= 0 ? uo.speed : p->fast_speed;
    if (!isfinite(load) || !(load > 0) || !isfinite(speed) || speed < 0)
        return rt_err_set(e, ROTYRE_E_ARG, "rotyre_fast_build: load %g N, speed %g m/s (load > 0, speed >= 0: "
                          "[FAST] SPEED < 0 means the host's, which a build without a host must be given)", load, speed);
    rt_fast_opts o;
    rt_fast_opts_default(&o);
    /* the transport's shapes: as asked, else the file's, else when rolling (toe's aligning moment
     * needs them, theory §19.3; standing there is no transport) */
    const int ts = uo.transport_shapes >= 0 ? uo.transport_shapes : p->fast_transport_shapes;
    o.transport_shapes = ts >= 0 ? !!ts : speed > 0;
    const double w0 = rt_wall_seconds();
    int st = rt_model_init(&f->md, &t->p, &t->cs, e);
    if (st) return rt_err_prefix(e, st, "rotyre_fast_build");
    f->have = 1;
    uint64_t key = 0;
    int from_cache = 0;
    if (uo.cache_dir) {
        st = cache_key(t, &o, load, speed, &key, e);
        const char *base = strrchr(p->source, '/');
        base = base ? base + 1 : p->source;
        const int nb = (int)(strrchr(base, '.') ? strrchr(base, '.') - base : (long)strlen(base));
        if (!st && snprintf(f->cache_file, sizeof f->cache_file, "%s/%.*s.fast-%016llx.bin", uo.cache_dir, nb, base,
                            (unsigned long long)key) >= (int)sizeof f->cache_file)
            st = rt_err_set(e, ROTYRE_E_ARG, "rotyre_fast_build: cache directory path too long");
        if (!st) {
            rt_err tmp;
            rt_err_clear(&tmp);
            const int cs = rt_fast_cache_load(f->cache_file, key, &f->B, &f->O, &tmp);
            if (cs == ROTYRE_OK && f->B.nall == f->md.mesh.nall) from_cache = 1;
            else if (cs == ROTYRE_OK) rt_fast_op_free(&f->O), rt_fast_basis_free(&f->B);
            else if (cs != ROTYRE_E_IO) rt_buf_printf(&f->obj.warnings, "%s (rebuilt); ", tmp.msg);
        }
    }
    if (!st && !from_cache) st = build(f, t, &o, load, speed, e);
    if (st) {
        reset(f);
        return rt_err_prefix(e, st, "rotyre_fast_build");
    }
    f->O.B = &f->B;
    f->tyre = t;
    f->time_step = p->fast_time_step > 0 ? p->fast_time_step : 1e-4;
    if (!from_cache) f->B.build_s = rt_wall_seconds() - w0; /* the whole build, the operating point's too */
    int warn = 0;
    if (uo.cache_dir && !from_cache) {
        rt_err tmp;
        rt_err_clear(&tmp);
        if (make_dirs(uo.cache_dir))
            rt_buf_printf(&f->obj.warnings, "the cache was not written: cannot create %s: %s; ", uo.cache_dir,
                          strerror(errno)), warn = 1;
        else if (rt_fast_cache_save(f->cache_file, key, &f->B, &f->O, &tmp))
            rt_buf_printf(&f->obj.warnings, "the cache was not written: %s; ", tmp.msg), warn = 1;
    }
    rotyre_fast_info *in = &f->info;
    in->basis_vectors = f->B.m, in->active_elements = f->B.nact, in->states = f->O.N;
    in->load = f->B.load, in->speed = f->O.speed, in->axle_height = f->O.centre[2], in->omega0 = f->O.omega0;
    in->build_s = f->B.build_s;
    in->load_s = rt_wall_seconds() - w0;
    in->from_cache = from_cache;
    return warn ? ROTYRE_WARNING : ROTYRE_OK;
}

int rotyre_fast_get_info(const rotyre_fast *f, rotyre_fast_info *info)
{
    if (!f || !info) return ROTYRE_E_ARG;
    if (!f->have) return rt_err_set((rt_err *)&f->obj.err, ROTYRE_E_STATE, "rotyre_fast_get_info: not built");
    *info = f->info;
    return ROTYRE_OK;
}

const char *rotyre_fast_cache_file(const rotyre_fast *f)
{
    return f ? f->cache_file : "";
}
