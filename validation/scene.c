/* SPDX-License-Identifier: GPL-3.0-or-later
 * ts_validate scene: a scene of the paper (a tape of examples/) at a chosen nshell and curvature
 * scheme, run for a fixed short protocol, with the size-independent shape and cluster measures that
 * docs/scenes.md compares against the nshell-30 cotangent (REF) run.
 *
 * The tape is read with the overrides nshell=N, curvature_scheme=NAME and random_seed=S, as
 * `trisurf --tape T -c ...` would (so species given as fractions scale with N); a flat substrate's
 * z_adhesion is scaled by N_shell / nshell of the tape, because the tapes place it just below the
 * bottom apex of the initial bipyramid, at -nshell z0. The run mirrors trisurf's run loop (src/app/main.c)
 * with outer iterations of `every` sweeps: create, centre, set the constraint targets; per outer
 * iteration the conversions due, the sweeps, centring, V0/A0 follow the state when their constraint is
 * off. A conversion at the tape's outer iteration k of I = inititer + iterations happens at sweep
 * round(k / I * sweeps) (to a multiple of every): at the same fraction of the protocol as of the tape's
 * run. After each outer iteration one sample: gyration eigenvalues and CMC clusters. The samples of
 * the second half are averaged, with the standard error of `blocks` consecutive block means. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clusters.h"
#include "population.h"
#include "rng.h"
#include "sweep.h"
#include "tape.h"
#include "valid.h"
#include "vesicle.h"

int ts_val_cmd_scene(const char *tape, const char *scheme, const int *nshell, int n_nshell, long sweeps, long every,
                     int blocks, int seed_given, uint64_t seed, int replicas, FILE *out);

enum { M_L1, M_L2, M_L3, M_RG2N, M_MEAN, M_LARGEST, M_WMEAN, M_N };
static const char *const mname[M_N] = {"l1", "l2", "l3", "rg2_per_n", "mean_cluster", "largest_frac", "wmean_cluster"};

typedef struct scene_run {
    double mean[M_N], err[M_N];
    int32_t nv, ncmc;
    long samples_used;
    double cpu_per_sweep, acc_vertex, acc_flip;
    int converted; /* vertices converted by the tape's conversions */
} scene_run;

/* Mean of the second-half samples and the standard error of `blocks` consecutive block means. */
static void block_mean(const double *x, long n, int blocks, double *m, double *err)
{
    *m = ts_val_mean(x, (size_t)n);
    const long per = n / blocks;
    if (per < 1) {
        *err = NAN;
        return;
    }
    double b1 = 0, b2 = 0;
    for (int b = 0; b < blocks; b++) {
        double bm = ts_val_mean(x + (long)b * per, (size_t)per);
        b1 += bm, b2 += bm * bm;
    }
    *err = sqrt(fmax(0, (b2 - b1 * b1 / blocks) / (blocks - 1)) / blocks);
}

static int scene_run_one(const ts_params *p0, long sweeps, long every, int blocks, scene_run *r)
{
    ts_params p = *p0;
    ts_rng *rng = ts_rng_create(p.seed);
    ts_vesicle v;
    memset(&v, 0, sizeof v);
    if (!rng || ts_vesicle_create(&v, &p, rng) != 0) {
        ts_rng_destroy(rng);
        return -1;
    }
    const long nsamp = sweeps / every;
    const int32_t nv = v.m.nv;
    double *x[M_N];
    int32_t *ws = malloc(sizeof(int32_t) * (size_t)ts_clusters_workspace_len(nv));
    int fail = !ws;
    for (int k = 0; k < M_N; k++) fail |= !(x[k] = calloc((size_t)nsamp, sizeof(double)));
    if (fail || ts_center(&v) != 0) goto bad;
    ts_vesicle_set_targets(&v);
    /* conversions: the tape's outer iteration -> the same fraction of this protocol */
    long conv_sweep[TS_MAX_CONVERSIONS];
    const long total_it = p.inititer + p.iterations;
    for (int q = 0; q < p.nconversions; q++) {
        double frac = total_it > 0 ? (double)p.conversion[q].at_iteration / (double)total_it : 0.0;
        conv_sweep[q] = every * (long)floor(frac * (double)nsamp + 0.5);
    }
    r->converted = 0;
    const ts_counters c0 = v.count;
    double cpu = 0;
    for (long s = 0; s < nsamp; s++) {
        for (int q = 0; q < p.nconversions; q++) {
            if (conv_sweep[q] != s * every) continue;
            const ts_conversion *cv = &v.p.conversion[q];
            int32_t k = ts_population_convert(&v, cv->from, cv->to, cv->fraction, rng);
            if (k < 0) goto bad;
            r->converted += k;
        }
        double t0 = ts_val_cpu_seconds();
        for (long k = 0; k < every; k++) ts_sweep(&v, rng);
        cpu += ts_val_cpu_seconds() - t0;
        if (ts_center(&v) != 0) goto bad;
        if (v.p.constvol == 0) v.V0 = v.volume;
        if (v.p.constarea == 0) v.A0 = v.total_area;
        double lam[3];
        if (ts_gyration_eigen(&v, lam) != 0) goto bad;
        const double sum = lam[0] + lam[1] + lam[2];
        ts_cluster_stats cs;
        ts_clusters(&v.m, v.species, ws, &cs);
        x[M_L1][s] = lam[0] / sum;
        x[M_L2][s] = lam[1] / sum;
        x[M_L3][s] = lam[2] / sum;
        x[M_RG2N][s] = sum / nv;
        x[M_MEAN][s] = cs.mean;
        x[M_LARGEST][s] = cs.ncmc ? (double)cs.largest / cs.ncmc : 0.0;
        x[M_WMEAN][s] = cs.weight_mean;
        r->ncmc = cs.ncmc;
    }
    const long h = nsamp / 2;
    for (int k = 0; k < M_N; k++) block_mean(x[k] + h, nsamp - h, blocks, &r->mean[k], &r->err[k]);
    r->samples_used = nsamp - h;
    r->nv = nv;
    r->cpu_per_sweep = cpu / (double)(nsamp * every);
    r->acc_vertex = (double)(v.count.vertex_result[TS_MOVE_ACCEPTED] - c0.vertex_result[TS_MOVE_ACCEPTED]) /
                    (double)(v.count.vertex_attempts - c0.vertex_attempts);
    r->acc_flip = (double)(v.count.flip_result[TS_MOVE_ACCEPTED] - c0.flip_result[TS_MOVE_ACCEPTED]) /
                  (double)(v.count.flip_attempts - c0.flip_attempts);
    for (int k = 0; k < M_N; k++) free(x[k]);
    free(ws);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    return 0;
bad:
    for (int k = 0; k < M_N; k++) free(x[k]);
    free(ws);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    return -1;
}

/* The scene's name: the tape's file name without folder and ".tape". */
static void scene_name(const char *path, char *buf, size_t size)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    snprintf(buf, size, "%s", b);
    size_t n = strlen(buf);
    if (n > 5 && !strcmp(buf + n - 5, ".tape")) buf[n - 5] = 0;
}

int ts_val_cmd_scene(const char *tape, const char *scheme, const int *nshell, int n_nshell, long sweeps, long every,
                     int blocks, int seed_given, uint64_t seed, int replicas, FILE *out)
{
    if (!tape) {
        fprintf(stderr, "ts_validate scene: --tape FILE is required\n");
        return 2;
    }
    if (every < 1 || sweeps < 2 * every * blocks) {
        fprintf(stderr, "ts_validate scene: need sweeps >= 2 * every * blocks (%ld < 2 * %ld * %d)\n", sweeps, every,
                blocks);
        return 2;
    }
    ts_tape t;
    if (ts_tape_load(tape, NULL, &t, stderr) != TS_TAPE_OK) return 1;
    const ts_params base = t.p;
    ts_tape_clear(&t);
    const uint64_t seed0 = seed_given ? seed : base.seed;
    if (seed0 == 0) {
        fprintf(stderr, "ts_validate scene: the tape's random_seed is 0 (clock): give --seed\n");
        return 2;
    }
    if (base.adhesion_on && (base.adhesion_model == TS_ADH_SPHERE || base.adhesion_model == TS_ADH_CYLINDER))
        fprintf(stderr, "ts_validate scene: note: z_adhesion is scaled with nshell, adhesion_radius is not\n");
    char name[256];
    scene_name(tape, name, sizeof name);
    fprintf(out, "tape,nshell,nv,scheme,seed,sweeps,every,samples_used,ncmc");
    for (int k = 0; k < M_N; k++) fprintf(out, ",%s,%s_err", mname[k], mname[k]);
    fprintf(out, ",cpu_s_per_sweep,acc_vertex,acc_flip,converted\n");
    const int nn = n_nshell > 0 ? n_nshell : 1;
    for (int k = 0; k < ts_val_nschemes; k++) {
        const ts_val_scheme *sc = &ts_val_schemes[k];
        if (scheme && strcmp(scheme, sc->name)) continue;
        for (int q = 0; q < nn; q++) {
            const int ns = n_nshell > 0 ? nshell[q] : base.nshell;
            for (int rep = 0; rep < replicas; rep++) {
                const uint64_t sd = seed0 + (uint64_t)rep;
                char ov[512];
                int len = snprintf(ov, sizeof ov, "nshell=%d,curvature_scheme=%s,random_seed=%llu", ns, sc->name,
                                   (unsigned long long)sd);
                if (base.adhesion_on)
                    snprintf(ov + len, sizeof ov - (size_t)len, ",z_adhesion=%.10g",
                             base.z_adhesion * (double)ns / (double)base.nshell);
                if (ts_tape_load(tape, ov, &t, stderr) != TS_TAPE_OK) return 1;
                ts_params p = t.p;
                ts_tape_clear(&t);
                scene_run r;
                memset(&r, 0, sizeof r);
                if (scene_run_one(&p, sweeps, every, blocks, &r) != 0) {
                    fprintf(stderr, "ts_validate scene: %s nshell %d %s seed %llu: the run failed\n", name, ns,
                            sc->name, (unsigned long long)sd);
                    return 1;
                }
                fprintf(out, "%s,%d,%d,%s,%llu,%ld,%ld,%ld,%d", name, ns, (int)r.nv, sc->name,
                        (unsigned long long)sd, sweeps, every, r.samples_used, (int)r.ncmc);
                for (int m = 0; m < M_N; m++) fprintf(out, ",%.6g,%.3g", r.mean[m], r.err[m]);
                fprintf(out, ",%.5g,%.4f,%.4f,%d\n", r.cpu_per_sweep, r.acc_vertex, r.acc_flip, r.converted);
                fflush(out);
                fprintf(stderr,
                        "scene %s nshell %d %s seed %llu: l1 %.4f l2 %.4f l3 %.4f <N> %.3f largest %.3f, %.3g s/sweep\n",
                        name, ns, sc->name, (unsigned long long)sd, r.mean[M_L1], r.mean[M_L2], r.mean[M_L3],
                        r.mean[M_MEAN], r.mean[M_LARGEST], r.cpu_per_sweep);
            }
        }
    }
    return 0;
}
