/* Guards around non-re-entrant third-party state (libguard.h). */
#include "libguard.h"

#include <fftw3.h>
#include <pthread.h>
#include <stdlib.h>

static pthread_once_t fftw_once = PTHREAD_ONCE_INIT;
static pthread_mutex_t arpack_mu = PTHREAD_MUTEX_INITIALIZER;
static pthread_mutex_t rand_mu = PTHREAD_MUTEX_INITIALIZER;

void rt_fftw_planner_safe(void)
{
    /* every rotyre planner call passes here first, so none runs while the hooks go in */
    pthread_once(&fftw_once, fftw_make_planner_thread_safe);
}

void rt_arpack_lock(void)
{
    pthread_mutex_lock(&arpack_mu);
}

void rt_arpack_unlock(void)
{
    pthread_mutex_unlock(&arpack_mu);
}

void rt_libc_rand_enter(rt_rand_guard *g)
{
    pthread_mutex_lock(&rand_mu);
    /* initstate records the current generator's position in its own buffer and switches to
     * ours; setstate in leave resumes the old one from that position (glibc random(3)) */
    g->saved = initstate(1u, g->state, sizeof g->state);
}

void rt_libc_rand_leave(rt_rand_guard *g)
{
    if (g->saved) setstate(g->saved);
    g->saved = NULL;
    pthread_mutex_unlock(&rand_mu);
}
