/* SPDX-License-Identifier: GPL-3.0-or-later
 * restart: the portable, checksummed restart file of a run (docs/restart-format.md): the complete core
 * state (parameters, mesh, per-vertex properties, constraint targets, running totals, counters), the
 * generator state and what the run loop needs to continue (iteration, sweep, seed, tape, snapshots).
 * Reads and writes core state, never changes a vesicle it did not create. Prints only to the err stream
 * it is given. Caches are not stored: a read recomputes them with ts_vesicle_refresh. */
#ifndef TS_IO_RESTART_H
#define TS_IO_RESTART_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "rng.h"
#include "vesicle.h"

/* Return codes. */
enum {
    TS_RESTART_OK = 0,
    TS_RESTART_EIO = 1,    /* the file cannot be opened, read, written, synced or renamed */
    TS_RESTART_ENOMEM = 2, /* out of memory */
    TS_RESTART_REFUSED = 3 /* not a restart file, truncated, corrupt, another version, inconsistent */
};

/* The current format version (the only one this program reads). */
#define TS_RESTART_VERSION 1u

/* What the run loop needs, besides the vesicle and the generator, to continue a run identically. */
typedef struct ts_restart_meta {
    long next_iteration;  /* first outer iteration not completed */
    long next_sweep;      /* sweeps of iteration next_iteration already done (0 at an iteration boundary,
                              > 0 for a checkpoint taken inside an iteration, e.g. on a signal) */
    uint64_t sweeps_done; /* Monte Carlo sweeps done over the whole history of the run */
    long inititer;        /* inititer the snapshots are numbered with: timestep_%06ld.vtu of i - inititer */
    uint64_t seed;        /* the run's seed (resolved: never 0 from the clock) */
    char *tape_text;      /* effective tape text of the run; may be NULL on write; malloc'ed on read */
    ts_counters iteration_start; /* v->count at the start of iteration next_iteration (the statistics row
                                    of an iteration is a difference from it) */
    /* The snapshots written so far, in order, for rewriting the PVD on continuation: names relative to
     * DIR and their time steps. Owned (malloc'ed) by the struct: use ts_restart_meta_add_frame. */
    size_t nframes;
    char **frame_name;
    long *frame_step;
    char *writer; /* on read: the program version that wrote the file (malloc'ed); ignored on write */
} ts_restart_meta;

/* Free what m owns and zero it. Accepts a zeroed struct. */
void ts_restart_meta_clear(ts_restart_meta *m);

/* Append a snapshot (name is copied). 0, or -1 on out of memory (m unchanged). */
int ts_restart_meta_add_frame(ts_restart_meta *m, const char *name, long step);

/* Encode the restart file into memory: *buf (malloc'ed, free() it) of *len bytes. The bytes are a function
 * of (v, rng, meta) and the program version only. 0, or TS_RESTART_ENOMEM. */
int ts_restart_encode(const ts_vesicle *v, const ts_rng *rng, const ts_restart_meta *meta, uint8_t **buf,
                      size_t *len);

/* Write the complete state to path crash-safely: the bytes go to "<path>.tmp", which is flushed and
 * fsync'ed; then the file now at path (if any) becomes "<path>.prev" (a hard link, so path never ceases
 * to exist; a rename where links are not supported), "<path>.tmp" is renamed to path and the directory is
 * fsync'ed. At every instant path or path.prev holds a complete file. Returns TS_RESTART_OK,
 * TS_RESTART_EIO (message naming the file on err if not NULL; no .tmp left behind) or TS_RESTART_ENOMEM. */
int ts_restart_write(const char *path, const ts_vesicle *v, const ts_rng *rng, const ts_restart_meta *meta,
                     FILE *err);

/* Read the restart file at path. *v is overwritten (free a previous vesicle first) with a vesicle
 * allocated by ts_vesicle_alloc from the stored parameters, filled with the stored positions, topology,
 * properties, force directions, targets and counters, refreshed (ts_vesicle_refresh), and given back its
 * stored running totals (volume, total_area, fz_total; refused if they disagree with the recomputed ones
 * beyond rounding). rng must exist (any seed); its state is replaced by the stored one, which is refused
 * if the generator's name, state size or the host's word size and byte order differ. *meta is
 * overwritten (clear a previous one first). Returns:
 *   TS_RESTART_OK;
 *   TS_RESTART_EIO: the file cannot be opened or read (missing file);
 *   TS_RESTART_REFUSED: empty, not a trisurf restart file (a raw dump.bin of trisurf-ng is recognised),
 *     truncated, CRC mismatch, another format version, or inconsistent contents (counts, indices,
 *     non-finite values, ts_mesh_validate, parameters);
 *   TS_RESTART_ENOMEM.
 * Every failure prints one message naming the file, and why, on err (if not NULL); *v and *meta are then
 * zeroed and rng is untouched: never a partial load. */
int ts_restart_read(const char *path, ts_vesicle *v, ts_rng *rng, ts_restart_meta *meta, FILE *err);

/* The same, from len bytes at buf; name is used in messages. Allocates at most a small multiple of len
 * (plus the fixed-size caches of the vesicle), whatever the bytes. */
int ts_restart_read_mem(const void *buf, size_t len, const char *name, ts_vesicle *v, ts_rng *rng,
                        ts_restart_meta *meta, FILE *err);

#endif
