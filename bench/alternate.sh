#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Compare ts_bench binaries on a noisy machine by running them alternately (docs/performance.md):
#   bench/alternate.sh NSHELL SCENARIO ROUNDS BINARY...
# Each round runs every binary once (ts_bench --reps 3 --no-fork; $ARGS replaces "--reps 3", e.g.
# ARGS="--reps 1 --sweeps 300 --warmup 50" for short rounds). Prints one line per binary with the best
# repetition of all rounds (sweeps/s) and the median of each round, in round order, so that paired
# rounds can be compared. With two binaries a last line gives the median over the rounds of the
# second's round median over the first's (the paired ratio: above 1 if the second is faster), and a
# line with the median and the largest of the rounds' steal (ts_bench's column: above a few per cent
# the host is contended and only the paired ratio means anything).
set -eu
[ $# -ge 4 ] || { echo "usage: bench/alternate.sh NSHELL SCENARIO ROUNDS BINARY..." >&2; exit 2; }
n=$1 sc=$2 rounds=$3
shift 3
r=0
while [ "$r" -lt "$rounds" ]; do
  r=$((r + 1))
  for b in "$@"; do
    printf '%s %s\n' "$b" "$("$b" --scenario "$sc" --nshell "$n" ${ARGS:---reps 3} --no-fork | tail -n 1 | cut -d, -f6,8,46)"
  done
done | awk -v first="$1" -v second="${2:-}" -v nb=$# '
  { split($2, a, ","); if (!($1 in best) || a[2] > best[$1]) best[$1] = a[2]; med[$1] = med[$1] " " a[1]
    if (a[3] != "") st[++ns] = a[3]
    if ($1 == first) m1[++n1] = a[1]; else if ($1 == second) m2[++n2] = a[1] }
  END {
    for (k in best) printf "%s best %s medians%s\n", k, best[k], med[k]
    if (ns > 0) {
      for (i = 1; i <= ns; i++) for (j = i + 1; j <= ns; j++) if (st[j] < st[i]) { t = st[i]; st[i] = st[j]; st[j] = t }
      printf "steal: median %.3f, largest %.3f over %d runs\n", ns % 2 ? st[(ns + 1) / 2] : (st[ns / 2] + st[ns / 2 + 1]) / 2, st[ns], ns
    }
    if (nb == 2 && first != second && n1 > 0 && n1 == n2) {
      for (r = 1; r <= n1; r++) q[r] = m1[r] > 0 ? m2[r] / m1[r] : 0
      for (i = 1; i <= n1; i++) for (j = i + 1; j <= n1; j++) if (q[j] < q[i]) { t = q[i]; q[i] = q[j]; q[j] = t }
      printf "paired ratio %s / %s: median %.3f over %d rounds (range %.3f-%.3f)\n", second, first,
        n1 % 2 ? q[(n1 + 1) / 2] : (q[n1 / 2] + q[n1 / 2 + 1]) / 2, n1, q[1], q[n1]
    }
  }'
