#!/bin/sh
# trisurf plot / analyze --plot: every PNG written, non-empty and a PNG, from a short real run; plot on a
# run without analysis analyses it first; a missing python3 or matplotlib gives exit 1 and says what to
# install. Skipped (with a note) where matplotlib is not installed: the README's set-up installs it, and
# CI (.ci/run) does.
# Usage: plot.sh TRISURF TESTS_DIR SOURCE_DIR
set -u
exe=$1; tests=$2; src=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
if ! /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
    echo "SKIPPED: /usr/bin/python3 cannot import matplotlib (apt-get install python3-matplotlib)"
    exit 0
fi
pngs="energy acceptance shape clusters segregation final_shape"
check_pngs() {
    for p in $pngs; do
        f=$1/$p.png
        [ -s "$f" ] || fail "$f missing or empty"
        [ "$(head -c 4 "$f" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "$f is not a PNG"
    done
    ls "$1" | grep -q '\.tmp' && fail "a temporary file was left in $1"
    return 0
}
tape=$src/tapes/default.tape
opts="nshell=5,mcsweeps=20,iterations=10,random_seed=11,quiet=true,number_of_vertices_with_c0=25,w=2.0"
"$exe" --tape "$tape" -d "$tmp/run" -c "$opts" >/dev/null 2>&1 || fail "the run"

"$exe" analyze --plot "$tmp/run" >/dev/null 2>"$tmp/err" || fail "analyze --plot: exit $?: $(cat "$tmp/err")"
check_pngs "$tmp/run"

# plot on a fresh copy without analysis: analyses first, PNGs into -o
mkdir "$tmp/run2"
cp "$tmp/run"/timestep_*.vtu "$tmp/run"/statistics.csv "$tmp/run2/"
"$exe" plot -o "$tmp/png" "$tmp/run2" >/dev/null 2>"$tmp/err" || fail "plot: exit $?: $(cat "$tmp/err")"
check_pngs "$tmp/png"
[ -s "$tmp/png/analysis.csv" ] || fail "plot did not analyse first"


# missing python3, missing matplotlib: exit 1 and a message naming the package
TRISURF_PYTHON=$tmp/no-python "$exe" plot "$tmp/run" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "missing python3: exit $rc, expected 1"
grep -q "python3-matplotlib" "$tmp/err" || fail "missing python3: message $(cat "$tmp/err")"
mkdir -p "$tmp/fake/matplotlib"
echo 'raise ImportError("no matplotlib here")' > "$tmp/fake/matplotlib/__init__.py"
PYTHONPATH=$tmp/fake "$exe" plot "$tmp/run" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "missing matplotlib: exit $rc, expected 1"
grep -q "python3-matplotlib" "$tmp/err" || fail "missing matplotlib: message $(cat "$tmp/err")"
TRISURF_PLOT_SCRIPT=$tmp/none.py "$exe" plot "$tmp/run" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "missing script: exit $rc, expected 1"
"$exe" plot >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "plot without a folder: exit $rc, expected 2"
echo ok
