/* SPDX-License-Identifier: GPL-3.0-or-later
 * Energy: the local energy change of every move equals E(after) - E(before) from a full
 * recomputation, for every energy term switched on in turn; caches and running totals stay equal to
 * a recomputation after accepted and rejected moves alike. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "energy.h"
#include "harness.h"
#include "moves.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

typedef struct scenario {
    const char *name;
    void (*setup)(ts_params *p);
} scenario;

static void s_bending(ts_params *p) { p->ncmc = 0; }
static void s_cmc(ts_params *p) { p->ncmc = 60, p->c0 = 1.0, p->w = 1.3, p->f = 0.0; }
static void s_bond1(ts_params *p) { p->ncmc = 60, p->c0 = -0.5, p->w = 2.0, p->bond_model = 1, p->f = 0; }
static void s_pressure(ts_params *p) { p->ncmc = 0, p->pressure_on = true, p->pressure = 0.7; }
static void s_stretch(ts_params *p) { p->ncmc = 10, p->f = 0, p->stretch_on = true, p->xkA0 = 3.0; }
static void s_gauss1(ts_params *p) { p->ncmc = 60, p->f = 0, p->curvature_model = 1, p->kappa2 = -2.5; }
static void s_gauss2(ts_params *p) { p->ncmc = 60, p->f = 0, p->curvature_model = 2, p->kappa2 = 1.5; }
static void s_active(ts_params *p) { p->ncmc = 60, p->c0 = 1.0, p->w = 1.0, p->f = 1.0; }
static void s_active2(ts_params *p) { p->ncmc = 60, p->c0 = 1.0, p->w = 1.0, p->f = 1.0, p->force_model = 2; }
static void s_active3(ts_params *p) { p->ncmc = 60, p->c0 = -1.0, p->w = 1.0, p->f = 1.0, p->force_model = 3; }
/* substrate just below the bottom apex (nshell 7: apex at -7 z0 = -4.416) */
static void adh(ts_params *p, int model)
{
    p->ncmc = 30, p->f = 0, p->adhesion_on = true, p->adhesion_model = model, p->adhesion_strength = 0.8;
    p->adhesion_cutoff = 0.7;
    p->adhesion_radius = 6.0;
    p->z_adhesion = -4.5;
}
static void s_adh1(ts_params *p) { adh(p, 1); }
static void s_adh2(ts_params *p) { adh(p, 2); }
static void s_adh3(ts_params *p) { adh(p, 3); }
static void s_adh4(ts_params *p) { adh(p, 4); }
static void s_constraints(ts_params *p) { p->ncmc = 20, p->constvol = 2, p->constarea = 2, p->f = 0; }

static const scenario scenarios[] = {
    {"bending", s_bending}, {"cmc-binding", s_cmc}, {"bond_model-1", s_bond1}, {"pressure", s_pressure},
    {"stretching", s_stretch}, {"gaussian-1", s_gauss1}, {"gaussian-2", s_gauss2}, {"active-normal", s_active},
    {"active-proportional", s_active2}, {"active-disabling", s_active3}, {"adhesion-step", s_adh1},
    {"adhesion-parabolic", s_adh2}, {"adhesion-sphere", s_adh3}, {"adhesion-cylinder", s_adh4},
    {"constraints", s_constraints},
};

static double rel(double a, double b) { return fabs(a - b) / (1.0 + fabs(b)); }

static void check_scenario(const scenario *sc)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 7;
    p.kappa = 20.0;
    sc->setup(&p);
    ts_rng *rng = ts_rng_create(12345);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    /* move away from the perfect bipyramid (and, for adhesion, let the vesicle touch down) */
    for (int s = 0; s < 20; s++) ts_sweep(&v, rng);
    if (p.adhesion_on) {
        /* bring the lowest vertices into the adhesion band so the term is exercised */
        ts_energy e0;
        ts_energy_full(&v, &e0);
        int adhered = 0;
        for (int32_t i = 0; i < v.m.nv; i++) adhered += v.eadh[i] != 0;
        CHECK_MSG(adhered > 0, "%s: no vertex adhered", sc->name);
        fprintf(stderr, "  %s: %d vertices adhered\n", sc->name, adhered);
    }
    ts_energy before, after, cached;
    ts_energy_full(&v, &before);
    int nmoves = 0, naccepted = 0, nflips = 0, nfacc = 0, bad = 0, stale = 0, adh_changes = 0;
    double worst = 0;
    for (int q = 0; q < 12000; q++) {
        ts_move_info info;
        ts_move_result r;
        bool is_flip = q % 3 == 2;
        double vol0 = v.volume, area0 = v.total_area;
        if (is_flip) {
            r = ts_move_flip_u(&v, (int32_t)ts_rng_uniform_int(rng, (uint32_t)v.m.nb), ts_rng_uniform(rng), &info);
            nflips++;
            nfacc += r == TS_MOVE_ACCEPTED;
        } else {
            int32_t i = (int32_t)ts_rng_uniform_int(rng, (uint32_t)v.m.nv);
            double dx[3];
            for (int k = 0; k < 3; k++) dx[k] = (2 * ts_rng_uniform(rng) - 1) * 0.12;
            r = ts_move_vertex_by(&v, i, dx, ts_rng_uniform(rng), &info);
            nmoves++;
            naccepted += r == TS_MOVE_ACCEPTED;
        }
        ts_energy_sum(&v, &cached);
        double vc = v.volume, ac = v.total_area;
        ts_energy_full(&v, &after);
        /* caches equal a recomputation, accepted or not */
        if (rel(cached.total, after.total) > 1e-10 || rel(vc, v.volume) > 1e-10 || rel(ac, v.total_area) > 1e-10) stale++;
        double expect = r == TS_MOVE_ACCEPTED ? after.total - before.total : 0.0;
        if (r == TS_MOVE_ACCEPTED) {
            /* the Metropolis dE includes -work; the state energy does not */
            double local = info.dE + info.work;
            double err = fabs(local - expect) / (1.0 + fabs(expect));
            if (err > worst) worst = err;
            if (err > 1e-9) bad++;
            if (after.adhesion != before.adhesion) adh_changes++;
        } else {
            if (after.total != before.total && rel(after.total, before.total) > 1e-12) bad++;
            if (rel(vol0, v.volume) > 1e-12 || rel(area0, v.total_area) > 1e-12) stale++;
        }
        before = after;
    }
    CHECK_MSG(bad == 0, "%s: %d moves with local dE != recomputed (worst rel. error %.3g)", sc->name, bad, worst);
    CHECK_MSG(stale == 0, "%s: %d moves left caches different from a recomputation", sc->name, stale);
    CHECK_MSG(naccepted > 1000, "%s: only %d of %d vertex moves accepted", sc->name, naccepted, nmoves);
    CHECK_MSG(nfacc > 20, "%s: only %d of %d flips accepted", sc->name, nfacc, nflips);
    if (p.adhesion_on) CHECK_MSG(adh_changes > 0, "%s: adhesion energy never changed", sc->name);
    const char *why;
    CHECK_MSG(ts_mesh_validate(&v.m, &why) == 0, "%s: %s", sc->name, why);
    fprintf(stderr, "  %-20s vertex %d/%d flips %d/%d worst rel. dE error %.2e\n", sc->name, naccepted, nmoves,
            nfacc, nflips, worst);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

static void local_equals_full(void)
{
    for (size_t s = 0; s < sizeof scenarios / sizeof scenarios[0]; s++) check_scenario(&scenarios[s]);
}

/* The work term: for an active vertex the Metropolis dE is the passive dE minus f (n . dx), with the
 * normal at the trial position; with f = 0 it is exactly the passive result. */
static void active_work_formula(void)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 5;
    p.ncmc = 40;
    p.c0 = 0.8;
    p.f = 0.9;
    ts_rng *rng = ts_rng_create(99);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    int tested = 0;
    for (int32_t i = 0; i < v.m.nv && tested < 20; i++) {
        if (!(v.type[i] & TS_TYPE_ACTIVE)) continue;
        const double *ni = v.vr[i].normal;
        double dx[3] = {0.05 * ni[0] + 0.02, 0.05 * ni[1], 0.05 * ni[2] - 0.01};
        ts_move_info info;
        /* u > 1 with dE >= 0 rejects; with dE < 0 accepts; either way info carries dE and work */
        ts_move_result r = ts_move_vertex_by(&v, i, dx, 2.0, &info);
        if (r != TS_MOVE_ACCEPTED && r != TS_REJ_METROPOLIS) continue;
        /* recompute the trial normal by hand: move, recompute, read, undo */
        double xo[3] = {v.m.x[i][0], v.m.x[i][1], v.m.x[i][2]};
        if (r == TS_MOVE_ACCEPTED) for (int k = 0; k < 3; k++) xo[k] -= dx[k];
        for (int k = 0; k < 3; k++) v.m.x[i][k] = xo[k] + dx[k];
        ts_energy_full(&v, NULL);
        double n[3] = {v.vr[i].normal[0], v.vr[i].normal[1], v.vr[i].normal[2]};
        for (int k = 0; k < 3; k++) v.m.x[i][k] = (r == TS_MOVE_ACCEPTED) ? xo[k] + dx[k] : xo[k];
        ts_vesicle_refresh(&v);
        double expect = p.f * (n[0] * dx[0] + n[1] * dx[1] + n[2] * dx[2]);
        CHECK_NEAR(info.work, expect, 1e-12, 1e-9);
        CHECK(info.work > 0); /* outward motion along the normal does positive work */
        tested++;
    }
    CHECK(tested == 20);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* f = 0 gives exactly the passive trajectory: same seed, same state bits. */
static void zero_force_is_passive(void)
{
    ts_params a, b;
    ts_params_defaults(&a);
    a.nshell = 5;
    a.ncmc = 30;
    a.f = 0.0;
    b = a;
    ts_params_legacy_species(&b);
    b.species[1].type &= (uint8_t)~TS_TYPE_ACTIVE; /* a CMC without the active bit */
    ts_rng *ra = ts_rng_create(5), *rb = ts_rng_create(5);
    ts_vesicle va, vb;
    CHECK(ts_vesicle_create(&va, &a, ra) == 0);
    CHECK(ts_vesicle_create(&vb, &b, rb) == 0);
    for (int s = 0; s < 30; s++) {
        ts_sweep(&va, ra);
        ts_sweep(&vb, rb);
    }
    CHECK(memcmp(va.m.x, vb.m.x, sizeof(double) * 3 * (size_t)va.m.nv) == 0);
    ts_vesicle_free(&va);
    ts_vesicle_free(&vb);
    ts_rng_destroy(ra);
    ts_rng_destroy(rb);
}

TEST_MAIN("energy", local_equals_full, active_work_formula, zero_force_is_passive)
