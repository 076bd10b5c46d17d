// dbm — umbrella header of the reference lattice (Eigen only): integrator,
// static elastic response and calibration, VTK/CSV output.  The specimen
// builder needs voro++: <dbm/lattice/specimen.hpp>, CMake target dbm::specimen.
#pragma once

#include <dbm/dbm.hpp>
#include <dbm/lattice/elastic.hpp>
#include <dbm/lattice/integrator.hpp>
#include <dbm/lattice/output.hpp>
