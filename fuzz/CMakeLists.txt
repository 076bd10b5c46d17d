# libFuzzer targets (DBM_FUZZ=ON, Clang only): docs/robustness.md, "Fuzzing".
#
#   fuzz_update_beam   the per-beam update (beam_update.hpp) over drawn histories
#   fuzz_update_beams  the same through update_beams (beam_arrays.hpp), bit for bit
#                      against update_beam
#   fuzz_mixed_mode    pseudo modes and the mixed-mode projection
#   fuzz_damage_law    the damage law along drawn histories
#
# Each target gets a ctest test fuzz_<name>_short: a short run from an empty
# corpus in the build tree; a crash, a sanitizer report or a violated property
# (the targets abort with a message) fails it.  Inputs under
# fuzz/regressions/<name>/ are replayed by fuzz_<name>_regressions.

include(CheckCXXSourceCompiles)

set(DBM_FUZZ_SANITIZERS -fsanitize=fuzzer,address,undefined)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,address,undefined")
set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer,address,undefined)
check_cxx_source_compiles([=[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]=] DBM_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT DBM_HAVE_LIBFUZZER)
  message(FATAL_ERROR
    "DBM_FUZZ=ON: ${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer,address,undefined. "
    "On Debian install the sanitizer and libFuzzer runtimes: apt-get install libclang-rt-14-dev "
    "(for clang-14).")
endif()

set(DBM_FUZZ_SHORT_SECONDS 8 CACHE STRING "Time budget (s) of each fuzz_<name>_short test")
set(DBM_FUZZ_SHORT_RUNS 2000000 CACHE STRING "Bound on the executions of each fuzz_<name>_short test")

# The runner of the short tests: fresh empty corpus, fixed seed, artefacts in
# the build tree, and the verdict from libFuzzer's exit status (any sanitizer
# report is fatal: -fno-sanitize-recover=all).
set(DBM_FUZZ_RUNNER ${CMAKE_CURRENT_BINARY_DIR}/run_fuzz_short.cmake)
file(WRITE ${DBM_FUZZ_RUNNER} [=[
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/corpus" "${WORK}/artifacts")
execute_process(
  COMMAND "${FUZZER}" -seed=1 -max_total_time=${SECONDS} -runs=${RUNS} -timeout=20
          -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${WORK}/artifacts/
          "${WORK}/corpus"
  RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  file(GLOB artefacts "${WORK}/artifacts/*")
  message(FATAL_ERROR "${FUZZER} failed (exit status ${status}); input: ${artefacts}")
endif()
]=])

foreach(name update_beam update_beams mixed_mode damage_law)
  set(target fuzz_${name})
  if(name STREQUAL "update_beams")
    # The same source as fuzz_update_beam, through the batched entry point;
    # no contraction into FMA, so that the bits of the two entry points compare.
    add_executable(${target} fuzz_update_beam.cpp fuzz_input.hpp)
    target_compile_definitions(${target} PRIVATE DBM_FUZZ_BATCHED=1)
    target_compile_options(${target} PRIVATE -ffp-contract=off)
  else()
    add_executable(${target} fuzz_${name}.cpp fuzz_input.hpp)
  endif()
  target_link_libraries(${target} PRIVATE dbm::dbm)
  if(TARGET dbm_warnings)
    target_link_libraries(${target} PRIVATE dbm_warnings)
  endif()
  # -UNDEBUG: the kernels' DBM_ASSERT preconditions stay on in every build type.
  target_compile_options(${target} PRIVATE ${DBM_FUZZ_SANITIZERS} -fno-sanitize-recover=all
                                           -fno-omit-frame-pointer -g -UNDEBUG)
  target_link_options(${target} PRIVATE ${DBM_FUZZ_SANITIZERS})

  add_test(NAME ${target}_short
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${target}>
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/short/${name}
                   -DSECONDS=${DBM_FUZZ_SHORT_SECONDS} -DRUNS=${DBM_FUZZ_SHORT_RUNS}
                   -P ${DBM_FUZZ_RUNNER})
  set_tests_properties(${target}_short PROPERTIES TIMEOUT 300)

  file(GLOB regressions CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
  if(regressions)
    # Replays each saved input once (libFuzzer runs the files it is given).
    add_test(NAME ${target}_regressions COMMAND ${target} ${regressions})
  endif()
endforeach()
