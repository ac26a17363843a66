/* SPDX-License-Identifier: GPL-3.0-or-later
 * shmodes: the shape spectrum of a quasi-spherical vesicle, the input of the Milner-Safran bending-
 * rigidity fit (../shared/spec/validation.md §5.2; docs/output.md "ulm2.csv"). The one implementation:
 * the run loop writes it (tape key spherical_harmonics_coefficients) and validation/ estimates kappa
 * with it.
 *
 * Convention: about the vertex centre of mass, r(Omega) = R (1 + u(Omega)), u = sum_lm u_lm Y_lm with
 * REAL orthonormal harmonics (the integral of Y_lm Y_l'm' over the unit sphere is delta),
 *   u_lm = sum_v dOmega_v (r_v / R - 1) Y_lm(Omega_v),
 * dOmega_v = a third of the solid angle that each triangle of v's star subtends at the centre
 * (van Oosterom-Strackee; the weights sum to 4 pi on a star-shaped surface), and
 * R = sum_v dOmega_v r_v / sum_v dOmega_v, so u_00 = 0.
 * The complex coefficients of the same u (Y_lm^c = Ytilde_lm e^{i m phi}) have
 *   |u_l0^c|^2 = u_l0^2,   |u_lm^c|^2 = (u_lm^2 + u_l,-m^2) / 2   (m > 0),
 * so sum_{m=-l..l} |u_lm^c|^2 = sum_m u_lm^2 and the m-average P_l = sum_m u_lm^2 / (2l + 1) is the same
 * number in both conventions. Positions and triangles only; no printing, no allocation after init. */
#ifndef TS_CORE_SHMODES_H
#define TS_CORE_SHMODES_H

#include <stdint.h>

#include "vesicle.h"

/* Number of real coefficients up to lmax: (lmax + 1)^2, index l * l + l + m for -l <= m <= l. */
static inline int ts_shm_nlm(int lmax) { return (lmax + 1) * (lmax + 1); }
static inline int ts_shm_lm(int l, int m) { return l * l + l + m; }

/* Workspace and result of one spectrum. Zero-initialise or ts_shmodes_init; ts_shmodes_free. */
typedef struct ts_shmodes {
    int lmax;         /* highest degree */
    int32_t nv;       /* vertices the workspace is sized for */
    double *weight;   /* [nv] solid-angle weights dOmega_v */
    double *legendre; /* gsl_sf_legendre_array_n(lmax) doubles */
    double *ylm;      /* [ts_shm_nlm(lmax)] harmonics at one direction */
    double *ulm;      /* [ts_shm_nlm(lmax)] result: the real coefficients u_lm */
    double R;         /* result: the mean radius R */
} ts_shmodes;

/* Allocate for degrees 0..lmax (0 <= lmax <= 200) on meshes of nv vertices. 0, or -1 (bad arguments,
 * out of memory; s is then zeroed). */
int ts_shmodes_init(ts_shmodes *s, int lmax, int32_t nv);

/* Free what s owns and zero it. Accepts a zeroed struct. */
void ts_shmodes_free(ts_shmodes *s);

/* The spectrum of v's present shape into s->ulm and s->R. No allocation. 0, or -1 (s->ulm and s->R
 * are then NaN) if v->m.nv differs from the workspace's or the weights do not sum to a positive solid
 * angle (a surface far from star-shaped about its centre of mass); a vertex at the centre is skipped. */
int ts_shmodes_compute(ts_shmodes *s, const ts_vesicle *v);

/* |u_lm^c|^2 of the complex convention above, for 0 <= m <= l <= lmax, from the real coefficients. */
double ts_shmodes_power_lm(const ts_shmodes *s, int l, int m);

/* Per-degree mean power P_l = sum_{m=-l..l} u_lm^2 / (2l + 1) of real coefficients ulm, l <= lmax. */
void ts_shmodes_power_l(int lmax, const double *ulm, double *P);

/* Real orthonormal spherical harmonics at direction (cos theta, phi), all l <= lmax:
 * Y_l0 = Ytilde_l0, Y_lm = sqrt2 Ytilde_lm cos(m phi), Y_l,-m = sqrt2 Ytilde_lm sin(m phi) (m > 0),
 * Ytilde_lm = sqrt((2l+1)/(4 pi) (l-m)!/(l+m)!) P_l^m (GSL's spherical-harmonic normalisation, without
 * the Condon-Shortley phase). out has ts_shm_nlm(lmax) entries, work gsl_sf_legendre_array_n(lmax). */
void ts_shmodes_ylm_real(int lmax, double cos_theta, double phi, double *work, double *out);

#endif
