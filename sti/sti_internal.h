/*
 * Private header of the STI plugin (sti/): one tyre instance per IDTYRE, the process-wide
 * instance table, the job-flag logic and the VARINF channels. The ABI entry (sti_entry.c)
 * decodes the Fortran arguments into an sti_call and writes an sti_result back.
 */
#ifndef RT_STI_INTERNAL_H
#define RT_STI_INTERNAL_H

#include <pthread.h>
#include <stddef.h>

#include "rotyre/rotyre.h"
#include "rotyre/rotyre_sti.h"

#define STI_PATH_MAX 4096
#define STI_MSG_MAX 1024

/** The host's road routine and the road arguments of the TYR501 call in progress (sti_road.c). */
typedef struct sti_host_road {
    void (*fn)(void);           /* ROAD as passed; called as rotyre_sti_tydex_road_fn */
    const int *idroad, *nropar, *nchrds;
    double *ropar;
    const char *chrdst;
    size_t len_chrdst;
} sti_host_road;

/** One tyre (one IDTYRE): its model, road and stepping state. */
typedef struct sti_instance {
    int id;
    pthread_mutex_t mu;         /* held by the thread working on this tyre */
    int loaded;                 /* init (JOBFLG 2) succeeded */
    rotyre_tyre *tyre;
    rotyre_road *road;
    rotyre_sim *sim;            /* the SHELL model's simulation (NULL in the other modes) */
    int linear;                 /* linear mode: ISWTCH tens digit 2, or [MODEL] MODEL = 'LINEAR' */
    int fast;                   /* fast mode: ISWTCH tens digit 3, or [MODEL] MODEL = 'FAST' */
    rotyre_fast *fm;            /* the fast tyre: built (or read from its cache) at the first start */
    rotyre_fast_stepper *fstep; /* its stepping (NULL in the other modes) */
    double fast_load, fast_speed; /* [FAST] LOAD [N], SPEED [m/s] (< 0: the host's) */
    char fast_cache_dir[STI_PATH_MAX]; /* [FAST] CACHE_DIR ("": none) */
    rotyre_linear *lin;         /* the linear model: MODEL_FILE, or linearised at the first start */
    rotyre_linear_stepper *lstep; /* its stepping (NULL in SHELL mode) */
    char lin_file[STI_PATH_MAX]; /* [LINEARISATION] MODEL_FILE ("" = linearise) */
    double lin_load, lin_speed, lin_step; /* LOAD [N], SPEED [m/s] (< 0: the host's), TIME_STEP [s] */
    int lin_modal;              /* INTEGRATOR = 'MODAL' */
    char engine_msg[STI_MSG_MAX]; /* why building the linear model failed */
    char tir_path[STI_PATH_MAX];
    char road_path[STI_PATH_MAX]; /* "" = flat road; the host road's CHRDST when host_road */
    int host_road;              /* the road is the host's ROAD routine */
    sti_host_road host;         /* its arguments, valid only during a TYR501 call (else fn NULL) */
    char road_error[STI_MSG_MAX]; /* why the host road failed during this call ("" = it did not) */
    char road_warning[STI_MSG_MAX]; /* first host-road warning (IERR 1) of this call */
    int iswtch;                 /* ISWTCH seen at init */
    int free_rim;               /* ISWTCH units digit 2 */
    double unloaded_radius;     /* from the property file [m] */
    char model_desc[256];       /* for TYRMOD */
    int started;                /* rotyre_sim_start done (first call that needs forces) */
    int pending;                /* an advance result waits for acceptance */
    double t_pending;
    int explicit_accept;        /* the host sent JOBFLG 4 at least once */
    int have_last;
    rotyre_wheel_output last;   /* result of the last normal (integrating) call */
    rotyre_wheel_state last_k;  /* and the rim kinematics it was computed for */
    int ground_set;             /* the extended entry gave a ground state ... */
    int ground_dirty;           /* ... not yet handed to the simulation */
    rotyre_ground_state ground; /* last ground state from the extended entry */
    char msg[STI_MSG_MAX];      /* what TYRMOD showed on the last call */
    char init_error[STI_MSG_MAX]; /* why the last init failed */
} sti_instance;

/* ---- instance table (sti_table.c): the one piece of process-wide state ---------------- */

/** The instance of `id`, locked; created (empty, not loaded) if `create` and absent. NULL if absent or out of memory. */
sti_instance *sti_table_acquire(int id, int create);
/** Unlock an instance from sti_table_acquire. */
void sti_table_release(sti_instance *inst);
/** Remove and free the instance of `id` (no-op if absent). */
void sti_table_remove(int id);
/** Number of live instances. */
int sti_table_count(void);

/* ---- one call, decoded ----------------------------------------------------------------- */

typedef struct sti_call {
    int iswtch, jobflg, id;
    double time;
    const double *dis, *tramat, *vel, *omega; /* may be NULL (C hosts on sizing calls) */
    double angtwc, omegar;
    char tir[STI_PATH_MAX];                   /* CHTDST, trimmed */
    char road[STI_PATH_MAX];                  /* CHRDST, trimmed */
    sti_host_road host;                       /* the ROAD routine and its arguments */
    const char *string_error;                 /* name of a string argument that did not fit, or NULL */
} sti_call;

typedef struct sti_result {
    int ierr;                     /* 0 ok, 1 warning, 2 error, 3 fatal */
    char msg[STI_MSG_MAX];        /* TYRMOD text */
    int have_forces;              /* FORCES/TORQUE valid (otherwise written as 0) */
    double F[3], M[3];
    int have_varinf;
    double varinf[ROTYRE_STI_NVARS];
    int sizing;                   /* a sizing call: write the array sizes */
    double typarr_radius;         /* > 0 after a successful init: TYPARR(7) */
} sti_result;

/** Run one decoded call on its instance (job-flag dispatch; sti_instance.c). */
void sti_dispatch(const sti_call *c, sti_result *r);

/** The extended entry (sti_instance.c): checks, stores and passes on a ground state; returns IERR. */
int sti_set_ground(int id, const double pos[3], const double R[9], const double vel[3], const double omega[3]);

/** Copy the last message of tyre `id` (see rotyre_sti_message). */
int sti_message(int id, char *buf, size_t size);

/* ---- the host's road routine (sti_road.c) -------------------------------------------- */

/** Gradient step when the host road gives heights only (DFLAG 0) [m]; docs/sti.md. */
#define STI_ROAD_GRADIENT_STEP 1e-3

/** rotyre_road_height_fn calling the host's routine of the instance (user) with JFLAG 0. */
int sti_host_road_height(void *user, double t, double x, double y, double *z, double grad[2], double *mu);

/**
 * The init (JFLAG 1) or final (JFLAG 99) call of the host road at (x, y); returns its IERR
 * (0, 1 with the warning in why, >= 2 with the error in why).
 */
int sti_host_road_event(sti_instance *inst, int jflag, double t, double x, double y, char *why, size_t why_size);

/* ---- the tyre behind an instance: the SHELL simulation, the linear or the fast stepper (sti_engine.c) ---- */

/** The instance's modes (sti_instance.linear, .fast) */
enum { STI_MODE_SHELL = 0, STI_MODE_LINEAR = 1, STI_MODE_FAST = 2 };

/** A fresh simulation of the instance's mode (the linear or fast model itself is kept); -1: out
 * of memory, and the instance keeps its simulation. */
int sti_engine_renew(sti_instance *inst);
/**
 * The new model of a successful init: a fresh simulation of `mode` (STI_MODE_*) and the linear
 * model `lin` (NULL: none yet; the instance takes it) replace the instance's engine (a fast tyre
 * is built at the next start). -1: out of memory, nothing changed (the caller still owns lin).
 */
int sti_engine_replace(sti_instance *inst, int mode, rotyre_linear *lin);
/**
 * Linear mode with [LINEARISATION] MODEL_FILE: read it and check its rim against ISWTCH (at
 * init, so that a bad file is fatal there, before the live model is touched). *out is the new
 * model, or NULL with why set.
 */
int sti_engine_read_model(const char *lin_file, int free_rim, rotyre_linear **out, char *why, size_t why_size);
/** Free the simulation, the stepper and the linear model. */
void sti_engine_free(sti_instance *inst);
/** rotyre_sim_start or, in linear mode, the linear model (read or linearised once) and its start;
 * in fast mode the fast tyre (built or read from its cache once) and its start. */
int sti_engine_start(sti_instance *inst, double t, const rotyre_wheel_state *k, rotyre_wheel_output *out);
int sti_engine_advance(sti_instance *inst, double t, const rotyre_wheel_state *k, rotyre_wheel_output *out);
int sti_engine_evaluate(sti_instance *inst, const rotyre_wheel_state *k, rotyre_wheel_output *out);
int sti_engine_accept(sti_instance *inst);
double sti_engine_time(const sti_instance *inst);
int sti_engine_set_ground(sti_instance *inst, const rotyre_ground_state *g);
/** The last error and warnings of the instance's simulation. */
const char *sti_engine_error(const sti_instance *inst);
const char *sti_engine_warnings(const sti_instance *inst);

/* ---- helpers ----------------------------------------------------------------------- */

/**
 * Check that a column-major 3x3 matrix is a rotation: finite, |R^T R - I| <= tol, det > 0.
 * Returns 0 if it is; otherwise writes why into why (e.g. "|R^T R - I| = 3e-2").
 */
int sti_check_rotation(const double R[9], double tol, char *why, size_t why_size);

/** VARINF channels of one result (sti_varinf.c); v has ROTYRE_STI_NVARS entries. */
void sti_varinf(const sti_instance *inst, const rotyre_wheel_state *k, const rotyre_wheel_output *out, double *v);

#endif
