/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_keys: the key table. Every global key of a tape (name, value type, the ts_params field it
 * fills, its kind and its range rule) in one X-macro list in the order of docs/tape.md, and likewise
 * the keys of the `species` and `convert` sections. Lookup by name, the names of other trisurf-ng
 * versions, and storing a checked value into ts_params. */
#ifndef TS_IO_TAPE_KEYS_H
#define TS_IO_TAPE_KEYS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "params.h"

typedef enum { VT_INT, VT_FLOAT, VT_BOOL, VT_STR, VT_LIST /* list of strings */ } value_type;
typedef enum { ST_NONE, ST_INT, ST_LONG, ST_DOUBLE, ST_BOOL, ST_U64 } store_type;
typedef enum {
    KIND_MODEL,        /* acted on */
    KIND_LEGACY,       /* multiprocessing & co: accepted, one note, ignored */
    KIND_OUT_OF_SCOPE, /* the switch or count of a feature not simulated: refused if it switches it on */
    KIND_IGNORED       /* accepted, never acted on: named in one note per reason (the `text` field) */
} key_kind;
typedef enum {
    R_ANY,   /* anything (floats: finite) */
    R_GE,    /* v >= lo */
    R_GT,    /* v > lo */
    R_GE_LE, /* lo <= v <= hi */
    R_GT_LE, /* lo < v <= hi */
    R_SET,   /* integer v in 0..31 with bit v of set */
    R_ZERO,  /* must be 0: any other value switches on a feature that is not simulated */
    R_OFF    /* a count or radius: >= 0, and > 0 switches on a feature that is not simulated */
} range_rule;

struct key_spec {
    const char *name;
    value_type type;
    store_type store;
    size_t offset;
    key_kind kind;
    range_rule rule;
    double lo, hi;
    uint32_t set;
    const char *text; /* R_ZERO, R_OFF: the feature, "<what> is/are", completed by "not supported";
                         KIND_IGNORED: why the key is ignored, the parenthesis of its note */
};

/* The store type is derived from the field's declared type, so a change of params.h either still
 * fits or fails to compile. */
#define FIELD(f)                                                                                   \
    _Generic(((ts_params *)0)->f, int: ST_INT, long: ST_LONG, double: ST_DOUBLE, bool: ST_BOOL,   \
             uint64_t: ST_U64),                                                                    \
        offsetof(ts_params, f)
#define NOFIELD ST_NONE, 0
/* The reasons of the KIND_IGNORED notes; keys with the same reason share one note. */
#define WHY_NOT_SIMULATED "polymers, filaments, a nucleus and plane confinement are not simulated"
#define WHY_NO_BOX "the self-avoidance hash has no box"
#define BIT(n) (UINT32_C(1) << (n))

/* X(id, name, value type, field, kind, rule, lo, hi, set, text); order = docs/tape.md. */
// clang-format off
#define TAPE_KEYS(X)                                                                               \
    X(K_NSHELL, "nshell", VT_INT, FIELD(nshell), KIND_MODEL, R_GE_LE, 1, 1000, 0, NULL)            \
    X(K_DMAX, "dmax", VT_FLOAT, FIELD(dmax), KIND_MODEL, R_GT_LE, 1, 10, 0, NULL)                  \
    X(K_DMIN, "dmin_interspecies", VT_FLOAT, FIELD(dmin_interspecies), KIND_IGNORED, R_ANY, 0, 0,  \
      0, WHY_NOT_SIMULATED)                                                                        \
    X(K_XK0, "xk0", VT_FLOAT, FIELD(kappa), KIND_MODEL, R_GE, 0, 0, 0, NULL)                       \
    X(K_XK2, "xk2", VT_FLOAT, FIELD(kappa2), KIND_MODEL, R_ANY, 0, 0, 0, NULL)                     \
    X(K_STEPSIZE, "stepsize", VT_FLOAT, FIELD(stepsize), KIND_MODEL, R_GT_LE, 0, 1, 0, NULL)       \
    X(K_PSWITCH, "pswitch", VT_INT, FIELD(pressure_on), KIND_MODEL, R_SET, 0, 0, BIT(0) | BIT(1),  \
      NULL)                                                                                        \
    X(K_PRESSURE, "pressure", VT_FLOAT, FIELD(pressure), KIND_MODEL, R_ANY, 0, 0, 0, NULL)         \
    X(K_CONSTVOL, "constvolswitch", VT_INT, FIELD(constvol), KIND_MODEL, R_SET, 0, 0,              \
      BIT(0) | BIT(2), NULL)                                                                       \
    X(K_CONSTVOLPREC, "constvolprecision", VT_FLOAT, FIELD(constvolprecision), KIND_IGNORED,      \
      R_ANY, 0, 0, 0, "it is the tolerance of constvolswitch = 1, which is not supported")         \
    X(K_CONSTAREA, "constareaswitch", VT_INT, FIELD(constarea), KIND_MODEL, R_SET, 0, 0,           \
      BIT(0) | BIT(2), NULL)                                                                       \
    X(K_STRETCH, "stretchswitch", VT_INT, FIELD(stretch_on), KIND_MODEL, R_SET, 0, 0,              \
      BIT(0) | BIT(1), NULL)                                                                       \
    X(K_XKA0, "xkA0", VT_FLOAT, FIELD(xkA0), KIND_MODEL, R_GE, 0, 0, 0, NULL)                      \
    X(K_NCMC, "number_of_vertices_with_c0", VT_INT, FIELD(ncmc), KIND_MODEL, R_GE, 0, 0, 0, NULL)  \
    X(K_C0, "c0", VT_FLOAT, FIELD(c0), KIND_MODEL, R_ANY, 0, 0, 0, NULL)                           \
    X(K_W, "w", VT_FLOAT, FIELD(w), KIND_MODEL, R_ANY, 0, 0, 0, NULL)                              \
    X(K_F, "F", VT_FLOAT, FIELD(f), KIND_MODEL, R_ANY, 0, 0, 0, NULL)                              \
    X(K_BOND, "bond_model", VT_INT, FIELD(bond_model), KIND_MODEL, R_SET, 0, 0,                    \
      BIT(0) | BIT(1) | BIT(2) | BIT(3), NULL)                                                     \
    X(K_BINDING, "binding", VT_STR, NOFIELD, KIND_MODEL, R_ANY, 0, 0, 0, NULL)                     \
    X(K_BTABLE, "binding_table", VT_LIST, NOFIELD, KIND_MODEL, R_ANY, 0, 0, 0, NULL)               \
    X(K_CURV, "curvature_model", VT_INT, FIELD(curvature_model), KIND_MODEL, R_SET, 0, 0,          \
      BIT(0) | BIT(1) | BIT(2), NULL)                                                              \
    X(K_SCHEME, "curvature_scheme", VT_STR, NOFIELD, KIND_MODEL, R_ANY, 0, 0, 0, NULL)            \
    X(K_OBTUSE, "prevent_obtuse", VT_INT, FIELD(prevent_obtuse), KIND_MODEL, R_SET, 0, 0,           \
      BIT(0) | BIT(1), NULL)                                                                       \
    X(K_FORCE, "force_model", VT_INT, FIELD(force_model), KIND_MODEL, R_SET, 0, 0,                 \
      BIT(0) | BIT(1) | BIT(2) | BIT(3) | BIT(16) | BIT(17), NULL)                                 \
    X(K_VSTR, "vicsek_strength", VT_FLOAT, FIELD(vicsek_strength), KIND_MODEL, R_ANY, 0, 0, 0,     \
      NULL)                                                                                        \
    X(K_VRAD, "vicsek_radius", VT_FLOAT, FIELD(vicsek_radius), KIND_MODEL, R_GE, 0, 0, 0, NULL)    \
    X(K_ADHMODEL, "type_of_adhesion_model", VT_INT, FIELD(adhesion_model), KIND_MODEL, R_SET, 0,   \
      0, BIT(0) | BIT(1) | BIT(2) | BIT(3) | BIT(4), NULL)                                         \
    X(K_ADHSWITCH, "adhesion_switch", VT_INT, FIELD(adhesion_on), KIND_MODEL, R_SET, 0, 0,         \
      BIT(0) | BIT(1), NULL)                                                                       \
    X(K_ADHCUT, "adhesion_cuttoff", VT_FLOAT, FIELD(adhesion_cutoff), KIND_MODEL, R_GT, 0, 0, 0,   \
      NULL)                                                                                        \
    X(K_ADHCUT_ALIAS, "adhesion_cutoff", VT_FLOAT, FIELD(adhesion_cutoff), KIND_MODEL, R_GT, 0, 0, \
      0, NULL)                                                                                     \
    X(K_ADHSTR, "adhesion_strength", VT_FLOAT, FIELD(adhesion_strength), KIND_MODEL, R_ANY, 0, 0,  \
      0, NULL)                                                                                     \
    X(K_ADHRAD, "adhesion_radius", VT_FLOAT, FIELD(adhesion_radius), KIND_MODEL, R_GE, 0, 0, 0,    \
      NULL)                                                                                        \
    X(K_ZADH, "z_adhesion", VT_FLOAT, FIELD(z_adhesion), KIND_MODEL, R_ANY, 0, 0, 0, NULL)         \
    X(K_XY, "allow_xy_plane_movement", VT_INT, FIELD(allow_xy_movement), KIND_MODEL, R_SET, 0, 0,  \
      BIT(0) | BIT(1), NULL)                                                                       \
    X(K_FBZ, "force_balance_along_z_axis", VT_INT, FIELD(force_balance_z), KIND_MODEL, R_SET, 0,   \
      0, BIT(0) | BIT(1), NULL)                                                                    \
    X(K_MCSWEEPS, "mcsweeps", VT_INT, FIELD(mcsweeps), KIND_MODEL, R_GE, 1, 0, 0, NULL)            \
    X(K_INITITER, "inititer", VT_INT, FIELD(inititer), KIND_MODEL, R_GE, 0, 0, 0, NULL)            \
    X(K_ITERATIONS, "iterations", VT_INT, FIELD(iterations), KIND_MODEL, R_GE, 0, 0, 0, NULL)      \
    X(K_QUIET, "quiet", VT_BOOL, FIELD(quiet), KIND_MODEL, R_ANY, 0, 0, 0, NULL)                   \
    X(K_SEED, "random_seed", VT_INT, FIELD(seed), KIND_MODEL, R_GE, 0, 0, 0, NULL)                 \
    X(K_SH, "spherical_harmonics_coefficients", VT_INT, FIELD(spherical_harmonics_coefficients),   \
      KIND_MODEL, R_GE_LE, 0, 200, 0, NULL)                                                        \
    X(K_NXMAX, "nxmax", VT_INT, FIELD(nxmax), KIND_IGNORED, R_ANY, 0, 0, 0, WHY_NO_BOX)            \
    X(K_NYMAX, "nymax", VT_INT, FIELD(nymax), KIND_IGNORED, R_ANY, 0, 0, 0, WHY_NO_BOX)            \
    X(K_NZMAX, "nzmax", VT_INT, FIELD(nzmax), KIND_IGNORED, R_ANY, 0, 0, 0, WHY_NO_BOX)            \
    X(K_MULTIPROC, "multiprocessing", VT_STR, NOFIELD, KIND_LEGACY, R_ANY, 0, 0, 0, NULL)          \
    X(K_SMP, "smp_cores", VT_INT, NOFIELD, KIND_LEGACY, R_ANY, 0, 0, 0, NULL)                      \
    X(K_CLUSTER, "cluster_nodes", VT_INT, NOFIELD, KIND_LEGACY, R_ANY, 0, 0, 0, NULL)              \
    X(K_DISTRIB, "distributed_processes", VT_INT, NOFIELD, KIND_LEGACY, R_ANY, 0, 0, 0, NULL)      \
    X(K_NPOLY, "npoly", VT_INT, NOFIELD, KIND_OUT_OF_SCOPE, R_OFF, 0, 0, 0,                      \
      "grafted polymers are")                                                                      \
    X(K_NMONO, "nmono", VT_INT, NOFIELD, KIND_IGNORED, R_ANY, 0, 0, 0, WHY_NOT_SIMULATED)          \
    X(K_KSPRING, "k_spring", VT_FLOAT, NOFIELD, KIND_IGNORED, R_ANY, 0, 0, 0, WHY_NOT_SIMULATED)   \
    X(K_INTPOLY, "internal_poly", VT_INT, NOFIELD, KIND_IGNORED, R_ANY, 0, 0, 0,                   \
      WHY_NOT_SIMULATED)                                                                           \
    X(K_NFIL, "nfil", VT_INT, NOFIELD, KIND_OUT_OF_SCOPE, R_OFF, 0, 0, 0, "filaments are")         \
    X(K_NFONO, "nfono", VT_INT, NOFIELD, KIND_IGNORED, R_ANY, 0, 0, 0, WHY_NOT_SIMULATED)          \
    X(K_XI, "xi", VT_FLOAT, NOFIELD, KIND_IGNORED, R_ANY, 0, 0, 0, WHY_NOT_SIMULATED)              \
    X(K_RNUC, "R_nucleus", VT_FLOAT, NOFIELD, KIND_OUT_OF_SCOPE, R_OFF, 0, 0, 0, "a nucleus is")   \
    X(K_RNUCX, "R_nucleusX", VT_FLOAT, NOFIELD, KIND_OUT_OF_SCOPE, R_OFF, 0, 0, 0,                \
      "a nucleus is")                                                                              \
    X(K_RNUCY, "R_nucleusY", VT_FLOAT, NOFIELD, KIND_IGNORED, R_ANY, 0, 0, 0, WHY_NOT_SIMULATED)   \
    X(K_RNUCZ, "R_nucleusZ", VT_FLOAT, NOFIELD, KIND_IGNORED, R_ANY, 0, 0, 0, WHY_NOT_SIMULATED)   \
    X(K_PLANE, "plane_confinement_switch", VT_INT, NOFIELD, KIND_OUT_OF_SCOPE, R_ZERO, 0, 0, 0,    \
      "plane confinement is")                                                                      \
    X(K_PLANED, "plane_d", VT_FLOAT, NOFIELD, KIND_IGNORED, R_ANY, 0, 0, 0, WHY_NOT_SIMULATED)     \
    X(K_PLANEF, "plane_F", VT_FLOAT, NOFIELD, KIND_IGNORED, R_ANY, 0, 0, 0, WHY_NOT_SIMULATED)

// clang-format on

#define KEY_ID(id, ...) id,
enum key_id { TAPE_KEYS(KEY_ID) NKEYS };

/* The global keys, indexed by enum key_id, and their names (NULL-terminated). */
extern const struct key_spec tape_key[NKEYS];
extern const char *const tape_key_names[NKEYS + 1];

/* ------------------------------------------------------------------------------------------------
 * Sections: `species NAME { key = value ... }` and `convert { key = value ... }`
 * ---------------------------------------------------------------------------------------------- */

typedef enum { SEC_SPECIES, SEC_CONVERT, NSECKINDS } sec_kind;
#define IN_SP (1u << SEC_SPECIES)
#define IN_CV (1u << SEC_CONVERT)
#define FORCE_MODELS (BIT(0) | BIT(1) | BIT(2) | BIT(3) | BIT(16) | BIT(17))

/* X(id, name, value type, store, sections, rule, lo, hi, set); the rules of the keys that are also
 * global keys are those of the global keys. */
// clang-format off
#define SECTION_KEYS(X)                                                                            \
    X(S_COUNT, "count", VT_INT, ST_INT, IN_SP, R_GE, 0, 0, 0)                                      \
    X(S_FRACTION, "fraction", VT_FLOAT, ST_DOUBLE, IN_SP | IN_CV, R_GE_LE, 0, 1, 0)                \
    X(S_C0, "c0", VT_FLOAT, ST_DOUBLE, IN_SP, R_ANY, 0, 0, 0)                                      \
    X(S_W, "w", VT_FLOAT, ST_DOUBLE, IN_SP, R_ANY, 0, 0, 0)                                        \
    X(S_F, "F", VT_FLOAT, ST_DOUBLE, IN_SP, R_ANY, 0, 0, 0)                                        \
    X(S_XK0, "xk0", VT_FLOAT, ST_DOUBLE, IN_SP, R_GE, 0, 0, 0)                                     \
    X(S_XK2, "xk2", VT_FLOAT, ST_DOUBLE, IN_SP, R_ANY, 0, 0, 0)                                    \
    X(S_FORCE, "force_model", VT_INT, ST_INT, IN_SP, R_SET, 0, 0, FORCE_MODELS)                   \
    X(S_VSTR, "vicsek_strength", VT_FLOAT, ST_DOUBLE, IN_SP, R_ANY, 0, 0, 0)                       \
    X(S_VRAD, "vicsek_radius", VT_FLOAT, ST_DOUBLE, IN_SP, R_GE, 0, 0, 0)                          \
    X(S_INHIB, "inhibitor", VT_STR, ST_NONE, IN_SP, R_ANY, 0, 0, 0)                                \
    X(S_ADHSTR, "adhesion_strength", VT_FLOAT, ST_DOUBLE, IN_SP, R_ANY, 0, 0, 0)                   \
    X(S_TYPE, "type", VT_INT, ST_INT, IN_SP, R_GE_LE, 0, 255, 0)                                   \
    X(S_FROM, "from", VT_STR, ST_NONE, IN_CV, R_ANY, 0, 0, 0)                                      \
    X(S_TO, "to", VT_STR, ST_NONE, IN_CV, R_ANY, 0, 0, 0)                                          \
    X(S_AT, "at_iteration", VT_INT, ST_LONG, IN_CV, R_GE, 0, 0, 0)
// clang-format on

#define SKEY_ID(id, ...) id,
enum skey_id { SECTION_KEYS(SKEY_ID) NSKEYS };

/* The section keywords, the section keys (indexed by enum skey_id) and the sections each belongs to. */
extern const char *const tape_sec_names[NSECKINDS];
extern const struct key_spec tape_skey[NSKEYS];
extern const unsigned tape_skey_in[NSKEYS];

union value {
    long i;
    double f;
    bool b;
    const char *s; /* points to keyval.raw */
};

/* Index of the global key called name, or -1. */
int tape_find_key(const char *name);
/* Index of the section key called name among the sections of the mask (IN_SP, IN_CV), or -1. */
int tape_find_skey(const char *name, unsigned sections);
/* "species", "convert" or "species and convert": the sections a key belongs to ("no" if none). */
const char *tape_skey_sections(const char *name);
/* The section kind (sec_kind) of a section keyword, or -1. */
int tape_find_section(const char *name);
/* The key to use for a name of other trisurf-ng versions (reference-model.md §10.2), or NULL. */
const char *tape_renamed(const char *name);
/* Store a checked value of global key `key` into its ts_params field (nothing for ST_NONE). */
void tape_store(ts_params *p, int key, const union value *v);

#endif
