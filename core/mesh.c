/* Grid construction: reference geometry, quadrature data, bending stencils, masses, tread. */
#include "mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"
#include "vec3.h"


static void shape_derivs(double xi, double eta, double dN[4][2])
{
    dN[0][0] = -(1 - eta), dN[0][1] = -(1 - xi);
    dN[1][0] = (1 - eta), dN[1][1] = -xi;
    dN[2][0] = eta, dN[2][1] = xi;
    dN[3][0] = -eta, dN[3][1] = (1 - xi);
}

static void shape(double xi, double eta, double N[4])
{
    N[0] = (1 - xi) * (1 - eta), N[1] = xi * (1 - eta), N[2] = xi * eta, N[3] = (1 - xi) * eta;
}

/* Reference quadrature data at (xi, eta) of cell c with weight w (of the unit square). */
static void make_qp(const rt_mesh *m, const rt_cell *c, double xi, double eta, double w, rt_qp *q)
{
    shape(xi, eta, q->N);
    shape_derivs(xi, eta, q->dN);
    double G1[3] = {0, 0, 0}, G2[3] = {0, 0, 0};
    for (int n = 0; n < 4; ++n) {
        const double *X = &m->X[3 * c->node[n]];
        for (int k = 0; k < 3; ++k) G1[k] += q->dN[n][0] * X[k], G2[k] += q->dN[n][1] * X[k];
    }
    const double G11 = dot3(G1, G1), G22 = dot3(G2, G2), G12 = dot3(G1, G2);
    q->G[0] = G11, q->G[1] = G22, q->G[2] = G12;
    double A[3];
    cross3(G1, G2, A);
    const double dA = sqrt(dot3(A, A));
    q->w = w * dA;
    /* contravariant base G^a = Ginv_ab G_b; e1 = G1/|G1|, e2 = unit part of G2 orthogonal to e1 */
    const double det = G11 * G22 - G12 * G12;
    const double i11 = G22 / det, i22 = G11 / det, i12 = -G12 / det;
    double Gu1[3], Gu2[3], e1[3], e2[3];
    for (int k = 0; k < 3; ++k) Gu1[k] = i11 * G1[k] + i12 * G2[k], Gu2[k] = i12 * G1[k] + i22 * G2[k];
    const double n1 = sqrt(G11);
    for (int k = 0; k < 3; ++k) e1[k] = G1[k] / n1;
    const double p = dot3(G2, e1);
    for (int k = 0; k < 3; ++k) e2[k] = G2[k] - p * e1[k];
    const double n2 = sqrt(dot3(e2, e2));
    for (int k = 0; k < 3; ++k) e2[k] /= n2;
    q->T[0] = dot3(Gu1, e1), q->T[1] = dot3(Gu2, e1);
    q->T[2] = dot3(Gu1, e2), q->T[3] = dot3(Gu2, e2);
}

void rt_mesh_curvatures(const rt_mesh *m, const double *x, int k, double kappa[3])
{
    const rt_bend_node *b = &m->bend[k];
    const double *xc = &x[3 * b->c], *xe = &x[3 * b->e], *xw = &x[3 * b->w], *xn = &x[3 * b->n], *xs = &x[3 * b->s];
    double t1[3], t2[3], nv[3], d11[3], d22[3], d12[3];
    sub3(xe, xw, t1);
    sub3(xn, xs, t2);
    cross3(t2, t1, nv); /* outward for the grid orientation (docs/theory.md §1) */
    const double nn = sqrt(dot3(nv, nv));
    for (int q = 0; q < 3; ++q) {
        nv[q] /= nn;
        d11[q] = xe[q] - 2 * xc[q] + xw[q];
        d22[q] = (xn[q] - xc[q]) / b->hp - (xc[q] - xs[q]) / b->hm;
        d12[q] = x[3 * b->ne + q] - x[3 * b->se + q] - x[3 * b->nw + q] + x[3 * b->sw + q];
    }
    kappa[0] = b->c11 * dot3(nv, d11);
    kappa[1] = b->c22 * dot3(nv, d22);
    kappa[2] = b->c12 * dot3(nv, d12);
}

int rt_mesh_build(const rt_tyre_params *p, const rt_cross_section *cs, rt_mesh *m, rt_err *e)
{
    memset(m, 0, sizeof *m);
    const int nc = p->nc, nl = cs->nl;
    m->nc = nc, m->nl = nl;
    m->nall = nc * (nl + 2);
    m->nfree = nc * (nl - 2);
    m->ncells = nc * (nl - 1);
    m->nbend = nc * nl;
    m->X = calloc((size_t)m->nall * 3, sizeof *m->X);
    m->mass = calloc((size_t)m->nall, sizeof *m->mass);
    m->free_of_node = malloc((size_t)m->nall * sizeof *m->free_of_node);
    m->node_of_free = malloc((size_t)m->nfree * sizeof *m->node_of_free);
    m->cells = calloc((size_t)m->ncells, sizeof *m->cells);
    m->bend = calloc((size_t)m->nbend, sizeof *m->bend);
    m->Drow = calloc((size_t)nl, sizeof *m->Drow);
    m->Drow_r = calloc((size_t)nl, sizeof *m->Drow_r);
    if (!m->X || !m->mass || !m->free_of_node || !m->node_of_free || !m->cells || !m->bend || !m->Drow || !m->Drow_r) {
        rt_mesh_free(m);
        return rt_err_set(e, ROTYRE_E_NOMEM, "mesh: out of memory");
    }
    for (int z = 0; z < RT_NZONES; ++z) rt_laminate_build(p, (rt_zone)z, &m->lam[z]);
    m->phase = p->grid_phase;
    m->abd_law = p->membrane_bending_coupling != 0;
    m->nmw = 0;
    for (int k = 0; k < RT_MAX_MAXWELL; ++k)
        if (p->rubber_relaxation_time[k] > 0 && p->rubber_relaxation_ratio[k] > 0) {
            m->mw_tau[m->nmw] = p->rubber_relaxation_time[k];
            m->mw_g[m->nmw++] = p->rubber_relaxation_ratio[k];
        }
    m->tread_thickness = p->tread_thickness;
    m->bead_radius = p->bead_radius;

    /* reference positions: grid rows, then the ghost rows continuing the meridian into the rim */
    for (int j = 0; j < nl; ++j)
        for (int i = 0; i < nc; ++i) {
            const double th = 2.0 * M_PI * (i + m->phase) / nc;
            double *X = &m->X[3 * rt_node_id(m, i, j)];
            X[0] = cs->r[j] * sin(th), X[1] = cs->y[j], X[2] = cs->r[j] * cos(th);
        }
    const double h0 = cs->s[1] - cs->s[0], h1 = cs->s[nl - 1] - cs->s[nl - 2];
    for (int i = 0; i < nc; ++i) {
        const double th = 2.0 * M_PI * (i + m->phase) / nc;
        double *Xg = &m->X[3 * rt_node_id(m, i, -1)];
        double r = cs->r[0] - h0 * cs->tr[0], y = cs->y[0] - h0 * cs->ty[0];
        Xg[0] = r * sin(th), Xg[1] = y, Xg[2] = r * cos(th);
        Xg = &m->X[3 * rt_node_id(m, i, nl)];
        r = cs->r[nl - 1] + h1 * cs->tr[nl - 1], y = cs->y[nl - 1] + h1 * cs->ty[nl - 1];
        Xg[0] = r * sin(th), Xg[1] = y, Xg[2] = r * cos(th);
    }
    int nf = 0;
    for (int id = 0; id < m->nall; ++id) m->free_of_node[id] = -1;
    for (int j = 1; j < nl - 1; ++j)
        for (int i = 0; i < nc; ++i) {
            const int id = rt_node_id(m, i, j);
            m->free_of_node[id] = nf;
            m->node_of_free[nf++] = id;
        }

    /* cells: quadrature data and lumped masses (shell + tread rubber over the tread band) */
    const double g = 1.0 / sqrt(3.0);
    const double gp[2] = {0.5 * (1 - g), 0.5 * (1 + g)};
    for (int j = 0; j < nl - 1; ++j)
        for (int i = 0; i < nc; ++i) {
            rt_cell *c = &m->cells[j * nc + i];
            c->node[0] = rt_node_id(m, i, j), c->node[1] = rt_node_id(m, i + 1, j);
            c->node[2] = rt_node_id(m, i + 1, j + 1), c->node[3] = rt_node_id(m, i, j + 1);
            c->zone = cs->zone[j];
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b) make_qp(m, c, gp[a], gp[b], 0.25, &c->qp[2 * b + a]);
            make_qp(m, c, 0.5, 0.5, 1.0, &c->centre);
            c->area = c->qp[0].w + c->qp[1].w + c->qp[2].w + c->qp[3].w;
            const double ds = cs->s[j + 1] - cs->s[j];
            const double a0 = fmax(cs->s[j], cs->tread_s0), b0 = fmin(cs->s[j + 1], cs->tread_s1);
            const double tread_frac = b0 > a0 ? (b0 - a0) / ds : 0.0;
            const double mc = c->area * (m->lam[c->zone].mass_per_area +
                                         tread_frac * p->tread_rubber_thickness * p->rubber_density);
            for (int n = 0; n < 4; ++n) m->mass[c->node[n]] += 0.25 * mc;
            m->total_mass += mc;
        }
    for (int id = 0; id < m->nall; ++id) {
        if (m->free_of_node[id] < 0) m->mass[id] = 0.0; /* bead rows belong to the rim */
        m->free_mass += m->mass[id];
    }

    /* bending stiffness per row: arc-length blend of the zones of the two adjacent intervals; the
     * rubber part likewise (about the rubber's neutral surface with the A-B-D law, whose branch
     * carries no coupling: docs/theory.md §5c) */
    for (int j = 0; j < nl; ++j) {
        const double lm = j > 0 ? cs->s[j] - cs->s[j - 1] : 0, lp = j < nl - 1 ? cs->s[j + 1] - cs->s[j] : 0;
        const rt_laminate *Lm = &m->lam[j > 0 ? cs->zone[j - 1] : cs->zone[0]];
        const rt_laminate *Lp = &m->lam[j < nl - 1 ? cs->zone[j] : cs->zone[nl - 2]];
        double wm = (lm + lp) > 0 ? lm / (lm + lp) : 0.5;
        if (j == 0) wm = 0.0;      /* the bead rows take their own interval's zone */
        if (j == nl - 1) wm = 1.0;
        const double *Rm = m->abd_law ? Lm->Drn : Lm->Dr, *Rp = m->abd_law ? Lp->Drn : Lp->Dr;
        for (int k = 0; k < 9; ++k) {
            m->Drow[j][k] = wm * Lm->D[k] + (1 - wm) * Lp->D[k];
            m->Drow_r[j][k] = wm * Rm[k] + (1 - wm) * Rp[k];
        }
    }
    for (int j = 0; j < nl; ++j)
        for (int i = 0; i < nc; ++i) {
            rt_bend_node *b = &m->bend[j * nc + i];
            b->c = rt_node_id(m, i, j);
            b->e = rt_node_id(m, i + 1, j), b->w = rt_node_id(m, i - 1, j);
            b->n = rt_node_id(m, i, j + 1), b->s = rt_node_id(m, i, j - 1);
            b->ne = rt_node_id(m, i + 1, j + 1), b->nw = rt_node_id(m, i - 1, j + 1);
            b->se = rt_node_id(m, i + 1, j - 1), b->sw = rt_node_id(m, i - 1, j - 1);
            double d[3];
            sub3(&m->X[3 * b->e], &m->X[3 * b->c], d);
            const double h = sqrt(dot3(d, d));
            sub3(&m->X[3 * b->n], &m->X[3 * b->c], d);
            b->hp = sqrt(dot3(d, d));
            sub3(&m->X[3 * b->c], &m->X[3 * b->s], d);
            b->hm = sqrt(dot3(d, d));
            b->c11 = 1.0 / (h * h);
            b->c22 = 2.0 / (b->hp + b->hm);
            b->c12 = 1.0 / (2.0 * h * (b->hp + b->hm));
            b->area = h * 0.5 * (b->hp + b->hm);
            b->D = m->Drow[j];
            b->Dr = m->Drow_r[j];
        }
    for (int k = 0; k < m->nbend; ++k) rt_mesh_curvatures(m, m->X, k, m->bend[k].kappa0);

    /* pressure quads: the cells, then a band along the rim from bead nl-1 back to bead 0 so
     * that tyre + band enclose the cavity (the band carries the pressure on the rim) */
    m->npq = m->ncells + nc;
    m->pq = malloc((size_t)m->npq * 4 * sizeof *m->pq);
    if (!m->pq) {
        rt_mesh_free(m);
        return rt_err_set(e, ROTYRE_E_NOMEM, "mesh: out of memory");
    }
    for (int ci = 0; ci < m->ncells; ++ci)
        for (int n = 0; n < 4; ++n) m->pq[4 * ci + n] = m->cells[ci].node[n];
    for (int i = 0; i < nc; ++i) {
        int *q = &m->pq[4 * (m->ncells + i)];
        q[0] = rt_node_id(m, i, nl - 1), q[1] = rt_node_id(m, i + 1, nl - 1);
        q[2] = rt_node_id(m, i + 1, 0), q[3] = rt_node_id(m, i, 0);
    }

    /* tread elements: tread_sub_c x tread_sub_l per cell inside the tread band */
    const int sc = p->tread_sub_c, sl = p->tread_sub_l;
    int ncell_tread = cs->tread_j1 - cs->tread_j0;
    m->ntread = nc * ncell_tread * sc * sl;
    m->tread = calloc((size_t)m->ntread, sizeof *m->tread);
    if (!m->tread && m->ntread > 0) {
        rt_mesh_free(m);
        return rt_err_set(e, ROTYRE_E_NOMEM, "mesh: out of memory");
    }
    int k = 0;
    for (int j = cs->tread_j0; j < cs->tread_j1; ++j)
        for (int i = 0; i < nc; ++i)
            for (int b = 0; b < sl; ++b)
                for (int a = 0; a < sc; ++a) {
                    rt_tread_elem *t = &m->tread[k++];
                    t->cell = j * nc + i;
                    t->xi = (a + 0.5) / sc, t->eta = (b + 0.5) / sl;
                    shape(t->xi, t->eta, t->N);
                    shape_derivs(t->xi, t->eta, t->dN);
                    const double rbar = 0.5 * (cs->r[j] + cs->r[j + 1]);
                    t->area = m->cells[t->cell].area / (sc * sl) * (rbar + p->tread_thickness) / rbar;
                }
    return ROTYRE_OK;
}

void rt_mesh_tread_first(const rt_mesh *m, int *first)
{
    for (int c = 0; c <= m->ncells; ++c) first[c] = -1;
    for (int q = m->ntread - 1; q >= 0; --q) first[m->tread[q].cell] = q;
}

void rt_mesh_free(rt_mesh *m)
{
    free(m->X), free(m->mass), free(m->free_of_node), free(m->node_of_free);
    free(m->cells), free(m->bend), free(m->Drow), free(m->Drow_r), free(m->tread), free(m->pq);
    memset(m, 0, sizeof *m);
}
