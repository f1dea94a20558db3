/*
 * Ring test (issue 6, docs/theory.md §15.9): the gyroscopic terms of the Eulerian description
 * against the analytic rotating ring.
 *
 * Discrete model (this file only; it does not use core's shell). The belt is a thin,
 * pre-tensioned, extensible ring of N nodes with Cartesian in-plane positions r_i = (x_i, z_i),
 * slot angle psi_i = 2 pi i / N measured from +x towards +z; spin Omega > 0 streams the
 * material towards increasing psi. Forces on the nodes:
 *  - membrane: segment i -> i+1 of length l carries T = EA (l / L0 - 1) along itself;
 *  - bending: energy EI / (2 L0) (phi_i - phi0)^2 per node, phi_i the turning angle between the
 *    segments into and out of node i, phi0 = 2 pi / N (no bending moment in any circle);
 *  - inflation pressure: p b on the current segments (follower load), p b / 2 J (r_{i+1} - r_{i-1})
 *    on node i, J (x, z) = (z, -x) (outward for the counter-clockwise ring); the negative
 *    gradient of p b times the polygon's area, so conservative;
 *  - foundation: -Lf (kr d.e_r e_r + kt d.e_t e_t), d = r_i - a_i, from node i to its rim anchor
 *    a_i = R e_r(psi_i), Lf = 2 pi R / N, e_r, e_t the anchor's radial and tangential directions
 *    (linear springs with fixed directions);
 *  - lumped mass m = rhoA 2 pi R / N (rhoA: mass per length of the inflated ring at rest).
 * The rest length L0 is chosen so that the inflated ring at rest is the circle of radius R on
 * unstressed springs: T0 = p b R cos(pi / N), L0 = 2 R sin(pi / N) / (1 + T0 / EA).
 *
 * Eulerian description (docs/theory.md §15): node = fixed slot, x the position and v the material
 * velocity there, D the periodic CENTRAL4 d/dpsi of linear/circ_diff.h applied to each
 * Cartesian component,
 *     dx/dt = v - Omega D x,      dv/dt = f(x) / m - Omega D v.
 * A slot's anchor does not move (the rim rotates with the material). The steady state is the
 * circle x = Rs e_r(psi), v = Omega D x with Rs from the radial balance of the residual itself
 * (scalar Newton), then the whole 4N residual is checked. The 4N x 4N state matrix is a central
 * finite-difference Jacobian of that residual; its eigenvalues and eigenvectors come from
 * LAPACKE_dgeev, and each mode is named by the dominant circumferential harmonic k of its
 * radial and tangential displacements: a mode exp(i (k psi + w t)), w > 0, is forward (travels
 * with the spin) for k < 0 and backward for k > 0.
 *
 * Lagrangian comparison: the same discrete ring in the frame rotating with the rim,
 * dv/dt = f(x) / m + Omega^2 x + 2 Omega (v_z, -v_x) (Coriolis; nodes = material points, no D), mapped to the ground
 * frame by w_ground = w_rot - k Omega. The Eulerian and Lagrangian discrete models differ only
 * by the transport operator, so their difference isolates D's error (4th order).
 *
 * Analytic ring (continuum limit of the same model, derived in the frame rotating with the
 * rim; per radian of the material coordinate theta; u radial, w tangential perturbation of the
 * steady circle of radius Rs):
 *   steady state: T_s = EA (Rs / R0 - 1), T_s = p b Rs - kr R (Rs - R) + rhoA R Omega^2 Rs,
 *                 R0 = R / (1 + p b R / EA);
 *   energy Pi2 = int [ EA/(2 R0) (u + w')^2 + T_s/(2 Rs) (u' - w)^2 + EI/(2 R0 Rs^2) (u'' - w')^2
 *                     - p b / 2 (u^2 + 2 u w' + w^2) + R/2 (kr u^2 + kt w^2) ] dtheta;
 *   motion  m_t (u.. - 2 Omega w. - Omega^2 u) = -dPi2/du,
 *           m_t (w.. + 2 Omega u. - Omega^2 w) = -dPi2/dw,   m_t = rhoA R.
 * With (u, w) = (U, W) exp(i (n theta + w_r t)):
 *   Kuu = EA/R0 + T_s/Rs n^2 + EI/(R0 Rs^2) n^4 - p b + kr R,
 *   Kww = EA/R0 n^2 + T_s/Rs + EI/(R0 Rs^2) n^2 - p b + kt R,
 *   Kuw = i n c, Kwu = -i n c,   c = EA/R0 + T_s/Rs + EI/(R0 Rs^2) n^2 - p b,
 *   characteristic equation
 *   (Kuu - m_t (w_r^2 + Omega^2)) (Kww - m_t (w_r^2 + Omega^2)) - (2 m_t Omega w_r - n c)^2 = 0,
 * a quartic in w_r with real roots; the ground frame sees exp(i (n phi + (w_r - n Omega) t)),
 * phi = theta + Omega t. Of the two flexural (low) roots, w_r < 0 gives the forward branch
 * F = (|w_r| + n Omega) / 2 pi and w_r > 0 the backward branch B = (w_r - n Omega) / 2 pi.
 */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "check.h"
#include "circ_diff.h"

typedef struct ring_par {
    double R;    /* radius of the inflated ring at rest [m] */
    double rhoA; /* mass per length [kg/m] */
    double EA;   /* axial stiffness [N] */
    double EI;   /* bending stiffness [N m^2] */
    double pb;   /* inflation pressure times belt width [N/m] */
    double kr;   /* radial foundation stiffness per length [N/m^2] */
    double kt;   /* tangential foundation stiffness per length [N/m^2] */
} ring_par;

typedef struct ring {
    ring_par p;
    int n;         /* nodes */
    double h;      /* slot spacing 2 pi / n [rad] */
    double L0;     /* rest length of a segment [m] */
    double phi0;   /* rest turning angle [rad] */
    double m;      /* node mass [kg] */
    double lf;     /* foundation length per node [m] */
    double *c, *s; /* cos, sin of psi_i */
} ring;

typedef void (*ring_rhs)(const ring *g, double om, const double *y, double *yd);

static int ring_init(ring *g, const ring_par *p, int n)
{
    memset(g, 0, sizeof *g);
    g->p = *p;
    g->n = n;
    g->h = 2 * M_PI / n;
    g->phi0 = 2 * M_PI / n;
    g->m = p->rhoA * 2 * M_PI * p->R / n;
    g->lf = 2 * M_PI * p->R / n;
    const double t0 = p->pb * p->R * cos(M_PI / n);
    g->L0 = 2 * p->R * sin(M_PI / n) / (1 + t0 / p->EA);
    g->c = malloc(sizeof(double) * n);
    g->s = malloc(sizeof(double) * n);
    if (!g->c || !g->s) return -1;
    for (int i = 0; i < n; ++i) g->c[i] = cos(i * g->h), g->s[i] = sin(i * g->h);
    return 0;
}

static void ring_free(ring *g)
{
    free(g->c);
    free(g->s);
}

/* f = forces on the nodes at positions x (both 2n, interleaved x, z) */
static void ring_forces(const ring *g, const double *x, double *f)
{
    const int n = g->n;
    const ring_par *p = &g->p;
    memset(f, 0, sizeof(double) * 2 * n);
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        const double sx = x[2 * j] - x[2 * i], sz = x[2 * j + 1] - x[2 * i + 1];
        /* membrane */
        const double l = hypot(sx, sz), t = p->EA * (l / g->L0 - 1) / l;
        f[2 * i] += t * sx, f[2 * i + 1] += t * sz;
        f[2 * j] -= t * sx, f[2 * j + 1] -= t * sz;
        /* pressure on the segment, half to each end */
        const double px = 0.5 * p->pb * sz, pz = -0.5 * p->pb * sx;
        f[2 * i] += px, f[2 * i + 1] += pz;
        f[2 * j] += px, f[2 * j + 1] += pz;
    }
    for (int i = 0; i < n; ++i) {
        /* bending at node i: phi = angle(t2) - angle(t1), t1 = x_i - x_k, t2 = x_j - x_i */
        const int k = (i + n - 1) % n, j = (i + 1) % n;
        const double ax = x[2 * i] - x[2 * k], az = x[2 * i + 1] - x[2 * k + 1];
        const double bx = x[2 * j] - x[2 * i], bz = x[2 * j + 1] - x[2 * i + 1];
        const double phi = atan2(ax * bz - az * bx, ax * bx + az * bz);
        const double mom = p->EI * (phi - g->phi0) / g->L0;
        const double a2 = ax * ax + az * az, b2 = bx * bx + bz * bz;
        const double g1x = -az / a2, g1z = ax / a2; /* d angle(t1) / d t1 */
        const double g2x = -bz / b2, g2z = bx / b2; /* d angle(t2) / d t2 */
        /* dphi/dx_k = g1, dphi/dx_i = -g1 - g2, dphi/dx_j = g2; force = -mom dphi/dx */
        f[2 * k] -= mom * g1x, f[2 * k + 1] -= mom * g1z;
        f[2 * i] += mom * (g1x + g2x), f[2 * i + 1] += mom * (g1z + g2z);
        f[2 * j] -= mom * g2x, f[2 * j + 1] -= mom * g2z;
        /* foundation to the anchor a_i = R e_r(psi_i) */
        const double dx = x[2 * i] - p->R * g->c[i], dz = x[2 * i + 1] - p->R * g->s[i];
        const double dr = dx * g->c[i] + dz * g->s[i], dt = -dx * g->s[i] + dz * g->c[i];
        const double fr = -g->lf * p->kr * dr, ft = -g->lf * p->kt * dt;
        f[2 * i] += fr * g->c[i] - ft * g->s[i];
        f[2 * i + 1] += fr * g->s[i] + ft * g->c[i];
    }
}

/* Eulerian right-hand side: y = [x (2n) | v (2n)] */
static void rhs_euler(const ring *g, double om, const double *y, double *yd)
{
    const int n = g->n;
    const double *x = y, *v = y + 2 * n;
    double *xd = yd, *vd = yd + 2 * n;
    const int sgn = om >= 0 ? 1 : -1;
    ring_forces(g, x, vd);
    for (int i = 0; i < 2 * n; ++i) xd[i] = v[i], vd[i] /= g->m;
    for (int c = 0; c < 2; ++c) {
        rt_cdiff_apply(RT_CDIFF_CENTRAL4, sgn, n, g->h, x + c, 2, xd + c, 2, -om);
        rt_cdiff_apply(RT_CDIFF_CENTRAL4, sgn, n, g->h, v + c, 2, vd + c, 2, -om);
    }
}

/* Lagrangian right-hand side in the frame rotating with the rim: v relative velocity */
static void rhs_rotating(const ring *g, double om, const double *y, double *yd)
{
    const int n = g->n;
    const double *x = y, *v = y + 2 * n;
    double *xd = yd, *vd = yd + 2 * n;
    ring_forces(g, x, vd);
    for (int i = 0; i < n; ++i) {
        xd[2 * i] = v[2 * i], xd[2 * i + 1] = v[2 * i + 1];
        vd[2 * i] = vd[2 * i] / g->m + om * om * x[2 * i] + 2 * om * v[2 * i + 1];
        vd[2 * i + 1] = vd[2 * i + 1] / g->m + om * om * x[2 * i + 1] - 2 * om * v[2 * i];
    }
}

/* the axisymmetric state of radius rs: x = rs e_r, v = Omega D x (Eulerian) or 0 (rotating) */
static void circle_state(const ring *g, double om, int euler, double rs, double *y)
{
    const int n = g->n;
    for (int i = 0; i < n; ++i) y[2 * i] = rs * g->c[i], y[2 * i + 1] = rs * g->s[i];
    memset(y + 2 * n, 0, sizeof(double) * 2 * n);
    if (euler)
        for (int c = 0; c < 2; ++c) rt_cdiff_apply(RT_CDIFF_CENTRAL4, 1, n, g->h, y + c, 2, y + 2 * n + c, 2, om);
}

/* radial acceleration residual at slot 0 of the circle of radius rs */
static double radial_residual(const ring *g, ring_rhs rhs, double om, int euler, double rs, double *y, double *yd)
{
    circle_state(g, om, euler, rs, y);
    rhs(g, om, y, yd);
    return yd[2 * g->n]; /* slot 0: e_r = +x */
}

/*
 * Steady state by Newton on the radial balance of the circle; writes y and returns the scaled
 * residual of the whole 4n system: max(|dx/dt| / (|Omega| R), |dv/dt| / (T0 / m)), T0 / m the
 * acceleration a segment's pre-tension alone would give a node (the largest single term).
 */
static double steady_state(const ring *g, ring_rhs rhs, double om, int euler, double *y, double *rs_out)
{
    const int n4 = 4 * g->n;
    double *yd = malloc(sizeof(double) * n4);
    if (!yd) return INFINITY;
    double rs = g->p.R;
    const double d = 1e-7 * g->p.R;
    for (int it = 0; it < 50; ++it) {
        const double r0 = radial_residual(g, rhs, om, euler, rs, y, yd);
        const double rp = radial_residual(g, rhs, om, euler, rs + d, y, yd);
        const double rm = radial_residual(g, rhs, om, euler, rs - d, y, yd);
        const double step = -r0 / ((rp - rm) / (2 * d));
        rs += step;
        if (fabs(step) < 1e-14 * g->p.R) break;
    }
    radial_residual(g, rhs, om, euler, rs, y, yd);
    double ex = 0, ev = 0;
    for (int i = 0; i < 2 * g->n; ++i) {
        ex = fmax(ex, fabs(yd[i]));
        ev = fmax(ev, fabs(yd[2 * g->n + i]));
    }
    free(yd);
    *rs_out = rs;
    const double vs = fabs(om) * g->p.R, as = g->p.pb * g->p.R / g->m;
    return fmax(vs > 0 ? ex / vs : ex, ev / as);
}

/* a[i + j n4] = d yd_i / d y_j by central differences at y (positions dx_step, velocities dv_step) */
static void jacobian(const ring *g, ring_rhs rhs, double om, const double *y, double dx_step, double dv_step,
                     double *a)
{
    const int n4 = 4 * g->n;
    double *yp = malloc(sizeof(double) * n4), *fp = malloc(sizeof(double) * n4), *fm = malloc(sizeof(double) * n4);
    if (!yp || !fp || !fm) {
        free(yp), free(fp), free(fm);
        for (long i = 0; i < (long)n4 * n4; ++i) a[i] = NAN;
        return;
    }
    memcpy(yp, y, sizeof(double) * n4);
    for (int j = 0; j < n4; ++j) {
        const double d = j < 2 * g->n ? dx_step : dv_step;
        yp[j] = y[j] + d;
        rhs(g, om, yp, fp);
        yp[j] = y[j] - d;
        rhs(g, om, yp, fm);
        yp[j] = y[j];
        for (int i = 0; i < n4; ++i) a[i + (long)j * n4] = (fp[i] - fm[i]) / (2 * d);
    }
    free(yp), free(fp), free(fm);
}

typedef struct ring_mode {
    double f_hz;   /* ground-frame frequency */
    double re;     /* real part of the eigenvalue [1/s] */
    int k;         /* dominant harmonic of exp(i (k psi + w t)), w > 0; k < 0 forward */
    double purity; /* share of the displacement energy in harmonic k */
    double pabs;   /* share in harmonics k and -k (a degenerate pair at Omega = 0 mixes them) */
} ring_mode;

/* dominant harmonic of the position part of a complex eigenvector (vr + i vi), in the local basis */
static int dominant_harmonic(const ring *g, const double *vr, const double *vi, double *purity, double *pabs)
{
    const int n = g->n;
    double etot = 0, ebest = -1, *ek = malloc(sizeof(double) * n);
    int kbest = 0;
    if (!ek) return *purity = *pabs = 0, 0;
    for (int k = -n / 2 + 1; k <= n / 2; ++k) {
        double ur = 0, ui = 0, wr = 0, wi = 0;
        for (int i = 0; i < n; ++i) {
            const int q = (int)(((long)k * i % n + n) % n); /* exp(-i k psi_i) = c[q] - i s[q] */
            const double ec = g->c[q], es = -g->s[q];
            const double c = g->c[i], s = g->s[i];
            const double xr = vr[2 * i], zr = vr[2 * i + 1], xi = vi[2 * i], zi = vi[2 * i + 1];
            const double uur = xr * c + zr * s, uui = xi * c + zi * s;   /* radial */
            const double wwr = -xr * s + zr * c, wwi = -xi * s + zi * c; /* tangential */
            ur += uur * ec - uui * es, ui += uur * es + uui * ec;
            wr += wwr * ec - wwi * es, wi += wwr * es + wwi * ec;
        }
        const double e = ur * ur + ui * ui + wr * wr + wi * wi;
        ek[(k + n) % n] = e;
        etot += e;
        if (e > ebest) ebest = e, kbest = k;
    }
    const double eabs = kbest == 0 || 2 * kbest == n ? ebest : ebest + ek[(n - kbest) % n];
    *purity = etot > 0 ? ebest / etot : 0;
    *pabs = etot > 0 ? eabs / etot : 0;
    free(ek);
    return kbest;
}

/*
 * Modes below fmax_hz of the discrete ring at spin om (Eulerian, or rotating frame mapped to the
 * ground frame). Returns the number of modes written to out (at most maxm), -1 on failure.
 */
static int ring_modes(const ring *g, int euler, double om, double fmax_hz, ring_mode *out, int maxm, double *res_out,
                      double *rs_out)
{
    const int n4 = 4 * g->n;
    ring_rhs rhs = euler ? rhs_euler : rhs_rotating;
    double *y = malloc(sizeof(double) * n4);
    double *a = malloc(sizeof(double) * n4 * n4), *vr = malloc(sizeof(double) * n4 * n4);
    double *wr = malloc(sizeof(double) * n4), *wi = malloc(sizeof(double) * n4);
    int nm = -1;
    if (!y || !a || !vr || !wr || !wi) goto done;
    *res_out = steady_state(g, rhs, om, euler, y, rs_out);
    jacobian(g, rhs, om, y, 1e-7 * g->p.R, 1e-2, a);
    lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', n4, a, n4, wr, wi, NULL, 1, vr, n4);
    if (info != 0) {
        fprintf(stderr, "dgeev info %d\n", (int)info);
        goto done;
    }
    nm = 0;
    /* rotating frame: harmonics shift the frequency by -k Omega; allow for it in the band */
    const double wmax = 2 * M_PI * fmax_hz + (euler ? 0 : g->n * fabs(om));
    for (int j = 0; j < n4; ++j) {
        if (!(wi[j] > 0)) continue; /* one of each conjugate pair; its partner is column j + 1 */
        if (wi[j] <= wmax) {
            double pur, pabs;
            int k = dominant_harmonic(g, vr + (long)j * n4, vr + (long)(j + 1) * n4, &pur, &pabs);
            double w = wi[j];
            if (!euler) {
                w -= k * om; /* ground frame */
                if (w < 0) w = -w, k = -k;
            }
            if (w <= 2 * M_PI * fmax_hz && nm < maxm)
                out[nm++] = (ring_mode){w / (2 * M_PI), wr[j], k, pur, pabs};
        }
        ++j;
    }
done:
    free(y), free(a), free(vr), free(wr), free(wi);
    return nm;
}

/* forward and backward flexural frequencies of harmonic n among the modes (lowest two of |k| = n) */
static int pick_fb(const ring_mode *md, int nm, int n, double om, double *f, double *b, double *purity)
{
    int i1 = -1, i2 = -1;
    for (int i = 0; i < nm; ++i) {
        if (abs(md[i].k) != n) continue;
        if (i1 < 0 || md[i].f_hz < md[i1].f_hz) i2 = i1, i1 = i;
        else if (i2 < 0 || md[i].f_hz < md[i2].f_hz) i2 = i;
    }
    if (i1 < 0 || i2 < 0) return -1;
    if (om == 0) {
        *purity = fmin(md[i1].pabs, md[i2].pabs);
        *f = md[i1].f_hz, *b = md[i2].f_hz; /* degenerate pair */
        return 0;
    }
    if ((md[i1].k < 0) == (md[i2].k < 0)) return -1; /* both travel the same way: not a split pair */
    *purity = fmin(md[i1].purity, md[i2].purity);
    const int fi = md[i1].k < 0 ? i1 : i2, bi = fi == i1 ? i2 : i1;
    *f = md[fi].f_hz, *b = md[bi].f_hz;
    return 0;
}

/* ---- the analytic ring ---- */

/* steady radius and hoop tension of the continuous ring at spin om */
static void analytic_steady(const ring_par *p, double om, double *rs, double *ts)
{
    const double r0 = p->R / (1 + p->pb * p->R / p->EA);
    *rs = (p->EA + p->kr * p->R * p->R) / (p->EA / r0 - p->pb + p->kr * p->R - p->rhoA * p->R * om * om);
    *ts = p->EA * (*rs / r0 - 1);
}

/* forward and backward ground-frame frequencies [Hz] of the flexural branch of harmonic n */
static int analytic_fb(const ring_par *p, double om, int n, double *f, double *b)
{
    double rs, ts;
    analytic_steady(p, om, &rs, &ts);
    const double r0 = p->R / (1 + p->pb * p->R / p->EA);
    const double mt = p->rhoA * p->R, nn = n * n;
    const double ea = p->EA / r0, tr = ts / rs, ei = p->EI / (r0 * rs * rs);
    const double kuu = ea + tr * nn + ei * nn * nn - p->pb + p->kr * p->R;
    const double kww = ea * nn + tr + ei * nn - p->pb + p->kt * p->R;
    const double c = ea + tr + ei * nn - p->pb;
    const double au = kuu - mt * om * om, aw = kww - mt * om * om;
    /* m^2 w^4 - (m (au + aw) + 4 m^2 Om^2) w^2 + 4 m Om n c w + (au aw - n^2 c^2) = 0 */
    const double q[5] = {au * aw - nn * c * c, 4 * mt * om * n * c, -(mt * (au + aw) + 4 * mt * mt * om * om), 0,
                         mt * mt};
    /* roots: companion matrix of the polynomial in w / ws, then Newton on the original */
    const double ws = sqrt(au / mt);
    double cm[16] = {0}, rr[4], ri[4];
    for (int i = 0; i < 4; ++i) cm[0 + i * 4] = -q[3 - i] * pow(ws, 3 - i) / (q[4] * pow(ws, 4)); /* first row */
    for (int i = 1; i < 4; ++i) cm[i + (i - 1) * 4] = 1;
    if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', 4, cm, 4, rr, ri, NULL, 1, NULL, 1) != 0) return -1;
    double wabs[4];
    for (int i = 0; i < 4; ++i) {
        if (fabs(ri[i]) > 1e-6 * fabs(rr[i])) return -1; /* a complex root: unstable ring */
        double w = rr[i] * ws;
        for (int it = 0; it < 20; ++it) {
            const double pv = (((q[4] * w + q[3]) * w + q[2]) * w + q[1]) * w + q[0];
            const double dv = ((4 * q[4] * w + 3 * q[3]) * w + 2 * q[2]) * w + q[1];
            const double st = pv / dv;
            w -= st;
            if (fabs(st) < 1e-15 * fabs(w)) break;
        }
        wabs[i] = w;
    }
    /* the two roots of smallest magnitude are the flexural pair */
    for (int sweep = 0; sweep < 4; ++sweep)
        for (int i = 0; i + 1 < 4; ++i)
            if (fabs(wabs[i]) > fabs(wabs[i + 1])) {
                const double t = wabs[i];
                wabs[i] = wabs[i + 1], wabs[i + 1] = t;
            }
    const double wlo[2] = {wabs[0], wabs[1]};
    if (om == 0) {
        *f = *b = fabs(wlo[0]) / (2 * M_PI);
        return 0;
    }
    if ((wlo[0] < 0) == (wlo[1] < 0)) return -1;
    const double wneg = wlo[0] < 0 ? wlo[0] : wlo[1], wpos = wlo[0] < 0 ? wlo[1] : wlo[0];
    *f = fabs(wneg - n * om) / (2 * M_PI); /* w_ground = w_r - n Omega < 0: forward */
    *b = fabs(wpos - n * om) / (2 * M_PI);
    return 0;
}

/* relative change of the state matrix when the finite-difference steps are halved */
static double fd_step_check(const ring *g, double om)
{
    const int n4 = 4 * g->n;
    double *y = malloc(sizeof(double) * n4), *a1 = malloc(sizeof(double) * n4 * n4),
           *a2 = malloc(sizeof(double) * n4 * n4), rs, d = 0, nrm = 0;
    if (!y || !a1 || !a2) {
        free(y), free(a1), free(a2);
        return INFINITY;
    }
    steady_state(g, rhs_euler, om, 1, y, &rs);
    jacobian(g, rhs_euler, om, y, 1e-7 * g->p.R, 1e-2, a1);
    jacobian(g, rhs_euler, om, y, 0.5e-7 * g->p.R, 0.5e-2, a2);
    for (long i = 0; i < (long)n4 * n4; ++i) d += (a1[i] - a2[i]) * (a1[i] - a2[i]), nrm += a1[i] * a1[i];
    free(y), free(a1), free(a2);
    return sqrt(d / nrm);
}

/* observed order of convergence from the errors on meshes N and 2N */
static double order(double e1, double e2) { return log2(fabs(e1) / fabs(e2)); }

int main(void)
{
    const ring_par par = {.R = 0.3, .rhoA = 2.5, .EA = 1e6, .EI = 3.0, .pb = 2.5e5 * 0.15, .kr = 1e6, .kt = 5e5};
    enum { NMESH = 3, NOM = 2, NH = 5, MAXM = 200 };
    const int meshes[NMESH] = {64, 128, 256};
    const double oms[NOM] = {0.0, 100.0};
    const double om1 = oms[1];
    double fa[NOM][NH], ba[NOM][NH];               /* analytic */
    double fe[NMESH][NOM][NH], be[NMESH][NOM][NH]; /* Eulerian */
    double fl[NMESH][NH], bl[NMESH][NH];           /* rotating-frame Lagrangian at om1 */
    double rse[NMESH];                             /* Eulerian steady radius at om1 */
    static ring_mode md[MAXM];
    const clock_t t0 = clock();

    for (int o = 0; o < NOM; ++o)
        for (int n = 2; n <= 6; ++n)
            CHECK_MSG(analytic_fb(&par, oms[o], n, &fa[o][n - 2], &ba[o][n - 2]) == 0, "analytic n %d", n);
    double rsa, tsa;
    analytic_steady(&par, om1, &rsa, &tsa);
    fprintf(stderr, "analytic steady state at %.0f rad/s: Rs - R = %.5f mm, hoop tension %.1f N (%.1f N at rest)\n",
            om1, (rsa - par.R) * 1e3, tsa, par.pb * par.R);

    for (int im = 0; im < NMESH; ++im) {
        ring g;
        CHECK(ring_init(&g, &par, meshes[im]) == 0);
        if (im == 0) {
            const double dj = fd_step_check(&g, om1);
            fprintf(stderr, "N %d: halving the finite-difference steps changes the state matrix by %.2e (rel., Frobenius)\n",
                    g.n, dj);
            CHECK_MSG(dj < 1e-6, "FD Jacobian step sensitivity %.3g", dj);
        }
        /* passes: Eulerian at each spin, then the rotating-frame Lagrangian at om1 */
        for (int pass = 0; pass < NOM + 1; ++pass) {
            const int euler = pass < NOM;
            const double om = euler ? oms[pass] : om1;
            double res = INFINITY, rs = NAN;
            const int nm = ring_modes(&g, euler, om, 400.0, md, MAXM, &res, &rs);
            CHECK_MSG(nm > 0, "N %d: no modes", g.n);
            fprintf(stderr, "N %3d %-8s Omega %5.1f: steady Rs - R = %.5f mm, residual %.1e, %d modes < 400 Hz\n", g.n,
                    euler ? "Eulerian" : "rotating", om, (rs - par.R) * 1e3, res, nm);
            /* round-off floor of the residual: eps EA / T0 R / L0 ~ 1e-12 at N = 256 */
            CHECK_MSG(res < 1e-10, "steady residual %.3g", res);
            if (euler && om == om1) rse[im] = rs;
            for (int n = 2; n <= 6; ++n) {
                double f = NAN, b = NAN, pur = 0;
                CHECK_MSG(pick_fb(md, nm, n, om, &f, &b, &pur) == 0, "N %d Omega %g: no F/B pair for n = %d", g.n,
                          om, n);
                CHECK_MSG(pur > 0.999999, "N %d n %d: harmonic purity %.9f", g.n, n, pur);
                if (om == 0) CHECK_MSG(fabs(f - b) < 1e-9 * f, "Omega 0, n %d: F %.12g != B %.12g", n, f, b);
                if (euler) fe[im][pass][n - 2] = f, be[im][pass][n - 2] = b;
                else fl[im][n - 2] = f, bl[im][n - 2] = b;
            }
            /* undamped conservative gyroscopic system, CENTRAL4 skew: eigenvalues on the imaginary axis */
            double remax = 0;
            for (int i = 0; i < nm; ++i) remax = fmax(remax, fabs(md[i].re) / (2 * M_PI * md[i].f_hz));
            CHECK_MSG(remax < 1e-6, "max |Re lambda| / |Im lambda| = %.3g", remax);
        }
        ring_free(&g);
    }

    /* steady expansion: the discrete radius converges to the analytic one */
    fprintf(stderr, "steady radius at %.0f rad/s, (Rs - R) relative to the analytic:", om1);
    for (int im = 0; im < NMESH; ++im) fprintf(stderr, " N %d %.2e", meshes[im], (rse[im] - par.R) / (rsa - par.R) - 1);
    fputc('\n', stderr);
    for (int im = 0; im < NMESH; ++im) {
        const double e = fabs((rse[im] - par.R) / (rsa - par.R) - 1);
        CHECK_MSG(e < 1e-3, "N %d: steady expansion off by %.3g", meshes[im], e);
        if (im) CHECK(e < fabs((rse[im - 1] - par.R) / (rsa - par.R) - 1) / 3);
    }

    /* the table; err = discrete / analytic - 1; p = observed order between N and 2N */
    for (int o = 0; o < NOM; ++o) {
        fprintf(stderr, "\nOmega = %.0f rad/s: ground-frame frequencies [Hz], analytic and Eulerian discrete\n", oms[o]);
        fprintf(stderr, " n br  analytic |");
        for (int im = 0; im < NMESH; ++im) fprintf(stderr, "  N=%-3d      err |", meshes[im]);
        fprintf(stderr, "  p(64,128) p(128,256) | Richardson err%s\n", o ? " | rotating-frame Richardson err" : "");
        for (int n = 2; n <= 6; ++n)
            for (int br = 0; br < 2; ++br) {
                if (o == 0 && br == 1) continue; /* F = B at rest */
                const int q = n - 2;
                const double a = br ? ba[o][q] : fa[o][q];
                double e[NMESH];
                fprintf(stderr, " %d  %c %9.4f |", n, o == 0 ? '=' : br ? 'B' : 'F', a);
                for (int im = 0; im < NMESH; ++im) {
                    const double d = br ? be[im][o][q] : fe[im][o][q];
                    e[im] = d / a - 1;
                    fprintf(stderr, " %9.4f %8.1e |", d, e[im]);
                }
                const double d1 = br ? be[1][o][q] : fe[1][o][q], d2 = br ? be[2][o][q] : fe[2][o][q];
                const double rich = ((4 * d2 - d1) / 3) / a - 1;
                fprintf(stderr, "   %6.3f    %6.3f    | %9.1e", order(e[0], e[1]), order(e[1], e[2]), rich);
                if (o) {
                    /* the same without the transport operator: the rotating-frame Lagrangian ring */
                    const double l1 = br ? bl[1][q] : fl[1][q], l2 = br ? bl[2][q] : fl[2][q];
                    const double richl = ((4 * l2 - l1) / 3) / a - 1;
                    fprintf(stderr, "      | %9.1e", richl);
                    CHECK_MSG(fabs(richl) < 1e-5, "rotating frame n %d: Richardson error %.3g", n, richl);
                }
                fputc('\n', stderr);
                /* acceptance: within 0.5 % on the finest mesh */
                CHECK_MSG(fabs(e[NMESH - 1]) < 5e-3, "Omega %g n %d %c: error %.3g", oms[o], n, br ? 'B' : 'F',
                          e[NMESH - 1]);
                /* second-order convergence of the ring's discretisation (segments, turning angles) */
                for (int im = 0; im + 1 < NMESH; ++im) {
                    CHECK(fabs(e[im + 1]) < fabs(e[im]));
                    const double p = order(e[im], e[im + 1]);
                    CHECK_MSG(p > 1.75 && p < 2.25, "Omega %g n %d %c: order %.3f between N %d and %d", oms[o], n,
                              br ? 'B' : 'F', p, meshes[im], meshes[im + 1]);
                }
                /* the h^2 term removed, what is left is the h^4 error of CENTRAL4 (about -1/3 of the
                   Eulerian / rotating-frame gap at N = 128 below, 5e-5 for n = 6) */
                CHECK_MSG(fabs(rich) < 1e-4, "Omega %g n %d: Richardson error %.3g", oms[o], n, rich);
            }
    }

    /* the Eulerian transport (CENTRAL4) against the rotating frame: 4th order */
    fprintf(stderr, "\nOmega = %.0f rad/s: Eulerian / rotating-frame Lagrangian - 1 (same N)\n", om1);
    fprintf(stderr, " n br |");
    for (int im = 0; im < NMESH; ++im) fprintf(stderr, "    N=%-3d  |", meshes[im]);
    fprintf(stderr, " p(64,128) p(128,256)\n");
    for (int n = 2; n <= 6; ++n)
        for (int br = 0; br < 2; ++br) {
            const int q = n - 2;
            double e[NMESH];
            fprintf(stderr, " %d  %c  |", n, br ? 'B' : 'F');
            for (int im = 0; im < NMESH; ++im) {
                e[im] = br ? be[im][1][q] / bl[im][q] - 1 : fe[im][1][q] / fl[im][q] - 1;
                fprintf(stderr, " %10.2e |", e[im]);
            }
            fprintf(stderr, "  %6.3f    %6.3f\n", order(e[0], e[1]), order(e[1], e[2]));
            for (int im = 0; im + 1 < NMESH; ++im) {
                const double p = order(e[im], e[im + 1]);
                CHECK_MSG(p > 3.7 && p < 4.3, "n %d %c: transport order %.3f between N %d and %d", n,
                          br ? 'B' : 'F', p, meshes[im], meshes[im + 1]);
            }
        }

    /* kinematic bound of the split: 2 (n - 1) Omega <= 2 pi (F - B) <= 2 (n + 1) Omega */
    fprintf(stderr, "\nsplit at %.0f rad/s: 2 pi (F - B) / (2 Omega) [bound n - 1 .. n + 1]; geometric mean / standing - 1\n",
            om1);
    for (int n = 2; n <= 6; ++n) {
        const int q = n - 2;
        const double sa = 2 * M_PI * (fa[1][q] - ba[1][q]) / (2 * om1);
        const double sd = 2 * M_PI * (fe[NMESH - 1][1][q] - be[NMESH - 1][1][q]) / (2 * om1);
        const double ga = sqrt(fa[1][q] * ba[1][q]) / fa[0][q] - 1;
        const double gd = sqrt(fe[NMESH - 1][1][q] * be[NMESH - 1][1][q]) / fe[NMESH - 1][0][q] - 1;
        fprintf(stderr, " n %d: analytic %.4f, N=%d %.4f; geometric mean %+.4f (analytic) %+.4f (N=%d)\n", n, sa,
                meshes[NMESH - 1], sd, ga, gd, meshes[NMESH - 1]);
        CHECK_MSG(fabs(gd) < 0.02, "n %d: geometric mean of F and B off the standing frequency by %.3g", n, gd);
        CHECK_MSG(sa >= n - 1 && sa <= n + 1, "analytic split n %d: %.4f", n, sa);
        for (int im = 0; im < NMESH; ++im) {
            const double s = 2 * M_PI * (fe[im][1][q] - be[im][1][q]) / (2 * om1);
            CHECK_MSG(s >= n - 1 && s <= n + 1, "N %d split n %d: %.4f", meshes[im], n, s);
        }
    }
    fprintf(stderr, "time %.1f s\n", (double)(clock() - t0) / CLOCKS_PER_SEC);
    CHECK_DONE();
}
