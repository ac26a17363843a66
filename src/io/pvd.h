/* SPDX-License-Identifier: GPL-3.0-or-later
 * pvd: the ParaView collection file that lists the VTU snapshots of a run with their time steps. */
#ifndef TS_IO_PVD_H
#define TS_IO_PVD_H

#include <stddef.h>
#include <stdio.h>

/* Write path (atomically: path.tmp, fflush, fsync, rename) as a VTK "Collection" listing files[0..n)
 * in the given order with timestep timesteps[i]. File names are written as given (XML-escaped), so
 * they should be relative to the directory of path. Returns 0, or 1 on an I/O error (message naming
 * the file on err if not NULL). */
int ts_pvd_write(const char *path, const char *const *files, const long *timesteps, int n, FILE *err);

/* The run's frames carry the number of sweeps done as their time (docs/output.md). Restart files of
 * versions before that (61a84eb and earlier) stored the snapshot number k of timestep_<k>.vtu instead.
 * A frame whose time equals the k of its name is such a one (a time in sweeps is at least k + 1, as
 * every iteration does at least one sweep); its time becomes (k + inititer + 1) * mcsweeps, the sweeps
 * done at it if mcsweeps did not change between segments. Returns the number of frames changed. */
size_t ts_pvd_legacy_times(char *const *names, long *times, size_t n, long inititer, long mcsweeps);

#endif
