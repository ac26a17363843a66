/* SPDX-License-Identifier: GPL-3.0-or-later
 * vesicle: allocation, creation from parameters (bipyramid + CMC placement) and full refresh. */
#include "vesicle.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "force.h"
#include "geometry.h"
#include "rng.h"
#include "schemes.h"

int ts_vesicle_alloc(ts_vesicle *v, const ts_params *p, int32_t nv)
{
    memset(v, 0, sizeof *v);
    v->p = *p;
    if (v->p.nspecies == 0) ts_params_legacy_species(&v->p);
    if (ts_mesh_alloc(&v->m, nv) != 0) return -1;
    size_t n = (size_t)nv, nt = (size_t)v->m.nt, nb = (size_t)v->m.nb;
    v->species = calloc(n, 1);
    v->type = calloc(n, 1);
    v->w = calloc(n, sizeof(double));
    v->f = calloc(n, sizeof(double));
    v->kappa2 = calloc(n, sizeof(double));
    v->adw = calloc(n, sizeof(double));
    v->vr = aligned_alloc(64, n * sizeof *v->vr); /* 64-byte records: n * 64 is a multiple of 64 */
    if (v->vr) memset(v->vr, 0, n * sizeof *v->vr);
    v->gauss = calloc(n, sizeof(double));
    v->fdir = calloc(n, sizeof *v->fdir);
    v->eadh = calloc(n, sizeof(double));
    v->scorner = calloc(n, sizeof *v->scorner);
    v->tnormal = calloc(nt, sizeof *v->tnormal);
    v->tarea = calloc(nt, sizeof(double));
    v->tvol = calloc(nt, sizeof(double));
    v->tangle = calloc(nt, sizeof *v->tangle);
    /* fixed-point rows on 64-byte boundaries (aligned_alloc needs a multiple of the alignment: both
     * records are multiples of 64 bytes) */
    v->tfix = aligned_alloc(64, nt * sizeof *v->tfix);
    if (v->tfix) memset(v->tfix, 0, nt * sizeof *v->tfix);
    v->tafix = calloc(nt, sizeof *v->tafix);
    v->vfix = aligned_alloc(64, n * sizeof *v->vfix);
    if (v->vfix) memset(v->vfix, 0, n * sizeof *v->vfix);
    v->estretch = calloc(nt, sizeof(double));
    v->tedge = calloc(nt, sizeof *v->tedge);
    v->ebind = calloc(nb, sizeof(double));
    v->bquad = calloc(nb, sizeof *v->bquad);
    v->bflip = calloc(nb, 1);
    v->tbond = calloc(nt, sizeof *v->tbond);
    v->fws = ts_force_ws_create(nv);
    if (!v->species || !v->type || !v->vr || !v->w || !v->f || !v->kappa2 || !v->adw ||
        !v->gauss || !v->fdir || !v->eadh || !v->scorner ||
        !v->tnormal || !v->tarea || !v->tvol || !v->tangle || !v->tfix || !v->tafix || !v->vfix || !v->estretch || !v->tedge || !v->ebind || !v->bquad || !v->bflip || !v->tbond ||
        !v->fws) {
        ts_vesicle_free(v);
        return -1;
    }
    double l = 0.5 * (v->p.dmax + 1.0);
    v->stretch_a0 = sqrt(3.0) / 4.0 * l * l;
    return 0;
}

void ts_vesicle_free(ts_vesicle *v)
{
    if (!v) return;
    ts_mesh_free(&v->m);
    free(v->species);
    free(v->type);
    free(v->vr);
    free(v->w);
    free(v->f);
    free(v->kappa2);
    free(v->adw);
    free(v->gauss);
    free(v->fdir);
    free(v->eadh);
    free(v->scorner);
    free(v->tnormal);
    free(v->tarea);
    free(v->tvol);
    free(v->tangle);
    free(v->tfix);
    free(v->tafix);
    free(v->vfix);
    free(v->estretch);
    free(v->tedge);
    free(v->ebind);
    free(v->bquad);
    free(v->bflip);
    free(v->tbond);
    ts_force_ws_destroy(v->fws);
    ts_spatial_free(&v->grid);
    memset(v, 0, sizeof *v);
}

void ts_vesicle_set_species(ts_vesicle *v, int32_t i, int s)
{
    const ts_species *sp = &v->p.species[s];
    v->species[i] = (uint8_t)s;
    v->type[i] = sp->type;
    v->vr[i].c0 = sp->c0;
    v->w[i] = sp->w;
    v->f[i] = sp->f;
    v->vr[i].kappa = sp->kappa;
    v->kappa2[i] = sp->kappa2;
    v->adw[i] = sp->adhesion;
}

/* Bond of every triangle edge and the two wings of every bond, from the rings, triangles and bonds.
 * Entries that an inconsistent topology leaves undefined are -1 (the flip then takes its slow path;
 * such a mesh fails ts_mesh_validate anyway). 0 on success, -1 on OOM. */
static int build_edge_caches(ts_vesicle *v)
{
    const ts_mesh *m = &v->m;
    int32_t (*slot_bond)[TS_MAX_VALENCE] = malloc(sizeof *slot_bond * (size_t)m->nv);
    if (!slot_bond) return -1;
    for (int32_t i = 0; i < m->nv; i++)
        for (int j = 0; j < TS_MAX_VALENCE; j++) slot_bond[i][j] = -1;
    for (int32_t b = 0; b < m->nb; b++) {
        int32_t p = m->bond[b][0], q = m->bond[b][1];
        v->bquad[b][0] = p, v->bquad[b][1] = q, v->bquad[b][2] = v->bquad[b][3] = -1;
        if (p < 0 || q < 0 || p >= m->nv || q >= m->nv) continue;
        int jp = ts_mesh_ring_index(m, p, q), jq = ts_mesh_ring_index(m, q, p);
        if (jp >= 0) slot_bond[p][jp] = b;
        if (jq >= 0) slot_bond[q][jq] = b;
    }
    for (int32_t t = 0; t < m->nt; t++) {
        const int32_t *T = m->tri[t];
        for (int c = 0; c < 3; c++) {
            int32_t u = T[(c + 1) % 3], w = T[(c + 2) % 3];
            int j = u >= 0 && u < m->nv && w >= 0 && w < m->nv ? ts_mesh_ring_index(m, u, w) : -1;
            int32_t b = j < 0 ? -1 : slot_bond[u][j];
            v->tbond[t][c] = b;
            if (b >= 0 && v->bquad[b][3] < 0) v->bquad[b][v->bquad[b][2] < 0 ? 2 : 3] = T[c];
        }
    }
    free(slot_bond);
    for (int32_t b = 0; b < m->nb; b++) v->bflip[b] = ts_vesicle_bond_flip_status(v, b);
    return 0;
}

int ts_vesicle_check_caches(const ts_vesicle *v, const char **why)
{
    const char *dummy;
    if (!why) why = &dummy;
    *why = "consistent";
    const ts_mesh *m = &v->m;
    for (int32_t t = 0; t < m->nt; t++) {
        const int32_t *T = m->tri[t];
        for (int c = 0; c < 3; c++) {
            if (v->tbond[t][c] < 0) return *why = "tbond undefined", 1;
            const int32_t *B = m->bond[v->tbond[t][c]];
            int32_t u = T[(c + 1) % 3], w = T[(c + 2) % 3];
            if (!((B[0] == u && B[1] == w) || (B[0] == w && B[1] == u))) return *why = "tbond is not the opposite edge", 1;
            const int32_t *Q = v->bquad[v->tbond[t][c]];
            if (Q[2] != T[c] && Q[3] != T[c]) return *why = "bquad misses a triangle corner", 2;
        }
    }
    for (int32_t b = 0; b < m->nb; b++) {
        const int32_t *Q = v->bquad[b];
        if (Q[0] != m->bond[b][0] || Q[1] != m->bond[b][1]) return *why = "bquad ends differ from the bond", 6;
        if (v->bflip[b] != ts_vesicle_bond_flip_status(v, b)) return *why = "bflip is stale", 7;
    }
    /* corner rows and star corners: a copy recomputed from the positions must have the same bits */
    ts_tri_fix f;
    int64_t afix[3];
    ts_tri_geom g;
    for (int32_t t = 0; t < m->nt; t++) {
        const int32_t *T = m->tri[t];
        ts_geom_tri_compute(m->x[T[0]], m->x[T[1]], m->x[T[2]], false, &g, &f, afix);
        if (memcmp(&f, &v->tfix[t], sizeof f) != 0) return *why = "tfix differs from a recomputation", 3;
        if ((v->p.scheme != TS_SCHEME_COTAN && memcmp(g.normal, v->tnormal[t], sizeof g.normal) != 0) ||
            g.area != v->tarea[t] || g.vol != v->tvol[t])
            return *why = "triangle cache differs from a recomputation", 4;
    }
    for (int32_t i = 0; i < m->nv; i++)
        for (int j = 0; j < m->nn[i]; j++)
            if (v->scorner[i][j] != ts_geom_corner_of(m->tri[m->star[i][j]], i)) return *why = "scorner is stale", 5;
    if (v->p.scheme == TS_SCHEME_COTAN)
        for (int32_t i = 0; i < m->nv; i++) {
            ts_star_fix S;
            ts_geom_star_sum(v, i, &S);
            if (memcmp(&S, &v->vfix[i], sizeof S) != 0) return *why = "vfix is not the sum of its star", 9;
        }
    if (ts_scheme_has_edges(v) && ts_scheme_check_edges(v) != 0) return *why = "tedge differs from a recomputation", 8;
    return 0;
}

int ts_vesicle_refresh(ts_vesicle *v)
{
    if (build_edge_caches(v) != 0) return -1;
    v->look_ahead = v->m.nv >= TS_LOOK_AHEAD_MIN_NV;
    ts_energy_full(v, NULL);
    v->fz_total = 0.0;
    for (int32_t i = 0; i < v->m.nv; i++)
        if (v->type[i] & TS_TYPE_ACTIVE) v->fz_total += v->f[i] * v->fdir[i][2];
    return ts_spatial_build(&v->grid, (const double (*)[3])v->m.x, v->m.nv, 1.0, v->p.stepsize);
}

void ts_vesicle_set_targets(ts_vesicle *v)
{
    v->V0 = v->volume;
    v->A0 = v->total_area;
    double nt = (double)v->m.nt;
    /* reference §4.5 */
    v->epsvol = 4.0 * sqrt(2.0 * 3.14159265358979323846) / pow(3.0, 0.75) * v->V0 / pow(nt, 1.5);
    v->epsarea = v->A0 / nt;
}

int ts_vesicle_create(ts_vesicle *v, const ts_params *p, ts_rng *rng)
{
    if (p->nshell < 1) return -2;
    int32_t nv = 5 * p->nshell * p->nshell + 2;
    ts_params q = *p;
    if (q.nspecies == 0) ts_params_legacy_species(&q);
    int64_t total = 0;
    for (int s = 1; s < q.nspecies; s++) {
        if (q.species_count[s] < 0) return -2;
        total += q.species_count[s];
    }
    if (total > nv) return -2;
    memset(v, 0, sizeof *v);
    /* allocate through the mesh builder, then the rest */
    ts_mesh m;
    if (ts_mesh_bipyramid(&m, q.nshell) != 0) return -1;
    if (ts_vesicle_alloc(v, &q, nv) != 0) {
        ts_mesh_free(&m);
        return -1;
    }
    ts_mesh_free(&v->m);
    v->m = m;
    for (int32_t i = 0; i < nv; i++) ts_vesicle_set_species(v, i, 0);
    /* CMC placement (reference §1.2 with FIX D1): Fisher-Yates shuffle with the run's generator;
     * the first count[1] shuffled indices get species 1, the next count[2] species 2, ... */
    int32_t *perm = malloc(sizeof(int32_t) * (size_t)nv);
    if (!perm) {
        ts_vesicle_free(v);
        return -1;
    }
    for (int32_t i = 0; i < nv; i++) perm[i] = i;
    for (int32_t i = nv - 1; i >= 1; i--) {
        int32_t j = (int32_t)ts_rng_uniform_int(rng, (uint32_t)i + 1);
        int32_t t = perm[i];
        perm[i] = perm[j];
        perm[j] = t;
    }
    int32_t k = 0;
    for (int s = 1; s < q.nspecies; s++)
        for (int c = 0; c < q.species_count[s]; c++) ts_vesicle_set_species(v, perm[k++], s);
    free(perm);
    if (ts_vesicle_refresh(v) != 0) {
        ts_vesicle_free(v);
        return -1;
    }
    /* initial force directions, so that outputs show them before the first accepted move */
    for (int32_t i = 0; i < nv; i++) {
        double d[3];
        if (ts_energy_force_direction(v, i, d)) v->fdir[i][0] = d[0], v->fdir[i][1] = d[1], v->fdir[i][2] = d[2];
    }
    if (ts_vesicle_refresh(v) != 0) {
        ts_vesicle_free(v);
        return -1;
    }
    ts_vesicle_set_targets(v);
    return 0;
}
