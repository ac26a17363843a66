/* SPDX-License-Identifier: GPL-3.0-or-later
 * The public C API (include/trisurf/trisurf.h): status codes and messages on bad input (missing tape,
 * bad key and bad value named by file:line:key, bad override, refused restart file, misuse); a fresh
 * vesicle against the exact geometry of the bipyramid; the copies of the mesh arrays against the VTU
 * the API writes (read back with the io layer's reader); a restart written mid-iteration continues bit
 * for bit; k * mcsweeps API sweeps give the state of the trisurf program after k iterations, and the
 * program continues a restart file the API wrote; handles in two threads give the bits of a serial run. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <trisurf/trisurf.h>

#include "harness.h"
#include "vtu.h"

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f) return;
    fputs(text, f);
    fclose(f);
}

/* A small run: nshell 4 (N = 82), 20 CMC, active, with binding; mcsweeps 7 so that runs cross
 * iteration boundaries at odd places. */
static const char small_tape[] = "nshell=4\ndmax=1.7\nstepsize=0.15\nxk0=20\n"
                                 "number_of_vertices_with_c0=20\nc0=0.5\nw=1.0\nF=1.0\n"
                                 "mcsweeps=7\ninititer=0\niterations=3\nrandom_seed=1234\nquiet=true\n";

static ts_sim *make_sim(const char *text, const char *overrides)
{
    char err[2048] = "";
    ts_sim_def d = ts_sim_default_def();
    d.tape_text = text;
    d.tape_name = "small.tape";
    d.overrides = overrides;
    d.error = err;
    d.error_size = sizeof err;
    ts_sim *s = NULL;
    ts_status st = ts_sim_create(&d, &s);
    CHECK_MSG(st == TS_OK && s, "ts_sim_create: %s", err);
    return s;
}

static void version_and_strings(void)
{
    CHECK(ts_version_number() == TRISURF_VERSION_NUMBER);
    CHECK(ts_abi_version() == TRISURF_ABI_VERSION);
    char v[32];
    snprintf(v, sizeof v, "%d.%d.%d (", TRISURF_VERSION_MAJOR, TRISURF_VERSION_MINOR, TRISURF_VERSION_PATCH);
    CHECK(strncmp(ts_version_string(), v, strlen(v)) == 0);
    const char *seen[8] = {0};
    for (int s = TS_OK; s <= TS_ERR_INTERNAL; s++) {
        seen[s] = ts_strerror((ts_status)s);
        CHECK(seen[s] && seen[s][0] && strcmp(seen[s], "unknown status") != 0);
        for (int t = 0; t < s; t++) CHECK(strcmp(seen[s], seen[t]) != 0);
    }
    CHECK(strcmp(ts_strerror((ts_status)99), "unknown status") == 0);
}

/* Create with def and expect status; the message (copied into the def's buffer) must contain each of
 * the NULL-terminated needles. */
static void expect_create(ts_sim_def d, ts_status want, const char *const *needles)
{
    char err[4096];
    memset(err, 'x', sizeof err);
    d.error = err;
    d.error_size = sizeof err;
    ts_sim *s = (ts_sim *)&d; /* must be set to NULL on failure */
    ts_status st = ts_sim_create(&d, &s);
    CHECK_MSG(st == want, "status %d (%s), expected %d; message: %.300s", (int)st, ts_strerror(st), (int)want,
              st == TS_OK ? "" : err);
    if (st == TS_OK) {
        ts_sim_destroy(s);
        return;
    }
    CHECK(s == NULL);
    CHECK(memchr(err, '\0', sizeof err) != NULL);
    for (const char *const *n = needles; n && *n; n++) CHECK_MSG(strstr(err, *n) != NULL, "'%s' not in: %s", *n, err);
}

static void errors_on_bad_input(void)
{
    ts_sim_def d = ts_sim_default_def();
    /* no source, several sources, NULL out, overrides with a restart, a def from another version */
    expect_create(d, TS_ERR_ARGUMENT, (const char *const[]){"no source", NULL});
    d.tape_text = "";
    d.tape_path = "x.tape";
    expect_create(d, TS_ERR_ARGUMENT, (const char *const[]){"several sources", NULL});
    d = ts_sim_default_def();
    d.restart_path = "dump.bin";
    d.overrides = "nshell=3";
    expect_create(d, TS_ERR_ARGUMENT, (const char *const[]){"overrides", NULL});
    d = ts_sim_default_def();
    d.tape_text = "";
    d.struct_size = 8;
    ts_sim *s = NULL;
    CHECK(ts_sim_create(&d, &s) == TS_ERR_ARGUMENT && s == NULL);
    CHECK(ts_sim_create(NULL, &s) == TS_ERR_ARGUMENT);
    d = ts_sim_default_def();
    d.tape_text = "";
    CHECK(ts_sim_create(&d, NULL) == TS_ERR_ARGUMENT);

    /* a missing tape: I/O, the message names the file */
    d = ts_sim_default_def();
    const char *missing = ts_test_path("no-such.tape");
    d.tape_path = missing;
    expect_create(d, TS_ERR_IO, (const char *const[]){missing, NULL});

    /* an unknown key on line 3 and a value out of range on line 4: both named by file:line and key */
    const char *bad = ts_test_path("bad.tape");
    write_file(bad, "# a tape with two mistakes\nnshell=4\nnshel_typo=5\ndmax=0.5\n");
    char l3[300], l4[300];
    snprintf(l3, sizeof l3, "%s:3:", bad);
    snprintf(l4, sizeof l4, "%s:4:", bad);
    d.tape_path = bad;
    expect_create(d, TS_ERR_INPUT, (const char *const[]){l3, "nshel_typo", l4, "dmax", NULL});

    /* tape text: the name given is used in the messages */
    d = ts_sim_default_def();
    d.tape_text = "nshell=4\nxk0=-3 junk\n";
    d.tape_name = "inline.tape";
    expect_create(d, TS_ERR_INPUT, (const char *const[]){"inline.tape:2:", "xk0", NULL});

    /* a bad override names the command line and the key */
    d = ts_sim_default_def();
    d.tape_text = "nshell=4\n";
    d.overrides = "nshellx=3";
    expect_create(d, TS_ERR_INPUT, (const char *const[]){"<command-line>", "nshellx", NULL});

    /* restart files: missing (I/O), not one (refused) */
    d = ts_sim_default_def();
    const char *nodump = ts_test_path("no-such.bin");
    d.restart_path = nodump;
    expect_create(d, TS_ERR_IO, (const char *const[]){nodump, NULL});
    const char *junk = ts_test_path("junk.bin");
    write_file(junk, "this is not a restart file, just text that is long enough to have a header\n");
    d.restart_path = junk;
    expect_create(d, TS_ERR_FORMAT, (const char *const[]){junk, NULL});

    /* the message is truncated to the buffer, NUL included */
    d = ts_sim_default_def();
    d.tape_path = missing;
    char small[8];
    d.error = small;
    d.error_size = sizeof small;
    CHECK(ts_sim_create(&d, &s) == TS_ERR_IO && strlen(small) == sizeof small - 1);
}

static void misuse_of_a_handle(void)
{
    CHECK(ts_sim_step(NULL, 1) == TS_ERR_ARGUMENT);
    CHECK(strstr(ts_sim_last_error(NULL), "NULL") != NULL);
    ts_sim_destroy(NULL);
    ts_sim *s = make_sim(small_tape, NULL);
    if (!s) return;
    CHECK(ts_sim_step(s, -1) == TS_ERR_ARGUMENT);
    CHECK(strstr(ts_sim_last_error(s), "negative") != NULL);
    CHECK(ts_sim_step(s, 0) == TS_OK && ts_sim_last_error(s)[0] == '\0'); /* a success clears it */
    ts_sim_info info;
    CHECK(ts_sim_get_info(s, &info, sizeof info) == TS_OK);
    /* a buffer one element short: refused, untouched */
    size_t n = 3 * (size_t)info.vertices;
    double *x = malloc(sizeof(double) * n);
    for (size_t i = 0; i < n; i++) x[i] = -7.0;
    CHECK(ts_sim_copy_positions(s, x, n - 1) == TS_ERR_ARGUMENT);
    CHECK(strstr(ts_sim_last_error(s), "needed") != NULL);
    int untouched = 1;
    for (size_t i = 0; i < n; i++) untouched &= x[i] == -7.0;
    CHECK(untouched);
    CHECK(ts_sim_copy_positions(s, NULL, n) == TS_ERR_ARGUMENT);
    CHECK(ts_sim_copy_vertex_field(s, (ts_vertex_field)42, x, n) == TS_ERR_ARGUMENT);
    CHECK(ts_sim_get_observables(s, NULL, sizeof(ts_observables)) == TS_ERR_ARGUMENT);
    ts_observables o;
    CHECK(ts_sim_get_observables(s, &o, 16) == TS_ERR_ARGUMENT);
    CHECK(ts_sim_write_vtu(s, "") == TS_ERR_ARGUMENT);
    /* an unwritable path: I/O, named */
    CHECK(ts_sim_write_restart(s, "/nonexistent-dir/dump.bin") == TS_ERR_IO);
    CHECK(strstr(ts_sim_last_error(s), "/nonexistent-dir/dump.bin") != NULL);
    CHECK(ts_sim_write_vtu(s, "/nonexistent-dir/a.vtu") == TS_ERR_IO);
    free(x);
    ts_sim_destroy(s);
}

/* The fresh vesicle is the subdivided pentagonal bipyramid of edge a = 1.2 (mesh.c): 10 n^2 equilateral
 * triangles, two pentagonal pyramids of circumradius R = n a / (2 sin 36 deg) and height
 * h = n sqrt(a^2 - (a / (2 sin 36 deg))^2). */
static void fresh_vesicle_geometry(void)
{
    const int n = 4;
    ts_sim *s = make_sim(small_tape, NULL);
    if (!s) return;
    ts_sim_info info;
    CHECK(ts_sim_get_info(s, &info, sizeof info) == TS_OK);
    CHECK(info.vertices == 5 * n * n + 2 && info.bonds == 3 * (info.vertices - 2) &&
          info.triangles == 2 * (info.vertices - 2));
    CHECK(info.seed == 1234 && info.mcsweeps == 7 && info.iterations == 3 && info.iteration == 0 &&
          info.sweeps_done == 0 && info.species == 2);
    const double pi = 3.14159265358979323846, a = 1.2;
    const double xl = a / (2 * sin(pi / 5)), R = n * xl, h = n * sqrt(a * a - xl * xl);
    const double area = 10.0 * n * n * sqrt(3.0) / 4.0 * a * a;
    const double volume = 2.0 / 3.0 * (2.5 * R * R * sin(2 * pi / 5)) * h;
    ts_observables o;
    CHECK(ts_sim_get_observables(s, &o, sizeof o) == TS_OK);
    CHECK_NEAR(o.area, area, 0, 1e-12);
    CHECK_NEAR(o.volume, volume, 0, 1e-12);
    CHECK(o.volume_target == o.volume && o.area_target == o.area);
    CHECK(o.cmc == 20 && o.clusters >= 1 && o.clusters <= 20 && o.largest_cluster >= 1);
    CHECK_NEAR(o.mean_cluster_size, 20.0 / o.clusters, 0, 1e-15);
    CHECK(o.vertex_attempts == 0 && o.flip_attempts == 0);
    for (int k = 0; k < 3; k++) CHECK(fabs(o.center_of_mass[k]) < 1e-12);
    CHECK(o.gyration[0] <= o.gyration[1] && o.gyration[1] <= o.gyration[2] && o.gyration[0] > 0);
    CHECK_NEAR(o.energy_total, o.energy_bending + o.energy_binding + o.energy_adhesion + o.energy_pressure +
                                   o.energy_stretching, 1e-9, 1e-12);

    /* every bond is an edge of length a; every triangle's right-hand normal points outwards */
    size_t nv = (size_t)info.vertices, nb = (size_t)info.bonds, nt = (size_t)info.triangles;
    double *x = malloc(sizeof(double) * 3 * nv);
    int32_t *b = malloc(sizeof(int32_t) * 2 * nb), *t = malloc(sizeof(int32_t) * 3 * nt);
    CHECK(ts_sim_copy_positions(s, x, 3 * nv) == TS_OK);
    CHECK(ts_sim_copy_bonds(s, b, 2 * nb) == TS_OK);
    CHECK(ts_sim_copy_triangles(s, t, 3 * nt) == TS_OK);
    int bad_len = 0, inward = 0;
    for (size_t k = 0; k < nb; k++) {
        const double *p = x + 3 * b[2 * k], *q = x + 3 * b[2 * k + 1];
        double d = sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
        bad_len += fabs(d - a) > 1e-12;
    }
    for (size_t k = 0; k < nt; k++) {
        const double *p = x + 3 * t[3 * k], *q = x + 3 * t[3 * k + 1], *r = x + 3 * t[3 * k + 2];
        double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, w[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
        double nrm[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        double c[3] = {p[0] + q[0] + r[0], p[1] + q[1] + r[1], p[2] + q[2] + r[2]}; /* 3 x centroid, com 0 */
        inward += nrm[0] * c[0] + nrm[1] * c[1] + nrm[2] * c[2] <= 0;
    }
    CHECK(bad_len == 0);
    CHECK(inward == 0);
    /* the species copy agrees with the CMC count */
    int32_t *sp = malloc(sizeof(int32_t) * nv);
    CHECK(ts_sim_copy_species(s, sp, nv) == TS_OK);
    int ncmc = 0;
    for (size_t i = 0; i < nv; i++) ncmc += sp[i] != 0;
    CHECK(ncmc == 20);
    free(sp);
    free(x);
    free(b);
    free(t);
    ts_sim_destroy(s);
}

/* After sweeps: the vertex areas sum to the total area (an identity of the cotangent dual areas), the
 * isoperimetric inequality 36 pi V^2 <= A^3 holds, energies are finite, counts add up. */
static void observables_after_sweeps(void)
{
    ts_sim *s = make_sim(small_tape, NULL);
    if (!s) return;
    CHECK(ts_sim_step(s, 30) == TS_OK);
    ts_sim_info info;
    ts_observables o;
    CHECK(ts_sim_get_info(s, &info, sizeof info) == TS_OK && ts_sim_get_observables(s, &o, sizeof o) == TS_OK);
    CHECK(info.sweeps_done == 30 && info.iteration == 4 && info.sweep_in_iteration == 2);
    CHECK(o.vertex_attempts == 30u * (uint64_t)info.vertices && o.flip_attempts == 90u * (uint64_t)info.vertices);
    CHECK(o.vertex_accepted > 0 && o.vertex_accepted < o.vertex_attempts && o.flip_accepted < o.flip_attempts);
    CHECK(isfinite(o.energy_total) && isfinite(o.energy_bending) && isfinite(o.active_work));
    CHECK(36.0 * 3.14159265358979323846 * o.volume * o.volume <= o.area * o.area * o.area);
    size_t nv = (size_t)info.vertices;
    double *f = malloc(sizeof(double) * nv), sum = 0;
    CHECK(ts_sim_copy_vertex_field(s, TS_FIELD_AREA, f, nv) == TS_OK);
    for (size_t i = 0; i < nv; i++) sum += f[i];
    CHECK_NEAR(sum, o.area, 0, 1e-10);
    CHECK(ts_sim_copy_vertex_field(s, TS_FIELD_BENDING_ENERGY, f, nv) == TS_OK);
    sum = 0;
    for (size_t i = 0; i < nv; i++) sum += f[i];
    CHECK_NEAR(sum, o.energy_bending, 1e-9, 1e-10);
    free(f);
    ts_sim_destroy(s);
}

/* A size smaller than the struct: only the covered prefix is written (the ABI rule). */
static void getters_fill_only_the_given_size(void)
{
    ts_sim *s = make_sim(small_tape, NULL);
    if (!s) return;
    struct {
        ts_sim_info info;
        unsigned char guard[16];
    } g;
    memset(&g, 0xAB, sizeof g);
    CHECK(ts_sim_get_info(s, &g.info, sizeof g.info) == TS_OK);
    int intact = 1;
    for (size_t k = 0; k < sizeof g.guard; k++) intact &= g.guard[k] == 0xAB;
    CHECK(intact);
    ts_sim_destroy(s);
}

static int same_doubles(const double *a, const double *b, size_t n) { return memcmp(a, b, sizeof(double) * n) == 0; }

/* Positions and observables of s, for exact comparisons. */
typedef struct snap {
    double *x;
    size_t n;
    ts_observables o;
    ts_sim_info i;
} snap;

static void take(ts_sim *s, snap *p)
{
    memset(p, 0, sizeof *p);
    if (ts_sim_get_info(s, &p->i, sizeof p->i) != TS_OK) return;
    p->n = 3 * (size_t)p->i.vertices;
    p->x = malloc(sizeof(double) * p->n);
    CHECK(ts_sim_copy_positions(s, p->x, p->n) == TS_OK);
    CHECK(ts_sim_get_observables(s, &p->o, sizeof p->o) == TS_OK);
}

static int same_snap(const snap *a, const snap *b)
{
    return a->x && b->x && a->n == b->n && same_doubles(a->x, b->x, a->n) &&
           memcmp(&a->o, &b->o, sizeof a->o) == 0 && a->i.sweeps_done == b->i.sweeps_done &&
           a->i.iteration == b->i.iteration && a->i.sweep_in_iteration == b->i.sweep_in_iteration;
}

/* Step 10 (inside the second iteration of 7 sweeps), write a restart file, step 15 more; a simulation
 * created from the file and stepped 15 reaches the same bits. */
static void restart_continues_bit_for_bit(void)
{
    ts_sim *a = make_sim(small_tape, NULL);
    if (!a) return;
    const char *dump = ts_test_path("api-dump.bin");
    CHECK(ts_sim_step(a, 10) == TS_OK);
    CHECK(ts_sim_write_restart(a, dump) == TS_OK);
    snap at10, a25, b10, b25;
    take(a, &at10);
    CHECK(ts_sim_step(a, 15) == TS_OK);
    take(a, &a25);

    char err[1024] = "";
    ts_sim_def d = ts_sim_default_def();
    d.restart_path = dump;
    d.error = err;
    d.error_size = sizeof err;
    ts_sim *b = NULL;
    CHECK_MSG(ts_sim_create(&d, &b) == TS_OK, "%s", err);
    if (b) {
        take(b, &b10);
        CHECK(same_snap(&at10, &b10));
        CHECK(b10.i.seed == 1234 && b10.i.sweep_in_iteration == 3 && b10.i.iteration == 1);
        CHECK(strcmp(ts_sim_tape_text(a), ts_sim_tape_text(b)) == 0);
        CHECK(ts_sim_step(b, 15) == TS_OK);
        take(b, &b25);
        CHECK(same_snap(&a25, &b25));
        CHECK(!same_snap(&at10, &b25)); /* the comparison can fail */
        free(b10.x);
        free(b25.x);
        ts_sim_destroy(b);
    }
    free(at10.x);
    free(a25.x);
    ts_sim_destroy(a);
}

/* The seed of the definition wins over the tape's; overrides apply to tape text. */
static void seed_and_overrides(void)
{
    ts_sim *a = make_sim(small_tape, "nshell=3");
    ts_sim_def d = ts_sim_default_def();
    d.tape_text = small_tape;
    d.seed = 99;
    ts_sim *b = NULL;
    CHECK(ts_sim_create(&d, &b) == TS_OK);
    if (a && b) {
        ts_sim_info ia, ib;
        CHECK(ts_sim_get_info(a, &ia, sizeof ia) == TS_OK && ts_sim_get_info(b, &ib, sizeof ib) == TS_OK);
        CHECK(ia.vertices == 5 * 9 + 2 && ia.seed == 1234);
        CHECK(ib.vertices == 82 && ib.seed == 99);
        CHECK(strstr(ts_sim_tape_text(a), "nshell=3") != NULL);
    }
    ts_sim_destroy(a);
    ts_sim_destroy(b);
}

static double *vtu_array(const char *path, const char *name, size_t *n, int *ncomp)
{
    double *out = NULL;
    int rc = ts_vtu_read_array(path, name, &out, n, ncomp, stderr);
    CHECK_MSG(rc == TS_VTU_OK, "reading %s from %s", name, path);
    return rc == TS_VTU_OK ? out : NULL;
}

/* The copies equal the arrays of the VTU the API writes, value for value. */
static void copies_match_the_vtu(void)
{
    ts_sim *s = make_sim(small_tape, NULL);
    if (!s) return;
    CHECK(ts_sim_step(s, 12) == TS_OK);
    const char *vtu = ts_test_path("api.vtu");
    CHECK(ts_sim_write_vtu(s, vtu) == TS_OK);
    ts_sim_info info;
    CHECK(ts_sim_get_info(s, &info, sizeof info) == TS_OK);
    size_t nv = (size_t)info.vertices, nb = (size_t)info.bonds, nt = (size_t)info.triangles, n;
    int nc;
    double *x = malloc(sizeof(double) * 3 * nv), *f = malloc(sizeof(double) * nv);
    int32_t *b = malloc(sizeof(int32_t) * 2 * nb), *t = malloc(sizeof(int32_t) * 3 * nt), *sp = malloc(sizeof(int32_t) * nv);
    CHECK(ts_sim_copy_positions(s, x, 3 * nv) == TS_OK && ts_sim_copy_bonds(s, b, 2 * nb) == TS_OK &&
          ts_sim_copy_triangles(s, t, 3 * nt) == TS_OK && ts_sim_copy_species(s, sp, nv) == TS_OK);
    double *p = vtu_array(vtu, "Points", &n, &nc);
    CHECK(p && n == nv && nc == 3 && same_doubles(p, x, 3 * nv));
    free(p);
    double *c = vtu_array(vtu, "connectivity", &n, &nc);
    CHECK(c && n == 2 * nb + 3 * nt);
    if (c && n == 2 * nb + 3 * nt) {
        int bonds_ok = 1, tris_ok = 1;
        for (size_t k = 0; k < 2 * nb; k++) bonds_ok &= c[k] == b[k];
        /* same triangles in the same order, each with the same three corners (the file's winding is
         * the VTU writer's business) */
        for (size_t k = 0; k < nt; k++) {
            const double *q = c + 2 * nb + 3 * k;
            const int32_t *r = t + 3 * k;
            int found = 0;
            for (int i = 0; i < 3; i++) found += (q[0] == r[i]) + (q[1] == r[i]) + (q[2] == r[i]);
            tris_ok &= found == 3 && q[0] != q[1] && q[1] != q[2] && q[0] != q[2];
        }
        CHECK(bonds_ok);
        CHECK(tris_ok);
    }
    free(c);
    double *vs = vtu_array(vtu, "species", &n, &nc);
    int sp_ok = vs && n == nv;
    for (size_t i = 0; sp_ok && i < nv; i++) sp_ok &= vs[i] == sp[i];
    CHECK(sp_ok);
    free(vs);
    static const struct {
        ts_vertex_field field;
        const char *name;
        int comp;
    } fields[] = {{TS_FIELD_AREA, "vertex_area", 0},
                  {TS_FIELD_MEAN_CURVATURE, "mean_curvature", 0},
                  {TS_FIELD_SPONTANEOUS_CURVATURE, "spontaneous_curvature", 0},
                  {TS_FIELD_BENDING_MODULUS, "bending_modulus", 0},
                  {TS_FIELD_BENDING_ENERGY, "bending_energy", 0},
                  {TS_FIELD_ADHESION_ENERGY, "adhesion_energy", 0},
                  {TS_FIELD_BINDING_STRENGTH, "bonding_strength", 0},
                  {TS_FIELD_FORCE, "direct_force", 0},
                  {TS_FIELD_NORMAL_X, "normal", 0},
                  {TS_FIELD_NORMAL_Y, "normal", 1},
                  {TS_FIELD_NORMAL_Z, "normal", 2}};
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++) {
        CHECK(ts_sim_copy_vertex_field(s, fields[k].field, f, nv) == TS_OK);
        double *a = NULL;
        if (fields[k].field == TS_FIELD_ADHESION_ENERGY || fields[k].field == TS_FIELD_FORCE) {
            /* the writer leaves out the arrays of terms the tape switches off (docs/output.md): then the
             * copy must be all zeros */
            if (ts_vtu_read_array(vtu, fields[k].name, &a, &n, &nc, NULL) != TS_VTU_OK) {
                int zero = 1;
                for (size_t i = 0; i < nv; i++) zero &= f[i] == 0.0;
                CHECK_MSG(zero, "field %s absent from the VTU but not zero", fields[k].name);
                continue;
            }
        } else {
            a = vtu_array(vtu, fields[k].name, &n, &nc);
        }
        int ok = a && n == nv;
        for (size_t i = 0; ok && i < nv; i++) ok &= a[i * (size_t)nc + (size_t)fields[k].comp] == f[i];
        CHECK_MSG(ok, "field %s", fields[k].name);
        free(a);
    }
    free(x);
    free(f);
    free(b);
    free(t);
    free(sp);
    ts_sim_destroy(s);
}

/* The trisurf program runs the tape (3 iterations of 7 sweeps) and leaves its dump.bin; the API reads
 * it, and a simulation of the same tape stepped 21 sweeps holds the same bits. */
static void same_as_the_program(void)
{
    const char *tape = ts_test_path("prog.tape"), *dir = ts_test_path("prog-run");
    write_file(tape, small_tape);
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "'%s' --tape '%s' -d '%s' >/dev/null", TS_TRISURF_EXE, tape, dir);
    CHECK(system(cmd) == 0);
    char dump[512];
    snprintf(dump, sizeof dump, "%s/dump.bin", dir);
    ts_sim_def d = ts_sim_default_def();
    d.restart_path = dump;
    ts_sim *prog = NULL;
    CHECK(ts_sim_create(&d, &prog) == TS_OK);
    ts_sim *api = make_sim(small_tape, NULL);
    if (prog && api) {
        CHECK(ts_sim_step(api, 21) == TS_OK);
        snap a, b;
        take(prog, &a);
        take(api, &b);
        CHECK(a.i.iteration == 3 && a.i.sweeps_done == 21);
        CHECK(same_snap(&a, &b));
        free(a.x);
        free(b.x);
    }
    ts_sim_destroy(prog);
    ts_sim_destroy(api);
}

/* The program continues a restart file the API wrote mid-iteration (placed in its folder as dump.bin)
 * to the end of the tape (21 sweeps), reaching the bits of an API run of 21 sweeps. */
static void program_continues_an_api_restart(void)
{
    const char *tape = ts_test_path("cont.tape"), *dir = ts_test_path("cont-run");
    write_file(tape, small_tape);
    char cmd[1024], dump[512];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
    CHECK(system(cmd) == 0);
    snprintf(dump, sizeof dump, "%s/dump.bin", dir);
    ts_sim *a = make_sim(small_tape, NULL);
    if (!a) return;
    CHECK(ts_sim_step(a, 10) == TS_OK && ts_sim_write_restart(a, dump) == TS_OK);
    snprintf(cmd, sizeof cmd, "'%s' --tape '%s' -d '%s' >/dev/null", TS_TRISURF_EXE, tape, dir);
    CHECK(system(cmd) == 0);
    CHECK(ts_sim_step(a, 11) == TS_OK);
    ts_sim_def d = ts_sim_default_def();
    d.restart_path = dump;
    ts_sim *prog = NULL;
    CHECK(ts_sim_create(&d, &prog) == TS_OK);
    if (prog) {
        snap x, y;
        take(a, &x);
        take(prog, &y);
        CHECK(y.i.sweeps_done == 21 && same_snap(&x, &y));
        free(x.x);
        free(y.x);
    }
    ts_sim_destroy(prog);
    ts_sim_destroy(a);
}

/* Two handles created and stepped at the same time in two threads give the bits of a serial run. */
typedef struct worker {
    snap out;
    int ok;
} worker;

static void *work(void *arg)
{
    worker *w = arg;
    ts_sim_def d = ts_sim_default_def();
    d.tape_text = small_tape;
    ts_sim *s = NULL;
    w->ok = ts_sim_create(&d, &s) == TS_OK && ts_sim_step(s, 15) == TS_OK;
    if (w->ok) take(s, &w->out);
    ts_sim_destroy(s);
    return NULL;
}

static void handles_in_parallel_threads(void)
{
    worker w[2];
    memset(w, 0, sizeof w);
    pthread_t t[2];
    for (int k = 0; k < 2; k++) CHECK(pthread_create(&t[k], NULL, work, &w[k]) == 0);
    for (int k = 0; k < 2; k++) pthread_join(t[k], NULL);
    worker serial;
    memset(&serial, 0, sizeof serial);
    work(&serial);
    CHECK(w[0].ok && w[1].ok && serial.ok);
    CHECK(same_snap(&w[0].out, &serial.out) && same_snap(&w[1].out, &serial.out));
    for (int k = 0; k < 2; k++) free(w[k].out.x);
    free(serial.out.x);
}

static void cleanup(void)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", ts_test_tmpdir());
    if (system(cmd) != 0) fprintf(stderr, "cannot remove %s\n", ts_test_tmpdir());
}

static void setup(void)
{
    snprintf(ts_test_tmpdir(), TS_TEST_TMPDIR_LEN, "/tmp/ts_test_api_XXXXXX");
    if (!mkdtemp(ts_test_tmpdir())) {
        perror("mkdtemp");
        exit(1);
    }
}

TEST_MAIN("api", setup, version_and_strings, errors_on_bad_input, misuse_of_a_handle, fresh_vesicle_geometry,
          observables_after_sweeps, getters_fill_only_the_given_size, restart_continues_bit_for_bit,
          seed_and_overrides, copies_match_the_vtu, same_as_the_program,
          program_continues_an_api_restart, handles_in_parallel_threads, cleanup)
