/* SPDX-License-Identifier: GPL-3.0-or-later
 * Slow (ctest label "slow"): ensemble figures pinned with error bars from independent seeds (issue 20,
 * docs/validation.md "Ensemble reference").
 *
 * Two tapes at nshell 10 (N = 502), kappa 20, stepsize 0.15, dmax 1.7: passive (no CMC) and active
 * (50 CMC: c0 0.5, w 1.5, f 0.7, force model 0). Protocol: from the bipyramid, 3000 sweeps; over
 * sweeps 1001-3000 the vertex and flip acceptance, and the means of V, A and E_bend (sampled after
 * every sweep). The protocol is a fixed-time average, not an equilibrium one: its expectation is a
 * property of the Markov kernel, so any implementation of the same kernel (an optimisation that
 * changes the bits, a new random-number draw order) must reproduce it within the seed scatter,
 * and a change of the physics (temperature, stiffness, a sign) moves it.
 *
 * The reference (validation/results/ensemble_reference.csv) holds, per tape and figure, the mean and
 * the standard deviation over 96 seeds (1001-1096) and the commit and command that produced it:
 *     build/tests/test_slow_ensemble --pin > validation/results/ensemble_reference.csv
 * The test runs 24 other seeds (1-24) and requires |z| < 4 for each of the ten figures, with
 * z = (mean - ref) / sqrt(sd^2 / 24 + sd_ref^2 / 96). About 150 000 sweeps at nshell 10. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "harness.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

#define NFIG 5
static const char *const fig_name[NFIG] = {"acc_vertex", "acc_flip", "V", "A", "E_bend"};
enum { SWEEPS = 3000, SKIP = 1000 };

static void tape(ts_params *p, bool active)
{
    ts_params_defaults(p);
    p->nshell = 10;
    p->kappa = 20.0;
    p->stepsize = 0.15;
    p->dmax = 1.7;
    p->ncmc = active ? 50 : 0;
    p->c0 = 0.5;
    p->w = 1.5;
    p->f = 0.7;
}

static void one_run(bool active, uint64_t seed, double out[NFIG])
{
    ts_params p;
    tape(&p, active);
    ts_rng *rng = ts_rng_create(seed);
    ts_vesicle v;
    CHECK(rng && ts_vesicle_create(&v, &p, rng) == 0);
    double sV = 0, sA = 0, sE = 0;
    ts_counters c0 = v.count;
    for (int s = 0; s < SWEEPS; s++) {
        if (s == SKIP) c0 = v.count;
        ts_sweep(&v, rng);
        if (s >= SKIP) {
            ts_energy e;
            ts_energy_sum(&v, &e);
            sV += v.volume, sA += v.total_area, sE += e.bending;
        }
    }
    const double n = SWEEPS - SKIP;
    out[0] = (double)(v.count.vertex_result[TS_MOVE_ACCEPTED] - c0.vertex_result[TS_MOVE_ACCEPTED]) /
             (double)(v.count.vertex_attempts - c0.vertex_attempts);
    out[1] = (double)(v.count.flip_result[TS_MOVE_ACCEPTED] - c0.flip_result[TS_MOVE_ACCEPTED]) /
             (double)(v.count.flip_attempts - c0.flip_attempts);
    out[2] = sV / n, out[3] = sA / n, out[4] = sE / n;
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

static void seeds(bool active, uint64_t first, int n, double mean[NFIG], double sd[NFIG])
{
    double s1[NFIG] = {0}, s2[NFIG] = {0};
    for (int k = 0; k < n; k++) {
        double o[NFIG];
        one_run(active, first + (uint64_t)k, o);
        for (int f = 0; f < NFIG; f++) s1[f] += o[f], s2[f] += o[f] * o[f];
    }
    for (int f = 0; f < NFIG; f++) {
        mean[f] = s1[f] / n;
        sd[f] = sqrt(fmax(0, (s2[f] - s1[f] * s1[f] / n) / (n - 1)));
    }
}

static int read_reference(const char *tape, const char *figure, double *mean, double *sd, int *n)
{
    return ts_test_reference(TS_SOURCE_DIR "/validation/results/ensemble_reference.csv", tape, figure, mean, sd, n);
}

static void check_tape(bool active)
{
    const char *name = active ? "active" : "passive";
    const int n = 24;
    double mean[NFIG], sd[NFIG];
    seeds(active, 1, n, mean, sd);
    for (int f = 0; f < NFIG; f++) {
        double rm = NAN, rs = NAN;
        int rn = 1;
        CHECK_MSG(read_reference(name, fig_name[f], &rm, &rs, &rn) == 0, "no reference for %s %s", name, fig_name[f]);
        const double z = (mean[f] - rm) / sqrt(sd[f] * sd[f] / n + rs * rs / rn);
        fprintf(stderr, "  %s %-10s %.6g +- %.2g (sd %.2g over %d seeds), reference %.6g +- %.2g: z = %.2f\n", name,
                fig_name[f], mean[f], sd[f] / sqrt(n), sd[f], n, rm, rs / sqrt(rn), z);
        CHECK_MSG(fabs(z) < 4, "%s %s: z = %.2f", name, fig_name[f], z);
    }
}

static void passive(void) { check_tape(false); }
static void active(void) { check_tape(true); }

int main(int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "--pin")) {
        const int n = 96;
        printf("# ensemble reference of tests/unit/test_slow_ensemble.c: %d seeds (1001-%d) per tape\n", n, 1000 + n);
        printf("# produced by: build/tests/test_slow_ensemble --pin > validation/results/ensemble_reference.csv\n");
        printf("# commit: %s\n", argc > 2 ? argv[2] : "(not given)");
        printf("tape,figure,mean,sd,n\n");
        for (int a = 0; a < 2; a++) {
            double mean[NFIG], sd[NFIG];
            seeds(a == 1, 1001, n, mean, sd);
            for (int f = 0; f < NFIG; f++)
                printf("%s,%s,%.10g,%.6g,%d\n", a ? "active" : "passive", fig_name[f], mean[f], sd[f], n);
        }
        return 0;
    }
    const ts_test_fn fns[] = {passive, active};
    const char *const names[] = {"passive", "active"};
    return ts_test_run("slow_ensemble", fns, names, 2);
}
