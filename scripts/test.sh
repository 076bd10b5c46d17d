#!/usr/bin/env bash
# Installs what is missing, builds and runs the whole test suite.
#   scripts/test.sh              optimised build with assertions on (build-test/)
#   scripts/test.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/)
#   scripts/test.sh --fuzz       libFuzzer targets with clang, their short runs (build-fuzz/;
#                                docs/robustness.md, "Fuzzing")
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan
  flags="-O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="$flags" \
    -DDBM_BUILD_BENCHMARKS=OFF -DDBM_BUILD_EXAMPLES=OFF >/dev/null
  cmake --build "$dir" -j"$jobs"
  # The downstream consumers build separate projects: covered by the plain run.
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir "$dir" -j"$jobs" --output-on-failure -E '^downstream_'
elif [ "${1:-}" = "--fuzz" ]; then
  dir=build-fuzz
  # libFuzzer needs clang; the fuzz targets are the only programs of this build.
  CXX=clang++-14 cmake -S . -B "$dir" -DDBM_FUZZ=ON -DDBM_BUILD_TESTS=OFF \
    -DDBM_BUILD_BENCHMARKS=OFF -DDBM_BUILD_EXAMPLES=OFF >/dev/null
  cmake --build "$dir" -j"$jobs"
  # One fuzzer at a time: each short run takes a core for its whole budget.
  ctest --test-dir "$dir" --output-on-failure -R fuzz_
else
  dir=build-test
  # RelWithDebInfo without NDEBUG: optimised, with the kernels' debug assertions.
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g" >/dev/null
  cmake --build "$dir" -j"$jobs"
  ctest --test-dir "$dir" -j"$jobs" --output-on-failure
fi
