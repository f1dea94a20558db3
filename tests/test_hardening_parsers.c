/*
 * Issue 21, the file readers as a careless user meets them:
 *   test_hardening_parsers CASE OPENCRG_DIR SCRATCH_DIR
 * CASE:
 *   crg_cut      an OpenCRG text file cut inside its last number is an error, not 0.9 for 0.9999999
 *   numbers      1e-310 (subnormal: strtod sets ERANGE) is a number; 1e400 is not
 *   line_ends    CR-only line endings read as lines (numbered); a leading UTF-8 BOM is skipped
 *   control      control bytes of a file are escaped in error messages and warnings
 *   fifo         a FIFO as tyre or road file is refused at once (no blocking open)
 */
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "crg.h"
#include "rotyre/rotyre.h"
#include "slurp.h"
#include "teim.h"

static const char *CRG_DIR, *TMP;

static int parse(const char *text, rt_teim **t, rt_err *e)
{
    rt_err_clear(e);
    return rt_teim_parse(text, strlen(text), "mem.tir", t, e);
}

/* the file's last field, 0.0000000, set to 0.9999999 (so the cut is visible in the value) */
static char *straight_with_last(size_t *n)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/crg-txt/handmade_straight.crg", CRG_DIR);
    char *s = slurp(path, n);
    CHECK(s && *n > 12 && !strcmp(s + *n - 11, " 0.0000000\n"));
    if (s) memcpy(s + *n - 10, "0.9999999", 9);
    return s;
}

static void case_crg_cut(void)
{
    size_t n = 0;
    char *s = straight_with_last(&n);
    if (!s) return;
    rt_crg *c = NULL;
    rt_err e;
    rt_err_clear(&e);
    double z = NAN;
    /* whole, and without the final newline: the last long section's last height is 0.9999999 */
    for (size_t cut = 0; cut < 2; ++cut) {
        CHECK_MSG(rt_crg_load_mem(s, n - cut, "straight.crg", NULL, &c, &e) == ROTYRE_OK, "%s", e.msg);
        CHECK(c && rt_crg_eval_uv(c, 22.0, 1.5, &z) == ROTYRE_OK && fabs(z - 0.9999999) < 1e-12);
        rt_crg_free(c), c = NULL;
    }
    /* cut inside the number: "0.9" at the end of the file */
    const size_t cut = n - 1 - 6;
    CHECK(!strncmp(s + cut - 3, "0.9", 3));
    const int st = rt_crg_load_mem(s, cut, "straight.crg", NULL, &c, &e);
    CHECK_MSG(st == ROTYRE_E_INPUT && strstr(e.msg, "straight.crg:99:") && strstr(e.msg, "ends inside"),
              "status %d, %s", st, e.msg);
    if (c) CHECK_MSG(0, "accepted, last height %.9g", (rt_crg_eval_uv(c, 22.0, 1.5, &z), z));
    rt_crg_free(c), c = NULL;
    /* a left-aligned last field with its trailing blank and the newline trimmed is whole */
    memcpy(s + n - 11, "0.9999999 ", 10);
    CHECK_MSG(rt_crg_load_mem(s, n - 2, "straight.crg", NULL, &c, &e) == ROTYRE_OK, "%s", e.msg);
    CHECK(c && rt_crg_eval_uv(c, 22.0, 1.5, &z) == ROTYRE_OK && fabs(z - 0.9999999) < 1e-12);
    rt_crg_free(c);
    free(s);
}

static void case_numbers(void)
{
    rt_teim *t = NULL;
    rt_err e;
    CHECK_MSG(parse("[A]\nSMALL = 1e-310\nTINY = 4.9D-324\n", &t, &e) == ROTYRE_OK, "%s", e.msg);
    const rt_tkey *k = t ? rt_teim_find(t, "A", NULL, "SMALL") : NULL;
    CHECK(k && k->num == 1e-310 && k->num > 0);
    k = t ? rt_teim_find(t, "A", NULL, "TINY") : NULL;
    CHECK(k && k->num > 0);
    rt_teim_free(t);
    CHECK(parse("[A]\nHUGE = 1e400\n", &t, &e) == ROTYRE_E_INPUT && strstr(e.msg, "mem.tir:2: HUGE:"));
    rt_teim_free(t);
}

static void case_line_ends(void)
{
    rt_teim *t = NULL;
    rt_err e;
    /* classic Mac: CR only; the error on line 3 is numbered 3 */
    CHECK_MSG(parse("[A]\rX = 1\rY = 2\r", &t, &e) == ROTYRE_OK, "%s", e.msg);
    const rt_tkey *k = t ? rt_teim_find(t, "A", NULL, "Y") : NULL;
    CHECK(k && k->num == 2 && k->line == 3);
    rt_teim_free(t);
    CHECK(parse("[A]\rX = 1\rY = z\r", &t, &e) == ROTYRE_E_INPUT && strstr(e.msg, "mem.tir:3: Y:"));
    rt_teim_free(t);
    /* Windows and mixed endings count the same lines */
    CHECK(parse("[A]\r\nX = 1\nY = 2\r\n\r\nZ = 3", &t, &e) == ROTYRE_OK);
    k = t ? rt_teim_find(t, "A", NULL, "Z") : NULL;
    CHECK(k && k->line == 5);
    rt_teim_free(t);
    /* a UTF-8 byte-order mark before the first block */
    CHECK_MSG(parse("\xEF\xBB\xBF[A]\nX = 1\n", &t, &e) == ROTYRE_OK, "%s", e.msg);
    CHECK(t && rt_teim_has_block(t, "A", NULL));
    rt_teim_free(t);
}

static void case_control(void)
{
    rt_teim *t = NULL;
    rt_err e;
    CHECK(parse("[A]\nX = 1\x1b[2J\n", &t, &e) == ROTYRE_E_INPUT);
    CHECK_MSG(!strchr(e.msg, '\x1b') && strstr(e.msg, "'1\\x1b[2J'"), "%s", e.msg);
    /* a lone byte that is no UTF-8 (0x9b is CSI on 8-bit terminals) is escaped, UTF-8 text is not */
    CHECK(parse("[A]\nX = '\xc3\xa9'\nY = \x9b" "31m\n", &t, &e) == ROTYRE_E_INPUT);
    CHECK_MSG(!strchr(e.msg, '\x9b') && strstr(e.msg, "\\x9b31m"), "%s", e.msg);
    rt_err_set(&e, ROTYRE_E_INPUT, "k: '\xc3\xa9\t'");
    CHECK_MSG(!strcmp(e.msg, "k: '\xc3\xa9\\x09'"), "%s", e.msg);
    /* an unknown key's name in the warnings */
    CHECK(parse("[A]\nODD\x1b" "cKEY = 1\n", &t, &e) == ROTYRE_OK);
    rt_buf w;
    rt_buf_init(&w);
    CHECK(t && rt_teim_unused_warnings(t, &w) == 1);
    CHECK_MSG(!strchr(rt_buf_str(&w), '\x1b') && strstr(rt_buf_str(&w), "ODD\\x1bCKEY"), "%s", rt_buf_str(&w));
    rt_buf_free(&w);
    rt_teim_free(t);
}

static void on_alarm(int sig)
{
    (void)sig;
    static const char msg[] = "test_hardening_parsers: blocked on a FIFO\n";
    (void)!write(2, msg, sizeof msg - 1);
    _exit(1);
}

static void case_fifo(void)
{
    char fifo[4200];
    snprintf(fifo, sizeof fifo, "%s/in.fifo", TMP);
    unlink(fifo);
    CHECK(mkfifo(fifo, 0666) == 0);
    signal(SIGALRM, on_alarm);
    alarm(20); /* a blocking open() never returns: end the test instead */
    rotyre_tyre *t = rotyre_tyre_new();
    rotyre_road *r = rotyre_road_new();
    CHECK(rotyre_tyre_load(t, fifo) == ROTYRE_E_IO && strstr(rotyre_last_error(t), "not a regular file"));
    CHECK(rotyre_road_load(r, fifo) == ROTYRE_E_IO && strstr(rotyre_last_error(r), "not a regular file"));
    rt_crg *c = NULL;
    rt_err e;
    CHECK(rt_crg_load(fifo, &c, &e) == ROTYRE_E_IO && strstr(e.msg, "not a regular file"));
    alarm(0);
    rotyre_tyre_free(t), rotyre_road_free(r);
    unlink(fifo);
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: %s CASE OPENCRG_DIR SCRATCH_DIR\n", argv[0]);
        return 2;
    }
    CRG_DIR = argv[2], TMP = argv[3];
    mkdir(TMP, 0777);
    static const struct {
        const char *name;
        void (*fn)(void);
    } cases[] = {{"crg_cut", case_crg_cut},     {"numbers", case_numbers}, {"line_ends", case_line_ends},
                 {"control", case_control},     {"fifo", case_fifo}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k)
        if (!strcmp(argv[1], cases[k].name)) {
            cases[k].fn();
            CHECK_DONE();
        }
    fprintf(stderr, "unknown case %s\n", argv[1]);
    return 2;
}
