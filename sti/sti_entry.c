/*
 * The exported entries of librotyre_sti.so: the STI tyre subroutine (TYR501, tyr501,
 * tyr501_; one function, three names) and the extended ground-state entry.
 *
 * Fortran ABI: every argument is a pointer; CHARACTER arguments arrive blank-padded and
 * not NUL-terminated, with hidden lengths (size_t) appended after IERR in the order
 * CHTDST, CHRDST, TYRMOD, or (ROTYRE_STI_LEN_AFTER_EACH) right after each string. This file
 * only converts: strings to C, pointers to values, and the result back into the host's
 * arrays, never writing past the sizes the host passed (NVARS, NTYPAR) or the hidden
 * length of TYRMOD. Everything else is in sti_instance.c.
 */
#include <math.h>
#include <string.h>

#include "sti_internal.h"

#define STI_EXPORT __attribute__((visibility("default")))

/*
 * A Fortran CHARACTER argument as a C string. The significant length is the hidden length,
 * cut to N (NCHTDS/NCHRDS) when 0 < N < hidden length and to a NUL if one comes first (C
 * hosts); leading and trailing blanks go. A hidden length of 0 (a C host that passes none)
 * falls back to N. Returns -1 if the text does not fit into dst.
 */
static int fortran_string(char *dst, size_t dst_size, const char *src, size_t hidden, const int *nch)
{
    dst[0] = 0;
    if (!src) return 0;
    size_t n = hidden;
    const long nc = nch ? *nch : 0;
    if (n == 0 || (nc > 0 && (size_t)nc < n)) n = nc > 0 ? (size_t)nc : 0;
    const char *nul = n ? memchr(src, 0, n) : NULL;
    if (nul) n = (size_t)(nul - src);
    size_t a = 0;
    while (a < n && (src[a] == ' ' || src[a] == '\t')) ++a;
    while (n > a && (src[n - 1] == ' ' || src[n - 1] == '\t')) --n;
    if (n - a >= dst_size) return -1;
    memcpy(dst, src + a, n - a);
    dst[n - a] = 0;
    return 0;
}

/* Blank-padded Fortran output text; nothing is written with a hidden length of 0. */
static void fortran_text(char *dst, size_t len, const char *msg)
{
    if (!dst || !len) return;
    size_t n = strlen(msg);
    if (n > len) n = len;
    memcpy(dst, msg, n);
    memset(dst + n, ' ', len - n);
}

STI_EXPORT void tyr501_(ROTYRE_STI_ARGS)
{
    (void)ndev, (void)deqvar, (void)deqini, (void)deqder;
    (void)nwork, (void)wrkarr, (void)niwork, (void)iwrkar;
    sti_call c;
    sti_result r;
    memset(&c, 0, sizeof c);
    c.iswtch = iswtch ? *iswtch : 0;
    c.jobflg = jobflg ? *jobflg : ROTYRE_STI_NO_EVALUATION;
    c.id = idtyre ? *idtyre : 0;
    c.time = time ? *time : NAN;
    c.dis = dis;
    c.tramat = tramat;
    c.vel = vel;
    c.omega = omega;
    c.angtwc = angtwc ? *angtwc : 0.0;
    c.omegar = omegar ? *omegar : 0.0;
    c.host.fn = road;
    c.host.idroad = idroad;
    c.host.nropar = nropar;
    c.host.ropar = ropar;
    c.host.nchrds = nchrds;
    c.host.chrdst = chrdst;
    c.host.len_chrdst = len_chrdst;
    if (c.jobflg == ROTYRE_STI_INIT || c.jobflg == ROTYRE_STI_REINIT) {
        if (fortran_string(c.tir, sizeof c.tir, chtdst, len_chtdst, nchtds))
            c.string_error = "CHTDST";
        else if (fortran_string(c.road, sizeof c.road, chrdst, len_chrdst, nchrds))
            c.string_error = "CHRDST";
    }
    sti_dispatch(&c, &r);

    if (r.sizing) {
        if (ndeqvr) *ndeqvr = ROTYRE_STI_NDEQVR;
        if (ntypar) *ntypar = ROTYRE_STI_NTYPAR;
        if (nvars) *nvars = ROTYRE_STI_NVARS;
        if (nwork) *nwork = ROTYRE_STI_NWORK;
        if (niwork) *niwork = ROTYRE_STI_NIWORK;
    }
    if (r.typarr_radius > 0 && typarr && ntypar && *ntypar > 0) {
        const int n = *ntypar < ROTYRE_STI_NTYPAR ? *ntypar : ROTYRE_STI_NTYPAR;
        for (int i = 0; i < n; ++i) typarr[i] = 0.0;
        if (n >= 7) typarr[6] = r.typarr_radius;
    }
    for (int i = 0; i < 3; ++i) {
        if (forces) forces[i] = r.have_forces ? r.F[i] : 0.0;
        if (torque) torque[i] = r.have_forces ? r.M[i] : 0.0;
    }
    if (r.have_varinf && varinf && nvars && *nvars > 0) {
        const int n = *nvars < ROTYRE_STI_NVARS ? *nvars : ROTYRE_STI_NVARS;
        memcpy(varinf, r.varinf, (size_t)n * sizeof *varinf);
    }
    fortran_text(tyrmod, len_tyrmod, r.msg);
    if (ierr) *ierr = r.ierr;
}

STI_EXPORT void tyr501(ROTYRE_STI_ARGS) __attribute__((alias("tyr501_")));
STI_EXPORT void TYR501(ROTYRE_STI_ARGS) __attribute__((alias("tyr501_")));

STI_EXPORT int rotyre_sti_set_ground(int idtyre, const double pos[3], const double R[9], const double vel[3],
                                     const double omega[3])
{
    return sti_set_ground(idtyre, pos, R, vel, omega);
}

STI_EXPORT void rotyre_sti_set_ground_(const int *idtyre, const double *pos, const double *R, const double *vel,
                                       const double *omega, int *ierr)
{
    const int e = idtyre ? sti_set_ground(*idtyre, pos, R, vel, omega) : ROTYRE_STI_FATAL;
    if (ierr) *ierr = e;
}

STI_EXPORT int rotyre_sti_instance_count(void)
{
    return sti_table_count();
}

STI_EXPORT int rotyre_sti_message(int idtyre, char *buf, size_t size)
{
    return sti_message(idtyre, buf, size);
}
