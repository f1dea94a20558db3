/*
 * Road evaluation speed on one core: a plank, an ISO 8608 3D grid and the OpenCRG belgian
 * block. Two query patterns:
 *   patch  - a tyre's contact patch (20 x 10 points over 0.2 m x 0.15 m) advancing 1 mm
 *            per step, one warm-start hint per point: what a tyre model asks for;
 *   random - uniform points over the road (no locality, no hints): the cache-hostile bound.
 * Prints a table; with --json one JSON object of the figures. Not a test.
 *   roads [--json] [--crg FILE] [--seconds S]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "malloc_policy.h"
#include "road.h"
#include "rotyre/rotyre.h"

#ifndef ROTYRE_SOURCE_DIR
#define ROTYRE_SOURCE_DIR "."
#endif

#define NPATCH_X 20
#define NPATCH_Y 10
#define NPATCH (NPATCH_X * NPATCH_Y)
#define NPTS (NPATCH * 4096) /* ~820k points: 4096 patch positions */

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct result {
    const char *road, *pattern, *evaluator, *key;
    double evals, seconds;
} result;

static result results[16];
static int nres;

static volatile double sink;

/* point sets */
typedef struct pts {
    double *x, *y;
    int n;
    int patch; /* 1: consecutive blocks of NPATCH belong to one patch position */
} pts;

static uint64_t rng_state = 0x2545F4914F6CDD1DULL;
static double urand(void)
{
    rng_state ^= rng_state << 13, rng_state ^= rng_state >> 7, rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * 0x1.0p-53;
}

static void make_patch(pts *p, double x0, double y0)
{
    p->n = NPTS, p->patch = 1;
    for (int s = 0, k = 0; s < NPTS / NPATCH; ++s)
        for (int i = 0; i < NPATCH_X; ++i)
            for (int j = 0; j < NPATCH_Y; ++j, ++k) {
                p->x[k] = x0 + 0.001 * s + 0.2 * i / (NPATCH_X - 1) - 0.1;
                p->y[k] = y0 + 0.15 * j / (NPATCH_Y - 1) - 0.075;
            }
}

static void make_random(pts *p, double x0, double x1, double y0, double y1)
{
    p->n = NPTS, p->patch = 0;
    for (int k = 0; k < NPTS; ++k) p->x[k] = x0 + (x1 - x0) * urand(), p->y[k] = y0 + (y1 - y0) * urand();
}

/* rt_road_sample_at over the points, repeated for at least `secs` */
static void run_sample(const rt_road *r, const pts *p, double secs, const char *road, const char *key)
{
    rt_road_hint hints[NPATCH];
    memset(hints, 0, sizeof hints);
    double acc = 0.0, t0 = now(), t;
    long n = 0;
    do {
        for (int k = 0; k < p->n; ++k) {
            rt_road_sample s;
            rt_road_sample_at(r, 0.0, p->x[k], p->y[k], p->patch ? &hints[k % NPATCH] : NULL, &s);
            acc += s.z + s.dzdx;
        }
        n += p->n;
        t = now() - t0;
    } while (t < secs);
    sink = acc;
    results[nres++] = (result){road, p->patch ? "patch" : "random", "rt_road_sample_at", key, (double)n, t};
}

/* the raw grid evaluator */
static void run_grid(const rt_grid *g, const pts *p, double secs, const char *road, const char *key)
{
    double acc = 0.0, t0 = now(), t;
    long n = 0;
    do {
        for (int k = 0; k < p->n; ++k) {
            double z, gx, gy;
            rt_grid_eval(g, p->x[k], p->y[k], &z, &gx, &gy);
            acc += z + gx + gy;
        }
        n += p->n;
        t = now() - t0;
    } while (t < secs);
    sink = acc;
    results[nres++] = (result){road, p->patch ? "patch" : "random", "rt_grid_eval", key, (double)n, t};
}

int main(int argc, char **argv)
{
    rt_malloc_policy_for_programs(); /* base/malloc_policy.h */
    int json = 0;
    double secs = 0.5;
    const char *crg = ROTYRE_SOURCE_DIR "/tests/data/opencrg/crg-bin/belgian_block.crg";
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "--crg") && i + 1 < argc) crg = argv[++i];
        else if (!strcmp(argv[i], "--seconds") && i + 1 < argc) secs = atof(argv[++i]);
        else {
            fprintf(stderr, "usage: roads [--json] [--crg FILE] [--seconds S]\n");
            return 2;
        }
    }
    pts p = {malloc(NPTS * sizeof(double)), malloc(NPTS * sizeof(double)), 0, 0};
    rt_road *r = rt_road_new();
    if (!p.x || !p.y || !r) return 1;

    /* plank: the paper's 4 mm x 200 mm trapeze; the patch rolls across it */
    rt_plank pl = {.height = 0.004, .start = 1.0, .length = 0.2, .bevel_length = 0.004, .bevel_height = 0.004,
                   .mu_factor = 1.0};
    if (rt_road_set_plank(r, &pl)) return 1;
    make_patch(&p, -1.0, 0.0);
    run_sample(r, &p, secs, "plank 4x200 mm", "plank_patch");

    /* ISO 8608 class C 3D grid, 200 m x 4 m on a 2 cm grid (10001 x 201 nodes, 16 MB) */
    rt_iso8608 iso;
    rt_iso8608_defaults(&iso, 'C');
    iso.mode = RT_ISO_GRID, iso.length = 200.0, iso.width = 4.0, iso.dx = iso.dy = 0.02, iso.seed = 3;
    double ts = now();
    if (rt_road_set_iso8608(r, &iso)) {
        fprintf(stderr, "roads: %s\n", rotyre_last_error(r));
        return 1;
    }
    const double synth = now() - ts;
    const rt_grid *g = rt_road_grid(r);
    make_patch(&p, 10.0, 0.3);
    run_grid(g, &p, secs, "ISO 8608 C grid", "grid_patch_raw");
    run_sample(r, &p, secs, "ISO 8608 C grid", "grid_patch");
    make_random(&p, 0.0, 200.0, -2.0, 2.0);
    run_grid(g, &p, secs, "ISO 8608 C grid", "grid_random_raw");
    run_sample(r, &p, secs, "ISO 8608 C grid", "grid_random");

    /* OpenCRG belgian block (if the sample file is there) */
    int have_crg = 0;
    FILE *f = fopen(crg, "rb");
    if (f) {
        fclose(f);
        if (rt_road_load(r, crg) >= 0 && rt_road_get_kind(r) == RT_ROAD_CRG) {
            have_crg = 1;
            /* patch along the reference line in (u, v), mapped to x, y once */
            const double u0 = 731.0, v0 = 0.3;
            for (int s = 0, k = 0; s < NPTS / NPATCH; ++s)
                for (int i = 0; i < NPATCH_X; ++i)
                    for (int j = 0; j < NPATCH_Y; ++j, ++k) {
                        double u = u0 + 0.001 * s + 0.2 * i / (NPATCH_X - 1) - 0.1;
                        double v = v0 + 0.15 * j / (NPATCH_Y - 1) - 0.075;
                        rt_road_eval_uv(r, u, v, &p.x[k], &p.y[k], NULL);
                    }
            p.patch = 1;
            run_sample(r, &p, secs, "belgian_block.crg", "crg_patch");
            for (int k = 0; k < NPTS; ++k)
                rt_road_eval_uv(r, 730.0 + 10.0 * urand(), -1.7 + 3.4 * urand(), &p.x[k], &p.y[k], NULL);
            p.patch = 0;
            run_sample(r, &p, secs, "belgian_block.crg", "crg_random");
        } else {
            fprintf(stderr, "roads: %s: %s\n", crg, rotyre_last_error(r));
        }
    }

    if (json) {
        printf("{\"grid_nx\": %d, \"grid_ny\": %d, \"grid_synthesis_s\": %.4f", g ? 10001 : 0, g ? 201 : 0, synth);
        for (int i = 0; i < nres; ++i)
            printf(", \"%s_%s_evals_per_s\": %.6g", results[i].key,
                   strcmp(results[i].evaluator, "rt_grid_eval") ? "sample_at" : "grid_eval",
                   results[i].evals / results[i].seconds);
        printf(", \"crg\": %s}\n", have_crg ? "true" : "false");
    } else {
        printf("road evaluation on one core (ISO grid: 10001 x 201 nodes, synthesised in %.3f s)\n", synth);
        printf("%-20s %-8s %-19s %12s %8s %12s\n", "road", "pattern", "evaluator", "evaluations", "seconds",
               "Mevals/s");
        for (int i = 0; i < nres; ++i)
            printf("%-20s %-8s %-19s %12.0f %8.3f %12.2f\n", results[i].road, results[i].pattern, results[i].evaluator,
                   results[i].evals, results[i].seconds, results[i].evals / results[i].seconds * 1e-6);
        if (!have_crg) printf("belgian_block.crg: skipped (not found: %s)\n", crg);
    }
    rt_road_free(r);
    free(p.x), free(p.y);
    return 0;
}
