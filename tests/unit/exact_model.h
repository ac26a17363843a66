/* SPDX-License-Identifier: GPL-3.0-or-later
 * An independent implementation of the model's documented energy (docs/physics.md) for the exact and
 * detailed-balance tests (tests/unit/test_exact_*.c, test_detailed_balance.c). It reads only the
 * positions, the rings (topology), the species table and the parameters; it computes the cotangent
 * curvature per EDGE from the angles opposite it (the docs' formula), not per triangle in fixed point
 * as src/core/geometry.h does, and it calls no function of the core. Any vertex may be given a trial
 * position (the "moved" vertex mv at xm).
 *
 * Bending: A_i = 1/8 sum_j (cot a_ij + cot b_ij) l_ij^2, h_i = 1/2 sum_j (cot a_ij + cot b_ij)(x_j - x_i),
 * curv_i = s |h_i| with s = sign(h_i . sum_t n_t) (n_t inward triangle normals), E = kappa/2 (curv/A - c0)^2 A.
 * Binding (bond_model 0): -(w_a + w_b)/2 if both ends have the bonding bit. Adhesion (model 1, step):
 * -ad_w if |z - z0| < dz for adhesive vertices. Active work of a move by d: f g (e . d) with e the outward
 * vertex normal -sum_t n_t / |sum_t n_t| at the trial position (model 0, g = 1). */
#ifndef TS_TESTS_EXACT_MODEL_H
#define TS_TESTS_EXACT_MODEL_H

#include <math.h>
#include <stdbool.h>

#include "vesicle.h"

typedef struct xm_ctx {
    const ts_vesicle *v;
    int32_t mv;     /* vertex at a trial position, or -1 */
    double xm[3];
} xm_ctx;

static inline const double *xm_pos(const xm_ctx *c, int32_t k)
{
    return k == c->mv ? c->xm : c->v->m.x[k];
}

static inline void xm_sub(const double *a, const double *b, double *o)
{
    o[0] = a[0] - b[0], o[1] = a[1] - b[1], o[2] = a[2] - b[2];
}
static inline double xm_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void xm_cross(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1], o[1] = a[2] * b[0] - a[0] * b[2], o[2] = a[0] * b[1] - a[1] * b[0];
}

/* cot of the angle at p between the rays to a and b */
static inline double xm_cot(const double *p, const double *a, const double *b)
{
    double u[3], t[3], c[3];
    xm_sub(a, p, u);
    xm_sub(b, p, t);
    xm_cross(u, t, c);
    return xm_dot(u, t) / sqrt(xm_dot(c, c));
}

/* Area, signed integrated curvature and outward unit normal of vertex w. */
static inline void xm_vertex(const xm_ctx *c, int32_t w, double *area, double *curv, double normal[3])
{
    const ts_mesh *m = &c->v->m;
    const int n = m->nn[w];
    const int32_t *r = m->ring[w];
    const double *xw = xm_pos(c, w);
    double h[3] = {0, 0, 0}, N[3] = {0, 0, 0}, A = 0;
    for (int j = 0; j < n; j++) {
        const double *xa = xm_pos(c, r[j]);
        const double *xp = xm_pos(c, r[(j + n - 1) % n]);
        const double *xn = xm_pos(c, r[(j + 1) % n]);
        /* edge (w, a): opposite angles at the previous and the next ring vertex */
        const double k = xm_cot(xp, xw, xa) + xm_cot(xn, xw, xa);
        double e[3];
        xm_sub(xa, xw, e);
        for (int q = 0; q < 3; q++) h[q] += 0.5 * k * e[q];
        A += 0.125 * k * xm_dot(e, e);
        /* inward normal of triangle (w, a, next) */
        double f[3], t[3];
        xm_sub(xn, xw, f);
        xm_cross(e, f, t);
        const double tl = sqrt(xm_dot(t, t));
        for (int q = 0; q < 3; q++) N[q] += t[q] / tl;
    }
    const double hl = sqrt(xm_dot(h, h));
    *area = A;
    *curv = xm_dot(h, N) >= 0 ? hl : -hl;
    if (normal) {
        const double nl = sqrt(xm_dot(N, N));
        for (int q = 0; q < 3; q++) normal[q] = -N[q] / nl;
    }
}

static inline const ts_species *xm_species(const ts_vesicle *v, int32_t w)
{
    return &v->p.species[v->species[w]];
}

static inline double xm_bending(const xm_ctx *c, int32_t w)
{
    double a, k;
    xm_vertex(c, w, &a, &k, NULL);
    const ts_species *s = xm_species(c->v, w);
    const double d = k / a - s->c0;
    return 0.5 * s->kappa * d * d * a;
}

static inline double xm_adhesion(const xm_ctx *c, int32_t w)
{
    const ts_params *p = &c->v->p;
    if (!p->adhesion_on || p->adhesion_model != TS_ADH_STEP || !(xm_species(c->v, w)->type & TS_TYPE_ADHESIVE))
        return 0.0;
    return fabs(xm_pos(c, w)[2] - p->z_adhesion) < p->adhesion_cutoff ? -xm_species(c->v, w)->adhesion : 0.0;
}

static inline double xm_binding(const ts_vesicle *v, int32_t a, int32_t b)
{
    const ts_species *sa = xm_species(v, a), *sb = xm_species(v, b);
    if (v->p.bond_model != 0) return NAN; /* only the universal model is implemented here */
    return (sa->type & TS_TYPE_BONDING) && (sb->type & TS_TYPE_BONDING) ? -0.5 * (sa->w + sb->w) : 0.0;
}

/* The energy terms that a move of c->mv changes: bending of mv and its ring, adhesion of mv. */
static inline double xm_local_energy(const xm_ctx *c)
{
    const int32_t i = c->mv;
    double e = xm_bending(c, i) + xm_adhesion(c, i);
    for (int j = 0; j < c->v->m.nn[i]; j++) e += xm_bending(c, c->v->m.ring[i][j]);
    return e;
}

/* The whole state energy: bending of every vertex, binding of every bond (from the rings), adhesion. */
static inline double xm_total_energy(const xm_ctx *c)
{
    const ts_mesh *m = &c->v->m;
    double e = 0;
    for (int32_t w = 0; w < m->nv; w++) {
        e += xm_bending(c, w) + xm_adhesion(c, w);
        for (int j = 0; j < m->nn[w]; j++)
            if (m->ring[w][j] > w) e += xm_binding(c->v, w, m->ring[w][j]);
    }
    return e;
}

/* The hard constraints of a vertex move of c->mv to c->xm (docs/physics.md): bonds in [1, dmax],
 * every other vertex farther than 1, the adhesion floor (flat models). */
static inline bool xm_allowed(const xm_ctx *c)
{
    const ts_vesicle *v = c->v;
    const int32_t i = c->mv;
    const double *x = c->xm, dmax2 = v->p.dmax * v->p.dmax;
    for (int j = 0; j < v->m.nn[i]; j++) {
        double d[3];
        xm_sub(v->m.x[v->m.ring[i][j]], x, d);
        const double d2 = xm_dot(d, d);
        if (d2 < 1.0 || d2 > dmax2) return false;
    }
    if (v->p.adhesion_on && (v->p.adhesion_model == TS_ADH_STEP || v->p.adhesion_model == TS_ADH_PARABOLIC) &&
        x[2] < v->p.z_adhesion)
        return false;
    for (int32_t k = 0; k < v->m.nv; k++) {
        if (k == i) continue;
        double d[3];
        xm_sub(v->m.x[k], x, d);
        if (xm_dot(d, d) <= 1.0) return false;
    }
    return true;
}

#endif
