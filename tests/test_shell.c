/*
 * Shell force routines: (1) forces are minus the gradient of the energy (membrane, bending,
 * pressure), checked by central differences on a randomly deformed inflated shape;
 * (2) objectivity: a rigid rotation and translation of a deformed tyre changes no internal
 * force magnitude; a rigidly spinning undeformed tyre has no viscous or elastic force. Both for
 * the shipped laminate law and for the A-B-D law (docs/theory.md §4.1).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model.h"
#include "shell.h"
#include "tyre_internal.h"

static double urand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xFFFFFF) / (double)0xFFFFFF * 2.0 - 1.0;
}

static double energy_all(rt_model *md, const double *x)
{
    const rt_mesh *m = &md->mesh;
    double *f = calloc((size_t)m->nall * 3, sizeof *f);
    const double o[3] = {0, 0, 0};
    double E = shell_laminate_forces(m, md->p, x, NULL, md->shell_work, f);
    E -= md->pressure * shell_pressure_forces(m, md->pressure, x, o, f);
    free(f);
    return E;
}

static void forces_all(rt_model *md, const double *x, const double *v, double *f)
{
    const rt_mesh *m = &md->mesh;
    const double o[3] = {0, 0, 0};
    memset(f, 0, (size_t)m->nall * 3 * sizeof *f);
    shell_laminate_forces(m, md->p, x, v, md->shell_work, f);
    shell_pressure_forces(m, md->pressure, x, o, f);
}

/* (1) and (2) for the shipped tyre's laminate law, or with the A-B-D law (abd) */
static void check_shell(const rotyre_tyre *t, int abd)
{
    /* a coarser grid keeps the central-difference sweep short; the routines are the same */
    rt_tyre_params p = t->p;
    p.nc = 24;
    p.membrane_bending_coupling = abd;
    rt_cross_section cs;
    rt_tyre_derived d;
    rt_err e = {{0}};
    CHECK(rt_tyre_derive(&p, &cs, &d, &e) == 0);
    rt_model md;
    CHECK_MSG(rt_model_init(&md, &p, &cs, &e) == 0, "%s", e.msg);
    const rt_mesh *m = &md.mesh;
    const int N = 3 * m->nall;
    double *x = malloc((size_t)N * sizeof *x), *f = malloc((size_t)N * sizeof *f), *v = calloc((size_t)N, sizeof *v);
    unsigned seed = 12345;
    /* deformed shape: 2 mm random perturbation of every node (incl. beads: the energy is a
     * function of all nodes), enough to put some cords into compression */
    for (int k = 0; k < N; ++k) x[k] = m->X[k] + 2e-3 * urand(&seed);

    /* (1) gradient check on a sample of coordinates */
    forces_all(&md, x, NULL, f);
    double maxrel = 0.0, fscale = 0.0;
    for (int k = 0; k < N; ++k) fscale = fmax(fscale, fabs(f[k]));
    for (int k = 0; k < N; k += 7) {
        const double h = 1e-7, x0 = x[k];
        x[k] = x0 + h;
        const double Ep = energy_all(&md, x);
        x[k] = x0 - h;
        const double Em = energy_all(&md, x);
        x[k] = x0;
        const double g = (Ep - Em) / (2 * h);
        /* central differences of an energy of ~1e2 J: truncation O(h^2 f''') and round-off
         * O(eps E / h) ~ 1e-7 N; compare to the largest force component */
        maxrel = fmax(maxrel, fabs(f[k] + g) / fscale);
    }
    CHECK_MSG(maxrel < 1e-6, "force vs -dE/dx: max relative error %.3g (force scale %.3g N)", maxrel, fscale);

    /* (2a) objectivity: rotate by an arbitrary rotation, translate */
    const double ax[3] = {0.3, -0.5, 0.81}, an = 1.234;
    double nrm = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
    const double u0 = ax[0] / nrm, u1 = ax[1] / nrm, u2 = ax[2] / nrm, c = cos(an), s = sin(an);
    const double R[9] = {c + u0 * u0 * (1 - c),      u0 * u1 * (1 - c) - u2 * s, u0 * u2 * (1 - c) + u1 * s,
                         u1 * u0 * (1 - c) + u2 * s, c + u1 * u1 * (1 - c),      u1 * u2 * (1 - c) - u0 * s,
                         u2 * u0 * (1 - c) - u1 * s, u2 * u1 * (1 - c) + u0 * s, c + u2 * u2 * (1 - c)};
    const double tr[3] = {1.5, -2.0, 0.7};
    double *xr = malloc((size_t)N * sizeof *xr), *fr = malloc((size_t)N * sizeof *fr);
    for (int k = 0; k < m->nall; ++k)
        for (int a = 0; a < 3; ++a)
            xr[3 * k + a] = R[3 * a] * x[3 * k] + R[3 * a + 1] * x[3 * k + 1] + R[3 * a + 2] * x[3 * k + 2] + tr[a];
    /* pressure needs the same origin relative to the body: use internal forces only here */
    memset(f, 0, (size_t)N * sizeof *f);
    memset(fr, 0, (size_t)N * sizeof *fr);
    shell_laminate_forces(m, &p, x, NULL, md.shell_work, f);
    shell_laminate_forces(m, &p, xr, NULL, md.shell_work, fr);
    double maxdiff = 0.0;
    for (int k = 0; k < m->nall; ++k) {
        const double a = sqrt(f[3 * k] * f[3 * k] + f[3 * k + 1] * f[3 * k + 1] + f[3 * k + 2] * f[3 * k + 2]);
        const double b = sqrt(fr[3 * k] * fr[3 * k] + fr[3 * k + 1] * fr[3 * k + 1] + fr[3 * k + 2] * fr[3 * k + 2]);
        maxdiff = fmax(maxdiff, fabs(a - b));
    }
    /* round-off: forces of 1e3 N from positions of O(1) m with cancellation ~1e4: 1e-8 N */
    CHECK_MSG(maxdiff < 1e-7 * fscale, "rigid motion changed |f| by %.3g N (scale %.3g)", maxdiff, fscale);
    /* internal forces are in equilibrium: zero resultant and moment */
    double F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
    for (int k = 0; k < m->nall; ++k) {
        const double *xx = &x[3 * k], *ff = &f[3 * k];
        for (int a = 0; a < 3; ++a) F[a] += ff[a];
        M[0] += xx[1] * ff[2] - xx[2] * ff[1], M[1] += xx[2] * ff[0] - xx[0] * ff[2], M[2] += xx[0] * ff[1] - xx[1] * ff[0];
    }
    CHECK_MSG(fabs(F[0]) + fabs(F[1]) + fabs(F[2]) < 1e-9 * fscale * m->nall, "resultant %g %g %g", F[0], F[1], F[2]);
    CHECK_MSG(fabs(M[0]) + fabs(M[1]) + fabs(M[2]) < 1e-9 * fscale * m->nall, "moment %g %g %g", M[0], M[1], M[2]);
    /* pressure: closed cavity, so its nodal forces have zero resultant and moment too */
    memset(f, 0, (size_t)N * sizeof *f);
    const double o[3] = {0.1, 0.2, -0.3};
    const double V = shell_pressure_forces(m, 2.5e5, x, o, f);
    double Fp[3] = {0, 0, 0}, Mp[3] = {0, 0, 0}, fpmax = 0;
    for (int k = 0; k < m->nall; ++k) {
        const double *xx = &x[3 * k], *ff = &f[3 * k];
        for (int a = 0; a < 3; ++a) Fp[a] += ff[a], fpmax = fmax(fpmax, fabs(ff[a]));
        Mp[0] += xx[1] * ff[2] - xx[2] * ff[1], Mp[1] += xx[2] * ff[0] - xx[0] * ff[2], Mp[2] += xx[0] * ff[1] - xx[1] * ff[0];
    }
    CHECK_MSG(fabs(Fp[0]) + fabs(Fp[1]) + fabs(Fp[2]) < 1e-10 * fpmax * m->nall, "pressure resultant %g %g %g", Fp[0], Fp[1], Fp[2]);
    CHECK_MSG(fabs(Mp[0]) + fabs(Mp[1]) + fabs(Mp[2]) < 1e-10 * fpmax * m->nall, "pressure moment %g %g %g", Mp[0], Mp[1], Mp[2]);
    /* cavity volume of a 205/55 R16 is about 0.025-0.035 m^3 */
    CHECK_MSG(V > 0.02 && V < 0.04, "cavity volume %g m^3", V);

    /* (2b) a rigidly spinning undeformed tyre: velocities omega x r give no force at all */
    const double w[3] = {0.0, 100.0, 0.0};
    for (int k = 0; k < m->nall; ++k) {
        const double *X = &m->X[3 * k];
        v[3 * k] = w[1] * X[2] - w[2] * X[1];
        v[3 * k + 1] = w[2] * X[0] - w[0] * X[2];
        v[3 * k + 2] = w[0] * X[1] - w[1] * X[0];
    }
    memset(f, 0, (size_t)N * sizeof *f);
    shell_laminate_forces(m, &p, m->X, v, md.shell_work, f);
    double fmaxs = 0;
    for (int k = 0; k < N; ++k) fmaxs = fmax(fmaxs, fabs(f[k]));
    CHECK_MSG(fmaxs < 1e-6, "rigid spin of the reference shape gives forces up to %g N", fmaxs);
    /* and spinning a deformed tyre rigidly changes nothing compared with it at rest */
    memset(f, 0, (size_t)N * sizeof *f);
    memset(fr, 0, (size_t)N * sizeof *fr);
    for (int k = 0; k < m->nall; ++k) {
        const double *X = &x[3 * k];
        v[3 * k] = w[1] * X[2] - w[2] * X[1];
        v[3 * k + 1] = w[2] * X[0] - w[0] * X[2];
        v[3 * k + 2] = w[0] * X[1] - w[1] * X[0];
    }
    shell_laminate_forces(m, &p, x, v, md.shell_work, f);
    shell_laminate_forces(m, &p, x, NULL, md.shell_work, fr);
    double dd = 0;
    for (int k = 0; k < N; ++k) dd = fmax(dd, fabs(f[k] - fr[k]));
    CHECK_MSG(dd < 1e-7 * fscale, "rigid spin of a deformed tyre changed forces by %g N", dd);

    free(x), free(f), free(v), free(xr), free(fr);
    rt_model_free(&md);
    rt_cross_section_free(&cs);
}

int main(void)
{
    rotyre_tyre *t = rotyre_tyre_new();
    if (rotyre_tyre_load(t, "../data/tyres/205_55R16.tir") < 0) {
        fprintf(stderr, "%s\n", rotyre_last_error(t));
        return 1;
    }
    check_shell(t, 0);
    check_shell(t, 1);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
