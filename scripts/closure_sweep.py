#!/usr/bin/env python3
"""Compression peaks against the time step, free and clamped ends, with the
default (energy-consistent) closure: the runs behind the table of
docs/verification.md, "Compression and the time step".

Runs build/examples/cylinder_compression on the Voronoi lattice without contacts
(--lattice voronoi --contacts off: the documented sweeps' settings, not the program's
defaults) for every (ends, speed, dt ratio, seed, perturbation), two runs at a time
(one thread each), and writes OUT/closure_sweep.csv and a Markdown table
(OUT/closure_sweep.md) with the peak, the largest energy-balance error and the spread
of the peak between dt ratios.

--perturb EPS... reruns each case with E_mu x (1 + EPS): a change far below anything
physical (1e-12 moves the elastic response by 1e-12), which measures how far the peak
of one run is reproducible at all, i.e. the floor below which a difference between time
steps says nothing. --seeds gives the same comparison on other lattices. --previous CSV takes
the cases an earlier sweep measured from its CSV, so that a sweep grows by seeds without
rerunning them; its rows are taken as they are, so it belongs with the program version (and
calibration) that wrote them: after a change of the model, rerun instead.

  scripts/closure_sweep.py --build build-rel --elements 600 --out results/closure_sweep
  scripts/closure_sweep.py --build build-rel --ends free --ratios 0.05 0.3 \
      --seeds 1 2 3 --perturb 0 1e-12 2e-12 --out results/closure_noise
"""
import argparse
import concurrent.futures
import csv
import itertools
import json
import pathlib
import platform
import re
import statistics
import subprocess


# How far the peak may move between 0.05 and 0.3 dt_crit (the closure's acceptance target).
TARGET_PERCENT = {"free": 1.0, "clamped": 3.0}


def default_e_mu(exe):
    """The program's own default --E-mu, read from its --help: a perturbation of 1e-12 must be
    relative to the modulus the unperturbed runs use, not to a copy of it here."""
    text = subprocess.run([str(exe), "--help"], check=True, capture_output=True, text=True).stdout
    m = re.search(r"--E-mu FLOAT:POSITIVE=(\S+)", text)
    if not m:
        raise SystemExit(f"{exe} --help gives no default --E-mu")
    return float(m.group(1))


def case_key(ends, speed, ratio, seed, eps):
    return (ends, float(speed), float(ratio), int(seed), float(eps))


def parse_cell(text):
    """A value of this script's own CSV back to what it was: the csv module wrote bools as
    True/False, ints without a point and floats by repr (always with a point or an exponent)."""
    if text in ("True", "False"):
        return text == "True"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def read_previous(path, elements):
    """{case key: row} of an earlier sweep's CSV (its own output, or the copy kept under docs/img),
    so that a sweep can grow by seeds without its earlier runs' directories; rows of another
    lattice size are refused."""
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            row = {k: parse_cell(v) for k, v in r.items()}
            if row["elements"] != elements:
                raise SystemExit(f"{path}: a row of {row['elements']} elements, this sweep has {elements}")
            rows[case_key(row["ends"], row["speed_m_s"], row["dt_ratio"], row["seed"], row["E_mu_perturbation"])] = row
    return rows


def run_one(exe, out, elements, e_mu, ends, speed, ratio, seed, eps, previous=None):
    d = out / (f"{ends}_{speed:g}_{ratio:g}" + (f"_s{seed}" if seed != 1 else "") + (f"_p{eps:g}" if eps else ""))
    done = (d / "summary.json").exists()  # an interrupted sweep resumes where it stopped
    key = case_key(ends, speed, ratio, seed, eps)
    if not done and previous and key in previous:
        return previous[key]  # measured by an earlier sweep, kept in its CSV
    cmd = [str(exe), "--elements", str(elements), "--seed", str(seed), "--ends", ends, "--speed", str(speed),
           "--dt-ratio", str(ratio), "--lattice", "voronoi", "--contacts", "off", "--threads", "1", "--out", str(d)]
    if eps:
        cmd += ["--E-mu", repr(e_mu * (1 + eps))]
    if not done:
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    s = json.loads((d / "summary.json").read_text())
    return {"ends": ends, "speed_m_s": speed, "dt_ratio": ratio, "seed": seed, "E_mu_perturbation": eps,
            "elements": s["elements"],
            "peak_MPa": s["peak_compressive_stress_Pa"] / 1e6, "peak_strain": s["peak_compressive_strain"],
            "completed": s["completed"], "max_energy_error": s["max_energy_error"],
            "balance_holds": s["energy_balance_holds"], "steps": s["steps"], "wall_s": s["run_wall_s"]}


def peaks_by_cell(rows, ends, speed):
    """{(seed, dt ratio): [peak of each perturbed run, in --perturb order]} of one (ends, speed)."""
    cell = {}
    for r in rows:
        if r["ends"] == ends and r["speed_m_s"] == speed:
            cell.setdefault((r["seed"], r["dt_ratio"]), []).append(r["peak_MPa"])
    return cell


def ensemble_lines(rows, a):
    """What the time step does to the peak once one run's rounding scatter is averaged out:
    per seed, the mean over its perturbed runs at each dt against its mean at the smallest
    dt; then the mean of that over the seeds, with its standard error (seeds as samples)."""
    out = []
    for ends, speed in itertools.product(a.ends, a.speeds):
        cell = peaks_by_cell(rows, ends, speed)
        head = f"{ends} ends, {1e3 * speed:g} mm/s"
        residuals = [v - statistics.mean(vs) for vs in cell.values() for v in vs]
        dof = len(residuals) - len(cell)
        if dof > 0:
            level = statistics.mean(v for vs in cell.values() for v in vs)
            sd = (sum(x * x for x in residuals) / dof) ** 0.5
            out.append(f"{head}: one run's peak scatters by {100 * sd / level:.2f}% (standard deviation "
                       f"of the runs of one seed and dt about their mean, pooled over {len(cell)} cells), "
                       f"so two single runs differ by {100 * sd * 2 ** 0.5 / level:.2f}% (one standard "
                       f"deviation) with no change of dt at all.")
        base = a.ratios[0]
        for ratio in a.ratios[1:]:
            diffs = [100 * (statistics.mean(cell[(seed, ratio)]) / statistics.mean(cell[(seed, base)]) - 1)
                     for seed in a.seeds if (seed, ratio) in cell and (seed, base) in cell]
            if not diffs:
                continue
            se = statistics.stdev(diffs) / len(diffs) ** 0.5 if len(diffs) > 1 else float("nan")
            out.append(f"{head}: dt {ratio:g} against {base:g} dt_crit, each seed's mean peak: "
                       f"{statistics.mean(diffs):+.2f}% +- {se:.2f}% (mean over {len(diffs)} seeds +- its "
                       f"standard error; per seed " + ", ".join(f"{d:+.2f}" for d in diffs) + ").")
    return out


def plot(rows, a, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    groups = list(itertools.product(a.ends, a.speeds))
    fig, axes = plt.subplots(1, len(groups), figsize=(7.5 * len(groups), 4), squeeze=False)
    for ax, (ends, speed) in zip(axes[0], groups):
        cell = peaks_by_cell(rows, ends, speed)
        per_seed = []  # each seed's means relative to its own at the smallest dt
        for i, seed in enumerate(a.seeds):
            colour = f"C{i % 10}"
            means = [statistics.mean(cell[(seed, k)]) for k in a.ratios]
            ref = means[0]  # the seed's mean at the smallest dt: seeds differ by far more than dt moves them
            per_seed.append([100 * (m / ref - 1) for m in means])
            points = [(k, v) for k in a.ratios for v in cell[(seed, k)]]
            ax.plot([k for k, _ in points], [100 * (v / ref - 1) for _, v in points], "o",
                    color=colour, ms=4, alpha=0.6)
            ax.plot(a.ratios, per_seed[-1], "-", color=colour, label=f"seed {seed} ({ref:.1f} MPa)")
        if len(per_seed) > 1:
            cols = list(zip(*per_seed))
            ax.errorbar(a.ratios, [statistics.mean(c) for c in cols],
                        yerr=[statistics.stdev(c) / len(c) ** 0.5 for c in cols], color="k", lw=2, capsize=3,
                        label="mean over seeds +- standard error")
        band = TARGET_PERCENT[ends]
        ax.axhspan(-band, band, color="0.9", zorder=0, label=f"+-{band:g}% (the target)")
        ax.set_xlabel("dt / dt_crit")
        ax.set_ylabel(f"peak against the seed's mean at dt {a.ratios[0]:g} dt_crit (%)")
        n = len(a.perturb)
        ax.set_title(f"{ends} ends, {1e3 * speed:g} mm/s, {a.elements} elements"
                     + (f"\n(points: {n} runs per dt, E_mu x (1 + eps), eps <= {max(a.perturb):g})" if n > 1 else ""),
                     fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1))
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print(f"wrote {png}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--elements", type=int, default=600)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1])
    ap.add_argument("--perturb", type=float, nargs="+", default=[0.0],
                    help="relative changes of E_mu to rerun each case with (0: none)")
    ap.add_argument("--speeds", type=float, nargs="+", default=[0.0125])
    ap.add_argument("--ratios", type=float, nargs="+", default=[0.05, 0.1, 0.3, 0.5])
    ap.add_argument("--ends", nargs="+", default=["free", "clamped"])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="results/closure_sweep")
    ap.add_argument("--plot", help="PNG: the peak against dt / dt_crit, each run a point, each seed's mean a line")
    ap.add_argument("--previous", help="CSV of an earlier sweep of the same size: its cases are taken from it "
                                       "instead of being run again (a run directory under --out still wins)")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    exe = pathlib.Path(a.build) / "examples" / "cylinder_compression"
    cases = list(itertools.product(a.ends, a.speeds, a.ratios, a.seeds, a.perturb))
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        e_mu = default_e_mu(exe)
        previous = read_previous(a.previous, a.elements) if a.previous else None
        rows = list(pool.map(lambda c: run_one(exe, out, a.elements, e_mu, *c, previous), cases))
    with open(out / "closure_sweep.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")),
               platform.machine())
    lines = [f"Machine: {cpu}, {a.elements} elements, seeds {' '.join(map(str, a.seeds))}, one thread per run.", "",
             "| ends | speed (mm/s) | dt / dt_crit | seed | E_mu x (1 + eps) | peak (MPa) | peak strain | balance error | holds |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['ends']} | {1e3 * r['speed_m_s']:g} | {r['dt_ratio']:g} | {r['seed']} | "
                     f"{r['E_mu_perturbation']:g} | {r['peak_MPa']:.3f} | "
                     f"{r['peak_strain']:.3g} | {r['max_energy_error']:.2g} | {'yes' if r['balance_holds'] else 'NO'} |")
    lines.append("")

    def pct(values):
        return 100 * (max(values) - min(values)) / min(values)

    for ends, speed, seed in itertools.product(a.ends, a.speeds, a.seeds):
        cell = peaks_by_cell(rows, ends, speed)
        base = {k: cell[(seed, k)][0] for k in a.ratios}  # the runs of the first --perturb
        lo = [v for k, v in base.items() if k <= 0.3]
        head = f"{ends} ends, {1e3 * speed:g} mm/s, seed {seed}"
        if len(lo) >= 2:
            lines.append(f"{head}: the peak moves by {pct(lo):.2f}% "
                         f"between dt = {min(k for k in base if k <= 0.3):g} and 0.3 dt_crit"
                         f" ({pct(list(base.values())):.2f}% up to {max(base):g}).")
        if len(a.perturb) >= 2:
            # the same run with E_mu changed by eps: how reproducible one run's peak is at all
            for ratio in a.ratios:
                same = cell[(seed, ratio)]
                lines.append(f"{head}, dt {ratio:g} dt_crit: {len(same)} runs with E_mu x (1 + eps), "
                             f"eps in {{{', '.join(f'{e:g}' for e in a.perturb)}}}: peaks "
                             f"{min(same):.3f}-{max(same):.3f} MPa, spread {pct(same):.2f}%.")
            means = {k: statistics.mean(cell[(seed, k)]) for k in a.ratios}
            lines.append(f"{head}: mean peak per dt "
                         + ", ".join(f"{k:g}: {v:.3f}" for k, v in means.items())
                         + f" MPa; the means move by {pct(list(means.values())):.2f}%.")
    if len(a.perturb) >= 2 or len(a.seeds) >= 2:
        lines.append("")
        lines += ensemble_lines(rows, a)
    (out / "closure_sweep.md").write_text("\n".join(lines) + "\n")
    if a.plot:
        plot(rows, a, a.plot)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
