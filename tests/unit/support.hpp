// Test helpers shared by the suites: one tolerance check that prints names and
// values, ulp distances, parameter sweeps over the three regimes, and the name of
// the parameter a call rejects.
#pragma once

#include <dbm/error.hpp>

#include <doctest/doctest.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>

namespace dbm_test {

/// The number of OpenMP threads of the next parallel regions (a no-op without OpenMP).
inline void set_threads(int n) {
#ifdef _OPENMP
  omp_set_num_threads(n);
#else
  (void)n;
#endif
}

/// |actual - expected| <= rel * |expected| + abs, reported with both values.
#define DBM_CHECK_CLOSE(actual, expected, rel, abs_tol)                                         \
  do {                                                                                          \
    const long double dbm_a_ = static_cast<long double>(actual);                                \
    const long double dbm_e_ = static_cast<long double>(expected);                              \
    const long double dbm_err_ = std::fabs(dbm_a_ - dbm_e_);                                    \
    const long double dbm_lim_ = static_cast<long double>(rel) * std::fabs(dbm_e_) +           \
                                 static_cast<long double>(abs_tol);                             \
    INFO(#actual " = " << ::dbm_test::str(dbm_a_) << ", " #expected " = "                      \
                       << ::dbm_test::str(dbm_e_) << ", error " << ::dbm_test::str(dbm_err_)   \
                       << " > limit " << ::dbm_test::str(dbm_lim_));                           \
    CHECK(dbm_err_ <= dbm_lim_);                                                                \
  } while (0)

inline std::string str(long double v) {
  std::ostringstream os;
  os.precision(20);
  os << v;
  return os.str();
}

/// Distance in units in the last place between two finite values of T.
template <class T>
std::int64_t ulp_distance(T a, T b) {
  static_assert(std::is_floating_point_v<T>);
  using I = std::conditional_t<sizeof(T) == 4, std::int32_t, std::int64_t>;
  I ia, ib;
  std::memcpy(&ia, &a, sizeof(T));
  std::memcpy(&ib, &b, sizeof(T));
  // Map the sign-magnitude representation onto a monotone integer line.
  if (ia < 0) ia = std::numeric_limits<I>::min() - ia;
  if (ib < 0) ib = std::numeric_limits<I>::min() - ib;
  const std::int64_t d = static_cast<std::int64_t>(ia) - static_cast<std::int64_t>(ib);
  return d < 0 ? -d : d;
}

template <class T>
bool all_finite(std::initializer_list<T> xs) {
  for (T x : xs)
    if (!std::isfinite(x)) return false;
  return true;
}

/// The three regimes of the property suites: exactly zero, tiny (1e-8 of a
/// typical scale), and random of the typical scale.
enum class regime { zero, tiny, random };
inline const char* name(regime r) {
  return r == regime::zero ? "zero" : r == regime::tiny ? "1e-8" : "random";
}

/// Name of the parameter the call rejects with dbm::parameter_error ("" when it
/// throws nothing); its message in *message when given.
inline std::string rejected(const std::function<void()>& f, std::string* message = nullptr) {
  try {
    f();
  } catch (const dbm::parameter_error& e) {
    if (message) *message = e.what();
    return e.name();
  }
  return "";
}

}  // namespace dbm_test
