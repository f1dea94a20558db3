/*
 * Several tyres on several host threads at once, as an MBS host with a four-wheel vehicle and
 * a parallel solver drives them (issue 21, docs/sti.md "Tyre instances and threads"):
 *
 *   test_sti_stress LIB SRC SCRATCH iso   [CYCLES] [RUNS]  SHELL tyres on the ISO 8608 road
 *   test_sti_stress LIB SRC SCRATCH modal [CYCLES] [RUNS]  LINEAR tyres with INTEGRATOR 'MODAL'
 *   test_sti_stress LIB SRC SCRATCH random                 the host's random() sequence is the
 *                                                          same with and without a tyre start
 *
 * 4 host threads, each with 4 tyres of its own; every cycle inits its tyres (which reads the
 * property file and synthesises the ISO road through FFTW's planner), starts them (a static
 * equilibrium: the sparse LU's nested-dissection ordering goes through METIS, which calls
 * libc srand()/rand(); in modal mode the modes of A through ARPACK, which keeps Fortran SAVE
 * state between calls), steps them and ends them. Every force of every step must be
 * bit-identical to a sequential run of the same case, with no error from any call.
 *
 * The tyre is a copy of the coarse test tyre on a 12 x 6-interval mesh (the interface alone is
 * tested, hundreds of starts must fit in CI): this is not a tyre result.
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rotyre/rotyre.h"
#include "rotyre/rotyre_sti.h"
#include "sti_host_abi.h"
#include "wall_clock.h"

#define NTHREAD 4
#define NTYRE 4  /* per thread */
#define NCASE 4  /* distinct wheel motions */
#define NSTEP 3  /* host steps per cycle after the start */
#define DT 1e-3
#define MAX_CYCLES 64

typedef struct motion {
    double h, V, x0; /* axle height, forward speed, start x */
} motion;

/* four wheels of one vehicle: a little different heights about h0 (set per mode: about 4000 N),
 * the same speed (the linear model's), at the start of the ISO road (its 5 m fade-in) */
static motion CASES[NCASE] = {{0.0, 10.0, 0.5}, {0.001, 10.0, 0.5}, {-0.001, 10.0, 0.8}, {0.0, 10.0, 1.1}};

static void set_axle_height(double h0)
{
    for (int k = 0; k < NCASE; ++k) CASES[k].h += h0;
}
#define ROLLING_RADIUS 0.311

typedef struct samples {
    double F[NSTEP + 1][3], M[NSTEP + 1][3];
} samples;

typedef struct job {
    host *H;
    pthread_barrier_t *together; /* the threads' inits and starts begin at once (NULL: alone) */
    const char *tir, *road;
    int iswtch;
    int thread, cycles;
    samples got[MAX_CYCLES][NTYRE];
    int errors;
    char first_error[SLEN + 64];
} job;

static char tir_shell[4096], tir_modal[4096], road_iso[4096], model_mat[4096];

static void wheel_of(const motion *m, double t, wheel *w)
{
    memset(w, 0, sizeof *w);
    w->dis[0] = m->x0 + m->V * t, w->dis[2] = m->h;
    w->tramat[0] = w->tramat[4] = w->tramat[8] = 1.0;
    w->vel[0] = m->V;
    w->omegar = m->V / ROLLING_RADIUS;
    w->angtwc = w->omegar * t;
}

static int case_of(int thread, int tyre)
{
    return (thread + tyre) % NCASE;
}

static void note_error(job *j, const char *what, const result *r)
{
    if (!j->errors++) snprintf(j->first_error, sizeof j->first_error, "%s: IERR %d %s", what, r->ierr, r->tyrmod);
}

/* one cycle of one thread's tyres: init all, start all, step all interleaved, end all */
static void cycle(job *j, int c, const int id[NTYRE])
{
    result r;
    wheel w;
    if (j->together) pthread_barrier_wait(j->together); /* a host initialising its wheels in parallel */
    for (int k = 0; k < NTYRE; ++k) {
        call(j->H, ROTYRE_STI_SIZING, id[k], j->iswtch, 0.0, NULL, NULL, NULL, &r);
        call(j->H, ROTYRE_STI_INIT, id[k], j->iswtch, 0.0, NULL, j->tir, j->road, &r);
        if (r.ierr) note_error(j, "init", &r);
    }
    if (j->together) pthread_barrier_wait(j->together);
    for (int s = 0; s <= NSTEP; ++s)
        for (int k = 0; k < NTYRE; ++k) {
            const motion *m = &CASES[case_of(j->thread, k)];
            const double t = s * DT;
            wheel_of(m, t, &w);
            call(j->H, ROTYRE_STI_NORMAL, id[k], j->iswtch, t, &w, NULL, NULL, &r);
            if (r.ierr) note_error(j, s ? "step" : "start", &r);
            memcpy(j->got[c][k].F[s], r.F, sizeof r.F);
            memcpy(j->got[c][k].M[s], r.M, sizeof r.M);
            wheel wp = w; /* a differencing call, as a host's Jacobian makes */
            wp.dis[2] += 1e-6;
            call(j->H, ROTYRE_STI_DIFFERENCING, id[k], j->iswtch, t, &wp, NULL, NULL, &r);
            if (r.ierr) note_error(j, "differencing", &r);
            call(j->H, ROTYRE_STI_STEP_ACCEPTED, id[k], j->iswtch, t, &w, NULL, NULL, &r);
            if (r.ierr) note_error(j, "accept", &r);
        }
    for (int k = 0; k < NTYRE; ++k) {
        call(j->H, ROTYRE_STI_END, id[k], j->iswtch, NSTEP * DT, NULL, NULL, NULL, &r);
        if (r.ierr) note_error(j, "end", &r);
    }
}

static void *thread_main(void *arg)
{
    job *j = arg;
    int id[NTYRE];
    for (int k = 0; k < NTYRE; ++k) id[k] = 1000 + NTYRE * j->thread + k;
    for (int c = 0; c < j->cycles; ++c) cycle(j, c, id);
    return NULL;
}

/* the reference: each case once, on the main thread (thread 0's tyres: case_of(0, k) = k) */
static int sequential(host *H, const char *tir, const char *road, int iswtch, samples ref[NCASE])
{
    static job j;
    memset(&j, 0, sizeof j);
    j.H = H, j.tir = tir, j.road = road, j.iswtch = iswtch, j.cycles = 1, j.thread = 0;
    const int id[NTYRE] = {7000, 7001, 7002, 7003};
    cycle(&j, 0, id);
    for (int k = 0; k < NCASE; ++k) ref[k] = j.got[0][k];
    if (j.errors) fprintf(stderr, "sequential run: %d errors, first: %s\n", j.errors, j.first_error);
    return j.errors ? -1 : 0;
}

static void stress(host *H, const char *tir, const char *road, int iswtch, int cycles, int runs)
{
    static samples ref[NCASE];
    CHECK(sequential(H, tir, road, iswtch, ref) == 0);
    CHECK(H->count() == 0);
    fprintf(stderr, "reference Fz at the start and after %d steps: %.6f, %.6f N (case 0)\n", NSTEP, ref[0].F[0][2],
            ref[0].F[NSTEP][2]);
    CHECK_MSG(ref[0].F[0][2] > 1000.0, "the tyre carries %g N: not on the road", ref[0].F[0][2]);
    static job jobs[NTHREAD];
    pthread_barrier_t together;
    CHECK(pthread_barrier_init(&together, NULL, NTHREAD) == 0);
    for (int run = 0; run < runs; ++run) {
        const double t0 = rt_wall_seconds();
        pthread_t th[NTHREAD];
        for (int t = 0; t < NTHREAD; ++t) {
            memset(&jobs[t], 0, sizeof jobs[t]);
            jobs[t] = (job){.H = H, .together = &together, .tir = tir, .road = road, .iswtch = iswtch, .thread = t, .cycles = cycles};
            CHECK(pthread_create(&th[t], NULL, thread_main, &jobs[t]) == 0);
        }
        for (int t = 0; t < NTHREAD; ++t) pthread_join(th[t], NULL);
        int errors = 0, differ = 0;
        double worst = 0.0;
        for (int t = 0; t < NTHREAD; ++t) {
            if (jobs[t].errors) fprintf(stderr, "run %d thread %d: %d errors, first: %s\n", run, t, jobs[t].errors,
                                        jobs[t].first_error);
            errors += jobs[t].errors;
            for (int c = 0; c < cycles; ++c)
                for (int k = 0; k < NTYRE; ++k) {
                    const samples *g = &jobs[t].got[c][k], *want = &ref[case_of(t, k)];
                    if (memcmp(g, want, sizeof *g)) ++differ;
                    for (int s = 0; s <= NSTEP; ++s)
                        for (int i = 0; i < 3; ++i)
                            worst = fmax(worst, fabs(g->F[s][i] - want->F[s][i]) / fabs(want->F[0][2]));
                }
        }
        fprintf(stderr,
                "run %d: %d threads x %d tyres x %d cycles in %.1f s: %d errors, %d of %d tyre runs not "
                "bit-identical to the sequential one (largest difference %.3g of Fz)\n",
                run, NTHREAD, NTYRE, cycles, rt_wall_seconds() - t0, errors, differ, NTHREAD * NTYRE * cycles, worst);
        CHECK(errors == 0);
        CHECK(differ == 0);
        CHECK(H->count() == 0);
    }
    pthread_barrier_destroy(&together);
}

/* the coarse test tyre on a 12 x (1+1+1+2+1+1+1) mesh; extra lines go after [LINEARISATION] */
static int write_tyre(const char *path, const char *src, const char *model, const char *lin_lines)
{
    FILE *in = fopen(src, "r"), *out = fopen(path, "w");
    char line[1024];
    int ok = in && out;
    while (ok && fgets(line, sizeof line, in)) {
        if (!strncmp(line, "NC ", 3))
            fputs("NC                 = 12\n", out);
        else if (!strncmp(line, "NL_SIDEWALL ", 12))
            fputs("NL_SIDEWALL        = 1\n", out);
        else if (!strncmp(line, "NL_CROWN ", 9))
            fputs("NL_CROWN           = 2\n", out);
        else if (!strncmp(line, "MODEL ", 6))
            fprintf(out, "MODEL              = '%s'\n", model);
        else
            fputs(line, out);
        if (!strncmp(line, "[LINEARISATION]", 15)) fputs(lin_lines, out);
    }
    if (in) fclose(in);
    if (out && fclose(out)) ok = 0;
    return ok ? 0 : -1;
}

/* the model file of the modal tyres: linearised once through the library, at the cases' speed;
 * the cases move about its axle height */
static int write_model(void)
{
    rotyre_tyre *t = rotyre_tyre_new();
    rotyre_linear *m = rotyre_linear_new();
    rotyre_linearise_opts o = {.load = 4000.0, .speed = CASES[0].V, .patch_nx = -1, .patch_ny = -1, .rim_driven = 1};
    int st = !t || !m || rotyre_tyre_load(t, tir_shell) < 0;
    if (!st && rotyre_linearise(m, t, &o) < 0) st = fprintf(stderr, "linearise: %s\n", rotyre_last_error(m));
    if (!st && rotyre_linear_save(m, model_mat) < 0) st = fprintf(stderr, "save: %s\n", rotyre_last_error(m));
    rotyre_linear_info in;
    if (!st && rotyre_linear_get_info(m, &in) >= 0) {
        set_axle_height(in.axle_height);
        fprintf(stderr, "model: %d states, axle height %.6f m\n", in.nx, in.axle_height);
    }
    rotyre_linear_free(m);
    rotyre_tyre_free(t);
    return st ? -1 : 0;
}

/* srandom(s) and n draws of random() */
static void draws(unsigned s, long *v, int n)
{
    srandom(s);
    for (int i = 0; i < n; ++i) v[i] = random();
}

static void random_untouched(host *H)
{
    enum { N = 8 };
    long clean[N], around[N];
    draws(4242u, clean, N);
    /* the same seed, then a tyre start (its ordering runs METIS) between the draws */
    srandom(4242u);
    for (int i = 0; i < N / 2; ++i) around[i] = random();
    result r;
    wheel w;
    call(H, ROTYRE_STI_INIT, 77, 1, 0.0, NULL, tir_shell, "flat", &r);
    CHECK_MSG(r.ierr == 0, "%s", r.tyrmod);
    wheel_of(&CASES[0], 0.0, &w);
    call(H, ROTYRE_STI_NORMAL, 77, 1, 0.0, &w, NULL, NULL, &r);
    CHECK_MSG(r.ierr == 0 && r.F[2] > 1000.0, "start: IERR %d, Fz %g: %s", r.ierr, r.F[2], r.tyrmod);
    for (int i = N / 2; i < N; ++i) around[i] = random();
    call(H, ROTYRE_STI_END, 77, 1, 0.0, NULL, NULL, NULL, &r);
    int same = !memcmp(clean, around, sizeof clean);
    fprintf(stderr, "random() after srandom(4242): %ld %ld %ld %ld | %ld %ld %ld %ld without a tyre start\n", clean[0],
            clean[1], clean[2], clean[3], clean[4], clean[5], clean[6], clean[7]);
    fprintf(stderr, "                              %ld %ld %ld %ld | %ld %ld %ld %ld with one between: %s\n", around[0],
            around[1], around[2], around[3], around[4], around[5], around[6], around[7], same ? "same" : "DIFFERENT");
    CHECK(same);
    /* and a start does not depend on the host's state of random(): reseeded differently, same forces */
    double fz[2];
    for (int k = 0; k < 2; ++k) {
        srandom(k ? 99u : 1u);
        call(H, ROTYRE_STI_INIT, 78, 1, 0.0, NULL, tir_shell, "flat", &r);
        call(H, ROTYRE_STI_NORMAL, 78, 1, 0.0, &w, NULL, NULL, &r);
        fz[k] = r.F[2];
        call(H, ROTYRE_STI_END, 78, 1, 0.0, NULL, NULL, NULL, &r);
    }
    CHECK_MSG(fz[0] == fz[1], "Fz %.17g with srandom(1), %.17g with srandom(99)", fz[0], fz[1]);
}

int main(int argc, char **argv)
{
    if (argc < 5) {
        fprintf(stderr, "usage: %s LIB SRC SCRATCH iso|modal|random [CYCLES] [RUNS]\n", argv[0]);
        return 2;
    }
    const char *src = argv[2], *scratch = argv[3], *mode = argv[4];
    const int cycles = argc > 5 ? atoi(argv[5]) : 40, runs = argc > 6 ? atoi(argv[6]) : 1;
    if (cycles < 1 || cycles > MAX_CYCLES || runs < 1) {
        fprintf(stderr, "CYCLES 1..%d, RUNS >= 1\n", MAX_CYCLES);
        return 2;
    }
    char coarse[4096];
    snprintf(coarse, sizeof coarse, "%s/data/tyres/test_coarse.tir", src);
    snprintf(road_iso, sizeof road_iso, "%s/data/roads/iso8608_C_two_track.rdf", src);
    snprintf(tir_shell, sizeof tir_shell, "%s/sti_stress_shell_%s.tir", scratch, mode);
    snprintf(tir_modal, sizeof tir_modal, "%s/sti_stress_modal.tir", scratch);
    snprintf(model_mat, sizeof model_mat, "%s/sti_stress_model.mat", scratch);
    CHECK(write_tyre(tir_shell, coarse, "SHELL", "") == 0);
    host H;
    if (open_host(&H, argv[1])) return 1;
    const double t0 = rt_wall_seconds();
    if (!strcmp(mode, "iso")) {
        set_axle_height(0.3068 - 0.0084); /* the tyre's inflated radius less its deflection at 4000 N */
        stress(&H, tir_shell, road_iso, 1, cycles, runs);
    } else if (!strcmp(mode, "modal")) {
        CHECK(write_tyre(tir_modal, coarse, "LINEAR",
                         "MODEL_FILE         = 'sti_stress_model.mat'\nINTEGRATOR         = 'MODAL'\n") == 0);
        CHECK(write_model() == 0);
        stress(&H, tir_modal, road_iso, 1, cycles, runs);
    } else if (!strcmp(mode, "random")) {
        set_axle_height(0.3068 - 0.0084);
        random_untouched(&H);
    } else {
        return 2;
    }
    fprintf(stderr, "%s: %.1f s\n", mode, rt_wall_seconds() - t0);
    CHECK_DONE();
}
