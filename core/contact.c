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

/* One element's normal and tangential forces, added to f at its cell's nodes (theory §6).
 * zb_in: its bristle deflection (road-frame x, y). h > 0: the bristle is stepped by backward
 * Euler over h from zb_in, z = (zb_in + h s) / (1 + h lambda) with the slip s and rate lambda of
 * this evaluation, and the force uses that z (zb_out: the new deflection); h = 0: zb_in is the
 * state and zb_out its rate. Returns the road's status. */
static int tread_element_forces(const rt_mesh *m, const rt_tyre_params *p, const rt_road *road,
                                const rt_road_patch *patch, const rt_ground_state *gs, double t, int ei,
                                const double *x, const double *v, const double *zb_in, double h, rt_road_hint *hint,
                                double *f, double *zb_out, rt_tread_state *st, rt_contact_totals *tot)
{
    const double th = m->tread_thickness, eps = p->contact_smoothing;
    const double kn = p->tread_normal_stiffness, chc = p->tread_normal_damping;
    const double ks = p->tread_shear_stiffness, cs = p->tread_shear_damping;
    const double vsm = p->slip_velocity_smoothing;
    const double *R = gs->R; /* road -> world, column-major */
    int status = ROTYRE_OK;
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
    /* outward shell normal and its rate; the tread tip sits th outside the mid-surface */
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
        tip[k] = xs[k] + th * nv[k];
        tipv[k] = vs[k] + th * nd[k];
    }
    rt_contact_sample cs_ = {0};
    int rs = rt_road_contact(road, gs, t, tip, hint, &cs_);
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
    double z0 = zb_in[0], z1 = zb_in[1];
    if (h > 0) {
        z0 = (z0 + h * sx) / (1.0 + h * lam);
        z1 = (z1 + h * sy) / (1.0 + h * lam);
    }
    const double zd0 = sx - lam * z0, zd1 = sy - lam * z1;
    if (zb_out) {
        if (h > 0) zb_out[0] = z0, zb_out[1] = z1;
        else zb_out[0] = zd0, zb_out[1] = zd1;
    }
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
        st->fn = fn;
        memcpy(st->ft, ft, sizeof ft);
        memcpy(st->p, tip, sizeof tip);
        st->pen = pen;
        st->slip[0] = sx, st->slip[1] = sy;
    }
    if (tot) {
        for (int k = 0; k < 3; ++k) tot->force[k] += F[k];
        if (pen > 0) tot->in_contact++;
        tot->fn_sum += fn;
        for (int k = 0; k < 3; ++k) tot->fn_point[k] += fn * tip[k], tot->fn_normal[k] += fn * cs_.n[k];
    }
    return status;
}

int tread_contact_forces(const rt_mesh *m, const rt_tyre_params *p, const rt_road *road,
                         const rt_road_patch *patch, const rt_ground_state *gs, double t, const double *x, const double *v,
                         const double *zb, rt_road_hint *hints, double *f, double *zbdot,
                         rt_tread_state *st, rt_contact_totals *tot)
{
    int status = ROTYRE_OK;
    if (tot) memset(tot, 0, sizeof *tot);
    for (int ei = 0; ei < m->ntread; ++ei) {
        const int rs = tread_element_forces(m, p, road, patch, gs, t, ei, x, v, &zb[2 * ei], 0.0,
                                            hints ? &hints[ei] : NULL, f, zbdot ? &zbdot[2 * ei] : NULL,
                                            st ? &st[ei] : NULL, tot);
        if (rs != ROTYRE_OK) status = rs;
    }
    return status;
}

int tread_contact_step(const rt_mesh *m, const rt_tyre_params *p, const rt_road *road, const rt_ground_state *gs,
                       double t, int nelem, const int *elem, const double *x, const double *v, const double *zb_old,
                       double h, rt_road_hint *hints, double *f, double *zb_new, rt_tread_state *st,
                       rt_contact_totals *tot)
{
    int status = ROTYRE_OK;
    if (tot) memset(tot, 0, sizeof *tot);
    for (int k = 0; k < nelem; ++k) {
        const int rs = tread_element_forces(m, p, road, NULL, gs, t, elem[k], x, v, &zb_old[2 * k], h,
                                            hints ? &hints[k] : NULL, f, &zb_new[2 * k], st ? &st[k] : NULL, tot);
        if (rs != ROTYRE_OK) status = rs;
    }
    return status;
}

void tread_footprint_extent(int n, const rt_tread_state *st, const rt_tread_elem *elems, const int *idx, double pitch_x,
                            double pitch_y, double *len, double *wid)
{
    double pmax = 0.0;
    for (int k = 0; k < n; ++k) pmax = fmax(pmax, st[k].fn / elems[idx ? idx[k] : k].area);
    double xmin = 1e30, xmax = -1e30, ymin = 1e30, ymax = -1e30;
    for (int k = 0; k < n; ++k) {
        const double pr = st[k].fn / elems[idx ? idx[k] : k].area;
        /* a pressure below 2 % of the peak is the smoothing tail at the edge, not footprint */
        if (pr <= 0.0 || pr < 0.02 * pmax) continue;
        xmin = fmin(xmin, st[k].p[0]), xmax = fmax(xmax, st[k].p[0]);
        ymin = fmin(ymin, st[k].p[1]), ymax = fmax(ymax, st[k].p[1]);
    }
    *len = xmax >= xmin ? xmax - xmin + pitch_x : 0.0;
    *wid = ymax >= ymin ? ymax - ymin + pitch_y : 0.0;
}
