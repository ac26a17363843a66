#!/bin/sh
# CI: open a short run in the real ParaView, as a new user would (Debian's paraview and its pvpython,
# headless under xvfb-run), and check what it sees: tests/paraview/check.py (time values = sweeps
# done, FieldData, arrays, Scalars/Normals, ParaView's generated normals against ours, a picture).
# Facts behind the recipe: pvpython is in python3-paraview, which conflicts with python3-vtk9 (both
# ship vtkmodules), so it is unpacked privately and run with PYTHONPATH unset; rendering needs an X
# server (xvfb-run), and only the picture needs one; the X connection of a render fails now and then,
# so a picture run that aborts without the check's own FAIL is retried; a crashed pvpython may hang,
# hence timeout -k.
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
pv_run() { env -u PYTHONPATH timeout -k 10 300 "$@" >"$pv/log" 2>&1; }
# the data: no X server needed
if ! pv_run "$pvpython" tests/paraview/check.py "$run" 20 1 3 \
        adhesion_strength adhesion_energy stretching_energy second_curvature second_bending_modulus; then
    cat "$pv/log" >&2; exit 1
fi
grep '^ok:' "$pv/log"
# the picture, under Xvfb. Here (2 cores, load ~14) one pvpython render in 4 to 6 aborted with "bad X
# server connection", with xvfb-run -a and with an Xvfb of its own alike; a retry worked. A failure
# without the check's own FAIL line is therefore retried, at most twice.
png=$PWD/build/paraview-check.png
n=0
until pv_run xvfb-run -a -s "-screen 0 1280x1024x24" "$pvpython" tests/paraview/check.py --picture "$run" "$png"; do
    n=$((n + 1))
    if grep -q '^FAIL:' "$pv/log" || [ $n -gt 2 ]; then cat "$pv/log" >&2; exit 1; fi
    echo "paraview: the picture run aborted ($(grep -m1 -o 'bad X server connection' "$pv/log" || echo 'no FAIL line')); retry $n" >&2
done
grep '^ok:' "$pv/log"
t2=$(date +%s)
echo "paraview: install $((t1 - t0)) s, run and check $((t2 - t1)) s; picture in $png"
