"""Shared pieces of the scripts that measure the library and write docs/*.md.

- machine: CPU model, vector width, core counts, compiler and flags of a CMake target, load
  average, date;
- running a Google Benchmark executable with repetitions and reducing the
  repetitions to a median and a spread per benchmark and counter;
- writing a marker-delimited section into a markdown file, so that several
  scripts can each own a section of the same document.

Standard library only (Debian's /usr/bin/python3).  The scripts import it from
their own directory: `import benchlib` works because Python puts the running
script's directory on sys.path.
"""

import datetime
import fcntl
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path


def run(cmd):
    """Run cmd (a list); return (returncode, stdout, stderr) as text."""
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stdout, p.stderr


# ---- machine -------------------------------------------------------------------


def cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def vector_width():
    """The CPU's widest vector extension, from /proc/cpuinfo's flags: 'AVX-512 (avx512f)',
    'AVX2', 'SSE', or 'unknown' when it cannot be read."""
    try:
        flags = Path("/proc/cpuinfo").read_text()
    except OSError:
        return "unknown"
    return "AVX-512 (avx512f)" if " avx512f" in flags else ("AVX2" if " avx2" in flags else "SSE")


def core_count():
    """(logical CPUs, physical cores, CPUs this process may run on).

    Physical cores are the distinct (physical id, core id) pairs of
    /proc/cpuinfo; None when it does not list them (some VMs, non-x86)."""
    logical = os.cpu_count()
    physical = None
    try:
        cores, phys, n = set(), None, 0
        for line in Path("/proc/cpuinfo").read_text().splitlines() + [""]:
            key, _, val = (s.strip() for s in line.partition(":"))
            if key == "processor":
                n += 1
            elif key == "physical id":
                phys = val
            elif key == "core id":
                cores.add((phys, val))
        logical = n or logical
        physical = len(cores) or None
    except OSError:
        pass
    try:
        usable = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        usable = logical
    return logical, physical, usable


def cmake_cache(build):
    """The entries of <build>/CMakeCache.txt as a dict (empty when there is none)."""
    cache = {}
    try:
        for line in (Path(build) / "CMakeCache.txt").read_text().splitlines():
            m = re.match(r"^([A-Za-z0-9_]+):[A-Z]+=(.*)$", line)
            if m:
                cache[m.group(1)] = m.group(2)
    except OSError:
        pass
    return cache


def compile_flags(build, target, cache, subdir="bench"):
    """The flags the target was compiled with (Makefile generators: its flags.make,
    looked up in <build>/<subdir> first, then anywhere in the build tree), else the
    build type's flags from the cache."""
    build = Path(build)
    flags_make = build / subdir / "CMakeFiles" / f"{target}.dir" / "flags.make"
    if not flags_make.exists():
        found = sorted(build.glob(f"**/CMakeFiles/{target}.dir/flags.make"))
        if found:
            flags_make = found[0]
    if flags_make.exists():
        fl = {}
        for line in flags_make.read_text().splitlines():
            m = re.match(r"^(CXX_FLAGS|CXX_DEFINES) = (.*)$", line)
            if m:
                fl[m.group(1)] = m.group(2).strip()
        return " ".join(v for v in (fl.get("CXX_FLAGS"), fl.get("CXX_DEFINES")) if v)
    bt = cache.get("CMAKE_BUILD_TYPE", "")
    return " ".join(x for x in (cache.get("CMAKE_CXX_FLAGS", ""),
                                cache.get(f"CMAKE_CXX_FLAGS_{bt.upper()}", "")) if x).strip()


def compiler(cache):
    """First line of `<CMAKE_CXX_COMPILER> --version`, followed by the path."""
    cxx = cache.get("CMAKE_CXX_COMPILER", "c++")
    try:
        rc, out, _ = run([cxx, "--version"])
    except OSError:
        rc, out = 1, ""
    return (out.splitlines()[0] if rc == 0 and out else cxx) + f" ({cxx})"


def load_average(context=None):
    """'a, b, c' (1, 5, 15 min): Google Benchmark's context["load_avg"] (taken when
    the benchmark started) if given, else the current one; 'n/a' when unknown."""
    if context is not None:
        vals = context.get("load_avg") or []
    else:
        try:
            vals = os.getloadavg()
        except OSError:
            vals = []
    return ", ".join(f"{x:.2f}" for x in vals) or "n/a"


def utc_now():
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")


# ---- Google Benchmark ----------------------------------------------------------

# Keys of a JSON benchmark entry that are not measurements.
_META = {"name", "family_index", "per_family_instance_index", "run_name", "run_type",
         "repetitions", "repetition_index", "threads", "iterations", "time_unit",
         "aggregate_name", "aggregate_unit", "label", "error_occurred", "error_message",
         "skipped", "skip_message"}
_TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


class BenchmarkRun:
    """Result of one run of a Google Benchmark executable.

    samples[name][field] is the list of per-repetition values (iteration runs
    only, not Google Benchmark's own aggregates), where name is the benchmark's
    run_name and field is a user counter or real_time / cpu_time (converted to
    ns).  median[name][field] and spread[name][field] reduce them; the spread is
    (max - min) / median (0 when all values are equal, inf when the median is 0
    and they are not).  names lists the benchmarks in the executable's order."""

    def __init__(self, data, command):
        self.context = data.get("context", {})
        self.command = command  # argv, executable first
        self.samples = {}
        self.names = []
        for b in data.get("benchmarks", []):
            if b.get("run_type", "iteration") != "iteration":
                continue
            if b.get("error_occurred"):
                sys.exit(f"benchmark {b.get('name')} failed: {b.get('error_message', '')}")
            name = b.get("run_name", b["name"])
            if name not in self.samples:
                self.samples[name] = {}
                self.names.append(name)
            scale = _TO_NS.get(b.get("time_unit", "ns"), 1.0)
            for k, v in b.items():
                if k in _META or not isinstance(v, (int, float)) or isinstance(v, bool):
                    continue
                if k in ("real_time", "cpu_time"):
                    v = v * scale
                self.samples[name].setdefault(k, []).append(float(v))
        self.median = {n: {k: statistics.median(v) for k, v in f.items()}
                       for n, f in self.samples.items()}
        self.spread = {n: {k: _spread(v) for k, v in f.items()}
                       for n, f in self.samples.items()}

    @property
    def arguments(self):
        """The command line without the executable, as one string."""
        return " ".join(self.command[1:])

    def repetitions(self, name):
        f = self.samples.get(name, {})
        return max((len(v) for v in f.values()), default=0)

    def value_range(self, name, field):
        """max - min over the repetitions."""
        v = self.samples[name][field]
        return max(v) - min(v)

    def largest_spread(self, fields):
        """(spread, name, field): the largest spread over the given fields of every
        benchmark that has them; (nan, None, None) when none has."""
        best = (float("nan"), None, None)
        for n in self.names:
            for k in fields:
                s = self.spread[n].get(k)
                if s is not None and not (best[0] >= s):
                    best = (s, n, k)
        return best


def _spread(v):
    m = statistics.median(v)
    d = max(v) - min(v)
    if d == 0:
        return 0.0
    return d / abs(m) if m else float("inf")


def fresh_copy(exe, directory, tag):
    """A copy of the program exe in directory (named by tag), for one round of
    an A/B: where a file's pages sit in memory can make the same binary take
    1.5 times as long (docs/performance.md, "Benchmarking: where a binary's
    pages sit"), so each round runs its own copy and a bad placement shows in
    the spread.  The caller keeps the copies to the end of its run: a copy
    written over freed pages would often get the same ones."""
    dst = os.path.join(str(directory), f"{tag}_{os.path.basename(str(exe))}")
    shutil.copy2(str(exe), dst)
    return dst


def run_benchmark(exe, repetitions, min_time=None, filter=None, extra=()):
    """Run a Google Benchmark executable with --benchmark_format=json and
    --benchmark_repetitions; exit with its stderr if it fails."""
    cmd = [str(exe), "--benchmark_format=json", f"--benchmark_repetitions={repetitions}"]
    if filter:
        cmd.append(f"--benchmark_filter={filter}")
    if min_time:
        cmd.append(f"--benchmark_min_time={min_time}")
    cmd += list(extra)
    rc, out, err = run(cmd)
    if rc != 0:
        sys.exit(f"{exe} failed ({rc}):\n{err}")
    try:
        data = json.loads(out)
    except json.JSONDecodeError as e:
        sys.exit(f"{exe}: output is not JSON ({e}):\n{out[:2000]}\n{err}")
    return BenchmarkRun(data, cmd)


# ---- documents -----------------------------------------------------------------


def _umask():
    m = os.umask(0o022)
    os.umask(m)
    return m


def markers(section_id, script):
    """The BEGIN and END marker lines of a generated section."""
    return (f"<!-- BEGIN {section_id}: generated by {script} -->", f"<!-- END {section_id} -->")


def write_section(path, begin, end, section, intro):
    """Put `section` between the lines `begin` and `end` of the markdown file at
    path, leaving the rest of the file as it is.  Without the markers the block
    is appended; without the file, it is created as `intro` followed by the
    block.  The update is atomic and serialised (flock on the directory), so that
    scripts owning other sections of the same file cannot lose each other's."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    block = f"{begin}\n{section.rstrip()}\n{end}\n"
    dfd = os.open(path.parent, os.O_RDONLY)
    try:
        fcntl.flock(dfd, fcntl.LOCK_EX)
        text = path.read_text() if path.exists() else ""
        if begin in text:
            pre, rest = text.split(begin, 1)
            if end not in rest:
                sys.exit(f"{path}: '{begin}' without '{end}': fix the file by hand")
            post = rest.split(end, 1)[1].lstrip("\n")
            text = pre + block + ("\n" + post if post else "")
        elif text:
            text = text.rstrip() + "\n\n" + block
        else:
            text = intro.rstrip() + "\n\n" + block
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
        try:
            with os.fdopen(fd, "w") as f:
                f.write(text)
            os.chmod(tmp, path.stat().st_mode & 0o777 if path.exists() else 0o666 & ~_umask())
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise
    finally:
        os.close(dfd)  # releases the lock
