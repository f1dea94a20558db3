/* Classical lamination theory for the cord-rubber plies of one zone. */
#include "laminate.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

void rt_ply_lamina(const rt_ply *ply, double Er, double nur, double Q[4])
{
    const double Vf = ply->cord_volume_fraction, Ec = ply->cord_modulus;
    const double Gr = Er / (2.0 * (1.0 + nur));
    const double Gc = Ec / (2.0 * (1.0 + 0.3));
    /* rule of mixtures along the cords; Halpin-Tsai across them (xi = 2 for E2, 1 for G12) */
    const double E1 = Vf * Ec + (1.0 - Vf) * Er;
    const double etaE = (Ec / Er - 1.0) / (Ec / Er + 2.0);
    const double E2 = Er * (1.0 + 2.0 * etaE * Vf) / (1.0 - etaE * Vf);
    const double etaG = (Gc / Gr - 1.0) / (Gc / Gr + 1.0);
    const double G12 = Gr * (1.0 + etaG * Vf) / (1.0 - etaG * Vf);
    const double nu12 = Vf * 0.3 + (1.0 - Vf) * nur;
    const double nu21 = nu12 * E2 / E1;
    const double den = 1.0 - nu12 * nu21;
    Q[0] = E1 / den;
    Q[1] = E2 / den;
    Q[2] = nu12 * E2 / den;
    Q[3] = G12;
}

/* Q-bar of a lamina rotated by angle th (from axis 1), row-major 3x3. */
static void rotated(const double Q[4], double th, double Qb[9])
{
    const double c = cos(th), s = sin(th);
    const double c2 = c * c, s2 = s * s, c4 = c2 * c2, s4 = s2 * s2, cs = c * s;
    const double Q11 = Q[0], Q22 = Q[1], Q12 = Q[2], Q66 = Q[3];
    const double b11 = Q11 * c4 + 2 * (Q12 + 2 * Q66) * s2 * c2 + Q22 * s4;
    const double b22 = Q11 * s4 + 2 * (Q12 + 2 * Q66) * s2 * c2 + Q22 * c4;
    const double b12 = (Q11 + Q22 - 4 * Q66) * s2 * c2 + Q12 * (s4 + c4);
    const double b66 = (Q11 + Q22 - 2 * Q12 - 2 * Q66) * s2 * c2 + Q66 * (s4 + c4);
    const double b16 = (Q11 - Q12 - 2 * Q66) * cs * c2 + (Q12 - Q22 + 2 * Q66) * cs * s2;
    const double b26 = (Q11 - Q12 - 2 * Q66) * cs * s2 + (Q12 - Q22 + 2 * Q66) * cs * c2;
    double M[9] = {b11, b12, b16, b12, b22, b26, b16, b26, b66};
    memcpy(Qb, M, sizeof M);
}

typedef struct layer {
    double t, rho;
    double Qb[9];
} layer;

/* the stack of zone z with rubber modulus Er */
static void stack(const rt_tyre_params *p, rt_zone z, double Er, rt_laminate *lam)
{
    memset(lam, 0, sizeof *lam);
    layer L[RT_MAX_PLIES + 2];
    int n = 0;
    const double nur = p->rubber_poisson;
    const double Qr[4] = {Er / (1 - nur * nur), Er / (1 - nur * nur), nur * Er / (1 - nur * nur),
                          Er / (2 * (1 + nur))};
    if (p->zone[z].inner_thickness > 0) {
        L[n].t = p->zone[z].inner_thickness;
        L[n].rho = p->rubber_density;
        rotated(Qr, 0.0, L[n].Qb);
        ++n;
    }
    for (int i = 0; i < p->nplies; ++i) {
        const rt_ply *ply = &p->ply[i];
        if (!(ply->zone_mask & (1u << z))) continue;
        double Q[4];
        rt_ply_lamina(ply, Er, nur, Q);
        L[n].t = ply->thickness;
        L[n].rho = ply->cord_volume_fraction * ply->cord_density + (1 - ply->cord_volume_fraction) * p->rubber_density;
        rotated(Q, ply->cord_angle, L[n].Qb);
        ++n;
        rt_cord_layer *c = &lam->cord[lam->ncords++];
        const double cc = cos(ply->cord_angle), ss = sin(ply->cord_angle);
        c->k = ply->thickness * ply->cord_volume_fraction * ply->cord_modulus;
        c->c2 = cc * cc;
        c->s2 = ss * ss;
        c->cs = cc * ss;
        c->soft = 1.0 - ply->cord_compression_ratio;
        c->z = 0;
        for (int k = 0; k < n - 1; ++k) c->z += L[k].t;
        c->z += 0.5 * ply->thickness; /* from the inner surface; shifted to the mid-plane below */
    }
    if (p->zone[z].outer_thickness > 0) {
        L[n].t = p->zone[z].outer_thickness;
        L[n].rho = p->rubber_density;
        rotated(Qr, 0.0, L[n].Qb);
        ++n;
    }
    double h = 0;
    for (int i = 0; i < n; ++i) h += L[i].t;
    lam->thickness = h;
    for (int l = 0; l < lam->ncords; ++l) lam->cord[l].z -= 0.5 * h;
    double zb = -0.5 * h;
    for (int i = 0; i < n; ++i) {
        const double zt = zb + L[i].t;
        for (int k = 0; k < 9; ++k) {
            lam->A[k] += L[i].Qb[k] * (zt - zb);
            lam->B[k] += L[i].Qb[k] * (zt * zt - zb * zb) / 2.0;
            lam->D[k] += L[i].Qb[k] * (zt * zt * zt - zb * zb * zb) / 3.0;
        }
        lam->mass_per_area += L[i].rho * L[i].t;
        zb = zt;
    }
}

void rt_laminate_build(const rt_tyre_params *p, rt_zone z, rt_laminate *lam)
{
    const double Er = p->rubber_modulus, h = 1e-4;
    rt_laminate up, dn;
    stack(p, z, Er * (1 + h), &up);
    stack(p, z, Er * (1 - h), &dn);
    stack(p, z, Er, lam);
    rt_laminate_neutral_bending(lam->A, lam->B, lam->D, lam->Dn);
    /* Er dA/dEr by central differences: A is smooth in Er (Halpin-Tsai), so the O(h^2) error is
     * about 1e-8 of the entries; exactly A for a rubber layer (A proportional to Er there) */
    for (int k = 0; k < 9; ++k) {
        lam->Ar[k] = (up.A[k] - dn.A[k]) / (2 * h);
        lam->Br[k] = (up.B[k] - dn.B[k]) / (2 * h);
        lam->Dr[k] = (up.D[k] - dn.D[k]) / (2 * h);
    }
    rt_laminate_neutral_bending(lam->Ar, lam->Br, lam->Dr, lam->Drn);
}

int rt_laminate_neutral_bending(const double A[9], const double B[9], const double D[9], double Dn[9])
{
    double a[9], x[9];
    memcpy(a, A, sizeof a), memcpy(x, B, sizeof x);
    memcpy(Dn, D, 9 * sizeof *Dn);
    /* A X = B (A symmetric positive definite), then Dn = D - B X (B symmetric) */
    if (LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', 3, 3, a, 3, x, 3) != 0) return -1;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k) s += B[3 * i + k] * x[3 * k + j];
            Dn[3 * i + j] = D[3 * i + j] - s;
        }
    return 0;
}
