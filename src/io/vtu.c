/* SPDX-License-Identifier: GPL-3.0-or-later
 * VTU writer and reader. Binary arrays follow the VTK XML "binary" inline layout with
 * vtkZLibDataCompressor and header_type="UInt64": a header of UInt64 words
 * [number of blocks, uncompressed block size, uncompressed size of the last block (0 = full),
 * compressed size of each block], base64-encoded on its own, followed by the base64 of the
 * concatenated zlib streams of the blocks. All binary data is little-endian, whatever the host. */
#define _POSIX_C_SOURCE 200809L

#include "vtu.h"
#include "ioerr.h"

#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#define ZLIB_CONST
#include <zlib.h>

#include "b64.h"
#include "clusters.h"
#include "ts_version.h"

/* Uncompressed block size (VTK's default) and zlib level: level 1 costs a third of level 6's time on
 * mesh data for a file a few per cent larger. An array whose first VTU_SAMPLE bytes do not shrink
 * below VTU_STORE_RATIO at that level (positions, normals, curvatures: mantissas are noise) is written
 * in stored (level 0) zlib blocks: that halves the time of a snapshot for ~3 % more bytes. */
#define VTU_BLOCK_SIZE 32768u
#define VTU_ZLIB_LEVEL 1
#define VTU_SAMPLE 4096u
#define VTU_STORE_RATIO 0.9

#define TS_PRINTF TS_IO_PRINTF

#define report ts_io_report

static char *copy_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *c = malloc(n);
    if (c) memcpy(c, s, n);
    return c;
}

/* ---------------------------------------------------------------------------------------------
 * Atomic files */

int ts_atomic_open(ts_atomic_file *f, const char *path, FILE *err)
{
    memset(f, 0, sizeof *f);
    size_t n = strlen(path);
    f->path = copy_string(path);
    f->tmp = malloc(n + 5);
    if (!f->path || !f->tmp) {
        report(err, path, "out of memory");
        ts_atomic_abort(f);
        return TS_VTU_ENOMEM;
    }
    memcpy(f->tmp, path, n);
    memcpy(f->tmp + n, ".tmp", 5);
    f->fp = fopen(f->tmp, "wb");
    if (!f->fp) {
        int e = errno;
        report(err, path, "cannot create temporary file '%s': %s", f->tmp, strerror(e));
        ts_atomic_abort(f);
        return TS_VTU_EIO;
    }
    return TS_VTU_OK;
}

void ts_atomic_abort(ts_atomic_file *f)
{
    if (f->fp) {
        fclose(f->fp);
        f->fp = NULL;
        if (f->tmp) remove(f->tmp);
    }
    free(f->path);
    free(f->tmp);
    f->path = f->tmp = NULL;
}

int ts_atomic_commit(ts_atomic_file *f, FILE *err)
{
    const char *what = NULL;
    int e = 0;
    if (ferror(f->fp)) {
        what = "write error";
        e = errno;
    } else if (fflush(f->fp) != 0) {
        what = "write error";
        e = errno;
    } else if (fsync(fileno(f->fp)) != 0) {
        what = "cannot sync";
        e = errno;
    }
    if (!what) {
        int rc = fclose(f->fp);
        f->fp = NULL;
        if (rc != 0) {
            what = "cannot close";
            e = errno;
            remove(f->tmp);
        } else if (rename(f->tmp, f->path) != 0) {
            what = "cannot rename the temporary file over it";
            e = errno;
            remove(f->tmp);
        }
    }
    if (what) {
        report(err, f->path, "cannot write: %s: %s", what, e ? strerror(e) : "unknown error");
        ts_atomic_abort(f);
        return TS_VTU_EIO;
    }
    ts_atomic_abort(f); /* frees the names; fp is already closed */
    return TS_VTU_OK;
}

/* ---------------------------------------------------------------------------------------------
 * XML escaping */

/* Length of the valid UTF-8 sequence (other than U+FFFE, U+FFFF) starting at s, or 0. */
static size_t utf8_length(const unsigned char *s, size_t avail)
{
    unsigned char c = s[0];
    size_t n;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) n = 2;
    else if (c >= 0xE0 && c <= 0xEF) n = 3;
    else if (c >= 0xF0 && c <= 0xF4) n = 4;
    else return 0;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F; /* no surrogates */
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
    if (avail < n) return 0;
    if (s[1] < lo || s[1] > hi) return 0;
    for (size_t k = 2; k < n; k++)
        if (s[k] < 0x80 || s[k] > 0xBF) return 0;
    if (n == 3 && c == 0xEF && s[1] == 0xBF && (s[2] == 0xBE || s[2] == 0xBF)) return 0;
    return n;
}

void ts_xml_write_escaped(FILE *fp, const char *s, size_t len, bool attribute)
{
    const unsigned char *u = (const unsigned char *)s;
    size_t run = 0; /* start of the pending run of bytes to copy */
    size_t i = 0;
    while (i < len) {
        unsigned char c = u[i];
        const char *rep = NULL;
        char buf[16];
        size_t step = 1;
        if (c == '&') rep = "&amp;";
        else if (c == '<') rep = "&lt;";
        else if (c == '>') rep = "&gt;";
        else if (c == '"' && attribute) rep = "&quot;";
        else if (c == '\r') rep = "&#13;";
        else if ((c == '\n' || c == '\t') && attribute) rep = c == '\n' ? "&#10;" : "&#9;";
        else if (c < 0x20 && c != '\n' && c != '\t') rep = "&#xFFFD;";
        else if (c >= 0x80) {
            step = utf8_length(u + i, len - i);
            if (step == 0) {
                snprintf(buf, sizeof buf, "&#%u;", (unsigned)c);
                rep = buf;
                step = 1;
            }
        }
        if (rep) {
            if (i > run) fwrite(u + run, 1, i - run, fp);
            fputs(rep, fp);
            i += step;
            run = i;
        } else {
            i += step;
        }
    }
    if (len > run) fwrite(u + run, 1, len - run, fp);
}

/* ---------------------------------------------------------------------------------------------
 * Writer
 *
 * Each array is produced block by block from a source description straight from the vesicle (no copy
 * of the state), deflated into one buffer, then base64-encoded in chunks to the file. The buffers are
 * allocated once per file at their final size: on a virtual machine first-touch page faults on
 * freshly mapped memory cost as much as the compression itself. */

typedef enum {
    SRC_F64,         /* Float64 from a double array (NULL: zeros) */
    SRC_REC,         /* Float64 from one field of the vertex records v->vr (NULL: zeros) */
    SRC_MEAN_CURV,   /* Float64 curv / (2 area) */
    SRC_CELL_BOND,   /* Float64 per cell: ebind for the lines, 0 for the triangles */
    SRC_CELL_TRI,    /* Float64 per cell: 0 for the lines, estretch for the triangles */
    SRC_INDEX,       /* Int64 0, 1, 2, ... */
    SRC_CONN,        /* Int64 bond ends, then triangle corners */
    SRC_OFFSETS,     /* Int64 2, 4, ..., 2 nb, 2 nb + 3, ... */
    SRC_CELL_TYPES,  /* UInt8 VTK_LINE (3) for the bonds, VTK_TRIANGLE (5) for the triangles */
    SRC_I32,         /* Int32 from an int32_t array */
    SRC_U8,          /* Int32 from a uint8_t array (NULL: zeros) */
    SRC_RING,        /* Int32 rings, vertex after vertex, in cyclic order */
    SRC_STAR         /* Int32 triangle stars, aligned with the rings */
} src_kind;

typedef struct vtu_src {
    src_kind kind;
    const void *data;
    size_t count;          /* number of values (tuples times components) */
    int ncomp;             /* components per tuple */
    const ts_vesicle *v;
    size_t cur_i, cur_j;   /* cursor of SRC_RING / SRC_STAR (blocks are filled in order) */
} vtu_src;

static size_t src_size(src_kind k)
{
    switch (k) {
    case SRC_CELL_TYPES:
        return 1;
    case SRC_I32:
    case SRC_U8:
    case SRC_RING:
    case SRC_STAR:
        return 4;
    default:
        return 8;
    }
}

static const char *src_type(src_kind k)
{
    switch (k) {
    case SRC_CELL_TYPES:
        return "UInt8";
    case SRC_I32:
    case SRC_U8:
    case SRC_RING:
    case SRC_STAR:
        return "Int32";
    case SRC_INDEX:
    case SRC_CONN:
    case SRC_OFFSETS:
        return "Int64";
    default:
        return "Float64";
    }
}

static void st_u64(uint8_t *p, uint64_t x)
{
    for (int k = 0; k < 8; k++) p[k] = (uint8_t)(x >> (8 * k));
}

static void st_u32(uint8_t *p, uint32_t x)
{
    for (int k = 0; k < 4; k++) p[k] = (uint8_t)(x >> (8 * k));
}

static void st_f64(uint8_t *p, double d)
{
    uint64_t u;
    if (!isfinite(d)) d = 0.0;
    memcpy(&u, &d, sizeof u);
    st_u64(p, u);
}

/* Little-endian bytes of values [first, first + n) of s into out. */
static void src_fill(vtu_src *s, size_t first, size_t n, uint8_t *out)
{
    const ts_vesicle *v = s->v;
    const ts_mesh *m = &v->m;
    const size_t nb = (size_t)m->nb;
    switch (s->kind) {
    case SRC_F64: {
        const double *d = s->data;
        for (size_t i = 0; i < n; i++) st_f64(out + 8 * i, d ? d[first + i] : 0.0);
        break;
    }
    case SRC_REC: { /* data: the field in record 0; value k is component k % ncomp of record k / ncomp */
        const double *d = s->data;
        const size_t rec = TS_VREC_STRIDE, nc = (size_t)s->ncomp;
        for (size_t i = 0; i < n; i++) {
            const size_t k = first + i;
            st_f64(out + 8 * i, d ? d[(k / nc) * rec + k % nc] : 0.0);
        }
        break;
    }
    case SRC_MEAN_CURV:
        for (size_t i = 0; i < n; i++) {
            size_t k = first + i;
            double a = v->vr ? v->vr[k].area : 0.0;
            st_f64(out + 8 * i, a != 0.0 ? v->vr[k].curv / (2.0 * a) : 0.0);
        }
        break;
    case SRC_CELL_BOND:
        for (size_t i = 0; i < n; i++) {
            size_t c = first + i;
            st_f64(out + 8 * i, (c < nb && v->ebind) ? v->ebind[c] : 0.0);
        }
        break;
    case SRC_CELL_TRI:
        for (size_t i = 0; i < n; i++) {
            size_t c = first + i;
            st_f64(out + 8 * i, (c >= nb && v->estretch) ? v->estretch[c - nb] : 0.0);
        }
        break;
    case SRC_INDEX:
        for (size_t i = 0; i < n; i++) st_u64(out + 8 * i, (uint64_t)(first + i));
        break;
    case SRC_CONN:
        for (size_t i = 0; i < n; i++) {
            size_t k = first + i;
            /* triangles (a, b, c) of the inward mesh are written (a, c, b): outward in the file */
            static const int corner[3] = {0, 2, 1};
            int32_t x = k < 2 * nb ? m->bond[k / 2][k % 2] : m->tri[(k - 2 * nb) / 3][corner[(k - 2 * nb) % 3]];
            st_u64(out + 8 * i, (uint64_t)(int64_t)x);
        }
        break;
    case SRC_OFFSETS:
        for (size_t i = 0; i < n; i++) {
            size_t c = first + i;
            st_u64(out + 8 * i, c < nb ? 2 * (c + 1) : 2 * nb + 3 * (c - nb + 1));
        }
        break;
    case SRC_CELL_TYPES:
        for (size_t i = 0; i < n; i++) out[i] = first + i < nb ? 3 : 5;
        break;
    case SRC_I32: {
        const int32_t *d = s->data;
        for (size_t i = 0; i < n; i++) st_u32(out + 4 * i, (uint32_t)d[first + i]);
        break;
    }
    case SRC_U8: {
        const uint8_t *d = s->data;
        for (size_t i = 0; i < n; i++) st_u32(out + 4 * i, d ? d[first + i] : 0u);
        break;
    }
    case SRC_RING:
    case SRC_STAR:
        for (size_t i = 0; i < n; i++) {
            while (s->cur_j >= (size_t)m->nn[s->cur_i]) {
                s->cur_i++;
                s->cur_j = 0;
            }
            const int32_t *row = s->kind == SRC_RING ? m->ring[s->cur_i] : m->star[s->cur_i];
            st_u32(out + 4 * i, (uint32_t)row[s->cur_j++]);
        }
        break;
    }
}

typedef struct vtu_out {
    FILE *fp;
    uint8_t *raw;  /* one uncompressed block */
    uint8_t *comp; /* header and compressed blocks of one array */
    size_t comp_cap;
    char *text;    /* base64 of one chunk */
    z_stream zs;   /* reset per block (compress2 would allocate and free ~270 KB per block) */
    bool zs_ready;
    bool oom;
} vtu_out;

#define VTU_B64_CHUNK (3u * 16384u)

static bool reserve(void **buf, size_t *cap, size_t need)
{
    if (need <= *cap) return true;
    size_t c = *cap ? *cap : 4096;
    while (c < need) c = c > SIZE_MAX / 2 ? need : 2 * c;
    void *p = realloc(*buf, c);
    if (!p) return false;
    *buf = p;
    *cap = c;
    return true;
}

/* Deflate len bytes at in into one complete zlib stream at out (room for compressBound(len)).
 * Returns its size, or 0 (and o->oom) on failure. */
static size_t deflate_block(vtu_out *o, const uint8_t *in, size_t len, uint8_t *out)
{
    if (!o->zs_ready) {
        memset(&o->zs, 0, sizeof o->zs);
        if (deflateInit(&o->zs, VTU_ZLIB_LEVEL) != Z_OK) {
            o->oom = true;
            return 0;
        }
        o->zs_ready = true;
    } else if (deflateReset(&o->zs) != Z_OK) {
        o->oom = true;
        return 0;
    }
    o->zs.next_in = in;
    o->zs.avail_in = (uInt)len;
    o->zs.next_out = out;
    o->zs.avail_out = (uInt)compressBound((uLong)len);
    if (deflate(&o->zs, Z_FINISH) != Z_STREAM_END) {
        o->oom = true; /* cannot happen with a compressBound-sized output */
        return 0;
    }
    return (size_t)o->zs.total_out;
}

/* A zlib stream of stored (uncompressed) deflate blocks (RFC 1950/1951): what VTK inflates just as
 * well, made without zlib's 256 KB compressor state. Room needed: len + 6 + 5 per 65535 bytes. */
static size_t store_block(const uint8_t *in, size_t len, uint8_t *out)
{
    size_t o = 0;
    out[o++] = 0x78; /* CM 8, 32 KB window */
    out[o++] = 0x01; /* no dictionary, fastest; (0x78 * 256 + 0x01) % 31 == 0 */
    size_t i = 0;
    do {
        size_t n = len - i > 65535 ? 65535 : len - i;
        out[o++] = i + n == len ? 1 : 0; /* BFINAL, BTYPE 00 */
        out[o++] = (uint8_t)n;
        out[o++] = (uint8_t)(n >> 8);
        out[o++] = (uint8_t)~n;
        out[o++] = (uint8_t)(~n >> 8);
        memcpy(out + o, in + i, n);
        o += n;
        i += n;
    } while (i < len);
    uLong ad = adler32(adler32(0L, Z_NULL, 0), in, (uInt)len);
    for (int k = 3; k >= 0; k--) out[o++] = (uint8_t)(ad >> (8 * k));
    return o;
}

/* Base64 of n bytes to the file, in chunks. */
static void write_b64(vtu_out *o, const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i += VTU_B64_CHUNK) {
        size_t len = n - i < VTU_B64_CHUNK ? n - i : VTU_B64_CHUNK;
        fwrite(o->text, 1, ts_b64_encode(p + i, len, o->text), o->fp);
    }
}

/* One complete DataArray element from s. */
static void put_array(vtu_out *o, const char *name, int ncomp, vtu_src *s)
{
    if (o->oom) return;
    const size_t esize = src_size(s->kind), nbytes = s->count * esize;
    const size_t nblocks = nbytes / VTU_BLOCK_SIZE + (nbytes % VTU_BLOCK_SIZE ? 1 : 0);
    const size_t hbytes = 8 * (3 + nblocks);
    const size_t bound = hbytes + nblocks * (size_t)compressBound(VTU_BLOCK_SIZE);
    if (!reserve((void **)&o->comp, &o->comp_cap, bound)) {
        o->oom = true;
        return;
    }
    st_u64(o->comp, nblocks);
    st_u64(o->comp + 8, VTU_BLOCK_SIZE);
    st_u64(o->comp + 16, nbytes % VTU_BLOCK_SIZE);
    bool store = false;
    size_t csize = 0;
    for (size_t b = 0; b < nblocks; b++) {
        size_t off = b * VTU_BLOCK_SIZE;
        size_t len = nbytes - off < VTU_BLOCK_SIZE ? nbytes - off : VTU_BLOCK_SIZE;
        src_fill(s, off / esize, len / esize, o->raw);
        uint8_t *out = o->comp + hbytes + csize;
        if (b == 0 && len >= VTU_SAMPLE) {
            /* Trial on a sample: compress or store this array. */
            size_t t = deflate_block(o, o->raw, VTU_SAMPLE, out);
            if (o->oom) return;
            store = (double)t >= VTU_STORE_RATIO * VTU_SAMPLE;
        }
        /* Each block is a complete zlib stream of its own, as VTK inflates them one by one. */
        size_t dlen = store ? store_block(o->raw, len, out) : deflate_block(o, o->raw, len, out);
        if (o->oom) return;
        st_u64(o->comp + 24 + 8 * b, dlen);
        csize += dlen;
    }
    fprintf(o->fp, "<DataArray type=\"%s\" Name=\"%s\"", src_type(s->kind), name);
    if (ncomp != 1) fprintf(o->fp, " NumberOfComponents=\"%d\"", ncomp);
    fputs(" format=\"binary\">", o->fp);
    write_b64(o, o->comp, hbytes); /* the header is encoded on its own */
    write_b64(o, o->comp + hbytes, csize);
    fputs("</DataArray>\n", o->fp);
}

static void put(vtu_out *o, const ts_vesicle *v, const char *name, int ncomp, src_kind kind,
                const void *data, size_t count)
{
    vtu_src s = {.kind = kind, .data = data, .count = count, .ncomp = ncomp, .v = v};
    put_array(o, name, ncomp, &s);
}

/* A field of the vertex records, for SRC_REC: its address in record 0. */
static const void *rec_field(const ts_vesicle *v, size_t offset)
{
    return v->vr ? (const char *)v->vr + offset : NULL;
}

static void write_real_element(FILE *fp, const char *tag, double x)
{
    if (!isfinite(x)) x = 0.0;
    fprintf(fp, "<%s>%.17e</%s>\n", tag, x, tag);
}

/* Which optional arrays a snapshot of v carries (docs/output.md, "Arrays a run does not use"): an array
 * whose term the tape switches off would hold a constant that means nothing (adhesion_strength 1000
 * with adhesion off), so it is left out. Decided from the tape's parameters and species table only,
 * never from the current values, so every snapshot of a run has the same arrays. */
typedef struct vtu_arrays {
    bool adhesion; /* adhesion_strength, adhesion_energy */
    bool force;    /* direct_force, force */
    bool gauss;    /* second_curvature, second_bending_modulus */
    bool stretch;  /* stretching_energy */
} vtu_arrays;

static vtu_arrays arrays_of(const ts_vesicle *v)
{
    const ts_params *p = &v->p;
    vtu_arrays a = {.adhesion = p->adhesion_on,
                    .gauss = p->curvature_model == 1 || p->curvature_model == 2,
                    .stretch = p->stretch_on};
    for (int s = 0; s < p->nspecies && s < TS_MAX_SPECIES; s++) a.force |= p->species[s].f != 0.0;
    /* a state whose vertices carry a force the table does not know (edited, restored) still shows it */
    for (int32_t i = 0; !a.force && v->f && i < v->m.nv; i++) a.force = v->f[i] != 0.0;
    return a;
}

/* A one-tuple FieldData array in ASCII. */
static void field_value(FILE *fp, const char *type, const char *name, const char *fmt, double x)
{
    fprintf(fp, "<DataArray type=\"%s\" Name=\"%s\" NumberOfTuples=\"1\" format=\"ascii\">", type, name);
    fprintf(fp, fmt, x);
    fputs("</DataArray>\n", fp);
}

static void write_vesicle(vtu_out *o, const ts_vesicle *v, const char *tape_text, uint64_t seed,
                          long iteration, long sweeps, const int32_t *cluster)
{
    FILE *fp = o->fp;
    const ts_mesh *m = &v->m;
    const size_t nv = (size_t)m->nv, nb = (size_t)m->nb, nt = (size_t)m->nt;
    const vtu_arrays want = arrays_of(v);
    size_t nring = 0;
    for (size_t i = 0; i < nv; i++) nring += (size_t)m->nn[i];

    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
          "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
          "header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n",
          fp);
    fputs("<tape>", fp);
    if (tape_text) ts_xml_write_escaped(fp, tape_text, strlen(tape_text), false);
    fputs("</tape>\n", fp);

    fprintf(fp, "<trisurf nvtx=\"%zu\" nbond=\"%zu\" ntria=\"%zu\" seed=\"%" PRIu64
                "\" iteration=\"%ld\" winding=\"outward\" version=\"",
            nv, nb, nt, seed, iteration);
    const char *version = TS_VERSION " " TS_GIT_REVISION;
    ts_xml_write_escaped(fp, version, strlen(version), true);
    fputs("\">\n", fp);
    write_real_element(fp, "constant_volume", v->V0);
    write_real_element(fp, "constant_area", v->A0);
    write_real_element(fp, "stretch_a0", v->stretch_a0);
    put(o, v, "ring_size", 1, SRC_I32, m->nn, nv);
    put(o, v, "ring", 1, SRC_RING, NULL, nring);
    put(o, v, "triangle_star", 1, SRC_STAR, NULL, nring);
    fputs("</trisurf>\n", fp);

    fputs("<UnstructuredGrid>\n<FieldData>\n", fp);
    if (sweeps >= 0) {
        field_value(fp, "Float64", "TimeValue", "%.17g", (double)sweeps);
        field_value(fp, "Int64", "sweeps", "%.0f", (double)sweeps);
    }
    field_value(fp, "Int64", "iteration", "%.0f", (double)iteration);
    /* species names: a String array, one tuple per species, each written as its byte values and a 0 */
    const int ns = v->p.nspecies < TS_MAX_SPECIES ? v->p.nspecies : TS_MAX_SPECIES;
    fprintf(fp, "<DataArray type=\"String\" Name=\"species_names\" NumberOfTuples=\"%d\" format=\"ascii\">", ns);
    for (int k = 0; k < ns; k++) {
        const char *name = v->p.species[k].name;
        size_t len = strnlen(name, sizeof v->p.species[k].name);
        for (size_t q = 0; q < len; q++) fprintf(fp, "%u ", (unsigned)(unsigned char)name[q]);
        fputs(k + 1 < ns ? "0 " : "0", fp);
    }
    fputs("</DataArray>\n</FieldData>\n", fp);

    fprintf(fp, "<Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n", nv, nb + nt);
    fprintf(fp, "<PointData Scalars=\"species\" Normals=\"normal\"%s>\n", want.force ? " Vectors=\"force\"" : "");
    put(o, v, "vertices_idx", 1, SRC_INDEX, NULL, nv);
    put(o, v, "type", 1, SRC_U8, v->type, nv);
    put(o, v, "spontaneous_curvature", 1, SRC_REC, rec_field(v, offsetof(ts_vrec, c0)), nv);
    put(o, v, "bonding_strength", 1, SRC_F64, v->w, nv);
    if (want.force) put(o, v, "direct_force", 1, SRC_F64, v->f, nv);
    if (want.adhesion) put(o, v, "adhesion_strength", 1, SRC_F64, v->adw, nv);
    put(o, v, "curvature", 1, SRC_REC, rec_field(v, offsetof(ts_vrec, curv)), nv);
    if (want.gauss) put(o, v, "second_curvature", 1, SRC_F64, v->gauss, nv);
    put(o, v, "bending_modulus", 1, SRC_REC, rec_field(v, offsetof(ts_vrec, kappa)), nv);
    if (want.gauss) put(o, v, "second_bending_modulus", 1, SRC_F64, v->kappa2, nv);
    put(o, v, "bending_energy", 1, SRC_REC, rec_field(v, offsetof(ts_vrec, ebend)), nv);
    put(o, v, "normal", 3, SRC_REC, rec_field(v, offsetof(ts_vrec, normal)), 3 * nv);
    if (want.force) put(o, v, "force", 3, SRC_F64, v->fdir ? &v->fdir[0][0] : NULL, 3 * nv);
    put(o, v, "species", 1, SRC_U8, v->species, nv);
    put(o, v, "vertex_area", 1, SRC_REC, rec_field(v, offsetof(ts_vrec, area)), nv);
    put(o, v, "mean_curvature", 1, SRC_MEAN_CURV, NULL, nv);
    if (want.adhesion) put(o, v, "adhesion_energy", 1, SRC_F64, v->eadh, nv);
    put(o, v, "cluster_id", 1, SRC_I32, cluster, nv);
    fputs("</PointData>\n<CellData Scalars=\"bonding_energy\">\n", fp);
    put(o, v, "bonding_energy", 1, SRC_CELL_BOND, NULL, nb + nt);
    if (want.stretch) put(o, v, "stretching_energy", 1, SRC_CELL_TRI, NULL, nb + nt);
    fputs("</CellData>\n<Points>\n", fp);
    put(o, v, "Koordinate tock", 3, SRC_F64, &m->x[0][0], 3 * nv);
    fputs("</Points>\n<Cells>\n", fp);
    put(o, v, "connectivity", 1, SRC_CONN, NULL, 2 * nb + 3 * nt);
    put(o, v, "offsets", 1, SRC_OFFSETS, NULL, nb + nt);
    put(o, v, "types", 1, SRC_CELL_TYPES, NULL, nb + nt);
    fputs("</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n", fp);
}

int ts_vtu_write_at(const char *path, const ts_vesicle *v, const char *tape_text, uint64_t seed,
                    long iteration, long sweeps, FILE *err)
{
    /* the largest array is the connectivity */
    size_t maxbytes = 8 * (2 * (size_t)v->m.nb + 3 * (size_t)v->m.nt);
    if (24 * (size_t)v->m.nv > maxbytes) maxbytes = 24 * (size_t)v->m.nv;
    size_t nblocks = maxbytes / VTU_BLOCK_SIZE + 1;
    vtu_out o = {0};
    o.comp_cap = 8 * (3 + nblocks) + nblocks * (size_t)compressBound(VTU_BLOCK_SIZE);
    o.raw = malloc(VTU_BLOCK_SIZE);
    o.comp = malloc(o.comp_cap);
    o.text = malloc(ts_b64_encoded_size(VTU_B64_CHUNK));
    int32_t *cluster = malloc(sizeof(int32_t) * (size_t)ts_clusters_workspace_len(v->m.nv));
    int rc = TS_VTU_ENOMEM;
    ts_atomic_file f;
    if (o.raw && o.comp && o.text && cluster) {
        ts_cluster_stats cs;
        ts_clusters(&v->m, v->species, cluster, &cs); /* cluster[0..nv): cluster index, -1 bare */
        rc = ts_atomic_open(&f, path, err);
        if (rc == TS_VTU_OK) {
            o.fp = f.fp;
            write_vesicle(&o, v, tape_text, seed, iteration, sweeps, cluster);
            if (o.oom) {
                ts_atomic_abort(&f);
                rc = TS_VTU_ENOMEM;
            } else {
                rc = ts_atomic_commit(&f, err);
            }
        }
    } else {
        o.oom = true;
    }
    if (o.oom) report(err, path, "out of memory");
    if (o.zs_ready) deflateEnd(&o.zs);
    free(o.raw);
    free(o.comp);
    free(o.text);
    free(cluster);
    return rc;
}

int ts_vtu_write(const char *path, const ts_vesicle *v, const char *tape_text, uint64_t seed,
                 long iteration, FILE *err)
{
    return ts_vtu_write_at(path, v, tape_text, seed, iteration, -1, err);
}

/* ---------------------------------------------------------------------------------------------
 * Reader */

struct ts_vtu_reader {
    xmlDocPtr doc;
    char *path;
    size_t header_bytes; /* 4 (UInt32) or 8 (UInt64) */
    bool big_endian;
    int compressor;      /* 0 none, 1 zlib, -1 unsupported */
    uint8_t *appended;   /* the bytes after '_' of <AppendedData> (raw, or base64 text), or NULL */
    size_t appended_len;
    bool appended_base64;
};

static bool attr_equals(xmlNodePtr node, const char *name, const char *value)
{
    xmlChar *a = xmlGetProp(node, (const xmlChar *)name);
    bool eq = a && strcmp((const char *)a, value) == 0;
    xmlFree(a);
    return eq;
}

static bool is_element(xmlNodePtr node, const char *name)
{
    return node->type == XML_ELEMENT_NODE && strcmp((const char *)node->name, name) == 0;
}

/* First element in document order below (and including) node called name, and, if attr is not NULL,
 * with attribute attr equal to value. */
static xmlNodePtr find_element(xmlNodePtr node, const char *name, const char *attr,
                               const char *value)
{
    for (; node; node = node->next) {
        if (is_element(node, name) && (!attr || attr_equals(node, attr, value))) return node;
        if (node->type == XML_ELEMENT_NODE) {
            xmlNodePtr hit = find_element(node->children, name, attr, value);
            if (hit) return hit;
        }
    }
    return NULL;
}

int ts_vtu_open(ts_vtu_reader **out, const char *path, FILE *err)
{
    return ts_vtu_open_ex(out, path, NULL, err);
}

static const char *find_bytes(const char *hay, size_t n, const char *needle)
{
    size_t k = strlen(needle);
    for (size_t i = 0; i + k <= n; i++)
        if (hay[i] == needle[0] && memcmp(hay + i, needle, k) == 0) return hay + i;
    return NULL;
}

/* If buf holds <AppendedData ...> _DATA </AppendedData>, move DATA (the bytes after the '_' up to the
 * last closing tag, trailing blanks of base64 text dropped) into *data and close the gap in buf. 0, or
 * -1 out of memory. A file without it, or with a malformed one, is left for the parser to judge. */
static int cut_appended(char *buf, size_t *len, uint8_t **data, size_t *n, bool *base64)
{
    *data = NULL;
    *n = 0;
    const char *tag = find_bytes(buf, *len, "<AppendedData");
    if (!tag) return 0;
    const char *gt = memchr(tag, '>', (size_t)(buf + *len - tag));
    if (!gt) return 0;
    const char *us = memchr(gt, '_', (size_t)(buf + *len - gt));
    const char *end = NULL;
    for (const char *q = find_bytes(gt, (size_t)(buf + *len - gt), "</AppendedData>"); q;
         q = find_bytes(q + 1, (size_t)(buf + *len - q - 1), "</AppendedData>"))
        end = q; /* the last one: raw bytes may contain the text */
    if (!us || !end || us > end) return 0;
    for (const char *q = gt + 1; q < us; q++)
        if (!strchr(" \t\r\n", *q)) return 0; /* text other than blanks before '_' */
    *base64 = find_bytes(tag, (size_t)(gt - tag), "encoding=\"base64\"") != NULL;
    const char *d0 = us + 1;
    size_t dn = (size_t)(end - d0);
    *data = malloc(dn ? dn : 1);
    if (!*data) return -1;
    memcpy(*data, d0, dn);
    *n = dn;
    if (*base64)
        while (*n > 0 && strchr(" \t\r\n", (*data)[*n - 1])) (*n)--;
    size_t tail = (size_t)(buf + *len - end);
    memmove((char *)d0, end, tail);
    *len = (size_t)(d0 - buf) + tail;
    return 0;
}

/* The text of a DataArray: its direct text children only (VTK writes <InformationKey> elements with
 * <Value> texts inside a DataArray: they are not data). xmlFree the result; NULL out of memory. */
static xmlChar *array_text(xmlNodePtr node)
{
    size_t n = 0;
    for (xmlNodePtr c = node->children; c; c = c->next)
        if ((c->type == XML_TEXT_NODE || c->type == XML_CDATA_SECTION_NODE) && c->content)
            n += strlen((const char *)c->content);
    xmlChar *s = xmlMalloc(n + 1);
    if (!s) return NULL;
    size_t k = 0;
    for (xmlNodePtr c = node->children; c; c = c->next)
        if ((c->type == XML_TEXT_NODE || c->type == XML_CDATA_SECTION_NODE) && c->content) {
            size_t m = strlen((const char *)c->content);
            memcpy(s + k, c->content, m);
            k += m;
        }
    s[k] = 0;
    return s;
}

/* Does the document declare a DTD or entities? VTK never writes one; entity expansion (nested
 * entities: a few kB that expand to gigabytes) is refused outright. */
static bool has_dtd(xmlDocPtr doc)
{
    if (doc->intSubset || doc->extSubset) return true;
    for (xmlNodePtr n = doc->children; n; n = n->next)
        if (n->type == XML_DTD_NODE || n->type == XML_ENTITY_DECL) return true;
    return false;
}

int ts_vtu_open_ex(ts_vtu_reader **out, const char *path, bool *io_error, FILE *err)
{
    *out = NULL;
    if (io_error) *io_error = false;
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        int e = errno;
        report(err, path, "cannot open: %s", strerror(e));
        if (io_error) *io_error = true;
        return TS_VTU_EIO;
    }
    struct stat st;
    if (fstat(fileno(fp), &st) == 0 && (S_ISDIR(st.st_mode) || S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode))) {
        fclose(fp);
        report(err, path, "not a regular file or a pipe (a folder or a device)");
        if (io_error) *io_error = true;
        return TS_VTU_EIO;
    }
    /* read once, to the end or the size limit: a pipe works */
    char *buf = NULL;
    size_t len = 0, cap = 0;
    for (;;) {
        if (!reserve((void **)&buf, &cap, len + 65536)) {
            fclose(fp);
            free(buf);
            report(err, path, "out of memory");
            return TS_VTU_ENOMEM;
        }
        size_t got = fread(buf + len, 1, cap - len, fp);
        len += got;
        if (got == 0 || len > (size_t)TS_VTU_MAX_BYTES) break;
    }
    bool bad = ferror(fp) != 0;
    int e = errno;
    fclose(fp);
    if (bad || len > (size_t)TS_VTU_MAX_BYTES) {
        free(buf);
        if (bad) report(err, path, "cannot read: %s", strerror(e));
        else report(err, path, "larger than the limit of %ld bytes", (long)TS_VTU_MAX_BYTES);
        if (io_error) *io_error = true;
        return TS_VTU_EIO;
    }
    /* VTK's appended data (<AppendedData encoding="raw|base64"> _bytes </AppendedData>, the default of
     * its writers and of ParaView's Save Data) is cut out before parsing: raw bytes are not XML */
    uint8_t *appended = NULL;
    size_t appended_len = 0;
    bool appended_base64 = false;
    if (cut_appended(buf, &len, &appended, &appended_len, &appended_base64) != 0) {
        free(buf);
        report(err, path, "out of memory");
        return TS_VTU_ENOMEM;
    }
    xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
    if (!ctxt) {
        free(buf);
        free(appended);
        report(err, path, "out of memory");
        return TS_VTU_ENOMEM;
    }
    /* no XML_PARSE_NOENT (entities are not substituted), no XML_PARSE_HUGE (libxml2's limits on text
     * nodes and nesting stay on), no DTD loading, no network */
    xmlDocPtr doc = xmlCtxtReadMemory(ctxt, buf, (int)len, path, NULL,
                                      XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
    free(buf);
    if (!doc) free(appended);
    if (!doc) {
        xmlErrorPtr xe = xmlCtxtGetLastError(ctxt);
        if (xe && xe->message)
            report(err, path, "not a well-formed XML file (line %d): %.*s", xe->line,
                   (int)strcspn(xe->message, "\n"), xe->message);
        else
            report(err, path, "not a well-formed XML file");
        xmlFreeParserCtxt(ctxt);
        return TS_VTU_EIO;
    }
    if (has_dtd(doc)) {
        report(err, path, "the file has a DOCTYPE declaration (a DTD or entities): not a VTK file; refused");
        free(appended);
        xmlFreeDoc(doc);
        xmlFreeParserCtxt(ctxt);
        return TS_VTU_EFORMAT;
    }
    xmlFreeParserCtxt(ctxt);
    xmlNodePtr root = xmlDocGetRootElement(doc);
    if (!root || !is_element(root, "VTKFile")) {
        report(err, path, "not a VTK XML file (no VTKFile root element)");
        free(appended);
        xmlFreeDoc(doc);
        return TS_VTU_EFORMAT;
    }
    ts_vtu_reader *r = calloc(1, sizeof *r);
    if (!r || !(r->path = copy_string(path))) {
        free(r);
        free(appended);
        xmlFreeDoc(doc);
        report(err, path, "out of memory");
        return TS_VTU_ENOMEM;
    }
    r->doc = doc;
    r->appended = appended;
    r->appended_len = appended_len;
    r->appended_base64 = appended_base64;
    r->header_bytes = attr_equals(root, "header_type", "UInt64") ? 8 : 4;
    r->big_endian = attr_equals(root, "byte_order", "BigEndian");
    xmlChar *comp = xmlGetProp(root, (const xmlChar *)"compressor");
    if (!comp || !*comp) r->compressor = 0;
    else if (strcmp((const char *)comp, "vtkZLibDataCompressor") == 0) r->compressor = 1;
    else r->compressor = -1;
    xmlFree(comp);
    *out = r;
    return TS_VTU_OK;
}

void ts_vtu_close(ts_vtu_reader *r)
{
    if (!r) return;
    xmlFreeDoc(r->doc);
    free(r->path);
    free(r->appended);
    free(r);
}

typedef enum { KIND_INT, KIND_UINT, KIND_FLOAT } value_kind;

static bool parse_type(const char *t, value_kind *kind, size_t *size)
{
    static const struct {
        const char *name;
        value_kind kind;
        size_t size;
    } types[] = {{"Int8", KIND_INT, 1},    {"UInt8", KIND_UINT, 1},    {"Int16", KIND_INT, 2},
                 {"UInt16", KIND_UINT, 2}, {"Int32", KIND_INT, 4},     {"UInt32", KIND_UINT, 4},
                 {"Int64", KIND_INT, 8},   {"UInt64", KIND_UINT, 8},   {"Float32", KIND_FLOAT, 4},
                 {"Float64", KIND_FLOAT, 8},
                 {"String", KIND_UINT, 1}}; /* the bytes of the strings, each ended by a 0 */
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++) {
        if (strcmp(t, types[i].name) == 0) {
            *kind = types[i].kind;
            *size = types[i].size;
            return true;
        }
    }
    return false;
}

static uint64_t load_uint(const uint8_t *p, size_t size, bool big)
{
    uint64_t x = 0;
    for (size_t k = 0; k < size; k++) x |= (uint64_t)p[big ? size - 1 - k : k] << (8 * k);
    return x;
}

static double load_value(const uint8_t *p, value_kind kind, size_t size, bool big)
{
    uint64_t u = load_uint(p, size, big);
    switch (kind) {
    case KIND_UINT:
        return (double)u;
    case KIND_INT:
        if (size < 8 && (u >> (8 * size - 1))) u |= ~UINT64_C(0) << (8 * size); /* sign-extend */
        return (double)(int64_t)u;
    case KIND_FLOAT:
        if (size == 4) {
            uint32_t w = (uint32_t)u;
            float f;
            memcpy(&f, &w, sizeof f);
            return f;
        } else {
            double d;
            memcpy(&d, &u, sizeof d);
            return d;
        }
    }
    return 0.0;
}

/* ASCII values of text into a malloc'ed array. */
static int decode_ascii(const char *text, double **out, size_t *count)
{
    size_t n = 0, cap = 0;
    double *vals = NULL;
    const char *s = text;
    for (;;) {
        while (*s == ' ' || *s == '\n' || *s == '\t' || *s == '\r') s++;
        if (!*s) break;
        char *end;
        double x = strtod(s, &end);
        if (end == s || (*end && !strchr(" \n\t\r", *end))) {
            free(vals);
            return TS_VTU_EFORMAT;
        }
        if (!reserve((void **)&vals, &cap, (n + 1) * sizeof *vals)) {
            free(vals);
            return TS_VTU_ENOMEM;
        }
        vals[n++] = x;
        s = end;
    }
    *out = vals;
    *count = n;
    return TS_VTU_OK;
}

/* Binary (base64, maybe zlib) values of text into a malloc'ed byte array. */
static int decode_blocks(const ts_vtu_reader *r, uint8_t *bytes, size_t nb, uint8_t **out, size_t *nbytes,
                         const char **why);

static int decode_binary(const ts_vtu_reader *r, const char *text, uint8_t **out, size_t *nbytes,
                         const char **why)
{
    size_t len = strlen(text);
    uint8_t *bytes = malloc(3 * (len / 4) + 3);
    if (!bytes) return TS_VTU_ENOMEM;
    size_t nb = ts_b64_decode(text, len, bytes);
    if (nb == (size_t)-1) {
        free(bytes);
        *why = "invalid base64 data";
        return TS_VTU_EFORMAT;
    }
    return decode_blocks(r, bytes, nb, out, nbytes, why);
}

/* An appended array at byte offset off of the appended data: its header and data from there (raw, or
 * base64 decoded from there to the end; the bytes past the array are ignored). */
static int decode_appended(const ts_vtu_reader *r, const char *offset, uint8_t **out, size_t *nbytes,
                           const char **why)
{
    char *end;
    errno = 0;
    unsigned long long off = offset ? strtoull(offset, &end, 10) : 0;
    if (!r->appended) {
        *why = "format=\"appended\" but no <AppendedData> with '_' marker";
        return TS_VTU_EFORMAT;
    }
    if (!offset || end == offset || *end || errno || offset[0] == '-' || off >= r->appended_len) {
        *why = "missing or invalid offset into the appended data";
        return TS_VTU_EFORMAT;
    }
    size_t avail = r->appended_len - (size_t)off;
    uint8_t *bytes;
    size_t nb;
    if (r->appended_base64) {
        bytes = malloc(3 * (avail / 4) + 3);
        if (!bytes) return TS_VTU_ENOMEM;
        nb = ts_b64_decode((const char *)r->appended + off, avail, bytes);
        if (nb == (size_t)-1) {
            free(bytes);
            *why = "invalid base64 data in the appended data";
            return TS_VTU_EFORMAT;
        }
    } else {
        bytes = malloc(avail);
        if (!bytes) return TS_VTU_ENOMEM;
        memcpy(bytes, r->appended + off, avail);
        nb = avail;
    }
    return decode_blocks(r, bytes, nb, out, nbytes, why);
}

/* Header and (maybe zlib) blocks of binary data, decoded bytes in bytes[0..nb) (taken over). */
static int decode_blocks(const ts_vtu_reader *r, uint8_t *bytes, size_t nb, uint8_t **out, size_t *nbytes,
                         const char **why)
{
    const size_t ws = r->header_bytes;
    const bool big = r->big_endian;
    if (r->compressor == 0) {
        if (nb < ws || load_uint(bytes, ws, big) > nb - ws) {
            free(bytes);
            *why = "binary data shorter than its header says";
            return TS_VTU_EFORMAT;
        }
        size_t n = (size_t)load_uint(bytes, ws, big);
        memmove(bytes, bytes + ws, n);
        *out = bytes;
        *nbytes = n;
        return TS_VTU_OK;
    }
    if (r->compressor < 0) {
        free(bytes);
        *why = "unsupported compressor (only vtkZLibDataCompressor)";
        return TS_VTU_EFORMAT;
    }
    if (nb < 3 * ws) {
        free(bytes);
        *why = "truncated compression header";
        return TS_VTU_EFORMAT;
    }
    uint64_t nblocks = load_uint(bytes, ws, big);
    uint64_t bsize = load_uint(bytes + ws, ws, big);
    uint64_t last = load_uint(bytes + 2 * ws, ws, big);
    if (nblocks > (nb - 3 * ws) / ws || last > bsize || (nblocks > 0 && bsize == 0) ||
        (nblocks > 0 && bsize > SIZE_MAX / nblocks)) {
        free(bytes);
        *why = "invalid compression header";
        return TS_VTU_EFORMAT;
    }
    size_t hsize = (size_t)(3 + nblocks) * ws;
    size_t total = nblocks == 0 ? 0 : (size_t)((nblocks - 1) * bsize + (last ? last : bsize));
    /* zlib expands at most about 1032-fold: a header that claims more than the compressed bytes can
     * hold (or more than the file limit) is refused before anything is allocated for it */
    if (total > (size_t)TS_VTU_MAX_BYTES || total / 1100 > nb) {
        free(bytes);
        *why = "compression header claims more data than the compressed bytes can hold";
        return TS_VTU_EFORMAT;
    }
    uint8_t *raw = malloc(total ? total : 1);
    if (!raw) {
        free(bytes);
        return TS_VTU_ENOMEM;
    }
    size_t src = hsize, dst = 0;
    for (uint64_t b = 0; b < nblocks; b++) {
        uint64_t csize = load_uint(bytes + (3 + b) * ws, ws, big);
        size_t want = (b + 1 == nblocks && last) ? (size_t)last : (size_t)bsize;
        uLongf got = (uLongf)want;
        if (csize > nb - src ||
            uncompress(raw + dst, &got, bytes + src, (uLong)csize) != Z_OK || got != want) {
            free(raw);
            free(bytes);
            *why = "corrupt zlib data";
            return TS_VTU_EFORMAT;
        }
        src += (size_t)csize;
        dst += want;
    }
    free(bytes);
    *out = raw;
    *nbytes = total;
    return TS_VTU_OK;
}

int ts_vtu_array(const ts_vtu_reader *r, const char *name, double **out, size_t *n, int *ncomp,
                 FILE *err)
{
    *out = NULL;
    *n = 0;
    *ncomp = 0;
    xmlNodePtr root = xmlDocGetRootElement(r->doc);
    xmlNodePtr node = find_element(root, "DataArray", "Name", name);
    if (!node && strcmp(name, "Points") == 0) {
        xmlNodePtr pts = find_element(root, "Points", NULL, NULL);
        if (pts) node = find_element(pts->children, "DataArray", NULL, NULL);
    }
    if (!node) {
        report(err, r->path, "no DataArray named '%s'", name);
        return TS_VTU_ENOTFOUND;
    }
    int rc = TS_VTU_OK;
    const char *why = NULL;
    xmlChar *type = xmlGetProp(node, (const xmlChar *)"type");
    xmlChar *comps = xmlGetProp(node, (const xmlChar *)"NumberOfComponents");
    xmlChar *format = xmlGetProp(node, (const xmlChar *)"format");
    xmlChar *content = NULL;
    double *vals = NULL;
    size_t count = 0;
    value_kind kind = KIND_FLOAT;
    size_t size = 0;
    long nc = 1;
    if (comps) {
        char *end;
        nc = strtol((const char *)comps, &end, 10);
        if (end == (const char *)comps || *end || nc < 1 || nc > 1000000) {
            why = "invalid NumberOfComponents";
            rc = TS_VTU_EFORMAT;
        }
    }
    if (rc == TS_VTU_OK && (!type || !parse_type((const char *)type, &kind, &size))) {
        why = "missing or unsupported type";
        rc = TS_VTU_EFORMAT;
    }
    if (rc == TS_VTU_OK) {
        content = array_text(node);
        if (!content) rc = TS_VTU_ENOMEM;
    }
    if (rc == TS_VTU_OK) {
        if (!format || strcmp((const char *)format, "ascii") == 0) {
            rc = decode_ascii((const char *)content, &vals, &count);
            if (rc == TS_VTU_EFORMAT) why = "invalid ASCII value";
        } else if (strcmp((const char *)format, "binary") == 0 || strcmp((const char *)format, "appended") == 0) {
            uint8_t *bytes = NULL;
            size_t nbytes = 0;
            if (strcmp((const char *)format, "binary") == 0) {
                rc = decode_binary(r, (const char *)content, &bytes, &nbytes, &why);
            } else {
                xmlChar *off = xmlGetProp(node, (const xmlChar *)"offset");
                rc = decode_appended(r, (const char *)off, &bytes, &nbytes, &why);
                xmlFree(off);
            }
            if (rc == TS_VTU_OK && nbytes % size != 0) {
                why = "data size is not a multiple of the value size";
                rc = TS_VTU_EFORMAT;
            }
            if (rc == TS_VTU_OK) {
                count = nbytes / size;
                vals = malloc((count ? count : 1) * sizeof *vals);
                if (!vals) rc = TS_VTU_ENOMEM;
                for (size_t i = 0; vals && i < count; i++)
                    vals[i] = load_value(bytes + i * size, kind, size, r->big_endian);
            }
            free(bytes);
        } else {
            why = "unsupported format (ascii, binary and appended are read)";
            rc = TS_VTU_EFORMAT;
        }
    }
    if (rc == TS_VTU_OK && count % (size_t)nc != 0) {
        why = "number of values is not a multiple of NumberOfComponents";
        rc = TS_VTU_EFORMAT;
    }
    xmlFree(type);
    xmlFree(comps);
    xmlFree(format);
    xmlFree(content);
    if (rc != TS_VTU_OK) {
        free(vals);
        if (rc == TS_VTU_ENOMEM) report(err, r->path, "out of memory reading DataArray '%s'", name);
        else report(err, r->path, "DataArray '%s': %s", name, why ? why : "cannot decode");
        return rc;
    }
    *out = vals;
    *n = count / (size_t)nc;
    *ncomp = (int)nc;
    return TS_VTU_OK;
}

static int return_copy(const ts_vtu_reader *r, xmlChar *s, char **value, FILE *err)
{
    if (!s) {
        report(err, r->path, "out of memory");
        return TS_VTU_ENOMEM;
    }
    *value = copy_string((const char *)s);
    xmlFree(s);
    if (!*value) {
        report(err, r->path, "out of memory");
        return TS_VTU_ENOMEM;
    }
    return TS_VTU_OK;
}

int ts_vtu_text(const ts_vtu_reader *r, const char *element, char **text, FILE *err)
{
    *text = NULL;
    xmlNodePtr node = find_element(xmlDocGetRootElement(r->doc), element, NULL, NULL);
    if (!node) {
        report(err, r->path, "no <%s> element", element);
        return TS_VTU_ENOTFOUND;
    }
    return return_copy(r, xmlNodeGetContent(node), text, err);
}

int ts_vtu_attribute(const ts_vtu_reader *r, const char *element, const char *attr, char **value,
                     FILE *err)
{
    *value = NULL;
    xmlNodePtr node = find_element(xmlDocGetRootElement(r->doc), element, NULL, NULL);
    xmlChar *a = node ? xmlGetProp(node, (const xmlChar *)attr) : NULL;
    if (!a) {
        report(err, r->path, "no attribute %s of <%s>", attr, element);
        return TS_VTU_ENOTFOUND;
    }
    return return_copy(r, a, value, err);
}

/* Depth-first walk below node for ts_vtu_each_element; *stop holds fn's first non-zero return, *oom
 * is set if an element's text could not be copied. */
static void each_element(xmlNodePtr node, const char *element, const char *attr,
                         ts_vtu_element_fn fn, void *ctx, size_t *count, int *stop, bool *oom)
{
    for (; node && !*stop && !*oom; node = node->next) {
        if (node->type != XML_ELEMENT_NODE) continue;
        if (is_element(node, element)) {
            xmlChar *a = attr ? xmlGetProp(node, (const xmlChar *)attr) : NULL;
            xmlChar *text = xmlNodeGetContent(node);
            if (!text) {
                *oom = true;
            } else {
                if (count) (*count)++;
                *stop = fn(ctx, (const char *)a, (const char *)text);
            }
            xmlFree(a);
            xmlFree(text);
        }
        each_element(node->children, element, attr, fn, ctx, count, stop, oom);
    }
}

int ts_vtu_each_element(const ts_vtu_reader *r, const char *element, const char *attr,
                        ts_vtu_element_fn fn, void *ctx, size_t *count, FILE *err)
{
    int stop = 0;
    bool oom = false;
    if (count) *count = 0;
    each_element(xmlDocGetRootElement(r->doc), element, attr, fn, ctx, count, &stop, &oom);
    if (oom) {
        report(err, r->path, "out of memory reading <%s>", element);
        return TS_VTU_ENOMEM;
    }
    return stop;
}

int ts_vtu_read_array(const char *path, const char *name, double **out, size_t *n, int *ncomp,
                      FILE *err)
{
    ts_vtu_reader *r;
    *out = NULL;
    *n = 0;
    *ncomp = 0;
    int rc = ts_vtu_open(&r, path, err);
    if (rc != TS_VTU_OK) return rc;
    rc = ts_vtu_array(r, name, out, n, ncomp, err);
    ts_vtu_close(r);
    return rc;
}

int ts_vtu_read_tape(const char *path, char **text, FILE *err)
{
    ts_vtu_reader *r;
    *text = NULL;
    int rc = ts_vtu_open(&r, path, err);
    if (rc != TS_VTU_OK) return rc;
    rc = ts_vtu_text(r, "tape", text, err);
    ts_vtu_close(r);
    return rc;
}
