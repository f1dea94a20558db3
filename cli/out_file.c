#include "out_file.h"

#include <errno.h>
#include <stdarg.h>
#include <string.h>

static void fail(cli_file *o)
{
    if (!o->err) o->err = errno ? errno : EIO;
}

void cli_file_error(const cli_file *o, char *msg, size_t n)
{
    snprintf(msg, n, "%s: %s: %s", o->path, o->opened ? "write failed" : "cannot create", strerror(o->err));
}

static void report(cli_file *o)
{
    if (o->reported) return;
    char msg[4600];
    cli_file_error(o, msg, sizeof msg);
    fprintf(stderr, "rotyre %s: %s\n", o->job, msg);
    o->reported = 1;
}

int cli_file_open(cli_file *o, const char *job, const char *dir, const char *name)
{
    memset(o, 0, sizeof *o);
    o->job = job;
    if (dir) snprintf(o->path, sizeof o->path, "%s/%s", dir, name);
    else snprintf(o->path, sizeof o->path, "%s", name);
    errno = 0;
    o->f = fopen(o->path, "w");
    o->opened = o->f != NULL;
    if (o->f) return 0;
    fail(o);
    report(o);
    return -1;
}

int cli_file_memory(cli_file *o, const char *job, char **text, size_t *len)
{
    memset(o, 0, sizeof *o);
    o->job = job;
    snprintf(o->path, sizeof o->path, "(memory)");
    *text = NULL, *len = 0;
    errno = 0;
    o->f = open_memstream(text, len);
    o->opened = o->f != NULL;
    if (o->f) return 0;
    fail(o);
    report(o);
    return -1;
}

void cli_file_printf(cli_file *o, const char *fmt, ...)
{
    if (!o->f || o->err) return;
    va_list ap;
    va_start(ap, fmt);
    if (vfprintf(o->f, fmt, ap) < 0) fail(o);
    va_end(ap);
}

void cli_file_puts(cli_file *o, const char *s)
{
    if (o->f && !o->err && fputs(s, o->f) == EOF) fail(o);
}

int cli_file_flush(cli_file *o)
{
    if (o->f && !o->err && fflush(o->f)) fail(o);
    return o->err ? -1 : 0;
}

int cli_file_close(cli_file *o)
{
    if (!o->f) return o->err ? -1 : 0;
    if (!o->err && ferror(o->f)) fail(o);
    errno = 0;
    if (fclose(o->f)) fail(o); /* the last buffer goes out here: a full disk shows now */
    o->f = NULL;
    if (!o->err) return 0;
    report(o);
    return -1;
}
