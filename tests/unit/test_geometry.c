/* SPDX-License-Identifier: GPL-3.0-or-later
 * Geometry: the bipyramid projected onto a sphere of radius R. Area -> 4 pi R^2, volume -> 4 pi R^3/3,
 * bending energy -> 8 pi kappa (c0 = 0) and 2 pi kappa (2 - c0 R)^2, with errors that shrink with
 * nshell. Tolerances are stated in docs/validation.md. Also a Gauss-Bonnet identity (exact), and the
 * batch triangle kernel against the single one. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "energy.h"
#include "geometry.h"
#include "harness.h"
#include "rng.h"
#include "vesicle.h"

static const double PI = 3.14159265358979323846;

typedef struct sphere_err {
    double area, volume, energy, energy_c0, hmean;
} sphere_err;

static void sphere(int nshell, double R, double c0, sphere_err *out)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = nshell;
    p.ncmc = 0;
    p.kappa = 20.0;
    ts_rng *rng = ts_rng_create(1);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    for (int32_t i = 0; i < v.m.nv; i++) {
        double *x = v.m.x[i];
        double l = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        for (int k = 0; k < 3; k++) x[k] *= R / l;
    }
    ts_energy e;
    ts_energy_full(&v, &e);
    out->area = fabs(v.total_area / (4 * PI * R * R) - 1);
    out->volume = fabs(v.volume / (4 * PI * R * R * R / 3) - 1);
    out->energy = fabs(e.bending / (8 * PI * p.kappa) - 1);
    /* pointwise mean curvature: (C1+C2)/2 = curv/(2A) should be 1/R everywhere */
    double worst = 0, sumA = 0;
    for (int32_t i = 0; i < v.m.nv; i++) {
        double h = v.vr[i].curv / (2 * v.vr[i].area);
        if (fabs(h * R - 1) > worst) worst = fabs(h * R - 1);
        sumA += v.vr[i].area;
    }
    out->hmean = worst;
    CHECK_NEAR(sumA, v.total_area, 1e-9, 1e-9); /* dual areas partition the surface */
    for (int32_t i = 0; i < v.m.nv; i++) v.vr[i].c0 = c0;
    ts_energy_full(&v, &e);
    double expect = 2 * PI * p.kappa * (2 - c0 * R) * (2 - c0 * R);
    out->energy_c0 = fabs(e.bending - expect) / expect;
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

static void sphere_converges(void)
{
    const int ns[] = {5, 10, 20, 30, 60};
    sphere_err prev = {1, 1, 1, 1, 1};
    for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
        sphere_err e;
        double R = 10.0;
        sphere(ns[k], R, 0.05, &e);
        fprintf(stderr, "  nshell %2d: area %.2e volume %.2e E(c0=0) %.2e E(c0) %.2e max|HR-1| %.2e\n", ns[k],
                e.area, e.volume, e.energy, e.energy_c0, e.hmean);
        /* errors shrink with refinement */
        CHECK(e.area < prev.area && e.volume < prev.volume);
        CHECK(e.energy <= prev.energy * 1.01);
        prev = e;
        /* stated tolerances (docs/validation.md) */
        double n2 = (double)ns[k] * ns[k];
        CHECK_MSG(e.area < 1.2 / n2, "nshell %d area error %.3g", ns[k], e.area);
        CHECK_MSG(e.volume < 2.0 / n2, "nshell %d volume error %.3g", ns[k], e.volume);
        CHECK_MSG(e.energy < 0.8 / n2, "nshell %d energy error %.3g", ns[k], e.energy);
        CHECK_MSG(e.energy_c0 < 0.8 / n2, "nshell %d energy(c0) error %.3g", ns[k], e.energy_c0);
        CHECK_MSG(e.hmean < 0.04 / n2, "nshell %d pointwise H error %.3g", ns[k], e.hmean);
    }
}

/* The energy of a sphere does not depend on R (scale invariance of the bending energy). */
static void scale_invariance(void)
{
    sphere_err a, b;
    sphere(12, 5.0, 0.0, &a);
    sphere(12, 50.0, 0.0, &b);
    CHECK_NEAR(a.energy, b.energy, 1e-9, 0);
}

/* Gauss-Bonnet: sum over vertices of (2 pi - angle sum) = 4 pi exactly on any closed mesh. */
static void gauss_bonnet(void)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 6;
    p.ncmc = 0;
    p.curvature_model = 2;
    ts_rng *rng = ts_rng_create(3);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    for (int32_t i = 0; i < v.m.nv; i++)
        for (int k = 0; k < 3; k++) v.m.x[i][k] += 0.1 * (ts_rng_uniform(rng) - 0.5);
    ts_energy_full(&v, NULL);
    double s = 0;
    for (int32_t i = 0; i < v.m.nv; i++) s += v.gauss[i] * v.vr[i].area;
    CHECK_NEAR(s, 4 * PI, 1e-9, 0);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* The four-lane triangle kernel of the vertex move has the bits of the one-triangle kernel that a full
 * recomputation uses (geometry.h), on random triangles, acute and obtuse, in any corner order; and
 * the fixed-point conversion is exact on integers and rounds to the nearest multiple of 2^-40. */
static void kernels_agree(void)
{
    ts_rng *rng = ts_rng_create(5);
    int mismatches = 0, obtuse = 0, refused = 0;
    for (int trial = 0; trial < 20000; trial++) {
        double pos[4][3][3];
        const double *P[3][4];
        for (int l = 0; l < 4; l++)
            for (int k = 0; k < 3; k++) {
                for (int d = 0; d < 3; d++) pos[l][k][d] = (trial % 2 ? 20.0 : 2.0) * (ts_rng_uniform(rng) - 0.5);
                P[k][l] = pos[l][k];
            }
        ts_tri_soa o;
        ts_tri_fix f4[4];
        const int mask = ts_geom_tri_compute4(P, &o, 0, f4);
        for (int l = 0; l < 4; l++) {
            ts_tri_geom g;
            ts_tri_fix f;
            int64_t af[3];
            const bool ok = ts_geom_tri_compute(pos[l][0], pos[l][1], pos[l][2], false, &g, &f, af);
            obtuse += g.cot[0] < 0 || g.cot[1] < 0 || g.cot[2] < 0;
            refused += !ok;
            bool same = ok == ((mask >> l) & 1) && g.area == o.area[l] && g.vol == o.vol[l];
            for (int k = 0; k < 3; k++) same = same && g.normal[k] == o.normal[k][l] && g.cot[k] == o.cot[k][l];
            if (ok) same = same && memcmp(&f, &f4[l], sizeof f) == 0;
            mismatches += !same;
        }
    }
    fprintf(stderr, "  80000 triangles (%d obtuse, %d refused as too flat): %d differ between the kernels\n", obtuse,
            refused, mismatches);
    CHECK(obtuse > 10000);
    CHECK(refused > 0 && refused < 8000); /* both outcomes occur */
    CHECK(mismatches == 0);
    /* conversions */
    const ts_v4d x = {1.0, -3.0 * 0x1p-40, 0x1p-41 + 0x1p-43, -1000.25};
    const ts_v4i q = ts_fix4(x);
    CHECK(q[0] == INT64_C(1) << 40 && q[1] == -3 && q[2] == 1 && q[3] == -(INT64_C(4001) << 38));
    const int64_t big[4] = {(INT64_C(1) << 51) - 1, -((INT64_C(1) << 51) - 1), 12345, 0};
    const ts_v4d y = ts_unfix4(big);
    for (int l = 0; l < 4; l++) CHECK(y[l] == (double)big[l] * 0x1p-40);
    ts_rng_destroy(rng);
}

TEST_MAIN("geometry", sphere_converges, scale_invariance, gauss_bonnet, kernels_agree)
