/*
 * The host's road routine as a rotyre road (docs/sti.md "The host's road routine"): the
 * TYDEX / STI 1.2 ROAD prototype (include/rotyre/rotyre_sti.h), called for every road
 * sample the tyre takes while a TYR501 call of its id is running. Its arguments other than
 * the query are those the host gave that TYR501 call (kept in the instance for the call).
 * Failures are recorded in the instance so TYRMOD can say where and why.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sti_internal.h"

/* One call of the host routine; returns its IERR (or 3 when there is none to call). */
static int call_host(sti_instance *inst, int jflag, double t, double x, double y, double *z, double grad[2],
                     int *dflag, double *mu)
{
    const sti_host_road *h = &inst->host;
    if (!h->fn) return ROTYRE_STI_FATAL;
    const rotyre_sti_tydex_road_fn road = (rotyre_sti_tydex_road_fn)h->fn;
    const double xy[2] = {x, y};
    const int iflag = 1, idtyre = inst->id, nprsur = 1;
    const int zero = 0;
    double ropar_dummy = 0.0, ddz[3] = {0, 0, 0}, prsurf[1] = {1.0};
    int nroad = -1, ierr = 0;
    *z = NAN;
    grad[0] = grad[1] = 0.0;
    *dflag = 0;
    static const char blank[1] = {' '};
    const char *chrdst = h->chrdst ? h->chrdst : blank;
    const size_t len = h->chrdst ? h->len_chrdst : 1;
#ifdef ROTYRE_STI_LEN_AFTER_EACH
    road(&t, xy, &iflag, &jflag, &idtyre, h->idroad ? h->idroad : &zero, h->nropar ? h->nropar : &zero,
         h->ropar ? h->ropar : &ropar_dummy, h->nchrds ? h->nchrds : &zero, chrdst, len, &nprsur, &nroad, z, grad,
         ddz, dflag, prsurf, &ierr);
#else
    road(&t, xy, &iflag, &jflag, &idtyre, h->idroad ? h->idroad : &zero, h->nropar ? h->nropar : &zero,
         h->ropar ? h->ropar : &ropar_dummy, h->nchrds ? h->nchrds : &zero, chrdst, &nprsur, &nroad, z, grad, ddz,
         dflag, prsurf, &ierr, len);
#endif
    *mu = prsurf[0];
    return ierr;
}

int sti_host_road_height(void *user, double t, double x, double y, double *z, double grad[2], double *mu)
{
    sti_instance *inst = user;
    if (!inst->host.fn) {
        if (!inst->road_error[0])
            snprintf(inst->road_error, sizeof inst->road_error,
                     "host ROAD routine: none in this call (rotyre samples the host road only inside TYR501 calls)");
        return -1;
    }
    int dflag;
    const int ierr = call_host(inst, 0, t, x, y, z, grad, &dflag, mu);
    const char *bad = ierr >= ROTYRE_STI_ERROR || ierr < 0 ? "IERR"
                      : !isfinite(*z)                      ? "Z"
                      : !(isfinite(*mu) && *mu >= 0.0)     ? "PRSURF(1) (friction scale)"
                                                           : NULL;
    if (bad) {
        if (!inst->road_error[0] && bad[0] == 'I')
            snprintf(inst->road_error, sizeof inst->road_error,
                     "host ROAD routine at x = %.6g m, y = %.6g m, t = %.9g s: IERR %d", x, y, t, ierr);
        else if (!inst->road_error[0])
            snprintf(inst->road_error, sizeof inst->road_error,
                     "host ROAD routine at x = %.6g m, y = %.6g m, t = %.9g s: %s = %g", x, y, t, bad,
                     bad[0] == 'Z' ? *z : *mu);
        return -1;
    }
    if (ierr == ROTYRE_STI_WARNING && !inst->road_warning[0])
        snprintf(inst->road_warning, sizeof inst->road_warning,
                 "host ROAD routine warned (IERR 1) at x = %.6g m, y = %.6g m, t = %.9g s", x, y, t);
    if (dflag >= 1 && isfinite(grad[0]) && isfinite(grad[1])) return 1;
    return 0;
}

int sti_host_road_event(sti_instance *inst, int jflag, double t, double x, double y, char *why, size_t why_size)
{
    double z, grad[2], mu;
    int dflag;
    why[0] = 0;
    if (!inst->host.fn) {
        snprintf(why, why_size, "the host passed no ROAD routine (argument 18 is NULL)");
        return ROTYRE_STI_FATAL;
    }
    const int ierr = call_host(inst, jflag, t, x, y, &z, grad, &dflag, &mu);
    if (ierr)
        snprintf(why, why_size, "host ROAD routine, JFLAG %d at x = %.6g m, y = %.6g m: IERR %d", jflag, x, y, ierr);
    return ierr;
}
