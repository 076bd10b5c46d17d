// dbm — the scalar layer of the per-beam kernel (beam_kernel.hpp): select,
// sqrt, atan2, exp and the sign bit, for the arithmetic types (branch-free, so
// that a loop over beams vectorises) and for other scalars such as Eigen's
// AutoDiffScalar (std:: functions, found by argument-dependent lookup).  The
// pattern of xsimd's scalar overloads and Eigen's pselect: the kernel is
// written once against these, and each scalar type brings its own.
//
// Why not std::atan2 / std::exp: they are calls into libm, which the compiler
// cannot vectorise (and libm's atan2 alone was 15% of a per-beam update).
// These are plain arithmetic, selects and integer bit operations, so a loop
// over beams that uses them vectorises.  Accuracy (tests/unit/test_branch_free_math.cpp,
// against std::atan2 / std::exp over sweeps of magnitudes and quadrants):
// atan2 within 2 ulp (double) and 3 ulp (float), exp within 1 ulp.
//
// The atan polynomial is fitted by scripts/fit_atan.py (least squares of the
// relative error on Chebyshev nodes, 50 digits): atan(u) = u + u^3 P(u^2) for
// |u| <= tan(pi/8), relative error 1.6e-18 (degree 10, double) and 6.9e-10
// (degree 4, float) before rounding.  exp uses the Taylor series of degree 13
// (double) or 7 (float) on |r| <= ln(2)/2, whose remainder is below 1e-17 and
// 1e-9.
#pragma once

#include <dbm/detail/constants.hpp>
#include <dbm/error.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace dbm {
namespace detail {

template <class T>
struct float_bits;
template <>
struct float_bits<double> {
  using integer = std::int64_t;
  static constexpr int mantissa = 52;
  static constexpr integer bias = 1023;
  static constexpr double round_shift = 6755399441055744.0;  // 1.5 * 2^52
  static constexpr double exp_min = -708.0, exp_max = 709.0;  // 2^n stays normal
};
template <>
struct float_bits<float> {
  using integer = std::int32_t;
  static constexpr int mantissa = 23;
  static constexpr integer bias = 127;
  static constexpr float round_shift = 12582912.0f;  // 1.5 * 2^23
  static constexpr float exp_min = -87.0f, exp_max = 88.0f;
};

template <class To, class From>
DBM_INLINE To bit_cast_value(const From& f) {
  static_assert(sizeof(To) == sizeof(From), "bit_cast_value: sizes differ");
  To t;
  std::memcpy(&t, &f, sizeof t);
  return t;
}

/// P(z) of atan(u) = u + u^3 P(u^2), |u| <= tan(pi/8).
DBM_INLINE double atan_polynomial(double z) {
  return -0.3333333333333319 +
         z * (0.19999999999952703 +
              z * (-0.1428571428013081 +
                   z * (0.1111111078095882 +
                        z * (-0.09090897702304444 +
                             z * (0.07692059453505196 +
                                  z * (-0.06663097407685092 +
                                       z * (0.05847852810403946 +
                                            z * (-0.05039184214878752 +
                                                 z * (0.038062437388518604 +
                                                      z * -0.017905760331417685)))))))));
}
DBM_INLINE float atan_polynomial(float z) {
  return -0.33333314917444684f +
         z * (0.19998461017880184f +
              z * (-0.14243395586777866f + z * (0.10593064672201477f + z * -0.060767712831448155f)));
}

/// atan2(y, x) in [-pi, pi] for finite y, x, without branches: the octant by
/// selects (|y| <= |x| or not, x < 0, y < 0), then one division into
/// |u| <= tan(pi/8) (u = mn/mx, or (mn - mx)/(mn + mx) with pi/4 added).
/// atan2(+-0, 0) = +-0, atan2(+-0, negative) = +-pi.
template <class T>
DBM_INLINE T branch_free_atan2(T y, T x) {
  // pi / 2 and pi / 4 by exact scalings of the one pi (the same bits as their literals).
  const T pi = detail::pi<T>(), half_pi = T(0.5) * pi, quarter_pi = T(0.25) * pi,
          tan_pi_8 = T(0.414213562373095048802);
  const T mx_ = -x, my_ = -y;
  const T ax = x < T(0) ? mx_ : x, ay = y < T(0) ? my_ : y;
  const T mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
  const bool upper = mn > tan_pi_8 * mx;  // t = mn/mx in (tan(pi/8), 1]
  // Candidates computed, then selected (vectorises without -fno-trapping-math).
  const T diff = mn - mx, sum = mn + mx, safe_mx = mx > T(0) ? mx : T(1);
  const T num = upper ? diff : mn;
  const T den = upper ? sum : safe_mx;
  const T u = num / den;
  const T z = u * u;
  const T a0 = u + u * z * atan_polynomial(z), a0_shifted = quarter_pi + a0;
  const T a1 = upper ? a0_shifted : a0, a1_reflected = half_pi - a1;
  const T a2 = ay > ax ? a1_reflected : a1, a2_reflected = pi - a2;
  const T a = x < T(0) ? a2_reflected : a2;
  const T minus_a = -a;
  // The sign bit of y: atan2(-0, -1) = -pi.
  const bool negative = bit_cast_value<typename float_bits<T>::integer>(y) < 0;
  return negative ? minus_a : a;
}

/// Taylor polynomial of exp(r), |r| <= ln(2)/2.
DBM_INLINE double exp_polynomial(double r) {
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  return p * r + 1.0;
}
DBM_INLINE float exp_polynomial(float r) {
  float p = 1.0f / 5040.0f;
  p = p * r + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  return p * r + 1.0f;
}

/// exp(x) for finite x without branches: x = n ln 2 + r, n by the rounding
/// shift (no call to rint), r in two parts of ln 2 (Cody-Waite), 2^n from the
/// exponent bits.  Below exp_min the result is 0 (exp(-708) = 3e-308: the
/// damage fractions it serves are then 0 to any precision), above exp_max it
/// is exp(exp_max).
template <class T>
DBM_INLINE T branch_free_exp(T x) {
  using B = float_bits<T>;
  using I = typename B::integer;
  const T log2e = T(1.44269504088896340736);
  // ln 2 = ln2_hi + ln2_lo, ln2_hi with its low mantissa bits zero so that
  // n ln2_hi is exact for |n| < 2^11.
  const T ln2_hi = std::is_same<T, double>::value ? T(0.693147180369123816490)
                                                   : T(0.693145751953125);
  const T ln2_lo = std::is_same<T, double>::value ? T(1.90821492927058770002e-10)
                                                   : T(1.42860682030941723212e-6);
  const T xc = x < B::exp_min ? T(B::exp_min) : (x > B::exp_max ? T(B::exp_max) : x);
  const T shifted = xc * log2e + B::round_shift;
  const T n = shifted - B::round_shift;  // round(xc / ln 2), exact
  const T r = (xc - n * ln2_hi) - n * ln2_lo;
  // n as an integer from the low mantissa bits of `shifted` (no conversion
  // instruction, which AVX2 lacks for double -> int64).
  const I ni = bit_cast_value<I>(shifted) - bit_cast_value<I>(T(B::round_shift));
  // The shift on the unsigned type: a NaN x gives an arbitrary ni (the result
  // is NaN through r all the same), and a left shift of a negative is undefined.
  using U = std::make_unsigned_t<I>;
  const T scale = bit_cast_value<T>(static_cast<U>(static_cast<U>(ni + B::bias) << B::mantissa));
  const T e = exp_polynomial(r) * scale;
  return x < B::exp_min ? T(0) : e;
}

// ---- the kernel's scalar layer ------------------------------------------------

/// c ? a : b between two computed values: for arithmetic types GCC and Clang
/// turn it into a blend inside a vectorised loop (no arithmetic in the arms,
/// so no -fno-trapping-math is needed for it).  By value: a select between two
/// references would be a load from a selected address, which is not a blend.
template <class T>
DBM_INLINE T select(bool c, T a, T b) {
  return c ? a : b;
}

template <class T>
DBM_INLINE T kernel_sqrt(const T& x) {
  using std::sqrt;
  return sqrt(x);
}

/// atan2: branch_free_atan2 for float and double (2-3 ulp, vectorises), the
/// scalar's own atan2 otherwise (AutoDiffScalar: exact derivatives).
template <class T>
DBM_INLINE T kernel_atan2(const T& y, const T& x) {
  if constexpr (std::is_floating_point_v<T>) {
    return branch_free_atan2(y, x);
  } else {
    using std::atan2;
    return atan2(y, x);
  }
}

/// exp: branch_free_exp for float and double (1 ulp, vectorises), else the scalar's own.
template <class T>
DBM_INLINE T kernel_exp(const T& x) {
  if constexpr (std::is_floating_point_v<T>) {
    return branch_free_exp(x);
  } else {
    using std::exp;
    return exp(x);
  }
}

/// The sign bit (as std::signbit, which does not vectorise): true for -0.
template <class T>
DBM_INLINE bool sign_bit(const T& x) {
  if constexpr (std::is_floating_point_v<T>) {
    return bit_cast_value<typename float_bits<T>::integer>(x) < 0;
  } else {
    return sign_bit(x.value());
  }
}

/// A power of two k with k x <= 2 for x >= 0 finite (2^-E, E the binary
/// exponent of x, from its exponent bits: no division, exact scaling); 1 for
/// non-arithmetic scalars (AutoDiff).  Values scaled by it square without
/// overflow.
template <class T>
DBM_INLINE T inverse_exponent_scale(const T& x) {
  if constexpr (std::is_floating_point_v<T>) {
    using B = float_bits<T>;
    using I = typename B::integer;
    const I exponent_mask = I(2 * B::bias + 1) << B::mantissa;
    const I e = bit_cast_value<I>(x) & exponent_mask;
    return bit_cast_value<T>(I(I(I(2 * B::bias) << B::mantissa) - e));
  } else {
    (void)x;
    return T(1);
  }
}

}  // namespace detail
}  // namespace dbm
