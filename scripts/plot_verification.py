#!/usr/bin/python3
"""Plots and tables of docs/verification.md from the results of scripts/run_verification.sh.

usage: plot_verification.py RESULTS_DIR IMG_DIR [--paper-speed-only]
       (Debian's python3-matplotlib, numpy)

Writes IMG_DIR/verification_*.png and RESULTS_DIR/numbers.md (the tables of the doc).
Runs that are missing are left out of the plots and marked "not run" in the tables.
--paper-speed-only makes only the figure and tables of run_verification.sh section 9
(the convergence at 1.6 mm/s), leaving the other figures as they are.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LENGTH = 0.070
RADIUS = 0.035


def curve(path):
    rows = list(csv.DictReader(open(path)))
    strain = np.array([float(r["strain"]) for r in rows])
    stress = np.array([float(r["stress_Pa"]) for r in rows])
    return strain, stress


def summary(d):
    p = os.path.join(d, "summary.json")
    return json.load(open(p)) if os.path.exists(p) else None


def has(d):
    return os.path.exists(os.path.join(d, "stress_strain.csv")) and os.path.exists(os.path.join(d, "summary.json"))


def fig_tension(res, img, lines):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), dpi=110)
    ax = axes[0]
    lines.append("| run | elements | beams | raised | speed (m/s) | peak (MPa) | peak strain | G_f (J/m^2) | failed | wall (s) |")
    lines.append("|---|---:|---:|---:|---:|---:|---:|---:|---|---:|")
    runs = [(f"n600_s{s}", f"600, seed {s}") for s in range(1, 6)] + [("n1700_s1", "1700, seed 1")] + \
        [(f"n5700_s{s}", f"5700, seed {s}") for s in range(1, 4)]
    for name, label in runs:
        d = os.path.join(res, "tension", name)
        if not has(d):
            lines.append(f"| {label} | not run |||||||||")
            continue
        e, s = curve(os.path.join(d, "stress_strain.csv"))
        ax.plot(e * 1e3, s / 1e6, lw=1.2, label=label)
        j = summary(d)
        lines.append(f"| tension {label} | {j['elements']} | {j['beams']} | {j['raised_beams']} | {j['speed_m_s']:g} | "
                     f"{j['peak_stress_Pa'] / 1e6:.3f} | {j['peak_strain']:.3g} | {j['Gf_J_m2']:.1f} | "
                     f"{'yes' if j['completed'] else 'no'} | {j['wall_s']:.0f} |")
    for name, label in [("v0.025", "25 mm/s"), ("v0.1", "100 mm/s")]:
        d = os.path.join(res, "rate", name)
        if has(d):
            j = summary(d)
            lines.append(f"| rate 600, seed 1, {label} | {j['elements']} | {j['beams']} | {j['raised_beams']} | "
                         f"{j['speed_m_s']:g} | {j['peak_stress_Pa'] / 1e6:.3f} | {j['peak_strain']:.3g} | "
                         f"{j['Gf_J_m2']:.1f} | {'yes' if j['completed'] else 'no'} | {j['wall_s']:.0f} |")
    d = os.path.join(res, "eps_e", "n600_s1")
    if has(d):
        j = summary(d)
        lines.append(f"| 600, seed 1, eps_e,I = {j['eps_e_I']:.4g} | {j['elements']} | {j['beams']} | {j['raised_beams']} | "
                     f"{j['speed_m_s']:g} | {j['peak_stress_Pa'] / 1e6:.3f} | {j['peak_strain']:.3g} | "
                     f"{j['Gf_J_m2']:.1f} | {'yes' if j['completed'] else 'no'} | {j['wall_s']:.0f} |")
    ax.set_xlabel("strain (x 1e-3)")
    ax.set_ylabel("stress (MPa)")
    ax.set_title("Tension, 50 mm/s (paper Fig. 9: 5700 elements, 1.6 mm/s)", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax = axes[1]
    for d, label in [(os.path.join(res, "rate", "v0.025"), "25 mm/s"),
                     (os.path.join(res, "tension", "n600_s1"), "50 mm/s"),
                     (os.path.join(res, "rate", "v0.1"), "100 mm/s")]:
        if has(d):
            e, s = curve(os.path.join(d, "stress_strain.csv"))
            ax.plot(e * 1e3, s / 1e6, lw=1.2, label=label)
    ax.set_xlabel("strain (x 1e-3)")
    ax.set_title("Loading rate, 600 elements, seed 1")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(img, "verification_tension.png"))
    plt.close(fig)


def damage_files(d):
    j = summary(d)
    return [(os.path.join(d, s["file"]), s) for s in j.get("damage_snapshots", [])] if j else []


def fig_damage_heights(res, img, name, title, out):
    d = os.path.join(res, *name)
    snaps = damage_files(d)
    if not snaps:
        return
    fig, axes = plt.subplots(1, len(snaps), figsize=(3 * len(snaps), 3.8), dpi=110, sharey=True)
    bins = np.linspace(0, LENGTH * 1e3, 29)
    for ax, (path, s) in zip(np.atleast_1d(axes), snaps):
        rows = list(csv.DictReader(open(path)))
        z = np.array([float(r["z_m"]) for r in rows]) * 1e3
        D = np.array([float(r["D"]) for r in rows])
        broken = np.array([float(r["broken"]) for r in rows]) > 0
        ax.hist(z[(D > 0.5) & ~broken], bins=bins, orientation="horizontal", color="tab:orange", alpha=0.7,
                label="D > 0.5")
        ax.hist(z[broken], bins=bins, orientation="horizontal", color="k", alpha=0.7, label="broken")
        ax.set_title(f"{s['label']}\nstress {s['stress_Pa'] / 1e6:.2f} MPa", fontsize=9)
        ax.set_xlabel("beams per 2.5 mm")
    np.atleast_1d(axes)[0].set_ylabel("height z (mm)")
    np.atleast_1d(axes)[0].legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(img, out))
    plt.close(fig)


def fig_compression_pattern(res, img):
    cases = [("free_s1", "free ends"), ("clamped_s1", "clamped ends")]
    fig, axes = plt.subplots(1, 2, figsize=(8, 4.4), dpi=110, sharey=True)
    for ax, (name, label) in zip(axes, cases):
        snaps = damage_files(os.path.join(res, "compression", name))
        if not snaps:
            continue
        # 60% of the peak on the way down: the pattern as the specimen fails (at
        # the end nearly every beam is broken).
        path, s = snaps[1] if len(snaps) > 2 else snaps[-1]
        rows = list(csv.DictReader(open(path)))
        x = np.array([float(r["x_m"]) for r in rows]) * 1e3
        z = np.array([float(r["z_m"]) for r in rows]) * 1e3
        D = np.array([float(r["D"]) for r in rows])
        broken = np.array([float(r["broken"]) for r in rows]) > 0
        # A slice through the axis (|y| < 7 mm), as paper Fig. 18b.
        y = np.array([float(r["y_m"]) for r in rows]) * 1e3
        sl = np.abs(y) < 7
        ax.scatter(x[sl & ~broken], z[sl & ~broken], c=D[sl & ~broken], cmap="viridis", vmin=0, vmax=1, s=6)
        ax.scatter(x[sl & broken], z[sl & broken], c="k", s=6, label="broken")
        ax.set_title(f"{label}: {s['label']}\nstress {s['stress_Pa'] / 1e6:.1f} MPa, colour D, black broken", fontsize=9)
        ax.set_xlabel("x (mm), slice |y| < 7 mm")
        ax.set_aspect("equal")
    axes[0].set_ylabel("z (mm)")
    axes[0].legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(img, "verification_compression_damage.png"))
    plt.close(fig)


def balanced_work(path):
    """Work per section (J/m^2) up to the first point past 2 J/m^2 where kinetic + elastic +
    dissipated departs from it by more than 5% (all of it if never): see energy_check."""
    area = math.pi * RADIUS ** 2
    work, u0, s0 = 0.0, 0.0, 0.0
    for r in csv.DictReader(open(path)):
        u, st = float(r["displacement_m"]), float(r["stress_Pa"])
        step = 0.5 * (st + s0) * (u - u0)
        u0, s0 = u, st
        held = (float(r["kinetic_J"]) + float(r["elastic_J"]) + float(r["dissipated_J"])) / area
        if work + step > 2 and abs(held - (work + step)) > 0.05 * (work + step):
            return work + step
        work += step
    return work


def fig_convergence(res, img, lines, subs=("convergence", "convergence_5700"),
                    title="Convergence of the tension test, 100 mm/s (paper Fig. 11)",
                    name="verification_convergence.png", wall_label="wall time per run (s), one thread",
                    balanced=False):
    rows = []
    for sub in subs:
        p = os.path.join(res, sub, "convergence.csv")
        if os.path.exists(p):
            for r in csv.DictReader(open(p)):
                c = os.path.join(res, sub, f"n{r['elements']}_s{r['seed']}", "stress_strain.csv")
                if balanced and os.path.exists(c):
                    r["Gf_J_m2"] = str(balanced_work(c))  # the G_f quoted: while the balance holds
                rows.append(r)
    if not rows:
        lines.append("convergence: not run")
        return
    n = np.array([float(r["elements"]) for r in rows])
    peak = np.array([float(r["peak_stress_Pa"]) for r in rows]) / 1e6
    gf = np.array([float(r["Gf_J_m2"]) for r in rows])
    wall = np.array([float(r["wall_s"]) for r in rows])
    raised = np.array([float(r["raised_beams"]) for r in rows])
    beams = np.array([float(r["beams"]) for r in rows])
    lines.append("| elements | seed | beams | raised | peak (MPa) | G_f (J/m^2) | failed | steps | wall (s) |")
    lines.append("|---:|---:|---:|---:|---:|---:|---|---:|---:|")
    for r in rows:
        lines.append(f"| {r['elements']} | {r['seed']} | {r['beams']} | {r['raised_beams']} | "
                     f"{float(r['peak_stress_Pa']) / 1e6:.3f} | {float(r['Gf_J_m2']):.1f} | "
                     f"{'yes' if float(r['failed']) else 'no'} | {r['steps']} | {float(r['wall_s']):.0f} |")
    lines.append("")
    lines.append("| elements | runs | peak mean (MPa) | peak std | G_f mean (J/m^2) | G_f std | raised beams (%) | wall mean (s) |")
    lines.append("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for size in sorted(set(n)):
        k = n == size
        sd = lambda v: float(np.std(v, ddof=1)) if k.sum() > 1 else 0.0  # noqa: E731
        lines.append(f"| {int(size)} | {int(k.sum())} | {peak[k].mean():.3f} | {sd(peak[k]):.3f} | {gf[k].mean():.1f} | "
                     f"{sd(gf[k]):.1f} | {100 * (raised[k] / beams[k]).mean():.1f} | {wall[k].mean():.0f} |")
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8), dpi=110)
    for ax, v, lab in [(axes[0], peak, "peak stress (MPa)"), (axes[1], gf, "G_f (J/m^2)")]:
        ax.scatter(n, v, s=14, label="one seed")
        sizes = sorted(set(n))
        ax.plot(sizes, [v[n == s].mean() for s in sizes], "k-o", ms=4, label="mean")
        ax.set_xscale("log")
        ax.set_xlabel("elements")
        ax.set_ylabel(lab)
        ax.grid(True, alpha=0.3)
    axes[0].axhline(4.1, color="tab:red", ls="--", lw=1, label="paper, 5700 elements")
    axes[1].axhline(48.8, color="tab:red", ls="--", lw=1, label="paper mean, 5700 elements")
    axes[1].axhline(50, color="gray", ls=":", lw=1, label="input G_f,I")
    axes[0].legend(fontsize=7)
    axes[1].legend(fontsize=7)
    axes[2].scatter(n, wall, s=14)
    axes[2].set_xscale("log")
    axes[2].set_yscale("log")
    axes[2].set_xlabel("elements")
    axes[2].set_ylabel(wall_label)
    axes[2].grid(True, alpha=0.3)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(img, name))
    plt.close(fig)


def fig_alpha_tension(res, img, lines):
    fig, ax = plt.subplots(figsize=(6.5, 4.2), dpi=110)
    runs = [(os.path.join(res, "alpha_tension", f"a{a}"), f"alpha {a}") for a in (1, 2, 4)]
    runs.append((os.path.join(res, "convergence", "n1700_s1"), "alpha 8"))
    lines.append("| alpha | raised beams | peak (MPa) | G_f (J/m^2) |")
    lines.append("|---:|---:|---:|---:|")
    for d, label in runs:
        if not os.path.exists(os.path.join(d, "stress_strain.csv")):  # the convergence run has no summary
            continue
        e, s = curve(os.path.join(d, "stress_strain.csv"))
        ax.plot(e * 1e3, s / 1e6, lw=1.2, label=label)
        j = summary(d)
        if j and "raised_beams" in j:
            lines.append(f"| {j['alpha']:g} | {j['raised_beams']} | {j['peak_stress_Pa'] / 1e6:.3f} | {j['Gf_J_m2']:.1f} |")
        else:
            W, u0, s0 = 0.0, 0.0, 0.0
            rows = list(csv.DictReader(open(os.path.join(d, "stress_strain.csv"))))
            for r in rows:
                u, st = float(r["displacement_m"]), float(r["stress_Pa"])
                W += 0.5 * (st + s0) * (u - u0)
                u0, s0 = u, st
            conv = [r for r in csv.DictReader(open(os.path.join(res, "convergence", "convergence.csv")))
                    if r["elements"] == "1700" and r["seed"] == "1"]
            raised = conv[0]["raised_beams"] if conv else "?"
            lines.append(f"| 8 | {raised} | {s.max() / 1e6:.3f} | {W:.1f} |")
    ax.set_xlabel("strain (x 1e-3)")
    ax.set_ylabel("stress (MPa)")
    ax.set_title("Alpha in tension, 1700 elements, 100 mm/s (paper Fig. 12)", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(img, "verification_alpha_tension.png"))
    plt.close(fig)


def fig_tension_compression(res, img, lines):
    base = os.path.join(res, "tension_compression")
    j = summary(base)
    if not j:
        lines.append("tension-compression: not run")
        return
    fig, ax = plt.subplots(figsize=(6.5, 4.2), dpi=110)
    lines.append("| case | peak (MPa) | reversal strain | E initial (GPa) | E unloading / initial | E compression / initial |")
    lines.append("|---|---:|---:|---:|---:|---:|")
    for name, label in [("closure", "with closure"), ("no_closure", "without closure")]:
        d = os.path.join(base, name)
        if not has(d):
            continue
        e, s = curve(os.path.join(d, "stress_strain.csv"))
        ax.plot(e * 1e3, s / 1e6, lw=1.2, label=label)
        c = j["cases"][name]
        lines.append(f"| {label} | {c['peak_stress_Pa'] / 1e6:.3f} | {c['reversal_strain']:.3g} | "
                     f"{c['E_initial_Pa'] / 1e9:.1f} | {c['unloading_over_initial']:.3f} | {c['compression_over_initial']:.3f} |")
    ax.axhline(0, color="gray", lw=0.6)
    ax.axvline(0, color="gray", lw=0.6)
    ax.set_xlabel("strain (x 1e-3)")
    ax.set_ylabel("stress (MPa)")
    ax.set_title("Tension, unloading, compression, 600 elements, 50 mm/s (paper Fig. 13)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(img, "verification_tension_compression.png"))
    plt.close(fig)


def fig_compression(res, img, lines):
    base = os.path.join(res, "compression")
    ft = {s: summary(os.path.join(res, "tension", f"n600_s{s}")) for s in (1, 2, 3)}
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), dpi=110)
    lines.append("| case | alpha | speed (m/s) | peak (MPa) | peak strain | tensile peak, same lattice, 50 mm/s (MPa) | ratio | broken beams at the end | wall (s) |")
    lines.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    cases = [("free_s1", "free, seed 1", 0, 1), ("free_s2", "free, seed 2", 0, 2), ("free_s3", "free, seed 3", 0, 3),
             ("clamped_s1", "clamped, seed 1", 0, 1), ("free_a1", "free, alpha 1", 1, 1),
             ("free_a2", "free, alpha 2", 1, 1), ("free_s1", "free, alpha 8", 1, 1), ("free_a16", "free, alpha 16", 1, 1),
             ("free_v0.1", "free, 100 mm/s", 0, 1), ("free_v0.05", "free, 50 mm/s", 0, 1),
             ("free_v0.025", "free, 25 mm/s", 0, 1), ("free_v0.0125", "free, 12.5 mm/s", 0, 1)]
    for name, label, panel, seed in cases:
        d = os.path.join(base, name)
        if not has(d):
            lines.append(f"| {label} | not run ||||||||")
            continue
        e, s = curve(os.path.join(d, "stress_strain.csv"))
        if not (panel == 0 and "alpha" in label):
            axes[panel].plot(-e * 1e3, -s / 1e6, lw=1.2, label=label)
        j = summary(d)
        if "alpha 8" in label:
            continue
        tp = ft[seed]["peak_stress_Pa"] if ft.get(seed) else float("nan")
        # The tensile peaks are of alpha 8: no ratio for the other alphas.
        ratio = f"{j['peak_compressive_stress_Pa'] / tp:.1f}" if j["alpha"] == 8 else "-"
        tps = f"{tp / 1e6:.3f}" if j["alpha"] == 8 else "-"
        lines.append(f"| {label} | {j['alpha']:g} | {j['speed_m_s']:g} | {j['peak_compressive_stress_Pa'] / 1e6:.2f} | "
                     f"{j['peak_compressive_strain']:.3g} | {tps} | {ratio} | "
                     f"{broken_count(d)} of {j['beams']} | {j['wall_s']:.0f} |")
    for ax, title in [(axes[0], "Compression, 600 elements, 250 mm/s (paper Fig. 16)"),
                      (axes[1], "Alpha, free ends (paper Fig. 19)")]:
        ax.set_xlabel("shortening strain (x 1e-3)")
        ax.set_ylabel("compressive stress (MPa)")
        ax.set_title(title, fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(img, "verification_compression.png"))
    plt.close(fig)


def broken_count(d):
    rows = list(csv.DictReader(open(os.path.join(d, "stress_strain.csv"))))
    return int(float(rows[-1]["broken_beams"]))


def energy_check(res, lines, runs=None):
    """Where the energy balance breaks: the first point past 2 J/m^2 of work where
    kinetic + elastic + dissipated differs from the stress-displacement work by more than 5%
    and 20% (the integrator's own external work is not used: see docs/verification.md)."""
    runs = runs or [("tension", f"n600_s{s}") for s in range(1, 6)] + [("tension", "n1700_s1"),
            ("convergence_5700", "n5700_s1"), ("tension_compression", "closure"),
            ("tension_compression", "no_closure"), ("compression", "free_s1"), ("compression", "clamped_s1"),
            ("compression", "free_v0.05"), ("compression", "free_v0.0125"), ("tension", "n5700_s1")]
    lines.append("| run | work at the end (J/m^2) | first > 5%: strain, stress / peak, work so far | first > 20%: strain, stress / peak, work so far |")
    lines.append("|---|---:|---|---|")
    area = math.pi * RADIUS ** 2
    for sub, name in runs:
        path = os.path.join(res, sub, name, "stress_strain.csv")
        if not os.path.exists(path):
            continue
        rows = list(csv.DictReader(open(path)))
        peak = max(abs(float(r["stress_Pa"])) for r in rows)
        work, u0, s0, first = 0.0, 0.0, 0.0, {}
        for r in rows:
            u, st = float(r["displacement_m"]), float(r["stress_Pa"])
            work += 0.5 * (st + s0) * (u - u0)
            u0, s0 = u, st
            held = (float(r["kinetic_J"]) + float(r["elastic_J"]) + float(r["dissipated_J"])) / area
            if work > 2:
                err = abs(held - work) / work
                for th in (0.05, 0.2):
                    if err > th and th not in first:
                        first[th] = f"{float(r['strain']):.3g}, {st / peak:.2f}, {work:.1f}"
        lines.append(f"| {sub}/{name} | {work:.1f} | {first.get(0.05, 'never')} | {first.get(0.2, 'never')} |")


PAPER_SPEED_CONVERGENCE = tuple(f"paper_speed/convergence_{n}" for n in (1700, 5700, 13000, 22000))


def fig_convergence_paper_speed(res, img, lines):
    fig_convergence(res, img, lines, PAPER_SPEED_CONVERGENCE,
                    "Convergence of the tension test at the paper's 1.6 mm/s, dt = 0.5 dt_crit (paper Fig. 11); "
                    "G_f while the energy balance holds",
                    "verification_convergence_paper_speed.png", "wall time per run (s), two threads", balanced=True)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    only_paper_speed = "--paper-speed-only" in sys.argv[1:]
    if len(args) != 2:
        sys.exit(__doc__)
    res, img = args
    os.makedirs(img, exist_ok=True)
    if only_paper_speed:
        lines = ["## convergence at 1.6 mm/s"]
        fig_convergence_paper_speed(res, img, lines)
        lines += ["", "## energy balance at 1.6 mm/s"]
        runs = []
        for sub in PAPER_SPEED_CONVERGENCE:
            d = os.path.join(res, sub)
            if os.path.isdir(d):
                runs += [(sub, n) for n in sorted(os.listdir(d)) if n.startswith("n") and os.path.isdir(os.path.join(d, n))]
        energy_check(res, lines, runs)
        out = os.path.join(res, "numbers_paper_speed.md")
        open(out, "w").write("\n".join(lines) + "\n")
        print("\n".join(lines))
        print(f"wrote {out} and {img}/verification_convergence_paper_speed.png")
        return
    lines = ["## tension"]
    fig_tension(res, img, lines)
    fig_damage_heights(res, img, ("tension", "n600_s1"),
                       "Tension, 600 elements, seed 1: damaged beams by height (paper Fig. 8 a-d)",
                       "verification_tension_damage.png")
    fig_damage_heights(res, img, ("tension", "n1700_s1"),
                       "Tension, 1700 elements, seed 1: damaged beams by height",
                       "verification_tension_damage_1700.png")
    fig_damage_heights(res, img, ("tension", "n5700_s1"),
                       "Tension, 5700 elements, seed 1: damaged beams by height",
                       "verification_tension_damage_5700.png")
    lines += ["", "## convergence"]
    fig_convergence(res, img, lines)
    lines += ["", "## convergence at 1.6 mm/s"]
    fig_convergence_paper_speed(res, img, lines)
    lines += ["", "## alpha in tension"]
    fig_alpha_tension(res, img, lines)
    lines += ["", "## tension-unload-compression"]
    fig_tension_compression(res, img, lines)
    lines += ["", "## compression"]
    fig_compression(res, img, lines)
    fig_compression_pattern(res, img)
    fig_damage_heights(res, img, ("compression", "free_s1"),
                       "Compression, free ends, 600 elements: damaged beams by height (paper Fig. 15)",
                       "verification_compression_damage_heights.png")
    lines += ["", "## energy balance"]
    energy_check(res, lines)
    out = os.path.join(res, "numbers.md")
    open(out, "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"wrote {out} and {img}/verification_*.png")


if __name__ == "__main__":
    main()
