/* SPDX-License-Identifier: GPL-3.0-or-later
 * campaign: the subcommands `trisurf sweep` (a sweep spec -> one folder per run, runs.csv, a SLURM
 * array script and a GNU parallel job list; --status) and `trisurf collect` (the runs' summary.csv
 * files -> one table per run and one per point with the replicas combined). docs/cluster.md. */
#ifndef TS_APP_CAMPAIGN_H
#define TS_APP_CAMPAIGN_H

/* argv[0] is "sweep" / "collect". Return a documented exit code (cli.h). */
int ts_sweep_main(int argc, char **argv);
int ts_collect_main(int argc, char **argv);

#endif
