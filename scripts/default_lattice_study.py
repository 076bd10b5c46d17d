#!/usr/bin/python3
"""The cylinder on the default (packed-sphere) lattice, compression or tension: peaks, G_f,
the ends, alpha, the element count, the speed and the contacts between unbonded elements
(paper Fig. 9-11, 16, 19).

Runs build/examples/cylinder_SCENE once per (elements, seed, ends, alpha, contacts, speed,
dt ratio), one run at a time with --threads T, keeps one CSV row per run
(docs/data/packed_SCENE.csv; rows of an earlier run of the script are kept, and a case it
already holds is not run again), and writes the table, with the mean and range of the seeds
of each case, between the markers packed-SCENE of docs/verification.md; from both scenes'
CSVs it also writes that file's summary on the default lattice, docs/performance.md's time
to solution and docs/img/default_SCENE.png. The wall time of a
row is the program's run (set-up and calibration included, build excluded); rows measured
while the machine was shared are not timings, so the script records the load average before
each run.

  scripts/default_lattice_study.py compression --elements 5700 --seeds 1 2 3 --alphas 8 16 \
      --speed 0.0125 --dt-ratio 0.3
  scripts/default_lattice_study.py compression ... --contacts on off      # both, for the overlaps
  scripts/default_lattice_study.py tension --elements 5700 --seeds 1 2 3 4 5 --speed 0.0016
  scripts/default_lattice_study.py compression --table-only               # the table from the CSV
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

ROOT = pathlib.Path(__file__).resolve().parents[1]
FIELDS = ["elements", "seed", "ends", "alpha", "contacts", "speed_m_s", "dt_ratio", "peak_MPa", "peak_strain",
          "end_strain", "Gf_J_m2", "stop_reason", "pairs_at_peak", "overlap_at_peak", "pairs_at_end", "overlap_at_end",
          "largest_overlap", "max_energy_error", "E_mu_Pa", "r_mu", "wall_s", "load_before", "curve"]
KEY = ("elements", "seed", "ends", "alpha", "contacts", "speed_m_s", "dt_ratio")


def key_of(row):
    return tuple(str(row[k]) for k in KEY)


def run_one(scene, exe, out, n, seed, ends, alpha, contacts, speed, ratio, threads):
    d = out / f"n{n}_s{seed}_{ends}_a{alpha:g}_c{contacts}_v{speed:g}_r{ratio:g}"
    cmd = [str(exe), "--elements", str(n), "--seed", str(seed), "--alpha", f"{alpha:g}", "--contacts", contacts,
           "--speed", f"{speed:g}", "--dt-ratio", f"{ratio:g}", "--threads", str(threads), "--out", str(d)]
    if scene == "compression":
        cmd += ["--ends", ends]
    load = os.getloadavg()[0]
    t0 = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        sys.exit(f"default_lattice_study.py: {' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}")
    s = json.loads((d / "summary.json").read_text())
    c = s["contacts"]
    peak, strain = (("peak_compressive_stress_Pa", "peak_compressive_strain") if scene == "compression"
                    else ("peak_stress_Pa", "peak_strain"))
    return {"elements": n, "seed": seed, "ends": ends, "alpha": f"{alpha:g}", "contacts": contacts,
            "speed_m_s": f"{speed:g}", "dt_ratio": f"{ratio:g}", "peak_MPa": f"{s[peak] / 1e6:.2f}",
            "peak_strain": f"{s[strain]:.4g}", "Gf_J_m2": f"{s['Gf_J_m2']:.1f}" if scene == "tension" else "",
            "stop_reason": s["stop_reason"],
            "pairs_at_peak": c["at_peak"]["pairs"], "overlap_at_peak": f"{c['at_peak']['largest_overlap_mean_radii']:.3g}",
            "pairs_at_end": c["at_end"]["pairs"], "overlap_at_end": f"{c['at_end']['largest_overlap_mean_radii']:.3g}",
            "largest_overlap": f"{c['largest_overlap_mean_radii']:.3g}",
            "max_energy_error": f"{s['max_energy_error']:.2g}", "E_mu_Pa": f"{s['E_mu_Pa']:.4g}",
            "r_mu": f"{s['r_mu']:.4f}", "wall_s": f"{time.time() - t0:.0f}", "load_before": f"{load:.2f}",
            "curve": str(d / "stress_strain.csv"), "end_strain": end_strain(d / "stress_strain.csv")}


def end_strain(path):
    """|strain| of a run's last curve point ('' without its CSV)."""
    path = pathlib.Path(path)
    if not path.is_file():
        return ""
    last = None
    for last in csv.DictReader(open(path)):
        pass
    return f"{abs(float(last['strain'])):.4g}" if last else ""


def table(scene, rows):
    gf = scene == "tension"
    head = ("| elements | seed | ends | alpha | contacts | speed (mm/s) | dt / dt_crit | peak (MPa) |"
            + (" G_f (J/m^2) |" if gf else "") +
            " ended by | at strain |"
            " unbonded pairs overlapping at the peak, at the end | largest overlap (mean radii) "
            "| balance error | run (s) |")
    out = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in sorted(rows, key=lambda r: (int(r["elements"]), r["ends"], r["contacts"], float(r["alpha"]),
                                         float(r["speed_m_s"]), int(r["seed"]))):
        out.append(f"| {r['elements']} | {r['seed']} | {r['ends']} | {r['alpha']} | {r['contacts']} "
                   f"| {1e3 * float(r['speed_m_s']):g} | {r['dt_ratio']} | {r['peak_MPa']} |"
                   + (f" {r['Gf_J_m2']} |" if gf else "") +
                   f" {r['stop_reason'].replace('_', ' ')} | {r.get('end_strain') or '-'} "
                   f"| {r['pairs_at_peak']}, {r['pairs_at_end']} "
                   f"| {r['largest_overlap']} | {100 * float(r['max_energy_error']):.2f}% | {r['wall_s']} |")
    groups = {}
    for r in rows:
        groups.setdefault((int(r["elements"]), r["ends"], r["alpha"], r["contacts"], r["speed_m_s"], r["dt_ratio"]),
                          []).append(r)
    out.append("")
    for (n, ends, alpha, contacts, speed, ratio), g in sorted(groups.items()):
        if len(g) < 2:
            continue
        peaks = [float(r["peak_MPa"]) for r in g]
        line = (f"- {n} elements, {ends} ends, alpha {alpha}, contacts {contacts}, {1e3 * float(speed):g} mm/s, "
                f"{len(g)} seeds: peak {statistics.mean(peaks):.2f} MPa ({min(peaks):.2f} to {max(peaks):.2f})")
        if gf:
            gfs = [float(r["Gf_J_m2"]) for r in g]
            line += f", G_f {statistics.mean(gfs):.1f} J/m^2 ({min(gfs):.1f} to {max(gfs):.1f})"
        walls = [int(r["wall_s"]) for r in g]
        out.append(line + f", runs {min(walls)} to {max(walls)} s.")
    return "\n".join(out)


# The targets of the default lattice at 5700 elements (docs/decisions/default-lattice.md):
# tension 4.1 +- 0.4 MPa and G_f 48.8 +- 10 J/m^2 (five seeds, 1.6 mm/s), compression with
# free ends 43 +- 4 MPa (three seeds, 12.5 mm/s), f_c / f_t in [9, 11.5], no unbonded pair
# overlapping by more than 0.1 mean radius with contacts on, the energy balance within 2%.
TENSION_PEAK, TENSION_GF, COMPRESSION_PEAK, RATIO, OVERLAP, BALANCE = (4.1, 0.4), (48.8, 10), (43, 4), (9, 11.5), 0.1, 0.02


def select(rows, **want):
    return [r for r in rows if all(str(r[k]) == str(v) for k, v in want.items())]


def mean_range(values, fmt):
    if not values:
        return None
    return (f"{statistics.mean(values):{fmt}}" + (f" ({min(values):{fmt}} to {max(values):{fmt}})"
                                                  if len(values) > 1 else ""))


def verdict(ok):
    return "yes" if ok else "**no**"


NOT_RERUN = "not rerun on the default lattice"


def summary(tension, compression):
    """The summary table of docs/verification.md: the paper's value, the default lattice's."""
    t5 = select(tension, elements=5700, alpha=8, contacts="on", speed_m_s="0.0016")
    c5 = select(compression, elements=5700, ends="free", alpha=8, contacts="on", speed_m_s="0.0125")
    k5 = select(compression, elements=5700, ends="clamped", alpha=8, contacts="on", speed_m_s="0.0125")
    rows = []

    def add(test, paper, ours, ok):
        rows.append(f"| {test} | {paper} | {ours} | {ok} |")

    tp = [float(r["peak_MPa"]) for r in t5]
    tg = [float(r["Gf_J_m2"]) for r in t5]
    if t5:
        n = f"5700 elements, 1.6 mm/s, {len(t5)} seeds"
        add("tension peak (Fig. 7, 9)", "4.1 MPa", f"{mean_range(tp, '.2f')} MPa ({n})",
            verdict(abs(statistics.mean(tp) - TENSION_PEAK[0]) <= TENSION_PEAK[1]))
        add("dissipated G_f (Table 4), input 50 J/m^2", "48.8 J/m^2 (43.8 to 57.4)",
            f"{mean_range(tg, '.1f')} J/m^2 ({n})",
            verdict(abs(statistics.mean(tg) - TENSION_GF[0]) <= TENSION_GF[1]))
        failed = sum(r["stop_reason"] == "complete_failure" for r in t5)
        add("failure in tension (Fig. 7)", "a sudden drop to zero", f"complete failure in {failed} of {len(t5)} runs",
            verdict(failed == len(t5)))
    else:
        add("tension at 5700 elements (Fig. 7, 9, Table 4)", "4.1 MPa, 48.8 J/m^2", NOT_RERUN, "-")
    for r in select(tension, elements=5700, alpha=8, contacts="off", speed_m_s="0.0016"):
        base = select(t5, seed=r["seed"])
        if base:
            b = base[0]
            add("contacts in tension (not in the paper)", "-",
                f"seed {r['seed']} without contacts: peak {r['peak_MPa']} MPa, G_f {r['Gf_J_m2']} J/m^2, "
                f"unbonded overlap {r['largest_overlap']} mean radii; with: {b['peak_MPa']} MPa, {b['Gf_J_m2']} J/m^2, "
                f"{b['largest_overlap']}",
                verdict(abs(float(r["Gf_J_m2"]) - float(b["Gf_J_m2"])) <= 0.5 * (max(tg) - min(tg)) and
                        abs(float(r["peak_MPa"]) - float(b["peak_MPa"])) <= 0.5 * (max(tp) - min(tp))) +
                " (a change within half the seeds' range)")
    for r in select(tension, elements=5700, contacts="on", speed_m_s="0.0016"):
        if r["alpha"] != "8":
            base = select(t5, seed=r["seed"])
            if base:
                add("alpha in tension (Fig. 12)", "no influence",
                    f"seed {r['seed']}: peak {base[0]['peak_MPa']} MPa at alpha 8, {r['peak_MPa']} at alpha {r['alpha']}",
                    verdict(min(tp) <= float(r["peak_MPa"]) <= max(tp)) + " (within the seeds' range)")
    for speed in sorted({r["speed_m_s"] for r in select(tension, elements=1700, alpha=8, contacts="on")}, key=float,
                        reverse=True):
        g = select(tension, elements=1700, alpha=8, contacts="on", speed_m_s=speed)
        add(f"tension at 1700 elements (the main job's size), {1e3 * float(speed):g} mm/s", "4.1 MPa, 48.8 J/m^2 at 5700",
            f"peak {mean_range([float(r['peak_MPa']) for r in g], '.2f')} MPa, G_f "
            f"{mean_range([float(r['Gf_J_m2']) for r in g], '.1f')} J/m^2 ({len(g)} seeds), complete failure in "
            f"{sum(r['stop_reason'] == 'complete_failure' for r in g)}", "not comparable at this size")
    cp = [float(r["peak_MPa"]) for r in c5]
    if c5:
        add("compression peak, free ends (Fig. 16)", "43 MPa",
            f"{mean_range(cp, '.2f')} MPa (5700 elements, 12.5 mm/s, {len(c5)} seeds, contacts on)",
            verdict(abs(statistics.mean(cp) - COMPRESSION_PEAK[0]) <= COMPRESSION_PEAK[1]))
    else:
        add("compression peak, free ends (Fig. 16)", "43 MPa", NOT_RERUN, "-")
    for r in select(compression, elements=5700, ends="free", alpha=8, contacts="on", speed_m_s="0.0016"):
        add("compression peak at the paper's speed (Fig. 16)", "43 MPa",
            f"{r['peak_MPa']} MPa (5700 elements, 1.6 mm/s, seed {r['seed']}, ended by {r['stop_reason'].replace('_', ' ')})",
            verdict(abs(float(r["peak_MPa"]) - COMPRESSION_PEAK[0]) <= COMPRESSION_PEAK[1]))
    if cp and tp:
        ratio = statistics.mean(cp) / statistics.mean(tp)
        add("compression / tension (section 3.3)", "about 10", f"{ratio:.1f} (the means above)",
            verdict(RATIO[0] <= ratio <= RATIO[1]))
    kp = [float(r["peak_MPa"]) for r in k5]
    if kp and cp:
        add("clamped peak higher than free (Fig. 16)", "yes",
            f"{mean_range(kp, '.2f')} MPa clamped, {len(k5)} seed{'s' if len(k5) > 1 else ''}: {statistics.mean(kp) / statistics.mean(cp):.2f} x free",
            verdict(statistics.mean(kp) > statistics.mean(cp)))
    alphas = sorted(((float(r["alpha"]), float(r["peak_MPa"])) for r in
                     select(compression, elements=5700, ends="free", contacts="on", speed_m_s="0.0125", seed=1)))
    if len(alphas) > 2:
        rising = all(b[1] > a[1] for a, b in zip(alphas, alphas[1:]))
        add("alpha in compression (Fig. 19)", "strong influence, the peak rising with alpha",
            ", ".join(f"{p:.1f}" for _, p in alphas) + " MPa for alpha " + ", ".join(f"{a:g}" for a, _ in alphas) +
            " (5700 elements, seed 1, free ends)", verdict(rising))
    else:
        add("alpha in compression (Fig. 19)", "strong influence", NOT_RERUN, "-")
    for ends in ("free", "clamped"):
        g = [float(r["peak_MPa"]) for r in select(compression, elements=1700, ends=ends, alpha=8, contacts="on",
                                                   speed_m_s="0.0125")]
        if g:
            add(f"compression peak at 1700 elements, {ends} ends", "43 MPa at 5700",
                f"{mean_range(g, '.2f')} MPa ({len(g)} seeds, 12.5 mm/s)", "not comparable at this size")
    five = t5 + c5 + k5
    if five:
        e = [float(r["E_mu_Pa"]) / 1e9 for r in five]
        rm = [float(r["r_mu"]) for r in five]
        add("micro parameters (Table 3)", "r_mu 0.6, E_mu 189.5 GPa",
            f"r_mu {mean_range(rm, '.3f')}, E_mu {mean_range(e, '.1f')} GPa (calibrated at set-up, 5700 elements, "
            f"{len({r['seed'] for r in five})} seeds)",
            verdict(abs(statistics.mean(rm) / 0.6 - 1) <= 0.1 and abs(statistics.mean(e) / 189.5 - 1) <= 0.1) +
            " (within 10%)")
    with_c = [r for r in tension + compression if r["contacts"] == "on"]
    without = [r for r in tension + compression if r not in with_c]
    if with_c:
        big = max(float(r["largest_overlap"]) for r in with_c)
        add("no interpenetration of unbonded elements (section 2.4: DEM contact)", "-",
            f"largest overlap {big:.3g} mean radii over {len(with_c)} runs with contacts"
            + (f"; without contacts {max(float(r['largest_overlap']) for r in without):.3g} ({len(without)} runs)"
               if without else ""), verdict(big <= OVERLAP) + " (<= 0.1)")
    allr = tension + compression
    if allr:
        worst = max(float(r["max_energy_error"]) for r in allr)
        add("energy balance (not in the paper)", "-", f"largest error {100 * worst:.2f}% over {len(allr)} runs",
            verdict(worst <= BALANCE) + " (<= 2%)")
    for test, paper, where in [
            ("damage localised in a plane normal to the load (Fig. 8)", "yes, at a random height", "section 7"),
            ("convergence (Fig. 10-11)", "G_f converged from 13000, the peak from 20000 elements",
             "section 7, with one calibration per size"),
            ("unilateral effect (Fig. 13)", "stiffness restored with closure",
             "the main job's quick run above, at 600 elements"),
            ("Carpiuc plates (Fig. 24-27)", "crack paths", "section 6, on the Voronoi lattice: no packed plate builder")]:
        add(test, paper, f"{NOT_RERUN} ({where})", "-")
    head = "| test | paper | default lattice (packed spheres, protected ends, calibrated at set-up) | agrees? |"
    return "\n".join([head, "|---|---|---|---|"] + rows)


def time_to_solution(tension, compression):
    """The default lattice's runs' wall times, for docs/performance.md."""
    out = ["| scene | runs | wall time per run (s): median (range) | target | load average before (range) |",
           "|---|---|---|---|---|"]
    for name, rows, target in [
            ("tension to complete failure, 5700 elements, 1.6 mm/s, contacts on",
             select(tension, elements=5700, alpha=8, contacts="on", speed_m_s="0.0016"), "180 s"),
            ("compression through its softening, 5700 elements, free ends, 12.5 mm/s, contacts on",
             select(compression, elements=5700, alpha=8, contacts="on", ends="free", speed_m_s="0.0125"), "300 s"),
            ("compression through its softening, 5700 elements, clamped ends, 12.5 mm/s, contacts on",
             select(compression, elements=5700, alpha=8, contacts="on", ends="clamped", speed_m_s="0.0125"), "300 s"),
            ("compression through its softening, 5700 elements, free ends, 1.6 mm/s, contacts on",
             select(compression, elements=5700, alpha=8, contacts="on", ends="free", speed_m_s="0.0016"), "-")]:
        if not rows:
            continue
        w = [int(r["wall_s"]) for r in rows]
        ld = [float(r["load_before"]) for r in rows if r.get("load_before")]
        out.append(f"| {name} | {len(rows)} | {statistics.median(w):.0f} ({min(w)} to {max(w)}) | {target} | "
                   + (f"{min(ld):.2f} to {max(ld):.2f}" if ld else "-") + " |")
    return "\n".join(out)


def curve(row):
    """(strain, stress in MPa) of a row's run, both positive in compression; None if its CSV is gone."""
    path = pathlib.Path(row.get("curve") or "")
    if not path.is_file():
        return None
    pts = [(abs(float(r["strain"])), abs(float(r["stress_Pa"])) / 1e6) for r in csv.DictReader(open(path))]
    return [p[0] for p in pts], [p[1] for p in pts]


def plot(scene, rows, png):
    """The runs' curves (paper Fig. 9 in tension; Fig. 16 and 19 in compression) into png, from the CSVs
    the runs wrote; runs whose CSV is gone are left out, and nothing is written without any."""
    try:
        import matplotlib
    except ImportError:
        print("default_lattice_study.py: no matplotlib (Debian's python3-matplotlib): no PNG", file=sys.stderr)
        return False
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    comp = scene == "compression"
    panels = []
    if comp:
        base = select(rows, elements=5700, alpha=8, speed_m_s="0.0125")
        panels.append(("Fig. 16: free and clamped ends, 5700 elements, 12.5 mm/s",
                       [(r, f"{r['ends']}, seed {r['seed']}" + (", no contacts" if r["contacts"] == "off" else ""))
                        for r in sorted(base, key=lambda r: (r["ends"], r["contacts"] == "off", int(r["seed"])))],
                       (43, "paper f_c 43 MPa")))
        al = sorted(select(rows, elements=5700, ends="free", contacts="on", speed_m_s="0.0125", seed=1),
                    key=lambda r: float(r["alpha"]))
        panels.append(("Fig. 19: alpha, free ends, seed 1", [(r, f"alpha {r['alpha']}") for r in al], None))
    else:
        t = select(rows, elements=5700, alpha=8, contacts="on", speed_m_s="0.0016")
        panels.append(("Fig. 9: 5700 elements, 1.6 mm/s", [(r, f"seed {r['seed']}") for r in
                                                            sorted(t, key=lambda r: int(r["seed"]))],
                       (4.1, "paper f_t 4.1 MPa")))
    panels = [(title, [(c, label) for c, label in ((curve(r), label) for r, label in runs) if c], paper)
              for title, runs, paper in panels]
    panels = [p for p in panels if p[1]]
    if not panels:
        return False
    fig, axes = plt.subplots(1, len(panels), figsize=(6.4 * len(panels), 4.6), squeeze=False)
    for ax, (title, runs, paper) in zip(axes[0], panels):
        for (x, y), label in runs:
            ax.plot([1e3 * v for v in x], y, lw=1.2, label=label, ls="--" if "no contacts" in label else "-")
        if paper:
            ax.axhline(paper[0], color="k", ls=":", lw=1, label=paper[1])
        ax.set_xlabel(("compressive " if comp else "") + "strain (10^-3)")
        ax.set_ylabel(("compressive " if comp else "") + "stress (MPa)")
        ax.set_title(title, fontsize=10)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"Cylinder in {scene}, default lattice (packed spheres, protected ends)", fontsize=11)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", choices=["compression", "tension"])
    ap.add_argument("--build", default="build")
    ap.add_argument("--elements", type=int, nargs="+", default=[5700])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1])
    ap.add_argument("--ends", nargs="+", default=["free"], choices=["free", "clamped"],
                    help="compression only (tension is driven by its end groups)")
    ap.add_argument("--alphas", type=float, nargs="+", default=[8.0])
    ap.add_argument("--contacts", nargs="+", default=["on"], choices=["on", "off"])
    ap.add_argument("--speed", type=float, default=None, help="m/s (default 0.0125 compression, 0.0016 tension)")
    ap.add_argument("--dt-ratio", type=float, default=None, help="dt / dt_crit (default 0.3 compression, 0.5 tension)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default=None, help="the runs' folders (default results/packed_SCENE)")
    ap.add_argument("--csv", default=None, help="default docs/data/packed_SCENE.csv")
    ap.add_argument("--doc", default=str(ROOT / "docs" / "verification.md"))
    ap.add_argument("--performance", default=str(ROOT / "docs" / "performance.md"))
    ap.add_argument("--table-only", action="store_true", help="run nothing: the table from the CSV")
    a = ap.parse_args()
    comp = a.scene == "compression"
    speed = a.speed if a.speed is not None else (0.0125 if comp else 0.0016)
    ratio = a.dt_ratio if a.dt_ratio is not None else (0.3 if comp else 0.5)
    out = pathlib.Path(a.out or f"results/packed_{a.scene}")
    exe = pathlib.Path(a.build) / "examples" / f"cylinder_{a.scene}"
    path = pathlib.Path(a.csv or ROOT / "docs" / "data" / f"packed_{a.scene}.csv")
    rows = list(csv.DictReader(open(path))) if path.exists() else []
    done = {key_of(r) for r in rows}
    for n in a.elements:
        for ends in (a.ends if comp else ["free"]):
            for contacts in a.contacts:
                for alpha in a.alphas:
                    for seed in a.seeds:
                        probe = {"elements": n, "seed": seed, "ends": ends, "alpha": f"{alpha:g}",
                                 "contacts": contacts, "speed_m_s": f"{speed:g}", "dt_ratio": f"{ratio:g}"}
                        if a.table_only or key_of(probe) in done:
                            continue
                        out.mkdir(parents=True, exist_ok=True)
                        row = run_one(a.scene, exe, out, n, seed, ends, alpha, contacts, speed, ratio, a.threads)
                        print(" ".join(f"{k}={row[k]}" for k in FIELDS), flush=True)
                        rows.append(row)
                        done.add(key_of(row))
                        with open(str(path) + ".tmp", "w", newline="") as f:
                            w = csv.DictWriter(f, fieldnames=FIELDS, restval="")
                            w.writeheader()
                            w.writerows(rows)
                        os.replace(str(path) + ".tmp", path)
    me = "scripts/default_lattice_study.py"
    machine = f"{benchlib.cpu_model()}, {benchlib.vector_width()}"
    benchlib.write_section(a.doc, *benchlib.markers(f"packed-{a.scene}", me), table(a.scene, rows) +
                           f"\n\nRuns on {machine}, {a.threads} threads; `docs/data/{path.name}` holds the rows "
                           "(with the load average before each run).\n", "")
    both = {a.scene: rows}
    other = "tension" if comp else "compression"
    other_csv = path.parent / f"packed_{other}.csv"
    both[other] = list(csv.DictReader(open(other_csv))) if other_csv.exists() else []
    benchlib.write_section(a.doc, *benchlib.markers("default-summary", me),
                           summary(both["tension"], both["compression"]) + "\n", "")
    benchlib.write_section(a.performance, *benchlib.markers("default-lattice-time", me),
                           time_to_solution(both["tension"], both["compression"]) +
                           f"\n\n{machine}, {a.threads} threads, set-up and calibration included.\n", "")
    png = ROOT / "docs" / "img" / f"default_{a.scene}.png"
    if plot(a.scene, rows, png):
        print(f"wrote {png}")
    print(f"wrote {path}, the tables in {a.doc} and {a.performance}")


if __name__ == "__main__":
    main()
