#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Charts of docs/accuracy.md from the CSV files that validation/ts_validate writes.

Reads validation/results/*.csv and writes docs/figures/*.png:

  accuracy_energy_vs_cpu.png  sphere bending-energy error and recovered kappa against CPU time per
                              sweep: one curve per scheme (and mesh kind, or input kappa) over nshell
  accuracy_convergence.png    sphere and torus errors against the number of vertices
  kappa_spectrum.png          the measured fluctuation spectrum against Milner-Safran
  failure_map.png             only if validation/results/failure_map.csv exists (format: see
                              validation/README.md)

Every scheme found in the CSV files is drawn; nothing here lists schemes. Python 3 with matplotlib
(Debian python3-matplotlib), Agg backend, no other dependency.

usage: scripts/plot_accuracy.py [--results DIR] [--figures DIR]
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESH_STYLE = {"regular": ("-", "o"), "thermal": ("--", "s"), "random": (":", "^")}


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(row, key):
    try:
        return float(row[key])
    except (KeyError, TypeError, ValueError):
        return math.nan


def scheme_colours(*tables):
    names = []
    for t in tables:
        for r in t:
            s = r.get("scheme")
            if s and s not in names:
                names.append(s)
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    return {s: cycle[i % len(cycle)] for i, s in enumerate(names)}


def finite_pos(x):
    return x == x and x > 0 and math.isfinite(x)


def cpu_spread(row, lo_key, hi_key):
    """(x, lower, upper) of a timing: x the row's point (median if given), lower/upper the distances to
    the fastest and slowest repeat; (x, 0, 0) when the CSV holds no repeats."""
    lo, hi = num(row, lo_key), num(row, hi_key)
    x = num(row, "cpu_median") if finite_pos(num(row, "cpu_median")) else num(row, "cpu_s_per_sweep")
    if not (finite_pos(lo) and finite_pos(hi)):
        return x, 0.0, 0.0
    return x, max(0.0, x - lo), max(0.0, hi - x)


def kappa_seed_means(seeds):
    """per (scheme, nshell, kappa): mean ratio, error of the mean (sd / sqrt(n)), n, mean CPU per sweep and
    the fastest and slowest block over the runs"""
    out = {}
    for key in sorted({(r["scheme"], int(num(r, "nshell")), num(r, "kappa_true")) for r in seeds}):
        rows = [r for r in seeds if (r["scheme"], int(num(r, "nshell")), num(r, "kappa_true")) == key]
        ys = [num(r, "ratio") for r in rows]
        n = len(ys)
        m = sum(ys) / n
        sd = math.sqrt(sum((y - m) ** 2 for y in ys) / (n - 1)) if n > 1 else math.nan
        cpu = sum(num(r, "cpu_s_per_sweep") for r in rows) / n
        lo = min(num(r, "cpu_block_min") for r in rows)
        hi = max(num(r, "cpu_block_max") for r in rows)
        out[key] = (m, sd / math.sqrt(n), n, cpu, lo, hi, [int(num(r, "seed")) for r in rows])
    return out


def plot_energy_vs_cpu(sphere, kappa, seeds, colours, out):
    fig, axes = plt.subplots(1, 2, figsize=(12.5, 5.6))
    ax = axes[0]
    nrounds = sorted({int(num(r, "cpu_rounds")) for r in sphere if finite_pos(num(r, "cpu_rounds"))})
    for s, col in colours.items():
        for mesh, (ls, mk) in MESH_STYLE.items():
            rows = sorted((r for r in sphere if r["scheme"] == s and r["mesh"] == mesh), key=lambda r: num(r, "nshell"))
            pts = [(*cpu_spread(r, "cpu_s_per_sweep", "cpu_max"), abs(num(r, "energy_err")), int(num(r, "nshell")),
                    num(r, "energy_err") > 0) for r in rows]
            pts = [p for p in pts if finite_pos(p[0]) and finite_pos(p[3])]
            if not pts:
                continue
            # the line joins |error|; the marker says the sign (filled: E above 8 pi kappa, open: below),
            # so a curve dipping towards zero is seen as a change of sign, not as an accurate point; the
            # horizontal bar spans the fastest to the slowest timing round (the point: the median)
            ax.plot([p[0] for p in pts], [p[3] for p in pts], ls=ls, color=col, label=f"{s}, {mesh} mesh")
            for x, elo, ehi, y, n, pos in pts:
                ax.errorbar([x], [y], xerr=[[elo], [ehi]], marker=mk, ms=5, color=col, mfc=col if pos else "white",
                            ls="none", capsize=2, elinewidth=0.8)
            if mesh == "regular":
                for x, _, _, y, n, _ in pts:
                    ax.annotate(str(n), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7, color=col)
    # what kappa's softening means on this axis: an energy built on kappa (E_bend is linear in kappa) is
    # off by 1 - kappa_fit/kappa, whatever the scheme's geometric error
    soft = [1 - m for (m, *_rest) in kappa_seed_means(seeds).values()] or \
           [1 - num(r, "ratio") for r in kappa if int(num(r, "nshell")) == 10]
    soft = [x for x in soft if finite_pos(x)]
    if soft:
        lo, hi = min(soft), max(soft)
        ax.axhspan(lo, hi if hi > lo else lo * 1.02, color="tab:red", alpha=0.25, lw=0,
                   label=f"kappa's softening at nshell 10: {100 * lo:.0f}-{100 * hi:.0f} %")
        ax.text(0.98, math.sqrt(lo * hi), "kappa softening (the model's): the error of any\nphysics built on kappa",
                transform=ax.get_yaxis_transform(), ha="right", va="center", fontsize=7, color="tab:red")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("CPU time per sweep [s] (passive vesicle, kappa = 20)")
    ax.set_ylabel("|E_bend / 8 pi kappa - 1| (filled: E > 8 pi kappa, open: <)")
    rounds = f"{nrounds[0]} timing rounds in alternation" if len(nrounds) == 1 else "one timing per point"
    ax.set_title(f"Sphere bending energy (labels: nshell; bars: {rounds})", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    if ax.lines:
        ax.legend(fontsize=7, loc="lower left")

    ax = axes[1]
    drawn = False
    # colour: scheme; marker: kappa (the same for every scheme); one curve over nshell per pair
    kmarker = dict(zip(sorted({num(r, "kappa_true") for r in kappa}), "oDsv^<>p"))
    for s, col in colours.items():
        for kt in sorted({num(r, "kappa_true") for r in kappa if r["scheme"] == s}):
            mk = kmarker.get(kt, "x")
            rows = sorted((r for r in kappa if r["scheme"] == s and num(r, "kappa_true") == kt),
                          key=lambda r: num(r, "nshell"))
            xs = [num(r, "cpu_s_per_sweep") for r in rows]
            ys = [num(r, "ratio") for r in rows]
            es = [num(r, "ratio_err") for r in rows]
            if not rows:
                continue
            # horizontal bar: the fastest and slowest of the run's blocks of sweeps
            xe = [[max(0.0, x - num(r, "cpu_block_min")) if finite_pos(num(r, "cpu_block_min")) else 0.0
                   for r, x in zip(rows, xs)],
                  [max(0.0, num(r, "cpu_block_max") - x) if finite_pos(num(r, "cpu_block_max")) else 0.0
                   for r, x in zip(rows, xs)]]
            ax.errorbar(xs, ys, yerr=es, xerr=xe, color=col, marker=mk, ls="-", capsize=3,
                        label=f"{s}, kappa = {kt:g} (seed 1, block errors)")
            for r, x, y in zip(rows, xs, ys):
                ax.annotate(str(int(num(r, "nshell"))), (x, y), textcoords="offset points", xytext=(5, 4),
                            fontsize=7, color=col)
            drawn = True
    # the mean over independent seeds (error of the mean from their scatter)
    for (s, ns, kt), (m, em, n, cpu, lo, hi, sds) in kappa_seed_means(seeds).items():
        col = colours.get(s, "k")
        ax.errorbar([cpu], [m], yerr=[em], xerr=[[max(0.0, cpu - lo)], [max(0.0, hi - cpu)]], color=col,
                    marker="*", ms=13, mec="k", ls="none", capsize=4, zorder=5,
                    label=f"{s}, kappa = {kt:g}, nshell {ns}: mean of {n} seeds ({min(sds)}-{max(sds)})")
        drawn = True
    ax.axhline(1.0, color="k", lw=0.8)
    # the independent anchor (docs/accuracy.md): the field's simulator, same protocol, nshell 10
    ax.axhspan(0.780 - 0.017, 0.780 + 0.017, color="0.6", alpha=0.35, lw=0,
               label="field's simulator, kappa = 20: 0.780 +- 0.017")
    ax.axhspan(0.737 - 0.013, 0.737 + 0.013, color="0.8", alpha=0.5, lw=0,
               label="field's simulator, kappa = 10: 0.737 +- 0.013")
    means = kappa_seed_means(seeds)
    if means:
        txt = "\n".join(f"kappa = {k:g}: {m:.3f} +- {em:.3f}" for (_, _, k), (m, em, *_r) in means.items())
        ax.text(0.98, 0.66, f"seed means (cotangent, nshell 10):\n{txt}\n"
                f"physics built on kappa carries this\n{100 * (1 - max(v[0] for v in means.values())):.0f}-"
                f"{100 * (1 - min(v[0] for v in means.values())):.0f} % softening (the model's,\nshared with the "
                "field's simulator)", transform=ax.transAxes, va="top", ha="right", fontsize=7.5)
    ax.set_xscale("log")
    ax.set_xlabel("CPU time per sweep [s]")
    ax.set_ylabel("kappa_fit / kappa (Milner-Safran fit)")
    ax.set_title("Recovered bending modulus (marker: kappa, labels: nshell)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    if drawn:
        ax.legend(fontsize=7, loc="upper left")
    else:
        ax.text(0.5, 0.5, "no kappa measurement in validation/results/kappa.csv", ha="center",
                transform=ax.transAxes)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_convergence(sphere, cyl, colours, out):
    # colour: scheme (one legend for the figure); marker and line: quantity (one legend per panel), so
    # the legends stay short however many schemes there are
    from matplotlib.lines import Line2D
    fig, axes = plt.subplots(1, 3, figsize=(15, 5.2))
    quantities = [("area_err", "area"), ("volume_err", "volume"), ("energy_err", "E (c0 = 0)"),
                  ("energy_c0_err", "E (c0 = 1/R)"), ("h_rms_err", "rms |HR - 1|")]
    torus = [("energy_err", "E vs torus"), ("energy_cyl_err", "E vs pi kappa L / r"),
             ("energy_c0_err", "E (c0 = 1/2r)"), ("h_max_err", "max |H/H0 - 1|"), ("area_err", "area")]
    drawn = set()

    def draw(ax, rows_of, qs, dashed):
        used = []
        for s, col in colours.items():
            rows = rows_of(s)
            for (key, lab), mk in zip(qs, "os^Dv"):
                pts = [(num(r, "nv"), abs(num(r, key))) for r in rows]
                pts = [p for p in pts if finite_pos(p[1])]
                if pts:
                    ax.plot(*zip(*pts), marker=mk, color=col, ms=4, ls="--" if dashed(key) else "-")
                    drawn.add(s)
                    if (key, lab, mk) not in used:
                        used.append((key, lab, mk))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("vertices N")
        ax.set_ylabel("relative error")
        ax.grid(True, which="both", alpha=0.3)
        if used:
            ax.legend(handles=[Line2D([], [], color="k", marker=mk, ms=4, ls="--" if dashed(key) else "-", label=lab)
                               for key, lab, mk in used], fontsize=7, loc="lower left")

    for ax, mesh in zip(axes[:2], ("regular", "thermal")):
        draw(ax, lambda s, m=mesh: sorted((r for r in sphere if r["scheme"] == s and r["mesh"] == m),
                                          key=lambda r: num(r, "nv")),
             quantities, lambda key: not key.startswith("energy"))
        ax.set_title(f"Sphere, {mesh} mesh")
    draw(axes[2], lambda s: sorted((r for r in cyl if r["scheme"] == s), key=lambda r: num(r, "nv")), torus,
         lambda key: False)
    axes[2].set_title("Torus R/r = 10 (periodic cylinder)")
    fig.legend(handles=[Line2D([], [], color=col, lw=2, label=s) for s, col in colours.items() if s in drawn],
               loc="upper center", ncol=max(1, len(drawn)), fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    fig.savefig(out, dpi=110)
    plt.close(fig)


# the field's simulator, per mode (docs/accuracy.md, "kappa against an independent anchor"): kappa = 20,
# nshell 10, l = 5, 6, 7
FIELD_KAPPA_L = {(20.0, 10): {5: 0.82, 6: 0.79, 7: 0.76}}


def seed_mode_means(seeds_spec):
    """per (scheme, nshell, kappa): {l: (mean kappa_l / kappa over the seeds, sd)}"""
    acc = {}
    for r in seeds_spec:
        l = int(r["l"])
        if l < 2 or not num(r, "P") > 0:
            continue
        k = num(r, "kappa_true")
        key = (r["scheme"], int(r["nshell"]), k)
        acc.setdefault(key, {}).setdefault(l, []).append(1.0 / (num(r, "P") * k * (l - 1) * l * (l + 1) * (l + 2)))
    out = {}
    for key, per in acc.items():
        out[key] = {}
        for l, ys in per.items():
            m = sum(ys) / len(ys)
            sd = math.sqrt(sum((y - m) ** 2 for y in ys) / (len(ys) - 1)) if len(ys) > 1 else 0.0
            out[key][l] = (m, sd, len(ys))
    return out


def plot_spectrum(spec, seeds_spec, colours, out):
    """kappa_l / kappa = 1 / (<u_l^2> kappa (l-1) l (l+1) (l+2)) per mode (sigmabar = 0 reading), against l
    and against l / sqrt(N): 1 where the spectrum follows Milner-Safran with the input kappa."""
    fig, axes = plt.subplots(1, 2, figsize=(12.5, 6.6))
    groups = sorted({(r["scheme"], int(r["nshell"]), float(r["kappa_true"])) for r in spec})
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    schemes = sorted({g[0] for g in groups})
    styles = ["-", "--", ":", "-."]
    for gi, (s, ns, k) in enumerate(groups):
        rows = sorted((r for r in spec if (r["scheme"], int(r["nshell"]), float(r["kappa_true"])) == (s, ns, k)),
                      key=lambda r: int(r["l"]))
        rows = [r for r in rows if int(r["l"]) >= 2 and num(r, "P") > 0]
        nv = 5 * ns * ns + 2
        ls, ys, es = [], [], []
        for r in rows:
            l = int(r["l"])
            lam = (l - 1) * l * (l + 1) * (l + 2)
            y = 1.0 / (num(r, "P") * k * lam)
            ls.append(l)
            ys.append(y)
            es.append(y * num(r, "P_err") / num(r, "P"))
        style = styles[schemes.index(s) % len(styles)]
        col = cycle[gi % len(cycle)] if len(schemes) == 1 else colours.get(s)
        lab = f"{s}, nshell {ns} (N = {nv}), kappa = {k:g}"
        axes[0].errorbar(ls, ys, yerr=es, marker="os^Dv<>p"[gi % 8], capsize=3, color=col, ls=style, label=lab)
        axes[1].errorbar([l / math.sqrt(nv) for l in ls], ys, yerr=es, marker="os^Dv<>p"[gi % 8], capsize=3,
                         color=col, ls=style, label=lab)
    # the mean over independent seeds (bars: the sd of one run) and the field's simulator per mode
    for (s, ns, k), per in sorted(seed_mode_means(seeds_spec).items()):
        nv = 5 * ns * ns + 2
        ls = sorted(per)
        n = per[ls[0]][2]
        lab = f"{s}, nshell {ns}, kappa = {k:g}: mean of {n} seeds (bars: sd of one run)"
        for ax, xs in ((axes[0], ls), (axes[1], [l / math.sqrt(nv) for l in ls])):
            ax.errorbar(xs, [per[l][0] for l in ls], yerr=[per[l][1] for l in ls], marker="*", ms=11, mec="k",
                        mfc="gold" if k == 20 else "white", color="k", ls="-", lw=0.8, capsize=3, label=lab,
                        zorder=5)
    for (k, ns), per in FIELD_KAPPA_L.items():
        nv = 5 * ns * ns + 2
        ls = sorted(per)
        lab = f"field's simulator, nshell {ns}, kappa = {k:g}"
        for ax, xs in ((axes[0], ls), (axes[1], [l / math.sqrt(nv) for l in ls])):
            ax.plot(xs, [per[l] for l in ls], ls="none", marker="s", ms=13, mfc="none", mew=2, color="tab:red",
                    label=lab, zorder=6)
    for ax, xl in zip(axes, ("l", "l / sqrt(N)")):
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xlabel(xl)
        ax.set_ylabel("kappa_l / kappa = 1 / (<u_lm^2> kappa (l-1) l (l+1) (l+2))")
        ax.set_ylim(0.4, 1.3)
        ax.grid(True, alpha=0.3)
    if groups or seeds_spec:
        h, lab = axes[0].get_legend_handles_labels()
        fig.legend(h, lab, fontsize=7.5, loc="lower center", ncol=3, frameon=False)
    axes[0].set_title("Per-mode bending modulus (sigmabar = 0 reading)")
    axes[1].set_title("The same against the mode's scale relative to the mesh")
    fig.tight_layout(rect=(0, 0.2, 1, 1))
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_failure_map(rows, colours, out):
    params = []
    for r in rows:
        if r["parameter"] not in params:
            params.append(r["parameter"])
    fig, axes = plt.subplots(2, len(params), figsize=(4.2 * len(params), 7), squeeze=False)
    for j, par in enumerate(params):
        for s, col in colours.items():
            sel = sorted((r for r in rows if r["scheme"] == s and r["parameter"] == par), key=lambda r: num(r, "value"))
            if not sel:
                continue
            xs = [num(r, "value") for r in sel]
            axes[0][j].plot(xs, [num(r, "obtuse_frac") for r in sel], marker="o", color=col, label=s)
            axes[1][j].plot(xs, [abs(num(r, "energy_err")) for r in sel], marker="o", color=col, label=s)
            # points whose starting mesh folded when projected onto the sphere (a diagnostic of the
            # projection, not a failure of the scheme): marked apart
            fold = [r for r in sel if num(r, "folded_projected") > 0]
            if fold:
                for i, key in ((0, "obtuse_frac"), (1, "energy_err")):
                    axes[i][j].plot([num(r, "value") for r in fold], [abs(num(r, key)) for r in fold], ls="none",
                                    marker="x", ms=11, mew=2, color="k",
                                    label="projected mesh folded")
        axes[0][j].set_title(par)
        axes[0][j].set_ylabel("fraction of obtuse triangles")
        axes[0][j].set_ylim(bottom=0)
        axes[1][j].set_ylabel("|energy error|")
        axes[1][j].set_yscale("log")
        axes[1][j].set_xlabel(par)
        for i in range(2):
            axes[i][j].grid(True, alpha=0.3)
            if axes[i][j].lines:
                h, lab = axes[i][j].get_legend_handles_labels()
                uniq = dict(zip(lab, h))
                axes[i][j].legend(list(uniq.values()), list(uniq.keys()), fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default=os.path.join(ROOT, "validation", "results"))
    ap.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"))
    a = ap.parse_args()
    sphere = read_csv(os.path.join(a.results, "sphere.csv"))
    cyl = read_csv(os.path.join(a.results, "cylinder.csv"))
    kappa = read_csv(os.path.join(a.results, "kappa.csv"))
    spec = read_csv(os.path.join(a.results, "kappa_spectrum.csv"))
    seeds = read_csv(os.path.join(a.results, "kappa_seeds.csv"))
    seeds_spec = read_csv(os.path.join(a.results, "kappa_seeds_spectrum.csv"))
    fail = read_csv(os.path.join(a.results, "failure_map.csv"))
    if not sphere:
        print(f"plot_accuracy: no {os.path.join(a.results, 'sphere.csv')}; run validation/run.sh", file=sys.stderr)
        return 1
    os.makedirs(a.figures, exist_ok=True)
    colours = scheme_colours(sphere, cyl, kappa, spec, fail)
    written = []
    p = os.path.join(a.figures, "accuracy_energy_vs_cpu.png")
    plot_energy_vs_cpu(sphere, kappa, seeds, colours, p)
    written.append(p)
    p = os.path.join(a.figures, "accuracy_convergence.png")
    plot_convergence(sphere, cyl, colours, p)
    written.append(p)
    if spec:
        p = os.path.join(a.figures, "kappa_spectrum.png")
        plot_spectrum(spec, seeds_spec, colours, p)
        written.append(p)
    if fail:
        p = os.path.join(a.figures, "failure_map.png")
        plot_failure_map(fail, colours, p)
        written.append(p)
    for p in written:
        print(f"plot_accuracy: wrote {os.path.relpath(p, ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
