/* SPDX-License-Identifier: GPL-3.0-or-later
 * rng: the one random-number generator of a run (GSL mt19937), passed explicitly.
 * No other file includes gsl_rng.h; its state can be saved and restored byte for byte. */
#ifndef TS_BASE_RNG_H
#define TS_BASE_RNG_H

#include <stddef.h>
#include <stdint.h>

typedef struct ts_rng ts_rng;

/* Create a generator seeded with seed (a seed of 0 is passed to GSL as is). NULL on allocation failure. */
ts_rng *ts_rng_create(uint64_t seed);
void ts_rng_destroy(ts_rng *r);

/* Uniform in [0, 1). */
double ts_rng_uniform(ts_rng *r);
/* Uniform integer in [0, n), n >= 1. */
uint32_t ts_rng_uniform_int(ts_rng *r, uint32_t n);

/* Raw state for checkpoints: name is the GSL generator name; state/size its bytes. */
const char *ts_rng_name(const ts_rng *r);
size_t ts_rng_state_size(const ts_rng *r);
const void *ts_rng_state(const ts_rng *r);
/* Overwrite the state from bytes of ts_rng_state_size(); returns 0 on success, -1 on size mismatch. */
int ts_rng_set_state(ts_rng *r, const void *state, size_t size);

#endif
