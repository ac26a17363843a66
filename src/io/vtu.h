/* SPDX-License-Identifier: GPL-3.0-or-later
 * vtu: snapshots of a vesicle as VTK XML UnstructuredGrid files (docs/output.md), and a reader for the
 * DataArrays and extra elements of such files (ours: zlib-compressed base64; the field's: ASCII).
 * Also the atomic-replace helper shared by the writers in io/. Reads core state, never changes it. */
#ifndef TS_IO_VTU_H
#define TS_IO_VTU_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "vesicle.h"

/* Return codes of the functions below. */
enum {
    TS_VTU_OK = 0,
    TS_VTU_EIO = 1,       /* cannot open, read, write, sync or rename a file; or not well-formed XML */
    TS_VTU_ENOTFOUND = 2, /* the file has no such array, element or attribute */
    TS_VTU_EFORMAT = 3,   /* present but undecodable: bad base64/zlib, size mismatch, unsupported type */
    TS_VTU_ENOMEM = 4
};

/* Write the snapshot of v to path, atomically (path.tmp, fflush, fsync, rename). tape_text (may be NULL)
 * is embedded XML-escaped in <tape>; seed and iteration go into <trisurf>. The file is a function of
 * (v, tape_text, seed, iteration) and the program version only (and sweeps, for ts_vtu_write_at):
 * writing the same state twice gives the same bytes. Besides the state's arrays, the file holds
 * cluster_id (ts_clusters), the species names as FieldData, Scalars="species", Normals="normal", the
 * triangles wound outward (<trisurf winding="outward">), and leaves out the arrays of terms the tape
 * switches off (docs/output.md). Non-finite reals are written as 0. Returns TS_VTU_OK, TS_VTU_EIO (message naming the file
 * on err, if err is not NULL; no .tmp is left behind) or TS_VTU_ENOMEM. */
int ts_vtu_write(const char *path, const ts_vesicle *v, const char *tape_text, uint64_t seed,
                 long iteration, FILE *err);

/* The same, for a snapshot of a run that has done `sweeps` Monte Carlo sweeps in all (inititer
 * iterations and earlier segments of a continued run included): its FieldData then holds TimeValue
 * and sweeps = sweeps, which ParaView takes as the file's time. ts_vtu_write is this with sweeps = -1,
 * "unknown": no TimeValue and no sweeps. */
int ts_vtu_write_at(const char *path, const ts_vesicle *v, const char *tape_text, uint64_t seed,
                    long iteration, long sweeps, FILE *err);

/* Read the DataArray called name (first in document order; the name "Points" also finds the array of
 * the <Points> element, whatever it is called) from the VTU at path. On success *out is a malloc'ed
 * array of (*n) * (*ncomp) doubles, tuple by tuple: *n is the number of tuples, *ncomp the number of
 * components. Handles format="ascii" and format="binary" (UInt32 or UInt64 headers, with or without
 * vtkZLibDataCompressor, either byte order); not format="appended". A String array (type="String",
 * e.g. species_names) comes back as its bytes, each string followed by a 0, one byte per value.
 * Messages go to err if not NULL. */
int ts_vtu_read_array(const char *path, const char *name, double **out, size_t *n, int *ncomp,
                      FILE *err);

/* The text of the <tape> element, entities decoded; *text is malloc'ed and NUL-terminated. */
int ts_vtu_read_tape(const char *path, char **text, FILE *err);

/* A parsed VTU file, for reading many arrays without parsing the file again each time. */
typedef struct ts_vtu_reader ts_vtu_reader;

/* A VTU larger than this is refused by the reader (and by trisurf before it reads it). */
#define TS_VTU_MAX_BYTES (1L << 30)

/* Read and parse path. On success *r must be released with ts_vtu_close. */
int ts_vtu_open(ts_vtu_reader **r, const char *path, FILE *err);
/* The same; *io_error (if not NULL) tells a file that cannot be opened or read (a folder, a device,
 * larger than TS_VTU_MAX_BYTES) from one that is read but not accepted. The file is read once, so a
 * pipe works. */
int ts_vtu_open_ex(ts_vtu_reader **r, const char *path, bool *io_error, FILE *err);
void ts_vtu_close(ts_vtu_reader *r);

/* As ts_vtu_read_array, on an open file. */
int ts_vtu_array(const ts_vtu_reader *r, const char *name, double **out, size_t *n, int *ncomp,
                 FILE *err);

/* Text content of the first element called element (e.g. "tape", "constant_volume"); malloc'ed. */
int ts_vtu_text(const ts_vtu_reader *r, const char *element, char **text, FILE *err);

/* Value of attribute attr of the first element called element (e.g. "trisurf", "seed"); malloc'ed. */
int ts_vtu_attribute(const ts_vtu_reader *r, const char *element, const char *attr, char **value,
                     FILE *err);

/* Every element called element, in document order (e.g. the field's <vtxn idx="i"> rows): calls
 * fn(ctx, value, text) with value the element's attribute attr (NULL if attr is NULL or the element has
 * no such attribute) and text its text content (entities decoded). Stops at the first non-zero return of
 * fn and returns that value; otherwise returns TS_VTU_OK, also when there is no such element. *count (if
 * not NULL) is the number of calls made. TS_VTU_ENOMEM (message on err) if the text cannot be copied. */
typedef int (*ts_vtu_element_fn)(void *ctx, const char *value, const char *text);
int ts_vtu_each_element(const ts_vtu_reader *r, const char *element, const char *attr,
                        ts_vtu_element_fn fn, void *ctx, size_t *count, FILE *err);

/* Atomic replacement of a file: write to "<path>.tmp", then ts_atomic_commit flushes, fsyncs, closes
 * and renames it over path. On any failure the temporary file is removed. */
typedef struct ts_atomic_file {
    FILE *fp;
    char *path;
    char *tmp;
} ts_atomic_file;

int ts_atomic_open(ts_atomic_file *f, const char *path, FILE *err);
/* Checks ferror(fp) too, so the writes themselves need not be checked one by one. */
int ts_atomic_commit(ts_atomic_file *f, FILE *err);
void ts_atomic_abort(ts_atomic_file *f);

/* Write s[0..len) to fp escaped for XML character data (or, with attribute, for a "..." attribute
 * value): & < > (and ") as entities, CR as &#13;, other C0 control characters (not valid in XML 1.0)
 * as U+FFFD, and bytes that are not valid UTF-8 as the Latin-1 character of the same value. */
void ts_xml_write_escaped(FILE *fp, const char *s, size_t len, bool attribute);

#endif
