/* SPDX-License-Identifier: GPL-3.0-or-later
 * moves: the vertex move and the bond flip: propose, check, evaluate the local energy change, accept or
 * restore. Counts outcomes in v->count. Allocates nothing. */
#ifndef TS_CORE_MOVES_H
#define TS_CORE_MOVES_H

#include <math.h>

#include "rng.h"
#include "vesicle.h"

/* Outcome details of the last move, for tests. */
typedef struct ts_move_info {
    double dE;        /* energy change including active work (what Metropolis saw) */
    double work;      /* f g (e . dx) of the move (0 for flips) */
    double dx[3];
} ts_move_info;

/* The vertex move's proposal (reference §5.1): radius uniform in [0, stepsize], isotropic direction.
 * The direction by Marsaglia's method (Ann. Math. Stat. 43, 645, 1972) instead of the reference's
 * angles: a point (u1, u2) uniform in the unit disc, s = u1^2 + u2^2, gives the unit vector
 * (2 u1 sqrt(1 - s), 2 u2 sqrt(1 - s), 1 - 2 s), uniform on the sphere, without sin and cos. */
static inline void ts_move_proposal(ts_rng *rng, double stepsize, double dx[3])
{
    const double r = stepsize * ts_rng_uniform(rng);
    double u1, u2, s;
    do {
        u1 = 2.0 * ts_rng_uniform(rng) - 1.0;
        u2 = 2.0 * ts_rng_uniform(rng) - 1.0;
        s = u1 * u1 + u2 * u2;
    } while (s >= 1.0);
    const double q = 2.0 * sqrt(1.0 - s);
    dx[0] = r * (u1 * q);
    dx[1] = r * (u2 * q);
    dx[2] = r * (1.0 - 2.0 * s);
}

/* One vertex-move attempt on vertex i with a displacement drawn from rng (ts_move_proposal,
 * reference-model.md §5). */
ts_move_result ts_move_vertex(ts_vesicle *v, int32_t i, ts_rng *rng, ts_move_info *info);

/* The same with a given displacement; u is the uniform for Metropolis (used only if dE > 0; pass a
 * value < 0 to always accept a move that passes the hard checks, > 1 to always reject). */
ts_move_result ts_move_vertex_by(ts_vesicle *v, int32_t i, const double dx[3], double u,
                                 ts_move_info *info);

/* One bond-flip attempt on bond b (reference-model.md §6). */
ts_move_result ts_move_flip(ts_vesicle *v, int32_t b, ts_rng *rng, ts_move_info *info);
/* The same with the uniform u for Metropolis given (as ts_move_vertex_by). */
ts_move_result ts_move_flip_u(ts_vesicle *v, int32_t b, double u, ts_move_info *info);

/* The sweep's vertex moves: one move of every vertex in index order, as ts_move_vertex does it, except
 * that the proposals (ts_move_proposal) of a block of vertices are drawn before the block's moves
 * (moves.c), so the stream of draws is not that of ts_move_vertex called vertex by vertex. With
 * v->look_ahead, it also prefetches the data of the moves ahead; the results are the same either way. */
void ts_move_vertices(ts_vesicle *v, ts_rng *rng);

/* The sweep's flip attempts: `attempts` times a bond drawn uniformly from rng (ts_rng_uniform_int) and
 * ts_move_flip_sweep on it. With v->look_ahead, it also prefetches the data of the attempts ahead
 * (moves.c); the draws and results are the same either way. */
void ts_move_flips(ts_vesicle *v, int32_t attempts, ts_rng *rng);

/* The outcome of a flip of b decided by the cached cheap tests alone (v->bflip: valence, then the new
 * bond's length): TS_REJ_VALENCE, TS_REJ_BOND_LENGTH, or TS_MOVE_ACCEPTED if the attempt goes on. */
static inline ts_move_result ts_move_flip_cached(const ts_vesicle *v, int32_t b)
{
    const uint8_t st = v->bflip[b];
    if (st & TS_FLIP_UNDEFINED) return TS_MOVE_ACCEPTED;
    if (st & TS_FLIP_VALENCE) return TS_REJ_VALENCE;
    if (st & TS_FLIP_FAR) return TS_REJ_BOND_LENGTH;
    return TS_MOVE_ACCEPTED;
}

/* ts_move_flip for the sweep: the ~95% of attempts that the cached tests reject are counted here,
 * inline, without a call; the rest go to ts_move_flip. Same outcomes and counts. */
static inline void ts_move_flip_sweep(ts_vesicle *v, int32_t b, ts_rng *rng)
{
    const ts_move_result r = ts_move_flip_cached(v, b);
    if (r == TS_MOVE_ACCEPTED) {
        ts_move_flip(v, b, rng, NULL);
        return;
    }
    v->count.flip_attempts++;
    v->count.flip_result[r]++;
}

#endif
