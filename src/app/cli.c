/* SPDX-License-Identifier: GPL-3.0-or-later */
#define _GNU_SOURCE
#include "cli.h"

#include <getopt.h>
#include <stdlib.h>
#include <string.h>

void ts_cli_usage(FILE *out)
{
    fputs("Usage: trisurf [--tape FILE] [-d DIR] [-o PVD] [-f DUMP] [-c key=value,...]\n"
          "               [--force-from-tape] [--restore-from-vtk FILE] [--version] [--help]\n"
          "       trisurf analyze|plot ... (measures, steady state, phase; PNGs: trisurf analyze --help)\n"
          "       trisurf sweep SPEC | sweep --status SPEC|DIR | collect SWEEPDIR (sweeps on SLURM or\n"
          "               GNU parallel; docs/cluster.md)\n"
          "\n"
          "Monte Carlo simulation of a triangulated vesicle with curved membrane proteins (CMC).\n"
          "Reads the tape (libconfuse key = value; see docs/tape.md) and writes into DIR:\n"
          "timestep_NNNNNN.vtu snapshots, the PVD collection, statistics.csv and the restart file\n"
          "(and ulm2.csv, the shape spectrum, if the tape sets spherical_harmonics_coefficients).\n"
          "\n"
          "  -t, --tape FILE           tape file (default: tape, relative to the working directory)\n"
          "  -d, --directory DIR       output folder, created if absent (default: .)\n"
          "  -o, --output-file NAME    PVD collection name inside DIR (default: output.pvd)\n"
          "  -f, --dump-filename NAME  restart file name inside DIR (default: dump.bin)\n"
          "  -c, --tape-options LIST   override tape values: \"key=value,key=value\" (same checks;\n"
          "                            several -c add up, the last value of a key wins)\n"
          "      --force-from-tape     start afresh from the tape; old outputs in DIR are moved\n"
          "                            into DIR/previous-N/ first\n"
          "  -r, --restore-from-vtk F  rebuild the state from a VTU snapshot, then run the tape\n"
          "                            (if DIR holds a restart file, that run continues instead)\n"

          "  -v, --version             print the version and exit\n"
          "  -h, --help                print this help and exit\n"          "\n"
          "The tape (at most 1 MiB) and the snapshot (at most 1 GiB) may be pipes. Output names\n"
          "must differ from each other and from statistics.csv, timestep_*.vtu, .lock, ...\n"
          "(docs/cli.md); an empty tape is refused.\n"
          "\n"
          "Exit codes:\n"
          "  0   success (also: the run in DIR had already completed)\n"
          "  1   a file could not be read or written\n"
          "  2   bad input: tape, -c override or command line (nothing is written)\n"
          "  3   DIR holds output or a restart file that cannot be used (see the message)\n"
          "  4   another trisurf is running in DIR\n"
          "  5   stopped by SIGTERM/SIGINT/SIGUSR1 after writing the restart file\n"
          "  70  internal error or out of memory\n",
          out);
}

/* A second -c adds its items to the first (items of the same key: the last wins, as within one -c). */
static int append_overrides(ts_cli *c, const char *more)
{
    size_t a = c->overrides_buf ? strlen(c->overrides_buf) : 0, b = strlen(more);
    char *s = realloc(c->overrides_buf, a + b + 2);
    if (!s) return -1;
    if (a) s[a++] = ',';
    memcpy(s + a, more, b + 1);
    c->overrides_buf = s;
    c->overrides = s;
    return 0;
}

void ts_cli_free(ts_cli *c)
{
    free(c->overrides_buf);
    c->overrides_buf = NULL;
    c->overrides = NULL;
}

/* Names of the files trisurf and `trisurf analyze` write in DIR besides the PVD and the restart file,
 * each also with ".tmp" (atomic writes). */
static const char *const fixed_outputs[][2] = {
    {"statistics.csv", "the statistics"}, {".lock", "the lock of the folder"}, {"ulm2.csv", "the shape-mode spectrum"},
    {"analysis.csv", "trisurf analyze"}, {"clusters.csv", "trisurf analyze"}, {"summary.csv", "trisurf analyze"},
    {"summary.json", "trisurf analyze"}, {NULL, NULL}};

static int has_suffix(const char *s, size_t n, const char *suf)
{
    size_t k = strlen(suf);
    return n >= k && memcmp(s + n - k, suf, k) == 0;
}

/* What a name written in DIR is reserved for, or NULL: a snapshot (timestep_*.vtu), a folder
 * previous-N, or one of fixed_outputs (each also with ".tmp"). */
static const char *reserved_as(const char *name)
{
    size_t n = strlen(name);
    if (strncmp(name, "timestep_", 9) == 0 && (has_suffix(name, n, ".vtu") || has_suffix(name, n, ".vtu.tmp")))
        return "the snapshots timestep_*.vtu";
    if (strncmp(name, "previous-", 9) == 0) return "the folders previous-N of --force-from-tape";
    for (int i = 0; fixed_outputs[i][0]; i++) {
        size_t k = strlen(fixed_outputs[i][0]);
        if (strncmp(name, fixed_outputs[i][0], k) == 0 && (name[k] == 0 || strcmp(name + k, ".tmp") == 0))
            return fixed_outputs[i][1];
    }
    return NULL;
}

int ts_cli_writes(const ts_cli *c, const char *name)
{
    size_t n = strlen(c->pvd), d = strlen(c->dump);
    if (strncmp(name, c->pvd, n) == 0 && (name[n] == 0 || strcmp(name + n, ".tmp") == 0)) return 1;
    if (strncmp(name, c->dump, d) == 0 &&
        (name[d] == 0 || strcmp(name + d, ".tmp") == 0 || strcmp(name + d, ".prev") == 0))
        return 1;
    const char *r = reserved_as(name);
    return r && strncmp(name, "previous-", 9) != 0;
}

/* Every name the run writes in DIR must differ from every other: -o (and -o.tmp), -f (and -f.tmp,
 * -f.prev) and the fixed outputs. */
static int check_output_names(const ts_cli *c, FILE *err)
{
    const struct { const char *opt, *name; } given[2] = {{"-o", c->pvd}, {"-f", c->dump}};
    for (int i = 0; i < 2; i++) {
        const char *nm = given[i].name;
        if (!*nm) {
            fprintf(err, "trisurf: error: %s needs a file name, got an empty one\n", given[i].opt);
            return TS_EXIT_INPUT;
        }
        if (strchr(nm, '/') || strcmp(nm, ".") == 0 || strcmp(nm, "..") == 0) {
            fprintf(err, "trisurf: error: %s takes a file name inside DIR, not a path ('%s')\n", given[i].opt, nm);
            return TS_EXIT_INPUT;
        }
        if (strlen(nm) > 200) {
            fprintf(err, "trisurf: error: %s name is longer than 200 characters\n", given[i].opt);
            return TS_EXIT_INPUT;
        }
    }
    /* the names each option makes */
    char names[2][3][256];
    int count[2] = {2, 3};
    for (int i = 0; i < 2; i++) {
        snprintf(names[i][0], sizeof names[i][0], "%s", given[i].name);
        snprintf(names[i][1], sizeof names[i][1], "%s.tmp", given[i].name);
        snprintf(names[i][2], sizeof names[i][2], "%s.prev", given[i].name);
    }
    for (int i = 0; i < 2; i++) {
        for (int k = 0; k < count[i]; k++) {
            const char *r = reserved_as(names[i][k]);
            if (r) {
                fprintf(err,
                        "trisurf: error: %s '%s' would write '%s', a name trisurf uses for %s; choose another name\n",
                        given[i].opt, given[i].name, names[i][k], r);
                return TS_EXIT_INPUT;
            }
        }
    }
    for (int k = 0; k < count[0]; k++)
        for (int j = 0; j < count[1]; j++)
            if (strcmp(names[0][k], names[1][j]) == 0) {
                fprintf(err,
                        "trisurf: error: -o '%s' and -f '%s' would both write '%s'; the PVD collection and the "
                        "restart file need different names\n",
                        c->pvd, c->dump, names[0][k]);
                return TS_EXIT_INPUT;
            }
    return 0;
}

int ts_cli_parse(int argc, char **argv, ts_cli *c, FILE *err)
{
    ts_cli_free(c);
    memset(c, 0, sizeof *c);
    c->tape = "tape";
    c->dir = ".";
    c->pvd = "output.pvd";
    c->dump = "dump.bin";
    enum { OPT_FORCE = 1000 };
    static const struct option opts[] = {
        {"tape", required_argument, NULL, 't'},
        {"directory", required_argument, NULL, 'd'},
        {"output-file", required_argument, NULL, 'o'},
        {"dump-filename", required_argument, NULL, 'f'},
        {"tape-options", required_argument, NULL, 'c'},
        {"restore-from-vtk", required_argument, NULL, 'r'},
        {"force-from-tape", no_argument, NULL, OPT_FORCE},
        {"version", no_argument, NULL, 'v'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    opterr = 0;
    optind = 1;
    int ch;
    while ((ch = getopt_long(argc, argv, ":t:d:o:f:c:r:vh", opts, NULL)) != -1) {
        switch (ch) {
        case 't': c->tape = optarg; break;
        case 'd': c->dir = optarg; break;
        case 'o': c->pvd = optarg; break;
        case 'f': c->dump = optarg; break;
        case 'c':
            if (append_overrides(c, optarg) != 0) {
                fputs("trisurf: error: out of memory\n", err);
                return TS_EXIT_INTERNAL;
            }
            break;
        case 'r': c->restore_vtk = optarg; break;
        case OPT_FORCE: c->force_from_tape = true; break;
        case 'v': c->version = true; break;
        case 'h': c->help = true; break;
        case ':':
            fprintf(err, "trisurf: error: option '%s' needs a value\n", argv[optind - 1]);
            fputs("Try 'trisurf --help'.\n", err);
            return TS_EXIT_INPUT;
        default:
            fprintf(err, "trisurf: error: unknown option '%s'\n", argv[optind - 1]);
            fputs("Try 'trisurf --help'.\n", err);
            return TS_EXIT_INPUT;
        }
    }
    if (optind < argc) {
        fprintf(err, "trisurf: error: unexpected argument '%s'\n", argv[optind]);
        fputs("Try 'trisurf --help'.\n", err);
        return TS_EXIT_INPUT;
    }
    if (!*c->dir) {
        fputs("trisurf: error: -d needs a folder name, got an empty one (use -d . for the working directory)\n", err);
        return TS_EXIT_INPUT;
    }
    if (!*c->tape) {
        fputs("trisurf: error: --tape needs a file name, got an empty one\n", err);
        return TS_EXIT_INPUT;
    }
    if (c->restore_vtk && !*c->restore_vtk) {
        fputs("trisurf: error: --restore-from-vtk needs a file name, got an empty one\n", err);
        return TS_EXIT_INPUT;
    }
    return check_output_names(c, err);
}
