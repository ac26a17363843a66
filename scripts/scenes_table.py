#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The scene table of docs/scenes.md, at steady state (validation/scenes.sh; issue 20).

Three subcommands:

  collect  read the run folders of validation/scenes.sh (each analysed by `trisurf analyze`:
           summary.csv, summary.json, analysis.csv; docs/analysis.md) and write
           validation/results/scenes_runs.csv (one row per run: whether the detector called it
           steady, the steady-window mean, error, tau, n_eff and start of each tested measure, the
           CPU time) and scenes_series.csv (the tested measures per snapshot, for plots and checks).
           A run folder without summary.csv is written as status "unfinished".
  table    from scenes_runs.csv (and scenes_speed.csv, the callgrind instruction counts) write
           scenes_summary.csv (one row per scene and candidate nshell) and the text between the
           markers <!-- MARKER begin --> and <!-- MARKER end --> of docs/scenes.md (--marker,
           default scenes-table). Deterministic: the same CSV give the same bytes. A nshell above
           REF is judged by the same rule and labelled as a check of REF ("agrees", "differs").
  tau      from a scenes_series.csv (and its runs file): each run's autocorrelation time over its
           whole recorded series per measure (Sokal's window, as src/core/timeseries.c), the ratio
           of the run's length to it, and the detector rules failed; a diagnosis, not a verdict.

The comparison (docs/scenes.md, "How a candidate is judged"): per scene and nshell, the steady-window
means of the runs that the detector called steady are averaged over seeds; the error of that average
is the seed-to-seed standard deviation / sqrt(k) (k steady seeds). A candidate's relative deviation
from REF is d = (cand - REF) / REF with error s = sqrt(se_cand^2 + se_REF^2) / |REF|. The tolerance
of a measure is T = max(TOL, 2 cv_REF), cv_REF being REF's seed-to-seed standard deviation over its
mean: never tighter than the spread of REF's own seeds. Verdict: "pass" if |d| + 2 s <= T, "fail" if
|d| - 2 s > T, otherwise "open" (the seeds do not resolve it); "not judged" with fewer than 3 seeds
of the candidate or of REF steady in that measure. A candidate is accepted for a scene when every
tested measure passes, rejected when one fails. Standard library only.
"""
import argparse
import csv
import json
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# tested measures: name in scenes_runs.csv, how it is made from analyze's summary, label in the doc
TESTED = [
    ("mean_cluster", "cmc_mean_cluster_size", "⟨N⟩"),
    ("largest_share", "cmc_largest_cluster", "largest share"),
    ("lbar_p", "lbar_p", "ℓ̄_p"),
    ("l1_per_n", "lambda1", "λ₁²/N"),
    ("l2_per_n", "lambda2", "λ₂²/N"),
    ("l3_per_n", "lambda3", "λ₃²/N"),
]
STATS = ["mean", "err", "tau", "neff", "start", "steady"]
MIN_SEEDS = 3


def fnum(x):
    return f"{x:.6g}"


def collect(a):
    jobs = []
    with open(a.jobs) as f:
        for line in f:
            p = line.split()
            if len(p) == 6:  # scene nshell relax recorded extension seed (validation/scenes.sh)
                jobs.append((p[0], int(p[1]), int(p[2]), int(p[3]), int(p[4]), int(p[5])))
    jobs.sort(key=lambda j: (j[0], -j[1], j[5]))
    head = ["scene", "nshell", "vertices", "seed", "scheme", "relax_sweeps", "planned_sweeps", "extended",
            "sweeps", "snapshots", "status", "phase", "cpu_s", "reason"]
    for m, _, _ in TESTED:
        head += [f"{m}_{s}" for s in STATS]
    rows, series = [], []
    for scene, ns, relax, rec, _, seed in jobs:
        d = os.path.join(a.work, f"{scene}-n{ns}-s{seed}")
        n = 5 * ns * ns + 2
        planned = (relax + rec) * a.mcsweeps
        try:
            with open(d + ".plan") as f:
                planned = int(f.read().split()[0])
        except (OSError, ValueError, IndexError):
            pass
        row = {"scene": scene, "nshell": ns, "vertices": n, "seed": seed, "scheme": "cotangent",
               "relax_sweeps": relax * a.mcsweeps, "planned_sweeps": planned,
               "extended": "yes" if planned > (relax + rec) * a.mcsweeps else "no"}
        cpu = float("nan")
        try:
            with open(d + ".time") as f:
                parts = [ln.split() for ln in f]
            vals = [float(p[0]) + float(p[1]) for p in parts
                    if len(p) == 2 and all(x.replace(".", "", 1).isdigit() for x in p)]
            if vals:
                cpu = sum(vals)
        except OSError:
            pass
        row["cpu_s"] = f"{cpu:.1f}"
        summ = os.path.join(d, "summary.csv")
        if not os.path.exists(summ):
            row.update({"sweeps": "nan", "snapshots": 0, "status": "unfinished", "phase": "", "reason": "not run to its end"})
            for m, _, _ in TESTED:
                row.update({f"{m}_{s}": "nan" for s in STATS})
            rows.append(row)
            continue
        with open(summ, newline="") as f:
            sm = next(csv.DictReader(f))
        with open(os.path.join(d, "summary.json")) as f:
            js = json.load(f)
        cmc = float(sm["cmc_mean"])
        row["sweeps"] = sm["sweeps"]
        row["snapshots"] = sm["snapshots"]
        row["status"] = "steady" if sm["steady"] == "1" else "unsteady"
        if int(float(sm["sweeps"])) < planned:
            row["status"] = "unfinished, " + row["status"]
        row["phase"] = sm["phase"]
        reason = js.get("reason") or ""
        row["reason"] = reason if isinstance(reason, str) else json.dumps(reason, sort_keys=True)
        for m, src, _ in TESTED:
            scale = 1.0
            if m == "largest_share":
                scale = 1.0 / cmc
            elif m.endswith("_per_n"):
                scale = 1.0 / n
            for s in ["mean", "err"]:
                row[f"{m}_{s}"] = fnum(float(sm[f"{src}_{s}"]) * scale)
            row[f"{m}_tau"] = fnum(float(sm[f"{src}_tau"]))
            row[f"{m}_neff"] = fnum(float(sm[f"{src}_neff"]))
            row[f"{m}_start"] = sm[f"{src}_start"]
            st = js.get("measures", {}).get(src, {}).get("steady")
            row[f"{m}_steady"] = "1" if st else "0"
        rows.append(row)
        with open(os.path.join(d, "analysis.csv"), newline="") as f:
            for r in csv.DictReader(f):
                sr = {"scene": scene, "nshell": ns, "seed": seed, "sweeps": r["sweeps"]}
                for m, src, _ in TESTED:
                    v = float(r[src])
                    if m == "largest_share":
                        v /= float(r["cmc"])
                    elif m.endswith("_per_n"):
                        v /= n
                    sr[m] = fnum(v)
                series.append(sr)
    with open(a.runs, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=head, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    with open(a.series, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["scene", "nshell", "seed", "sweeps"] + [m for m, _, _ in TESTED],
                           lineterminator="\n")
        w.writeheader()
        w.writerows(series)
    print(f"scenes_table: {len(rows)} runs -> {a.runs}, {len(series)} snapshots -> {a.series}")


def group(runs, scene, ns):
    return [r for r in runs if r["scene"] == scene and int(r["nshell"]) == ns]


def point(rs, steady_only=True):
    """Seed average of each measure: mean, standard error, relative seed scatter (cv), and k, the
    seeds it rests on. steady_only: per measure, the finished runs whose detector called that measure
    steady (its own `steady` in summary.json); else every run with a finite window mean."""
    out = {"k": sum(1 for r in rs if r["status"] == "steady"), "all": len(rs)}
    for m, _, _ in TESTED:
        if steady_only:
            st = [r for r in rs if r[m + "_steady"] == "1" and not r["status"].startswith("unfinished")]
        else:
            st = list(rs)
        xs = [float(r[m + "_mean"]) for r in st]
        xs = [x for x in xs if math.isfinite(x)]
        out[m + "_k"] = len(xs)
        if not xs:
            out[m] = (float("nan"), float("nan"), float("nan"))
            continue
        mean = sum(xs) / len(xs)
        sd = math.sqrt(sum((x - mean) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else float("nan")
        out[m] = (mean, sd / math.sqrt(len(xs)), sd / abs(mean) if mean else float("nan"))
    if not steady_only:
        out["k"] = max(out[m + "_k"] for m, _, _ in TESTED)
    return out


def pct(x, signed=True):
    if not math.isfinite(x):
        return "–"
    return f"{100 * x:+.1f} %" if signed else f"{100 * x:.1f} %"


def compare(a, runs, scenes, speed, steady_only, out, summary):
    refn = a.ref_nshell
    basis = "steady" if steady_only else "provisional"
    seeds_lab = "steady runs" if steady_only else "runs with a window"
    hdr = "| scene | nshell | " + seeds_lab + " | " + " | ".join(lab for _, _, lab in TESTED) + \
        " | verdict | speed-up (instructions) |"
    out += [hdr, "|" + "---|" * (len(TESTED) + 5)]
    for sc in scenes:
        ref = point(group(runs, sc, refn), steady_only)
        nss = sorted({int(r["nshell"]) for r in runs if r["scene"] == sc}, reverse=True)
        for ns in nss:
            c = point(group(runs, sc, ns), steady_only)
            row = {"basis": basis, "scene": sc, "nshell": ns, "vertices": 5 * ns * ns + 2, "seeds": c["all"],
                   "steady_seeds": c["k"]}
            cells, verdicts = [], []
            for m, _, _ in TESTED:
                rv, rse, rcv = ref[m]
                cv_, cse, ccv = c[m]
                row[m + "_mean"] = fnum(cv_)
                row[m + "_se"] = fnum(cse)
                row[m + "_seed_cv"] = fnum(ccv)
                row[m + "_k"] = c[m + "_k"]
                kk = f" ({c[m + '_k']}/{c['all']})" if steady_only else ""
                if ns == refn:
                    cells.append(f"{fnum(cv_)} (scatter {pct(ccv, False)}){kk}")
                    continue
                if c[m + "_k"] < MIN_SEEDS or ref[m + "_k"] < MIN_SEEDS:
                    verdicts.append("not judged")
                    row[m + "_verdict"] = "not judged"
                    cells.append(f"not judged ({c[m + '_k']}/{ref[m + '_k']} seeds, cand/REF)")
                    continue
                tol = max(a.tol, 2 * rcv) if math.isfinite(rcv) else float("nan")
                d = (cv_ - rv) / rv if rv else float("nan")
                s = math.hypot(cse, rse) / abs(rv) if rv else float("nan")
                if not (math.isfinite(d) and math.isfinite(s) and math.isfinite(tol)):
                    ver = "open"
                elif abs(d) + 2 * s <= tol:
                    ver = "pass"
                elif abs(d) - 2 * s > tol:
                    ver = "fail"
                else:
                    ver = "open"
                verdicts.append(ver)
                row[m + "_dev"] = fnum(d)
                row[m + "_dev_err"] = fnum(s)
                row[m + "_tol"] = fnum(tol)
                row[m + "_verdict"] = ver
                mark = {"pass": "✓", "fail": "✗", "open": "?"}[ver]
                cells.append(f"{pct(d)} ± {pct(s, False)} [{pct(tol, False)}] {mark}{kk}")
            sp = float("nan")
            if (sc, refn) in speed and (sc, ns) in speed:
                sp = speed[(sc, refn)] / speed[(sc, ns)]
            row["speedup_instructions"] = fnum(sp)
            nj = [m for (m, _, _), v in zip(TESTED, verdicts) if v == "not judged"]
            if ns == refn:
                verdict = "REF"
            elif "fail" in verdicts:
                verdict = "rejected"
            elif nj:
                verdict = "not judged: " + ", ".join(nj) + f" with < {MIN_SEEDS} steady seeds"
                judged = [m for (m, _, _), v in zip(TESTED, verdicts) if v != "not judged"]
                if judged:
                    # what the measures that can be judged say (none failed here)
                    state = "pass" if all(v in ("pass", "not judged") for v in verdicts) else "open"
                    verdict += "; the judged ones (" + ", ".join(judged) + f") {state}"
            elif all(v == "pass" for v in verdicts):
                verdict = "accepted"
            else:
                verdict = "open"
            if ns > refn and verdict != "REF":
                # a larger mesh than REF checks REF itself: does REF reproduce it?
                verdict = "larger than REF: " + {"accepted": "agrees", "rejected": "differs"}.get(verdict, verdict)
            if not steady_only and verdict != "REF":
                verdict = "provisional: " + verdict
            row["verdict"] = verdict
            summary.append(row)
            spc = f"{sp:.2f}" if math.isfinite(sp) else "–"
            out.append(f"| {sc} | {ns} | {c['k']}/{c['all']} | " + " | ".join(cells) +
                       f" | **{verdict}** | {spc} |")
    out.append("")


def matched(a, runs, scenes, out):
    """The tested measures averaged over one common range of sweeps (the last 100 000 sweeps that every
    run has recorded), per seed, then over seeds: a view that separates a size effect from a run that
    is simply further along in time. Not a verdict."""
    if not os.path.exists(a.series):
        return
    with open(a.series, newline="") as f:
        ser = list(csv.DictReader(f))
    last, first = {}, {}
    for r in ser:
        k = (r["scene"], int(r["nshell"]), int(r["seed"]))
        sw = int(float(r["sweeps"]))
        last[k] = max(last.get(k, sw), sw)
        first[k] = min(first.get(k, sw), sw)
    if not last:
        return
    w1 = min(last.values())
    w0 = max(max(first.values()), w1 - a.matched_sweeps)
    vals = {}
    for r in ser:
        sw = int(float(r["sweeps"]))
        if w0 <= sw <= w1:
            k = (r["scene"], int(r["nshell"]), int(r["seed"]))
            vals.setdefault(k, []).append(r)
    ms = [t for t in TESTED if t[0] in ("mean_cluster", "lbar_p", "l1_per_n")]
    out += [f"Matched sweeps, not a verdict: each run's measures averaged over the same sweeps "
            f"{w0}–{w1} (counted from the start, relaxation included), then over the seeds "
            f"(± seed standard error); deviation from REF in brackets:", "",
            "| scene | nshell | seeds | " + " | ".join(lab for _, _, lab in ms) + " |",
            "|" + "---|" * (len(ms) + 3)]
    for sc in scenes:
        nss = sorted({k[1] for k in vals if k[0] == sc}, reverse=True)
        pts = {}
        for ns in nss:
            per = [vals[k] for k in sorted(vals) if k[0] == sc and k[1] == ns]
            pt = {}
            for m, _, _ in ms:
                xs = [sum(float(r[m]) for r in rs) / len(rs) for rs in per]
                xs = [x for x in xs if math.isfinite(x)]
                mean = sum(xs) / len(xs) if xs else float("nan")
                se = math.sqrt(sum((x - mean) ** 2 for x in xs) / (len(xs) - 1) / len(xs)) \
                    if len(xs) > 1 else float("nan")
                pt[m] = (mean, se)
            pts[ns] = (len(per), pt)
        for ns in nss:
            k, pt = pts[ns]
            cells = []
            for m, _, _ in ms:
                mean, se = pt[m]
                c = f"{mean:.4g} ± {se:.2g}"
                if ns != a.ref_nshell and a.ref_nshell in pts:
                    rv = pts[a.ref_nshell][1][m][0]
                    c += f" ({pct((mean - rv) / rv)})"
                cells.append(c)
            out.append(f"| {sc} | {ns} | {k} | " + " | ".join(cells) + " |")
    out.append("")


def write_between_markers(path, marker, text):
    """Put text between the lines <!-- marker begin --> and <!-- marker end --> of path; the file is
    rewritten only if it changes."""
    with open(path) as f:
        doc = f.read()
    begin, end = f"<!-- {marker} begin -->", f"<!-- {marker} end -->"
    i, j = doc.find(begin), doc.find(end)
    if i < 0 or j < i:
        sys.exit(f"scenes_table: markers {begin} / {end} not found in {path}")
    new = doc[:i + len(begin)] + "\n" + text + doc[j:]
    if new != doc:
        with open(path, "w") as f:
            f.write(new)


def table(a):
    with open(a.runs, newline="") as f:
        runs = list(csv.DictReader(f))
    speed = {}
    if os.path.exists(a.speed):
        with open(a.speed, newline="") as f:
            for r in csv.DictReader(f):
                speed[(r["scene"], int(r["nshell"]))] = int(r["instructions"]) / int(r["sweeps"])
    scenes = sorted({r["scene"] for r in runs})
    refn = a.ref_nshell
    out = [f"Generated by scripts/scenes_table.py from validation/results/{os.path.basename(a.runs)} and "
           f"{os.path.basename(a.speed)}. REF: nshell {refn} (N = {5 * refn * refn + 2}), cotangent; candidates "
           f"the same scheme at smaller nshell; a larger nshell, judged by the same rule, checks REF "
           f"(\"agrees\" or \"differs\"). Base tolerance {100 * a.tol:.0f} %, widened to twice "
           f"REF's seed scatter where that is larger.", ""]
    # 1. every run
    out += ["Every run (status from `trisurf analyze`: steady = its detector found a steady window for "
            "⟨N⟩, λ₁², λ₂² and ℓ̄_p; sweeps counted after the discarded relaxation; window = first sweep "
            "of the ⟨N⟩ window):", "",
            "| scene | nshell | seed | relaxation | recorded sweeps | status | phase | ⟨N⟩ | largest share | "
            "ℓ̄_p | λ₁²/N | window from | CPU s |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(runs, key=lambda r: (r["scene"], -int(r["nshell"]), int(r["seed"]))):
        rec = "–"
        if r["sweeps"] != "nan":
            rec = str(int(float(r["sweeps"])) - int(r["relax_sweeps"]))

        def v(m, fmt):
            x = float(r[m + "_mean"])
            return "–" if not math.isfinite(x) else fmt.format(x, float(r[m + "_err"]))
        win = r["mean_cluster_start"]
        win = "–" if win in ("nan", "-1") else str(int(float(win)) - int(r["relax_sweeps"]))
        out.append(f"| {r['scene']} | {r['nshell']} | {r['seed']} | {r['relax_sweeps']} | {rec} | "
                   f"**{r['status']}**{' (extended)' if r.get('extended') == 'yes' else ''} | {r['phase'] or '–'} | {v('mean_cluster', '{:.3f} ± {:.3f}')} | "
                   f"{v('largest_share', '{:.3f} ± {:.3f}')} | {v('lbar_p', '{:.3f} ± {:.3f}')} | "
                   f"{v('l1_per_n', '{:.4f} ± {:.4f}')} | {win} | {r['cpu_s']} |")
    out.append("")
    # 2. candidates against REF: on the steady windows (the verdict), then on every run's window
    summary = []
    out += ["Each candidate against REF on the steady windows: per measure, the mean over the seeds "
            "whose detector called that measure steady (their number in parentheses); deviation "
            "(cand − REF)/REF ± its error from the seed scatter; the tolerance T of each measure in "
            f"brackets; ✓ pass, ✗ fail, ? open; a measure with fewer than {MIN_SEEDS} steady seeds of "
            "the candidate or of REF is not judged:", ""]
    compare(a, runs, scenes, speed, True, out, summary)
    out += ["Provisional, not a verdict: the same comparison on the detector's window of every run "
            "that has one, steady or not (an unsteady run's window may still hold a transient):", ""]
    compare(a, runs, scenes, speed, False, out, summary)
    matched(a, runs, scenes, out)
    if speed:
        out += ["Instructions per sweep (callgrind, the scene's tape from its start, the first "
                "sweeps with seed 1; validation/results/scenes_speed.csv):", "",
                "| scene | " + " | ".join(f"nshell {n}" for n in sorted({k[1] for k in speed})) + " |",
                "|---|" + "---|" * len({k[1] for k in speed})]
        for sc in sorted({k[0] for k in speed}):
            out.append(f"| {sc} | " + " | ".join(
                f"{speed[(sc, n)] / 1e6:.2f} M" if (sc, n) in speed else "–"
                for n in sorted({k[1] for k in speed})) + " |")
        out.append("")
    text = "\n".join(out)
    heads = ["basis", "scene", "nshell", "vertices", "seeds", "steady_seeds"]
    for m, _, _ in TESTED:
        heads += [m + s for s in ["_k", "_mean", "_se", "_seed_cv", "_dev", "_dev_err", "_tol", "_verdict"]]
    heads += ["verdict", "speedup_instructions"]
    with open(a.summary, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=heads, lineterminator="\n", restval="")
        w.writeheader()
        w.writerows(summary)
    write_between_markers(a.doc, a.marker, text)


def sokal_tau(x, c=5.0):
    """Integrated autocorrelation time of x in samples, Sokal's window m >= c tau (the estimator of
    src/core/timeseries.c, with the same constant c = TS_TAU_WINDOW_C); clipped below at 1. Returns
    (tau, converged)."""
    n = len(x)
    mean = sum(x) / n
    y = [v - mean for v in x]
    c0 = sum(v * v for v in y)
    if not c0 > 0:
        return 1.0, True
    tau = 1.0
    for m in range(1, max(n // 2, 1) + 1):
        tau += 2.0 * sum(y[i] * y[i + m] for i in range(n - m)) / c0
        if m >= c * tau:
            return max(tau, 1.0), True
    return max(tau, 1.0), False


def tau_table(a):
    """Per scene and nshell: each run's autocorrelation time over its whole recorded series (in
    sweeps; median and range over the seeds) and the ratio n/tau of its recorded length to it, for the
    four measures of the run criterion; and, from the runs file, which rule of the detector each
    unsteady measure failed. A diagnosis of why runs are (not) steady, not a verdict."""
    with open(a.series, newline="") as f:
        ser = list(csv.DictReader(f))
    per = {}
    for r in ser:
        per.setdefault((r["scene"], int(r["nshell"]), int(r["seed"])), []).append(r)
    ms = [t for t in TESTED if t[0] in ("mean_cluster", "lbar_p", "l1_per_n", "l2_per_n")]
    rules = {"late": "the detected start is in the last half", "few": "too few effective samples",
             "drift": "the two halves of the steady window differ", "short": "too few samples"}
    failed = {}
    if a.runs and os.path.exists(a.runs):
        with open(a.runs, newline="") as f:
            for r in csv.DictReader(f):
                k = (r["scene"], int(r["nshell"]))
                cnt = failed.setdefault(k, {x: 0 for x in rules})
                for part in (r.get("reason") or "").split(";"):
                    for key, txt in rules.items():
                        if txt in part:
                            cnt[key] += 1
    out = [f"Autocorrelation times over each run's whole recorded series ({a.label}; `scripts/scenes_table.py "
           "tau`, Sokal's window with c = 5 as in the detector): τ in sweeps, median over the seeds "
           "[smallest–largest]; n/τ = recorded sweeps / τ, smallest over the seeds; * = the window did not "
           "converge (τ is then a lower bound). Last column: the detector's rule failed by each unsteady "
           "measure of the run criterion, counted over the seeds (late = start in the last half after a "
           "significant transient, few = fewer than 10 effective samples, drift = the window's halves "
           "differ).", "",
           "| scene | nshell | seeds | " + " | ".join(f"τ {lab} (n/τ)" for _, _, lab in ms) + " | rules failed |",
           "|" + "---|" * (len(ms) + 4)]
    for sc, ns in sorted({(k[0], k[1]) for k in per}, key=lambda k: (k[0], -k[1])):
        keys = sorted(k for k in per if k[0] == sc and k[1] == ns)
        cells = []
        for m, _, _ in ms:
            taus, ratios, conv = [], [], True
            for k in keys:
                rs = per[k]
                sw = [int(float(r["sweeps"])) for r in rs]
                dt = (sw[-1] - sw[0]) / (len(sw) - 1) if len(sw) > 1 else float("nan")
                x = [float(r[m]) for r in rs]
                # the tail after the last undefined sample, as the detector does
                i = len(x)
                while i > 0 and math.isfinite(x[i - 1]):
                    i -= 1
                x = x[i:]
                if len(x) < 8:
                    continue
                t, ok = sokal_tau(x)
                conv = conv and ok
                taus.append(t * dt)
                ratios.append(len(x) / t)
            if not taus:
                cells.append("–")
                continue
            taus.sort()
            med = taus[len(taus) // 2] if len(taus) % 2 else 0.5 * (taus[len(taus) // 2 - 1] + taus[len(taus) // 2])
            cells.append(f"{med:.3g} [{taus[0]:.2g}–{taus[-1]:.2g}]{'' if conv else '*'} ({min(ratios):.0f})")
        fc = failed.get((sc, ns))
        fs = ", ".join(f"{key} {v}" for key, v in fc.items() if v) if fc else "–"
        out.append(f"| {sc} | {ns} | {len(keys)} | " + " | ".join(cells) + f" | {fs or 'none'} |")
    out.append("")
    text = "\n".join(out)
    if not a.doc:
        print(text)
        return
    write_between_markers(a.doc, a.marker, text)


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("collect")
    c.add_argument("--jobs", required=True)
    c.add_argument("--work", required=True)
    c.add_argument("--mcsweeps", type=int, required=True)
    c.add_argument("--runs", required=True)
    c.add_argument("--series", required=True)
    t = sub.add_parser("table")
    t.add_argument("--runs", default=os.path.join(ROOT, "validation/results/scenes_runs.csv"))
    t.add_argument("--speed", default=os.path.join(ROOT, "validation/results/scenes_speed.csv"))
    t.add_argument("--summary", default=os.path.join(ROOT, "validation/results/scenes_summary.csv"))
    t.add_argument("--doc", default=os.path.join(ROOT, "docs/scenes.md"))
    t.add_argument("--series", default=os.path.join(ROOT, "validation/results/scenes_series.csv"))
    t.add_argument("--matched-sweeps", type=int, default=100000)
    t.add_argument("--tol", type=float, default=0.10)
    t.add_argument("--ref-nshell", type=int, default=10)
    t.add_argument("--marker", default="scenes-table")
    u = sub.add_parser("tau")
    u.add_argument("--series", required=True)
    u.add_argument("--runs", default="")
    u.add_argument("--label", default="")
    u.add_argument("--doc", default="")
    u.add_argument("--marker", default="scenes-tau")
    a = ap.parse_args()
    {"collect": collect, "table": table, "tau": tau_table}[a.cmd](a)


if __name__ == "__main__":
    main()
