/* SPDX-License-Identifier: GPL-3.0-or-later
 * analysis_io: `trisurf analyze` below the command line. Restores each VTU snapshot (ours or the
 * field's) into a vesicle with the tape embedded in it, computes the per-snapshot measures
 * (measures.h), writes analysis.csv and clusters.csv row by row into temporary files, then the
 * steady-state statistics of each measure (timeseries.h) and the phase label (phase.h) into
 * summary.csv and summary.json; the four files replace their old versions only once all four are
 * complete. Every column is defined in docs/analysis.md. */
#ifndef TS_IO_ANALYSIS_IO_H
#define TS_IO_ANALYSIS_IO_H

#include <stdio.h>

/* Return codes (the app maps them to exit codes). */
enum {
    TS_ANALYSIS_OK = 0,
    TS_ANALYSIS_EIO = 1,     /* a file cannot be read or written */
    TS_ANALYSIS_EDATA = 3,   /* input that cannot be analysed: no snapshots, a refused VTU, a VTU without
                              * a tape, snapshots of different vesicles, a malformed statistics.csv */
    TS_ANALYSIS_ENOMEM = 4
};

typedef struct ts_analysis ts_analysis;

/* Start an analysis writing into outdir (which must exist). The temporary files outdir/analysis.csv.tmp
 * and outdir/clusters.csv.tmp are created. Messages name the file on err. */
int ts_analysis_begin(ts_analysis **a, const char *outdir, FILE *err);

/* Add the snapshot at path (in time order). Its rows are written to the temporary files. */
int ts_analysis_add(ts_analysis *a, const char *path, FILE *err);

/* Write the summary and replace the four outputs; a line with the phase and the verdict goes to out (if
 * not NULL). Frees a whatever happens. With a failure before, call ts_analysis_abort instead: it
 * removes the temporary files and frees a. */
int ts_analysis_finish(ts_analysis *a, FILE *out, FILE *err);
void ts_analysis_abort(ts_analysis *a);

/* Check a statistics.csv: a header, then rows of as many comma-separated fields as the header, each a
 * number (a field may be empty only where the header's name is), every line ended by a newline.
 * Returns TS_ANALYSIS_OK, TS_ANALYSIS_EIO, or TS_ANALYSIS_EDATA with "FILE:LINE: error: ..." on err. */
int ts_analysis_check_statistics(const char *path, FILE *err);

#endif
