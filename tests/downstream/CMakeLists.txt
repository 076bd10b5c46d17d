# Downstream consumers: a tiny separate CMake project that uses dbm::dbm the
# three ways a user would (installed package, add_subdirectory, FetchContent).
# Its source is the embedding example of README.md, extracted here, so the
# README's code is compiled and run by the test suite.
set(readme ${PROJECT_SOURCE_DIR}/README.md)
set(example_src ${CMAKE_CURRENT_BINARY_DIR}/readme_embed_example.cpp)
file(READ ${readme} readme_text)
string(REGEX MATCH "<!-- embed-example -->[ \t\r\n]*```cpp\n(.*)```[ \t\r\n]*<!-- /embed-example -->"
       _ "${readme_text}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "README.md has no <!-- embed-example --> ```cpp ... ``` block")
endif()
file(WRITE ${example_src} "${CMAKE_MATCH_1}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${readme})

foreach(mode find_package add_subdirectory fetchcontent)
  add_test(NAME downstream_${mode}
    COMMAND ${CMAKE_COMMAND}
      -DMODE=${mode}
      -DDBM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DDBM_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${mode}
      -DEXAMPLE_SOURCE=${example_src}
      -DCXX=${CMAKE_CXX_COMPILER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
  set_tests_properties(downstream_${mode} PROPERTIES TIMEOUT 600)
endforeach()
