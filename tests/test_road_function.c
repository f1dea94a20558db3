/* Function roads (roads/road_function.c): heights from a caller's function, as the STI
 * plugin uses for a host's road routine. Gradients passed through exactly; differenced
 * heights within the central-difference bound h^2 max|z'''| / 6; failures reported, never
 * a crash; the old road kept when the set-up is refused. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "road.h"
#include "rotyre/rotyre.h"

/* z = A sin(kx x) cos(ky y) + 0.01 t: smooth, with known derivatives */
#define A 0.003
#define KX (2 * M_PI / 0.4)
#define KY (2 * M_PI / 1.5)

typedef struct probe {
    int give_gradient;
    long calls;
    double fail_x; /* heights at x > fail_x fail (INFINITY: none) */
} probe;

static int wave(void *user, double t, double x, double y, double *z, double grad[2], double *mu)
{
    probe *p = user;
    ++p->calls;
    if (x > p->fail_x) return -1;
    *z = A * sin(KX * x) * cos(KY * y) + 0.01 * t;
    *mu = 0.8;
    if (!p->give_gradient) return 0;
    grad[0] = A * KX * cos(KX * x) * cos(KY * y);
    grad[1] = -A * KY * sin(KX * x) * sin(KY * y);
    return 1;
}

static void test_gradient_given(void)
{
    rt_road *r = rt_road_new();
    probe p = {1, 0, INFINITY};
    CHECK(rotyre_road_set_height_function(r, wave, &p, 1e-3) == ROTYRE_OK);
    CHECK(rt_road_get_kind(r) == RT_ROAD_FUNCTION);
    rt_road_sample s;
    CHECK(rt_road_sample_at(r, 0.5, 0.13, -0.2, NULL, &s) == ROTYRE_OK);
    CHECK(p.calls == 1); /* one call when the function gives the gradient */
    CHECK(s.z == A * sin(KX * 0.13) * cos(KY * -0.2) + 0.005);
    CHECK(s.dzdx == A * KX * cos(KX * 0.13) * cos(KY * -0.2));
    CHECK(s.dzdy == -A * KY * sin(KX * 0.13) * sin(KY * -0.2));
    CHECK(s.mu == 0.8 && s.v[0] == 0.0 && s.v[1] == 0.0 && s.v[2] == 0.0);
    /* the placement of every road applies on top: offset and friction scale */
    rt_road_placement pl = {0.002, 0.0, 0.5};
    CHECK(rt_road_set_placement(r, &pl) == ROTYRE_OK);
    rt_road_sample s2;
    CHECK(rt_road_sample_at(r, 0.5, 0.13, -0.2, NULL, &s2) == ROTYRE_OK);
    CHECK(s2.z == s.z + 0.002 && s2.mu == 0.4);
    /* world contact through the fixed ground: the gap to the tangent plane */
    const double pt[3] = {0.13, -0.2, 0.05};
    rt_contact_sample c;
    CHECK(rt_road_contact(r, NULL, 0.5, pt, NULL, &c) == ROTYRE_OK);
    const double nz = 1.0 / sqrt(1.0 + s2.dzdx * s2.dzdx + s2.dzdy * s2.dzdy);
    CHECK_NEAR(c.gap, (0.05 - s2.z) * nz, 1e-15);
    char json[512];
    CHECK(rotyre_road_describe_json(r, json, sizeof json) > 0 && strstr(json, "FUNCTION") != NULL);
    rt_road_free(r);
}

static void test_gradient_differenced(void)
{
    rt_road *r = rt_road_new();
    probe p = {0, 0, INFINITY};
    const double h = 1e-3;
    CHECK(rotyre_road_set_height_function(r, wave, &p, h) == ROTYRE_OK);
    /* central difference error: h^2/6 |z'''| with |d3z/dx3| <= A KX^3, |d3z/dy3| <= A KY^3 */
    const double bx = h * h / 6 * A * KX * KX * KX, by = h * h / 6 * A * KY * KY * KY;
    double ex = 0, ey = 0;
    for (int i = 0; i < 200; ++i) {
        const double x = -0.3 + 0.0037 * i, y = 0.4 - 0.0041 * i;
        rt_road_sample s;
        CHECK(rt_road_sample_at(r, 0.0, x, y, NULL, &s) == ROTYRE_OK);
        ex = fmax(ex, fabs(s.dzdx - A * KX * cos(KX * x) * cos(KY * y)));
        ey = fmax(ey, fabs(s.dzdy + A * KY * sin(KX * x) * sin(KY * y)));
    }
    fprintf(stderr, "differenced gradient, h = 1 mm: max error %.3g (bound %.3g) in x, %.3g (bound %.3g) in y\n", ex,
            bx, ey, by);
    CHECK(ex <= bx * 1.001 + 1e-13 && ey <= by * 1.001 + 1e-13);
    CHECK(ex > 0.3 * bx); /* it is the difference quotient, not the exact slope */
    CHECK(p.calls == 200 * 5);
    rt_road_free(r);
}

static void test_failures(void)
{
    rt_road *r = rt_road_new();
    probe p = {0, 0, 1.0};
    /* refused set-ups keep the road as it was (flat) */
    CHECK(rotyre_road_set_height_function(r, NULL, &p, 1e-3) == ROTYRE_E_ARG);
    CHECK(rotyre_road_set_height_function(r, wave, &p, 0.0) == ROTYRE_E_ARG);
    CHECK(strstr(rotyre_last_error(r), "gradient step") != NULL);
    CHECK(rotyre_road_set_height_function(r, wave, &p, NAN) == ROTYRE_E_ARG);
    CHECK(rt_road_get_kind(r) == RT_ROAD_FLAT);
    CHECK(rotyre_road_set_height_function(r, wave, &p, 1e-3) == ROTYRE_OK);
    rt_road_sample s;
    CHECK(rt_road_sample_at(r, 0.0, 1.5, 0.0, NULL, &s) == ROTYRE_E_INPUT && isnan(s.z));
    /* the point itself fine, a difference point beyond the end: still undefined */
    CHECK(rt_road_sample_at(r, 0.0, 1.0 - 0.5e-3, 0.0, NULL, &s) == ROTYRE_E_INPUT && isnan(s.z));
    CHECK(rt_road_sample_at(r, 0.0, 0.9, 0.0, NULL, &s) == ROTYRE_OK && isfinite(s.z));
    double z, g[2], mu;
    CHECK(rotyre_road_eval(r, 2.0, 0.0, &z, g, &mu) == ROTYRE_E_INPUT);
    CHECK(strstr(rotyre_last_error(r), "height function failed at (2, 0)") != NULL);
    rt_road_free(r);
}

int main(void)
{
    test_gradient_given();
    test_gradient_differenced();
    test_failures();
    CHECK_DONE();
}
