/*
 * OpenCRG (.crg) loader: header sections, $ROAD_CRG_FILE references, text (LRFI, LDFI) and
 * binary (KRBI, KDBI) data, NaN handling, modifiers and the reference line. Written from the
 * format description (docs/crg.md); no code from the OpenCRG library.
 *
 * Every error names the file and the line of the header record ("file:line: KEY: what"), the
 * data record for text data, or the byte offset and 80-byte record for binary data.
 */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "crg_internal.h"
#include "rt_file.h"
#include "rotyre/rotyre.h"

#define CRG_MAX_DEPTH 8     /* $ROAD_CRG_FILE nesting; deeper means a reference cycle */
#define CRG_LINE_MAX 1024   /* header records are at most 72 characters by the spec */

/* ------------------------------------------------------------------ key tables */

enum {
    R_START_U, R_END_U, R_INC, R_START_X, R_START_Y, R_END_X, R_END_Y, R_START_PHI, R_END_PHI,
    R_START_Z, R_END_Z, R_START_S, R_END_S, R_START_B, R_END_B, R_OFF_X, R_OFF_Y, R_OFF_Z,
    R_OFF_PHI, R_VR, R_VL, R_VI, R_START_LON, R_START_LAT, R_END_LON, R_END_LAT, R_START_ALT,
    R_END_ALT, R_N
};
static const char *const road_keys[R_N] = {
    "REFERENCE_LINE_START_U", "REFERENCE_LINE_END_U", "REFERENCE_LINE_INCREMENT",
    "REFERENCE_LINE_START_X", "REFERENCE_LINE_START_Y", "REFERENCE_LINE_END_X",
    "REFERENCE_LINE_END_Y", "REFERENCE_LINE_START_PHI", "REFERENCE_LINE_END_PHI",
    "REFERENCE_LINE_START_Z", "REFERENCE_LINE_END_Z", "REFERENCE_LINE_START_S",
    "REFERENCE_LINE_END_S", "REFERENCE_LINE_START_B", "REFERENCE_LINE_END_B",
    "REFERENCE_LINE_OFFSET_X", "REFERENCE_LINE_OFFSET_Y", "REFERENCE_LINE_OFFSET_Z",
    "REFERENCE_LINE_OFFSET_PHI", "LONG_SECTION_V_RIGHT", "LONG_SECTION_V_LEFT",
    "LONG_SECTION_V_INCREMENT", "REFERENCE_LINE_START_LON", "REFERENCE_LINE_START_LAT",
    "REFERENCE_LINE_END_LON", "REFERENCE_LINE_END_LAT", "REFERENCE_LINE_START_ALT",
    "REFERENCE_LINE_END_ALT"};

enum { O_BMU, O_BMV, O_BOU, O_BOV, O_SUB, O_SUE, O_CONT, O_SFAR, O_SCLOSE, O_USED, O_N = O_USED + 17 };
/* the keys after O_USED are known and accepted but have no effect here (logging, checks) */
static const char *const opts_keys[O_N] = {
    "BORDER_MODE_U", "BORDER_MODE_V", "BORDER_OFFSET_U", "BORDER_OFFSET_V", "BORDER_SMOOTH_UBEG",
    "BORDER_SMOOTH_UEND", "REFLINE_CONTINUATION", "REFLINE_SEARCH_FAR", "REFLINE_SEARCH_CLOSE",
    "REFLINE_SEARCH_INIT_U", "REFLINE_SEARCH_INIT_U_FRACTION", "WARN_MSGS", "WARN_CURV_LOCAL",
    "WARN_CURV_GLOBAL", "LOG_MSGS", "LOG_EVAL", "LOG_EVAL_FREQ", "LOG_HIST", "LOG_HIST_FREQ",
    "LOG_STAT", "LOG_STAT_FREQ", "CHECK_EPS", "CHECK_INC", "CHECK_TOL", "CHECK_PRO", "CHECK_WGS"};

enum {
    M_SZ, M_SS, M_SB, M_SL, M_SW, M_SC, M_NANM, M_NANO, M_RU, M_RUF, M_RUO, M_RV, M_RVF, M_RVO,
    M_RX, M_RY, M_RZ, M_RPHI, M_RCX, M_RCY, M_OPHI, M_OX, M_OY, M_OZ, M_N
};
static const char *const mods_keys[M_N] = {
    "SCALE_Z_GRID", "SCALE_SLOPE", "SCALE_BANKING", "SCALE_LENGTH", "SCALE_WIDTH",
    "SCALE_CURVATURE", "GRID_NAN_MODE", "GRID_NAN_OFFSET", "REFPOINT_U", "REFPOINT_U_FRACTION",
    "REFPOINT_U_OFFSET", "REFPOINT_V", "REFPOINT_V_FRACTION", "REFPOINT_V_OFFSET", "REFPOINT_X",
    "REFPOINT_Y", "REFPOINT_Z", "REFPOINT_PHI", "REFLINE_ROTCENTER_X", "REFLINE_ROTCENTER_Y",
    "REFLINE_OFFSET_PHI", "REFLINE_OFFSET_X", "REFLINE_OFFSET_Y", "REFLINE_OFFSET_Z"};

#define KV_MAX 32
typedef struct kvsec {
    int present;
    long line;          /* line of the $SECTION record */
    double val[KV_MAX];
    long kl[KV_MAX];    /* line of each key, 0 = not given */
} kvsec;

/* ------------------------------------------------------------------ one parsed file */

enum { K_Z, K_PHI, K_SLOPE, K_BANK, K_IGNORE };

typedef struct chan {
    int kind;
    double vpos; /* K_Z, explicit style */
    long line;
} chan;

typedef struct src {
    char *path;
    int depth;
    unsigned char *buf;
    size_t len;
    kvsec road, opts, mods;
    int has_kd;
    long kd_line;
    char enc[5];
    long enc_line;
    chan *ch;
    int n_ch, cap_ch;
    int style;          /* 0 none yet, 1 "long section N", 2 "long section at v = X" */
    int n_z;
    int has_data;
    long sep_line;      /* line of the $$$$ record */
    size_t data_off;    /* first payload byte */
    char **ref;
    long *ref_line;
    int n_ref;
} src;

typedef struct srclist {
    src **s;
    int n, cap;
} srclist;

static void src_free(src *s)
{
    if (!s) return;
    free(s->path);
    free(s->buf);
    free(s->ch);
    for (int i = 0; i < s->n_ref; ++i) free(s->ref[i]);
    free(s->ref);
    free(s->ref_line);
    free(s);
}

static char *xstrdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

/* whole file; regular files only (base/rt_file.c), 1 GiB at most */
static int read_whole(const char *path, unsigned char **out, size_t *len, rt_err *e)
{
    return rt_read_file(path, (size_t)1 << 30, out, len, e);
}

/* ------------------------------------------------------------------ small text helpers */

/* strip an inline '!' comment and surrounding blanks, in place */
static char *strip_line(char *s)
{
    char *bang = strchr(s, '!');
    if (bang) *bang = '\0';
    while (isspace((unsigned char)*s)) ++s;
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
    return s;
}

static int lookup(const char *const *tab, int n, const char *key)
{
    for (int i = 0; i < n; ++i)
        if (!strcasecmp(tab[i], key)) return i;
    return -1;
}

/* "KEY = value": returns 0 ok, -1 syntax error (msg in *why); *trail set on trailing text */
static int parse_kv(char *s, char **key, double *val, int *trail, const char **why)
{
    char *p = s;
    *trail = 0;
    if (!isalpha((unsigned char)*p)) return *why = "expected KEY = value", -1;
    while (isalnum((unsigned char)*p) || *p == '_') ++p;
    char *kend = p;
    while (isspace((unsigned char)*p)) ++p;
    if (*p != '=') return *why = "expected '=' after the key", -1;
    *kend = '\0';
    *key = s;
    ++p;
    while (isspace((unsigned char)*p)) ++p;
    if (!*p) return *why = "no value after '='", -1;
    char *end;
    errno = 0;
    double v = strtod(p, &end);
    if (end == p) return *why = "value is not a number", -1;
    if (!isfinite(v)) return *why = "value is not a finite number", -1;
    while (isspace((unsigned char)*end)) ++end;
    if (*end) *trail = 1;
    *val = v;
    return 0;
}

/* lower-case, single blanks, truncated to cap - 1 characters */
static void normalise(const char *in, char *out, size_t cap)
{
    size_t k = 0;
    int sp = 0;
    for (; *in; ++in) {
        unsigned char ch = (unsigned char)*in;
        if (isspace(ch)) {
            sp = k > 0;
            continue;
        }
        if (k + 1 + (size_t)sp >= cap) break;
        if (sp) out[k++] = ' ';
        sp = 0;
        out[k++] = (char)tolower(ch);
    }
    out[k] = '\0';
}

/* ------------------------------------------------------------------ header parser */

enum { S_PRE, S_NONE, S_CT, S_ROAD, S_KD, S_OPTS, S_MODS, S_FILE, S_MPRO, S_SKIP };

static int add_kv(src *s, kvsec *sec, const char *const *tab, int ntab, int nused, const char *secname,
                  char *text, long ln, rt_buf *w, rt_err *e)
{
    char *key = NULL;
    double val = 0;
    int trail = 0;
    const char *why = NULL;
    if (parse_kv(text, &key, &val, &trail, &why))
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: %s: %s: '%s'", s->path, ln, secname, why, text);
    int k = lookup(tab, ntab, key);
    if (k < 0) {
        rt_buf_printf(w, "%s:%ld: %s: unknown key %s ignored\n", s->path, ln, secname, key);
        return ROTYRE_OK;
    }
    if (trail)
        rt_buf_printf(w, "%s:%ld: %s: text after the number ignored\n", s->path, ln, tab[k]);
    if (k >= nused) return ROTYRE_OK; /* known, without effect here */
    if (sec->kl[k]) rt_buf_printf(w, "%s:%ld: %s: given twice (also line %ld); the last one is used\n", s->path, ln, tab[k], sec->kl[k]);
    sec->val[k] = val;
    sec->kl[k] = ln;
    return ROTYRE_OK;
}

static int add_channel(src *s, char *text, long ln, rt_buf *w, rt_err *e)
{
    /* text after "D:": "name,unit[,...]" */
    char *comma = strchr(text, ',');
    if (!comma) return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: D: expected 'name,unit': '%s'", s->path, ln, text);
    *comma = '\0';
    char *unit = comma + 1, *c2 = strchr(unit, ',');
    if (c2) *c2 = '\0';
    char name[256], un[64];
    normalise(text, name, sizeof name);
    normalise(unit, un, sizeof un);
    chan c = {K_IGNORE, 0, ln};
    const char *want = "m";
    if (!strcmp(name, "reference line phi")) c.kind = K_PHI, want = "rad";
    else if (!strcmp(name, "reference line slope")) c.kind = K_SLOPE, want = "m/m";
    else if (!strcmp(name, "reference line banking")) c.kind = K_BANK, want = "m/m";
    else if (!strcmp(name, "reference line x") || !strcmp(name, "reference line y") ||
             !strcmp(name, "reference line u"))
        c.kind = K_IGNORE;
    else if (!strncmp(name, "long section", 12)) {
        const char *p = name + 12;
        int style;
        if (!strncmp(p, " at v", 5)) {
            p += 5;
            while (*p == ' ') ++p;
            if (*p != '=')
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: D:long section at v: expected '= position'", s->path, ln);
            ++p;
            char *end;
            double vp = strtod(p, &end);
            while (*end == ' ') ++end;
            if (end == p || *end || !isfinite(vp))
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: D:long section at v: position is not a number: '%s'",
                                  s->path, ln, p);
            c.vpos = vp;
            style = 2;
        } else {
            while (*p == ' ') ++p;
            char *end;
            long idx = strtol(p, &end, 10);
            if (end == p || *end || idx < 1)
                return rt_err_set(e, ROTYRE_E_INPUT,
                                  "%s:%ld: D:long section: expected 'long section N' or 'long section at v = X': '%s'",
                                  s->path, ln, name);
            if (idx != s->n_z + 1)
                return rt_err_set(e, ROTYRE_E_INPUT,
                                  "%s:%ld: D:long section %ld: long sections must be numbered 1, 2, ... in order "
                                  "(expected %d)",
                                  s->path, ln, idx, s->n_z + 1);
            style = 1;
        }
        if (s->style && s->style != style)
            return rt_err_set(e, ROTYRE_E_INPUT,
                              "%s:%ld: D:long section: mixed definitions: 'long section N' and 'long section at v = X' "
                              "cannot be combined",
                              s->path, ln);
        s->style = style;
        c.kind = K_Z;
        s->n_z++;
    } else
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: D:%s: unknown channel", s->path, ln, name);
    if (strcmp(un, want))
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: D:%s: unit '%s' where '%s' is required", s->path, ln, name,
                          un, want);
    if (c.kind == K_PHI || c.kind == K_SLOPE || c.kind == K_BANK)
        for (int i = 0; i < s->n_ch; ++i)
            if (s->ch[i].kind == c.kind)
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: D:%s: defined twice (also line %ld)", s->path, ln,
                                  name, s->ch[i].line);
    if (c.kind == K_IGNORE)
        rt_buf_printf(w, "%s:%ld: D:%s: channel read but not used\n", s->path, ln, name);
    if (s->n_ch == s->cap_ch) {
        int nc = s->cap_ch ? 2 * s->cap_ch : 16;
        chan *n2 = realloc(s->ch, (size_t)nc * sizeof *n2);
        if (!n2) return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", s->path);
        s->ch = n2;
        s->cap_ch = nc;
    }
    s->ch[s->n_ch++] = c;
    return ROTYRE_OK;
}

static int add_ref(src *s, const char *text, long ln, rt_err *e)
{
    char **r = realloc(s->ref, (size_t)(s->n_ref + 1) * sizeof *r);
    if (!r) return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", s->path);
    s->ref = r;
    long *l = realloc(s->ref_line, (size_t)(s->n_ref + 1) * sizeof *l);
    if (!l) return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", s->path);
    s->ref_line = l;
    s->ref[s->n_ref] = xstrdup(text);
    if (!s->ref[s->n_ref]) return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", s->path);
    s->ref_line[s->n_ref++] = ln;
    return ROTYRE_OK;
}

static int parse_header(src *s, rt_buf *w, rt_err *e)
{
    const unsigned char *b = s->buf;
    size_t len = s->len, pos = 0;
    long ln = 0;
    int state = S_PRE, outside_warned = 0;
    int seen[S_SKIP + 1] = {0};
    char line[CRG_LINE_MAX];
    while (pos < len) {
        size_t end = pos;
        while (end < len && b[end] != '\n') ++end;
        size_t next = end < len ? end + 1 : len;
        size_t le = end;
        if (le > pos && b[le - 1] == '\r') --le;
        ++ln;
        size_t n = le - pos;
        const unsigned char *p = b + pos;
        if (n > 0 && p[0] == '$') {
            if (n > 1 && p[1] == '$') {
                if (state == S_PRE)
                    return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: $CT: not an OpenCRG file (no $CT section first)",
                                      s->path, ln);
                s->has_data = 1;
                s->sep_line = ln;
                s->data_off = next; /* exactly one LF or CRLF ends the separator */
                return ROTYRE_OK;
            }
            char kw[40];
            size_t k = 0;
            for (size_t i = 1; i < n && k + 1 < sizeof kw && (isalnum(p[i]) || p[i] == '_'); ++i)
                kw[k++] = (char)toupper(p[i]);
            kw[k] = '\0';
            if (!k) {
                if (state != S_PRE) state = S_NONE; /* "$" ends a section */
                pos = next;
                continue;
            }
            int ns;
            if (!strcmp(kw, "CT")) ns = S_CT;
            else if (!strcmp(kw, "ROAD_CRG")) ns = S_ROAD;
            else if (!strcmp(kw, "KD_DEFINITION")) ns = S_KD;
            else if (!strcmp(kw, "ROAD_CRG_OPTS")) ns = S_OPTS;
            else if (!strcmp(kw, "ROAD_CRG_MODS")) ns = S_MODS;
            else if (!strcmp(kw, "ROAD_CRG_FILE")) ns = S_FILE;
            else if (!strcmp(kw, "ROAD_CRG_MPRO")) ns = S_MPRO;
            else ns = S_SKIP;
            if (state == S_PRE && ns != S_CT)
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: $CT: not an OpenCRG file (first section is $%s)",
                                  s->path, ln, kw);
            if (ns == S_SKIP) {
                rt_buf_printf(w, "%s:%ld: $%s: unknown section skipped\n", s->path, ln, kw);
            } else if (seen[ns]) {
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: $%s: section appears twice (first at line %d)", s->path,
                                  ln, kw, seen[ns]);
            } else {
                seen[ns] = ln > INT_MAX ? INT_MAX : (int)ln;
            }
            if (ns == S_ROAD) s->road.present = 1, s->road.line = ln;
            if (ns == S_OPTS) s->opts.present = 1, s->opts.line = ln;
            if (ns == S_MODS) s->mods.present = 1, s->mods.line = ln;
            if (ns == S_KD) s->has_kd = 1, s->kd_line = ln;
            if (ns == S_MPRO)
                rt_buf_printf(w, "%s:%ld: $ROAD_CRG_MPRO: map projection is informative only and ignored\n", s->path,
                              ln);
            state = ns;
            pos = next;
            continue;
        }
        if (state == S_CT || state == S_SKIP || state == S_MPRO) {
            pos = next;
            continue;
        }
        if (n >= sizeof line)
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: header record longer than %d characters (no $$$$ line?)",
                              s->path, ln, CRG_LINE_MAX - 1);
        if (memchr(p, '\0', n))
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: NUL byte in the header (binary data without a $$$$ line?)",
                              s->path, ln);
        memcpy(line, p, n);
        line[n] = '\0';
        pos = next;
        const char *q = line;
        while (isspace((unsigned char)*q)) ++q;
        if (*q == '*' || !*q) continue; /* comment or blank record */
        if (state == S_PRE)
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: $CT: not an OpenCRG file (text before the $CT section)",
                              s->path, ln);
        if (state == S_KD) {
            /* "#:" encoding, "U:" virtual channel (no data column), "D:" data column */
            char *t = strip_line(line);
            if (!*t) continue;
            if (t[0] == '#' && t[1] == ':') {
                char *enc = t + 2;
                while (isspace((unsigned char)*enc)) ++enc;
                if (s->enc_line)
                    return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: #: encoding given twice (also line %ld)", s->path,
                                      ln, s->enc_line);
                char up[8] = {0};
                size_t m = strlen(enc);
                for (size_t i = 0; i < m && i < 7; ++i) up[i] = (char)toupper((unsigned char)enc[i]);
                if (m != 4 || (strcmp(up, "LRFI") && strcmp(up, "LDFI") && strcmp(up, "KRBI") && strcmp(up, "KDBI")))
                    return rt_err_set(e, ROTYRE_E_INPUT,
                                      "%s:%ld: #: unknown encoding '%s' (LRFI, LDFI, KRBI or KDBI)", s->path, ln, enc);
                memcpy(s->enc, up, 5);
                s->enc_line = ln;
            } else if ((t[0] == 'U' || t[0] == 'u') && t[1] == ':') {
                /* virtual channel for viewers: no data column */
            } else if ((t[0] == 'D' || t[0] == 'd') && t[1] == ':') {
                int st = add_channel(s, t + 2, ln, w, e);
                if (st) return st;
            } else {
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: $KD_DEFINITION: expected #:, U: or D: record: '%s'",
                                  s->path, ln, t);
            }
            continue;
        }
        char *t = strip_line(line);
        if (!*t) continue;
        int st = ROTYRE_OK;
        switch (state) {
        case S_ROAD: st = add_kv(s, &s->road, road_keys, R_N, R_N, "$ROAD_CRG", t, ln, w, e); break;
        case S_OPTS: st = add_kv(s, &s->opts, opts_keys, O_N, O_USED, "$ROAD_CRG_OPTS", t, ln, w, e); break;
        case S_MODS: st = add_kv(s, &s->mods, mods_keys, M_N, M_N, "$ROAD_CRG_MODS", t, ln, w, e); break;
        case S_FILE: st = add_ref(s, t, ln, e); break;
        default:
            if (!outside_warned)
                rt_buf_printf(w, "%s:%ld: text outside any section ignored\n", s->path, ln);
            outside_warned = 1;
            break;
        }
        if (st) return st;
    }
    if (state == S_PRE) return rt_err_set(e, ROTYRE_E_INPUT, "%s:1: $CT: not an OpenCRG file (no $CT section)", s->path);
    return ROTYRE_OK;
}

/* ------------------------------------------------------------------ file references */

/* expand $NAME and ${NAME} from the environment */
static int expand_env(const char *in, char *out, size_t cap, const char **bad)
{
    size_t k = 0;
    for (const char *p = in; *p;) {
        if (*p == '$') {
            const char *q = p + 1;
            int brace = *q == '{';
            if (brace) ++q;
            char name[128];
            size_t m = 0;
            while ((isalnum((unsigned char)*q) || *q == '_') && m + 1 < sizeof name) name[m++] = *q++;
            name[m] = '\0';
            if (brace) {
                if (*q != '}') return *bad = "unterminated ${", -1;
                ++q;
            }
            if (!m) return *bad = "'$' without a variable name", -1;
            const char *val = getenv(name);
            if (!val) return *bad = "undefined environment variable", -1;
            size_t vl = strlen(val);
            if (k + vl >= cap) return *bad = "path too long", -1;
            memcpy(out + k, val, vl);
            k += vl;
            p = q;
            continue;
        }
        if (k + 1 >= cap) return *bad = "path too long", -1;
        out[k++] = *p++;
    }
    out[k] = '\0';
    return 0;
}

static int readable(const char *p)
{
    struct stat sb;
    return stat(p, &sb) == 0 && S_ISREG(sb.st_mode);
}

/* relative references: first against the referencing file's directory, then the working
 * directory (the OpenCRG C library uses only the latter) */
static int resolve_ref(const src *s, int r, char **out, rt_err *e)
{
    char ex[4096];
    const char *bad = NULL;
    if (expand_env(s->ref[r], ex, sizeof ex, &bad))
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: $ROAD_CRG_FILE: %s in '%s'", s->path, s->ref_line[r], bad,
                          s->ref[r]);
    if (ex[0] == '/') {
        if (!readable(ex))
            return rt_err_set(e, ROTYRE_E_IO, "%s:%ld: $ROAD_CRG_FILE: cannot open '%s': %s", s->path,
                              s->ref_line[r], ex, strerror(errno));
        *out = xstrdup(ex);
        return *out ? ROTYRE_OK : rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    }
    const char *slash = strrchr(s->path, '/');
    size_t dl = slash ? (size_t)(slash - s->path) + 1 : 0;
    size_t need = dl + strlen(ex) + 1;
    char *cand = malloc(need);
    if (!cand) return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    memcpy(cand, s->path, dl);
    strcpy(cand + dl, ex);
    if (readable(cand)) {
        *out = cand;
        return ROTYRE_OK;
    }
    if (readable(ex)) {
        free(cand);
        *out = xstrdup(ex);
        return *out ? ROTYRE_OK : rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    }
    rt_err_set(e, ROTYRE_E_IO,
               "%s:%ld: $ROAD_CRG_FILE: cannot open '%s' (tried '%s' next to the referencing file and '%s' in the "
               "working directory)",
               s->path, s->ref_line[r], s->ref[r], cand, ex);
    free(cand);
    return ROTYRE_E_IO;
}

static int load_tree(const char *path, const void *mem, size_t memlen, int depth, srclist *L, rt_buf *w,
                     rt_err *e)
{
    src *s = calloc(1, sizeof *s);
    if (!s) return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    s->path = xstrdup(path);
    s->depth = depth;
    if (!s->path) {
        src_free(s);
        return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    }
    int st;
    if (mem) {
        s->buf = malloc(memlen ? memlen : 1);
        if (!s->buf) {
            src_free(s);
            return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
        }
        if (memlen) memcpy(s->buf, mem, memlen);
        s->len = memlen;
    } else if ((st = read_whole(path, &s->buf, &s->len, e)) != ROTYRE_OK) {
        src_free(s);
        return st;
    }
    if (L->n == L->cap) {
        int nc = L->cap ? 2 * L->cap : 4;
        src **ns = realloc(L->s, (size_t)nc * sizeof *ns);
        if (!ns) {
            src_free(s);
            return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
        }
        L->s = ns;
        L->cap = nc;
    }
    L->s[L->n++] = s; /* owned by the list from here */
    if ((st = parse_header(s, w, e)) != ROTYRE_OK) return st;
    for (int r = 0; r < s->n_ref; ++r) {
        if (depth + 1 >= CRG_MAX_DEPTH)
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: $ROAD_CRG_FILE: references nested deeper than %d (a cycle?)",
                              s->path, s->ref_line[r], CRG_MAX_DEPTH);
        char *rp = NULL;
        if ((st = resolve_ref(s, r, &rp, e)) != ROTYRE_OK) return st;
        st = load_tree(rp, NULL, 0, depth + 1, L, w, e);
        free(rp);
        if (st != ROTYRE_OK) return st;
    }
    return ROTYRE_OK;
}

/* ------------------------------------------------------------------ data decoding */

/* one fixed-width text field: 0 value, 1 NaN, -1 not a number, -2 empty */
static int text_field(const char *f, int w, double *out)
{
    char t[32];
    int a = 0, b = w;
    while (a < b && f[a] == ' ') ++a;
    while (b > a && f[b - 1] == ' ') --b;
    if (a == b) return -2;
    int n = b - a;
    memcpy(t, f + a, (size_t)n);
    t[n] = '\0';
    if (!strcmp(t, "**unused**")) {
        *out = 0;
        return 0;
    }
    for (int i = 0; i < n; ++i) {
        char ch = t[i];
        if (!(isdigit((unsigned char)ch) || ch == '+' || ch == '-' || ch == '.' || ch == 'e' || ch == 'E' ||
              ch == 'd' || ch == 'D' || ch == ' ')) {
            *out = NAN; /* a non-numeric field such as *missing* */
            return 1;
        }
        if (ch == 'd' || ch == 'D') t[i] = 'e'; /* Fortran exponent */
    }
    char *end;
    double v = strtod(t, &end);
    if (end == t || *end || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

typedef struct dataset {
    long rows;
    double *val; /* rows * n_ch */
} dataset;

static int decode_text(const src *s, int dbl, long want, dataset *d, rt_buf *w, rt_err *e)
{
    const int width = dbl ? 20 : 10, per = dbl ? 4 : 8;
    const long nch = s->n_ch, rec_per_row = (nch + per - 1) / per;
    const unsigned char *b = s->buf;
    size_t len = s->len;
    /* pass 1: records up to the last non-blank one */
    long nrec = 0, last_nb = 0;
    for (size_t pos = s->data_off; pos < len;) {
        size_t end = pos;
        while (end < len && b[end] != '\n') ++end;
        ++nrec;
        for (size_t i = pos; i < end; ++i)
            if (!isspace(b[i])) {
                last_nb = nrec;
                break;
            }
        pos = end < len ? end + 1 : len;
    }
    long have_rows = last_nb / rec_per_row;
    long rows = want >= 0 ? want : have_rows;
    if (want >= 0 && have_rows < want) {
        return rt_err_set(e, ROTYRE_E_INPUT,
                          "%s:%ld: data: truncated %s data: REFERENCE_LINE_END_U needs %ld rows (%ld records of %d "
                          "channels), the file has %ld complete rows",
                          s->path, s->sep_line + last_nb, s->enc, want, want * rec_per_row, (int)nch, have_rows);
    }
    if (want < 0 && last_nb % rec_per_row)
        return rt_err_set(e, ROTYRE_E_INPUT,
                          "%s:%ld: data: truncated %s data: data record %ld ends inside row %ld (%ld records per row)",
                          s->path, s->sep_line + last_nb, s->enc, last_nb, have_rows + 1, rec_per_row);
    if (want >= 0 && last_nb > want * rec_per_row)
        rt_buf_printf(w, "%s:%ld: data: %ld records after the last row (REFERENCE_LINE_END_U) ignored\n", s->path,
                      s->sep_line + want * rec_per_row + 1, last_nb - want * rec_per_row);
    if (rows < 2)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: data: %ld rows; at least 2 cross sections are needed", s->path,
                          s->sep_line, rows);
    if ((size_t)rows > SIZE_MAX / sizeof(double) / (size_t)nch)
        return rt_err_set(e, ROTYRE_E_NOMEM, "%s: data too large", s->path);
    d->val = malloc((size_t)rows * (size_t)nch * sizeof(double));
    if (!d->val) return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", s->path);
    d->rows = rows;
    long rec = 0;
    int wide_warned = 0;
    size_t pos = s->data_off;
    for (long r = 0; r < rows; ++r) {
        for (long k = 0; k < rec_per_row; ++k) {
            size_t end = pos;
            while (end < len && b[end] != '\n') ++end;
            size_t le = end;
            if (le > pos && b[le - 1] == '\r') --le;
            ++rec;
            long ln = s->sep_line + rec;
            long nf = nch - k * per < per ? nch - k * per : per;
            size_t n = le - pos;
            /* an unterminated last line that stops inside a right-aligned field (it begins with
               a blank), on a digit: the file was cut in a number (0.9999999 would read as 0.9).
               A left-aligned last field whose trailing blanks were trimmed is whole. */
            const size_t f0 = n > 0 ? (n - 1) / (size_t)width * (size_t)width : 0;
            if (end == len && le == end && n > 0 && n < (size_t)(nf * width) && !isspace(b[pos + n - 1]) &&
                isspace(b[pos + f0])) {
                return rt_err_set(e, ROTYRE_E_INPUT,
                                  "%s:%ld: data: the file ends inside record %ld, field %zu ('%.*s'): cut short?",
                                  s->path, ln, rec, f0 / (size_t)width + 1, (int)(n - f0), (const char *)b + pos + f0);
            }
            char field[32];
            for (long f = 0; f < nf; ++f) {
                for (int i = 0; i < width; ++i) {
                    size_t at = (size_t)(f * width + i);
                    unsigned char ch = at < n ? b[pos + at] : ' ';
                    field[i] = (ch == '\t' || ch == '\0') ? ' ' : (char)ch;
                }
                double v = 0;
                int st = text_field(field, width, &v);
                if (st == -2)
                    return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: data: record %ld, field %ld: missing value", s->path,
                                      ln, rec, f + 1);
                if (st == -1)
                    return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: data: record %ld, field %ld: not a number: '%.*s'",
                                      s->path, ln, rec, f + 1, width, field);
                d->val[r * nch + k * per + f] = v;
            }
            if (!wide_warned)
                for (size_t i = (size_t)(nf * width); i < n; ++i)
                    if (!isspace(b[pos + i])) {
                        rt_buf_printf(w, "%s:%ld: data: record %ld has text beyond its %ld fields (ignored)\n",
                                      s->path, ln, rec, nf);
                        wide_warned = 1;
                        break;
                    }
            pos = end < len ? end + 1 : len;
        }
    }
    return ROTYRE_OK;
}

static double be_value(const unsigned char *p, int dbl)
{
    if (dbl) {
        uint64_t u = 0;
        for (int i = 0; i < 8; ++i) u = (u << 8) | p[i];
        if (((u >> 52) & 0x7ff) == 0x7ff) return NAN; /* any all-ones exponent: NaN (or inf) */
        double d;
        memcpy(&d, &u, sizeof d);
        return d;
    }
    uint32_t u = 0;
    for (int i = 0; i < 4; ++i) u = (u << 8) | p[i];
    if (((u >> 23) & 0xff) == 0xff) return NAN;
    float f;
    memcpy(&f, &u, sizeof f);
    return (double)f;
}

static int decode_bin(const src *s, int dbl, long want, dataset *d, rt_buf *w, rt_err *e)
{
    const size_t sz = dbl ? 8 : 4, nch = (size_t)s->n_ch, rowb = nch * sz;
    const unsigned char *p = s->buf + s->data_off;
    size_t plen = s->len - s->data_off;
    long rows;
    if (want >= 0) {
        if ((size_t)want > SIZE_MAX / rowb || (size_t)want * rowb > plen) {
            size_t needb = (size_t)want > SIZE_MAX / rowb ? SIZE_MAX : (size_t)want * rowb;
            return rt_err_set(e, ROTYRE_E_INPUT,
                              "%s: byte %zu (data record %zu): truncated %s data: REFERENCE_LINE_END_U needs %ld rows x "
                              "%zu channels x %zu B = %zu B after the $$$$ line (line %ld), the file has %zu B",
                              s->path, s->len, plen / 80 + 1, s->enc, want, nch, sz, needb, s->sep_line, plen);
        }
        rows = want;
        if (plen - (size_t)want * rowb >= 80)
            rt_buf_printf(w, "%s: byte %zu: %zu B after the last row (REFERENCE_LINE_END_U) ignored\n", s->path,
                          s->data_off + (size_t)want * rowb, plen - (size_t)want * rowb);
    } else {
        /* no END_U: as many rows as the payload holds, less whole rows of NaN padding in the
         * last 80-byte record (the writer pads to a multiple of 80 B with NaN) */
        size_t r = plen / rowb;
        while (r > 0 && (r - 1) * rowb + 80 > plen) {
            const unsigned char *q = p + (r - 1) * rowb;
            size_t k = 0;
            while (k < nch && isnan(be_value(q + k * sz, dbl))) ++k;
            if (k < nch) break;
            --r;
        }
        if (r > LONG_MAX) r = LONG_MAX;
        rows = (long)r;
        if (plen - r * rowb >= 80)
            rt_buf_printf(w, "%s: byte %zu: %zu B of trailing data ignored\n", s->path, s->data_off + r * rowb,
                          plen - r * rowb);
        rt_buf_printf(w, "%s:%ld: REFERENCE_LINE_END_U: not given; %ld rows taken from the file size\n", s->path,
                      s->road.line, rows);
    }
    if (rows < 2)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: data: %ld rows; at least 2 cross sections are needed", s->path,
                          s->sep_line, rows);
    d->val = malloc((size_t)rows * nch * sizeof(double));
    if (!d->val) return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", s->path);
    d->rows = rows;
    for (size_t k = 0; k < (size_t)rows * nch; ++k) d->val[k] = be_value(p + k * sz, dbl);
    return ROTYRE_OK;
}

/* ------------------------------------------------------------------ modifiers */

void rt_crg_mods_init(rt_crg_mods *m)
{
    double *f[] = {&m->scale_z_grid, &m->scale_slope, &m->scale_banking, &m->scale_length,
                   &m->scale_width, &m->scale_curvature, &m->grid_nan_offset, &m->refpoint_u,
                   &m->refpoint_u_fraction, &m->refpoint_u_offset, &m->refpoint_v,
                   &m->refpoint_v_fraction, &m->refpoint_v_offset, &m->refpoint_x, &m->refpoint_y,
                   &m->refpoint_z, &m->refpoint_phi, &m->refline_rotcenter_x, &m->refline_rotcenter_y,
                   &m->refline_offset_phi, &m->refline_offset_x, &m->refline_offset_y,
                   &m->refline_offset_z};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; ++i) *f[i] = NAN;
    m->grid_nan_mode = -1;
}

void rt_crg_load_opts_init(rt_crg_load_opts *o)
{
    o->apply_file_mods = 1;
    o->apply_default_mods = 0;
    o->apply_file_opts = 1;
    o->v_centre_default = 1;
    o->mods = NULL;
}

/* pointers to the mods fields in the order of mods_keys (GRID_NAN_MODE separate) */
static double *mods_field(rt_crg_mods *m, int k)
{
    switch (k) {
    case M_SZ: return &m->scale_z_grid;
    case M_SS: return &m->scale_slope;
    case M_SB: return &m->scale_banking;
    case M_SL: return &m->scale_length;
    case M_SW: return &m->scale_width;
    case M_SC: return &m->scale_curvature;
    case M_NANO: return &m->grid_nan_offset;
    case M_RU: return &m->refpoint_u;
    case M_RUF: return &m->refpoint_u_fraction;
    case M_RUO: return &m->refpoint_u_offset;
    case M_RV: return &m->refpoint_v;
    case M_RVF: return &m->refpoint_v_fraction;
    case M_RVO: return &m->refpoint_v_offset;
    case M_RX: return &m->refpoint_x;
    case M_RY: return &m->refpoint_y;
    case M_RZ: return &m->refpoint_z;
    case M_RPHI: return &m->refpoint_phi;
    case M_RCX: return &m->refline_rotcenter_x;
    case M_RCY: return &m->refline_rotcenter_y;
    case M_OPHI: return &m->refline_offset_phi;
    case M_OX: return &m->refline_offset_x;
    case M_OY: return &m->refline_offset_y;
    case M_OZ: return &m->refline_offset_z;
    default: return NULL;
    }
}

static int mods_is_set(const rt_crg_mods *m, int k)
{
    if (k == M_NANM) return m->grid_nan_mode >= 0;
    const double *f = mods_field((rt_crg_mods *)m, k); /* read only */
    return f && !isnan(*f);
}

static int mod_err(rt_err *e, const char *where, const long *kl, int k, const char *what)
{
    if (kl && kl[k]) return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: %s: %s", where, kl[k], mods_keys[k], what);
    return rt_err_set(e, ROTYRE_E_INPUT, "%s: %s: %s", where, mods_keys[k], what);
}

/* check one set of modifiers; where(k) names the origin of key k for messages */
static int mods_check(rt_crg_mods *m, const char *where, const long *kl, rt_err *e)
{
    struct { int k; int open_lo; } pos[] = {{M_SL, 1}, {M_SW, 1}, {M_SC, 0}};
    for (size_t i = 0; i < sizeof pos / sizeof pos[0]; ++i) {
        double v = *mods_field(m, pos[i].k);
        if (!isnan(v) && (pos[i].open_lo ? !(v > 0) : !(v >= 0)))
            return mod_err(e, where, kl, pos[i].k, pos[i].open_lo ? "must be > 0" : "must be >= 0");
    }
    int fr[] = {M_RUF, M_RVF};
    for (int i = 0; i < 2; ++i) {
        double v = *mods_field(m, fr[i]);
        if (!isnan(v) && !(v >= 0 && v <= 1)) return mod_err(e, where, kl, fr[i], "must be in [0, 1]");
    }
    if (m->grid_nan_mode > 2) return mod_err(e, where, kl, M_NANM, "must be 0, 1 or 2");
    for (int k = 0; k < M_N; ++k) {
        double *f = mods_field(m, k);
        if (f && isinf(*f)) return mod_err(e, where, kl, k, "not finite");
    }
    if (!isnan(m->refpoint_u) && !isnan(m->refpoint_u_fraction))
        return mod_err(e, where, kl, M_RUF, "contradicts REFPOINT_U (give one of them)");
    if (!isnan(m->refpoint_v) && !isnan(m->refpoint_v_fraction))
        return mod_err(e, where, kl, M_RVF, "contradicts REFPOINT_V (give one of them)");
    int any_ref = 0, any_off = -1;
    for (int k = M_RU; k <= M_RPHI; ++k) any_ref |= mods_is_set(m, k);
    for (int k = M_RCX; k <= M_OZ; ++k)
        if (any_off < 0 && mods_is_set(m, k)) any_off = k;
    if (any_ref && any_off >= 0)
        return mod_err(e, where, kl, any_off, "relocation by rotation/offset cannot be combined with REFPOINT_*");
    return ROTYRE_OK;
}

static int mods_from_section(const src *s, rt_crg_mods *m, rt_err *e)
{
    rt_crg_mods_init(m);
    for (int k = 0; k < M_N; ++k) {
        if (!s->mods.kl[k]) continue;
        double v = s->mods.val[k];
        if (k == M_NANM) {
            if (v != floor(v) || v < 0 || v > 2)
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: GRID_NAN_MODE: %g is not 0, 1 or 2", s->path,
                                  s->mods.kl[k], v);
            m->grid_nan_mode = (int)v;
        } else {
            *mods_field(m, k) = v;
        }
    }
    return mods_check(m, s->path, s->mods.kl, e);
}

static void mods_merge_api(rt_crg_mods *m, const rt_crg_mods *api)
{
    rt_crg_mods a = *api;
    int api_reloc = 0;
    for (int k = M_RU; k <= M_OZ; ++k) api_reloc |= mods_is_set(&a, k);
    for (int k = 0; k < M_N; ++k) {
        if (k >= M_RU && api_reloc) { /* API relocation replaces the file's as a whole */
            *mods_field(m, k) = *mods_field(&a, k);
            continue;
        }
        if (!mods_is_set(&a, k)) continue;
        if (k == M_NANM) m->grid_nan_mode = a.grid_nan_mode;
        else *mods_field(m, k) = *mods_field(&a, k);
    }
}

/* ------------------------------------------------------------------ building the road */

static double hv(const kvsec *r, int k, double dflt) { return r->kl[k] ? r->val[k] : dflt; }

static double wrap_pi(double a)
{
    a = fmod(a + M_PI, 2 * M_PI);
    if (a < 0) a += 2 * M_PI;
    return a - M_PI;
}

/* forward integration of node values x_(i+1) = x_i + d_(i+1), optionally blended with the
 * backward integration from a given end value: x_(i+1) <- (1-f) fwd + f bwd, f = (i+1)/(n-1),
 * which spreads the drift of low-precision increments along the line */
static void integrate_blend(long n, double x0, const double *d, int has_end, double xend, double *x, double *drift)
{
    x[0] = x0;
    double fwd_end = x0;
    for (long i = 1; i < n; ++i) fwd_end += d[i];
    *drift = has_end ? xend - fwd_end : 0;
    if (!has_end) {
        for (long i = 1; i < n; ++i) x[i] = x[i - 1] + d[i];
        return;
    }
    /* backward pass stored in x first, then blended in place going forward */
    x[n - 1] = xend;
    for (long i = n - 1; i > 0; --i) x[i - 1] = x[i] - d[i];
    double prev = x0;
    x[0] = x0;
    for (long i = 1; i < n; ++i) {
        double f = (double)i / (double)(n - 1);
        double nx = (1 - f) * (prev + d[i]) + f * x[i];
        x[i] = nx;
        prev = nx;
    }
}

/* NaN handling of the grid (GRID_NAN_MODE). Returns the number of replaced values, or -1
 * when no finite value exists. */
static long nan_fill(double *z, long nu, long nv, int mode, double off)
{
    long count = 0, any = 0;
    for (long k = 0; k < nu * nv; ++k) {
        if (isnan(z[k])) ++count;
        else any = 1;
    }
    if (!any) return -1;
    if (mode == 0 || !count) return mode == 0 ? 0 : count;
    if (mode == 1) {
        for (long k = 0; k < nu * nv; ++k)
            if (isnan(z[k])) z[k] = off;
        return count;
    }
    /* keep last: along v within a cross section (the outer NaN take the nearest valid value,
     * inner gaps the last valid value to their right); cross sections without any valid value
     * copy their neighbour along u */
    unsigned char *rep = calloc((size_t)(nu * nv), 1);
    int *empty = calloc((size_t)nu, sizeof *empty);
    if (!rep || !empty) {
        free(rep);
        free(empty);
        return -2;
    }
    for (long i = 0; i < nu; ++i) {
        double *r = z + i * nv;
        long j0 = 0;
        while (j0 < nv && isnan(r[j0])) ++j0;
        if (j0 == nv) {
            empty[i] = 1;
            continue;
        }
        for (long j = 0; j < j0; ++j) r[j] = r[j0] + off, rep[i * nv + j] = 1;
        double last = r[j0];
        for (long j = j0 + 1; j < nv; ++j) {
            if (isnan(r[j])) r[j] = last + off, rep[i * nv + j] = 1;
            else last = r[j];
        }
    }
    long first = 0;
    while (empty[first]) ++first;
    for (long i = 0; i < nu; ++i) {
        if (!empty[i]) continue;
        long src_i = i < first ? first : i - 1; /* i-1 is already filled when i > first */
        for (long j = 0; j < nv; ++j) {
            double v = z[src_i * nv + j] - (rep[src_i * nv + j] ? off : 0);
            z[i * nv + j] = v + off;
            rep[i * nv + j] = 1;
        }
    }
    free(rep);
    free(empty);
    return count;
}

void rt_crg_free(rt_crg *c)
{
    if (!c) return;
    free(c->path);
    free(c->v);
    free(c->z);
    free(c->px);
    free(c->py);
    free(c->tx);
    free(c->ty);
    free(c->nx);
    free(c->ny);
    free(c->zref);
    free(c->bank);
    rt_buf_free(&c->warnings);
    free(c);
}

typedef struct vsort {
    double v;
    int col;
    long line;
} vsort;

static int cmp_vsort(const void *a, const void *b)
{
    double x = ((const vsort *)a)->v, y = ((const vsort *)b)->v;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static int build(rt_crg *c, const src *s, const rt_crg_mods *md, const src *os, const rt_crg_load_opts *lo,
                 rt_err *e)
{
    const kvsec *R = &s->road;
    const char *P = s->path;
    int st;
    long road_ln = R->line;
    if (!R->present)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: $ROAD_CRG: missing (needed before road data)", P, s->sep_line);
    if (!s->has_kd)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: $KD_DEFINITION: missing (needed before road data)", P,
                          s->sep_line);
    if (!R->kl[R_INC])
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: REFERENCE_LINE_INCREMENT: missing (mandatory in $ROAD_CRG)", P,
                          road_ln);
    double du = R->val[R_INC];
    if (!(du > 0))
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: REFERENCE_LINE_INCREMENT: %g must be > 0", P, R->kl[R_INC], du);
    if (s->n_z < 2)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: D:long section: %d long section(s); at least 2 are needed", P,
                          s->kd_line, s->n_z);
    memcpy(c->encoding, s->enc_line ? s->enc : "KRBI", 5);
    if (!s->enc_line)
        rt_buf_printf(&c->warnings, "%s:%ld: #: no encoding given; KRBI (the default) assumed\n", P, s->kd_line);
    int text = c->encoding[0] == 'L', dbl = c->encoding[1] == 'D';

    double u0 = hv(R, R_START_U, 0);
    long want = -1;
    if (R->kl[R_END_U]) {
        double x = (R->val[R_END_U] - u0) / du, rx = floor(x + 0.5);
        if (!(rx >= 1))
            return rt_err_set(e, ROTYRE_E_INPUT,
                              "%s:%ld: REFERENCE_LINE_END_U: %.9g gives fewer than 2 cross sections from START_U %.9g",
                              P, R->kl[R_END_U], R->val[R_END_U], u0);
        /* END_U is a multiple of du up to the digits a header keeps */
        if (fabs(x - rx) > 1e-3)
            return rt_err_set(e, ROTYRE_E_INPUT,
                              "%s:%ld: REFERENCE_LINE_END_U: (END_U - START_U)/INCREMENT = %.9g is not a whole number",
                              P, R->kl[R_END_U], x);
        if (rx > (double)(LONG_MAX / 2))
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: REFERENCE_LINE_END_U: too many cross sections", P,
                              R->kl[R_END_U]);
        want = (long)rx + 1;
    }
    if (!s->has_data)
        return rt_err_set(e, ROTYRE_E_INPUT, "%s: no $$$$ line: the file holds no road data", P);
    dataset d = {0, NULL};
    st = text ? decode_text(s, dbl, want, &d, &c->warnings, e) : decode_bin(s, dbl, want, &d, &c->warnings, e);
    if (st) {
        free(d.val);
        return st;
    }
    long nu = d.rows, nch = s->n_ch, nv = s->n_z;
    c->n_u = nu;
    c->n_v = nv;
    c->n_ch = (int)nch;
    c->u0 = u0;

    /* columns */
    int cphi = -1, cslope = -1, cbank = -1;
    vsort *vs = malloc((size_t)nv * sizeof *vs);
    if (!vs) {
        free(d.val);
        return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    }
    for (int k = 0, jz = 0; k < nch; ++k) {
        switch (s->ch[k].kind) {
        case K_PHI: cphi = k; break;
        case K_SLOPE: cslope = k; break;
        case K_BANK: cbank = k; break;
        case K_Z: vs[jz].v = s->ch[k].vpos, vs[jz].col = k, vs[jz].line = s->ch[k].line, ++jz; break;
        default: break;
        }
    }
    c->has_phi = cphi >= 0, c->has_slope = cslope >= 0;
    c->v_by_index = s->style == 1;
    /* reference-line channels may not hold NaN (row 0 of phi and slope is not used) */
    int chk[3] = {cphi, cslope, cbank};
    const char *chkname[3] = {"reference line phi", "reference line slope", "reference line banking"};
    for (int q = 0; q < 3; ++q) {
        if (chk[q] < 0) continue;
        for (long i = q == 2 ? 0 : 1; i < nu; ++i) {
            if (!isnan(d.val[i * nch + chk[q]])) continue;
            free(vs);
            free(d.val);
            if (text) {
                int per = dbl ? 4 : 8;
                long rpr = (nch + per - 1) / per, rec = i * rpr + chk[q] / per + 1;
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: D:%s: NaN where not allowed (data record %ld, row %ld)",
                                  P, s->sep_line + rec, chkname[q], rec, i + 1);
            }
            size_t off = s->data_off + ((size_t)i * (size_t)nch + (size_t)chk[q]) * (dbl ? 8u : 4u);
            return rt_err_set(e, ROTYRE_E_INPUT, "%s: byte %zu (data record %zu): D:%s: NaN where not allowed (row %ld)",
                              P, off, (off - s->data_off) / 80 + 1, chkname[q], i + 1);
        }
    }

    /* lateral positions */
    double sw = isnan(md->scale_width) ? 1 : md->scale_width;
    c->v = malloc((size_t)nv * sizeof *c->v);
    c->z = malloc((size_t)nu * (size_t)nv * sizeof *c->z);
    if (!c->v || !c->z) {
        free(vs);
        free(d.val);
        return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    }
    if (s->style == 2) {
        qsort(vs, (size_t)nv, sizeof *vs, cmp_vsort);
        for (long j = 1; j < nv; ++j)
            if (!(vs[j].v > vs[j - 1].v)) {
                long l1 = vs[j].line, l0 = vs[j - 1].line;
                double vv = vs[j].v;
                free(vs);
                free(d.val);
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: D:long section at v = %g: position given twice (also line %ld)",
                                  P, l1 > l0 ? l1 : l0, vv, l1 > l0 ? l0 : l1);
            }
        for (long j = 0; j < nv; ++j) c->v[j] = vs[j].v;
        if (R->kl[R_VR] && fabs(R->val[R_VR] - c->v[0]) > 1e-6)
            rt_buf_printf(&c->warnings, "%s:%ld: LONG_SECTION_V_RIGHT: %g differs from the rightmost long section %g\n",
                          P, R->kl[R_VR], R->val[R_VR], c->v[0]);
        if (R->kl[R_VL] && fabs(R->val[R_VL] - c->v[nv - 1]) > 1e-6)
            rt_buf_printf(&c->warnings, "%s:%ld: LONG_SECTION_V_LEFT: %g differs from the leftmost long section %g\n", P,
                          R->kl[R_VL], R->val[R_VL], c->v[nv - 1]);
    } else {
        int hr = R->kl[R_VR] != 0, hl = R->kl[R_VL] != 0, hi = R->kl[R_VI] != 0;
        double vr = R->val[R_VR], vl = R->val[R_VL], vi = R->val[R_VI];
        double m = (double)(nv - 1);
        if (hi && !(vi > 0)) {
            free(vs);
            free(d.val);
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: LONG_SECTION_V_INCREMENT: %g must be > 0", P, R->kl[R_VI], vi);
        }
        if (hr && hl && hi) {
            if (fabs(vl - vr - m * vi) > 1e-6 * fmax(1, fabs(vl - vr))) {
                free(vs);
                free(d.val);
                return rt_err_set(e, ROTYRE_E_INPUT,
                                  "%s:%ld: LONG_SECTION_V_LEFT: %g is not V_RIGHT + (%ld - 1) * V_INCREMENT = %g", P,
                                  R->kl[R_VL], vl, nv, vr + m * vi);
            }
        } else if (hr && hl) {
            vi = (vl - vr) / m;
            if (!(vi > 0)) {
                free(vs);
                free(d.val);
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: LONG_SECTION_V_LEFT: %g must exceed V_RIGHT %g", P,
                                  R->kl[R_VL], vl, vr);
            }
        } else if (hi && hr) {
        } else if (hi && hl) {
            vr = vl - m * vi;
        } else if (hi) {
            /* no border given (docs/crg.md): centred like the MATLAB tools, or v_right = 0 */
            vr = lo->v_centre_default ? -0.5 * m * vi : 0;
            rt_buf_printf(&c->warnings, "%s:%ld: LONG_SECTION_V_RIGHT/LEFT: not given; v from %g to %g (%s)\n", P,
                          road_ln, vr, vr + m * vi, lo->v_centre_default ? "centred" : "v_right = 0");
        } else {
            free(vs);
            free(d.val);
            return rt_err_set(e, ROTYRE_E_INPUT,
                              "%s:%ld: LONG_SECTION_V_INCREMENT: missing ('long section N' channels need it unless both "
                              "V_RIGHT and V_LEFT are given)",
                              P, road_ln);
        }
        for (long j = 0; j < nv; ++j) c->v[j] = vr + (double)j * vi;
    }
    for (long j = 0; j < nv; ++j) c->v[j] *= sw;
    c->v_mean_inc = (c->v[nv - 1] - c->v[0]) / (double)(nv - 1);
    c->v_uniform = 1;
    for (long j = 1; j < nv; ++j)
        if (fabs(c->v[j] - c->v[j - 1] - c->v_mean_inc) > 1e-9 * c->v_mean_inc) c->v_uniform = 0;
    for (long i = 0; i < nu; ++i)
        for (long j = 0; j < nv; ++j) c->z[i * nv + j] = d.val[i * nch + vs[j].col];
    free(vs);

    /* NaN in the grid: always handled before any evaluation; keep-last unless a mode is set */
    c->nan_mode = md->grid_nan_mode >= 0 ? md->grid_nan_mode : 2;
    double noff = (c->nan_mode != 0 && !isnan(md->grid_nan_offset)) ? md->grid_nan_offset : 0;
    long nf = nan_fill(c->z, nu, nv, c->nan_mode, noff);
    if (nf == -1) {
        free(d.val);
        return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: D:long section: no finite z value in the grid", P, s->kd_line);
    }
    if (nf == -2) {
        free(d.val);
        return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    }
    c->nan_filled = c->nan_mode ? nf : 0;
    if (!isnan(md->scale_z_grid))
        for (long k = 0; k < nu * nv; ++k) c->z[k] *= md->scale_z_grid;

    /* u axis */
    double sl = isnan(md->scale_length) ? 1 : md->scale_length;
    du *= sl;
    c->du = du;
    c->u1 = u0 + (double)(nu - 1) * du;

    /* chord headings and increments; index i >= 1 is chord (i-1 -> i) */
    double *hd = malloc((size_t)nu * sizeof *hd), *dd = malloc((size_t)nu * sizeof *dd);
    c->px = malloc((size_t)nu * sizeof(double));
    c->py = malloc((size_t)nu * sizeof(double));
    c->tx = malloc((size_t)nu * sizeof(double));
    c->ty = malloc((size_t)nu * sizeof(double));
    c->nx = malloc((size_t)nu * sizeof(double));
    c->ny = malloc((size_t)nu * sizeof(double));
    c->zref = malloc((size_t)nu * sizeof(double));
    if (!hd || !dd || !c->px || !c->py || !c->tx || !c->ty || !c->nx || !c->ny || !c->zref) {
        free(hd);
        free(dd);
        free(d.val);
        return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    }
    double phi_s = hv(R, R_START_PHI, cphi >= 0 ? d.val[1 * nch + cphi] : 0);
    c->phi_start_hdr = phi_s;
    hd[0] = phi_s;
    for (long i = 1; i < nu; ++i) hd[i] = cphi >= 0 ? d.val[i * nch + cphi] : phi_s;
    if (cphi >= 0 && R->kl[R_START_PHI] && fabs(wrap_pi(phi_s - hd[1])) > 1e-4)
        rt_buf_printf(&c->warnings, "%s:%ld: REFERENCE_LINE_START_PHI: %.9g differs from the first chord heading %.9g\n",
                      P, R->kl[R_START_PHI], phi_s, hd[1]);
    if (R->kl[R_END_PHI] && fabs(wrap_pi(R->val[R_END_PHI] - hd[nu - 1])) > 1e-4)
        rt_buf_printf(&c->warnings, "%s:%ld: REFERENCE_LINE_END_PHI: %.9g differs from the last chord heading %.9g%s\n",
                      P, R->kl[R_END_PHI], R->val[R_END_PHI], hd[nu - 1], cphi >= 0 ? "" : " (no phi channel)");
    if (!isnan(md->scale_curvature)) {
        /* scale the heading changes (unwrapped) about the first chord heading */
        double acc = hd[1], prev = hd[1];
        for (long i = 2; i < nu; ++i) {
            double dphi = wrap_pi(hd[i] - prev);
            prev = hd[i];
            acc += md->scale_curvature * dphi;
            hd[i] = acc;
        }
    }
    int xy_end_valid = isnan(md->scale_length) && isnan(md->scale_curvature);
    double drift_x, drift_y;
    for (long i = 1; i < nu; ++i) dd[i] = du * cos(hd[i]);
    integrate_blend(nu, hv(R, R_START_X, 0), dd, xy_end_valid && R->kl[R_END_X], R->val[R_END_X], c->px, &drift_x);
    for (long i = 1; i < nu; ++i) dd[i] = du * sin(hd[i]);
    integrate_blend(nu, hv(R, R_START_Y, 0), dd, xy_end_valid && R->kl[R_END_Y], R->val[R_END_Y], c->py, &drift_y);
    double lenu = (double)(nu - 1) * du;
    if (hypot(drift_x, drift_y) > 1e-2 + 1e-4 * lenu)
        rt_buf_printf(&c->warnings,
                      "%s:%ld: REFERENCE_LINE_END_X/Y: the headings end %.6g m from the given end point; the "
                      "difference was spread along the line\n",
                      P, R->kl[R_END_X] ? R->kl[R_END_X] : R->kl[R_END_Y], hypot(drift_x, drift_y));
    if ((R->kl[R_END_X] || R->kl[R_END_Y]) && !xy_end_valid)
        rt_buf_printf(&c->warnings, "%s: REFERENCE_LINE_END_X/Y: not used (SCALE_LENGTH/SCALE_CURVATURE modify the line)\n",
                      P);

    /* elevation of the reference line: slope per chord, like the heading */
    double ss = isnan(md->scale_slope) ? 1 : md->scale_slope;
    double s0 = hv(R, R_START_S, 0);
    for (long i = 1; i < nu; ++i) dd[i] = ss * du * (cslope >= 0 ? d.val[i * nch + cslope] : s0);
    int z_end_valid = isnan(md->scale_slope) && isnan(md->scale_length);
    double drift_z;
    integrate_blend(nu, hv(R, R_START_Z, 0), dd, z_end_valid && R->kl[R_END_Z], R->val[R_END_Z], c->zref, &drift_z);
    if (fabs(drift_z) > 1e-3 + 1e-4 * lenu)
        rt_buf_printf(&c->warnings,
                      "%s:%ld: REFERENCE_LINE_END_Z: the slopes end %.6g m from the given end elevation; the "
                      "difference was spread along the line\n",
                      P, R->kl[R_END_Z], drift_z);
    free(hd);
    free(dd);

    /* banking: node values, or the constant START_B */
    double sb = isnan(md->scale_banking) ? 1 : md->scale_banking;
    double b0 = hv(R, R_START_B, 0);
    if (cbank >= 0 || b0 != 0) {
        c->bank = malloc((size_t)nu * sizeof *c->bank);
        if (!c->bank) {
            free(d.val);
            return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
        }
        for (long i = 0; i < nu; ++i) c->bank[i] = sb * (cbank >= 0 ? d.val[i * nch + cbank] : b0);
        c->has_bank = 1;
    }
    free(d.val);

    for (int k = 0; k < 4; ++k) c->hdr_offset[k] = NAN;
    int offk[4] = {R_OFF_X, R_OFF_Y, R_OFF_Z, R_OFF_PHI};
    for (int k = 0; k < 4; ++k)
        if (R->kl[offk[k]]) {
            c->hdr_offset[k] = R->val[offk[k]];
            rt_buf_printf(&c->warnings, "%s:%ld: %s: global offset not applied (docs/crg.md)\n", P, R->kl[offk[k]],
                          road_keys[offk[k]]);
        }

    /* evaluation options */
    crg_eval_opts_default(&c->eo);
    if (os && lo->apply_file_opts) {
        const kvsec *O = &os->opts;
        int ik[3] = {O_BMU, O_BMV, O_CONT};
        for (int q = 0; q < 3; ++q)
            if (O->kl[ik[q]] && O->val[ik[q]] != floor(O->val[ik[q]]))
                return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: %s: %g is not an integer", os->path, O->kl[ik[q]],
                                  opts_keys[ik[q]], O->val[ik[q]]);
        rt_crg_eval_opts o = c->eo;
        if (O->kl[O_BMU]) o.border_mode_u = fabs(O->val[O_BMU]) < 100 ? (int)O->val[O_BMU] : 99;
        if (O->kl[O_BMV]) o.border_mode_v = fabs(O->val[O_BMV]) < 100 ? (int)O->val[O_BMV] : 99;
        if (O->kl[O_BOU]) o.border_offset_u = O->val[O_BOU];
        if (O->kl[O_BOV]) o.border_offset_v = O->val[O_BOV];
        if (O->kl[O_SUB]) o.border_smooth_ubeg = O->val[O_SUB];
        if (O->kl[O_SUE]) o.border_smooth_uend = O->val[O_SUE];
        if (O->kl[O_CONT]) o.refline_continuation = fabs(O->val[O_CONT]) < 100 ? (int)O->val[O_CONT] : 99;
        if (O->kl[O_SFAR]) o.refline_search_far = O->val[O_SFAR];
        o.refline_search_close = O->kl[O_SCLOSE] ? O->val[O_SCLOSE] : o.refline_search_far / 5;
        rt_err sub;
        if (crg_eval_opts_check(&o, &sub) != ROTYRE_OK) {
            /* name the record of the offending key */
            long ln = O->line;
            for (int k = 0; k < O_USED; ++k)
                if (O->kl[k] && !strncmp(sub.msg, opts_keys[k], strlen(opts_keys[k])) &&
                    sub.msg[strlen(opts_keys[k])] == ':')
                    ln = O->kl[k];
            return rt_err_set(e, ROTYRE_E_INPUT, "%s:%ld: %s", os->path, ln, sub.msg);
        }
        c->eo = o;
    }
    if ((st = crg_refline_finish(c, e)) != ROTYRE_OK) return st;
    if (c->eo.refline_continuation && !c->closable) {
        rt_buf_printf(&c->warnings,
                      "%s: REFLINE_CONTINUATION: the reference line does not close (end %.6g m from the start); "
                      "extrapolating instead\n",
                      P, c->close_gap);
        c->eo.refline_continuation = 0;
    }

    /* relocation */
    int by_ref = 0, by_off = 0;
    for (int k = M_RU; k <= M_RPHI; ++k) by_ref |= mods_is_set(md, k);
    for (int k = M_RCX; k <= M_OZ; ++k) by_off |= mods_is_set(md, k);
    if (by_ref) {
        double ur = !isnan(md->refpoint_u) ? md->refpoint_u
                    : !isnan(md->refpoint_u_fraction) ? c->u0 + md->refpoint_u_fraction * (c->u1 - c->u0)
                                                      : c->u0;
        if (!isnan(md->refpoint_u_offset)) ur += md->refpoint_u_offset;
        double vr = !isnan(md->refpoint_v) ? md->refpoint_v
                    : !isnan(md->refpoint_v_fraction) ? c->v[0] + md->refpoint_v_fraction * (c->v[nv - 1] - c->v[0])
                                                      : 0;
        if (!isnan(md->refpoint_v_offset)) vr += md->refpoint_v_offset;
        double fx, fy, xu[2], xv[2], fz;
        crg_uv2xy_jac(c, ur, vr, &fx, &fy, xu, xv);
        rt_crg_eval_opts keep = c->eo;
        keep.border_mode_u = keep.border_mode_v = RT_CRG_BORDER_KEEP;
        keep.border_offset_u = keep.border_offset_v = 0;
        if (crg_eval_uv_full(c, &keep, ur, vr, &fz, NULL, NULL) != ROTYRE_OK) fz = c->zref[0];
        double fphi = atan2(xu[1], xu[0]);
        double tx = isnan(md->refpoint_x) ? 0 : md->refpoint_x, ty = isnan(md->refpoint_y) ? 0 : md->refpoint_y;
        double tz = isnan(md->refpoint_z) ? 0 : md->refpoint_z, tphi = isnan(md->refpoint_phi) ? 0 : md->refpoint_phi;
        crg_refline_transform(c, fx, fy, tphi - fphi, tx - fx, ty - fy);
        for (long i = 0; i < nu; ++i) c->zref[i] += tz - fz;
    } else if (by_off) {
        double cx = isnan(md->refline_rotcenter_x) ? c->px[0] : md->refline_rotcenter_x;
        double cy = isnan(md->refline_rotcenter_y) ? c->py[0] : md->refline_rotcenter_y;
        double a = isnan(md->refline_offset_phi) ? 0 : md->refline_offset_phi;
        crg_refline_transform(c, cx, cy, a, isnan(md->refline_offset_x) ? 0 : md->refline_offset_x,
                              isnan(md->refline_offset_y) ? 0 : md->refline_offset_y);
        if (!isnan(md->refline_offset_z))
            for (long i = 0; i < nu; ++i) c->zref[i] += md->refline_offset_z;
    }
    return ROTYRE_OK;
}

static int load_any(const char *path, const void *mem, size_t memlen, const rt_crg_load_opts *o, rt_crg **out,
                    rt_err *e)
{
    if (!out) return rt_err_set(e, ROTYRE_E_ARG, "rt_crg_load: NULL output");
    *out = NULL;
    if (!path) return rt_err_set(e, ROTYRE_E_ARG, "rt_crg_load: NULL path");
    rt_crg_load_opts dflt;
    rt_crg_load_opts_init(&dflt);
    if (!o) o = &dflt;
    rt_crg *c = calloc(1, sizeof *c);
    if (!c) return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    rt_buf_init(&c->warnings);
    srclist L = {NULL, 0, 0};
    int st = load_tree(path, mem, memlen, 0, &L, &c->warnings, e);
    const src *ds = NULL, *os = NULL, *ms = NULL;
    if (st == ROTYRE_OK) {
        int nd = 0;
        for (int i = 0; i < L.n; ++i) {
            src *s = L.s[i];
            if (s->has_data) {
                if (nd++) {
                    st = rt_err_set(e, ROTYRE_E_INPUT,
                                    "%s:%ld: $ROAD_CRG_FILE: more than one file holds road data (also %s)", s->path,
                                    s->sep_line, ds->path);
                    break;
                }
                ds = s;
            } else if (s->road.present || s->has_kd) {
                rt_buf_printf(&c->warnings, "%s:%ld: $ROAD_CRG/$KD_DEFINITION without road data ignored\n", s->path,
                              s->road.present ? s->road.line : s->kd_line);
            }
            /* options and modifiers: the file nearest to the top wins; among equals the last */
            if (s->opts.present && (!os || s->depth <= os->depth)) os = s;
            if (s->mods.present && (!ms || s->depth <= ms->depth)) ms = s;
        }
        if (st == ROTYRE_OK && !ds)
            st = rt_err_set(e, ROTYRE_E_INPUT,
                            "%s:1: $ROAD_CRG: no road data in this file or its $ROAD_CRG_FILE references (no $$$$ line)",
                            path);
    }
    rt_crg_mods md;
    rt_crg_mods_init(&md);
    if (st == ROTYRE_OK) {
        if (ms && o->apply_file_mods) {
            st = mods_from_section(ms, &md, e);
            c->mods_source = 1;
        } else if (o->apply_default_mods) {
            md.grid_nan_mode = 2;
            md.refpoint_x = md.refpoint_y = md.refpoint_z = md.refpoint_phi = 0;
            c->mods_source = 2;
        }
        if (st == ROTYRE_OK && o->mods) {
            mods_merge_api(&md, o->mods);
            c->mods_source |= 4;
            st = mods_check(&md, "API modifiers", NULL, e);
        }
    }
    if (st == ROTYRE_OK) {
        c->path = xstrdup(ds->path);
        if (!c->path) st = rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    }
    if (st == ROTYRE_OK) st = build(c, ds, &md, os, o, e);
    for (int i = 0; i < L.n; ++i) src_free(L.s[i]);
    free(L.s);
    if (st != ROTYRE_OK) {
        rt_crg_free(c);
        return st;
    }
    if (c->warnings.oom) {
        rt_crg_free(c);
        return rt_err_set(e, ROTYRE_E_NOMEM, "out of memory");
    }
    *out = c;
    return ROTYRE_OK;
}

int rt_crg_load(const char *path, rt_crg **out, rt_err *e) { return load_any(path, NULL, 0, NULL, out, e); }

int rt_crg_load_ex(const char *path, const rt_crg_load_opts *o, rt_crg **out, rt_err *e)
{
    return load_any(path, NULL, 0, o, out, e);
}

int rt_crg_load_mem(const void *data, size_t size, const char *name, const rt_crg_load_opts *o, rt_crg **out,
                    rt_err *e)
{
    if (!data && size) return rt_err_set(e, ROTYRE_E_ARG, "rt_crg_load_mem: NULL data");
    static const char empty[1] = {0};
    return load_any(name ? name : "(memory)", data ? data : empty, size, o, out, e);
}
