/* SPDX-License-Identifier: GPL-3.0-or-later
 * binding: nearest-neighbour binding energy of a bond (reference-model.md §4.2, docs/physics-forces.md).
 * Negative energies attract. bond_model 0 and 1 keep the reference's meaning exactly; 2 and 3 are the
 * species-based modes of issue 4. Symmetric in (a, b) in every mode, since bond ends are arbitrary after
 * flips (for mode 1 because equal types imply both ends bonding). */
#include "energy.h"

double ts_energy_binding(const ts_vesicle *v, int32_t a, int32_t b)
{
    switch (v->p.bond_model) {
    case TS_BOND_UNIVERSAL: /* REF 0: any two bonding vertices */
        if (!(v->type[a] & TS_TYPE_BONDING) || !(v->type[b] & TS_TYPE_BONDING)) return 0.0;
        break;
    case TS_BOND_EXCLUSIVE_TYPE: /* REF 1: a bonding and identical type bytes */
        if (!(v->type[a] & TS_TYPE_BONDING) || v->type[a] != v->type[b]) return 0.0;
        break;
    case TS_BOND_EXCLUSIVE_SPECIES: /* only the same species binds */
        if (!(v->type[a] & TS_TYPE_BONDING) || !(v->type[b] & TS_TYPE_BONDING) || v->species[a] != v->species[b])
            return 0.0;
        break;
    case TS_BOND_TABLE: { /* explicit species x species strengths; type bits and per-vertex w ignored */
        const int sa = v->species[a], sb = v->species[b];
        if (sa >= TS_MAX_SPECIES || sb >= TS_MAX_SPECIES) return 0.0;
        return -0.5 * (v->p.bind_table[sa][sb] + v->p.bind_table[sb][sa]);
    }
    default: /* REF: other values leave bond energies untouched; ours never sets them */
        return 0.0;
    }
    return -0.5 * (v->w[a] + v->w[b]);
}
