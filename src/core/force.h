/* SPDX-License-Identifier: GPL-3.0-or-later
 * force: internal declarations of the active-force models (force.c; reference-model.md §8,
 * docs/physics-forces.md). The force direction itself, ts_energy_force_direction, is declared in
 * energy.h. This header adds the scratch workspace of the Vicsek search, which the vesicle owns, and a
 * hook that exposes the search to tests. */
#ifndef TS_CORE_FORCE_H
#define TS_CORE_FORCE_H

#include <stdbool.h>
#include <stdint.h>

#include "vesicle.h"

/* Below this length the Vicsek sum S = n_i + s sum_j w_j n_j counts as zero and the force direction falls
 * back to the vertex normal n_i (FIX of reference-model.md §8.5: no NaN direction). */
#define TS_VICSEK_MIN_NORM 1e-12

/* Scratch of the breadth-first search of models 16/17: a queue of nv entries and a visited mark per
 * vertex, stamped with an epoch that advances every search, so no array is cleared per call. Created by
 * ts_vesicle_alloc, destroyed by ts_vesicle_free. One search at a time per vesicle (not thread-safe). */
struct ts_force_ws {
    int32_t nv;
    uint32_t epoch;
    uint32_t *mark;  /* mark[j] == epoch: j visited in the current search */
    int32_t *queue;  /* visited vertices in breadth-first order (the start vertex excluded) */
};

/* NULL on allocation failure or nv < 1. */
ts_force_ws *ts_force_ws_create(int32_t nv);
void ts_force_ws_destroy(ts_force_ws *ws);

/* True if force model 16/17 alignment applies to vertex i: its species uses model 16 or 17, the vertex has
 * the vicsek bit and |vicsek_strength|, |vicsek_radius| of its species exceed 1e-15. (The active bit and
 * f are not looked at.) */
bool ts_force_vicsek_applies(const ts_vesicle *v, int32_t i);

/* Test hook: run the Vicsek search of vertex i with the parameters of its species (whether or not the
 * model applies: only the vicsek bit of the neighbours and vicsek_radius are used). Writes the visited
 * vertices, start vertex excluded, in breadth-first order to out[] and their hop distances to hops[]
 * (either may be NULL; each needs room for nv - 1 entries) and returns their number. If sum is not NULL
 * it receives sum_j w_j n_j with the weights of the species' model (1/hops for 17, else 1). */
int32_t ts_force_vicsek_cluster(const ts_vesicle *v, int32_t i, int32_t *out, int32_t *hops, double sum[3]);

#endif
