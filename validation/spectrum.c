/* SPDX-License-Identifier: GPL-3.0-or-later
 * The shape spectrum of a quasi-spherical vesicle and the Milner-Safran fit (validation.md §5.2).
 *
 * Convention: r(Omega) = R (1 + u(Omega)), u = sum_{l,m} u_lm Y_lm with REAL orthonormal spherical
 * harmonics (integral of Y_lm Y_l'm' over the unit sphere = delta). For an isotropic ensemble the
 * real coefficients of one l have the same variance as the complex ones, |u_lm|^2, so Milner and
 * Safran's <|u_lm|^2> = 1 / (kappa (l-1)(l+2)(l(l+1) + sigmabar)) applies to each real u_lm. */
#include <gsl/gsl_sf_legendre.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "geometry.h"
#include "shmodes.h"
#include "sweep.h"
#include "rng.h"
#include "valid.h"

/* The estimator itself is the core's (src/core/shmodes.c), which the run loop also uses to write
 * ulm2.csv: one implementation. These wrappers keep the interface of valid.h. */
void ts_val_ylm_real(int lmax, double cos_theta, double phi, double *work, double *out)
{
    ts_shmodes_ylm_real(lmax, cos_theta, phi, work, out);
}

double ts_val_shape_coefficients(const ts_vesicle *v, int lmax, double *ulm)
{
    ts_shmodes s;
    if (ts_shmodes_init(&s, lmax, v->m.nv) != 0) return -1.0;
    int rc = ts_shmodes_compute(&s, v);
    double R = s.R;
    if (rc == 0) memcpy(ulm, s.ulm, sizeof(double) * (size_t)ts_val_nlm(lmax));
    ts_shmodes_free(&s);
    return rc == 0 ? R : -1.0;
}

void ts_val_power(int lmax, const double *ulm, double *P)
{
    ts_shmodes_power_l(lmax, ulm, P);
}

int ts_val_fit_kappa(const double *P, int lmin, int lmax, double *kappa, double *b)
{
    double sxx = 0, sxz = 0, szz = 0, sxy = 0, szy = 0;
    if (lmin < 2 || lmax < lmin + 1) return -1;
    for (int l = lmin; l <= lmax; l++) {
        if (!(P[l] > 0)) return -1;
        double y = 1.0 / P[l];
        double X = (double)(l - 1) * l * (l + 1) * (l + 2), Z = (double)(l - 1) * (l + 2);
        double wt = (2 * l + 1) / (y * y);
        sxx += wt * X * X;
        sxz += wt * X * Z;
        szz += wt * Z * Z;
        sxy += wt * X * y;
        szy += wt * Z * y;
    }
    double det = sxx * szz - sxz * sxz;
    if (!(fabs(det) > 1e-300)) return -1;
    *kappa = (sxy * szz - szy * sxz) / det;
    *b = (sxx * szy - sxz * sxy) / det;
    return 0;
}

int ts_val_perturb_radial(ts_vesicle *v, double R, int n, const int *l, const int *m, const double *a)
{
    int lmax = 0;
    for (int k = 0; k < n; k++) {
        if (l[k] < 0 || m[k] < -l[k] || m[k] > l[k]) return -1;
        if (l[k] > lmax) lmax = l[k];
    }
    double *work = malloc(sizeof(double) * gsl_sf_legendre_array_n((size_t)lmax));
    double *y = malloc(sizeof(double) * (size_t)ts_val_nlm(lmax));
    if (!work || !y) {
        free(work);
        free(y);
        return -1;
    }
    for (int32_t i = 0; i < v->m.nv; i++) {
        double *x = v->m.x[i];
        double r = sqrt(ts_geom_dot3(x, x));
        ts_val_ylm_real(lmax, x[2] / r, atan2(x[1], x[0]), work, y);
        double u = 0;
        for (int k = 0; k < n; k++) u += a[k] * y[ts_val_lm(l[k], m[k])];
        for (int c = 0; c < 3; c++) x[c] *= R * (1.0 + u) / r;
    }
    free(work);
    free(y);
    return ts_vesicle_refresh(v);
}

/* Standard normal deviate (Box-Muller) from the run's generator. */
static double gauss(ts_rng *rng)
{
    double u1 = ts_rng_uniform(rng), u2 = ts_rng_uniform(rng);
    return sqrt(-2.0 * log(1.0 - u1)) * cos(2.0 * 3.14159265358979323846 * u2);
}

int ts_val_synthetic_ensemble(ts_vesicle *v, double R, double kappa, double sigmabar, int lgen, int lmax,
                              int nsamples, ts_rng *rng, double *Pmean)
{
    const int ngen = ts_val_nlm(lgen);
    int *L = malloc(sizeof(int) * (size_t)ngen), *M = malloc(sizeof(int) * (size_t)ngen);
    double *A = malloc(sizeof(double) * (size_t)ngen), *ulm = malloc(sizeof(double) * (size_t)ts_val_nlm(lmax));
    double *P = malloc(sizeof(double) * (size_t)(lmax + 1));
    double (*dir)[3] = malloc(sizeof *dir * (size_t)v->m.nv);
    int rc = -1;
    if (!L || !M || !A || !ulm || !P || !dir) goto out;
    for (int32_t i = 0; i < v->m.nv; i++) {
        double *x = v->m.x[i], r = sqrt(ts_geom_dot3(x, x));
        for (int c = 0; c < 3; c++) dir[i][c] = x[c] / r;
    }
    for (int l = 0; l <= lmax; l++) Pmean[l] = 0;
    for (int s = 0; s < nsamples; s++) {
        int n = 0;
        for (int l = 2; l <= lgen; l++) {
            double sd = 1.0 / sqrt(kappa * (l - 1) * (l + 2) * (l * (l + 1) + sigmabar));
            for (int m = -l; m <= l; m++) L[n] = l, M[n] = m, A[n++] = sd * gauss(rng);
        }
        for (int32_t i = 0; i < v->m.nv; i++)
            for (int c = 0; c < 3; c++) v->m.x[i][c] = R * dir[i][c];
        if (ts_val_perturb_radial(v, R, n, L, M, A) != 0) goto out;
        if (ts_val_shape_coefficients(v, lmax, ulm) < 0) goto out;
        ts_val_power(lmax, ulm, P);
        for (int l = 0; l <= lmax; l++) Pmean[l] += P[l] / nsamples;
    }
    rc = 0;
out:
    free(L), free(M), free(A), free(ulm), free(P), free(dir);
    return rc;
}
