// Curvilinear excess (docs/model.md section 3): rules against independent references, small-slope
// accuracy (no cancellation), positivity, symmetry, and the S/C shape values.
#include <dbm/curvilinear.hpp>
#ifdef DBM_TEST_HAVE_GSL
#include <dbm/gsl/curvilinear_adaptive.hpp>
#endif

#include "support.hpp"

#include <array>
#include <random>

namespace {

using dbm::end_slopes;
namespace cv = dbm::curvilinear;

// Reference computed another way: composite 8-point Gauss-Legendre on 64 panels
// in long double, with the integrand formed directly from the cubic polynomial
// y(t) = a (t - 2t^2 + t^3) + b (t^3 - t^2) differentiated by hand.
long double reference_excess(long double L, long double ay, long double by, long double az,
                             long double bz) {
  using table = dbm::detail::gauss_legendre_table<8>;
  const int panels = 64;
  long double sum = 0;
  for (int p = 0; p < panels; ++p) {
    const long double t0 = static_cast<long double>(p) / panels, h = 1.0L / panels;
    for (int k = 0; k < 8; ++k) {
      const long double t = t0 + h * static_cast<long double>(table::x[k]);
      const long double dy = ay * (1 - 4 * t + 3 * t * t) + by * (3 * t * t - 2 * t);
      const long double dz = az * (1 - 4 * t + 3 * t * t) + bz * (3 * t * t - 2 * t);
      const long double s2 = dy * dy + dz * dz;
      sum += h * static_cast<long double>(table::w[k]) * s2 / (1 + std::sqrt(1 + s2));
    }
  }
  return L * sum;
}

template <class Rule, class T>
long double rel_error(T L, const end_slopes<T>& s) {
  const long double ref = reference_excess(L, s.a_y, s.b_y, s.a_z, s.b_z);
  const long double got = dbm::curvilinear_excess<Rule>(L, s);
  return std::fabs(got - ref) / ref;
}

// Shapes used in the sweeps: S (a = b), C (a = -b), one end, and a y/z mix.
template <class T>
std::array<end_slopes<T>, 4> shapes(T m) {
  return {end_slopes<T>{m, m, 0, 0}, end_slopes<T>{m, -m, 0, 0}, end_slopes<T>{0, m, 0, 0},
          end_slopes<T>{T(0.3) * m, T(-0.7) * m, T(0.9) * m, T(0.2) * m}};
}

}  // namespace

TEST_CASE("reference quadrature agrees with the adaptive GSL rule") {
#ifdef DBM_TEST_HAVE_GSL
  for (double m : {1e-8, 1e-4, 1e-2, 0.3, 1.0}) {
    for (const auto& s : shapes(m)) {
      const long double ref = reference_excess(2.0, s.a_y, s.b_y, s.a_z, s.b_z);
      const double gsl = dbm::curvilinear_excess<cv::gsl_adaptive>(2.0, s);
      DBM_CHECK_CLOSE(gsl, ref, 1e-13, 0);
    }
  }
#else
  MESSAGE("GSL not found: adaptive reference not checked");
#endif
}

TEST_CASE_TEMPLATE("S and C shapes give L t^2 / 10 and L t^2 / 6 to second order", T, float,
                   double) {
  const T L = T(3), t = T(1e-3);
  const T eps = std::numeric_limits<T>::epsilon();
  DBM_CHECK_CLOSE(dbm::curvilinear_excess<cv::second_order>(L, end_slopes<T>{t, t, 0, 0}),
                  L * t * t / 10, 4 * eps, 0);
  DBM_CHECK_CLOSE(dbm::curvilinear_excess<cv::second_order>(L, end_slopes<T>{t, -t, 0, 0}),
                  L * t * t / 6, 4 * eps, 0);
  // Gauss-Legendre N >= 3 is exact at second order: the O(t^4) remainder is
  // below 1e-6 relative here.
  DBM_CHECK_CLOSE(dbm::curvilinear_excess<cv::gauss_legendre<3>>(L, end_slopes<T>{t, t, 0, 0}),
                  L * t * t / 10, 1e-6 + 8 * eps, 0);
  DBM_CHECK_CLOSE(dbm::curvilinear_excess<cv::gauss_legendre<3>>(L, end_slopes<T>{t, -t, 0, 0}),
                  L * t * t / 6, 1e-6 + 8 * eps, 0);
  // N = 1 misses the C shape entirely (its midpoint slope is zero): documented.
  CHECK(dbm::curvilinear_excess<cv::gauss_legendre<1>>(L, end_slopes<T>{t, -t, 0, 0}) == T(0));
}

TEST_CASE_TEMPLATE("relative accuracy is kept down to slopes of 1e-12 (no cancellation)", T, float,
                   double) {
  const T eps = std::numeric_limits<T>::epsilon();
  for (int e = -12; e <= -9; ++e) {
    const T m = static_cast<T>(std::pow(10.0, e));
    for (const auto& s : shapes(m)) {
      CAPTURE(m);
      // At these slopes the rules' truncation error (relative O(slope^2)) is far
      // below eps; what remains is rounding: a few eps per operation.
      CHECK(rel_error<cv::second_order>(T(1.5), s) <= 16 * eps);
      CHECK(rel_error<cv::gauss_legendre<3>>(T(1.5), s) <= 16 * eps);
      CHECK(rel_error<cv::gauss_legendre<5>>(T(1.5), s) <= 16 * eps);
      CHECK(rel_error<cv::gauss_legendre<8>>(T(1.5), s) <= 16 * eps);
    }
  }
}

TEST_CASE_TEMPLATE("truncation error shrinks with the number of Gauss points", T, float, double) {
  // At a slope of 0.3 rad every rule is dominated by truncation, not rounding
  // (float too for N <= 4); each extra pair of points must gain accuracy.
  const T m = T(0.3);
  for (const auto& s : shapes(m)) {
    const long double e3 = rel_error<cv::gauss_legendre<3>>(T(1), s);
    const long double e5 = rel_error<cv::gauss_legendre<5>>(T(1), s);
    const long double e2nd = rel_error<cv::second_order>(T(1), s);
    CHECK(e3 < e2nd);
    if (std::is_same_v<T, double>) {
      const long double e7 = rel_error<cv::gauss_legendre<7>>(T(1), s);
      CHECK(e5 < e3);
      CHECK(e7 < e5);
    }
    // The second-order form is within its O(slope^2) bound: 0.25 * slope^2 covers
    // the four shapes (the s^4 / 8 term of the integrand over the s^2 / 2 term).
    CHECK(e2nd <= 0.25L * 0.3L * 0.3L);
  }
}

TEST_CASE_TEMPLATE("excess is non-negative and symmetric in the two ends", T, float, double) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> slope(-1.0, 1.0);
  std::uniform_int_distribution<int> decade(-12, 0);
  for (int i = 0; i < 2000; ++i) {
    const double scale = std::pow(10.0, decade(rng));
    const end_slopes<T> s{T(scale * slope(rng)), T(scale * slope(rng)), T(scale * slope(rng)),
                          T(scale * slope(rng))};
    // Reversing the beam swaps the ends and flips each slope: (a, b) -> (-b, -a).
    const end_slopes<T> rev{-s.b_y, -s.a_y, -s.b_z, -s.a_z};
    const end_slopes<T> swapped{s.b_y, s.a_y, s.b_z, s.a_z};
    const T L = T(0.7);
    const T e2 = dbm::curvilinear_excess<cv::second_order>(L, s);
    const T g3 = dbm::curvilinear_excess<cv::gauss_legendre<3>>(L, s);
    const T g8 = dbm::curvilinear_excess<cv::gauss_legendre<8>>(L, s);
    CHECK(e2 >= T(0));
    CHECK(g3 >= T(0));
    CHECK(g8 >= T(0));
    CHECK(std::isfinite(g8));
    // Mirror-symmetric Gauss nodes: the reversed beam sees the same node set.
    const T eps = std::numeric_limits<T>::epsilon();
    DBM_CHECK_CLOSE(dbm::curvilinear_excess<cv::gauss_legendre<3>>(L, rev), g3, 8 * eps, 0);
    DBM_CHECK_CLOSE(dbm::curvilinear_excess<cv::gauss_legendre<8>>(L, swapped), g8, 8 * eps, 0);
    DBM_CHECK_CLOSE(dbm::curvilinear_excess<cv::second_order>(L, rev), e2, 4 * eps, 0);
  }
}

TEST_CASE_TEMPLATE("zero slopes give exactly zero, huge slopes stay finite", T, float, double) {
  CHECK(dbm::curvilinear_excess<cv::gauss_legendre<4>>(T(2), end_slopes<T>{}) == T(0));
  CHECK(dbm::curvilinear_excess<cv::second_order>(T(2), end_slopes<T>{}) == T(0));
  // The beam kernel saturates slopes at 1e3; far above that the integrand is
  // still finite and close to |y'| - 1 per unit length.
  const end_slopes<T> steep{T(1e6), T(1e6), 0, 0};
  const T g = dbm::curvilinear_excess<cv::gauss_legendre<8>>(T(1), steep);
  CHECK(std::isfinite(g));
  CHECK(g > T(1e5));
}
