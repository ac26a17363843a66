/* SPDX-License-Identifier: GPL-3.0-or-later
 * force: the direction of the active force of a CMC vertex and its inhibition factor
 * (reference-model.md §8). One function of the vertex and its neighbourhood, evaluated on the current
 * caches (during a vertex move: the trial-position normals). */
#include <math.h>

#include "energy.h"

bool ts_energy_force_direction(const ts_vesicle *v, int32_t i, double dir[3])
{
    if (!(v->type[i] & TS_TYPE_ACTIVE) || fabs(v->f[i]) < 1e-15) return false;
    const ts_mesh *m = &v->m;
    int model = v->p.species[v->species[i]].force_model;
    double g = 1.0;
    int nn = m->nn[i];
    switch (model) {
    case TS_FORCE_NONACTIVE_FRACTION: { /* reference model 1: fraction of non-active neighbours */
        int c = 0;
        for (int j = 0; j < nn; j++) c += !(v->type[m->ring[i][j]] & TS_TYPE_ACTIVE);
        g = (double)c / nn;
        break;
    }
    case TS_FORCE_PROPORTIONAL: { /* paper Eq. 4: fraction of non-concave neighbours */
        int c = 0;
        for (int j = 0; j < nn; j++) c += v->c0[m->ring[i][j]] > -1e-15;
        g = (double)c / nn;
        break;
    }
    case TS_FORCE_DISABLING: /* paper Eq. 5: off if any neighbour is concave */
        for (int j = 0; j < nn; j++)
            if (v->c0[m->ring[i][j]] < -1e-15) g = 0.0;
        break;
    default:
        break;
    }
    dir[0] = g * v->normal[i][0];
    dir[1] = g * v->normal[i][1];
    dir[2] = g * v->normal[i][2];
    return true;
}

