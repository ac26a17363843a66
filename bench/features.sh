#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# "A tape pays only for the physics it switches on" (issue 6, docs/performance.md):
#   bench/features.sh [nshell]      (default nshell 20)
# Builds ts_bench (Release, as bench/run.sh) and writes bench/results/<machine>/features.csv: for
# passive, off-all (every optional term configured but switched off) and each on-* scenario, the
# sweeps/s of ts_bench and, when valgrind is installed, the exact number of instructions executed
# in ts_sweep per vertex per sweep (callgrind; 60 warm-up + 60 timed sweeps from the same seed), a
# count that does not depend on the machine's load.
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-bench}
NSHELL=${1:-20}
. bench/setup.sh
TB=$BUILD/bench/ts_bench

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$TB" --scenario features --nshell "$NSHELL" >"$tmp/timing.csv"
echo "scenario,nshell,N,sweeps_per_s_median,ns_per_vertex_sweep,vertex_acceptance,flip_acceptance,instructions,instructions_per_vertex_sweep" >"$out/features.csv"
if command -v valgrind >/dev/null 2>&1; then
  BUILD="$BUILD" bench/instructions.sh "$NSHELL" $(tail -n +2 "$tmp/timing.csv" | cut -d, -f1) >"$tmp/ir.csv"
else
  : >"$tmp/ir.csv"
fi
tail -n +2 "$tmp/timing.csv" | while IFS=, read -r sc ns n _ _ med _ _ nsv va fa _; do
  row=$(grep "^$sc," "$tmp/ir.csv" || true)
  ir=$(echo "$row" | cut -s -d, -f4) irv=$(echo "$row" | cut -s -d, -f5)
  echo "$sc,$ns,$n,$med,$nsv,$va,$fa,$ir,$irv" >>"$out/features.csv"
done
cat "$out/features.csv"
