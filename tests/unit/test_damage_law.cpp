// Damage law (docs/model.md section 6): energy identity, invariants over random histories in
// three regimes, irreversibility, cut-off, snap-back bound, and the tangent
// through an autodiff scalar.
#include <dbm/curvilinear.hpp>
#include <dbm/damage_law.hpp>

#include "support.hpp"

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <random>
#include <vector>

namespace {

// A concrete-like beam (paper 3.2 values, SI).
template <class T>
dbm::pseudo_mode_constants<T> concrete_beam(double G = 50, double eps = 8e-5, double alpha = 8) {
  const dbm::beam_section<T> s{T(3.6e-3), T(1.08e-3), T(189.5e9), T(0.3), T(9.5e-6)};
  return dbm::make_pseudo_mode_constants(s, dbm::make_damage_parameters(T(G), T(eps), T(alpha)));
}

// The law along the fixed direction (cos th, sin th) at opening delta~.
template <class T>
dbm::mixed_mode_state<T> along(const dbm::pseudo_mode_constants<T>& c, T K_II, double th,
                               T opening) {
  return dbm::mixed_mode(T(opening * T(std::cos(th))), T(opening * T(std::sin(th))), c.K_I, K_II,
                         c.delta_e_I, c.delta_e_II, c.G_f_I, c.G_f_II);
}

}  // namespace

TEST_CASE("energy identity K~ de~^2 / 2 + int (1 - D) K~ d d delta = G~_f to 1e-10 (double)") {
  const auto c = concrete_beam<double>();
  // Five mixities from pure I* to pure II*, and two K_II.
  for (double K_II : {c.K_bending, c.K_torsion}) {
    for (double th : {0.0, 0.2, 0.7854, 1.3, 1.5707963267948966}) {
      const auto m0 = along(c, K_II, th, 1.0);
      const double de = m0.elastic_limit, K = m0.stiffness, lambda = dbm::softening_length(m0);
      // Softening branch by composite 8-point Gauss-Legendre on [de, de + 60 lambda]
      // (the neglected tail is exp(-60) relative), 400 panels.
      using table = dbm::detail::gauss_legendre_table<8>;
      long double integral = 0;
      const int panels = 400;
      const double h = 60 * lambda / panels;
      for (int p = 0; p < panels; ++p)
        for (int k = 0; k < 8; ++k) {
          const double d = de + h * (p + table::x[k]);
          const double omd = dbm::undamaged_fraction(along(c, K_II, th, d));
          integral += h * table::w[k] * omd * K * d;
        }
      const long double total = 0.5L * K * de * de + integral;
      CAPTURE(th);
      DBM_CHECK_CLOSE(total, m0.fracture_energy, 1e-10, 0);
    }
  }
}

TEST_CASE_TEMPLATE("invariants over random histories in three regimes", T, float, double) {
  // D in [0, 1], never decreasing along histories that go up and down, 1 - D never
  // negative, everything finite; regimes: openings exactly zero, of order 1e-8 of
  // the elastic limit, and random up to twice the ultimate opening.
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (auto reg : {dbm_test::regime::zero, dbm_test::regime::tiny, dbm_test::regime::random}) {
    int admissible = 0;
    for (int beam = 0; beam < 300; ++beam) {
      const double G = 20 + 100 * u01(rng), eps = 2e-5 + 2e-4 * u01(rng), alpha = 1 + 9 * u01(rng);
      dbm::pseudo_mode_constants<T> c;
      try {
        c = concrete_beam<T>(G, eps, alpha);
      } catch (const dbm::parameter_error&) {
        continue;  // snap-back parameters are rejected at set-up: tested elsewhere
      }
      ++admissible;
      dbm::damage_state<T> st;
      T last_D = T(0);
      for (int step = 0; step < 300; ++step) {
        const T K_II = T(c.K_torsion + (c.K_bending - c.K_torsion) * T(u01(rng)));
        const double scale = reg == dbm_test::regime::zero  ? 0.0
                             : reg == dbm_test::regime::tiny ? 1e-8
                                                             : 2.0 * (1 + 8 * alpha);
        const T a = T(scale * u01(rng)) * c.delta_e_I;
        const T b = T(scale * u01(rng)) * c.delta_e_I;
        const auto m = dbm::mixed_mode(a, b, c.K_I, K_II, c.delta_e_I, c.delta_e_II, c.G_f_I,
                                       c.G_f_II);
        REQUIRE(dbm::softening_length(m) > T(0));
        st = dbm::update_damage(st, m);
        const T D = st.damage();
        CAPTURE(dbm_test::name(reg));
        REQUIRE(std::isfinite(st.one_minus_D));
        REQUIRE(st.one_minus_D >= T(0));
        REQUIRE(st.one_minus_D <= T(1));
        REQUIRE(D >= last_D);
        if (reg != dbm_test::regime::random) REQUIRE(D == T(0));
        last_D = D;
      }
    }
    CHECK(admissible >= 50);
  }
}

TEST_CASE_TEMPLATE("initiation, irreversibility and cut-off", T, float, double) {
  const auto c = concrete_beam<T>();
  const double th = 0.4;
  const T K_II = c.K_bending;
  const auto at = [&](T d) { return along(c, K_II, th, d); };
  const T de = at(T(1)).elastic_limit;
  const T du = dbm::ultimate_opening(at(T(1)));
  dbm::damage_state<T> s;
  s = dbm::update_damage(s, at(de));  // exactly at the limit: still undamaged
  CHECK(s.one_minus_D == T(1));
  s = dbm::update_damage(s, at(T(0.5) * (de + du)));
  const T omd_mid = s.one_minus_D;
  CHECK(omd_mid < T(1));
  CHECK(omd_mid > T(0));
  s = dbm::update_damage(s, at(T(0.1) * de));  // unloading keeps the damage
  CHECK(s.one_minus_D == omd_mid);
  CHECK_FALSE(s.broken);
  s = dbm::update_damage(s, at(du * T(0.999)));
  CHECK_FALSE(s.broken);
  // Just before the cut-off the beam carries about 1% of the peak stress (eq 4).
  const T stress_ratio = s.one_minus_D * du * T(0.999) / de;
  DBM_CHECK_CLOSE(stress_ratio, 0.01, 0.01, 0);
  s = dbm::update_damage(s, at(du * T(1.001)));
  CHECK(s.broken);
  CHECK(s.one_minus_D == T(0));
  s = dbm::update_damage(s, at(T(0)));
  CHECK(s.broken);
  CHECK(s.damage() == T(1));
}

TEST_CASE_TEMPLATE("corrective factor F_D: D = F_D D_law, rupture only with F_D = 1", T, float, double) {
  const auto c = concrete_beam<T>();
  const T K_II = c.K_bending;
  const auto at = [&](T d) { return along(c, K_II, 0.4, d); };
  const T de = at(T(1)).elastic_limit;
  const T du = dbm::ultimate_opening(at(T(1)));
  const T path[] = {T(0.5) * de, T(1.5) * de, T(0.5) * (de + du), T(0.2) * de, T(0.9) * du,
                    T(1.01) * du, T(3) * du, T(0)};
  dbm::damage_state<T> plain, one, half, zero;
  for (T d : path) {
    const auto m = at(d);
    plain = dbm::update_damage(plain, m);
    one = dbm::update_damage(one, m, T(1));
    half = dbm::update_damage(half, m, T(0.5));
    zero = dbm::update_damage(zero, m, T(0));
    // F = 1 is the plain law, bit for bit.
    CHECK(one.one_minus_D == plain.one_minus_D);
    CHECK(one.broken == plain.broken);
    // F = 0: elastic for ever.
    CHECK(zero.one_minus_D == T(1));
    CHECK_FALSE(zero.broken);
    // F = 1/2: half the plain damage (up to rounding), never broken.
    CHECK_FALSE(half.broken);
    DBM_CHECK_CLOSE(half.damage(), T(0.5) * plain.damage(), 4 * std::numeric_limits<T>::epsilon(),
                    4 * std::numeric_limits<T>::epsilon());
  }
  CHECK(plain.broken);
  CHECK(half.one_minus_D == T(0.5));  // the law's D reached 1 at the cut-off
}

TEST_CASE("snap-back: rejected with the smallest admissible energy, and the bound is tight") {
  const dbm::beam_section<double> s{3.6e-3, 1.08e-3, 189.5e9, 0.3, 9.5e-6};
  double bound = 0;
  try {
    dbm::make_pseudo_mode_constants(s, dbm::make_damage_parameters(1e-3, 8e-5, 8.0));
    FAIL("a snap-back law was accepted");
  } catch (const dbm::parameter_error& e) {
    const std::string what = e.what();
    CAPTURE(what);
    CHECK(e.name() == "G_f_I");
    CHECK(what.find("G_f_I") != std::string::npos);
    CHECK(what.find("snap back") != std::string::npos);
    bound = std::stod(e.admissible().substr(2));
  }
  REQUIRE(bound > 0);
  // Just above the bound: accepted, and lambda > 0 in every direction and K_II.
  const auto c =
      dbm::make_pseudo_mode_constants(s, dbm::make_damage_parameters(bound * 1.001, 8e-5, 8.0));
  double min_lambda = 1e300;
  for (double K : {c.K_shear, c.K_bending, c.K_torsion})
    for (int i = 0; i <= 2000; ++i)
      min_lambda =
          std::min(min_lambda, dbm::softening_length(along(c, K, 1.5707963267948966 * i / 2000, 1.0)));
  CHECK(min_lambda > 0);
  CHECK_THROWS_AS(
      dbm::make_pseudo_mode_constants(s, dbm::make_damage_parameters(bound * 0.999, 8e-5, 8.0)),
      dbm::parameter_error);
  // Just below the bound, some direction really snaps back with the stiffest K_II:
  // the bound is the true one, not only a safe one.
  dbm::pseudo_mode_constants<double> weak = c;
  weak.G_f_I *= 0.998 / 1.001;
  weak.G_f_II *= 0.998 / 1.001;
  const double K_max = std::max({c.K_shear, c.K_bending, c.K_torsion});
  double worst = 1e300;
  for (int i = 0; i <= 20000; ++i)
    worst = std::min(worst,
                     dbm::softening_length(along(weak, K_max, 1.5707963267948966 * i / 20000, 1.0)));
  CHECK(worst < 0);
}

TEST_CASE("tangent of 1 - D through Eigen's AutoDiffScalar matches finite differences") {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  const auto c = concrete_beam<double>();
  const dbm::beam_section<AD> s{AD(3.6e-3), AD(1.08e-3), AD(189.5e9), AD(0.3), AD(9.5e-6)};
  const auto cad =
      dbm::make_pseudo_mode_constants(s, dbm::make_damage_parameters(AD(50.0), AD(8e-5), AD(8.0)));
  const double th = 0.3;
  const double d = 2.5 * along(c, c.K_bending, th, 1.0).elastic_limit;
  AD x(d, 1, 0);  // d(opening)
  const AD a = x * std::cos(th), b = x * std::sin(th);
  const auto m = dbm::mixed_mode(a, b, cad.K_I, cad.K_bending, cad.delta_e_I, cad.delta_e_II,
                                 cad.G_f_I, cad.G_f_II);
  const AD omd = dbm::undamaged_fraction(m);
  const double h = d * 1e-6;
  const double fd = (dbm::undamaged_fraction(along(c, c.K_bending, th, d + h)) -
                     dbm::undamaged_fraction(along(c, c.K_bending, th, d - h))) /
                    (2 * h);
  DBM_CHECK_CLOSE(omd.value(), dbm::undamaged_fraction(along(c, c.K_bending, th, d)), 1e-14, 0);
  DBM_CHECK_CLOSE(omd.derivatives()(0), fd, 1e-7, 0);
  // The update (with history) is differentiable too.
  const auto st = dbm::update_damage(dbm::damage_state<AD>{}, m);
  DBM_CHECK_CLOSE(st.one_minus_D.derivatives()(0), fd, 1e-7, 0);
}
