#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Re-make validation/results/equivalence_reference.csv, the reference of unit.slow_equivalence
# (tests/unit/test_slow_equivalence.c; docs/performance.md, "Checking a faster core for bias"):
# the test's current source compiled against the core of another commit (default 61a84eb, the
# speed baseline of issue 21), run over N replicas (default 192; about 10 CPU-minutes):
#   validation/pin_equivalence.sh [COMMIT] [N]
# It checks COMMIT out in a temporary git worktree, builds its core libraries in Release, and
# writes the CSV on stdout (redirect it to the reference file). Needs git, cmake, gcc and GSL.
set -eu
cd "$(dirname "$0")/.."
ROOT=$(pwd)
COMMIT=${1:-61a84eb}
N=${2:-192}
tmp=$(mktemp -d)
trap 'git -C "$ROOT" worktree remove --force "$tmp/src" >/dev/null 2>&1 || true; rm -rf "$tmp"' EXIT
git worktree add --detach "$tmp/src" "$COMMIT" >/dev/null 2>&1
cmake -S "$tmp/src" -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/build" -j 2 --target ts_core ts_base >/dev/null
${CC:-cc} -O2 -std=c11 -D_GNU_SOURCE -DTS_SOURCE_DIR="\"$ROOT\"" -I"$tmp/src/src/core" -I"$tmp/src/src/base" \
  -I"$tmp/build" -I"$ROOT/tests" "$ROOT/tests/unit/test_slow_equivalence.c" \
  "$tmp/build/libts_core.a" "$tmp/build/libts_base.a" $(pkg-config --libs gsl 2>/dev/null || echo -lgsl -lgslcblas) -lm \
  -o "$tmp/pin"
"$tmp/pin" --pin "$N" "$(git -C "$ROOT" rev-parse --short "$COMMIT")"
