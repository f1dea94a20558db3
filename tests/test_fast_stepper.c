/*
 * The fast tyre through the public API (rotyre_fast, rotyre_fast_stepper; docs/theory.md §19.7,
 * issue 24), on the tyre of argument 1 at its nominal load:
 *  (1) the cache: a second build reads the file the first wrote (from_cache, the same basis) and
 *      its stepper's outputs are bit-identical to the first's; a file of another key is refused;
 *  (2) standing: the start at the build's wheel centre gives the build's load; a poster (the
 *      road's own sine ground, 1 mm at 30 Hz) stepped by a host at 1 ms agrees with the model
 *      stepped directly (fast_model.h) to 1e-6 of the peak-to-peak;
 *  (3) the host's calls: rejected steps, differencing evaluations and repeated calls leave the
 *      accepted trajectory bit-identical to a plain run; host steps off the grid (0.25 ms) give
 *      the grid run's outputs at the grid times;
 *  (4) two steppers on one fast tyre on two threads: bit-identical to one thread;
 *  (5) rolling at 10 m/s over the 4 x 200 mm cleat, the host carrying the wheel centre along the
 *      road (driven at the operating spin, and free): the same forces as the model stepped
 *      directly with the road moving under it (rms difference below 1e-4 of the peak-to-peak);
 *  (6) the carrier's acceleration: the wheel centre shaken vertically (0.5 mm at 15 Hz) on the
 *      standing tyre against the road shaken the other way: the difference of Fz is the inertia
 *      of the carcass the basis carries, within 15 % of -m a with m the tyre's free mass.
 * Usage: test_fast_stepper TYRE.tir CLEAT.rdf (the shipped tyre in CI, the coarse one for the sanitizers)
 */
#include <lapacke.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "fast_cache.h"
#include "fast_handle.h"
#include "fast_model.h"
#include "tyre_internal.h"

#define HOST_DT 1e-3
#define POSTER_T 0.1

/* the host's carrier: upright, heading +x, at c moving at v */
static rotyre_wheel_state wheel(const double c[3], const double v[3], double spin)
{
    rotyre_wheel_state k;
    memset(&k, 0, sizeof k);
    memcpy(k.c, c, sizeof k.c), memcpy(k.v, v, sizeof k.v);
    k.R[0] = k.R[4] = k.R[8] = 1.0;
    k.spin = spin;
    return k;
}

/* a standing host run at host step dt: Fz at every host time into fz (n) */
static int poster_run(const rotyre_fast *f, const rotyre_road *road, double dt, int n, double *fz)
{
    rotyre_fast_stepper *s = rotyre_fast_stepper_new();
    const double v0[3] = {0, 0, 0};
    rotyre_wheel_state k = wheel(f->O.centre, v0, 0.0);
    rotyre_wheel_output out;
    int st = rotyre_fast_stepper_start(s, f, road, 0.0, &k, 0, &out);
    if (st >= 0) fz[0] = out.F[2];
    for (int i = 1; i < n && st >= 0; ++i) {
        st = rotyre_fast_stepper_advance(s, i * dt, &k, &out);
        if (st >= 0) st = rotyre_fast_stepper_accept(s);
        fz[i] = out.F[2];
    }
    if (st < 0) fprintf(stderr, "poster run: %s\n", rotyre_last_error(s));
    rotyre_fast_stepper_free(s);
    return st;
}

typedef struct thread_job {
    const rotyre_fast *f;
    const rotyre_road *road;
    int n, st;
    double *fz;
} thread_job;

static void *thread_main(void *p)
{
    thread_job *j = p;
    j->st = poster_run(j->f, j->road, HOST_DT, j->n, j->fz);
    return NULL;
}

static double peak_to_peak(const double *a, int n)
{
    double lo = a[0], hi = a[0];
    for (int i = 1; i < n; ++i) lo = fmin(lo, a[i]), hi = fmax(hi, a[i]);
    return hi - lo;
}

static double rms_diff(const double *a, const double *b, int n)
{
    double s = 0;
    for (int i = 0; i < n; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return sqrt(s / n);
}

/* (5) the host over the cleat against the model with the road moving; Fx, Fz rms differences */
static void rolling_cleat(const rotyre_fast *f, const rotyre_road *cleat, int free_rim)
{
    const rt_fast_op *O = &f->O;
    const double V = O->speed, x0 = 0.75, T = 0.07, tau0 = x0 / V; /* the cleat at 1.0-1.2 m */
    const int n = (int)(T / HOST_DT + 0.5) + 1;
    double *fx = calloc((size_t)n, sizeof *fx), *fz = calloc((size_t)n, sizeof *fz);
    double *gx = calloc((size_t)n, sizeof *gx), *gz = calloc((size_t)n, sizeof *gz);
    /* the model directly: the carrier at the operating point's centre, the road moving at -V */
    rt_fast_model F;
    rt_err e = {{0}};
    int st = rt_fast_model_init(&F, O, &f->md, (const rt_road *)cleat, tau0, f->time_step, &e);
    if (!st && free_rim == 0) {
        st = rt_fast_model_prescribe_spin(&F, 1, &e);
        F.spin_dev = 0.0;
    }
    const int per = (int)(HOST_DT / f->time_step + 0.5);
    for (int i = 0; i < n && !st; ++i) {
        for (int k = 0; k < (i ? per : 0) && !st; ++k) st = rt_fast_model_step(&F, &e);
        if (i == 0) st = rt_fast_model_evaluate(&F, &e);
        fx[i] = F.spindle[0], fz[i] = F.spindle[2];
    }
    CHECK_MSG(!st, "direct: %s", e.msg);
    rt_fast_model_free(&F);
    /* the host: the wheel centre moving at V over the still road, the same road point below it */
    rotyre_fast_stepper *s = rotyre_fast_stepper_new();
    const double v[3] = {V, 0, 0};
    rotyre_wheel_output out;
    for (int i = 0; i < n && !st; ++i) {
        const double t = tau0 + i * HOST_DT;
        const double c[3] = {O->centre[0] + V * t, O->centre[1], O->centre[2]};
        rotyre_wheel_state k = wheel(c, v, O->omega0);
        if (i == 0) {
            st = rotyre_fast_stepper_start(s, f, cleat, t, &k, free_rim, &out);
            st = st > 0 ? 0 : st;
        } else {
            st = rotyre_fast_stepper_advance(s, t, &k, &out);
            if (st >= 0) st = rotyre_fast_stepper_accept(s);
        }
        gx[i] = out.F[0], gz[i] = out.F[2];
    }
    CHECK_MSG(st >= 0, "host: %s", rotyre_last_error(s));
    const double px = peak_to_peak(fx, n), pz = peak_to_peak(fz, n), rx = rms_diff(fx, gx, n), rz = rms_diff(fz, gz, n);
    fprintf(stderr, "rolling cleat (%s rim): Fx peak-to-peak %.1f N, host - direct rms %.3g N; Fz %.1f N, %.3g N\n",
            free_rim ? "free" : "driven", px, rx, pz, rz);
    CHECK_MSG(px > 200 && pz > 200, "the cleat did not load the tyre: Fx %.1f, Fz %.1f N peak-to-peak", px, pz);
    CHECK_MSG(rx < 1e-4 * px && rz < 1e-4 * pz, "host against direct: Fx %.3g N, Fz %.3g N rms", rx, rz);
    rotyre_fast_stepper_free(s);
    free(fx), free(fz), free(gx), free(gz);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_fast_stepper TYRE.tir CLEAT.rdf\n");
        return 2;
    }
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK_MSG(rotyre_tyre_load(t, argv[1]) >= 0, "%s", rotyre_last_error(t));
    char dir[] = "/tmp/rotyre_fast_cache_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    /* (1) build, then read back */
    rotyre_fast_opts o;
    rotyre_fast_opts_default(&o);
    o.speed = 0.0, o.cache_dir = dir;
    rotyre_fast *f = rotyre_fast_new(), *g = rotyre_fast_new();
    int st = rotyre_fast_build(f, t, &o);
    CHECK_MSG(st == ROTYRE_OK, "build: %s %s", rotyre_last_error(f), rotyre_warnings(f));
    if (st != ROTYRE_OK) return 1;
    rotyre_fast_info fi, gi;
    rotyre_fast_get_info(f, &fi);
    CHECK(!fi.from_cache);
    st = rotyre_fast_build(g, t, &o);
    CHECK_MSG(st == ROTYRE_OK, "from the cache: %s %s", rotyre_last_error(g), rotyre_warnings(g));
    rotyre_fast_get_info(g, &gi);
    fprintf(stderr, "standing fast tyre: %d vectors, %d active elements, %d states; built in %.1f s, read in %.3f s (%s)\n",
            fi.basis_vectors, fi.active_elements, fi.states, fi.build_s, gi.load_s, rotyre_fast_cache_file(g));
    CHECK(gi.from_cache && gi.basis_vectors == fi.basis_vectors && gi.states == fi.states);
    CHECK(memcmp(f->O.A, g->O.A, sizeof(double) * (size_t)fi.states * fi.states) == 0);
    /* a cache of another key (another load) is not taken: the file name differs; one renamed
     * over it is refused by its key and rebuilt */
    {
        rt_fast_basis B;
        rt_fast_op O;
        rt_err e = {{0}};
        CHECK(rt_fast_cache_load(rotyre_fast_cache_file(g), 12345, &B, &O, &e) == ROTYRE_E_INPUT);
        fprintf(stderr, "other key: %s\n", e.msg);
    }
    /* (2) standing poster */
    rotyre_road *road = rotyre_road_new();
    CHECK(rotyre_road_ground_sine(road, 1e-3, 30.0, 0.0) >= 0);
    const int n = (int)(POSTER_T / HOST_DT + 0.5) + 1;
    double *fz = calloc((size_t)n, sizeof *fz), *fz2 = calloc((size_t)n, sizeof *fz2), *fd = calloc((size_t)n, sizeof *fd);
    CHECK(poster_run(f, road, HOST_DT, n, fz) >= 0);
    {
        /* at rest on a still road at the build's wheel centre: the build's load */
        rotyre_road *still = rotyre_road_new();
        double f0;
        CHECK(poster_run(f, still, HOST_DT, 1, &f0) >= 0);
        CHECK_NEAR(f0, f->B.load, 1e-6 * f->B.load);
        rotyre_road_free(still);
    }
    CHECK(poster_run(g, road, HOST_DT, n, fz2) >= 0);
    CHECK_MSG(memcmp(fz, fz2, (size_t)n * sizeof *fz) == 0, "the cached tyre's run differs from the built one's");
    {
        rt_fast_model F;
        rt_err e = {{0}};
        st = rt_fast_model_init(&F, &f->O, &f->md, (const rt_road *)road, 0.0, f->time_step, &e);
        if (!st) st = rt_fast_model_static(&F, 0.0, &e);
        const int per = (int)(HOST_DT / f->time_step + 0.5);
        for (int i = 0; i < n && !st; ++i) {
            for (int k = 0; k < (i ? per : 0) && !st; ++k) st = rt_fast_model_step(&F, &e);
            fd[i] = F.spindle[2];
        }
        CHECK_MSG(!st, "%s", e.msg);
        rt_fast_model_free(&F);
        const double p = peak_to_peak(fd, n), r = rms_diff(fz, fd, n);
        fprintf(stderr, "poster: Fz peak-to-peak %.1f N, host - direct rms %.3g N\n", p, r);
        CHECK(p > 100);
        CHECK_MSG(r < 1e-6 * p, "host against direct: %.3g N of %.1f N", r, p);
    }
    /* (2b) the same poster with the ground given by the host at each step (the extended STI entry)
     * instead of the road's own: the ground between host samples is cubic Hermite, so the two
     * agree to its error at 30 Hz and 1 ms, (w h)^4 / 384 of the motion */
    {
        rotyre_road *still = rotyre_road_new();
        rotyre_fast_stepper *s = rotyre_fast_stepper_new();
        const double v0[3] = {0, 0, 0}, w = 2 * M_PI * 30.0;
        rotyre_wheel_state k = wheel(f->O.centre, v0, 0.0);
        rotyre_wheel_output out;
        double *fg = calloc((size_t)n, sizeof *fg);
        int gst = 0;
        for (int i = 0; i < n && gst >= 0; ++i) {
            const double tt = i * HOST_DT;
            rotyre_ground_state gs;
            memset(&gs, 0, sizeof gs);
            gs.R[0] = gs.R[4] = gs.R[8] = 1.0;
            gs.pos[2] = 1e-3 * sin(w * tt), gs.vel[2] = 1e-3 * w * cos(w * tt);
            rotyre_fast_stepper_set_ground(s, &gs);
            if (i == 0) gst = rotyre_fast_stepper_start(s, f, still, 0.0, &k, 0, &out);
            else if ((gst = rotyre_fast_stepper_advance(s, tt, &k, &out)) >= 0) gst = rotyre_fast_stepper_accept(s);
            fg[i] = out.F[2];
        }
        CHECK_MSG(gst >= 0, "%s", rotyre_last_error(s));
        const double r = rms_diff(fg, fz, n), p = peak_to_peak(fz, n);
        fprintf(stderr, "poster with the host's ground states: rms %.3g N of the road's own ground's %.1f N swing\n", r, p);
        CHECK_MSG(r < 1e-3 * p, "host ground against the road's ground: %.3g N", r);
        free(fg);
        rotyre_fast_stepper_free(s);
        rotyre_road_free(still);
    }
    /* (3) rejected steps, differencing, repeated calls */
    {
        rotyre_fast_stepper *s = rotyre_fast_stepper_new();
        const double v0[3] = {0, 0, 0};
        rotyre_wheel_state k = wheel(f->O.centre, v0, 0.0), kp = k;
        kp.c[2] += 1e-3, kp.v[2] = 0.05;
        rotyre_wheel_output out, tmp;
        int bad = 0;
        st = rotyre_fast_stepper_start(s, f, road, 0.0, &k, 0, &out);
        for (int i = 1; i < n && st >= 0; ++i) {
            if (i % 7 == 3) rotyre_fast_stepper_advance(s, i * HOST_DT, &kp, &tmp); /* rejected */
            st = rotyre_fast_stepper_advance(s, i * HOST_DT, &k, &out);
            if (i % 5 == 1) rotyre_fast_stepper_evaluate(s, &kp, &tmp), rotyre_fast_stepper_evaluate(s, &k, &tmp);
            if (i % 5 == 1 && tmp.F[2] != out.F[2]) bad++; /* evaluate at the pending k: the pending output */
            if (i % 3 == 0) rotyre_fast_stepper_advance(s, i * HOST_DT, &k, &out); /* the same call again */
            if (st >= 0) st = rotyre_fast_stepper_accept(s);
            if (out.F[2] != fz[i]) bad++;
            if (i % 11 == 0) rotyre_fast_stepper_evaluate(s, &kp, &tmp); /* differencing at the accepted state */
        }
        CHECK_MSG(st >= 0, "%s", rotyre_last_error(s));
        CHECK_MSG(bad == 0, "%d outputs differ from the plain run's", bad);
        /* a differencing evaluation is the step recomputed with the rim at its k: what an advance
         * to k gives (here the rim 1 mm up at 0.05 m/s over 1 ms: the inertia of the carcass
         * loads the tyre, as it would the shell's) */
        rotyre_fast_stepper_advance(s, n * HOST_DT, &k, &out);
        rotyre_fast_stepper_evaluate(s, &kp, &tmp);
        rotyre_wheel_output adv;
        rotyre_fast_stepper_advance(s, n * HOST_DT, &kp, &adv);
        fprintf(stderr, "differencing: the rim 1 mm up over the last step: Fz %.1f -> %.1f N\n", out.F[2], tmp.F[2]);
        CHECK(tmp.F[2] == adv.F[2] && tmp.F[0] == adv.F[0] && tmp.F[2] != out.F[2]);
        rotyre_fast_stepper_free(s);
        /* host steps of 0.25 ms: every second one on the grid of 0.5 ms */
        const int n4 = 4 * (n - 1) + 1;
        double *fq = calloc((size_t)n4, sizeof *fq);
        CHECK(poster_run(f, road, HOST_DT / 4, n4, fq) >= 0);
        double dmax = 0;
        for (int i = 0; i < n; ++i) dmax = fmax(dmax, fabs(fq[4 * i] - fz[i]));
        fprintf(stderr, "host at 0.25 ms: the grid times' Fz within %.3g N of the 1 ms run's\n", dmax);
        CHECK(dmax < 1e-6 * peak_to_peak(fz, n));
        free(fq);
    }
    /* (4) two threads */
    {
        thread_job j[2] = {{f, road, n, 0, calloc((size_t)n, sizeof(double))}, {f, road, n, 0, calloc((size_t)n, sizeof(double))}};
        pthread_t th[2];
        for (int q = 0; q < 2; ++q) pthread_create(&th[q], NULL, thread_main, &j[q]);
        for (int q = 0; q < 2; ++q) pthread_join(th[q], NULL);
        for (int q = 0; q < 2; ++q) {
            CHECK(j[q].st >= 0);
            CHECK_MSG(memcmp(j[q].fz, fz, (size_t)n * sizeof *fz) == 0, "thread %d differs from one thread", q);
            free(j[q].fz);
        }
    }
    /* (6) the carrier's acceleration against the road's: the wheel centre at c0 + a sin, the
     * road still, against the road at -a sin, the carrier still */
    {
        const double amp = 0.5e-3, fr = 15.0, w = 2 * M_PI * fr;
        rotyre_road *flat = rotyre_road_new(), *shake = rotyre_road_new();
        CHECK(rotyre_road_ground_sine(shake, -amp, fr, 0.0) >= 0);
        const int nn = (int)(0.2 / HOST_DT + 0.5) + 1;
        rotyre_fast_stepper *sa = rotyre_fast_stepper_new(), *sb = rotyre_fast_stepper_new();
        double num = 0, den = 0;
        for (int i = 0; i < nn; ++i) {
            const double tt = i * HOST_DT;
            double c[3], v[3] = {0, 0, amp * w * cos(w * tt)};
            memcpy(c, f->O.centre, sizeof c);
            c[2] += amp * sin(w * tt);
            const double v0[3] = {0, 0, 0};
            rotyre_wheel_state ka = wheel(c, v, 0.0), kb = wheel(f->O.centre, v0, 0.0);
            rotyre_wheel_output oa, ob;
            if (i == 0) {
                rotyre_fast_stepper_start(sa, f, flat, tt, &ka, 0, &oa);
                rotyre_fast_stepper_start(sb, f, shake, tt, &kb, 0, &ob);
                continue;
            }
            rotyre_fast_stepper_advance(sa, tt, &ka, &oa), rotyre_fast_stepper_accept(sa);
            rotyre_fast_stepper_advance(sb, tt, &kb, &ob), rotyre_fast_stepper_accept(sb);
            if (tt < 0.1) continue; /* the start's transient */
            /* least squares of the difference on the acceleration a = -amp w^2 sin */
            const double acc = -amp * w * w * sin(w * tt);
            num += (oa.F[2] - ob.F[2]) * acc, den += acc * acc;
        }
        const double meff = -num / den;
        /* the quasi-static answer of the reduced carcass to a unit upward acceleration of its
         * carrier: (Kr + Kc) eta = -pin_z, Fz = sx_z eta (the inertia shape is in the basis, so
         * this is the unreduced tangent's answer too) */
        const int m = f->B.m;
        double *K = malloc(sizeof(double) * (size_t)m * m), *eta = malloc(sizeof(double) * (size_t)m);
        lapack_int *piv = malloc(sizeof(lapack_int) * (size_t)m);
        for (size_t q = 0; q < (size_t)m * m; ++q) K[q] = f->B.kr[q] + f->B.kc[q];
        for (int q = 0; q < m; ++q) eta[q] = -f->B.pin[(size_t)m * 2 + q];
        CHECK(LAPACKE_dgesv(LAPACK_COL_MAJOR, m, 1, K, m, piv, eta, m) == 0);
        double fz1 = 0;
        for (int q = 0; q < m; ++q) fz1 += f->B.sx[6 * q + 2] * eta[q];
        const double mstat = -fz1;
        free(K), free(eta), free(piv);
        fprintf(stderr, "carrier shaken against road shaken at %.0f Hz: Fz difference = -%.3f kg x a; quasi-static %.3f kg "
                "(the free mass %.2f kg, part of it held by the road)\n", fr, meff, mstat, t->d.free_mass);
        /* 15 Hz against the vertical mode at 76 Hz: a dynamic amplification of 1.04 */
        CHECK_MSG(meff > 1.0 * mstat && meff < 1.10 * mstat, "inertia %.3f kg against %.3f kg quasi-static", meff, mstat);
        rotyre_fast_stepper_free(sa), rotyre_fast_stepper_free(sb);
        rotyre_road_free(flat), rotyre_road_free(shake);
    }
    free(fz), free(fz2), free(fd);
    rotyre_fast_free(g);
    /* (5) rolling */
    {
        rotyre_fast *r = rotyre_fast_new();
        o.speed = 10.0, o.cache_dir = NULL;
        st = rotyre_fast_build(r, t, &o);
        CHECK_MSG(st == ROTYRE_OK, "rolling build: %s", rotyre_last_error(r));
        rotyre_road *cleat = rotyre_road_new();
        CHECK_MSG(rotyre_road_load(cleat, argv[2]) >= 0, "%s", rotyre_last_error(cleat));
        if (st == ROTYRE_OK) rolling_cleat(r, cleat, 0), rolling_cleat(r, cleat, 1);
        rotyre_road_free(cleat);
        rotyre_fast_free(r);
    }
    /* the cache directory */
    remove(rotyre_fast_cache_file(f));
    rmdir(dir);
    rotyre_fast_free(f);
    rotyre_road_free(road);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
