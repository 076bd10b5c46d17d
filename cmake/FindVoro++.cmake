# Find voro++ (the 0.4.6 API: <voro++/voro++.hh> and libvoro++), which ships
# neither a CMake config nor a pkg-config file.
#
#   find_package(Voro++ [REQUIRED|QUIET])
#
# Defines Voro++_FOUND, Voro++_INCLUDE_DIR, Voro++_LIBRARY and the IMPORTED
# target voro++::voro++. Hints: Voro++_ROOT (CMake >= 3.12) or CMAKE_PREFIX_PATH.
find_path(Voro++_INCLUDE_DIR NAMES voro++/voro++.hh)
find_library(Voro++_LIBRARY NAMES voro++)
mark_as_advanced(Voro++_INCLUDE_DIR Voro++_LIBRARY)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Voro++ REQUIRED_VARS Voro++_LIBRARY Voro++_INCLUDE_DIR)

if(Voro++_FOUND AND NOT TARGET voro++::voro++)
  add_library(voro++::voro++ UNKNOWN IMPORTED)
  set_target_properties(voro++::voro++ PROPERTIES
    IMPORTED_LOCATION "${Voro++_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${Voro++_INCLUDE_DIR}")
endif()
