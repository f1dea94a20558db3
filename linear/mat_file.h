/*
 * MATLAB .mat files through libmatio: the matrices of the linear model (`model.mat`),
 * transfer functions and mode shapes are written here, and read back by tests and by the
 * jobs that start from a model file (`rotyre linsim`, `rotyre tf`).
 *
 * FILE FORMAT. MAT-file level 5 with every variable zlib-compressed (what MATLAB's `save`
 * writes by default, `-v7`): for `load` in MATLAB and Octave and scipy.io.loadmat in Python
 * (sparse matrices come back as scipy.sparse.csc_matrix); neither MATLAB, Octave nor scipy
 * was at hand to cross-check the files, matio reads them back bit for bit. Debian 12's
 * libmatio 1.5.23 is built with HDF5 1.10.8, so MAT 7.3 would be available, but it is not
 * used: (1) HDF5 prints its error stack to stderr (the library must never print), (2) after
 * a write error (disk full) matio's v7.3 writer reports success for each variable, and the
 * failed H5Fclose leaves HDF5 with a broken file id that crashes the process at exit
 * (tried here with RLIMIT_FSIZE), (3) scipy.io.loadmat cannot read v7.3, (4) a v7.3 file
 * is much larger for small variables. Level 5 limits each variable to 2 GiB uncompressed
 * and sparse matrices to 2^31 - 1 entries (32-bit indices in the file; matio writes them as
 * miUINT32 where MATLAB itself writes miINT32); both limits are checked,
 * and are far above the sizes of this model (A of a 20 000-state model with 100 entries
 * per column is 24 MB).
 *
 * WRITING is all or nothing. rt_mat_open creates a temporary file next to `path`
 * (`path.partial-<pid>-<n>`, permissions from the umask). rt_mat_close closes it, syncs it to
 * disk, checks it (the element tags of the file must account for exactly its size and the
 * variables must read back under the names written, in order: matio itself does not report
 * short writes), and only then renames it over `path`. Any failure, in any call, makes
 * rt_mat_close (or rt_mat_discard) delete the temporary file and leave an existing `path`
 * untouched; a failed call poisons the handle, so later calls on it fail too. Write errors
 * such as a full disk therefore surface at rt_mat_close, with the path in the message.
 *
 * Names (variables and struct fields) must be valid MATLAB identifiers, as isvarname says:
 * a letter, then letters, digits or '_', at most 63 characters, not a keyword. A name may
 * appear once per file. Strings are ASCII (printable, 0x20..0x7e), stored as 16-bit chars
 * like MATLAB's own (matio 1.5.23 corrupts 8-bit text in compressed cells). Matrices are column
 * major, sparse matrices compressed sparse column (CSC) with 0-based int64 indices, row
 * indices strictly increasing within each column. Entries are written as given, including
 * explicitly stored zeros: the structural pattern of a Jacobian survives the round trip
 * (readers that build the CSC arrays as stored, scipy for one, keep them). Empty matrices
 * (0 x n, n x 0) are fine; an empty sparse matrix gets nzmax 1, because MATLAB refuses to
 * load nzmax 0 (scipy/scipy#4212). Non-finite values are written as they are. Handles share
 * nothing: separate files may be written from separate threads.
 *
 * What each call writes, as MATLAB sees it:
 *   rt_mat_sparse          sparse double, nrows x ncols
 *   rt_mat_dense           double, nrows x ncols
 *   rt_mat_dense_complex   complex double, nrows x ncols
 *   rt_mat_string          char, 1 x strlen (0 x 0 for "")
 *   rt_mat_strings         cell, n x 1, each cell char 1 x strlen (0 x 0 for "")
 *   rt_mat_struct_scalars  struct, 1 x 1, each field a double 1 x 1
 *
 * READING accepts any MAT file matio opens (level 5, and v7.3 through HDF5 when a user
 * saved one from MATLAB with -v7.3), checks class, size and (for sparse matrices) the
 * index structure before copying anything out, and allocates the results (caller frees).
 *
 * THE LINEAR MODEL FILE `model.mat` (written by rt_mat_write_linear_model; layout version 1).
 * The model, with x, u, y the deviations from the steady state x0, u = 0, y0:
 *     dx/dt = A x + B u + Bp du/dt,        y = C x + D u + Dp du/dt
 * (Bp, Dp are the paper's B', D'), so G(s) = C (sI - A)^-1 (B + s Bp) + D + s Dp.
 * nx states, nu inputs, ny outputs. SI units.
 *
 *   variable         MATLAB class, size              contents
 *   rotyre_format    char 1 x 21                     'rotyre linear model 1' (layout version)
 *   A                sparse double  nx x nx
 *   B                sparse double  nx x nu
 *   Bp               sparse double  nx x nu
 *   C                sparse double  ny x nx
 *   D                sparse double  ny x nu
 *   Dp               sparse double  ny x nu
 *   state_names      cell nx x 1, of char 1 x k      one name per state, in state order
 *   input_names      cell nu x 1, of char 1 x k      e.g. rim, ground, patch road heights
 *   output_names     cell ny x 1, of char 1 x k      e.g. spindle forces and moments
 *   x0               double nx x 1                   the steady state (Eulerian slots)
 *   y0               double ny x 1                   the outputs at the steady state
 *   operating_point  struct 1 x 1                    double scalar fields, the unit in the
 *                                                    name: speed_mps, load_N, Omega0_rad_s,
 *                                                    and what else the writer has (e.g.
 *                                                    pressure_Pa, camber_rad, toe_rad,
 *                                                    axle_height_m, rolling_radius_m)
 *   tyre_file        char 1 x k                      the property file (only when given)
 *
 * The variables are stored in this order. Names, as MATLAB needs, are ASCII.
 */
#ifndef RT_MAT_FILE_H
#define RT_MAT_FILE_H

#include <complex.h>
#include <stdint.h>

#include "rt_error.h"

/* ---- writing ---- */

typedef struct rt_mat_file rt_mat_file;

/**
 * Start writing `path` (MAT level 5, compressed). Fails at once, with the reason, when the
 * directory does not exist or cannot be written, or `path` is a directory or not a regular
 * file. Nothing appears under `path` before rt_mat_close succeeds.
 */
int rt_mat_open(rt_mat_file **f, const char *path, rt_err *e);

/** Real sparse nrows x ncols, CSC: colptr[ncols + 1] (colptr[0] = 0), rowidx/val[colptr[ncols]]. */
int rt_mat_sparse(rt_mat_file *f, const char *name, int nrows, int ncols, const int64_t *colptr, const int64_t *rowidx,
                  const double *val, rt_err *e);

/** Real dense nrows x ncols, column major (NULL allowed when empty). */
int rt_mat_dense(rt_mat_file *f, const char *name, int nrows, int ncols, const double *colmajor, rt_err *e);

/** Complex dense nrows x ncols, column major (NULL allowed when empty). */
int rt_mat_dense_complex(rt_mat_file *f, const char *name, int nrows, int ncols, const double complex *colmajor,
                         rt_err *e);

/** One char row vector. */
int rt_mat_string(rt_mat_file *f, const char *name, const char *s, rt_err *e);

/** n x 1 cell array of char row vectors (how MATLAB users expect a list of names). */
int rt_mat_strings(rt_mat_file *f, const char *name, int n, const char *const *s, rt_err *e);

/** 1 x 1 struct with n double scalar fields, e.g. the operating point. */
int rt_mat_struct_scalars(rt_mat_file *f, const char *name, int n, const char *const *fields, const double *values,
                          rt_err *e);

/**
 * Finish: check the file and move it to its path. Returns ROTYRE_OK only when the whole file
 * is on disk under `path`; otherwise the temporary file is removed and the message says why
 * (the first failure of any call on this handle). Frees f in every case (NULL: no-op).
 */
int rt_mat_close(rt_mat_file *f, rt_err *e);

/** Abandon the file (the caller's own work failed): remove the temporary file, free f. */
void rt_mat_discard(rt_mat_file *f);

/* ---- reading ---- */

typedef struct rt_mat_reader rt_mat_reader;

int rt_mat_reader_open(rt_mat_reader **r, const char *path, rt_err *e);
void rt_mat_reader_close(rt_mat_reader *r);

/** 1 when the file has a variable of that name, else 0. */
int rt_mat_has(rt_mat_reader *r, const char *name);

/** A sparse matrix read back (malloc'd arrays, never NULL after a successful read). */
typedef struct rt_mat_csc {
    int nrows, ncols;
    int64_t *colptr; /* ncols + 1 */
    int64_t *rowidx; /* colptr[ncols] */
    double *val;     /* colptr[ncols] */
} rt_mat_csc;

/** Free the arrays and zero *m (NULL, or a zeroed struct: no-op). */
void rt_mat_csc_free(rt_mat_csc *m);

/** The sparse double matrix `name`. On failure *m is zeroed. */
int rt_mat_read_sparse(rt_mat_reader *r, const char *name, rt_mat_csc *m, rt_err *e);

/** The real double matrix `name` (dense), column major; *colmajor malloc'd (never NULL on success). */
int rt_mat_read_dense(rt_mat_reader *r, const char *name, int *nrows, int *ncols, double **colmajor, rt_err *e);

/** The double matrix `name` as complex (a real one gets zero imaginary parts). */
int rt_mat_read_dense_complex(rt_mat_reader *r, const char *name, int *nrows, int *ncols, double complex **colmajor,
                              rt_err *e);

/** The char row vector `name` (UTF-16 text saved by MATLAB comes back as UTF-8). */
int rt_mat_read_string(rt_mat_reader *r, const char *name, char **s, rt_err *e);

/** The cell vector of char row vectors `name`: *n strings; free with rt_mat_strings_free. */
int rt_mat_read_strings(rt_mat_reader *r, const char *name, int *n, char ***s, rt_err *e);
void rt_mat_strings_free(int n, char **s);

/** All fields of the 1 x 1 struct `name` (each a real double scalar), in file order. */
int rt_mat_read_struct_scalars(rt_mat_reader *r, const char *name, int *n, char ***fields, double **values, rt_err *e);

/** One field of the 1 x 1 struct `name`. */
int rt_mat_read_struct_field(rt_mat_reader *r, const char *name, const char *field, double *value, rt_err *e);

/* ---- the linear model file (layout above) ---- */

/** A CSC matrix supplied by the caller (not owned). */
typedef struct rt_mat_csc_view {
    int nrows, ncols;
    const int64_t *colptr, *rowidx;
    const double *val;
} rt_mat_csc_view;

#define RT_MAT_LINEAR_MODEL_FORMAT "rotyre linear model 1"

typedef struct rt_mat_linear_model {
    int nx, nu, ny;
    rt_mat_csc_view A, B, Bp, C, D, Dp;
    const char *const *state_names;  /* nx */
    const char *const *input_names;  /* nu */
    const char *const *output_names; /* ny */
    const double *x0;                /* nx */
    const double *y0;                /* ny */
    int nop;                         /* operating point: nop fields */
    const char *const *op_fields;
    const double *op_values;
    const char *tyre_file; /* NULL: not written */
} rt_mat_linear_model;

/** Check the sizes against nx, nu, ny and write `model.mat` at path (all or nothing). */
int rt_mat_write_linear_model(const char *path, const rt_mat_linear_model *m, rt_err *e);

#endif
