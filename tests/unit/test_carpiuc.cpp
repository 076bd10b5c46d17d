// The Carpiuc notched plates of paper section 4 at a quick size
// (include/dbm/verify/carpiuc_test.hpp, the code of the carpiuc program), the
// built-in loading paths: the crack initiates in the weakened zone of the
// notch corner (and, for the double notch, at the right notch first); the
// shear reversal turns the damaged band; with closure the closed crack of the
// double notch carries compression, markedly more than without.  Also the
// loading-path reader's refusals.  Bands are measured values with margins
// (docs/verification.md, "Mixed-mode notched plates").  Run with -s for the
// measured values.
//
// Under AddressSanitizer (minutes per run at -O1) only the reader's checks run.
#ifdef DBM_TEST_HAVE_SPECIMEN
#include <dbm/verify/carpiuc_test.hpp>

#include "support.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#if defined(__SANITIZE_ADDRESS__)
#define DBM_CARPIUC_TESTS_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DBM_CARPIUC_TESTS_SANITIZED 1
#endif
#endif

namespace {

namespace ex = dbm::verify;

std::string write_file(const std::string& name, const std::string& text) {
  const std::string p = "carpiuc_test_" + name + ".csv";
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST_CASE("loading path CSV: read, interpolated, and refused when malformed") {
  const std::string head = "time_s,bottom_uy_m,bottom_uz_m,bottom_rx_rad,top_uy_m,top_uz_m,top_rx_rad\n";
  const auto good = write_file("good", head + "1,0,0,0,2e-6,4e-6,1e-4\n2,0,0,0,0,8e-6,0\n");
  const auto p = ex::read_loading_csv(good, 1e-3);  // a zero row is put at t = 0
  REQUIRE(p.time.size() == 3);
  CHECK(p.time[1] == doctest::Approx(1e-3));
  const auto m = p.at(true, 0.5e-3);
  CHECK(m.uy == doctest::Approx(1e-6));
  CHECK(m.uz == doctest::Approx(2e-6));
  CHECK(m.rx == doctest::Approx(5e-5));
  CHECK(p.rate(true, 1.5e-3).uz == doctest::Approx(4e-6 / 1e-3));
  CHECK(p.rate(true, 3e-3).uz == 0);  // past the end: at rest
  CHECK_THROWS_WITH_AS(ex::read_loading_csv(write_file("nocol", "time_s,top_uz_m\n0,0\n")),
                       doctest::Contains("bottom_uy_m"), std::runtime_error);
  CHECK_THROWS_WITH_AS(ex::read_loading_csv(write_file("nan", head + "1,0,0,0,nan,0,0\n")),
                       doctest::Contains("line 2"), std::runtime_error);
  CHECK_THROWS_WITH_AS(ex::read_loading_csv(write_file("text", head + "1,0,0,0,abc,0,0\n")),
                       doctest::Contains("not a finite number"), std::runtime_error);
  CHECK_THROWS_WITH_AS(ex::read_loading_csv(write_file("order", head + "2,0,0,0,0,0,0\n1,0,0,0,0,0,0\n")),
                       doctest::Contains("increase"), std::runtime_error);
  CHECK_THROWS_WITH_AS(ex::read_loading_csv(write_file("start", head + "0,0,0,0,1e-6,0,0\n1,0,0,0,0,0,0\n")),
                       doctest::Contains("start from 0"), std::runtime_error);
  CHECK_THROWS_AS(ex::read_loading_csv("no_such_file.csv"), std::runtime_error);
  CHECK_THROWS_AS(ex::read_loading_csv(good, -1.0), std::invalid_argument);
  // What write_loading_csv writes (the carpiuc program's loading.csv) reads back.
  const auto built = ex::builtin_path(ex::notch_kind::double_notch, 44e-6, 6e-3);
  ex::write_loading_csv("carpiuc_test_written.csv", built);
  const auto back = ex::read_loading_csv("carpiuc_test_written.csv");
  REQUIRE(back.time.size() == built.time.size());
  for (std::size_t k = 0; k < built.time.size(); ++k) {
    CHECK(back.time[k] == doctest::Approx(built.time[k]).epsilon(1e-15));
    CHECK(back.top[k].uz == doctest::Approx(built.top[k].uz).epsilon(1e-15));
    CHECK(back.top[k].rx == doctest::Approx(built.top[k].rx).epsilon(1e-15));
  }
  for (const char* n : {"good", "nocol", "nan", "text", "order", "start", "written"})
    std::remove(("carpiuc_test_" + std::string(n) + ".csv").c_str());
}

TEST_CASE("F_D on a beam needs effect::damage_factor, and lies in [0, 1]") {
  ex::carpiuc_options o;
  o.elements = 300;
  const auto plate = ex::build_carpiuc_plate(o);
  dbm::lattice::material m{4e10, 0.3, dbm::make_damage_parameters(114.6, 2.2e-4, 8.0)};
  m.snap_back = dbm::lattice::snap_back_policy::raise_energy;
  auto half = [](int, const dbm::lattice::beam_damage& d) {
    auto e = d;
    e.factor = 0.5;
    return e;
  };
  CHECK_THROWS_WITH_AS((dbm::lattice::integrator<double, dbm::model<dbm::effect::all | dbm::effect::planar>>(
                           plate.s, m, 0.1, half)),
                       doctest::Contains("damage_factor"), dbm::parameter_error);
  auto bad = [](int, const dbm::lattice::beam_damage& d) {
    auto e = d;
    e.factor = 1.5;
    return e;
  };
  CHECK_THROWS_AS((dbm::lattice::integrator<double, ex::carpiuc_model>(plate.s, m, 0.1, bad)),
                  dbm::parameter_error);
  // F_D = 0 everywhere: a plate pulled far past its strength stays undamaged.
  auto none = [](int, const dbm::lattice::beam_damage& d) {
    auto e = d;
    e.factor = 0;
    return e;
  };
  dbm::lattice::integrator<double, ex::carpiuc_model> lat(plate.s, m, 0.1, none);
  std::vector<int> top;
  for (int i = 0; i < plate.s.element_count(); ++i)
    if (plate.s.position[i].z() > 0.2 - plate.s.min_distance) top.push_back(i);
  const int g = lat.add_group("top", top);
  lat.impose_velocity(g, dbm::lattice::dof::z, 1.0);  // 1 m/s
  lat.run(long(1e-4 / lat.dt()));                     // 0.1 mm: 2.5 eps_e over the height
  double D_max = 0;
  for (const auto& b : lat.beams()) D_max = std::max(D_max, double(b.damage.damage()));
  CHECK(D_max == 0);
}

#ifndef DBM_CARPIUC_TESTS_SANITIZED
namespace {
ex::carpiuc_result run(ex::notch_kind n, int elements, bool closure) {
  ex::carpiuc_options o;
  o.notch = n;
  o.elements = elements;
  o.samples = 400;
  const auto plate = ex::build_carpiuc_plate(o);
  const auto path = ex::builtin_path(n, o.eps_e * 0.2, o.duration);
  return closure ? ex::run_carpiuc<ex::carpiuc_model>(o, plate, path)
                 : ex::run_carpiuc<ex::carpiuc_model_without_closure>(o, plate, path);
}
}  // namespace

TEST_CASE("single notch: initiation in the weakened zone, the shear reversal turns the band") {
  const auto r = run(ex::notch_kind::single, 1500, true);
  MESSAGE("initiation at y " << r.initiation.y() << ", z " << r.initiation.z() << ", "
                             << r.initiation_distance << " m from the weakened corner; bands "
                             << r.stages[0].band_angle_deg << ", " << r.stages[1].band_angle_deg
                             << " deg; peak F_z " << r.peak_F_z << " N; " << r.raised_beams << " raised");
  REQUIRE(r.initiation_time >= 0);
  CHECK(r.initiation_distance < r.weak_radius);
  REQUIRE(r.stages.size() == 4);
  CHECK(r.stages[0].new_damaged >= 20);  // a crack, not a beam or two
  CHECK(r.stages[1].new_damaged >= 10);
  // The band of stage b (shear reversed) is turned from stage a's: measured 21 deg.
  CHECK(std::abs(r.stages[1].band_angle_deg - r.stages[0].band_angle_deg) > 10);
  // A peak, then softening: the force falls well below it by the end of stage b.
  double F_b = 0;
  for (const auto& p : r.curve)
    if (p.time <= r.stages[1].time) F_b = p.F_z;
  CHECK(F_b < 0.5 * r.peak_F_z);
}

TEST_CASE("double notch: right notch first; with closure the closed crack carries compression") {
  const auto with = run(ex::notch_kind::double_notch, 800, true);
  const auto without = run(ex::notch_kind::double_notch, 800, false);
  MESSAGE("initiation at y " << with.initiation.y() << "; crack force at b: with closure "
                             << with.stages[1].crack_axial_force << " N, without "
                             << without.stages[1].crack_axial_force << " N; min F_z " << with.min_F_z
                             << " / " << without.min_F_z << " N");
  REQUIRE(with.initiation_time >= 0);
  CHECK(with.initiation.y() > 0.1);  // the right notch
  CHECK(with.initiation_distance < with.weak_radius);
  // Stage b (unloaded into compression): the damaged beams carry compression,
  // with closure about 4 times more (measured -30.9 and -7.7 kN).
  CHECK(with.stages[1].crack_axial_force < 0);
  CHECK(with.stages[1].crack_axial_force < 2 * without.stages[1].crack_axial_force);
  CHECK(with.min_F_z < without.min_F_z);
}
#endif

#endif  // DBM_TEST_HAVE_SPECIMEN
