/* SPDX-License-Identifier: GPL-3.0-or-later
 * plot: the `trisurf plot` subcommand: PNGs of a run drawn by scripts/trisurf_plot.py (python3 and
 * matplotlib) from statistics.csv and the outputs of `trisurf analyze` (docs/analysis.md). */
#ifndef TS_APP_PLOT_H
#define TS_APP_PLOT_H

/* argv[0] is "plot". Returns an exit code of cli.h. */
int ts_plot_main(int argc, char **argv);

/* Draw the PNGs into outdir from the analysis outputs in dir and the statistics file stats (NULL: none).
 * Returns an exit code of cli.h. */
int ts_plot_run(const char *dir, const char *stats, const char *outdir);

#endif
