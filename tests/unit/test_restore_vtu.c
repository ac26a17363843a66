/* SPDX-License-Identifier: GPL-3.0-or-later
 * Restore from VTU (src/io/restore_vtu.c): our snapshot round-trips losslessly (positions, topology,
 * properties, caches, energy, and the continuation with the same random numbers); the field's snapshot
 * (tests/data/field-vtu) and a hand-made one in the field's layout (tests/data/vtu) restore with their
 * rings, species and targets; bad inputs are refused with the right code and a message naming the
 * element or array. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "energy.h"
#include "geometry.h"
#include "harness.h"
#include "restore_vtu.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"
#include "vtu.h"

#define FIELD_VTU TS_TEST_DATA "/field-vtu/nshell4-cmc12.vtu"
#define SMALL_VTU TS_TEST_DATA "/vtu/nshell2-field.vtu"
#define OLD_VTU TS_TEST_DATA "/vtu/nshell3-ours-61a84eb.vtu"

static int spit(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    if (!fp) return -1;
    fputs(text, fp);
    return fclose(fp);
}

/* text with the first occurrence of from (which must occur) replaced by to; malloc'ed */
static char *replace(const char *text, const char *from, const char *to)
{
    const char *at = text ? strstr(text, from) : NULL;
    if (!at) return NULL;
    size_t a = (size_t)(at - text), lf = strlen(from), lt = strlen(to), n = strlen(text);
    char *out = malloc(n - lf + lt + 1);
    if (!out) return NULL;
    memcpy(out, text, a);
    memcpy(out + a, to, lt);
    memcpy(out + a + lt, at + lf, n - a - lf + 1);
    return out;
}

/* Restore path with p; the messages are captured in msg (NUL-terminated, truncated). */
static int restore_msg(const char *path, const ts_params *p, ts_vesicle *v, long *it, char *msg, size_t cap)
{
    FILE *err = tmpfile();
    int rc = ts_restore_vtu(path, p, v, it, err);
    msg[0] = '\0';
    if (err) {
        rewind(err);
        size_t n = fread(msg, 1, cap - 1, err);
        msg[n] = '\0';
        fclose(err);
    }
    if (getenv("TS_TEST_VERBOSE")) fprintf(stderr, "[rc %d] %s", rc, msg[0] ? msg : "(no message)\n");
    return rc;
}

/* The parameters of the field's tape tests/data/field-vtu/nshell4-cmc12.tape (the keys that matter). */
static void field_params(ts_params *p)
{
    ts_params_defaults(p);
    p->nshell = 4;
    p->dmax = 1.7;
    p->kappa = 20.0;
    p->stepsize = 0.15;
    p->ncmc = 12;
    p->c0 = 1.0;
    p->w = 1.0;
    p->f = 1.0;
    p->kappa2 = 0.0;
    p->force_model = 0;
    p->bond_model = 0;
    p->adhesion_strength = 1.0;
    p->adhesion_on = false;
    p->pressure_on = false;
    p->constvol = 0;
    p->constarea = 0;
    p->stretch_on = false;
    p->seed = 3;
}

/* An active vesicle of ours: nshell 4, 12 CMC, stretching on, a few sweeps, centred. */
static int our_vesicle(ts_vesicle *v, ts_params *p)
{
    field_params(p);
    p->stretch_on = true;
    p->seed = 1234;
    ts_rng *rng = ts_rng_create(p->seed);
    if (!rng) return -1;
    int rc = ts_vesicle_create(v, p, rng);
    for (int s = 0; rc == 0 && s < 5; s++) ts_sweep(v, rng);
    if (rc == 0) rc = ts_center(v);
    ts_rng_destroy(rng);
    return rc;
}

#define SAME(a, b, n) (memcmp((a), (b), (n) * sizeof *(a)) == 0)

/* Everything a restore must reproduce bit for bit, and the caches of a refresh. */
static void compare_vesicles(const ts_vesicle *a, const ts_vesicle *b)
{
    const ts_mesh *ma = &a->m, *mb = &b->m;
    CHECK(ma->nv == mb->nv && ma->nb == mb->nb && ma->nt == mb->nt);
    if (ma->nv != mb->nv) return;
    const size_t nv = (size_t)ma->nv, nb = (size_t)ma->nb, nt = (size_t)ma->nt;
    CHECK(SAME(ma->x, mb->x, nv));
    CHECK(SAME(ma->nn, mb->nn, nv));
    bool rings = true, stars = true, cstar = true;
    for (size_t i = 0; i < nv && rings; i++) {
        if (ma->nn[i] != mb->nn[i]) break;
        for (int j = 0; j < ma->nn[i]; j++) { /* rows beyond nn are scratch after flips */
            rings &= ma->ring[i][j] == mb->ring[i][j];
            stars &= ma->star[i][j] == mb->star[i][j];
            cstar &= a->scorner[i][j] == b->scorner[i][j];
        }
    }
    CHECK(rings);
    CHECK(stars);
    CHECK(cstar);
    CHECK(memcmp(a->tfix, b->tfix, (size_t)nt * sizeof *a->tfix) == 0);
    CHECK(memcmp(a->vfix, b->vfix, (size_t)nv * sizeof *a->vfix) == 0);
    CHECK(SAME(ma->bond, mb->bond, nb));
    CHECK(SAME(ma->tri, mb->tri, nt));
    CHECK(SAME(a->species, b->species, nv));
    CHECK(SAME(a->type, b->type, nv));
    CHECK(SAME(a->vr, b->vr, nv)); /* c0 and kappa, area, curv, normal and ebend */
    CHECK(SAME(a->w, b->w, nv));
    CHECK(SAME(a->f, b->f, nv));
    CHECK(SAME(a->kappa2, b->kappa2, nv));
    CHECK(SAME(a->adw, b->adw, nv));
    CHECK(SAME(a->fdir, b->fdir, nv));
    CHECK(SAME(a->gauss, b->gauss, nv));
    CHECK(SAME(a->eadh, b->eadh, nv));
    CHECK(SAME(a->tnormal, b->tnormal, nt));
    CHECK(SAME(a->tarea, b->tarea, nt));
    CHECK(SAME(a->tvol, b->tvol, nt));
    CHECK(SAME(a->estretch, b->estretch, nt));
    CHECK(SAME(a->ebind, b->ebind, nb));
    CHECK(a->volume == b->volume && a->total_area == b->total_area);
    CHECK(a->fz_total == b->fz_total);
    CHECK(a->stretch_a0 == b->stretch_a0);
    ts_energy ea, eb;
    ts_energy_sum(a, &ea);
    ts_energy_sum(b, &eb);
    CHECK(ea.total == eb.total && ea.bending == eb.bending && ea.binding == eb.binding &&
          ea.stretching == eb.stretching);
}

static void test_round_trip_ours(void)
{
    ts_vesicle a, b;
    ts_params p;
    CHECK(our_vesicle(&a, &p) == 0);
    const char *path = ts_test_path("ours.vtu");
    CHECK(ts_vtu_write(path, &a, "nshell = 4\n", p.seed, 7, NULL) == TS_VTU_OK);
    long it = -2;
    char msg[4096];
    int rc = restore_msg(path, &p, &b, &it, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK, "rc %d: %s", rc, msg);
    if (rc != TS_RESTORE_OK) {
        ts_vesicle_free(&a);
        return;
    }
    CHECK(it == 7);
    CHECK_MSG(msg[0] == '\0', "unexpected messages: %s", msg);
    const char *why;
    CHECK(ts_mesh_validate(&b.m, &why) == 0);
    CHECK(b.p.nshell == 4 && b.p.nspecies == a.p.nspecies && b.p.species_count[1] == 12);
    CHECK(b.V0 == a.V0 && b.A0 == a.A0 && b.epsvol == a.epsvol && b.epsarea == a.epsarea);
    compare_vesicles(&a, &b);
    CHECK(ts_vesicle_refresh(&a) == 0 && ts_vesicle_refresh(&b) == 0);
    compare_vesicles(&a, &b);

    /* lossless apart from the RNG state: the same numbers give the same run */
    ts_rng *ra = ts_rng_create(99), *rb = ts_rng_create(99);
    for (int s = 0; s < 10; s++) {
        ts_sweep(&a, ra);
        ts_sweep(&b, rb);
    }
    ts_rng_destroy(ra);
    ts_rng_destroy(rb);
    compare_vesicles(&a, &b);
    ts_vesicle_free(&a);
    ts_vesicle_free(&b);
}

/* The file's N wins over the tape's nshell, with a note. */
static void test_ours_other_nshell(void)
{
    ts_vesicle a, b;
    ts_params p;
    CHECK(our_vesicle(&a, &p) == 0);
    const char *path = ts_test_path("nshell.vtu");
    CHECK(ts_vtu_write(path, &a, NULL, p.seed, 0, NULL) == TS_VTU_OK);
    p.nshell = 10;
    char msg[4096];
    int rc = restore_msg(path, &p, &b, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK, "rc %d: %s", rc, msg);
    CHECK_MSG(strstr(msg, "note") && strstr(msg, "N = 82"), "%s", msg);
    if (rc == TS_RESTORE_OK) {
        CHECK(b.m.nv == 82 && b.p.nshell == 4);
        ts_vesicle_free(&b);
    }
    ts_vesicle_free(&a);
}

/* Whitespace-separated integers after "<vtxn idx="i">" in the file text, parsed here independently. */
static int file_ring(const char *text, int i, int32_t *out)
{
    char key[64];
    snprintf(key, sizeof key, "<vtxn idx=\"%d\">", i);
    const char *s = strstr(text, key);
    if (!s) return -1;
    s += strlen(key);
    int n = 0;
    while (*s != '<' && n < TS_MAX_VALENCE + 1) {
        char *end;
        long x = strtol(s, &end, 10);
        if (end == s) break;
        out[n++] = (int32_t)x;
        s = end;
        while (*s == ' ' || *s == '\n') s++;
    }
    return n;
}

static bool rings_as_in_file(const ts_vesicle *v, const char *path)
{
    char *text = ts_test_slurp(path, NULL);
    if (!text) return false;
    bool same = true;
    for (int i = 0; i < v->m.nv && same; i++) {
        int32_t r[TS_MAX_VALENCE + 1];
        int n = file_ring(text, i, r);
        same = n == v->m.nn[i] && memcmp(r, v->m.ring[i], sizeof(int32_t) * (size_t)n) == 0;
        if (!same) fprintf(stderr, "ring of vertex %d differs from the file's <vtxn>\n", i);
    }
    free(text);
    return same;
}

/* Some sweeps on a restored vesicle: no crash, the mesh stays valid, the energy finite. */
static void run_some(ts_vesicle *v, int sweeps)
{
    ts_rng *rng = ts_rng_create(5);
    for (int s = 0; s < sweeps; s++) ts_sweep(v, rng);
    ts_rng_destroy(rng);
    const char *why = NULL;
    CHECK_MSG(ts_mesh_validate(&v->m, &why) == 0, "%s", why);
    ts_energy e;
    ts_energy_full(v, &e);
    CHECK(isfinite(e.total));
    CHECK(v->count.vertex_result[TS_MOVE_ACCEPTED] > 0 && v->count.flip_result[TS_MOVE_ACCEPTED] > 0);
}

static void test_field_file(void)
{
    ts_params p;
    field_params(&p);
    ts_vesicle v;
    long it = 5;
    char msg[4096];
    int rc = restore_msg(FIELD_VTU, &p, &v, &it, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK, "rc %d: %s", rc, msg);
    if (rc != TS_RESTORE_OK) return;
    CHECK(it == -1);
    CHECK(v.m.nv == 82 && v.p.nshell == 4);
    const char *why;
    CHECK_MSG(ts_mesh_validate(&v.m, &why) == 0, "%s", why);
    CHECK(rings_as_in_file(&v, FIELD_VTU)); /* ring order preserved: already our orientation */
    int n1 = 0, n0 = 0;
    bool props = true;
    for (int32_t i = 0; i < v.m.nv; i++) {
        if (v.species[i] == 1) {
            n1++;
            props &= v.type[i] == TS_TYPE_CMC && v.vr[i].c0 == 1.0 && v.w[i] == 1.0 && v.f[i] == 1.0;
        } else if (v.species[i] == 0) {
            n0++;
            props &= v.type[i] == TS_TYPE_BARE && v.vr[i].c0 == 0.0 && v.w[i] == 0.0 && v.f[i] == 0.0;
        }
        props &= v.vr[i].kappa == 20.0 && v.kappa2[i] == 0.0 && v.adw[i] == 1.0;
    }
    CHECK(n1 == 12 && n0 == 70 && props);
    CHECK(v.p.nspecies == 2 && v.p.species_count[1] == 12 && v.p.species[1].type == TS_TYPE_CMC &&
          v.p.species[1].c0 == 1.0 && v.p.species[1].w == 1.0 && v.p.species[1].f == 1.0);
    /* V0 and A0 as stored; with the constraints off they were the current V and A, which the restored
     * geometry reproduces (orientation and positions right) */
    CHECK(v.V0 == 1.17139775871348377e+02 && v.A0 == 1.24776229905889153e+02);
    CHECK_NEAR(v.volume, v.V0, 0.0, 1e-12);
    CHECK_NEAR(v.total_area, v.A0, 0.0, 1e-12);
    /* the field's bending_energy carries an extra kappa: ours times kappa is the file's */
    double *be = NULL, *curv = NULL;
    size_t n = 0;
    int nc = 0;
    CHECK(ts_vtu_read_array(FIELD_VTU, "bending_energy", &be, &n, &nc, NULL) == TS_VTU_OK && n == 82);
    CHECK(ts_vtu_read_array(FIELD_VTU, "curvature", &curv, &n, &nc, NULL) == TS_VTU_OK && n == 82);
    double worst_e = 0.0, worst_c = 0.0;
    for (size_t i = 0; be && curv && i < 82; i++) {
        double de = fabs(v.vr[i].ebend * v.vr[i].kappa - be[i]) / (1.0 + fabs(be[i]));
        double dc = fabs(v.vr[i].curv - curv[i]) / (1.0 + fabs(curv[i]));
        if (de > worst_e) worst_e = de;
        if (dc > worst_c) worst_c = dc;
    }
    CHECK_MSG(worst_e < 1e-9 && worst_c < 1e-9, "bending energy off by %g, curvature by %g", worst_e, worst_c);
    free(be);
    free(curv);
    ts_energy e;
    ts_energy_sum(&v, &e);
    CHECK(isfinite(e.total));
    run_some(&v, 5);
    ts_vesicle_free(&v);

    /* the tape's default nshell (10) disagrees with the file's N: fine, with a note */
    ts_params_defaults(&p);
    p.dmax = 1.7;
    rc = restore_msg(FIELD_VTU, &p, &v, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK, "rc %d: %s", rc, msg);
    CHECK_MSG(strstr(msg, "N = 82") != NULL, "%s", msg);
    if (rc == TS_RESTORE_OK) {
        CHECK(v.m.nv == 82 && v.p.nshell == 4);
        ts_vesicle_free(&v);
    }
}

static void test_small_field_file(void)
{
    ts_params p;
    field_params(&p);
    p.nshell = 2;
    p.ncmc = 3;
    ts_vesicle v;
    long it = 5;
    char msg[4096];
    int rc = restore_msg(SMALL_VTU, &p, &v, &it, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK, "rc %d: %s", rc, msg);
    if (rc != TS_RESTORE_OK) return;
    CHECK(it == -1 && v.m.nv == 22);
    const char *why;
    CHECK_MSG(ts_mesh_validate(&v.m, &why) == 0, "%s", why);
    CHECK(rings_as_in_file(&v, SMALL_VTU));
    /* two kinds of CMC: vertices 3 and 11 (c0 1, the tape's CMC), vertex 16 (c0 -0.5, F 0.5, new) */
    CHECK(v.p.nspecies == 3);
    CHECK(v.species[3] == 1 && v.species[11] == 1 && v.species[16] == 2);
    int others = 0;
    for (int32_t i = 0; i < v.m.nv; i++) others += v.species[i] == 0;
    CHECK(others == 19);
    CHECK(v.p.species_count[1] == 2 && v.p.species_count[2] == 1);
    CHECK(strcmp(v.p.species[1].name, "cmc") == 0 && v.p.species[1].c0 == 1.0);
    CHECK(v.p.species[2].c0 == -0.5 && v.p.species[2].f == 0.5 && v.p.species[2].type == TS_TYPE_CMC &&
          v.p.species[2].kappa == 20.0);
    CHECK(v.vr[16].c0 == -0.5 && v.f[16] == 0.5 && v.w[16] == 1.0);
    CHECK_MSG(strstr(msg, "species 2") != NULL, "%s", msg);
    /* the stored force directions (the outward normals of the file) are taken as they are */
    CHECK(v.fdir[3][0] != 0.0 || v.fdir[3][1] != 0.0 || v.fdir[3][2] != 0.0);
    CHECK(v.fdir[0][0] == 0.0 && v.fdir[0][1] == 0.0 && v.fdir[0][2] == 0.0);
    CHECK_NEAR(v.volume, v.V0, 0.0, 1e-12);
    CHECK_NEAR(v.total_area, v.A0, 0.0, 1e-12);
    ts_energy e;
    ts_energy_sum(&v, &e);
    CHECK(isfinite(e.total));
    run_some(&v, 20);
    ts_vesicle_free(&v);
}

/* The small field file with substitutions (from, to, ..., NULL) at path; 0 on success. */
static int write_variant(const char *path, const char *src, ...)
{
    char *text = ts_test_slurp(src, NULL);
    va_list ap;
    va_start(ap, src);
    const char *from;
    while (text && (from = va_arg(ap, const char *)) != NULL) {
        char *next = replace(text, from, va_arg(ap, const char *));
        CHECK_MSG(next != NULL, "'%s' not in %s", from, src);
        free(text);
        text = next;
    }
    va_end(ap);
    int rc = text ? spit(path, text) : -1;
    free(text);
    return rc;
}

/* Optional arrays and elements: documented defaults, not refusals. */
static void test_optional_data(void)
{
    ts_params p;
    field_params(&p);
    p.nshell = 2;
    ts_vesicle v, ref;
    char msg[4096];
    const char *path = ts_test_path("variant.vtu");
    CHECK(restore_msg(SMALL_VTU, &p, &ref, NULL, msg, sizeof msg) == TS_RESTORE_OK);
    /* the stored V0 wins over the current volume */
    CHECK(write_variant(path, SMALL_VTU, "</constant_volume>", "</x>", "<constant_volume>",
                        "<constant_volume>1.0e+01</constant_volume><x>", NULL) == 0);
    int rc = restore_msg(path, &p, &v, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK, "rc %d: %s", rc, msg);
    if (rc == TS_RESTORE_OK) {
        CHECK(v.V0 == 10.0 && v.A0 == ref.A0 && v.volume == ref.volume);
        ts_vesicle_free(&v);
    }
    /* without constant_volume and constant_area: the current V and A */
    CHECK(write_variant(path, SMALL_VTU, "<constant_volume>", "<x>", "</constant_volume>", "</x>", "<constant_area>",
                        "<y>", "</constant_area>", "</y>", NULL) == 0);
    rc = restore_msg(path, &p, &v, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK, "rc %d: %s", rc, msg);
    if (rc == TS_RESTORE_OK) {
        CHECK(v.V0 == v.volume && v.A0 == v.total_area);
        ts_vesicle_free(&v);
    }
    /* without force: directions as at creation (the outward normal for force model 0); without
     * second_bending_modulus: the species' kappa2 */
    p.kappa2 = 3.0;
    CHECK(write_variant(path, SMALL_VTU, "Name=\"force\"", "Name=\"forc\"", "Name=\"second_bending_modulus\"",
                        "Name=\"second_bending_moduluz\"", NULL) == 0);
    rc = restore_msg(path, &p, &v, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK, "rc %d: %s", rc, msg);
    if (rc == TS_RESTORE_OK) {
        bool fd = true;
        for (int32_t i = 0; i < v.m.nv; i++) {
            bool active = v.type[i] & TS_TYPE_ACTIVE;
            for (int k = 0; k < 3; k++) fd &= active ? v.fdir[i][k] == v.vr[i].normal[k] : v.fdir[i][k] == 0.0;
        }
        CHECK(fd);
        CHECK(v.kappa2[3] == 3.0 && v.kappa2[11] == 3.0 && v.kappa2[0] == 0.0);
        ts_vesicle_free(&v);
    }
    ts_vesicle_free(&ref);

    /* our file without its species array: the species derived from the point data are the original ones */
    ts_vesicle a;
    CHECK(our_vesicle(&a, &p) == 0);
    const char *ours = ts_test_path("ours.vtu");
    CHECK(ts_vtu_write(ours, &a, NULL, p.seed, 1, NULL) == TS_VTU_OK);
    CHECK(write_variant(path, ours, "Name=\"species\"", "Name=\"specie\"", NULL) == 0);
    rc = restore_msg(path, &p, &v, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK, "rc %d: %s", rc, msg);
    if (rc == TS_RESTORE_OK) {
        CHECK(memcmp(v.species, a.species, (size_t)a.m.nv) == 0);
        CHECK(v.p.nspecies == 2 && strcmp(v.p.species[1].name, a.p.species[1].name) == 0);
        /* adhesion is off, so adhesion_strength was left out: the derived species' (the tape's) values */
        CHECK(SAME(v.adw, a.adw, (size_t)a.m.nv) && v.adw[0] == p.adhesion_strength);
        ts_vesicle_free(&v);
    }
    ts_vesicle_free(&a);
}

/* Centre of the vertices, and how many triangles t of m have (b - a) x (c - a) pointing away from it. */
static int32_t count_outward(const ts_mesh *m, const int32_t (*tri)[3])
{
    double o[3] = {0, 0, 0};
    for (int32_t i = 0; i < m->nv; i++)
        for (int k = 0; k < 3; k++) o[k] += m->x[i][k] / m->nv;
    int32_t n = 0;
    for (int32_t t = 0; t < m->nt; t++) {
        const double *a = m->x[tri[t][0]], *b = m->x[tri[t][1]], *c = m->x[tri[t][2]];
        double u[3], w[3], g[3];
        for (int k = 0; k < 3; k++) u[k] = b[k] - a[k], w[k] = c[k] - a[k], g[k] = (a[k] + b[k] + c[k]) / 3 - o[k];
        double d = (u[1] * w[2] - u[2] * w[1]) * g[0] + (u[2] * w[0] - u[0] * w[2]) * g[1] + (u[0] * w[1] - u[1] * w[0]) * g[2];
        n += d > 0;
    }
    return n;
}

/* The triangles of the Cells of a VTU (after the nb line cells), as read. */
static int32_t (*file_triangles(const char *path, int32_t nb, int32_t nt))[3]
{
    double *c = NULL;
    size_t n = 0;
    int nc = 0;
    if (ts_vtu_read_array(path, "connectivity", &c, &n, &nc, NULL) != 0 || n != 2 * (size_t)nb + 3 * (size_t)nt) {
        free(c);
        return NULL;
    }
    int32_t (*tri)[3] = malloc(sizeof *tri * (size_t)nt);
    for (int32_t t = 0; tri && t < nt; t++)
        for (int k = 0; k < 3; k++) tri[t][k] = (int32_t)c[2 * (size_t)nb + 3 * (size_t)t + (size_t)k];
    free(c);
    return tri;
}

/* The three kinds of file and their winding: our older snapshots (61a84eb: inward triangles, no
 * winding attribute; tests/data/vtu/nshell3-ours-61a84eb.vtu, written by that version's program),
 * ours now (outward triangles, winding="outward"), and the field's (inward, test_field_file). All
 * restore to the inward mesh of reference-model.md §2.2 without a note; an older file written again
 * by us restores to the same state. */
static void test_windings(void)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 3;
    p.dmax = 1.7;
    p.kappa = 28.5;
    p.ncmc = 8;
    p.c0 = 0.5;
    p.w = 1.0;
    p.f = 1.0;
    p.adhesion_strength = 1.0; /* the tape's: ad_w is not written with adhesion off */
    p.seed = 7;
    ts_vesicle o, n;
    char msg[4096];
    int rc = restore_msg(OLD_VTU, &p, &o, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK && msg[0] == '\0', "rc %d: %s", rc, msg);
    if (rc != TS_RESTORE_OK) return;
    int32_t (*ft)[3] = file_triangles(OLD_VTU, o.m.nb, o.m.nt);
    CHECK(ft != NULL);
    if (ft) {
        CHECK(count_outward(&o.m, (const int32_t (*)[3])ft) == 0); /* the old file is wound inward */
        CHECK(SAME(o.m.tri, ft, (size_t)o.m.nt));                    /* and kept as it is */
        free(ft);
    }
    CHECK(count_outward(&o.m, (const int32_t (*)[3])o.m.tri) == 0);
    CHECK(o.p.species_count[1] == 8);

    const char *path = ts_test_path("ours.vtu");
    CHECK(ts_vtu_write_at(path, &o, NULL, p.seed, 1, 40, NULL) == TS_VTU_OK);
    ft = file_triangles(path, o.m.nb, o.m.nt);
    CHECK(ft != NULL);
    if (ft) {
        CHECK(count_outward(&o.m, (const int32_t (*)[3])ft) == o.m.nt); /* ours now: outward */
        bool reversed = true;
        for (int32_t t = 0; t < o.m.nt; t++)
            reversed &= ft[t][0] == o.m.tri[t][0] && ft[t][1] == o.m.tri[t][2] && ft[t][2] == o.m.tri[t][1];
        CHECK(reversed);
        free(ft);
    }
    rc = restore_msg(path, &p, &n, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK && msg[0] == '\0', "rc %d: %s", rc, msg);
    if (rc == TS_RESTORE_OK) {
        compare_vesicles(&o, &n);
        ts_vesicle_free(&n);
    }

    /* a winding attribute that is not "outward" or "inward" is refused; one that contradicts the
     * triangles gives a note, and the triangles' own orientation is used */
    CHECK(write_variant(ts_test_path("variant.vtu"), path, "winding=\"outward\"", "winding=\"sideways\"", NULL) == 0);
    rc = restore_msg(ts_test_path("variant.vtu"), &p, &n, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_EREFUSED && strstr(msg, "winding"), "rc %d: %s", rc, msg);
    if (rc == TS_RESTORE_OK) ts_vesicle_free(&n);
    CHECK(write_variant(ts_test_path("variant.vtu"), OLD_VTU, "<trisurf ", "<trisurf winding=\"outward\" ", NULL) == 0);
    rc = restore_msg(ts_test_path("variant.vtu"), &p, &n, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK && strstr(msg, "note") && strstr(msg, "inwards"), "rc %d: %s", rc, msg);
    if (rc == TS_RESTORE_OK) {
        compare_vesicles(&o, &n);
        ts_vesicle_free(&n);
    }
    ts_vesicle_free(&o);
}

/* A tape without forces or adhesion: our file leaves out direct_force, force and adhesion_strength, and
 * still restores losslessly (f = 0, ad_w and force directions as the tape gives them). */
static void test_omitted_arrays(void)
{
    ts_params p;
    field_params(&p);
    p.f = 0.0;
    p.seed = 11;
    ts_rng *rng = ts_rng_create(p.seed);
    ts_vesicle a, b;
    CHECK(rng && ts_vesicle_create(&a, &p, rng) == 0);
    for (int s = 0; s < 5; s++) ts_sweep(&a, rng);
    CHECK(ts_center(&a) == 0);
    ts_rng_destroy(rng);
    const char *path = ts_test_path("ours.vtu");
    CHECK(ts_vtu_write(path, &a, NULL, p.seed, 2, NULL) == TS_VTU_OK);
    char *text = ts_test_slurp(path, NULL);
    CHECK(text && !strstr(text, "Name=\"direct_force\"") && !strstr(text, "Name=\"force\"") &&
          !strstr(text, "Name=\"adhesion_strength\""));
    free(text);
    char msg[4096];
    int rc = restore_msg(path, &p, &b, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK && msg[0] == '\0', "rc %d: %s", rc, msg);
    if (rc == TS_RESTORE_OK) {
        compare_vesicles(&a, &b);
        ts_vesicle_free(&b);
    }
    /* the field's files must keep their arrays: without winding="..." direct_force is required */
    CHECK(write_variant(ts_test_path("variant.vtu"), path, "winding=\"outward\" ", "", NULL) == 0);
    rc = restore_msg(ts_test_path("variant.vtu"), &p, &b, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_EREFUSED && strstr(msg, "direct_force"), "rc %d: %s", rc, msg);
    if (rc == TS_RESTORE_OK) ts_vesicle_free(&b);
    ts_vesicle_free(&a);
}

/* A variant of the small field file with substitutions (from, to, ..., NULL), each of which must
 * apply; expect code 3 and msg_part in the message. */
static void refused_variant(const char *msg_part, ...)
{
    char *text = ts_test_slurp(SMALL_VTU, NULL);
    va_list ap;
    va_start(ap, msg_part);
    const char *from;
    while (text && (from = va_arg(ap, const char *)) != NULL) {
        const char *to = va_arg(ap, const char *);
        char *next = replace(text, from, to);
        CHECK_MSG(next != NULL, "'%s' not in %s", from, SMALL_VTU);
        free(text);
        text = next;
    }
    va_end(ap);
    if (!text) return;
    const char *path = ts_test_path("variant.vtu");
    CHECK(spit(path, text) == 0);
    free(text);
    ts_params p;
    field_params(&p);
    p.nshell = 2;
    ts_vesicle v;
    char msg[4096];
    int rc = restore_msg(path, &p, &v, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_EREFUSED, "[%s] rc %d: %s", msg_part, rc, msg);
    CHECK_MSG(strstr(msg, msg_part) != NULL, "message lacks '%s': %s", msg_part, msg);
    if (rc == TS_RESTORE_OK) ts_vesicle_free(&v);
    /* a refused restore leaves v zeroed */
    CHECK(rc == TS_RESTORE_OK || (v.m.nv == 0 && v.m.x == NULL && v.species == NULL));
}

static void test_bad_field_files(void)
{
    ts_params p;
    field_params(&p);
    ts_vesicle v;
    char msg[4096];
    CHECK(restore_msg(ts_test_path("no-such-file.vtu"), &p, &v, NULL, msg, sizeof msg) == TS_RESTORE_EIO);
    CHECK(strstr(msg, "cannot open") != NULL);
    const char *path = ts_test_path("not-xml.vtu");
    CHECK(spit(path, "this is not XML <VTKFile\n") == 0);
    CHECK(restore_msg(path, &p, &v, NULL, msg, sizeof msg) == TS_RESTORE_EREFUSED);
    CHECK_MSG(strstr(msg, "XML") != NULL, "%s", msg);
    CHECK(spit(path, "<?xml version=\"1.0\"?>\n<Other/>\n") == 0);
    CHECK(restore_msg(path, &p, &v, NULL, msg, sizeof msg) == TS_RESTORE_EREFUSED);

    /* the small field file with one defect each */
    refused_variant("'Points'", "<Points>", "<Pointz>", "</Points>", "</Pointz>", "Name=\"Koordinate tock\"",
                    "Name=\"elsewhere\"", NULL);
    refused_variant("'type'", "Name=\"type\"", "Name=\"typo\"", NULL);
    refused_variant("'bending_modulus'", "Name=\"bending_modulus\"", "Name=\"bending_modulu\"", NULL);
    refused_variant("'connectivity'", "Name=\"connectivity\"", "Name=\"connect\"", NULL);
    refused_variant("<vtxn idx=\"5\">", "<vtxn idx=\"5\">0 ", "<vtxn idx=\"5\">99 ", NULL);
    refused_variant("ring of vertex 5", "<vtxn idx=\"5\">0 4 ", "<vtxn idx=\"5\">4 0 ", NULL);
    refused_variant("vertex 0 has 3 neighbours", "<vtxn idx=\"0\">1 2 3 4 5 </vtxn>", "<vtxn idx=\"0\">1 2 3 </vtxn>",
                    NULL);
    refused_variant("two <vtxn idx=\"4\">", "<vtxn idx=\"5\">", "<vtxn idx=\"4\">", NULL);
    refused_variant("<tria> triangle 0", "<tria>0 1 2 ", "<tria>0 2 1 ", NULL);
    refused_variant("<tristar idx=\"0\">", "<tristar idx=\"0\">0 ", "<tristar idx=\"0\">7 ", NULL);
    /* the triangle lists of Cells and of <tria> changed alike: no longer the triangles of the rings */
    refused_variant("inconsistent", "<tria>0 1 2 ", "<tria>0 2 1 ", "\n0 1 2\n", "\n0 2 1\n", NULL);
    /* a triangle replaced by another one, in both lists */
    refused_variant("triangle", "<tria>0 1 2 ", "<tria>0 1 3 ", "\n0 1 2\n", "\n0 1 3\n", NULL);
    /* the triangle list of Cells and of <tria> changed alike: no longer the triangles of the rings */
    refused_variant("ghost", "Name=\"type\" format=\"ascii\">4 ", "Name=\"type\" format=\"ascii\">4294967168 ", NULL);
    refused_variant("'type'", "Name=\"type\" format=\"ascii\">4 ", "Name=\"type\" format=\"ascii\">4.5 ", NULL);
    /* vertex types 0 1 2 5 6 7 8 and the two CMC kinds: 9 kinds besides the bare type, more than the table */
    refused_variant("at most 8 species", "Name=\"type\" format=\"ascii\">4 4 4 47 4 4 4 4 4",
                    "Name=\"type\" format=\"ascii\">0 1 2 47 5 6 7 8 4", NULL);
    refused_variant("polymers", "npoly=\"0\"", "npoly=\"2\"", NULL);
    refused_variant("nvtx", "nvtx=\"22\"", "nvtx=\"20\"", NULL);
    refused_variant("<constant_volume>", "<constant_volume>", "<constant_volume>x", NULL);
    refused_variant("cell 0", "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n3 ",
                    "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n5 ", NULL);
}

/* Our own file, written from a vesicle broken in memory (the writer does not check). */
static void refused_ours(void (*breakit)(ts_vesicle *), const char *msg_part)
{
    ts_vesicle a, b;
    ts_params p;
    CHECK(our_vesicle(&a, &p) == 0);
    breakit(&a);
    const char *path = ts_test_path("broken.vtu");
    CHECK(ts_vtu_write(path, &a, NULL, p.seed, 3, NULL) == TS_VTU_OK);
    char msg[4096];
    long it = 9;
    int rc = restore_msg(path, &p, &b, &it, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_EREFUSED, "rc %d: %s", rc, msg);
    CHECK_MSG(strstr(msg, msg_part) != NULL, "message lacks '%s': %s", msg_part, msg);
    CHECK(it == -1);
    if (rc == TS_RESTORE_OK) ts_vesicle_free(&b);
    ts_vesicle_free(&a);
}

static void ring_out_of_range(ts_vesicle *v) { v->m.ring[5][1] = 9999; }
static void ring_negative(ts_vesicle *v) { v->m.ring[7][0] = -1; }
static void triangle_reordered(ts_vesicle *v)
{
    int32_t t = v->m.tri[3][1];
    v->m.tri[3][1] = v->m.tri[3][2];
    v->m.tri[3][2] = t;
}
static void triangle_repeated(ts_vesicle *v) { memcpy(v->m.tri[4], v->m.tri[5], sizeof v->m.tri[4]); }
static void star_wrong(ts_vesicle *v)
{
    int32_t t = v->m.star[2][0];
    v->m.star[2][0] = v->m.star[2][1];
    v->m.star[2][1] = t;
}
static void bond_not_edge(ts_vesicle *v)
{
    /* vertex 0 and a vertex that is not its neighbour */
    int32_t u = 1;
    while (ts_mesh_ring_index(&v->m, 0, u) >= 0) u++;
    v->m.bond[0][0] = 0;
    v->m.bond[0][1] = u;
}
static void stretched(ts_vesicle *v)
{
    for (int32_t i = 0; i < v->m.nv; i++)
        for (int k = 0; k < 3; k++) v->m.x[i][k] *= 1.6;
}
static void species_undefined(ts_vesicle *v) { v->species[10] = 5; }
static void too_close(ts_vesicle *v)
{
    /* vertex 0 half a unit from its first neighbour (self-avoidance is checked before bond lengths) */
    for (int k = 0; k < 3; k++) v->m.x[0][k] = v->m.x[v->m.ring[0][0]][k] + (k == 0 ? 0.5 : 0.0);
}

static void test_bad_ours(void)
{
    refused_ours(ring_out_of_range, "'ring'");
    refused_ours(ring_negative, "'ring'");
    refused_ours(triangle_reordered, "inconsistent");
    refused_ours(triangle_repeated, "triangle");
    refused_ours(star_wrong, "'triangle_star'");
    refused_ours(bond_not_edge, "bond is not an edge");
    refused_ours(stretched, "outside [1, dmax");
    refused_ours(species_undefined, "'species'");
    refused_ours(too_close, "apart");
}

/* With neither our rings nor <vtxn>, the topology comes from the triangles of Cells. */
static void test_from_triangles_only(void)
{
    char *text = ts_test_slurp(SMALL_VTU, NULL);
    char *s = text;
    /* drop every <vtxn ...>...</vtxn> */
    char *out = text ? malloc(strlen(text) + 1) : NULL;
    size_t n = 0;
    while (out && *s) {
        if (strncmp(s, "<vtxn ", 6) == 0) {
            char *e = strstr(s, "</vtxn>");
            s = e ? e + 7 : s + strlen(s);
            continue;
        }
        out[n++] = *s++;
    }
    CHECK(out != NULL);
    if (!out) {
        free(text);
        return;
    }
    out[n] = '\0';
    CHECK(strstr(out, "<vtxn") == NULL);
    const char *path = ts_test_path("no-rings.vtu");
    CHECK(spit(path, out) == 0);
    ts_params p;
    field_params(&p);
    p.nshell = 2;
    ts_vesicle v, ref;
    char msg[4096];
    int rc = restore_msg(path, &p, &v, NULL, msg, sizeof msg);
    CHECK_MSG(rc == TS_RESTORE_OK, "rc %d: %s", rc, msg);
    CHECK(restore_msg(SMALL_VTU, &p, &ref, NULL, msg, sizeof msg) == TS_RESTORE_OK);
    if (rc == TS_RESTORE_OK) {
        const char *why;
        CHECK(ts_mesh_validate(&v.m, &why) == 0);
        /* the same cyclic neighbour sequences (the start may differ), the same energy */
        bool same = true;
        for (int32_t i = 0; i < v.m.nv && same; i++) {
            int nn = v.m.nn[i];
            same = nn == ref.m.nn[i];
            int j0 = same ? ts_mesh_ring_index(&ref.m, i, v.m.ring[i][0]) : -1;
            same = same && j0 >= 0;
            for (int j = 0; same && j < nn; j++) same = v.m.ring[i][j] == ref.m.ring[i][(j0 + j) % nn];
        }
        CHECK(same);
        ts_energy e1, e2;
        ts_energy_sum(&v, &e1);
        ts_energy_sum(&ref, &e2);
        CHECK_NEAR(e1.total, e2.total, 1e-12, 1e-12);
        ts_vesicle_free(&v);
    }
    ts_vesicle_free(&ref);
    free(text);
    free(out);
}

static void setup(void)
{
    snprintf(ts_test_tmpdir(), TS_TEST_TMPDIR_LEN, "/tmp/ts_test_restore_vtu_XXXXXX");
    if (!mkdtemp(ts_test_tmpdir())) {
        perror("mkdtemp");
        exit(2);
    }
}

static void teardown(void)
{
    const char *names[] = {"ours.vtu", "nshell.vtu", "variant.vtu", "not-xml.vtu", "broken.vtu", "no-rings.vtu"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) remove(ts_test_path(names[k]));
    rmdir(ts_test_tmpdir());
}

static void test_setup(void) { setup(); }
static void test_teardown(void) { teardown(); }

TEST_MAIN("restore_vtu", test_setup, test_round_trip_ours, test_ours_other_nshell, test_field_file,
          test_small_field_file, test_optional_data, test_bad_field_files, test_bad_ours, test_from_triangles_only,
          test_windings, test_omitted_arrays, test_teardown)
