/* SPDX-License-Identifier: GPL-3.0-or-later
 * A program outside the project, built against an installed trisurf (tests/install/install.sh). It runs
 * a small tape through the public API and checks what it reads against known answers: the fresh
 * vesicle's area and volume are those of the subdivided pentagonal bipyramid of edge 1.2; after sweeps
 * the area lies between the bounds its triangles' side lengths in [1, dmax] allow, the isoperimetric
 * inequality holds, energies are finite; and a restart file read back through the API gives the same
 * observables, also after more sweeps. Usage: consumer TAPE WORKDIR. Exit 0 if all checks pass. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <trisurf/trisurf.h>

static int failures;

#define EXPECT(cond)                                                                   \
    do {                                                                               \
        if (!(cond)) {                                                                 \
            fprintf(stderr, "consumer: check failed (line %d): %s\n", __LINE__, #cond); \
            failures++;                                                                \
        }                                                                              \
    } while (0)

static ts_sim *create(ts_sim_def d)
{
    char err[2048] = "";
    d.error = err;
    d.error_size = sizeof err;
    ts_sim *s = NULL;
    ts_status st = ts_sim_create(&d, &s);
    if (st != TS_OK) fprintf(stderr, "consumer: %s: %s\n", ts_strerror(st), err);
    return s;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: consumer TAPE WORKDIR\n");
        return 2;
    }
    EXPECT(ts_version_number() == TRISURF_VERSION_NUMBER && ts_abi_version() == TRISURF_ABI_VERSION);
    ts_sim_def d = ts_sim_default_def();
    d.tape_path = argv[1];
    ts_sim *s = create(d);
    if (!s) return 1;
    ts_sim_info info;
    ts_observables o;
    EXPECT(ts_sim_get_info(s, &info, sizeof info) == TS_OK);
    EXPECT(ts_sim_get_observables(s, &o, sizeof o) == TS_OK);
    /* the bipyramid: 10 n^2 equilateral triangles of edge a; two pyramids of circumradius R, height h */
    const double pi = 3.14159265358979323846, a = 1.2, dmax = 1.7;
    const int n = (int)lround(sqrt((info.vertices - 2) / 5.0));
    const double xl = a / (2 * sin(pi / 5)), R = n * xl, h = n * sqrt(a * a - xl * xl);
    const double area0 = 10.0 * n * n * sqrt(3.0) / 4.0 * a * a;
    const double vol0 = 2.0 / 3.0 * (2.5 * R * R * sin(2 * pi / 5)) * h;
    EXPECT(n == 5 && info.vertices == 127 && info.triangles == 250);
    EXPECT(fabs(o.area - area0) <= 1e-12 * area0);
    EXPECT(fabs(o.volume - vol0) <= 1e-12 * vol0);

    EXPECT(ts_sim_step(s, 25) == TS_OK);
    EXPECT(ts_sim_get_observables(s, &o, sizeof o) == TS_OK);
    /* a triangle with sides in [1, dmax] has an area between that of (1, 1, dmax) and the equilateral
     * one of side dmax */
    const double amin = dmax / 2 * sqrt(1 - dmax * dmax / 4), amax = sqrt(3.0) / 4 * dmax * dmax;
    EXPECT(o.area >= info.triangles * amin && o.area <= info.triangles * amax);
    EXPECT(o.volume > 0 && 36 * pi * o.volume * o.volume <= o.area * o.area * o.area);
    EXPECT(isfinite(o.energy_total) && isfinite(o.energy_bending) && isfinite(o.energy_binding));
    EXPECT(o.vertex_attempts == 25u * (uint64_t)info.vertices && o.vertex_accepted > 0);
    EXPECT(o.cmc == 25 && o.clusters >= 1 && o.largest_cluster >= 1);

    char dump[1024], vtu[1024];
    snprintf(dump, sizeof dump, "%s/dump.bin", argv[2]);
    snprintf(vtu, sizeof vtu, "%s/snapshot.vtu", argv[2]);
    EXPECT(ts_sim_write_restart(s, dump) == TS_OK);
    EXPECT(ts_sim_write_vtu(s, vtu) == TS_OK);
    FILE *f = fopen(vtu, "rb");
    EXPECT(f != NULL);
    if (f) {
        char head[64] = "";
        EXPECT(fread(head, 1, 21, f) == 21 && strncmp(head, "<?xml version=\"1.0\"", 19) == 0);
        fclose(f);
    }

    ts_sim_def r = ts_sim_default_def();
    r.restart_path = dump;
    ts_sim *b = create(r);
    EXPECT(b != NULL);
    if (b) {
        ts_observables ob;
        EXPECT(ts_sim_get_observables(b, &ob, sizeof ob) == TS_OK);
        EXPECT(memcmp(&o, &ob, sizeof o) == 0);
        EXPECT(ts_sim_step(s, 5) == TS_OK && ts_sim_step(b, 5) == TS_OK);
        EXPECT(ts_sim_get_observables(s, &o, sizeof o) == TS_OK && ts_sim_get_observables(b, &ob, sizeof ob) == TS_OK);
        EXPECT(memcmp(&o, &ob, sizeof o) == 0);
        ts_sim_destroy(b);
    }
    /* a bad key is reported with its line */
    ts_sim_def bad = ts_sim_default_def();
    char err[1024] = "";
    bad.tape_text = "nshell=3\nno_such_key=1\n";
    bad.tape_name = "bad";
    bad.error = err;
    bad.error_size = sizeof err;
    ts_sim *x = NULL;
    EXPECT(ts_sim_create(&bad, &x) == TS_ERR_INPUT && x == NULL && strstr(err, "bad:2:") && strstr(err, "no_such_key"));

    printf("consumer: trisurf %s: N = %d, after 30 sweeps A = %.6f V = %.6f E = %.6f, %d clusters\n",
           ts_version_string(), info.vertices, o.area, o.volume, o.energy_total, o.clusters);
    ts_sim_destroy(s);
    return failures ? 1 : 0;
}
