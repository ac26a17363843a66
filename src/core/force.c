/* SPDX-License-Identifier: GPL-3.0-or-later
 * force: the direction of the active force of a CMC vertex and its inhibition factor
 * (reference-model.md §8, docs/physics-forces.md). One function of the vertex and its neighbourhood,
 * evaluated on the current caches (during a vertex move: the trial-position normals of the vertex and its
 * first ring). The model is that of the vertex's species. Only the models a species uses cost anything:
 * 0 reads one normal, 1-3 one ring, 16/17 the Vicsek cluster within r hops. Allocates nothing. */
#include "force.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"

ts_force_ws *ts_force_ws_create(int32_t nv)
{
    if (nv < 1) return NULL;
    ts_force_ws *ws = calloc(1, sizeof *ws);
    if (!ws) return NULL;
    ws->nv = nv;
    ws->epoch = 0;
    ws->mark = calloc((size_t)nv, sizeof *ws->mark);
    ws->queue = calloc((size_t)nv, sizeof *ws->queue);
    if (!ws->mark || !ws->queue) {
        ts_force_ws_destroy(ws);
        return NULL;
    }
    return ws;
}

void ts_force_ws_destroy(ts_force_ws *ws)
{
    if (!ws) return;
    free(ws->mark);
    free(ws->queue);
    free(ws);
}

/* A fresh epoch for a search; on wrap-around (after 2^32 searches) the marks are cleared once. */
static uint32_t next_epoch(ts_force_ws *ws)
{
    if (++ws->epoch == 0) {
        memset(ws->mark, 0, sizeof *ws->mark * (size_t)ws->nv);
        ws->epoch = 1;
    }
    return ws->epoch;
}

/* Breadth-first search of reference §8.5 from vertex i over the membrane graph: layers d = 1, 2, ...
 * while d <= radius (a real comparison, so 4.5 gives layers 1-4), entering only vertices with the
 * vicsek bit, each once, stopping when a layer adds nothing. Accumulates sum += w_d n_j over the visited
 * vertices (w_d = 1/d if inverse, else 1), in the order they are found. The visited vertices end up in
 * ws->queue[0..count); hops[k] (if not NULL) gets the layer of queue[k]. Returns count.
 * Cost: O(sum of the valences of the visited vertices) <= TS_MAX_VALENCE (cluster size within r hops + 1). */
static int32_t vicsek_search(const ts_vesicle *v, int32_t i, double radius, bool inverse, double sum[3],
                             int32_t *hops)
{
    const ts_mesh *m = &v->m;
    ts_force_ws *ws = v->fws;
    const uint32_t ep = next_epoch(ws);
    uint32_t *mark = ws->mark;
    int32_t *queue = ws->queue;
    const uint8_t *type = v->type;
    double s0 = 0, s1 = 0, s2 = 0;
    mark[i] = ep;
    int32_t begin = 0, end = 0, tail = 0; /* queue[begin..end): the previous layer */
    for (int32_t d = 1; (double)d <= radius; d++) {
        const double wd = inverse ? 1.0 / (double)d : 1.0;
        const int32_t *from = d == 1 ? &i : queue + begin;
        const int32_t nfrom = d == 1 ? 1 : end - begin;
        const int32_t start = tail;
        for (int32_t q = 0; q < nfrom; q++) {
            const int32_t u = from[q];
            const int nn = m->nn[u];
            const int32_t *ring = m->ring[u];
            for (int k = 0; k < nn; k++) {
                const int32_t j = ring[k];
                if (mark[j] == ep || !(type[j] & TS_TYPE_VICSEK)) continue;
                mark[j] = ep;
                if (hops) hops[tail] = d;
                queue[tail++] = j;
                s0 += wd * v->vr[j].normal[0];
                s1 += wd * v->vr[j].normal[1];
                s2 += wd * v->vr[j].normal[2];
            }
        }
        if (tail == start) break; /* the layer added nothing: the cluster is exhausted */
        begin = start;
        end = tail;
    }
    sum[0] = s0;
    sum[1] = s1;
    sum[2] = s2;
    return tail;
}

bool ts_force_vicsek_applies(const ts_vesicle *v, int32_t i)
{
    const ts_species *sp = &v->p.species[v->species[i]];
    return (sp->force_model == TS_FORCE_VICSEK || sp->force_model == TS_FORCE_VICSEK_INVERSE) &&
           (v->type[i] & TS_TYPE_VICSEK) && fabs(sp->vicsek_strength) > 1e-15 && fabs(sp->vicsek_radius) > 1e-15;
}

int32_t ts_force_vicsek_cluster(const ts_vesicle *v, int32_t i, int32_t *out, int32_t *hops, double sum[3])
{
    const ts_species *sp = &v->p.species[v->species[i]];
    double s[3];
    int32_t n = vicsek_search(v, i, sp->vicsek_radius, sp->force_model == TS_FORCE_VICSEK_INVERSE, s, hops);
    if (out) memcpy(out, v->fws->queue, sizeof *out * (size_t)n);
    if (sum) memcpy(sum, s, sizeof s);
    return n;
}

/* Does neighbour j inhibit the force of models 2 and 3? REF: j is concave (c0 < -1e-15); a species may
 * instead declare all its vertices inhibiting or not (ts_species.inhibitor). */
static inline bool inhibits(const ts_vesicle *v, int32_t j)
{
    switch (v->p.species[v->species[j]].inhibitor) {
    case TS_INHIBITOR_YES:
        return true;
    case TS_INHIBITOR_NO:
        return false;
    default:
        return v->vr[j].c0 < -1e-15;
    }
}

bool ts_energy_force_direction(const ts_vesicle *v, int32_t i, double dir[3])
{
    if (!ts_energy_force_on(v, i)) return false;
    const ts_mesh *m = &v->m;
    const ts_species *sp = &v->p.species[v->species[i]];
    const double *n = v->vr[i].normal;
    double g = 1.0;
    int nn = m->nn[i];
    switch (sp->force_model) {
    case TS_FORCE_NONACTIVE_FRACTION: { /* REF model 1 (D9): fraction of neighbours without the active bit */
        int c = 0;
        for (int j = 0; j < nn; j++) c += !(v->type[m->ring[i][j]] & TS_TYPE_ACTIVE);
        g = (double)c / nn;
        break;
    }
    case TS_FORCE_PROPORTIONAL: { /* paper Eq. 4: fraction of non-inhibiting neighbours */
        int c = 0;
        for (int j = 0; j < nn; j++) c += !inhibits(v, m->ring[i][j]);
        g = (double)c / nn;
        break;
    }
    case TS_FORCE_DISABLING: /* paper Eq. 5: off if any neighbour inhibits */
        for (int j = 0; j < nn; j++)
            if (inhibits(v, m->ring[i][j])) {
                g = 0.0;
                break;
            }
        break;
    case TS_FORCE_VICSEK:
    case TS_FORCE_VICSEK_INVERSE: { /* paper Eq. 6/10: S = n_i + s sum_j w_j n_j, e = S/|S|, g = 1 */
        if (!ts_force_vicsek_applies(v, i)) break;
        double sum[3];
        vicsek_search(v, i, sp->vicsek_radius, sp->force_model == TS_FORCE_VICSEK_INVERSE, sum, NULL);
        const double s = sp->vicsek_strength;
        const double S[3] = {n[0] + s * sum[0], n[1] + s * sum[1], n[2] + s * sum[2]};
        const double len = sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2]);
        /* FIX (§8.5, D3): a vanishing or non-finite sum has no direction; use the vertex normal */
        if (!(len > TS_VICSEK_MIN_NORM) || !isfinite(len)) break;
        dir[0] = S[0] / len;
        dir[1] = S[1] / len;
        dir[2] = S[2] / len;
        return true;
    }
    default: /* TS_FORCE_NORMAL */
        break;
    }
    dir[0] = g * n[0];
    dir[1] = g * n[1];
    dir[2] = g * n[2];
    return true;
}
