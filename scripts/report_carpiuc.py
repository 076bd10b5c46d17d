#!/usr/bin/python3
"""Markdown tables of the Carpiuc runs (scripts/run_carpiuc.sh): one row per seed,
from RESULTS_DIR/{single,double}/s*/summary.json.

usage: report_carpiuc.py RESULTS_DIR
"""
import glob
import json
import os
import sys


def fmt(v, scale=1.0, digits=1):
    return "-" if v is None else f"{v * scale:.{digits}f}"


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = sys.argv[1]
    for notch in ("single", "double"):
        runs = sorted(glob.glob(os.path.join(root, notch, "s*", "summary.json")))
        if not runs:
            continue
        print(f"\n{notch} notch\n")
        first = json.load(open(runs[0]))
        labels = [st["label"].split(":")[0] for st in first["stages"]]
        head = ["seed", "elements", "beams", "raised", "peak F_z kN", "peak abs F_y kN", "min F_z kN",
                "first D>0.5 y, z mm", "from weak corner mm"]
        head += [f"band {l} deg" for l in labels] + ["crack N at b kN", "wall s"]
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for f in runs:
            s = json.load(open(f))
            ini = s.get("initiation", {})
            row = [str(s["options"]["seed"]), str(s["elements"]), str(s["beams"]), str(s["raised_beams"]),
                   fmt(s["peak_F_z_N"], 1e-3), fmt(s["peak_abs_F_y_N"], 1e-3), fmt(s["min_F_z_N"], 1e-3),
                   f'{fmt(ini.get("y_m"), 1e3, 0)}, {fmt(ini.get("z_m"), 1e3, 0)}',
                   fmt(ini.get("distance_to_weak_corner_m"), 1e3)]
            row += [fmt(st.get("band_angle_deg"), 1, 0) for st in s["stages"]]
            stages = s["stages"]
            row += [fmt(stages[1]["crack_axial_force_N"], 1e-3) if len(stages) > 1 else "-",
                    fmt(s["run_wall_s"], 1, 0)]
            print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
