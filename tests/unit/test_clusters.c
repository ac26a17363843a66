/* SPDX-License-Identifier: GPL-3.0-or-later
 * CMC clusters (src/core/clusters.c): hand-built cases on the bipyramid whose answers follow from its
 * geometry (no CMC, all CMC, two separated apex patches plus a lone vertex, the equatorial belt as a
 * cycle of mixed species), and a randomised mesh against an independent label propagation over the
 * bond list. */
#include <stdlib.h>
#include <string.h>

#include "clusters.h"
#include "harness.h"
#include "moves.h"
#include "rng.h"
#include "vesicle.h"

#define SENTINEL 0x5a5a5a5a

/* ts_clusters with a workspace followed by sentinels, which must survive. */
static void run(const ts_mesh *m, const uint8_t *species, int32_t *label, ts_cluster_stats *st)
{
    const int64_t n = ts_clusters_workspace_len(m->nv);
    int32_t *ws = malloc(sizeof(int32_t) * (size_t)(n + 8));
    CHECK(ws != NULL);
    if (!ws) return;
    for (int k = 0; k < 8; k++) ws[n + k] = SENTINEL;
    ts_clusters(m, species, ws, st);
    int bad = 0;
    for (int k = 0; k < 8; k++) bad += ws[n + k] != SENTINEL;
    CHECK_MSG(bad == 0, "ts_clusters wrote past its workspace");
    memcpy(label, ws, sizeof(int32_t) * (size_t)m->nv);
    free(ws);
}

static int adjacent(const ts_mesh *m, int32_t a, int32_t b) { return ts_mesh_ring_index(m, a, b) >= 0; }

/* The two apices: the vertices of largest and smallest z. */
static void apices(const ts_mesh *m, int32_t *top, int32_t *bottom)
{
    *top = *bottom = 0;
    for (int32_t i = 1; i < m->nv; i++) {
        if (m->x[i][2] > m->x[*top][2]) *top = i;
        if (m->x[i][2] < m->x[*bottom][2]) *bottom = i;
    }
}

static void no_cmc_and_all_cmc(void)
{
    ts_mesh m;
    CHECK(ts_mesh_bipyramid(&m, 4) == 0); /* N = 82 */
    uint8_t sp[82];
    int32_t label[82];
    ts_cluster_stats st;
    memset(sp, 0, sizeof sp);
    run(&m, sp, label, &st);
    CHECK(st.ncmc == 0 && st.nclusters == 0 && st.largest == 0);
    CHECK(st.mean == 0 && st.weight_mean == 0);
    int labelled = 0;
    for (int32_t i = 0; i < m.nv; i++) labelled += label[i] != -1;
    CHECK(labelled == 0);

    memset(sp, 1, sizeof sp);
    run(&m, sp, label, &st);
    CHECK(st.ncmc == 82 && st.nclusters == 1 && st.largest == 82);
    CHECK_NEAR(st.mean, 82.0, 0, 0);
    CHECK_NEAR(st.weight_mean, 82.0, 0, 0);
    labelled = 0;
    for (int32_t i = 0; i < m.nv; i++) labelled += label[i] == 0;
    CHECK(labelled == 82);
    ts_mesh_free(&m);
}

/* Each apex with its five neighbours is a patch of 6 CMC; at nshell 4 the patches are three layers
 * apart. A vertex on the equator (z = 0) with no CMC neighbour is a third, single-vertex cluster. The
 * paper's mean counts it: <N> = 13 / 3, not 6. */
static void two_patches_and_a_singleton(void)
{
    ts_mesh m;
    CHECK(ts_mesh_bipyramid(&m, 4) == 0);
    uint8_t sp[82];
    int32_t label[82];
    memset(sp, 0, sizeof sp);
    int32_t top, bottom;
    apices(&m, &top, &bottom);
    CHECK(m.nn[top] == 5 && m.nn[bottom] == 5);
    sp[top] = 1;
    sp[bottom] = 2;
    for (int j = 0; j < 5; j++) {
        sp[m.ring[top][j]] = 1;
        sp[m.ring[bottom][j]] = 2; /* another CMC species: still a CMC */
    }
    int32_t lone = -1;
    for (int32_t i = 0; i < m.nv && lone < 0; i++) {
        if (m.x[i][2] != 0.0) continue;
        lone = i;
    }
    CHECK(lone >= 0);
    sp[lone] = 3;
    /* the hand-made premise: no bond joins two of the three groups */
    int cross = 0;
    for (int32_t b = 0; b < m.nb; b++) {
        int32_t a = m.bond[b][0], c = m.bond[b][1];
        if (!sp[a] || !sp[c]) continue;
        cross += sp[a] != sp[c];
    }
    CHECK(cross == 0);

    ts_cluster_stats st;
    run(&m, sp, label, &st);
    CHECK(st.ncmc == 13);
    CHECK(st.nclusters == 3);
    CHECK(st.largest == 6);
    CHECK_NEAR(st.mean, 13.0 / 3.0, 1e-15, 0);
    CHECK_NEAR(st.weight_mean, (36.0 + 36.0 + 1.0) / 13.0, 1e-15, 0);
    /* labels: one per group, distinct, bare vertices -1, numbered by lowest vertex index */
    int wrong = 0;
    for (int32_t i = 0; i < m.nv; i++) {
        if (!sp[i]) wrong += label[i] != -1;
        else if (sp[i] == 1) wrong += label[i] != label[top];
        else if (sp[i] == 2) wrong += label[i] != label[bottom];
    }
    CHECK(wrong == 0);
    CHECK(label[top] != label[bottom] && label[top] != label[lone] && label[bottom] != label[lone]);
    CHECK(label[0] == 0); /* vertex 0 is the top apex of the bipyramid, so its cluster comes first */
    ts_mesh_free(&m);

    /* nshell 1: the pentagonal bipyramid; its two apices are not neighbours */
    CHECK(ts_mesh_bipyramid(&m, 1) == 0);
    uint8_t s7[7] = {0};
    int32_t l7[7];
    apices(&m, &top, &bottom);
    CHECK(!adjacent(&m, top, bottom));
    s7[top] = s7[bottom] = 1;
    run(&m, s7, l7, &st);
    CHECK(st.ncmc == 2 && st.nclusters == 2 && st.largest == 1);
    CHECK_NEAR(st.mean, 1.0, 0, 0);
    /* one equatorial vertex joins them into one cluster of 3 */
    for (int32_t i = 0; i < 7; i++)
        if (i != top && i != bottom) {
            s7[i] = 1;
            break;
        }
    run(&m, s7, l7, &st);
    CHECK(st.ncmc == 3 && st.nclusters == 1 && st.largest == 3);
    ts_mesh_free(&m);
}

/* The equator of the bipyramid (z = 0, 5 nshell vertices) is a closed cycle of bonds: one cluster,
 * whatever the CMC species along it; cutting it at two non-adjacent places gives two arcs. */
static void equatorial_belt(void)
{
    const int n = 5;
    ts_mesh m;
    CHECK(ts_mesh_bipyramid(&m, n) == 0); /* N = 127 */
    uint8_t sp[127];
    int32_t label[127], belt[25];
    int nbelt = 0;
    memset(sp, 0, sizeof sp);
    for (int32_t i = 0; i < m.nv; i++)
        if (m.x[i][2] == 0.0 && nbelt < 25) belt[nbelt++] = i;
    CHECK(nbelt == 5 * n);
    for (int k = 0; k < nbelt; k++) sp[belt[k]] = (uint8_t)(1 + k % 2);
    ts_cluster_stats st;
    run(&m, sp, label, &st);
    CHECK(st.ncmc == 25 && st.nclusters == 1 && st.largest == 25);
    /* remove two belt vertices that are not neighbours: the cycle falls into two arcs */
    int32_t a = belt[0], b = a, prev = -1;
    for (int step = 0; step < 10 && b >= 0; step++) { /* walk 10 steps along the belt from a */
        int32_t next = -1;
        for (int j = 0; j < m.nn[b] && next < 0; j++) {
            int32_t w = m.ring[b][j];
            if (sp[w] && w != prev) next = w;
        }
        prev = b;
        b = next;
    }
    CHECK(b >= 0 && b != a && !adjacent(&m, a, b));
    if (b < 0) {
        ts_mesh_free(&m);
        return;
    }
    sp[a] = sp[b] = 0;
    run(&m, sp, label, &st);
    CHECK(st.ncmc == 23 && st.nclusters == 2);
    CHECK(st.largest == 14); /* the arcs have 9 and 14 vertices */
    CHECK_NEAR(st.mean, 11.5, 1e-15, 0);
    CHECK_NEAR(st.weight_mean, (81.0 + 196.0) / 23.0, 1e-14, 0);
    ts_mesh_free(&m);
}

/* Independent reference: repeated relaxation of labels (the lowest vertex index of the component)
 * over the bond list until nothing changes. */
static void reference_labels(const ts_mesh *m, const uint8_t *sp, int32_t *lab)
{
    for (int32_t i = 0; i < m->nv; i++) lab[i] = sp[i] ? i : -1;
    int changed = 1;
    while (changed) {
        changed = 0;
        for (int32_t b = 0; b < m->nb; b++) {
            int32_t x = m->bond[b][0], y = m->bond[b][1];
            if (!sp[x] || !sp[y] || lab[x] == lab[y]) continue;
            int32_t lo = lab[x] < lab[y] ? lab[x] : lab[y];
            lab[x] = lab[y] = lo;
            changed = 1;
        }
    }
}

static void random_mesh_against_reference(void)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 8; /* N = 322 */
    p.ncmc = 0;
    ts_rng *rng = ts_rng_create(11);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    int accepted = 0;
    for (long attempts = 0; accepted < 3000 && attempts < 1000000; attempts++)
        if (ts_move_flip_u(&v, (int32_t)ts_rng_uniform_int(rng, (uint32_t)v.m.nb), -1.0, NULL) == TS_MOVE_ACCEPTED)
            accepted++;
    CHECK(accepted == 3000);
    const int32_t nv = v.m.nv;
    uint8_t *sp = calloc((size_t)nv, 1);
    int32_t *lab = malloc(sizeof(int32_t) * (size_t)nv), *ref = malloc(sizeof(int32_t) * (size_t)nv);
    int32_t *size = calloc((size_t)nv, sizeof(int32_t));
    int32_t *map = malloc(sizeof(int32_t) * (size_t)nv);
    CHECK(sp && lab && ref && size && map);
    if (!sp || !lab || !ref || !size || !map) return;
    const double fractions[] = {0.1, 0.3, 0.5, 0.7};
    int multi = 0;
    for (int q = 0; q < 4; q++) {
        for (int32_t i = 0; i < nv; i++)
            sp[i] = ts_rng_uniform(rng) < fractions[q] ? (uint8_t)(1 + ts_rng_uniform_int(rng, 3)) : 0;
        ts_cluster_stats st;
        run(&v.m, sp, lab, &st);
        reference_labels(&v.m, sp, ref);
        int32_t ncmc = 0, ncl = 0, largest = 0;
        double sumsq = 0;
        memset(size, 0, sizeof(int32_t) * (size_t)nv);
        for (int32_t i = 0; i < nv; i++)
            if (sp[i]) ncmc++, size[ref[i]]++;
        for (int32_t i = 0; i < nv; i++)
            if (size[i] > 0) {
                ncl++;
                sumsq += (double)size[i] * size[i];
                if (size[i] > largest) largest = size[i];
            }
        multi += ncl > 1;
        CHECK(st.ncmc == ncmc);
        CHECK_MSG(st.nclusters == ncl, "fraction %g: %d clusters, reference %d", fractions[q], st.nclusters, ncl);
        CHECK(st.largest == largest);
        CHECK_NEAR(st.mean, ncl ? (double)ncmc / ncl : 0.0, 1e-12, 0);
        CHECK_NEAR(st.weight_mean, ncmc ? sumsq / ncmc : 0.0, 1e-12, 0);
        /* the same partition: a one-to-one map between our labels and the reference's */
        for (int32_t i = 0; i < nv; i++) map[i] = -1;
        int bad = 0;
        for (int32_t i = 0; i < nv; i++) {
            if (!sp[i]) {
                bad += lab[i] != -1;
                continue;
            }
            if (lab[i] < 0 || lab[i] >= st.nclusters) {
                bad++;
                continue;
            }
            if (map[lab[i]] < 0) map[lab[i]] = ref[i];
            else bad += map[lab[i]] != ref[i];
        }
        CHECK_MSG(bad == 0, "fraction %g: %d vertices in the wrong cluster", fractions[q], bad);
        /* numbered in the order of their lowest vertex: the reference label is that vertex */
        for (int32_t c = 1; c < st.nclusters; c++) CHECK(map[c - 1] < map[c]);
    }
    CHECK(multi >= 2); /* the cases were not all one cluster */
    free(sp), free(lab), free(ref), free(size), free(map);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

TEST_MAIN("clusters", no_cmc_and_all_cmc, two_patches_and_a_singleton, equatorial_belt, random_mesh_against_reference)
