#!/bin/sh
# CI: open a short run in the real ParaView, as a new user would (Debian's paraview and its pvpython,
# headless under xvfb-run), and check what it sees: tests/paraview/check.py (time values = sweeps
# done, FieldData, arrays, Scalars/Normals, ParaView's generated normals against ours, a picture).
# Facts behind the recipe: pvpython is in python3-paraview, which conflicts with python3-vtk9 (both
# ship vtkmodules), so it is unpacked privately and run with PYTHONPATH unset; rendering needs an X
# server (xvfb-run); a render can lose a race for the Xvfb display, so a failure that is not the
# check's own FAIL is retried once; a crashed pvpython may hang, hence timeout -k.
# Expects build/trisurf (the README build of .ci/run); builds it if missing.
set -eu
cd "$(dirname "$0")/.."
if [ "$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive

t0=$(date +%s)
$SUDO apt-get install -y -qq --no-install-recommends paraview xvfb xauth >/dev/null
pv=$(mktemp -d)
trap 'rm -rf "$pv"' EXIT
(cd "$pv" && apt-get download -qq python3-paraview >/dev/null 2>&1 && dpkg -x python3-paraview_*.deb root)
pvpython=$(ls "$pv"/root/usr/bin/pvpython3* 2>/dev/null | head -n 1)
[ -n "$pvpython" ] || { echo "error: no pvpython in python3-paraview" >&2; exit 1; }
t1=$(date +%s)

[ -x build/trisurf ] || { cmake -S . -B build -DTS_WERROR=ON && cmake --build build -j2; }
run=$pv/run
# nshell 6, 30 CMC, inititer 1 and 3 snapshots of 20 sweeps: times 40, 60, 80. The default tape has
# adhesion, stretching and the Gaussian term off, so their arrays must be left out.
build/trisurf --tape tapes/default.tape -d "$run" \
    -c "nshell=6,mcsweeps=20,inititer=1,iterations=3,random_seed=3,quiet=true,number_of_vertices_with_c0=30" 2>/dev/null
png=$PWD/build/paraview-check.png
check() {
    env -u PYTHONPATH timeout -k 10 300 xvfb-run -a -s "-screen 0 1280x1024x24" \
        "$pvpython" tests/paraview/check.py "$run" "$png" 20 1 3 \
        adhesion_strength adhesion_energy stretching_energy second_curvature second_bending_modulus \
        >"$pv/log" 2>&1
}
if ! check; then
    if grep -q '^FAIL:' "$pv/log"; then cat "$pv/log" >&2; exit 1; fi
    echo "paraview: the check did not finish (exit without FAIL; an Xvfb race?); retrying once" >&2
    check || { cat "$pv/log" >&2; exit 1; }
fi
grep '^ok:' "$pv/log"
t2=$(date +%s)
echo "paraview: install $((t1 - t0)) s, run and check $((t2 - t1)) s; picture in $png"
