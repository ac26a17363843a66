/* SPDX-License-Identifier: GPL-3.0-or-later
 * proto_slots: a measurement for issue 21, not part of the simulator. How fast could the vertex move's
 * trial evaluation be with another data model? This program runs the bending-only vertex move of the
 * cotangent scheme on a prototype model — one record per star slot, holding the contribution of that
 * triangle to the vertex, and the vertex's star sums in double precision updated by differences (not
 * exact: they drift by rounding, which the simulator's fixed-point sums do not) — and times it against
 * the core's vertex phase on the same state.
 *
 * It first checks that the prototype computes the core's energy change: it replays K proposals through
 * both (the core's ts_move_vertex_by with u = 2, which accepts only downhill moves, so that both commit
 * the same moves), and reports the largest difference in dE. Then it alternates timed rounds: the
 * prototype's own Metropolis sweep over the vertices in index order (bond-length test, evaluation,
 * Metropolis, commit; no self-avoidance, no flips), and the core's ts_move_vertices on its copy (with
 * self-avoidance). Both report ns per attempt and per evaluated attempt (one that passed the bond-length
 * test).
 *
 *   proto_slots [nshell (30)] [rounds (5)] [sweeps per round (200)]
 *
 * Exit status 1 if the energy changes disagree by 1e-8 or more (the ctest case bench.proto_slots): the
 * prototype is an independent implementation of the cotangent bending energy, so this also checks
 * the core's. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "moves.h"
#include "params.h"
#include "rng.h"
#include "sweep.h"
#include "target.h"
#include "vesicle.h"

#define MAXV TS_MAX_VALENCE

/* The contribution of one star triangle to one of its corners: curvature vector h, dual area a, and
 * the triangle's inward unit normal n. 64 bytes. */
typedef struct slot {
    double h[3], a, n[3], pad;
} slot;

/* A vertex's star sums (the same seven numbers summed over its slots) and bending energy. */
typedef struct vsum {
    double h[3], a, n[3], eb;
} vsum;

typedef struct proto {
    int32_t nv;
    double (*x)[4];
    int32_t *nn;
    int32_t (*ring)[MAXV];
    int8_t (*sa)[MAXV], (*sb)[MAXV]; /* slot of triangle (i, ring[j], ring[j+1]) in ring[j]'s star and
                                      * in ring[j+1]'s */
    slot (*s)[MAXV];
    vsum *vs;
    double *kappa, *c0;
    double dmax2;
} proto;

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Triangle (y, p, q), y the moved vertex: its contributions to y, p and q (the cotangent formula with
 * the corner's two edges, as the core's rows) and its inward unit normal. 0 if degenerate. */
TS_INLINE int tri_contrib(const double *y, const double *p, const double *q, slot *cy, slot *cp, slot *cq)
{
    const double a0 = p[0] - y[0], a1 = p[1] - y[1], a2 = p[2] - y[2]; /* y -> p */
    const double b0 = q[0] - y[0], b1 = q[1] - y[1], b2 = q[2] - y[2]; /* y -> q */
    const double e0 = q[0] - p[0], e1 = q[1] - p[1], e2 = q[2] - p[2]; /* p -> q */
    const double c0 = a1 * b2 - a2 * b1, c1 = a2 * b0 - a0 * b2, c2 = a0 * b1 - a1 * b0;
    const double len = sqrt(c0 * c0 + c1 * c1 + c2 * c2);
    const double inv = 1.0 / len;
    const double ab = a0 * b0 + a1 * b1 + a2 * b2, ae = a0 * e0 + a1 * e1 + a2 * e2, be = b0 * e0 + b1 * e1 + b2 * e2;
    const double la = a0 * a0 + a1 * a1 + a2 * a2, lb = b0 * b0 + b1 * b1 + b2 * b2, le = e0 * e0 + e1 * e1 + e2 * e2;
    const double cy_ = ab * inv, cp_ = -ae * inv, cq_ = be * inv; /* cotangents at y, p, q */
    const double n0 = c0 * inv, n1 = c1 * inv, n2 = c2 * inv;
    cy->h[0] = 0.5 * (a0 * cq_ + b0 * cp_), cy->h[1] = 0.5 * (a1 * cq_ + b1 * cp_), cy->h[2] = 0.5 * (a2 * cq_ + b2 * cp_);
    cy->a = 0.125 * (la * cq_ + lb * cp_);
    cp->h[0] = 0.5 * (e0 * cy_ - a0 * cq_), cp->h[1] = 0.5 * (e1 * cy_ - a1 * cq_), cp->h[2] = 0.5 * (e2 * cy_ - a2 * cq_);
    cp->a = 0.125 * (le * cy_ + la * cq_);
    cq->h[0] = -0.5 * (b0 * cp_ + e0 * cy_), cq->h[1] = -0.5 * (b1 * cp_ + e1 * cy_), cq->h[2] = -0.5 * (b2 * cp_ + e2 * cy_);
    cq->a = 0.125 * (lb * cp_ + le * cy_);
    cy->n[0] = cp->n[0] = cq->n[0] = n0;
    cy->n[1] = cp->n[1] = cq->n[1] = n1;
    cy->n[2] = cp->n[2] = cq->n[2] = n2;
    return len > 0 && isfinite(len);
}

/* Bending energy from star sums, as the core's ts_geom_vertex_eval and ts_energy_bending_of. */
TS_INLINE double bend(const double h[3], double a, const double n[3], double kappa, double c0)
{
    const double hl = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    const double s = (n[0] * h[0] + n[1] * h[1] + n[2] * h[2]) >= 0 ? 1.0 : -1.0;
    const double d = s * hl / a - c0;
    return 0.5 * kappa * d * d * a;
}

static int ring_pos(const proto *P, int32_t v, int32_t u)
{
    for (int j = 0; j < P->nn[v]; j++)
        if (P->ring[v][j] == u) return j;
    return -1;
}

/* The prototype's state from the core's: positions, rings, properties; slots and sums computed. */
static int proto_build(proto *P, const ts_vesicle *v)
{
    const int32_t nv = v->m.nv;
    P->nv = nv;
    P->x = aligned_alloc(64, (sizeof *P->x * (size_t)nv + 63) / 64 * 64); /* a multiple of the alignment */
    P->nn = malloc(sizeof *P->nn * (size_t)nv);
    P->ring = malloc(sizeof *P->ring * (size_t)nv);
    P->sa = malloc(sizeof *P->sa * (size_t)nv);
    P->sb = malloc(sizeof *P->sb * (size_t)nv);
    P->s = aligned_alloc(64, sizeof *P->s * (size_t)nv);
    P->vs = aligned_alloc(64, sizeof *P->vs * (size_t)nv);
    P->kappa = malloc(sizeof *P->kappa * (size_t)nv);
    P->c0 = malloc(sizeof *P->c0 * (size_t)nv);
    if (!P->x || !P->nn || !P->ring || !P->sa || !P->sb || !P->s || !P->vs || !P->kappa || !P->c0) return -1;
    P->dmax2 = v->p.dmax * v->p.dmax;
    for (int32_t i = 0; i < nv; i++) {
        for (int k = 0; k < 3; k++) P->x[i][k] = v->m.x[i][k];
        P->x[i][3] = 0;
        P->nn[i] = v->m.nn[i];
        memcpy(P->ring[i], v->m.ring[i], sizeof P->ring[i]);
        P->kappa[i] = v->vr[i].kappa;
        P->c0[i] = v->vr[i].c0;
    }
    for (int32_t i = 0; i < nv; i++) {
        const int n = P->nn[i];
        for (int j = 0; j < n; j++) {
            const int32_t p = P->ring[i][j], q = P->ring[i][(j + 1) % n];
            /* (i, p, q) seen from p is (p, q, i): the slot whose ring entry is q; from q, (q, i, p) */
            const int pa = ring_pos(P, p, q), pb = ring_pos(P, q, i);
            if (pa < 0 || pb < 0) return -1;
            P->sa[i][j] = (int8_t)pa;
            P->sb[i][j] = (int8_t)pb;
            slot cy, cp, cq;
            tri_contrib(P->x[i], P->x[p], P->x[q], &cy, &cp, &cq);
            P->s[i][j] = cy;
        }
    }
    for (int32_t i = 0; i < nv; i++) {
        vsum *S = &P->vs[i];
        memset(S, 0, sizeof *S);
        for (int j = 0; j < P->nn[i]; j++) {
            for (int k = 0; k < 3; k++) S->h[k] += P->s[i][j].h[k], S->n[k] += P->s[i][j].n[k];
            S->a += P->s[i][j].a;
        }
        S->eb = bend(S->h, S->a, S->n, P->kappa[i], P->c0[i]);
    }
    return 0;
}

static void proto_free(proto *P)
{
    free(P->x), free(P->nn), free(P->ring), free(P->sa), free(P->sb), free(P->s), free(P->vs), free(P->kappa),
        free(P->c0);
}

/* The trial state of a move of vertex i to y: the new slots of i and of the ring's two slots per
 * triangle, the new sums and energies. */
typedef struct trial {
    slot si[MAXV], sp[MAXV], sq[MAXV]; /* triangle j's contribution to i, ring[j], ring[j+1] */
    vsum v[MAXV + 1];                  /* 0: i; 1 + j: ring[j] */
} trial;

/* The bond-length test of a move of i to y (1: every bond in (1, dmax]). */
TS_INLINE int bonds_ok(const proto *P, int32_t i, const double y[3])
{
    int bad = 0;
    for (int j = 0; j < P->nn[i]; j++) {
        const double *q = P->x[P->ring[i][j]];
        const double a = q[0] - y[0], b = q[1] - y[1], c = q[2] - y[2];
        const double d2 = a * a + b * b + c * c;
        bad |= (d2 < 1.0) | (d2 > P->dmax2);
    }
    return !bad;
}

/* 0: bond length out of range (nothing evaluated); 1: evaluated, *dE set; -1: degenerate. */
TS_HOT static int proto_eval(const proto *P, int32_t i, const double y[3], trial *T, double *dE)
{
    const int n = P->nn[i];
    const int32_t *r = P->ring[i];
    const int bad = !bonds_ok(P, i, y);
    if (bad) return 0;
    int ok = 1;
    for (int j = 0; j < n; j++) {
        const int jp = j + 1 < n ? j + 1 : 0;
        ok &= tri_contrib(y, P->x[r[j]], P->x[r[jp]], &T->si[j], &T->sp[j], &T->sq[j]);
    }
    vsum *S0 = &T->v[0];
    memset(S0, 0, sizeof *S0);
    for (int j = 0; j < n; j++) {
        for (int k = 0; k < 3; k++) S0->h[k] += T->si[j].h[k], S0->n[k] += T->si[j].n[k];
        S0->a += T->si[j].a;
    }
    S0->eb = bend(S0->h, S0->a, S0->n, P->kappa[i], P->c0[i]);
    double de = S0->eb - P->vs[i].eb;
    for (int j = 0; j < n; j++) {
        const int jm = j > 0 ? j - 1 : n - 1;
        const int32_t k = r[j];
        /* k's slots of triangle j (k = its p corner) and triangle j - 1 (k = its q corner) */
        const slot *oa = &P->s[k][P->sa[i][j]], *ob = &P->s[k][P->sb[i][jm]];
        const slot *na = &T->sp[j], *nb = &T->sq[jm];
        const vsum *o = &P->vs[k];
        vsum *S = &T->v[j + 1];
        for (int c = 0; c < 3; c++) {
            S->h[c] = o->h[c] + (na->h[c] - oa->h[c]) + (nb->h[c] - ob->h[c]);
            S->n[c] = o->n[c] + (na->n[c] - oa->n[c]) + (nb->n[c] - ob->n[c]);
        }
        S->a = o->a + (na->a - oa->a) + (nb->a - ob->a);
        S->eb = bend(S->h, S->a, S->n, P->kappa[k], P->c0[k]);
        de += S->eb - o->eb;
    }
    *dE = de;
    return ok ? 1 : -1;
}

TS_HOT static void proto_commit(proto *P, int32_t i, const double y[3], const trial *T)
{
    const int n = P->nn[i];
    const int32_t *r = P->ring[i];
    for (int k = 0; k < 3; k++) P->x[i][k] = y[k];
    for (int j = 0; j < n; j++) {
        const int jp = j + 1 < n ? j + 1 : 0;
        P->s[i][j] = T->si[j];
        P->s[r[j]][P->sa[i][j]] = T->sp[j];
        P->s[r[jp]][P->sb[i][j]] = T->sq[j];
    }
    P->vs[i] = T->v[0];
    for (int j = 0; j < n; j++) P->vs[r[j]] = T->v[j + 1];
}

/* ---- the same move, four lanes at a time (GCC/Clang vector extensions, as the core's kernels) ---- */

typedef double v4d __attribute__((vector_size(32)));
#define NB ((MAXV + 3) / 4 * 4)

/* Triangle j's contributions to i, ring[j] and ring[j+1], component c (0-2 h, 3 a, 4-6 n), by j. */
typedef struct trial4 {
    double ty[7][NB], tp[7][NB], tq[7][NB];
    vsum v[NB + 4]; /* 0: i; 1 + j: ring[j]; padded */
} trial4;

TS_INLINE v4d v4_sqrt(v4d x) { return (v4d){sqrt(x[0]), sqrt(x[1]), sqrt(x[2]), sqrt(x[3])}; }

/* Four triangles (y, p_l, q_l) at once: tri_contrib's operations lane by lane. Returns the lanes' ok
 * bits. */
TS_INLINE int tri_contrib4(const double *y, const double *p[4], const double *q[4], trial4 *T, int j0)
{
#define G(P, d) ((v4d){P[0][d], P[1][d], P[2][d], P[3][d]})
    const v4d px = G(p, 0), py = G(p, 1), pz = G(p, 2), qx = G(q, 0), qy = G(q, 1), qz = G(q, 2);
#undef G
    const v4d a0 = px - y[0], a1 = py - y[1], a2 = pz - y[2];
    const v4d b0 = qx - y[0], b1 = qy - y[1], b2 = qz - y[2];
    const v4d e0 = qx - px, e1 = qy - py, e2 = qz - pz;
    const v4d c0 = a1 * b2 - a2 * b1, c1 = a2 * b0 - a0 * b2, c2 = a0 * b1 - a1 * b0;
    const v4d len = v4_sqrt(c0 * c0 + c1 * c1 + c2 * c2);
    const v4d inv = 1.0 / len;
    const v4d ab = a0 * b0 + a1 * b1 + a2 * b2, ae = a0 * e0 + a1 * e1 + a2 * e2, be = b0 * e0 + b1 * e1 + b2 * e2;
    const v4d la = a0 * a0 + a1 * a1 + a2 * a2, lb = b0 * b0 + b1 * b1 + b2 * b2, le = e0 * e0 + e1 * e1 + e2 * e2;
    const v4d cy_ = ab * inv, cp_ = -ae * inv, cq_ = be * inv;
    const v4d n0 = c0 * inv, n1 = c1 * inv, n2 = c2 * inv;
    const v4d out[3][7] = {
        {0.5 * (a0 * cq_ + b0 * cp_), 0.5 * (a1 * cq_ + b1 * cp_), 0.5 * (a2 * cq_ + b2 * cp_), 0.125 * (la * cq_ + lb * cp_),
         n0, n1, n2},
        {0.5 * (e0 * cy_ - a0 * cq_), 0.5 * (e1 * cy_ - a1 * cq_), 0.5 * (e2 * cy_ - a2 * cq_), 0.125 * (le * cy_ + la * cq_),
         n0, n1, n2},
        {-0.5 * (b0 * cp_ + e0 * cy_), -0.5 * (b1 * cp_ + e1 * cy_), -0.5 * (b2 * cp_ + e2 * cy_),
         0.125 * (lb * cp_ + le * cy_), n0, n1, n2}};
    for (int c = 0; c < 7; c++) {
        memcpy(&T->ty[c][j0], &out[0][c], sizeof(v4d));
        memcpy(&T->tp[c][j0], &out[1][c], sizeof(v4d));
        memcpy(&T->tq[c][j0], &out[2][c], sizeof(v4d));
    }
    int ok = 0;
    for (int l = 0; l < 4; l++) ok |= (len[l] > 0 && isfinite(len[l])) << l;
    return ok;
}

/* Bending energies of the sums v[q0 .. q0 + 3] (bend's operations lane by lane). */
TS_INLINE v4d bend4(const vsum *S, const int32_t *vid, const proto *P)
{
#define G(f) ((v4d){S[0].f, S[1].f, S[2].f, S[3].f})
    const v4d h0 = G(h[0]), h1 = G(h[1]), h2 = G(h[2]), a = G(a), n0 = G(n[0]), n1 = G(n[1]), n2 = G(n[2]);
#undef G
    const v4d hl = v4_sqrt(h0 * h0 + h1 * h1 + h2 * h2);
    const v4d nh = n0 * h0 + n1 * h1 + n2 * h2;
    const v4d sg = {nh[0] >= 0 ? 1.0 : -1.0, nh[1] >= 0 ? 1.0 : -1.0, nh[2] >= 0 ? 1.0 : -1.0, nh[3] >= 0 ? 1.0 : -1.0};
    const v4d kappa = {P->kappa[vid[0]], P->kappa[vid[1]], P->kappa[vid[2]], P->kappa[vid[3]]};
    const v4d c0 = {P->c0[vid[0]], P->c0[vid[1]], P->c0[vid[2]], P->c0[vid[3]]};
    const v4d d = sg * hl / a - c0;
    return 0.5 * kappa * d * d * a;
}

/* early_exit false: evaluate even when a bond is out of range (the result is then 0 all the same), so
 * that no branch on the bond test lies between two moves evaluated back to back. */
TS_INLINE int proto_eval4_x(const proto *P, int32_t i, const double y[3], trial4 *T, double *dE, bool early_exit)
{
    const int n = P->nn[i];
    const int32_t *r = P->ring[i];
    const int bad = !bonds_ok(P, i, y);
    if (early_exit && bad) return 0;
    int ok = 1;
    for (int j0 = 0; j0 < n; j0 += 4) {
        const double *pp[4], *qq[4];
        for (int l = 0; l < 4; l++) {
            const int j = j0 + l < n ? j0 + l : j0;
            pp[l] = P->x[r[j]];
            qq[l] = P->x[r[j + 1 < n ? j + 1 : 0]];
        }
        const int lanes = n - j0 < 4 ? n - j0 : 4, want = (1 << lanes) - 1;
        ok &= (tri_contrib4(y, pp, qq, T, j0) & want) == want;
    }
    int32_t vid[NB + 4];
    vsum *S0 = &T->v[0];
    double acc[7] = {0, 0, 0, 0, 0, 0, 0};
    for (int j = 0; j < n; j++)
        for (int c = 0; c < 7; c++) acc[c] += T->ty[c][j];
    memcpy(S0->h, acc, 3 * sizeof(double));
    S0->a = acc[3];
    memcpy(S0->n, acc + 4, 3 * sizeof(double));
    vid[0] = i;
    for (int j = 0; j < n; j++) {
        const int jm = j > 0 ? j - 1 : n - 1;
        const int32_t k = r[j];
        const double *oa = P->s[k][P->sa[i][j]].h, *ob = P->s[k][P->sb[i][jm]].h; /* h[3], a, n[3] in a row */
        const double *o = P->vs[k].h;
        double *Sk = T->v[j + 1].h;
        for (int c = 0; c < 7; c++) Sk[c] = o[c] + (T->tp[c][j] - oa[c]) + (T->tq[c][jm] - ob[c]);
        vid[j + 1] = k;
    }
    for (int q = n + 1; q % 4; q++) T->v[q] = T->v[0], vid[q] = i;
    double de = 0;
    for (int q0 = 0; q0 <= n; q0 += 4) {
        const v4d eb = bend4(&T->v[q0], &vid[q0], P);
        for (int l = 0; l < 4 && q0 + l <= n; l++) {
            T->v[q0 + l].eb = eb[l];
            de += eb[l] - P->vs[vid[q0 + l]].eb;
        }
    }
    *dE = de;
    return bad ? 0 : ok ? 1 : -1;
}

TS_HOT static int proto_eval4(const proto *P, int32_t i, const double y[3], trial4 *T, double *dE)
{
    return proto_eval4_x(P, i, y, T, dE, true);
}

TS_HOT static void proto_commit4(proto *P, int32_t i, const double y[3], const trial4 *T)
{
    const int n = P->nn[i];
    const int32_t *r = P->ring[i];
    for (int k = 0; k < 3; k++) P->x[i][k] = y[k];
    for (int j = 0; j < n; j++) {
        const int jp = j + 1 < n ? j + 1 : 0;
        double *si = P->s[i][j].h, *sp = P->s[r[j]][P->sa[i][j]].h, *sq = P->s[r[jp]][P->sb[i][j]].h;
        for (int c = 0; c < 7; c++) si[c] = T->ty[c][j], sp[c] = T->tp[c][j], sq[c] = T->tq[c][j];
    }
    P->vs[i] = T->v[0];
    for (int j = 0; j < n; j++) P->vs[r[j]] = T->v[j + 1];
}

/* Metropolis at T = 1 with the core's draw rule (a uniform only when dE >= 0); a non-finite dE is
 * rejected. */
static inline bool metropolis_accepts(double dE, ts_rng *rng)
{
    return isfinite(dE) && !(dE >= 0 && exp(-dE) < ts_rng_uniform(rng));
}

/* One prototype sweep (Metropolis at T = 1), with the scalar kernel (T) or the four-lane one (T4);
 * the core's proposal, drawn 256 vertices at a time as ts_move_vertices does. Returns the number of
 * evaluated attempts. */
TS_HOT static long proto_sweep(proto *P, ts_rng *rng, double step, trial *T, trial4 *T4)
{
    long evaluated = 0;
    double d[256][3];
    for (int32_t i = 0; i < P->nv; i++) {
        if (i % 256 == 0)
            for (int32_t k = i; k < P->nv && k < i + 256; k++) ts_move_proposal(rng, step, d[k - i]);
        const double *dx = d[i % 256];
        double y[3], dE;
        for (int k = 0; k < 3; k++) y[k] = P->x[i][k] + dx[k];
        const int e = T4 ? proto_eval4(P, i, y, T4, &dE) : proto_eval(P, i, y, T, &dE);
        if (e == 0) continue;
        evaluated++;
        if (e < 0 || !metropolis_accepts(dE, rng)) continue;
        if (T4) proto_commit4(P, i, y, T4);
        else proto_commit(P, i, y, T);
    }
    return evaluated;
}

/* True if the moves of a and b do not read what the other writes: their closed rings are disjoint. */
static bool independent(const proto *P, int32_t a, int32_t b)
{
    if (a == b) return false;
    for (int j = -1; j < P->nn[a]; j++) {
        const int32_t u = j < 0 ? a : P->ring[a][j];
        if (u == b) return false;
        for (int k = 0; k < P->nn[b]; k++)
            if (P->ring[b][k] == u) return false;
    }
    return true;
}

/* The four-lane sweep with the moves in pairs (i, i + N/2): both proposals, both evaluations back to
 * back without a branch on either outcome in between, then the two decisions in order. A pair whose
 * closed rings meet is done one move after the other. */
TS_HOT static long proto_sweep4_pairs(proto *P, ts_rng *rng, double step, trial4 *T, trial4 *U)
{
    long evaluated = 0;
    const int32_t half = P->nv / 2, npairs = half + (P->nv & 1);
    double d[128][2][3]; /* the proposals of 128 pairs, drawn ahead as the other sweeps do */
    for (int32_t i = 0; i < npairs; i++) {
        const int32_t a = i, b = i + half;
        const bool has_b = b < P->nv && b != a, two = has_b && independent(P, a, b);
        if (i % 128 == 0)
            for (int32_t k = i; k < npairs && k < i + 128; k++) {
                ts_move_proposal(rng, step, d[k - i][0]);
                if (k + half < P->nv && k + half != k) ts_move_proposal(rng, step, d[k - i][1]);
            }
        const double *dxa = d[i % 128][0], *dxb = d[i % 128][1];
        double ya[3], yb[3], dEa = 0, dEb = 0;
        for (int k = 0; k < 3; k++) ya[k] = P->x[a][k] + dxa[k];
        int ea, eb = 0;
        if (two) {
            /* the bond tests of both first (a short chain before their branch), then the evaluations of
             * those that pass back to back */
            for (int k = 0; k < 3; k++) yb[k] = P->x[b][k] + dxb[k];
            const int oa = bonds_ok(P, a, ya), ob = bonds_ok(P, b, yb);
            ea = oa ? proto_eval4_x(P, a, ya, T, &dEa, false) : 0;
            eb = ob ? proto_eval4_x(P, b, yb, U, &dEb, false) : 0;
        } else {
            ea = proto_eval4(P, a, ya, T, &dEa);
        }
        evaluated += ea != 0;
        if (ea == 1 && metropolis_accepts(dEa, rng)) proto_commit4(P, a, ya, T);
        if (!has_b) continue;
        if (!two) {
            for (int k = 0; k < 3; k++) yb[k] = P->x[b][k] + dxb[k];
            eb = proto_eval4(P, b, yb, U, &dEb);
        }
        evaluated += eb != 0;
        if (eb == 1 && metropolis_accepts(dEb, rng)) proto_commit4(P, b, yb, U);
    }
    return evaluated;
}

int main(int argc, char **argv)
{
    const int nshell = argc > 1 ? atoi(argv[1]) : 30;
    const int rounds = argc > 2 ? atoi(argv[2]) : 5;
    const int sweeps = argc > 3 ? atoi(argv[3]) : 200;
    if (nshell < 2 || rounds < 0 || sweeps < 1) {
        fprintf(stderr, "usage: proto_slots [nshell >= 2] [rounds >= 0] [sweeps >= 1]\n");
        return 2;
    }
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = nshell;
    p.kappa = 20.0;
    p.quiet = true;
    p.ncmc = 0; /* passive: bending only, as ts_bench --scenario passive */
    ts_rng *rng = ts_rng_create(1), *prng = ts_rng_create(2);
    ts_vesicle v;
    if (!rng || !prng || ts_vesicle_create(&v, &p, rng) != 0 || ts_center(&v) != 0) {
        fprintf(stderr, "proto_slots: cannot create the vesicle\n");
        return 1;
    }
    for (int s = 0; s < 300; s++) ts_sweep(&v, rng);
    if (ts_center(&v) != 0) return 1;

    /* 1. the same energy changes: K proposals through both, downhill moves committed by both */
    proto P;
    trial T;
    if (proto_build(&P, &v) != 0) {
        fprintf(stderr, "proto_slots: cannot build the prototype\n");
        return 1;
    }
    double worst = 0, worst4 = 0, eb_worst = 0;
    for (int32_t i = 0; i < v.m.nv; i++) eb_worst = fmax(eb_worst, fabs(P.vs[i].eb - v.vr[i].ebend));
    long compared = 0, committed = 0;
    for (int pass = 0; pass < 3; pass++)
        for (int32_t i = 0; i < v.m.nv; i++) {
            double dx[3], y[3], dE = 0;
            ts_move_proposal(prng, p.stepsize, dx);
            for (int k = 0; k < 3; k++) y[k] = P.x[i][k] + dx[k];
            const int e = proto_eval(&P, i, y, &T, &dE);
            static trial4 T4c;
            double dE4 = 0;
            const int e4 = proto_eval4(&P, i, y, &T4c, &dE4);
            if (e4 != e) {
                fprintf(stderr, "proto_slots: the two prototypes disagree on a bond test\n");
                return 1;
            }
            if (e == 1) worst4 = fmax(worst4, fabs(dE4 - dE));
            ts_move_info info;
            const ts_move_result r = ts_move_vertex_by(&v, i, dx, 2.0, &info);
            if (e == 1 && (r == TS_MOVE_ACCEPTED || r == TS_REJ_METROPOLIS)) {
                compared++;
                worst = fmax(worst, fabs(dE - info.dE));
            }
            if (r == TS_MOVE_ACCEPTED) {
                if (e != 1) {
                    fprintf(stderr, "proto_slots: the core accepted a move the prototype did not evaluate\n");
                    return 1;
                }
                proto_commit(&P, i, y, &T);
                committed++;
            }
        }
    printf("check: N %d, %ld energy changes compared (%ld committed by both): largest |dE difference| %.3g;"
           " initial vertex energies differ by at most %.3g; four-lane against scalar prototype %.3g\n",
           v.m.nv, compared, committed, worst, eb_worst, worst4);
    /* The core's sums are rounded to 2^-40 per contribution (geometry.h); 1e-8 is far above that
     * rounding and far below the change of any physics error (a 1% error in kappa moves dE by ~1e-3). */
    if (compared < 100 || committed < 10 || !(worst < 1e-8) || !(worst4 < 1e-8) || !(eb_worst < 1e-8)) {
        fprintf(stderr, "proto_slots: the prototype's energy changes do not agree with the core's\n");
        return 1;
    }

    /* 2. alternate timed rounds: the prototype, its four-lane version (on a copy of the same state)
     * and the core */
    proto P4;
    static trial4 T4;
    proto P2;
    if (proto_build(&P4, &v) != 0 || proto_build(&P2, &v) != 0) return 1;
    const int R = rounds;
    for (int rd = 0; rd < R; rd++) {
        const double norm = (double)sweeps * v.m.nv;
        long ev = 0, ev4 = 0;
        double t0 = now_s();
        for (int s = 0; s < sweeps; s++) ev += proto_sweep(&P, prng, p.stepsize, &T, NULL);
        const double tp = (now_s() - t0) / norm * 1e9;
        t0 = now_s();
        for (int s = 0; s < sweeps; s++) ev4 += proto_sweep(&P4, prng, p.stepsize, NULL, &T4);
        const double tp4 = (now_s() - t0) / norm * 1e9;
        long ev2 = 0;
        static trial4 U4;
        t0 = now_s();
        for (int s = 0; s < sweeps; s++) ev2 += proto_sweep4_pairs(&P2, prng, p.stepsize, &T4, &U4);
        const double tp2 = (now_s() - t0) / norm * 1e9;
        memset(&v.count, 0, sizeof v.count);
        t0 = now_s();
        for (int s = 0; s < sweeps; s++) ts_move_vertices(&v, rng);
        const double tc = (now_s() - t0) / norm * 1e9;
        const double ec = 1.0 - (double)v.count.vertex_result[TS_REJ_BOND_LENGTH] / (double)v.count.vertex_attempts;
        printf("round %d, ns per attempt (per evaluated attempt): prototype %.1f (%.1f), four-lane prototype %.1f (%.1f),"
               " pairs %.1f (%.1f), core vertex phase %.1f (%.1f); core over prototype %.2f, over four-lane %.2f, over pairs %.2f\n",
               rd + 1, tp, tp * norm / (double)ev, tp4, tp4 * norm / (double)ev4, tp2, tp2 * norm / (double)ev2, tc,
               tc / ec, tc / tp, tc / tp4, tc / tp2);
    }
    proto_free(&P4);
    proto_free(&P2);
    proto_free(&P);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    ts_rng_destroy(prng);
    return 0;
}
