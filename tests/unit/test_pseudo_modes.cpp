// Pseudo modes (docs/model.md section 4): constants of eq 5-9, the Macaulay bracket, the weights
// of eq 10 and their guards, unit invariance of the whole chain, and bad input.
#include <dbm/closure.hpp>
#include <dbm/damage_law.hpp>
#include <dbm/mixed_mode.hpp>
#include <dbm/pseudo_modes.hpp>

#include "support.hpp"

#include <algorithm>
#include <limits>
#include <random>

namespace {

template <class T>
dbm::beam_section<T> section() {
  return {T(3.6e-3), T(1.08e-3), T(189.5e9), T(0.3), T(9.5e-6)};
}
template <class T>
dbm::damage_parameters<T> params() {
  return dbm::make_damage_parameters(T(50), T(8e-5), T(8));
}

}  // namespace

TEST_CASE_TEMPLATE("constants of eq 5-9", T, float, double) {
  const auto s = section<T>();
  const auto c = dbm::make_pseudo_mode_constants(s, params<T>());
  const long double L0 = s.L0, r = s.radius, E0 = s.E0, nu = s.nu, Av = s.A_voronoi;
  const long double pi = 3.14159265358979323846264338327950288L;
  const long double A = pi * r * r, I = pi * r * r * r * r / 4;
  const T eps = std::numeric_limits<T>::epsilon();
  DBM_CHECK_CLOSE(c.K_I, E0 / L0, 4 * eps, 0);
  DBM_CHECK_CLOSE(c.K_bending, E0 / L0, 4 * eps, 0);
  DBM_CHECK_CLOSE(c.K_torsion, E0 / ((1 + nu) * L0), 4 * eps, 0);
  DBM_CHECK_CLOSE(c.K_shear, 12 * E0 * I / (A * L0 * L0 * L0), 16 * eps, 0);
  DBM_CHECK_CLOSE(c.delta_e_I, 8e-5L * L0, 4 * eps, 0);
  DBM_CHECK_CLOSE(c.delta_e_II, 8 * 8e-5L * L0, 4 * eps, 0);
  DBM_CHECK_CLOSE(c.G_f_I, A / Av * 50, 16 * eps, 0);
  DBM_CHECK_CLOSE(c.G_f_II, 8 * A / Av * 50, 16 * eps, 0);
  const auto printed =
      dbm::make_pseudo_mode_constants(s, params<T>(), dbm::shear_stiffness_form::printed);
  DBM_CHECK_CLOSE(printed.K_shear, E0 * I / (L0 * L0 * r), 16 * eps, 0);
}

TEST_CASE_TEMPLATE("mode I* opening is the Macaulay bracket of the elongation", T, float, double) {
  const auto c = dbm::make_pseudo_mode_constants(section<T>(), params<T>());
  const auto o = dbm::pseudo_modes(c, T(-1e-6), T(0), T(0), T(0), T(0));
  CHECK(o.opening_I == T(0));
  // A compressed beam accumulates no damage whatever the compression.
  dbm::damage_state<T> st;
  for (int i = 1; i <= 100; ++i) {
    const auto oi = dbm::pseudo_modes(c, T(-1e-5) * T(i), T(0), T(0), T(0), T(0));
    st = dbm::update_damage(st, dbm::mixed_mode(c, oi));
  }
  CHECK(st.one_minus_D == T(1));
  CHECK(dbm::pseudo_modes(c, T(2e-7), T(0), T(0), T(0), T(0)).opening_I == T(2e-7));
}

TEST_CASE_TEMPLATE("K_II weights of eq 10 and their guards", T, float, double) {
  const auto c = dbm::make_pseudo_mode_constants(section<T>(), params<T>());
  const T eps = std::numeric_limits<T>::epsilon();
  // Pure torsion: K_torsion; the torsion opening is r |theta|.
  const auto t = dbm::pseudo_modes(c, T(0), T(0), T(-2e-3), T(0), T(0));
  DBM_CHECK_CLOSE(t.delta_t, c.radius * T(2e-3), 2 * eps, 0);
  DBM_CHECK_CLOSE(t.K_II, c.K_torsion, 2 * eps, 0);
  // Pure bending without shear force (C shape): K_bending.
  CHECK(dbm::pseudo_modes(c, T(0), T(1e-9), T(0), T(0), T(5)).K_II == c.K_bending);
  // Shear force only: K_shear.
  DBM_CHECK_CLOSE(dbm::pseudo_modes(c, T(0), T(1e-9), T(0), T(5), T(0)).K_II, c.K_shear, 2 * eps, 0);
  // No force at all: delta_sb's share split evenly.
  DBM_CHECK_CLOSE(dbm::pseudo_modes(c, T(0), T(1e-9), T(0), T(0), T(0)).K_II,
                  (c.K_shear + c.K_bending) / 2, 2 * eps, 0);
  // No mode II* opening: K_bending (weight zero anyway).
  CHECK(dbm::pseudo_modes(c, T(1e-7), T(0), T(0), T(3), T(4)).K_II == c.K_bending);
  // Mixed: the weighted mean of eq 10 written out.
  const T dsb = T(3e-9), th = T(1e-6), Fs = T(2), Tb = T(3);
  const auto m = dbm::pseudo_modes(c, T(0), dsb, th, Fs, Tb);
  const long double dII = dsb + c.radius * th;
  const long double f_s = Fs / (Fs + Tb) * dsb / dII, f_b = Tb / (Fs + Tb) * dsb / dII,
                    f_t = c.radius * th / dII;
  DBM_CHECK_CLOSE(f_s + f_b + f_t, 1.0L, 8 * eps, 0);
  DBM_CHECK_CLOSE(m.K_II, f_s * c.K_shear + f_b * c.K_bending + f_t * c.K_torsion, 8 * eps, 0);
  // Random inputs: K_II stays within the three stiffnesses (convex combination).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const T lo = std::min({c.K_shear, c.K_bending, c.K_torsion});
  const T hi = std::max({c.K_shear, c.K_bending, c.K_torsion});
  for (int i = 0; i < 1000; ++i) {
    const auto o = dbm::pseudo_modes(c, T(u(rng) - 0.5), T(1e-8 * u(rng)), T(1e-5 * (u(rng) - 0.5)),
                                     T(u(rng)), T(u(rng)));
    CHECK(o.K_II >= lo * (1 - 4 * eps));
    CHECK(o.K_II <= hi * (1 + 4 * eps));
  }
}

TEST_CASE_TEMPLATE("K_II at the limits: huge, subnormal and zero forces and openings", T, float,
                   double) {
  // Eq 10 is evaluated on weight fractions: no force or opening multiplies a
  // stiffness, so the limits keep K_II finite and within the three stiffnesses.
  const auto c = dbm::make_pseudo_mode_constants(section<T>(), params<T>());
  const T eps = std::numeric_limits<T>::epsilon();
  const T lo = std::min({c.K_shear, c.K_bending, c.K_torsion});
  const T hi = std::max({c.K_shear, c.K_bending, c.K_torsion});
  const T big = std::numeric_limits<T>::max() / 4, sub = std::numeric_limits<T>::denorm_min();
  const T tiny = std::numeric_limits<T>::min();
  for (T dsb : {T(0), sub, tiny, T(1e-8), T(1), big})
    for (T th : {T(0), sub, T(1e-8), T(1)})
      for (T Fs : {T(0), sub, tiny, T(1), big})
        for (T Fb : {T(0), sub, T(1), big}) {
          const auto o = dbm::pseudo_modes(c, T(0), dsb, th, Fs, Fb);
          CAPTURE(dsb);
          CAPTURE(th);
          CAPTURE(Fs);
          CAPTURE(Fb);
          CHECK(std::isfinite(o.K_II));
          CHECK(o.K_II >= lo * (1 - 4 * eps));
          CHECK(o.K_II <= hi * (1 + 4 * eps));
        }
  // A pure mechanism gives its stiffness exactly, whatever the magnitudes.
  CHECK(dbm::pseudo_modes(c, T(0), big, T(0), big, T(0)).K_II == c.K_shear);
  CHECK(dbm::pseudo_modes(c, T(0), sub, T(0), T(0), sub).K_II == c.K_bending);
  CHECK(dbm::pseudo_modes(c, T(0), T(0), T(1), big, big).K_II == c.K_torsion);
}

TEST_CASE_TEMPLATE("unit invariance: SI and mm-tonne-s give the same damage and energies", T,
                   float, double) {
  // mm-tonne-s: lengths x1e3, stresses (Pa -> MPa) x1e-6, energies per area
  // (J/m^2 = N/m -> N/mm) x1e-3.
  const auto si = section<T>();
  const dbm::beam_section<T> mm{si.L0 * T(1e3), si.radius * T(1e3), si.E0 * T(1e-6), si.nu,
                                si.A_voronoi * T(1e6)};
  const auto c_si = dbm::make_pseudo_mode_constants(si, params<T>());
  const auto c_mm = dbm::make_pseudo_mode_constants(
      mm, dbm::make_damage_parameters(T(50e-3), T(8e-5), T(8)));
  const auto printed_si =
      dbm::make_pseudo_mode_constants(si, params<T>(), dbm::shear_stiffness_form::printed);
  const auto printed_mm = dbm::make_pseudo_mode_constants(
      mm, dbm::make_damage_parameters(T(50e-3), T(8e-5), T(8)), dbm::shear_stiffness_form::printed);
  const T eps = std::numeric_limits<T>::epsilon();
  dbm::damage_state<T> d_si, d_mm;
  for (int i = 0; i <= 400; ++i) {
    // A loading path in SI metres, mixing tension, bending with shear, torsion.
    const T s = T(i) / T(400);
    const T elong = T(3e-6) * s, dsb = T(2e-7) * s * s, theta = T(4e-4) * s;
    const T Fs = T(0.7) + s, Tb = T(1.3);  // forces in N in both systems
    const auto o_si = dbm::pseudo_modes(c_si, elong, dsb, theta, Fs, Tb);
    const auto o_mm =
        dbm::pseudo_modes(c_mm, T(elong * T(1e3)), T(dsb * T(1e3)), theta, Fs, Tb);
    const auto m_si = dbm::mixed_mode(c_si, o_si);
    const auto m_mm = dbm::mixed_mode(c_mm, o_mm);
    d_si = dbm::update_damage(d_si, m_si);
    d_mm = dbm::update_damage(d_mm, m_mm);
    CAPTURE(i);
    DBM_CHECK_CLOSE(d_mm.one_minus_D, d_si.one_minus_D, 64 * eps, 64 * eps);
    CHECK(d_mm.broken == d_si.broken);
    // Dimensionless energies: G~_f / (K~ de~^2) and opening / de~.
    const long double g_si = m_si.fracture_energy / (m_si.stiffness * m_si.elastic_limit *
                                                     m_si.elastic_limit);
    const long double g_mm = m_mm.fracture_energy / (m_mm.stiffness * m_mm.elastic_limit *
                                                     m_mm.elastic_limit);
    DBM_CHECK_CLOSE(g_mm, g_si, 32 * eps, 0);
    DBM_CHECK_CLOSE(m_mm.opening / m_mm.elastic_limit, m_si.opening / m_si.elastic_limit, 32 * eps,
                    0);
  }
  CHECK(d_si.damage() > T(0.1));  // the path does damage the beam
  // The printed K_shear (Pa*m) is not invariant: its dimensionless ratio to K_I moves by 1e6.
  const double ratio_si = double(printed_si.K_shear / printed_si.K_I);
  const double ratio_mm = double(printed_mm.K_shear / printed_mm.K_I);
  CHECK(ratio_mm / ratio_si == doctest::Approx(1e6).epsilon(1e-4));
}

TEST_CASE("bad input is rejected with the parameter, its value and the range") {
  const auto s = section<double>();
  const auto p = params<double>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto expect = [](auto&& make, const char* name, const char* range_part) {
    try {
      make();
      FAIL("accepted bad ", name);
    } catch (const dbm::parameter_error& e) {
      const std::string what = e.what();
      CAPTURE(what);
      CHECK(e.name() == name);
      CHECK(what.find(std::string("'") + name + "'") != std::string::npos);
      CHECK(what.find(range_part) != std::string::npos);
    }
  };
  for (double bad : {0.0, -1.0, nan, inf}) {
    CAPTURE(bad);
    auto with = [&](auto field) {
      auto b = s;
      b.*field = bad;
      return [b, p] { return dbm::make_pseudo_mode_constants(b, p); };
    };
    expect(with(&dbm::beam_section<double>::L0), "L0", "> 0");
    expect(with(&dbm::beam_section<double>::radius), "radius", "> 0");
    expect(with(&dbm::beam_section<double>::E0), "E0", "> 0");
    expect(with(&dbm::beam_section<double>::A_voronoi), "A_voronoi", "> 0");
    expect([&] { return dbm::make_damage_parameters(bad, 8e-5, 8.0); }, "G_f_I", "> 0");
    expect([&] { return dbm::make_damage_parameters(50.0, bad, 8.0); }, "eps_e_I", "> 0");
    expect([&] { return dbm::make_damage_parameters(50.0, 8e-5, bad); }, "alpha", "> 0");
  }
  for (double bad_nu : {-1.0, 0.5, 0.7, -3.0, nan}) {
    auto b = s;
    b.nu = bad_nu;
    expect([&] { return dbm::make_pseudo_mode_constants(b, p); }, "nu", "(-1, 0.5)");
  }
  // A bad value reported as given.
  try {
    dbm::make_damage_parameters(50.0, 8e-5, -2.5);
  } catch (const dbm::parameter_error& e) {
    CHECK(std::string(e.what()).find("-2.5") != std::string::npos);
    CHECK(e.value() == -2.5);
  }
}

TEST_CASE_TEMPLATE("closure of eq 13-14: only in compression, normal force over A_voronoi", T,
                   float, double) {
  const auto s = section<T>();
  const T eps = std::numeric_limits<T>::epsilon();
  dbm::damage_state<T> d;
  d.one_minus_D = T(0.25);
  const T L_c = s.L0 * T(0.999), L_t = s.L0 * T(1.001);
  const auto cc = dbm::closure(d, s.E0, s.A_voronoi, s.L0, L_c);
  DBM_CHECK_CLOSE(cc.normal_force, T(0.75) * s.E0 * s.A_voronoi * (L_c - s.L0) / s.L0, 8 * eps, 0);
  CHECK(cc.normal_force < T(0));
  CHECK(cc.transverse_factor == T(0.75));
  // Damaged normal force plus closure: (1 - D) E0 A + D E0 A_voronoi, over the strain.
  const auto ct = dbm::closure(d, s.E0, s.A_voronoi, s.L0, L_t);
  CHECK(ct.normal_force == T(0));
  CHECK(ct.transverse_factor == T(0));
  // Undamaged beam: nothing to close.
  const auto c0 = dbm::closure(dbm::damage_state<T>{}, s.E0, s.A_voronoi, s.L0, L_c);
  CHECK(c0.normal_force == T(0));
  CHECK(c0.transverse_factor == T(0));
  // Broken beam: frictionless contact, full Voronoi stiffness, no moments.
  dbm::damage_state<T> b;
  b.broken = true;
  b.one_minus_D = T(0);
  const auto cb = dbm::closure(b, s.E0, s.A_voronoi, s.L0, L_c);
  DBM_CHECK_CLOSE(cb.normal_force, s.E0 * s.A_voronoi * (L_c - s.L0) / s.L0, 8 * eps, 0);
  CHECK(cb.transverse_factor == T(0));
  CHECK(dbm::closure(b, s.E0, s.A_voronoi, s.L0, L_t).normal_force == T(0));
}

TEST_CASE_TEMPLATE("closure engages its transverse restore over the closing depth, from an energy", T,
                   float, double) {
  const auto s = section<T>();
  const T eps = std::numeric_limits<T>::epsilon();
  dbm::damage_state<T> d;
  d.one_minus_D = T(0.25);
  const T dc = T(1e-3) * s.L0, U_t = T(2e-3);
  const T K0 = s.E0 * s.A_voronoi / s.L0;
  // Half-way: half the restore, plus the push -D U_t / delta_c.
  const T L_half = s.L0 - T(0.5) * dc;
  const auto h = dbm::closure(d, s.E0, s.A_voronoi, s.L0, L_half, dc, U_t);
  // (L0 - L) rounds to eps L0, i.e. eps L0 / delta_c of the ramp.
  DBM_CHECK_CLOSE(h.transverse_factor, T(0.375), 8 * eps * (s.L0 / dc), 0);
  DBM_CHECK_CLOSE(h.normal_force, T(0.75) * K0 * (L_half - s.L0) - T(0.75) * U_t / dc, 16 * eps, 0);
  // Deeper than delta_c: the full restore D and the plain spring.
  const T L_deep = s.L0 - T(2) * dc;
  const auto f = dbm::closure(d, s.E0, s.A_voronoi, s.L0, L_deep, dc, U_t);
  CHECK(f.transverse_factor == T(0.75));
  DBM_CHECK_CLOSE(f.normal_force, T(0.75) * K0 * (L_deep - s.L0), 8 * eps, 0);
  // Open: nothing.
  const auto o = dbm::closure(d, s.E0, s.A_voronoi, s.L0, s.L0 * T(1.0001), dc, U_t);
  CHECK(o.transverse_factor == T(0));
  CHECK(o.normal_force == T(0));
  // The normal force is minus the derivative of the closing energy
  // D (K0 (L - L0)^2 / 2 + g(L) U_t) in L (central differences inside the ramp).
  const double Dd = 0.75, K0d = double(K0), dcd = double(dc), L0d = double(s.L0), Ud = double(U_t);
  auto energy = [&](double L) {
    const double depth = L0d - L;
    const double g = depth <= 0 ? 0.0 : std::min(depth / dcd, 1.0);
    return Dd * (depth > 0 ? 0.5 * K0d * depth * depth : 0.0) + Dd * g * Ud;
  };
  const double L = double(s.L0) - 0.3 * dcd, hL = 1e-3 * dcd;
  const double dE = (energy(L + hL) - energy(L - hL)) / (2 * hL);
  const auto c = dbm::closure(d, s.E0, s.A_voronoi, s.L0, T(L), dc, U_t);
  const double tol = std::is_same_v<T, float> ? 1e-3 : 1e-7;
  DBM_CHECK_CLOSE(double(c.normal_force), dE, tol, 0);
}

// ---- the energy-conjugate variant (docs/model.md section 4.1) -------------------------

namespace {

/// The beam's undamaged transverse energy from its end rotations and twist, in
/// long double from the section's stiffnesses (the Euler-Bernoulli quadratic
/// form, not its split): the energy the variant's opening must store.
template <class T>
long double transverse_energy(const dbm::beam_section<T>& s, long double ty1, long double tz1,
                              long double ty2, long double tz2, long double tt) {
  const long double pi = 3.14159265358979323846264338327950288L, r = s.radius;
  const long double I = pi * r * r * r * r / 4, J = 2 * I, E = s.E0, G = E / (2 * (1 + (long double)s.nu));
  const long double EI2_L0 = 2 * E * I / s.L0, GJ_L0 = G * J / s.L0;
  return EI2_L0 * (ty1 * ty1 + ty1 * ty2 + ty2 * ty2 + tz1 * tz1 + tz1 * tz2 + tz2 * tz2) +
         GJ_L0 * tt * tt / 2;
}

template <class T>
dbm::pseudo_mode_openings<T> conjugate(const dbm::beam_section<T>& s, const dbm::pseudo_mode_constants<T>& c,
                                       T elongation, T ty1, T tz1, T ty2, T tz2, T tt) {
  const long double pi = 3.14159265358979323846264338327950288L, r = s.radius;
  const long double A = pi * r * r, I = pi * r * r * r * r / 4;
  const T EA_L0 = T(s.E0 * A / s.L0), EI2_L0 = T(2 * s.E0 * I / s.L0);
  const T GJ_L0 = T(s.E0 / (2 * (1 + (long double)s.nu)) * 2 * I / s.L0);
  return dbm::energy_conjugate_modes<true, true>(c, EA_L0, EI2_L0, GJ_L0, elongation, ty1, tz1, ty2, tz2, tt);
}

}  // namespace

TEST_CASE_TEMPLATE("energy-conjugate modes: each mechanism's opening and stiffness", T, float, double) {
  const auto s = section<T>();
  const auto c = dbm::make_pseudo_mode_constants(s, params<T>());
  const T eps = std::numeric_limits<T>::epsilon();
  const T th = T(3e-4);
  // S shape (both ends turned alike against the chord): the transverse offset L0 theta.
  auto o = conjugate(s, c, T(0), T(0), th, T(0), th, T(0));
  DBM_CHECK_CLOSE(o.opening_II, s.L0 * th, 16 * eps, 0);
  DBM_CHECK_CLOSE(o.K_II, c.K_shear, 16 * eps, 0);
  CHECK(o.delta_t == 0);
  // C shape: r theta.
  o = conjugate(s, c, T(0), -th, T(0), th, T(0), T(0));
  DBM_CHECK_CLOSE(o.opening_II, s.radius * th, 16 * eps, 0);
  DBM_CHECK_CLOSE(o.K_II, c.K_bending, 16 * eps, 0);
  // Torsion: r theta / 2, K_torsion.
  o = conjugate(s, c, T(0), T(0), T(0), T(0), T(0), th);
  DBM_CHECK_CLOSE(o.opening_II, s.radius * th / 2, 16 * eps, 0);
  DBM_CHECK_CLOSE(o.K_II, c.K_torsion, 16 * eps, 0);
  DBM_CHECK_CLOSE(o.delta_t, o.opening_II, 16 * eps, 0);
  // Nothing transverse: b = 0 and eq 10's guard K_bending; a is the Macaulay bracket.
  o = conjugate(s, c, T(-1e-6), T(0), T(0), T(0), T(0), T(0));
  CHECK(o.opening_II == 0);
  CHECK(o.opening_I == 0);
  CHECK(o.K_II == c.K_bending);
  o = conjugate(s, c, T(2e-6), T(0), T(0), T(0), T(0), T(0));
  CHECK(o.opening_I == T(2e-6));
}

TEST_CASE_TEMPLATE("energy-conjugate modes: A K_II b^2 / 2 is the beam's transverse energy, any rotations",
                   T, float, double) {
  const auto s = section<T>();
  const auto c = dbm::make_pseudo_mode_constants(s, params<T>());
  const long double pi = 3.14159265358979323846264338327950288L, A = pi * (long double)s.radius * s.radius;
  const T eps = std::numeric_limits<T>::epsilon();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  long non_finite = 0, outside = 0;
  // Magnitudes from the smallest normal (and subnormal) to half a turn.
  for (double scale : {1e-300, 1e-40, 1e-30, 1e-12, 1e-6, 1e-3, 1.0, 3.0}) {
    for (int trial = 0; trial < 200; ++trial) {
      const T r[5] = {T(scale * u(rng)), T(scale * u(rng)), T(scale * u(rng)), T(scale * u(rng)),
                      T(scale * u(rng) * (trial % 5 == 0 ? 0 : 1))};
      const auto o = conjugate(s, c, T(0), r[0], r[1], r[2], r[3], r[4]);
      non_finite += !std::isfinite(double(o.opening_II)) || !std::isfinite(double(o.K_II));
      outside += o.K_II < std::min({c.K_shear, c.K_bending, c.K_torsion}) ||
                 o.K_II > std::max({c.K_shear, c.K_bending, c.K_torsion});
      const long double U = transverse_energy(s, r[0], r[1], r[2], r[3], r[4]);
      // Compare b with sqrt(2 U / (A K_II)): U itself underflows for tiny rotations.
      if (!(U > 0) || !std::isnormal(double(U))) {
        // Below the scalar's range the energy is 0 but b must not be: it is of degree 1.
        if (r[0] != 0 || r[1] != 0) CHECK(o.opening_II > 0);
        continue;
      }
      const long double b = std::sqrt(2 * U / (A * (long double)o.K_II));
      // A subnormal b (float, rotations of 1e-40) holds only its few bits.
      const long double err = std::fabs(o.opening_II - b) - 4 * std::numeric_limits<T>::denorm_min();
      worst = std::max(worst, double(std::max(err, 0.0L) / b));
      DBM_CHECK_CLOSE(o.delta_sb + o.delta_t, o.opening_II, 8 * eps, 0);
    }
  }
  MESSAGE("worst relative b error " << worst);
  CHECK(non_finite == 0);
  CHECK(outside == 0);
  CHECK(worst <= 64 * eps);
}
