/*
 * rotyre_campbell_run on worker threads (issue 22): every speed's steady state starts from the
 * static preload, so the table is the same for any number of workers, to the last bit, and a
 * speed's entry does not depend on the speeds before it (a one-speed table gives the same).
 * Coarse test tyre, 4000 N, 0, 10 and 20 m/s, 5-130 Hz; with 1, 2 and 3 workers.
 * Usage: test_campbell_jobs TYRE.tir
 */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "rotyre/rotyre.h"

#define NS 3
static const double speeds[NS] = {0, 10, 20};

typedef struct table {
    int n[NS];
    double spin[NS], fz[NS];
    double f[NS][400], z[NS][400];
} table;

static int run(rotyre_tyre *t, int jobs, const double *v, int ns, table *tb)
{
    rotyre_modes_opts o = {0, 5.0, 130.0, 0, 4000.0, 0, 0, NULL, jobs};
    rotyre_modes_result res[NS];
    const int st = rotyre_campbell_run(t, &o, v, ns, res);
    CHECK_MSG(st == ROTYRE_OK, "campbell with %d worker(s): %s", jobs, rotyre_last_error(t));
    if (st) return st;
    for (int s = 0; s < ns; ++s) {
        tb->n[s] = res[s].n, tb->spin[s] = res[s].steady.omega0, tb->fz[s] = res[s].steady.Fz;
        for (int k = 0; k < res[s].n && k < 400; ++k) tb->f[s][k] = res[s].modes[k].freq_hz, tb->z[s][k] = res[s].modes[k].damping_ratio;
    }
    return ROTYRE_OK;
}

/* entries s of a and sa of b, bit for bit */
static int same(const table *a, int s, const table *b, int sb)
{
    if (a->n[s] != b->n[sb] || a->spin[s] != b->spin[sb] || a->fz[s] != b->fz[sb]) return 0;
    for (int k = 0; k < a->n[s]; ++k)
        if (a->f[s][k] != b->f[sb][k] || a->z[s][k] != b->z[sb][k]) return 0;
    return 1;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    if (argc < 2) return 1;
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK(rotyre_tyre_load(t, argv[1]) >= 0);
    static table one, two, three, alone;
    int st = run(t, 1, speeds, NS, &one);
    if (!st) st = run(t, 2, speeds, NS, &two);
    if (!st) st = run(t, 3, speeds, NS, &three);
    if (!st) st = run(t, 1, &speeds[2], 1, &alone);
    if (!st) {
        for (int s = 0; s < NS; ++s) {
            fprintf(stderr, "%4.0f m/s: spin %.10g rad/s, %d modes, lowest %.6f Hz\n", speeds[s], one.spin[s], one.n[s],
                    one.n[s] ? one.f[s][0] : 0.0);
            CHECK_MSG(one.n[s] > 0, "no modes at %g m/s", speeds[s]);
            CHECK_MSG(same(&one, s, &two, s), "2 workers differ at %g m/s", speeds[s]);
            CHECK_MSG(same(&one, s, &three, s), "3 workers differ at %g m/s", speeds[s]);
        }
        CHECK_MSG(same(&one, 2, &alone, 0), "20 m/s alone differs from 20 m/s after 0 and 10");
        fprintf(stderr, "1, 2 and 3 workers: the same table; 20 m/s alone the same entry\n");
    }
    rotyre_tyre_free(t);
    CHECK_DONE();
}
