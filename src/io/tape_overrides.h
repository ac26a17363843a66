/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_overrides: the -c "key=value,key=value" items and the effective tape text they make, applied
 * as the reference does (reference-model.md §9.3): a line `key...` outside comments, sections and
 * lists is replaced by `key=value`, an item that matched no line is appended. Every line keeps an
 * origin, a line of the file or the command line, for the diagnostics. */
#ifndef TS_IO_TAPE_OVERRIDES_H
#define TS_IO_TAPE_OVERRIDES_H

#include <stdbool.h>
#include <stddef.h>

#include "tape_diag.h"

struct override {
    int key;
    char *item; /* "key=value", trimmed */
    size_t keylen;
    bool matched;
};

/* Split "k=v,k=v" into items; invalid items are reported and dropped. *out is malloc'ed. */
size_t tape_parse_overrides(struct load *ld, const char *s, struct override **out);
/* Apply the overrides to text; set the line origins in ld (*cmdline_line, owned by the caller).
 * The new text, or NULL (out of memory). */
char *tape_apply_overrides(struct load *ld, const char *text, struct override *ov, size_t nov,
                           unsigned char **cmdline_line);

#endif
