/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape: reads a tape (libconfuse syntax) and the -c "k=v,k=v" overrides into ts_params, with
 * GCC-style diagnostics ("path:line: error: ..."). Every key is type- and range-checked; all errors
 * of a tape are reported, not just the first. libconfuse stays inside tape_confuse.c; the other
 * tape_*.h headers are internal to the reader (docs/architecture.md, "The tape reader"). Keys:
 * docs/tape.md. */
#ifndef TS_IO_TAPE_H
#define TS_IO_TAPE_H

#include "params.h"

#include <stdio.h>

typedef struct ts_tape {
    ts_params p; /* parsed and range-checked values (ts_params_defaults() for keys not given).
                    The species table is always filled (p.nspecies >= 1): from the species
                    sections, or from the legacy keys as ts_params_legacy_species does; likewise
                    the binding table and the conversions (docs/tape.md) */
    char *text;  /* effective tape text: the file text with the -c overrides applied as the reference
                    does (reference-model.md §9.3): every uncommented line `key...` of an overridden key
                    is replaced by `key=value`; overrides that matched no line are appended, each after
                    a line "#--tape-options added". Without overrides: the file text, byte for byte. */
    char *path;  /* the tape path (or the name given to ts_tape_load_text) */
} ts_tape;

/* Return codes of ts_tape_load and ts_tape_load_text. */
enum {
    TS_TAPE_OK = 0,
    TS_TAPE_IO_ERROR = 1,  /* the file cannot be opened or read (or out of memory) */
    TS_TAPE_BAD_INPUT = 2, /* any error in the tape or in the overrides */
    TS_TAPE_NO_MEMORY = 3  /* ts_tape_read_file only: out of memory (ts_tape_load reports it as an I/O error) */
};

/* The file at path (a pipe works) into a NUL-terminated malloc'ed string *text (NULL on failure).
 * Returns TS_TAPE_OK; TS_TAPE_IO_ERROR if it cannot be opened or read; TS_TAPE_NO_MEMORY; or
 * TS_TAPE_BAD_INPUT if it holds a NUL byte or more than max_bytes bytes (0: no limit; reading stops
 * past the limit). The message, to err (may be NULL), names the file. */
int ts_tape_read_file(const char *path, size_t max_bytes, char **text, FILE *err);

/* Load and validate the tape at path. overrides may be NULL or "" or "k=v,k=v".
 * All diagnostics go to err (may be NULL: discarded), one per line, sorted: command-line ones first
 * ("<command-line>: error: ..."), then by line ("path:line: error: ...", "path:line: note: ...").
 * Notes can be printed on success too.
 * Returns TS_TAPE_OK, TS_TAPE_BAD_INPUT (errors printed) or TS_TAPE_IO_ERROR (the message names the
 * file and strerror). *t is overwritten (ts_tape_clear a previously loaded tape first); on a non-zero
 * return *t is cleared. Not thread-safe: libconfuse's scanner has global state. */
int ts_tape_load(const char *path, const char *overrides, ts_tape *t, FILE *err);

/* Same for tape text held in memory (the tape embedded in a VTU); name is used in messages and
 * stored in t->path. Same return codes. */
int ts_tape_load_text(const char *name, const char *text, const char *overrides, ts_tape *t,
                      FILE *err);

/* Free what t owns and zero it. Accepts NULL and a zeroed struct. */
void ts_tape_clear(ts_tape *t);

/* Names of all accepted keys, NULL-terminated, in the order of docs/tape.md. */
const char *const *ts_tape_keys(void);

#endif
