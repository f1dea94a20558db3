/* A job's items on worker processes: fork, one pipe per worker, items taken in order. */
#include "workers.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#define MAX_WORKERS 256

struct cli_worker_out {
    int fd;
};

static int write_all(int fd, const void *p, size_t n)
{
    const char *c = p;
    while (n) {
        const ssize_t w = write(fd, c, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return -1;
        c += w, n -= (size_t)w;
    }
    return 0;
}

static int read_all(int fd, void *p, size_t n)
{
    char *c = p;
    while (n) {
        const ssize_t r = read(fd, c, n);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) return -1;
        c += r, n -= (size_t)r;
    }
    return 0;
}

int cli_worker_send(cli_worker_out *w, int status, const void *data, size_t n)
{
    const int32_t st = status;
    const uint64_t len = n;
    return write_all(w->fd, &st, sizeof st) || write_all(w->fd, &len, sizeof len) ||
                   (n && write_all(w->fd, data, n))
               ? -1
               : 0;
}

/* one item from fd: its status and a malloc'd buffer of *n bytes; -1 at the end or a short read */
static int receive(int fd, int *status, void **data, size_t *n)
{
    int32_t st;
    uint64_t len;
    if (read_all(fd, &st, sizeof st) || read_all(fd, &len, sizeof len) || len > SIZE_MAX - 1) return -1;
    char *b = malloc((size_t)len + 1);
    if (!b || (len && read_all(fd, b, (size_t)len))) {
        free(b);
        return -1;
    }
    *status = st, *data = b, *n = (size_t)len;
    return 0;
}

int cli_workers_run(int nitems, int jobs, cli_worker_fn work, cli_take_fn take, void *user, int *first_lost)
{
    if (jobs < 1 || jobs > MAX_WORKERS || jobs > nitems) return -1;
    int fds[MAX_WORKERS];
    pid_t pid[MAX_WORKERS];
    int started = 0;
    fflush(stdout), fflush(stderr); /* not written twice by the children */
    for (int k = 0; k < jobs; ++k) {
        int p[2];
        if (pipe(p)) break;
        const pid_t c = fork();
        if (c < 0) {
            close(p[0]), close(p[1]);
            break;
        }
        if (c == 0) {
            close(p[0]);
            for (int q = 0; q < started; ++q) close(fds[q]);
            cli_worker_out w = {p[1]};
            work(user, k, jobs, &w);
            close(p[1]);
            _exit(0);
        }
        close(p[1]);
        fds[started] = p[0], pid[started++] = c;
    }
    if (started < jobs) { /* all or none: the workers started find no reader and end */
        for (int q = 0; q < started; ++q) close(fds[q]), waitpid(pid[q], NULL, 0);
        return -1;
    }
    int s = 0;
    for (; s < nitems; ++s) {
        int st = 0;
        void *data = NULL;
        size_t n = 0;
        if (receive(fds[s % jobs], &st, &data, &n)) break; /* the items from here on are lost */
        take(user, s, st, data, n);
        free(data);
    }
    *first_lost = s;
    for (int k = 0; k < jobs; ++k) close(fds[k]), waitpid(pid[k], NULL, 0);
    return nitems - s;
}
