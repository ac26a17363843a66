/* SPDX-License-Identifier: GPL-3.0-or-later
 * timeseries: the autocorrelation time and the steady-state detector on synthetic series with known
 * answers. AR(1) x_t = phi x_{t-1} + e_t has tau_int = (1 + phi)/(1 - phi) and variance 1/(1 - phi^2)
 * for unit-variance e_t; the estimator's own sampling error (Sokal 1996, eq. 3.19: var(tau^)/tau^2 ~=
 * 2(2M + 1)/n for window M) sets the tolerances. Transients of known length are added to AR(1) noise. */
#include <math.h>
#include <stdlib.h>

#include "harness.h"
#include "rng.h"
#include "timeseries.h"

static double gauss(ts_rng *r)
{
    double u = ts_rng_uniform(r), v = ts_rng_uniform(r);
    if (u <= 0.0) u = 1e-300;
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

/* AR(1) with a stationary start */
static void ar1(ts_rng *r, double phi, int64_t n, double *x)
{
    double s = gauss(r) / sqrt(1.0 - phi * phi);
    for (int64_t i = 0; i < n; i++) {
        s = phi * s + (i ? gauss(r) : 0.0);
        x[i] = s;
    }
}

static void test_ar1_tau(void)
{
    const int64_t n = 20000, nd = 4000;
    const int seeds = 8;
    const double phis[] = {0.0, 0.5, 0.8, 0.9};
    double *x = malloc((size_t)n * sizeof *x);
    for (int k = 0; k < 4; k++) {
        const double phi = phis[k], tau = (1 + phi) / (1 - phi);
        const double sd = 1.0 / sqrt(1.0 - phi * phi);
        double sum = 0.0, sum_err = 0.0, sigma = 0.0, sigma_d = 0.0;
        for (int s = 0; s < seeds; s++) {
            ts_rng *r = ts_rng_create(1000 + 17 * (uint64_t)s + 100 * (uint64_t)k);
            ar1(r, phi, n, x);
            ts_rng_destroy(r);
            ts_tau t;
            CHECK(ts_tau_int(x, n, &t) == 0);
            CHECK(t.converged);
            sum += t.tau;
            sigma += tau * sqrt(2.0 * (2.0 * (double)t.window + 1.0) / (double)n);
            /* per seed: within 4 sigma of its own sampling error */
            CHECK_MSG(fabs(t.tau - tau) < 4.0 * tau * sqrt(2.0 * (2.0 * t.window + 1.0) / n),
                      "phi %g seed %d: tau %g, expected %g (window %lld)", phi, s, t.tau, tau, (long long)t.window);
            /* the detector on the first nd samples: a stationary series is steady, its window is not in
             * the last half (noise in g(t0) can move the maximum of n_eff later: for phi 0.9, n_w/tau is
             * ~200 and Sokal's relative error of g is ~0.3), the window mean agrees with the true mean 0,
             * and the standard error matches the analytic sd sqrt(tau / n_w) */
            ts_steady st;
            CHECK(ts_steady_state(x, nd, &st) == 0);
            CHECK_MSG(st.verdict == TS_STEADY, "phi %g seed %d: stationary AR(1) judged '%s' (z %g)", phi, s,
                      ts_steady_reason(st.verdict), st.drift_z);
            CHECK_MSG(st.start <= nd / 2, "phi %g seed %d: start %lld", phi, s, (long long)st.start);
            CHECK_MSG(fabs(st.mean) < 4.0 * st.err, "phi %g seed %d: mean %g +- %g, expected 0", phi, s, st.mean,
                      st.err);
            sum_err += st.err / (sd * sqrt(tau / (double)st.n));
            sigma_d += sqrt(2.0 * (2.0 * (double)st.window + 1.0) / (double)st.n);
        }
        const double mean_tau = sum / seeds;
        sigma /= seeds;
        /* mean over seeds: within 3 standard errors of the mean (independent seeds) */
        CHECK_MSG(fabs(mean_tau - tau) < 3.0 * sigma / sqrt((double)seeds), "phi %g: mean tau %g, expected %g +- %g",
                  phi, mean_tau, tau, 3.0 * sigma / sqrt((double)seeds));
        /* standard error of the mean over the detector's window, against sd sqrt(tau / n_w) with the
         * analytic sd and tau: the ratio's mean over seeds is 1 within 3 of its standard errors (the
         * relative error of the standard error is half that of tau; that of the variance is smaller) */
        sigma_d /= seeds;
        CHECK_MSG(fabs(sum_err / seeds - 1.0) < 3.0 * 0.5 * sigma_d / sqrt((double)seeds) + 0.01,
                  "phi %g: standard error / exact %g, expected 1 +- %g", phi, sum_err / seeds,
                  1.5 * sigma_d / sqrt((double)seeds) + 0.01);
    }
    free(x);
}

/* A step of height 10 sd lasting T0 samples on AR(1) noise (tau 3): the detected start is at the end of
 * the step or later (no earlier: one step sample costs more variance than it adds samples). How much
 * later is set by the estimator's noise: dropping a fraction D of the window gains effective samples
 * when g falls by more than D g, and the difference of g between two windows that share all but D of
 * their samples has a relative spread of about sqrt(2(2M + 1) D / n_w) (Sokal's variance, applied to
 * the part not shared), so the excess D n_w is typically 2(2M + 1) samples whatever n is (M = 15 here:
 * the smallest M >= 5 tau). Allowed: three times that, plus the spacing of the trial starts. */
static void test_step_transient(void)
{
    const int64_t n = 2000, t_end = 300;
    const double phi = 0.5, tau = 3.0, sd = 1.0 / sqrt(1 - phi * phi);
    const int64_t grid = (n - TS_STEADY_MIN_SAMPLES) / TS_STEADY_CANDIDATES + 1;
    double *x = malloc((size_t)n * sizeof *x);
    for (int s = 0; s < 6; s++) {
        ts_rng *r = ts_rng_create(77 + (uint64_t)s);
        ar1(r, phi, n, x);
        ts_rng_destroy(r);
        for (int64_t i = 0; i < t_end; i++) x[i] += 10.0 * sd;
        ts_steady st;
        CHECK(ts_steady_state(x, n, &st) == 0);
        const int64_t window = (int64_t)ceil(TS_TAU_WINDOW_C * tau);
        CHECK_MSG(st.start >= t_end && st.start <= t_end + grid + 3 * 2 * (2 * window + 1),
                  "seed %d: start %lld, step ends at %lld", s, (long long)st.start, (long long)t_end);
        CHECK_MSG(st.verdict == TS_STEADY, "seed %d: %s", s, ts_steady_reason(st.verdict));
        CHECK_MSG(fabs(st.mean) < 4.0 * st.err, "seed %d: mean %g +- %g, expected 0", s, st.mean, st.err);
    }
    free(x);
}

/* An exponential transient A exp(-t/T) with A = 20 sd, T = 100 on AR(1) noise (tau 3). It falls below
 * the noise's sd at t1 = T ln 20 ~ 300. The start must come after the transient has fallen to 2 sd
 * (T ln 10 ~ 230: keeping larger deviations inflates the variance) and before it is below sd/20 (T ln 400
 * ~ 600) plus the trial-start spacing: beyond that there is nothing left to remove. The mean over the
 * window must agree with 0 within 4 standard errors (no bias left). */
static void test_exponential_transient(void)
{
    const int64_t n = 4000;
    const double phi = 0.5, sd = 1.0 / sqrt(1 - phi * phi), A = 20.0 * sd, T = 100.0;
    const int64_t grid = (n - TS_STEADY_MIN_SAMPLES) / TS_STEADY_CANDIDATES + 1;
    double *x = malloc((size_t)n * sizeof *x);
    for (int s = 0; s < 6; s++) {
        ts_rng *r = ts_rng_create(500 + (uint64_t)s);
        ar1(r, phi, n, x);
        ts_rng_destroy(r);
        for (int64_t i = 0; i < n; i++) x[i] += A * exp(-(double)i / T);
        ts_steady st;
        CHECK(ts_steady_state(x, n, &st) == 0);
        const double lo = T * log(A / (2 * sd)), hi = T * log(20 * A / sd) + (double)grid;
        CHECK_MSG((double)st.start >= lo && (double)st.start <= hi, "seed %d: start %lld, expected in [%g, %g]", s,
                  (long long)st.start, lo, hi);
        CHECK_MSG(st.verdict == TS_STEADY, "seed %d: %s", s, ts_steady_reason(st.verdict));
        CHECK_MSG(fabs(st.mean) < 4.0 * st.err, "seed %d: mean %g +- %g, expected 0", s, st.mean, st.err);
    }
    free(x);
}

/* A pure trend (with and without noise) never reaches a steady state. */
static void test_trend_not_steady(void)
{
    const int64_t n = 1000;
    double *x = malloc((size_t)n * sizeof *x);
    for (int s = 0; s < 6; s++) {
        ts_rng *r = ts_rng_create(900 + (uint64_t)s);
        ar1(r, 0.5, n, x);
        ts_rng_destroy(r);
        /* a drift of 10 sd over the run */
        for (int64_t i = 0; i < n; i++) x[i] += 10.0 * (double)i / (double)n * (1.0 / sqrt(0.75));
        ts_steady st;
        CHECK(ts_steady_state(x, n, &st) == 0);
        CHECK_MSG(st.verdict != TS_STEADY, "seed %d: a trend judged steady (start %lld, z %g)", s,
                  (long long)st.start, st.drift_z);
    }
    for (int64_t i = 0; i < n; i++) x[i] = 0.5 * (double)i;
    ts_steady st;
    CHECK(ts_steady_state(x, n, &st) == 0);
    CHECK(st.verdict != TS_STEADY);
    free(x);
}

/* False alarms on a stationary series in the regime that validation/scenes.sh relies on (docs/scenes.md):
 * AR(1) with phi = 0.9 (tau 19) over n = 2000 samples, n/tau ~ 105. A stationary series has neither a
 * transient nor a drift, so every "not steady" is a false alarm. Rules 2 and 4 are 3-sigma tests (0.3 %
 * each with an exact g, 1.2 of 200 seeds together); the noise of g raises that. Allowed: at most 2.5 %
 * of 200 seeds (5). Rule 2 without its significance test (any late start rejected) gives 7 here. */
static void test_stationary_false_alarms(void)
{
    const int64_t n = 2000;
    const int seeds = 200;
    double *x = malloc((size_t)n * sizeof *x);
    int bad = 0;
    for (int s = 0; s < seeds; s++) {
        ts_rng *r = ts_rng_create(3000 + (uint64_t)s);
        ar1(r, 0.9, n, x);
        ts_rng_destroy(r);
        ts_steady st;
        CHECK(ts_steady_state(x, n, &st) == 0);
        if (st.verdict != TS_STEADY) bad++;
    }
    CHECK_MSG(bad <= seeds / 40, "%d of %d stationary AR(1) series judged not steady", bad, seeds);
    free(x);
}

static void test_edge_cases(void)
{
    double c[50];
    for (int i = 0; i < 50; i++) c[i] = 2.5;
    ts_steady st;
    CHECK(ts_steady_state(c, 50, &st) == 0);
    CHECK(st.verdict == TS_STEADY);
    CHECK(st.start == 0 && st.n == 50);
    CHECK_NEAR(st.mean, 2.5, 1e-15, 0);
    CHECK_NEAR(st.err, 0.0, 1e-15, 0);
    CHECK_NEAR(st.neff, 50.0, 1e-12, 0);

    /* too short */
    CHECK(ts_steady_state(c, 5, &st) == 0);
    CHECK(st.verdict == TS_UNSTEADY_SHORT);

    /* non-finite samples: only the tail after the last one is used */
    c[10] = NAN;
    CHECK(ts_steady_state(c, 50, &st) == 0);
    CHECK(st.first == 11 && st.start >= 11);
    CHECK(st.verdict == TS_STEADY);
    c[49] = NAN;
    CHECK(ts_steady_state(c, 50, &st) == 0);
    CHECK(st.verdict == TS_SERIES_UNDEFINED);
    CHECK(isnan(st.mean));

    /* tau of an alternating series is below 1 (negative correlation); g is clipped at 1 */
    double alt[64];
    for (int i = 0; i < 64; i++) alt[i] = (i % 2) ? 1.0 : -1.0;
    ts_tau t;
    CHECK(ts_tau_int(alt, 64, &t) == 0);
    CHECK(t.tau < 1.0);
}

TEST_MAIN("timeseries", test_ar1_tau, test_step_transient, test_exponential_transient, test_trend_not_steady,
          test_stationary_false_alarms, test_edge_cases)
