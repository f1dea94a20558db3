/* Private to roads/: the road handle, the surface it holds and the per-type builders. */
#ifndef RT_ROAD_INTERNAL_H
#define RT_ROAD_INTERNAL_H

#include "crg.h"
#include "road.h"

#define RT_PATH_LEN 1024

/*
 * One surface: the type's parameters plus the placement. A load or set_* builds a new
 * rt_surface completely and only then swaps it into the handle, so an error never loses
 * the previous road.
 */
typedef struct rt_surface {
    rt_road_kind kind;
    rt_road_placement pl;
    double crot, srot;   /* cos/sin of pl.rotation */

    union {
        rt_plank plank;
        rt_pothole pothole;
        rt_ramp ramp;
        rt_roof roof;
        rt_sine sine;
        rt_sine_sweep sweep;
    } p;
    double tan_dir;      /* tan(direction) of the 1D profile types */

    /* sine sweep, precomputed: n(u) = n0 + dndu u (linear), n(u) = c / (u_inf - u) (log) */
    double sw_n0, sw_dndu, sw_uinf, sw_c;

    /* poly-line (owned copies) */
    int poly_n;
    double *poly_x, *poly_zl, *poly_zr;
    double poly_w;

    /* GRID and ISO8608 (owned) */
    rt_grid *grid;
    rt_iso8608 iso;
    double iso_rms[2];   /* rms height of track 1 / 2 (or of the whole grid) [m] */

    /* drum (owned speed table and its running integral) */
    rt_drum drum;
    double *drum_t, *drum_v, *drum_s;

    /* CRG (owned) */
    rt_crg *crg;

    /* FUNCTION (not owned: the caller's function and its data) */
    rt_road_height_fn fn;
    void *fn_user;
    double fn_step;     /* central-difference step for a height-only function [m] */

    char source[RT_PATH_LEN]; /* file the surface came from ("" when set in code) */
    char data_file[RT_PATH_LEN]; /* grid/CRG data file referenced by an .rdf */
} rt_surface;

struct rotyre_road {
    rt_object obj;       /* must be first: rotyre_last_error()/rotyre_warnings() */
    rt_surface s;
    rt_ground ground;
    rt_road_hint api_hint; /* warm start for rotyre_road_eval (one thread per handle) */
};

/* ---- surface life cycle (road.c) ---- */
void rt_surf_init(rt_surface *s);  /* FLAT, placement {0, 0, 1} */
void rt_surf_free(rt_surface *s);  /* frees owned data, leaves a FLAT surface */
int rt_surf_set_placement(rt_surface *s, const rt_road_placement *pl, rt_err *e);
/** Move *s into the road (the old surface is freed); *s is left FLAT. */
void rt_road_install(rt_road *r, rt_surface *s);
/** Evaluate a surface in its own (unplaced) frame. */
int rt_surf_eval_local(const rt_surface *s, double t, double x, double y, rt_road_hint *h, rt_road_sample *o);

/* ---- builders: validate the parameters and fill s (which is FLAT on entry) ---- */
int rt_surf_plank(rt_surface *s, const rt_plank *p, rt_err *e);
int rt_surf_pothole(rt_surface *s, const rt_pothole *p, rt_err *e);
int rt_surf_ramp(rt_surface *s, const rt_ramp *p, rt_err *e);
int rt_surf_roof(rt_surface *s, const rt_roof *p, rt_err *e);
int rt_surf_sine(rt_surface *s, const rt_sine *p, rt_err *e);
int rt_surf_sine_sweep(rt_surface *s, const rt_sine_sweep *p, rt_err *e);
int rt_surf_polyline(rt_surface *s, const rt_polyline *p, rt_err *e);
int rt_surf_iso8608(rt_surface *s, const rt_iso8608 *p, rt_err *e);
int rt_surf_drum(rt_surface *s, const rt_drum *p, rt_err *e);
int rt_surf_grid(rt_surface *s, rt_grid *g, rt_err *e); /* takes g (freed on error) */
int rt_surf_function(rt_surface *s, rt_road_height_fn fn, void *user, double gradient_step, rt_err *e);

/* ---- evaluators in the type's own frame (u along travel, see road.h) ---- */
void rt_plank_profile(const rt_plank *p, double u, double *z, double *dzdu);
int rt_plank_check(const rt_plank *p, const char *what, rt_err *e);
void rt_pothole_eval(const rt_surface *s, double x, double y, rt_road_sample *o);
void rt_ramp_eval(const rt_surface *s, double x, double y, rt_road_sample *o);
void rt_roof_eval(const rt_surface *s, double x, double y, rt_road_sample *o);
void rt_plank_eval(const rt_surface *s, double x, double y, rt_road_sample *o);
void rt_sine_eval(const rt_surface *s, double x, double y, rt_road_sample *o);
void rt_sweep_eval(const rt_surface *s, double x, double y, rt_road_sample *o);
void rt_poly_eval(const rt_surface *s, double x, double y, rt_road_hint *h, rt_road_sample *o);
int rt_drum_eval(const rt_surface *s, double t, double x, double y, rt_road_sample *o);
int rt_function_eval(const rt_surface *s, double t, double x, double y, rt_road_sample *o);
/** Travelled drum surface arc S(t) and the surface speed v(t). */
void rt_drum_travel(const rt_surface *s, double t, double *arc, double *speed);

/* ---- ISO 8608 synthesis (road_iso8608.c): a new grid, track rms heights ---- */
int rt_iso8608_synth(const rt_iso8608 *p, rt_grid **out, double rms[2], rt_err *e);
int rt_iso8608_check(const rt_iso8608 *p, rt_err *e);

/* ---- files ---- */
/** Load a TeimOrbit .rdf into s; unknown keys/blocks append warnings to w. */
int rt_rdf_load(const char *path, rt_surface *s, rt_buf *w, rt_err *e);

#endif
