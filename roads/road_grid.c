/*
 * Regular height grid: the fast bilinear evaluator and the .rgd file format
 * (specification in docs/roads.md, "Regular grid file"). Enveloping writes this format.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "road_internal.h"
#include "rotyre/rotyre.h"
#include "rt_file.h"

#define RGD_MAGIC "ROTYRE_RGD"
#define RGD_MAX_VALUES ((size_t)1 << 28) /* 2 GiB of doubles: a sane upper bound */

int rt_grid_new(int nx, int ny, double x0, double y0, double dx, double dy, rt_grid **out, rt_err *e)
{
    *out = NULL;
    if (nx < 2 || ny < 2) return rt_err_set(e, ROTYRE_E_ARG, "grid: needs at least 2 x 2 nodes, got %d x %d", nx, ny);
    if ((size_t)nx * (size_t)ny > RGD_MAX_VALUES)
        return rt_err_set(e, ROTYRE_E_ARG, "grid: %d x %d nodes is more than %zu", nx, ny, RGD_MAX_VALUES);
    if (!isfinite(x0) || !isfinite(y0) || !(dx > 0.0) || !(dy > 0.0) || !isfinite(dx) || !isfinite(dy))
        return rt_err_set(e, ROTYRE_E_ARG, "grid: origin must be finite and spacings finite and > 0");
    rt_grid *g = calloc(1, sizeof *g);
    double *z = calloc((size_t)nx * (size_t)ny, sizeof *z);
    if (!g || !z) {
        free(g), free(z);
        return rt_err_set(e, ROTYRE_E_NOMEM, "grid: out of memory for %d x %d nodes", nx, ny);
    }
    g->nx = nx, g->ny = ny;
    g->x0 = x0, g->y0 = y0, g->dx = dx, g->dy = dy;
    g->inv_dx = 1.0 / dx, g->inv_dy = 1.0 / dy;
    g->mu = 1.0;
    g->z = z;
    *out = g;
    return ROTYRE_OK;
}

void rt_grid_free(rt_grid *g)
{
    if (!g) return;
    free(g->z);
    free(g);
}

void rt_grid_eval(const rt_grid *g, double x, double y, double *z, double *dzdx, double *dzdy)
{
    const int nx = g->nx;
    const double fx = (x - g->x0) * g->inv_dx, fy = (y - g->y0) * g->inv_dy;
    /* clamp to the grid (border values held); fmin/fmax compile to minsd/maxsd */
    const double cx = fmin(fmax(fx, 0.0), (double)(nx - 1));
    const double cy = fmin(fmax(fy, 0.0), (double)(g->ny - 1));
    int ix = (int)cx, iy = (int)cy;
    ix = ix < nx - 2 ? ix : nx - 2; /* the last node belongs to the last cell */
    iy = iy < g->ny - 2 ? iy : g->ny - 2;
    const double tx = cx - ix, ty = cy - iy;
    const double *p = g->z + (size_t)iy * (size_t)nx + (size_t)ix;
    const double z00 = p[0], z10 = p[1], z01 = p[nx], z11 = p[nx + 1];
    const double a = z00 + tx * (z10 - z00), b = z01 + tx * (z11 - z01);
    *z = a + ty * (b - a);
    /* outside along a direction the held surface is flat in it: gradient 0 (mask, no branch) */
    const double in_x = (double)(fx == cx), in_y = (double)(fy == cy);
    *dzdx = ((z10 - z00) + ty * ((z11 - z01) - (z10 - z00))) * g->inv_dx * in_x;
    *dzdy = (b - a) * g->inv_dy * in_y;
}

int rt_surf_grid(rt_surface *s, rt_grid *g, rt_err *e)
{
    if (!g) return rt_err_set(e, ROTYRE_E_ARG, "grid: NULL");
    if (g->nx < 2 || g->ny < 2 || !g->z || !(g->dx > 0.0) || !(g->dy > 0.0) || !isfinite(g->x0) ||
        !isfinite(g->y0) || !isfinite(g->dx) || !isfinite(g->dy) || !(g->mu > 0.0) || !isfinite(g->mu)) {
        rt_grid_free(g);
        return rt_err_set(e, ROTYRE_E_ARG, "grid: invalid sizes, spacing or friction");
    }
    size_t n = (size_t)g->nx * (size_t)g->ny;
    for (size_t k = 0; k < n; ++k)
        if (!isfinite(g->z[k])) {
            int ix = (int)(k % (size_t)g->nx), iy = (int)(k / (size_t)g->nx);
            rt_grid_free(g);
            return rt_err_set(e, ROTYRE_E_ARG, "grid: height at node (%d, %d) is not finite", ix, iy);
        }
    /* callers may have changed dx/dy after rt_grid_new: keep the inverses consistent */
    g->inv_dx = 1.0 / g->dx;
    g->inv_dy = 1.0 / g->dy;
    s->kind = RT_ROAD_GRID;
    s->grid = g;
    return ROTYRE_OK;
}

/* ---- writer ---- */

/* byte-wise little-endian coding: independent of the host's byte order */
static void put_le64(unsigned char *b, double v)
{
    uint64_t u;
    memcpy(&u, &v, 8);
    for (int i = 0; i < 8; ++i) b[i] = (unsigned char)(u >> (8 * i));
}

static double get_le64(const unsigned char *b)
{
    uint64_t u = 0;
    for (int i = 0; i < 8; ++i) u |= (uint64_t)b[i] << (8 * i);
    double v;
    memcpy(&v, &u, 8);
    return v;
}

int rt_grid_write_arrays(const char *path, int nx, int ny, double x0, double y0, double dx, double dy,
                         const double *z, int binary, rt_err *e)
{
    if (!path || !z) return rt_err_set(e, ROTYRE_E_ARG, "grid write: NULL argument");
    if (nx < 2 || ny < 2 || !(dx > 0.0) || !(dy > 0.0) || !isfinite(x0) || !isfinite(y0) || !isfinite(dx) ||
        !isfinite(dy))
        return rt_err_set(e, ROTYRE_E_ARG, "%s: grid write: invalid sizes or spacing", path);
    size_t n = (size_t)nx * (size_t)ny;
    for (size_t k = 0; k < n; ++k)
        if (!isfinite(z[k]))
            return rt_err_set(e, ROTYRE_E_ARG, "%s: grid write: height at node (%zu, %zu) is not finite", path,
                              k % (size_t)nx, k / (size_t)nx);
    FILE *f = fopen(path, "wb");
    if (!f) return rt_err_set(e, ROTYRE_E_IO, "%s: cannot create: %s", path, strerror(errno));
    /* %.17g round-trips every double exactly */
    fprintf(f, RGD_MAGIC " 1\n# rotyre regular height grid, SI units (m); z[iy*nx+ix] at (x0+ix*dx, y0+iy*dy)\n");
    fprintf(f, "NX %d\nNY %d\nX0 %.17g\nY0 %.17g\nDX %.17g\nDY %.17g\nFORMAT %s\nDATA\n", nx, ny, x0, y0, dx, dy,
            binary ? "binary" : "ascii");
    if (binary) {
        unsigned char buf[8 * 512];
        size_t k = 0;
        while (k < n) {
            size_t m = n - k < 512 ? n - k : 512;
            for (size_t j = 0; j < m; ++j) put_le64(buf + 8 * j, z[k + j]);
            if (fwrite(buf, 8, m, f) != m) break;
            k += m;
        }
    } else {
        for (int iy = 0; iy < ny; ++iy) {
            const double *row = z + (size_t)iy * (size_t)nx;
            for (int ix = 0; ix < nx; ++ix) fprintf(f, ix ? " %.17g" : "%.17g", row[ix]);
            fputc('\n', f);
        }
    }
    int bad = ferror(f);
    if (fclose(f) || bad) return rt_err_set(e, ROTYRE_E_IO, "%s: write error", path);
    return ROTYRE_OK;
}

int rt_grid_write(const rt_grid *g, const char *path, int binary, rt_err *e)
{
    if (!g) return rt_err_set(e, ROTYRE_E_ARG, "grid write: NULL grid");
    return rt_grid_write_arrays(path, g->nx, g->ny, g->x0, g->y0, g->dx, g->dy, g->z, binary, e);
}

/* ---- reader ---- */

static int read_all(const char *path, unsigned char **buf, size_t *len, rt_err *e)
{
    *buf = NULL;
    *len = 0;
    FILE *f;
    const int st = rt_open_regular(path, &f, NULL, e);
    if (st) return st;
    size_t cap = 1 << 16, n = 0;
    unsigned char *b = malloc(cap);
    while (b) {
        if (n == cap) {
            if (cap > ((size_t)1 << 32)) {
                free(b), fclose(f);
                return rt_err_set(e, ROTYRE_E_INPUT, "%s: file larger than 4 GiB", path);
            }
            unsigned char *nb = realloc(b, cap * 2);
            if (!nb) {
                free(b);
                b = NULL;
                break;
            }
            b = nb, cap *= 2;
        }
        size_t r = fread(b + n, 1, cap - n, f);
        n += r;
        if (r == 0) break;
    }
    int err = ferror(f);
    fclose(f);
    if (!b) return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", path);
    if (err) {
        free(b);
        return rt_err_set(e, ROTYRE_E_IO, "%s: read error", path);
    }
    *buf = b;
    *len = n;
    return ROTYRE_OK;
}

typedef struct hdr_key {
    const char *name;
    int line;
    char val[128];
} hdr_key;

enum { K_NX, K_NY, K_X0, K_Y0, K_DX, K_DY, K_MU, K_FORMAT, K_N };
static const char *const KEY_NAMES[K_N] = {"NX", "NY", "X0", "Y0", "DX", "DY", "MU", "FORMAT"};

static int hdr_real(const char *path, const hdr_key *k, int data_line, int required, double def, double *out,
                    rt_err *e)
{
    if (!k->line) {
        if (required) return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: missing required key", path, data_line, k->name);
        *out = def;
        return ROTYRE_OK;
    }
    char *end;
    double v = strtod(k->val, &end); /* ERANGE is not checked: it is set for subnormals too */
    if (end == k->val || *end)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: '%s' is not a number", path, k->line, k->name, k->val);
    if (!isfinite(v)) return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: value is not finite", path, k->line, k->name);
    *out = v;
    return ROTYRE_OK;
}

static int hdr_int(const char *path, const hdr_key *k, int data_line, int *out, rt_err *e)
{
    double v = 0.0;
    int st = hdr_real(path, k, data_line, 1, 0, &v, e);
    if (st) return st;
    if (v != floor(v) || v < 2 || v > 1e9)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: '%s' must be a whole number >= 2", path, k->line, k->name,
                          k->val);
    *out = (int)v;
    return ROTYRE_OK;
}

int rt_grid_read(const char *path, rt_grid **out, rt_err *e)
{
    *out = NULL;
    unsigned char *buf;
    size_t len;
    int st = read_all(path, &buf, &len, e);
    if (st) return st;
    hdr_key keys[K_N];
    for (int i = 0; i < K_N; ++i) {
        keys[i].name = KEY_NAMES[i];
        keys[i].line = 0;
        keys[i].val[0] = '\0';
    }
    size_t pos = 0;
    int line = 0, data_line = 0;
    /* header: one "KEY value" per line up to DATA */
    while (pos < len && !data_line) {
        ++line;
        size_t b = pos;
        while (pos < len && buf[pos] != '\n') ++pos;
        size_t n = pos - b;
        if (pos < len) ++pos;
        char l[256];
        if (n >= sizeof l) {
            free(buf);
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: header line longer than %zu characters", path, line,
                              sizeof l - 1);
        }
        memcpy(l, buf + b, n);
        l[n] = '\0';
        if (n && l[n - 1] == '\r') l[--n] = '\0';
        if (memchr(l, '\0', n)) {
            free(buf);
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: NUL byte in the header", path, line);
        }
        char *p = l;
        while (isspace((unsigned char)*p)) ++p;
        if (line == 1) {
            int ver = 0;
            char tail[8];
            if (strncmp(p, RGD_MAGIC, strlen(RGD_MAGIC)) || sscanf(p + strlen(RGD_MAGIC), "%d %7s", &ver, tail) != 1) {
                free(buf);
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:1: " RGD_MAGIC ": not a regular-grid file (first line must be '" RGD_MAGIC " 1')", path);
            }
            if (ver != 1) {
                free(buf);
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:1: " RGD_MAGIC ": version %d is not supported (only 1)", path, ver);
            }
            continue;
        }
        if (!*p || *p == '#') continue;
        char name[32], val[128], extra[8];
        int nf = sscanf(p, "%31s %127s %7s", name, val, extra);
        if (nf >= 1 && !strcasecmp(name, "DATA")) {
            if (nf != 1) {
                free(buf);
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: DATA: unexpected text after DATA", path, line);
            }
            data_line = line;
            break;
        }
        if (nf != 2) {
            free(buf);
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: expected 'KEY value'", path, line, nf ? name : "?");
        }
        int k = -1;
        for (int i = 0; i < K_N; ++i)
            if (!strcasecmp(name, KEY_NAMES[i])) k = i;
        if (k < 0) {
            free(buf);
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: unknown key", path, line, name);
        }
        if (keys[k].line) {
            int first = keys[k].line;
            free(buf);
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: key given twice (first at line %d)", path, line,
                              keys[k].name, first);
        }
        keys[k].line = line;
        snprintf(keys[k].val, sizeof keys[k].val, "%s", val);
    }
    if (!data_line) {
        free(buf);
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: DATA: missing (the header must end with a DATA line)", path,
                          line > 0 ? line : 1);
    }
    int nx = 0, ny = 0;
    double x0 = 0, y0 = 0, dx = 0, dy = 0, mu = 1.0;
    if ((st = hdr_int(path, &keys[K_NX], data_line, &nx, e)) || (st = hdr_int(path, &keys[K_NY], data_line, &ny, e)) ||
        (st = hdr_real(path, &keys[K_X0], data_line, 1, 0, &x0, e)) ||
        (st = hdr_real(path, &keys[K_Y0], data_line, 1, 0, &y0, e)) ||
        (st = hdr_real(path, &keys[K_DX], data_line, 1, 0, &dx, e)) ||
        (st = hdr_real(path, &keys[K_DY], data_line, 1, 0, &dy, e)) ||
        (st = hdr_real(path, &keys[K_MU], data_line, 0, 1.0, &mu, e))) {
        free(buf);
        return st;
    }
    if (!(dx > 0.0)) st = rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: DX: must be > 0", path, keys[K_DX].line);
    else if (!(dy > 0.0)) st = rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: DY: must be > 0", path, keys[K_DY].line);
    else if (!(mu > 0.0)) st = rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: MU: must be > 0", path, keys[K_MU].line);
    int binary = 0;
    if (!st && keys[K_FORMAT].line) {
        if (!strcasecmp(keys[K_FORMAT].val, "binary")) binary = 1;
        else if (strcasecmp(keys[K_FORMAT].val, "ascii"))
            st = rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: FORMAT: '%s' is neither 'ascii' nor 'binary'", path,
                            keys[K_FORMAT].line, keys[K_FORMAT].val);
    }
    if (!st && (size_t)nx * (size_t)ny > RGD_MAX_VALUES)
        st = rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: NX: %d x %d nodes is more than %zu", path, keys[K_NX].line, nx,
                        ny, RGD_MAX_VALUES);
    rt_grid *g = NULL;
    if (!st) {
        st = rt_grid_new(nx, ny, x0, y0, dx, dy, &g, e);
        if (st) rt_err_prefix(e, st, "%s:%d", path, data_line);
    }
    if (st) {
        free(buf);
        return st;
    }
    g->mu = mu;
    const size_t n = (size_t)nx * (size_t)ny;
    if (binary) {
        size_t have = len - pos;
        if (have < 8 * n) {
            st = rt_err_set(e, ROTYRE_E_INPUT,
                            "%s:%d: DATA: truncated binary block: %zu bytes expected after this line, %zu found", path,
                            data_line, 8 * n, have);
        } else if (have > 8 * n) {
            st = rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: DATA: %zu unexpected bytes after the %zu binary values", path,
                            data_line, have - 8 * n, n);
        } else {
            for (size_t k = 0; k < n && !st; ++k) {
                g->z[k] = get_le64(buf + pos + 8 * k);
                if (!isfinite(g->z[k]))
                    st = rt_err_set(e, ROTYRE_E_INPUT,
                                    "%s:%d: DATA: binary value %zu (ix %zu, iy %zu) is not finite (NaN/Inf not allowed)",
                                    path, data_line, k, k % (size_t)nx, k / (size_t)nx);
            }
        }
    } else {
        size_t k = 0;
        int l = data_line + 1, last = data_line; /* last: line of the last value read */
        while (pos < len && !st) {
            unsigned char c = buf[pos];
            if (c == '\n') {
                ++l, ++pos;
                continue;
            }
            if (isspace(c)) {
                ++pos;
                continue;
            }
            size_t b = pos;
            last = l;
            while (pos < len && !isspace(buf[pos])) ++pos;
            char tok[64];
            size_t tn = pos - b;
            if (tn >= sizeof tok) tn = sizeof tok - 1;
            memcpy(tok, buf + b, tn);
            tok[tn] = '\0';
            if (k == n) {
                st = rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: DATA: more than NX*NY = %zu values", path, l, n);
                break;
            }
            char *end;
            double v = strtod(tok, &end); /* overflow is infinite; subnormals (ERANGE too) are numbers */
            if (end == tok || *end || (pos - b) >= sizeof tok)
                st = rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: DATA: '%s' is not a number (value %zu: ix %zu, iy %zu)",
                                path, l, tok, k, k % (size_t)nx, k / (size_t)nx);
            else if (!isfinite(v))
                st = rt_err_set(e, ROTYRE_E_INPUT,
                                "%s:%d: DATA: '%s' is not finite (value %zu: ix %zu, iy %zu; NaN/Inf not allowed)",
                                path, l, tok, k, k % (size_t)nx, k / (size_t)nx);
            else
                g->z[k++] = v;
        }
        if (!st && k < n)
            st = rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: DATA: truncated: %zu of NX*NY = %zu values found", path,
                            last, k, n);
    }
    free(buf);
    if (st) {
        rt_grid_free(g);
        return st;
    }
    *out = g;
    return ROTYRE_OK;
}
