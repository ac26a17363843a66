/* SPDX-License-Identifier: GPL-3.0-or-later
 * The fixed-point conversion of the star sums (geometry.h ts_fix4 / ts_unfix4v): exact rounding of
 * x * 2^40 to the nearest integer (ties to even) in range, the way back exact, and no undefined
 * behaviour for lanes out of range (a degenerate triangle: huge cotangents, 0 * inf = NaN, whose
 * result the range test discards). Under UBSan (sanitizer build, no recovery) a signed overflow in the
 * conversion aborts this test. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "geometry.h"
#include "harness.h"

static void test_in_range_exact(void)
{
    /* values with known fixed-point images: k * 2^-40 and halfway points (ties to even) */
    const double two40 = 1099511627776.0;
    const struct { double x; int64_t q; } known[] = {
        {0.0, 0}, {1.0, INT64_C(1) << 40}, {-1.0, -(INT64_C(1) << 40)}, {0.5, INT64_C(1) << 39},
        {3.0 / two40, 3}, {2.5 / two40, 2}, {3.5 / two40, 4}, {-2.5 / two40, -2}, {-3.5 / two40, -4},
        {127.0, INT64_C(127) << 40}, {-2047.0, -(INT64_C(2047) << 40)},
    };
    for (size_t i = 0; i < sizeof known / sizeof known[0]; i += 4) {
        ts_v4d x = {0, 0, 0, 0};
        for (size_t l = 0; l < 4 && i + l < sizeof known / sizeof known[0]; l++) x[l] = known[i + l].x;
        const ts_v4i q = ts_fix4(x);
        const ts_v4d back = ts_unfix4v(q);
        for (size_t l = 0; l < 4 && i + l < sizeof known / sizeof known[0]; l++) {
            CHECK_MSG(q[l] == known[i + l].q, "x = %a: q = %lld, expected %lld", known[i + l].x, (long long)q[l],
                      (long long)known[i + l].q);
            CHECK(back[l] == (double)known[i + l].q / two40);
        }
    }
    /* pseudo-random values below 2^11: against the library's round-to-nearest */
    uint64_t s = 12345;
    for (int i = 0; i < 10000; i++) {
        ts_v4d x;
        for (int l = 0; l < 4; l++) {
            s = s * 6364136223846793005ull + 1442695040888963407ull;
            x[l] = ((double)(s >> 11) / 9007199254740992.0 - 0.5) * 4000.0 / (double)(1 + (s & 1023));
        }
        const ts_v4i q = ts_fix4(x);
        for (int l = 0; l < 4; l++) CHECK(q[l] == (int64_t)nearbyint(x[l] * two40));
    }
}

static void test_out_of_range_defined(void)
{
    /* each of these made the old signed subtraction overflow (a double below -6144, and NaN with the
     * sign bit set, the x86 default NaN of 0 * inf) */
    const ts_v4d x = {-1e300, -INFINITY, -1e5, 1e300};
    const ts_v4d z = {0.0, 0.0, 0.0, 0.0}, inf = {INFINITY, INFINITY, INFINITY, INFINITY};
    ts_v4i q = ts_fix4(x), r = ts_fix4(z * inf);
    (void)ts_unfix4v(q);
    (void)ts_unfix4v(r);
    CHECK(1);
    /* a triangle with two equal corners (zero area) is refused by the 4-lane kernel's range test, the
     * other lanes accepted */
    const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0}, d[3] = {1e-9, 0, 0};
    const double *P[3][4] = {{a, a, a, a}, {b, b, b, d}, {c, b, c, c}};
    ts_tri_soa o;
    ts_tri_fix f[4];
    memset(&o, 0, sizeof o);
    const int mask = ts_geom_tri_compute4(P, &o, 0, f);
    CHECK((mask & 1) != 0);
    CHECK((mask & 2) == 0); /* b == c: no triangle */
    CHECK((mask & 4) != 0);
}

TEST_MAIN("fixpoint", test_in_range_exact, test_out_of_range_defined)
