/*
 * .tir property files: good files parse to the right SI values; unit conversion; each kind
 * of malformed input gives the exact file:line and key.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "slurp.h"
#include "rotyre/rotyre.h"
#include "teim.h"
#include "tyre_internal.h"
#include "tyre_params.h"

/* Replace the first line that starts with `prefix` (after leading blanks) by `repl`
 * (NULL deletes it). Returns the new text and the 1-based line number of the change. */
static char *edit_line(const char *text, const char *prefix, const char *repl, int *lineno)
{
    size_t n = strlen(text), cap = n + (repl ? strlen(repl) : 0) + 2;
    char *out = malloc(cap);
    size_t o = 0;
    int line = 1, done = 0;
    const char *p = text;
    *lineno = -1;
    while (*p) {
        const char *eol = strchr(p, '\n');
        size_t len = eol ? (size_t)(eol - p) : strlen(p);
        const char *q = p;
        while (q < p + len && (*q == ' ' || *q == '\t')) ++q;
        if (!done && !strncmp(q, prefix, strlen(prefix))) {
            done = 1;
            *lineno = line;
            if (repl) {
                memcpy(out + o, repl, strlen(repl));
                o += strlen(repl);
                out[o++] = '\n';
            }
        } else {
            memcpy(out + o, p, len);
            o += len;
            out[o++] = '\n';
        }
        p += len + (eol ? 1 : 0);
        ++line;
    }
    out[o] = '\0';
    return out;
}

/* Parse text; expect failure whose message starts with "name:line: key" */
static void expect_error(const char *text, const char *name, int line, const char *key)
{
    rt_tyre_params p;
    rt_err e = {{0}};
    int st = rt_tyre_params_parse(text, strlen(text), name, &p, NULL, &e);
    char want[256];
    snprintf(want, sizeof want, "%s:%d: %s", name, line, key);
    CHECK_MSG(st == ROTYRE_E_INPUT, "status %d for %s", st, want);
    CHECK_MSG(!strncmp(e.msg, want, strlen(want)), "message '%s' does not start with '%s'", e.msg, want);
}

static const char *DEFAULT_TIR = "../data/tyres/205_55R16.tir";

static void test_good_file(void)
{
    rotyre_tyre *t = rotyre_tyre_new();
    int st = rotyre_tyre_load(t, DEFAULT_TIR);
    CHECK_MSG(st == ROTYRE_OK, "load: %d %s %s", st, rotyre_last_error(t), rotyre_warnings(t));
    const rt_tyre_params *p = &t->p;
    CHECK_NEAR(p->unloaded_radius, 0.3165, 1e-15);
    CHECK_NEAR(p->inflation_pressure, 2.5e5, 1e-9);
    CHECK_NEAR(p->nominal_load, 4000, 1e-12);
    CHECK(p->nplies == 4);
    CHECK(!strcmp(p->ply[0].name, "CARCASS"));
    /* ANGLE = 'degree' in the file: 22 deg -> rad */
    CHECK_NEAR(p->ply[1].cord_angle, 22.0 * M_PI / 180.0, 1e-15);
    CHECK_NEAR(p->ply[2].cord_angle, -22.0 * M_PI / 180.0, 1e-15);
    CHECK(p->ply[0].zone_mask == 0xF);
    CHECK(p->ply[1].zone_mask == (1u << RT_ZONE_CROWN));
    CHECK(p->nc == 72 && rt_tyre_params_nl(p) == 35);
    /* derived: a 205/55 R16 tyre weighs 7.5-10 kg; Iyy of the MF-Swift 205/60 R15 example
     * is 0.736 kg m^2 (anchors.md 3.1): the derived inertia must be of that size */
    CHECK_MSG(t->d.total_mass > 7.0 && t->d.total_mass < 10.0, "mass %g", t->d.total_mass);
    CHECK_MSG(t->d.iyy > 0.5 && t->d.iyy < 1.0, "iyy %g", t->d.iyy);
    /* membrane stiffness: the crown (steel belts) is far stiffer circumferentially than the
     * radial-ply sidewall; the sidewall is much stiffer along its cords than across */
    CHECK(t->d.lam[RT_ZONE_CROWN].A[0] > 50 * t->d.lam[RT_ZONE_SIDEWALL].A[0]);
    CHECK(t->d.lam[RT_ZONE_SIDEWALL].A[4] > 20 * t->d.lam[RT_ZONE_SIDEWALL].A[0]);
    /* symmetric stiffness matrices */
    for (int z = 0; z < RT_NZONES; ++z)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) {
                CHECK_NEAR(t->d.lam[z].A[3 * r + c], t->d.lam[z].A[3 * c + r], 1e-9 * fabs(t->d.lam[z].A[0]));
                CHECK_NEAR(t->d.lam[z].D[3 * r + c], t->d.lam[z].D[3 * c + r], 1e-9 * fabs(t->d.lam[z].D[0]));
            }
    /* the meridian is symmetric and starts/ends at the bead points */
    const rt_cross_section *cs = &t->cs;
    CHECK_NEAR(cs->y[0], 0.5 * p->bead_width, 1e-9);
    CHECK_NEAR(cs->y[cs->nl - 1], -0.5 * p->bead_width, 1e-9);
    CHECK_NEAR(cs->r[0], p->bead_radius, 1e-9);
    for (int j = 0; j < cs->nl; ++j) {
        CHECK_NEAR(cs->y[j], -cs->y[cs->nl - 1 - j], 1e-6);
        CHECK_NEAR(cs->r[j], cs->r[cs->nl - 1 - j], 1e-6);
    }
    /* crown centre node sits at the crown mid-surface radius */
    CHECK_NEAR(cs->r[cs->nl / 2], p->unloaded_radius - p->tread_thickness, 1e-6);
    /* JSON description is produced and balanced */
    long n = rotyre_tyre_describe_json(t, NULL, 0);
    CHECK(n > 100);
    char *js = malloc((size_t)n + 1);
    rotyre_tyre_describe_json(t, js, (size_t)n + 1);
    int depth = 0, bad = 0;
    for (const char *c = js; *c; ++c) {
        if (*c == '{' || *c == '[') ++depth;
        if (*c == '}' || *c == ']') --depth;
        if (depth < 0) bad = 1;
    }
    CHECK(depth == 0 && !bad);
    free(js);
    rotyre_tyre_free(t);

    rotyre_tyre *g = rotyre_tyre_new();
    st = rotyre_tyre_load(g, "../data/tyres/golden_255_35R19.tir");
    CHECK_MSG(st == ROTYRE_OK, "golden: %s", rotyre_last_error(g));
    CHECK(g->p.width > 0.25 && g->p.aspect_ratio < 0.4);
    rotyre_tyre_free(g);
}

/* The same tyre written in mm, kN, bar and radians must give identical SI values. */
static void test_units(const char *text)
{
    int ln;
    char *a = edit_line(text, "LENGTH ", "LENGTH = 'mm'", &ln);
    char *b = edit_line(a, "FORCE ", "FORCE = 'kN'\nPRESSURE = 'bar'", &ln);
    char *c = edit_line(b, "UNLOADED_RADIUS", "UNLOADED_RADIUS = 316.5", &ln);
    char *d = edit_line(c, "INFLPRES", "INFLPRES = 2.5", &ln);
    char *f = edit_line(d, "FNOMIN", "FNOMIN = 4.0", &ln);
    rt_tyre_params p;
    rt_err e = {{0}};
    /* The other lengths are still written in metres, so read as mm they are a thousand
     * times too small: the reader must convert and then reject the first one in SI. */
    int st = rt_tyre_params_parse(f, strlen(f), "units.tir", &p, NULL, &e);
    CHECK_MSG(st == ROTYRE_E_INPUT && strstr(e.msg, "WIDTH: 0.205 (= 0.000205 m) is out of the physical range"),
              "%s", e.msg);
    free(a), free(b), free(c), free(d), free(f);

    /* a self-consistent file in other units */
    const char *mini_other =
        "[UNITS]\nLENGTH='mm'\nFORCE='kN'\nANGLE='deg'\nMASS='gram'\nTIME='ms'\nPRESSURE='bar'\n";
    rt_teim *t = NULL;
    char doc[1024];
    snprintf(doc, sizeof doc,
             "%s[X]\nL = 316.5\nF = 4.0\nA = 90\nM = 9000\nT = 2\nP = 2.5\nRHO = 1.15e-3\nV = 20\nK = 5e-1\n",
             mini_other);
    st = rt_teim_parse(doc, strlen(doc), "u.tir", &t, &e);
    CHECK_MSG(st == 0, "%s", e.msg);
    if (!st) {
        double v;
        rt_teim_real(t, "X", NULL, "L", RT_LENGTH, 1, 0, -1e9, 1e9, &v, &e);
        CHECK_NEAR(v, 0.3165, 1e-15);
        rt_teim_real(t, "X", NULL, "F", RT_FORCE, 1, 0, -1e9, 1e9, &v, &e);
        CHECK_NEAR(v, 4000.0, 1e-9);
        rt_teim_real(t, "X", NULL, "A", RT_ANGLE, 1, 0, -1e9, 1e9, &v, &e);
        CHECK_NEAR(v, M_PI / 2, 1e-15);
        rt_teim_real(t, "X", NULL, "M", RT_MASS, 1, 0, -1e9, 1e9, &v, &e);
        CHECK_NEAR(v, 9.0, 1e-12);
        rt_teim_real(t, "X", NULL, "T", RT_TIME, 1, 0, -1e9, 1e9, &v, &e);
        CHECK_NEAR(v, 2e-3, 1e-18);
        rt_teim_real(t, "X", NULL, "P", RT_PRESSURE, 1, 0, -1e9, 1e9, &v, &e);
        CHECK_NEAR(v, 2.5e5, 1e-9); /* PRESSURE unit wins over kN/mm^2 */
        rt_teim_real(t, "X", NULL, "RHO", RT_DENSITY, 1, 0, -1e9, 1e9, &v, &e);
        CHECK_NEAR(v, 1150.0, 1e-9); /* 1.15e-3 g/mm^3 = 1150 kg/m^3 */
        rt_teim_real(t, "X", NULL, "V", RT_VELOCITY, 1, 0, -1e9, 1e9, &v, &e);
        CHECK_NEAR(v, 20.0, 1e-12); /* 20 mm/ms = 20 m/s */
        rt_teim_real(t, "X", NULL, "K", RT_DIM(-1, 1, 0, 0, 0), 1, 0, -1e9, 1e9, &v, &e);
        CHECK_NEAR(v, 5e5, 1e-6); /* 0.5 kN/mm = 5e5 N/m */
        rt_teim_free(t);
    }
}

static void test_malformed(const char *text)
{
    int ln;
    char *s;
    /* typo in a number */
    s = edit_line(text, "UNLOADED_RADIUS", "UNLOADED_RADIUS    = 0.3l65", &ln);
    expect_error(s, "typo.tir", ln, "UNLOADED_RADIUS: '0.3l65' is not a number");
    free(s);
    /* missing required key: the message cites the block header line */
    s = edit_line(text, "FNOMIN", NULL, &ln);
    {
        int blk;
        char *tmp = edit_line(s, "[VERTICAL]", "[VERTICAL]", &blk);
        expect_error(s, "missing.tir", blk, "FNOMIN: missing required key in [VERTICAL]");
        free(tmp);
    }
    free(s);
    /* pressure out of physical range (typed in bar while the units say Pa) */
    s = edit_line(text, "INFLPRES", "INFLPRES           = 2.5", &ln);
    expect_error(s, "pressure.tir", ln, "INFLPRES: 2.5 (= 2.5 N/m^2) is out of the physical range");
    free(s);
    /* negative modulus */
    s = edit_line(text, "MODULUS ", "MODULUS            = -5.0e6", &ln);
    expect_error(s, "modulus.tir", ln, "MODULUS: -5.0e6");
    free(s);
    /* rim radius above tyre radius (cross-check) */
    s = edit_line(text, "RIM_RADIUS", "RIM_RADIUS         = 0.35", &ln);
    expect_error(s, "rim.tir", ln, "RIM_RADIUS: rim radius 0.35 m is not below UNLOADED_RADIUS");
    free(s);
    /* unknown block */
    s = edit_line(text, "[RUBBER]", "[RUBBR]", &ln);
    expect_error(s, "block.tir", ln, "[RUBBR]: unknown block");
    free(s);
    /* table row with the wrong column count */
    s = edit_line(text, "[RIM]", "[RIM]\n{a b c}\n1 2 3\n4 5", &ln);
    expect_error(s, "table.tir", ln + 3, "{A ...}: row has 2 values, the header names 3 columns");
    free(s);
    /* duplicate key */
    s = edit_line(text, "MASS               = 9.0", "MASS = 9.0\nMASS = 8.0", &ln);
    expect_error(s, "dup.tir", ln + 1, "MASS: key given twice");
    free(s);
    /* unterminated string */
    s = edit_line(text, "MODEL              =", "MODEL = 'SHELL", &ln);
    expect_error(s, "str.tir", ln, "MODEL: unterminated string");
    free(s);
    /* bad unit name */
    s = edit_line(text, "LENGTH ", "LENGTH = 'furlong'", &ln);
    expect_error(s, "unit.tir", ln, "LENGTH: unknown unit 'furlong'");
    free(s);
    /* an integer written with a fraction */
    s = edit_line(text, "NC ", "NC = 72.5", &ln);
    expect_error(s, "int.tir", ln, "NC: '72.5' is not a whole number");
    free(s);
    /* unknown ply zone */
    s = edit_line(text, "ZONES              = 'CROWN'", "ZONES = 'CROWN TOE'", &ln);
    expect_error(s, "zone.tir", ln, "ZONES: unknown zone 'TOE'");
    free(s);
    /* garbage line */
    s = edit_line(text, "[RIM]", "[RIM]\nthis is not teimorbit", &ln);
    expect_error(s, "garbage.tir", ln + 1, "'this is not teimorbit'");
    free(s);
    /* key outside any block */
    {
        char buf[64] = "X = 1\n";
        expect_error(buf, "outside.tir", 1, "X: key outside any [BLOCK]");
    }
    /* unknown key: a warning that names the line, not an error */
    s = edit_line(text, "[RIM]", "[RIM]\nMAS = 9.0", &ln);
    rt_tyre_params p;
    rt_err e = {{0}};
    rt_buf w;
    rt_buf_init(&w);
    int st = rt_tyre_params_parse(s, strlen(s), "warn.tir", &p, &w, &e);
    char want[128];
    snprintf(want, sizeof want, "warn.tir:%d: MAS: unknown key in [RIM] (ignored)", ln + 1);
    CHECK_MSG(st == 0, "%s", e.msg);
    CHECK_MSG(strstr(rt_buf_str(&w), want) != NULL, "warnings '%s'", rt_buf_str(&w));
    rt_buf_free(&w);
    free(s);
}

/* A failed load keeps the previous tyre. */
static void test_nothing_lost(const char *text)
{
    rotyre_tyre *t = rotyre_tyre_new();
    CHECK(rotyre_tyre_load(t, DEFAULT_TIR) == ROTYRE_OK);
    int st = rotyre_tyre_load(t, "no/such/file.tir");
    CHECK(st == ROTYRE_E_IO);
    CHECK(strstr(rotyre_last_error(t), "no/such/file.tir: cannot open") != NULL);
    CHECK(t->loaded && t->p.nc == 72);
    CHECK(rotyre_tyre_load(NULL, DEFAULT_TIR) == ROTYRE_E_ARG);
    (void)text;
    rotyre_tyre_free(t);
}

int main(void)
{
    size_t len;
    char *text = slurp(DEFAULT_TIR, &len);
    if (!text) {
        fprintf(stderr, "cannot read %s\n", DEFAULT_TIR);
        return 1;
    }
    test_good_file();
    test_units(text);
    test_malformed(text);
    test_nothing_lost(text);
    free(text);
    CHECK_DONE();
}
