#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# scripts/scenes_table.py (docs/scenes.md): the verdicts of a synthetic set of runs whose answers are
# worked out by hand, the exclusion of unsteady runs, the seed-scatter tolerance, the instruction-count
# speed-up, the provisional (unsteady-included) comparison labelled as such, and a table that is the same bytes when made twice.
# Called as: sh scenes_table.sh TRISURF_EXE TESTS_DIR PROJECT_DIR
set -eu
PROJECT=$3
command -v python3 >/dev/null || { echo "python3 missing: skipped"; exit 0; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
# REF (nshell 15): <N> of the seeds 10, 11, 12 -> mean 11, sd 1, se 1/sqrt(3), cv 1/11,
#   tolerance max(0.10, 2/11) = 0.181818.
# nshell 10: <N> 11, 11, 11 (other measures as REF's seeds): d = 0, s = (1/sqrt3)/11 = 0.0525,
#   |d| + 2 s = 0.105 <= 0.1818 -> pass; the other measures d = 0, s = sqrt(2/3)/11 = 0.0742,
#   0.148 <= 0.1818 -> pass; accepted. Its 4th seed is unsteady with <N> = 100 and must be left out.
# nshell 12: <N> 13, 13, 13: d = 2/11 = 0.1818, s = 0.0525 -> neither pass nor fail: open.
# nshell 8:  <N> 20, 20, 20: d = 9/11 = 0.818, |d| - 2 s > 0.1818 -> fail: rejected.
# nshell 6:  two steady seeds of three -> not judged.
# nshell 9:  only <N> steady (20, 20, 20: fails) -> rejected although the rest is not judged.
# nshell 7:  only <N> steady (11, 11, 11: passes) -> not judged (the other measures); the judged one passes.
# nshell 5:  only <N> steady (13, 13, 13: open, as nshell 12) -> not judged; the judged one is open.
# nshell 20 (larger than REF): <N> 11, 11, 11 as nshell 10 -> passes every measure -> "larger than REF: agrees";
#   nshell 18: <N> 20, 20, 20 -> "larger than REF: differs".
# Instructions per sweep: REF 7.5e6, nshell 10 1.5e6 -> speed-up 5.
python3 - "$T" <<'PY'
import csv, sys
sys.path.insert(0, "")
t = sys.argv[1]
meas = ["mean_cluster", "largest_share", "lbar_p", "l1_per_n", "l2_per_n", "l3_per_n"]
head = ["scene", "nshell", "vertices", "seed", "scheme", "relax_sweeps", "planned_sweeps", "sweeps",
        "snapshots", "status", "phase", "cpu_s", "reason"]
for m in meas:
    head += [f"{m}_{s}" for s in ["mean", "err", "tau", "neff", "start", "steady"]]
rows = []
def run(ns, seed, n, other, status="steady", only=None):
    r = {"scene": "s", "nshell": ns, "vertices": 5 * ns * ns + 2, "seed": seed, "scheme": "cotangent",
         "relax_sweeps": 1000, "planned_sweeps": 5000, "sweeps": 5000, "snapshots": 40, "status": status,
         "phase": "buds", "cpu_s": "1.0", "reason": ""}
    for m in meas:
        v = n if m == "mean_cluster" else other
        r.update({f"{m}_mean": v, f"{m}_err": 0.1, f"{m}_tau": 1, f"{m}_neff": 40, f"{m}_start": 2000,
                  f"{m}_steady": 1 if (status == "steady" and only is None) or m == only else 0})
    rows.append(r)
for s, v in zip([1, 2, 3], [10, 11, 12]):
    run(15, s, v, v)
    run(10, s, 11, v)
    run(12, s, 13, v)
    run(8, s, 20, v)
    run(6, s, 11, v, "steady" if s < 3 else "unsteady")
    run(9, s, 20, v, "unsteady", "mean_cluster")
    run(7, s, 11, v, "unsteady", "mean_cluster")
    run(5, s, 13, v, "unsteady", "mean_cluster")
    run(20, s, 11, v)
    run(18, s, 20, v)
run(10, 4, 100, 100, "unsteady")
with open(t + "/runs.csv", "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=head, lineterminator="\n")
    w.writeheader(); w.writerows(rows)
with open(t + "/speed.csv", "w") as f:
    f.write("scene,nshell,vertices,sweeps,instructions\ns,15,1127,10,75000000\ns,10,502,10,15000000\n")
with open(t + "/doc.md", "w") as f:
    f.write("before\n<!-- scenes-table begin -->\nold\n<!-- scenes-table end -->\nafter\n")
PY
py() { python3 "$PROJECT/scripts/scenes_table.py" table --runs "$T/runs.csv" --speed "$T/speed.csv" --series "$T/none.csv" \
    --summary "$T/summary.csv" --doc "$T/doc.md" --ref-nshell 15; }
py
cp "$T/doc.md" "$T/doc1.md"; cp "$T/summary.csv" "$T/summary1.csv"
py
cmp "$T/doc.md" "$T/doc1.md" && cmp "$T/summary.csv" "$T/summary1.csv" || { echo "FAIL: table not reproducible"; exit 1; }
head -1 "$T/doc.md" | grep -qx before && tail -1 "$T/doc.md" | grep -qx after || { echo "FAIL: text outside the markers changed"; exit 1; }
! grep -q '^old$' "$T/doc.md" || { echo "FAIL: old table kept"; exit 1; }
python3 - "$T/summary.csv" <<'PY'
import csv, sys
allrows = list(csv.DictReader(open(sys.argv[1])))
rows = {int(r["nshell"]): r for r in allrows if r["basis"] == "steady"}
prov = {int(r["nshell"]): r for r in allrows if r["basis"] == "provisional"}
fail = []
def want(ns, key, val, tol=None):
    got = rows[ns][key]
    ok = abs(float(got) - val) <= tol if tol is not None else got == val
    if not ok:
        fail.append(f"nshell {ns} {key}: {got}, expected {val}")
want(15, "verdict", "REF")
want(20, "verdict", "larger than REF: agrees")
want(18, "verdict", "larger than REF: differs")
want(10, "verdict", "accepted")
want(10, "steady_seeds", "3")
want(10, "mean_cluster_mean", 11.0, 1e-9)
want(10, "mean_cluster_tol", 2 / 11, 1e-5)
want(10, "mean_cluster_dev_err", (1 / 3 ** 0.5) / 11, 1e-5)
want(10, "lbar_p_dev_err", (2 / 3) ** 0.5 / 11, 1e-5)
want(10, "speedup_instructions", 5.0, 1e-9)
want(12, "mean_cluster_dev", 2 / 11, 1e-5)
want(12, "mean_cluster_verdict", "open")
want(12, "verdict", "open")
want(8, "mean_cluster_verdict", "fail")
want(8, "verdict", "rejected")
want(6, "steady_seeds", "2")
want(9, "verdict", "rejected")
want(9, "mean_cluster_k", "3")
want(9, "lbar_p_verdict", "not judged")
want(7, "mean_cluster_verdict", "pass")
if rows[7]["verdict"] != "not judged: largest_share, lbar_p, l1_per_n, l2_per_n, l3_per_n with < 3 steady seeds; " \
        "the judged ones (mean_cluster) pass":
    fail.append(f"nshell 7 verdict: {rows[7]['verdict']}")
if not rows[5]["verdict"].endswith("; the judged ones (mean_cluster) open"):
    fail.append(f"nshell 5 verdict: {rows[5]['verdict']}")
if not rows[6]["verdict"].startswith("not judged"):
    fail.append(f"nshell 6 verdict: {rows[6]['verdict']}, expected not judged")
# provisional basis: every run with a window, so nshell 10 includes the unsteady <N> = 100
if abs(float(prov[10]["mean_cluster_mean"]) - (3 * 11 + 100) / 4) > 1e-9 or prov[10]["steady_seeds"] != "4":
    fail.append(f"provisional nshell 10 mean {prov[10]['mean_cluster_mean']}, expected 33.25 over 4 runs")
if not prov[10]["verdict"].startswith("provisional"):
    fail.append(f"provisional verdict not labelled: {prov[10]['verdict']}")
if fail:
    print("FAIL:\n" + "\n".join(fail)); sys.exit(1)
print("scenes_table: verdicts, tolerance, errors, speed-up and reproducibility as worked out by hand")
PY
