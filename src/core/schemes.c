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
 * whose sign comes from the angles themselves.
 *
 * Both: normal = -(sum_k n_k) / |sum_k n_k| (outward, as the REF); with curvature_model 1 or 2,
 * gauss = (2 pi - sum of the corner angles at i) / area, the corner angle being
 * atan2(2 A_k, e_k . e_{k+1}). */
#include "schemes.h"

#include <math.h>

static const double PI = 3.14159265358979323846;

static inline double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline int corner_of(const int32_t *T, int32_t i)
{
    return (T[1] == i) + 2 * (T[2] == i);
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

void ts_scheme_vertex(ts_vesicle *v, int32_t i)
{
    const ts_mesh *m = &v->m;
    const int nn = m->nn[i];
    const int32_t *ring = m->ring[i], *star = m->star[i];
    const double(*x)[3] = (const double(*)[3])m->x;
    const double *xi = x[i];
    const bool angles_on = v->p.curvature_model == 1 || v->p.curvature_model == 2;
    const bool julicher = v->p.scheme == TS_SCHEME_JULICHER;
    uint8_t *sc = v->scorner[i];

    double e[TS_MAX_VALENCE][3];
    for (int k = 0; k < nn; k++) {
        const double *q = x[ring[k]];
        e[k][0] = q[0] - xi[0];
        e[k][1] = q[1] - xi[1];
        e[k][2] = q[2] - xi[2];
    }
    double ns[3] = {0, 0, 0}, h[3] = {0, 0, 0};
    double area = 0, angles = 0, ltheta = 0;
    for (int k = 0; k < nn; k++) {
        const int32_t t = star[k];
        sc[k] = (uint8_t)corner_of(m->tri[t], i);
        const double *n = v->tnormal[t];
        const double at = v->tarea[t];
        const int kn = k + 1 < nn ? k + 1 : 0;
        const double *ea = e[k], *eb = e[kn];
        ns[0] += n[0];
        ns[1] += n[1];
        ns[2] += n[2];
        const double dab = dot3(ea, eb);
        if (angles_on) angles += atan2(2.0 * at, dab);
        if (julicher) {
            area += at / 3.0;
            /* edge (i, ring[k]) between star[k-1] and star[k] */
            const double *n1 = v->tnormal[star[k > 0 ? k - 1 : nn - 1]];
            double c[3] = {n1[1] * n[2] - n1[2] * n[1], n1[2] * n[0] - n1[0] * n[2], n1[0] * n[1] - n1[1] * n[0]};
            double l = sqrt(dot3(ea, ea));
            ltheta += l * atan2(dot3(c, ea) / l, dot3(n1, n));
        } else {
            const double laa = dot3(ea, ea), lbb = dot3(eb, eb);
            const double da = laa - dab; /* at a: (x_i - x_a) . (x_b - x_a) */
            const double db = lbb - dab; /* at b: (x_i - x_b) . (x_a - x_b) */
            const double inv = 0.5 / at; /* cot = dot / |cross| = dot / (2 A_t) */
            const double cota = da * inv, cotb = db * inv;
            h[0] += 0.5 * (cotb * ea[0] + cota * eb[0]);
            h[1] += 0.5 * (cotb * ea[1] + cota * eb[1]);
            h[2] += 0.5 * (cotb * ea[2] + cota * eb[2]);
            if (dab < 0) area += 0.5 * at;
            else if (da < 0 || db < 0) area += 0.25 * at;
            else area += 0.125 * (cotb * laa + cota * lbb);
        }
    }
    double curv;
    if (julicher) {
        curv = 0.5 * ltheta;
    } else {
        double s = dot3(ns, h) >= 0 ? 1.0 : -1.0;
        curv = s * sqrt(dot3(h, h));
    }
    v->area[i] = area;
    v->curv[i] = curv;
    if (angles_on) v->gauss[i] = (2.0 * PI - angles) / area;
    double nl = sqrt(dot3(ns, ns));
    v->normal[i][0] = -ns[0] / nl;
    v->normal[i][1] = -ns[1] / nl;
    v->normal[i][2] = -ns[2] / nl;
}
