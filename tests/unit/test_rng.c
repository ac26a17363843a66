/* SPDX-License-Identifier: GPL-3.0-or-later
 * rng: the inline draws give exactly GSL's mt19937 numbers (gsl_rng_uniform, gsl_rng_uniform_int)
 * from the same seed, across many refills of the state, for small and large n, and after a state
 * saved from one generator is loaded into another. */
#include <gsl/gsl_rng.h>
#include <string.h>

#include "harness.h"
#include "rng.h"

static void same_numbers_as_gsl(void)
{
    const uint64_t seeds[] = {1, 42, 0x123456789abcull, 0};
    for (size_t s = 0; s < sizeof seeds / sizeof seeds[0]; s++) {
        ts_rng *r = ts_rng_create(seeds[s]);
        gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
        CHECK(r != NULL && g != NULL);
        if (!r || !g) return;
        gsl_rng_set(g, (unsigned long)(seeds[s] ^ (seeds[s] >> 32)));
        const uint32_t ns[] = {1, 2, 3, 7, 13500, 4502, 65536, 100003, 0x7fffffffu, 0x80000001u, 0xfffffffeu};
        long bad_u = 0, bad_i = 0;
        for (long k = 0; k < 400000; k++) { /* about 640 refills per seed */
            double a = ts_rng_uniform(r), b = gsl_rng_uniform(g);
            bad_u += a != b;
            uint32_t n = ns[k % (long)(sizeof ns / sizeof ns[0])];
            uint32_t x = ts_rng_uniform_int(r, n);
            unsigned long y = gsl_rng_uniform_int(g, n);
            bad_i += x != y || x >= n;
        }
        CHECK_MSG(bad_u == 0, "seed %llu: %ld uniforms differ", (unsigned long long)seeds[s], bad_u);
        CHECK_MSG(bad_i == 0, "seed %llu: %ld integers differ", (unsigned long long)seeds[s], bad_i);
        gsl_rng_free(g);
        ts_rng_destroy(r);
    }
}

static void state_round_trip(void)
{
    ts_rng *a = ts_rng_create(7), *b = ts_rng_create(8);
    CHECK(a && b);
    if (!a || !b) return;
    for (int k = 0; k < 1000; k++) ts_rng_uniform(a);
    CHECK(ts_rng_state_size(a) == sizeof(ts_mt_state));
    CHECK(strcmp(ts_rng_name(a), "mt19937") == 0);
    CHECK(ts_rng_set_state(b, ts_rng_state(a), ts_rng_state_size(a)) == 0);
    CHECK(ts_rng_set_state(b, ts_rng_state(a), ts_rng_state_size(a) - 1) == -1);
    int diff = 0;
    for (int k = 0; k < 5000; k++) diff += ts_rng_uniform_int(a, 1000) != ts_rng_uniform_int(b, 1000);
    CHECK(diff == 0);
    ts_rng_destroy(a);
    ts_rng_destroy(b);
}

/* ts_rng_peek(d) is the word the d-th next draw returns, inside the block and across a refill (the
 * generator starts with an exhausted block, so the first peeks are all from the recurrence), and it
 * declines exactly beyond the 227 words of the next block it can compute. */
static void peek_is_the_future(void)
{
    ts_rng *r = ts_rng_create(3), *t = ts_rng_create(3);
    CHECK(r && t);
    if (!r || !t) return;
    long bad = 0, declined = 0, out_of_range = 0;
    for (int k = 0; k < 3000; k++) { /* about five blocks, every offset of mti */
        const int d = (k * 7) % 480;
        uint32_t w = 0;
        const int room = TS_MT_N - r->s->mti + (TS_MT_N - TS_MT_M);
        if (ts_rng_peek(r, d, &w)) {
            CHECK(ts_rng_set_state(t, ts_rng_state(r), ts_rng_state_size(r)) == 0);
            for (int j = 0; j < d; j++) ts_rng_word(t);
            bad += ts_rng_word(t) != w;
            out_of_range += d >= room; /* it answered beyond what it can know */
        } else {
            declined++;
            out_of_range += d < room; /* it declined what it can know */
        }
        ts_rng_word(r);
    }
    CHECK_MSG(bad == 0, "%ld peeked words differ from the draws", bad);
    CHECK_MSG(out_of_range == 0, "%ld peeks answered or declined against their range", out_of_range);
    CHECK(declined > 0);
    ts_rng_destroy(r);
    ts_rng_destroy(t);
}

TEST_MAIN("rng", same_numbers_as_gsl, state_round_trip, peek_is_the_future)
