#!/bin/sh
# trisurf analyze: a short real run with CMC -> analysis.csv (one row per snapshot, its numbers equal to
# those the run itself wrote in statistics.csv), clusters.csv (the cluster sizes add up to the CMC
# count), summary.csv/json in the documented format; the field's VTU (its own statistics.csv's
# numbers); bad input (a folder without snapshots, a VTU without a needed array, a truncated
# statistics.csv, a bad command line): the documented exit code, a message, nothing written or replaced.
# Usage: analyze.sh TRISURF TESTS_DIR SOURCE_DIR
set -u
exe=$1; tests=$2; src=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
tape=$src/tapes/default.tape
opts="nshell=5,mcsweeps=20,iterations=12,random_seed=7,quiet=true,number_of_vertices_with_c0=25,w=2.0"
"$exe" --tape "$tape" -d "$tmp/run" -c "$opts" >/dev/null 2>&1 || fail "the run"

"$exe" analyze "$tmp/run" >"$tmp/out" 2>"$tmp/err" || fail "analyze: exit $?: $(cat "$tmp/err")"
grep -q "12 snapshots" "$tmp/out" || fail "analyze's line: $(cat "$tmp/out")"
for f in analysis.csv clusters.csv summary.csv summary.json; do
    [ -s "$tmp/run/$f" ] || fail "$f missing or empty"
done
ls "$tmp/run" | grep -q '\.tmp$' && fail "a temporary file was left"

# one row per snapshot, as many fields as the header
[ "$(wc -l < "$tmp/run/analysis.csv")" -eq 13 ] || fail "analysis.csv: $(wc -l < "$tmp/run/analysis.csv") lines, expected 13"
for f in analysis.csv clusters.csv summary.csv; do
    awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad }' "$tmp/run/$f" || fail "$f: rows of unequal length"
done
[ "$(wc -l < "$tmp/run/summary.csv")" -eq 2 ] || fail "summary.csv is not a header and one row"

# the columns by name (awk helper: value of column NAME in data row ROW)
col() { awk -F, -v name="$2" -v row="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next }
        NR == row + 1 { print $c }' "$1"; }
head -1 "$tmp/run/summary.csv" | grep -q '^sweeps,snapshots,steady,phase,' || fail "summary.csv's first columns"
for m in lambda1 lambda2 cmc_mean_cluster_size lbar_p; do
    for s in mean err tau neff start; do
        head -1 "$tmp/run/summary.csv" | tr , '\n' | grep -qx "${m}_$s" || fail "summary.csv lacks ${m}_$s"
    done
done
[ "$(col "$tmp/run/summary.csv" snapshots 1)" = 12 ] || fail "summary: snapshots"
[ "$(col "$tmp/run/summary.csv" sweeps 1)" = 240 ] || fail "summary: sweeps $(col "$tmp/run/summary.csv" sweeps 1), expected 12 x 20"
case "$(col "$tmp/run/summary.csv" phase 1)" in
    gas|buds|mixed|pearling|flat|elongated|unsteady|bare) ;;
    *) fail "phase label '$(col "$tmp/run/summary.csv" phase 1)'" ;;
esac
if command -v python3 >/dev/null 2>&1; then
    python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['snapshots']==12 and 'lambda1' in d['measures']" \
        "$tmp/run/summary.json" || fail "summary.json does not parse or lacks fields"
fi

# per snapshot: the sweeps done ((iteration + 1) x 20), and the numbers the run wrote itself during the
# run (statistics.csv: gyration eigenvalues, volume, E_bending, cluster counts) equal those computed
# from the restored snapshot
r=1
while [ $r -le 12 ]; do
    it=$(col "$tmp/run/analysis.csv" iteration $r)
    [ "$(col "$tmp/run/analysis.csv" sweeps $r)" -eq $(( (it + 1) * 20 )) ] || fail "row $r: sweeps"
    for pair in lambda1:lamdba1 lambda2:lambda2 lambda3:lambda3 volume:Volume E_bending:E_bending \
                cmc_clusters:cmc_clusters cmc_largest_cluster:cmc_largest_cluster; do
        a=$(col "$tmp/run/analysis.csv" "${pair%%:*}" $r); b=$(col "$tmp/run/statistics.csv" "${pair##*:}" $r)
        awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; m = (b < 0 ? -b : b); exit !(d <= 1e-9 * m + 1e-12) }' \
            || fail "row $r: ${pair%%:*} $a, statistics.csv ${pair##*:} $b"
    done
    # clusters.csv: the sizes of a snapshot's clusters add up to its CMC, their count to cmc_clusters
    snap=$(col "$tmp/run/analysis.csv" snapshot $r)
    sum=$(awk -F, -v s="$snap" '$1 == s { t += $5; n++ } END { print t + 0, n + 0 }' "$tmp/run/clusters.csv")
    [ "$sum" = "$(col "$tmp/run/analysis.csv" cmc $r) $(col "$tmp/run/analysis.csv" cmc_clusters $r)" ] \
        || fail "row $r: cluster sizes/count $sum"
    r=$((r + 1))
done

# a list of files, -o elsewhere: the same rows
"$exe" analyze -o "$tmp/list" "$tmp/run"/timestep_000000.vtu "$tmp/run"/timestep_000001.vtu >/dev/null 2>&1 \
    || fail "analyze a list of files"
[ "$(wc -l < "$tmp/list/analysis.csv")" -eq 3 ] || fail "list: rows"
[ "$(col "$tmp/list/analysis.csv" lbar_p 2)" = "$(col "$tmp/run/analysis.csv" lbar_p 2)" ] || fail "list: lbar_p differs"

# the field's VTU: its statistics.csv (row OuterLoop 1) holds the volume and eigenvalues of this state
field=$tests/data/field-vtu
"$exe" analyze -o "$tmp/field" "$field/nshell4-cmc12.vtu" >/dev/null 2>"$tmp/err" || fail "field VTU: $(cat "$tmp/err")"
for pair in lambda1:lamdba1 lambda2:lambda2 lambda3:lambda3 volume:Volume area:Area; do
    a=$(col "$tmp/field/analysis.csv" "${pair%%:*}" 1); b=$(col "$field/nshell4-cmc12.statistics.csv" "${pair##*:}" 2)
    awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-12 * b) }' \
        || fail "field: ${pair%%:*} $a, the field's statistics $b"
done
[ "$(col "$tmp/field/analysis.csv" cmc 1)" = 12 ] || fail "field: 12 CMC"
[ "$(col "$tmp/field/summary.csv" phase 1)" = unsteady ] || fail "field: one snapshot cannot be steady"

# --- bad input: exit code, message, nothing written, earlier outputs untouched ---
before=$(cat "$tmp/run/analysis.csv" "$tmp/run/summary.csv" | cksum)
mkdir "$tmp/empty"
"$exe" analyze "$tmp/empty" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 3 ] || fail "empty folder: exit $rc, expected 3"
grep -q "no snapshots" "$tmp/err" || fail "empty folder: message: $(cat "$tmp/err")"
[ -z "$(ls "$tmp/empty")" ] || fail "empty folder: something was written"

# a VTU without the type array (the field's ASCII file with the array renamed)
sed 's/Name="type"/Name="kind"/' "$field/nshell4-cmc12.vtu" > "$tmp/notype.vtu"
"$exe" analyze -o "$tmp/run" "$tmp/run/timestep_000000.vtu" "$tmp/notype.vtu" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 3 ] || fail "VTU without type: exit $rc, expected 3"
grep -q "type" "$tmp/err" || fail "VTU without type: the message does not name the array: $(cat "$tmp/err")"
grep -q "notype.vtu" "$tmp/err" || fail "VTU without type: the message does not name the file"
[ "$(cat "$tmp/run/analysis.csv" "$tmp/run/summary.csv" | cksum)" = "$before" ] || fail "VTU without type: outputs replaced"
ls "$tmp/run" | grep -q '\.tmp$' && fail "VTU without type: a temporary file was left"

# a truncated statistics.csv
mkdir "$tmp/trunc"
cp "$tmp/run"/timestep_*.vtu "$tmp/trunc/"
size=$(wc -c < "$tmp/run/statistics.csv")
head -c $((size - 40)) "$tmp/run/statistics.csv" > "$tmp/trunc/statistics.csv"
"$exe" analyze "$tmp/trunc" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 3 ] || fail "truncated statistics.csv: exit $rc, expected 3"
grep -q "statistics.csv:13:" "$tmp/err" || fail "truncated statistics.csv: message $(cat "$tmp/err")"
[ ! -e "$tmp/trunc/analysis.csv" ] && [ ! -e "$tmp/trunc/summary.csv" ] || fail "truncated statistics.csv: outputs written"

# a missing file: 1; bad command line: 2
"$exe" analyze -o "$tmp/x" "$tmp/nope.vtu" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "missing file: exit $rc, expected 1"
"$exe" analyze >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "no argument: exit $rc, expected 2"
"$exe" analyze --bogus "$tmp/run" >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "unknown option: exit $rc, expected 2"
"$exe" analyze --help | grep -q "Exit codes" || fail "analyze --help"
[ "$(cat "$tmp/run/analysis.csv" "$tmp/run/summary.csv" | cksum)" = "$before" ] || fail "outputs changed by failed runs"
echo ok
