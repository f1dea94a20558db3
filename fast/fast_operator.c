/* The fast model's operating point: the reduced first-order carcass (docs/theory.md §19.3). */
#include "fast_operator.h"

#include <cblas.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "circ_diff.h"
#include "linearise.h"

void rt_fast_op_free(rt_fast_op *O)
{
    if (!O) return;
    free(O->A), free(O->Ac), free(O->x0), free(O->v0), free(O->f0), free(O->zb0), free(O->C);
    free(O->tp), free(O->ti), free(O->tw), free(O->tc), free(O->tn);
    memset(O, 0, sizeof *O);
}

static int op_alloc(rt_fast_op *O, const rt_fast_basis *B, int nr)
{
    memset(O, 0, sizeof *O);
    O->B = B, O->m = B->m, O->nr = nr, O->N = 2 * B->m + nr;
    const size_t NN = (size_t)O->N * O->N, nall3 = 3 * (size_t)B->nall, na = (size_t)B->nact;
    O->A = calloc(NN, sizeof *O->A), O->Ac = calloc(NN, sizeof *O->Ac);
    O->x0 = malloc(nall3 * sizeof *O->x0), O->v0 = calloc(nall3, sizeof *O->v0), O->f0 = malloc(nall3 * sizeof *O->f0);
    O->zb0 = calloc(2 * na, sizeof *O->zb0), O->C = calloc(6 * (size_t)O->N, sizeof *O->C);
    O->tp = calloc(2 * na + 1, sizeof *O->tp), O->tc = calloc(2 * na, sizeof *O->tc);
    if (!O->A || !O->Ac || !O->x0 || !O->v0 || !O->f0 || !O->zb0 || !O->C || !O->tp || !O->tc) return -1;
    return 0;
}

int rt_fast_op_standing(rt_fast_op *O, const rt_fast_basis *B, rt_rig *rig, rt_err *e)
{
    if (op_alloc(O, B, 0)) {
        rt_fast_op_free(O);
        return rt_err_set(e, ROTYRE_E_NOMEM, "fast operating point: out of memory");
    }
    const int m = B->m, N = O->N;
    /* eta' = zeta, zeta' = -Kr eta - Cr zeta (M-orthonormal basis) */
    for (int j = 0; j < m; ++j) {
        O->A[(size_t)N * (m + j) + j] = 1.0;
        for (int i = 0; i < m; ++i) {
            O->A[(size_t)N * j + m + i] = -B->kr[(size_t)m * j + i];
            O->A[(size_t)N * (m + j) + m + i] = -B->cr[(size_t)m * j + i];
            O->Ac[(size_t)N * j + m + i] = -B->kc[(size_t)m * j + i];
            O->Ac[(size_t)N * (m + j) + m + i] = -B->cc[(size_t)m * j + i];
        }
    }
    memcpy(O->x0, B->x0, 3 * (size_t)B->nall * sizeof *O->x0);
    memcpy(O->f0, B->f0, 3 * (size_t)B->nall * sizeof *O->f0);
    const rt_model *md = &rig->md;
    for (int a = 0; a < B->nact; ++a)
        for (int q = 0; q < 2; ++q) O->zb0[2 * a + q] = rig->y[md->off_zb + 2 * B->act[a] + q];
    memcpy(O->out0, B->spindle0, sizeof O->out0);
    memcpy(O->centre, rig->md.rim.c, sizeof O->centre);
    for (int j = 0; j < m; ++j)
        for (int r = 0; r < 6; ++r) O->C[6 * j + r] = B->sx[6 * j + r], O->C[6 * (m + j) + r] = B->sv[6 * j + r];
    return ROTYRE_OK;
}

/* which reduced block a state of the Eulerian model feeds: 0 position, 1 velocity (dof in *dof),
 * 2 the rim's spin, -1 none (bristles, the rim angle) */
static int state_kind(const rt_model *md, int s, int *dof)
{
    const int nx = 3 * md->mesh.nfree;
    if (s >= md->off_x && s < md->off_x + nx) return *dof = s - md->off_x, 0;
    if (s >= md->off_v && s < md->off_v + nx) return *dof = s - md->off_v, 1;
    if (md->spin == RT_SPIN_FREE && s == md->off_rim + 1) return *dof = 0, 2;
    return -1;
}

/* R (N x N) = P A Phi^ over the linear states: Phi^ maps eta, zeta, spin to the states, P = Phi^T M
 * on the position and velocity rows; A the CSC state matrix */
static int project_state_matrix(const rt_csc *A, const int *state_of, const rt_model *md, const rt_fast_basis *B,
                                double *R, int N)
{
    const int n = A->nrows, m = B->m, nx = B->nx;
    int *kind = malloc((size_t)n * sizeof *kind), *dof = malloc((size_t)n * sizeof *dof);
    double *u = malloc((size_t)n * sizeof *u), *y = malloc((size_t)n * sizeof *y), *mass = malloc((size_t)nx * sizeof *mass);
    if (!kind || !dof || !u || !y || !mass) {
        free(kind), free(dof), free(u), free(y), free(mass);
        return -1;
    }
    for (int k = 0; k < n; ++k) kind[k] = state_kind(md, state_of[k], &dof[k]);
    for (int f = 0; f < md->mesh.nfree; ++f)
        for (int q = 0; q < 3; ++q) mass[3 * f + q] = md->mesh.mass[md->mesh.node_of_free[f]];
    for (int c = 0; c < N; ++c) {
        const int blk = c < m ? 0 : c < 2 * m ? 1 : 2, j = c < m ? c : c - m;
        for (int k = 0; k < n; ++k)
            u[k] = kind[k] != blk ? 0.0 : blk == 2 ? 1.0 : B->phi[(size_t)nx * j + dof[k]];
        memset(y, 0, (size_t)n * sizeof *y);
        for (int k = 0; k < n; ++k) {
            if (u[k] == 0.0) continue;
            for (int64_t q = A->p[k]; q < A->p[k + 1]; ++q) y[A->i[q]] += A->x[q] * u[k];
        }
        double *col = &R[(size_t)N * c];
        memset(col, 0, (size_t)N * sizeof *col);
        for (int k = 0; k < n; ++k) {
            if (y[k] == 0.0 || kind[k] < 0) continue;
            if (kind[k] == 2) {
                col[2 * m] += y[k];
                continue;
            }
            const double wk = mass[dof[k]] * y[k];
            double *out = &col[kind[k] == 0 ? 0 : m];
            for (int i = 0; i < m; ++i) out[i] += B->phi[(size_t)nx * i + dof[k]] * wk;
        }
    }
    free(kind), free(dof), free(u), free(y), free(mass);
    return 0;
}

/* spindle loads (carrier axes) of the Eulerian evaluation at y */
static int spindle_euler(rt_euler *E, const double *y, double *F, double s[6])
{
    const int st = rt_euler_rhs(E, y, F);
    memcpy(s, E->md->spindle.F, 3 * sizeof *s);
    memcpy(&s[3], E->md->spindle.M, 3 * sizeof *s);
    return st;
}

/* C (6 x N): the spindle loads' derivatives by eta, zeta and the spin, central differences */
static int spindle_rows_euler(rt_euler *E, const double *y0, const rt_fast_basis *B, int N, double *C)
{
    const rt_model *md = E->md;
    const int nx = B->nx, m = B->m;
    double *y = malloc((size_t)E->n * sizeof *y), *F = malloc((size_t)E->n * sizeof *F);
    if (!y || !F) {
        free(y), free(F);
        return -1;
    }
    int st = 0;
    for (int c = 0; c < N && !st; ++c) {
        memcpy(y, y0, (size_t)E->n * sizeof *y);
        double sp[6], sm[6], h;
        if (c < 2 * m) {
            const int off = c < m ? md->off_x : md->off_v;
            const double *p = &B->phi[(size_t)nx * (c < m ? c : c - m)];
            double pmax = 0.0;
            for (int k = 0; k < nx; ++k) pmax = fmax(pmax, fabs(p[k]));
            h = 1e-7 / pmax;
            for (int k = 0; k < nx; ++k) y[off + k] = y0[off + k] + h * p[k];
            st |= spindle_euler(E, y, F, sp);
            for (int k = 0; k < nx; ++k) y[off + k] = y0[off + k] - h * p[k];
            st |= spindle_euler(E, y, F, sm);
        } else {
            h = 1e-7 * fmax(1.0, fabs(y0[md->off_rim + 1]));
            y[md->off_rim + 1] = y0[md->off_rim + 1] + h;
            st |= spindle_euler(E, y, F, sp);
            y[md->off_rim + 1] = y0[md->off_rim + 1] - h;
            st |= spindle_euler(E, y, F, sm);
        }
        for (int r = 0; r < 6; ++r) C[6 * c + r] = (sp[r] - sm[r]) / (2.0 * h);
    }
    free(y), free(F);
    return st ? -1 : 0;
}

/* the bristles' transport stencil over the active elements (UPWIND3 along their lines) */
static int bristle_transport(rt_fast_op *O, const rt_euler *E, const double *y)
{
    const rt_fast_basis *B = O->B;
    const rt_model *md = E->md;
    const int na = B->nact, ntr = md->mesh.ntread;
    int *act_of = malloc((size_t)(ntr > 0 ? ntr : 1) * sizeof *act_of);
    O->ti = malloc(2 * (size_t)na * 5 * sizeof *O->ti);
    O->tw = malloc(2 * (size_t)na * 5 * sizeof *O->tw);
    if (!act_of || !O->ti || !O->tw) {
        free(act_of);
        return -1;
    }
    for (int k = 0; k < ntr; ++k) act_of[k] = -1;
    for (int a = 0; a < na; ++a) act_of[B->act[a]] = a;
    const int flow = E->omega0 >= 0 ? 1 : -1;
    int nz = 0;
    for (int row = 0; row < 2 * na; ++row) {
        O->tp[row] = nz;
        const int s = md->off_zb + 2 * B->act[row / 2] + row % 2;
        /* its line and place on it */
        for (int l = 0; l < E->nline; ++l) {
            const rt_euler_line *L = &E->lines[l];
            int pos = -1;
            for (int k = 0; k < L->len; ++k)
                if (E->off[L->start + k] == s) pos = k;
            if (pos < 0) continue;
            double w[5];
            rt_cdiff_stencil(L->kind, flow, w);
            for (int k = -2; k <= 2; ++k) {
                if (w[k + 2] == 0.0) continue;
                const int sn = E->off[L->start + ((pos + k) % L->len + L->len) % L->len];
                const int en = (sn - md->off_zb) / 2, an = act_of[en];
                const double wk = w[k + 2] / L->h;
                if (an >= 0) O->ti[nz] = 2 * an + (sn - md->off_zb) % 2, O->tw[nz++] = wk;
                else O->tc[row] += wk * y[sn];
            }
            break;
        }
    }
    O->tp[2 * na] = nz;
    free(act_of);
    return 0;
}

/* O->tn: the positions' transport at the active nodes outside the basis. D Phi along the
 * position lines (CENTRAL4), its M-projection on the basis taken off, at the active nodes' rows */
static int position_transport(rt_fast_op *O, const rt_euler *E)
{
    const rt_fast_basis *B = O->B;
    const rt_model *md = E->md;
    const int nx = B->nx, m = B->m, nn = 3 * B->nnode;
    double *DP = calloc((size_t)nx * m, sizeof *DP), *P = calloc((size_t)m * m, sizeof *P);
    double *MP = malloc((size_t)nx * m * sizeof *MP), *in = malloc((size_t)md->mesh.nc * 2 * sizeof *in);
    O->tn = malloc((size_t)nn * m * sizeof *O->tn);
    if (!DP || !P || !MP || !in || !O->tn) {
        free(DP), free(P), free(MP), free(in);
        return -1;
    }
    double *out = &in[md->mesh.nc];
    const int flow = E->omega0 >= 0 ? 1 : -1;
    for (int l = 0; l < E->nline; ++l) {
        const rt_euler_line *L = &E->lines[l];
        const int s0 = E->off[L->start];
        if (s0 < md->off_x || s0 >= md->off_x + nx || L->len > md->mesh.nc) continue;
        for (int j = 0; j < m; ++j) {
            const double *p = &B->phi[(size_t)nx * j];
            for (int k = 0; k < L->len; ++k) in[k] = p[E->off[L->start + k] - md->off_x], out[k] = 0.0;
            rt_cdiff_apply(L->kind, flow, L->len, L->h, in, 1, out, 1, 1.0);
            for (int k = 0; k < L->len; ++k) DP[(size_t)nx * j + E->off[L->start + k] - md->off_x] = out[k];
        }
    }
    /* P = Phi^T M D Phi */
    for (int f = 0; f < md->mesh.nfree; ++f)
        for (int q = 0; q < 3; ++q) {
            const double w = md->mesh.mass[md->mesh.node_of_free[f]];
            for (int j = 0; j < m; ++j) MP[(size_t)nx * j + 3 * f + q] = w * B->phi[(size_t)nx * j + 3 * f + q];
        }
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, m, m, nx, 1.0, MP, nx, DP, nx, 0.0, P, m);
    /* tn = Omega0 (D Phi at the active rows - Phi_n P) */
    for (int j = 0; j < m; ++j)
        for (int a = 0; a < B->nnode; ++a) {
            const int fi = md->mesh.free_of_node[B->node[a]];
            for (int q = 0; q < 3; ++q)
                O->tn[(size_t)nn * j + 3 * a + q] = fi >= 0 ? E->omega0 * DP[(size_t)nx * j + 3 * fi + q] : 0.0;
        }
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, nn, m, m, -E->omega0, B->phin, nn, P, m, 1.0, O->tn, nn);
    free(DP), free(P), free(MP), free(in);
    return 0;
}

int rt_fast_op_rolling(rt_fast_op *O, const rt_fast_basis *B, rt_rolling *R, rt_err *e)
{
    rt_euler *E = &R->E;
    rt_model *md = E->md;
    if (!B->phi) return rt_err_set(e, ROTYRE_E_ARG, "fast operating point: the basis was read from a cache without its vectors");
    if (!E->free_rim || md->spin != RT_SPIN_FREE)
        return rt_err_set(e, ROTYRE_E_ARG, "fast operating point: rolling needs the free rim of rt_rolling");
    if (md->mesh.nall != B->nall || 3 * md->mesh.nfree != B->nx)
        return rt_err_set(e, ROTYRE_E_ARG, "fast operating point: the basis is of another mesh");
    if (op_alloc(O, B, 1)) {
        rt_fast_op_free(O);
        return rt_err_set(e, ROTYRE_E_NOMEM, "fast operating point: out of memory");
    }
    const int N = O->N;
    rt_csc As, At;
    memset(&As, 0, sizeof As), memset(&At, 0, sizeof At);
    int *of_s = NULL, *of_t = NULL;
    const int use = md->use_contact;
    md->use_contact = 0;
    int st = rt_lin_state_matrix(E, R->y, RT_LIN_RIM_FREE, 0, &As, &of_s, NULL, e);
    md->use_contact = 1;
    if (!st) st = rt_lin_state_matrix(E, R->y, RT_LIN_RIM_FREE, 0, &At, &of_t, NULL, e);
    md->use_contact = use;
    if (!st && (As.nrows != At.nrows || memcmp(of_s, of_t, (size_t)As.nrows * sizeof *of_s)))
        st = rt_err_set(e, ROTYRE_E_SOLVER, "fast operating point: the state matrices differ in their states");
    if (!st && (project_state_matrix(&As, of_s, md, B, O->A, N) || project_state_matrix(&At, of_t, md, B, O->Ac, N)))
        st = rt_err_set(e, ROTYRE_E_NOMEM, "fast operating point: out of memory (projection)");
    if (!st)
        for (size_t k = 0; k < (size_t)N * N; ++k) O->Ac[k] -= O->A[k];
    rt_csc_free(&As), rt_csc_free(&At);
    free(of_s), free(of_t);
    /* the operating point: slots, material velocities, contact forces, bristles, spindle rows */
    if (!st) {
        const int pin = E->pin_rim;
        E->pin_rim = 1; /* the rim's spin drives the transport, as in the state matrix */
        double *F = malloc((size_t)E->n * sizeof *F);
        if (!F) st = rt_err_set(e, ROTYRE_E_NOMEM, "fast operating point: out of memory");
        if (!st && spindle_euler(E, R->y, F, O->out0))
            st = rt_err_set(e, ROTYRE_E_SOLVER, "fast operating point: the steady state could not be evaluated");
        if (!st) {
            memcpy(O->x0, md->x, 3 * (size_t)B->nall * sizeof *O->x0);
            memcpy(O->v0, md->v, 3 * (size_t)B->nall * sizeof *O->v0);
            memcpy(O->f0, md->fc, 3 * (size_t)B->nall * sizeof *O->f0);
            memcpy(O->centre, md->rim.c, sizeof O->centre);
            for (int a = 0; a < B->nact; ++a)
                for (int q = 0; q < 2; ++q) O->zb0[2 * a + q] = R->y[md->off_zb + 2 * B->act[a] + q];
        }
        if (!st && spindle_rows_euler(E, R->y, B, N, O->C))
            st = rt_err_set(e, ROTYRE_E_SOLVER, "fast operating point: the spindle rows could not be evaluated");
        if (!st) spindle_euler(E, R->y, F, O->out0); /* the model back at the steady state */
        E->pin_rim = pin;
        free(F);
    }
    if (!st && (bristle_transport(O, E, R->y) || position_transport(O, E)))
        st = rt_err_set(e, ROTYRE_E_NOMEM, "fast operating point: out of memory");
    if (st) {
        rt_fast_op_free(O);
        return st;
    }
    O->omega0 = E->omega0, O->speed = E->speed;
    memcpy(O->road_vel, E->ground.state.vel, sizeof O->road_vel);
    return ROTYRE_OK;
}
