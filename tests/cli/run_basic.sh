#!/bin/sh
# CLI: a short run writes its outputs; the same tape and seed give byte-identical files; an output
# folder of an earlier run is refused without --force-from-tape; bad input writes nothing.
# Usage: run_basic.sh TRISURF TESTS_DIR SOURCE_DIR
set -u
exe=$1; src=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
tape=$src/tapes/default.tape
opts="nshell=4,mcsweeps=5,iterations=3,inititer=1,number_of_vertices_with_c0=12,random_seed=11"

"$exe" --tape "$tape" -d "$tmp/a" -c "$opts" >"$tmp/a.out" 2>"$tmp/a.err" || fail "run a exit $?: $(cat "$tmp/a.err")"
for f in timestep_000000.vtu timestep_000001.vtu timestep_000002.vtu output.pvd statistics.csv dump.bin; do
    [ -s "$tmp/a/$f" ] || fail "missing $f"
done
[ ! -e "$tmp/a/timestep_000003.vtu" ] || fail "inititer iteration was recorded"
ls "$tmp/a" | grep -q '\.tmp$' && fail "temporary file left behind"
[ "$(wc -l < "$tmp/a/statistics.csv")" -eq 4 ] || fail "statistics.csv should have a header and 3 rows"
grep -q 'simulation seed 11' "$tmp/a.out" || fail "seed not printed"
grep -c 'timestep_00000' "$tmp/a/output.pvd" | grep -qx 3 || fail "pvd should list 3 snapshots"

"$exe" --tape "$tape" -d "$tmp/b" -c "$opts" >/dev/null 2>&1 || fail "run b"
for f in timestep_000000.vtu timestep_000002.vtu output.pvd; do
    cmp -s "$tmp/a/$f" "$tmp/b/$f" || fail "$f differs between two runs with the same seed"
done
# statistics rows equal apart from the wall-clock columns (Epoch, first; wall_seconds, last)
cut -d, -f2- "$tmp/a/statistics.csv" | sed 's/,[^,]*$//' > "$tmp/sa"
cut -d, -f2- "$tmp/b/statistics.csv" | sed 's/,[^,]*$//' > "$tmp/sb"
cmp -s "$tmp/sa" "$tmp/sb" || fail "statistics differ between two runs with the same seed"

"$exe" --tape "$tape" -d "$tmp/c" -c "$opts,random_seed=12" >/dev/null 2>&1 || fail "run c"
cmp -s "$tmp/a/timestep_000002.vtu" "$tmp/c/timestep_000002.vtu" && fail "different seeds gave the same snapshot"

# a completed run exits 0 at once; outputs without a restart file are refused (exit 3), then
# moved aside with --force-from-tape
"$exe" --tape "$tape" -d "$tmp/a" -c "$opts" >"$tmp/out" 2>&1; rc=$?
[ $rc -eq 0 ] || fail "completed run: exit $rc, expected 0"
grep -q 'already completed' "$tmp/out" || fail "completed run: no message"
mv "$tmp/a/dump.bin" "$tmp/dump.bin.saved"
mv "$tmp/a/dump.bin.prev" "$tmp/dump.bin.prev.saved" # with the previous restart file the run would continue from it
"$exe" --tape "$tape" -d "$tmp/a" -c "$opts" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 3 ] || fail "existing output without restart file: exit $rc, expected 3"
grep -q 'force-from-tape' "$tmp/err" || fail "refusal does not mention --force-from-tape"
"$exe" --tape "$tape" -d "$tmp/a" -c "$opts" --force-from-tape >/dev/null 2>&1 || fail "force-from-tape run"
[ -s "$tmp/a/previous-1/timestep_000000.vtu" ] || fail "old outputs not moved to previous-1"
cmp -s "$tmp/a/previous-1/timestep_000002.vtu" "$tmp/a/timestep_000002.vtu" || fail "forced rerun differs"

# bad input: exit 2 and the output folder is not even created
"$exe" --tape "$tape" -d "$tmp/bad" -c "dmax=0.5" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "bad override: exit $rc, expected 2"
[ ! -e "$tmp/bad" ] || fail "bad input created the output folder"
"$exe" --tape "$tmp/does-not-exist" -d "$tmp/bad" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "missing tape: exit $rc, expected 1"
grep -q 'does-not-exist' "$tmp/err" || fail "missing tape message does not name the file"
"$exe" --no-such-option >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "unknown option: exit $rc, expected 2"
"$exe" --help | grep -q 'Exit codes' || fail "--help lacks the exit codes"
"$exe" --version | grep -q '^trisurf ' || fail "--version"
"$exe" --version | grep -qE '^move kernels: (x86-64-v4|avx2|baseline|no-clones)$' || fail "--version lacks the move kernels"
echo "ok"
