/* SPDX-License-Identifier: GPL-3.0-or-later
 * fsutil: file-system helpers shared by the program's commands (run, analyze, sweep). */
#ifndef TS_APP_FSUTIL_H
#define TS_APP_FSUTIL_H

/* mkdir -p: create path and its missing parents (mode 0755). Returns 0 if path is a folder afterwards,
 * -1 otherwise (errno set; ENOENT for an empty path). */
int ts_mkdir_p(const char *path);

#endif
