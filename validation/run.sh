#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Regenerate every validation CSV (validation/results/) and every chart (docs/figures/) of
# docs/accuracy.md and docs/validation.md with the settings documented there.
#
#   validation/run.sh            full run (about 43 CPU-minutes, the kappa seeds included; docs/accuracy.md)
#   validation/run.sh --quick    smoke test: short runs, CSV and PNG under $BUILD/validation-quick/
#                                (the committed results are left alone)
#   validation/run.sh --plot     only redraw the charts from the committed CSV files
#
# Environment: BUILD (build directory, default build-val), JOBS (parallel kappa runs, default 2),
# PYTHON (an interpreter with matplotlib; default python3, else /usr/bin/python3).
set -eu
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${BUILD:-build-val}
JOBS=${JOBS:-2}
mode=full
case "${1:-}" in
  --quick) mode=quick ;;
  --plot) mode=plot ;;
  "") ;;
  *) echo "usage: validation/run.sh [--quick | --plot]" >&2; exit 2 ;;
esac

PYTHON=${PYTHON:-python3}
if ! "$PYTHON" -c 'import matplotlib' 2>/dev/null; then
  if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then PYTHON=/usr/bin/python3
  else echo "run.sh: no python3 with matplotlib (apt-get install python3-matplotlib)" >&2; exit 1; fi
fi

if [ "$mode" = plot ]; then
  exec "$PYTHON" scripts/plot_accuracy.py
fi

if [ "$mode" = quick ]; then
  RES=$ROOT/$BUILD/validation-quick/results
  FIG=$ROOT/$BUILD/validation-quick/figures
  # sweeps: kappa equil/production, equilibrium equil/production
  KEQ=2000 KSW=10000 EEQ=2000 ESW=4000 NEST=40 SPHERE_NS=5,8,10,15,20 SEEDS="21 22"
else
  RES=$ROOT/validation/results
  FIG=$ROOT/docs/figures
  KEQ=40000 KSW=600000 EEQ=40000 ESW=100000 NEST=400 SPHERE_NS=5,8,10,15,20,30,40,60 SEEDS="21 22 23 24"
fi
LOG=$ROOT/$BUILD/validation-logs
mkdir -p "$RES" "$FIG" "$LOG"
start=$(date +%s)

cmake -S . -B "$BUILD" -DTS_WERROR=ON >/dev/null
cmake --build "$BUILD" -j2 --target ts_validate >/dev/null
TV=$ROOT/$BUILD/validation/ts_validate

echo "run.sh: sphere, cylinder, synthetic"
"$TV" sphere --nshell "$SPHERE_NS" --out "$RES/sphere.csv" 2>"$LOG/sphere.log"
"$TV" cylinder --out "$RES/cylinder.csv" 2>"$LOG/cylinder.log"
"$TV" synthetic --out "$RES/synthetic.csv" 2>"$LOG/synthetic.log"

# kappa from independent seeds (the error of the independent anchor's comparison, docs/accuracy.md):
# cotangent, nshell 10, kappa = 10 and 20, seeds 21-24, the kappa protocol below; one run at a time
echo "run.sh: kappa seeds (cotangent, kappa 10 and 20, seeds $SEEDS)"
stmp=$RES/.seeds
rm -rf "$stmp"
mkdir -p "$stmp"
for k in 10 20; do
  for sd in $SEEDS; do
    "$TV" kappa --scheme cotangent --kappa "$k" --nshell 10 --equil "$KEQ" --sweeps "$KSW" --seed "$sd" \
        --out "$stmp/k-$k-$sd.csv" --spectrum "$stmp/s-$k-$sd.csv" 2>"$stmp/k-$k-$sd.log" ||
      { echo "run.sh: kappa seed run failed; see $stmp/k-$k-$sd.log" >&2; exit 1; }
  done
done

# kappa: every scheme of validation/schemes.c at kappa = 10 and 20, nshell 10 (the committed
# measurement), and the REF cotangent scheme at kappa = 20, nshell 8 and 14 for its
# accuracy-against-cost curve; one CSV per run, merged below in scheme order (each scheme's nshell-10
# rows, kappa 10 then 20, then cotangent's nshell 8 and 14). Two lanes of about equal length run side
# by side when JOBS >= 2: the cotangent nshell 14 and 8 runs and the 2nd, 4th, ... scheme on one; the
# 1st, 3rd, ... scheme and the estimator on the other (CPU time per sweep is process CPU time, so the
# lanes do not inflate it much).
SCHEMES=$("$TV" schemes)
tmp=$RES/.kappa
rm -rf "$tmp"
mkdir -p "$tmp"
kappa_run() { # scheme kappa nshell
  "$TV" kappa --scheme "$1" --kappa "$2" --nshell "$3" --equil "$KEQ" --sweeps "$KSW" \
      --out "$tmp/k-$1-$2-n$3.csv" --spectrum "$tmp/s-$1-$2-n$3.csv" 2>"$tmp/k-$1-$2-n$3.log"
}
schemes_n10() { # parity: kappa 10 and 20 at nshell 10 for the 1st, 3rd, ... (1) or 2nd, 4th, ... (0) scheme
  i=0
  for s in $SCHEMES; do
    i=$((i + 1))
    [ $((i % 2)) -eq "$1" ] || continue
    kappa_run "$s" 10 10 && kappa_run "$s" 20 10 || return 1
  done
}
lane_a() { kappa_run cotangent 20 14 && kappa_run cotangent 20 8 && schemes_n10 0; }
lane_b() { schemes_n10 1 &&
           "$TV" estimator --sweeps "$NEST" --out "$RES/estimator.csv" 2>"$LOG/estimator.log"; }
nk=$(( $(echo $SCHEMES | wc -w) * 2 + 2 ))
echo "run.sh: kappa ($nk runs) and estimator"
if [ "$JOBS" -ge 2 ]; then
  lane_a & pa=$!
  lane_b & pb=$!
  fail=
  wait $pa || fail=1
  wait $pb || fail=1
else
  fail=
  { lane_a && lane_b; } || fail=1
fi
if [ -n "$fail" ]; then echo "run.sh: a kappa or estimator run failed; see $tmp/*.log" >&2; exit 1; fi
merge() { # merge CSV files with one header
  first=1
  for f in "$@"; do
    if [ $first = 1 ]; then cat "$f"; first=0; else tail -n +2 "$f"; fi
  done
}
runs() { # prefix (k: kappa.csv, s: kappa_spectrum.csv): the run files in the order of the merged file
  for s in $SCHEMES; do
    echo "$1-$s-10-n10.csv $1-$s-20-n10.csv"
    if [ "$s" = cotangent ]; then echo "$1-$s-20-n8.csv $1-$s-20-n14.csv"; fi
  done
}
(cd "$stmp" && merge $(for k in 10 20; do for sd in $SEEDS; do echo "k-$k-$sd.csv"; done; done)) >"$RES/kappa_seeds.csv"
(cd "$stmp" && merge $(for k in 10 20; do for sd in $SEEDS; do echo "s-$k-$sd.csv"; done; done)) \
  >"$RES/kappa_seeds_spectrum.csv"
cat "$stmp"/*.log >"$LOG/kappa_seeds.log"
rm -rf "$stmp"
(cd "$tmp" && merge $(runs k)) >"$RES/kappa.csv"
(cd "$tmp" && merge $(runs s)) >"$RES/kappa_spectrum.csv"
cat "$tmp"/*.log >"$LOG/kappa.log"
rm -rf "$tmp"

echo "run.sh: equilibrium"
"$TV" equilibrium --equil "$EEQ" --sweeps "$ESW" --out "$RES/equilibrium.csv" 2>"$LOG/equilibrium.log"

"$PYTHON" scripts/plot_accuracy.py --results "$RES" --figures "$FIG"
end=$(date +%s)
echo "run.sh: done in $((end - start)) s; CSV in $RES, figures in $FIG, logs in $LOG"
