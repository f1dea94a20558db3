/*
 * rt_eig_band (linear/eig_band.c, docs/theory.md §16) on matrices with known eigenvalues:
 *  (a) a chain of damped oscillators with gyroscopic coupling in state-space form (n = 400,
 *      a rigid mode at 0, forward/backward pairs): ARPACK path and dense path against an
 *      independent LAPACK zgeev reference; a small nev to force many shifts; a band from
 *      40 Hz; an empty band; a wide strip |Re| <= 0.5 w1 (columns of shifts off the axis);
 *      truncation to the 10 lowest; a strip no run can span (a clear failure).
 *  (b) n = 20000: 2x2 blocks [[a, -b s], [b / s, a]] (eigenvalues a +- i b) coupled block
 *      upper-triangularly and permuted by a random similarity, ~150 eigenvalues in the band
 *      among 10000 pairs, with near-double (1e-9 .. 1e-3) and exact double pairs, unstable
 *      ones, one undamped exactly on the first shift, heavily damped ones outside the strip
 *      and stiff real ones: every one in the band exactly once to 1e-8, eigenvector
 *      residuals below 1e-8, independent vectors for the doubles.
 *  Bad input gets E_ARG with a message.
 */
#include <lapacke.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "eig_band.h"
#include "rotyre/rotyre.h"
#include "wall_clock.h"

static uint64_t rng = 88172645463325252ull;
static double urand(void) /* [0, 1) */
{
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

/* ---- triplets -> CSC (duplicates summed) ------------------------------------------------- */

typedef struct trip {
    int n, cnt, cap;
    int *r, *c;
    double *v;
} trip;

static void trip_add(trip *t, int r, int c, double v)
{
    if (t->cnt == t->cap) {
        t->cap = t->cap ? 2 * t->cap : 1024;
        t->r = realloc(t->r, (size_t)t->cap * sizeof *t->r);
        t->c = realloc(t->c, (size_t)t->cap * sizeof *t->c);
        t->v = realloc(t->v, (size_t)t->cap * sizeof *t->v);
        if (!t->r || !t->c || !t->v) abort();
    }
    t->r[t->cnt] = r, t->c[t->cnt] = c, t->v[t->cnt++] = v;
}

static rt_sparse trip_csc(const trip *t)
{
    const int n = t->n;
    rt_sparse A = {n, calloc((size_t)n + 1, sizeof(int64_t)), malloc((size_t)t->cnt * sizeof(int64_t)),
                   malloc((size_t)t->cnt * sizeof(double))};
    int64_t *next = malloc((size_t)n * sizeof *next), *pos = malloc((size_t)n * sizeof *pos);
    if (!A.p || !A.i || !A.x || !next || !pos) abort();
    for (int k = 0; k < t->cnt; ++k) A.p[t->c[k] + 1]++;
    for (int c = 0; c < n; ++c) A.p[c + 1] += A.p[c];
    for (int c = 0; c < n; ++c) next[c] = A.p[c];
    for (int k = 0; k < t->cnt; ++k) A.i[next[t->c[k]]] = t->r[k], A.x[next[t->c[k]]++] = t->v[k];
    /* merge duplicates, compact */
    for (int r = 0; r < n; ++r) pos[r] = -1;
    int64_t w = 0, start = 0;
    for (int c = 0; c < n; ++c) {
        const int64_t end = A.p[c + 1], colstart = w;
        for (int64_t q = start; q < end; ++q) {
            const int64_t r = A.i[q];
            if (pos[r] >= colstart) A.x[pos[r]] += A.x[q];
            else pos[r] = w, A.i[w] = r, A.x[w++] = A.x[q];
        }
        start = end, A.p[c + 1] = w;
    }
    free(next), free(pos);
    return A;
}

static void sparse_free(rt_sparse *A) { free(A->p), free(A->i), free(A->x); }

/* |A v - lam v| / (|lam| |v|) */
static double rel_residual(const rt_sparse *A, double complex lam, const double complex *v)
{
    double complex *y = calloc((size_t)A->n, sizeof *y);
    for (int c = 0; c < A->n; ++c)
        for (int64_t q = A->p[c]; q < A->p[c + 1]; ++q) y[A->i[q]] += A->x[q] * v[c];
    double s = 0, nv = 0;
    for (int r = 0; r < A->n; ++r) s += pow(cabs(y[r] - lam * v[r]), 2), nv += pow(cabs(v[r]), 2);
    free(y);
    return sqrt(s) / (cabs(lam) * sqrt(nv));
}

/* one-to-one match of found against ref within rel * max(|ref|, floor): returns misses + extras */
static int compare(const char *label, const double complex *ref, int nref, const double complex *got, int ngot,
                   double rel, double floor_abs)
{
    unsigned char *used = calloc((size_t)(ngot > 0 ? ngot : 1), 1);
    int miss = 0;
    double worst = 0;
    for (int k = 0; k < nref; ++k) {
        int best = -1;
        double bd = INFINITY;
        for (int j = 0; j < ngot; ++j)
            if (!used[j] && cabs(got[j] - ref[k]) < bd) bd = cabs(got[j] - ref[k]), best = j;
        const double tol = rel * fmax(cabs(ref[k]), floor_abs);
        if (best < 0 || bd > tol) {
            fprintf(stderr, "  %s: missing %.12g %+.12gi (nearest off by %.3g)\n", label, creal(ref[k]), cimag(ref[k]), bd);
            ++miss;
            continue;
        }
        used[best] = 1;
        worst = fmax(worst, bd / fmax(cabs(ref[k]), floor_abs));
    }
    int extra = 0;
    for (int j = 0; j < ngot; ++j)
        if (!used[j]) {
            fprintf(stderr, "  %s: extra %.12g %+.12gi\n", label, creal(got[j]), cimag(got[j]));
            ++extra;
        }
    fprintf(stderr, "  %s: %d of %d matched, %d missing, %d extra, worst relative error %.2e\n", label, nref - miss, nref,
            miss, extra, worst);
    free(used);
    return miss + extra;
}

static void print_log(const rt_eig_stats *st)
{
    fprintf(stderr, "   %d runs (%d repeated at a moved shift):\n", st->shifts, st->moves);
    for (int k = 0; k < st->nlog; ++k) {
        const rt_eig_shift *L = &st->log[k];
        fprintf(stderr, "   shift %7.1f %+8.3f Hz  nev %3d  converged %3d  radius %8.2f 1/s  slab %8.3f - %8.3f Hz  in disk %3d  new %3d  %.3f s\n",
                L->re, L->f_hz, L->nev, L->nconv, L->radius, L->lo_hz, L->hi_hz, L->in_disk, L->added, L->seconds);
    }
}

static int by_imag(const void *pa, const void *pb)
{
    const double x = cimag(*(const double complex *)pa), y = cimag(*(const double complex *)pb);
    return (x > y) - (x < y);
}

/* ---- (a) gyroscopic chain ----------------------------------------------------------------- */

#define NODES 100

static rt_sparse chain_matrix(void)
{
    const int nd = 2 * NODES, n = 2 * nd;
    static double K[2 * NODES][2 * NODES], Cg[2 * NODES][2 * NODES];
    double m[2 * NODES];
    memset(K, 0, sizeof K), memset(Cg, 0, sizeof Cg);
    const double alpha = 1.0, beta = 2e-5, kg = 2e4;
    for (int j = 0; j < NODES; ++j) m[2 * j] = m[2 * j + 1] = 1 + 0.2 * urand();
    for (int j = 0; j + 1 < NODES; ++j)
        for (int d = 0; d < 2; ++d) {
            const double k = (d ? 3.6e5 : 4e5) * (1 + 0.3 * urand());
            const int a = 2 * j + d, b = 2 * (j + 1) + d;
            K[a][a] += k, K[b][b] += k, K[a][b] -= k, K[b][a] -= k;
        }
    for (int j = 0; j < NODES; ++j) K[2 * j + 1][2 * j + 1] += kg; /* y grounded, x free: a rigid mode at 0 */
    for (int a = 0; a < nd; ++a)
        for (int b = 0; b < nd; ++b) Cg[a][b] = beta * K[a][b] + (a == b ? alpha * m[a] : 0);
    for (int j = 0; j < NODES; ++j) { /* gyroscopic: 2 m Omega with Omega 30 rad/s */
        const double g = 2 * m[2 * j] * 30.0;
        Cg[2 * j][2 * j + 1] += g, Cg[2 * j + 1][2 * j] -= g;
    }
    trip t = {n, 0, 0, NULL, NULL, NULL};
    for (int a = 0; a < nd; ++a) trip_add(&t, a, nd + a, 1.0);
    for (int a = 0; a < nd; ++a)
        for (int b = 0; b < nd; ++b) {
            if (K[a][b] != 0) trip_add(&t, nd + a, b, -K[a][b] / m[a]);
            if (Cg[a][b] != 0) trip_add(&t, nd + a, nd + b, -Cg[a][b] / m[a]);
        }
    rt_sparse A = trip_csc(&t);
    free(t.r), free(t.c), free(t.v);
    return A;
}

/* reference: zgeev of the dense matrix, upper half (and real) inside the rectangle */
static int chain_reference(const rt_sparse *A, double w0, double w1, double h, double complex *ref)
{
    const int n = A->n;
    double complex *a = calloc((size_t)n * n, sizeof *a), *w = malloc((size_t)n * sizeof *w);
    for (int c = 0; c < n; ++c)
        for (int64_t q = A->p[c]; q < A->p[c + 1]; ++q) a[(size_t)c * n + A->i[q]] = A->x[q];
    CHECK(LAPACKE_zgeev(LAPACK_COL_MAJOR, 'N', 'N', n, a, n, w, NULL, 1, NULL, 1) == 0);
    int m = 0;
    for (int k = 0; k < n; ++k) {
        double complex z = w[k];
        if (fabs(cimag(z)) < 1e-9 * fmax(cabs(z), 1)) z = creal(z); /* real */
        if (cimag(z) >= w0 && cimag(z) <= w1 && fabs(creal(z)) <= h) ref[m++] = z;
        /* nothing within 1e-6 of the rectangle's edges (other than Im = 0 for real ones) */
        CHECK(fabs(fabs(cimag(z)) - w1) > 1e-6 * w1 && fabs(fabs(creal(z)) - h) > 1e-6 * h);
    }
    qsort(ref, (size_t)m, sizeof *ref, by_imag);
    free(a), free(w);
    return m;
}

static void test_chain(void)
{
    rt_sparse A = chain_matrix();
    const int n = A.n;
    const double fhi = 120.0, w1 = 2 * M_PI * fhi, h = 0.05 * w1;
    double complex ref[2 * 2 * NODES];
    const int nref = chain_reference(&A, 0, w1, h, ref);
    double gap = INFINITY;
    for (int k = 1; k < nref; ++k) gap = fmin(gap, cabs(ref[k] - ref[k - 1]) / cabs(ref[k]));
    fprintf(stderr, "(a) chain n %d: %d eigenvalues in 0-%g Hz (|Re| <= %.1f), lowest %.3g%+.3gi, closest pair %.2e relative\n",
            n, nref, fhi, h, creal(ref[0]), cimag(ref[0]), gap);
    CHECK(nref > 60 && nref < 150);
    CHECK(cabs(ref[0]) < 1e-6); /* the rigid mode */

    double complex *lam = malloc(400 * sizeof *lam), *vec = malloc((size_t)400 * n * sizeof *vec);
    const struct {
        const char *label;
        int dense_max, nev;
    } runs[] = {{"arpack nev 40", -1, 0}, {"arpack nev 8", -1, 8}, {"dense", 1000, 0}};
    for (int r = 0; r < 3; ++r) {
        rt_eig_opts o = {0};
        o.fmax_hz = fhi, o.max_modes = 400, o.dense_max = runs[r].dense_max, o.nev_per_shift = runs[r].nev;
        rt_eig_stats st;
        rt_err e = {{0}};
        int nf = 0;
        const double t0 = rt_wall_seconds();
        const int s = rt_eig_band(&A, &o, &nf, lam, vec, &st, &e);
        const double dt = rt_wall_seconds() - t0;
        CHECK_MSG(s == ROTYRE_OK, "%s", e.msg);
        fprintf(stderr, " %s: %d found in %.3f s, %d shifts, %d factorisations, %d ARPACK iterations, %ld solves, nev max %d, "
                "max residual %.2e\n", runs[r].label, nf, dt, st.shifts, st.factorisations, st.arpack_iters, st.op_applies,
                st.nev_max, st.max_residual);
        print_log(&st);
        CHECK(st.dense == (runs[r].dense_max > 0));
        CHECK(!st.truncated && st.in_band == nf);
        CHECK(compare(runs[r].label, ref, nref, lam, nf, 1e-8, 1e-3 * w1) == 0);
        CHECK(st.max_residual < 1e-8);
        for (int k = 0; k < nf; ++k) {
            CHECK(cimag(lam[k]) >= 0);
            if (k) CHECK(cimag(lam[k]) >= cimag(lam[k - 1]));
            if (cabs(lam[k]) > 1e-3) CHECK_MSG(rel_residual(&A, lam[k], &vec[(size_t)k * n]) < 1e-8, "%s mode %d", runs[r].label, k);
        }
    }
    /* a band from 40 Hz, and an empty one above every eigenvalue */
    for (int r = 0; r < 2; ++r) {
        const double flo = r ? 400 : 40, fh = r ? 500 : fhi;
        double complex rb[2 * 2 * NODES];
        const int nrb = chain_reference(&A, 2 * M_PI * flo, 2 * M_PI * fh, 0.05 * 2 * M_PI * fh, rb);
        rt_eig_opts o = {0};
        o.fmin_hz = flo, o.fmax_hz = fh, o.max_modes = 400, o.dense_max = -1;
        rt_eig_stats st;
        rt_err e = {{0}};
        int nf = -1;
        CHECK_MSG(rt_eig_band(&A, &o, &nf, lam, vec, &st, &e) == ROTYRE_OK, "%s", e.msg);
        fprintf(stderr, " %g-%g Hz: %d found (%d expected), %d shifts\n", flo, fh, nf, nrb, st.shifts);
        CHECK(compare(r ? "empty band" : "from 40 Hz", rb, nrb, lam, nf, 1e-8, 1e-3 * 2 * M_PI * fh) == 0);
        CHECK(r ? nrb == 0 : nrb > 30);
    }
    /* a wide strip (|Re| <= 0.5 w1) with few eigenvalues per run: columns of shifts off the axis */
    {
        const double hw = 0.5 * w1;
        double complex rb[2 * 2 * NODES];
        const int nrb = chain_reference(&A, 0, w1, hw, rb);
        rt_eig_opts o = {0};
        o.fmax_hz = fhi, o.max_modes = 400, o.dense_max = -1, o.nev_per_shift = 8, o.max_decay = hw;
        rt_eig_stats st;
        rt_err e = {{0}};
        int nf = -1;
        CHECK_MSG(rt_eig_band(&A, &o, &nf, lam, vec, &st, &e) == ROTYRE_OK, "%s", e.msg);
        fprintf(stderr, " |Re| <= %.0f: %d found (%d expected), %d shifts in %d columns, nev max %d\n", hw, nf, nrb, st.shifts,
                st.columns, st.nev_max);
        CHECK(st.columns > 1);
        CHECK(compare("wide strip", rb, nrb, lam, nf, 1e-8, 1e-3 * w1) == 0);
    }
    /* a strip too wide for the eigenvalues a run may hold: a clear failure */
    {
        rt_eig_opts o = {0};
        o.fmax_hz = fhi, o.max_modes = 400, o.dense_max = -1, o.nev_per_shift = 4, o.max_decay = 1e5;
        rt_err e = {{0}};
        int nf = 0;
        CHECK(rt_eig_band(&A, &o, &nf, lam, NULL, NULL, &e) == ROTYRE_E_SOLVER && strstr(e.msg, "could not cover"));
        fprintf(stderr, " max_decay 1e5: %s\n", e.msg);
    }
    /* truncation: the 10 lowest */
    {
        rt_eig_opts o = {0};
        o.fmax_hz = fhi, o.max_modes = 10, o.dense_max = -1;
        rt_eig_stats st;
        rt_err e = {{0}};
        int nf = 0;
        CHECK_MSG(rt_eig_band(&A, &o, &nf, lam, NULL, &st, &e) == ROTYRE_OK, "%s", e.msg);
        CHECK(nf == 10 && st.truncated);
        CHECK(compare("arpack max_modes 10", ref, 10, lam, nf, 1e-8, 1e-3 * w1) == 0);
        fprintf(stderr, " max_modes 10: %d shifts (truncated %d)\n", st.shifts, st.truncated);
    }
    free(lam), free(vec);
    sparse_free(&A);
}

/* ---- (b) permuted, coupled 2x2 blocks ------------------------------------------------------ */

#define NBLK 10000

typedef struct blk {
    double a, b, s; /* a +- i b; s: non-normality; b < 0: real pair (a, s) */
} blk;

static void test_blocks(void)
{
    const int n = 2 * NBLK;
    const double flo = 5, fhi = 300, w0 = 2 * M_PI * flo, w1 = 2 * M_PI * fhi, h = 0.05 * w1;
    blk *B = malloc(NBLK * sizeof *B);
    int nb = 0;
    const double span = w1 - w0;
#define ADD(A_, B_, S_) (B[nb].a = (A_), B[nb].b = (B_), B[nb++].s = (S_))
    for (int k = 0; k < 130; ++k) { /* lightly damped in the band */
        const double b = w0 + span * (0.002 + 0.996 * urand());
        ADD(-(0.001 + 0.039 * urand()) * b, b, 0.5 + 1.5 * urand());
    }
    for (int k = 0; k < 5; ++k) { /* unstable */
        const double b = w0 + span * (0.01 + 0.98 * urand());
        ADD(0.002 * b, b, 1.0);
    }
    const double split[4] = {1e-9, 1e-7, 1e-5, 1e-3};
    for (int k = 0; k < 4; ++k) { /* near-double pairs, split in Im */
        const double b = w0 + span * (0.1 + 0.2 * k), a = -0.01 * b;
        ADD(a, b, 0.8), ADD(a, b * (1 + split[k]), 1.3);
    }
    {
        const double b = w0 + span * 0.55; /* split in Re only */
        ADD(-0.02 * b, b, 1.0), ADD(-0.02 * b * (1 + 1e-8), b, 0.7);
    }
    for (int k = 0; k < 2; ++k) { /* exact doubles (two identical blocks) */
        const double b = w0 + span * (0.35 + 0.4 * k);
        ADD(-0.005 * b, b, 1.0), ADD(-0.005 * b, b, 1.0);
    }
    ADD(0.0, w0 + 0.01 * (w1 - w0), 1.0); /* undamped, exactly on the first shift */
    const int inband = nb;
    for (int k = 0; k < 15; ++k) { /* in the band, but decaying faster than max_decay */
        const double b = w0 + span * urand();
        ADD(-h * (1.2 + 4 * urand()), b, 1.0);
    }
    for (int k = 0; k < 20; ++k) ADD(-0.01 * w0, w0 * (0.05 + 0.9 * urand()), 1.0); /* below the band */
    for (int k = 0; k < 10; ++k) ADD(-1 - 500 * urand(), -1, -1 - 500 * urand());   /* real pairs */
    for (int k = 0; k < 50; ++k) ADD(-pow(10, 5 + 2 * urand()), -1, -pow(10, 5 + 2 * urand())); /* stiff real */
    while (nb < NBLK) { /* above the band, up to 8 kHz */
        const double b = w1 * 1.002 + (2 * M_PI * 8000 - w1) * urand();
        ADD(-(0.001 + 0.039 * urand()) * b, b, 0.5 + 1.5 * urand());
    }
#undef ADD
    /* random block order, random similarity permutation of the indices */
    int *ordr = malloc(NBLK * sizeof *ordr), *perm = malloc((size_t)n * sizeof *perm);
    for (int k = 0; k < NBLK; ++k) ordr[k] = k;
    for (int k = NBLK - 1; k > 0; --k) {
        const int j = (int)(urand() * (k + 1)), t = ordr[k];
        ordr[k] = ordr[j], ordr[j] = t;
    }
    for (int k = 0; k < n; ++k) perm[k] = k;
    for (int k = n - 1; k > 0; --k) {
        const int j = (int)(urand() * (k + 1)), t = perm[k];
        perm[k] = perm[j], perm[j] = t;
    }
    trip t = {n, 0, 0, NULL, NULL, NULL};
    int ncoup = 0;
    for (int p = 0; p < NBLK; ++p) { /* block position p holds block ordr[p]: rows/cols 2p, 2p+1 */
        const blk *q = &B[ordr[p]];
        const int r0 = 2 * p;
        if (q->b > 0) {
            trip_add(&t, perm[r0], perm[r0], q->a), trip_add(&t, perm[r0 + 1], perm[r0 + 1], q->a);
            trip_add(&t, perm[r0], perm[r0 + 1], -q->b * q->s), trip_add(&t, perm[r0 + 1], perm[r0], q->b / q->s);
        } else {
            trip_add(&t, perm[r0], perm[r0], q->a), trip_add(&t, perm[r0 + 1], perm[r0 + 1], q->s);
            trip_add(&t, perm[r0], perm[r0 + 1], 0.3 * fabs(q->a));
        }
        /* a coupling from an earlier block position (block upper triangular: eigenvalues kept),
         * only between well separated eigenvalues so that all stay well conditioned */
        if (p > 0 && urand() < 0.5) {
            const int pi = (int)(urand() * p);
            const blk *o = &B[ordr[pi]];
            const double complex li = CMPLX(o->a, o->b > 0 ? o->b : 0), lj = CMPLX(q->a, q->b > 0 ? q->b : 0);
            if (cabs(li - lj) > 0.5 * fmax(cabs(li), cabs(lj))) {
                trip_add(&t, perm[2 * pi + (urand() < 0.5)], perm[r0 + (urand() < 0.5)], 0.05 * sqrt(cabs(li) * cabs(lj)));
                ++ncoup;
            }
        }
    }
    rt_sparse A = trip_csc(&t);
    free(t.r), free(t.c), free(t.v);
    double complex ref[200];
    int nref = 0;
    for (int k = 0; k < inband; ++k) ref[nref++] = CMPLX(B[k].a, B[k].b);
    for (int k = inband; k < NBLK; ++k) CHECK(!(B[k].b >= w0 && B[k].b <= w1 && fabs(B[k].a) <= h));
    qsort(ref, (size_t)nref, sizeof *ref, by_imag);
    fprintf(stderr, "(b) blocks n %d, %ld entries, %d couplings: %d eigenvalues in %g-%g Hz (|Re| <= %.1f)\n", n,
            (long)A.p[n], ncoup, nref, flo, fhi, h);

    rt_eig_opts o = {0};
    o.fmin_hz = flo, o.fmax_hz = fhi, o.max_modes = 300;
    double complex *lam = malloc(300 * sizeof *lam), *vec = malloc((size_t)300 * n * sizeof *vec);
    rt_eig_stats st;
    rt_err e = {{0}};
    int nf = 0;
    const double t0 = rt_wall_seconds();
    const int s = rt_eig_band(&A, &o, &nf, lam, vec, &st, &e);
    const double dt = rt_wall_seconds() - t0;
    CHECK_MSG(s == ROTYRE_OK, "%s", e.msg);
    fprintf(stderr, " arpack: %d found in %.2f s, %d shifts, %d factorisations, %d ARPACK iterations, %ld solves, nev max %d, "
            "max residual %.2e\n", nf, dt, st.shifts, st.factorisations, st.arpack_iters, st.op_applies, st.nev_max,
            st.max_residual);
    print_log(&st);
    CHECK(!st.dense && !st.truncated);
    CHECK(st.moves + st.factorisations - st.shifts >= 1); /* stepped off the eigenvalue on the first shift */
    CHECK(compare("blocks", ref, nref, lam, nf, 1e-8, 0) == 0);
    double worst = 0;
    for (int k = 0; k < nf; ++k) {
        worst = fmax(worst, rel_residual(&A, lam[k], &vec[(size_t)k * n]));
        CHECK(fabs(creal(lam[k])) <= h && cimag(lam[k]) >= w0 && cimag(lam[k]) <= w1);
    }
    fprintf(stderr, " worst eigenvector residual %.2e\n", worst);
    CHECK(worst < 1e-8);
    /* the copies of a (near-)double have independent vectors */
    for (int k = 1; k < nf; ++k) {
        if (cabs(lam[k] - lam[k - 1]) > 1e-4 * cabs(lam[k])) continue;
        double complex ip = 0;
        for (int r = 0; r < n; ++r) ip += conj(vec[(size_t)(k - 1) * n + r]) * vec[(size_t)k * n + r];
        CHECK_MSG(cabs(ip) < 0.99, "modes %d, %d at %.6g Hz: |<v1, v2>| = %.4f", k - 1, k, cimag(lam[k]) / (2 * M_PI), cabs(ip));
    }
    free(lam), free(vec), free(B), free(ordr), free(perm);
    sparse_free(&A);
}

/* ---- bad input --------------------------------------------------------------------------- */

static void test_errors(void)
{
    int64_t p[3] = {0, 1, 2}, i[2] = {0, 1};
    double x[2] = {-1, -2};
    rt_sparse A = {2, p, i, x};
    double complex lam[4];
    int nf = 0;
    rt_err e = {{0}};
    rt_eig_opts o = {0};
    o.fmin_hz = 10, o.fmax_hz = 5, o.max_modes = 4, o.max_decay = 10;
    CHECK(rt_eig_band(&A, &o, &nf, lam, NULL, NULL, &e) == ROTYRE_E_ARG && strstr(e.msg, "band"));
    fprintf(stderr, "errors: %s\n", e.msg);
    o.fmin_hz = 0;
    i[1] = 7;
    CHECK(rt_eig_band(&A, &o, &nf, lam, NULL, NULL, &e) == ROTYRE_E_ARG && strstr(e.msg, "row index 7"));
    fprintf(stderr, "errors: %s\n", e.msg);
    i[1] = 1;
    CHECK_MSG(rt_eig_band(&A, &o, &nf, lam, NULL, NULL, &e) == ROTYRE_OK, "%s", e.msg); /* two real, Im = 0 */
    CHECK(nf == 2 && creal(lam[0]) == -2 && creal(lam[1]) == -1);
}

int main(void)
{
    test_errors();
    test_chain();
    test_blocks();
    CHECK_DONE();
}
