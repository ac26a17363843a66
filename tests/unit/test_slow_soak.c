/* SPDX-License-Identifier: GPL-3.0-or-later
 * Soak (issue 19), label slow: 10^6 sweeps at nshell 10 with every energy term on (bending with CMC
 * spontaneous curvature, CMC binding, active force, pressure, stretching, adhesion to a flat substrate,
 * volume and area constraints). Every 10^4 sweeps: the cached energy terms against a full
 * recomputation from the positions (1e-9 relative, with an absolute floor of 1e-9 times the bending
 * energy for terms that sum to about zero), the incremental caches bit for bit
 * (ts_vesicle_check_caches), the mesh validator; at the end the resident memory has not grown since
 * the first check (no allocation in the move loop, no leak). TS_SOAK_SWEEPS overrides the number of
 * sweeps (a quick look: TS_SOAK_SWEEPS=20000). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "harness.h"
#include "mesh.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

static long rss_kb(void)
{
    FILE *fp = fopen("/proc/self/statm", "r");
    long pages = 0, resident = 0;
    if (fp) {
        if (fscanf(fp, "%ld %ld", &pages, &resident) != 2) resident = 0;
        fclose(fp);
    }
    return resident * 4; /* 4 kB pages on the hosts this runs on; only a difference is used */
}

static bool close_enough(double cached, double full, double scale)
{
    return fabs(cached - full) <= 1e-9 * fabs(full) + 1e-9 * scale;
}

static void test_soak(void)
{
    long sweeps = 1000000;
    const char *env = getenv("TS_SOAK_SWEEPS");
    if (env && atol(env) > 0) sweeps = atol(env);
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 10;
    p.ncmc = 60;
    p.c0 = 0.6;
    p.w = 1.2;
    p.f = 0.6;
    p.kappa = 20;
    p.pressure_on = true;
    p.pressure = 0.05;
    p.stretch_on = true;
    p.xkA0 = 2.0;
    p.constvol = 2;
    p.constarea = 2;
    p.adhesion_on = true;
    p.adhesion_model = TS_ADH_STEP;
    p.adhesion_strength = 1.0;
    p.adhesion_cutoff = 1.0;
    p.z_adhesion = -1e3; /* placed just below the vesicle once it exists */
    ts_rng *rng = ts_rng_create(19);
    CHECK(rng != NULL);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    CHECK(ts_center(&v) == 0);
    double zmin = v.m.x[0][2];
    for (int32_t i = 1; i < v.m.nv; i++) zmin = fmin(zmin, v.m.x[i][2]);
    v.p.z_adhesion = zmin - 0.2;
    CHECK(ts_vesicle_refresh(&v) == 0);
    ts_vesicle_set_targets(&v);
    long rss0 = 0, checks = 0, bad = 0;
    for (long s = 1; s <= sweeps; s++) {
        ts_sweep(&v, rng);
        if (s % 1000 == 0) CHECK(ts_center(&v) == 0);
        if (s % 10000 != 0 && s != sweeps) continue;
        ts_energy c, f;
        ts_energy_sum(&v, &c);
        const char *why = NULL;
        if (ts_vesicle_check_caches(&v, &why) != 0) {
            bad++;
            fprintf(stderr, "sweep %ld: caches: %s\n", s, why);
        }
        if (ts_mesh_validate(&v.m, &why) != 0) {
            bad++;
            fprintf(stderr, "sweep %ld: mesh: %s\n", s, why);
        }
        ts_energy_full(&v, &f);
        const double scale = fabs(f.bending) + fabs(f.binding) + fabs(f.adhesion) + fabs(f.pressure) + fabs(f.stretching);
        const double cv[5] = {c.bending, c.binding, c.adhesion, c.pressure, c.stretching};
        const double fv[5] = {f.bending, f.binding, f.adhesion, f.pressure, f.stretching};
        for (int k = 0; k < 5; k++) {
            if (!isfinite(cv[k]) || !close_enough(cv[k], fv[k], scale)) {
                bad++;
                fprintf(stderr, "sweep %ld: energy term %d: cached %.17g, recomputed %.17g\n", s, k, cv[k], fv[k]);
            }
        }
        checks++;
        if (checks == 1) rss0 = rss_kb();
    }
    const long rss1 = rss_kb();
    CHECK_MSG(bad == 0, "%ld failed checks of %ld", bad, checks);
    CHECK_MSG(rss1 - rss0 <= 256, "resident memory grew from %ld kB to %ld kB", rss0, rss1);
    fprintf(stderr, "soak: %ld sweeps, %ld checks, %ld failed; accepted vertex moves %llu of %llu; RSS %ld -> %ld kB\n",
            sweeps, checks, bad, (unsigned long long)v.count.vertex_result[TS_MOVE_ACCEPTED],
            (unsigned long long)v.count.vertex_attempts, rss0, rss1);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

TEST_MAIN("slow_soak", test_soak)
