/* Brush contact: normal law, LuGre bristles, force distribution to the shell nodes. */
#include "contact.h"

#include <math.h>
#include <string.h>

#include "rotyre/rotyre.h"
#include "vec3.h"


/* C1 ramp: 0 below -e, (d+e)^2/(4e) inside, d above e */
static inline double ramp(double d, double e)
{
    if (d <= -e) return 0.0;
    if (d >= e) return d;
    return (d + e) * (d + e) / (4.0 * e);
}

int tread_contact_forces(const rt_mesh *m, const rt_tyre_params *p, const rt_road *road,
                         const rt_road_patch *patch, const rt_ground_state *gs, double t, const double *x, const double *v,
                         const double *zb, rt_road_hint *hints, double *f, double *zbdot,
                         rt_tread_state *st, rt_contact_totals *tot)
{
    const double h = m->tread_thickness, eps = p->contact_smoothing;
    const double kn = p->tread_normal_stiffness, chc = p->tread_normal_damping;
    const double ks = p->tread_shear_stiffness, cs = p->tread_shear_damping;
    const double vsm = p->slip_velocity_smoothing;
    const double *R = gs->R; /* road -> world, column-major */
    int status = ROTYRE_OK;
    if (tot) memset(tot, 0, sizeof *tot);
    for (int ei = 0; ei < m->ntread; ++ei) {
        const rt_tread_elem *te = &m->tread[ei];
        const rt_cell *c = &m->cells[te->cell];
        double xs[3] = {0, 0, 0}, vs[3] = {0, 0, 0}, g1[3] = {0, 0, 0}, g2[3] = {0, 0, 0};
        double h1[3] = {0, 0, 0}, h2[3] = {0, 0, 0};
        for (int n = 0; n < 4; ++n) {
            const double *xn = &x[3 * c->node[n]], *vn = &v[3 * c->node[n]];
            for (int k = 0; k < 3; ++k) {
                xs[k] += te->N[n] * xn[k], vs[k] += te->N[n] * vn[k];
                g1[k] += te->dN[n][0] * xn[k], g2[k] += te->dN[n][1] * xn[k];
                h1[k] += te->dN[n][0] * vn[k], h2[k] += te->dN[n][1] * vn[k];
            }
        }
        /* outward shell normal and its rate; the tread tip sits h outside the mid-surface */
        double mv[3], a[3], b[3];
        cross3(g2, g1, mv);
        const double mn = sqrt(dot3(mv, mv));
        double nv[3], nd[3], md[3];
        cross3(h2, g1, a);
        cross3(g2, h1, b);
        for (int k = 0; k < 3; ++k) nv[k] = mv[k] / mn, md[k] = a[k] + b[k];
        const double mdn = dot3(md, nv);
        double tip[3], tipv[3];
        for (int k = 0; k < 3; ++k) {
            nd[k] = (md[k] - mdn * nv[k]) / mn;
            tip[k] = xs[k] + h * nv[k];
            tipv[k] = vs[k] + h * nd[k];
        }
        rt_contact_sample cs_ = {0};
        int rs = rt_road_contact(road, gs, t, tip, hints ? &hints[ei] : NULL, &cs_);
        if (rs != ROTYRE_OK) {
            status = rs;
            cs_.gap = 1.0; /* no contact where the road is undefined; the caller reports */
            cs_.n[0] = R[6], cs_.n[1] = R[7], cs_.n[2] = R[8];
            memset(cs_.v, 0, sizeof cs_.v);
            cs_.mu = 1.0;
        } else if (patch) {
            rt_road_patch_apply(patch, tip, &cs_); /* the linear model's road-patch inputs */
        }
        const double pen = -cs_.gap;
        double rel[3];
        for (int k = 0; k < 3; ++k) rel[k] = tipv[k] - cs_.v[k];
        const double vn_rel = dot3(rel, cs_.n);
        double vt[3];
        for (int k = 0; k < 3; ++k) vt[k] = rel[k] - vn_rel * cs_.n[k];
        /* normal force: ramp in penetration, Hunt-Crossley damping, never pulling */
        double fn = 0.0;
        const double s = ramp(pen, eps);
        if (s > 0) {
            const double u = ramp(1.0 - chc * vn_rel, 0.1); /* d(pen)/dt = -vn_rel */
            fn = te->area * kn * s * u;
        }
        /* slip velocity in road-frame x/y; the bristle state lives in those components */
        const double sx = R[0] * vt[0] + R[1] * vt[1] + R[2] * vt[2];
        const double sy = R[3] * vt[0] + R[4] * vt[1] + R[5] * vt[2];
        const double speed = sqrt(sx * sx + sy * sy + vsm * vsm) - vsm;
        const double mu = cs_.mu * (p->mu_sliding + (p->mu_static - p->mu_sliding) *
                                                        exp(-(speed / p->stribeck_velocity) * (speed / p->stribeck_velocity)));
        /* LuGre rate |v| / z_sat with the saturation deflection z_sat = mu Fn / (ks A); off
         * contact z_sat -> 0 and the rate is capped at RT_BRISTLE_RATE_MAX, so the bristle
         * relaxes within tens of microseconds without making the system arbitrarily stiff */
        const double f_floor = 1e-9 * te->area * kn * eps;
        const double lam_c = speed * ks * te->area / (mu * fn + f_floor);
        const double lam = lam_c * RT_BRISTLE_RATE_MAX / (lam_c + RT_BRISTLE_RATE_MAX);
        const double z0 = zb[2 * ei], z1 = zb[2 * ei + 1];
        const double zd0 = sx - lam * z0, zd1 = sy - lam * z1;
        if (zbdot) zbdot[2 * ei] = zd0, zbdot[2 * ei + 1] = zd1;
        /* tangential force on the tyre, road-frame x/y, gated by the normal force so that a
         * bristle off the road (not yet relaxed) pushes nothing */
        const double gate = fn / (fn + 1e-3 * te->area * kn * eps);
        const double fx = -gate * (te->area * (ks * z0 + cs * zd0) + p->friction_viscous * fn * sx);
        const double fy = -gate * (te->area * (ks * z1 + cs * zd1) + p->friction_viscous * fn * sy);
        double ft[3];
        for (int k = 0; k < 3; ++k) ft[k] = R[k] * fx + R[3 + k] * fy;
        const double ftn = dot3(ft, cs_.n);
        double F[3];
        for (int k = 0; k < 3; ++k) {
            ft[k] -= ftn * cs_.n[k];
            F[k] = fn * cs_.n[k] + ft[k];
        }
        for (int n = 0; n < 4; ++n) {
            double *fnode = &f[3 * c->node[n]];
            for (int k = 0; k < 3; ++k) fnode[k] += te->N[n] * F[k];
        }
        if (st) {
            rt_tread_state *o = &st[ei];
            o->fn = fn;
            memcpy(o->ft, ft, sizeof ft);
            memcpy(o->p, tip, sizeof tip);
            o->pen = pen;
            o->slip[0] = sx, o->slip[1] = sy;
        }
        if (tot) {
            for (int k = 0; k < 3; ++k) tot->force[k] += F[k];
            if (pen > 0) tot->in_contact++;
            tot->fn_sum += fn;
            for (int k = 0; k < 3; ++k) tot->fn_point[k] += fn * tip[k], tot->fn_normal[k] += fn * cs_.n[k];
        }
    }
    return status;
}
