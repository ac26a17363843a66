/* SPDX-License-Identifier: GPL-3.0-or-later
 * Slow (ctest label "slow"): the fluctuation-spectrum estimator of validation/ (validation.md §5.2)
 * and a short recovery of kappa from a passive vesicle.
 *  - synthetic_coefficients: a sphere perturbed by known real Y_lm gives those coefficients back
 *    (deterministic, tight tolerances: the quadrature error of the vertex solid-angle rule);
 *  - fit_exact: the Milner-Safran fit returns kappa and b from exact mode powers;
 *  - synthetic_ensemble: surfaces drawn from the Milner-Safran distribution (kappa 20, sigmabar 0 and
 *    10, modes up to the mesh resolution so aliasing is included) give kappa back within 5 %;
 *  - kappa_recovery: a passive vesicle, kappa = 20, nshell 10, from the bipyramid, 40 000 + 200 000
 *    sweeps, against an independent anchor: the field's simulator measured the same way (40 000 +
 *    600 000 sweeps, nshell 10, kappa 20, Milner-Safran over 2 <= l <= 7) gives kappa_fit / kappa =
 *    0.780 +- 0.017 and per mode kappa_l / kappa = 0.82, 0.79, 0.76 at l = 5, 6, 7 (sigmabar = 0 in
 *    kappa_l). The softening is the model's, shared by both programs (docs/accuracy.md). Tolerances
 *    from the seed scatter of this protocol (docs/accuracy.md): one run's kappa_fit / kappa scatters
 *    by sd 0.037 (seeds 11-15) and kappa_l / kappa by 0.013, 0.005, 0.004 (seeds 1, 11-15), so the
 *    test requires |kappa_fit / kappa - 0.780| < 4 sqrt(0.037^2 + 0.017^2) = 0.163 and
 *    |kappa_l / kappa - anchor_l| < 0.04 (3 times the l = 5 scatter, plus the anchor's rounding). The wrong temperature
 *    (exp(-0.75 dE)) gives about 0.56 and per mode 0.6; a 10 % error of kappa in the energy moves
 *    kappa_l / kappa by about 0.08;
 *  - kappa10_recovery: the same at kappa = 10 against the field's 0.737 +- 0.013 (no per-mode anchor
 *    at kappa 10): one run of this protocol scatters by sd 0.030 (seeds 11-15, docs/accuracy.md), so
 *    |kappa_fit / kappa - 0.737| < 4 sqrt(0.030^2 + 0.013^2) = 0.131. With exp(-0.75 dE) it gives
 *    0.527 and fails (docs/validation.md); a 10 % error of kappa (about 0.07) stays inside this
 *    window, which only the per-mode checks at kappa 20 catch.
 * The linking of this test to validation/'s helpers is set up in validation/CMakeLists.txt. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "harness.h"
#include "rng.h"
#include "sweep.h"
#include "valid.h"
#include "vesicle.h"

static void make_sphere(ts_vesicle *v, ts_rng **rng, int nshell, double R)
{
    ts_params p;
    ts_val_passive_params(&p, nshell, 20.0, TS_SCHEME_COTAN);
    *rng = ts_rng_create(5);
    CHECK(*rng && ts_vesicle_create(v, &p, *rng) == 0);
    ts_val_project_sphere(v, R);
    CHECK(ts_vesicle_refresh(v) == 0);
}

static void synthetic_coefficients(void)
{
    static const int L[] = {2, 2, 3, 4, 5, 6, 8};
    static const int M[] = {0, -1, 2, -3, 1, 4, -5};
    static const double A[] = {0.03, 0.02, -0.015, 0.01, 0.008, -0.006, 0.004};
    const int n = (int)(sizeof L / sizeof L[0]), lmax = 10;
    const int shells[] = {15, 30};
    const double rel_tol[] = {0.012, 0.004}; /* measured: 0.95 % and 0.24 % worst */
    for (int q = 0; q < 2; q++) {
        ts_vesicle v;
        ts_rng *rng;
        const double R = 10.0;
        make_sphere(&v, &rng, shells[q], R);
        CHECK(ts_val_perturb_radial(&v, R, n, L, M, A) == 0);
        double ulm[121];
        double Rest = ts_val_shape_coefficients(&v, lmax, ulm);
        CHECK_NEAR(Rest, R, 0, 1e-4);
        CHECK_NEAR(ulm[0], 0.0, 1e-12, 0); /* u_00 = 0 by the choice of R */
        double worst_in = 0, worst_other = 0;
        for (int l = 2; l <= lmax; l++)
            for (int m = -l; m <= l; m++) {
                double in = 0;
                for (int k = 0; k < n; k++)
                    if (L[k] == l && M[k] == m) in = A[k];
                double got = ulm[ts_val_lm(l, m)];
                if (in != 0) {
                    CHECK_MSG(fabs(got - in) <= rel_tol[q] * fabs(in), "nshell %d u_%d,%d = %.6g, input %.6g", shells[q],
                              l, m, got, in);
                    worst_in = fmax(worst_in, fabs(got / in - 1));
                } else {
                    /* second-order cross terms of the finite amplitudes, measured <= 1.8e-4 */
                    CHECK_MSG(fabs(got) <= 3e-4, "nshell %d u_%d,%d = %.3g, input 0", shells[q], l, m, got);
                    worst_other = fmax(worst_other, fabs(got));
                }
            }
        fprintf(stderr, "  nshell %d: worst relative error of the input coefficients %.2e, largest other %.2e\n",
                shells[q], worst_in, worst_other);
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
    }
}

static void fit_exact(void)
{
    const double kappa = 17.5, sigmabar = 4.0;
    double P[13];
    for (int l = 2; l <= 12; l++) P[l] = 1.0 / (kappa * (l - 1) * (l + 2) * (l * (l + 1) + sigmabar));
    double k, b;
    CHECK(ts_val_fit_kappa(P, 2, 12, &k, &b) == 0);
    CHECK_NEAR(k, kappa, 0, 1e-10);
    CHECK_NEAR(b / k, sigmabar, 0, 1e-8);
    CHECK(ts_val_fit_kappa(P, 2, 2, &k, &b) != 0); /* one mode: under-determined */
}

static void synthetic_ensemble(void)
{
    const double sb[] = {0.0, 10.0};
    for (int q = 0; q < 2; q++) {
        ts_vesicle v;
        ts_rng *rng;
        make_sphere(&v, &rng, 10, 7.8);
        double P[8];
        CHECK(ts_val_synthetic_ensemble(&v, 7.8, 20.0, sb[q], 22, 7, 300, rng, P) == 0);
        double k = NAN, b = NAN;
        CHECK(ts_val_fit_kappa(P, 2, 7, &k, &b) == 0);
        fprintf(stderr, "  synthetic ensemble, sigmabar %g: kappa_fit / kappa = %.4f, sigmabar_fit = %.3f\n", sb[q],
                k / 20.0, b / k);
        CHECK_NEAR(k, 20.0, 0, 0.05);
        CHECK_NEAR(b / k, sb[q], 1.5, 0);
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
    }
}

/* A passive vesicle at this kappa, nshell 10, seed 1, from the bipyramid, 40 000 + 200 000 sweeps:
 * kappa_fit / kappa against the anchor (anchor +- anchor_err) within 4 sqrt(anchor_err^2 + seed_sd^2),
 * seed_sd the seed scatter of one run of this protocol; per mode (anchor_l non-NULL) kappa_l / kappa
 * at l = 5, 6, 7 within 0.04 of anchor_l[l]. */
static void recover(double kappa, double anchor, double anchor_err, double seed_sd, const double *anchor_l)
{
    const int lmax = 7, every = 10;
    const long equil = 40000, sweeps = 200000, ns = sweeps / every;
    const int nblocks = 8;
    ts_params p;
    ts_val_passive_params(&p, 10, kappa, TS_SCHEME_COTAN);
    ts_rng *rng = ts_rng_create(1);
    ts_vesicle v;
    CHECK(rng && ts_vesicle_create(&v, &p, rng) == 0);
    double *P = calloc((size_t)ns * (lmax + 1), sizeof *P), ulm[64];
    CHECK(P != NULL);
    if (!P) return;
    for (long s = 0; s < equil; s++) ts_sweep(&v, rng);
    for (long q = 0; q < ns; q++) {
        for (int s = 0; s < every; s++) ts_sweep(&v, rng);
        CHECK(ts_val_shape_coefficients(&v, lmax, ulm) > 0);
        ts_val_power(lmax, ulm, P + q * (lmax + 1));
    }
    double mean[8] = {0}, kb[8], k = NAN, b = NAN;
    for (long q = 0; q < ns; q++)
        for (int l = 0; l <= lmax; l++) mean[l] += P[q * (lmax + 1) + l] / ns;
    CHECK(ts_val_fit_kappa(mean, 2, lmax, &k, &b) == 0);
    double s1 = 0, s2 = 0;
    for (int bl = 0; bl < nblocks; bl++) {
        double bm[8] = {0}, bb;
        const long per = ns / nblocks;
        for (long q = bl * per; q < (bl + 1) * per; q++)
            for (int l = 0; l <= lmax; l++) bm[l] += P[q * (lmax + 1) + l] / per;
        kb[bl] = NAN;
        ts_val_fit_kappa(bm, 2, lmax, &kb[bl], &bb);
        s1 += kb[bl], s2 += kb[bl] * kb[bl];
    }
    double err = sqrt(fmax(0, (s2 - s1 * s1 / nblocks) / (nblocks - 1)) / nblocks);
    fprintf(stderr, "  kappa %g, nshell 10, %ld sweeps: kappa_fit / kappa = %.3f +- %.3f, sigmabar %.2f\n", kappa,
            sweeps, k / kappa, err / kappa, b / k);
    const double tol = 4 * sqrt(anchor_err * anchor_err + seed_sd * seed_sd);
    CHECK_MSG(fabs(k / kappa - anchor) < tol, "kappa %g: kappa_fit / kappa = %.3f, anchor %.3f +- %.3f (tolerance %.3f)",
              kappa, k / kappa, anchor, anchor_err, tol);
    for (int l = 5; anchor_l && l <= 7; l++) {
        const double kl = 1.0 / (mean[l] * (l - 1) * (l + 2) * l * (l + 1)) / kappa;
        fprintf(stderr, "  per mode: kappa_%d / kappa = %.3f, anchor %.2f\n", l, kl, anchor_l[l]);
        CHECK_MSG(fabs(kl - anchor_l[l]) < 0.04, "kappa_%d / kappa = %.3f, anchor %.2f", l, kl, anchor_l[l]);
    }
    free(P);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* the anchors (the field's simulator, same protocol with 600 000 sweeps) and this protocol's seed
 * scatter (docs/accuracy.md) */
static void kappa_recovery(void)
{
    static const double anchor_l[8] = {0, 0, 0, 0, 0, 0.82, 0.79, 0.76};
    recover(20.0, 0.780, 0.017, 0.037, anchor_l);
}

static void kappa10_recovery(void)
{
    recover(10.0, 0.737, 0.013, 0.030, NULL);
}

TEST_MAIN("slow_kappa", synthetic_coefficients, fit_exact, synthetic_ensemble, kappa_recovery, kappa10_recovery)
