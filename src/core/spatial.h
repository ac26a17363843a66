/* SPDX-License-Identifier: GPL-3.0-or-later
 * spatial: an unbounded spatial hash of vertex positions for self-avoidance (FIX D2: no fixed box).
 * Cubic cells of edge >= 1 are hashed into a power-of-two table; buckets are index-linked lists. */
#ifndef TS_CORE_SPATIAL_H
#define TS_CORE_SPATIAL_H

#include <stdbool.h>
#include <stdint.h>

typedef struct ts_spatial {
    double h, inv_h;      /* cell edge and its inverse */
    uint32_t mask;        /* table size - 1 */
    int32_t *head;        /* [table size] first vertex in bucket, -1 if empty */
    int32_t *next, *prev; /* [nv] */
    uint32_t *bucket;     /* [nv] bucket of each vertex */
    int32_t nv;
} ts_spatial;

/* Build the hash for nv positions with cell edge h (>= the exclusion distance). 0 ok, -1 OOM. */
int ts_spatial_build(ts_spatial *s, const double (*x)[3], int32_t nv, double h);
void ts_spatial_free(ts_spatial *s);

/* Bucket of a position. */
uint32_t ts_spatial_bucket_of(const ts_spatial *s, const double p[3]);

/* True if some vertex other than self lies within squared distance d2 of p (|dx|^2 <= d2). */
bool ts_spatial_any_within(const ts_spatial *s, const double (*x)[3], const double p[3], int32_t self,
                           double d2);

/* Vertex i has moved to x[i]; update its bucket. */
void ts_spatial_update(ts_spatial *s, const double (*x)[3], int32_t i);

#endif
