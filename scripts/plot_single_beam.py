#!/usr/bin/python3
"""Fig. 5 of the paper from single_beam.csv: the law's G~_f and its I*/II* parts,
and the energy the beam really dissipated, against beta.

usage: plot_single_beam.py CSV [PNG]     (Debian's python3 with python3-matplotlib)
beta = 0 and beta = inf are drawn at the left and right edges of the log axis.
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
    finite = [float(r["beta"]) for r in rows if r["beta"] not in ("0", "inf") and float(r["beta"]) > 0]
    lo, hi = min(finite) / 10, max(finite) * 10

    def x(r):
        b = float(r["beta"]) if r["beta"] != "inf" else math.inf
        return lo if b == 0 else hi if math.isinf(b) else b

    xs = [x(r) for r in rows]
    col = lambda k: [float(r[k]) for r in rows]  # noqa: E731
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(7.5, 7.2), dpi=120, sharex=True,
                                  gridspec_kw={"height_ratios": [2, 1]})
    ax.plot(xs, col("Gf_mixed"), "k-", lw=2, label=r"law $\tilde G_f$")
    ax.plot(xs, col("Gf_I_part"), "b-", label=r"law $\tilde G_{f,I^*}$ part")
    ax.plot(xs, col("Gf_II_part"), "r-", label=r"law $\tilde G_{f,II^*}$ part")
    ax.plot(xs, col("W_dissipated"), "ko", ms=4, mfc="none", label="dissipated by the beam")
    ax.plot(xs, col("W_I"), "bs", ms=3, mfc="none", label="dissipated, tension (I*)")
    ax.plot(xs, col("W_II"), "r^", ms=3, mfc="none", label="dissipated, torsion (II*)")
    ax.set_xscale("log")
    ax.set_xlim(lo / 2, hi * 2)
    ticks = [lo] + [10.0**k for k in range(round(math.log10(lo)) + 1, round(math.log10(hi)))] + [hi]
    ax2.set_xticks(ticks)
    ax2.set_xticklabels(["0"] + [f"$10^{{{round(math.log10(t))}}}$" for t in ticks[1:-1]] + [r"$\infty$"])
    ax.set_ylabel(r"energy per unit beam section (J/m$^2$)")
    ax.set_title("Single beam in mixed mode (paper Fig. 5)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ratio = [w / g for w, g in zip(col("W_dissipated"), col("Gf_mixed"))]
    ax2.plot(xs, ratio, "ko-", ms=3, mfc="none")
    ax2.axhline(1.0, color="0.5", lw=0.8)
    ax2.axhline(0.25, color="0.5", lw=0.8, ls="--")
    ax2.set_ylabel(r"dissipated / $\tilde G_f$")
    ax2.set_ylim(0, 1.1)
    ax2.set_xlabel(r"mixity $\beta = \delta_{II^*} / \delta_{I^*}$ (tension + torsion)")
    ax2.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(dst)
    print(f"wrote {dst}")


if __name__ == "__main__":
    main()
