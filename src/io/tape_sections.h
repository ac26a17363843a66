/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_sections: what the `species` and `convert` sections (and the binding keys) become once the
 * keys are stored: the species table (from the sections, or from the legacy keys), the binding mode
 * and the binding table between species, and the mid-run conversions. */
#ifndef TS_IO_TAPE_SECTIONS_H
#define TS_IO_TAPE_SECTIONS_H

#include <stdbool.h>

#include "tape_scan.h"

/* p->species[] from the species sections (or from the legacy keys if there is none); the lines of
 * the sections in sp_line[] (0 for the legacy species). */
void tape_build_species(struct load *ld, const struct scan_result *sr, const bool *ok, ts_params *p,
                        int sp_line[TS_MAX_SPECIES]);
/* bond_model / binding, and binding_table. */
void tape_build_binding(struct load *ld, const struct scan_result *sr, const bool *ok,
                        ts_params *p);
/* convert sections -> p->conversion[]. */
void tape_build_conversions(struct load *ld, const struct scan_result *sr, const bool *ok,
                            ts_params *p);

#endif
