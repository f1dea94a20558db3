/*
 * The rubber matrix's Maxwell branches (docs/theory.md §5c):
 * (1) the rubber part of the laminate, Er dA/dEr: all of A, B, D for a stack of rubber only;
 *     without the cords' axial stiffness in the crown (A11 - Ar11 against the belts' and cap's
 *     k c^4, the rest being the Poisson and Halpin-Tsai terms of the plies);
 * (2) the branch forces are minus the gradient of the branch energy (central differences,
 *     random deformation and random branch states);
 * (3) objectivity: a rigid rotation of the deformed tyre changes no force magnitude and no rate;
 *     relaxed branches carry no stress;
 * (4) the energy a branch dissipates per cycle of a small harmonic deformation of amplitude a at
 *     angular frequency w is pi a^2 g w tau / (1 + (w tau)^2) (phi.Kr.phi), Kr the rubber part's
 *     stiffness (integrated with RK4 to steady oscillation) - the loss of a standard linear solid;
 * (5) the rubber's loss factor (w tau_v + sum_k g_k x_k / (1 + x_k^2)) over
 *     1 + sum_k g_k x_k^2 / (1 + x_k^2), x_k = w tau_k, tau_v the Kelvin-Voigt time that acts on
 *     the rubber part with branches, of the set docs/tir-format.md gives stays within a factor 2
 *     over 5-500 Hz (issue 23); the shipped tyre does not use it yet (docs/theory.md §5c).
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

static double rel9(const double *a, const double *b)
{
    double d = 0, s = 0;
    for (int k = 0; k < 9; ++k) d = fmax(d, fabs(a[k] - b[k])), s = fmax(s, fabs(b[k]));
    return d / s;
}

static void check_laminate(const rotyre_tyre *t)
{
    rt_tyre_params p = t->p;
    rt_laminate L;
    /* (1a) rubber only: the sidewall with its plies taken out of it */
    for (int i = 0; i < p.nplies; ++i) p.ply[i].zone_mask &= ~(1u << RT_ZONE_SIDEWALL);
    rt_laminate_build(&p, RT_ZONE_SIDEWALL, &L);
    CHECK(L.ncords == 0);
    /* B of a symmetric rubber stack is 0: its difference against the scale A h */
    double bs = 0, eb = 0;
    for (int k = 0; k < 9; ++k) bs = fmax(bs, fabs(L.A[k]) * L.thickness), eb = fmax(eb, fabs(L.Br[k] - L.B[k]));
    eb /= bs;
    const double ea = rel9(L.Ar, L.A), ed = rel9(L.Dr, L.D);
    fprintf(stderr, "rubber-only stack: |Ar - A| %.2e, |Br - B| %.2e, |Dr - D| %.2e (relative)\n", ea, eb, ed);
    /* central differences of a function linear in Er: round-off only (1e-16 / 1e-4 step) */
    CHECK_MSG(ea < 1e-9 && eb < 1e-9 && ed < 1e-9, "rubber part of a rubber stack: %.3g %.3g %.3g", ea, eb, ed);
    /* (1b) the crown: A11 - Ar11 is the cords' axial stiffness sum k c^4 (to the plies' Poisson and
     * Halpin-Tsai terms, which scale with Er / Ec) */
    p = t->p;
    rt_laminate_build(&p, RT_ZONE_CROWN, &L);
    double kc4 = 0;
    for (int l = 0; l < L.ncords; ++l) kc4 += L.cord[l].k * L.cord[l].c2 * L.cord[l].c2;
    const double cord11 = L.A[0] - L.Ar[0];
    fprintf(stderr, "crown: A11 %.4g, Ar11 %.4g, A11 - Ar11 %.4g against sum k c^4 %.4g N/m (%+.2e); Ar22 %.4g, A22 %.4g\n",
            L.A[0], L.Ar[0], cord11, kc4, cord11 / kc4 - 1, L.Ar[4], L.A[4]);
    CHECK_MSG(fabs(cord11 / kc4 - 1) < 1e-3, "crown cord stiffness %.4g against %.4g", cord11, kc4);
    CHECK(L.Ar[0] > 0 && L.Ar[0] < 0.02 * L.A[0]);
    double chol[9];
    memcpy(chol, L.Ar, sizeof chol);
    const double d1 = chol[0], d2 = chol[4] - chol[1] * chol[1] / chol[0];
    CHECK_MSG(d1 > 0 && d2 > 0, "crown Ar not positive definite");
}

static double branch_energy(rt_model *md, const double *x, const double *qm, const double *qb)
{
    const rt_mesh *m = &md->mesh;
    return shell_rubber_maxwell_forces(m, x, qm, qb, NULL, NULL, NULL);
}

int main(void)
{
    rotyre_tyre *t = rotyre_tyre_new();
    if (rotyre_tyre_load(t, "../data/tyres/205_55R16.tir") < 0) {
        fprintf(stderr, "%s\n", rotyre_last_error(t));
        return 1;
    }
    rt_err e = {{0}};
    check_laminate(t);

    rt_tyre_params p = t->p;
    p.nc = 24; /* a coarse grid keeps the central differences short; the routines are the same */
    p.rubber_relaxation_time[0] = 0.016, p.rubber_relaxation_ratio[0] = 0.3;
    p.rubber_relaxation_time[1] = 6.4e-4, p.rubber_relaxation_ratio[1] = 0.5;
    rt_cross_section cs;
    rt_tyre_derived d;
    CHECK(rt_tyre_derive(&p, &cs, &d, &e) == 0);
    rt_model md;
    CHECK_MSG(rt_model_init(&md, &p, &cs, &e) == 0, "%s", e.msg);
    const rt_mesh *m = &md.mesh;
    CHECK(m->nmw == 2);
    const int N = 3 * m->nall, K = m->nmw;
    const int nqm = 3 * K * m->ncells, nqb = 3 * K * m->nbend;
    CHECK(md.off_zb - md.off_mw == nqm + nqb);
    double *x = malloc((size_t)N * sizeof *x), *f = calloc((size_t)N, sizeof *f), *f2 = calloc((size_t)N, sizeof *f2);
    double *qm = malloc((size_t)nqm * sizeof *qm), *qb = malloc((size_t)nqb * sizeof *qb);
    double *rm = malloc((size_t)nqm * sizeof *rm), *rb = malloc((size_t)nqb * sizeof *rb);
    double *rm2 = malloc((size_t)nqm * sizeof *rm2), *rb2 = malloc((size_t)nqb * sizeof *rb2);
    unsigned seed = 777;
    for (int k = 0; k < N; ++k) x[k] = m->X[k] + 2e-3 * urand(&seed);
    for (int k = 0; k < nqm; ++k) qm[k] = 1e-2 * urand(&seed);
    for (int k = 0; k < nqb; ++k) qb[k] = 1.0 * urand(&seed);

    /* (2) gradient */
    shell_rubber_maxwell_forces(m, x, qm, qb, f, rm, rb);
    double fs = 0, worst = 0;
    for (int k = 0; k < N; ++k) fs = fmax(fs, fabs(f[k]));
    for (int k = 0; k < N; k += 5) {
        const double h = 1e-7, x0 = x[k];
        x[k] = x0 + h;
        const double Ep = branch_energy(&md, x, qm, qb);
        x[k] = x0 - h;
        const double Em = branch_energy(&md, x, qm, qb);
        x[k] = x0;
        worst = fmax(worst, fabs(f[k] + (Ep - Em) / (2 * h)) / fs);
    }
    fprintf(stderr, "branch forces against -dW/dx: %.2e of the largest force (%.3g N)\n", worst, fs);
    CHECK_MSG(worst < 1e-6, "branch forces vs -dW/dx: %.3g", worst);

    /* (3) objectivity: rotate by 0.7 rad about an oblique axis and translate */
    {
        const double ax[3] = {0.3 / sqrt(0.34), 0.5 / sqrt(0.34), 0.0}, th = 0.7, c = cos(th), s = sin(th);
        double R[9];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                R[3 * i + j] = (i == j ? c : 0) + (1 - c) * ax[i] * ax[j];
        R[1] -= s * ax[2], R[2] += s * ax[1], R[3] += s * ax[2], R[5] -= s * ax[0], R[6] -= s * ax[1], R[7] += s * ax[0];
        double *xr = malloc((size_t)N * sizeof *xr);
        for (int n = 0; n < m->nall; ++n)
            for (int i = 0; i < 3; ++i)
                xr[3 * n + i] = 0.1 * (i + 1) + R[3 * i] * x[3 * n] + R[3 * i + 1] * x[3 * n + 1] + R[3 * i + 2] * x[3 * n + 2];
        shell_rubber_maxwell_forces(m, xr, qm, qb, f2, rm2, rb2);
        double df = 0, dr = 0, rs = 0;
        for (int n = 0; n < m->nall; ++n) {
            const double *a = &f[3 * n], *b = &f2[3 * n];
            df = fmax(df, fabs(sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) - sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2])));
        }
        for (int k = 0; k < nqm; ++k) dr = fmax(dr, fabs(rm[k] - rm2[k])), rs = fmax(rs, fabs(rm[k]));
        for (int k = 0; k < nqb; ++k) dr = fmax(dr, fabs(rb[k] - rb2[k]) * 1e-2), rs = fmax(rs, fabs(rb[k]) * 1e-2);
        fprintf(stderr, "rigid motion: force magnitudes change %.2e of %.3g N, rates %.2e of %.3g\n", df, fs, dr, rs);
        CHECK_MSG(df < 1e-9 * fs && dr < 1e-9 * rs, "objectivity: %.3g %.3g", df / fs, dr / rs);
        free(xr);
    }
    /* relaxed: no stress, no rate */
    shell_rubber_maxwell_relax(m, x, qm, qb);
    memset(f, 0, (size_t)N * sizeof *f);
    shell_rubber_maxwell_forces(m, x, qm, qb, f, rm, rb);
    double fz = 0, rz = 0;
    for (int k = 0; k < N; ++k) fz = fmax(fz, fabs(f[k]));
    for (int k = 0; k < nqm; ++k) rz = fmax(rz, fabs(rm[k]));
    for (int k = 0; k < nqb; ++k) rz = fmax(rz, fabs(rb[k]));
    CHECK_MSG(fz == 0.0 && rz == 0.0, "relaxed branches: force %.3g, rate %.3g", fz, rz);

    /* (4) dissipation per cycle of x = X + a sin(w t) phi, each branch alone (the other's ratio 0) */
    {
        double *phi = malloc((size_t)N * sizeof *phi), *xt = malloc((size_t)N * sizeof *xt);
        for (int n = 0; n < m->nall; ++n) {
            /* a smooth radial-lateral wave over the grid (beads and ghosts included: the routine
             * sees all nodes alike) */
            const double *X = &m->X[3 * n];
            const double th = atan2(X[0], X[2]);
            phi[3 * n] = sin(3 * th) * X[0] / 0.3, phi[3 * n + 1] = 0.5 * cos(2 * th) * X[1] / 0.1,
                    phi[3 * n + 2] = cos(3 * th) * X[2] / 0.3;
        }
        const double a = 1e-6;
        /* phi.Kr.phi: the second difference of the branch energy in a with the states held at 0 */
        memset(qm, 0, (size_t)nqm * sizeof *qm), memset(qb, 0, (size_t)nqb * sizeof *qb);
        const double gsave[2] = {md.mesh.mw_g[0], md.mesh.mw_g[1]};
        for (int br = 0; br < 2; ++br) {
            md.mesh.mw_g[0] = br == 0 ? gsave[0] : 0.0, md.mesh.mw_g[1] = br == 1 ? gsave[1] : 0.0;
            const double g = gsave[br], tau = md.mesh.mw_tau[br];
            double Wp, Wm, W0;
            for (int k = 0; k < N; ++k) xt[k] = m->X[k] + a * phi[k];
            Wp = branch_energy(&md, xt, qm, qb);
            for (int k = 0; k < N; ++k) xt[k] = m->X[k] - a * phi[k];
            Wm = branch_energy(&md, xt, qm, qb);
            W0 = branch_energy(&md, m->X, qm, qb);
            const double Kphi = (Wp + Wm - 2 * W0) / (a * a); /* g phi.Kr.phi */
            const double w = 1.0 / tau; /* the loss peak: w tau = 1 */
            const double T = 2 * M_PI / w;
            const int steps = 400, periods = 12;
            const double dt = T / steps;
            /* RK4 on the states; the work done on the branches from the power of the imposed
             * motion, -f.xdot, by the trapezoid rule over the last period (exponentially accurate
             * for a smooth periodic integrand) */
            memset(qm, 0, (size_t)nqm * sizeof *qm), memset(qb, 0, (size_t)nqb * sizeof *qb);
            double *k1m = malloc((size_t)nqm * sizeof(double) * 5), *k1b = malloc((size_t)nqb * sizeof(double) * 5);
            double *k2m = k1m + nqm, *k3m = k2m + nqm, *k4m = k3m + nqm, *tm = k4m + nqm;
            double *k2b = k1b + nqb, *k3b = k2b + nqb, *k4b = k3b + nqb, *tb = k4b + nqb;
            double *km[4] = {k1m, k2m, k3m, k4m}, *kb[4] = {k1b, k2b, k3b, k4b};
            const double cdt[4] = {0, 0.5, 0.5, 1.0};
            double work = 0;
            for (int st = 0; st < steps * periods; ++st) {
                const double t0 = st * dt;
                for (int stage = 0; stage < 4; ++stage) {
                    const double ts = t0 + cdt[stage] * dt;
                    for (int k = 0; k < nqm; ++k) tm[k] = qm[k] + (stage ? cdt[stage] * dt * km[stage - 1][k] : 0);
                    for (int k = 0; k < nqb; ++k) tb[k] = qb[k] + (stage ? cdt[stage] * dt * kb[stage - 1][k] : 0);
                    for (int k = 0; k < N; ++k) xt[k] = m->X[k] + a * sin(w * ts) * phi[k];
                    shell_rubber_maxwell_forces(m, xt, tm, tb, NULL, km[stage], kb[stage]);
                }
                for (int k = 0; k < nqm; ++k) qm[k] += dt / 6 * (k1m[k] + 2 * k2m[k] + 2 * k3m[k] + k4m[k]);
                for (int k = 0; k < nqb; ++k) qb[k] += dt / 6 * (k1b[k] + 2 * k2b[k] + 2 * k3b[k] + k4b[k]);
                if (st < steps * (periods - 1)) continue;
                const double t1 = t0 + dt;
                for (int k = 0; k < N; ++k) xt[k] = m->X[k] + a * sin(w * t1) * phi[k];
                memset(f, 0, (size_t)N * sizeof *f);
                shell_rubber_maxwell_forces(m, xt, qm, qb, f, NULL, NULL);
                double pw = 0;
                for (int k = 0; k < N; ++k) pw -= f[k] * a * w * cos(w * t1) * phi[k];
                work += dt * pw;
            }
            /* the work done on the branches over a steady cycle (stored energy returns to its value) */
            const double x1 = w * tau, expect = M_PI * a * a * (Kphi / g) * g * x1 / (1 + x1 * x1);
            fprintf(stderr, "branch %d (tau %.3g s, g %.2f): dissipated per cycle %.6e J, pi a^2 g Kr wt/(1+wt^2) %.6e J "
                            "(%+.2e)\n", br + 1, tau, g, work, expect, work / expect - 1);
            /* the Green strain's quadratic part is 1e-5 of the linear one at a = 1e-6 m; the start
             * transient has decayed to exp(-2 pi 11); RK4 at 400 steps a period: 1e-8 */
            CHECK_MSG(fabs(work / expect - 1) < 1e-4, "branch %d dissipation %.6e against %.6e", br + 1, work, expect);
            free(k1m), free(k1b);
        }
        md.mesh.mw_g[0] = gsave[0], md.mesh.mw_g[1] = gsave[1];
        free(phi), free(xt);
    }

    /* (5) the loss factor of the set docs/tir-format.md gives (and test_rubber_rolling rolls with)
     * over 5-500 Hz, by the formula that (4) checks branch by branch: two branches and the
     * Kelvin-Voigt time on the rubber part, whose loss is w tau_v over the relaxed modulus */
    {
        const double taus[2] = {1.0 / (2 * M_PI * 10.0), 1.0 / (2 * M_PI * 120.0)}, gs[2] = {0.5, 0.6}, tau_v = 1e-4;
        double lo = INFINITY, hi = 0;
        for (int q = 0; q <= 200; ++q) {
            const double fq = 5.0 * pow(100.0, q / 200.0), w = 2 * M_PI * fq;
            double loss = w * tau_v, store = 1.0;
            for (int k = 0; k < 2; ++k) {
                const double xk = w * taus[k];
                loss += gs[k] * xk / (1 + xk * xk), store += gs[k] * xk * xk / (1 + xk * xk);
            }
            lo = fmin(lo, loss / store), hi = fmax(hi, loss / store);
        }
        fprintf(stderr, "branches 10 Hz / 0.5, 120 Hz / 0.6, Kelvin-Voigt 1e-4 s: rubber loss factor %.3f - %.3f over 5-500 Hz "
                        "(ratio %.2f)\n",
                lo, hi, hi / lo);
        CHECK_MSG(lo > 0.1 && hi <= 2.0 * lo, "loss factor %.3g - %.3g over 5-500 Hz", lo, hi);
    }
    free(x), free(f), free(f2), free(qm), free(qb), free(rm), free(rb), free(rm2), free(rb2);
    rt_model_free(&md);
    rt_cross_section_free(&cs);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
