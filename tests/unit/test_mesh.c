/* SPDX-License-Identifier: GPL-3.0-or-later
 * Mesh: counts and invariants of the bipyramid, orientation, the validator, and random flips. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "harness.h"
#include "mesh.h"
#include "moves.h"
#include "rng.h"
#include "vesicle.h"

static void counts_and_invariants(void)
{
    for (int n = 1; n <= 30; n++) {
        ts_mesh m;
        CHECK(ts_mesh_bipyramid(&m, n) == 0);
        CHECK(m.nv == 5 * n * n + 2);
        CHECK(m.nb == 15 * n * n);
        CHECK(m.nt == 10 * n * n);
        const char *why = NULL;
        int rc = ts_mesh_validate(&m, &why);
        CHECK_MSG(rc == 0, "nshell %d: %s", n, why);
        int v4 = 0, v5 = 0, v6 = 0;
        for (int32_t i = 0; i < m.nv; i++) {
            v4 += m.nn[i] == 4;
            v5 += m.nn[i] == 5;
            v6 += m.nn[i] == 6;
        }
        CHECK(v4 == 5 && v5 == 2 && v6 == m.nv - 7);
        /* every bond has length 1.2 exactly (to rounding) */
        double maxdev = 0;
        for (int32_t b = 0; b < m.nb; b++) {
            const double *p = m.x[m.bond[b][0]], *q = m.x[m.bond[b][1]];
            double d = sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
            if (fabs(d - 1.2) > maxdev) maxdev = fabs(d - 1.2);
            CHECK(m.bond[b][0] < m.bond[b][1]);
        }
        CHECK(maxdev < 1e-9);
        /* orientation: each triangle's (b-a)x(c-a) points inward (against the centroid direction) */
        int bad = 0;
        for (int32_t t = 0; t < m.nt; t++) {
            const double *a = m.x[m.tri[t][0]], *b = m.x[m.tri[t][1]], *c = m.x[m.tri[t][2]];
            double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
            double cr[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
            double g[3] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3};
            if (cr[0] * g[0] + cr[1] * g[1] + cr[2] * g[2] >= 0) bad++;
        }
        CHECK_MSG(bad == 0, "nshell %d: %d outward triangles", n, bad);
        /* layout facts of reference §1.1 */
        CHECK(m.x[0][0] == 0 && m.x[0][1] == 0 && m.x[0][2] > 0);
        CHECK(m.x[m.nv - 1][2] == -m.x[0][2]);
        CHECK(m.ring[0][0] == 1); /* rings start at the lowest-index neighbour */
        ts_mesh_free(&m);
    }
    ts_mesh m;
    CHECK(ts_mesh_bipyramid(&m, 25) == 0);
    CHECK_NEAR(m.x[m.nv - 1][2], -15.7719, 1e-4, 0); /* the shipped tape's z_adhesion */
    ts_mesh_free(&m);
    CHECK(ts_mesh_bipyramid(&m, 0) != 0);
}

static void validator_catches_damage(void)
{
    ts_mesh m;
    CHECK(ts_mesh_bipyramid(&m, 4) == 0);
    const char *why;
    /* swap two ring entries: order no longer matches the stars */
    int32_t t = m.ring[10][0];
    m.ring[10][0] = m.ring[10][1];
    m.ring[10][1] = t;
    CHECK(ts_mesh_validate(&m, &why) != 0);
    m.ring[10][1] = m.ring[10][0];
    m.ring[10][0] = t;
    CHECK(ts_mesh_validate(&m, &why) == 0);
    /* duplicate bond */
    int32_t save[2] = {m.bond[5][0], m.bond[5][1]};
    m.bond[5][0] = m.bond[6][1];
    m.bond[5][1] = m.bond[6][0];
    CHECK(ts_mesh_validate(&m, &why) != 0);
    m.bond[5][0] = save[0];
    m.bond[5][1] = save[1];
    /* a wrong star entry */
    m.star[20][2] = m.star[20][3];
    CHECK(ts_mesh_validate(&m, &why) != 0);
    ts_mesh_free(&m);
}

static void topology_from_triangles_roundtrip(void)
{
    ts_mesh m;
    CHECK(ts_mesh_bipyramid(&m, 6) == 0);
    ts_mesh c;
    CHECK(ts_mesh_alloc(&c, m.nv) == 0);
    memcpy(c.x, m.x, sizeof(double) * 3 * (size_t)m.nv);
    memcpy(c.tri, m.tri, sizeof(int32_t) * 3 * (size_t)m.nt);
    memcpy(c.bond, m.bond, sizeof(int32_t) * 2 * (size_t)m.nb);
    CHECK(ts_mesh_topology_from_triangles(&c) == 0);
    CHECK(ts_mesh_validate(&c, NULL) == 0);
    /* rings start at the lowest neighbour, as the bipyramid's do: identical rings */
    CHECK(memcmp(c.nn, m.nn, sizeof(int32_t) * (size_t)m.nv) == 0);
    CHECK(memcmp(c.ring, m.ring, sizeof(int32_t) * TS_MAX_VALENCE * (size_t)m.nv) == 0);
    CHECK(memcmp(c.bond, m.bond, sizeof(int32_t) * 2 * (size_t)m.nb) == 0);
    /* a flipped triangle is not a manifold any more */
    int32_t s = c.tri[3][1];
    c.tri[3][1] = c.tri[3][2];
    c.tri[3][2] = s;
    CHECK(ts_mesh_topology_from_triangles(&c) != 0);
    ts_mesh_free(&c);
    ts_mesh_free(&m);
}

static void random_flips_keep_invariants(void)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 8;
    p.ncmc = 30;
    ts_rng *rng = ts_rng_create(7);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    int accepted = 0, attempts = 0;
    while (accepted < 10000 && attempts < 2000000) {
        int32_t b = (int32_t)ts_rng_uniform_int(rng, (uint32_t)v.m.nb);
        attempts++;
        /* u < 0: accept every flip that passes the hard checks, so topology changes a lot */
        if (ts_move_flip_u(&v, b, -1.0, NULL) == TS_MOVE_ACCEPTED) accepted++;
        if (attempts % 50 == 0) ts_move_vertex(&v, (int32_t)ts_rng_uniform_int(rng, (uint32_t)v.m.nv), rng, NULL);
    }
    CHECK(accepted == 10000);
    const char *why = NULL;
    CHECK_MSG(ts_mesh_validate(&v.m, &why) == 0, "%s", why);
    int vmax = 0, vmin = 100;
    for (int32_t i = 0; i < v.m.nv; i++) {
        if (v.m.nn[i] > vmax) vmax = v.m.nn[i];
        if (v.m.nn[i] < vmin) vmin = v.m.nn[i];
    }
    CHECK(vmin >= TS_MIN_VALENCE && vmax <= TS_MAX_VALENCE);
    CHECK(vmax > 7); /* flips really happened */
    /* consistent orientation: every edge is traversed once in each direction by its two triangles */
    int bad = 0;
    for (int32_t e = 0; e < v.m.nb; e++) {
        int32_t pa = v.m.bond[e][0], pb = v.m.bond[e][1];
        int fwd = 0, bwd = 0;
        for (int32_t t = 0; t < v.m.nt; t++)
            for (int c = 0; c < 3; c++) {
                fwd += v.m.tri[t][c] == pa && v.m.tri[t][(c + 1) % 3] == pb;
                bwd += v.m.tri[t][c] == pb && v.m.tri[t][(c + 1) % 3] == pa;
            }
        bad += !(fwd == 1 && bwd == 1);
    }
    CHECK(bad == 0);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

TEST_MAIN("mesh", counts_and_invariants, validator_catches_damage, topology_from_triangles_roundtrip,
          random_flips_keep_invariants)
