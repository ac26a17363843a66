/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "rng.h"

#include <gsl/gsl_rng.h>
#include <stdlib.h>
#include <string.h>

struct ts_rng {
    gsl_rng *g;
};

ts_rng *ts_rng_create(uint64_t seed)
{
    ts_rng *r = malloc(sizeof *r);
    if (!r) return NULL;
    r->g = gsl_rng_alloc(gsl_rng_mt19937);
    if (!r->g) {
        free(r);
        return NULL;
    }
    /* gsl_rng_set takes an unsigned long; fold the high word in so 64-bit seeds stay distinct. */
    gsl_rng_set(r->g, (unsigned long)(seed ^ (seed >> 32)));
    return r;
}

void ts_rng_destroy(ts_rng *r)
{
    if (!r) return;
    gsl_rng_free(r->g);
    free(r);
}

double ts_rng_uniform(ts_rng *r) { return gsl_rng_uniform(r->g); }

uint32_t ts_rng_uniform_int(ts_rng *r, uint32_t n) { return (uint32_t)gsl_rng_uniform_int(r->g, n); }

const char *ts_rng_name(const ts_rng *r) { return gsl_rng_name(r->g); }

size_t ts_rng_state_size(const ts_rng *r) { return gsl_rng_size(r->g); }

const void *ts_rng_state(const ts_rng *r) { return gsl_rng_state(r->g); }

int ts_rng_set_state(ts_rng *r, const void *state, size_t size)
{
    if (size != gsl_rng_size(r->g)) return -1;
    memcpy(gsl_rng_state(r->g), state, size);
    return 0;
}
