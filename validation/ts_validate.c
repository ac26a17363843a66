/* SPDX-License-Identifier: GPL-3.0-or-later
 * ts_validate: the accuracy and statistical validation of the curvature schemes (issue 6,
 * validation.md §5.1, §5.2, §5.6). Each subcommand writes CSV (a header line, then rows) to stdout
 * or to --out FILE; progress goes to stderr. Every subcommand loops over the schemes of schemes.c
 * unless --scheme names one. See validation/README.md for the columns and docs/accuracy.md for the
 * results. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "rng.h"
#include "sweep.h"
#include "tape.h"
#include "valid.h"
#include "vesicle.h"

static const double PI = 3.14159265358979323846;

#define MAX_LIST 16
#define MAX_SCHEMES (TS_SCHEME_LAST + 1) /* schemes.c lists each scheme of enum ts_scheme at most once */

int ts_val_cmd_failmap(const char *scheme, int nshell, long sweeps, uint64_t seed, FILE *out); /* failmap.c */
int ts_val_cmd_scene(const char *tape, const char *scheme, const int *nshell, int n_nshell, long sweeps, long every,
                     int blocks, int seed_given, uint64_t seed, int replicas, FILE *out); /* scene.c */
int ts_val_cmd_ulm2(int argc, char **argv); /* ulm2fit.c */

typedef struct options {
    const char *cmd;
    const char *scheme;  /* NULL: all */
    int nshell[MAX_LIST];
    int n_nshell;        /* 0: the subcommand's default */
    double kappa[MAX_LIST];
    int n_kappa;
    long sweeps, equil, every;
    int lmin, lmax, blocks;
    uint64_t seed;
    int seed_given;      /* --seed was given (scene: else the tape's random_seed) */
    int replicas;        /* scene: runs with seeds S, S + 1, ... */
    const char *out, *spectrum, *tape, *trace;
    double min_cpu;      /* seconds of sweeps timed at least (sphere) */
    double start_bond;   /* > 0: start kappa/equilibrium runs on a sphere with this mean bond */
    double pressure;     /* != 0: pswitch on with this p_in - p_out */
    int constvol;        /* 2: volume held within the reference tolerance */
} options;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: ts_validate COMMAND [options]\n"
            "commands:\n"
            "  sphere       bipyramid on a sphere, regular and randomised: errors of area, volume,\n"
            "               bending energy (c0 = 0 and c0 = 1/R), pointwise H; CPU time per sweep\n"
            "  cylinder     closed torus of aspect 10 (periodic cylinder): energy against the exact\n"
            "               torus value and the cylinder limit pi kappa L / r, pointwise H\n"
            "  synthetic    spectrum estimator on a sphere perturbed by known real Y_lm\n"
            "  estimator    the kappa fit on synthetic Milner-Safran ensembles (known kappa, sigmabar)\n"
            "  kappa        kappa from the fluctuation spectrum of a passive vesicle (Milner-Safran)\n"
            "  equilibrium  two replicas: energy distributions (KS) and acceptance rates over time\n"
            "  failmap      failure map: short runs over kappa, c0, stepsize, dmax and large f; mesh\n"
            "               quality, non-finite rejections, sphere-energy error, active work\n"
            "  schemes      print the names of the schemes in validation/schemes.c, one a line\n"
            "  scene        a tape of examples/ at given nshell(s) and scheme(s) for a fixed short\n"
            "               protocol: gyration eigenvalues / their sum, CMC cluster sizes (second-half\n"
            "               means, block errors), CPU time per sweep (docs/scenes.md)\n"
            "  ulm2 FILE    kappa from a run's ulm2.csv with block error bars (ts_validate ulm2 --help)\n"
            "options:\n"
            "  --scheme NAME    one scheme (default: every scheme in validation/schemes.c)\n"
            "  --nshell N[,N]   mesh size(s) (sphere default 5,8,10,15,20,30,40,60; kappa 10;\n"
            "                   equilibrium 10; synthetic 15); for cylinder: vertices around the tube\n"
            "  --kappa K[,K]    bending modulus (kappa default 10,20; equilibrium 20)\n"
            "  --sweeps S       production sweeps (kappa 200000; equilibrium 100000; estimator: the\n"
            "                   number of synthetic surfaces, 400)\n"
            "  --equil E        equilibration sweeps discarded (kappa and equilibrium 40000)\n"
            "  --every K        sweeps between spectrum samples (kappa, default 10); scene: sweeps\n"
            "                   between samples, each an outer iteration of the run loop (default 20)\n"
            "  --replicas R     scene: R runs per point, seeds S ... S + R - 1 (default 1)\n"
            "  --lmin L --lmax L  fit range (default 2 and floor(sqrt(N)/3) clamped to [4, 12])\n"
            "  --start-bond B   kappa, equilibrium: start on a sphere with mean bond B instead of the\n"
            "                   bipyramid (the projection leaves bonds below 1: not recommended)\n"
            "  --pressure P     kappa, equilibrium: pswitch on with p_in - p_out = P\n"
            "  --constvol 2     kappa, equilibrium: volume held within the reference tolerance\n"
            "  --blocks B       blocks for the error bars (default 8)\n"
            "  --seed S         seed (default 1; replicas use S and S + 1; scene: the tape's)\n"
            "  --tape FILE      take the parameters from a tape (kappa, equilibrium); --nshell and\n"
            "                   --kappa still override; scene: the scene (required)\n"
            "  --spectrum FILE  kappa: also write the per-l spectrum to FILE\n"
            "  --trace FILE     kappa: also write the time series of area, volume, reduced volume and P_l\n"
            "  --out FILE       write the CSV to FILE instead of stdout\n");
}

static int parse_list_d(const char *s, double *out, int max)
{
    int n = 0;
    char *end;
    while (*s && n < max) {
        errno = 0;
        out[n++] = strtod(s, &end);
        if (end == s || errno) return -1;
        s = end;
        if (*s == ',') s++;
        else if (*s) return -1;
    }
    return n;
}

static int parse_list_i(const char *s, int *out, int max)
{
    double d[MAX_LIST];
    int n = parse_list_d(s, d, max < MAX_LIST ? max : MAX_LIST);
    for (int k = 0; k < n; k++) {
        if (d[k] != floor(d[k]) || d[k] < 1 || d[k] > 1000) return -1;
        out[k] = (int)d[k];
    }
    return n;
}

static int parse_args(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    o->sweeps = o->equil = o->every = -1;
    o->lmin = 2;
    o->lmax = 0;
    o->blocks = 8;
    o->seed = 1;
    o->replicas = 1;
    o->min_cpu = 0.5;
    o->start_bond = -1;
    if (argc < 2) return -1;
    o->cmd = argv[1];
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) return -1;
        if (!val) {
            fprintf(stderr, "ts_validate: option %s needs a value\n", a);
            return -1;
        }
        i++;
        char *end = NULL;
        if (!strcmp(a, "--scheme")) {
            o->scheme = strcmp(val, "all") ? val : NULL;
        } else if (!strcmp(a, "--nshell")) {
            if ((o->n_nshell = parse_list_i(val, o->nshell, MAX_LIST)) <= 0) goto bad;
        } else if (!strcmp(a, "--kappa")) {
            if ((o->n_kappa = parse_list_d(val, o->kappa, MAX_LIST)) <= 0) goto bad;
        } else if (!strcmp(a, "--sweeps")) {
            if ((o->sweeps = strtol(val, &end, 10)) < 1 || *end) goto bad;
        } else if (!strcmp(a, "--equil")) {
            if ((o->equil = strtol(val, &end, 10)) < 0 || *end) goto bad;
        } else if (!strcmp(a, "--every")) {
            if ((o->every = strtol(val, &end, 10)) < 1 || *end) goto bad;
        } else if (!strcmp(a, "--lmin")) {
            if ((o->lmin = (int)strtol(val, &end, 10)) < 2 || *end) goto bad;
        } else if (!strcmp(a, "--lmax")) {
            if ((o->lmax = (int)strtol(val, &end, 10)) < 3 || o->lmax > 60 || *end) goto bad;
        } else if (!strcmp(a, "--blocks")) {
            if ((o->blocks = (int)strtol(val, &end, 10)) < 2 || *end) goto bad;
        } else if (!strcmp(a, "--seed")) {
            o->seed = strtoull(val, &end, 10);
            if (*end) goto bad;
            o->seed_given = 1;
        } else if (!strcmp(a, "--replicas")) {
            if ((o->replicas = (int)strtol(val, &end, 10)) < 1 || o->replicas > 100 || *end) goto bad;
        } else if (!strcmp(a, "--out")) {
            o->out = val;
        } else if (!strcmp(a, "--spectrum")) {
            o->spectrum = val;
        } else if (!strcmp(a, "--start-bond")) {
            if ((o->start_bond = strtod(val, &end)) < 0 || *end) goto bad;
        } else if (!strcmp(a, "--pressure")) {
            o->pressure = strtod(val, &end);
            if (*end || !isfinite(o->pressure)) goto bad;
        } else if (!strcmp(a, "--constvol")) {
            if (((o->constvol = (int)strtol(val, &end, 10)) != 0 && o->constvol != 2) || *end) goto bad;
        } else if (!strcmp(a, "--trace")) {
            o->trace = val;
        } else if (!strcmp(a, "--tape")) {
            o->tape = val;
        } else {
            fprintf(stderr, "ts_validate: unknown option %s\n", a);
            return -1;
        }
        continue;
    bad:
        fprintf(stderr, "ts_validate: bad value '%s' for %s\n", val, a);
        return -1;
    }
    if (o->scheme && ts_val_scheme_find(o->scheme) < 0) {
        fprintf(stderr, "ts_validate: unknown scheme '%s'; known:", o->scheme);
        for (int k = 0; k < ts_val_nschemes; k++) fprintf(stderr, " %s", ts_val_schemes[k].name);
        fputc('\n', stderr);
        return -1;
    }
    return 0;
}

static bool scheme_selected(const options *o, int k)
{
    return !o->scheme || !strcmp(o->scheme, ts_val_schemes[k].name);
}

/* Parameters of a run: a tape if given, else the passive defaults; --nshell/--kappa override. */
static int run_params(const options *o, ts_params *p, int nshell, double kappa, ts_scheme scheme)
{
    if (o->tape) {
        ts_tape t;
        memset(&t, 0, sizeof t);
        if (ts_tape_load(o->tape, NULL, &t, stderr) != TS_TAPE_OK) return -1;
        *p = t.p;
        ts_tape_clear(&t);
        if (o->n_nshell) p->nshell = nshell;
        if (o->n_kappa) {
            p->kappa = kappa;
            for (int s = 0; s < p->nspecies; s++) p->species[s].kappa = kappa;
        }
        p->scheme = scheme;
        for (int s = 0; s < p->nspecies; s++)
            if (p->species[s].f != 0.0 && (s == 0 || p->species_count[s] > 0))
                fprintf(stderr, "ts_validate: warning: species %d has f = %g: not a passive tape\n", s,
                        p->species[s].f);
    } else {
        ts_val_passive_params(p, nshell, kappa, scheme);
    }
    if (o->pressure != 0) p->pressure_on = true, p->pressure = o->pressure;
    if (o->constvol) p->constvol = o->constvol;
    return 0;
}

/* CPU seconds per sweep of a passive vesicle (kappa 20, ncmc 0) at this nshell, for every scheme that
 * o selects (cpu[k] for ts_val_schemes[k]; NAN for the others): each scheme's vesicle makes 10 sweeps
 * from the bipyramid, then the schemes are timed in turn, TIME_ROUNDS rounds of at least 4 sweeps and
 * min_cpu / TIME_ROUNDS seconds of process CPU time each, and a scheme's time is its fastest round.
 * Taking turns gives every scheme the same share of whatever else runs on the machine, and the fastest
 * round drops the rounds that other work slowed down (on a shared machine, single timings of one
 * scheme after the other gave ratios that scattered by up to 2x). Every round's time per sweep is
 * also kept (rounds[k * TIME_ROUNDS + round]), so that the CSV can show the spread. Returns 0, or -1
 * if a vesicle cannot be built. */
#define TIME_ROUNDS 5
static int time_per_sweep(const options *o, int nshell, double *cpu, double *rounds)
{
    ts_rng *rng[MAX_SCHEMES] = {NULL};
    ts_vesicle v[MAX_SCHEMES];
    bool have[MAX_SCHEMES] = {false};
    int rc = 0;
    for (int k = 0; k < ts_val_nschemes; k++) {
        cpu[k] = NAN;
        for (int round = 0; round < TIME_ROUNDS; round++) rounds[k * TIME_ROUNDS + round] = NAN;
        if (!scheme_selected(o, k)) continue;
        ts_params p;
        ts_val_passive_params(&p, nshell, 20.0, ts_val_schemes[k].id);
        rng[k] = ts_rng_create(o->seed);
        if (!rng[k] || ts_vesicle_create(&v[k], &p, rng[k]) != 0) {
            rc = -1;
            goto done;
        }
        have[k] = true;
        for (int s = 0; s < 10; s++) ts_sweep(&v[k], rng[k]);
    }
    for (int round = 0; round < TIME_ROUNDS; round++)
        for (int k = 0; k < ts_val_nschemes; k++) {
            if (!have[k]) continue;
            double t0 = ts_val_cpu_seconds(), t = 0;
            long n = 0;
            while (n < 4 || t < o->min_cpu / TIME_ROUNDS) {
                ts_sweep(&v[k], rng[k]);
                n++;
                t = ts_val_cpu_seconds() - t0;
            }
            rounds[k * TIME_ROUNDS + round] = t / (double)n;
            if (!(t / (double)n >= cpu[k])) cpu[k] = t / (double)n; /* also replaces the initial NAN */
        }
done:
    for (int k = 0; k < ts_val_nschemes; k++) {
        if (have[k]) ts_vesicle_free(&v[k]);
        ts_rng_destroy(rng[k]);
    }
    return rc;
}

/* ---- sphere ------------------------------------------------------------------------------------ */

typedef struct sphere_row {
    double area, volume, energy, energy_c0, hmax, hrms;
} sphere_row;

static void sphere_errors(ts_vesicle *v, double R, sphere_row *r)
{
    ts_energy e;
    const double kappa = v->vr[0].kappa;
    for (int32_t i = 0; i < v->m.nv; i++) v->vr[i].c0 = 0.0;
    ts_energy_full(v, &e);
    r->area = v->total_area / (4 * PI * R * R) - 1;
    r->volume = v->volume / (4 * PI * R * R * R / 3) - 1;
    r->energy = e.bending / (8 * PI * kappa) - 1;
    double hmax = 0, hsq = 0;
    for (int32_t i = 0; i < v->m.nv; i++) {
        double d = fabs(v->vr[i].curv / (2 * v->vr[i].area) * R - 1);
        if (!(d <= hmax)) hmax = d;
        hsq += d * d;
    }
    r->hmax = hmax;
    r->hrms = sqrt(hsq / v->m.nv);
    const double c0 = 1.0 / R;
    for (int32_t i = 0; i < v->m.nv; i++) v->vr[i].c0 = c0;
    ts_energy_full(v, &e);
    r->energy_c0 = e.bending / (2 * PI * kappa * (2 - c0 * R) * (2 - c0 * R)) - 1;
    for (int32_t i = 0; i < v->m.nv; i++) v->vr[i].c0 = 0.0;
    ts_energy_full(v, NULL);
}

static int cmd_sphere(const options *o, FILE *out)
{
    static const int def[] = {5, 8, 10, 15, 20, 30, 40, 60};
    const int *ns = o->n_nshell ? o->nshell : def;
    const int nns = o->n_nshell ? o->n_nshell : (int)(sizeof def / sizeof def[0]);
    fprintf(out, "scheme,nshell,nv,mesh,R,mean_bond,area_err,volume_err,energy_err,energy_c0_err,h_max_err,"
                 "h_rms_err,obtuse_frac,flips_accepted,folded,valence_min,valence_max,cpu_s_per_sweep,ns_per_vertex_sweep,"
                 "cpu_rounds,cpu_median,cpu_max\n");
    /* the timings first, all schemes of one nshell side by side (see time_per_sweep) */
    double cpu_all[MAX_LIST * MAX_SCHEMES]; /* nns <= MAX_LIST (parse_list_i; def has 8) */
    double rounds_all[MAX_LIST * MAX_SCHEMES * TIME_ROUNDS];
    if (ts_val_nschemes > MAX_SCHEMES) {
        fprintf(stderr, "ts_validate: schemes.c lists more schemes than enum ts_scheme has\n");
        return 1;
    }
    for (int q = 0; q < nns; q++) {
        if (time_per_sweep(o, ns[q], cpu_all + (size_t)q * MAX_SCHEMES,
                           rounds_all + (size_t)q * MAX_SCHEMES * TIME_ROUNDS) != 0) {
            fprintf(stderr, "ts_validate: cannot build the timing vesicles (nshell %d)\n", ns[q]);
            return 1;
        }
        for (int k = 0; k < ts_val_nschemes; k++)
            if (scheme_selected(o, k))
                fprintf(stderr, "sphere timing nshell %d %s: %.3g s/sweep\n", ns[q], ts_val_schemes[k].name,
                        cpu_all[(size_t)q * MAX_SCHEMES + (size_t)k]);
    }
    for (int k = 0; k < ts_val_nschemes; k++) {
        if (!scheme_selected(o, k)) continue;
        const ts_val_scheme *sc = &ts_val_schemes[k];
        for (int q = 0; q < nns; q++) {
            const int nshell = ns[q];
            const double cpu = cpu_all[(size_t)q * MAX_SCHEMES + (size_t)k];
            /* median and slowest of the rounds (the fastest is cpu) */
            double rs[TIME_ROUNDS];
            memcpy(rs, rounds_all + ((size_t)q * MAX_SCHEMES + (size_t)k) * TIME_ROUNDS, sizeof rs);
            for (int i = 1; i < TIME_ROUNDS; i++)
                for (int j = i; j > 0 && rs[j] < rs[j - 1]; j--) {
                    double t = rs[j];
                    rs[j] = rs[j - 1], rs[j - 1] = t;
                }
            const double cpu_med = rs[TIME_ROUNDS / 2], cpu_max = rs[TIME_ROUNDS - 1];
            for (int variant = 0; variant < 3; variant++) {
                static const char *const vname[] = {"regular", "thermal", "random"};
                ts_params p;
                ts_val_passive_params(&p, nshell, 20.0, sc->id);
                ts_rng *rng = ts_rng_create(o->seed + 1000 * (uint64_t)nshell + 7);
                ts_vesicle v;
                if (!rng || ts_vesicle_create(&v, &p, rng) != 0) {
                    ts_rng_destroy(rng);
                    return 1;
                }
                /* thermal: the triangulation of a passive vesicle (kappa 20) after 200 sweeps */
                if (variant == 1)
                    for (int s = 0; s < 200; s++) ts_sweep(&v, rng);
                /* R such that the mean bond is 1.3 (the bonds of a relaxed vesicle, inside [1, dmax]) */
                ts_val_project_sphere(&v, 1.0);
                ts_vesicle_refresh(&v);
                double R = 1.3 / ts_val_mean_bond(&v);
                ts_val_project_sphere(&v, R);
                ts_vesicle_refresh(&v);
                ts_val_randomise_stats st = {0};
                if (variant == 2) {
                    ts_val_randomise_sphere(&v, R, 10 * (int64_t)v.m.nb, 0.1 * 1.3, rng, &st);
                } else {
                    st.folded_after = ts_val_folded_triangles(&v);
                    st.valence_min = TS_MAX_VALENCE;
                    for (int32_t i = 0; i < v.m.nv; i++) {
                        if (v.m.nn[i] < st.valence_min) st.valence_min = v.m.nn[i];
                        if (v.m.nn[i] > st.valence_max) st.valence_max = v.m.nn[i];
                    }
                }
                const double obtuse = (double)ts_val_obtuse_triangles(&v) / v.m.nt;
                sphere_row r;
                sphere_errors(&v, R, &r);
                fprintf(out, "%s,%d,%d,%s,%.6f,%.6f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.4f,%lld,%d,%d,%d,%.6e,%.1f,%d,%.6e,%.6e\n",
                        sc->name, nshell, (int)v.m.nv, vname[variant], R, ts_val_mean_bond(&v), r.area, r.volume,
                        r.energy, r.energy_c0, r.hmax, r.hrms, obtuse, (long long)st.flips_accepted,
                        (int)st.folded_after, st.valence_min, st.valence_max, cpu, 1e9 * cpu / v.m.nv, TIME_ROUNDS,
                        cpu_med, cpu_max);
                fflush(out);
                fprintf(stderr, "sphere %s nshell %d %s: E err %.3e, E(c0) err %.3e, max|HR-1| %.3e, obtuse %.3f, "
                                "folded %d, %.3g s/sweep\n",
                        sc->name, nshell, vname[variant], r.energy, r.energy_c0, r.hmax, obtuse, (int)st.folded_after, cpu);
                ts_vesicle_free(&v);
                ts_rng_destroy(rng);
            }
        }
    }
    return 0;
}

/* ---- cylinder (torus) --------------------------------------------------------------------------- */

static int cmd_cylinder(const options *o, FILE *out)
{
    static const int def[] = {6, 8, 12, 16, 24, 32, 48};
    const int *ns = o->n_nshell ? o->nshell : def;
    const int nns = o->n_nshell ? o->n_nshell : (int)(sizeof def / sizeof def[0]);
    const double aspect = 10.0, kappa = 20.0;
    fprintf(out, "scheme,ntube,nring,nv,r,Rc,area_err,volume_err,energy_err,energy_cyl_err,energy_c0_err,"
                 "h_max_err,h_rms_err\n");
    for (int k = 0; k < ts_val_nschemes; k++) {
        if (!scheme_selected(o, k)) continue;
        const ts_val_scheme *sc = &ts_val_schemes[k];
        for (int q = 0; q < nns; q++) {
            const int ntube = ns[q];
            const double r = 1.3 * ntube / (2 * PI), Rc = aspect * r, c = aspect;
            ts_params p;
            ts_val_passive_params(&p, 1, kappa, sc->id);
            ts_vesicle v;
            int nring = 0;
            if (ts_val_torus(&v, &p, r, Rc, ntube, &nring) != 0) {
                fprintf(stderr, "ts_validate: cannot build the torus (ntube %d)\n", ntube);
                return 1;
            }
            ts_energy e;
            ts_energy_full(&v, &e);
            const double A = 4 * PI * PI * Rc * r, V = 2 * PI * PI * Rc * r * r;
            const double E = 2 * PI * PI * kappa * c * c / sqrt(c * c - 1);
            const double Ecyl = PI * kappa * (2 * PI * Rc) / r;
            double hmax = 0, hsq = 0;
            for (int32_t i = 0; i < v.m.nv; i++) {
                const double *x = v.m.x[i];
                double cpsi = (sqrt(x[0] * x[0] + x[1] * x[1]) - Rc) / r;
                double H = 0.5 * (1 / r + cpsi / (Rc + r * cpsi));
                double d = fabs(v.vr[i].curv / (2 * v.vr[i].area) / H - 1);
                if (!(d <= hmax)) hmax = d;
                hsq += d * d;
            }
            const double c0 = 0.5 / r; /* half the cylinder's C1 + C2 */
            for (int32_t i = 0; i < v.m.nv; i++) v.vr[i].c0 = c0;
            ts_energy e0;
            ts_energy_full(&v, &e0);
            const double E0 = E - kappa * c0 * 4 * PI * PI * Rc + 0.5 * kappa * c0 * c0 * A;
            fprintf(out, "%s,%d,%d,%d,%.6f,%.6f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e\n", sc->name, ntube, nring,
                    (int)v.m.nv, r, Rc, v.total_area / A - 1, v.volume / V - 1, e.bending / E - 1,
                    e.bending / Ecyl - 1, e0.bending / E0 - 1, hmax, sqrt(hsq / v.m.nv));
            fflush(out);
            fprintf(stderr, "cylinder %s ntube %d: E err %.3e (cylinder limit %.3e), max|H/H0-1| %.3e\n", sc->name,
                    ntube, e.bending / E - 1, e.bending / Ecyl - 1, hmax);
            ts_vesicle_free(&v);
        }
    }
    return 0;
}

/* ---- synthetic ---------------------------------------------------------------------------------- */

static int cmd_synthetic(const options *o, FILE *out)
{
    static const int L[] = {2, 2, 3, 4, 5, 6, 8};
    static const int M[] = {0, -1, 2, -3, 1, 4, -5};
    static const double A[] = {0.03, 0.02, -0.015, 0.01, 0.008, -0.006, 0.004};
    const int n = (int)(sizeof L / sizeof L[0]);
    const int nshell = o->n_nshell ? o->nshell[0] : 15, lmax = o->lmax ? o->lmax : 10;
    const double R = 10.0;
    ts_params p;
    ts_val_passive_params(&p, nshell, 20.0, TS_SCHEME_COTAN);
    ts_rng *rng = ts_rng_create(o->seed);
    ts_vesicle v;
    if (!rng || ts_vesicle_create(&v, &p, rng) != 0) {
        ts_rng_destroy(rng);
        return 1;
    }
    ts_val_project_sphere(&v, R);
    double *ulm = calloc((size_t)ts_val_nlm(lmax), sizeof *ulm);
    double Rest = -1;
    if (!ulm || ts_val_perturb_radial(&v, R, n, L, M, A) != 0 || (Rest = ts_val_shape_coefficients(&v, lmax, ulm)) < 0) {
        fprintf(stderr, "ts_validate: synthetic surface failed (out of memory)\n");
        free(ulm);
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
        return 1;
    }
    fprintf(out, "nshell,nv,l,m,input,recovered,abs_err\n");
    double worst = 0;
    for (int l = 1; l <= lmax; l++)
        for (int m = -l; m <= l; m++) {
            double in = 0;
            for (int k = 0; k < n; k++)
                if (L[k] == l && M[k] == m) in = A[k];
            double got = ulm[ts_val_lm(l, m)];
            if (fabs(got - in) > worst) worst = fabs(got - in);
            fprintf(out, "%d,%d,%d,%d,%.6e,%.6e,%.3e\n", nshell, (int)v.m.nv, l, m, in, got, fabs(got - in));
        }
    fprintf(stderr, "synthetic nshell %d: R %.6f (input %.1f), max |u_lm - input| = %.3e over l <= %d\n", nshell, Rest,
            R, worst, lmax);
    free(ulm);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    return 0;
}

/* ---- estimator: synthetic Milner-Safran ensembles --------------------------------------------- */

static int default_lmax(int32_t nv);

static int cmd_estimator(const options *o, FILE *out)
{
    static const double sb[] = {0.0, 10.0};
    const int nshell = o->n_nshell ? o->nshell[0] : 10;
    const double kappa = o->n_kappa ? o->kappa[0] : 20.0;
    const int nsamples = o->sweeps > 0 ? (int)o->sweeps : 400;
    fprintf(out, "nshell,nv,mesh,kappa_true,sigmabar_true,lgen,lmin,lmax,nsamples,kappa_fit,ratio,sigmabar_fit\n");
    for (int variant = 0; variant < 2; variant++)
        for (int q = 0; q < 2; q++) {
            ts_params p;
            ts_val_passive_params(&p, nshell, kappa, TS_SCHEME_COTAN);
            ts_rng *rng = ts_rng_create(o->seed);
            ts_vesicle v;
            if (!rng || ts_vesicle_create(&v, &p, rng) != 0) {
                ts_rng_destroy(rng);
                return 1;
            }
            if (variant == 1) /* vertex directions of an equilibrated vesicle */
                for (int s = 0; s < 40000; s++) ts_sweep(&v, rng);
            ts_val_project_sphere(&v, 1.0);
            ts_vesicle_refresh(&v);
            const double R = 1.3 / ts_val_mean_bond(&v);
            ts_val_project_sphere(&v, R);
            const int lmax = o->lmax ? o->lmax : default_lmax(v.m.nv);
            const int lgen = (int)floor(sqrt((double)v.m.nv)); /* up to the mesh resolution: aliasing included */
            double *P = calloc((size_t)lmax + 1, sizeof *P);
            if (!P || ts_val_synthetic_ensemble(&v, R, kappa, sb[q], lgen, lmax, nsamples, rng, P) != 0) {
                fprintf(stderr, "ts_validate: synthetic ensemble failed (out of memory)\n");
                free(P);
                ts_vesicle_free(&v);
                ts_rng_destroy(rng);
                return 1;
            }
            double kf = NAN, bf = NAN;
            ts_val_fit_kappa(P, o->lmin, lmax, &kf, &bf);
            fprintf(out, "%d,%d,%s,%g,%g,%d,%d,%d,%d,%.5f,%.5f,%.4f\n", nshell, (int)v.m.nv, variant ? "thermal" : "regular",
                    kappa, sb[q], lgen, o->lmin, lmax, nsamples, kf, kf / kappa, bf / kf);
            fflush(out);
            fprintf(stderr, "estimator nshell %d %s sigmabar %g: kappa_fit/kappa = %.4f, sigmabar_fit %.3f\n", nshell,
                    variant ? "thermal" : "regular", sb[q], kf / kappa, bf / kf);
            free(P);
            ts_vesicle_free(&v);
            ts_rng_destroy(rng);
        }
    return 0;
}

/* ---- kappa -------------------------------------------------------------------------------------- */

static int default_lmax(int32_t nv)
{
    int l = (int)floor(sqrt((double)nv) / 3.0);
    return l > 12 ? 12 : (l < 4 ? 4 : l);
}

/* One kappa run (scheme sc, input modulus kappa_in): the CSV row to out, the spectrum rows to spec and
 * the time series to trace when these are open. Everything it allocates is freed on every return. */
static int kappa_one(const options *o, const ts_val_scheme *sc, double kappa_in, FILE *out, FILE *spec, FILE *trace)
{
    const int nshell = o->n_nshell ? o->nshell[0] : 10;
    const long sweeps = o->sweeps > 0 ? o->sweeps : 200000, equil = o->equil >= 0 ? o->equil : 40000;
    const long every = o->every > 0 ? o->every : 10;
    int rc = 1;
    ts_rng *rng = NULL;
    ts_vesicle v;
    bool have_v = false;
    double *P = NULL, *ulm = NULL, *series = NULL, *mean = NULL, *bm = NULL, *bk = NULL, *bb = NULL, *bP = NULL,
           *tcum = NULL;
    ts_params p;
    if (run_params(o, &p, nshell, kappa_in, sc->id) != 0) goto done;
    /* the membrane's modulus (species 0 of a tape; p.kappa of the built-in parameters) */
    const double kappa = p.nspecies > 0 ? p.species[0].kappa : p.kappa;
    const int nshell_run = p.nshell;
    rng = ts_rng_create(o->seed);
    if (!rng || ts_vesicle_create(&v, &p, rng) != 0) goto done;
    have_v = true;
    if (o->start_bond > 0) ts_val_start_on_sphere(&v, o->start_bond);
    const int lmax = o->lmax ? o->lmax : default_lmax(v.m.nv), lmin = o->lmin;
    if (lmax <= lmin) {
        fprintf(stderr, "ts_validate: lmax must exceed lmin\n");
        goto done;
    }
    const long ns = sweeps / every;
    P = calloc((size_t)ns * (size_t)(lmax + 1), sizeof *P);
    ulm = calloc((size_t)ts_val_nlm(lmax), sizeof *ulm);
    series = calloc((size_t)ns, sizeof *series);
    mean = calloc((size_t)(lmax + 1), sizeof *mean);
    bm = calloc((size_t)(lmax + 1), sizeof *bm);
    bk = calloc((size_t)o->blocks, sizeof *bk);
    bb = calloc((size_t)o->blocks, sizeof *bb);
    bP = calloc((size_t)o->blocks * (size_t)(lmax + 1), sizeof *bP);
    tcum = calloc((size_t)ns, sizeof *tcum);
    if (!P || !ulm || !series || !mean || !bm || !bk || !bb || !bP || !tcum) {
        fprintf(stderr, "ts_validate: out of memory\n");
        goto done;
    }
    for (long s = 0; s < equil; s++) ts_sweep(&v, rng);
    ts_counters c0 = v.count;
    double tcpu = 0, sumR = 0;
    long got = 0;
    for (long s = 1; s <= ns * every; s++) {
        double t0 = ts_val_cpu_seconds();
        ts_sweep(&v, rng);
        tcpu += ts_val_cpu_seconds() - t0;
        if (s % every == 0) {
            double R = ts_val_shape_coefficients(&v, lmax, ulm);
            if (R < 0) {
                fprintf(stderr, "ts_validate: shape coefficients failed (out of memory)\n");
                goto done;
            }
            sumR += R;
            ts_val_power(lmax, ulm, P + (size_t)got * (lmax + 1));
            series[got] = P[(size_t)got * (lmax + 1) + 2];
            tcum[got] = tcpu; /* CPU of the sweeps up to this sample, for the per-block timings */
            if (trace) {
                const double *pl = P + (size_t)got * (lmax + 1);
                double rv = v.volume / (4 * PI / 3 * pow(v.total_area / (4 * PI), 1.5));
                fprintf(trace, "%s,%g,%ld,%.6f,%.6f,%.6f,%.6f", sc->name, kappa, s, v.total_area, v.volume, rv, R);
                for (int l = 2; l <= 6; l++) fprintf(trace, ",%.6e", l <= lmax ? pl[l] : NAN);
                fputc('\n', trace);
            }
            got++;
        }
        if (s % (sweeps / 10 > 0 ? sweeps / 10 : 1) == 0)
            fprintf(stderr, "kappa %s k=%g nshell %d: %ld/%ld sweeps\n", sc->name, kappa, nshell_run, s, sweeps);
    }
    double acc_v = (double)(v.count.vertex_result[TS_MOVE_ACCEPTED] - c0.vertex_result[TS_MOVE_ACCEPTED]) /
                   (double)(v.count.vertex_attempts - c0.vertex_attempts);
    double acc_f = (double)(v.count.flip_result[TS_MOVE_ACCEPTED] - c0.flip_result[TS_MOVE_ACCEPTED]) /
                   (double)(v.count.flip_attempts - c0.flip_attempts);
    /* full-sample fit */
    for (long s = 0; s < got; s++)
        for (int l = 0; l <= lmax; l++) mean[l] += P[(size_t)s * (lmax + 1) + l] / (double)got;
    double kfit = NAN, bfit = NAN;
    if (ts_val_fit_kappa(mean, lmin, lmax, &kfit, &bfit) != 0) fprintf(stderr, "ts_validate: fit failed\n");
    /* blocks */
    const long per = got / o->blocks;
    double sk = 0, skk = 0, sb = 0, sbb = 0, ss = 0, sss = 0;
    for (int bl = 0; bl < o->blocks; bl++) {
        for (int l = 0; l <= lmax; l++) bm[l] = 0;
        for (long s = bl * per; s < (bl + 1) * per; s++)
            for (int l = 0; l <= lmax; l++) bm[l] += P[(size_t)s * (lmax + 1) + l] / (double)per;
        memcpy(bP + (size_t)bl * (lmax + 1), bm, sizeof(double) * (size_t)(lmax + 1));
        double kb = NAN, b = NAN;
        ts_val_fit_kappa(bm, lmin, lmax, &kb, &b);
        bk[bl] = kb;
        bb[bl] = b;
        sk += kb, skk += kb * kb, sb += b, sbb += b * b, ss += b / kb, sss += (b / kb) * (b / kb);
    }
    const double nb = o->blocks;
    /* CPU per sweep of each block of sweeps (the repeats of this run's timing): fastest and slowest */
    double cpu_bmin = NAN, cpu_bmax = NAN;
    for (int bl = 0; bl < o->blocks && per > 0; bl++) {
        const double t = (tcum[(bl + 1) * per - 1] - (bl > 0 ? tcum[bl * per - 1] : 0)) / (double)(per * every);
        if (!(t >= cpu_bmin)) cpu_bmin = t;
        if (!(t <= cpu_bmax)) cpu_bmax = t;
    }
    double kerr = sqrt(fmax(0, (skk - sk * sk / nb) / (nb - 1)) / nb);
    double berr = sqrt(fmax(0, (sbb - sb * sb / nb) / (nb - 1)) / nb);
    double serr = sqrt(fmax(0, (sss - ss * ss / nb) / (nb - 1)) / nb);
    double tau = ts_val_tau_int(series, (size_t)got) * (double)every;
    fprintf(out, "%s,%d,%d,%g,%ld,%ld,%ld,%ld,%d,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.1f,%.5f,%.5f,%.5f,%.6e,%llu,"
                 "%.6e,%.6e\n",
            sc->name, nshell_run, (int)v.m.nv, kappa, sweeps, equil, every, got, lmin, lmax, kfit, kerr, kfit / kappa,
            kerr / kappa, bfit, berr, bfit / kfit, serr, tau, sumR / (double)got, acc_v, acc_f,
            tcpu / (double)(ns * every), (unsigned long long)o->seed, cpu_bmin, cpu_bmax);
    fflush(out);
    fprintf(stderr, "kappa %s k=%g nshell %d: kappa_fit = %.3f +- %.3f (ratio %.3f +- %.3f), sigmabar %.2f, "
                    "tau(P2) %.0f sweeps\n",
            sc->name, kappa, nshell_run, kfit, kerr, kfit / kappa, kerr / kappa, bfit / kfit, tau);
    if (spec) {
        for (int l = 0; l <= lmax; l++) {
            double s1 = 0, s2 = 0;
            for (int bl = 0; bl < o->blocks; bl++) {
                double x = bP[(size_t)bl * (lmax + 1) + l];
                s1 += x, s2 += x * x;
            }
            double perr = sqrt(fmax(0, (s2 - s1 * s1 / nb) / (nb - 1)) / nb);
            double X = (double)(l - 1) * l * (l + 1) * (l + 2), Z = (double)(l - 1) * (l + 2);
            double fit = kfit * X + bfit * Z;
            fprintf(spec, "%s,%d,%g,%d,%.6e,%.6e,%.6e,%.6e,%.5f,%llu\n", sc->name, nshell_run, kappa, l, mean[l], perr,
                    mean[l] > 0 ? 1 / mean[l] : NAN, fit, l >= 2 ? mean[l] * fit : NAN, (unsigned long long)o->seed);
        }
        fflush(spec);
    }
    rc = 0;
done:
    free(mean), free(bm), free(bk), free(bb), free(bP), free(P), free(ulm), free(series), free(tcum);
    if (have_v) ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    return rc;
}

static int cmd_kappa(const options *o, FILE *out)
{
    static const double defk[] = {10, 20};
    const double *ks = o->n_kappa ? o->kappa : defk;
    /* with a tape and no --kappa: the tape's own kappa, once */
    const int nk = o->n_kappa ? o->n_kappa : (o->tape ? 1 : 2);
    FILE *spec = NULL, *trace = NULL;
    int rc = 1;
    if (o->spectrum) {
        spec = fopen(o->spectrum, "w");
        if (!spec) {
            fprintf(stderr, "ts_validate: cannot write %s: %s\n", o->spectrum, strerror(errno));
            goto done;
        }
        fprintf(spec, "scheme,nshell,kappa_true,l,P,P_err,inv_P,inv_P_fit,equipartition,seed\n");
    }
    if (o->trace) {
        trace = fopen(o->trace, "w");
        if (!trace) {
            fprintf(stderr, "ts_validate: cannot write %s: %s\n", o->trace, strerror(errno));
            goto done;
        }
        fprintf(trace, "scheme,kappa_true,sweep,area,volume,reduced_volume,R,P2,P3,P4,P5,P6\n");
    }
    fprintf(out, "scheme,nshell,nv,kappa_true,sweeps,equil,every,nsamples,lmin,lmax,kappa_fit,kappa_err,ratio,ratio_err,"
                 "b_fit,b_err,sigma_bar,sigma_bar_err,tau_P2_sweeps,mean_R,acc_vertex,acc_flip,cpu_s_per_sweep,seed,"
                 "cpu_block_min,cpu_block_max\n");
    for (int k = 0; k < ts_val_nschemes; k++) {
        if (!scheme_selected(o, k)) continue;
        for (int q = 0; q < nk; q++)
            if (kappa_one(o, &ts_val_schemes[k], ks[q], out, spec, trace) != 0) goto done;
    }
    rc = 0;
done:
    if (spec && fclose(spec) != 0) rc = 1;
    if (trace && fclose(trace) != 0) rc = 1;
    return rc;
}

/* ---- equilibrium -------------------------------------------------------------------------------- */

typedef struct replica {
    double *E, *A, *accv, *accf; /* per sweep */
    long n;
    double cpu;
} replica;

static int run_replica(const ts_params *p, uint64_t seed, double start_bond, long equil, long sweeps, replica *r)
{
    ts_rng *rng = ts_rng_create(seed);
    ts_vesicle v;
    if (!rng || ts_vesicle_create(&v, p, rng) != 0) {
        ts_rng_destroy(rng);
        return -1;
    }
    if (start_bond > 0) ts_val_start_on_sphere(&v, start_bond);
    r->E = calloc((size_t)sweeps, sizeof(double));
    r->A = calloc((size_t)sweeps, sizeof(double));
    r->accv = calloc((size_t)sweeps, sizeof(double));
    r->accf = calloc((size_t)sweeps, sizeof(double));
    if (!r->E || !r->A || !r->accv || !r->accf) { /* the caller frees the arrays */
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
        return -1;
    }
    for (long s = 0; s < equil; s++) ts_sweep(&v, rng);
    double t0 = ts_val_cpu_seconds();
    for (long s = 0; s < sweeps; s++) {
        ts_counters c = v.count;
        ts_sweep(&v, rng);
        ts_energy e;
        ts_energy_sum(&v, &e);
        r->E[s] = e.total;
        r->A[s] = v.total_area;
        r->accv[s] = (double)(v.count.vertex_result[TS_MOVE_ACCEPTED] - c.vertex_result[TS_MOVE_ACCEPTED]) /
                     (double)(v.count.vertex_attempts - c.vertex_attempts);
        r->accf[s] = (double)(v.count.flip_result[TS_MOVE_ACCEPTED] - c.flip_result[TS_MOVE_ACCEPTED]) /
                     (double)(v.count.flip_attempts - c.flip_attempts);
        if ((s + 1) % (sweeps / 5 > 0 ? sweeps / 5 : 1) == 0)
            fprintf(stderr, "equilibrium seed %llu: %ld/%ld sweeps\n", (unsigned long long)seed, s + 1, sweeps);
    }
    r->cpu = (ts_val_cpu_seconds() - t0) / (double)sweeps;
    r->n = sweeps;
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    return 0;
}

/* Mean and its error: the larger of the autocorrelation-time estimate sigma sqrt(2 tau / n) and the
 * standard error of 10 consecutive block means (which also sees correlations slower than the
 * automatic window of ts_val_tau_int, such as the slow size mode of a free vesicle). *tau is the
 * effective autocorrelation time, the larger of tau_int and the one the block error implies. */
static void mean_err(const double *x, size_t n, double *m, double *err, double *tau)
{
    *m = ts_val_mean(x, n);
    double s2 = 0;
    for (size_t i = 0; i < n; i++) s2 += (x[i] - *m) * (x[i] - *m);
    s2 /= (double)(n > 1 ? n - 1 : 1);
    *tau = ts_val_tau_int(x, n);
    double e_tau = sqrt(s2 * 2 * *tau / (double)n);
    const size_t nb = 10, per = n / nb;
    double b1 = 0, b2 = 0;
    for (size_t b = 0; b < nb && per > 0; b++) {
        double bm = ts_val_mean(x + b * per, per);
        b1 += bm, b2 += bm * bm;
    }
    double e_blk = per > 0 ? sqrt(fmax(0, (b2 - b1 * b1 / nb) / (nb - 1)) / nb) : 0;
    *err = fmax(e_tau, e_blk);
    /* the effective autocorrelation time that this error implies, so that n / (2 tau) is the
     * effective sample size used by the KS test */
    if (s2 > 0) *tau = fmax(*tau, (double)n * *err * *err / (2 * s2));
}

static void row(FILE *out, const char *head, const char *test, const char *what, double a, double ea, double b,
                double eb, double stat, const char *statname, double thr, bool pass)
{
    fprintf(out, "%s,%s,%s,%.6g,%.3g,%.6g,%.3g,%s,%.4g,%.4g,%s\n", head, test, what, a, ea, b, eb, statname, stat, thr,
            pass ? "yes" : "no");
}

static int cmd_equilibrium(const options *o, FILE *out)
{
    const int nshell = o->n_nshell ? o->nshell[0] : 10;
    const double kappa = o->n_kappa ? o->kappa[0] : 20.0;
    const long sweeps = o->sweeps > 0 ? o->sweeps : 100000, equil = o->equil >= 0 ? o->equil : 40000;
    fprintf(out, "scheme,nshell,kappa,sweeps,equil,test,what,a,a_err,b,b_err,statistic,value,threshold,pass\n");
    int failed = 0;
    for (int k = 0; k < ts_val_nschemes; k++) {
        if (!scheme_selected(o, k)) continue;
        const ts_val_scheme *sc = &ts_val_schemes[k];
        ts_params p;
        if (run_params(o, &p, nshell, kappa, sc->id) != 0) return 1;
        replica r[2];
        memset(r, 0, sizeof r);
        for (int q = 0; q < 2; q++)
            if (run_replica(&p, o->seed + (uint64_t)q, o->start_bond, equil, sweeps, &r[q]) != 0) {
                fprintf(stderr, "ts_validate: replica %d failed (out of memory)\n", q + 1);
                for (int j = 0; j < 2; j++) free(r[j].E), free(r[j].A), free(r[j].accv), free(r[j].accf);
                return 1;
            }
        char head[128];
        snprintf(head, sizeof head, "%s,%d,%g,%ld,%ld", sc->name, p.nshell,
                 p.nspecies > 0 ? p.species[0].kappa : p.kappa, sweeps, equil);
        double m[2], e[2], tau[2];
        for (int q = 0; q < 2; q++) {
            mean_err(r[q].E, (size_t)r[q].n, &m[q], &e[q], &tau[q]);
            row(out, head, "energy_tau", q ? "replica 2 (a = tau; b = effective n)" : "replica 1 (a = tau; b = effective n)", tau[q], 0,
                (double)r[q].n / (2 * tau[q]), 0,
                tau[q], "tau_sweeps", 0, true);
        }
        double z = (m[0] - m[1]) / sqrt(e[0] * e[0] + e[1] * e[1]);
        row(out, head, "energy_mean", "replica 1 vs 2", m[0], e[0], m[1], e[1], z, "z", 3, fabs(z) < 3);
        failed += !(fabs(z) < 3);
        double D = ts_val_ks_statistic(r[0].E, (size_t)r[0].n, r[1].E, (size_t)r[1].n);
        double n1 = (double)r[0].n / (2 * tau[0]), n2 = (double)r[1].n / (2 * tau[1]);
        double pks = ts_val_ks_pvalue(D, n1, n2);
        row(out, head, "energy_ks", "replica 1 vs 2 (a = D; b = effective n)", D, 0, n1 * n2 / (n1 + n2), 0, pks, "p",
            0.01, pks > 0.01);
        failed += !(pks > 0.01);
        /* membrane area: the slow size mode (diagnostic: its autocorrelation time; replica means) */
        {
            double ma[2], ea[2], ta[2];
            for (int q = 0; q < 2; q++) mean_err(r[q].A, (size_t)r[q].n, &ma[q], &ea[q], &ta[q]);
            double za = (ma[0] - ma[1]) / hypot(ea[0], ea[1]);
            row(out, head, "area_mean", "replica 1 vs 2", ma[0], ea[0], ma[1], ea[1], za, "z", 3, fabs(za) < 3);
            failed += !(fabs(za) < 3);
            row(out, head, "area_tau", "replica 1 and 2 (sweeps)", ta[0], 0, ta[1], 0, 0, "-", 0, true);
        }
        /* acceptance rates: first half against second half, and replica against replica */
        for (int mv = 0; mv < 2; mv++) {
            double ma[2][2], ea[2][2], ta;
            for (int q = 0; q < 2; q++) {
                const double *x = mv ? r[q].accf : r[q].accv;
                size_t h = (size_t)r[q].n / 2;
                mean_err(x, h, &ma[q][0], &ea[q][0], &ta);
                mean_err(x + h, h, &ma[q][1], &ea[q][1], &ta);
                double zz = (ma[q][0] - ma[q][1]) / sqrt(ea[q][0] * ea[q][0] + ea[q][1] * ea[q][1]);
                char what[64];
                snprintf(what, sizeof what, "replica %d first vs second half", q + 1);
                row(out, head, mv ? "acc_flip_halves" : "acc_vertex_halves", what, ma[q][0], ea[q][0], ma[q][1],
                    ea[q][1], zz, "z", 3, fabs(zz) < 3);
                failed += !(fabs(zz) < 3);
            }
            double a0 = 0.5 * (ma[0][0] + ma[0][1]), a1 = 0.5 * (ma[1][0] + ma[1][1]);
            double e0 = 0.5 * hypot(ea[0][0], ea[0][1]), e1 = 0.5 * hypot(ea[1][0], ea[1][1]);
            double zz = (a0 - a1) / hypot(e0, e1);
            row(out, head, mv ? "acc_flip_replicas" : "acc_vertex_replicas", "replica 1 vs 2", a0, e0, a1, e1, zz, "z",
                3, fabs(zz) < 3);
            failed += !(fabs(zz) < 3);
        }
        row(out, head, "cpu", "seconds per sweep (replica 1 and 2)", r[0].cpu, 0, r[1].cpu, 0, 0, "-", 0, true);
        fflush(out);
        fprintf(stderr, "equilibrium %s: <E> %.2f +- %.2f vs %.2f +- %.2f (z %.2f), KS D %.4f p %.3f, tau %.1f/%.1f\n",
                sc->name, m[0], e[0], m[1], e[1], z, D, pks, tau[0], tau[1]);
        for (int q = 0; q < 2; q++) free(r[q].E), free(r[q].A), free(r[q].accv), free(r[q].accf);
    }
    if (failed) fprintf(stderr, "equilibrium: %d check(s) outside their threshold\n", failed);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "ulm2")) return ts_val_cmd_ulm2(argc - 1, argv + 1);
    options o;
    if (parse_args(argc, argv, &o) != 0) {
        usage(stderr);
        return 2;
    }
    FILE *out = stdout;
    if (o.out) {
        out = fopen(o.out, "w");
        if (!out) {
            fprintf(stderr, "ts_validate: cannot write %s: %s\n", o.out, strerror(errno));
            return 1;
        }
    }
    int rc;
    if (!strcmp(o.cmd, "sphere")) rc = cmd_sphere(&o, out);
    else if (!strcmp(o.cmd, "cylinder")) rc = cmd_cylinder(&o, out);
    else if (!strcmp(o.cmd, "synthetic")) rc = cmd_synthetic(&o, out);
    else if (!strcmp(o.cmd, "estimator")) rc = cmd_estimator(&o, out);
    else if (!strcmp(o.cmd, "kappa")) rc = cmd_kappa(&o, out);
    else if (!strcmp(o.cmd, "equilibrium")) rc = cmd_equilibrium(&o, out);
    else if (!strcmp(o.cmd, "schemes")) {
        rc = 0;
        for (int k = 0; k < ts_val_nschemes; k++)
            if (fprintf(out, "%s\n", ts_val_schemes[k].name) < 0) rc = 1;
    } else if (!strcmp(o.cmd, "failmap"))
        rc = ts_val_cmd_failmap(o.scheme, o.n_nshell ? o.nshell[0] : 10, o.sweeps > 0 ? o.sweeps : 2000, o.seed, out);
    else if (!strcmp(o.cmd, "scene"))
        rc = ts_val_cmd_scene(o.tape, o.scheme, o.nshell, o.n_nshell, o.sweeps > 0 ? o.sweeps : 4000,
                              o.every > 0 ? o.every : 20, o.blocks, o.seed_given, o.seed, o.replicas, out);
    else {
        fprintf(stderr, "ts_validate: unknown command '%s'\n", o.cmd);
        usage(stderr);
        rc = 2;
    }
    if (out != stdout && fclose(out) != 0) rc = rc ? rc : 1;
    return rc;
}
