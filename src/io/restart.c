/* SPDX-License-Identifier: GPL-3.0-or-later
 * restart: encoder, crash-safe writer and defensive reader of the restart file (docs/restart-format.md).
 * Every integer and real is written byte by byte in little-endian order (reals by their IEEE-754 bit
 * pattern), so the file does not depend on the host; only the generator state is the GSL generator's own
 * memory image, tagged with the host's word size and byte order. The reader checks every length against
 * the bytes that remain before it reads, every CRC before it decodes, and every count, index and real
 * before the core sees it; it allocates only in proportion to the sections it has verified. */
#define _POSIX_C_SOURCE 200809L

#include "restart.h"
#include "ioerr.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <zlib.h>

#include "mesh.h"
#include "ts_version.h"

#define TS_PRINTF TS_IO_PRINTF

static const uint8_t MAGIC[8] = {'T', 'S', 'R', 'E', 'S', 'T', 'R', 'T'};
#define HEADER_SIZE 20u /* magic, version, byte-order mark, header CRC */
#define BYTE_ORDER_MARK 0x01020304u
#define MAX_NV 50000000     /* refuse larger meshes outright */
#define MAX_NAME 64u        /* longest record name */
#define MAX_TEXT (1u << 28) /* longest text record (the tape lives in its own section) */
#define MAX_FRAME_NAME 4096u

/* The libFuzzer build (tests/fuzz, -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION) accepts wrong CRCs, so
 * that mutated inputs reach the decoders behind them. Never defined in a program build. */
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
#define IGNORE_CRC 1
#else
#define IGNORE_CRC 0
#endif

/* ---------------------------------------------------------------------------------------------
 * CRC-32 (zlib), for any length */

static uint32_t crc_of(const uint8_t *p, size_t n)
{
    uLong c = crc32(0L, Z_NULL, 0);
    while (n > 0) {
        uInt k = n > (1u << 30) ? (1u << 30) : (uInt)n;
        c = crc32(c, p, k);
        p += k;
        n -= k;
    }
    return (uint32_t)c;
}

/* ---------------------------------------------------------------------------------------------
 * Little-endian encoding into a growable buffer */

typedef struct wbuf {
    uint8_t *d;
    size_t n, cap;
    bool oom;
} wbuf;

static void w_bytes(wbuf *b, const void *p, size_t n)
{
    if (b->oom || n == 0) return;
    if (b->cap - b->n < n) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap - b->n < n) {
            if (cap > SIZE_MAX / 2) {
                b->oom = true;
                return;
            }
            cap *= 2;
        }
        uint8_t *d = realloc(b->d, cap);
        if (!d) {
            b->oom = true;
            return;
        }
        b->d = d;
        b->cap = cap;
    }
    memcpy(b->d + b->n, p, n);
    b->n += n;
}

static void put_le(uint8_t *o, uint64_t x, int bytes)
{
    for (int k = 0; k < bytes; k++) o[k] = (uint8_t)(x >> (8 * k));
}

static uint64_t get_le(const uint8_t *o, int bytes)
{
    uint64_t x = 0;
    for (int k = 0; k < bytes; k++) x |= (uint64_t)o[k] << (8 * k);
    return x;
}

static void w_u8(wbuf *b, uint8_t x) { w_bytes(b, &x, 1); }

static void w_u32(wbuf *b, uint32_t x)
{
    uint8_t o[4];
    put_le(o, x, 4);
    w_bytes(b, o, 4);
}

static void w_u64(wbuf *b, uint64_t x)
{
    uint8_t o[8];
    put_le(o, x, 8);
    w_bytes(b, o, 8);
}

static void w_i32(wbuf *b, int32_t x) { w_u32(b, (uint32_t)x); }

static void w_f64(wbuf *b, double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    w_u64(b, u);
}

/* n doubles, stride apart (1: an array; TS_VREC_STRIDE: one field of the vertex records) */
static void w_f64s_every(wbuf *b, const double *x, size_t n, size_t stride)
{
    for (size_t i = 0; i < n; i++) w_f64(b, x[i * stride]);
}

static void w_f64s(wbuf *b, const double *x, size_t n) { w_f64s_every(b, x, n, 1); }

static void w_i32s(wbuf *b, const int32_t *x, size_t n)
{
    for (size_t i = 0; i < n; i++) w_i32(b, x[i]);
}

/* A section: tag, u64 payload length, payload, CRC-32 over tag, length and payload. */
static size_t w_begin(wbuf *b, const char *tag)
{
    size_t start = b->n;
    w_bytes(b, tag, 4);
    w_u64(b, 0);
    return start;
}

static void w_end(wbuf *b, size_t start)
{
    if (b->oom) return;
    put_le(b->d + start + 4, (uint64_t)(b->n - start - 12), 8);
    w_u32(b, crc_of(b->d + start, b->n - start));
}

/* ---------------------------------------------------------------------------------------------
 * Named records (sections META, PARM, VSTA, CNTR): u8 name length, name, u8 kind, value.
 * Kinds: 'i' int64, 'u' uint64, 'd' IEEE-754 binary64, 's' u32 length + bytes. */

typedef enum {
    K_INT,    /* int, 'i' */
    K_BOOL,   /* bool, 'i' 0 or 1 */
    K_LONG,   /* long, 'i' */
    K_U8,     /* uint8_t, 'i' 0..255 */
    K_SCHEME, /* ts_scheme, 'i' 0..255 */
    K_U64,    /* uint64_t, 'u' */
    K_DOUBLE, /* double, 'd', finite */
    K_NAME32, /* char[32], 's' at most 31 bytes, no NUL */
    K_STR     /* char * (malloc'ed on read), 's', no NUL */
} kind;

typedef struct entry {
    char name[MAX_NAME];
    kind k;
    void *ptr;
    bool seen;
    bool optional; /* a record added after version 1: a file without it is read with the default */
} entry;

#define MAX_ENTRIES 512

typedef struct elist {
    entry e[MAX_ENTRIES];
    size_t n;
    bool overflow;
} elist;

static void add(elist *l, kind k, void *ptr, const char *fmt, ...) TS_PRINTF(4, 5);

static void add(elist *l, kind k, void *ptr, const char *fmt, ...)
{
    if (l->n == MAX_ENTRIES) {
        l->overflow = true;
        return;
    }
    entry *e = &l->e[l->n++];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->name, sizeof e->name, fmt, ap);
    va_end(ap);
    e->k = k;
    e->ptr = ptr;
    e->seen = false;
    e->optional = false;
}

/* The last entry added is optional (added to the format after version 1; the reader keeps the value
 * the destination held, the default, when the record is missing). */
static void optional_last(elist *l)
{
    if (l->n > 0 && !l->overflow) l->e[l->n - 1].optional = true;
}

/* Every field of ts_params, by name, in declaration order; species table and arrays element-wise. */
static void param_entries(elist *l, ts_params *p)
{
#define P(field, k) add(l, k, &p->field, "%s", #field)
    P(nshell, K_INT);
    P(dmax, K_DOUBLE);
    P(dmin_interspecies, K_DOUBLE);
    P(stepsize, K_DOUBLE);
    P(scheme, K_SCHEME);
    P(curvature_model, K_INT);
    P(prevent_obtuse, K_BOOL);
    optional_last(l); /* added with the curvature schemes (issue 6); default false */
    P(kappa, K_DOUBLE);
    P(kappa2, K_DOUBLE);
    P(ncmc, K_INT);
    P(c0, K_DOUBLE);
    P(w, K_DOUBLE);
    P(f, K_DOUBLE);
    P(force_model, K_INT);
    P(vicsek_strength, K_DOUBLE);
    P(vicsek_radius, K_DOUBLE);
    P(bond_model, K_INT);
    P(nspecies, K_INT);
    for (int s = 0; s < TS_MAX_SPECIES; s++) {
        ts_species *sp = &p->species[s];
#define S(field, k) add(l, k, &sp->field, "species.%d.%s", s, #field)
        S(name, K_NAME32);
        S(type, K_U8);
        S(c0, K_DOUBLE);
        S(w, K_DOUBLE);
        S(f, K_DOUBLE);
        S(kappa, K_DOUBLE);
        S(kappa2, K_DOUBLE);
        S(adhesion, K_DOUBLE);
        S(force_model, K_INT);
        S(vicsek_strength, K_DOUBLE);
        S(vicsek_radius, K_DOUBLE);
        S(inhibitor, K_INT);
#undef S
    }
    for (int s = 0; s < TS_MAX_SPECIES; s++) add(l, K_INT, &p->species_count[s], "species_count.%d", s);
    for (int a = 0; a < TS_MAX_SPECIES; a++)
        for (int b = 0; b < TS_MAX_SPECIES; b++)
            add(l, K_DOUBLE, &p->bind_table[a][b], "bind_table.%d.%d", a, b);
    P(nconversions, K_INT);
    for (int k = 0; k < TS_MAX_CONVERSIONS; k++) {
        ts_conversion *cv = &p->conversion[k];
        add(l, K_INT, &cv->from, "conversion.%d.from", k);
        add(l, K_INT, &cv->to, "conversion.%d.to", k);
        add(l, K_DOUBLE, &cv->fraction, "conversion.%d.fraction", k);
        add(l, K_LONG, &cv->at_iteration, "conversion.%d.at_iteration", k);
    }
    P(pressure_on, K_BOOL);
    P(pressure, K_DOUBLE);
    P(constvol, K_INT);
    P(constvolprecision, K_DOUBLE);
    P(constarea, K_INT);
    P(stretch_on, K_BOOL);
    P(xkA0, K_DOUBLE);
    P(adhesion_model, K_INT);
    P(adhesion_on, K_BOOL);
    P(adhesion_cutoff, K_DOUBLE);
    P(adhesion_strength, K_DOUBLE);
    P(adhesion_radius, K_DOUBLE);
    P(z_adhesion, K_DOUBLE);
    P(allow_xy_movement, K_BOOL);
    P(force_balance_z, K_BOOL);
    P(mcsweeps, K_LONG);
    P(inititer, K_LONG);
    P(iterations, K_LONG);
    P(quiet, K_BOOL);
    P(seed, K_U64);
    P(spherical_harmonics_coefficients, K_INT);
    P(nxmax, K_INT);
    P(nymax, K_INT);
    P(nzmax, K_INT);
#undef P
}

static void counter_entries(elist *l, ts_counters *c, const char *prefix)
{
    add(l, K_U64, &c->vertex_attempts, "%s.vertex_attempts", prefix);
    /* results from TS_REJ_OBTUSE on were added after version 1: optional, default 0 */
    for (int r = 0; r < TS_REJ_COUNT; r++) {
        add(l, K_U64, &c->vertex_result[r], "%s.vertex_result.%d", prefix, r);
        if (r >= TS_REJ_OBTUSE) optional_last(l);
    }
    add(l, K_U64, &c->flip_attempts, "%s.flip_attempts", prefix);
    for (int r = 0; r < TS_REJ_COUNT; r++) {
        add(l, K_U64, &c->flip_result[r], "%s.flip_result.%d", prefix, r);
        if (r >= TS_REJ_OBTUSE) optional_last(l);
    }
    add(l, K_DOUBLE, &c->work, "%s.work", prefix);
}

/* The scalars of section VSTA. */
typedef struct vsta {
    double V0, A0, epsvol, epsarea, stretch_a0, volume, total_area, fz_total;
} vsta;

static void vsta_entries(elist *l, vsta *s)
{
#define V(field) add(l, K_DOUBLE, &s->field, "%s", #field)
    V(V0);
    V(A0);
    V(epsvol);
    V(epsarea);
    V(stretch_a0);
    V(volume);
    V(total_area);
    V(fz_total);
#undef V
}

static void meta_entries(elist *l, ts_restart_meta *m)
{
    add(l, K_LONG, &m->next_iteration, "next_iteration");
    add(l, K_LONG, &m->next_sweep, "next_sweep");
    add(l, K_U64, &m->sweeps_done, "sweeps_done");
    add(l, K_LONG, &m->inititer, "inititer");
    add(l, K_U64, &m->seed, "seed");
    add(l, K_STR, &m->writer, "writer");
}

static void w_name(wbuf *b, const char *name, char kind_code)
{
    size_t n = strlen(name);
    w_u8(b, (uint8_t)n);
    w_bytes(b, name, n);
    w_u8(b, (uint8_t)kind_code);
}

static void w_entries(wbuf *b, const elist *l)
{
    for (size_t i = 0; i < l->n; i++) {
        const entry *e = &l->e[i];
        switch (e->k) {
        case K_INT: {
            int x;
            memcpy(&x, e->ptr, sizeof x);
            w_name(b, e->name, 'i');
            w_u64(b, (uint64_t)(int64_t)x);
            break;
        }
        case K_BOOL: {
            bool x;
            memcpy(&x, e->ptr, sizeof x);
            w_name(b, e->name, 'i');
            w_u64(b, x ? 1u : 0u);
            break;
        }
        case K_LONG: {
            long x;
            memcpy(&x, e->ptr, sizeof x);
            w_name(b, e->name, 'i');
            w_u64(b, (uint64_t)(int64_t)x);
            break;
        }
        case K_U8: {
            uint8_t x;
            memcpy(&x, e->ptr, sizeof x);
            w_name(b, e->name, 'i');
            w_u64(b, x);
            break;
        }
        case K_SCHEME: {
            ts_scheme x;
            memcpy(&x, e->ptr, sizeof x);
            w_name(b, e->name, 'i');
            w_u64(b, (uint64_t)(int64_t)x);
            break;
        }
        case K_U64: {
            uint64_t x;
            memcpy(&x, e->ptr, sizeof x);
            w_name(b, e->name, 'u');
            w_u64(b, x);
            break;
        }
        case K_DOUBLE: {
            double x;
            memcpy(&x, e->ptr, sizeof x);
            w_name(b, e->name, 'd');
            w_f64(b, x);
            break;
        }
        case K_NAME32: {
            const char *s = e->ptr;
            size_t n = strnlen(s, 31);
            w_name(b, e->name, 's');
            w_u32(b, (uint32_t)n);
            w_bytes(b, s, n);
            break;
        }
        case K_STR: {
            const char *s;
            memcpy(&s, e->ptr, sizeof s);
            size_t n = s ? strlen(s) : 0;
            if (n > MAX_TEXT) n = MAX_TEXT;
            w_name(b, e->name, 's');
            w_u32(b, (uint32_t)n);
            w_bytes(b, s, n);
            break;
        }
        }
    }
}

/* ---------------------------------------------------------------------------------------------
 * Encoder */

/* Byte order of this host: 1 little-endian, 2 big-endian, 0 other. */
static uint8_t host_byte_order(void)
{
    const uint32_t one = 0x01020304u;
    uint8_t b[4];
    memcpy(b, &one, 4);
    if (b[0] == 4 && b[1] == 3 && b[2] == 2 && b[3] == 1) return 1;
    if (b[0] == 1 && b[1] == 2 && b[2] == 3 && b[3] == 4) return 2;
    return 0;
}

int ts_restart_encode(const ts_vesicle *v, const ts_rng *rng, const ts_restart_meta *meta, uint8_t **buf,
                      size_t *len)
{
    *buf = NULL;
    *len = 0;
    elist *l = calloc(1, sizeof *l);
    if (!l) return TS_RESTART_ENOMEM;
    wbuf b = {0};
    const ts_mesh *m = &v->m;
    const size_t nv = (size_t)m->nv, nb = (size_t)m->nb, nt = (size_t)m->nt;

    /* header */
    w_bytes(&b, MAGIC, sizeof MAGIC);
    w_u32(&b, TS_RESTART_VERSION);
    w_u32(&b, BYTE_ORDER_MARK);
    if (!b.oom) w_u32(&b, crc_of(b.d, 16));

    /* META */
    ts_restart_meta mc = *meta;
    char writer[] = "trisurf " TS_VERSION " (" TS_GIT_REVISION ")";
    mc.writer = writer;
    l->n = 0;
    meta_entries(l, &mc);
    size_t s = w_begin(&b, "META");
    w_entries(&b, l);
    w_end(&b, s);

    /* TAPE */
    s = w_begin(&b, "TAPE");
    if (meta->tape_text) w_bytes(&b, meta->tape_text, strlen(meta->tape_text));
    w_end(&b, s);

    /* PARM */
    ts_params pc = v->p;
    l->n = 0;
    param_entries(l, &pc);
    s = w_begin(&b, "PARM");
    w_entries(&b, l);
    w_end(&b, s);

    /* MESH */
    s = w_begin(&b, "MESH");
    w_i32(&b, m->nv);
    w_i32(&b, m->nb);
    w_i32(&b, m->nt);
    w_f64s(&b, &m->x[0][0], 3 * nv);
    w_i32s(&b, m->nn, nv);
    w_i32s(&b, &m->ring[0][0], TS_MAX_VALENCE * nv);
    w_i32s(&b, &m->star[0][0], TS_MAX_VALENCE * nv);
    w_i32s(&b, &m->bond[0][0], 2 * nb);
    w_i32s(&b, &m->tri[0][0], 3 * nt);
    w_end(&b, s);

    /* VPRP */
    s = w_begin(&b, "VPRP");
    w_bytes(&b, v->species, nv);
    w_bytes(&b, v->type, nv);
    const size_t rec = TS_VREC_STRIDE;
    w_f64s_every(&b, &v->vr[0].c0, nv, rec);
    w_f64s(&b, v->w, nv);
    w_f64s(&b, v->f, nv);
    w_f64s_every(&b, &v->vr[0].kappa, nv, rec);
    w_f64s(&b, v->kappa2, nv);
    w_f64s(&b, v->adw, nv);
    w_f64s(&b, &v->fdir[0][0], 3 * nv);
    w_end(&b, s);

    /* VSTA */
    vsta st = {v->V0, v->A0, v->epsvol, v->epsarea, v->stretch_a0, v->volume, v->total_area, v->fz_total};
    l->n = 0;
    vsta_entries(l, &st);
    s = w_begin(&b, "VSTA");
    w_entries(&b, l);
    w_end(&b, s);

    /* CNTR */
    ts_counters c1 = v->count, c2 = meta->iteration_start;
    l->n = 0;
    counter_entries(l, &c1, "count");
    counter_entries(l, &c2, "iteration_start");
    s = w_begin(&b, "CNTR");
    w_entries(&b, l);
    w_end(&b, s);

    /* RNG_ */
    const char *name = ts_rng_name(rng);
    size_t nl = strlen(name), ss = ts_rng_state_size(rng);
    s = w_begin(&b, "RNG_");
    w_u32(&b, (uint32_t)nl);
    w_bytes(&b, name, nl);
    w_u8(&b, (uint8_t)sizeof(unsigned long));
    w_u8(&b, host_byte_order());
    w_u64(&b, ss);
    w_bytes(&b, ts_rng_state(rng), ss);
    w_end(&b, s);

    /* FRMS */
    s = w_begin(&b, "FRMS");
    w_u64(&b, meta->nframes);
    for (size_t i = 0; i < meta->nframes; i++) {
        const char *fn = meta->frame_name[i];
        size_t n = strlen(fn);
        w_u64(&b, (uint64_t)(int64_t)meta->frame_step[i]);
        w_u32(&b, (uint32_t)n);
        w_bytes(&b, fn, n);
    }
    w_end(&b, s);

    /* END_ */
    s = w_begin(&b, "END_");
    w_end(&b, s);

    bool bad = b.oom || l->overflow;
    free(l);
    if (bad) {
        free(b.d);
        return TS_RESTART_ENOMEM;
    }
    *buf = b.d;
    *len = b.n;
    return TS_RESTART_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Meta */

void ts_restart_meta_clear(ts_restart_meta *m)
{
    if (!m) return;
    free(m->tape_text);
    for (size_t i = 0; i < m->nframes; i++) free(m->frame_name[i]);
    free(m->frame_name);
    free(m->frame_step);
    free(m->writer);
    memset(m, 0, sizeof *m);
}

static char *copy_bytes(const void *p, size_t n)
{
    char *c = malloc(n + 1);
    if (!c) return NULL;
    if (n) memcpy(c, p, n);
    c[n] = 0;
    return c;
}

int ts_restart_meta_add_frame(ts_restart_meta *m, const char *name, long step)
{
    if (m->nframes >= SIZE_MAX / sizeof(char *) - 1) return -1;
    char *c = copy_bytes(name, strlen(name));
    char **nn = c ? realloc(m->frame_name, sizeof(char *) * (m->nframes + 1)) : NULL;
    if (nn) m->frame_name = nn;
    long *ns = nn ? realloc(m->frame_step, sizeof(long) * (m->nframes + 1)) : NULL;
    if (ns) m->frame_step = ns;
    if (!c || !nn || !ns) {
        free(c);
        return -1;
    }
    m->frame_name[m->nframes] = c;
    m->frame_step[m->nframes] = step;
    m->nframes++;
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * Writer */

#define report ts_io_report

static char *concat(const char *a, const char *b)
{
    size_t na = strlen(a), nb = strlen(b);
    char *c = malloc(na + nb + 1);
    if (!c) return NULL;
    memcpy(c, a, na);
    memcpy(c + na, b, nb + 1);
    return c;
}

/* fsync the directory holding path, so the renames are durable. File systems that cannot sync a
 * directory (EINVAL, ENOTSUP) are not an error. */
static int sync_dir(const char *path)
{
    const char *slash = strrchr(path, '/');
    char *dir = slash ? copy_bytes(path, slash == path ? 1 : (size_t)(slash - path)) : copy_bytes(".", 1);
    if (!dir) return ENOMEM;
    int fd = open(dir, O_RDONLY);
    free(dir);
    if (fd < 0) return errno;
    int rc = 0;
    if (fsync(fd) != 0 && errno != EINVAL && errno != ENOTSUP && errno != EROFS) rc = errno;
    close(fd);
    return rc;
}

int ts_restart_write(const char *path, const ts_vesicle *v, const ts_rng *rng, const ts_restart_meta *meta,
                     FILE *err)
{
    uint8_t *buf;
    size_t len;
    if (ts_restart_encode(v, rng, meta, &buf, &len) != TS_RESTART_OK) {
        report(err, path, "cannot write the restart file: out of memory");
        return TS_RESTART_ENOMEM;
    }
    char *tmp = concat(path, ".tmp"), *prev = concat(path, ".prev");
    if (!tmp || !prev) {
        free(buf);
        free(tmp);
        free(prev);
        report(err, path, "cannot write the restart file: out of memory");
        return TS_RESTART_ENOMEM;
    }
    const char *what = NULL, *which = tmp;
    int e = 0;
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) {
        what = "cannot create the temporary file";
        e = errno;
    } else {
        size_t off = 0;
        while (off < len) {
            ssize_t k = write(fd, buf + off, len - off);
            if (k < 0 && errno == EINTR) continue;
            if (k <= 0) {
                what = "cannot write the temporary file";
                e = k < 0 ? errno : EIO;
                break;
            }
            off += (size_t)k;
        }
        if (!what && fsync(fd) != 0) {
            what = "cannot sync the temporary file";
            e = errno;
        }
        if (close(fd) != 0 && !what) {
            what = "cannot close the temporary file";
            e = errno;
        }
        if (what) unlink(tmp);
    }
    free(buf);
    /* Keep the previous good file: a hard link path.prev -> the current path, so that path itself is
     * never missing; where hard links are not supported, a rename. */
    if (!what) {
        struct stat sb;
        if (lstat(path, &sb) == 0) {
            if (unlink(prev) != 0 && errno != ENOENT) {
                what = "cannot remove the old";
                which = prev;
                e = errno;
            } else if (link(path, prev) != 0 && rename(path, prev) != 0) {
                what = "cannot keep the previous file as";
                which = prev;
                e = errno;
            }
        } else if (errno != ENOENT) {
            what = "cannot inspect the existing file";
            which = path;
            e = errno;
        }
        if (!what && rename(tmp, path) != 0) {
            what = "cannot rename the temporary file";
            e = errno;
        }
        if (what) unlink(tmp);
        if (!what && (e = sync_dir(path)) != 0) {
            what = "cannot sync the directory of";
            which = path;
        }
    }
    int rc = TS_RESTART_OK;
    if (what) {
        report(err, path, "cannot write the restart file: %s '%s': %s", what, which, strerror(e));
        rc = TS_RESTART_EIO;
    }
    free(tmp);
    free(prev);
    return rc;
}

/* ---------------------------------------------------------------------------------------------
 * Reader */

typedef struct rd {
    FILE *err;
    const char *name;
} rd;

static int refuse(const rd *r, const char *fmt, ...) TS_PRINTF(2, 3);

static int refuse(const rd *r, const char *fmt, ...)
{
    if (r->err) {
        va_list ap;
        va_start(ap, fmt);
        fprintf(r->err, "%s: error: ", r->name);
        vfprintf(r->err, fmt, ap);
        fputc('\n', r->err);
        va_end(ap);
    }
    return TS_RESTART_REFUSED;
}

static int no_memory(const rd *r)
{
    if (r->err) fprintf(r->err, "%s: error: cannot read the restart file: out of memory\n", r->name);
    return TS_RESTART_ENOMEM;
}

/* A bounded cursor over one verified payload. */
typedef struct cur {
    const uint8_t *p;
    size_t n, off;
} cur;

static bool c_take(cur *c, size_t k, const uint8_t **out)
{
    if (c->n - c->off < k) return false;
    *out = c->p + c->off;
    c->off += k;
    return true;
}

static bool c_u8(cur *c, uint8_t *x)
{
    const uint8_t *o;
    if (!c_take(c, 1, &o)) return false;
    *x = o[0];
    return true;
}

static bool c_u32(cur *c, uint32_t *x)
{
    const uint8_t *o;
    if (!c_take(c, 4, &o)) return false;
    *x = (uint32_t)get_le(o, 4);
    return true;
}

static bool c_u64(cur *c, uint64_t *x)
{
    const uint8_t *o;
    if (!c_take(c, 8, &o)) return false;
    *x = get_le(o, 8);
    return true;
}

static int32_t as_i32(uint32_t u)
{
    return u <= INT32_MAX ? (int32_t)u : (int32_t)(u - 2147483648u) - INT32_MAX - 1;
}

static int64_t as_i64(uint64_t u)
{
    return u <= INT64_MAX ? (int64_t)u : (int64_t)(u - 9223372036854775808u) - INT64_MAX - 1;
}

static double as_f64(uint64_t u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* Decode arrays whose byte size the caller has checked. */
static void r_f64s_every(const uint8_t *o, double *x, size_t n, size_t stride)
{
    for (size_t i = 0; i < n; i++) x[i * stride] = as_f64(get_le(o + 8 * i, 8));
}

static void r_f64s(const uint8_t *o, double *x, size_t n) { r_f64s_every(o, x, n, 1); }

static void r_i32s(const uint8_t *o, int32_t *x, size_t n)
{
    for (size_t i = 0; i < n; i++) x[i] = as_i32((uint32_t)get_le(o + 4 * i, 4));
}

/* Read the records of section tag into the entries of l: every record must name an entry, once, with a
 * value of its kind and range; every entry must be given. */
static int r_entries(const rd *r, const char *tag, const uint8_t *p, size_t n, elist *l)
{
    cur c = {p, n, 0};
    while (c.off < c.n) {
        size_t at = c.off;
        uint8_t nl, kc;
        const uint8_t *nm;
        if (!c_u8(&c, &nl) || nl == 0 || nl >= MAX_NAME || !c_take(&c, nl, &nm) || !c_u8(&c, &kc))
            return refuse(r, "section %s: malformed record at payload byte %zu", tag, at);
        char name[MAX_NAME];
        memcpy(name, nm, nl);
        name[nl] = 0;
        for (size_t i = 0; i < nl; i++)
            if (nm[i] < 0x21 || nm[i] > 0x7e)
                return refuse(r, "section %s: malformed record name at payload byte %zu", tag, at);
        entry *e = NULL;
        for (size_t i = 0; i < l->n && !e; i++)
            if (strcmp(l->e[i].name, name) == 0) e = &l->e[i];
        if (!e)
            return refuse(r, "section %s: unknown field '%s' (written by another version of trisurf?)", tag,
                          name);
        if (e->seen) return refuse(r, "section %s: field '%s' appears twice", tag, name);
        e->seen = true;
        char want = e->k == K_U64                         ? 'u'
                    : e->k == K_DOUBLE                    ? 'd'
                    : (e->k == K_NAME32 || e->k == K_STR) ? 's'
                                                          : 'i';
        if (kc != (uint8_t)want)
            return refuse(r, "section %s: field '%s' has kind '%c', expected '%c'", tag, name,
                          kc >= 0x20 && kc < 0x7f ? kc : '?', want);
        if (want == 's') {
            uint32_t len;
            const uint8_t *txt;
            if (!c_u32(&c, &len) || !c_take(&c, len, &txt))
                return refuse(r, "section %s: field '%s' runs past the end of the section", tag, name);
            if (memchr(txt, 0, len))
                return refuse(r, "section %s: field '%s' contains a NUL byte", tag, name);
            if (e->k == K_NAME32) {
                if (len > 31) return refuse(r, "section %s: field '%s' is longer than 31 bytes", tag, name);
                char *dst = e->ptr;
                memset(dst, 0, 32);
                memcpy(dst, txt, len);
            } else {
                if (len > MAX_TEXT) return refuse(r, "section %s: field '%s' is too long", tag, name);
                char *s = copy_bytes(txt, len);
                if (!s) return no_memory(r);
                char *old;
                memcpy(&old, e->ptr, sizeof old);
                free(old);
                memcpy(e->ptr, &s, sizeof s);
            }
            continue;
        }
        uint64_t u;
        if (!c_u64(&c, &u))
            return refuse(r, "section %s: field '%s' runs past the end of the section", tag, name);
        int64_t i = as_i64(u);
        switch (e->k) {
        case K_INT: {
            if (i < INT_MIN || i > INT_MAX)
                return refuse(r, "section %s: field '%s' = %lld is out of range", tag, name, (long long)i);
            int x = (int)i;
            memcpy(e->ptr, &x, sizeof x);
            break;
        }
        case K_BOOL: {
            if (i != 0 && i != 1)
                return refuse(r, "section %s: field '%s' = %lld is not 0 or 1", tag, name, (long long)i);
            bool x = i == 1;
            memcpy(e->ptr, &x, sizeof x);
            break;
        }
        case K_LONG: {
            if (i < LONG_MIN || i > LONG_MAX)
                return refuse(r, "section %s: field '%s' = %lld is out of range", tag, name, (long long)i);
            long x = (long)i;
            memcpy(e->ptr, &x, sizeof x);
            break;
        }
        case K_U8: {
            if (i < 0 || i > 255)
                return refuse(r, "section %s: field '%s' = %lld is out of range", tag, name, (long long)i);
            uint8_t x = (uint8_t)i;
            memcpy(e->ptr, &x, sizeof x);
            break;
        }
        case K_SCHEME: {
            if (i < 0 || i > 255)
                return refuse(r, "section %s: field '%s' = %lld is out of range", tag, name, (long long)i);
            ts_scheme x = (ts_scheme)i;
            memcpy(e->ptr, &x, sizeof x);
            break;
        }
        case K_U64:
            memcpy(e->ptr, &u, sizeof u);
            break;
        case K_DOUBLE: {
            double x = as_f64(u);
            if (!isfinite(x)) return refuse(r, "section %s: field '%s' is not a finite number", tag, name);
            memcpy(e->ptr, &x, sizeof x);
            break;
        }
        default:
            break;
        }
    }
    for (size_t i = 0; i < l->n; i++)
        if (!l->e[i].seen && !l->e[i].optional)
            return refuse(r, "section %s: field '%s' is missing", tag, l->e[i].name);
    return TS_RESTART_OK;
}

enum { S_META, S_TAPE, S_PARM, S_MESH, S_VPRP, S_VSTA, S_CNTR, S_RNG, S_FRMS, S_END, S_COUNT };
static const char *const TAGS[S_COUNT] = {"META", "TAPE", "PARM", "MESH", "VPRP",
                                          "VSTA", "CNTR", "RNG_", "FRMS", "END_"};

typedef struct sect {
    const uint8_t *p; /* payload */
    size_t len;       /* payload bytes */
    size_t off;       /* file offset of the section's tag */
    bool present;
} sect;

/* Does the file look like trisurf-ng's dump.bin? It opens with the raw image of that program's vesicle
 * record as written on x86-64 Linux: four heap pointers (vertex, bond, triangle and cell lists), the
 * unsigned nshell and 4 bytes of padding, then the doubles bending_rigidity, dmax and stepsize. */
static bool looks_like_field_dump(const uint8_t *b, size_t n)
{
    if (n < 64) return false;
    for (int k = 0; k < 4; k++) {
        uint64_t ptr = get_le(b + 8 * k, 8);
        if (ptr == 0 || ptr >= (1ull << 48) || (ptr & 7u)) return false;
    }
    uint64_t nshell = get_le(b + 32, 4);
    double kappa = as_f64(get_le(b + 40, 8)), dmax = as_f64(get_le(b + 48, 8)),
           step = as_f64(get_le(b + 56, 8));
    return nshell >= 1 && nshell <= 100000 && isfinite(kappa) && dmax > 0 && dmax < 100 && step > 0 &&
           step < 100;
}

static bool starts_with(const uint8_t *b, size_t n, const char *s)
{
    size_t k = strlen(s);
    return n >= k && memcmp(b, s, k) == 0;
}

static int refuse_foreign(const rd *r, const uint8_t *b, size_t n)
{
    if (looks_like_field_dump(b, n))
        return refuse(r, "this looks like a dump.bin written by trisurf-ng (raw memory image); it cannot be "
                         "restored: restart that run with --restore-from-vtk from one of its VTU snapshots");
    size_t k = 0;
    while (k < n && k < 64 && (b[k] == ' ' || b[k] == '\t' || b[k] == '\r' || b[k] == '\n')) k++;
    if (starts_with(b + k, n - k, "<?xml") || starts_with(b + k, n - k, "<VTKFile"))
        return refuse(r, "not a trisurf restart file but an XML file (a VTU snapshot?); to restart from a "
                         "snapshot use --restore-from-vtk");
    return refuse(r,
                  "not a trisurf restart file (it does not begin with the magic bytes \"TSRESTRT\"); a "
                  "dump.bin written by trisurf-ng (raw memory image) cannot be restored either: restart such "
                  "a run with --restore-from-vtk from one of its VTU snapshots");
}

/* Header and section table: every length against the bytes that remain, every CRC. */
static int scan(const rd *r, const uint8_t *b, size_t n, sect *S)
{
    if (n == 0) return refuse(r, "empty file: not a trisurf restart file");
    size_t km = n < sizeof MAGIC ? n : sizeof MAGIC;
    if (memcmp(b, MAGIC, km) != 0) return refuse_foreign(r, b, n);
    if (n < HEADER_SIZE)
        return refuse(r, "truncated restart file: the file ends at byte %zu, inside the %u-byte header", n,
                      HEADER_SIZE);
    uint32_t version = (uint32_t)get_le(b + 8, 4);
    if (version != TS_RESTART_VERSION)
        return refuse(r, "unsupported restart format version: found %u, this program reads version %u",
                      version, TS_RESTART_VERSION);
    if (get_le(b + 12, 4) != BYTE_ORDER_MARK || (get_le(b + 16, 4) != crc_of(b, 16) && !IGNORE_CRC))
        return refuse(r, "corrupt restart file: CRC mismatch in the header (bytes 0-19)");
    size_t off = HEADER_SIZE;
    const char *last = "the header";
    for (;;) {
        if (n - off < 12)
            return refuse(r, "truncated restart file: the file ends at byte %zu, %s (after %s)", n,
                          n == off ? "before the END_ section" : "inside a section header", last);
        const uint8_t *t = b + off;
        int id = -1;
        for (int k = 0; k < S_COUNT && id < 0; k++)
            if (memcmp(t, TAGS[k], 4) == 0) id = k;
        if (id < 0) {
            char shown[5];
            for (int k = 0; k < 4; k++) shown[k] = t[k] >= 0x20 && t[k] < 0x7f ? (char)t[k] : '?';
            shown[4] = 0;
            return refuse(r, "corrupt restart file: unknown section tag \"%s\" at byte %zu (after %s)", shown,
                          off, last);
        }
        uint64_t len = get_le(t + 4, 8);
        size_t avail = n - off - 12;
        if (len > avail || avail - (size_t)len < 4)
            return refuse(
                r,
                "truncated restart file: section %s at byte %zu declares %llu payload bytes, but the file "
                "ends %zu bytes after its header (%llu needed with the CRC)",
                TAGS[id], off, (unsigned long long)len, avail, (unsigned long long)len + 4);
        size_t pl = (size_t)len;
        uint32_t stored = (uint32_t)get_le(t + 12 + pl, 4);
        if (stored != crc_of(t, 12 + pl) && !IGNORE_CRC)
            return refuse(r, "corrupt restart file: CRC mismatch in section %s (bytes %zu-%zu)", TAGS[id],
                          off, off + 12 + pl + 3);
        if (S[id].present)
            return refuse(r, "corrupt restart file: section %s appears twice (byte %zu)", TAGS[id], off);
        S[id] = (sect){t + 12, pl, off, true};
        off += 12 + pl + 4;
        last = TAGS[id];
        if (id == S_END) break;
    }
    if (S[S_END].len != 0) return refuse(r, "corrupt restart file: section END_ is not empty");
    if (off != n) return refuse(r, "corrupt restart file: %zu bytes follow the END_ section", n - off);
    for (int k = 0; k < S_COUNT; k++)
        if (!S[k].present) return refuse(r, "corrupt restart file: section %s is missing", TAGS[k]);
    return TS_RESTART_OK;
}

/* The mt19937 state (ts_mt_state, GSL's layout): 624 words of 32 significant bits and a position in
 * [0, 624]. A state outside that would make the draws read out of bounds or return numbers >= 1. */
static const char *check_rng_state(const char *name, const uint8_t *state, size_t size)
{
    if (strcmp(name, "mt19937") != 0 || size != sizeof(ts_mt_state)) return NULL;
    ts_mt_state s;
    memcpy(&s, state, sizeof s);
    if (s.mti < 0 || s.mti > TS_MT_N) return "position out of range";
    for (int k = 0; k < TS_MT_N; k++)
        if (s.mt[k] > 0xffffffffUL) return "word out of range";
    return NULL;
}

static int decode(const rd *r, const sect *S, ts_vesicle *v, ts_rng *rng, ts_restart_meta *meta, elist *l)
{
    /* META */
    l->n = 0;
    meta_entries(l, meta);
    int rc = r_entries(r, "META", S[S_META].p, S[S_META].len, l);
    if (rc) return rc;
    if (meta->next_iteration < 0 || meta->next_sweep < 0 || meta->inititer < 0)
        return refuse(r, "section META: negative iteration, sweep or inititer");

    /* TAPE */
    if (memchr(S[S_TAPE].p, 0, S[S_TAPE].len))
        return refuse(r, "section TAPE: the tape text contains a NUL byte");
    meta->tape_text = copy_bytes(S[S_TAPE].p, S[S_TAPE].len);
    if (!meta->tape_text) return no_memory(r);

    /* PARM */
    ts_params p;
    ts_params_defaults(&p);
    l->n = 0;
    param_entries(l, &p);
    rc = r_entries(r, "PARM", S[S_PARM].p, S[S_PARM].len, l);
    if (rc) return rc;
    if (p.nshell < 1) return refuse(r, "section PARM: nshell = %d (must be >= 1)", p.nshell);
    if ((int)p.scheme < 0 || (int)p.scheme > TS_SCHEME_LAST)
        return refuse(r, "section PARM: scheme = %d is not a known curvature scheme (0 to %d)", (int)p.scheme,
                      TS_SCHEME_LAST);
    if (!(p.dmax > 0) || !(p.stepsize >= 0))
        return refuse(r, "section PARM: dmax = %g, stepsize = %g are not usable", p.dmax, p.stepsize);
    if (p.nconversions < 0 || p.nconversions > TS_MAX_CONVERSIONS)
        return refuse(r, "section PARM: nconversions = %d (at most %d)", p.nconversions, TS_MAX_CONVERSIONS);
    for (int k = 0; k < p.nconversions; k++) {
        const ts_conversion *cv = &p.conversion[k];
        int ns = p.nspecies ? p.nspecies : 2;
        if (cv->from < 0 || cv->from >= ns || cv->to < 0 || cv->to >= ns ||
            !(cv->fraction >= 0 && cv->fraction <= 1))
            return refuse(r, "section PARM: conversion %d (species %d to %d, fraction %g) is not usable", k,
                          cv->from, cv->to, cv->fraction);
    }
    int bad_species = -1;
    const char *why = ts_params_check_species(&p, &bad_species);
    if (why) {
        if (bad_species >= 0) return refuse(r, "section PARM: species %d: %s", bad_species, why);
        return refuse(r, "section PARM: %s", why);
    }
    const char *bad_key = ts_params_check_globals(&p);
    if (bad_key)
        return refuse(r, "section PARM: %s is out of range (not finite, beyond +-%g, or outside the range of "
                         "docs/tape.md)", bad_key, TS_PARAM_MAX);

    /* MESH: counts, then exact size, then allocation */
    const uint8_t *mp = S[S_MESH].p;
    size_t ml = S[S_MESH].len;
    if (ml < 12) return refuse(r, "section MESH: shorter than its counts (%zu bytes)", ml);
    int32_t nv = as_i32((uint32_t)get_le(mp, 4)), nb = as_i32((uint32_t)get_le(mp + 4, 4)),
            nt = as_i32((uint32_t)get_le(mp + 8, 4));
    if (nv < 4 || nv > MAX_NV)
        return refuse(r, "section MESH: %" PRId32 " vertices (must be between 4 and %d)", nv, MAX_NV);
    if (nb != 3 * (nv - 2) || nt != 2 * (nv - 2))
        return refuse(r,
                      "section MESH: inconsistent counts nv = %" PRId32 ", nb = %" PRId32 ", nt = %" PRId32
                      " (a closed surface has nb = 3(nv-2), nt = 2(nv-2))",
                      nv, nb, nt);
    const size_t unv = (size_t)nv, unb = (size_t)nb, unt = (size_t)nt;
    const size_t want = 12 + unv * (24 + 4 + 8 * TS_MAX_VALENCE) + unb * 8 + unt * 12;
    if (ml != want)
        return refuse(r, "section MESH: %zu payload bytes, but %" PRId32 " vertices need %zu", ml, nv, want);
    const size_t vwant = unv * (2 + 6 * 8 + 24);
    if (S[S_VPRP].len != vwant)
        return refuse(r, "section VPRP: %zu payload bytes, but %" PRId32 " vertices need %zu", S[S_VPRP].len,
                      nv, vwant);
    if (ts_vesicle_alloc(v, &p, nv) != 0) return no_memory(r);
    ts_mesh *m = &v->m;
    const uint8_t *o = mp + 12;
    r_f64s(o, &m->x[0][0], 3 * unv);
    o += 24 * unv;
    r_i32s(o, m->nn, unv);
    o += 4 * unv;
    r_i32s(o, &m->ring[0][0], TS_MAX_VALENCE * unv);
    o += 4 * TS_MAX_VALENCE * unv;
    r_i32s(o, &m->star[0][0], TS_MAX_VALENCE * unv);
    o += 4 * TS_MAX_VALENCE * unv;
    r_i32s(o, &m->bond[0][0], 2 * unb);
    o += 8 * unb;
    r_i32s(o, &m->tri[0][0], 3 * unt);
    for (size_t i = 0; i < 3 * unv; i++)
        if (!isfinite((&m->x[0][0])[i]) || fabs((&m->x[0][0])[i]) > 1e12)
            return refuse(r, "section MESH: vertex %zu has a non-finite or absurd position", i / 3);
    for (size_t i = 0; i < unv; i++) {
        if (m->nn[i] < TS_MIN_VALENCE || m->nn[i] > TS_MAX_VALENCE)
            return refuse(r, "section MESH: vertex %zu has %" PRId32 " neighbours (allowed %d-%d)", i,
                          m->nn[i], TS_MIN_VALENCE, TS_MAX_VALENCE);
        /* unused row entries are kept verbatim (they are stale copies), but must be indices or -1 */
        for (int j = 0; j < TS_MAX_VALENCE; j++) {
            if (m->ring[i][j] < -1 || m->ring[i][j] >= nv)
                return refuse(r, "section MESH: vertex %zu: ring entry %d = %" PRId32 " is out of range", i,
                              j, m->ring[i][j]);
            if (m->star[i][j] < -1 || m->star[i][j] >= nt)
                return refuse(r, "section MESH: vertex %zu: star entry %d = %" PRId32 " is out of range", i,
                              j, m->star[i][j]);
        }
    }
    for (size_t k = 0; k < 2 * unb; k++)
        if ((&m->bond[0][0])[k] < 0 || (&m->bond[0][0])[k] >= nv)
            return refuse(r, "section MESH: bond %zu has an end out of range", k / 2);
    for (size_t k = 0; k < 3 * unt; k++)
        if ((&m->tri[0][0])[k] < 0 || (&m->tri[0][0])[k] >= nv)
            return refuse(r, "section MESH: triangle %zu has a corner out of range", k / 3);
    const char *mwhy = NULL;
    if (ts_mesh_validate(m, &mwhy) != 0)
        return refuse(r, "section MESH: the mesh is not a valid closed triangulation: %s", mwhy);

    /* VPRP */
    o = S[S_VPRP].p;
    memcpy(v->species, o, unv);
    memcpy(v->type, o + unv, unv);
    o += 2 * unv;
    const size_t rec = TS_VREC_STRIDE;
    double *arrays[6] = {&v->vr[0].c0, v->w, v->f, &v->vr[0].kappa, v->kappa2, v->adw};
    const size_t stride[6] = {rec, 1, 1, rec, 1, 1};
    for (int k = 0; k < 6; k++) {
        r_f64s_every(o, arrays[k], unv, stride[k]);
        o += 8 * unv;
    }
    r_f64s(o, &v->fdir[0][0], 3 * unv);
    for (size_t i = 0; i < unv; i++) {
        if (v->species[i] >= v->p.nspecies)
            return refuse(r, "section VPRP: vertex %zu has species %d, but there are %d", i, v->species[i],
                          v->p.nspecies);
        bool fin = isfinite(v->fdir[i][0]) && isfinite(v->fdir[i][1]) && isfinite(v->fdir[i][2]);
        for (int k = 0; k < 6; k++) fin = fin && isfinite(arrays[k][i * stride[k]]);
        if (!fin) return refuse(r, "section VPRP: vertex %zu has a non-finite property", i);
        static const char *const pname[6] = {"c0", "w", "F", "bending modulus", "kappa2", "adhesion strength"};
        for (int k = 0; k < 6; k++)
            if (fabs(arrays[k][i * stride[k]]) > TS_PARAM_MAX)
                return refuse(r, "section VPRP: vertex %zu has %s = %g, beyond +-%g", i, pname[k],
                              arrays[k][i * stride[k]], TS_PARAM_MAX);
        if (v->vr[i].kappa < 0)
            return refuse(r, "section VPRP: vertex %zu has a negative bending modulus (%g)", i, v->vr[i].kappa);
    }

    /* VSTA */
    vsta st;
    l->n = 0;
    vsta_entries(l, &st);
    rc = r_entries(r, "VSTA", S[S_VSTA].p, S[S_VSTA].len, l);
    if (rc) return rc;

    /* CNTR */
    ts_counters c1, c2;
    memset(&c1, 0, sizeof c1); /* optional records (later outcomes) default to 0 */
    memset(&c2, 0, sizeof c2);
    l->n = 0;
    counter_entries(l, &c1, "count");
    counter_entries(l, &c2, "iteration_start");
    rc = r_entries(r, "CNTR", S[S_CNTR].p, S[S_CNTR].len, l);
    if (rc) return rc;

    /* RNG_ */
    cur c = {S[S_RNG].p, S[S_RNG].len, 0};
    uint32_t nl;
    const uint8_t *gname, *state;
    uint8_t wordsize, order;
    uint64_t ssize;
    if (!c_u32(&c, &nl) || nl > 256 || !c_take(&c, nl, &gname) || !c_u8(&c, &wordsize) || !c_u8(&c, &order) ||
        !c_u64(&c, &ssize) || ssize != c.n - c.off || !c_take(&c, (size_t)ssize, &state))
        return refuse(r, "section RNG_: malformed generator record");
    char gn[257];
    memcpy(gn, gname, nl);
    gn[nl] = 0;
    if (memchr(gname, 0, nl) || strcmp(gn, ts_rng_name(rng)) != 0)
        return refuse(r, "section RNG_: the state is of generator '%s', this program uses '%s'", gn,
                      ts_rng_name(rng));
    if (wordsize != sizeof(unsigned long) || order != host_byte_order())
        return refuse(
            r,
            "section RNG_: the generator state was saved on a host with %u-byte words and %s byte order; "
            "this one has %u-byte words and %s byte order",
            wordsize,
            order == 1   ? "little-endian"
            : order == 2 ? "big-endian"
                         : "unknown",
            (unsigned)sizeof(unsigned long), host_byte_order() == 1 ? "little-endian" : "big-endian");
    if (ssize != ts_rng_state_size(rng))
        return refuse(r, "section RNG_: generator state of %llu bytes, expected %zu",
                      (unsigned long long)ssize, ts_rng_state_size(rng));
    const char *rwhy = check_rng_state(gn, state, (size_t)ssize);
    if (rwhy) return refuse(r, "section RNG_: invalid generator state (%s)", rwhy);

    /* FRMS */
    c = (cur){S[S_FRMS].p, S[S_FRMS].len, 0};
    uint64_t nf;
    if (!c_u64(&c, &nf) || nf > (c.n - c.off) / 12) return refuse(r, "section FRMS: malformed frame count");
    if (nf) {
        meta->frame_name = calloc((size_t)nf, sizeof(char *));
        meta->frame_step = calloc((size_t)nf, sizeof(long));
        if (!meta->frame_name || !meta->frame_step) return no_memory(r);
    }
    for (uint64_t k = 0; k < nf; k++) {
        uint64_t step;
        uint32_t len;
        const uint8_t *fn;
        if (!c_u64(&c, &step) || !c_u32(&c, &len) || len == 0 || len > MAX_FRAME_NAME ||
            !c_take(&c, len, &fn) || memchr(fn, 0, len))
            return refuse(r, "section FRMS: malformed frame %llu", (unsigned long long)k);
        int64_t st64 = as_i64(step);
        if (st64 < LONG_MIN || st64 > LONG_MAX)
            return refuse(r, "section FRMS: frame %llu: step out of range", (unsigned long long)k);
        meta->frame_name[k] = copy_bytes(fn, len);
        if (!meta->frame_name[k]) return no_memory(r);
        meta->frame_step[k] = (long)st64;
        meta->nframes = (size_t)k + 1;
    }
    if (c.off != c.n) return refuse(r, "section FRMS: %zu stray bytes after the frames", c.n - c.off);

    /* Caches from the state, then the stored running totals (which carry the rounding history of the
     * incremental updates, so that a checkpoint inside an iteration continues bit for bit). */
    v->V0 = st.V0;
    v->A0 = st.A0;
    v->epsvol = st.epsvol;
    v->epsarea = st.epsarea;
    v->stretch_a0 = st.stretch_a0;
    v->count = c1;
    meta->iteration_start = c2;
    if (ts_vesicle_refresh(v) != 0) return no_memory(r);
    double fscale = 1.0;
    for (size_t i = 0; i < unv; i++) fscale += fabs(v->f[i]);
    if (!(fabs(st.volume - v->volume) <= 1e-6 * (1.0 + fabs(v->volume))) ||
        !(fabs(st.total_area - v->total_area) <= 1e-6 * (1.0 + fabs(v->total_area))) ||
        !(fabs(st.fz_total - v->fz_total) <= 1e-6 * fscale))
        return refuse(
            r,
            "section VSTA: the stored totals (V = %.17g, A = %.17g, Fz = %.17g) disagree with those "
            "recomputed from the mesh (V = %.17g, A = %.17g, Fz = %.17g)",
            st.volume, st.total_area, st.fz_total, v->volume, v->total_area, v->fz_total);
    v->volume = st.volume;
    v->total_area = st.total_area;
    v->fz_total = st.fz_total;

    /* last: nothing below can fail, so rng changes only on success */
    if (ts_rng_set_state(rng, state, (size_t)ssize) != 0)
        return refuse(r, "section RNG_: generator state rejected");
    return TS_RESTART_OK;
}

int ts_restart_read_mem(const void *buf, size_t len, const char *name, ts_vesicle *v, ts_rng *rng,
                        ts_restart_meta *meta, FILE *err)
{
    rd r = {err, name ? name : "(memory)"};
    memset(v, 0, sizeof *v);
    memset(meta, 0, sizeof *meta);
    sect S[S_COUNT];
    memset(S, 0, sizeof S);
    int rc = scan(&r, buf ? buf : (const void *)"", buf ? len : 0, S);
    if (rc) return rc;
    elist *l = calloc(1, sizeof *l);
    if (!l) return no_memory(&r);
    rc = decode(&r, S, v, rng, meta, l);
    free(l);
    if (rc) {
        ts_vesicle_free(v);
        ts_restart_meta_clear(meta);
    }
    return rc;
}

int ts_restart_read(const char *path, ts_vesicle *v, ts_rng *rng, ts_restart_meta *meta, FILE *err)
{
    memset(v, 0, sizeof *v);
    memset(meta, 0, sizeof *meta);
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        report(err, path, "cannot open the restart file: %s", strerror(errno));
        return TS_RESTART_EIO;
    }
    uint8_t *buf = NULL;
    size_t n = 0, cap = 0;
    int rc = TS_RESTART_OK;
    for (;;) {
        if (cap - n < 65536) {
            size_t nc = cap ? 2 * cap : 1u << 20;
            uint8_t *nb = nc > cap ? realloc(buf, nc) : NULL;
            if (!nb) {
                rc = TS_RESTART_ENOMEM;
                report(err, path, "cannot read the restart file: out of memory");
                break;
            }
            buf = nb;
            cap = nc;
        }
        size_t k = fread(buf + n, 1, cap - n, fp);
        n += k;
        if (k == 0) {
            if (ferror(fp)) {
                rc = TS_RESTART_EIO;
                report(err, path, "cannot read the restart file: %s", strerror(errno));
            }
            break;
        }
    }
    fclose(fp);
    if (rc == TS_RESTART_OK) rc = ts_restart_read_mem(buf, n, path, v, rng, meta, err);
    free(buf);
    return rc;
}
