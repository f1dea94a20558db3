#include "rt_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rotyre/rotyre.h"

int rt_open_regular(const char *path, FILE **out, size_t *size, rt_err *e)
{
    *out = NULL;
    const int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return rt_err_set(e, ROTYRE_E_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat sb;
    if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        close(fd);
        return rt_err_set(e, ROTYRE_E_IO, "%s: not a regular file", path);
    }
    const int fl = fcntl(fd, F_GETFL);
    FILE *f = fl >= 0 && fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) == 0 ? fdopen(fd, "rb") : NULL;
    if (!f) {
        const int err = errno;
        close(fd);
        return rt_err_set(e, ROTYRE_E_IO, "%s: cannot open: %s", path, strerror(err));
    }
    if (size) *size = (size_t)sb.st_size;
    *out = f;
    return ROTYRE_OK;
}

int rt_read_file(const char *path, size_t max_bytes, unsigned char **out, size_t *len, rt_err *e)
{
    *out = NULL;
    *len = 0;
    FILE *f;
    size_t n;
    const int st = rt_open_regular(path, &f, &n, e);
    if (st) return st;
    if (n > max_bytes) {
        fclose(f);
        return rt_err_set(e, ROTYRE_E_INPUT, "%s: file larger than %zu bytes", path, max_bytes);
    }
    unsigned char *b = malloc(n + 1);
    if (!b) {
        fclose(f);
        return rt_err_set(e, ROTYRE_E_NOMEM, "%s: out of memory", path);
    }
    const size_t r = fread(b, 1, n, f);
    const int bad = ferror(f) || r != n;
    fclose(f);
    if (bad) {
        free(b);
        return rt_err_set(e, ROTYRE_E_IO, "%s: read error", path);
    }
    b[n] = '\0';
    *out = b;
    *len = n;
    return ROTYRE_OK;
}
