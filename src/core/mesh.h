/* SPDX-License-Identifier: GPL-3.0-or-later
 * mesh: positions and topology of a closed triangulated surface, by index.
 * Owns the neighbour rings, the triangle stars aligned with them, bonds and triangles, and the validator.
 * Knows nothing about energy, parameters or files. */
#ifndef TS_CORE_MESH_H
#define TS_CORE_MESH_H

#include <stdint.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* Valence ceiling: a flip that would give a vertex more neighbours is rejected, so rows are fixed-size.
 * The floor is 4 (reference-model.md §6.2, step 10). */
#define TS_MAX_VALENCE 10
#define TS_MIN_VALENCE 4

/* Initial edge length of the bipyramid (reference DEF_A0). */
#define TS_BIPYRAMID_EDGE 1.2

/* Orientation conventions (reference-model.md §2.2):
 *  - ring[v][0..nn[v]-1] is cyclic; (x[ring[j]] - x[v]) x (x[ring[j+1]] - x[v]) points INTO the vesicle;
 *  - star[v][j] is the triangle (v, ring[v][j], ring[v][j+1]) (j+1 taken cyclically);
 *  - tri[t] = (a, b, c) with (x[b] - x[a]) x (x[c] - x[a]) pointing into the vesicle;
 *  - bond[b] = (lower index at creation, other end); after flips the ends are arbitrary. */
typedef struct ts_mesh {
    int32_t nv, nb, nt;
    double (*x)[3];
    int32_t *nn;
    int32_t (*ring)[TS_MAX_VALENCE];
    int32_t (*star)[TS_MAX_VALENCE];
    int32_t (*bond)[2];
    int32_t (*tri)[3];
} ts_mesh;

/* Allocate arrays for nv vertices (nb = 3(nv-2), nt = 2(nv-2)); contents zeroed. 0 on success, -1 on OOM. */
int ts_mesh_alloc(ts_mesh *m, int32_t nv);
void ts_mesh_free(ts_mesh *m);

/* Build the subdivided pentagonal bipyramid of reference-model.md §1.1 (edge 1.2). 0 on success. */
int ts_mesh_bipyramid(ts_mesh *m, int nshell);

/* Rebuild rings and stars from the triangle list (used by restores); bonds are kept if consistent,
 * otherwise rebuilt. 0 on success, -1 if the triangles do not form a closed oriented manifold. */
int ts_mesh_topology_from_triangles(ts_mesh *m);

/* Position of u in the ring of v, or -1. Inline and branch-free: the moves call it several times per
 * attempt with an unpredictable answer, and a mispredicted early exit costs more than comparing the
 * whole fixed-size row (entries past nn[v] are masked off). */
static inline int ts_mesh_ring_index(const ts_mesh *m, int32_t v, int32_t u)
{
    const int32_t *r = m->ring[v];
    unsigned mask;
#if defined(__SSE2__) && TS_MAX_VALENCE == 10
    /* entries 0-3, 4-7 and 6-9 (overlapping, all inside the row) */
    const __m128i key = _mm_set1_epi32(u);
    const unsigned m0 = (unsigned)_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(_mm_loadu_si128((const __m128i *)r), key)));
    const unsigned m1 = (unsigned)_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(_mm_loadu_si128((const __m128i *)(r + 4)), key)));
    const unsigned m2 = (unsigned)_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(_mm_loadu_si128((const __m128i *)(r + 6)), key)));
    mask = m0 | m1 << 4 | m2 << 6;
#else
    mask = 0;
    for (int j = 0; j < TS_MAX_VALENCE; j++) mask |= (unsigned)(r[j] == u) << j;
#endif
    mask &= (1u << m->nn[v]) - 1u;
    if (!mask) return -1;
#if defined(__GNUC__) || defined(__clang__)
    return __builtin_ctz(mask);
#else
    int j = 0;
    while (!(mask & 1u)) mask >>= 1, j++;
    return j;
#endif
}

/* Validator: Euler characteristic 2, ring cyclic order consistent with the triangles, valence within
 * [TS_MIN_VALENCE, TS_MAX_VALENCE], every bond an edge of exactly two triangles, no duplicate bonds,
 * ring symmetry. Returns 0 if valid; otherwise a positive code and a static description in *why. */
int ts_mesh_validate(const ts_mesh *m, const char **why);

#endif
