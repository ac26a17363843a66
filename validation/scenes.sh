#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# The scene table of docs/scenes.md, at steady state (issue 20): a reduced set of scenes of examples/
# at REF (nshell 10, cotangent) and at other nshell with the same scheme, 4 seeds each, from relaxed
# starts; every run is analysed by `trisurf analyze` (steady-state detector, docs/analysis.md) and
# compared on its steady window. Everything runs under nice -n NICE (default 10), JOBS (default 1)
# simulations at a time.
#
#   validation/scenes.sh           full run (about 75 CPU-minutes of simulation, one core; writes
#                                  validation/results/scenes_runs.csv, scenes_series.csv, then the table)
#   validation/scenes.sh --speed   instruction counts (valgrind --tool=callgrind) of a fixed short run
#                                  per nshell -> validation/results/scenes_speed.csv (about 2 CPU-minutes)
#   validation/scenes.sh --quick   smoke test (nshell 6 and 4, a few thousand sweeps, under
#                                  $BUILD/scenes-quick/; docs untouched)
#   validation/scenes.sh --continue  as the full run, but keep the runs already done under $BUILD/scenes-runs
#                                  (each taken up where it stands, then extended while not steady)
#   validation/scenes.sh --table   only redo scenes_summary.csv and the table from the committed CSV
#
# Environment: BUILD (build directory, default build-val), JOBS (default 1), NICE (default 10),
# PYTHON (default python3).
set -eu
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${BUILD:-build-val}
JOBS=${JOBS:-1}
NICE=${NICE:-10}
PYTHON=${PYTHON:-python3}
mode=full
case "${1:-}" in
  --quick) mode=quick ;;
  --table) mode=table ;;
  --speed) mode=speed ;;
  --continue) mode=continue ;;
  "") ;;
  *) echo "usage: validation/scenes.sh [--quick | --speed | --continue | --table]" >&2; exit 2 ;;
esac

# The protocol. Per nshell: relaxation iterations (inititer, not recorded, discarded), recorded
# iterations, and the extension: a run that `trisurf analyze` does not call steady is continued
# (docs/restart.md) by that many more recorded iterations and analysed again, once. Each iteration
# is MCSWEEPS sweeps and writes one snapshot.
# One scene only and REF at nshell 10 (the CPU budget, docs/scenes.md); REF first, then the candidates.
# Relaxation 2-2.5 x 10^5 sweeps, recorded 2-3 x 10^6 sweeps, then up to EXTMAX extensions of 10^6.
SCENES="fig2-f1-w1"
SEEDS="1 2 3 4"
MCSWEEPS=2500
REFN=10
# nshell:relax_iterations:recorded_iterations:extension_iterations, in the order they run
PLAN="10:100:1200:400 8:80:1000:400 6:60:800:400"
EXTMAX=3
SPEEDN="6 8 10 12 15 30"
SPEEDSCENES="fig2-f1-w1 fig3e-pearling" # also the scene of the short runs (their table)
SPEEDSWEEPS=200
if [ "$mode" = quick ]; then
  OUT=$ROOT/$BUILD/scenes-quick
  MCSWEEPS=100 REFN=6 PLAN="6:5:30:20 4:5:30:20" EXTMAX=1 SEEDS="1 2" SPEEDN="4 6" SPEEDSWEEPS=20 SPEEDSCENES=$SCENES
  DOC=$OUT/scenes.md
  mkdir -p "$OUT"
  printf '<!-- scenes-table begin -->\n<!-- scenes-table end -->\n<!-- scenes-tau begin -->\n<!-- scenes-tau end -->\n' >"$DOC"
else
  OUT=$ROOT/validation/results
  DOC=$ROOT/docs/scenes.md
fi
RUNS=$OUT/scenes_runs.csv
SERIES=$OUT/scenes_series.csv
SPEED=$OUT/scenes_speed.csv
SUMMARY=$OUT/scenes_summary.csv
SHORT=$ROOT/validation/results/scenes_short
table() {
  "$PYTHON" scripts/scenes_table.py table --runs "$RUNS" --speed "$SPEED" --series "$SERIES" --summary "$SUMMARY" \
      --doc "$DOC" --ref-nshell "$REFN" --matched-sweeps 1000000
  "$PYTHON" scripts/scenes_table.py tau --series "$SERIES" --runs "$RUNS" --label "the runs above" --doc "$DOC"
  [ "$mode" = quick ] && return 0
  # the superseded short runs of session 10 (not steady), kept as a record: their table and diagnosis
  "$PYTHON" scripts/scenes_table.py table --runs "${SHORT}_runs.csv" --speed "$SPEED" --series "${SHORT}_series.csv" \
      --summary "${SHORT}_summary.csv" --doc "$DOC" --ref-nshell 15 --matched-sweeps 100000 --marker scenes-short-table
  "$PYTHON" scripts/scenes_table.py tau --series "${SHORT}_series.csv" --runs "${SHORT}_runs.csv" \
      --label "the short runs" --doc "$DOC" --marker scenes-short-tau
}
if [ "$mode" = table ]; then table; exit 0; fi

nice -n "$NICE" cmake -S . -B "$BUILD" -DTS_WERROR=ON >/dev/null
nice -n "$NICE" cmake --build "$BUILD" -j2 --target trisurf >/dev/null
TS=$ROOT/$BUILD/trisurf

if [ "$mode" = quick ] || [ "$mode" = speed ]; then
  # instruction counts: the same fixed run (the scene's tape from its start, SPEEDSWEEPS sweeps,
  # seed 1) at each nshell; deterministic whatever the load
  tmp=$OUT/.speed
  rm -rf "$tmp"; mkdir -p "$tmp"
  echo "scene,nshell,vertices,sweeps,instructions" >"$SPEED.tmp"
  for sc in $SPEEDSCENES; do
    for n in $SPEEDN; do
      d=$tmp/$sc-$n
      nice -n "$NICE" valgrind --tool=callgrind --callgrind-out-file="$d.cg" "$TS" --tape "examples/$sc.tape" \
          -d "$d" -c "nshell=$n,mcsweeps=$SPEEDSWEEPS,iterations=1,inititer=0,random_seed=1,quiet=true" \
          >/dev/null 2>"$d.log"
      ir=$(sed -n 's/^summary: *//p' "$d.cg")
      echo "$sc,$n,$((5 * n * n + 2)),$SPEEDSWEEPS,$ir" >>"$SPEED.tmp"
    done
  done
  mv "$SPEED.tmp" "$SPEED"
  rm -rf "$tmp"
  [ "$mode" = speed ] && { table; exit 0; }
fi

WORK=$ROOT/$BUILD/scenes-runs
[ "$mode" = quick ] && WORK=$OUT/runs
[ "$mode" = full ] && rm -rf "$WORK"
mkdir -p "$WORK"
jobs=$WORK/jobs
: >"$jobs"
for p in $PLAN; do
  for sc in $SCENES; do
    for s in $SEEDS; do echo "$sc $p $s" | tr ':' ' ' >>"$jobs"; done
  done
done
CONTINUE=0
[ "$mode" = continue ] && CONTINUE=1
export TS WORK MCSWEEPS CONTINUE NICE EXTMAX
start=$(date +%s)
# one run, self-contained so that a stopped plan leaves complete runs: scene nshell relax recorded
# extension seed ($0 ... $5 below). It runs `recorded` iterations and is analysed; while summary.csv
# says steady=0 it is continued (docs/restart.md) by `extension` iterations and analysed again, at
# most EXTMAX times. With --continue a run already begun is taken up where it stands (its last
# pass finished or continued, then extended as above).
run='
  sc=$0 ns=$1 relax=$2 rec=$3 ext=$4 seed=$5
  d=$WORK/$sc-n$ns-s$seed
  one() { # $1: recorded iterations
    echo $(((relax + $1) * MCSWEEPS)) >"$d.plan"
    /usr/bin/time -a -f "%U %S" -o "$d.time" nice -n "$NICE" "$TS" --tape "examples/$sc.tape" -d "$d" \
        -c "nshell=$ns,mcsweeps=$MCSWEEPS,inititer=$relax,iterations=$1,random_seed=$seed,quiet=true" \
        >>"$d.log" 2>&1 || { echo "scenes.sh: $d stopped (see $d.log)" >&2; return 1; }
    nice -n "$NICE" "$TS" analyze "$d" >>"$d.log" 2>&1 || { echo "scenes.sh: analyze $d failed (see $d.log)" >&2; return 1; }
  }
  steady() { [ -f "$d/summary.csv" ] && [ "$(sed -n "2p" "$d/summary.csv" | cut -d, -f3)" = 1 ]; }
  if [ "$CONTINUE" = 1 ] && [ -f "$d.plan" ]; then
    it=$(($(cat "$d.plan") / MCSWEEPS - relax))
    done_sweeps=$(sed -n "2p" "$d/summary.csv" 2>/dev/null | cut -d, -f1)
    [ "${done_sweeps:-0}" -ge "$(cat "$d.plan")" ] || one "$it" || exit 0
  else
    rm -rf "$d" "$d.time" "$d.log"
    it=$rec
    one "$it" || exit 0
  fi
  while ! steady && [ "$it" -lt $((rec + EXTMAX * ext)) ]; do
    it=$((it + ext))
    one "$it" || exit 0
  done
'
echo "scenes.sh: $(wc -l <"$jobs") runs, $JOBS at a time, under $WORK"
xargs -P "$JOBS" -L 1 sh -c "$run" <"$jobs"
"$PYTHON" scripts/scenes_table.py collect --jobs "$jobs" --work "$WORK" --mcsweeps "$MCSWEEPS" \
    --runs "$RUNS" --series "$SERIES"
table
end=$(date +%s)
echo "scenes.sh: done in $((end - start)) s; $RUNS, $SERIES, $SUMMARY, table in $DOC"
