/* SPDX-License-Identifier: GPL-3.0-or-later
 * Mid-run conversion (paper Fig. 8 protocol): the right number of vertices changes species, they take
 * the new species' properties, the choice comes from the run's generator, and bad arguments change
 * nothing. */
#include <string.h>

#include "energy.h"
#include "harness.h"
#include "population.h"
#include "rng.h"
#include "vesicle.h"

static void make(ts_vesicle *v, ts_rng *rng)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 5; /* N = 127 */
    ts_params_legacy_species(&p);
    p.nspecies = 3;
    p.species[2] = p.species[1];
    strcpy(p.species[2].name, "aligned");
    p.species[2].force_model = TS_FORCE_VICSEK;
    p.species[2].vicsek_strength = 0.5;
    p.species[2].vicsek_radius = 3;
    p.species[2].c0 = 0.4;
    p.species_count[1] = 41;
    p.species_count[2] = 0;
    CHECK(ts_vesicle_create(v, &p, rng) == 0);
}

static void converts_the_right_number(void)
{
    ts_rng *rng = ts_rng_create(3);
    ts_vesicle v;
    make(&v, rng);
    CHECK(ts_population_count(&v, 1) == 41 && ts_population_count(&v, 2) == 0);
    uint8_t before[127];
    memcpy(before, v.species, sizeof before);
    CHECK(ts_population_convert(&v, 1, 2, 0.5, rng) == 21); /* round(20.5) */
    CHECK(ts_population_count(&v, 1) == 20 && ts_population_count(&v, 2) == 21);
    CHECK(ts_population_count(&v, 0) == 127 - 41);
    int wrong = 0;
    for (int32_t i = 0; i < v.m.nv; i++) {
        if (v.species[i] == 2) {
            wrong += before[i] != 1;       /* only former species-1 vertices convert */
            wrong += v.vr[i].c0 != 0.4;   /* and take the new species' properties */
        }
        if (before[i] == 0) wrong += v.species[i] != 0;
    }
    CHECK(wrong == 0);
    /* caches were refreshed: the sum equals a recomputation */
    ts_energy a, b;
    ts_energy_sum(&v, &a);
    ts_energy_full(&v, &b);
    CHECK_NEAR(a.total, b.total, 1e-9, 1e-12);
    CHECK(ts_population_convert(&v, 1, 2, 0.0, rng) == 0);
    CHECK(ts_population_convert(&v, 1, 2, 1.0, rng) == 20);
    CHECK(ts_population_count(&v, 1) == 0);
    /* bad arguments: nothing changes */
    memcpy(before, v.species, sizeof before);
    CHECK(ts_population_convert(&v, 2, 2, 0.5, rng) == -1);
    CHECK(ts_population_convert(&v, 1, 7, 0.5, rng) == -1);
    CHECK(ts_population_convert(&v, 2, 1, 1.5, rng) == -1);
    CHECK(memcmp(before, v.species, sizeof before) == 0);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

static void choice_follows_the_generator(void)
{
    ts_rng *r1 = ts_rng_create(9), *r2 = ts_rng_create(9), *r3 = ts_rng_create(9);
    ts_vesicle a, b, c;
    make(&a, r1);
    make(&b, r2);
    make(&c, r3);
    ts_rng_uniform(r3); /* a different position in the stream */
    ts_population_convert(&a, 1, 2, 0.5, r1);
    ts_population_convert(&b, 1, 2, 0.5, r2);
    ts_population_convert(&c, 1, 2, 0.5, r3);
    CHECK(memcmp(a.species, b.species, (size_t)a.m.nv) == 0);
    CHECK(memcmp(a.species, c.species, (size_t)a.m.nv) != 0);
    ts_vesicle_free(&a);
    ts_vesicle_free(&b);
    ts_vesicle_free(&c);
    ts_rng_destroy(r1);
    ts_rng_destroy(r2);
    ts_rng_destroy(r3);
}

TEST_MAIN("population", converts_the_right_number, choice_follows_the_generator)
