#!/usr/bin/python3
"""Stress-strain curve (paper Fig. 7) from a stress_strain.csv of cylinder_tension.

usage: plot_stress_strain.py CSV [PNG] [--label TEXT]   (Debian's python3-matplotlib)
Several CSV files may be given (one curve each) before the PNG, which must end in .png.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    args = [a for a in sys.argv[1:]]
    pngs = [a for a in args if a.endswith(".png")]
    csvs = [a for a in args if a.endswith(".csv")]
    dst = pngs[0] if pngs else csvs[0].rsplit(".", 1)[0] + ".png"
    fig, ax = plt.subplots(figsize=(6.5, 4.2), dpi=120)
    for path in csvs:
        rows = list(csv.DictReader(open(path)))
        ax.plot([float(r["strain"]) * 1e3 for r in rows], [float(r["stress_Pa"]) / 1e6 for r in rows],
                lw=1.5, label=path.rsplit("/", 2)[-2] if "/" in path else path)
    ax.set_xlabel("strain (x 1e-3)")
    ax.set_ylabel("stress (MPa)")
    ax.set_title("Cylinder in tension")
    ax.grid(True, alpha=0.3)
    if len(csvs) > 1:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(dst)
    print(f"wrote {dst}")


if __name__ == "__main__":
    main()
