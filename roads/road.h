/*
 * Road surfaces and the ground body that carries them (private interface of roads/,
 * used by core/). Knows nothing about tyres.
 *
 * Frames: the road frame is ISO (x forward, y left, z up) attached to the ground body. The
 * ground body has a pose in the world (position + rotation road->world) and velocities.
 * Heights are z(x, y, t) in the road frame (t only matters for moving surfaces, e.g. a drum).
 */
#ifndef RT_ROAD_H
#define RT_ROAD_H

#include <stdint.h>

#include "rotyre/rotyre.h"
#include "rt_error.h"
#include "rt_object.h"

/** One road-frame evaluation. */
typedef struct rt_road_sample {
    double z;            /* height [m] */
    double dzdx, dzdy;   /* gradient [-] */
    double mu;           /* friction scale [-], 1 = nominal */
    double v[3];         /* velocity of the surface material in the road frame [m/s] (drum) */
} rt_road_sample;

/**
 * Per-query-point warm-start memory (OpenCRG x/y -> u/v search). The caller owns one per
 * contact point and passes it with every query; zero-initialise it. Makes queries
 * re-entrant: the road itself is read-only during evaluation.
 */
typedef struct rt_road_hint {
    double u, v;
    long idx;
    int valid;
} rt_road_hint;

/* The same type as the public handle (include/rotyre/rotyre.h), so no casts are needed;
 * it begins with an rt_object (rotyre_last_error / rotyre_warnings). */
typedef struct rotyre_road rt_road;

/** Load a road file (.rdf TeimOrbit, .crg OpenCRG, .rgd regular grid); type by content. */
int rt_road_load(rt_road *r, const char *path);

/**
 * Height, gradient, friction and surface velocity at (x, y) in the road frame at time t.
 * hint may be NULL (no warm start). Returns ROTYRE_OK, or ROTYRE_E_INPUT when the point
 * is outside a road whose border mode says "error" (then z is NaN). Never writes to r.
 */
int rt_road_sample_at(const rt_road *r, double t, double x, double y, rt_road_hint *hint,
                      rt_road_sample *out);

/** Kinematic state of the ground body relative to the world. */
typedef struct rt_ground_state {
    double pos[3];   /* road-frame origin in world [m] */
    double R[9];     /* rotation road->world, column-major (column j = road axis j in world) */
    double vel[3];   /* velocity of the road-frame origin, world components [m/s] */
    double omega[3]; /* angular velocity, world components [rad/s] */
} rt_ground_state;

typedef enum rt_ground_mode {
    RT_GROUND_FIXED = 0,     /* identity pose, at rest */
    RT_GROUND_EXTERNAL,      /* state set from outside at each step (STI extension) */
    RT_GROUND_VERTICAL_SINE, /* z = A sin(2 pi f t + phase) */
    RT_GROUND_VERTICAL_SIGNAL, /* z(t) from a sampled signal (poster rig) */
    RT_GROUND_SEGMENT        /* from state (t0) to state1 (t1), interpolated (stepping hosts) */
} rt_ground_mode;

typedef struct rt_ground {
    rt_ground_mode mode;
    rt_ground_state state; /* EXTERNAL: the last state set; others: base pose */
    double amp, freq_hz, phase;
    int n;                 /* VERTICAL_SIGNAL: samples */
    double t0, dt;         /* uniform sampling */
    double *z;             /* owned copy */
    rt_ground_state state1; /* SEGMENT: the state at t1 (state is the one at t0) */
    double seg_t0, seg_t1;
} rt_ground;

void rt_ground_init(rt_ground *g);            /* FIXED */
void rt_ground_fini(rt_ground *g);
/** Validate (finite, R orthonormal with det +1 to 1e-6) and store; mode becomes EXTERNAL. */
int rt_ground_set_state(rt_ground *g, const rt_ground_state *s, rt_err *e);
int rt_ground_vertical_sine(rt_ground *g, double amp, double freq_hz, double phase, rt_err *e);
/** Copy a uniformly sampled vertical displacement signal; interpolation is C1 (cubic Hermite). */
int rt_ground_vertical_signal(rt_ground *g, double t0, double dt, const double *z, int n, rt_err *e);
/**
 * Motion from s0 at t0 to s1 at t1 >= t0: position and velocity by cubic Hermite, orientation
 * by the interpolated relative rotation, angular velocity linear; held outside [t0, t1].
 */
int rt_ground_set_segment(rt_ground *g, double t0, const rt_ground_state *s0, double t1, const rt_ground_state *s1,
                          rt_err *e);
/** State of the ground body at time t. */
void rt_ground_state_at(const rt_ground *g, double t, rt_ground_state *s);

/** What a tyre needs at one point near the surface, all in world components. */
typedef struct rt_contact_sample {
    double gap;       /* signed distance of p above the surface along the normal [m] (<0: inside) */
    double n[3];      /* unit outward surface normal */
    double v[3];      /* velocity of the surface material at the foot point [m/s] */
    double mu;        /* friction scale */
} rt_contact_sample;

/**
 * World-frame query: transforms p into the road frame through gs (NULL: the road's own
 * ground body at time t), samples, maps back. gap = (p_z - z) n_z in the road frame: the
 * distance to the tangent plane at the point below p (exact on planes). v is the velocity
 * of the surface material there: ground motion plus the surface's own (drum).
 */
int rt_road_contact(const rt_road *r, const rt_ground_state *gs, double t, const double p[3],
                    rt_road_hint *hint, rt_contact_sample *c);

/* ==================================================================================== */
/* Additions beyond the first contract: handle life cycle, programmatic road types,      */
/* the regular grid (also written by enveloping) and introspection. docs/roads.md.       */
/* ==================================================================================== */

/** New handle: flat road z = 0, mu = 1, fixed ground. NULL only when out of memory. */
rt_road *rt_road_new(void);
void rt_road_free(rt_road *r);

/** The ground body that carries the road (owned by the handle). */
rt_ground *rt_road_ground(rt_road *r);
const rt_ground *rt_road_ground_const(const rt_road *r);

typedef enum rt_road_kind {
    RT_ROAD_FLAT = 0,
    RT_ROAD_PLANK,
    RT_ROAD_POTHOLE,
    RT_ROAD_RAMP,
    RT_ROAD_ROOF,
    RT_ROAD_SINE,
    RT_ROAD_SINE_SWEEP,
    RT_ROAD_POLYLINE,
    RT_ROAD_GRID,
    RT_ROAD_ISO8608,
    RT_ROAD_DRUM,
    RT_ROAD_CRG,
    RT_ROAD_FUNCTION  /* heights from a caller's function (an MBS host's road routine) */
} rt_road_kind;

rt_road_kind rt_road_get_kind(const rt_road *r);
struct rt_iso8608;
/** The parameters of an ISO 8608 road (NULL for any other type). */
const struct rt_iso8608 *rt_road_iso8608_params(const rt_road *r);
/** Upper-case name as in .rdf ROAD_TYPE ("PLANK", "ISO8608", "CRG", ...). */
const char *rt_road_kind_name(rt_road_kind k);

/**
 * Placement shared by every type (.rdf [PARAMETERS] OFFSET, ROTATION_ANGLE_XY_PLANE, MU):
 * the surface is evaluated at the road point rotated by -rotation about z, then offset is
 * added to z; mu is the friction scale everywhere (obstacles may multiply it).
 */
typedef struct rt_road_placement {
    double offset;   /* [m] */
    double rotation; /* [rad], counter-clockwise seen from above */
    double mu;       /* [-], > 0 */
} rt_road_placement;

/** Set the placement of the current surface (validated: finite, mu > 0). */
int rt_road_set_placement(rt_road *r, const rt_road_placement *pl);

/*
 * 1D obstacle profiles along the travel coordinate u = x - start + y tan(direction):
 * lengths are measured along x (as in the COSIN/TeimOrbit definitions), direction is
 * the angle of the obstacle's edges to the road y axis, counter-clockwise, |direction| < 90 deg.
 */

/** Plank/cleat: rectangle, trapeze (bevels) or rounded edges. */
typedef struct rt_plank {
    double height;       /* [m], negative = depression */
    double start;        /* [m] x of the leading edge at y = 0 */
    double length;       /* [m] along x, including the bevels */
    double bevel_length; /* [m] along x; 0 = sharp rectangle; radius when rounded */
    double bevel_height; /* [m] rise of a bevel (<= |height|); = bevel_length for 45 deg */
    int rounded;         /* 1: quarter-circle corners of radius bevel_length */
    double direction;    /* [rad] */
    double mu_factor;    /* friction factor on the plank (0 <= u <= length) */
} rt_plank;

/** Pothole: a rectangular hole with vertical walls. depth > 0 goes down (see docs). */
typedef struct rt_pothole {
    double depth;     /* [m], > 0 = hole below the surface, < 0 = a bump */
    double start;     /* [m] */
    double length;    /* [m] along x */
    double width;     /* [m] lateral extent; INFINITY = across the whole road */
    double centre_y;  /* [m] lateral centre of a finite-width hole */
    double direction; /* [rad] */
} rt_pothole;

/** Ramp: rises (height > 0) or falls with slope |dz/du| from start, then stays at height. */
typedef struct rt_ramp {
    double height, start, slope, direction;
} rt_ramp;

/** Roof: triangle of the given height over [start, start + length]. */
typedef struct rt_roof {
    double height, start, length, direction;
} rt_roof;

/** Sine: z = A sin(2 pi u / wavelength + phase) for 0 <= u <= length (INFINITY: no end). */
typedef struct rt_sine {
    double amplitude, wavelength, start, length, phase, direction;
} rt_sine;

/**
 * Sine sweep over [start, start + length], amplitude linear in u.
 * LINEAR: spatial frequency linear in u; LOGARITHMIC (TeimOrbit): the wavelength shrinks
 * by the same factor every cycle, n(u) = c / (u_inf - u). Requires wavelength_end <= start.
 */
typedef struct rt_sine_sweep {
    double amp_start, amp_end, wl_start, wl_end, start, length, direction;
    int logarithmic;
} rt_sine_sweep;

/**
 * Poly-line profile: x ascending (equal neighbours allowed: a vertical step), heights of the
 * left track (y >= +track_width/2) and right track (y <= -track_width/2), linear in x and
 * linear in y between the tracks; end values held outside [x_0, x_n-1].
 */
typedef struct rt_polyline {
    int n;
    const double *x, *z_left, *z_right;
    double track_width; /* [m] >= 0 */
} rt_polyline;

/** ISO 8608 random road (synthesised with FFTW, stored as a regular grid). */
typedef enum rt_iso_mode { RT_ISO_TWO_TRACK = 0, RT_ISO_GRID } rt_iso_mode;
typedef enum rt_iso_coherence { RT_COH_AMMON = 0, RT_COH_NONE, RT_COH_FULL } rt_iso_coherence;

typedef struct rt_iso8608 {
    char road_class;      /* 'A'..'H' (class mean of G_d(n0)); ignored if gd_n0 > 0 */
    double gd_n0;         /* [m^3] G_d at n0 = 0.1 cycles/m; 0 = from the class */
    double waviness;      /* w, G_d(n) = G_d(n0) (n/n0)^-w; 2 for classification */
    uint64_t seed;
    double start, length; /* [m] profile over [start, start + length] */
    double dx;            /* [m] longitudinal spacing */
    double n_min, n_max;  /* [cycles/m] synthesised band; n_max <= 1/(2 dx) */
    double fade;          /* [m] raised-cosine fade-in/out length, 0 = none */
    rt_iso_mode mode;
    /* two tracks */
    double track_width;   /* [m] distance b between the tracks (y = +-b/2) */
    rt_iso_coherence coherence;
    double coh_omega_p, coh_p, coh_a, coh_w; /* Ammon-type: [1 + (Om b^a / Om_p)^w]^-p */
    /* 3D grid */
    double width, dy;     /* [m] grid across y in [-width/2, width/2] */
    double lateral_period;/* [m] lateral FFT period, >= 2 width (0 = max(2 width, 8 m)) */
} rt_iso8608;

/** Defaults for a road class: G_d from the class, w = 2, dx 0.05 m, 0.01-10 cycles/m, ... */
void rt_iso8608_defaults(rt_iso8608 *p, char road_class);
/** Class mean G_d(n0) [m^3] for 'A'..'H', or 0. */
double rt_iso8608_class_gd(char road_class);
/** Ammon coherence presets (omega_p [rad/m], p) for a class (F-H take E's values). */
void rt_iso8608_class_coherence(char road_class, double *omega_p, double *p);
/** The displacement PSD G_d(n) = G_d(n0) (n / n0)^-w [m^3], n0 = 0.1 cycles/m (one-sided). */
double rt_iso8608_gd(const rt_iso8608 *p, double n);
/** The model's magnitude-squared coherence of the two tracks at n [cycles/m]. */
double rt_iso8608_track_coherence(const rt_iso8608 *p, double n);

/** Drum: cylinder with its axis along y, top (outer) or bottom (inner) at z = 0. */
typedef struct rt_drum {
    double radius;        /* [m] > 0 */
    int inner;            /* 0: tyre on the outside (convex); 1: inside the drum (concave) */
    double centre_x;      /* [m] x of the drum axis */
    int n_cleats;
    rt_plank cleat;       /* cleat profile in arc length (start, mu_factor, direction used) */
    double cleat_angle;   /* [rad] drum angle of the first cleat's leading edge at t = 0,
                             measured from the top (bottom) towards +x */
    double speed;         /* [m/s] surface speed (material at the contact moves to -x) */
    double accel_time;    /* [s] linear ramp 0 -> speed over [0, accel_time]; 0 = none */
    int n_tv;             /* > 0: speed from the table instead (piecewise linear) */
    const double *tv_t, *tv_v;
} rt_drum;

int rt_road_set_flat(rt_road *r);
int rt_road_set_plank(rt_road *r, const rt_plank *p);
int rt_road_set_pothole(rt_road *r, const rt_pothole *p);
int rt_road_set_ramp(rt_road *r, const rt_ramp *p);
int rt_road_set_roof(rt_road *r, const rt_roof *p);
int rt_road_set_sine(rt_road *r, const rt_sine *p);
int rt_road_set_sine_sweep(rt_road *r, const rt_sine_sweep *p);
int rt_road_set_polyline(rt_road *r, const rt_polyline *p); /* copies the arrays */
int rt_road_set_iso8608(rt_road *r, const rt_iso8608 *p);   /* synthesises the road */
int rt_road_set_drum(rt_road *r, const rt_drum *p);          /* copies the table */

/**
 * Heights from a function of the caller (road_function.c). fn returns 1 with z, grad and mu
 * set, 0 with z (and mu) only: the gradient is then the central difference with step
 * gradient_step [m] (> 0; 4 more calls), or < 0: the road is undefined at (x, y). mu is
 * preset to 1 and grad to 0 before each call. The caller keeps its own record of why a call
 * failed (user), the road reports only that it did.
 */
typedef rotyre_road_height_fn rt_road_height_fn; /* include/rotyre/rotyre.h */
int rt_road_set_function(rt_road *r, rt_road_height_fn fn, void *user, double gradient_step);
/** Every set_* validates, replaces the surface only on success and resets the placement. */

/**
 * Regular height grid: z[iy * nx + ix] at (x0 + ix dx, y0 + iy dy); bilinear inside,
 * border values held outside (gradient 0 across the held direction).
 */
typedef struct rt_grid {
    int nx, ny;           /* >= 2 each */
    double x0, y0, dx, dy;
    double inv_dx, inv_dy;/* precomputed by rt_grid_new */
    double mu;            /* friction scale of the whole grid */
    double *z;            /* nx * ny heights [m], owned */
} rt_grid;

/** Allocate a grid (heights 0). */
int rt_grid_new(int nx, int ny, double x0, double y0, double dx, double dy, rt_grid **out, rt_err *e);
void rt_grid_free(rt_grid *g);
/** Bilinear height and gradient; no allocation, no branches beyond border clamping. */
void rt_grid_eval(const rt_grid *g, double x, double y, double *z, double *dzdx, double *dzdy);
/** Read a .rgd file (docs/roads.md). Errors name file and line. */
int rt_grid_read(const char *path, rt_grid **out, rt_err *e);
/** Write a .rgd file; binary = 1 stores the heights as little-endian float64. */
int rt_grid_write(const rt_grid *g, const char *path, int binary, rt_err *e);
/** The same from plain arrays (what enveloping produces). */
int rt_grid_write_arrays(const char *path, int nx, int ny, double x0, double y0, double dx, double dy,
                         const double *z, int binary, rt_err *e);
/** Validate g (sizes, spacing, finite heights) and make it the surface; takes ownership. */
int rt_road_set_grid(rt_road *r, rt_grid *g);
/** The grid behind a GRID or ISO8608 road, else NULL. */
const rt_grid *rt_road_grid(const rt_road *r);

/** CRG access (E_UNSUPPORTED for other types): (u, v) -> (x, y, z) and (x, y) -> (u, v). */
int rt_road_eval_uv(const rt_road *r, double u, double v, double *x, double *y, double *z);
int rt_road_xy_to_uv(const rt_road *r, double x, double y, rt_road_hint *hint, double *u, double *v);

/** Describe the road as one JSON object / as aligned text lines for people. */
int rt_road_describe(const rt_road *r, int json, rt_buf *out);

#endif
