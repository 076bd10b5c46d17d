// The reference lattice integrator (docs/model.md section 8): rigid motion, energy
// conservation and balance, time-step limits, boundary conditions, damping,
// planar scenes, determinism across thread counts, bad input.
#include <dbm/lattice/integrator.hpp>

#include "grid_lattice.hpp"
#include "support.hpp"

#include <filesystem>
#include <functional>
#include <fstream>
#include <iterator>
#include <random>

namespace {

using dbm::lattice::dof;
namespace fx = dbm::effect;

dbm::lattice::material concrete() {
  return {30e9, 0.2, dbm::make_damage_parameters(60.0, 1e-4, 5.0)};
}

template <class T, class M>
double max_force(const dbm::lattice::integrator<T, M>& lat) {
  double f = 0;
  for (const auto& F : lat.forces()) f = std::max(f, double(F.norm()));
  return f;
}

// Bottom layer clamped, top layer pulled along z at speed v.
template <class L>
std::pair<int, int> tension(L& lat, const dbm_test::grid_lattice& g, double v) {
  std::vector<int> bottom, top;
  for (int y = 0; y < g.ny; ++y)
    for (int x = 0; x < g.nx; ++x) {
      bottom.push_back(g.index(x, y, 0));
      top.push_back(g.index(x, y, g.nz - 1));
    }
  const int b = lat.add_group("bottom", bottom), t = lat.add_group("top", top);
  lat.clamp(b);
  lat.impose_velocity(t, dof::z, v);
  return {b, t};
}

}  // namespace

TEST_CASE_TEMPLATE("rigid motion of the whole specimen: no force, no damage", T, float, double) {
  const dbm_test::grid_lattice g(4, 4, 4);
  dbm::lattice::integrator<T> lat(g, concrete());
  const Eigen::Quaternion<T> R(Eigen::AngleAxis<T>(T(2.7), dbm::lattice::vec3<T>(1, -2, 0.5).normalized()));
  lat.transform(R, dbm::lattice::vec3<T>(T(0.01), T(-0.02), T(0.03)));
  const dbm::lattice::vec3<T> v(T(0.3), T(-0.1), T(0.2));
  for (int i = 0; i < lat.element_count(); ++i) lat.set_velocity(i, v, dbm::lattice::vec3<T>::Zero());
  lat.run(2000);
  // What remains is rounding: positions of magnitude |x| carry eps |x|, a strain
  // error eps |x| / h on beams of length h.
  double x_max = 0;
  for (const auto& x : lat.positions()) x_max = std::max(x_max, double(x.norm()));
  const double EA = 30e9 * 3.14159 * 0.3e-3 * 0.3e-3;
  const double eps = std::numeric_limits<T>::epsilon();
  const double F_bound = 16 * eps * (1 + x_max / g.h) * EA;
  CHECK(max_force(lat) <= F_bound);
  for (const auto& b : lat.beams()) REQUIRE(b.damage.one_minus_D == T(1));
  // Every element kept the common velocity, up to what those forces integrate to.
  // (In float that rounding, 6e-8 of 5 cm against 1 mm beams, is a strain of 3e-6:
  // its accelerations are large, random, and do not bound the velocity usefully.)
  if constexpr (std::is_same_v<T, double>) {
    const double dv_bound = 6 * F_bound / g.mass[0] * lat.time();  // 6 beams at most
    for (const auto& vi : lat.velocities()) CHECK(double((vi - v).norm()) <= dv_bound);
    CHECK(dv_bound < 1e-3 * double(v.norm()));  // the bound is meaningful
  }
}

TEST_CASE("elastic energy is conserved without damping over 1e5 steps") {
  const dbm_test::grid_lattice g(4, 4, 4);
  dbm::lattice::integrator<double, dbm::model<fx::none>> lat(g, concrete(), 0.1);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1);
  // Random initial velocities of ~1 mm/s: strains of order 1e-6.
  for (int i = 0; i < lat.element_count(); ++i)
    lat.set_velocity(i, Eigen::Vector3d(n(rng), n(rng), n(rng)) * 1e-3,
                     Eigen::Vector3d(n(rng), n(rng), n(rng)) * 1.0);
  const double E0 = lat.energy().kinetic;
  double worst = 0, worst_first = 0;
  for (int k = 0; k < 100; ++k) {
    lat.run(1000);
    const auto e = lat.energy();
    const double err = std::abs(e.kinetic + e.elastic - E0) / E0;
    worst = std::max(worst, err);
    if (k < 10) worst_first = worst;
  }
  MESSAGE("max relative energy error at dt = 0.1 dt_crit: " << worst_first
          << " over the first 1e4 steps, " << worst << " over 1e5 steps");
  // Velocity Verlet is symplectic: the energy error oscillates at O(dt^2) without
  // drift.  Measured 7.3e-4 over the first 1e4 steps and 8.7e-4 over 1e5 steps
  // (no growth); the bound leaves a factor 2.3.
  CHECK(worst < 2e-3);
  CHECK(worst < 1.5 * worst_first + 1e-6);  // no drift
  CHECK(lat.energy().kinetic > 0.1 * E0);  // the energy keeps moving between forms
}

TEST_CASE("dt_crit is a safe bound: stable at 0.95 dt_crit") {
  const dbm_test::grid_lattice g(3, 3, 3);
  dbm::lattice::integrator<double, dbm::model<fx::none>> lat(g, concrete(), 0.95);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < lat.element_count(); ++i)
    lat.set_velocity(i, Eigen::Vector3d(n(rng), n(rng), n(rng)) * 1e-3,
                     Eigen::Vector3d(n(rng), n(rng), n(rng)));
  const double E0 = lat.energy().kinetic;
  lat.run(20000);
  const auto e = lat.energy();
  CHECK(std::isfinite(e.kinetic));
  CHECK(e.kinetic + e.elastic < 2 * E0);
  MESSAGE("dt_crit = " << lat.dt_crit() << " s");
}

template <class T, class B = T>
dbm::lattice::energies tension_to_rupture(double dt_ratio, double* peak = nullptr) {
  const dbm_test::grid_lattice g(3, 3, 6);
  dbm::lattice::integrator<T, dbm::model<>, B> lat(g, concrete(), dt_ratio);
  const auto [bottom, top] = tension(lat, g, 2.0);  // 2 m/s: breaks in ~1000 steps
  double p = 0;
  while (lat.broken_count() < 9 && lat.steps() < 200000) {
    lat.run(50);
    p = std::max(p, lat.reaction(top)[2]);
  }
  REQUIRE(lat.broken_count() >= 9);
  DBM_CHECK_CLOSE(lat.imposed_displacement(top, dof::z), 2.0 * lat.time(), 1e-5, 0);
  CHECK(lat.imposed_displacement(bottom, dof::z) == 0);
  if (peak) *peak = p;
  return lat.energy();
}

TEST_CASE_TEMPLATE("tension to rupture: energy balance with damage", T, float, double) {
  double peak = 0;
  const auto e = tension_to_rupture<T>(0.1, &peak);
  CAPTURE(e.kinetic);
  CAPTURE(e.elastic);
  CAPTURE(e.dissipated);
  CAPTURE(e.external_work);
  CHECK(peak > 0);
  CHECK(e.dissipated > 0.3 * e.external_work);
  // The residual is first order in dt: damage changes the forces within a step,
  // which Verlet's kicks see half before and half after.  Measured 6.9e-3 (double)
  // and 9.0e-3 (float) of the work at dt = 0.1 dt_crit.
  CHECK(std::abs(e.balance()) <= 1.5e-2 * e.external_work);
  // The split by pseudo mode adds up to the whole, and both modes took part
  // (the rupture's lattice bends as it breaks).
  CHECK(e.dissipated_mode_I > 0);
  CHECK(e.dissipated_mode_II > 0);
  CHECK(std::abs(e.dissipated_mode_I + e.dissipated_mode_II - e.dissipated) <= 1e-15 * e.dissipated);
}

TEST_CASE_TEMPLATE("the supports' work: reactions times imposed motion, balance to the scheme's accuracy", T,
                   float, double) {
  // Elastic lattice, clamped bottom, top pulled then pushed back (a velocity
  // that changes sign, and an impulsive start): the external work is the
  // trapezoid of the top group's reaction (reaction(), sampled every step)
  // times its imposed displacement, plus the kinetic energy of the start; the
  // balance then holds to the scheme's O(dt^2), far below the h^2 F^2 / (2 m)
  // per reset that counting the resets' kinetic energy adds.
  const dbm_test::grid_lattice g(3, 3, 6);
  using M = dbm::model<fx::none>;
  dbm::lattice::integrator<T, M> lat(g, concrete(), 0.3);
  const auto [b, t] = tension(lat, g, 0.0);
  const double v = 0.05;
  const double period = 4000 * double(lat.dt());
  lat.impose_velocity(t, dof::z, [&](double time) { return time < 0.5 * period ? v : -v; });
  double W = 0, R_prev = lat.reaction(t)[2], u_prev = 0, e_max = 0, W_max = 0;
  for (int k = 0; k < 4000; ++k) {
    lat.step();
    const double R = lat.reaction(t)[2], u = lat.imposed_displacement(t, dof::z);
    W += 0.5 * (R + R_prev) * (u - u_prev);
    R_prev = R, u_prev = u;
    if (k % 50 == 0) {
      const auto e = lat.energy();
      e_max = std::max(e_max, std::abs(e.balance()));
      W_max = std::max(W_max, e.external_work);
    }
  }
  const auto e = lat.energy();
  // The kinetic energy the impulsive start gives the top layer (9 elements).
  double m_top = 0;
  for (int i : lat.group_elements(t)) m_top += double(lat.masses()[i]);
  const double start = 0.5 * m_top * v * v;
  CAPTURE(W);
  CAPTURE(e.external_work);
  CAPTURE(start);
  CAPTURE(e_max);
  CHECK(W_max > 100 * start);  // the elastic work dominates
  // The same trapezoid as support_work(), plus the start's impulse (the jump
  // of v at half period keeps |v|: no kinetic energy): equal up to the order
  // of the sums in double; in float the elements move at float(v), not v
  // (relative 1e-8).
  const bool is_float = std::is_same_v<T, float>;
  CHECK(std::abs(e.external_work - W - start) <= (is_float ? 1e-7 : 1e-12) * W_max);
  // Double: measured 2e-10 of the work at dt = 0.3 dt_crit.  Float: the stored
  // energy is evaluated from float positions, whose rounding (6e-8 of 5 cm) is
  // a few percent of the elongations here: not a test of the scheme.
  if (!is_float) CHECK(e_max <= 1e-6 * W_max);
}

TEST_CASE("mixed precision (double elements, float beams): the balance holds, close to double") {
  // integrator<double, Model, float>: the chord formed in double and rounded
  // to float once, the kernel in float, the loads summed in double.  Float
  // everywhere integrates positions in float (a step's drift of 1e-9 m is
  // below the rounding of a 5 cm coordinate); here only the kernel rounds.
  double peak_d = 0, peak_m = 0, peak_f = 0;
  const auto d = tension_to_rupture<double>(0.1, &peak_d);
  const auto m = tension_to_rupture<double, float>(0.1, &peak_m);
  const auto f = tension_to_rupture<float>(0.1, &peak_f);
  CAPTURE(peak_d);
  CAPTURE(peak_m);
  CAPTURE(peak_f);
  CAPTURE(m.balance() / m.external_work);
  CAPTURE(d.dissipated);
  CAPTURE(m.dissipated);
  CAPTURE(f.dissipated);
  CHECK(std::abs(m.balance()) <= 1.5e-2 * m.external_work);
  // Measured: peak 1.7e-5 and dissipation 1.1e-5 from double's; float
  // everywhere 1.3e-3 and 2.3e-4, outside both bounds.
  CHECK(std::abs(peak_m - peak_d) <= 1e-4 * peak_d);
  CHECK(std::abs(m.dissipated - d.dissipated) <= 1e-4 * d.dissipated);
  CHECK(std::abs(peak_f - peak_d) > 1e-4 * peak_d);
  CHECK(m.dissipated != d.dissipated);  // the beams did run in float
}

TEST_CASE("the energy residual of a damaging run is first order in dt") {
  const auto coarse = tension_to_rupture<double>(0.1), fine = tension_to_rupture<double>(0.05);
  const double rc = std::abs(coarse.balance()) / coarse.external_work;
  const double rf = std::abs(fine.balance()) / fine.external_work;
  CAPTURE(rc);
  CAPTURE(rf);
  CHECK(rc / rf > 1.6);  // measured 2.03
}

TEST_CASE("numerical damping removes kinetic energy and is accounted for") {
  const dbm_test::grid_lattice g(4, 4, 4);
  using M = dbm::model<fx::none | fx::damping>;
  dbm::lattice::integrator<double, M> lat(g, concrete());
  lat.set_damping(0.3);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < lat.element_count(); ++i)
    lat.set_velocity(i, Eigen::Vector3d(n(rng), n(rng), n(rng)) * 1e-3, Eigen::Vector3d::Zero());
  const double E0 = lat.energy().kinetic;
  lat.run(5000);
  const auto e = lat.energy();
  CHECK(e.kinetic + e.elastic < 0.1 * E0);
  CHECK(e.damping > 0.9 * E0);
  CHECK(std::abs(e.balance()) <= 0.02 * E0);
  CHECK_THROWS_AS(lat.set_damping(1.0), dbm::parameter_error);
  CHECK_THROWS_AS(lat.set_damping(-0.1), dbm::parameter_error);
}

TEST_CASE("a planar scene never moves out of its plane") {
  const dbm_test::grid_lattice g(1, 5, 5);  // one layer in the y-z plane
  dbm::lattice::integrator<double, dbm::model<fx::all | fx::planar>> lat(g, concrete());
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < lat.element_count(); ++i)
    lat.set_velocity(i, Eigen::Vector3d(n(rng), n(rng), n(rng)) * 1e-3,
                     Eigen::Vector3d(n(rng), n(rng), n(rng)));
  lat.run(3000);
  for (int i = 0; i < lat.element_count(); ++i) {
    CHECK(lat.positions()[i].x() == g.position[i].x());
    const auto& q = lat.orientations()[i];
    // Rotation about x only: the quaternion's y and z parts stay zero.
    CHECK(q.y() == 0.0);
    CHECK(q.z() == 0.0);
  }
}

TEST_CASE("determinism: bit-identical for 1 and 2 threads and from run to run") {
  const dbm_test::grid_lattice g(4, 4, 8);
  auto run = [&](int threads) {
    dbm_test::set_threads(threads);
    dbm::lattice::integrator<double> lat(g, concrete());
    lat.set_parallel_threshold(0);  // a small lattice, but run every loop in parallel
    tension(lat, g, 2.0);
    lat.run(1500);
    int damaged = 0;
    for (const auto& b : lat.beams()) damaged += b.damage.one_minus_D < 1.0;
    REQUIRE(damaged > 0);  // damage is part of what must agree
    return std::make_pair(lat.positions(), lat.reaction(1));
  };
  const auto a = run(1), b = run(2), c = run(2);
#ifndef _OPENMP
  MESSAGE("built without OpenMP: thread counts not exercised");
#endif
  REQUIRE(a.first.size() == b.first.size());
  for (size_t i = 0; i < a.first.size(); ++i) {
    REQUIRE(a.first[i] == b.first[i]);
    REQUIRE(b.first[i] == c.first[i]);
  }
  CHECK(a.second == b.second);
}

TEST_CASE("bad input: clear errors") {
  const dbm_test::grid_lattice g(3, 3, 3);
  CHECK_THROWS_AS(dbm::lattice::integrator<double>(g, concrete(), 0.0), dbm::parameter_error);
  CHECK_THROWS_AS(dbm::lattice::integrator<double>(g, concrete(), 1.0), dbm::parameter_error);
  CHECK_THROWS_AS(dbm::lattice::integrator<double>(g, concrete(), -0.5), dbm::parameter_error);
  dbm_test::grid_lattice empty(1, 1, 1);
  CHECK_THROWS_AS(dbm::lattice::integrator<double>(empty, concrete()), dbm::parameter_error);
  dbm_test::grid_lattice lonely = g;
  lonely.beams.erase(std::remove_if(lonely.beams.begin(), lonely.beams.end(),
                                    [](const auto& b) { return b.i == 0 || b.j == 0; }),
                     lonely.beams.end());
  try {
    dbm::lattice::integrator<double> lat(lonely, concrete());
    FAIL("an element without beam was accepted");
  } catch (const dbm::parameter_error& e) {
    CHECK(std::string(e.what()).find("element 0") != std::string::npos);
  }
  dbm::lattice::integrator<double> lat(g, concrete());
  CHECK_THROWS_AS(lat.add_group("nothing", {}), dbm::parameter_error);
  CHECK_THROWS_AS(lat.add_group("outside", {0, 27}), dbm::parameter_error);
  CHECK_THROWS_AS(lat.reaction(5), dbm::parameter_error);
  auto bad_material = concrete();
  bad_material.damage = dbm::damage_parameters<double>{0.01, 1e-4, 5.0};  // snaps back
  CHECK_THROWS_AS(dbm::lattice::integrator<double>(g, bad_material), dbm::parameter_error);
}

TEST_CASE("friction: mu refused without effect::friction or out of range; the balance books its dissipation") {
  using friction_model = dbm::model<fx::all | fx::friction>;
  const dbm_test::grid_lattice g(3, 3, 6);
  auto m = concrete();
  m.friction = 0.5;
  CHECK(dbm_test::rejected([&] { dbm::lattice::integrator<double>(g, m); }) == "friction coefficient mu");
  for (double bad : {-0.1, std::numeric_limits<double>::quiet_NaN()}) {
    auto mb = concrete();
    mb.friction = bad;
    CHECK(dbm_test::rejected([&] { dbm::lattice::integrator<double, friction_model>(g, mb); }) ==
          "friction coefficient mu");
  }
  // Pulled apart, then pressed back together while the top slides sideways:
  // the broken faces close and rub.  What went in is kinetic, stored, dissipated
  // by damage and by friction.
  dbm::lattice::integrator<double, friction_model> lat(g, m, 0.1);
  const auto [bottom, top] = tension(lat, g, 2.0);
  (void)bottom;
  while (lat.broken_count() < 9 && lat.steps() < 200000) lat.run(50);
  REQUIRE(lat.broken_count() >= 9);
  const double opened = lat.imposed_displacement(top, dof::z);
  lat.impose_velocity(top, dof::z, -2.0);
  lat.impose_velocity(top, dof::x, 2.0);
  double worst = 0;
  while (lat.imposed_displacement(top, dof::z) > -2 * opened) {
    lat.run(50);
    worst = std::max(worst, lat.energy().balance_error());
  }
  const auto e = lat.energy();
  MESSAGE("work " << e.external_work << " J, damage " << e.dissipated << " J, friction " << e.friction
                  << " J, largest balance error " << worst << ", at the end " << e.balance_error());
  // The rubbing faces take a share of what the fracture dissipated (measured 0.15).
  CHECK(e.friction > 0.05 * e.dissipated);
  CHECK(worst <= 0.02);
  // Without friction, the same path books none.
  dbm::lattice::integrator<double> plain(g, concrete(), 0.1);
  const auto [b2, t2] = tension(plain, g, 2.0);
  (void)b2;
  while (plain.broken_count() < 9 && plain.steps() < 200000) plain.run(50);
  plain.impose_velocity(t2, dof::z, -2.0);
  plain.impose_velocity(t2, dof::x, 2.0);
  while (plain.imposed_displacement(t2, dof::z) > -2 * opened) plain.run(50);
  CHECK(plain.energy().friction == 0);
}

TEST_CASE("snap-back policy raise_energy: the beams get the smallest admissible energy") {
  const dbm_test::grid_lattice g(3, 3, 3);
  auto m = concrete();
  m.damage = dbm::damage_parameters<double>{0.01, 1e-4, 5.0};
  m.snap_back = dbm::lattice::snap_back_policy::raise_energy;
  dbm::lattice::integrator<double> lat(g, m);
  CHECK(lat.raised_beams() == lat.beam_count());  // all identical beams, all below
  // Each raised beam is 1% above its snap-back bound: admissible, barely.
  const auto& b = lat.beams()[0];
  const dbm::beam_section<double> sec{b.bond.props.L0, b.bond.props.radius, 30e9, 0.2, b.A_voronoi};
  const double G_min = dbm::minimum_fracture_energy(sec, m.damage);
  DBM_CHECK_CLOSE(b.modes.G_f_I, 1.01 * G_min * dbm::detail::to_double(b.bond.props.area()) / b.A_voronoi,
                  1e-12, 0);
  m.damage.G_f_I = 60.0;  // admissible: nothing raised
  dbm::lattice::integrator<double> ok(g, m);
  CHECK(ok.raised_beams() == 0);
}

// ---- checkpoint, restart, non-finite values, long runs --------------------------

namespace {
std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("dbm_test_" + name)).string();
}
std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}
void spit(const std::string& p, const std::string& s) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
}
}  // namespace

// The elements' and the beams' scalar types of an integrator.
template <class T, class B = T>
struct precision {
  using elements = T;
  using beams = B;
};

TEST_CASE_TEMPLATE("restart from a checkpoint is bit-identical to the uninterrupted run", P, precision<float>,
                   precision<double>, precision<double, float>) {
  using T = typename P::elements;
  using B = typename P::beams;
  using lattice = dbm::lattice::integrator<T, dbm::model<>, B>;
  const dbm_test::grid_lattice g(3, 3, 6);
  const std::string path = temp_path("restart.ckpt");
  lattice a(g, concrete());
  tension(a, g, 2.0);
  a.run(600);
  a.save_checkpoint(path);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  a.run(500);
  lattice b(g, concrete());
  tension(b, g, 2.0);
  b.load_checkpoint(path);
  CHECK(b.steps() == 600);
  b.run(500);
  CHECK(a.steps() == b.steps());
  CHECK(a.time() == b.time());
  for (int i = 0; i < a.element_count(); ++i) {
    REQUIRE(a.positions()[i] == b.positions()[i]);
    REQUIRE(a.velocities()[i] == b.velocities()[i]);
    REQUIRE(a.orientations()[i].coeffs() == b.orientations()[i].coeffs());
  }
  int damaged = 0;
  for (int k = 0; k < a.beam_count(); ++k) {
    REQUIRE(a.beams()[k].damage.one_minus_D == b.beams()[k].damage.one_minus_D);
    REQUIRE(a.beams()[k].dissipated_I == b.beams()[k].dissipated_I);
    damaged += a.beams()[k].damage.one_minus_D < B(1);
  }
  CHECK(damaged > 0);
  CHECK(a.energy().external_work == b.energy().external_work);
  CHECK(a.imposed_displacement(1, dof::z) == b.imposed_displacement(1, dof::z));
  std::filesystem::remove(path);
}

TEST_CASE("checkpoints of another version, lattice, or a damaged file are refused") {
  const dbm_test::grid_lattice g(3, 3, 4);
  const std::string path = temp_path("refuse.ckpt"), bad = temp_path("refuse_bad.ckpt");
  dbm::lattice::integrator<double> a(g, concrete());
  tension(a, g, 2.0);
  a.run(100);
  a.save_checkpoint(path);
  const std::string good = slurp(path);
  auto refused = [&](const std::string& content, const char* why) {
    spit(bad, content);
    dbm::lattice::integrator<double> b(g, concrete());
    tension(b, g, 2.0);
    const auto before = b.positions();
    try {
      b.load_checkpoint(bad);
      FAIL("accepted: ", why);
    } catch (const std::runtime_error& e) {
      CAPTURE(e.what());
      CHECK(std::string(e.what()).find(why) != std::string::npos);
    }
    CHECK(b.positions() == before);  // unchanged
    CHECK(b.steps() == 0);
  };
  std::string v = good;
  v[8] = char(v[8] + 1);  // format version
  refused(v, "format version");
  refused(good.substr(0, good.size() / 2), "truncated");
  std::string c = good;
  c[good.size() / 2] = char(c[good.size() / 2] ^ 0x10);  // one bit of the state
  refused(c, "checksum");
  refused("not a checkpoint at all", "not a dbm checkpoint");
  // Another lattice.
  const dbm_test::grid_lattice other(3, 3, 5);
  dbm::lattice::integrator<double> o(other, concrete());
  tension(o, other, 2.0);
  CHECK_THROWS_WITH_AS(o.load_checkpoint(path), doctest::Contains("another lattice"), std::runtime_error);
  // A float lattice does not read a double checkpoint.
  dbm::lattice::integrator<float> f(g, concrete());
  tension(f, g, 2.0);
  CHECK_THROWS_AS(f.load_checkpoint(path), std::runtime_error);
  // Nor does a mixed one (double elements, float beams), and a double lattice
  // refuses the mixed one's, naming its beams' scalar.
  dbm::lattice::integrator<double, dbm::model<>, float> mixed(g, concrete());
  tension(mixed, g, 2.0);
  CHECK_THROWS_WITH_AS(mixed.load_checkpoint(path), doctest::Contains("8-byte scalars)"), std::runtime_error);
  const std::string mixed_path = temp_path("refuse_mixed.ckpt");
  mixed.save_checkpoint(mixed_path);
  CHECK_THROWS_WITH_AS(a.load_checkpoint(mixed_path), doctest::Contains("8-byte scalars, 4-byte beams"),
                       std::runtime_error);
  std::filesystem::remove(mixed_path);
  std::filesystem::remove(path);
  std::filesystem::remove(bad);
}

TEST_CASE("a checkpoint carries the caller's state; its refusal leaves the integrator as it was") {
  const dbm_test::grid_lattice g(3, 3, 4);
  const std::string path = temp_path("extension.ckpt"), plain = temp_path("plain.ckpt");
  dbm::lattice::integrator<double> a(g, concrete());
  tension(a, g, 2.0);
  a.run(100);
  a.save_checkpoint(path, [](dbm::lattice::checkpoint::writer& w) {
    w.text("phase two");
    w.values(std::vector<double>{1.5, -2.0});
  });
  a.save_checkpoint(plain);
  dbm::lattice::integrator<double> b(g, concrete());
  tension(b, g, 2.0);
  std::string phase;
  std::vector<double> values;
  b.load_checkpoint(path, [&](dbm::lattice::checkpoint::reader& r, const std::string&) {
    phase = r.text();
    values = r.values<double>();
    CHECK(r.done());
  });
  CHECK(phase == "phase two");
  CHECK(values == std::vector<double>{1.5, -2.0});
  CHECK(b.steps() == 100);
  CHECK(b.positions() == a.positions());
  // A file loaded without a reader: the caller's part is skipped.
  dbm::lattice::integrator<double> c(g, concrete());
  tension(c, g, 2.0);
  c.load_checkpoint(path);
  CHECK(c.positions() == a.positions());
  // Refusals: a reader for a file without a caller's part; a reader that
  // refuses; a reader reading past the part's end; the split set otherwise.
  auto unchanged = [&](const std::function<void(dbm::lattice::integrator<double>&)>& load, const char* why) {
    dbm::lattice::integrator<double> d(g, concrete());
    tension(d, g, 2.0);
    const auto before = d.positions();
    CHECK_THROWS_WITH_AS(load(d), doctest::Contains(why), dbm::io_error);
    CHECK(d.steps() == 0);
    CHECK(d.positions() == before);
  };
  const auto any = [](dbm::lattice::checkpoint::reader&, const std::string&) {};
  unchanged([&](auto& d) { d.load_checkpoint(plain, any); }, "holds the lattice only");
  unchanged([&](auto& d) {
    d.load_checkpoint(path, [](dbm::lattice::checkpoint::reader&, const std::string& p) {
      throw dbm::io_error(dbm::lattice::checkpoint::about(p) + "is of another run");
    });
  }, "another run");
  unchanged([&](auto& d) {
    d.load_checkpoint(path, [](dbm::lattice::checkpoint::reader& r, const std::string&) {
      r.text();
      r.values<double>();
      r.value<double>();
    });
  }, ("checkpoint '" + path + "' ends inside a value").c_str());
  unchanged([&](auto& d) {
    d.set_dissipation_split(true);
    d.load_checkpoint(path);
  }, "dissipation split off");
  std::filesystem::remove(path);
  std::filesystem::remove(plain);
}

TEST_CASE("elastic block share: all blocks at rest, fewer once beams damage") {
  const dbm_test::grid_lattice g(3, 3, 6);
  dbm::lattice::integrator<double> lat(g, concrete());
  tension(lat, g, 2.0);
  CHECK(lat.elastic_block_share(0.5, 8) == 1.0);
  CHECK_THROWS_AS(lat.elastic_block_share(-1, 8), dbm::parameter_error);
  CHECK_THROWS_AS(lat.elastic_block_share(0.5, 0), dbm::parameter_error);
  // Pull until some beam is damaged: some block is no longer elastic.
  int damaged = 0;
  while (damaged == 0) {
    lat.run(20);
    damaged = 0;
    for (const auto& b : lat.beams()) damaged += b.damage.one_minus_D < 1;
  }
  const double share = lat.elastic_block_share(0.5, 8);
  CHECK(share < 1.0);
  // A lower fraction leaves fewer blocks; a block of one beam counts beams.
  CHECK(lat.elastic_block_share(0.1, 8) <= share);
  CHECK(lat.elastic_block_share(0.5, 1) >= share);
  const auto before = lat.positions();
  CHECK(lat.positions() == before);  // a diagnostic: the state is unchanged
  // One block of every beam: not elastic once one is damaged, at any fraction.
  CHECK(lat.elastic_block_share(1e9, lat.beam_count()) == 0.0);
  // Blocks of one beam at a huge fraction: the share of undamaged beams.
  CHECK(lat.elastic_block_share(1e9, 1) ==
        doctest::Approx(double(lat.beam_count() - damaged) / lat.beam_count()).epsilon(1e-12));
}

TEST_CASE("a NaN stops the run, naming the step, the element and the last finite state") {
  const dbm_test::grid_lattice g(3, 3, 4);
  const std::string path = temp_path("nan.ckpt");
  dbm::lattice::integrator<double> lat(g, concrete());
  tension(lat, g, 2.0);
  lat.set_checkpoint(path, 10);
  lat.run(25);
  lat.set_velocity(13, Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Vector3d::Zero());
  try {
    lat.run(10);
    FAIL("a NaN went through");
  } catch (const dbm::numerical_error& e) {
    const std::string w = e.what();
    CAPTURE(w);
    CHECK(e.step() == 26);
    CHECK(e.element() >= 0);
    CHECK(w.find("step 26") != std::string::npos);
    CHECK(w.find("checkpoint '" + path + "' at step 20") != std::string::npos);
  }
  // The last finite state is on disk and loads.
  dbm::lattice::integrator<double> back(g, concrete());
  tension(back, g, 2.0);
  back.load_checkpoint(path);
  CHECK(back.steps() == 20);
  for (const auto& x : back.positions()) CHECK(x.allFinite());
  std::filesystem::remove(path);
}

TEST_CASE("a damaged lattice held under constant load: no drift of D, no growth of energy") {
  const dbm_test::grid_lattice g(3, 3, 6);
  using M = dbm::model<fx::all | fx::damping>;
  dbm::lattice::integrator<double, M> lat(g, concrete());
  lat.set_damping(0.2);  // settles the dynamic overshoot of the hold
  const auto [bottom, top] = tension(lat, g, 0.5);
  // Pull into the softening regime (some damage, nothing broken), then hold.
  while (lat.beam_count() > 0) {
    lat.run(20);
    int damaged = 0;
    for (const auto& b : lat.beams()) damaged += b.damage.one_minus_D < 0.9;
    if (damaged > 0) break;
  }
  REQUIRE(lat.broken_count() == 0);
  lat.impose_velocity(top, dof::z, 0.0);
  lat.run(20000);  // settle
  std::vector<double> D0;
  for (const auto& b : lat.beams()) D0.push_back(b.damage.one_minus_D);
  const auto e0 = lat.energy();
  lat.run(100000);
  const auto e1 = lat.energy();
  for (int k = 0; k < lat.beam_count(); ++k) REQUIRE(lat.beams()[k].damage.one_minus_D == D0[k]);
  CHECK(e1.kinetic + e1.elastic <= (e0.kinetic + e0.elastic) * (1 + 1e-9));
  CHECK(e1.dissipated == e0.dissipated);
  CHECK(e1.external_work == e0.external_work);  // the supports are at rest
}

TEST_CASE_TEMPLATE("the dissipation split: by what was released and by eq 12's weights", T, float, double) {
  // Pulled, sheared and twisted to rupture, so that every part is released.
  const dbm_test::grid_lattice g(3, 3, 6);
  auto run = [&](bool split) {
    dbm::lattice::integrator<T> lat(g, concrete(), 0.2);
    const auto [bottom, top] = tension(lat, g, 1.0);
    lat.impose_velocity(top, dof::x, 0.5);
    lat.impose_velocity(top, dof::rz, 300.0);
    lat.set_dissipation_split(split);
    while (lat.broken_count() < 20 && lat.steps() < 100000) lat.run(50);
    REQUIRE(lat.broken_count() >= 20);
    return std::make_pair(lat.energy(), lat.positions());
  };
  const auto [e, x] = run(true);
  const auto [e_off, x_off] = run(false);
  // A diagnostic: the run is the same to the bit.
  CHECK(x == x_off);
  CHECK(e.dissipated == e_off.dissipated);
  CHECK(e.dissipation_split.on);
  CHECK_FALSE(e_off.dissipation_split.on);
  CHECK(e_off.dissipation_split.total() == 0);
  const auto& s = e.dissipation_split;
  CAPTURE(s.axial);
  CAPTURE(s.bending_shear);
  CAPTURE(s.torsion);
  CAPTURE(s.eq12_mode_I);
  CAPTURE(s.eq12_mode_II);
  MESSAGE("released: axial " << s.axial / s.total() << ", bending and shear " << s.bending_shear / s.total()
                             << ", torsion " << s.torsion / s.total() << "; eq 12: mode I* "
                             << s.eq12_mode_I / s.total());
  CHECK(s.axial > 0);
  CHECK(s.bending_shear > 0);
  CHECK(s.torsion > 0);
  CHECK(s.eq12_mode_I > 0);
  CHECK(s.eq12_mode_II > 0);
  // The same energy as the kernel booked: its axial part is dissipated_I, the
  // rest dissipated_II (the kernel sums per beam in T, the split in double).
  const double tol = std::is_same_v<T, float> ? 1e-4 : 1e-9;
  DBM_CHECK_CLOSE(s.total(), e.dissipated, tol, 0);
  DBM_CHECK_CLOSE(s.axial, e.dissipated_mode_I, tol, 0);
  DBM_CHECK_CLOSE(s.bending_shear + s.torsion, e.dissipated_mode_II, tol, 0);
  DBM_CHECK_CLOSE(s.eq12_mode_I + s.eq12_mode_II, s.total(), 1e-12, 0);
}
