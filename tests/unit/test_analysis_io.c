/* SPDX-License-Identifier: GPL-3.0-or-later
 * analysis_io: the field's VTU through the analysis gives (1) the field's own numbers where its program
 * wrote them (volume, area and gyration eigenvalues in its statistics.csv, row OuterLoop 1: the file is
 * that iteration's snapshot), and (2) the same numbers as the same state restored (ts_restore_vtu, what
 * `trisurf --restore-from-vtk` calls) and written by us (ts_vtu_write, what a run calls for its
 * snapshots), then analysed again. Also: the statistics.csv check, and that a failed analysis leaves
 * nothing behind. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "analysis_io.h"
#include "harness.h"
#include "restore_vtu.h"
#include "tape.h"
#include "vesicle.h"
#include "vtu.h"

#define FIELD_DIR TS_TEST_DATA "/field-vtu"
#define FIELD_VTU FIELD_DIR "/nshell4-cmc12.vtu"

/* Split line (modified) at commas into f[0..max); returns the count. */
static int split(char *line, char **f, int max)
{
    int n = 0;
    char *s = line;
    while (n < max) {
        f[n++] = s;
        char *c = strchr(s, ',');
        if (!c) break;
        *c = 0;
        s = c + 1;
    }
    return n;
}

/* The value of column name in data row row (1 = first after the header) of a CSV file. */
static double csv_value(const char *path, const char *name, int row)
{
    char *text = ts_test_slurp(path, NULL);
    if (!text) return NAN;
    char *save = NULL, *line = strtok_r(text, "\n", &save);
    char *hdr[128], *f[128];
    int nh = line ? split(line, hdr, 128) : 0, col = -1;
    for (int i = 0; i < nh; i++)
        if (strcmp(hdr[i], name) == 0) col = i;
    double v = NAN;
    for (int r = 1; col >= 0 && (line = strtok_r(NULL, "\n", &save)); r++)
        if (r == row) {
            int n = split(line, f, 128);
            if (col < n) v = strtod(f[col], NULL);
            break;
        }
    free(text);
    return v;
}

static int analyse(const char *outdir, const char *vtu)
{
    mkdir(outdir, 0755);
    ts_analysis *a = NULL;
    int rc = ts_analysis_begin(&a, outdir, stderr);
    if (rc == 0) rc = ts_analysis_add(a, vtu, stderr);
    if (rc == 0) return ts_analysis_finish(a, NULL, stderr);
    ts_analysis_abort(a);
    return rc;
}

static void test_field_numbers(void)
{
    const char *out = ts_test_path("field");
    CHECK(analyse(out, FIELD_VTU) == TS_ANALYSIS_OK);
    char a[256];
    snprintf(a, sizeof a, "%s/analysis.csv", out);
    const char *stats = FIELD_DIR "/nshell4-cmc12.statistics.csv";
    /* the field's statistics row OuterLoop 1 (data row 2) */
    CHECK_NEAR(csv_value(a, "volume", 1), csv_value(stats, "Volume", 2), 0, 1e-12);
    CHECK_NEAR(csv_value(a, "area", 1), csv_value(stats, "Area", 2), 0, 1e-12);
    CHECK_NEAR(csv_value(a, "lambda1", 1), csv_value(stats, "lamdba1", 2), 0, 1e-12);
    CHECK_NEAR(csv_value(a, "lambda2", 1), csv_value(stats, "lambda2", 2), 0, 1e-12);
    CHECK_NEAR(csv_value(a, "lambda3", 1), csv_value(stats, "lambda3", 2), 0, 1e-12);
    /* the tape's 12 CMC, N = 82 */
    CHECK_NEAR(csv_value(a, "cmc", 1), 12, 0, 0);
    CHECK_NEAR(csv_value(a, "vertices", 1), 82, 0, 0);
    /* <N> = ncmc / nclusters (the paper's definition) */
    CHECK_NEAR(csv_value(a, "cmc_mean_cluster_size", 1), 12.0 / csv_value(a, "cmc_clusters", 1), 0, 1e-15);
}

/* Compare two CSV files field by field, skipping the first skip columns (snapshot, iteration, sweeps);
 * numbers within rel. Returns the number of differences (header and row counts included). */
static int compare_csv(const char *p1, const char *p2, int skip, double rel)
{
    char *t1 = ts_test_slurp(p1, NULL), *t2 = ts_test_slurp(p2, NULL);
    if (!t1 || !t2) {
        free(t1);
        free(t2);
        return 1000;
    }
    int diff = 0;
    char *s1 = NULL, *s2 = NULL;
    char *l1 = strtok_r(t1, "\n", &s1), *l2 = strtok_r(t2, "\n", &s2);
    for (int line = 0; l1 || l2; line++) {
        if (!l1 || !l2) {
            diff++;
            break;
        }
        char *f1[128], *f2[128];
        int n1 = split(l1, f1, 128), n2 = split(l2, f2, 128);
        if (n1 != n2) diff++;
        for (int k = skip; k < n1 && k < n2; k++) {
            if (line == 0) {
                if (strcmp(f1[k], f2[k]) != 0) diff++;
                continue;
            }
            double a = strtod(f1[k], NULL), b = strtod(f2[k], NULL);
            bool same = (isnan(a) && isnan(b)) || fabs(a - b) <= rel * fmax(fabs(a), fabs(b));
            if (!same) {
                fprintf(stderr, "%s line %d field %d: %s vs %s\n", p1, line + 1, k, f1[k], f2[k]);
                diff++;
            }
        }
        l1 = strtok_r(NULL, "\n", &s1);
        l2 = strtok_r(NULL, "\n", &s2);
    }
    free(t1);
    free(t2);
    return diff;
}

static void test_field_equals_ours(void)
{
    /* restore the field's file with its own tape, write it as our snapshot */
    char *tape_text = NULL;
    CHECK(ts_vtu_read_tape(FIELD_VTU, &tape_text, stderr) == 0);
    ts_tape tape;
    CHECK(ts_tape_load_text("field tape", tape_text, NULL, &tape, NULL) == 0);
    ts_vesicle v;
    CHECK(ts_restore_vtu(FIELD_VTU, &tape.p, &v, NULL, NULL) == TS_RESTORE_OK);
    const char *ours = ts_test_path("timestep_000001.vtu");
    CHECK(ts_vtu_write(ours, &v, tape_text, 3, 1, stderr) == 0);
    ts_vesicle_free(&v);
    ts_tape_clear(&tape);
    free(tape_text);

    const char *d1 = ts_test_path("a_field"), *d2 = ts_test_path("a_ours");
    CHECK(analyse(d1, FIELD_VTU) == TS_ANALYSIS_OK);
    CHECK(analyse(d2, ours) == TS_ANALYSIS_OK);
    char p1[256], p2[256];
    snprintf(p1, sizeof p1, "%s/analysis.csv", d1);
    snprintf(p2, sizeof p2, "%s/analysis.csv", d2);
    /* positions are written as exact binary doubles: the same state, the same numbers (to rounding of
     * the recomputed caches) */
    CHECK(compare_csv(p1, p2, 3, 1e-12) == 0);
    snprintf(p1, sizeof p1, "%s/clusters.csv", d1);
    snprintf(p2, sizeof p2, "%s/clusters.csv", d2);
    CHECK(compare_csv(p1, p2, 3, 1e-12) == 0);
    /* ours knows its time: iteration 1 of 200 sweeps -> 400 sweeps done */
    snprintf(p2, sizeof p2, "%s/analysis.csv", d2);
    CHECK_NEAR(csv_value(p2, "sweeps", 1), 400, 0, 0);
    CHECK_NEAR(csv_value(p2, "iteration", 1), 1, 0, 0);
}

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    if (fp) {
        fputs(text, fp);
        fclose(fp);
    }
}

static void test_statistics_check(void)
{
    const char *p = ts_test_path("statistics.csv");
    write_file(p, "Epoch,OuterLoop,Volume\n1,0,2.5\n1,1,2.6\n");
    CHECK(ts_analysis_check_statistics(p, NULL) == TS_ANALYSIS_OK);
    write_file(p, "Epoch,OuterLoop,Volume\n1,0,2.5\n1,1,2.");
    CHECK(ts_analysis_check_statistics(p, NULL) == TS_ANALYSIS_EDATA); /* cut inside a row */
    write_file(p, "Epoch,OuterLoop,Volume\n1,0,2.5\n1,1\n");
    CHECK(ts_analysis_check_statistics(p, NULL) == TS_ANALYSIS_EDATA); /* a field short */
    write_file(p, "Epoch,OuterLoop,Volume\n1,0,x\n");
    CHECK(ts_analysis_check_statistics(p, NULL) == TS_ANALYSIS_EDATA);
    write_file(p, "");
    CHECK(ts_analysis_check_statistics(p, NULL) == TS_ANALYSIS_EDATA);
    /* the field's trailing comma: an empty last column in header and rows */
    write_file(p, "Epoch,OuterLoop,\n1,0,\n");
    CHECK(ts_analysis_check_statistics(p, NULL) == TS_ANALYSIS_OK);
    CHECK(ts_analysis_check_statistics(FIELD_DIR "/nshell4-cmc12.statistics.csv", NULL) == TS_ANALYSIS_OK);
    CHECK(ts_analysis_check_statistics(ts_test_path("absent.csv"), NULL) == TS_ANALYSIS_EIO);
}

/* A refused second snapshot: the first one's rows are not left anywhere. */
static void test_nothing_left(void)
{
    const char *out = ts_test_path("fail");
    mkdir(out, 0755);
    const char *bad = ts_test_path("bad.vtu");
    write_file(bad, "<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid/></VTKFile>\n");
    ts_analysis *a = NULL;
    CHECK(ts_analysis_begin(&a, out, NULL) == 0);
    CHECK(ts_analysis_add(a, FIELD_VTU, NULL) == 0);
    CHECK(ts_analysis_add(a, bad, NULL) == TS_ANALYSIS_EDATA);
    ts_analysis_abort(a);
    char p[256];
    const char *names[] = {"analysis.csv", "clusters.csv", "summary.csv", "summary.json", "analysis.csv.tmp",
                           "clusters.csv.tmp"};
    for (int k = 0; k < 6; k++) {
        snprintf(p, sizeof p, "%s/%s", out, names[k]);
        CHECK_MSG(access(p, F_OK) != 0, "%s was left behind", p);
    }
}

static void cleanup(void)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", ts_test_tmpdir());
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", ts_test_tmpdir());
}

static void test_setup(void)
{
    snprintf(ts_test_tmpdir(), TS_TEST_TMPDIR_LEN, "/tmp/ts_analysis_XXXXXX");
    CHECK(mkdtemp(ts_test_tmpdir()) != NULL);
    atexit(cleanup);
}

TEST_MAIN("analysis_io", test_setup, test_field_numbers, test_field_equals_ours, test_statistics_check,
          test_nothing_left)
