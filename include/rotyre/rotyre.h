/*
 * rotyre — structural shell tyre model: public C API.
 *
 * Conventions (docs/architecture.md):
 *  - Every model lives in an opaque handle; there is no global mutable state, so any number
 *    of tyres and roads may exist in one process and be used from different threads
 *    (one handle per thread at a time).
 *  - Every fallible call returns a rotyre_status. ROTYRE_OK is 0, warnings are positive,
 *    errors negative. On error the handle keeps a message, read with rotyre_last_error():
 *    for input files it reads "file:line: KEY: what is wrong".
 *  - The library never prints and never exits.
 *  - SI units everywhere (m, N, kg, s, rad, Pa). Files may use other units; they are
 *    converted once, when read.
 *  - Frames: road/global frame ISO (x forward, y left, z up); wheel carrier frame TYDEX C
 *    (origin wheel centre, y along the spin axis to the left, x forward parallel to the road).
 */
#ifndef ROTYRE_ROTYRE_H
#define ROTYRE_ROTYRE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define ROTYRE_VERSION_MAJOR 0
#define ROTYRE_VERSION_MINOR 1
#define ROTYRE_VERSION_PATCH 0

/** Status of every fallible call. */
typedef enum rotyre_status {
    ROTYRE_OK = 0,            /**< success */
    ROTYRE_WARNING = 1,       /**< success, but warnings were recorded (rotyre_warnings) */
    ROTYRE_E_ARG = -1,        /**< invalid argument (NULL handle, NaN input, bad size) */
    ROTYRE_E_INPUT = -2,      /**< malformed or non-physical input file or parameter */
    ROTYRE_E_IO = -3,         /**< file could not be opened, read or written */
    ROTYRE_E_NOMEM = -4,      /**< out of memory */
    ROTYRE_E_SOLVER = -5,     /**< the solver failed (message says when and why) */
    ROTYRE_E_STATE = -6,      /**< call not valid in the handle's current state */
    ROTYRE_E_UNSUPPORTED = -7 /**< feature not available in this build or mode */
} rotyre_status;

/** Version string "major.minor.patch". */
const char *rotyre_version(void);

/** Short name of a status code, e.g. "E_INPUT". */
const char *rotyre_status_name(int status);

/**
 * Last error message of any rotyre handle (tyre, road, ...), "" if none.
 * The pointer stays valid until the next call on that handle.
 */
const char *rotyre_last_error(const void *handle);

/**
 * Warnings recorded by the last load on the handle (e.g. unknown keys), one per line,
 * "" if none. Loading never hides a warning: unknown keys are reported here.
 */
const char *rotyre_warnings(const void *handle);

/* ------------------------------------------------------------------------------------ */
/* Tyre property files                                                                   */
/* ------------------------------------------------------------------------------------ */

/** Opaque tyre: parameters (and, once built, the shell model and its state). */
typedef struct rotyre_tyre rotyre_tyre;

/** New empty tyre handle; NULL only when out of memory. */
rotyre_tyre *rotyre_tyre_new(void);

/** Free a tyre handle (NULL is allowed). */
void rotyre_tyre_free(rotyre_tyre *tyre);

/**
 * Read and validate a TeimOrbit .tir property file. On error the handle is unchanged
 * apart from its message; on success its parameters are replaced. Returns ROTYRE_WARNING
 * when the file loaded but produced warnings.
 */
int rotyre_tyre_load(rotyre_tyre *tyre, const char *tir_path);

/**
 * Write the parsed and derived parameters as one JSON object (NUL-terminated) into buf.
 * Returns the number of bytes the full text needs (excluding NUL), like snprintf, or a
 * negative status. Derived values: masses, shell stiffnesses per zone, mesh size.
 */
long rotyre_tyre_describe_json(const rotyre_tyre *tyre, char *buf, size_t size);

/** The same as an aligned text table for people. */
long rotyre_tyre_describe_text(const rotyre_tyre *tyre, char *buf, size_t size);

/* ------------------------------------------------------------------------------------ */
/* Roads                                                                                 */
/* ------------------------------------------------------------------------------------ */

/** Opaque road surface (.rdf, .crg, .rgd) and the ground body that carries it. */
typedef struct rotyre_road rotyre_road;

/** New road handle: a flat road z = 0 on a fixed ground; NULL only when out of memory. */
rotyre_road *rotyre_road_new(void);

void rotyre_road_free(rotyre_road *road);

/** Load a road file; the type is detected from the content. On error the road is unchanged. */
int rotyre_road_load(rotyre_road *road, const char *path);

/**
 * Evaluate at (x, y) in the road frame: height z [m], gradient dz/dx, dz/dy, friction
 * scale mu. Any output pointer may be NULL.
 */
int rotyre_road_eval(rotyre_road *road, double x, double y, double *z, double grad[2], double *mu);

/**
 * A road height function of the caller (an MBS host's road routine, a program's own road):
 * at (x, y) in the road frame and time t it sets the height *z [m] and returns 1 with the
 * gradient grad = (dz/dx, dz/dy) set, or 0 without it (rotyre then differences the height,
 * central, with the step given below: 4 more calls); *mu is the friction scale (preset to 1,
 * grad to 0). A negative return means the road is undefined there: the tyre evaluation that
 * asked fails; keep the reason in user. Called only from inside rotyre calls on the thread
 * that makes them.
 */
typedef int (*rotyre_road_height_fn)(void *user, double t, double x, double y, double *z, double grad[2], double *mu);

/** Make the road sample fn (type "FUNCTION"; gradient_step [m] > 0 for height-only answers). */
int rotyre_road_set_height_function(rotyre_road *road, rotyre_road_height_fn fn, void *user, double gradient_step);

/** Describe the road (type, extents, parameters) as JSON into buf, like snprintf. */
long rotyre_road_describe_json(const rotyre_road *road, char *buf, size_t size);

/** Ground body at rest in the world (the default). */
int rotyre_road_ground_fixed(rotyre_road *road);

/** Ground body moving vertically z(t) = amp sin(2 pi freq t + phase) [m, Hz, rad]. */
int rotyre_road_ground_sine(rotyre_road *road, double amp, double freq_hz, double phase);

/**
 * Ground body moving vertically by a uniformly sampled signal z[k] at t0 + k dt (copied;
 * C1 interpolation in between, held outside). Poster rigs use this.
 */
int rotyre_road_ground_signal(rotyre_road *road, double t0, double dt, const double *z, int n);

/* ------------------------------------------------------------------------------------ */
/* Stand-alone test rig (the nonlinear shell tyre)                                      */
/* ------------------------------------------------------------------------------------ */

/** One output sample of a transient run. Forces/moments on the wheel at the wheel centre, carrier axes. */
typedef struct rotyre_sample {
    double t;               /**< time [s] */
    double F[3];            /**< Fx, Fy, Fz [N] */
    double M[3];            /**< Mx, My, Mz [N m] */
    double spin;            /**< rim spin relative to the carrier [rad/s] */
    double rim_angle;       /**< rim rotation relative to the carrier [rad] */
    double centre[3];       /**< wheel centre, world [m] */
    double ground_z;        /**< vertical displacement of the ground body [m] */
    int contact_elements;   /**< tread elements in contact */
    int n_contact_points;   /**< with rotyre_roll_opts.contact_points: the tread elements in contact ... */
    const double *contact_points; /**< ... as x, y, z (road surface under the tread tip, world [m]) and the
                                       normal force [N], 4 per element; valid during the callback only */
} rotyre_sample;

/** Called for every output sample; return non-zero to stop the run early. */
typedef int (*rotyre_sample_fn)(void *user, const rotyre_sample *s);

/** Solver figures of a run. */
typedef struct rotyre_run_stats {
    long steps, residual_evals, jacobian_evals, newton_iters, newton_fails, error_test_fails;
    double simulated_s, wall_s, last_step_s;
    double preload_wall_s;  /**< part of wall_s spent on inflation and static preload */
    int states;
    long krylov_iters;      /**< GMRES iterations of the Newton solves */
    long krylov_fails;      /**< GMRES solves that did not converge (IDA counts each as a Newton failure) */
    /** What sets the step (docs/theory.md §9.5): each state block's share of the squared
     *  weighted norm of IDA's local error estimate, mean over the output times; the blocks are
     *  node positions, node velocities, inner friction, bristles, rim, the rubber's Maxwell
     *  branches, the cavity's gas. */
    double local_error_share[7];
    /** Where the transient's wall time went [s] (docs/theory.md §9.5): the integrator's
     *  residual evaluations (Newton residuals and GMRES products), the set-ups of the Newton
     *  matrix or preconditioner (coloured sweep, assembly, factorisation), and the reduced
     *  linear solves (each with its directional difference). The rest of the transient's wall
     *  time is the integrator's own work (GMRES orthogonalisation, error tests) and output. */
    double wall_residual_s, wall_setup_s, wall_solve_s;
    long residual_calls;    /**< the integrator's own residual evaluations (part of residual_evals) */
    long linear_solves;     /**< reduced linear solves (0 on the full-Jacobian path) */
} rotyre_run_stats;

/** Static loading on a flat road (or the given road at x = 0). */
typedef struct rotyre_static_opts {
    double load;          /**< target vertical load [N] (used when axle_height <= 0) */
    double axle_height;   /**< fixed wheel-centre height [m]; <= 0: find it for `load` */
    double camber;        /**< [rad] */
    int curve_points;     /**< points of the load-deflection curve (>= 2) */
    int gas_law;          /**< 1: the gas mass fixed at inflation, p V^n = p0 V0^n (n: GAS_POLYTROPIC_INDEX)
                               through the loading; 0: the inflation pressure held constant, unless the
                               tyre file's GAS_LAW = 1 */
} rotyre_static_opts;

typedef struct rotyre_static_result {
    double load;                 /**< Fz at equilibrium [N] */
    double deflection;           /**< inflated unloaded radius minus axle height [m] */
    double axle_height;          /**< [m] */
    double inflated_radius;      /**< tread radius after inflation, unloaded [m] */
    double vertical_stiffness;   /**< dFz/d(deflection) at the load, central difference [N/m], with the
                                      run's pressure law (gas_law) */
    double vertical_stiffness_constant_pressure; /**< the same with the pressure held at its equilibrium value */
    double vertical_stiffness_gas; /**< the same with the gas law, p V^n held at its equilibrium value */
    double pressure;             /**< inflation pressure at equilibrium [Pa] */
    double cavity_volume;        /**< enclosed volume at equilibrium [m^3] */
    double gas_law_error;        /**< gas law: largest |p V^n / (p0 V0^n) - 1| over the run's equilibria */
    double gas_polytropic_index; /**< n of the gas law (the tyre's GAS_POLYTROPIC_INDEX) */
    double footprint_length, footprint_width; /**< extents of the tread in contact [m] */
    int curve_n;                 /**< load-deflection curve: deflection [m], load [N] */
    const double *curve_deflection, *curve_load;
    int foot_n;                  /**< contact elements: x, y [m] and pressure [Pa] */
    const double *foot_x, *foot_y, *foot_pressure;
    int newton_iterations;
    int gas_law;                 /**< the run's pressure law: 1 gas law (opts.gas_law or the file's GAS_LAW) */
} rotyre_static_result;

/** Inflate, then load. Arrays in the result stay valid until the next run on the tyre. */
int rotyre_static_run(rotyre_tyre *tyre, rotyre_road *road, const rotyre_static_opts *opts,
                      rotyre_static_result *result);

/* ------------------------------------------------------------------------------------ */
/* Modes of the spinning tyre (the Eulerian linear model; docs/theory.md §15)           */
/* ------------------------------------------------------------------------------------ */

/** Steady free rolling on a flat road (rotyre_steady_run). */
typedef struct rotyre_steady_opts {
    double load;          /**< vertical load [N] */
    double speed;         /**< road speed [m/s] (0: the static preload) */
    int transient_path;   /**< 0: continuation in speed from the static preload; 1: a free transient
                               roll for `settle` seconds, mapped into the Eulerian slots, then Newton */
    double settle;        /**< transient path: roll time [s] (0: 0.3) */
} rotyre_steady_opts;

typedef struct rotyre_steady_result {
    double speed;               /**< [m/s] */
    double omega0;              /**< free-rolling spin [rad/s] */
    double effective_radius;    /**< speed / omega0 [m] */
    double rolling_resistance;  /**< coefficient -Fx / Fz (My = 0) */
    double axle_height;         /**< loaded radius [m] */
    double Fx, Fz, My;          /**< spindle, carrier axes [N, N m] */
    double residual;            /**< relative residual of the Eulerian steady state */
    double footprint_length, footprint_width; /**< extent of the tread in contact [m] */
    int newton, continuation_steps;
    double wall_s;
} rotyre_steady_result;

/**
 * Static preload on a flat road, then continuation in speed to the steady free rolling state
 * of the Eulerian description (Newton; spin closed by My = 0, axle height by Fz = load).
 */
int rotyre_steady_run(rotyre_tyre *tyre, const rotyre_steady_opts *opts, rotyre_steady_result *res);

/**
 * Options of rotyre_modes_run: the free-hanging inflated tyre on its rim, spinning (load 0),
 * or the tyre rolling freely on a flat road at a load and speed.
 */
typedef struct rotyre_modes_opts {
    double spin;          /**< unloaded: rim spin [rad/s] (0: standing) */
    double fmin_hz, fmax_hz; /**< band; 0, 0: 1-350 Hz */
    int max_modes;        /**< 0: 400 */
    double load;          /**< > 0: on the road at this vertical load [N] ... */
    double speed;         /**< ... and this road speed [m/s] (free rolling, free rim) */
    int shapes;           /**< 1: mode shapes too (rotyre_mode.shape), and ... */
    const char *shapes_mat; /**< ... non-NULL: all of them written to this MAT file (complex, per node) */
    int jobs;             /**< rotyre_campbell_run: worker threads over the speeds (0, 1: one); the table
                               is the same for any number */
} rotyre_modes_opts;

typedef struct rotyre_mode {
    double freq_hz;       /**< damped frequency, ground frame */
    double damping_ratio; /**< -Re(lambda) / |lambda| */
    int harmonic;         /**< circumferential order n */
    int direction;        /**< +1 forward (with the rotation), -1 backward, 0 standing */
    char name[64];        /**< "R3 forward", "L2 backward", "rotation", "lateral", ... */
    /** With opts.shapes: 4 shape_nc values for the crown centre line (x, z of the steady state in
     *  carrier axes about the wheel centre [m], then the mode's dx, dz), then 4 shape_nl for the
     *  cross-section through the slot of largest amplitude (y, r, dy, dr); the displacement is
     *  the real part at the phase of largest extent, scaled to a largest |u| of 1. NULL without. */
    const double *shape;
    int shape_nc, shape_nl;
} rotyre_mode;

typedef struct rotyre_modes_result {
    rotyre_steady_result steady; /**< the operating point (loaded runs) */
    int n;                       /**< modes in the band, ascending */
    const rotyre_mode *modes;    /**< valid until the next run on the tyre */
    double steady_residual;      /**< relative residual of the Eulerian steady state */
    double crown_radius_growth;  /**< centrifugal growth of the crown radius [m] */
    int states;                  /**< states of the linear model */
    double wall_steady_s, wall_modes_s;
} rotyre_modes_result;

/**
 * Inflate, solve the Eulerian steady state at the spin (no road contact; or, with a load,
 * the steady free rolling of rotyre_steady_run) and compute the modes of its linear model in
 * the band. Listed are the tyre's modes: eigenvectors mostly in
 * transported internal states and waves of more than nc/4 around (not resolved by the grid)
 * are left out. Returns a status; the message says where and why.
 */
int rotyre_modes_run(rotyre_tyre *tyre, const rotyre_modes_opts *opts, rotyre_modes_result *res);

/**
 * Campbell: the modes of the tyre rolling freely on a flat road at opts->load for each of the
 * n speeds, each speed's steady state from the static preload (on the shipped tyre as fast as
 * continuing from the neighbouring speed, and independent of it), on opts->jobs worker threads
 * (each with its own preload; the same table for any number). res has n entries; their mode
 * lists stay valid until the next run on the tyre. Returns the status of the first speed that
 * failed (the entries before it are filled).
 */
int rotyre_campbell_run(rotyre_tyre *tyre, const rotyre_modes_opts *opts, const double *speeds, int n,
                        rotyre_modes_result *res);

/* ---- the linear model (docs/theory.md §17) ------------------------------------------------ */

/** The linear state-space model of the rolling tyre, dx/dt = A x + B u + B' du/dt,
 *  y = C x + D u + D' du/dt (deviations from the steady state); its own handle. */
typedef struct rotyre_linear rotyre_linear;

typedef struct rotyre_linearise_opts {
    double load;          /**< vertical load [N] (> 0), on a flat road */
    double speed;         /**< road speed [m/s] (>= 0), free rolling */
    int rim_driven;       /**< 0: rim angle and spin are states (My = 0); 1: the rim rotation is an input (STI) */
    int patch_nx, patch_ny;          /**< road-patch height inputs (0, 0: none; patch_nx < 0: the property
                                          file's [LINEARISATION] PATCH_NX, PATCH_NY, PATCH_LENGTH, PATCH_WIDTH) */
    double patch_length, patch_width;/**< their spans [m]; 0: 1.25 x the footprint */
    int step_check;       /**< 1: linearise again with every step halved and report the change */
    int inner_friction;   /**< 0: the inner-friction fields stay frozen at their steady values; 1: their
                               perturbations are states too (linearised at the steady strain rates) */
    int grid_phases;      /**< rolling (speed > 0): the mean of this many linearisations with the grid
                               turned k / grid_phases of a slot against the road (theory §18.3), one
                               parallel system; 0: the property file's [LINEARISATION] GRID_PHASES
                               (default 1), at most ROTYRE_MAX_GRID_PHASES. Standing: always 1 (the
                               transient sits at one phase) */
} rotyre_linearise_opts;

#define ROTYRE_MAX_GRID_PHASES 64

typedef struct rotyre_linear_info {
    int nx, nu, ny;
    long long nnz_A;
    double speed, load, omega0, axle_height, rolling_radius, steady_residual;
    double footprint_length, footprint_width;  /**< [m] */
    int patch_nx, patch_ny, rim_driven;
    int grid_phases;                           /**< linearisations in the model (§18.3; 1: one) */
    double patch_dx, patch_dy;                 /**< [m] */
    double patch_x, patch_y;                   /**< patch centre relative to the wheel centre, carrier axes [m] */
    int step_checked;
    double step_change[6];  /**< ||X(h) - X(h/2)|| / ||X(h)|| for A, B, B', C, D, D' */
    double wall_steady_s, wall_linearise_s;
} rotyre_linear_info;

rotyre_linear *rotyre_linear_new(void);
void rotyre_linear_free(rotyre_linear *m);
/** Steady free rolling of the tyre at opts (rotyre_steady_run), then the linearisation. */
int rotyre_linearise(rotyre_linear *m, rotyre_tyre *tyre, const rotyre_linearise_opts *opts);
/** Write the model as a MATLAB file (layout in docs/user-guide.md, `model.mat`); all or nothing. */
int rotyre_linear_save(rotyre_linear *m, const char *path);
/** Read a model written by rotyre_linear_save. */
int rotyre_linear_load(rotyre_linear *m, const char *path);
int rotyre_linear_get_info(const rotyre_linear *m, rotyre_linear_info *info);
/** Names of input k / output k (NULL when out of range), and the index of a name (-1: none). */
const char *rotyre_linear_input_name(const rotyre_linear *m, int k);
const char *rotyre_linear_output_name(const rotyre_linear *m, int k);
int rotyre_linear_input_index(const rotyre_linear *m, const char *name);
int rotyre_linear_output_index(const rotyre_linear *m, const char *name);

enum { ROTYRE_TF_EXACT = 0, ROTYRE_TF_MODAL = 1 };

typedef struct rotyre_tf_opts {
    int method;            /**< ROTYRE_TF_EXACT (a sparse complex solve per frequency) or ROTYRE_TF_MODAL */
    double modal_fmax_hz;  /**< modal: modes up to this frequency (0: max(350, 1.4 x the top frequency)) */
    int max_modes;         /**< modal: capacity (0: 800) */
    int jobs;              /**< exact: threads over the frequencies (0: 1); the result does not depend on it */
} rotyre_tf_opts;

typedef struct rotyre_tf_stats {
    int modes;
    double wall_modes_s, wall_build_s, wall_eval_s, wall_s;
} rotyre_tf_stats;

/**
 * G(i 2 pi f) at nf frequencies: G_re/G_im hold nf blocks of ny x nu, column-major,
 * [k ny nu + j ny + i] = G_ij at f_hz[k] (output i, input j). opts NULL: exact. stats optional.
 */
int rotyre_linear_tf(rotyre_linear *m, const rotyre_tf_opts *opts, int nf, const double *f_hz, double *G_re,
                     double *G_im, rotyre_tf_stats *stats);

typedef struct rotyre_linsim_opts {
    int method;            /**< ROTYRE_TF_EXACT: full implicit (generalized-alpha, one LU); ROTYRE_TF_MODAL */
    double dt;             /**< sample interval of the inputs and outputs [s] */
    double modal_fmax_hz;  /**< modal: modes up to this frequency (0: 350 Hz), static residual for the rest */
    int max_modes;         /**< modal: capacity (0: 800) */
} rotyre_linsim_opts;

/**
 * The linear response from the steady state (x = 0) to nin input histories: u holds nsteps
 * samples of the inputs with indices inputs[0..nin-1], sample-major (u[k nin + q]); every other
 * input stays 0. y gets nsteps samples of the ny outputs (y[k ny + i]), deviations from y0.
 */
int rotyre_linear_sim(rotyre_linear *m, const rotyre_linsim_opts *opts, long nsteps, int nin, const int *inputs,
                      const double *u, double *y, rotyre_tf_stats *stats);

/* ---- the road patch of a rolling linear model (docs/theory.md §18.4) ---- */

/** Index of the patch input at point (i, j): i along the heading (nx-1 is the leading edge),
 *  j across; -1 when the model has no such point. */
int rotyre_linear_patch_input(const rotyre_linear *m, int i, int j);

/**
 * Patch-input histories from a road at the model's speed, the phase delays exact: u holds
 * nsteps samples of the patch_nx x patch_ny inputs, u[k np + i + nx j] = height of the road under
 * point (i, j) at t_k = k dt, with the patch centre at road point (s0, y0) at t = 0 and the road
 * moving under it at -speed. Feed them to rotyre_linear_sim with the inputs
 * rotyre_linear_patch_input(m, i, j) in the same order (the heights' deviation from a level road:
 * pass a road that is level where the steady state was, e.g. flat plus the perturbation).
 */
int rotyre_linear_patch_road(rotyre_linear *m, const rotyre_road *road, double s0, double y0, double dt, long nsteps,
                             double *u);

/**
 * Lane transfers at nf frequencies: H[(k ny + q) patch_ny + j] = sum_i G_q,(i,j)(i w_k)
 * exp(-i w_k tau_i), tau_i = (nx-1-i) dx / speed: output q per unit of lane j's road signal at
 * the leading edge (ny the model's outputs). opts as rotyre_linear_tf.
 */
int rotyre_linear_lane_tf(rotyre_linear *m, const rotyre_tf_opts *opts, int nf, const double *f_hz, double *H_re,
                          double *H_im, rotyre_tf_stats *stats);

/**
 * The outputs' spectrum of a road record straight in the frequency domain: the lanes' leading-
 * edge signals over nsteps samples at dt (patch centre at (s0, y0) at t = 0), each padded with
 * `pad` zeros (so that the response of the padded record has died out: then the result equals
 * the DFT of the linear time-domain response to the padded record), their DFT Z_j, and
 * Y_q(f_k) = sum_j H_qj Z_j at f_k = k / ((nsteps + pad) dt), k = 0 .. nfreq-1 (nfreq <=
 * (nsteps + pad) / 2 + 1; k = 0 is skipped when the model has a pole there: Y = 0).
 * Y[k ny + q], DFT convention sum_n x_n exp(-i 2 pi k n / N) (no scaling).
 */
int rotyre_linear_road_spectrum(rotyre_linear *m, const rotyre_tf_opts *opts, const rotyre_road *road, double s0,
                                double y0, double dt, long nsteps, long pad, int nfreq, double *Y_re, double *Y_im);

/**
 * One-sided PSD of the outputs on an ISO 8608 road (a road of that type, e.g. an .rdf with
 * ROAD_TYPE = 'ISO8608'; its G_d, waviness, band and lateral coherence), at nf frequencies:
 * S[k ny + q] = sum_jl H_qj S_jl conj(H_ql) [output unit^2 / Hz], no time simulation.
 */
int rotyre_linear_road_psd(rotyre_linear *m, const rotyre_tf_opts *opts, const rotyre_road *road, int nf,
                           const double *f_hz, double *S);

/* ---- enveloping (docs/theory.md §18.6) ---- */

typedef struct rotyre_envelope_opts {
    double load;            /**< preload of the golden tyre [N] (0: its FNOMIN); the axle then held at that height */
    double speed;           /**< rolling speed [m/s] (0: 5, nearly quasi-static) */
    double x_start, x_end;  /**< the wheel centre's travel along x [m]; the grid spans it */
    double y0, width;       /**< the grid's centre line and width across [m] (width 0: 0.2 m) */
    double dx, dy;          /**< grid steps [m] (0: 2 mm along, 10 mm across) */
    double fn_min;          /**< a tread element touches from this normal force [N] (0: 0.5 N) */
    double settle;          /**< rolling before x_start [s] (0: 0.1 s) */
} rotyre_envelope_opts;

typedef struct rotyre_envelope_result {
    int nx, ny;
    double x0, y0, dx, dy;  /**< the grid written */
    long touched_cells, samples;
    rotyre_run_stats run;   /**< the golden tyre's transient */
} rotyre_envelope_result;

/**
 * Golden-tyre enveloping: roll `golden` (any property file) over `road` from x_start to x_end,
 * collect the road height under every tread element in contact, bridge the cells no element
 * touched (linearly along x per row over gaps up to the golden tyre's footprint, the rest from
 * the rows beside) and write the enveloped height grid as a .rgd file (a road
 * the linear model can read). Errors in rotyre_last_error(golden).
 */
int rotyre_envelope_run(rotyre_tyre *golden, rotyre_road *road, const rotyre_envelope_opts *opts,
                        const char *rgd_path, rotyre_envelope_result *res);

/**
 * The geometric alternative, no tyre run: each lane of the road (rows y0 - width/2 .. y0 +
 * width/2 at dy, sampled at dx over [x_start, x_end]) closed with the golden tyre's rigid
 * outline at the load: a flat of its static footprint length with circular ends of its loaded
 * radius (one static solve of `golden`), written as a .rgd. radius and flat (may be NULL) get
 * the outline used. Errors in rotyre_last_error(golden).
 */
int rotyre_envelope_geometric(rotyre_tyre *golden, rotyre_road *road, const rotyre_envelope_opts *opts,
                              const char *rgd_path, rotyre_envelope_result *res, double *radius, double *flat);

/** Transient roll (and poster, cleat): static preload first, then the axle held at that height. */
typedef struct rotyre_roll_opts {
    double speed;         /**< forward speed of the wheel centre [m/s] */
    double load;          /**< preload that sets the axle height [N] (if axle_height <= 0) */
    double axle_height;   /**< fixed wheel-centre height [m]; <= 0: from the static preload */
    double camber, toe;   /**< [rad] */
    double x0;            /**< wheel-centre x at t = 0 [m] */
    double duration;      /**< simulated time [s] */
    double rate;          /**< output samples per second [Hz] */
    int free_rim;         /**< 1: rim rotation is a state with the rim inertia (free rolling) */
    double spin;          /**< driven rim: spin [rad/s]; 0 with speed > 0: V / effective radius */
    double settle;        /**< time before t = 0 to reach steady rolling, not output [s] */
    double rim_impulse;   /**< free rim: angular impulse about the spin axis at t = 0 [N m s] (impulse tests) */
    int contact_points;   /**< 1: every sample lists the tread elements in contact (enveloping) */
} rotyre_roll_opts;

/**
 * Run a transient. Every sample goes to fn (may be NULL). On a solver failure the samples
 * already delivered stand, and the message says the simulated time and the reason.
 */
int rotyre_roll_run(rotyre_tyre *tyre, rotyre_road *road, const rotyre_roll_opts *opts,
                    rotyre_sample_fn fn, void *user, rotyre_run_stats *stats);

/* ------------------------------------------------------------------------------------ */
/* Stepping simulation: a host (MBS solver, STI plugin) drives the rim call by call       */
/* ------------------------------------------------------------------------------------ */

/** Kinematic state of the wheel carrier and the rim given by the host, world frame, SI. */
typedef struct rotyre_wheel_state {
    double c[3];        /**< wheel centre [m] */
    double R[9];        /**< carrier axes in world, column-major: columns x (forward), y (spin axis), z */
    double v[3];        /**< wheel-centre velocity [m/s] */
    double w[3];        /**< carrier angular velocity [rad/s] (without the rim spin) */
    double rim_angle;   /**< driven rim: rotation relative to the carrier about its y axis [rad] */
    double spin;        /**< driven rim: its rate [rad/s]; free rim: the spin at the start only */
} rotyre_wheel_state;

/** What the tyre gives back for one call. */
typedef struct rotyre_wheel_output {
    double t;                 /**< time [s] */
    double F[3], M[3];        /**< on the wheel at the wheel centre, carrier axes [N], [N m] */
    double Fw[3], Mw[3];      /**< the same in world axes */
    double spin, rim_angle;   /**< rim spin and angle relative to the carrier */
    double contact_point[3];  /**< normal-force centroid of the contact, world [m]; NaN without contact */
    double road_normal[3];    /**< normal-force-weighted road normal, world (unit); NaN without contact */
    double normal_force;      /**< sum of the tread normal forces [N] */
    double loaded_radius;     /**< wheel centre to contact point [m]; NaN without contact */
    int contact_elements;     /**< tread elements in contact */
} rotyre_wheel_output;

/** A running simulation of one tyre; several may exist at once (one per wheel). */
typedef struct rotyre_sim rotyre_sim;

rotyre_sim *rotyre_sim_new(void);
void rotyre_sim_free(rotyre_sim *sim);

/**
 * Start at time t0 with the rim at k0 on road (tyre and road must outlive the sim; road may
 * be NULL for a flat road): inflation, static equilibrium at k0 (the tyre is lowered onto
 * the road from above), then steady-rolling velocities for k0's motion. free_rim: the rim
 * rotation is a state with the rim inertia (k.rim_angle and k.spin are then ignored after
 * the start). The start is the first accepted state.
 */
int rotyre_sim_start(rotyre_sim *sim, rotyre_tyre *tyre, rotyre_road *road, double t0, const rotyre_wheel_state *k0,
                     int free_rim, rotyre_wheel_output *out);

/**
 * Integrate from the last accepted state to t >= its time, the rim moving from the accepted
 * kinematics to k (cubic Hermite in position, rotation by the interpolated relative
 * rotation). The result is pending until rotyre_sim_accept(); a further call discards it
 * and starts again from the accepted state (host step rejected). A repeated call with the
 * same t and k returns the pending result without work.
 */
int rotyre_sim_advance(rotyre_sim *sim, double t, const rotyre_wheel_state *k, rotyre_wheel_output *out);

/** Forces of the current (pending, else accepted) state with the rim at k; changes nothing. */
int rotyre_sim_evaluate(rotyre_sim *sim, const rotyre_wheel_state *k, rotyre_wheel_output *out);

/** Make the pending result the accepted state (no-op without one). */
int rotyre_sim_accept(rotyre_sim *sim);

/** Time of the last accepted state [s]. */
double rotyre_sim_time(const rotyre_sim *sim);

/**
 * Reproducible stepping (default on): every rotyre_sim_advance restarts the integrator and
 * its preconditioner from the accepted state, so its result depends only on that state and
 * the inputs (bit-identical on flat and gridded roads): host corrector iterations and
 * rejected steps see a deterministic tyre. Off: the integrator keeps its history across
 * accepted steps (fewer start-up steps and preconditioner set-ups), and results depend on
 * the call history at the level of the solver tolerance.
 */
int rotyre_sim_set_reproducible(rotyre_sim *sim, int on);

/** Kinematic state of the ground body (the road's frame) in world, SI. */
typedef struct rotyre_ground_state {
    double pos[3];    /**< road-frame origin [m] */
    double R[9];      /**< road axes in world, column-major */
    double vel[3];    /**< velocity of the origin [m/s] */
    double omega[3];  /**< angular velocity [rad/s] */
} rotyre_ground_state;

/**
 * Ground-body state at the time of the next rotyre_sim_advance (moving roads, poster rigs);
 * between the accepted time and that time the ground moves by cubic Hermite interpolation
 * of position and velocity. Before rotyre_sim_start it sets the initial ground state. Until
 * it is called the road's own ground body is used (fixed unless set through the road).
 */
int rotyre_sim_set_ground(rotyre_sim *sim, const rotyre_ground_state *g);

/** Solver figures since the start. */
int rotyre_sim_stats(const rotyre_sim *sim, rotyre_run_stats *stats);

/* ---- the linear model stepped by a host (STI linear mode; docs/theory.md §18.8) ---- */

/**
 * A linear model driven call by call like rotyre_sim (start, advance, evaluate, accept), e.g.
 * by the STI plugin in linear mode. Its reference is the model's operating point carried
 * along the host's start: the carrier at the start's x, y and heading, the model's axle height
 * and speed, upright, the rim at Omega0 t. The inputs are the host's deviations from it (rim
 * position and rotation in the reference axes; a driven model's rim angle beyond Omega0 t),
 * the ground body's from its start, and the road heights under the patch points on the
 * reference path (phase delays exact). Integrated on a fixed internal grid (generalized-alpha,
 * one LU) whatever the host's steps; the outputs are absolute (the steady loads plus the
 * response). Several may run at once; the model must outlive the stepper.
 */
typedef struct rotyre_linear_stepper rotyre_linear_stepper;

rotyre_linear_stepper *rotyre_linear_stepper_new(void);
void rotyre_linear_stepper_free(rotyre_linear_stepper *s);

/**
 * Start at t0 with the rim at k0 on road (NULL: flat; a rough road needs a model with a road
 * patch), the linear tyre in equilibrium at the inputs of k0. opts (NULL: the defaults):
 * method ROTYRE_TF_EXACT (default): generalized-alpha on a grid of opts->dt (0: 1e-4 s), one
 * sparse LU, equilibrium A x = -B u; ROTYRE_TF_MODAL: the modes to opts->modal_fmax_hz (0: 350
 * Hz) with a first-order residual, each host step integrated exactly (no grid), every mode at
 * rest. ROTYRE_WARNING when the host's speed or axle height is far from the model's
 * (rotyre_warnings). Errors in rotyre_last_error(s).
 */
int rotyre_linear_stepper_start(rotyre_linear_stepper *s, rotyre_linear *m, const rotyre_road *road, double t0,
                                const rotyre_wheel_state *k0, const rotyre_linsim_opts *opts,
                                rotyre_wheel_output *out);
/** From the accepted state to t with the rim reaching k at t; pending until accepted (rotyre_sim_advance). */
int rotyre_linear_stepper_advance(rotyre_linear_stepper *s, double t, const rotyre_wheel_state *k,
                                  rotyre_wheel_output *out);
/** Outputs of the current (pending, else accepted) state with the rim at k; changes nothing. */
int rotyre_linear_stepper_evaluate(rotyre_linear_stepper *s, const rotyre_wheel_state *k, rotyre_wheel_output *out);
/** The pending result becomes the accepted state (no-op without one). */
int rotyre_linear_stepper_accept(rotyre_linear_stepper *s);
/** Time of the accepted state [s] (NaN before the start). */
double rotyre_linear_stepper_time(const rotyre_linear_stepper *s);
/** Ground-body state at the time of the next advance (poster rigs; as rotyre_sim_set_ground). */
int rotyre_linear_stepper_set_ground(rotyre_linear_stepper *s, const rotyre_ground_state *g);

/* ---- the fast tyre (docs/theory.md §19): the shell reduced about an operating point --- */

/**
 * The fast tyre: the carcass of the shell linear about a loaded operating point (standing, or
 * the steady free rolling at one speed) and reduced to a few hundred vectors, the tread and
 * contact of the shell kept nonlinear on the elements near the road, stepped at a fixed step
 * with one factorisation. Built from the tyre once (about half a minute on the shipped mesh),
 * or read from a cache file keyed on the property file's contents and the build's options.
 * Where it must not be used: docs/theory.md §19.6.
 */
typedef struct rotyre_fast rotyre_fast;

typedef struct rotyre_fast_opts {
    double load;          /**< operating point's load [N]; 0: [FAST] LOAD, else FNOMIN */
    double speed;         /**< its speed [m/s]: 0 standing (poster rigs), > 0 steady free rolling; < 0: [FAST] SPEED
                               (whose own < 0 is an error here: the STI plugin fills it from the host) */
    int transport_shapes; /**< 1: the transport's closure in the basis (rolling manoeuvres, §19.3), 0: not; -1: [FAST]
                               TRANSPORT_SHAPES, whose -1 (default) means when rolling */
    const char *cache_dir;/**< directory of the cache file (read if it matches, written after a build); NULL: none */
} rotyre_fast_opts;

/** The defaults: load 0, speed -1, transport_shapes -1, no cache. */
void rotyre_fast_opts_default(rotyre_fast_opts *o);

typedef struct rotyre_fast_info {
    int basis_vectors;    /**< carcass vectors */
    int active_elements;  /**< tread elements with the nonlinear contact */
    int states;           /**< reduced states (positions, velocities, the free rim's spin) */
    double load, speed;   /**< operating point [N], [m/s] */
    double axle_height;   /**< its wheel-centre height [m] */
    double omega0;        /**< its rim spin [rad/s] (0 standing) */
    double build_s;       /**< wall seconds of the basis and operating point (of the build the cache holds) */
    double load_s;        /**< wall seconds this handle took to get them (the build, or the cache read) */
    int from_cache;       /**< 1: read from the cache file */
} rotyre_fast_info;

rotyre_fast *rotyre_fast_new(void);
void rotyre_fast_free(rotyre_fast *f);
/** Build (or read from the cache) the fast tyre of tyre; tyre must outlive f. Warnings: a cache not written. */
int rotyre_fast_build(rotyre_fast *f, rotyre_tyre *tyre, const rotyre_fast_opts *opts);
int rotyre_fast_get_info(const rotyre_fast *f, rotyre_fast_info *info);
/** The cache file of the last build ("" without a cache directory). */
const char *rotyre_fast_cache_file(const rotyre_fast *f);

/**
 * The fast tyre driven call by call like rotyre_sim (start, advance, evaluate, accept). The
 * host's carrier moves the tyre's contact exactly; the carcass is linear in the carrier's frame
 * (pitch taken out when rolling) and its accelerations load it. Integrated on a fixed grid of
 * [FAST] TIME_STEP whatever the host's steps (the outputs between grid points interpolated, as
 * the linear stepper's). Evaluate (differencing calls) recomputes the current step with the rim
 * at k and changes nothing; several steppers may run at once on one rotyre_fast (read only).
 */
typedef struct rotyre_fast_stepper rotyre_fast_stepper;

rotyre_fast_stepper *rotyre_fast_stepper_new(void);
void rotyre_fast_stepper_free(rotyre_fast_stepper *s);
/**
 * Start at t0 with the rim at k0 on road (NULL: flat). A standing model starts in static
 * equilibrium at k0's pose; a rolling one at its steady state carried to k0 (ROTYRE_WARNING when
 * the host's speed or height is far from the model's). free_rim: the rim's spin is a state with
 * the rim's inertia (a standing one holds its rim, with a warning: no fore-aft rim mode), else the
 * host's spin drives it.
 */
int rotyre_fast_stepper_start(rotyre_fast_stepper *s, const rotyre_fast *f, const rotyre_road *road, double t0,
                              const rotyre_wheel_state *k0, int free_rim, rotyre_wheel_output *out);
int rotyre_fast_stepper_advance(rotyre_fast_stepper *s, double t, const rotyre_wheel_state *k, rotyre_wheel_output *out);
int rotyre_fast_stepper_evaluate(rotyre_fast_stepper *s, const rotyre_wheel_state *k, rotyre_wheel_output *out);
int rotyre_fast_stepper_accept(rotyre_fast_stepper *s);
double rotyre_fast_stepper_time(const rotyre_fast_stepper *s);
int rotyre_fast_stepper_set_ground(rotyre_fast_stepper *s, const rotyre_ground_state *g);
/** Steps, Newton iterations (newton_iters), refreshes of the iteration matrix (jacobian_evals), wall time. */
int rotyre_fast_stepper_stats(const rotyre_fast_stepper *s, rotyre_run_stats *stats);

/**
 * rotyre_roll_run on the fast tyre f (the rig jobs' --model fast): the wheel centre from x0 at
 * opts->speed (the speed f was built at: a standing f for 0), at opts->axle_height or f's own,
 * camber and toe, the rim free or driven at opts->spin (0: f's free-rolling spin), settling from
 * -settle; the road's own ground body moves the ground (a poster). rim_impulse and
 * contact_points are not in the fast tyre (ROTYRE_E_UNSUPPORTED); opts->load must be f's load
 * (within 0.5 %): the fast tyre is linear about it.
 */
int rotyre_fast_roll_run(const rotyre_fast *f, rotyre_road *road, const rotyre_roll_opts *opts, rotyre_sample_fn fn,
                         void *user, rotyre_run_stats *stats);

#ifdef __cplusplus
}
#endif
#endif
