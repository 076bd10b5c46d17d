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


def ratio(sel):
    """Dissipated over promised, per row."""
    return [float(r["W_dissipated"]) / float(r["promise"]) for r in sel]


def finish(ax, xlabel, title, **legend):
    """The two panels' common frame: log ratio axis, the promise at 1."""
    ax.set_yscale("log")
    ax.axhline(1.0, color="0.4", lw=0.8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("dissipated / promised")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(**legend)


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
            ax.plot(xs, ratio(sel), style, color=c, ms=4, mfc="none",
                    label=f"{fam}, {'published law' if law == 'published' else 'energy-conjugate'}")
    finish(ax, r"direction of the path $\varphi$ (deg): 0 tension, 90 the pure mode",
           "One beam to rupture along proportional paths", fontsize=7, loc="upper left")
    for law, style, name in (("published", "o", "published law"), ("energy_conjugate", "s", "energy-conjugate")):
        sel = [r for r in rows if r["family"] == "random" and r["law"] == law]
        ax2.plot([float(r["beta_onset"]) for r in sel], ratio(sel), style, ms=5, mfc="none", label=name)
    ax2.set_xscale("log")
    finish(ax2, r"mixity at onset $\beta = b / a$ (each law's own openings)", "Random directions of the seven rates",
           fontsize=8)
    fig.tight_layout()
    fig.savefig(dst)
    print(f"wrote {dst}")


if __name__ == "__main__":
    main()
