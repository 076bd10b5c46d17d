// dbm — curvilinear excess L_curve - L of a deformed beam (paper eq 6, 15-16;
// docs/model.md section 3).
//
// In the current beam frame (x along the chord, both ends on the axis) each
// transverse deflection is the cubic Hermite polynomial with zero end
// displacement and end slopes a (at x = 0) and b (at x = L).  With t = x / L:
//     y'(t) = a (1 - 4t + 3t^2) + b (3t^2 - 2t)
// and the excess of the curvilinear length over the chord is
//     delta_sb = L * int_0^1 (sqrt(1 + s^2) - 1) dt,   s^2 = y'^2 + z'^2.
// The integrand is evaluated as s^2 / (1 + sqrt(1 + s^2)): subtracting 1 (or L)
// from a separately computed length cancels every digit at small slopes.
//
// Rules are tag types chosen at compile time:
//   curvilinear::second_order        closed form L/30 sum(2a^2 - ab + 2b^2), no sqrt
//   curvilinear::gauss_legendre<N>   N = 1..8 points on [0, 1]
//   curvilinear::gsl_adaptive        adaptive reference, opt-in header
//                                    <dbm/gsl/curvilinear_adaptive.hpp> (GPL GSL)
// docs/accuracy-cost.md tabulates their error and cost; default_rule is chosen there.
#pragma once

#include <dbm/error.hpp>

#include <cmath>

namespace dbm {

/// End slopes of the two transverse deflections in the current beam frame
/// (dimensionless, dy/dx and dz/dx at x = 0 and x = L, same sign convention
/// at both ends).  Precondition: finite, |slope| < 1e15 (float: 1e18).
template <class T>
struct end_slopes {
  T a_y{0}, b_y{0}, a_z{0}, b_z{0};
};

namespace curvilinear {

/// Closed form exact to O(slope^4) (second order in the slopes).
struct second_order {};

/// Gauss-Legendre quadrature with N points on [0, 1].  N <= 2 is not exact even
/// at second order (N = 1 gives zero for a C shape, N = 2 for an S shape: their
/// nodes sit on the zeros of y'); N >= 3 is.  The relative error goes like
/// slope^2 for N = 3, 4, slope^4 for N = 5, 6, slope^6 for N = 7, 8.
template <int N>
struct gauss_legendre {
  static_assert(N >= 1 && N <= 8, "gauss_legendre: N must be in 1..8");
};

/// Default rule, chosen from the measured table in docs/accuracy-cost.md: relative
/// error <= 2.1e-3 for slopes <= 0.1 rad (where beams damage and break), an
/// overestimate, with no sqrt and no division.  The cubic Hermite shape is the
/// small-slope Euler-Bernoulli deflection, itself accurate to O(slope^2) only, so
/// integrating it more precisely adds digits the beam model does not have.
/// gauss_legendre<5> (7.5e-7 at 0.1 rad) when the cubic's arc length is wanted.
using default_rule = second_order;

/// Customisation point: one specialisation per rule, with
/// `template <class T> static T excess(const T& L, const end_slopes<T>&)`.
template <class Rule>
struct rule_traits;

}  // namespace curvilinear

namespace detail {

/// sqrt(1 + s2) - 1 without cancellation.
template <class T>
DBM_INLINE T curvilinear_integrand(const T& s2) {
  using std::sqrt;
  return s2 / (T(1) + sqrt(T(1) + s2));
}

/// Hermite shape-function derivatives: y'(t) = a p(t) + b q(t).
constexpr double hermite_p(double t) { return 1.0 - 4.0 * t + 3.0 * t * t; }
constexpr double hermite_q(double t) { return 3.0 * t * t - 2.0 * t; }

/// Gauss-Legendre nodes and weights on [0, 1] (40-digit computation, rounded).
template <int N>
struct gauss_legendre_table;

template <> struct gauss_legendre_table<1> {
  static constexpr double x[1] = {0.5};
  static constexpr double w[1] = {1.0};
};
template <> struct gauss_legendre_table<2> {
  static constexpr double x[2] = {0.2113248654051871177454256, 0.7886751345948128822545744};
  static constexpr double w[2] = {0.5, 0.5};
};
template <> struct gauss_legendre_table<3> {
  static constexpr double x[3] = {0.1127016653792583114820735, 0.5, 0.8872983346207416885179265};
  static constexpr double w[3] = {0.2777777777777777777777778, 0.4444444444444444444444444,
                                  0.2777777777777777777777778};
};
template <> struct gauss_legendre_table<4> {
  static constexpr double x[4] = {0.06943184420297371238802676, 0.3300094782075718675986671,
                                  0.6699905217924281324013329, 0.9305681557970262876119732};
  static constexpr double w[4] = {0.173927422568726928686532, 0.326072577431273071313468,
                                  0.326072577431273071313468, 0.173927422568726928686532};
};
template <> struct gauss_legendre_table<5> {
  static constexpr double x[5] = {0.04691007703066800360118656, 0.2307653449471584544818428, 0.5,
                                  0.7692346550528415455181572, 0.9530899229693319963988134};
  static constexpr double w[5] = {0.118463442528094543757132, 0.2393143352496832340206458,
                                  0.2844444444444444444444444, 0.2393143352496832340206458,
                                  0.118463442528094543757132};
};
template <> struct gauss_legendre_table<6> {
  static constexpr double x[6] = {0.03376524289842398609384922, 0.1693953067668677431693002,
                                  0.3806904069584015456847491, 0.6193095930415984543152509,
                                  0.8306046932331322568306998, 0.9662347571015760139061508};
  static constexpr double w[6] = {0.08566224618958517252014807, 0.1803807865240693037849168,
                                  0.2339569672863455236949352, 0.2339569672863455236949352,
                                  0.1803807865240693037849168, 0.08566224618958517252014807};
};
template <> struct gauss_legendre_table<7> {
  static constexpr double x[7] = {0.02544604382862073773690516, 0.1292344072003027800680676,
                                  0.2970774243113014165466968, 0.5,
                                  0.7029225756886985834533032, 0.8707655927996972199319324,
                                  0.9745539561713792622630948};
  static constexpr double w[7] = {0.06474248308443484663530572, 0.1398526957446383339507339,
                                  0.1909150252525594724751849, 0.208979591836734693877551,
                                  0.1909150252525594724751849, 0.1398526957446383339507339,
                                  0.06474248308443484663530572};
};
template <> struct gauss_legendre_table<8> {
  static constexpr double x[8] = {0.01985507175123188415821957, 0.101666761293186630204223,
                                  0.2372337950418355070911305, 0.4082826787521750975302619,
                                  0.5917173212478249024697381, 0.7627662049581644929088695,
                                  0.898333238706813369795777, 0.9801449282487681158417804};
  static constexpr double w[8] = {0.05061426814518812957626568, 0.111190517226687235272178,
                                  0.1568533229389436436689811, 0.1813418916891809914825752,
                                  0.1813418916891809914825752, 0.1568533229389436436689811,
                                  0.111190517226687235272178, 0.05061426814518812957626568};
};

}  // namespace detail

namespace curvilinear {

template <>
struct rule_traits<second_order> {
  static constexpr const char* name = "second_order";
  template <class T>
  DBM_INLINE static T excess(const T& L, const end_slopes<T>& s) {
    // int_0^1 y'^2 dt = (2a^2 - ab + 2b^2) / 15 for the cubic Hermite shape.
    const T qy = T(2) * s.a_y * s.a_y - s.a_y * s.b_y + T(2) * s.b_y * s.b_y;
    const T qz = T(2) * s.a_z * s.a_z - s.a_z * s.b_z + T(2) * s.b_z * s.b_z;
    return L * (qy + qz) / T(30);
  }
};

template <int N>
struct rule_traits<gauss_legendre<N>> {
  static constexpr const char* name = "gauss_legendre";  // with points = N
  static constexpr int points = N;
  template <class T>
  DBM_INLINE static T excess(const T& L, const end_slopes<T>& s) {
    using table = detail::gauss_legendre_table<N>;
    T sum(0);
    for (int k = 0; k < N; ++k) {
      const T p = T(detail::hermite_p(table::x[k]));
      const T q = T(detail::hermite_q(table::x[k]));
      const T yp = s.a_y * p + s.b_y * q;
      const T zp = s.a_z * p + s.b_z * q;
      sum += T(table::w[k]) * detail::curvilinear_integrand(T(yp * yp + zp * zp));
    }
    return L * sum;
  }
};

}  // namespace curvilinear

/// delta_sb = L_curve - L >= 0 of a beam of current chord length L (> 0) with
/// end slopes s, by the compile-time rule Rule (eq 6, 15-16).  Same unit as L.
template <class Rule = curvilinear::default_rule, class T>
DBM_INLINE T curvilinear_excess(const T& L, const end_slopes<T>& s) {
  return curvilinear::rule_traits<Rule>::template excess<T>(L, s);
}

}  // namespace dbm
