/* SPDX-License-Identifier: GPL-3.0-or-later
 * geometry: per-triangle cache (normal, area, volume, corner cotangents, corner rows) and the vertex
 * curvature scheme. The cotangent scheme (reference-model.md §3.1) is written as a sum over the star's
 * triangles: triangle (i, a, b) adds cot(b)/2 (x_a - x_i) + cot(a)/2 (x_b - x_i) to the curvature
 * vector and (cot(b) |x_a - x_i|^2 + cot(a) |x_b - x_i|^2)/8 to the circumcentric dual area, which is
 * the reference's per-edge sum regrouped. Each triangle caches these contributions for its three
 * corners in fixed point (v->tfix), so a vertex's curvature is an exact integer sum over its star
 * (v->vfix), and a vertex move recomputes only the triangles it changes and updates the sums of the
 * ring by their differences (docs/performance.md). The other schemes are in schemes.c
 * (docs/physics.md, "Curvature schemes"). */
#include "geometry.h"

#include <string.h>

#include "schemes.h"

void ts_geom_fix_saturate(ts_v4d r[4])
{
    for (int k = 0; k < 4; k++)
        for (int l = 0; l < 4; l++) {
            const double e = r[k][l];
            r[k][l] = e != e ? 0.0 : e > TS_FIX_LIMIT ? TS_FIX_LIMIT : e < -TS_FIX_LIMIT ? -TS_FIX_LIMIT : e;
        }
}

bool ts_geom_triangle(ts_vesicle *v, int32_t t)
{
    return ts_geom_triangle_inline(v, t);
}

void ts_geom_triangle_shape(const ts_vesicle *v, int32_t t, double normal[3], double cot[3])
{
    const int32_t *T = v->m.tri[t];
    ts_tri_geom g;
    ts_tri_fix f;
    int64_t af[3];
    ts_geom_tri_compute(v->m.x[T[0]], v->m.x[T[1]], v->m.x[T[2]], false, &g, &f, af);
    if (normal) memcpy(normal, g.normal, sizeof g.normal);
    if (cot) memcpy(cot, g.cot, sizeof g.cot);
}

/* Cotangent scheme with the circumcentric dual area (REF §3.1): the star sums, exact in fixed point. */
void ts_geom_star_sum(const ts_vesicle *v, int32_t i, ts_star_fix *S)
{
    const ts_mesh *m = &v->m;
    const bool angles_on = ts_geom_needs_angles(v);
    memset(S, 0, sizeof *S);
    for (int j = 0; j < m->nn[i]; j++) {
        const int32_t t = m->star[i][j];
        const int c = ts_geom_corner_of(m->tri[t], i);
        ts_fix4_add(S->s, v->tfix[t].rows[c]);
        ts_fix4_add(S->s + 4, v->tfix[t].rows[3]);
        if (angles_on) S->s[7] += v->tafix[t][c];
    }
}

static void vertex_cotan(ts_vesicle *v, int32_t i)
{
    const bool angles_on = ts_geom_needs_angles(v);
    ts_geom_star_corners(v, i);
    ts_geom_star_sum(v, i, &v->vfix[i]);
    ts_vtx_geom g;
    ts_geom_vertex_eval(&v->vfix[i], angles_on, &g);
    ts_geom_vertex_store(v, i, &g, angles_on);
}

void ts_geom_vertex(ts_vesicle *v, int32_t i)
{
    switch (v->p.scheme) {
    case TS_SCHEME_COTAN_MIXED:
    case TS_SCHEME_JULICHER:
        ts_scheme_vertex(v, i);
        break;
    case TS_SCHEME_COTAN:
    default:
        vertex_cotan(v, i);
        break;
    }
}
