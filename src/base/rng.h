/* SPDX-License-Identifier: GPL-3.0-or-later
 * rng: the one random-number generator of a run (GSL mt19937), passed explicitly.
 * No other file includes gsl_rng.h; its state can be saved and restored byte for byte.
 *
 * The draws are inline: GSL owns and seeds the state, and the functions below step it with the
 * MT19937 recurrence and tempering (Matsumoto & Nishimura 1998) and map words to numbers as GSL's
 * gsl_rng_uniform and gsl_rng_uniform_int do, so a run draws exactly the numbers GSL would give
 * (tests/unit/test_rng.c compares millions of draws) without two indirect calls per number. The
 * state layout is that of GSL's mt19937 (624 words and an index); ts_rng_create checks its size. */
#ifndef TS_BASE_RNG_H
#define TS_BASE_RNG_H

#include <stddef.h>
#include <stdint.h>

#define TS_MT_N 624
#define TS_MT_M 397

/* GSL's mt19937 state (words are unsigned long, each below 2^32). */
typedef struct ts_mt_state {
    unsigned long mt[TS_MT_N];
    int mti;
} ts_mt_state;

typedef struct ts_rng {
    ts_mt_state *s; /* points into the GSL generator's state */
    void *g;        /* the gsl_rng */
} ts_rng;

/* Create a generator seeded with seed (a seed of 0 is passed to GSL as is). NULL on allocation failure. */
ts_rng *ts_rng_create(uint64_t seed);
void ts_rng_destroy(ts_rng *r);

/* Regenerate the 624 words (called when all have been used). */
void ts_rng_refill(ts_mt_state *s);

/* The next 32-bit word. */
static inline uint32_t ts_rng_word(ts_rng *r)
{
    ts_mt_state *s = r->s;
    if (s->mti >= TS_MT_N) ts_rng_refill(s);
    uint32_t k = (uint32_t)s->mt[s->mti++];
    k ^= k >> 11;
    k ^= (k << 7) & 0x9d2c5680u;
    k ^= (k << 15) & 0xefc60000u;
    k ^= k >> 18;
    return k;
}

/* Uniform in [0, 1): word / 2^32, as gsl_rng_uniform. */
static inline double ts_rng_uniform(ts_rng *r) { return ts_rng_word(r) / 4294967296.0; }

/* Uniform integer in [0, n), 1 <= n <= 2^32 - 1: as gsl_rng_uniform_int, the word divided by
 * floor((2^32 - 1) / n), drawing again while the quotient is n or more. */
static inline uint32_t ts_rng_uniform_int(ts_rng *r, uint32_t n)
{
    const uint32_t scale = 0xffffffffu / n;
    uint32_t k;
    do k = ts_rng_word(r) / scale;
    while (k >= n);
    return k;
}

/* Raw state for checkpoints: name is the GSL generator name; state/size its bytes. */
const char *ts_rng_name(const ts_rng *r);
size_t ts_rng_state_size(const ts_rng *r);
const void *ts_rng_state(const ts_rng *r);
/* Overwrite the state from bytes of ts_rng_state_size(); returns 0 on success, -1 on size mismatch. */
int ts_rng_set_state(ts_rng *r, const void *state, size_t size);

#endif
