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
  add_test(NAME ${name} COMMAND ${name})
endforeach()

add_subdirectory(downstream)
