/* SPDX-License-Identifier: GPL-3.0-or-later
 * cli: command-line options of trisurf and the documented exit codes. */
#ifndef TS_APP_CLI_H
#define TS_APP_CLI_H

#include <stdbool.h>
#include <stdio.h>

/* Exit codes (also in --help and docs/cli.md). */
enum {
    TS_EXIT_OK = 0,
    TS_EXIT_IO = 1,          /* a file could not be read or written */
    TS_EXIT_INPUT = 2,       /* bad tape, bad override or bad command line */
    TS_EXIT_STATE = 3,       /* the output folder holds a run that cannot be continued or overwritten */
    TS_EXIT_LOCKED = 4,      /* another trisurf is running in the same folder */
    TS_EXIT_INTERRUPTED = 5, /* stopped by a signal after writing its restart file */
    TS_EXIT_INTERNAL = 70    /* out of memory or an internal error */
};

typedef struct ts_cli {
    const char *tape;        /* --tape FILE (default "tape", relative to the working directory) */
    const char *dir;         /* -d DIR (default ".") */
    const char *pvd;         /* -o NAME (default "output.pvd", inside DIR) */
    const char *dump;        /* -f NAME (default "dump.bin", inside DIR) */
    const char *overrides;   /* -c "k=v,k=v" */
    const char *restore_vtk; /* --restore-from-vtk FILE */
    bool force_from_tape;
    bool help, version;
} ts_cli;

/* Parse argv. Returns 0, or TS_EXIT_INPUT after printing a message to err. */
int ts_cli_parse(int argc, char **argv, ts_cli *c, FILE *err);
void ts_cli_usage(FILE *out);

#endif
