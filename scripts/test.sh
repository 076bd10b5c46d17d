#!/usr/bin/env bash
# Installs what is missing, builds and runs the whole test suite.
#   scripts/test.sh              optimised build with assertions on (build-test/), then the
#                                fuzz targets' short runs (the --fuzz part)
#   scripts/test.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/)
#   scripts/test.sh --fuzz       only the libFuzzer targets with clang, their short runs and
#                                saved inputs (build-fuzz/; docs/robustness.md, "Fuzzing")
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)

# The fuzz targets (libFuzzer needs clang; they are the only programs of this
# build): about a minute to build, 8 s per target, then the saved inputs.
fuzz() {
  local dir=build-fuzz
  CXX=clang++-14 cmake -S . -B "$dir" -DDBM_FUZZ=ON -DDBM_BUILD_TESTS=OFF \
    -DDBM_BUILD_BENCHMARKS=OFF -DDBM_BUILD_EXAMPLES=OFF -DDBM_BUILD_LAMMPS=OFF >/dev/null
  cmake --build "$dir" -j"$jobs"
  # One fuzzer at a time: each short run takes a core for its whole budget.
  ctest --test-dir "$dir" --output-on-failure -R fuzz_
}
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan
  # Line tables only (-g1, no variable tracking): enough for the reports' stack
  # traces. The kernels are not forced inline (DBM_INLINE): the vector loop is
  # not what this build checks, and inlining it into every test's instantiation
  # dominated the build's time (docs/robustness.md, "Sanitizers").
  flags="-O1 -g1 -fno-var-tracking -fsanitize=address,undefined -fno-sanitize-recover=all"
  flags+=" -fno-omit-frame-pointer -DDBM_INLINE=inline"
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="$flags" \
    -DDBM_BUILD_BENCHMARKS=OFF -DDBM_BUILD_EXAMPLES=OFF >/dev/null
  cmake --build "$dir" -j"$jobs"
  # The downstream consumers build separate projects: covered by the plain run.
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir "$dir" -j"$jobs" --output-on-failure -E '^downstream_'
elif [ "${1:-}" = "--fuzz" ]; then
  fuzz
else
  dir=build-test
  # RelWithDebInfo without NDEBUG: optimised, with the kernels' debug assertions;
  # line tables only (-g1: full -g's variable tracking is most of the compile time).
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -fno-var-tracking" >/dev/null
  cmake --build "$dir" -j"$jobs"
  ctest --test-dir "$dir" -j"$jobs" --output-on-failure
  fuzz
fi
