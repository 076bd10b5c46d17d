#!/usr/bin/python3
"""Histograms of the lattice diagnostics from specimen_info runs: q = A / A_voronoi
(A = pi r^2 the beam's section) and L0 / d (d the builder's minimum distance), one
curve per run (share of its beams per bin), and the plane sum S of eq 8 (a flat mode-I crack, see
dbm::lattice::plane_sum) along the specimen's z axis for the faces >= 0, 0.05 and
0.2 x the mean face, from the first run.

usage: plot_lattice_diagnostics.py [-o PNG] RUN_DIR [RUN_DIR ...]
       (Debian's python3-matplotlib, numpy)

Each RUN_DIR is the --out of a specimen_info run: its beams.csv (one row per beam)
and summary.json (labels, diagnostics, snap-back counts). Default PNG:
docs/img/lattice_diagnostics.png. Also prints, per run, the quantiles of q and
L0 / d recomputed from the CSV (numpy's linear interpolation, as
dbm::lattice::diagnose computes them), the S profile's range, and the tables of
docs/lattice.md's Diagnostics section (from summary.json).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load(d):
    rows = list(csv.DictReader(open(os.path.join(d, "beams.csv"))))
    cols = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]} if rows else {}
    s = json.load(open(os.path.join(d, "summary.json")))
    return cols, s


def label(s):
    text = f"{s['shape']} {s['elements']}, seed {s['options']['seed']}, r_mu {s['r_mu']:g}"
    if s.get("lattice", "voronoi") != "voronoi":
        text = s["lattice"].replace("_", " ") + ", " + text
    if s.get("drop_faces", 0) > 0:
        text += f", faces >= {s['drop_faces']:g} x mean"
    return text


def plane_profile(c, s, axis="z", fractions=(0.0, 0.05, 0.2), planes=241):
    """S of eq 8 on planes normal to the axis, from end to end (the cylinder's section)."""
    lo, hi = c[axis + "i_m"], c[axis + "j_m"]
    A = np.pi * c["radius_m"] ** 2
    Av = c["A_voronoi_m2"]
    mean = s["diagnostics"]["mean_face_m2"]
    section = [p for p in s["diagnostics"]["planes"] if p["axis"] == axis][0]["A_section_m2"]
    top = max(lo.max(), hi.max())
    bottom = min(lo.min(), hi.min())
    at = np.linspace(bottom, top, planes + 2)[1:-1]
    w = A * A / Av
    out = {}
    for f in fractions:
        keep = Av >= f * mean
        out[f] = np.array([w[keep & ((lo < z) != (hi < z))].sum() / section for z in at])
    return at, out


def tables(runs):
    """The markdown tables of docs/lattice.md (Diagnostics) for these runs."""
    def name(s):
        t = f"{s['elements']}"
        return t + (f", faces >= {s['drop_faces']:g} x mean" if s.get("drop_faces", 0) > 0 else "")
    print("| elements | beams | coordination (min-max) | q median | q p90 | q p99 | q max | q > 10 | q > 1e4 "
          "| L0/d median | p90 | p99 | max | faces < 0.01 / 0.05 / 0.2 x mean | smallest face / mean |")
    print("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|")
    for _, _, s in runs:
        g = s["diagnostics"]
        q, l = g["q"], g["L0_over_d"]
        qa = {x["threshold"]: x for x in g["q_above"]}
        small = " / ".join(f"{100 * x['share']:.1f}%" for x in g["faces_below"])
        print(f"| {name(s)} | {s['beams']} | {g['mean_coordination']:.2f} ({g['min_coordination']}-"
              f"{g['max_coordination']}) | {q['median']:.3g} | {q['p90']:.3g} | {q['p99']:.3g} | {q['max']:.2g} "
              f"| {100 * qa[10]['share']:.1f}% | {qa[10000]['count']} | {l['median']:.3g} | {l['p90']:.3g} "
              f"| {l['p99']:.3g} | {l['max']:.3g} | {small} | {g['face_over_mean']['min']:.2g} |")
    print()
    print("| elements | faces in the sum | beams crossing | S eq 8, mid-plane | S eq 8, all planes "
          "| S voronoi_face, mid-plane | S voronoi_face, all planes | projected faces | beam section |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for _, _, s in runs:
        for p in s["diagnostics"]["planes"]:
            if p["axis"] != "z":
                continue
            f = p["min_face_fraction"]
            if s.get("drop_faces", 0) > 0 and f > 0:
                continue  # the lattice has no face below its drop fraction: the sum over all is the row
            print(f"| {name(s)} | {'all' if f == 0 else '>= %g x mean' % f} | {p['beams']} | {p['S_eq8']:.4g} "
                  f"| {p['S_eq8_averaged']:.4g} | {p['S_voronoi_face']:.4g} | {p['S_voronoi_face_averaged']:.4g} "
                  f"| {p['projected']:.4g} | {p['beam_section']:.3g} |")
    print()
    print("| elements | beams | snap back with eq 8 | with voronoi_face |")
    print("|---|---:|---:|---:|")
    for _, _, s in runs:
        b = s["snap_back"]
        print(f"| {name(s)} | {s['beams']} | {b['eq8']} ({100 * b['eq8'] / s['beams']:.1f}%) "
              f"| {b['voronoi_face']} ({100 * b['voronoi_face'] / s['beams']:.1f}%) |")


def main():
    args = sys.argv[1:]
    png = os.path.join(ROOT, "docs", "img", "lattice_diagnostics.png")
    if len(args) >= 2 and args[0] == "-o":
        png, args = args[1], args[2:]
    if not args:
        sys.exit(__doc__)
    runs = [(d,) + load(d) for d in args]
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.4))
    qbins = np.logspace(-1, 10, 111)
    lbins = np.linspace(1, 4, 61)
    for d, c, s in runs:
        if not c:
            continue
        q, l = c["q"], c["L0_over_d"]
        share = np.full(len(q), 1.0 / len(q))
        ax[0].hist(q, bins=qbins, weights=share, histtype="step", label=label(s))
        ax[1].hist(l, bins=lbins, weights=share, histtype="step", label=label(s))
        qq = np.quantile(q, [0.5, 0.9, 0.99])
        lq = np.quantile(l, [0.5, 0.9, 0.99])
        print(f"{d}: {len(q)} beams; q median {qq[0]:.3g}, p90 {qq[1]:.3g}, p99 {qq[2]:.3g}, max {q.max():.3g}; "
              f"L0/d median {lq[0]:.3g}, p90 {lq[1]:.3g}, p99 {lq[2]:.3g}, max {l.max():.3g}")
    ax[0].set_xscale("log")
    ax[0].set_yscale("log")
    ax[0].set_xlabel("q = A / A_voronoi")
    ax[0].set_ylabel("share of the beams per bin")
    ax[0].set_title("q (eq 8: G_f,I* = q G_f,I)")
    ax[0].legend(fontsize=7)
    ax[1].set_xlabel("L0 / d")
    ax[1].set_ylabel("share of the beams per bin")
    ax[1].set_title("beam length / minimum distance")
    ax[1].legend(fontsize=7)
    d, c, s = runs[0]
    if c and s["shape"] == "cylinder":
        at, prof = plane_profile(c, s)
        for f, S in prof.items():
            ax[2].plot(at * 1e3, S, label=f"faces >= {f:g} x mean" if f > 0 else "all faces")
        ax[2].set_yscale("log")
        ax[2].set_xlabel("height of the plane, mm")
        ax[2].set_ylabel("S (eq 8)")
        ax[2].set_title("S of a flat crack normal to z: " + label(s), fontsize=9)
        ax[2].legend(fontsize=7)
        for f, S in prof.items():
            print(f"S along z, faces >= {f:g} x mean: median {np.median(S):.4g}, min {S.min():.4g}, "
                  f"max {S.max():.4g} over {len(S)} planes")
    else:
        ax[2].set_visible(False)
    tables(runs)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(png)), exist_ok=True)
    fig.savefig(png, dpi=110)
    print("wrote", png)


if __name__ == "__main__":
    main()
