#!/usr/bin/python3
"""Energy against mixity in every mode, from single_beam_paths.csv: for the
tension-torsion, tension-bending (C shape) and tension-shear (S shape) families,
the energy a beam dissipates over the law's promise (G~_f less the cut-off
tail, at the mixity where damage starts), for the published law and the
energy-conjugate variant; random directions against their mixity at onset.

usage: plot_single_beam_paths.py CSV [PNG]     (Debian's python3 with python3-matplotlib)
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    src = sys.argv[1]
    dst = sys.argv[2] if len(sys.argv) > 2 else src.rsplit(".", 1)[0] + ".png"
    rows = list(csv.DictReader(open(src)))
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.6), dpi=120)
    colours = {"tension-torsion": "tab:blue", "tension-bending": "tab:red", "tension-shear": "tab:green"}
    for fam, c in colours.items():
        for law, style in (("published", "o-"), ("energy_conjugate", "s--")):
            sel = [r for r in rows if r["family"] == fam and r["law"] == law]
            xs = [math.degrees(float(r["phi"])) for r in sel]
            ys = [float(r["W_dissipated"]) / float(r["promise"]) for r in sel]
            ax.plot(xs, ys, style, color=c, ms=4, mfc="none",
                    label=f"{fam}, {'published law' if law == 'published' else 'energy-conjugate'}")
    ax.set_yscale("log")
    ax.axhline(1.0, color="0.4", lw=0.8)
    ax.set_xlabel(r"direction of the path $\varphi$ (deg): 0 tension, 90 the pure mode")
    ax.set_ylabel("dissipated / promised")
    ax.set_title("One beam to rupture along proportional paths")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    for law, style, name in (("published", "o", "published law"), ("energy_conjugate", "s", "energy-conjugate")):
        sel = [r for r in rows if r["family"] == "random" and r["law"] == law]
        xs = [float(r["beta_onset"]) for r in sel]
        ys = [float(r["W_dissipated"]) / float(r["promise"]) for r in sel]
        ax2.plot(xs, ys, style, ms=5, mfc="none", label=name)
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.axhline(1.0, color="0.4", lw=0.8)
    ax2.set_xlabel(r"mixity at onset $\beta = b / a$ (each law's own openings)")
    ax2.set_ylabel("dissipated / promised")
    ax2.set_title("Random directions of the seven rates")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(dst)
    print(f"wrote {dst}")


if __name__ == "__main__":
    main()
