find_package(doctest REQUIRED)
find_package(OpenMP)

# One executable per suite (parallel builds, readable ctest output), sharing
# one doctest main.
add_library(dbm_test_main OBJECT unit/main.cpp)
target_link_libraries(dbm_test_main PUBLIC doctest::doctest dbm::dbm)

file(GLOB DBM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
foreach(src IN LISTS DBM_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} $<TARGET_OBJECTS:dbm_test_main>)
  target_link_libraries(${name} PRIVATE dbm::dbm doctest::doctest dbm_warnings)
  if(TARGET dbm::gsl)
    target_link_libraries(${name} PRIVATE dbm::gsl)
    target_compile_definitions(${name} PRIVATE DBM_TEST_HAVE_GSL=1)
  endif()
  if(TARGET dbm::specimen)
    target_link_libraries(${name} PRIVATE dbm::specimen)
    target_compile_definitions(${name} PRIVATE DBM_TEST_HAVE_SPECIMEN=1)
  endif()
  if(OpenMP_CXX_FOUND)
    target_link_libraries(${name} PRIVATE OpenMP::OpenMP_CXX)
  endif()
  # The specimen tests run the example programs' code: built like them (the
  # vectorised beam loop; 4x faster), while the kernel suites keep the plain
  # flags a host code gets.
  if(name MATCHES "^test_(cylinder_tests|carpiuc)$" AND TARGET dbm_fast)
    target_link_libraries(${name} PRIVATE dbm_fast)
  endif()
  # The kernel's entry points compared bit for bit: update_beams in its vector
  # loop (the example flags), and no contraction into FMA, which the compiler
  # may apply differently to the vector loop and to the one-beam call.
  if(name STREQUAL "test_beam_kernel")
    if(TARGET dbm_fast)
      target_link_libraries(${name} PRIVATE dbm_fast)
    endif()
    target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
  endif()
  add_test(NAME ${name} COMMAND ${name})
endforeach()

add_subdirectory(downstream)

# The measuring scripts that write docs/*.md: they parse, and their shared
# section writer (scripts/benchlib.py) replaces only its own block.
# Debian's python3, as the scripts' shebang (and the same cached lookup as
# coupling/lammps/CMakeLists.txt: a python3 first on PATH may lack numpy).
find_program(DBM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(DBM_PYTHON3)
  add_test(NAME scripts COMMAND ${DBM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_scripts.py
                                ${dbm_SOURCE_DIR}/scripts)
endif()

# The batched beam loop must stay vectorised (GCC's report on one translation
# unit per model, AVX2 baseline): tests/vectorise/check.cmake.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  get_target_property(DBM_EIGEN_INCLUDE Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  # effects | scalar | loop | loops it has
  set(DBM_VECTORISE_CASES
    "none|double|dbm::fused_loop|1" "damage|double|dbm::fused_loop|1" "all|double|dbm::fused_loop|1"
    "all|float|dbm::fused_loop|1"
    "all | dbm::effect::damage_factor|double|dbm::fused_loop|1"
    "all | dbm::effect::printed_closure | dbm::effect::smooth_closure|double|dbm::fused_loop|1"
    "all | dbm::effect::energy_conjugate|double|dbm::fused_loop|1"
    "all | dbm::effect::energy_conjugate|float|dbm::staged_loop<128>|6"
    "all | dbm::effect::friction|double|dbm::fused_loop|1"
    "all | dbm::effect::friction|float|dbm::staged_loop<128>|6"
    "none|double|dbm::staged_loop<128>|3" "all|double|dbm::staged_loop<128>|6"
    "all|float|dbm::staged_loop<128>|6" "all|double|dbm::staged_loop<128, 4>|8")
  set(index 0)
  foreach(case IN LISTS DBM_VECTORISE_CASES)
    string(REGEX MATCH "^(.*)\\|(double|float)\\|(.*)\\|([0-9])$" matched "${case}")
    set(effects "${CMAKE_MATCH_1}")
    set(scalar "${CMAKE_MATCH_2}")
    set(loop "${CMAKE_MATCH_3}")
    set(loops "${CMAKE_MATCH_4}")
    add_test(NAME vectorise_update_beams_${index}
             COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER}
                     -DINCLUDE=${PROJECT_SOURCE_DIR}/include -DEIGEN=${DBM_EIGEN_INCLUDE}
                     "-DEFFECTS=dbm::effect::${effects}" -DSCALAR=${scalar} "-DLOOP=${loop}" -DLOOPS=${loops}
                     -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/vectorise/update_beams_tu.cpp
                     -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/vectorise_${index}.o
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/vectorise/check.cmake)
    math(EXPR index "${index} + 1")
  endforeach()
endif()
