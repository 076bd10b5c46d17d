#!/usr/bin/python3
"""What contacts between unbonded elements cost: bench_contact's whole step with them off and on.

usage: contact_cost_report.py [--build DIR] [--rounds K] [--doc docs/performance.md]

Runs bench/bench_contact of a Release build (one integrator step of the 5700-element packed
cylinder under compression, 1 and 2 threads) K times, each round from a fresh copy of the program,
and writes the medians of the rounds' ns per element-step, and the ratio on / off, between the
section's markers in docs/performance.md. Run it with nothing else on the machine.

  cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DDBM_BUILD_BENCHMARKS=ON
  cmake --build build-bench --target bench_contact
  scripts/contact_cost_report.py --build build-bench
"""
import argparse
import pathlib
import statistics
import tempfile

import benchlib

SCRIPT = "scripts/contact_cost_report.py"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build-bench")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--doc", default=str(pathlib.Path(__file__).resolve().parents[1] / "docs" / "performance.md"))
    a = ap.parse_args()
    exe = pathlib.Path(a.build) / "bench" / "bench_contact"
    per = {}
    extra = {}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(a.rounds):
            r = benchlib.run_benchmark(benchlib.fresh_copy(exe, tmp, f"r{k}"), 1, min_time=0.5)
            for name in r.names:
                per.setdefault(name, []).append(r.median[name]["ns_per_element"])
                extra[name] = r.median[name]
            context = r.context
    med = {n: statistics.median(v) for n, v in per.items()}
    rows = ["| threads | off (ns per element-step) | on | on / off | candidate pairs | rebuilds per step |",
            "|---|---|---|---|---|---|"]
    for t in (1, 2):
        off, on = f"BM_step_contacts<off>/elements:5700/threads:{t}", f"BM_step_contacts<on>/elements:5700/threads:{t}"
        off = next(n for n in med if n.startswith(off))
        on = next(n for n in med if n.startswith(on))
        rows.append(f"| {t} | {med[off]:.1f} | {med[on]:.1f} | {med[on] / med[off]:.3f} "
                    f"| {extra[on].get('candidate_pairs', 0):.0f} | {extra[on].get('rebuilds_per_step', 0):.3g} |")
    text = ("## Contacts between unbonded elements: their cost\n\n"
            "The whole integrator step of the 5700-element packed cylinder shortened at its ends "
            "(`bench/bench_contact.cpp`), contacts off and on (`integrator::enable_contacts`, default "
            f"options), medians of {a.rounds} rounds, each from a fresh copy of the program. Off, the step "
            "pays one branch; on, the Verlet list's check of the elements' displacements, its rebuilds "
            "and the pairs' springs.\n\n" + "\n".join(rows) +
            f"\n\n{benchlib.cpu_model()}, {benchlib.vector_width()}, {benchlib.utc_now()}, load "
            f"{benchlib.load_average(context)}.")
    begin, end = benchlib.markers("contact-cost", SCRIPT)
    benchlib.write_section(a.doc, begin, end, text, "")
    print(text)


if __name__ == "__main__":
    main()
