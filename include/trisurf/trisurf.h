/* SPDX-License-Identifier: GPL-3.0-or-later
 * trisurf: the public C API of libtrisurf (docs/api.md). A simulation is an opaque handle, ts_sim,
 * created from a tape file, from tape text (or parameters as key=value overrides) or from a restart
 * file; it is stepped by sweeps, read through structs the library fills field by field and through
 * copies into the caller's buffers, written as VTU snapshots and restart files, and destroyed.
 *
 * Nothing here exposes the simulator's internal data layout (src/): this header needs only the C
 * standard library, compiles as C11 and C++, and is the whole interface that libtrisurf.so exports.
 *
 * ABI note (docs/api.md, "ABI policy"):
 *  - Stable within one TRISURF_ABI_VERSION (the SONAME is libtrisurf.so.<TRISURF_ABI_VERSION>): the
 *    function signatures, the enum values, and the leading fields of ts_sim_def, ts_sim_info and
 *    ts_observables. New functions, new enum values at the end and new struct fields at the end may be
 *    added without a new ABI version: every struct is passed with its size (ts_sim_def.struct_size, the
 *    size argument of the getters), and the library reads or fills only the fields that size covers.
 *  - Anything else (removing or reordering fields, changing a meaning) raises TRISURF_ABI_VERSION.
 *  - Restart files carry their own format version (docs/restart-format.md), independent of the ABI.
 *
 * Threads: a handle must not be used by two threads at once; different handles may be used in
 * parallel. ts_sim_create serialises the reading of tapes (libconfuse's scanner is not reentrant). */
#ifndef TRISURF_TRISURF_H
#define TRISURF_TRISURF_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Version of the headers. ts_version_number() and ts_version_string() give the library's. */
#define TRISURF_VERSION_MAJOR 0
#define TRISURF_VERSION_MINOR 1
#define TRISURF_VERSION_PATCH 0
#define TRISURF_VERSION_NUMBER \
    (TRISURF_VERSION_MAJOR * 10000 + TRISURF_VERSION_MINOR * 100 + TRISURF_VERSION_PATCH)
/* Binary interface generation; the shared library's SONAME is libtrisurf.so.TRISURF_ABI_VERSION. */
#define TRISURF_ABI_VERSION 0

/* Marks the exported functions. The library is built with hidden visibility, so only these are
 * visible in libtrisurf.so. */
#if defined(_WIN32) && defined(TRISURF_BUILDING_SHARED)
#define TRISURF_API __declspec(dllexport)
#elif defined(__GNUC__) || defined(__clang__)
#define TRISURF_API __attribute__((visibility("default")))
#else
#define TRISURF_API
#endif

/* ------------------------------------------------------------------------------------------------
 * Version */

/* TRISURF_VERSION_NUMBER of the library actually linked (may differ from the header's with a shared
 * library). */
TRISURF_API int ts_version_number(void);

/* "MAJOR.MINOR.PATCH (revision)", revision being the git description of the build; static storage. */
TRISURF_API const char *ts_version_string(void);

/* TRISURF_ABI_VERSION of the library actually linked. */
TRISURF_API int ts_abi_version(void);

/* ------------------------------------------------------------------------------------------------
 * Errors. Every function that can fail returns a ts_status; on failure the handle's ts_sim_last_error
 * holds a message (for a bad tape: every error, one per line, "file:line: error: key 'k': ..."). */

typedef enum ts_status {
    TS_OK = 0,
    TS_ERR_IO = 1,       /* a file cannot be opened, read or written (the message names it) */
    TS_ERR_INPUT = 2,    /* bad tape, override or parameter (the message names file, line and key) */
    TS_ERR_FORMAT = 3,   /* a restart file refused: not one, truncated, corrupt, another version */
    TS_ERR_NOMEM = 4,    /* out of memory */
    TS_ERR_ARGUMENT = 5, /* misuse: NULL pointer, buffer too small, unknown enum value, bad count */
    TS_ERR_INTERNAL = 6  /* an internal inconsistency (a bug: please report it) */
} ts_status;

/* A short static description of a status ("ok", "I/O error", ...); "unknown status" otherwise. */
TRISURF_API const char *ts_strerror(ts_status status);

/* ------------------------------------------------------------------------------------------------
 * Creation and destruction */

/* An opaque simulation: the vesicle, its random-number generator and its place in the tape's
 * schedule. Owned by the caller from ts_sim_create to ts_sim_destroy. */
typedef struct ts_sim ts_sim;

/* What to create a simulation from. Start from ts_sim_default_def(), then set exactly one source:
 * tape_path, tape_text or restart_path. */
typedef struct ts_sim_def {
    size_t struct_size;       /* sizeof(ts_sim_def) as the caller compiled it (set by the default) */
    const char *tape_path;    /* a tape file (docs/tape.md), or NULL */
    const char *tape_text;    /* tape text in memory, or NULL; "" gives the defaults of docs/tape.md */
    const char *tape_name;    /* name of tape_text in messages (default "<tape text>") */
    const char *restart_path; /* a restart file written by ts_sim_write_restart or by the trisurf
                                 program (its dump.bin), or NULL: continues that run exactly */
    const char *overrides;    /* "key=value,key=value" applied to the tape as trisurf -c does, or NULL
                                 (not allowed with restart_path) */
    uint64_t seed;            /* non-zero: the seed, whatever the tape's random_seed says; 0: the
                                 tape's random_seed, or one from the clock if that is 0 too (see
                                 ts_sim_info.seed). Ignored with restart_path */
    char *error;              /* if not NULL: a failed ts_sim_create copies its message here ... */
    size_t error_size;        /* ... at most error_size bytes, NUL included (truncated) */
} ts_sim_def;

/* The defaults: no source, no overrides, seed from the tape, no error buffer. */
static inline ts_sim_def ts_sim_default_def(void)
{
    ts_sim_def d;
    d.struct_size = sizeof(ts_sim_def);
    d.tape_path = NULL;
    d.tape_text = NULL;
    d.tape_name = NULL;
    d.restart_path = NULL;
    d.overrides = NULL;
    d.seed = 0;
    d.error = NULL;
    d.error_size = 0;
    return d;
}

/* Create a simulation. From a tape: the tape is read and checked (every error reported), the vesicle
 * built (bipyramid, CMC placement with the run's generator) and centred, exactly as `trisurf` starts a
 * run. From a restart file: the stored state, generator and schedule position. On success *sim is the
 * new handle; on failure *sim is NULL, the message is copied into def->error (if given) and the status
 * says why: TS_ERR_IO (missing or unreadable file), TS_ERR_INPUT (bad tape or override: the message
 * names file:line and the key), TS_ERR_FORMAT (restart file refused), TS_ERR_NOMEM, TS_ERR_ARGUMENT
 * (no source or several, overrides with a restart, def or sim NULL, struct_size too small). */
TRISURF_API ts_status ts_sim_create(const ts_sim_def *def, ts_sim **sim);

/* Free everything the handle owns. NULL is accepted. */
TRISURF_API void ts_sim_destroy(ts_sim *sim);

/* The message of the last call on sim: "" after a call that succeeded. Valid until the next call on
 * sim or its destruction. sim NULL gives a static message saying so. */
TRISURF_API const char *ts_sim_last_error(const ts_sim *sim);

/* ------------------------------------------------------------------------------------------------
 * Running */

/* Run `sweeps` Monte Carlo sweeps (each: N vertex moves and 3N bond flips) along the tape's schedule,
 * as the trisurf program does: every mcsweeps sweeps completes an outer iteration, after which the
 * vesicle is recentred (and the volume/area targets follow when those constraints are off); a tape's
 * mid-run conversions happen at the start of their iteration. So stepping a fresh simulation by
 * k * mcsweeps gives the state of the program after k iterations, bit for bit. The schedule is not
 * bounded by the tape's iteration count. sweeps 0 does nothing; negative is TS_ERR_ARGUMENT. */
TRISURF_API ts_status ts_sim_step(ts_sim *sim, long sweeps);

/* ------------------------------------------------------------------------------------------------
 * Reading the state. The getters take the size of the caller's struct and fill only the fields it
 * covers (pass sizeof(struct)); a size smaller than the first version of the struct is
 * TS_ERR_ARGUMENT. */

/* Sizes and schedule. */
typedef struct ts_sim_info {
    int32_t vertices, bonds, triangles; /* N, 3(N - 2), 2(N - 2) */
    int32_t species;                    /* kinds of vertex (species 0: bare membrane) */
    uint64_t seed;                      /* the run's seed (resolved: never 0) */
    long mcsweeps;                      /* sweeps per outer iteration (tape) */
    long inititer, iterations;          /* the tape's schedule (the program's run length) */
    long iteration;                     /* current outer iteration (0-based: completed ones) */
    long sweep_in_iteration;            /* sweeps of the current iteration already done */
    uint64_t sweeps_done;               /* sweeps over the whole history of the run */
} ts_sim_info;

TRISURF_API ts_status ts_sim_get_info(ts_sim *sim, ts_sim_info *info, size_t size);

/* Observables of the current state (the columns of statistics.csv, docs/output.md). Energies in k_BT,
 * lengths in units of the minimal bond length. Move counts are since the creation of the run (a restart
 * keeps them). */
typedef struct ts_observables {
    double volume;             /* enclosed volume */
    double area;               /* total membrane area */
    double volume_target;      /* V0 of the volume constraint (the current volume when it is off) */
    double area_target;        /* A0 of the area constraint (likewise) */
    double energy_total;       /* sum of the terms below */
    double energy_bending;
    double energy_binding;
    double energy_adhesion;
    double energy_pressure;    /* -p V (pswitch only) */
    double energy_stretching;
    double active_work;        /* work of the active forces on accepted moves since creation */
    double gyration[3];        /* eigenvalues of the gyration tensor, ascending */
    double center_of_mass[3];
    uint64_t vertex_attempts, vertex_accepted;
    uint64_t flip_attempts, flip_accepted;
    int32_t cmc;               /* CMC vertices (species other than 0) */
    int32_t clusters;          /* CMC clusters (connected through mesh bonds, single vertices count) */
    int32_t largest_cluster;   /* CMC in the largest cluster */
    double mean_cluster_size;  /* cmc / clusters (the paper's <N>; 0 without CMC) */
    double weighted_cluster_size; /* sum N_i^2 / sum N_i */
} ts_observables;

TRISURF_API ts_status ts_sim_get_observables(ts_sim *sim, ts_observables *obs, size_t size);

/* Copies of the mesh arrays into the caller's buffers; `count` is the number of elements the buffer
 * holds (not bytes), and must be at least the number written (TS_ERR_ARGUMENT otherwise, nothing
 * written). Vertex, bond and triangle numbering is the one of the VTU snapshot and the restart file. */

/* 3 N doubles: x, y, z of each vertex. */
TRISURF_API ts_status ts_sim_copy_positions(ts_sim *sim, double *xyz, size_t count);

/* 3 (2N - 4) vertex indices: each triangle counter-clockwise seen from outside (right-hand normal
 * pointing out of the vesicle). */
TRISURF_API ts_status ts_sim_copy_triangles(ts_sim *sim, int32_t *tri, size_t count);

/* 2 (3N - 6) vertex indices: the ends of each bond. */
TRISURF_API ts_status ts_sim_copy_bonds(ts_sim *sim, int32_t *bond, size_t count);

/* N species indices (0 = bare membrane). */
TRISURF_API ts_status ts_sim_copy_species(ts_sim *sim, int32_t *species, size_t count);

/* Per-vertex quantities (named as the VTU arrays of docs/output.md). */
typedef enum ts_vertex_field {
    TS_FIELD_AREA = 0,                  /* vertex (dual) area: vertex_area */
    TS_FIELD_MEAN_CURVATURE = 1,        /* H = (C1 + C2) / 2: mean_curvature */
    TS_FIELD_SPONTANEOUS_CURVATURE = 2, /* c0: spontaneous_curvature */
    TS_FIELD_BENDING_MODULUS = 3,       /* kappa: bending_modulus */
    TS_FIELD_BENDING_ENERGY = 4,        /* bending_energy */
    TS_FIELD_ADHESION_ENERGY = 5,       /* adhesion_energy */
    TS_FIELD_BINDING_STRENGTH = 6,      /* w: bonding_strength */
    TS_FIELD_FORCE = 7,                 /* active force magnitude f: direct_force */
    TS_FIELD_NORMAL_X = 8,              /* outward unit normal, x (normal) */
    TS_FIELD_NORMAL_Y = 9,
    TS_FIELD_NORMAL_Z = 10
} ts_vertex_field;

/* N doubles of one per-vertex quantity. */
TRISURF_API ts_status ts_sim_copy_vertex_field(ts_sim *sim, ts_vertex_field field, double *out,
                                               size_t count);

/* ------------------------------------------------------------------------------------------------
 * Files. Both are written atomically (path.tmp, then renamed): path holds either the old file or the
 * complete new one. */

/* A VTU snapshot, as the program's timestep_NNNNNN.vtu (ParaView; `trisurf --restore-from-vtk`). */
TRISURF_API ts_status ts_sim_write_vtu(ts_sim *sim, const char *path);

/* A restart file (docs/restart-format.md): the complete state, generator and schedule position.
 * ts_sim_create with restart_path continues bit for bit; the trisurf program continues it too (as the
 * dump.bin of its folder). path.prev keeps the file it replaces. */
TRISURF_API ts_status ts_sim_write_restart(ts_sim *sim, const char *path);

/* The effective tape text of the run (overrides applied); owned by sim, valid until destruction. */
TRISURF_API const char *ts_sim_tape_text(const ts_sim *sim);

#ifdef __cplusplus
}
#endif

#endif
