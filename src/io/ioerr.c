/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "ioerr.h"

#include <stdarg.h>

void ts_io_report(FILE *err, const char *path, const char *fmt, ...)
{
    if (!err) return;
    va_list ap;
    va_start(ap, fmt);
    fprintf(err, "%s: error: ", path);
    vfprintf(err, fmt, ap);
    fputc('\n', err);
    va_end(ap);
}
