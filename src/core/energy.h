/* SPDX-License-Identifier: GPL-3.0-or-later
 * energy: the terms of the model (reference-model.md §3-§4, §8) as per-element functions, and a full
 * recomputation used for statistics and for checking local energy changes. Draws no random numbers. */
#ifndef TS_CORE_ENERGY_H
#define TS_CORE_ENERGY_H

#include <math.h>

#include "vesicle.h"

typedef struct ts_energy {
    double bending;   /* sum of (kappa/2)(C1+C2-c0)^2 A (+ Gaussian) */
    double binding;   /* sum over bonds */
    double adhesion;
    double pressure;  /* -p V (only with pswitch) */
    double stretching;
    double total;
} ts_energy;

/* Bending energy of vertex i with area a, integrated curvature curv and Gaussian curvature gauss
 * (read only with curvature_model 1/2). Inline: the vertex move calls it for the trial state of the
 * moved vertex and each ring neighbour. */
static inline double ts_energy_bending_of(const ts_vesicle *v, int32_t i, double a, double curv, double gauss)
{
    double d = curv / a - v->vr[i].c0;
    double e = 0.5 * v->vr[i].kappa * d * d * a;
    /* Excess Gaussian modulus, CMC only (reference §3.1, models 1 and 2). */
    if ((v->p.curvature_model == 1 || v->p.curvature_model == 2) && (v->type[i] & TS_TYPE_ANISOTROPIC) &&
        v->kappa2[i] != 0.0)
        e += v->kappa2[i] * gauss * a;
    return e;
}

/* Bending energy of vertex i from its cached curvature (call after ts_geom_vertex). */
static inline double ts_energy_bending(const ts_vesicle *v, int32_t i)
{
    return ts_energy_bending_of(v, i, v->vr[i].area, v->vr[i].curv, v->gauss[i]);
}

/* True if vertex i exerts an active force (ts_energy_force_direction returns true exactly then). */
static inline bool ts_energy_force_on(const ts_vesicle *v, int32_t i)
{
    return (v->type[i] & TS_TYPE_ACTIVE) && !(fabs(v->f[i]) < 1e-15);
}

/* Binding energy of a bond between vertices a and b (bond_model 0 or 1). */
double ts_energy_binding(const ts_vesicle *v, int32_t a, int32_t b);

/* Adhesion energy of vertex i if it were at position z (x, y, z). 0 unless adhesion is on. */
double ts_energy_adhesion(const ts_vesicle *v, int32_t i, const double x[3]);

/* True if vertex i at position x counts as adhered: adhesion is on, i has the adhesive type bit and x is
 * inside the well of the adhesion model (the test ts_energy_adhesion applies before it gives an energy:
 * |d| < dz for the step, sphere and cylinder models, 0 <= d <= dz for the parabolic one). */
bool ts_energy_adhered(const ts_vesicle *v, int32_t i, const double x[3]);

/* True if position x is below the hard adhesion floor (only with adhesion_switch). */
bool ts_energy_below_floor(const ts_vesicle *v, const double x[3]);

/* Stretching energy of a triangle of area a. */
double ts_energy_stretching(const ts_vesicle *v, double a);

/* Active force direction of vertex i times its inhibition factor g, from the current caches (the
 * trial-state normals during a move). Writes dir[3]; returns false if the vertex exerts no force. */
bool ts_energy_force_direction(const ts_vesicle *v, int32_t i, double dir[3]);

/* Recompute all caches from scratch and sum every term. */
void ts_energy_full(ts_vesicle *v, ts_energy *e);

/* Sum the terms from the caches as they stand (no recomputation). */
void ts_energy_sum(const ts_vesicle *v, ts_energy *e);

#endif
