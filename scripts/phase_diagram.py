#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Phase diagram of a sweep over two of its keys, from the collected.csv of `trisurf collect`.

One marker per point of the sweep, its shape by the phase label (replicas that disagree show their
labels joined by '|', a shape of its own), its colour by a chosen measure (the mean over the
replicas of MEASURE_mean). Points whose replicas are not all done are grey crosses ("unfinished");
points with a replica that did not reach a steady state are hollow ("unsteady"). In the style of
Fig. 2 of the paper (the f-w plane). docs/cluster.md.

  python3 scripts/phase_diagram.py SWEEP/collected.csv --x F --y w --color lp -o phase.png
  --fix KEY=VALUE  keep only the rows with KEY = VALUE (a slice of a sweep over more keys)
  --list           print one line per point: x y phase class value (class: steady, unsteady, unfinished)
"""
import argparse
import csv
import sys

MARKERS = {"gas": "o", "buds": "^", "budded": "^", "pearling": "s", "flat": "D", "pancake": "D",
           "elongated": "v", "tubes": ">", "mixed": "P", "unsteady": "h"}
SPARE = ["<", "p", "*", "H", "d", "8", "X"]


def number(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("table", help="collected.csv written by trisurf collect")
    ap.add_argument("--x", required=True, help="swept key on the horizontal axis")
    ap.add_argument("--y", required=True, help="swept key on the vertical axis")
    ap.add_argument("--color", help="measure for the colour (its MEASURE_mean column)")
    ap.add_argument("--fix", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("-o", "--output", default="phase_diagram.png")
    ap.add_argument("--title")
    ap.add_argument("--list", action="store_true", help="print the points and their classes")
    a = ap.parse_args()

    with open(a.table, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit("%s: no points" % a.table)
    cols = rows[0].keys()
    for k in (a.x, a.y):
        if k not in cols:
            sys.exit("%s: no column '%s' (the columns: %s)" % (a.table, k, ", ".join(cols)))
    ccol = None
    if a.color:
        ccol = a.color if a.color.endswith("_mean") else a.color + "_mean"
        if ccol not in cols:
            measures = [c[:-5] for c in cols if c.endswith("_mean")]
            sys.exit("%s: no measure '%s' (the measures: %s)" % (a.table, a.color, ", ".join(measures) or "none"))
    for fx in a.fix:
        k, _, v = fx.partition("=")
        if k not in cols:
            sys.exit("--fix %s: no column '%s'" % (fx, k))
        rows = [r for r in rows if r[k] == v]
    seen = {}
    for r in rows:
        key = (r[a.x], r[a.y])
        if key in seen:
            sys.exit("two points at %s = %s, %s = %s: the sweep has more keys; choose a slice with --fix KEY=VALUE"
                     % (a.x, key[0], a.y, key[1]))
        seen[key] = r

    points = []
    for r in rows:
        n, done, steady = int(r["n"]), int(r["n_done"]), int(r["n_steady"])
        cls = "unfinished" if done < n else "unsteady" if steady < done else "steady"
        value = number(r[ccol]) if ccol and cls != "unfinished" else None
        phase = r["phase"] if cls != "unfinished" and r["phase"] else "-"
        points.append((r[a.x], r[a.y], phase, cls, value))
    if a.list:
        for x, y, phase, cls, value in points:
            print(x, y, phase, cls, "-" if value is None else "%g" % value)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    def axis(vals):
        nums = [number(v) for v in vals]
        if all(v is not None for v in nums):
            return {v: number(v) for v in vals}, None
        order = sorted(set(vals), key=vals.index)
        return {v: i for i, v in enumerate(order)}, order

    xpos, xcat = axis([p[0] for p in points])
    ypos, ycat = axis([p[1] for p in points])
    values = [p[4] for p in points if p[4] is not None]
    vmin, vmax = (min(values), max(values)) if values else (0.0, 1.0)
    if vmin == vmax:
        vmin, vmax = vmin - 0.5, vmax + 0.5
    cmap = plt.get_cmap("viridis")
    norm = matplotlib.colors.Normalize(vmin, vmax)
    spare = iter(SPARE)
    marker = dict(MARKERS)

    fig, ax = plt.subplots(figsize=(6.4, 5.0))
    used = []
    for x, y, phase, cls, value in points:
        px, py = xpos[x], ypos[y]
        if cls == "unfinished":
            ax.plot(px, py, "x", color="0.6", ms=9, mew=1.5)
            continue
        if phase not in marker:
            marker[phase] = next(spare, "o")
        if phase not in used:
            used.append(phase)
        c = cmap(norm(value)) if value is not None else "0.3"
        face = "none" if cls == "unsteady" else c
        ax.plot(px, py, marker[phase], ms=11, mfc=face, mec=c if cls == "unsteady" else "k", mew=1.5 if cls == "unsteady" else 0.6)
    handles = [Line2D([], [], ls="", marker=marker[p], mfc="0.75", mec="k", ms=9, label=p) for p in used]
    if any(p[3] == "unsteady" for p in points):
        handles.append(Line2D([], [], ls="", marker="o", mfc="none", mec="0.3", mew=1.5, ms=9, label="unsteady (hollow)"))
    if any(p[3] == "unfinished" for p in points):
        handles.append(Line2D([], [], ls="", marker="x", color="0.6", mew=1.5, ms=9, label="unfinished"))
    if handles:
        ax.legend(handles=handles, loc="best", fontsize=8, framealpha=0.85)
    if ccol and values:
        sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
        fig.colorbar(sm, ax=ax, label=a.color)
    if xcat:
        ax.set_xticks(range(len(xcat)), xcat)
    if ycat:
        ax.set_yticks(range(len(ycat)), ycat)
    ax.set_xlabel(a.x)
    ax.set_ylabel(a.y)
    ax.margins(0.12)
    ax.set_title(a.title or "phase diagram (%d points)" % len(points))
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)


if __name__ == "__main__":
    main()
