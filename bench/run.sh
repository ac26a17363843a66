#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Reproduce the tables of docs/performance.md in one command:
#   bench/run.sh [ts_bench options, e.g. --reps 9]
# Builds Release with the benchmark (build directory $BUILD, default build-bench; only the ts_bench
# target), runs every scenario at nshell 10, 20, 30 and 100, and writes
#   bench/results/<machine>/results.csv   one row per case (columns: see docs/performance.md)
#   bench/results/<machine>/machine.txt   what ran where
# <machine> is `uname -m`, the CPU model and the core count, e.g. x86_64-AMD-EPYC-2c; set MACHINE to
# override it. Timings are the CPU time of the benchmark thread (ts_bench --wall for wall time).
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-bench}

. bench/setup.sh

rev=$(git describe --always --dirty --tags 2>/dev/null || echo unknown) # before machine.txt is rewritten
{
    echo "machine: $machine"
    echo "uname: $(uname -srm)"
    echo "cpu: $model ($cores online)"
    echo "compiler: $(${CC:-cc} --version 2>/dev/null | head -n 1)"
    echo "revision: $rev"
    echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "command: $BUILD/bench/ts_bench $*"
} >"$out/machine.txt"

"$BUILD"/bench/ts_bench "$@" >"$out/results.csv.tmp"
mv "$out/results.csv.tmp" "$out/results.csv"
echo "wrote $out/results.csv"
