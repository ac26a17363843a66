/* SPDX-License-Identifier: GPL-3.0-or-later
 * energy: the terms of the model. Conventions (docs/physics.md): c0 is the preferred C1 + C2 (paper
 * Eq. 2, reference "c"); curv is the integrated A (C1 + C2), positive on a sphere; binding energies are
 * negative (attraction); the active work f g (e . dx) is subtracted from the energy change. */
#include "energy.h"

#include <math.h>

#include "geometry.h"
#include "schemes.h"

/* Distance of x from the substrate surface (signed: > 0 outside) for the sphere and cylinder models. */
static double substrate_distance(const ts_params *p, const double x[3])
{
    double c = p->z_adhesion - p->adhesion_radius;
    double dz = x[2] - c;
    if (p->adhesion_model == TS_ADH_SPHERE) return sqrt(x[0] * x[0] + x[1] * x[1] + dz * dz) - p->adhesion_radius;
    return sqrt(x[0] * x[0] + dz * dz) - p->adhesion_radius; /* cylinder, axis along y */
}

bool ts_energy_adhered(const ts_vesicle *v, int32_t i, const double x[3])
{
    const ts_params *p = &v->p;
    if (!p->adhesion_on || !(v->type[i] & TS_TYPE_ADHESIVE)) return false;
    const double dz = p->adhesion_cutoff;
    switch (p->adhesion_model) {
    case TS_ADH_STEP: /* FIX D4: fabs on the real distance, so the cutoff is dz itself */
        return fabs(x[2] - p->z_adhesion) < dz;
    case TS_ADH_PARABOLIC: { /* FIX D5: the well 0 <= d <= dz */
        const double d = x[2] - p->z_adhesion;
        return !(d < 0 || d > dz);
    }
    case TS_ADH_SPHERE:
    case TS_ADH_CYLINDER:
        return fabs(substrate_distance(p, x)) < dz;
    default:
        return false;
    }
}

double ts_energy_adhesion(const ts_vesicle *v, int32_t i, const double x[3])
{
    if (!ts_energy_adhered(v, i, x)) return 0.0;
    if (v->p.adhesion_model == TS_ADH_PARABOLIC) { /* FIX D5: -ad_w (1 - (d/dz)^2) in the well */
        const double u = (x[2] - v->p.z_adhesion) / v->p.adhesion_cutoff;
        return -v->adw[i] * (1.0 - u * u);
    }
    return -v->adw[i];
}

bool ts_energy_below_floor(const ts_vesicle *v, const double x[3])
{
    const ts_params *p = &v->p;
    if (!p->adhesion_on) return false;
    switch (p->adhesion_model) {
    case TS_ADH_STEP:
    case TS_ADH_PARABOLIC:
        return x[2] < p->z_adhesion;
    case TS_ADH_SPHERE:
    case TS_ADH_CYLINDER:
        return substrate_distance(p, x) < 0.0;
    default:
        return false;
    }
}

double ts_energy_stretching(const ts_vesicle *v, double a)
{
    double r = a / v->stretch_a0 - 1.0;
    return 0.5 * v->p.xkA0 * r * r;
}

void ts_energy_sum(const ts_vesicle *v, ts_energy *e)
{
    const ts_mesh *m = &v->m;
    e->bending = e->binding = e->adhesion = e->pressure = e->stretching = 0.0;
    for (int32_t i = 0; i < m->nv; i++) {
        e->bending += v->vr[i].ebend;
        e->adhesion += v->eadh[i];
    }
    for (int32_t b = 0; b < m->nb; b++) e->binding += v->ebind[b];
    double vol = 0.0;
    for (int32_t t = 0; t < m->nt; t++) {
        vol += v->tvol[t];
        if (v->p.stretch_on) e->stretching += v->estretch[t];
    }
    if (v->p.pressure_on) e->pressure = -v->p.pressure * vol;
    e->total = e->bending + e->binding + e->adhesion + e->pressure + e->stretching;
}

void ts_energy_full(ts_vesicle *v, ts_energy *e)
{
    ts_mesh *m = &v->m;
    double vol = 0.0, area = 0.0;
    for (int32_t t = 0; t < m->nt; t++) {
        ts_geom_triangle(v, t);
        v->estretch[t] = v->p.stretch_on ? ts_energy_stretching(v, v->tarea[t]) : 0.0;
        vol += v->tvol[t];
        area += v->tarea[t];
    }
    if (ts_scheme_has_edges(v)) ts_scheme_all_edges(v);
    for (int32_t i = 0; i < m->nv; i++) {
        ts_geom_vertex(v, i);
        v->vr[i].ebend = ts_energy_bending(v, i);
        v->eadh[i] = ts_energy_adhesion(v, i, m->x[i]);
    }
    for (int32_t b = 0; b < m->nb; b++) v->ebind[b] = ts_energy_binding(v, m->bond[b][0], m->bond[b][1]);
    v->volume = vol;
    v->total_area = area;
    if (e) ts_energy_sum(v, e);
}
