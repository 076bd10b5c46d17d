#!/usr/bin/python3
"""What accuracy costs in time on the cylinder tension test (docs/accuracy-cost.md).

For each knob -- (a) the curvilinear rule, (b) dt / dt_crit, (c) the element
count, (d) float against double, (e) the loading speed with and without
numerical damping, (f) dt / dt_crit again at the paper's speed on a larger
lattice -- runs examples/cylinder_tension --lattice voronoi (the Voronoi
lattice, not the program's default packed one) of an existing build (it
builds nothing) over the knob's values, everything else at the base setting,
and reports the deviation of the peak stress and of the dissipated G_f from the
finest value of that knob, against the processor time of the run (one thread).
Writes results/accuracy_cost/runs.csv (every run), docs/img/accuracy_cost_<knob>.png
(error against time, one plot per knob) and the sections "Lattice: cylinder
tension" (knobs a-e) and "Lattice: dt at the paper's speed" (knob f) of
docs/accuracy-cost.md (between their markers; a section is rewritten only when
one of its knobs has runs).

Usage:
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build --target cylinder_tension
  /usr/bin/python3 scripts/accuracy_cost_lattice.py [build-dir] [--knobs a,b,c,d,e,f] [--base-elements N]
Runs one at a time, one thread each: the cost is the processor time of the run
(user + system of the child), which other jobs on the machine disturb less than
wall time; the wall time is recorded too.
"""

import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import benchlib

REPO = Path(__file__).resolve().parent.parent
SCRIPT = "scripts/accuracy_cost_lattice.py"
# Each section: its markers' name, title and knobs.
SECTIONS = [("lattice-accuracy-cost", "Lattice: cylinder tension", "abcde"),
            ("lattice-accuracy-cost-paper-speed", "Lattice: dt at the paper's speed", "f")]
INTRO = "# Accuracy against cost\n"

# The base setting; each knob varies one thing.  The finest value of each knob
# (the reference of its deviations) comes first.
BASE = {"elements": 600, "seed": 1, "speed": 0.05, "dt-ratio": 0.1, "rule": "second_order",
        "precision": "double", "damping": 0.0}
KNOBS = {
    "a": ("curvilinear rule", "rule", ["gl5", "gl3", "gl2", "second_order"]),
    "b": ("dt / dt_crit", "dt-ratio", [0.05, 0.1, 0.2, 0.3, 0.5]),
    "c": ("element count", "elements", [5700, 1700, 600]),
    "d": ("scalar type", "precision", ["double", "float"]),
    "e": ("loading speed (m/s), damping 0 and 0.1", "speed", [1.6e-3, 4e-3, 1e-2, 2.5e-2, 5e-2, 1e-1]),
    # The time step where it costs most: at the paper's 1.6 mm/s (steps ~ 1 / speed)
    # on 1700 elements (5700 at dt 0.1 takes ~20 min on one thread; 1700, 4 min).
    "f": ("dt / dt_crit at 1.6 mm/s, 1700 elements", "dt-ratio", [0.1, 0.3, 0.5, 0.7, 0.9]),
}
# Per-knob changes of the base setting.
KNOB_BASE = {"f": {"elements": 1700, "speed": 1.6e-3}}
LIMITS = (0.02, 0.05)  # a setting is "good enough" within 2 % on the peak and 5 % on G_f


def run_one(build, setting, out_root):
    exe = Path(build) / "examples" / "cylinder_tension"
    out = Path(out_root) / "_".join(f"{k}={v}" for k, v in sorted(setting.items())).replace("<", "").replace(">", "")
    cmd = [str(exe), "--threads", "1", "--out", str(out), "--elements", str(setting["elements"]),
           "--seed", str(setting["seed"]), "--speed", repr(setting["speed"]),
           "--dt-ratio", repr(setting["dt-ratio"]), "--damping", repr(setting["damping"]), "--lattice", "voronoi"]
    if setting["rule"] != BASE["rule"]:
        cmd += ["--rule", setting["rule"]]
    if setting["precision"] != BASE["precision"]:
        cmd += ["--precision", setting["precision"]]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if p.returncode not in (0, 2):
        print(f"failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr[-2000:]}", file=sys.stderr)
        return None
    s = json.loads((out / "summary.json").read_text())
    return {**setting, "peak_stress_Pa": s["peak_stress_Pa"], "Gf_J_m2": s["Gf_J_m2"],
            "failed": s.get("failed", s.get("completed")), "steps": s["steps"], "beams": s["beams"],
            "cpu_s": cpu, "wall_s": wall}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("build", nargs="?", default="build")
    ap.add_argument("--knobs", default="a,b,c,d,e")
    ap.add_argument("--base-elements", type=int, default=BASE["elements"])
    ap.add_argument("--results", default=str(REPO / "results" / "accuracy_cost"))
    ap.add_argument("--doc", default=str(REPO / "docs" / "accuracy-cost.md"))
    args = ap.parse_args()
    BASE["elements"] = args.base_elements
    results = Path(args.results)
    results.mkdir(parents=True, exist_ok=True)
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        for key in args.knobs.split(","):
            title, field, values = KNOBS[key]
            dampings = [0.0, 0.1] if key == "e" else [BASE["damping"]]
            for damping in dampings:
                for v in values:
                    setting = dict(BASE, **KNOB_BASE.get(key, {}))
                    setting.update({field: v, "damping": damping})
                    r = run_one(args.build, setting, tmp)
                    if r is None:
                        continue
                    r["knob"] = key
                    runs.append(r)
                    print(f"{key} {field}={v} damping={damping}: peak {r['peak_stress_Pa']:.4g} Pa, "
                          f"G_f {r['Gf_J_m2']:.4g} J/m2, {r['cpu_s']:.1f} s", flush=True)
    fields = ["knob", "elements", "seed", "speed", "dt-ratio", "rule", "precision", "damping",
              "peak_stress_Pa", "Gf_J_m2", "failed", "steps", "beams", "cpu_s", "wall_s"]
    # Runs of the knobs not measured now are kept from the previous runs.csv.
    done = set(args.knobs.split(","))
    kept = []
    if (results / "runs.csv").exists():
        with open(results / "runs.csv") as f:
            for row in csv.DictReader(f):
                if row["knob"] in done:
                    continue
                for k in ("elements", "seed", "steps", "beams"):
                    row[k] = int(row[k])
                for k in ("speed", "dt-ratio", "damping", "peak_stress_Pa", "Gf_J_m2", "cpu_s", "wall_s"):
                    row[k] = float(row[k])
                row["failed"] = row["failed"] == "True"
                kept.append(row)
    runs = sorted(kept + runs, key=lambda r: r["knob"])
    args.knobs = ",".join(sorted({r["knob"] for r in runs}))
    with open(results / "runs.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in runs:
            w.writerow({k: r[k] for k in fields})
    write_doc(args, runs)


def deviations(group, field):
    ref = group[0]
    out = []
    for r in group:
        dp = abs(r["peak_stress_Pa"] / ref["peak_stress_Pa"] - 1)
        dg = abs(r["Gf_J_m2"] / ref["Gf_J_m2"] - 1)
        out.append((r, dp, dg))
    return out


def write_doc(args, runs):
    measured = set(args.knobs.split(","))
    for name, title, knobs in SECTIONS:
        keys = [k for k in knobs if k in measured]
        if keys:
            write_section(args, runs, name, title, keys)


def write_section(args, runs, name, section_title, keys):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    img = REPO / "docs" / "img"
    img.mkdir(parents=True, exist_ok=True)
    base = dict(BASE, **KNOB_BASE.get(keys[0], {}))
    L = [f"## {section_title}\n",
         f"Generated by `{SCRIPT}` from `examples/cylinder_tension --lattice voronoi` runs (one thread each, "
         f"one at a time; do not edit this section by hand). Base setting: "
         + ", ".join(f"{k} {v}" for k, v in base.items())
         + ". Each knob varies one thing; deviations are from the knob's finest value "
         "(first row); cost is the processor time of the run. Machine: "
         f"{benchlib.cpu_model()}, {benchlib.utc_now()}. A setting is called good enough "
         f"within {100 * LIMITS[0]:.0f} % on the peak stress and {100 * LIMITS[1]:.0f} % on G_f.\n"]
    for key in keys:
        title, field, values = KNOBS[key]
        ks = [r for r in runs if r["knob"] == key]
        if not ks:
            L.append(f"### ({key}) {title}\n\nNot measured (no run succeeded).\n")
            continue
        L.append(f"### ({key}) {title}\n")
        L.append(f"| {field} | damping | peak stress (MPa) | G_f (J/m2) | failed | steps | "
                 "processor time (s) | peak deviation | G_f deviation |")
        L.append("|---|---:|---:|---:|---|---:|---:|---:|---:|")
        fig, ax = plt.subplots(figsize=(6, 4))
        recommended = []
        for damping in sorted({r["damping"] for r in ks}):
            group = [r for r in ks if r["damping"] == damping]
            dev = deviations(group, field)
            for r, dp, dg in dev:
                L.append(f"| {r[field]} | {damping} | {r['peak_stress_Pa'] / 1e6:.3f} | "
                         f"{r['Gf_J_m2']:.1f} | {'yes' if r['failed'] else 'no'} | {r['steps']} | "
                         f"{r['cpu_s']:.1f} | {100 * dp:.2f} % | {100 * dg:.2f} % |")
            pts = [(r["cpu_s"], dp, dg, r[field]) for r, dp, dg in dev[1:]]
            if pts:
                lab = f", damping {damping}" if len({r['damping'] for r in ks}) > 1 else ""
                ax.loglog([p[0] for p in pts], [max(p[1], 1e-6) for p in pts], "o-", label="peak" + lab)
                ax.loglog([p[0] for p in pts], [max(p[2], 1e-6) for p in pts], "s--", label="G_f" + lab)
                for p in pts:
                    ax.annotate(str(p[3]), (p[0], max(p[1], 1e-6)), fontsize=7)
            ok = [(r["cpu_s"], r[field]) for r, dp, dg in dev if dp <= LIMITS[0] and dg <= LIMITS[1]]
            if ok:
                recommended.append((min(ok)[1], damping))
        L.append("")
        ax.set_xlabel("processor time of the run (s)")
        ax.set_ylabel("deviation from the finest setting")
        ax.set_title(f"cylinder tension: {title}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        png = img / f"accuracy_cost_{key}.png"
        fig.savefig(png, dpi=110)
        plt.close(fig)
        L.append(f"![{title}](img/{png.name})\n")
        if recommended:
            txt = "; ".join(f"{v}" + (f" (damping {d})" if key == "e" else "") for v, d in recommended)
            L.append(f"Cheapest setting within the limits: {txt}.\n")
    begin, end = benchlib.markers(name, SCRIPT)
    benchlib.write_section(args.doc, begin, end, "\n".join(L), INTRO)
    print(f"wrote {args.doc}")


if __name__ == "__main__":
    main()
