/* SPDX-License-Identifier: GPL-3.0-or-later
 * schemes: the cotangent scheme with the mixed Voronoi area (Meyer, Desbrun, Schroeder & Barr 2003)
 * and the Juelicher dihedral-angle scheme (Juelicher 1996; Bian, Litvinov & Koumoutsakos 2020,
 * scheme B). docs/physics.md "Curvature schemes" has the formulas and where each breaks.
 *
 * Vertex i with ring j_0 .. j_{n-1} (cyclic) and star triangles t_k = (i, j_k, j_{k+1}), inward unit
 * normals n_k and areas A_k; e_k = x_{j_k} - x_i.
 *
 * Mixed (TS_SCHEME_COTAN_MIXED): the curvature vector is the REF one, h = sum_k cot(b)/2 e_a +
 * cot(a)/2 e_b over the star triangles (i, a, b), so |h| = A (C1 + C2) with the REF's A; the area is
 * Meyer's: per triangle the circumcentric (Voronoi) piece (cot(b) |e_a|^2 + cot(a) |e_b|^2)/8 if the
 * triangle is not obtuse, A_t/2 if it is obtuse at i, A_t/4 if it is obtuse at a or b. The pieces
 * of a triangle sum to A_t, so the areas partition the surface; none is negative.
 * Stored: area = A_mixed, curv = s |h| (s as in the REF), so C1 + C2 = |h| / A_mixed.
 *
 * Juelicher (TS_SCHEME_JULICHER): edge (i, j_k) between t_{k-1} and t_k has length l_k and signed
 * dihedral angle theta_k = atan2((n_{k-1} x n_k) . e_k / l_k, n_{k-1} . n_k), positive where the
 * surface is convex (a sphere). The integrated mean curvature of the surface is
 * sum_edges l theta / 2 (4 pi R on a sphere of radius R); half of each edge goes to each end, so
 * M_i = (1/4) sum_k l_k theta_k, and with the barycentric area A_i = sum_k A_k / 3,
 * C1 + C2 = 2 H_i = 2 M_i / A_i. Stored: area = A_i, curv = A_i (C1 + C2) = (1/2) sum_k l_k theta_k,
 * whose sign comes from the angles themselves. l theta is cached per triangle edge (v->tedge, the
 * same bits in both triangles of the edge: it is computed from the end with the lower index, and
 * seen from the other end every factor changes sign exactly); the moves recompute the edges whose
 * dihedral angle they change (ts_scheme_star_edges, ts_scheme_edge), so a vertex sums cached values.
 *
 * Both: normal = -(sum_k n_k) / |sum_k n_k| (outward, as the REF); with curvature_model 1 or 2,
 * gauss = (2 pi - sum of the corner angles at i) / area, the corner angle being
 * atan2(2 A_k, e_k . e_{k+1}). */
#include "schemes.h"

#include <math.h>
#include <string.h>

static const double PI = 3.14159265358979323846;

static inline double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline int corner_of(const int32_t *T, int32_t i)
{
    return (T[1] == i) + 2 * (T[2] == i);
}

/* l theta of edge (a, w) seen from a: w = ring[a][j], between star[a][j-1] and star[a][j]. *tl, *tr
 * receive those two triangles. */
static double edge_value(const ts_vesicle *v, int32_t a, int j, int32_t *tl, int32_t *tr)
{
    const ts_mesh *m = &v->m;
    const int nn = m->nn[a];
    *tl = m->star[a][j > 0 ? j - 1 : nn - 1];
    *tr = m->star[a][j];
    const double *n1 = v->tnormal[*tl], *n2 = v->tnormal[*tr];
    const double *xa = m->x[a], *xw = m->x[m->ring[a][j]];
    const double e[3] = {xw[0] - xa[0], xw[1] - xa[1], xw[2] - xa[2]};
    const double c[3] = {n1[1] * n2[2] - n1[2] * n2[1], n1[2] * n2[0] - n1[0] * n2[2], n1[0] * n2[1] - n1[1] * n2[0]};
    const double l = sqrt(dot3(e, e));
    return l * atan2(dot3(c, e), l * dot3(n1, n2)); /* atan2((n1 x n2) . e / l, n1 . n2), l > 0 */
}

void ts_scheme_edge(ts_vesicle *v, int32_t u, int32_t w)
{
    const ts_mesh *m = &v->m;
    const int32_t a = u < w ? u : w, b = u < w ? w : u;
    const int j = ts_mesh_ring_index(m, a, b);
    if (j < 0) return;
    int32_t t[2];
    const double val = edge_value(v, a, j, &t[0], &t[1]);
    for (int q = 0; q < 2; q++) {
        const int32_t *T = m->tri[t[q]];
        v->tedge[t[q]][3 - corner_of(T, a) - corner_of(T, b)] = val;
    }
}

void ts_scheme_star_edges(ts_vesicle *v, int32_t i)
{
    const int nn = v->m.nn[i];
    const int32_t *ring = v->m.ring[i];
    for (int j = 0; j < nn; j++) {
        ts_scheme_edge(v, i, ring[j]);
        ts_scheme_edge(v, ring[j], ring[j + 1 < nn ? j + 1 : 0]);
    }
}

void ts_scheme_all_edges(ts_vesicle *v)
{
    for (int32_t b = 0; b < v->m.nb; b++) ts_scheme_edge(v, v->m.bond[b][0], v->m.bond[b][1]);
}

int32_t ts_scheme_check_edges(const ts_vesicle *v)
{
    const ts_mesh *m = &v->m;
    int32_t bad = 0;
    for (int32_t a = 0; a < m->nv; a++)
        for (int j = 0; j < m->nn[a]; j++) {
            const int32_t b = m->ring[a][j];
            if (b < a) continue;
            int32_t t[2];
            const double val = edge_value(v, a, j, &t[0], &t[1]);
            for (int q = 0; q < 2; q++) {
                const int32_t *T = m->tri[t[q]];
                bad += memcmp(&v->tedge[t[q]][3 - corner_of(T, a) - corner_of(T, b)], &val, sizeof val) != 0;
            }
        }
    return bad;
}

const char *ts_scheme_name(ts_scheme s)
{
    switch (s) {
    case TS_SCHEME_COTAN: return "cotangent";
    case TS_SCHEME_COTAN_MIXED: return "cotangent_mixed";
    case TS_SCHEME_JULICHER: return "julicher";
    }
    return NULL;
}

/* Sum of the corner angles at i, atan2(2 A_k, e_k . e_{k+1}) (curvature_model 1 and 2). */
static double angle_sum(const ts_vesicle *v, int32_t i)
{
    const ts_mesh *m = &v->m;
    const int nn = m->nn[i];
    const double *xi = m->x[i];
    double s = 0, ea[3], eb[3];
    const double *q = m->x[m->ring[i][0]];
    for (int c = 0; c < 3; c++) ea[c] = q[c] - xi[c];
    for (int k = 0; k < nn; k++) {
        q = m->x[m->ring[i][k + 1 < nn ? k + 1 : 0]];
        for (int c = 0; c < 3; c++) eb[c] = q[c] - xi[c];
        s += atan2(2.0 * v->tarea[m->star[i][k]], dot3(ea, eb));
        for (int c = 0; c < 3; c++) ea[c] = eb[c];
    }
    return s;
}

/* Area, curvature and Gaussian curvature done: the outward normal from the sum of inward normals. */
static void finish(ts_vesicle *v, int32_t i, double area, double curv, const double ns[3])
{
    v->vr[i].area = area;
    v->vr[i].curv = curv;
    if (v->p.curvature_model == 1 || v->p.curvature_model == 2) v->gauss[i] = (2.0 * PI - angle_sum(v, i)) / area;
    double nl = sqrt(dot3(ns, ns));
    v->vr[i].normal[0] = -ns[0] / nl;
    v->vr[i].normal[1] = -ns[1] / nl;
    v->vr[i].normal[2] = -ns[2] / nl;
}

static void vertex_julicher(ts_vesicle *v, int32_t i)
{
    const ts_mesh *m = &v->m;
    const int nn = m->nn[i];
    const int32_t *star = m->star[i];
    uint8_t *sc = v->scorner[i];
    double ns[3] = {0, 0, 0}, area = 0, ltheta = 0;
    for (int k = 0; k < nn; k++) {
        const int32_t t = star[k];
        const int c = corner_of(m->tri[t], i);
        sc[k] = (uint8_t)c;
        const double *n = v->tnormal[t];
        ns[0] += n[0];
        ns[1] += n[1];
        ns[2] += n[2];
        area += v->tarea[t];
        /* edge (i, ring[k]) of star[k] = (i, ring[k], ring[k+1]): opposite the corner of ring[k+1] */
        ltheta += v->tedge[t][c == 0 ? 2 : c - 1];
    }
    finish(v, i, area / 3.0, 0.5 * ltheta, ns);
}

static void vertex_mixed(ts_vesicle *v, int32_t i)
{
    const ts_mesh *m = &v->m;
    const int nn = m->nn[i];
    const int32_t *ring = m->ring[i], *star = m->star[i];
    const double *xi = m->x[i];
    uint8_t *sc = v->scorner[i];
    double ns[3] = {0, 0, 0}, h[3] = {0, 0, 0}, area = 0, ea[3], eb[3];
    const double *q = m->x[ring[0]];
    for (int c = 0; c < 3; c++) ea[c] = q[c] - xi[c];
    double laa = dot3(ea, ea);
    for (int k = 0; k < nn; k++) {
        const int32_t t = star[k];
        sc[k] = (uint8_t)corner_of(m->tri[t], i);
        const double *n = v->tnormal[t];
        ns[0] += n[0];
        ns[1] += n[1];
        ns[2] += n[2];
        q = m->x[ring[k + 1 < nn ? k + 1 : 0]];
        for (int c = 0; c < 3; c++) eb[c] = q[c] - xi[c];
        const double at = v->tarea[t];
        const double dab = dot3(ea, eb), lbb = dot3(eb, eb);
        const double da = laa - dab; /* at a: (x_i - x_a) . (x_b - x_a) */
        const double db = lbb - dab; /* at b: (x_i - x_b) . (x_a - x_b) */
        const double inv = 0.5 / at; /* cot = dot / |cross| = dot / (2 A_t) */
        const double cota = da * inv, cotb = db * inv;
        h[0] += 0.5 * (cotb * ea[0] + cota * eb[0]);
        h[1] += 0.5 * (cotb * ea[1] + cota * eb[1]);
        h[2] += 0.5 * (cotb * ea[2] + cota * eb[2]);
        if (dab < 0) area += 0.5 * at;                          /* obtuse at i */
        else if (da < 0 || db < 0) area += 0.25 * at;           /* obtuse at a or b */
        else area += 0.125 * (cotb * laa + cota * lbb);         /* Voronoi (circumcentric) piece */
        for (int c = 0; c < 3; c++) ea[c] = eb[c];
        laa = lbb;
    }
    /* sign as the REF: +1 if (sum of inward normals) . h >= 0 */
    const double s = dot3(ns, h) >= 0 ? 1.0 : -1.0;
    finish(v, i, area, s * sqrt(dot3(h, h)), ns);
}

void ts_scheme_vertex(ts_vesicle *v, int32_t i)
{
    if (v->p.scheme == TS_SCHEME_JULICHER) vertex_julicher(v, i);
    else vertex_mixed(v, i);
}
