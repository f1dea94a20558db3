/*
 * Validated tyre parameters, read from a TeimOrbit .tir property file (SI inside).
 * The file format is documented in docs/tir-format.md; every key listed there maps to one
 * field here. Plies stay addressable (rt_ply) even though the model accumulates them into
 * shell stiffnesses per zone (laminate.h).
 */
#ifndef RT_TYRE_PARAMS_H
#define RT_TYRE_PARAMS_H

#include <stddef.h>

#include "rt_error.h"

typedef enum rt_zone {
    RT_ZONE_BEAD = 0,
    RT_ZONE_SIDEWALL,
    RT_ZONE_SHOULDER,
    RT_ZONE_CROWN,
    RT_NZONES
} rt_zone;

extern const char *const RT_ZONE_NAMES[RT_NZONES];

#define RT_MAX_PLIES 16
/** Most Maxwell branches of the rubber matrix ([DAMPING] RUBBER_RELAXATION_TIME_1..3). */
#define RT_MAX_MAXWELL 3

/** One cord-reinforced layer. */
typedef struct rt_ply {
    char name[32];
    unsigned zone_mask;           /* bit z set: the ply is present in zone z */
    double cord_modulus;          /* tension modulus of the cord material [Pa] */
    double cord_compression_ratio;/* cord modulus in compression / in tension [-] */
    double cord_volume_fraction;  /* [-] */
    double cord_angle;            /* cord direction from the circumferential direction [rad] */
    double thickness;             /* ply thickness, cords + matrix [m] */
    double cord_density;          /* [kg/m^3] */
} rt_ply;

/** Rubber outside the plies, per zone (inner liner, sidewall rubber, undertread). */
typedef struct rt_zone_rubber {
    double inner_thickness;       /* inside the plies [m] */
    double outer_thickness;       /* outside the plies [m] */
} rt_zone_rubber;

typedef enum rt_model_kind { RT_MODEL_SHELL = 0, RT_MODEL_LINEAR = 1, RT_MODEL_FAST = 2 } rt_model_kind;

/* Where an STI host's tyre gets its road: the file in CHRDST or the host's ROAD routine. */
typedef enum rt_road_source { RT_ROAD_SOURCE_FILE = 0, RT_ROAD_SOURCE_HOST = 1 } rt_road_source;

typedef struct rt_tyre_params {
    char source[512];             /* file the parameters came from */
    rt_model_kind model;
    int use_mode;
    rt_road_source road_source;   /* [MODEL] ROAD_SOURCE (read by sti/) */

    /* [DIMENSION] */
    double unloaded_radius;       /* tread surface, inflated, unloaded [m] */
    double width;                 /* nominal section width [m] */
    double aspect_ratio;          /* [-] */
    double rim_radius;            /* bead seat radius [m] */
    double rim_width;             /* [m] */

    /* [OPERATING_CONDITIONS], [VERTICAL] */
    double inflation_pressure;    /* [Pa] */
    double gas_polytropic_index;  /* p V^n constant for the gas law (1.4 adiabatic, 1 isothermal) [-] */
    double ambient_pressure;      /* outside the tyre [Pa]: INFLPRES is gauge, the gas law's p absolute */
    double nominal_pressure;      /* [Pa] */
    double nominal_load;          /* FNOMIN [N] */

    /* [CROSS_SECTION]: mid-surface meridian of the shell (uninflated mould shape) */
    double bead_radius;           /* radius where the shell meets the rim [m] */
    double bead_width;            /* lateral distance between the two bead points [m] */
    double bead_angle;            /* meridian tangent at the bead, from radial, outward [rad] */
    double max_width;             /* largest lateral extent of the mid-surface [m] */
    double max_width_radius;      /* radius of that point [m] */
    double belt_width;            /* lateral width of the crown arc [m] */
    double crown_radius;          /* transverse radius of the crown arc [m] */
    double tread_thickness;       /* shell mid-surface to tread surface at the crown [m] */
    double bead_zone_length;      /* meridian arc length of each bead zone [m] */
    double shoulder_zone_length;  /* meridian arc length of each shoulder zone [m] */
    double hermite_tension;       /* tangent length / chord of the sidewall curves [-] */

    /* [RUBBER] matrix and filler rubber */
    double rubber_modulus;        /* Young's modulus [Pa] */
    double rubber_poisson;        /* [-] */
    double rubber_density;        /* [kg/m^3] */

    /* [PLIES] */
    int nplies;
    rt_ply ply[RT_MAX_PLIES];
    /* [ZONES] */
    rt_zone_rubber zone[RT_NZONES];

    /* [TREAD] brush elements */
    double tread_width;           /* width of the tread (contact-capable) [m] */
    double tread_rubber_thickness;/* tread rubber above the shell (mass) [m] */
    double tread_normal_stiffness;/* per unit area [N/m^3] */
    double tread_normal_damping;  /* Hunt-Crossley coefficient: F = k s (1 + c ds/dt) [s/m] */
    double tread_shear_stiffness; /* bristle, per unit area [N/m^3] */
    double tread_shear_damping;   /* bristle, per unit area [N s/m^3] */
    double contact_smoothing;     /* penetration over which contact switches on smoothly [m] */

    /* [FRICTION] LuGre / elastoplastic bristle law */
    double mu_static, mu_sliding; /* [-] */
    double stribeck_velocity;     /* [m/s] */
    double friction_viscous;      /* viscous friction coefficient [s/m] (times normal force) */
    double slip_velocity_smoothing;/* [m/s] */

    /* [DAMPING] */
    double membrane_damping_time; /* viscoelastic: stress = A (E + tau dE/dt) [s] */
    double bending_damping_time;  /* [s] */
    double inner_friction_ratio;  /* stiffness of the hysteresis element / membrane stiffness [-] */
    /* Maxwell branches of the rubber matrix (docs/theory.md §5c): relaxation time [s] and branch
     * modulus over the rubber's relaxed modulus [-]; a branch with either 0 is absent */
    double rubber_relaxation_time[RT_MAX_MAXWELL];
    double rubber_relaxation_ratio[RT_MAX_MAXWELL];
    /* [MODEL] MEMBRANE_BENDING_COUPLING: 1, the A-B-D law (docs/theory.md §4.1: the coupling and
     * the cords' compression softening at each cord's height, at the Gauss points); 0 (default):
     * bending with D about the mid-plane, B neglected */
    int membrane_bending_coupling;
    /* [OPERATING_CONDITIONS] GAS_LAW: 1, the inflation pressure follows p V^n = const with the gas
     * mass of the inflated unloaded tyre in every job's statics and dynamics (docs/theory.md §10.2);
     * 0 (default): held at INFLPRES (static --gas-law asks for it in statics) */
    int gas_law;
    /* [CAVITY] ACOUSTICS: 1, the cavity's air as an annular duct of one slice per grid column
     * (docs/theory.md §10.3; implies GAS_LAW); SOUND_SPEED [m/s]; DAMPING_RATIO of its first
     * mode (the wall friction of the circulating flow) [-] */
    int cavity_acoustics;
    double cavity_sound_speed, cavity_damping_ratio;
    double inner_friction_strain; /* strain amplitude at which it saturates [-] */

    /* [RIM] */
    double rim_mass;              /* [kg] */
    double rim_inertia;           /* Iyy about the spin axis (rim + what rotates rigidly with it) [kg m^2] */

    /* [DISCRETISATION] */
    int nc;                       /* nodes around */
    int nl_bead, nl_sidewall, nl_shoulder, nl_crown; /* intervals per zone (bead..shoulder per side) */
    int tread_sub_c, tread_sub_l; /* brush elements per shell cell, around and across */
    double grid_phase;            /* the grid's angular origin, in slots (0..1): node i at
                                     2 pi (i + grid_phase) / nc (theory §1, §18.3) */

    /* [SOLVER] */
    double rtol;
    double atol_position;         /* [m] */
    double atol_velocity;         /* [m/s] */
    double max_step;              /* [s], 0 = unlimited */
    int max_steps;

    /* [LINEARISATION] */
    double patch_length, patch_width; /* road patch Lcp, Wcp [m] */
    int patch_nx, patch_ny;
    double fd_rel_step;           /* relative finite-difference step [-] */
    int grid_phases;              /* rolling models: averaged over this many grid phases (§18.3) */
    /* the STI plugin's linear mode (read by sti/; docs/sti.md) */
    char linear_model_file[512];  /* MODEL_FILE: a model.mat of rotyre linearise, resolved
                                     relative to the property file ("": linearise at the start) */
    double linear_load;           /* LOAD: the operating point's load [N] (0: FNOMIN) */
    double linear_speed;          /* SPEED: its speed [m/s] (< 0: the host's at the start) */
    double linear_time_step;      /* TIME_STEP: the linear integrator's internal step [s] */
    int linear_modal;             /* INTEGRATOR: 'IMPLICIT' (0, the default) or 'MODAL' (1) */

    /* [FAST]: the fast tyre's operating point and build (docs/theory.md §19) */
    double fast_load;             /* LOAD [N] (0: FNOMIN) */
    double fast_speed;            /* SPEED [m/s] (< 0: the host's at the start; 0: standing) */
    double fast_time_step;        /* TIME_STEP: its fixed step [s] */
    int fast_transport_shapes;    /* TRANSPORT_SHAPES: 1 adds the transport's closure (§19.3), 0 not,
                                     -1 (default) when rolling (a standing tyre has no transport) */
    char fast_cache_dir[512];     /* CACHE_DIR: where the STI plugin keeps the fast tyre's cache
                                     ("." by default: the host's working directory; "": none) */
} rt_tyre_params;

/**
 * Read and validate a .tir file into p. Unknown keys are appended to warnings (may be NULL).
 * Errors name file:line: KEY. On error p is left untouched.
 */
int rt_tyre_params_read(const char *path, rt_tyre_params *p, rt_buf *warnings, rt_err *e);

/** The same from text in memory (name is used in messages). */
int rt_tyre_params_parse(const char *text, size_t len, const char *name, rt_tyre_params *p, rt_buf *warnings,
                         rt_err *e);

struct rt_teim;
/** The same from an already parsed TeimOrbit document (marks keys used). */
int rt_tyre_params_from_teim(struct rt_teim *t, rt_tyre_params *p, rt_buf *warnings, rt_err *e);

/** Cross-checks between parameters (called by read; exposed for programmatic changes). */
int rt_tyre_params_check(const rt_tyre_params *p, rt_err *e);

/** Lateral node count implied by the discretisation. */
int rt_tyre_params_nl(const rt_tyre_params *p);

#endif
