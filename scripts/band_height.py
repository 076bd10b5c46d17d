#!/usr/bin/python3
"""Where the tensile damage band sits: for each run directory of cylinder_tension,
the height histogram of the broken beams of its last damage snapshot
(damage_<k>.csv), its mode and the mode's distance from the nearer end face.

usage: band_height.py [--plot PNG] RUN_DIR [RUN_DIR ...]
       (standard library only; --plot needs Debian's python3-matplotlib)

Used by docs/verification.md (section 1, "Where the band forms") to compare
end groups of different depths (cylinder_tension --end-depth), and (section 7)
runs with and without non-damageable end layers (--protected-ends). --plot draws,
per kind of run (its protected ends and end depth from summary.json), the
histogram of the crack heights, one per run: the mode of its broken beams'
heights (the table's fourth column), with the middle half of the length shaded.
"""
import csv
import glob
import json
import os
import sys

LENGTH = 0.070
BIN = 0.002  # m


def plot(png, modes):
    """modes: {label: [mode height in m, one per run]}."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    edges = [i * 0.005 for i in range(int(LENGTH / 0.005) + 1)]
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    ax.axvspan(1e3 * LENGTH / 4, 1e3 * 3 * LENGTH / 4, color="0.9", label="middle half")
    labels = list(modes)  # in the order of the run directories
    ax.hist([[1e3 * z for z in modes[k]] for k in labels], bins=[1e3 * e for e in edges],
            label=[f"{k} ({len(modes[k])} runs)" for k in labels])
    ax.set_xlim(0, 1e3 * LENGTH)
    ax.set_xlabel("crack height: mode of the broken beams' heights (mm)")
    ax.set_ylabel("runs")
    ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print(f"\nwrote {png}")


def main():
    args = sys.argv[1:]
    png = None
    if len(args) >= 2 and args[0] == "--plot":
        png, args = args[1], args[2:]
    if not args:
        sys.exit(__doc__)
    modes = {}
    print("| run | end depth (min distances) | broken beams | mode of their height (mm) | from the nearer end face (mm) | share within 10 mm of an end face |")
    print("|---|---:|---:|---:|---:|---:|")
    for d in args:
        snaps = sorted(glob.glob(os.path.join(d, "damage_*.csv")),
                       key=lambda p: int(p.rsplit("_", 1)[1].split(".")[0]))
        if not snaps:
            print(f"| {d} | - | no damage snapshot | | | |")
            continue
        z = [float(r["z_m"]) for r in csv.DictReader(open(snaps[-1])) if r["broken"] == "1"]
        depth, protected = "-", 0.0
        s = os.path.join(d, "summary.json")
        if os.path.exists(s):
            summary = json.load(open(s))
            depth = summary.get("end_depth", 1)
            protected = summary.get("protected_ends_m", 0.0)
        if not z:
            print(f"| {d} | {depth} | 0 | | | |")
            continue
        bins = [0] * (int(LENGTH / BIN) + 1)
        for v in z:
            bins[min(max(int(v / BIN), 0), len(bins) - 1)] += 1
        k = max(range(len(bins)), key=bins.__getitem__)
        mode = (k + 0.5) * BIN
        near = sum(1 for v in z if v < 0.010 or v > LENGTH - 0.010) / len(z)
        print(f"| {d} | {depth} | {len(z)} | {1e3 * mode:.0f} | {1e3 * min(mode, LENGTH - mode):.0f} | {100 * near:.0f} % |")
        kind = (f"protected ends {1e3 * protected:g} mm" if protected else "no protected ends") + \
            (f", end depth {depth}" if depth not in ("-", 1, 1.0) else "")
        modes.setdefault(kind, []).append(mode)
    if png:
        plot(png, modes)


if __name__ == "__main__":
    main()
