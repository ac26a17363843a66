#!/bin/sh
# TEST STUB, not the project's analysis: writes RUNDIR/summary.csv in the format of COMMON.md /
# docs/analysis.md (sweeps,snapshots,steady,phase, then m_mean,m_err,m_tau,m_neff,m_start per
# measure) from RUNDIR/statistics.csv, so that the sweep tests can exercise `trisurf collect` while
# `trisurf analyze` is not built in. Means over all rows; err = sample std / sqrt(rows); tau = 1;
# phase "gas" if the mean cluster size is below 1.5, else "buds"; steady = 1 with 3 rows or more.
# Only the physical columns are read, so the summary of a continued run equals an uninterrupted one's.
# Usage: stub_analyze.sh RUNDIR
set -eu
d=$1
ms=$(sed -n 's/^[[:space:]]*mcsweeps[[:space:]]*=[[:space:]]*\([0-9]*\).*/\1/p' "$d/tape" | tail -n 1)
awk -F, -v ms="$ms" '
NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; nm = split("Volume Area E_bending cmc_mean_cluster_size", m, " "); next }
{ n++; for (k = 1; k <= nm; k++) { x = $(col[m[k]]); s[k] += x; q[k] += x * x } }
END {
    printf "sweeps,snapshots,steady,phase"
    for (k = 1; k <= nm; k++) printf ",%s_mean,%s_err,%s_tau,%s_neff,%s_start", m[k], m[k], m[k], m[k], m[k]
    printf "\n%d,%d,%d,%s", n * ms, n, (n >= 3), (s[4] / n < 1.5 ? "gas" : "buds")
    for (k = 1; k <= nm; k++) {
        mean = s[k] / n; var = n > 1 ? (q[k] - n * mean * mean) / (n - 1) : 0; if (var < 0) var = 0
        printf ",%.17g,%.17g,1,%d,0", mean, sqrt(var / n), n
    }
    printf "\n"
}' "$d/statistics.csv" > "$d/summary.csv.tmp"
mv "$d/summary.csv.tmp" "$d/summary.csv"
