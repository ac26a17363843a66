/* SPDX-License-Identifier: GPL-3.0-or-later
 * phase: the phase label of a vesicle from its steady-state measures, by the criteria of the
 * protrusions paper's force-binding phase diagram at N = 4502 (its Fig. 2 and text): gas <N> < 1.5;
 * flat lambda1^2 < 50; elongated 80 < lambda2^2 < 150; pearling lbar_p < 0.375; mixed lbar_p <= 1.875,
 * buds above. The gyration eigenvalues are lengths squared and scale with the area, i.e. with N at a
 * fixed bond length: their thresholds are multiplied by N / 4502. <N> and lbar_p are intensive (a
 * cluster's size and its boundary per CMC are set by c0, w and the bond length, not by N): their
 * thresholds stay. The argument is in docs/analysis.md. Pure: no I/O. */
#ifndef TS_CORE_PHASE_H
#define TS_CORE_PHASE_H

#include <stdbool.h>
#include <stdint.h>

#define TS_PHASE_REF_N 4502 /* the paper's N_vertex (nshell 30) */

typedef enum ts_phase {
    TS_PHASE_UNSTEADY = 0, /* no steady state: no label */
    TS_PHASE_BARE,         /* no CMC at all */
    TS_PHASE_GAS,
    TS_PHASE_FLAT,
    TS_PHASE_ELONGATED,
    TS_PHASE_PEARLING,
    TS_PHASE_MIXED,
    TS_PHASE_BUDS,
    TS_PHASE_COUNT
} ts_phase;

/* Thresholds for a vesicle of nv vertices. */
typedef struct ts_phase_thresholds {
    double gas_mean;      /* <N> below it: gas (1.5) */
    double flat_lambda1;  /* lambda1^2 below it: flat (50 N/4502) */
    double elong_lo;      /* lambda2^2 in (elong_lo, elong_hi): elongated (80, 150 times N/4502) */
    double elong_hi;
    double pearl_lp;      /* lbar_p below it: pearling (0.375) */
    double mixed_lp;      /* lbar_p at or below it: mixed, above: buds (1.875) */
} ts_phase_thresholds;

void ts_phase_thresholds_for(int32_t nv, ts_phase_thresholds *t);

/* The steady-state values the label is read from. */
typedef struct ts_phase_input {
    bool steady;          /* all four measures steady (the caller's verdict) */
    double ncmc;          /* mean number of CMC (0: a bare vesicle) */
    double mean_cluster;  /* <N> */
    double lambda1, lambda2; /* gyration eigenvalues lambda1^2 <= lambda2^2 */
    double lbar_p;        /* NaN when no cluster has more than one CMC */
} ts_phase_input;

/* The label, tested in this order: unsteady, bare, gas, flat, elongated, pearling, mixed, buds. A NaN
 * lbar_p (no cluster larger than 1 but <N> >= 1.5 cannot happen; with NaN the lbar_p tests are false)
 * gives buds only if nothing earlier applies. */
ts_phase ts_phase_classify(const ts_phase_input *in, const ts_phase_thresholds *t);

/* "unsteady", "bare", "gas", "flat", "elongated", "pearling", "mixed", "buds". */
const char *ts_phase_name(ts_phase p);

#endif
