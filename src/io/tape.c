/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape: tape file + -c overrides -> ts_params, with file:line diagnostics. This file is the
 * pipeline; each stage is a file of its own (docs/architecture.md, "The tape reader").
 *
 * Pipeline (ts_tape_load):
 *   1. read the file; parse the override items (tape_overrides.c);
 *   2. build the effective text (overrides applied as the reference does, §9.3); replaced lines
 *      keep their line numbers and appended lines come after the file, so every line has an
 *      origin: a file line or "<command-line>" (tape_overrides.c);
 *   3. our scanner, which mirrors libconfuse 3.3's lexer (tape_lex.c) and grammar (tape_scan.c)
 *      for scalar options, the one list option (binding_table) and the `species NAME { }` /
 *      `convert { }` sections, walks the effective text and reports every unknown key (with a
 *      suggestion, tape_diag.c), syntax error and type error with its true line, recording where
 *      each key of the key table (tape_keys.c) was last set;
 *   4. libconfuse parses the same text (from the file itself when no override applies) and is the
 *      authority for the values; its own messages are shown only if our scanner found nothing (it
 *      stops at its first error, and 3.3 miscounts lines after every comment) (tape_confuse.c);
 *   5. range and cross-key checks, each citing the line where the key was set (tape_checks.c);
 *   6. the species table (from the sections, or from the legacy keys), the binding mode and
 *      table, and the conversions (tape_sections.c); then the core's ts_params_check_species.
 * Diagnostics are collected, sorted by line and printed at the end (tape_diag.c).
 * Overrides (-c) set global keys only and never replace a line inside a section or a list.
 * Must not: touch the core beyond params.h, leak cfg_t, keep mutable globals. */
#define _POSIX_C_SOURCE 200809L

#include "tape.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tape_checks.h"
#include "tape_confuse.h"
#include "tape_diag.h"
#include "tape_keys.h"
#include "tape_overrides.h"
#include "tape_sbuf.h"
#include "tape_scan.h"
#include "tape_sections.h"

static char *dup_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

void ts_tape_clear(ts_tape *t)
{
    if (!t)
        return;
    free(t->text);
    free(t->path);
    memset(t, 0, sizeof *t);
}

/* path: the file to hand to cfg_parse when the effective text is the file's text, else NULL. */
static int load(const char *name, const char *text, const char *path, const char *overrides,
                ts_tape *t, FILE *err)
{
    struct load ld = {.name = name};
    struct scan_result *sr = calloc(1, sizeof *sr);
    struct override *ov = NULL;
    size_t nov = 0;
    unsigned char *cmdline_line = NULL;
    char *effective = NULL;
    bool ok[NKEYS];
    int rc = TS_TAPE_BAD_INPUT;

    memset(t, 0, sizeof *t);
    ts_params_defaults(&t->p);
    if (!sr) {
        ld.oom = true;
        goto done;
    }

    /* 1-2: overrides and the effective text */
    nov = tape_parse_overrides(&ld, overrides, &ov);
    effective = tape_apply_overrides(&ld, text, ov, nov, &cmdline_line);
    if (!effective) {
        ld.oom = true;
        goto done;
    }
    if (nov > 0)
        path = NULL; /* libconfuse must see the text with the overrides */

    /* 3: scanner */
    tape_scan(&ld, effective, sr);
    if (ld.oom)
        goto done;
    bool scan_clean = ld.nerrors == 0;

    /* 4: libconfuse */
    ld.lc_report = scan_clean;
    int lrc = tape_lc_parse(&ld, path, effective, sr, scan_clean);
    if (lrc == -2) {
        ld.oom = true;
        goto done;
    }
    if (lrc == -1) {
        tape_error_at(&ld, (struct origin){0, false}, "cannot read tape: %s", strerror(errno));
        rc = TS_TAPE_IO_ERROR;
        goto done;
    }
    if (lrc == 1 && scan_clean && ld.lc_errors == 0)
        tape_error_at(&ld, (struct origin){0, false}, "libconfuse could not parse the tape");

    /* 5: notes, range checks, cross-key checks */
    if (sr->nlegacy > 0) {
        char list[160] = "";
        for (int j = 0; j < sr->nlegacy; j++) {
            strcat(list, j ? ", " : "");
            strcat(list, tape_key[sr->legacy[j]].name);
        }
        tape_note_at(&ld, tape_origin_of_line(&ld, sr->legacy_line),
                     "%s %s %s accepted and ignored (single-core program)",
                     sr->nlegacy > 1 ? "keys" : "key", list, sr->nlegacy > 1 ? "are" : "is");
    }
    tape_note_ignored(&ld, sr);
    for (int k = 0; k < NKEYS; k++) {
        const struct keyval *kv = &sr->vals[k];
        ok[k] = !kv->set || kv->valid;
        if (kv->set && kv->valid) {
            int before = ld.nerrors;
            tape_check_key(&ld, k, kv);
            ok[k] = ld.nerrors == before;
        }
    }
    /* store what is valid (also on error, for the cross-key checks); of the two spellings of the
     * adhesion cutoff the one set last wins */
    for (int k = 0; k < NKEYS; k++) {
        const struct keyval *kv = &sr->vals[k];
        if (!kv->set || !ok[k])
            continue;
        if (k == K_ADHCUT || k == K_ADHCUT_ALIAS) {
            int other = k == K_ADHCUT ? K_ADHCUT_ALIAS : K_ADHCUT;
            if (sr->vals[other].set && sr->vals[other].seq > kv->seq)
                continue;
        }
        tape_store(&t->p, k, &kv->v);
    }
    bool have_species = false;
    for (size_t j = 0; j < sr->nsecs; j++) {
        struct section *sec = &sr->secs[j];
        have_species |= sec->kind == SEC_SPECIES;
        for (int k = 0; k < NSKEYS; k++) {
            struct keyval *kv = &sec->vals[k];
            if (kv->set && kv->valid) {
                int before = ld.nerrors;
                tape_check_spec(&ld, &tape_skey[k], -1, kv);
                kv->valid = ld.nerrors == before;
            }
        }
    }
    tape_check_cross(&ld, sr->vals, ok, &t->p, have_species);

    /* 6: species, binding, conversions; then the core's own check of the species table */
    int sp_line[TS_MAX_SPECIES];
    tape_build_species(&ld, sr, ok, &t->p, sp_line);
    tape_build_binding(&ld, sr, ok, &t->p);
    tape_build_scheme(&ld, sr, ok, &t->p);
    tape_build_conversions(&ld, sr, ok, &t->p);
    if (ld.nerrors == 0) {
        int which = -1;
        const char *problem = ts_params_check_species(&t->p, &which);
        bool sp = which >= 0 && which < TS_MAX_SPECIES;
        if (problem)
            tape_error_at(&ld, tape_origin_of_line(&ld, sp ? sp_line[which] : 0), "%s%s%s%s",
                          sp ? "species '" : "", sp ? t->p.species[which].name : "",
                          sp ? "': " : "", problem);
    }
    if (ld.oom)
        goto done;

    if (ld.nerrors == 0) {
        t->text = effective;
        effective = NULL;
        t->path = dup_string(name);
        if (!t->path)
            ld.oom = true;
        else
            rc = TS_TAPE_OK;
    }

done:
    if (ld.oom) {
        tape_error_at(&ld, (struct origin){0, false}, "out of memory");
        rc = TS_TAPE_IO_ERROR;
    }
    tape_flush_diags(&ld, err);
    tape_scan_result_free(sr);
    for (size_t j = 0; j < nov; j++)
        free(ov[j].item);
    free(ov);
    free(effective);
    free(cmdline_line);
    if (rc != TS_TAPE_OK)
        ts_tape_clear(t);
    return rc;
}

int ts_tape_load_text(const char *name, const char *text, const char *overrides, ts_tape *t,
                      FILE *err)
{
    if (!name)
        name = "<tape>";
    if (!t || !text) {
        if (err)
            fprintf(err, "%s: error: no tape text\n", name);
        if (t)
            memset(t, 0, sizeof *t);
        return TS_TAPE_IO_ERROR;
    }
    return load(name, text, NULL, overrides, t, err);
}

int ts_tape_read_file(const char *path, size_t max_bytes, char **text, FILE *err)
{
    *text = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) {
        if (err)
            fprintf(err, "%s: error: cannot open tape: %s\n", path, strerror(errno));
        return TS_TAPE_IO_ERROR;
    }
    struct sbuf b = {0};
    char chunk[8192];
    size_t n;
    while ((max_bytes == 0 || b.len <= max_bytes) && (n = fread(chunk, 1, sizeof chunk, f)) > 0)
        sb_putn(&b, chunk, n);
    int read_errno = errno;
    bool failed = ferror(f) != 0;
    fclose(f);
    char *s = sb_finish(&b);
    if (!s) {
        if (err)
            fprintf(err, "%s: error: cannot read tape: out of memory\n", path);
        return TS_TAPE_NO_MEMORY;
    }
    if (failed) {
        if (err)
            fprintf(err, "%s: error: cannot read tape: %s\n", path, strerror(read_errno));
        free(s);
        return TS_TAPE_IO_ERROR;
    }
    if (max_bytes > 0 && b.len > max_bytes) {
        if (err)
            fprintf(err, "%s: error: the tape is more than the limit of %zu bytes; refused\n", path,
                    max_bytes);
        free(s);
        return TS_TAPE_BAD_INPUT;
    }
    if (strlen(s) != b.len) {
        int line = 1;
        for (const char *c = s; *c; c++)
            line += *c == '\n';
        if (err)
            fprintf(err, "%s:%d: error: the tape contains a NUL byte (not a text file?)\n", path,
                    line);
        free(s);
        return TS_TAPE_BAD_INPUT;
    }
    *text = s;
    return TS_TAPE_OK;
}

int ts_tape_load(const char *path, const char *overrides, ts_tape *t, FILE *err)
{
    if (t)
        memset(t, 0, sizeof *t);
    if (!path || !t) {
        if (err)
            fprintf(err, "error: no tape path given\n");
        return TS_TAPE_IO_ERROR;
    }
    char *text;
    int rc = ts_tape_read_file(path, 0, &text, err);
    if (rc != TS_TAPE_OK)
        return rc == TS_TAPE_NO_MEMORY ? TS_TAPE_IO_ERROR : rc;
    rc = load(path, text, path, overrides, t, err);
    free(text);
    return rc;
}
