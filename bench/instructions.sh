#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Instructions executed in ts_sweep per vertex per sweep (valgrind's callgrind), a measure of the
# core's work that does not depend on the machine's load (docs/performance.md):
#   bench/instructions.sh [nshell] [scenario ...]     (default: nshell 20; passive active vicsek adhesion)
# Prints "scenario,nshell,N,instructions,instructions_per_vertex_sweep" rows for 60 warm-up and 60
# timed sweeps from seed 1. Uses the ts_bench of $BUILD (default build-bench; bench/run.sh builds it).
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-bench}
TB=$BUILD/bench/ts_bench
NSHELL=${1:-20}
[ $# -gt 0 ] && shift
[ $# -gt 0 ] || set -- passive active vicsek adhesion
command -v valgrind >/dev/null 2>&1 || { echo "instructions.sh: valgrind is not installed" >&2; exit 1; }
[ -x "$TB" ] || { echo "instructions.sh: no $TB (run bench/run.sh or build target ts_bench)" >&2; exit 1; }
nv=$((5 * NSHELL * NSHELL + 2))
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "scenario,nshell,N,instructions,instructions_per_vertex_sweep"
for sc in "$@"; do
  valgrind --tool=callgrind '--toggle-collect=ts_sweep*' --callgrind-out-file="$tmp/cg.out" \
    "$TB" --scenario "$sc" --nshell "$NSHELL" --reps 1 --sweeps 60 --warmup 60 --no-fork >/dev/null 2>&1
  ir=$(sed -n 's/^summary: *//p' "$tmp/cg.out" | head -n 1)
  echo "$sc,$NSHELL,$nv,$ir,$(awk -v i="$ir" -v n="$nv" 'BEGIN { printf "%.2f", i / (120 * n) }')"
done
