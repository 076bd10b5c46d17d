#!/usr/bin/python3
"""Compression of the cylinder on the default (packed-sphere) lattice: the peak against alpha,
the ends, the element count and the contacts between unbonded elements (paper Fig. 16, 19).

Runs build/examples/cylinder_compression once per (elements, seed, ends, alpha, contacts), one
run at a time with --threads T, keeps one CSV row per run (--csv, docs/data/packed_compression.csv;
rows of an earlier run of the script are kept, and a case it already holds is not run again), and
writes the table, with the mean and range of the seeds of each case, between its markers in
docs/verification.md ("The default lattice"). The rows' wall times stay in the CSV: runs that
shared the machine with other work are not timings.

  scripts/packed_compression_study.py --build build --elements 5700 --seeds 1 --alphas 8 16 24 \
      --speed 0.0125 --dt-ratio 0.3 --out results/packed_compression
  scripts/packed_compression_study.py ... --contacts on off      # both, for the overlaps
"""
import argparse
import csv
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time

import benchlib

FIELDS = ["elements", "seed", "ends", "alpha", "contacts", "speed_m_s", "dt_ratio", "peak_MPa", "peak_strain",
          "stop_reason", "pairs_at_peak", "overlap_at_peak", "pairs_at_end", "overlap_at_end", "largest_overlap",
          "max_energy_error", "E_mu_Pa", "r_mu", "wall_s"]
KEY = ("elements", "seed", "ends", "alpha", "contacts", "speed_m_s", "dt_ratio")


def key_of(row):
    return tuple(str(row[k]) for k in KEY)


def run_one(exe, out, n, seed, ends, alpha, contacts, speed, ratio, threads):
    d = out / f"n{n}_s{seed}_{ends}_a{alpha:g}_c{contacts}_v{speed:g}_r{ratio:g}"
    cmd = [str(exe), "--elements", str(n), "--seed", str(seed), "--ends", ends, "--alpha", f"{alpha:g}",
           "--contacts", contacts, "--speed", f"{speed:g}", "--dt-ratio", f"{ratio:g}", "--threads",
           str(threads), "--out", str(d)]
    t0 = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        sys.exit(f"packed_compression_study.py: {' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}")
    s = json.loads((d / "summary.json").read_text())
    c = s["contacts"]
    return {"elements": n, "seed": seed, "ends": ends, "alpha": f"{alpha:g}", "contacts": contacts,
            "speed_m_s": f"{speed:g}", "dt_ratio": f"{ratio:g}",
            "peak_MPa": f"{s['peak_compressive_stress_Pa'] / 1e6:.2f}",
            "peak_strain": f"{s['peak_compressive_strain']:.4g}", "stop_reason": s["stop_reason"],
            "pairs_at_peak": c["at_peak"]["pairs"], "overlap_at_peak": f"{c['at_peak']['largest_overlap_mean_radii']:.3g}",
            "pairs_at_end": c["at_end"]["pairs"], "overlap_at_end": f"{c['at_end']['largest_overlap_mean_radii']:.3g}",
            "largest_overlap": f"{c['largest_overlap_mean_radii']:.3g}",
            "max_energy_error": f"{s['max_energy_error']:.2g}", "E_mu_Pa": f"{s['E_mu_Pa']:.4g}",
            "r_mu": f"{s['r_mu']:.4f}", "wall_s": f"{time.time() - t0:.0f}"}


def table(rows):
    head = ("| elements | seed | ends | alpha | contacts | speed (mm/s) | dt / dt_crit | peak (MPa) | ended by "
            "| unbonded pairs overlapping at the peak, at the end | largest overlap (mean radii) "
            "| balance error |")
    out = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in sorted(rows, key=lambda r: (int(r["elements"]), r["ends"], r["contacts"], float(r["alpha"]),
                                         float(r["speed_m_s"]), int(r["seed"]))):
        out.append(f"| {r['elements']} | {r['seed']} | {r['ends']} | {r['alpha']} | {r['contacts']} "
                   f"| {1e3 * float(r['speed_m_s']):g} | {r['dt_ratio']} | {r['peak_MPa']} "
                   f"| {r['stop_reason'].replace('_', ' ')} | {r['pairs_at_peak']}, {r['pairs_at_end']} "
                   f"| {r['largest_overlap']} | {100 * float(r['max_energy_error']):.2f}% |")
    groups = {}
    for r in rows:
        groups.setdefault((int(r["elements"]), r["ends"], r["alpha"], r["contacts"], r["speed_m_s"], r["dt_ratio"]),
                          []).append(float(r["peak_MPa"]))
    out.append("")
    for (n, ends, alpha, contacts, speed, ratio), peaks in sorted(groups.items()):
        if len(peaks) > 1:
            out.append(f"- {n} elements, {ends} ends, alpha {alpha}, contacts {contacts}, {1e3 * float(speed):g} mm/s: "
                       f"peak {statistics.mean(peaks):.2f} MPa, mean of {len(peaks)} seeds "
                       f"({min(peaks):.2f} to {max(peaks):.2f}).")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--elements", type=int, nargs="+", default=[5700])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1])
    ap.add_argument("--ends", nargs="+", default=["free"], choices=["free", "clamped"])
    ap.add_argument("--alphas", type=float, nargs="+", default=[8.0])
    ap.add_argument("--contacts", nargs="+", default=["on"], choices=["on", "off"])
    ap.add_argument("--speed", type=float, default=0.0125)
    ap.add_argument("--dt-ratio", type=float, default=0.3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default="results/packed_compression", help="the runs' folders")
    ap.add_argument("--csv", default=str(pathlib.Path(__file__).resolve().parents[1] / "docs" / "data" /
                                         "packed_compression.csv"))
    ap.add_argument("--doc", default=str(pathlib.Path(__file__).resolve().parents[1] / "docs" / "verification.md"))
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    exe = pathlib.Path(a.build) / "examples" / "cylinder_compression"
    path = pathlib.Path(a.csv)
    rows = list(csv.DictReader(open(path))) if path.exists() else []
    done = {key_of(r) for r in rows}
    for n in a.elements:
        for ends in a.ends:
            for contacts in a.contacts:
                for alpha in a.alphas:
                    for seed in a.seeds:
                        probe = {"elements": n, "seed": seed, "ends": ends, "alpha": f"{alpha:g}",
                                 "contacts": contacts, "speed_m_s": f"{a.speed:g}", "dt_ratio": f"{a.dt_ratio:g}"}
                        if key_of(probe) in done:
                            continue
                        row = run_one(exe, out, n, seed, ends, alpha, contacts, a.speed, a.dt_ratio, a.threads)
                        print(" ".join(f"{k}={row[k]}" for k in FIELDS), flush=True)
                        rows.append(row)
                        done.add(key_of(row))
                        with open(str(path) + ".tmp", "w", newline="") as f:
                            w = csv.DictWriter(f, fieldnames=FIELDS)
                            w.writeheader()
                            w.writerows(rows)
                        os.replace(str(path) + ".tmp", path)
    begin, end = benchlib.markers("packed-compression", "scripts/packed_compression_study.py")
    machine = f"{benchlib.cpu_model()}, {benchlib.vector_width()}"
    benchlib.write_section(a.doc, begin, end, table(rows) + f"\n\nRuns on {machine}, {a.threads} threads; "
                           f"`docs/data/{path.name}` holds the rows.\n", "")
    print(f"wrote {path} and the table in {a.doc}")


if __name__ == "__main__":
    main()
