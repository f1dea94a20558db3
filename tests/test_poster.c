/*
 * The poster rig moves the tyre (regression: the road's ground body was once ignored).
 * Coarse mesh of the default tyre (interface test, not converged), standing at 4000 N,
 * fixed axle, ground body moving z = 1 mm sin(2 pi 20 t): far below the first vertical
 * mode, so Fz - Fz(0) follows k z with k the static vertical stiffness (within 25 %; the
 * dynamic stiffness is a little above the static one), and the samples report the ground
 * motion.
 */
#include <math.h>
#include <string.h>

#include "check.h"
#include "rotyre/rotyre.h"
#include "test_mesh.h"

#define NMAX 256
typedef struct series {
    int n;
    double t[NMAX], fz[NMAX], z[NMAX];
} series;

static int on_sample(void *user, const rotyre_sample *s)
{
    series *q = user;
    if (q->n < NMAX) q->t[q->n] = s->t, q->fz[q->n] = s->F[2], q->z[q->n] = s->ground_z, q->n++;
    return 0;
}

int main(int argc, char **argv)
{
    CHECK(argc >= 2);
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK(rotyre_tyre_load(t, argv[1]) >= 0);
    CHECK(test_set_coarse_mesh(t) == ROTYRE_OK);
    rotyre_static_opts so = {4000.0, 0.0, 0.0, 0, 0};
    rotyre_static_result sr;
    CHECK_MSG(rotyre_static_run(t, NULL, &so, &sr) == ROTYRE_OK, "%s", rotyre_last_error(t));
    const double k = sr.vertical_stiffness;
    rotyre_road *road = rotyre_road_new();
    CHECK(rotyre_road_ground_sine(road, 1e-3, 20.0, 0.0) == ROTYRE_OK);
    rotyre_roll_opts o = {0};
    o.load = 4000, o.duration = 0.05, o.rate = 2000, o.free_rim = 1;
    static series q;
    CHECK_MSG(rotyre_roll_run(t, road, &o, on_sample, &q, NULL) == ROTYRE_OK, "%s", rotyre_last_error(t));
    double zmax = 0, err = 0, swing = 0;
    for (int i = 0; i < q.n; ++i) {
        zmax = fmax(zmax, fabs(q.z[i]));
        const double dF = q.fz[i] - q.fz[0];
        swing = fmax(swing, fabs(dF));
        err = fmax(err, fabs(dF - k * q.z[i]));
    }
    fprintf(stderr, "k %.1f N/mm, ground peak %.3f mm, Fz swing %.1f N, max |dFz - k z| %.1f N\n", k * 1e-3, zmax * 1e3,
            swing, err);
    CHECK_NEAR(zmax, 1e-3, 1e-5);
    CHECK_MSG(swing > 0.5 * k * 1e-3, "Fz swing %.1f N for a 1 mm ground motion (k %.0f N/m)", swing, k);
    CHECK_MSG(err < 0.25 * k * 1e-3, "Fz does not follow k z: %.1f N off", err);
    rotyre_road_free(road);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
