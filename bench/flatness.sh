#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Cost per vertex per sweep at a large mesh over a small one, measured in alternation so that the
# machine's changing speed cancels (docs/performance.md, "Flatness"):
#   bench/flatness.sh [ROUNDS] [SCENARIO] [SMALL] [LARGE]     (default: 6 passive 10 100)
# Each round runs ts_bench (--reps 3 --no-fork) at nshell SMALL then at LARGE and prints both
# ns_per_vertex_sweep values and their ratio; the last line is the median ratio of the rounds and the
# ratio of the best (lowest) values. Uses the ts_bench of $BUILD (default build-bench; bench/run.sh
# builds it).
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-bench}
TB=$BUILD/bench/ts_bench
rounds=${1:-6} sc=${2:-passive} small=${3:-10} large=${4:-100}
[ -x "$TB" ] || { echo "flatness.sh: no $TB (run bench/run.sh or build target ts_bench)" >&2; exit 1; }
echo "round,scenario,ns_nshell_$small,ns_nshell_$large,ratio"
r=0
while [ "$r" -lt "$rounds" ]; do
  r=$((r + 1))
  a=$("$TB" --scenario "$sc" --nshell "$small" --reps 3 --no-fork | tail -n 1 | cut -d, -f9)
  b=$("$TB" --scenario "$sc" --nshell "$large" --reps 3 --no-fork | tail -n 1 | cut -d, -f9)
  echo "$r,$sc,$a,$b,$(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.3f", b / a }')"
done | awk -F, '
  { print; ra[NR] = $5; if (NR == 1 || $3 < ba) ba = $3; if (NR == 1 || $4 < bb) bb = $4 }
  END {
    n = NR
    for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (ra[j] < ra[i]) { t = ra[i]; ra[i] = ra[j]; ra[j] = t }
    med = n % 2 ? ra[(n + 1) / 2] : (ra[n / 2] + ra[n / 2 + 1]) / 2
    printf "median ratio %.3f, ratio of best values %.3f (%.1f / %.1f ns)\n", med, bb / ba, bb, ba
  }'
