/* SPDX-License-Identifier: GPL-3.0-or-later
 * spatial: hashed cell list. Cells have edge h >= the exclusion distance, so every vertex within that
 * distance of a point lies in the 27 cells around it. Hash collisions only add candidates, never hide
 * one, so the test stays exact wherever the vesicle wanders. */
#include "spatial.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static inline uint32_t hash_cell(int64_t ix, int64_t iy, int64_t iz, uint32_t mask)
{
    uint64_t h = (uint64_t)ix * 0x9E3779B185EBCA87ull ^ (uint64_t)iy * 0xC2B2AE3D27D4EB4Full ^
                 (uint64_t)iz * 0x165667B19E3779F9ull;
    h ^= h >> 29;
    return (uint32_t)h & mask;
}

static inline int64_t cell_coord(double x, double inv_h) { return (int64_t)floor(x * inv_h); }

uint32_t ts_spatial_bucket_of(const ts_spatial *s, const double p[3])
{
    return hash_cell(cell_coord(p[0], s->inv_h), cell_coord(p[1], s->inv_h), cell_coord(p[2], s->inv_h),
                     s->mask);
}

static void link(ts_spatial *s, int32_t i, uint32_t b)
{
    s->bucket[i] = b;
    s->prev[i] = -1;
    s->next[i] = s->head[b];
    if (s->head[b] >= 0) s->prev[s->head[b]] = i;
    s->head[b] = i;
}

static void unlink_vertex(ts_spatial *s, int32_t i)
{
    uint32_t b = s->bucket[i];
    if (s->prev[i] >= 0) s->next[s->prev[i]] = s->next[i];
    else s->head[b] = s->next[i];
    if (s->next[i] >= 0) s->prev[s->next[i]] = s->prev[i];
}

int ts_spatial_build(ts_spatial *s, const double (*x)[3], int32_t nv, double h)
{
    uint32_t size = 1024;
    while (size < 2u * (uint32_t)nv) size <<= 1;
    if (s->head && s->nv == nv && s->mask == size - 1) {
        /* reuse the arrays */
    } else {
        ts_spatial_free(s);
        s->head = malloc(sizeof(int32_t) * size);
        s->next = malloc(sizeof(int32_t) * (size_t)nv);
        s->prev = malloc(sizeof(int32_t) * (size_t)nv);
        s->bucket = malloc(sizeof(uint32_t) * (size_t)nv);
        if (!s->head || !s->next || !s->prev || !s->bucket) {
            ts_spatial_free(s);
            return -1;
        }
    }
    s->nv = nv;
    s->mask = size - 1;
    s->h = h;
    s->inv_h = 1.0 / h;
    for (uint32_t b = 0; b < size; b++) s->head[b] = -1;
    /* insert in reverse so each bucket lists vertices in increasing index order */
    for (int32_t i = nv - 1; i >= 0; i--) link(s, i, ts_spatial_bucket_of(s, x[i]));
    return 0;
}

void ts_spatial_free(ts_spatial *s)
{
    if (!s) return;
    free(s->head);
    free(s->next);
    free(s->prev);
    free(s->bucket);
    memset(s, 0, sizeof *s);
}

bool ts_spatial_any_within(const ts_spatial *s, const double (*x)[3], const double p[3], int32_t self,
                           double d2)
{
    int64_t cx = cell_coord(p[0], s->inv_h), cy = cell_coord(p[1], s->inv_h), cz = cell_coord(p[2], s->inv_h);
    for (int64_t ix = cx - 1; ix <= cx + 1; ix++)
        for (int64_t iy = cy - 1; iy <= cy + 1; iy++)
            for (int64_t iz = cz - 1; iz <= cz + 1; iz++) {
                for (int32_t j = s->head[hash_cell(ix, iy, iz, s->mask)]; j >= 0; j = s->next[j]) {
                    if (j == self) continue;
                    double dx = x[j][0] - p[0], dy = x[j][1] - p[1], dz = x[j][2] - p[2];
                    if (dx * dx + dy * dy + dz * dz <= d2) return true;
                }
            }
    return false;
}

void ts_spatial_update(ts_spatial *s, const double (*x)[3], int32_t i)
{
    uint32_t b = ts_spatial_bucket_of(s, x[i]);
    if (b == s->bucket[i]) return;
    unlink_vertex(s, i);
    link(s, i, b);
}
