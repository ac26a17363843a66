#!/bin/sh
# trisurf sweep / sweep --status / collect (docs/cluster.md), the fast parts: the spec reader, the
# effective tapes and the documented seeds, idempotence and growth, bad specs refused with file:line
# before any folder is made, the run states read from the run folders, run.sh passing TERM on to
# trisurf, and collect's tables (replicas combined) against values worked out by hand.
# The schedulers themselves (GNU parallel, SLURM) are exercised by .ci/slurm.sh.
# Usage: sweep.sh TRISURF TESTS_DIR SOURCE_DIR
set -u
exe=$1; tests=$2; src=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
stub=$tests/data/sweep/stub_analyze.sh

# a base tape of short runs (nshell 4: N = 82)
sed -e 's/^nshell=.*/nshell=4/' -e 's/^mcsweeps=.*/mcsweeps=20/' -e 's/^iterations=.*/iterations=3/' \
    -e 's/^quiet=.*/quiet=true/' -e 's/^number_of_vertices_with_c0=.*/number_of_vertices_with_c0=10/' \
    "$src/tapes/default.tape" > "$tmp/base.tape"

# ---- bad specs: refused with file:line, exit 2, nothing written ----------------------------------
bad() { # name expected-exit "file:line: text" spec-lines...
    name=$1; want=$2; msg=$3; shift 3
    d=$tmp/bad-$name; mkdir -p "$d"; cp "$tmp/base.tape" "$d/tape"
    printf '%s\n' "$@" > "$d/spec"
    "$exe" sweep "$d/spec" > "$d/out" 2> "$d/err"; rc=$?
    [ $rc -eq "$want" ] || fail "bad spec $name: exit $rc, expected $want: $(cat "$d/err")"
    grep -qF "$msg" "$d/err" || fail "bad spec $name: no message '$msg' in: $(cat "$d/err")"
    [ ! -e "$d/out-dir" ] || fail "bad spec $name: the sweep folder was made"
    [ "$(ls "$d")" = "$(printf 'err\nout\nspec\ntape')" ] || fail "bad spec $name: files were written: $(ls "$d")"
}
bad unknown-key 2 "spec:3: error: unknown tape key 'kapa'" 'base = tape' 'output = out-dir' 'vary kapa = 1 2'
bad bad-value 2 "spec:4: error: c0 expects a number, got 'one'" 'base = tape' 'output = out-dir' 'vary w = 1' 'vary c0 = 0.5, one'
bad out-of-range 2 "spec:3: error: nshell = 0 is out of range" 'base = tape' 'output = out-dir' 'vary nshell = 4 0'
bad empty 2 "spec:3: error: no values for w: the sweep would be empty" 'base = tape' 'output = out-dir' 'vary w = '
bad link-arity 2 "spec:3: error: tuple 2 has 1 value, the link has 2 keys" 'base = tape' 'output = out-dir' \
    'link c0 xk0 = (1, 20) (0.8)'
bad twice 2 "spec:4: error: key 'w' is already swept on line 3" 'base = tape' 'output = out-dir' 'vary w = 1' \
    'link c0 w = (1, 2)'
bad section-key 2 "spec:3: error: unknown tape key 'count'" 'base = tape' 'output = out-dir' 'vary count = 1'
bad setting 2 "spec:2: error: unknown setting 'replica'" 'base = tape' 'replica = 2' 'output = out-dir'
bad replicas 2 "spec:2: error: replicas must be an integer from 1" 'base = tape' 'replicas = 0' 'output = out-dir'
bad no-base 2 "spec:1: error: no 'base = TAPE' line" 'output = out-dir'
bad missing-base 1 "spec:1: error: the base tape" 'base = nosuch.tape' 'output = out-dir'
# each value alone is fine with the base tape (nshell 4, N = 82; 10 CMC), the combination nshell 3
# (N = 47) with 60 CMC is not
bad combination 2 "error: the run nshell=3,number_of_vertices_with_c0=60 replica 0 (lines 3 4) is refused" \
    'base = tape' 'output = out-dir' 'vary nshell = 3 4' 'vary number_of_vertices_with_c0 = 10, 60'
grep -q "exceeds the number of vertices" "$tmp/bad-combination/err" || fail "the combination's reason is not shown"

# ---- a sweep: folders, effective tapes, seeds ----------------------------------------------------
sw=$tmp/sw; mkdir -p "$sw"; cp "$tmp/base.tape" "$sw/tape"
cat > "$sw/spec" <<'EOF'
# two values of w, two linked (c0, xk0) pairs, two replicas
base = tape
seed = 7
vary w = 0.5, 1
link c0 xk0 = (1, 20) (0.8, 28.5)
replicas = 2
slurm_limit = 3
slurm_pack = 3
slurm_time = 00:10:00
slurm_signal = 30
slurm_option = --partition=debug
EOF
"$exe" sweep "$sw/spec" > "$tmp/out" 2>&1 || fail "sweep: $(cat "$tmp/out")"
[ "$(sed 1d "$sw/runs.csv" | wc -l)" -eq 8 ] || fail "8 runs expected in runs.csv"
[ "$(head -n 1 "$sw/runs.csv")" = "index,folder,replica,seed,w,c0,xk0" ] || fail "runs.csv header: $(head -n 1 "$sw/runs.csv")"
[ "$(sed -n 2p "$sw/runs.csv" | cut -d, -f1-3,5-)" = "0,0000_w=0.5_c0=1_xk0=20_r0,0,0.5,1,20" ] || fail "first run: $(sed -n 2p "$sw/runs.csv")"
[ "$(sed -n 9p "$sw/runs.csv" | cut -d, -f1-3,5-)" = "7,0007_w=1_c0=0.8_xk0=28.5_r1,1,1,0.8,28.5" ] || fail "last run: $(sed -n 9p "$sw/runs.csv")"
# the documented seed: FNV-1a 64 of "7:<replica>:w=..,c0=..,xk0=..", h ^ (h >> 47), low 47 bits
if command -v python3 >/dev/null; then
    sed 1d "$sw/runs.csv" | python3 -c '
import sys
for row in sys.stdin:
    i, folder, rep, seed, w, c0, xk0 = row.strip().split(",")
    h = 0xcbf29ce484222325
    for b in ("7:%s:w=%s,c0=%s,xk0=%s" % (rep, w, c0, xk0)).encode():
        h = ((h ^ b) * 0x100000001b3) & (2**64 - 1)
    h = (h ^ (h >> 47)) & (2**47 - 1)
    if int(seed) != (h or 1):
        sys.exit("run %s: seed %s, the documented hash gives %d" % (i, seed, h))
' || fail "seeds differ from the documented hash"
fi
r5=$sw/runs/0005_w=1_c0=1_xk0=20_r1
[ -f "$r5/tape" ] || fail "no tape in $r5"
seed5=$(sed -n 7p "$sw/runs.csv" | cut -d, -f4)
# the effective tape: the base tape with w, c0, xk0 and random_seed lines replaced, nothing else
diff "$sw/tape" "$r5/tape" | grep '^>' | sort > "$tmp/changed"
printf '%s\n' "> c0=1" "> random_seed=$seed5" "> w=1" "> xk0=20" > "$tmp/want"
cmp -s "$tmp/changed" "$tmp/want" || fail "effective tape: $(cat "$tmp/changed")"
# the SLURM script: 8 runs packed by 3 -> 3 array tasks, 3 at a time; the signal and requeue lines
grep -qx '#SBATCH --array=0-2%3' "$sw/sweep.sbatch" || fail "array line: $(grep array "$sw/sweep.sbatch")"
grep -qx '#SBATCH --signal=B:TERM@30' "$sw/sweep.sbatch" || fail "no --signal=B:TERM@30"
grep -qx '#SBATCH --requeue' "$sw/sweep.sbatch" || fail "no --requeue"
grep -qx '#SBATCH --cpus-per-task=3' "$sw/sweep.sbatch" || fail "no --cpus-per-task=3"
grep -qx '#SBATCH --time=00:10:00' "$sw/sweep.sbatch" || fail "no --time"
grep -qx '#SBATCH --partition=debug' "$sw/sweep.sbatch" || fail "no slurm_option line"
bash -n "$sw/sweep.sbatch" && bash -n "$sw/run.sh" && sh -n "$sw/parallel.sh" || fail "a script does not parse"
grep -qx "#SBATCH --output=\"$(realpath "$sw")/logs/slurm-%A_%a.out\"" "$sw/sweep.sbatch" ||
    fail "output line: $(grep output "$sw/sweep.sbatch")"
# a folder with a blank and a '%' in its path: quoted, the '%' doubled (a literal '%' for SLURM); a
# double quote in the path cannot be carried by a #SBATCH line: refused, exit 2, nothing written
odd="$tmp/odd 50%"; mkdir -p "$odd"; cp "$tmp/base.tape" "$odd/tape"; printf 'base = tape\nvary w = 0.5, 1\n' > "$odd/spec"
(cd "$odd" && "$exe" sweep spec > out 2>&1) || fail "sweep in '$odd': $(cat "$odd/out")"
grep -qx "#SBATCH --output=\"$(realpath "$odd" | sed 's/%/%%/g')/logs/slurm-%A_%a.out\"" "$odd/sweep.sbatch" ||
    fail "output line in '$odd': $(grep output "$odd/sweep.sbatch")"
bash -n "$odd/sweep.sbatch" || fail "the odd folder's sweep.sbatch does not parse"
dq="$tmp/dq\"x"; mkdir -p "$dq"; cp "$tmp/base.tape" "$dq/tape"; printf 'base = tape\noutput = out-dir\nvary w = 0.5, 1\n' > "$dq/spec"
(cd "$dq" && "$exe" sweep spec > out 2> err); rc=$?
[ $rc -eq 2 ] || fail "a double quote in the sweep path: exit $rc, expected 2"
grep -qF "contains a double quote (0x22), which the #SBATCH lines of sweep.sbatch cannot carry" "$dq/err" ||
    fail "a double quote in the sweep path: $(cat "$dq/err")"
[ ! -e "$dq/out-dir" ] || fail "a double quote in the sweep path: the sweep folder was made"
[ "$(wc -l < "$sw/jobs.txt")" -eq 8 ] || fail "jobs.txt"

# ---- idempotence: the same spec changes no file, not even a time stamp ----------------------------
snap() { find "$sw" -exec stat -c '%n %s %Y %y' {} + | sort; }
snap > "$tmp/before"; sleep 1.1
"$exe" sweep "$sw/spec" > "$tmp/out" 2>&1 || fail "sweep again: $(cat "$tmp/out")"
grep -q "nothing changed" "$tmp/out" || fail "the second sweep did not say nothing changed"
snap > "$tmp/after"
cmp -s "$tmp/before" "$tmp/after" || fail "the same spec changed files: $(diff "$tmp/before" "$tmp/after" | head)"

# ---- the run states, from the folders ------------------------------------------------------------
"$exe" sweep --status "$sw" > "$tmp/st" || fail "status"
grep -q '^8 runs: 0 done, 0 running, 8 waiting, 0 failed' "$tmp/st" || fail "status of a new sweep: $(cat "$tmp/st")"
for i in 0 1 2 3 4 5 6; do
    f=$(sed -n "$((i + 1))p" "$sw/jobs.txt")
    bash "$sw/run.sh" "$f" || fail "run.sh $f: exit $?: $(cat "$sw/runs/$f/log.txt")"
    [ "$(cat "$sw/runs/$f/exit.code")" = 0 ] || fail "exit.code of $f"
done
f7=$(sed -n 8p "$sw/jobs.txt"); r7=$sw/runs/$f7
# a long run of the last folder, stopped through run.sh: run.sh passes TERM on and records exit 5
cp "$r7/tape" "$tmp/tape7"; sed -i 's/^mcsweeps=.*/mcsweeps=200000/' "$r7/tape"
bash "$sw/run.sh" "$f7" & rp=$!
n=0; while [ ! -s "$r7/.lock" ] && [ $n -lt 100 ]; do sleep 0.1; n=$((n + 1)); done
sleep 0.3
"$exe" sweep --status "$sw.spec-is-a-dir" > /dev/null 2>&1 && fail "status of a missing folder succeeded"
"$exe" sweep --status "$sw/spec" > "$tmp/st" || fail "status (by spec)"
grep -q "^7 .*running .*pid $(cat "$r7/.lock")" "$tmp/st" || fail "running run not shown: $(cat "$tmp/st")"
grep -q '^8 runs: 7 done, 1 running, 0 waiting, 0 failed' "$tmp/st" || fail "status while running: $(cat "$tmp/st")"
kill -TERM $rp; wait $rp; rc=$?
[ $rc -eq 5 ] || fail "run.sh after TERM: exit $rc (expected trisurf's 5)"
[ "$(cat "$r7/exit.code")" = 5 ] || fail "exit.code after TERM: $(cat "$r7/exit.code")"
grep -q "stopped by signal 15" "$r7/log.txt" || fail "trisurf did not get the TERM: $(cat "$r7/log.txt")"
"$exe" sweep --status "$sw" > "$tmp/st"
grep -q "^7 .*waiting .*interrupted (exit 5)" "$tmp/st" || fail "interrupted run: $(cat "$tmp/st")"
grep -q '^not done (runs.csv index): 7$' "$tmp/st" || fail "not-done list: $(cat "$tmp/st")"
# a run that failed (exit 3 recorded, not complete)
rm -rf "$r7"/*; cp "$tmp/tape7" "$r7/tape"; echo 3 > "$r7/exit.code"
"$exe" sweep --status "$sw" > "$tmp/st"
grep -q "^7 .*failed .*exit code 3" "$tmp/st" || fail "failed run: $(cat "$tmp/st")"
rm -f "$r7/exit.code"
bash "$sw/run.sh" "$f7" || fail "run.sh $f7"
"$exe" sweep --status "$sw" > "$tmp/st"
grep -q '^8 runs: 8 done, 0 running, 0 waiting, 0 failed' "$tmp/st" || fail "status when done: $(cat "$tmp/st")"

# the array script without SLURM: with slurm_pack = 3, task 2 runs runs 6 and 7 side by side, and a
# TERM to the batch shell reaches both (what --signal=B:TERM@ does before the walltime)
f6=$(sed -n 7p "$sw/jobs.txt")
for f in "$f6" "$f7"; do
    d=$sw/runs/$f; cp "$d/tape" "$tmp/tape.$f"; find "$d" -mindepth 1 ! -name tape -exec rm -rf {} +
    sed -i 's/^mcsweeps=.*/mcsweeps=200000/' "$d/tape"
done
SLURM_ARRAY_TASK_ID=2 bash "$sw/sweep.sbatch" & bp=$!
n=0
until [ -s "$sw/runs/$f6/.lock" ] && [ -s "$r7/.lock" ] && [ -s "$sw/runs/$f6/dump.bin" ] && [ -s "$r7/dump.bin" ]; do
    n=$((n + 1)); [ $n -lt 200 ] || fail "task 2 did not start runs 6 and 7"; sleep 0.05
done
sleep 0.3
kill -TERM $bp; wait $bp; rc=$?
[ $rc -eq 5 ] || fail "array task after TERM: exit $rc, expected 5"
for f in "$f6" "$f7"; do
    d=$sw/runs/$f
    [ "$(cat "$d/exit.code")" = 5 ] || fail "$f: exit.code $(cat "$d/exit.code") after TERM to the array task"
    grep -q "slurm job\|run.sh: start" "$d/log.txt" || fail "$f: no log"
    find "$d" -mindepth 1 ! -name tape -exec rm -rf {} +; cp "$tmp/tape.$f" "$d/tape"
done
SLURM_ARRAY_TASK_ID=2 bash "$sw/sweep.sbatch" || fail "array task 2 (short runs)"
"$exe" sweep --status "$sw" > "$tmp/st"
grep -q '^8 runs: 8 done, 0 running, 0 waiting, 0 failed' "$tmp/st" || fail "status after task 2: $(cat "$tmp/st")"

# ---- a larger spec adds only the new runs --------------------------------------------------------
# every existing file and folder stays as it was, apart from runs.csv, jobs.txt, sweep.sbatch, the
# spec (edited here) and the folders that get new entries
keep() { grep -v -e "^$sw/runs.csv " -e "^$sw/jobs.txt " -e "^$sw/sweep.sbatch " -e "^$sw/spec " -e "^$sw " -e "^$sw/runs "; }
snap | keep > "$tmp/before"
sed -i 's/^vary w = 0.5, 1$/vary w = 0.5, 1, 2/' "$sw/spec"
"$exe" sweep "$sw/spec" > "$tmp/out" 2>&1 || fail "larger sweep: $(cat "$tmp/out")"
grep -q "12 runs in runs.csv (4 new, 8 already there)" "$tmp/out" || fail "larger sweep: $(cat "$tmp/out")"
[ "$(sed -n 2,9p "$sw/runs.csv" | cut -d, -f2)" = "$(head -n 8 "$sw/jobs.txt")" ] || fail "jobs.txt order"
[ "$(sed -n 10p "$sw/runs.csv" | cut -d, -f1,2)" = "8,0008_w=2_c0=1_xk0=20_r0" ] || fail "new run: $(sed -n 10p "$sw/runs.csv")"
grep -qx '#SBATCH --array=0-3%3' "$sw/sweep.sbatch" || fail "array not grown: $(grep array "$sw/sweep.sbatch")"
snap > "$tmp/after2"
while read -r line; do
    grep -qxF "$line" "$tmp/after2" || fail "an existing file changed when the sweep grew: $line"
done < "$tmp/before"
[ "$(wc -l < "$tmp/before")" -gt 60 ] || fail "the snapshot of the sweep folder is too small"
# changing the swept keys or a run's tape is refused (exit 3), nothing written
cp "$sw/runs.csv" "$tmp/runs.csv"
sed 's/^link c0 xk0 = .*/vary c0 = 1 0.8/' "$sw/spec" > "$sw/spec2"
"$exe" sweep "$sw/spec2" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 3 ] && grep -q "was made with the swept keys w, c0, xk0" "$tmp/err" || fail "other keys: exit $rc: $(cat "$tmp/err")"
sed -i 's/^stepsize=.*/stepsize=0.12/' "$sw/tape"
"$exe" sweep "$sw/spec" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 3 ] && grep -q "differs from the tape this spec gives" "$tmp/err" || fail "edited base: exit $rc: $(cat "$tmp/err")"
cmp -s "$sw/runs.csv" "$tmp/runs.csv" || fail "runs.csv changed by a refused spec"
cp "$tmp/base.tape" "$sw/tape"

# ---- collect: replicas combined, against values worked out by hand -------------------------------
# summaries made up for the 8 done runs: Q_mean = 10*index, Q_err = index + 1 ; phase per replica
for i in 0 1 2 3 4 5 6 7; do
    f=$(sed -n "$((i + 1))p" "$sw/jobs.txt")
    ph=buds; [ $i -eq 3 ] && ph=gas
    printf 'sweeps,snapshots,steady,phase,Q_mean,Q_err,Q_tau,Q_neff,Q_start\n60,3,%d,%s,%d,%d,1,3,0\n' \
        $((i != 5)) $ph $((10 * i)) $((i + 1)) > "$sw/runs/$f/summary.csv"
done
"$exe" collect --no-analyze "$sw" > "$tmp/out" 2>&1 || fail "collect: $(cat "$tmp/out")"
grep -q "8 of 12 runs with a summary, 6 points" "$tmp/out" || fail "collect: $(cat "$tmp/out")"
[ "$(head -n 1 "$sw/collected.csv")" = "w,c0,xk0,n,n_done,n_steady,phase,Q_mean,Q_std,Q_err" ] || fail "header: $(head -n 1 "$sw/collected.csv")"
# point (w 0.5, c0 1): runs 0, 1: mean 5, std sqrt(50) = 7.0710678118654755, err sqrt(1 + 4)/2
row() { grep "^$1," "$sw/collected.csv"; }
want() { [ "$(row "$1")" = "$1,$2" ] || fail "collected row $1: $(row "$1"), expected $1,$2"; }
want "0.5,1,20" "2,2,2,buds,5,7.0710678118654755,1.1180339887498949"
want "0.5,0.8,28.5" "2,2,2,buds|gas,25,7.0710678118654755,2.5"
want "1,1,20" "2,2,1,buds,45,7.0710678118654755,3.905124837953327"
want "2,1,20" "2,0,0,,,,"
[ "$(grep -c , "$sw/collected_runs.csv")" -eq 13 ] || fail "collected_runs.csv rows"
grep -q '^8,0008_w=2_c0=1_xk0=20_r0,0,[0-9]*,2,1,20,waiting,,,' "$sw/collected_runs.csv" || fail "unfinished run row: $(sed -n 10p "$sw/collected_runs.csv")"
grep -q '^3,.*,done,60,3,1,gas,30,4,1,3,0$' "$sw/collected_runs.csv" || fail "run row 3: $(sed -n 5p "$sw/collected_runs.csv")"

# collect runs `trisurf analyze` on a done run without summary.csv (when analyze is built in)
if "$exe" analyze --help >/dev/null 2>&1; then
    f1=$(sed -n 2p "$sw/jobs.txt"); rm "$sw/runs/$f1/summary.csv"
    cp "$sw/collected.csv" "$tmp/collected.csv"
    "$exe" collect --no-analyze "$sw" > /dev/null 2>&1 || fail "collect --no-analyze"
    grep -q "^1,$f1,.*,no-summary," "$sw/collected_runs.csv" || fail "run 1 without summary: $(sed -n 3p "$sw/collected_runs.csv")"
    [ ! -e "$sw/runs/$f1/summary.csv" ] || fail "--no-analyze ran analyze"
    "$exe" collect "$sw" > "$tmp/out" 2>&1 || fail "collect with analyze: $(cat "$tmp/out")"
    [ -s "$sw/runs/$f1/summary.csv" ] || fail "collect did not run analyze on run 1"
    [ "$(sed -n 2p "$sw/runs/$f1/summary.csv" | cut -d, -f2)" = 3 ] || fail "analyze: not 3 snapshots"
    grep -q "^1,$f1,.*,done,60,3," "$sw/collected_runs.csv" || fail "run 1 after analyze: $(sed -n 3p "$sw/collected_runs.csv")"
    printf 'sweeps,snapshots,steady,phase,Q_mean,Q_err,Q_tau,Q_neff,Q_start\n60,3,1,buds,10,2,1,3,0\n' > "$sw/runs/$f1/summary.csv"
    "$exe" collect --no-analyze "$sw" > /dev/null 2>&1 || fail "collect again"
    cmp -s "$sw/collected.csv" "$tmp/collected.csv" || fail "collected.csv changed"
fi

# ---- the phase diagram (python3 + matplotlib) ----------------------------------------------------
py=
for p in python3 /usr/bin/python3; do
    if [ -z "$py" ] && "$p" -c 'import matplotlib' 2>/dev/null; then py=$p; fi
done
if [ -n "$py" ]; then
    "$py" "$src/scripts/phase_diagram.py" "$sw/collected.csv" --x w --y c0 --color Q -o "$tmp/pd.png" \
        --list > "$tmp/pd.txt" 2>&1 || fail "phase_diagram.py: $(cat "$tmp/pd.txt")"
    [ "$(head -c 4 "$tmp/pd.png" | od -An -c | tr -d ' ')" = '211PNG' ] || fail "not a PNG"
    grep -qx '0.5 1 buds steady 5' "$tmp/pd.txt" || fail "point (0.5, 1): $(cat "$tmp/pd.txt")"
    grep -qx '0.5 0.8 buds|gas steady 25' "$tmp/pd.txt" || fail "point (0.5, 0.8): $(cat "$tmp/pd.txt")"
    grep -qx '1 1 buds unsteady 45' "$tmp/pd.txt" || fail "point (1, 1): $(cat "$tmp/pd.txt")"
    grep -qx '2 1 - unfinished -' "$tmp/pd.txt" || fail "point (2, 1): $(cat "$tmp/pd.txt")"
else
    echo "note: no python3 with matplotlib: the phase diagram is not tested"
fi
echo "sweep: ok"
