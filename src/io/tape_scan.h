/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_scan: the scanner pass. It walks the effective tape text with the lexer, following
 * libconfuse 3.3's grammar for scalar options, the one list option (binding_table) and the `species
 * NAME { }` / `convert { }` sections; reports every unknown key (with a suggestion), syntax error
 * and type error at its true line, recovers and goes on; and records the last assignment of each
 * key and where it was made. Values are converted as libconfuse's cfg_setopt does. */
#ifndef TS_IO_TAPE_SCAN_H
#define TS_IO_TAPE_SCAN_H

#include <stdbool.h>
#include <stddef.h>

#include "tape_diag.h"
#include "tape_keys.h"

/* The last assignment of a key. */
struct keyval {
    bool set;   /* assigned somewhere */
    bool valid; /* the last assignment converted without error */
    int line;   /* effective-text line of the last assignment */
    int seq;    /* order of the last assignment */
    char *raw;  /* value text of the last assignment */
    union value v;
};

/* One `species NAME { ... }` or `convert { ... }` section, as scanned. */
struct section {
    sec_kind kind;
    int line;    /* line of the section keyword */
    char *title; /* species: the name as written */
    int title_line;
    struct keyval vals[NSKEYS];
};

/* One entry of the binding_table list. */
struct list_item {
    char *text;
    int line;
};

struct scan_result {
    struct keyval vals[NKEYS];
    int legacy[4]; /* legacy keys in order of first appearance */
    int nlegacy;
    int legacy_line;
    struct section *secs; /* in order of appearance, both kinds */
    size_t nsecs, capsecs;
    struct list_item *table; /* binding_table: the items of its last assignment */
    size_t ntable, captable;
};

/* Scan text (the effective tape text) into r (zeroed by the caller); diagnostics to ld. */
void tape_scan(struct load *ld, const char *text, struct scan_result *r);
/* Free r and what it owns. Accepts NULL. */
void tape_scan_result_free(struct scan_result *r);
/* Where kv was set (no line if it was not). */
struct origin tape_origin_of_key(const struct load *ld, const struct keyval *kv);
/* "at line N" or "on the command line": where kv was set, in buf. */
const char *tape_where_set(const struct load *ld, const struct keyval *kv, char *buf, size_t n);

#endif
