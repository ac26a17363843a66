/* SPDX-License-Identifier: GPL-3.0-or-later
 * binding: CMC-CMC nearest-neighbour binding energy of a bond (reference-model.md §4.2). */
#include "energy.h"

double ts_energy_binding(const ts_vesicle *v, int32_t a, int32_t b)
{
    if (!(v->type[a] & TS_TYPE_BONDING)) return 0.0;
    if (v->p.bond_model == 0) {
        if (!(v->type[b] & TS_TYPE_BONDING)) return 0.0;
    } else if (v->type[a] != v->type[b]) {
        return 0.0; /* bond_model 1: exclusive binding between identical types */
    }
    return -0.5 * (v->w[a] + v->w[b]);
}

