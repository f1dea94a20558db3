/*
 * rotyre — the Standard Tyre Interface (STI) plugin librotyre_sti.so.
 *
 * The library exports the STI tyre subroutine under the names hosts look for (TYR501,
 * tyr501, tyr501_) with the Fortran calling convention, and one extended entry that gives
 * the tyre the kinematic state of a moving ground body (moving road, poster rig).
 * Usage, frames, job flags and the VARINF table: docs/sti.md.
 *
 * Fortran convention: every argument by reference; TRAMAT column-major (C index i + 3 j);
 * CHARACTER arguments blank-padded, not NUL-terminated, with hidden lengths. By default
 * (gfortran, ifort on Linux) the three hidden lengths (size_t) follow the last argument in
 * the order CHTDST, CHRDST, TYRMOD. Built with -DROTYRE_STI_LEN_AFTER_EACH=ON the library
 * instead takes each length right after its string (Intel/CVF "mixed_str_len_arg", used by
 * some Windows hosts); a C host including this header must define the macro alike.
 *
 * The library keeps one tyre instance per IDTYRE in one process-wide table (sti/sti_table.c,
 * guarded by a mutex): the STI calling sequence gives the tyre no handle of its own. Calls for
 * different tyre ids may come from different threads; calls for one id must not overlap.
 * It never prints and never exits; errors come back in IERR and TYRMOD.
 */
#ifndef ROTYRE_ROTYRE_STI_H
#define ROTYRE_ROTYRE_STI_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- job flags (JOBFLG) ------------------------------------------------------------- */
#define ROTYRE_STI_NO_EVALUATION (-1) /**< return the last result, no work */
#define ROTYRE_STI_NORMAL 0           /**< integrate to TIME (pending), return forces */
#define ROTYRE_STI_SIZING 1           /**< return NTYPAR, NDEQVR, NVARS, NWORK, NIWORK */
#define ROTYRE_STI_INIT 2             /**< read the .tir (CHTDST) and road (CHRDST) */
#define ROTYRE_STI_REINIT 3           /**< start again at TIME from the given pose */
#define ROTYRE_STI_STEP_ACCEPTED 4    /**< the host accepted its step: commit the state */
#define ROTYRE_STI_DIFFERENCING 5     /**< forces with the rim perturbed; changes nothing */
#define ROTYRE_STI_INITIAL_COND 6     /**< MotionSolve: initial conditions (never frees) */
#define ROTYRE_STI_SIZING_ACTUAL 11   /**< MotionSolve: actual array sizes (as 1) */
#define ROTYRE_STI_END 99             /**< end of simulation: free the instance */

/* ---- IERR ------------------------------------------------------------------------------ */
#define ROTYRE_STI_OK 0      /**< result valid */
#define ROTYRE_STI_WARNING 1 /**< result valid, TYRMOD holds a warning */
#define ROTYRE_STI_ERROR 2   /**< this call failed (bad input, solver): do not use the result;
                                  the last accepted state is intact, the host may retry */
#define ROTYRE_STI_FATAL 3   /**< cannot go on (file missing or malformed, model not
                                  available, tyre id not initialised): stop */

/* ---- array sizes returned on the sizing calls ------------------------------------------ */
#define ROTYRE_STI_NTYPAR 20 /**< TYPARR(7) = unloaded radius [m]; the rest 0 */
#define ROTYRE_STI_NDEQVR 0  /**< the tyre integrates its own states */
#define ROTYRE_STI_NVARS 100 /**< VARINF, TYDEX/Adams layout (docs/sti.md) */
#define ROTYRE_STI_NWORK 1   /**< unused, 1 for hosts that dislike empty arrays */
#define ROTYRE_STI_NIWORK 1

/* ---- VARINF channels (1-based, as in Fortran; C index = value - 1) --------------------- */
#define ROTYRE_STI_VAR_FX_W 1   /**< 1..6: Fx Fy Fz Mx My Mz, W axes, about the contact point */
#define ROTYRE_STI_VAR_SLIP_ANGLE 7   /**< lateral slip alpha [rad] (ISO: tan = -Vsy/|Vx|) */
#define ROTYRE_STI_VAR_LONG_SLIP 8    /**< longitudinal slip kappa [-] (ISO: -Vsx/|Vx|) */
#define ROTYRE_STI_VAR_CAMBER 9       /**< inclination gamma [rad], asin(y_C . n) */
#define ROTYRE_STI_VAR_FX_SAE 26      /**< 26..31: the W-frame values in SAE axes */
#define ROTYRE_STI_VAR_FX_HUB 32      /**< 32..37: FORCES and TORQUE (carrier axes) */
#define ROTYRE_STI_VAR_FX_ISO 38      /**< 38..43: the same as 1..6 */
#define ROTYRE_STI_VAR_DEFLECTION 44  /**< effective penetration: unloaded - loaded radius [m] */
#define ROTYRE_STI_VAR_CLOSING_VEL 45 /**< velocity of the wheel centre towards the road [m/s] */
#define ROTYRE_STI_VAR_VSX 46         /**< longitudinal slip velocity Vx - Re*omega [m/s] */
#define ROTYRE_STI_VAR_VSY 47         /**< lateral slip velocity [m/s] */
#define ROTYRE_STI_VAR_VX 48          /**< longitudinal velocity of the wheel centre, W x [m/s] */
#define ROTYRE_STI_VAR_RE 49          /**< effective rolling radius estimate [m] */
#define ROTYRE_STI_VAR_SPIN 50        /**< rim spin relative to the carrier [rad/s] */
#define ROTYRE_STI_VAR_CP 66          /**< 66..68: contact point, global [m] */
#define ROTYRE_STI_VAR_NORMAL 69      /**< 69..71: road normal, global (unit) */
#define ROTYRE_STI_VAR_MU 72          /**< 72, 73: road friction scale at the contact point */
#define ROTYRE_STI_VAR_LOADED_RADIUS 95 /**< wheel centre to contact point [m] */

/*
 * The STI tyre subroutine (docs/sti.md has the argument table). TYR501, tyr501 and tyr501_
 * are one function under three names. The road comes from the file named in CHRDST (blank or
 * 'flat' = flat road z = 0), or, by option, from the host's ROAD routine (below; then CHRDST
 * is only passed on to it). NDEQVR is 0 (the tyre
 * integrates its own states); DEQVAR, DEQINI, DEQDER, WRKARR and IWRKAR are not touched.
 */
#ifdef ROTYRE_STI_LEN_AFTER_EACH
#define ROTYRE_STI_ARGS                                                                                 \
    const int *ndev, const int *iswtch, const int *jobflg, const int *idtyre, const double *time,       \
        const double *dis, const double *tramat, const double *angtwc, const double *vel,               \
        const double *omega, const double *omegar, int *ndeqvr, double *deqvar, int *ntypar,            \
        double *typarr, const int *nchtds, const char *chtdst, size_t len_chtdst, void (*road)(void),    \
        const int *idroad, const int *nropar, double *ropar, const int *nchrds, const char *chrdst,     \
        size_t len_chrdst, double *forces, double *torque, double *deqini, double *deqder, char *tyrmod, \
        size_t len_tyrmod, int *nvars, double *varinf, int *nwork, double *wrkarr, int *niwork,          \
        int *iwrkar, int *ierr
#else
#define ROTYRE_STI_ARGS                                                                                 \
    const int *ndev, const int *iswtch, const int *jobflg, const int *idtyre, const double *time,       \
        const double *dis, const double *tramat, const double *angtwc, const double *vel,               \
        const double *omega, const double *omegar, int *ndeqvr, double *deqvar, int *ntypar,            \
        double *typarr, const int *nchtds, const char *chtdst, void (*road)(void), const int *idroad,    \
        const int *nropar, double *ropar, const int *nchrds, const char *chrdst, double *forces,         \
        double *torque, double *deqini, double *deqder, char *tyrmod, int *nvars, double *varinf,        \
        int *nwork, double *wrkarr, int *niwork, int *iwrkar, int *ierr, size_t len_chtdst,             \
        size_t len_chrdst, size_t len_tyrmod
#endif

void tyr501_(ROTYRE_STI_ARGS);
void tyr501(ROTYRE_STI_ARGS);
void TYR501(ROTYRE_STI_ARGS);

/** The same signature as a function pointer type, for hosts that dlsym() it. */
typedef void (*rotyre_sti_tyr501_fn)(ROTYRE_STI_ARGS);

/*
 * The host's road routine (argument 18, ROAD), TYDEX / STI release 1.2 prototype, as TNO's
 * DTYRE and FEDEM's FedemRoadMain use it. rotyre calls it only when the property file says
 * [MODEL] ROAD_SOURCE = 'HOST' or ISWTCH's hundreds digit is 2 (docs/sti.md "The host's
 * road routine"), and only from inside a TYR501 call:
 *   TIME [s]; XY(2) query point in the road frame (global unless the extended entry moves
 *   the ground) [m]; IFLAG = 1 (first derivatives wanted); JFLAG 1 once at init, 0 normal,
 *   99 at the end; IDTYRE, IDROAD, NROPAR, ROPAR, NCHRDS, CHRDST as the host passed them to
 *   TYR501 (CHRDST with its hidden length, placed as for TYR501); NPRSUR = 1.
 * Out: NROAD (not used), Z [m], DZ(2) = dz/dx, dz/dy, DDZ(3) (not used), DFLAG (>= 1: DZ
 * valid, else rotyre differences Z), PRSURF(1) friction scale (preset to 1), IERR 0 ok,
 * 1 warning, 2 and 3 error (the tyre evaluation fails with the point and time in TYRMOD).
 */
#ifdef ROTYRE_STI_LEN_AFTER_EACH
#define ROTYRE_STI_TYDEX_ROAD_ARGS                                                                       \
    const double *time, const double *xy, const int *iflag, const int *jflag, const int *idtyre,         \
        const int *idroad, const int *nropar, double *ropar, const int *nchrds, const char *chrdst,      \
        size_t len_chrdst, const int *nprsur, int *nroad, double *z, double *dz, double *ddz, int *dflag, \
        double *prsurf, int *ierr
#else
#define ROTYRE_STI_TYDEX_ROAD_ARGS                                                                       \
    const double *time, const double *xy, const int *iflag, const int *jflag, const int *idtyre,         \
        const int *idroad, const int *nropar, double *ropar, const int *nchrds, const char *chrdst,      \
        const int *nprsur, int *nroad, double *z, double *dz, double *ddz, int *dflag, double *prsurf,   \
        int *ierr, size_t len_chrdst
#endif

/** The host road routine's type; pass it as ROAD (TYR501 takes it as void (*)(void)). */
typedef void (*rotyre_sti_tydex_road_fn)(ROTYRE_STI_TYDEX_ROAD_ARGS);

/*
 * Extended entry: the kinematic state of the ground body that carries the road of tyre
 * `idtyre`, for its next TYR501 evaluation (moving road, poster rig). SI, global frame:
 * pos = road-frame origin [m], R = road axes in global, column-major 3x3 (ground-to-global:
 * v_global = R v_road), vel = velocity of the origin [m/s], omega = angular velocity [rad/s].
 * Call it after the init call (JOBFLG 2) and before each TYR501 call that integrates (JOBFLG
 * 0, 4); before the first evaluation it sets the initial ground pose. Without it the ground
 * is fixed (R = I at the origin). Between the last accepted time and the next call the tyre
 * interpolates the ground motion (cubic Hermite in position and velocity).
 * Returns an IERR value (0 ok, 2 bad input: NaN or non-orthonormal R, 3 id not initialised).
 */
int rotyre_sti_set_ground(int idtyre, const double pos[3], const double R[9], const double vel[3],
                          const double omega[3]);

/** The same for Fortran hosts: CALL ROTYRE_STI_SET_GROUND(ID, POS, R, VEL, OMEGA, IERR). */
void rotyre_sti_set_ground_(const int *idtyre, const double *pos, const double *R, const double *vel,
                            const double *omega, int *ierr);

/** Number of live tyre instances in the process (diagnostics, tests). */
int rotyre_sti_instance_count(void);

/**
 * The last message of tyre `idtyre` (what TYRMOD showed on the last call), NUL-terminated,
 * copied into buf (at most size bytes). Returns the message length, or -1 for an unknown id.
 */
int rotyre_sti_message(int idtyre, char *buf, size_t size);

#ifdef __cplusplus
}
#endif
#endif
