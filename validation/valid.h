/* SPDX-License-Identifier: GPL-3.0-or-later
 * validation helpers shared by ts_validate and tests/unit/test_slow_kappa.c: the list of curvature
 * schemes under test, analytic test meshes (sphere, torus), the fluctuation-spectrum estimator and
 * the Milner-Safran fit, and small statistics (autocorrelation time, two-sample KS). */
#ifndef TS_VALIDATION_VALID_H
#define TS_VALIDATION_VALID_H

#include <stddef.h>
#include <stdint.h>

#include "params.h"
#include "vesicle.h"

typedef struct ts_rng ts_rng;

/* ---- schemes (schemes.c: the one list to extend when a scheme is added) ---------------------- */

typedef struct ts_val_scheme {
    ts_scheme id;
    const char *name; /* as in the CSV files and on the charts */
} ts_val_scheme;

extern const ts_val_scheme ts_val_schemes[];
extern const int ts_val_nschemes;

/* Index into ts_val_schemes of the scheme called name, or -1. */
int ts_val_scheme_find(const char *name);

/* ---- test meshes (vgeom.c) -------------------------------------------------------------------- */

/* Passive membrane parameters: ts_params_defaults with no CMC, the given nshell, kappa and scheme. */
void ts_val_passive_params(ts_params *p, int nshell, double kappa, ts_scheme scheme);

/* Move every vertex radially onto the sphere of radius R about the origin (no refresh). */
void ts_val_project_sphere(ts_vesicle *v, double R);

/* Start a run from a sphere: project the mesh onto the sphere on which its mean bond length is
 * mean_bond, then refresh and reset the constraint targets. Returns the radius. */
double ts_val_start_on_sphere(ts_vesicle *v, double mean_bond);

/* Mean bond length of the mesh. */
double ts_val_mean_bond(const ts_vesicle *v);

/* Number of triangles whose inward normal points away from the origin (folded on a star-shaped
 * surface about the origin). Uses the triangle caches. */
int32_t ts_val_folded_triangles(const ts_vesicle *v);

/* Number of triangles with an angle above 90 degrees (a negative cotangent; triangle caches). */
int32_t ts_val_obtuse_triangles(const ts_vesicle *v);

typedef struct ts_val_randomise_stats {
    int64_t flip_attempts, flips_accepted, flips_undone; /* undone: the flip folded a triangle */
    int64_t jitter_undone;                               /* jitters undone: they folded a triangle */
    int32_t folded_after;                                /* folded triangles at the end */
    int valence_min, valence_max;
} ts_val_randomise_stats;

/* Randomise a mesh that lies on the sphere of radius R about the origin: flip_attempts flips of
 * uniformly chosen bonds accepted whenever they pass the hard checks (ts_move_flip_u with u < 0;
 * a flip that folds one of its two new triangles is flipped back), then a tangential jitter of each
 * vertex, uniform in [-jitter, jitter] along two tangent directions, re-projected onto the sphere
 * (undone if it turns a triangle over). Refreshes the vesicle at the end. */
void ts_val_randomise_sphere(ts_vesicle *v, double R, int64_t flip_attempts, double jitter, ts_rng *rng,
                             ts_val_randomise_stats *st);

/* Closed torus (the periodic cylinder): tube radius r, centre-line radius Rc, ntube vertices around
 * the tube and an even number of rings along the centre line chosen so that the triangles are close to
 * equilateral (alternate rings staggered by half a step). Vertex k of ring a is index a * ntube + k at
 * tube angle psi = 2 pi (k + (a odd)/2) / ntube, centre-line angle 2 pi a / nring. Creates the vesicle
 * with parameters p (its nshell is ignored), all caches computed. 0 on success, -1 on failure. The
 * mesh has Euler characteristic 0, so ts_mesh_validate rejects it; moves must not be used on it. */
int ts_val_torus(ts_vesicle *v, const ts_params *p, double r, double Rc, int ntube, int *nring_out);

/* Synthetic surface: put every vertex at r = R (1 + sum_k a[k] Y_{l[k] m[k]}(Omega)) along its present
 * direction from the origin (real harmonics as in ts_val_ylm_real), then refresh. 0 on success. */
int ts_val_perturb_radial(ts_vesicle *v, double R, int n, const int *l, const int *m, const double *a);

/* ---- fluctuation spectrum (spectrum.c) --------------------------------------------------------- */

/* Number of real coefficients up to lmax: (lmax + 1)^2, index l * l + l + m for -l <= m <= l. */
static inline int ts_val_nlm(int lmax) { return (lmax + 1) * (lmax + 1); }
static inline int ts_val_lm(int l, int m) { return l * l + l + m; }

/* Real orthonormal spherical harmonics at direction (cos theta, phi), all l <= lmax:
 * Y_l0 = Ytilde_l0, Y_lm = sqrt2 Ytilde_lm cos(m phi), Y_l,-m = sqrt2 Ytilde_lm sin(m phi) (m > 0),
 * with Ytilde_lm = sqrt((2l+1)/(4 pi) (l-m)!/(l+m)!) P_l^m (GSL's spherical-harmonic normalisation).
 * out has ts_val_nlm(lmax) entries; work has gsl_sf_legendre_array_n(lmax) doubles. */
void ts_val_ylm_real(int lmax, double cos_theta, double phi, double *work, double *out);

/* Shape coefficients of the surface about its vertex centre of mass: r(Omega) = R (1 + u(Omega)),
 * u_lm = sum_v dOmega_v u(Omega_v) Y_lm(Omega_v), with dOmega_v a third of the solid angle that each
 * triangle of v's star subtends at the centre (the weights sum to 4 pi on a star-shaped surface) and
 * R = sum_v dOmega_v r_v / sum_v dOmega_v (so that u_00 = 0). Uses positions and triangles only.
 * ulm has ts_val_nlm(lmax) entries; returns R, or a negative value on allocation failure. */
double ts_val_shape_coefficients(const ts_vesicle *v, int lmax, double *ulm);

/* Per-l mean power P_l = sum_m u_lm^2 / (2l + 1) for l <= lmax. */
void ts_val_power(int lmax, const double *ulm, double *P);

/* Milner-Safran: 1/<|u_lm|^2> = kappa (l-1) l (l+1) (l+2) + b (l-1)(l+2), b = sigma R^2 = kappa sigmabar
 * (energies in k_BT). Weighted linear least squares over lmin <= l <= lmax of the mean powers P[l],
 * weights (2l+1)/y_l^2 (the relative error of P_l from m-averaging shrinks as 1/sqrt(2l+1)).
 * Returns 0, or -1 if the fit is singular or a P_l is not positive. */
int ts_val_fit_kappa(const double *P, int lmin, int lmax, double *kappa, double *b);

/* End-to-end check of the estimator: nsamples synthetic surfaces r = R (1 + sum u_lm Y_lm) on the
 * present vertex directions of v (v must lie on a sphere about the origin), with independent normal
 * u_lm of the Milner-Safran variance 1/(kappa (l-1)(l+2)(l(l+1) + sigmabar)) for 2 <= l <= lgen;
 * the mean powers P_l (l <= lmax) measured by ts_val_shape_coefficients go to Pmean. Leaves v perturbed.
 * 0 on success. */
int ts_val_synthetic_ensemble(ts_vesicle *v, double R, double kappa, double sigmabar, int lgen, int lmax,
                              int nsamples, ts_rng *rng, double *Pmean);

/* ---- statistics (vstats.c) --------------------------------------------------------------------- */

double ts_val_mean(const double *x, size_t n);
/* Integrated autocorrelation time tau = 1/2 + sum_t rho(t) with Sokal's automatic window (c = 6),
 * in units of the sample spacing; so the effective sample size is n / (2 tau). */
double ts_val_tau_int(const double *x, size_t n);
/* Two-sample Kolmogorov-Smirnov statistic D = sup |F1 - F2| (sorts copies of the data). */
double ts_val_ks_statistic(const double *a, size_t na, const double *b, size_t nb);
/* Asymptotic p-value of the KS test for statistic D and effective sizes n1, n2 (Numerical Recipes'
 * finite-size correction of lambda). */
double ts_val_ks_pvalue(double D, double n1, double n2);

/* CPU time of the process in seconds. */
double ts_val_cpu_seconds(void);

#endif
