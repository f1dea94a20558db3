/* The pressure state of the linear model under the gas law (docs/theory.md §10.2). */
#include "gas_state.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"
#include "shell.h"

void rt_lin_gas_free(rt_lin_gas *g)
{
    free(g->w);
    memset(g, 0, sizeof *g);
}

void rt_lin_gas_row(const rt_lin_gas *g, const rt_csc *M, double *out)
{
    for (int j = 0; j < M->ncols; ++j) {
        double s = 0.0;
        for (int64_t q = M->p[j]; q < M->p[j + 1]; ++q)
            if (M->i[q] < g->n0) s += g->w[M->i[q]] * M->x[q];
        out[j] = s;
    }
}

int rt_lin_gas_augment(rt_euler *E, const double *y, rt_csc *A, int **state_of, rt_lin_gas *g, rt_err *e)
{
    memset(g, 0, sizeof *g);
    rt_model *md = E->md;
    if (!(md->gas_pvn > 0)) return ROTYRE_OK;
    const rt_mesh *m = &md->mesh;
    const int n0 = A->nrows;
    double *F = malloc((size_t)E->n * sizeof *F), *fu = calloc((size_t)3 * m->nall, sizeof *fu);
    double *yt = malloc((size_t)E->n * sizeof *yt);
    double *row = calloc((size_t)n0 + 1, sizeof *row), *col = calloc((size_t)n0, sizeof *col);
    g->w = calloc((size_t)n0, sizeof *g->w);
    int *so = realloc(*state_of, ((size_t)n0 + 1) * sizeof *so);
    if (!F || !fu || !yt || !row || !col || !g->w || !so) {
        if (so) *state_of = so;
        free(F), free(fu), free(yt), free(row), free(col), rt_lin_gas_free(g);
        return rt_err_set(e, ROTYRE_E_NOMEM, "linear model, gas law: out of memory");
    }
    *state_of = so;
    so[n0] = -1;
    /* the steady state's pressure and volume, and dV/dx: the forces of unit pressure */
    int st = rt_euler_rhs(E, y, F);
    g->active = 1, g->n0 = n0;
    g->p = md->pressure, g->V = md->volume, g->n = md->p->gas_polytropic_index;
    shell_pressure_forces(m, 1.0, md->x, md->rim.c, fu);
    const double dpdV = -g->n * g->p / g->V;
    for (int k = 0; k < n0 && st >= 0; ++k) {
        const int s = so[k];
        if (s >= md->off_x && s < md->off_v) {
            const int f = (s - md->off_x) / 3, a = (s - md->off_x) % 3;
            g->w[k] = dpdV * fu[3 * m->node_of_free[f] + a];
        } else if (s >= md->off_v && s < md->off_ef) {
            const int f = (s - md->off_v) / 3, a = (s - md->off_v) % 3, id = m->node_of_free[f];
            col[k] = fu[3 * id + a] / m->mass[id]; /* dF_v / dp */
        } else if (md->spin == RT_SPIN_FREE && s == md->off_rim) {
            /* the rim angle turns the beads under the free nodes: dV/dphi by central differences */
            const double h = 1e-6;
            memcpy(yt, y, (size_t)E->n * sizeof *yt);
            yt[s] = y[s] + h;
            md->pressure_held++;
            st = rt_euler_rhs(E, yt, F);
            const double Vp = md->volume;
            yt[s] = y[s] - h;
            if (st >= 0) st = rt_euler_rhs(E, yt, F);
            md->pressure_held--;
            g->w[k] = dpdV * (Vp - md->volume) / (2 * h);
        }
    }
    if (st < 0) {
        free(F), free(fu), free(yt), free(row), free(col), rt_lin_gas_free(g);
        return rt_err_set(e, ROTYRE_E_SOLVER, "linear model, gas law: the model could not be evaluated (status %d)", st);
    }
    rt_lin_gas_row(g, A, row); /* d(pi)/dt = w^T (A_f y + u pi): the row, and w^T u at the diagonal */
    double wu = 0.0;
    for (int k = 0; k < n0; ++k) wu += g->w[k] * col[k];
    row[n0] = wu;
    /* the augmented matrix: each column with row n0 appended; then the pressure column */
    int64_t nz = A->p[n0] + 1;
    for (int j = 0; j < n0; ++j) nz += row[j] != 0.0;
    for (int k = 0; k < n0; ++k) nz += col[k] != 0.0;
    rt_csc B;
    st = rt_csc_alloc(&B, n0 + 1, n0 + 1, nz, e);
    if (!st) {
        int64_t q = 0;
        for (int j = 0; j < n0; ++j) {
            B.p[j] = q;
            for (int64_t r = A->p[j]; r < A->p[j + 1]; ++r) B.i[q] = A->i[r], B.x[q++] = A->x[r];
            if (row[j] != 0.0) B.i[q] = n0, B.x[q++] = row[j];
        }
        B.p[n0] = q;
        for (int k = 0; k < n0; ++k)
            if (col[k] != 0.0) B.i[q] = k, B.x[q++] = col[k];
        B.i[q] = n0, B.x[q++] = row[n0]; /* the diagonal, stored even when 0 */
        B.p[n0 + 1] = q;
        rt_csc_free(A);
        *A = B;
    }
    rt_euler_rhs(E, y, F); /* the model's last evaluation at the steady state */
    free(F), free(fu), free(yt), free(row), free(col);
    if (st) rt_lin_gas_free(g);
    return st;
}
