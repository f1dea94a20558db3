/* Mode names from shapes: circumferential harmonics and mid-plane symmetry. */
#include "mode_shape.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* rim-frame displacement of free node f: radial, tangential (direction of increasing theta), lateral */
static void node_rty(const rt_mesh *m, const double R[9], double phi, const double *u, int node, double out[3])
{
    const double *w = &u[3 * m->free_of_node[node]];
    /* world -> carrier: R^T w; carrier -> rim: rotate by -phi about y */
    double c[3];
    for (int a = 0; a < 3; ++a) c[a] = R[3 * a + 0] * w[0] + R[3 * a + 1] * w[1] + R[3 * a + 2] * w[2];
    const double cp = cos(phi), sp = sin(phi);
    /* rotation about +y by phi maps rim (x, z) to carrier (x cp + z sp, -x sp + z cp) */
    const double rx = cp * c[0] - sp * c[2], rz = sp * c[0] + cp * c[2];
    const double *X = &m->X[3 * node];
    const double r = hypot(X[0], X[2]);
    const double s = X[0] / r, co = X[2] / r; /* X = (r sin th, y, r cos th) */
    out[0] = s * rx + co * rz;
    out[1] = co * rx - s * rz;
    out[2] = c[1];
}

void rt_mode_classify(const rt_mesh *m, const double R[9], double phi, const double *u, rt_mode_class *c)
{
    memset(c, 0, sizeof *c);
    const int nc = m->nc, nl = m->nl, nh = nc / 2 + 1;
    /* harmonic energy per order: in-plane symmetric, in-plane antisymmetric parts */
    double *Ein = calloc((size_t)nh, sizeof *Ein), *Eout = calloc((size_t)nh, sizeof *Eout);
    double *Erad = calloc((size_t)nh, sizeof *Erad);
    double *prof = calloc((size_t)nl * 2, sizeof *prof); /* cos/sin amplitude of u_r per row at the dominant n */
    if (!Ein || !Eout || !Erad || !prof) {
        free(Ein), free(Eout), free(Erad), free(prof);
        snprintf(c->name, sizeof c->name, "unnamed");
        return;
    }
    /* symmetric / antisymmetric parts pair row j with its mirror nl-1-j: a symmetric (in-plane)
     * mode has u_r, u_t even and u_y odd about the mid-plane */
    for (int j = 1; j < nl - 1; ++j) {
        const int jm = nl - 1 - j;
        for (int n = 0; n < nh; ++n) {
            double a[6] = {0}; /* cos/sin sums of the symmetric r,t,y parts */
            double b[6] = {0}; /* antisymmetric parts */
            double mass = 0.0;
            for (int i = 0; i < nc; ++i) {
                const int id = rt_node_id(m, i, j), idm = rt_node_id(m, i, jm);
                double d[3], dm[3];
                node_rty(m, R, phi, u, id, d);
                node_rty(m, R, phi, u, idm, dm);
                const double sym[3] = {0.5 * (d[0] + dm[0]), 0.5 * (d[1] + dm[1]), 0.5 * (d[2] - dm[2])};
                const double anti[3] = {0.5 * (d[0] - dm[0]), 0.5 * (d[1] - dm[1]), 0.5 * (d[2] + dm[2])};
                const double th = 2.0 * M_PI * n * (i + m->phase) / nc, cs = cos(th), sn = sin(th);
                for (int q = 0; q < 3; ++q) {
                    a[2 * q] += sym[q] * cs, a[2 * q + 1] += sym[q] * sn;
                    b[2 * q] += anti[q] * cs, b[2 * q + 1] += anti[q] * sn;
                }
                mass += m->mass[id];
            }
            mass /= nc;
            const double wsum = (n == 0 || 2 * n == nc) ? 1.0 : 0.5; /* Parseval weight */
            double es = 0, ea = 0, er = 0;
            for (int q = 0; q < 2; ++q) { /* in-plane parts of the symmetric field, out-of-plane of the antisymmetric */
                es += a[2 * q] * a[2 * q] + a[2 * q + 1] * a[2 * q + 1];
                ea += b[2 * q] * b[2 * q] + b[2 * q + 1] * b[2 * q + 1];
            }
            er = a[0] * a[0] + a[1] * a[1];
            /* out-of-plane motion: the lateral part of the symmetric field belongs to in-plane
             * modes (Poisson breathing of the sidewall), the antisymmetric one to lateral modes */
            es += a[4] * a[4] + a[5] * a[5];
            ea += b[4] * b[4] + b[5] * b[5];
            Ein[n] += wsum * mass * es;
            Eout[n] += wsum * mass * ea;
            Erad[n] += wsum * mass * er;
        }
    }
    double best = -1.0;
    for (int n = 0; n < nh; ++n) {
        if (Ein[n] + Eout[n] > best) best = Ein[n] + Eout[n], c->harmonic = n;
    }
    const int n = c->harmonic;
    const double En = Ein[n] + Eout[n];
    c->symmetric = En > 0 ? Ein[n] / En : 0.0;
    c->inplane = c->symmetric;
    c->radial = En > 0 ? Erad[n] / En : 0.0;
    /* cross-section shape at the dominant order: the projection of the dominant component on
     * the harmonic, row by row */
    const int sym = c->symmetric >= 0.5;
    int comp = 0; /* 0 radial, 1 tangential, 2 lateral */
    if (!sym) comp = 2;
    else if (c->radial < 0.5) comp = 1;
    double amax = 0.0;
    double ref_c = 0, ref_s = 0;
    for (int j = 0; j < nl; ++j) {
        double pc = 0, ps = 0;
        if (j > 0 && j < nl - 1)
            for (int i = 0; i < nc; ++i) {
                double d[3];
                node_rty(m, R, phi, u, rt_node_id(m, i, j), d);
                const double th = 2.0 * M_PI * n * (i + m->phase) / nc;
                pc += d[comp] * cos(th), ps += d[comp] * sin(th);
            }
        prof[2 * j] = pc, prof[2 * j + 1] = ps;
        if (pc * pc + ps * ps > amax) amax = pc * pc + ps * ps, ref_c = pc, ref_s = ps;
    }
    /* sign of each row's amplitude along the phase of the largest one; count changes over the
     * rows carrying more than 10 % of the peak amplitude */
    int changes = 0, last = 0;
    for (int j = 1; j < nl - 1; ++j) {
        const double pr = prof[2 * j] * ref_c + prof[2 * j + 1] * ref_s;
        if (pr * pr < 0.01 * amax * amax) continue;
        const int sg = pr > 0 ? 1 : -1;
        if (last && sg != last) ++changes;
        last = sg;
    }
    c->meridional = 1 + changes;
    char base[16];
    if (sym) {
        if (n == 0) snprintf(base, sizeof base, "%s", c->radial >= 0.5 ? "breathing" : "rotation");
        else snprintf(base, sizeof base, "R%d", n);
    } else {
        if (n == 0) snprintf(base, sizeof base, "lateral");
        else if (n == 1) snprintf(base, sizeof base, "yaw/camber");
        else snprintf(base, sizeof base, "L%d", n);
    }
    if (c->meridional > 1) snprintf(c->name, sizeof c->name, "%s.%d", base, c->meridional);
    else snprintf(c->name, sizeof c->name, "%s", base);
    free(Ein), free(Eout), free(Erad), free(prof);
}
