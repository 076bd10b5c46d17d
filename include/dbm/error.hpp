// dbm — errors and input validation.
//
// Every public set-up function (constructors of beam parameters, lattice
// builders, ...) validates its input and throws dbm::parameter_error whose
// message names the parameter, its value and the admissible range.  The
// per-step kernels do not re-check (hot path): they state their
// preconditions and assert them in debug builds only (DBM_ASSERT).  The
// assertions are written as "not violated" so that a NaN passes them: NaN is
// not a programming error of the caller but a state to report, which the
// integrator does with the step, element and beam (numerical_error).
#pragma once

#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#ifndef DBM_ASSERT
#define DBM_ASSERT(cond) assert(cond)
#endif

/// The small kernels a beam loop calls: always inlined (GCC, Clang), so that
/// the loop stays one vectorisable body (beam_arrays.hpp) even in translation
/// units with many instantiations, where the compiler's inlining budget runs out.
/// A build may define it (e.g. as plain `inline`) when it does not need the
/// vector loop, such as a sanitizer build, whose compile time it dominates.
#ifndef DBM_INLINE
#if defined(__GNUC__)
#define DBM_INLINE inline __attribute__((always_inline))
#else
#define DBM_INLINE inline
#endif
#endif

/// Before the kernel's 3-component loops: unrolled completely before the
/// vectoriser sees the beam loop (which it cannot vectorise around inner loops).
#if defined(__clang__)
#define DBM_UNROLL _Pragma("unroll")
#elif defined(__GNUC__)
#define DBM_UNROLL _Pragma("GCC unroll 4")
#else
#define DBM_UNROLL
#endif

/// On the staged beam loop (beam_arrays.hpp): GCC's scheduling of the
/// instructions before register allocation, which x86 builds leave off.  Each
/// beam is one long dependent chain; scheduled, the chains of a loop body's
/// beams and ends are interleaved instead of following one another in source
/// order, which the processor's window overlaps little over bodies of hundreds
/// of instructions.  It moves instructions, not operations
/// (docs/performance.md, "Scheduling the beam loop").  A build may define it
/// empty.  DBM_UNSCHEDULED_LOOP: a loop kept out of a scheduled function (not
/// inlined into it), where scheduling spilled more than it gained.
#ifndef DBM_SCHEDULED_LOOP
#if defined(__GNUC__) && !defined(__clang__) && (defined(__x86_64__) || defined(__i386__))
#define DBM_SCHEDULED_LOOP __attribute__((optimize("schedule-insns", "sched-pressure")))
#define DBM_UNSCHEDULED_LOOP __attribute__((noinline))
#else
#define DBM_SCHEDULED_LOOP
#endif
#endif
#ifndef DBM_UNSCHEDULED_LOOP
#define DBM_UNSCHEDULED_LOOP
#endif

namespace dbm {

/// Thrown for a parameter outside its admissible range (NaN included).
class parameter_error : public std::invalid_argument {
public:
  parameter_error(std::string name, double value, std::string admissible,
                  const std::string& why = {})
      : std::invalid_argument(make_message(name, value, admissible, why)),
        name_(std::move(name)), value_(value), admissible_(std::move(admissible)), why_(why) {}

  const std::string& name() const noexcept { return name_; }
  double value() const noexcept { return value_; }
  const std::string& admissible() const noexcept { return admissible_; }
  /// What the message says after the value (empty: "is outside its admissible range"),
  /// so that a caller can add context and rethrow without repeating the message.
  const std::string& why() const noexcept { return why_; }

private:
  static std::string make_message(const std::string& name, double value,
                                  const std::string& admissible, const std::string& why) {
    std::ostringstream os;
    os.precision(std::numeric_limits<double>::max_digits10);
    os << "dbm: parameter '" << name << "' = " << value;
    if (!why.empty()) os << " " << why;
    else os << " is outside its admissible range";
    os << "; admissible: " << admissible;
    return os.str();
  }
  std::string name_;
  double value_;
  std::string admissible_;
  std::string why_;
};

/// Thrown for a file that cannot be written or read back: I/O failures, a
/// checkpoint of another format or lattice, a truncated or corrupted file, and
/// output that would contain a NaN or an infinity.  The message says which.
class io_error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Thrown when a run meets a NaN or an infinity: names the step, the element
/// and the beam where it appeared (-1 where it does not apply).
class numerical_error : public std::runtime_error {
public:
  numerical_error(const std::string& what, long step, int element, int beam)
      : std::runtime_error(what), step_(step), element_(element), beam_(beam) {}
  long step() const noexcept { return step_; }
  int element() const noexcept { return element_; }
  int beam() const noexcept { return beam_; }

private:
  long step_;
  int element_, beam_;
};

namespace detail {

/// C++20's std::type_identity: keeps scalar arguments out of template argument
/// deduction, so that make_beam_bond(..., 30e9, 0.2, r) works for T = float
/// and for dual numbers.
template <class T>
struct type_identity {
  using type = T;
};
template <class T>
using type_identity_t = typename type_identity<T>::type;

/// The plain value of a scalar: arithmetic types, or types with .value()
/// (Eigen's AutoDiffScalar), so that set-up checks work for dual numbers too.
template <class T>
double to_double(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) return static_cast<double>(x);
  else return to_double(x.value());
}

/// Machine epsilon of T's arithmetic (double's for non-arithmetic scalars).
template <class T>
constexpr double scalar_epsilon() {
  if constexpr (std::is_arithmetic_v<T>) return static_cast<double>(std::numeric_limits<T>::epsilon());
  else return std::numeric_limits<double>::epsilon();
}

/// Smallest normal and largest finite value of T (double's for non-arithmetic scalars).
template <class T>
constexpr double scalar_min_normal() {
  if constexpr (std::is_arithmetic_v<T>) return static_cast<double>(std::numeric_limits<T>::min());
  else return std::numeric_limits<double>::min();
}
template <class T>
constexpr double scalar_max() {
  if constexpr (std::is_arithmetic_v<T>) return static_cast<double>(std::numeric_limits<T>::max());
  else return std::numeric_limits<double>::max();
}

inline std::string format_number(double v) {
  std::ostringstream os;
  os.precision(std::numeric_limits<double>::max_digits10);
  os << v;
  return os.str();
}

// Written as !(x > lo) so that NaN is rejected by every check.
template <class T>
void require_positive(const char* name, const T& value) {
  const double v = to_double(value);
  if (!(v > 0.0) || !std::isfinite(v)) throw parameter_error(name, v, "finite and > 0");
}

template <class T>
void require_non_negative(const char* name, const T& value) {
  const double v = to_double(value);
  if (!(v >= 0.0) || !std::isfinite(v)) throw parameter_error(name, v, "finite and >= 0");
}

/// A derived set-up quantity T must hold: finite, and normal and > 0 if positive
/// (a subnormal stiffness has lost its digits; an overflow is inf).
template <class T>
void require_representable(const std::string& name, const T& value, bool positive = true) {
  const double v = to_double(value);
  const bool ok = std::isfinite(v) && std::abs(v) <= scalar_max<T>() && (!positive || v >= scalar_min_normal<T>());
  if (!ok)
    throw parameter_error(name, v,
                          positive ? "finite, > 0 and normal in the beam's scalar type"
                                   : "finite in the beam's scalar type",
                          "is not representable in the beam's scalar type");
}

/// Open interval (lo, hi).
template <class T>
void require_open_interval(const char* name, const T& value, double lo, double hi) {
  const double v = to_double(value);
  if (!(v > lo && v < hi))
    throw parameter_error(name, v, "(" + format_number(lo) + ", " + format_number(hi) + ")");
}

}  // namespace detail
}  // namespace dbm
