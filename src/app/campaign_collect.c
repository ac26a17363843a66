/* SPDX-License-Identifier: GPL-3.0-or-later
 * campaign_collect: `trisurf collect SWEEPDIR`: `trisurf analyze` on the done runs without a
 * summary.csv, then collected_runs.csv (one row per run) and collected.csv (one row per point of the
 * sweep, the replicas combined: mean, standard deviation over the replicas, n). docs/cluster.md. */
#define _POSIX_C_SOURCE 200809L
#include "campaign.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "campaign_spec.h"
#include "cli.h"

enum { MAXCOL = 1024 };

/* One run's summary.csv: header names and values (owned). */
typedef struct summary {
    int n;
    char **name, **value;
} summary;

static void summary_clear(summary *s)
{
    for (int i = 0; i < s->n; i++) {
        free(s->name[i]);
        free(s->value[i]);
    }
    free(s->name);
    free(s->value);
    memset(s, 0, sizeof *s);
}

/* 0 read; 1 absent; -1 malformed (message printed). */
static int summary_read(const char *path, summary *s, FILE *err)
{
    memset(s, 0, sizeof *s);
    char *text = ts_read_text(path, NULL);
    if (!text) return 1;
    char *nl = strchr(text, '\n');
    char *row = nl ? nl + 1 : NULL;
    if (nl) *nl = '\0';
    char *rnl = row ? strchr(row, '\n') : NULL;
    if (rnl) *rnl = '\0';
    char *h[MAXCOL], *v[MAXCOL];
    int nh = ts_csv_split(text, h, MAXCOL);
    int nv = row && *row ? ts_csv_split(row, v, MAXCOL) : 0;
    if (nh != nv || nh > MAXCOL || nh < 1) {
        fprintf(err, "trisurf collect: error: %s: expected a header and one row of %d columns\n", path, nh);
        free(text);
        return -1;
    }
    s->name = calloc((size_t)nh, sizeof *s->name);
    s->value = calloc((size_t)nh, sizeof *s->value);
    if (!s->name || !s->value) {
        free(text);
        summary_clear(s);
        return -1;
    }
    for (int i = 0; i < nh; i++) {
        s->name[i] = strdup(h[i]);
        s->value[i] = strdup(v[i]);
        s->n = i + 1;
    }
    free(text);
    return 0;
}

static const char *summary_get(const summary *s, const char *name)
{
    for (int i = 0; i < s->n; i++)
        if (strcmp(s->name[i], name) == 0) return s->value[i];
    return NULL;
}

/* Run `trisurf analyze DIR` (this program). Its exit code, or -1. Its messages are shown only when it
 * fails (its notes on every snapshot would bury the table's). */
static int run_analyze(const char *dir, FILE *err)
{
    char exe[PATH_MAX];
    ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (k <= 0) return -1;
    exe[k] = '\0';
    FILE *msg = tmpfile();
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        if (msg) fclose(msg);
        return -1;
    }
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout)) _exit(127);
        if (msg && dup2(fileno(msg), STDERR_FILENO) < 0) _exit(127);
        execl(exe, exe, "analyze", dir, (char *)NULL);
        _exit(127);
    }
    int st, rc;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR) {
            if (msg) fclose(msg);
            return -1;
        }
    rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    if (msg) {
        if (rc != 0) {
            rewind(msg);
            char buf[4096];
            size_t n;
            while ((n = fread(buf, 1, sizeof buf, msg)) > 0) fwrite(buf, 1, n, err);
        }
        fclose(msg);
    }
    return rc;
}

static int add_name(char ***names, int *n, const char *name)
{
    for (int i = 0; i < *n; i++)
        if (strcmp((*names)[i], name) == 0) return 0;
    char **t = realloc(*names, (size_t)(*n + 1) * sizeof *t);
    if (!t) return -1;
    *names = t;
    t[(*n)++] = (char *)name;
    return 0;
}

static int is_number(const char *s, double *x)
{
    if (!s || !*s) return 0;
    char *e;
    *x = strtod(s, &e);
    return *e == '\0' && isfinite(*x);
}

static void collect_usage(FILE *out)
{
    fputs("Usage: trisurf collect [--no-analyze] SWEEPDIR\n"
          "Runs `trisurf analyze` on the done runs without summary.csv (not with --no-analyze), then writes\n"
          "SWEEPDIR/collected_runs.csv (one row per run) and SWEEPDIR/collected.csv (one row per point, the\n"
          "replicas combined: mean and standard deviation over the replicas, n). See docs/cluster.md.\n"
          "Exit codes: 0 success (also when runs are unfinished: the tables say so), 1 a file cannot be read\n"
          "or written, 2 bad command line or not a sweep folder, 70 internal error.\n",
          out);
}

int ts_collect_main(int argc, char **argv)
{
    const char *dir = NULL;
    int analyze = 1;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            collect_usage(stdout);
            return TS_EXIT_OK;
        } else if (strcmp(argv[i], "--no-analyze") == 0) {
            analyze = 0;
        } else if (argv[i][0] == '-' || dir) {
            fprintf(stderr, "trisurf collect: error: unexpected argument '%s'\n", argv[i]);
            collect_usage(stderr);
            return TS_EXIT_INPUT;
        } else {
            dir = argv[i];
        }
    }
    if (!dir) {
        collect_usage(stderr);
        return TS_EXIT_INPUT;
    }
    char *idx = ts_path_join(dir, "runs.csv"), *runs_dir = ts_path_join(dir, "runs");
    if (!idx || !runs_dir) return TS_EXIT_INTERNAL;
    ts_index x;
    int exists = 0, rc = ts_index_read(idx, &x, &exists, stderr);
    if (!rc && !exists) {
        fprintf(stderr, "trisurf collect: error: %s has no runs.csv: not a sweep folder (trisurf sweep SPEC makes one)\n", dir);
        rc = TS_EXIT_INPUT;
    }
    if (rc) {
        free(idx);
        free(runs_dir);
        return rc;
    }
    int n = x.nruns;
    summary *sum = calloc((size_t)n + 1, sizeof *sum);
    int *state = calloc((size_t)n + 1, sizeof *state), *have = calloc((size_t)n + 1, sizeof *have);
    char **cols = NULL;
    int ncols = 0, nmissing = 0;
    if (!sum || !state || !have) rc = TS_EXIT_INTERNAL;
    for (int r = 0; r < n && !rc; r++) {
        char *rdir = ts_path_join(runs_dir, x.runs[r].folder);
        char *sp = rdir ? ts_path_join(rdir, "summary.csv") : NULL;
        if (!sp) {
            rc = TS_EXIT_INTERNAL;
            free(rdir);
            break;
        }
        char detail[160];
        state[r] = ts_run_state(rdir, detail, sizeof detail);
        struct stat st;
        if (state[r] == TS_ST_DONE && stat(sp, &st) != 0 && analyze) {
            int a = run_analyze(rdir, stderr);
            if (a != 0)
                fprintf(stderr, "trisurf collect: warning: `trisurf analyze %s` failed (exit %d); the run has no summary\n",
                        rdir, a);
        }
        if (state[r] == TS_ST_DONE) {
            int k = summary_read(sp, &sum[r], stderr);
            have[r] = k == 0;
            if (!have[r]) nmissing++;
            for (int i = 0; have[r] && i < sum[r].n; i++)
                if (add_name(&cols, &ncols, sum[r].name[i]) != 0) rc = TS_EXIT_INTERNAL;
        }
        free(sp);
        free(rdir);
    }

    /* collected_runs.csv */
    FILE *f = NULL;
    char *out1 = ts_path_join(dir, "collected_runs.csv"), *out2 = ts_path_join(dir, "collected.csv");
    char *tmp = NULL;
    size_t tn = 0;
    if (!rc && (!out1 || !out2)) rc = TS_EXIT_INTERNAL;
    if (!rc && !(f = open_memstream(&tmp, &tn))) rc = TS_EXIT_INTERNAL;
    if (!rc) {
        fprintf(f, "index,folder,replica,seed");
        for (int k = 0; k < x.nkeys; k++) fprintf(f, ",%s", x.keys[k]);
        fprintf(f, ",state");
        for (int c = 0; c < ncols; c++) fprintf(f, ",%s", cols[c]);
        fputc('\n', f);
        for (int r = 0; r < n; r++) {
            const ts_run *q = &x.runs[r];
            fprintf(f, "%d,%s,%d,%llu", q->index, q->folder, q->replica, (unsigned long long)q->seed);
            for (int k = 0; k < x.nkeys; k++) fprintf(f, ",%s", q->values[k]);
            fprintf(f, ",%s", have[r] || state[r] != TS_ST_DONE ? ts_state_name[state[r]] : "no-summary");
            for (int c = 0; c < ncols; c++) {
                const char *v = have[r] ? summary_get(&sum[r], cols[c]) : NULL;
                fprintf(f, ",%s", v ? v : "");
            }
            fputc('\n', f);
        }
        fclose(f);
        int changed;
        rc = ts_write_if_changed(out1, tmp ? tmp : "", 0644, &changed, stderr);
    }
    free(tmp);
    tmp = NULL;

    /* collected.csv: the points in order of first appearance; measures from the *_mean columns */
    char **meas = NULL;
    int nmeas = 0;
    for (int c = 0; c < ncols && !rc; c++) {
        size_t l = strlen(cols[c]);
        if (l > 5 && strcmp(cols[c] + l - 5, "_mean") == 0) {
            char *m = strndup(cols[c], l - 5);
            if (!m || add_name(&meas, &nmeas, m) != 0) rc = TS_EXIT_INTERNAL;
        }
    }
    int *point = calloc((size_t)n + 1, sizeof *point), npoints = 0;
    if (!point) rc = TS_EXIT_INTERNAL;
    for (int r = 0; r < n && !rc; r++) {
        point[r] = -1;
        for (int q = 0; q < r && point[r] < 0; q++) {
            int same = 1;
            for (int k = 0; same && k < x.nkeys; k++) same = strcmp(x.runs[q].values[k], x.runs[r].values[k]) == 0;
            if (same) point[r] = point[q];
        }
        if (point[r] < 0) point[r] = npoints++;
    }
    if (!rc && !(f = open_memstream(&tmp, &tn))) rc = TS_EXIT_INTERNAL;
    if (!rc) {
        for (int k = 0; k < x.nkeys; k++) fprintf(f, "%s,", x.keys[k]);
        fprintf(f, "n,n_done,n_steady,phase");
        for (int m = 0; m < nmeas; m++) fprintf(f, ",%s_mean,%s_std,%s_err", meas[m], meas[m], meas[m]);
        fputc('\n', f);
        for (int p = 0; p < npoints; p++) {
            int first = -1, nrep = 0, ndone = 0, nsteady = 0;
            char phase[512] = "";
            for (int r = 0; r < n; r++) {
                if (point[r] != p) continue;
                if (first < 0) first = r;
                nrep++;
                if (!have[r]) continue;
                ndone++;
                double st;
                if (is_number(summary_get(&sum[r], "steady"), &st) && st == 1) nsteady++;
                const char *ph = summary_get(&sum[r], "phase");
                if (!ph || !*ph) ph = "?";
                /* the labels of the replicas, each once, joined by '|' */
                int seen = 0;
                for (char *t = phase; *t && !seen;) {
                    size_t l = strcspn(t, "|");
                    seen = l == strlen(ph) && strncmp(t, ph, l) == 0;
                    t += l + (t[l] == '|');
                }
                if (!seen && strlen(phase) + strlen(ph) + 2 < sizeof phase) {
                    if (*phase) strcat(phase, "|");
                    strcat(phase, ph);
                }
            }
            for (int k = 0; k < x.nkeys; k++) fprintf(f, "%s,", x.runs[first].values[k]);
            fprintf(f, "%d,%d,%d,%s", nrep, ndone, nsteady, phase);
            for (int m = 0; m < nmeas; m++) {
                char cm[300], ce[300];
                snprintf(cm, sizeof cm, "%s_mean", meas[m]);
                snprintf(ce, sizeof ce, "%s_err", meas[m]);
                double s1 = 0, s2 = 0, e2 = 0;
                int k = 0, ke = 0;
                for (int r = 0; r < n; r++) {
                    double v, e;
                    if (point[r] != p || !have[r] || !is_number(summary_get(&sum[r], cm), &v)) continue;
                    s1 += v;
                    k++;
                    if (is_number(summary_get(&sum[r], ce), &e)) {
                        e2 += e * e;
                        ke++;
                    }
                }
                if (k == 0) {
                    fprintf(f, ",,,");
                    continue;
                }
                double mean = s1 / k;
                for (int r = 0; r < n; r++) {
                    double v;
                    if (point[r] == p && have[r] && is_number(summary_get(&sum[r], cm), &v)) s2 += (v - mean) * (v - mean);
                }
                fprintf(f, ",%.17g,", mean);
                if (k > 1) fprintf(f, "%.17g", sqrt(s2 / (k - 1)));
                fputc(',', f);
                if (ke == k) fprintf(f, "%.17g", sqrt(e2) / k);
            }
            fputc('\n', f);
        }
        fclose(f);
        int changed;
        rc = ts_write_if_changed(out2, tmp ? tmp : "", 0644, &changed, stderr);
    }
    free(tmp);
    if (!rc) {
        int ndone = 0;
        for (int r = 0; r < n; r++) ndone += have[r];
        printf("trisurf collect: %d of %d runs with a summary, %d points: %s and %s\n", ndone, n, npoints, out2, out1);
        if (nmissing) printf("  %d done runs have no summary.csv (see the messages above)\n", nmissing);
    }
    for (int m = 0; m < nmeas; m++) free(meas[m]);
    free(meas);
    free(point);
    free(cols);
    for (int r = 0; r < n && sum; r++) summary_clear(&sum[r]);
    free(sum);
    free(state);
    free(have);
    free(out1);
    free(out2);
    ts_index_clear(&x);
    free(idx);
    free(runs_dir);
    return rc;
}
