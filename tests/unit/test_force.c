/* SPDX-License-Identifier: GPL-3.0-or-later
 * Active forces (reference-model.md §8) and binding modes (§4.2): each force model against a hand-made
 * neighbourhood and its formula; the work of a displacement with the trial-state normals; the Vicsek
 * search against an independent hop-distance computation on a constructed cluster; the |S| = 0 and
 * non-finite fallbacks; local energy changes including the work for every model and binding mode; the
 * force balance along z; f = 0 gives the passive trajectory bit for bit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "force.h"
#include "harness.h"
#include "moves.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

enum { SP_BARE = 0, SP_ACTIVE = 1, SP_CONCAVE = 2, SP_OTHER = 3 };

static const int all_models[] = {TS_FORCE_NORMAL, TS_FORCE_NONACTIVE_FRACTION, TS_FORCE_PROPORTIONAL,
                                 TS_FORCE_DISABLING, TS_FORCE_VICSEK, TS_FORCE_VICSEK_INVERSE};
#define NMODELS ((int)(sizeof all_models / sizeof all_models[0]))

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void define_species(ts_params *p, int s, uint8_t type, double c0, double w, double f, int model)
{
    ts_species *sp = &p->species[s];
    memset(sp, 0, sizeof *sp);
    snprintf(sp->name, sizeof sp->name, "s%d", s);
    sp->type = type;
    sp->c0 = c0;
    sp->w = w;
    sp->f = f;
    sp->kappa = p->kappa;
    sp->force_model = model;
    if (s >= p->nspecies) p->nspecies = s + 1;
}

/* A passive vesicle, shaken by a few sweeps so normals are irregular, with four species defined in v->p
 * (bare, active convex CMC, passive concave CMC, a spare) and every vertex bare. */
static ts_rng *make_vesicle(ts_vesicle *v, int nshell, uint64_t seed, int sweeps)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = nshell;
    p.ncmc = 0;
    p.kappa = 20.0;
    ts_rng *rng = ts_rng_create(seed);
    CHECK(ts_vesicle_create(v, &p, rng) == 0);
    for (int s = 0; s < sweeps; s++) ts_sweep(v, rng);
    ts_params *q = &v->p;
    q->nspecies = 1;
    define_species(q, SP_BARE, TS_TYPE_BARE, 0, 0, 0, TS_FORCE_NORMAL);
    define_species(q, SP_ACTIVE, TS_TYPE_CMC, 0.6, 1.0, 0.8, TS_FORCE_NORMAL);
    define_species(q, SP_CONCAVE, TS_TYPE_CMC & ~TS_TYPE_ACTIVE, -0.5, 1.0, 0.0, TS_FORCE_NORMAL);
    define_species(q, SP_OTHER, TS_TYPE_CMC & ~TS_TYPE_ACTIVE, 0.3, 1.0, 0.0, TS_FORCE_NORMAL);
    for (int32_t i = 0; i < v->m.nv; i++) ts_vesicle_set_species(v, i, SP_BARE);
    CHECK(ts_vesicle_refresh(v) == 0);
    return rng;
}

/* Give every vertex species s. */
static void set_species_all(ts_vesicle *v, int s)
{
    for (int32_t i = 0; i < v->m.nv; i++) ts_vesicle_set_species(v, i, s);
}

/* ---- models 0-3: direction and inhibition factor on a hand-made ring ------------------------------- */

static void model0_normal(void)
{
    ts_vesicle v;
    ts_rng *rng = make_vesicle(&v, 3, 11, 10);
    int32_t i = 7;
    ts_vesicle_set_species(&v, i, SP_ACTIVE);
    ts_vesicle_refresh(&v);
    double d[3];
    CHECK(ts_energy_force_direction(&v, i, d));
    CHECK(d[0] == v.vr[i].normal[0] && d[1] == v.vr[i].normal[1] && d[2] == v.vr[i].normal[2]);
    /* no force: a bare vertex, and an active one with |f| < 1e-15 */
    CHECK(!ts_energy_force_direction(&v, v.m.ring[i][0], d));
    v.f[i] = 0.5e-15;
    CHECK(!ts_energy_force_direction(&v, i, d));
    v.f[i] = -0.3; /* a negative force still has a direction (it pulls inwards through the sign of f) */
    CHECK(ts_energy_force_direction(&v, i, d));
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* Sets the species of vertex i to SP_ACTIVE with the given model and returns g * n_i computed here. */
static void expect_g(const ts_vesicle *v, int32_t i, double g, double e[3])
{
    for (int k = 0; k < 3; k++) e[k] = g * v->vr[i].normal[k];
}

static void check_dir(const ts_vesicle *v, int32_t i, const double e[3], const char *what)
{
    double d[3] = {NAN, NAN, NAN};
    CHECK_MSG(ts_energy_force_direction(v, i, d), "%s: no force", what);
    for (int k = 0; k < 3; k++) CHECK_MSG(fabs(d[k] - e[k]) < 1e-14, "%s: dir[%d] %.17g expected %.17g", what, k, d[k], e[k]);
}

static void model1_nonactive_fraction(void)
{
    ts_vesicle v;
    ts_rng *rng = make_vesicle(&v, 3, 12, 10);
    v.p.species[SP_ACTIVE].force_model = TS_FORCE_NONACTIVE_FRACTION;
    int32_t i = 9;
    const int32_t *r = v.m.ring[i];
    int nn = v.m.nn[i];
    CHECK(nn >= 5);
    ts_vesicle_set_species(&v, i, SP_ACTIVE);
    ts_vesicle_refresh(&v);
    double e[3];
    expect_g(&v, i, 1.0, e); /* all neighbours bare: none active */
    check_dir(&v, i, e, "model 1, bare ring");
    /* three active neighbours, one passive CMC (no active bit: does not count) */
    ts_vesicle_set_species(&v, r[0], SP_ACTIVE);
    ts_vesicle_set_species(&v, r[1], SP_ACTIVE);
    ts_vesicle_set_species(&v, r[3], SP_ACTIVE);
    ts_vesicle_set_species(&v, r[2], SP_CONCAVE);
    ts_vesicle_refresh(&v);
    expect_g(&v, i, (double)(nn - 3) / nn, e);
    check_dir(&v, i, e, "model 1, three active neighbours");
    /* whole ring active: g = 0 */
    for (int j = 0; j < nn; j++) ts_vesicle_set_species(&v, r[j], SP_ACTIVE);
    ts_vesicle_refresh(&v);
    expect_g(&v, i, 0.0, e);
    check_dir(&v, i, e, "model 1, active ring");
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

static void model2_proportional(void)
{
    ts_vesicle v;
    ts_rng *rng = make_vesicle(&v, 3, 13, 10);
    v.p.species[SP_ACTIVE].force_model = TS_FORCE_PROPORTIONAL;
    int32_t i = 21;
    const int32_t *r = v.m.ring[i];
    int nn = v.m.nn[i];
    CHECK(nn >= 5);
    ts_vesicle_set_species(&v, i, SP_ACTIVE);
    ts_vesicle_set_species(&v, r[0], SP_ACTIVE); /* active convex: not an inhibitor */
    ts_vesicle_refresh(&v);
    double e[3];
    expect_g(&v, i, 1.0, e);
    check_dir(&v, i, e, "model 2, no concave neighbour");
    /* two concave neighbours (c0 = -0.5) */
    ts_vesicle_set_species(&v, r[1], SP_CONCAVE);
    ts_vesicle_set_species(&v, r[3], SP_CONCAVE);
    ts_vesicle_refresh(&v);
    expect_g(&v, i, (double)(nn - 2) / nn, e);
    check_dir(&v, i, e, "model 2, two concave neighbours");
    /* REF threshold: c0 = -1e-16 is not concave, c0 = -1e-14 is (per-vertex c0, as after a restore) */
    v.vr[r[2]].c0 = -1e-16;
    expect_g(&v, i, (double)(nn - 2) / nn, e);
    check_dir(&v, i, e, "model 2, c0 = -1e-16");
    v.vr[r[2]].c0 = -1e-14;
    expect_g(&v, i, (double)(nn - 3) / nn, e);
    check_dir(&v, i, e, "model 2, c0 = -1e-14");
    v.vr[r[2]].c0 = 0;
    /* explicit species flags override c0: concave species declared non-inhibiting, a convex one inhibiting */
    v.p.species[SP_CONCAVE].inhibitor = TS_INHIBITOR_NO;
    v.p.species[SP_OTHER].inhibitor = TS_INHIBITOR_YES;
    ts_vesicle_set_species(&v, r[4], SP_OTHER); /* c0 = +0.3 */
    ts_vesicle_refresh(&v);
    expect_g(&v, i, (double)(nn - 1) / nn, e);
    check_dir(&v, i, e, "model 2, inhibitor flags");
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

static void model3_disabling(void)
{
    ts_vesicle v;
    ts_rng *rng = make_vesicle(&v, 3, 14, 10);
    v.p.species[SP_ACTIVE].force_model = TS_FORCE_DISABLING;
    int32_t i = 30;
    const int32_t *r = v.m.ring[i];
    ts_vesicle_set_species(&v, i, SP_ACTIVE);
    ts_vesicle_set_species(&v, r[0], SP_OTHER); /* convex passive */
    ts_vesicle_refresh(&v);
    double e[3];
    expect_g(&v, i, 1.0, e);
    check_dir(&v, i, e, "model 3, no inhibitor");
    ts_vesicle_set_species(&v, r[2], SP_CONCAVE);
    ts_vesicle_refresh(&v);
    expect_g(&v, i, 0.0, e);
    check_dir(&v, i, e, "model 3, one concave neighbour");
    v.p.species[SP_CONCAVE].inhibitor = TS_INHIBITOR_NO;
    expect_g(&v, i, 1.0, e);
    check_dir(&v, i, e, "model 3, concave declared non-inhibiting");
    v.p.species[SP_OTHER].inhibitor = TS_INHIBITOR_YES;
    expect_g(&v, i, 0.0, e);
    check_dir(&v, i, e, "model 3, convex declared inhibiting");
    /* a concave vertex two hops away does not inhibit */
    v.p.species[SP_CONCAVE].inhibitor = TS_INHIBITOR_BY_C0;
    v.p.species[SP_OTHER].inhibitor = TS_INHIBITOR_BY_C0;
    set_species_all(&v, SP_BARE);
    ts_vesicle_set_species(&v, i, SP_ACTIVE);
    int32_t far = -1;
    for (int32_t k = 0; k < v.m.nv && far < 0; k++)
        if (k != i && ts_mesh_ring_index(&v.m, i, k) < 0 && ts_mesh_ring_index(&v.m, r[0], k) >= 0) far = k;
    CHECK(far >= 0);
    ts_vesicle_set_species(&v, far, SP_CONCAVE);
    ts_vesicle_refresh(&v);
    expect_g(&v, i, 1.0, e);
    check_dir(&v, i, e, "model 3, concave at two hops");
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* ---- Vicsek: independent hop distances ------------------------------------------------------------ */

/* Hop distance from i through vertices with the vicsek bit, by relaxation until nothing changes (not a
 * queue, so independent of the code under test). dist = INT32_MAX if unreachable. */
static void vicsek_distances(const ts_vesicle *v, int32_t i, int32_t *dist)
{
    for (int32_t k = 0; k < v->m.nv; k++) dist[k] = INT32_MAX;
    dist[i] = 0;
    for (bool changed = true; changed;) {
        changed = false;
        for (int32_t u = 0; u < v->m.nv; u++) {
            if (dist[u] == INT32_MAX) continue;
            for (int k = 0; k < v->m.nn[u]; k++) {
                int32_t j = v->m.ring[u][k];
                if (!(v->type[j] & TS_TYPE_VICSEK) || dist[u] + 1 >= dist[j]) continue;
                dist[j] = dist[u] + 1;
                changed = true;
            }
        }
    }
}

/* The Vicsek direction by the formula, from the distances: S = n_i + s sum_{0 < d_j <= r} w_j n_j. */
static void vicsek_expected(const ts_vesicle *v, int32_t i, double s, double r, bool inverse, double e[3])
{
    int32_t *dist = malloc(sizeof(int32_t) * (size_t)v->m.nv);
    vicsek_distances(v, i, dist);
    double S[3] = {0, 0, 0};
    for (int32_t j = 0; j < v->m.nv; j++) {
        if (j == i || dist[j] == INT32_MAX || (double)dist[j] > r) continue;
        double w = inverse ? 1.0 / dist[j] : 1.0;
        for (int k = 0; k < 3; k++) S[k] += w * v->vr[j].normal[k];
    }
    for (int k = 0; k < 3; k++) S[k] = v->vr[i].normal[k] + s * S[k];
    double l = sqrt(dot3(S, S));
    for (int k = 0; k < 3; k++) e[k] = S[k] / l;
    free(dist);
}

static void vicsek_search_visits_cluster(void)
{
    ts_vesicle v;
    ts_rng *rng = make_vesicle(&v, 6, 21, 5);
    const size_t nv = (size_t)v.m.nv;
    /* half the vertices Vicsek-capable CMC (passive, so the search must not need the active bit), the
     * rest bare membrane; the start vertex active */
    for (int32_t k = 0; k < v.m.nv; k++) ts_vesicle_set_species(&v, k, ts_rng_uniform(rng) < 0.55 ? SP_CONCAVE : SP_BARE);
    int32_t i0 = 40;
    ts_vesicle_set_species(&v, i0, SP_ACTIVE);
    ts_vesicle_refresh(&v);
    int32_t *dist = malloc(sizeof(int32_t) * nv), *plain = malloc(sizeof(int32_t) * nv);
    int32_t *out = malloc(sizeof(int32_t) * nv), *hops = malloc(sizeof(int32_t) * nv);
    char *seen = calloc(nv, 1);
    vicsek_distances(&v, i0, dist);
    /* plain hop distances (all vertices passable) to show the bare membrane blocks the search */
    uint8_t *saved = malloc(nv);
    memcpy(saved, v.type, nv);
    for (int32_t k = 0; k < v.m.nv; k++) v.type[k] |= TS_TYPE_VICSEK;
    vicsek_distances(&v, i0, plain);
    memcpy(v.type, saved, nv);
    const double radii[] = {1, 2, 2.5, 3, 4.5, 7, 1000};
    for (size_t q = 0; q < sizeof radii / sizeof radii[0]; q++) {
        double r = radii[q];
        v.p.species[SP_ACTIVE].vicsek_radius = r;
        v.p.species[SP_ACTIVE].force_model = TS_FORCE_VICSEK;
        double sum[3];
        int32_t n = ts_force_vicsek_cluster(&v, i0, out, hops, sum);
        int32_t expect = 0, blocked = 0;
        for (int32_t k = 0; k < v.m.nv; k++) {
            bool in = k != i0 && dist[k] != INT32_MAX && dist[k] <= r;
            expect += in;
            blocked += k != i0 && (v.type[k] & TS_TYPE_VICSEK) && plain[k] <= r && !in;
        }
        CHECK_MSG(n == expect, "r = %g: visited %d, expected %d", r, n, expect);
        memset(seen, 0, nv);
        int bad = 0, order = 0;
        for (int32_t k = 0; k < n; k++) {
            int32_t j = out[k];
            if (j < 0 || j >= v.m.nv || j == i0 || seen[j] || dist[j] != hops[k] || hops[k] > r) bad++;
            if (k > 0 && hops[k] < hops[k - 1]) order++;
            if (j >= 0 && j < v.m.nv) seen[j] = 1;
        }
        CHECK_MSG(bad == 0, "r = %g: %d visited vertices wrong, repeated or at the wrong hop", r, bad);
        CHECK_MSG(order == 0, "r = %g: layers out of breadth-first order", r);
        fprintf(stderr, "  r = %-6g visited %3d, Vicsek vertices within r plain hops but cut off by bare: %d\n", r,
                n, blocked);
        if (r >= 2 && r < 1000) CHECK_MSG(blocked > 0, "r = %g: the construction does not test blocking", r);
        /* the direction, models 16 and 17 */
        const double s = 0.37;
        v.p.species[SP_ACTIVE].vicsek_strength = s;
        for (int inv = 0; inv < 2; inv++) {
            v.p.species[SP_ACTIVE].force_model = inv ? TS_FORCE_VICSEK_INVERSE : TS_FORCE_VICSEK;
            double e[3], d[3];
            vicsek_expected(&v, i0, s, r, inv, e);
            CHECK(ts_energy_force_direction(&v, i0, d));
            for (int k = 0; k < 3; k++) CHECK_NEAR(d[k], e[k], 1e-13, 0);
            CHECK_NEAR(dot3(d, d), 1.0, 1e-14, 0);
        }
    }
    /* model 17 weights differ from model 16 once the cluster reaches beyond one hop */
    {
        v.p.species[SP_ACTIVE].vicsek_radius = 5;
        double d16[3], d17[3];
        v.p.species[SP_ACTIVE].force_model = TS_FORCE_VICSEK;
        ts_energy_force_direction(&v, i0, d16);
        v.p.species[SP_ACTIVE].force_model = TS_FORCE_VICSEK_INVERSE;
        ts_energy_force_direction(&v, i0, d17);
        CHECK(fabs(d16[0] - d17[0]) + fabs(d16[1] - d17[1]) + fabs(d16[2] - d17[2]) > 1e-6);
    }
    /* conditions: no vicsek bit on i, s = 0, r = 0 give the normal exactly; r = 0.5 searches no layer */
    {
        double e[3];
        v.p.species[SP_ACTIVE].force_model = TS_FORCE_VICSEK;
        v.p.species[SP_ACTIVE].vicsek_radius = 3;
        v.p.species[SP_ACTIVE].vicsek_strength = 0;
        expect_g(&v, i0, 1.0, e);
        check_dir(&v, i0, e, "vicsek s = 0");
        CHECK(!ts_force_vicsek_applies(&v, i0));
        v.p.species[SP_ACTIVE].vicsek_strength = 0.5;
        CHECK(ts_force_vicsek_applies(&v, i0));
        v.type[i0] &= (uint8_t)~TS_TYPE_VICSEK;
        CHECK(!ts_force_vicsek_applies(&v, i0));
        check_dir(&v, i0, e, "vicsek without the vicsek bit");
        v.type[i0] |= TS_TYPE_VICSEK;
        v.p.species[SP_ACTIVE].vicsek_radius = 0;
        check_dir(&v, i0, e, "vicsek r = 0");
        v.p.species[SP_ACTIVE].vicsek_radius = 0.5;
        CHECK(ts_force_vicsek_cluster(&v, i0, NULL, NULL, NULL) == 0);
        check_dir(&v, i0, e, "vicsek r = 0.5");
        v.p.species[SP_ACTIVE].vicsek_radius = 3;
        v.p.species[SP_ACTIVE].force_model = TS_FORCE_NORMAL;
        CHECK(!ts_force_vicsek_applies(&v, i0));
        check_dir(&v, i0, e, "model 0 with vicsek parameters");
    }
    /* many searches: the epoch marks never leak between searches */
    {
        v.p.species[SP_ACTIVE].force_model = TS_FORCE_VICSEK;
        v.p.species[SP_ACTIVE].vicsek_radius = 4;
        int32_t n0 = ts_force_vicsek_cluster(&v, i0, NULL, NULL, NULL);
        int same = 0;
        for (int k = 0; k < 1000; k++) same += ts_force_vicsek_cluster(&v, i0, NULL, NULL, NULL) == n0;
        CHECK(same == 1000);
        v.fws->epoch = UINT32_MAX - 1; /* wrap-around clears the marks */
        for (int k = 0; k < 4; k++) CHECK(ts_force_vicsek_cluster(&v, i0, NULL, NULL, NULL) == n0);
        CHECK(v.fws->epoch < 10);
    }
    free(dist);
    free(plain);
    free(out);
    free(hops);
    free(seen);
    free(saved);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* A constructed path: i - a - b - c in Vicsek CMC, with c also reachable from i in two hops through a
 * bare vertex (a and the bare vertex are consecutive in the ring of i). With r = 2, c is not found (its only route within 2 hops crosses bare membrane). */
static void vicsek_path_through_bare(void)
{
    ts_vesicle v;
    ts_rng *rng = make_vesicle(&v, 4, 22, 0);
    const ts_mesh *m = &v.m;
    int32_t i = 17, a = m->ring[i][0], bare = m->ring[i][1];
    /* b: neighbour of a, not of i; c: neighbour of b and of bare, not of i or a */
    int32_t b = -1, c = -1;
    for (int k = 0; k < m->nn[a] && c < 0; k++) {
        int32_t bb = m->ring[a][k];
        if (bb == i || ts_mesh_ring_index(m, i, bb) >= 0) continue;
        for (int l = 0; l < m->nn[bb]; l++) {
            int32_t cc = m->ring[bb][l];
            if (cc == i || cc == a || cc == bare || ts_mesh_ring_index(m, i, cc) >= 0 ||
                ts_mesh_ring_index(m, a, cc) >= 0 || ts_mesh_ring_index(m, bare, cc) < 0)
                continue;
            b = bb, c = cc;
            break;
        }
    }
    CHECK_MSG(c >= 0, "no suitable path on this mesh");
    if (c < 0) goto out;
    v.p.species[SP_ACTIVE].force_model = TS_FORCE_VICSEK_INVERSE;
    v.p.species[SP_ACTIVE].vicsek_strength = 1.0;
    v.p.species[SP_ACTIVE].vicsek_radius = 2.9;
    ts_vesicle_set_species(&v, i, SP_ACTIVE);
    ts_vesicle_set_species(&v, a, SP_CONCAVE);
    ts_vesicle_set_species(&v, b, SP_CONCAVE);
    ts_vesicle_set_species(&v, c, SP_CONCAVE);
    ts_vesicle_refresh(&v);
    int32_t *out = malloc(sizeof(int32_t) * (size_t)v.m.nv), *hops = malloc(sizeof(int32_t) * (size_t)v.m.nv);
    int32_t n = ts_force_vicsek_cluster(&v, i, out, hops, NULL);
    CHECK(n == 2 && out[0] == a && hops[0] == 1 && out[1] == b && hops[1] == 2);
    /* hand formula: S = n_i + 1 * (n_a / 1 + n_b / 2) */
    double S[3], d[3];
    for (int k = 0; k < 3; k++) S[k] = v.vr[i].normal[k] + (v.vr[a].normal[k] + 0.5 * v.vr[b].normal[k]);
    double l = sqrt(dot3(S, S));
    CHECK(ts_energy_force_direction(&v, i, d));
    for (int k = 0; k < 3; k++) CHECK_NEAR(d[k], S[k] / l, 1e-15, 0);
    /* r = 3 reaches c through b */
    v.p.species[SP_ACTIVE].vicsek_radius = 3.0;
    n = ts_force_vicsek_cluster(&v, i, out, hops, NULL);
    CHECK(n == 3 && out[2] == c && hops[2] == 3);
    /* the bare vertex made Vicsek-capable gives c a two-hop route */
    v.p.species[SP_ACTIVE].vicsek_radius = 2.0;
    ts_vesicle_set_species(&v, bare, SP_CONCAVE);
    n = ts_force_vicsek_cluster(&v, i, out, hops, NULL);
    int found = 0;
    for (int k = 0; k < n; k++) found += out[k] == c && hops[k] == 2;
    CHECK(n == 4 && found == 1);
    free(out);
    free(hops);
out:
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* FIX: S = 0 or a non-finite S falls back to the vertex normal; no NaN reaches the acceptance test. */
static void vicsek_degenerate_sum(void)
{
    ts_vesicle v;
    ts_rng *rng = make_vesicle(&v, 4, 23, 5);
    const ts_mesh *m = &v.m;
    int32_t i = 25, j = m->ring[i][1];
    v.p.species[SP_ACTIVE].force_model = TS_FORCE_VICSEK;
    v.p.species[SP_ACTIVE].vicsek_strength = 1.0;
    v.p.species[SP_ACTIVE].vicsek_radius = 1.0;
    ts_vesicle_set_species(&v, i, SP_ACTIVE);
    ts_vesicle_set_species(&v, j, SP_CONCAVE);
    ts_vesicle_refresh(&v);
    double e[3];
    expect_g(&v, i, 1.0, e);
    /* n_j = -n_i with s = 1: S = 0 exactly */
    for (int k = 0; k < 3; k++) v.vr[j].normal[k] = -v.vr[i].normal[k];
    check_dir(&v, i, e, "S = 0");
    /* S tiny but not zero: still the fallback */
    v.p.species[SP_ACTIVE].vicsek_strength = 1.0 + 1e-14;
    check_dir(&v, i, e, "|S| = 1e-14");
    /* a non-finite neighbour normal */
    v.vr[j].normal[0] = NAN;
    check_dir(&v, i, e, "NaN normal");
    v.vr[j].normal[0] = INFINITY;
    check_dir(&v, i, e, "infinite normal");
    v.p.species[SP_ACTIVE].vicsek_strength = 1.0;
    /* during a move: a vertex two hops away (normal not recomputed by the move) has a NaN normal */
    v.p.species[SP_ACTIVE].vicsek_radius = 2.0;
    int32_t far = -1;
    for (int k = 0; k < m->nn[j] && far < 0; k++) {
        int32_t c = m->ring[j][k];
        if (c != i && ts_mesh_ring_index(m, i, c) < 0) far = c;
    }
    CHECK(far >= 0);
    ts_vesicle_set_species(&v, far, SP_CONCAVE);
    ts_vesicle_refresh(&v);
    v.vr[far].normal[2] = NAN;
    int moved = 0;
    for (int t = 0; t < 50; t++) {
        double dx[3] = {0.02 * (ts_rng_uniform(rng) - 0.5), 0.02 * (ts_rng_uniform(rng) - 0.5),
                        0.02 * (ts_rng_uniform(rng) - 0.5)};
        ts_move_info info;
        ts_move_result r = ts_move_vertex_by(&v, i, dx, ts_rng_uniform(rng), &info);
        CHECK(r != TS_REJ_NONFINITE);
        CHECK(isfinite(info.dE) && isfinite(info.work));
        if (r == TS_MOVE_ACCEPTED) {
            moved++;
            CHECK(isfinite(v.fdir[i][0]) && isfinite(v.fdir[i][1]) && isfinite(v.fdir[i][2]));
            CHECK_NEAR(info.work, v.f[i] * dot3(v.vr[i].normal, dx), 1e-15, 1e-12);
        }
    }
    CHECK(moved > 0);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* ---- work of a displacement, every model --------------------------------------------------------- */

static void work_of_displacement(void)
{
    for (int q = 0; q < NMODELS; q++) {
        int model = all_models[q];
        ts_vesicle v;
        ts_rng *rng = make_vesicle(&v, 5, 31 + (uint64_t)q, 10);
        const int32_t nv = v.m.nv;
        v.p.species[SP_ACTIVE].force_model = model;
        v.p.species[SP_ACTIVE].vicsek_strength = 0.6;
        v.p.species[SP_ACTIVE].vicsek_radius = 3.0;
        /* 30 % active, 20 % concave Vicsek-capable passive CMC */
        for (int32_t k = 0; k < nv; k++) {
            double u = ts_rng_uniform(rng);
            ts_vesicle_set_species(&v, k, u < 0.3 ? SP_ACTIVE : u < 0.5 ? SP_CONCAVE : SP_BARE);
        }
        ts_vesicle_refresh(&v);
        int tested = 0, nonunit = 0, nonnormal = 0, stored = 0;
        for (int32_t i = 0; i < nv && tested < 30; i++) {
            if (v.species[i] != SP_ACTIVE) continue;
            const double *n = v.vr[i].normal;
            double dx[3] = {0.04 * n[0] + 0.015, 0.04 * n[1] - 0.01, 0.04 * n[2] + 0.02};
            double fdir_old[3];
            memcpy(fdir_old, v.fdir[i], sizeof fdir_old);
            ts_move_info info;
            ts_move_result r = ts_move_vertex_by(&v, i, dx, -1.0, &info); /* accept whenever possible */
            if (r != TS_MOVE_ACCEPTED) {
                CHECK(memcmp(fdir_old, v.fdir[i], sizeof fdir_old) == 0);
                continue;
            }
            /* the accepted state is the trial state: recompute it from scratch and apply the formula */
            ts_energy_full(&v, NULL);
            const int32_t *ring = v.m.ring[i];
            const int nn = v.m.nn[i];
            double e[3], g = 1.0;
            int cnt = 0;
            switch (model) {
            case TS_FORCE_NONACTIVE_FRACTION:
                for (int k = 0; k < nn; k++) cnt += v.species[ring[k]] != SP_ACTIVE;
                g = (double)cnt / nn;
                expect_g(&v, i, g, e);
                break;
            case TS_FORCE_PROPORTIONAL:
                for (int k = 0; k < nn; k++) cnt += v.species[ring[k]] != SP_CONCAVE;
                g = (double)cnt / nn;
                expect_g(&v, i, g, e);
                break;
            case TS_FORCE_DISABLING:
                for (int k = 0; k < nn; k++) cnt += v.species[ring[k]] == SP_CONCAVE;
                g = cnt ? 0.0 : 1.0;
                expect_g(&v, i, g, e);
                break;
            case TS_FORCE_VICSEK:
            case TS_FORCE_VICSEK_INVERSE:
                vicsek_expected(&v, i, 0.6, 3.0, model == TS_FORCE_VICSEK_INVERSE, e);
                break;
            default:
                expect_g(&v, i, 1.0, e);
            }
            double expect = v.f[i] * dot3(e, dx);
            CHECK_MSG(fabs(info.work - expect) <= 1e-14 + 1e-10 * fabs(expect), "model %d vertex %d: work %.17g expected %.17g",
                      model, i, info.work, expect);
            /* the stored direction is that of the accepted state */
            double d[3];
            ts_energy_force_direction(&v, i, d);
            stored += memcmp(d, v.fdir[i], sizeof d) == 0;
            nonunit += fabs(g - 1.0) > 1e-12;
            nonnormal += fabs(dot3(e, v.vr[i].normal) - 1.0) > 1e-9;
            tested++;
        }
        CHECK_MSG(tested >= 15, "model %d: only %d accepted moves tested", model, tested);
        CHECK_MSG(stored == tested, "model %d: %d of %d stored directions differ from the accepted state", model,
                  tested - stored, tested);
        if (model >= 1 && model <= 3) CHECK_MSG(nonunit > 0, "model %d: g was always 1; the case tests nothing", model);
        if (model >= 16) CHECK_MSG(nonnormal > 0, "model %d: direction always the normal", model);
        fprintf(stderr, "  model %2d: %d moves, %d with g != 1, %d off-normal\n", model, tested, nonunit, nonnormal);
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
    }
}

/* ---- local energy change with work, every model and binding mode; force balance ------------------- */

static void fill_fdir(ts_vesicle *v)
{
    for (int32_t i = 0; i < v->m.nv; i++) {
        double d[3];
        if (ts_energy_force_direction(v, i, d)) memcpy(v->fdir[i], d, sizeof d);
    }
    ts_vesicle_refresh(v);
}

static double rel(double a, double b) { return fabs(a - b) / (1.0 + fabs(b)); }

/* Random vertex moves and flips; for accepted moves dE + work - (force-balance term) must equal the
 * change of the recomputed energy, and rejected moves must leave it unchanged. Returns moves checked. */
static int run_local_check(ts_vesicle *v, ts_rng *rng, int nmoves, const char *what, int *nfz)
{
    ts_energy before, after;
    ts_energy_full(v, &before);
    int bad = 0, acc = 0, facc = 0, fzmoves = 0;
    double worst = 0;
    for (int q = 0; q < nmoves; q++) {
        ts_move_info info;
        ts_move_result r;
        double fz = v->fz_total, dz = 0;
        if (q % 3 != 0) {
            r = ts_move_flip_u(v, (int32_t)ts_rng_uniform_int(rng, (uint32_t)v->m.nb), ts_rng_uniform(rng), &info);
            facc += r == TS_MOVE_ACCEPTED;
        } else {
            int32_t i = (int32_t)ts_rng_uniform_int(rng, (uint32_t)v->m.nv);
            double dx[3];
            for (int k = 0; k < 3; k++) dx[k] = (2 * ts_rng_uniform(rng) - 1) * 0.12;
            r = ts_move_vertex_by(v, i, dx, ts_rng_uniform(rng), &info);
            acc += r == TS_MOVE_ACCEPTED;
            dz = dx[2];
        }
        ts_energy_full(v, &after);
        if (r == TS_MOVE_ACCEPTED) {
            double fb = v->p.force_balance_z && fz > 0 ? fz * dz / v->m.nv : 0.0;
            fzmoves += fb != 0.0;
            double err = rel(info.dE + info.work - fb, after.total - before.total);
            if (err > worst) worst = err;
            bad += err > 1e-9;
        } else {
            bad += rel(after.total, before.total) > 1e-12;
        }
        before = after;
    }
    CHECK_MSG(bad == 0, "%s: %d moves with local dE != recomputed (worst %.3g)", what, bad, worst);
    CHECK_MSG(acc > nmoves / 12, "%s: only %d vertex moves accepted", what, acc);
    CHECK_MSG(facc > 2, "%s: only %d flips accepted", what, facc);
    if (nfz) *nfz = fzmoves;
    return nmoves;
}

static void make_mixture(ts_vesicle *v, ts_rng **rng, int model, int bond_model, double f, uint64_t seed)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 6;
    p.kappa = 20;
    p.bond_model = bond_model;
    p.nspecies = 1;
    define_species(&p, SP_BARE, TS_TYPE_BARE, 0, 0, 0, TS_FORCE_NORMAL);
    define_species(&p, SP_ACTIVE, TS_TYPE_CMC, 0.8, 1.2, f, model);
    define_species(&p, SP_CONCAVE, TS_TYPE_CMC & ~TS_TYPE_ACTIVE, -0.6, 0.9, 0.0, TS_FORCE_NORMAL);
    p.species[SP_ACTIVE].vicsek_strength = 0.5;
    p.species[SP_ACTIVE].vicsek_radius = 4;
    p.species_count[SP_ACTIVE] = 40;
    p.species_count[SP_CONCAVE] = 30;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) p.bind_table[a][b] = a && b ? (a == b ? 1.5 : 0.4) : (a || b ? 0.1 : 0.0);
    *rng = ts_rng_create(seed);
    CHECK(ts_vesicle_create(v, &p, *rng) == 0);
}

static void local_dE_every_model_and_bond_mode(void)
{
    for (int q = 0; q < NMODELS; q++)
        for (int bm = 0; bm <= 3; bm++) {
            ts_vesicle v;
            ts_rng *rng;
            make_mixture(&v, &rng, all_models[q], bm, 0.9, 100 + (uint64_t)(10 * q + bm));
            for (int s = 0; s < 5; s++) ts_sweep(&v, rng);
            char what[64];
            snprintf(what, sizeof what, "model %d bond_model %d", all_models[q], bm);
            run_local_check(&v, rng, 6000, what, NULL);
            ts_vesicle_free(&v);
            ts_rng_destroy(rng);
        }
}

/* Force balance (§8.6 with FIX D10): fz_total = sum f g e_z over active vertices of the accepted state,
 * updated on acceptance only, and the uniform term F_z dz / N enters every vertex move when F_z > 0. */
static void force_balance_z(void)
{
    for (int q = 0; q < NMODELS; q++) {
        int model = all_models[q];
        ts_vesicle v;
        ts_rng *rng = make_vesicle(&v, 6, 200 + (uint64_t)q, 5);
        v.p.force_balance_z = true;
        v.p.species[SP_ACTIVE].force_model = model;
        v.p.species[SP_ACTIVE].vicsek_strength = 0.5;
        v.p.species[SP_ACTIVE].vicsek_radius = 4;
        /* active CMC on the upper cap so that F_z > 0, some concave CMC among them */
        for (int32_t k = 0; k < v.m.nv; k++) {
            double u = ts_rng_uniform(rng);
            if (v.m.x[k][2] > 1.0) ts_vesicle_set_species(&v, k, u < 0.5 ? SP_ACTIVE : u < 0.7 ? SP_CONCAVE : SP_BARE);
        }
        fill_fdir(&v);
        CHECK(v.fz_total > 0);
        char what[48];
        snprintf(what, sizeof what, "force balance, model %d", model);
        int nfz = 0;
        run_local_check(&v, rng, 9000, what, &nfz);
        CHECK_MSG(nfz > 100, "%s: the balance term entered only %d moves", what, nfz);
        for (int s = 0; s < 10; s++) ts_sweep(&v, rng);
        double fresh = 0;
        for (int32_t k = 0; k < v.m.nv; k++)
            if (v.type[k] & TS_TYPE_ACTIVE) fresh += v.f[k] * v.fdir[k][2];
        CHECK_MSG(fabs(v.fz_total - fresh) < 1e-10 * (1 + fabs(fresh)), "%s: fz_total %.17g, fresh sum %.17g", what,
                  v.fz_total, fresh);
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
    }
}

/* ---- f = 0: every model gives the passive trajectory bit for bit ----------------------------------- */

static void zero_force_is_passive(void)
{
    for (int q = 0; q < NMODELS; q++) {
        ts_vesicle va, vb;
        ts_rng *ra, *rb;
        make_mixture(&va, &ra, all_models[q], 0, 0.0, 77);
        make_mixture(&vb, &rb, TS_FORCE_NORMAL, 0, 0.0, 77);
        va.p.force_balance_z = vb.p.force_balance_z = true;
        /* the reference run has no active bit at all */
        for (int32_t k = 0; k < vb.m.nv; k++) vb.type[k] &= (uint8_t)~TS_TYPE_ACTIVE;
        for (int s = 0; s < 15; s++) {
            ts_sweep(&va, ra);
            ts_sweep(&vb, rb);
        }
        CHECK_MSG(memcmp(va.m.x, vb.m.x, sizeof(double) * 3 * (size_t)va.m.nv) == 0, "model %d: positions differ",
                  all_models[q]);
        CHECK(memcmp(va.m.ring, vb.m.ring, sizeof(int32_t) * TS_MAX_VALENCE * (size_t)va.m.nv) == 0);
        CHECK(va.fz_total == 0.0 && va.count.work == 0.0);
        ts_vesicle_free(&va);
        ts_vesicle_free(&vb);
        ts_rng_destroy(ra);
        ts_rng_destroy(rb);
    }
}

/* ---- binding modes --------------------------------------------------------------------------------- */

static void binding_modes(void)
{
    ts_vesicle v;
    ts_rng *rng = make_vesicle(&v, 3, 41, 0);
    /* species 1 and 3 share the type byte 47 (bonding), w 1 and 3; species 2 has another type byte */
    v.p.species[SP_ACTIVE].w = 1.0;
    v.p.species[SP_OTHER].type = TS_TYPE_CMC;
    v.p.species[SP_OTHER].w = 3.0;
    v.p.species[SP_CONCAVE].w = 2.0;
    int32_t a = v.m.bond[0][0], b = v.m.bond[0][1];
    struct {
        int sa, sb;
        double e[4]; /* expected energy for bond_model 0..3 */
    } cases[] = {
        {SP_ACTIVE, SP_ACTIVE, {-1.0, -1.0, -1.0, -1.1}},
        {SP_ACTIVE, SP_OTHER, {-2.0, -2.0, 0.0, -0.7}},  /* same type byte, different species */
        {SP_ACTIVE, SP_CONCAVE, {-1.5, 0.0, 0.0, -0.25}}, /* different type byte */
        {SP_CONCAVE, SP_CONCAVE, {-2.0, -2.0, -2.0, 0.0}},
        {SP_ACTIVE, SP_BARE, {0.0, 0.0, 0.0, -0.3}},      /* table binds even without the bonding bit */
        {SP_BARE, SP_BARE, {0.0, 0.0, 0.0, 0.0}},
    };
    memset(v.p.bind_table, 0, sizeof v.p.bind_table);
    v.p.bind_table[SP_ACTIVE][SP_ACTIVE] = 1.1;
    v.p.bind_table[SP_ACTIVE][SP_OTHER] = v.p.bind_table[SP_OTHER][SP_ACTIVE] = 0.7;
    v.p.bind_table[SP_ACTIVE][SP_CONCAVE] = v.p.bind_table[SP_CONCAVE][SP_ACTIVE] = 0.25;
    v.p.bind_table[SP_ACTIVE][SP_BARE] = v.p.bind_table[SP_BARE][SP_ACTIVE] = 0.3;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (int bm = 0; bm < 4; bm++) {
            v.p.bond_model = bm;
            ts_vesicle_set_species(&v, a, cases[c].sa);
            ts_vesicle_set_species(&v, b, cases[c].sb);
            double e1 = ts_energy_binding(&v, a, b), e2 = ts_energy_binding(&v, b, a);
            CHECK_MSG(e1 == cases[c].e[bm] && e2 == e1, "species %d-%d bond_model %d: %g / %g, expected %g",
                      cases[c].sa, cases[c].sb, bm, e1, e2, cases[c].e[bm]);
        }
    /* an asymmetric table is symmetrised, not orientation-dependent */
    v.p.bond_model = TS_BOND_TABLE;
    v.p.bind_table[SP_ACTIVE][SP_CONCAVE] = 1.0;
    v.p.bind_table[SP_CONCAVE][SP_ACTIVE] = 0.0;
    ts_vesicle_set_species(&v, a, SP_ACTIVE);
    ts_vesicle_set_species(&v, b, SP_CONCAVE);
    CHECK(ts_energy_binding(&v, a, b) == -0.5 && ts_energy_binding(&v, b, a) == -0.5);
    v.p.bond_model = 9; /* unknown: no binding */
    CHECK(ts_energy_binding(&v, a, b) == 0.0);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* Whole-vesicle binding energy for each mode against a direct sum over bonds computed here. */
static void binding_totals(void)
{
    for (int bm = 0; bm <= 3; bm++) {
        ts_vesicle v;
        ts_rng *rng;
        make_mixture(&v, &rng, TS_FORCE_NORMAL, bm, 0.0, 300 + (uint64_t)bm);
        for (int s = 0; s < 20; s++) ts_sweep(&v, rng);
        ts_energy e;
        ts_energy_full(&v, &e);
        double expect = 0, cross = 0;
        int ncross = 0;
        for (int32_t k = 0; k < v.m.nb; k++) {
            int32_t a = v.m.bond[k][0], b = v.m.bond[k][1];
            int sa = v.species[a], sb = v.species[b];
            double eb = 0;
            bool both = sa != SP_BARE && sb != SP_BARE;
            if (bm == 0 && both) eb = -0.5 * (v.w[a] + v.w[b]);
            if ((bm == 1 || bm == 2) && both && sa == sb) eb = -v.w[a];
            if (bm == 3) eb = -v.p.bind_table[sa][sb];
            expect += eb;
            if (both && sa != sb) {
                ncross++;
                cross += v.ebind[k];
            }
        }
        CHECK_NEAR(e.binding, expect, 1e-9, 1e-12);
        CHECK(ncross > 0);
        if (bm == 1 || bm == 2) CHECK_MSG(cross == 0.0, "bond_model %d: cross-species bonds carry %g", bm, cross);
        if (bm == 0) CHECK(cross < 0);
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
    }
}

TEST_MAIN("force", model0_normal, model1_nonactive_fraction, model2_proportional, model3_disabling,
          vicsek_search_visits_cluster, vicsek_path_through_bare, vicsek_degenerate_sum, work_of_displacement,
          local_dE_every_model_and_bond_mode, force_balance_z, zero_force_is_passive, binding_modes, binding_totals)
