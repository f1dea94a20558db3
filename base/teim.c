/* TeimOrbit reader: see teim.h for the syntax accepted. */
#include "teim.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "name_set.h"
#include "rotyre/rotyre.h"
#include "rt_file.h"

#define MAX_LINE 4096
#define MAX_COLS 64
#define MAX_UNUSED_WARNINGS 50 /* listed one by one; the rest are counted */

static char *dup_upper(const char *s, size_t n)
{
    char *d = malloc(n + 1);
    if (!d) return NULL;
    for (size_t i = 0; i < n; ++i) d[i] = (char)toupper((unsigned char)s[i]);
    d[n] = '\0';
    return d;
}

static char *dup_n(const char *s, size_t n)
{
    char *d = malloc(n + 1);
    if (!d) return NULL;
    memcpy(d, s, n);
    d[n] = '\0';
    return d;
}

static int grow(void **p, int *cap, int need, size_t elem)
{
    if (need <= *cap) return 0;
    int c = *cap ? *cap * 2 : 16;
    while (c < need) c *= 2;
    void *q = realloc(*p, (size_t)c * elem);
    if (!q) return -1;
    memset((char *)q + (size_t)*cap * elem, 0, (size_t)(c - *cap) * elem);
    *p = q;
    *cap = c;
    return 0;
}

/* Parse a number that must fill the whole token; accepts a Fortran D exponent. */
static int parse_number(const char *tok, size_t n, double *v)
{
    char buf[128];
    if (n == 0 || n >= sizeof buf) return -1;
    for (size_t i = 0; i < n; ++i) {
        char c = tok[i];
        buf[i] = (c == 'd' || c == 'D') ? 'e' : c;
    }
    buf[n] = '\0';
    /* reject words strtod would accept ("inf", "nan", hex) : we want plain decimals */
    for (size_t i = 0; i < n; ++i) {
        char c = buf[i];
        if (!(isdigit((unsigned char)c) || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E'))
            return -1;
    }
    char *end;
    double x = strtod(buf, &end);
    /* overflow gives an infinity; ERANGE alone is no error: strtod sets it for subnormals */
    if (end != buf + n || !isfinite(x)) return -1;
    *v = x;
    return 0;
}

/* Strip a trailing comment ($ or ! outside quotes) and surrounding blanks. */
static void strip_line(char *s)
{
    char q = 0;
    for (char *p = s; *p; ++p) {
        if (q) {
            if (*p == q) q = 0;
        } else if (*p == '\'' || *p == '"') {
            q = *p;
        } else if (*p == '$' || *p == '!') {
            *p = '\0';
            break;
        }
    }
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
    size_t k = 0;
    while (s[k] && isspace((unsigned char)s[k])) ++k;
    if (k) memmove(s, s + k, n - k + 1);
}

static int valid_name_char(char c)
{
    return !(c == '[' || c == ']' || c == '{' || c == '}' || c == '(' || c == ')' || c == '$' ||
             c == '!' || c == '=' || c == '\'' || c == '"' || isspace((unsigned char)c));
}

/* ---- units ---- */

typedef struct unit_name {
    const char *name;
    double factor;
} unit_name;

static const unit_name LENGTH_UNITS[] = {
    {"METER", 1.0}, {"METERS", 1.0}, {"M", 1.0}, {"METRE", 1.0}, {"MM", 1e-3}, {"MILLIMETER", 1e-3},
    {"MILLIMETRE", 1e-3}, {"CM", 1e-2}, {"CENTIMETER", 1e-2}, {"KM", 1e3}, {"KILOMETER", 1e3},
    {"IN", 0.0254}, {"INCH", 0.0254}, {"INCHES", 0.0254}, {"FOOT", 0.3048}, {"FT", 0.3048},
    {"FEET", 0.3048}, {"MILE", 1609.344}, {NULL, 0}};
static const unit_name FORCE_UNITS[] = {
    {"NEWTON", 1.0}, {"N", 1.0}, {"KILO_NEWTON", 1e3}, {"KN", 1e3}, {"KILONEWTON", 1e3},
    {"MILLI_NEWTON", 1e-3}, {"POUND_FORCE", 4.4482216152605}, {"LBF", 4.4482216152605},
    {"KPOUND_FORCE", 4448.2216152605}, {"KILOGRAM_FORCE", 9.80665}, {"KGF", 9.80665},
    {"DYNE", 1e-5}, {"OUNCE_FORCE", 0.27801385095378}, {NULL, 0}};
static const unit_name MASS_UNITS[] = {
    {"KG", 1.0}, {"KILOGRAM", 1.0}, {"GRAM", 1e-3}, {"G", 1e-3}, {"TONNE", 1e3},
    {"MEGAGRAM", 1e3}, {"POUND_MASS", 0.45359237}, {"LBM", 0.45359237},
    {"KPOUND_MASS", 453.59237}, {"SLUG", 14.593902937}, {"OUNCE_MASS", 0.028349523125},
    {NULL, 0}};
static const unit_name TIME_UNITS[] = {
    {"SECOND", 1.0}, {"SECONDS", 1.0}, {"SEC", 1.0}, {"S", 1.0}, {"MILLI", 1e-3},
    {"MILLISECOND", 1e-3}, {"MS", 1e-3}, {"MINUTE", 60.0}, {"MIN", 60.0}, {"HOUR", 3600.0},
    {NULL, 0}};
static const unit_name ANGLE_UNITS[] = {
    {"RADIAN", 1.0}, {"RADIANS", 1.0}, {"RAD", 1.0}, {"DEGREE", M_PI / 180.0},
    {"DEGREES", M_PI / 180.0}, {"DEG", M_PI / 180.0}, {NULL, 0}};
static const unit_name PRESSURE_UNITS[] = {
    {"PASCAL", 1.0}, {"PA", 1.0}, {"KPA", 1e3}, {"KILOPASCAL", 1e3}, {"MPA", 1e6},
    {"BAR", 1e5}, {"MBAR", 1e2}, {"PSI", 6894.757293168}, {"N/M^2", 1.0}, {"N/MM^2", 1e6},
    {NULL, 0}};

static int lookup_unit(const unit_name *tab, const char *s, double *f)
{
    for (const unit_name *u = tab; u->name; ++u)
        if (strcasecmp(u->name, s) == 0) {
            *f = u->factor;
            return 0;
        }
    return -1;
}

static int apply_unit(rt_teim *t, const rt_tkey *k, rt_err *e)
{
    const unit_name *tab = NULL;
    double *dst = NULL;
    if (!strcmp(k->name, "LENGTH")) tab = LENGTH_UNITS, dst = &t->f_length;
    else if (!strcmp(k->name, "FORCE")) tab = FORCE_UNITS, dst = &t->f_force;
    else if (!strcmp(k->name, "MASS")) tab = MASS_UNITS, dst = &t->f_mass;
    else if (!strcmp(k->name, "TIME")) tab = TIME_UNITS, dst = &t->f_time;
    else if (!strcmp(k->name, "ANGLE")) tab = ANGLE_UNITS, dst = &t->f_angle;
    else if (!strcmp(k->name, "PRESSURE")) tab = PRESSURE_UNITS, dst = &t->f_pressure;
    else return 0; /* e.g. TEMPERATURE: left as a normal key (unused -> warning) */
    if (!k->is_string)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: unit must be a quoted name, e.g. 'meter'",
                          t->path, k->line, k->name);
    double f;
    if (lookup_unit(tab, k->str, &f))
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: unknown unit '%s'", t->path, k->line,
                          k->name, k->str);
    *dst = f;
    if (dst == &t->f_pressure) t->has_pressure_unit = 1;
    ((rt_tkey *)k)->used = 1;
    return 0;
}

/* ---- parsing ---- */

typedef struct parser {
    rt_teim *t;
    rt_err *e;
    char *block, *sub;      /* current (owned by the block list) */
    rt_ttable *table;       /* open table or NULL */
    rt_name_set blocks, keys, tables; /* what is defined, for the duplicate checks */
} parser;

static int add_block(parser *p, const char *name, size_t n, int is_sub, int line)
{
    rt_teim *t = p->t;
    if (grow((void **)&t->blocks, &t->capblocks, t->nblocks + 1, sizeof *t->blocks))
        return rt_err_set(p->e, ROTYRE_E_NOMEM, "%s:%d: out of memory", t->path, line);
    rt_tblock *b = &t->blocks[t->nblocks];
    if (is_sub) {
        b->name = p->block;
        b->sub = dup_upper(name, n);
    } else {
        b->name = dup_upper(name, n);
        b->sub = "";
    }
    if (!b->name || !b->sub) return rt_err_set(p->e, ROTYRE_E_NOMEM, "%s:%d: out of memory", t->path, line);
    b->line = line;
    /* duplicate block: error (second definition would silently shadow) */
    const int dup = rt_name_set_find(&p->blocks, b->name, b->sub, "");
    if (dup >= 0 || rt_name_set_add(&p->blocks, b->name, b->sub, "", t->nblocks)) {
        if (is_sub) free(b->sub);
        else free(b->name);
        if (dup < 0) return rt_err_set(p->e, ROTYRE_E_NOMEM, "%s:%d: out of memory", t->path, line);
        return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: %s%.*s%s: block defined twice (first at line %d)", t->path,
                          line, is_sub ? "(" : "[", (int)n, name, is_sub ? ")" : "]", t->blocks[dup].line);
    }
    t->nblocks++;
    if (is_sub) p->sub = b->sub;
    else {
        p->block = b->name;
        p->sub = "";
    }
    return 0;
}

static int handle_key(parser *p, char *s, int line)
{
    rt_teim *t = p->t;
    char *eq = strchr(s, '=');
    size_t nlen = (size_t)(eq - s);
    while (nlen && isspace((unsigned char)s[nlen - 1])) --nlen;
    if (nlen == 0) return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: '=' without a key name", t->path, line);
    for (size_t i = 0; i < nlen; ++i)
        if (!valid_name_char(s[i]))
            return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: %.*s: invalid character in key name", t->path,
                              line, (int)nlen, s);
    if (!p->block)
        return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: %.*s: key outside any [BLOCK]", t->path, line, (int)nlen, s);
    char *v = eq + 1;
    while (*v && isspace((unsigned char)*v)) ++v;
    rt_tkey k = {0};
    k.line = line;
    k.block = p->block;
    k.sub = p->sub;
    k.name = dup_upper(s, nlen);
    if (!k.name) return rt_err_set(p->e, ROTYRE_E_NOMEM, "%s:%d: out of memory", t->path, line);
    int st = 0;
    if (*v == '\'' || *v == '"') {
        char q = *v;
        char *end = strchr(v + 1, q);
        if (!end) {
            st = rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: %s: unterminated string", t->path, line, k.name);
        } else {
            char *rest = end + 1;
            while (*rest && isspace((unsigned char)*rest)) ++rest;
            if (*rest)
                st = rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: %s: unexpected text '%s' after the value",
                                t->path, line, k.name, rest);
            k.is_string = 1;
            k.str = dup_n(v + 1, (size_t)(end - v - 1));
        }
    } else {
        size_t vn = strlen(v);
        if (vn == 0) {
            st = rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: %s: missing value after '='", t->path, line, k.name);
        } else if (parse_number(v, vn, &k.num)) {
            st = rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: %s: '%s' is not a number (quote text values)",
                            t->path, line, k.name, v);
        }
        k.str = dup_n(v, vn);
    }
    if (!st && !k.str) st = rt_err_set(p->e, ROTYRE_E_NOMEM, "%s:%d: out of memory", t->path, line);
    const int dup = st ? -1 : rt_name_set_find(&p->keys, k.block, k.sub, k.name);
    if (dup >= 0)
        st = rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: %s: key given twice in [%s] (first at line %d)", t->path, line,
                        k.name, k.block, t->keys[dup].line);
    if (!st && (grow((void **)&t->keys, &t->capkeys, t->nkeys + 1, sizeof *t->keys) ||
                rt_name_set_add(&p->keys, k.block, k.sub, k.name, t->nkeys)))
        st = rt_err_set(p->e, ROTYRE_E_NOMEM, "%s:%d: out of memory", t->path, line);
    if (st) {
        free(k.name);
        free(k.str);
        return st;
    }
    t->keys[t->nkeys++] = k;
    if (!strcmp(k.block, "UNITS") && !k.sub[0]) return apply_unit(t, &t->keys[t->nkeys - 1], p->e);
    return 0;
}

static int open_table(parser *p, char *s, int line)
{
    rt_teim *t = p->t;
    char *end = strchr(s, '}');
    if (!end) return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: {table header}: missing '}'", t->path, line);
    if (end[1]) return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: {table header}: text after '}'", t->path, line);
    if (!p->block) return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: {table header}: table outside any [BLOCK]", t->path, line);
    const int dup = rt_name_set_find(&p->tables, p->block, p->sub, "");
    if (dup >= 0)
        return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: {table header}: second table in [%s] (first at line %d)",
                          t->path, line, p->block, t->tables[dup].line);
    if (grow((void **)&t->tables, &t->captables, t->ntables + 1, sizeof *t->tables) ||
        rt_name_set_add(&p->tables, p->block, p->sub, "", t->ntables))
        return rt_err_set(p->e, ROTYRE_E_NOMEM, "%s:%d: out of memory", t->path, line);
    rt_ttable *tb = &t->tables[t->ntables++];
    memset(tb, 0, sizeof *tb);
    tb->block = p->block;
    tb->sub = p->sub;
    tb->line = line;
    tb->cols = calloc(MAX_COLS, sizeof *tb->cols);
    if (!tb->cols) return rt_err_set(p->e, ROTYRE_E_NOMEM, "%s:%d: out of memory", t->path, line);
    char *q = s + 1;
    *end = '\0';
    while (*q) {
        while (*q && isspace((unsigned char)*q)) ++q;
        if (!*q) break;
        char *w = q;
        while (*q && !isspace((unsigned char)*q)) ++q;
        if (tb->ncols == MAX_COLS)
            return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: {table header}: more than %d columns", t->path, line, MAX_COLS);
        tb->cols[tb->ncols] = dup_upper(w, (size_t)(q - w));
        if (!tb->cols[tb->ncols]) return rt_err_set(p->e, ROTYRE_E_NOMEM, "%s:%d: out of memory", t->path, line);
        tb->ncols++;
    }
    if (tb->ncols == 0) return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: {}: table header names no column", t->path, line);
    p->table = tb;
    return 0;
}

static int table_row(parser *p, char *s, int line)
{
    rt_teim *t = p->t;
    rt_ttable *tb = p->table;
    double vals[MAX_COLS];
    int n = 0;
    char *q = s;
    while (*q) {
        while (*q && isspace((unsigned char)*q)) ++q;
        if (!*q) break;
        char *w = q;
        double v;
        if (*q == '\'' || *q == '"') { /* text cell, e.g. {comment_string}: kept as NaN */
            char quote = *q;
            char *end = strchr(q + 1, quote);
            if (!end)
                return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: {%s}: unterminated string (table row %d)", t->path,
                                  line, tb->cols[n < tb->ncols ? n : 0], tb->nrows + 1);
            q = end + 1;
            tb->has_strings = 1;
            if (n < MAX_COLS) vals[n] = NAN;
            ++n;
            continue;
        }
        while (*q && !isspace((unsigned char)*q)) ++q;
        if (parse_number(w, (size_t)(q - w), &v))
            return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: {%s}: '%.*s' is not a number (table row %d)", t->path, line,
                              tb->cols[n < tb->ncols ? n : 0], (int)(q - w), w, tb->nrows + 1);
        if (n < MAX_COLS) vals[n] = v;
        ++n;
    }
    if (n != tb->ncols)
        return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: {%s ...}: row has %d values, the header names %d columns",
                          t->path, line, tb->cols[0], n, tb->ncols);
    double *nv = realloc(tb->v, (size_t)(tb->nrows + 1) * (size_t)tb->ncols * sizeof *nv);
    int *nl = realloc(tb->row_line, (size_t)(tb->nrows + 1) * sizeof *nl);
    if (nv) tb->v = nv;
    if (nl) tb->row_line = nl;
    if (!nv || !nl) return rt_err_set(p->e, ROTYRE_E_NOMEM, "%s:%d: out of memory", t->path, line);
    memcpy(tb->v + (size_t)tb->nrows * (size_t)tb->ncols, vals, (size_t)tb->ncols * sizeof *vals);
    tb->row_line[tb->nrows++] = line;
    return 0;
}

static int parse_line(parser *p, char *s, int line)
{
    rt_teim *t = p->t;
    if (!*s) {           /* blank or comment-only line closes a table */
        p->table = NULL;
        return 0;
    }
    if (*s == '[' || *s == '(') {
        p->table = NULL;
        char close = *s == '[' ? ']' : ')';
        char *end = strchr(s, close);
        if (!end || end[1])
            return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: %s: malformed %s header", t->path, line, s,
                              close == ']' ? "[BLOCK]" : "(SUB_BLOCK)");
        size_t n = (size_t)(end - s - 1);
        if (n == 0) return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: %s: empty block name", t->path, line, s);
        for (size_t i = 0; i < n; ++i)
            if (!valid_name_char(s[1 + i]))
                return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: %s: invalid character in block name", t->path, line, s);
        if (close == ')' && !p->block)
            return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: %s: sub-block outside any [BLOCK]", t->path, line, s);
        return add_block(p, s + 1, n, close == ')', line);
    }
    if (*s == '{') {
        p->table = NULL;
        return open_table(p, s, line);
    }
    if (strchr(s, '=')) {
        p->table = NULL;
        return handle_key(p, s, line);
    }
    if (p->table) return table_row(p, s, line);
    return rt_err_set(p->e, ROTYRE_E_INPUT, "%s:%d: '%s': expected [BLOCK], (SUB_BLOCK), KEY = value or a {table}",
                      t->path, line, s);
}

int rt_teim_parse(const char *text, size_t len, const char *name, rt_teim **out, rt_err *e)
{
    *out = NULL;
    rt_teim *t = calloc(1, sizeof *t);
    if (!t) return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", name);
    t->path = dup_n(name, strlen(name));
    t->f_length = t->f_force = t->f_mass = t->f_time = t->f_angle = t->f_pressure = 1.0;
    if (!t->path) {
        free(t);
        return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", name);
    }
    parser p = {t, e, NULL, NULL, NULL, {0}, {0}, {0}};
    char line[MAX_LINE + 1];
    /* a UTF-8 byte-order mark (some Windows editors write one) is no part of the text */
    size_t pos = len >= 3 && !memcmp(text, "\xEF\xBB\xBF", 3) ? 3 : 0;
    int lineno = 0, st = 0;
    while (pos < len && !st) {
        size_t n = 0;
        ++lineno;
        int too_long = 0;
        while (pos < len && text[pos] != '\n' && text[pos] != '\r') {
            char c = text[pos++];
            if (c == '\0') {
                st = rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: NUL byte in a text file", name, lineno);
                break;
            }
            if (n < MAX_LINE) line[n++] = c;
            else too_long = 1;
        }
        /* LF, CR LF or a lone CR (classic Mac) ends the line */
        if (pos < len && text[pos++] == '\r' && pos < len && text[pos] == '\n') ++pos;
        if (st) break;
        if (too_long) {
            st = rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: line longer than %d characters", name, lineno, MAX_LINE);
            break;
        }
        line[n] = '\0';
        strip_line(line);
        st = parse_line(&p, line, lineno);
    }
    t->nlines = lineno;
    rt_name_set_free(&p.blocks), rt_name_set_free(&p.keys), rt_name_set_free(&p.tables);
    if (st) {
        rt_teim_free(t);
        return st;
    }
    *out = t;
    return ROTYRE_OK;
}

int rt_teim_read(const char *path, rt_teim **out, rt_err *e)
{
    *out = NULL;
    unsigned char *buf = NULL;
    size_t len = 0;
    int st = rt_read_file(path, (size_t)1 << 28, &buf, &len, e);
    if (st) return st;
    st = rt_teim_parse((const char *)buf, len, path, out, e);
    free(buf);
    return st;
}

void rt_teim_free(rt_teim *t)
{
    if (!t) return;
    for (int i = 0; i < t->nkeys; ++i) {
        free(t->keys[i].name);
        free(t->keys[i].str);
    }
    for (int i = 0; i < t->ntables; ++i) {
        rt_ttable *tb = &t->tables[i];
        if (tb->cols)
            for (int c = 0; c < tb->ncols; ++c) free(tb->cols[c]);
        free(tb->cols);
        free(tb->v);
        free(tb->row_line);
    }
    for (int i = 0; i < t->nblocks; ++i) {
        if (t->blocks[i].sub[0]) free(t->blocks[i].sub);
        else free(t->blocks[i].name);
    }
    free(t->keys);
    free(t->tables);
    free(t->blocks);
    free(t->path);
    free(t);
}

double rt_teim_factor(const rt_teim *t, rt_dim d)
{
    if (t->has_pressure_unit && d.L == -2 && d.F == 1 && d.M == 0 && d.T == 0 && d.A == 0) return t->f_pressure;
    return pow(t->f_length, d.L) * pow(t->f_force, d.F) * pow(t->f_mass, d.M) * pow(t->f_time, d.T) *
           pow(t->f_angle, d.A);
}

void rt_dim_si_name(rt_dim d, char *buf, size_t n)
{
    const char *sym[5] = {"m", "N", "kg", "s", "rad"};
    const signed char ex[5] = {d.L, d.F, d.M, d.T, d.A};
    size_t k = 0;
    buf[0] = '\0';
    /* numerator first, then denominator */
    for (int pass = 0; pass < 2; ++pass)
        for (int i = 0; i < 5; ++i) {
            int x = ex[i];
            if ((pass == 0 && x <= 0) || (pass == 1 && x >= 0)) continue;
            int a = x < 0 ? -x : x;
            const char *sep = k == 0 ? (pass ? "1/" : "") : (pass ? "/" : "*");
            if (pass == 1 && k > 0 && strchr(buf, '/')) sep = "/";
            int w = a == 1 ? snprintf(buf + k, n - k, "%s%s", sep, sym[i])
                           : snprintf(buf + k, n - k, "%s%s^%d", sep, sym[i], a);
            if (w < 0 || (size_t)w >= n - k) return;
            k += (size_t)w;
        }
    if (k == 0) snprintf(buf, n, "-");
}


static rt_tkey *find_key(const rt_teim *t, const char *block, const char *sub, const char *key)
{
    for (int i = 0; i < t->nkeys; ++i) {
        rt_tkey *k = &t->keys[i];
        if (!strcasecmp(k->name, key) && !strcasecmp(k->block, block) &&
            (sub ? !strcasecmp(k->sub, sub) : k->sub[0] == '\0'))
            return k;
    }
    return NULL;
}

const rt_tkey *rt_teim_find(rt_teim *t, const char *block, const char *sub, const char *key)
{
    rt_tkey *k = find_key(t, block, sub && sub[0] ? sub : NULL, key);
    if (k) k->used = 1;
    return k;
}

int rt_teim_has_block(const rt_teim *t, const char *block, const char *sub)
{
    for (int i = 0; i < t->nblocks; ++i)
        if (!strcasecmp(t->blocks[i].name, block) &&
            (sub && sub[0] ? !strcasecmp(t->blocks[i].sub, sub) : t->blocks[i].sub[0] == '\0'))
            return 1;
    return 0;
}

int rt_teim_block_line(const rt_teim *t, const char *block, const char *sub)
{
    for (int i = 0; i < t->nblocks; ++i)
        if (!strcasecmp(t->blocks[i].name, block) &&
            (sub && sub[0] ? !strcasecmp(t->blocks[i].sub, sub) : t->blocks[i].sub[0] == '\0'))
            return t->blocks[i].line;
    return t->nlines > 0 ? t->nlines : 1;
}

static void where(const rt_teim *t, const char *block, const char *sub, char *buf, size_t n)
{
    if (sub && sub[0]) snprintf(buf, n, "[%s](%s)", block, sub);
    else snprintf(buf, n, "[%s]", block);
    (void)t;
}

static int missing(const rt_teim *t, const char *block, const char *sub, const char *key, rt_err *e)
{
    char w[160];
    where(t, block, sub, w, sizeof w);
    return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: missing required key in %s%s", t->path,
                      rt_teim_block_line(t, block, sub), key, w,
                      rt_teim_has_block(t, block, sub) ? "" : " (block not found)");
}

int rt_teim_real(rt_teim *t, const char *block, const char *sub, const char *key, rt_dim dim,
                 int required, double def, double lo, double hi, double *out, rt_err *e)
{
    const rt_tkey *k = rt_teim_find(t, block, sub, key);
    if (!k) {
        if (required) return missing(t, block, sub, key, e);
        *out = def;
        return ROTYRE_OK;
    }
    if (k->is_string)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: expected a number, found the string '%s'", t->path,
                          k->line, k->name, k->str);
    double v = k->num * rt_teim_factor(t, dim);
    char unit[64];
    rt_dim_si_name(dim, unit, sizeof unit);
    if (!isfinite(v))
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: value is not finite", t->path, k->line, k->name);
    if (v < lo || v > hi)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: %s (= %g %s) is out of the physical range [%g, %g] %s",
                          t->path, k->line, k->name, k->str, v, unit, lo, hi, unit);
    *out = v;
    return ROTYRE_OK;
}

int rt_teim_int(rt_teim *t, const char *block, const char *sub, const char *key, int required,
                int def, int lo, int hi, int *out, rt_err *e)
{
    const rt_tkey *k = rt_teim_find(t, block, sub, key);
    if (!k) {
        if (required) return missing(t, block, sub, key, e);
        *out = def;
        return ROTYRE_OK;
    }
    if (k->is_string || k->num != floor(k->num) || fabs(k->num) > 2e9)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: '%s' is not a whole number", t->path, k->line,
                          k->name, k->str);
    if (k->num < lo || k->num > hi)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: %s is out of range [%d, %d]", t->path, k->line,
                          k->name, k->str, lo, hi);
    *out = (int)k->num;
    return ROTYRE_OK;
}

int rt_teim_string(rt_teim *t, const char *block, const char *sub, const char *key, int required,
                   const char *def, char *out, size_t n, rt_err *e)
{
    const rt_tkey *k = rt_teim_find(t, block, sub, key);
    if (!k) {
        if (required) return missing(t, block, sub, key, e);
        snprintf(out, n, "%s", def ? def : "");
        return ROTYRE_OK;
    }
    if (!k->is_string)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: expected a quoted string, found %s", t->path, k->line,
                          k->name, k->str);
    if (strlen(k->str) >= n)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: %s: string longer than %zu characters", t->path, k->line,
                          k->name, n - 1);
    snprintf(out, n, "%s", k->str);
    return ROTYRE_OK;
}

const rt_ttable *rt_teim_table(rt_teim *t, const char *block, const char *sub)
{
    for (int i = 0; i < t->ntables; ++i) {
        rt_ttable *tb = &t->tables[i];
        if (!strcasecmp(tb->block, block) && (sub && sub[0] ? !strcasecmp(tb->sub, sub) : tb->sub[0] == '\0')) {
            tb->used = 1;
            return tb;
        }
    }
    return NULL;
}

int rt_ttable_col(const rt_ttable *tb, const char *name)
{
    for (int c = 0; c < tb->ncols; ++c)
        if (!strcasecmp(tb->cols[c], name)) return c;
    return -1;
}

int rt_teim_subblocks(const rt_teim *t, const char *block, const char **names, int max)
{
    int n = 0;
    for (int i = 0; i < t->nblocks && n < max; ++i)
        if (!strcasecmp(t->blocks[i].name, block) && t->blocks[i].sub[0]) names[n++] = t->blocks[i].sub;
    return n;
}

int rt_teim_check_blocks(const rt_teim *t, const char *const *allowed, rt_err *e)
{
    for (int i = 0; i < t->nblocks; ++i) {
        const rt_tblock *b = &t->blocks[i];
        if (b->sub[0]) continue;
        if (!strcmp(b->name, "MDI_HEADER") || !strcmp(b->name, "UNITS")) continue;
        int ok = 0;
        for (const char *const *a = allowed; *a; ++a)
            if (!strcasecmp(*a, b->name)) ok = 1;
        if (!ok) return rt_err_set(e, ROTYRE_E_INPUT, "%s:%d: [%s]: unknown block", t->path, b->line, b->name);
    }
    return ROTYRE_OK;
}

/* one warning line, file content escaped; only the first MAX_UNUSED_WARNINGS are listed */
static void unused_warning(rt_buf *w, int n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void unused_warning(rt_buf *w, int n, const char *fmt, ...)
{
    if (n >= MAX_UNUSED_WARNINGS) return;
    char line[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    rt_buf_escaped(w, line);
    rt_buf_printf(w, "\n");
}

int rt_teim_unused_warnings(const rt_teim *t, rt_buf *w)
{
    int n = 0;
    for (int i = 0; i < t->nkeys; ++i) {
        const rt_tkey *k = &t->keys[i];
        if (k->used || !strcmp(k->block, "MDI_HEADER")) continue;
        char wh[160];
        where(t, k->block, k->sub, wh, sizeof wh);
        unused_warning(w, n++, "%s:%d: %s: unknown key in %s (ignored)", t->path, k->line, k->name, wh);
    }
    for (int i = 0; i < t->ntables; ++i) {
        const rt_ttable *tb = &t->tables[i];
        if (tb->used || !strcmp(tb->block, "MDI_HEADER")) continue;
        char wh[160];
        where(t, tb->block, tb->sub, wh, sizeof wh);
        unused_warning(w, n++, "%s:%d: {%s ...}: table not used in %s (ignored)", t->path, tb->line, tb->cols[0], wh);
    }
    if (n > MAX_UNUSED_WARNINGS) {
        rt_buf_escaped(w, t->path);
        rt_buf_printf(w, ": %d more unknown keys or unused tables (ignored, not listed)\n", n - MAX_UNUSED_WARNINGS);
    }
    return n;
}
