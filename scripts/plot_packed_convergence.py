#!/usr/bin/python3
"""The tension peak's convergence with the element count, from cylinder_tension runs
(docs/verification.md section 7, "Convergence of the peak on the packed lattice").

usage: plot_packed_convergence.py [-o PNG] [--csv CSV] RUN [RUN ...]
       (Debian's python3-matplotlib, numpy)

Each RUN is the --out of a cylinder_tension run (its summary.json), or a CSV this script
wrote (its rows are runs made before: the table grows without keeping every run's
directory): the runs of one lattice and loading, any number of seeds per size. A run of
the same size and seed given again replaces the earlier one (and the difference of the
peaks is printed: a rerun is a reproduction check). A run whose energy balance broke
(summary.json's energy_balance_holds false) is reported as such and left out of the
means. Prints one markdown row per run and one per size (mean, range, the mean's
distance from the finest size's mean), writes them as CSV (--csv; default: next to the
PNG, same name) and plots peak vs elements (each seed, the means, the band of +-7.3%
around the finest mean that the paper's 5700 elements fall within, and the paper's
4.1 MPa). Default PNG: docs/img/verification_packed_convergence.png.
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
PAPER_PEAK_MPA = 4.1          # paper 3.2, Table 4's cylinders (about 5700 elements)
PAPER_SPREAD_TO_FINEST = 0.073  # paper 3.2: 5700 elements within 7.3% of the finest peak


def run(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    return {
        "run": d,
        "lattice": s.get("lattice", "voronoi"),
        "elements": int(s["elements"]),
        "seed": int(s["options"]["seed"]),
        "E_mu_Pa": float(s["E_mu_Pa"]),
        "r_mu": float(s.get("r_mu", float("nan"))),
        "protected_ends_m": float(s.get("protected_ends_m", 0.0)),
        "peak_MPa": float(s["peak_stress_Pa"]) / 1e6,
        "peak_strain": float(s["peak_strain"]),
        "max_energy_error": float(s["max_energy_error"]),
        "balance_holds": bool(s["energy_balance_holds"]),
        "wall_s": float(s.get("run_wall_s", float("nan"))),
    }


def csv_runs(path):
    """The runs of a CSV written by this script."""
    out = []
    for row in csv.DictReader(open(path)):
        out.append({
            "run": f"{path} (n{row['elements']} s{row['seed']})",
            "lattice": row.get("lattice") or None,
            "elements": int(row["elements"]),
            "seed": int(row["seed"]),
            "E_mu_Pa": float(row["E_mu_Pa"]),
            "r_mu": float(row["r_mu"]),
            "protected_ends_m": float(row["protected_ends_m"]) if row.get("protected_ends_m") else None,
            "peak_MPa": float(row["peak_MPa"]),
            "peak_strain": float(row["peak_strain"]),
            "max_energy_error": float(row["max_energy_error"]),
            "balance_holds": row["balance_holds"] == "1",
            "wall_s": float(row["wall_s"]) if row.get("wall_s") else float("nan"),
        })
    return out


def main(argv):
    png = os.path.join(ROOT, "docs", "img", "verification_packed_convergence.png")
    out_csv = None
    dirs = []
    it = iter(argv)
    for a in it:
        if a == "-o":
            png = next(it)
        elif a == "--csv":
            out_csv = next(it)
        else:
            dirs.append(a)
    if not dirs:
        print(__doc__)
        return 2
    out_csv = out_csv or os.path.splitext(png)[0] + ".csv"
    by_key = {}
    for d in dirs:
        for r in (csv_runs(d) if d.endswith(".csv") else [run(d)]):
            key = (r["elements"], r["seed"])
            if key in by_key:
                print(f"n{key[0]} s{key[1]}: {r['run']} replaces {by_key[key]['run']}; peak "
                      f"{r['peak_MPa']:.6f} against {by_key[key]['peak_MPa']:.6f} MPa "
                      f"({r['peak_MPa'] / by_key[key]['peak_MPa'] - 1:+.2e})")
            by_key[key] = r
    runs = sorted(by_key.values(), key=lambda r: (r["elements"], r["seed"]))
    print("| run | elements | seed | E_mu (GPa) | r_mu | peak (MPa) | peak strain | balance error | balance |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---|")
    for r in runs:
        print(f"| {r['run']} | {r['elements']} | {r['seed']} | {r['E_mu_Pa'] / 1e9:.1f} | {r['r_mu']:.4f} | "
              f"{r['peak_MPa']:.3f} | {r['peak_strain']:.3e} | {100 * r['max_energy_error']:.2f}% | "
              f"{'holds' if r['balance_holds'] else 'BROKEN (left out)'} |")
    good = [r for r in runs if r["balance_holds"]]
    sizes = sorted({r["elements"] for r in good})
    means = {n: np.mean([r["peak_MPa"] for r in good if r["elements"] == n]) for n in sizes}
    finest = means[sizes[-1]] if sizes else float("nan")
    print()
    print("| elements | seeds | peak mean (MPa) | range | from the finest mean |")
    print("|---:|---:|---:|---:|---:|")
    rows = []
    for n in sizes:
        p = [r["peak_MPa"] for r in good if r["elements"] == n]
        rel = means[n] / finest - 1
        print(f"| {n} | {len(p)} | {means[n]:.3f} | {min(p):.3f}-{max(p):.3f} | {100 * rel:+.1f}% |")
        rows.append((n, len(p), means[n], min(p), max(p), rel))
    with open(out_csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["elements", "seed", "peak_MPa", "peak_strain", "max_energy_error", "balance_holds", "E_mu_Pa", "r_mu",
                    "lattice", "protected_ends_m", "wall_s"])
        for r in runs:
            w.writerow([r["elements"], r["seed"], f"{r['peak_MPa']:.6f}", f"{r['peak_strain']:.6e}",
                        f"{r['max_energy_error']:.6f}", int(r["balance_holds"]), f"{r['E_mu_Pa']:.6g}", f"{r['r_mu']:.6g}",
                        r["lattice"] or "", "" if r["protected_ends_m"] is None else f"{r['protected_ends_m']:g}",
                        "" if r["wall_s"] != r["wall_s"] else f"{r['wall_s']:.0f}"])

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for r in good:
        ax.plot(r["elements"], r["peak_MPa"], "o", color="0.6", ms=4, zorder=2)
    for r in runs:
        if not r["balance_holds"]:
            ax.plot(r["elements"], r["peak_MPa"], "x", color="red", ms=6, zorder=3)
    if sizes:
        ax.plot(sizes, [means[n] for n in sizes], "-s", color="C0", label="mean over seeds", zorder=4)
        ax.axhspan(finest * (1 - PAPER_SPREAD_TO_FINEST), finest * (1 + PAPER_SPREAD_TO_FINEST), color="C0",
                   alpha=0.12, label="finest mean +- 7.3% (paper: 5700 within it)")
    ax.axhline(PAPER_PEAK_MPA, color="k", ls="--", lw=1, label="paper, 4.1 MPa")
    ax.set_xscale("log")
    ax.set_xlabel("elements")
    ax.set_ylabel("peak stress (MPa)")
    # From the first run that records them (rows of an older CSV may not).
    lat = next((r["lattice"] for r in runs if r["lattice"]), "")
    pe = next((r["protected_ends_m"] for r in runs if r["protected_ends_m"] is not None), 0)
    ax.set_title(f"tension peak vs size: {lat} lattice" + (f", protected ends {1000 * pe:g} mm" if pe else ""),
                 fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print(f"\nwrote {png} and {out_csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
