/* SPDX-License-Identifier: GPL-3.0-or-later
 * Small statistics for the validation tool: mean, integrated autocorrelation time, two-sample
 * Kolmogorov-Smirnov statistic and its asymptotic p-value. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "valid.h"

double ts_val_mean(const double *x, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++) s += x[i];
    return n ? s / (double)n : 0.0;
}

double ts_val_tau_int(const double *x, size_t n)
{
    if (n < 4) return 0.5;
    double mu = ts_val_mean(x, n), c0 = 0;
    for (size_t i = 0; i < n; i++) c0 += (x[i] - mu) * (x[i] - mu);
    c0 /= (double)n;
    if (!(c0 > 0)) return 0.5;
    double tau = 0.5;
    for (size_t t = 1; t < n / 2; t++) {
        double c = 0;
        for (size_t i = 0; i + t < n; i++) c += (x[i] - mu) * (x[i + t] - mu);
        tau += c / (double)n / c0;
        if ((double)t >= 6.0 * tau) break; /* Sokal's window */
    }
    return tau < 0.5 ? 0.5 : tau;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double ts_val_ks_statistic(const double *a, size_t na, const double *b, size_t nb)
{
    double *sa = malloc(sizeof(double) * na), *sb = malloc(sizeof(double) * nb);
    if (!sa || !sb || !na || !nb) {
        free(sa);
        free(sb);
        return NAN;
    }
    memcpy(sa, a, sizeof(double) * na);
    memcpy(sb, b, sizeof(double) * nb);
    qsort(sa, na, sizeof(double), cmp_double);
    qsort(sb, nb, sizeof(double), cmp_double);
    size_t i = 0, j = 0;
    double D = 0;
    while (i < na && j < nb) {
        double x = sa[i] < sb[j] ? sa[i] : sb[j];
        while (i < na && sa[i] <= x) i++;
        while (j < nb && sb[j] <= x) j++;
        double d = fabs((double)i / (double)na - (double)j / (double)nb);
        if (d > D) D = d;
    }
    free(sa);
    free(sb);
    return D;
}

double ts_val_ks_pvalue(double D, double n1, double n2)
{
    double ne = n1 * n2 / (n1 + n2), sq = sqrt(ne);
    double lambda = (sq + 0.12 + 0.11 / sq) * D;
    if (lambda < 0.2) return 1.0;
    double q = 0, sign = 1;
    for (int j = 1; j <= 100; j++) {
        double term = sign * exp(-2.0 * j * j * lambda * lambda);
        q += term;
        if (fabs(term) < 1e-12 * fabs(q)) break;
        sign = -sign;
    }
    q *= 2;
    return q < 0 ? 0 : (q > 1 ? 1 : q);
}
