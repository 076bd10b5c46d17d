#!/usr/bin/python3
"""The instruction mix of a compiled beam loop: for each loop (a backward jump
spanning at least --min-instructions) of the functions whose demangled name
matches REGEX, the instruction count and how many are vector multiplies, FMAs,
adds/subtracts, divisions, square roots, blends/compares, gathers and stack
accesses, with the gathered lanes, from which the beams per iteration follow
(each beam gathers its two elements' positions and quaternions: 14 values).

usage: scripts/loop_mix.py BINARY [--function REGEX] [--min-instructions 200]
           [--ns-per-beam NS --ghz GHZ --fma-per-cycle R --div-per-cycle R --sqrt-per-cycle R]
With the loop's measured ns per beam, the clock and the pipes' throughputs
(bench/bench_machine.cpp), it also prints the cycles per beam and how much of them
the multiply/FMA pipes and the divider would need at their throughput.
default REGEX: the full model's fused loop in double (update_beams_over<model<15u, ...>,
fused_loop, true, double, double>), the AVX-512 default before 2026-12-25.
Needs binutils' objdump. docs/performance.md, "What bounds the beam loop, counted".
"""
import argparse
import re
import subprocess

CLASSES = (
    ("mul", re.compile(r"^vmul[sp]d$")),
    ("fma", re.compile(r"^vf(n?)m(add|sub)\d*[sp]d$")),
    ("add/sub", re.compile(r"^v(add|sub)[sp]d$")),
    ("div", re.compile(r"^vdiv[sp]d$")),
    ("sqrt", re.compile(r"^vsqrt[sp]d$")),
    ("blend/compare", re.compile(r"^v(blendm|blendv|cmp)[a-z]*$")),
    ("gather", re.compile(r"^vgather")),
)
VALUES_GATHERED_PER_BEAM = 14  # two positions (3) and two quaternions (4)


def loops(asm, min_instructions):
    """(first address, last address, instructions) of each loop body."""
    ins = []
    for line in asm.splitlines():
        m = re.match(r"\s*([0-9a-f]+):\s+(\S+)\s*(.*)", line)
        if m:
            ins.append((int(m.group(1), 16), m.group(2), m.group(3)))
    out = []
    for k, (addr, op, arg) in enumerate(ins):
        m = re.match(r"([0-9a-f]+)\b", arg)
        target = int(m.group(1), 16) if m else None
        if op.startswith("j") and target is not None and target < addr:
            body = [x for x in ins[: k + 1] if x[0] >= target]
            if len(body) >= min_instructions:
                out.append((body[0][0], addr, body))
    return out


def lanes(arg):
    return 8 if "zmm" in arg else 4 if "ymm" in arg else 2


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("binary")
    ap.add_argument("--function", default=r"update_beams_over<dbm::model<15u, dbm::curvilinear::second_order>, "
                                          r"dbm::fused_loop, true, double, double>")
    ap.add_argument("--min-instructions", type=int, default=200)
    ap.add_argument("--ns-per-beam", type=float, help="the loop's measured time (bench_lattice BM_beams)")
    ap.add_argument("--ghz", type=float, help="the clock while it ran (bench_machine BM_clock)")
    ap.add_argument("--fma-per-cycle", type=float, help="vector multiplies/FMAs per cycle (bench_machine)")
    ap.add_argument("--div-per-cycle", type=float, help="vector divisions per cycle (bench_machine)")
    ap.add_argument("--sqrt-per-cycle", type=float, help="vector square roots per cycle (bench_machine)")
    a = ap.parse_args()
    dump = subprocess.run(["objdump", "-d", "--no-show-raw-insn", "-C", a.binary], check=True,
                          capture_output=True, text=True).stdout
    functions = re.split(r"\n(?=[0-9a-f]+ <)", dump)
    pattern = re.compile(a.function)
    found = False
    for f in functions:
        head = f.split("\n", 1)[0]
        if not pattern.search(head):
            continue
        found = True
        print(head)
        for first, last, body in loops(f, a.min_instructions):
            counts = {name: sum(1 for _, op, _ in body if rx.match(op)) for name, rx in CLASSES}
            gathered = sum(lanes(arg) for _, op, arg in body if op.startswith("vgather"))
            stack = sum(1 for _, _, arg in body if "(%rsp)" in arg or "(%rbp)" in arg)
            if not gathered:
                continue  # a peeled or cold part; the beam loop is the one that gathers
            beams = gathered / VALUES_GATHERED_PER_BEAM
            print(f"  loop {first:x}-{last:x}: {len(body)} instructions; "
                  + ", ".join(f"{n} {c}" for n, c in counts.items())
                  + f"; stack accesses {stack}; {gathered} lanes gathered"
                  + f" = {beams:g} beams per iteration")
            per = {n: c / beams for n, c in counts.items()}
            print("    vector instructions per beam: " + ", ".join(f"{n} {v:.1f}" for n, v in per.items())
                  + f"; all {len(body) / beams:.1f}")
            if a.ghz and a.ns_per_beam:
                cycles = a.ghz * a.ns_per_beam
                print(f"    at {a.ns_per_beam:g} ns per beam and {a.ghz:g} GHz: {cycles:.1f} cycles per beam, "
                      f"{len(body) / beams / cycles:.2f} instructions per cycle")
                for name, rate, share in (("multiply/FMA pipes", a.fma_per_cycle, per["mul"] + per["fma"]),
                                          ("divider (divisions)", a.div_per_cycle, per["div"]),
                                          ("divider (square roots)", a.sqrt_per_cycle, per["sqrt"])):
                    if rate:
                        busy = share / rate
                        print(f"    {name}: {busy:.1f} cycles per beam at {rate:g} per cycle, "
                              f"{100 * busy / cycles:.0f}% of the loop's cycles")
    if not found:
        raise SystemExit(f"no function matches {a.function!r} in {a.binary}")


if __name__ == "__main__":
    main()
