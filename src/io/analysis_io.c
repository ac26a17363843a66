/* SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "analysis_io.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "measures.h"
#include "phase.h"
#include "restore_vtu.h"
#include "sweep.h"
#include "tape.h"
#include "timeseries.h"
#include "vesicle.h"
#include "vtu.h"

#define MAX_COLS 64
#define NAME_LEN 80

/* One number of a snapshot: a column of analysis.csv and, if summary, a measure of summary.csv. */
typedef struct col {
    char name[NAME_LEN];
    double value;
    bool integer;
    bool summary;
} col;

struct ts_analysis {
    char *outdir;
    ts_atomic_file fa, fc;
    long nsnap;
    /* the first snapshot's vesicle: every later one must match */
    int32_t nv;
    int nspecies;
    char species[TS_MAX_SPECIES][32];
    /* the summary measures, one series each */
    int nseries;
    char names[MAX_COLS][NAME_LEN];
    double *series[MAX_COLS];
    long long *sweeps;
    size_t cap;
    /* workspace */
    void *ws;
    ts_cluster_record *rec;
    int32_t rec_cap;
};

static void put_num(FILE *fp, double x, bool integer)
{
    if (isnan(x))
        fputs("nan", fp);
    else if (isinf(x))
        fputs(x > 0 ? "inf" : "-inf", fp);
    else if (integer)
        fprintf(fp, "%.0f", x);
    else
        fprintf(fp, "%.17g", x);
}

static void put_json_num(FILE *fp, double x, bool integer)
{
    if (!isfinite(x))
        fputs("null", fp);
    else
        put_num(fp, x, integer);
}

/* A CSV field: quoted (with doubled quotes) if it holds a comma, a quote or a line break. */
static void put_csv_string(FILE *fp, const char *s)
{
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, fp);
        return;
    }
    fputc('"', fp);
    for (; *s; s++) {
        if (*s == '"') fputc('"', fp);
        fputc(*s, fp);
    }
    fputc('"', fp);
}

static void put_json_string(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(fp, "\\%c", c);
        else if (c < 0x20)
            fprintf(fp, "\\u%04x", c);
        else
            fputc(c, fp);
    }
    fputc('"', fp);
}

/* A species name as part of a column name: letters, digits and '_' kept, anything else '_'. */
static void column_safe(char *dst, size_t size, const char *src)
{
    size_t k = 0;
    for (; *src && k + 1 < size; src++, k++) {
        char c = *src;
        dst[k] = ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_') ? c : '_';
    }
    dst[k] = 0;
}

static int add_col(col *c, int n, const char *name, double value, bool integer, bool summary)
{
    if (n >= MAX_COLS) return n;
    snprintf(c[n].name, sizeof c[n].name, "%s", name);
    c[n].value = value;
    c[n].integer = integer;
    c[n].summary = summary;
    return n + 1;
}

/* The columns of a snapshot after snapshot,iteration,sweeps (docs/analysis.md). */
static int snapshot_columns(const ts_vesicle *v, const ts_measures *m, const double lam[3], const ts_energy *e,
                            col *c)
{
    int n = 0;
    n = add_col(c, n, "vertices", v->m.nv, true, false);
    n = add_col(c, n, "volume", v->volume, false, true);
    n = add_col(c, n, "area", v->total_area, false, true);
    n = add_col(c, n, "lambda1", lam[0], false, true);
    n = add_col(c, n, "lambda2", lam[1], false, true);
    n = add_col(c, n, "lambda3", lam[2], false, true);
    n = add_col(c, n, "E_total", e->total, false, true);
    n = add_col(c, n, "E_bending", e->bending, false, false);
    n = add_col(c, n, "E_binding", e->binding, false, false);
    n = add_col(c, n, "E_adhesion", e->adhesion, false, false);
    n = add_col(c, n, "E_pressure", e->pressure, false, false);
    n = add_col(c, n, "E_stretching", e->stretching, false, false);
    n = add_col(c, n, "cmc", m->cl.ncmc, true, true);
    n = add_col(c, n, "cmc_clusters", m->cl.nclusters, true, true);
    n = add_col(c, n, "cmc_mean_cluster_size", m->cl.mean, false, true);
    n = add_col(c, n, "cmc_largest_cluster", m->cl.largest, true, true);
    n = add_col(c, n, "cmc_clusters_multi", m->nclusters_multi, true, false);
    n = add_col(c, n, "cmc_weighted_mean_cluster_size", m->cl.weight_mean, false, true);
    n = add_col(c, n, "cmc_largest_share", m->largest_share, false, false);
    n = add_col(c, n, "boundary_length", m->boundary_total, false, false);
    n = add_col(c, n, "lbar_p", m->lbar_p, false, true);
    n = add_col(c, n, "S", m->S, false, true);
    const int ns = v->p.nspecies < TS_MAX_SPECIES ? v->p.nspecies : TS_MAX_SPECIES;
    for (int a = 1; a < ns; a++)
        for (int b = a + 1; b < ns; b++) {
            char na[32], nb[32], name[NAME_LEN];
            column_safe(na, sizeof na, v->p.species[a].name);
            column_safe(nb, sizeof nb, v->p.species[b].name);
            snprintf(name, sizeof name, "S_%s_%s", na, nb);
            n = add_col(c, n, name, m->S_pair[a][b], false, true);
        }
    n = add_col(c, n, "adhered_fraction", m->adhered_fraction, false, true);
    n = add_col(c, n, "E_bending_bare", m->ebend_bare, false, true);
    n = add_col(c, n, "E_bending_cmc", m->ebend_cmc, false, true);
    return n;
}

static void clusters_header(FILE *fp, const ts_analysis *a)
{
    fputs("snapshot,iteration,sweeps,cluster,size", fp);
    for (int s = 1; s < a->nspecies; s++) {
        char name[32];
        column_safe(name, sizeof name, a->species[s]);
        fprintf(fp, ",n_%s", name);
    }
    fputs(",centroid_x,centroid_y,centroid_z,boundary_length,force_sum,force_x,force_y,force_z,force_norm,"
          "cmc_bonds,S\n",
          fp);
}

int ts_analysis_begin(ts_analysis **out, const char *outdir, FILE *err)
{
    *out = NULL;
    ts_analysis *a = calloc(1, sizeof *a);
    if (!a || !(a->outdir = strdup(outdir))) {
        free(a);
        if (err) fprintf(err, "trisurf analyze: error: out of memory\n");
        return TS_ANALYSIS_ENOMEM;
    }
    *out = a;
    return TS_ANALYSIS_OK;
}

static char *join(const char *dir, const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *s = malloc(n);
    if (s) snprintf(s, n, "%s/%s", dir, name);
    return s;
}

static int open_out(ts_analysis *a, ts_atomic_file *f, const char *name, FILE *err)
{
    char *path = join(a->outdir, name);
    if (!path) return TS_ANALYSIS_ENOMEM;
    int rc = ts_atomic_open(f, path, err);
    free(path);
    return rc == 0 ? TS_ANALYSIS_OK : TS_ANALYSIS_EIO;
}

static int grow(ts_analysis *a)
{
    if ((size_t)a->nsnap < a->cap) return 0;
    size_t cap = a->cap ? 2 * a->cap : 64;
    long long *sw = realloc(a->sweeps, cap * sizeof *sw);
    if (!sw) return -1;
    a->sweeps = sw;
    for (int k = 0; k < a->nseries; k++) {
        double *s = realloc(a->series[k], cap * sizeof *s);
        if (!s) return -1;
        a->series[k] = s;
    }
    a->cap = cap;
    return 0;
}

/* Sweeps done at the snapshot: the file's TimeValue (FieldData); else (iteration + 1) mcsweeps from
 * the <trisurf> iteration attribute; else from a name timestep_K.vtu, (inititer + K + 1) mcsweeps; else
 * -1 (unknown). */
static long long snapshot_sweeps(const ts_vtu_reader *r, const char *path, const ts_params *p, long *iteration)
{
    double *tv = NULL;
    size_t n = 0;
    int nc = 0;
    long long sweeps = -1;
    *iteration = -1;
    char *it = NULL;
    if (ts_vtu_attribute(r, "trisurf", "iteration", &it, NULL) == TS_VTU_OK) {
        char *end;
        long i = strtol(it, &end, 10);
        if (end != it && *end == 0) *iteration = i;
    }
    free(it);
    if (ts_vtu_array(r, "TimeValue", &tv, &n, &nc, NULL) == TS_VTU_OK && n >= 1 && isfinite(tv[0])) {
        sweeps = llround(tv[0]);
    } else if (*iteration >= 0) {
        sweeps = (long long)(*iteration + 1) * p->mcsweeps;
    } else {
        const char *base = strrchr(path, '/');
        base = base ? base + 1 : path;
        long k;
        char tail[8];
        if (sscanf(base, "timestep_%ld%7s", &k, tail) == 2 && strcmp(tail, ".vtu") == 0 && k >= 0) {
            *iteration = p->inititer + k;
            sweeps = (long long)(*iteration + 1) * p->mcsweeps;
        }
    }
    free(tv);
    return sweeps;
}

static int first_snapshot(ts_analysis *a, const ts_vesicle *v, const col *c, int ncol, FILE *err)
{
    a->nv = v->m.nv;
    a->nspecies = v->p.nspecies < TS_MAX_SPECIES ? v->p.nspecies : TS_MAX_SPECIES;
    for (int s = 0; s < a->nspecies; s++) snprintf(a->species[s], sizeof a->species[s], "%s", v->p.species[s].name);
    for (int k = 0; k < ncol; k++)
        if (c[k].summary) memcpy(a->names[a->nseries++], c[k].name, NAME_LEN);
    size_t ws = ts_measures_workspace_size(v->m.nv);
    a->ws = malloc(ws);
    a->rec_cap = v->m.nv;
    a->rec = malloc((size_t)a->rec_cap * sizeof *a->rec);
    if (!a->ws || !a->rec) return TS_ANALYSIS_ENOMEM;
    int rc = open_out(a, &a->fa, "analysis.csv", err);
    if (rc == TS_ANALYSIS_OK) rc = open_out(a, &a->fc, "clusters.csv", err);
    if (rc != TS_ANALYSIS_OK) return rc;
    fputs("snapshot,iteration,sweeps", a->fa.fp);
    for (int k = 0; k < ncol; k++) fprintf(a->fa.fp, ",%s", c[k].name);
    fputc('\n', a->fa.fp);
    clusters_header(a->fc.fp, a);
    return TS_ANALYSIS_OK;
}

/* Restore the snapshot at path with the tape embedded in it. Messages go to err. */
static int restore(const char *path, ts_vesicle *v, long *iteration, long long *sweeps, FILE *err)
{
    ts_vtu_reader *r = NULL;
    int vrc = ts_vtu_open(&r, path, err);
    if (vrc != TS_VTU_OK) return vrc == TS_VTU_ENOMEM ? TS_ANALYSIS_ENOMEM : vrc == TS_VTU_EIO ? TS_ANALYSIS_EIO : TS_ANALYSIS_EDATA;
    char *tape_text = NULL;
    if (ts_vtu_text(r, "tape", &tape_text, NULL) != TS_VTU_OK) {
        fprintf(err, "%s: error: the file has no <tape> element: its parameters (kappa, species, binding, force "
                     "model) are unknown, so its energies and clusters cannot be computed\n", path);
        ts_vtu_close(r);
        return TS_ANALYSIS_EDATA;
    }
    size_t nlen = strlen(path) + 16;
    char *name = malloc(nlen);
    if (!name) {
        free(tape_text);
        ts_vtu_close(r);
        return TS_ANALYSIS_ENOMEM;
    }
    snprintf(name, nlen, "%s <tape>", path);
    ts_tape tape;
    int trc = ts_tape_load_text(name, tape_text, NULL, &tape, err);
    free(tape_text);
    free(name);
    if (trc != TS_TAPE_OK) {
        fprintf(err, "%s: error: the tape embedded in the file cannot be read\n", path);
        ts_vtu_close(r);
        return TS_ANALYSIS_EDATA;
    }
    *sweeps = snapshot_sweeps(r, path, &tape.p, iteration);
    ts_vtu_close(r);
    memset(v, 0, sizeof *v);
    long vit = -1;
    int rrc = ts_restore_vtu(path, &tape.p, v, &vit, err);
    ts_tape_clear(&tape);
    if (rrc != TS_RESTORE_OK)
        return rrc == TS_RESTORE_EIO ? TS_ANALYSIS_EIO : rrc == TS_RESTORE_ENOMEM ? TS_ANALYSIS_ENOMEM : TS_ANALYSIS_EDATA;
    return TS_ANALYSIS_OK;
}

int ts_analysis_add(ts_analysis *a, const char *path, FILE *err)
{
    /* the notes of the tape and of the restore (ignored keys, derived species, N against nshell) are
     * shown for the first snapshot only; errors always */
    char *notes = NULL;
    size_t notes_len = 0;
    FILE *mem = open_memstream(&notes, &notes_len);
    if (!mem) return TS_ANALYSIS_ENOMEM;
    ts_vesicle v;
    long iteration = -1;
    long long sweeps = -1;
    int rrc = restore(path, &v, &iteration, &sweeps, mem);
    fclose(mem);
    if (err && notes && (rrc != TS_ANALYSIS_OK || a->nsnap == 0)) fputs(notes, err);
    free(notes);
    if (rrc != TS_ANALYSIS_OK) return rrc;

    int rc = TS_ANALYSIS_OK;
    if (a->nsnap > 0) {
        bool same = v.m.nv == a->nv && v.p.nspecies == a->nspecies;
        for (int s = 0; same && s < a->nspecies; s++) same = strcmp(v.p.species[s].name, a->species[s]) == 0;
        if (!same) {
            if (err)
                fprintf(err, "%s: error: not the same vesicle as the first snapshot (N = %d with %d species, the "
                             "first has N = %d with %d species): analyse one run at a time\n",
                        path, v.m.nv, v.p.nspecies, a->nv, a->nspecies);
            ts_vesicle_free(&v);
            return TS_ANALYSIS_EDATA;
        }
    }
    double lam[3];
    ts_energy e;
    ts_energy_sum(&v, &e);
    if (ts_gyration_eigen(&v, lam) != 0) lam[0] = lam[1] = lam[2] = NAN;
    col c[MAX_COLS];
    ts_measures m;
    if (a->nsnap == 0) {
        /* the column layout first (the workspace is sized from this vesicle) */
        memset(&m, 0, sizeof m);
        int ncol0 = snapshot_columns(&v, &m, lam, &e, c);
        rc = first_snapshot(a, &v, c, ncol0, err);
    }
    if (rc == TS_ANALYSIS_OK && grow(a) != 0) rc = TS_ANALYSIS_ENOMEM;
    if (rc != TS_ANALYSIS_OK) {
        ts_vesicle_free(&v);
        return rc;
    }
    int32_t nrec = ts_measures_compute(&v, a->ws, &m, a->rec, a->rec_cap);
    if (nrec > a->rec_cap) nrec = a->rec_cap;
    int ncol = snapshot_columns(&v, &m, lam, &e, c);

    FILE *fa = a->fa.fp, *fc = a->fc.fp;
    put_csv_string(fa, path);
    fprintf(fa, ",%ld,%lld", iteration, sweeps);
    int k = 0;
    for (int j = 0; j < ncol; j++) {
        fputc(',', fa);
        put_num(fa, c[j].value, c[j].integer);
        if (c[j].summary) a->series[k++][a->nsnap] = c[j].value;
    }
    fputc('\n', fa);
    for (int32_t q = 0; q < nrec; q++) {
        const ts_cluster_record *cr = &a->rec[q];
        put_csv_string(fc, path);
        fprintf(fc, ",%ld,%lld,%d,%d", iteration, sweeps, cr->id, cr->size);
        for (int s = 1; s < a->nspecies; s++) fprintf(fc, ",%d", cr->species_count[s]);
        const double num[] = {cr->centroid[0], cr->centroid[1], cr->centroid[2], cr->boundary, cr->force_sum,
                              cr->force_vec[0], cr->force_vec[1], cr->force_vec[2], cr->force_norm};
        for (size_t j = 0; j < sizeof num / sizeof num[0]; j++) {
            fputc(',', fc);
            put_num(fc, num[j], false);
        }
        fprintf(fc, ",%lld,", (long long)cr->cmc_bonds);
        put_num(fc, cr->S, false);
        fputc('\n', fc);
    }
    a->sweeps[a->nsnap] = sweeps;
    a->nsnap++;
    ts_vesicle_free(&v);
    if (ferror(fa) || ferror(fc)) {
        if (err) fprintf(err, "%s: error: cannot write: %s\n", a->fa.tmp, strerror(errno));
        return TS_ANALYSIS_EIO;
    }
    return TS_ANALYSIS_OK;
}

static void free_analysis(ts_analysis *a)
{
    for (int k = 0; k < a->nseries; k++) free(a->series[k]);
    free(a->sweeps);
    free(a->ws);
    free(a->rec);
    free(a->outdir);
    free(a);
}

void ts_analysis_abort(ts_analysis *a)
{
    if (!a) return;
    if (a->fa.fp) ts_atomic_abort(&a->fa);
    if (a->fc.fp) ts_atomic_abort(&a->fc);
    free_analysis(a);
}

static int series_index(const ts_analysis *a, const char *name)
{
    for (int k = 0; k < a->nseries; k++)
        if (strcmp(a->names[k], name) == 0) return k;
    return -1;
}

int ts_analysis_finish(ts_analysis *a, FILE *out, FILE *err)
{
    if (a->nsnap == 0) {
        if (err) fprintf(err, "trisurf analyze: error: no snapshots to analyse\n");
        ts_analysis_abort(a);
        return TS_ANALYSIS_EDATA;
    }
    ts_steady *st = calloc((size_t)a->nseries, sizeof *st);
    if (!st) {
        ts_analysis_abort(a);
        return TS_ANALYSIS_ENOMEM;
    }
    for (int k = 0; k < a->nseries; k++)
        if (ts_steady_state(a->series[k], a->nsnap, &st[k]) != 0) {
            free(st);
            ts_analysis_abort(a);
            return TS_ANALYSIS_ENOMEM;
        }

    /* the run is steady when the four phase measures are (lbar_p may be undefined: no cluster > 1) */
    static const char *const phase_measures[4] = {"cmc_mean_cluster_size", "lambda1", "lambda2", "lbar_p"};
    bool steady = true;
    char reason[512] = "";
    size_t rl = 0;
    for (int q = 0; q < 4; q++) {
        int k = series_index(a, phase_measures[q]);
        if (k < 0) continue;
        if (st[k].verdict == TS_STEADY || st[k].verdict == TS_SERIES_UNDEFINED) continue;
        steady = false;
        int w = snprintf(reason + rl, sizeof reason - rl, "%s%s: %s", rl ? "; " : "", phase_measures[q],
                         ts_steady_reason(st[k].verdict));
        if (w > 0 && rl + (size_t)w < sizeof reason) rl += (size_t)w;
    }
    ts_phase_thresholds th;
    ts_phase_thresholds_for(a->nv, &th);
    int kn = series_index(a, "cmc"), km = series_index(a, "cmc_mean_cluster_size"),
        k1 = series_index(a, "lambda1"), k2 = series_index(a, "lambda2"), kl = series_index(a, "lbar_p");
    ts_phase_input in = {.steady = steady,
                         .ncmc = st[kn].mean,
                         .mean_cluster = st[km].mean,
                         .lambda1 = st[k1].mean,
                         .lambda2 = st[k2].mean,
                         .lbar_p = st[kl].verdict == TS_SERIES_UNDEFINED ? NAN : st[kl].mean};
    const char *phase = ts_phase_name(ts_phase_classify(&in, &th));
    const long long last_sweeps = a->sweeps[a->nsnap - 1];

    ts_atomic_file fs = {0}, fj = {0};
    int rc = open_out(a, &fs, "summary.csv", err);
    if (rc == TS_ANALYSIS_OK) rc = open_out(a, &fj, "summary.json", err);
    if (rc == TS_ANALYSIS_OK) {
        /* summary.csv: a header and one row */
        fputs("sweeps,snapshots,steady,phase", fs.fp);
        for (int k = 0; k < a->nseries; k++)
            fprintf(fs.fp, ",%s_mean,%s_err,%s_tau,%s_neff,%s_start", a->names[k], a->names[k], a->names[k],
                    a->names[k], a->names[k]);
        fprintf(fs.fp, "\n%lld,%ld,%d,%s", last_sweeps, a->nsnap, steady ? 1 : 0, phase);
        for (int k = 0; k < a->nseries; k++) {
            const ts_steady *s = &st[k];
            const bool def = s->verdict != TS_SERIES_UNDEFINED;
            const long long start = def ? a->sweeps[s->start] : -1;
            fputc(',', fs.fp);
            put_num(fs.fp, s->mean, false);
            fputc(',', fs.fp);
            put_num(fs.fp, s->err, false);
            fputc(',', fs.fp);
            put_num(fs.fp, def ? s->g : NAN, false);
            fputc(',', fs.fp);
            put_num(fs.fp, def ? s->neff : NAN, false);
            fprintf(fs.fp, ",%lld", start);
        }
        fputc('\n', fs.fp);

        /* summary.json: the same, and per measure its verdict */
        FILE *j = fj.fp;
        fprintf(j, "{\n  \"sweeps\": %lld,\n  \"snapshots\": %ld,\n  \"steady\": %s,\n  \"phase\": ", last_sweeps,
                a->nsnap, steady ? "true" : "false");
        put_json_string(j, phase);
        fputs(",\n  \"reason\": ", j);
        put_json_string(j, steady ? "steady" : reason);
        fprintf(j, ",\n  \"vertices\": %d,\n  \"thresholds\": {\"gas_mean_cluster_size\": ", a->nv);
        put_json_num(j, th.gas_mean, false);
        fputs(", \"flat_lambda1\": ", j);
        put_json_num(j, th.flat_lambda1, false);
        fputs(", \"elongated_lambda2\": [", j);
        put_json_num(j, th.elong_lo, false);
        fputs(", ", j);
        put_json_num(j, th.elong_hi, false);
        fputs("], \"pearling_lbar_p\": ", j);
        put_json_num(j, th.pearl_lp, false);
        fputs(", \"mixed_lbar_p\": ", j);
        put_json_num(j, th.mixed_lp, false);
        fputs("},\n  \"measures\": {", j);
        for (int k = 0; k < a->nseries; k++) {
            const ts_steady *s = &st[k];
            const bool def = s->verdict != TS_SERIES_UNDEFINED;
            fprintf(j, "%s\n    ", k ? "," : "");
            put_json_string(j, a->names[k]);
            fputs(": {\"mean\": ", j);
            put_json_num(j, s->mean, false);
            fputs(", \"err\": ", j);
            put_json_num(j, s->err, false);
            fputs(", \"tau\": ", j);
            put_json_num(j, def ? s->g : NAN, false);
            fputs(", \"neff\": ", j);
            put_json_num(j, def ? s->neff : NAN, false);
            fprintf(j, ", \"start\": %lld, \"steady\": %s, \"reason\": ", def ? a->sweeps[s->start] : -1,
                    s->verdict == TS_STEADY ? "true" : "false");
            put_json_string(j, ts_steady_reason(s->verdict));
            fputs("}", j);
        }
        fputs("\n  }\n}\n", j);
    }
    /* every file complete before any replaces its old version */
    if (rc == TS_ANALYSIS_OK && (fflush(a->fa.fp) || fflush(a->fc.fp) || fflush(fs.fp) || fflush(fj.fp) ||
                                 ferror(a->fa.fp) || ferror(a->fc.fp) || ferror(fs.fp) || ferror(fj.fp))) {
        if (err) fprintf(err, "%s: error: cannot write the outputs: %s\n", a->outdir, strerror(errno));
        rc = TS_ANALYSIS_EIO;
    }
    free(st);
    if (rc != TS_ANALYSIS_OK) {
        if (fs.fp) ts_atomic_abort(&fs);
        if (fj.fp) ts_atomic_abort(&fj);
        ts_analysis_abort(a);
        return rc;
    }
    ts_atomic_file *files[4] = {&a->fa, &a->fc, &fs, &fj};
    for (int q = 0; q < 4; q++) {
        if (rc == TS_ANALYSIS_OK) {
            if (ts_atomic_commit(files[q], err) != 0) rc = TS_ANALYSIS_EIO;
        } else {
            ts_atomic_abort(files[q]);
        }
        files[q]->fp = NULL;
    }
    if (rc == TS_ANALYSIS_OK && out)
        fprintf(out, "%ld snapshots, %lld sweeps: phase %s (%s); analysis.csv, clusters.csv, summary.csv, "
                     "summary.json written in %s\n",
                a->nsnap, last_sweeps, phase, steady ? "steady" : reason, a->outdir);
    free_analysis(a);
    return rc;
}

int ts_analysis_check_statistics(const char *path, FILE *err)
{
    FILE *fp = fopen(path, "r");
    if (!fp) {
        if (err) fprintf(err, "%s: error: cannot open: %s\n", path, strerror(errno));
        return TS_ANALYSIS_EIO;
    }
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    long lineno = 0, nfields = -1;
    char **header = NULL;
    int rc = TS_ANALYSIS_OK;
    while (rc == TS_ANALYSIS_OK && (len = getline(&line, &cap, fp)) >= 0) {
        lineno++;
        if (len == 0 || line[len - 1] != '\n') {
            if (err)
                fprintf(err, "%s:%ld: error: the last line is incomplete (no end of line): the file is truncated, "
                             "or a run is writing it\n", path, lineno);
            rc = TS_ANALYSIS_EDATA;
            break;
        }
        line[--len] = 0;
        if (len > 0 && line[len - 1] == '\r') line[--len] = 0;
        long nf = 1;
        for (char *s = line; *s; s++) nf += *s == ',';
        if (lineno == 1) {
            nfields = nf;
            header = calloc((size_t)nf, sizeof *header);
            if (!header) {
                rc = TS_ANALYSIS_ENOMEM;
                break;
            }
            char *s = line;
            for (long f = 0; f < nf; f++) {
                char *e = strchr(s, ',');
                size_t l = e ? (size_t)(e - s) : strlen(s);
                header[f] = strndup(s, l);
                if (!header[f]) {
                    rc = TS_ANALYSIS_ENOMEM;
                    break;
                }
                s = e ? e + 1 : s + l;
            }
            continue;
        }
        if (nf != nfields) {
            if (err)
                fprintf(err, "%s:%ld: error: %ld fields, the header has %ld: the file is truncated or damaged\n", path,
                        lineno, nf, nfields);
            rc = TS_ANALYSIS_EDATA;
            break;
        }
        char *s = line;
        for (long f = 0; f < nf; f++) {
            char *e = strchr(s, ',');
            if (e) *e = 0;
            if (*s == 0) {
                if (header[f][0] != 0) {
                    if (err) fprintf(err, "%s:%ld: error: column %s is empty\n", path, lineno, header[f]);
                    rc = TS_ANALYSIS_EDATA;
                    break;
                }
            } else {
                char *end;
                errno = 0;
                (void)strtod(s, &end);
                if (*end != 0) {
                    if (err)
                        fprintf(err, "%s:%ld: error: column %s holds '%s', not a number\n", path, lineno,
                                header[f], s);
                    rc = TS_ANALYSIS_EDATA;
                    break;
                }
            }
            s = e ? e + 1 : s + strlen(s);
        }
    }
    if (rc == TS_ANALYSIS_OK && lineno == 0) {
        if (err) fprintf(err, "%s: error: the file is empty (no header)\n", path);
        rc = TS_ANALYSIS_EDATA;
    }
    if (rc == TS_ANALYSIS_OK && ferror(fp)) {
        if (err) fprintf(err, "%s: error: cannot read: %s\n", path, strerror(errno));
        rc = TS_ANALYSIS_EIO;
    }
    if (header)
        for (long f = 0; f < nfields; f++) free(header[f]);
    free(header);
    free(line);
    fclose(fp);
    return rc;
}
