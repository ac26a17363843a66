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
#include <stdint.h>
#include <string.h>

#include "target.h"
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

/* Star sums in fixed point. A vertex's curvature vector, dual area, normal sum and angle sum are sums
 * over its star of per-triangle contributions. They are stored and added as integers in units of
 * 2^-TS_FIX_BITS, so a sum is exact: it does not depend on the order of its terms, and a vertex move
 * can update a neighbour's sum by the change of the two triangles it shares with the moved vertex
 * instead of re-adding the whole star, with the bits of a recomputation (docs/physics.md, "Numerics").
 * A contribution is rounded once, to the nearest multiple of 2^-40 (9.1e-13). ts_geom_tri_compute
 * accepts a triangle only if each of its contributions is below TS_FIX_LIMIT = 2^7 in magnitude, so a
 * sum of at most TS_MAX_VALENCE of them stays below 2^51 units, where the conversions below are exact. */
#define TS_FIX_BITS 40
#define TS_FIX_SCALE ((double)(INT64_C(1) << TS_FIX_BITS))
#define TS_FIX_LIMIT 0x1p7
#define TS_FIX_MAGIC 0x1.8p52                     /* 1.5 * 2^52 */
#define TS_FIX_MAGIC_BITS INT64_C(0x4338000000000000) /* its IEEE bits */

/* Four lanes at a time: x * 2^40 rounded to the nearest integer (|x| < 2^11), and back (|q| < 2^51).
 * Adding 1.5 * 2^52 to a double below 2^51 in magnitude leaves the integer in the low mantissa bits
 * (the addition rounds to nearest even), so the conversion is an addition and an integer subtraction
 * of the bits, and the way back the reverse; both are exact on integers. With GCC's vector types they
 * compile to AVX2 or SSE2 instructions; the scalar fallback computes the same values. */
#if defined(__GNUC__) || defined(__clang__)
#define TS_FIX_VECTOR 1
typedef double ts_v4d __attribute__((vector_size(32)));
typedef int64_t ts_v4i __attribute__((vector_size(32)));
#endif

TS_INLINE void ts_fix4(const double x[4], int64_t q[4])
{
#ifdef TS_FIX_VECTOR
    ts_v4d a;
    memcpy(&a, x, sizeof a);
    a = a * TS_FIX_SCALE + TS_FIX_MAGIC;
    ts_v4i b = (ts_v4i)a - TS_FIX_MAGIC_BITS;
    memcpy(q, &b, sizeof b);
#else
    for (int l = 0; l < 4; l++) {
        double y = x[l] * TS_FIX_SCALE + TS_FIX_MAGIC;
        int64_t b;
        memcpy(&b, &y, sizeof b);
        q[l] = b - TS_FIX_MAGIC_BITS;
    }
#endif
}

TS_INLINE void ts_unfix4(const int64_t q[4], double x[4])
{
#ifdef TS_FIX_VECTOR
    ts_v4i b;
    memcpy(&b, q, sizeof b);
    b = b + TS_FIX_MAGIC_BITS;
    ts_v4d a = ((ts_v4d)b - TS_FIX_MAGIC) * (1.0 / TS_FIX_SCALE);
    memcpy(x, &a, sizeof a);
#else
    for (int l = 0; l < 4; l++) x[l] = (double)q[l] * (1.0 / TS_FIX_SCALE);
#endif
}

/* s = a + (b - c) + (d - e), four int64 lanes (the order of integer additions does not matter) */
TS_INLINE void ts_fix4_update(int64_t s[4], const int64_t a[4], const int64_t b[4], const int64_t c[4],
                              const int64_t d[4], const int64_t e[4])
{
#ifdef TS_FIX_VECTOR
    ts_v4i va, vb, vc, vd, ve;
    memcpy(&va, a, sizeof va);
    memcpy(&vb, b, sizeof vb);
    memcpy(&vc, c, sizeof vc);
    memcpy(&vd, d, sizeof vd);
    memcpy(&ve, e, sizeof ve);
    va = va + (vb - vc) + (vd - ve);
    memcpy(s, &va, sizeof va);
#else
    for (int l = 0; l < 4; l++) s[l] = a[l] + (b[l] - c[l]) + (d[l] - e[l]);
#endif
}

/* s += a, four int64 lanes */
TS_INLINE void ts_fix4_add(int64_t s[4], const int64_t a[4])
{
#ifdef TS_FIX_VECTOR
    ts_v4i vs, va;
    memcpy(&vs, s, sizeof vs);
    memcpy(&va, a, sizeof va);
    vs = vs + va;
    memcpy(s, &vs, sizeof vs);
#else
    for (int l = 0; l < 4; l++) s[l] += a[l];
#endif
}

/* Clamp the entries of a degenerate triangle to [-TS_FIX_LIMIT, TS_FIX_LIMIT] (NaN to 0), so that its
 * fixed-point values are defined. */
void ts_geom_fix_saturate(double r[4][4]);

/* Per triangle: rows[k] = corner k's curvature vector (0..2) and dual area (3); rows[3] = the inward
 * unit normal (0..2) and 0. */
typedef struct ts_tri_fix {
    int64_t rows[4][4];
} ts_tri_fix;

/* Triangle (a, b, c) in this corner order: normal, area, volume, cotangents (angles if asked for), and
 * the fixed-point contributions of its three corners, f->rows[k] for vertex T[k] with (i, a, b) =
 * (T[k], T[k+1], T[k+2]), of its normal, and (with angles) of its corner angles, afix[k]. Returns false
 * if the triangle is too close to degenerate for the contributions to be bounded by TS_FIX_LIMIT (or
 * is NaN): then f holds saturated values, and a move that would create the triangle is rejected as
 * non-finite. */
TS_INLINE bool ts_geom_tri_compute(const double *a, const double *b, const double *c, bool angles,
                                       ts_tri_geom *g, ts_tri_fix *f, int64_t afix[3])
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
    double nab[3] = {-ab[0], -ab[1], -ab[2]}, nac[3] = {-ac[0], -ac[1], -ac[2]}, nbc[3] = {-bc[0], -bc[1], -bc[2]};
    const double lab = ts_geom_dot3(ab, ab), lac = ts_geom_dot3(ac, ac), lbc = ts_geom_dot3(bc, bc);
    double r[4][4];
    ts_geom_corner_row(ab, ac, lab, lac, g->cot[1], g->cot[2], r[0]);   /* i = a: b - a, c - a */
    ts_geom_corner_row(bc, nab, lbc, lab, g->cot[2], g->cot[0], r[1]);  /* i = b: c - b, a - b */
    ts_geom_corner_row(nac, nbc, lac, lbc, g->cot[0], g->cot[1], r[2]); /* i = c: a - c, b - c */
    r[3][0] = g->normal[0];
    r[3][1] = g->normal[1];
    r[3][2] = g->normal[2];
    r[3][3] = 0.0;
    /* |cot| <= lmax / len with lmax the largest squared edge, and |edge| <= sqrt(lmax), so every row
     * entry is at most (lmax^2 + 1) / len; normals are at most 1 */
    double lmax = lab > lac ? lab : lac;
    lmax = lmax > lbc ? lmax : lbc;
    const bool ok = lmax * lmax + 1.0 < len * TS_FIX_LIMIT;
    if (!ok) ts_geom_fix_saturate(r);
    for (int k = 0; k < 4; k++) ts_fix4(r[k], f->rows[k]);
    if (angles) {
        double an[4] = {atan2(len, dab), atan2(len, dbb), atan2(len, dcc), 0.0};
        int64_t aq[4];
        ts_fix4(an, aq);
        memcpy(g->angle, an, sizeof g->angle);
        memcpy(afix, aq, sizeof(int64_t) * 3);
    }
    return ok;
}

/* Star sums of a vertex in fixed point: lanes 0-2 curvature vector, 3 dual area, 4-6 sum of inward
 * triangle normals, 7 angle sum (with angles only). */
typedef struct ts_star_fix {
    int64_t s[8];
} ts_star_fix;

/* A vertex's cached geometry (what a vertex move computes for the trial state). */
typedef struct ts_vtx_geom {
    double area, curv, gauss, normal[3];
} ts_vtx_geom;

/* Index (0, 1, 2) of vertex i in triangle T (i must be a corner). */
static inline int ts_geom_corner_of(const int32_t *T, int32_t i)
{
    return (T[1] == i) + 2 * (T[2] == i); /* branch-free; 0 if T[0] == i */
}

/* From the star sums to the vertex geometry: dual area, signed integrated curvature (+|h| if ns . h
 * >= 0, else -|h|), Gaussian curvature (only with angles) and the outward unit normal. */
TS_INLINE void ts_geom_vertex_eval(const ts_star_fix *S, bool angles_on, ts_vtx_geom *g)
{
    double h[4], ns[4];
    ts_unfix4(S->s, h);
    ts_unfix4(S->s + 4, ns);
    const double area = h[3];
    double hl = sqrt(ts_geom_dot3(h, h));
    /* s = +1 if ns . h >= 0, else -1 (also for NaN), without a branch */
    double s = 1.0 - 2.0 * (double)!(ts_geom_dot3(ns, h) >= 0);
    g->area = area;
    g->curv = s * hl;
    g->gauss = 0.0;
    if (angles_on) g->gauss = (2.0 * 3.14159265358979323846 - ns[3]) / area;
    double ninv = -1.0 / sqrt(ts_geom_dot3(ns, ns));
    g->normal[0] = ns[0] * ninv;
    g->normal[1] = ns[1] * ninv;
    g->normal[2] = ns[2] * ninv;
}

/* Write a vertex geometry into the caches of vertex i. */
static inline void ts_geom_vertex_store(ts_vesicle *v, int32_t i, const ts_vtx_geom *g, bool angles_on)
{
    v->area[i] = g->area;
    v->curv[i] = g->curv;
    if (angles_on) v->gauss[i] = g->gauss;
    v->normal[i][0] = g->normal[0];
    v->normal[i][1] = g->normal[1];
    v->normal[i][2] = g->normal[2];
}

/* Recompute normal, area, volume, cotangents, fixed-point contributions (and angles if needed) of
 * triangle t. Returns false if the triangle is degenerate (ts_geom_tri_compute). */
bool ts_geom_triangle(ts_vesicle *v, int32_t t);

/* The curvature scheme: recompute area, integrated curvature, Gaussian curvature and outward normal of
 * vertex i from its star's cached triangle data (ts_geom_triangle first for any triangle that changed);
 * also refreshes v->scorner[i] and the star sums v->vfix[i]. Dispatches on v->p.scheme. */
void ts_geom_vertex(ts_vesicle *v, int32_t i);

#endif
