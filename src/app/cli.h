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
    const char *overrides;   /* -c "k=v,k=v"; several -c are joined with ',' (NULL: none) */
    char *overrides_buf;     /* owns the joined -c text */
    const char *restore_vtk; /* --restore-from-vtk FILE */
    bool force_from_tape;
    bool help, version;
} ts_cli;

/* Parse argv. *c must be zeroed before the first call. Checks that every output name in DIR differs
 * from every other (-o, -f, their .tmp/.prev files, statistics.csv, timestep_*.vtu, the lock...).
 * Returns 0, or TS_EXIT_INPUT after printing a message to err. ts_cli_free releases the -c text. */
int ts_cli_parse(int argc, char **argv, ts_cli *c, FILE *err);
void ts_cli_free(ts_cli *c);

/* Is name (a file in DIR) one the run or `trisurf analyze` writes: the PVD, the restart file, their
 * .tmp and .prev, statistics.csv, timestep_*.vtu, the lock...? */
int ts_cli_writes(const ts_cli *c, const char *name);

/* Inputs larger than these are refused before they are read (docs/cli.md). */
#define TS_TAPE_MAX_BYTES (1L << 20)
void ts_cli_usage(FILE *out);

#endif
