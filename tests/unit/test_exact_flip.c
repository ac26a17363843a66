/* SPDX-License-Identifier: GPL-3.0-or-later
 * An exact two-state system for the bond flip (issue 20, docs/validation.md "Tests with known answers").
 *
 * All vertices of a small vesicle (nshell 3) are frozen and only one bond b = (it, k) of a flat face is
 * offered to the real flip (ts_move_flip), over and over. The flip takes it to (km, kp) and the next
 * accepted attempt back, so the chain has two states A and B, and with the Metropolis rule
 * P(B) = 1 / (1 + exp(E_B - E_A)). E_B - E_A comes from the independent energy of exact_model.h:
 * the bending of the four quad vertices with the flipped rings, and the binding of the new bond when
 * km and kp are CMC with the bonding bit. The bond is one whose flip costs 1-3 k_BT of bending
 * (kappa 1.5), or 2.5-6 in the binding case (kappa 3), where w is chosen so that E_B - E_A = 1.5 with the
 * binding's sign as documented (the wrong sign gives E_B - E_A > 6). The fraction of attempts that end in B is compared with P(B) with the exact standard error of
 * a two-state Markov chain, sigma^2 = P_A P_B (1 + lambda) / ((1 - lambda) n), lambda = 1 - a - b
 * (a, b the two acceptance probabilities): |z| < 4. 4 x 10^5 attempts per case.
 * dmax is 2.3 here so that the flipped diagonal of the bipyramid's faces (up to 1.2 sqrt 3 = 2.08) is
 * allowed; nothing else depends on dmax without vertex moves. */
#include <math.h>
#include <stdio.h>

#include "exact_model.h"
#include "harness.h"
#include "moves.h"
#include "rng.h"
#include "vesicle.h"

#define NATTEMPTS 400000

static bool bond_is(const ts_vesicle *v, int32_t b, int32_t p, int32_t q)
{
    const int32_t *B = v->m.bond[b];
    return (B[0] == p && B[1] == q) || (B[0] == q && B[1] == p);
}

static void two_state(bool binding, double kappa)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 3;
    p.ncmc = 0;
    p.kappa = kappa;
    p.c0 = 0.0;
    p.f = 0.0;
    p.dmax = 2.3;
    ts_rng *rng = ts_rng_create(21);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    /* a bond whose four quad vertices have valence 6 and whose flip costs between lo and hi in bending
     * (independent energy; flipped by force, u < 0, and back) */
    const double lo = binding ? 2.5 : 1.0, hi = binding ? 6.0 : 3.0;
    xm_ctx c = {&v, -1, {0, 0, 0}};
    int32_t b = -1, it = -1, k = -1, km = -1, kp = -1;
    for (int32_t e = 0; e < v.m.nb && b < 0; e++) {
        const int32_t a0 = v.m.bond[e][0], a1 = v.m.bond[e][1];
        const int j = ts_mesh_ring_index(&v.m, a0, a1), n = v.m.nn[a0];
        const int32_t m0 = v.m.ring[a0][(j + n - 1) % n], p0 = v.m.ring[a0][(j + 1) % n];
        if (v.m.nn[a0] != 6 || v.m.nn[a1] != 6 || v.m.nn[m0] != 6 || v.m.nn[p0] != 6) continue;
        const double E0 = xm_total_energy(&c);
        if (ts_move_flip_u(&v, e, -1.0, NULL) != TS_MOVE_ACCEPTED) continue;
        const double dE = xm_total_energy(&c) - E0;
        CHECK(ts_move_flip_u(&v, e, -1.0, NULL) == TS_MOVE_ACCEPTED);
        if (dE >= lo && dE <= hi) b = e, it = a0, k = a1, km = m0, kp = p0;
    }
    CHECK(b >= 0);
    if (b < 0) return;
    if (binding) {
        ts_vesicle_set_species(&v, km, 1);
        ts_vesicle_set_species(&v, kp, 1);
    }
    /* E_B - E_A from the independent energy: flip by force (u < 0), measure, flip back by force */
    double w = 0;
    for (int pass = 0; pass < 2; pass++) {
        v.p.species[1].w = w;
        for (int32_t q = 0; q < v.m.nv; q++)
            if (v.species[q] == 1) v.w[q] = w;
        CHECK(ts_vesicle_refresh(&v) == 0);
        const double EA = xm_total_energy(&c);
        CHECK(ts_move_flip_u(&v, b, -1.0, NULL) == TS_MOVE_ACCEPTED);
        CHECK(bond_is(&v, b, km, kp));
        const double EB = xm_total_energy(&c);
        CHECK(ts_move_flip_u(&v, b, -1.0, NULL) == TS_MOVE_ACCEPTED);
        CHECK(bond_is(&v, b, it, k));
        const double dE = EB - EA;
        if (pass == 1 || !binding) {
            /* the run */
            const double a = fmin(1, exp(-dE)), bb = fmin(1, exp(dE)), PB = a / (a + bb), lam = 1 - a - bb;
            long inB = 0;
            for (long s = 0; s < NATTEMPTS; s++) {
                ts_move_flip(&v, b, rng, NULL);
                inB += bond_is(&v, b, km, kp);
            }
            const double frac = (double)inB / NATTEMPTS;
            const double se = sqrt(PB * (1 - PB) * (1 + lam) / (1 - lam) / NATTEMPTS);
            const double z = (frac - PB) / se;
            fprintf(stderr,
                    "  %s, kappa %.1f: bond %d (%d-%d -> %d-%d), w %.4f, E_B - E_A = %.4f: P(B) exact %.5f, "
                    "chain %.5f +- %.5f (z = %.2f)\n",
                    binding ? "bending + binding" : "bending", kappa, b, it, k, km, kp, w, dE, PB, frac, se, z);
            CHECK_MSG(fabs(z) < 4, "P(B) z = %.2f", z);
            CHECK(ts_vesicle_check_caches(&v, NULL) == 0);
            break;
        }
        /* with binding: w such that the flip costs 1.5 with the bond's -w (bending alone dE) */
        w = dE - 1.5;
        CHECK_MSG(w > 0.5, "bending cost of the flip %.3f too small for the binding case", dE);
    }
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

static void flip_bending(void) { two_state(false, 1.5); }
static void flip_binding(void) { two_state(true, 3.0); }

TEST_MAIN("exact_flip", flip_bending, flip_binding)
