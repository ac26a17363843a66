/* SPDX-License-Identifier: GPL-3.0-or-later
 * main: wires the tape, the core and the writers together; owns the console and the exit codes. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "energy.h"
#include "pvd.h"
#include "rng.h"
#include "stats.h"
#include "sweep.h"
#include "tape.h"
#include "ts_version.h"
#include "vesicle.h"
#include "vtu.h"

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void stamp(FILE *out)
{
    time_t t = time(NULL);
    struct tm tm;
    char buf[32];
    localtime_r(&t, &tm);
    strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
    fprintf(out, "[%s] ", buf);
}

static char *join(const char *dir, const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *s = malloc(n);
    if (s) snprintf(s, n, "%s/%s", dir, name);
    return s;
}

/* mkdir -p */
static int make_dir(const char *path)
{
    char *p = strdup(path);
    if (!p) return -1;
    for (char *s = p + 1; *s; s++) {
        if (*s != '/') continue;
        *s = 0;
        if (mkdir(p, 0755) != 0 && errno != EEXIST) {
            free(p);
            return -1;
        }
        *s = '/';
    }
    int rc = mkdir(p, 0755) != 0 && errno != EEXIST ? -1 : 0;
    free(p);
    struct stat st;
    if (rc == 0 && (stat(path, &st) != 0 || !S_ISDIR(st.st_mode))) rc = -1;
    return rc;
}

static int is_output_name(const char *name, const ts_cli *c)
{
    size_t n = strlen(name);
    if (strcmp(name, c->pvd) == 0 || strcmp(name, "statistics.csv") == 0 || strcmp(name, c->dump) == 0) return 1;
    return strncmp(name, "timestep_", 9) == 0 && n > 4 && strcmp(name + n - 4, ".vtu") == 0;
}

/* Does DIR hold outputs of an earlier run? */
static int has_outputs(const ts_cli *c)
{
    DIR *d = opendir(c->dir);
    if (!d) return 0;
    struct dirent *e;
    int found = 0;
    while (!found && (e = readdir(d))) found = is_output_name(e->d_name, c);
    closedir(d);
    return found;
}

/* Move the outputs of an earlier run into DIR/previous-N (first unused N). */
static int move_outputs_aside(const ts_cli *c, FILE *err)
{
    char sub[64];
    char *target = NULL;
    for (int n = 1; n < 100000; n++) {
        snprintf(sub, sizeof sub, "previous-%d", n);
        free(target);
        target = join(c->dir, sub);
        if (!target) return TS_EXIT_INTERNAL;
        if (mkdir(target, 0755) == 0) break;
        if (errno != EEXIST) {
            fprintf(err, "trisurf: error: cannot create %s: %s\n", target, strerror(errno));
            free(target);
            return TS_EXIT_IO;
        }
    }
    DIR *d = opendir(c->dir);
    if (!d) {
        free(target);
        return TS_EXIT_IO;
    }
    struct dirent *e;
    int rc = 0;
    while ((e = readdir(d))) {
        if (!is_output_name(e->d_name, c)) continue;
        char *from = join(c->dir, e->d_name), *to = join(target, e->d_name);
        if (!from || !to || rename(from, to) != 0) {
            fprintf(err, "trisurf: error: cannot move %s aside: %s\n", from ? from : "?", strerror(errno));
            rc = TS_EXIT_IO;
        }
        free(from);
        free(to);
    }
    closedir(d);
    if (!rc) fprintf(err, "trisurf: note: outputs of the earlier run moved to %s\n", target);
    free(target);
    return rc;
}

static uint64_t clock_seed(void)
{
    struct timespec t;
    clock_gettime(CLOCK_REALTIME, &t);
    uint64_t s = (uint64_t)t.tv_sec * 1000003u ^ (uint64_t)t.tv_nsec ^ ((uint64_t)getpid() << 20);
    s &= 0x7fffffffffffull; /* keep it readable and representable as a tape integer */
    return s ? s : 1;
}

typedef struct run_files {
    char **names;
    long *steps;
    int n, cap;
} run_files;

static int files_add(run_files *f, const char *name, long step)
{
    if (f->n == f->cap) {
        int cap = f->cap ? 2 * f->cap : 64;
        char **nn = realloc(f->names, sizeof(char *) * (size_t)cap);
        if (!nn) return -1;
        f->names = nn;
        long *ns = realloc(f->steps, sizeof(long) * (size_t)cap);
        if (!ns) return -1;
        f->steps = ns;
        f->cap = cap;
    }
    f->names[f->n] = strdup(name);
    if (!f->names[f->n]) return -1;
    f->steps[f->n++] = step;
    return 0;
}

static void files_free(run_files *f)
{
    for (int i = 0; i < f->n; i++) free(f->names[i]);
    free(f->names);
    free(f->steps);
}

static int run(const ts_cli *cli, ts_tape *tape)
{
    ts_params *p = &tape->p;
    const bool quiet = p->quiet;
    if (p->seed == 0) p->seed = clock_seed();
    if (make_dir(cli->dir) != 0) {
        fprintf(stderr, "trisurf: error: cannot create output folder %s: %s\n", cli->dir, strerror(errno));
        return TS_EXIT_IO;
    }
    if (has_outputs(cli)) {
        if (!cli->force_from_tape) {
            fprintf(stderr,
                    "trisurf: error: %s already holds the output of a run (%s, statistics.csv or timestep_*.vtu);\n"
                    "  use --force-from-tape to start afresh (the old outputs are moved to %s/previous-N/)\n",
                    cli->dir, cli->pvd, cli->dir);
            return TS_EXIT_STATE;
        }
        int rc = move_outputs_aside(cli, stderr);
        if (rc) return rc;
    }

    ts_rng *rng = ts_rng_create(p->seed);
    if (!rng) return TS_EXIT_INTERNAL;
    ts_vesicle v;
    int rc = ts_vesicle_create(&v, p, rng);
    if (rc != 0) {
        fprintf(stderr, "trisurf: error: cannot create the vesicle (%s)\n", rc == -1 ? "out of memory" : "bad parameters");
        ts_rng_destroy(rng);
        return rc == -1 ? TS_EXIT_INTERNAL : TS_EXIT_INPUT;
    }
    if (ts_center(&v) != 0) {
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
        return TS_EXIT_INTERNAL;
    }
    ts_vesicle_set_targets(&v);

    if (!quiet) {
        stamp(stdout);
        printf("trisurf %s (%s)\n", TS_VERSION, TS_GIT_REVISION);
        stamp(stdout);
        printf("tape %s: N = %d vertices, %d bonds, %d triangles; %ld + %ld iterations of %ld sweeps\n",
               tape->path, v.m.nv, v.m.nb, v.m.nt, p->inititer, p->iterations, p->mcsweeps);
        stamp(stdout);
        printf("simulation seed %llu\n", (unsigned long long)p->seed);
        stamp(stdout);
        printf("V0 = %.6f, A0 = %.6f\n", v.V0, v.A0);
        fflush(stdout);
    }

    char *pvd_path = join(cli->dir, cli->pvd);
    char *stats_path = join(cli->dir, "statistics.csv");
    ts_stats stats = {0};
    run_files files = {0};
    int status = TS_EXIT_OK;
    if (!pvd_path || !stats_path) status = TS_EXIT_INTERNAL;
    else if (p->iterations > 0 && ts_stats_open(&stats, stats_path, false, stderr) != 0) status = TS_EXIT_IO;

    const bool progress = !quiet && isatty(STDERR_FILENO);
    const long total = p->inititer + p->iterations;
    const double t_start = now_seconds();
    for (long it = 0; it < total && status == TS_EXIT_OK; it++) {
        ts_counters start = v.count;
        double t0 = now_seconds(), last = t0;
        for (long s = 0; s < p->mcsweeps; s++) {
            ts_sweep(&v, rng);
            if (progress) {
                double t = now_seconds();
                if (t - last > 0.5) {
                    last = t;
                    double done = (double)it * p->mcsweeps + s + 1, all = (double)total * p->mcsweeps;
                    double rate = done / (t - t_start);
                    fprintf(stderr, "\r  iteration %ld/%ld  sweep %ld/%ld  %.0f sweeps/s  ETA %.0f s   ", it + 1,
                            total, s + 1, p->mcsweeps, rate, (all - done) / rate);
                }
            }
        }
        if (progress) fputs("\r\033[K", stderr);
        if (ts_center(&v) != 0) {
            status = TS_EXIT_INTERNAL;
            break;
        }
        if (p->constvol == 0) v.V0 = v.volume;
        if (p->constarea == 0) v.A0 = v.total_area;
        double wall = now_seconds() - t0;
        if (it >= p->inititer) {
            long k = it - p->inititer;
            char name[64];
            snprintf(name, sizeof name, "timestep_%06ld.vtu", k);
            char *path = join(cli->dir, name);
            if (!path || ts_vtu_write(path, &v, tape->text, p->seed, it, stderr) != 0) status = TS_EXIT_IO;
            free(path);
            if (status) break;
            if (files_add(&files, name, k) != 0) {
                status = TS_EXIT_INTERNAL;
                break;
            }
            if (ts_pvd_write(pvd_path, (const char *const *)files.names, files.steps, files.n, stderr) != 0) {
                status = TS_EXIT_IO;
                break;
            }
            ts_stats_extra x = {.start = start, .wall_seconds = wall};
            if (ts_stats_row(&stats, &v, it, (long)time(NULL), &x, stderr) != 0) {
                status = TS_EXIT_IO;
                break;
            }
        }
        if (!quiet) {
            uint64_t va = v.count.vertex_attempts - start.vertex_attempts;
            uint64_t vacc = v.count.vertex_result[TS_MOVE_ACCEPTED] - start.vertex_result[TS_MOVE_ACCEPTED];
            uint64_t fa = v.count.flip_attempts - start.flip_attempts;
            uint64_t facc = v.count.flip_result[TS_MOVE_ACCEPTED] - start.flip_result[TS_MOVE_ACCEPTED];
            ts_energy e;
            ts_energy_sum(&v, &e);
            stamp(stdout);
            printf("Done %ld of %ld iterations (%ld sweeps each): V = %.4f A = %.4f E = %.6g, acceptance %.3f "
                   "(vertex) %.4f (flip), %.0f sweeps/s\n",
                   it + 1, total, p->mcsweeps, v.volume, v.total_area, e.total, va ? (double)vacc / va : 0.0,
                   fa ? (double)facc / fa : 0.0, p->mcsweeps / (wall > 0 ? wall : 1e-9));
            fflush(stdout);
        }
    }
    if (ts_stats_close(&stats, stderr) != 0 && status == TS_EXIT_OK) status = TS_EXIT_IO;
    files_free(&files);
    free(pvd_path);
    free(stats_path);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    return status;
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    ts_cli cli;
    int rc = ts_cli_parse(argc, argv, &cli, stderr);
    if (rc) return rc;
    if (cli.help) {
        ts_cli_usage(stdout);
        return TS_EXIT_OK;
    }
    if (cli.version) {
        printf("trisurf %s (%s)\n", TS_VERSION, TS_GIT_REVISION);
        return TS_EXIT_OK;
    }
    if (cli.restore_vtk) {
        fputs("trisurf: error: --restore-from-vtk is not available in this version\n", stderr);
        return TS_EXIT_INPUT;
    }
    ts_tape tape;
    rc = ts_tape_load(cli.tape, cli.overrides, &tape, stderr);
    if (rc == 1) return TS_EXIT_IO;
    if (rc != 0) return TS_EXIT_INPUT;
    rc = run(&cli, &tape);
    ts_tape_clear(&tape);
    return rc;
}
