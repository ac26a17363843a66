/* SPDX-License-Identifier: GPL-3.0-or-later
 * pvd: the ParaView collection file that lists the VTU snapshots of a run with their time steps. */
#ifndef TS_IO_PVD_H
#define TS_IO_PVD_H

#include <stdio.h>

/* Write path (atomically: path.tmp, fflush, fsync, rename) as a VTK "Collection" listing files[0..n)
 * in the given order with timestep timesteps[i]. File names are written as given (XML-escaped), so
 * they should be relative to the directory of path. Returns 0, or 1 on an I/O error (message naming
 * the file on err if not NULL). */
int ts_pvd_write(const char *path, const char *const *files, const long *timesteps, int n, FILE *err);

#endif
