#!/bin/sh
# The time of a snapshot is the number of sweeps done (docs/output.md): output.pvd's timestep and the
# VTU's FieldData TimeValue and sweeps, with inititer, after a stop by a signal and a continuation,
# after a continuation that changes mcsweeps (the earlier snapshots keep their times), and for a run
# continued from a restart file of 61a84eb, whose list of snapshots held their numbers.
# Usage: pvd_times.sh TRISURF TESTS_DIR SOURCE_DIR
set -u
exe=$1; tests=$2; src=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
tape=$src/tapes/default.tape
base="nshell=4,random_seed=5,quiet=true,number_of_vertices_with_c0=10"

pvd_times() { sed -n 's/.*timestep="\([^"]*\)".*/\1/p' "$1/output.pvd" | tr '\n' ' '; }
# FieldData value NAME of a VTU
field() { sed -n "s/.*Name=\"$2\" NumberOfTuples=\"1\" format=\"ascii\">\([^<]*\)<.*/\1/p" "$1"; }

# with inititer 2 and 30 sweeps per iteration, snapshot k comes after (k + 3) * 30 sweeps
d=$tmp/plain
"$exe" --tape "$tape" -d "$d" -c "$base,mcsweeps=30,inititer=2,iterations=4" >/dev/null 2>&1 || fail "plain run"
[ "$(pvd_times "$d")" = "90 120 150 180 " ] || fail "plain run: PVD times '$(pvd_times "$d")', expected 90 120 150 180"
k=0
for t in 90 120 150 180; do
    f=$d/timestep_00000$k.vtu
    [ "$(field "$f" TimeValue)" = "$t" ] || fail "$f: TimeValue '$(field "$f" TimeValue)', expected $t"
    [ "$(field "$f" sweeps)" = "$t" ] || fail "$f: sweeps '$(field "$f" sweeps)', expected $t"
    [ "$(field "$f" iteration)" = "$((k + 2))" ] || fail "$f: iteration '$(field "$f" iteration)', expected $((k + 2))"
    k=$((k + 1))
done

# stopped by SIGUSR1 once the second snapshot is written, then continued: the same PVD and snapshots
opts="nshell=6,random_seed=5,quiet=true,number_of_vertices_with_c0=20,mcsweeps=400,inititer=1,iterations=5"
"$exe" --tape "$tape" -d "$tmp/ref" -c "$opts" >/dev/null 2>&1 || fail "reference run"
d=$tmp/stopped
"$exe" --tape "$tape" -d "$d" -c "$opts" >/dev/null 2>"$tmp/err" &
pid=$!
i=0; while [ ! -s "$d/timestep_000001.vtu" ] && [ $i -lt 400 ]; do sleep 0.02; i=$((i + 1)); done
kill -s USR1 $pid 2>/dev/null
wait $pid; rc=$?
[ $rc -eq 5 ] || [ $rc -eq 0 ] || fail "stopped run: exit $rc: $(cat "$tmp/err")"
[ $rc -eq 5 ] || echo "note: the run ended before the signal; the continuation below is a no-op" >&2
"$exe" --tape "$tape" -d "$d" -c "$opts" >/dev/null 2>&1 || fail "continuation"
[ "$(pvd_times "$d")" = "800 1200 1600 2000 2400 " ] || fail "continued run: PVD times '$(pvd_times "$d")'"
cmp -s "$d/output.pvd" "$tmp/ref/output.pvd" || fail "continued run: output.pvd differs from the uninterrupted run's"
for f in "$tmp"/ref/timestep_*.vtu; do
    cmp -s "$f" "$d/$(basename "$f")" || fail "continued run: $(basename "$f") differs"
done

# a continuation with another mcsweeps: 2 snapshots of 30 sweeps, then 2 of 50
d=$tmp/changed
"$exe" --tape "$tape" -d "$d" -c "$base,mcsweeps=30,inititer=2,iterations=2" >/dev/null 2>&1 || fail "first segment"
"$exe" --tape "$tape" -d "$d" -c "$base,mcsweeps=50,inititer=2,iterations=4" >/dev/null 2>"$tmp/err" || fail "second segment: $(cat "$tmp/err")"
[ "$(pvd_times "$d")" = "90 120 170 220 " ] || fail "mcsweeps changed: PVD times '$(pvd_times "$d")', expected 90 120 170 220"
[ "$(field "$d/timestep_000003.vtu" TimeValue)" = "220" ] || fail "mcsweeps changed: TimeValue of the last snapshot"

# a restart file of 61a84eb (frame times = snapshot numbers 0, 1), continued to 3 snapshots of 20 sweeps
d=$tmp/legacy; mkdir -p "$d"
cp "$tests/data/runs/legacy-61a84eb/dump.bin" "$d/"
"$exe" --tape "$tape" -d "$d" -c "nshell=3,mcsweeps=20,iterations=3,inititer=0,random_seed=7,quiet=true,number_of_vertices_with_c0=8" \
    >/dev/null 2>"$tmp/err" || fail "continuing the 61a84eb run: $(cat "$tmp/err")"
[ "$(pvd_times "$d")" = "20 40 60 " ] || fail "61a84eb run: PVD times '$(pvd_times "$d")', expected 20 40 60"
echo ok
