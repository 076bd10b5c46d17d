#!/usr/bin/python3
"""A/B of two builds of one Google Benchmark program: alternated rounds
(base, new, base, new, ...), each round the median of its repetitions; prints,
per benchmark the two have, the median over the rounds of a counter (default
ns_per_beam), the new / base ratio and the largest spread of the rounds, with
the machine and the load average.  Benchmarks only one build has are printed
with the other column empty.

usage: scripts/ab_bench.py BASE_EXE NEW_EXE --filter REGEX [--rounds 3]
                           [--repetitions 3] [--min-time 0.3] [--field ns_per_beam]
Run it on an idle machine (no build, no other job): the rounds alternate so that
a drift of the machine's speed shows in the spread instead of in the ratio.
Each round runs a fresh copy of each program (--same-files: the files given):
where a file's pages sit in memory can make one and the same binary take
1.5 times as long (docs/performance.md, "Benchmarking: where a binary's pages
sit"), so a bad placement shows in the spread instead of biasing one side.
"""
import argparse
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchlib  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("--filter", required=True)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--min-time", default="0.3")
    ap.add_argument("--field", default="ns_per_beam")
    ap.add_argument("--same-files", action="store_true", help="run the given files, not a copy per round")
    a = ap.parse_args()
    print(f"{benchlib.utc_now()}: {benchlib.cpu_model()}, {benchlib.core_count()[0]} cores, "
          f"native {benchlib.vector_width()}; load average before {benchlib.load_average()}")
    rounds = {"base": [], "new": []}
    with tempfile.TemporaryDirectory(prefix="ab_bench_") as tmp:
        for k in range(a.rounds):
            for which, exe in (("base", a.base), ("new", a.new)):
                if not a.same_files:
                    exe = benchlib.fresh_copy(exe, tmp, f"{which}{k}")
                r = benchlib.run_benchmark(exe, a.repetitions, a.min_time, a.filter)
                rounds[which].append({n: r.median[n].get(a.field) for n in r.names})
    names = []
    for which in ("base", "new"):
        for rd in rounds[which]:
            names += [n for n in rd if n not in names]
    print(f"load average after {benchlib.load_average()}")
    print(f"| benchmark | base ({a.field}) | new | new / base | largest spread of the rounds |")
    print("|---|---:|---:|---:|---:|")
    for n in names:
        med, spread = {}, []
        for which in ("base", "new"):
            v = [rd[n] for rd in rounds[which] if rd.get(n) is not None]
            if v:
                med[which] = statistics.median(v)
                spread.append((max(v) - min(v)) / med[which] if med[which] else 0.0)
        b, w = med.get("base"), med.get("new")
        ratio = f"{w / b:.3f}" if b and w else ""
        print(f"| {n} | {'' if b is None else f'{b:.2f}'} | {'' if w is None else f'{w:.2f}'} | {ratio} | "
              f"{max(spread):.1%} |")


if __name__ == "__main__":
    main()
