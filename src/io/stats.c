/* SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "stats.h"

#include "clusters.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "energy.h"
#include "sweep.h"

/* Column-name suffix of every move outcome, indexed by ts_move_result. */
static const char *const cause_names[TS_REJ_COUNT] = {
    [TS_MOVE_ACCEPTED] = "accepted",      [TS_REJ_BOND_LENGTH] = "bond_length",
    [TS_REJ_SELF_AVOID] = "self_avoid",   [TS_REJ_FLOOR] = "floor",
    [TS_REJ_TOPOLOGY] = "topology",       [TS_REJ_VALENCE] = "valence",
    [TS_REJ_VOLUME] = "volume",           [TS_REJ_AREA] = "area",
    [TS_REJ_NONFINITE] = "nonfinite",     [TS_REJ_METROPOLIS] = "metropolis",
    [TS_REJ_OBTUSE] = "obtuse"};
_Static_assert(TS_REJ_COUNT == 11, "a move outcome was added: name its column in cause_names");

/* The leading columns keep the reference's names and spellings (Sucess, lamdba1). */
static const char *const leading_columns =
    "Epoch,OuterLoop,VertexMoveSucessRate,BondFlipSuccessRate,Volume,Area,lamdba1,lambda2,lambda3,"
    "E_total,E_bending,E_binding,E_adhesion,E_pressure,E_stretching,W_active,"
    "cmc_clusters,cmc_mean_cluster_size,cmc_largest_cluster";

static void msg(FILE *err, const char *path, const char *what, int e)
{
    if (err) fprintf(err, "%s: error: %s%s%s\n", path, what, e ? ": " : "", e ? strerror(e) : "");
}

/* snprintf into buf + len, accumulating the length needed in len (buf may be NULL with size 0). */
#define ADD(...)                                                                          \
    do {                                                                                  \
        int k_ = snprintf(len < size ? buf + len : NULL, len < size ? size - len : 0,     \
                          __VA_ARGS__);                                                   \
        if (k_ > 0) len += (size_t)k_;                                                    \
    } while (0)

/* Number of species whose pair columns the header of p has (0 without p). */
static int header_species(const ts_params *p)
{
    if (!p) return 0;
    return p->nspecies < 0 ? 0 : (p->nspecies > TS_MAX_SPECIES ? TS_MAX_SPECIES : p->nspecies);
}

size_t ts_stats_measures_header(const ts_params *p, char *buf, size_t size)
{
    size_t len = 0;
    if (size) buf[0] = '\0';
    ADD(",cmc_clusters_multi,cmc_weighted_mean_cluster_size,cmc_largest_share,boundary_length,lbar_p,S");
    const int ns = header_species(p);
    for (int a = 1; a < ns; a++)
        for (int b = a + 1; b < ns; b++) ADD(",S_%s_%s", p->species[a].name, p->species[b].name);
    ADD(",adhered_fraction,E_bending_bare,E_bending_cmc");
    return len;
}

size_t ts_stats_header(const ts_params *p, char *buf, size_t size)
{
    size_t len = 0;
    if (size) buf[0] = '\0';
    ADD("%s", leading_columns);
    static const char *const moves[2] = {"vertex", "flip"};
    for (int m = 0; m < 2; m++) {
        ADD(",%s_attempts,%s_accepted", moves[m], moves[m]);
        for (int c = 1; c < TS_REJ_COUNT; c++) ADD(",%s_rej_%s", moves[m], cause_names[c]);
    }
    len += ts_stats_measures_header(p, len < size ? buf + len : NULL, len < size ? size - len : 0);
    ADD(",wall_seconds"); /* last: the only column besides Epoch that depends on the wall clock */
    return len;
}
#undef ADD

static char *header_string(const ts_params *p)
{
    size_t n = ts_stats_header(p, NULL, 0);
    char *h = malloc(n + 1);
    if (h) ts_stats_header(p, h, n + 1);
    return h;
}

/* With the file open for appending and non-empty: check its header and drop a partial last line. */
static int check_existing(ts_stats *s, const char *header, long size, FILE *err)
{
    size_t hl = strlen(header);
    char *line = malloc(hl + 2);
    if (!line) {
        msg(err, s->path, "out of memory", 0);
        return 1;
    }
    if (fseek(s->fp, 0, SEEK_SET) != 0) {
        free(line);
        msg(err, s->path, "cannot read", errno);
        return 1;
    }
    size_t got = fread(line, 1, hl + 1, s->fp);
    bool same = got == hl + 1 && memcmp(line, header, hl) == 0 && line[hl] == '\n';
    free(line);
    if (!same) {
        msg(err, s->path,
            "cannot append: the file's header differs from this version's columns "
            "(docs/output.md); move it away or start at iteration 0",
            0);
        return 2;
    }
    /* Find the last newline; everything after it is a row cut short. */
    long end = size;
    char buf[4096];
    while (end > 0) {
        long from = end > (long)sizeof buf ? end - (long)sizeof buf : 0;
        size_t n = (size_t)(end - from);
        if (fseek(s->fp, from, SEEK_SET) != 0 || fread(buf, 1, n, s->fp) != n) {
            msg(err, s->path, "cannot read", errno);
            return 1;
        }
        size_t k = n;
        while (k > 0 && buf[k - 1] != '\n') k--;
        if (k > 0) {
            end = from + (long)k;
            break;
        }
        end = from;
    }
    if (end != size && ftruncate(fileno(s->fp), (off_t)end) != 0) {
        msg(err, s->path, "cannot truncate an incomplete last line", errno);
        return 1;
    }
    if (fseek(s->fp, 0, SEEK_END) != 0) {
        msg(err, s->path, "cannot seek", errno);
        return 1;
    }
    return 0;
}

int ts_stats_open(ts_stats *s, const char *path, const ts_params *p, bool append, FILE *err)
{
    memset(s, 0, sizeof *s);
    s->nspecies = header_species(p);
    size_t n = strlen(path) + 1;
    char *header = header_string(p);
    s->path = malloc(n);
    if (!s->path || !header) {
        free(header);
        free(s->path);
        s->path = NULL;
        if (err) fprintf(err, "%s: error: out of memory\n", path);
        return 1;
    }
    memcpy(s->path, path, n);
    s->fp = fopen(path, append ? "a+" : "w");
    if (!s->fp) {
        msg(err, path, append ? "cannot open for appending" : "cannot create", errno);
        free(header);
        ts_stats_close(s, NULL);
        return 1;
    }
    int rc = 0;
    long size = 0;
    if (append) {
        if (fseek(s->fp, 0, SEEK_END) != 0 || (size = ftell(s->fp)) < 0) {
            msg(err, path, "cannot seek", errno);
            rc = 1;
        } else if (size > 0) {
            rc = check_existing(s, header, size, err);
        }
    }
    if (rc == 0 && size == 0) {
        fprintf(s->fp, "%s\n", header);
        if (fflush(s->fp) != 0 || ferror(s->fp)) {
            msg(err, path, "cannot write", errno);
            rc = 1;
        }
    }
    free(header);
    if (rc != 0) ts_stats_close(s, NULL);
    return rc;
}

/* A real as the shortest text that reads back to the same double; nan, inf, -inf as such. */
static void put_real(FILE *fp, double x)
{
    if (isnan(x)) fputs(",nan", fp);
    else if (isinf(x)) fputs(x > 0 ? ",inf" : ",-inf", fp);
    else fprintf(fp, ",%.17g", x);
}

void ts_stats_measures_put(FILE *fp, int nspecies, const ts_measures *m)
{
    fprintf(fp, ",%" PRId32, m->nclusters_multi);
    put_real(fp, m->cl.weight_mean);
    put_real(fp, m->largest_share);
    put_real(fp, m->boundary_total);
    put_real(fp, m->lbar_p);
    put_real(fp, m->S);
    if (nspecies > TS_MAX_SPECIES) nspecies = TS_MAX_SPECIES;
    for (int a = 1; a < nspecies; a++)
        for (int b = a + 1; b < nspecies; b++) put_real(fp, m->S_pair[a][b]);
    put_real(fp, m->adhered_fraction);
    put_real(fp, m->ebend_bare);
    put_real(fp, m->ebend_cmc);
}

static uint64_t diff(uint64_t now, uint64_t start)
{
    return now >= start ? now - start : 0;
}

static double rate(uint64_t accepted, uint64_t attempts)
{
    return attempts ? (double)accepted / (double)attempts : 0.0;
}

int ts_stats_row(ts_stats *s, const ts_vesicle *v, long outer_iteration, long epoch_seconds,
                 const ts_stats_extra *x, FILE *err)
{
    static const ts_stats_extra zero = {{0}, 0.0};
    if (!x) x = &zero;
    const ts_counters *now = &v->count, *st = &x->start;
    uint64_t va = diff(now->vertex_attempts, st->vertex_attempts);
    uint64_t fa = diff(now->flip_attempts, st->flip_attempts);
    uint64_t vr[TS_REJ_COUNT], fr[TS_REJ_COUNT];
    for (int c = 0; c < TS_REJ_COUNT; c++) {
        vr[c] = diff(now->vertex_result[c], st->vertex_result[c]);
        fr[c] = diff(now->flip_result[c], st->flip_result[c]);
    }
    double lambda[3];
    if (ts_gyration_eigen(v, lambda) != 0) lambda[0] = lambda[1] = lambda[2] = NAN;
    /* the paper's measures, CMC clusters among them; the workspace is kept for the next rows */
    const size_t need = ts_measures_workspace_size(v->m.nv);
    if (need > s->ws_size) {
        free(s->ws);
        s->ws_size = 0;
        if (!(s->ws = malloc(need))) {
            msg(err, s->path, "out of memory", 0);
            return 1;
        }
        s->ws_size = need;
    }
    ts_measures ms;
    ts_measures_compute(v, s->ws, &ms, NULL, 0);
    const ts_cluster_stats cs = ms.cl;
    ts_energy e;
    ts_energy_sum(v, &e);

    FILE *fp = s->fp;
    fprintf(fp, "%ld,%ld", epoch_seconds, outer_iteration);
    put_real(fp, rate(vr[TS_MOVE_ACCEPTED], va));
    put_real(fp, rate(fr[TS_MOVE_ACCEPTED], fa));
    put_real(fp, v->volume);
    put_real(fp, v->total_area);
    for (int k = 0; k < 3; k++) put_real(fp, lambda[k]);
    put_real(fp, e.total);
    put_real(fp, e.bending);
    put_real(fp, e.binding);
    put_real(fp, e.adhesion);
    put_real(fp, e.pressure);
    put_real(fp, e.stretching);
    put_real(fp, now->work - st->work);
    fprintf(fp, ",%" PRId32, cs.nclusters);
    put_real(fp, cs.mean);
    fprintf(fp, ",%" PRId32, cs.largest);
    fprintf(fp, ",%" PRIu64, va);
    for (int c = 0; c < TS_REJ_COUNT; c++) fprintf(fp, ",%" PRIu64, vr[c]);
    fprintf(fp, ",%" PRIu64, fa);
    for (int c = 0; c < TS_REJ_COUNT; c++) fprintf(fp, ",%" PRIu64, fr[c]);
    ts_stats_measures_put(fp, s->nspecies, &ms);
    fprintf(fp, ",%.6f\n", isfinite(x->wall_seconds) ? x->wall_seconds : 0.0);
    if (fflush(fp) != 0 || ferror(fp)) {
        msg(err, s->path, "cannot write a row", errno);
        return 1;
    }
    return 0;
}

int ts_stats_close(ts_stats *s, FILE *err)
{
    int rc = 0;
    if (s->fp && fclose(s->fp) != 0) {
        msg(err, s->path ? s->path : "statistics file", "cannot close", errno);
        rc = 1;
    }
    free(s->path);
    free(s->ws);
    s->fp = NULL;
    s->path = NULL;
    s->ws = NULL;
    s->ws_size = 0;
    return rc;
}
