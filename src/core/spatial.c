/* SPDX-License-Identifier: GPL-3.0-or-later
 * spatial: hashed cell list. Cells have edge h >= the exclusion distance, so every vertex within that
 * distance of a point lies in the 27 cells around it. Hash collisions only add candidates, never hide
 * one, so the test stays exact wherever the vesicle wanders.
 *
 * Layout for speed (docs/performance.md): a cell (ix, iy, iz) goes to bucket (H(iy, iz) + ix) & mask,
 * so the three cells ix-1, ix, ix+1 of a row are adjacent in the head table; a query hashes 9 rows
 * instead of 27 cells and skips a row with one test when its three buckets are empty. Which buckets
 * hold which vertices never changes the answer of ts_spatial_any_within, only its cost. */
#include "spatial.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Row hash of (iy, iz): the 64-bit finaliser of MurmurHash3 on the packed pair. A weak hash here
 * (a plain multiply-xor) tripled the candidates a query walks, through rows landing on overlapping
 * bucket ranges. */
static inline uint32_t hash_row(int64_t iy, int64_t iz)
{
    uint64_t h = (uint64_t)iy * 0x9E3779B97F4A7C15ull + (uint64_t)iz;
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ull;
    h ^= h >> 33;
    return (uint32_t)h;
}

/* floor(x / h) as an integer. Coordinates are clamped to +-2^52 cells first so the conversion is
 * always defined; clamping is monotone and 1-Lipschitz, so neighbouring cells stay neighbours and the
 * test stays exact even there. */
static inline int64_t cell_coord(double x, double inv_h)
{
    double c = x * inv_h;
    const double lim = 4503599627370496.0; /* 2^52 */
    if (!(c > -lim)) c = -lim; /* also catches NaN */
    if (c > lim) c = lim;
    int64_t t = (int64_t)c; /* truncation toward zero */
    return t - ((double)t > c);
}

uint32_t ts_spatial_bucket_of(const ts_spatial *s, const double p[3])
{
    int64_t ix = cell_coord(p[0], s->inv_h), iy = cell_coord(p[1], s->inv_h), iz = cell_coord(p[2], s->inv_h);
    return (hash_row(iy, iz) + (uint32_t)ix) & s->mask;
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
    /* at least 4 buckets per vertex: about 12 candidates per query instead of 16 with 2 (27 cells
     * around a membrane point hold about 9 vertices) */
    uint32_t size = 1024;
    while (size < 4u * (uint32_t)nv) size <<= 1;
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

static inline bool chain_within(const ts_spatial *s, const double (*x)[3], const double p[3], int32_t self,
                                double d2, int32_t j)
{
    for (; j >= 0; j = s->next[j]) {
        if (j == self) continue;
        double dx = x[j][0] - p[0], dy = x[j][1] - p[1], dz = x[j][2] - p[2];
        if (dx * dx + dy * dy + dz * dz <= d2) return true;
    }
    return false;
}

bool ts_spatial_any_within(const ts_spatial *s, const double (*x)[3], const double p[3], int32_t self,
                           double d2)
{
    const int64_t cx = cell_coord(p[0], s->inv_h), cy = cell_coord(p[1], s->inv_h),
                  cz = cell_coord(p[2], s->inv_h);
    const uint32_t mask = s->mask, bx = (uint32_t)(cx - 1);
    const int32_t *head = s->head;
    for (int64_t iy = cy - 1; iy <= cy + 1; iy++)
        for (int64_t iz = cz - 1; iz <= cz + 1; iz++) {
            uint32_t b = (hash_row(iy, iz) + bx) & mask;
            int32_t h0, h1, h2;
            if (b + 2 <= mask) {
                h0 = head[b];
                h1 = head[b + 1];
                h2 = head[b + 2];
            } else {
                h0 = head[b];
                h1 = head[(b + 1) & mask];
                h2 = head[(b + 2) & mask];
            }
            /* heads are -1 (all bits set) when empty */
            if ((h0 & h1 & h2) == -1) continue;
            if (chain_within(s, x, p, self, d2, h0) || chain_within(s, x, p, self, d2, h1) ||
                chain_within(s, x, p, self, d2, h2))
                return true;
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
