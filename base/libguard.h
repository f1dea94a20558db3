/*
 * Guards around third-party state that is not re-entrant (docs/sti.md "Tyre instances and
 * threads"). rotyre keeps no mutable state of its own outside handles, but three libraries
 * it calls do, process-wide:
 *
 * - FFTW's planner (fftw_plan_*, fftw_destroy_plan) is not thread-safe; fftw_execute is.
 *   rt_fftw_planner_safe() installs FFTW's own planner lock once per process (FFTW >= 3.3.5,
 *   libfftw3_threads), so concurrent planning from any thread, the host's included, is
 *   serialised inside FFTW. Call it before any planner call.
 * - ARPACK (arpack-ng 3.8) keeps Fortran SAVE variables between the calls of one reverse-
 *   communication loop: one loop at a time per process. rt_arpack_lock() / unlock() bracket
 *   a whole loop, from the first *aupd call to the *eupd call.
 * - METIS, behind CHOLMOD's nested dissection, seeds and draws from libc srand()/rand(), the
 *   host's generator. rt_libc_rand_enter() switches libc's generator to a private state
 *   buffer (so concurrent orderings do not share draws and the host's sequence is not
 *   advanced or reseeded) and rt_libc_rand_leave() switches back. Between the two the libc
 *   generator belongs to rotyre: a host thread calling random() in that window draws from
 *   rotyre's buffer (docs/sti.md says so).
 */
#ifndef RT_LIBGUARD_H
#define RT_LIBGUARD_H

/** Make FFTW's planner thread-safe, once per process (idempotent, thread-safe). */
void rt_fftw_planner_safe(void);

/** Serialise ARPACK reverse-communication loops within the process. */
void rt_arpack_lock(void);
void rt_arpack_unlock(void);

/** libc's rand()/random() state, saved while a library that reseeds it runs. */
typedef struct rt_rand_guard {
    char state[128]; /* private generator state: 128 bytes is glibc's default type (TYPE_3), so
                      * a library that seeds it draws the sequence it drew before the guard */
    char *saved;     /* the state that was current (the host's) */
} rt_rand_guard;

/** Take the libc generator for a library call: serialised, the host's state set aside. */
void rt_libc_rand_enter(rt_rand_guard *g);
/** Give the host its generator back exactly where it was. */
void rt_libc_rand_leave(rt_rand_guard *g);

#endif
