/* SPDX-License-Identifier: GPL-3.0-or-later
 * campaign: `trisurf sweep SPEC` (validate every run's effective tape, then make the run folders,
 * runs.csv, run.sh, sweep.sbatch, jobs.txt, parallel.sh) and `trisurf sweep --status`. */
#define _XOPEN_SOURCE 700
#include "campaign.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "campaign_spec.h"
#include "cli.h"
#include "fsutil.h"
#include "tape.h"

/* A growing string. */
typedef struct sbuf {
    char *s;
    size_t n, cap;
    int oom;
} sbuf;

static void sb_add(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void sb_add(sbuf *b, const char *fmt, ...)
{
    if (b->oom) return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        size_t room = b->cap - b->n;
        int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? room : 0, fmt, ap);
        va_end(ap);
        if (k < 0) {
            b->oom = 1;
            return;
        }
        if (b->s && (size_t)k < room) {
            b->n += (size_t)k;
            return;
        }
        size_t nc = (b->cap ? b->cap * 2 : 1024) + (size_t)k;
        char *t = realloc(b->s, nc);
        if (!t) {
            b->oom = 1;
            return;
        }
        b->s = t;
        b->cap = nc;
    }
}

/* Load the tape with overrides, its messages captured in *msg (malloc'ed). */
static int load_captured(const char *path, const char *overrides, ts_tape *t, char **msg)
{
    size_t n = 0;
    *msg = NULL;
    FILE *m = open_memstream(msg, &n);
    int rc = ts_tape_load(path, overrides, t, m ? m : NULL);
    if (m) fclose(m);
    return rc;
}

/* Print the tape's messages: "<command-line>" becomes where (SPEC:LINE); other lines indented. */
static void relay(const char *msg, const char *where, FILE *err)
{
    const char *cl = "<command-line>";
    for (const char *p = msg ? msg : ""; *p;) {
        const char *eol = strchr(p, '\n');
        size_t len = eol ? (size_t)(eol - p) : strlen(p);
        const char *note = strstr(p, ": note: ");
        if (note && (!eol || note < eol)) {
            p += len + (eol ? 1 : 0); /* notes of the base tape (ignored keys) are not the sweep's business */
            continue;
        }
        if (strncmp(p, cl, strlen(cl)) == 0)
            fprintf(err, "%s%.*s\n", where, (int)(len - strlen(cl)), p + strlen(cl));
        else
            fprintf(err, "  %.*s\n", (int)len, p);
        p += len + (eol ? 1 : 0);
    }
}

/* "k=v,k=v" of the run (and its seed unless swept). */
static char *overrides_of(int nkeys, char **keys, char **values, const ts_spec *s, uint64_t seed)
{
    sbuf b = {0};
    for (int k = 0; k < nkeys; k++) sb_add(&b, "%s%s=%s", k ? "," : "", keys[k], values[k]);
    if (!s->seed_swept) sb_add(&b, "%srandom_seed=%llu", nkeys ? "," : "", (unsigned long long)seed);
    if (!b.s) sb_add(&b, "%s", "");
    if (b.oom) {
        free(b.s);
        return NULL;
    }
    return b.s;
}

static const char *self_exe(char *buf, size_t n)
{
    ssize_t k = readlink("/proc/self/exe", buf, n - 1);
    if (k <= 0) return "trisurf";
    buf[k] = '\0';
    return buf;
}

/* Shell-quote s into b (single quotes). */
static void sb_quote(sbuf *b, const char *s)
{
    sb_add(b, "'");
    for (; *s; s++) {
        if (*s == '\'') sb_add(b, "'\\''");
        else sb_add(b, "%c", *s);
    }
    sb_add(b, "'");
}

static char *run_sh(const char *sweep, const char *exe)
{
    sbuf b = {0};
    sb_add(&b, "#!/bin/bash\n"
               "# Written by trisurf sweep (docs/cluster.md). Runs one run of this sweep: run.sh FOLDER (a line of\n"
               "# jobs.txt). trisurf continues the run from runs/FOLDER/dump.bin if there is one; a TERM or INT is\n"
               "# passed on to trisurf, which writes its restart file and exits 5. runs/FOLDER/exit.code gets the\n"
               "# exit code (docs/cli.md), runs/FOLDER/log.txt the output.\n"
               "set -u\n"
               "SWEEP=");
    sb_quote(&b, sweep);
    sb_add(&b, "\nTRISURF=${TRISURF:-");
    sb_quote(&b, exe);
    sb_add(&b, "}\n"
               "run=${1:?usage: run.sh FOLDER}\n"
               "case $run in */*|.|..) echo \"run.sh: bad run folder '$run'\" >&2; exit 2;; esac\n"
               "cd \"$SWEEP/runs/$run\" || exit 1\n"
               "rm -f exit.code\n"
               "echo \"[$(date '+%%F %%T')] run.sh: start on $(hostname)${SLURM_JOB_ID:+, slurm job $SLURM_JOB_ID}\" >>log.txt\n"
               "\"$TRISURF\" --tape tape -d . >>log.txt 2>&1 &\n"
               "pid=$!\n"
               "got=0\n"
               "trap 'got=1; kill -TERM $pid 2>/dev/null' TERM INT\n"
               "wait $pid; rc=$?\n"
               "# a trapped signal ends the wait early: wait again for trisurf's own exit code\n"
               "while [ $got = 1 ]; do got=0; wait $pid; rc=$?; done\n"
               "echo $rc >exit.code.tmp && mv -f exit.code.tmp exit.code\n"
               "echo \"[$(date '+%%F %%T')] run.sh: trisurf exited with code $rc\" >>log.txt\n"
               "exit $rc\n");
    if (b.oom) {
        free(b.s);
        return NULL;
    }
    return b.s;
}

static char *sbatch_script(const ts_spec *s, const char *sweep, int nruns)
{
    const int k = s->slurm_pack;
    const int ntasks = (nruns + k - 1) / k;
    sbuf b = {0};
    sb_add(&b, "#!/bin/bash\n"
               "# Written by trisurf sweep (docs/cluster.md): sbatch this file. Array task T runs the runs on lines\n"
               "# %d*T+1 .. %d*T+%d of jobs.txt side by side; done runs exit at once, interrupted ones continue.\n",
           k, k, k);
    sb_add(&b, "#SBATCH --job-name=%s\n", s->job_name);
    sb_add(&b, "#SBATCH --array=0-%d", ntasks - 1);
    if (s->slurm_limit > 0) sb_add(&b, "%%%d", s->slurm_limit);
    sb_add(&b, "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=%d\n", k);
    if (s->slurm_time) sb_add(&b, "#SBATCH --time=%s\n", s->slurm_time);
    sb_add(&b, "#SBATCH --signal=B:TERM@%d\n#SBATCH --requeue\n#SBATCH --open-mode=append\n", s->slurm_signal);
    /* the folder's path in double quotes (sbatch splits a #SBATCH line at blanks otherwise), each '%'
     * doubled (a literal '%' in a SLURM file name pattern); write_sweep refuses the characters that a
     * quoted #SBATCH argument cannot carry */
    sb_add(&b, "#SBATCH --output=\"");
    for (const char *c = sweep; *c; c++) sb_add(&b, *c == '%' ? "%%%%" : "%c", *c);
    sb_add(&b, "/logs/slurm-%%A_%%a.out\"\n");
    for (int i = 0; i < s->nslurm_options; i++) sb_add(&b, "#SBATCH %s\n", s->slurm_options[i]);
    sb_add(&b, "set -u\nSWEEP=");
    sb_quote(&b, sweep);
    sb_add(&b, "\nK=%d\n", k);
    sb_add(&b, "task=${SLURM_ARRAY_TASK_ID:?not a SLURM array task}\n"
               "pids=\n"
               "got=0\n"
               "# TERM (the --signal before the walltime, scancel, preemption) goes on to every run\n"
               "trap 'got=1; [ -n \"$pids\" ] && kill -TERM $pids 2>/dev/null' TERM\n"
               "n=0\n"
               "while IFS= read -r run; do\n"
               "    if [ $n -ge $((task * K)) ] && [ $n -lt $((task * K + K)) ]; then\n"
               "        \"$SWEEP/run.sh\" \"$run\" &\n"
               "        pids=\"$pids $!\"\n"
               "    fi\n"
               "    n=$((n + 1))\n"
               "done <\"$SWEEP/jobs.txt\"\n"
               "status=0\n"
               "for p in $pids; do\n"
               "    wait $p; rc=$?\n"
               "    while [ $got = 1 ]; do got=0; wait $p; rc=$?; done\n"
               "    [ $rc -eq 0 ] || status=$rc\n"
               "done\n"
               "exit $status\n");
    if (b.oom) {
        free(b.s);
        return NULL;
    }
    return b.s;
}

static char *parallel_sh(const ts_spec *s)
{
    sbuf b = {0};
    sb_add(&b, "#!/bin/sh\n"
               "# Written by trisurf sweep (docs/cluster.md). Runs the sweep with GNU parallel; run it again to go on:\n"
               "# --resume-failed skips the runs whose job ended with exit 0 and runs the others again (an\n"
               "# interrupted run, exit 5, continues from its restart file). Options are passed to parallel,\n"
               "# e.g. sh parallel.sh -j 8\n"
               "cd \"$(dirname \"$0\")\" || exit 1\n");
    if (s->parallel_jobs > 0)
        sb_add(&b, "exec parallel --will-cite --joblog sweep.joblog --resume-failed -j %d \"$@\" ./run.sh {} :::: jobs.txt\n",
               s->parallel_jobs);
    else
        sb_add(&b, "exec parallel --will-cite --joblog sweep.joblog --resume-failed -j 100%% \"$@\" ./run.sh {} :::: jobs.txt\n");
    if (b.oom) {
        free(b.s);
        return NULL;
    }
    return b.s;
}

/* ------------------------------------------------------------------------------------------------
 * status
 * ---------------------------------------------------------------------------------------------- */

const char *const ts_state_name[] = {"done", "running", "waiting", "failed"};

static long count_rows(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    long n = 0;
    int c, last = '\n';
    while ((c = getc(f)) != EOF) {
        if (c == '\n') n++;
        last = c;
    }
    if (last != '\n') n++;
    fclose(f);
    return n > 0 ? n - 1 : 0; /* the header */
}

/* The state of one run folder, from the folder alone: .lock held -> running; statistics rows equal to
 * the tape's iterations with a restart file -> done; exit.code 1, 2, 3, 70 (or another code below 128
 * that is not 4 or 5) -> failed; otherwise waiting (not started, interrupted with exit 5, killed). */
int ts_run_state(const char *dir, char *detail, size_t n)
{
    char *lock = ts_path_join(dir, ".lock"), *stats = ts_path_join(dir, "statistics.csv");
    char *dump = ts_path_join(dir, "dump.bin"), *code = ts_path_join(dir, "exit.code");
    char *tapep = ts_path_join(dir, "tape");
    int state = TS_ST_WAITING;
    snprintf(detail, n, "not started");
    long iterations = -1;
    ts_tape t;
    char *msg = NULL;
    if (tapep && load_captured(tapep, NULL, &t, &msg) == 0) {
        iterations = t.p.iterations;
        ts_tape_clear(&t);
    }
    free(msg);
    long rows = stats ? count_rows(stats) : -1;
    if (rows < 0) rows = 0;
    struct stat st;
    int have_dump = dump && stat(dump, &st) == 0;
    int rc = -1;
    char *ct = code ? ts_read_text(code, NULL) : NULL;
    if (ct) rc = atoi(ct);
    free(ct);
    int locked = 0;
    long pid = 0;
    int fd = lock ? open(lock, O_RDONLY) : -1;
    if (fd >= 0) {
        struct flock fl;
        memset(&fl, 0, sizeof fl);
        fl.l_type = F_WRLCK;
        fl.l_whence = SEEK_SET;
        if (fcntl(fd, F_GETLK, &fl) == 0 && fl.l_type != F_UNLCK) {
            locked = 1;
            pid = (long)fl.l_pid;
        }
        close(fd);
    }
    if (locked) {
        state = TS_ST_RUNNING;
        snprintf(detail, n, "pid %ld", pid);
    } else if (iterations < 0) {
        state = TS_ST_FAILED;
        snprintf(detail, n, "its tape cannot be read");
    } else if (have_dump && rows >= iterations && (rc < 0 || rc == 0)) {
        state = TS_ST_DONE;
        snprintf(detail, n, "%s", "");
    } else if (rc > 0 && rc < 128 && rc != TS_EXIT_LOCKED && rc != TS_EXIT_INTERRUPTED) {
        state = TS_ST_FAILED;
        snprintf(detail, n, "exit code %d, see log.txt", rc);
    } else if (rc == TS_EXIT_INTERRUPTED) {
        snprintf(detail, n, "interrupted (exit 5), continues from its restart file");
    } else if (rc >= 128) {
        snprintf(detail, n, "killed (exit %d)%s", rc, have_dump ? ", continues from its restart file" : "");
    } else if (have_dump) {
        snprintf(detail, n, "stopped%s", rc == TS_EXIT_LOCKED ? " (exit 4: started twice)" : "");
    }
    free(lock);
    free(stats);
    free(dump);
    free(code);
    free(tapep);
    return state;
}

static int status_main(const char *arg)
{
    struct stat st;
    char *dir = NULL;
    if (stat(arg, &st) == 0 && S_ISDIR(st.st_mode)) {
        dir = strdup(arg);
    } else {
        ts_spec s;
        int rc = ts_spec_parse(arg, &s, stderr);
        if (rc) return rc;
        dir = strdup(s.output);
        ts_spec_clear(&s);
    }
    if (!dir) return TS_EXIT_INTERNAL;
    char *idx = ts_path_join(dir, "runs.csv");
    ts_index x;
    int exists = 0;
    int rc = idx ? ts_index_read(idx, &x, &exists, stderr) : TS_EXIT_INTERNAL;
    if (!rc && !exists) {
        fprintf(stderr, "trisurf sweep: error: %s has no runs.csv: not a sweep folder (trisurf sweep SPEC makes one)\n", dir);
        rc = TS_EXIT_INPUT;
    }
    if (rc) {
        free(idx);
        free(dir);
        return rc;
    }
    int count[4] = {0};
    printf("%-6s %-8s %-11s %s\n", "index", "state", "iterations", "folder");
    sbuf unfinished = {0};
    for (int r = 0; r < x.nruns; r++) {
        char *rd = ts_path_join(dir, "runs");
        char *rdir = rd ? ts_path_join(rd, x.runs[r].folder) : NULL;
        free(rd);
        if (!rdir) {
            rc = TS_EXIT_INTERNAL;
            break;
        }
        char detail[160];
        int s = ts_run_state(rdir, detail, sizeof detail);
        char *stats = ts_path_join(rdir, "statistics.csv");
        long rows = stats ? count_rows(stats) : -1;
        free(stats);
        free(rdir);
        char it[32];
        snprintf(it, sizeof it, "%ld", rows < 0 ? 0 : rows);
        printf("%-6d %-8s %-11s %s%s%s%s\n", x.runs[r].index, ts_state_name[s], it, x.runs[r].folder, *detail ? "  (" : "",
               detail, *detail ? ")" : "");
        count[s]++;
        if (s != TS_ST_DONE) sb_add(&unfinished, "%s%d", unfinished.n ? "," : "", x.runs[r].index);
    }
    printf("%d runs: %d done, %d running, %d waiting, %d failed\n", x.nruns, count[TS_ST_DONE], count[TS_ST_RUNNING],
           count[TS_ST_WAITING], count[TS_ST_FAILED]);
    if (unfinished.n) printf("not done (runs.csv index): %s\n", unfinished.s);
    free(unfinished.s);
    ts_index_clear(&x);
    free(idx);
    free(dir);
    return rc;
}

/* ------------------------------------------------------------------------------------------------
 * sweep SPEC
 * ---------------------------------------------------------------------------------------------- */

typedef struct plan {
    int nkeys;
    char **keys;        /* the spec's (not owned) */
    int nruns;
    ts_run *runs;       /* values point into the spec */
    char **text;        /* effective tape per run */
    int *existing;      /* row of runs.csv, or -1 */
} plan;

static void sweep_usage(FILE *out)
{
    fputs("Usage: trisurf sweep SPEC            make (or extend) the sweep described by SPEC\n"
          "       trisurf sweep --status SPEC|DIR  done / running / waiting / failed per run\n"
          "The spec format, the files of a sweep folder and the SLURM and GNU parallel recipes: docs/cluster.md.\n"
          "Exit codes: 0 success, 1 a file cannot be read or written, 2 bad spec or tape (nothing is written),\n"
          "3 the sweep folder does not fit the spec (nothing is written), 70 internal error.\n",
          out);
}

static int make_plan(const ts_spec *s, plan *pl, FILE *err)
{
    memset(pl, 0, sizeof *pl);
    pl->keys = ts_spec_keys(s, &pl->nkeys);
    if (!pl->keys) return TS_EXIT_INTERNAL;
    double total = s->replicas;
    for (int a = 0; a < s->naxes; a++) total *= s->axes[a].ntuples;
    if (total > 1e6) {
        fprintf(err, "%s: error: the sweep has %.0f runs; more than 1000000 is refused\n", s->path, total);
        return TS_EXIT_INPUT;
    }
    int n = (int)total;
    pl->runs = calloc((size_t)n, sizeof *pl->runs);
    pl->text = calloc((size_t)n, sizeof *pl->text);
    pl->existing = calloc((size_t)n, sizeof *pl->existing);
    int *pos = calloc((size_t)s->naxes + 1, sizeof *pos);
    if (!pl->runs || !pl->text || !pl->existing || !pos) {
        free(pos);
        return TS_EXIT_INTERNAL;
    }
    /* odometer: the first axis varies slowest, the replica fastest */
    for (int r = 0; r < n; r++) {
        int q = r / s->replicas;
        for (int a = s->naxes - 1; a >= 0; a--) {
            pos[a] = q % s->axes[a].ntuples;
            q /= s->axes[a].ntuples;
        }
        ts_run *run = &pl->runs[r];
        run->replica = r % s->replicas;
        run->values = calloc((size_t)pl->nkeys + 1, sizeof *run->values);
        if (!run->values) {
            free(pos);
            return TS_EXIT_INTERNAL;
        }
        int k = 0;
        for (int a = 0; a < s->naxes; a++)
            for (int j = 0; j < s->axes[a].nkeys; j++) run->values[k++] = s->axes[a].values[pos[a] * s->axes[a].nkeys + j];
        run->seed = ts_run_seed(s->seed, run->replica, pl->nkeys, pl->keys, run->values);
        pl->existing[r] = -1;
        pl->nruns = r + 1;
    }
    free(pos);
    return 0;
}

static void plan_clear(plan *pl)
{
    for (int r = 0; r < pl->nruns; r++) {
        free(pl->runs[r].values);
        free(pl->runs[r].folder);
        free(pl->text[r]);
    }
    free(pl->runs);
    free(pl->text);
    free(pl->existing);
    free(pl->keys);
    memset(pl, 0, sizeof *pl);
}

/* Check every value alone (messages at its spec line), then every run's effective tape. */
static int validate(const ts_spec *s, plan *pl, FILE *err)
{
    int errors = 0;
    char where[PATH_MAX + 32];
    for (int a = 0; a < s->naxes; a++) {
        const ts_axis *ax = &s->axes[a];
        snprintf(where, sizeof where, "%s:%d", s->path, ax->line);
        for (int t = 0; t < ax->ntuples; t++) {
            sbuf o = {0};
            for (int j = 0; j < ax->nkeys; j++) sb_add(&o, "%s%s=%s", j ? "," : "", ax->keys[j], ax->values[t * ax->nkeys + j]);
            if (o.oom) return TS_EXIT_INTERNAL;
            ts_tape tp;
            char *msg = NULL;
            int rc = load_captured(s->base, o.s, &tp, &msg);
            if (rc == TS_TAPE_OK) ts_tape_clear(&tp);
            else if (rc == TS_TAPE_IO_ERROR) {
                relay(msg, where, err);
                free(msg);
                free(o.s);
                return TS_EXIT_IO;
            } else {
                relay(msg, where, err);
                errors++;
            }
            free(msg);
            free(o.s);
        }
    }
    if (errors) return TS_EXIT_INPUT;
    for (int r = 0; r < pl->nruns && errors < 20; r++) {
        ts_run *run = &pl->runs[r];
        char *ov = overrides_of(pl->nkeys, pl->keys, run->values, s, run->seed);
        if (!ov) return TS_EXIT_INTERNAL;
        ts_tape tp;
        char *msg = NULL;
        int rc = load_captured(s->base, ov, &tp, &msg);
        if (rc == TS_TAPE_OK) {
            pl->text[r] = tp.text;
            tp.text = NULL;
            ts_tape_clear(&tp);
            if (!pl->text[r]) rc = TS_TAPE_IO_ERROR;
        } else {
            fprintf(err, "%s: error: the run", s->path);
            for (int k = 0; k < pl->nkeys; k++) fprintf(err, "%s%s=%s", k ? "," : " ", pl->keys[k], run->values[k]);
            fprintf(err, " replica %d (lines", run->replica);
            for (int a = 0; a < s->naxes; a++) fprintf(err, " %d", s->axes[a].line);
            fprintf(err, ") is refused by the tape checks:\n");
            relay(msg, "  <command-line>", err);
            if (++errors == 20) fprintf(err, "%s: note: the other runs are not checked after 20 refused ones\n", s->path);
        }
        free(msg);
        free(ov);
        if (rc == TS_TAPE_IO_ERROR) return TS_EXIT_IO;
    }
    return errors ? TS_EXIT_INPUT : 0;
}

/* Match the plan against runs.csv; name the new runs. Nothing is written. */
static int match_index(const ts_spec *s, plan *pl, const ts_index *x, const char *idx_path, FILE *err)
{
    if (x->nruns > 0 || x->nkeys > 0) {
        int same = x->nkeys == pl->nkeys;
        for (int k = 0; same && k < pl->nkeys; k++) same = strcmp(x->keys[k], pl->keys[k]) == 0;
        if (!same) {
            fprintf(err, "%s: error: %s was made with the swept keys", s->path, idx_path);
            for (int k = 0; k < x->nkeys; k++) fprintf(err, "%s%s", k ? ", " : " ", x->keys[k]);
            fprintf(err, "; this spec sweeps");
            for (int k = 0; k < pl->nkeys; k++) fprintf(err, "%s%s", k ? ", " : " ", pl->keys[k]);
            fprintf(err, " (in this order); a sweep grows by values and replicas only: use another output folder\n");
            return TS_EXIT_STATE;
        }
    }
    int next = x->nruns, errors = 0;
    char *runs_dir = ts_path_join(s->output, "runs");
    if (!runs_dir) return TS_EXIT_INTERNAL;
    for (int r = 0; r < pl->nruns; r++) {
        ts_run *run = &pl->runs[r];
        for (int i = 0; i < x->nruns && pl->existing[r] < 0; i++) {
            int same = x->runs[i].replica == run->replica;
            for (int k = 0; same && k < pl->nkeys; k++) same = strcmp(x->runs[i].values[k], run->values[k]) == 0;
            if (same) pl->existing[r] = i;
        }
        if (pl->existing[r] >= 0) {
            const ts_run *old = &x->runs[pl->existing[r]];
            run->index = old->index;
            run->folder = strdup(old->folder);
            if (!run->folder) {
                free(runs_dir);
                return TS_EXIT_INTERNAL;
            }
            char *rdir = ts_path_join(runs_dir, run->folder);
            char *tp = rdir ? ts_path_join(rdir, "tape") : NULL;
            char *have = tp ? ts_read_text(tp, NULL) : NULL;
            if (have && strcmp(have, pl->text[r]) != 0) {
                fprintf(err, "%s: error: %s differs from the tape this spec gives that run (was the base tape, the "
                             "seed or the folder edited?); nothing is changed: use another output folder\n",
                        s->path, tp);
                errors++;
            }
            free(have);
            free(tp);
            free(rdir);
        } else {
            run->index = next++;
            run->folder = ts_run_folder(run->index, pl->nkeys, pl->keys, run->values, run->replica);
            if (!run->folder) {
                free(runs_dir);
                return TS_EXIT_INTERNAL;
            }
            char *rdir = ts_path_join(runs_dir, run->folder);
            struct stat st;
            if (rdir && stat(rdir, &st) == 0) {
                fprintf(err, "%s: error: %s exists but is not in %s; nothing is changed: use another output folder\n",
                        s->path, rdir, idx_path);
                errors++;
            }
            free(rdir);
        }
    }
    free(runs_dir);
    return errors ? TS_EXIT_STATE : 0;
}

/* A character of the sweep folder's absolute path that sweep.sbatch's quoted #SBATCH --output line
 * cannot carry (a double quote, a backslash, a control character), or 0. */
static int sbatch_unsafe(const char *path)
{
    for (const unsigned char *c = (const unsigned char *)path; *c; c++)
        if (*c == '"' || *c == '\\' || *c < 0x20 || *c == 0x7f) return *c;
    return 0;
}

static int write_sweep(const ts_spec *s, plan *pl, const ts_index *x, int *nnew, int *nfiles)
{
    int changed = 0, rc = 0;
    *nnew = 0;
    *nfiles = 0;
    {
        char cwd[PATH_MAX];
        const int rel = s->output[0] != '/';
        if (rel && !getcwd(cwd, sizeof cwd)) cwd[0] = '\0';
        const int bad_cwd = rel ? sbatch_unsafe(cwd) : 0, bad = bad_cwd ? bad_cwd : sbatch_unsafe(s->output);
        if (bad) {
            fprintf(stderr,
                    "trisurf sweep: error: the sweep folder's path %s%s%s contains %s (0x%02x), which the "
                    "#SBATCH lines of sweep.sbatch cannot carry; choose a folder whose path has no double "
                    "quote, backslash or control character\n",
                    rel ? cwd : "", rel ? "/" : "", s->output, bad == '"' ? "a double quote" : bad == '\\' ? "a backslash" : "a control character", bad);
            return TS_EXIT_INPUT;
        }
    }
    char *runs_dir = ts_path_join(s->output, "runs"), *logs = ts_path_join(s->output, "logs");
    if (!runs_dir || !logs || ts_mkdir_p(s->output) != 0 || ts_mkdir_p(runs_dir) != 0 || ts_mkdir_p(logs) != 0) {
        fprintf(stderr, "trisurf sweep: error: cannot create the sweep folder %s: %s\n", s->output, strerror(errno));
        free(runs_dir);
        free(logs);
        return TS_EXIT_IO;
    }
    free(logs);
    char real[PATH_MAX], exe[PATH_MAX];
    if (!realpath(s->output, real)) {
        free(runs_dir);
        return TS_EXIT_IO;
    }
    if (sbatch_unsafe(real)) { /* through a symbolic link */
        fprintf(stderr, "trisurf sweep: error: the sweep folder resolves to %s, whose path the #SBATCH lines of "
                        "sweep.sbatch cannot carry (a double quote, backslash or control character)\n", real);
        free(runs_dir);
        return TS_EXIT_INPUT;
    }
    /* runs.csv: the old rows (also runs no longer in the spec), then the new ones by index */
    int total = x->nruns;
    for (int r = 0; r < pl->nruns; r++)
        if (pl->existing[r] < 0) total++;
    const ts_run **order = calloc((size_t)total + 1, sizeof *order);
    if (!order) {
        free(runs_dir);
        return TS_EXIT_INTERNAL;
    }
    for (int i = 0; i < x->nruns; i++) order[i] = &x->runs[i];
    for (int r = 0; r < pl->nruns; r++)
        if (pl->existing[r] < 0) order[pl->runs[r].index] = &pl->runs[r];
    for (int r = 0; r < pl->nruns && !rc; r++) {
        char *rdir = ts_path_join(runs_dir, pl->runs[r].folder);
        char *tp = rdir ? ts_path_join(rdir, "tape") : NULL;
        if (!tp) rc = TS_EXIT_INTERNAL;
        else if (ts_mkdir_p(rdir) != 0) {
            fprintf(stderr, "trisurf sweep: error: cannot create %s: %s\n", rdir, strerror(errno));
            rc = TS_EXIT_IO;
        } else if (!(rc = ts_write_if_changed(tp, pl->text[r], 0644, &changed, stderr)) && changed) {
            (*nfiles)++;
            if (pl->existing[r] < 0) (*nnew)++;
        }
        free(tp);
        free(rdir);
    }
    sbuf csv = {0}, jobs = {0};
    sb_add(&csv, "index,folder,replica,seed");
    for (int k = 0; k < pl->nkeys; k++) sb_add(&csv, ",%s", pl->keys[k]);
    sb_add(&csv, "\n");
    for (int i = 0; i < total; i++) {
        const ts_run *q = order[i];
        sb_add(&csv, "%d,%s,%d,%llu", q->index, q->folder, q->replica, (unsigned long long)q->seed);
        for (int k = 0; k < pl->nkeys; k++) sb_add(&csv, ",%s", q->values[k]);
        sb_add(&csv, "\n");
        sb_add(&jobs, "%s\n", q->folder);
    }
    free(order);
    char *script = run_sh(real, self_exe(exe, sizeof exe));
    char *batch = sbatch_script(s, real, total);
    char *par = parallel_sh(s);
    struct {
        const char *name;
        const char *text;
        int mode;
    } files[] = {{"runs.csv", csv.s, 0644}, {"jobs.txt", jobs.s, 0644}, {"run.sh", script, 0755},
                 {"sweep.sbatch", batch, 0644}, {"parallel.sh", par, 0755}};
    if (csv.oom || jobs.oom || !script || !batch || !par || !csv.s || !jobs.s) rc = rc ? rc : TS_EXIT_INTERNAL;
    for (size_t i = 0; i < sizeof files / sizeof files[0] && !rc; i++) {
        char *p = ts_path_join(s->output, files[i].name);
        if (!p) rc = TS_EXIT_INTERNAL;
        else if (!(rc = ts_write_if_changed(p, files[i].text, files[i].mode, &changed, stderr)) && changed) (*nfiles)++;
        free(p);
    }
    free(csv.s);
    free(jobs.s);
    free(script);
    free(batch);
    free(par);
    free(runs_dir);
    return rc;
}

int ts_sweep_main(int argc, char **argv)
{
    int status = 0;
    const char *arg = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            sweep_usage(stdout);
            return TS_EXIT_OK;
        } else if (strcmp(argv[i], "--status") == 0) {
            status = 1;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "trisurf sweep: error: unknown option '%s'\n", argv[i]);
            sweep_usage(stderr);
            return TS_EXIT_INPUT;
        } else if (arg) {
            fprintf(stderr, "trisurf sweep: error: one SPEC (or, with --status, a sweep folder) expected\n");
            return TS_EXIT_INPUT;
        } else {
            arg = argv[i];
        }
    }
    if (!arg) {
        sweep_usage(stderr);
        return TS_EXIT_INPUT;
    }
    if (status) return status_main(arg);

    ts_spec s;
    int rc = ts_spec_parse(arg, &s, stderr);
    if (rc) return rc;
    /* the base tape itself */
    ts_tape base;
    char *msg = NULL;
    rc = load_captured(s.base, NULL, &base, &msg);
    if (rc != TS_TAPE_OK) {
        if (msg) fputs(msg, stderr);
        fprintf(stderr, "%s:%d: error: the base tape %s %s\n", s.path, s.base_line, s.base,
                rc == TS_TAPE_IO_ERROR ? "cannot be read" : "is refused (messages above)");
        free(msg);
        ts_spec_clear(&s);
        return rc == TS_TAPE_IO_ERROR ? TS_EXIT_IO : TS_EXIT_INPUT;
    }
    free(msg);
    if (!s.seed_given) s.seed = base.p.seed;
    ts_tape_clear(&base);

    plan pl;
    memset(&pl, 0, sizeof pl);
    ts_index x;
    memset(&x, 0, sizeof x);
    char *idx_path = ts_path_join(s.output, "runs.csv");
    int exists = 0;
    rc = idx_path ? make_plan(&s, &pl, stderr) : TS_EXIT_INTERNAL;
    if (!rc) rc = validate(&s, &pl, stderr);
    if (!rc) rc = ts_index_read(idx_path, &x, &exists, stderr);
    if (!rc) rc = match_index(&s, &pl, &x, idx_path, stderr);
    int nnew = 0, nfiles = 0;
    if (!rc) rc = write_sweep(&s, &pl, &x, &nnew, &nfiles);
    if (!rc) {
        int total = x.nruns + nnew;
        int kept = 0;
        for (int r = 0; r < pl.nruns; r++) kept += pl.existing[r] >= 0;
        printf("trisurf sweep: %s: %d runs in runs.csv (%d new, %d already there", s.output, total, nnew, kept);
        if (x.nruns > kept) printf(", %d not in this spec, kept", x.nruns - kept);
        printf(")%s\n", nfiles ? "" : "; nothing changed");
        printf("  SLURM:        sbatch %s/sweep.sbatch\n  GNU parallel: sh %s/parallel.sh\n"
               "  progress:     trisurf sweep --status %s\n",
               s.output, s.output, s.output);
    } else if (rc == TS_EXIT_INPUT || rc == TS_EXIT_STATE) {
        fprintf(stderr, "trisurf sweep: nothing was written\n");
    }
    plan_clear(&pl);
    ts_index_clear(&x);
    free(idx_path);
    ts_spec_clear(&s);
    return rc;
}
