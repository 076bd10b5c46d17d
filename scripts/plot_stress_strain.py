#!/usr/bin/python3
"""Stress-strain curves of the cylinder programs (paper Fig. 7, 13, 16) from their stress_strain.csv.

usage: plot_stress_strain.py --title TEXT [--compression] [--paper MPA:TEXT ...] -o PNG CSV[=LABEL] ...

One curve per CSV, named in the legend by LABEL (default: the CSV's folder). --compression draws
the compressive stress and strain positive, as the paper's Fig. 16 does. --paper MPA:TEXT draws the
paper's value as a dashed horizontal line (e.g. 4.1:"paper f_t 4.1 MPa (Table 4)").
Needs only Debian's python3-matplotlib.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_curve(path):
    if not os.path.isfile(path):
        sys.exit(f"plot_stress_strain.py: missing file {path}")
    rows = list(csv.DictReader(open(path)))
    if not rows or "strain" not in rows[0] or "stress_Pa" not in rows[0]:
        sys.exit(f"plot_stress_strain.py: {path} has no strain and stress_Pa columns")
    return [float(r["strain"]) for r in rows], [float(r["stress_Pa"]) for r in rows]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--title", required=True, help="the scene, e.g. 'Cylinder in tension'")
    ap.add_argument("--compression", action="store_true", help="compressive stress and strain positive")
    ap.add_argument("--paper", action="append", default=[], metavar="MPA:TEXT",
                    help="the paper's value, drawn as a dashed line with TEXT in the legend")
    ap.add_argument("-o", "--output", required=True, help="the PNG to write")
    ap.add_argument("curves", nargs="+", metavar="CSV[=LABEL]")
    a = ap.parse_args(argv)
    sign = -1.0 if a.compression else 1.0
    fig, ax = plt.subplots(figsize=(6.5, 4.2), dpi=120)
    for spec in a.curves:
        path, _, label = spec.partition("=")
        strain, stress = read_curve(path)
        ax.plot([sign * e * 1e3 for e in strain], [sign * s / 1e6 for s in stress], lw=1.5,
                label=label or os.path.basename(os.path.dirname(os.path.abspath(path))))
    for spec in a.paper:
        value, _, text = spec.partition(":")
        ax.axhline(float(value), ls="--", lw=1, color="0.35", label=text or f"paper {value} MPa")
    word = "compressive " if a.compression else ""
    ax.set_xlabel(f"{word}strain (x 1e-3)")
    ax.set_ylabel(f"{word}stress (MPa)")
    ax.set_title(a.title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.output)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
