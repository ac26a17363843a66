/* SPDX-License-Identifier: GPL-3.0-or-later
 * moves: vertex move (reference-model.md §5) and bond flip (§6). Hard rejections come first and are
 * cheap; no move allocates.
 *
 * The vertex move (cotangent scheme) evaluates the trial state without touching the caches: the nn
 * star triangles, with their fixed-point contributions, are computed into stack buffers; vertex i sums
 * them, and each ring neighbour's star sum is its cached sum plus the change of the two triangles it
 * shares with i. The sums are integers (geometry.h), so this is exact and has the bits of a full
 * recomputation, which the reference implementation kept below (v->reference_moves) does in place and
 * undoes. Only for an active force are the trial normals put in place (and back on rejection); an
 * accepted move commits the buffers. The flip (cotangent scheme) does the same for its two triangles
 * and four vertices and changes the topology only when accepted (flip_eval_cotan). The sweep's loops
 * (ts_move_vertices, ts_move_flips) prefetch the moves ahead on large meshes; on smaller ones a flip
 * that passes its cached tests asks for the rows of its four vertices, its bond and its two triangles
 * as soon as it knows them. docs/performance.md has the measurements. */
#include "moves.h"

#include <math.h>
#include <string.h>

#include "energy.h"
#include "force.h"
#include "geometry.h"
#include "rng.h"
#include "schemes.h"
#include "target.h"

/* Copies of fixed-point records in 32-byte rows, the width they are written in: one vector move per
 * row in the AVX versions (a struct assignment compiled to 16-byte moves), and a row just stored is
 * forwarded to its load whole. */
TS_INLINE void copy_row(int64_t dst[4], const int64_t src[4])
{
    ts_v4i t;
    memcpy(&t, src, sizeof t);
    memcpy(dst, &t, sizeof t);
}

TS_INLINE void copy_tri_fix(ts_tri_fix *dst, const ts_tri_fix *src)
{
    for (int r = 0; r < 4; r++) copy_row(dst->rows[r], src->rows[r]);
}

TS_INLINE void copy_star_fix(ts_star_fix *dst, const ts_star_fix *src)
{
    copy_row(dst->s, src->s);
    copy_row(dst->s + 4, src->s + 4);
}

/* Metropolis with the reference's draw rule: a uniform is drawn only when dE >= 0. u_fixed >= 0
 * replaces the draw (tests). */
static inline bool metropolis_reject(double dE, ts_rng *rng, double u_fixed)
{
    if (dE < 0) return false;
    double u = rng ? ts_rng_uniform(rng) : u_fixed;
    return exp(-dE) < u;
}

/* ---- vertex move ------------------------------------------------------------------------------- */

/* The hard checks of §5.2 at the trial position xn, in order. */
static inline ts_move_result vertex_checks(const ts_vesicle *v, int32_t i, const double xn[3])
{
    const ts_mesh *m = &v->m;
    const ts_params *p = &v->p;
    if (!isfinite(xn[0]) || !isfinite(xn[1]) || !isfinite(xn[2])) return TS_REJ_NONFINITE;
    /* 1. bond lengths in [1, dmax] */
    const int nn = m->nn[i];
    const int32_t *ring = m->ring[i];
    const double dmax2 = p->dmax * p->dmax;
    for (int j = 0; j < nn; j++) {
        const double *q = m->x[ring[j]];
        double a = q[0] - xn[0], b = q[1] - xn[1], c = q[2] - xn[2];
        double d2 = a * a + b * b + c * c;
        if (d2 < 1.0 || d2 > dmax2) return TS_REJ_BOND_LENGTH;
    }
    /* 2. adhesion floor */
    if (p->adhesion_on && ts_energy_below_floor(v, xn)) return TS_REJ_FLOOR;
    /* 3. self-avoidance: every other vertex farther than 1 */
    if (ts_spatial_any_within(&v->grid, (const double (*)[3])m->x, xn, i, 1.0)) return TS_REJ_SELF_AVOID;
    /* 4. prevent_obtuse (reference §3.2): every star triangle (i, ring[j], ring[j+1]) at xn stays acute */
    if (p->prevent_obtuse)
        for (int j = 0; j < nn; j++)
            if (ts_tri_right_or_obtuse(xn, m->x[ring[j]], m->x[ring[j + 1 < nn ? j + 1 : 0]])) return TS_REJ_OBTUSE;
    return TS_MOVE_ACCEPTED;
}

/* The terms of §5.4 after bending (steps 5-11) given the star sums dV, dA, dS; the curvature caches
 * of i and its ring hold the trial state. Adds to *dE in the reference's order; returns
 * TS_MOVE_ACCEPTED if the move goes on to Metropolis. */
typedef struct vertex_extra {
    double work, dir[3], eadh_new;
    bool active;
} vertex_extra;

static inline ts_move_result vertex_energy_rest(const ts_vesicle *v, int32_t i, const double dx[3],
                                                const double xn[3], double dV, double dA, double dS,
                                                double *dE, vertex_extra *ex)
{
    const ts_params *p = &v->p;
    if (p->pressure_on) *dE -= p->pressure * dV;
    if (p->constarea == 2 && fabs(v->total_area + dA - v->A0) > v->epsarea) return TS_REJ_AREA;
    if (p->constvol == 2 && fabs(v->volume + dV - v->V0) > v->epsvol) return TS_REJ_VOLUME;
    /* active work with the trial-state normals (reference §5.4 step 7, D11) */
    ex->dir[0] = ex->dir[1] = ex->dir[2] = 0;
    ex->work = 0;
    ex->active = ts_energy_force_on(v, i) && ts_energy_force_direction(v, i, ex->dir); /* no call when passive */
    if (ex->active) {
        ex->work = v->f[i] * (ex->dir[0] * dx[0] + ex->dir[1] * dx[1] + ex->dir[2] * dx[2]);
        *dE -= ex->work;
    }
    /* force balance along z: uniform body force -F_z/N per vertex (reference §8.6 with FIX D10) */
    if (p->force_balance_z && v->fz_total > 0) *dE += v->fz_total * dx[2] / v->m.nv;
    *dE += dS;
    ex->eadh_new = 0;
    if (p->adhesion_on) {
        ex->eadh_new = ts_energy_adhesion(v, i, xn);
        *dE += ex->eadh_new - v->eadh[i];
    }
    return TS_MOVE_ACCEPTED;
}

/* Bookkeeping of an accepted vertex move that both implementations share, including the flip length
 * tests that depend on x_i: those of the edges opposite i in its star triangles. */
static inline void vertex_accept(ts_vesicle *v, int32_t i, double dV, double dA, const vertex_extra *ex)
{
    const int nn = v->m.nn[i];
    const int32_t *star = v->m.star[i];
    const uint8_t *sc = v->scorner[i];
    for (int j = 0; j < nn; j++) {
        const int32_t e = v->tbond[star[j]][sc[j]];
        if (e >= 0) ts_vesicle_bond_flip_moved(v, e);
    }
    ts_spatial_update(&v->grid, (const double (*)[3])v->m.x, i);
    v->volume += dV;
    v->total_area += dA;
    if (v->p.adhesion_on) v->eadh[i] = ex->eadh_new;
    if (ex->active) {
        v->fz_total += v->f[i] * (ex->dir[2] - v->fdir[i][2]);
        memcpy(v->fdir[i], ex->dir, sizeof ex->dir);
        v->count.work += ex->work;
    }
}

/* Metropolis and the outcome of a vertex move whose trial state is in place. */
static inline ts_move_result vertex_decide(ts_vesicle *v, int32_t i, const double dx[3], const double xn[3],
                                           double dV, double dA, double dS, double dE, ts_rng *rng,
                                           double u_fixed, ts_move_info *info, vertex_extra *ex)
{
    ts_move_result r = vertex_energy_rest(v, i, dx, xn, dV, dA, dS, &dE, ex);
    if (r != TS_MOVE_ACCEPTED) return r;
    if (info) {
        info->dE = dE;
        info->work = ex->work;
    }
    if (!isfinite(dE)) return TS_REJ_NONFINITE;
    if (metropolis_reject(dE, rng, u_fixed)) return TS_REJ_METROPOLIS;
    return TS_MOVE_ACCEPTED;
}

/* The trial geometry and bending energy of the moved vertex and its ring, by slot q (0: the vertex,
 * q: ring[q-1]), padded to whole batches of four. */
#define VTX_SOA ((TS_MAX_VALENCE + 1 + 3) / 4 * 4)
typedef struct vtx_soa {
    double area[VTX_SOA], curv[VTX_SOA], gauss[VTX_SOA], normal[3][VTX_SOA], eb[VTX_SOA];
} vtx_soa;

/* Slots q0 .. q0 + 3 four lanes at once, with the operations of ts_geom_vertex_eval and
 * ts_energy_bending_of in the same order (so the same bits); only without angles (no Gaussian term). */
TS_INLINE void vertex_eval4(const ts_vesicle *v, const ts_star_fix *S, const int32_t *vid, int q0, vtx_soa *o)
{
    ts_v4i lo[4], hi[4];
    for (int l = 0; l < 4; l++) {
        memcpy(&lo[l], S[q0 + l].s, sizeof lo[l]);
        memcpy(&hi[l], S[q0 + l].s + 4, sizeof hi[l]);
    }
    ts_v4i ih[4], in[4];
    ts_v4i_transpose(lo, ih);
    ts_v4i_transpose(hi, in);
    const ts_v4d h0 = ts_unfix4v(ih[0]), h1 = ts_unfix4v(ih[1]), h2 = ts_unfix4v(ih[2]), area = ts_unfix4v(ih[3]);
    const ts_v4d n0 = ts_unfix4v(in[0]), n1 = ts_unfix4v(in[1]), n2 = ts_unfix4v(in[2]);
    const ts_v4d hh = h0 * h0 + h1 * h1 + h2 * h2, nh = n0 * h0 + n1 * h1 + n2 * h2, nq = n0 * n0 + n1 * n1 + n2 * n2;
    const ts_v4d hl = {sqrt(hh[0]), sqrt(hh[1]), sqrt(hh[2]), sqrt(hh[3])};
    const ts_v4d nl = {sqrt(nq[0]), sqrt(nq[1]), sqrt(nq[2]), sqrt(nq[3])};
    const ts_v4d one = {1.0, 1.0, 1.0, 1.0};
    const ts_v4d curv = ts_v4d_select(nh >= 0.0, one, -one) * hl;
    const ts_v4d ninv = -1.0 / nl;
    const ts_vrec *r0 = &v->vr[vid[q0]], *r1 = &v->vr[vid[q0 + 1]], *r2 = &v->vr[vid[q0 + 2]], *r3 = &v->vr[vid[q0 + 3]];
    const ts_v4d c0 = {r0->c0, r1->c0, r2->c0, r3->c0};
    const ts_v4d kappa = {r0->kappa, r1->kappa, r2->kappa, r3->kappa};
    const ts_v4d d = curv / area - c0;
    ts_v4d_store(o->area + q0, area);
    ts_v4d_store(o->curv + q0, curv);
    ts_v4d_store(o->normal[0] + q0, n0 * ninv);
    ts_v4d_store(o->normal[1] + q0, n1 * ninv);
    ts_v4d_store(o->normal[2] + q0, n2 * ninv);
    ts_v4d_store(o->eb + q0, 0.5 * kappa * d * d * area);
}

/* Slot q one vertex at a time, with the Gaussian term (curvature models 1 and 2). */
TS_INLINE void vertex_eval1(const ts_vesicle *v, const ts_star_fix *S, const int32_t *vid, int q, vtx_soa *o)
{
    ts_vtx_geom g;
    ts_geom_vertex_eval(&S[q], true, &g);
    o->area[q] = g.area, o->curv[q] = g.curv, o->gauss[q] = g.gauss;
    for (int k = 0; k < 3; k++) o->normal[k][q] = g.normal[k];
    o->eb[q] = ts_energy_bending_of(v, vid[q], g.area, g.curv, g.gauss);
}

/* Commit slot q's trial geometry and bending energy to vertex k's caches. */
TS_INLINE void vertex_commit(ts_vesicle *v, int32_t k, const vtx_soa *g, int q, bool angles_on)
{
    v->vr[k].area = g->area[q];
    v->vr[k].curv = g->curv[q];
    if (angles_on) v->gauss[k] = g->gauss[q];
    for (int c = 0; c < 3; c++) v->vr[k].normal[c] = g->normal[c][q];
    v->vr[k].ebend = g->eb[q];
}

/* A trial triangle too close to degenerate for the star sums (geometry.h): the energy change is
 * undefined, the move is rejected as non-finite. */
static inline ts_move_result reject_degenerate(ts_move_info *info)
{
    if (info) info->dE = NAN;
    return TS_REJ_NONFINITE;
}

/* Fast path, cotangent scheme. The vertex is at its trial position; returns the outcome and leaves
 * the caches accepted or untouched (the caller restores the position). */
TS_HOT static ts_move_result vertex_eval_cotan(ts_vesicle *v, int32_t i, const double dx[3],
                                               const double xn[3], ts_rng *rng, double u_fixed,
                                               ts_move_info *info)
{
    static const int next3[3] = {1, 2, 0}, prev3[3] = {2, 0, 1};
    const ts_mesh *m = &v->m;
    const ts_params *p = &v->p;
    const int nn = m->nn[i];
    const int32_t *ring = m->ring[i], *star = m->star[i];
    const uint8_t *ci = v->scorner[i];
    const bool angles_on = ts_geom_needs_angles(v);
    const double(*x)[3] = (const double(*)[3])m->x;

    /* Trial star triangles in their stored corner order, as a full recomputation computes them.
     * star[j] = (i, ring[j], ring[j+1]) up to rotation: corner ci[j] is i, the next corner ring[j],
     * the one after ring[j+1]. */
    ts_tri_soa tg;
    ts_tri_fix tf[TS_TRI_SOA];
    int64_t taf[TS_MAX_VALENCE][3];
    double tangle[TS_MAX_VALENCE][3];
    double tstretch[TS_MAX_VALENCE];
    double dV = 0, dA = 0, dS = 0;
    bool ok = true;
    for (int b = 0; 4 * b < nn; b++) { /* four triangles a batch; a short batch repeats its first */
        const double *P[3][4];
        for (int l = 0; l < 4; l++) {
            const int j = 4 * b + l < nn ? 4 * b + l : 4 * b;
            const int32_t *T = m->tri[star[j]];
            P[0][l] = x[T[0]], P[1][l] = x[T[1]], P[2][l] = x[T[2]];
        }
        const int lanes = nn - 4 * b < 4 ? nn - 4 * b : 4, want = (1 << lanes) - 1;
        ok &= (ts_geom_tri_compute4(P, &tg, 4 * b, &tf[4 * b]) & want) == want;
    }
    for (int j = 0; j < nn; j++) {
        const int32_t t = star[j];
        dV += tg.vol[j] - v->tvol[t];
        dA += tg.area[j] - v->tarea[t];
        if (p->stretch_on) {
            tstretch[j] = ts_energy_stretching(v, tg.area[j]);
            dS += tstretch[j] - v->estretch[t];
        }
        if (angles_on) ts_geom_tri_angles(tg.len[j], tg.dot[0][j], tg.dot[1][j], tg.dot[2][j], tangle[j], taf[j]);
    }
    if (!ok) return reject_degenerate(info);

    /* Trial star sums: vertex i from its new triangles; ring neighbour k = ring[j] from its cached sum
     * and the change of the two triangles it shares with i, star[j] (k at the corner after i) and
     * star[j-1] (k at the corner before i). Integer sums, so both are exact (geometry.h). */
    ts_star_fix S[VTX_SOA];
    int32_t vid[VTX_SOA];
    {
        int64_t *s = S[0].s;
        memset(s, 0, sizeof S[0]);
        for (int j = 0; j < nn; j++) {
            ts_fix4_add(s, tf[j].rows[ci[j]]);
            ts_fix4_add(s + 4, tf[j].rows[3]);
        }
        if (angles_on)
            for (int j = 0; j < nn; j++) s[7] += taf[j][ci[j]];
        vid[0] = i;
    }
    for (int j = 0; j < nn; j++) {
        const int32_t k = ring[j];
        const int jm = j > 0 ? j - 1 : nn - 1;
        const int ca = next3[ci[j]], cb = prev3[ci[jm]];
        const int64_t *na = tf[j].rows[ca], *oa = v->tfix[star[j]].rows[ca];
        const int64_t *nb = tf[jm].rows[cb], *ob = v->tfix[star[jm]].rows[cb];
        const int64_t *nna = tf[j].rows[3], *ona = v->tfix[star[j]].rows[3];
        const int64_t *nnb = tf[jm].rows[3], *onb = v->tfix[star[jm]].rows[3];
        const int64_t *sk = v->vfix[k].s;
        int64_t *s = S[j + 1].s;
        ts_fix4_update(s, sk, na, oa, nb, ob);
        ts_fix4_update(s + 4, sk + 4, nna, ona, nnb, onb);
        if (angles_on) s[7] += (taf[j][ca] - v->tafix[star[j]][ca]) + (taf[jm][cb] - v->tafix[star[jm]][cb]);
        vid[j + 1] = k;
    }
    vtx_soa g;
    if (!angles_on) {
        /* pad the last batch with copies of slot 0, in the two 32-byte halves it was written in (one
         * 64-byte load of them could not be forwarded from the store buffer) */
        for (int q = nn + 1; q % 4; q++) {
            memcpy(S[q].s, S[0].s, 4 * sizeof(int64_t));
            memcpy(S[q].s + 4, S[0].s + 4, 4 * sizeof(int64_t));
            vid[q] = i;
        }
        int q = 0;
        do vertex_eval4(v, S, vid, q, &g); /* slot 0 always: the compiler sees g written */
        while ((q += 4) <= nn);
    } else {
        int q = 0;
        do vertex_eval1(v, S, vid, q, &g); /* with angles: one vertex at a time, Gaussian term included */
        while (++q <= nn);
    }
    double dE = g.eb[0] - v->vr[i].ebend;
    for (int q = 1; q <= nn; q++) dE += g.eb[q] - v->vr[vid[q]].ebend;

    /* The active force's direction reads trial normals from v->vr[].normal (reference §5.4 step 7): that
     * of i, and with Vicsek alignment those of the ring's vertices that the cluster search can visit
     * (the vicsek bit; force.c). No model reads the other ring normals. Put the ones read in place,
     * slots put[0 .. nput), and back if the move is rejected. */
    int put[TS_MAX_VALENCE + 1], nput = 0;
    double nold[TS_MAX_VALENCE + 1][3];
    if (ts_energy_force_on(v, i)) {
        put[nput++] = 0;
        if (ts_force_vicsek_applies(v, i))
            for (int q = 1; q <= nn; q++)
                if (v->type[vid[q]] & TS_TYPE_VICSEK) put[nput++] = q;
        for (int s = 0; s < nput; s++) {
            double *nq = v->vr[vid[put[s]]].normal;
            memcpy(nold[s], nq, sizeof nold[s]);
            for (int k = 0; k < 3; k++) nq[k] = g.normal[k][put[s]];
        }
    }
    vertex_extra ex;
    ts_move_result r = vertex_decide(v, i, dx, xn, dV, dA, dS, dE, rng, u_fixed, info, &ex);
    if (r != TS_MOVE_ACCEPTED) {
        for (int s = 0; s < nput; s++) memcpy(v->vr[vid[put[s]]].normal, nold[s], sizeof nold[s]);
        return r;
    }
    /* accept: commit the trial triangles and vertices */
    for (int j = 0; j < nn; j++) {
        const int32_t t = star[j];
        v->tarea[t] = tg.area[j];
        v->tvol[t] = tg.vol[j];
        copy_tri_fix(&v->tfix[t], &tf[j]);
        if (angles_on) {
            memcpy(v->tangle[t], tangle[j], sizeof tangle[j]);
            memcpy(v->tafix[t], taf[j], sizeof taf[j]);
        }
        if (p->stretch_on) v->estretch[t] = tstretch[j];
    }
    for (int q = 0; q <= nn; q++) {
        const int32_t k = vid[q];
        copy_star_fix(&v->vfix[k], &S[q]);
        vertex_commit(v, k, &g, q, angles_on);
    }
    vertex_accept(v, i, dV, dA, &ex);
    return TS_MOVE_ACCEPTED;
}

/* Reference path (any scheme): recompute the star's caches in place; on rejection put the position
 * back and recompute them again, which restores the same bits (same inputs, same functions). Kept
 * for schemes without a fast path and to test that the fast path gives the same trajectory. */
static ts_move_result vertex_eval_reference(ts_vesicle *v, int32_t i, const double dx[3], const double xo[3],
                                            const double xn[3], ts_rng *rng, double u_fixed, ts_move_info *info)
{
    ts_mesh *m = &v->m;
    const ts_params *p = &v->p;
    const int nn = m->nn[i];
    const int32_t *ring = m->ring[i], *star = m->star[i];
    double old_vol[TS_MAX_VALENCE], old_area[TS_MAX_VALENCE], old_stretch[TS_MAX_VALENCE];
    double old_ebend[TS_MAX_VALENCE + 1];
    double dV = 0, dA = 0, dS = 0;
    bool ok = true;
    for (int j = 0; j < nn; j++) {
        int32_t t = star[j];
        old_vol[j] = v->tvol[t];
        old_area[j] = v->tarea[t];
        old_stretch[j] = v->estretch[t];
        ok &= ts_geom_triangle(v, t);
        dV += v->tvol[t] - old_vol[j];
        dA += v->tarea[t] - old_area[j];
        if (p->stretch_on) {
            v->estretch[t] = ts_energy_stretching(v, v->tarea[t]);
            dS += v->estretch[t] - old_stretch[j];
        }
    }
    if (ts_scheme_has_edges(v)) ts_scheme_star_edges(v, i);
    old_ebend[0] = v->vr[i].ebend;
    ts_geom_vertex(v, i);
    v->vr[i].ebend = ts_energy_bending(v, i);
    double dE = v->vr[i].ebend - old_ebend[0];
    for (int j = 0; j < nn; j++) {
        int32_t k = ring[j];
        old_ebend[j + 1] = v->vr[k].ebend;
        ts_geom_vertex(v, k);
        v->vr[k].ebend = ts_energy_bending(v, k);
        dE += v->vr[k].ebend - old_ebend[j + 1];
    }
    vertex_extra ex;
    ts_move_result r = ok ? vertex_decide(v, i, dx, xn, dV, dA, dS, dE, rng, u_fixed, info, &ex) : reject_degenerate(info);
    if (r != TS_MOVE_ACCEPTED) {
        m->x[i][0] = xo[0];
        m->x[i][1] = xo[1];
        m->x[i][2] = xo[2];
        for (int j = 0; j < nn; j++) {
            ts_geom_triangle(v, star[j]);
            v->estretch[star[j]] = old_stretch[j];
        }
        if (ts_scheme_has_edges(v)) ts_scheme_star_edges(v, i);
        ts_geom_vertex(v, i);
        v->vr[i].ebend = old_ebend[0];
        for (int j = 0; j < nn; j++) {
            ts_geom_vertex(v, ring[j]);
            v->vr[ring[j]].ebend = old_ebend[j + 1];
        }
        return r;
    }
    vertex_accept(v, i, dV, dA, &ex);
    return TS_MOVE_ACCEPTED;
}

TS_HOT static ts_move_result vertex_move(ts_vesicle *v, int32_t i, const double dx[3], ts_rng *rng,
                                         double u_fixed, ts_move_info *info)
{
    v->count.vertex_attempts++;
    if (info) {
        info->dE = 0;
        info->work = 0;
        memcpy(info->dx, dx, sizeof info->dx);
    }
    double *xi = v->m.x[i];
    const double xo[3] = {xi[0], xi[1], xi[2]};
    const double xn[3] = {xo[0] + dx[0], xo[1] + dx[1], xo[2] + dx[2]};
    ts_move_result r = vertex_checks(v, i, xn);
    if (r == TS_MOVE_ACCEPTED) {
        xi[0] = xn[0];
        xi[1] = xn[1];
        xi[2] = xn[2];
        if (v->p.scheme == TS_SCHEME_COTAN && !v->reference_moves)
            r = vertex_eval_cotan(v, i, dx, xn, rng, u_fixed, info);
        else
            r = vertex_eval_reference(v, i, dx, xo, xn, rng, u_fixed, info);
        if (r != TS_MOVE_ACCEPTED) {
            xi[0] = xo[0];
            xi[1] = xo[1];
            xi[2] = xo[2];
        }
    }
    v->count.vertex_result[r]++;
    return r;
}

TS_HOT ts_move_result ts_move_vertex(ts_vesicle *v, int32_t i, ts_rng *rng, ts_move_info *info)
{
    double dx[3];
    ts_move_proposal(rng, v->p.stepsize, dx);
    return vertex_move(v, i, dx, rng, 0.0, info);
}

ts_move_result ts_move_vertex_by(ts_vesicle *v, int32_t i, const double dx[3], double u, ts_move_info *info)
{
    return vertex_move(v, i, dx, NULL, u, info);
}

/* ---- prefetching ------------------------------------------------------------------------------ */

/* The lines of an object of n bytes (n <= 64) at p: one or two. */
TS_INLINE void prefetch_span(const void *p, size_t n)
{
    ts_prefetch(p);
    ts_prefetch((const char *)p + n - 1);
}

/* The rows of vertex w that a flip reads or writes (the flip itself, and the look-ahead's stages). */
TS_INLINE void ahead_vertex(const ts_vesicle *v, int32_t w)
{
    const ts_mesh *m = &v->m;
    prefetch_span(m->x[w], sizeof m->x[w]);
    ts_prefetch(&m->nn[w]);
    prefetch_span(m->ring[w], sizeof m->ring[w]);
    prefetch_span(m->star[w], sizeof m->star[w]);
    prefetch_span(&v->vfix[w], sizeof v->vfix[w]);
    prefetch_span(v->scorner[w], sizeof v->scorner[w]);
    ts_prefetch(&v->vr[w]); /* 64 bytes on a 64-byte boundary */
    if (ts_geom_needs_angles(v)) ts_prefetch(&v->gauss[w]);
    ts_prefetch(&v->type[w]);
}

/* The rows of triangle t that a flip reads or writes. */
TS_INLINE void ahead_triangle(const ts_vesicle *v, int32_t t)
{
    const char *f = (const char *)&v->tfix[t];
    ts_prefetch(f);
    ts_prefetch(f + 64);
    ts_prefetch(f + sizeof v->tfix[t] - 1);
    prefetch_span(v->m.tri[t], sizeof v->m.tri[t]);
    prefetch_span(v->tbond[t], sizeof v->tbond[t]);
    ts_prefetch(&v->tarea[t]);
    ts_prefetch(&v->tvol[t]);
    if (v->p.stretch_on) ts_prefetch(&v->estretch[t]);
    if (ts_geom_needs_angles(v)) { /* the corner angles (curvature models 1 and 2) */
        ts_prefetch(v->tafix[t]);
        ts_prefetch(v->tangle[t]);
    }
    if (v->p.scheme != TS_SCHEME_COTAN) prefetch_span(v->tnormal[t], sizeof v->tnormal[t]);
}

/* ---- bond flip ---------------------------------------------------------------------------------- */

/* Remove ring[u][pos]; the two star triangles on either side of it are replaced by merged. The star
 * corners (v->scorner) move with the star; the entry of merged is left for flip_star_corners. */
static void ring_remove(ts_vesicle *v, int32_t u, int pos, int32_t merged)
{
    ts_mesh *m = &v->m;
    int n = m->nn[u];
    int32_t *r = m->ring[u], *s = m->star[u];
    uint8_t *c = v->scorner[u];
    if (pos > 0) {
        memmove(r + pos, r + pos + 1, sizeof(int32_t) * (size_t)(n - 1 - pos));
        s[pos - 1] = merged;
        memmove(s + pos, s + pos + 1, sizeof(int32_t) * (size_t)(n - 1 - pos));
        memmove(c + pos, c + pos + 1, (size_t)(n - 1 - pos));
    } else {
        memmove(r, r + 1, sizeof(int32_t) * (size_t)(n - 1));
        memmove(s, s + 1, sizeof(int32_t) * (size_t)(n - 1));
        memmove(c, c + 1, (size_t)(n - 1));
        s[n - 2] = merged;
    }
    m->nn[u] = n - 1;
}

/* Insert w into the ring of u after position a; star[a] becomes t1 (between ring[a] and w) and t2
 * is inserted after it (between w and the old ring[a+1]). The star corners move with the star; those
 * of t1 and t2 are left for flip_star_corners. */
static void ring_insert(ts_vesicle *v, int32_t u, int a, int32_t w, int32_t t1, int32_t t2)
{
    ts_mesh *m = &v->m;
    int n = m->nn[u];
    int32_t *r = m->ring[u], *s = m->star[u];
    uint8_t *c = v->scorner[u];
    memmove(r + a + 2, r + a + 1, sizeof(int32_t) * (size_t)(n - 1 - a));
    r[a + 1] = w;
    s[a] = t1;
    memmove(s + a + 2, s + a + 1, sizeof(int32_t) * (size_t)(n - 1 - a));
    memmove(c + a + 2, c + a + 1, (size_t)(n - 1 - a));
    s[a + 1] = t2;
    m->nn[u] = n + 1;
}

/* The rings and stars of a flip of bond (it, k) into (km, kp), reference §6.3: it and k lose each other,
 * km and kp gain each other, the stars stay aligned with the rings (and their corners with them). j:
 * position of k in the ring of it; lm = (it, km, k), lp = (it, k, kp) before the flip. */
static void flip_rings(ts_vesicle *v, int32_t it, int32_t k, int32_t km, int32_t kp, int j, int32_t lm, int32_t lp)
{
    const ts_mesh *m = &v->m;
    ring_remove(v, it, j, lp);
    ring_remove(v, k, ts_mesh_ring_index(m, k, it), lm);
    ring_insert(v, km, ts_mesh_ring_index(m, km, k), kp, lm, lp);
    ring_insert(v, kp, ts_mesh_ring_index(m, kp, it), km, lp, lm);
}

/* The star corners of u after a flip whose two triangles are lm and lp: the other entries moved with
 * the star (ring_remove, ring_insert) and keep their values; these two are computed. The result is
 * ts_geom_star_corners's without reading every star triangle's corners (scattered lines). */
static inline void flip_star_corners(ts_vesicle *v, int32_t u, int32_t lm, int32_t lp)
{
    const ts_mesh *m = &v->m;
    const int32_t *s = m->star[u];
    const uint8_t cm = (uint8_t)ts_geom_corner_of(m->tri[lm], u), cp = (uint8_t)ts_geom_corner_of(m->tri[lp], u);
    uint8_t *c = v->scorner[u];
    for (int j = 0; j < m->nn[u]; j++) {
        if (s[j] == lm) c[j] = cm;
        else if (s[j] == lp) c[j] = cp;
    }
}

static inline void replace3(int32_t *T, int32_t from, int32_t to)
{
    for (int c = 0; c < 3; c++)
        if (T[c] == from) T[c] = to;
}

/* A ring and star row: the nn entries in use plus one, which covers every entry a flip writes (an
 * insertion writes entry nn; entries past it, stale or not, are never touched). */
typedef struct row_backup {
    int32_t nn, len, ring[TS_MAX_VALENCE], star[TS_MAX_VALENCE];
} row_backup;

static inline void save_row(const ts_mesh *m, int32_t v, row_backup *b)
{
    b->nn = m->nn[v];
    b->len = b->nn < TS_MAX_VALENCE ? b->nn + 1 : TS_MAX_VALENCE;
    memcpy(b->ring, m->ring[v], sizeof(int32_t) * (size_t)b->len);
    memcpy(b->star, m->star[v], sizeof(int32_t) * (size_t)b->len);
}

static inline void load_row(ts_mesh *m, int32_t v, const row_backup *b)
{
    m->nn[v] = b->nn;
    memcpy(m->ring[v], b->ring, sizeof(int32_t) * (size_t)b->len);
    memcpy(m->star[v], b->star, sizeof(int32_t) * (size_t)b->len);
}

/* In bond e's quad, replace the opposite vertex from by to. */
static inline void replace_wing(ts_vesicle *v, int32_t e, int32_t from, int32_t to)
{
    int32_t *q = v->bquad[e];
    if (q[2] == from) q[2] = to;
    else q[3] = to;
}

/* After an accepted flip of bond b = (it, k) into (km, kp): lm = (it, km, k) became (kp, km, k) and
 * lp = (it, k, kp) became (it, km, kp), each keeping its corner slots (trm, trp: the old corners).
 * Update the triangles' edge bonds, and the quads and length tests of b and of the four edges around. */
static void update_edge_caches(ts_vesicle *v, int32_t b, int32_t it, int32_t k, int32_t km, int32_t kp,
                               int32_t lm, int32_t lp, const int32_t trm[3], const int32_t trp[3])
{
    const int m_it = ts_geom_corner_of(trm, it), m_km = ts_geom_corner_of(trm, km), m_k = ts_geom_corner_of(trm, k);
    const int p_it = ts_geom_corner_of(trp, it), p_k = ts_geom_corner_of(trp, k), p_kp = ts_geom_corner_of(trp, kp);
    int32_t *bm = v->tbond[lm], *bp = v->tbond[lp];
    const int32_t e_itkm = bm[m_k], e_kkp = bp[p_it]; /* edges it-km (opposite k in lm), k-kp (opposite it in lp) */
    const int32_t e_kmk = bm[m_it], e_kpit = bp[p_k]; /* edges km-k and kp-it stay where they were */
    /* lm' = (kp, km, k): kp took it's slot (opposite km-k, unchanged); opposite km: k-kp; opposite k: b */
    bm[m_km] = e_kkp;
    bm[m_k] = b;
    /* lp' = (it, km, kp): km took k's slot (opposite kp-it, unchanged); opposite it: b; opposite kp: it-km */
    bp[p_it] = b;
    bp[p_kp] = e_itkm;
    int32_t *q = v->bquad[b];
    q[0] = km, q[1] = kp, q[2] = it, q[3] = k;
    replace_wing(v, e_itkm, k, kp);
    replace_wing(v, e_kmk, it, kp);
    replace_wing(v, e_kkp, it, km);
    replace_wing(v, e_kpit, k, km);
    /* The cheap tests of the five bonds whose quad changed. */
    const int32_t changed[5] = {b, e_itkm, e_kmk, e_kkp, e_kpit};
    for (int q5 = 0; q5 < 5; q5++) v->bflip[changed[q5]] = ts_vesicle_bond_flip_status(v, changed[q5]);
    /* The valences of the four changed by one (it, k down, km, kp up). A bond's valence test looks at
     * its ends against TS_MIN_VALENCE and at its opposite vertices against TS_MAX_VALENCE, so it can
     * only change where a new valence sits at a threshold; then redo every bond that has that vertex
     * as an end or an opposite vertex. Their stars and star corners are already those of the new
     * topology (ts_geom_vertex ran on them). */
    const int32_t quad[4] = {it, k, km, kp};
    for (int u = 0; u < 4; u++) {
        const int32_t w = quad[u];
        const int n = v->m.nn[w];
        const bool crossed = u < 2 ? (n == TS_MIN_VALENCE || n == TS_MAX_VALENCE - 1)
                                   : (n == TS_MIN_VALENCE + 1 || n == TS_MAX_VALENCE);
        if (!crossed) continue;
        const int32_t *star = v->m.star[w];
        const uint8_t *sc = v->scorner[w];
        for (int j = 0; j < v->m.nn[w]; j++) {
            const int32_t *tb = v->tbond[star[j]];
            const int c = sc[j];
            const int32_t e_opp = tb[c], e_inc = tb[c == 0 ? 2 : c - 1]; /* edge w-ring[j] is opposite ring[j+1] */
            v->bflip[e_opp] = ts_vesicle_bond_flip_status(v, e_opp);
            v->bflip[e_inc] = ts_vesicle_bond_flip_status(v, e_inc);
        }
    }
}

/* Edge cache of the scheme (Juelicher) after the two triangles of a flip changed: the diagonal (a, c)
 * of the quad (it, k, km, kp) and its four sides. */
static void flip_edges(ts_vesicle *v, int32_t a, int32_t c, const int32_t quad[4])
{
    const int32_t it = quad[0], k = quad[1], km = quad[2], kp = quad[3];
    ts_scheme_edge(v, a, c);
    ts_scheme_edge(v, it, km);
    ts_scheme_edge(v, km, k);
    ts_scheme_edge(v, k, kp);
    ts_scheme_edge(v, kp, it);
}

/* The caches of a flip's two triangles and four vertices, backed up so that a rejected flip puts
 * back the same bits. */
typedef struct flip_backup {
    ts_tri_fix tfix[2];
    int64_t tafix[2][3];
    double tnormal[2][3], tarea[2], tvol[2], tangle[2][3];
    ts_star_fix vfix[4];
    double area[4], curv[4], gauss[4], normal[4][3], ebend[4];
    uint8_t scorner[4][TS_MAX_VALENCE];
} flip_backup;

/* Copy the caches into the backup (save) or back (restore). */
static inline void xfer(void *cache, void *backup, size_t n, bool save)
{
    if (save) memcpy(backup, cache, n);
    else memcpy(cache, backup, n);
}

static void flip_backup_xfer(ts_vesicle *v, const int32_t tri[2], const int32_t quad[4], bool angles_on, flip_backup *b,
                             bool save)
{
#define XFER(cache, field) xfer((cache), &b->field, sizeof b->field, save)
    for (int q = 0; q < 2; q++) {
        const int32_t t = tri[q];
        XFER(&v->tfix[t], tfix[q]);
        XFER(v->tnormal[t], tnormal[q]);
        XFER(&v->tarea[t], tarea[q]);
        XFER(&v->tvol[t], tvol[q]);
        if (angles_on) {
            XFER(v->tafix[t], tafix[q]);
            XFER(v->tangle[t], tangle[q]);
        }
    }
    for (int q = 0; q < 4; q++) {
        const int32_t u = quad[q];
        XFER(&v->vfix[u], vfix[q]);
        XFER(&v->vr[u].area, area[q]);
        XFER(&v->vr[u].curv, curv[q]);
        XFER(&v->gauss[u], gauss[q]);
        XFER(v->vr[u].normal, normal[q]);
        XFER(&v->vr[u].ebend, ebend[q]);
        XFER(v->scorner[u], scorner[q]);
    }
#undef XFER
}

/* Corner of vertex u in triangle T, or -1. */
static inline int corner_or_none(const int32_t *T, int32_t u)
{
    return T[0] == u ? 0 : T[1] == u ? 1 : T[2] == u ? 2 : -1;
}

/* Subtract a triangle's old contribution (corner co, or none if -1) from the star sum S and add its
 * new one (corner cn, or none). */
TS_INLINE void star_fix_replace(ts_star_fix *S, const ts_tri_fix *fo, const int64_t *afo, int co, const ts_tri_fix *fn,
                                const int64_t *afn, int cn, bool angles_on)
{
    static const int64_t zero[4] = {0, 0, 0, 0};
    ts_fix4_update(S->s, S->s, cn >= 0 ? fn->rows[cn] : zero, co >= 0 ? fo->rows[co] : zero, zero, zero);
    ts_fix4_update(S->s + 4, S->s + 4, cn >= 0 ? fn->rows[3] : zero, co >= 0 ? fo->rows[3] : zero, zero, zero);
    if (angles_on) S->s[7] += (cn >= 0 ? afn[cn] : 0) - (co >= 0 ? afo[co] : 0);
}

/* Cotangent scheme after a flip: each quad vertex's star sum loses the old triangles' contributions
 * it had and gains the new ones' (exact integer sums, so the bits of a recomputation), its star
 * corners follow the new stars, and its geometry is evaluated from the sum. */
TS_INLINE void flip_star_sums(ts_vesicle *v, const int32_t tri[2], int32_t old_tri[2][3], const flip_backup *b,
                           const int32_t quad[4], bool angles_on)
{
    const ts_mesh *m = &v->m;
    for (int q = 0; q < 4; q++) {
        const int32_t u = quad[q];
        ts_star_fix S = v->vfix[u];
        for (int e = 0; e < 2; e++)
            star_fix_replace(&S, &b->tfix[e], b->tafix[e], corner_or_none(old_tri[e], u), &v->tfix[tri[e]],
                             v->tafix[tri[e]], corner_or_none(m->tri[tri[e]], u), angles_on);
        copy_star_fix(&v->vfix[u], &S);
        flip_star_corners(v, u, tri[0], tri[1]);
        ts_vtx_geom g;
        ts_geom_vertex_eval(&S, angles_on, &g);
        ts_geom_vertex_store(v, u, &g, angles_on);
    }
}

/* Cotangent scheme, fast path: the flip is evaluated without touching the mesh or the caches. The two
 * new triangles are computed into locals; each quad vertex's trial star sum is its cached sum minus
 * the old triangles' contributions plus the new ones' (exact integer sums, as flip_star_sums and a
 * recomputation); only an accepted flip changes the topology and commits. No flip backs up its caches,
 * and a rejected one (5-10% of those that get this far in the benchmark's states) restores nothing.
 * Same operations in the same order as the reference path below (v->reference_moves), so the same
 * bits (tests/unit/test_fastpath.c). quad = (it, k, km, kp) with lm = (it, km, k), lp = (it, k, kp); j:
 * position of k in the ring of it. */
TS_INLINE ts_move_result flip_eval_cotan(ts_vesicle *v, int32_t b, const int32_t quad[4], int32_t lm, int32_t lp,
                                         int j, ts_rng *rng, double u_fixed, ts_move_info *info)
{
    ts_mesh *m = &v->m;
    const ts_params *p = &v->p;
    const int32_t it = quad[0], k = quad[1], km = quad[2], kp = quad[3];
    const bool angles_on = ts_geom_needs_angles(v);
    const int32_t tl[2] = {lm, lp};
    /* new corners in the old slots: lm (it, km, k) -> (kp, km, k), lp (it, k, kp) -> (it, km, kp) */
    int32_t told[2][3], tnew[2][3];
    memcpy(told[0], m->tri[lm], sizeof told[0]);
    memcpy(told[1], m->tri[lp], sizeof told[1]);
    memcpy(tnew, told, sizeof tnew);
    replace3(tnew[0], it, kp);
    replace3(tnew[1], k, km);
    ts_tri_geom gn[2];
    ts_tri_fix fn[2];
    int64_t afn[2][3];
    bool ok = true;
    for (int e = 0; e < 2; e++)
        ok &= ts_geom_tri_compute(m->x[tnew[e][0]], m->x[tnew[e][1]], m->x[tnew[e][2]], angles_on, &gn[e], &fn[e],
                                  afn[e]);
    double dE = ok ? 0.0 : NAN; /* a degenerate new triangle is rejected as non-finite */
    ts_star_fix S[4];
    for (int q = 0; q < 4; q++) {
        const int32_t u = quad[q];
        S[q] = v->vfix[u];
        for (int e = 0; e < 2; e++)
            star_fix_replace(&S[q], &v->tfix[tl[e]], v->tafix[tl[e]], corner_or_none(told[e], u), &fn[e], afn[e],
                             corner_or_none(tnew[e], u), angles_on);
    }
    /* The four vertices' geometry and bending energy: one batch of the vertex move's four-lane kernel
     * (same operations, same bits), or one at a time with the Gaussian term. */
    vtx_soa g;
    if (!angles_on)
        vertex_eval4(v, S, quad, 0, &g);
    else
        for (int q = 0; q < 4; q++) vertex_eval1(v, S, quad, q, &g);
    for (int q = 0; q < 4; q++) dE += g.eb[q] - v->vr[quad[q]].ebend;
    const double ebind_new = ts_energy_binding(v, km, kp);
    dE += ebind_new - v->ebind[b];
    double stretch[2] = {0.0, 0.0};
    if (p->stretch_on) {
        stretch[0] = ts_energy_stretching(v, gn[0].area);
        stretch[1] = ts_energy_stretching(v, gn[1].area);
        dE += stretch[0] + stretch[1] - v->estretch[lm] - v->estretch[lp];
    }
    const double dV = gn[0].vol + gn[1].vol - v->tvol[lm] - v->tvol[lp];
    const double dA = gn[0].area + gn[1].area - v->tarea[lm] - v->tarea[lp];
    if (p->pressure_on) dE -= p->pressure * dV;
    if (info) info->dE = dE;
    if (p->constarea == 2 && fabs(v->total_area + dA - v->A0) > v->epsarea) return TS_REJ_AREA;
    if (p->constvol == 2 && fabs(v->volume + dV - v->V0) > v->epsvol) return TS_REJ_VOLUME;
    if (!isfinite(dE)) return TS_REJ_NONFINITE;
    if (metropolis_reject(dE, rng, u_fixed)) return TS_REJ_METROPOLIS;

    /* accepted: topology (reference §6.3, stars aligned with rings), then the caches */
    flip_rings(v, it, k, km, kp, j, lm, lp);
    for (int e = 0; e < 2; e++) {
        const int32_t t = tl[e];
        memcpy(m->tri[t], tnew[e], sizeof tnew[e]);
        copy_tri_fix(&v->tfix[t], &fn[e]);
        v->tarea[t] = gn[e].area;
        v->tvol[t] = gn[e].vol;
        if (angles_on) {
            memcpy(v->tafix[t], afn[e], sizeof afn[e]);
            memcpy(v->tangle[t], gn[e].angle, sizeof gn[e].angle);
        }
        if (p->stretch_on) v->estretch[t] = stretch[e];
    }
    for (int q = 0; q < 4; q++) {
        const int32_t u = quad[q];
        copy_star_fix(&v->vfix[u], &S[q]);
        flip_star_corners(v, u, lm, lp);
        vertex_commit(v, u, &g, q, angles_on);
    }
    m->bond[b][0] = km;
    m->bond[b][1] = kp;
    v->ebind[b] = ebind_new;
    update_edge_caches(v, b, it, k, km, kp, lm, lp, told[0], told[1]);
    v->volume += dV;
    v->total_area += dA;
    return TS_MOVE_ACCEPTED;
}

TS_HOT static ts_move_result flip(ts_vesicle *v, int32_t b, ts_rng *rng, double u_fixed, ts_move_info *info)
{
    ts_mesh *m = &v->m;
    const ts_params *p = &v->p;
    v->count.flip_attempts++;
    if (info) {
        info->dE = 0;
        info->work = 0;
        info->dx[0] = info->dx[1] = info->dx[2] = 0;
    }
    ts_move_result r = TS_MOVE_ACCEPTED;
    /* The cheap tests, valence floor and ceiling then the new bond's length, in the reference's
     * order: their outcome is cached in one byte per bond (v->bflip, ts_vesicle_bond_flip_status) and
     * kept by every accepted move, so the ~95% of attempts they reject read nothing else. The topology
     * test comes after the length test: every bond is at most dmax long, so an attempt that fails the
     * topology test passes the length test, and the cause counted is the same in either order. */
    const uint8_t st = v->bflip[b];
    r = ts_move_flip_cached(v, b);
    if (r != TS_MOVE_ACCEPTED) goto done;
    const int32_t *bq = v->bquad[b]; /* the bond's ends, as m->bond[b], and its opposite vertices */
    const int32_t it = bq[0], k = bq[1];
    int32_t wa = bq[2], wb = bq[3];
    /* Most of the lines a flip reads are those of the quad's four vertices, and in program order it
     * finds them one after another: ask for them all now, and for the bond's binding energy and row
     * (on large meshes the look-ahead's stages have asked already; docs/performance.md, rounds 6
     * and 7). */
    if (!v->look_ahead && !(st & TS_FLIP_UNDEFINED)) {
        ahead_vertex(v, it);
        ahead_vertex(v, k);
        ahead_vertex(v, wa);
        ahead_vertex(v, wb);
        ts_prefetch(&v->ebind[b]);
        ts_prefetch(m->bond[b]);
    }
    if (st & TS_FLIP_UNDEFINED) { /* inconsistent mesh: the tests from the ring, as the reference does */
        const int jj = ts_mesh_ring_index(m, it, k), nit = m->nn[it];
        wa = m->ring[it][jj > 0 ? jj - 1 : nit - 1];
        wb = m->ring[it][jj + 1 < nit ? jj + 1 : 0];
        if (m->nn[it] <= TS_MIN_VALENCE || m->nn[k] <= TS_MIN_VALENCE || m->nn[wa] >= TS_MAX_VALENCE ||
            m->nn[wb] >= TS_MAX_VALENCE) {
            r = TS_REJ_VALENCE;
            goto done;
        }
        const double *a = m->x[wa], *c = m->x[wb];
        double d0 = a[0] - c[0], d1 = a[1] - c[1], d2 = a[2] - c[2];
        if (d0 * d0 + d1 * d1 + d2 * d2 > p->dmax * p->dmax) {
            r = TS_REJ_BOND_LENGTH;
            goto done;
        }
    }
    if (ts_mesh_ring_index(m, wa, wb) >= 0) {
        r = TS_REJ_TOPOLOGY;
        goto done;
    }
    /* prevent_obtuse (reference §3.2): the two new triangles (it, wa, wb) and (k, wa, wb) stay acute */
    if (p->prevent_obtuse && (ts_tri_right_or_obtuse(m->x[it], m->x[wa], m->x[wb]) ||
                              ts_tri_right_or_obtuse(m->x[k], m->x[wa], m->x[wb]))) {
        r = TS_REJ_OBTUSE;
        goto done;
    }
    const int n_it = m->nn[it];
    const int j = ts_mesh_ring_index(m, it, k);
    const int jm = j > 0 ? j - 1 : n_it - 1, jp = j + 1 < n_it ? j + 1 : 0;
    const int32_t km = m->ring[it][jm], kp = m->ring[it][jp];
    const int32_t lm = m->star[it][jm]; /* (it, km, k) */
    const int32_t lp = m->star[it][j];  /* (it, k, kp) */
    if (!v->look_ahead) { /* and for the two triangles' rows, now that they are known */
        ahead_triangle(v, lm);
        ahead_triangle(v, lp);
    }
    const int32_t quad[4] = {it, k, km, kp};
    if (p->scheme == TS_SCHEME_COTAN && !v->reference_moves) {
        r = flip_eval_cotan(v, b, quad, lm, lp, j, rng, u_fixed, info);
        goto done;
    }
    /* Reference path (any scheme): change the topology and recompute the caches in place, restore
     * both from a backup if the flip is rejected. */
    const int32_t tl[2] = {lm, lp};
    const bool angles_on = ts_geom_needs_angles(v);
    row_backup rb[4];
    flip_backup fb;
    const double vol_m = v->tvol[lm], vol_p = v->tvol[lp], area_m = v->tarea[lm], area_p = v->tarea[lp];
    const double stretch_m = v->estretch[lm], stretch_p = v->estretch[lp];
    int32_t told[2][3];
    for (int q = 0; q < 4; q++) save_row(m, quad[q], &rb[q]);
    flip_backup_xfer(v, tl, quad, angles_on, &fb, true);
    memcpy(told[0], m->tri[lm], sizeof told[0]);
    memcpy(told[1], m->tri[lp], sizeof told[1]);
    const int32_t *trm = told[0], *trp = told[1];
    const double ebind_old = v->ebind[b];

    /* topology update (reference §6.3), keeping stars aligned with rings */
    flip_rings(v, it, k, km, kp, j, lm, lp);
    replace3(m->tri[lm], it, kp); /* (kp, km, k) */
    replace3(m->tri[lp], k, km);  /* (it, km, kp) */

    const bool ok_m = ts_geom_triangle_inline(v, lm), ok_p = ts_geom_triangle_inline(v, lp);
    const bool ok = ok_m && ok_p;
    if (ts_scheme_has_edges(v)) flip_edges(v, km, kp, quad);
    double dE = ok ? 0.0 : NAN; /* a degenerate new triangle is rejected as non-finite */
    if (p->scheme == TS_SCHEME_COTAN)
        flip_star_sums(v, tl, told, &fb, quad, angles_on);
    else
        for (int q = 0; q < 4; q++) ts_geom_vertex(v, quad[q]);
    for (int q = 0; q < 4; q++) {
        v->vr[quad[q]].ebend = ts_energy_bending(v, quad[q]);
        dE += v->vr[quad[q]].ebend - fb.ebend[q];
    }
    double ebind_new = ts_energy_binding(v, km, kp);
    dE += ebind_new - ebind_old;
    if (p->stretch_on) {
        v->estretch[lm] = ts_energy_stretching(v, v->tarea[lm]);
        v->estretch[lp] = ts_energy_stretching(v, v->tarea[lp]);
        dE += v->estretch[lm] + v->estretch[lp] - stretch_m - stretch_p;
    }
    double dV = v->tvol[lm] + v->tvol[lp] - vol_m - vol_p;
    double dA = v->tarea[lm] + v->tarea[lp] - area_m - area_p;
    if (p->pressure_on) dE -= p->pressure * dV;
    if (info) info->dE = dE;
    if (p->constarea == 2 && fabs(v->total_area + dA - v->A0) > v->epsarea) {
        r = TS_REJ_AREA;
        goto restore;
    }
    if (p->constvol == 2 && fabs(v->volume + dV - v->V0) > v->epsvol) {
        r = TS_REJ_VOLUME;
        goto restore;
    }
    if (!isfinite(dE)) {
        r = TS_REJ_NONFINITE;
        goto restore;
    }
    if (metropolis_reject(dE, rng, u_fixed)) {
        r = TS_REJ_METROPOLIS;
        goto restore;
    }
    m->bond[b][0] = km;
    m->bond[b][1] = kp;
    v->ebind[b] = ebind_new;
    update_edge_caches(v, b, it, k, km, kp, lm, lp, trm, trp);
    v->volume += dV;
    v->total_area += dA;
    goto done;

restore:
    /* Restore the topology and the backed-up caches of the two triangles and four vertices. */
    for (int q = 0; q < 4; q++) load_row(m, quad[q], &rb[q]);
    memcpy(m->tri[lm], told[0], sizeof told[0]);
    memcpy(m->tri[lp], told[1], sizeof told[1]);
    flip_backup_xfer(v, tl, quad, angles_on, &fb, false);
    if (ts_scheme_has_edges(v)) flip_edges(v, it, k, quad);
    v->estretch[lm] = stretch_m;
    v->estretch[lp] = stretch_p;
done:
    v->count.flip_result[r]++;
    return r;
}

ts_move_result ts_move_flip(ts_vesicle *v, int32_t b, ts_rng *rng, ts_move_info *info)
{
    return flip(v, b, rng, 0.0, info);
}

ts_move_result ts_move_flip_u(ts_vesicle *v, int32_t b, double u, ts_move_info *info)
{
    return flip(v, b, NULL, u, info);
}

/* ---- the sweep's flip attempts, with look-ahead prefetching ------------------------------------- */

/* At N = 50002 the state (50 MB) is larger than the caches, and the ~4% of flip attempts that pass the
 * cached tests each read some sixty lines scattered over it: the bond's quad, the four vertices'
 * rows, the two triangles' rows. In program order these are chains of dependent misses (bond ->
 * quad -> rings and stars -> triangles); such a flip took 3-4x as long as with its data in cache.
 * The bond an attempt draws is a function of the next random word, which ts_rng_peek reads without
 * drawing it, so the bonds of the attempts ahead are known: a word taken by a Metropolis draw in
 * between only makes a guess one attempt early. A ring of guesses, AHEAD_BOND attempts deep, and five
 * stages, each reading only lines an earlier one requested: the bond's cached-test byte
 * (AHEAD_BOND); if the tests pass, its quad (AHEAD_TEST); the quad's vertex rows (AHEAD_VERTICES);
 * the two triangles and the vertices across the quad's sides (AHEAD_TRIANGLES); the quads of the
 * triangles' other edges (AHEAD_EDGES). Prefetches change nothing but timing: same draws, same bits
 * (tests/unit/test_determinism.c). The stages cost a few nanoseconds per attempt, more than they
 * save while the state is served by the L3, so ts_vesicle_refresh turns them on only from
 * TS_LOOK_AHEAD_MIN_NV vertices (docs/performance.md, rounds 5 and 7). */
enum { AHEAD_RING = 64, AHEAD_BOND = 40, AHEAD_TEST = 28, AHEAD_VERTICES = 16, AHEAD_TRIANGLES = 6, AHEAD_EDGES = 2 };

/* The bonds that the attempts q + 1 .. q + AHEAD_BOND will draw (as far as known), by attempt modulo
 * AHEAD_RING. */
typedef struct flip_ring {
    int32_t bond[AHEAD_RING];
    int32_t tri[AHEAD_RING][2]; /* the bond's two triangles, found by the triangle stage, or -1 */
} flip_ring;

/* The guess of the bond that attempt q + d draws: the quotient of ts_rng_uniform_int from the peeked
 * word, up to rounding in the last place (one off at worst; harmless), or -1. */
static inline int32_t ahead_bond(const ts_vesicle *v, const ts_rng *rng, double inv, int d)
{
    uint32_t w;
    if (!ts_rng_peek(rng, d, &w)) return -1;
    const uint32_t b = (uint32_t)((double)w * inv);
    return b < (uint32_t)v->m.nb ? (int32_t)b : -1;
}

/* True if bond b's attempt will go past the cached tests (as far as they stand now). */
static inline bool ahead_passes(const ts_vesicle *v, int32_t b)
{
    return b >= 0 && !(v->bflip[b] & (TS_FLIP_VALENCE | TS_FLIP_FAR));
}

/* The five stages before attempt q (see above); a stage looks at the guess for the attempt its
 * distance ahead. */
TS_INLINE void ahead_step(const ts_vesicle *v, const ts_rng *rng, double inv, int32_t q, flip_ring *a)
{
    const ts_mesh *m = &v->m;
    const int32_t nb0 = ahead_bond(v, rng, inv, AHEAD_BOND);
    a->bond[(q + AHEAD_BOND) % AHEAD_RING] = nb0;
    if (nb0 >= 0) ts_prefetch(&v->bflip[nb0]);
    const int32_t b1 = a->bond[(q + AHEAD_TEST) % AHEAD_RING];
    if (ahead_passes(v, b1)) ts_prefetch(v->bquad[b1]);
    const int32_t b2 = a->bond[(q + AHEAD_VERTICES) % AHEAD_RING];
    if (ahead_passes(v, b2)) {
        const int32_t *quad = v->bquad[b2];
        for (int u = 0; u < 4; u++)
            if (quad[u] >= 0) ahead_vertex(v, quad[u]);
    }
    const int32_t b3 = a->bond[(q + AHEAD_TRIANGLES) % AHEAD_RING];
    int32_t *t3 = a->tri[(q + AHEAD_TRIANGLES) % AHEAD_RING];
    t3[0] = t3[1] = -1;
    if (ahead_passes(v, b3)) {
        const int32_t *quad = v->bquad[b3];
        const bool defined = quad[0] >= 0 && quad[1] >= 0 && quad[2] >= 0 && quad[3] >= 0;
        const int j = defined ? ts_mesh_ring_index(m, quad[0], quad[1]) : -1;
        if (j >= 0) {
            const int32_t it = quad[0], n = m->nn[it];
            t3[0] = m->star[it][j > 0 ? j - 1 : n - 1];
            t3[1] = m->star[it][j];
            ahead_triangle(v, t3[0]);
            ahead_triangle(v, t3[1]);
            ts_prefetch(&v->ebind[b3]);
            ts_prefetch(m->bond[b3]);
            /* The vertices across the quad's four sides, whose valence and position the sides' new flip
             * tests read when the flip is accepted (update_edge_caches): two places around it from k,
             * and around k from it, in the rings the vertex stage requested. */
            const int32_t k = quad[1], nk = m->nn[k];
            const int jk = ts_mesh_ring_index(m, k, it);
            if (jk >= 0) {
                const int32_t *ri = m->ring[it], *rk = m->ring[k];
                const int32_t far[4] = {ri[j >= 2 ? j - 2 : j - 2 + n], ri[j + 2 < n ? j + 2 : j + 2 - n],
                                        rk[jk >= 2 ? jk - 2 : jk - 2 + nk], rk[jk + 2 < nk ? jk + 2 : jk + 2 - nk]};
                for (int u = 0; u < 4; u++) {
                    ts_prefetch(m->x[far[u]]);
                    ts_prefetch(&m->nn[far[u]]);
                }
            }
        }
    }
    /* the quads of the four sides, which an accepted flip updates (update_edge_caches) */
    const int32_t *t4 = a->tri[(q + AHEAD_EDGES) % AHEAD_RING];
    if (t4[0] >= 0)
        for (int e = 0; e < 2; e++)
            for (int c = 0; c < 3; c++) {
                const int32_t side = v->tbond[t4[e]][c];
                if (side >= 0) ts_prefetch(v->bquad[side]);
            }
}

TS_HOT void ts_move_flips(ts_vesicle *v, int32_t attempts, ts_rng *rng)
{
    const uint32_t nb = (uint32_t)v->m.nb;
    if (!v->look_ahead) {
        for (int32_t q = 0; q < attempts; q++) ts_move_flip_sweep(v, (int32_t)ts_rng_uniform_int(rng, nb), rng);
        return;
    }
    const double inv = 1.0 / (double)(0xffffffffu / nb);
    flip_ring a;
    for (int d = 0; d < AHEAD_BOND; d++) a.bond[d] = ahead_bond(v, rng, inv, d);
    for (int d = 0; d < AHEAD_RING; d++) a.tri[d][0] = a.tri[d][1] = -1;
    for (int32_t q = 0; q < attempts; q++) {
        ahead_step(v, rng, inv, q, &a);
        ts_move_flip_sweep(v, (int32_t)ts_rng_uniform_int(rng, nb), rng);
    }
}

/* ---- the sweep's vertex moves, with look-ahead prefetching -------------------------------------- */

/* The vertex sweep walks the vertices in index order, but a move reads its star triangles' rows and
 * its ring's sums, positions and energies, which lie in other layers of the bipyramid's numbering:
 * some sixty streams, more than the hardware prefetchers follow. With v->look_ahead the sweep asks
 * for those lines VERTEX_AHEAD vertices ahead, for the vertex's own rows twice as far ahead and, half
 * as far, for the quads an accepted move updates (0.79x the vertex phase's time at N = 50002; 1.04x at
 * N = 502, where everything is cached). */
enum { VERTEX_AHEAD = 6 };

/* Vertex i's own rows, which ahead_vertex_move reads VERTEX_AHEAD vertices later: in index order, but
 * the hardware brought them only as far as the L2. */
TS_INLINE void ahead_vertex_rows(const ts_vesicle *v, int32_t i)
{
    const ts_mesh *m = &v->m;
    prefetch_span(m->ring[i], sizeof m->ring[i]);
    prefetch_span(m->star[i], sizeof m->star[i]);
    const char *l = (const char *)v->grid.list[i]; /* 96 bytes */
    ts_prefetch(l);
    ts_prefetch(l + 64);
    ts_prefetch(l + sizeof v->grid.list[i] - 1);
}

TS_INLINE void ahead_vertex_move(const ts_vesicle *v, int32_t i)
{
    const ts_mesh *m = &v->m;
    const int n = m->nn[i];
    for (int j = 0; j < n; j++) {
        const int32_t t = m->star[i][j], k = m->ring[i][j];
        const char *f = (const char *)&v->tfix[t]; /* 128 bytes on a 64-byte boundary */
        ts_prefetch(f);
        ts_prefetch(f + 64);
        ts_prefetch(m->tri[t]);
        ts_prefetch(&v->tvol[t]);
        ts_prefetch(&v->tarea[t]);
        ts_prefetch(v->tbond[t]);
        ts_prefetch(&v->vfix[k]); /* 64 bytes on a 64-byte boundary */
        ts_prefetch(m->x[k]);
        ts_prefetch(&v->vr[k]); /* 64 bytes on a 64-byte boundary */
    }
    /* an active vertex's force and accepted force direction, which lie in rows the hardware does not
     * follow when only some vertices read them (docs/performance.md, round 7) */
    if (v->type[i] & TS_TYPE_ACTIVE) {
        ts_prefetch(&v->f[i]);
        prefetch_span(v->fdir[i], sizeof v->fdir[i]);
    }
}

/* The quads of the bonds opposite i in its star, whose flip length tests an accepted move of i
 * updates (vertex_accept), from the edge rows ahead_vertex_move requested. */
TS_INLINE void ahead_vertex_bonds(const ts_vesicle *v, int32_t i)
{
    const int32_t *star = v->m.star[i];
    const uint8_t *sc = v->scorner[i];
    for (int j = 0; j < v->m.nn[i]; j++) {
        const int32_t e = v->tbond[star[j]][sc[j]];
        if (e >= 0) ts_prefetch(v->bquad[e]);
    }
}

/* The sweep draws the proposals of PROPOSAL_BLOCK vertices at once, then moves them in index order
 * (each move draws its Metropolis uniform as it goes). A proposal does not depend on the state, so
 * drawing it earlier leaves every move's law as it was; only the order of the draws in the stream
 * changes (new trajectories in round 11, the same ensemble: unit.slow_equivalence). It takes the
 * proposal's chain of draws and its square root off the path to the bond-length test, whose branch
 * can then resolve early: 1.035-1.062x the sweep at nshell 30 against the same code without it
 * (docs/performance.md, round 11). */
enum { PROPOSAL_BLOCK = 256 };

TS_HOT void ts_move_vertices(ts_vesicle *v, ts_rng *rng)
{
    const int32_t nv = v->m.nv;
    const double step = v->p.stepsize;
    double dx[PROPOSAL_BLOCK][3];
    for (int32_t i0 = 0; i0 < nv; i0 += PROPOSAL_BLOCK) {
        const int32_t n = nv - i0 < PROPOSAL_BLOCK ? nv - i0 : PROPOSAL_BLOCK;
        for (int32_t k = 0; k < n; k++) ts_move_proposal(rng, step, dx[k]);
        if (!v->look_ahead) {
            for (int32_t k = 0; k < n; k++) vertex_move(v, i0 + k, dx[k], rng, 0.0, NULL);
            continue;
        }
        for (int32_t k = 0; k < n; k++) {
            const int32_t i = i0 + k;
            if (i + 2 * VERTEX_AHEAD < nv) ahead_vertex_rows(v, i + 2 * VERTEX_AHEAD);
            if (i + VERTEX_AHEAD < nv) ahead_vertex_move(v, i + VERTEX_AHEAD);
            if (i + VERTEX_AHEAD / 2 < nv) ahead_vertex_bonds(v, i + VERTEX_AHEAD / 2);
            vertex_move(v, i, dx[k], rng, 0.0, NULL);
        }
    }
}
