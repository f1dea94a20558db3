/*
 * The native reference for the Fortran 77 STI host (test_sti_f77.f): the same fixed-axle
 * roll through rotyre_sim_* (start, advance, accept). Called from Fortran as
 *   CALL STIREF(TIR, ROAD, NSTEP, DT, H, V, X0, RE, F, IERR)
 * with CHARACTER arguments (hidden lengths after the last argument) and F(6, 0:NSTEP):
 * Fx Fy Fz Mx My Mz per step, carrier axes.
 */
#include <stdio.h>
#include <string.h>

#include "rotyre/rotyre.h"

void stiref_(const char *tir, const char *road, const int *nstep, const double *dt, const double *h, const double *v,
             const double *x0, const double *re, double *f, int *ierr, size_t ltir, size_t lroad);

static void cstring(char *dst, size_t size, const char *s, size_t len)
{
    while (len > 0 && s[len - 1] == ' ') --len;
    if (len >= size) len = size - 1;
    memcpy(dst, s, len);
    dst[len] = 0;
}

void stiref_(const char *tir, const char *road, const int *nstep, const double *dt, const double *h, const double *v,
             const double *x0, const double *re, double *f, int *ierr, size_t ltir, size_t lroad)
{
    char tir_c[4096], road_c[4096];
    cstring(tir_c, sizeof tir_c, tir, ltir);
    cstring(road_c, sizeof road_c, road, lroad);
    rotyre_tyre *t = rotyre_tyre_new();
    rotyre_road *rd = rotyre_road_new();
    rotyre_sim *sim = rotyre_sim_new();
    int st = rotyre_tyre_load(t, tir_c) < 0 || rotyre_road_load(rd, road_c) < 0;
    if (st) fprintf(stderr, "stiref: %s %s\n", rotyre_last_error(t), rotyre_last_error(rd));
    for (int i = 0; !st && i <= *nstep; ++i) {
        const double time = i * *dt;
        rotyre_wheel_state k;
        memset(&k, 0, sizeof k);
        k.c[0] = *x0 + *v * time, k.c[2] = *h;
        k.R[0] = k.R[4] = k.R[8] = 1.0;
        k.v[0] = *v;
        k.spin = *v / *re, k.rim_angle = k.spin * time;
        rotyre_wheel_output o;
        st = i == 0 ? rotyre_sim_start(sim, t, rd, 0.0, &k, 0, &o) : rotyre_sim_advance(sim, time, &k, &o);
        if (!st) st = rotyre_sim_accept(sim);
        if (st) fprintf(stderr, "stiref step %d: %s\n", i, rotyre_last_error(sim));
        for (int c = 0; c < 3; ++c) f[6 * i + c] = o.F[c], f[6 * i + 3 + c] = o.M[c];
    }
    rotyre_sim_free(sim);
    rotyre_road_free(rd);
    rotyre_tyre_free(t);
    *ierr = st ? 1 : 0;
}
