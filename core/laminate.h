/*
 * Ply stacks accumulated into shell stiffnesses per zone (classical lamination theory,
 * docs/theory.md §2). Axes: 1 = circumferential, 2 = meridional (bead to bead).
 * Strains in Voigt form [e11 e22 g12] with engineering shear g12 = 2 e12.
 */
#ifndef RT_LAMINATE_H
#define RT_LAMINATE_H

#include "tyre_params.h"

/** Cord part of one ply, kept for the tension/compression nonlinearity. */
typedef struct rt_cord_layer {
    double k;       /* cord axial stiffness per unit width, t * Vf * Ec [N/m] */
    double c2, s2, cs; /* cos^2, sin^2, cos*sin of the cord angle */
    double soft;    /* 1 - compression ratio: share of k lost in compression */
    double z;       /* height of the ply's centre above the geometric mid-plane (outward) [m] */
} rt_cord_layer;

typedef struct rt_laminate {
    double thickness;     /* [m] */
    double mass_per_area; /* [kg/m^2] (shell only; tread rubber is added on the crown) */
    double A[9];          /* membrane stiffness, row-major 3x3 [N/m] (cords in tension) */
    double B[9];          /* membrane-bending coupling about the geometric mid-plane [N] */
    double D[9];          /* bending stiffness about the geometric mid-plane [N m] */
    double Dn[9];         /* bending stiffness with the membrane forces free, D - B A^-1 B [N m]: about
                           * the neutral surface (reported) */
    /* the part of A, B, D proportional to the rubber modulus, Er dA/dEr (rubber layers, and the
     * matrix-governed moduli of the plies; the cords' own axial stiffness is not in it): what a
     * viscoelastic rubber matrix relaxes (docs/theory.md §5c) */
    double Ar[9], Br[9], Dr[9];
    double Drn[9];        /* Dr - Br Ar^-1 Br: the rubber part's bending about its neutral surface */
    int ncords;
    rt_cord_layer cord[RT_MAX_PLIES];
} rt_laminate;

/** Lamina stiffness of one ply in its own axes: Q11, Q22, Q12, Q66 [Pa]. */
void rt_ply_lamina(const rt_ply *ply, double Er, double nur, double Q[4]);

/**
 * D* = D - B A^-1 B (row-major 3x3): the bending stiffness when the bending moments leave the
 * membrane forces zero, i.e. about the neutral surface (for isotropic layers of one Poisson ratio
 * the parallel-axis sum about the modulus-weighted centroid). 0, or -1 when A is not positive
 * definite (then Dn = D).
 */
int rt_laminate_neutral_bending(const double A[9], const double B[9], const double D[9], double Dn[9]);

/** Accumulate the stack of zone z (inner rubber, plies in file order, outer rubber), and its rubber part. */
void rt_laminate_build(const rt_tyre_params *p, rt_zone z, rt_laminate *lam);

#endif
