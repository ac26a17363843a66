/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_checks: the checks of tape_checks.h. */
#include "tape_checks.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Bounds print as integers when they are. */
static void fmt_num(char *buf, size_t n, double x)
{
    if (x == floor(x) && fabs(x) < 1e15)
        snprintf(buf, n, "%.0f", x);
    else
        snprintf(buf, n, "%g", x);
}

static void describe_rule(const struct key_spec *ks, char *buf, size_t n)
{
    char lo[32], hi[32];
    fmt_num(lo, sizeof lo, ks->lo);
    fmt_num(hi, sizeof hi, ks->hi);
    switch (ks->rule) {
    case R_ANY: snprintf(buf, n, "any finite value"); break;
    case R_GE: snprintf(buf, n, "%s >= %s", ks->name, lo); break;
    case R_GT: snprintf(buf, n, "%s > %s", ks->name, lo); break;
    case R_GE_LE: snprintf(buf, n, "%s <= %s <= %s", lo, ks->name, hi); break;
    case R_GT_LE: snprintf(buf, n, "%s < %s <= %s", lo, ks->name, hi); break;
    case R_ZERO: snprintf(buf, n, "%s = 0", ks->name); break;
    case R_OFF: snprintf(buf, n, "%s >= 0", ks->name); break;
    case R_SET: {
        size_t used = 0;
        buf[0] = '\0';
        for (int v = 0; v < 32 && used < n; v++) {
            if (ks->set & BIT(v)) {
                int w = snprintf(buf + used, n - used, "%s%d", used ? ", " : "", v);
                if (w < 0)
                    break;
                used += (size_t)w;
            }
        }
        break;
    }
    }
}

static double as_double(const struct key_spec *ks, const union value *v)
{
    return ks->type == VT_FLOAT ? v->f : (double)v->i;
}

static bool rule_ok(const struct key_spec *ks, double x)
{
    switch (ks->rule) {
    case R_ANY: return true;
    case R_GE: return x >= ks->lo;
    case R_GT: return x > ks->lo;
    case R_GE_LE: return x >= ks->lo && x <= ks->hi;
    case R_GT_LE: return x > ks->lo && x <= ks->hi;
    case R_ZERO: return x == 0;
    case R_OFF: return x == 0;
    case R_SET: return x >= 0 && x < 32 && x == floor(x) && (ks->set & BIT((int)x));
    }
    return false;
}

void tape_check_spec(struct load *ld, const struct key_spec *ks, int key, const struct keyval *kv)
{
    struct origin at = tape_origin_of_key(ld, kv);
    if (ks->type == VT_BOOL || ks->type == VT_STR || ks->type == VT_LIST)
        return;
    if (ks->type == VT_FLOAT && !isfinite(kv->v.f)) {
        tape_error_at(ld, at, "%s = %s is not a finite number", ks->name, kv->raw);
        return;
    }
    double x = as_double(ks, &kv->v);
    if (key == K_CONSTVOL && kv->v.i == 1) {
        tape_error_at(
            ld, at,
            "constvolswitch = 1 (compensating move) is broken in the reference simulator and "
            "not supported; use constvolswitch = 2 (tolerance)");
        return;
    }
    if (key == K_CURV && kv->v.i == 10) {
        tape_error_at(
            ld, at,
            "curvature_model = 10: tensor model 10 is not supported (reference D25); allowed "
            "values: 0, 1, 2");
        return;
    }
    if (rule_ok(ks, x)) {
        if (ks->store == ST_INT && kv->v.i > INT_MAX)
            tape_error_at(ld, at, "%s = %s is too large (at most %d)", ks->name, kv->raw, INT_MAX);
        return;
    }
    char allowed[160];
    describe_rule(ks, allowed, sizeof allowed);
    if (ks->rule == R_ZERO || (ks->rule == R_OFF && x > 0))
        tape_error_at(ld, at, "%s = %s: %s not supported by this simulator (%s must be 0)",
                      ks->name, kv->raw, ks->text, ks->name);
    else if (ks->rule == R_SET)
        tape_error_at(ld, at, "%s = %s is not allowed (allowed values: %s)", ks->name, kv->raw,
                      allowed);
    else
        tape_error_at(ld, at, "%s = %s is out of range (allowed: %s)", ks->name, kv->raw, allowed);
}

void tape_check_key(struct load *ld, int key, const struct keyval *kv)
{
    tape_check_spec(ld, &tape_key[key], key, kv);
}

/* Checks across keys, on the values that passed their own checks. */
void tape_check_cross(struct load *ld, const struct keyval *vals, const bool *ok,
                      const ts_params *p, bool have_species)
{
    /* number_of_vertices_with_c0 <= N = 5 nshell^2 + 2 (species sections check their counts) */
    if (ok[K_NSHELL] && ok[K_NCMC] && !have_species) {
        long n = 5L * p->nshell * p->nshell + 2;
        if (p->ncmc > n) {
            const struct keyval *at = vals[K_NCMC].set ? &vals[K_NCMC] : &vals[K_NSHELL];
            tape_error_at(ld, tape_origin_of_key(ld, at),
                          "number_of_vertices_with_c0 = %d%s exceeds the number of vertices N = "
                          "5*nshell^2+2 = %ld (nshell = %d)",
                          p->ncmc, vals[K_NCMC].set ? "" : " (default)", n, p->nshell);
        }
    }
    /* sphere and cylinder substrates need a radius */
    if (ok[K_ADHMODEL] && ok[K_ADHRAD] &&
        (p->adhesion_model == TS_ADH_SPHERE || p->adhesion_model == TS_ADH_CYLINDER) &&
        !(p->adhesion_radius > 0)) {
        const struct keyval *at = vals[K_ADHRAD].set ? &vals[K_ADHRAD] : &vals[K_ADHMODEL];
        tape_error_at(ld, tape_origin_of_key(ld, at),
                      "adhesion_radius = %g: type_of_adhesion_model = %d (%s substrate) needs "
                      "adhesion_radius > 0",
                      p->adhesion_radius, p->adhesion_model,
                      p->adhesion_model == TS_ADH_SPHERE ? "spherical" : "cylindrical");
    }
    if (vals[K_PRESSURE].set && ok[K_PRESSURE] && ok[K_PSWITCH] && p->pressure != 0 &&
        !p->pressure_on)
        tape_note_at(ld, tape_origin_of_key(ld, &vals[K_PRESSURE]),
                     "pressure = %s is set but pswitch = 0: the pressure term is off",
                     vals[K_PRESSURE].raw);
    if (ok[K_ADHMODEL] && ok[K_ADHSWITCH] && p->adhesion_model != TS_ADH_NONE && !p->adhesion_on)
        tape_note_at(ld, tape_origin_of_key(ld, &vals[K_ADHMODEL]),
                     "adhesion model %d is set but adhesion_switch = 0: adhesion is off",
                     p->adhesion_model);
}

/* curvature_scheme, by name (ts_scheme; docs/physics.md "Curvature schemes"). */
static const char *const SCHEME_NAMES[] = {"cotangent", "cotangent_mixed", "julicher"};
_Static_assert(sizeof SCHEME_NAMES / sizeof *SCHEME_NAMES == TS_SCHEME_LAST + 1,
               "a curvature scheme was added: name it in SCHEME_NAMES and docs/tape.md");

void tape_build_scheme(struct load *ld, const struct scan_result *sr, const bool *ok, ts_params *p)
{
    const struct keyval *kv = &sr->vals[K_SCHEME];
    if (kv->set && kv->valid) {
        int scheme = -1;
        for (int s = 0; s <= TS_SCHEME_LAST; s++)
            if (strcmp(kv->raw, SCHEME_NAMES[s]) == 0)
                scheme = s;
        if (scheme < 0) {
            tape_error_at(ld, tape_origin_of_key(ld, kv),
                          "curvature_scheme = %s is not allowed (allowed values: cotangent, "
                          "cotangent_mixed, julicher)",
                          kv->raw);
            return;
        }
        p->scheme = (ts_scheme)scheme;
    }
    /* where the schemes break (docs/physics.md, "Curvature schemes") */
    const struct keyval *dk = &sr->vals[K_DMAX], *ok_ = &sr->vals[K_OBTUSE];
    if (ok[K_DMAX] && ok[K_OBTUSE] && p->dmax >= 2 && p->scheme == TS_SCHEME_COTAN &&
        !p->prevent_obtuse)
        tape_note_at(
            ld, tape_origin_of_key(ld, dk->set ? dk : kv),
            "dmax = %g >= 2 with curvature_scheme = cotangent: triangles can become almost "
            "degenerate, the circumcentric dual areas negative and the bending energy unbounded "
            "below; curvature_scheme = cotangent_mixed or julicher (or prevent_obtuse = 1) keep "
            "it bounded",
            p->dmax);
    if (ok[K_OBTUSE] && p->prevent_obtuse)
        tape_note_at(
            ld, tape_origin_of_key(ld, ok_),
            "prevent_obtuse = 1: flipping the bond between two acute triangles makes an obtuse "
            "one, so almost no bond flip is accepted and the mesh keeps its initial "
            "connectivity");
}

/* One note per reason naming the KIND_IGNORED keys the tape sets (in the order of the key table),
 * at the line of the first of them; each key is named once. */
void tape_note_ignored(struct load *ld, const struct scan_result *sr)
{
    bool done[NKEYS] = {false};
    for (int k = 0; k < NKEYS; k++) {
        if (done[k] || tape_key[k].kind != KIND_IGNORED || !sr->vals[k].set)
            continue;
        char list[256] = "";
        int n = 0, line = sr->vals[k].line;
        for (int j = k; j < NKEYS; j++) {
            const struct keyval *kv = &sr->vals[j];
            if (tape_key[j].kind != KIND_IGNORED || !kv->set ||
                strcmp(tape_key[j].text, tape_key[k].text) != 0)
                continue;
            done[j] = true;
            strcat(list, n++ ? ", " : "");
            strcat(list, tape_key[j].name);
            if (kv->line < line)
                line = kv->line;
        }
        tape_note_at(ld, tape_origin_of_line(ld, line), "%s %s %s accepted and ignored (%s)",
                     n > 1 ? "keys" : "key", list, n > 1 ? "are" : "is", tape_key[k].text);
    }
}
