/* SPDX-License-Identifier: GPL-3.0-or-later
 * ioerr: the one formatter of I/O error messages shared by the writers and readers in io/. */
#ifndef TS_IO_IOERR_H
#define TS_IO_IOERR_H

#include <stdio.h>

#if defined(__GNUC__) || defined(__clang__)
#define TS_IO_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define TS_IO_PRINTF(a, b)
#endif

/* Print "path: error: <message>\n" to err; does nothing if err is NULL. */
void ts_io_report(FILE *err, const char *path, const char *fmt, ...) TS_IO_PRINTF(3, 4);

#endif
