#!/usr/bin/python3
"""Where the tensile damage band sits: for each run directory of cylinder_tension,
the height histogram of the broken beams of its last damage snapshot
(damage_<k>.csv), its mode and the mode's distance from the nearer end face.

usage: band_height.py RUN_DIR [RUN_DIR ...]     (standard library only)

Used by docs/verification.md (section 1, "Where the band forms") to compare
end groups of different depths (cylinder_tension --end-depth).
"""
import csv
import glob
import json
import os
import sys

LENGTH = 0.070
BIN = 0.002  # m


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print("| run | end depth (min distances) | broken beams | mode of their height (mm) | from the nearer end face (mm) | share within 10 mm of an end face |")
    print("|---|---:|---:|---:|---:|---:|")
    for d in sys.argv[1:]:
        snaps = sorted(glob.glob(os.path.join(d, "damage_*.csv")),
                       key=lambda p: int(p.rsplit("_", 1)[1].split(".")[0]))
        if not snaps:
            print(f"| {d} | - | no damage snapshot | | | |")
            continue
        z = [float(r["z_m"]) for r in csv.DictReader(open(snaps[-1])) if r["broken"] == "1"]
        depth = "-"
        s = os.path.join(d, "summary.json")
        if os.path.exists(s):
            depth = json.load(open(s)).get("end_depth", 1)
        if not z:
            print(f"| {d} | {depth} | 0 | | | |")
            continue
        bins = [0] * (int(LENGTH / BIN) + 1)
        for v in z:
            bins[min(max(int(v / BIN), 0), len(bins) - 1)] += 1
        k = max(range(len(bins)), key=bins.__getitem__)
        mode = (k + 0.5) * BIN
        near = sum(1 for v in z if v < 0.010 or v > LENGTH - 0.010) / len(z)
        print(f"| {d} | {depth} | {len(z)} | {1e3 * mode:.0f} | {1e3 * min(mode, LENGTH - mode):.0f} | {100 * near:.0f} % |")


if __name__ == "__main__":
    main()
