#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The table of docs/scenes.md from validation/results/scenes.csv (written by `ts_validate scene`).

For each scene (tape) and each candidate model (nshell, scheme) the replicas (seeds) are averaged;
the error of a point is the larger of the combined block error sqrt(sum se^2) / R and half the spread
of the replicas (for R = 2, the standard error of their mean). Each candidate is compared with REF,
nshell 30 with the cotangent scheme, on the tested measures l1, l2, l3 (gyration eigenvalues over
their sum) and mean_cluster (the paper's <N>): relative deviation d = (model - REF) / REF, its error
s = sqrt(err_model^2 + err_REF^2) / |REF|. A measure passes if |d| <= TOL (10 %); the verdict is firm
when | |d| - TOL | > 2 s, else borderline. Per scene the chosen model is the passing candidate with
the smallest nshell, then the lowest CPU time per sweep; speed-up = CPU per sweep of REF / of it.

Writes validation/results/scenes_summary.csv (one row per candidate) and replaces the text between
the markers <!-- scenes-table begin --> and <!-- scenes-table end --> of docs/scenes.md. Standard
library only.

usage: scripts/scenes_table.py [--csv FILE] [--summary FILE] [--doc FILE] [--tol 0.10] [--ref-nshell 30]
"""
import argparse
import csv
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TESTED = ["l1", "l2", "l3", "mean_cluster"]
SHAPE = ["l1", "l2", "l3"]
REF = (30, "cotangent")  # --ref-nshell changes the nshell (validation/scenes.sh --quick)
SCHEME_ORDER = {"cotangent": 0, "cotangent_mixed": 1, "julicher": 2}
SHORT = {"cotangent": "cot", "cotangent_mixed": "mix", "julicher": "jul"}
BEGIN, END = "<!-- scenes-table begin -->", "<!-- scenes-table end -->"


def point(rows):
    """Mean over replicas, error, mean CPU per sweep."""
    out = {"seeds": len(rows), "nv": int(rows[0]["nv"]), "sweeps": int(rows[0]["sweeps"])}
    for m in TESTED + ["rg2_per_n", "largest_frac", "wmean_cluster"]:
        xs = [float(r[m]) for r in rows]
        es = [float(r[m + "_err"]) for r in rows]
        mean = sum(xs) / len(xs)
        blk = math.sqrt(sum(e * e for e in es)) / len(es)
        spread = (max(xs) - min(xs)) / 2 if len(xs) > 1 else 0.0
        out[m] = (mean, max(blk, spread))
    out["cpu"] = sum(float(r["cpu_s_per_sweep"]) for r in rows) / len(rows)
    return out


def pct(x):
    return f"{100 * x:+.1f} %"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--csv", default=os.path.join(ROOT, "validation/results/scenes.csv"))
    ap.add_argument("--summary", default=os.path.join(ROOT, "validation/results/scenes_summary.csv"))
    ap.add_argument("--doc", default=os.path.join(ROOT, "docs/scenes.md"))
    ap.add_argument("--tol", type=float, default=0.10)
    ap.add_argument("--ref-nshell", type=int, default=30)
    a = ap.parse_args()
    global REF
    REF = (a.ref_nshell, "cotangent")
    tol = a.tol
    with open(a.csv, newline="") as f:
        data = list(csv.DictReader(f))
    groups = {}
    for r in data:
        groups.setdefault((r["tape"], int(r["nshell"]), r["scheme"]), []).append(r)
    tapes = sorted({k[0] for k in groups})
    summary, table, grid = [], [], []
    cands_all = sorted({(k[1], k[2]) for k in groups if (k[1], k[2]) != REF},
                       key=lambda c: (c[0], SCHEME_ORDER.get(c[1], 9)))
    for tape in tapes:
        if (tape,) + REF not in groups:
            print(f"scenes_table: no REF rows for {tape}", file=sys.stderr)
            continue
        ref = point(groups[(tape,) + REF])
        # the REF replicas against each other: the seed-to-seed scatter of the short protocol
        rr = groups[(tape,) + REF]
        ref_spread = max(abs(float(rr[0][m]) - float(rr[-1][m])) / abs(float(rr[0][m])) for m in TESTED) \
            if len(rr) > 1 else float("nan")
        cands = []
        cells = []
        for ns, sc in cands_all:
            if (tape, ns, sc) not in groups:
                cells.append("–")
                continue
            c = point(groups[(tape, ns, sc)])
            row = {"tape": tape, "nshell": ns, "nv": c["nv"], "scheme": sc, "seeds": c["seeds"],
                   "sweeps": c["sweeps"], "cpu_s_per_sweep": f"{c['cpu']:.4g}",
                   "speedup": f"{ref['cpu'] / c['cpu']:.2f}"}
            ok, firm = {}, {}
            for m in TESTED:
                rv, re = ref[m]
                mv, me = c[m]
                d = (mv - rv) / rv
                s = math.hypot(me, re) / abs(rv)
                ok[m] = abs(d) <= tol
                firm[m] = abs(abs(d) - tol) > 2 * s
                row[m + "_dev"] = f"{d:.4f}"
                row[m + "_dev_err"] = f"{s:.4f}"
                row[m + "_pass"] = "yes" if ok[m] else "no"
                row[m + "_firm"] = "yes" if firm[m] else "no"
            row["pass_shape"] = "yes" if all(ok[m] for m in SHAPE) else "no"
            row["pass_clusters"] = "yes" if ok["mean_cluster"] else "no"
            row["pass_all"] = "yes" if all(ok.values()) else "no"
            row["firm_all"] = "yes" if all(firm.values()) else "no"
            summary.append(row)
            worst_shape = max(SHAPE, key=lambda m: abs(float(row[m + "_dev"])))
            cands.append((ns, c["cpu"], sc, row, worst_shape))
            mark = ("S" if row["pass_shape"] == "yes" else "s") + ("N" if row["pass_clusters"] == "yes" else "n")
            if not all(firm.values()):
                mark += "?"
            cells.append(mark)
        grid.append((tape, cells))

        def choose(key):
            ok = [x for x in cands if x[3][key] == "yes"]
            return min(ok, key=lambda x: (x[0], x[1])) if ok else None

        def describe(ch, measures):
            if ch is None:
                return ["none: REF only", "–", "1"]
            ns, cpu, sc, row, _ = ch
            w = max(measures, key=lambda m: abs(float(row[m + "_dev"])))
            dev = f"{w} {pct(float(row[w + '_dev']))} ± {100 * float(row[w + '_dev_err']):.1f}"
            weak = [m for m in measures if row[m + "_firm"] == "no"]
            if weak:
                dev += " (borderline: " + ", ".join(weak) + ")"
            return [f"{ns}, {sc}", dev, row["speedup"]]

        all_ch = describe(choose("pass_all"), TESTED)
        cl_ch = describe(choose("pass_clusters"), ["mean_cluster"])
        table.append([tape] + all_ch + cl_ch + [f"{100 * ref_spread:.1f} %",
                                                 f"{ref['cpu'] * 1e3:.2f} ms"])

    fields = ["tape", "nshell", "nv", "scheme", "seeds", "sweeps", "cpu_s_per_sweep", "speedup"]
    for m in TESTED:
        fields += [m + "_dev", m + "_dev_err", m + "_pass", m + "_firm"]
    fields += ["pass_shape", "pass_clusters", "pass_all", "firm_all"]
    with open(a.summary, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        w.writerows(summary)

    lines = [f"Tolerance {100 * tol:.0f} % of REF on each tested measure; "
             f"{data[0]['sweeps']} sweeps, replicas per point: {len({r['seed'] for r in data if r['tape'] == tapes[0]})}"
             f" (generated by scripts/scenes_table.py from validation/results/scenes.csv).", "",
             "| scene | all measures: smallest nshell, scheme | worst deviation | speed-up "
             "| ⟨N⟩ only: nshell, scheme | deviation | speed-up | REF seed scatter | REF CPU/sweep |",
             "|---|---|---|---|---|---|---|---|---|"]
    for t in table:
        lines.append("| " + " | ".join(t) + " |")
    lines += ["", "Every candidate (S/s: the shape measures l1, l2, l3 pass/fail; N/n: ⟨N⟩ passes/fails; "
              "?: at least one verdict borderline, within 2 σ of the tolerance):", "",
              "| scene | " + " | ".join(f"{ns} {SHORT.get(sc, sc)}" for ns, sc in cands_all) + " |",
              "|---|" + "---|" * len(cands_all)]
    for tape, cells in grid:
        lines.append(f"| {tape} | " + " | ".join(cells) + " |")
    lines += ["", "Per candidate over the scenes: mean deviation of l1 and of ⟨N⟩ from REF (their range in "
              "brackets), scenes that pass the shape measures and ⟨N⟩, mean speed-up:", "",
              "| nshell | scheme | l1 deviation | ⟨N⟩ deviation | pass shape | pass ⟨N⟩ | speed-up |",
              "|---|---|---|---|---|---|---|"]
    for ns, sc in cands_all:
        rs = [r for r in summary if r["nshell"] == ns and r["scheme"] == sc]
        if not rs:
            continue
        d1 = [float(r["l1_dev"]) for r in rs]
        dn = [float(r["mean_cluster_dev"]) for r in rs]
        sp = [float(r["speedup"]) for r in rs]
        lines.append(f"| {ns} | {sc} | {pct(sum(d1) / len(d1))} [{pct(min(d1))}, {pct(max(d1))}] "
                     f"| {pct(sum(dn) / len(dn))} [{pct(min(dn))}, {pct(max(dn))}] "
                     f"| {sum(r['pass_shape'] == 'yes' for r in rs)}/{len(rs)} "
                     f"| {sum(r['pass_clusters'] == 'yes' for r in rs)}/{len(rs)} | {sum(sp) / len(sp):.2f} |")
    block = "\n".join(lines)
    if os.path.exists(a.doc):
        with open(a.doc) as f:
            doc = f.read()
        if BEGIN in doc and END in doc:
            head, rest = doc.split(BEGIN, 1)
            _, tail = rest.split(END, 1)
            with open(a.doc, "w") as f:
                f.write(head + BEGIN + "\n" + block + "\n" + END + tail)
        else:
            print(f"scenes_table: {a.doc} has no table markers; table on stdout", file=sys.stderr)
            print(block)
    else:
        print(block)


if __name__ == "__main__":
    main()
