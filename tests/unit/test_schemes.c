/* SPDX-License-Identifier: GPL-3.0-or-later
 * Curvature schemes (issue 6; docs/physics.md "Curvature schemes"): the REF cotangent scheme, the
 * cotangent scheme with the mixed Voronoi area and the Juelicher dihedral-angle scheme.
 *  - sphere_regular: the bipyramid projected onto a sphere; the vertex areas partition the mesh area;
 *    bending energy -> 8 pi kappa and 2 pi kappa (2 - c0 R)^2 and pointwise mean curvature -> 1/R, with
 *    per-scheme tolerances C / nshell^q that shrink with nshell;
 *  - sphere_irregular: the same on irregular meshes (random flips and jitter; a thermal Monte Carlo
 *    mesh), with looser bounds that do not shrink;
 *  - mixed_is_circumcentric_where_acute: the mixed area is the circumcentric one at every vertex with
 *    no obtuse star triangle, and differs at the others;
 *  - obtuse_star, dmax_runaway: where the circumcentric area fails (negative areas and energies; the
 *    runaway once dmax >= 2) and the other two do not;
 *  - gauss_bonnet: sum K A = 4 pi with every scheme;
 *  - local_equals_full: the local energy change of vertex moves and flips equals a full
 *    recomputation, and every cache equals a recomputation bit for bit, per scheme and energy term;
 *  - prevent_obtuse: with the flag no triangle is ever right or obtuse (and the moves that would make
 *    one are counted as TS_REJ_OBTUSE; flips all but stop); without it some are. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "geometry.h"
#include "harness.h"
#include "moves.h"
#include "rng.h"
#include "schemes.h"
#include "sweep.h"
#include "vesicle.h"

static const double PI = 3.14159265358979323846;

#define NSCHEMES 3
static const ts_scheme SCHEMES[NSCHEMES] = {TS_SCHEME_COTAN, TS_SCHEME_COTAN_MIXED, TS_SCHEME_JULICHER};

/* Mean bond length the sphere meshes are scaled to (that of a typical run: bonds in (1, 1.7]). */
#define MEAN_BOND 1.3

static void project(ts_vesicle *v, double R)
{
    for (int32_t i = 0; i < v->m.nv; i++) {
        double *x = v->m.x[i];
        double l = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        for (int k = 0; k < 3; k++) x[k] *= R / l;
    }
}

static double mean_bond(const ts_vesicle *v)
{
    double s = 0;
    for (int32_t b = 0; b < v->m.nb; b++) {
        const double *a = v->m.x[v->m.bond[b][0]], *c = v->m.x[v->m.bond[b][1]];
        double d[3] = {a[0] - c[0], a[1] - c[1], a[2] - c[2]};
        s += sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    return s / v->m.nb;
}

/* A triangle whose inward normal does not point towards the centre (on a sphere: folded over). */
static int32_t folded_triangles(const ts_vesicle *v)
{
    int32_t n = 0;
    for (int32_t t = 0; t < v->m.nt; t++) {
        const int32_t *T = v->m.tri[t];
        double c = 0, normal[3];
        ts_geom_triangle_shape(v, t, normal, NULL);
        for (int k = 0; k < 3; k++) c += normal[k] * (v->m.x[T[0]][k] + v->m.x[T[1]][k] + v->m.x[T[2]][k]);
        n += !(c < 0);
    }
    return n;
}

static int32_t obtuse_triangles(const ts_vesicle *v)
{
    int32_t n = 0;
    for (int32_t t = 0; t < v->m.nt; t++) {
        const int32_t *T = v->m.tri[t];
        n += ts_tri_right_or_obtuse(v->m.x[T[0]], v->m.x[T[1]], v->m.x[T[2]]);
    }
    return n;
}

/* Cosine of the smallest corner angle of the triangle with corners a, b, c. */
static double max_corner_cos(const double *a, const double *b, const double *c)
{
    const double *P[3] = {a, b, c};
    double worst = -1;
    for (int k = 0; k < 3; k++) {
        const double *o = P[k], *p = P[(k + 1) % 3], *q = P[(k + 2) % 3];
        double u[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]}, w[3] = {q[0] - o[0], q[1] - o[1], q[2] - o[2]};
        double cs = (u[0] * w[0] + u[1] * w[1] + u[2] * w[2]) /
                    sqrt((u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]));
        if (cs > worst) worst = cs;
    }
    return worst;
}

/* Triangle t is acceptable in an irregular sphere mesh: not folded (its inward normal, from the
 * positions, points towards the centre) and no corner angle below MIN_ANGLE. */
#define MIN_ANGLE_COS 0.906307787 /* cos 25 degrees: MIN_ANGLE */
static bool tri_ok(const ts_mesh *m, int32_t t)
{
    const int32_t *T = m->tri[t];
    const double *a = m->x[T[0]], *b = m->x[T[1]], *c = m->x[T[2]];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    double s = 0;
    for (int k = 0; k < 3; k++) s += n[k] * (a[k] + b[k] + c[k]);
    return s < 0 && max_corner_cos(a, b, c) <= MIN_ANGLE_COS;
}

static bool star_ok(const ts_mesh *m, int32_t i)
{
    for (int j = 0; j < m->nn[i]; j++)
        if (!tri_ok(m, m->star[i][j])) return false;
    return true;
}

/* How a sphere mesh is made irregular. */
typedef enum {
    MESH_REGULAR, /* the bipyramid projected onto the sphere */
    MESH_RANDOM,  /* then random flips and a random tangential jitter */
    MESH_THERMAL  /* the bipyramid after passive Monte Carlo sweeps, projected onto the sphere */
} mesh_kind;

/* A passive vesicle of the given scheme whose vertices lie on a sphere scaled to MEAN_BOND; *R is
 * the radius. MESH_RANDOM: nb flip attempts on random bonds, accepted whatever the energy if the hard
 * tests pass (dmax 1.7) and undone unless both new triangles pass tri_ok; then every
 * vertex moved by a random tangential displacement of up to 0.3 mean bonds per axis, projected back
 * onto the sphere, and undone unless its star passes tri_ok. (Without the shape test, flips of the
 * projected bipyramid make sliver triangles standing on edge, whose normals say nothing about the
 * sphere.) MESH_THERMAL: 100 sweeps of the scheme's own passive Monte Carlo, then the projection. */
static void sphere_vesicle(ts_vesicle *v, int nshell, ts_scheme scheme, mesh_kind kind, uint64_t seed, double *R)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = nshell;
    p.ncmc = 0;
    p.f = 0;
    p.kappa = 20.0;
    p.scheme = scheme;
    ts_rng *rng = ts_rng_create(seed);
    CHECK(ts_vesicle_create(v, &p, rng) == 0);
    if (kind == MESH_THERMAL)
        for (int s = 0; s < 100; s++) ts_sweep(v, rng);
    project(v, 1.0);
    *R = MEAN_BOND / mean_bond(v);
    project(v, *R);
    ts_vesicle_refresh(v);
    if (kind == MESH_RANDOM) {
        ts_mesh *m = &v->m;
        for (int32_t q = 0; q < m->nb; q++) {
            int32_t b = (int32_t)ts_rng_uniform_int(rng, (uint32_t)m->nb);
            if (ts_move_flip_u(v, b, -1.0, NULL) != TS_MOVE_ACCEPTED) continue;
            if (!star_ok(m, m->bond[b][0])) ts_move_flip_u(v, b, -1.0, NULL); /* a flip is its own inverse */
        }
        for (int32_t i = 0; i < m->nv; i++) {
            double *x = m->x[i];
            const double xo[3] = {x[0], x[1], x[2]};
            double d[3], r = 0;
            for (int k = 0; k < 3; k++) d[k] = 0.3 * MEAN_BOND * (2 * ts_rng_uniform(rng) - 1);
            for (int k = 0; k < 3; k++) r += d[k] * x[k] / *R;
            for (int k = 0; k < 3; k++) x[k] += d[k] - r * x[k] / *R;
            double l = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
            for (int k = 0; k < 3; k++) x[k] *= *R / l;
            if (!star_ok(m, i)) memcpy(x, xo, sizeof xo);
        }
        ts_vesicle_refresh(v);
    }
    ts_rng_destroy(rng);
}

typedef struct sphere_err {
    double partition; /* |sum of vertex areas / mesh area - 1| */
    double area;      /* |mesh area / 4 pi R^2 - 1| */
    double energy;    /* |E / 8 pi kappa - 1| */
    double energy_c0; /* c0 R = 0.5: |E / 2 pi kappa (2 - c0 R)^2 - 1| */
    double hmax, hrms; /* pointwise |H R - 1| */
    double hmax6;      /* the same over the vertices of valence 6 */
    int32_t obtuse, folded, negative_area;
    int valence_min, valence_max;
} sphere_err;

static void sphere_measure(int nshell, ts_scheme scheme, mesh_kind kind, sphere_err *out)
{
    ts_vesicle v;
    double R;
    sphere_vesicle(&v, nshell, scheme, kind, 1000 + (uint64_t)nshell, &R);
    ts_energy e;
    ts_energy_full(&v, &e);
    double sum = 0, worst = 0, sq = 0;
    out->negative_area = 0;
    out->hmax6 = 0;
    out->valence_min = TS_MAX_VALENCE, out->valence_max = 0;
    for (int32_t i = 0; i < v.m.nv; i++) {
        sum += v.vr[i].area;
        out->negative_area += !(v.vr[i].area > 0);
        double d = fabs(v.vr[i].curv / (2 * v.vr[i].area) * R - 1);
        if (!(d <= worst)) worst = d;
        if (v.m.nn[i] == 6 && !(d <= out->hmax6)) out->hmax6 = d;
        sq += d * d;
        if (v.m.nn[i] < out->valence_min) out->valence_min = v.m.nn[i];
        if (v.m.nn[i] > out->valence_max) out->valence_max = v.m.nn[i];
    }
    out->partition = fabs(sum / v.total_area - 1);
    out->area = fabs(v.total_area / (4 * PI * R * R) - 1);
    out->energy = fabs(e.bending / (8 * PI * 20.0) - 1);
    out->hmax = worst;
    out->hrms = sqrt(sq / v.m.nv);
    out->obtuse = obtuse_triangles(&v);
    out->folded = folded_triangles(&v);
    for (int32_t i = 0; i < v.m.nv; i++) v.vr[i].c0 = 0.5 / R;
    ts_energy_full(&v, &e);
    out->energy_c0 = fabs(e.bending / (2 * PI * 20.0 * 1.5 * 1.5) - 1);
    ts_vesicle_free(&v);
}

/* Regular sphere: tolerances C / nshell^2 on the energies (c0 = 0 and c0 R = 0.5) and C / nshell^q on
 * the pointwise mean curvature at the vertices of valence 6; rms over all vertices C / nshell. Set
 * about 5-10% above the measured maxima of C over nshell 5-60 (docs/physics.md lists the errors).
 * Juelicher's pointwise H converges at first order only, and at the twelve... here seven
 * disclinations of the bipyramid (valence 4 and 5) it stays off by up to 50% at every nshell (a cone
 * point: barycentric area and edge curvature do not match), which is bounded separately. */
typedef struct tolerance {
    double energy, energy_c0; /* regular: C in C / nshell^2; irregular: the bound */
    double h6;                /* regular: C in C / nshell^q with q = h6_order; irregular: rms bound */
    int h6_order;
    double hmax;              /* regular: bound on max |HR - 1| over all vertices (any nshell) */
} tolerance;

static const tolerance TOL_REGULAR[NSCHEMES] = {
    {0.80, 0.80, 0.040, 2, 0.04 / 25}, /* cotangent: measured E 0.769, E(c0) 0.769, H 0.037 (nshell 5) */
    {0.80, 0.80, 0.040, 2, 0.04 / 25}, /* cotangent_mixed: no obtuse triangle, so the same numbers */
    {0.35, 0.75, 0.60, 1, 0.51},       /* julicher: E 0.320, E(c0) 0.707, H(val. 6) 0.566, max H 0.49996 */
};

static void sphere_regular(void)
{
    const int ns[] = {5, 10, 20, 30, 60};
    for (int s = 0; s < NSCHEMES; s++) {
        const char *name = ts_scheme_name(SCHEMES[s]);
        const tolerance *tol = &TOL_REGULAR[s];
        sphere_err prev = {0};
        for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
            sphere_err e;
            sphere_measure(ns[k], SCHEMES[s], MESH_REGULAR, &e);
            fprintf(stderr,
                    "  %-15s nshell %2d regular: sum(A_i)/A-1 %.1e A/4piR^2-1 %.2e E %.3e E(c0) %.3e max|HR-1| %.3e "
                    "rms %.3e valence-6 max %.3e\n",
                    name, ns[k], e.partition, e.area, e.energy, e.energy_c0, e.hmax, e.hrms, e.hmax6);
            const double n = ns[k], n2 = n * n;
            CHECK_MSG(e.obtuse == 0, "%s nshell %d: %d obtuse triangles on the regular mesh", name, ns[k], e.obtuse);
            CHECK_MSG(e.partition < 1e-12, "%s nshell %d: vertex areas sum to the mesh area within %.3g", name, ns[k],
                      e.partition);
            CHECK_MSG(e.negative_area == 0, "%s nshell %d: %d vertex areas <= 0", name, ns[k], e.negative_area);
            CHECK_MSG(e.energy < tol->energy / n2, "%s nshell %d: energy error %.3g", name, ns[k], e.energy);
            CHECK_MSG(e.energy_c0 < tol->energy_c0 / n2, "%s nshell %d: energy(c0) error %.3g", name, ns[k],
                      e.energy_c0);
            CHECK_MSG(e.hmax6 < tol->h6 / pow(n, tol->h6_order), "%s nshell %d: pointwise H error (valence 6) %.3g",
                      name, ns[k], e.hmax6);
            CHECK_MSG(e.hrms < 0.6 / n, "%s nshell %d: rms pointwise H error %.3g", name, ns[k], e.hrms);
            CHECK_MSG(e.hmax < tol->hmax, "%s nshell %d: pointwise H error %.3g", name, ns[k], e.hmax);
            if (k > 0) {
                CHECK_MSG(e.energy < prev.energy && e.energy_c0 < prev.energy_c0,
                          "%s: energy error does not shrink from nshell %d to %d", name, ns[k - 1], ns[k]);
                CHECK_MSG(e.hmax6 < prev.hmax6 && e.hrms < prev.hrms,
                          "%s: pointwise error does not shrink from nshell %d to %d", name, ns[k - 1], ns[k]);
            }
            prev = e;
        }
    }
}

/* Irregular spheres (MESH_RANDOM: about 26% obtuse triangles, valence 4-10; MESH_THERMAL: 13-17%):
 * bounds that do not shrink with nshell, 1.3-2.7 times the measured maxima over nshell 10-30
 * (docs/physics.md). The circumcentric scheme's pointwise curvature has no bound there: a vertex whose
 * dual area comes out near zero or negative (obtuse triangles) gets any value (the rms |HR - 1| of a
 * thermal mesh has ranged from 3e-5 to 13 between trajectories), so only its energy is bounded; the
 * mixed and barycentric areas are positive on every mesh. */
static const tolerance TOL_IRREGULAR[NSCHEMES] = {
    {0.012, 0.012, INFINITY, 0, 0}, /* cotangent: measured E 7.5e-3, E(c0) 7.3e-3 */
    {0.012, 0.012, 0.15, 0, 0},     /* cotangent_mixed: E 4.4e-3, E(c0) 5.6e-3, rms H 0.100 */
    {0.03, 0.05, 0.25, 0, 0},       /* julicher: E 1.75e-2, E(c0) 3.3e-2, rms H 0.184 */
};

static void sphere_irregular(void)
{
    const int ns[] = {10, 20, 30};
    for (int s = 0; s < NSCHEMES; s++) {
        const char *name = ts_scheme_name(SCHEMES[s]);
        const tolerance *tol = &TOL_IRREGULAR[s];
        for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
            for (int kind = MESH_RANDOM; kind <= MESH_THERMAL; kind++) {
                sphere_err e;
                sphere_measure(ns[k], SCHEMES[s], (mesh_kind)kind, &e);
                const char *mk = kind == MESH_RANDOM ? "random" : "thermal";
                fprintf(stderr,
                        "  %-15s nshell %2d %-7s: sum(A_i)/A-1 %.1e E %.3e E(c0) %.3e max|HR-1| %.3e rms %.3e "
                        "obtuse %.3f valence %d-%d A_i<=0: %d\n",
                        name, ns[k], mk, e.partition, e.energy, e.energy_c0, e.hmax, e.hrms,
                        (double)e.obtuse / (10.0 * ns[k] * ns[k]), e.valence_min, e.valence_max, e.negative_area);
                CHECK_MSG(e.folded == 0, "%s nshell %d %s: %d folded triangles", name, ns[k], mk, e.folded);
                CHECK_MSG(e.obtuse > 0, "%s nshell %d %s: no obtuse triangle", name, ns[k], mk);
                CHECK_MSG(e.partition < 1e-12, "%s nshell %d %s: vertex areas sum to the mesh area within %.3g", name,
                          ns[k], mk, e.partition);
                CHECK_MSG(e.energy < tol->energy, "%s nshell %d %s: energy error %.3g", name, ns[k], mk, e.energy);
                CHECK_MSG(e.energy_c0 < tol->energy_c0, "%s nshell %d %s: energy(c0) error %.3g", name, ns[k], mk,
                          e.energy_c0);
                if (SCHEMES[s] != TS_SCHEME_COTAN) {
                    CHECK_MSG(e.hrms < tol->h6, "%s nshell %d %s: rms pointwise H error %.3g", name, ns[k], mk, e.hrms);
                    CHECK_MSG(e.negative_area == 0, "%s nshell %d %s: %d vertex areas <= 0", name, ns[k], mk,
                              e.negative_area);
                }
            }
        }
    }
}

/* Where no star triangle of a vertex is obtuse, the mixed area is the circumcentric one and the
 * curvature the same; where one is, the areas differ (on a thermal mesh, both kinds occur). */
static void mixed_is_circumcentric_where_acute(void)
{
    ts_vesicle v;
    double R;
    sphere_vesicle(&v, 10, TS_SCHEME_COTAN, MESH_THERMAL, 99, &R);
    ts_energy_full(&v, NULL);
    const int32_t nv = v.m.nv;
    double *area = malloc(sizeof(double) * (size_t)nv), *curv = malloc(sizeof(double) * (size_t)nv);
    for (int32_t i = 0; i < nv; i++) area[i] = v.vr[i].area, curv[i] = v.vr[i].curv;
    v.p.scheme = TS_SCHEME_COTAN_MIXED;
    ts_energy_full(&v, NULL);
    int same = 0, differ = 0, bad = 0, obtuse_same = 0;
    for (int32_t i = 0; i < nv; i++) {
        bool obtuse = false;
        for (int j = 0; j < v.m.nn[i]; j++) {
            const int32_t *T = v.m.tri[v.m.star[i][j]];
            const double *a = v.m.x[T[0]], *b = v.m.x[T[1]], *c = v.m.x[T[2]];
            /* strictly obtuse: Meyer's rule switches at a cotangent below 0 */
            double ab[3], ac[3], bc[3];
            for (int k = 0; k < 3; k++) ab[k] = b[k] - a[k], ac[k] = c[k] - a[k], bc[k] = c[k] - b[k];
            double da = ab[0] * ac[0] + ab[1] * ac[1] + ab[2] * ac[2];
            double db = -(ab[0] * bc[0] + ab[1] * bc[1] + ab[2] * bc[2]);
            double dc = ac[0] * bc[0] + ac[1] * bc[1] + ac[2] * bc[2];
            obtuse |= da < 0 || db < 0 || dc < 0;
        }
        /* the cotangent scheme's star sums are rounded to 2^-40 (geometry.h), the mixed one's are not:
         * equal means equal to 1e-11 relative (a few units of that rounding) */
        bool eq = fabs(v.vr[i].area - area[i]) <= 1e-11 * area[i] &&
                  fabs(v.vr[i].curv - curv[i]) <= 1e-11 * fabs(curv[i]);
        if (obtuse) differ += !eq, obtuse_same += eq;
        else same++, bad += !eq;
    }
    fprintf(stderr, "  acute stars %d (all equal: %s); obtuse stars: %d with a different area, %d the same\n", same,
            bad ? "no" : "yes", differ, obtuse_same);
    CHECK_MSG(bad == 0, "%d vertices with an acute star have a mixed area != circumcentric", bad);
    CHECK(same > 0 && differ > 0);
    free(area);
    free(curv);
    ts_vesicle_free(&v);
}

/* A vertex pushed next to the far edge of its star makes the triangle on that edge almost flat and
 * obtuse at the vertex: the circumcentric dual area of the edge's ends goes negative (the REF's
 * failure, reference-model.md §3.2) and their bending energy with it; the mixed and barycentric
 * areas stay positive. */
static void obtuse_star(void)
{
    for (int s = 0; s < NSCHEMES; s++) {
        ts_vesicle v;
        double R;
        sphere_vesicle(&v, 6, SCHEMES[s], MESH_REGULAR, 7, &R);
        int32_t i = 0;
        while (v.m.nn[i] != 6) i++;
        const int32_t a = v.m.ring[i][0], b = v.m.ring[i][1];
        for (int k = 0; k < 3; k++) v.m.x[i][k] = 0.99 * 0.5 * (v.m.x[a][k] + v.m.x[b][k]) + 0.01 * v.m.x[i][k];
        ts_energy e;
        ts_energy_full(&v, &e);
        CHECK(folded_triangles(&v) == 0);
        double amin = INFINITY, emin = INFINITY;
        for (int32_t j = 0; j < v.m.nv; j++) {
            if (v.vr[j].area < amin) amin = v.vr[j].area;
            if (v.vr[j].ebend < emin) emin = v.vr[j].ebend;
        }
        fprintf(stderr, "  %-15s vertex next to an edge: A_a %.3f A_b %.3f min A_i %.3f min E_i %.3f E %.2f\n",
                ts_scheme_name(SCHEMES[s]), v.vr[a].area, v.vr[b].area, amin, emin, e.bending);
        if (SCHEMES[s] == TS_SCHEME_COTAN) {
            CHECK_MSG(v.vr[a].area < 0 && v.vr[b].area < 0 && emin < 0,
                      "the circumcentric area did not fail as expected");
        } else {
            CHECK_MSG(amin > 0 && emin >= 0, "%s: a vertex area or bending energy is not positive",
                      ts_scheme_name(SCHEMES[s]));
        }
        ts_vesicle_free(&v);
    }
}

/* Once dmax >= 2 a triangle can become almost degenerate (a vertex between two of its neighbours):
 * the circumcentric dual area goes negative, the REF bending energy (kappa/2) curv^2 / A with it, and
 * Metropolis runs away into ever more negative energies. The mixed and barycentric areas stay
 * positive and the energy bounded (the tape notes this case: src/io/tape.c). */
static void dmax_runaway(void)
{
    for (int s = 0; s < NSCHEMES; s++) {
        ts_params p;
        ts_params_defaults(&p);
        p.nshell = 6;
        p.ncmc = 0;
        p.f = 0;
        p.dmax = 2.4;
        p.scheme = SCHEMES[s];
        ts_rng *rng = ts_rng_create(9);
        ts_vesicle v;
        CHECK(ts_vesicle_create(&v, &p, rng) == 0);
        double amin = INFINITY, emin = INFINITY;
        for (int sweep = 0; sweep < 300; sweep++) {
            ts_sweep(&v, rng);
            for (int32_t i = 0; i < v.m.nv; i++) {
                if (v.vr[i].area < amin) amin = v.vr[i].area;
                if (v.vr[i].ebend < emin) emin = v.vr[i].ebend;
            }
        }
        ts_energy e;
        ts_energy_full(&v, &e);
        fprintf(stderr, "  %-15s dmax 2.4: min A_i %.3g, min E_i %.3g over 300 sweeps; E_bend %.4g (8 pi kappa = %.1f)\n",
                ts_scheme_name(SCHEMES[s]), amin, emin, e.bending, 8 * PI * p.kappa);
        if (SCHEMES[s] == TS_SCHEME_COTAN)
            CHECK_MSG(amin < 0 && e.bending < 0, "the circumcentric scheme did not run away at dmax 2.4");
        else
            CHECK_MSG(amin > 0 && emin >= 0 && e.bending > 0 && e.bending < 10 * 8 * PI * p.kappa,
                      "%s: not bounded at dmax 2.4", ts_scheme_name(SCHEMES[s]));
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
    }
}

/* Gauss-Bonnet: with curvature_model 2, sum_i K_i A_i = sum_i (2 pi - angle sum) = 4 pi exactly, with
 * every scheme's own area. */
static void gauss_bonnet(void)
{
    for (int s = 0; s < NSCHEMES; s++) {
        ts_params p;
        ts_params_defaults(&p);
        p.nshell = 6;
        p.ncmc = 0;
        p.curvature_model = 2;
        p.scheme = SCHEMES[s];
        ts_rng *rng = ts_rng_create(3);
        ts_vesicle v;
        CHECK(ts_vesicle_create(&v, &p, rng) == 0);
        for (int32_t i = 0; i < v.m.nv; i++)
            for (int k = 0; k < 3; k++) v.m.x[i][k] += 0.1 * (ts_rng_uniform(rng) - 0.5);
        ts_energy_full(&v, NULL);
        double sum = 0;
        for (int32_t i = 0; i < v.m.nv; i++) sum += v.gauss[i] * v.vr[i].area;
        CHECK_MSG(fabs(sum - 4 * PI) < 1e-9, "%s: sum K A = %.15g", ts_scheme_name(SCHEMES[s]), sum);
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
    }
}

/* ---- local energy change against a full recomputation ------------------------------------------ */

typedef struct scenario {
    const char *name;
    void (*setup)(ts_params *p);
} scenario;

static void s_bending(ts_params *p) { p->ncmc = 0; }
static void s_cmc(ts_params *p) { p->ncmc = 60, p->c0 = 1.0, p->w = 1.3, p->f = 0.0; }
static void s_active(ts_params *p) { p->ncmc = 60, p->c0 = 1.0, p->w = 1.0, p->f = 1.0; }
static void s_gauss1(ts_params *p) { p->ncmc = 60, p->f = 0, p->curvature_model = 1, p->kappa2 = -2.5; }
static void s_gauss2(ts_params *p) { p->ncmc = 60, p->f = 0, p->curvature_model = 2, p->kappa2 = 1.5; }
static void s_pressure(ts_params *p) { p->ncmc = 0, p->pressure_on = true, p->pressure = 0.7; }
static void s_constraints(ts_params *p) { p->ncmc = 20, p->constvol = 2, p->constarea = 2, p->f = 0; }
static void s_obtuse(ts_params *p) { p->ncmc = 30, p->c0 = 0.5, p->f = 0.5, p->prevent_obtuse = true; }

static const scenario scenarios[] = {
    {"bending", s_bending},       {"cmc-binding", s_cmc}, {"active", s_active},
    {"gaussian-1", s_gauss1},     {"gaussian-2", s_gauss2}, {"pressure", s_pressure},
    {"constraints", s_constraints}, {"prevent_obtuse", s_obtuse},
};

static double rel(double a, double b) { return fabs(a - b) / (1.0 + fabs(b)); }

static void check_local(ts_scheme scheme, const scenario *sc)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 7;
    p.kappa = 20.0;
    p.scheme = scheme;
    sc->setup(&p);
    const char *name = ts_scheme_name(scheme);
    ts_rng *rng = ts_rng_create(4242);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    for (int s = 0; s < 20; s++) ts_sweep(&v, rng);
    ts_energy before, after, cached;
    ts_energy_full(&v, &before);
    int naccepted = 0, nfacc = 0, bad = 0, stale = 0;
    double worst = 0;
    for (int q = 0; q < 4000; q++) {
        ts_move_info info;
        ts_move_result r;
        bool is_flip = q % 2 == 1;
        if (is_flip) {
            r = ts_move_flip_u(&v, (int32_t)ts_rng_uniform_int(rng, (uint32_t)v.m.nb), ts_rng_uniform(rng), &info);
            nfacc += r == TS_MOVE_ACCEPTED;
        } else {
            int32_t i = (int32_t)ts_rng_uniform_int(rng, (uint32_t)v.m.nv);
            double dx[3];
            for (int k = 0; k < 3; k++) dx[k] = (2 * ts_rng_uniform(rng) - 1) * 0.12;
            r = ts_move_vertex_by(&v, i, dx, ts_rng_uniform(rng), &info);
            naccepted += r == TS_MOVE_ACCEPTED;
        }
        const char *why;
        if (q % 4 == 0 && ts_vesicle_check_caches(&v, &why) != 0) {
            CHECK_MSG(false, "%s %s: move %d: %s", name, sc->name, q, why);
            break;
        }
        if (q % 500 == 499) { /* the caches have the bits of a full recomputation (restart continuations) */
            const size_t n = (size_t)v.m.nv;
            ts_vrec *keep = malloc(sizeof *keep * n); /* area, curv, ebend (and normal, c0, kappa) */
            if (keep) {
                memcpy(keep, v.vr, sizeof *keep * n);
                CHECK(ts_vesicle_refresh(&v) == 0);
                CHECK_MSG(memcmp(keep, v.vr, sizeof *keep * n) == 0,
                          "%s %s: move %d: vertex caches differ from a refresh", name, sc->name, q);
                free(keep);
            }
        }
        ts_energy_sum(&v, &cached);
        double vc = v.volume, ac = v.total_area;
        ts_energy_full(&v, &after);
        if (rel(cached.total, after.total) > 1e-10 || rel(vc, v.volume) > 1e-10 || rel(ac, v.total_area) > 1e-10) stale++;
        if (r == TS_MOVE_ACCEPTED) {
            double expect = after.total - before.total;
            double err = fabs(info.dE + info.work - expect) / (1.0 + fabs(expect));
            if (err > worst) worst = err;
            if (err > 1e-9) bad++;
        } else if (rel(after.total, before.total) > 1e-12) {
            bad++;
        }
        before = after;
    }
    const char *why;
    CHECK_MSG(bad == 0, "%s %s: %d moves with local dE != recomputed (worst %.3g)", name, sc->name, bad, worst);
    CHECK_MSG(stale == 0, "%s %s: %d moves left stale caches", name, sc->name, stale);
    /* prevent_obtuse leaves almost no flip possible (docs/physics.md) */
    CHECK_MSG(naccepted > 300 && (nfacc >= 3 || p.prevent_obtuse), "%s %s: only %d vertex moves and %d flips accepted",
              name, sc->name, naccepted, nfacc);
    CHECK_MSG(ts_vesicle_check_caches(&v, &why) == 0, "%s %s: %s", name, sc->name, why);
    CHECK_MSG(ts_mesh_validate(&v.m, &why) == 0, "%s %s: %s", name, sc->name, why);
    fprintf(stderr, "  %-15s %-15s vertex %d flips %d accepted, worst rel. dE error %.2e\n", name, sc->name, naccepted,
            nfacc, worst);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* Every scenario for the two generic-path schemes; for the cotangent scheme (whose fast path
 * tests/unit/test_energy.c and test_fastpath.c cover) the new prevent_obtuse only. */
static void local_equals_full(void)
{
    for (int s = 0; s < NSCHEMES; s++)
        for (size_t k = 0; k < sizeof scenarios / sizeof scenarios[0]; k++) {
            ts_params q;
            ts_params_defaults(&q);
            scenarios[k].setup(&q);
            if (SCHEMES[s] != TS_SCHEME_COTAN || q.prevent_obtuse) check_local(SCHEMES[s], &scenarios[k]);
        }
}

/* ---- prevent_obtuse ----------------------------------------------------------------------------- */

static void prevent_obtuse(void)
{
    for (int s = 0; s < NSCHEMES; s++) {
        const char *name = ts_scheme_name(SCHEMES[s]);
        double flips_free = 0; /* flip acceptance without the flag */
        for (int flag = 0; flag < 2; flag++) {
            ts_params p;
            ts_params_defaults(&p);
            p.nshell = 8;
            p.ncmc = 30;
            p.c0 = 0.5;
            p.f = 0;
            p.dmax = 1.7;
            p.scheme = SCHEMES[s];
            p.prevent_obtuse = flag;
            ts_rng *rng = ts_rng_create(77);
            ts_vesicle v;
            CHECK(ts_vesicle_create(&v, &p, rng) == 0);
            int32_t most = 0, at_end;
            for (int sweep = 1; sweep <= 200; sweep++) {
                ts_sweep(&v, rng);
                if (sweep % 10 == 0) {
                    int32_t n = obtuse_triangles(&v);
                    if (n > most) most = n;
                }
            }
            at_end = obtuse_triangles(&v);
            const uint64_t vr = v.count.vertex_result[TS_REJ_OBTUSE], fr = v.count.flip_result[TS_REJ_OBTUSE];
            fprintf(stderr,
                    "  %-15s prevent_obtuse %d: most obtuse triangles %d (end %d of %d); rejected as obtuse: "
                    "%.3f of vertex moves, %.3f of flips; accepted %.3f / %.3f\n",
                    name, flag, most, at_end, v.m.nt, (double)vr / (double)v.count.vertex_attempts,
                    (double)fr / (double)v.count.flip_attempts,
                    (double)v.count.vertex_result[TS_MOVE_ACCEPTED] / (double)v.count.vertex_attempts,
                    (double)v.count.flip_result[TS_MOVE_ACCEPTED] / (double)v.count.flip_attempts);
            const double fa = (double)v.count.flip_result[TS_MOVE_ACCEPTED] / (double)v.count.flip_attempts;
            if (flag) {
                CHECK_MSG(most == 0, "%s: %d obtuse triangles with prevent_obtuse", name, most);
                CHECK_MSG(vr > 0 && fr > 0, "%s: no move was rejected as obtuse", name);
                /* flipping the bond of two acute triangles makes an obtuse one: (almost) no flip passes */
                CHECK_MSG(fa < 0.05 * flips_free, "%s: flip acceptance %.4f with prevent_obtuse, %.4f without", name, fa,
                          flips_free);
            } else {
                flips_free = fa;
                CHECK_MSG(at_end > 0, "%s: no obtuse triangle without prevent_obtuse", name);
                CHECK(vr == 0 && fr == 0);
            }
            const char *why;
            CHECK_MSG(ts_mesh_validate(&v.m, &why) == 0, "%s: %s", name, why);
            ts_vesicle_free(&v);
            ts_rng_destroy(rng);
        }
    }
}


TEST_MAIN("schemes", sphere_regular, sphere_irregular, mixed_is_circumcentric_where_acute, obtuse_star, dmax_runaway, gauss_bonnet, local_equals_full, prevent_obtuse)
