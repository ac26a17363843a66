/* SPDX-License-Identifier: GPL-3.0-or-later
 * geometry: triangle quantities and the discrete curvature of a vertex star. Reads the vesicle's
 * positions and caches, writes only the caches it is asked to.
 *
 * The inline kernels below are the single definition of every floating-point expression of the
 * cotangent scheme; ts_geom_triangle / ts_geom_vertex and the fast vertex move in moves.c all call
 * them, so a cache computed incrementally has the same bits as one computed by a full refresh. */
#ifndef TS_CORE_GEOMETRY_H
#define TS_CORE_GEOMETRY_H

#include <math.h>
#include <stdbool.h>

#include "vesicle.h"

/* Everything cached per triangle, computed from its three corner positions. */
typedef struct ts_tri_geom {
    double normal[3]; /* inward unit normal */
    double area;
    double vol;       /* signed volume of the tetrahedron with the origin */
    double cot[3];    /* cotangent of the angle at corner k */
    double angle[3];  /* corner angles (only if asked for) */
} ts_tri_geom;

static inline void ts_geom_sub3(const double *a, const double *b, double *r)
{
    r[0] = a[0] - b[0];
    r[1] = a[1] - b[1];
    r[2] = a[2] - b[2];
}

static inline double ts_geom_dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* True if the curvature model needs corner angles and the Gaussian curvature. */
static inline bool ts_geom_needs_angles(const ts_vesicle *v)
{
    return v->p.curvature_model == 1 || v->p.curvature_model == 2;
}

/* Contribution of the star triangle (i, a, b) to vertex i (cotangent scheme, REF §3.1), from the edge
 * vectors ea = x_a - x_i, eb = x_b - x_i, their squared lengths la = |ea|^2, lb = |eb|^2 and the
 * cotangents at a and b:
 * out[0..2] = cot(b)/2 ea + cot(a)/2 eb (curvature vector),
 * out[3] = (cot(b) |ea|^2 + cot(a) |eb|^2) / 8 (circumcentric dual area). */
static inline void ts_geom_corner_row(const double ea[3], const double eb[3], double la, double lb, double cot_a,
                                      double cot_b, double out[4])
{
    out[0] = 0.5 * (cot_b * ea[0] + cot_a * eb[0]);
    out[1] = 0.5 * (cot_b * ea[1] + cot_a * eb[1]);
    out[2] = 0.5 * (cot_b * ea[2] + cot_a * eb[2]);
    out[3] = 0.125 * (cot_b * la + cot_a * lb);
}

/* Signed volume of the tetrahedron (origin, a, b, c): -(1/6) a . (b x c), positive for the inward
 * orientation. */
static inline double ts_geom_tri_vol(const double *a, const double *b, const double *c)
{
    double bxc[3] = {b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]};
    return -ts_geom_dot3(a, bxc) / 6.0;
}

/* Triangle (a, b, c) in this corner order: normal, area, volume, cotangents (angles if asked for),
 * and the rows of its three corners, rows[k] for vertex T[k] with (i, a, b) = (T[k], T[k+1], T[k+2]).
 * The corners share the edges: for corner 1, x_a - x_b = -(b - a), and so on. Negation is exact in
 * IEEE arithmetic, so each row has the bits of the same formula evaluated from the positions. */
static inline void ts_geom_tri_compute(const double *a, const double *b, const double *c, bool angles,
                                       ts_tri_geom *g, double rows[3][4])
{
    double ab[3], ac[3], bc[3];
    ts_geom_sub3(b, a, ab);
    ts_geom_sub3(c, a, ac);
    ts_geom_sub3(c, b, bc);
    double cr[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0]};
    double len = sqrt(ts_geom_dot3(cr, cr));
    double inv = 1.0 / len;
    g->normal[0] = cr[0] * inv;
    g->normal[1] = cr[1] * inv;
    g->normal[2] = cr[2] * inv;
    g->area = 0.5 * len;
    g->vol = ts_geom_tri_vol(a, b, c);
    /* cot of the corner angle = (u . w) / |u x w|, and |u x w| = 2 area for every corner */
    double dab = ts_geom_dot3(ab, ac);  /* at a: (b-a).(c-a) */
    double dbb = -ts_geom_dot3(ab, bc); /* at b: (a-b).(c-b) */
    double dcc = ts_geom_dot3(ac, bc);  /* at c: (a-c).(b-c) = (c-a).(c-b) */
    g->cot[0] = dab * inv;
    g->cot[1] = dbb * inv;
    g->cot[2] = dcc * inv;
    if (angles) {
        g->angle[0] = atan2(len, dab);
        g->angle[1] = atan2(len, dbb);
        g->angle[2] = atan2(len, dcc);
    }
    double nab[3] = {-ab[0], -ab[1], -ab[2]}, nac[3] = {-ac[0], -ac[1], -ac[2]}, nbc[3] = {-bc[0], -bc[1], -bc[2]};
    /* each squared edge length serves two corners; |-e|^2 has the bits of |e|^2 */
    const double lab = ts_geom_dot3(ab, ab), lac = ts_geom_dot3(ac, ac), lbc = ts_geom_dot3(bc, bc);
    ts_geom_corner_row(ab, ac, lab, lac, g->cot[1], g->cot[2], rows[0]);   /* i = a: b - a, c - a */
    ts_geom_corner_row(bc, nab, lbc, lab, g->cot[2], g->cot[0], rows[1]);  /* i = b: c - b, a - b */
    ts_geom_corner_row(nac, nbc, lac, lbc, g->cot[0], g->cot[1], rows[2]); /* i = c: a - c, b - c */
}

/* Star sums of a vertex (curvature vector, dual area, sum of inward normals), accumulated slot by
 * slot in ring order. With SSE2 two lanes are added at once; every lane is the same IEEE sum in the
 * same order as the scalar code, so the bits do not depend on the path. */
#if defined(__SSE2__)
#include <emmintrin.h>
typedef struct ts_star_acc {
    __m128d h01, h2a, n01, n2;
} ts_star_acc;

static inline void ts_star_acc_init(ts_star_acc *a)
{
    a->h01 = a->h2a = a->n01 = a->n2 = _mm_setzero_pd();
}

static inline void ts_star_acc_add(ts_star_acc *a, const double row[4], const double n[3])
{
    a->h01 = _mm_add_pd(a->h01, _mm_loadu_pd(row));
    a->h2a = _mm_add_pd(a->h2a, _mm_loadu_pd(row + 2));
    a->n01 = _mm_add_pd(a->n01, _mm_loadu_pd(n));
    a->n2 = _mm_add_sd(a->n2, _mm_load_sd(n + 2));
}

static inline void ts_star_acc_get(const ts_star_acc *a, double h[3], double *area, double ns[3])
{
    double t[2];
    _mm_storeu_pd(h, a->h01);
    _mm_storeu_pd(t, a->h2a);
    h[2] = t[0];
    *area = t[1];
    _mm_storeu_pd(ns, a->n01);
    ns[2] = _mm_cvtsd_f64(a->n2);
}
#else
typedef struct ts_star_acc {
    double h[3], area, n[3];
} ts_star_acc;

static inline void ts_star_acc_init(ts_star_acc *a)
{
    a->h[0] = a->h[1] = a->h[2] = a->area = a->n[0] = a->n[1] = a->n[2] = 0.0;
}

static inline void ts_star_acc_add(ts_star_acc *a, const double row[4], const double n[3])
{
    a->h[0] += row[0];
    a->h[1] += row[1];
    a->h[2] += row[2];
    a->area += row[3];
    a->n[0] += n[0];
    a->n[1] += n[1];
    a->n[2] += n[2];
}

static inline void ts_star_acc_get(const ts_star_acc *a, double h[3], double *area, double ns[3])
{
    h[0] = a->h[0], h[1] = a->h[1], h[2] = a->h[2], *area = a->area;
    ns[0] = a->n[0], ns[1] = a->n[1], ns[2] = a->n[2];
}
#endif

/* Index (0, 1, 2) of vertex i in triangle T (i must be a corner). */
static inline int ts_geom_corner_of(const int32_t *T, int32_t i)
{
    return (T[1] == i) + 2 * (T[2] == i); /* branch-free; 0 if T[0] == i */
}

/* From the star sums (curvature vector h, dual area, sum of inward triangle normals ns, angle sum) to
 * the vertex cache, in two parts that the vertex move may run at different times: area, signed
 * integrated curvature and Gaussian curvature; then the outward normal. */
static inline void ts_geom_vertex_finish_curv(ts_vesicle *v, int32_t i, const double h[3], double area,
                                              const double ns[3], double angles)
{
    double hl = sqrt(ts_geom_dot3(h, h));
    /* s = +1 if ns . h >= 0, else -1 (also for NaN), without a branch */
    double s = 1.0 - 2.0 * (double)!(ts_geom_dot3(ns, h) >= 0);
    v->area[i] = area;
    v->curv[i] = s * hl;
    if (ts_geom_needs_angles(v)) v->gauss[i] = (2.0 * 3.14159265358979323846 - angles) / area;
}

static inline void ts_geom_vertex_finish_normal(ts_vesicle *v, int32_t i, const double ns[3])
{
    double nl = sqrt(ts_geom_dot3(ns, ns));
    v->normal[i][0] = -ns[0] / nl;
    v->normal[i][1] = -ns[1] / nl;
    v->normal[i][2] = -ns[2] / nl;
}

static inline void ts_geom_vertex_finish(ts_vesicle *v, int32_t i, const double h[3], double area,
                                         const double ns[3], double angles)
{
    ts_geom_vertex_finish_curv(v, i, h, area, ns, angles);
    ts_geom_vertex_finish_normal(v, i, ns);
}

/* Recompute normal, area, volume, cotangents, corner rows (and angles if needed) of triangle t. */
void ts_geom_triangle(ts_vesicle *v, int32_t t);

/* The curvature scheme: recompute area, integrated curvature, Gaussian curvature and outward normal of
 * vertex i from its star's cached triangle data (ts_geom_triangle first for any triangle that changed);
 * also refreshes v->scorner[i]. Dispatches on v->p.scheme. */
void ts_geom_vertex(ts_vesicle *v, int32_t i);

#endif
