/* SPDX-License-Identifier: GPL-3.0-or-later
 * Writes the seed corpus of the restart fuzz target into the folder given (tests/fuzz/corpus/restart):
 * small valid files ("ok-*", nshell 1 and 2) and truncated, corrupted and foreign variants ("bad-*").
 * Run it again (cmake --build B --target fuzz_make_corpus && B/tests/fuzz/fuzz_make_corpus
 * tests/fuzz/corpus/restart) after a change of the format or of the trajectory of the core. */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <zlib.h>

#include "restart.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

typedef struct blob {
    uint8_t *d;
    size_t n;
} blob;

static int save(const char *dir, const char *name, const uint8_t *d, size_t n)
{
    size_t k = strlen(dir) + strlen(name) + 2;
    char *path = malloc(k);
    if (!path) return 1;
    snprintf(path, k, "%s/%s", dir, name);
    FILE *fp = fopen(path, "wb");
    int rc = !fp || (n && fwrite(d, 1, n, fp) != n);
    if (fp && fclose(fp) != 0) rc = 1;
    if (rc) fprintf(stderr, "make_corpus: cannot write %s\n", path);
    free(path);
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

static size_t section(const blob *b, const char *tag, size_t *plen)
{
    size_t off = 20;
    while (off + 16 <= b->n) {
        size_t pl = (size_t)le(b->d + off + 4, 8);
        if (memcmp(b->d + off, tag, 4) == 0) {
            *plen = pl;
            return off;
        }
        off += 16 + pl;
    }
    return 0;
}

static void fix_crc(blob *b, size_t off)
{
    size_t pl = (size_t)le(b->d + off + 4, 8);
    put_le(b->d + off + 12 + pl, crc32(0, b->d + off, (uInt)(12 + pl)), 4);
}

/* A state as the run loop writes it, and its encoding. */
static int make(blob *out, int nshell, double f, int force_model, int sweeps, bool center, uint64_t seed)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = nshell;
    p.ncmc = nshell + 1;
    p.c0 = 0.8;
    p.w = 1.0;
    p.f = f;
    p.force_model = force_model;
    p.vicsek_strength = 0.3;
    p.vicsek_radius = 2.0;
    p.seed = seed;
    p.mcsweeps = sweeps;
    p.iterations = 4;
    ts_rng *rng = ts_rng_create(seed);
    ts_vesicle v;
    if (!rng || ts_vesicle_create(&v, &p, rng) != 0) return 1;
    ts_restart_meta m = {0};
    m.seed = seed;
    char tape[] = "nshell=1\nmcsweeps=2\niterations=4\n";
    m.tape_text = tape;
    if (ts_center(&v) != 0) return 1;
    ts_vesicle_set_targets(&v);
    for (int i = 0; i < 2; i++) {
        m.iteration_start = v.count;
        for (int s = 0; s < sweeps; s++) ts_sweep(&v, rng);
        if (center && ts_center(&v) != 0) return 1;
        char name[32];
        snprintf(name, sizeof name, "timestep_%06d.vtu", i);
        if (ts_restart_meta_add_frame(&m, name, i) != 0) return 1;
        m.next_iteration = i + 1;
        m.sweeps_done += (uint64_t)sweeps;
    }
    if (!center) m.next_sweep = 1;
    int rc = ts_restart_encode(&v, rng, &m, &out->d, &out->n);
    m.tape_text = NULL;
    ts_restart_meta_clear(&m);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s CORPUS-FOLDER\n", argv[0]);
        return 2;
    }
    const char *dir = argv[1];
    blob a = {0}, b = {0}, c = {0};
    if (make(&a, 1, 0.0, 0, 2, true, 11) || make(&b, 2, 1.0, 0, 2, true, 12) ||
        make(&c, 2, 1.0, 16, 1, false, 13)) {
        fprintf(stderr, "make_corpus: cannot create the states\n");
        return 1;
    }
    int rc = 0;
    rc |= save(dir, "ok-passive-nshell1.bin", a.d, a.n);
    rc |= save(dir, "ok-active-nshell2.bin", b.d, b.n);
    rc |= save(dir, "ok-vicsek-nshell2-inside-iteration.bin", c.d, c.n);

    size_t pl, off;
    rc |= save(dir, "bad-empty.bin", a.d, 0);
    rc |= save(dir, "bad-truncated-header.bin", a.d, 13);
    off = section(&a, "MESH", &pl);
    rc |= save(dir, "bad-truncated-mesh.bin", a.d, off + 12 + pl / 2);
    off = section(&a, "END_", &pl);
    rc |= save(dir, "bad-truncated-before-end.bin", a.d, off);
    rc |= save(dir, "bad-truncated-last-byte.bin", a.d, a.n - 1);

    blob t = {malloc(a.n + 8), a.n + 8};
    if (!t.d) return 1;
    memcpy(t.d, a.d, a.n);
    memcpy(t.d + a.n, "trailing", 8);
    rc |= save(dir, "bad-trailing-bytes.bin", t.d, t.n);
    memcpy(t.d, a.d, a.n);
    t.n = a.n;
    off = section(&t, "PARM", &pl);
    t.d[off + 12 + pl / 3] ^= 0x04;
    rc |= save(dir, "bad-crc-parm.bin", t.d, t.n);
    memcpy(t.d, a.d, a.n);
    off = section(&t, "RNG_", &pl);
    t.d[off + 12 + pl - 9] ^= 0x80;
    rc |= save(dir, "bad-crc-rng.bin", t.d, t.n);
    memcpy(t.d, a.d, a.n);
    put_le(t.d + 8, 2, 4);
    put_le(t.d + 16, crc32(0, t.d, 16), 4);
    rc |= save(dir, "bad-version-2.bin", t.d, t.n);
    memcpy(t.d, a.d, a.n);
    memcpy(t.d, "TSRESTRX", 8);
    rc |= save(dir, "bad-magic.bin", t.d, t.n);
    /* inconsistent contents behind valid CRCs */
    memcpy(t.d, a.d, a.n);
    off = section(&t, "MESH", &pl);
    put_le(t.d + off + 12 + 12 + 28 * 7, 99, 4); /* ring[0][0] of the 7-vertex mesh */
    fix_crc(&t, off);
    rc |= save(dir, "bad-ring-index.bin", t.d, t.n);
    memcpy(t.d, a.d, a.n);
    off = section(&t, "MESH", &pl);
    put_le(t.d + off + 12, 0x7fffffff, 4);
    fix_crc(&t, off);
    rc |= save(dir, "bad-huge-nv.bin", t.d, t.n);
    free(t.d);

    /* the field's dump.bin: a raw x86-64 image of its vesicle record, then vertex records */
    uint8_t img[512];
    memset(img, 0, sizeof img);
    for (int k = 0; k < 4; k++) put_le(img + 8 * k, 0x000055e1a0b3c2a0ull + 0x20u * (unsigned)k, 8);
    put_le(img + 32, 5, 4);
    const double d[3] = {20.0, 1.7, 0.15};
    for (int k = 0; k < 3; k++) {
        uint64_t u;
        memcpy(&u, &d[k], 8);
        put_le(img + 40 + 8 * k, u, 8);
    }
    for (size_t o = 160; o + 8 <= sizeof img; o += 40) put_le(img + o, 0x000055e1a0b40000ull + o, 8);
    rc |= save(dir, "bad-field-dump.bin", img, sizeof img);
    const char text[] = "# a tape is not a restart file\nnshell=5\n";
    rc |= save(dir, "bad-text.bin", (const uint8_t *)text, sizeof text - 1);
    free(a.d);
    free(b.d);
    free(c.d);
    return rc;
}
