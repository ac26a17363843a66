/* SPDX-License-Identifier: GPL-3.0-or-later
 * What the program does where the discretisation fails (issue 6, the failure map of docs/accuracy.md):
 * a degenerate (collinear) triangle gives a non-finite energy change, which the vertex move rejects and
 * counts as TS_REJ_NONFINITE, never accepts; a NaN or infinite displacement is rejected the same way;
 * strong active forces (f = 5) keep every energy finite while the work counter grows; and the REF
 * cotangent scheme does not prevent obtuse triangles at dmax 1.7. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "geometry.h"
#include "harness.h"
#include "moves.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

static ts_rng *make(ts_vesicle *v, int nshell, double kappa, double dmax, uint64_t seed)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = nshell;
    p.ncmc = 0;
    p.f = 0;
    p.kappa = kappa;
    p.dmax = dmax;
    ts_rng *rng = ts_rng_create(seed);
    CHECK(rng != NULL);
    CHECK(ts_vesicle_create(v, &p, rng) == 0);
    return rng;
}

static double d2(const double *a, const double *b)
{
    double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
    return x * x + y * y + z * z;
}

static int32_t count_obtuse(const ts_vesicle *v)
{
    int32_t n = 0;
    for (int32_t t = 0; t < v->m.nt; t++) {
        double cot[3];
        ts_geom_triangle_shape(v, t, NULL, cot);
        n += cot[0] < 0 || cot[1] < 0 || cot[2] < 0;
    }
    return n;
}

/* Would vertex i at xn pass the hard checks (bonds in [1, dmax], no other vertex within 1)? */
static bool passes_checks(const ts_vesicle *v, int32_t i, const double xn[3])
{
    const double dmax2 = v->p.dmax * v->p.dmax;
    for (int k = 0; k < v->m.nn[i]; k++) {
        double q = d2(v->m.x[v->m.ring[i][k]], xn);
        if (q < 1.0 || q > dmax2) return false;
    }
    for (int32_t j = 0; j < v->m.nv; j++)
        if (j != i && d2(v->m.x[j], xn) < 1.0) return false;
    return true;
}

/* A vertex moved by hand to the midpoint of the opposite edge of one of its triangles: the triangle is
 * exactly collinear (positions are rounded to multiples of 2^-12 first, so the midpoint and every
 * difference are exact and the cross product is exactly 0). The move must be rejected as non-finite and
 * counted, the vertex must stay where it was and the caches must stay consistent. */
static void test_degenerate_triangle_rejected(void)
{
    ts_vesicle v;
    ts_rng *rng = make(&v, 6, 5.0, 3.0, 11);
    for (int s = 0; s < 200; s++) ts_sweep(&v, rng);
    for (int32_t i = 0; i < v.m.nv; i++)
        for (int k = 0; k < 3; k++) v.m.x[i][k] = ldexp(round(ldexp(v.m.x[i][k], 12)), -12);
    CHECK(ts_vesicle_refresh(&v) == 0);
    int tried = 0;
    for (int32_t i = 0; i < v.m.nv && tried < 3; i++) {
        for (int s = 0; s < v.m.nn[i] && tried < 3; s++) {
            const int32_t *T = v.m.tri[v.m.star[i][s]];
            int32_t a = -1, b = -1;
            for (int k = 0; k < 3; k++)
                if (T[k] != i) {
                    if (a < 0) a = T[k];
                    else b = T[k];
                }
            const double *xa = v.m.x[a], *xb = v.m.x[b];
            if (d2(xa, xb) < 4.0) continue; /* the halves must be bonds of length >= 1 */
            double xn[3], dx[3], x0[3];
            for (int k = 0; k < 3; k++) xn[k] = 0.5 * (xa[k] + xb[k]);
            if (!passes_checks(&v, i, xn)) continue;
            memcpy(x0, v.m.x[i], sizeof x0);
            for (int k = 0; k < 3; k++) dx[k] = xn[k] - x0[k];
            const uint64_t nf0 = v.count.vertex_result[TS_REJ_NONFINITE];
            const uint64_t acc0 = v.count.vertex_result[TS_MOVE_ACCEPTED];
            ts_move_info info;
            ts_move_result r = ts_move_vertex_by(&v, i, dx, -1.0, &info); /* u < 0: accept whatever dE is */
            CHECK_MSG(r == TS_REJ_NONFINITE, "vertex %d onto the line of %d and %d: result %d, dE %g", (int)i,
                      (int)a, (int)b, (int)r, info.dE);
            CHECK(!isfinite(info.dE));
            CHECK(v.count.vertex_result[TS_REJ_NONFINITE] == nf0 + 1);
            CHECK(v.count.vertex_result[TS_MOVE_ACCEPTED] == acc0);
            CHECK(memcmp(v.m.x[i], x0, sizeof x0) == 0);
            const char *why = NULL;
            CHECK_MSG(ts_vesicle_check_caches(&v, &why) == 0, "%s", why ? why : "");
            ts_energy e;
            ts_energy_full(&v, &e);
            CHECK(isfinite(e.total));
            tried++;
        }
    }
    CHECK_MSG(tried > 0, "no vertex could be moved onto an edge of length >= 2 (dmax 3)");
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

static void test_nonfinite_displacement_rejected(void)
{
    ts_vesicle v;
    ts_rng *rng = make(&v, 5, 20.0, 1.7, 3);
    const double bad[3][3] = {{NAN, 0, 0}, {0, INFINITY, 0}, {0, 0, -INFINITY}};
    for (int q = 0; q < 3; q++) {
        const int32_t i = 7 + q;
        double x0[3];
        memcpy(x0, v.m.x[i], sizeof x0);
        const uint64_t nf0 = v.count.vertex_result[TS_REJ_NONFINITE];
        CHECK(ts_move_vertex_by(&v, i, bad[q], -1.0, NULL) == TS_REJ_NONFINITE);
        CHECK(v.count.vertex_result[TS_REJ_NONFINITE] == nf0 + 1);
        CHECK(memcmp(v.m.x[i], x0, sizeof x0) == 0);
    }
    CHECK(v.count.vertex_result[TS_MOVE_ACCEPTED] == 0);
    ts_energy e;
    ts_energy_full(&v, &e);
    CHECK(isfinite(e.total));
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* Strong active forces: CMC at 10 %, c0 1, w 1, f 5. The energies stay finite, the vesicle stays
 * bounded by the tethers, and the work counter grows. */
static void test_large_force_stays_finite(void)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 8;
    p.ncmc = (5 * 8 * 8 + 2) / 10;
    p.c0 = 1.0;
    p.w = 1.0;
    p.f = 5.0;
    ts_rng *rng = ts_rng_create(5);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    double w_half = 0;
    bool finite = true;
    for (int s = 0; s < 300; s++) {
        ts_sweep(&v, rng);
        CHECK(ts_center(&v) == 0);
        ts_energy e;
        ts_energy_sum(&v, &e);
        finite = finite && isfinite(e.total) && isfinite(v.count.work);
        if (s == 149) w_half = v.count.work;
    }
    CHECK(finite);
    ts_energy e;
    ts_energy_full(&v, &e);
    CHECK(isfinite(e.total) && isfinite(e.bending));
    CHECK_MSG(w_half > 0 && v.count.work > w_half, "work %g after 150 sweeps, %g after 300", w_half, v.count.work);
    double rmax = 0;
    for (int32_t i = 0; i < v.m.nv; i++) {
        CHECK(isfinite(v.m.x[i][0]) && isfinite(v.m.x[i][1]) && isfinite(v.m.x[i][2]));
        double r = sqrt(d2(v.m.x[i], (const double[3]){0, 0, 0}));
        if (r > rmax) rmax = r;
    }
    /* a closed mesh of N vertices with bonds <= dmax cannot reach farther than N dmax / 2 */
    CHECK(rmax < v.m.nv * p.dmax / 2);
    CHECK(v.count.vertex_result[TS_REJ_NONFINITE] == 0);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* The REF cotangent scheme (prevent_obtuse off, the default) lets obtuse triangles form: at dmax 1.7
 * a passive vesicle has some after a few hundred sweeps, more than at dmax 1.5. */
static void test_obtuse_triangles_at_dmax_17(void)
{
    int32_t n[2];
    const double dm[2] = {1.5, 1.7};
    for (int q = 0; q < 2; q++) {
        ts_vesicle v;
        ts_rng *rng = make(&v, 8, 20.0, dm[q], 9);
        for (int s = 0; s < 300; s++) ts_sweep(&v, rng);
        n[q] = count_obtuse(&v);
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
    }
    CHECK_MSG(n[1] > 0, "no obtuse triangle at dmax 1.7");
    CHECK_MSG(n[1] > n[0], "obtuse triangles: %d at dmax 1.5, %d at dmax 1.7", (int)n[0], (int)n[1]);
}

TEST_MAIN("failures", test_degenerate_triangle_rejected, test_nonfinite_displacement_rejected,
          test_large_force_stays_finite, test_obtuse_triangles_at_dmax_17)
