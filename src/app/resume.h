/* SPDX-License-Identifier: GPL-3.0-or-later
 * resume: what may change between the segments of a run (docs/restart.md), and the bookkeeping of
 * the output folder on continuation (statistics rows of iterations that will be run again). */
#ifndef TS_APP_RESUME_H
#define TS_APP_RESUME_H

#include <stdio.h>

#include "params.h"

/* Compare the parameters of the stored run (old) with the current tape (new_p). Keys that may not
 * change are reported on err, one line each, naming the key and both values; returns the number of
 * such keys (0 = the tape may continue this run). Allowed changes are listed in docs/restart.md. */
int ts_resume_check(const ts_params *old_p, const ts_params *new_p, const char *tape_name, FILE *err);

/* Keep only the header and the rows of statistics.csv whose OuterLoop column is < next_iteration
 * (rows of iterations that will be run again are dropped). Atomic. 0 ok, 1 I/O error. */
int ts_resume_trim_statistics(const char *path, long next_iteration, FILE *err);

#endif
