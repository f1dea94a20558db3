/* Error and warning text kept by every handle (the library never prints). */
#ifndef RT_ERROR_H
#define RT_ERROR_H

#include <stdarg.h>
#include <stddef.h>

#define RT_ERR_LEN 1024

/** One error message, "where: why". */
typedef struct rt_err {
    char msg[RT_ERR_LEN];
} rt_err;

/** Set the message (printf format). Returns status, so `return rt_err_set(e, st, ...)` works. */
int rt_err_set(rt_err *e, int status, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/** Put "prefix: " in front of the existing message (adds context while unwinding). */
int rt_err_prefix(rt_err *e, int status, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

void rt_err_clear(rt_err *e);

/**
 * s with every byte a terminal could act on written as \xHH: C0 controls (tab and newline
 * too), DEL, bytes that are no UTF-8 and C1 controls (U+0080..U+009F; a lone 0x9b is CSI
 * to an 8-bit terminal). Valid UTF-8 text is kept. Into out (cap > 0 bytes, NUL-terminated,
 * an escape never cut); returns the length written. rt_err_set applies it to every message,
 * since messages quote file content.
 */
size_t rt_escape_text(const char *s, char *out, size_t cap);

/** Growable text buffer (warnings, JSON, tables). Never fails silently: on OOM it sets oom. */
typedef struct rt_buf {
    char *s;
    size_t len, cap;
    int oom;
} rt_buf;

void rt_buf_init(rt_buf *b);
void rt_buf_free(rt_buf *b);
void rt_buf_clear(rt_buf *b);
void rt_buf_printf(rt_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void rt_buf_vprintf(rt_buf *b, const char *fmt, va_list ap);
/** Append s escaped as rt_escape_text does (file content quoted in a warning). */
void rt_buf_escaped(rt_buf *b, const char *s);
/** Append s as a JSON string literal (quoted, escaped). */
void rt_buf_json_string(rt_buf *b, const char *s);
/** Append a double as JSON (null for non-finite), %.10g. */
void rt_buf_json_number(rt_buf *b, double v);
/** The text, "" when empty (never NULL). */
const char *rt_buf_str(const rt_buf *b);

/** Copy the buffer into (buf,size) like snprintf; returns needed length or negative status. */
long rt_buf_export(const rt_buf *b, char *buf, size_t size);

#endif
