/* SPDX-License-Identifier: GPL-3.0-or-later */
#define _GNU_SOURCE
#include "cli.h"

#include <getopt.h>
#include <string.h>

void ts_cli_usage(FILE *out)
{
    fputs("Usage: trisurf [--tape FILE] [-d DIR] [-o PVD] [-f DUMP] [-c key=value,...]\n"
          "               [--force-from-tape] [--restore-from-vtk FILE] [--version] [--help]\n"
          "       trisurf analyze|plot ... (measures, steady state, phase; PNGs: trisurf analyze --help)\n"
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
          "  -c, --tape-options LIST   override tape values: \"key=value,key=value\" (same checks)\n"
          "      --force-from-tape     start afresh from the tape; old outputs in DIR are moved\n"
          "                            into DIR/previous-N/ first\n"
          "  -r, --restore-from-vtk F  rebuild the state from a VTU snapshot, then run the tape\n"
          "  -v, --version             print the version and exit\n"
          "  -h, --help                print this help and exit\n"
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

int ts_cli_parse(int argc, char **argv, ts_cli *c, FILE *err)
{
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
        case 'c': c->overrides = optarg; break;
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
    if (strchr(c->pvd, '/') || strchr(c->dump, '/')) {
        fputs("trisurf: error: -o and -f take a file name inside DIR, not a path\n", err);
        return TS_EXIT_INPUT;
    }
    return 0;
}
