# A downstream project, as a user writes it.
cmake_minimum_required(VERSION 3.16)
project(dbm_consumer LANGUAGES CXX)

if(DBM_CONSUME STREQUAL "find_package")
  find_package(dbm 0.1 REQUIRED)
elseif(DBM_CONSUME STREQUAL "add_subdirectory")
  add_subdirectory(${DBM_SOURCE_DIR} dbm)
elseif(DBM_CONSUME STREQUAL "fetchcontent")
  include(FetchContent)
  # SOURCE_DIR: nothing is downloaded at build or test time.
  FetchContent_Declare(dbm SOURCE_DIR ${DBM_SOURCE_DIR})
  FetchContent_MakeAvailable(dbm)
else()
  message(FATAL_ERROR "DBM_CONSUME must be find_package, add_subdirectory or fetchcontent")
endif()

if(NOT TARGET dbm::dbm)
  message(FATAL_ERROR "dbm::dbm is not defined")
endif()
add_executable(consumer ${EXAMPLE_SOURCE})
target_link_libraries(consumer PRIVATE dbm::dbm)
# A second host: its own element layout (w-first quaternions in records),
# float beams on double positions, the batched loop and its gather.
add_executable(batched_host ${CMAKE_CURRENT_SOURCE_DIR}/batched_host.cpp)
target_link_libraries(batched_host PRIVATE dbm::dbm)
