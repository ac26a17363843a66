/* SPDX-License-Identifier: GPL-3.0-or-later
 * Shape spectrum (src/core/shmodes.c) on exactly known shapes, and the ulm2.csv writer
 * (src/io/ulm2.c).
 *
 * Known answers. On the sphere r = R every u_v = r_v/R - 1 is exactly 0, so every u_lm is 0 and the
 * mean radius is R, with no discretisation error. On r = R (1 + a Y(Omega)), with Y a real harmonic
 * written out by hand below (not by the code under test), the solid angle a flat triangle subtends at
 * the centre depends on its vertices' directions only, which the perturbation keeps, so
 * u_l'm' = a * Q[Y Y_l'm'] where Q is the estimator's quadrature rule (a third of each triangle's solid
 * angle to each corner). Q integrates smooth functions to second order in the mesh spacing h ~ 1/nshell,
 * so u_l'm' / a -> delta_{ll'} delta_{mm'} with an error that shrinks 4x when nshell doubles (measured:
 * 3.9-4.0x for every mode below). The tolerance at nshell 20 is twice the largest error measured there
 * (2.9e-3, l <= 4, lmax 6), and the convergence check asks for at least a 3x decrease from nshell 20 to
 * 40, which a first-order rule (2x) fails. The vertex centre of mass moves by O(a h^2), which adds an
 * O(a^2) term: a = 1e-3 keeps it far below the tolerance. */
#define _POSIX_C_SOURCE 200809L

#include "harness.h"
#include "shmodes.h"
#include "ulm2.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "params.h"
#include "rng.h"
#include "vesicle.h"

static const double PI = 3.14159265358979323846;

/* Real orthonormal harmonics written out (no Condon-Shortley phase, as GSL with csphase = +1). */
static double y20(double ct, double st, double ph) { (void)st, (void)ph; return sqrt(5 / (16 * PI)) * (3 * ct * ct - 1); }
static double y21c(double ct, double st, double ph) { return sqrt(15 / (4 * PI)) * st * ct * cos(ph); }
static double y22c(double ct, double st, double ph) { (void)ct; return sqrt(15 / (16 * PI)) * st * st * cos(2 * ph); }
static double y3m2(double ct, double st, double ph) { return sqrt(105 / (16 * PI)) * st * st * ct * sin(2 * ph); }
static double y40(double ct, double st, double ph)
{
    (void)st, (void)ph;
    return 3 / (16 * sqrt(PI)) * (35 * ct * ct * ct * ct - 30 * ct * ct + 3);
}

typedef double (*harmonic)(double ct, double st, double ph);

/* A vesicle of nshell on the sphere of radius R about the origin, perturbed by sum_k a[k] Y_k. */
static int make_shape(ts_vesicle *v, int nshell, double R, int n, const harmonic *Y, const double *a)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = nshell;
    p.ncmc = 0;
    ts_rng *rng = ts_rng_create(1);
    int rc = ts_vesicle_create(v, &p, rng);
    ts_rng_destroy(rng);
    if (rc != 0) return -1;
    for (int32_t i = 0; i < v->m.nv; i++) {
        double *x = v->m.x[i];
        double r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        double ct = x[2] / r, st = sqrt(x[0] * x[0] + x[1] * x[1]) / r, ph = atan2(x[1], x[0]);
        double u = 0;
        for (int k = 0; k < n; k++) u += a[k] * Y[k](ct, st, ph);
        for (int c = 0; c < 3; c++) x[c] *= R * (1 + u) / r;
    }
    return ts_vesicle_refresh(v);
}

static void test_sphere(void)
{
    const int lmax = 8;
    const double R = 7.5;
    ts_vesicle v;
    CHECK(make_shape(&v, 12, R, 0, NULL, NULL) == 0);
    ts_shmodes s;
    CHECK(ts_shmodes_init(&s, lmax, v.m.nv) == 0);
    CHECK(ts_shmodes_compute(&s, &v) == 0);
    CHECK_NEAR(s.R, R, 0, 1e-12);
    double wsum = 0;
    for (int32_t i = 0; i < v.m.nv; i++) wsum += s.weight[i];
    CHECK_NEAR(wsum, 4 * PI, 0, 1e-12); /* the solid angles close the sphere */
    double worst = 0;
    for (int k = 0; k < ts_shm_nlm(lmax); k++) worst = fmax(worst, fabs(s.ulm[k]));
    CHECK_MSG(worst < 1e-12, "largest |u_lm| on a sphere: %g", worst);
    /* the same sphere moved off the origin: the estimator works about the centre of mass */
    for (int32_t i = 0; i < v.m.nv; i++) v.m.x[i][0] += 3.25, v.m.x[i][2] -= 1.5;
    CHECK(ts_vesicle_refresh(&v) == 0);
    CHECK(ts_shmodes_compute(&s, &v) == 0);
    CHECK_NEAR(s.R, R, 0, 1e-12);
    worst = 0;
    for (int k = 0; k < ts_shm_nlm(lmax); k++) worst = fmax(worst, fabs(s.ulm[k]));
    CHECK_MSG(worst < 1e-12, "largest |u_lm| on a displaced sphere: %g", worst);
    /* a mesh of another size is refused, with NaN results */
    ts_shmodes t;
    CHECK(ts_shmodes_init(&t, 2, v.m.nv + 1) == 0);
    CHECK(ts_shmodes_compute(&t, &v) == -1 && isnan(t.R) && isnan(t.ulm[0]));
    ts_shmodes_free(&t);
    CHECK(ts_shmodes_init(&t, -1, 10) == -1 && t.ulm == NULL);
    ts_shmodes_free(&s);
    ts_vesicle_free(&v);
}

/* Largest |u_l'm'/a - delta| over l' <= lmax for the shape R (1 + a Y_(l,m)); *self gets the error at
 * (l, m) itself, *cross the largest elsewhere (orthogonality, across l and within). */
static void one_mode(int nshell, harmonic Y, int l, int m, double *self, double *cross, double *p_lm)
{
    const int lmax = 6;
    const double a = 1e-3, R = 10;
    ts_vesicle v;
    CHECK(make_shape(&v, nshell, R, 1, &Y, &a) == 0);
    ts_shmodes s;
    CHECK(ts_shmodes_init(&s, lmax, v.m.nv) == 0);
    CHECK(ts_shmodes_compute(&s, &v) == 0);
    *self = *cross = 0;
    for (int L = 0; L <= lmax; L++)
        for (int M = -L; M <= L; M++) {
            double r = s.ulm[ts_shm_lm(L, M)] / a;
            if (L == l && M == m) *self = fabs(r - 1);
            else *cross = fmax(*cross, fabs(r));
        }
    *p_lm = ts_shmodes_power_lm(&s, l, m < 0 ? -m : m) / (a * a);
    ts_shmodes_free(&s);
    ts_vesicle_free(&v);
}

static void test_perturbed(void)
{
    static const struct {
        harmonic Y;
        int l, m;
        double p; /* |u_lm^c|^2 / a^2 in the complex convention: 1 for m = 0, 1/2 for m != 0 */
    } modes[] = {{y20, 2, 0, 1.0}, {y21c, 2, 1, 0.5}, {y22c, 2, 2, 0.5}, {y3m2, 3, -2, 0.5}, {y40, 4, 0, 1.0}};
    for (size_t k = 0; k < sizeof modes / sizeof *modes; k++) {
        double s20, c20, p20, s40, c40, p40;
        one_mode(20, modes[k].Y, modes[k].l, modes[k].m, &s20, &c20, &p20);
        one_mode(40, modes[k].Y, modes[k].l, modes[k].m, &s40, &c40, &p40);
        fprintf(stderr, "  Y(%d,%d): nshell 20: self %.2e cross %.2e; nshell 40: self %.2e cross %.2e\n",
                modes[k].l, modes[k].m, s20, c20, s40, c40);
        CHECK_MSG(s20 < 6e-3 && c20 < 6e-3, "Y(%d,%d) at nshell 20: %g %g", modes[k].l, modes[k].m, s20, c20);
        CHECK_MSG(s40 < s20 / 3 && c40 < c20 / 3, "Y(%d,%d): no second-order convergence: %g -> %g, %g -> %g",
                  modes[k].l, modes[k].m, s20, s40, c20, c40);
        CHECK_NEAR(p40, modes[k].p, 3e-3 * modes[k].p, 0); /* (1 + 1.5e-3)^2 */
    }
}

/* Two modes of different l at once: each is recovered, nothing leaks into the other degrees. */
static void test_two_modes(void)
{
    const harmonic Y[2] = {y22c, y3m2};
    const double a[2] = {2e-3, -1e-3};
    ts_vesicle v;
    CHECK(make_shape(&v, 30, 10, 2, Y, a) == 0);
    ts_shmodes s;
    CHECK(ts_shmodes_init(&s, 5, v.m.nv) == 0);
    CHECK(ts_shmodes_compute(&s, &v) == 0);
    CHECK_NEAR(s.ulm[ts_shm_lm(2, 2)], a[0], 0.01 * fabs(a[0]), 0);
    CHECK_NEAR(s.ulm[ts_shm_lm(3, -2)], a[1], 0.01 * fabs(a[1]), 0);
    double P[6];
    ts_shmodes_power_l(5, s.ulm, P);
    /* P_l = sum_m u_lm^2 / (2l+1), and the complex powers of m >= 0 add up to the same sum */
    CHECK_NEAR(P[2], a[0] * a[0] / 5, 0.03 * a[0] * a[0] / 5, 0);
    CHECK_NEAR(P[3], a[1] * a[1] / 7, 0.03 * a[1] * a[1] / 7, 0);
    for (int l = 0; l <= 5; l++) {
        double sum = ts_shmodes_power_lm(&s, l, 0);
        for (int m = 1; m <= l; m++) sum += 2 * ts_shmodes_power_lm(&s, l, m);
        CHECK_NEAR(sum / (2 * l + 1), P[l], 1e-30, 1e-12);
    }
    for (int l = 0; l <= 5; l++)
        if (l != 2 && l != 3) CHECK_MSG(P[l] < 1e-4 * P[3], "P_%d = %g leaks", l, P[l]);
    ts_shmodes_free(&s);
    ts_vesicle_free(&v);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char *buf = calloc(1, 1 << 16);
    size_t n = buf ? fread(buf, 1, (1 << 16) - 1, f) : 0;
    (void)n;
    fclose(f);
    return buf;
}

static void test_writer(void)
{
    char h[256];
    size_t n = ts_ulm2_header(2, h, sizeof h);
    CHECK(strcmp(h, "timestep,OuterLoop,R,l0m0,l1m0,l1m1,l2m0,l2m1,l2m2") == 0);
    CHECK(n == strlen(h));
    CHECK(ts_ulm2_header(2, NULL, 0) == n);

    /* a spectrum set by hand: real u_1,-1 = 3, u_10 = 2, u_11 = 4, u_2,-2 = 1, u_22 = -1 */
    ts_shmodes s;
    CHECK(ts_shmodes_init(&s, 2, 10) == 0);
    s.ulm[ts_shm_lm(1, -1)] = 3;
    s.ulm[ts_shm_lm(1, 0)] = 2;
    s.ulm[ts_shm_lm(1, 1)] = 4;
    s.ulm[ts_shm_lm(2, -2)] = 1;
    s.ulm[ts_shm_lm(2, 2)] = -1;
    s.R = 6.5;
    char path[] = "/tmp/ts_test_ulm2_XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    ts_ulm2 f;
    CHECK(ts_ulm2_open(&f, path, 2, false, stderr) == 0);
    CHECK(ts_ulm2_row(&f, 0, 3, &s, stderr) == 0);
    CHECK(ts_ulm2_close(&f, stderr) == 0);
    /* continuing: the header is kept, the row appended */
    CHECK(ts_ulm2_open(&f, path, 2, true, stderr) == 0);
    s.R = 0.25;
    CHECK(ts_ulm2_row(&f, 1, 4, &s, stderr) == 0);
    CHECK(ts_ulm2_close(&f, stderr) == 0);
    char *text = slurp(path);
    CHECK_MSG(text && strcmp(text, "timestep,OuterLoop,R,l0m0,l1m0,l1m1,l2m0,l2m1,l2m2\n"
                                   "0,3,6.5,0,4,12.5,0,0,1\n"
                                   "1,4,0.25,0,4,12.5,0,0,1\n") == 0,
              "%s", text ? text : "(unreadable)");
    free(text);
    /* another L: appending is refused (2), the file is left alone */
    FILE *sink = fopen("/dev/null", "w");
    CHECK(ts_ulm2_open(&f, path, 3, true, sink) == 2 && f.fp == NULL);
    fclose(sink);
    text = slurp(path);
    CHECK(text && strstr(text, "1,4,0.25") != NULL);
    free(text);
    remove(path);
    ts_shmodes_free(&s);
}

TEST_MAIN("shmodes", test_sphere, test_perturbed, test_two_modes, test_writer)
