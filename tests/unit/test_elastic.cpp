// Static elastic response and calibration (docs/model.md section 8.5, paper 3.1).
#include <dbm/lattice/elastic.hpp>
#include <dbm/lattice/integrator.hpp>

#include "grid_lattice.hpp"
#include "support.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <string>

namespace {
// The grid lattice with what elastic_tension needs.
struct grid_specimen : dbm_test::grid_lattice {
  double min_distance, section_area;
  grid_specimen(int x, int y, int z) : grid_lattice(x, y, z) {
    min_distance = 0.5 * h;
    section_area = nx * h * ny * h;
  }
};
}  // namespace

TEST_CASE("cubic lattice along an axis: E_M = E A / h^2 and nu_M = 0, exactly") {
  // Only the z beams carry the load, each over a cell face h^2; the lateral beams
  // stay unloaded, so the lattice does not contract.
  const grid_specimen g(4, 4, 6);
  const double E = 30e9, A = 3.14159265358979323846 * (0.3 * g.h) * (0.3 * g.h);
  const auto r = dbm::lattice::elastic_tension(g, E, 0.2);
  DBM_CHECK_CLOSE(r.E_macro, E * A / (g.h * g.h), 1e-7, 0);
  CHECK(std::abs(r.nu_macro) < 1e-7);
}

TEST_CASE("macro modulus linear in E_mu, Poisson ratio independent of it") {
  const grid_specimen g(3, 3, 5);
  const auto a = dbm::lattice::elastic_tension(g, 10e9, 0.3);
  const auto b = dbm::lattice::elastic_tension(g, 20e9, 0.3);
  DBM_CHECK_CLOSE(b.E_macro, 2 * a.E_macro, 1e-9, 0);
  DBM_CHECK_CLOSE(b.nu_macro, a.nu_macro, 0, 1e-9);
}

TEST_CASE("the static response matches a slow dynamic tension test of the integrator") {
  // Same lattice, elastic model, damping to reach equilibrium; the dynamic
  // reaction over the imposed strain must give the static modulus.
  const grid_specimen g(3, 3, 5);
  const double E = 30e9;
  const auto st = dbm::lattice::elastic_tension(g, E, 0.2);
  using M = dbm::model<dbm::effect::none | dbm::effect::damping>;
  dbm::lattice::integrator<double, M> lat(g, {E, 0.2, dbm::make_damage_parameters(60.0, 1e-4, 5.0)});
  lat.set_damping(0.7);
  std::vector<int> bottom, top;
  for (int i = 0; i < lat.element_count(); ++i) {
    if (g.position[i].z() < 0.5 * g.h) bottom.push_back(i);
    if (g.position[i].z() > 3.5 * g.h) top.push_back(i);
  }
  const int b = lat.add_group("bottom", bottom), t = lat.add_group("top", top);
  lat.impose_velocity(b, dbm::lattice::dof::z, 0.0);
  lat.impose_velocity(b, dbm::lattice::dof::x, 0.0);  // rigid motions only: corner-free
  lat.impose_velocity(b, dbm::lattice::dof::y, 0.0);
  const double v = 1e-3;  // 1 mm/s: quasi-static for a 4 mm lattice
  lat.impose_velocity(t, dbm::lattice::dof::z, v);
  lat.run(20000);
  lat.impose_velocity(t, dbm::lattice::dof::z, 0.0);  // hold and settle
  lat.run(20000);
  const double strain = lat.imposed_displacement(t, dbm::lattice::dof::z) / (4 * g.h);
  const double E_dyn = lat.reaction(t)[2] / g.section_area / strain;
  // The dynamic test clamps x, y at the bottom (the static one only removes the
  // rigid motions): on this cubic lattice nothing contracts, so the two agree.
  DBM_CHECK_CLOSE(E_dyn, st.E_macro, 1e-3, 0);
}

TEST_CASE("bad input of the static test and of the calibration") {
  const grid_specimen g(3, 3, 4);
  CHECK_THROWS_AS(dbm::lattice::elastic_tension(g, -1.0, 0.2), dbm::parameter_error);
  CHECK_THROWS_AS(dbm::lattice::elastic_tension(g, 1e9, 0.5), dbm::parameter_error);
  CHECK_THROWS_AS(dbm::lattice::elastic_tension(g, 1e9, 0.2, -1, 0.0), dbm::parameter_error);
  // A cubic lattice has nu_M = 0 whatever r_mu: a target of 0.2 is not reachable.
  CHECK_THROWS_AS(dbm::lattice::calibrate_elastic(g, 30e9, 0.2), dbm::parameter_error);
}

#ifdef DBM_TEST_HAVE_SPECIMEN
#include <dbm/lattice/specimen.hpp>

TEST_CASE("calibration on a Voronoi cylinder reaches its targets within 2%") {
  dbm::lattice::specimen_options o;
  o.elements = 600;
  const auto s = dbm::lattice::build_specimen(dbm::lattice::cylinder{0.035, 0.07}, o);
  // nu_M decreases as the beams thicken: the calibration brackets on that.
  const double nu_thin = dbm::lattice::elastic_tension(s, 1e11, 0.3, 0.3).nu_macro;
  const double nu_mid = dbm::lattice::elastic_tension(s, 1e11, 0.3, 0.6).nu_macro;
  const double nu_thick = dbm::lattice::elastic_tension(s, 1e11, 0.3, 0.9).nu_macro;
  CHECK(nu_thin > nu_mid);
  CHECK(nu_mid > nu_thick);
  // Linear in E_mu on this lattice too.
  const double E1 = dbm::lattice::elastic_tension(s, 1e11, 0.3, 0.5).E_macro;
  const double E2 = dbm::lattice::elastic_tension(s, 3e11, 0.3, 0.5).E_macro;
  DBM_CHECK_CLOSE(E2, 3 * E1, 1e-6, 0);
  const auto c = dbm::lattice::calibrate_elastic(s, 39.4e9, 0.2, 0.3);
  // An independent solve with the calibrated values.
  const auto r = dbm::lattice::elastic_tension(s, c.E_mu, 0.3, c.r_mu);
  DBM_CHECK_CLOSE(r.E_macro, 39.4e9, 0.02, 0);
  DBM_CHECK_CLOSE(r.nu_macro, 0.2, 0.02, 0);
  CHECK(c.r_mu > 0.2);
  CHECK(c.r_mu < 1.2);
}
#endif

namespace {
// A host's own lattice, built without the reference builder: face-centred
// cubic (12 neighbours per interior element), a cells x cells x 2 cells block
// of cube edge a, centres jittered by up to jitter x a, turned by angle about z.
dbm::lattice::lattice_geometry fcc_host(int cells, double a, double jitter, double angle) {
  dbm::lattice::lattice_geometry g;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-jitter * a, jitter * a);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector3d> site;
  for (int z = 0; z <= 2 * cells; ++z)
    for (int y = 0; y <= cells; ++y)
      for (int x = 0; x <= cells; ++x)
        for (const auto& b : basis) {
          const Eigen::Vector3d p = a * Eigen::Vector3d(x + b[0], y + b[1], z + b[2]);
          if (p.x() > cells * a + 1e-12 || p.y() > cells * a + 1e-12 || p.z() > 2 * cells * a + 1e-12) continue;
          site.push_back(p);
        }
  const double neighbour = a / std::sqrt(2.0);
  for (std::size_t i = 0; i < site.size(); ++i)
    for (std::size_t j = i + 1; j < site.size(); ++j)
      if ((site[i] - site[j]).norm() < 1.01 * neighbour)
        g.beams.push_back({int(i), int(j), 0.5 * neighbour * neighbour, 0.3 * neighbour});
  for (const auto& p : site) {
    g.position.push_back(turn * (p + Eigen::Vector3d(u(rng), u(rng), u(rng))));
    g.radius.push_back(0.5 * neighbour);
  }
  g.min_distance = 0.25 * a;  // the bottom and top planes only (planes a / 2 apart)
  g.section_area = cells * a * cells * a;
  return g;
}
}  // namespace

TEST_CASE("calibration on a host's own lattice (lattice_geometry, no builder)") {
  const auto g = fcc_host(3, 2e-3, 0.05, 0.0);
  // The face-centred cubic lattice contracts (nu_M > 0, unlike the cubic one),
  // less as its beams thicken: a target of 0.2 is bracketed.
  const double nu_thin = dbm::lattice::elastic_tension(g, 1e11, 0.3, 0.2).nu_macro;
  const double nu_thick = dbm::lattice::elastic_tension(g, 1e11, 0.3, 1.2).nu_macro;
  CHECK(nu_thin > 0.2);
  CHECK(nu_thick < 0.2);
  const auto c = dbm::lattice::calibrate_elastic(g, 39.4e9, 0.2, 0.3);
  const auto r = dbm::lattice::elastic_tension(g, c.E_mu, 0.3, c.r_mu);
  DBM_CHECK_CLOSE(r.E_macro, 39.4e9, 1e-6, 0);
  DBM_CHECK_CLOSE(r.nu_macro, 0.2, 0, 2e-4);

  // The same lattice turned about the loading axis: same response (the test's
  // rigid-motion constraints pick other elements, which changes nothing).
  const auto t = fcc_host(3, 2e-3, 0.05, 0.7);
  const auto rt = dbm::lattice::elastic_tension(t, c.E_mu, 0.3, c.r_mu);
  DBM_CHECK_CLOSE(rt.E_macro, r.E_macro, 1e-6, 0);
  DBM_CHECK_CLOSE(rt.nu_macro, r.nu_macro, 0, 1e-6);

  // Each beam's own radius (r_mu < 0, the default): 0.3 x the neighbour distance is r_mu 0.6.
  const auto own = dbm::lattice::elastic_tension(g, 1e11, 0.3);
  const auto mu = dbm::lattice::elastic_tension(g, 1e11, 0.3, 0.6);
  DBM_CHECK_CLOSE(own.E_macro, mu.E_macro, 1e-12, 0);
}

TEST_CASE("a host's lattice the static test cannot read is refused by name") {
  const auto good = fcc_host(2, 2e-3, 0.0, 0.0);
  auto refused = [&](auto&& spoil) {
    auto g = good;
    spoil(g);
    CHECK_THROWS_AS(dbm::lattice::elastic_tension(g, 1e11, 0.3, 0.6), dbm::parameter_error);
  };
  refused([](auto& g) { g.beams[3].j = int(g.position.size()); });  // out of range
  refused([](auto& g) { g.beams[3].i = -1; });
  refused([](auto& g) { g.beams[3].j = g.beams[3].i; });  // a beam from an element to itself
  refused([](auto& g) { g.radius.pop_back(); });           // radii not one per element
  refused([](auto& g) { g.radius[g.beams[0].i] = -g.radius[g.beams[0].j]; });  // beam radius 0
  refused([](auto& g) { g.position[5].x() = std::nan(""); });
  refused([](auto& g) { g.section_area = 0; });
  refused([](auto& g) { g.min_distance = -1; });
  // r_mu = 0 reads the element radii and gives zero beam radii: refused, not read
  // out of range when the radii are missing.
  auto z = good;
  z.radius.clear();
  CHECK_THROWS_AS(dbm::lattice::elastic_tension(z, 1e11, 0.3, 0.0), dbm::parameter_error);
  // Each beam's own radius, when r_mu < 0 (the default).
  auto g = good;
  g.beams[2].radius = 0;
  CHECK_THROWS_AS(dbm::lattice::elastic_tension(g, 1e11, 0.3), dbm::parameter_error);
  CHECK_NOTHROW(dbm::lattice::elastic_tension(g, 1e11, 0.3, 0.6));  // not read then
  // The message names the quantity.
  auto h = good;
  h.beams[4].j = 99999;
  try {
    dbm::lattice::elastic_tension(h, 1e11, 0.3, 0.6);
    CHECK(false);
  } catch (const dbm::parameter_error& e) {
    CHECK(std::string(e.what()).find("beam 4 element index") != std::string::npos);
  }
}
