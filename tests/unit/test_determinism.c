/* SPDX-License-Identifier: GPL-3.0-or-later
 * Determinism: a golden hash of the state after K sweeps from a fixed seed (positions, topology and
 * species), the same seed twice gives the same bits, and different seeds give different CMC placement
 * and trajectories. If the golden hash changes, the trajectory of every tape has changed: say so in the
 * commit and update the value deliberately. */
#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t i = 0; i < n; i++) h = (h ^ c[i]) * 0x100000001b3ull;
    return h;
}

static uint64_t state_hash(const ts_vesicle *v)
{
    uint64_t h = 0xcbf29ce484222325ull;
    h = fnv(h, v->m.x, sizeof(double) * 3 * (size_t)v->m.nv);
    h = fnv(h, v->m.nn, sizeof(int32_t) * (size_t)v->m.nv);
    h = fnv(h, v->m.ring, sizeof(int32_t) * TS_MAX_VALENCE * (size_t)v->m.nv);
    h = fnv(h, v->m.bond, sizeof(int32_t) * 2 * (size_t)v->m.nb);
    h = fnv(h, v->species, (size_t)v->m.nv);
    return h;
}

/* The state hash after the sweeps. ahead: -1 leaves v->look_ahead as ts_vesicle_create set it, 0 or 1
 * forces the look-ahead; more (if not NULL): the hash also of the counters and the generator. */
static uint64_t run_ahead(uint64_t seed, int sweeps, double f, int ahead, uint64_t *more)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 6;
    p.ncmc = 40;
    p.c0 = 1.0;
    p.w = 1.0;
    p.f = f;
    p.kappa = 20;
    ts_rng *rng = ts_rng_create(seed);
    ts_vesicle v;
    if (ts_vesicle_create(&v, &p, rng) != 0) return 0;
    CHECK(v.look_ahead == (v.m.nv >= TS_LOOK_AHEAD_MIN_NV));
    if (ahead >= 0) v.look_ahead = ahead;
    for (int s = 0; s < sweeps; s++) ts_sweep(&v, rng);
    uint64_t h = state_hash(&v);
    if (more) *more = fnv(fnv(h, &v.count, sizeof v.count), ts_rng_state(rng), ts_rng_state_size(rng));
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    return h;
}

static uint64_t run(uint64_t seed, int sweeps, double f) { return run_ahead(seed, sweeps, f, -1, NULL); }

static void golden_hash(void)
{
    uint64_t passive = run(42, 50, 0.0), active = run(42, 50, 1.0);
    fprintf(stderr, "  passive %016llx active %016llx\n", (unsigned long long)passive, (unsigned long long)active);
    CHECK(passive == 0x07de041440303722ull);
    CHECK(active == 0xb85061815f482246ull);
}

static void same_seed_same_bits(void)
{
    CHECK(run(7, 20, 1.0) == run(7, 20, 1.0));
    CHECK(run(7, 20, 1.0) != run(8, 20, 1.0));
    CHECK(run(7, 0, 1.0) != run(8, 0, 1.0)); /* placement depends on the seed (FIX D1) */
}

/* The look-ahead of the vertex moves and flips (prefetches, moves.c) is off at this size; forced on,
 * it must change nothing: same states, counters and generator state after the sweeps. */
static void look_ahead_changes_nothing(void)
{
    const struct {
        uint64_t seed;
        int sweeps;
        double f;
    } cases[] = {{42, 50, 0.0}, {42, 50, 1.0}, {9, 30, 1.0}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        uint64_t on = 0, off = 1;
        const uint64_t h_on = run_ahead(cases[c].seed, cases[c].sweeps, cases[c].f, 1, &on);
        const uint64_t h_off = run_ahead(cases[c].seed, cases[c].sweeps, cases[c].f, 0, &off);
        CHECK_MSG(h_on == h_off && on == off, "case %zu: the look-ahead changed the run", c);
    }
    CHECK(run_ahead(42, 50, 0.0, 1, NULL) == 0x07de041440303722ull);
    /* and it is on exactly from TS_LOOK_AHEAD_MIN_NV vertices: nshell 48 and 49 bracket 12000 */
    for (int ns = 48; ns <= 49; ns++) {
        ts_params p;
        ts_params_defaults(&p);
        p.nshell = ns;
        ts_rng *rng = ts_rng_create(1);
        ts_vesicle v;
        CHECK(rng && ts_vesicle_create(&v, &p, rng) == 0);
        CHECK_MSG(v.look_ahead == (v.m.nv >= TS_LOOK_AHEAD_MIN_NV), "N = %d: look_ahead %d", (int)v.m.nv,
                  v.look_ahead);
        CHECK(v.look_ahead == (ns == 49));
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
    }
}

TEST_MAIN("determinism", golden_hash, same_seed_same_bits, look_ahead_changes_nothing)
