/*
 * The structured shell grid on the torus (docs/theory.md §1): nc nodes around (periodic) x
 * nl across, node (i, j) at angle theta_i = 2 pi (i + phi) / nc of the meridian node j (phi:
 * GRID_PHASE, 0 by default). Rows j = 0 and
 * nl-1 are the beads, fixed to the rim; a ghost row inside the rim beyond each bead (rigid
 * with the rim) clamps the bending of the bead. Reference positions are in the rim frame:
 * X = (r sin theta, y, r cos theta), y along the spin axis, theta = 0 at the top, so a positive
 * rotation about +y (forward rolling) increases theta.
 */
#ifndef RT_MESH_H
#define RT_MESH_H

#include "cross_section.h"
#include "laminate.h"
#include "tyre_params.h"

/** Quadrature point of a bilinear membrane cell (corners a=(i,j) b=(i+1,j) c=(i+1,j+1) d=(i,j+1)). */
typedef struct rt_qp {
    double N[4];       /* N_corner (bilinear) */
    double dN[4][2];   /* d N_corner / d(xi, eta) */
    double T[4];       /* row-major 2x2: T[k][alpha] = G^alpha . e_k (reference, local orthonormal e1 || G1) */
    double G[3];       /* reference metric G11, G22, G12 */
    double w;          /* Gauss weight times reference area element |G1 x G2| [m^2] */
} rt_qp;

typedef struct rt_cell {
    int node[4];       /* a, b, c, d (ids into the all-node arrays) */
    int zone;
    rt_qp qp[4];       /* 2 x 2 Gauss points: elastic and viscous membrane forces */
    rt_qp centre;      /* one-point rule: inner friction (one hysteresis state per cell) */
    double area;       /* reference area [m^2] */
} rt_cell;

/** Finite-difference bending stencil at node (i, j) (docs/theory.md §3). */
typedef struct rt_bend_node {
    int c, e, w, n, s, ne, nw, se, sw; /* centre, east (i+1), west (i-1), north (j+1), south (j-1), diagonals */
    double c11, hp, hm;                /* 1/h1^2; meridional spacings to j+1 and j-1 [m] */
    double c22, c12;                   /* 2/(hp+hm); 1/(2 h1 (hp+hm)) */
    double kappa0[3];                  /* reference curvatures k11, k22, k12 [1/m] */
    double area;                       /* tributary reference area [m^2] */
    const double *D;                   /* bending stiffness row (3x3, row-major) */
    const double *Dr;                  /* its rubber part, what the Maxwell branches relax (§5c) */
} rt_bend_node;

/** A brush (tread) element on a crown cell. */
typedef struct rt_tread_elem {
    int cell;
    double xi, eta;    /* position inside the cell */
    double N[4];       /* bilinear weights */
    double dN[4][2];
    double area;       /* contact area at the tread surface [m^2] */
} rt_tread_elem;

typedef struct rt_mesh {
    int nc, nl;
    int abd_law;       /* the A-B-D law (tyre_params.h, membrane_bending_coupling) */
    double phase;      /* grid phase phi in slots: node i at theta = 2 pi (i + phi) / nc */
    int nall;          /* nc * (nl + 2): grid nodes + the two ghost rows */
    int nfree;         /* nc * (nl - 2) */
    double *X;         /* reference positions, rim frame, 3 per node (all nodes) */
    double *mass;      /* lumped mass per node [kg] (beads and ghosts: 0) */
    int *free_of_node; /* free index or -1 */
    int *node_of_free;
    int ncells;        /* nc * (nl - 1) */
    rt_cell *cells;
    int nbend;         /* nc * nl (bending at every grid node, beads included) */
    rt_bend_node *bend;
    double (*Drow)[9]; /* bending stiffness per row j (length-weighted blend of the adjacent zones) */
    double (*Drow_r)[9]; /* its rubber part: Dr of the zones, or Drn with the A-B-D law (§5c) */
    int nmw;           /* Maxwell branches of the rubber matrix (the file's, those with time and ratio > 0) */
    double mw_tau[RT_MAX_MAXWELL], mw_g[RT_MAX_MAXWELL]; /* relaxation times [s], modulus ratios [-] */
    int ntread;
    rt_tread_elem *tread;
    int npq;           /* pressure quads: every cell, then the rim band closing bead to bead */
    int *pq;           /* 4 node ids per quad, outward orientation a-b-c-d as for cells */
    rt_laminate lam[RT_NZONES];
    double tread_thickness;
    double free_mass, total_mass;
    double bead_radius;
} rt_mesh;

static inline int rt_node_id(const rt_mesh *m, int i, int j)
{
    i %= m->nc;
    if (i < 0) i += m->nc;
    if (j < 0) return m->nc * m->nl + i;            /* ghost beyond bead 0 */
    if (j >= m->nl) return m->nc * m->nl + m->nc + i; /* ghost beyond bead nl-1 */
    return j * m->nc + i;
}

/**
 * The largest node distance (in i or in j) at which the shell forces couple two nodes: 2 (the
 * bending stencil's forces), 3 with the A-B-D law (a Gauss point's curvature from its corners'
 * stencils).
 */
static inline int rt_mesh_reach(const rt_mesh *m) { return m->abd_law ? 3 : 2; }

/** Build the grid from parameters and cross section. */
int rt_mesh_build(const rt_tyre_params *p, const rt_cross_section *cs, rt_mesh *m, rt_err *e);
void rt_mesh_free(rt_mesh *m);

/**
 * first[c] (ncells + 1 entries): the first tread element of cell c, -1 for none. Elements are
 * listed cell by cell in one order within every cell, so element q of cell c has its twin in
 * cell c2 at first[c2] + (q - first[c]).
 */
void rt_mesh_tread_first(const rt_mesh *m, int *first);

/** Reference curvatures of the grid given positions x (used at build time, and in tests). */
void rt_mesh_curvatures(const rt_mesh *m, const double *x, int k, double kappa[3]);

#endif
