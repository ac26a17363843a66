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
    uint32_t out[TS_MT_N]; /* the block's output words, tempered all at once (vector code) when the block
                            * is made: out[k] = ts_mt_temper(s->mt[k]) for k >= s->mti; derived from the
                            * state, not part of it */
} ts_rng;

/* Create a generator seeded with seed (a seed of 0 is passed to GSL as is). NULL on allocation failure. */
ts_rng *ts_rng_create(uint64_t seed);
void ts_rng_destroy(ts_rng *r);

/* Regenerate the 624 words and their output words (called when all have been used). */
void ts_rng_refill(ts_rng *r);

/* MT19937's tempering of a state word into an output word. */
static inline uint32_t ts_mt_temper(unsigned long w)
{
    uint32_t k = (uint32_t)w;
    k ^= k >> 11;
    k ^= (k << 7) & 0x9d2c5680u;
    k ^= (k << 15) & 0xefc60000u;
    k ^= k >> 18;
    return k;
}

/* MT19937's recurrence: y is the top bit of word a and the low 31 bits of word b; the new word is
 * m ^ (y >> 1), xored with the twist constant when y is odd (branch-free, so loops of it vectorise). */
static inline unsigned long ts_mt_twist(unsigned long a, unsigned long b, unsigned long m)
{
    unsigned long y = (a & 0x80000000ul) | (b & 0x7ffffffful);
    return m ^ (y >> 1) ^ (-(y & 1ul) & 0x9908b0dful);
}

/* The next 32-bit word. */
static inline uint32_t ts_rng_word(ts_rng *r)
{
    ts_mt_state *s = r->s;
    if (s->mti >= TS_MT_N) ts_rng_refill(r);
    return r->out[s->mti++];
}

/* The word that the d-th next call of ts_rng_word will return (d = 0: the next one), without drawing
 * anything: from the state while it lies in the current block of 624 words, and from the recurrence
 * for the first TS_MT_N - TS_MT_M words of the next block. Returns 0 and leaves *w alone when d lies
 * farther (at most 227 words past the end of the block). A look-ahead for prefetching (moves.c):
 * nothing depends on it. */
static inline int ts_rng_peek(const ts_rng *r, int d, uint32_t *w)
{
    const ts_mt_state *s = r->s;
    int p = s->mti + d;
    if (p < TS_MT_N) {
        *w = r->out[p];
        return 1;
    }
    p -= TS_MT_N;
    if (p >= TS_MT_N - TS_MT_M) return 0;
    *w = ts_mt_temper(ts_mt_twist(s->mt[p], s->mt[p + 1], s->mt[p + TS_MT_M]));
    return 1;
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
