/* SPDX-License-Identifier: GPL-3.0-or-later
 * timeseries: steady-state statistics of one measure sampled once per snapshot (pure math, no I/O).
 *
 * - Integrated autocorrelation time by Sokal's automatic windowing: tau(M) = 1 + 2 sum_{t=1..M} rho(t)
 *   with the smallest window M >= TS_TAU_WINDOW_C tau(M) (A. D. Sokal, "Monte Carlo methods in
 *   statistical mechanics", 1996, section 3). rho is the normalised autocovariance (1/n convention),
 *   computed by FFT. For an AR(1) series with coefficient phi, tau = (1 + phi)/(1 - phi).
 * - Statistical inefficiency g = max(tau, 1) (a negatively correlated series is not credited with more
 *   than n independent samples); effective samples n_eff = n/g; standard error sqrt(var g/n).
 * - Equilibration detector: the start t0 that maximises the effective samples (n - t0)/g(t0) of the
 *   window [t0, n) (J. D. Chodera, J. Chem. Theory Comput. 12, 1799 (2016)), over up to
 *   TS_STEADY_CANDIDATES evenly spaced t0.
 * - "No steady state yet" (docs/analysis.md): fewer than TS_STEADY_MIN_SAMPLES samples; or the detected
 *   start lies in the last half of the series and the discarded samples' mean differs from the
 *   window's by more than TS_STEADY_DRIFT_Z combined standard errors (a real transient, not noise in
 *   g); or the window has fewer than TS_STEADY_MIN_NEFF effective samples; or the means of the
 *   window's two halves differ by more than TS_STEADY_DRIFT_Z combined standard errors (each half's
 *   variance with the whole window's g).
 * Written by hand rather than taken from pymbar (python3-pymbar) because the numbers come from the C
 * program; pymbar serves as the oracle idea, not as code. */
#ifndef TS_CORE_TIMESERIES_H
#define TS_CORE_TIMESERIES_H

#include <stdint.h>

#define TS_TAU_WINDOW_C 5.0      /* Sokal's window constant c */
#define TS_STEADY_CANDIDATES 200 /* at most this many trial starts t0 */
#define TS_STEADY_MIN_SAMPLES 8  /* fewer samples: not steady (too short to tell) */
#define TS_STEADY_MIN_NEFF 10.0  /* fewer effective samples in the window: not steady */
#define TS_STEADY_DRIFT_Z 3.0    /* half-to-half difference, in combined standard errors */

/* Integrated autocorrelation time of x[0..n). */
typedef struct ts_tau {
    double tau;    /* 1 + 2 sum_{t=1..window} rho(t); 1 for a constant series */
    double var;    /* variance of the series (1/n convention) */
    int64_t window;/* the window M */
    int converged; /* 1 if M >= c tau(M) was reached before M = n/2 */
} ts_tau;

/* 0, or -1 when out of memory or n < 2 (then *out is tau 1, var 0). x must be finite. */
int ts_tau_int(const double *x, int64_t n, ts_tau *out);

/* Verdicts of ts_steady_state. */
enum {
    TS_STEADY = 0,
    TS_UNSTEADY_SHORT = 1,     /* fewer than TS_STEADY_MIN_SAMPLES usable samples */
    TS_UNSTEADY_LATE = 2,      /* the detected start is in the last half, after a significant transient */
    TS_UNSTEADY_FEW = 3,       /* fewer than TS_STEADY_MIN_NEFF effective samples in the window */
    TS_UNSTEADY_DRIFT = 4,     /* the two halves of the window differ significantly */
    TS_SERIES_UNDEFINED = 5    /* the last sample is not finite (e.g. l_p without clusters > 1) */
};

typedef struct ts_steady {
    int verdict;      /* TS_STEADY or why not */
    int64_t first;    /* first finite sample after the last non-finite one (the usable tail) */
    int64_t start;    /* detected start t0 (index into the full series) */
    int64_t n;        /* samples in the window [start, end) */
    double mean;      /* mean over the window */
    double err;       /* its standard error sqrt(var g / n) */
    double tau;       /* integrated autocorrelation time of the window (Sokal) */
    int64_t window;   /* its Sokal window M */
    double g;         /* statistical inefficiency max(tau, 1) */
    double neff;      /* n / g */
    double drift_z;   /* (mean of second half - mean of first half) / combined standard error */
    double discard_z; /* (mean of the discarded samples [first, start) - mean) / combined standard error
                       * (0 when nothing is discarded) */
} ts_steady;

/* Steady-state analysis of x[0..n) (non-finite samples allowed: only the tail after the last one is
 * used). Returns 0 (with out->verdict set), or -1 when out of memory. */
int ts_steady_state(const double *x, int64_t n, ts_steady *out);

/* Short English reason for a verdict ("steady", "start in the last half", ...). */
const char *ts_steady_reason(int verdict);

#endif
