// The packed-sphere lattice (specimen_options::lattice = lattice_kind::packed_spheres,
// docs/lattice.md): no two spheres overlap, every sphere lies inside the shape,
// the solid fraction is the target's, every beam joins a pair in contact (or
// bonds a rattler), the radical cells fill the shape and every cell holds its
// sphere's contacts, reproducibility, and the refusals.
#ifdef DBM_TEST_HAVE_SPECIMEN
#include <dbm/lattice/specimen.hpp>

#include "support.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace {

using namespace dbm::lattice;

constexpr double pi = 3.141592653589793238462643383279502884;

specimen_options packed(int elements, std::uint64_t seed = 1) {
  specimen_options o;
  o.elements = elements;
  o.seed = seed;
  o.lattice = lattice_kind::packed_spheres;
  return o;
}

using dbm_test::rejected;

// Every property the builder promises, from the definitions.
void check_packing(const specimen& s, const specimen_options& o, double shape_volume,
                   const std::function<bool(const Eigen::Vector3d&, double)>& inside) {
  const int n = s.element_count();
  REQUIRE(n == o.elements);
  CHECK(s.lattice == lattice_kind::packed_spheres);

  // No overlap (all pairs), closest pair = min_distance, spheres inside the shape.
  double closest = 1e300, worst_overlap = 0, R_mean = 0;
  for (int i = 0; i < n; ++i) {
    R_mean += s.radius[static_cast<std::size_t>(i)] / n;
    for (int j = i + 1; j < n; ++j) {
      const double d = (s.position[static_cast<std::size_t>(j)] - s.position[static_cast<std::size_t>(i)]).norm();
      closest = std::min(closest, d);
      worst_overlap = std::max(worst_overlap, s.radius[static_cast<std::size_t>(i)] +
                                                  s.radius[static_cast<std::size_t>(j)] - d);
    }
  }
  CHECK(worst_overlap <= 0);
  CHECK(s.min_distance == closest);
  bool all_inside = true;
  for (int i = 0; i < n; ++i)
    all_inside = all_inside && inside(s.position[static_cast<std::size_t>(i)], s.radius[static_cast<std::size_t>(i)]);
  CHECK(all_inside);

  // Radii within the spread of the mean; the solid fraction is the target's.
  double solid = 0, R_min = 1e300, R_max = 0;
  for (double R : s.radius) {
    solid += 4.0 / 3.0 * pi * R * R * R;
    R_min = std::min(R_min, R);
    R_max = std::max(R_max, R);
  }
  DBM_CHECK_CLOSE(solid / shape_volume, o.packing.solid_fraction, 1e-12, 0);
  DBM_CHECK_CLOSE(s.solid_fraction, o.packing.solid_fraction, 1e-12, 0);
  CHECK(R_max / R_min <= (1 + o.packing.radius_spread) / (1 - o.packing.radius_spread) * (1 + 1e-12));

  // Beams: sorted pairs in contact within the gap, except one per bonded rattler;
  // faces positive; beam radius r_mu (R_i + R_j) / 2; every element has a beam.
  const double gap_max = o.packing.contact_gap * R_mean;
  int beyond_gap = 0;
  bool sorted = true, faces = true, radii = true;
  std::vector<int> degree(static_cast<std::size_t>(n), 0);
  for (std::size_t k = 0; k < s.beams.size(); ++k) {
    const beam_site& b = s.beams[k];
    const double gap = b.length - s.radius[static_cast<std::size_t>(b.i)] - s.radius[static_cast<std::size_t>(b.j)];
    if (gap > gap_max * (1 + 1e-12)) ++beyond_gap;
    if (k > 0) {
      const beam_site& p = s.beams[k - 1];
      sorted = sorted && (p.i < b.i || (p.i == b.i && p.j < b.j));
    }
    faces = faces && b.A_voronoi > 0;
    const double r = o.r_mu * 0.5 * (s.radius[static_cast<std::size_t>(b.i)] + s.radius[static_cast<std::size_t>(b.j)]);
    radii = radii && std::fabs(b.radius - r) <= 1e-15 * r;
    ++degree[static_cast<std::size_t>(b.i)];
    ++degree[static_cast<std::size_t>(b.j)];
  }
  CHECK(sorted);
  CHECK(faces);
  CHECK(radii);
  CHECK(beyond_gap == s.rattlers);
  CHECK(*std::min_element(degree.begin(), degree.end()) >= 1);

  // The radical cells fill the shape (the cylinder's 1024-gon: 3.1e-6 more), and
  // each holds its sphere (volume at least the sphere's); mass = density x cell.
  double cells = 0;
  bool holds = true, masses = true;
  for (int i = 0; i < n; ++i) {
    const std::size_t q = static_cast<std::size_t>(i);
    cells += s.volume[q];
    holds = holds && s.volume[q] >= 4.0 / 3.0 * pi * s.radius[q] * s.radius[q] * s.radius[q];
    masses = masses && s.mass[q] == o.density * s.volume[q];
  }
  DBM_CHECK_CLOSE(cells, shape_volume, 0, 4e-6 * shape_volume);
  CHECK(holds);
  CHECK(masses);
}

}  // namespace

TEST_CASE("packed spheres in the cylinder of paper 3.2 (1700 elements): contacts, fraction, cells") {
  const specimen_options o = packed(1700);
  const cylinder c{0.035, 0.070};
  const specimen s = build_specimen(c, o);
  check_packing(s, o, pi * c.radius * c.radius * c.length, [&](const Eigen::Vector3d& p, double R) {
    return std::hypot(p.x(), p.y()) <= c.radius - R + 1e-15 && p.z() >= R - 1e-15 && p.z() <= c.length - R + 1e-15;
  });
  // GranOO-like coordination with the default contact gap (docs/lattice.md: 6.2).
  INFO("coordination " << s.mean_coordination() << ", sweeps " << s.packing_iterations << ", rattlers "
                       << s.rattlers << ", bulk fraction " << s.bulk_solid_fraction);
  CHECK(s.mean_coordination() > 5.5);
  CHECK(s.mean_coordination() < 7);
  CHECK(s.contacts_without_face == 0);
  // The interior is denser than the whole (the walls' layer is looser).
  CHECK(s.bulk_solid_fraction > s.solid_fraction);
  // No face far below the mean: the small faces of the Voronoi lattice are gone.
  const lattice_diagnostics g = diagnose(s);
  CHECK(g.small[0].count == 0);  // none below 0.01 x the mean face
  CHECK(g.q.max < 2);
}

TEST_CASE("packed spheres in a prism; a wider contact gap bonds more pairs") {
  specimen_options o = packed(800, 3);
  o.packing.radius_spread = 0.1;
  const prism box{0.05, 0.04, 0.06};
  const specimen s = build_specimen(box, o);
  check_packing(s, o, box.lx * box.ly * box.lz, [&](const Eigen::Vector3d& p, double R) {
    return p.x() >= R && p.y() >= R && p.z() >= R && p.x() <= box.lx - R && p.y() <= box.ly - R &&
           p.z() <= box.lz - R;
  });
  o.packing.contact_gap = 0.3;
  const specimen wide = build_specimen(box, o);
  check_packing(wide, o, box.lx * box.ly * box.lz, [&](const Eigen::Vector3d& p, double R) {
    return p.x() >= R && p.y() >= R && p.z() >= R && p.x() <= box.lx - R && p.y() <= box.ly - R &&
           p.z() <= box.lz - R;
  });
  CHECK(wide.beam_count() > s.beam_count());
  // The same spheres: the gap only changes the bonds.
  CHECK(std::memcmp(wide.position.data(), s.position.data(), s.position.size() * sizeof(Eigen::Vector3d)) == 0);
}

TEST_CASE("packed spheres: the same seed gives the same lattice bit for bit, another seed another") {
  const cylinder c{0.035, 0.070};
  const specimen a = build_specimen(c, packed(600, 5)), b = build_specimen(c, packed(600, 5)),
                 other = build_specimen(c, packed(600, 6));
  REQUIRE(a.beam_count() == b.beam_count());
  CHECK(std::memcmp(a.position.data(), b.position.data(), a.position.size() * sizeof(Eigen::Vector3d)) == 0);
  CHECK(std::memcmp(a.volume.data(), b.volume.data(), a.volume.size() * sizeof(double)) == 0);
  bool same_beams = true;
  for (std::size_t k = 0; k < a.beams.size(); ++k)
    same_beams = same_beams && a.beams[k].i == b.beams[k].i && a.beams[k].j == b.beams[k].j &&
                 std::memcmp(&a.beams[k].A_voronoi, &b.beams[k].A_voronoi, sizeof(double)) == 0;
  CHECK(same_beams);
  CHECK(std::memcmp(a.position.data(), other.position.data(), a.position.size() * sizeof(Eigen::Vector3d)) != 0);
}

TEST_CASE("packed spheres: bad options and unreachable fractions are refused, naming them") {
  const cylinder c{0.035, 0.070};
  const auto with = [](auto change) {
    specimen_options o = packed(300);
    change(o.packing);
    return o;
  };
  for (double f : {0.0, -0.1, 0.7, std::nan("")})
    CHECK(rejected([&] { build_specimen(c, with([&](packing_options& p) { p.solid_fraction = f; })); }) ==
          "packing.solid_fraction");
  for (double w : {-0.01, 0.95, std::nan("")})
    CHECK(rejected([&] { build_specimen(c, with([&](packing_options& p) { p.radius_spread = w; })); }) ==
          "packing.radius_spread");
  for (double g : {-0.1, 1.5})
    CHECK(rejected([&] { build_specimen(c, with([&](packing_options& p) { p.contact_gap = g; })); }) ==
          "packing.contact_gap");
  CHECK(rejected([&] { build_specimen(c, with([](packing_options& p) { p.max_iterations = 0; })); }) ==
        "packing.max_iterations");
  // A fraction beyond what the packing reaches in its sweeps: the message says
  // the fraction reached.
  std::string why;
  CHECK(rejected([&] {
          build_specimen(c, with([](packing_options& p) {
                           p.solid_fraction = 0.66;
                           p.max_iterations = 200;
                         }));
        }, &why) == "packing.solid_fraction");
  CHECK(why.find("the fraction reached without overlap is") != std::string::npos);
  // Spheres larger than the shape, and the plate (2D), are refused.
  CHECK(rejected([&] { build_specimen(prism{0.1, 0.1, 0.005}, packed(10)); }) == "elements");
  CHECK(rejected([&] { build_specimen(plate{0.1, 0.1, 0.01, {}}, packed(200)); }) == "lattice");
}

#endif  // DBM_TEST_HAVE_SPECIMEN
