/*
 * The STI plugin in linear mode (docs/sti.md "Linear mode", docs/theory.md §18.8), driven by
 * a C host through the Fortran ABI: the coarse test tyre (interface tests, not converged),
 * fixed axle at the steady state's height, free rim, 10 m/s over a 1 mm sine road of 0.5 m
 * wavelength (20 Hz) that begins 3.2 m ahead, i.e. after 0.3 s of flat rolling.
 *
 *   1. linear mode, linearised by the plugin at the start ([LINEARISATION] LOAD, SPEED), host
 *      steps of 0.1 ms = the internal step: equals the library's linear simulation of the same
 *      case (rotyre_linear_patch_road + rotyre_linear_sim, what `rotyre linsim --road` runs)
 *      to round-off (1e-6 of the response's swing).
 *   2. linear mode from a model file (MODEL_FILE), host steps of 1 ms with differencing
 *      calls and rejected steps: equals a clean run of the same steps bit for bit, and the
 *      reference within 1 % of the swing (the host's inputs are linear between its samples:
 *      at 1 ms a 20 Hz sine is off by (w dt)^2 / 8 = 0.2 % between them).
 *   3. the same road in SHELL mode (ISWTCH 112): the linear Fz within 10 % RMS of the
 *      nonlinear Fz, and its 20 Hz amplitude within 10 % (theory §18.8 for what the coarse
 *      mesh's node passing does to the dynamic part).
 *   4. a start 1 mm below the model's axle height on a flat road: the linear tyre starts in
 *      equilibrium there (constant forces, Fz above the steady load).
 *   5. INTEGRATOR = 'MODAL': 1 ms host steps integrated exactly in modal coordinates, against
 *      the library's modal simulation within 1 % of the swing.
 *   6. the road from the host's TYDEX ROAD routine (ISWTCH 2xx), answering with the sine road
 *      file's heights: the same results as the plugin reading the file, bit for bit.
 *
 *   test_sti_linear LIB SRC SCRATCH ROTYRE [TYRE.tir dynamic]
 *
 * ROTYRE: the command-line tool; `rotyre linsim --model --road` on the same case gives the
 * reference of check 1 a second time, through its CSV (7 digits).
 *
 * With a tyre file (make validation: the shipped 205/55 R16) the same on that tyre, and
 * "dynamic" also asks the dynamic part of Fz (each mode's mean taken off) to be within 10 %.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rotyre/rotyre.h"
#include "sti_host_abi.h"

#define V 10.0
#define LOAD 4000.0
#define T_END 0.6
#define H_FINE 1e-4   /* the plugin's internal step (TIME_STEP default) */
#define H_HOST 1e-3
#define N_OUT 601     /* outputs at 1 kHz, t = 0 .. T_END */
#define ROAD_START 3.2
#define AMP 1e-3
#define WAVELENGTH 0.5

static char tir_coarse[4096], tir_lin[4096], tir_file[4096], tir_modal[4096], road_sine[4096], model_mat[4096];
static double axle_h, rolling_r, last_kz;

/* the host's road for check 6: the TYDEX ROAD prototype answering with a road file's heights
 * and gradients, read through rotyre's public API; calls and failures counted */
static struct {
    rotyre_road *road;
    long calls, failed;
} host_road_state;

static void host_road(ROTYRE_STI_TYDEX_ROAD_ARGS)
{
    (void)time, (void)iflag, (void)jflag, (void)idtyre, (void)idroad, (void)nropar, (void)ropar, (void)nchrds;
    (void)chrdst, (void)len_chrdst, (void)nprsur, (void)ddz;
    double g[2], mu;
    ++host_road_state.calls;
    *ierr = rotyre_road_eval(host_road_state.road, xy[0], xy[1], z, g, &mu) ? 2 : 0;
    if (*ierr) ++host_road_state.failed;
    *nroad = 3, *dflag = 1, dz[0] = g[0], dz[1] = g[1], prsurf[0] = mu;
}

typedef struct run {
    double t[N_OUT], Fx[N_OUT], Fz[N_OUT];
} run;

static int write_road(void)
{
    FILE *f = fopen(road_sine, "w");
    if (!f) return -1;
    fprintf(f, "[MDI_HEADER]\nFILE_TYPE = 'rdf'\nFILE_VERSION = 5.00\nFILE_FORMAT = 'ASCII'\n[UNITS]\n"
               "LENGTH = 'meter'\nFORCE = 'newton'\nANGLE = 'radian'\nMASS = 'kg'\nTIME = 'second'\n[MODEL]\n"
               "METHOD = '2D'\nROAD_TYPE = 'SINE'\n[PARAMETERS]\nAMPLITUDE = %.6g\nWAVE_LENGTH = %.6g\n"
               "START = %.6g\nLENGTH = 1000.0\nPHASE = 0.0\n",
            AMP, WAVELENGTH, ROAD_START);
    return fclose(f);
}

static void wheel_at(double t, double dz, wheel *w)
{
    memset(w, 0, sizeof *w);
    w->dis[0] = V * t, w->dis[2] = axle_h + dz;
    w->tramat[0] = w->tramat[4] = w->tramat[8] = 1.0;
    w->vel[0] = V;
    w->omegar = V / rolling_r;
    w->angtwc = w->omegar * t;
}

/* The library's linear simulation of the case on the 0.1 ms grid (method: implicit or modal), kept at 1 kHz. */
static int reference(rotyre_linear *m, int method, run *ref)
{
    rotyre_linear_info in;
    rotyre_linear_get_info(m, &in);
    rotyre_road *road = rotyre_road_new();
    const long n = lround(T_END / H_FINE) + 1;
    const int np = in.patch_nx * in.patch_ny;
    double *u = malloc((size_t)n * np * sizeof *u), *y = malloc((size_t)n * in.ny * sizeof *y);
    int *inputs = malloc((size_t)np * sizeof *inputs);
    int st = !road || !u || !y || !inputs || rotyre_road_load(road, road_sine) < 0;
    for (int j = 0; !st && j < in.patch_ny; ++j)
        for (int i = 0; i < in.patch_nx; ++i) inputs[i + in.patch_nx * j] = rotyre_linear_patch_input(m, i, j);
    if (!st) st = rotyre_linear_patch_road(m, road, in.patch_x, in.patch_y, H_FINE, n, u) < 0;
    rotyre_linsim_opts so = {method, H_FINE, 0, 0};
    if (!st) st = rotyre_linear_sim(m, &so, n, np, inputs, u, y, NULL) < 0;
    if (st) fprintf(stderr, "reference: %s\n", rotyre_last_error(m));
    const int ix = rotyre_linear_output_index(m, "Fx"), iz = rotyre_linear_output_index(m, "Fz");
    for (int k = 0; !st && k < N_OUT; ++k) {
        const long kk = (long)k * lround(H_HOST / H_FINE);
        ref->t[k] = k * H_HOST;
        ref->Fx[k] = y[(size_t)kk * in.ny + ix], ref->Fz[k] = y[(size_t)kk * in.ny + iz];
    }
    free(u), free(y), free(inputs);
    rotyre_road_free(road);
    return st ? -1 : 0;
}

/* host options: internal steps per output, differencing calls, rejected steps */
typedef struct host_opts {
    int iswtch, substeps, differencing, reject;
    double dz; /* the axle below (-) or above the model's height [m] */
    const char *tir, *road;
    int nout;
} host_opts;

static int host_run(host *H, int id, const host_opts *o, run *out)
{
    result r;
    call(H, ROTYRE_STI_SIZING, id, o->iswtch, 0.0, NULL, NULL, NULL, &r);
    call(H, ROTYRE_STI_INIT, id, o->iswtch, 0.0, NULL, o->tir, o->road, &r);
    if (r.ierr) return fprintf(stderr, "init: %s\n", r.tyrmod), -1;
    const double dt = H_HOST / o->substeps;
    const int nstep = (o->nout - 1) * o->substeps;
    for (int i = 0; i <= nstep; ++i) {
        const double t = i * dt;
        wheel w;
        if (o->reject && i % 3 == 0 && i > 0) { /* a longer step first, rejected */
            wheel_at(t + 0.6 * dt, o->dz + 2e-4, &w);
            call(H, ROTYRE_STI_NORMAL, id, o->iswtch, t + 0.6 * dt, &w, NULL, NULL, &r);
            if (r.ierr) return fprintf(stderr, "t = %g (rejected step): %s\n", t, r.tyrmod), -1;
        }
        wheel_at(t, o->dz, &w);
        call(H, ROTYRE_STI_NORMAL, id, o->iswtch, t, &w, NULL, NULL, &r);
        if (r.ierr) return fprintf(stderr, "t = %g: IERR %d %s\n", t, r.ierr, r.tyrmod), -1;
        const result keep = r;
        if (o->differencing) {
            wheel wp = w;
            wp.dis[2] += 1e-6;
            call(H, ROTYRE_STI_DIFFERENCING, id, o->iswtch, t, &wp, NULL, NULL, &r);
            if (r.ierr) return fprintf(stderr, "t = %g (differencing): %s\n", t, r.tyrmod), -1;
            if (i == nstep) last_kz = (r.F[2] - keep.F[2]) / 1e-6; /* the rim's direct stiffness */
        }
        call(H, ROTYRE_STI_STEP_ACCEPTED, id, o->iswtch, t, &w, NULL, NULL, &r);
        if (r.ierr) return fprintf(stderr, "t = %g (accept): %s\n", t, r.tyrmod), -1;
        if (i % o->substeps == 0) {
            const int k = i / o->substeps;
            out->t[k] = t, out->Fx[k] = keep.F[0], out->Fz[k] = keep.F[2];
        }
    }
    call(H, ROTYRE_STI_END, id, o->iswtch, T_END, NULL, NULL, NULL, &r);
    return r.ierr;
}

/* max |a - (b + b0)| over k in [k0, k1) relative to the swing of b */
static double max_rel(const double *a, const double *b, double b0, int k0, int k1)
{
    double d = 0, lo = INFINITY, hi = -INFINITY;
    for (int k = k0; k < k1; ++k) {
        d = fmax(d, fabs(a[k] - (b[k] + b0)));
        lo = fmin(lo, b[k]), hi = fmax(hi, b[k]);
    }
    return d / fmax(hi - lo, 1e-300);
}

/* amplitude of the 20 Hz component over [k0, k1) (whole periods) */
static double amplitude(const double *y, int k0, int k1)
{
    const double w = 2 * M_PI * V / WAVELENGTH;
    double c = 0, s = 0, m = 0;
    for (int k = k0; k < k1; ++k) m += y[k] / (k1 - k0);
    for (int k = k0; k < k1; ++k) c += (y[k] - m) * cos(w * k * H_HOST), s += (y[k] - m) * sin(w * k * H_HOST);
    return 2 * hypot(c, s) / (k1 - k0);
}

int main(int argc, char **argv)
{
    if (argc < 5) {
        fprintf(stderr, "usage: %s LIB SRC SCRATCH ROTYRE [TYRE.tir dynamic]\n", argv[0]);
        return 2;
    }
    const char *src = argv[2], *scratch = argv[3], *cli = argv[4];
    if (argc > 5)
        snprintf(tir_coarse, sizeof tir_coarse, "%s", argv[5]);
    else
        snprintf(tir_coarse, sizeof tir_coarse, "%s/data/tyres/test_coarse.tir", src);
    const int dynamic = argc > 6 && !strcmp(argv[6], "dynamic");
    const char *tag = argc > 5 ? "given" : "coarse"; /* the two variants may run at once */
    snprintf(tir_lin, sizeof tir_lin, "%s/sti_linear_mode_%s.tir", scratch, tag);
    snprintf(tir_file, sizeof tir_file, "%s/sti_linear_mode_file_%s.tir", scratch, tag);
    snprintf(tir_modal, sizeof tir_modal, "%s/sti_linear_mode_modal_%s.tir", scratch, tag);
    snprintf(road_sine, sizeof road_sine, "%s/sti_linear_sine_%s.rdf", scratch, tag);
    snprintf(model_mat, sizeof model_mat, "%s/sti_linear_model_%s.mat", scratch, tag);
    host H;
    if (open_host(&H, argv[1])) return 1;
    CHECK(write_road() == 0);
    CHECK(write_tyre_copy(tir_lin, tir_coarse, "LINEAR", "FD_REL_STEP ", "LOAD               = 4000.0\nSPEED              = 10.0\n") == 0);
    char model_line[256];
    snprintf(model_line, sizeof model_line, "MODEL_FILE         = 'sti_linear_model_%s.mat'\n", tag);
    CHECK(write_tyre_copy(tir_file, tir_coarse, "LINEAR", "FD_REL_STEP ", model_line) == 0);
    char modal_lines[320];
    snprintf(modal_lines, sizeof modal_lines, "%sINTEGRATOR         = 'MODAL'\n", model_line);
    CHECK(write_tyre_copy(tir_modal, tir_coarse, "LINEAR", "FD_REL_STEP ", modal_lines) == 0);

    /* the reference model: what the plugin linearises at the start, here through the library */
    rotyre_tyre *tyre = rotyre_tyre_new();
    rotyre_linear *m = rotyre_linear_new();
    CHECK(rotyre_tyre_load(tyre, tir_lin) >= 0);
    rotyre_linearise_opts lo = {.load = LOAD, .speed = V, .patch_nx = -1, .patch_ny = -1};
    CHECK_MSG(rotyre_linearise(m, tyre, &lo) >= 0, "%s", rotyre_last_error(m));
    CHECK(rotyre_linear_save(m, model_mat) >= 0);
    rotyre_linear_info in;
    rotyre_linear_get_info(m, &in);
    axle_h = in.axle_height, rolling_r = in.rolling_radius;
    fprintf(stderr, "model: %d states, patch %d x %d, axle height %.6f m, Omega0 %.4f rad/s\n", in.nx, in.patch_nx,
            in.patch_ny, axle_h, in.omega0);
    static run ref, ref_modal, a, b, b_clean, c, d, e;
    CHECK(reference(m, ROTYRE_TF_EXACT, &ref) == 0);

    /* 1: linearised by the plugin, 0.1 ms host steps */
    host_opts oa = {102, 10, 0, 0, 0.0, tir_lin, road_sine, N_OUT};
    CHECK(host_run(&H, 1, &oa, &a) == 0);
    const double fz0 = a.Fz[0], fx0 = a.Fx[0];
    fprintf(stderr, "steady loads from the plugin: Fz %.3f N, Fx %.4f N\n", fz0, fx0);
    CHECK_MSG(fabs(fz0 - LOAD) < 1.0, "Fz at the start %g N, the model's load %g N", fz0, LOAD);
    const double ea = fmax(max_rel(a.Fz, ref.Fz, fz0, 0, N_OUT), max_rel(a.Fx, ref.Fx, fx0, 0, N_OUT));
    fprintf(stderr, "1. plugin (0.1 ms steps) vs library linear simulation: max diff %.3g of the swing\n", ea);
    CHECK_MSG(ea < 1e-6, "%g", ea);

    /* 1b: the same against `rotyre linsim --road` on the model file */
    {
        char cmd[16384], csv[4200];
        snprintf(cmd, sizeof cmd, "\"%s\" linsim --model \"%s\" --road \"%s\" --duration %g --rate %g --out \"%s/linsim_%s\"",
                 cli, model_mat, road_sine, T_END, 1.0 / H_FINE, scratch, tag);
        CHECK_MSG(system(cmd) == 0, "%s", cmd);
        snprintf(csv, sizeof csv, "%s/linsim_%s/linsim.csv", scratch, tag);
        FILE *f = fopen(csv, "r");
        CHECK_MSG(f != NULL, "%s", csv);
        static run cl;
        char line[1024];
        long row = 0;
        int kept = 0;
        if (f && fgets(line, sizeof line, f)) /* header: t, the input, Fx Fy Fz Mx My Mz */
            while (fgets(line, sizeof line, f)) {
                double t, zin, fx, fy, fz;
                if (sscanf(line, "%lf,%lf,%lf,%lf,%lf", &t, &zin, &fx, &fy, &fz) == 5 && row % 10 == 0 && kept < N_OUT)
                    cl.Fx[kept] = fx, cl.Fz[kept] = fz, ++kept;
                ++row;
            }
        if (f) fclose(f);
        const double ec = fmax(max_rel(a.Fz, cl.Fz, fz0, 0, kept), max_rel(a.Fx, cl.Fx, fx0, 0, kept));
        fprintf(stderr, "1b. plugin vs `rotyre linsim --road` (%d samples of its CSV): max diff %.3g of the swing\n", kept,
                ec);
        CHECK(kept == N_OUT - 1);
        CHECK_MSG(ec < 1e-5, "%g (7 digits in the CSV)", ec);
    }

    /* 2: the model file, 1 ms host steps with differencing and rejected steps; a clean run */
    host_opts ob = {102, 1, 1, 1, 0.0, tir_file, road_sine, N_OUT};
    CHECK(host_run(&H, 2, &ob, &b) == 0);
    host_opts obc = {102, 1, 0, 0, 0.0, tir_file, road_sine, N_OUT};
    CHECK(host_run(&H, 3, &obc, &b_clean) == 0);
    CHECK_MSG(!memcmp(b.Fz, b_clean.Fz, sizeof b.Fz) && !memcmp(b.Fx, b_clean.Fx, sizeof b.Fx),
              "differencing or rejected steps changed the accepted results");
    const double eb = fmax(max_rel(b.Fz, ref.Fz, fz0, 0, N_OUT), max_rel(b.Fx, ref.Fx, fx0, 0, N_OUT));
    fprintf(stderr, "2. model file, 1 ms steps (differencing, rejections) vs library: max diff %.3g of the swing\n", eb);
    CHECK_MSG(eb < 0.01, "%g", eb);

    /* 3: the SHELL tyre on the same road and path */
    const double kz_lin = last_kz;
    host_opts oc = {112, 1, 1, 0, 0.0, tir_coarse, road_sine, N_OUT};
    CHECK(host_run(&H, 4, &oc, &c) == 0);
    /* a differencing call holds the tyre's state and moves the rim: both modes see the beads' stiffness */
    fprintf(stderr, "differencing dFz/dz at the end: linear %.4g N/mm, SHELL %.4g N/mm\n", kz_lin * 1e-3, last_kz * 1e-3);
    CHECK_MSG(kz_lin < 0 && fabs(kz_lin / last_kz - 1) < 0.1, "linear %g, SHELL %g N/m", kz_lin, last_kz);
    const int k0 = 400, k1 = N_OUT - 1; /* 0.4 .. 0.6 s: four whole periods on the sine */
    double se = 0, sn = 0, sd = 0, mn = 0, ml = 0;
    for (int k = k0; k < k1; ++k) mn += c.Fz[k] / (k1 - k0), ml += a.Fz[k] / (k1 - k0);
    for (int k = k0; k < k1; ++k) {
        se += (a.Fz[k] - c.Fz[k]) * (a.Fz[k] - c.Fz[k]), sn += c.Fz[k] * c.Fz[k];
        const double dd = (a.Fz[k] - ml) - (c.Fz[k] - mn);
        sd += dd * dd;
    }
    double sdn = 0;
    for (int k = k0; k < k1; ++k) sdn += (c.Fz[k] - mn) * (c.Fz[k] - mn);
    const double rms_rel = sqrt(se / sn), rms_dyn = sqrt(sd / sdn);
    const double amp_l = amplitude(a.Fz, k0, k1), amp_n = amplitude(c.Fz, k0, k1);
    fprintf(stderr,
            "3. linear vs SHELL mode, Fz over 0.4-0.6 s: rms difference %.3g of the nonlinear rms (means %.1f / %.1f N); "
            "20 Hz amplitude %.1f / %.1f N = %.3f; dynamic part: rms difference %.3g of the nonlinear swing's rms\n",
            rms_rel, ml, mn, amp_l, amp_n, amp_l / amp_n, rms_dyn);
    CHECK_MSG(rms_rel <= 0.10, "%g", rms_rel);
    CHECK_MSG(fabs(amp_l / amp_n - 1) <= 0.10, "amplitude ratio %g", amp_l / amp_n);
    CHECK_MSG(amp_n > 100.0, "nonlinear 20 Hz amplitude %g N: the road was not felt", amp_n);
    if (dynamic) CHECK_MSG(rms_dyn <= 0.10, "dynamic part: rms difference %g of the nonlinear swing", rms_dyn);

    /* 5: the modal integrator (INTEGRATOR = 'MODAL'): 1 ms host steps integrated exactly, against the
     * library's modal simulation on the 0.1 ms grid (inputs linear between 1 ms samples: 0.2 % at
     * 20 Hz, more through the residual's poles, whose 1.25 ms decay the 1 ms steps resolve only
     * coarsely; its D' u' central there, backward here) and against the implicit one: the modes
     * and the residual with poles (theory §17.2.3) stand for the whole model (0.38 % measured,
     * 6.0 % with the first-order residual of the 0.5 strip before 2026-12-24) */
    CHECK(reference(m, ROTYRE_TF_MODAL, &ref_modal) == 0);
    host_opts oe = {102, 1, 1, 1, 0.0, tir_modal, road_sine, N_OUT};
    CHECK(host_run(&H, 6, &oe, &e) == 0);
    const double ee = fmax(max_rel(e.Fz, ref_modal.Fz, fz0, 0, N_OUT), max_rel(e.Fx, ref_modal.Fx, fx0, 0, N_OUT));
    const double em = fmax(max_rel(e.Fz, ref.Fz, fz0, 0, N_OUT), max_rel(e.Fx, ref.Fx, fx0, 0, N_OUT));
    const double emz = max_rel(e.Fz, ref.Fz, fz0, 0, N_OUT);
    fprintf(stderr, "5. modal, 1 ms steps vs the library's modal simulation: max diff %.3g of the swing; vs the implicit: "
            "%.3g (Fz %.3g)\n", ee, em, emz);
    CHECK_MSG(ee < 0.01, "%g", ee);
    CHECK_MSG(em < 0.02, "the modal integrator against the implicit: %g of the swing", em);

    /* 6: the host's ROAD routine instead of the file (ISWTCH hundreds digit 2) */
    {
        static run hr;
        host_road_state.road = rotyre_road_new();
        CHECK(host_road_state.road && rotyre_road_load(host_road_state.road, road_sine) == 0);
        H.road = (void (*)(void))host_road;
        H.chrdst = "host sine";
        host_opts oh = {202, 1, 0, 0, 0.0, tir_file, "host sine", N_OUT};
        CHECK(host_run(&H, 7, &oh, &hr) == 0);
        H.road = NULL, H.chrdst = NULL;
        const int same = !memcmp(hr.Fz, b_clean.Fz, sizeof hr.Fz) && !memcmp(hr.Fx, b_clean.Fx, sizeof hr.Fx);
        fprintf(stderr, "6. host ROAD routine (ISWTCH 202): %ld calls, %ld failed; against the file road: %s\n",
                host_road_state.calls, host_road_state.failed, same ? "bit-identical" : "DIFFERENT");
        CHECK(same && host_road_state.calls > N_OUT && host_road_state.failed == 0);
        rotyre_road_free(host_road_state.road);
    }

    /* 4: 1 mm low on a flat road: an equilibrium start */
    host_opts od = {102, 1, 0, 0, -1e-3, tir_file, "flat", 51};
    CHECK(host_run(&H, 5, &od, &d) == 0);
    double drift = 0;
    for (int k = 0; k < od.nout; ++k) drift = fmax(drift, fabs(d.Fz[k] - d.Fz[0]) + fabs(d.Fx[k] - d.Fx[0]));
    fprintf(stderr, "4. 1 mm low: Fz %.2f N (%.1f N/mm above the steady load), drift over 50 ms %.3g N\n", d.Fz[0],
            (d.Fz[0] - fz0) / 1.0, drift);
    CHECK_MSG(d.Fz[0] - fz0 > 50.0, "Fz %g N 1 mm low, %g N at the operating point", d.Fz[0], fz0);
    CHECK_MSG(drift < 1e-3, "forces drift by %g N from an equilibrium start", drift);

    rotyre_linear_free(m);
    rotyre_tyre_free(tyre);
    CHECK_DONE();
}
