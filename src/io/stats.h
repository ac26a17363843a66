/* SPDX-License-Identifier: GPL-3.0-or-later
 * stats: the statistics CSV, one row per recorded outer iteration (docs/output.md lists the columns).
 * Reads core state (energies from the caches, gyration eigenvalues, move counters), never changes it. */
#ifndef TS_IO_STATS_H
#define TS_IO_STATS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "measures.h"
#include "vesicle.h"

/* An open statistics file. Zero-initialise or ts_stats_open before use; ts_stats_close releases it. */
typedef struct ts_stats {
    FILE *fp;
    char *path;
    int nspecies;   /* species of the header (its S_<a>_<b> columns), from the parameters at open */
    void *ws;       /* workspace of ts_measures_compute, allocated at the first row */
    size_t ws_size;
} ts_stats;

/* What the row needs besides the vesicle. */
typedef struct ts_stats_extra {
    /* v->count as it was at the start of the iteration: the rates, the counts and W_active of the row are
     * differences from it (zeroed: since the counters were last zero). */
    ts_counters start;
    /* Wall-clock seconds the iteration took (column wall_seconds). */
    double wall_seconds;
} ts_stats_extra;

/* Open path for the species of p (the header's S_<a>_<b> columns; p may be NULL: none). Rows must
 * then be written for vesicles with these species. append = false: create or truncate it and write the header. append = true: keep the rows
 * already there (write the header if the file is new or empty; drop an incomplete last line left by a
 * crash); refused (2) if the existing header is not exactly ts_stats_header's. Returns 0, 1 on an I/O
 * error, 2 on a header mismatch; messages name the file on err if not NULL. */
int ts_stats_open(ts_stats *s, const char *path, const ts_params *p, bool append, FILE *err);

/* Format the header line (column names, comma-separated, no newline) for the species of p (NULL: no
 * species-pair columns) into buf as snprintf does; returns the length it needs, without the
 * terminator. */
size_t ts_stats_header(const ts_params *p, char *buf, size_t size);

/* The columns of the paper's measures (ts_measures, src/core/measures.h), the tail of the statistics
 * header, for other tables with the same measures (trisurf analyze): the names, each preceded by a
 * comma, into buf as snprintf does (returns the length it needs). The pair columns S_<a>_<b> are those
 * of CMC species 1 <= a < b < p->nspecies, named after the species (p NULL: none). */
size_t ts_stats_measures_header(const ts_params *p, char *buf, size_t size);

/* The values of those columns for m, in the same order, each preceded by a comma (nspecies: that of
 * the header's p). */
void ts_stats_measures_put(FILE *fp, int nspecies, const ts_measures *m);

/* Append one row and flush it. outer_iteration is the outer loop index i (column OuterLoop);
 * epoch_seconds the Unix time to print (column Epoch); x may be NULL (counts since zero, wall_seconds
 * 0). Returns 0, or 1 on an I/O error. */
int ts_stats_row(ts_stats *s, const ts_vesicle *v, long outer_iteration, long epoch_seconds,
                 const ts_stats_extra *x, FILE *err);

/* Close the file; returns 1 if the final close reported an error. Safe on a zeroed struct. */
int ts_stats_close(ts_stats *s, FILE *err);

#endif
