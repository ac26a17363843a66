/* SPDX-License-Identifier: GPL-3.0-or-later
 * restore_vtu: rebuild a vesicle from a VTU snapshot, ours (docs/output.md) or one written by the
 * field's simulator (trisurf-ng layout, reference-model.md §9.2), for `trisurf --restore-from-vtk FILE`.
 * What is read, what is derived and what is refused: docs/restore-vtu.md. */
#ifndef TS_IO_RESTORE_VTU_H
#define TS_IO_RESTORE_VTU_H

#include <stdio.h>

#include "vesicle.h"

/* Return codes of ts_restore_vtu. */
enum {
    TS_RESTORE_OK = 0,
    TS_RESTORE_EIO = 1,      /* the file cannot be opened or read */
    TS_RESTORE_EREFUSED = 3, /* bad content: not XML, not a VTU, missing or inconsistent data, a state
                              * that breaks the hard constraints; the message says which element or
                              * array and why */
    TS_RESTORE_ENOMEM = 4
};

/* Distances are compared with this slack on squared lengths (bond lengths in [1, dmax], self-avoidance
 * at 1): centring rounds positions, so a state a run has produced may sit a few ulp inside a bound. */
#define TS_RESTORE_LENGTH_SLACK 1e-9

/* Rebuild v from the VTU at path. p holds the parameters to run with (the current tape, already
 * parsed): v->p is a copy of it, except that the vertex count (and nshell, if N = 5 nshell^2 + 2) and
 * the species table's counts come from the file, and, for a file without a `species` array (the
 * field's), the species table is derived from the point data (docs/restore-vtu.md). Positions,
 * topology, bonds, per-vertex properties, force directions, V0, A0 and the stretching reference area
 * come from the file; then every cache is recomputed (ts_vesicle_refresh), the mesh is validated and
 * the hard constraints are checked. On success v must be released with ts_vesicle_free; on failure v
 * is left zeroed (nothing to free). *iteration_out (if not NULL) is the `iteration` attribute of our
 * <trisurf> element, or -1 if the file has none (the field's). Errors, and notes such as the file's N
 * when it differs from p->nshell, go to err ("FILE: error: ..." / "FILE: note: ...") if it is not
 * NULL. Returns a TS_RESTORE_* code. */
int ts_restore_vtu(const char *path, const ts_params *p, ts_vesicle *v, long *iteration_out, FILE *err);

#endif
