/* SPDX-License-Identifier: GPL-3.0-or-later
 * measures: one pass over the vertices (cluster sizes, bending split, adhesion) and one over the bonds
 * (boundary dual edges, CMC-CMC bond counts by species pair) after the cluster labelling of clusters.c;
 * O(N) with the valence bounded. Workspace layout: int32_t label[nv], int32_t size[nv] (the labelling's
 * stack, free once it returns), double boundary[nv] (per cluster). */
#include "measures.h"

#include <math.h>
#include <string.h>

#include "energy.h"

size_t ts_measures_workspace_size(int32_t nv)
{
    if (nv < 0) nv = 0;
    return (size_t)nv * (2 * sizeof(int32_t) + sizeof(double));
}

/* Cotangent of the corner at c of the triangle (a, b, c): (a - c).(b - c) / |(a - c) x (b - c)|. */
static double cot_at(const double *a, const double *b, const double *c)
{
    const double u[3] = {a[0] - c[0], a[1] - c[1], a[2] - c[2]};
    const double w[3] = {b[0] - c[0], b[1] - c[1], b[2] - c[2]};
    const double x[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double s = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    return (u[0] * w[0] + u[1] * w[1] + u[2] * w[2]) / s;
}

double ts_measures_dual_edge(const ts_mesh *m, int32_t a, int32_t b)
{
    const int j = ts_mesh_ring_index(m, a, b);
    if (j < 0) return NAN;
    const int nn = m->nn[a];
    const int32_t c = m->ring[a][(j + nn - 1) % nn], d = m->ring[a][(j + 1) % nn];
    const double *xa = m->x[a], *xb = m->x[b];
    const double e[3] = {xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]};
    const double len = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    const double l = 0.5 * len * (cot_at(xa, xb, m->x[c]) + cot_at(xa, xb, m->x[d]));
    return isfinite(l) ? l : NAN;
}

static double segregation(int64_t same, int64_t total)
{
    return total > 0 ? 2.0 * (double)same / (double)total - 1.0 : NAN;
}

int32_t ts_measures_compute(const ts_vesicle *v, void *ws, ts_measures *out, ts_cluster_record *rec,
                            int32_t cap)
{
    const ts_mesh *m = &v->m;
    const int32_t nv = m->nv;
    const uint8_t *sp = v->species;
    int32_t *label = ws, *size = label + nv;
    double *lp = (double *)(void *)(label + 2 * (size_t)nv);

    memset(out, 0, sizeof *out);
    ts_clusters(m, sp, label, &out->cl);
    const int32_t nc = out->cl.nclusters;
    const int32_t nrec = rec ? (cap < nc ? (cap > 0 ? cap : 0) : nc) : 0;
    for (int32_t c = 0; c < nc; c++) size[c] = 0, lp[c] = 0.0;
    for (int32_t c = 0; c < nrec; c++) {
        memset(&rec[c], 0, sizeof rec[c]);
        rec[c].id = c;
    }

    /* vertices: cluster sizes, bending split, adhesion, and the records' sums */
    const bool adhesion = v->p.adhesion_on && v->p.adhesion_model != TS_ADH_NONE;
    double eb_bare = 0.0, eb_cmc = 0.0;
    int32_t nadh = 0;
    for (int32_t i = 0; i < nv; i++) {
        const int32_t c = label[i];
        if (c >= 0) {
            size[c]++;
            eb_cmc += v->vr[i].ebend;
        } else {
            eb_bare += v->vr[i].ebend;
        }
        if (adhesion) nadh += ts_energy_adhered(v, i, m->x[i]);
        if (c < 0 || c >= nrec) continue;
        ts_cluster_record *r = &rec[c];
        r->size++;
        if (sp[i] < TS_MAX_SPECIES) r->species_count[sp[i]]++;
        for (int k = 0; k < 3; k++) r->centroid[k] += m->x[i][k];
        double dir[3];
        if (ts_energy_force_direction(v, i, dir)) {
            const double f = v->f[i];
            r->force_sum += f * sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
            for (int k = 0; k < 3; k++) r->force_vec[k] += f * dir[k];
        }
    }

    /* bonds: boundary dual edges, CMC-CMC bonds by species pair */
    for (int32_t b = 0; b < m->nb; b++) {
        const int32_t p = m->bond[b][0], q = m->bond[b][1];
        const unsigned sa = sp[p], sb = sp[q];
        if (sa != 0 && sb != 0) {
            if (sa < TS_MAX_SPECIES && sb < TS_MAX_SPECIES) {
                out->nbond[sa][sb]++;
                if (sa != sb) out->nbond[sb][sa]++;
            }
            out->cmc_bonds++;
            const int32_t c = label[p];
            if (c < nrec) {
                rec[c].cmc_bonds++;
                rec[c].same_bonds += sa == sb;
            }
        } else if (sa != 0 || sb != 0) {
            const int32_t c = label[sa != 0 ? p : q];
            lp[c] += ts_measures_dual_edge(m, p, q);
        }
    }

    /* summaries */
    double sum_ratio = 0.0, total = 0.0;
    int32_t multi = 0;
    for (int32_t c = 0; c < nc; c++) {
        total += lp[c];
        if (size[c] > 1) {
            multi++;
            sum_ratio += lp[c] / (double)size[c];
        }
    }
    out->nclusters_multi = multi;
    out->boundary_total = total;
    out->lbar_p = multi ? sum_ratio / (double)multi : NAN;
    out->largest_share = out->cl.ncmc ? (double)out->cl.largest / (double)out->cl.ncmc : NAN;

    int64_t same = 0;
    for (int a = 1; a < TS_MAX_SPECIES; a++) same += out->nbond[a][a];
    out->S = segregation(same, out->cmc_bonds);
    for (int a = 0; a < TS_MAX_SPECIES; a++)
        for (int b = 0; b < TS_MAX_SPECIES; b++) {
            if (a == 0 || b == 0 || a == b) {
                out->S_pair[a][b] = NAN;
                continue;
            }
            const int64_t s2 = out->nbond[a][a] + out->nbond[b][b];
            out->S_pair[a][b] = segregation(s2, s2 + out->nbond[a][b]);
        }

    out->nadhered = nadh;
    out->adhered_fraction = adhesion && nv > 0 ? (double)nadh / (double)nv : NAN;
    out->ebend_bare = eb_bare;
    out->ebend_cmc = eb_cmc;

    for (int32_t c = 0; c < nrec; c++) {
        ts_cluster_record *r = &rec[c];
        for (int k = 0; k < 3; k++) r->centroid[k] /= (double)r->size;
        r->boundary = lp[c];
        r->force_norm = sqrt(r->force_vec[0] * r->force_vec[0] + r->force_vec[1] * r->force_vec[1] +
                             r->force_vec[2] * r->force_vec[2]);
        r->S = segregation(r->same_bonds, r->cmc_bonds);
    }
    return nc;
}
