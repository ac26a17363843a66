/* SPDX-License-Identifier: GPL-3.0-or-later
 * `ts_validate ulm2 FILE`: the bending rigidity from a run's shape spectrum (ulm2.csv, written by
 * trisurf when the tape sets spherical_harmonics_coefficients; docs/output.md), with the estimator and
 * the Milner-Safran fit of the `kappa` subcommand and its error bars from independent blocks
 * (docs/validation.md). The columns are |u_lm|^2 of the complex convention for m >= 0, so the
 * per-degree power is P_l = (|u_l0|^2 + 2 sum_{m>0} |u_lm|^2) / (2l + 1), the m-average of the real
 * coefficients that `kappa` fits (src/core/shmodes.h). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "valid.h"

int ts_val_cmd_ulm2(int argc, char **argv);

static void ulm2_usage(FILE *f)
{
    fprintf(f,
            "usage: ts_validate ulm2 FILE [--lmin L] [--lmax L] [--skip N] [--blocks B]\n"
            "  kappa from the shape spectrum FILE (a run's ulm2.csv): the per-degree powers of the rows\n"
            "  after the first N (--skip, default 0: discard the equilibration) are averaged and fitted\n"
            "  with Milner-Safran over lmin <= l <= lmax (default 2 and min(L - 1, 9); floor(sqrt(N)/3)\n"
            "  for N vertices is the validated choice); error bars: std of the fits of B consecutive\n"
            "  blocks (default 8) / sqrt(B). Prints a CSV header and one row.\n");
}

/* Parse a whole line of reals after the two integer columns; returns the number of values, -1 on a
 * malformed field. */
static int parse_row(char *line, long *timestep, long *iteration, double *vals, int nvals)
{
    char *end;
    errno = 0;
    *timestep = strtol(line, &end, 10);
    if (end == line || *end != ',') return -1;
    char *s = end + 1;
    *iteration = strtol(s, &end, 10);
    if (end == s || *end != ',') return -1;
    s = end + 1;
    int n = 0;
    for (;;) {
        if (n == nvals) return -1;
        vals[n++] = strtod(s, &end);
        if (end == s) return -1;
        if (*end == ',') {
            s = end + 1;
            continue;
        }
        if (*end == '\n' || *end == '\r' || *end == '\0') break;
        return -1;
    }
    return n;
}

int ts_val_cmd_ulm2(int argc, char **argv)
{
    const char *path = NULL;
    int lmin = 2, lmax = 0, blocks = 8;
    long skip = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            ulm2_usage(stdout);
            return 0;
        }
        if (a[0] != '-') {
            if (path) goto usage;
            path = a;
            continue;
        }
        if (i + 1 >= argc) goto usage;
        char *end;
        long x = strtol(argv[++i], &end, 10);
        if (*end || end == argv[i]) goto usage;
        if (!strcmp(a, "--lmin") && x >= 2 && x <= 200) lmin = (int)x;
        else if (!strcmp(a, "--lmax") && x >= 3 && x <= 200) lmax = (int)x;
        else if (!strcmp(a, "--blocks") && x >= 2 && x <= 1000) blocks = (int)x;
        else if (!strcmp(a, "--skip") && x >= 0) skip = x;
        else goto usage;
    }
    if (!path) goto usage;

    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "%s: error: cannot open: %s\n", path, strerror(errno));
        return 1;
    }
    char *line = NULL;
    size_t cap = 0;
    int rc = 1;
    double *vals = NULL, *P = NULL, *mean = NULL, *bk = NULL, *bb = NULL, *bm = NULL;
    long nrows = 0, caprows = 0, lineno = 1;
    double sumR = 0;
    /* header: timestep,OuterLoop,R then l<l>m<m> for l = 0..L-1, m = 0..l */
    if (getline(&line, &cap, f) < 0 || strncmp(line, "timestep,OuterLoop,R", 20) != 0) {
        fprintf(stderr, "%s:1: error: not a ulm2.csv header (expected timestep,OuterLoop,R,l0m0,...)\n", path);
        goto done;
    }
    int ncols = 0, L = 0;
    for (const char *c = line + 20; *c == ','; ncols++) {
        int l, m, used = 0;
        if (sscanf(c, ",l%dm%d%n", &l, &m, &used) != 2 || l != L || m < 0 || m > l) {
            fprintf(stderr, "%s:1: error: column %d is not l%dm%d\n", path, ncols + 4, L, m);
            goto done;
        }
        if (m == l) L++;
        c += used;
    }
    if (L < 1 || ncols != L * (L + 1) / 2) {
        fprintf(stderr, "%s:1: error: the l<l>m<m> columns stop inside a degree\n", path);
        goto done;
    }
    const int lhi = L - 1;
    if (!lmax) lmax = lhi < 9 ? lhi : 9;
    if (lmax > lhi || lmax <= lmin) {
        fprintf(stderr, "ts_validate ulm2: the fit needs lmin < lmax <= %d (the file has l <= %d), got %d..%d\n",
                lhi, lhi, lmin, lmax);
        goto done;
    }
    vals = malloc(sizeof(double) * (size_t)(ncols + 1));
    if (!vals) goto oom;
    for (;;) {
        ssize_t len = getline(&line, &cap, f);
        if (len < 0) break;
        lineno++;
        long ts, it;
        if (len == 0 || line[len - 1] != '\n') {
            fprintf(stderr, "%s:%ld: note: incomplete last line ignored\n", path, lineno);
            break;
        }
        if (parse_row(line, &ts, &it, vals, ncols + 1) != ncols + 1) {
            fprintf(stderr, "%s:%ld: error: expected %d numbers after timestep and OuterLoop\n", path, lineno,
                    ncols + 1);
            goto done;
        }
        if (lineno - 1 <= skip) continue;
        if (nrows == caprows) {
            long nc = caprows ? 2 * caprows : 256;
            double *q = realloc(P, sizeof(double) * (size_t)nc * (size_t)(lmax + 1));
            if (!q) goto oom;
            P = q;
            caprows = nc;
        }
        /* P_l from the complex powers: m = 0 once, m > 0 twice (+-m) */
        double *pl = P + (size_t)nrows * (size_t)(lmax + 1);
        for (int l = 0; l <= lmax; l++) {
            const double *u = vals + 1 + l * (l + 1) / 2;
            double s = u[0];
            for (int m = 1; m <= l; m++) s += 2 * u[m];
            pl[l] = s / (2 * l + 1);
        }
        sumR += vals[0];
        nrows++;
    }
    if (ferror(f)) {
        fprintf(stderr, "%s: error: cannot read: %s\n", path, strerror(errno));
        goto done;
    }
    const long per = nrows / blocks;
    if (per < 1) {
        fprintf(stderr, "ts_validate ulm2: %ld rows after --skip %ld: fewer than the %d blocks\n", nrows, skip, blocks);
        goto done;
    }
    mean = calloc((size_t)(lmax + 1), sizeof *mean);
    bm = calloc((size_t)(lmax + 1), sizeof *bm);
    bk = calloc((size_t)blocks, sizeof *bk);
    bb = calloc((size_t)blocks, sizeof *bb);
    if (!mean || !bm || !bk || !bb) goto oom;
    for (long s = 0; s < nrows; s++)
        for (int l = 0; l <= lmax; l++) mean[l] += P[(size_t)s * (size_t)(lmax + 1) + (size_t)l] / (double)nrows;
    double kfit = NAN, bfit = NAN;
    if (ts_val_fit_kappa(mean, lmin, lmax, &kfit, &bfit) != 0) {
        fprintf(stderr, "ts_validate ulm2: the fit failed (a mean power P_l is not positive?)\n");
        goto done;
    }
    /* independent blocks of consecutive rows (the last nrows % blocks rows are left out of them) */
    double sk = 0, skk = 0, sb = 0, sbb = 0, ss = 0, sss = 0;
    int bad = 0;
    for (int bl = 0; bl < blocks; bl++) {
        for (int l = 0; l <= lmax; l++) bm[l] = 0;
        for (long s = bl * per; s < (bl + 1) * per; s++)
            for (int l = 0; l <= lmax; l++) bm[l] += P[(size_t)s * (size_t)(lmax + 1) + (size_t)l] / (double)per;
        if (ts_val_fit_kappa(bm, lmin, lmax, &bk[bl], &bb[bl]) != 0) bad++;
        sk += bk[bl], skk += bk[bl] * bk[bl], sb += bb[bl], sbb += bb[bl] * bb[bl];
        ss += bb[bl] / bk[bl], sss += (bb[bl] / bk[bl]) * (bb[bl] / bk[bl]);
    }
    if (bad) fprintf(stderr, "ts_validate ulm2: the fit failed in %d of %d blocks: no error bars\n", bad, blocks);
    const double nb = blocks;
    double kerr = bad ? NAN : sqrt(fmax(0, (skk - sk * sk / nb) / (nb - 1)) / nb);
    double berr = bad ? NAN : sqrt(fmax(0, (sbb - sb * sb / nb) / (nb - 1)) / nb);
    double serr = bad ? NAN : sqrt(fmax(0, (sss - ss * ss / nb) / (nb - 1)) / nb);
    printf("file,rows,skip,lmin,lmax,blocks,kappa_fit,kappa_err,b_fit,b_err,sigma_bar,sigma_bar_err,mean_R\n");
    printf("%s,%ld,%ld,%d,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", path, nrows, skip, lmin, lmax, blocks, kfit, kerr,
           bfit, berr, bfit / kfit, serr, sumR / (double)nrows);
    rc = 0;
    goto done;
oom:
    fprintf(stderr, "ts_validate ulm2: out of memory\n");
done:
    free(line), free(vals), free(P), free(mean), free(bm), free(bk), free(bb);
    fclose(f);
    return rc;
usage:
    ulm2_usage(stderr);
    return 2;
}
