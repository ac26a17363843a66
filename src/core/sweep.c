/* SPDX-License-Identifier: GPL-3.0-or-later
 * sweep: the Monte Carlo schedule of reference-model.md §7.1, centring (§7.3) and the gyration tensor. */
#include "sweep.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_sort_vector.h>

#include "moves.h"
#include "rng.h"
#include "target.h"

TS_HOT void ts_sweep(ts_vesicle *v, ts_rng *rng)
{
    ts_move_vertices(v, rng);
    ts_move_flips(v, 3 * v->m.nv, rng);
}

void ts_center_of_mass(const ts_vesicle *v, double cm[3])
{
    cm[0] = cm[1] = cm[2] = 0;
    for (int32_t i = 0; i < v->m.nv; i++)
        for (int k = 0; k < 3; k++) cm[k] += v->m.x[i][k];
    for (int k = 0; k < 3; k++) cm[k] /= v->m.nv;
}

int ts_center(ts_vesicle *v)
{
    const ts_params *p = &v->p;
    if (!p->allow_xy_movement) {
        double cm[3];
        ts_center_of_mass(v, cm);
        /* axes held by a substrate are not recentred (reference §7.3, per-axis as in the later fix) */
        if (p->adhesion_on) {
            cm[2] = 0;
            if (p->adhesion_model == TS_ADH_CYLINDER) cm[0] = 0;
            if (p->adhesion_model == TS_ADH_SPHERE) cm[0] = cm[1] = 0;
        }
        for (int32_t i = 0; i < v->m.nv; i++)
            for (int k = 0; k < 3; k++) v->m.x[i][k] -= cm[k];
    }
    return ts_vesicle_refresh(v);
}

int ts_gyration_eigen(const ts_vesicle *v, double lambda[3])
{
    double cm[3], g[9] = {0};
    ts_center_of_mass(v, cm);
    for (int32_t i = 0; i < v->m.nv; i++) {
        double r[3] = {v->m.x[i][0] - cm[0], v->m.x[i][1] - cm[1], v->m.x[i][2] - cm[2]};
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) g[3 * a + b] += r[a] * r[b];
    }
    for (int k = 0; k < 9; k++) g[k] /= v->m.nv;
    gsl_matrix_view mv = gsl_matrix_view_array(g, 3, 3);
    gsl_vector *ev = gsl_vector_alloc(3);
    gsl_eigen_symm_workspace *w = gsl_eigen_symm_alloc(3);
    if (!ev || !w) {
        gsl_vector_free(ev);
        gsl_eigen_symm_free(w);
        return -1;
    }
    int rc = gsl_eigen_symm(&mv.matrix, ev, w);
    gsl_sort_vector(ev);
    for (int k = 0; k < 3; k++) lambda[k] = gsl_vector_get(ev, k);
    gsl_vector_free(ev);
    gsl_eigen_symm_free(w);
    return rc == GSL_SUCCESS ? 0 : -1;
}
