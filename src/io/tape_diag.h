/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_diag: the diagnostics of the tape reader and the suggestions they make. Messages are
 * collected with where they point (a line of the effective tape text, the command line, or the
 * whole file), then sorted and printed in GCC's form ("path:line: error: ..."); unknown keys and
 * species get the closest known name by edit distance, and the names of other trisurf-ng versions
 * their new name. */
#ifndef TS_IO_TAPE_DIAG_H
#define TS_IO_TAPE_DIAG_H

#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "ioerr.h"
#include "params.h"
#include "tape_keys.h"

#define TS_PRINTF TS_IO_PRINTF

enum severity { SEV_NOTE, SEV_ERROR };

/* Where a diagnostic points: a line of the tape, the command line, or the tape as a whole. */
struct origin {
    int line; /* >= 1: tape line; 0: no line */
    bool cmdline;
};

struct diag {
    struct origin at;
    enum severity sev;
    int seq;
    char *msg;
};

/* One load: everything a diagnostic needs. libconfuse's error callback finds it through a hidden
 * option (lc_context_of in tape_confuse.c), so no global is needed. */
struct load {
    const char *name;
    struct diag *diags;
    size_t ndiags, cap;
    int nerrors;
    bool oom;
    /* line origins of the effective text */
    const unsigned char *cmdline_line; /* [line] != 0: the line comes from -c */
    int nlines;                        /* lines in cmdline_line (1..nlines) */
    int file_lines;                    /* lines of the file */
    bool appended;                     /* overrides appended after the file's lines */
    /* libconfuse pass */
    bool lc_report;
    int lc_errors;
};

/* The origin of a line of the effective text: the tape's line, or the command line for a line that
 * -c replaced or appended. */
struct origin tape_origin_of_line(const struct load *ld, int line);
void tape_vdiag(struct load *ld, enum severity sev, struct origin at, const char *fmt, va_list ap);
TS_PRINTF(3, 4) void tape_error_at(struct load *ld, struct origin at, const char *fmt, ...);
TS_PRINTF(3, 4) void tape_note_at(struct load *ld, struct origin at, const char *fmt, ...);
/* An error on a line of the effective text. */
TS_PRINTF(3, 4) void tape_error_line(struct load *ld, int line, const char *fmt, ...);
/* Print the collected diagnostics to err (NULL: discard): command line first, then the whole-file
 * ones, then by line, in the order they were made within a line; frees them. */
void tape_flush_diags(struct load *ld, FILE *err);

/* Suggestions */

/* Appended to a message about a value or key that ends in ';'. */
extern const char tape_semicolon_hint[];
/* The closest of names[0..n) to word, if close enough to be a likely typo, else NULL. */
const char *tape_closest(const char *word, const char *const *names, int n);
/* An unknown global key (context: NULL, or e.g. "tape option 'x=1'"). */
void tape_unknown_key(struct load *ld, struct origin at, const char *word, const char *context);
/* An unknown key inside a section; where describes it ("species 'convex'", "convert section"). */
void tape_unknown_section_key(struct load *ld, int line, sec_kind kind, const char *word,
                              const char *where);
/* An unknown species name in context (e.g. "convert from"), among the species of p. */
void tape_unknown_species(struct load *ld, struct origin at, const char *name, const char *context,
                          const ts_params *p);

#endif
