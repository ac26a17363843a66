#!/bin/sh
# --restore-from-vtk: a run restored from one of our snapshots and from the field's snapshot runs,
# writes outputs, and can itself be continued (requeued) with the same command.
# Usage: restore_vtk.sh TRISURF TESTS_DIR SOURCE_DIR
set -u
exe=$1; tests=$2; src=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
tape=$src/tapes/default.tape
opts="nshell=5,mcsweeps=20,iterations=2,random_seed=3,quiet=true,number_of_vertices_with_c0=20"
"$exe" --tape "$tape" -d "$tmp/a" -c "$opts" >/dev/null 2>&1 || fail "first run"
"$exe" --tape "$tape" -d "$tmp/b" -c "$opts" --restore-from-vtk "$tmp/a/timestep_000001.vtu" >/dev/null 2>"$tmp/err" \
    || fail "restore from our VTU: $(cat "$tmp/err")"
[ -s "$tmp/b/timestep_000001.vtu" ] || fail "restored run wrote no snapshot"
# requeue of a restored run: same command, more iterations -> continues
"$exe" --tape "$tape" -d "$tmp/b" -c "nshell=5,mcsweeps=20,iterations=3,random_seed=3,quiet=true,number_of_vertices_with_c0=20" \
    >/dev/null 2>"$tmp/err" || fail "continuing a restored run: $(cat "$tmp/err")"
[ -s "$tmp/b/timestep_000002.vtu" ] || fail "continued restored run wrote no third snapshot"

field=$tests/data/field-vtu/nshell4-cmc12.vtu
"$exe" --tape "$tests/data/field-vtu/nshell4-cmc12.tape" -d "$tmp/c" -c "mcsweeps=10,iterations=2,quiet=true" \
    --restore-from-vtk "$field" >/dev/null 2>"$tmp/err" || fail "restore from the field's VTU: $(cat "$tmp/err")"
[ -s "$tmp/c/timestep_000001.vtu" ] || fail "field-restored run wrote no snapshot"

"$exe" --tape "$tape" -d "$tmp/d" --restore-from-vtk "$tmp/nope.vtu" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "missing VTU: exit $rc, expected 1"
printf 'not xml' > "$tmp/bad.vtu"
"$exe" --tape "$tape" -d "$tmp/d" --restore-from-vtk "$tmp/bad.vtu" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 3 ] || fail "garbage VTU: exit $rc, expected 3"
echo ok
