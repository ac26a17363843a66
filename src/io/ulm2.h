/* SPDX-License-Identifier: GPL-3.0-or-later
 * ulm2: the shape-spectrum CSV ulm2.csv, one row per recorded snapshot, written when the tape sets
 * spherical_harmonics_coefficients = L > 0 (docs/output.md "ulm2.csv"). Columns: timestep,OuterLoop,R,
 * then |u_lm|^2 for l = 0..L-1, m = 0..l (the field's order), named l<l>m<m>. The spectrum is computed
 * by the core (src/core/shmodes.h); this module only formats it. */
#ifndef TS_IO_ULM2_H
#define TS_IO_ULM2_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "shmodes.h"

/* An open spectrum file. Zero-initialise or ts_ulm2_open before use; ts_ulm2_close releases it. */
typedef struct ts_ulm2 {
    FILE *fp;
    char *path;
    int lmax; /* L - 1 */
} ts_ulm2;

/* Format the header line for degrees 0..lmax (no newline) into buf as snprintf does; returns the
 * length it needs, without the terminator. */
size_t ts_ulm2_header(int lmax, char *buf, size_t size);

/* Open path for degrees 0..lmax. append = false: create or truncate it and write the header.
 * append = true: keep the rows there (the caller has dropped the rows of iterations that will be run
 * again and any incomplete last line); the header is written if the file is new or empty, and an
 * existing header must be exactly ts_ulm2_header's (else 2: the run was started with another L).
 * Returns 0, 1 on an I/O error, 2 on a header mismatch; messages name the file on err if not NULL. */
int ts_ulm2_open(ts_ulm2 *f, const char *path, int lmax, bool append, FILE *err);

/* Append the row of snapshot `timestep` (the NNNNNN of timestep_NNNNNN.vtu) taken at outer iteration
 * outer_iteration from the spectrum s (s->lmax must be f->lmax), and flush it. 0, or 1 on an I/O error. */
int ts_ulm2_row(ts_ulm2 *f, long timestep, long outer_iteration, const ts_shmodes *s, FILE *err);

/* Close the file; returns 1 if the final close reported an error. Safe on a zeroed struct. */
int ts_ulm2_close(ts_ulm2 *f, FILE *err);

#endif
