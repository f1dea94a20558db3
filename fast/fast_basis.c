/* The fast model's reduced carcass: static shapes and block-Krylov vectors (docs/theory.md §19.2). */
#include "fast_basis.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "circ_diff.h"
#include "jacobian.h"
#include "sparse_lu.h"
#include "wall_clock.h"

void rt_fast_opts_default(rt_fast_opts *o)
{
    o->active_gap = 0.012;
    o->krylov_blocks = 4;
    o->shape_tol = 0.03;
    o->transport_shapes = 0;
}

void rt_fast_basis_free(rt_fast_basis *B)
{
    if (!B) return;
    free(B->phi), free(B->kr), free(B->cr), free(B->kc), free(B->cc), free(B->x0), free(B->f0);
    free(B->sx), free(B->sv), free(B->act), free(B->node), free(B->phin), free(B->pin);
    memset(B, 0, sizeof *B);
}

/* The accelerations' rows by one block of n columns of a Jacobian, CSC: the pattern and the
 * positions of its entries in J->val */
typedef struct accel_block {
    int n;
    int64_t *p, *i, *map;
    double *x;
} accel_block;

static void accel_block_free(accel_block *A) { free(A->p), free(A->i), free(A->map), free(A->x); }

static int accel_block_init(accel_block *A, const rt_jac *J, int row0, int col0, int n)
{
    memset(A, 0, sizeof *A);
    A->n = n;
    int64_t nnz = 0;
    for (int c = 0; c < n; ++c)
        for (int64_t q = J->colptr[col0 + c]; q < J->colptr[col0 + c + 1]; ++q)
            if (J->rowidx[q] >= row0 && J->rowidx[q] < row0 + n) ++nnz;
    A->p = malloc(((size_t)n + 1) * sizeof *A->p);
    A->i = malloc((size_t)(nnz ? nnz : 1) * sizeof *A->i);
    A->map = malloc((size_t)(nnz ? nnz : 1) * sizeof *A->map);
    A->x = malloc((size_t)(nnz ? nnz : 1) * sizeof *A->x);
    if (!A->p || !A->i || !A->map || !A->x) return -1;
    int64_t k = 0;
    for (int c = 0; c < n; ++c) {
        A->p[c] = k;
        for (int64_t q = J->colptr[col0 + c]; q < J->colptr[col0 + c + 1]; ++q)
            if (J->rowidx[q] >= row0 && J->rowidx[q] < row0 + n) A->i[k] = J->rowidx[q] - row0, A->map[k++] = q;
    }
    A->p[n] = k;
    return 0;
}

static void accel_block_values(accel_block *A, const rt_jac *J)
{
    for (int64_t k = 0; k < A->p[A->n]; ++k) A->x[k] = J->val[A->map[k]];
}

/* Y (n x k) = -sqrt(M) A M^-1/2 X: a stiffness (A = -M^-1 K) on scaled vectors, K~ = M^-1/2 K M^-1/2 */
static void scaled_stiffness_apply(const accel_block *A, const double *sq, const double *X, int k, double *Y)
{
    const int n = A->n;
    memset(Y, 0, (size_t)n * k * sizeof *Y);
    for (int j = 0; j < k; ++j) {
        const double *x = &X[(size_t)n * j];
        double *y = &Y[(size_t)n * j];
        for (int c = 0; c < n; ++c) {
            const double xc = x[c] / sq[c];
            if (xc == 0.0) continue;
            for (int64_t q = A->p[c]; q < A->p[c + 1]; ++q) y[A->i[q]] -= A->x[q] * xc;
        }
        for (int r = 0; r < n; ++r) y[r] *= sq[r];
    }
}

/* Normalise the k columns of X (n x k), orthogonalise them against the m columns of Q (Euclidean:
 * both scaled by sqrt(M)), twice; then keep the directions of X whose Gram eigenvalues are above
 * tol^2 (a unit column that is within tol of the others' span adds nothing), orthonormal,
 * appended to Q. Returns the number kept, or -1 when out of memory. */
static int orthonormal_append(double *Q, int n, int m, double *X, int k, double tol)
{
    if (k == 0) return 0;
    double *W = malloc((size_t)(m > 0 ? m : 1) * k * sizeof *W), *G = malloc((size_t)k * k * sizeof *G);
    double *w = malloc((size_t)k * sizeof *w);
    if (!W || !G || !w) {
        free(W), free(G), free(w);
        return -1;
    }
    /* each column at unit norm first: the cut is then on dependence, not on size (a local shape
     * under one element is as needed as a global one) */
    for (int j = 0; j < k; ++j) {
        const double nj = cblas_dnrm2(n, &X[(size_t)n * j], 1);
        if (nj > 0) cblas_dscal(n, 1.0 / nj, &X[(size_t)n * j], 1);
    }
    for (int pass = 0; pass < 2 && m > 0; ++pass) {
        cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, m, k, n, 1.0, Q, n, X, n, 0.0, W, m);
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, k, m, -1.0, Q, n, W, m, 1.0, X, n);
    }
    cblas_dsyrk(CblasColMajor, CblasUpper, CblasTrans, k, n, 1.0, X, n, 0.0, G, k);
    int kept = -1;
    if (LAPACKE_dsyev(LAPACK_COL_MAJOR, 'V', 'U', k, G, k, w) == 0) {
        kept = 0;
        for (int j = k - 1; j >= 0; --j) {
            if (!(w[j] > tol * tol)) break;
            /* X v_j / sqrt(w_j), re-orthogonalised against Q and the vectors kept so far */
            double *q = &Q[(size_t)n * (m + kept)];
            cblas_dgemv(CblasColMajor, CblasNoTrans, n, k, 1.0 / sqrt(w[j]), X, n, &G[(size_t)k * j], 1, 0.0, q, 1);
            for (int pass = 0; pass < 2; ++pass)
                for (int c = 0; c < m + kept; ++c) {
                    const double *qc = &Q[(size_t)n * c];
                    cblas_daxpy(n, -cblas_ddot(n, qc, 1, q, 1), qc, 1, q, 1);
                }
            const double nq = cblas_dnrm2(n, q, 1);
            if (!(nq > 0.5)) continue; /* lost to the ones before it: not independent after all */
            cblas_dscal(n, 1.0 / nq, q, 1);
            ++kept;
        }
    }
    free(W), free(G), free(w);
    return kept;
}

/* Phi^T K~ Phi for scaled Q (n x m) and the stiffness-like block A: R (m x m) */
static int reduce_matrix(const accel_block *A, const double *sq, const double *Q, int m, double *R)
{
    const int n = A->n;
    double *Y = malloc((size_t)n * m * sizeof *Y);
    if (!Y) return -1;
    scaled_stiffness_apply(A, sq, Q, m, Y);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, m, m, n, 1.0, Q, n, Y, n, 0.0, R, m);
    free(Y);
    return 0;
}

/* spindle loads (carrier axes) of the model at y */
static void spindle_at(rt_model *md, const double *y, double s[6])
{
    rt_model_rhs(md, 0.0, y, NULL);
    memcpy(s, md->spindle.F, 3 * sizeof *s);
    memcpy(&s[3], md->spindle.M, 3 * sizeof *s);
}

/* d(spindle)/d(eta_j) (off = off_x) or /d(eta_j') (off = off_v) by central differences along
 * Phi's columns: 6 x m into S */
static int spindle_rows(rt_model *md, const double *y0, const double *phi, int nx, int m, int off, double *S)
{
    double *y = malloc((size_t)md->n * sizeof *y);
    if (!y) return -1;
    for (int j = 0; j < m; ++j) {
        const double *p = &phi[(size_t)nx * j];
        double pmax = 0.0;
        for (int k = 0; k < nx; ++k) pmax = fmax(pmax, fabs(p[k]));
        /* the largest nodal motion 1e-7 m (or m/s): central differences to ~1e-10 relative */
        const double h = 1e-7 / pmax;
        double sp[6], sm[6];
        memcpy(y, y0, (size_t)md->n * sizeof *y);
        for (int k = 0; k < nx; ++k) y[off + k] += h * p[k];
        spindle_at(md, y, sp);
        for (int k = 0; k < nx; ++k) y[off + k] = y0[off + k] - h * p[k];
        spindle_at(md, y, sm);
        for (int r = 0; r < 6; ++r) S[6 * j + r] = (sp[r] - sm[r]) / (2.0 * h);
    }
    free(y);
    rt_model_rhs(md, 0.0, y0, NULL);
    return 0;
}

/* The carrier's rigid motion k (0-2: translation along x, y, z; 3-5: rotation about them
 * through c) at the free node positions x (all-node layout), scaled by sqrt(M): r (nx) */
static void rigid_motion(const rt_mesh *mesh, const double *x, const double c[3], const double *sq, int k, double *r)
{
    for (int f = 0; f < mesh->nfree; ++f) {
        const double *p = &x[3 * mesh->node_of_free[f]];
        const double d[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
        double u[3] = {0, 0, 0};
        if (k < 3) {
            u[k] = 1.0;
        } else { /* e_k x d */
            const int a = k - 3, b = (a + 1) % 3, cc = (a + 2) % 3;
            u[b] = -d[cc], u[cc] = d[b];
        }
        for (int q = 0; q < 3; ++q) r[3 * f + q] = u[q] * sq[3 * f + q];
    }
}

/* the active elements and the nodes of their cells */
static int active_set(rt_fast_basis *B, const rt_model *md, double gap)
{
    const rt_mesh *m = &md->mesh;
    B->act = malloc((size_t)(m->ntread > 0 ? m->ntread : 1) * sizeof *B->act);
    char *seen = calloc((size_t)m->nall, 1);
    B->node = malloc((size_t)m->nall * sizeof *B->node);
    if (!B->act || !seen || !B->node) {
        free(seen);
        return -1;
    }
    B->nact = B->nnode = 0;
    for (int k = 0; k < m->ntread; ++k) {
        if (!(md->tread[k].pen > -gap)) continue;
        B->act[B->nact++] = k;
        const rt_cell *c = &m->cells[m->tread[k].cell];
        for (int n = 0; n < 4; ++n)
            if (!seen[c->node[n]]) seen[c->node[n]] = 1, B->node[B->nnode++] = c->node[n];
    }
    free(seen);
    return 0;
}

int rt_fast_rig_preload(rt_rig *rig, rotyre_tyre *t, const rt_road *road, double load, rt_err *e)
{
    int st = rt_rig_init(rig, t, road, 1, e);
    if (st) return st;
    st = rt_rig_inflate(rig, e);
    if (!st) st = rt_rig_static_load(rig, load, 0, NULL, NULL, NULL, e);
    if (st) rt_rig_free(rig);
    return st;
}

int rt_fast_basis_build(rt_rig *rig, const rt_fast_opts *o, rt_fast_basis *B, rt_err *e)
{
    const double wall0 = rt_wall_seconds();
    rt_model *md = &rig->md;
    const rt_mesh *mesh = &md->mesh;
    memset(B, 0, sizeof *B);
    const int nx = 3 * mesh->nfree;
    if (md->off_x != 0 || md->off_v != nx)
        return rt_err_set(e, ROTYRE_E_STATE, "fast basis: unexpected state layout (positions at %d, velocities at %d)",
                          md->off_x, md->off_v);
    if (md->spin != RT_SPIN_DRIVEN || rig->line.spin != 0.0 || rig->line.vel[0] != 0.0 || rig->line.vel[1] != 0.0 ||
        rig->line.vel[2] != 0.0)
        return rt_err_set(e, ROTYRE_E_ARG, "fast basis: the build state must stand (axle and rim at rest)");
    if (mesh->nmw > 0 || md->cav.n > 0 || md->gas_pvn > 0)
        return rt_err_set(e, ROTYRE_E_ARG,
                          "fast basis: the rubber's Maxwell branches, the gas law and the cavity are not in the fast "
                          "model yet (docs/theory.md §19.6)");
    if (!md->road) return rt_err_set(e, ROTYRE_E_ARG, "fast basis: no road");
    B->nx = nx, B->nall = mesh->nall;
    B->axle_height = rig->line.c0[2];
    rt_rig_tread_pitch(rig, B->pitch);
    double *y0 = malloc((size_t)md->n * sizeof *y0), *sq = malloc((size_t)nx * sizeof *sq);
    rt_jac J;
    memset(&J, 0, sizeof J);
    accel_block Ax_t, Av_t, Ax_s, Av_s;
    memset(&Ax_t, 0, sizeof Ax_t), memset(&Av_t, 0, sizeof Av_t), memset(&Ax_s, 0, sizeof Ax_s), memset(&Av_s, 0, sizeof Av_s);
    rt_lu lu;
    rt_lu_init(&lu);
    double *X = NULL, *Q = NULL, *b = NULL;
    int st = ROTYRE_OK;
    if (!y0 || !sq) st = rt_err_set(e, ROTYRE_E_NOMEM, "fast basis: out of memory");
    if (!st) {
        memcpy(y0, rig->y, (size_t)md->n * sizeof *y0);
        memset(&y0[md->off_v], 0, (size_t)nx * sizeof *y0);
        for (int f = 0; f < mesh->nfree; ++f)
            for (int q = 0; q < 3; ++q) sq[3 * f + q] = sqrt(mesh->mass[mesh->node_of_free[f]]);
        st = rt_jac_build(&J, md, 2 * nx, e);
    }
    if (!st && (accel_block_init(&Ax_t, &J, nx, 0, nx) || accel_block_init(&Av_t, &J, nx, nx, nx) ||
                accel_block_init(&Ax_s, &J, nx, 0, nx) || accel_block_init(&Av_s, &J, nx, nx, nx)))
        st = rt_err_set(e, ROTYRE_E_NOMEM, "fast basis: out of memory");
    /* the tangents at the build state with the contact and without it (the carcass) */
    if (!st) {
        const int use = md->use_contact;
        md->use_contact = 1;
        if (rt_jac_eval(&J, md, 0.0, y0, NULL) < 0) st = rt_err_set(e, ROTYRE_E_SOLVER, "fast basis: the tangent could not be evaluated (road)");
        accel_block_values(&Ax_t, &J), accel_block_values(&Av_t, &J);
        md->use_contact = 0;
        if (!st && rt_jac_eval(&J, md, 0.0, y0, NULL) < 0) st = rt_err_set(e, ROTYRE_E_SOLVER, "fast basis: the carcass tangent could not be evaluated");
        accel_block_values(&Ax_s, &J), accel_block_values(&Av_s, &J);
        md->use_contact = use;
    }
    /* the build state's own evaluation: contact forces, active elements */
    if (!st) {
        rt_model_rhs(md, 0.0, y0, NULL);
        B->load = md->spindle.F[2];
        B->x0 = malloc(3 * (size_t)mesh->nall * sizeof *B->x0);
        B->f0 = malloc(3 * (size_t)mesh->nall * sizeof *B->f0);
        if (!B->x0 || !B->f0 || active_set(B, md, o->active_gap)) st = rt_err_set(e, ROTYRE_E_NOMEM, "fast basis: out of memory");
    }
    if (!st) {
        memcpy(B->x0, md->x, 3 * (size_t)mesh->nall * sizeof *B->x0);
        memcpy(B->f0, md->fc, 3 * (size_t)mesh->nall * sizeof *B->f0);
        memcpy(B->centre, md->rim.c, sizeof B->centre);
        memcpy(B->spindle0, md->spindle.F, 3 * sizeof(double));
        memcpy(&B->spindle0[3], md->spindle.M, 3 * sizeof(double));
        if (B->nact == 0) st = rt_err_set(e, ROTYRE_E_ARG, "fast basis: no tread element near the road at the build state");
    }
    lu.nested_dissection = 1;
    if (!st && rt_lu_factor(&lu, nx, Ax_t.p, Ax_t.i, Ax_t.x, e)) st = rt_err_prefix(e, ROTYRE_E_SOLVER, "fast basis: the loaded tangent");
    /* static shapes: K^-1 F for a unit force along each world axis on each active element, for
     * the three spindle-force rows as loads (the output's side: the bead and sidewall shapes
     * through which the contact's loads reach the rim, theory §19.2), and K^-1 M r of the
     * carrier's six rigid accelerations (the carcass's quasi-static answer to a host's wheel
     * motion, §19.4) */
    const int np = 3 * B->nact + 3 + 6, mmax = np * (2 + o->krylov_blocks);
    if (!st) {
        X = malloc((size_t)nx * np * sizeof *X);
        Q = malloc((size_t)nx * mmax * sizeof *Q);
        b = malloc((size_t)nx * sizeof *b);
        if (!X || !Q || !b) st = rt_err_set(e, ROTYRE_E_NOMEM, "fast basis: out of memory for %d shapes of %d", mmax, nx);
    }
    for (int a = 0; !st && a < B->nact; ++a) {
        const rt_tread_elem *te = &mesh->tread[B->act[a]];
        const rt_cell *c = &mesh->cells[te->cell];
        for (int dir = 0; dir < 3 && !st; ++dir) {
            memset(b, 0, (size_t)nx * sizeof *b);
            for (int n = 0; n < 4; ++n) {
                const int fi = mesh->free_of_node[c->node[n]];
                if (fi >= 0) b[3 * fi + dir] = -te->N[n] / (sq[3 * fi + dir] * sq[3 * fi + dir]);
            }
            double *x = &X[(size_t)nx * (3 * a + dir)];
            if (rt_lu_solve(&lu, Ax_t.x, b, x, 0, e)) st = rt_err_prefix(e, ROTYRE_E_SOLVER, "fast basis: static shape");
            for (int k = 0; k < nx; ++k) x[k] *= sq[k];
        }
    }
    for (int comp = 0; !st && comp < 3; ++comp) {
        /* d(spindle force comp)/dx: the rim nodes' force rows of the last Jacobian (the carcass's;
         * the contact does not load the rim) */
        memset(b, 0, (size_t)nx * sizeof *b);
        for (int col = 0; col < nx; ++col)
            for (int q = J.ext_ptr[col]; q < J.ext_ptr[col + 1]; ++q)
                if (J.ext_rows[q] % 3 == comp) b[col] += J.ext_val[q];
        for (int k = 0; k < nx; ++k) b[k] = -b[k] / (sq[k] * sq[k]);
        double *x = &X[(size_t)nx * (3 * B->nact + comp)];
        if (rt_lu_solve(&lu, Ax_t.x, b, x, 0, e)) st = rt_err_prefix(e, ROTYRE_E_SOLVER, "fast basis: output shape");
        for (int k = 0; k < nx; ++k) x[k] *= sq[k];
    }
    for (int k = 0; !st && k < 6; ++k) {
        /* scaled: K~ x~ = sqrt(M) r, i.e. -A x = r with x = x~ / sqrt(M) */
        rigid_motion(mesh, B->x0, B->centre, sq, k, b);
        for (int q = 0; q < nx; ++q) b[q] = -b[q] / sq[q];
        double *x = &X[(size_t)nx * (3 * B->nact + 3 + k)];
        if (rt_lu_solve(&lu, Ax_t.x, b, x, 0, e)) st = rt_err_prefix(e, ROTYRE_E_SOLVER, "fast basis: inertia shape");
        for (int q = 0; q < nx; ++q) x[q] *= sq[q];
    }
    int m = 0, first = 0;
    if (!st) {
        const int kept = orthonormal_append(Q, nx, 0, X, np, o->shape_tol);
        if (kept < 0) st = rt_err_set(e, ROTYRE_E_NOMEM, "fast basis: out of memory (static shapes)");
        else m = B->nstatic = kept;
    }
    /* block Krylov: K^-1 M of the last block, scaled: -sqrt(M) A^-1 M^-1/2 */
    for (int blk = 0; !st && blk < o->krylov_blocks; ++blk) {
        const int cnt = m - first;
        for (int j = 0; j < cnt && !st; ++j) {
            const double *q = &Q[(size_t)nx * (first + j)];
            for (int k = 0; k < nx; ++k) b[k] = -q[k] / sq[k];
            double *x = &X[(size_t)nx * j];
            if (rt_lu_solve(&lu, Ax_t.x, b, x, 0, e)) st = rt_err_prefix(e, ROTYRE_E_SOLVER, "fast basis: Krylov block");
            for (int k = 0; k < nx; ++k) x[k] *= sq[k];
        }
        if (st) break;
        first = m;
        const int kept = orthonormal_append(Q, nx, m, X, cnt, o->shape_tol);
        if (kept < 0) st = rt_err_set(e, ROTYRE_E_NOMEM, "fast basis: out of memory (Krylov block)");
        else m += kept;
    }
    /* the transport's closure: d/dtheta of the static shapes along the grid's circumferential
     * lines (CENTRAL4, as the Eulerian description's on the positions, theory §15.1), so that a
     * rolling operating point's transport of the footprint's shapes stays in the basis */
    if (!st && o->transport_shapes) {
        const int ns = B->nstatic, nc = mesh->nc;
        double w[5];
        rt_cdiff_stencil(RT_CDIFF_CENTRAL4, 1, w);
        const double hth = 2.0 * M_PI / nc;
        for (int j = 0; j < ns; ++j) {
            const double *q = &Q[(size_t)nx * j];
            double *x = &X[(size_t)nx * j];
            for (int f = 0; f < mesh->nfree; ++f) {
                const int id = mesh->node_of_free[f], i = id % nc, jr = id / nc;
                for (int c = 0; c < 3; ++c) {
                    double d = 0.0;
                    for (int k = -2; k <= 2; ++k) {
                        const int fn = mesh->free_of_node[rt_node_id(mesh, i + k, jr)];
                        if (fn >= 0 && w[k + 2] != 0.0) d += w[k + 2] * q[3 * fn + c] / sq[3 * fn + c];
                    }
                    x[3 * f + c] = d / hth * sq[3 * f + c];
                }
            }
        }
        const int kept = orthonormal_append(Q, nx, m, X, ns, o->shape_tol);
        if (kept < 0) st = rt_err_set(e, ROTYRE_E_NOMEM, "fast basis: out of memory (transport shapes)");
        else m += kept;
    }
    /* reduced matrices, the basis unscaled, its rows at the active nodes, the spindle rows */
    if (!st) {
        B->m = m;
        const size_t mm = (size_t)m * m;
        B->kr = malloc(mm * sizeof *B->kr), B->cr = malloc(mm * sizeof *B->cr);
        B->kc = malloc(mm * sizeof *B->kc), B->cc = malloc(mm * sizeof *B->cc);
        B->phi = malloc((size_t)nx * m * sizeof *B->phi);
        B->phin = malloc((size_t)3 * B->nnode * m * sizeof *B->phin);
        B->sx = malloc((size_t)6 * m * sizeof *B->sx), B->sv = malloc((size_t)6 * m * sizeof *B->sv);
        B->pin = malloc((size_t)6 * m * sizeof *B->pin);
        if (!B->kr || !B->cr || !B->kc || !B->cc || !B->phi || !B->phin || !B->sx || !B->sv || !B->pin)
            st = rt_err_set(e, ROTYRE_E_NOMEM, "fast basis: out of memory (%d vectors)", m);
    }
    if (!st) {
        /* contact tangents = total - carcass */
        for (int64_t k = 0; k < Ax_t.p[nx]; ++k) Ax_t.x[k] -= Ax_s.x[k];
        for (int64_t k = 0; k < Av_t.p[nx]; ++k) Av_t.x[k] -= Av_s.x[k];
        if (reduce_matrix(&Ax_s, sq, Q, m, B->kr) || reduce_matrix(&Av_s, sq, Q, m, B->cr) ||
            reduce_matrix(&Ax_t, sq, Q, m, B->kc) || reduce_matrix(&Av_t, sq, Q, m, B->cc))
            st = rt_err_set(e, ROTYRE_E_NOMEM, "fast basis: out of memory (reduced matrices)");
    }
    for (int k = 0; !st && k < 6; ++k) {
        /* Phi^T M r = Q~^T (sqrt(M) r) */
        rigid_motion(mesh, B->x0, B->centre, sq, k, b);
        cblas_dgemv(CblasColMajor, CblasTrans, nx, m, 1.0, Q, nx, b, 1, 0.0, &B->pin[(size_t)m * k], 1);
    }
    if (!st) {
        for (int j = 0; j < m; ++j)
            for (int k = 0; k < nx; ++k) B->phi[(size_t)nx * j + k] = Q[(size_t)nx * j + k] / sq[k];
        for (int j = 0; j < m; ++j)
            for (int a = 0; a < B->nnode; ++a) {
                const int fi = mesh->free_of_node[B->node[a]];
                for (int q = 0; q < 3; ++q)
                    B->phin[(size_t)3 * B->nnode * j + 3 * a + q] = fi >= 0 ? B->phi[(size_t)nx * j + 3 * fi + q] : 0.0;
            }
        if (spindle_rows(md, y0, B->phi, nx, m, md->off_x, B->sx) || spindle_rows(md, y0, B->phi, nx, m, md->off_v, B->sv))
            st = rt_err_set(e, ROTYRE_E_NOMEM, "fast basis: out of memory (spindle rows)");
    }
    free(X), free(Q), free(b), free(y0), free(sq);
    rt_lu_free(&lu);
    rt_jac_free(&J);
    accel_block_free(&Ax_t), accel_block_free(&Av_t), accel_block_free(&Ax_s), accel_block_free(&Av_s);
    if (st) {
        rt_fast_basis_free(B);
        return st;
    }
    B->build_s = rt_wall_seconds() - wall0;
    return ROTYRE_OK;
}
