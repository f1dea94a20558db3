/* Exact transfer functions over a frequency list on several threads (docs/theory.md §17.2). */
#include "transfer.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"

typedef struct tf_job {
    const rt_lti *sys;
    int side, nf, jobs, tid;
    const double *f_hz;
    double complex *G;
    rt_tf_stats st;
    int status, failed_at; /* the first failed frequency of this thread (nf: none) */
    rt_err e;
} tf_job;

/* frequencies tid, tid + jobs, ...: each on its own factorisation, so the result does not
 * depend on how they are shared (UMFPACK's symbolic analysis reads only the pattern) */
static void *tf_job_run(void *arg)
{
    tf_job *j = arg;
    rt_tf_exact x;
    j->failed_at = j->nf;
    j->status = rt_tf_exact_init(&x, j->sys, j->side, &j->e);
    const size_t blk = (size_t)j->sys->ny * j->sys->nu;
    for (int k = j->tid; !j->status && k < j->nf; k += j->jobs) {
        j->status = rt_tf_exact_eval(&x, 1, j->f_hz + k, j->G + (size_t)k * blk, &j->e);
        if (j->status) j->failed_at = k;
    }
    j->st = x.st;
    rt_tf_exact_free(&x);
    return NULL;
}

int rt_tf_exact_run_jobs(const rt_lti *s, int nf, const double *f_hz, int side, int jobs, double complex *G,
                         rt_tf_stats *st, rt_err *e)
{
    if (jobs < 1) return rt_err_set(e, ROTYRE_E_ARG, "transfer function: %d jobs", jobs);
    if (jobs > nf) jobs = nf > 0 ? nf : 1;
    if (jobs == 1) return rt_tf_exact_run(s, nf, f_hz, side, G, st, e);
    tf_job *J = calloc((size_t)jobs, sizeof *J);
    pthread_t *th = calloc((size_t)jobs, sizeof *th);
    if (!J || !th) {
        free(J), free(th);
        return rt_err_set(e, ROTYRE_E_NOMEM, "transfer function: out of memory for %d jobs", jobs);
    }
    for (int t = 0; t < jobs; ++t)
        J[t] = (tf_job){.sys = s, .side = side, .nf = nf, .jobs = jobs, .tid = t, .f_hz = f_hz, .G = G};
    int started = 1; /* threads 1 .. started - 1 run; this one runs 0 and any that could not start */
    while (started < jobs && !pthread_create(&th[started], NULL, tf_job_run, &J[started])) ++started;
    tf_job_run(&J[0]);
    for (int t = started; t < jobs; ++t) tf_job_run(&J[t]);
    for (int t = 1; t < started; ++t) pthread_join(th[t], NULL);
    /* the first failed frequency's message; the stats summed */
    int status = ROTYRE_OK, first = nf;
    rt_tf_stats sum;
    memset(&sum, 0, sizeof sum);
    for (int t = 0; t < jobs; ++t) {
        if (J[t].status && J[t].failed_at <= first) {
            if (J[t].failed_at < first || !status) *e = J[t].e;
            status = J[t].status, first = J[t].failed_at;
        }
        sum.side = J[t].st.side;
        sum.factorisations += J[t].st.factorisations, sum.solves += J[t].st.solves;
        sum.lu_nnz = J[t].st.lu_nnz, sum.lu_flops = J[t].st.lu_flops;
        sum.seconds_factor += J[t].st.seconds_factor, sum.seconds_solve += J[t].st.seconds_solve;
    }
    if (st) *st = sum;
    free(J), free(th);
    return status;
}
