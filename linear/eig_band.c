/* Eigenvalues of a real nonsymmetric sparse matrix in a band (docs/theory.md §16): ARPACK in
 * shift-invert, dnaupd/dneupd about a real shift at the bottom of the band (real LU) and
 * znaupd/zneupd about shifts on the imaginary axis (complex LU), merged disk by disk; the
 * factorisations optionally kept for the left eigenvectors; LAPACK dgeev for small matrices. */
#include "eig_band.h"

#include "kinematic_lu.h"
#include "sparse_lu.h"

#include <arpack.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "libguard.h"
#include "rotyre/rotyre.h"
#include "wall_clock.h"

#define EIG_NEV_DEFAULT 32 /* shipped tyre, modes 0-350 Hz: nev 24/28/32/36/40 took 13.6/11.3/9.5/11.5/12.1 s */
#define EIG_DENSE_DEFAULT 600
#define EIG_TOL_DEFAULT 1e-12 /* 1e-10 (shipped 20 m/s 8.7 -> 8.0 s) failed the residual check at rest, 5-130 Hz */
#define EIG_DECAY_DEFAULT 0.05 /* of 2 pi fmax */
#define EIG_MAX_SHIFTS 2000
#define EIG_MAX_COLUMNS 64    /* columns of shifts across a strip too wide for one */
#define EIG_MAXIT 500         /* ARPACK restarts per run (shift-invert needs tens) */
#define EIG_PLACE 0.65        /* next shift: lowest uncovered point + 0.65 x predicted slab half-height (the
                                 * density grows up the band: 0.8 left gaps on the tyre) */
#define EIG_FROM_ZERO 0.01    /* a band with fmin <= 0.01 fmax is searched from 0 (the real first run) and cut
                                 * at fmin: Campbell's 1-350 Hz on the shipped tyre at 0 / 10 / 30 / 40 m/s
                                 * 13.9 / 11.6 / 11.6 / 12.1 s against 15.9 / 14.6 / 13.5 / 14.1 s from 1 Hz
                                 * (a real first run on the band from 1 Hz: 20.2 s at rest, whose disk
                                 * fills with the eigenvalues below 1 Hz that it may not count) */
#define EIG_RHO_SAFE (1 - 1e-8) /* trusted radius: just inside the farthest converged eigenvalue */
#define EIG_MATCH_REL 1e-8    /* copies of one eigenvalue from two runs agree to this (relative) */
#define EIG_SNAP_REL 1e-10    /* |Im| below this (relative) is a real eigenvalue */
#define EIG_NCV(nev) (2 * (nev) + 20) /* Arnoldi basis size */
#define EIG_RADIUS_H 1.5      /* wanted trusted radius, in units of max_decay */
#define EIG_NEV_GROWTH 4      /* nev may grow to 4 x nev_per_shift where disks are small; then more columns */

typedef struct band {
    double w0, w1, h, tol, scale; /* scale: floor of |lambda| in relative tests (1e-3 w1) */
    double w_lo;                  /* the band asked from here; the search may start lower (w0) */
    int nev0, dense_max, max_modes;
} band;

/* ---- small helpers ---------------------------------------------------------------------- */

static uint64_t rng_next(uint64_t *s)
{
    *s ^= *s << 13, *s ^= *s >> 7, *s ^= *s << 17;
    return *s;
}

static double rng_pm1(uint64_t *s) { return (double)(rng_next(s) >> 11) * (2.0 / 9007199254740992.0) - 1.0; }

/* |A v - lambda v| for a complex v (A real), with y (n) as workspace */
static double residual(const rt_sparse *A, double complex lam, const double complex *v, double complex *y)
{
    const int n = A->n;
    for (int r = 0; r < n; ++r) y[r] = -lam * v[r];
    for (int c = 0; c < n; ++c)
        for (int64_t q = A->p[c]; q < A->p[c + 1]; ++q) y[A->i[q]] += A->x[q] * v[c];
    double s = 0;
    for (int r = 0; r < n; ++r) s += creal(y[r]) * creal(y[r]) + cimag(y[r]) * cimag(y[r]);
    return sqrt(s);
}

/* unit 2-norm, largest-modulus component real positive */
static void normalise(int n, double complex *v)
{
    double s = 0, big = -1;
    int kb = 0;
    for (int k = 0; k < n; ++k) {
        const double a = cabs(v[k]);
        s += a * a;
        if (a > big) big = a, kb = k;
    }
    if (!(s > 0)) return;
    const double complex f = conj(v[kb]) / (big * sqrt(s));
    for (int k = 0; k < n; ++k) v[k] *= f;
    v[kb] = creal(v[kb]);
}

static double dtol(const band *b, double complex x, double rx, double complex y, double ry)
{
    return EIG_MATCH_REL * fmax(fmax(cabs(x), cabs(y)), b->scale) + 100.0 * (rx + ry);
}

static int in_rect(const band *b, double complex z, double margin)
{
    return cimag(z) >= b->w0 - margin && cimag(z) <= b->w1 + margin && fabs(creal(z)) <= b->h + margin;
}

/* ---- the accepted eigenpairs --------------------------------------------------------------- */

typedef struct store {
    int n, cnt, cap;
    double complex *lam, *vec;
    double *res;      /* |A v - lambda v| (v unit) */
    int *run;         /* run that first found it (-1: dense) */
    unsigned char *used; /* matched by the current run */
} store;

static void store_free(store *S)
{
    free(S->lam), free(S->vec), free(S->res), free(S->run), free(S->used);
    memset(S, 0, sizeof *S);
}

static int store_push(store *S, double complex lam, const double complex *v, double res, int run, rt_err *e)
{
    if (S->cnt == S->cap) {
        const int cap = S->cap ? 2 * S->cap : 64;
        double complex *l = realloc(S->lam, (size_t)cap * sizeof *l);
        if (l) S->lam = l;
        double complex *w = realloc(S->vec, (size_t)cap * S->n * sizeof *w);
        if (w) S->vec = w;
        double *r = realloc(S->res, (size_t)cap * sizeof *r);
        if (r) S->res = r;
        int *u = realloc(S->run, (size_t)cap * sizeof *u);
        if (u) S->run = u;
        unsigned char *m = realloc(S->used, (size_t)cap);
        if (m) S->used = m;
        if (!l || !w || !r || !u || !m)
            return rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory for %d eigenvectors of %d", cap, S->n);
        S->cap = cap;
    }
    S->lam[S->cnt] = lam;
    memcpy(&S->vec[(size_t)S->cnt * S->n], v, (size_t)S->n * sizeof *v);
    S->res[S->cnt] = res, S->run[S->cnt] = run, S->used[S->cnt] = 0;
    ++S->cnt;
    return ROTYRE_OK;
}

/* ---- checks ------------------------------------------------------------------------------ */

static int check_matrix(const rt_sparse *A, rt_err *e)
{
    if (!A || A->n < 1 || !A->p || !A->i || !A->x)
        return rt_err_set(e, ROTYRE_E_ARG, "eig band: no matrix (NULL arrays or n = %d)", A ? A->n : 0);
    const int n = A->n;
    if (A->p[0] != 0) return rt_err_set(e, ROTYRE_E_ARG, "eig band: column pointer p[0] = %ld, not 0", (long)A->p[0]);
    int64_t *mark = malloc((size_t)n * sizeof *mark);
    if (!mark) return rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory (n = %d)", n);
    for (int r = 0; r < n; ++r) mark[r] = -1;
    int st = ROTYRE_OK;
    for (int c = 0; c < n && !st; ++c) {
        if (A->p[c + 1] < A->p[c]) {
            st = rt_err_set(e, ROTYRE_E_ARG, "eig band: column pointers decrease at column %d (%ld > %ld)", c,
                            (long)A->p[c], (long)A->p[c + 1]);
            break;
        }
        for (int64_t q = A->p[c]; q < A->p[c + 1]; ++q) {
            const int64_t r = A->i[q];
            if (r < 0 || r >= n) {
                st = rt_err_set(e, ROTYRE_E_ARG, "eig band: row index %ld out of 0..%d in column %d", (long)r, n - 1, c);
                break;
            }
            if (mark[r] == c) {
                st = rt_err_set(e, ROTYRE_E_ARG, "eig band: entry (%ld, %d) appears twice", (long)r, c);
                break;
            }
            mark[r] = c;
            if (!isfinite(A->x[q])) {
                st = rt_err_set(e, ROTYRE_E_ARG, "eig band: entry (%ld, %d) is %g", (long)r, c, A->x[q]);
                break;
            }
        }
    }
    free(mark);
    return st;
}

static int resolve_opts(const rt_eig_opts *o, int n, band *b, rt_err *e)
{
    if (!o) return rt_err_set(e, ROTYRE_E_ARG, "eig band: no options");
    if (!(isfinite(o->fmin_hz) && isfinite(o->fmax_hz) && o->fmin_hz >= 0 && o->fmax_hz > o->fmin_hz))
        return rt_err_set(e, ROTYRE_E_ARG, "eig band: band %g-%g Hz (need 0 <= fmin < fmax)", o->fmin_hz, o->fmax_hz);
    if (o->max_modes < 1) return rt_err_set(e, ROTYRE_E_ARG, "eig band: max_modes %d (need >= 1)", o->max_modes);
    if (!(isfinite(o->max_decay) && o->max_decay >= 0))
        return rt_err_set(e, ROTYRE_E_ARG, "eig band: max_decay %g 1/s (need >= 0; 0 for the default)", o->max_decay);
    if (!(isfinite(o->tol) && o->tol >= 0 && o->tol < 1e-3))
        return rt_err_set(e, ROTYRE_E_ARG, "eig band: tol %g (need 0 <= tol < 1e-3; 0 for the default)", o->tol);
    if (o->nev_per_shift < 0)
        return rt_err_set(e, ROTYRE_E_ARG, "eig band: nev_per_shift %d (need >= 0; 0 for the default)", o->nev_per_shift);
    b->w_lo = 2 * M_PI * o->fmin_hz, b->w1 = 2 * M_PI * o->fmax_hz;
    b->w0 = o->fmin_hz <= EIG_FROM_ZERO * o->fmax_hz ? 0.0 : b->w_lo;
    b->h = o->max_decay > 0 ? o->max_decay : EIG_DECAY_DEFAULT * b->w1;
    b->tol = o->tol > 0 ? o->tol : EIG_TOL_DEFAULT;
    b->scale = 1e-3 * b->w1;
    b->nev0 = o->nev_per_shift > 0 ? o->nev_per_shift : EIG_NEV_DEFAULT;
    b->dense_max = o->dense_max ? o->dense_max : EIG_DENSE_DEFAULT;
    b->max_modes = o->max_modes;
    if (n <= b->dense_max) return ROTYRE_OK;
    if (n < 4) return rt_err_set(e, ROTYRE_E_ARG, "eig band: ARPACK needs n >= 4 (n = %d); use the dense path", n);
    if (b->nev0 > n - 2) b->nev0 = n - 2;
    return ROTYRE_OK;
}

/* ---- dense path -------------------------------------------------------------------------- */

static int band_dense(const rt_sparse *A, const band *b, store *S, rt_eig_stats *st, rt_err *e)
{
    const int n = A->n;
    const size_t nn = (size_t)n * n;
    double *a = calloc(nn, sizeof *a), *vr = malloc(nn * sizeof *vr);
    double *wr = malloc((size_t)n * sizeof *wr), *wi = malloc((size_t)n * sizeof *wi);
    double complex *v = malloc((size_t)n * sizeof *v), *y = malloc((size_t)n * sizeof *y);
    int status = ROTYRE_OK;
    if (!a || !vr || !wr || !wi || !v || !y) {
        status = rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory for the dense %d x %d matrix", n, n);
        goto done;
    }
    for (int c = 0; c < n; ++c)
        for (int64_t q = A->p[c]; q < A->p[c + 1]; ++q) a[(size_t)c * n + A->i[q]] = A->x[q];
    const lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', n, a, n, wr, wi, NULL, 1, vr, n);
    if (info) {
        status = rt_err_set(e, ROTYRE_E_SOLVER, "eig band: LAPACK dgeev (n = %d) failed, info %d%s", n, (int)info,
                            info > 0 ? " (QR iteration did not converge)" : "");
        goto done;
    }
    st->dense = 1;
    for (int j = 0; j < n && !status; ++j) {
        double complex lam = wr[j];
        if (wi[j] == 0) {
            for (int k = 0; k < n; ++k) v[k] = vr[(size_t)j * n + k];
        } else if (wi[j] > 0 && j + 1 < n) {
            lam = CMPLX(wr[j], wi[j]);
            for (int k = 0; k < n; ++k) v[k] = CMPLX(vr[(size_t)j * n + k], vr[(size_t)(j + 1) * n + k]);
            ++j; /* skip the conjugate */
        } else
            continue;
        if (!in_rect(b, lam, 0)) continue;
        normalise(n, v);
        status = store_push(S, lam, v, residual(A, lam, v, y), -1, e);
    }
done:
    free(a), free(vr), free(wr), free(wi), free(v), free(y);
    return status;
}

/* ---- (A - sigma I)^-1 through complex UMFPACK ---------------------------------------------------- */

typedef struct zop {
    int n;
    int64_t *Bp, *Bi, *dpos; /* pattern of A plus the diagonal (rows sorted); position of (c, c) */
    double *Ba, *Bz, *Br;    /* A's values on that pattern; A - sigma I interleaved re/im; real */
    rt_lu lu;                /* UMFPACK complex (§15.4: KLU's kernel is ~20x slower on the tyre) */
    rt_kin_lu kin;           /* instead, when A has kinematic rows: the velocities eliminated */
    int use_kin;
    int tr;                  /* solves with (A - sigma I)^T: the shift-invert of A^T */
    int is_real;             /* the last factorisation is real (a real shift) */
} zop;

static void zop_free(zop *z)
{
    rt_lu_free(&z->lu);
    rt_kin_lu_free(&z->kin);
    free(z->Bp), free(z->Bi), free(z->dpos), free(z->Ba), free(z->Bz), free(z->Br);
}

static int zop_init(zop *z, const rt_sparse *A, rt_err *e)
{
    const int n = A->n;
    memset(z, 0, sizeof *z);
    z->n = n;
    rt_lu_init(&z->lu);
    rt_kin_lu_init(&z->kin);
    const int64_t nk = rt_kin_lu_rows(n, A->p, A->i, A->x);
    if (nk > 0) {
        z->use_kin = 1;
        z->kin.refine = 0; /* Arnoldi tolerates the solves' round-off; each eigenpair's residual
                            * is checked against A itself (and the run repeated when poor) */
        return rt_kin_lu_values(&z->kin, n, nk, A->p, A->i, A->x, e);
    }
    int64_t missing = 0;
    for (int c = 0; c < n; ++c) {
        int has = 0;
        for (int64_t q = A->p[c]; q < A->p[c + 1]; ++q) has |= A->i[q] == c;
        missing += !has;
    }
    const int64_t nnz = A->p[n] + missing;
    z->Bp = malloc(((size_t)n + 1) * sizeof *z->Bp);
    z->Bi = malloc((size_t)nnz * sizeof *z->Bi);
    z->dpos = malloc((size_t)n * sizeof *z->dpos);
    z->Ba = malloc((size_t)nnz * sizeof *z->Ba);
    z->Bz = malloc(2 * (size_t)nnz * sizeof *z->Bz);
    z->Br = malloc((size_t)nnz * sizeof *z->Br);
    if (!z->Bp || !z->Bi || !z->dpos || !z->Ba || !z->Bz || !z->Br)
        return rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory for the shifted matrix (%ld entries)", (long)nnz);
    int64_t k = 0;
    for (int c = 0; c < n; ++c) {
        z->Bp[c] = k, z->dpos[c] = -1;
        for (int64_t q = A->p[c]; q < A->p[c + 1]; ++q) {
            if (A->i[q] == c) z->dpos[c] = k;
            z->Bi[k] = A->i[q], z->Ba[k++] = A->x[q];
        }
        if (z->dpos[c] < 0) z->dpos[c] = k, z->Bi[k] = c, z->Ba[k++] = 0;
        /* UMFPACK wants the rows of a column in ascending order (insertion sort: nearly sorted) */
        for (int64_t a = z->Bp[c] + 1; a < k; ++a)
            for (int64_t b = a; b > z->Bp[c] && z->Bi[b - 1] > z->Bi[b]; --b) {
                const int64_t ti = z->Bi[b];
                const double tv = z->Ba[b];
                z->Bi[b] = z->Bi[b - 1], z->Ba[b] = z->Ba[b - 1];
                z->Bi[b - 1] = ti, z->Ba[b - 1] = tv;
            }
        for (int64_t q = z->Bp[c]; q < k; ++q)
            if (z->Bi[q] == c) z->dpos[c] = q;
    }
    z->Bp[n] = k;
    return ROTYRE_OK;
}

/* A - sigma I, in real arithmetic when is_real (sigma real); 1 when the LU finds it singular
 * (an eigenvalue on the shift), < 0 on error */
static int zop_factor(zop *z, double complex sigma, int is_real, rt_err *e)
{
    z->is_real = is_real;
    if (z->use_kin) {
        const int st = rt_kin_lu_factor(&z->kin, is_real ? creal(sigma) : sigma, !is_real, e);
        if (!st) return 0;
        if (z->kin.lu.singular) return 1;
        return rt_err_prefix(e, st, "eig band: %s LU of A - (%g + %g i) I (velocities eliminated)",
                             is_real ? "real" : "complex", creal(sigma), cimag(sigma));
    }
    const int64_t nnz = z->Bp[z->n];
    if (is_real) {
        memcpy(z->Br, z->Ba, (size_t)nnz * sizeof *z->Br);
        for (int c = 0; c < z->n; ++c) z->Br[z->dpos[c]] -= creal(sigma);
        const int st = rt_lu_factor(&z->lu, z->n, z->Bp, z->Bi, z->Br, e);
        if (!st) return 0;
        if (z->lu.singular) return 1;
        return rt_err_prefix(e, st, "eig band: real LU of A - %g I", creal(sigma));
    }
    for (int64_t q = 0; q < nnz; ++q) z->Bz[2 * q] = z->Ba[q], z->Bz[2 * q + 1] = 0;
    for (int c = 0; c < z->n; ++c) z->Bz[2 * z->dpos[c]] -= creal(sigma), z->Bz[2 * z->dpos[c] + 1] = -cimag(sigma);
    const int st = rt_lu_factor_complex(&z->lu, z->n, z->Bp, z->Bi, z->Bz, e);
    if (!st) return 0;
    if (z->lu.singular) return 1;
    return rt_err_prefix(e, st, "eig band: complex LU of A - (%g + %g i) I", creal(sigma), cimag(sigma));
}

/* ---- one ARPACK run -------------------------------------------------------------------------- */

typedef struct arun {
    int nev, ncv, nconv;
    double complex *d, *z; /* nev + 1 values, n x (nev + 1) vectors */
} arun;

/* one solve with the shift's factorisation: real vectors after a real factorisation, else
 * complex (re, im pairs) */
static int zop_solve(zop *zo, const double *x, double *y, rt_err *e)
{
    if (zo->use_kin) return rt_kin_lu_solve(&zo->kin, x, y, zo->tr, e);
    return rt_lu_solve(&zo->lu, zo->is_real ? zo->Br : zo->Bz, x, y, zo->tr, e);
}

/* after a reverse-communication loop (dnaupd or znaupd, at sigma): the counts, and 0, 1 when
 * ARPACK stalled (restart limit or no shifts: retry with a larger ncv), or an error */
static int naupd_status(const char *which, int info, const int *iparam, double complex sigma, int nev, int ncv, int n,
                        rt_eig_stats *st, rt_err *e)
{
    st->arpack_iters += iparam[2];
    st->op_applies += iparam[8];
    if (info == 1 || info == 3) return 1;
    if (info < 0)
        return rt_err_set(e, ROTYRE_E_SOLVER, "eig band: ARPACK %s error %d at shift %g + %g i (nev %d, ncv %d, n %d)",
                          which, info, creal(sigma), cimag(sigma), nev, ncv, n);
    return ROTYRE_OK;
}

/* arpack_run for a real shift: dnaupd/dneupd in real arithmetic on (A - sigma I)^-1; a complex
 * pair of eigenvalues (two Ritz values) comes out as both members, with v and conj(v), so that
 * ar holds the same as a complex run would (prepare_run keeps one of each pair) */
static int arpack_run_real(zop *zo, double sigma, double tol, uint64_t seed, arun *ar, rt_eig_stats *st, rt_err *e)
{
    const int n = zo->n, nev = ar->nev, ncv = ar->ncv;
    const int lworkl = 3 * ncv * ncv + 6 * ncv;
    double *resid = malloc((size_t)n * sizeof *resid), *v = malloc((size_t)n * ncv * sizeof *v);
    double *workd = malloc(3 * (size_t)n * sizeof *workd), *workl = malloc((size_t)lworkl * sizeof *workl);
    double *workev = malloc(3 * (size_t)ncv * sizeof *workev);
    double *dr = malloc(((size_t)nev + 1) * sizeof *dr), *di = malloc(((size_t)nev + 1) * sizeof *di);
    double *z = malloc((size_t)n * (nev + 1) * sizeof *z);
    int *select = calloc((size_t)ncv, sizeof *select);
    int status = ROTYRE_OK;
    if (!resid || !v || !workd || !workl || !workev || !dr || !di || !z || !select) {
        status = rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory for ARPACK (%d vectors of %d)", ncv, n);
        goto done;
    }
    uint64_t s = 0x9E3779B97F4A7C15ull ^ (seed * 0xD1B54A32D192ED03ull);
    if (!s) s = 1;
    for (int k = 0; k < n; ++k) resid[k] = rng_pm1(&s);
    int iparam[11] = {0}, ipntr[14] = {0};
    iparam[0] = 1, iparam[2] = EIG_MAXIT, iparam[6] = 3; /* exact shifts, restarts, shift-invert */
    int ido = 0, info = 1;
    rt_arpack_lock();
    for (;;) {
        dnaupd_c(&ido, "I", n, "LM", nev, tol, resid, ncv, v, n, iparam, ipntr, workd, workl, lworkl, &info);
        if (ido != -1 && ido != 1) break;
        if (zop_solve(zo, &workd[ipntr[0] - 1], &workd[ipntr[1] - 1], e)) {
            status = rt_err_prefix(e, ROTYRE_E_SOLVER, "eig band: solve at the real shift %g", sigma);
            goto unlock;
        }
    }
    if ((status = naupd_status("dnaupd", info, iparam, sigma, nev, ncv, n, st, e))) goto unlock;
    dneupd_c(1, "A", select, dr, di, z, n, sigma, 0, workev, "I", n, "LM", nev, tol, resid, ncv, v, n, iparam, ipntr,
             workd, workl, lworkl, &info);
    if (info) {
        status = rt_err_set(e, ROTYRE_E_SOLVER, "eig band: ARPACK dneupd error %d at the real shift %g (nev %d, ncv %d)",
                            info, sigma, nev, ncv);
        goto unlock;
    }
    /* dneupd: a pair (j, j + 1), di[j + 1] = -di[j], has the vector of dr[j] + i di[j] in columns j
     * (real part) and j + 1 (imaginary); in shift-invert the first of a pair may have di < 0 */
    const int nc = iparam[4] < nev ? iparam[4] : nev;
    int m = 0;
    for (int j = 0; j < nc && m < nev; ++j) {
        const double *zr = z + (size_t)n * j;
        if (di[j] == 0) {
            ar->d[m] = dr[j];
            for (int q = 0; q < n; ++q) ar->z[(size_t)n * m + q] = zr[q];
            ++m;
        } else if (j + 1 <= nev) {
            const double *zi = z + (size_t)n * (j + 1);
            ar->d[m] = CMPLX(dr[j], di[j]);
            for (int q = 0; q < n; ++q) ar->z[(size_t)n * m + q] = CMPLX(zr[q], zi[q]);
            ++m;
            if (m < nev + 1) {
                ar->d[m] = CMPLX(dr[j], -di[j]);
                for (int q = 0; q < n; ++q) ar->z[(size_t)n * m + q] = CMPLX(zr[q], -zi[q]);
                ++m;
            }
            ++j; /* its conjugate */
        }
    }
    ar->nconv = m;
unlock:
    rt_arpack_unlock();
done:
    free(resid), free(v), free(workd), free(workl), free(workev), free(dr), free(di), free(z), free(select);
    return status;
}

/* Returns ROTYRE_OK with nconv set, 1 when ARPACK stalled (restart limit or no shifts:
 * retry with a larger ncv), or an error. */
static int arpack_run(zop *zo, double complex sigma, double tol, uint64_t seed, arun *ar, rt_eig_stats *st, rt_err *e)
{
    if (zo->is_real) return arpack_run_real(zo, creal(sigma), tol, seed, ar, st, e);
    const int n = zo->n, nev = ar->nev, ncv = ar->ncv;
    const int lworkl = 3 * ncv * ncv + 5 * ncv;
    double complex *resid = malloc((size_t)n * sizeof *resid), *v = malloc((size_t)n * ncv * sizeof *v);
    double complex *workd = malloc(3 * (size_t)n * sizeof *workd), *workl = malloc((size_t)lworkl * sizeof *workl);
    double complex *workev = malloc(2 * (size_t)ncv * sizeof *workev);
    double *rwork = malloc((size_t)ncv * sizeof *rwork);
    int *select = calloc((size_t)ncv, sizeof *select);
    int status = ROTYRE_OK;
    if (!resid || !v || !workd || !workl || !workev || !rwork || !select) {
        status = rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory for ARPACK (%d vectors of %d)", ncv, n);
        goto done;
    }
    uint64_t s = 0x9E3779B97F4A7C15ull ^ (seed * 0xD1B54A32D192ED03ull);
    if (!s) s = 1;
    for (int k = 0; k < n; ++k) {
        const double re = rng_pm1(&s);
        resid[k] = CMPLX(re, rng_pm1(&s));
    }
    int iparam[11] = {0}, ipntr[14] = {0};
    iparam[0] = 1;         /* exact shifts */
    iparam[2] = EIG_MAXIT; /* restarts */
    iparam[6] = 3;         /* shift-invert: OP = (A - sigma I)^-1, zneupd maps back */
    int ido = 0, info = 1; /* info 1: resid is the start vector (deterministic) */
    rt_arpack_lock(); /* ARPACK's SAVE state: one loop at a time per process */
    for (;;) {
        znaupd_c(&ido, "I", n, "LM", nev, tol, resid, ncv, v, n, iparam, ipntr, workd, workl, lworkl, rwork, &info);
        if (ido != -1 && ido != 1) break;
        const double complex *x = &workd[ipntr[0] - 1];
        double complex *y = &workd[ipntr[1] - 1];
        if (zop_solve(zo, (const double *)x, (double *)y, e)) {
            status = rt_err_prefix(e, ROTYRE_E_SOLVER, "eig band: solve at shift %g + %g i", creal(sigma), cimag(sigma));
            goto unlock;
        }
    }
    if ((status = naupd_status("znaupd", info, iparam, sigma, nev, ncv, n, st, e))) goto unlock;
    zneupd_c(1, "A", select, ar->d, ar->z, n, sigma, workev, "I", n, "LM", nev, tol, resid, ncv, v, n, iparam, ipntr,
             workd, workl, lworkl, rwork, &info);
    if (info) {
        status = rt_err_set(e, ROTYRE_E_SOLVER, "eig band: ARPACK zneupd error %d at shift %g + %g i (nev %d, ncv %d)",
                            info, creal(sigma), cimag(sigma), nev, ncv);
        goto unlock;
    }
    ar->nconv = iparam[4] < nev ? iparam[4] : nev;
unlock:
    rt_arpack_unlock();
done:
    free(resid), free(v), free(workd), free(workl), free(workev), free(rwork), free(select);
    return status;
}

/* ---- merging one run's disk into the store ------------------------------------------------------ */

typedef struct disk {
    double complex sigma;
    double rho;
} disk;

/* The run's converged eigenpairs inside its trusted disk D, made ready to merge: lower-half
 * ones mapped to their conjugates (a real matrix), dropped when the run also has the upper
 * one; vectors normalised; residuals. keep[k] != 0 marks the candidates. Returns the largest
 * relative residual among them. */
static double prepare_run(const rt_sparse *A, const band *b, const disk *D, arun *ar, int *keep, double *res,
                          double complex *y)
{
    const int n = A->n, m = ar->nconv;
    double worst = 0;
    /* keep[k]: 0 outside the disk, 1 upper half, 2 mapped from the lower half, 3 claimed partner */
    for (int k = 0; k < m; ++k) {
        double complex *v = &ar->z[(size_t)n * k];
        double complex lam = ar->d[k];
        keep[k] = cabs(lam - D->sigma) < D->rho;
        if (!keep[k]) continue;
        if (cimag(lam) < 0) {
            lam = conj(lam), keep[k] = 2;
            for (int q = 0; q < n; ++q) v[q] = conj(v[q]);
        }
        if (fabs(cimag(lam)) <= EIG_SNAP_REL * fmax(cabs(lam), b->scale)) lam = creal(lam);
        ar->d[k] = lam;
        normalise(n, v);
        res[k] = residual(A, lam, v, y);
        /* only what the band reports: a null space outside it (the tyre at rest: the frozen
         * states' zero eigenvalues) converges no better than 1e-6 and says nothing of the LU */
        if (in_rect(b, lam, 0) && cimag(lam) >= b->w_lo) worst = fmax(worst, res[k] / fmax(cabs(lam), b->scale));
    }
    /* a conjugate pair inside one disk: the mapped copy goes */
    for (int k = 0; k < m; ++k) {
        if (keep[k] != 2) continue;
        int best = -1;
        double bd = INFINITY;
        for (int j = 0; j < m; ++j) {
            if (keep[j] != 1) continue;
            const double d = cabs(ar->d[k] - ar->d[j]);
            if (d <= dtol(b, ar->d[k], res[k], ar->d[j], res[j]) && d < bd) bd = d, best = j;
        }
        if (best >= 0) keep[k] = 0, keep[best] = 3;
    }
    return worst;
}

/* Candidates of run r matched one-to-one against copies earlier runs found (the one with the
 * smaller residual stays); the rest are new. *in_disk, *added: counts for the log. */
static int merge_run(const rt_sparse *A, const band *b, store *S, const disk *dk, int r, const arun *ar,
                     const int *keep, const double *res, int *in_disk, int *added, rt_err *e)
{
    const int n = A->n;
    const disk *D = &dk[r];
    for (int g = 0; g < S->cnt; ++g) S->used[g] = 0;
    const double margin = 1e-6 * b->w1;
    *in_disk = *added = 0;
    for (int k = 0; k < ar->nconv; ++k) {
        if (!keep[k]) continue;
        ++*in_disk;
        const double complex lam = ar->d[k];
        const double complex *v = &ar->z[(size_t)n * k];
        int best = -1;
        double bd = INFINITY;
        for (int g = 0; g < S->cnt; ++g) {
            if (S->used[g] || S->run[g] == r) continue;
            const double d = cabs(lam - S->lam[g]);
            if (d > dtol(b, lam, res[k], S->lam[g], S->res[g]) || d >= bd) continue;
            /* both runs should have seen it */
            const disk *G = &dk[S->run[g]];
            if (cabs(lam - G->sigma) > G->rho * (1 + 1e-6) || cabs(S->lam[g] - D->sigma) > D->rho * (1 + 1e-6)) continue;
            bd = d, best = g;
        }
        if (best >= 0) {
            S->used[best] = 1;
            if (res[k] < S->res[best]) {
                S->lam[best] = lam, S->res[best] = res[k];
                memcpy(&S->vec[(size_t)best * n], v, (size_t)n * sizeof *v);
            }
        } else if (in_rect(b, lam, margin)) {
            const int st = store_push(S, lam, v, res[k], r, e);
            if (st) return st;
            ++*added;
        }
    }
    return ROTYRE_OK;
}

/* lowest point of [w0, inf) not inside a covered slab of column j */
static double lowest_uncovered(const double *lo, const double *hi, const int *col, int cnt, int j, double w0)
{
    double u = w0;
    for (int moved = 1; moved;) {
        moved = 0;
        for (int k = 0; k < cnt; ++k)
            if (col[k] == j && lo[k] <= u && hi[k] > u) u = hi[k], moved = 1;
    }
    return u;
}

/* arpack_run, and once more with twice the ncv when it stalled (still 1 if that stalls too) */
static int arpack_run_grow(zop *zo, double complex sigma, double tol, uint64_t seed, arun *ar, rt_eig_stats *st,
                           rt_err *e)
{
    int status = arpack_run(zo, sigma, tol, seed, ar, st, e);
    if (status == 1 && ar->ncv < zo->n) {
        ar->ncv = 2 * ar->ncv < zo->n ? 2 * ar->ncv : zo->n;
        status = arpack_run(zo, sigma, tol, seed + 1000, ar, st, e);
    }
    return status;
}

/* factorise A - sigma I (stepping off an eigenvalue that makes it singular: up the imaginary
 * axis, or left along the real one for a real shift) and run ARPACK */
static int shift_run(zop *zo, const band *b, double complex *sig, int is_real, arun *ar, rt_eig_stats *st, rt_err *e)
{
    for (int tries = 0;; ++tries) {
        const int f = zop_factor(zo, *sig, is_real, e);
        ++st->factorisations;
        if (f < 0) return f;
        if (f == 0) break;
        if (tries == 3)
            return rt_err_set(e, ROTYRE_E_SOLVER, "eig band: A - sigma I singular at sigma = %g + %g i after 3 steps off",
                              creal(*sig), cimag(*sig));
        const double step = 1e-6 * (b->w1 - b->w0) * (tries + 1);
        *sig += is_real ? -step : CMPLX(0, step);
    }
    const double complex sigma = *sig;
    const double w = cimag(sigma);
    const uint64_t seed = (uint64_t)st->shifts + 1;
    const int status = arpack_run_grow(zo, sigma, b->tol, seed, ar, st, e);
    if (status == 1)
        return rt_err_set(e, ROTYRE_E_SOLVER, "eig band: ARPACK did not converge at %g Hz (nev %d, ncv %d, %d restarts)",
                          w / (2 * M_PI), ar->nev, ar->ncv, EIG_MAXIT);
    if (status) return status;
    ++st->shifts;
    if (ar->nconv < 1)
        return rt_err_set(e, ROTYRE_E_SOLVER, "eig band: ARPACK converged no eigenvalue at %g Hz", w / (2 * M_PI));
    return ROTYRE_OK;
}

/* a column of shifts c + i w covering the strip c - hw <= Re <= c + hw of the rectangle */
typedef struct column {
    double c, s_est; /* Re of the shifts; predicted slab half-height of the next run */
    int nev;
} column;

static void columns_set(column *col, int K, const band *b, int nev)
{
    const double hw = b->h / K;
    for (int j = 0; j < K; ++j) col[j].c = -b->h + (2 * j + 1) * hw, col[j].s_est = 0, col[j].nev = nev;
}

/* ---- the factorisations kept for the left eigenvectors ---------------------------------------- */

typedef struct kept_shift {
    zop zo;
    double complex sigma;
    int nev, ncv, is_real;
} kept_shift;

struct rt_eig_kept {
    int n, cnt, cap;
    kept_shift *k;
};

void rt_eig_kept_free(rt_eig_kept *kp)
{
    if (!kp) return;
    for (int j = 0; j < kp->cnt; ++j) zop_free(&kp->k[j].zo);
    free(kp->k);
    free(kp);
}

/* the run's factorisation moves into kp; zo is then initialised anew for the next shift */
static int kept_push(rt_eig_kept *kp, zop *zo, const rt_sparse *F, double complex sigma, const arun *ar, rt_err *e)
{
    if (kp->cnt == kp->cap) {
        const int cap = kp->cap ? 2 * kp->cap : 8;
        kept_shift *k = realloc(kp->k, (size_t)cap * sizeof *k);
        if (!k) return rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory for the kept factorisations");
        kp->k = k, kp->cap = cap;
    }
    kept_shift *k = &kp->k[kp->cnt++];
    k->zo = *zo, k->sigma = sigma, k->nev = ar->nev, k->ncv = ar->ncv, k->is_real = zo->is_real;
    const int tr = zo->tr;
    const int st = zop_init(zo, F, e);
    zo->tr = tr;
    return st;
}

/* A: the matrix whose eigenpairs are sought; F, tr: the one factored, and whether its solves are
 * transposed (A = F^T); kp (optional): receives the accepted shifts' factorisations */
static int band_arpack(const rt_sparse *A, const rt_sparse *F, int tr, const band *b, store *S, rt_eig_stats *st,
                       rt_eig_kept *kp, rt_err *e)
{
    const int n = A->n;
    zop zo;
    int status = zop_init(&zo, F, e);
    zo.tr = tr;
    disk *dk = malloc(EIG_MAX_SHIFTS * sizeof *dk);
    double *lo = malloc(EIG_MAX_SHIFTS * sizeof *lo), *hi = malloc(EIG_MAX_SHIFTS * sizeof *hi);
    int *scol = malloc(EIG_MAX_SHIFTS * sizeof *scol);
    const int nev_cap = b->nev0 * EIG_NEV_GROWTH < n - 2 ? b->nev0 * EIG_NEV_GROWTH : n - 2;
    double complex *y = malloc((size_t)n * sizeof *y);
    int *keep = malloc(((size_t)nev_cap + 1) * sizeof *keep);
    double *res = malloc(((size_t)nev_cap + 1) * sizeof *res);
    arun ar = {0};
    if (!status && (!dk || !lo || !hi || !scol || !y || !keep || !res))
        status = rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory");
    /* a run is repeated at a moved shift when an eigenvalue sits this close to the shift
     * (the factorisation is then nearly singular and the other eigenpairs lose accuracy) or
     * when an eigenpair's residual in A shows it */
    const double res_bad = fmax(1e-6, 1e3 * b->tol);
    column col[EIG_MAX_COLUMNS];
    int K = 1, nslab = 0, nrun = 0;
    columns_set(col, K, b, b->nev0);
    while (!status) {
        const double hw = b->h / K;
        /* the column whose coverage is lowest goes next: the band fills from below */
        int j = -1;
        double u = INFINITY;
        for (int q = 0; q < K; ++q) {
            const double uq = lowest_uncovered(lo, hi, scol, nslab, q, b->w0);
            if (uq < b->w1 && uq < u) u = uq, j = q;
        }
        if (j < 0) break;
        /* enough final eigenvalues below u: the max_modes lowest are known */
        int final = 0;
        for (int g = 0; g < S->cnt; ++g)
            final += in_rect(b, S->lam[g], 0) && cimag(S->lam[g]) >= b->w_lo && cimag(S->lam[g]) <= u;
        if (final >= b->max_modes) {
            st->truncated = 1;
            break;
        }
        if (nrun >= EIG_MAX_SHIFTS) {
            status = rt_err_set(e, ROTYRE_E_SOLVER, "eig band: %d shifts did not cover the band (stuck at %g Hz)", nrun,
                                u / (2 * M_PI));
            break;
        }
        column *C = &col[j];
        /* the first run of a band from 0 about a real shift just left of 0, in real arithmetic:
         * its disk holds both members of each pair at half the cost of a complex run (one
         * real LU, real solves); after it, shifts on the imaginary axis, at least 1 % of the
         * band above u (never the same shift twice) */
        const int is_real = nrun == 0 && K == 1 && b->w0 == 0;
        double complex sig = is_real ? -0.01 * (b->w1 - b->w0)
                                     : CMPLX(C->c, fmin(u + fmax(EIG_PLACE * C->s_est, 0.01 * (b->w1 - b->w0)), b->w1));
        const int nev = C->nev;
        ar.nev = nev;
        ar.ncv = EIG_NCV(nev) < n ? EIG_NCV(nev) : n;
        free(ar.d), free(ar.z);
        ar.d = malloc(((size_t)nev + 1) * sizeof *ar.d);
        ar.z = malloc((size_t)n * (nev + 1) * sizeof *ar.z);
        if (!ar.d || !ar.z) {
            status = rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory for %d eigenvectors of %d", nev, n);
            break;
        }
        const int r = nrun;
        const double t0 = rt_wall_seconds();
        for (int attempt = 0;; ++attempt) {
            status = shift_run(&zo, b, &sig, is_real, &ar, st, e);
            if (status) break;
            double rfar = 0, dmin = INFINITY;
            for (int k = 0; k < ar.nconv; ++k) {
                const double d = cabs(ar.d[k] - sig);
                rfar = fmax(rfar, d), dmin = fmin(dmin, d);
            }
            dk[r].sigma = sig, dk[r].rho = rfar * EIG_RHO_SAFE;
            const double worst = prepare_run(A, b, &dk[r], &ar, keep, res, y);
            if (dmin >= 1e-3 * rfar && worst <= res_bad) break;
            if (attempt == 2) {
                status = rt_err_set(e, ROTYRE_E_SOLVER,
                                    "eig band: inaccurate eigenpairs near %g Hz after 3 shifts (nearest eigenvalue %g "
                                    "1/s from the shift, %g to the farthest; relative residual up to %g)",
                                    cimag(sig) / (2 * M_PI), dmin, rfar, worst);
                break;
            }
            ++st->moves;
            sig += is_real ? -0.05 * rfar : CMPLX(0, 0.05 * rfar); /* step away from the eigenvalue on the shift */
        }
        if (status) break;
        ++nrun;
        if (nev > st->nev_max) st->nev_max = nev;
        int in_disk = 0, added = 0;
        status = merge_run(A, b, S, dk, r, &ar, keep, res, &in_disk, &added, e);
        if (status) break;
        if (kp && (status = kept_push(kp, &zo, F, sig, &ar, e))) break;
        /* the slab of the column's strip the disk covers (a real shift sits off the strip's centre) */
        const double w = cimag(sig), rho = dk[r].rho, off = hw + fabs(creal(sig) - C->c);
        const double s = rho > off ? sqrt(rho * rho - off * off) : 0;
        if (s > 0) lo[nslab] = w - s, hi[nslab] = w + s, scol[nslab++] = j;
        if (st->nlog < RT_EIG_LOG) {
            rt_eig_shift *L = &st->log[st->nlog++];
            L->re = creal(sig), L->f_hz = w / (2 * M_PI), L->radius = rho;
            L->lo_hz = (w - s) / (2 * M_PI), L->hi_hz = (w + s) / (2 * M_PI);
            L->nev = nev, L->nconv = ar.nconv, L->in_disk = in_disk, L->added = added;
            L->seconds = rt_wall_seconds() - t0;
        }
        /* too dense for a disk across the column even with the most eigenvalues per run:
         * twice the columns, each half as wide (what was found stays) */
        if (nev == nev_cap && rho < 0.8 * EIG_RADIUS_H * hw) {
            int K2 = 2 * K; /* enough columns for disks of this radius */
            while (K2 <= EIG_MAX_COLUMNS && rho < 0.8 * EIG_RADIUS_H * b->h / K2) K2 *= 2;
            if (K2 > EIG_MAX_COLUMNS) {
                status = rt_err_set(e, ROTYRE_E_SOLVER,
                                    "eig band: at %g Hz the %d nearest eigenvalues lie within %g 1/s of the shift: %d "
                                    "columns of shifts across |Re| <= %g 1/s could not cover the band (raise "
                                    "nev_per_shift or lower max_decay)",
                                    w / (2 * M_PI), nev, rho, EIG_MAX_COLUMNS, b->h);
                break;
            }
            const double want = ceil(nev * EIG_RADIUS_H * (b->h / K2) / rho);
            K = K2, nslab = 0;
            columns_set(col, K, b, want > nev_cap ? nev_cap : want < b->nev0 ? b->nev0 : (int)want);
            continue;
        }
        /* nev for the column's next shift: the density of this disk (eigenvalues near the axis,
         * radius proportional to their number) asks for a radius of 1.5 hw (slab half-height
         * 1.1 hw), never fewer than nev_per_shift; and the slab it will give */
        const double want = ceil(nev * EIG_RADIUS_H * hw / rho);
        C->nev = want > nev_cap ? nev_cap : want < b->nev0 ? b->nev0 : (int)want;
        const double rho_next = rho * C->nev / nev;
        C->s_est = rho_next > hw ? sqrt(rho_next * rho_next - hw * hw) : 0;
    }
    st->columns = K;
    free(ar.d), free(ar.z), free(dk), free(lo), free(hi), free(scol), free(y), free(keep), free(res);
    zop_free(&zo);
    return status;
}

/* the left search: the eigenpairs of A^T at each kept shift, transposed solves of its kept
 * factorisation, the same nev (no factorisation, no placement); AT for the residuals */
static int band_replay(const rt_sparse *AT, rt_eig_kept *kp, const band *b, store *S, rt_eig_stats *st, rt_err *e)
{
    const int n = AT->n;
    int nev_max = 1;
    for (int j = 0; j < kp->cnt; ++j) nev_max = kp->k[j].nev > nev_max ? kp->k[j].nev : nev_max;
    disk *dk = malloc((size_t)(kp->cnt ? kp->cnt : 1) * sizeof *dk);
    double complex *y = malloc((size_t)n * sizeof *y);
    int *keep = malloc(((size_t)nev_max + 1) * sizeof *keep);
    double *res = malloc(((size_t)nev_max + 1) * sizeof *res);
    arun ar = {0};
    ar.d = malloc(((size_t)nev_max + 1) * sizeof *ar.d);
    ar.z = malloc((size_t)n * (nev_max + 1) * sizeof *ar.z);
    int status = ROTYRE_OK;
    if (!dk || !y || !keep || !res || !ar.d || !ar.z) status = rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory");
    for (int j = 0; j < kp->cnt && !status; ++j) {
        kept_shift *k = &kp->k[j];
        const double t0 = rt_wall_seconds();
        k->zo.tr = 1;
        ar.nev = k->nev, ar.ncv = k->ncv;
        const uint64_t seed = (uint64_t)st->shifts + 1;
        status = arpack_run_grow(&k->zo, k->sigma, b->tol, seed, &ar, st, e);
        k->zo.tr = 0;
        if (status == 1)
            status = rt_err_set(e, ROTYRE_E_SOLVER, "eig band: ARPACK on A^T did not converge at %g Hz (nev %d, ncv %d)",
                                cimag(k->sigma) / (2 * M_PI), ar.nev, ar.ncv);
        if (status) break;
        ++st->shifts;
        double rfar = 0;
        for (int q = 0; q < ar.nconv; ++q) rfar = fmax(rfar, cabs(ar.d[q] - k->sigma));
        dk[j].sigma = k->sigma, dk[j].rho = rfar * EIG_RHO_SAFE;
        prepare_run(AT, b, &dk[j], &ar, keep, res, y);
        int in_disk = 0, added = 0;
        if ((status = merge_run(AT, b, S, dk, j, &ar, keep, res, &in_disk, &added, e))) break;
        if (st->nlog < RT_EIG_LOG) {
            rt_eig_shift *L = &st->log[st->nlog++];
            L->re = creal(k->sigma), L->f_hz = cimag(k->sigma) / (2 * M_PI), L->radius = dk[j].rho;
            L->lo_hz = L->hi_hz = NAN;
            L->nev = ar.nev, L->nconv = ar.nconv, L->in_disk = in_disk, L->added = added;
            L->seconds = rt_wall_seconds() - t0;
        }
    }
    free(dk), free(y), free(keep), free(res), free(ar.d), free(ar.z);
    return status;
}

/* ---- entry ------------------------------------------------------------------------------- */

typedef struct ord {
    double complex lam;
    int g;
} ord;

static int by_imag(const void *pa, const void *pb)
{
    const ord *a = pa, *b = pb;
    const double x = cimag(a->lam), y = cimag(b->lam);
    if (x != y) return (x > y) - (x < y);
    return (creal(a->lam) > creal(b->lam)) - (creal(a->lam) < creal(b->lam));
}

/* B = A^T, CSC with rows ascending (a counting sort by row) */
static int csc_transpose(const rt_sparse *A, rt_sparse *B, rt_err *e)
{
    const int n = A->n;
    const int64_t nnz = A->p[n];
    B->n = n;
    B->p = calloc((size_t)n + 1, sizeof *B->p);
    B->i = malloc((size_t)(nnz ? nnz : 1) * sizeof *B->i);
    B->x = malloc((size_t)(nnz ? nnz : 1) * sizeof *B->x);
    int64_t *next = malloc((size_t)n * sizeof *next);
    if (!B->p || !B->i || !B->x || !next) {
        free(B->p), free(B->i), free(B->x), free(next);
        memset(B, 0, sizeof *B);
        return rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory for A^T (%lld entries)", (long long)nnz);
    }
    for (int64_t q = 0; q < nnz; ++q) B->p[A->i[q] + 1]++;
    for (int r = 0; r < n; ++r) B->p[r + 1] += B->p[r];
    for (int r = 0; r < n; ++r) next[r] = B->p[r];
    for (int c = 0; c < n; ++c)
        for (int64_t q = A->p[c]; q < A->p[c + 1]; ++q) {
            const int64_t w = next[A->i[q]]++;
            B->i[w] = c, B->x[w] = A->x[q];
        }
    free(next);
    return ROTYRE_OK;
}

/* rt_eig_band (kp: keep the factorisations, or NULL), or with replay the left search on kp's shifts */
static int band_search(const rt_sparse *A, const rt_eig_opts *o, int *nfound, double complex *lambda,
                       double complex *vec, rt_eig_stats *stats, rt_eig_kept *kp, int replay, rt_err *e)
{
    rt_eig_stats st0;
    rt_eig_stats *st = stats ? stats : &st0;
    memset(st, 0, sizeof *st);
    if (!nfound || !lambda) return rt_err_set(e, ROTYRE_E_ARG, "eig band: no output arrays");
    *nfound = 0;
    int status = check_matrix(A, e);
    band b = {0};
    if (!status) status = resolve_opts(o, A->n, &b, e);
    if (status) return status;
    st->max_decay = b.h;
    const int n = A->n;
    /* the transposed problem: residuals and the dense path on A^T, factorisations of A */
    const rt_sparse *F = A;
    rt_sparse AT = {0};
    const int tr = replay || (o && o->transpose);
    if (tr) {
        if ((status = csc_transpose(A, &AT, e))) return status;
        A = &AT;
    }
    store S = {0};
    S.n = n;
    if (replay) status = band_replay(A, kp, &b, &S, st, e);
    else status = n <= b.dense_max ? band_dense(A, &b, &S, st, e) : band_arpack(A, F, tr, &b, &S, st, kp, e);
    ord *od = NULL;
    double complex *y = NULL;
    if (!status) {
        od = malloc((size_t)(S.cnt > 0 ? S.cnt : 1) * sizeof *od);
        y = malloc((size_t)n * sizeof *y);
        if (!od || !y) status = rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory");
    }
    if (!status) {
        int m = 0;
        for (int g = 0; g < S.cnt; ++g)
            if (in_rect(&b, S.lam[g], 0) && cimag(S.lam[g]) >= b.w_lo) od[m].lam = S.lam[g], od[m++].g = g;
        qsort(od, (size_t)m, sizeof *od, by_imag);
        st->in_band = m;
        if (m > b.max_modes) st->truncated = 1, m = b.max_modes;
        for (int k = 0; k < m; ++k) {
            const int g = od[k].g;
            lambda[k] = S.lam[g];
            if (vec) memcpy(&vec[(size_t)k * n], &S.vec[(size_t)g * n], (size_t)n * sizeof *vec);
            const double rel = residual(A, S.lam[g], &S.vec[(size_t)g * n], y) / fmax(cabs(S.lam[g]), b.scale);
            st->max_residual = fmax(st->max_residual, rel);
        }
        *nfound = m;
    }
    free(od), free(y);
    store_free(&S);
    free(AT.p), free(AT.i), free(AT.x);
    return status;
}

int rt_eig_band(const rt_sparse *A, const rt_eig_opts *o, int *nfound, double complex *lambda, double complex *vec,
                rt_eig_stats *stats, rt_err *e)
{
    return band_search(A, o, nfound, lambda, vec, stats, NULL, 0, e);
}

int rt_eig_band_kept(const rt_sparse *A, const rt_eig_opts *o, int *nfound, double complex *lambda,
                     double complex *vec, rt_eig_stats *stats, rt_eig_kept **kept, rt_err *e)
{
    if (!kept) return rt_err_set(e, ROTYRE_E_ARG, "eig band: no place for the kept factorisations");
    *kept = calloc(1, sizeof **kept);
    if (!*kept) return rt_err_set(e, ROTYRE_E_NOMEM, "eig band: out of memory");
    (*kept)->n = A ? A->n : 0;
    const int st = band_search(A, o, nfound, lambda, vec, stats, *kept, 0, e);
    if (st) rt_eig_kept_free(*kept), *kept = NULL;
    return st;
}

int rt_eig_left_vectors(const rt_sparse *A, const rt_eig_opts *o, rt_eig_kept *kept, int nm,
                        const double complex *lambda, double complex *W, rt_eig_stats *stats, rt_err *e)
{
    if (nm <= 0) return ROTYRE_OK;
    if (!A || !o || !lambda || !W) return rt_err_set(e, ROTYRE_E_ARG, "left eigenvectors: no matrix, options or arrays");
    rt_eig_opts ot = *o;
    ot.transpose = 1;
    if (ot.max_modes < nm) ot.max_modes = nm;
    const int n = A->n, cap = ot.max_modes;
    double complex *mu = malloc((size_t)cap * sizeof *mu), *U = malloc((size_t)cap * n * sizeof *U);
    char *used = calloc((size_t)cap, 1);
    int status = ROTYRE_OK, nmu = 0;
    if (!mu || !U || !used) {
        status = rt_err_set(e, ROTYRE_E_NOMEM, "left eigenvectors: out of memory (%d vectors of %d)", cap, n);
        goto done;
    }
    /* kept factorisations (none when the dense path served): replayed with transposed solves */
    const int replay = kept && kept->cnt > 0;
    if (replay && kept->n != n) {
        status = rt_err_set(e, ROTYRE_E_ARG, "left eigenvectors: kept factorisations of n = %d for a matrix of n = %d",
                            kept->n, n);
        goto done;
    }
    if ((status = band_search(A, &ot, &nmu, mu, U, stats, kept, replay, e))) {
        status = rt_err_prefix(e, status, "left eigenvectors (the band search on A^T%s)",
                               replay ? ", at the kept shifts" : "");
        goto done;
    }
    const double floor_ = 1e-3 * 2 * M_PI * ot.fmax_hz;
    for (int k = 0; k < nm && !status; ++k) {
        int best = -1;
        double bd = INFINITY;
        for (int j = 0; j < nmu; ++j) {
            const double d = cabs(mu[j] - lambda[k]);
            if (!used[j] && d < bd) bd = d, best = j;
        }
        if (best < 0 || bd > 1e-6 * fmax(cabs(lambda[k]), floor_)) {
            status = rt_err_set(e, ROTYRE_E_SOLVER,
                                "left eigenvectors: no eigenvalue of A^T within 1e-6 of %g%+g i (nearest %g away; %d "
                                "found for %d)",
                                creal(lambda[k]), cimag(lambda[k]), bd, nmu, nm);
            break;
        }
        used[best] = 1;
        const double complex *u = U + (size_t)best * n;
        double complex *w = W + (size_t)k * n;
        for (int q = 0; q < n; ++q) w[q] = conj(u[q]);
    }
done:
    free(mu), free(U), free(used);
    return status;
}
