#!/usr/bin/python3
"""The tension runs' energetics, one row per cylinder_tension run (docs/lattice.md,
"Energetics of the two lattices"; docs/verification.md).

usage: report_lattice_energetics.py [--group] RUN_DIR [RUN_DIR ...]
       (Debian's python3-numpy)

Each RUN_DIR is the --out of a cylinder_tension run: its summary.json, stress_strain.csv
and damage_0.csv (the damage snapshot at 95% of the peak, past it). Prints a markdown
table with, per run: lattice, energy scaling, effects, elements, seed, peak stress,
the non-damageable end layers' ramp (--protected-ends, mm), G_f over the whole curve (the run's Gf_J_m2), G_f up to half the peak on the way down,
the stress at 4 x the peak strain over the peak, the share of beams damaged
(D > 0) at 95% of the peak, the dissipated energy's axial (I*) share (dD times the
axial energy: dissipated_mode_I_J), the beams raised to the snap-back bound, the largest
energy-balance error, and the run's wall time. Runs made with --dissipation-split get a
table of their own: the dissipated energy by what was released (axial; bending and
shear; torsion) and by eq 12's mode I*/II* weights, as shares of the whole.
--group adds, per (lattice, scaling, effects, protected ends, elements), the mean and the range over
the seeds of the peak and of G_f.
"""
import csv
import json
import math
import os
import sys

import numpy as np

RADIUS = 0.035


def curve(d):
    rows = list(csv.DictReader(open(os.path.join(d, "stress_strain.csv"))))
    strain = np.array([float(r["strain"]) for r in rows])
    stress = np.array([float(r["stress_Pa"]) for r in rows])
    disp = np.array([float(r["displacement_m"]) for r in rows])
    return strain, stress, disp


def area_until(disp, stress, stop):
    """Area under stress(displacement) up to index stop (trapezoids), J/m^2."""
    s, u = stress[: stop + 1], disp[: stop + 1]
    return float(np.sum(0.5 * (s[1:] + s[:-1]) * np.diff(u)))


def row(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    strain, stress, disp = curve(d)
    k = int(np.argmax(stress))
    peak, peak_strain = stress[k], strain[k]
    after = np.nonzero(stress[k:] < 0.5 * peak)[0]
    half = area_until(disp, stress, k + int(after[0])) if after.size else float("nan")
    at4 = np.nonzero(strain >= 4 * peak_strain)[0]
    tail = stress[int(at4[0])] / peak if at4.size else float("nan")
    damaged = float("nan")
    p = os.path.join(d, "damage_0.csv")
    if os.path.exists(p):
        D = np.array([float(r["D"]) for r in csv.DictReader(open(p))])
        damaged = float(np.mean(D > 0)) if D.size else float("nan")
    e = s.get("energy", {})
    dI, dII = e.get("dissipated_mode_I_J"), e.get("dissipated_mode_II_J")
    share_I = dI / (dI + dII) if dI is not None and dII is not None and dI + dII > 0 else float("nan")
    return {
        "lattice": s.get("lattice", "voronoi"),
        "scaling": s.get("energy_scaling", "eq8"),
        "effects": s.get("effects", "all"),
        "protected": s.get("protected_ends_m", 0.0),
        "elements": s["elements"],
        "seed": s["options"]["seed"],
        "peak": peak / 1e6,
        "Gf": s["Gf_J_m2"],
        "Gf_half": half,
        "tail": tail,
        "damaged": damaged,
        "mode_I": share_I,
        "raised": s.get("raised_beams", 0),
        "beams": s["beams"],
        "error": s["max_energy_error"],
        "failed": s.get("failed", False),
        "wall": s.get("run_wall_s", float("nan")),
        "split": s.get("dissipation_split"),
        "dir": d,
    }


def fmt(x, f):
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, f)


def main(argv):
    group = "--group" in argv
    dirs = [a for a in argv if a != "--group"]
    if not dirs:
        print(__doc__)
        return 1
    rows = [row(d) for d in dirs]
    print("| lattice | G_f,I* | effects | protected ends (mm) | elements | seed | peak (MPa) | G_f (J/m^2) | G_f to half the peak |"
          " stress at 4 x peak strain / peak | damaged at 95% | axial (I*) share | raised / beams |"
          " balance error | complete failure | wall (s) |")
    print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|")
    for r in rows:
        print(f"| {r['lattice']} | {r['scaling']} | {r['effects']} | {1e3 * r['protected']:g} | {r['elements']} | {r['seed']} | "
              f"{fmt(r['peak'], '.3f')} | {fmt(r['Gf'], '.1f')} | {fmt(r['Gf_half'], '.1f')} | "
              f"{fmt(r['tail'], '.3f')} | {fmt(r['damaged'], '.3f')} | {fmt(r['mode_I'], '.3f')} | "
              f"{r['raised']} / {r['beams']} | {fmt(r['error'], '.2%')} | {'yes' if r['failed'] else 'no'} | "
              f"{fmt(r['wall'], '.0f')} |")
    split = [r for r in rows if r["split"]]
    if split:
        print()
        print("| run | elements | effects | protected ends (mm) | dissipated (J) | axial | bending and shear | torsion |"
              " eq 12 mode I* | eq 12 mode II* |")
        print("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|")
        for r in split:
            d = r["split"]
            tot = d["axial_J"] + d["bending_shear_J"] + d["torsion_J"]
            sh = lambda k: fmt(d[k] / tot if tot > 0 else float("nan"), ".3f")
            print(f"| {r['dir']} | {r['elements']} | {r['effects']} | {1e3 * r['protected']:g} | {tot:.4g} | "
                  f"{sh('axial_J')} | {sh('bending_shear_J')} | {sh('torsion_J')} | {sh('eq12_mode_I_J')} | "
                  f"{sh('eq12_mode_II_J')} |")
    if group:
        key = lambda r: (r["lattice"], r["scaling"], r["effects"], r["protected"], r["elements"])
        keys = sorted({key(r) for r in rows})
        print()
        print("| lattice | G_f,I* | effects | protected ends (mm) | elements | seeds | peak mean (MPa) | peak range |"
              " G_f mean (J/m^2) | G_f range | G_f to half the peak, mean |")
        print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
        for k in keys:
            g = [r for r in rows if key(r) == k]
            pk = np.array([r["peak"] for r in g])
            gf = np.array([r["Gf"] for r in g])
            gh = np.array([r["Gf_half"] for r in g])
            print(f"| {k[0]} | {k[1]} | {k[2]} | {1e3 * k[3]:g} | {k[4]} | {len(g)} | {pk.mean():.3f} | "
                  f"{pk.min():.3f}-{pk.max():.3f} | {gf.mean():.1f} | {gf.min():.1f}-{gf.max():.1f} | "
                  f"{np.nanmean(gh):.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
