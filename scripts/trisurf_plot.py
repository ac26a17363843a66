#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""PNGs of a trisurf run, for `trisurf plot` and `trisurf analyze --plot` (docs/analysis.md).

The numbers come from the C program (statistics.csv, and analysis.csv, clusters.csv, summary.csv written
by `trisurf analyze`); this script only draws them. Debian's python3-matplotlib is all it needs.

  trisurf_plot.py --dir DIR [--out OUTDIR] [--statistics FILE]

Writes into OUTDIR (default DIR): energy.png, acceptance.png, shape.png, clusters.png, segregation.png,
final_shape.png. Every file is written (a panel without data says so), first under a temporary name.
Exit codes: 0 done, 1 a file cannot be read or written, 3 the data cannot be plotted, 4 matplotlib
is missing.
"""
import argparse
import base64
import csv
import math
import os
import struct
import sys
import xml.etree.ElementTree as ET
import zlib

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.stderr.write(
        "trisurf plot: error: python3 cannot import matplotlib: install it "
        "(Debian/Ubuntu: sudo apt-get install python3-matplotlib)\n"
    )
    sys.exit(4)


class DataError(Exception):
    pass


def num(s):
    try:
        return float(s)
    except ValueError:
        return math.nan


def read_csv(path):
    """Rows of a CSV file as dicts; None if the file does not exist."""
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def column(rows, name):
    return [num(r.get(name, "nan")) for r in rows]


def save(fig, outdir, name):
    path = os.path.join(outdir, name)
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


def no_data(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, fontsize=11, color="0.3")
    ax.set_xticks([])
    ax.set_yticks([])


def sweeps_of_statistics(stats, analysis):
    """x axis of statistics.csv: the sweeps of the snapshot with the same iteration (analysis.csv), else
    the iteration (OuterLoop)."""
    by_it = {}
    for r in analysis or []:
        it, sw = num(r["iteration"]), num(r["sweeps"])
        if it >= 0 and sw >= 0:
            by_it[int(it)] = sw
    xs, label = [], "sweeps"
    for r in stats:
        it = int(num(r["OuterLoop"]))
        if it in by_it:
            xs.append(by_it[it])
        else:
            xs = [num(r["OuterLoop"]) for r in stats]
            label = "iteration"
            break
    return xs, label


def plot_energy(stats, analysis, outdir):
    fig, ax = plt.subplots(figsize=(8, 5))
    if not stats:
        no_data(ax, "no statistics.csv")
    else:
        xs, label = sweeps_of_statistics(stats, analysis)
        terms = [c for c in stats[0].keys() if c and c.startswith("E_") or c == "W_active"]
        for c in terms:
            ys = column(stats, c)
            if all(y == 0 or math.isnan(y) for y in ys):
                continue
            ax.plot(xs, ys, label=c, lw=1.2)
        ax.set_xlabel(label)
        ax.set_ylabel("energy (kT)")
        ax.set_title("energy terms")
        ax.legend(fontsize=8)
    save(fig, outdir, "energy.png")


def plot_acceptance(stats, analysis, outdir):
    fig, ax = plt.subplots(figsize=(8, 4))
    if not stats:
        no_data(ax, "no statistics.csv")
    else:
        xs, label = sweeps_of_statistics(stats, analysis)
        ax.plot(xs, column(stats, "VertexMoveSucessRate"), label="vertex moves")
        ax.plot(xs, column(stats, "BondFlipSuccessRate"), label="bond flips")
        ax.set_xlabel(label)
        ax.set_ylabel("acceptance rate")
        ax.set_ylim(bottom=0)
        ax.set_title("acceptance")
        ax.legend(fontsize=8)
    save(fig, outdir, "acceptance.png")


def steady_band(ax, summary, name, color):
    """The detected start of the steady state and mean +- standard error over the window."""
    if not summary:
        return
    start = num(summary.get(name + "_start", "nan"))
    mean = num(summary.get(name + "_mean", "nan"))
    err = num(summary.get(name + "_err", "nan"))
    if start >= 0:
        ax.axvline(start, color=color, ls="--", lw=1)
    if start >= 0 and not math.isnan(mean):
        lo, hi = ax.get_xlim()
        ax.hlines(mean, start, hi, color=color, lw=0.8, alpha=0.7)
        if not math.isnan(err):
            ax.fill_between([start, hi], mean - err, mean + err, color=color, alpha=0.15)
        ax.set_xlim(lo, hi)


def plot_shape(analysis, summary, outdir):
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    if not analysis:
        no_data(a1, "no analysis.csv (run trisurf analyze)")
        no_data(a2, "")
    else:
        xs = column(analysis, "sweeps")
        colors = {"lambda1": "C0", "lambda2": "C1", "lambda3": "C2"}
        for name, c in colors.items():
            a1.plot(xs, column(analysis, name), color=c, label=name.replace("lambda", "λ") + "²", marker=".")
        for name, c in colors.items():
            steady_band(a1, summary, name, c)
        a1.set_ylabel("gyration eigenvalue λ²")
        a1.legend(fontsize=8)
        a2.plot(xs, column(analysis, "cmc_mean_cluster_size"), color="C3", marker=".", label="⟨N⟩")
        steady_band(a2, summary, "cmc_mean_cluster_size", "C3")
        a2.set_ylabel("mean cluster size ⟨N⟩")
        a2.set_xlabel("sweeps")
        a2.legend(fontsize=8)
        if summary:
            steady = summary.get("steady") == "1"
            a1.set_title(
                "phase: %s (%s); dashed: detected start of the steady state"
                % (summary.get("phase", "?"), "steady" if steady else "no steady state")
            )
    save(fig, outdir, "shape.png")


def plot_clusters(clusters, outdir):
    fig, ax = plt.subplots(figsize=(8, 5))
    rows = [r for r in (clusters or []) if num(r["size"]) > 1]
    if not rows:
        no_data(ax, "no clusters larger than one CMC" if clusters is not None else "no clusters.csv")
    else:
        xs = column(rows, "sweeps")
        fs = column(rows, "force_norm")
        sz = column(rows, "size")
        big = max(sz)
        sc = ax.scatter(xs, fs, s=[8 + 200 * s / big for s in sz], c=sz, cmap="viridis", alpha=0.7)
        fig.colorbar(sc, ax=ax, label="cluster size (CMC)")
        ax.set_xlabel("sweeps")
        ax.set_ylabel("total active force |Σ f e| of the cluster")
        ax.set_title("clusters against time (point size: cluster size)")
    save(fig, outdir, "clusters.png")


def plot_segregation(analysis, clusters, outdir):
    fig, ax = plt.subplots(figsize=(8, 5))
    have = False
    if analysis:
        xs = column(analysis, "sweeps")
        names = [c for c in analysis[0].keys() if c == "S" or c.startswith("S_")]
        for c in names:
            ys = column(analysis, c)
            if all(math.isnan(y) for y in ys):
                continue
            ax.plot(xs, ys, lw=2 if c == "S" else 1, label=c + (" (all CMC)" if c == "S" else ""))
            have = True
    rows = [r for r in (clusters or []) if not math.isnan(num(r["S"])) and num(r["size"]) > 1]
    if rows:
        sz = column(rows, "size")
        big = max(sz)
        ax.scatter(column(rows, "sweeps"), column(rows, "S"), s=[4 + 80 * s / big for s in sz], color="0.5",
                   alpha=0.4, label="per cluster (size)")
        have = True
    if have:
        ax.set_xlabel("sweeps")
        ax.set_ylabel("segregation S = 2 P(same) − 1")
        ax.set_ylim(-1.05, 1.05)
        ax.set_title("segregation")
        ax.legend(fontsize=8)
    else:
        no_data(ax, "no CMC-CMC bonds: segregation undefined")
    save(fig, outdir, "segregation.png")


# --- the last snapshot's vertices, from its VTU (ours: zlib-compressed base64; the field's: ASCII) ---

FORMATS = {"Float64": "d", "Float32": "f", "Int64": "q", "Int32": "i", "Int8": "b", "UInt8": "B",
           "UInt32": "I", "UInt64": "Q", "Int16": "h", "UInt16": "H"}


def decode_array(el, header_type, compressed):
    fmt = FORMATS.get(el.get("type"))
    if fmt is None:
        raise DataError("unsupported type %s" % el.get("type"))
    text = "".join((el.text or "").split())
    if el.get("format", "ascii") == "ascii":
        return [float(t) for t in (el.text or "").split()]
    hfmt = "Q" if header_type == "UInt64" else "I"
    hsize = struct.calcsize(hfmt)
    if compressed:
        first = base64.b64decode(text[: 4 * math.ceil(3 * hsize / 3)])
        nblocks = struct.unpack("<" + hfmt, first[:hsize])[0]
        hbytes = hsize * (3 + nblocks)
        hlen = 4 * math.ceil(hbytes / 3)
        head = struct.unpack("<%d%s" % (3 + nblocks, hfmt), base64.b64decode(text[:hlen])[:hbytes])
        data = base64.b64decode(text[hlen:])
        raw, pos = b"", 0
        for b in range(nblocks):
            size = head[3 + b]
            raw += zlib.decompress(data[pos : pos + size])
            pos += size
    else:
        blob = base64.b64decode(text)
        n = struct.unpack("<" + hfmt, blob[:hsize])[0]
        raw = blob[hsize : hsize + n]
    count = len(raw) // struct.calcsize(fmt)
    return list(struct.unpack("<%d%s" % (count, fmt), raw[: count * struct.calcsize(fmt)]))


def read_vertices(path):
    root = ET.parse(path).getroot()
    header_type = root.get("header_type", "UInt32")
    compressed = root.get("compressor") is not None
    points = root.find(".//Points/DataArray")
    if points is None:
        raise DataError("no Points")
    xyz = decode_array(points, header_type, compressed)
    arrays = {a.get("Name"): a for a in root.iter("DataArray")}
    if "species" in arrays:
        kind = [int(k) for k in decode_array(arrays["species"], header_type, compressed)]
        label = "species"
    elif "type" in arrays:
        kind = [0 if int(t) == 4 else 1 for t in decode_array(arrays["type"], header_type, compressed)]
        label = "CMC (type != 4)"
    else:
        kind = [0] * (len(xyz) // 3)
        label = ""
    n = min(len(xyz) // 3, len(kind))
    return [xyz[3 * i : 3 * i + 3] for i in range(n)], kind[:n], label


def plot_final_shape(analysis, dirs, outdir):
    fig = plt.figure(figsize=(7, 7))
    ax = fig.add_subplot(111, projection="3d")
    path = analysis[-1]["snapshot"] if analysis else None
    if path and not os.path.exists(path):
        # analysis.csv names the snapshot as analyze was given it (relative to where it ran)
        for d in dirs:
            if d and os.path.exists(os.path.join(d, os.path.basename(path))):
                path = os.path.join(d, os.path.basename(path))
                break
    try:
        if not path:
            raise DataError("no analysis.csv")
        pts, kind, label = read_vertices(path)
        cmap = plt.get_cmap("tab10")
        for k in sorted(set(kind)):
            sel = [p for p, q in zip(pts, kind) if q == k]
            ax.scatter([p[0] for p in sel], [p[1] for p in sel], [p[2] for p in sel], s=4 if k == 0 else 10,
                       color="0.75" if k == 0 else cmap(k % 10), label=("bare" if k == 0 else "%s %d" % (label, k)),
                       depthshade=True)
        lim = max(max(abs(c) for c in p) for p in pts)
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        ax.set_zlim(-lim, lim)
        ax.set_title("last snapshot: %s" % os.path.basename(path))
        ax.legend(fontsize=8)
    except (OSError, ET.ParseError, DataError, ValueError, struct.error, zlib.error) as e:
        ax.text2D(0.5, 0.5, "cannot draw the last snapshot: %s" % e, ha="center", transform=ax.transAxes)
    save(fig, outdir, "final_shape.png")


def main():
    ap = argparse.ArgumentParser(description="PNGs of a trisurf run (docs/analysis.md)")
    ap.add_argument("--dir", required=True, help="folder with analysis.csv, clusters.csv, summary.csv")
    ap.add_argument("--out", help="folder for the PNGs (default: --dir)")
    ap.add_argument("--statistics", help="statistics.csv (default: DIR/statistics.csv)")
    a = ap.parse_args()
    out = a.out or a.dir
    try:
        analysis = read_csv(os.path.join(a.dir, "analysis.csv"))
        clusters = read_csv(os.path.join(a.dir, "clusters.csv"))
        summary_rows = read_csv(os.path.join(a.dir, "summary.csv"))
        stats = read_csv(a.statistics or os.path.join(a.dir, "statistics.csv"))
    except OSError as e:
        sys.stderr.write("trisurf plot: error: %s\n" % e)
        return 1
    except csv.Error as e:
        sys.stderr.write("trisurf plot: error: %s\n" % e)
        return 3
    if analysis is None:
        sys.stderr.write("trisurf plot: error: %s has no analysis.csv: run trisurf analyze first\n" % a.dir)
        return 3
    summary = summary_rows[0] if summary_rows else None
    try:
        os.makedirs(out, exist_ok=True)
        plot_energy(stats, analysis, out)
        plot_acceptance(stats, analysis, out)
        plot_shape(analysis, summary, out)
        plot_clusters(clusters, out)
        plot_segregation(analysis, clusters, out)
        plot_final_shape(analysis, [a.dir, os.path.dirname(a.statistics or "")], out)
    except OSError as e:
        sys.stderr.write("trisurf plot: error: %s\n" % e)
        return 1
    except (KeyError, ValueError) as e:
        sys.stderr.write("trisurf plot: error: unexpected data: %s\n" % e)
        return 3
    print("trisurf plot: energy.png, acceptance.png, shape.png, clusters.png, segregation.png, final_shape.png "
          "written in %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
