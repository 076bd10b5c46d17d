// Static elastic response and calibration (docs/model.md section 8.5, paper 3.1).
#include <dbm/lattice/elastic.hpp>
#include <dbm/lattice/integrator.hpp>

#include "grid_lattice.hpp"
#include "support.hpp"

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
