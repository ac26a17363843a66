#!/bin/sh
# CLI: `ts_validate ulm2` fits kappa from a ulm2.csv whose spectrum is known exactly.
# Rows 1-40 hold the Milner-Safran powers of kappa = 10 (sigma = 0), all m equal; rows 41-80 those of
# kappa = 30, put into the m > 0 columns only (|u_l0|^2 = 0, |u_lm|^2 = (2l+1)/(2l) / (kappa X_l)),
# which gives the same P_l only if P_l = (|u_l0|^2 + 2 sum_{m>0} |u_lm|^2) / (2l+1).
# Known answers: 8 blocks of 10 rows fit kappa = 10, 10, 10, 10, 30, 30, 30, 30 exactly, so
# kappa_err = sqrt(4 * 100 * 2 / 7) / sqrt(8) = 10 / sqrt(7); the mean of the powers is
# (1/10 + 1/30) / 2 / X_l = 1 / (15 X_l): kappa_fit = 15, b = 0. With --skip 40: 30 +- 0.
# Usage: ulm2_fit.sh TRISURF TESTS_DIR SOURCE_DIR
set -u
exe=$1
val=$(dirname "$exe")/validation/ts_validate
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -x "$val" ] || fail "no $val"
L=8
awk -v L=$L 'BEGIN {
    printf "timestep,OuterLoop,R"
    for (l = 0; l < L; l++) for (m = 0; m <= l; m++) printf ",l%dm%d", l, m
    printf "\n"
    for (r = 0; r < 80; r++) {
        k = r < 40 ? 10 : 30
        printf "%d,%d,10", r, r
        for (l = 0; l < L; l++) for (m = 0; m <= l; m++) {
            X = (l - 1) * l * (l + 1) * (l + 2); v = 0
            if (l >= 2) {
                if (r < 40) v = 1 / (k * X)
                else if (m > 0) v = (2 * l + 1) / (2 * l) / (k * X)
            }
            printf ",%.17g", v
        }
        printf "\n"
    }
}' > "$tmp/ulm2.csv"

"$val" ulm2 "$tmp/ulm2.csv" --lmin 2 --lmax 7 --blocks 8 > "$tmp/out" 2> "$tmp/err" || fail "exit $?: $(cat "$tmp/err")"
[ "$(head -1 "$tmp/out")" = "file,rows,skip,lmin,lmax,blocks,kappa_fit,kappa_err,b_fit,b_err,sigma_bar,sigma_bar_err,mean_R" ] ||
    fail "header: $(head -1 "$tmp/out")"
tail -1 "$tmp/out" | awk -F, '
    function near(x, y, t) { return (x - y < t && y - x < t) }
    { if ($2 != 80 || $5 != 7) { print "rows/lmax: " $0; exit 1 }
      if (!near($7, 15, 1e-9)) { print "kappa_fit " $7 " != 15"; exit 1 }
      if (!near($8, 10 / sqrt(7), 1e-5)) { print "kappa_err " $8 " != 10/sqrt(7)"; exit 1 }
      if (!near($9, 0, 1e-9)) { print "b_fit " $9 " != 0"; exit 1 }
      if (!near($13, 10, 1e-12)) { print "mean_R " $13; exit 1 } }' || fail "fit: $(tail -1 "$tmp/out")"

"$val" ulm2 "$tmp/ulm2.csv" --lmax 7 --skip 40 > "$tmp/out" 2> "$tmp/err" || fail "skip: exit $?: $(cat "$tmp/err")"
tail -1 "$tmp/out" | awk -F, '{ if ($2 != 40 || $7 - 30 > 1e-9 || 30 - $7 > 1e-9 || $8 > 1e-9) exit 1 }' ||
    fail "skip 40: $(tail -1 "$tmp/out")"

# bad input: a header that is not ulm2's, a malformed row, a fit range beyond the file
printf 'a,b\n1,2\n' > "$tmp/bad.csv"
"$val" ulm2 "$tmp/bad.csv" > /dev/null 2> "$tmp/err" && fail "bad header accepted"
grep -q "bad.csv:1: error: not a ulm2.csv header" "$tmp/err" || fail "bad header: $(cat "$tmp/err")"
head -3 "$tmp/ulm2.csv" > "$tmp/short.csv"; echo "5,5,1,2,x" >> "$tmp/short.csv"
"$val" ulm2 "$tmp/short.csv" --lmax 7 > /dev/null 2> "$tmp/err" && fail "bad row accepted"
grep -q "short.csv:4: error: expected" "$tmp/err" || fail "bad row: $(cat "$tmp/err")"
"$val" ulm2 "$tmp/ulm2.csv" --lmax 9 > /dev/null 2> "$tmp/err" && fail "lmax beyond the file accepted"
grep -q "lmax <= 7" "$tmp/err" || fail "lmax: $(cat "$tmp/err")"
echo ok
