/* SPDX-License-Identifier: GPL-3.0-or-later
 * campaign_spec: the sweep spec file (docs/cluster.md) and its expansion into runs; the sweep
 * folder's run index (runs.csv); small file helpers shared by `sweep`, `sweep --status` and
 * `collect`. Internal to src/app. */
#ifndef TS_APP_CAMPAIGN_SPEC_H
#define TS_APP_CAMPAIGN_SPEC_H

#include <stdint.h>
#include <stdio.h>

/* One `vary` (one key) or `link` (several keys) line: ntuples tuples of nkeys values. */
typedef struct ts_axis {
    int line;
    int nkeys, ntuples;
    char **keys;   /* nkeys */
    char **values; /* ntuples * nkeys, tuple-major */
} ts_axis;

typedef struct ts_spec {
    char *path;        /* the spec file as given */
    char *base;        /* the base tape, resolved against the spec's folder */
    char *output;      /* the sweep folder, resolved against the spec's folder */
    int base_line;
    uint64_t seed;     /* base seed: `seed`, else the base tape's random_seed */
    int seed_given;
    int seed_swept;    /* random_seed is a key of a vary/link line: seeds are not derived */
    int replicas;
    int naxes;
    ts_axis *axes;
    /* schedulers */
    char *job_name;
    char *slurm_time;  /* --time, or NULL */
    int slurm_limit;   /* the % of --array; 0: none */
    int slurm_signal;  /* seconds before the walltime for --signal=B:TERM@ */
    int slurm_pack;    /* runs per array task */
    int nslurm_options;
    char **slurm_options; /* extra #SBATCH lines */
    int parallel_jobs; /* -j of GNU parallel; 0: one per core */
} ts_spec;

/* A run of the expanded spec. */
typedef struct ts_run {
    int index;        /* row of runs.csv (stable: new runs are appended) */
    int replica;
    uint64_t seed;
    char **values;    /* nkeys, pointers into the axes (or into runs.csv rows) */
    char *folder;     /* name under runs/ */
} ts_run;

/* Parse the spec file; every error as "path:line: error: ..." to err. 0, or a cli.h exit code. */
int ts_spec_parse(const char *path, ts_spec *s, FILE *err);
void ts_spec_clear(ts_spec *s);

/* All keys of the spec (the axes' keys in spec order); *nkeys set. Pointers into s. */
char **ts_spec_keys(const ts_spec *s, int *nkeys);

/* The documented seed of a run: FNV-1a 64 of "<base seed>:<replica>:k1=v1,k2=v2,..." (keys in
 * spec order), folded to 47 bits, never 0. */
uint64_t ts_run_seed(uint64_t base_seed, int replica, int nkeys, char *const *keys, char *const *values);

/* The run's folder name: "NNNN_k1=v1_k2=v2_rR", characters outside [A-Za-z0-9.+=-] as '_'. */
char *ts_run_folder(int index, int nkeys, char *const *keys, char *const *values, int replica);

/* runs.csv */
typedef struct ts_index {
    int nkeys;
    char **keys;
    int nruns;
    ts_run *runs; /* values owned */
} ts_index;
/* 0 (also when the file does not exist: an empty index; *exists = 0), or an exit code. */
int ts_index_read(const char *path, ts_index *x, int *exists, FILE *err);
void ts_index_clear(ts_index *x);

/* The state of a run folder, from the folder alone (docs/cluster.md); detail gets a note. */
enum { TS_ST_DONE, TS_ST_RUNNING, TS_ST_WAITING, TS_ST_FAILED };
extern const char *const ts_state_name[4];
int ts_run_state(const char *dir, char *detail, size_t n);

/* Helpers */
char *ts_path_join(const char *a, const char *b);
char *ts_read_text(const char *path, size_t *len); /* NULL if unreadable */
/* Write path atomically (path.tmp + rename) unless it already holds exactly text. *changed set. */
int ts_write_if_changed(const char *path, const char *text, int mode, int *changed, FILE *err);
/* Split a CSV line in place on ',' (no quoting: the files written here have none). */
int ts_csv_split(char *line, char **fields, int max);

#endif
