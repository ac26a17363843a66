/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape: tape file + -c overrides -> ts_params, with file:line diagnostics.
 *
 * Pipeline (ts_tape_load):
 *   1. read the file; parse the override items;
 *   2. build the effective text (overrides applied as the reference does, §9.3); replaced lines
 *      keep their line numbers and appended lines come after the file, so every line has an
 *      origin: a file line or "<command-line>";
 *   3. our scanner, which mirrors libconfuse 3.3's lexer and grammar for scalar options, the one
 *      list option (binding_table) and the `species NAME { }` / `convert { }` sections, walks the
 *      effective text and reports every unknown key (with a suggestion), syntax error and type
 *      error with its true line, recording where each key was last set;
 *   4. libconfuse parses the same text (from the file itself when no override applies) and is the
 *      authority for the values; its own messages are shown only if our scanner found nothing (it
 *      stops at its first error, and 3.3 miscounts lines after every comment);
 *   5. range and cross-key checks, each citing the line where the key was set;
 *   6. the species table (from the sections, or from the legacy keys), the binding mode and
 *      table, and the conversions; then the core's ts_params_check_species.
 * Overrides (-c) set global keys only and never replace a line inside a section or a list.
 * Must not: touch the core beyond params.h, leak cfg_t, keep mutable globals. */
#define _POSIX_C_SOURCE 200809L

#include "tape.h"
#include "ioerr.h"

#include <confuse.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define TS_PRINTF TS_IO_PRINTF

/* ------------------------------------------------------------------------------------------------
 * Key table
 * ---------------------------------------------------------------------------------------------- */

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

#define KEY_SPEC(id, name, type, field, kind, rule, lo, hi, set, text)                             \
    {name, type, field, kind, rule, lo, hi, set, text},
static const struct key_spec KEYS[NKEYS] = {TAPE_KEYS(KEY_SPEC)};

#define KEY_NAME(id, name, ...) name,
static const char *const KEY_NAMES[NKEYS + 1] = {TAPE_KEYS(KEY_NAME) NULL};

/* Compile-time check that each key's value type fits the field it is stored in. */
#define STORE_OF_(st, off) (st)
#define STORE_OF(...) STORE_OF_(__VA_ARGS__)
#define TYPE_FITS(vt, st)                                                                          \
    ((st) == ST_NONE || ((vt) == VT_INT && (st) != ST_DOUBLE) ||                                   \
     ((vt) == VT_FLOAT && (st) == ST_DOUBLE) || ((vt) == VT_BOOL && (st) == ST_BOOL))
#define KEY_CHECK(id, name, type, field, ...)                                                      \
    _Static_assert(TYPE_FITS(type, STORE_OF(field)), "tape key " name ": field of the wrong type");
TAPE_KEYS(KEY_CHECK)

/* Names used by other trisurf-ng versions (reference-model.md §10.2): exact-match hints. */
static const struct {
    const char *name, *use;
} RENAMED[] = {
    {"volume_switch", "constvolswitch"},
    {"area_switch", "constareaswitch"},
    {"pressure_switch", "pswitch"},
    {"adhesion_model", "type_of_adhesion_model"},
    {"adhesion_geometry", "type_of_adhesion_model"},
    {"adhesion_z", "z_adhesion"},
    {"allow_center_mass_movement", "allow_xy_plane_movement"},
    {"vicsek_model", "force_model"},
    {"seed", "random_seed"},
};

const char *const *ts_tape_keys(void)
{
    return KEY_NAMES;
}

static int find_key(const char *name)
{
    for (int k = 0; k < NKEYS; k++)
        if (strcmp(KEYS[k].name, name) == 0)
            return k;
    return -1;
}

/* ------------------------------------------------------------------------------------------------
 * Sections: `species NAME { key = value ... }` and `convert { key = value ... }`
 * ---------------------------------------------------------------------------------------------- */

typedef enum { SEC_SPECIES, SEC_CONVERT, NSECKINDS } sec_kind;
static const char *const SEC_NAMES[NSECKINDS] = {"species", "convert"};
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
#define SKEY_SPEC(id, name, type, st, in, rule, lo, hi, set)                                       \
    {name, type, st, 0, KIND_MODEL, rule, lo, hi, set, NULL},
static const struct key_spec SKEYS[NSKEYS] = {SECTION_KEYS(SKEY_SPEC)};
#define SKEY_IN(id, name, type, st, in, ...) in,
static const unsigned SKEY_SECTIONS[NSKEYS] = {SECTION_KEYS(SKEY_IN)};

static int find_skey(const char *name, unsigned sections)
{
    for (int k = 0; k < NSKEYS; k++)
        if ((SKEY_SECTIONS[k] & sections) && strcmp(SKEYS[k].name, name) == 0)
            return k;
    return -1;
}

/* "species", "convert" or "species and convert": the sections a key belongs to. */
static const char *skey_sections(const char *name)
{
    int k = find_skey(name, IN_SP | IN_CV);
    if (k < 0)
        return "no";
    unsigned in = SKEY_SECTIONS[k];
    return in == (IN_SP | IN_CV) ? "species and convert" : in == IN_CV ? "convert" : "species";
}

static int find_section(const char *name)
{
    for (int k = 0; k < NSECKINDS; k++)
        if (strcmp(SEC_NAMES[k], name) == 0)
            return k;
    return -1;
}

/* ------------------------------------------------------------------------------------------------
 * Small helpers: growable string, diagnostics
 * ---------------------------------------------------------------------------------------------- */

struct sbuf {
    char *s;
    size_t len, cap;
    bool oom;
};

static void sb_putn(struct sbuf *b, const char *s, size_t n)
{
    if (b->oom)
        return;
    if (n >= SIZE_MAX / 2 - b->len) {
        b->oom = true;
        return;
    }
    size_t need = b->len + n + 1;
    if (need > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < need)
            cap *= 2;
        char *p = realloc(b->s, cap);
        if (!p) {
            b->oom = true;
            return;
        }
        b->s = p;
        b->cap = cap;
    }
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

static void sb_puts(struct sbuf *b, const char *s)
{
    sb_putn(b, s, strlen(s));
}

static void sb_putc(struct sbuf *b, char c)
{
    sb_putn(b, &c, 1);
}

/* Make sure b->s is a (possibly empty) string. */
static char *sb_finish(struct sbuf *b)
{
    sb_putn(b, "", 0);
    if (b->oom) {
        free(b->s);
        b->s = NULL;
    }
    return b->s;
}

static char *dup_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

enum severity { SEV_NOTE, SEV_ERROR };

/* Where a diagnostic points: a line of the tape, the command line, or the tape as a whole. */
struct origin {
    int line; /* >= 1: tape line; 0: no line */
    bool cmdline;
};

struct diag {
    struct origin at;
    enum severity sev;
    int seq;
    char *msg;
};

/* One load: everything a diagnostic needs. libconfuse's error callback finds it through a hidden
 * option (see lc_context_of), so no global is needed. */
struct load {
    const char *name;
    struct diag *diags;
    size_t ndiags, cap;
    int nerrors;
    bool oom;
    /* line origins of the effective text */
    const unsigned char *cmdline_line; /* [line] != 0: the line comes from -c */
    int nlines;                        /* lines in cmdline_line (1..nlines) */
    int file_lines;                    /* lines of the file */
    bool appended;                     /* overrides appended after the file's lines */
    /* libconfuse pass */
    bool lc_report;
    int lc_errors;
};

static struct origin origin_of_line(const struct load *ld, int line)
{
    struct origin o = {line, false};
    if ((line >= 1 && line <= ld->nlines && ld->cmdline_line[line]) ||
        (line > ld->file_lines && ld->appended)) {
        o.line = 0;
        o.cmdline = true;
    }
    return o;
}

static void vdiag(struct load *ld, enum severity sev, struct origin at, const char *fmt, va_list ap)
{
    va_list aq;
    va_copy(aq, ap);
    int n = vsnprintf(NULL, 0, fmt, aq);
    va_end(aq);
    if (sev == SEV_ERROR)
        ld->nerrors++;
    if (n < 0)
        return;
    char *msg = malloc((size_t)n + 1);
    if (!msg || (ld->ndiags == ld->cap && ld->cap > SIZE_MAX / 2 / sizeof *ld->diags)) {
        free(msg);
        ld->oom = true;
        return;
    }
    vsnprintf(msg, (size_t)n + 1, fmt, ap);
    if (ld->ndiags == ld->cap) {
        size_t cap = ld->cap ? 2 * ld->cap : 16;
        struct diag *d = realloc(ld->diags, cap * sizeof *d);
        if (!d) {
            free(msg);
            ld->oom = true;
            return;
        }
        ld->diags = d;
        ld->cap = cap;
    }
    ld->diags[ld->ndiags] = (struct diag){at, sev, (int)ld->ndiags, msg};
    ld->ndiags++;
}

static TS_PRINTF(3, 4) void error_at(struct load *ld, struct origin at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vdiag(ld, SEV_ERROR, at, fmt, ap);
    va_end(ap);
}

static TS_PRINTF(3, 4) void note_at(struct load *ld, struct origin at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vdiag(ld, SEV_NOTE, at, fmt, ap);
    va_end(ap);
}

/* An error on a line of the effective text. */
static TS_PRINTF(3, 4) void error_line(struct load *ld, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vdiag(ld, SEV_ERROR, origin_of_line(ld, line), fmt, ap);
    va_end(ap);
}

static int diag_order(const void *a, const void *b)
{
    const struct diag *x = a, *y = b;
    /* command line first, then the whole-file ones, then by line; stable through seq */
    int kx = x->at.cmdline ? 0 : x->at.line == 0 ? 1 : 2;
    int ky = y->at.cmdline ? 0 : y->at.line == 0 ? 1 : 2;
    if (kx != ky)
        return kx - ky;
    if (x->at.line != y->at.line)
        return x->at.line < y->at.line ? -1 : 1;
    return x->seq - y->seq;
}

static void flush_diags(struct load *ld, FILE *err)
{
    if (ld->ndiags > 1)
        qsort(ld->diags, ld->ndiags, sizeof *ld->diags, diag_order);
    for (size_t i = 0; i < ld->ndiags; i++) {
        const struct diag *d = &ld->diags[i];
        const char *sev = d->sev == SEV_ERROR ? "error" : "note";
        if (err) {
            if (d->at.cmdline)
                fprintf(err, "<command-line>: %s: %s\n", sev, d->msg);
            else if (d->at.line > 0)
                fprintf(err, "%s:%d: %s: %s\n", ld->name, d->at.line, sev, d->msg);
            else
                fprintf(err, "%s: %s: %s\n", ld->name, sev, d->msg);
        }
        free(d->msg);
    }
    free(ld->diags);
    ld->diags = NULL;
    ld->ndiags = ld->cap = 0;
}

/* ------------------------------------------------------------------------------------------------
 * Scanner: libconfuse 3.3's lexer rules, for what a flat tape can contain.
 *   blanks; newline; `#...` and `//...` to the end of the line; `/ * ... * /`; { } ( ) = += , ;
 *   "..." with C escapes; '...' with \\ and \' ; ${VAR} (refused here: a tape must be
 *   self-contained); an unquoted word = a run of characters other than blank, newline, CR and
 *   # " ' = { } ( ) + , * ; any other character ('*', a lone '+', CR) is skipped.
 * ---------------------------------------------------------------------------------------------- */

typedef enum {
    TK_EOF,
    TK_WORD, /* unquoted or quoted string: a key or a value */
    TK_COMMENT,
    TK_LBRACE,
    TK_RBRACE,
    TK_LPAREN,
    TK_RPAREN,
    TK_EQ,
    TK_PLUSEQ,
    TK_COMMA
} tok_kind;

struct token {
    tok_kind kind;
    int line;
    bool bad;   /* TK_WORD already diagnosed (bad escape, ${...}, unterminated) */
    char *text; /* TK_WORD: the decoded text (owned) */
};

struct lexer {
    const char *s;
    size_t i;
    int line;
    struct load *ld;       /* NULL: scan silently */
    unsigned char *inside; /* optional: inside[l] = 1 if line l starts inside a comment/string */
    int ninside;
    bool have_peek;
    struct token peek;
    bool in_section; /* error recovery stops at a '}' (the end of the section) */
};

static bool word_char(unsigned char c)
{
    return c != '\0' && !strchr(" \t\n\r#\"'={}()+,*", c);
}

static void lex_newline(struct lexer *lx, bool inside)
{
    lx->line++;
    if (inside && lx->inside && lx->line <= lx->ninside)
        lx->inside[lx->line] = 1;
}

static TS_PRINTF(3, 4) void lex_error(struct lexer *lx, int line, const char *fmt, ...)
{
    if (!lx->ld)
        return;
    va_list ap;
    va_start(ap, fmt);
    vdiag(lx->ld, SEV_ERROR, origin_of_line(lx->ld, line), fmt, ap);
    va_end(ap);
}

/* ${...} at s[i] (closed by a '}' somewhere later, as libconfuse's rule): skip it, count lines. */
static void lex_skip_env(struct lexer *lx, bool inside)
{
    int line = lx->line;
    lx->i += 2;
    while (lx->s[lx->i] != '}') {
        if (lx->s[lx->i] == '\n')
            lex_newline(lx, inside);
        lx->i++;
    }
    lx->i++;
    lex_error(lx, line,
              "environment variable substitution '${...}' is not allowed in a tape (a tape must "
              "be self-contained)");
}

static bool env_ahead(const struct lexer *lx)
{
    return lx->s[lx->i] == '$' && lx->s[lx->i + 1] == '{' && strchr(lx->s + lx->i + 2, '}');
}

static void lex_dq(struct lexer *lx, struct token *t, struct sbuf *b)
{
    static const char esc_from[] = "nrbfaetv";
    static const char esc_to[] = "\n\r\b\f\a\033\t\v";
    lx->i++;
    for (;;) {
        unsigned char c = (unsigned char)lx->s[lx->i];
        if (c == '\0') {
            lex_error(lx, t->line, "unterminated string (missing closing \")");
            t->bad = true;
            return;
        }
        if (c == '"') {
            lx->i++;
            return;
        }
        if (env_ahead(lx)) {
            lex_skip_env(lx, true);
            t->bad = true;
            continue;
        }
        if (c == '\n') {
            sb_putc(b, '\n');
            lex_newline(lx, true);
            lx->i++;
            continue;
        }
        if (c != '\\') {
            sb_putc(b, (char)c);
            lx->i++;
            continue;
        }
        unsigned char n = (unsigned char)lx->s[lx->i + 1];
        const char *e;
        if (n == '\n') {
            lex_newline(lx, true);
            lx->i += 2;
        } else if (n >= '0' && n <= '9') {
            /* flex longest match between \\[0-7]{1,3} and \\[0-9]+ */
            size_t d = 0, o = 0;
            while (lx->s[lx->i + 1 + d] >= '0' && lx->s[lx->i + 1 + d] <= '9')
                d++;
            while (o < 3 && lx->s[lx->i + 1 + o] >= '0' && lx->s[lx->i + 1 + o] <= '7')
                o++;
            if (d > o) {
                lex_error(lx, lx->line, "bad escape sequence '\\%.*s' in a string", (int)d,
                          lx->s + lx->i + 1);
                t->bad = true;
                lx->i += 1 + d;
            } else {
                unsigned v = 0;
                for (size_t k = 0; k < o; k++)
                    v = 8 * v + (unsigned)(lx->s[lx->i + 1 + k] - '0');
                if (v > 0xFF) {
                    lex_error(lx, lx->line, "invalid octal escape '\\%.*s' in a string", (int)o,
                              lx->s + lx->i + 1);
                    t->bad = true;
                } else {
                    sb_putc(b, (char)v);
                }
                lx->i += 1 + o;
            }
        } else if (n == 'x' && strchr("0123456789abcdefABCDEF", lx->s[lx->i + 2]) &&
                   lx->s[lx->i + 2] != '\0') {
            unsigned v = 0;
            size_t k = 0;
            while (k < 2 && lx->s[lx->i + 2 + k] != '\0' &&
                   strchr("0123456789abcdefABCDEF", lx->s[lx->i + 2 + k])) {
                char h = lx->s[lx->i + 2 + k];
                v = 16 * v + (unsigned)(h <= '9' ? h - '0' : (h | 0x20) - 'a' + 10);
                k++;
            }
            sb_putc(b, (char)v);
            lx->i += 2 + k;
        } else if (n != '\0' && (e = strchr(esc_from, n)) != NULL) {
            sb_putc(b, esc_to[e - esc_from]);
            lx->i += 2;
        } else if (n == '\0') {
            lx->i++;
        } else {
            sb_putc(b, (char)n);
            lx->i += 2;
        }
    }
}

static void lex_sq(struct lexer *lx, struct token *t, struct sbuf *b)
{
    lx->i++;
    for (;;) {
        char c = lx->s[lx->i];
        if (c == '\0') {
            lex_error(lx, t->line, "unterminated string (missing closing ')");
            t->bad = true;
            return;
        }
        if (c == '\'') {
            lx->i++;
            return;
        }
        if (c == '\n') {
            sb_putc(b, '\n');
            lex_newline(lx, true);
            lx->i++;
            continue;
        }
        if (c != '\\') {
            sb_putc(b, c);
            lx->i++;
            continue;
        }
        char n = lx->s[lx->i + 1];
        if (n == '\n') {
            lex_newline(lx, true);
            lx->i += 2;
        } else if (n == '\\' || n == '\'') {
            sb_putc(b, n);
            lx->i += 2;
        } else if (n == '\0') {
            lx->i++;
        } else {
            sb_putc(b, '\\');
            sb_putc(b, n);
            lx->i += 2;
        }
    }
}

static void lex_raw(struct lexer *lx, struct token *t)
{
    const char *s = lx->s;
    *t = (struct token){TK_EOF, lx->line, false, NULL};
    for (;;) {
        unsigned char c = (unsigned char)s[lx->i];
        t->line = lx->line;
        if (c == '\0')
            return;
        if (c == ' ' || c == '\t') {
            lx->i++;
            continue;
        }
        if (c == '\n') {
            lex_newline(lx, false);
            lx->i++;
            continue;
        }
        if (c == '#' || (c == '/' && s[lx->i + 1] == '/')) {
            while (s[lx->i] != '\0' && s[lx->i] != '\n')
                lx->i++;
            t->kind = TK_COMMENT;
            return;
        }
        if (c == '/' && s[lx->i + 1] == '*') {
            lx->i += 2;
            while (s[lx->i] != '\0' && !(s[lx->i] == '*' && s[lx->i + 1] == '/')) {
                if (s[lx->i] == '\n')
                    lex_newline(lx, true);
                lx->i++;
            }
            if (s[lx->i] == '\0') {
                lex_error(lx, t->line, "unterminated comment (missing */)");
                return;
            }
            lx->i += 2;
            t->kind = TK_COMMENT;
            return;
        }
        static const char punct[] = "{}()=,";
        static const tok_kind punct_kind[] = {TK_LBRACE, TK_RBRACE, TK_LPAREN,
                                              TK_RPAREN, TK_EQ,     TK_COMMA};
        const char *pp = strchr(punct, c);
        if (pp) {
            lx->i++;
            t->kind = punct_kind[pp - punct];
            return;
        }
        if (c == '+' && s[lx->i + 1] == '=') {
            lx->i += 2;
            t->kind = TK_PLUSEQ;
            return;
        }
        struct sbuf b = {0};
        if (c == '"' || c == '\'') {
            t->kind = TK_WORD;
            if (c == '"')
                lex_dq(lx, t, &b);
            else
                lex_sq(lx, t, &b);
            t->text = sb_finish(&b);
            if (!t->text && lx->ld)
                lx->ld->oom = true;
            return;
        }
        if (env_ahead(lx)) {
            lex_skip_env(lx, false);
            t->kind = TK_WORD;
            t->bad = true;
            t->text = sb_finish(&b);
            return;
        }
        if (word_char(c)) {
            size_t start = lx->i;
            while (word_char((unsigned char)s[lx->i]))
                lx->i++;
            sb_putn(&b, s + start, lx->i - start);
            t->kind = TK_WORD;
            t->text = sb_finish(&b);
            if (!t->text && lx->ld)
                lx->ld->oom = true;
            return;
        }
        lx->i++; /* '*', a lone '+', CR, ...: libconfuse skips them silently */
    }
}

static void lex_next(struct lexer *lx, struct token *t)
{
    if (lx->have_peek) {
        *t = lx->peek;
        lx->have_peek = false;
        return;
    }
    lex_raw(lx, t);
}

static const struct token *lex_peek(struct lexer *lx)
{
    if (!lx->have_peek) {
        lex_raw(lx, &lx->peek);
        lx->have_peek = true;
    }
    return &lx->peek;
}

static void tok_free(struct token *t)
{
    free(t->text);
    t->text = NULL;
}

static int count_lines(const char *s)
{
    int n = 1;
    for (; *s; s++)
        if (*s == '\n' && s[1] != '\0')
            n++;
    return n;
}

/* ------------------------------------------------------------------------------------------------
 * Values
 * ---------------------------------------------------------------------------------------------- */

union value {
    long i;
    double f;
    bool b;
    const char *s; /* points to keyval.raw */
};

/* The last assignment of a key. */
struct keyval {
    bool set;   /* assigned somewhere */
    bool valid; /* the last assignment converted without error */
    int line;   /* effective-text line of the last assignment */
    int seq;    /* order of the last assignment */
    char *raw;  /* value text of the last assignment */
    union value v;
};

static bool ascii_caseeq(const char *a, const char *b)
{
    for (; *a && *b; a++, b++) {
        unsigned char x = (unsigned char)*a, y = (unsigned char)*b;
        if (x >= 'A' && x <= 'Z')
            x = (unsigned char)(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z')
            y = (unsigned char)(y - 'A' + 'a');
        if (x != y)
            return false;
    }
    return *a == *b;
}

/* Convert text as libconfuse 3.3's cfg_setopt does (strtol base 0, strtod, true/false, yes/no,
 * on/off); an empty value is refused here although libconfuse takes "" as 0. Reports errors. */
static const char *const SEMICOLON_HINT =
    " (';' does not end an assignment in a tape: use a new line or a blank)";

static bool convert_spec(struct load *ld, const struct key_spec *ks, const char *text, int line,
                         union value *v)
{
    /* ';' is a word character for libconfuse: "count = 3;" has the value "3;" */
    size_t tl = strlen(text);
    const char *hint = tl > 1 && text[tl - 1] == ';' ? SEMICOLON_HINT : "";
    char *end;
    switch (ks->type) {
    case VT_INT:
        errno = 0;
        v->i = strtol(text, &end, 0);
        if (*text == '\0' || *end != '\0') {
            error_line(ld, line, "%s expects an integer, got '%s'%s", ks->name, text, hint);
            return false;
        }
        if (errno == ERANGE) {
            error_line(ld, line, "%s = %s: integer out of range", ks->name, text);
            return false;
        }
        return true;
    case VT_FLOAT:
        errno = 0;
        v->f = strtod(text, &end);
        if (*text == '\0' || *end != '\0') {
            error_line(ld, line, "%s expects a number, got '%s'%s", ks->name, text, hint);
            return false;
        }
        if (errno == ERANGE) {
            error_line(ld, line, "%s = %s: number out of range", ks->name, text);
            return false;
        }
        return true;
    case VT_BOOL:
        if (ascii_caseeq(text, "true") || ascii_caseeq(text, "yes") || ascii_caseeq(text, "on")) {
            v->b = true;
            return true;
        }
        if (ascii_caseeq(text, "false") || ascii_caseeq(text, "no") || ascii_caseeq(text, "off")) {
            v->b = false;
            return true;
        }
        error_line(ld, line, "%s expects true or false (or yes/no, on/off), got '%s'", ks->name,
                   text);
        return false;
    case VT_STR:
        v->s = text;
        return true;
    case VT_LIST: return false;
    }
    return false;
}

/* ------------------------------------------------------------------------------------------------
 * Unknown keys: suggestion by edit distance
 * ---------------------------------------------------------------------------------------------- */

static int lower(int c)
{
    return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c;
}

/* Edit distance with adjacent transpositions (optimal string alignment), case-insensitive;
 * -1 if a word is too long to bother. */
static int edit_distance(const char *a, const char *b)
{
    enum { MAXW = 64 };
    size_t na = strlen(a), nb = strlen(b);
    if (na >= MAXW || nb >= MAXW)
        return -1;
    int d[3][MAXW + 1]; /* rows i-2, i-1, i (mod 3) */
    for (size_t j = 0; j <= nb; j++)
        d[0][j] = (int)j;
    for (size_t i = 1; i <= na; i++) {
        int *cur = d[i % 3], *prev = d[(i - 1) % 3], *prev2 = d[(i + 1) % 3];
        cur[0] = (int)i;
        for (size_t j = 1; j <= nb; j++) {
            int ca = lower((unsigned char)a[i - 1]), cb = lower((unsigned char)b[j - 1]);
            int best = prev[j - 1] + (ca != cb);
            if (prev[j] + 1 < best)
                best = prev[j] + 1;
            if (cur[j - 1] + 1 < best)
                best = cur[j - 1] + 1;
            if (i > 1 && j > 1 && ca == lower((unsigned char)b[j - 2]) &&
                lower((unsigned char)a[i - 2]) == cb && prev2[j - 2] + 1 < best)
                best = prev2[j - 2] + 1;
            cur[j] = best;
        }
    }
    return d[na % 3][nb];
}

/* The closest of names[0..n) to word, if close enough to be a likely typo. */
static const char *closest(const char *word, const char *const *names, int n)
{
    int best = -1, bestd = 0;
    for (int k = 0; k < n; k++) {
        int d = edit_distance(word, names[k]);
        if (d >= 0 && (best < 0 || d < bestd)) {
            best = k;
            bestd = d;
        }
    }
    int limit = (int)strlen(word) / 3;
    if (limit < 1)
        limit = 1;
    return best >= 0 && bestd <= limit ? names[best] : NULL;
}

static const char *suggest_key(const char *word)
{
    return closest(word, KEY_NAMES, NKEYS);
}

static void unknown_key(struct load *ld, struct origin at, const char *word, const char *context)
{
    bool is_name = (word[0] >= 'A' && word[0] <= 'Z') || (word[0] >= 'a' && word[0] <= 'z') ||
                   word[0] == '_';
    if (!is_name && !context) {
        error_at(ld, at, "expected a key, got '%s'%s", word, word[0] == ';' ? SEMICOLON_HINT : "");
        return;
    }
    for (size_t r = 0; r < sizeof RENAMED / sizeof RENAMED[0]; r++) {
        if (strcmp(word, RENAMED[r].name) == 0) {
            error_at(ld, at,
                     "unknown key '%s'%s%s; did you mean '%s'? ('%s' is a name of other "
                     "trisurf-ng versions)",
                     word, context ? " in " : "", context ? context : "", RENAMED[r].use, word);
            return;
        }
    }
    int sk = find_skey(word, IN_SP | IN_CV);
    if (sk >= 0) {
        error_at(ld, at, "unknown key '%s'%s%s: '%s' is a key of %s sections, not a global key",
                 word, context ? " in " : "", context ? context : "", word, skey_sections(word));
        return;
    }
    const char *s = suggest_key(word);
    if (s)
        error_at(ld, at, "unknown key '%s'%s%s; did you mean '%s'?", word, context ? " in " : "",
                 context ? context : "", s);
    else
        error_at(ld, at, "unknown key '%s'%s%s (the accepted keys are listed in docs/tape.md)",
                 word, context ? " in " : "", context ? context : "");
}

/* An unknown key inside a section; where describes it ("species 'convex'", "convert section"). */
static void unknown_section_key(struct load *ld, int line, sec_kind kind, const char *word,
                                const char *where)
{
    const unsigned in = 1u << kind;
    const char *names[NSKEYS];
    int n = 0;
    for (int k = 0; k < NSKEYS; k++)
        if (SKEY_SECTIONS[k] & in)
            names[n++] = SKEYS[k].name;
    if (find_key(word) >= 0) {
        error_line(ld, line,
                   "unknown key '%s' in %s: '%s' is a global key; set it outside the section", word,
                   where, word);
        return;
    }
    int other = find_skey(word, (IN_SP | IN_CV) & ~in);
    if (other >= 0) {
        error_line(ld, line, "unknown key '%s' in %s: '%s' is a key of %s sections", word, where,
                   word, kind == SEC_SPECIES ? "convert" : "species");
        return;
    }
    const char *s = closest(word, names, n);
    char list[256] = "";
    for (int k = 0; k < n; k++) {
        strcat(list, k ? ", " : "");
        strcat(list, names[k]);
    }
    if (s)
        error_line(ld, line, "unknown key '%s' in %s; did you mean '%s'?", word, where, s);
    else
        error_line(ld, line, "unknown key '%s' in %s%s (the keys of %s sections: %s)", word, where,
                   word[0] == ';' ? SEMICOLON_HINT : "", SEC_NAMES[kind], list);
}

/* ------------------------------------------------------------------------------------------------
 * The scanner pass over the effective text
 * ---------------------------------------------------------------------------------------------- */

/* After an error at `line`: drop the rest of that line. */
static void resync(struct lexer *lx, int line)
{
    for (;;) {
        const struct token *p = lex_peek(lx);
        if (p->kind == TK_EOF || p->line != line || (lx->in_section && p->kind == TK_RBRACE))
            return;
        struct token t;
        lex_next(lx, &t);
        tok_free(&t);
    }
}

/* Skip up to and including the token `close`, nesting braces. */
static void skip_group(struct lexer *lx, tok_kind close)
{
    int depth = 0;
    for (;;) {
        struct token t;
        lex_next(lx, &t);
        tok_kind k = t.kind;
        tok_free(&t);
        if (k == TK_EOF)
            return;
        if (k == TK_LBRACE && close == TK_RBRACE)
            depth++;
        else if (k == close && depth-- == 0)
            return;
    }
}

/* What follows an unknown name: skip `= value`, `= {list}`, `(args)` or `{section}` as libconfuse
 * does with IGNORE_UNKNOWN, to keep scanning. A following word is left alone: it is more likely
 * the next key than the title of an unknown section. */
static void skip_unknown(struct lexer *lx)
{
    const struct token *p = lex_peek(lx);
    struct token t;
    if (p->kind == TK_EQ || p->kind == TK_PLUSEQ) {
        lex_next(lx, &t);
        p = lex_peek(lx);
        if (p->kind == TK_LBRACE) {
            lex_next(lx, &t);
            skip_group(lx, TK_RBRACE);
        } else if (p->kind == TK_WORD) {
            lex_next(lx, &t);
            tok_free(&t);
        }
    } else if (p->kind == TK_LPAREN) {
        lex_next(lx, &t);
        skip_group(lx, TK_RPAREN);
    } else if (p->kind == TK_LBRACE) {
        lex_next(lx, &t);
        skip_group(lx, TK_RBRACE);
    }
}

static const char *tok_name(tok_kind k)
{
    switch (k) {
    case TK_EOF: return "end of file";
    case TK_WORD: return "a word";
    case TK_COMMENT: return "a comment";
    case TK_LBRACE: return "'{'";
    case TK_RBRACE: return "'}'";
    case TK_LPAREN: return "'('";
    case TK_RPAREN: return "')'";
    case TK_EQ: return "'='";
    case TK_PLUSEQ: return "'+='";
    case TK_COMMA: return "','";
    }
    return "?";
}

/* One `species NAME { ... }` or `convert { ... }` section, as scanned. */
struct section {
    sec_kind kind;
    int line;    /* line of the section keyword */
    char *title; /* species: the name as written */
    int title_line;
    struct keyval vals[NSKEYS];
};

/* One entry of the binding_table list. */
struct list_item {
    char *text;
    int line;
};

struct scan_result {
    struct keyval vals[NKEYS];
    int legacy[4]; /* legacy keys in order of first appearance */
    int nlegacy;
    int legacy_line;
    struct section *secs; /* in order of appearance, both kinds */
    size_t nsecs, capsecs;
    struct list_item *table; /* binding_table: the items of its last assignment */
    size_t ntable, captable;
};

static void free_table(struct scan_result *r)
{
    for (size_t j = 0; j < r->ntable; j++)
        free(r->table[j].text);
    r->ntable = 0;
}

static void scan_result_free(struct scan_result *r)
{
    if (!r)
        return;
    for (int k = 0; k < NKEYS; k++)
        free(r->vals[k].raw);
    for (size_t j = 0; j < r->nsecs; j++) {
        free(r->secs[j].title);
        for (int k = 0; k < NSKEYS; k++)
            free(r->secs[j].vals[k].raw);
    }
    free(r->secs);
    free_table(r);
    free(r->table);
    free(r);
}

/* Set kv from the value token (taking its text) and convert it with ks. */
static void set_keyval(struct load *ld, struct keyval *kv, const struct key_spec *ks, int line,
                       int seq, struct token *value)
{
    free(kv->raw);
    kv->raw = value->text;
    value->text = NULL;
    kv->set = true;
    kv->line = line;
    kv->seq = seq;
    kv->v = (union value){0};
    kv->valid = !value->bad && kv->raw && convert_spec(ld, ks, kv->raw, line, &kv->v);
}

static void record(struct load *ld, struct scan_result *r, int key, int line, int seq,
                   struct token *value)
{
    set_keyval(ld, &r->vals[key], &KEYS[key], line, seq, value);
    if (KEYS[key].kind == KIND_LEGACY) {
        bool seen = false;
        for (int j = 0; j < r->nlegacy; j++)
            seen |= r->legacy[j] == key;
        if (!seen && r->nlegacy < 4) {
            if (r->nlegacy == 0)
                r->legacy_line = line;
            r->legacy[r->nlegacy++] = key;
        }
    }
}

/* A statement went wrong after the key at key_line: drop the offending token and the rest of its
 * line if it is on the key's line; a token on a later line starts the next statement. */
static void drop_rest(struct lexer *lx, int key_line)
{
    if (lex_peek(lx)->line == key_line)
        resync(lx, key_line);
}

/* `key` `=` seen up to the key; the value follows. Returns true with *v the value token, else
 * reports and recovers. */
static bool scan_assignment(struct load *ld, struct lexer *lx, const char *name, int line,
                            struct token *v)
{
    const struct token *p = lex_peek(lx);
    struct token t;
    if (p->kind != TK_EQ) {
        if (p->kind == TK_PLUSEQ)
            error_line(ld, line, "%s takes one value: '+=' (append) is not allowed", name);
        else
            error_line(ld, line, "expected '=' after %s, got %s", name, tok_name(p->kind));
        drop_rest(lx, line);
        return false;
    }
    lex_next(lx, &t);
    p = lex_peek(lx);
    if (p->kind != TK_WORD) {
        if (p->kind == TK_LBRACE) {
            error_line(ld, line, "%s takes one value, not a list", name);
            lex_next(lx, &t);
            skip_group(lx, TK_RBRACE);
        } else {
            error_line(ld, line, "missing value after '%s =' (got %s)", name, tok_name(p->kind));
            drop_rest(lx, line);
        }
        return false;
    }
    lex_next(lx, v);
    return true;
}

static bool push_item(struct load *ld, struct scan_result *r, struct token *t)
{
    if (r->ntable == r->captable) {
        size_t cap = r->captable ? 2 * r->captable : 8;
        struct list_item *n = realloc(r->table, cap * sizeof *n);
        if (!n) {
            ld->oom = true;
            return false;
        }
        r->table = n;
        r->captable = cap;
    }
    r->table[r->ntable++] = (struct list_item){t->text, t->line};
    t->text = NULL;
    return true;
}

/* binding_table = {"a:b=w", ...} (or one string without braces); libconfuse also accepts a
 * trailing comma. The last assignment wins. */
static void scan_list(struct load *ld, struct lexer *lx, struct scan_result *r, int key, int line,
                      int seq)
{
    const char *name = KEYS[key].name;
    const struct token *p = lex_peek(lx);
    struct token t;
    if (p->kind != TK_EQ) {
        if (p->kind == TK_PLUSEQ)
            error_line(ld, line, "%s: '+=' (append) is not allowed; give the whole list", name);
        else
            error_line(ld, line, "expected '=' after %s, got %s", name, tok_name(p->kind));
        drop_rest(lx, line);
        return;
    }
    lex_next(lx, &t);
    free_table(r);
    struct keyval *kv = &r->vals[key];
    free(kv->raw);
    *kv = (struct keyval){.set = true, .valid = true, .line = line, .seq = seq};
    p = lex_peek(lx);
    if (p->kind == TK_WORD) {
        lex_next(lx, &t);
        kv->valid = !t.bad;
        push_item(ld, r, &t);
        tok_free(&t);
        return;
    }
    if (p->kind != TK_LBRACE) {
        error_line(ld, line, "missing value after '%s =' (got %s)", name, tok_name(p->kind));
        kv->valid = false;
        drop_rest(lx, line);
        return;
    }
    lex_next(lx, &t);
    bool want_item = true; /* an item (or '}') is expected next */
    for (;;) {
        lex_next(lx, &t);
        if (t.kind == TK_COMMENT) {
            /* libconfuse 3.3 returns comments as tokens and refuses them inside a list */
            error_line(ld, t.line,
                       "%s: a comment cannot be inside the list (only between assignments)", name);
            kv->valid = false;
            skip_group(lx, TK_RBRACE);
            return;
        }
        if (t.kind == TK_EOF) {
            error_line(ld, line, "unterminated list after '%s =' (missing '}')", name);
            kv->valid = false;
            return;
        }
        if (t.kind == TK_RBRACE)
            return;
        if (t.kind == TK_WORD && want_item) {
            kv->valid = kv->valid && !t.bad;
            push_item(ld, r, &t);
            tok_free(&t);
            want_item = false;
            continue;
        }
        if (t.kind == TK_COMMA && !want_item) {
            want_item = true;
            continue;
        }
        error_line(ld, t.line,
                   "%s: unexpected %s in the list; write the entries as quoted strings separated "
                   "by commas: {\"a:b=1.0\", \"a:a=2\"}",
                   name, tok_name(t.kind));
        tok_free(&t);
        kv->valid = false;
        skip_group(lx, TK_RBRACE);
        return;
    }
}

static struct section *push_section(struct load *ld, struct scan_result *r)
{
    if (r->nsecs == r->capsecs) {
        size_t cap = r->capsecs ? 2 * r->capsecs : 8;
        struct section *n = realloc(r->secs, cap * sizeof *n);
        if (!n) {
            ld->oom = true;
            return NULL;
        }
        r->secs = n;
        r->capsecs = cap;
    }
    struct section *s = &r->secs[r->nsecs++];
    memset(s, 0, sizeof *s);
    return s;
}

/* After the keyword of a section: `NAME {` (species) or `{` (convert), the body and `}`. */
static void scan_section(struct load *ld, struct lexer *lx, struct scan_result *r, sec_kind kind,
                         int line, int *seq)
{
    const char *kw = SEC_NAMES[kind];
    const struct token *p = lex_peek(lx);
    struct token t;
    char *title = NULL;
    int title_line = line;
    if (p->kind == TK_EQ || p->kind == TK_PLUSEQ) {
        error_line(ld, line,
                   "'%s' is a section, not a key: write %s", kw,
                   kind == SEC_SPECIES ? "species NAME { count = ... }" : "convert { from = ... }");
        skip_unknown(lx);
        return;
    }
    if (kind == SEC_SPECIES) {
        if (p->kind == TK_WORD) {
            lex_next(lx, &t);
            title = t.text;
            title_line = t.line;
            t.text = NULL;
            p = lex_peek(lx);
        } else {
            error_line(ld, line, "a species section needs a name: species NAME { ... }");
        }
    } else if (p->kind == TK_WORD) {
        error_line(ld, line, "a convert section has no name: convert { from = ... }");
        lex_next(lx, &t);
        tok_free(&t);
        p = lex_peek(lx);
    }
    if (p->kind != TK_LBRACE) {
        error_line(ld, title_line, "expected '{' after '%s%s%s', got %s", kw, title ? " " : "",
                   title ? title : "", tok_name(p->kind));
        free(title);
        drop_rest(lx, title_line);
        return;
    }
    lex_next(lx, &t);
    struct section *s = push_section(ld, r);
    if (!s) {
        free(title);
        return;
    }
    s->kind = kind;
    s->line = line;
    s->title = title;
    s->title_line = title_line;
    char where[96];
    if (title)
        snprintf(where, sizeof where, "species '%.40s'", title);
    else
        snprintf(where, sizeof where, "%s section", kw);
    const bool outer = lx->in_section;
    lx->in_section = true;
    for (;;) {
        lex_next(lx, &t);
        if (t.kind == TK_COMMENT)
            continue;
        if (t.kind == TK_EOF) {
            error_line(ld, line, "unterminated %s (missing '}')", where);
            break;
        }
        if (t.kind == TK_RBRACE)
            break;
        if (t.kind != TK_WORD) {
            error_line(ld, t.line, "unexpected %s in %s where a key was expected", tok_name(t.kind),
                       where);
            if (t.kind == TK_LBRACE)
                skip_group(lx, TK_RBRACE);
            else
                resync(lx, t.line);
            continue;
        }
        int kline = t.line;
        if (find_section(t.text) >= 0) {
            error_line(ld, kline, "a %s section cannot be inside %s", t.text, where);
            tok_free(&t);
            if (lex_peek(lx)->kind == TK_WORD) {
                lex_next(lx, &t);
                tok_free(&t);
            }
            skip_unknown(lx);
            continue;
        }
        int key = find_skey(t.text, 1u << kind);
        if (key < 0) {
            if (!t.bad)
                unknown_section_key(ld, kline, kind, t.text, where);
            tok_free(&t);
            skip_unknown(lx);
            continue;
        }
        tok_free(&t);
        struct token v;
        if (scan_assignment(ld, lx, SKEYS[key].name, kline, &v)) {
            /* push_section may not move s: sections do not nest */
            set_keyval(ld, &s->vals[key], &SKEYS[key], kline, (*seq)++, &v);
            tok_free(&v);
        }
    }
    lx->in_section = outer;
}

static void scan(struct load *ld, const char *text, struct scan_result *r)
{
    struct lexer lx = {.s = text, .line = 1, .ld = ld};
    int seq = 0;
    for (;;) {
        struct token t;
        lex_next(&lx, &t);
        if (t.kind == TK_EOF)
            break;
        if (t.kind == TK_COMMENT)
            continue;
        if (t.kind != TK_WORD) {
            error_line(ld, t.line, "unexpected %s where a key was expected", tok_name(t.kind));
            resync(&lx, t.line);
            continue;
        }
        int line = t.line;
        int sec = t.bad ? -1 : find_section(t.text);
        if (sec >= 0) {
            tok_free(&t);
            scan_section(ld, &lx, r, (sec_kind)sec, line, &seq);
            continue;
        }
        int key = find_key(t.text);
        if (key < 0) {
            if (!t.bad)
                unknown_key(ld, origin_of_line(ld, line), t.text, NULL);
            tok_free(&t);
            skip_unknown(&lx);
            continue;
        }
        tok_free(&t);
        if (KEYS[key].type == VT_LIST) {
            scan_list(ld, &lx, r, key, line, seq++);
            continue;
        }
        struct token v;
        if (scan_assignment(ld, &lx, KEYS[key].name, line, &v)) {
            record(ld, r, key, line, seq++, &v);
            tok_free(&v);
        }
    }
    if (lx.have_peek)
        tok_free(&lx.peek);
}

/* ------------------------------------------------------------------------------------------------
 * libconfuse pass
 * ---------------------------------------------------------------------------------------------- */

/* cfg_t has no user pointer. The load context rides in the simple-value pointer of a hidden
 * CFGT_PTR option: cfg_init copies it with the option, libconfuse never dereferences it (no default
 * for simple options, and a PTR option without a parse callback refuses any value). */
#define CTX_OPT_NAME "ts tape context"

static struct load *lc_context_of(cfg_t *cfg)
{
    for (cfg_opt_t *o = cfg ? cfg->opts : NULL; o && o->name; o++)
        if (o->type == CFGT_PTR && strcmp(o->name, CTX_OPT_NAME) == 0)
            return (struct load *)(void *)o->simple_value.ptr;
    return NULL;
}

static void lc_error(cfg_t *cfg, const char *fmt, va_list ap)
{
    struct load *ld = lc_context_of(cfg);
    if (!ld)
        return;
    ld->lc_errors++;
    if (!ld->lc_report)
        return;
    char msg[512];
    vsnprintf(msg, sizeof msg, fmt, ap);
    /* libconfuse 3.3 counts lines wrongly after comments: its line is only a hint */
    error_at(ld, (struct origin){0, false}, "libconfuse: %s (near line %d by its count)", msg,
             cfg->line);
}

static bool same_value(value_type t, const union value *a, const union value *b)
{
    switch (t) {
    case VT_INT: return a->i == b->i;
    case VT_FLOAT: return a->f == b->f || (isnan(a->f) && isnan(b->f));
    case VT_BOOL: return a->b == b->b;
    case VT_STR: return strcmp(a->s, b->s) == 0;
    case VT_LIST: return false;
    }
    return false;
}

static cfg_opt_t lc_opt(const struct key_spec *ks)
{
    const char *n = ks->name;
    switch (ks->type) {
    case VT_INT: return (cfg_opt_t)CFG_INT(n, 0, CFGF_NODEFAULT);
    case VT_FLOAT: return (cfg_opt_t)CFG_FLOAT(n, 0, CFGF_NODEFAULT);
    case VT_BOOL: return (cfg_opt_t)CFG_BOOL(n, cfg_false, CFGF_NODEFAULT);
    case VT_STR: return (cfg_opt_t)CFG_STR(n, 0, CFGF_NODEFAULT);
    case VT_LIST: return (cfg_opt_t)CFG_STR_LIST(n, 0, CFGF_NODEFAULT);
    }
    return (cfg_opt_t)CFG_END();
}

static cfg_opt_t lc_ctx_opt(struct load *ld)
{
    cfg_opt_t o = CFG_PTR_CB(CTX_OPT_NAME, 0, CFGF_NODEFAULT, NULL, NULL);
    o.simple_value.ptr = (void **)(void *)ld;
    return o;
}

/* The scanner's kv and libconfuse's option o must agree; then libconfuse's value is kept (for
 * numbers: both convert with the same C functions, so this is a consistency check). */
static void lc_agree(struct load *ld, struct keyval *kv, const struct key_spec *ks, cfg_opt_t *o,
                     const char *what)
{
    bool set = o && cfg_opt_size(o) > 0;
    union value v = {0};
    if (set) {
        switch (ks->type) {
        case VT_INT: v.i = cfg_opt_getnint(o, 0); break;
        case VT_FLOAT: v.f = cfg_opt_getnfloat(o, 0); break;
        case VT_BOOL: v.b = cfg_opt_getnbool(o, 0) == cfg_true; break;
        case VT_STR: {
            const char *str = cfg_opt_getnstr(o, 0);
            v.s = str ? str : "";
            break;
        }
        case VT_LIST: break;
        }
    }
    if (kv->set != set || (set && !same_value(ks->type, &kv->v, &v))) {
        error_at(ld, origin_of_line(ld, kv->set ? kv->line : 0),
                 "internal error: the tape scanner and libconfuse disagree on %s%s%s (please "
                 "report this tape)",
                 ks->name, what ? " in " : "", what ? what : "");
        return;
    }
    if (set && ks->type != VT_STR)
        kv->v = v;
}

static void lc_agree_sections(struct load *ld, cfg_t *cfg, struct scan_result *sr, sec_kind kind)
{
    const char *kw = SEC_NAMES[kind];
    unsigned n = cfg_size(cfg, kw), i = 0;
    for (size_t j = 0; j < sr->nsecs; j++) {
        struct section *s = &sr->secs[j];
        if (s->kind != kind)
            continue;
        cfg_t *sec = i < n ? cfg_getnsec(cfg, kw, i) : NULL;
        i++;
        const char *title = sec ? cfg_title(sec) : NULL;
        bool same = sec && (kind != SEC_SPECIES ||
                            (title && s->title && strcmp(title, s->title) == 0));
        if (!same) {
            error_at(ld, origin_of_line(ld, s->line),
                     "internal error: the tape scanner and libconfuse disagree on the %s sections "
                     "(please report this tape)",
                     kw);
            return;
        }
        char what[96];
        snprintf(what, sizeof what, "%s section %u", kw, i);
        for (int k = 0; k < NSKEYS; k++)
            if (SKEY_SECTIONS[k] & (1u << kind))
                lc_agree(ld, &s->vals[k], &SKEYS[k], cfg_getopt(sec, SKEYS[k].name), what);
    }
    if (i != n)
        error_at(ld, (struct origin){0, false},
                 "internal error: the tape scanner found %u %s sections, libconfuse %u (please "
                 "report this tape)",
                 i, kw, n);
}

/* Parse with libconfuse; if compare, check that it agrees with the scanner's sr and keep its
 * values. Returns 0 ok, 1 parse error, -1 file error (errno set), -2 out of memory. */
static int lc_parse(struct load *ld, const char *path, const char *text, struct scan_result *sr,
                    bool compare)
{
    cfg_opt_t sub[NSECKINDS][NSKEYS + 2];
    for (int kind = 0; kind < NSECKINDS; kind++) {
        int n = 0;
        for (int k = 0; k < NSKEYS; k++)
            if (SKEY_SECTIONS[k] & (1u << kind))
                sub[kind][n++] = lc_opt(&SKEYS[k]);
        sub[kind][n++] = lc_ctx_opt(ld);
        sub[kind][n] = (cfg_opt_t)CFG_END();
    }
    cfg_opt_t opts[NKEYS + NSECKINDS + 2];
    for (int k = 0; k < NKEYS; k++)
        opts[k] = lc_opt(&KEYS[k]);
    opts[NKEYS + SEC_SPECIES] = (cfg_opt_t)CFG_SEC(SEC_NAMES[SEC_SPECIES], sub[SEC_SPECIES],
                                                   CFGF_MULTI | CFGF_TITLE | CFGF_NO_TITLE_DUPES);
    opts[NKEYS + SEC_CONVERT] =
        (cfg_opt_t)CFG_SEC(SEC_NAMES[SEC_CONVERT], sub[SEC_CONVERT], CFGF_MULTI);
    opts[NKEYS + NSECKINDS] = lc_ctx_opt(ld);
    opts[NKEYS + NSECKINDS + 1] = (cfg_opt_t)CFG_END();

    cfg_t *cfg = cfg_init(opts, CFGF_NONE);
    if (!cfg)
        return -2;
    cfg_set_error_function(cfg, lc_error);
    errno = 0; /* cfg_setopt tests errno == ERANGE without clearing it */
    int rc = path ? cfg_parse(cfg, path) : cfg_parse_buf(cfg, text);
    int saved_errno = errno;
    int ret = rc == CFG_SUCCESS ? 0 : rc == CFG_FILE_ERROR ? -1 : 1;
    if (ret == 0 && compare) {
        for (int k = 0; k < NKEYS; k++) {
            cfg_opt_t *o = cfg_getopt(cfg, KEYS[k].name);
            if (KEYS[k].type != VT_LIST) {
                lc_agree(ld, &sr->vals[k], &KEYS[k], o, NULL);
                continue;
            }
            /* the list: same items */
            unsigned n = o ? cfg_opt_size(o) : 0;
            bool same = n == sr->ntable;
            for (unsigned j = 0; same && j < n; j++) {
                const char *item = cfg_opt_getnstr(o, j);
                same = item && sr->table[j].text && strcmp(item, sr->table[j].text) == 0;
            }
            if (!same)
                error_at(ld, origin_of_line(ld, sr->vals[k].set ? sr->vals[k].line : 0),
                         "internal error: the tape scanner and libconfuse disagree on %s (please "
                         "report this tape)",
                         KEYS[k].name);
        }
        for (int kind = 0; kind < NSECKINDS; kind++)
            lc_agree_sections(ld, cfg, sr, (sec_kind)kind);
    }
    cfg_free(cfg);
    errno = saved_errno;
    return ret;
}

/* ------------------------------------------------------------------------------------------------
 * Range and cross-key checks
 * ---------------------------------------------------------------------------------------------- */

/* Bounds print as integers when they are. */
static void fmt_num(char *buf, size_t n, double x)
{
    if (x == floor(x) && fabs(x) < 1e15)
        snprintf(buf, n, "%.0f", x);
    else
        snprintf(buf, n, "%g", x);
}

static void describe_rule(const struct key_spec *ks, char *buf, size_t n)
{
    char lo[32], hi[32];
    fmt_num(lo, sizeof lo, ks->lo);
    fmt_num(hi, sizeof hi, ks->hi);
    switch (ks->rule) {
    case R_ANY: snprintf(buf, n, "any finite value"); break;
    case R_GE: snprintf(buf, n, "%s >= %s", ks->name, lo); break;
    case R_GT: snprintf(buf, n, "%s > %s", ks->name, lo); break;
    case R_GE_LE: snprintf(buf, n, "%s <= %s <= %s", lo, ks->name, hi); break;
    case R_GT_LE: snprintf(buf, n, "%s < %s <= %s", lo, ks->name, hi); break;
    case R_ZERO: snprintf(buf, n, "%s = 0", ks->name); break;
    case R_OFF: snprintf(buf, n, "%s >= 0", ks->name); break;
    case R_SET: {
        size_t used = 0;
        buf[0] = '\0';
        for (int v = 0; v < 32 && used < n; v++) {
            if (ks->set & BIT(v)) {
                int w = snprintf(buf + used, n - used, "%s%d", used ? ", " : "", v);
                if (w < 0)
                    break;
                used += (size_t)w;
            }
        }
        break;
    }
    }
}

static double as_double(const struct key_spec *ks, const union value *v)
{
    return ks->type == VT_FLOAT ? v->f : (double)v->i;
}

static bool rule_ok(const struct key_spec *ks, double x)
{
    switch (ks->rule) {
    case R_ANY: return true;
    case R_GE: return x >= ks->lo;
    case R_GT: return x > ks->lo;
    case R_GE_LE: return x >= ks->lo && x <= ks->hi;
    case R_GT_LE: return x > ks->lo && x <= ks->hi;
    case R_ZERO: return x == 0;
    case R_OFF: return x == 0;
    case R_SET: return x >= 0 && x < 32 && x == floor(x) && (ks->set & BIT((int)x));
    }
    return false;
}

static struct origin origin_of_key(const struct load *ld, const struct keyval *kv)
{
    return kv->set ? origin_of_line(ld, kv->line) : (struct origin){0, false};
}

static void check_spec(struct load *ld, const struct key_spec *ks, int key,
                       const struct keyval *kv)
{
    struct origin at = origin_of_key(ld, kv);
    if (ks->type == VT_BOOL || ks->type == VT_STR || ks->type == VT_LIST)
        return;
    if (ks->type == VT_FLOAT && !isfinite(kv->v.f)) {
        error_at(ld, at, "%s = %s is not a finite number", ks->name, kv->raw);
        return;
    }
    double x = as_double(ks, &kv->v);
    if (key == K_CONSTVOL && kv->v.i == 1) {
        error_at(ld, at,
                 "constvolswitch = 1 (compensating move) is broken in the reference simulator and "
                 "not supported; use constvolswitch = 2 (tolerance)");
        return;
    }
    if (key == K_CURV && kv->v.i == 10) {
        error_at(ld, at,
                 "curvature_model = 10: tensor model 10 is not supported (reference D25); allowed "
                 "values: 0, 1, 2");
        return;
    }
    if (rule_ok(ks, x)) {
        if (ks->store == ST_INT && kv->v.i > INT_MAX)
            error_at(ld, at, "%s = %s is too large (at most %d)", ks->name, kv->raw, INT_MAX);
        return;
    }
    char allowed[160];
    describe_rule(ks, allowed, sizeof allowed);
    if (ks->rule == R_ZERO || (ks->rule == R_OFF && x > 0))
        error_at(ld, at, "%s = %s: %s not supported by this simulator (%s must be 0)", ks->name,
                 kv->raw, ks->text, ks->name);
    else if (ks->rule == R_SET)
        error_at(ld, at, "%s = %s is not allowed (allowed values: %s)", ks->name, kv->raw, allowed);
    else
        error_at(ld, at, "%s = %s is out of range (allowed: %s)", ks->name, kv->raw, allowed);
}

static void check_key(struct load *ld, int key, const struct keyval *kv)
{
    check_spec(ld, &KEYS[key], key, kv);
}

/* Checks across keys, on the values that passed their own checks. */
static void check_cross(struct load *ld, const struct keyval *vals, const bool *ok,
                        const ts_params *p, bool have_species)
{
    /* number_of_vertices_with_c0 <= N = 5 nshell^2 + 2 (species sections check their counts) */
    if (ok[K_NSHELL] && ok[K_NCMC] && !have_species) {
        long n = 5L * p->nshell * p->nshell + 2;
        if (p->ncmc > n) {
            const struct keyval *at = vals[K_NCMC].set ? &vals[K_NCMC] : &vals[K_NSHELL];
            error_at(ld, origin_of_key(ld, at),
                     "number_of_vertices_with_c0 = %d%s exceeds the number of vertices N = "
                     "5*nshell^2+2 = %ld (nshell = %d)",
                     p->ncmc, vals[K_NCMC].set ? "" : " (default)", n, p->nshell);
        }
    }
    /* sphere and cylinder substrates need a radius */
    if (ok[K_ADHMODEL] && ok[K_ADHRAD] &&
        (p->adhesion_model == TS_ADH_SPHERE || p->adhesion_model == TS_ADH_CYLINDER) &&
        !(p->adhesion_radius > 0)) {
        const struct keyval *at = vals[K_ADHRAD].set ? &vals[K_ADHRAD] : &vals[K_ADHMODEL];
        error_at(ld, origin_of_key(ld, at),
                 "adhesion_radius = %g: type_of_adhesion_model = %d (%s substrate) needs "
                 "adhesion_radius > 0",
                 p->adhesion_radius, p->adhesion_model,
                 p->adhesion_model == TS_ADH_SPHERE ? "spherical" : "cylindrical");
    }
    if (vals[K_PRESSURE].set && ok[K_PRESSURE] && ok[K_PSWITCH] && p->pressure != 0 && !p->pressure_on)
        note_at(ld, origin_of_key(ld, &vals[K_PRESSURE]),
                "pressure = %s is set but pswitch = 0: the pressure term is off", vals[K_PRESSURE].raw);
    if (ok[K_ADHMODEL] && ok[K_ADHSWITCH] && p->adhesion_model != TS_ADH_NONE && !p->adhesion_on)
        note_at(ld, origin_of_key(ld, &vals[K_ADHMODEL]),
                "adhesion model %d is set but adhesion_switch = 0: adhesion is off",
                p->adhesion_model);
}

static void store(ts_params *p, int key, const union value *v)
{
    const struct key_spec *ks = &KEYS[key];
    char *dst = (char *)p + ks->offset;
    switch (ks->store) {
    case ST_NONE: break;
    case ST_INT: {
        int x = (int)v->i;
        memcpy(dst, &x, sizeof x);
        break;
    }
    case ST_LONG: memcpy(dst, &v->i, sizeof v->i); break;
    case ST_DOUBLE: memcpy(dst, &v->f, sizeof v->f); break;
    case ST_BOOL: {
        bool x = ks->type == VT_BOOL ? v->b : v->i != 0;
        memcpy(dst, &x, sizeof x);
        break;
    }
    case ST_U64: {
        uint64_t x = (uint64_t)v->i;
        memcpy(dst, &x, sizeof x);
        break;
    }
    }
}

/* ------------------------------------------------------------------------------------------------
 * Species, binding and conversions (after the keys have been stored)
 * ---------------------------------------------------------------------------------------------- */

static bool blank(char c)
{
    return c == ' ' || c == '\t';
}

/* "at line N" or "on the command line": where kv was set. */
static const char *where_set(const struct load *ld, const struct keyval *kv, char *buf, size_t n)
{
    struct origin o = origin_of_key(ld, kv);
    if (o.cmdline)
        snprintf(buf, n, "on the command line");
    else
        snprintf(buf, n, "at line %d", kv->line);
    return buf;
}

/* A species name: a letter or '_', then letters, digits, '_', '-' or '.'; at most 31 characters. */
static bool valid_name(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n >= sizeof(((ts_species *)0)->name))
        return false;
    for (size_t i = 0; i < n; i++) {
        char c = s[i];
        bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
        bool other = (c >= '0' && c <= '9') || c == '-' || c == '.';
        if (!alpha && !(i > 0 && other))
            return false;
    }
    return true;
}

static int species_index(const ts_params *p, const char *name)
{
    for (int s = 0; s < p->nspecies; s++)
        if (strcmp(p->species[s].name, name) == 0)
            return s;
    return -1;
}

static void unknown_species(struct load *ld, struct origin at, const char *name,
                            const char *context, const ts_params *p)
{
    const char *names[TS_MAX_SPECIES];
    char list[TS_MAX_SPECIES * 34] = "";
    for (int s = 0; s < p->nspecies; s++) {
        names[s] = p->species[s].name;
        strcat(list, s ? ", " : "");
        strcat(list, names[s]);
    }
    const char *near = closest(name, names, p->nspecies);
    if (near)
        error_at(ld, at, "unknown species '%s' in %s; did you mean '%s'? (the species are: %s)",
                 name, context, near, list);
    else
        error_at(ld, at, "unknown species '%s' in %s (the species are: %s)", name, context, list);
}

static bool sec_ok(const struct section *s, int k)
{
    return s->vals[k].set && s->vals[k].valid;
}

static const char *const BINDING_NAMES[] = {"universal", "type", "exclusive", "table"};
static const char *const BOND_MODEL_WHAT[] = {"universal", "exclusive by type",
                                              "exclusive by species", "table"};

/* p->species[] from the species sections (or from the legacy keys if there is none); the lines of
 * the sections in sp_line[] (0 for the legacy species). */
static void build_species(struct load *ld, const struct scan_result *sr, const bool *ok,
                          ts_params *p, int sp_line[TS_MAX_SPECIES])
{
    const struct section *first = NULL;
    for (size_t j = 0; j < sr->nsecs && !first; j++)
        if (sr->secs[j].kind == SEC_SPECIES)
            first = &sr->secs[j];
    memset(sp_line, 0, TS_MAX_SPECIES * sizeof *sp_line);
    if (!first) {
        ts_params_legacy_species(p);
        return;
    }
    static const int legacy_keys[] = {K_NCMC, K_C0, K_W, K_F};
    for (size_t j = 0; j < sizeof legacy_keys / sizeof *legacy_keys; j++) {
        const struct keyval *kv = &sr->vals[legacy_keys[j]];
        char w[32];
        if (kv->set)
            error_at(ld, origin_of_key(ld, kv),
                     "%s set %s while species sections define the CMC (line %d)",
                     KEYS[legacy_keys[j]].name, where_set(ld, kv, w, sizeof w), first->line);
    }
    const bool have_n = ok[K_NSHELL];
    const long nv = 5L * p->nshell * p->nshell + 2;

    ts_params_bare_species(p);
    p->species_count[0] = 0;

    int ns = 1;
    long total = 0;
    bool overlap_reported = false;
    for (size_t j = 0; j < sr->nsecs; j++) {
        const struct section *s = &sr->secs[j];
        if (s->kind != SEC_SPECIES)
            continue;
        if (ns == TS_MAX_SPECIES) {
            error_line(ld, s->line,
                       "too many species: at most %d species sections (species 0 is the membrane, "
                       "and there are at most %d species)",
                       TS_MAX_SPECIES - 1, TS_MAX_SPECIES);
            break;
        }
        if (!s->title)
            continue; /* reported by the scanner */
        const char *name = s->title;
        bool name_ok = true;
        if (!valid_name(name)) {
            error_line(ld, s->title_line,
                       "species name '%s' is not allowed: a name is a letter or '_' followed by "
                       "letters, digits, '_', '-' or '.', at most %zu characters",
                       name, sizeof p->species[0].name - 1);
            name_ok = false;
        } else if (strcmp(name, "membrane") == 0) {
            error_line(ld, s->title_line,
                       "species name 'membrane' is reserved for the bare membrane (species 0)");
            name_ok = false;
        } else {
            for (size_t i = 0; i < j; i++) {
                const struct section *o = &sr->secs[i];
                if (o->kind == SEC_SPECIES && o->title && strcmp(o->title, name) == 0) {
                    error_line(ld, s->title_line,
                               "duplicate species name '%s' (first defined at line %d)", name,
                               o->title_line);
                    name_ok = false;
                    break;
                }
            }
        }
        const struct keyval *v = s->vals;
        if (v[S_COUNT].set && v[S_FRACTION].set)
            error_line(ld, s->line,
                       "species '%s' sets both count (line %d) and fraction (line %d): give "
                       "exactly one",
                       name, v[S_COUNT].line, v[S_FRACTION].line);
        else if (!v[S_COUNT].set && !v[S_FRACTION].set)
            error_line(ld, s->line,
                       "species '%s' needs a count (number of vertices) or a fraction (of the N = "
                       "5*nshell^2+2 vertices)",
                       name);
        static const int required[] = {S_C0, S_W, S_F};
        for (size_t r = 0; r < sizeof required / sizeof *required; r++)
            if (!v[required[r]].set)
                error_line(ld, s->line,
                           "species '%s' has no %s (c0, w and F are required in a species section)",
                           name, SKEYS[required[r]].name);

        ts_species sp;
        memset(&sp, 0, sizeof sp);
        snprintf(sp.name, sizeof sp.name, "%s", name_ok ? name : "?");
        sp.type = TS_TYPE_CMC;
        sp.kappa = p->kappa;
        sp.kappa2 = p->kappa2;
        sp.adhesion = p->adhesion_strength;
        sp.force_model = p->force_model;
        sp.vicsek_strength = p->vicsek_strength;
        sp.vicsek_radius = p->vicsek_radius;
        sp.inhibitor = TS_INHIBITOR_BY_C0;
        if (sec_ok(s, S_C0))
            sp.c0 = v[S_C0].v.f;
        if (sec_ok(s, S_W))
            sp.w = v[S_W].v.f;
        if (sec_ok(s, S_F))
            sp.f = v[S_F].v.f;
        if (sec_ok(s, S_XK0))
            sp.kappa = v[S_XK0].v.f;
        if (sec_ok(s, S_XK2))
            sp.kappa2 = v[S_XK2].v.f;
        if (sec_ok(s, S_ADHSTR))
            sp.adhesion = v[S_ADHSTR].v.f;
        if (sec_ok(s, S_FORCE))
            sp.force_model = (int)v[S_FORCE].v.i;
        if (sec_ok(s, S_VSTR))
            sp.vicsek_strength = v[S_VSTR].v.f;
        if (sec_ok(s, S_VRAD))
            sp.vicsek_radius = v[S_VRAD].v.f;
        if (sec_ok(s, S_TYPE))
            sp.type = (uint8_t)v[S_TYPE].v.i;
        if (sec_ok(s, S_INHIB)) {
            const char *x = v[S_INHIB].raw;
            if (strcmp(x, "auto") == 0)
                sp.inhibitor = TS_INHIBITOR_BY_C0;
            else if (strcmp(x, "yes") == 0)
                sp.inhibitor = TS_INHIBITOR_YES;
            else if (strcmp(x, "no") == 0)
                sp.inhibitor = TS_INHIBITOR_NO;
            else
                error_line(ld, v[S_INHIB].line,
                           "inhibitor = %s is not allowed (allowed values: auto (inhibits if "
                           "c0 < 0), yes, no)",
                           x);
        }
        long count = 0;
        if (sec_ok(s, S_COUNT))
            count = v[S_COUNT].v.i;
        else if (sec_ok(s, S_FRACTION) && have_n)
            count = (long)floor(v[S_FRACTION].v.f * (double)nv + 0.5);
        total += count;
        if (have_n && total > nv && !overlap_reported) {
            error_line(ld, s->line,
                       "species '%s' (%ld vertices): the species counts add up to %ld, more than "
                       "the N = 5*nshell^2+2 = %ld vertices (nshell = %d): overlapping counts",
                       name, count, total, nv, p->nshell);
            overlap_reported = true;
        }
        p->species[ns] = sp;
        p->species_count[ns] = count > INT_MAX ? INT_MAX : (int)count;
        sp_line[ns] = s->line;
        ns++;
    }
    p->nspecies = ns;
    p->ncmc = total > INT_MAX ? INT_MAX : (int)total;
}

/* curvature_scheme, by name (ts_scheme; docs/physics.md "Curvature schemes"). */
static const char *const SCHEME_NAMES[] = {"cotangent", "cotangent_mixed", "julicher"};
_Static_assert(sizeof SCHEME_NAMES / sizeof *SCHEME_NAMES == TS_SCHEME_LAST + 1,
               "a curvature scheme was added: name it in SCHEME_NAMES and docs/tape.md");

static void build_scheme(struct load *ld, const struct scan_result *sr, const bool *ok,
                         ts_params *p)
{
    const struct keyval *kv = &sr->vals[K_SCHEME];
    if (kv->set && kv->valid) {
        int scheme = -1;
        for (int s = 0; s <= TS_SCHEME_LAST; s++)
            if (strcmp(kv->raw, SCHEME_NAMES[s]) == 0)
                scheme = s;
        if (scheme < 0) {
            error_at(ld, origin_of_key(ld, kv),
                     "curvature_scheme = %s is not allowed (allowed values: cotangent, "
                     "cotangent_mixed, julicher)",
                     kv->raw);
            return;
        }
        p->scheme = (ts_scheme)scheme;
    }
    /* where the schemes break (docs/physics.md, "Curvature schemes") */
    const struct keyval *dk = &sr->vals[K_DMAX], *ok_ = &sr->vals[K_OBTUSE];
    if (ok[K_DMAX] && ok[K_OBTUSE] && p->dmax >= 2 && p->scheme == TS_SCHEME_COTAN &&
        !p->prevent_obtuse)
        note_at(ld, origin_of_key(ld, dk->set ? dk : kv),
                "dmax = %g >= 2 with curvature_scheme = cotangent: triangles can become almost "
                "degenerate, the circumcentric dual areas negative and the bending energy unbounded "
                "below; curvature_scheme = cotangent_mixed or julicher (or prevent_obtuse = 1) keep "
                "it bounded",
                p->dmax);
    if (ok[K_OBTUSE] && p->prevent_obtuse)
        note_at(ld, origin_of_key(ld, ok_),
                "prevent_obtuse = 1: flipping the bond between two acute triangles makes an obtuse "
                "one, so almost no bond flip is accepted and the mesh keeps its initial "
                "connectivity");
}

/* bond_model / binding, and binding_table. */
static void build_binding(struct load *ld, const struct scan_result *sr, const bool *ok,
                          ts_params *p)
{
    const struct keyval *bk = &sr->vals[K_BINDING], *bm = &sr->vals[K_BOND];
    char w[32];
    if (bk->set && bk->valid) {
        int mode = -1;
        for (int m = 0; m < 4; m++)
            if (strcmp(bk->raw, BINDING_NAMES[m]) == 0)
                mode = m;
        if (mode < 0)
            error_at(ld, origin_of_key(ld, bk),
                     "binding = %s is not allowed (allowed values: universal, type, exclusive, "
                     "table)",
                     bk->raw);
        else if (bm->set && ok[K_BOND] && p->bond_model != mode)
            error_at(ld, origin_of_key(ld, bk),
                     "binding = %s (bond_model %d) disagrees with bond_model = %d set %s; set one "
                     "of them",
                     bk->raw, mode, p->bond_model, where_set(ld, bm, w, sizeof w));
        else
            p->bond_model = mode;
    }
    const struct keyval *tk = &sr->vals[K_BTABLE];
    const bool table_mode = p->bond_model == TS_BOND_TABLE;
    if (tk->set && tk->valid && sr->ntable > 0 && !table_mode) {
        error_at(ld, origin_of_key(ld, tk),
                 "binding_table is set but the bond model is %d (%s): the table is used only with "
                 "binding = table (bond_model = 3)",
                 p->bond_model,
                 p->bond_model >= 0 && p->bond_model < 4 ? BOND_MODEL_WHAT[p->bond_model] : "?");
        return;
    }
    if (!table_mode || (tk->set && !tk->valid))
        return;
    if (!tk->set || sr->ntable == 0) {
        const struct keyval *at = bk->set ? bk : bm;
        note_at(ld, origin_of_key(ld, at),
                "the bond model is the table (binding = table) but binding_table has no entry: no "
                "two vertices bind");
        return;
    }
    int pair_line[TS_MAX_SPECIES][TS_MAX_SPECIES] = {{0}};
    for (size_t j = 0; j < sr->ntable; j++) {
        const char *e = sr->table[j].text;
        struct origin at = origin_of_line(ld, sr->table[j].line);
        const char *colon = strchr(e, ':'), *eq = strchr(e, '=');
        if (!colon || !eq || eq < colon) {
            error_at(ld, at,
                     "binding_table entry \"%s\" is not of the form \"a:b=w\" (two species names "
                     "and a binding strength)",
                     e);
            continue;
        }
        char a[64], b[64], num[64];
        const char *parts[3][2] = {{e, colon}, {colon + 1, eq}, {eq + 1, e + strlen(e)}};
        char *out[3] = {a, b, num};
        bool too_long = false;
        for (int k = 0; k < 3; k++) {
            const char *x = parts[k][0], *y = parts[k][1];
            while (x < y && blank(*x))
                x++;
            while (y > x && blank(y[-1]))
                y--;
            if ((size_t)(y - x) >= sizeof a) {
                too_long = true;
                y = x + sizeof a - 1;
            }
            memcpy(out[k], x, (size_t)(y - x));
            out[k][y - x] = '\0';
        }
        int sa = species_index(p, a), sb = species_index(p, b);
        char context[128];
        snprintf(context, sizeof context, "binding_table entry \"%.80s\"", e);
        if (too_long || sa < 0 || sb < 0) {
            if (sa < 0)
                unknown_species(ld, at, a, context, p);
            if (sb < 0 && strcmp(a, b) != 0)
                unknown_species(ld, at, b, context, p);
            continue;
        }
        char *end;
        errno = 0;
        double x = strtod(num, &end);
        if (num[0] == '\0' || *end != '\0' || errno == ERANGE || !isfinite(x)) {
            error_at(ld, at, "%s: the binding strength '%s' is not a finite number", context, num);
            continue;
        }
        if (pair_line[sa][sb]) {
            error_at(ld, at, "%s: the pair %s:%s is given twice (first at line %d)", context, a, b,
                     pair_line[sa][sb]);
            continue;
        }
        pair_line[sa][sb] = pair_line[sb][sa] = sr->table[j].line;
        p->bind_table[sa][sb] = p->bind_table[sb][sa] = x;
    }
}

/* convert sections -> p->conversion[]. */
static void build_conversions(struct load *ld, const struct scan_result *sr, const bool *ok,
                              ts_params *p)
{
    int n = 0;
    for (size_t j = 0; j < sr->nsecs; j++) {
        const struct section *s = &sr->secs[j];
        if (s->kind != SEC_CONVERT)
            continue;
        if (n == TS_MAX_CONVERSIONS) {
            error_line(ld, s->line, "too many convert sections: at most %d", TS_MAX_CONVERSIONS);
            break;
        }
        static const int required[] = {S_FROM, S_TO, S_FRACTION, S_AT};
        bool complete = true;
        for (size_t r = 0; r < sizeof required / sizeof *required; r++) {
            if (!s->vals[required[r]].set) {
                error_line(ld, s->line,
                           "convert section without %s (from, to, fraction and at_iteration are "
                           "required)",
                           SKEYS[required[r]].name);
                complete = false;
            } else if (!s->vals[required[r]].valid) {
                complete = false;
            }
        }
        int idx[2] = {-1, -1};
        static const int ends[2] = {S_FROM, S_TO};
        for (int k = 0; k < 2; k++) {
            const struct keyval *kv = &s->vals[ends[k]];
            if (!kv->set || !kv->valid)
                continue;
            idx[k] = species_index(p, kv->raw);
            if (idx[k] < 0) {
                char context[32];
                snprintf(context, sizeof context, "convert %s", SKEYS[ends[k]].name);
                unknown_species(ld, origin_of_key(ld, kv), kv->raw, context, p);
                complete = false;
            }
        }
        if (idx[0] >= 0 && idx[0] == idx[1]) {
            error_line(ld, s->line, "convert section: from and to are the same species '%s'",
                       p->species[idx[0]].name);
            complete = false;
        }
        if (!complete)
            continue;
        ts_conversion *cv = &p->conversion[n++];
        cv->from = idx[0];
        cv->to = idx[1];
        cv->fraction = s->vals[S_FRACTION].v.f;
        cv->at_iteration = s->vals[S_AT].v.i;
        if (ok[K_INITITER] && ok[K_ITERATIONS] && cv->at_iteration >= p->inititer + p->iterations)
            note_at(ld, origin_of_key(ld, &s->vals[S_AT]),
                    "convert at_iteration = %ld: the run has %ld iterations (inititer + "
                    "iterations), so this conversion does not happen in it",
                    cv->at_iteration, p->inititer + p->iterations);
    }
    p->nconversions = n;
}

/* ------------------------------------------------------------------------------------------------
 * Overrides
 * ---------------------------------------------------------------------------------------------- */

struct override {
    int key;
    char *item; /* "key=value", trimmed */
    size_t keylen;
    bool matched;
};

/* Split "k=v,k=v" into items; invalid items are reported and dropped. */
static size_t parse_overrides(struct load *ld, const char *s, struct override **out)
{
    *out = NULL;
    if (!s || !*s)
        return 0;
    size_t n = 0, cap = 0;
    struct override *ov = NULL;
    const struct origin cl = {0, true};
    while (*s) {
        const char *end = strchr(s, ',');
        if (!end)
            end = s + strlen(s);
        const char *a = s, *b = end;
        s = *end ? end + 1 : end;
        while (a < b && blank(*a))
            a++;
        while (b > a && blank(b[-1]))
            b--;
        if (a == b)
            continue; /* empty item: ignored, as the reference does */
        int len = (int)(b - a);
        const char *eq = memchr(a, '=', (size_t)(b - a));
        if (!eq) {
            error_at(ld, cl, "tape option '%.*s' is not of the form key=value", len, a);
            continue;
        }
        const char *ke = eq, *vs = eq + 1;
        while (ke > a && blank(ke[-1]))
            ke--;
        while (vs < b && blank(*vs))
            vs++;
        if (ke == a) {
            error_at(ld, cl, "tape option '%.*s' has no key", len, a);
            continue;
        }
        char key[64];
        if ((size_t)(ke - a) >= sizeof key) {
            error_at(ld, cl, "unknown key in tape option '%.*s'", len, a);
            continue;
        }
        memcpy(key, a, (size_t)(ke - a));
        key[ke - a] = '\0';
        int k = find_key(key);
        if (k < 0 && find_section(key) >= 0) {
            error_at(ld, cl,
                     "tape option '%.*s': '%s' is a section; -c cannot add or change sections "
                     "(edit the tape)",
                     len, a, key);
            continue;
        }
        if (k < 0 && find_skey(key, IN_SP | IN_CV) >= 0) {
            error_at(ld, cl,
                     "tape option '%.*s': '%s' is a key of %s sections; -c changes global keys "
                     "only (edit the tape)",
                     len, a, key, skey_sections(key));
            continue;
        }
        if (k < 0) {
            char ctx[96];
            snprintf(ctx, sizeof ctx, "tape option '%.*s'", len, a);
            unknown_key(ld, cl, key, ctx);
            continue;
        }
        if (KEYS[k].type == VT_LIST) {
            error_at(ld, cl, "tape option '%.*s': %s is a list; -c cannot set it (edit the tape)",
                     len, a, key);
            continue;
        }
        if (vs == b) {
            error_at(ld, cl, "tape option '%.*s' has no value", len, a);
            continue;
        }
        /* the value goes into the tape text: it must stay one word there */
        bool word = !(vs[0] == '/' && vs + 1 < b && vs[1] == '/');
        for (const char *c = vs; c < b; c++)
            word = word && word_char((unsigned char)*c);
        if (!word) {
            error_at(ld, cl,
                     "tape option '%.*s': the value must be one word, without blanks, quotes, "
                     "'//' or any of # = { } ( ) + , *",
                     len, a);
            continue;
        }
        if (n == cap) {
            size_t nc = cap ? 2 * cap : 8;
            struct override *p = realloc(ov, nc * sizeof *p);
            if (!p) {
                ld->oom = true;
                break;
            }
            ov = p;
            cap = nc;
        }
        struct sbuf item = {0};
        sb_putn(&item, key, strlen(key));
        sb_putc(&item, '=');
        sb_putn(&item, vs, (size_t)(b - vs));
        ov[n] = (struct override){k, sb_finish(&item), strlen(key), false};
        if (!ov[n].item) {
            ld->oom = true;
            break;
        }
        n++;
    }
    *out = ov;
    return n;
}

/* Apply the overrides to text (§9.3); set the line origins in ld. The new text, or NULL (oom). */
static char *apply_overrides(struct load *ld, const char *text, struct override *ov, size_t nov,
                             unsigned char **cmdline_line)
{
    int nlines = count_lines(text);
    unsigned char *inside = calloc((size_t)nlines + 2, 1);
    *cmdline_line = NULL;
    if (!inside)
        return NULL;
    /* which lines start inside a block comment or a string: those never match */
    /* and lines that start inside a section or a list: -c sets global keys only */
    struct lexer lx = {.s = text, .line = 1, .inside = inside, .ninside = nlines};
    struct token t;
    int depth = 0, last = 1;
    do {
        lex_raw(&lx, &t);
        for (int l = last + 1; l <= t.line && l <= nlines; l++)
            if (depth > 0)
                inside[l] = 1;
        if (t.line > last)
            last = t.line;
        if (t.kind == TK_LBRACE)
            depth++;
        else if (t.kind == TK_RBRACE && depth > 0)
            depth--;
        tok_free(&t);
    } while (t.kind != TK_EOF);

    struct sbuf out = {0};
    int line = 1;
    for (const char *p = text; *p; line++) {
        const char *eol = strchr(p, '\n');
        const char *next = eol ? eol + 1 : p + strlen(p);
        const char *q = p;
        while (blank(*q))
            q++;
        int hit = -1;
        if (!inside[line]) {
            for (size_t j = 0; j < nov; j++) {
                const char *k = ov[j].item;
                size_t kl = ov[j].keylen;
                if (strncmp(q, k, kl) == 0 && strchr(" \t=\r\n", q[kl])) /* also matches '\0' */
                    hit = (int)j;
            }
        }
        if (hit >= 0) {
            for (size_t j = 0; j < nov; j++)
                if (ov[j].keylen == ov[hit].keylen &&
                    strncmp(ov[j].item, ov[hit].item, ov[j].keylen) == 0)
                    ov[j].matched = true;
            inside[line] = 2; /* reuse the array: 2 = replaced from the command line */
            sb_putn(&out, p, (size_t)(q - p));
            sb_puts(&out, ov[hit].item);
            sb_putc(&out, '\n');
        } else {
            sb_putn(&out, p, (size_t)(next - p));
            if (!eol && nov > 0)
                sb_putc(&out, '\n');
            inside[line] = 0;
        }
        p = next;
    }
    ld->file_lines = *text ? line - 1 : 0;
    for (size_t j = 0; j < nov; j++) {
        if (ov[j].matched)
            continue;
        ld->appended = true;
        sb_puts(&out, "#--tape-options added\n");
        sb_puts(&out, ov[j].item);
        sb_putc(&out, '\n');
    }
    for (int l = 1; l <= nlines; l++)
        inside[l] = inside[l] == 2;
    *cmdline_line = inside;
    ld->cmdline_line = inside;
    ld->nlines = nlines;
    return sb_finish(&out);
}

/* ------------------------------------------------------------------------------------------------
 * Load
 * ---------------------------------------------------------------------------------------------- */

void ts_tape_clear(ts_tape *t)
{
    if (!t)
        return;
    free(t->text);
    free(t->path);
    memset(t, 0, sizeof *t);
}

/* One note per reason naming the KIND_IGNORED keys the tape sets (in the order of the key table),
 * at the line of the first of them; each key is named once. */
static void note_ignored(struct load *ld, const struct scan_result *sr)
{
    bool done[NKEYS] = {false};
    for (int k = 0; k < NKEYS; k++) {
        if (done[k] || KEYS[k].kind != KIND_IGNORED || !sr->vals[k].set)
            continue;
        char list[256] = "";
        int n = 0, line = sr->vals[k].line;
        for (int j = k; j < NKEYS; j++) {
            const struct keyval *kv = &sr->vals[j];
            if (KEYS[j].kind != KIND_IGNORED || !kv->set || strcmp(KEYS[j].text, KEYS[k].text) != 0)
                continue;
            done[j] = true;
            strcat(list, n++ ? ", " : "");
            strcat(list, KEYS[j].name);
            if (kv->line < line)
                line = kv->line;
        }
        note_at(ld, origin_of_line(ld, line), "%s %s %s accepted and ignored (%s)",
                n > 1 ? "keys" : "key", list, n > 1 ? "are" : "is", KEYS[k].text);
    }
}

/* path: the file to hand to cfg_parse when the effective text is the file's text, else NULL. */
static int load(const char *name, const char *text, const char *path, const char *overrides,
                ts_tape *t, FILE *err)
{
    struct load ld = {.name = name};
    struct scan_result *sr = calloc(1, sizeof *sr);
    struct override *ov = NULL;
    size_t nov = 0;
    unsigned char *cmdline_line = NULL;
    char *effective = NULL;
    bool ok[NKEYS];
    int rc = TS_TAPE_BAD_INPUT;

    memset(t, 0, sizeof *t);
    ts_params_defaults(&t->p);
    if (!sr) {
        ld.oom = true;
        goto done;
    }

    /* 1-2: overrides and the effective text */
    nov = parse_overrides(&ld, overrides, &ov);
    effective = apply_overrides(&ld, text, ov, nov, &cmdline_line);
    if (!effective) {
        ld.oom = true;
        goto done;
    }
    if (nov > 0)
        path = NULL; /* libconfuse must see the text with the overrides */

    /* 3: scanner */
    scan(&ld, effective, sr);
    if (ld.oom)
        goto done;
    bool scan_clean = ld.nerrors == 0;

    /* 4: libconfuse */
    ld.lc_report = scan_clean;
    int lrc = lc_parse(&ld, path, effective, sr, scan_clean);
    if (lrc == -2) {
        ld.oom = true;
        goto done;
    }
    if (lrc == -1) {
        error_at(&ld, (struct origin){0, false}, "cannot read tape: %s", strerror(errno));
        rc = TS_TAPE_IO_ERROR;
        goto done;
    }
    if (lrc == 1 && scan_clean && ld.lc_errors == 0)
        error_at(&ld, (struct origin){0, false}, "libconfuse could not parse the tape");

    /* 5: notes, range checks, cross-key checks */
    if (sr->nlegacy > 0) {
        char list[160] = "";
        for (int j = 0; j < sr->nlegacy; j++) {
            strcat(list, j ? ", " : "");
            strcat(list, KEYS[sr->legacy[j]].name);
        }
        note_at(&ld, origin_of_line(&ld, sr->legacy_line),
                "%s %s %s accepted and ignored (single-core program)",
                sr->nlegacy > 1 ? "keys" : "key", list, sr->nlegacy > 1 ? "are" : "is");
    }
    note_ignored(&ld, sr);
    for (int k = 0; k < NKEYS; k++) {
        const struct keyval *kv = &sr->vals[k];
        ok[k] = !kv->set || kv->valid;
        if (kv->set && kv->valid) {
            int before = ld.nerrors;
            check_key(&ld, k, kv);
            ok[k] = ld.nerrors == before;
        }
    }
    /* store what is valid (also on error, for the cross-key checks); of the two spellings of the
     * adhesion cutoff the one set last wins */
    for (int k = 0; k < NKEYS; k++) {
        const struct keyval *kv = &sr->vals[k];
        if (!kv->set || !ok[k])
            continue;
        if (k == K_ADHCUT || k == K_ADHCUT_ALIAS) {
            int other = k == K_ADHCUT ? K_ADHCUT_ALIAS : K_ADHCUT;
            if (sr->vals[other].set && sr->vals[other].seq > kv->seq)
                continue;
        }
        store(&t->p, k, &kv->v);
    }
    bool have_species = false;
    for (size_t j = 0; j < sr->nsecs; j++) {
        struct section *sec = &sr->secs[j];
        have_species |= sec->kind == SEC_SPECIES;
        for (int k = 0; k < NSKEYS; k++) {
            struct keyval *kv = &sec->vals[k];
            if (kv->set && kv->valid) {
                int before = ld.nerrors;
                check_spec(&ld, &SKEYS[k], -1, kv);
                kv->valid = ld.nerrors == before;
            }
        }
    }
    check_cross(&ld, sr->vals, ok, &t->p, have_species);

    /* 6: species, binding, conversions; then the core's own check of the species table */
    int sp_line[TS_MAX_SPECIES];
    build_species(&ld, sr, ok, &t->p, sp_line);
    build_binding(&ld, sr, ok, &t->p);
    build_scheme(&ld, sr, ok, &t->p);
    build_conversions(&ld, sr, ok, &t->p);
    if (ld.nerrors == 0) {
        int which = -1;
        const char *problem = ts_params_check_species(&t->p, &which);
        bool sp = which >= 0 && which < TS_MAX_SPECIES;
        if (problem)
            error_at(&ld, origin_of_line(&ld, sp ? sp_line[which] : 0), "%s%s%s%s",
                     sp ? "species '" : "", sp ? t->p.species[which].name : "", sp ? "': " : "",
                     problem);
    }
    if (ld.oom)
        goto done;

    if (ld.nerrors == 0) {
        t->text = effective;
        effective = NULL;
        t->path = dup_string(name);
        if (!t->path)
            ld.oom = true;
        else
            rc = TS_TAPE_OK;
    }

done:
    if (ld.oom) {
        error_at(&ld, (struct origin){0, false}, "out of memory");
        rc = TS_TAPE_IO_ERROR;
    }
    flush_diags(&ld, err);
    scan_result_free(sr);
    for (size_t j = 0; j < nov; j++)
        free(ov[j].item);
    free(ov);
    free(effective);
    free(cmdline_line);
    if (rc != TS_TAPE_OK)
        ts_tape_clear(t);
    return rc;
}

int ts_tape_load_text(const char *name, const char *text, const char *overrides, ts_tape *t,
                      FILE *err)
{
    if (!name)
        name = "<tape>";
    if (!t || !text) {
        if (err)
            fprintf(err, "%s: error: no tape text\n", name);
        if (t)
            memset(t, 0, sizeof *t);
        return TS_TAPE_IO_ERROR;
    }
    return load(name, text, NULL, overrides, t, err);
}

int ts_tape_load(const char *path, const char *overrides, ts_tape *t, FILE *err)
{
    if (t)
        memset(t, 0, sizeof *t);
    if (!path || !t) {
        if (err)
            fprintf(err, "error: no tape path given\n");
        return TS_TAPE_IO_ERROR;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        if (err)
            fprintf(err, "%s: error: cannot open tape: %s\n", path, strerror(errno));
        return TS_TAPE_IO_ERROR;
    }
    struct sbuf b = {0};
    char chunk[8192];
    size_t n;
    while ((n = fread(chunk, 1, sizeof chunk, f)) > 0)
        sb_putn(&b, chunk, n);
    int read_errno = errno;
    bool failed = ferror(f) != 0;
    fclose(f);
    char *text = sb_finish(&b);
    if (failed || !text) {
        if (err)
            fprintf(err, "%s: error: cannot read tape: %s\n", path,
                    failed ? strerror(read_errno) : "out of memory");
        free(text);
        return TS_TAPE_IO_ERROR;
    }
    size_t len = b.len;
    if (strlen(text) != len) {
        int line = 1;
        for (const char *c = text; *c; c++)
            line += *c == '\n';
        if (err)
            fprintf(err, "%s:%d: error: the tape contains a NUL byte (not a text file?)\n", path,
                    line);
        free(text);
        return TS_TAPE_BAD_INPUT;
    }
    int rc = load(path, text, path, overrides, t, err);
    free(text);
    return rc;
}
