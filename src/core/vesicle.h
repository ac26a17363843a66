/* SPDX-License-Identifier: GPL-3.0-or-later
 * vesicle: the complete simulation state of one run: mesh, per-vertex properties, cached geometry and
 * energies, running totals, move counters and the spatial hash. Plain arrays by index, so a checkpoint
 * is a set of arrays and nothing needs pointer fix-up. Never prints, opens files or exits. */
#ifndef TS_CORE_VESICLE_H
#define TS_CORE_VESICLE_H

#include <stdbool.h>
#include <stdint.h>

#include "mesh.h"
#include "params.h"
#include "spatial.h"

typedef struct ts_rng ts_rng;

typedef struct ts_force_ws ts_force_ws; /* scratch of the force models (force.h) */

/* Why a move was rejected (or accepted). */
typedef enum {
    TS_MOVE_ACCEPTED = 0,
    TS_REJ_BOND_LENGTH,   /* vertex: a bond outside (1, dmax]; flip: new bond longer than dmax */
    TS_REJ_SELF_AVOID,    /* vertex: another vertex within distance 1 */
    TS_REJ_FLOOR,         /* vertex: below the adhesion floor */
    TS_REJ_TOPOLOGY,      /* flip: end vertices already neighbours */
    TS_REJ_VALENCE,       /* flip: valence would leave [TS_MIN_VALENCE, TS_MAX_VALENCE] */
    TS_REJ_VOLUME,        /* constvolswitch = 2 tolerance */
    TS_REJ_AREA,          /* constareaswitch = 2 tolerance */
    TS_REJ_NONFINITE,     /* the energy change was NaN or infinite (FIX D3) */
    TS_REJ_METROPOLIS,
    TS_REJ_OBTUSE,        /* prevent_obtuse: a triangle of the new state would be right or obtuse (after
                           * the other hard tests; appended so that earlier values keep their numbers) */
    TS_REJ_COUNT
} ts_move_result;

typedef struct ts_counters {
    uint64_t vertex_attempts;
    uint64_t vertex_result[TS_REJ_COUNT];
    uint64_t flip_attempts;
    uint64_t flip_result[TS_REJ_COUNT];
    double work;          /* active work done on accepted moves, sum of f g (e . dx) */
} ts_counters;

/* The per-vertex caches and properties a vertex move reads for every vertex of a star, in one 64-byte
 * record on a 64-byte boundary: a star then costs one cache line per vertex instead of six
 * (docs/performance.md, round 8). */
typedef struct ts_vrec {
    double normal[3];      /* outward unit normal */
    double area;           /* vertex (dual) area A_i */
    double curv;           /* integrated signed mean curvature A_i (C1 + C2) */
    double ebend;          /* bending energy (kappa/2)(C1+C2-c0)^2 A (+ Gaussian term) */
    double kappa;          /* bending modulus (a property, set from the species or by a restore) */
    double c0;             /* spontaneous curvature (a property, likewise) */
} ts_vrec;
_Static_assert(sizeof(ts_vrec) == 64, "ts_vrec is one cache line");
/* Doubles from one vertex record to the next: the stride of one field read or written as an array. */
#define TS_VREC_STRIDE (sizeof(ts_vrec) / sizeof(double))

typedef struct ts_vesicle {
    ts_mesh m;
    ts_params p;           /* copy of the parameters in force */

    /* per-vertex properties (set at creation from species, or by a restore) */
    uint8_t *species;
    uint8_t *type;
    double *w, *f, *kappa2, *adw;
    /* c0, kappa (properties) and area, curv, normal, ebend (caches) of vertex i: vr[i] */
    ts_vrec *vr;

    /* per-vertex caches */
    double *gauss;         /* Gaussian curvature K_i (only with curvature_model 1/2) */
    double (*fdir)[3];     /* active force direction times inhibition, accepted state */
    double *eadh;          /* adhesion energy */
    uint8_t (*scorner)[TS_MAX_VALENCE]; /* corner (0-2) of vertex i in triangle star[i][j]; with the
                                         * triangles, written by ts_geom_vertex */
    struct ts_star_fix *vfix; /* star sums of vertex i in fixed point (cotangent scheme; geometry.h): the
                               * exact sum of its star's tfix contributions */
    /* per-triangle caches */
    double (*tnormal)[3];  /* inward unit normal; kept only for the schemes that read it (not the cotangent
                            * scheme, whose normals are in tfix); ts_geom_triangle_shape computes it */
    double *tarea;
    double *tvol;          /* signed volume of the tetrahedron with the origin */
    double (*tangle)[3];   /* corner angles (only with curvature_model 1/2) */
    struct ts_tri_fix *tfix; /* fixed-point contributions of triangle t to the star sums of its corners:
                              * curvature vector and circumcentric dual area per corner, normal
                              * (cotangent scheme; geometry.h) */
    int64_t (*tafix)[3];   /* fixed-point corner angles (only with curvature_model 1/2) */
    double *estretch;      /* stretching energy */
    double (*tedge)[3];    /* Juelicher scheme only: l theta of the edge of triangle t opposite its corner k
                            * (both triangles of an edge hold the same bits; src/core/schemes.c) */

    /* per-bond */
    double *ebind;

    /* topology caches for the bond flip (rebuilt by ts_vesicle_refresh, kept by accepted flips) */
    int32_t (*bquad)[4];   /* bond b's ends as in m.bond[b], then the two vertices opposite it (the
                            * third corners of its two triangles, in no particular order) */
    uint8_t *bflip;        /* outcome of the cheap tests of a flip of b (TS_FLIP_* bits), kept by accepted
                            * vertex moves and flips: a rejected attempt reads one byte */
    int32_t (*tbond)[3];   /* bond of the edge of triangle t opposite its corner k */

    /* running totals and constraint targets */
    double volume, total_area;
    double V0, A0, epsvol, epsarea;
    double stretch_a0;     /* reference triangle area of the stretching term */
    double fz_total;       /* sum over active vertices of f g e_z, accepted state (force balance, FIX D10) */

    ts_counters count;
    ts_spatial grid;
    bool look_ahead;       /* the sweep's vertex moves and flips prefetch the data of the moves ahead
                            * (moves.c); set by ts_vesicle_refresh from the size, TS_LOOK_AHEAD_MIN_NV;
                            * no effect on results */
    bool reference_moves;  /* tests: run the reference vertex move and flip (change in place, recompute,
                            * restore on rejection) instead of the fast paths; same bits (moves.c) */
    ts_force_ws *fws;      /* Vicsek search scratch, owned; written through const ts_vesicle * (force.c) */
} ts_vesicle;

/* From this many vertices the state outgrows the caches and ts_vesicle_refresh sets v->look_ahead
 * (docs/performance.md, round 5: below it the look-ahead costs more than it saves). */
#define TS_LOOK_AHEAD_MIN_NV 12000

/* Create a vesicle from parameters: bipyramid mesh, CMC placement with the run's RNG (species counts
 * from p), all caches computed. Returns 0 on success, -1 on allocation failure, -2 on bad parameters. */
int ts_vesicle_create(ts_vesicle *v, const ts_params *p, ts_rng *rng);

/* Allocate all arrays for a mesh of nv vertices (for restores). Caches are left zero. */
int ts_vesicle_alloc(ts_vesicle *v, const ts_params *p, int32_t nv);
void ts_vesicle_free(ts_vesicle *v);

/* Apply species s's properties to vertex i. */
void ts_vesicle_set_species(ts_vesicle *v, int32_t i, int s);

/* Recompute every cache (triangles, vertices, bonds, adhesion, stretching, the flip's topology caches)
 * and the totals from the positions, topology and properties; rebuild the spatial hash and its
 * neighbour lists. Call it after changing positions, topology or dmax/stepsize from outside the moves.
 * 0 on success, -1 on OOM. */
int ts_vesicle_refresh(ts_vesicle *v);

/* Bits of v->bflip: the valence test of a flip fails (an end has at most TS_MIN_VALENCE neighbours or
 * an opposite vertex TS_MAX_VALENCE), the length test fails (the opposite vertices are farther apart
 * than dmax), the quad is undefined (inconsistent mesh: the flip takes its slow path). */
enum { TS_FLIP_VALENCE = 1, TS_FLIP_FAR = 2, TS_FLIP_UNDEFINED = 4 };

/* The cheap tests of a flip of bond b, as the flip computes them, from its quad, the valences and the
 * positions. Defines v->bflip[b]. */
static inline uint8_t ts_vesicle_bond_flip_status(const ts_vesicle *v, int32_t b)
{
    const int32_t *q = v->bquad[b];
    if (q[2] < 0 || q[3] < 0) return TS_FLIP_UNDEFINED;
    const int32_t *nn = v->m.nn;
    uint8_t st = 0;
    if (nn[q[0]] <= TS_MIN_VALENCE || nn[q[1]] <= TS_MIN_VALENCE || nn[q[2]] >= TS_MAX_VALENCE ||
        nn[q[3]] >= TS_MAX_VALENCE)
        st |= TS_FLIP_VALENCE;
    const double *a = v->m.x[q[2]], *c = v->m.x[q[3]];
    double d0 = a[0] - c[0], d1 = a[1] - c[1], d2 = a[2] - c[2];
    if (d0 * d0 + d1 * d1 + d2 * d2 > v->p.dmax * v->p.dmax) st |= TS_FLIP_FAR;
    return st;
}

/* ts_vesicle_bond_flip_status after a vertex move, which changes positions but not valences: only the
 * length bit of b's cached status can change. */
static inline void ts_vesicle_bond_flip_moved(ts_vesicle *v, int32_t b)
{
    const uint8_t st = v->bflip[b];
    if (st & TS_FLIP_UNDEFINED) return;
    const int32_t *q = v->bquad[b];
    const double *a = v->m.x[q[2]], *c = v->m.x[q[3]];
    double d0 = a[0] - c[0], d1 = a[1] - c[1], d2 = a[2] - c[2];
    const uint8_t far = d0 * d0 + d1 * d1 + d2 * d2 > v->p.dmax * v->p.dmax ? TS_FLIP_FAR : 0;
    v->bflip[b] = (uint8_t)((st & ~TS_FLIP_FAR) | far);
}

/* Check the derived caches that the moves keep incrementally, bit for bit: triangle caches and corner
 * rows against a recomputation from the positions, star corners, triangle edge bonds and bond quads
 * against the topology, flip tests against ts_vesicle_bond_flip_status, and the fixed-point star sums
 * against a sum of the star's contributions. Returns 0 if they agree, else
 * a positive code and a static description in *why (tests). */
int ts_vesicle_check_caches(const ts_vesicle *v, const char **why);

/* Set the constraint targets V0, A0 and the tolerances epsvol, epsarea from the current V and A
 * (reference-model.md §4.5). */
void ts_vesicle_set_targets(ts_vesicle *v);

#endif
