/*
 * The shell's A-B-D law (docs/theory.md §2, §4) on a cantilevered strip of a two-layer
 * asymmetric laminate under an end moment (issue 23):
 *
 *   1 mm of rubber (5 MPa) inside a 2 mm isotropic layer of 200 MPa (a ply with cord volume
 *   fraction 1: E1 = E2 = Ec, nu 0.3), no cord nonlinearity (compression ratio 1).
 *
 * The strip is a band of a cylinder of radius 1000 m, the meridian (bead to bead, length
 * 0.1 m) along the axis: the grid's bead row 0 and its ghost row are the clamp, the other bead
 * row and its ghost are left free and carry the end moment. Around the cylinder every column
 * deforms alike (cylindrical bending: no hoop strain or curvature), so the test solves for one
 * column and rotates it to the others. Closed form: the neutral-axis bending stiffness of the
 * stack in plane strain,
 *
 *   D* = sum E'_k (t_k^3/12 + t_k (z_k - zbar)^2),  E' = E/(1 - nu^2),  zbar = sum E' t z / sum E' t,
 *
 * tip deflection w = M L^2 / (2 D*) and, because the geometric mid-plane lies zbar inside the
 * neutral surface, axial stretch of the mid-plane at the tip u = L zbar M / D* (the sign of B:
 * bending the strip outward stretches its inner side). Mid-plane bending (D without B) would
 * give w 1.64 times too small and u = 0. Meshes of 10, 20, 40 and 80 intervals show the
 * first-order convergence of the clamp (its ghost row fixes the slope half a spacing off): each
 * halving of the spacing must halve the error in w (ratio 1.7-2.6), the error in u must fall,
 * and the finest must be within 2 % of the closed form in both. Measured: w +4.83, +2.40, +1.16,
 * +0.54 %; u -5.40, -2.90, -1.64, -1.02 %, whose differences halve towards about -0.4 % (with
 * 2000 columns it was -0.6 %: part of it is the facets, the rest was not separated from the
 * 1000 m radius). 4000 columns around: the bilinear cells' facets (0.09 deg) give a spurious
 * shear against a meridional gradient of radial motion, about A66 (sin(dtheta/2)/sqrt 3)^2, that
 * made 16 columns 60 times too stiff; here it is -0.1 % in w.
 */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "mesh.h"
#include "rotyre/rotyre.h"
#include "shell.h"
#include "tyre_internal.h"

static const double R = 1000.0, L = 0.1, M0 = 1e-4; /* radius, strip length [m], end moment [N m/m] */
static const double E_RUBBER = 5e6, NU_RUBBER = 0.45, T_RUBBER = 1e-3;
static const double E_LAYER = 2e8, NU_LAYER = 0.3, T_LAYER = 2e-3;

typedef struct strip {
    rt_tyre_params p;
    rt_cross_section cs;
    rt_mesh m;
    double *x, *f; /* all nodes */
    double *work;  /* shell_laminate_work */
} strip;

static int strip_build(strip *s, const rt_tyre_params *base, int nint)
{
    memset(s, 0, sizeof *s);
    s->p = *base;
    rt_tyre_params *p = &s->p;
    p->nc = 4000, p->grid_phase = 0; /* facets of 0.09 deg (see the head) */
    p->membrane_bending_coupling = 1;
    p->rubber_modulus = E_RUBBER, p->rubber_poisson = NU_RUBBER;
    p->membrane_damping_time = p->bending_damping_time = 0;
    p->nplies = 1;
    rt_ply *ply = &p->ply[0];
    memset(ply, 0, sizeof *ply);
    snprintf(ply->name, sizeof ply->name, "LAYER");
    ply->zone_mask = 1u << RT_ZONE_CROWN;
    ply->cord_modulus = E_LAYER, ply->cord_compression_ratio = 1.0, ply->cord_volume_fraction = 1.0;
    ply->cord_angle = 0, ply->thickness = T_LAYER, ply->cord_density = 1000;
    for (int z = 0; z < RT_NZONES; ++z) p->zone[z].inner_thickness = p->zone[z].outer_thickness = 0;
    p->zone[RT_ZONE_CROWN].inner_thickness = T_RUBBER;

    const int nl = nint + 1;
    rt_cross_section *cs = &s->cs;
    cs->nl = nl;
    cs->y = calloc((size_t)nl, sizeof *cs->y), cs->r = calloc((size_t)nl, sizeof *cs->r);
    cs->s = calloc((size_t)nl, sizeof *cs->s), cs->ty = calloc((size_t)nl, sizeof *cs->ty);
    cs->tr = calloc((size_t)nl, sizeof *cs->tr), cs->zone = calloc((size_t)nl, sizeof *cs->zone);
    if (!cs->y || !cs->r || !cs->s || !cs->ty || !cs->tr || !cs->zone) return -1;
    for (int j = 0; j < nl; ++j) {
        cs->s[j] = L * j / nint;
        cs->y[j] = 0.5 * L - cs->s[j]; /* increasing j runs to -y: the grid's normal is outward */
        cs->r[j] = R, cs->ty[j] = -1, cs->tr[j] = 0;
        if (j < nl - 1) cs->zone[j] = RT_ZONE_CROWN;
    }
    cs->length = L;
    cs->tread_j0 = cs->tread_j1 = 0;
    rt_err e = {{0}};
    if (rt_mesh_build(p, cs, &s->m, &e) != 0) return -1;
    s->x = malloc((size_t)s->m.nall * 3 * sizeof *s->x);
    s->f = malloc((size_t)s->m.nall * 3 * sizeof *s->f);
    s->work = malloc(shell_laminate_work(&s->m) * sizeof *s->work);
    if (!s->x || !s->f || !s->work) return -1;
    return 0;
}

static void strip_free(strip *s)
{
    rt_mesh_free(&s->m);
    free(s->cs.y), free(s->cs.r), free(s->cs.s), free(s->cs.ty), free(s->cs.tr), free(s->cs.zone);
    free(s->x), free(s->f), free(s->work);
}

/* unknowns: (tangential, axial, radial) displacement of column 0 at rows 1 .. nl-1, then the
 * radial displacement of the free ghost row nl (its in-plane motion follows row nl-1: nothing
 * but the bending stencil holds it); 3 (nl - 1) + 1 in all. Rows 0 and -1 stay (the clamp). */
static int unknowns(const rt_mesh *m) { return 3 * (m->nl - 1) + 1; }

/* place every column (the rotated copy of column 0) and return column 0's residual:
 * internal forces plus the end moment as a couple on rows nl-2 and nl (work M0 h1 theta_end,
 * theta_end = (w_nl - w_nl-2) / (2 h)) */
static void residual(strip *s, const double *z, double *r)
{
    const rt_mesh *m = &s->m;
    const int nc = m->nc, nl = m->nl, n = unknowns(m);
    memcpy(s->x, m->X, (size_t)m->nall * 3 * sizeof *s->x);
    for (int j = 1; j <= nl; ++j) {
        const double *zj = &z[3 * (j < nl ? j - 1 : nl - 2)];
        const double dt = zj[0], dy = zj[1], dr = j < nl ? zj[2] : z[n - 1];
        for (int i = 0; i < nc; ++i) {
            const double th = 2.0 * M_PI * i / nc, c = cos(th), sn = sin(th);
            double *x = &s->x[3 * rt_node_id(m, i, j)];
            /* column 0 sits at theta = 0: tangential = +x, radial = +z */
            x[0] += dt * c + dr * sn;
            x[1] += dy;
            x[2] += -dt * sn + dr * c;
        }
    }
    memset(s->f, 0, (size_t)m->nall * 3 * sizeof *s->f);
    shell_laminate_forces(m, &s->p, s->x, NULL, s->work, s->f);
    for (int j = 1; j < nl; ++j) {
        const double *f = &s->f[3 * rt_node_id(m, 0, j)];
        for (int q = 0; q < 3; ++q) r[3 * (j - 1) + q] = f[q];
    }
    /* the ghost's in-plane forces go to row nl-1, which carries its in-plane motion */
    const double *fg = &s->f[3 * rt_node_id(m, 0, nl)];
    r[3 * (nl - 2)] += fg[0], r[3 * (nl - 2) + 1] += fg[1], r[n - 1] = fg[2];
    const double h = L / (nl - 1), h1 = 2.0 * R * sin(M_PI / nc); /* the column's width: the grid's chord */
    r[n - 1] += M0 * h1 / (2 * h);             /* ghost row nl */
    r[3 * (nl - 3) + 2] -= M0 * h1 / (2 * h);  /* row nl-2 */
}

/* the unknown of component q at row j (q = 2 only for the ghost row nl), -1 for none */
static int unknown_at(const rt_mesh *m, int j, int q)
{
    if (j >= 1 && j < m->nl) return 3 * (j - 1) + q;
    return j == m->nl && q == 2 ? unknowns(m) - 1 : -1;
}

static int row_of(const rt_mesh *m, int k) { return k == unknowns(m) - 1 ? m->nl : 1 + k / 3; }

/* Newton with a central-difference Jacobian (the problem is all but linear). A residual at row a
 * depends on the unknowns of rows a-2 .. a+2 only, so the rows are perturbed five apart at once. */
static int solve(strip *s, double *z)
{
    const rt_mesh *m = &s->m;
    const int n = unknowns(m);
    double *r = malloc((size_t)n * sizeof *r), *rp = malloc((size_t)n * sizeof *rp);
    double *rm = malloc((size_t)n * sizeof *rm), *J = calloc((size_t)n * n, sizeof *J);
    lapack_int *ipiv = malloc((size_t)n * sizeof *ipiv);
    int st = (!r || !rp || !rm || !J || !ipiv) ? -1 : 1;
    memset(z, 0, (size_t)n * sizeof *z);
    /* four Newton steps; the last must move no unknown by more than 1e-6 of the largest
     * displacement. (The residual itself stops at 1e-4 to 1e-2 of the load's: round-off in the
     * 1000 m coordinates, amplified by the bending stencil's 1/h^3.) */
    for (int it = 0; it < 4 && st > 0; ++it) {
        residual(s, z, r);
        if (st <= 0) break;
        const double dz = 1e-9;
        memset(J, 0, (size_t)n * n * sizeof *J);
        for (int c = 0; c < 5; ++c)
            for (int q = 0; q < 3; ++q) {
                for (int pass = 0; pass < 2; ++pass) {
                    for (int j = 1 + c; j <= m->nl; j += 5) {
                        const int k = unknown_at(m, j, q);
                        if (k >= 0) z[k] += pass == 0 ? dz : -2 * dz;
                    }
                    residual(s, z, pass == 0 ? rp : rm);
                }
                for (int j = 1 + c; j <= m->nl; j += 5) {
                    const int k = unknown_at(m, j, q);
                    if (k >= 0) z[k] += dz;
                }
                for (int k = 0; k < n; ++k) {
                    const int a = row_of(m, k);
                    for (int j = a - 2; j <= a + 2; ++j) {
                        const int col = ((j - 1 - c) % 5 == 0 && j >= 1) ? unknown_at(m, j, q) : -1;
                        if (col >= 0) J[(size_t)k * n + col] = -(rp[k] - rm[k]) / (2 * dz); /* d(-r)/dz */
                    }
                }
            }
        if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, 1, J, n, ipiv, r, 1) != 0) st = -1;
        double step = 0, zmax = 0;
        for (int k = 0; k < n && st > 0; ++k) z[k] += r[k], step = fmax(step, fabs(r[k])), zmax = fmax(zmax, fabs(z[k]));
        if (it == 3 && st > 0) st = step <= 1e-6 * zmax ? 0 : -1;
    }
    free(r), free(rp), free(rm), free(J), free(ipiv);
    return st;
}

int main(void)
{
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK(t && rotyre_tyre_load(t, "../data/tyres/205_55R16.tir") == 0);
    if (!t) return 1;

    /* closed form: plane-strain moduli, layers from the inner surface at -h/2 */
    const double h = T_RUBBER + T_LAYER;
    const double Ep[2] = {E_RUBBER / (1 - NU_RUBBER * NU_RUBBER), E_LAYER / (1 - NU_LAYER * NU_LAYER)};
    const double tk[2] = {T_RUBBER, T_LAYER}, zk[2] = {-0.5 * h + 0.5 * T_RUBBER, 0.5 * h - 0.5 * T_LAYER};
    const double zbar = (Ep[0] * tk[0] * zk[0] + Ep[1] * tk[1] * zk[1]) / (Ep[0] * tk[0] + Ep[1] * tk[1]);
    double Dstar = 0, Dmid = 0;
    for (int k = 0; k < 2; ++k) {
        Dstar += Ep[k] * (pow(tk[k], 3) / 12 + tk[k] * (zk[k] - zbar) * (zk[k] - zbar));
        Dmid += Ep[k] * (pow(tk[k], 3) / 12 + tk[k] * zk[k] * zk[k]);
    }
    const double w_ref = M0 * L * L / (2 * Dstar), u_ref = L * zbar * M0 / Dstar;
    printf("closed form: D* %.6g N m (mid-plane D %.6g), zbar %.4g mm, tip w %.6g m, u %.6g m\n", Dstar, Dmid,
           1e3 * zbar, w_ref, u_ref);

    const int nints[4] = {10, 20, 40, 80};
    double ew[4], eu[4];
    for (int g = 0; g < 4; ++g) {
        strip s;
        CHECK_MSG(strip_build(&s, &t->p, nints[g]) == 0, "strip of %d intervals", nints[g]);
        const rt_laminate *lam = &s.m.lam[RT_ZONE_CROWN];
        const double D22s = lam->D[4] - lam->B[4] * lam->B[4] / lam->A[4];
        CHECK_MSG(fabs(D22s - Dstar) < 1e-9 * Dstar, "laminate D22 - B22^2/A22 %.12g against %.12g", D22s, Dstar);
        const int n = unknowns(&s.m);
        double *z = calloc((size_t)n, sizeof *z);
        CHECK(z && solve(&s, z) == 0);
        if (z) {
            /* the tip: bead row nl-1, unknowns 3 (nl - 2) .. */
            const double w = z[3 * (s.m.nl - 2) + 2], u = -z[3 * (s.m.nl - 2) + 1];
            ew[g] = w / w_ref - 1, eu[g] = u / u_ref - 1;
            printf("%3d intervals: tip w %.6g m (%+.3f %%), mid-plane stretch u %.6g m (%+.3f %%)\n", nints[g], w,
                   100 * ew[g], u, 100 * eu[g]);
        }
        free(z);
        strip_free(&s);
    }
    for (int g = 1; g < 4; ++g) {
        const double rw = ew[g - 1] / ew[g], ru = eu[g - 1] / eu[g];
        CHECK_MSG(rw > 1.7 && rw < 2.6, "w error ratio %.3g from %d to %d intervals (first order: 2)", rw, nints[g - 1],
                  nints[g]);
        CHECK_MSG(ru > 1.0, "u error ratio %.3g from %d to %d intervals: does not fall", ru, nints[g - 1], nints[g]);
    }
    CHECK_MSG(fabs(ew[3]) < 0.02, "tip deflection %.3g %% off the closed form", 100 * ew[3]);
    CHECK_MSG(fabs(eu[3]) < 0.02, "mid-plane stretch %.3g %% off the closed form", 100 * eu[3]);
    rotyre_tyre_free(t);
    CHECK_DONE();
}
