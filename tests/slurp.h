/* Tests: a whole file into a NUL-terminated buffer (the caller frees it; NULL if unreadable). */
#ifndef ROTYRE_TEST_SLURP_H
#define ROTYRE_TEST_SLURP_H

#include <stdio.h>
#include <stdlib.h>

/* *len (if len) gets the size */
static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    const long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
        free(s);
        s = NULL;
    }
    if (s) s[n] = '\0';
    fclose(f);
    if (s && len) *len = (size_t)n;
    return s;
}

#endif
