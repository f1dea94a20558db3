/* The fast tyre: reduced carcass, nonlinear contact, fixed-step BDF2 (docs/theory.md §19.4). */
#include "fast_model.h"

#include <cblas.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"
#include "vec3.h"

/* Newton stops when no active node moves by more than this in an iteration [m] and no bristle
 * deflection changes by more than RT_FAST_BRISTLE_TOL */
#define RT_FAST_NEWTON_TOL 1e-10
#define RT_FAST_BRISTLE_TOL 1e-8
#define RT_FAST_NEWTON_MAX 40
/* iterations after which the iteration matrix is refreshed at the iterate (once a step) when an
 * iteration still takes off less than 70 % of the motion */
#define RT_FAST_REFRESH_AFTER 6

static void iter_free(rt_fast_iter *im)
{
    free(im->lu), free(im->piv), free(im->kg), free(im->x);
    memset(im, 0, sizeof *im);
}

static int iter_alloc(rt_fast_iter *im, int N, int m)
{
    im->lu = malloc((size_t)N * N * sizeof *im->lu), im->piv = malloc((size_t)N * sizeof *im->piv);
    im->kg = malloc((size_t)m * N * sizeof *im->kg), im->x = malloc((size_t)N * m * sizeof *im->x);
    return im->lu && im->piv && im->kg && im->x ? 0 : -1;
}

static void iter_copy(rt_fast_iter *dst, const rt_fast_iter *src, int N, int m)
{
    memcpy(dst->lu, src->lu, (size_t)N * N * sizeof *dst->lu), memcpy(dst->piv, src->piv, (size_t)N * sizeof *dst->piv);
    memcpy(dst->kg, src->kg, (size_t)m * N * sizeof *dst->kg), memcpy(dst->x, src->x, (size_t)N * m * sizeof *dst->x);
}

void rt_fast_model_free(rt_fast_model *F)
{
    if (!F) return;
    free(F->q), free(F->q1), free(F->q2), free(F->zb), free(F->tread), free(F->x), free(F->v), free(F->f), free(F->zb_new);
    free(F->zb_in), free(F->g), free(F->res), free(F->u), free(F->qi), free(F->gp), free(F->dq);
    iter_free(&F->iter[0]), iter_free(&F->iter[1]);
    free(F->hints), free(F->qn), free(F->zn), free(F->gl), free(F->rn), free(F->vn);
    memset(F, 0, sizeof *F);
}

/* a prescribed spin: its row of the iteration matrix out (N x N, before the factorisation) the identity's */
static void spin_row(const rt_fast_model *F, double *out)
{
    const int N = F->O->N, s = 2 * F->O->m;
    if (!F->spin_prescribed || F->O->nr < 1) return;
    for (int k = 0; k < N; ++k) out[(size_t)N * k + s] = k == s ? 1.0 : 0.0;
}

/* im: M = I - c (A + G kg) from im->kg, its LU and X = M^-1 G; 0, or -1 when M is singular */
static int iteration_factor(const rt_fast_model *F, double c, rt_fast_iter *im)
{
    const rt_fast_op *O = F->O;
    const int N = O->N, m = O->m;
    double *out = im->lu;
    for (size_t k = 0; k < (size_t)N * N; ++k) out[k] = -c * O->A[k];
    for (int j = 0; j < N; ++j)
        for (int i = 0; i < m; ++i) out[(size_t)N * j + m + i] -= c * im->kg[(size_t)m * j + i];
    for (int k = 0; k < N; ++k) out[(size_t)N * k + k] += 1.0;
    spin_row(F, out);
    if (LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, N, N, out, N, im->piv) != 0) return -1;
    memset(im->x, 0, (size_t)N * m * sizeof *im->x);
    for (int j = 0; j < m; ++j) im->x[(size_t)N * j + m + j] = 1.0;
    return LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', N, m, out, N, im->piv, im->x, N) == 0 ? 0 : -1;
}

/* im for the step coefficient c with the operating point's contact tangent (the zeta rows of Ac:
 * the contact loads the velocities only) */
static int iteration_matrix(const rt_fast_model *F, double c, rt_fast_iter *im)
{
    const rt_fast_op *O = F->O;
    const int N = O->N, m = O->m;
    for (int j = 0; j < N; ++j)
        for (int i = 0; i < m; ++i) im->kg[(size_t)m * j + i] = O->Ac[(size_t)N * j + m + i];
    return iteration_factor(F, c, im);
}

int rt_fast_model_init(rt_fast_model *F, const rt_fast_op *O, const rt_model *md, const rt_road *road, double t0,
                       double h, rt_err *e)
{
    memset(F, 0, sizeof *F);
    const rt_fast_basis *B = O->B;
    if (!(h > 0)) return rt_err_set(e, ROTYRE_E_ARG, "fast model: step %g s", h);
    if (md->mesh.nall != B->nall) return rt_err_set(e, ROTYRE_E_ARG, "fast model: the basis is of another mesh");
    if (!road) return rt_err_set(e, ROTYRE_E_ARG, "fast model: no road");
    F->O = O, F->B = B, F->md = md, F->road = road, F->h = h, F->t = t0;
    const int N = O->N, m = B->m, na = B->nact, nall = B->nall;
    F->q = calloc((size_t)N, sizeof *F->q), F->q1 = calloc((size_t)N, sizeof *F->q1);
    F->q2 = calloc((size_t)N, sizeof *F->q2);
    F->qi = malloc((size_t)N * sizeof *F->qi), F->res = malloc((size_t)N * sizeof *F->res);
    F->gl = malloc((size_t)m * sizeof *F->gl);
    F->g = malloc((size_t)m * sizeof *F->g), F->u = malloc(3 * (size_t)B->nnode * sizeof *F->u);
    F->rn = malloc(3 * (size_t)B->nnode * sizeof *F->rn), F->vn = malloc(3 * (size_t)B->nnode * sizeof *F->vn);
    F->zb = malloc(2 * (size_t)(na ? na : 1) * sizeof *F->zb), F->zb_new = malloc(2 * (size_t)(na ? na : 1) * sizeof *F->zb_new);
    F->zb_in = malloc(2 * (size_t)(na ? na : 1) * sizeof *F->zb_in);
    F->qn = malloc((size_t)N * sizeof *F->qn), F->zn = malloc(2 * (size_t)(na ? na : 1) * sizeof *F->zn);
    F->tread = calloc((size_t)(na ? na : 1), sizeof *F->tread), F->hints = calloc((size_t)(na ? na : 1), sizeof *F->hints);
    F->x = malloc(3 * (size_t)nall * sizeof *F->x), F->v = malloc(3 * (size_t)nall * sizeof *F->v);
    F->f = calloc(3 * (size_t)nall, sizeof *F->f);
    F->gp = malloc((size_t)m * sizeof *F->gp), F->dq = malloc((size_t)N * sizeof *F->dq);
    const int iter_bad = iter_alloc(&F->iter[0], N, m) | iter_alloc(&F->iter[1], N, m);
    if (!F->q || !F->q1 || !F->q2 || !F->qi || !F->res || !F->g || !F->u || !F->zb || !F->zb_new || !F->zb_in || !F->tread ||
        !F->hints || !F->x || !F->v || !F->f || iter_bad || !F->gp || !F->dq || !F->qn || !F->zn || !F->gl || !F->rn || !F->vn) {
        rt_fast_model_free(F);
        return rt_err_set(e, ROTYRE_E_NOMEM, "fast model: out of memory (%d states, %d elements)", N, na);
    }
    memcpy(F->x, O->x0, 3 * (size_t)nall * sizeof *F->x);
    memcpy(F->v, O->v0, 3 * (size_t)nall * sizeof *F->v);
    memcpy(F->zb, O->zb0, 2 * (size_t)na * sizeof *F->zb);
    memcpy(F->road_vel, O->road_vel, sizeof F->road_vel);
    if (iteration_matrix(F, h, &F->iter[0]) || iteration_matrix(F, 2.0 * h / 3.0, &F->iter[1])) {
        rt_fast_model_free(F);
        return rt_err_set(e, ROTYRE_E_SOLVER, "fast model: the iteration matrix is singular");
    }
    memcpy(F->spindle, O->out0, sizeof F->spindle);
    rt_fast_model_set_carrier(F, NULL, NULL, NULL, NULL);
    return ROTYRE_OK;
}

void rt_fast_model_set_carrier(rt_fast_model *F, const double Q[9], const double d[3], const double v[3],
                               const double w[3])
{
    static const double ident[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, zero[3] = {0, 0, 0};
    memcpy(F->carrier_Q, Q ? Q : ident, sizeof F->carrier_Q);
    memcpy(F->carrier_d, d ? d : zero, sizeof F->carrier_d);
    memcpy(F->carrier_v, v ? v : zero, sizeof F->carrier_v);
    memcpy(F->carrier_w, w ? w : zero, sizeof F->carrier_w);
}

void rt_fast_model_set_carrier_accel(rt_fast_model *F, const double a[3], const double alpha[3])
{
    static const double zero[3] = {0, 0, 0};
    memcpy(F->carrier_a, a ? a : zero, sizeof F->carrier_a);
    memcpy(F->carrier_alpha, alpha ? alpha : zero, sizeof F->carrier_alpha);
}

int rt_fast_model_prescribe_spin(rt_fast_model *F, int on, rt_err *e)
{
    if (on && F->O->nr < 1) return rt_err_set(e, ROTYRE_E_ARG, "fast model: a standing operating point has no spin");
    if (!!on == F->spin_prescribed) return ROTYRE_OK;
    F->spin_prescribed = !!on;
    /* the spin's row changes; the contact tangents stay */
    if (iteration_factor(F, F->h, &F->iter[0]) || iteration_factor(F, 2.0 * F->h / 3.0, &F->iter[1]))
        return rt_err_set(e, ROTYRE_E_SOLVER, "fast model: the iteration matrix is singular");
    F->lu_gen = ++F->lu_next;
    return ROTYRE_OK;
}

void rt_fast_snap_free(rt_fast_snap *S)
{
    if (!S) return;
    free(S->q), free(S->q1), free(S->q2), free(S->zb);
    iter_free(&S->iter[0]), iter_free(&S->iter[1]);
    memset(S, 0, sizeof *S);
}

int rt_fast_snap_init(rt_fast_snap *S, const rt_fast_model *F)
{
    memset(S, 0, sizeof *S);
    const size_t N = (size_t)F->O->N, n2 = 2 * (size_t)(F->B->nact ? F->B->nact : 1);
    S->q = malloc(N * sizeof *S->q), S->q1 = malloc(N * sizeof *S->q1), S->q2 = malloc(N * sizeof *S->q2), S->zb = malloc(n2 * sizeof *S->zb);
    const int iter_bad = iter_alloc(&S->iter[0], (int)N, F->O->m) | iter_alloc(&S->iter[1], (int)N, F->O->m);
    S->lu_gen = -1;
    if (!S->q || !S->q1 || !S->q2 || !S->zb || iter_bad) {
        rt_fast_snap_free(S);
        return -1;
    }
    return 0;
}

void rt_fast_model_save(const rt_fast_model *F, rt_fast_snap *S)
{
    const size_t N = (size_t)F->O->N, n2 = 2 * (size_t)F->B->nact;
    S->t = F->t, S->steps = F->steps, S->contact = F->contact;
    memcpy(S->q, F->q, N * sizeof *S->q), memcpy(S->q1, F->q1, N * sizeof *S->q1), memcpy(S->q2, F->q2, N * sizeof *S->q2);
    memcpy(S->zb, F->zb, n2 * sizeof *S->zb), memcpy(S->spindle, F->spindle, sizeof S->spindle);
    if (S->lu_gen != F->lu_gen) {
        iter_copy(&S->iter[0], &F->iter[0], (int)N, F->O->m), iter_copy(&S->iter[1], &F->iter[1], (int)N, F->O->m);
        S->lu_gen = F->lu_gen;
    }
}

void rt_fast_model_restore(rt_fast_model *F, const rt_fast_snap *S)
{
    const size_t N = (size_t)F->O->N, n2 = 2 * (size_t)F->B->nact;
    F->t = S->t, F->steps = S->steps, F->contact = S->contact;
    memcpy(F->q, S->q, N * sizeof *F->q), memcpy(F->q1, S->q1, N * sizeof *F->q1), memcpy(F->q2, S->q2, N * sizeof *F->q2);
    memcpy(F->zb, S->zb, n2 * sizeof *F->zb), memcpy(F->spindle, S->spindle, sizeof F->spindle);
    if (S->lu_gen != F->lu_gen && S->lu_gen >= 0) {
        iter_copy(&F->iter[0], &S->iter[0], (int)N, F->O->m), iter_copy(&F->iter[1], &S->iter[1], (int)N, F->O->m);
        F->lu_gen = S->lu_gen;
    }
}

/* The active elements' nodes at the reduced state q, their contact forces at time t (bristles
 * stepped over hb from zb_in into F->zb_new, or zb_in as the state with hb = 0);
 * F->g = Phi_n^T (f - f0). Returns the road's status. */
/* The active nodes' position and velocity images of the reduced state q: rn = Phi_n eta,
 * vn = Phi_n zeta + tn eta (the stepping keeps them up to date with its updates) */
static void images_of(rt_fast_model *F, const double *q)
{
    const rt_fast_basis *B = F->B;
    const int m = B->m, nn = 3 * B->nnode;
    cblas_dgemv(CblasColMajor, CblasNoTrans, nn, m, 1.0, B->phin, nn, q, 1, 0.0, F->rn, 1);
    cblas_dgemv(CblasColMajor, CblasNoTrans, nn, m, 1.0, B->phin, nn, &q[m], 1, 0.0, F->vn, 1);
    if (F->O->tn) cblas_dgemv(CblasColMajor, CblasNoTrans, nn, m, 1.0, F->O->tn, nn, q, 1, 1.0, F->vn, 1);
}

/* The contact forces of the active elements at the images rn, vn, at time t (bristles stepped
 * over hb from zb_in into F->zb_new, or zb_in as the state with hb = 0); F->g = Phi_n^T (f - f0).
 * Returns the road's status. */
static int contact_forces(rt_fast_model *F, double t, double hb, const double *zb_in)
{
    const rt_fast_op *O = F->O;
    const rt_fast_basis *B = F->B;
    const rt_model *md = F->md;
    const int m = B->m, nn = 3 * B->nnode;
    double *u = F->u;
    /* the slots in the carrier's frame (the operating point's world frame), then moved with the
     * carrier: x = centre + d + Q r, v = v_d + w x Q r + Q v_c with r = x_c - centre */
    const double *Q = F->carrier_Q, *r = F->rn, *vr = F->vn;
    for (int a = 0; a < B->nnode; ++a) {
        const int id = B->node[a];
        double rc[3], vc[3], rw[3], vw[3], wr[3];
        for (int k = 0; k < 3; ++k) {
            rc[k] = O->x0[3 * id + k] + r[3 * a + k] - O->centre[k];
            vc[k] = O->v0[3 * id + k] + vr[3 * a + k];
        }
        matv3(Q, rc, rw);
        matv3(Q, vc, vw);
        cross3(F->carrier_w, rw, wr);
        for (int k = 0; k < 3; ++k) {
            F->x[3 * id + k] = O->centre[k] + F->carrier_d[k] + rw[k];
            F->v[3 * id + k] = F->carrier_v[k] + wr[k] + vw[k];
            F->f[3 * id + k] = 0.0;
        }
    }
    /* the road's own ground body, moving under the carrier at the operating point's road speed */
    rt_ground_state gs;
    if (F->ground) gs = *F->ground;
    else rt_ground_state_at(rt_road_ground_const(F->road), t, &gs);
    for (int k = 0; k < 3; ++k) gs.pos[k] += F->road_vel[k] * t, gs.vel[k] += F->road_vel[k];
    const int st = tread_contact_step(&md->mesh, md->p, F->road, &gs, t, B->nact, B->act, F->x, F->v, zb_in, hb,
                                      F->hints, F->f, F->zb_new, F->tread, &F->contact);
    /* the forces back in the carrier's frame, less the operating point's */
    for (int a = 0; a < B->nnode; ++a) {
        const int id = B->node[a];
        double fc[3];
        mattv3(Q, &F->f[3 * id], fc);
        for (int k = 0; k < 3; ++k) u[3 * a + k] = fc[k] - O->f0[3 * id + k];
    }
    cblas_dgemv(CblasColMajor, CblasTrans, nn, m, 1.0, B->phin, nn, u, 1, 0.0, F->g, 1);
    return st;
}

/* contact_forces at the reduced state q */
static int contact_eval(rt_fast_model *F, double t, const double *q, double hb, const double *zb_in)
{
    images_of(F, q);
    return contact_forces(F, t, hb, zb_in);
}

static void spindle_eval(rt_fast_model *F)
{
    const rt_fast_op *O = F->O;
    memcpy(F->spindle, O->out0, sizeof F->spindle);
    cblas_dgemv(CblasColMajor, CblasNoTrans, 6, O->N, 1.0, O->C, 6, F->q, 1, 1.0, F->spindle, 1);
}

/* the largest nodal motion at the active nodes of the reduced position increment d */
static double active_motion(rt_fast_model *F, const double *d)
{
    const rt_fast_basis *B = F->B;
    const int nn = 3 * B->nnode;
    cblas_dgemv(CblasColMajor, CblasNoTrans, nn, B->m, 1.0, B->phin, nn, d, 1, 0.0, F->u, 1);
    double mx = 0.0;
    for (int k = 0; k < nn; ++k) mx = fmax(mx, fabs(F->u[k]));
    return mx;
}

/* The contact's tangent at the iterate q (bristles stepped from zb_in over h), by central
 * differences along the reduced positions and velocities, into im (its kg, LU and X): for when the footprint has moved away from the operating
 * point's, whose tangent the matrices were factored with. Returns 0, or -1 (road, singular). */
static int refresh_iteration_matrix(rt_fast_model *F, double t, const double *q, double h, double c, rt_fast_iter *im)
{
    const rt_fast_op *O = F->O;
    const int N = O->N, m = O->m;
    double *qp = malloc((size_t)N * sizeof *qp), *gp = malloc((size_t)m * sizeof *gp);
    if (!qp || !gp) {
        free(qp), free(gp);
        return -1;
    }
    int st = 0;
    memcpy(qp, q, (size_t)N * sizeof *qp);
    memset(im->kg, 0, (size_t)m * N * sizeof *im->kg);
    for (int j = 0; j < 2 * m && !st; ++j) {
        /* a step that moves the active nodes by about 1e-8 m (or m/s) */
        double pmax = 0.0;
        for (int k = 0; k < 3 * F->B->nnode; ++k) pmax = fmax(pmax, fabs(F->B->phin[(size_t)3 * F->B->nnode * (j % m) + k]));
        const double dq = 1e-8 / (pmax > 0 ? pmax : 1.0);
        qp[j] = q[j] + dq;
        st |= contact_eval(F, t, qp, h, F->zb_in);
        memcpy(gp, F->g, (size_t)m * sizeof *gp);
        qp[j] = q[j] - dq;
        st |= contact_eval(F, t, qp, h, F->zb_in);
        qp[j] = q[j];
        for (int i = 0; i < m; ++i) im->kg[(size_t)m * j + i] = (gp[i] - F->g[i]) / (2.0 * dq);
    }
    if (!st && iteration_factor(F, c, im)) st = -1;
    F->lu_gen = ++F->lu_next; /* the other matrix is unchanged, but one generation holds both */
    free(qp), free(gp);
    return st ? -1 : 0;
}

/* zb_in = zb - h omega0 D z (D z = T z + tc): the transport through the slots, backward Euler with
 * z the current iterate */
static void bristle_inflow(rt_fast_model *F, const double *z)
{
    const rt_fast_op *O = F->O;
    const int n2 = 2 * F->B->nact;
    for (int r = 0; r < n2; ++r) {
        double dz = O->tc[r];
        for (int k = O->tp[r]; k < O->tp[r + 1]; ++k) dz += O->tw[k] * z[O->ti[k]];
        F->zb_in[r] = F->zb[r] - F->h * O->omega0 * dz;
    }
}

int rt_fast_model_step(rt_fast_model *F, rt_err *e)
{
    const rt_fast_op *O = F->O;
    const int N = O->N, m = O->m, n2 = 2 * F->B->nact;
    const double h = F->h, t1 = F->t + h;
    const int bdf2 = F->steps > 0;
    const double c = bdf2 ? 2.0 * h / 3.0 : h;
    /* the known part of the BDF formula and the predictor */
    double *qb = F->qi;
    for (int k = 0; k < N; ++k) qb[k] = bdf2 ? (4.0 * F->q[k] - F->q1[k]) / 3.0 : F->q[k];
    double *q = F->qn, *z = F->zn;
    /* the predictor: the last three states' parabola (the last two's line after one step) */
    if (F->steps > 1)
        for (int k = 0; k < N; ++k) q[k] = 3.0 * (F->q[k] - F->q1[k]) + F->q2[k];
    else
        for (int k = 0; k < N; ++k) q[k] = bdf2 ? 2.0 * F->q[k] - F->q1[k] : F->q[k];
    const int spin = F->spin_prescribed && O->nr > 0 ? 2 * m : -1;
    if (spin >= 0) q[spin] = F->spin_dev;
    /* the carrier's accelerations in its own axes, as loads -pin [a; alpha] on the carcass */
    double acc[6];
    mattv3(F->carrier_Q, F->carrier_a, acc), mattv3(F->carrier_Q, F->carrier_alpha, &acc[3]);
    int any_acc = 0;
    for (int k = 0; k < 6; ++k) any_acc |= acc[k] != 0.0;
    if (any_acc) cblas_dgemv(CblasColMajor, CblasNoTrans, m, 6, -1.0, F->B->pin, m, acc, 1, 0.0, F->gl, 1);
    memcpy(z, F->zb, (size_t)n2 * sizeof *z);
    int st = ROTYRE_OK, it;
    double relax = 1.0, amot_prev = 1e300, contraction = 0.0, dz_prev = 1e300;
    int refreshed = 0, full = 1; /* full: the next residual is evaluated whole (else by its contact part) */
    rt_fast_iter *im = &F->iter[bdf2];
    double *d = F->res; /* the update, M^-1 of the residual */
    images_of(F, q);    /* kept up to date with the updates below */
    for (it = 0; it < RT_FAST_NEWTON_MAX; ++it) {
        bristle_inflow(F, z);
        if (it >= RT_FAST_REFRESH_AFTER && !refreshed && contraction > 0.3) {
            /* slow: the footprint has moved; the tangent here from now on (kept for the next steps) */
            if (refresh_iteration_matrix(F, t1, q, h, c, im)) {
                st = rt_err_set(e, ROTYRE_E_SOLVER, "fast model at t = %.6g s: the iteration matrix could not be refreshed", t1);
                break;
            }
            F->refreshes++;
            refreshed = 1, full = 1;
            images_of(F, q); /* the differences moved them */
        }
        const int rs = contact_forces(F, t1, h, F->zb_in);
        if (rs != ROTYRE_OK) {
            st = rt_err_set(e, rs, "fast model at t = %.6g s: the road could not be evaluated", t1);
            break;
        }
        if (full) {
            /* residual q - qb - c (A q + G (g + gl)), then d = M^-1 r */
            for (int k = 0; k < N; ++k) d[k] = q[k] - qb[k];
            for (int k = 0; k < m; ++k) d[m + k] -= c * F->g[k];
            if (any_acc)
                for (int k = 0; k < m; ++k) d[m + k] -= c * F->gl[k];
            cblas_dgemv(CblasColMajor, CblasNoTrans, N, N, -c, O->A, N, q, 1, 1.0, d, 1);
            if (spin >= 0) d[spin] = q[spin] - F->spin_dev;
            LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', N, 1, im->lu, N, im->piv, d, N);
        } else {
            /* after a whole update q -= d with M d = r, the residual is -c G (g - g_prev + Kg d): only
             * its contact part (theory §19.4), and d = X of it */
            double *rz = F->gp;
            for (int k = 0; k < m; ++k) rz[k] = F->g[k] - rz[k];
            cblas_dgemv(CblasColMajor, CblasNoTrans, m, N, 1.0, im->kg, m, F->dq, 1, 1.0, rz, 1);
            cblas_dgemv(CblasColMajor, CblasNoTrans, N, m, -c, im->x, N, rz, 1, 0.0, d, 1);
        }
        /* an iteration that does not contract (a tip on an edge of the road, where the gap's
         * normal jumps) is relaxed, more the longer it lasts: the iterates close in on the edge */
        const double amot = active_motion(F, d);
        if (it > RT_FAST_REFRESH_AFTER && amot > 0.5 * amot_prev) relax *= 0.5;
        contraction = amot / amot_prev;
        amot_prev = amot;
        for (int k = 0; k < N; ++k) q[k] -= relax * d[k];
        /* the images with it: F->u is Phi_n d_eta (active_motion) */
        {
            const int nn = 3 * F->B->nnode;
            cblas_daxpy(nn, -relax, F->u, 1, F->rn, 1);
            cblas_dgemv(CblasColMajor, CblasNoTrans, nn, m, -relax, F->B->phin, nn, &d[m], 1, 1.0, F->vn, 1);
            if (O->tn) cblas_dgemv(CblasColMajor, CblasNoTrans, nn, m, -relax, O->tn, nn, d, 1, 1.0, F->vn, 1);
        }
        /* what the next residual needs: this g and this update (relaxed: the whole residual) */
        full = relax != 1.0;
        if (!full) memcpy(F->gp, F->g, (size_t)m * sizeof *F->gp), memcpy(F->dq, d, (size_t)N * sizeof *F->dq);
        double dzmax = 0.0;
        for (int k = 0; k < n2; ++k) {
            const double zk = z[k] + relax * (F->zb_new[k] - z[k]);
            dzmax = fmax(dzmax, fabs(zk - z[k]));
            z[k] = zk;
        }
        F->iterations++;
        if (relax * amot < RT_FAST_NEWTON_TOL && dzmax < RT_FAST_BRISTLE_TOL) break;
        /* converging linearly at rate rho: what is left after this update is about rho / (1 - rho)
         * of it; below the tolerances the iterate is taken without one more evaluation */
        const double rho_x = contraction, rho_z = dzmax / dz_prev;
        dz_prev = dzmax;
        if (it > 0 && relax == 1.0 && rho_x < 0.5 && rho_z < 0.5 && rho_x / (1 - rho_x) * amot < RT_FAST_NEWTON_TOL &&
            rho_z / (1 - rho_z) * dzmax < RT_FAST_BRISTLE_TOL)
            break;
    }
    if (!st && it == RT_FAST_NEWTON_MAX)
        st = rt_err_set(e, ROTYRE_E_SOLVER, "fast model at t = %.6g s: Newton did not converge in %d iterations", t1,
                        RT_FAST_NEWTON_MAX);
    if (!st) {
        memcpy(F->q2, F->q1, (size_t)N * sizeof *F->q);
        memcpy(F->q1, F->q, (size_t)N * sizeof *F->q);
        memcpy(F->q, q, (size_t)N * sizeof *F->q);
        memcpy(F->zb, z, (size_t)n2 * sizeof *F->zb);
        F->t = t1;
        F->steps++;
        spindle_eval(F);
    }
    return st;
}

int rt_fast_model_static(rt_fast_model *F, double dz, rt_err *e)
{
    const double d[3] = {0.0, 0.0, dz};
    rt_fast_model_set_carrier(F, NULL, d, NULL, NULL);
    return rt_fast_model_rest(F, e);
}

int rt_fast_model_rest(rt_fast_model *F, rt_err *e)
{
    const rt_fast_basis *B = F->B;
    const rt_fast_op *O = F->O;
    if (O->nr != 0 || O->omega0 != 0.0) return rt_err_set(e, ROTYRE_E_ARG, "fast model static: a standing operating point only");
    const int m = B->m, N = O->N;
    double *K = malloc((size_t)m * m * sizeof *K), *res = malloc((size_t)m * sizeof *res);
    lapack_int *piv = malloc((size_t)m * sizeof *piv);
    int st = ROTYRE_OK;
    if (!K || !res || !piv) st = rt_err_set(e, ROTYRE_E_NOMEM, "fast model: out of memory");
    if (!st) {
        for (size_t k = 0; k < (size_t)m * m; ++k) K[k] = B->kr[k] + B->kc[k];
        if (LAPACKE_dgetrf(LAPACK_COL_MAJOR, m, m, K, m, piv) != 0)
            st = rt_err_set(e, ROTYRE_E_SOLVER, "fast model static: the static stiffness is singular");
    }
    memset(&F->q[m], 0, (size_t)(N - m) * sizeof *F->q);
    memcpy(F->zb, O->zb0, 2 * (size_t)B->nact * sizeof *F->zb);
    const int maxit = 200;
    int it;
    for (it = 0; !st && it < maxit; ++it) {
        const int rs = contact_eval(F, F->t, F->q, 0.0, F->zb);
        if (rs != ROTYRE_OK) {
            st = rt_err_set(e, rs, "fast model static: the road could not be evaluated");
            break;
        }
        /* kr eta - g = 0 by the operating point's tangent (modified Newton) */
        for (int k = 0; k < m; ++k) res[k] = -F->g[k];
        cblas_dgemv(CblasColMajor, CblasNoTrans, m, m, 1.0, B->kr, m, F->q, 1, 1.0, res, 1);
        LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', m, 1, K, m, piv, res, m);
        for (int k = 0; k < m; ++k) F->q[k] -= res[k];
        if (active_motion(F, res) < RT_FAST_NEWTON_TOL) break;
    }
    if (!st && it == maxit) st = rt_err_set(e, ROTYRE_E_SOLVER, "fast model static: no equilibrium in %d iterations", maxit);
    if (!st) {
        contact_eval(F, F->t, F->q, 0.0, F->zb);
        memcpy(F->q1, F->q, (size_t)N * sizeof *F->q);
        memcpy(F->q2, F->q, (size_t)N * sizeof *F->q);
        F->steps = 0; /* the next step starts BDF afresh from this rest */
        spindle_eval(F);
    }
    free(K), free(res), free(piv);
    return st;
}

int rt_fast_model_evaluate(rt_fast_model *F, rt_err *e)
{
    const int rs = contact_eval(F, F->t, F->q, 0.0, F->zb);
    if (rs != ROTYRE_OK) return rt_err_set(e, rs, "fast model at t = %.6g s: the road could not be evaluated", F->t);
    spindle_eval(F);
    return ROTYRE_OK;
}

void rt_fast_model_footprint(const rt_fast_model *F, double *len, double *wid)
{
    tread_footprint_extent(F->B->nact, F->tread, F->md->mesh.tread, F->B->act, F->B->pitch[0], F->B->pitch[1], len, wid);
}
