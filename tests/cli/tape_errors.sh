#!/bin/sh
# CLI: a bad tape or a bad -c override exits 2 with GCC-style diagnostics and writes nothing;
# an unreadable tape exits 1 and names the file.
# Usage: tape_errors.sh TRISURF TESTS_DIR SOURCE_DIR
set -u
exe=$1; tests=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
bad=$tests/data/tapes/bad
good=$tests/data/tapes/good/reference-fb86a41.tape

# every error of the tape, each with file:line, and exit code 2
"$exe" --tape "$bad/multiple_errors.tape" -d "$tmp/out1" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "bad tape: exit $rc, expected 2: $(cat "$tmp/err")"
[ "$(grep -c 'multiple_errors.tape:[0-9]*: error: ' "$tmp/err")" -eq 9 ] ||
    fail "bad tape: expected 9 errors:
$(cat "$tmp/err")"
grep -q "multiple_errors.tape:5: error: unknown key 'dmx'; did you mean 'dmax'?" "$tmp/err" ||
    fail "bad tape: no suggestion for dmx"
[ ! -e "$tmp/out1" ] || fail "bad tape: the output directory was created"

# a bad override
"$exe" --tape "$good" -d "$tmp/out2" -c "nshell=0,dmx=1.5" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "bad -c: exit $rc, expected 2"
grep -q '^<command-line>: error: nshell = 0 is out of range' "$tmp/err" || fail "bad -c: $(cat "$tmp/err")"
grep -q "^<command-line>: error: unknown key 'dmx' in tape option 'dmx=1.5'; did you mean 'dmax'?" "$tmp/err" ||
    fail "bad -c: $(cat "$tmp/err")"
[ ! -e "$tmp/out2" ] || fail "bad -c: the output directory was created"

# an unreadable tape
"$exe" --tape "$tmp/missing.tape" -d "$tmp/out3" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "missing tape: exit $rc, expected 1"
grep -q "missing.tape: error: cannot open tape: No such file or directory" "$tmp/err" ||
    fail "missing tape: $(cat "$tmp/err")"
exit 0
