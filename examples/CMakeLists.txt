find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP)
file(GLOB DBM_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS DBM_EXAMPLE_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(OpenMP_CXX_FOUND)
    target_link_libraries(${name} PRIVATE OpenMP::OpenMP_CXX)
  endif()
  target_link_libraries(${name} PRIVATE dbm::dbm CLI11::CLI11 nlohmann_json::nlohmann_json dbm_warnings
                        dbm_fast)
  if(TARGET dbm::specimen)
    target_link_libraries(${name} PRIVATE dbm::specimen)
  endif()
endforeach()

# A run killed with SIGKILL and restarted from its checkpoint writes the
# uninterrupted run's files (docs/robustness.md, "Restart").
if(DBM_BUILD_TESTS AND TARGET dbm::specimen)
  add_test(NAME example_restart_after_kill
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/examples/restart_after_kill.sh
                   $<TARGET_FILE:cylinder_tension> ${CMAKE_CURRENT_BINARY_DIR}/restart_after_kill)
  # --protected-ends with the paper's model and with the energy-conjugate law
  # (docs/verification.md section 7); other effects refused.
  add_test(NAME example_protected_ends_effects
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/examples/protected_ends_effects.sh
                   $<TARGET_FILE:cylinder_tension> ${CMAKE_CURRENT_BINARY_DIR}/protected_ends_effects)
  # The default lattice of the cylinder programs (docs/verification.md, "The default lattice").
  add_test(NAME example_default_lattice
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/examples/default_lattice.sh
                   $<TARGET_FILE:cylinder_tension> $<TARGET_FILE:cylinder_compression>
                   ${CMAKE_CURRENT_BINARY_DIR}/default_lattice)
endif()
