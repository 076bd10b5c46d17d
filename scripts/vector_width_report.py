#!/usr/bin/python3
"""The per-beam update at two vector widths, against a previous build (docs/performance.md).

Alternated A/B runs of existing builds (it builds nothing): for each round,
each of the four builds in turn -- previous and current, each compiled for the
machine (-march=native) and for the AVX2 baseline (-march=x86-64-v3, what most
users' CPUs have, runnable on an AVX-512 CPU) -- runs
  <build>/bench/bench_lattice   the beam loop and the whole step of the
                                5700-element cylinder, 1 thread (ns per beam)
  <build>/bench/bench_kernels   update_beam one beam at a time and update_beams
                                on a cache-resident batch, full model
and the section "Vector widths" of docs/performance.md (between its markers)
gets, per benchmark and width, the median over the rounds of each round's
median, and the minimum (the machine is shared: interference only adds time).
Benchmarks the previous build lacks are shown for the current one only (the
loop shapes of update_beams: fused and staged).

Usage (Debian's python3; standard library only):
  cmake -S . -B build-native -DCMAKE_BUILD_TYPE=Release -DDBM_BUILD_TESTS=OFF -DDBM_BUILD_EXAMPLES=OFF
  cmake -S . -B build-avx2 -DCMAKE_BUILD_TYPE=Release -DDBM_BUILD_TESTS=OFF -DDBM_BUILD_EXAMPLES=OFF \\
        -DDBM_NATIVE=OFF -DCMAKE_CXX_FLAGS=-march=x86-64-v3
  (the same two from a checkout of the previous main), --target bench_lattice bench_kernels
  /usr/bin/python3 scripts/vector_width_report.py --previous OLD-native OLD-avx2 \\
        --current build-native build-avx2 [--rounds 3]
Timings are only meaningful on an otherwise idle machine.
"""

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

import benchlib

REPO = Path(__file__).resolve().parent.parent
SCRIPT = "scripts/vector_width_report.py"
BEGIN, END = benchlib.markers("vector-widths", SCRIPT)
INTRO = "# Performance\n"

LATTICE = ("(BM_beams|BM_step)<(double|float), (full|elastic)>/elements:5700/threads:1/"
           "|BM_plain_elastic_beams<double>/elements:5700|BM_beam_loop<.*>/elements:5700")
KERNELS = r"BM_update_beams?<(double|float), fx::all>$"
ROWS = [  # (benchmark run_name prefix, what it is, per-what counter)
    ("BM_beams<double, full>", "beam loop, full model, double (integrator, default loop)", "ns_per_beam"),
    ("BM_beam_loop<double, full, fused>", "update_beams fused loop, full, double", "ns_per_beam"),
    ("BM_beam_loop<double, full, staged>", "update_beams staged loop, full, double", "ns_per_beam"),
    ("BM_beams<float, full>", "beam loop, full model, float (integrator, default loop)", "ns_per_beam"),
    ("BM_beam_loop<float, full, fused>", "update_beams fused loop, full, float", "ns_per_beam"),
    ("BM_beam_loop<float, full, staged>", "update_beams staged loop, full, float", "ns_per_beam"),
    ("BM_beams<double, elastic>", "beam loop, elastic, double", "ns_per_beam"),
    ("BM_plain_elastic_beams<double>", "plain elastic loop (the stages alone), double", "ns_per_beam"),
    ("BM_step<double, full>", "whole step, full model, double", "ns_per_beam"),
    ("BM_step<float, full>", "whole step, full model, float", "ns_per_beam"),
    ("BM_update_beam<double, fx::all>", "update_beam, one beam at a time, double", "ns_per_beam"),
    ("BM_update_beams<double, fx::all>", "update_beams, cache-resident batch, double", "ns_per_beam"),
    ("BM_update_beam<float, fx::all>", "update_beam, one beam at a time, float", "ns_per_beam"),
    ("BM_update_beams<float, fx::all>", "update_beams, cache-resident batch, float", "ns_per_beam"),
]


def collect(build, min_time, copies, tag):
    """{row prefix: value} of one round for one build (each a median of 3
    repetitions), from fresh copies of its programs in the directory copies."""
    out = {}
    lattice = benchlib.fresh_copy(Path(build) / "bench" / "bench_lattice", copies, tag)
    kernels = benchlib.fresh_copy(Path(build) / "bench" / "bench_kernels", copies, tag)
    runs = [benchlib.run_benchmark(lattice, 3, min_time, LATTICE),
            benchlib.run_benchmark(kernels, 3, min_time, KERNELS)]
    for run in runs:
        for name in run.names:
            for prefix, _, counter in ROWS:
                if name == prefix or name.startswith(prefix + "/"):
                    v = run.median[name].get(counter)
                    if v is not None:
                        out[prefix] = v
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--previous", nargs=2, metavar=("NATIVE", "AVX2"), required=True)
    ap.add_argument("--current", nargs=2, metavar=("NATIVE", "AVX2"), required=True)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--min-time", default="0.3")
    ap.add_argument("--doc", default=str(REPO / "docs" / "performance.md"))
    ap.add_argument("--label-previous", default="previous main")
    a = ap.parse_args()
    builds = {("previous", "native"): a.previous[0], ("previous", "avx2"): a.previous[1],
              ("current", "native"): a.current[0], ("current", "avx2"): a.current[1]}
    for b in builds.values():
        if not (Path(b) / "bench" / "bench_lattice").exists():
            sys.exit(f"{b}: no bench/bench_lattice (build the benchmarks first)")
    samples = {k: {} for k in builds}
    load_before = benchlib.load_average()
    with tempfile.TemporaryDirectory(prefix="vector_widths_") as copies:
        for r in range(a.rounds):
            for key, build in builds.items():
                print(f"round {r + 1}/{a.rounds}: {key[0]} {key[1]} ({build})", file=sys.stderr)
                for prefix, v in collect(build, a.min_time, copies, f"{key[0]}_{key[1]}_{r}").items():
                    samples[key].setdefault(prefix, []).append(v)
    load_after = benchlib.load_average()

    native = benchlib.vector_width()
    lines = ["## Vector widths: the per-beam update compiled for AVX-512 and for AVX2", ""]
    lines.append(
        f"Machine: {benchlib.cpu_model()}, {benchlib.core_count()[0]} logical CPUs, native vector "
        f"width {native}; 'native' is `-march=native`, 'AVX2' is `-march=x86-64-v3` run on the same CPU "
        f"(the AVX2 code path, 16 vector registers, no AVX-512). {a.rounds} alternated rounds of the four "
        f"builds, each round from fresh copies of their programs; each value is the median over the rounds "
        f"of a round's median of 3 repetitions "
        f"(min-time {a.min_time} s), with the minimum over the rounds in brackets. ns per beam, "
        f"1 thread, the 5700-element cylinder (40 065 beams) for the loops and steps, a "
        f"cache-resident batch for `update_beam`/`update_beams`. Load average before/after: "
        f"{load_before} / {load_after}. {benchlib.utc_now()}. Generated by `{SCRIPT}`.")
    lines += ["", "| what | width | " + a.label_previous + " | this main | this / previous |",
              "|---|---|---|---|---|"]
    for prefix, what, _ in ROWS:
        for width in ("native", "avx2"):
            cur = samples[("current", width)].get(prefix)
            prev = samples[("previous", width)].get(prefix)
            if not cur:
                continue
            c = f"{statistics.median(cur):.1f} [{min(cur):.1f}]"
            p = f"{statistics.median(prev):.1f} [{min(prev):.1f}]" if prev else "-"
            ratio = f"{statistics.median(cur) / statistics.median(prev):.2f}" if prev else "-"
            lines.append(f"| {what} | {'native' if width == 'native' else 'AVX2'} | {p} | {c} | {ratio} |")
    benchlib.write_section(a.doc, BEGIN, END, "\n".join(lines), INTRO)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
