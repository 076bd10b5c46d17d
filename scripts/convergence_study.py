#!/usr/bin/env python3
"""The paper's convergence study in tension at 1.6 mm/s, timed: 1700 elements x 3
seeds, 5700 x 5, 13000 x 1, 22000 x 1 (paper Fig. 10-11), each run one
`cylinder_tension --lattice voronoi` process (the Voronoi lattice the recorded
parts ran on; the program's default is now the packed one) of an existing
Release build, one after the other, with the program's default time step
(dt = 0.5 dt_crit in tension, docs/accuracy-cost.md) and a checkpoint every
--checkpoint-every steps.  Prints each part's wall time and the total; writes
OUT/study.json and, with --markdown, a generated section of docs/performance.md
with the machine.

A study may be measured in parts, on different days: --record FILE (the
repository keeps docs/data/convergence_study.json) holds every part measured
so far with its own machine, date and build; the parts run now replace theirs
in it, the others are kept and shown with their dates, and the total is given
once every part of the paper's study is in it.

An interrupted study continues with --resume: finished runs are kept, an
interrupted one continues from its checkpoint (cylinder_tension --restart: the
same curve and summary bit for bit, docs/robustness.md).  A run's wall time is
then its attempts up to the checkpoint each next attempt continued from, plus
its last attempt: the work lost to the interruption is not counted.

  cmake -S . -B build-rel -DCMAKE_BUILD_TYPE=Release && cmake --build build-rel --target cylinder_tension
  /usr/bin/python3 scripts/convergence_study.py --build build-rel [--threads 2]
      [--parts 1700:3,5700:5,13000:1,22000:1] [--out results/convergence_study] [--resume]
      [--record docs/data/convergence_study.json] [--markdown docs/performance.md]

Benchmark rules apply (the total is a wall time): nothing else running on the
machine.
"""

import argparse
import datetime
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


def run_one(exe, n, seed, threads, out, extra, every, resume):
    """One run in OUT/n<N>_s<seed>: its summary and its wall time (s)."""
    d = out / f"n{n}_s{seed}"
    attempts = d.parent / f"{d.name}.attempts.json"  # beside the run: cylinder_tension owns d
    done = d / "summary.json"
    if resume and done.exists() and attempts.exists():
        record = json.loads(attempts.read_text())
        if record.get("finished"):
            print(f"== n{n}_s{seed}: finished earlier, kept", flush=True)
            return json.loads(done.read_text()), record
    record = json.loads(attempts.read_text()) if resume and attempts.exists() else {"attempts": []}
    if not record["attempts"]:
        record["load_before"] = benchlib.load_average()
    cmd = [str(exe), "--lattice", "voronoi", "--elements", str(n), "--seed", str(seed), "--speed", "0.0016",
           "--threads", str(threads), "--checkpoint-every", str(every), "--out", str(d)] + extra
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
    return json.loads(done.read_text()), record


def run_part(exe, n, seeds, threads, out, extra, every, resume):
    """One part; its "started" and "load_before" are those of its first run's
    first attempt (a part kept by --resume keeps the time it was run)."""
    runs, wall, first = [], 0.0, None
    for seed in range(1, seeds + 1):
        s, record = run_one(exe, n, seed, threads, out, extra, every, resume)
        w = sum(a["wall_s"] for a in record["attempts"])
        first = first or record
        wall += w
        runs.append({"seed": seed, "peak_stress_Pa": s["peak_stress_Pa"], "Gf_J_m2": s["Gf_J_m2"],
                     "failed": s["failed"], "steps": s["steps"], "wall_s": w,
                     "max_energy_error": s["max_energy_error"], "energy_balance_holds": s["energy_balance_holds"],
                     "restarted": "restart" in s, "dt_ratio": s["dt_ratio"]})
    started = datetime.datetime.fromtimestamp(first["attempts"][0]["start"], datetime.timezone.utc)
    return {"elements": n, "seeds": seeds, "wall_s": wall, "dt_ratio": runs[0]["dt_ratio"],
            "started": started.strftime("%Y-%m-%d %H:%M UTC"),
            "load_before": first.get("load_before", "not recorded"),
            "energy_balance_holds": all(r["energy_balance_holds"] for r in runs),
            "max_energy_error": max(r["max_energy_error"] for r in runs), "runs": runs}


def machine_text(m):
    return f"{m['cpu']}, {m['vector_width']}, {m['cores']}; {m['compiler']}; flags `{m['flags']}`"


def markdown(study):
    parts = study["parts"]
    machines = sorted({machine_text(p["machine"]) for p in parts})
    same = len(machines) == 1
    head = (f"Generated by `{SCRIPT}` (do not edit this section by hand): `cylinder_tension --lattice voronoi "
            f"--speed 0.0016 --threads {study['threads']}` per run, the program's default dt (0.5 dt_crit), one "
            f"run after the other. "
            + (f"Machine: {machines[0]}." if same else
               "Machines: " + "; ".join(f"({i + 1}) {t}" for i, t in enumerate(machines)) + "."))
    for src in dict.fromkeys(p["source"] for p in parts if p.get("source")):
        rows = [f"{p['elements']} x {p['seeds']}" for p in parts if p.get("source") == src]
        listed = rows[0] if len(rows) == 1 else ", ".join(rows[:-1]) + " and " + rows[-1]
        head += f" The {listed} row{'s' if len(rows) > 1 else ''}: {src}."
    lines = [head, "",
             "| elements | seeds | peak (MPa), per seed | G_f (J/m^2), per seed | complete failure | "
             "energy balance holds | wall (min) | measured (UTC), load average before |",
             "|---:|---:|---|---|---|---|---:|---|"]
    for p in parts:
        peaks = ", ".join(f"{r['peak_stress_Pa'] / 1e6:.3f}" for r in p["runs"])
        gfs = ", ".join(f"{r['Gf_J_m2']:.1f}" for r in p["runs"])
        failed = sum(r["failed"] for r in p["runs"])
        where = "" if same else f"; machine ({machines.index(machine_text(p['machine'])) + 1})"
        lines.append(f"| {p['elements']} | {p['seeds']} | {peaks} | {gfs} | {failed} of {len(p['runs'])} | "
                     f"{'yes' if p['energy_balance_holds'] else 'NO'} ({p['max_energy_error']:.2g}) | "
                     f"{p['wall_s'] / 60:.1f} | {p['started']}; {p['load_before']}{where} |")
    total = study["total_wall_s"] / 60
    missing = study["parts_not_run"]
    days = sorted({p["started"][:10] for p in parts})
    lines.append("")
    if missing:
        lines.append(f"Parts run: {total:.1f} minutes of wall time. **Partial study**: not run "
                     f"{', '.join(missing)}; the study's total is not measured.")
    else:
        verdict = "met" if total <= TARGET_MIN else "**not met**"
        when = "" if len(days) == 1 else f" (the sum of its parts, measured on {', '.join(days)})"
        lines.append(f"Total: **{total:.1f} minutes** of wall time for the whole study{when} (target "
                     f"{TARGET_MIN:.0f} minutes on 2 cores: {verdict}).")
    return "\n".join(lines)


def merge(record_parts, ran):
    """The record's parts with this invocation's in place of theirs, by size."""
    key = lambda p: (p["elements"], p["seeds"])
    merged = {key(p): p for p in record_parts}
    merged.update({key(p): p for p in ran})
    return sorted(merged.values(), key=key)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build-rel")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--parts", default=PAPER_PARTS, help="elements:seeds,... (default: the paper's study)")
    ap.add_argument("--out", default="results/convergence_study")
    ap.add_argument("--dt-ratio", help="dt / dt_crit (default: the program's)")
    ap.add_argument("--checkpoint-every", type=int, default=20000, help="steps between a run's checkpoints")
    ap.add_argument("--resume", action="store_true", help="keep finished runs, continue an interrupted one")
    ap.add_argument("--record", help="the parts measured so far (JSON): kept where not run now, updated with "
                    "this run's (docs/data/convergence_study.json)")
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
    machine = {"cpu": benchlib.cpu_model(), "vector_width": benchlib.vector_width(),
               "cores": f"{logical} logical CPUs ({usable} usable)", "compiler": benchlib.compiler(cache),
               "flags": benchlib.compile_flags(a.build, "cylinder_tension", cache, subdir="examples")}
    # When, and on what load: per part (run_part's "started", "load_before"), not per invocation.
    parts = parse_parts(a.parts)
    done = []
    for n, k in parts:
        done.append(run_part(exe, n, k, a.threads, out, extra, a.checkpoint_every, a.resume))
        done[-1]["machine"], done[-1]["threads"] = machine, a.threads
        print(f"-- {n} elements x {k}: {done[-1]['wall_s'] / 60:.1f} min", flush=True)
    if a.record:
        record = Path(a.record)
        earlier = json.loads(record.read_text())["parts"] if record.exists() else []
        for p in earlier:
            if p["threads"] != a.threads:
                sys.exit(f"convergence_study: {record} holds {p['elements']} x {p['seeds']} run with "
                         f"--threads {p['threads']}, this run uses {a.threads}: one study, one thread count")
        done = merge(earlier, done)
        record.parent.mkdir(parents=True, exist_ok=True)
        record.write_text(json.dumps({"parts": done}, indent=2) + "\n")
        print(f"updated {record}: {len(done)} parts")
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
