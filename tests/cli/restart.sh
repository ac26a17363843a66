#!/bin/sh
# Restart: a run stopped by a signal (SIGTERM/SIGUSR1) or killed (SIGKILL) at random moments and
# started again with the same command produces files byte-identical to an uninterrupted run
# (statistics apart from the wall-clock columns); completed runs exit 0 at once; a second run in the
# same folder is refused; forbidden tape changes are refused; allowed ones continue.
# Usage: restart.sh TRISURF TESTS_DIR SOURCE_DIR
set -u
exe=$1; src=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
tape=$src/tapes/default.tape

same_outputs() { # dirA dirB
    for f in "$1"/timestep_*.vtu "$1/output.pvd" "$1/dump.bin"; do
        b="$2/$(basename "$f")"
        cmp -s "$f" "$b" || fail "$(basename "$f") differs between $1 and $2"
    done
    [ "$(ls "$1" | grep -c vtu)" -eq "$(ls "$2" | grep -c vtu)" ] || fail "different snapshot counts in $1 and $2"
    cut -d, -f2- "$1/statistics.csv" | sed 's/,[^,]*$//' > "$tmp/s1"
    cut -d, -f2- "$2/statistics.csv" | sed 's/,[^,]*$//' > "$tmp/s2"
    cmp -s "$tmp/s1" "$tmp/s2" || fail "statistics differ between $1 and $2"
}

for kind in passive active; do
    if [ $kind = passive ]; then o="number_of_vertices_with_c0=0,F=0"; else o="number_of_vertices_with_c0=30,c0=1,w=1,F=1"; fi
    opts="nshell=6,mcsweeps=3000,iterations=8,inititer=1,random_seed=5,quiet=true,$o"
    "$exe" --tape "$tape" -d "$tmp/ref-$kind" -c "$opts" >/dev/null 2>&1 || fail "reference run ($kind)"

    # signals: stop at a random moment with SIGTERM, SIGINT or SIGUSR1, then continue with the same command
    d="$tmp/sig-$kind"; n=0; stopped=0
    for sig in TERM USR1 INT TERM; do
        rm -f "$d/.lock"
        "$exe" --tape "$tape" -d "$d" -c "$opts" >/dev/null 2>"$tmp/err" &
        pid=$!
        # the random moment counts from when the run holds its folder (a loaded sanitizer build can take
        # longer than the sleep just to start)
        i=0; while [ ! -s "$d/.lock" ] && [ $i -lt 400 ] && kill -0 $pid 2>/dev/null; do sleep 0.05; i=$((i + 1)); done
        sleep 0.$(( (n * 37 + 13) % 30 + 5 ))
        kill -s $sig $pid 2>/dev/null
        wait $pid; rc=$?
        [ $rc -eq 5 ] || [ $rc -eq 0 ] || fail "signal $sig: exit $rc: $(cat "$tmp/err")"
        if [ $rc -eq 5 ]; then grep -q 'restart file' "$tmp/err" || fail "no message after signal"; stopped=$((stopped + 1)); fi
        n=$((n + 1))
    done
    [ $stopped -ge 2 ] || fail "only $stopped of 4 signals stopped a running simulation: make the run longer"
    "$exe" --tape "$tape" -d "$d" -c "$opts" >/dev/null 2>&1 || fail "continuation after signals ($kind)"
    same_outputs "$tmp/ref-$kind" "$d"

    # kills: SIGKILL at random moments (also during writes); every restart must find a readable state
    d="$tmp/kill-$kind"; n=0
    while [ $n -lt 40 ]; do
        "$exe" --tape "$tape" -d "$d" -c "$opts" >/dev/null 2>"$tmp/err" &
        pid=$!
        # a spread of delays from 0 to ~0.3 s
        sleep 0.$(printf '%03d' $(( (n * 7919) % 300 )))
        kill -9 $pid 2>/dev/null
        wait $pid; rc=$?
        if [ $rc -ne 137 ] && [ $rc -ne 0 ]; then fail "run after kill $n: exit $rc: $(cat "$tmp/err")"; fi
        [ $rc -eq 0 ] && break
        n=$((n + 1))
    done
    [ $n -ge 5 ] || fail "only $n kills landed before the run completed: make the run longer"
    "$exe" --tape "$tape" -d "$d" -c "$opts" >/dev/null 2>"$tmp/err" || fail "final continuation after kills ($kind): $(cat "$tmp/err")"
    same_outputs "$tmp/ref-$kind" "$d"
done

opts="nshell=6,mcsweeps=1000,iterations=8,inititer=1,random_seed=5,quiet=false,number_of_vertices_with_c0=0"
d="$tmp/ref-passive"
# completed: exit 0 at once, with a message, files untouched
cp "$d/dump.bin" "$tmp/dump.before"
"$exe" --tape "$tape" -d "$d" -c "$opts,quiet=true,F=0" >"$tmp/out" 2>&1; rc=$?
[ $rc -eq 0 ] || fail "completed run: exit $rc"
cmp -s "$d/dump.bin" "$tmp/dump.before" || fail "completed run rewrote the restart file"

# forbidden change: nshell
"$exe" --tape "$tape" -d "$d" -c "nshell=7,mcsweeps=1000,iterations=9,inititer=1,random_seed=5,quiet=true,number_of_vertices_with_c0=0,F=0" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 3 ] || fail "forbidden change: exit $rc, expected 3"
grep -q "'nshell'" "$tmp/err" || fail "forbidden change message does not name nshell: $(cat "$tmp/err")"

# allowed change: more iterations continue the same run
"$exe" --tape "$tape" -d "$d" -c "nshell=6,mcsweeps=1000,iterations=10,inititer=1,random_seed=5,quiet=true,number_of_vertices_with_c0=0,F=0" >/dev/null 2>"$tmp/err" || fail "extending the run: $(cat "$tmp/err")"
[ -s "$d/timestep_000009.vtu" ] || fail "extended run did not write timestep_000009.vtu"
[ "$(grep -c 'timestep_0000' "$d/output.pvd")" -eq 10 ] || fail "PVD should list 10 snapshots"
[ "$(wc -l < "$d/statistics.csv")" -eq 11 ] || fail "statistics.csv should have 10 rows"

# one run per folder
"$exe" --tape "$tape" -d "$tmp/lock" -c "nshell=8,mcsweeps=100000,iterations=1,quiet=true" >/dev/null 2>&1 &
pid=$!
# the first run writes its pid into .lock once it holds the lock
i=0; while [ ! -s "$tmp/lock/.lock" ] && [ $i -lt 200 ]; do sleep 0.05; i=$((i + 1)); done
"$exe" --tape "$tape" -d "$tmp/lock" -c "nshell=8,mcsweeps=100000,iterations=1,quiet=true" >/dev/null 2>"$tmp/err"; rc=$?
kill -9 $pid 2>/dev/null; wait $pid
[ $rc -eq 4 ] || fail "second run in the same folder: exit $rc, expected 4"
grep -q 'another trisurf' "$tmp/err" || fail "lock message: $(cat "$tmp/err")"

# a run killed while writing its first restart file leaves only dump.bin.tmp: the next run starts
# afresh (no outputs yet) instead of refusing, and ends like a run in an empty folder
d="$tmp/first-write"; mkdir -p "$d"
printf 'partial' >"$d/dump.bin.tmp"
"$exe" --tape "$tape" -d "$d" -c "nshell=3,mcsweeps=5,iterations=2,quiet=true,random_seed=9,number_of_vertices_with_c0=5" >/dev/null 2>"$tmp/err" ||
    fail "run after a partial first restart file: $(cat "$tmp/err")"
"$exe" --tape "$tape" -d "$tmp/first-clean" -c "nshell=3,mcsweeps=5,iterations=2,quiet=true,random_seed=9,number_of_vertices_with_c0=5" >/dev/null 2>&1 || fail "clean small run"
cmp -s "$d/dump.bin" "$tmp/first-clean/dump.bin" || fail "run after a partial first restart file differs from a clean one"
[ ! -e "$d/dump.bin.tmp" ] || fail "dump.bin.tmp left behind"

# a corrupt restart file is refused with exit 3 and a message, not a crash
d="$tmp/corrupt"
"$exe" --tape "$tape" -d "$d" -c "nshell=3,mcsweeps=5,iterations=2,quiet=true,number_of_vertices_with_c0=5" >/dev/null 2>&1 || fail "small run"
printf 'garbage' | dd of="$d/dump.bin" bs=1 seek=200 conv=notrunc 2>/dev/null
cp "$d/dump.bin.prev" "$tmp/prev.saved"
mv "$d/dump.bin.prev" "$tmp/prev.moved" # without the previous restart file (with it the run continues from it)
"$exe" --tape "$tape" -d "$d" -c "nshell=3,mcsweeps=5,iterations=3,quiet=true,number_of_vertices_with_c0=5" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 3 ] || fail "corrupt restart file: exit $rc, expected 3"
grep -qi 'crc\|corrupt' "$tmp/err" || fail "corrupt message: $(cat "$tmp/err")"
# with an intact dump.bin.prev the run continues from it, saying so
mv "$tmp/prev.moved" "$d/dump.bin.prev"
"$exe" --tape "$tape" -d "$d" -c "nshell=3,mcsweeps=5,iterations=3,quiet=true,number_of_vertices_with_c0=5" >/dev/null 2>"$tmp/err" ||
    fail "corrupt restart file with an intact dump.bin.prev: $(cat "$tmp/err")"
grep -q 'continuing from the previous restart file' "$tmp/err" || fail "no note on the previous restart file: $(cat "$tmp/err")"
[ -s "$d/timestep_000002.vtu" ] || fail "the run continued from dump.bin.prev did not complete"
echo ok
