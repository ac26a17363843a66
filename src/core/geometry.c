/* SPDX-License-Identifier: GPL-3.0-or-later
 * geometry: per-triangle cache (normal, area, volume, corner cotangents) and the vertex curvature
 * scheme. The cotangent scheme (reference-model.md §3.1) is written as a sum over the star's
 * triangles: triangle (i, a, b) adds cot(b)/2 (x_a - x_i) + cot(a)/2 (x_b - x_i) to the curvature
 * vector and (cot(b) |x_a - x_i|^2 + cot(a) |x_b - x_i|^2)/8 to the circumcentric dual area, which is
 * the reference's per-edge sum regrouped. Corner cotangents come from the cached cross product.
 * Each triangle's contribution is also kept per star slot (v->cstar), so that a vertex move re-sums a
 * neighbour's star without recomputing the triangles it did not change (docs/performance.md). */
#include "geometry.h"

#include <string.h>

void ts_geom_triangle(ts_vesicle *v, int32_t t)
{
    const int32_t *T = v->m.tri[t];
    ts_tri_geom g;
    const bool angles = ts_geom_needs_angles(v);
    ts_geom_tri_compute(v->m.x[T[0]], v->m.x[T[1]], v->m.x[T[2]], angles, &g);
    memcpy(v->tnormal[t], g.normal, sizeof g.normal);
    v->tarea[t] = g.area;
    v->tvol[t] = g.vol;
    memcpy(v->tcot[t], g.cot, sizeof g.cot);
    if (angles) memcpy(v->tangle[t], g.angle, sizeof g.angle);
}

/* Cotangent scheme with the circumcentric dual area (REF §3.1). */
static void vertex_cotan(ts_vesicle *v, int32_t i)
{
    const ts_mesh *m = &v->m;
    const int nn = m->nn[i];
    const int32_t *ring = m->ring[i], *star = m->star[i];
    const double *xi = m->x[i];
    const bool angles_on = ts_geom_needs_angles(v);
    double (*cs)[TS_SLOT_LANES] = v->cstar[i];
    double acc[TS_SLOT_LANES] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (int j = 0; j < nn; j++) {
        const int32_t t = star[j];
        ts_geom_slot(xi, m->x[ring[j]], m->x[ring[j + 1 < nn ? j + 1 : 0]], v->tcot[t], v->tnormal[t],
                     angles_on ? v->tangle[t] : NULL, ts_geom_corner_of(m->tri[t], i), cs[j]);
        ts_geom_slot_add(acc, cs[j]);
    }
    ts_geom_vertex_finish(v, i, acc);
}

void ts_geom_vertex(ts_vesicle *v, int32_t i)
{
    switch (v->p.scheme) {
    case TS_SCHEME_COTAN:
    default:
        vertex_cotan(v, i);
        break;
    }
}
