#!/bin/sh
# CLI: the field's tapes run unchanged (issue 22): the reference tape of fb86a41 and a tape written
# like trisurf-ng's current sample (tests/data/tapes/good/field_sample.tape: npoly 0 with
# internal_poly 1, spherical_harmonics_coefficients 21, pressure 10 with pswitch 0). -c only shortens
# the runs. Every key the program accepts but does not act on is named in exactly one note; a value
# that would switch an unsupported feature on is still refused; spherical_harmonics_coefficients = L
# writes ulm2.csv with one row per snapshot, and a continued run appends to it.
# Usage: field_tapes.sh TRISURF TESTS_DIR SOURCE_DIR
set -u
exe=$1; tests=$2
val=$(dirname "$exe")/validation/ts_validate
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
ref=$tests/data/tapes/good/reference-fb86a41.tape  # ../shared/tapes/reference-fb86a41.tape, byte for byte
sample=$tests/data/tapes/good/field_sample.tape
short="nshell=5,mcsweeps=10,iterations=3,number_of_vertices_with_c0=20,random_seed=5"
ignored="dmin_interspecies constvolprecision nmono k_spring internal_poly nfono xi R_nucleusY R_nucleusZ
nxmax nymax nzmax multiprocessing smp_cores cluster_nodes distributed_processes plane_d plane_F"

for tape in "$ref" "$sample"; do
    name=$(basename "$tape" .tape)
    "$exe" --tape "$tape" -d "$tmp/$name" -c "$short" > "$tmp/$name.out" 2> "$tmp/$name.err" ||
        fail "$name: exit $?: $(cat "$tmp/$name.err")"
    grep -q 'error' "$tmp/$name.err" && fail "$name: $(cat "$tmp/$name.err")"
    [ -s "$tmp/$name/timestep_000002.vtu" ] || fail "$name: no third snapshot"
    # each ignored key is named once, in a note, and nothing else is printed on stderr
    grep -v ': note: ' "$tmp/$name.err" | grep -q . && fail "$name: not a note: $(cat "$tmp/$name.err")"
    for k in $ignored; do
        n=$(grep -o "[ ,]$k[ ,]" "$tmp/$name.err" | wc -l)
        [ "$n" -eq 1 ] || fail "$name: '$k' named $n times in:
$(cat "$tmp/$name.err")"
    done
done
# the reference tape asks for no spectrum (spherical_harmonics_coefficients = 0): no ulm2.csv
[ ! -e "$tmp/reference-fb86a41/ulm2.csv" ] || fail "reference tape: ulm2.csv written with L = 0"
grep -q 'pressure = 10.0 is set but pswitch = 0' "$tmp/field_sample.err" || fail "no pressure note"

# ulm2.csv: a header, one row per snapshot (timestep 0, 1, 2 = the VTU files), L = 21 degrees
u=$tmp/field_sample/ulm2.csv
[ "$(wc -l < "$u")" -eq 4 ] || fail "ulm2.csv: $(wc -l < "$u") lines, expected a header and 3 rows"
[ "$(head -1 "$u" | tr , '\n' | wc -l)" -eq $((3 + 21 * 22 / 2)) ] || fail "ulm2.csv: wrong number of columns"
head -1 "$u" | grep -q '^timestep,OuterLoop,R,l0m0,l1m0,l1m1,l2m0,' || fail "ulm2.csv header: $(head -c 80 "$u")"
head -1 "$u" | grep -q ',l20m20$' || fail "ulm2.csv: the last column is not l20m20"
[ "$(cut -d, -f1,2 "$u" | tail -n +2 | tr '\n' ' ')" = "0,0 1,1 2,2 " ] || fail "ulm2.csv: timestep,OuterLoop column"
awk -F, 'NR > 1 { for (i = 3; i <= NF; i++) if ($i !~ /^[0-9.e+-]+$/ || $i < 0) exit 1; if ($3 < 1) exit 1 }' "$u" ||
    fail "ulm2.csv: a value is negative, not finite or R < 1"

# continuing the run (more iterations) appends rows 3 and 4; another L is refused
"$exe" --tape "$sample" -d "$tmp/field_sample" -c "${short%%,iterations=3*},iterations=5,${short#*iterations=3,}" \
    > /dev/null 2> "$tmp/cont.err" || fail "continue: exit $?: $(cat "$tmp/cont.err")"
[ "$(cut -d, -f1 "$u" | tail -n +2 | tr '\n' ' ')" = "0 1 2 3 4 " ] || fail "continued ulm2.csv: $(cut -d, -f1 "$u")"
# the notes are the current tape's, once; the tape stored in the restart file is read quietly
grep -q 'restart file tape' "$tmp/cont.err" && fail "continue: notes of the stored tape: $(cat "$tmp/cont.err")"
[ "$(grep -c 'single-core program' "$tmp/cont.err")" -eq 1 ] || fail "continue: $(cat "$tmp/cont.err")"
"$exe" --tape "$sample" -d "$tmp/field_sample" -c "$short,iterations=6,spherical_harmonics_coefficients=5" \
    > /dev/null 2> "$tmp/cont.err" && fail "another L accepted on continuation"
grep -q 'ulm2.csv: error: cannot append' "$tmp/cont.err" || fail "another L: $(cat "$tmp/cont.err")"

# --force-from-tape moves it aside with the other outputs and starts a new one
"$exe" --tape "$sample" -d "$tmp/field_sample" -c "$short" --force-from-tape > /dev/null 2> "$tmp/force.err" ||
    fail "force-from-tape: $(cat "$tmp/force.err")"
[ "$(wc -l < "$tmp/field_sample/previous-1/ulm2.csv")" -eq 6 ] || fail "ulm2.csv not moved to previous-1"
[ "$(wc -l < "$u")" -eq 4 ] || fail "fresh ulm2.csv: $(wc -l < "$u") lines"

# the validation tool fits it (the numbers of so short a run mean nothing; the plumbing must work)
if [ -x "$val" ]; then
    "$val" ulm2 "$u" --lmax 4 --blocks 2 > "$tmp/fit" 2> "$tmp/fit.err" || fail "ts_validate ulm2: $(cat "$tmp/fit.err")"
    [ "$(wc -l < "$tmp/fit")" -eq 2 ] || fail "ts_validate ulm2 output: $(cat "$tmp/fit")"
fi

# values that switch an unsupported feature on are still refused, at the line of the tape or of -c
for bad in npoly=2 nfil=1 R_nucleus=3 R_nucleusX=2 plane_confinement_switch=1; do
    "$exe" --tape "$sample" -d "$tmp/bad" -c "$short,$bad" > /dev/null 2> "$tmp/bad.err"; rc=$?
    [ $rc -eq 2 ] || fail "$bad: exit $rc, expected 2"
    grep -q "^<command-line>: error: ${bad%%=*} = ${bad#*=}: .* not supported by this simulator" "$tmp/bad.err" ||
        fail "$bad: $(cat "$tmp/bad.err")"
    [ ! -e "$tmp/bad" ] || fail "$bad: output folder created"
done
echo ok
