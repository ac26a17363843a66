/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "params.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void ts_params_defaults(ts_params *p)
{
    memset(p, 0, sizeof *p);
    p->nshell = 10;
    p->dmax = 1.7;
    p->dmin_interspecies = 1.2;
    p->stepsize = 0.15;
    p->scheme = TS_SCHEME_COTAN;
    p->curvature_model = 0;
    p->prevent_obtuse = false;
    p->kappa = 20.0;
    p->kappa2 = 0.0;
    p->ncmc = 50;
    p->c0 = 0.5;
    p->w = 1.5;
    p->f = 0.7;
    p->force_model = TS_FORCE_NORMAL;
    p->vicsek_strength = 0.1;
    p->vicsek_radius = 1.0;
    p->bond_model = 0;
    p->pressure_on = false;
    p->pressure = 0.0;
    p->constvol = 0;
    p->constvolprecision = 0.0;
    p->constarea = 0;
    p->stretch_on = false;
    p->xkA0 = 1.0;
    p->adhesion_model = TS_ADH_NONE; /* FIX: the reference's code default 1 is a hazard (§4.3) */
    p->adhesion_on = false;
    p->adhesion_cutoff = 15.0;
    p->adhesion_strength = 1000.0;
    p->adhesion_radius = 1000.0;
    p->z_adhesion = 1000.0;
    p->allow_xy_movement = false;
    p->force_balance_z = false;
    p->mcsweeps = 200000;
    p->inititer = 0;
    p->iterations = 100;
    p->quiet = false;
    p->seed = 0;
    p->nxmax = p->nymax = p->nzmax = 100;
}

void ts_params_bare_species(ts_params *p)
{
    ts_species *bare = &p->species[0];
    memset(bare, 0, sizeof *bare);
    snprintf(bare->name, sizeof bare->name, "membrane");
    bare->type = TS_TYPE_BARE;
    bare->kappa = p->kappa;
    bare->adhesion = p->adhesion_strength;
    bare->force_model = p->force_model;
}

void ts_params_legacy_species(ts_params *p)
{
    ts_params_bare_species(p);

    ts_species *cmc = &p->species[1];
    memset(cmc, 0, sizeof *cmc);
    snprintf(cmc->name, sizeof cmc->name, "cmc");
    cmc->type = TS_TYPE_CMC;
    cmc->c0 = p->c0;
    cmc->w = p->w;
    cmc->f = p->f;
    cmc->kappa = p->kappa;
    cmc->kappa2 = p->kappa2;
    cmc->adhesion = p->adhesion_strength;
    cmc->force_model = p->force_model;
    cmc->vicsek_strength = p->vicsek_strength;
    cmc->vicsek_radius = p->vicsek_radius;

    p->nspecies = 2;
    p->species_count[0] = 0; /* the rest */
    p->species_count[1] = p->ncmc;
}

static bool known_force_model(int m)
{
    return m == TS_FORCE_NORMAL || m == TS_FORCE_NONACTIVE_FRACTION || m == TS_FORCE_PROPORTIONAL ||
           m == TS_FORCE_DISABLING || m == TS_FORCE_VICSEK || m == TS_FORCE_VICSEK_INVERSE;
}

const char *ts_params_check_species(const ts_params *p_in, int *species)
{
    ts_params q;
    const ts_params *p = p_in;
    if (p->nspecies == 0) {
        q = *p_in;
        ts_params_legacy_species(&q);
        p = &q;
    }
    if (species) *species = -1;
    if (p->nspecies < 1 || p->nspecies > TS_MAX_SPECIES) return "number of species outside [1, TS_MAX_SPECIES]";
    if (p->bond_model < TS_BOND_UNIVERSAL || p->bond_model > TS_BOND_TABLE) return "unknown bond model";
    for (int s = 0; s < p->nspecies; s++) {
        const ts_species *sp = &p->species[s];
        if (species) *species = s;
        if (!known_force_model(sp->force_model)) return "unknown force model";
        if (sp->inhibitor < TS_INHIBITOR_BY_C0 || sp->inhibitor > TS_INHIBITOR_NO) return "unknown inhibitor rule";
        if (!isfinite(sp->c0) || !isfinite(sp->w) || !isfinite(sp->f) || !isfinite(sp->kappa) ||
            !isfinite(sp->kappa2) || !isfinite(sp->adhesion) || !isfinite(sp->vicsek_strength) ||
            isnan(sp->vicsek_radius))
            return "non-finite species parameter";
        if (fabs(sp->c0) > TS_PARAM_MAX) return "c0 beyond +-" TS_PARAM_MAX_TEXT " (the bending energy overflows)";
        if (fabs(sp->w) > TS_PARAM_MAX) return "w beyond +-" TS_PARAM_MAX_TEXT " (the binding energy overflows)";
        if (fabs(sp->f) > TS_PARAM_MAX) return "F beyond +-" TS_PARAM_MAX_TEXT " (the active work overflows)";
        if (fabs(sp->kappa) > TS_PARAM_MAX || fabs(sp->kappa2) > TS_PARAM_MAX)
            return "xk0 or xk2 beyond +-" TS_PARAM_MAX_TEXT " (the bending energy overflows)";
        if (sp->kappa < 0) return "negative bending modulus xk0";
        if (fabs(sp->adhesion) > TS_PARAM_MAX)
            return "adhesion_strength beyond +-" TS_PARAM_MAX_TEXT " (the adhesion energy overflows)";
        if (fabs(sp->vicsek_strength) > TS_PARAM_MAX) return "vicsek_strength beyond +-" TS_PARAM_MAX_TEXT;
        if (s > 0 && p->species_count[s] < 0) return "negative species count";
        if (p->bond_model == TS_BOND_TABLE) {
            for (int t = 0; t < p->nspecies; t++) {
                if (!isfinite(p->bind_table[s][t]) || p->bind_table[s][t] != p->bind_table[t][s])
                    return "binding table not finite and symmetric";
                if (fabs(p->bind_table[s][t]) > TS_PARAM_MAX)
                    return "binding strength beyond +-" TS_PARAM_MAX_TEXT " (the binding energy overflows)";
            }
        }
    }
    if (species) *species = -1;
    return NULL;
}

const char *ts_params_check_globals(const ts_params *p)
{
    const struct {
        const char *key;
        double x;
    } reals[] = {{"xk0", p->kappa},
                 {"xk2", p->kappa2},
                 {"c0", p->c0},
                 {"w", p->w},
                 {"F", p->f},
                 {"pressure", p->pressure},
                 {"xkA0", p->xkA0},
                 {"adhesion_strength", p->adhesion_strength},
                 {"adhesion_cutoff", p->adhesion_cutoff},
                 {"adhesion_radius", p->adhesion_radius},
                 {"z_adhesion", p->z_adhesion},
                 {"vicsek_strength", p->vicsek_strength},
                 {"vicsek_radius", p->vicsek_radius},
                 {"dmax", p->dmax},
                 {"stepsize", p->stepsize}};
    for (size_t k = 0; k < sizeof reals / sizeof reals[0]; k++)
        if (!isfinite(reals[k].x) || fabs(reals[k].x) > TS_PARAM_MAX) return reals[k].key;
    if (p->kappa < 0) return "xk0";
    if (p->xkA0 < 0) return "xkA0";
    if (!(p->dmax > 1.0 && p->dmax <= 10.0)) return "dmax";
    if (!(p->stepsize > 0.0 && p->stepsize <= 1.0)) return "stepsize";
    return NULL;
}
