/* SPDX-License-Identifier: GPL-3.0-or-later
 * Moves: the vertex-move proposal of reference-model.md §5.1, drawn by ts_move_vertex: the radius is
 * uniform in [0, stepsize] (not uniform in volume) and the direction uniform on the unit sphere
 * (Marsaglia's method, moves.c). Moments of 200000 proposals against their exact values, each within
 * 5 standard errors. */
#include <math.h>
#include <stdio.h>

#include "harness.h"
#include "moves.h"
#include "rng.h"
#include "vesicle.h"

#define NS 200000

static void near(const char *what, double got, double want, double sd)
{
    CHECK_MSG(fabs(got - want) < 5.0 * sd / sqrt((double)NS), "%s: %.6f, expected %.6f", what, got, want);
}

static void proposal_distribution(void)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 6;
    p.ncmc = 0;
    p.stepsize = 0.15;
    ts_rng *rng = ts_rng_create(11);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    double r1 = 0, r2 = 0, u[3] = {0}, uu[3] = {0}, uxy = 0, zhigh = 0;
    for (int s = 0; s < NS; s++) {
        ts_move_info info;
        ts_move_vertex(&v, s % v.m.nv, rng, &info);
        const double *d = info.dx;
        const double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        r1 += r;
        r2 += r * r;
        for (int k = 0; k < 3; k++) {
            u[k] += d[k] / r;
            uu[k] += d[k] * d[k] / (r * r);
        }
        uxy += d[0] * d[1] / (r * r);
        zhigh += d[2] / r > 0.5;
    }
    const double h = p.stepsize, n = NS;
    fprintf(stderr, "  <r>/h %.5f <r^2>/h^2 %.5f <u> (%.4f %.4f %.4f) <u^2> (%.4f %.4f %.4f) P(u_z > 1/2) %.4f\n",
            r1 / n / h, r2 / n / (h * h), u[0] / n, u[1] / n, u[2] / n, uu[0] / n, uu[1] / n, uu[2] / n, zhigh / n);
    near("<r>", r1 / n, h / 2, h / sqrt(12.0));
    near("<r^2>", r2 / n, h * h / 3, h * h * sqrt(1.0 / 5 - 1.0 / 9));
    for (int k = 0; k < 3; k++) {
        near("<u_k>", u[k] / n, 0.0, sqrt(1.0 / 3));
        near("<u_k^2>", uu[k] / n, 1.0 / 3, sqrt(1.0 / 5 - 1.0 / 9));
    }
    near("<u_x u_y>", uxy / n, 0.0, sqrt(1.0 / 15));
    near("P(u_z > 1/2)", zhigh / n, 0.25, sqrt(0.25 * 0.75));
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

TEST_MAIN("moves", proposal_distribution)
