/*
 * The residual with fixed poles (linear/pole_residual.c, docs/theory.md §17.2.3) and its time
 * domain (linear/linsim.c, rt_linsim_modes.poles):
 *  (a) a residual that is of the fitted form (random R0, R1 and residues at the product's 7
 *      poles) is recovered from 28 samples to 1e-9 of its largest coefficient, and evaluates
 *      at other frequencies to 1e-10 of its peak;
 *  (b) bad input: no poles, too few frequencies, a NaN sample, a pole on the right: a clear
 *      error, nothing allocated;
 *  (c) the modal simulator with only the residual (no modes): a ramp input, against the closed
 *      form y = R0 t + R1 + 2 Re sum_j c_j (e^{p_j t} - 1 - p_j t) / p_j^2 to 1e-9 of the peak
 *      (the exponential integrator is exact for piecewise-linear inputs).
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "linsim.h"
#include "lti.h"
#include "pole_residual.h"
#include "rotyre/rotyre.h"

enum { NY = 2, NU = 3, NP = 7, NF = 28 };

static double rnd(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xFFFF) / 32768.0 - 1.0;
}

/* R(s) of the fitted form */
static void residual_at(const double complex *pole, const double *r0, const double *r1, const double complex *c,
                        double complex s, double complex *R)
{
    for (int q = 0; q < NY * NU; ++q) {
        R[q] = r0[q] + s * r1[q];
        for (int j = 0; j < NP; ++j)
            R[q] += c[j * NY * NU + q] / (s - pole[j]) + conj(c[j * NY * NU + q]) / (s - conj(pole[j]));
    }
}

int main(void)
{
    double complex pole[NP];
    rt_pole_residual_poles(NP, 800.0, 1.3 * 350.0, pole);
    CHECK_NEAR(creal(pole[0]), -800.0, 0);
    CHECK_NEAR(cimag(pole[NP - 1]), 2 * M_PI * 6.5 * 455.0 / NP, 1e-9);
    unsigned seed = 7;
    double r0[NY * NU], r1[NY * NU];
    double complex c[NP * NY * NU];
    for (int q = 0; q < NY * NU; ++q) r0[q] = 1e5 * rnd(&seed), r1[q] = 50 * rnd(&seed);
    for (int q = 0; q < NP * NY * NU; ++q) c[q] = 1e7 * CMPLX(rnd(&seed), rnd(&seed));
    double f[NF];
    double complex R[NF * NY * NU];
    for (int k = 0; k < NF; ++k) f[k] = 350.0 * (k + 0.5) / NF, residual_at(pole, r0, r1, c, CMPLX(0, 2 * M_PI * f[k]), R + k * NY * NU);

    /* (a) recovery */
    rt_err e = {{0}};
    rt_pole_residual pr;
    CHECK(rt_pole_residual_fit(&pr, NP, pole, NY, NU, NF, f, R, &e) == ROTYRE_OK);
    double cmax = 0, dc = 0, d0 = 0, d1 = 0;
    for (int q = 0; q < NP * NY * NU; ++q) cmax = fmax(cmax, cabs(c[q])), dc = fmax(dc, cabs(pr.c[q] - c[q]));
    for (int q = 0; q < NY * NU; ++q) d0 = fmax(d0, fabs(pr.r0[q] - r0[q])), d1 = fmax(d1, fabs(pr.r1[q] - r1[q]));
    printf("(a) recovered: residues %.2e of the largest, R0 %.2e N/m, R1 %.2e N s/m\n", dc / cmax, d0, d1);
    CHECK_MSG(dc <= 1e-9 * cmax && d0 <= 1e-9 * 1e5 && d1 <= 1e-9 * 1e5, "residues %g, R0 %g, R1 %g", dc / cmax, d0, d1);
    double peak = 0, derr = 0;
    for (int k = 0; k < 40; ++k) {
        const double complex s = CMPLX(0, 2 * M_PI * (3.0 + 9.1 * k));
        double complex want[NY * NU], got[NY * NU];
        residual_at(pole, r0, r1, c, s, want);
        memset(got, 0, sizeof got);
        rt_pole_residual_add(&pr, s, got);
        for (int q = 0; q < NY * NU; ++q) peak = fmax(peak, cabs(want[q])), derr = fmax(derr, cabs(got[q] - want[q]));
    }
    printf("(a) between the samples, 3-358 Hz: %.2e of the peak\n", derr / peak);
    CHECK_MSG(derr <= 1e-10 * peak, "evaluation error %g of the peak", derr / peak);

    /* (b) errors */
    rt_pole_residual bad;
    rt_err eb = {{0}};
    CHECK(rt_pole_residual_fit(&bad, 0, pole, NY, NU, NF, f, R, &eb) == ROTYRE_E_ARG && bad.c == NULL);
    CHECK(strstr(eb.msg, "pole residual") != NULL);
    CHECK(rt_pole_residual_fit(&bad, NP, pole, NY, NU, NP, f, R, &eb) == ROTYRE_E_ARG && bad.c == NULL);
    double complex Rn[NF * NY * NU];
    memcpy(Rn, R, sizeof Rn);
    Rn[5] = CMPLX(NAN, 0);
    CHECK(rt_pole_residual_fit(&bad, NP, pole, NY, NU, NF, f, Rn, &eb) == ROTYRE_E_ARG && bad.c == NULL);
    CHECK(strstr(eb.msg, "not finite") != NULL);

    /* (c) the time domain: a system with no modes of its own (A = -1, nothing coupled) */
    rt_lti sys;
    memset(&sys, 0, sizeof sys);
    sys.nx = 1, sys.nu = NU, sys.ny = NY;
    const double a = -1.0, zero[NY * NU] = {0};
    CHECK(rt_csc_from_dense(&sys.A, 1, 1, &a, 0, &e) == ROTYRE_OK);
    CHECK(rt_csc_from_dense(&sys.B, 1, NU, zero, 0, &e) == ROTYRE_OK);
    CHECK(rt_csc_from_dense(&sys.Bp, 1, NU, zero, 0, &e) == ROTYRE_OK);
    CHECK(rt_csc_from_dense(&sys.C, NY, 1, zero, 0, &e) == ROTYRE_OK);
    CHECK(rt_csc_from_dense(&sys.D, NY, NU, zero, 0, &e) == ROTYRE_OK);
    CHECK(rt_csc_from_dense(&sys.Dp, NY, NU, zero, 0, &e) == ROTYRE_OK);
    const double h = 1e-4;
    const int ns = 400;
    rt_linsim_modes md = {0, NULL, NULL, NULL, pr.r0, pr.r1, NP, pr.pole, pr.c};
    rt_linsim *sim = NULL;
    CHECK(rt_linsim_create_modal(&sim, &sys, &md, h, NULL, &e) == ROTYRE_OK);
    double *u = calloc((size_t)ns * NU, sizeof *u), *y = malloc((size_t)ns * NY * sizeof *y);
    for (int k = 0; k < ns; ++k) u[(size_t)k * NU + 1] = k * h; /* a ramp on input 1 */
    if (sim && u && y && rt_linsim_run(sim, ns, u, y, &e) == ROTYRE_OK) {
        double ymax = 0, err = 0;
        for (int k = 5; k < ns; ++k) { /* from the 5th sample: the derivative of u is 1 there */
            const double t = k * h;
            for (int i = 0; i < NY; ++i) {
                const int q = 1 * NY + i;
                double complex v = 0;
                for (int j = 0; j < NP; ++j) {
                    const double complex p = pr.pole[j];
                    v += pr.c[j * NY * NU + q] * (cexp(p * t) - 1.0 - p * t) / (p * p);
                }
                const double want = pr.r0[q] * t + pr.r1[q] + 2 * creal(v);
                ymax = fmax(ymax, fabs(want)), err = fmax(err, fabs(y[(size_t)k * NY + i] - want));
            }
        }
        printf("(c) ramp through the residual's poles: %.2e of the peak (%.3g)\n", err / ymax, ymax);
        CHECK_MSG(err <= 1e-9 * ymax, "time-domain error %g of the peak", err / ymax);
    } else
        CHECK_MSG(0, "modal simulation: %s", e.msg);
    /* a pole on the right is refused */
    double complex right[NP];
    memcpy(right, pr.pole, sizeof right);
    right[2] = CMPLX(10.0, 100.0);
    rt_linsim_modes mr = {0, NULL, NULL, NULL, NULL, NULL, NP, right, pr.c};
    rt_linsim *sr = NULL;
    rt_err er = {{0}};
    CHECK(rt_linsim_create_modal(&sr, &sys, &mr, h, NULL, &er) == ROTYRE_E_ARG && sr == NULL);
    CHECK(strstr(er.msg, "residual pole 2") != NULL);
    rt_linsim_free(sim);
    free(u), free(y);
    rt_lti_free(&sys);
    rt_pole_residual_free(&pr);
    return check_failures ? 1 : 0;
}
