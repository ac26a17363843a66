/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "phase.h"

#include <math.h>

void ts_phase_thresholds_for(int32_t nv, ts_phase_thresholds *t)
{
    const double s = (double)nv / (double)TS_PHASE_REF_N;
    t->gas_mean = 1.5;
    t->flat_lambda1 = 50.0 * s;
    t->elong_lo = 80.0 * s;
    t->elong_hi = 150.0 * s;
    t->pearl_lp = 0.375;
    t->mixed_lp = 1.875;
}

ts_phase ts_phase_classify(const ts_phase_input *in, const ts_phase_thresholds *t)
{
    if (!in->steady) return TS_PHASE_UNSTEADY;
    if (!(in->ncmc > 0.0)) return TS_PHASE_BARE;
    if (in->mean_cluster < t->gas_mean) return TS_PHASE_GAS;
    if (in->lambda1 < t->flat_lambda1) return TS_PHASE_FLAT;
    if (in->lambda2 > t->elong_lo && in->lambda2 < t->elong_hi) return TS_PHASE_ELONGATED;
    if (in->lbar_p < t->pearl_lp) return TS_PHASE_PEARLING;
    if (in->lbar_p <= t->mixed_lp) return TS_PHASE_MIXED;
    return TS_PHASE_BUDS;
}

const char *ts_phase_name(ts_phase p)
{
    static const char *const names[TS_PHASE_COUNT] = {
        [TS_PHASE_UNSTEADY] = "unsteady", [TS_PHASE_BARE] = "bare",           [TS_PHASE_GAS] = "gas",
        [TS_PHASE_FLAT] = "flat",         [TS_PHASE_ELONGATED] = "elongated", [TS_PHASE_PEARLING] = "pearling",
        [TS_PHASE_MIXED] = "mixed",       [TS_PHASE_BUDS] = "buds"};
    return (int)p >= 0 && p < TS_PHASE_COUNT ? names[p] : "?";
}
