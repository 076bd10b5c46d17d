#!/usr/bin/python3
"""The energy-conjugate law on the lattice against the published one
(docs/model.md section 4.1): tension at the paper's 1.6 mm/s (peak, G_f),
compression with free and clamped ends, alpha's influence in tension (Fig. 12)
and compression (Fig. 19), both laws with the same lattice, calibration and
options.  Runs what is missing (a case whose summary.json exists is kept), then
writes docs/energy-conjugate.md and docs/img/energy_conjugate_*.png.

usage: scripts/energy_conjugate_study.py [--build DIR] [--out DIR] [--only PREFIX]
                                         [--threads N] [--report-only]
       (Debian's python3-matplotlib, python3-numpy)
--only runs the cases whose name starts with PREFIX (e.g. tension_1700); the
report covers every case found.  Prints each run's wall time and the total.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(root, "scripts"))
import benchlib  # noqa: E402
import report_lattice_energetics as energetics  # noqa: E402
LAWS = (("all", "published"), ("energy_conjugate", "energy-conjugate"))
# (elements, case-name prefix) of the alpha sweeps; the first of each kept its older name.
ALPHA_TENSION = ((1700, "alpha_tension_a"), (5700, "alpha_tension_5700_a"))
ALPHA_COMPRESSION = ((600, "alpha_compression_a"), (1700, "alpha_compression_1700_a"))


def cases():
    """(name, program, arguments) for every run, both laws."""
    out = []
    for law, _ in LAWS:
        # 5700 elements: one seed (about 15 minutes a run on 2 threads).
        for n, seeds in ((1700, (1, 2, 3)), (5700, (1,))):
            for s in seeds:
                # The split is a serial diagnostic (slower): seed 1 at 1700 only.
                split = ["--dissipation-split"] if (n, s) == (1700, 1) else []
                out.append((f"tension_{n}_s{s}_{law}", "cylinder_tension",
                            ["--elements", str(n), "--seed", str(s), "--speed", "0.0016", *split,
                             "--effects", law]))
        for ends in ("free", "clamped"):
            out.append((f"compression_1700_{ends}_{law}", "cylinder_compression",
                        ["--elements", "1700", "--seed", "1", "--speed", "0.0125", "--ends", ends,
                         "--effects", law]))
        # 5700 elements: 15 to 30 minutes a run on one thread.
        for ends in ("free", "clamped"):
            out.append((f"compression_5700_{ends}_{law}", "cylinder_compression",
                        ["--elements", "5700", "--seed", "1", "--speed", "0.0125", "--ends", ends,
                         "--effects", law]))
        # Alpha in tension at 1700 (names without a size) and 5700 elements.
        for n, prefix in ALPHA_TENSION:
            for a in (1, 2, 4, 8, 16):
                out.append((f"{prefix}{a}_{law}", "cylinder_tension",
                            ["--elements", str(n), "--seed", "1", "--speed", "0.1", "--alpha", str(a),
                             "--effects", law]))
        # Alpha in compression at 600 (names without a size) and 1700 elements (5700 would
        # take 5 hours for the ten runs).
        for n, prefix in ALPHA_COMPRESSION:
            for a in (1, 4, 8, 16, 32):
                out.append((f"{prefix}{a}_{law}", "cylinder_compression",
                            ["--elements", str(n), "--seed", "1", "--speed", "0.0125", "--alpha", str(a),
                             "--effects", law]))
    return out


def machine():
    """The CPU, its core count and vector width, as the runs saw it."""
    model = next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo") if ln.startswith("model name")), "?")
    return f"{model}, {os.cpu_count()} cores, {benchlib.vector_width()}"


def run(build, out_dir, only, threads, case_list=None):
    """Runs the cases (this study's, or case_list: (name, program, arguments))
    whose summary.json is missing."""
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "machine.txt"), "a") as f:
        f.write(f"{time.strftime('%Y-%m-%d %H:%M')}: {machine()}\n")
    total = 0.0
    for name, program, args in case_list if case_list is not None else cases():
        if only and not name.startswith(only):
            continue
        d = os.path.join(out_dir, name)
        if os.path.exists(os.path.join(d, "summary.json")):
            continue
        cmd = [os.path.join(build, "examples", program), *args, "--threads", str(threads), "--out", d]
        t0 = time.time()
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        wall = time.time() - t0
        total += wall
        # Exit 2: the strain limit came first (a result still, marked in the table).
        status = "ok" if r.returncode == 0 else ("strain limit" if r.returncode == 2 else f"FAILED {r.returncode}")
        print(f"{name}: {wall:.0f} s, {status}", flush=True)
        if r.returncode not in (0, 2):
            print(r.stderr[-2000:], file=sys.stderr)
    print(f"total wall time of the runs made: {total:.0f} s")


def load(out_dir, name):
    """summary.json of a run, with the stress at its end over its peak (_end_over_peak)."""
    path = os.path.join(out_dir, name, "summary.json")
    if not os.path.exists(path):
        return None
    s = json.load(open(path))
    rows = list(csv.DictReader(open(os.path.join(out_dir, name, "stress_strain.csv"))))
    stress = [float(r["stress_Pa"]) for r in rows]
    peak = max(abs(x) for x in stress) if stress else 0
    s["_end_over_peak"] = abs(stress[-1]) / peak if peak > 0 else None
    # Tension: the area up to half the peak on the way down (the tail left out),
    # as docs/lattice.md's energetics table counts it.
    if "Gf_J_m2" in s:
        half = energetics.row(os.path.join(out_dir, name))["Gf_half"]
        s["_Gf_half"] = None if math.isnan(half) else half
    return s


def fmt(v, spec):
    return "" if v is None else format(v, spec)


def row(s, compression=False):
    """Peak (MPa), G_f (J/m^2, tension), balance, wall (s) of a summary."""
    if s is None:
        return None
    peak = s.get("peak_compressive_stress_Pa") if compression else s.get("peak_stress_Pa")
    return {
        "peak": abs(peak) / 1e6 if peak is not None else None,
        "Gf": s.get("Gf_J_m2"),
        "holds": s.get("energy_balance_holds"),
        "err": s.get("max_energy_error"),
        "wall": s.get("run_wall_s", s.get("wall_s")),
        "steps": s.get("steps"),
        "split": s.get("dissipation_split"),
        "end": s.get("_end_over_peak"),
        "Gf_half": s.get("_Gf_half"),
        "completed": s.get("completed"),
    }


def cell(r, key, spec):
    if r is None:
        return "not run"
    v = fmt(r[key], spec)
    # A run whose energy balance broke gives no result (docs/lattice.md).
    return v if r["holds"] else f"({v}, balance broken)"


def curves(out_dir, names, labels, dst, title, compression=False):
    fig, ax = plt.subplots(figsize=(6.5, 4.2), dpi=120)
    drawn = 0
    for name, label in zip(names, labels):
        path = os.path.join(out_dir, name, "stress_strain.csv")
        if not os.path.exists(path):
            continue
        rows = list(csv.DictReader(open(path)))
        sign = -1 if compression else 1
        ax.plot([sign * float(r["strain"]) * 1e3 for r in rows],
                [sign * float(r["stress_Pa"]) / 1e6 for r in rows], lw=1.4, label=label)
        drawn += 1
    if not drawn:
        plt.close(fig)
        return False
    ax.set_xlabel(("compressive " if compression else "") + "strain (x 1e-3)")
    ax.set_ylabel(("compressive " if compression else "") + "stress (MPa)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(dst)
    plt.close(fig)
    return True


def report(out_dir):
    img = os.path.join(root, "docs", "img")
    os.makedirs(img, exist_ok=True)
    lines = []
    mpath = os.path.join(out_dir, "machine.txt")
    machine_seen = None
    if os.path.exists(mpath):
        seen = {}  # description -> first date it ran cases
        for ln in open(mpath).read().splitlines():
            when, _, what = ln.partition(": ")
            seen.setdefault(what, when)
        machine_seen = "; ".join(f"{what} (from {when})" for what, when in seen.items())
    # Tension at the paper's speed.
    t = ["| elements | seed | published: peak (MPa) | G_f (J/m^2) | to half the peak | end / peak | balance error "
         "| wall (s) | energy-conjugate: peak (MPa) | G_f (J/m^2) | to half the peak | end / peak | balance error "
         "| wall (s) |",
         "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    means = {}
    for n, seeds in ((1700, (1, 2, 3)), (5700, (1,))):
        for s in seeds:
            cells = []
            for law, _ in LAWS:
                r = row(load(out_dir, f"tension_{n}_s{s}_{law}"))
                if r and r["holds"]:
                    means.setdefault((n, law), []).append((r["peak"], r["Gf"], r["Gf_half"] or float("nan")))
                cells.append(" | ".join([cell(r, "peak", ".3f"), cell(r, "Gf", ".1f"),
                                         "" if r is None else fmt(r["Gf_half"], ".1f"),
                                         "" if r is None else fmt(r["end"], ".2f"),
                                         "" if r is None else fmt(r["err"], ".1e"),
                                         "" if r is None else fmt(r["wall"], ".0f")]))
            t.append(f"| {n} | {s} | {cells[0]} | {cells[1]} |")
    mean_lines = []
    for n in (1700, 5700):
        parts = []
        for law, label in LAWS:
            v = means.get((n, law))
            if v:
                parts.append(f"{label}: peak {sum(x[0] for x in v) / len(v):.3f} MPa, "
                             f"G_f {sum(x[1] for x in v) / len(v):.1f} J/m^2, to half the peak "
                             f"{sum(x[2] for x in v) / len(v):.1f} ({len(v)} seed{'s' if len(v) > 1 else ''})")
        if parts:
            mean_lines.append(f"* {n} elements, mean of the runs whose balance holds: " + "; ".join(parts) + ".")
    # The dissipation by what was released (tension, seed 1).
    split = ["| elements | law | axial | bending and shear | torsion |", "|---:|---|---:|---:|---:|"]
    for law, label in LAWS:
        r = row(load(out_dir, f"tension_1700_s1_{law}"))
        sp = (r or {}).get("split")
        if sp:
            parts = [sp["axial_J"], sp["bending_shear_J"], sp["torsion_J"]]
            tot = sum(parts) or 1
            split.append(f"| 1700 | {label} | " + " | ".join(f"{v / tot:.1%}" for v in parts) + " |")
    pics = []
    for n in (1700, 5700):
        dst = os.path.join(img, f"energy_conjugate_tension_{n}.png")
        if curves(out_dir, [f"tension_{n}_s1_{law}" for law, _ in LAWS], [l for _, l in LAWS], dst,
                  f"Tension, {n} elements, seed 1, 1.6 mm/s"):
            pics.append(f"![tension {n}](img/energy_conjugate_tension_{n}.png)")
    # Compression.
    c = ["| elements | ends | published: peak (MPa) | balance error | energy-conjugate: peak (MPa) | balance error |",
         "|---:|---|---:|---:|---:|---:|"]
    for n, ends in ((1700, "free"), (1700, "clamped"), (5700, "free"), (5700, "clamped")):
        cells = []
        for law, _ in LAWS:
            r = row(load(out_dir, f"compression_{n}_{ends}_{law}"), compression=True)
            cells.append(f"{cell(r, 'peak', '.2f')} | {'' if r is None else fmt(r['err'], '.1e')}")
        c.append(f"| {n} | {ends} | {cells[0]} | {cells[1]} |")
    dst = os.path.join(img, "energy_conjugate_compression_1700.png")
    if curves(out_dir, [f"compression_1700_{e}_{law}" for e in ("free", "clamped") for law, _ in LAWS],
              [f"{e}, {l}" for e in ("free", "clamped") for _, l in LAWS], dst,
              "Compression, 1700 elements, seed 1, 12.5 mm/s", compression=True):
        pics.append("![compression 1700](img/energy_conjugate_compression_1700.png)")
    # Alpha: one table per loading, a column pair per size.
    a = []
    for kind, sizes, alphas, what in (("tension", ALPHA_TENSION, (1, 2, 4, 8, 16), "0.1 m/s"),
                                      ("compression", ALPHA_COMPRESSION, (1, 4, 8, 16, 32),
                                       "12.5 mm/s, free ends")):
        comp = kind == "compression"
        tails = []  # end / peak of the runs stopped by the strain limit
        head = ["alpha"]
        for n, _ in sizes:
            for _, label in LAWS:
                head += [f"{n}, {label}: peak (MPa)"] + ([] if comp else ["G_f (J/m^2)"])
        a += [f"Alpha in {kind} ({what}, seed 1):", "", "| " + " | ".join(head) + " |",
              "|" + "---:|" * len(head)]
        for al in alphas:
            cells = [str(al)]
            for _, prefix in sizes:
                for law, _ in LAWS:
                    r = row(load(out_dir, f"{prefix}{al}_{law}"), compression=comp)
                    # *: the run reached the strain limit before complete failure.
                    mark = "*" if r is not None and not r["completed"] else ""
                    if mark and r["end"] is not None:
                        tails.append(r["end"])
                    cells += [cell(r, "peak", ".2f" if comp else ".3f")] + ([] if comp else [cell(r, "Gf", ".1f") + mark])
            a.append("| " + " | ".join(cells) + " |")
        if tails:
            a += ["", "G_f to complete failure, or (*) to the strain limit 2e-3, where the tail still carried "
                  f"{min(tails):.0%} to {max(tails):.0%} of the peak."]
        a.append("")
    # What the numbers say, computed from them.
    say = []
    for n in (1700, 5700):
        p_, v_ = means.get((n, "all")), means.get((n, "energy_conjugate"))
        if p_ and v_:
            pp, pg, ph = (sum(x) / len(p_) for x in zip(*p_))
            vp, vg, vh = (sum(x) / len(v_) for x in zip(*v_))
            say.append(f"* Tension, {n} elements: the variant moves the mean peak by {vp / pp - 1:+.1%} and "
                       f"G_f by {vg / pg - 1:+.1%}; of G_f's excess over the input 50 J/m^2 it removes "
                       f"{(pg - vg) / (pg - 50):.0%} ({pg:.0f} -> {vg:.0f} J/m^2). The rest is no longer a "
                       "per-beam mismatch (each beam now dissipates its G~_f): it is how much of the lattice "
                       "damages (the small Voronoi faces' beams, `docs/lattice.md`) and eq 11's G~_f itself, "
                       "which rises to alpha G_f,I* for a beam that fails in mode II*. Up to half the peak "
                       f"on the way down: {ph:.0f} -> {vh:.0f} J/m^2 ({vh / ph - 1:+.1%}).")
    for n in (1700, 5700):
        for law, label in LAWS:
            fr = row(load(out_dir, f"compression_{n}_free_{law}"), compression=True)
            tm = means.get((n, law))
            if fr and fr["holds"] and tm:
                say.append(f"* Compression / tension, {n} elements, free ends, {label}: "
                           f"{fr['peak'] / (sum(x[0] for x in tm) / len(tm)):.1f} (paper: about 10).")
    for n, prefix in ALPHA_TENSION:
        for law, label in LAWS:
            pk = [r["peak"] for r in (row(load(out_dir, f"{prefix}{al}_{law}")) for al in (1, 2, 4, 8))
                  if r and r["holds"]]
            if len(pk) == 4:
                say.append(f"* Alpha 1 to 8 in tension (Fig. 12, paper: no influence; {n} elements), {label}: peak "
                           f"{pk[0]:.2f} to {pk[-1]:.2f} MPa ({pk[-1] / pk[0] - 1:+.0%}).")
    for n, prefix in ALPHA_TENSION:
        for law, label in LAWS:
            rs = [r for r in (row(load(out_dir, f"{prefix}{al}_{law}")) for al in (1, 2, 4, 8, 16))
                  if r and r["holds"]]
            if rs:
                done = sum(1 for r in rs if r["completed"])
                say.append(f"* G_f over alpha 1 to 16 in tension at 0.1 m/s ({n} elements), {label}: "
                           f"{min(r['Gf'] for r in rs):.0f} to {max(r['Gf'] for r in rs):.0f} J/m^2; "
                           f"{done} of {len(rs)} runs reach complete failure before the strain limit.")
    for n, prefix in ALPHA_COMPRESSION:
        for law, label in LAWS:
            pk = [(al, r["peak"]) for al in (1, 4, 8, 16, 32)
                  for r in [row(load(out_dir, f"{prefix}{al}_{law}"), compression=True)] if r and r["holds"]]
            if pk:
                say.append(f"* Alpha in compression (Fig. 19; {n} elements, free ends), {label}: peak "
                           + ", ".join(f"{p:.1f}" for _, p in pk) + " MPa at alpha "
                           + ", ".join(str(a) for a, _ in pk) + ".")
    for law, label in LAWS:
        fr, cl = (row(load(out_dir, f"compression_5700_{e}_{law}"), compression=True) for e in ("free", "clamped"))
        if fr and cl and fr["holds"] and cl["holds"]:
            say.append(f"* Compression, 5700 elements, clamped / free ends, {label}: {cl['peak'] / fr['peak']:.2f} "
                       f"({cl['peak']:.1f} / {fr['peak']:.1f} MPa).")
    lines += [
        "# The energy-conjugate law on the lattice",
        "",
        "Generated by `scripts/energy_conjugate_study.py` from the runs it lists; do not edit",
        "by hand. The law is `effect::energy_conjugate` (`docs/model.md` section 4.1), run with",
        "`--effects energy_conjugate` against the published law (`--effects all`) on the same",
        "lattice, calibration (`E_mu`, `r_mu` of `docs/calibration.md`) and damage parameters",
        "(G_f,I = 50 J/m^2, eps_e,I = 8e-5, alpha = 8 unless the table says otherwise), each",
        "program's default time step. The parameters were calibrated for the published law; the",
        "variant makes the beams weaker in bending and shear at the same eps_e,I and alpha",
        "(first-order openings), so a lattice of the variant would need its own calibration:",
        "these runs show what the law alone changes. A value in parentheses comes from a run",
        "whose energy balance broke, and is not a result.",
        "",
        "These runs are on the Voronoi lattice (`--lattice voronoi`, the default). On the",
        "packed-sphere lattice, where the published law dissipates the input G_f, the two laws",
        "are compared in `docs/verification.md` section 7 (\"The energy-conjugate law on the",
        "packed lattice\", five seeds at 5700 elements).",
        "",
        f"Machine (each session that ran cases): {machine_seen or 'not recorded'}. Wall times are",
        "of two threads.",
        "",
        "## What the runs say",
        "",
        *say,
        "",
        "## Tension at the paper's 1.6 mm/s (Fig. 7-9, Table 4: peak 4.1 MPa, G_f 48.8 J/m^2)",
        "",
        "G_f is the area under the stress-displacement curve over the section, to the end of",
        "the run: complete failure, or the strain limit 2e-3 (8 to 15 times the peak strain),",
        "where the tail still carries the stress given as end / peak (`docs/verification.md`).",
        "",
        *t,
        "",
        *mean_lines,
        "",
        *pics[:2],
        "",
        "Dissipated energy by what was released (seed 1, `--dissipation-split`):",
        "",
        *split,
        "",
        "## Compression, free and clamped ends (Fig. 14-16), 12.5 mm/s, seed 1",
        "",
        *c,
        "",
        *pics[2:],
        "",
        "## Alpha (Fig. 12, 19)",
        "",
        *a,
        "Regenerate: `scripts/energy_conjugate_study.py --build build-rel --out results/energy_conjugate`",
        "(the runs that are missing are made first).",
        "",
    ]
    open(os.path.join(root, "docs", "energy-conjugate.md"), "w").write("\n".join(lines))
    print("wrote docs/energy-conjugate.md")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(root, "build"))
    ap.add_argument("--out", default=os.path.join(root, "results", "energy_conjugate"))
    ap.add_argument("--only", default="")
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--threads", type=int, default=2)
    o = ap.parse_args()
    if not o.report_only:
        run(o.build, o.out, o.only, o.threads)
    report(o.out)


if __name__ == "__main__":
    main()
