#!/usr/bin/python3
"""Compares lammps_tension runs (docs/lammps.md).

  compare_runs.py [--reference REF_DIR] [--json OUT] RUN_DIR [RUN_DIR ...]

1. The LAMMPS runs (any rank counts) must be bit-identical: the same bytes of
   stress_strain.csv and of final_state.bin (every element's x, v, omega, q and
   every beam's damage state at the end), no inconsistent beam slot, and, for a
   run on more than one rank with a drift, atoms that migrated between ranks.
2. With --reference (lammps_tension --reference, dbm's integrator): the same
   sample steps and imposed strains, and the stress within the tolerances below,
   measured on the 300-element test case (docs/lammps.md gives the numbers).
Exit status 0 if all holds, 1 otherwise (each failure printed).
"""
import argparse
import json
import pathlib
import sys

import numpy as np

# |stress_lammps - stress_reference| / peak stress.  Measured on the test case:
# 1e-13 up to the peak, 3e-11 over the whole curve (docs/lammps.md); the two
# engines differ in the rounding of the kicks only (LAMMPS: dt/2 / m * F,
# dbm: dt/2 * (1/m) * F), which the softening after the peak amplifies.
TOL_PRE_PEAK = 1e-10
TOL_CURVE = 1e-7
TOL_PEAK_GF = 1e-8   # relative, peak stress and fracture energy
TOL_BROKEN = 0.01    # broken beams at the end, relative to the beam count


def load(d):
    d = pathlib.Path(d)
    curve = np.genfromtxt(d / "stress_strain.csv", delimiter=",", names=True)
    summary = json.loads((d / "summary.json").read_text())
    return curve, summary


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reference")
    ap.add_argument("--json", help="write the measured differences there")
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    failures = []
    measured = {}
    first = pathlib.Path(a.runs[0])
    for r in a.runs:
        r = pathlib.Path(r)
        _, s = load(r)
        if s.get("inconsistent_slots", 0) != 0:
            failures.append(f"{r}: {s['inconsistent_slots']} inconsistent beam slots")
        if s["ranks"] > 1 and s.get("drift_m_s", 0) != 0 and s.get("migrated_elements", 0) == 0:
            failures.append(f"{r}: no atom migrated between ranks: the test does not exercise migration")
        # The coupling keeps its batch of beams while the atoms do not change,
        # and rebuilds it when they do: both paths must have run.
        steps = s.get("steps", 0)
        rebuilds = s.get("batch_rebuilds")
        if rebuilds is not None and not (1 <= rebuilds < steps):
            failures.append(f"{r}: {rebuilds} batch rebuilds in {steps} steps: the kept batch was not used")
        if rebuilds is not None and s.get("migrated_elements", 0) > 0 and rebuilds < 2:
            failures.append(f"{r}: atoms migrated but the batch was built only once")
        measured[str(r)] = {"ranks": s["ranks"], "migrated_elements": s.get("migrated_elements"),
                            "ns_per_atom_step": s.get("ns_per_atom_step"), "batch_rebuilds": rebuilds}
        if r == first:
            continue
        for f in ("stress_strain.csv", "final_state.bin"):
            same = (first / f).read_bytes() == (r / f).read_bytes()
            measured[str(r)][f + " identical to " + str(first)] = same
            if not same:
                failures.append(f"{r}/{f} differs from {first}/{f} ({s['ranks']} vs "
                                f"{load(first)[1]['ranks']} ranks): not bit-identical")
    if a.reference:
        ref, rs = load(a.reference)
        cur, cs = load(first)
        if len(ref) != len(cur) or not np.array_equal(ref["step"], cur["step"]) \
                or not np.array_equal(ref["strain"], cur["strain"]):
            failures.append(f"{first} and {a.reference}: different sample steps or strains "
                            f"({len(cur)} and {len(ref)} rows)")
        else:
            peak = ref["stress_Pa"].max()
            ip = int(ref["stress_Pa"].argmax())
            d = np.abs(cur["stress_Pa"] - ref["stress_Pa"]) / peak
            m = {"pre_peak": float(d[:ip + 1].max()), "curve": float(d.max()),
                 "peak": abs(cs["peak_stress_Pa"] / rs["peak_stress_Pa"] - 1),
                 "Gf": abs(cs["Gf_J_m2"] / rs["Gf_J_m2"] - 1),
                 "broken": abs(cs["broken_beams"] - rs["broken_beams"]) / rs["beams"]}
            measured["vs_reference"] = m
            print(f"vs reference: stress difference / peak {m['pre_peak']:.3g} up to the peak, "
                  f"{m['curve']:.3g} over the curve; peak {m['peak']:.3g}, G_f {m['Gf']:.3g} relative; "
                  f"broken beams {cs['broken_beams']} vs {rs['broken_beams']}")
            for key, tol in (("pre_peak", TOL_PRE_PEAK), ("curve", TOL_CURVE), ("peak", TOL_PEAK_GF),
                             ("Gf", TOL_PEAK_GF), ("broken", TOL_BROKEN)):
                if not m[key] <= tol:
                    failures.append(f"{first} vs {a.reference}: {key} difference {m[key]:.3g} > {tol:g}")
            if cs["failed"] != rs["failed"]:
                failures.append("one run reached complete failure, the other not")
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(measured, indent=2) + "\n")
    for r in a.runs[1:]:
        print(f"{r}: {'bit-identical to ' + str(first) if not any(str(r) in f for f in failures) else 'DIFFERS'}")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
