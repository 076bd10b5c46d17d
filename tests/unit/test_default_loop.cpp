// DBM_DEFAULT_LOOP chooses update_beams' default loop shape (beam_arrays.hpp),
// and with it the integrator's; the loop shapes themselves are compared bit
// for bit in test_beam_kernel.  Here: that the choice takes effect.
#define DBM_DEFAULT_LOOP dbm::staged_loop<32>
#include <dbm/beam_arrays.hpp>

#include <doctest/doctest.h>

#include <type_traits>

TEST_CASE("DBM_DEFAULT_LOOP sets update_beams' default loop shape") {
  static_assert(std::is_same_v<dbm::default_loop, dbm::staged_loop<32>>, "DBM_DEFAULT_LOOP was not taken");
  CHECK(dbm::default_loop::block == 32);
  CHECK(dbm::default_loop::skip == 0);
}
