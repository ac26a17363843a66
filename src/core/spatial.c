/* SPDX-License-Identifier: GPL-3.0-or-later
 * spatial: neighbour lists over a hashed cell list of reference positions (spatial.h). Cells have edge
 * h = r0 + skin, so every point within h of a point lies in the 27 cells around it. Hash collisions only
 * add candidates, never hide one, so every test stays exact wherever the vesicle wanders.
 *
 * Hash layout: a cell (ix, iy, iz) goes to bucket (H(iy, iz) + ix) & mask, so the three cells ix-1, ix,
 * ix+1 of a row are adjacent in the head table and a query hashes 9 rows instead of 27 cells.
 * Why lists (docs/performance.md): the 27-cell walk costs ~20 data-dependent branches per query, most
 * of them mispredicted; a list of the ~8 vertices within r0 + skin is scanned without a branch. */
#include "spatial.h"
#include "target.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Skin of the lists: at least this, and at least 4 reach so that a reset leaves room for trial moves.
 * Larger means longer lists and more candidates per reset, smaller means more resets. */
#define TS_SPATIAL_SKIN 1.0

/* Row hash of (iy, iz): the 64-bit finaliser of MurmurHash3 on the pair. A weak hash here (a plain
 * multiply-xor) tripled the candidates a query walks, through rows landing on overlapping ranges. */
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

/* Visit every vertex j whose reference position is in the 27 cells around p; BODY may break out of
 * the bucket it is in, or return. */
#define FOR_CELLS_AROUND(s, p, j, BODY)                                                                    \
    do {                                                                                                   \
        const int64_t cx_ = cell_coord((p)[0], (s)->inv_h), cy_ = cell_coord((p)[1], (s)->inv_h),         \
                      cz_ = cell_coord((p)[2], (s)->inv_h);                                                \
        const uint32_t bx_ = (uint32_t)(cx_ - 1);                                                          \
        for (int64_t iy_ = cy_ - 1; iy_ <= cy_ + 1; iy_++)                                                 \
            for (int64_t iz_ = cz_ - 1; iz_ <= cz_ + 1; iz_++) {                                           \
                const uint32_t b_ = hash_row(iy_, iz_) + bx_;                                              \
                for (uint32_t k_ = 0; k_ < 3; k_++)                                                        \
                    for (int32_t j = (s)->head[(b_ + k_) & (s)->mask]; j >= 0; j = (s)->next[j]) BODY      \
            }                                                                                              \
    } while (0)

static inline double dist2(const double *a, const double *p)
{
    double dx = a[0] - p[0], dy = a[1] - p[1], dz = a[2] - p[2];
    return dx * dx + dy * dy + dz * dz;
}

/* Put k on j's list unless it is there (or the list has run out of room). */
static void list_add(ts_spatial *s, int32_t j, int32_t k)
{
    int32_t *l = s->list[j];
    const int32_t n = l[0];
    if (n < 0) return;
    for (int32_t q = 1; q <= n; q++)
        if (l[q] == k) return;
    if (n < TS_SPATIAL_LIST_CAP) l[0] = n + 1, l[n + 1] = k;
    else l[0] = -1;
}

/* i's list from scratch, from the reference positions; with symmetric, also put i on the list of every
 * vertex found (needed when only y_i changed). */
static void list_rebuild(ts_spatial *s, int32_t i, bool symmetric)
{
    int32_t *l = s->list[i];
    int32_t n = 0;
    bool full = false;
    const double *yi = s->y[i];
    FOR_CELLS_AROUND(s, yi, j, {
        if (j != i && dist2(s->y[j], yi) <= s->list_r2) {
            if (n < TS_SPATIAL_LIST_CAP) l[++n] = j;
            else full = true;
            if (symmetric) list_add(s, j, i);
        }
    });
    l[0] = full ? -1 : n;
}

int ts_spatial_build(ts_spatial *s, const double (*x)[3], int32_t nv, double r0, double reach)
{
    uint32_t size = 1024;
    while (size < 2u * (uint32_t)nv) size <<= 1;
    if (s->head && s->nv == nv && s->mask == size - 1) {
        /* reuse the arrays */
    } else {
        uint64_t resets = s->resets;
        ts_spatial_free(s);
        s->resets = resets;
        s->head = malloc(sizeof(int32_t) * size);
        s->next = malloc(sizeof(int32_t) * (size_t)nv);
        s->prev = malloc(sizeof(int32_t) * (size_t)nv);
        s->bucket = malloc(sizeof(uint32_t) * (size_t)nv);
        s->y = malloc(sizeof *s->y * (size_t)nv);
        s->list = malloc(sizeof *s->list * (size_t)nv);
        if (!s->head || !s->next || !s->prev || !s->bucket || !s->y || !s->list) {
            ts_spatial_free(s);
            return -1;
        }
    }
    s->nv = nv;
    s->mask = size - 1;
    s->r0 = r0;
    if (!(reach >= 0)) reach = 0;
    s->skin = TS_SPATIAL_SKIN > 4.0 * reach ? TS_SPATIAL_SKIN : 4.0 * reach;
    s->h = r0 + s->skin;
    s->inv_h = 1.0 / s->h;
    /* the margin covers rounding in the triangle-inequality argument (spatial.h) */
    s->list_r2 = s->h * s->h * (1.0 + 1e-9);
    s->delta2 = 0.25 * s->skin * s->skin;
    s->reset2 = (0.5 * s->skin - reach) * (0.5 * s->skin - reach);
    memcpy(s->y, x, sizeof *s->y * (size_t)nv);
    for (uint32_t b = 0; b < size; b++) s->head[b] = -1;
    /* insert in reverse so each bucket lists vertices in increasing index order */
    for (int32_t i = nv - 1; i >= 0; i--) link(s, i, ts_spatial_bucket_of(s, s->y[i]));
    for (int32_t i = 0; i < nv; i++) list_rebuild(s, i, false);
    return 0;
}

void ts_spatial_free(ts_spatial *s)
{
    if (!s) return;
    free(s->head);
    free(s->next);
    free(s->prev);
    free(s->bucket);
    free(s->y);
    free(s->list);
    memset(s, 0, sizeof *s);
}

TS_HOT bool ts_spatial_any_within(const ts_spatial *s, const double (*x)[3], const double p[3], int32_t self,
                           double d2)
{
    if (self >= 0 && self < s->nv && d2 <= s->r0 * s->r0 && s->list[self][0] >= 0 &&
        dist2(s->y[self], p) <= s->delta2) {
        /* every vertex within r0 of p is on self's list: scan it without branching on the data */
        const int32_t *l = s->list[self];
        const int32_t n = l[0];
        int hit = 0;
        for (int32_t q = 1; q <= n; q++) hit |= dist2(x[l[q]], p) <= d2;
        return hit;
    }
    /* a vertex within r0 of p has its reference position within r0 + skin/2 < h of p */
    FOR_CELLS_AROUND(s, p, j, {
        if (j != self && dist2(x[j], p) <= d2) return true;
    });
    return false;
}

void ts_spatial_update(ts_spatial *s, const double (*x)[3], int32_t i)
{
    if (dist2(x[i], s->y[i]) <= s->reset2) return;
    /* reset the reference position: rehash, rebuild i's list, and put i on its new neighbours' lists
     * (stale entries elsewhere are harmless: lists may hold more than they must) */
    memcpy(s->y[i], x[i], sizeof s->y[i]);
    uint32_t b = ts_spatial_bucket_of(s, s->y[i]);
    if (b != s->bucket[i]) {
        unlink_vertex(s, i);
        link(s, i, b);
    }
    list_rebuild(s, i, true);
    s->resets++;
}
