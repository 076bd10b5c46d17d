#!/usr/bin/python3
"""How fast could update_beam's cheapest path be? (docs/performance.md, "update_beam: a bound")

bench_kernels' BM_update_beam_far runs one_beam_step's first branch for every
beam (undamaged, far below the elastic limit: no law), one beam at a time: the
floor of update_beam.  This script measures what that floor would be if stage 1
(the kinematics, docs/model.md section 2) had none of its long-latency
operations, by building bench_kernels from patched copies of the sources at
HEAD (`git archive`; the working tree and the library are not touched):

  as is          HEAD's sources;
  branch forced  one_beam_step takes the far branch unconditionally (the
                 variants below change values, which would change the branch;
                 this one shows that forcing it costs nothing by itself);
  no atan2       forced, and the torsion's atan2 replaced by its sine;
  no sqrt, div   forced, every kernel_sqrt replaced by one multiply-add and
                 stage 1's five divisions by one multiply each;
  none of them   forced, no atan2, no sqrt, no division;
  two lanes      the branch as is, and stage 1's work for the two ends (end
                 axes, transports, tilts) in the two lanes of a GCC vector
                 (scripts/update_beam_bound_two_lanes.patch): fewer
                 instructions, the same operations.

The patched variants compute wrong numbers (two lanes: the same numbers but
for rounding): they are timing bounds, not kernels.  Each is built at the machine's width (-march=native) and at the AVX2
baseline (-march=x86-64-v3, with --widths); the rounds alternate the variants,
each round runs fresh copies of the programs (benchlib.fresh_copy), and the
section "update-beam-bound" of docs/performance.md gets the median over the
rounds of each round's median.

Usage (Debian's python3, a git checkout, cmake and a C++ compiler):
  /usr/bin/python3 scripts/update_beam_bound.py [--rounds 3] [--widths native,avx2]
                   [--work DIR] [--doc docs/performance.md]
Run it on an otherwise idle machine (it builds first, then times).
"""

import argparse
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

import benchlib

REPO = Path(__file__).resolve().parent.parent
SCRIPT = "scripts/update_beam_bound.py"
BEGIN, END = benchlib.markers("update-beam-bound", SCRIPT)
BENCH = "BM_update_beam_far<double>"
TWO_LANES_PATCH = REPO / "scripts" / "update_beam_bound_two_lanes.patch"

# (file, text at HEAD, replacement): each text must occur exactly once.  The
# macros exist only in the scratch copy; DBM_BOUND_DIV is defined beside its uses.
PATCHES = [
    ("include/dbm/beam.hpp",
     "  k.theta_t = kernel_atan2(sin_t, cos_t);",
     "#ifdef DBM_BOUND_NO_ATAN\n  k.theta_t = sin_t;\n#else\n  k.theta_t = kernel_atan2(sin_t, cos_t);\n#endif"),
    ("include/dbm/beam.hpp", "k.inv_L = T(1) / k.L;", "k.inv_L = DBM_BOUND_DIV(k.L);"),
    ("include/dbm/beam.hpp", "const T inv_n12 = T(1) / (n1 * n2);", "const T inv_n12 = DBM_BOUND_DIV(n1 * n2);"),
    ("include/dbm/beam.hpp",
     "const T inv_y = T(1) / kernel_sqrt(T(ey[0] * ey[0] + ey[1] * ey[1] + ey[2] * ey[2]));",
     "const T inv_y = DBM_BOUND_DIV(kernel_sqrt(T(ey[0] * ey[0] + ey[1] * ey[1] + ey[2] * ey[2])));"),
    ("include/dbm/beam.hpp", "const T inv_sc = T(1) / (s_safe * c_safe);",
     "const T inv_sc = DBM_BOUND_DIV(s_safe * c_safe);"),
    ("include/dbm/beam.hpp", "namespace detail {\n\n/// The beam's kinematics",
     "#ifdef DBM_BOUND_NO_DIV\n#define DBM_BOUND_DIV(x) (T(1.0000001) * (x))\n#else\n"
     "#define DBM_BOUND_DIV(x) (T(1) / (x))\n#endif\nnamespace detail {\n\n/// The beam's kinematics"),
    ("include/dbm/detail/branch_free_math.hpp", "  using std::sqrt;\n  return sqrt(x);",
     "#ifdef DBM_BOUND_NO_SQRT\n  return x * T(0.5) + T(0.5);\n#else\n  using std::sqrt;\n  return sqrt(x);\n#endif"),
    ("include/dbm/beam_kernel.hpp",
     "    if (detail::far_below_elastic_limit<Model>(c, s, k, detail::one_beam_margin<T>())) {",
     "#ifdef DBM_BOUND_FORCE_FAR\n    if (true) {\n#else\n"
     "    if (detail::far_below_elastic_limit<Model>(c, s, k, detail::one_beam_margin<T>())) {\n#endif"),
]

VARIANTS = [  # (key, label, defines)
    ("as_is", "as is (HEAD)", []),
    ("forced", "far branch forced", ["FORCE_FAR"]),
    ("no_atan", "forced, no atan2", ["FORCE_FAR", "NO_ATAN"]),
    ("no_sqrt_div", "forced, no sqrt, no division", ["FORCE_FAR", "NO_SQRT", "NO_DIV"]),
    ("none", "forced, none of them", ["FORCE_FAR", "NO_ATAN", "NO_SQRT", "NO_DIV"]),
    ("two_lanes", "the two ends in two lanes (branch as is)", ["TWO_LANES"]),
]
WIDTHS = {"native": ("ON", ""), "avx2": ("OFF", "-march=x86-64-v3")}  # DBM_NATIVE, extra flags


def sh(cmd, **kw):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    if p.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))} failed ({p.returncode}):\n{p.stdout[-4000:]}")
    return p.stdout


def patched_tree(dest):
    """HEAD's tree in dest, with PATCHES applied; returns HEAD's short hash."""
    head = sh(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"]).strip()
    if sh(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=no"]).strip():
        print("note: the working tree has changes; the bound is measured on HEAD's sources", file=sys.stderr)
    tar = dest / "head.tar"
    sh(["git", "-C", str(REPO), "archive", "-o", str(tar), "HEAD"])
    src = dest / "src"
    with tarfile.open(tar) as t:
        t.extractall(src)
    # The two-lane variant's code, under its own macro (inactive in the others).
    sh(["git", "apply", str(TWO_LANES_PATCH)], cwd=str(src))
    for rel, old, new in PATCHES:
        p = src / rel
        text = p.read_text()
        if text.count(old) != 1:
            sys.exit(f"{rel}: expected once, found {text.count(old)} times: {old!r}\n"
                     "(the kernel changed: update this script's PATCHES)")
        p.write_text(text.replace(old, new))
    return head, src


def build(src, work, key, defines, width, jobs):
    b = work / f"build-{width}-{key}"
    native, extra = WIDTHS[width]
    flags = " ".join([extra] + [f"-DDBM_BOUND_{d}" for d in defines]).strip()
    sh(["cmake", "-S", str(src), "-B", str(b), "-DCMAKE_BUILD_TYPE=Release", "-DDBM_BUILD_TESTS=OFF",
        "-DDBM_BUILD_EXAMPLES=OFF", f"-DDBM_NATIVE={native}", f"-DCMAKE_CXX_FLAGS={flags}"])
    sh(["cmake", "--build", str(b), "--target", "bench_kernels", f"-j{jobs}"])
    return b


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--min-time", default="0.5")
    ap.add_argument("--widths", default="native,avx2")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--work", help="scratch directory (default: a temporary one, removed)")
    ap.add_argument("--doc", default=str(REPO / "docs" / "performance.md"))
    a = ap.parse_args()
    widths = [w for w in a.widths.split(",") if w]
    for w in widths:
        if w not in WIDTHS:
            sys.exit(f"--widths: {w!r} is not one of {', '.join(WIDTHS)}")
    if a.rounds < 1 or a.repetitions < 1:
        sys.exit("--rounds and --repetitions must be at least 1")
    with tempfile.TemporaryDirectory(prefix="update_beam_bound_") as tmp:
        work = Path(a.work) if a.work else Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        head, src = patched_tree(work)
        builds = {}
        for w in widths:
            for key, _, defines in VARIANTS:
                print(f"building {w} {key}", file=sys.stderr)
                builds[(w, key)] = build(src, work, key, defines, w, a.jobs)
        cache = benchlib.cmake_cache(builds[(widths[0], "as_is")])
        flags = benchlib.compile_flags(builds[(widths[0], "as_is")], "bench_kernels", cache)
        load_before, started = benchlib.load_average(), benchlib.utc_now()
        samples = {k: [] for k in builds}
        copies = work / "copies"
        copies.mkdir(exist_ok=True)
        for r in range(a.rounds):
            for (w, key), b in builds.items():
                exe = benchlib.fresh_copy(b / "bench" / "bench_kernels", copies, f"{r}_{w}_{key}")
                run = benchlib.run_benchmark(exe, a.repetitions, a.min_time, f"^{BENCH}$")
                if BENCH not in run.median:
                    sys.exit(f"{exe}: no {BENCH} in its output")
                samples[(w, key)].append(run.median[BENCH]["ns_per_beam"])
                share = run.median[BENCH].get("far_below_share")
                if key == "as_is" and share != 1.0:
                    sys.exit(f"{w}: as is, far_below_share = {share}, not 1: "
                             "the benchmark no longer runs the far branch only")
                print(f"round {r + 1}: {w} {key}: {samples[(w, key)][-1]:.2f} ns", file=sys.stderr)
        load_after, ended = benchlib.load_average(), benchlib.utc_now()

    med = {k: statistics.median(v) for k, v in samples.items()}
    spread = {k: (max(v) - min(v)) / statistics.median(v) for k, v in samples.items()}
    names = {"native": f"native ({benchlib.vector_width()})", "avx2": "AVX2 (`-march=x86-64-v3`)"}
    lines = [
        "### update_beam: a bound on its cheapest path",
        "",
        f"Generated by `{SCRIPT}`; do not edit this section by hand. `bench_kernels` "
        f"`{BENCH}` (4096 beams, each one undamaged and far below its elastic limit: "
        "`one_beam_step`'s first branch, no law), built from patched copies of the sources "
        f"at {head}: the variants below replace stage 1's long-latency operations by a "
        "multiply each (their numbers are wrong: timing bounds, not kernels), or compute the "
        "two ends' work in two lanes. ns per beam, "
        f"median over {a.rounds} alternated rounds (each the median of {a.repetitions} "
        "repetitions, a fresh copy of the program per round); spread = (max - min) / median "
        "of the rounds.",
        "",
        f"- CPU: {benchlib.cpu_model()} ({benchlib.core_count()[0]} logical CPUs), "
        f"native width {benchlib.vector_width()}",
        f"- Compiler: {benchlib.compiler(cache)}",
        f"- Flags (native build, before the variant's defines): `{flags}`",
        f"- Run: {started} to {ended}; load average before {load_before}, after {load_after}",
        "",
        "| variant | " + " | ".join(f"{names[w]} ns/beam | / as is | spread" for w in widths) + " |",
        "|---|" + "---:|---:|---:|" * len(widths),
    ]
    for key, label, _ in VARIANTS:
        cells = []
        for w in widths:
            cells += [f"{med[(w, key)]:.1f}", f"{med[(w, key)] / med[(w, 'as_is')]:.2f}",
                      f"{spread[(w, key)]:.1%}"]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    lines.append("")
    best = min(med[(w, "none")] for w in widths)
    lines.append(f"Without any square root, division or atan2 in stage 1 the far path still takes "
                 f"{best:.1f} ns per beam at best"
                 + (": above the 60 ns target." if best > 60 else ": within the 60 ns target.")
                 + " What is left is the multiply-adds, loads and stores of the model's stage 1 "
                 "(two quaternion products, two transports, the frame, two tilts), the branch's "
                 "test and the loads.")
    lines.append("")
    lanes = {w: med[(w, "two_lanes")] / med[(w, "as_is")] for w in widths}
    gain = 1 - min(lanes.values())
    verdict = "."
    if gain < 0.1:
        verdict = ((f": fewer instructions for the same operations take at most {gain:.0%} off"
                    if gain > 0 else ": fewer instructions for the same operations take nothing off")
                   + "; the instruction count is not what sets the path's time.")
    lines.append("The two ends' work in two lanes: " + ", ".join(
        f"{names[w]} {med[(w, 'two_lanes')]:.1f} against {med[(w, 'as_is')]:.1f} ({lanes[w]:.2f})"
        for w in widths) + verdict)
    benchlib.write_section(a.doc, BEGIN, END, "\n".join(lines), "# Performance\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
