/* The host's side of the STI ABI for the test hosts (sti_host_abi.h). */
#include "sti_host_abi.h"

#include <dlfcn.h>
#include <stdio.h>
#include <string.h>

static void fstring(char out[SLEN], const char *s)
{
    memset(out, ' ', SLEN);
    memcpy(out, s, strlen(s) < SLEN ? strlen(s) : SLEN);
}

/* One TYR501 call as a Fortran host makes it. */
void call(host *H, int jobflg, int id, int iswtch, double t, const wheel *w, const char *tir, const char *road,
          result *r)
{
    static const wheel zero;
    if (!w) w = &zero;
    if (!road) road = H->chrdst;
    char chtdst[SLEN], chrdst[SLEN], tyrmod[SLEN];
    fstring(chtdst, tir ? tir : "");
    fstring(chrdst, road ? road : "");
    memset(tyrmod, '#', SLEN); /* must come back blank-padded */
    int ndev = 6, ndeqvr = 0, ntypar = ROTYRE_STI_NTYPAR, nchtds = (int)strlen(tir ? tir : ""), idroad = 0,
        nropar = 1, nchrds = (int)strlen(road ? road : ""), nvars = ROTYRE_STI_NVARS, nwork = 1, niwork = 1,
        iwrkar[1] = {0}, ierr = -99;
    double deqvar[1] = {0}, typarr[ROTYRE_STI_NTYPAR] = {0}, ropar[1] = {0}, deqini[1], deqder[1], wrkarr[1] = {0};
    memset(r, 0, sizeof *r);
#ifdef ROTYRE_STI_LEN_AFTER_EACH /* the plugin built for hosts that pass each length after its string */
    H->tyr501(&ndev, &iswtch, &jobflg, &id, &t, w->dis, w->tramat, &w->angtwc, w->vel, w->omega, &w->omegar, &ndeqvr,
              deqvar, &ntypar, typarr, &nchtds, chtdst, (size_t)SLEN, H->road, &idroad, &nropar, ropar, &nchrds, chrdst,
              (size_t)SLEN, r->F, r->M, deqini, deqder, tyrmod, (size_t)SLEN, &nvars, r->varinf, &nwork, wrkarr,
              &niwork, iwrkar, &ierr);
#else
    H->tyr501(&ndev, &iswtch, &jobflg, &id, &t, w->dis, w->tramat, &w->angtwc, w->vel, w->omega, &w->omegar, &ndeqvr,
              deqvar, &ntypar, typarr, &nchtds, chtdst, H->road, &idroad, &nropar, ropar, &nchrds, chrdst, r->F, r->M,
              deqini, deqder, tyrmod, &nvars, r->varinf, &nwork, wrkarr, &niwork, iwrkar, &ierr, (size_t)SLEN,
              (size_t)SLEN, (size_t)SLEN);
#endif
    r->ierr = ierr;
    memcpy(r->tyrmod, tyrmod, SLEN);
    r->tyrmod[SLEN] = 0;
    for (int i = SLEN - 1; i >= 0 && r->tyrmod[i] == ' '; --i) r->tyrmod[i] = 0; /* trim for printing */
}

int open_host(host *H, const char *lib)
{
    memset(H, 0, sizeof *H);
    H->dl = dlopen(lib, RTLD_NOW | RTLD_LOCAL);
    if (!H->dl) {
        fprintf(stderr, "dlopen %s: %s\n", lib, dlerror());
        return -1;
    }
    *(void **)&H->tyr501 = dlsym(H->dl, "TYR501");
    void *lower = dlsym(H->dl, "tyr501"), *under = dlsym(H->dl, "tyr501_");
    *(void **)&H->set_ground = dlsym(H->dl, "rotyre_sti_set_ground");
    *(void **)&H->count = dlsym(H->dl, "rotyre_sti_instance_count");
    if (!H->tyr501 || !lower || !under || !H->set_ground || !H->count) {
        fprintf(stderr, "%s: TYR501, tyr501, tyr501_, rotyre_sti_set_ground or rotyre_sti_instance_count missing\n", lib);
        return -1;
    }
    if ((void *)H->tyr501 != lower || lower != under) { /* one function, three names */
        fprintf(stderr, "%s: TYR501, tyr501 and tyr501_ are not one function\n", lib);
        return -1;
    }
    /* only the STI entries are exported: rotyre's own API stays inside the plugin */
    if (dlsym(H->dl, "rotyre_sim_new") || dlsym(H->dl, "rotyre_tyre_load")) {
        fprintf(stderr, "%s: exports rotyre's own API\n", lib);
        return -1;
    }
    return H->tyr501 ? 0 : -1;
}

int write_tyre_copy(const char *path, const char *from, const char *model, const char *after, const char *extra)
{
    FILE *in = fopen(from, "r"), *out = fopen(path, "w");
    char line[1024];
    int ok = in && out;
    while (ok && fgets(line, sizeof line, in)) {
        if (!strncmp(line, "MODEL ", 6))
            fprintf(out, "MODEL              = '%s'\n", model);
        else
            fputs(line, out);
        if (extra && after && !strncmp(line, after, strlen(after))) fputs(extra, out);
    }
    if (ok && extra && !after) fputs(extra, out);
    if (in) fclose(in);
    if (out && fclose(out)) ok = 0;
    return ok ? 0 : -1;
}
