// Lattice diagnostics and the Voronoi lattice's options (dbm/lattice/specimen.hpp):
// diagnose() on a lattice small enough to check by hand, its invariants on built
// lattices (coordination, the projected crossing faces), drop_faces (0 changes
// nothing, theta > 0 removes exactly the faces below theta x the mean and
// nothing else), the fracture-energy scaling and its snap-back check, and the
// refusal of bad options.
#ifdef DBM_TEST_HAVE_SPECIMEN
#include <dbm/lattice/integrator.hpp>
#include <dbm/lattice/specimen.hpp>

#include "support.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace {

using namespace dbm::lattice;

constexpr double pi = 3.141592653589793238462643383279502884;
const cylinder paper_cylinder{0.035, 0.070};

specimen_options with(int elements, std::uint64_t seed = 1, double drop = 0) {
  specimen_options o;
  o.elements = elements;
  o.seed = seed;
  o.drop_faces = drop;
  return o;
}

using dbm_test::rejected;

bool same_double(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_beam(const beam_site& x, const beam_site& y) {
  return x.i == y.i && x.j == y.j && same_double(x.A_voronoi, y.A_voronoi) && same_double(x.radius, y.radius) &&
         same_double(x.length, y.length);
}

template <class V>
bool same_array(const V& a, const V& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

bool same_elements(const specimen& a, const specimen& b) {
  return same_array(a.position, b.position) && same_array(a.volume, b.volume) && same_array(a.mass, b.mass) &&
         same_array(a.radius, b.radius) && same_array(a.inertia, b.inertia) &&
         same_double(a.min_distance, b.min_distance);
}

// Three elements in the box [0, 2] x [0, 1] x [0, 1]; beam radii chosen so that
// A = pi r^2 is 0.5, 0.1 and 0.25:
//   beam 0-1: A_voronoi 1,    A 0.5,  L0 1             (crosses x = 1)
//   beam 0-2: A_voronoi 0.01, A 0.1,  L0 sqrt(1.25)    (crosses x = 1 and z = 0.5)
//   beam 1-2: A_voronoi 0.5,  A 0.25, L0 0.5           (crosses z = 0.5)
specimen three_elements() {
  specimen s;
  s.shape = specimen::kind::prism;
  s.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 1, 1));
  s.position = {{0.5, 0.5, 0.3}, {1.5, 0.5, 0.3}, {1.5, 0.5, 0.8}};
  s.volume = {0.5, 0.75, 0.75};
  s.mass = {1, 1, 1};
  s.radius = {0.5, 0.5, 0.5};
  s.inertia = {1, 1, 1};
  s.min_distance = 0.5;
  const auto r = [](double A) { return std::sqrt(A / pi); };
  s.beams = {{0, 1, 1.0, r(0.5), 1.0}, {0, 2, 0.01, r(0.1), std::sqrt(1.25)}, {1, 2, 0.5, r(0.25), 0.5}};
  return s;
}

const plane_sum& plane(const lattice_diagnostics& g, int axis, double fraction) {
  for (const plane_sum& p : g.planes)
    if (p.axis == axis && p.min_face_fraction == fraction) return p;
  FAIL("no plane sum for axis " << axis << " and fraction " << fraction);
  return g.planes.front();
}

}  // namespace

TEST_CASE("diagnostics of a three-element lattice, by hand") {
  const specimen s = three_elements();
  const lattice_diagnostics g = diagnose(s);
  CHECK(g.elements == 3);
  CHECK(g.beams == 3);
  CHECK(g.mean_coordination == 2.0);
  CHECK(g.min_coordination == 2);
  CHECK(g.max_coordination == 2);
  // No mean_face recorded: the mean of the beams' faces.
  DBM_CHECK_CLOSE(g.mean_face, 1.51 / 3, 1e-15, 0);

  // q = 0.5, 10, 0.5: sorted 0.5, 0.5, 10; p90 at rank 1.8, p99 at 1.98.
  DBM_CHECK_CLOSE(g.q.median, 0.5, 1e-14, 0);
  DBM_CHECK_CLOSE(g.q.p90, 0.5 + 0.8 * 9.5, 1e-14, 0);
  DBM_CHECK_CLOSE(g.q.p99, 0.5 + 0.98 * 9.5, 1e-14, 0);
  DBM_CHECK_CLOSE(g.q.max, 10, 1e-14, 0);
  DBM_CHECK_CLOSE(g.q.min, 0.5, 1e-14, 0);
  DBM_CHECK_CLOSE(g.q.mean, 11.0 / 3, 1e-14, 0);
  // L0 / d = 2, sqrt(1.25) / 0.5, 1.
  DBM_CHECK_CLOSE(g.length_ratio.median, 2, 1e-15, 0);
  DBM_CHECK_CLOSE(g.length_ratio.max, std::sqrt(1.25) / 0.5, 1e-15, 0);
  DBM_CHECK_CLOSE(g.length_ratio.min, 1, 1e-15, 0);
  DBM_CHECK_CLOSE(g.face_ratio.min, 0.01 / (1.51 / 3), 1e-14, 0);

  // Faces below 0.01, 0.05, 0.2 x 0.5033: none, the 0.01 face, the 0.01 face.
  REQUIRE(g.small.size() == 3);
  CHECK(g.small[0].count == 0);
  CHECK(g.small[1].count == 1);
  CHECK(g.small[2].count == 1);
  DBM_CHECK_CLOSE(g.small[1].share, 1.0 / 3, 1e-15, 0);
  // q above 1, 10, 1e4: the q = 10 beam is not above 10.
  REQUIRE(g.large_q.size() == 3);
  CHECK(g.large_q[0].count == 1);
  CHECK(g.large_q[1].count == 0);
  CHECK(g.large_q[2].count == 0);

  // Plane x = 1 (section 1 x 1): beams 0-1 and 0-2.
  const plane_sum& x = plane(g, 0, 0.0);
  CHECK(x.position == 1.0);
  CHECK(x.A_section == 1.0);
  CHECK(x.beams == 2);
  DBM_CHECK_CLOSE(x.S_eq8, 0.5 * 0.5 / 1.0 + 0.1 * 0.1 / 0.01, 1e-14, 0);
  DBM_CHECK_CLOSE(x.S_voronoi_face, 1.01, 1e-14, 0);
  DBM_CHECK_CLOSE(x.projected, 1.0 + 0.01 / std::sqrt(1.25), 1e-14, 0);
  DBM_CHECK_CLOSE(x.beam_section, 0.6, 1e-14, 0);
  // Averaged over the planes normal to x: sum w |dx| / V, V = 2, |dx| = 1, 1, 0.
  DBM_CHECK_CLOSE(x.S_eq8_averaged, (0.25 + 1.0) / 2, 1e-14, 0);
  DBM_CHECK_CLOSE(x.S_voronoi_face_averaged, 1.01 / 2, 1e-14, 0);
  // Faces >= 0.05 x mean: the 0.01 face goes.
  const plane_sum& x5 = plane(g, 0, 0.05);
  CHECK(x5.beams == 1);
  DBM_CHECK_CLOSE(x5.S_eq8, 0.25, 1e-14, 0);
  DBM_CHECK_CLOSE(x5.S_voronoi_face, 1.0, 1e-14, 0);

  // Plane z = 0.5 (section 2 x 1): beams 0-2 and 1-2.
  const plane_sum& z = plane(g, 2, 0.0);
  CHECK(z.A_section == 2.0);
  CHECK(z.beams == 2);
  DBM_CHECK_CLOSE(z.S_eq8, (1.0 + 0.25 * 0.25 / 0.5) / 2, 1e-14, 0);
  DBM_CHECK_CLOSE(z.S_voronoi_face, 0.51 / 2, 1e-14, 0);
  DBM_CHECK_CLOSE(z.projected, (0.01 * 0.5 / std::sqrt(1.25) + 0.5) / 2, 1e-14, 0);
  DBM_CHECK_CLOSE(z.S_eq8_averaged, (1.0 * 0.5 + 0.125 * 0.5) / 2, 1e-14, 0);
  // Plane y = 0.5: every centre is on it, no beam crosses.
  CHECK(plane(g, 1, 0.0).beams == 0);
  CHECK(plane(g, 1, 0.0).S_eq8 == 0.0);

  // A recorded mean face is the reference of the fractions: 0.2 x 0.06 = 0.012
  // makes the 0.01 face small, 0.05 x 0.06 = 0.003 does not.
  specimen t = s;
  t.mean_face = 0.06;
  const lattice_diagnostics h = diagnose(t);
  CHECK(h.mean_face == 0.06);
  CHECK(h.small[1].count == 0);
  CHECK(h.small[2].count == 1);
}

TEST_CASE("diagnostics of built lattices: coordination, and the crossing faces cover the section") {
  SUBCASE("prism: the faces between the two sides project exactly onto the section") {
    const specimen s = build_specimen(prism{0.05, 0.04, 0.06}, with(1500, 3));
    const lattice_diagnostics g = diagnose(s);
    CHECK(g.beams == s.beam_count());
    std::vector<int> degree(static_cast<std::size_t>(s.element_count()), 0);
    for (const auto& b : s.beams) ++degree[b.i], ++degree[b.j];
    CHECK(g.mean_coordination == 2.0 * s.beam_count() / s.element_count());
    CHECK(g.min_coordination == *std::min_element(degree.begin(), degree.end()));
    CHECK(g.max_coordination == *std::max_element(degree.begin(), degree.end()));
    CHECK(g.mean_face == s.mean_face);
    CHECK(g.length_ratio.min >= 1.0);  // no two centres closer than d
    // Divergence theorem on the union of the cells below the plane: the faces it
    // shares with the cells above, projected, are the section.
    for (int axis = 0; axis < 3; ++axis) {
      CAPTURE(axis);
      const plane_sum& p = plane(g, axis, 0.0);
      DBM_CHECK_CLOSE(p.projected, 1.0, 1e-9, 0);
      CHECK(p.S_voronoi_face > 1.0);  // the faces are inclined
      CHECK(plane(g, axis, 0.2).projected < p.projected);
      CHECK(plane(g, axis, 0.2).S_eq8 < plane(g, axis, 0.05).S_eq8);
    }
    DBM_CHECK_CLOSE(plane(g, 2, 0.0).A_section, 0.05 * 0.04, 1e-15, 0);
    DBM_CHECK_CLOSE(plane(g, 0, 0.0).A_section, 0.04 * 0.06, 1e-15, 0);
  }
  SUBCASE("cylinder: normal to the axis, the 1024-gon's section") {
    specimen_options o = with(1700, 1);
    o.r_mu = 0.4286;
    const specimen s = build_specimen(paper_cylinder, o);
    const lattice_diagnostics g = diagnose(s);
    const double gon = 1024 / pi * std::tan(pi / 1024);  // 1024-gon / circle
    DBM_CHECK_CLOSE(plane(g, 2, 0.0).projected, gon, 1e-9, 0);
    DBM_CHECK_CLOSE(plane(g, 2, 0.0).A_section, pi * 0.035 * 0.035, 1e-15, 0);
    DBM_CHECK_CLOSE(plane(g, 0, 0.0).A_section, 0.070 * 0.070, 1e-15, 0);
    CHECK(g.q.max > 1e4);  // faces far below the mean (docs/lattice.md)
    CHECK(g.face_ratio.min < 1e-6);
  }
  SUBCASE("plate: the notch is not material of the mid-height plane") {
    const plate p{0.2, 0.2, 0.05, {{0.0, 0.025, 0.0975, 0.1025}}};
    const specimen s = build_specimen(p, with(2000, 1));
    DBM_CHECK_CLOSE(mid_plane_area(s, 2), 0.05 * (0.2 - 0.025), 1e-14, 0);
    DBM_CHECK_CLOSE(mid_plane_area(s, 1), 0.05 * 0.2, 1e-14, 0);
    DBM_CHECK_CLOSE(mid_plane_area(s, 0), 0.2 * 0.2 - 0.025 * 0.005, 1e-14, 0);
    const lattice_diagnostics g = diagnose(s);
    CHECK(plane(g, 0, 0.0).beams == 0);  // one layer at x = thickness / 2
    CHECK(plane(g, 2, 0.0).beams > 0);
  }
}

TEST_CASE("drop_faces: 0 is the full lattice; theta > 0 removes the faces below theta x mean, only them") {
  const specimen full = build_specimen(paper_cylinder, with(1700, 2));
  specimen_options zero = with(1700, 2);
  zero.drop_faces = 0.0;
  const specimen same = build_specimen(paper_cylinder, zero);
  CHECK(same_elements(full, same));
  REQUIRE(same.beams.size() == full.beams.size());
  bool beams_same = true;
  for (std::size_t k = 0; k < full.beams.size(); ++k) beams_same = beams_same && same_beam(full.beams[k], same.beams[k]);
  CHECK(beams_same);
  CHECK(full.dropped_faces == 0);
  double face_sum = 0;
  for (const auto& b : full.beams) face_sum += b.A_voronoi;
  DBM_CHECK_CLOSE(full.mean_face, face_sum / full.beam_count(), 1e-14, 0);

  for (double theta : {0.01, 0.05, 0.2}) {
    CAPTURE(theta);
    const specimen cut = build_specimen(paper_cylinder, with(1700, 2, theta));
    CHECK(same_elements(full, cut));
    CHECK(same_double(cut.mean_face, full.mean_face));
    CHECK(cut.drop_faces == theta);
    // The kept beams: exactly the full lattice's with A_voronoi >= theta x mean, in order.
    std::vector<beam_site> expected;
    for (const auto& b : full.beams)
      if (!(b.A_voronoi < theta * full.mean_face)) expected.push_back(b);
    REQUIRE(cut.beams.size() == expected.size());
    bool kept_same = true;
    for (std::size_t k = 0; k < expected.size(); ++k) kept_same = kept_same && same_beam(cut.beams[k], expected[k]);
    CHECK(kept_same);
    CHECK(cut.dropped_faces == full.beam_count() - cut.beam_count());
    CHECK(cut.dropped_faces > 0);
    // The diagnostics of the cut lattice count no face below theta x mean.
    diagnostics_options o;
    o.face_fractions = {theta};
    CHECK(diagnose(cut, o).small[0].count == 0);
    CHECK(diagnose(full, o).small[0].count == cut.dropped_faces);
  }
}

TEST_CASE("fracture-energy scaling: the kernel's G_f,I* and the snap-back count") {
  specimen_options o = with(1700, 1);
  o.r_mu = 0.4286;
  o.fracture_energy = energy_scaling::voronoi_face;
  const specimen s = build_specimen(paper_cylinder, o);
  CHECK(s.fracture_energy == energy_scaling::voronoi_face);
  CHECK(std::string(to_string(s.fracture_energy)) == "voronoi_face");
  const double E = 100.3e9, nu = 0.3;
  const auto d = dbm::make_damage_parameters(50.0, 8e-5, 8.0);
  int snap[2] = {0, 0};
  double worst = 0;
  for (int k = 0; k < s.beam_count(); ++k) {
    const beam_site& b = s.beams[static_cast<std::size_t>(k)];
    const double A = pi * b.radius * b.radius;
    CHECK(fracture_energy_factor(b, energy_scaling::eq8) == 1.0);
    const double f = fracture_energy_factor(s, k);
    DBM_CHECK_CLOSE(f, (b.A_voronoi / A) * (b.A_voronoi / A), 1e-15, 0);
    // The kernel's G_f,I* with the beam's material energy f G_f,I.
    const dbm::beam_section<double> sec{b.length, b.radius, E, nu, b.A_voronoi};
    const auto scaled = dbm::make_damage_parameters(50.0 * f, 8e-5, 8.0);
    const auto c = dbm::detail::constants_of(sec, scaled, dbm::shear_stiffness_form::euler_bernoulli);
    worst = std::max(worst, std::fabs(c.G_f_I / (b.A_voronoi / A * 50.0) - 1));
    const double G_min = dbm::minimum_fracture_energy(sec, d);
    snap[0] += !(50.0 > G_min);
    snap[1] += !(50.0 * f > G_min);
  }
  CHECK(worst < 1e-14);
  // The integrator applies its snap-back test to the per-beam energy: it raises
  // exactly the beams counted here (beam lengths: the centres' distance, as here).
  material m{E, nu, d};
  m.snap_back = snap_back_policy::raise_energy;
  const beam_damage_map per_beam = [&](int k, const beam_damage& def) {
    beam_damage own = def;
    own.damage.G_f_I *= fracture_energy_factor(s, k);
    return own;
  };
  const integrator<double, dbm::model<dbm::effect::none>> scaled(s, m, 0.1, per_beam);
  const integrator<double, dbm::model<dbm::effect::none>> paper(s, m, 0.1);
  INFO("snap-back: eq8 " << snap[0] << ", voronoi_face " << snap[1]);
  CHECK(scaled.raised_beams() == snap[1]);
  CHECK(paper.raised_beams() == snap[0]);
  // Under voronoi_face the small faces are the ones that snap back (q large).
  CHECK(snap[1] > snap[0]);
}

TEST_CASE("bad options and bad lattices are refused with the parameter named") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double theta : {-0.1, -1e-300, 1.0, 1.5, nan, inf}) {
    CAPTURE(theta);
    std::string message;
    CHECK(rejected([&] { build_specimen(paper_cylinder, with(200, 1, theta)); }, &message) == "drop_faces");
    CHECK(message.find("[0, 1)") != std::string::npos);
  }
  // An element all of whose faces are small: corner cells of a 2D plate have two or
  // three faces. At theta 0.9, 15 of the seeds 1 to 60 leave one without a beam.
  {
    int refused = 0;
    std::string message;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const plate square{0.1, 0.1, 0.015, {}};
      CHECK(rejected([&] { build_specimen(square, with(100, seed)); }).empty());
      const std::string name = rejected([&] { build_specimen(square, with(100, seed, 0.9)); }, &message);
      if (!name.empty()) {
        CHECK(name == "drop_faces");
        CAPTURE(message);
        CHECK(message.find("without any beam") != std::string::npos);
        ++refused;
      }
    }
    CHECK(refused >= 1);
  }
  specimen_options bad = with(200);
  bad.fracture_energy = static_cast<energy_scaling>(7);
  CHECK(rejected([&] { build_specimen(paper_cylinder, bad); }) == "fracture_energy");

  specimen s = three_elements();
  diagnostics_options o;
  o.face_fractions = {-0.5};
  CHECK(rejected([&] { diagnose(s, o); }) == "face_fractions");
  o = {};
  o.plane_face_fractions = {nan};
  CHECK(rejected([&] { diagnose(s, o); }) == "plane_face_fractions");
  o = {};
  o.q_thresholds = {0};
  CHECK(rejected([&] { diagnose(s, o); }) == "q_thresholds");
  specimen t = s;
  t.min_distance = 0;
  CHECK(rejected([&] { diagnose(t); }) == "min_distance");
  t = s;
  t.beams[1].A_voronoi = 0;
  CHECK(rejected([&] { diagnose(t); }) == "A_voronoi");
  t = s;
  t.beams.clear();
  CHECK(rejected([&] { diagnose(t); }) == "beams");
  CHECK(rejected([&] { diagnose(specimen{}); }) == "elements");
  CHECK(rejected([&] { mid_plane_area(s, 3); }) == "axis");
}
#endif  // DBM_TEST_HAVE_SPECIMEN
