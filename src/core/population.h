/* SPDX-License-Identifier: GPL-3.0-or-later
 * population: changes of the species of vertices during a run (the paper's Fig. 8 protocol). */
#ifndef TS_CORE_POPULATION_H
#define TS_CORE_POPULATION_H

#include "vesicle.h"

/* Convert round(fraction * count(from)) vertices of species from, chosen uniformly at random with rng
 * (a partial Fisher-Yates shuffle over the from-vertices in index order), into species to; set their
 * force directions and refresh all caches. Returns the number converted, or -1 on bad arguments or
 * out of memory (the vesicle is then unchanged). */
int32_t ts_population_convert(ts_vesicle *v, int from, int to, double fraction, ts_rng *rng);

/* Number of vertices of species s. */
int32_t ts_population_count(const ts_vesicle *v, int s);

#endif
