#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Where the time of the kernel that really runs goes (the AVX-512 clone on this machine, which
# valgrind cannot run), in nanoseconds and cycles per vertex per sweep (docs/performance.md, round 11):
#   bench/profile.sh [nshell (30)] [scenario (active)] [functions shown (12)]
# Builds Release with debug information in $BUILD (default build-prof), measures the core clock with
# a chain of dependent additions (one cycle each), runs ts_bench under `perf record -e cpu-clock`
# (a timer, so it works in VMs without hardware counters; 2000 samples/s) and prints each function's
# share of the samples times the ns per vertex per sweep of a run without the sampler. The shares
# include ts_bench's warm-up, which runs the same sweeps. Needs perf (Debian: linux-perf) and x86-64 for the clock.
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-prof}
NSHELL=${1:-30}
SC=${2:-active}
TOP=${3:-12}
command -v perf >/dev/null 2>&1 || { echo "profile.sh: perf is not installed (apt-get install linux-perf)" >&2; exit 1; }
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DTS_BUILD_BENCHMARKS=ON -DCMAKE_C_FLAGS=-g >/dev/null
cmake --build "$BUILD" -j 2 --target ts_bench >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

cat >"$tmp/clock.c" <<'EOF'
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <time.h>
static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
int main(void)
{
    double best = 0;
    for (int r = 0; r < 5; r++) {
        unsigned long x = 0;
        const long n = 200000000;
        const double t0 = now();
        for (long i = 0; i < n; i++) __asm__ volatile("add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0" : "+r"(x));
        const double ghz = 4.0 * (double)n / (now() - t0) / 1e9;
        if (ghz > best) best = ghz;
    }
    printf("%.3f\n", best);
    return 0;
}
EOF
${CC:-cc} -O2 -o "$tmp/clock" "$tmp/clock.c"
ghz=$("$tmp/clock")

# the time without the sampler (whose interrupts slow a VM), then the shares with it
run() { "$BUILD/bench/ts_bench" --scenario "$SC" --nshell "$NSHELL" --reps 3 --no-fork --phases; }
run >"$tmp/row.csv"
perf record -q -e cpu-clock -F 2000 -o "$tmp/perf.data" -- "$BUILD/bench/ts_bench" --scenario "$SC" \
  --nshell "$NSHELL" --reps 3 --no-fork --phases >/dev/null 2>&1
ns=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i } NR == 2 { print $c["ns_per_vertex_sweep"] }' "$tmp/row.csv")
echo "scenario $SC, nshell $NSHELL: $ns ns per vertex per sweep; clock $ghz GHz (dependent additions);" \
  "$(awk -v n="$ns" -v g="$ghz" 'BEGIN { printf "%.0f", n * g }') cycles per vertex per sweep"
echo "share,ns_per_vertex_sweep,cycles_per_vertex_sweep,function"
perf report -q -i "$tmp/perf.data" --stdio --sort sym 2>/dev/null |
  awk -v n="$ns" -v g="$ghz" -v top="$TOP" '$1 ~ /%$/ && k < top {
      s = $1; sub(/%/, "", s); f = $NF; k++
      printf "%.1f%%,%.1f,%.0f,%s\n", s, s / 100 * n, s / 100 * n * g, f }'
