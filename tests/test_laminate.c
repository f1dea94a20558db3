/*
 * The neutral-surface bending stiffness of a laminate, D* = D - B A^-1 B (core/laminate.c,
 * issue 23):
 *  (a) two isotropic layers of one Poisson ratio and different moduli and thicknesses (the
 *      crown's 1 mm of rubber inside and a stiffer outer layer): D* against the closed form,
 *      the parallel-axis sum about the modulus-weighted centroid, to 1e-12;
 *  (b) a three-layer orthotropic, rotated stack: D* does not depend on the reference plane the
 *      integrals A, B, D are taken about (B' = B - z0 A, D' = D - 2 z0 B + z0^2 A), to 1e-12;
 *      D - D* is positive semidefinite;
 *  (c) the shipped tyre's zones, as check-tyre prints them: the crown's D11 is 3.7 times its
 *      D*11 (27.2 against 7.4 N m, the figure issue 23 cites), and a symmetric stack has D* = D.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "laminate.h"
#include "rotyre/rotyre.h"
#include "tyre_internal.h"

/* A, B, D of layers [z_k, z_k+1] with lamina matrices Q (row-major 3x3 each) */
static void integrate(int n, const double *z, const double (*Q)[9], double A[9], double B[9], double D[9])
{
    memset(A, 0, 9 * sizeof *A), memset(B, 0, 9 * sizeof *B), memset(D, 0, 9 * sizeof *D);
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < 9; ++k) {
            const double a = z[i], b = z[i + 1];
            A[k] += Q[i][k] * (b - a);
            B[k] += Q[i][k] * (b * b - a * a) / 2;
            D[k] += Q[i][k] * (b * b * b - a * a * a) / 3;
        }
}

static void iso(double E, double nu, double Q[9])
{
    const double c = E / (1 - nu * nu);
    const double M[9] = {c, nu * c, 0, nu * c, c, 0, 0, 0, E / (2 * (1 + nu))};
    memcpy(Q, M, sizeof M);
}

static double maxabs(const double *a, int n)
{
    double m = 0;
    for (int k = 0; k < n; ++k) m = fmax(m, fabs(a[k]));
    return m;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_laminate SOURCE_DIR\n");
        return 2;
    }
    /* (a) two isotropic layers: 1 mm at 3.5 MPa inside, 4 mm at 200 MPa outside, nu 0.45 */
    {
        const double nu = 0.45, E[2] = {3.5e6, 2.0e8}, t[2] = {1e-3, 4e-3};
        const double z[3] = {-2.5e-3, -1.5e-3, 2.5e-3};
        double Q[2][9], A[9], B[9], D[9], Dn[9];
        iso(E[0], nu, Q[0]), iso(E[1], nu, Q[1]);
        integrate(2, z, (const double(*)[9])Q, A, B, D);
        CHECK(rt_laminate_neutral_bending(A, B, D, Dn) == 0);
        double zn = 0, w = 0;
        for (int i = 0; i < 2; ++i) zn += E[i] * t[i] * 0.5 * (z[i] + z[i + 1]), w += E[i] * t[i];
        zn /= w;
        double d11 = 0;
        for (int i = 0; i < 2; ++i) {
            const double zc = 0.5 * (z[i] + z[i + 1]) - zn;
            d11 += E[i] / (1 - nu * nu) * (t[i] * t[i] * t[i] / 12 + t[i] * zc * zc);
        }
        printf("(a) neutral surface %.4f mm above the mid-plane; D11 %.6g, D*11 %.6g N m, closed form %.6g\n", 1e3 * zn,
               D[0], Dn[0], d11);
        CHECK_MSG(fabs(Dn[0] - d11) <= 1e-12 * d11, "D*11 %.15g against %.15g", Dn[0], d11);
        CHECK_MSG(fabs(Dn[1] - nu * d11) <= 1e-12 * d11, "D*12 %.15g against %.15g", Dn[1], nu * d11);
        CHECK_MSG(fabs(Dn[4] - d11) <= 1e-12 * d11, "D*22 %.15g", Dn[4]);
        CHECK_MSG(fabs(Dn[8] - 0.5 * (1 - nu) * d11) <= 1e-12 * d11, "D*66 %.15g", Dn[8]);
        CHECK(D[0] > 1.1 * Dn[0]); /* the mid-plane D overstates it (x1.18 here) */
    }
    /* (b) an orthotropic rotated stack: independent of the reference plane */
    {
        const double z[4] = {-3e-3, -2e-3, 1e-3, 4e-3};
        const double Q[3][9] = {{4e6, 1.8e6, 0, 1.8e6, 4e6, 0, 0, 0, 1.1e6},
                                {9e9, 2e7, 3e8, 2e7, 6e7, 1e7, 3e8, 1e7, 4e7},
                                {5e8, 8e6, -2e7, 8e6, 2e7, 3e6, -2e7, 3e6, 9e6}};
        double A[9], B[9], D[9], Dn[9], zs[4], As[9], Bs[9], Ds[9], Dns[9];
        integrate(3, z, Q, A, B, D);
        CHECK(rt_laminate_neutral_bending(A, B, D, Dn) == 0);
        const double z0 = 1.7e-3; /* the same stack about a plane z0 above */
        for (int k = 0; k < 4; ++k) zs[k] = z[k] - z0;
        integrate(3, zs, Q, As, Bs, Ds);
        CHECK(rt_laminate_neutral_bending(As, Bs, Ds, Dns) == 0);
        double d = 0;
        for (int k = 0; k < 9; ++k) d = fmax(d, fabs(Dns[k] - Dn[k]));
        printf("(b) D* about two reference planes 1.7 mm apart: %.2e of its largest entry\n", d / maxabs(Dn, 9));
        CHECK_MSG(d <= 1e-12 * maxabs(Dn, 9), "%g", d / maxabs(Dn, 9));
        /* D - D* = B A^-1 B: symmetric positive semidefinite (its diagonal and 2x2 minors >= 0) */
        double P[9];
        for (int k = 0; k < 9; ++k) P[k] = D[k] - Dn[k];
        CHECK(P[0] >= 0 && P[4] >= 0 && P[8] >= 0 && P[0] * P[4] - P[1] * P[3] >= -1e-12 * P[0] * P[4]);
        CHECK(fabs(P[1] - P[3]) <= 1e-12 * maxabs(P, 9) && fabs(P[2] - P[6]) <= 1e-12 * maxabs(P, 9));
        /* a symmetric stack: B = 0, D* = D */
        const double zsym[4] = {-3e-3, -1e-3, 1e-3, 3e-3};
        const double Qs[3][9] = {{Q[0][0], Q[0][1], Q[0][2], Q[0][3], Q[0][4], Q[0][5], Q[0][6], Q[0][7], Q[0][8]},
                                 {Q[1][0], Q[1][1], Q[1][2], Q[1][3], Q[1][4], Q[1][5], Q[1][6], Q[1][7], Q[1][8]},
                                 {Q[0][0], Q[0][1], Q[0][2], Q[0][3], Q[0][4], Q[0][5], Q[0][6], Q[0][7], Q[0][8]}};
        integrate(3, zsym, Qs, A, B, D);
        CHECK(rt_laminate_neutral_bending(A, B, D, Dn) == 0);
        d = 0;
        for (int k = 0; k < 9; ++k) d = fmax(d, fabs(Dn[k] - D[k]));
        CHECK_MSG(d <= 1e-12 * maxabs(D, 9), "symmetric stack: D* - D %g", d / maxabs(D, 9));
        /* not positive definite A: -1 and Dn = D */
        const double Abad[9] = {1, 2, 0, 2, 1, 0, 0, 0, 1};
        CHECK(rt_laminate_neutral_bending(Abad, B, D, Dn) == -1 && Dn[0] == D[0]);
    }
    /* (c) the shipped tyre */
    {
        rotyre_tyre *t = rotyre_tyre_new();
        char path[4200];
        snprintf(path, sizeof path, "%s/data/tyres/205_55R16.tir", argv[1]);
        CHECK(t && rotyre_tyre_load(t, path) == 0);
        if (t) {
            const rt_laminate *crown = &t->d.lam[RT_ZONE_CROWN];
            printf("(c) shipped crown: D11 %.4g N m, D*11 %.4g N m (x%.2f); D22 %.4g, D*22 %.4g (x%.2f)\n", crown->D[0],
                   crown->Dn[0], crown->D[0] / crown->Dn[0], crown->D[4], crown->Dn[4], crown->D[4] / crown->Dn[4]);
            CHECK_MSG(crown->D[0] / crown->Dn[0] > 3.0 && crown->D[0] / crown->Dn[0] < 4.5, "crown D11 / D*11 %g",
                      crown->D[0] / crown->Dn[0]);
            for (int z = 0; z < RT_NZONES; ++z)
                for (int k = 0; k < 9; k += 4) /* the diagonal: 0 < D* <= D */
                    CHECK(t->d.lam[z].Dn[k] > 0 && t->d.lam[z].Dn[k] <= t->d.lam[z].D[k]);
        }
        rotyre_tyre_free(t);
    }
    return check_failures ? 1 : 0;
}
