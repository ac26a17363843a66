/* SPDX-License-Identifier: GPL-3.0-or-later
 * Slow (ctest label "slow"): statistical equivalence with the core of 61a84eb over independent
 * replicas (issue 21, docs/performance.md "Checking a faster core for bias").
 *
 * A change to the core that changes the bits of the trajectories (another draw order, another
 * rounding, another data layout) must leave the Markov kernel, and so every ensemble figure, as it
 * was. This test runs NSEED replicas of two tapes at nshell 6 (N = 182): passive (no CMC) and active
 * (18 CMC: c0 0.5, w 1.5, f 0.7, force model 0), kappa 20, stepsize 0.15, dmax 1.7. (A small mesh:
 * the scatter of a replica's figures comes from the slow shape and valence fluctuations, and these
 * relax in fewer sweeps on a small mesh, so more of them fit in the same CPU time.) Protocol per
 * replica: from the bipyramid, BURN sweeps discarded, then MEAS sweeps over which it takes the vertex
 * and flip acceptance, the means of V, A and E_bend (after every sweep), of the three eigenvalues of
 * the gyration tensor of the vertices, lambda_1^2 >= lambda_2^2 >= lambda_3^2, and (active) of the
 * mean cluster size <N> (every EVERY sweeps). After the burn-in the vertex acceptance scatters by
 * 0.13-0.24% between replicas, so a 1% bias in it is some 30 standard errors of the test. The flip
 * acceptance scatters by 3-3.5% (binomial noise alone would be 0.2%): it follows the replica's area
 * (correlation -0.86 to -0.90; a larger membrane has longer bonds, whose flips the length test
 * rejects more often). So the test also compares the flip acceptance at the reference's mean area,
 * acc_flip_at_A = acc_flip - beta (A - A_ref), with the slope beta of the reference's replicas
 * (acc_flip_slope_A): the same functional for both cores, with 1.5-1.7% scatter, which brings a 1%
 * bias in the flip acceptance to about |z| = 4 with NSEED and NREF replicas. Most of the flip
 * acceptance's scatter is in the hard tests (which bonds the length test lets through), so the test
 * also takes the acceptance among the moves that reached the Metropolis test, accepted / (accepted +
 * rejected by Metropolis), for vertex moves and flips (acc_vertex_metropolis, acc_flip_metropolis).
 * These scatter by 0.05-0.16% per replica, so a bias in the Metropolis decision (the energy change or
 * the rule) of 0.03-0.1% gives |z| = 4; a 1% bias gives |z| = 44-140 (docs/performance.md). They
 * count as the reference core does: the hard tests first, then Metropolis. The flip kernel itself
 * is checked move by move, against min(1, exp(-dE)) with dE from an independent recomputation, by
 * unit.detailed_balance.
 *
 * The reference (validation/results/equivalence_reference.csv) holds, per tape and figure, the mean and
 * the standard deviation over NREF replicas (seeds 5001 ..) run with the core of 61a84eb, and the
 * command that produced it (docs/performance.md). The test runs NSEED other seeds (1 ..) and requires
 * |z| < 4 for every figure, z = (mean - ref) / sqrt(sd^2 / NSEED + sd_ref^2 / NREF). It prints, per
 * figure, the smallest relative bias that would give |z| = 4. `--replicas N` prints every replica's
 * figures for seeds 1 .. N instead (analysis). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clusters.h"
#include "energy.h"
#include "harness.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

enum { F_ACCV, F_ACCF, F_V, F_A, F_EB, F_L1, F_L2, F_L3, F_N, F_ACCF_A, F_ACCV_M, F_ACCF_M, NFIG };
static const char *const fig_name[NFIG] = {"acc_vertex",    "acc_flip",     "V",          "A",
                                           "E_bend",        "lambda1_sq",   "lambda2_sq", "lambda3_sq",
                                           "mean_cluster",  "acc_flip_at_A", "acc_vertex_metropolis",
                                           "acc_flip_metropolis"};
enum { BURN = 4000, MEAS = 30000, EVERY = 5, NSEED = 48 };

static void tape(ts_params *p, bool active)
{
    ts_params_defaults(p);
    p->nshell = 6;
    p->kappa = 20.0;
    p->stepsize = 0.15;
    p->dmax = 1.7;
    p->ncmc = active ? 18 : 0;
    p->c0 = 0.5;
    p->w = 1.5;
    p->f = 0.7;
}

/* Eigenvalues of the symmetric 3x3 matrix (a00 a11 a22 a01 a02 a12), largest first (the trigonometric
 * solution of the characteristic cubic). */
static void eig3(const double a[6], double ev[3])
{
    const double q = (a[0] + a[1] + a[2]) / 3.0;
    const double p1 = a[3] * a[3] + a[4] * a[4] + a[5] * a[5];
    const double p2 = (a[0] - q) * (a[0] - q) + (a[1] - q) * (a[1] - q) + (a[2] - q) * (a[2] - q) + 2.0 * p1;
    const double p = sqrt(p2 / 6.0);
    if (p == 0.0) {
        ev[0] = ev[1] = ev[2] = q;
        return;
    }
    const double b0 = (a[0] - q) / p, b1 = (a[1] - q) / p, b2 = (a[2] - q) / p;
    const double b01 = a[3] / p, b02 = a[4] / p, b12 = a[5] / p;
    const double det = b0 * (b1 * b2 - b12 * b12) - b01 * (b01 * b2 - b12 * b02) + b02 * (b01 * b12 - b1 * b02);
    const double r = fmax(-1.0, fmin(1.0, det / 2.0));
    const double phi = acos(r) / 3.0;
    ev[0] = q + 2.0 * p * cos(phi);
    ev[2] = q + 2.0 * p * cos(phi + 2.0 * acos(-1.0) / 3.0);
    ev[1] = 3.0 * q - ev[0] - ev[2];
}

/* Gyration tensor of the vertices about their centroid: its eigenvalues, largest first. */
static void gyration(const ts_vesicle *v, double ev[3])
{
    const int32_t n = v->m.nv;
    double c[3] = {0, 0, 0};
    for (int32_t i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) c[k] += v->m.x[i][k];
    for (int k = 0; k < 3; k++) c[k] /= n;
    double g[6] = {0, 0, 0, 0, 0, 0};
    for (int32_t i = 0; i < n; i++) {
        const double x = v->m.x[i][0] - c[0], y = v->m.x[i][1] - c[1], z = v->m.x[i][2] - c[2];
        g[0] += x * x, g[1] += y * y, g[2] += z * z, g[3] += x * y, g[4] += x * z, g[5] += y * z;
    }
    for (int k = 0; k < 6; k++) g[k] /= n;
    eig3(g, ev);
}

static void one_run(bool active, uint64_t seed, int32_t *ws, double out[NFIG])
{
    ts_params p;
    tape(&p, active);
    ts_rng *rng = ts_rng_create(seed);
    ts_vesicle v;
    CHECK(rng && ts_vesicle_create(&v, &p, rng) == 0);
    for (int s = 0; s < BURN; s++) ts_sweep(&v, rng);
    const ts_counters c0 = v.count;
    double sum[NFIG] = {0};
    int nsamp = 0;
    for (int s = 0; s < MEAS; s++) {
        ts_sweep(&v, rng);
        ts_energy e;
        ts_energy_sum(&v, &e);
        sum[F_V] += v.volume, sum[F_A] += v.total_area, sum[F_EB] += e.bending;
        if ((s + 1) % EVERY == 0) {
            double ev[3];
            gyration(&v, ev);
            sum[F_L1] += ev[0], sum[F_L2] += ev[1], sum[F_L3] += ev[2];
            ts_cluster_stats cs;
            ts_clusters(&v.m, v.species, ws, &cs);
            sum[F_N] += cs.mean;
            nsamp++;
        }
    }
    out[F_ACCV] = (double)(v.count.vertex_result[TS_MOVE_ACCEPTED] - c0.vertex_result[TS_MOVE_ACCEPTED]) /
                  (double)(v.count.vertex_attempts - c0.vertex_attempts);
    out[F_ACCF] = (double)(v.count.flip_result[TS_MOVE_ACCEPTED] - c0.flip_result[TS_MOVE_ACCEPTED]) /
                  (double)(v.count.flip_attempts - c0.flip_attempts);
    /* among the moves that reached the Metropolis test: accepted / (accepted + rejected by it) */
    const uint64_t va = v.count.vertex_result[TS_MOVE_ACCEPTED] - c0.vertex_result[TS_MOVE_ACCEPTED];
    const uint64_t vm = v.count.vertex_result[TS_REJ_METROPOLIS] - c0.vertex_result[TS_REJ_METROPOLIS];
    const uint64_t fa = v.count.flip_result[TS_MOVE_ACCEPTED] - c0.flip_result[TS_MOVE_ACCEPTED];
    const uint64_t fm = v.count.flip_result[TS_REJ_METROPOLIS] - c0.flip_result[TS_REJ_METROPOLIS];
    out[F_ACCV_M] = (double)va / (double)(va + vm);
    out[F_ACCF_M] = (double)fa / (double)(fa + fm);
    for (int f = F_V; f <= F_EB; f++) out[f] = sum[f] / MEAS;
    for (int f = F_L1; f <= F_N; f++) out[f] = sum[f] / nsamp;
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* The replicas' figures: o[k * NFIG + f] for replica k (seeds first, first + 1, ...). */
static double *replicas(bool active, uint64_t first, int n)
{
    int32_t *ws = malloc(sizeof *ws * (size_t)ts_clusters_workspace_len(5 * 6 * 6 + 2));
    double *o = malloc(sizeof *o * (size_t)n * NFIG);
    CHECK(ws != NULL && o != NULL);
    for (int k = 0; k < n; k++) one_run(active, first + (uint64_t)k, ws, o + (size_t)k * NFIG);
    free(ws);
    return o;
}

/* Mean and standard deviation over n replicas of figure f, or (f = F_ACCF_A) of the flip acceptance
 * at the area a0: acc_flip - beta (A - a0). */
static void stats(const double *o, int n, int f, double beta, double a0, double *mean, double *sd)
{
    double s1 = 0, s2 = 0;
    for (int k = 0; k < n; k++) {
        const double *r = o + (size_t)k * NFIG;
        const double y = f == F_ACCF_A ? r[F_ACCF] - beta * (r[F_A] - a0) : r[f];
        s1 += y, s2 += y * y;
    }
    *mean = s1 / n;
    *sd = sqrt(fmax(0, (s2 - s1 * s1 / n) / (n - 1)));
}

/* The least-squares slope of the flip acceptance on the area over n replicas. */
static double slope_flip_on_area(const double *o, int n)
{
    double ma = 0, mf = 0, saf = 0, saa = 0;
    for (int k = 0; k < n; k++) ma += o[(size_t)k * NFIG + F_A] / n, mf += o[(size_t)k * NFIG + F_ACCF] / n;
    for (int k = 0; k < n; k++) {
        const double da = o[(size_t)k * NFIG + F_A] - ma, df = o[(size_t)k * NFIG + F_ACCF] - mf;
        saf += da * df, saa += da * da;
    }
    return saa > 0 ? saf / saa : 0.0;
}

static int read_reference(const char *tape, const char *figure, double *mean, double *sd, int *n)
{
    return ts_test_reference(TS_SOURCE_DIR "/validation/results/equivalence_reference.csv", tape, figure, mean, sd, n);
}

static void check_tape(bool active)
{
    const char *name = active ? "active" : "passive";
    double *o = replicas(active, 1, NSEED);
    double beta = NAN, a0 = NAN, dummy;
    int nb = 0;
    CHECK_MSG(read_reference(name, "acc_flip_slope_A", &beta, &dummy, &nb) == 0 &&
                  read_reference(name, "A", &a0, &dummy, &nb) == 0,
              "no reference for %s acc_flip_slope_A and A", name);
    for (int f = 0; f < NFIG; f++) {
        if (!active && f == F_N) continue; /* no CMC */
        double mean, sd, rm = NAN, rs = NAN;
        int rn = 1;
        stats(o, NSEED, f, beta, a0, &mean, &sd);
        CHECK_MSG(read_reference(name, fig_name[f], &rm, &rs, &rn) == 0, "no reference for %s %s", name, fig_name[f]);
        const double se = sqrt(sd * sd / NSEED + rs * rs / rn), z = (mean - rm) / se;
        fprintf(stderr, "  %s %-13s %.6g +- %.2g (sd %.2g, %d seeds), 61a84eb %.6g +- %.2g: z = %5.2f, |z| = 4 at a %.2f%% bias\n",
                name, fig_name[f], mean, sd / sqrt(NSEED), sd, NSEED, rm, rs / sqrt(rn), z, 400.0 * se / fabs(rm));
        CHECK_MSG(fabs(z) < 4, "%s %s: z = %.2f", name, fig_name[f], z);
    }
    free(o);
}

static void passive(void) { check_tape(false); }
static void active(void) { check_tape(true); }

/* --pin N [COMMIT]: the reference over N replicas (seeds 5001 ..), as CSV on stdout. */
int main(int argc, char **argv)
{
    if (argc > 2 && !strcmp(argv[1], "--pin")) {
        const int n = atoi(argv[2]);
        if (n < 2) return 2;
        printf("# equivalence reference of tests/unit/test_slow_equivalence.c: %d replicas (seeds 5001-%d) per tape,\n",
               n, 5000 + n);
        printf("# %d + %d sweeps each; the test's source built against the core of %s by\n", BURN, MEAS,
               argc > 3 ? argv[3] : "(not given)");
        printf("#   validation/pin_equivalence.sh %s %d > validation/results/equivalence_reference.csv\n",
               argc > 3 ? argv[3] : "COMMIT", n);
        printf("tape,figure,mean,sd,n\n");
        for (int a = 0; a < 2; a++) {
            const char *name = a ? "active" : "passive";
            double *o = replicas(a == 1, 5001, n);
            const double beta = slope_flip_on_area(o, n);
            double a0, dummy;
            stats(o, n, F_A, 0, 0, &a0, &dummy);
            for (int f = 0; f < NFIG; f++) {
                if (a == 0 && f == F_N) continue;
                double mean, sd;
                stats(o, n, f, beta, a0, &mean, &sd);
                printf("%s,%s,%.10g,%.6g,%d\n", name, fig_name[f], mean, sd, n);
            }
            printf("%s,acc_flip_slope_A,%.10g,0,%d\n", name, beta, n);
            fflush(stdout);
            free(o);
        }
        return 0;
    }
    if (argc > 2 && !strcmp(argv[1], "--replicas")) { /* every replica's figures, seeds 1 .. N (analysis) */
        const int n = atoi(argv[2]);
        if (n < 1) return 2;
        printf("tape,seed");
        for (int f = 0; f < NFIG; f++)
            if (f != F_ACCF_A) printf(",%s", fig_name[f]);
        printf("\n");
        for (int a = 0; a < 2; a++) {
            double *o = replicas(a == 1, 1, n);
            for (int k = 0; k < n; k++) {
                printf("%s,%d", a ? "active" : "passive", k + 1);
                for (int f = 0; f < NFIG; f++)
                    if (f != F_ACCF_A) printf(",%.10g", o[(size_t)k * NFIG + f]);
                printf("\n");
            }
            fflush(stdout);
            free(o);
        }
        return 0;
    }
    const ts_test_fn fns[] = {passive, active};
    const char *const names[] = {"passive", "active"};
    return ts_test_run("slow_equivalence", fns, names, 2);
}
