// dbm — umbrella header: every core kernel (Eigen only), both entry points of
// the per-beam update (update_beam for one beam, update_beams over arrays).
// The GSL reference rule is opt-in: <dbm/gsl/curvilinear_adaptive.hpp>.
#pragma once

#include <dbm/version.hpp>
#include <dbm/error.hpp>
#include <dbm/curvilinear.hpp>
#include <dbm/pseudo_modes.hpp>
#include <dbm/mixed_mode.hpp>
#include <dbm/damage_law.hpp>
#include <dbm/closure.hpp>
#include <dbm/friction.hpp>
#include <dbm/beam.hpp>
#include <dbm/beam_kernel.hpp>
#include <dbm/beam_update.hpp>
#include <dbm/beam_arrays.hpp>
#include <dbm/beam_loads.hpp>
