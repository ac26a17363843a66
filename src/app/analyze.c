/* SPDX-License-Identifier: GPL-3.0-or-later
 * analyze: command line of `trisurf analyze`; the work is in io/analysis_io.c. */
#define _POSIX_C_SOURCE 200809L

#include "analyze.h"

#include <dirent.h>
#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "analysis_io.h"
#include "cli.h"
#include "fsutil.h"
#include "plot.h"

static void usage(FILE *out)
{
    fputs("usage: trisurf analyze [-o OUTDIR] [--plot] RUNDIR\n"
          "       trisurf analyze [-o OUTDIR] [--plot] FILE.vtu [FILE.vtu ...]\n"
          "\n"
          "Restores every snapshot (RUNDIR/timestep_*.vtu in order, or the VTU files given, ours or the\n"
          "field's, in the order given) with the tape embedded in it, computes the paper's measures, finds\n"
          "where the steady state begins, and writes analysis.csv (one row per snapshot), clusters.csv (one\n"
          "row per cluster per snapshot), summary.csv and summary.json (steady-state mean, standard error,\n"
          "autocorrelation time, effective samples and start of each measure; the phase label).\n"
          "Columns, the detector and the phase rules: docs/analysis.md.\n"
          "\n"
          "  -o, --output DIR  write the outputs into DIR (created if absent; default RUNDIR, or the\n"
          "                    current folder for a list of files)\n"
          "  --plot            then draw the PNGs as `trisurf plot` does\n"
          "  -h, --help        this help\n"
          "\n"
          "Exit codes: 0 done; 1 a file cannot be read or written (or, with --plot, python3 or matplotlib\n"
          "is missing); 2 bad command line; 3 input that cannot be analysed (no snapshots, a VTU refused\n"
          "or without a tape, snapshots of different vesicles, a truncated or malformed statistics.csv);\n"
          "70 out of memory. On any error no output is replaced or left half-written.\n",
          out);
}

static bool is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* timestep_K.vtu: K, or -1 for another name */
static long snapshot_index(const char *name)
{
    if (strncmp(name, "timestep_", 9) != 0) return -1;
    const char *s = name + 9;
    if (*s < '0' || *s > '9') return -1;
    char *end;
    long k = strtol(s, &end, 10);
    return strcmp(end, ".vtu") == 0 ? k : -1;
}

typedef struct snap {
    long index;
    char *path;
} snap;

static int by_index(const void *a, const void *b)
{
    long x = ((const snap *)a)->index, y = ((const snap *)b)->index;
    return (x > y) - (x < y);
}

/* The snapshots of a run folder in time order. Returns the count (0: none), -1 on error. */
static long list_run(const char *dir, snap **out)
{
    *out = NULL;
    DIR *d = opendir(dir);
    if (!d) {
        fprintf(stderr, "%s: error: cannot open the folder: %s\n", dir, strerror(errno));
        return -1;
    }
    snap *s = NULL;
    long n = 0, cap = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        long k = snapshot_index(e->d_name);
        if (k < 0) continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            snap *t = realloc(s, (size_t)cap * sizeof *t);
            if (!t) break;
            s = t;
        }
        size_t len = strlen(dir) + strlen(e->d_name) + 2;
        s[n].path = malloc(len);
        if (!s[n].path) break;
        snprintf(s[n].path, len, "%s/%s", dir, e->d_name);
        s[n].index = k;
        n++;
    }
    bool oom = e != NULL;
    closedir(d);
    if (oom) {
        for (long i = 0; i < n; i++) free(s[i].path);
        free(s);
        fprintf(stderr, "trisurf analyze: error: out of memory\n");
        return -1;
    }
    if (n > 1) qsort(s, (size_t)n, sizeof *s, by_index);
    *out = s;
    return n;
}

static int exit_of(int rc)
{
    switch (rc) {
    case TS_ANALYSIS_OK: return TS_EXIT_OK;
    case TS_ANALYSIS_EIO: return TS_EXIT_IO;
    case TS_ANALYSIS_EDATA: return TS_EXIT_STATE;
    default: return TS_EXIT_INTERNAL;
    }
}

int ts_analyze_main(int argc, char **argv)
{
    const char *outdir = NULL;
    bool plot = false;
    int first = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            return TS_EXIT_OK;
        } else if (strcmp(a, "--plot") == 0) {
            plot = true;
        } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "trisurf analyze: error: %s needs a folder\n", a);
                return TS_EXIT_INPUT;
            }
            outdir = argv[++i];
        } else if (strcmp(a, "--") == 0) {
            first = i + 1;
            break;
        } else if (a[0] == '-' && a[1] != 0) {
            fprintf(stderr, "trisurf analyze: error: unknown option '%s' (see trisurf analyze --help)\n", a);
            return TS_EXIT_INPUT;
        } else {
            first = i;
            break;
        }
    }
    if (first == 0 || first >= argc) {
        fprintf(stderr, "trisurf analyze: error: give a run folder or VTU files (see trisurf analyze --help)\n");
        return TS_EXIT_INPUT;
    }
    const bool dashdash = strcmp(argv[first - 1], "--") == 0;
    for (int i = first + 1; i < argc && !dashdash; i++)
        if (argv[i][0] == '-' && argv[i][1] != 0) {
            fprintf(stderr, "trisurf analyze: error: options go before the folder or files ('%s')\n", argv[i]);
            return TS_EXIT_INPUT;
        }

    snap *list = NULL;
    long n = 0;
    const char *rundir = NULL;
    char *stats = NULL;
    int status = TS_EXIT_OK;
    if (argc - first == 1 && is_dir(argv[first])) {
        rundir = argv[first];
        n = list_run(rundir, &list);
        if (n < 0) return TS_EXIT_IO;
        if (n == 0) {
            fprintf(stderr, "%s: error: no snapshots (timestep_*.vtu) in this folder: nothing to analyse\n", rundir);
            return TS_EXIT_STATE;
        }
        size_t len = strlen(rundir) + 16;
        stats = malloc(len);
        if (!stats) {
            status = TS_EXIT_INTERNAL;
            goto out;
        }
        snprintf(stats, len, "%s/statistics.csv", rundir);
        struct stat st;
        if (stat(stats, &st) == 0) {
            int rc = ts_analysis_check_statistics(stats, stderr);
            if (rc != TS_ANALYSIS_OK) {
                status = exit_of(rc);
                goto out;
            }
        } else {
            free(stats);
            stats = NULL;
        }
        if (!outdir) outdir = rundir;
    } else {
        n = argc - first;
        list = calloc((size_t)n, sizeof *list);
        if (!list) return TS_EXIT_INTERNAL;
        for (long i = 0; i < n; i++) {
            const char *p = argv[first + i];
            if (is_dir(p)) {
                fprintf(stderr, "%s: error: a folder in a list of files (give one run folder alone)\n", p);
                status = TS_EXIT_INPUT;
                goto out;
            }
            list[i].index = i;
            list[i].path = strdup(p);
            if (!list[i].path) {
                status = TS_EXIT_INTERNAL;
                goto out;
            }
        }
        if (!outdir) outdir = ".";
    }
    if (ts_mkdir_p(outdir) != 0) {
        fprintf(stderr, "%s: error: cannot create the output folder: %s\n", outdir, strerror(errno));
        status = TS_EXIT_IO;
        goto out;
    }

    ts_analysis *an = NULL;
    int rc = ts_analysis_begin(&an, outdir, stderr);
    for (long i = 0; rc == TS_ANALYSIS_OK && i < n; i++) rc = ts_analysis_add(an, list[i].path, stderr);
    if (rc == TS_ANALYSIS_OK) {
        rc = ts_analysis_finish(an, stdout, stderr);
    } else {
        ts_analysis_abort(an);
        fprintf(stderr, "trisurf analyze: nothing written\n");
    }
    status = exit_of(rc);
    if (status == TS_EXIT_OK && plot) status = ts_plot_run(outdir, stats, outdir);

out:
    for (long i = 0; list && i < n; i++) free(list[i].path);
    free(list);
    free(stats);
    return status;
}
