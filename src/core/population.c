/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "population.h"

#include <math.h>
#include <stdlib.h>

#include "energy.h"
#include "rng.h"

int32_t ts_population_count(const ts_vesicle *v, int s)
{
    int32_t c = 0;
    for (int32_t i = 0; i < v->m.nv; i++) c += v->species[i] == s;
    return c;
}

int32_t ts_population_convert(ts_vesicle *v, int from, int to, double fraction, ts_rng *rng)
{
    if (from < 0 || to < 0 || from >= v->p.nspecies || to >= v->p.nspecies || from == to || !(fraction >= 0) ||
        fraction > 1)
        return -1;
    int32_t n = ts_population_count(v, from);
    int32_t k = (int32_t)floor(fraction * n + 0.5);
    if (k == 0) return 0;
    int32_t *idx = malloc(sizeof(int32_t) * (size_t)n);
    if (!idx) return -1;
    int32_t c = 0;
    for (int32_t i = 0; i < v->m.nv; i++)
        if (v->species[i] == from) idx[c++] = i;
    for (int32_t j = 0; j < k; j++) {
        int32_t r = j + (int32_t)ts_rng_uniform_int(rng, (uint32_t)(n - j));
        int32_t t = idx[j];
        idx[j] = idx[r];
        idx[r] = t;
        ts_vesicle_set_species(v, idx[j], to);
    }
    for (int32_t j = 0; j < k; j++) {
        double d[3] = {0, 0, 0};
        int32_t i = idx[j];
        if (ts_energy_force_direction(v, i, d)) {
            v->fdir[i][0] = d[0];
            v->fdir[i][1] = d[1];
            v->fdir[i][2] = d[2];
        } else {
            v->fdir[i][0] = v->fdir[i][1] = v->fdir[i][2] = 0;
        }
    }
    free(idx);
    if (ts_vesicle_refresh(v) != 0) return -1;
    return k;
}
