/* SPDX-License-Identifier: GPL-3.0-or-later
 * clusters: connected components of the CMC vertices by depth-first search over the neighbour rings,
 * with an explicit stack in the caller's workspace (each vertex is pushed at most once). */
#include "clusters.h"

void ts_clusters(const ts_mesh *m, const uint8_t *species, int32_t *ws, ts_cluster_stats *out)
{
    const int32_t nv = m->nv;
    int32_t *label = ws, *stack = ws + nv;
    int32_t ncmc = 0, nclusters = 0, largest = 0;
    double sumsq = 0;
    for (int32_t i = 0; i < nv; i++) label[i] = -1;
    for (int32_t i = 0; i < nv; i++) {
        if (species[i] == 0 || label[i] >= 0) continue;
        /* a new cluster: every CMC reachable from i through CMC */
        const int32_t c = nclusters++;
        int32_t top = 0, size = 0;
        label[i] = c;
        stack[top++] = i;
        while (top > 0) {
            const int32_t u = stack[--top];
            size++;
            for (int32_t j = 0; j < m->nn[u]; j++) {
                const int32_t w = m->ring[u][j];
                if (species[w] != 0 && label[w] < 0) {
                    label[w] = c;
                    stack[top++] = w;
                }
            }
        }
        ncmc += size;
        if (size > largest) largest = size;
        sumsq += (double)size * (double)size;
    }
    out->ncmc = ncmc;
    out->nclusters = nclusters;
    out->largest = largest;
    out->mean = nclusters ? (double)ncmc / (double)nclusters : 0.0;
    out->weight_mean = ncmc ? sumsq / (double)ncmc : 0.0;
}
