/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_sections: species, binding and conversions (after the keys have been stored). */
#include "tape_sections.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tape_lex.h"

/* A species name: a letter or '_', then letters, digits, '_', '-' or '.'; at most 31 characters. */
static bool valid_name(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n >= sizeof(((ts_species *)0)->name))
        return false;
    for (size_t i = 0; i < n; i++) {
        char c = s[i];
        bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
        bool other = (c >= '0' && c <= '9') || c == '-' || c == '.';
        if (!alpha && !(i > 0 && other))
            return false;
    }
    return true;
}

static int species_index(const ts_params *p, const char *name)
{
    for (int s = 0; s < p->nspecies; s++)
        if (strcmp(p->species[s].name, name) == 0)
            return s;
    return -1;
}

static bool sec_ok(const struct section *s, int k)
{
    return s->vals[k].set && s->vals[k].valid;
}

static const char *const BINDING_NAMES[] = {"universal", "type", "exclusive", "table"};
static const char *const BOND_MODEL_WHAT[] = {"universal", "exclusive by type",
                                              "exclusive by species", "table"};

/* p->species[] from the species sections (or from the legacy keys if there is none); the lines of
 * the sections in sp_line[] (0 for the legacy species). */
void tape_build_species(struct load *ld, const struct scan_result *sr, const bool *ok, ts_params *p,
                        int sp_line[TS_MAX_SPECIES])
{
    const struct section *first = NULL;
    for (size_t j = 0; j < sr->nsecs && !first; j++)
        if (sr->secs[j].kind == SEC_SPECIES)
            first = &sr->secs[j];
    memset(sp_line, 0, TS_MAX_SPECIES * sizeof *sp_line);
    if (!first) {
        ts_params_legacy_species(p);
        return;
    }
    static const int legacy_keys[] = {K_NCMC, K_C0, K_W, K_F};
    for (size_t j = 0; j < sizeof legacy_keys / sizeof *legacy_keys; j++) {
        const struct keyval *kv = &sr->vals[legacy_keys[j]];
        char w[32];
        if (kv->set)
            tape_error_at(ld, tape_origin_of_key(ld, kv),
                          "%s set %s while species sections define the CMC (line %d)",
                          tape_key[legacy_keys[j]].name, tape_where_set(ld, kv, w, sizeof w),
                          first->line);
    }
    const bool have_n = ok[K_NSHELL];
    const long nv = 5L * p->nshell * p->nshell + 2;

    ts_params_bare_species(p);
    p->species_count[0] = 0;

    int ns = 1;
    long total = 0;
    bool overlap_reported = false;
    for (size_t j = 0; j < sr->nsecs; j++) {
        const struct section *s = &sr->secs[j];
        if (s->kind != SEC_SPECIES)
            continue;
        if (ns == TS_MAX_SPECIES) {
            tape_error_line(
                ld, s->line,
                "too many species: at most %d species sections (species 0 is the membrane, "
                "and there are at most %d species)",
                TS_MAX_SPECIES - 1, TS_MAX_SPECIES);
            break;
        }
        if (!s->title)
            continue; /* reported by the scanner */
        const char *name = s->title;
        bool name_ok = true;
        if (!valid_name(name)) {
            tape_error_line(
                ld, s->title_line,
                "species name '%s' is not allowed: a name is a letter or '_' followed by "
                "letters, digits, '_', '-' or '.', at most %zu characters",
                name, sizeof p->species[0].name - 1);
            name_ok = false;
        } else if (strcmp(name, "membrane") == 0) {
            tape_error_line(
                ld, s->title_line,
                "species name 'membrane' is reserved for the bare membrane (species 0)");
            name_ok = false;
        } else {
            for (size_t i = 0; i < j; i++) {
                const struct section *o = &sr->secs[i];
                if (o->kind == SEC_SPECIES && o->title && strcmp(o->title, name) == 0) {
                    tape_error_line(ld, s->title_line,
                                    "duplicate species name '%s' (first defined at line %d)", name,
                                    o->title_line);
                    name_ok = false;
                    break;
                }
            }
        }
        const struct keyval *v = s->vals;
        if (v[S_COUNT].set && v[S_FRACTION].set)
            tape_error_line(ld, s->line,
                            "species '%s' sets both count (line %d) and fraction (line %d): give "
                            "exactly one",
                            name, v[S_COUNT].line, v[S_FRACTION].line);
        else if (!v[S_COUNT].set && !v[S_FRACTION].set)
            tape_error_line(
                ld, s->line,
                "species '%s' needs a count (number of vertices) or a fraction (of the N = "
                "5*nshell^2+2 vertices)",
                name);
        static const int required[] = {S_C0, S_W, S_F};
        for (size_t r = 0; r < sizeof required / sizeof *required; r++)
            if (!v[required[r]].set)
                tape_error_line(
                    ld, s->line,
                    "species '%s' has no %s (c0, w and F are required in a species section)", name,
                    tape_skey[required[r]].name);

        ts_species sp;
        memset(&sp, 0, sizeof sp);
        snprintf(sp.name, sizeof sp.name, "%s", name_ok ? name : "?");
        sp.type = TS_TYPE_CMC;
        sp.kappa = p->kappa;
        sp.kappa2 = p->kappa2;
        sp.adhesion = p->adhesion_strength;
        sp.force_model = p->force_model;
        sp.vicsek_strength = p->vicsek_strength;
        sp.vicsek_radius = p->vicsek_radius;
        sp.inhibitor = TS_INHIBITOR_BY_C0;
        if (sec_ok(s, S_C0))
            sp.c0 = v[S_C0].v.f;
        if (sec_ok(s, S_W))
            sp.w = v[S_W].v.f;
        if (sec_ok(s, S_F))
            sp.f = v[S_F].v.f;
        if (sec_ok(s, S_XK0))
            sp.kappa = v[S_XK0].v.f;
        if (sec_ok(s, S_XK2))
            sp.kappa2 = v[S_XK2].v.f;
        if (sec_ok(s, S_ADHSTR))
            sp.adhesion = v[S_ADHSTR].v.f;
        if (sec_ok(s, S_FORCE))
            sp.force_model = (int)v[S_FORCE].v.i;
        if (sec_ok(s, S_VSTR))
            sp.vicsek_strength = v[S_VSTR].v.f;
        if (sec_ok(s, S_VRAD))
            sp.vicsek_radius = v[S_VRAD].v.f;
        if (sec_ok(s, S_TYPE))
            sp.type = (uint8_t)v[S_TYPE].v.i;
        if (sec_ok(s, S_INHIB)) {
            const char *x = v[S_INHIB].raw;
            if (strcmp(x, "auto") == 0)
                sp.inhibitor = TS_INHIBITOR_BY_C0;
            else if (strcmp(x, "yes") == 0)
                sp.inhibitor = TS_INHIBITOR_YES;
            else if (strcmp(x, "no") == 0)
                sp.inhibitor = TS_INHIBITOR_NO;
            else
                tape_error_line(ld, v[S_INHIB].line,
                                "inhibitor = %s is not allowed (allowed values: auto (inhibits if "
                                "c0 < 0), yes, no)",
                                x);
        }
        long count = 0;
        if (sec_ok(s, S_COUNT))
            count = v[S_COUNT].v.i;
        else if (sec_ok(s, S_FRACTION) && have_n)
            count = (long)floor(v[S_FRACTION].v.f * (double)nv + 0.5);
        total += count;
        if (have_n && total > nv && !overlap_reported) {
            tape_error_line(
                ld, s->line,
                "species '%s' (%ld vertices): the species counts add up to %ld, more than "
                "the N = 5*nshell^2+2 = %ld vertices (nshell = %d): overlapping counts",
                name, count, total, nv, p->nshell);
            overlap_reported = true;
        }
        p->species[ns] = sp;
        p->species_count[ns] = count > INT_MAX ? INT_MAX : (int)count;
        sp_line[ns] = s->line;
        ns++;
    }
    p->nspecies = ns;
    p->ncmc = total > INT_MAX ? INT_MAX : (int)total;
}

/* bond_model / binding, and binding_table. */
void tape_build_binding(struct load *ld, const struct scan_result *sr, const bool *ok, ts_params *p)
{
    const struct keyval *bk = &sr->vals[K_BINDING], *bm = &sr->vals[K_BOND];
    char w[32];
    if (bk->set && bk->valid) {
        int mode = -1;
        for (int m = 0; m < 4; m++)
            if (strcmp(bk->raw, BINDING_NAMES[m]) == 0)
                mode = m;
        if (mode < 0)
            tape_error_at(
                ld, tape_origin_of_key(ld, bk),
                "binding = %s is not allowed (allowed values: universal, type, exclusive, "
                "table)",
                bk->raw);
        else if (bm->set && ok[K_BOND] && p->bond_model != mode)
            tape_error_at(
                ld, tape_origin_of_key(ld, bk),
                "binding = %s (bond_model %d) disagrees with bond_model = %d set %s; set one "
                "of them",
                bk->raw, mode, p->bond_model, tape_where_set(ld, bm, w, sizeof w));
        else
            p->bond_model = mode;
    }
    const struct keyval *tk = &sr->vals[K_BTABLE];
    const bool table_mode = p->bond_model == TS_BOND_TABLE;
    if (tk->set && tk->valid && sr->ntable > 0 && !table_mode) {
        tape_error_at(
            ld, tape_origin_of_key(ld, tk),
            "binding_table is set but the bond model is %d (%s): the table is used only with "
            "binding = table (bond_model = 3)",
            p->bond_model,
            p->bond_model >= 0 && p->bond_model < 4 ? BOND_MODEL_WHAT[p->bond_model] : "?");
        return;
    }
    if (!table_mode || (tk->set && !tk->valid))
        return;
    if (!tk->set || sr->ntable == 0) {
        const struct keyval *at = bk->set ? bk : bm;
        tape_note_at(
            ld, tape_origin_of_key(ld, at),
            "the bond model is the table (binding = table) but binding_table has no entry: no "
            "two vertices bind");
        return;
    }
    int pair_line[TS_MAX_SPECIES][TS_MAX_SPECIES] = {{0}};
    for (size_t j = 0; j < sr->ntable; j++) {
        const char *e = sr->table[j].text;
        struct origin at = tape_origin_of_line(ld, sr->table[j].line);
        const char *colon = strchr(e, ':'), *eq = strchr(e, '=');
        if (!colon || !eq || eq < colon) {
            tape_error_at(
                ld, at,
                "binding_table entry \"%s\" is not of the form \"a:b=w\" (two species names "
                "and a binding strength)",
                e);
            continue;
        }
        char a[64], b[64], num[64];
        const char *parts[3][2] = {{e, colon}, {colon + 1, eq}, {eq + 1, e + strlen(e)}};
        char *out[3] = {a, b, num};
        bool too_long = false;
        for (int k = 0; k < 3; k++) {
            const char *x = parts[k][0], *y = parts[k][1];
            while (x < y && blank(*x))
                x++;
            while (y > x && blank(y[-1]))
                y--;
            if ((size_t)(y - x) >= sizeof a) {
                too_long = true;
                y = x + sizeof a - 1;
            }
            memcpy(out[k], x, (size_t)(y - x));
            out[k][y - x] = '\0';
        }
        int sa = species_index(p, a), sb = species_index(p, b);
        char context[128];
        snprintf(context, sizeof context, "binding_table entry \"%.80s\"", e);
        if (too_long || sa < 0 || sb < 0) {
            if (sa < 0)
                tape_unknown_species(ld, at, a, context, p);
            if (sb < 0 && strcmp(a, b) != 0)
                tape_unknown_species(ld, at, b, context, p);
            continue;
        }
        char *end;
        errno = 0;
        double x = strtod(num, &end);
        if (num[0] == '\0' || *end != '\0' || errno == ERANGE || !isfinite(x)) {
            tape_error_at(ld, at, "%s: the binding strength '%s' is not a finite number", context,
                          num);
            continue;
        }
        if (pair_line[sa][sb]) {
            tape_error_at(ld, at, "%s: the pair %s:%s is given twice (first at line %d)", context,
                          a, b, pair_line[sa][sb]);
            continue;
        }
        pair_line[sa][sb] = pair_line[sb][sa] = sr->table[j].line;
        p->bind_table[sa][sb] = p->bind_table[sb][sa] = x;
    }
}

/* convert sections -> p->conversion[]. */
void tape_build_conversions(struct load *ld, const struct scan_result *sr, const bool *ok,
                            ts_params *p)
{
    int n = 0;
    for (size_t j = 0; j < sr->nsecs; j++) {
        const struct section *s = &sr->secs[j];
        if (s->kind != SEC_CONVERT)
            continue;
        if (n == TS_MAX_CONVERSIONS) {
            tape_error_line(ld, s->line, "too many convert sections: at most %d",
                            TS_MAX_CONVERSIONS);
            break;
        }
        static const int required[] = {S_FROM, S_TO, S_FRACTION, S_AT};
        bool complete = true;
        for (size_t r = 0; r < sizeof required / sizeof *required; r++) {
            if (!s->vals[required[r]].set) {
                tape_error_line(
                    ld, s->line,
                    "convert section without %s (from, to, fraction and at_iteration are "
                    "required)",
                    tape_skey[required[r]].name);
                complete = false;
            } else if (!s->vals[required[r]].valid) {
                complete = false;
            }
        }
        int idx[2] = {-1, -1};
        static const int ends[2] = {S_FROM, S_TO};
        for (int k = 0; k < 2; k++) {
            const struct keyval *kv = &s->vals[ends[k]];
            if (!kv->set || !kv->valid)
                continue;
            idx[k] = species_index(p, kv->raw);
            if (idx[k] < 0) {
                char context[32];
                snprintf(context, sizeof context, "convert %s", tape_skey[ends[k]].name);
                tape_unknown_species(ld, tape_origin_of_key(ld, kv), kv->raw, context, p);
                complete = false;
            }
        }
        if (idx[0] >= 0 && idx[0] == idx[1]) {
            tape_error_line(ld, s->line, "convert section: from and to are the same species '%s'",
                            p->species[idx[0]].name);
            complete = false;
        }
        if (!complete)
            continue;
        ts_conversion *cv = &p->conversion[n++];
        cv->from = idx[0];
        cv->to = idx[1];
        cv->fraction = s->vals[S_FRACTION].v.f;
        cv->at_iteration = s->vals[S_AT].v.i;
        if (ok[K_INITITER] && ok[K_ITERATIONS] && cv->at_iteration >= p->inititer + p->iterations)
            tape_note_at(ld, tape_origin_of_key(ld, &s->vals[S_AT]),
                         "convert at_iteration = %ld: the run has %ld iterations (inititer + "
                         "iterations), so this conversion does not happen in it",
                         cv->at_iteration, p->inititer + p->iterations);
    }
    p->nconversions = n;
}
