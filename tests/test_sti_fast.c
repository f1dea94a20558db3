/*
 * The STI plugin in fast mode (docs/sti.md "Fast mode", docs/theory.md §19.7), driven by a C
 * host through the Fortran ABI: the coarse test tyre (interface tests, not converged) or the
 * tyre given, [FAST] SPEED 10 m/s, the host carrying the wheel centre at 10 m/s over the
 * 4 x 200 mm cleat at the fast tyre's axle height, 1 ms steps, the rim driven at the operating
 * spin (ISWTCH 0: MODEL = 'FAST' of the property file) and free (ISWTCH 32: tens digit 3
 * with a SHELL property file).
 *
 *   1. MODEL = 'FAST': the plugin's forces equal the library's fast stepper (rotyre_fast_stepper)
 *      on the same calls bit for bit; the plugin read the fast tyre from the cache file the
 *      library's build wrote into [FAST] CACHE_DIR.
 *   2. differencing calls and rejected steps between the host's steps: the accepted forces
 *      bit-identical to the clean run's.
 *   3. two tyres (ids 1 and 2) stepped in turn in one process: each bit-identical to the clean
 *      run of one.
 *   4. ISWTCH tens digit 3 with a SHELL property file: the fast tyre, free rim: equal to the
 *      library's free-rim stepper; ISWTCH tens digit 4 is refused at the init with a message.
 *
 *   test_sti_fast LIB SRC SCRATCH [TYRE.tir]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "rotyre/rotyre.h"
#include "sti_host_abi.h"

#define V 10.0
#define H_HOST 1e-3
#define N_OUT 81      /* 80 ms: the cleat at 1.0-1.2 m, the wheel from 0.55 m */
#define X0 0.55

static double axle_h, omega0;

typedef struct run {
    double Fx[N_OUT], Fz[N_OUT], My[N_OUT];
} run;

static void wheel_at(double t, double dz, wheel *w)
{
    memset(w, 0, sizeof *w);
    w->dis[0] = X0 + V * t, w->dis[2] = axle_h + dz;
    w->tramat[0] = w->tramat[4] = w->tramat[8] = 1.0;
    w->vel[0] = V;
    w->omegar = omega0;
    w->angtwc = omega0 * t;
}

static rotyre_wheel_state state_of(const wheel *w)
{
    rotyre_wheel_state k;
    memset(&k, 0, sizeof k);
    memcpy(k.c, w->dis, sizeof k.c), memcpy(k.v, w->vel, sizeof k.v), memcpy(k.R, w->tramat, sizeof k.R);
    k.spin = w->omegar, k.rim_angle = remainder(w->angtwc, 2 * M_PI);
    return k;
}

/* the library's fast stepper on the host's calls */
static int library_run(const rotyre_fast *f, const rotyre_road *road, int free_rim, run *out)
{
    rotyre_fast_stepper *s = rotyre_fast_stepper_new();
    int st = 0;
    for (int i = 0; i < N_OUT && st >= 0; ++i) {
        wheel w;
        wheel_at(i * H_HOST, 0.0, &w);
        const rotyre_wheel_state k = state_of(&w);
        rotyre_wheel_output o;
        if (i == 0) st = rotyre_fast_stepper_start(s, f, road, 0.0, &k, free_rim, &o);
        else if ((st = rotyre_fast_stepper_advance(s, i * H_HOST, &k, &o)) >= 0) st = rotyre_fast_stepper_accept(s);
        out->Fx[i] = o.F[0], out->Fz[i] = o.F[2], out->My[i] = o.M[1];
    }
    if (st < 0) fprintf(stderr, "library: %s\n", rotyre_last_error(s));
    rotyre_fast_stepper_free(s);
    return st < 0 ? -1 : 0;
}

typedef struct host_opts {
    int iswtch, differencing, reject, ids;
    const char *tir, *road;
} host_opts;

/* the host: ids tyres (1, 2, ...) stepped in turn; the run of id 1 into out[0], of id 2 into out[1] */
static int host_run(host *H, const host_opts *o, run *out)
{
    result r;
    for (int id = 1; id <= o->ids; ++id) {
        call(H, ROTYRE_STI_SIZING, id, o->iswtch, 0.0, NULL, NULL, NULL, &r);
        call(H, ROTYRE_STI_INIT, id, o->iswtch, 0.0, NULL, o->tir, o->road, &r);
        if (r.ierr) return fprintf(stderr, "init: %s\n", r.tyrmod), -1;
        fprintf(stderr, "init %d: %s\n", id, r.tyrmod);
    }
    for (int i = 0; i < N_OUT; ++i) {
        const double t = i * H_HOST;
        for (int id = 1; id <= o->ids; ++id) {
            wheel w;
            if (o->reject && i % 3 == 0 && i > 0) { /* a longer step first, rejected */
                wheel_at(t + 0.6 * H_HOST, 2e-4, &w);
                call(H, ROTYRE_STI_NORMAL, id, o->iswtch, t + 0.6 * H_HOST, &w, NULL, NULL, &r);
                if (r.ierr > 1) return fprintf(stderr, "t = %g (rejected step): %s\n", t, r.tyrmod), -1;
            }
            wheel_at(t, 0.0, &w);
            call(H, ROTYRE_STI_NORMAL, id, o->iswtch, t, &w, NULL, NULL, &r);
            if (r.ierr > 1) return fprintf(stderr, "t = %g: IERR %d %s\n", t, r.ierr, r.tyrmod), -1;
            const result keep = r;
            if (o->differencing) {
                wheel wp = w;
                wp.dis[2] += 1e-6;
                call(H, ROTYRE_STI_DIFFERENCING, id, o->iswtch, t, &wp, NULL, NULL, &r);
                if (r.ierr > 1) return fprintf(stderr, "t = %g (differencing): %s\n", t, r.tyrmod), -1;
                wp = w, wp.vel[2] += 1e-3;
                call(H, ROTYRE_STI_DIFFERENCING, id, o->iswtch, t, &wp, NULL, NULL, &r);
            }
            call(H, ROTYRE_STI_STEP_ACCEPTED, id, o->iswtch, t, &w, NULL, NULL, &r);
            if (r.ierr > 1) return fprintf(stderr, "t = %g (accept): %s\n", t, r.tyrmod), -1;
            run *ro = &out[id - 1];
            ro->Fx[i] = keep.F[0], ro->Fz[i] = keep.F[2], ro->My[i] = keep.M[1];
        }
    }
    for (int id = 1; id <= o->ids; ++id) call(H, ROTYRE_STI_END, id, o->iswtch, N_OUT * H_HOST, NULL, NULL, NULL, &r);
    return 0;
}

static int same(const run *a, const run *b)
{
    return !memcmp(a->Fx, b->Fx, sizeof a->Fx) && !memcmp(a->Fz, b->Fz, sizeof a->Fz) && !memcmp(a->My, b->My, sizeof a->My);
}

static double swing(const double *y)
{
    double lo = y[0], hi = y[0];
    for (int i = 1; i < N_OUT; ++i) lo = fmin(lo, y[i]), hi = fmax(hi, y[i]);
    return hi - lo;
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: %s LIB SRC SCRATCH [TYRE.tir]\n", argv[0]);
        return 2;
    }
    const char *src = argv[2], *scratch = argv[3];
    char tir0[4096], tir_fast[4096], tir_shell[4096], cleat[4096], cache[4096], block[4600];
    if (argc > 4) snprintf(tir0, sizeof tir0, "%s", argv[4]);
    else snprintf(tir0, sizeof tir0, "%s/data/tyres/test_coarse.tir", src);
    const char *tag = argc > 4 ? "given" : "coarse";
    snprintf(tir_fast, sizeof tir_fast, "%s/sti_fast_mode_%s.tir", scratch, tag);
    snprintf(tir_shell, sizeof tir_shell, "%s/sti_fast_shell_%s.tir", scratch, tag);
    snprintf(cache, sizeof cache, "%s/fast-cache-%s-XXXXXX", scratch, tag);
    CHECK(mkdtemp(cache) != NULL); /* a fresh cache directory: the library's build writes it */
    snprintf(cleat, sizeof cleat, "%s/data/roads/cleat_4x200.rdf", src);
    snprintf(block, sizeof block, "[FAST]\nSPEED              = 10.0\nCACHE_DIR          = '%s'\n", cache);
    CHECK(write_tyre_copy(tir_fast, tir0, "FAST", NULL, block) == 0);
    CHECK(write_tyre_copy(tir_shell, tir0, "SHELL", NULL, block) == 0);
    host H;
    if (open_host(&H, argv[1])) return 1;

    /* the library's fast tyre, as the plugin builds it (and its cache) */
    rotyre_tyre *tyre = rotyre_tyre_new();
    rotyre_fast *f = rotyre_fast_new();
    rotyre_road *road = rotyre_road_new();
    CHECK(rotyre_tyre_load(tyre, tir_fast) >= 0);
    CHECK(rotyre_road_load(road, cleat) >= 0);
    rotyre_fast_opts fo;
    rotyre_fast_opts_default(&fo);
    fo.cache_dir = cache;
    int st = rotyre_fast_build(f, tyre, &fo);
    CHECK_MSG(st == ROTYRE_OK, "%s %s", rotyre_last_error(f), rotyre_warnings(f));
    if (st != ROTYRE_OK) return 1;
    rotyre_fast_info fi;
    rotyre_fast_get_info(f, &fi);
    axle_h = fi.axle_height, omega0 = fi.omega0;
    fprintf(stderr, "fast tyre: %d vectors, %d states, %.6g N at %.4g m/s, axle %.6f m, Omega0 %.4f rad/s, built in %.1f s\n",
            fi.basis_vectors, fi.states, fi.load, fi.speed, axle_h, omega0, fi.build_s);
    struct stat sb0, sb1;
    CHECK(stat(rotyre_fast_cache_file(f), &sb0) == 0);
    static run lib, lib_free, a[2], b[2], c[2], d[2];
    CHECK(library_run(f, road, 0, &lib) == 0);
    CHECK(library_run(f, road, 1, &lib_free) == 0);
    fprintf(stderr, "library: Fx swing %.1f N, Fz swing %.1f N over the cleat\n", swing(lib.Fx), swing(lib.Fz));
    CHECK(swing(lib.Fz) > 100);

    /* 1 */
    host_opts oa = {0, 0, 0, 1, tir_fast, cleat};
    CHECK(host_run(&H, &oa, a) == 0);
    CHECK_MSG(same(&a[0], &lib), "MODEL = 'FAST': the plugin differs from the library (Fz %.9g / %.9g at 40 ms)",
              a[0].Fz[40], lib.Fz[40]);
    /* the plugin took the library's cache file: not rewritten */
    CHECK(stat(rotyre_fast_cache_file(f), &sb1) == 0);
    CHECK_MSG(sb1.st_mtim.tv_sec == sb0.st_mtim.tv_sec && sb1.st_mtim.tv_nsec == sb0.st_mtim.tv_nsec,
              "the plugin rewrote the cache file %s", rotyre_fast_cache_file(f));
    /* 2 */
    host_opts ob = {0, 1, 1, 1, tir_fast, cleat};
    CHECK(host_run(&H, &ob, b) == 0);
    CHECK_MSG(same(&b[0], &a[0]), "differencing and rejected steps changed the run (Fz %.9g / %.9g at 40 ms)",
              b[0].Fz[40], a[0].Fz[40]);
    /* 3 */
    host_opts oc = {0, 1, 1, 2, tir_fast, cleat};
    CHECK(host_run(&H, &oc, c) == 0);
    CHECK_MSG(same(&c[0], &a[0]) && same(&c[1], &a[0]), "two tyres in turn differ from one");
    /* 4 */
    host_opts od = {32, 0, 0, 1, tir_shell, cleat};
    CHECK(host_run(&H, &od, d) == 0);
    CHECK_MSG(same(&d[0], &lib_free), "ISWTCH 32: differs from the library's free rim (Fz %.9g / %.9g at 40 ms)",
              d[0].Fz[40], lib_free.Fz[40]);
    result r;
    call(&H, ROTYRE_STI_INIT, 9, 42, 0.0, NULL, tir_shell, cleat, &r);
    fprintf(stderr, "ISWTCH 42: IERR %d: %s\n", r.ierr, r.tyrmod);
    CHECK(r.ierr == ROTYRE_STI_FATAL && strstr(r.tyrmod, "3 = FAST"));
    call(&H, ROTYRE_STI_END, 9, 42, 0.0, NULL, NULL, NULL, &r);
    CHECK(H.count() == 0);
    remove(rotyre_fast_cache_file(f));
    rmdir(cache);
    rotyre_fast_free(f);
    rotyre_road_free(road);
    rotyre_tyre_free(tyre);
    CHECK_DONE();
}
