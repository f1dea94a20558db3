#include "rt_error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rotyre/rotyre.h"

/* length of the UTF-8 sequence of a printable character at p (1..4), 0 if there is none:
   invalid or overlong bytes, surrogates, C1 controls */
static size_t utf8_printable(const unsigned char *p)
{
    const unsigned char c = p[0];
    if (c < 0x80) return c >= 0x20 && c != 0x7f;
    size_t n;
    unsigned lo = 0x80, hi = 0xbf; /* the allowed range of the second byte */
    if (c >= 0xc2 && c <= 0xdf) n = 2, lo = c == 0xc2 ? 0xa0 : 0x80; /* C2 80..9F: C1 controls */
    else if (c >= 0xe0 && c <= 0xef) n = 3, lo = c == 0xe0 ? 0xa0 : 0x80, hi = c == 0xed ? 0x9f : 0xbf;
    else if (c >= 0xf0 && c <= 0xf4) n = 4, lo = c == 0xf0 ? 0x90 : 0x80, hi = c == 0xf4 ? 0x8f : 0xbf;
    else return 0;
    if (p[1] < lo || p[1] > hi) return 0;
    for (size_t k = 2; k < n; ++k)
        if ((p[k] & 0xc0) != 0x80) return 0;
    return n;
}

/* escape from *p on into out (cap > 0) while whole characters and escapes fit; *p advances */
static size_t escape_some(const unsigned char **p, char *out, size_t cap)
{
    static const char hex[] = "0123456789abcdef";
    size_t k = 0;
    while (**p) {
        const size_t n = utf8_printable(*p);
        if (n) {
            if (k + n >= cap) break;
            memcpy(out + k, *p, n), k += n, *p += n;
        } else {
            if (k + 4 >= cap) break;
            out[k++] = '\\', out[k++] = 'x', out[k++] = hex[**p >> 4], out[k++] = hex[**p & 15], ++*p;
        }
    }
    out[k] = '\0';
    return k;
}

size_t rt_escape_text(const char *s, char *out, size_t cap)
{
    const unsigned char *p = (const unsigned char *)s;
    return escape_some(&p, out, cap);
}

int rt_err_set(rt_err *e, int status, const char *fmt, ...)
{
    if (!e) return status;
    char raw[RT_ERR_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(raw, sizeof raw, fmt, ap);
    va_end(ap);
    rt_escape_text(raw, e->msg, sizeof e->msg);
    return status;
}

int rt_err_prefix(rt_err *e, int status, const char *fmt, ...)
{
    if (!e) return status;
    char head[RT_ERR_LEN], old[RT_ERR_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(old, sizeof old, fmt, ap);
    va_end(ap);
    rt_escape_text(old, head, sizeof head);
    memcpy(old, e->msg, sizeof old);
    /* compose "head: old", truncated to the buffer (truncation is acceptable here) */
    size_t nh = strnlen(head, sizeof head), no = strnlen(old, sizeof old), cap = sizeof e->msg - 1, k = 0;
    for (size_t i = 0; i < nh && k < cap; ++i) e->msg[k++] = head[i];
    for (const char *s = ": "; *s && k < cap; ++s) e->msg[k++] = *s;
    for (size_t i = 0; i < no && k < cap; ++i) e->msg[k++] = old[i];
    e->msg[k] = '\0';
    return status;
}

void rt_err_clear(rt_err *e)
{
    if (e) e->msg[0] = '\0';
}

void rt_buf_init(rt_buf *b) { memset(b, 0, sizeof *b); }

void rt_buf_free(rt_buf *b)
{
    free(b->s);
    rt_buf_init(b);
}

void rt_buf_clear(rt_buf *b)
{
    b->len = 0;
    if (b->s) b->s[0] = '\0';
}

void rt_buf_vprintf(rt_buf *b, const char *fmt, va_list ap)
{
    if (b->oom) return;
    va_list ap2;
    va_copy(ap2, ap);
    int n = vsnprintf(NULL, 0, fmt, ap2);
    va_end(ap2);
    if (n < 0) return;
    if (b->len + (size_t)n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < b->len + (size_t)n + 1) cap *= 2;
        char *s = realloc(b->s, cap);
        if (!s) {
            b->oom = 1;
            return;
        }
        b->s = s;
        b->cap = cap;
    }
    vsnprintf(b->s + b->len, b->cap - b->len, fmt, ap);
    b->len += (size_t)n;
}

void rt_buf_printf(rt_buf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    rt_buf_vprintf(b, fmt, ap);
    va_end(ap);
}

void rt_buf_escaped(rt_buf *b, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    char part[256];
    while (*p && !b->oom) {
        escape_some(&p, part, sizeof part);
        rt_buf_printf(b, "%s", part);
    }
}

void rt_buf_json_string(rt_buf *b, const char *s)
{
    rt_buf_printf(b, "\"");
    for (const unsigned char *p = (const unsigned char *)s; p && *p; ++p) {
        if (*p == '"' || *p == '\\') rt_buf_printf(b, "\\%c", *p);
        else if (*p < 0x20) rt_buf_printf(b, "\\u%04x", *p);
        else rt_buf_printf(b, "%c", *p);
    }
    rt_buf_printf(b, "\"");
}

void rt_buf_json_number(rt_buf *b, double v)
{
    if (isfinite(v)) rt_buf_printf(b, "%.10g", v);
    else rt_buf_printf(b, "null");
}

const char *rt_buf_str(const rt_buf *b) { return b->s ? b->s : ""; }

long rt_buf_export(const rt_buf *b, char *buf, size_t size)
{
    if (b->oom) return ROTYRE_E_NOMEM;
    if (buf && size) {
        size_t n = b->len < size - 1 ? b->len : size - 1;
        if (n) memcpy(buf, b->s, n);
        buf[n] = '\0';
    }
    return (long)b->len;
}
