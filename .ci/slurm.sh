#!/bin/sh
# CI: a small sweep (2 x 2 points x 2 replicas, a few seconds per run) run three times with the
# scripts `trisurf sweep` writes: uninterrupted (the reference), through GNU parallel, and through a
# real single-node SLURM (scripts/slurm-local.sh: munged + slurmctld + slurmd on 127.0.0.1, stopped
# by their PIDs at the end). In the last two one run is stopped with SIGTERM mid-way (GNU parallel:
# TERM to that run's trisurf; SLURM: scancel --signal=TERM --batch, the path of --signal=B:TERM@)
# and the sweep is submitted again. The runs' files (snapshots, PVD, restart file, statistics
# without the wall-clock columns) and the collected tables must equal the reference's.
# Usage: .ci/slurm.sh [TRISURF]   (default build/trisurf; needs root for apt-get and the daemons)
set -eu
cd "$(dirname "$0")/.."
src=$(pwd)
exe=$(realpath "${1:-build/trisurf}")
t0=$(date +%s)
if [ "$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
command -v parallel >/dev/null || $SUDO apt-get install -y -qq --no-install-recommends parallel >/dev/null

tmp=$(mktemp -d)
slurm_dir=$tmp/slurm
cleanup() {
    [ -d "$slurm_dir" ] && $SUDO sh "$src/scripts/slurm-local.sh" stop "$slurm_dir" || true
    rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL (.ci/slurm.sh): $*" >&2; exit 1; }
log() { echo "[slurm.sh $(($(date +%s) - t0)) s] $*"; }

# the base tape: nshell 5 (N = 127), 8 snapshots of 2000 sweeps (1-2 s per run)
sed -e 's/^nshell=.*/nshell=5/' -e 's/^mcsweeps=.*/mcsweeps=2000/' -e 's/^iterations=.*/iterations=8/' \
    -e 's/^quiet=.*/quiet=true/' -e 's/^number_of_vertices_with_c0=.*/number_of_vertices_with_c0=20/' \
    tapes/default.tape > "$tmp/tape"
cat > "$tmp/spec" <<'EOF'
base = tape
seed = 11
vary F = 0, 1
vary w = 0.5, 1
replicas = 2
slurm_limit = 2
slurm_signal = 30
parallel_jobs = 2
EOF
make_sweep() { # NAME
    mkdir -p "$tmp/$1"; cp "$tmp/tape" "$tmp/spec" "$tmp/$1/"
    "$exe" sweep "$tmp/$1/spec" >/dev/null || fail "trisurf sweep $1"
}
# summaries: `trisurf analyze` once it is built in, else the test stub (tests/data/sweep/stub_analyze.sh)
summarise() { # SWEEPDIR
    if ! "$exe" analyze --help >/dev/null 2>&1; then
        for d in "$1"/runs/*/; do sh "$src/tests/data/sweep/stub_analyze.sh" "${d%/}"; done
    fi
    "$exe" collect "$1" >/dev/null || fail "collect $1"
}
# the collected tables without columns that may hold wall-clock figures
reproducible() { # CSV
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = $i !~ /wall|[Ee]poch|seconds/ }
             { s = ""; for (i = 1; i <= NF; i++) if (keep[i]) s = s $i ","; print s }' "$1"
}
same_as_reference() { # SWEEPDIR
    for csv in collected.csv collected_runs.csv; do
        reproducible "$tmp/ref/$csv" > "$tmp/a"; reproducible "$1/$csv" > "$tmp/b"
        cmp -s "$tmp/a" "$tmp/b" || fail "$1/$csv differs from the uninterrupted sweep's: $(diff "$tmp/a" "$tmp/b" | head -5)"
    done
    for r in "$tmp"/ref/runs/*/; do
        name=$(basename "$r"); o=$1/runs/$name
        for f in "$r"timestep_*.vtu "$r"output.pvd "$r"dump.bin; do
            cmp -s "$f" "$o/$(basename "$f")" || fail "$o/$(basename "$f") differs from the uninterrupted run's"
        done
        cut -d, -f2- "$r/statistics.csv" | sed 's/,[^,]*$//' > "$tmp/a"
        cut -d, -f2- "$o/statistics.csv" | sed 's/,[^,]*$//' > "$tmp/b"
        cmp -s "$tmp/a" "$tmp/b" || fail "$o/statistics.csv differs from the uninterrupted run's"
    done
    [ "$(grep -c ',done,' "$1/collected_runs.csv")" -eq 8 ] || fail "$1: not 8 done runs"
}
# wait until run INDEX of SWEEPDIR is mid-way (2 to 6 of its 8 snapshots written); print its trisurf pid
midway() { # SWEEPDIR INDEX
    r=$1/runs/$(sed -n "$(($2 + 1))p" "$1/jobs.txt")
    n=0
    while [ $n -lt 1200 ]; do
        rows=$(($(cat "$r/statistics.csv" 2>/dev/null | wc -l) - 1))
        if [ "$rows" -ge 2 ] && [ "$rows" -le 6 ] && [ -s "$r/.lock" ]; then
            p=$(cat "$r/.lock")
            if [ "$(cat /proc/"$p"/comm 2>/dev/null)" = trisurf ]; then echo "$p"; return 0; fi
        fi
        [ "$rows" -ge 8 ] && fail "run $2 of $1 ended before it could be stopped mid-way"
        sleep 0.05; n=$((n + 1))
    done
    fail "run $2 of $1 did not reach the middle in 60 s"
}
interrupted() { # SWEEPDIR INDEX
    "$exe" sweep --status "$1" > "$tmp/st"
    grep -q "^$2 .*waiting .*interrupted (exit 5)" "$tmp/st" || fail "run $2 not shown as interrupted: $(cat "$tmp/st")"
    grep -q '^8 runs: 7 done, 0 running, 1 waiting, 0 failed' "$tmp/st" || fail "status after the stop: $(cat "$tmp/st")"
}
all_done() { # SWEEPDIR
    "$exe" sweep --status "$1" > "$tmp/st"
    grep -q '^8 runs: 8 done, 0 running, 0 waiting, 0 failed' "$tmp/st" || fail "not all done: $(cat "$tmp/st")"
}

# ---- the reference: uninterrupted ----------------------------------------------------------------
make_sweep ref
sh "$tmp/ref/parallel.sh" >/dev/null 2>&1 || fail "reference sweep"
all_done "$tmp/ref"
summarise "$tmp/ref"
log "reference sweep done"

# ---- GNU parallel: run 5 stopped with TERM to its trisurf, then parallel.sh again ----------------
make_sweep par
sh "$tmp/par/parallel.sh" >/dev/null 2>&1 & ppid=$!
pid=$(midway "$tmp/par" 5)
kill -TERM "$pid"
rc=0; wait $ppid || rc=$?
[ $rc -eq 1 ] || fail "GNU parallel: exit $rc after one run stopped (its exit code is the number of failed jobs)"
[ "$(awk -F'\t' 'NR > 1 && $7 == 5' "$tmp/par/sweep.joblog" | wc -l)" -eq 1 ] || fail "the joblog has no exit 5"
interrupted "$tmp/par" 5
sh "$tmp/par/parallel.sh" >/dev/null 2>&1 || fail "GNU parallel, second pass"
[ "$(sed 1d "$tmp/par/sweep.joblog" | wc -l)" -eq 9 ] || fail "the second pass ran more than the interrupted run"
all_done "$tmp/par"
summarise "$tmp/par"
same_as_reference "$tmp/par"
log "GNU parallel: interrupted and resumed sweep equals the reference"

# ---- SLURM: task 5 stopped by scancel --signal=TERM --batch, then the array submitted again -------
# (in a folder whose path has a blank and a '%', which the #SBATCH lines must carry: quoted, '%%')
slm="slm 50%"
eval "$($SUDO sh scripts/slurm-local.sh start "$slurm_dir")"
log "SLURM up"
make_sweep "$slm"
wait_job() { # JOBID: until squeue no longer lists it
    n=0
    while [ -n "$(squeue -h -j "$1" 2>/dev/null)" ]; do
        n=$((n + 1)); [ $n -lt 1200 ] || fail "SLURM job $1 still queued after 120 s"
        sleep 0.1
    done
}
job=$(sbatch --parsable "$tmp/$slm/sweep.sbatch") || fail "sbatch"
midway "$tmp/$slm" 5 >/dev/null
# SLURM 22.05 delivers the signal but exits 229 (ESLURM_ALREADY_DONE & 255) for an array task; the
# outcome is checked below (exit 5 recorded, "stopped by signal 15" in the run's log)
scancel --signal=TERM --batch "${job}_5" || log "scancel exited $? (the delivery is checked below)"
wait_job "$job"
interrupted "$tmp/$slm" 5
grep -q "stopped by signal 15" "$tmp/$slm/runs/0005_"*/log.txt || fail "task 5's trisurf did not get the TERM"
job=$(sbatch --parsable "$tmp/$slm/sweep.sbatch") || fail "sbatch (again)"
wait_job "$job"
all_done "$tmp/$slm"
summarise "$tmp/$slm"
same_as_reference "$tmp/$slm"
for r in "$tmp/$slm"/runs/*/; do
    grep -q "run.sh: start on .*, slurm job [0-9]" "$r/log.txt" || fail "$r/log.txt does not name its SLURM job"
done
[ "$(ls "$tmp/$slm/logs" | wc -l)" -eq 16 ] || fail "not one SLURM log per array task and submission"
log "SLURM: interrupted and resubmitted sweep equals the reference"
$SUDO sh scripts/slurm-local.sh stop "$slurm_dir"
log "SLURM stopped; .ci/slurm.sh passed"
