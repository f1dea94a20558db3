/*
 * Enveloping (linear/envelope.c, docs/theory.md §18.6): the geometric closing against its
 * closed forms, and the golden-tyre grid's bridging of untouched cells.
 */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "envelope.h"
#include "rotyre/rotyre.h"

int main(void)
{
    rt_err e = {{0}};
    const double dx = 1e-4, R = 0.3;
    const int n = 20001; /* 2 m at 0.1 mm */
    double *z = malloc(n * sizeof *z), *c = malloc(n * sizeof *c);

    /* 1. flat road: the closing is the road; a closing is never below the road */
    for (int k = 0; k < n; ++k) z[k] = 0.01;
    rt_profile_closing(z, n, dx, R, 0.1, c);
    double worst = 0;
    for (int k = 0; k < n; ++k) worst = fmax(worst, fabs(c[k] - z[k]));
    CHECK_MSG(worst == 0.0, "flat road changed by %g m", worst);

    /* 2. a 4 mm plank from x = 0.8 to 1.2 m: the disc resting on the ground and touching the
          plank's corner fills the foot with its lower arc, at distance s before the edge
          R - sqrt(R^2 - (r - s)^2) for s < r = sqrt(2 R h - h^2) = 48.8 mm; the top (convex
          corners) unchanged */
    const double h = 4e-3, xe = 0.8, xt = 1.2;
    for (int k = 0; k < n; ++k) z[k] = (k * dx >= xe && k * dx <= xt) ? h : 0.0;
    rt_profile_closing(z, n, dx, R, 0.0, c);
    double worst_ramp = 0, worst_top = 0, worst_below = 0;
    const double reach = sqrt(2 * R * h - h * h);
    for (int k = 0; k < n; ++k) {
        const double x = k * dx, s = xe - x;
        worst_below = fmax(worst_below, z[k] - c[k]);
        if (s > 0 && s < reach - 2 * dx)
            worst_ramp = fmax(worst_ramp, fabs(c[k] - (R - sqrt(R * R - (reach - s) * (reach - s)))));
        if (s > reach + 2 * dx && x < xe) worst_ramp = fmax(worst_ramp, fabs(c[k]));
        if (x > xe + dx && x < xt - dx) worst_top = fmax(worst_top, fabs(c[k] - h));
    }
    /* the sampled edge sits within dx of xe: a ramp error up to the slope there (h / r ~ 0.08)
       times dx, 1e-5 m */
    CHECK_MSG(worst_ramp < 2e-5, "ramp off its closed form by %g m", worst_ramp);
    CHECK_MSG(worst_top == 0.0, "the plank's top changed by %g m", worst_top);
    CHECK_MSG(worst_below <= 0.0, "closing below the road by %g m", worst_below);
    printf("closing of a 4 mm plank with R = 0.3 m: ramp %.1f mm long, off its closed form by %.1e m\n", reach * 1e3,
           worst_ramp);

    /* 3. a 20 mm wide, 10 mm deep crack: the disc reaches R - sqrt(R^2 - 0.01^2) = 0.17 mm down;
          an outline with a 0.1 m flat bridges it at the surface */
    for (int k = 0; k < n; ++k) z[k] = fabs(k * dx - 1.0) < 0.01 ? -0.01 : 0.0;
    rt_profile_closing(z, n, dx, R, 0.0, c);
    const double sag = R - sqrt(R * R - 0.01 * 0.01);
    const int kc = (int)lround(1.0 / dx);
    CHECK_MSG(fabs(c[kc] + sag) < 1e-6, "crack bottom %g, want %g", c[kc], -sag);
    rt_profile_closing(z, n, dx, R, 0.1, c);
    CHECK_MSG(fabs(c[kc]) < 1e-12, "crack under a flat outline at %g m", c[kc]);

    /* 4. the golden-tyre grid: touched cells their mean, bridged between along a row, the rest
          from the rows across, columns nothing reached held along the rows */
    rt_envelope E;
    CHECK(rt_envelope_init(&E, 11, 3, 0.0, -0.01, 0.01, 0.01, &e) == ROTYRE_OK);
    const double pts[] = {0.02, -0.01, 1e-3, 10, 0.02, -0.01, 3e-3, 10, /* mean 2 mm at (2, 0) */
                          0.08, -0.01, 5e-3, 10, 0.05, -0.01, 9e-3, 0.1 /* below fn_min: ignored */,
                          0.05, 0.01, 1e-3, 10};
    rt_envelope_add(&E, pts, 5, 0.5);
    double zz[33];
    CHECK(rt_envelope_heights(&E, 0.1, zz, &e) == 3);
    CHECK_NEAR(zz[2], 2e-3, 1e-15);
    CHECK_NEAR(zz[0], 2e-3, 1e-15);                  /* held before the first */
    CHECK_NEAR(zz[5], 2e-3 + 3e-3 * 3 / 6, 1e-15);   /* bridged between 2 and 8 */
    CHECK_NEAR(zz[10], 5e-3, 1e-15);                 /* held after the last */
    CHECK_NEAR(zz[22 + 5], 1e-3, 1e-15);             /* row 2: its touch */
    CHECK_NEAR(zz[11 + 5], 0.5 * (zz[5] + 1e-3), 1e-15); /* row 1: between rows 0 and 2 */
    CHECK_NEAR(zz[11 + 4], zz[4], 1e-15);            /* only row 0 known in column 4: held across */
    CHECK_NEAR(zz[22 + 0], 2e-3, 1e-15);             /* row 2 before: from row 0, not its one touch */
    /* a gap longer than bridge_max is not bridged along the row: 6 cells > 0.05 m */
    CHECK(rt_envelope_heights(&E, 0.05, zz, &e) == 3);
    CHECK_NEAR(zz[5], 1e-3, 1e-15);                  /* row 0 at 5: from row 2's touch */
    rt_envelope_free(&E);
    /* a lane the elements seldom landed in (touched only on a plank's top) takes the lanes
       beside before and after the plank, not its top height held to the ends */
    CHECK(rt_envelope_init(&E, 40, 3, 0.0, -0.01, 0.01, 0.01, &e) == ROTYRE_OK);
    for (int i = 0; i < 40; ++i)
        for (int j = 0; j < 3; j += 2) {
            const double p[4] = {0.01 * i, -0.01 + 0.01 * j, (i >= 15 && i < 25) ? 4e-3 : 0.0, 10};
            rt_envelope_add(&E, p, 1, 0.5);
        }
    for (int i = 18; i < 22; ++i) {
        const double p[4] = {0.01 * i, 0.0, 4e-3, 10};
        rt_envelope_add(&E, p, 1, 0.5);
    }
    double zp[120];
    CHECK(rt_envelope_heights(&E, 0.1, zp, &e) == 84);
    CHECK_MSG(fabs(zp[40 + 2]) < 1e-15 && fabs(zp[40 + 35]) < 1e-15, "sparse lane before/after the plank: %g, %g",
              zp[40 + 2], zp[40 + 35]);
    CHECK_NEAR(zp[40 + 16], 4e-3, 1e-15);
    rt_envelope_free(&E);
    CHECK(rt_envelope_init(&E, 11, 1, 0.0, 0.0, 0.01, 0.01, &e) == ROTYRE_OK);
    CHECK(rt_envelope_heights(&E, 0.0, zz, &e) == ROTYRE_E_STATE); /* nothing touched: an error */
    rt_envelope_free(&E);
    free(z), free(c);
    return check_failures ? 1 : 0;
}
