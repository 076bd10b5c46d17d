#!/usr/bin/env python3
"""Compression peaks against the time step, free and clamped ends, with the
default (energy-consistent) closure: the runs behind the table of
docs/verification.md, "Compression and the time step".

Runs build/examples/cylinder_compression for every (ends, speed, dt ratio),
two runs at a time (one thread each), and writes OUT/closure_sweep.csv and a
Markdown table (OUT/closure_sweep.md) with the peak, the largest energy-balance
error and the spread of the peak between dt ratios.

  scripts/closure_sweep.py --build build-rel --elements 600 --out results/closure_sweep
"""
import argparse
import concurrent.futures
import csv
import itertools
import json
import pathlib
import platform
import subprocess


def run_one(exe, out, elements, seed, ends, speed, ratio):
    d = out / f"{ends}_{speed:g}_{ratio:g}"
    cmd = [str(exe), "--elements", str(elements), "--seed", str(seed), "--ends", ends, "--speed", str(speed),
           "--dt-ratio", str(ratio), "--threads", "1", "--out", str(d)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    s = json.loads((d / "summary.json").read_text())
    return {"ends": ends, "speed_m_s": speed, "dt_ratio": ratio, "elements": s["elements"],
            "peak_MPa": s["peak_compressive_stress_Pa"] / 1e6, "peak_strain": s["peak_compressive_strain"],
            "completed": s["completed"], "max_energy_error": s["max_energy_error"],
            "balance_holds": s["energy_balance_holds"], "steps": s["steps"], "wall_s": s["run_wall_s"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--elements", type=int, default=600)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--speeds", type=float, nargs="+", default=[0.0125])
    ap.add_argument("--ratios", type=float, nargs="+", default=[0.05, 0.1, 0.3, 0.5])
    ap.add_argument("--ends", nargs="+", default=["free", "clamped"])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="results/closure_sweep")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    exe = pathlib.Path(a.build) / "examples" / "cylinder_compression"
    cases = list(itertools.product(a.ends, a.speeds, a.ratios))
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(lambda c: run_one(exe, out, a.elements, a.seed, *c), cases))
    with open(out / "closure_sweep.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")),
               platform.machine())
    lines = [f"Machine: {cpu}, {a.elements} elements, seed {a.seed}, one thread per run.", "",
             "| ends | speed (mm/s) | dt / dt_crit | peak (MPa) | peak strain | balance error | holds |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['ends']} | {1e3 * r['speed_m_s']:g} | {r['dt_ratio']:g} | {r['peak_MPa']:.2f} | "
                     f"{r['peak_strain']:.3g} | {r['max_energy_error']:.2g} | {'yes' if r['balance_holds'] else 'NO'} |")
    lines.append("")
    for ends, speed in itertools.product(a.ends, a.speeds):
        sel = {r["dt_ratio"]: r["peak_MPa"] for r in rows if r["ends"] == ends and r["speed_m_s"] == speed}
        lo = [v for k, v in sel.items() if k <= 0.3]
        if len(lo) >= 2:
            lines.append(f"{ends} ends, {1e3 * speed:g} mm/s: the peak moves by {100 * (max(lo) - min(lo)) / min(lo):.2f}% "
                         f"between dt = {min(k for k in sel if k <= 0.3):g} and 0.3 dt_crit"
                         f" ({100 * (max(sel.values()) - min(sel.values())) / min(sel.values()):.2f}% up to 0.5).")
    (out / "closure_sweep.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
