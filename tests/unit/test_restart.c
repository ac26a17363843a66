/* SPDX-License-Identifier: GPL-3.0-or-later
 * Restart file: a round trip restores every stored array bit for bit and every cache after refresh;
 * a restored run continues bit for bit (at an iteration boundary and inside one); the file is written
 * crash-safely with the previous one kept as .prev; truncated, corrupt, wrong-version, foreign (the
 * field's raw dump.bin), empty, missing and inconsistent files are refused with messages that say why,
 * never a crash and never a partial load. */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <zlib.h>

#include "harness.h"
#include "restart.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

/* ---- helpers ------------------------------------------------------------------------------------ */

typedef struct run {
    ts_vesicle v;
    ts_rng *rng;
    ts_restart_meta meta;
} run;

typedef enum { PASSIVE, ACTIVE, CONSTRAINED, VICSEK } flavour;

/* A vesicle as the run loop has it after `sweeps` sweeps (and ts_center if center). */
static int make_run(run *r, int nshell, flavour fl, int sweeps, bool center, uint64_t seed)
{
    memset(r, 0, sizeof *r);
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = nshell;
    p.ncmc = nshell * nshell;
    p.c0 = 0.8;
    p.w = 1.2;
    p.f = fl == PASSIVE ? 0.0 : 1.5;
    p.kappa = 20;
    p.seed = seed;
    p.mcsweeps = sweeps;
    if (fl == CONSTRAINED) {
        p.constvol = 2;
        p.constarea = 2;
        p.pressure_on = true;
        p.pressure = 0.1;
        p.stretch_on = true;
        p.xkA0 = 2.0;
        p.nconversions = 1;
        p.conversion[0] = (ts_conversion){.from = 1, .to = 0, .fraction = 0.25, .at_iteration = 5};
    }
    if (fl == VICSEK) {
        p.force_model = TS_FORCE_VICSEK;
        p.vicsek_strength = 0.5;
        p.vicsek_radius = 3.0;
    }
    r->rng = ts_rng_create(seed);
    if (!r->rng) return -1;
    if (ts_vesicle_create(&r->v, &p, r->rng) != 0) return -1;
    if (ts_center(&r->v) != 0) return -1;
    ts_vesicle_set_targets(&r->v);
    r->meta.seed = seed;
    r->meta.inititer = 1;
    r->meta.tape_text = malloc(64);
    if (!r->meta.tape_text) return -1;
    snprintf(r->meta.tape_text, 64, "nshell=%d\n# a tape with \"quotes\" & <xml>\n", nshell);
    for (int s = 0; s < sweeps; s++) ts_sweep(&r->v, r->rng);
    if (center && ts_center(&r->v) != 0) return -1;
    r->meta.next_iteration = 3;
    r->meta.next_sweep = center ? 0 : 2;
    r->meta.sweeps_done = (uint64_t)sweeps;
    r->meta.iteration_start = r->v.count;
    r->meta.iteration_start.vertex_attempts -= 1;
    if (ts_restart_meta_add_frame(&r->meta, "timestep_000000.vtu", 0) != 0) return -1;
    if (ts_restart_meta_add_frame(&r->meta, "timestep_000001.vtu", 1) != 0) return -1;
    return 0;
}

static void free_run(run *r)
{
    ts_vesicle_free(&r->v);
    ts_rng_destroy(r->rng);
    ts_restart_meta_clear(&r->meta);
}

static int encode(const run *r, uint8_t **buf, size_t *len)
{
    return ts_restart_encode(&r->v, r->rng, &r->meta, buf, len);
}

/* A message sink: messages go to a temporary file and are read back. */
typedef struct sink {
    FILE *fp;
    char text[4096];
} sink;

static FILE *sink_open(sink *s)
{
    s->fp = tmpfile();
    s->text[0] = 0;
    return s->fp;
}

static const char *sink_text(sink *s)
{
    if (!s->fp) return "";
    fflush(s->fp);
    rewind(s->fp);
    size_t n = fread(s->text, 1, sizeof s->text - 1, s->fp);
    s->text[n] = 0;
    fclose(s->fp);
    s->fp = NULL;
    return s->text;
}

static bool zeroed(const ts_vesicle *v)
{
    static const ts_vesicle zero;
    return memcmp(v, &zero, sizeof zero) == 0;
}

static bool meta_zeroed(const ts_restart_meta *m)
{
    static const ts_restart_meta zero;
    return memcmp(m, &zero, sizeof zero) == 0;
}

/* Read buf; return the code and copy the message into msg. */
static int read_buf(const uint8_t *buf, size_t len, char *msg, size_t msgsize)
{
    ts_vesicle v;
    ts_restart_meta m;
    ts_rng *rng = ts_rng_create(1);
    sink s;
    int rc = ts_restart_read_mem(buf, len, "test.bin", &v, rng, &m, sink_open(&s));
    snprintf(msg, msgsize, "%s", sink_text(&s));
    if (rc != TS_RESTART_OK) {
        CHECK_MSG(zeroed(&v), "vesicle not zeroed after refusal (rc %d)", rc);
        CHECK_MSG(meta_zeroed(&m), "meta not zeroed after refusal (rc %d)", rc);
    }
    ts_vesicle_free(&v);
    ts_restart_meta_clear(&m);
    ts_rng_destroy(rng);
    return rc;
}

static uint64_t le(const uint8_t *p, int n)
{
    uint64_t x = 0;
    for (int k = 0; k < n; k++) x |= (uint64_t)p[k] << (8 * k);
    return x;
}

static void put_le(uint8_t *p, uint64_t x, int n)
{
    for (int k = 0; k < n; k++) p[k] = (uint8_t)(x >> (8 * k));
}

/* Offset of section tag in buf (its tag byte), payload length in *plen; -1 if absent. */
static long find_section(const uint8_t *buf, size_t len, const char *tag, size_t *plen)
{
    size_t off = 20;
    while (off + 16 <= len) {
        size_t pl = (size_t)le(buf + off + 4, 8);
        if (memcmp(buf + off, tag, 4) == 0) {
            *plen = pl;
            return (long)off;
        }
        off += 16 + pl;
    }
    return -1;
}

static void fix_crc(uint8_t *buf, size_t off)
{
    size_t pl = (size_t)le(buf + off + 4, 8);
    put_le(buf + off + 12 + pl, crc32(0, buf + off, (uInt)(12 + pl)), 4);
}

/* Position of the value of record `name` in section tag (after its kind byte), or -1. */
static long find_record(const uint8_t *buf, size_t len, const char *tag, const char *name)
{
    size_t pl;
    long off = find_section(buf, len, tag, &pl);
    if (off < 0) return -1;
    size_t p = (size_t)off + 12, end = p + pl, n = strlen(name);
    while (p < end) {
        size_t nl = buf[p];
        char kind = (char)buf[p + 1 + nl];
        if (nl == n && memcmp(buf + p + 1, name, n) == 0) return (long)(p + 2 + nl);
        size_t vl = kind == 's' ? 4 + (size_t)le(buf + p + 2 + nl, 4) : 8;
        p += 2 + nl + vl;
    }
    return -1;
}

#define SAME(a, b, n) (memcmp((a), (b), (n)) == 0)

/* Every stored array, every cache and every scalar, bit for bit. */
static int same_state(const ts_vesicle *a, const ts_vesicle *b)
{
    const size_t nv = (size_t)a->m.nv, nt = (size_t)a->m.nt, nb = (size_t)a->m.nb;
    if (a->m.nv != b->m.nv || a->m.nb != b->m.nb || a->m.nt != b->m.nt) return 1;
    if (!SAME(a->m.x, b->m.x, 24 * nv)) return 2;
    if (!SAME(a->m.nn, b->m.nn, 4 * nv)) return 3;
    if (!SAME(a->m.ring, b->m.ring, sizeof *a->m.ring * nv)) return 4;
    if (!SAME(a->m.star, b->m.star, sizeof *a->m.star * nv)) return 5;
    if (!SAME(a->m.bond, b->m.bond, 8 * nb)) return 6;
    if (!SAME(a->m.tri, b->m.tri, 12 * nt)) return 7;
    if (!SAME(a->species, b->species, nv) || !SAME(a->type, b->type, nv)) return 8;
    if (!SAME(a->w, b->w, 8 * nv) || !SAME(a->f, b->f, 8 * nv)) return 9;
    if (!SAME(a->kappa2, b->kappa2, 8 * nv) || !SAME(a->adw, b->adw, 8 * nv)) return 10;
    if (!SAME(a->fdir, b->fdir, 24 * nv)) return 11;
    if (!SAME(a->gauss, b->gauss, 8 * nv)) return 12;
    /* the vertex records: c0 and kappa, area, curv, normal and ebend */
    if (!SAME(a->vr, b->vr, sizeof *a->vr * nv) || !SAME(a->eadh, b->eadh, 8 * nv)) return 13;
    if (!SAME(a->tnormal, b->tnormal, 24 * nt) || !SAME(a->tarea, b->tarea, 8 * nt) ||
        !SAME(a->tvol, b->tvol, 8 * nt))
        return 14;
    if (!SAME(a->tangle, b->tangle, 24 * nt) ||
        !SAME(a->estretch, b->estretch, 8 * nt) || !SAME(a->tfix, b->tfix, 128 * nt) || !SAME(a->vfix, b->vfix, 64 * nv))
        return 15;
    if (!SAME(a->ebind, b->ebind, 8 * nb)) return 16;
    if (!SAME(&a->volume, &b->volume, 8) || !SAME(&a->total_area, &b->total_area, 8)) return 17;
    if (!SAME(&a->V0, &b->V0, 8) || !SAME(&a->A0, &b->A0, 8) || !SAME(&a->epsvol, &b->epsvol, 8) ||
        !SAME(&a->epsarea, &b->epsarea, 8) || !SAME(&a->stretch_a0, &b->stretch_a0, 8) ||
        !SAME(&a->fz_total, &b->fz_total, 8))
        return 18;
    if (!SAME(&a->count, &b->count, sizeof a->count)) return 19;
    if (a->p.nshell != b->p.nshell || a->p.nspecies != b->p.nspecies || a->p.seed != b->p.seed ||
        !SAME(&a->p.dmax, &b->p.dmax, 8) || !SAME(&a->p.species[1].c0, &b->p.species[1].c0, 8))
        return 20;
    return 0;
}

static bool same_draws(ts_rng *a, ts_rng *b, int n)
{
    for (int i = 0; i < n; i++)
        if (ts_rng_uniform_int(a, 1u << 30) != ts_rng_uniform_int(b, 1u << 30)) return false;
    return true;
}

static char *temp_dir(void)
{
    char tmpl[] = "restart_test_XXXXXX";
    char *d = mkdtemp(tmpl);
    if (!d) return NULL;
    char *c = malloc(strlen(d) + 1);
    if (c) strcpy(c, d);
    return c;
}

static char *path_in(const char *dir, const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *p = malloc(n);
    if (p) snprintf(p, n, "%s/%s", dir, name);
    return p;
}

static uint8_t *slurp(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    rewind(fp);
    uint8_t *b = malloc(n > 0 ? (size_t)n : 1);
    if (b && fread(b, 1, (size_t)n, fp) != (size_t)n) {
        free(b);
        b = NULL;
    }
    fclose(fp);
    *len = (size_t)n;
    return b;
}

static void remove_dir(const char *dir, const char *const *names)
{
    for (int i = 0; names[i]; i++) {
        char *p = path_in(dir, names[i]);
        if (p) remove(p);
        free(p);
    }
    rmdir(dir);
}

/* ---- round trip and continuation ---------------------------------------------------------------- */

static void roundtrip_bit_identical(void)
{
    run a;
    CHECK(make_run(&a, 4, ACTIVE, 20, true, 4242) == 0);
    char *dir = temp_dir();
    CHECK(dir != NULL);
    if (!dir) return;
    char *path = path_in(dir, "dump.bin");
    sink s;
    CHECK(ts_restart_write(path, &a.v, a.rng, &a.meta, sink_open(&s)) == TS_RESTART_OK);
    CHECK_MSG(sink_text(&s)[0] == 0, "unexpected message: %s", s.text);

    run b = {0};
    b.rng = ts_rng_create(999);
    int rc = ts_restart_read(path, &b.v, b.rng, &b.meta, sink_open(&s));
    CHECK_MSG(rc == TS_RESTART_OK, "rc %d: %s", rc, sink_text(&s));
    if (rc == TS_RESTART_OK) {
        sink_text(&s);
        int d = same_state(&a.v, &b.v);
        CHECK_MSG(d == 0, "restored state differs (part %d)", d);
        /* at an iteration boundary the recomputed totals are bit-identical to the running ones */
        double V = b.v.volume, A = b.v.total_area, F = b.v.fz_total;
        CHECK(ts_vesicle_refresh(&b.v) == 0);
        CHECK(SAME(&V, &b.v.volume, 8) && SAME(&A, &b.v.total_area, 8) && SAME(&F, &b.v.fz_total, 8));
        d = same_state(&a.v, &b.v);
        CHECK_MSG(d == 0, "state differs after a second refresh (part %d)", d);
        CHECK(SAME(&a.v.p, &b.v.p, offsetof(ts_params, species))); /* scalar head of the parameters */
        CHECK(b.meta.next_iteration == 3 && b.meta.next_sweep == 0 && b.meta.sweeps_done == 20);
        CHECK(b.meta.inititer == 1 && b.meta.seed == 4242);
        CHECK(b.meta.tape_text && strcmp(b.meta.tape_text, a.meta.tape_text) == 0);
        CHECK(SAME(&b.meta.iteration_start, &a.meta.iteration_start, sizeof(ts_counters)));
        CHECK(b.meta.nframes == 2 && strcmp(b.meta.frame_name[1], "timestep_000001.vtu") == 0 &&
              b.meta.frame_step[1] == 1);
        CHECK(b.meta.writer && strncmp(b.meta.writer, "trisurf ", 8) == 0);
        CHECK(same_draws(a.rng, b.rng, 1) == true);
        /* re-encoding the restored state gives the same bytes (covers every parameter and record) */
        uint8_t *x = NULL, *y = NULL;
        size_t nx = 0, ny = 0;
        CHECK(encode(&a, &x, &nx) == 0);
        CHECK(encode(&b, &y, &ny) == 0);
        CHECK(nx == ny && x && y && memcmp(x, y, nx) == 0);
        size_t nf;
        uint8_t *f = slurp(path, &nf);
        CHECK(f != NULL);
        CHECK(f && nf > 0);
        free(f);
        free(x);
        free(y);
    }
    free_run(&b);
    free_run(&a);
    const char *names[] = {"dump.bin", "dump.bin.prev", "dump.bin.tmp", NULL};
    remove_dir(dir, names);
    free(path);
    free(dir);
}

/* K sweeps on the original and on a copy restored from its restart file: bit-identical. */
static void check_continuation(flavour fl, bool center, const char *what)
{
    run a;
    CHECK_MSG(make_run(&a, 4, fl, 15, center, 77) == 0, "%s", what);
    uint8_t *buf = NULL;
    size_t len = 0;
    CHECK(encode(&a, &buf, &len) == 0);
    run b = {0};
    b.rng = ts_rng_create(1);
    sink s;
    int rc = ts_restart_read_mem(buf, len, what, &b.v, b.rng, &b.meta, sink_open(&s));
    CHECK_MSG(rc == TS_RESTART_OK, "%s: rc %d: %s", what, rc, sink_text(&s));
    if (rc == TS_RESTART_OK) {
        sink_text(&s);
        int d = same_state(&a.v, &b.v);
        CHECK_MSG(d == 0, "%s: restored state differs (part %d)", what, d);
        for (int k = 0; k < 12; k++) {
            ts_sweep(&a.v, a.rng);
            ts_sweep(&b.v, b.rng);
            if (k % 4 == 3) {
                CHECK(ts_center(&a.v) == 0);
                CHECK(ts_center(&b.v) == 0);
            }
        }
        d = same_state(&a.v, &b.v);
        CHECK_MSG(d == 0, "%s: continued state differs (part %d)", what, d);
        CHECK_MSG(same_draws(a.rng, b.rng, 10), "%s: generators differ", what);
        CHECK(a.v.count.vertex_attempts > 0);
    }
    free(buf);
    free_run(&b);
    free_run(&a);
}

static void continuation_bit_exact(void)
{
    check_continuation(PASSIVE, true, "passive");
    check_continuation(ACTIVE, true, "active");
    check_continuation(CONSTRAINED, true, "constrained");
    check_continuation(VICSEK, true, "vicsek");
}

/* A checkpoint taken inside an iteration (no ts_center before it, as on a signal): the stored running
 * totals carry the incremental rounding, so the continuation is still bit-exact. */
static void continuation_inside_iteration(void)
{
    check_continuation(ACTIVE, false, "active, inside an iteration");
    check_continuation(CONSTRAINED, false, "constrained, inside an iteration");
}

/* ---- refusals ------------------------------------------------------------------------------------ */

static void truncated_everywhere(void)
{
    run a;
    CHECK(make_run(&a, 2, ACTIVE, 3, true, 5) == 0);
    uint8_t *buf = NULL;
    size_t len = 0;
    CHECK(encode(&a, &buf, &len) == 0);
    char msg[4096];
    CHECK(read_buf(buf, len, msg, sizeof msg) == TS_RESTART_OK);
    int bad = 0;
    for (size_t cut = 0; cut < len && buf; cut++) {
        int rc = read_buf(buf, cut, msg, sizeof msg);
        bool ok =
            rc == TS_RESTART_REFUSED && strstr(msg, cut ? "truncated" : "empty") && strstr(msg, "test.bin");
        if (!ok && bad++ < 5) CHECK_MSG(ok, "cut at %zu of %zu: rc %d: %s", cut, len, rc, msg);
    }
    CHECK_MSG(bad == 0, "%d cuts not refused as truncated", bad);
    /* and a few cuts of a larger file, with their messages */
    free(buf);
    free_run(&a);
    CHECK(make_run(&a, 4, ACTIVE, 3, true, 5) == 0);
    CHECK(encode(&a, &buf, &len) == 0);
    for (size_t cut = 1; cut < len && buf; cut += 97) {
        int rc = read_buf(buf, cut, msg, sizeof msg);
        CHECK_MSG(rc == TS_RESTART_REFUSED && strstr(msg, "truncated"), "cut at %zu: rc %d: %s", cut, rc,
                  msg);
    }
    size_t pl;
    long off = find_section(buf, len, "MESH", &pl);
    CHECK(off > 0);
    read_buf(buf, (size_t)off + 100, msg, sizeof msg);
    CHECK_MSG(strstr(msg, "section MESH") != NULL, "%s", msg);
    off = find_section(buf, len, "END_", &pl);
    read_buf(buf, (size_t)off, msg, sizeof msg);
    CHECK_MSG(strstr(msg, "before the END_ section") != NULL, "%s", msg);
    free(buf);
    free_run(&a);
}

static void flipped_byte_each_section(void)
{
    run a;
    CHECK(make_run(&a, 2, ACTIVE, 3, true, 6) == 0);
    uint8_t *buf = NULL;
    size_t len = 0;
    CHECK(encode(&a, &buf, &len) == 0);
    const char *tags[] = {"META", "TAPE", "PARM", "MESH", "VPRP", "VSTA", "CNTR", "RNG_", "FRMS", "END_"};
    char msg[4096], want[64];
    for (int t = 0; t < 10 && buf; t++) {
        size_t pl;
        long off = find_section(buf, len, tags[t], &pl);
        CHECK_MSG(off > 0, "section %s not found", tags[t]);
        if (off <= 0) continue;
        /* a payload byte (the CRC itself for the empty END_), then a byte of the length's high half */
        size_t at[2] = {pl ? (size_t)off + 12 + pl / 2 : (size_t)off + 12, (size_t)off + 10};
        for (int k = 0; k < 2; k++) {
            buf[at[k]] ^= 0x20;
            int rc = read_buf(buf, len, msg, sizeof msg);
            snprintf(want, sizeof want, k == 0 ? "CRC mismatch in section %s" : "section %s", tags[t]);
            CHECK_MSG(rc == TS_RESTART_REFUSED && strstr(msg, want), "flip in %s at %zu: rc %d: %s", tags[t],
                      at[k], rc, msg);
            buf[at[k]] ^= 0x20;
        }
    }
    buf[18] ^= 1; /* the header CRC */
    CHECK(read_buf(buf, len, msg, sizeof msg) == TS_RESTART_REFUSED &&
          strstr(msg, "CRC mismatch in the header"));
    buf[18] ^= 1;
    CHECK(read_buf(buf, len, msg, sizeof msg) == TS_RESTART_OK);
    free(buf);
    free_run(&a);
}

static void wrong_version_and_magic(void)
{
    run a;
    CHECK(make_run(&a, 1, PASSIVE, 2, true, 7) == 0);
    uint8_t *buf = NULL;
    size_t len = 0;
    CHECK(encode(&a, &buf, &len) == 0);
    char msg[4096];
    if (buf) {
        put_le(buf + 8, 2, 4);
        put_le(buf + 16, crc32(0, buf, 16), 4);
        CHECK(read_buf(buf, len, msg, sizeof msg) == TS_RESTART_REFUSED);
        CHECK_MSG(strstr(msg, "unsupported restart format version: found 2, this program reads version 1"),
                  "%s", msg);
        put_le(buf + 8, 1, 4);
        put_le(buf + 16, crc32(0, buf, 16), 4);
        CHECK(read_buf(buf, len, msg, sizeof msg) == TS_RESTART_OK);
        buf[7] = 'X';
        CHECK(read_buf(buf, len, msg, sizeof msg) == TS_RESTART_REFUSED);
        CHECK_MSG(strstr(msg, "not a trisurf restart file") && strstr(msg, "trisurf-ng"), "%s", msg);
    }
    free(buf);
    free_run(&a);
}

/* The field's dump.bin opens with a raw x86-64 image of its vesicle record: vlist, blist, tlist, clist
 * pointers, unsigned nshell (+4 bytes padding), doubles bending_rigidity, dmax, stepsize, cm[3], volume,
 * a pointer, ... then the vertex records. */
static void field_dump_recognised(void)
{
    uint8_t img[640];
    memset(img, 0, sizeof img);
    const uint64_t ptrs[4] = {0x000055d0c3a2b2a0ull, 0x000055d0c3a2b2c0ull, 0x000055d0c3a2b2e0ull,
                              0x000055d0c3a2b300ull};
    for (int k = 0; k < 4; k++) put_le(img + 8 * k, ptrs[k], 8);
    put_le(img + 32, 10, 4);
    const double d[7] = {20.0, 1.7, 0.15, 0.01, -0.02, 0.003, 1234.5};
    for (int k = 0; k < 7; k++) {
        uint64_t u;
        memcpy(&u, &d[k], 8);
        put_le(img + 40 + 8 * k, u, 8);
    }
    put_le(img + 96, 0x000055d0c3a2b400ull, 8); /* sphHarmonics */
    for (size_t o = 200; o + 8 <= sizeof img; o += 56) put_le(img + o, 0x000055d0c3a30000ull + o, 8);
    char msg[4096];
    CHECK(read_buf(img, sizeof img, msg, sizeof msg) == TS_RESTART_REFUSED);
    CHECK_MSG(strstr(msg, "this looks like a dump.bin written by trisurf-ng (raw memory image); it cannot be "
                          "restored: restart that run with --restore-from-vtk from one of its VTU snapshots"),
              "%s", msg);
    /* any other foreign file: the generic message, which still names the field's dumps */
    const char text[] = "this is a tape, not a restart file\nnshell=5\n";
    CHECK(read_buf((const uint8_t *)text, sizeof text - 1, msg, sizeof msg) == TS_RESTART_REFUSED);
    CHECK_MSG(strstr(msg, "not a trisurf restart file") && strstr(msg, "trisurf-ng"), "%s", msg);
    const char vtu[] = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\">";
    CHECK(read_buf((const uint8_t *)vtu, sizeof vtu - 1, msg, sizeof msg) == TS_RESTART_REFUSED);
    CHECK_MSG(strstr(msg, "--restore-from-vtk"), "%s", msg);
    const uint8_t tiny[3] = {1, 2, 3};
    CHECK(read_buf(tiny, 3, msg, sizeof msg) == TS_RESTART_REFUSED &&
          strstr(msg, "not a trisurf restart file"));
    const uint8_t prefix[5] = {'T', 'S', 'R', 'E', 'S'};
    CHECK(read_buf(prefix, 5, msg, sizeof msg) == TS_RESTART_REFUSED && strstr(msg, "truncated"));
}

static void empty_and_missing(void)
{
    char *dir = temp_dir();
    CHECK(dir != NULL);
    if (!dir) return;
    char *empty = path_in(dir, "empty.bin"), *missing = path_in(dir, "missing.bin");
    FILE *fp = fopen(empty, "wb");
    CHECK(fp != NULL);
    if (fp) fclose(fp);
    ts_vesicle v;
    ts_restart_meta m;
    ts_rng *rng = ts_rng_create(3);
    sink s;
    CHECK(ts_restart_read(empty, &v, rng, &m, sink_open(&s)) == TS_RESTART_REFUSED);
    const char *t = sink_text(&s);
    CHECK_MSG(strstr(t, "empty file") && strstr(t, "empty.bin"), "%s", t);
    CHECK(zeroed(&v) && meta_zeroed(&m));
    CHECK(ts_restart_read(missing, &v, rng, &m, sink_open(&s)) == TS_RESTART_EIO);
    t = sink_text(&s);
    CHECK_MSG(strstr(t, "missing.bin") && strstr(t, "cannot open"), "%s", t);
    CHECK(zeroed(&v) && meta_zeroed(&m));
    ts_rng_destroy(rng);
    const char *names[] = {"empty.bin", NULL};
    remove_dir(dir, names);
    free(empty);
    free(missing);
    free(dir);
}

/* Contents that pass the CRCs (re-computed after the edit) but not the consistency checks. */
typedef void (*edit_fn)(uint8_t *buf, size_t len);

static void check_edit(const uint8_t *orig, size_t len, const char *tag, edit_fn edit, const char *expect)
{
    uint8_t *b = malloc(len);
    if (!b) return;
    memcpy(b, orig, len);
    edit(b, len);
    size_t pl;
    long off = find_section(b, len, tag, &pl);
    if (off > 0) fix_crc(b, (size_t)off);
    ts_vesicle v;
    ts_restart_meta m;
    ts_rng *rng = ts_rng_create(11);
    uint8_t before[8], after[8];
    for (int i = 0; i < 8; i++) before[i] = (uint8_t)ts_rng_uniform_int(rng, 256);
    ts_rng_destroy(rng);
    rng = ts_rng_create(11);
    sink s;
    int rc = ts_restart_read_mem(b, len, "edit.bin", &v, rng, &m, sink_open(&s));
    const char *t = sink_text(&s);
    CHECK_MSG(rc == TS_RESTART_REFUSED && strstr(t, expect), "edit expecting '%s': rc %d: %s", expect, rc, t);
    CHECK(zeroed(&v) && meta_zeroed(&m));
    for (int i = 0; i < 8; i++) after[i] = (uint8_t)ts_rng_uniform_int(rng, 256);
    CHECK_MSG(memcmp(before, after, 8) == 0, "the generator changed on a refused read (%s)", expect);
    ts_rng_destroy(rng);
    free(b);
}

static void edit_ring(uint8_t *b, size_t len)
{
    size_t pl;
    long off = find_section(b, len, "MESH", &pl);
    uint32_t nv = (uint32_t)le(b + off + 12, 4);
    size_t ring = (size_t)off + 12 + 12 + 28 * nv; /* after counts, positions, nn */
    put_le(b + ring + 4, nv + 5, 4);
}

static void edit_ring_swap(uint8_t *b, size_t len)
{
    size_t pl;
    long off = find_section(b, len, "MESH", &pl);
    uint32_t nv = (uint32_t)le(b + off + 12, 4);
    size_t ring = (size_t)off + 12 + 12 + 28 * nv;
    uint8_t t[4];
    memcpy(t, b + ring, 4);
    memcpy(b + ring, b + ring + 4, 4);
    memcpy(b + ring + 4, t, 4);
}

static void edit_position_nan(uint8_t *b, size_t len)
{
    size_t pl;
    long off = find_section(b, len, "MESH", &pl);
    put_le(b + off + 24 + 8, 0x7ff8000000000000ull, 8);
}

static void edit_nv(uint8_t *b, size_t len)
{
    size_t pl;
    long off = find_section(b, len, "MESH", &pl);
    put_le(b + off + 12, 2000000000u, 4);
}

static void edit_species(uint8_t *b, size_t len)
{
    size_t pl;
    long off = find_section(b, len, "VPRP", &pl);
    b[off + 12 + 3] = 7;
}

static void edit_rng_name(uint8_t *b, size_t len)
{
    size_t pl;
    long off = find_section(b, len, "RNG_", &pl);
    b[off + 12 + 4 + 6] = '8'; /* mt19937 -> mt19938 */
}

static void edit_rng_state(uint8_t *b, size_t len)
{
    size_t pl;
    long off = find_section(b, len, "RNG_", &pl);
    size_t state = (size_t)off + 12 + 4 + 7 + 2 + 8;
    put_le(b + state + 624 * sizeof(unsigned long), 100000, 4); /* mti */
}

static void edit_volume(uint8_t *b, size_t len)
{
    long at = find_record(b, len, "VSTA", "volume");
    double x;
    uint64_t u = le(b + at, 8);
    memcpy(&x, &u, 8);
    x *= 1.01;
    memcpy(&u, &x, 8);
    put_le(b + at, u, 8);
}

static void edit_nshell(uint8_t *b, size_t len) { put_le(b + find_record(b, len, "PARM", "nshell"), 0, 8); }

static void edit_bool(uint8_t *b, size_t len) { put_le(b + find_record(b, len, "PARM", "quiet"), 2, 8); }

static void edit_unknown(uint8_t *b, size_t len)
{
    long at = find_record(b, len, "PARM", "nxmax");
    memcpy(b + at - 6, "nqmax", 5);
}

static void edit_kind(uint8_t *b, size_t len)
{
    long at = find_record(b, len, "META", "seed");
    b[at - 1] = 'd';
}

static void edit_duplicate(uint8_t *b, size_t len)
{
    long at = find_record(b, len, "PARM", "nymax");
    memcpy(b + at - 6, "nxmax", 5);
}

static void edit_tape_nul(uint8_t *b, size_t len)
{
    size_t pl;
    long off = find_section(b, len, "TAPE", &pl);
    b[off + 12 + 2] = 0;
}

static void edit_conversion(uint8_t *b, size_t len)
{
    put_le(b + find_record(b, len, "PARM", "conversion.0.to"), 9, 8);
}

static void inconsistent_contents(void)
{
    run a;
    CHECK(make_run(&a, 2, CONSTRAINED, 3, true, 8) == 0);
    uint8_t *buf = NULL;
    size_t len = 0;
    CHECK(encode(&a, &buf, &len) == 0);
    if (buf) {
        check_edit(buf, len, "MESH", edit_ring, "ring entry 1 = ");
        check_edit(buf, len, "MESH", edit_ring_swap, "not a valid closed triangulation");
        check_edit(buf, len, "MESH", edit_position_nan, "non-finite");
        check_edit(buf, len, "MESH", edit_nv, "vertices (must be between 4 and");
        check_edit(buf, len, "VPRP", edit_species, "has species 7");
        check_edit(buf, len, "RNG_", edit_rng_name, "generator 'mt19938'");
        if (sizeof(unsigned long) == 8)
            check_edit(buf, len, "RNG_", edit_rng_state, "invalid generator state");
        check_edit(buf, len, "VSTA", edit_volume, "disagree with those recomputed");
        check_edit(buf, len, "PARM", edit_nshell, "nshell = 0");
        check_edit(buf, len, "PARM", edit_bool, "'quiet' = 2 is not 0 or 1");
        check_edit(buf, len, "PARM", edit_unknown, "unknown field 'nqmax'");
        check_edit(buf, len, "PARM", edit_duplicate, "'nxmax' appears twice");
        check_edit(buf, len, "META", edit_kind, "field 'seed' has kind 'd'");
        check_edit(buf, len, "TAPE", edit_tape_nul, "NUL byte");
        check_edit(buf, len, "PARM", edit_conversion, "conversion 0 (species 1 to 9");
    }
    free(buf);
    free_run(&a);
}

static void edit_scheme(uint8_t *b, size_t len) { put_le(b + find_record(b, len, "PARM", "scheme"), 7, 8); }

/* Remove record `name` from section tag (shifting what follows, fixing the section's length and CRC);
 * returns the new file length, or len if there is no such record. */
static size_t remove_record(uint8_t *b, size_t len, const char *tag, const char *name)
{
    long at = find_record(b, len, tag, name);
    if (at < 0) return len;
    size_t pl = 0;
    long off = find_section(b, len, tag, &pl);
    size_t start = (size_t)at - 2 - strlen(name), n = (size_t)at + 8 - start; /* u8 length, name, kind, value */
    memmove(b + start, b + start + n, len - start - n);
    put_le(b + off + 4, pl - n, 8);
    fix_crc(b, (size_t)off);
    return len - n;
}

/* Records added after format version 1 (prevent_obtuse, the TS_REJ_OBTUSE counters) are optional: a
 * file without them (written before they existed) is read with the defaults. The scheme must be a
 * known one. The curvature scheme and prevent_obtuse survive a round trip. */
static void optional_records(void)
{
    run a;
    CHECK(make_run(&a, 2, ACTIVE, 4, true, 21) == 0);
    a.v.p.scheme = TS_SCHEME_JULICHER;
    a.v.p.prevent_obtuse = true;
    a.v.count.vertex_result[TS_REJ_OBTUSE] = 5;
    a.v.count.flip_result[TS_REJ_OBTUSE] = 6;
    CHECK(ts_vesicle_refresh(&a.v) == 0);
    uint8_t *buf = NULL;
    size_t len = 0;
    CHECK(encode(&a, &buf, &len) == 0);
    if (buf) {
        ts_vesicle v;
        ts_restart_meta m;
        ts_rng *rng = ts_rng_create(1);
        sink s;
        int rc = ts_restart_read_mem(buf, len, "t.bin", &v, rng, &m, sink_open(&s));
        CHECK_MSG(rc == TS_RESTART_OK, "%s", sink_text(&s));
        if (rc == TS_RESTART_OK) {
            CHECK(v.p.scheme == TS_SCHEME_JULICHER && v.p.prevent_obtuse);
            CHECK(v.count.vertex_result[TS_REJ_OBTUSE] == 5 && v.count.flip_result[TS_REJ_OBTUSE] == 6);
            CHECK(v.vr[0].area == a.v.vr[0].area && v.vr[0].curv == a.v.vr[0].curv); /* caches of the scheme */
            ts_vesicle_free(&v);
            ts_restart_meta_clear(&m);
        }
        ts_rng_destroy(rng);

        /* as written before these records existed */
        uint8_t *old = malloc(len);
        if (old) {
            memcpy(old, buf, len);
            size_t n = remove_record(old, len, "PARM", "prevent_obtuse"), expect = len - (2 + 14 + 8);
            char name[64];
            static const char *const prefix[2] = {"count", "iteration_start"};
            for (int q = 0; q < 2; q++)
                for (int r = TS_REJ_OBTUSE; r < TS_REJ_COUNT; r++) {
                    snprintf(name, sizeof name, "%s.vertex_result.%d", prefix[q], r);
                    n = remove_record(old, n, "CNTR", name);
                    expect -= 2 + strlen(name) + 8;
                    snprintf(name, sizeof name, "%s.flip_result.%d", prefix[q], r);
                    n = remove_record(old, n, "CNTR", name);
                    expect -= 2 + strlen(name) + 8;
                }
            CHECK(n == expect);
            rng = ts_rng_create(1);
            rc = ts_restart_read_mem(old, n, "old.bin", &v, rng, &m, sink_open(&s));
            CHECK_MSG(rc == TS_RESTART_OK, "%s", sink_text(&s));
            if (rc == TS_RESTART_OK) {
                CHECK(v.p.scheme == TS_SCHEME_JULICHER && !v.p.prevent_obtuse);
                CHECK(v.count.vertex_result[TS_REJ_OBTUSE] == 0 && v.count.flip_result[TS_REJ_OBTUSE] == 0);
                CHECK(v.count.vertex_attempts == a.v.count.vertex_attempts);
                ts_vesicle_free(&v);
                ts_restart_meta_clear(&m);
            }
            ts_rng_destroy(rng);
            free(old);
        }
        check_edit(buf, len, "PARM", edit_scheme, "scheme = 7 is not a known curvature scheme");
    }
    free(buf);
    free_run(&a);
}

/* ---- crash-safe writing -------------------------------------------------------------------------- */

static void prev_kept(void)
{
    char *dir = temp_dir();
    CHECK(dir != NULL);
    if (!dir) return;
    char *path = path_in(dir, "dump.bin"), *prev = path_in(dir, "dump.bin.prev"),
         *tmp = path_in(dir, "dump.bin.tmp");
    run a;
    CHECK(make_run(&a, 2, ACTIVE, 2, true, 9) == 0);
    uint8_t *first = NULL, *second = NULL, *third = NULL;
    size_t n1 = 0, n2 = 0, n3 = 0;
    CHECK(encode(&a, &first, &n1) == 0);
    CHECK(ts_restart_write(path, &a.v, a.rng, &a.meta, stderr) == 0);
    struct stat st;
    CHECK(stat(prev, &st) != 0); /* nothing to keep at the first write */
    ts_sweep(&a.v, a.rng);
    CHECK(ts_center(&a.v) == 0);
    a.meta.next_iteration++;
    CHECK(encode(&a, &second, &n2) == 0);
    CHECK(ts_restart_write(path, &a.v, a.rng, &a.meta, stderr) == 0);
    size_t k1 = 0, k2 = 0;
    uint8_t *f = slurp(path, &k2), *g = slurp(prev, &k1);
    CHECK(f && k2 == n2 && memcmp(f, second, n2) == 0);
    CHECK(g && k1 == n1 && memcmp(g, first, n1) == 0);
    CHECK(n1 != n2 || memcmp(first, second, n1) != 0);
    free(f);
    free(g);
    ts_sweep(&a.v, a.rng);
    a.meta.next_iteration++;
    CHECK(encode(&a, &third, &n3) == 0);
    CHECK(ts_restart_write(path, &a.v, a.rng, &a.meta, stderr) == 0);
    f = slurp(path, &k2);
    g = slurp(prev, &k1);
    CHECK(f && k2 == n3 && memcmp(f, third, n3) == 0);
    CHECK(g && k1 == n2 && memcmp(g, second, n2) == 0);
    CHECK(stat(tmp, &st) != 0); /* no temporary left behind */
    /* the kept file is a complete restart file too */
    ts_vesicle v;
    ts_restart_meta m;
    ts_rng *rng = ts_rng_create(1);
    CHECK(ts_restart_read(prev, &v, rng, &m, stderr) == TS_RESTART_OK);
    CHECK(m.next_iteration == a.meta.next_iteration - 1);
    ts_vesicle_free(&v);
    ts_restart_meta_clear(&m);
    ts_rng_destroy(rng);
    free(f);
    free(g);
    free(first);
    free(second);
    free(third);
    /* an unwritable place: error 1 and a message naming the file */
    char *bad = path_in(dir, "no/such/dir/dump.bin");
    sink s;
    CHECK(ts_restart_write(bad, &a.v, a.rng, &a.meta, sink_open(&s)) == TS_RESTART_EIO);
    const char *t = sink_text(&s);
    CHECK_MSG(strstr(t, "no/such/dir/dump.bin") && strstr(t, "cannot write the restart file"), "%s", t);
    free(bad);
    free_run(&a);
    const char *names[] = {"dump.bin", "dump.bin.prev", "dump.bin.tmp", NULL};
    remove_dir(dir, names);
    free(path);
    free(prev);
    free(tmp);
    free(dir);
}

/* The PARM section lists the fields of ts_params by name (src/io/restart.c, param_entries). If this
 * fails, ts_params or ts_species gained or lost a field: add it to param_entries (and to
 * docs/restart-format.md), bump TS_RESTART_VERSION if old files can no longer be read, then update
 * the sizes here. Checked on LP64 hosts only. */
static void params_layout_guard(void)
{
    if (sizeof(long) != 8 || sizeof(void *) != 8) return;
    CHECK_MSG(
        sizeof(ts_params) == 1888 && sizeof(ts_species) == 120 && sizeof(ts_conversion) == 24,
        "ts_params is %zu bytes, ts_species %zu, ts_conversion %zu: update param_entries in src/io/restart.c",
        sizeof(ts_params), sizeof(ts_species), sizeof(ts_conversion));
    CHECK_MSG(TS_REJ_COUNT == 11 && sizeof(ts_counters) == 200,
              "ts_counters changed: update counter_entries in src/io/restart.c");
}

TEST_MAIN("restart", roundtrip_bit_identical, continuation_bit_exact, continuation_inside_iteration,
          truncated_everywhere, flipped_byte_each_section, wrong_version_and_magic, field_dump_recognised,
          empty_and_missing, inconsistent_contents, optional_records, prev_kept, params_layout_guard)
