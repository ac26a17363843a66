/* SPDX-License-Identifier: GPL-3.0-or-later
 * ts_bench: Monte Carlo sweep throughput of the core on fixed scenarios (issue 5, docs/performance.md).
 *
 * Each case (scenario x nshell) starts from the bipyramid with a fixed seed, runs warm-up sweeps, then
 * `reps` timed repetitions of `sweeps` sweeps each on the same trajectory, and prints one CSV row:
 * sweeps/s (median, min, max over the repetitions), ns per vertex per sweep (from the median), vertex
 * and flip acceptance and rejection fractions by cause over all timed sweeps, peak RSS, compiler, flags,
 * git revision and the version of the move kernels that ran (target.h). By default every case runs in
 * a forked child so that peak_rss_kb is the case's own.
 * This is a measurement, not a test: nothing here asserts a time. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "moves.h"
#include "params.h"
#include "rng.h"
#include "sweep.h"
#include "target.h"
#include "ts_version.h"
#include "vesicle.h"
#include "vtu.h"

#ifndef TS_BENCH_FLAGS
#define TS_BENCH_FLAGS "unknown"
#endif
#ifndef TS_BENCH_BUILD_TYPE
#define TS_BENCH_BUILD_TYPE "unknown"
#endif

#define MAX_REPS 64
#define TS_STR_(x) #x
#define TS_STR(x) TS_STR_(x)
#define LOOK_AHEAD_AB 2

#if defined(__clang__)
#define COMPILER "clang " __clang_version__
#elif defined(__GNUC__)
#define COMPILER "gcc " __VERSION__
#else
#define COMPILER __VERSION__
#endif

typedef struct scenario {
    const char *name;
    void (*setup)(ts_params *p, int32_t nv);
} scenario;

/* Common to all scenarios: kappa 20, reference defaults otherwise (dmax 1.7, stepsize 0.15). */
static int32_t frac(int32_t nv, double rho) { return (int32_t)lround(rho * nv); }

static void s_passive(ts_params *p, int32_t nv)
{
    (void)nv;
    p->ncmc = 0;
}

static void s_active(ts_params *p, int32_t nv)
{
    p->ncmc = frac(nv, 0.10);
    p->c0 = 1.0;
    p->w = 1.0;
    p->f = 1.0;
    p->force_model = TS_FORCE_NORMAL;
}

static void s_vicsek(ts_params *p, int32_t nv)
{
    p->ncmc = frac(nv, 0.20);
    p->c0 = 1.0;
    p->w = 1.0;
    p->f = 1.0;
    p->force_model = TS_FORCE_VICSEK;
    p->vicsek_strength = 0.5;
    p->vicsek_radius = 30.0;
}

/* Active CMC (as "active") on a flat step-potential substrate just below the bottom apex. */
static void s_adhesion(ts_params *p, int32_t nv)
{
    s_active(p, nv);
    const double a = TS_BIPYRAMID_EDGE, pi = 3.14159265358979323846;
    const double xl0 = a / (2.0 * sin(pi / 5.0)), z0 = sqrt(a * a - xl0 * xl0);
    p->adhesion_on = true;
    p->adhesion_model = TS_ADH_STEP;
    p->adhesion_strength = 0.25;
    p->adhesion_cutoff = 1.0;
    p->z_adhesion = -p->nshell * z0 - 0.1;
}

/* ---- "A tape pays only for the physics it switches on" (issue 6): the `features` group -------- */

/* Every optional term configured with non-default values but switched off, as a tape that keeps a
 * feature's keys and sets its switch to 0: pressure, stretching, area and volume constraints,
 * adhesion, the Gaussian modulus, obtuse-triangle rejection, force balance, and CMC settings with
 * no CMC. Its cost and its trajectory must be those of `passive`. */
static void s_off_all(ts_params *p, int32_t nv)
{
    s_adhesion(p, nv); /* the substrate of `adhesion` */
    s_vicsek(p, nv);   /* the CMC settings of `vicsek` */
    p->ncmc = 0;       /* but no CMC, and every switch off */
    p->adhesion_on = false;
    p->pressure_on = false;
    p->pressure = 0.5;
    p->stretch_on = false;
    p->xkA0 = 1.0;
    p->constarea = 0;
    p->constvol = 0;
    p->curvature_model = 0;
    p->prevent_obtuse = false;
    p->force_balance_z = false;
}

/* One feature on at a time, on the passive membrane, to show what each one costs. */
static void s_on_pressure(ts_params *p, int32_t nv)
{
    s_passive(p, nv);
    p->pressure_on = true;
    p->pressure = 0.5;
}

static void s_on_stretch(ts_params *p, int32_t nv)
{
    s_passive(p, nv);
    p->stretch_on = true;
    p->xkA0 = 1.0;
}

static void s_on_constarea(ts_params *p, int32_t nv)
{
    s_passive(p, nv);
    p->constarea = 2;
}

static void s_on_obtuse(ts_params *p, int32_t nv)
{
    s_passive(p, nv);
    p->prevent_obtuse = true;
}

/* CMC that bind and curve but exert no force (f = 0): the force code must not run. */
static void s_on_cmc_passive(ts_params *p, int32_t nv)
{
    s_active(p, nv);
    p->f = 0.0;
}

typedef struct scenario_def {
    scenario sc;
    bool feature; /* in the `features` group, run only when asked for */
} scenario_def;

static const scenario_def scenarios[] = {
    {{"passive", s_passive}, false},
    {{"active", s_active}, false},
    {{"vicsek", s_vicsek}, false},
    {{"adhesion", s_adhesion}, false},
    {{"off-all", s_off_all}, true},
    {{"on-pressure", s_on_pressure}, true},
    {{"on-stretch", s_on_stretch}, true},
    {{"on-constarea", s_on_constarea}, true},
    {{"on-obtuse", s_on_obtuse}, true},
    {{"on-cmc-passive", s_on_cmc_passive}, true},
};
#define NSCENARIOS ((int)(sizeof scenarios / sizeof scenarios[0]))

/* Is scenario s selected by --scenario (NULL: the main four; "features": passive and the group;
 * "all": every scenario)? */
static bool selected(const char *want, int s)
{
    if (!want) return !scenarios[s].feature;
    if (!strcmp(want, "all")) return true;
    if (!strcmp(want, "features")) return scenarios[s].feature || !strcmp(scenarios[s].sc.name, "passive");
    return !strcmp(want, scenarios[s].sc.name);
}

static const char *const result_names[TS_REJ_COUNT] = {
    "accepted", "bond_length", "self_avoid", "floor", "topology",
    "valence", "volume", "area", "nonfinite", "metropolis", "obtuse",
};
_Static_assert(TS_REJ_COUNT == 11, "a move outcome was added: name it in result_names");

typedef struct options {
    const char *scenario; /* NULL: all */
    int nshell;           /* 0: all of 10, 20, 30, 100 */
    int reps;
    long sweeps;          /* 0: about 1e6 vertex attempts per repetition */
    long warmup;          /* < 0: default */
    uint64_t seed;
    bool smoke;
    bool fork_cases;
    bool header;
    const char *csv;
    int look_ahead;       /* -1: as ts_vesicle_refresh sets it (by size); 0 or 1: forced; LOOK_AHEAD_AB:
                           * off and on in turn, sweep by sweep */
    bool phases;          /* time the vertex moves and the flips of each sweep apart */
    int pair;             /* > 0: run_pair with this second nshell */
    int vtu;              /* > 0: run_vtu, timing this many snapshot writes */
} options;

/* The clock of the timed loops: by default the CPU time of this thread, so that a shared machine
 * (other processes taking turns on the core) does not count against the program; --wall for the
 * monotonic wall clock. */
static clockid_t bench_clock = CLOCK_THREAD_CPUTIME_ID;

static double now_s(void)
{
    struct timespec t;
    clock_gettime(bench_clock, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The hypervisor's steal time of all the machine's CPUs so far, in seconds (the eighth number of the
 * "cpu" line of /proc/stat, in clock ticks), and the monotonic wall clock; steal < 0 where /proc/stat
 * cannot be read or has no steal field. */
typedef struct {
    double steal, wall;
} steal_mark;

static steal_mark steal_now(void)
{
    steal_mark m = {-1.0, 0.0};
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    m.wall = (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
    FILE *f = fopen("/proc/stat", "r");
    if (!f) return m;
    unsigned long long x[8];
    const long hz = sysconf(_SC_CLK_TCK);
    if (fscanf(f, "cpu %llu %llu %llu %llu %llu %llu %llu %llu", &x[0], &x[1], &x[2], &x[3], &x[4], &x[5], &x[6],
               &x[7]) == 8 &&
        hz > 0)
        m.steal = (double)x[7] / (double)hz;
    fclose(f);
    return m;
}

/* Column steal: the CPU time the hypervisor took from the machine between a and b over the wall time
 * between them (with one benchmark thread on an otherwise idle machine: the share of its core that it
 * did not get); empty if unknown. */
static void print_steal(FILE *out, steal_mark a, steal_mark b)
{
    if (a.steal >= 0 && b.steal >= 0 && b.wall > a.wall)
        fprintf(out, ",%.3f", (b.steal - a.steal) / (b.wall - a.wall));
    else
        fputc(',', out);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sort x[0 .. n) in place (n >= 1) and return its median. */
static double median_sort(double *x, int n)
{
    qsort(x, (size_t)n, sizeof(double), cmp_double);
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

static void print_header(FILE *out)
{
    fprintf(out, "scenario,nshell,N,sweeps_per_rep,reps,sweeps_per_s_median,sweeps_per_s_min,sweeps_per_s_max,"
                 "ns_per_vertex_sweep,vertex_acceptance,flip_acceptance");
    for (int r = 1; r < TS_REJ_COUNT; r++) fprintf(out, ",vertex_rej_%s", result_names[r]);
    for (int r = 1; r < TS_REJ_COUNT; r++) fprintf(out, ",flip_rej_%s", result_names[r]);
    fprintf(out, ",peak_rss_kb,clock,compiler,flags,git_revision,kernels,look_ahead,vertex_ns,flip_ns,"
                 "vertex_ns_off,flip_ns_off,vertex_ns_on,flip_ns_on,on_over_off,steal\n");
}

/* ts_center through ts_vesicle_refresh, then the --look-ahead choice (ab: the timed loop sets it). */
static int center(const options *o, ts_vesicle *v)
{
    if (ts_center(v) != 0) return 1;
    if (o->look_ahead == 0 || o->look_ahead == 1) v->look_ahead = o->look_ahead;
    return 0;
}

/* The sweeps per repetition of a case (--sweeps, or about 1e6 vertex attempts). */
static long case_sweeps(const options *o, int32_t nv)
{
    return o->sweeps > 0 ? o->sweeps : (long)ceil(1e6 / nv);
}

/* A case's vesicle and generator after its warm-up and centring, counters cleared. Returns 0 on
 * success. */
static int prepare_case(const options *o, const scenario *sc, int nshell, ts_vesicle *v, ts_rng **rng)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = nshell;
    p.kappa = 20.0;
    p.quiet = true;
    const int32_t nv = 5 * nshell * nshell + 2;
    sc->setup(&p, nv);
    const long sweeps = case_sweeps(o, nv);
    const long warmup = o->warmup >= 0 ? o->warmup : (sweeps > 100 ? sweeps : 100);
    *rng = ts_rng_create(o->seed);
    if (!*rng || ts_vesicle_create(v, &p, *rng) != 0) {
        fprintf(stderr, "ts_bench: %s nshell %d: cannot create the vesicle\n", sc->name, nshell);
        ts_rng_destroy(*rng);
        return 1;
    }
    if (center(o, v) != 0) return 1;
    for (long s = 0; s < warmup; s++) ts_sweep(v, *rng);
    if (center(o, v) != 0) return 1;
    memset(&v->count, 0, sizeof v->count);
    return 0;
}

/* One sweep as ts_sweep runs it (keep in step), with a clock read between its loops: adds the time
 * of its vertex moves to t[0] and of its flip attempts to t[1]. */
static void timed_sweep(ts_vesicle *v, ts_rng *rng, double t[2])
{
    const double a = now_s();
    ts_move_vertices(v, rng);
    const double b = now_s();
    ts_move_flips(v, 3 * v->m.nv, rng);
    t[0] += b - a;
    t[1] += now_s() - b;
}

/* Run one case and print its row. Returns 0 on success. */
static int run_case(const options *o, const scenario *sc, int nshell, FILE *out)
{
    const int32_t nv = 5 * nshell * nshell + 2;
    const long sweeps = case_sweeps(o, nv);
    const int reps = o->reps;
    ts_rng *rng;
    ts_vesicle v;
    if (prepare_case(o, sc, nshell, &v, &rng) != 0) return 1;
    double rate[MAX_REPS], t_phase[2] = {0, 0};  /* vertex moves, flips */
    double t_ab[2][2] = {{0, 0}, {0, 0}};         /* by look-ahead off, on */
    const bool ab = o->look_ahead == LOOK_AHEAD_AB;
    const long timed = ab ? 2 * sweeps : sweeps; /* sweeps per repetition */
    const steal_mark st0 = steal_now();
    for (int r = 0; r < reps; r++) {
        double t0 = now_s();
        if (ab)
            /* off, on, on, off, off, on, ...: the machine's drifts cancel between the two, and the
             * look-ahead changes nothing but timing, so both time the same trajectory */
            for (long s = 0; s < timed; s++) {
                const int on = (int)((s ^ (s >> 1)) & 1);
                v.look_ahead = on;
                timed_sweep(&v, rng, t_ab[on]);
            }
        else if (o->phases)
            for (long s = 0; s < sweeps; s++) timed_sweep(&v, rng, t_phase);
        else
            for (long s = 0; s < sweeps; s++) ts_sweep(&v, rng);
        double t1 = now_s();
        rate[r] = (double)timed / (t1 - t0);
        /* between repetitions, as the run loop does between outer iterations (not timed) */
        if (center(o, &v) != 0) return 1;
    }
    const steal_mark st1 = steal_now();
    double sorted[MAX_REPS];
    memcpy(sorted, rate, sizeof(double) * (size_t)reps);
    const double median = median_sort(sorted, reps);
    const ts_counters *c = &v.count;
    double va = c->vertex_attempts ? 1.0 / (double)c->vertex_attempts : 0.0;
    double fa = c->flip_attempts ? 1.0 / (double)c->flip_attempts : 0.0;
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    fprintf(out, "%s,%d,%d,%ld,%d,%.2f,%.2f,%.2f,%.1f,%.5f,%.5f", sc->name, nshell, nv, timed, reps, median,
            sorted[0], sorted[reps - 1], 1e9 / (median * nv), (double)c->vertex_result[TS_MOVE_ACCEPTED] * va,
            (double)c->flip_result[TS_MOVE_ACCEPTED] * fa);
    for (int r = 1; r < TS_REJ_COUNT; r++) fprintf(out, ",%.5f", (double)c->vertex_result[r] * va);
    for (int r = 1; r < TS_REJ_COUNT; r++) fprintf(out, ",%.5f", (double)c->flip_result[r] * fa);
    fprintf(out, ",%ld,%s,\"%s\",\"%s %s\",%s,%s,", ru.ru_maxrss, bench_clock == CLOCK_MONOTONIC ? "wall" : "cpu",
            COMPILER, TS_BENCH_BUILD_TYPE, TS_BENCH_FLAGS, TS_GIT_REVISION, ts_target_kernels());
    if (ab) {
        const double per = 1e9 / ((double)reps * (double)sweeps * nv); /* sweeps per setting */
        fprintf(out, "ab,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.3f", 0.5 * (t_ab[0][0] + t_ab[1][0]) * per,
                0.5 * (t_ab[0][1] + t_ab[1][1]) * per, t_ab[0][0] * per, t_ab[0][1] * per, t_ab[1][0] * per,
                t_ab[1][1] * per, (t_ab[1][0] + t_ab[1][1]) / (t_ab[0][0] + t_ab[0][1]));
    } else if (o->phases) {
        const double per = 1e9 / ((double)reps * (double)sweeps * nv);
        fprintf(out, "%d,%.1f,%.1f,,,,,", v.look_ahead ? 1 : 0, t_phase[0] * per, t_phase[1] * per);
    } else
        fprintf(out, "%d,,,,,,,", v.look_ahead ? 1 : 0);
    print_steal(out, st0, st1);
    fputc('\n', out);
    fflush(out);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    return 0;
}

/* --pair: the case at nshell and at o->pair in one process, in turns of about the same number of
 * vertex attempts (one repetition's sweeps of the larger mesh one by one, each next to a block of the
 * smaller one's), the order swapped every other turn. Both see the machine's slow minutes alike, so
 * the ratio of their costs per vertex per sweep (the flatness target) repeats where separate runs
 * scatter. One row per repetition, then one of medians. Each vesicle has the warm-up of its own
 * case, so the states are those of the ordinary rows. */
static int run_pair(const options *o, const scenario *sc, int nshell, FILE *out)
{
    const int ns[2] = {nshell < o->pair ? nshell : o->pair, nshell < o->pair ? o->pair : nshell};
    ts_vesicle v[2];
    ts_rng *rng[2];
    int32_t nv[2];
    for (int k = 0; k < 2; k++) {
        nv[k] = 5 * ns[k] * ns[k] + 2;
        if (prepare_case(o, sc, ns[k], &v[k], &rng[k]) != 0) {
            if (k == 1) {
                ts_vesicle_free(&v[0]);
                ts_rng_destroy(rng[0]);
            }
            return 1;
        }
    }
    const long turns = case_sweeps(o, nv[1]); /* sweeps of the larger mesh per repetition */
    const long block = lround((double)nv[1] / nv[0]) > 0 ? lround((double)nv[1] / nv[0]) : 1;
    /* by repetition: cost per vertex per sweep, its vertex and flip phases, and the fraction of flip
     * attempts that went past the cached tests (the flips that cost) */
    double ratio[MAX_REPS], cost[2][MAX_REPS], phase[2][2][MAX_REPS], eval[2][MAX_REPS];
    if (o->header)
        fprintf(out, "scenario,nshell_small,nshell_large,rep,sweeps_small,sweeps_large,ns_per_vertex_sweep_small,"
                     "ns_per_vertex_sweep_large,ratio,vertex_ns_small,flip_ns_small,vertex_ns_large,flip_ns_large,"
                     "flips_evaluated_small,flips_evaluated_large,git_revision\n");
    for (int r = 0; r < o->reps; r++) {
        double t[2][2] = {{0, 0}, {0, 0}}; /* [mesh][phase] */
        for (int k = 0; k < 2; k++) memset(&v[k].count, 0, sizeof v[k].count);
        for (long c = 0; c < turns; c++)
            for (int h = 0; h < 2; h++) {
                const int k = (int)(((c ^ (c >> 1)) & 1) ^ h);
                const long n = k ? 1 : block;
                for (long s = 0; s < n; s++) timed_sweep(&v[k], rng[k], t[k]);
            }
        for (int k = 0; k < 2; k++) {
            const double per = 1e9 / ((double)(k ? turns : turns * block) * nv[k]);
            const ts_counters *cn = &v[k].count;
            phase[k][0][r] = t[k][0] * per;
            phase[k][1][r] = t[k][1] * per;
            cost[k][r] = phase[k][0][r] + phase[k][1][r];
            eval[k][r] = cn->flip_attempts ? 1.0 - (double)(cn->flip_result[TS_REJ_BOND_LENGTH] +
                                                           cn->flip_result[TS_REJ_VALENCE]) / (double)cn->flip_attempts
                                           : 0.0;
        }
        ratio[r] = cost[1][r] / cost[0][r];
        fprintf(out, "%s,%d,%d,%d,%ld,%ld,%.1f,%.1f,%.3f,%.1f,%.1f,%.1f,%.1f,%.5f,%.5f,%s\n", sc->name, ns[0], ns[1],
                r + 1, turns * block, turns, cost[0][r], cost[1][r], ratio[r], phase[0][0][r], phase[0][1][r],
                phase[1][0][r], phase[1][1][r], eval[0][r], eval[1][r], TS_GIT_REVISION);
        for (int k = 0; k < 2; k++)
            if (center(o, &v[k]) != 0) return 1;
    }
    /* medians, each column on its own */
    double *cols[] = {cost[0], cost[1], ratio, phase[0][0], phase[0][1], phase[1][0], phase[1][1], eval[0], eval[1]};
    double med[9];
    for (int c = 0; c < 9; c++) med[c] = median_sort(cols[c], o->reps);
    fprintf(out, "%s,%d,%d,median,%ld,%ld,%.1f,%.1f,%.3f,%.1f,%.1f,%.1f,%.1f,%.5f,%.5f,%s\n", sc->name, ns[0], ns[1],
            turns * block, turns, med[0], med[1], med[2], med[3], med[4], med[5], med[6], med[7], med[8],
            TS_GIT_REVISION);
    fflush(out);
    for (int k = 0; k < 2; k++) {
        ts_vesicle_free(&v[k]);
        ts_rng_destroy(rng[k]);
    }
    return 0;
}

/* ---- --vtu K: the cost and size of a VTU snapshot (issue 5, "output does not dominate") ------- */

/* The DataArrays of a written file, in document order: their names, types and the length of their
 * encoded text (two passes of ts_vtu_each_element, which fill n and nt). */
#define VTU_MAX_ARRAYS 32
typedef struct {
    int n, nt;
    char name[VTU_MAX_ARRAYS][64];
    char type[VTU_MAX_ARRAYS][16];
    size_t text_len[VTU_MAX_ARRAYS];
} vtu_arrays;

static int collect_name(void *ctx, const char *value, const char *text)
{
    vtu_arrays *a = ctx;
    (void)text;
    if (a->n == VTU_MAX_ARRAYS) return 1;
    snprintf(a->name[a->n++], sizeof a->name[0], "%s", value ? value : "");
    return 0;
}

static int collect_type(void *ctx, const char *value, const char *text)
{
    vtu_arrays *a = ctx;
    if (a->nt == VTU_MAX_ARRAYS) return 1;
    snprintf(a->type[a->nt], sizeof a->type[0], "%s", value ? value : "");
    a->text_len[a->nt++] = text ? strlen(text) : 0;
    return 0;
}

/* Bytes of the file at path if every DataArray held its values as ASCII text, as the field's
 * simulator writes them (%.17e for reals, decimal integers, one separator after each value), the
 * rest of the file unchanged. Returns 0 and sets *ascii, or 1. */
static int ascii_size(const char *path, long file_bytes, double *ascii)
{
    ts_vtu_reader *r = NULL;
    if (ts_vtu_open(&r, path, stderr) != TS_VTU_OK) return 1;
    vtu_arrays a = {.n = 0, .nt = 0};
    int rc = ts_vtu_each_element(r, "DataArray", "Name", collect_name, &a, NULL, stderr);
    if (rc == TS_VTU_OK) rc = ts_vtu_each_element(r, "DataArray", "type", collect_type, &a, NULL, stderr);
    const int n = a.n;
    if (rc != TS_VTU_OK || a.nt != n) {
        ts_vtu_close(r);
        fprintf(stderr, "ts_bench: %s: cannot list its arrays\n", path);
        return 1;
    }
    double bytes = (double)file_bytes;
    for (int i = 0; i < n && rc == 0; i++) {
        double *x = NULL;
        size_t nt = 0;
        int nc = 0;
        if (ts_vtu_array(r, a.name[i], &x, &nt, &nc, stderr) != TS_VTU_OK) {
            rc = 1;
            break;
        }
        const bool real = !strncmp(a.type[i], "Float", 5);
        char buf[64];
        bytes -= (double)a.text_len[i];
        for (size_t k = 0; k < nt * (size_t)nc; k++)
            bytes += 1 + (real ? snprintf(buf, sizeof buf, "%.17e", x[k])
                               : snprintf(buf, sizeof buf, "%lld", (long long)x[k]));
        free(x);
    }
    ts_vtu_close(r);
    *ascii = bytes;
    return rc;
}

/* Write o->vtu snapshots of a case's vesicle (after its warm-up, 5 sweeps between writes) into a
 * temporary folder, as the run loop writes them (fsync and rename included), and print one row:
 * wall-clock milliseconds per write (median, min, max), the CPU milliseconds (median), the size of
 * the last file and what it would be with ASCII arrays. Returns 0 on success. */
static int run_vtu(const options *o, const scenario *sc, int nshell, FILE *out)
{
    ts_vesicle v;
    ts_rng *rng;
    if (prepare_case(o, sc, nshell, &v, &rng) != 0) return 1;
    const char *tmp = getenv("TMPDIR");
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/ts_bench_vtu.XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir)) {
        fprintf(stderr, "ts_bench: cannot create a folder %s: %s\n", dir, strerror(errno));
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
        return 1;
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/timestep_000000.vtu", dir);
    int rc = 0;
    double wall[MAX_REPS], cpu[MAX_REPS];
    struct stat st = {0};
    for (int k = 0; k < o->vtu && rc == 0; k++) {
        for (int s = 0; s < 5; s++) ts_sweep(&v, rng);
        struct timespec w0, w1, c0, c1;
        clock_gettime(CLOCK_MONOTONIC, &w0);
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
        if (ts_vtu_write(path, &v, "# ts_bench --vtu\n", o->seed, k, stderr) != TS_VTU_OK) rc = 1;
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
        clock_gettime(CLOCK_MONOTONIC, &w1);
        wall[k] = 1e3 * ((double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec));
        cpu[k] = 1e3 * ((double)(c1.tv_sec - c0.tv_sec) + 1e-9 * (double)(c1.tv_nsec - c0.tv_nsec));
    }
    double ascii = 0;
    if (rc == 0 && stat(path, &st) != 0) {
        fprintf(stderr, "ts_bench: %s: %s\n", path, strerror(errno));
        rc = 1;
    }
    if (rc == 0) rc = ascii_size(path, (long)st.st_size, &ascii);
    if (rc == 0) {
        const double wmed = median_sort(wall, o->vtu), cmed = median_sort(cpu, o->vtu);
        if (o->header)
            fprintf(out, "scenario,nshell,N,writes,write_ms_median,write_ms_min,write_ms_max,write_cpu_ms_median,"
                         "bytes,ascii_bytes,bytes_over_ascii,git_revision\n");
        fprintf(out, "%s,%d,%d,%d,%.2f,%.2f,%.2f,%.2f,%lld,%.0f,%.3f,%s\n", sc->name, nshell, v.m.nv, o->vtu, wmed,
                wall[0], wall[o->vtu - 1], cmed, (long long)st.st_size, ascii, (double)st.st_size / ascii,
                TS_GIT_REVISION);
        fflush(out);
    }
    unlink(path);
    if (rmdir(dir) != 0)
        fprintf(stderr, "ts_bench: cannot remove %s: %s\n", dir, strerror(errno));
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    return rc;
}

/* Run a case in a child process (its own peak RSS), or in this one. */
static int dispatch(const options *o, const scenario *sc, int nshell, FILE *out)
{
    if (!o->fork_cases) return run_case(o, sc, nshell, out);
    fflush(out);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        fprintf(stderr, "ts_bench: fork: %s; running in-process\n", strerror(errno));
        return run_case(o, sc, nshell, out);
    }
    if (pid == 0) {
        int rc = run_case(o, sc, nshell, out);
        fflush(out);
        _exit(rc);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return 1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: ts_bench [options]\n"
            "  --scenario NAME   passive, active, vicsek or adhesion (default: these four); or\n"
            "                    features: passive, off-all and on-pressure, on-stretch, on-constarea,\n"
            "                    on-obtuse, on-cmc-passive (what a switched-off feature costs); all; or one name\n"
            "  --nshell N        mesh size, N = 5 nshell^2 + 2 (default: 10, 20, 30 and 100)\n"
            "  --reps R          timed repetitions per case (default 5, at most %d)\n"
            "  --sweeps S        sweeps per repetition (default: ceil(1e6 / N))\n"
            "  --warmup W        warm-up sweeps (default: max(100, sweeps per repetition))\n"
            "  --seed S          random seed (default 1)\n"
            "  --smoke           a few sweeps at nshell 3 for every scenario, features too (ctest bench.smoke)\n"
            "  --no-fork         run all cases in this process (peak_rss_kb is then cumulative)\n"
            "  --no-header       do not print the CSV header\n"
            "  --wall            time with the wall clock (default: this thread's CPU time)\n"
            "  --csv FILE        append rows to FILE instead of standard output\n"
            "  --look-ahead M    on, off or auto (default): the prefetching look-ahead of the vertex moves\n"
            "                    and flips, which the core turns on from %d vertices (column look_ahead);\n"
            "                    or ab: off and on in turn, sweep by sweep, on the same trajectory, each\n"
            "                    setting timed by phase (columns vertex_ns_off ... on_over_off, the time\n"
            "                    with it on over the time with it off); a repetition is then 2 S sweeps\n"
            "  --phases          also time the vertex moves and the flips of each sweep apart (columns\n"
            "                    vertex_ns, flip_ns: ns per vertex per sweep; two more clock reads a sweep)\n"
            "  --pair N2         one scenario at --nshell and at N2 in one process, in turns of equal\n"
            "                    vertex attempts: their costs per vertex per sweep and the ratio (the\n"
            "                    flatness target), a row per repetition and one of medians; own columns\n"
            "  --vtu K           write K VTU snapshots of one scenario and size (default: active, nshell 30)\n"
            "                    into a temporary folder (TMPDIR or /tmp), 5 sweeps apart, as a run writes\n"
            "                    them: wall and CPU ms per write, bytes, and bytes with ASCII arrays; own columns\n",
            MAX_REPS, TS_LOOK_AHEAD_MIN_NV);
}

int main(int argc, char **argv)
{
    options o = {NULL, 0, 5, 0, -1, 1, false, true, true, NULL, -1, false, 0, 0};
    for (int a = 1; a < argc; a++) {
        const char *k = argv[a];
        const char *val = a + 1 < argc ? argv[a + 1] : NULL;
        if (!strcmp(k, "--smoke")) o.smoke = true;
        else if (!strcmp(k, "--no-fork")) o.fork_cases = false;
        else if (!strcmp(k, "--no-header")) o.header = false;
        else if (!strcmp(k, "--wall")) bench_clock = CLOCK_MONOTONIC;
        else if (!strcmp(k, "--phases")) o.phases = true;
        else if (!strcmp(k, "--help") || !strcmp(k, "-h")) {
            usage(stdout);
            return 0;
        } else if (val && !strcmp(k, "--scenario")) o.scenario = val, a++;
        else if (val && !strcmp(k, "--nshell")) o.nshell = atoi(val), a++;
        else if (val && !strcmp(k, "--reps")) o.reps = atoi(val), a++;
        else if (val && !strcmp(k, "--sweeps")) o.sweeps = atol(val), a++;
        else if (val && !strcmp(k, "--warmup")) o.warmup = atol(val), a++;
        else if (val && !strcmp(k, "--seed")) o.seed = strtoull(val, NULL, 10), a++;
        else if (val && !strcmp(k, "--csv")) o.csv = val, a++;
        else if (val && !strcmp(k, "--pair")) o.pair = atoi(val), a++;
        else if (val && !strcmp(k, "--vtu")) o.vtu = atoi(val) > 0 ? atoi(val) : -1, a++;
        else if (val && !strcmp(k, "--look-ahead") &&
                 (!strcmp(val, "on") || !strcmp(val, "off") || !strcmp(val, "auto") || !strcmp(val, "ab")))
            o.look_ahead = !strcmp(val, "on") ? 1 : !strcmp(val, "off") ? 0 : !strcmp(val, "ab") ? LOOK_AHEAD_AB : -1, a++;
        else {
            fprintf(stderr, "ts_bench: unknown or incomplete option '%s'\n", k);
            usage(stderr);
            return 2;
        }
    }
    if (o.vtu && !o.smoke) {
        if (!o.scenario) o.scenario = "active";
        if (!o.nshell) o.nshell = 30;
    }
    if (o.smoke) {
        o.nshell = 3;
        o.reps = 3;
        o.sweeps = 5;
        o.warmup = 5;
        o.fork_cases = false;
        if (!o.scenario) o.scenario = "all";
    }
    if (o.reps < 1 || o.reps > MAX_REPS || (o.nshell != 0 && o.nshell < 1)) {
        fprintf(stderr, "ts_bench: bad --reps or --nshell\n");
        return 2;
    }
    int nsc = 0;
    for (int s = 0; s < NSCENARIOS; s++) nsc += selected(o.scenario, s);
    if (nsc == 0) {
        fprintf(stderr, "ts_bench: unknown scenario '%s'\n", o.scenario);
        return 2;
    }
    FILE *out = stdout;
    if (o.csv) {
        /* a header only if the file is new or empty */
        FILE *probe = fopen(o.csv, "r");
        if (probe) {
            if (fgetc(probe) != EOF) o.header = false;
            fclose(probe);
        }
        out = fopen(o.csv, "a");
        if (!out) {
            fprintf(stderr, "ts_bench: cannot open %s: %s\n", o.csv, strerror(errno));
            return 1;
        }
    }
    /* the modes of one scenario and size: --vtu, --pair */
    const char *bad = NULL;
    if (o.vtu && (o.vtu < 1 || o.vtu > MAX_REPS || o.pair || nsc != 1))
        bad = "--vtu K needs 1 <= K <= " TS_STR(MAX_REPS) ", one --scenario and no --pair";
    else if (o.pair && (o.pair < 1 || o.nshell < 1 || o.pair == o.nshell || nsc != 1))
        bad = "--pair N2 needs --nshell N (N != N2, both >= 1) and one --scenario";
    if (bad || o.vtu || o.pair) {
        int rc = bad ? 2 : 0;
        if (bad) fprintf(stderr, "ts_bench: %s\n", bad);
        for (int s = 0; s < NSCENARIOS && !bad; s++)
            if (selected(o.scenario, s))
                rc = (o.vtu ? run_vtu : run_pair)(&o, &scenarios[s].sc, o.nshell, out) ? 1 : 0;
        if (out != stdout) fclose(out);
        return rc;
    }
    if (o.header) print_header(out);
    static const int sizes[] = {10, 20, 30, 100};
    int rc = 0;
    for (int z = 0; z < 4; z++) {
        int nshell = o.nshell ? o.nshell : sizes[z];
        for (int s = 0; s < NSCENARIOS; s++)
            if (selected(o.scenario, s)) rc |= dispatch(&o, &scenarios[s].sc, nshell, out);
        if (o.nshell) break;
    }
    if (out != stdout) fclose(out);
    return rc ? 1 : 0;
}
