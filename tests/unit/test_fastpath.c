/* SPDX-License-Identifier: GPL-3.0-or-later
 * Fast paths (docs/performance.md): the incremental vertex move, the cached flip tests and the spatial
 * neighbour lists must not change a single bit of the trajectory.
 *  - the fast vertex move and flip and the reference ones (v.reference_moves) give the same state bit
 *    for bit, for every energy term and curvature model;
 *  - every incrementally kept cache equals a full recomputation bit for bit (a refresh changes nothing
 *    but the running totals), and the topology caches agree with the topology. */
#include <string.h>

#include "energy.h"
#include "harness.h"
#include "rng.h"
#include "sweep.h"
#include "geometry.h"
#include "vesicle.h"

typedef struct scenario {
    const char *name;
    void (*setup)(ts_params *p);
} scenario;

static void s_passive(ts_params *p) { p->ncmc = 0; }
static void s_active(ts_params *p) { p->ncmc = 40, p->c0 = 1.0, p->w = 1.0, p->f = 1.0; }
static void s_vicsek(ts_params *p)
{
    p->ncmc = 50, p->c0 = 1.0, p->w = 1.0, p->f = 1.0;
    p->force_model = TS_FORCE_VICSEK, p->vicsek_strength = 0.5, p->vicsek_radius = 4;
}
static void s_gauss1(ts_params *p) { p->ncmc = 40, p->f = 0, p->curvature_model = 1, p->kappa2 = -2.5; }
static void s_gauss2(ts_params *p) { p->ncmc = 40, p->f = 0.5, p->curvature_model = 2, p->kappa2 = 1.5; }
static void s_stretch(ts_params *p) { p->ncmc = 10, p->f = 0, p->stretch_on = true, p->xkA0 = 3.0; }
static void s_pressure(ts_params *p) { p->ncmc = 0, p->pressure_on = true, p->pressure = 0.7; }
static void s_constraints(ts_params *p) { p->ncmc = 20, p->constvol = 2, p->constarea = 2, p->f = 0; }
static void s_adhesion(ts_params *p)
{
    p->ncmc = 30, p->f = 1.0, p->c0 = 1.0, p->adhesion_on = true, p->adhesion_model = TS_ADH_STEP;
    p->adhesion_strength = 0.8, p->adhesion_cutoff = 0.7, p->z_adhesion = -4.0;
}

static const scenario scenarios[] = {
    {"passive", s_passive},       {"active", s_active},     {"vicsek", s_vicsek},
    {"gaussian-1", s_gauss1},     {"gaussian-2", s_gauss2}, {"stretching", s_stretch},
    {"pressure", s_pressure},     {"constraints", s_constraints}, {"adhesion", s_adhesion},
};

#define SAME(a, b, n) (memcmp((a), (b), (n) * sizeof *(a)) == 0)

/* The state and every cache, bit for bit (rows beyond nn are not part of the state). */
static int same_state(const ts_vesicle *a, const ts_vesicle *b, bool totals)
{
    const ts_mesh *ma = &a->m, *mb = &b->m;
    const size_t nv = (size_t)ma->nv, nb = (size_t)ma->nb, nt = (size_t)ma->nt;
    if (!SAME(ma->x, mb->x, nv)) return 1;
    if (!SAME(ma->nn, mb->nn, nv)) return 2;
    for (size_t i = 0; i < nv; i++)
        for (int j = 0; j < ma->nn[i]; j++)
            if (ma->ring[i][j] != mb->ring[i][j] || ma->star[i][j] != mb->star[i][j] ||
                a->scorner[i][j] != b->scorner[i][j])
                return 3;
    if (!SAME(ma->bond, mb->bond, nb) || !SAME(ma->tri, mb->tri, nt)) return 4;
    if (!SAME(a->vr, b->vr, nv) || !SAME(a->gauss, b->gauss, nv)) /* vr: c0, kappa and the caches */
        return 5;
    if (!SAME(a->fdir, b->fdir, nv) || !SAME(a->eadh, b->eadh, nv)) return 6;
    if (!SAME(a->tnormal, b->tnormal, nt) || !SAME(a->tarea, b->tarea, nt) || !SAME(a->tvol, b->tvol, nt) ||
        !SAME(a->tangle, b->tangle, nt) || !SAME(a->tfix, b->tfix, nt) ||
        !SAME(a->tafix, b->tafix, nt) || !SAME(a->vfix, b->vfix, nv) ||
        !SAME(a->estretch, b->estretch, nt))
        return 7;
    if (!SAME(a->ebind, b->ebind, nb) || !SAME(a->tbond, b->tbond, nt)) return 8;
    for (size_t e = 0; e < nb; e++) /* the two opposite vertices of a bond are unordered */
        if (a->bquad[e][0] != b->bquad[e][0] || a->bquad[e][1] != b->bquad[e][1] || a->bflip[e] != b->bflip[e] ||
            !((a->bquad[e][2] == b->bquad[e][2] && a->bquad[e][3] == b->bquad[e][3]) ||
              (a->bquad[e][2] == b->bquad[e][3] && a->bquad[e][3] == b->bquad[e][2])))
            return 10;
    if (totals && (memcmp(&a->volume, &b->volume, sizeof a->volume) != 0 ||
                   memcmp(&a->total_area, &b->total_area, sizeof a->total_area) != 0 ||
                   memcmp(&a->fz_total, &b->fz_total, sizeof a->fz_total) != 0 ||
                   memcmp(&a->count, &b->count, sizeof a->count) != 0))
        return 9;
    return 0;
}

static void params_for(const scenario *sc, ts_params *p)
{
    ts_params_defaults(p);
    p->nshell = 7;
    p->kappa = 20.0;
    sc->setup(p);
}

/* Fast and reference vertex moves and flips from the same seed: the same bits after every sweep. */
static void fast_equals_reference(void)
{
    for (size_t s = 0; s < sizeof scenarios / sizeof scenarios[0]; s++) {
        ts_params p;
        params_for(&scenarios[s], &p);
        ts_rng *ra = ts_rng_create(2024), *rb = ts_rng_create(2024);
        ts_vesicle a, b;
        CHECK(ts_vesicle_create(&a, &p, ra) == 0);
        CHECK(ts_vesicle_create(&b, &p, rb) == 0);
        b.reference_moves = true;
        int diff = 0, when = -1;
        for (int k = 0; k < 60 && !diff; k++) {
            ts_sweep(&a, ra);
            ts_sweep(&b, rb);
            diff = same_state(&a, &b, true);
            if (diff) when = k;
        }
        CHECK_MSG(diff == 0, "%s: fast and reference moves differ (code %d) after sweep %d", scenarios[s].name, diff,
                  when);
        CHECK_MSG(a.count.vertex_result[TS_MOVE_ACCEPTED] > 0 && a.count.flip_result[TS_MOVE_ACCEPTED] > 0,
                  "%s: no accepted moves", scenarios[s].name);
        ts_vesicle_free(&a);
        ts_vesicle_free(&b);
        ts_rng_destroy(ra);
        ts_rng_destroy(rb);
    }
}

/* Incremental caches equal a full recomputation, bit for bit, after many moves. */
static void caches_equal_recomputation(void)
{
    for (size_t s = 0; s < sizeof scenarios / sizeof scenarios[0]; s++) {
        ts_params p;
        params_for(&scenarios[s], &p);
        ts_rng *r = ts_rng_create(77);
        ts_vesicle a, b;
        CHECK(ts_vesicle_create(&a, &p, r) == 0);
        for (int k = 0; k < 80; k++) ts_sweep(&a, r);
        const char *why;
        CHECK_MSG(ts_vesicle_check_caches(&a, &why) == 0, "%s: %s", scenarios[s].name, why);
        CHECK_MSG(ts_mesh_validate(&a.m, &why) == 0, "%s: %s", scenarios[s].name, why);
        /* a copy of the state, refreshed from scratch */
        CHECK(ts_vesicle_alloc(&b, &a.p, a.m.nv) == 0);
        const size_t nv = (size_t)a.m.nv, nb = (size_t)a.m.nb, nt = (size_t)a.m.nt;
        memcpy(b.m.x, a.m.x, sizeof *a.m.x * nv);
        memcpy(b.m.nn, a.m.nn, sizeof *a.m.nn * nv);
        memcpy(b.m.ring, a.m.ring, sizeof *a.m.ring * nv);
        memcpy(b.m.star, a.m.star, sizeof *a.m.star * nv);
        memcpy(b.m.bond, a.m.bond, sizeof *a.m.bond * nb);
        memcpy(b.m.tri, a.m.tri, sizeof *a.m.tri * nt);
        memcpy(b.species, a.species, nv);
        memcpy(b.type, a.type, nv);
        for (size_t i = 0; i < nv; i++) b.vr[i].c0 = a.vr[i].c0, b.vr[i].kappa = a.vr[i].kappa;
        memcpy(b.w, a.w, sizeof(double) * nv);
        memcpy(b.f, a.f, sizeof(double) * nv);
        memcpy(b.kappa2, a.kappa2, sizeof(double) * nv);
        memcpy(b.adw, a.adw, sizeof(double) * nv);
        memcpy(b.fdir, a.fdir, sizeof *a.fdir * nv);
        b.stretch_a0 = a.stretch_a0;
        CHECK(ts_vesicle_refresh(&b) == 0);
        int diff = same_state(&a, &b, false);
        CHECK_MSG(diff == 0, "%s: incremental caches differ from a refresh (code %d)", scenarios[s].name, diff);
        ts_vesicle_free(&a);
        ts_vesicle_free(&b);
        ts_rng_destroy(r);
    }
}

TEST_MAIN("fastpath", fast_equals_reference, caches_equal_recomputation)
