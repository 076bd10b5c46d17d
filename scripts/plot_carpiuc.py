#!/usr/bin/python3
"""Plots of the carpiuc example (2D mixed-mode notched mortar plates, y 0..0.2 m, z 0..0.2 m).

usage: plot_carpiuc.py OUT.png RUN_DIR [RUN_DIR ...]   forces: F_z and F_y (kN) against time (ms),
                                                        one line per run, dotted lines at the stages
       plot_carpiuc.py --damage OUT.png RUN_DIR          damage at the end of each stage
Reads RUN_DIR/forces.csv, RUN_DIR/summary.json and (with --damage) the stages' damage_<k>.csv.
Needs only matplotlib and numpy (Debian's python3-matplotlib).
"""
import json
import math
import os
import sys
import textwrap
import warnings

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402


def need(path):
    if not os.path.isfile(path):
        sys.exit(f"plot_carpiuc.py: missing file {path}")
    return path


def read_csv(path, columns):
    """Columns of a CSV with a header line, as float arrays; unparsable cells become NaN."""
    with open(need(path)) as f:
        header = [c.strip() for c in f.readline().strip().split(",")]
    missing = [c for c in columns if c not in header]
    if missing:
        sys.exit(f"plot_carpiuc.py: {path} lacks column(s) {', '.join(missing)}")
    with warnings.catch_warnings():  # empty body or ragged rows: warn-free, ragged rows skipped
        warnings.simplefilter("ignore")
        data = np.genfromtxt(path, delimiter=",", skip_header=1, invalid_raise=False, dtype=float)
    data = np.asarray(data, dtype=float).reshape(-1, len(header)) if np.size(data) else np.empty((0, len(header)))
    return {c: data[:, header.index(c)] for c in columns}


def read_summary(run):
    path = need(os.path.join(run, "summary.json"))
    try:
        with open(path) as f:
            return json.load(f)
    except ValueError as e:
        sys.exit(f"plot_carpiuc.py: {path} is not valid JSON ({e})")


def title_of(s):
    return f"{s.get('notch', '?')}-notch plate, {s.get('elements', '?')} elements"


def plot_forces(out, runs):
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    summaries = [read_summary(r) for r in runs]
    for run, s in zip(runs, summaries):
        c = read_csv(os.path.join(run, "forces.csv"), ["time_s", "F_y_N", "F_z_N"])
        label = f"seed {s.get('options', {}).get('seed', '?')}" + ("" if s.get("closure", True) else " no closure")
        t = c["time_s"] * 1e3
        for ax, key in zip(axes, ("F_z_N", "F_y_N")):
            ok = np.isfinite(t) & np.isfinite(c[key])
            ax.plot(t[ok], c[key][ok] / 1e3, lw=1.3, label=label)
    for ax, name in zip(axes, ("tensile force $F_z$ (kN)", "shear force $F_y$ (kN)")):
        for st in summaries[0].get("stages", []):
            ts = st.get("time_s")
            if ts is None or not math.isfinite(ts):
                continue
            ax.axvline(ts * 1e3, color="0.4", ls=":", lw=1)
            ax.text(ts * 1e3, 0.98, " " + str(st.get("label", "?"))[:1], transform=ax.get_xaxis_transform(),
                    ha="left", va="top", fontsize=10, color="0.25")
        ax.axhline(0, color="0.7", lw=0.6)
        ax.set_xlabel("time (ms)")
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    fig.suptitle(title_of(summaries[0]))
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def plot_damage(out, run):
    s = read_summary(run)
    stages = s.get("stages", [])
    if not stages:
        sys.exit(f"plot_carpiuc.py: {run}/summary.json lists no stages")
    ncol = min(4, len(stages))
    nrow = math.ceil(len(stages) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.6 * ncol, 3.9 * nrow + 0.5), squeeze=False)
    for ax in axes.flat[len(stages):]:
        ax.set_visible(False)
    for k, (ax, st) in enumerate(zip(axes.flat, stages)):
        c = read_csv(os.path.join(run, st.get("file", f"damage_{k}.csv")), ["y_m", "z_m", "D", "broken", "F_D"])
        y, z = c["y_m"] * 1e3, c["z_m"] * 1e3
        pos = np.isfinite(y) & np.isfinite(z)
        band = pos & (c["F_D"] == 0)
        broken = pos & (c["broken"] > 0.5)
        damaged = pos & (c["D"] > 0.5) & ~broken
        ax.scatter(y[band], z[band], s=1, c="0.88", marker="o", linewidths=0)
        ax.scatter(y[damaged], z[damaged], s=2, c="k", marker="o", linewidths=0)
        ax.scatter(y[broken], z[broken], s=2, c="red", marker="o", linewidths=0)
        if not (damaged.any() or broken.any()):
            ax.text(100, 100, "no beam with D > 0.5", ha="center", va="center", fontsize=8, color="0.4")
        ts = st.get("time_s")
        tt = f"t = {ts * 1e3:.3g} ms" if isinstance(ts, (int, float)) and math.isfinite(ts) else "t = ?"
        ax.set_title(textwrap.fill(str(st.get("label", f"stage {k}")), 30) + "\n" + tt, fontsize=9)
        ax.set_xlim(0, 200)
        ax.set_ylim(0, 200)
        ax.set_aspect("equal")
        ax.set_xlabel("y (mm)", fontsize=8)
        ax.set_ylabel("z (mm)", fontsize=8)
        ax.tick_params(labelsize=7)
    keys = [("0.8", "$F_D$ = 0"), ("k", "D > 0.5"), ("red", "broken")]
    fig.legend([Line2D([], [], ls="", marker="o", ms=4, color=col) for col, _ in keys], [t for _, t in keys],
               loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.suptitle(title_of(s) + f" - {os.path.basename(os.path.normpath(run))}", fontsize=10)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.savefig(out, dpi=120)


def main(argv):
    usage = ("usage: plot_carpiuc.py OUT.png RUN_DIR [RUN_DIR ...]\n"
             "       plot_carpiuc.py --damage OUT.png RUN_DIR")
    if argv[:1] in (["-h"], ["--help"]):
        print(__doc__)
        return
    damage = argv[:1] == ["--damage"]
    args = argv[1:] if damage else argv
    if len(args) < 2 or (damage and len(args) != 2):
        sys.exit(usage)
    out, runs = args[0], args[1:]
    if not out.lower().endswith(".png"):
        sys.exit(f"plot_carpiuc.py: the output {out} must end in .png\n{usage}")
    for r in runs:
        if not os.path.isdir(r):
            sys.exit(f"plot_carpiuc.py: no run directory {r}")
    if damage:
        plot_damage(out, runs[0])
    else:
        plot_forces(out, runs)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv[1:])
