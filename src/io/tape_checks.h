/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_checks: the range check of each value (its key's rule), the checks across keys (each citing
 * the line of the key it is about), the curvature scheme by name with the notes on where the
 * schemes break, and the notes naming the keys that are accepted but not acted on. */
#ifndef TS_IO_TAPE_CHECKS_H
#define TS_IO_TAPE_CHECKS_H

#include <stdbool.h>

#include "tape_scan.h"

/* The value of kv against the rule of ks (key: its enum key_id, or -1 for a section key). */
void tape_check_spec(struct load *ld, const struct key_spec *ks, int key, const struct keyval *kv);
void tape_check_key(struct load *ld, int key, const struct keyval *kv);
/* Checks across keys, on the values that passed their own checks (ok[key]), stored in p. */
void tape_check_cross(struct load *ld, const struct keyval *vals, const bool *ok,
                      const ts_params *p, bool have_species);
/* curvature_scheme by name into p->scheme, and the notes on dmax and prevent_obtuse. */
void tape_build_scheme(struct load *ld, const struct scan_result *sr, const bool *ok, ts_params *p);
/* One note per reason naming the KIND_IGNORED keys the tape sets. */
void tape_note_ignored(struct load *ld, const struct scan_result *sr);

#endif
