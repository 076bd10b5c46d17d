#!/usr/bin/python3
"""What contacts between unbonded elements cost: bench_contact's whole step with them off and on.

usage: contact_cost_report.py [--builds DIR ...] [--rounds K] [--doc docs/performance.md]

Runs bench/bench_contact of each Release build (one integrator step of the 5700-element packed
cylinder under compression, before any pair closes and past the compressive peak, 1 and 2
threads) K times, the builds alternated round by round, each round from a fresh copy of the
program, and writes the medians of the rounds' ns per element-step, and the ratio on / off,
between the section's markers in docs/performance.md. A build's vector width is read from its
flags (-march=x86-64-v3: AVX2; -march=native: this CPU's). Run it with nothing else on the machine.

  cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DDBM_BUILD_BENCHMARKS=ON
  cmake -S . -B build-bench-avx2 -DCMAKE_BUILD_TYPE=Release -DDBM_BUILD_BENCHMARKS=ON \
        -DDBM_NATIVE=OFF -DCMAKE_CXX_FLAGS=-march=x86-64-v3
  cmake --build build-bench --target bench_contact    (and build-bench-avx2)
  scripts/contact_cost_report.py --builds build-bench build-bench-avx2
"""
import argparse
import pathlib
import statistics
import tempfile

import benchlib

SCRIPT = "scripts/contact_cost_report.py"
STATES = [("BM_step_contacts", "rising, no pair closed"), ("BM_step_contacts_past_peak", "past the peak (0.8 of it)")]


def width(build):
    flags = benchlib.compile_flags(build, "bench_contact", benchlib.cmake_cache(build))
    if "x86-64-v3" in flags:
        return "AVX2"
    return benchlib.vector_width() if "native" in flags else f"default flags ({flags})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--builds", nargs="+", default=["build-bench"])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--doc", default=str(pathlib.Path(__file__).resolve().parents[1] / "docs" / "performance.md"))
    a = ap.parse_args()
    per = {b: {} for b in a.builds}
    extra = {b: {} for b in a.builds}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(a.rounds):
            for i, b in enumerate(a.builds):
                exe = pathlib.Path(b) / "bench" / "bench_contact"
                r = benchlib.run_benchmark(benchlib.fresh_copy(exe, tmp, f"b{i}r{k}"), 1, min_time=0.5)
                for name in r.names:
                    per[b].setdefault(name, []).append(r.median[name]["ns_per_element"])
                    extra[b][name] = r.median[name]
                context = r.context
    rows = ["| width | state | threads | off (ns per element-step) | on | on / off | candidate pairs "
            "| pairs in contact | rebuilds per step |", "|---|---|---|---|---|---|---|---|---|"]
    for b in a.builds:
        med = {n: statistics.median(v) for n, v in per[b].items()}
        for prefix, state in STATES:
            for t in (1, 2):
                off = next(n for n in med if n.startswith(f"{prefix}<off>/elements:5700/threads:{t}"))
                on = next(n for n in med if n.startswith(f"{prefix}<on>/elements:5700/threads:{t}"))
                e = extra[b][on]
                rows.append(f"| {width(b)} | {state} | {t} | {med[off]:.1f} | {med[on]:.1f} | {med[on] / med[off]:.3f} "
                            f"| {e.get('candidate_pairs', 0):.0f} | {e.get('pairs_in_contact', 0):.0f} "
                            f"| {e.get('rebuilds_per_step', 0):.3g} |")
    text = ("## Contacts between unbonded elements: their cost\n\n"
            "The whole integrator step of the 5700-element packed cylinder shortened at its ends "
            "(`bench/bench_contact.cpp`), contacts off and on (`integrator::enable_contacts`, default "
            "options), in two states: rising, before any pair closes (what a tension lattice pays), and "
            "past the compressive peak, each with its own run there (without contacts, unbonded pairs "
            f"interpenetrate). Medians of {a.rounds} rounds, the builds alternated, each round from a fresh "
            "copy of the program. Off, the step pays one branch; on, the Verlet list's check of the "
            "elements' displacements, its rebuilds and the pairs' springs.\n\n" + "\n".join(rows) +
            f"\n\n{benchlib.cpu_model()} (native width {benchlib.vector_width()}), {benchlib.utc_now()}, load "
            f"{benchlib.load_average(context)}.")
    begin, end = benchlib.markers("contact-cost", SCRIPT)
    benchlib.write_section(a.doc, begin, end, text, "")
    print(text)


if __name__ == "__main__":
    main()
