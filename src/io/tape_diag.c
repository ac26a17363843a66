/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_diag: collecting, sorting and printing diagnostics; suggestions for unknown names. */
#include "tape_diag.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct origin tape_origin_of_line(const struct load *ld, int line)
{
    struct origin o = {line, false};
    if ((line >= 1 && line <= ld->nlines && ld->cmdline_line[line]) ||
        (line > ld->file_lines && ld->appended)) {
        o.line = 0;
        o.cmdline = true;
    }
    return o;
}

void tape_vdiag(struct load *ld, enum severity sev, struct origin at, const char *fmt, va_list ap)
{
    va_list aq;
    va_copy(aq, ap);
    int n = vsnprintf(NULL, 0, fmt, aq);
    va_end(aq);
    if (sev == SEV_ERROR)
        ld->nerrors++;
    if (n < 0)
        return;
    char *msg = malloc((size_t)n + 1);
    if (!msg || (ld->ndiags == ld->cap && ld->cap > SIZE_MAX / 2 / sizeof *ld->diags)) {
        free(msg);
        ld->oom = true;
        return;
    }
    vsnprintf(msg, (size_t)n + 1, fmt, ap);
    if (ld->ndiags == ld->cap) {
        size_t cap = ld->cap ? 2 * ld->cap : 16;
        struct diag *d = realloc(ld->diags, cap * sizeof *d);
        if (!d) {
            free(msg);
            ld->oom = true;
            return;
        }
        ld->diags = d;
        ld->cap = cap;
    }
    ld->diags[ld->ndiags] = (struct diag){at, sev, (int)ld->ndiags, msg};
    ld->ndiags++;
}

TS_PRINTF(3, 4) void tape_error_at(struct load *ld, struct origin at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    tape_vdiag(ld, SEV_ERROR, at, fmt, ap);
    va_end(ap);
}

TS_PRINTF(3, 4) void tape_note_at(struct load *ld, struct origin at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    tape_vdiag(ld, SEV_NOTE, at, fmt, ap);
    va_end(ap);
}

/* An error on a line of the effective text. */
TS_PRINTF(3, 4) void tape_error_line(struct load *ld, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    tape_vdiag(ld, SEV_ERROR, tape_origin_of_line(ld, line), fmt, ap);
    va_end(ap);
}

static int diag_order(const void *a, const void *b)
{
    const struct diag *x = a, *y = b;
    /* command line first, then the whole-file ones, then by line; stable through seq */
    int kx = x->at.cmdline ? 0 : x->at.line == 0 ? 1 : 2;
    int ky = y->at.cmdline ? 0 : y->at.line == 0 ? 1 : 2;
    if (kx != ky)
        return kx - ky;
    if (x->at.line != y->at.line)
        return x->at.line < y->at.line ? -1 : 1;
    return x->seq - y->seq;
}

void tape_flush_diags(struct load *ld, FILE *err)
{
    if (ld->ndiags > 1)
        qsort(ld->diags, ld->ndiags, sizeof *ld->diags, diag_order);
    for (size_t i = 0; i < ld->ndiags; i++) {
        const struct diag *d = &ld->diags[i];
        const char *sev = d->sev == SEV_ERROR ? "error" : "note";
        /* a line printed just before is not printed again (a -c override of a key the tape sets on
         * two lines is checked at each, and both come out as "<command-line>: ..."); sorting made the
         * two neighbours */
        const struct diag *p = i > 0 ? &ld->diags[i - 1] : NULL;
        const bool same_place = p && p->at.cmdline == d->at.cmdline && (d->at.cmdline || p->at.line == d->at.line);
        const bool repeat = same_place && p->sev == d->sev && strcmp(p->msg, d->msg) == 0;
        if (err && !repeat) {
            if (d->at.cmdline)
                fprintf(err, "<command-line>: %s: %s\n", sev, d->msg);
            else if (d->at.line > 0)
                fprintf(err, "%s:%d: %s: %s\n", ld->name, d->at.line, sev, d->msg);
            else
                fprintf(err, "%s: %s: %s\n", ld->name, sev, d->msg);
        }
    }
    for (size_t i = 0; i < ld->ndiags; i++) free(ld->diags[i].msg);
    free(ld->diags);
    ld->diags = NULL;
    ld->ndiags = ld->cap = 0;
}

/* ------------------------------------------------------------------------------------------------
 * Suggestions: unknown keys and species, by edit distance
 * ---------------------------------------------------------------------------------------------- */

/* ';' is a word character for libconfuse: "count = 3;" has the value "3;" */
const char tape_semicolon_hint[] =
    " (';' does not end an assignment in a tape: use a new line or a blank)";

static int lower(int c)
{
    return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c;
}

/* Edit distance with adjacent transpositions (optimal string alignment), case-insensitive;
 * -1 if a word is too long to bother. */
static int edit_distance(const char *a, const char *b)
{
    enum { MAXW = 64 };
    size_t na = strlen(a), nb = strlen(b);
    if (na >= MAXW || nb >= MAXW)
        return -1;
    int d[3][MAXW + 1]; /* rows i-2, i-1, i (mod 3) */
    for (size_t j = 0; j <= nb; j++)
        d[0][j] = (int)j;
    for (size_t i = 1; i <= na; i++) {
        int *cur = d[i % 3], *prev = d[(i - 1) % 3], *prev2 = d[(i + 1) % 3];
        cur[0] = (int)i;
        for (size_t j = 1; j <= nb; j++) {
            int ca = lower((unsigned char)a[i - 1]), cb = lower((unsigned char)b[j - 1]);
            int best = prev[j - 1] + (ca != cb);
            if (prev[j] + 1 < best)
                best = prev[j] + 1;
            if (cur[j - 1] + 1 < best)
                best = cur[j - 1] + 1;
            if (i > 1 && j > 1 && ca == lower((unsigned char)b[j - 2]) &&
                lower((unsigned char)a[i - 2]) == cb && prev2[j - 2] + 1 < best)
                best = prev2[j - 2] + 1;
            cur[j] = best;
        }
    }
    return d[na % 3][nb];
}

/* The tape_closest of names[0..n) to word, if close enough to be a likely typo. */
const char *tape_closest(const char *word, const char *const *names, int n)
{
    int best = -1, bestd = 0;
    for (int k = 0; k < n; k++) {
        int d = edit_distance(word, names[k]);
        if (d >= 0 && (best < 0 || d < bestd)) {
            best = k;
            bestd = d;
        }
    }
    int limit = (int)strlen(word) / 3;
    if (limit < 1)
        limit = 1;
    return best >= 0 && bestd <= limit ? names[best] : NULL;
}

static const char *suggest_key(const char *word)
{
    return tape_closest(word, tape_key_names, NKEYS);
}

void tape_unknown_key(struct load *ld, struct origin at, const char *word, const char *context)
{
    bool is_name =
        (word[0] >= 'A' && word[0] <= 'Z') || (word[0] >= 'a' && word[0] <= 'z') || word[0] == '_';
    if (!is_name && !context) {
        tape_error_at(ld, at, "expected a key, got '%s'%s", word,
                      word[0] == ';' ? tape_semicolon_hint : "");
        return;
    }
    const char *use = tape_renamed(word);
    if (use) {
        tape_error_at(ld, at,
                      "unknown key '%s'%s%s; did you mean '%s'? ('%s' is a name of other "
                      "trisurf-ng versions)",
                      word, context ? " in " : "", context ? context : "", use, word);
        return;
    }
    int sk = tape_find_skey(word, IN_SP | IN_CV);
    if (sk >= 0) {
        tape_error_at(
            ld, at, "unknown key '%s'%s%s: '%s' is a key of %s sections, not a global key", word,
            context ? " in " : "", context ? context : "", word, tape_skey_sections(word));
        return;
    }
    const char *s = suggest_key(word);
    if (s)
        tape_error_at(ld, at, "unknown key '%s'%s%s; did you mean '%s'?", word,
                      context ? " in " : "", context ? context : "", s);
    else
        tape_error_at(ld, at, "unknown key '%s'%s%s (the accepted keys are listed in docs/tape.md)",
                      word, context ? " in " : "", context ? context : "");
}

/* An unknown key inside a section; where describes it ("species 'convex'", "convert section"). */
void tape_unknown_section_key(struct load *ld, int line, sec_kind kind, const char *word,
                              const char *where)
{
    const unsigned in = 1u << kind;
    const char *names[NSKEYS];
    int n = 0;
    for (int k = 0; k < NSKEYS; k++)
        if (tape_skey_in[k] & in)
            names[n++] = tape_skey[k].name;
    if (tape_find_key(word) >= 0) {
        tape_error_line(ld, line,
                        "unknown key '%s' in %s: '%s' is a global key; set it outside the section",
                        word, where, word);
        return;
    }
    int other = tape_find_skey(word, (IN_SP | IN_CV) & ~in);
    if (other >= 0) {
        tape_error_line(ld, line, "unknown key '%s' in %s: '%s' is a key of %s sections", word,
                        where, word, kind == SEC_SPECIES ? "convert" : "species");
        return;
    }
    const char *s = tape_closest(word, names, n);
    char list[256] = "";
    for (int k = 0; k < n; k++) {
        strcat(list, k ? ", " : "");
        strcat(list, names[k]);
    }
    if (s)
        tape_error_line(ld, line, "unknown key '%s' in %s; did you mean '%s'?", word, where, s);
    else
        tape_error_line(ld, line, "unknown key '%s' in %s%s (the keys of %s sections: %s)", word,
                        where, word[0] == ';' ? tape_semicolon_hint : "", tape_sec_names[kind],
                        list);
}

void tape_unknown_species(struct load *ld, struct origin at, const char *name, const char *context,
                          const ts_params *p)
{
    const char *names[TS_MAX_SPECIES];
    char list[TS_MAX_SPECIES * 34] = "";
    for (int s = 0; s < p->nspecies; s++) {
        names[s] = p->species[s].name;
        strcat(list, s ? ", " : "");
        strcat(list, names[s]);
    }
    const char *near = tape_closest(name, names, p->nspecies);
    if (near)
        tape_error_at(ld, at,
                      "unknown species '%s' in %s; did you mean '%s'? (the species are: %s)", name,
                      context, near, list);
    else
        tape_error_at(ld, at, "unknown species '%s' in %s (the species are: %s)", name, context,
                      list);
}
