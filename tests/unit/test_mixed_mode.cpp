// Mixed-mode projection (docs/model.md section 5): against the quadratic initiation criterion
// (eq 2) and the printed beta form, exact pure-mode limits, homogeneity for tiny
// and huge magnitudes, and the energy bounds of paper 2.6.
#include <dbm/mixed_mode.hpp>

#include "support.hpp"

#include <random>

namespace {

template <class T>
struct law {
  T K_I = T(5.2e13), K_II = T(2.1e13), de_I = T(2.9e-7), de_II = T(8 * 2.9e-7), G_I = T(17),
    G_II = T(8 * 17);
  dbm::mixed_mode_state<T> at(T a, T b) const {
    return dbm::mixed_mode(a, b, K_I, K_II, de_I, de_II, G_I, G_II);
  }
};

}  // namespace

TEST_CASE_TEMPLATE("initiation delta~ = delta~_e is the quadratic criterion of eq 2", T, float,
                   double) {
  const law<T> p;
  const T eps = std::numeric_limits<T>::epsilon();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0.0, 1.5707963267948966);
  for (int i = 0; i < 1000; ++i) {
    const double th = angle(rng);
    const T a0 = T(std::cos(th) * 1e-6), b0 = T(std::sin(th) * 1e-6);
    const auto m = p.at(a0, b0);
    // Scale (a, b) onto the elastic limit along the same direction.
    const long double s = static_cast<long double>(m.elastic_limit) / m.opening;
    const long double a = a0 * s, b = b0 * s;
    const long double crit = (a / p.de_I) * (a / p.de_I) + (b / p.de_II) * (b / p.de_II);
    DBM_CHECK_CLOSE(crit, 1.0L, 16 * eps, 0);
  }
}

TEST_CASE_TEMPLATE("agrees with the beta form of eq 11 (with delta~ as the norm)", T, float,
                   double) {
  const law<T> p;
  const T eps = std::numeric_limits<T>::epsilon();
  for (long double beta : {1e-3L, 0.1L, 0.5L, 1.0L, 2.0L, 7.0L, 30.0L, 1e3L}) {
    const long double a = 3e-7L, b = beta * a;
    const auto m = p.at(T(a), T(b));
    const long double dI = p.de_I, dII = p.de_II, KI = p.K_I, KII = p.K_II;
    const long double K = std::sqrt((KI * KI + beta * beta * KII * KII) / (1 + beta * beta));
    const long double de =
        dI * dII * std::sqrt((1 + beta * beta) / (dII * dII + beta * beta * dI * dI));
    const long double wI = dII * dII / (dII * dII + beta * beta * dI * dI);
    const long double wII = beta * beta * dI * dI / (dII * dII + beta * beta * dI * dI);
    CAPTURE(beta);
    DBM_CHECK_CLOSE(m.opening, std::sqrt(a * a + b * b), 8 * eps, 0);
    DBM_CHECK_CLOSE(m.stiffness, K, 16 * eps, 0);
    DBM_CHECK_CLOSE(m.elastic_limit, de, 16 * eps, 0);
    DBM_CHECK_CLOSE(m.fracture_energy_I, wI * p.G_I, 16 * eps, 0);
    DBM_CHECK_CLOSE(m.fracture_energy_II, wII * p.G_II, 16 * eps, 0);
    DBM_CHECK_CLOSE(m.fracture_energy, wI * p.G_I + wII * p.G_II, 16 * eps, 0);
  }
}

TEST_CASE_TEMPLATE("pure-mode limits are exact, and within 1 ulp as beta -> 0 or infinity", T,
                   float, double) {
  const law<T> p;
  // beta = 0 and beta = infinity: exactly the pure values.
  const auto I = p.at(T(1e-6), T(0));
  CHECK(I.stiffness == p.K_I);
  CHECK(I.elastic_limit == p.de_I);
  CHECK(I.fracture_energy == p.G_I);
  CHECK(I.fracture_energy_II == T(0));
  CHECK(I.opening == T(1e-6));
  const auto II = p.at(T(0), T(1e-6));
  CHECK(II.stiffness == p.K_II);
  CHECK(II.elastic_limit == p.de_II);
  CHECK(II.fracture_energy == p.G_II);
  CHECK(II.fracture_energy_I == T(0));
  // a = b = 0: the pure mode I* law, zero opening.
  const auto z = p.at(T(0), T(0));
  CHECK(z.opening == T(0));
  CHECK(z.stiffness == p.K_I);
  CHECK(z.elastic_limit == p.de_I);
  CHECK(z.fracture_energy == p.G_I);
  // beta -> 0 and beta -> infinity: the departures from the pure values are
  // O(t^2) relative in t = min(a, b) / max(a, b), with factors (de_dominant /
  // de_other)^2 and (K_other / K_dominant)^2.  Once that product is below eps / 16
  // the result is within 1 ulp of the pure value.
  const double eps = std::numeric_limits<T>::epsilon();
  const double fI = std::max({1.0, double(p.de_I / p.de_II), double(p.K_II / p.K_I)});
  const double fII = std::max({1.0, double(p.de_II / p.de_I), double(p.K_I / p.K_II)});
  const T t_I = T(std::sqrt(eps) / 4 / fI), t_II = T(std::sqrt(eps) / 4 / fII);
  const auto nI = p.at(T(1e-6), T(1e-6) * t_I);    // beta = t_I
  const auto nII = p.at(T(1e-6) * t_II, T(1e-6));  // beta = 1 / t_II
  CHECK(dbm_test::ulp_distance(nI.stiffness, p.K_I) <= 1);
  CHECK(dbm_test::ulp_distance(nI.elastic_limit, p.de_I) <= 1);
  CHECK(dbm_test::ulp_distance(nI.fracture_energy, p.G_I) <= 1);
  CHECK(dbm_test::ulp_distance(nII.stiffness, p.K_II) <= 1);
  CHECK(dbm_test::ulp_distance(nII.elastic_limit, p.de_II) <= 1);
  CHECK(dbm_test::ulp_distance(nII.fracture_energy, p.G_II) <= 1);
}

TEST_CASE_TEMPLATE("tiny and huge magnitudes: finite, homogeneous of degree 0", T, float,
                   double) {
  const law<T> p;
  const T eps = std::numeric_limits<T>::epsilon();
  const T ref_a = T(1e-6), ref_b = T(2.5e-6);
  const auto ref = p.at(ref_a, ref_b);
  // Scales whose squares would under/overflow in T (1e-30^2 underflows float).
  for (double s : {1e-30, 1e-20, 1e-8, 1.0, 1e8, 1e20, 1e30}) {
    const T a = T(ref_a * T(s)), b = T(ref_b * T(s));
    const auto m = p.at(a, b);
    CAPTURE(s);
    CHECK(dbm_test::all_finite({m.opening, m.stiffness, m.elastic_limit, m.fracture_energy}));
    DBM_CHECK_CLOSE(m.stiffness, ref.stiffness, 8 * eps, 0);
    DBM_CHECK_CLOSE(m.elastic_limit, ref.elastic_limit, 8 * eps, 0);
    DBM_CHECK_CLOSE(m.fracture_energy, ref.fracture_energy, 8 * eps, 0);
    DBM_CHECK_CLOSE(m.opening, std::hypot(static_cast<long double>(a), static_cast<long double>(b)),
                    8 * eps, 0);
  }
  // beta far beyond any representable square.
  const auto m = p.at(T(1e-30), T(1e30));
  CHECK(m.fracture_energy == p.G_II);
  CHECK(m.stiffness == p.K_II);
}

TEST_CASE_TEMPLATE("far apart K_I and K_II: K~ finite and between them", T, float, double) {
  // The stiffness is scaled by its larger term: no K^2 and no K_II / K_I,
  // which overflow (and, times t = 0, give NaN) when the two are far apart.
  const T eps = std::numeric_limits<T>::epsilon();
  const T big = std::numeric_limits<T>::max() / 2, small = std::numeric_limits<T>::min();
  const T de_I = T(1e-6), de_II = T(8e-6), G_I = T(50), G_II = T(400);
  for (T K_I : {small, T(1), big})
    for (T K_II : {small, T(1), big})
      for (T a : {T(0), T(1e-30), T(1e-6), T(1)})
        for (T b : {T(0), T(1e-30), T(1e-6), T(1)}) {
          const auto m = dbm::mixed_mode(a, b, K_I, K_II, de_I, de_II, G_I, G_II);
          CAPTURE(K_I);
          CAPTURE(K_II);
          CAPTURE(a);
          CAPTURE(b);
          CHECK(std::isfinite(m.stiffness));
          CHECK(m.stiffness >= std::min(K_I, K_II) * (1 - 4 * eps));
          CHECK(m.stiffness <= std::max(K_I, K_II) * (1 + 4 * eps));
          if (b == T(0)) CHECK(m.stiffness == K_I);
          if (a == T(0) && b > T(0)) CHECK(m.stiffness == K_II);
        }
}

TEST_CASE_TEMPLATE("G~_f is monotone in beta and bounded by the pure energies (paper 2.6)", T,
                   float, double) {
  const law<T> p;
  T previous = T(0);
  for (int i = -40; i <= 40; ++i) {
    const T beta = T(std::pow(10.0, i / 8.0));
    const auto m = p.at(T(1e-6), T(1e-6) * beta);
    CAPTURE(beta);
    CHECK(m.fracture_energy >= p.G_I);
    CHECK(m.fracture_energy <= p.G_II);
    CHECK(m.fracture_energy_I <= p.G_I);
    CHECK(m.fracture_energy_II <= p.G_II);
    CHECK(m.fracture_energy_I >= T(0));
    CHECK(m.fracture_energy_II >= T(0));
    CHECK(m.fracture_energy >= previous);
    previous = m.fracture_energy;
  }
}

TEST_CASE_TEMPLATE("energy-weighted K~: K~ delta~^2 = K_I a^2 + K_II b^2, exact pure modes", T, float, double) {
  const T eps = std::numeric_limits<T>::epsilon();
  const T K_I = T(5.3e13), K_II = T(1.7e13), de_I = T(2.9e-7), de_II = T(8 * 2.9e-7), G_I = T(60), G_II = T(480);
  auto m = dbm::mixed_mode<true>(T(1e-6), T(0), K_I, K_II, de_I, de_II, G_I, G_II);
  CHECK(m.stiffness == K_I);
  m = dbm::mixed_mode<true>(T(0), T(1e-6), K_I, K_II, de_I, de_II, G_I, G_II);
  CHECK(m.stiffness == K_II);
  m = dbm::mixed_mode<true>(T(0), T(0), K_I, K_II, de_I, de_II, G_I, G_II);
  CHECK(m.stiffness == K_I);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  for (double scale : {1e-30, 1e-8, 1.0, 1e30}) {
    for (int k = 0; k < 100; ++k) {
      const T a = T(scale * u(rng)), b = T(scale * u(rng) * (k % 7 == 0 ? 1e-6 : 1));
      const auto e = dbm::mixed_mode<true>(a, b, K_I, K_II, de_I, de_II, G_I, G_II);
      const auto p = dbm::mixed_mode(a, b, K_I, K_II, de_I, de_II, G_I, G_II);
      // Same opening, limit and energies as the published projection; only K~ differs.
      CHECK(e.opening == p.opening);
      CHECK(e.elastic_limit == p.elastic_limit);
      CHECK(e.fracture_energy == p.fracture_energy);
      // The energy mean, never above the quadratic mean (so the set-up's
      // snap-back bound holds for the variant too).
      const long double la = a, lb = b;
      const long double want = (K_I * la * la + K_II * lb * lb) / (la * la + lb * lb);
      DBM_CHECK_CLOSE(e.stiffness, want, 8 * eps, 0);
      CHECK(e.stiffness <= p.stiffness * (1 + 4 * eps));
    }
  }
}
