/* SPDX-License-Identifier: GPL-3.0-or-later
 * sweep: one Monte Carlo sweep (N vertex attempts in index order, then 3N flips on random bonds),
 * centring, and the observables computed between sweeps. */
#ifndef TS_CORE_SWEEP_H
#define TS_CORE_SWEEP_H

#include "vesicle.h"

void ts_sweep(ts_vesicle *v, ts_rng *rng);

/* Subtract the centre of mass on the axes the model allows (reference-model.md §7.3) and refresh. */
int ts_center(ts_vesicle *v);

/* Centre of mass of the membrane vertices. */
void ts_center_of_mass(const ts_vesicle *v, double cm[3]);

/* Eigenvalues (ascending) of the gyration tensor about the centre of mass (FIX D22). 0 ok, -1 fail. */
int ts_gyration_eigen(const ts_vesicle *v, double lambda[3]);

#endif
