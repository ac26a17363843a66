/* SPDX-License-Identifier: GPL-3.0-or-later
 * clusters: CMC clusters, the connected components of the CMC vertices (every species other than the
 * bare membrane, species 0) through mesh bonds (reference-model.md §11.1, with membership by species
 * instead of |c0| > 0, FIX D22: convex and concave CMC, and the several CMC kinds of a tape, join the
 * same cluster when they are neighbours). Allocation-free; never prints. */
#ifndef TS_CORE_CLUSTERS_H
#define TS_CORE_CLUSTERS_H

#include <stdint.h>

#include "mesh.h"

typedef struct ts_cluster_stats {
    int32_t ncmc;      /* CMC vertices (species != 0) */
    int32_t nclusters; /* connected components among them, single vertices included */
    int32_t largest;   /* CMC in the largest cluster (0 without CMC) */
    double mean;       /* the paper's mean cluster size <N> = sum_i N_i / sum_i 1 = ncmc / nclusters
                        * (number average over clusters, single-vertex clusters included; 0 without CMC) */
    double weight_mean;/* size-weighted mean sum_i N_i^2 / sum_i N_i: the mean size of the cluster that a
                        * CMC picked at random belongs to (0 without CMC) */
} ts_cluster_stats;

/* int32_t entries of the workspace that ts_clusters needs for a mesh of nv vertices. */
static inline int64_t ts_clusters_workspace_len(int32_t nv) { return 2 * (int64_t)nv; }

/* Cluster statistics of the CMC vertices of mesh m, species[i] being vertex i's species (0: bare).
 * Adjacency is the neighbour rings m->ring / m->nn (the mesh bonds). ws holds
 * ts_clusters_workspace_len(m->nv) int32_t; on return ws[i] (i < nv) is the cluster index of vertex i
 * (0 .. nclusters-1, numbered in the order of their lowest vertex index) or -1 for a bare vertex; the
 * rest of ws is scratch. */
void ts_clusters(const ts_mesh *m, const uint8_t *species, int32_t *ws, ts_cluster_stats *out);

#endif
