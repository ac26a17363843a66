/* SPDX-License-Identifier: GPL-3.0-or-later
 * campaign_spec: the sweep spec reader, the run seeds and names, runs.csv, file helpers. */
#define _POSIX_C_SOURCE 200809L
#include "campaign_spec.h"

#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "tape.h"

/* ------------------------------------------------------------------------------------------------
 * helpers
 * ---------------------------------------------------------------------------------------------- */

char *ts_path_join(const char *a, const char *b)
{
    if (b[0] == '/' || a[0] == '\0' || strcmp(a, ".") == 0) return strdup(b);
    if (strcmp(b, ".") == 0) return strdup(a);
    size_t n = strlen(a) + strlen(b) + 2;
    char *s = malloc(n);
    if (s) snprintf(s, n, "%s%s%s", a, a[strlen(a) - 1] == '/' ? "" : "/", b);
    return s;
}

char *ts_read_text(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *s = malloc(cap);
    while (s) {
        size_t k = fread(s + n, 1, cap - n - 1, f);
        n += k;
        if (n + 1 < cap) break;
        cap *= 2;
        char *t = realloc(s, cap);
        if (!t) {
            free(s);
            s = NULL;
        }
        s = t;
    }
    int bad = ferror(f);
    fclose(f);
    if (!s || bad) {
        free(s);
        return NULL;
    }
    s[n] = '\0';
    if (len) *len = n;
    return s;
}

int ts_write_if_changed(const char *path, const char *text, int mode, int *changed, FILE *err)
{
    *changed = 0;
    size_t n = 0;
    char *old = ts_read_text(path, &n);
    int same = old && n == strlen(text) && memcmp(old, text, n) == 0;
    free(old);
    if (same) return 0;
    size_t pl = strlen(path) + 5;
    char *tmp = malloc(pl);
    if (!tmp) return TS_EXIT_INTERNAL;
    snprintf(tmp, pl, "%s.tmp", path);
    FILE *f = fopen(tmp, "wb");
    int ok = f && fputs(text, f) >= 0;
    if (f && fclose(f) != 0) ok = 0;
    if (ok) chmod(tmp, (mode_t)mode);
    if (!ok || rename(tmp, path) != 0) {
        fprintf(err, "trisurf sweep: error: cannot write %s: %s\n", path, strerror(errno));
        unlink(tmp);
        free(tmp);
        return TS_EXIT_IO;
    }
    free(tmp);
    *changed = 1;
    return 0;
}

int ts_csv_split(char *line, char **fields, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        char *c = strchr(p, ',');
        if (n < max) fields[n] = p;
        n++;
        if (!c) break;
        *c = '\0';
        p = c + 1;
    }
    size_t l = strlen(p);
    while (l > 0 && (p[l - 1] == '\n' || p[l - 1] == '\r')) p[--l] = '\0';
    return n;
}

/* ------------------------------------------------------------------------------------------------
 * seeds, identities, names
 * ---------------------------------------------------------------------------------------------- */

static uint64_t fnv1a(uint64_t h, const char *s)
{
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= 0x100000001b3ull;
    }
    return h;
}

uint64_t ts_run_seed(uint64_t base_seed, int replica, int nkeys, char *const *keys, char *const *values)
{
    char head[64];
    snprintf(head, sizeof head, "%llu:%d:", (unsigned long long)base_seed, replica);
    uint64_t h = fnv1a(0xcbf29ce484222325ull, head);
    for (int k = 0; k < nkeys; k++) {
        if (k) h = fnv1a(h, ",");
        h = fnv1a(h, keys[k]);
        h = fnv1a(h, "=");
        h = fnv1a(h, values[k]);
    }
    h = (h ^ (h >> 47)) & 0x7fffffffffffull; /* 47 bits: what clock seeds use, an exact tape integer */
    return h ? h : 1;
}

char *ts_run_folder(int index, int nkeys, char *const *keys, char *const *values, int replica)
{
    size_t n = 48;
    for (int k = 0; k < nkeys; k++) n += strlen(keys[k]) + strlen(values[k]) + 2;
    char *s = malloc(n), *p = s;
    if (!s) return NULL;
    p += sprintf(p, "%04d", index);
    for (int k = 0; k < nkeys; k++) p += sprintf(p, "_%s=%s", keys[k], values[k]);
    sprintf(p, "_r%d", replica);
    for (p = s; *p; p++)
        if (!isalnum((unsigned char)*p) && !strchr(".+=-_", *p)) *p = '_';
    return s;
}

/* ------------------------------------------------------------------------------------------------
 * the spec
 * ---------------------------------------------------------------------------------------------- */

struct ctx {
    const char *path;
    FILE *err;
    int errors;
};

static void error_at(struct ctx *c, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(c->err, "%s:%d: error: ", c->path, line);
    vfprintf(c->err, fmt, ap);
    fputc('\n', c->err);
    va_end(ap);
    c->errors++;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r')) s[--n] = '\0';
    return s;
}

static int parse_int(const char *v, long lo, long hi, long *out)
{
    char *e;
    errno = 0;
    long x = strtol(v, &e, 10);
    if (errno || e == v || *e || x < lo || x > hi) return -1;
    *out = x;
    return 0;
}

/* Split a value list on commas and blanks into words (in place). */
static int split_words(char *s, char **w, int max)
{
    int n = 0;
    char *p = s;
    while (*p) {
        while (*p == ' ' || *p == '\t' || *p == ',') p++;
        if (!*p) break;
        char *q = p;
        while (*q && *q != ' ' && *q != '\t' && *q != ',') q++;
        if (n < max) w[n] = p;
        n++;
        if (*q) *q++ = '\0';
        p = q;
    }
    return n;
}

static int known_key(const char *key)
{
    for (const char *const *k = ts_tape_keys(); *k; k++)
        if (strcmp(*k, key) == 0) return 1;
    return 0;
}

static int add_axis(ts_spec *s, int line, int nkeys, char **keys, int ntuples, char **values)
{
    ts_axis *a = realloc(s->axes, (size_t)(s->naxes + 1) * sizeof *a);
    if (!a) return -1;
    s->axes = a;
    ts_axis *x = &a[s->naxes++];
    memset(x, 0, sizeof *x);
    x->line = line;
    x->nkeys = nkeys;
    x->ntuples = ntuples;
    x->keys = calloc((size_t)nkeys, sizeof *x->keys);
    x->values = calloc((size_t)(nkeys * ntuples) + 1, sizeof *x->values);
    if (!x->keys || !x->values) return -1;
    for (int k = 0; k < nkeys; k++)
        if (!(x->keys[k] = strdup(keys[k]))) return -1;
    for (int i = 0; i < nkeys * ntuples; i++)
        if (!(x->values[i] = strdup(values[i]))) return -1;
    return 0;
}

/* `link K1 K2 = (a, b) (c, d)`: the tuples of rhs into vals; the count, or -1 after an error. */
#define MAXW 4096
static int parse_tuples(struct ctx *c, int line, char *rhs, int nkeys, char **vals, int max)
{
    int nt = 0, nv = 0;
    char *p = rhs;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == ',') p++;
        if (!*p) break;
        if (*p != '(') {
            error_at(c, line, "link values are tuples in parentheses, e.g. (1, 20) (0.8, 28.5); found '%s'", p);
            return -1;
        }
        char *q = strchr(p, ')');
        if (!q) {
            error_at(c, line, "a tuple is not closed with ')'");
            return -1;
        }
        *q = '\0';
        char *w[64];
        int n = split_words(p + 1, w, 64);
        if (n != nkeys) {
            error_at(c, line, "tuple %d has %d value%s, the link has %d keys", nt + 1, n, n == 1 ? "" : "s", nkeys);
            return -1;
        }
        for (int k = 0; k < n; k++) {
            if (strchr(w[k], '(')) {
                error_at(c, line, "tuple %d is not closed before the next '('", nt + 1);
                return -1;
            }
            if (nv < max) vals[nv++] = w[k];
        }
        nt++;
        p = q + 1;
    }
    return nt;
}

static int parse_line(struct ctx *c, ts_spec *s, int line, char *text, char **base_word, char **output_word)
{
    char *eq = strchr(text, '=');
    if (!eq) {
        error_at(c, line, "expected 'name = value', 'vary KEY = values' or 'link KEY KEY = (tuples)'");
        return 0;
    }
    *eq = '\0';
    char *lhs = trim(text), *rhs = trim(eq + 1);
    char *words[64];
    int nw = split_words(lhs, words, 64);
    if (nw == 0) {
        error_at(c, line, "nothing before '='");
        return 0;
    }
    const char *what = words[0];
    if (strcmp(what, "vary") == 0 || strcmp(what, "link") == 0) {
        int link = what[0] == 'l';
        int nkeys = nw - 1;
        if (nkeys < 1 || (!link && nkeys != 1) || (link && nkeys < 2) || nkeys > 63) {
            error_at(c, line, link ? "'link' takes two or more tape keys: link KEY KEY = (v, v) (v, v)"
                                   : "'vary' takes one tape key: vary KEY = v, v, v (use 'link' for keys that vary together)");
            return 0;
        }
        int bad = 0;
        for (int k = 1; k < nw; k++) {
            const char *key = words[k];
            if (strcmp(key, "seed") == 0) key = "random_seed";
            if (!known_key(key)) {
                error_at(c, line, "unknown tape key '%s' (the keys are listed in docs/tape.md; a sweep varies "
                                  "global keys, not keys of species or convert sections)", words[k]);
                bad = 1;
                continue;
            }
            words[k] = (char *)key;
            if (strcmp(key, "random_seed") == 0) s->seed_swept = 1;
            for (int a = 0; a < s->naxes; a++)
                for (int j = 0; j < s->axes[a].nkeys; j++)
                    if (strcmp(s->axes[a].keys[j], key) == 0) {
                        error_at(c, line, "key '%s' is already swept on line %d", key, s->axes[a].line);
                        bad = 1;
                    }
            for (int j = 1; j < k; j++)
                if (strcmp(words[j], key) == 0) {
                    error_at(c, line, "key '%s' appears twice", key);
                    bad = 1;
                }
        }
        char **vals = malloc(MAXW * sizeof *vals);
        if (!vals) return -1;
        int nt;
        if (link) {
            nt = parse_tuples(c, line, rhs, nkeys, vals, MAXW);
            if (nt < 0) bad = 2;
        } else {
            nt = split_words(rhs, vals, MAXW);
            for (int i = 0; i < nt && i < MAXW; i++)
                if (strchr(vals[i], '(') || strchr(vals[i], ')')) {
                    error_at(c, line, "'vary' takes plain values; tuples in parentheses belong to 'link'");
                    bad = 2;
                    break;
                }
        }
        if (!bad && nt * nkeys > MAXW) {
            error_at(c, line, "more than %d values on one line", MAXW);
            bad = 2;
        }
        if (!bad && nt == 0) {
            error_at(c, line, "no values for %s: the sweep would be empty", words[1]);
            bad = 2;
        }
        for (int i = 0; !bad && i < nt; i++)
            for (int j = 0; j < i; j++) {
                int same = 1;
                for (int k = 0; k < nkeys; k++) same = same && strcmp(vals[i * nkeys + k], vals[j * nkeys + k]) == 0;
                if (same) {
                    error_at(c, line, "value %d repeats value %d", i + 1, j + 1);
                    bad = 1;
                }
            }
        int rc = bad ? 0 : add_axis(s, line, nkeys, words + 1, nt, vals);
        free(vals);
        return rc;
    }
    if (nw != 1) {
        error_at(c, line, "unknown setting '%s' (the settings are base, output, seed, replicas, vary, link, "
                          "job_name, slurm_time, slurm_limit, slurm_signal, slurm_pack, slurm_option, parallel_jobs)", lhs);
        return 0;
    }
    long x;
    if (strcmp(what, "slurm_option") == 0) {
        if (!*rhs || rhs[0] != '-') {
            error_at(c, line, "slurm_option takes an sbatch option such as --partition=debug");
            return 0;
        }
        char **o = realloc(s->slurm_options, (size_t)(s->nslurm_options + 1) * sizeof *o);
        if (!o) return -1;
        s->slurm_options = o;
        return (o[s->nslurm_options++] = strdup(rhs)) ? 0 : -1;
    }
    if (!*rhs) {
        error_at(c, line, "%s has no value", what);
        return 0;
    }
    if (strcmp(what, "base") == 0 || strcmp(what, "output") == 0 || strcmp(what, "job_name") == 0 ||
        strcmp(what, "slurm_time") == 0) {
        char **dst = what[0] == 'b' ? base_word : what[0] == 'o' ? output_word : what[0] == 'j' ? &s->job_name : &s->slurm_time;
        if (*dst) {
            error_at(c, line, "%s is given twice", what);
            return 0;
        }
        if (strpbrk(rhs, " \t'\"$`\\") && what[0] != 'b' && what[0] != 'o') {
            error_at(c, line, "%s must be one word without quotes, '$', '`' or '\\'", what);
            return 0;
        }
        if (strpbrk(rhs, "'\"$`\\\n")) {
            error_at(c, line, "%s must not contain quotes, '$', '`' or '\\'", what);
            return 0;
        }
        if (what[0] == 'b') s->base_line = line;
        return (*dst = strdup(rhs)) ? 0 : -1;
    }
    if (strcmp(what, "seed") == 0) {
        char *e;
        errno = 0;
        unsigned long long v = strtoull(rhs, &e, 10);
        if (errno || e == rhs || *e || rhs[0] == '-' || v > 0x7fffffffffffull) {
            error_at(c, line, "seed must be an integer from 0 to %llu, got '%s'", 0x7fffffffffffull, rhs);
            return 0;
        }
        s->seed = v;
        s->seed_given = 1;
        return 0;
    }
    struct {
        const char *name;
        int *dst;
        long lo, hi;
    } ints[] = {
        {"replicas", &s->replicas, 1, 10000},        {"slurm_limit", &s->slurm_limit, 0, 100000},
        {"slurm_signal", &s->slurm_signal, 1, 65535}, {"slurm_pack", &s->slurm_pack, 1, 1024},
        {"parallel_jobs", &s->parallel_jobs, 0, 4096},
    };
    for (size_t i = 0; i < sizeof ints / sizeof ints[0]; i++) {
        if (strcmp(what, ints[i].name) != 0) continue;
        if (parse_int(rhs, ints[i].lo, ints[i].hi, &x) != 0) {
            error_at(c, line, "%s must be an integer from %ld to %ld, got '%s'", what, ints[i].lo, ints[i].hi, rhs);
            return 0;
        }
        *ints[i].dst = (int)x;
        return 0;
    }
    error_at(c, line, "unknown setting '%s' (the settings are base, output, seed, replicas, vary, link, job_name, "
                      "slurm_time, slurm_limit, slurm_signal, slurm_pack, slurm_option, parallel_jobs)", what);
    return 0;
}

void ts_spec_clear(ts_spec *s)
{
    if (!s) return;
    for (int a = 0; a < s->naxes; a++) {
        for (int k = 0; k < s->axes[a].nkeys; k++) free(s->axes[a].keys[k]);
        for (int i = 0; i < s->axes[a].nkeys * s->axes[a].ntuples; i++) free(s->axes[a].values[i]);
        free(s->axes[a].keys);
        free(s->axes[a].values);
    }
    for (int i = 0; i < s->nslurm_options; i++) free(s->slurm_options[i]);
    free(s->slurm_options);
    free(s->axes);
    free(s->path);
    free(s->base);
    free(s->output);
    free(s->job_name);
    free(s->slurm_time);
    memset(s, 0, sizeof *s);
}

int ts_spec_parse(const char *path, ts_spec *s, FILE *err)
{
    memset(s, 0, sizeof *s);
    s->replicas = 1;
    s->slurm_signal = 120;
    s->slurm_pack = 1;
    char *text = ts_read_text(path, NULL);
    if (!text) {
        fprintf(err, "trisurf sweep: error: cannot read %s: %s\n", path, strerror(errno));
        return TS_EXIT_IO;
    }
    s->path = strdup(path);
    struct ctx c = {path, err, 0};
    char *base_word = NULL, *output_word = NULL;
    int line = 0, oom = !s->path;
    for (char *p = text; *p && !oom;) {
        line++;
        char *eol = strchr(p, '\n');
        if (eol) *eol = '\0';
        char *hash = strchr(p, '#');
        if (hash) *hash = '\0';
        char *t = trim(p);
        if (*t && parse_line(&c, s, line, t, &base_word, &output_word) != 0) oom = 1;
        p = eol ? eol + 1 : p + strlen(p);
    }
    free(text);
    if (!oom && !base_word && !c.errors) error_at(&c, line ? line : 1, "no 'base = TAPE' line (the tape the runs start from)");
    /* paths relative to the spec's folder */
    char *dir = strdup(path);
    if (dir) {
        char *slash = strrchr(dir, '/');
        if (slash) slash[slash == dir ? 1 : 0] = '\0';
        else strcpy(dir, ".");
    }
    if (!dir) oom = 1;
    if (!oom && base_word && !(s->base = ts_path_join(dir, base_word))) oom = 1;
    if (!oom && !(s->output = ts_path_join(dir, output_word ? output_word : "."))) oom = 1;
    if (!oom && !s->job_name && !(s->job_name = strdup("trisurf-sweep"))) oom = 1;
    free(dir);
    free(base_word);
    free(output_word);
    if (oom) {
        fputs("trisurf sweep: error: out of memory\n", err);
        ts_spec_clear(s);
        return TS_EXIT_INTERNAL;
    }
    if (s->seed_swept && s->replicas > 1)
        error_at(&c, line, "replicas = %d with random_seed swept: replicas differ by their seed, so sweep one or "
                           "the other", s->replicas);
    if (c.errors) {
        ts_spec_clear(s);
        return TS_EXIT_INPUT;
    }
    return 0;
}

char **ts_spec_keys(const ts_spec *s, int *nkeys)
{
    int n = 0;
    for (int a = 0; a < s->naxes; a++) n += s->axes[a].nkeys;
    char **k = calloc((size_t)n + 1, sizeof *k);
    if (!k) return NULL;
    n = 0;
    for (int a = 0; a < s->naxes; a++)
        for (int j = 0; j < s->axes[a].nkeys; j++) k[n++] = s->axes[a].keys[j];
    *nkeys = n;
    return k;
}

/* ------------------------------------------------------------------------------------------------
 * runs.csv: index,folder,replica,seed,<keys...>
 * ---------------------------------------------------------------------------------------------- */

void ts_index_clear(ts_index *x)
{
    if (!x) return;
    for (int k = 0; k < x->nkeys; k++) free(x->keys[k]);
    free(x->keys);
    for (int r = 0; r < x->nruns; r++) {
        for (int k = 0; k < x->nkeys; k++) free(x->runs[r].values[k]);
        free(x->runs[r].values);
        free(x->runs[r].folder);
    }
    free(x->runs);
    memset(x, 0, sizeof *x);
}

int ts_index_read(const char *path, ts_index *x, int *exists, FILE *err)
{
    memset(x, 0, sizeof *x);
    *exists = 0;
    char *text = ts_read_text(path, NULL);
    if (!text) {
        if (errno == ENOENT) return 0;
        fprintf(err, "trisurf: error: cannot read %s: %s\n", path, strerror(errno));
        return TS_EXIT_IO;
    }
    *exists = 1;
    int line = 0, rc = 0;
    enum { MAXF = 256 };
    char *f[MAXF];
    for (char *p = text; *p && !rc;) {
        line++;
        char *eol = strchr(p, '\n');
        if (eol) *eol = '\0';
        char *next = eol ? eol + 1 : p + strlen(p);
        int n = ts_csv_split(p, f, MAXF);
        if (line == 1) {
            if (n < 4 || n > MAXF || strcmp(f[0], "index") || strcmp(f[1], "folder") || strcmp(f[2], "replica") ||
                strcmp(f[3], "seed")) {
                fprintf(err, "%s:1: error: not a runs index (expected the header index,folder,replica,seed,KEYS...)\n", path);
                rc = TS_EXIT_STATE;
                break;
            }
            x->nkeys = n - 4;
            x->keys = calloc((size_t)x->nkeys + 1, sizeof *x->keys);
            int ok = x->keys != NULL;
            for (int k = 0; ok && k < x->nkeys; k++) ok = (x->keys[k] = strdup(f[4 + k])) != NULL;
            if (!ok) rc = TS_EXIT_INTERNAL;
        } else if (n == 1 && !*f[0]) {
            /* blank line */
        } else {
            long idx;
            unsigned long long seed;
            char *e;
            if (n != x->nkeys + 4 || parse_int(f[0], 0, 100000000, &idx) != 0 || idx != x->nruns || !*f[1] ||
                strchr(f[1], '/') || strcmp(f[1], ".") == 0 || strcmp(f[1], "..") == 0) {
                fprintf(err, "%s:%d: error: damaged row (expected index %d, a folder name and %d values)\n", path, line,
                        x->nruns, x->nkeys + 2);
                rc = TS_EXIT_STATE;
                break;
            }
            long rep;
            errno = 0;
            seed = strtoull(f[3], &e, 10);
            if (parse_int(f[2], 0, 1000000, &rep) != 0 || errno || *e) {
                fprintf(err, "%s:%d: error: damaged replica or seed\n", path, line);
                rc = TS_EXIT_STATE;
                break;
            }
            ts_run *r = realloc(x->runs, (size_t)(x->nruns + 1) * sizeof *r);
            if (!r) {
                rc = TS_EXIT_INTERNAL;
                break;
            }
            x->runs = r;
            ts_run *q = &r[x->nruns++];
            memset(q, 0, sizeof *q);
            q->index = (int)idx;
            q->replica = (int)rep;
            q->seed = seed;
            q->folder = strdup(f[1]);
            q->values = calloc((size_t)x->nkeys + 1, sizeof *q->values);
            int ok = q->folder && q->values;
            for (int k = 0; ok && k < x->nkeys; k++) ok = (q->values[k] = strdup(f[4 + k])) != NULL;
            if (!ok) rc = TS_EXIT_INTERNAL;
        }
        p = next;
    }
    free(text);
    if (rc) ts_index_clear(x);
    return rc;
}
