/* SPDX-License-Identifier: GPL-3.0-or-later
 * Gyration eigenvalues (ts_gyration_eigen, src/core/sweep.c; statistics.csv lamdba1..3 and the phase
 * label's lambda^2) on constructed shapes whose eigenvalues are known analytically:
 *  - the bipyramid's unit-sphere projection scaled to an ellipsoid diag(a, b, c), rotated and shifted:
 *    the vertex set of the sphere is symmetric under the 5-fold rotation about z and under z -> -z, so
 *    its second-moment tensor is diag(s, s, t) with 2 s + t = 1, and the ellipsoid's eigenvalues are
 *    a^2 s, b^2 s, c^2 t, whatever the rotation and the shift (t is the mean of z^2 over the unit-sphere
 *    vertices, summed here directly);
 *  - an exact point set in the N = 82 vertices of an nshell-4 vesicle: two poles and a regular 80-gon on
 *    the equator (the gyration reads positions only), scaled the same way: t = 2/N and s = (N-2)/(2N),
 *    so lambda^2 = 40 a^2 / 82, 40 b^2 / 82, 2 c^2 / 82, with no sum taken from the code. */
#include <math.h>
#include <string.h>

#include "harness.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

static int make(ts_vesicle *v, int nshell)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = nshell;
    ts_rng *rng = ts_rng_create(3);
    int rc = ts_vesicle_create(v, &p, rng);
    ts_rng_destroy(rng);
    return rc;
}

/* Rotation matrix from three angles (z, then y, then z). */
static void rotation(double q[3][3], double al, double be, double ga)
{
    const double ca = cos(al), sa = sin(al), cb = cos(be), sb = sin(be), cg = cos(ga), sg = sin(ga);
    const double rz1[3][3] = {{ca, -sa, 0}, {sa, ca, 0}, {0, 0, 1}};
    const double ry[3][3] = {{cb, 0, sb}, {0, 1, 0}, {-sb, 0, cb}};
    const double rz2[3][3] = {{cg, -sg, 0}, {sg, cg, 0}, {0, 0, 1}};
    double t[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            t[i][j] = 0;
            for (int k = 0; k < 3; k++) t[i][j] += ry[i][k] * rz1[k][j];
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            q[i][j] = 0;
            for (int k = 0; k < 3; k++) q[i][j] += rz2[i][k] * t[k][j];
        }
}

/* Put the vertices of v on the ellipsoid diag(abc) of its unit-sphere projection, rotated by q and
 * shifted by d; returns t = <u_z^2> of the unit-sphere vertices. */
static double to_ellipsoid(ts_vesicle *v, const double abc[3], double q[3][3], const double d[3])
{
    double t = 0;
    for (int32_t i = 0; i < v->m.nv; i++) {
        double *x = v->m.x[i];
        const double r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        const double u[3] = {x[0] / r, x[1] / r, x[2] / r};
        t += u[2] * u[2];
        const double e[3] = {abc[0] * u[0], abc[1] * u[1], abc[2] * u[2]};
        for (int a = 0; a < 3; a++) x[a] = d[a] + q[a][0] * e[0] + q[a][1] * e[1] + q[a][2] * e[2];
    }
    return t / v->m.nv;
}

static void sort3(double x[3])
{
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (x[j] < x[i]) {
                double s = x[i];
                x[i] = x[j];
                x[j] = s;
            }
}

static void check_ellipsoid(int nshell, const double abc[3], const double ang[3], const double d[3], int exact)
{
    ts_vesicle v;
    memset(&v, 0, sizeof v);
    if (make(&v, nshell) != 0) {
        CHECK_MSG(0, "nshell %d: vesicle not created", nshell);
        return;
    }
    if (exact) { /* poles and a regular (N-2)-gon on the unit sphere */
                const double pi = 3.14159265358979323846;
        for (int32_t i = 0; i < v.m.nv; i++) {
            double *x = v.m.x[i];
            if (i < 2) {
                x[0] = x[1] = 0;
                x[2] = i ? -1.0 : 1.0;
            } else {
                x[0] = cos(2 * pi * (i - 2) / (v.m.nv - 2));
                x[1] = sin(2 * pi * (i - 2) / (v.m.nv - 2));
                x[2] = 0;
            }
        }
    }
    double q[3][3];
    rotation(q, ang[0], ang[1], ang[2]);
    double t = to_ellipsoid(&v, abc, q, d);
    if (exact) t = 2.0 / v.m.nv; /* the analytic value, not the sum */
    const double s = (1 - t) / 2;
    double want[3] = {abc[0] * abc[0] * s, abc[1] * abc[1] * s, abc[2] * abc[2] * t};
    sort3(want);
    double got[3];
    CHECK(ts_gyration_eigen(&v, got) == 0);
    CHECK(got[0] <= got[1] && got[1] <= got[2]);
    for (int k = 0; k < 3; k++) CHECK_NEAR(got[k], want[k], 1e-12, 1e-11);
    ts_vesicle_free(&v);
}

/* Poles and an 80-gon: lambda^2 = 40a^2/82, 40b^2/82, 2c^2/82. */
static void poles_and_polygon_exact(void)
{
    const double abc[3] = {1.5, 2.0, 3.0}, zero[3] = {0, 0, 0}, ang[3] = {0.3, 1.1, -0.7};
    const double shift[3] = {10.0, -4.0, 7.5};
    check_ellipsoid(4, abc, zero, zero, 1);
    check_ellipsoid(4, abc, ang, shift, 1);
    /* a flat one (c small): the smallest eigenvalue is then 2c^2/82 */
    const double flat[3] = {4.0, 4.0, 0.5};
    check_ellipsoid(4, flat, ang, shift, 1);
}

/* Fine meshes: prolate, oblate and triaxial, rotated and shifted. */
static void ellipsoids(void)
{
    const double ang[3] = {0.9, 0.4, 2.3}, shift[3] = {-3.0, 12.0, 0.25};
    const double prolate[3] = {5.0, 5.0, 14.0}, oblate[3] = {12.0, 12.0, 3.0}, tri[3] = {4.0, 7.0, 10.0};
    check_ellipsoid(8, prolate, ang, shift, 0);
    check_ellipsoid(12, oblate, ang, shift, 0);
    check_ellipsoid(12, tri, ang, shift, 0);
}

TEST_MAIN("gyration", poles_and_polygon_exact, ellipsoids)
