/* SPDX-License-Identifier: GPL-3.0-or-later
 * geometry: triangle quantities and the discrete curvature of a vertex star. Reads the vesicle's
 * positions and caches, writes only the caches it is asked to.
 *
 * The inline kernels below are the single definition of every floating-point expression of the
 * cotangent scheme; ts_geom_triangle / ts_geom_vertex and the fast paths in moves.c all call them, so
 * a cache computed incrementally has the same bits as one computed by a full refresh. */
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

/* Triangle (a, b, c) in this corner order. */
static inline void ts_geom_tri_compute(const double *a, const double *b, const double *c, bool angles,
                                       ts_tri_geom *g)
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
    /* -(1/6) a . (b x c): positive for the inward orientation */
    double bxc[3] = {b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]};
    g->vol = -ts_geom_dot3(a, bxc) / 6.0;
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
}

/* Slot row of the star triangle (i, a, b) of vertex i (cotangent scheme, REF §3.1), from the edge
 * vectors ea = x_a - x_i, eb = x_b - x_i, their squared lengths, the cotangents at a and b, the
 * triangle's inward normal n and the angle at i:
 * lanes 0..2 = cot(b)/2 ea + cot(a)/2 eb (curvature vector),
 * lane 3 = (cot(b) |ea|^2 + cot(a) |eb|^2) / 8 (circumcentric dual area), lanes 4..6 = n, lane 7 = angle. */
static inline void ts_geom_slot_edges(const double ea[3], const double eb[3], double ea2, double eb2, double cot_a,
                                      double cot_b, const double n[3], double angle, double out[TS_SLOT_LANES])
{
    out[0] = 0.5 * (cot_b * ea[0] + cot_a * eb[0]);
    out[1] = 0.5 * (cot_b * ea[1] + cot_a * eb[1]);
    out[2] = 0.5 * (cot_b * ea[2] + cot_a * eb[2]);
    out[3] = 0.125 * (cot_b * ea2 + cot_a * eb2);
    out[4] = n[0];
    out[5] = n[1];
    out[6] = n[2];
    out[7] = angle;
}

/* The same from positions, for vertex i at corner c of a triangle with corner cotangents cot[],
 * inward normal n[] and corner angles ang[] (NULL: angle 0). */
static inline void ts_geom_slot(const double *xi, const double *xa, const double *xb, const double *cot,
                                const double *n, const double *ang, int c, double out[TS_SLOT_LANES])
{
    static const int next3[3] = {1, 2, 0}, prev3[3] = {2, 0, 1};
    double ea[3], eb[3];
    ts_geom_sub3(xa, xi, ea);
    ts_geom_sub3(xb, xi, eb);
    ts_geom_slot_edges(ea, eb, ts_geom_dot3(ea, ea), ts_geom_dot3(eb, eb), cot[next3[c]], cot[prev3[c]], n,
                       ang ? ang[c] : 0.0, out);
}

/* Triangle (a, b, c) and the slot rows of its three corners at once: rows[k] is the row of vertex T[k]
 * in its star (i = T[k], a = T[k+1], b = T[k+2]). The edges are shared: for corner 1, x_a - x_b is
 * -(b - a), and so on; negation is exact in IEEE arithmetic, so every row has the bits ts_geom_slot
 * computes from the positions. */
static inline void ts_geom_tri_compute_rows(const double *a, const double *b, const double *c, bool angles,
                                            ts_tri_geom *g, double rows[3][TS_SLOT_LANES])
{
    ts_geom_tri_compute(a, b, c, angles, g);
    double ab[3], ac[3], bc[3], nab[3], nac[3], nbc[3];
    ts_geom_sub3(b, a, ab);
    ts_geom_sub3(c, a, ac);
    ts_geom_sub3(c, b, bc);
    for (int k = 0; k < 3; k++) nab[k] = -ab[k], nac[k] = -ac[k], nbc[k] = -bc[k];
    const double lab = ts_geom_dot3(ab, ab), lac = ts_geom_dot3(ac, ac), lbc = ts_geom_dot3(bc, bc);
    ts_geom_slot_edges(ab, ac, lab, lac, g->cot[1], g->cot[2], g->normal, angles ? g->angle[0] : 0.0, rows[0]);
    ts_geom_slot_edges(bc, nab, lbc, lab, g->cot[2], g->cot[0], g->normal, angles ? g->angle[1] : 0.0, rows[1]);
    ts_geom_slot_edges(nac, nbc, lac, lbc, g->cot[0], g->cot[1], g->normal, angles ? g->angle[2] : 0.0, rows[2]);
}

/* acc += row, lane by lane (each lane is an independent sum, so this is the scalar sum in slot order
 * whether or not the compiler vectorises it). */
static inline void ts_geom_slot_add(double acc[TS_SLOT_LANES], const double row[TS_SLOT_LANES])
{
    for (int l = 0; l < TS_SLOT_LANES; l++) acc[l] += row[l];
}

/* Index (0, 1, 2) of vertex i in triangle T (i must be a corner). */
static inline int ts_geom_corner_of(const int32_t *T, int32_t i)
{
    return T[0] == i ? 0 : (T[1] == i ? 1 : 2);
}

/* From the star sums (acc: curvature vector h, dual area, sum of inward triangle normals ns, angle sum)
 * to the vertex cache: area, signed integrated curvature, outward normal, Gaussian curvature. */
static inline void ts_geom_vertex_finish(ts_vesicle *v, int32_t i, const double acc[TS_SLOT_LANES])
{
    const double *h = acc + TS_SLOT_H, *ns = acc + TS_SLOT_NORMAL;
    const double area = acc[TS_SLOT_AREA];
    double hl = sqrt(ts_geom_dot3(h, h));
    double s = ts_geom_dot3(ns, h) >= 0 ? 1.0 : -1.0;
    double nl = sqrt(ts_geom_dot3(ns, ns));
    v->area[i] = area;
    v->curv[i] = s * hl;
    v->normal[i][0] = -ns[0] / nl;
    v->normal[i][1] = -ns[1] / nl;
    v->normal[i][2] = -ns[2] / nl;
    if (ts_geom_needs_angles(v)) v->gauss[i] = (2.0 * 3.14159265358979323846 - acc[TS_SLOT_ANGLE]) / area;
}

/* Recompute normal, area, volume, cotangents (and angles if needed) of triangle t. */
void ts_geom_triangle(ts_vesicle *v, int32_t t);

/* The curvature scheme: recompute area, integrated curvature, Gaussian curvature and outward normal of
 * vertex i from its star's cached triangle data and the positions; also refreshes the per-slot
 * contributions v->cstar[i]. Dispatches on v->p.scheme. */
void ts_geom_vertex(ts_vesicle *v, int32_t i);

#endif
