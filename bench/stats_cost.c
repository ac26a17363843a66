/* SPDX-License-Identifier: GPL-3.0-or-later
 * stats_cost: what one statistics.csv row costs against one outer iteration of sweeps, in the same
 * process and interleaved, so the ratio holds on a loaded host (docs/output.md, statistics.csv, "Cost").
 *
 *   stats_cost [TAPE [OVERRIDES [SWEEPS [REPS]]]]   (defaults: tapes/default.tape "nshell=30" 1000 5)
 *
 * Each repetition times SWEEPS sweeps (ts_sweep), then 50 rows (ts_stats_row into a temporary file,
 * flushed as the run does), then 50 calls of ts_measures_compute alone. Prints the medians per
 * repetition and the ratio row / iteration. Not a test; nothing is asserted. */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "measures.h"
#include "rng.h"
#include "stats.h"
#include "sweep.h"
#include "tape.h"
#include "vesicle.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *x, int n)
{
    qsort(x, (size_t)n, sizeof *x, cmp);
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

int main(int argc, char **argv)
{
    const char *tape_path = argc > 1 ? argv[1] : "tapes/default.tape";
    const char *overrides = argc > 2 ? argv[2] : "nshell=30";
    const long sweeps = argc > 3 ? atol(argv[3]) : 1000;
    const int reps = argc > 4 ? atoi(argv[4]) : 5;
    enum { ROWS = 50, MAXREPS = 64 };
    if (sweeps < 1 || reps < 1 || reps > MAXREPS) {
        fprintf(stderr, "usage: stats_cost [TAPE [OVERRIDES [SWEEPS [REPS <= %d]]]]\n", MAXREPS);
        return 2;
    }
    ts_tape tape;
    if (ts_tape_load(tape_path, overrides, &tape, stderr) != TS_TAPE_OK) return 2;
    ts_rng *rng = ts_rng_create(tape.p.seed ? tape.p.seed : 1);
    ts_vesicle v;
    if (!rng || ts_vesicle_create(&v, &tape.p, rng) != 0) {
        fprintf(stderr, "stats_cost: cannot create the vesicle\n");
        return 1;
    }
    const char *tmp = getenv("TMPDIR");
    char path[512];
    snprintf(path, sizeof path, "%s/stats_cost.%ld.csv", tmp && *tmp ? tmp : "/tmp", (long)getpid());
    ts_stats st;
    if (ts_stats_open(&st, path, &v.p, false, stderr) != 0) return 1;
    void *ws = malloc(ts_measures_workspace_size(v.m.nv));
    if (!ws) return 1;
    for (int s = 0; s < 100; s++) ts_sweep(&v, rng); /* warm-up */

    double t_iter[MAXREPS], t_row[MAXREPS], t_meas[MAXREPS];
    ts_measures ms;
    volatile double sink = 0;
    for (int r = 0; r < reps; r++) {
        double t0 = now();
        for (long s = 0; s < sweeps; s++) ts_sweep(&v, rng);
        double t1 = now();
        for (int k = 0; k < ROWS; k++)
            if (ts_stats_row(&st, &v, r, 0, NULL, stderr) != 0) return 1;
        double t2 = now();
        for (int k = 0; k < ROWS; k++) {
            ts_measures_compute(&v, ws, &ms, NULL, 0);
            sink += ms.boundary_total;
        }
        double t3 = now();
        t_iter[r] = t1 - t0;
        t_row[r] = (t2 - t1) / ROWS;
        t_meas[r] = (t3 - t2) / ROWS;
    }
    const double it = median(t_iter, reps), row = median(t_row, reps), meas = median(t_meas, reps);
    printf("tape,overrides,N,ncmc,sweeps,reps,iteration_s,row_us,measures_us,row_ns_per_vertex,"
           "row_over_iteration\n");
    printf("%s,%s,%d,%d,%ld,%d,%.4f,%.1f,%.1f,%.1f,%.6f\n", tape_path, overrides, v.m.nv, ms.cl.ncmc, sweeps,
           reps, it, 1e6 * row, 1e6 * meas, 1e9 * row / v.m.nv, row / it);
    ts_stats_close(&st, stderr);
    remove(path);
    free(ws);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    ts_tape_clear(&tape);
    return sink < 0;
}
