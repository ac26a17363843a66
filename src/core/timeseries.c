/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "timeseries.h"

#include <gsl/gsl_fft_halfcomplex.h>
#include <gsl/gsl_fft_real.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int64_t pow2_at_least(int64_t n)
{
    int64_t p = 1;
    while (p < n) p *= 2;
    return p;
}

/* buf[t] = sum_i y_i y_{i+t} for t < n, y = x[0..n) - mean, by a zero-padded FFT of length len >= 2n
 * (a power of two). */
static void autocorr_sums(const double *x, int64_t n, double mean, double *buf, int64_t len)
{
    for (int64_t i = 0; i < n; i++) buf[i] = x[i] - mean;
    memset(buf + n, 0, (size_t)(len - n) * sizeof *buf);
    gsl_fft_real_radix2_transform(buf, 1, (size_t)len);
    /* half-complex layout: buf[k] = Re z_k (k <= len/2), buf[len-k] = Im z_k (0 < k < len/2) */
    buf[0] *= buf[0];
    buf[len / 2] *= buf[len / 2];
    for (int64_t k = 1; k < len / 2; k++) {
        double re = buf[k], im = buf[len - k];
        buf[k] = re * re + im * im;
        buf[len - k] = 0.0;
    }
    gsl_fft_halfcomplex_radix2_inverse(buf, 1, (size_t)len);
}

static double mean_of(const double *x, int64_t n)
{
    double s = 0.0;
    for (int64_t i = 0; i < n; i++) s += x[i];
    return s / (double)n;
}

static double var_of(const double *x, int64_t n, double mean)
{
    double s = 0.0;
    for (int64_t i = 0; i < n; i++) s += (x[i] - mean) * (x[i] - mean);
    return s / (double)n;
}

/* Sokal's window on the sums of autocorr_sums. */
static void window_tau(const double *sums, int64_t n, ts_tau *out)
{
    out->tau = 1.0;
    out->var = sums[0] / (double)n;
    out->window = 0;
    out->converged = 1;
    /* a constant series (up to rounding): no correlation to measure */
    if (!(sums[0] > 0.0)) {
        out->var = 0.0;
        return;
    }
    const int64_t mmax = n / 2 > 1 ? n / 2 : 1;
    double tau = 1.0;
    out->converged = 0;
    int64_t m = 1;
    for (; m <= mmax && m < n; m++) {
        tau += 2.0 * sums[m] / sums[0];
        if ((double)m >= TS_TAU_WINDOW_C * tau) {
            out->converged = 1;
            break;
        }
    }
    out->tau = tau;
    out->window = m > mmax ? mmax : m;
}

/* The same window computed lag by lag, O(n) per lag, for the first TS_DIRECT_LAGS lags: cheaper than
 * the FFT when the correlation is short, as it usually is. Returns 1 if it settled the window (or the
 * series is constant), 0 if the FFT must take over. */
#define TS_DIRECT_LAGS 64
static int window_tau_direct(const double *x, int64_t n, double mean, ts_tau *out)
{
    double c0 = 0.0;
    for (int64_t i = 0; i < n; i++) c0 += (x[i] - mean) * (x[i] - mean);
    out->tau = 1.0;
    out->var = c0 / (double)n;
    out->window = 0;
    out->converged = 1;
    if (!(c0 > 0.0)) {
        out->var = 0.0;
        return 1;
    }
    const int64_t mmax = n / 2 > 1 ? n / 2 : 1;
    double tau = 1.0;
    for (int64_t m = 1; m <= mmax && m < n && m <= TS_DIRECT_LAGS; m++) {
        double c = 0.0;
        for (int64_t i = 0; i + m < n; i++) c += (x[i] - mean) * (x[i + m] - mean);
        tau += 2.0 * c / c0;
        if ((double)m >= TS_TAU_WINDOW_C * tau || m == mmax || m + 1 >= n) {
            out->tau = tau;
            out->window = m;
            out->converged = (double)m >= TS_TAU_WINDOW_C * tau;
            return 1;
        }
    }
    return 0;
}

/* tau of x[0..n) with buf (len >= 2n, a power of two) as FFT workspace. */
static void tau_of(const double *x, int64_t n, double *buf, int64_t len, ts_tau *out)
{
    const double mean = mean_of(x, n);
    if (window_tau_direct(x, n, mean, out)) return;
    autocorr_sums(x, n, mean, buf, len);
    window_tau(buf, n, out);
}

int ts_tau_int(const double *x, int64_t n, ts_tau *out)
{
    out->tau = 1.0;
    out->var = 0.0;
    out->window = 0;
    out->converged = 0;
    if (n < 2) return -1;
    int64_t len = pow2_at_least(2 * n);
    double *buf = malloc((size_t)len * sizeof *buf);
    if (!buf) return -1;
    tau_of(x, n, buf, len, out);
    free(buf);
    return 0;
}

const char *ts_steady_reason(int verdict)
{
    switch (verdict) {
    case TS_STEADY: return "steady";
    case TS_UNSTEADY_SHORT: return "too few samples";
    case TS_UNSTEADY_LATE: return "the detected start is in the last half";
    case TS_UNSTEADY_FEW: return "too few effective samples in the steady window";
    case TS_UNSTEADY_DRIFT: return "the two halves of the steady window differ";
    case TS_SERIES_UNDEFINED: return "undefined in the last snapshot";
    default: return "?";
    }
}

int ts_steady_state(const double *x, int64_t n, ts_steady *out)
{
    memset(out, 0, sizeof *out);
    out->mean = out->err = out->drift_z = NAN;
    out->tau = out->g = 1.0;
    int64_t first = n;
    while (first > 0 && isfinite(x[first - 1])) first--;
    out->first = first;
    out->start = first;
    const int64_t m = n - first;
    if (m == 0) {
        out->verdict = TS_SERIES_UNDEFINED;
        return 0;
    }
    int64_t len = pow2_at_least(2 * m);
    double *buf = malloc((size_t)len * sizeof *buf);
    if (!buf) return -1;

    /* trial starts: first .. n - TS_STEADY_MIN_SAMPLES (at least first), evenly spaced */
    int64_t last = n - TS_STEADY_MIN_SAMPLES;
    if (last < first) last = first;
    int64_t step = (last - first) / TS_STEADY_CANDIDATES + 1;
    int64_t best = first;
    double best_neff = -1.0;
    ts_tau best_tau = {1.0, 0.0, 0, 1};
    for (int64_t t0 = first; t0 <= last; t0 += step) {
        const int64_t nw = n - t0;
        ts_tau t;
        if (nw < 2) {
            t = (ts_tau){1.0, 0.0, 0, 1};
        } else {
            tau_of(x + t0, nw, buf, pow2_at_least(2 * nw), &t);
        }
        const double g = t.tau > 1.0 ? t.tau : 1.0;
        const double neff = (double)nw / g;
        if (neff > best_neff) {
            best_neff = neff;
            best = t0;
            best_tau = t;
        }
    }
    free(buf);

    const int64_t nw = n - best;
    out->start = best;
    out->n = nw;
    out->tau = best_tau.tau;
    out->window = best_tau.window;
    out->g = best_tau.tau > 1.0 ? best_tau.tau : 1.0;
    out->neff = (double)nw / out->g;
    out->mean = mean_of(x + best, nw);
    const double var = var_of(x + best, nw, out->mean);
    out->err = sqrt(var * out->g / (double)nw);

    /* drift between the halves of the window */
    const int64_t ha = nw / 2, hb = nw - ha;
    if (ha >= 1) {
        double ma = mean_of(x + best, ha), mb = mean_of(x + best + ha, hb);
        double va = var_of(x + best, ha, ma), vb = var_of(x + best + ha, hb, mb);
        double se = sqrt(out->g * (va / (double)ha + vb / (double)hb));
        out->drift_z = se > 0.0 ? (mb - ma) / se : (mb == ma ? 0.0 : copysign(INFINITY, mb - ma));
    } else {
        out->drift_z = 0.0;
    }

    /* the discarded part against the window: a late start counts only if what it discards differs
     * (an estimate of g from a short window is noisy enough to move the maximum of n_eff late in a
     * stationary series) */
    out->discard_z = 0.0;
    const int64_t nd = best - first;
    if (nd >= 1) {
        double md = mean_of(x + first, nd), vd = var_of(x + first, nd, md);
        double se = sqrt(out->g * vd / (double)nd + out->err * out->err);
        out->discard_z = se > 0.0 ? (md - out->mean) / se : (md == out->mean ? 0.0 : copysign(INFINITY, md - out->mean));
    }

    if (m < TS_STEADY_MIN_SAMPLES)
        out->verdict = TS_UNSTEADY_SHORT;
    else if (2 * nd > m && fabs(out->discard_z) > TS_STEADY_DRIFT_Z)
        out->verdict = TS_UNSTEADY_LATE;
    else if (out->neff < TS_STEADY_MIN_NEFF)
        out->verdict = TS_UNSTEADY_FEW;
    else if (fabs(out->drift_z) > TS_STEADY_DRIFT_Z)
        out->verdict = TS_UNSTEADY_DRIFT;
    else
        out->verdict = TS_STEADY;
    return 0;
}
