/* SPDX-License-Identifier: GPL-3.0-or-later
 * schemes: the curvature schemes other than the REF cotangent one (issue 6, docs/physics.md
 * "Curvature schemes"), and the triangle-shape test of prevent_obtuse (reference-model.md §3.2).
 *
 * Both schemes read the positions and the cached triangle normals and areas (v->tnormal, v->tarea:
 * ts_geom_triangle first for every triangle that changed) and nothing else of the cotangent caches.
 * A vertex's result depends on its own star only (its triangles and, for the dihedral angles, pairs
 * of them), so the locality of the moves is that of the cotangent scheme. */
#ifndef TS_CORE_SCHEMES_H
#define TS_CORE_SCHEMES_H

#include <stdbool.h>
#include <stdint.h>

#include "vesicle.h"

/* Recompute v->vr[i].area, v->vr[i].curv (integrated signed A_i (C1 + C2), positive on a sphere),
 * v->vr[i].normal (outward: minus the normalised sum of the star's inward triangle normals),
 * v->gauss[i] (curvature_model 1 and 2: (2 pi - angle sum) / A_i) and v->scorner[i], for
 * v->p.scheme TS_SCHEME_COTAN_MIXED or TS_SCHEME_JULICHER (any other value: TS_SCHEME_JULICHER's
 * barycentric area with the cotangent curvature vector is not a scheme; the caller dispatches). */
void ts_scheme_vertex(ts_vesicle *v, int32_t i);

/* The Juelicher scheme caches l theta per edge (v->tedge, in both triangles of the edge): after the
 * triangles that changed have been recomputed (ts_geom_triangle) and before their vertices are
 * (ts_geom_vertex), the edges whose dihedral angle changed must be recomputed with the functions
 * below. Other schemes keep no edge cache. */
static inline bool ts_scheme_has_edges(const ts_vesicle *v)
{
    return v->p.scheme == TS_SCHEME_JULICHER;
}

/* Recompute the cached l theta of edge (u, w) (an edge of the mesh) in both its triangles. The value
 * is computed from the end with the lower index, so it does not depend on the order of u and w. */
void ts_scheme_edge(ts_vesicle *v, int32_t u, int32_t w);

/* The 2 nn edges whose dihedral angle depends on the star triangles of vertex i: (i, ring[j]) and
 * (ring[j], ring[j+1]). */
void ts_scheme_star_edges(ts_vesicle *v, int32_t i);

/* Every edge (a full recomputation). */
void ts_scheme_all_edges(ts_vesicle *v);

/* Number of triangle edge slots whose cached value differs from a recomputation (tests). */
int32_t ts_scheme_check_edges(const ts_vesicle *v);

/* Name of a scheme as the tape spells it ("cotangent", "cotangent_mixed", "julicher"), or NULL. */
const char *ts_scheme_name(ts_scheme s);

/* True if the triangle with corners a, b, c is right or obtuse: l_a^2 + l_b^2 <= l_c^2 for some
 * permutation of its squared side lengths (the field's check_vertex_triangle_obtuse). A degenerate
 * triangle counts as obtuse. */
static inline bool ts_tri_right_or_obtuse(const double *a, const double *b, const double *c)
{
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double z[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
    double la = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    double lb = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    double lc = z[0] * z[0] + z[1] * z[1] + z[2] * z[2];
    return la + lb <= lc || la + lc <= lb || lb + lc <= la;
}

#endif
