# SPDX-License-Identifier: GPL-3.0-or-later
# Sourced by bench/run.sh and bench/features.sh (from the project root, BUILD set): builds ts_bench
# in Release and sets model, cores, machine (the results folder's name: `uname -m`, CPU model and core
# count, or $MACHINE) and out (bench/results/<machine>, created).
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DTS_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$BUILD" -j "$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 2)" --target ts_bench >/dev/null

model=$(sed -n 's/^model name[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo 2>/dev/null | head -n 1)
[ -n "$model" ] || model=unknown-cpu
cores=$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)
machine=${MACHINE:-$(printf '%s-%s-%sc' "$(uname -m)" "$model" "$cores" | tr -cs 'A-Za-z0-9_.-' '-' | sed 's/-*$//')}
out=bench/results/$machine
mkdir -p "$out"
