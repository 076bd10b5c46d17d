// Accuracy of the curvilinear-excess rules (docs/model.md section 3): relative
// error of dbm::curvilinear_excess<Rule, T> against a high-precision reference,
// for end slopes from 1e-8 to 1 rad.  The cost half of the table is
// bench/bench_curvilinear.cpp; scripts/accuracy_cost_curvilinear.py combines
// both into docs/accuracy-cost.md.
//
// Reference, computed independently of the library's rules and tables:
//   long double composite Gauss-Legendre, kPanels panels of kPoints points whose
//   nodes and weights are computed here by Newton iteration on P_n, of the
//   cancellation-free integrand s^2 / (1 + sqrt(1 + s^2)).
// Checks of the reference (stderr, non-zero exit status if one fails):
//   - convergence: the same rule with half the panels;
//   - series: for small slopes, sum_k binom(1/2, k) int_0^1 s^(2k) dt with the
//     polynomial s^2(t) integrated exactly, in long double;
//   - GSL: curvilinear::gsl_adaptive (qag, relative tolerance 1e-13), when built
//     with dbm::gsl.
//
// Inputs: 33 slope magnitudes t = 10^(-8 + i/4), i = 0..32, and for each the
// shapes (all in the y plane unless stated)
//   S:    a = b = t          C:   a = -b = t          one_end: a = t, b = 0
//   mix0..mix7: a_y, b_y, a_z, b_z = t u, u uniform in [-1, 1]^4 (fixed seed)
//               rescaled so that max |u_i| = 1.
// The slopes and L are rounded to the scalar T first; the reference is computed
// from those rounded values, so the error is the rule's, not the input's.
//
// Output (stdout, CSV): rule,scalar,slope,max_rel_error,worst_shape
// where max_rel_error is the maximum over the shapes of |rule - ref| / ref.

#include <dbm/curvilinear.hpp>
#if defined(DBM_BENCH_HAVE_GSL)
#include <dbm/gsl/curvilinear_adaptive.hpp>
#endif

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

using ld = long double;

// ---- reference ----------------------------------------------------------------

struct quadrature {
  std::vector<ld> x, w;  // on [0, 1]
};

/// P_n(z) and P_n'(z) by the three-term recurrence.
void legendre(int n, ld z, ld& p, ld& dp) {
  ld p0 = 1, p1 = z;
  for (int k = 2; k <= n; ++k) {
    const ld p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  p = p1;
  dp = n * (z * p1 - p0) / (z * z - 1);
}

/// n-point Gauss-Legendre on [0, 1] in long double: Newton on P_n from the
/// usual cos(pi (i + 3/4) / (n + 1/2)) initial guess.
quadrature gauss_legendre_ld(int n) {
  const ld pi = 3.141592653589793238462643383279502884L;
  quadrature q;
  for (int i = 0; i < n; ++i) {
    ld z = std::cos(pi * (static_cast<ld>(i) + 0.75L) / (static_cast<ld>(n) + 0.5L));
    ld p = 0, dp = 0;
    for (int it = 0; it < 100; ++it) {
      legendre(n, z, p, dp);
      const ld dz = p / dp;
      z -= dz;
      if (std::fabs(dz) <= 4 * LDBL_EPSILON) break;  // quadratic: z is now exact to rounding
    }
    legendre(n, z, p, dp);
    q.x.push_back((1 - z) / 2);
    q.w.push_back(1 / ((1 - z * z) * dp * dp));  // 2 / ((1 - z^2) P_n'^2), halved for [0, 1]
  }
  return q;
}

struct slopes_ld {
  ld a_y, b_y, a_z, b_z;
};

ld integrand_ld(const slopes_ld& s, ld t) {
  const ld p = 1 - 4 * t + 3 * t * t, q = 3 * t * t - 2 * t;
  const ld yp = s.a_y * p + s.b_y * q, zp = s.a_z * p + s.b_z * q;
  const ld s2 = yp * yp + zp * zp;
  return s2 / (1 + std::sqrt(1 + s2));
}

/// int_0^1 (sqrt(1 + s^2) - 1) dt by composite Gauss-Legendre.
ld composite(const slopes_ld& s, const quadrature& q, int panels) {
  const ld h = 1.0L / panels;
  ld sum = 0;
  for (int j = 0; j < panels; ++j) {
    ld panel = 0;
    for (std::size_t k = 0; k < q.x.size(); ++k)
      panel += q.w[k] * integrand_ld(s, (static_cast<ld>(j) + q.x[k]) * h);
    sum += panel;
  }
  return sum * h;
}

constexpr int kPoints = 16;
constexpr int kPanels = 64;

const quadrature& reference_rule() {
  static const quadrature q = gauss_legendre_ld(kPoints);
  return q;
}

ld reference(const slopes_ld& s) { return composite(s, reference_rule(), kPanels); }

/// Upper bound of s^2 on [0, 1]: |p|, |q| <= 1 there.
ld s2_bound(const slopes_ld& s) {
  const ld y = std::fabs(s.a_y) + std::fabs(s.b_y), z = std::fabs(s.a_z) + std::fabs(s.b_z);
  return y * y + z * z;
}

using poly = std::vector<ld>;  // coefficients in t, lowest first

poly multiply(const poly& a, const poly& b) {
  poly c(a.size() + b.size() - 1, 0.0L);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

ld integrate01(const poly& a) {
  ld sum = 0;
  for (std::size_t j = a.size(); j-- > 0;) sum += a[j] / static_cast<ld>(j + 1);
  return sum;
}

/// sum_k binom(1/2, k) int_0^1 (s^2)^k dt, to convergence.  Precondition:
/// s2_bound(s) <= 1e-2 (geometric convergence with ratio <= 1e-2).
ld series(const slopes_ld& s) {
  // y'(t) = a (1 - 4t + 3t^2) + b (3t^2 - 2t) = a + (-4a - 2b) t + 3 (a + b) t^2
  const poly yp = {s.a_y, -4 * s.a_y - 2 * s.b_y, 3 * (s.a_y + s.b_y)};
  const poly zp = {s.a_z, -4 * s.a_z - 2 * s.b_z, 3 * (s.a_z + s.b_z)};
  poly s2 = multiply(yp, yp);
  const poly z2 = multiply(zp, zp);
  for (std::size_t i = 0; i < s2.size(); ++i) s2[i] += z2[i];
  ld c = 0.5L, sum = 0;
  poly power = s2;
  for (int k = 1; k <= 40; ++k) {
    const ld term = c * integrate01(power);
    sum += term;
    if (std::fabs(term) <= 1e-24L * std::fabs(sum)) break;
    c *= (0.5L - k) / (k + 1);
    power = multiply(power, s2);
  }
  return sum;
}

// ---- inputs -------------------------------------------------------------------

struct shape {
  std::string name;
  double u[4];  // a_y, b_y, a_z, b_z per unit slope magnitude
};

std::vector<shape> shapes() {
  std::vector<shape> v = {{"S", {1, 1, 0, 0}}, {"C", {1, -1, 0, 0}}, {"one_end", {1, 0, 0, 0}}};
  std::mt19937_64 gen(20240601ULL);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int d = 0; d < 8; ++d) {
    shape s{"mix" + std::to_string(d), {u(gen), u(gen), u(gen), u(gen)}};
    double m = 0;
    for (double x : s.u) m = std::max(m, std::fabs(x));
    for (double& x : s.u) x /= m;
    v.push_back(s);
  }
  return v;
}

std::vector<double> slope_grid() {
  std::vector<double> t;
  for (int i = 0; i <= 32; ++i) t.push_back(std::pow(10.0, -8.0 + i / 4.0));
  return t;
}

constexpr double kLength = 1.234e-3;  // arbitrary chord, not a power of two

template <class T>
dbm::end_slopes<T> make_slopes(const shape& sh, double t) {
  return {static_cast<T>(t * sh.u[0]), static_cast<T>(t * sh.u[1]), static_cast<T>(t * sh.u[2]),
          static_cast<T>(t * sh.u[3])};
}

template <class T>
slopes_ld widen(const dbm::end_slopes<T>& s) {
  return {static_cast<ld>(s.a_y), static_cast<ld>(s.b_y), static_cast<ld>(s.a_z),
          static_cast<ld>(s.b_z)};
}

// ---- table --------------------------------------------------------------------

template <class T>
const char* scalar_name();
template <>
const char* scalar_name<float>() { return "float"; }
template <>
const char* scalar_name<double>() { return "double"; }

template <class Rule, class T>
void table_rows(const std::string& rule) {
  const auto all = shapes();
  const T L = static_cast<T>(kLength);
  for (double t : slope_grid()) {
    ld worst = -1;
    std::string worst_shape;
    for (const auto& sh : all) {
      const auto s = make_slopes<T>(sh, t);
      const ld ref = static_cast<ld>(L) * reference(widen(s));
      const ld got = static_cast<ld>(dbm::curvilinear_excess<Rule>(L, s));
      const ld rel = std::fabs(got - ref) / ref;
      if (rel > worst) {
        worst = rel;
        worst_shape = sh.name;
      }
    }
    std::printf("%s,%s,%.6g,%.6Le,%s\n", rule.c_str(), scalar_name<T>(), t, worst,
                worst_shape.c_str());
  }
}

template <class T, int... N>
void gauss_legendre_rows(std::integer_sequence<int, N...>) {
  (table_rows<dbm::curvilinear::gauss_legendre<N + 1>, T>("gauss_legendre_" +
                                                          std::to_string(N + 1)),
   ...);
}

template <class T>
void all_rows() {
  table_rows<dbm::curvilinear::second_order, T>("second_order");
  gauss_legendre_rows<T>(std::make_integer_sequence<int, 8>{});
#if defined(DBM_BENCH_HAVE_GSL)
  table_rows<dbm::curvilinear::gsl_adaptive, T>("gsl_adaptive");
#endif
}

// ---- checks of the reference --------------------------------------------------

bool report_check(const char* name, ld value, ld limit, const char* what) {
  const bool ok = value <= limit;
  std::fprintf(stderr, "check: %s max_rel_diff=%.3Le limit=%.0Le %s (%s)\n", name, value, limit,
               ok ? "ok" : "FAILED", what);
  return ok;
}

bool check_reference() {
  const auto all = shapes();
  const auto& q = reference_rule();
  ld conv = 0, ser = 0;
  int n_series = 0;
#if defined(DBM_BENCH_HAVE_GSL)
  ld gsl = 0;
#endif
  for (double t : slope_grid()) {
    for (const auto& sh : all) {
      const auto sd = make_slopes<double>(sh, t);
      const auto sf = make_slopes<float>(sh, t);
      for (const slopes_ld s : {widen(sd), widen(sf)}) {
        const ld ref = reference(s);
        conv = std::max(conv, std::fabs(composite(s, q, kPanels / 2) - ref) / ref);
        if (s2_bound(s) <= 1e-2L) {
          ser = std::max(ser, std::fabs(series(s) - ref) / ref);
          ++n_series;
        }
      }
#if defined(DBM_BENCH_HAVE_GSL)
      const ld ref = reference(widen(sd));
      const ld g =
          static_cast<ld>(dbm::curvilinear_excess<dbm::curvilinear::gsl_adaptive>(1.0, sd));
      gsl = std::max(gsl, std::fabs(g - ref) / ref);
#endif
    }
  }
  std::fprintf(stderr,
               "reference: long double (%d-bit mantissa, eps %.3Le) composite Gauss-Legendre, "
               "%d panels x %d points\n",
               LDBL_MANT_DIG, static_cast<ld>(LDBL_EPSILON), kPanels, kPoints);
  bool ok = true;
  // long double has 64 mantissa bits on x86-64 (eps 1.1e-19); elsewhere it may be double.
  const ld floor = std::max(static_cast<ld>(LDBL_EPSILON), 1e-19L);
  ok &= report_check("convergence", conv, 100 * floor, "half the panels");
  ok &= report_check("series", ser, 1000 * floor,
                     ("binomial series, " + std::to_string(n_series) + " cases with s^2 <= 1e-2")
                         .c_str());
#if defined(DBM_BENCH_HAVE_GSL)
  ok &= report_check("gsl_adaptive", gsl, 1e-13L, "qag GAUSS61, epsrel 1e-13, double inputs");
#else
  std::fprintf(stderr, "check: gsl_adaptive skipped (built without dbm::gsl)\n");
#endif
  if (LDBL_MANT_DIG <= DBL_MANT_DIG)
    std::fprintf(stderr,
                 "warning: long double is no wider than double here; double errors below "
                 "~1e-15 are not resolved\n");
  return ok;
}

}  // namespace

int main() {
  const bool ok = check_reference();
  std::printf("rule,scalar,slope,max_rel_error,worst_shape\n");
  all_rows<float>();
  all_rows<double>();
  return ok ? 0 : 1;
}
