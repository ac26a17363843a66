/* SPDX-License-Identifier: GPL-3.0-or-later
 * spatial: the self-avoidance test, "is any other vertex within distance r of this point", exact and
 * with no fixed box (FIX D2).
 *
 * Every vertex j has a reference position y_j, never farther than delta = skin/2 from its position
 * x_j (invariant A), and a neighbour list L_j that contains every vertex k with |y_j - y_k| <= r0 + skin
 * (invariant B; it may contain more). For a point p with |p - y_i| <= delta, every vertex within r0 of p
 * is then on L_i (triangle inequality: |y_k - y_i| <= delta + r0 + delta), so the test scans one short
 * list. When an accepted move takes x_i farther than delta - reach from y_i (reach: the largest trial
 * displacement), y_i is reset to x_i and the lists touching i are brought up to date, so invariant A
 * holds with room for any trial move and the fallback below is rare. Points far from y_self, and lists
 * that ran out of room, are answered by an unbounded spatial hash of the reference positions (cubic
 * cells of edge r0 + skin hashed into a power-of-two table, buckets index-linked).
 * Whatever answers, the result is the same: a distance computed the same way compared with r^2. */
#ifndef TS_CORE_SPATIAL_H
#define TS_CORE_SPATIAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Room per neighbour list (a list is 8-12 vertices on a membrane with skin 1; folds add more). */
#define TS_SPATIAL_LIST_CAP 23

typedef struct ts_spatial {
    double h, inv_h;      /* cell edge (r0 + skin) and its inverse */
    uint32_t mask;        /* table size - 1 */
    int32_t *head;        /* [table size] first vertex in bucket, -1 if empty */
    int32_t *next, *prev; /* [nv] */
    uint32_t *bucket;     /* [nv] bucket of each vertex's reference position */
    int32_t nv;

    double r0;            /* exclusion distance the lists serve (queries with d2 <= r0^2 use them) */
    double skin;          /* lists hold pairs within r0 + skin of each other */
    double list_r2;       /* (r0 + skin)^2, with a relative margin for rounding */
    double delta2;        /* (skin / 2)^2: a query point this close to y_self may use the list */
    double reset2;        /* (skin / 2 - reach)^2: an accepted move beyond this resets y_i */
    double (*y)[3];       /* [nv] reference positions */
    int32_t (*list)[TS_SPATIAL_LIST_CAP + 1]; /* [nv] list[j][0] = count, or -1 if it ran out of room */
    uint64_t resets;      /* reference resets so far (statistics) */
} ts_spatial;

/* Build the hash and the lists for nv positions, for the exclusion distance r0 and trial moves of at
 * most reach from the current position. Reuses the arrays when the size allows. 0 ok, -1 OOM. */
int ts_spatial_build(ts_spatial *s, const double (*x)[3], int32_t nv, double r0, double reach);
void ts_spatial_free(ts_spatial *s);

/* Bucket of a position. */
uint32_t ts_spatial_bucket_of(const ts_spatial *s, const double p[3]);

/* True if some vertex other than self lies within squared distance d2 of p (|dx|^2 <= d2), d2 <= r0^2
 * (larger values up to (r0 + skin/2)^2 are answered by the hash). self may be -1. */
bool ts_spatial_any_within(const ts_spatial *s, const double (*x)[3], const double p[3], int32_t self,
                           double d2);

/* Vertex i has moved to x[i] (an accepted move): keep the invariants. */
void ts_spatial_update(ts_spatial *s, const double (*x)[3], int32_t i);

#endif
