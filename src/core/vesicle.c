/* SPDX-License-Identifier: GPL-3.0-or-later
 * vesicle: allocation, creation from parameters (bipyramid + CMC placement) and full refresh. */
#include "vesicle.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "force.h"
#include "rng.h"

int ts_vesicle_alloc(ts_vesicle *v, const ts_params *p, int32_t nv)
{
    memset(v, 0, sizeof *v);
    v->p = *p;
    if (v->p.nspecies == 0) ts_params_legacy_species(&v->p);
    if (ts_mesh_alloc(&v->m, nv) != 0) return -1;
    size_t n = (size_t)nv, nt = (size_t)v->m.nt, nb = (size_t)v->m.nb;
    v->species = calloc(n, 1);
    v->type = calloc(n, 1);
    v->c0 = calloc(n, sizeof(double));
    v->w = calloc(n, sizeof(double));
    v->f = calloc(n, sizeof(double));
    v->kappa = calloc(n, sizeof(double));
    v->kappa2 = calloc(n, sizeof(double));
    v->adw = calloc(n, sizeof(double));
    v->area = calloc(n, sizeof(double));
    v->curv = calloc(n, sizeof(double));
    v->gauss = calloc(n, sizeof(double));
    v->normal = calloc(n, sizeof *v->normal);
    v->ebend = calloc(n, sizeof(double));
    v->fdir = calloc(n, sizeof *v->fdir);
    v->eadh = calloc(n, sizeof(double));
    /* one 64-byte line per star slot, on line boundaries (aligned_alloc needs a multiple of 64) */
    v->cstar = aligned_alloc(64, n * sizeof *v->cstar);
    if (v->cstar) memset(v->cstar, 0, n * sizeof *v->cstar);
    v->tnormal = calloc(nt, sizeof *v->tnormal);
    v->tarea = calloc(nt, sizeof(double));
    v->tvol = calloc(nt, sizeof(double));
    v->tcot = calloc(nt, sizeof *v->tcot);
    v->tangle = calloc(nt, sizeof *v->tangle);
    v->estretch = calloc(nt, sizeof(double));
    v->ebind = calloc(nb, sizeof(double));
    v->fws = ts_force_ws_create(nv);
    if (!v->species || !v->type || !v->c0 || !v->w || !v->f || !v->kappa || !v->kappa2 || !v->adw ||
        !v->area || !v->curv || !v->gauss || !v->normal || !v->ebend || !v->fdir || !v->eadh || !v->cstar ||
        !v->tnormal || !v->tarea || !v->tvol || !v->tcot || !v->tangle || !v->estretch || !v->ebind ||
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
    free(v->c0);
    free(v->w);
    free(v->f);
    free(v->kappa);
    free(v->kappa2);
    free(v->adw);
    free(v->area);
    free(v->curv);
    free(v->gauss);
    free(v->normal);
    free(v->ebend);
    free(v->fdir);
    free(v->eadh);
    free(v->cstar);
    free(v->tnormal);
    free(v->tarea);
    free(v->tvol);
    free(v->tcot);
    free(v->tangle);
    free(v->estretch);
    free(v->ebind);
    ts_force_ws_destroy(v->fws);
    ts_spatial_free(&v->grid);
    memset(v, 0, sizeof *v);
}

void ts_vesicle_set_species(ts_vesicle *v, int32_t i, int s)
{
    const ts_species *sp = &v->p.species[s];
    v->species[i] = (uint8_t)s;
    v->type[i] = sp->type;
    v->c0[i] = sp->c0;
    v->w[i] = sp->w;
    v->f[i] = sp->f;
    v->kappa[i] = sp->kappa;
    v->kappa2[i] = sp->kappa2;
    v->adw[i] = sp->adhesion;
}

int ts_vesicle_refresh(ts_vesicle *v)
{
    ts_energy_full(v, NULL);
    v->fz_total = 0.0;
    for (int32_t i = 0; i < v->m.nv; i++)
        if (v->type[i] & TS_TYPE_ACTIVE) v->fz_total += v->f[i] * v->fdir[i][2];
    return ts_spatial_build(&v->grid, (const double (*)[3])v->m.x, v->m.nv, 1.0);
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
