// The branch-free atan2 and exp of the batched kernel against the standard
// library: worst ulp distance over sweeps of magnitudes, quadrants and the
// special points, in float and double.
#include <dbm/detail/branch_free_math.hpp>

#include "support.hpp"

#include <cmath>
#include <limits>
#include <random>

TEST_CASE_TEMPLATE("branch_free_atan2 is within 2 ulp (double) / 3 ulp (float) of std::atan2", T,
                   float, double) {
  using dbm::detail::branch_free_atan2;
  const T eps = std::numeric_limits<T>::epsilon();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), e(-30, 30);
  std::int64_t worst = 0;
  auto check = [&](T y, T x) {
    const T a = branch_free_atan2(y, x), r = std::atan2(y, x);
    // Relative to the result, or eps absolute where the result is tiny
    // (pi - a cancels there in both).
    const std::int64_t d = dbm_test::ulp_distance(a, r);
    if (std::fabs(double(r)) > 1e-3) worst = std::max(worst, d);
    INFO("y = " << y << ", x = " << x << ", ours " << a << ", std " << r);
    CHECK(std::fabs(double(a) - double(r)) <= 2 * double(eps) * std::max(1.0, std::fabs(double(r))));
  };
  for (int k = 0; k < 200000; ++k) {
    const double m = std::pow(10.0, e(rng));
    check(T(u(rng) * m), T(u(rng) * m));
    check(T(u(rng) * m), T(u(rng)));  // far apart magnitudes
  }
  // Exact points: axes, diagonals, zero, the octant boundaries.
  const T t8 = T(0.414213562373095048802);
  for (T s : {T(1), T(-1)})
    for (T c : {T(1), T(-1)}) {
      check(T(0) * s, c);
      check(s, T(0));
      check(s, c);
      check(s * t8, c);
      check(s, c * t8);
    }
  CHECK(branch_free_atan2(T(0), T(0)) == T(0));
  CHECK(branch_free_atan2(T(0), T(-1)) == T(3.14159265358979323846));
  // Measured: 2 (double), 3 (float: pi - a and pi/2 - a round once more
  // against a result of similar size).
  MESSAGE("worst ulp distance " << worst);
  CHECK(worst <= (sizeof(T) == 8 ? 2 : 3));
}

TEST_CASE_TEMPLATE("branch_free_exp is within 2 ulp of std::exp, 0 below the normal range", T,
                   float, double) {
  using dbm::detail::branch_free_exp;
  using B = dbm::detail::float_bits<T>;
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(double(B::exp_min), double(B::exp_max));
  std::int64_t worst = 0;
  auto check = [&](T x) {
    const T a = branch_free_exp(x), r = std::exp(x);
    const std::int64_t d = dbm_test::ulp_distance(a, r);
    worst = std::max(worst, d);
    INFO("x = " << x << ", ours " << a << ", std " << r);
    CHECK(d <= 2);
  };
  for (int k = 0; k < 200000; ++k) check(T(u(rng)));
  // The damage law's range, densely: -excess / lambda in [-ln(100), 0].
  for (int k = 0; k <= 100000; ++k) check(T(-4.60517018598809136804 * k / 100000));
  for (T x : {T(0), T(-0.0), T(1e-30), T(-1e-30), T(0.5), T(-0.5), T(1), T(-1), T(B::exp_min),
              T(B::exp_max)})
    check(x);
  CHECK(branch_free_exp(T(0)) == T(1));
  CHECK(branch_free_exp(T(B::exp_min) - T(1)) == T(0));
  CHECK(branch_free_exp(-std::numeric_limits<T>::max()) == T(0));
  MESSAGE("worst ulp distance " << worst);
}
