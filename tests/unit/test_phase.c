/* SPDX-License-Identifier: GPL-3.0-or-later
 * phase: labels of synthetic steady-state measures against the paper's criteria at N = 4502 (the numbers
 * of its phase-diagram section, written here from the paper, not from phase.c), the order of the tests,
 * and the scaling of the gyration thresholds with N. */
#include <math.h>
#include <string.h>

#include "harness.h"
#include "phase.h"

static ts_phase label(int32_t nv, double mean, double l1, double l2, double lp)
{
    ts_phase_thresholds t;
    ts_phase_thresholds_for(nv, &t);
    ts_phase_input in = {.steady = true, .ncmc = 450, .mean_cluster = mean, .lambda1 = l1, .lambda2 = l2,
                         .lbar_p = lp};
    return ts_phase_classify(&in, &t);
}

static void test_paper_thresholds(void)
{
    ts_phase_thresholds t;
    ts_phase_thresholds_for(4502, &t);
    CHECK_NEAR(t.gas_mean, 1.5, 0, 0);
    CHECK_NEAR(t.flat_lambda1, 50.0, 1e-12, 0);
    CHECK_NEAR(t.elong_lo, 80.0, 1e-12, 0);
    CHECK_NEAR(t.elong_hi, 150.0, 1e-12, 0);
    CHECK_NEAR(t.pearl_lp, 0.375, 0, 0);
    CHECK_NEAR(t.mixed_lp, 1.875, 0, 0);
}

static void test_labels_at_4502(void)
{
    /* a sphere of N = 4502 has lambda^2 about R^2/3 ~ 170: neither flat nor elongated */
    CHECK(label(4502, 1.2, 170, 172, NAN) == TS_PHASE_GAS);
    CHECK(label(4502, 1.49, 170, 172, 3.0) == TS_PHASE_GAS);
    CHECK(label(4502, 1.5, 170, 172, 3.0) == TS_PHASE_BUDS); /* 1.5 itself is not gas */
    CHECK(label(4502, 8.0, 30, 200, 1.0) == TS_PHASE_FLAT);
    CHECK(label(4502, 8.0, 50, 200, 1.0) != TS_PHASE_FLAT);
    CHECK(label(4502, 8.0, 60, 120, 0.2) == TS_PHASE_ELONGATED); /* before pearling, as in the paper */
    CHECK(label(4502, 8.0, 60, 80, 0.2) == TS_PHASE_PEARLING);   /* the bounds are open */
    CHECK(label(4502, 8.0, 60, 150, 0.2) == TS_PHASE_PEARLING);
    CHECK(label(4502, 8.0, 160, 170, 0.374) == TS_PHASE_PEARLING);
    CHECK(label(4502, 8.0, 160, 170, 0.375) == TS_PHASE_MIXED);
    CHECK(label(4502, 8.0, 160, 170, 1.875) == TS_PHASE_MIXED); /* the paper's l_p <= 1.875 */
    CHECK(label(4502, 8.0, 160, 170, 1.876) == TS_PHASE_BUDS);
    CHECK(label(4502, 8.0, 20, 120, 0.1) == TS_PHASE_FLAT); /* flat is tested first */
}

static void test_unsteady_and_bare(void)
{
    ts_phase_thresholds t;
    ts_phase_thresholds_for(4502, &t);
    ts_phase_input in = {.steady = false, .ncmc = 450, .mean_cluster = 1.0, .lambda1 = 170, .lambda2 = 170,
                         .lbar_p = NAN};
    CHECK(ts_phase_classify(&in, &t) == TS_PHASE_UNSTEADY);
    in.steady = true;
    in.ncmc = 0;
    in.mean_cluster = 0;
    CHECK(ts_phase_classify(&in, &t) == TS_PHASE_BARE);
    CHECK(strcmp(ts_phase_name(TS_PHASE_UNSTEADY), "unsteady") == 0);
    CHECK(strcmp(ts_phase_name(TS_PHASE_BUDS), "buds") == 0);
    CHECK(strcmp(ts_phase_name(TS_PHASE_PEARLING), "pearling") == 0);
}

/* lambda^2 scales with N (a sphere of N vertices at fixed bond length: A ~ N, R^2 = A/4pi ~ N); l_p and
 * <N> do not. At N = 502 (nshell 10) the flat bound is 50 * 502/4502 = 5.575. */
static void test_scaling(void)
{
    CHECK(label(502, 8.0, 5.5, 20, 1.0) == TS_PHASE_FLAT);
    CHECK(label(502, 8.0, 5.7, 20, 1.0) == TS_PHASE_MIXED);
    CHECK(label(502, 8.0, 6.0, 12.0, 1.0) == TS_PHASE_ELONGATED); /* (8.92, 16.73) */
    CHECK(label(502, 8.0, 6.0, 17.0, 0.3) == TS_PHASE_PEARLING);
    CHECK(label(502, 1.4, 6.0, 17.0, 0.3) == TS_PHASE_GAS);
    ts_phase_thresholds t;
    ts_phase_thresholds_for(9004, &t);
    CHECK_NEAR(t.flat_lambda1, 100.0, 1e-12, 0);
    CHECK_NEAR(t.pearl_lp, 0.375, 0, 0);
}

TEST_MAIN("phase", test_paper_thresholds, test_labels_at_4502, test_unsteady_and_bare, test_scaling)
