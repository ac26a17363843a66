/* SPDX-License-Identifier: GPL-3.0-or-later
 * geometry: triangle quantities and the discrete curvature of a vertex star. Reads the vesicle's
 * positions and caches, writes only the caches it is asked to.
 *
 * The inline kernels below define every floating-point expression of the cotangent scheme;
 * ts_geom_triangle / ts_geom_vertex and the moves in moves.c call them, so a cache computed
 * incrementally has the same bits as one computed by a full refresh. The four-lane triangle kernel
 * (ts_geom_tri_compute4) repeats the one-triangle kernel's operations lane by lane; unit.geometry
 * checks that both give the same bits. */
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

/* Star sums in fixed point. A vertex's curvature vector, dual area, normal sum and angle sum are sums
 * over its star of per-triangle contributions. They are stored and added as integers in units of
 * 2^-TS_FIX_BITS, so a sum is exact: it does not depend on the order of its terms, and a vertex move
 * can update a neighbour's sum by the change of the two triangles it shares with the moved vertex
 * instead of re-adding the whole star, with the bits of a recomputation (docs/physics.md, "Numerics").
 * A contribution is rounded once, to the nearest multiple of 2^-40 (9.1e-13). ts_geom_tri_compute
 * accepts a triangle only if each of its curvature and area contributions is below TS_FIX_LIMIT = 2^7
 * in magnitude (normals and angles are smaller), so a sum of at most TS_MAX_VALENCE of them stays
 * below 2^51 units, where the conversions below are exact. */
#define TS_FIX_BITS 40
#define TS_FIX_SCALE ((double)(INT64_C(1) << TS_FIX_BITS))
#define TS_FIX_LIMIT 0x1p7
#define TS_FIX_MAGIC 0x1.8p52                         /* 1.5 * 2^52 */
#define TS_FIX_MAGIC_BITS INT64_C(0x4338000000000000) /* its IEEE bits */

/* Four-lane vectors (GCC and Clang vector extensions): the compiler emits AVX2 or SSE2 instructions,
 * or scalar code elsewhere; each lane is the IEEE operation the scalar code would perform. */
#if !(defined(__GNUC__) || defined(__clang__))
#error "trisurf's geometry kernels need the GCC/Clang vector extensions"
#endif
/* The vector helpers are always inlined, so passing vectors by value never crosses a call (the
 * build turns off GCC's ABI note, -Wno-psabi). */
typedef double ts_v4d __attribute__((vector_size(32)));
typedef int64_t ts_v4i __attribute__((vector_size(32)));
typedef uint64_t ts_v4u __attribute__((vector_size(32)));

/* TS_SHUF(a, b, i, j, k, l): lanes i, j, k, l of the concatenation (a, b) (0-3 from a, 4-7 from b). */
#if defined(__clang__)
#define TS_SHUF(a, b, i, j, k, l) __builtin_shufflevector((a), (b), i, j, k, l)
#else
#define TS_SHUF(a, b, i, j, k, l) __builtin_shuffle((a), (b), (ts_v4i){i, j, k, l})
#endif

/* (p[0], p[1], p[2], 0) */
TS_INLINE ts_v4d ts_v4d_load3(const double *p)
{
    return (ts_v4d){p[0], p[1], p[2], 0.0};
}

/* |x| per lane (clears the sign bits) */
TS_INLINE ts_v4d ts_v4d_abs(ts_v4d x)
{
    return (ts_v4d)((ts_v4i)x & INT64_C(0x7fffffffffffffff));
}

/* Lane sums of four products whose last lane is 0: (sum p, sum q, sum r, sum s), each as
 * (x0 + x1) + (x2 + 0) = (x0 + x1) + x2, the order of the scalar dot product. */
TS_INLINE ts_v4d ts_v4d_dot4(ts_v4d p, ts_v4d q, ts_v4d r, ts_v4d s)
{
    const ts_v4d pq = TS_SHUF(p, q, 0, 4, 2, 6) + TS_SHUF(p, q, 1, 5, 3, 7); /* p0+p1, q0+q1, p2+0, q2+0 */
    const ts_v4d rs = TS_SHUF(r, s, 0, 4, 2, 6) + TS_SHUF(r, s, 1, 5, 3, 7);
    return TS_SHUF(pq, rs, 0, 1, 4, 5) + TS_SHUF(pq, rs, 2, 3, 6, 7);
}

/* x * 2^40 rounded to the nearest integer, per lane (|x| < 2^11), and back (|q| < 2^51). Adding 1.5 *
 * 2^52 to a double below 2^51 in magnitude leaves the integer in the low mantissa bits (the addition
 * rounds to nearest even), so the conversion is an addition and an integer subtraction of the bits,
 * and the way back the reverse; both are exact on integers. The subtraction is done on unsigned lanes:
 * for a lane out of range (a near-degenerate triangle, NaN, whose result the caller's range test
 * discards) it wraps instead of overflowing a signed integer (undefined behaviour); in range the bits
 * are the same. */
TS_INLINE ts_v4i ts_fix4(ts_v4d x)
{
    return (ts_v4i)((ts_v4u)(x * TS_FIX_SCALE + TS_FIX_MAGIC) - (uint64_t)TS_FIX_MAGIC_BITS);
}

TS_INLINE ts_v4d ts_unfix4v(ts_v4i b)
{
    return ((ts_v4d)((ts_v4u)b + (uint64_t)TS_FIX_MAGIC_BITS) - TS_FIX_MAGIC) * (1.0 / TS_FIX_SCALE);
}

TS_INLINE ts_v4d ts_unfix4(const int64_t q[4])
{
    ts_v4i b;
    memcpy(&b, q, sizeof b);
    return ts_unfix4v(b);
}

/* s = a + (b - c) + (d - e), four int64 lanes (the order of integer additions does not matter) */
TS_INLINE void ts_fix4_update(int64_t s[4], const int64_t a[4], const int64_t b[4], const int64_t c[4],
                              const int64_t d[4], const int64_t e[4])
{
    ts_v4i va, vb, vc, vd, ve;
    memcpy(&va, a, sizeof va);
    memcpy(&vb, b, sizeof vb);
    memcpy(&vc, c, sizeof vc);
    memcpy(&vd, d, sizeof vd);
    memcpy(&ve, e, sizeof ve);
    va = va + (vb - vc) + (vd - ve);
    memcpy(s, &va, sizeof va);
}

/* s += a, four int64 lanes */
TS_INLINE void ts_fix4_add(int64_t s[4], const int64_t a[4])
{
    ts_v4i vs, va;
    memcpy(&vs, s, sizeof vs);
    memcpy(&va, a, sizeof va);
    vs = vs + va;
    memcpy(s, &vs, sizeof vs);
}

/* Clamp the entries of a degenerate triangle's rows to [-TS_FIX_LIMIT, TS_FIX_LIMIT] (NaN to 0), so
 * that their fixed-point values are defined. */
void ts_geom_fix_saturate(ts_v4d r[4]);

/* Per triangle: rows[k] = corner k's curvature vector (0..2) and dual area (3); rows[3] = the inward
 * unit normal (0..2) and 0. */
typedef struct ts_tri_fix {
    int64_t rows[4][4];
} ts_tri_fix;

/* Corner angles atan2(2 area, corner dot product) of a triangle and their fixed-point values. */
TS_INLINE void ts_geom_tri_angles(double len, double dab, double dbb, double dcc, double angle[3], int64_t afix[3])
{
    const ts_v4d an = {atan2(len, dab), atan2(len, dbb), atan2(len, dcc), 0.0};
    const ts_v4i aq = ts_fix4(an);
    for (int k = 0; k < 3; k++) {
        angle[k] = an[k];
        afix[k] = aq[k];
    }
}

/* Triangle (a, b, c) in this corner order: normal, area, volume, cotangents (angles if asked for), and
 * the fixed-point contributions of its three corners, f->rows[k] for vertex T[k] with (i, a, b) =
 * (T[k], T[k+1], T[k+2]), of its normal, and (with angles) of its corner angles, afix[k]. Returns false
 * if the triangle is too close to degenerate for the contributions to be bounded by TS_FIX_LIMIT (or
 * is NaN): then f holds saturated values, and a move that would create the triangle is rejected as
 * non-finite.
 *
 * Corner k = i with the other corners a, b in order contributes cot(b)/2 (x_a - x_i) + cot(a)/2 (x_b -
 * x_i) to the curvature vector and (cot(b) |x_a - x_i|^2 + cot(a) |x_b - x_i|^2)/8 to the dual area;
 * the three corners share the edge vectors. Four-lane vectors hold (x, y, z, 0) or, for a corner row,
 * (curvature vector, area); every dot product is ((x0 y0 + x1 y1) + x2 y2) + 0, the scalar order. */
TS_INLINE bool ts_geom_tri_compute(const double *a, const double *b, const double *c, bool angles,
                                   ts_tri_geom *g, ts_tri_fix *f, int64_t afix[3])
{
    const ts_v4d A = ts_v4d_load3(a), B = ts_v4d_load3(b), C = ts_v4d_load3(c);
    const ts_v4d ab = B - A, ac = C - A, bc = C - B;
    const ts_v4d cr = TS_SHUF(ab, ab, 1, 2, 0, 3) * TS_SHUF(ac, ac, 2, 0, 1, 3) -
                      TS_SHUF(ab, ab, 2, 0, 1, 3) * TS_SHUF(ac, ac, 1, 2, 0, 3); /* (b - a) x (c - a) */
    /* (b - a) x (c - a) = a x b + b x c + c x a, so a . cr = a . (b x c), six times the volume */
    const ts_v4d d0 = ts_v4d_dot4(cr * cr, A * cr, ab * ac, ab * bc);
    const ts_v4d d1 = ts_v4d_dot4(ac * bc, ab * ab, ac * ac, bc * bc);
    const double len = sqrt(d0[0]), inv = 1.0 / len;
    const double lab = d1[1], lac = d1[2], lbc = d1[3];
    const ts_v4d n = cr * inv;
    g->normal[0] = n[0];
    g->normal[1] = n[1];
    g->normal[2] = n[2];
    g->area = 0.5 * len;
    g->vol = -d0[1] * (1.0 / 6.0);
    /* cot of the corner angle = (u . w) / |u x w|, and |u x w| = 2 area for every corner */
    const double dab = d0[2], dbb = -d0[3], dcc = d1[0];
    const double ca = dab * inv, cb = dbb * inv, cc = dcc * inv;
    g->cot[0] = ca;
    g->cot[1] = cb;
    g->cot[2] = cc;
    const ts_v4d w = {0.5, 0.5, 0.5, 0.125}, flip = {-1.0, -1.0, -1.0, 1.0};
    const ts_v4d ab4 = ab + (ts_v4d){0, 0, 0, lab}, ac4 = ac + (ts_v4d){0, 0, 0, lac}, bc4 = bc + (ts_v4d){0, 0, 0, lbc};
    ts_v4d r[4] = {
        (ab4 * cc + ac4 * cb) * w,               /* i = a: b - a, c - a */
        (bc4 * ca + (ab4 * flip) * cc) * w,      /* i = b: c - b, a - b */
        ((ac4 * flip) * cb + (bc4 * flip) * ca) * w, /* i = c: a - c, b - c */
        n,
    };
    /* every row entry below TS_FIX_LIMIT in magnitude (false for NaN); normals are then at most 1 */
    const ts_v4i okv = (ts_v4d_abs(r[0]) < TS_FIX_LIMIT) & (ts_v4d_abs(r[1]) < TS_FIX_LIMIT) &
                       (ts_v4d_abs(r[2]) < TS_FIX_LIMIT);
    const bool ok = okv[0] && okv[1] && okv[2] && okv[3];
    if (!ok) ts_geom_fix_saturate(r);
    for (int k = 0; k < 4; k++) {
        const ts_v4i q = ts_fix4(r[k]);
        memcpy(f->rows[k], &q, sizeof q);
    }
    if (angles) ts_geom_tri_angles(len, dab, dbb, dcc, g->angle, afix);
    return ok;
}

#define TS_TRI_SOA ((TS_MAX_VALENCE + 3) / 4 * 4) /* a star's triangles, rounded up to whole batches */

/* Four triangles at once, one per lane, with the IEEE operations of ts_geom_tri_compute in the same
 * order (so the same bits, up to the sign of an exact zero dot product): P[k][l] is corner k of
 * triangle l. Writes area, volume, normal, cotangents, len = 2 area and the three corner dot products
 * (for angles) of triangle l to entry j0 + l of o's arrays, and its fixed-point rows into f[l]. Returns the mask of lanes
 * that pass the test of ts_geom_tri_compute; the rows of a lane that fails are not saturated (the
 * vertex move rejects such a move). */
typedef struct ts_tri_soa {
    double area[TS_TRI_SOA], vol[TS_TRI_SOA], normal[3][TS_TRI_SOA], cot[3][TS_TRI_SOA], len[TS_TRI_SOA],
        dot[3][TS_TRI_SOA];
} ts_tri_soa;

/* In-register 4 x 4 transpose: out[k] = (in[0][k], in[1][k], in[2][k], in[3][k]). */
TS_INLINE void ts_v4i_transpose(const ts_v4i in[4], ts_v4i out[4])
{
    const ts_v4i t0 = TS_SHUF(in[0], in[1], 0, 4, 2, 6), t1 = TS_SHUF(in[0], in[1], 1, 5, 3, 7);
    const ts_v4i t2 = TS_SHUF(in[2], in[3], 0, 4, 2, 6), t3 = TS_SHUF(in[2], in[3], 1, 5, 3, 7);
    out[0] = TS_SHUF(t0, t2, 0, 1, 4, 5);
    out[2] = TS_SHUF(t0, t2, 2, 3, 6, 7);
    out[1] = TS_SHUF(t1, t3, 0, 1, 4, 5);
    out[3] = TS_SHUF(t1, t3, 2, 3, 6, 7);
}

/* Four lanes of 4 x 4 int64 rows, transposed: out_l = (a[l], b[l], c[l], d[l]). */
TS_INLINE void ts_v4i_transpose_store(ts_v4i a, ts_v4i b, ts_v4i c, ts_v4i d, int64_t *out0, int64_t *out1,
                                      int64_t *out2, int64_t *out3)
{
    const ts_v4i in[4] = {a, b, c, d};
    ts_v4i r[4];
    ts_v4i_transpose(in, r);
    memcpy(out0, &r[0], sizeof r[0]);
    memcpy(out1, &r[1], sizeof r[1]);
    memcpy(out2, &r[2], sizeof r[2]);
    memcpy(out3, &r[3], sizeof r[3]);
}

TS_INLINE ts_v4d ts_v4d_select(ts_v4i mask, ts_v4d a, ts_v4d b)
{
    return (ts_v4d)(((ts_v4i)a & mask) | ((ts_v4i)b & ~mask));
}

TS_INLINE void ts_v4d_store(double *p, ts_v4d a)
{
    memcpy(p, &a, sizeof a);
}

TS_INLINE int ts_geom_tri_compute4(const double *P[3][4], ts_tri_soa *o, int j0, ts_tri_fix f[4])
{
#define TS_GATHER(k, d) ((ts_v4d){P[k][0][d], P[k][1][d], P[k][2][d], P[k][3][d]})
    const ts_v4d ax = TS_GATHER(0, 0), ay = TS_GATHER(0, 1), az = TS_GATHER(0, 2);
    const ts_v4d bx = TS_GATHER(1, 0), by = TS_GATHER(1, 1), bz = TS_GATHER(1, 2);
    const ts_v4d cx = TS_GATHER(2, 0), cy = TS_GATHER(2, 1), cz = TS_GATHER(2, 2);
#undef TS_GATHER
    const ts_v4d abx = bx - ax, aby = by - ay, abz = bz - az;
    const ts_v4d acx = cx - ax, acy = cy - ay, acz = cz - az;
    const ts_v4d bcx = cx - bx, bcy = cy - by, bcz = cz - bz;
    const ts_v4d crx = aby * acz - abz * acy, cry = abz * acx - abx * acz, crz = abx * acy - aby * acx;
#define TS_DOT(ux, uy, uz, wx, wy, wz) ((ux) * (wx) + (uy) * (wy) + (uz) * (wz))
    const ts_v4d crcr = TS_DOT(crx, cry, crz, crx, cry, crz), acr = TS_DOT(ax, ay, az, crx, cry, crz);
    const ts_v4d dab = TS_DOT(abx, aby, abz, acx, acy, acz), dabbc = TS_DOT(abx, aby, abz, bcx, bcy, bcz);
    const ts_v4d dcc = TS_DOT(acx, acy, acz, bcx, bcy, bcz);
    const ts_v4d lab = TS_DOT(abx, aby, abz, abx, aby, abz), lac = TS_DOT(acx, acy, acz, acx, acy, acz);
    const ts_v4d lbc = TS_DOT(bcx, bcy, bcz, bcx, bcy, bcz);
#undef TS_DOT
    const ts_v4d len = {sqrt(crcr[0]), sqrt(crcr[1]), sqrt(crcr[2]), sqrt(crcr[3])};
    const ts_v4d inv = 1.0 / len;
    const ts_v4d nx = crx * inv, ny = cry * inv, nz = crz * inv;
    ts_v4d_store(o->normal[0] + j0, nx);
    ts_v4d_store(o->normal[1] + j0, ny);
    ts_v4d_store(o->normal[2] + j0, nz);
    ts_v4d_store(o->area + j0, 0.5 * len);
    ts_v4d_store(o->vol + j0, -acr * (1.0 / 6.0));
    ts_v4d_store(o->len + j0, len);
    const ts_v4d dbb = -dabbc;
    ts_v4d_store(o->dot[0] + j0, dab);
    ts_v4d_store(o->dot[1] + j0, dbb);
    ts_v4d_store(o->dot[2] + j0, dcc);
    const ts_v4d ca = dab * inv, cb = dbb * inv, cc = dcc * inv;
    ts_v4d_store(o->cot[0] + j0, ca);
    ts_v4d_store(o->cot[1] + j0, cb);
    ts_v4d_store(o->cot[2] + j0, cc);
    /* corner rows as in ts_geom_tri_compute: i = a: b - a, c - a; i = b: c - b, a - b; i = c: a - c, b - c */
    const ts_v4d r0x = (abx * cc + acx * cb) * 0.5, r0y = (aby * cc + acy * cb) * 0.5, r0z = (abz * cc + acz * cb) * 0.5;
    const ts_v4d r0a = (lab * cc + lac * cb) * 0.125;
    const ts_v4d r1x = (bcx * ca + (abx * -1.0) * cc) * 0.5, r1y = (bcy * ca + (aby * -1.0) * cc) * 0.5;
    const ts_v4d r1z = (bcz * ca + (abz * -1.0) * cc) * 0.5, r1a = (lbc * ca + lab * cc) * 0.125;
    const ts_v4d r2x = ((acx * -1.0) * cb + (bcx * -1.0) * ca) * 0.5, r2y = ((acy * -1.0) * cb + (bcy * -1.0) * ca) * 0.5;
    const ts_v4d r2z = ((acz * -1.0) * cb + (bcz * -1.0) * ca) * 0.5, r2a = (lac * cb + lbc * ca) * 0.125;
    ts_v4i_transpose_store(ts_fix4(r0x), ts_fix4(r0y), ts_fix4(r0z), ts_fix4(r0a), f[0].rows[0], f[1].rows[0],
                           f[2].rows[0], f[3].rows[0]);
    ts_v4i_transpose_store(ts_fix4(r1x), ts_fix4(r1y), ts_fix4(r1z), ts_fix4(r1a), f[0].rows[1], f[1].rows[1],
                           f[2].rows[1], f[3].rows[1]);
    ts_v4i_transpose_store(ts_fix4(r2x), ts_fix4(r2y), ts_fix4(r2z), ts_fix4(r2a), f[0].rows[2], f[1].rows[2],
                           f[2].rows[2], f[3].rows[2]);
    const ts_v4d zero = {0.0, 0.0, 0.0, 0.0};
    ts_v4i_transpose_store(ts_fix4(nx), ts_fix4(ny), ts_fix4(nz), ts_fix4(zero * inv), f[0].rows[3], f[1].rows[3],
                           f[2].rows[3], f[3].rows[3]);
    const ts_v4d lim = {TS_FIX_LIMIT, TS_FIX_LIMIT, TS_FIX_LIMIT, TS_FIX_LIMIT};
    const ts_v4i ok = (ts_v4d_abs(r0x) < lim) & (ts_v4d_abs(r0y) < lim) & (ts_v4d_abs(r0z) < lim) &
                      (ts_v4d_abs(r0a) < lim) & (ts_v4d_abs(r1x) < lim) & (ts_v4d_abs(r1y) < lim) &
                      (ts_v4d_abs(r1z) < lim) & (ts_v4d_abs(r1a) < lim) & (ts_v4d_abs(r2x) < lim) &
                      (ts_v4d_abs(r2y) < lim) & (ts_v4d_abs(r2z) < lim) & (ts_v4d_abs(r2a) < lim);
    return (ok[0] ? 1 : 0) | (ok[1] ? 2 : 0) | (ok[2] ? 4 : 0) | (ok[3] ? 8 : 0);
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
    const ts_v4d hv = ts_unfix4(S->s), nv = ts_unfix4(S->s + 4);
    const double h[3] = {hv[0], hv[1], hv[2]}, ns[3] = {nv[0], nv[1], nv[2]};
    const double area = hv[3];
    double hl = sqrt(ts_geom_dot3(h, h));
    /* s = +1 if ns . h >= 0, else -1 (also for NaN), without a branch */
    double s = 1.0 - 2.0 * (double)!(ts_geom_dot3(ns, h) >= 0);
    g->area = area;
    g->curv = s * hl;
    g->gauss = 0.0;
    if (angles_on) g->gauss = (2.0 * 3.14159265358979323846 - nv[3]) / area;
    double ninv = -1.0 / sqrt(ts_geom_dot3(ns, ns));
    g->normal[0] = ns[0] * ninv;
    g->normal[1] = ns[1] * ninv;
    g->normal[2] = ns[2] * ninv;
}

/* Write a vertex geometry into the caches of vertex i. */
static inline void ts_geom_vertex_store(ts_vesicle *v, int32_t i, const ts_vtx_geom *g, bool angles_on)
{
    v->vr[i].area = g->area;
    v->vr[i].curv = g->curv;
    if (angles_on) v->gauss[i] = g->gauss;
    v->vr[i].normal[0] = g->normal[0];
    v->vr[i].normal[1] = g->normal[1];
    v->vr[i].normal[2] = g->normal[2];
}

/* ts_geom_triangle, inline for hot callers. */
TS_INLINE bool ts_geom_triangle_inline(ts_vesicle *v, int32_t t)
{
    const int32_t *T = v->m.tri[t];
    ts_tri_geom g;
    const bool angles = ts_geom_needs_angles(v);
    const bool ok = ts_geom_tri_compute(v->m.x[T[0]], v->m.x[T[1]], v->m.x[T[2]], angles, &g, &v->tfix[t], v->tafix[t]);
    if (v->p.scheme != TS_SCHEME_COTAN) memcpy(v->tnormal[t], g.normal, sizeof g.normal);
    v->tarea[t] = g.area;
    v->tvol[t] = g.vol;
    if (angles) memcpy(v->tangle[t], g.angle, sizeof g.angle);
    return ok;
}

/* Recompute area, volume, fixed-point contributions, angles (if needed) and the normal (for the
 * schemes that keep it) of triangle t. Returns false if the triangle is degenerate
 * (ts_geom_tri_compute). */
bool ts_geom_triangle(ts_vesicle *v, int32_t t);

/* The star corners v->scorner[i] (corner of i in each star triangle), from the topology. */
static inline void ts_geom_star_corners(ts_vesicle *v, int32_t i)
{
    const ts_mesh *m = &v->m;
    for (int j = 0; j < m->nn[i]; j++) v->scorner[i][j] = (uint8_t)ts_geom_corner_of(m->tri[m->star[i][j]], i);
}

/* Vertex i's star sums from its star's cached contributions (v->tfix, v->tafix), whatever v->vfix holds. */
void ts_geom_star_sum(const ts_vesicle *v, int32_t i, ts_star_fix *S);

/* Inward unit normal and corner cotangents of triangle t from the positions, with the bits a cache
 * would hold (diagnostics and tests; the moves do not keep them for the cotangent scheme). */
void ts_geom_triangle_shape(const ts_vesicle *v, int32_t t, double normal[3], double cot[3]);

/* The curvature scheme: recompute area, integrated curvature, Gaussian curvature and outward normal of
 * vertex i from its star's cached triangle data (ts_geom_triangle first for any triangle that changed);
 * also refreshes v->scorner[i] and the star sums v->vfix[i]. Dispatches on v->p.scheme. */
void ts_geom_vertex(ts_vesicle *v, int32_t i);

#endif
