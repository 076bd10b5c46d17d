cmake_minimum_required(VERSION 3.16)
project(dbm VERSION 0.1.0 DESCRIPTION "Damaging beam-lattice kernels for quasi-brittle fracture"
        LANGUAGES CXX)

# Tests, benchmarks, examples and warnings only when dbm is the top-level project.
set(DBM_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(DBM_TOP_LEVEL ON)
endif()

option(DBM_BUILD_TESTS "Build the dbm test suite" ${DBM_TOP_LEVEL})
option(DBM_BUILD_BENCHMARKS "Build the dbm benchmarks (Google Benchmark)" ${DBM_TOP_LEVEL})
option(DBM_BUILD_EXAMPLES "Build the dbm example programs" ${DBM_TOP_LEVEL})
option(DBM_INSTALL "Generate the install target" ON)
option(DBM_BUILD_LAMMPS "Build lammps_tension, dbm on LAMMPS's MPI engine (skipped without LAMMPS and MPI)" ON)
option(DBM_FUZZ "Build the libFuzzer targets and their short ctest runs (Clang only; docs/robustness.md)" OFF)

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# ---- dbm::dbm: the header-only core (Eigen only) -------------------------------
add_library(dbm INTERFACE)
add_library(dbm::dbm ALIAS dbm)
target_include_directories(dbm INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dbm INTERFACE Eigen3::Eigen)
target_compile_features(dbm INTERFACE cxx_std_17)

# ---- dbm::gsl: the opt-in GSL reference rule (GSL is GPL) ---------------------
find_package(GSL QUIET)
if(GSL_FOUND)
  add_library(dbm_gsl INTERFACE)
  add_library(dbm::gsl ALIAS dbm_gsl)
  set_target_properties(dbm_gsl PROPERTIES EXPORT_NAME gsl)
  target_link_libraries(dbm_gsl INTERFACE dbm GSL::gsl)
endif()

# ---- dbm::specimen: the lattice specimen builder (needs voro++) ---------------
# voro++ ships no CMake config nor pkg-config file: cmake/FindVoro++.cmake finds
# it (and is installed with the package config, which re-finds it).
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(Voro++ QUIET)
if(Voro++_FOUND)
  add_library(dbm_specimen INTERFACE)
  add_library(dbm::specimen ALIAS dbm_specimen)
  set_target_properties(dbm_specimen PROPERTIES EXPORT_NAME specimen)
  target_link_libraries(dbm_specimen INTERFACE dbm voro++::voro++)
endif()

if(DBM_INSTALL)
  include(CMakePackageConfigHelpers)
  set(DBM_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/dbm)  # header-only: arch independent
  install(TARGETS dbm EXPORT dbmTargets)
  install(DIRECTORY include/dbm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT dbmTargets NAMESPACE dbm:: DESTINATION ${DBM_CMAKE_DIR})
  if(GSL_FOUND)
    install(TARGETS dbm_gsl EXPORT dbmGslTargets)
    install(EXPORT dbmGslTargets NAMESPACE dbm:: DESTINATION ${DBM_CMAKE_DIR})
  endif()
  if(Voro++_FOUND)
    install(TARGETS dbm_specimen EXPORT dbmSpecimenTargets)
    install(EXPORT dbmSpecimenTargets NAMESPACE dbm:: DESTINATION ${DBM_CMAKE_DIR})
    install(FILES cmake/FindVoro++.cmake DESTINATION ${DBM_CMAKE_DIR})
  endif()
  # pkg-config for hosts without CMake (header-only: arch independent, share/pkgconfig).
  configure_file(cmake/dbm.pc.in ${CMAKE_CURRENT_BINARY_DIR}/dbm.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dbm.pc DESTINATION ${CMAKE_INSTALL_DATADIR}/pkgconfig)
  configure_package_config_file(cmake/dbmConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/dbmConfig.cmake INSTALL_DESTINATION ${DBM_CMAKE_DIR})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dbmConfigVersion.cmake
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dbmConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/dbmConfigVersion.cmake
          DESTINATION ${DBM_CMAKE_DIR})
endif()

if(DBM_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(DBM_TOP_LEVEL)
  # Warnings for the project's own programs only, never for consumers.
  add_library(dbm_warnings INTERFACE)
  target_compile_options(dbm_warnings INTERFACE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)
endif()

if(DBM_TOP_LEVEL)
  # The project's examples and benchmarks are compiled so that the batched beam
  # loop (include/dbm/beam_arrays.hpp) vectorises: sqrt without errno, and no
  # floating-point trap semantics (GCC will not if-convert the loop's selects
  # otherwise), plus the build machine's instruction set.  A host code that
  # includes dbm decides its own flags (docs/performance.md).
  option(DBM_VECTORIZE "Examples and benchmarks with -fno-math-errno -fno-trapping-math" ON)
  option(DBM_NATIVE "Examples and benchmarks with -march=native" ON)
  add_library(dbm_fast INTERFACE)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    if(DBM_VECTORIZE)
      target_compile_options(dbm_fast INTERFACE -fno-math-errno -fno-trapping-math)
    endif()
    if(DBM_NATIVE)
      target_compile_options(dbm_fast INTERFACE -march=native)
      # GCC 12 reports false "may be used uninitialized" inside Eigen's AVX-512 paths.
      target_compile_options(dbm_fast INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
    endif()
  endif()
endif()

if(DBM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DBM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(DBM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(DBM_BUILD_LAMMPS)
  add_subdirectory(coupling/lammps)
endif()
if(DBM_FUZZ)
  # libFuzzer ships with Clang only; a fuzz build is a build directory of its own.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR
      "DBM_FUZZ=ON needs Clang (libFuzzer), but the C++ compiler is "
      "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Configure a separate build "
      "directory with Debian's clang, e.g. CXX=clang++-14 cmake -S . -B build-fuzz "
      "-DDBM_FUZZ=ON (packages clang-14 libclang-rt-14-dev), or run scripts/test.sh --fuzz.")
  endif()
  enable_testing()
  add_subdirectory(fuzz)
endif()
