/* SPDX-License-Identifier: GPL-3.0-or-later
 * geometry: per-triangle cache (normal, area, volume, corner cotangents) and the vertex curvature
 * scheme. The cotangent scheme (reference-model.md §3.1) is written as a sum over the star's
 * triangles: triangle (i, a, b) adds cot(b)/2 (x_a - x_i) + cot(a)/2 (x_b - x_i) to the curvature
 * vector and (cot(b) |x_a - x_i|^2 + cot(a) |x_b - x_i|^2)/8 to the circumcentric dual area, which is
 * the reference's per-edge sum regrouped. Corner cotangents come from the cached cross product. */
#include "geometry.h"

#include <math.h>

static inline void sub3(const double *a, const double *b, double *r)
{
    r[0] = a[0] - b[0];
    r[1] = a[1] - b[1];
    r[2] = a[2] - b[2];
}
static inline double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

void ts_geom_triangle(ts_vesicle *v, int32_t t)
{
    const int32_t *T = v->m.tri[t];
    const double *a = v->m.x[T[0]], *b = v->m.x[T[1]], *c = v->m.x[T[2]];
    double ab[3], ac[3], bc[3];
    sub3(b, a, ab);
    sub3(c, a, ac);
    sub3(c, b, bc);
    double cr[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0]};
    double len = sqrt(dot3(cr, cr));
    double inv = 1.0 / len;
    v->tnormal[t][0] = cr[0] * inv;
    v->tnormal[t][1] = cr[1] * inv;
    v->tnormal[t][2] = cr[2] * inv;
    v->tarea[t] = 0.5 * len;
    /* -(1/6) a . (b x c): positive for the inward orientation */
    double bxc[3] = {b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]};
    v->tvol[t] = -dot3(a, bxc) / 6.0;
    /* cot of the corner angle = (u . w) / |u x w|, and |u x w| = 2 area for every corner */
    double dab = dot3(ab, ac);             /* at a: (b-a).(c-a) */
    double dbb = -dot3(ab, bc);            /* at b: (a-b).(c-b) */
    double dcc = dot3(ac, bc);             /* at c: (a-c).(b-c) = (c-a).(c-b) */
    v->tcot[t][0] = dab * inv;
    v->tcot[t][1] = dbb * inv;
    v->tcot[t][2] = dcc * inv;
    if (v->p.curvature_model == 1 || v->p.curvature_model == 2) {
        v->tangle[t][0] = atan2(len, dab);
        v->tangle[t][1] = atan2(len, dbb);
        v->tangle[t][2] = atan2(len, dcc);
    }
}

/* Cotangent scheme with the circumcentric dual area (REF §3.1). */
static void vertex_cotan(ts_vesicle *v, int32_t i)
{
    const ts_mesh *m = &v->m;
    const int nn = m->nn[i];
    const int32_t *ring = m->ring[i], *star = m->star[i];
    const double *xi = m->x[i];
    double h[3] = {0, 0, 0}, ns[3] = {0, 0, 0}, area = 0, angles = 0;
    for (int j = 0; j < nn; j++) {
        int32_t t = star[j];
        const int32_t *T = m->tri[t];
        int c = T[0] == i ? 0 : (T[1] == i ? 1 : 2);
        double cot_a = v->tcot[t][(c + 1) % 3]; /* corner at ring[j] */
        double cot_b = v->tcot[t][(c + 2) % 3]; /* corner at ring[j+1] */
        const double *xa = m->x[ring[j]], *xb = m->x[ring[j + 1 < nn ? j + 1 : 0]];
        double ea[3], eb[3];
        sub3(xa, xi, ea);
        sub3(xb, xi, eb);
        for (int k = 0; k < 3; k++) {
            h[k] += 0.5 * (cot_b * ea[k] + cot_a * eb[k]);
            ns[k] += v->tnormal[t][k];
        }
        area += 0.125 * (cot_b * dot3(ea, ea) + cot_a * dot3(eb, eb));
        if (v->p.curvature_model == 1 || v->p.curvature_model == 2) angles += v->tangle[t][c];
    }
    double hl = sqrt(dot3(h, h));
    double s = dot3(ns, h) >= 0 ? 1.0 : -1.0;
    double nl = sqrt(dot3(ns, ns));
    v->area[i] = area;
    v->curv[i] = s * hl;
    v->normal[i][0] = -ns[0] / nl;
    v->normal[i][1] = -ns[1] / nl;
    v->normal[i][2] = -ns[2] / nl;
    if (v->p.curvature_model == 1 || v->p.curvature_model == 2)
        v->gauss[i] = (2.0 * 3.14159265358979323846 - angles) / area;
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
