/*
 * All eigenvalues of a real nonsymmetric sparse matrix in a frequency band
 * (docs/theory.md §16): the state matrix A of x' = A x of the rolling tyre (damped,
 * gyroscopic), whose eigenvalues come in conjugate pairs close to the imaginary axis.
 *
 * Wanted: every eigenvalue lambda in the rectangle
 *     2 pi fmin <= Im(lambda) <= 2 pi fmax,   |Re(lambda)| <= max_decay,
 * one of each conjugate pair (Im >= 0; real eigenvalues once, when fmin = 0).
 * Method: ARPACK shift-invert; for a band from 0 the first run about a real shift just left
 * of 0 (dnaupd/dneupd, a real LU: both members of each pair at half a complex run's cost),
 * then znaupd/zneupd about shifts sigma_k = i w_k on the imaginary axis, (A - sigma_k I)^-1
 * through a complex UMFPACK factorisation (velocities eliminated when A has the tyre's
 * kinematic rows: linear/kinematic_lu.h); each run's nev nearest
 * eigenvalues are trusted inside the disk they fill, disks are merged (one-to-one matching
 * of the copies two runs share) until their slabs of the rectangle cover the band. When
 * even 4 nev_per_shift eigenvalues do not reach across the strip, the strip is split into
 * columns of shifts off the axis (slow: keep max_decay as small as the physics allows).
 * Small matrices (n <= dense_max) go to LAPACK dgeev instead.
 */
#ifndef RT_EIG_BAND_H
#define RT_EIG_BAND_H

#include <complex.h>
#include <stdint.h>

#include "rt_error.h"

/** Real n x n matrix in compressed sparse columns: rows i[p[c] .. p[c+1]-1] of column c, values x.
 *  Row indices need not be sorted; no duplicates; the diagonal may be absent (zero). */
typedef struct rt_sparse {
    int n;
    int64_t *p, *i;
    double *x;
} rt_sparse;

/** Options; a zero field takes its default. */
typedef struct rt_eig_opts {
    double fmin_hz, fmax_hz; /* band of Im(lambda) / (2 pi), 0 <= fmin < fmax */
    double max_decay;        /* |Re(lambda)| bound [1/s]; 0: 0.05 * 2 pi fmax (5 % damping at fmax) */
    int max_modes;           /* capacity of lambda[] and vec[] (required, >= 1) */
    double tol;              /* ARPACK relative tolerance; 0: 1e-12 */
    int nev_per_shift;       /* eigenvalues requested per shift; 0: 32 (grows to 4x where they are dense) */
    int dense_max;           /* LAPACK dgeev for n <= dense_max; 0: 600; negative: never */
    int transpose;           /* 1: the eigenpairs of A^T (A's left eigenvectors, conjugated), from A's own
                              * factorisations with transposed solves (the kinematic LU serves) */
} rt_eig_opts;

/** One ARPACK run (for reports): shift re + i 2 pi f_hz, trusted radius [1/s], covered slab of the band. */
typedef struct rt_eig_shift {
    double re, f_hz, radius, lo_hz, hi_hz;
    double seconds;                 /* factorisation and ARPACK (all attempts at this position) */
    int nev, nconv, in_disk, added; /* requested, converged, inside the radius, new eigenvalues */
} rt_eig_shift;

#define RT_EIG_LOG 64

/** What it took (for benchmarks and reports). */
typedef struct rt_eig_stats {
    int dense;            /* 1: the dense LAPACK path was used */
    int shifts;           /* ARPACK runs, including repeated ones */
    int columns;          /* columns of shifts across the strip (1: all on the imaginary axis) */
    int moves;            /* runs repeated at a moved shift (an eigenvalue too close, or poor residuals) */
    int factorisations;   /* complex LU factorisations (incl. retries at a singular shift) */
    int arpack_iters;     /* Arnoldi restart iterations, summed over the runs */
    long op_applies;      /* (A - sigma I)^-1 x applications (LU solves), summed */
    int nev_max;          /* largest nev used */
    int in_band;          /* eigenvalues found in the rectangle (before truncation to max_modes) */
    int truncated;        /* 1: more than max_modes eigenvalues: the max_modes lowest are returned */
    double max_decay;     /* the |Re| bound used [1/s] */
    double max_residual;  /* max over returned modes of |A v - lambda v| / (max(|lambda|, 1e-3 w1) |v|) */
    int nlog;             /* accepted runs in log[] (the first RT_EIG_LOG) */
    rt_eig_shift log[RT_EIG_LOG];
} rt_eig_stats;

/**
 * Eigenvalues of A in the band (see above), sorted by Im ascending, at most o->max_modes
 * (the lowest when there are more; stats->truncated says so). vec (optional, n complex per
 * mode, column k for lambda[k]): right eigenvectors, unit 2-norm, largest component real
 * positive. stats optional. Returns ROTYRE_OK, ROTYRE_E_ARG (bad matrix or options),
 * ROTYRE_E_NOMEM, or ROTYRE_E_SOLVER with where and why. Not reentrant across threads:
 * ARPACK keeps SAVE'd state between its reverse-communication calls.
 */
int rt_eig_band(const rt_sparse *A, const rt_eig_opts *o, int *nfound, double complex *lambda, double complex *vec,
                rt_eig_stats *stats, rt_err *e);

/** The factorisations of a band search's shifts (rt_eig_band_kept), for rt_eig_left_vectors. */
typedef struct rt_eig_kept rt_eig_kept;

/**
 * rt_eig_band, and the accepted shifts' factorisations (with their nev) kept in *kept (free
 * with rt_eig_kept_free; NULL on error). They refer to A's arrays, which must outlive *kept.
 * Memory: one LU per shift (about 150 MB each on the shipped mesh).
 */
int rt_eig_band_kept(const rt_sparse *A, const rt_eig_opts *o, int *nfound, double complex *lambda,
                     double complex *vec, rt_eig_stats *stats, rt_eig_kept **kept, rt_err *e);

void rt_eig_kept_free(rt_eig_kept *kept);

/**
 * Left eigenvectors of A for the eigenvalues lambda[0..nm-1] (as rt_eig_band returned them, with
 * the options o it was given): the band search on A^T (o->transpose) with the same options,
 * each lambda matched to the nearest eigenvalue found within 1e-6 of its modulus (and of the
 * band's scale); W[k] = conj(u) of that eigenvector (w^H A = lambda w^H), unit 2-norm, not yet
 * biorthonormalised (rt_tf_modal_build does that). ROTYRE_E_SOLVER names an eigenvalue that
 * found no partner. With kept (from rt_eig_band_kept on this A with these options): ARPACK on
 * A^T at the same shifts with the same nev, by transposed solves of the kept factorisations
 * (no factorisation at all); without: one more band search (as many factorisations as the
 * modes' own). Either instead of one complex LU per mode (rt_tf_left_vectors).
 */
int rt_eig_left_vectors(const rt_sparse *A, const rt_eig_opts *o, rt_eig_kept *kept, int nm,
                        const double complex *lambda, double complex *W, rt_eig_stats *stats, rt_err *e);

#endif
