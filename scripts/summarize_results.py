#!/usr/bin/python3
"""What the main job reproduced: one table from the runs' summary.json files, against the paper.

usage: summarize_results.py RESULTS_DIR [--readme README.md] [--doc docs/verification.md]
       (RESULTS_DIR: scripts/run.sh's results)

Prints the table and writes RESULTS_DIR/summary.md. Each row: the case, the quantity, this run's
value, the paper's value with its figure or table, the verdict, the largest energy-balance error
of the run and its plot. A case whose folder is missing is listed as not run. With --readme, the
README's generated paragraph on the main job's time is rewritten from RESULTS_DIR/main_job.json
(the runs' wall time, which run.sh writes) and this machine's CPU; with --doc, the table goes
between its markers ("main-job") in that document.

Verdicts: "agrees" within the tolerance of the row (below), "does not" outside it, "not
comparable at this size" where the paper's value is a property of a larger lattice than the run's
(a convergence or a mesh-dependence statement). The tolerances are the scatter the paper and
docs/verification.md report between seeds of one size, not a fit: peaks 10%, G_f 20% (the paper's
five seeds span 43.8-57.4 J/m^2 around 48.8), the elastic targets 2% (the calibration solves for
them), Table 3's micro parameters 10% (they depend on the lattice, which the row names).
Reads only the standard library.
"""
import datetime
import json
import math
import os
import sys

import benchlib

PEAK_TOL, GF_TOL, ELASTIC_TOL, MICRO_TOL = 0.10, 0.20, 0.02, 0.10
BALANCE_TOL = 0.02  # lattice::balance_tolerance: above it a run's results do not count


def load(root, case):
    path = os.path.join(root, case, "summary.json")
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        return json.load(f)


def within(value, target, tol):
    return "agrees" if abs(value / target - 1) <= tol else "does not"


def png(root, case, name="stress_strain.png"):
    path = os.path.join(root, case, name)
    return os.path.join(case, name) if os.path.isfile(path) else "-"


def mpa(x):
    return f"{x / 1e6:.2f} MPa"


def balance(s):
    e = s.get("max_energy_error")
    if e is None:
        return "-"
    return f"{100 * e:.2f}%" + ("" if e <= BALANCE_TOL else " BROKEN")


def size(s):
    return f"{s['elements']} elements, {1e3 * s['speed_m_s']:g} mm/s"


def rows_single_beam(root):
    s = load(root, "single_beam")
    if s is None:
        return None
    err = s["max_rel_dev_W_vs_predicted"]
    return [("single beam", "dissipated energy against eq 11's G~_f, largest relative error",
             f"{err:.1e} over {s['betas']} mixities", "0 (eq 11, Fig. 5)",
             "agrees" if err <= 1e-3 else "does not", "-", png(root, "single_beam", "single_beam.png")),
            ("single beam", "every beam broke", "yes" if s["all_broke"] else "NO", "yes (Fig. 5)",
             "agrees" if s["all_broke"] else "does not", "-", png(root, "single_beam", "single_beam.png"))]


def rows_calibration(root):
    s = load(root, "calibrate")
    if s is None:
        return None
    where = f"{s['elements']} elements, {s['lattice']} lattice"
    return [("calibration", "E_M reached", f"{s['E_macro_Pa'] / 1e9:.2f} GPa", "39.4 GPa (Table 3)",
             within(s["E_macro_Pa"], 39.4e9, ELASTIC_TOL), "-", "-"),
            ("calibration", "nu_M reached", f"{s['nu_macro']:.3f}", "0.2 (Table 3)",
             within(s["nu_macro"], 0.2, ELASTIC_TOL), "-", "-"),
            ("calibration", "r_mu found", f"{s['r_mu']:.3f} ({where})", "0.6 (Table 3)",
             within(s["r_mu"], 0.6, MICRO_TOL), "-", "-"),
            ("calibration", "E_mu found", f"{s['E_mu_Pa'] / 1e9:.1f} GPa ({where})", "189.5 GPa (Table 3)",
             within(s["E_mu_Pa"], 189.5e9, MICRO_TOL), "-", "-")]


def rows_tension(root):
    s = load(root, "cylinder_tension")
    if s is None:
        return None
    plot = png(root, "cylinder_tension")
    ended = "complete failure" if s["failed"] else f"no: stopped by {s['stop_reason'].replace('_', ' ')}"
    return [("tension", "peak stress", f"{mpa(s['peak_stress_Pa'])} ({size(s)})", "4.1 MPa (Fig. 9, Table 4; 5700)",
             within(s["peak_stress_Pa"], 4.1e6, PEAK_TOL), balance(s), plot),
            ("tension", "G_f (area under the curve)", f"{s['Gf_J_m2']:.1f} J/m^2 (input {s['G_f_I_J_m2']:g})",
             "48.8 J/m^2 (Table 4)", within(s["Gf_J_m2"], 48.8, GF_TOL), balance(s), plot),
            ("tension", "fails completely", ended, "yes (Fig. 7)",
             "agrees" if s["failed"] else "does not", balance(s), plot)]


def rows_compression(root):
    s = load(root, "cylinder_compression")
    if s is None:
        return None
    plot = png(root, "cylinder_compression")
    rows = [("compression", "peak stress, free ends", f"{mpa(s['peak_compressive_stress_Pa'])} ({size(s)})",
             "43 MPa (Fig. 16; 5700)", within(s["peak_compressive_stress_Pa"], 43e6, PEAK_TOL), balance(s), plot)]
    t = load(root, "cylinder_tension")
    if t is not None and t["peak_stress_Pa"] > 0:
        ratio = s["peak_compressive_stress_Pa"] / t["peak_stress_Pa"]
        same = t["elements"] == s["elements"] and t.get("lattice") == s.get("lattice")
        rows.append(("compression", "compression / tension peak", f"{ratio:.1f} (this job's tension run)",
                     "about 10 (section 3.3)",
                     within(ratio, 10, PEAK_TOL) if same else "not comparable at this size", balance(s), plot))
    return rows


def rows_tension_compression(root):
    s = load(root, "tension_compression")
    if s is None:
        return None
    plot = png(root, "tension_compression")
    cases = s["cases"]
    worst = max(c["max_energy_error"] for c in cases.values())
    b = {"max_energy_error": worst}
    rows = []
    if "closure" in cases:
        c = cases["closure"]
        rows.append(("tension-compression", "reloading stiffness / initial, with closure",
                     f"{c['compression_over_initial']:.2f}", "1: the initial stiffness recovered (Fig. 13)",
                     within(c["compression_over_initial"], 1.0, PEAK_TOL), balance(b), plot))
    if "no_closure" in cases:
        c = cases["no_closure"]
        ratio = c["E_compression_Pa"] / c["E_unloading_Pa"] if c["E_unloading_Pa"] > 0 else math.nan
        rows.append(("tension-compression", "reloading / unloading stiffness, without closure",
                     f"{ratio:.2f} (reloading {c['compression_over_initial']:.2f} of initial)",
                     "1: the damaged stiffness kept (section 3.3)",
                     within(ratio, 1.0, PEAK_TOL) if math.isfinite(ratio) else "does not", balance(b), plot))
    return rows


def rows_convergence(root):
    s = load(root, "convergence")
    if s is None:
        return None
    plot = png(root, "convergence")
    b = {"max_energy_error": max(z["max_energy_error"] for z in s["sizes"])}
    rows = []
    for z in s["sizes"]:
        p, g = z["peak_stress_Pa"], z["Gf_J_m2"]
        rows.append(("convergence", f"peak and G_f at {z['elements']} elements ({z['seeds']} seeds)",
                     f"{mpa(p['mean'])} (sd {p['std'] / 1e6:.2f}), {g['mean']:.0f} J/m^2",
                     "4.1 MPa, 48.8 J/m^2 from 5700 on (Fig. 10-11)",
                     "not comparable at this size" if z["elements"] < 5700 else within(p["mean"], 4.1e6, PEAK_TOL),
                     balance(b), plot))
    rows.append(("convergence", "every run failed completely", "yes" if s["all_failed"] else "no",
                 "yes (Fig. 10)", "agrees" if s["all_failed"] else "does not", balance(b), plot))
    return rows


def rows_plate(root):
    s = load(root, "carpiuc")
    if s is None:
        return None
    stages = s["stages"]
    names = "".join(st["label"].split(":")[0] for st in stages)
    cracked = [st for st in stages if st.get("new_damaged_beams", 0) > 0]
    return [("single-notch plate", "loading stages reached; with new damage",
             f"{len(stages)} ({names}); {len(cracked)}", "4 (a-d), the crack growing in each (Fig. 25)",
             "agrees" if len(stages) >= 4 and len(cracked) >= 4 else "does not", balance(s),
             png(root, "carpiuc", "forces.png"))]


CASES = [("single_beam", rows_single_beam), ("calibrate", rows_calibration), ("cylinder_tension", rows_tension),
         ("cylinder_compression", rows_compression), ("tension_compression", rows_tension_compression),
         ("convergence", rows_convergence), ("carpiuc", rows_plate)]
HEADER = ("case", "quantity", "this run", "paper", "verdict", "energy balance error", "plot")


def table(root):
    rows = []
    for case, rows_of in CASES:
        got = rows_of(root)
        rows += got if got is not None else [(case, "-", "not run", "-", "-", "-", "-")]
    return rows


def markdown(rows, links=True):
    out = ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    for r in rows:
        cells = list(r)
        if links and cells[-1] != "-":
            cells[-1] = f"[{os.path.basename(cells[-1])}]({cells[-1]})"
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


def terminal(rows):
    shown = [HEADER[:5] + (HEADER[6],)] + [r[:5] + (r[6],) for r in rows]
    widths = [max(len(r[k]) for r in shown) for k in range(len(shown[0]))]
    line = lambda r: "  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip()  # noqa: E731
    return "\n".join([line(shown[0]), line(tuple("-" * w for w in widths))] + [line(r) for r in shown[1:]])


def job_time(root):
    """The main job's runs' wall time in one sentence, or None without run.sh's record."""
    path = os.path.join(root, "main_job.json")
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        job = json.load(f)
    cpus, cores, _ = benchlib.core_count()
    return (f"The main job's runs took {job['runs_wall_s']} s (builds excluded) on {benchlib.cpu_model()}, "
            f"{cpus} CPUs, {benchlib.vector_width()}, {job['threads']} threads "
            f"({datetime.date.fromtimestamp(os.path.getmtime(path)).isoformat()}).")


def main(argv):
    targets = {}
    while len(argv) >= 4 and argv[-2] in ("--readme", "--doc"):
        targets[argv[-2]] = argv[-1]
        argv = argv[:-2]
    readme, doc_path = targets.get("--readme"), targets.get("--doc")
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        sys.exit(__doc__.split("\n\n")[1])
    root = argv[1]
    rows = table(root)
    took = job_time(root)
    doc = ["# What the main job reproduced", "",
           "Written by scripts/summarize_results.py from the runs' summary.json files. Verdicts: within 10% "
           "of the paper's peaks, 20% of its G_f, 2% of the elastic targets, 10% of Table 3's micro "
           "parameters; \"not comparable at this size\" where the paper's value belongs to a larger lattice.",
           "", markdown(rows), ""] + ([took, ""] if took else [])
    path = os.path.join(root, "summary.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(doc))
    os.replace(path + ".tmp", path)
    print(terminal(rows))
    if took:
        print(f"\n{took}")
    if readme:
        if not took:
            sys.exit(f"summarize_results.py: no {os.path.join(root, 'main_job.json')} to time the README's paragraph")
        begin, end = benchlib.markers("main-job-time", "scripts/summarize_results.py")
        benchlib.write_section(readme, begin, end, took, "")
    if doc_path:
        begin, end = benchlib.markers("main-job", "scripts/summarize_results.py")
        benchlib.write_section(doc_path, begin, end, markdown(rows, links=False) + ("\n\n" + took if took else ""), "")
    print(f"\nThis table, with the energy balance and links to the plots: {os.path.abspath(path)}")
    print(f"Results (CSV, summary.json, PNG, VTK) are in {os.path.abspath(root)}/:")
    for case, _ in CASES + [("specimen", None)]:
        if os.path.isdir(os.path.join(root, case)):
            print(f"  {case}/")


if __name__ == "__main__":
    main(sys.argv)
