/* SPDX-License-Identifier: GPL-3.0-or-later
 * Species: a parameter set with several CMC species places exactly the requested counts with each
 * species' properties; the legacy single-species keys mean one species; bad counts are refused;
 * exclusive binding gives zero energy across species bonds; the parameter check catches bad species,
 * force, inhibitor and binding settings. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "energy.h"
#include "harness.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

static void two_species_params(ts_params *p)
{
    ts_params_defaults(p);
    p->nshell = 5; /* N = 127 */
    p->kappa = 20;
    p->nspecies = 3;
    ts_species *s = p->species;
    memset(s, 0, sizeof p->species);
    snprintf(s[0].name, sizeof s[0].name, "membrane");
    s[0].type = TS_TYPE_BARE;
    s[0].kappa = 20;
    snprintf(s[1].name, sizeof s[1].name, "convex");
    s[1].type = TS_TYPE_CMC;
    s[1].c0 = 0.8, s[1].w = 1.5, s[1].f = 0.5, s[1].kappa = 20, s[1].kappa2 = -1;
    s[1].force_model = TS_FORCE_PROPORTIONAL;
    snprintf(s[2].name, sizeof s[2].name, "concave");
    s[2].type = TS_TYPE_CMC & ~TS_TYPE_ACTIVE;
    s[2].c0 = -0.4, s[2].w = 1.0, s[2].kappa = 25, s[2].inhibitor = TS_INHIBITOR_YES;
    p->species_count[1] = 19;
    p->species_count[2] = 13;
}

static void check_placement(const ts_vesicle *v, const ts_params *p, const char *what)
{
    int count[TS_MAX_SPECIES] = {0}, wrong = 0;
    for (int32_t i = 0; i < v->m.nv; i++) {
        int s = v->species[i];
        CHECK(s < p->nspecies);
        if (s >= p->nspecies) continue;
        count[s]++;
        const ts_species *sp = &v->p.species[s];
        wrong += v->type[i] != sp->type || v->vr[i].c0 != sp->c0 || v->w[i] != sp->w || v->f[i] != sp->f ||
                 v->vr[i].kappa != sp->kappa || v->kappa2[i] != sp->kappa2 || v->adw[i] != sp->adhesion;
    }
    int rest = v->m.nv;
    for (int s = 1; s < p->nspecies; s++) {
        CHECK_MSG(count[s] == p->species_count[s], "%s: species %d placed %d times, wanted %d", what, s, count[s],
                  p->species_count[s]);
        rest -= p->species_count[s];
    }
    CHECK_MSG(count[0] == rest, "%s: %d bare vertices, wanted %d", what, count[0], rest);
    CHECK_MSG(wrong == 0, "%s: %d vertices with properties not those of their species", what, wrong);
}

static void two_species_counts(void)
{
    ts_params p;
    two_species_params(&p);
    CHECK(ts_params_check_species(&p, NULL) == NULL);
    uint8_t first[127];
    for (uint64_t seed = 1; seed <= 5; seed++) {
        ts_rng *rng = ts_rng_create(seed);
        ts_vesicle v;
        CHECK(ts_vesicle_create(&v, &p, rng) == 0);
        CHECK(v.m.nv == 127 && v.p.nspecies == 3);
        check_placement(&v, &p, "two species");
        if (seed == 1) memcpy(first, v.species, sizeof first);
        else CHECK(memcmp(first, v.species, sizeof first) != 0); /* placement follows the run's RNG */
        /* counts are preserved by the dynamics (species never change during a run) */
        for (int s = 0; s < 3; s++) ts_sweep(&v, rng);
        check_placement(&v, &p, "two species after sweeps");
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
    }
    /* every vertex a CMC: 127 = 100 + 27 */
    p.species_count[1] = 100;
    p.species_count[2] = 27;
    ts_rng *rng = ts_rng_create(9);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    check_placement(&v, &p, "all CMC");
    ts_vesicle_free(&v);
    /* too many, or negative: refused */
    p.species_count[2] = 28;
    CHECK(ts_vesicle_create(&v, &p, rng) == -2);
    p.species_count[2] = -1;
    CHECK(ts_vesicle_create(&v, &p, rng) == -2);
    CHECK(ts_params_check_species(&p, NULL) != NULL);
    ts_rng_destroy(rng);
}

static void eight_species_counts(void)
{
    ts_params p;
    two_species_params(&p);
    p.nshell = 6; /* N = 182 */
    p.nspecies = TS_MAX_SPECIES;
    for (int s = 3; s < TS_MAX_SPECIES; s++) {
        p.species[s] = p.species[1 + s % 2];
        p.species[s].c0 = 0.1 * s;
        p.species_count[s] = 3 * s;
    }
    ts_rng *rng = ts_rng_create(3);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    check_placement(&v, &p, "eight species");
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* Legacy keys: nspecies == 0 means one CMC species from c0, w, F, force_model, vicsek_* and ncmc. */
static void legacy_keys_one_species(void)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 5;
    p.ncmc = 23;
    p.c0 = 0.7, p.w = 2.0, p.f = 0.3, p.force_model = TS_FORCE_VICSEK_INVERSE;
    p.vicsek_strength = 0.4, p.vicsek_radius = 6;
    CHECK(p.nspecies == 0);
    CHECK(ts_params_check_species(&p, NULL) == NULL);
    ts_rng *rng = ts_rng_create(4);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    CHECK(v.p.nspecies == 2);
    const ts_species *c = &v.p.species[1];
    CHECK(c->type == TS_TYPE_CMC && c->c0 == 0.7 && c->w == 2.0 && c->f == 0.3);
    CHECK(c->force_model == TS_FORCE_VICSEK_INVERSE && c->vicsek_strength == 0.4 && c->vicsek_radius == 6);
    CHECK(c->inhibitor == TS_INHIBITOR_BY_C0 && v.p.species[0].inhibitor == TS_INHIBITOR_BY_C0);
    check_placement(&v, &v.p, "legacy");
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* Exclusive binding (bond_model 1 with distinct type bytes, bond_model 2 by species): zero energy across
 * species bonds; universal binding: (w_a + w_b)/2 across them; table: the table entry. */
static void exclusive_binding_across_species(void)
{
    const int modes[] = {TS_BOND_UNIVERSAL, TS_BOND_EXCLUSIVE_TYPE, TS_BOND_EXCLUSIVE_SPECIES, TS_BOND_TABLE};
    for (size_t q = 0; q < sizeof modes / sizeof modes[0]; q++) {
        ts_params p;
        two_species_params(&p);
        p.species_count[1] = 35;
        p.species_count[2] = 35;
        p.bond_model = modes[q];
        p.bind_table[1][1] = 2.0, p.bind_table[2][2] = 1.0;
        p.bind_table[1][2] = p.bind_table[2][1] = 0.25;
        CHECK(ts_params_check_species(&p, NULL) == NULL);
        ts_rng *rng = ts_rng_create(50 + q);
        ts_vesicle v;
        CHECK(ts_vesicle_create(&v, &p, rng) == 0);
        for (int s = 0; s < 10; s++) ts_sweep(&v, rng);
        ts_energy e;
        ts_energy_full(&v, &e);
        int cross = 0, same = 0, bad = 0;
        for (int32_t b = 0; b < v.m.nb; b++) {
            int32_t i = v.m.bond[b][0], j = v.m.bond[b][1];
            int si = v.species[i], sj = v.species[j];
            if (!si || !sj) {
                bad += v.ebind[b] != 0.0; /* bare: no bonding bit, table entries 0 */
                continue;
            }
            double expect;
            if (si != sj) {
                cross++;
                expect = modes[q] == TS_BOND_UNIVERSAL ? -(1.5 + 1.0) / 2 : modes[q] == TS_BOND_TABLE ? -0.25 : 0.0;
            } else {
                same++;
                expect = modes[q] == TS_BOND_TABLE ? -p.bind_table[si][si] : -p.species[si].w;
            }
            bad += fabs(v.ebind[b] - expect) > 1e-15;
        }
        CHECK_MSG(cross > 0 && same > 0, "mode %d: %d cross, %d same-species bonds", modes[q], cross, same);
        CHECK_MSG(bad == 0, "bond_model %d: %d bonds with the wrong energy", modes[q], bad);
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
    }
}

static void parameter_check(void)
{
    ts_params p;
    int which;
    two_species_params(&p);
    CHECK(ts_params_check_species(&p, &which) == NULL && which == -1);
    p.species[2].force_model = 5;
    CHECK(ts_params_check_species(&p, &which) != NULL && which == 2);
    two_species_params(&p);
    p.species[1].inhibitor = 7;
    CHECK(ts_params_check_species(&p, &which) != NULL && which == 1);
    two_species_params(&p);
    p.species[1].c0 = NAN;
    CHECK(ts_params_check_species(&p, &which) != NULL && which == 1);
    two_species_params(&p);
    p.species[1].vicsek_radius = INFINITY; /* the whole cluster: allowed */
    CHECK(ts_params_check_species(&p, &which) == NULL);
    two_species_params(&p);
    p.bond_model = 4;
    CHECK(ts_params_check_species(&p, &which) != NULL && which == -1);
    p.bond_model = TS_BOND_TABLE;
    p.bind_table[1][2] = 1.0;
    CHECK(ts_params_check_species(&p, &which) != NULL);
    p.bind_table[2][1] = 1.0;
    CHECK(ts_params_check_species(&p, &which) == NULL);
    p.nspecies = TS_MAX_SPECIES + 1;
    CHECK(ts_params_check_species(&p, &which) != NULL && which == -1);
    ts_params_defaults(&p);
    p.force_model = 4; /* legacy key with an unknown model */
    CHECK(ts_params_check_species(&p, &which) != NULL);
}

TEST_MAIN("species", two_species_counts, eight_species_counts, legacy_keys_one_species,
          exclusive_binding_across_species, parameter_check)
