/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "rng.h"
#include "target.h"

#include <gsl/gsl_rng.h>
#include <stdlib.h>
#include <string.h>

/* The output words of the whole current block, from the state (after a refill, seeding or a restore). */
static inline void temper_block(ts_rng *r)
{
    for (int k = 0; k < TS_MT_N; k++) r->out[k] = ts_mt_temper(r->s->mt[k]);
}

ts_rng *ts_rng_create(uint64_t seed)
{
    /* The inline draws step GSL's state directly; refuse a GSL whose mt19937 state differs. */
    if (gsl_rng_mt19937->size != sizeof(ts_mt_state)) return NULL;
    ts_rng *r = malloc(sizeof *r);
    if (!r) return NULL;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    if (!g) {
        free(r);
        return NULL;
    }
    /* gsl_rng_set takes an unsigned long; fold the high word in so 64-bit seeds stay distinct. */
    gsl_rng_set(g, (unsigned long)(seed ^ (seed >> 32)));
    r->g = g;
    r->s = gsl_rng_state(g);
    temper_block(r);
    return r;
}

void ts_rng_destroy(ts_rng *r)
{
    if (!r) return;
    gsl_rng_free(r->g);
    free(r);
}

/* The loops read words at fixed distances ahead (and, in the second, 227 words behind), so GCC
 * vectorises them; the AVX2 clone does four words at a time. The tempering of the block's words is a
 * loop of its own, vectorised too, so that a draw is a load (docs/performance.md, round 6). */
TS_HOT void ts_rng_refill(ts_rng *r)
{
    ts_mt_state *s = r->s;
    unsigned long *mt = s->mt;
    int k = 0;
    for (; k < TS_MT_N - TS_MT_M; k++) mt[k] = ts_mt_twist(mt[k], mt[k + 1], mt[k + TS_MT_M]);
    for (; k < TS_MT_N - 1; k++) mt[k] = ts_mt_twist(mt[k], mt[k + 1], mt[k + TS_MT_M - TS_MT_N]);
    mt[TS_MT_N - 1] = ts_mt_twist(mt[TS_MT_N - 1], mt[0], mt[TS_MT_M - 1]);
    temper_block(r);
    s->mti = 0;
}

const char *ts_rng_name(const ts_rng *r) { return gsl_rng_name((const gsl_rng *)r->g); }

size_t ts_rng_state_size(const ts_rng *r) { return gsl_rng_size((const gsl_rng *)r->g); }

const void *ts_rng_state(const ts_rng *r) { return r->s; }

int ts_rng_set_state(ts_rng *r, const void *state, size_t size)
{
    if (size != ts_rng_state_size(r)) return -1;
    memcpy(r->s, state, size);
    temper_block(r);
    return 0;
}
