/* SPDX-License-Identifier: GPL-3.0-or-later
 * main: wires the tape, the core and the writers together; owns the console and the exit codes. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <trisurf/trisurf.h>

#include "analyze.h"
#include "campaign.h"
#include "cli.h"
#include "energy.h"
#include "fsutil.h"
#include "population.h"
#include "plot.h"
#include "pvd.h"
#include "restart.h"
#include "restore_vtu.h"
#include "resume.h"
#include "rng.h"
#include "stats.h"
#include "ulm2.h"
#include "sweep.h"
#include "tape.h"
#include "target.h"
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

static int is_output_name(const char *name, const ts_cli *c)
{
    size_t n = strlen(name);
    if (strcmp(name, c->pvd) == 0 || strcmp(name, "statistics.csv") == 0 || strcmp(name, "ulm2.csv") == 0) return 1;
    /* dump.bin and dump.bin.prev; not dump.bin.tmp, the partial write of a run killed before its
     * first restart file was complete (the next write replaces it) */
    size_t d = strlen(c->dump);
    if (strncmp(name, c->dump, d) == 0 && (name[d] == '\0' || strcmp(name + d, ".prev") == 0)) return 1;
    if (strcmp(name, "ulm2.csv") == 0) return 1;
    return strncmp(name, "timestep_", 9) == 0 && n > 4 && strcmp(name + n - 4, ".vtu") == 0;
}

/* A flat substrate farther below the starting vesicle than the adhesion range: nothing adheres until
 * the vesicle happens to reach it (it has no weight). Typically a tape written for a larger nshell
 * run with -c nshell=... (examples/README.md). A note, not an error: it may be intended. */
static void note_far_substrate(const ts_vesicle *v, const char *tape_path, FILE *err)
{
    const ts_params *p = &v->p;
    if (!p->adhesion_on || (p->adhesion_model != TS_ADH_STEP && p->adhesion_model != TS_ADH_PARABOLIC)) return;
    double zmin = v->m.x[0][2];
    for (int32_t i = 1; i < v->m.nv; i++)
        if (v->m.x[i][2] < zmin) zmin = v->m.x[i][2];
    const double gap = zmin - p->z_adhesion;
    if (gap > p->adhesion_cutoff)
        fprintf(err,
                "%s: note: z_adhesion = %g is %.3g below the lowest vertex of the starting vesicle "
                "(z = %.4g), beyond adhesion_cutoff = %g: nothing adheres until the vesicle reaches the "
                "substrate; for this nshell a z_adhesion just below %.4g starts it in contact\n",
                tape_path, p->z_adhesion, gap, zmin, p->adhesion_cutoff, zmin);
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

/* Move the outputs of an earlier run into DIR/previous-N, N one above the largest N already there (so
 * the folders keep the order of the runs); refused, with nothing moved, if N would exceed
 * TS_MAX_PREVIOUS. */
#define TS_MAX_PREVIOUS 999999
static int move_outputs_aside(const ts_cli *c, FILE *err)
{
    char sub[64];
    long largest = 0;
    DIR *scan = opendir(c->dir);
    if (!scan) {
        fprintf(err, "trisurf: error: cannot read folder %s: %s\n", c->dir, strerror(errno));
        return TS_EXIT_IO;
    }
    struct dirent *se;
    while ((se = readdir(scan))) {
        if (strncmp(se->d_name, "previous-", 9) != 0) continue;
        const char *digits = se->d_name + 9;
        char *end;
        errno = 0;
        long n = strtol(digits, &end, 10);
        if (end == digits || *end || *digits == '-' || *digits == '+') continue;
        if (errno == ERANGE || n > TS_MAX_PREVIOUS) n = TS_MAX_PREVIOUS;
        if (n > largest) largest = n;
    }
    closedir(scan);
    if (largest >= TS_MAX_PREVIOUS) {
        fprintf(err,
                "trisurf: error: cannot move the earlier outputs aside: %s/previous-%d exists, the last "
                "number allowed; move or remove previous-N folders first (nothing was moved)\n",
                c->dir, TS_MAX_PREVIOUS);
        return TS_EXIT_STATE;
    }
    snprintf(sub, sizeof sub, "previous-%ld", largest + 1);
    char *target = join(c->dir, sub);
    if (!target) return TS_EXIT_INTERNAL;
    if (mkdir(target, 0755) != 0) {
        fprintf(err, "trisurf: error: cannot create %s: %s (nothing was moved)\n", target, strerror(errno));
        free(target);
        return errno == EEXIST ? TS_EXIT_STATE : TS_EXIT_IO;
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

/* Set by the signal handler, read after every sweep: the one mutable global, as a signal handler
 * can reach nothing else. */
static volatile sig_atomic_t stop_signal;

static void on_signal(int sig) { stop_signal = sig; }

static void install_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART; /* the run polls stop_signal; file writes in progress just continue */
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGUSR1, &sa, NULL);
}

/* One run per folder: an fcntl write lock on DIR/.lock, held until the process ends. */
static int lock_dir(const char *dir, int *fd_out)
{
    char *path = join(dir, ".lock");
    if (!path) return TS_EXIT_INTERNAL;
    int fd = open(path, O_RDWR | O_CREAT, 0644);
    if (fd < 0) {
        fprintf(stderr, "trisurf: error: cannot create %s: %s\n", path, strerror(errno));
        free(path);
        return TS_EXIT_IO;
    }
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    if (fcntl(fd, F_SETLK, &fl) != 0) {
        fprintf(stderr, "trisurf: error: another trisurf is running in %s (it holds %s)\n", dir, path);
        close(fd);
        free(path);
        return TS_EXIT_LOCKED;
    }
    char pid[32];
    int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
    if (ftruncate(fd, 0) != 0 || write(fd, pid, (size_t)n) != n) { /* the lock matters, the text is a courtesy */
    }
    free(path);
    *fd_out = fd;
    return 0;
}

static int checkpoint_write(const char *path, const ts_vesicle *v, const ts_rng *rng, ts_restart_meta *meta,
                            long next_iteration, long next_sweep, const ts_counters *start)
{
    meta->next_iteration = next_iteration;
    meta->next_sweep = next_sweep;
    meta->iteration_start = *start;
    return ts_restart_write(path, v, rng, meta, stderr) == 0 ? 0 : TS_EXIT_IO;
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Carry the changes between the run's tape (old) and the current tape (np) into the vesicle: run
 * control always; if a physical parameter changed, the new values, with the per-vertex values of every
 * species whose parameters changed set again (FIX D17: the reference ignored such edits). What the
 * stored state fixes (mesh size, species counts, seed) is kept. Returns 1 if the caches must be
 * refreshed. */
static int apply_tape(ts_vesicle *v, const ts_params *old_tape, const ts_params *np)
{
    ts_params o = *old_tape, q = *np;
    if (o.nspecies == 0) ts_params_legacy_species(&o);
    if (q.nspecies == 0) ts_params_legacy_species(&q);
    v->p.mcsweeps = q.mcsweeps;
    v->p.iterations = q.iterations;
    v->p.quiet = q.quiet;
    ts_params a = o, b = q;
    a.mcsweeps = b.mcsweeps = 0;
    a.iterations = b.iterations = 0;
    a.quiet = b.quiet = false;
    a.seed = b.seed = 0;
    if (memcmp(&a, &b, sizeof a) == 0) return 0;
    ts_params cur = v->p;
    q.nshell = cur.nshell;
    q.seed = cur.seed;
    q.nspecies = cur.nspecies;
    memcpy(q.species_count, cur.species_count, sizeof q.species_count);
    for (int s = 0; s < TS_MAX_SPECIES; s++) {
        bool changed = s < o.nspecies && s < q.nspecies && memcmp(&o.species[s], &q.species[s], sizeof q.species[s]) != 0;
        if (!changed) q.species[s] = cur.species[s];
    }
    v->p = q;
    for (int s = 0; s < q.nspecies; s++) {
        if (memcmp(&cur.species[s], &q.species[s], sizeof q.species[s]) == 0) continue;
        for (int32_t i = 0; i < v->m.nv; i++)
            if (v->species[i] == s) ts_vesicle_set_species(v, i, s);
    }
    return 1;
}

/* Is the tape one of the files the run writes in DIR? (It would be overwritten or truncated.) */
static int check_tape_not_output(const ts_cli *cli, const char *tape_path)
{
    struct stat ts;
    if (stat(tape_path, &ts) != 0 || !S_ISREG(ts.st_mode)) return 0;
    DIR *d = opendir(cli->dir);
    if (!d) return 0;
    struct dirent *e;
    int rc = 0;
    while (!rc && (e = readdir(d))) {
        if (!ts_cli_writes(cli, e->d_name)) continue;
        char *path = join(cli->dir, e->d_name);
        struct stat st;
        if (path && stat(path, &st) == 0 && st.st_dev == ts.st_dev && st.st_ino == ts.st_ino) {
            fprintf(stderr, "trisurf: error: the tape %s is %s, a file the run writes; copy the tape elsewhere "
                            "or choose other output names\n", tape_path, path);
            rc = TS_EXIT_INPUT;
        }
        free(path);
    }
    closedir(d);
    return rc;
}

/* The state a run starts or continues from must make sense: every energy term finite, no vertex
 * through the substrate (a fresh vesicle: the substrate is given by the tape), bending moduli not
 * negative and properties within TS_PARAM_MAX (a restored snapshot). */
static int check_state(const ts_vesicle *v, const char *what_file, const char *what, bool fresh)
{
    for (int32_t i = 0; i < v->m.nv; i++) {
        const ts_vrec *r = &v->vr[i];
        if (!(r->kappa >= 0) || r->kappa > TS_PARAM_MAX) {
            fprintf(stderr, "%s: error: %s has a bending modulus %g at vertex %d (allowed: 0 <= kappa <= %g)\n",
                    what_file, what, r->kappa, (int)i, TS_PARAM_MAX);
            return TS_EXIT_STATE;
        }
        const double props[5] = {r->c0, v->w[i], v->f[i], v->kappa2[i], v->adw[i]};
        static const char *const names[5] = {"c0", "w", "F", "kappa2", "adhesion strength"};
        for (int k = 0; k < 5; k++)
            if (!isfinite(props[k]) || fabs(props[k]) > TS_PARAM_MAX) {
                fprintf(stderr, "%s: error: %s has %s = %g at vertex %d (allowed: |x| <= %g)\n", what_file, what,
                        names[k], props[k], (int)i, TS_PARAM_MAX);
                return TS_EXIT_STATE;
            }
    }
    if (fresh && v->p.adhesion_on) {
        for (int32_t i = 0; i < v->m.nv; i++)
            if (ts_energy_below_floor(v, v->m.x[i])) {
                fprintf(stderr,
                        "%s: error: the substrate (type_of_adhesion_model = %d, z_adhesion = %g) is above or "
                        "through %s: vertex %d at z = %.6g is below it; move the substrate below the vesicle\n",
                        what_file, v->p.adhesion_model, v->p.z_adhesion, what, (int)i, v->m.x[i][2]);
                return TS_EXIT_INPUT;
            }
    }
    ts_energy e;
    ts_energy_sum(v, &e);
    const double terms[5] = {e.bending, e.binding, e.adhesion, e.pressure, e.stretching};
    static const char *const tnames[5] = {"bending", "binding", "adhesion", "pressure", "stretching"};
    for (int k = 0; k < 5; k++)
        if (!isfinite(terms[k])) {
            fprintf(stderr,
                    "%s: error: the %s energy of %s is not finite (%g): a parameter is too large for the "
                    "energy to be computed; nothing was run\n",
                    what_file, tnames[k], what, terms[k]);
            return fresh ? TS_EXIT_INPUT : TS_EXIT_STATE;
        }
    return 0;
}

static int run(const ts_cli *cli, ts_tape *tape)
{
    ts_params *p = &tape->p;
    const bool quiet = p->quiet;
    if (ts_mkdir_p(cli->dir) != 0) {
        fprintf(stderr, "trisurf: error: cannot create output folder %s: %s\n", cli->dir, strerror(errno));
        return TS_EXIT_IO;
    }
    int status = check_tape_not_output(cli, tape->path); /* before the lock, which truncates .lock */
    if (status) return status;
    int lock_fd = -1;
    status = lock_dir(cli->dir, &lock_fd);
    if (status) return status;
    /* From here on a stop signal is a request to checkpoint: it is honoured at the first sweep (a signal
     * that arrives while the state is still being built or restored used to kill the process, exit 143). */
    install_signals();

    char *pvd_path = join(cli->dir, cli->pvd);
    char *stats_path = join(cli->dir, "statistics.csv");
    char *dump_path = join(cli->dir, cli->dump);
    ts_rng *rng = ts_rng_create(1);
    ts_vesicle v;
    memset(&v, 0, sizeof v);
    ts_restart_meta meta;
    memset(&meta, 0, sizeof meta);
    ts_stats stats = {0};
    ts_ulm2 ulm2 = {0};     /* the shape spectrum (spherical_harmonics_coefficients > 0) */
    ts_shmodes shm = {0};
    bool continuing = false, have_vesicle = false;
    if (!pvd_path || !stats_path || !dump_path || !rng) {
        status = TS_EXIT_INTERNAL;
        goto out;
    }

    char *prev_path = join(cli->dir, cli->dump);
    if (prev_path) {
        char *pp = realloc(prev_path, strlen(prev_path) + 6);
        if (pp) strcat(pp, ".prev");
        prev_path = pp;
    }
    if (!prev_path) {
        status = TS_EXIT_INTERNAL;
        goto out;
    }
    const bool have_dump = file_exists(dump_path), have_prev = file_exists(prev_path);
    if (!cli->force_from_tape && (have_dump || have_prev)) {
        /* continue the run of this folder (also when the command names a snapshot: a requeued
         * --restore-from-vtk job continues what its first start began) */
        if (cli->restore_vtk)
            fprintf(stderr,
                    "trisurf: note: %s holds the restart file of a run: continuing it; --restore-from-vtk %s is "
                    "used only to start a run (add --force-from-tape to start again from it)\n",
                    cli->dir, cli->restore_vtk);
        int rc = TS_RESTART_EIO;
        if (have_dump) rc = ts_restart_read(dump_path, &v, rng, &meta, stderr);
        else fprintf(stderr, "trisurf: note: %s is missing\n", dump_path);
        if (rc != TS_RESTART_OK && rc != TS_RESTART_ENOMEM && have_prev) {
            int rc2 = ts_restart_read(prev_path, &v, rng, &meta, stderr);
            if (rc2 == TS_RESTART_OK) {
                fprintf(stderr,
                        "trisurf: note: continuing from the previous restart file %s (iteration %ld, sweep %ld); "
                        "the iterations after it are run again\n",
                        prev_path, meta.next_iteration, meta.next_sweep);
                rc = TS_RESTART_OK;
            }
        }
        if (rc != 0) {
            fprintf(stderr, "trisurf: error: cannot continue the run in %s; use --force-from-tape to start afresh "
                            "(the old outputs are moved to %s/previous-N/)\n", cli->dir, cli->dir);
            status = rc == TS_RESTART_EIO ? TS_EXIT_IO : rc == TS_RESTART_ENOMEM ? TS_EXIT_INTERNAL : TS_EXIT_STATE;
            free(prev_path);
            goto out;
        }
        free(prev_path);
        have_vesicle = true;
        /* compare the tape the run was started with (stored in the restart file) with this one */
        ts_tape old_tape;
        /* its notes were printed when the run began: quiet unless it fails */
        const char *old_text = meta.tape_text ? meta.tape_text : "";
        if (ts_tape_load_text("restart file tape", old_text, NULL, &old_tape, NULL) != 0 &&
            ts_tape_load_text("restart file tape", old_text, NULL, &old_tape, stderr) != 0) {
            fprintf(stderr, "trisurf: error: the tape stored in %s cannot be read\n", dump_path);
            status = TS_EXIT_STATE;
            goto out;
        }
        ts_params op = old_tape.p, np = *p;
        op.seed = meta.seed;
        if (op.nspecies == 0) ts_params_legacy_species(&op);
        if (np.nspecies == 0) ts_params_legacy_species(&np);
        int bad = ts_resume_check(&op, &np, tape->path, stderr);
        int changed = bad ? 0 : apply_tape(&v, &old_tape.p, p);
        ts_pvd_legacy_times(meta.frame_name, meta.frame_step, meta.nframes, meta.inititer, old_tape.p.mcsweeps);
        ts_tape_clear(&old_tape);
        if (bad) {
            fprintf(stderr, "trisurf: error: the tape does not fit the run in %s (see docs/restart.md); "
                            "use --force-from-tape to start afresh\n", cli->dir);
            status = TS_EXIT_STATE;
            goto out;
        }
        if (changed && ts_vesicle_refresh(&v) != 0) {
            status = TS_EXIT_INTERNAL;
            goto out;
        }
        p->seed = meta.seed;
        long total = v.p.inititer + v.p.iterations;
        if (meta.next_iteration >= total) {
            if (!quiet) printf("trisurf: the run in %s has already completed its %ld iterations\n", cli->dir, total);
            status = TS_EXIT_OK;
            goto out;
        }
        if ((status = check_state(&v, tape->path, "the continued state", false)) != 0) goto out;
        if (ts_resume_trim_statistics(stats_path, meta.next_iteration, stderr) != 0) {
            status = TS_EXIT_IO;
            goto out;
        }
        continuing = true;
    } else {
        free(prev_path);
        if (!cli->force_from_tape && !cli->restore_vtk && has_outputs(cli)) {
            fprintf(stderr,
                    "trisurf: error: %s holds outputs of a run (%s, statistics.csv or timestep_*.vtu) but no "
                    "restart file %s;\n  use --force-from-tape to start afresh (the old outputs are moved to "
                    "%s/previous-N/)\n",
                    cli->dir, cli->pvd, cli->dump, cli->dir);
            status = TS_EXIT_STATE;
            goto out;
        }
        if (p->seed == 0) p->seed = clock_seed();
        ts_rng_destroy(rng);
        rng = ts_rng_create(p->seed);
        if (!rng) {
            status = TS_EXIT_INTERNAL;
            goto out;
        }
        int rc;
        /* the state first, the old outputs aside after: a snapshot of DIR itself can be restored */
        if (cli->restore_vtk) {
            long vit = -1;
            rc = ts_restore_vtu(cli->restore_vtk, p, &v, &vit, stderr);
            if (rc != 0) {
                status = rc == TS_RESTORE_EIO ? TS_EXIT_IO : rc == TS_RESTORE_ENOMEM ? TS_EXIT_INTERNAL : TS_EXIT_STATE;
                goto out;
            }
        } else {
            rc = ts_vesicle_create(&v, p, rng);
            if (rc != 0) {
                fprintf(stderr, "trisurf: error: cannot create the vesicle (%s)\n",
                        rc == -1 ? "out of memory" : "bad parameters");
                status = rc == -1 ? TS_EXIT_INTERNAL : TS_EXIT_INPUT;
                goto out;
            }
        }
        have_vesicle = true;
        /* a restored snapshot was centred when it was written: centring again would only move bits */
        if (!cli->restore_vtk && ts_center(&v) != 0) {
            status = TS_EXIT_INTERNAL;
            goto out;
        }
        if (!cli->restore_vtk || v.V0 <= 0) ts_vesicle_set_targets(&v);
        if ((status = check_state(&v, cli->restore_vtk ? cli->restore_vtk : tape->path,
                                  cli->restore_vtk ? "the restored state" : "the starting vesicle",
                                  !cli->restore_vtk)) != 0)
            goto out;
        note_far_substrate(&v, tape->path, stderr);
        if (has_outputs(cli) && (status = move_outputs_aside(cli, stderr)) != 0) goto out;
        meta.seed = p->seed;
        meta.inititer = p->inititer;
        meta.next_iteration = 0;
        meta.next_sweep = 0;
        meta.iteration_start = v.count;
    }

    if (!quiet) {
        stamp(stdout);
        printf("trisurf %s (%s), move kernels %s\n", TS_VERSION, TS_GIT_REVISION, ts_target_kernels());
        stamp(stdout);
        if (continuing)
            printf("continuing the run in %s at iteration %ld, sweep %ld\n", cli->dir, meta.next_iteration,
                   meta.next_sweep);
        else if (cli->restore_vtk)
            printf("state restored from %s\n", cli->restore_vtk);
        else
            printf("new vesicle from the tape\n");
        stamp(stdout);
        printf("tape %s: N = %d vertices, %d bonds, %d triangles; %ld + %ld iterations of %ld sweeps\n",
               tape->path, v.m.nv, v.m.nb, v.m.nt, v.p.inititer, v.p.iterations, v.p.mcsweeps);
        stamp(stdout);
        printf("simulation seed %llu\n", (unsigned long long)meta.seed);
        stamp(stdout);
        printf("V0 = %.6f, A0 = %.6f\n", v.V0, v.A0);
        fflush(stdout);
    }
    free(meta.tape_text);
    meta.tape_text = strdup(tape->text ? tape->text : "");
    if (!meta.tape_text) {
        status = TS_EXIT_INTERNAL;
        goto out;
    }

    /* A fresh run writes its restart file at once and before any other output, so that a kill at any
     * moment leaves either nothing or a state to continue from (never outputs without dump.bin). */
    if (!continuing && (status = checkpoint_write(dump_path, &v, rng, &meta, 0, 0, &v.count)) != 0) goto out;
    if (v.p.iterations > 0 && ts_stats_open(&stats, stats_path, &v.p, continuing, stderr) != 0) {
        status = TS_EXIT_IO;
        goto out;
    }
    /* spherical_harmonics_coefficients = L > 0: ulm2.csv, l = 0..L-1, workspace allocated once here */
    if (v.p.iterations > 0 && v.p.spherical_harmonics_coefficients > 0) {
        const int lmax = v.p.spherical_harmonics_coefficients - 1;
        char *path = join(cli->dir, "ulm2.csv");
        int rc = !path || ts_shmodes_init(&shm, lmax, v.m.nv) != 0 ? -1 : 0;
        if (rc == 0 && continuing) rc = ts_resume_trim_statistics(path, meta.next_iteration, stderr);
        if (rc == 0) rc = ts_ulm2_open(&ulm2, path, lmax, continuing, stderr);
        free(path);
        if (rc != 0) {
            status = rc < 0 ? TS_EXIT_INTERNAL : TS_EXIT_IO;
            goto out;
        }
    }

    const bool progress = !quiet && isatty(STDERR_FILENO);
    const long total = v.p.inititer + v.p.iterations;
    const double t_start = now_seconds();
    long first_sweep = meta.next_sweep;
    for (long it = meta.next_iteration; it < total && status == TS_EXIT_OK; it++) {
        if (first_sweep == 0) {
            /* mid-run conversions scheduled for this iteration (tape `convert` sections) */
            for (int q = 0; q < v.p.nconversions; q++) {
                const ts_conversion *cv = &v.p.conversion[q];
                if (cv->at_iteration != it) continue;
                int32_t k = ts_population_convert(&v, cv->from, cv->to, cv->fraction, rng);
                if (k < 0) {
                    status = TS_EXIT_INTERNAL;
                    goto out;
                }
                if (!quiet) {
                    stamp(stdout);
                    printf("iteration %ld: converted %d vertices of species '%s' into '%s' (fraction %g)\n", it, k,
                           v.p.species[cv->from].name, v.p.species[cv->to].name, cv->fraction);
                }
            }
        }
        ts_counters start = first_sweep > 0 ? meta.iteration_start : v.count;
        double t0 = now_seconds(), last = t0;
        for (long s = first_sweep; s < v.p.mcsweeps; s++) {
            ts_sweep(&v, rng);
            meta.sweeps_done++;
            if (stop_signal) {
                if (progress) fputs("\r\033[K", stderr);
                status = checkpoint_write(dump_path, &v, rng, &meta, it, s + 1, &start);
                if (status == 0) {
                    fprintf(stderr, "trisurf: stopped by signal %d at iteration %ld, sweep %ld; restart file %s written\n",
                            (int)stop_signal, it, s + 1, dump_path);
                    status = TS_EXIT_INTERRUPTED;
                }
                goto out;
            }
            if (progress) {
                double t = now_seconds();
                if (t - last > 0.5) {
                    last = t;
                    double done = (double)(it - meta.next_iteration) * v.p.mcsweeps + (double)(s + 1 - meta.next_sweep);
                    double all = (double)(total - meta.next_iteration) * v.p.mcsweeps - (double)meta.next_sweep;
                    double rate = done / (t - t_start);
                    fprintf(stderr, "\r  iteration %ld/%ld  sweep %ld/%ld  %.0f sweeps/s  ETA %.0f s   ", it + 1,
                            total, s + 1, v.p.mcsweeps, rate, (all - done) / rate);
                }
            }
        }
        first_sweep = 0;
        if (progress) fputs("\r\033[K", stderr);
        if (ts_center(&v) != 0) {
            status = TS_EXIT_INTERNAL;
            break;
        }
        if (v.p.constvol == 0) v.V0 = v.volume;
        if (v.p.constarea == 0) v.A0 = v.total_area;
        double wall = now_seconds() - t0;
        if (it >= v.p.inititer) {
            long k = it - v.p.inititer;
            char name[64];
            snprintf(name, sizeof name, "timestep_%06ld.vtu", k);
            char *path = join(cli->dir, name);
            const long sweeps = (long)meta.sweeps_done; /* the snapshot's time (docs/output.md) */
            if (!path || ts_vtu_write_at(path, &v, tape->text, meta.seed, it, sweeps, stderr) != 0) status = TS_EXIT_IO;
            free(path);
            if (status) break;
            /* frames of iterations that are being run again are replaced, so the PVD lists this history */
            while (meta.nframes > 0 && meta.frame_step[meta.nframes - 1] >= sweeps) {
                meta.nframes--;
                free(meta.frame_name[meta.nframes]);
            }
            if (ts_restart_meta_add_frame(&meta, name, sweeps) != 0) {
                status = TS_EXIT_INTERNAL;
                break;
            }
            if (ts_pvd_write(pvd_path, (const char *const *)meta.frame_name, meta.frame_step, (int)meta.nframes,
                             stderr) != 0) {
                status = TS_EXIT_IO;
                break;
            }
            ts_stats_extra x = {.start = start, .wall_seconds = wall};
            if (ts_stats_row(&stats, &v, it, (long)time(NULL), &x, stderr) != 0) {
                status = TS_EXIT_IO;
                break;
            }
            if (ulm2.fp && ((void)ts_shmodes_compute(&shm, &v), ts_ulm2_row(&ulm2, k, it, &shm, stderr) != 0)) {
                status = TS_EXIT_IO;
                break;
            }
        }
        if ((status = checkpoint_write(dump_path, &v, rng, &meta, it + 1, 0, &v.count)) != 0) break;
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
                   it + 1, total, v.p.mcsweeps, v.volume, v.total_area, e.total, va ? (double)vacc / va : 0.0,
                   fa ? (double)facc / fa : 0.0, v.p.mcsweeps / (wall > 0 ? wall : 1e-9));
            fflush(stdout);
        }
    }
out:
    if (ts_stats_close(&stats, stderr) != 0 && status == TS_EXIT_OK) status = TS_EXIT_IO;
    if (ts_ulm2_close(&ulm2, stderr) != 0 && status == TS_EXIT_OK) status = TS_EXIT_IO;
    ts_shmodes_free(&shm);
    ts_restart_meta_clear(&meta);
    free(pvd_path);
    free(stats_path);
    free(dump_path);
    if (have_vesicle) ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    if (lock_fd >= 0) close(lock_fd);
    return status;
}

/* An input named on the command line must be a file (or a pipe), not a folder or a device, and not
 * larger than limit bytes. 0 if it may be read (a missing file: the reader says so), else the exit code
 * after a message. */
static int check_input(const char *path, const char *what, long limit)
{
    struct stat st;
    if (stat(path, &st) != 0) return 0;
    if (S_ISDIR(st.st_mode)) {
        fprintf(stderr, "%s: error: the %s is a folder, not a file\n", path, what);
        return TS_EXIT_INPUT;
    }
    if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode)) {
        fprintf(stderr, "%s: error: the %s is not a regular file or a pipe (a device or a socket?); refused\n", path,
                what);
        return TS_EXIT_INPUT;
    }
    if (S_ISREG(st.st_mode) && st.st_size > limit) {
        fprintf(stderr, "%s: error: the %s is %lld bytes, more than the limit of %ld bytes; refused\n", path, what,
                (long long)st.st_size, limit);
        return TS_EXIT_INPUT;
    }
    return 0;
}

/* The tape into memory, read once (a pipe works), at most TS_TAPE_MAX_BYTES. 0, or an exit code after a
 * message. */
static int read_tape_text(const char *path, char **out)
{
    *out = NULL;
    int rc = check_input(path, "tape", TS_TAPE_MAX_BYTES);
    if (rc) return rc;
    rc = ts_tape_read_file(path, (size_t)TS_TAPE_MAX_BYTES, out, stderr);
    return rc == TS_TAPE_OK ? 0 : rc == TS_TAPE_IO_ERROR ? TS_EXIT_IO : rc == TS_TAPE_NO_MEMORY ? TS_EXIT_INTERNAL
                                                                                                : TS_EXIT_INPUT;
}

/* Does the tape text hold anything but blanks and comments (#, // and C comments, libconfuse's)? */
static int tape_has_content(const char *s)
{
    while (*s) {
        if (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r') s++;
        else if (*s == '#' || (s[0] == '/' && s[1] == '/')) s += strcspn(s, "\n");
        else if (s[0] == '/' && s[1] == '*') {
            const char *e = strstr(s + 2, "*/");
            s = e ? e + 2 : s + strlen(s);
        } else
            return 1;
    }
    return 0;
}

/* Load the tape (its diagnostics are printed once each, tape_diag.c), after the checks of issue 19:
 * an empty tape is refused; then the global physical values must be usable. */
static int load_tape(const ts_cli *cli, ts_tape *tape)
{
    memset(tape, 0, sizeof *tape);
    char *text = NULL;
    int rc = read_tape_text(cli->tape, &text);
    if (rc) return rc;
    if (!tape_has_content(text) && !(cli->overrides && *cli->overrides)) {
        fprintf(stderr,
                "%s: error: the tape is empty or holds only comments; trisurf does not start a run of the "
                "defaults (nshell = 10, 20000000 sweeps: docs/tape.md) without a key set; write the keys "
                "to use, e.g. a copy of tapes/default.tape\n",
                cli->tape);
        free(text);
        return TS_EXIT_INPUT;
    }
    rc = ts_tape_load_text(cli->tape, text, cli->overrides, tape, stderr);
    free(text);
    if (rc) return rc == TS_TAPE_IO_ERROR ? TS_EXIT_IO : TS_EXIT_INPUT;
    const char *bad = ts_params_check_globals(&tape->p);
    if (bad) {
        fprintf(stderr, "%s: error: %s is not usable: not finite, beyond +-%g (energies overflow), or outside "
                        "its range in docs/tape.md\n", cli->tape, bad, TS_PARAM_MAX);
        ts_tape_clear(tape);
        return TS_EXIT_INPUT;
    }
    return 0;
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    if (argc > 1 && strcmp(argv[1], "sweep") == 0) return ts_sweep_main(argc - 1, argv + 1);
    if (argc > 1 && strcmp(argv[1], "collect") == 0) return ts_collect_main(argc - 1, argv + 1);
    if (argc > 1 && strcmp(argv[1], "analyze") == 0) return ts_analyze_main(argc - 1, argv + 1);
    if (argc > 1 && strcmp(argv[1], "plot") == 0) return ts_plot_main(argc - 1, argv + 1);
    ts_cli cli;
    memset(&cli, 0, sizeof cli);
    int rc = ts_cli_parse(argc, argv, &cli, stderr);
    if (rc || cli.help || cli.version) {
        if (!rc && cli.help) ts_cli_usage(stdout);
        else if (!rc) printf("trisurf %s\nmove kernels: %s\n", ts_version_string(), ts_target_kernels());
        ts_cli_free(&cli);
        return rc;
    }
    ts_tape tape;
    rc = load_tape(&cli, &tape);
    if (rc == 0 && cli.restore_vtk) rc = check_input(cli.restore_vtk, "snapshot", TS_VTU_MAX_BYTES);
    if (rc == 0) rc = run(&cli, &tape);
    ts_tape_clear(&tape);
    ts_cli_free(&cli);
    return rc;
}
