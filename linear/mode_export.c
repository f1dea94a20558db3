/* Mode shapes for people: drawing lines and the MAT file (§15.5). */
#include "mode_export.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mat_file.h"

int rt_mode_lines_size(const rt_mesh *m) { return 4 * m->nc + 4 * m->nl; }

/* carrier-axes vector of the world vector w */
static void to_carrier(const double *R, const double *w, double *c)
{
    for (int a = 0; a < 3; ++a) c[a] = R[3 * a] * w[0] + R[3 * a + 1] * w[1] + R[3 * a + 2] * w[2];
}

/* position of node id at the state y, carrier axes about the centre */
static void node_position(const rt_model *md, const double *y, int id, double *p)
{
    const rt_mesh *m = &md->mesh;
    const int f = m->free_of_node[id];
    double w[3];
    for (int a = 0; a < 3; ++a) w[a] = (f >= 0 ? y[md->off_x + 3 * f + a] : md->x[3 * id + a]) - md->rim.c[a];
    to_carrier(md->rim.R, w, p);
}

/* node id's steady position p and its displacement d in the mode (real part of u rot, times sc) */
static void node_mode(const rt_model *md, const double *y, const double complex *u, double complex rot, double sc,
                      int id, double p[3], double d[3])
{
    const int f = md->mesh.free_of_node[id];
    double w[3] = {0, 0, 0};
    node_position(md, y, id, p);
    if (f >= 0)
        for (int a = 0; a < 3; ++a) w[a] = sc * creal(u[3 * f + a] * rot);
    to_carrier(md->rim.R, w, d);
}

void rt_mode_lines(const rt_model *md, const double *y, const double complex *u, double *out)
{
    const rt_mesh *m = &md->mesh;
    const int nc = m->nc, nl = m->nl, jc = nl / 2;
    /* the phase that makes the real part largest: a = arg(sum u^2) / 2 */
    double complex s2 = 0;
    for (int q = 0; q < 3 * m->nfree; ++q) s2 += u[q] * u[q];
    const double complex rot = cexp(-I * 0.5 * carg(s2));
    double umax = 0;
    for (int q = 0; q < 3 * m->nfree; ++q) umax = fmax(umax, fabs(creal(u[q] * rot)));
    const double sc = umax > 0 ? 1.0 / umax : 0.0;
    double *cx = out, *cz = out + nc, *cdx = out + 2 * nc, *cdz = out + 3 * nc;
    int istar = 0;
    double amax = -1;
    for (int i = 0; i < nc; ++i) {
        double p[3], d[3];
        node_mode(md, y, u, rot, sc, rt_node_id(m, i, jc), p, d);
        cx[i] = p[0], cz[i] = p[2], cdx[i] = d[0], cdz[i] = d[2];
        const double amp = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (amp > amax) amax = amp, istar = i;
    }
    double *sy = out + 4 * nc, *sr = sy + nl, *sdy = sr + nl, *sdr = sdy + nl;
    for (int j = 0; j < nl; ++j) {
        double p[3], d[3];
        node_mode(md, y, u, rot, sc, rt_node_id(m, istar, j), p, d);
        const double r = hypot(p[0], p[2]);
        sy[j] = p[1], sr[j] = r;
        sdy[j] = d[1], sdr[j] = r > 0 ? (p[0] * d[0] + p[2] * d[2]) / r : 0.0;
    }
}

int rt_mode_shapes_write(const char *path, const rt_model *md, const double *y, int nm, const rt_rolling_mode *modes,
                         const int *which, const double complex *shapes, rt_err *e)
{
    const rt_mesh *m = &md->mesh;
    const int nf = m->nfree, nx = 3 * nf;
    double *X = malloc((size_t)nf * 3 * sizeof *X), *ij = malloc((size_t)nf * 2 * sizeof *ij);
    double *fr = malloc((size_t)(nm + 1) * sizeof *fr), *zt = malloc((size_t)(nm + 1) * sizeof *zt);
    double complex *S = malloc(((size_t)nx * nm + 1) * sizeof *S);
    const char **names = malloc((size_t)(nm + 1) * sizeof *names);
    if (!X || !ij || !fr || !zt || !S || !names) {
        free(X), free(ij), free(fr), free(zt), free(S), free(names);
        return rt_err_set(e, ROTYRE_E_NOMEM, "mode shapes: out of memory");
    }
    for (int f = 0; f < nf; ++f) {
        const int id = m->node_of_free[f];
        double p[3];
        node_position(md, y, id, p);
        for (int a = 0; a < 3; ++a) X[f + (size_t)nf * a] = p[a];
        ij[f] = id % m->nc, ij[f + nf] = id / m->nc;
    }
    for (int k = 0; k < nm; ++k) {
        const rt_rolling_mode *mk = &modes[which[k]];
        fr[k] = mk->freq_hz, zt[k] = mk->damping_ratio, names[k] = mk->name;
        const double complex *u = &shapes[(size_t)nx * which[k]];
        for (int f = 0; f < nf; ++f) {
            double complex c[3];
            for (int a = 0; a < 3; ++a)
                c[a] = md->rim.R[3 * a] * u[3 * f] + md->rim.R[3 * a + 1] * u[3 * f + 1] + md->rim.R[3 * a + 2] * u[3 * f + 2];
            for (int a = 0; a < 3; ++a) S[(size_t)nx * k + 3 * f + a] = c[a];
        }
    }
    rt_mat_file *mf;
    int st = rt_mat_open(&mf, path, e);
    if (!st) st = rt_mat_string(mf, "rotyre_format", "rotyre mode shapes 1", e);
    if (!st) st = rt_mat_dense(mf, "X", nf, 3, X, e);
    if (!st) st = rt_mat_dense(mf, "node_ij", nf, 2, ij, e);
    if (!st) st = rt_mat_dense_complex(mf, "shapes", nx, nm, S, e);
    if (!st) st = rt_mat_dense(mf, "freq_hz", nm, 1, fr, e);
    if (!st) st = rt_mat_dense(mf, "damping_ratio", nm, 1, zt, e);
    if (!st) st = rt_mat_strings(mf, "names", nm, (const char *const *)names, e);
    if (!st) st = rt_mat_close(mf, e);
    else rt_mat_discard(mf);
    free(X), free(ij), free(fr), free(zt), free(S), free(names);
    return st;
}
