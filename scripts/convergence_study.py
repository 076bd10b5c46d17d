#!/usr/bin/env python3
"""The paper's convergence study in tension at 1.6 mm/s, timed: 1700 elements x 3
seeds, 5700 x 5, 13000 x 1, 22000 x 1 (paper Fig. 10-11), each run one
`cylinder_tension` process of an existing Release build, one after the other,
with the program's default time step (dt = 0.5 dt_crit in tension,
docs/accuracy-cost.md) and a checkpoint every --checkpoint-every steps.  Prints
each part's wall time and the total; writes OUT/study.json and, with
--markdown, a generated section of docs/performance.md with the machine.

An interrupted study continues with --resume: finished runs are kept, an
interrupted one continues from its checkpoint (cylinder_tension --restart: the
same curve and summary bit for bit, docs/robustness.md).  A run's wall time is
then its attempts up to the checkpoint each next attempt continued from, plus
its last attempt: the work lost to the interruption is not counted.

  cmake -S . -B build-rel -DCMAKE_BUILD_TYPE=Release && cmake --build build-rel --target cylinder_tension
  /usr/bin/python3 scripts/convergence_study.py --build build-rel [--threads 2]
      [--parts 1700:3,5700:5,13000:1,22000:1] [--out results/convergence_study] [--resume]
      [--markdown docs/performance.md]

Benchmark rules apply (the total is a wall time): nothing else running on the
machine.
"""

import argparse
import json
import sys
import time
from pathlib import Path

import benchlib

SCRIPT = "scripts/convergence_study.py"
PAPER_PARTS = "1700:3,5700:5,13000:1,22000:1"
TARGET_MIN = 30.0  # the study's target wall time on 2 cores (minutes)


def parse_parts(text):
    parts = []
    for item in text.split(","):
        n, _, k = item.partition(":")
        parts.append((int(n), int(k or 1)))
    return parts


def vector_width():
    try:
        flags = next(line for line in Path("/proc/cpuinfo").read_text().splitlines() if line.startswith("flags"))
    except (OSError, StopIteration):
        return "unknown"
    return "AVX-512 (avx512f)" if " avx512f" in flags else ("AVX2" if " avx2" in flags else "SSE")


def run_one(exe, n, seed, threads, out, extra, every, resume):
    """One run in OUT/n<N>_s<seed>: its summary and its wall time (s)."""
    d = out / f"n{n}_s{seed}"
    attempts = d.parent / f"{d.name}.attempts.json"  # beside the run: cylinder_tension owns d
    done = d / "summary.json"
    if resume and done.exists() and attempts.exists():
        record = json.loads(attempts.read_text())
        if record.get("finished"):
            print(f"== n{n}_s{seed}: finished earlier, kept", flush=True)
            return json.loads(done.read_text()), sum(a["wall_s"] for a in record["attempts"])
    record = json.loads(attempts.read_text()) if resume and attempts.exists() else {"attempts": []}
    cmd = [str(exe), "--elements", str(n), "--seed", str(seed), "--speed", "0.0016", "--threads", str(threads),
           "--checkpoint-every", str(every), "--out", str(d)] + extra
    ckpt = d / "checkpoint.bin"
    if record["attempts"]:
        if not ckpt.exists():
            sys.exit(f"convergence_study: {d} was interrupted before its first checkpoint: remove "
                     f"{attempts} to run it again from the start")
        # The interrupted attempt counts up to the checkpoint this one continues from.
        last = record["attempts"][-1]
        last["wall_s"] = max(0.0, ckpt.stat().st_mtime - last["start"])
        cmd += ["--restart", str(ckpt)]
    record["attempts"].append({"start": time.time(), "wall_s": None})
    d.parent.mkdir(parents=True, exist_ok=True)
    attempts.write_text(json.dumps(record, indent=2) + "\n")
    print("==", " ".join(cmd), flush=True)
    t0 = time.monotonic()
    rc, stdout, stderr = benchlib.run(cmd)
    record["attempts"][-1]["wall_s"] = time.monotonic() - t0
    sys.stdout.write(stdout)
    if rc not in (0, 2):
        attempts.write_text(json.dumps(record, indent=2) + "\n")
        sys.exit(f"convergence_study: {' '.join(cmd)} failed ({rc}): {stderr}")
    record["finished"] = True
    attempts.write_text(json.dumps(record, indent=2) + "\n")
    return json.loads(done.read_text()), sum(a["wall_s"] for a in record["attempts"])


def run_part(exe, n, seeds, threads, out, extra, every, resume):
    runs, wall = [], 0.0
    for seed in range(1, seeds + 1):
        s, w = run_one(exe, n, seed, threads, out, extra, every, resume)
        wall += w
        runs.append({"seed": seed, "peak_stress_Pa": s["peak_stress_Pa"], "Gf_J_m2": s["Gf_J_m2"],
                     "failed": s["failed"], "steps": s["steps"], "wall_s": w,
                     "max_energy_error": s["max_energy_error"], "energy_balance_holds": s["energy_balance_holds"],
                     "restarted": "restart" in s, "dt_ratio": s["dt_ratio"]})
    return {"elements": n, "seeds": seeds, "wall_s": wall, "dt_ratio": runs[0]["dt_ratio"],
            "energy_balance_holds": all(r["energy_balance_holds"] for r in runs),
            "max_energy_error": max(r["max_energy_error"] for r in runs), "runs": runs}


def markdown(study):
    m = study["machine"]
    lines = [f"Generated by `{SCRIPT}` (do not edit this section by hand): `cylinder_tension --speed 0.0016 "
             f"--threads {study['threads']}` per run, the program's default dt (0.5 dt_crit), one run after the "
             f"other. "
             f"Machine: {m['cpu']}, {m['vector_width']}, {m['cores']}; {m['compiler']}; flags `{m['flags']}`; "
             f"{m['date']}, load average before the study {m['load_before']}.", "",
             "| elements | seeds | peak (MPa), per seed | G_f (J/m^2), per seed | complete failure | "
             "energy balance holds | wall (min) |",
             "|---:|---:|---|---|---|---|---:|"]
    for p in study["parts"]:
        peaks = ", ".join(f"{r['peak_stress_Pa'] / 1e6:.3f}" for r in p["runs"])
        gfs = ", ".join(f"{r['Gf_J_m2']:.1f}" for r in p["runs"])
        failed = sum(r["failed"] for r in p["runs"])
        lines.append(f"| {p['elements']} | {p['seeds']} | {peaks} | {gfs} | {failed} of {len(p['runs'])} | "
                     f"{'yes' if p['energy_balance_holds'] else 'NO'} ({p['max_energy_error']:.2g}) | "
                     f"{p['wall_s'] / 60:.1f} |")
    total = study["total_wall_s"] / 60
    missing = study["parts_not_run"]
    lines.append("")
    if missing:
        lines.append(f"Parts run: {total:.1f} minutes of wall time. **Partial study**: not run "
                     f"{', '.join(missing)}; the study's total is not measured.")
    else:
        verdict = "met" if total <= TARGET_MIN else "**not met**"
        lines.append(f"Total: **{total:.1f} minutes** of wall time for the whole study (target "
                     f"{TARGET_MIN:.0f} minutes on 2 cores: {verdict}).")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build-rel")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--parts", default=PAPER_PARTS, help="elements:seeds,... (default: the paper's study)")
    ap.add_argument("--out", default="results/convergence_study")
    ap.add_argument("--dt-ratio", help="dt / dt_crit (default: the program's)")
    ap.add_argument("--checkpoint-every", type=int, default=20000, help="steps between a run's checkpoints")
    ap.add_argument("--resume", action="store_true", help="keep finished runs, continue an interrupted one")
    ap.add_argument("--markdown", help="write the generated section into this file (docs/performance.md)")
    a = ap.parse_args()
    exe = Path(a.build) / "examples" / "cylinder_tension"
    if not exe.exists():
        sys.exit(f"convergence_study: {exe} not built (see the usage at the top of {SCRIPT})")
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    extra = ["--dt-ratio", a.dt_ratio] if a.dt_ratio else []
    cache = benchlib.cmake_cache(a.build)
    logical, physical, usable = benchlib.core_count()
    machine = {"cpu": benchlib.cpu_model(), "vector_width": vector_width(),
               "cores": f"{logical} logical CPUs ({usable} usable)", "compiler": benchlib.compiler(cache),
               "flags": benchlib.compile_flags(a.build, "cylinder_tension", cache, subdir="examples"),
               "date": benchlib.utc_now(), "load_before": benchlib.load_average()}
    parts = parse_parts(a.parts)
    done = []
    for n, k in parts:
        done.append(run_part(exe, n, k, a.threads, out, extra, a.checkpoint_every, a.resume))
        print(f"-- {n} elements x {k}: {done[-1]['wall_s'] / 60:.1f} min", flush=True)
    paper = {f"{n} x {k}" for n, k in parse_parts(PAPER_PARTS)}
    ran = {f"{p['elements']} x {p['seeds']}" for p in done}
    study = {"machine": machine, "threads": a.threads, "parts": done,
             "total_wall_s": sum(p["wall_s"] for p in done),
             "parts_not_run": sorted(paper - ran, key=lambda s: int(s.split()[0]))}
    (out / "study.json").write_text(json.dumps(study, indent=2) + "\n")
    print(f"convergence study: {study['total_wall_s'] / 60:.1f} min of wall time "
          f"({machine['cpu']}, {machine['vector_width']}, {a.threads} threads); wrote {out / 'study.json'}")
    if a.markdown:
        begin, end = benchlib.markers("convergence-study", SCRIPT)
        benchlib.write_section(a.markdown, begin, end, markdown(study), "# Performance")
        print(f"wrote the section of {a.markdown}")


if __name__ == "__main__":
    main()
