#!/usr/bin/python3
"""Accuracy-cost table of the curvilinear-excess rules (docs/model.md section 3).

Runs two programs of an existing build (it builds nothing):
  <build>/bench/bench_curvilinear     Google Benchmark, ns per evaluation
  <build>/bench/curvilinear_accuracy  relative error vs a long double reference
and writes
  docs/accuracy-cost.md                      section "Curvilinear rule"
  docs/img/curvilinear_error_vs_slope.png    error vs slope, double inputs
  docs/img/curvilinear_error_vs_cost.png     error at 0.1 rad vs ns/eval

Only the part of docs/accuracy-cost.md between the curvilinear-rule markers is
replaced, so other sections of that file survive a rerun.

Usage (Debian's python3 with python3-matplotlib):
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  cmake --build build --target bench_curvilinear curvilinear_accuracy
  /usr/bin/python3 scripts/accuracy_cost_curvilinear.py [build-dir]
Timings are only meaningful on an otherwise idle machine.
"""

import argparse
import csv
import io
import math
import os
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import benchlib  # noqa: E402  (scripts/benchlib.py: machine, benchmark runs, doc sections)

REPO = Path(__file__).resolve().parent.parent
FLOAT_U = 2.0**-24  # unit roundoff of float
DOUBLE_U = 2.0**-53
TABLE_SLOPES = [1e-8, 1e-4, 1e-2, 0.1, 1.0]
RELEVANT_MAX_SLOPE = 0.1  # beams are cut at slopes ~0.05-0.1 rad
# Accuracy target of the default rule: relative error of delta_sb over slopes
# <= RELEVANT_MAX_SLOPE.  The cubic Hermite deflection is the small-slope
# (linear Euler-Bernoulli) shape: its own departure from the large-deflection
# elastica is of relative order slope^2, about 1e-2 at 0.1 rad, so a rule more
# accurate than that integrates digits the beam model does not have.
MODEL_TARGET = 1e-2
REFERENCE_ONLY = {"gsl_adaptive"}  # verification tool, not a hot-path rule
BEGIN, END = benchlib.markers("curvilinear-rule", "scripts/accuracy_cost_curvilinear.py")
DOC_INTRO = "# Accuracy and cost of the numerical choices"


def rule_order(name):
    if name == "second_order":
        return (0, 0)
    m = re.fullmatch(r"gauss_legendre_(\d+)", name)
    if m:
        return (1, int(m.group(1)))
    return (2, 0)


def display(name):
    m = re.fullmatch(r"gauss_legendre_(\d+)", name)
    return f"gauss_legendre<{m.group(1)}>" if m else name


# ---- measurements --------------------------------------------------------------


def run_benchmark(exe, repetitions, min_time):
    """ns per evaluation (median over the repetitions) and its spread, keyed by
    (rule, scalar), from the benchmarks curvilinear/<rule>/<scalar>."""
    res = benchlib.run_benchmark(exe, repetitions, min_time=min_time, filter="^curvilinear/")
    cost, spread = {}, {}
    for name in res.names:
        _, rule, scalar = name.split("/")
        cost[(rule, scalar)] = res.median[name]["ns_per_eval"]
        spread[(rule, scalar)] = res.spread[name]["ns_per_eval"]
    return cost, spread, res.context, res.arguments


def run_accuracy(exe):
    rc, out, err = benchlib.run([str(exe)])
    if not out.strip():
        sys.exit(f"{exe} produced no table ({rc}):\n{err}")
    err_table = {}
    for r in csv.DictReader(io.StringIO(out)):
        err_table.setdefault((r["rule"], r["scalar"]), {})[float(r["slope"])] = (
            float(r["max_rel_error"]), r["worst_shape"])
    checks = [line for line in err.splitlines() if line.strip()]
    return err_table, checks, rc == 0


def at(errs, slope):
    """Error at the grid slope closest to `slope` (the grid holds every table slope)."""
    s = min(errs, key=lambda x: abs(math.log(x / slope)))
    return errs[s][0]


def max_upto(errs, slope):
    return max(e for s, (e, _) in errs.items() if s <= slope * (1 + 1e-9))


def valid_upto(errs, tol):
    """Largest grid slope such that the error stays <= tol at it and below it."""
    best = None
    for s in sorted(errs):
        if errs[s][0] > tol:
            break
        best = s
    return best


# ---- plots ---------------------------------------------------------------------


def short(name):
    m = re.fullmatch(r"gauss_legendre_(\d+)", name)
    return f"GL{m.group(1)}" if m else name


def plot_error_vs_slope(err_table, rules, path):
    fig, ax = plt.subplots(figsize=(8, 5.5))
    cmap = plt.get_cmap("tab10")
    for i, rule in enumerate(rules):
        errs = err_table[(rule, "double")]
        xs = sorted(errs)
        ys = [max(errs[s][0], 1e-18) for s in xs]
        style = "--" if rule in REFERENCE_ONLY else "-"
        # gauss_legendre<1> and <2> coincide at 1: draw the first one wider, underneath
        wide = rule == "gauss_legendre_1"
        ax.loglog(xs, ys, style, marker="o", markersize=2.5, color=cmap(i % 10),
                  lw=4 if wide else 1.5, zorder=1 if wide else 2, label=display(rule))
    for u, txt in ((FLOAT_U, "float unit roundoff $2^{-24}$"),
                   (DOUBLE_U, "double unit roundoff $2^{-53}$")):
        ax.axhline(u, color="k", lw=0.8, ls=":")
        ax.text(1e-8, u / 6, txt, fontsize=8)
    ax.axvspan(0.05, 0.1, color="0.85", zorder=0)
    ax.text(0.05, 3e-18, "cut", fontsize=8)
    ax.set_xlabel("end slope magnitude (rad)")
    ax.set_ylabel("max relative error over shapes")
    ax.set_title("Curvilinear excess: relative error vs slope (double inputs)")
    ax.set_ylim(1e-18, 3)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=8, ncol=2, loc="upper left", bbox_to_anchor=(0.0, 0.93))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_error_vs_cost(err_table, cost, rules, path):
    fig, ax = plt.subplots(figsize=(8, 5.5))
    pts = {}
    for scalar in ("double", "float"):
        for rule in rules:
            if (rule, scalar) in cost:
                pts[(rule, scalar)] = (cost[(rule, scalar)],
                                       max(at(err_table[(rule, scalar)], 0.1), 1e-18))
    for rule in rules:  # join the float and double point of each rule
        if (rule, "double") in pts and (rule, "float") in pts:
            (x0, y0), (x1, y1) = pts[(rule, "double")], pts[(rule, "float")]
            ax.loglog([x0, x1], [y0, y1], color="0.7", lw=0.8, zorder=1)
    for scalar, kw in (("double", dict(marker="o", color="C0")),
                       ("float", dict(marker="s", markerfacecolor="none", color="C3"))):
        xy = [pts[(r, scalar)] for r in rules if (r, scalar) in pts]
        ax.loglog([p[0] for p in xy], [p[1] for p in xy], ls="none", markersize=7, zorder=3,
                  label=f"{scalar} inputs", **kw)
    for i, rule in enumerate(rules):
        if (rule, "double") in pts:
            # alternate label sides so neighbours (GL1/GL2, GL3/GL4, ...) do not collide
            dy = 6 if i % 2 else -12
            ax.annotate(short(rule), pts[(rule, "double")], textcoords="offset points",
                        xytext=(6, dy), fontsize=8)
    ax.axhline(FLOAT_U, color="k", lw=0.8, ls=":")
    ax.text(ax.get_xlim()[0] * 1.1, FLOAT_U * 1.4, "float unit roundoff $2^{-24}$", fontsize=8)
    ax.set_xlabel("ns per evaluation (median, throughput of independent evaluations)")
    ax.set_ylabel("max relative error at slope 0.1 rad")
    ax.set_title("Curvilinear excess: error at 0.1 rad vs cost (GLN = gauss_legendre<N>)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ---- document ------------------------------------------------------------------


def sci(x):
    if x == 0:
        return "0"
    return f"{x:.1e}".replace("e-0", "e-").replace("e+0", "e+")


def ns(x):
    return f"{x:.1f}" if x < 100 else f"{x:.0f}"


def points(rule):
    """Square roots (and divisions) per evaluation: N for gauss_legendre<N>, 0 for second_order."""
    m = re.fullmatch(r"gauss_legendre_(\d+)", rule)
    return int(m.group(1)) if m else 0


def recommend(err_table, cost, rules):
    """Cheapest hot-path rule whose double-input error stays below MODEL_TARGET for every
    slope <= RELEVANT_MAX_SLOPE.  Cheapest means fewest square roots: the cost of these
    rules grows with the number of sqrt/div pairs by construction, and ranking by the
    measured ns instead would let timing noise pick between neighbours (e.g. N and N + 1)."""
    eligible = [r for r in rules if r not in REFERENCE_ONLY and (r, "double") in cost
                and max_upto(err_table[(r, "double")], RELEVANT_MAX_SLOPE) <= MODEL_TARGET]
    if not eligible:
        return None
    return min(eligible, key=lambda r: (points(r), cost[(r, "double")]))


def ns_per_point(cost, rules, scalar):
    """Least-squares slope of ns/eval against N over the gauss_legendre rules."""
    xy = [(points(r), cost[(r, scalar)]) for r in rules
          if r.startswith("gauss_legendre_") and (r, scalar) in cost]
    if len(xy) < 2:
        return float("nan")
    mx = sum(x for x, _ in xy) / len(xy)
    my = sum(y for _, y in xy) / len(xy)
    return sum((x - mx) * (y - my) for x, y in xy) / sum((x - mx) ** 2 for x, _ in xy)


def reasoning(err_table, cost, rules, choice):
    E = lambda r, s="double": at(err_table[(r, s)], 0.1)  # noqa: E731
    C = lambda r, s="double": cost[(r, s)]  # noqa: E731
    # rounding floor of float evaluation: float-input error at slopes <= 1e-4, where the
    # truncation error of every usable rule is far below u
    floor_rules = [r for r in rules
                   if r not in REFERENCE_ONLY and (r, "float") in err_table
                   and max_upto(err_table[(r, "double")], 1e-4) < 1e-3 * FLOAT_U]
    floors = [max_upto(err_table[(r, "float")], 1e-4) / FLOAT_U for r in floor_rules]
    floor_names = ", ".join(f"`{display(r)}`" for r in floor_rules)
    floor_lo, floor_hi = (min(floors), max(floors)) if floors else (float("nan"),) * 2
    lines = []
    lines.append(
        "Where the rule matters. A beam is cut when its mixed opening reaches about "
        "`delta_u ~ alpha * eps_e * L0 * (a few)`, i.e. `delta_sb / L` of order 1e-3, which "
        "for the Hermite shape means end slopes of about 0.05-0.1 rad. Past that the beam is "
        "gone, so the requirement is judged on slopes <= 0.1 rad; the 1 rad column is for "
        "information only.")
    lines.append(
        f"Accuracy target: relative error of `delta_sb` at most {MODEL_TARGET:g} for slopes "
        "<= 0.1 rad. The cubic Hermite deflection of docs/model.md section 3 is the small-slope "
        "(linear Euler-Bernoulli) shape of the beam; its own departure from the large-deflection "
        "elastica is of relative order slope^2 (about 1e-2 at 0.1 rad), so integrating the "
        "cubic more accurately than that adds digits the beam model does not have. Besides, "
        "`delta_sb` only enters the comparison of the mixed opening with "
        "`delta~_e = alpha eps_e L0`, whose parameters are calibrated to a few per cent. "
        "Float evaluation itself leaves "
        f"{floor_lo:.1f}-{floor_hi:.1f} u (u = 2^-24 = {FLOAT_U:.2e}) of rounding error at "
        f"slopes <= 1e-4 rad ({floor_names}; float table above). The effect of the rule on "
        "the specimen tests (cylinder peak stress and G_f) is not measured yet: it belongs "
        "in this document once the lattice tests run.")
    # orders
    lines.append(
        "Orders. Each Taylor term `s^(2k)` of the integrand is a polynomial of degree 4k in t "
        "and N-point Gauss-Legendre is exact to degree 2N-1, so the first inexact term is "
        "k = 1 for N <= 2, k = 2 for N = 3, 4, k = 3 for N = 5, 6, k = 4 for N = 7, 8: the "
        "relative error goes like slope^0, slope^2, slope^4, slope^6 (second_order drops "
        "every k >= 2 term: slope^2). Within each pair the odd N is the cheaper one; the even "
        "one only has a smaller constant. `gauss_legendre<1>` and `<2>` return exactly zero "
        "for the C and the S shape respectively (their nodes sit on the zeros of y'), "
        "relative error 1 at every slope: unusable.")
    if choice is None:
        lines.append(
            "**PLACEHOLDER (default rule undecided):** no hot-path rule met the target in "
            "this run; inspect the table and decide by hand.")
        return lines
    n = points(choice)
    lines.append(
        f"**Default: `{display(choice)}`** (`dbm::curvilinear::default_rule`), the cheapest "
        f"rule that meets the target: max relative error "
        f"{sci(max_upto(err_table[(choice, 'double')], 0.1))} for slopes <= 0.1 rad, always "
        f"an overestimate, at {ns(C(choice, 'float'))} ns (float) / {ns(C(choice))} ns "
        f"(double) per evaluation"
        + (f", i.e. {n} square roots and {n} divisions." if n else ", with no square root "
           "and no division (it stays below the target up to "
           f"{valid_upto(err_table[(choice, 'double')], MODEL_TARGET):.3g} rad)."))
    lines.append(
        "Cheapest is counted in square roots (each Gauss-Legendre point is one sqrt and one "
        "division, and the measured cost grows by about "
        f"{ns_per_point(cost, rules, 'float'):.1f} ns (float) / "
        f"{ns_per_point(cost, rules, 'double'):.1f} ns (double) per point, least-squares "
        "over N), not in the measured ns directly, so that timing noise cannot pick "
        "between neighbours.")
    if choice.startswith("gauss_legendre_"):
        prev = [r for r in rules if r.startswith("gauss_legendre_") and points(r) < n
                and (r, "double") in cost]
        if prev:
            p = max(prev, key=points)
            ep = max_upto(err_table[(p, "double")], RELEVANT_MAX_SLOPE)
            lines.append(
                f"The rule with one point less, `{display(p)}`, reaches {sci(ep)} "
                f"for slopes <= 0.1 rad, above the target.")
    if "second_order" in rules and ("second_order", "double") in cost and choice != "second_order":
        so = "second_order"
        lines.append(
            f"Alternative when speed matters more: `second_order` costs {ns(C(so, 'float'))} / "
            f"{ns(C(so))} ns (no square root, {C(choice) / C(so):.0f}x cheaper in double) but "
            f"its error is {sci(E(so))} at 0.1 rad and {sci(at(err_table[(so, 'double')], 0.0562))} "
            "at 0.056 rad, always an overestimate (`sqrt(1 + x) - 1 <= x / 2`). That is a "
            f"systematic {100 * at(err_table[(so, 'double')], 0.0562):.2g}-{100 * E(so):.2g} % "
            "on `delta_sb` over the cut range, small against the calibration "
            "uncertainty of the micro parameters, so it is a legitimate choice for a code that "
            "accepts it; select it with `curvilinear_excess<curvilinear::second_order>`.")
    if choice == "second_order":
        g5, g7 = "gauss_legendre_5", "gauss_legendre_7"
        if (g5, "double") in cost and (g7, "double") in cost:
            lines.append(
                f"When the arc length of the cubic itself is wanted to high accuracy (comparing "
                f"with another code that integrates it, or slopes beyond 0.1 rad): "
                f"`gauss_legendre<5>` ({sci(E(g5))} at 0.1 rad, {ns(C(g5))} ns double, "
                f"{C(g5) / C(choice):.0f}x the default) or `gauss_legendre<7>` "
                f"({sci(E(g7))}, stays below float's roundoff up to "
                f"{valid_upto(err_table[(g7, 'double')], FLOAT_U):.3g} rad; {ns(C(g7))} ns). "
                "Select one with `dbm::model<dbm::effect::all, dbm::curvilinear::gauss_legendre<5>>`.")
    if "gauss_legendre_3" in rules and ("gauss_legendre_3", "double") in cost and choice != "gauss_legendre_3":
        g3 = "gauss_legendre_3"
        lines.append(
            f"`gauss_legendre<3>` is a poor compromise: it has the same order as second_order "
            f"(slope^2), only {E('second_order') / E(g3):.1f}x more accurate ({sci(E(g3))} at "
            f"0.1 rad), for {C(g3) / C('second_order'):.0f}x its cost. If slope^2 accuracy is "
            "enough, second_order is cheaper; if it is not, three points are not enough.")
    lines.append(
        "`gsl_adaptive` is the verification reference (double precision everywhere, a "
        "workspace allocation per call, hundreds of ns); it is not a candidate.")
    return lines


def build_section(args, build, cost, spread, ctx, bench_cmd, err_table, checks, checks_ok, rules,
                  img_rel):
    cache = benchlib.cmake_cache(build)
    date = benchlib.utc_now()
    load = benchlib.load_average(ctx)
    out = []
    w = out.append
    w("## Curvilinear rule\n")
    w("Relative error and cost of each rule of `dbm::curvilinear_excess<Rule>(L, end_slopes)` "
      "(`delta_sb = L_curve - L`, paper eq 6, 15-16, docs/model.md section 3). Generated by "
      "`scripts/accuracy_cost_curvilinear.py`; do not edit this section by hand.\n")
    w("### Machine and build\n")
    w(f"- CPU: {benchlib.cpu_model()} ({ctx.get('num_cpus', '?')} logical CPUs, "
      f"{ctx.get('mhz_per_cpu', '?')} MHz reported)")
    w(f"- Compiler: {benchlib.compiler(cache)}")
    w(f"- Flags (`bench_curvilinear`): "
      f"`{benchlib.compile_flags(build, 'bench_curvilinear', cache)}`")
    lib_bt = ctx.get("library_build_type", "?")
    w(f"- CMake build type: {cache.get('CMAKE_BUILD_TYPE', '?')}; Google Benchmark library "
      f"build type: {lib_bt}" + (" (the harness library's own build; it does not change the "
                                 "measured code, and `baseline_load` below measures the "
                                 "harness)" if lib_bt == "debug" else ""))
    w(f"- Date: {date}; load average at benchmark start: {load}")
    worst_spread = max(spread.values()) if spread else float("nan")
    w(f"- Timing: median of {args.repetitions} repetitions of `bench_curvilinear {bench_cmd}`; "
      f"largest (max - min) / median over the repetitions: {100 * worst_spread:.0f} %")
    w("")
    w("### Table\n")
    w("Max relative error over the shapes, double inputs (the rule's truncation error), and "
      "cost in ns per evaluation:\n")
    head = "| rule | " + " | ".join(f"{s:g} rad" for s in TABLE_SLOPES) + \
        " | ns/eval float | ns/eval double |"
    w(head)
    w("|" + "---|" * (len(TABLE_SLOPES) + 3))
    for r in rules:
        errs = err_table.get((r, "double"))
        if errs is None:
            continue
        cf = cost.get((r, "float"))
        cd = cost.get((r, "double"))
        w(f"| `{display(r)}` | " + " | ".join(sci(at(errs, s)) for s in TABLE_SLOPES) +
          f" | {ns(cf) if cf else '-'} | {ns(cd) if cd else '-'} |")
    bf, bd = cost.get(("baseline_load", "float")), cost.get(("baseline_load", "double"))
    if bf and bd:
        w(f"\nThe costs include the benchmark loop (load the inputs, `DoNotOptimize` the "
          f"result): {ns(bf)} ns float / {ns(bd)} ns double for a loop that only sums the "
          "inputs (`curvilinear/baseline_load`).\n")
    w("Same errors with float inputs and float evaluation (rounding floor of float "
      f"arithmetic included; u = {FLOAT_U:.2e}):\n")
    w("| rule | " + " | ".join(f"{s:g} rad" for s in TABLE_SLOPES) + " |")
    w("|" + "---|" * (len(TABLE_SLOPES) + 1))
    for r in rules:
        errs = err_table.get((r, "float"))
        if errs is not None:
            w(f"| `{display(r)}` | " + " | ".join(sci(at(errs, s)) for s in TABLE_SLOPES) + " |")
    w("")
    w(f"![relative error vs slope]({img_rel}/curvilinear_error_vs_slope.png)\n")
    w(f"![error at 0.1 rad vs cost]({img_rel}/curvilinear_error_vs_cost.png)\n")
    w("### Choice of the default rule\n")
    choice = recommend(err_table, cost, rules)
    for para in reasoning(err_table, cost, rules, choice):
        w(para + "\n")
    w("### Method\n")
    w("- Slopes: 33 magnitudes t = 10^(-8 + i/4), i = 0..32. Shapes, for each t: S "
      "(`a = b = t`), C (`a = -b = t`), one end (`a = t, b = 0`), all in the y plane, and 8 "
      "random mixes of `a_y, b_y, a_z, b_z` in `t * [-1, 1]` with random signs (fixed seed), "
      "scaled so that the largest magnitude is t. The error at t is the max over the 11 "
      "shapes. Chord L = 1.234e-3.")
    w("- Slopes and L are rounded to the scalar type first and the reference is computed from "
      "the rounded values, so the error is the rule's, not the input's.")
    w("- Reference: long double composite Gauss-Legendre (64 panels x 16 points, nodes "
      "computed by Newton iteration in `curvilinear_accuracy.cpp`, not the library's tables) "
      "of `s^2 / (1 + sqrt(1 + s^2))`. Checks of the reference from this run:")
    for c in checks:
        w(f"  - `{c}`")
    if not checks_ok:
        w("  - **a reference check FAILED: the errors above are not trustworthy.**")
    w("- Cost: `bench_curvilinear` evaluates, per benchmark iteration, 1024 pre-generated "
      "beams (L in [0.5, 2] mm, four slopes of random sign, magnitudes log-uniform in "
      "[1e-4, 0.1] rad), each result through `benchmark::DoNotOptimize`; `ns_per_eval` is "
      "CPU time over evaluations. Evaluations are independent, as in a per-beam loop, so "
      "this is a throughput, not a latency.")
    w("")
    w("### Regenerate\n")
    w("On an otherwise idle machine, from the repository root:\n")
    w("```sh")
    w("cmake -S . -B build -DCMAKE_BUILD_TYPE=Release")
    w("cmake --build build --target bench_curvilinear curvilinear_accuracy")
    w("/usr/bin/python3 scripts/accuracy_cost_curvilinear.py build")
    w("```")
    return "\n".join(out) + "\n", choice


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build_dir", nargs="?", default="/work/main/build",
                    help="CMake build directory holding bench/bench_curvilinear and "
                         "bench/curvilinear_accuracy (default: %(default)s)")
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--min-time", default=None,
                    help="passed as --benchmark_min_time (default: Google Benchmark's)")
    ap.add_argument("--doc", default=str(REPO / "docs" / "accuracy-cost.md"))
    ap.add_argument("--img-dir", default=str(REPO / "docs" / "img"))
    args = ap.parse_args()

    build = Path(args.build_dir).resolve()
    bench_exe = build / "bench" / "bench_curvilinear"
    acc_exe = build / "bench" / "curvilinear_accuracy"
    for exe in (bench_exe, acc_exe):
        if not os.access(exe, os.X_OK):
            sys.exit(f"{exe} not found: build the targets bench_curvilinear and "
                     "curvilinear_accuracy first (see --help)")

    err_table, checks, checks_ok = run_accuracy(acc_exe)
    cost, spread, ctx, bench_cmd = run_benchmark(bench_exe, args.repetitions, args.min_time)

    rules = sorted({r for r, _ in err_table}, key=rule_order)
    doc = Path(args.doc)
    img = Path(args.img_dir)
    img.mkdir(parents=True, exist_ok=True)
    doc.parent.mkdir(parents=True, exist_ok=True)
    plot_error_vs_slope(err_table, rules, img / "curvilinear_error_vs_slope.png")
    plot_error_vs_cost(err_table, cost, rules, img / "curvilinear_error_vs_cost.png")
    img_rel = os.path.relpath(img, doc.parent)
    section, choice = build_section(args, build, cost, spread, ctx, bench_cmd, err_table, checks,
                                    checks_ok, rules, img_rel)
    benchlib.write_section(doc, BEGIN, END, section, DOC_INTRO)
    print(f"wrote {doc}, {img}/curvilinear_error_vs_slope.png, "
          f"{img}/curvilinear_error_vs_cost.png")
    print(f"recommended default: {display(choice) if choice else 'undecided (placeholder)'}")
    if not checks_ok:
        print("warning: a reference check failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
