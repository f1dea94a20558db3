/* rotyre: command-line front end. One subcommand per job; see docs/user-guide.md. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "malloc_policy.h"
#include "jobs.h"
#include "rotyre/rotyre.h"

static const cli_job JOBS[] = {
    {"check-tyre", "parse and validate a .tir property file; print parsed and derived parameters", job_check_tyre},
    {"road", "road files: info, eval (heights at points), profile (a cut to CSV/PNG)", job_road},
    {"static", "inflate and load on a flat road: deflection, vertical stiffness, footprint", job_static},
    {"roll", "transient roll over any road at a speed, axle at the preloaded height", job_roll},
    {"cleat", "transient roll over a plank (default the 4 mm x 200 mm trapeze) at a speed", job_cleat},
    {"poster", "fixed axle, free rim, ground moving vertically: sine, sweep or pink noise", job_poster},
    {"steady", "steady free rolling on a flat road (Eulerian description): spin, rolling radius, resistance", job_steady},
    {"modes", "modes of the linear model: rolling on the road (--load --speed) or spinning free (--unloaded)", job_modes},
    {"campbell", "modes of the rolling tyre over a list of speeds (table, CSV, PNG)", job_campbell},
    {"linearise", "the linear state-space model at steady rolling (A, B, B', C, D, D') into model.mat", job_linearise},
    {"tf", "transfer functions of the linear model, exact or modal (CSV, Bode PNG)", job_tf},
    {"linsim", "time response of the linear model to a poster or road-patch signal", job_linsim},
    {"demo", "the whole chain on the default tyre (static .. poster and cleat comparisons) with report.md", job_demo},
    {"envelope", "the road as the golden tyre touches it (and a geometric closing), as height grids", job_envelope},
    {"compare", "linear against nonlinear: poster (pink-noise H1 against G), road (a roll against the road patch)", job_compare},
};
static const int NJOBS = (int)(sizeof JOBS / sizeof JOBS[0]);

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rotyre <job> [options]\n"
            "       rotyre <job> --help\n"
            "       rotyre --version\n\n"
            "rotyre %s: structural shell tyre model for NVH, ride and durability.\n\njobs:\n",
            rotyre_version());
    for (int i = 0; i < NJOBS; ++i) fprintf(f, "  %-12s %s\n", JOBS[i].name, JOBS[i].summary);
}

/* what a job printed reached its destination (check-tyre --json > file on a full disk) */
static int stdout_checked(int rc)
{
    errno = 0;
    if (fflush(stdout) == 0 && !ferror(stdout)) return rc;
    fprintf(stderr, "rotyre: cannot write standard output: %s\n", strerror(errno ? errno : EIO));
    return rc ? rc : 1;
}

int main(int argc, char **argv)
{
    rt_malloc_policy_for_programs(); /* base/malloc_policy.h */
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V")) {
        printf("rotyre %s\n", rotyre_version());
        return stdout_checked(0);
    }
    for (int i = 0; i < NJOBS; ++i)
        if (!strcmp(argv[1], JOBS[i].name)) return stdout_checked(JOBS[i].run(argc - 1, argv + 1));
    fprintf(stderr, "rotyre: unknown job '%s' (try rotyre --help)\n", argv[1]);
    return 2;
}
