// dbm — umbrella header: every core kernel (Eigen only).
// The GSL reference rule is opt-in: <dbm/gsl/curvilinear_adaptive.hpp>.
#pragma once

#include <dbm/version.hpp>
#include <dbm/error.hpp>
#include <dbm/curvilinear.hpp>
#include <dbm/pseudo_modes.hpp>
#include <dbm/mixed_mode.hpp>
#include <dbm/damage_law.hpp>
#include <dbm/closure.hpp>
#include <dbm/beam.hpp>
#include <dbm/beam_update.hpp>
