/*
 * A host's side of the STI ABI for the test hosts (test_sti_host.c, test_sti_linear.c): the
 * plugin dlopen()ed, TYR501 called through the Fortran ABI as an MBS solver does (everything
 * by reference, CHARACTER*256 blank-padded strings with hidden size_t lengths after the last
 * argument, or after each string when built with ROTYRE_STI_LEN_AFTER_EACH).
 */
#ifndef TEST_STI_HOST_ABI_H
#define TEST_STI_HOST_ABI_H

#include "rotyre/rotyre_sti.h"

#define SLEN 256

typedef struct host {
    void *dl;
    void (*road)(void); /* passed as ROAD (argument 18); NULL: none */
    const char *chrdst; /* CHRDST of the calls that name no road (a host repeats its road file on every call) */
    rotyre_sti_tyr501_fn tyr501;
    int (*set_ground)(int, const double *, const double *, const double *, const double *);
    int (*count)(void);
} host;

/* what the host knows of one wheel at one time */
typedef struct wheel {
    double dis[3], tramat[9], vel[3], omega[3], angtwc, omegar;
} wheel;

typedef struct result {
    double F[3], M[3];
    double varinf[ROTYRE_STI_NVARS];
    int ierr;
    char tyrmod[SLEN + 1];
} result;

/** One TYR501 call as a Fortran host makes it (w, tir, road may be NULL). */
void call(host *H, int jobflg, int id, int iswtch, double t, const wheel *w, const char *tir, const char *road,
          result *r);

/**
 * A copy of the property file `from` at `path` with MODEL = model, `extra` (may be NULL) put after
 * the line that starts with `after` (NULL: at the end). 0, or -1.
 */
int write_tyre_copy(const char *path, const char *from, const char *model, const char *after, const char *extra);

/** dlopen the plugin and look up its entries (checks that only the STI entries are exported). */
int open_host(host *H, const char *lib);

#endif
