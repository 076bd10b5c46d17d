#include <dbm/curvilinear.hpp>
#include "support.hpp"
TEST_CASE_TEMPLATE("curvilinear smoke", T, float, double) {
  CHECK(dbm::curvilinear_excess(T(1), dbm::end_slopes<T>{}) == T(0));
}
