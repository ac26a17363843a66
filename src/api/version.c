/* SPDX-License-Identifier: GPL-3.0-or-later
 * version: the library's version and ABI numbers, and the status messages. */
#include <trisurf/trisurf.h>

#include "ts_version.h"

/* The header's version is the project's (the root CMakeLists.txt reads it from trisurf.h). */
_Static_assert(TRISURF_VERSION_NUMBER == TS_VERSION_NUMBER, "trisurf.h and the build disagree on the version");

int ts_version_number(void) { return TRISURF_VERSION_NUMBER; }

const char *ts_version_string(void) { return TS_VERSION " (" TS_GIT_REVISION ")"; }

int ts_abi_version(void) { return TRISURF_ABI_VERSION; }

const char *ts_strerror(ts_status status)
{
    switch (status) {
    case TS_OK: return "ok";
    case TS_ERR_IO: return "I/O error";
    case TS_ERR_INPUT: return "bad input";
    case TS_ERR_FORMAT: return "file refused";
    case TS_ERR_NOMEM: return "out of memory";
    case TS_ERR_ARGUMENT: return "bad argument";
    case TS_ERR_INTERNAL: return "internal error";
    }
    return "unknown status";
}
