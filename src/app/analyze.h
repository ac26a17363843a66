/* SPDX-License-Identifier: GPL-3.0-or-later
 * analyze: the `trisurf analyze` subcommand (docs/analysis.md): the measures of every snapshot of a run,
 * their steady state and the phase label. */
#ifndef TS_APP_ANALYZE_H
#define TS_APP_ANALYZE_H

/* argv[0] is "analyze". Returns an exit code of cli.h. */
int ts_analyze_main(int argc, char **argv);

#endif
