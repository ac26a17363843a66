/* SPDX-License-Identifier: GPL-3.0-or-later
 * params: plain parameter structs of the model. Filled by io/tape.c (or tests), read by core.
 * Nothing here knows about files or libconfuse. Units: lengths in l_min, energies in k_BT. */
#ifndef TS_CORE_PARAMS_H
#define TS_CORE_PARAMS_H

#include <stdbool.h>
#include <stdint.h>

/* Vertex type bits, as in the field's simulator (reference-model.md §2.1). */
enum {
    TS_TYPE_BONDING = 1,
    TS_TYPE_ACTIVE = 2,
    TS_TYPE_ADHESIVE = 4,
    TS_TYPE_ANISOTROPIC = 8,
    TS_TYPE_VICSEK = 32,
    TS_TYPE_BARE = TS_TYPE_ADHESIVE,                       /* 4 */
    TS_TYPE_CMC = 1 | 2 | 4 | 8 | 32                       /* 47 */
};

/* Discrete curvature scheme (tape key curvature_scheme; docs/physics.md "Curvature schemes"). All feed
 * the same bending energy (kappa/2)(C1 + C2 - c0)^2 A_i. */
typedef enum {
    TS_SCHEME_COTAN = 0,       /* REF: cotangent curvature vector, circumcentric dual area (default) */
    TS_SCHEME_COTAN_MIXED = 1, /* cotangent curvature vector, mixed Voronoi area (Meyer et al. 2003) */
    TS_SCHEME_JULICHER = 2     /* Juelicher: mean curvature on edges (dihedral angles), barycentric area */
} ts_scheme;
#define TS_SCHEME_LAST TS_SCHEME_JULICHER

/* Adhesion geometry (tape key type_of_adhesion_model). */
typedef enum {
    TS_ADH_NONE = 0,
    TS_ADH_STEP = 1,      /* flat substrate, step potential */
    TS_ADH_PARABOLIC = 2, /* flat substrate, parabolic well (FIX: a true potential) */
    TS_ADH_SPHERE = 3,    /* spherical substrate, step potential */
    TS_ADH_CYLINDER = 4   /* cylindrical substrate (axis along y), step potential */
} ts_adhesion_model;

/* Force models (reference-model.md §8; src/core/force.c, docs/physics-forces.md). Chosen per species. */
typedef enum {
    TS_FORCE_NORMAL = 0,
    TS_FORCE_NONACTIVE_FRACTION = 1,
    TS_FORCE_PROPORTIONAL = 2,
    TS_FORCE_DISABLING = 3,
    TS_FORCE_VICSEK = 16,
    TS_FORCE_VICSEK_INVERSE = 17
} ts_force_model;

#define TS_MAX_SPECIES 8
#define TS_MAX_CONVERSIONS 4

/* Mid-run conversion (paper Fig. 8 protocol): at the start of outer iteration at_iteration, a random
 * fraction of the vertices of species from (chosen with the run's generator) become species to. */
typedef struct ts_conversion {
    int from, to;
    double fraction;   /* in [0, 1]; the number converted is round(fraction * count(from)) */
    long at_iteration; /* outer iteration index (0 = the first, counting inititer iterations) */
} ts_conversion;

/* Which vertices inhibit a neighbour's force in force_model 2 and 3 (ts_species.inhibitor). */
typedef enum {
    TS_INHIBITOR_BY_C0 = 0, /* REF default: a vertex with c0 < -1e-15 (a concave CMC) inhibits */
    TS_INHIBITOR_YES = 1,   /* every vertex of this species inhibits, whatever its c0 */
    TS_INHIBITOR_NO = 2     /* no vertex of this species inhibits, whatever its c0 */
} ts_inhibitor_rule;

/* Binding between neighbouring vertices (p.bond_model; reference-model.md §4.2, docs/physics-forces.md).
 * 0 and 1 are the reference's bond_model values with unchanged meaning. */
typedef enum {
    TS_BOND_UNIVERSAL = 0,         /* REF: both ends bonding: -(w_a + w_b)/2 */
    TS_BOND_EXCLUSIVE_TYPE = 1,    /* REF: a bonding and type_a == type_b (all bits): -(w_a + w_b)/2 */
    TS_BOND_EXCLUSIVE_SPECIES = 2, /* both ends bonding and species_a == species_b: -(w_a + w_b)/2 */
    TS_BOND_TABLE = 3              /* -(bind_table[s_a][s_b] + bind_table[s_b][s_a])/2, type bits ignored */
} ts_bond_model;

/* One kind of vertex. Species 0 is always the bare membrane. */
typedef struct ts_species {
    char name[32];
    uint8_t type;          /* TS_TYPE_* bits */
    double c0;             /* spontaneous curvature C0 (preferred C1+C2) */
    double w;              /* binding strength */
    double f;              /* active force magnitude (>0 pushes outwards) */
    double kappa;          /* bending modulus */
    double kappa2;         /* excess Gaussian modulus */
    double adhesion;       /* adhesion energy ad_w */
    int force_model;       /* ts_force_model */
    double vicsek_strength;
    double vicsek_radius;  /* hops */
    int inhibitor;         /* ts_inhibitor_rule: does this species inhibit its neighbours' force (models 2, 3) */
} ts_species;

typedef struct ts_params {
    /* mesh and moves */
    int nshell;               /* N = 5 nshell^2 + 2 */
    double dmax;              /* maximal bond length (not squared) */
    double dmin_interspecies; /* accepted, unused (no polymers) */
    double stepsize;          /* maximal displacement of a vertex move */
    ts_scheme scheme;
    int curvature_model;      /* 0 mean only, 1 Gaussian for anisotropic CMC, 2 K for all (energy anisotropic) */
    bool prevent_obtuse;      /* reject vertex moves and flips that would make a right or obtuse triangle */

    /* membrane defaults (bare vertices) */
    double kappa;             /* xk0 */
    double kappa2;            /* xk2, given to CMC only */

    /* CMC population (legacy single-species keys) */
    int ncmc;                 /* number_of_vertices_with_c0 */
    double c0, w, f;
    int force_model;
    double vicsek_strength, vicsek_radius;
    int bond_model;           /* ts_bond_model; 0: mean w of bonding pairs; 1: requires identical type */

    /* species table: filled from the legacy keys when nspecies == 0 at vesicle creation */
    int nspecies;
    ts_species species[TS_MAX_SPECIES];
    int species_count[TS_MAX_SPECIES]; /* vertices of each species at creation (species 0: the rest) */
    /* binding strengths between species for bond_model TS_BOND_TABLE (> 0 attracts; bond energy -w_ab) */
    double bind_table[TS_MAX_SPECIES][TS_MAX_SPECIES];

    /* mid-run conversions, applied by the run loop */
    int nconversions;
    ts_conversion conversion[TS_MAX_CONVERSIONS];

    /* pressure and constraints */
    bool pressure_on;         /* pswitch */
    double pressure;          /* p_in - p_out */
    int constvol;             /* 0 off, 2 tolerance */
    double constvolprecision; /* accepted, unused (mode 1 refused) */
    int constarea;            /* 0 off, 2 tolerance */
    bool stretch_on;          /* stretchswitch */
    double xkA0;              /* stretching modulus */

    /* adhesion */
    int adhesion_model;       /* ts_adhesion_model */
    bool adhesion_on;         /* adhesion_switch: energy, hard floor and z fixed in centring */
    double adhesion_cutoff;   /* dz */
    double adhesion_strength; /* ad_w given to every vertex */
    double adhesion_radius;   /* r for sphere/cylinder */
    double z_adhesion;        /* substrate height z0 */

    bool allow_xy_movement;   /* 1 = never recentre */
    bool force_balance_z;     /* force_balance_along_z_axis (issue 4) */

    /* run control (read by the run loop in app/, not by the core) */
    long mcsweeps;
    long inititer;
    long iterations;
    bool quiet;
    uint64_t seed;            /* random_seed; 0 = from the clock (resolved before the run starts) */
    int spherical_harmonics_coefficients; /* accepted, unused */
    int nxmax, nymax, nzmax;  /* accepted, unused: the spatial hash has no box */
} ts_params;

/* Fill p with the defaults documented in docs/tape.md (the reference's code defaults, adhesion off). */
void ts_params_defaults(ts_params *p);

/* Set species 0, the bare membrane, from the tape's global keys (xk0, adhesion_strength). */
void ts_params_bare_species(ts_params *p);

/* Derive p->species[] from the legacy single-species keys: species 0 bare, species 1 CMC. */
void ts_params_legacy_species(ts_params *p);

/* Check the species, force and binding parameters the core relies on (nspecies in [1, TS_MAX_SPECIES],
 * known force models, inhibitor rules and bond model, finite values within +-TS_PARAM_MAX, bending
 * moduli not negative, symmetric binding table). Returns
 * NULL if they are usable, else a static description of the first problem; *species (if not NULL) is
 * set to the offending species index, or -1 for a global parameter. A p with nspecies == 0 is checked
 * after ts_params_legacy_species on a copy. */
const char *ts_params_check_species(const ts_params *p, int *species);

/* Largest magnitude accepted for a physical parameter: beyond it, products of two parameters (an energy
 * of κ and c0², a work of F and a displacement) overflow or swamp every other term (issue 19). */
#define TS_PARAM_MAX 1e50
#define TS_PARAM_MAX_TEXT "1e50"

/* The global (non-species) physical parameters: each finite and within +-TS_PARAM_MAX, xk0 and xkA0
 * not negative, 1 < dmax <= 10, 0 < stepsize <= 1. Returns NULL, or the tape key of the first value
 * that fails. */
const char *ts_params_check_globals(const ts_params *p);

#endif
