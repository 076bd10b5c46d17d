# dbm on LAMMPS's MPI engine through its C library API (docs/lammps.md).
# Built when MPI and LAMMPS's library (pkg-config liblammps) are found; skipped
# with a message otherwise.  Not in sanitizer builds: MPI under AddressSanitizer
# reports the MPI library's own allocations.
if(NOT DBM_BUILD_EXAMPLES OR CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  return()
endif()
if(NOT TARGET dbm::specimen)
  message(STATUS "dbm: lammps_tension skipped (needs voro++ for the specimen builder)")
  return()
endif()
find_package(MPI COMPONENTS CXX QUIET)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LAMMPS QUIET IMPORTED_TARGET liblammps)
endif()
if(NOT MPI_CXX_FOUND OR NOT LAMMPS_FOUND)
  message(STATUS "dbm: lammps_tension skipped (needs MPI and LAMMPS's library: "
                 "apt-get install lammps liblammps-dev libopenmpi-dev openmpi-bin)")
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
message(STATUS "dbm: lammps_tension with LAMMPS ${LAMMPS_VERSION}")

add_executable(lammps_tension lammps_tension.cpp)
target_include_directories(lammps_tension PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lammps_tension PRIVATE dbm::dbm dbm::specimen PkgConfig::LAMMPS MPI::MPI_CXX
                      CLI11::CLI11 nlohmann_json::nlohmann_json dbm_warnings)
# Built like the examples (dbm_fast): the coupling's batched beam loop
# (update_beams) vectorises.  One thread per rank: the reference integrator's
# OpenMP pragmas stay off here.
if(TARGET dbm_fast)
  target_link_libraries(lammps_tension PRIVATE dbm_fast)
endif()
target_compile_options(lammps_tension PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-unknown-pragmas>)
# A beam cut by the decomposition is evaluated on both ranks, at different
# places of each rank's batch: a vector lane on one, the scalar remainder of the
# loop on the other.  With floating-point contraction (FMA) those two may round
# differently and the ranks' damage then drifts apart; without it every place
# gives the same bits (as the test suite checks, tests/CMakeLists.txt).
target_compile_options(lammps_tension PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)

if(DBM_BUILD_TESTS)
  # A small cylinder at a fast loading speed, to complete failure: seconds per
  # run.  The drift (a rigid velocity along z, across the cut between the two
  # ranks' sub-domains) makes atoms migrate, with their beams, during the run.
  set(case --elements 300 --speed 0.5 --max-strain 4e-3 --drift 10 --samples 100)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/test_runs)
  # OpenMPI refuses root and more ranks than cores unless told, and its idle
  # ranks spin (a shared machine then crawls); harmless for other MPIs.
  set(mpi_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
              OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_mpi_yield_when_idle=1)
  add_test(NAME lammps_tension_reference
           COMMAND lammps_tension ${case} --reference --out ${dir}/reference)
  add_test(NAME lammps_tension_np1
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 1 ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:lammps_tension> ${case} --out ${dir}/np1)
  add_test(NAME lammps_tension_np2
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:lammps_tension> ${case} --out ${dir}/np2)
  # The state written to the slots at every step (lammps_tension's default is
  # every 10, with LAMMPS re-neighbouring every 10): the same bytes.
  add_test(NAME lammps_tension_np2_write_every_step
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:lammps_tension> ${case} --write-state-every 1 --out ${dir}/np2_write_every_step)
  # Re-neighbouring at every step while the state is written every 10: atoms
  # move between two writes, and the run must stop and say why.
  add_test(NAME lammps_tension_write_every_mismatch
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:lammps_tension> ${case} --write-state-every 10 --neigh-every 1
                   --out ${dir}/write_every_mismatch)
  set_tests_properties(lammps_tension_write_every_mismatch PROPERTIES PROCESSORS 2
                       PASS_REGULAR_EXPRESSION "whose beam state was not written to the slots yet")
  # Ghosts shorter than the beams: the run must stop and say why, not go on
  # without the beams whose partner is missing.
  add_test(NAME lammps_tension_short_ghosts
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:lammps_tension> ${case} --cutoff 0.3 --out ${dir}/short_ghosts)
  set_tests_properties(lammps_tension_short_ghosts PROPERTIES PROCESSORS 2
                       PASS_REGULAR_EXPRESSION "is neither local nor a ghost here; comm_modify cutoff")
  set_tests_properties(lammps_tension_np1 lammps_tension_np2 lammps_tension_short_ghosts
                       lammps_tension_np2_write_every_step lammps_tension_write_every_mismatch
                       PROPERTIES ENVIRONMENT "${mpi_env}")
  set_tests_properties(lammps_tension_np2 lammps_tension_np2_write_every_step PROPERTIES PROCESSORS 2)
  set_tests_properties(lammps_tension_reference PROPERTIES FIXTURES_SETUP lammps_ref)
  set_tests_properties(lammps_tension_np1 PROPERTIES FIXTURES_SETUP lammps_np1)
  set_tests_properties(lammps_tension_np2 PROPERTIES FIXTURES_SETUP lammps_np2)
  set_tests_properties(lammps_tension_np2_write_every_step PROPERTIES FIXTURES_SETUP lammps_np2_every_step)
  find_program(DBM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(DBM_PYTHON3)
    add_test(NAME lammps_tension_compare
             COMMAND ${DBM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs.py
                     --reference ${dir}/reference --json ${dir}/compare.json ${dir}/np1 ${dir}/np2
                     ${dir}/np2_write_every_step)
    set_tests_properties(lammps_tension_compare PROPERTIES
                         FIXTURES_REQUIRED "lammps_ref;lammps_np1;lammps_np2;lammps_np2_every_step")
  endif()
endif()
