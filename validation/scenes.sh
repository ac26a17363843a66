#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# The scene table of docs/scenes.md, at steady state (issue 20): a reduced set of scenes of examples/
# at REF (nshell 15, cotangent) and at smaller nshell with the same scheme, 3 seeds each, from
# relaxed starts; every run is analysed by `trisurf analyze` (steady-state detector, docs/analysis.md)
# and compared on its steady window. Everything runs under nice -n 19, at most JOBS (default 2)
# processes at once.
#
#   validation/scenes.sh           full run (about 40 CPU-minutes of simulation, 37 in the committed run; writes
#                                  validation/results/scenes_runs.csv, scenes_series.csv, then the table)
#   validation/scenes.sh --speed   instruction counts (valgrind --tool=callgrind) of a fixed short run
#                                  per nshell -> validation/results/scenes_speed.csv (about 2 CPU-minutes)
#   validation/scenes.sh --quick   smoke test (nshell 6 and 4, a few thousand sweeps, under
#                                  $BUILD/scenes-quick/; docs untouched)
#   validation/scenes.sh --continue  as the full run, but keep the runs already done under $BUILD/scenes-runs
#                                  (first pass analysed: $d.plan and $d/summary.csv present)
#   validation/scenes.sh --table   only redo scenes_summary.csv and the table from the committed CSV
#
# Environment: BUILD (build directory, default build-val), JOBS (default 2), PYTHON (default python3).
set -eu
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${BUILD:-build-val}
JOBS=${JOBS:-2}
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
SCENES="fig2-f1-w1 fig3e-pearling"
SEEDS="1 2 3"
MCSWEEPS=1000
REFN=15
# nshell:relax_iterations:recorded_iterations:extension_iterations, longest first
PLAN="15:100:300:300 12:60:240:240 10:50:200:200 8:40:160:160"
SPEEDN="8 10 12 15 30"
SPEEDSWEEPS=200
if [ "$mode" = quick ]; then
  OUT=$ROOT/$BUILD/scenes-quick
  MCSWEEPS=100 REFN=6 PLAN="6:5:30:20 4:5:30:20" SEEDS="1 2" SPEEDN="4 6" SPEEDSWEEPS=20
  DOC=$OUT/scenes.md
  mkdir -p "$OUT"
  printf '<!-- scenes-table begin -->\n<!-- scenes-table end -->\n' >"$DOC"
else
  OUT=$ROOT/validation/results
  DOC=$ROOT/docs/scenes.md
fi
RUNS=$OUT/scenes_runs.csv
SERIES=$OUT/scenes_series.csv
SPEED=$OUT/scenes_speed.csv
SUMMARY=$OUT/scenes_summary.csv
table() {
  "$PYTHON" scripts/scenes_table.py table --runs "$RUNS" --speed "$SPEED" --series "$SERIES" --summary "$SUMMARY" \
      --doc "$DOC" --ref-nshell "$REFN"
}
if [ "$mode" = table ]; then table; exit 0; fi

nice -n 19 cmake -S . -B "$BUILD" -DTS_WERROR=ON >/dev/null
nice -n 19 cmake --build "$BUILD" -j2 --target trisurf >/dev/null
TS=$ROOT/$BUILD/trisurf

if [ "$mode" = quick ] || [ "$mode" = speed ]; then
  # instruction counts: the same fixed run (the scene's tape from its start, SPEEDSWEEPS sweeps,
  # seed 1) at each nshell; deterministic whatever the load
  tmp=$OUT/.speed
  rm -rf "$tmp"; mkdir -p "$tmp"
  echo "scene,nshell,vertices,sweeps,instructions" >"$SPEED.tmp"
  for sc in $SCENES; do
    for n in $SPEEDN; do
      d=$tmp/$sc-$n
      nice -n 19 valgrind --tool=callgrind --callgrind-out-file="$d.cg" "$TS" --tape "examples/$sc.tape" \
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
export TS WORK MCSWEEPS CONTINUE
start=$(date +%s)
# one run: scene nshell relax recorded extension seed; $0 ... $5 below. The first pass runs `recorded`
# iterations; with EXTEND=1 a run whose summary.csv says steady=0 continues to recorded + extension.
run='
  d=$WORK/$0-n$1-s$5
  it=$3
  if [ "$EXTEND" = 1 ]; then
    [ -f "$d/summary.csv" ] || exit 0
    [ "$(sed -n "2p" "$d/summary.csv" | cut -d, -f3)" = 0 ] || exit 0
    it=$(($3 + $4))
  else
    [ "$CONTINUE" = 1 ] && [ -f "$d.plan" ] && [ -f "$d/summary.csv" ] && exit 0
    rm -rf "$d" "$d.time" "$d.log"
  fi
  echo $((($2 + it) * MCSWEEPS)) >"$d.plan"
  /usr/bin/time -a -f "%U %S" -o "$d.time" nice -n 19 "$TS" --tape "examples/$0.tape" -d "$d" \
      -c "nshell=$1,mcsweeps=$MCSWEEPS,inititer=$2,iterations=$it,random_seed=$5,quiet=true" \
      >>"$d.log" 2>&1 || echo "scenes.sh: $d stopped (see $d.log)" >&2
  nice -n 19 "$TS" analyze "$d" >>"$d.log" 2>&1 || echo "scenes.sh: analyze $d failed (see $d.log)" >&2
'
echo "scenes.sh: $(wc -l <"$jobs") runs, $JOBS at a time, under $WORK"
EXTEND=0 xargs -P "$JOBS" -L 1 sh -c "$run" <"$jobs"
echo "scenes.sh: extending the runs that are not steady"
EXTEND=1 xargs -P "$JOBS" -L 1 sh -c "$run" <"$jobs"
"$PYTHON" scripts/scenes_table.py collect --jobs "$jobs" --work "$WORK" --mcsweeps "$MCSWEEPS" \
    --runs "$RUNS" --series "$SERIES"
table
end=$(date +%s)
echo "scenes.sh: done in $((end - start)) s; $RUNS, $SERIES, $SUMMARY, table in $DOC"
