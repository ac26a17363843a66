/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_confuse: the second parse, by libconfuse itself, of the text the scanner read; the values
 * must agree (docs/architecture.md, "The tape reader"). cfg_t never leaves tape_confuse.c. */
#ifndef TS_IO_TAPE_CONFUSE_H
#define TS_IO_TAPE_CONFUSE_H

#include <stdbool.h>

#include "tape_scan.h"

/* Parse with libconfuse (the file at path, or text when path is NULL); if compare, check that it
 * agrees with the scanner's sr and keep its values. libconfuse's own messages go to ld only if
 * ld->lc_report (ld->lc_errors counts them). Returns 0 ok, 1 parse error, -1 file error (errno
 * set), -2 out of memory. */
int tape_lc_parse(struct load *ld, const char *path, const char *text, struct scan_result *sr,
                  bool compare);

#endif
