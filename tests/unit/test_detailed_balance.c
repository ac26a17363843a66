/* SPDX-License-Identifier: GPL-3.0-or-later
 * Detailed balance of each move type, checked directly on random states (issue 20, docs/validation.md).
 *
 * P(x) T(x -> y) = P(y) T(y -> x) with T = proposal density q times acceptance a. The parts:
 *  - proposal_density: the vertex move's displacement has the documented density (docs/physics.md:
 *    radius uniform in [0, stepsize], direction uniform on the sphere), which is symmetric,
 *    q(d) = q(-d): Kolmogorov-Smirnov tests of r/h, (1 + cos theta)/2 and phi/2pi against U(0, 1) over
 *    200 000 proposals (each D sqrt(n) < 2.0, p about 7e-4 under the documented law), and the direction
 *    independent of the radius (the mean of cos theta over the upper and the lower half of r, each
 *    within 4 standard errors of 0);
 *  - vertex_balance: on a vesicle with bending, spontaneous curvature, CMC binding and step adhesion,
 *    after 150 sweeps: for 3000 (vertex, displacement) pairs, the move is allowed by the kernel exactly
 *    when the documented hard constraints allow it, and its acceptance is min(1, exp(-dE)) with dE from
 *    the independent energy (exact_model.h): at u = exp(-dE)(1 + 1e-7) the kernel rejects, at
 *    exp(-dE)(1 - 1e-7) it accepts, and the same for the reverse move from y with -dE. Then
 *    a(x->y)/a(y->x) = exp(-(E(y) - E(x))) = P(y)/P(x): detailed balance;
 *  - flip_balance: the same for bond flips on random bonds (4000 per state, states from seeds 9, 10, ...
 *    until at least 150 flips were allowed and 10 of them changed a binding energy): the flip is allowed exactly when the
 *    documented tests allow it (valences stay in [4, 10], the new bond at most dmax, the opposite vertices
 *    not yet neighbours), the reverse of the flip of bond b is the flip of the same bond b (so, with the
 *    bond drawn uniformly, q is the same both ways) and it restores the rings, and both acceptances are
 *    min(1, exp(-+dE)) with dE from the independent energy including the binding;
 *  - active_rule: for active CMC vertices (f = 1, force model 0) the acceptance is min(1, exp(-(dE - W)))
 *    with W = f n(y) . d and n(y) the outward normal at the trial position (docs/physics-forces.md),
 *    from the independent energy and normal. The active move has no reverse balance (the direction
 *    differs between x and y), so only the documented rule is checked. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "exact_model.h"
#include "harness.h"
#include "moves.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

#define TS_PI 3.14159265358979323846

/* Kolmogorov-Smirnov distance of n values (sorted in place) from U(0, 1). */
static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double ks_uniform(double *u, long n)
{
    qsort(u, (size_t)n, sizeof *u, cmp_double);
    double d = 0;
    for (long k = 0; k < n; k++) d = fmax(d, fmax(fabs((k + 1.0) / n - u[k]), fabs(u[k] - (double)k / n)));
    return d;
}

#define NPROP 200000

static void proposal_density(void)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 4;
    p.ncmc = 0;
    p.stepsize = 0.2;
    ts_rng *rng = ts_rng_create(5);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    static double r[NPROP], ct[NPROP], ph[NPROP];
    for (long s = 0; s < NPROP; s++) {
        ts_move_info info;
        ts_move_vertex(&v, (int32_t)(s % v.m.nv), rng, &info);
        const double *d = info.dx, rr = sqrt(xm_dot(d, d));
        r[s] = rr / p.stepsize;
        ct[s] = d[2] / rr;
        ph[s] = (atan2(d[1], d[0]) + TS_PI) / (2 * TS_PI);
    }
    /* independence of direction and radius: cos theta over the small and the large radii */
    double c_lo = 0, c_hi = 0;
    long n_lo = 0, n_hi = 0;
    for (long s = 0; s < NPROP; s++) {
        if (r[s] < 0.5) c_lo += ct[s], n_lo++;
        else c_hi += ct[s], n_hi++;
    }
    c_lo /= n_lo, c_hi /= n_hi;
    const double se_lo = sqrt(1.0 / 3 / n_lo), se_hi = sqrt(1.0 / 3 / n_hi);
    for (long s = 0; s < NPROP; s++) ct[s] = 0.5 * (1 + ct[s]);
    const double Dr = ks_uniform(r, NPROP) * sqrt(NPROP), Dc = ks_uniform(ct, NPROP) * sqrt(NPROP),
                 Dp = ks_uniform(ph, NPROP) * sqrt(NPROP);
    fprintf(stderr, "  KS D sqrt(n): r/h %.3f, cos theta %.3f, phi %.3f; <cos theta> r < h/2: %.4f, r > h/2: %.4f\n", Dr,
            Dc, Dp, c_lo, c_hi);
    CHECK_MSG(Dr < 2.0, "radius not uniform in [0, h]: %.3f", Dr);
    CHECK_MSG(Dc < 2.0, "cos theta not uniform: %.3f", Dc);
    CHECK_MSG(Dp < 2.0, "phi not uniform: %.3f", Dp);
    CHECK(fabs(c_lo) < 4 * se_lo && fabs(c_hi) < 4 * se_hi);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* A vesicle with every passive term of exact_model.h: nshell 5, kappa 5, 30 CMC (c0 0.5, w 1.2, f as
 * given), step adhesion (ad_w 0.8, dz 0.4) with the floor just under the bottom apex; 150 sweeps. */
static void make_state(ts_vesicle *v, ts_rng *rng, double f)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 5;
    p.kappa = 5.0;
    p.ncmc = 30;
    p.c0 = 0.5;
    p.w = 1.2;
    p.f = f;
    p.stepsize = 0.15;
    p.adhesion_on = true;
    p.adhesion_model = TS_ADH_STEP;
    p.adhesion_strength = 0.8;
    p.adhesion_cutoff = 0.4;
    p.z_adhesion = -5 * sqrt(1.44 - pow(1.2 / (2 * sin(TS_PI / 5)), 2)) - 0.05;
    CHECK(ts_vesicle_create(v, &p, rng) == 0);
    for (int s = 0; s < 150; s++) ts_sweep(v, rng);
}

/* Move vertex i by d; 1 if the kernel accepted. */
static bool try_move(ts_vesicle *v, int32_t i, const double d[3], double u, ts_move_result *res)
{
    ts_move_result r = ts_move_vertex_by(v, i, d, u, NULL);
    if (res) *res = r;
    return r == TS_MOVE_ACCEPTED;
}

/* Back from the current position of i to xo (forced). */
static void move_back(ts_vesicle *v, int32_t i, const double xo[3])
{
    double d[3];
    xm_sub(xo, v->m.x[i], d);
    CHECK(try_move(v, i, d, -1.0, NULL));
}

static bool is_hard(ts_move_result r)
{
    return r == TS_REJ_BOND_LENGTH || r == TS_REJ_SELF_AVOID || r == TS_REJ_FLOOR;
}

/* The acceptance at x of the move d is min(1, exp(-dE)): rejected just above the threshold, accepted
 * just below it (then the state is y). Returns false on a mismatch. */
static bool check_threshold(ts_vesicle *v, int32_t i, const double d[3], double dE, const double xo[3])
{
    bool ok = true;
    if (dE > 1e-6) {
        ts_move_result r;
        ok &= !try_move(v, i, d, exp(-dE) * (1 + 1e-7), &r) && r == TS_REJ_METROPOLIS;
        if (!ok) {
            if (r == TS_MOVE_ACCEPTED) move_back(v, i, xo);
            return false;
        }
        ok &= try_move(v, i, d, exp(-dE) * (1 - 1e-7), NULL);
    } else if (dE < -1e-6) {
        ok &= try_move(v, i, d, 1.0, NULL);
    } else {
        ok &= try_move(v, i, d, -1.0, NULL); /* too close to the threshold to tell */
    }
    return ok;
}

/* A displacement d of vertex i drawn uniformly in the ball of radius stepsize (any law would do: only
 * the two positions matter here), its old position in xo, and *c the independent model with i at
 * xo + d. Returns the model's local energy at xo. */
static double trial_position(const ts_vesicle *v, int32_t i, ts_rng *rng, double d[3], double xo[3], xm_ctx *c)
{
    do
        for (int q = 0; q < 3; q++) d[q] = v->p.stepsize * (2 * ts_rng_uniform(rng) - 1);
    while (xm_dot(d, d) > v->p.stepsize * v->p.stepsize);
    memcpy(xo, v->m.x[i], 3 * sizeof xo[0]);
    *c = (xm_ctx){v, i, {xo[0], xo[1], xo[2]}};
    const double Ex = xm_local_energy(c);
    for (int q = 0; q < 3; q++) c->xm[q] = xo[q] + d[q];
    return Ex;
}

static void vertex_balance(void)
{
    ts_rng *rng = ts_rng_create(8);
    ts_vesicle v;
    make_state(&v, rng, 0.0);
    long tried = 0, allowed = 0, hard_mismatch = 0, fwd_bad = 0, rev_bad = 0, uphill = 0, adh = 0;
    for (int t = 0; t < 3000; t++) {
        const int32_t i = (int32_t)ts_rng_uniform_int(rng, (uint32_t)v.m.nv);
        double d[3], xo[3];
        xm_ctx c;
        const double Ex = trial_position(&v, i, rng, d, xo, &c);
        const bool ok = xm_allowed(&c);
        const double Ey = ok ? xm_local_energy(&c) : NAN, dE = Ey - Ex;
        tried++;
        if (!ok) {
            ts_move_result r;
            const bool acc = try_move(&v, i, d, -1.0, &r);
            if (acc) move_back(&v, i, xo);
            hard_mismatch += !is_hard(r);
            continue;
        }
        allowed++;
        uphill += dE > 0;
        adh += xm_adhesion(&c, i) != 0;
        if (!check_threshold(&v, i, d, dE, xo)) {
            fwd_bad++;
            if (memcmp(v.m.x[i], xo, sizeof xo) != 0) move_back(&v, i, xo);
            continue;
        }
        /* now at y: the reverse move, -dE */
        double back[3];
        xm_sub(xo, v.m.x[i], back);
        double yo[3];
        memcpy(yo, v.m.x[i], sizeof yo);
        if (!check_threshold(&v, i, back, -dE, yo)) {
            rev_bad++;
            if (memcmp(v.m.x[i], yo, sizeof yo) == 0) move_back(&v, i, xo);
        }
    }
    const char *why;
    fprintf(stderr,
            "  vertex moves: %ld tried, %ld allowed (%ld uphill, %ld ending in the adhesion well), hard-check "
            "mismatches %ld, forward acceptance wrong %ld, reverse wrong %ld\n",
            tried, allowed, uphill, adh, hard_mismatch, fwd_bad, rev_bad);
    CHECK(allowed > 1000 && uphill > 300);
    CHECK_MSG(hard_mismatch == 0, "%ld moves the hard constraints forbid were not hard-rejected", hard_mismatch);
    CHECK_MSG(fwd_bad == 0 && rev_bad == 0, "acceptance differs from min(1, exp(-dE)): %ld forward, %ld reverse",
              fwd_bad, rev_bad);
    CHECK(ts_vesicle_check_caches(&v, &why) == 0);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* The documented flip tests of bond b from the rings alone: quad (it, k, km, kp). */
static bool flip_allowed(const ts_vesicle *v, int32_t b, int32_t q[4])
{
    const ts_mesh *m = &v->m;
    const int32_t it = m->bond[b][0], k = m->bond[b][1];
    const int j = ts_mesh_ring_index(m, it, k), n = m->nn[it];
    const int32_t km = m->ring[it][(j + n - 1) % n], kp = m->ring[it][(j + 1) % n];
    q[0] = it, q[1] = k, q[2] = km, q[3] = kp;
    if (m->nn[it] <= TS_MIN_VALENCE || m->nn[k] <= TS_MIN_VALENCE || m->nn[km] >= TS_MAX_VALENCE ||
        m->nn[kp] >= TS_MAX_VALENCE)
        return false;
    double d[3];
    xm_sub(m->x[km], m->x[kp], d);
    if (xm_dot(d, d) > v->p.dmax * v->p.dmax) return false;
    for (int a = 0; a < m->nn[km]; a++)
        if (m->ring[km][a] == kp) return false;
    return true;
}

static bool bond_is(const ts_vesicle *v, int32_t b, int32_t p, int32_t q)
{
    const int32_t *B = v->m.bond[b];
    return (B[0] == p && B[1] == q) || (B[0] == q && B[1] == p);
}

static bool flip_threshold(ts_vesicle *v, int32_t b, double dE)
{
    if (dE > 1e-6) {
        if (ts_move_flip_u(v, b, exp(-dE) * (1 + 1e-7), NULL) != TS_REJ_METROPOLIS) return false;
        return ts_move_flip_u(v, b, exp(-dE) * (1 - 1e-7), NULL) == TS_MOVE_ACCEPTED;
    }
    return ts_move_flip_u(v, b, dE < -1e-6 ? 1.0 : -1.0, NULL) == TS_MOVE_ACCEPTED;
}

/* Bond flips on random bonds of one state (seed): adds to the counts c[7] = tried, allowed, binding
 * changed, test mismatches, topology errors, forward and reverse acceptance wrong. */
static void flip_balance_state(uint64_t seed, long c[7])
{
    ts_rng *rng = ts_rng_create(seed);
    ts_vesicle v;
    make_state(&v, rng, 0.0);
    xm_ctx x = {&v, -1, {0, 0, 0}};
    long tried = 0, allowed = 0, mismatch = 0, fwd_bad = 0, rev_bad = 0, topo_bad = 0, binding = 0;
    for (int t = 0; t < 4000; t++) {
        const int32_t b = (int32_t)ts_rng_uniform_int(rng, (uint32_t)v.m.nb);
        int32_t q[4];
        const bool ok = flip_allowed(&v, b, q);
        tried++;
        const double EA = xm_total_energy(&x);
        const ts_move_result r = ts_move_flip_u(&v, b, -1.0, NULL);
        if (!ok) {
            mismatch += r == TS_MOVE_ACCEPTED;
            if (r == TS_MOVE_ACCEPTED) ts_move_flip_u(&v, b, -1.0, NULL);
            continue;
        }
        allowed++;
        if (r != TS_MOVE_ACCEPTED) {
            mismatch++;
            continue;
        }
        topo_bad += !bond_is(&v, b, q[2], q[3]);
        const double dE = xm_total_energy(&x) - EA;
        binding += xm_binding(&v, q[2], q[3]) != 0 || xm_binding(&v, q[0], q[1]) != 0;
        /* at y: the reverse (the same bond) must be allowed with acceptance min(1, exp(dE)) */
        int32_t qr[4];
        if (!flip_allowed(&v, b, qr)) topo_bad++;
        if (!flip_threshold(&v, b, -dE)) {
            rev_bad++;
            if (bond_is(&v, b, q[2], q[3])) ts_move_flip_u(&v, b, -1.0, NULL);
            continue;
        }
        topo_bad += !bond_is(&v, b, q[0], q[1]);
        /* back at x: the forward acceptance */
        if (!flip_threshold(&v, b, dE)) {
            fwd_bad++;
            if (bond_is(&v, b, q[2], q[3])) ts_move_flip_u(&v, b, -1.0, NULL);
            continue;
        }
        CHECK(ts_move_flip_u(&v, b, -1.0, NULL) == TS_MOVE_ACCEPTED); /* and back to x */
    }
    const char *why;
    CHECK(ts_vesicle_check_caches(&v, &why) == 0);
    CHECK(ts_mesh_validate(&v.m, &why) == 0);
    const long add[7] = {tried, allowed, binding, mismatch, topo_bad, fwd_bad, rev_bad};
    for (int k = 0; k < 7; k++) c[k] += add[k];
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* States from seeds 9, 10, ... until enough flips were allowed and enough of them changed a binding
 * energy (at most 12 states): how many a state offers depends on where its CMC sit. 4000 attempts
 * give 68-153 allowed flips and 0-22 with the binding changed, by seed; about half the states have
 * none whose binding changes. */
static void flip_balance(void)
{
    long c[7] = {0, 0, 0, 0, 0, 0, 0};
    int states = 0;
    for (uint64_t seed = 9; states < 12 && (c[1] <= 150 || c[2] <= 10); seed++, states++) flip_balance_state(seed, c);
    fprintf(stderr, "  %d states\n", states);
    fprintf(stderr,
            "  flips: %ld tried, %ld allowed (%ld with binding changed), test mismatches %ld, topology %ld, forward "
            "acceptance wrong %ld, reverse wrong %ld\n",
            c[0], c[1], c[2], c[3], c[4], c[5], c[6]);
    CHECK(c[1] > 150 && c[2] > 10);
    CHECK_MSG(c[3] == 0 && c[4] == 0, "flip tests or topology: %ld, %ld", c[3], c[4]);
    CHECK_MSG(c[5] == 0 && c[6] == 0, "flip acceptance differs from min(1, exp(-dE)): %ld forward, %ld reverse", c[5],
              c[6]);
}

static void active_rule(void)
{
    ts_rng *rng = ts_rng_create(10);
    ts_vesicle v;
    make_state(&v, rng, 1.0);
    long tried = 0, bad = 0, pushed = 0;
    for (int t = 0; t < 20000 && tried < 1500; t++) {
        const int32_t i = (int32_t)ts_rng_uniform_int(rng, (uint32_t)v.m.nv);
        if (!(v.type[i] & TS_TYPE_ACTIVE)) continue;
        double d[3], xo[3];
        xm_ctx c;
        const double Ex = trial_position(&v, i, rng, d, xo, &c);
        if (!xm_allowed(&c)) continue;
        double a, k, n[3];
        xm_vertex(&c, i, &a, &k, n);
        const double W = v.f[i] * xm_dot(n, d);
        const double dE = xm_local_energy(&c) - Ex - W;
        tried++;
        pushed += W > 0;
        if (!check_threshold(&v, i, d, dE, xo)) bad++;
        if (memcmp(v.m.x[i], xo, sizeof xo) != 0) move_back(&v, i, xo);
    }
    fprintf(stderr, "  active moves: %ld tried (%ld along the normal), acceptance wrong %ld\n", tried, pushed, bad);
    CHECK(tried >= 1000);
    CHECK_MSG(bad == 0, "%ld active moves not accepted with min(1, exp(-(dE - W)))", bad);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

TEST_MAIN("detailed_balance", proposal_density, vertex_balance, flip_balance, active_rule)
