#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Regenerate validation/results/scenes.csv, validation/results/scenes_summary.csv and the table of
# docs/scenes.md: every scene of examples/ at REF (nshell 30, cotangent) and at the candidate models
# (nshell 10, 15, 20 x the three curvature schemes), 2 replicas each, for the fixed protocol of
# docs/scenes.md. Everything runs under nice -n 10, at most JOBS (default 2) processes at once.
#
#   validation/scenes.sh           full run (about 40 CPU-minutes: 20 min on 2 free cores, 29 min
#                                  when the committed CSV was made with other work on the machine)
#   validation/scenes.sh --quick   smoke test (REF nshell 10, candidates 5 and 8, 400 sweeps; about
#                                  20 CPU-seconds); writes under $BUILD/scenes-quick/, docs untouched
#   validation/scenes.sh --table   only redo the summary and the table from the committed CSV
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
  "") ;;
  *) echo "usage: validation/scenes.sh [--quick | --table]" >&2; exit 2 ;;
esac

if [ "$mode" = quick ]; then
  OUT=$ROOT/$BUILD/scenes-quick
  SWEEPS=400 EVERY=10 REFN=10 CANDN="5 8"
  DOC=$OUT/scenes.md
  mkdir -p "$OUT"
  printf '<!-- scenes-table begin -->\n<!-- scenes-table end -->\n' >"$DOC"
else
  OUT=$ROOT/validation/results
  SWEEPS=8000 EVERY=40 REFN=30 CANDN="10 15 20"
  DOC=$ROOT/docs/scenes.md
fi
BLOCKS=10
REPLICAS=2
CSV=$OUT/scenes.csv
SUMMARY=$OUT/scenes_summary.csv

if [ "$mode" = table ]; then
  exec "$PYTHON" scripts/scenes_table.py --csv "$CSV" --summary "$SUMMARY" --doc "$DOC"
fi

nice -n 10 cmake -S . -B "$BUILD" -DTS_WERROR=ON >/dev/null
nice -n 10 cmake --build "$BUILD" -j2 --target ts_validate >/dev/null
TV=$ROOT/$BUILD/validation/ts_validate
LOG=$ROOT/$BUILD/scenes-logs
tmp=$OUT/.scenes
rm -rf "$tmp"
mkdir -p "$tmp" "$LOG"
start=$(date +%s)

# One job per (scene, nshell, scheme), both replicas in it; the longest (REF) first so that the two
# lanes end together.
jobs=$tmp/jobs
: >"$jobs"
for t in examples/*.tape; do echo "$t $REFN cotangent" >>"$jobs"; done
for n in $(echo $CANDN | tr ' ' '\n' | sort -rn); do
  for t in examples/*.tape; do
    for s in julicher cotangent_mixed cotangent; do echo "$t $n $s" >>"$jobs"; done
  done
done
export TV SWEEPS EVERY BLOCKS REPLICAS tmp
echo "scenes.sh: $(wc -l <"$jobs") jobs of $REPLICAS replicas x $SWEEPS sweeps, $JOBS at a time"
xargs -P "$JOBS" -L 1 sh -c '
  name=$(basename "$0" .tape)
  nice -n 10 "$TV" scene --tape "$0" --nshell "$1" --scheme "$2" --sweeps "$SWEEPS" --every "$EVERY" \
      --blocks "$BLOCKS" --replicas "$REPLICAS" --out "$tmp/$name-$1-$2.csv" 2>"$tmp/$name-$1-$2.log"
' <"$jobs"

# Merge: scenes in name order, then nshell, then the scheme order of validation/schemes.c.
first=1
for t in examples/*.tape; do
  name=$(basename "$t" .tape)
  for n in $(echo "$REFN $CANDN" | tr ' ' '\n' | sort -n | uniq); do
    for s in cotangent cotangent_mixed julicher; do
      f=$tmp/$name-$n-$s.csv
      [ -f "$f" ] || continue
      if [ $first = 1 ]; then cat "$f"; first=0; else tail -n +2 "$f"; fi
    done
  done
done >"$CSV"
cat "$tmp"/*.log >"$LOG/scenes-$mode.log"
rm -rf "$tmp"
"$PYTHON" scripts/scenes_table.py --csv "$CSV" --summary "$SUMMARY" --doc "$DOC" --ref-nshell "$REFN"
end=$(date +%s)
echo "scenes.sh: done in $((end - start)) s; $CSV, $SUMMARY, table in $DOC"
