// Specimen builder (docs/model.md section 8.3; paper 2.1, 3.2, 4): cell volumes against the
// shapes' volumes, minimum distance, points inside the shape and outside the
// notches, no beam across a notch, element and beam properties recomputed from
// their definitions, Morton order, coordination, reproducibility, input errors.
#ifdef DBM_TEST_HAVE_SPECIMEN
#include <dbm/lattice/specimen.hpp>

#include "support.hpp"

#include <algorithm>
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

// Paper 3.2: 70 mm long, radius 35 mm.
const cylinder paper_cylinder{0.035, 0.070};

specimen_options with(int elements, std::uint64_t seed = 1) {
  specimen_options o;
  o.elements = elements;
  o.seed = seed;
  return o;
}

double total_volume(const specimen& s) {
  double v = 0;
  for (double x : s.volume) v += x;
  return v;
}

// No two centres closer than the minimum distance: every pair closer than d in
// space is closer than d in z, so a sweep along z sees them all.
void check_min_distance(const specimen& s) {
  const double d = s.min_distance, d2 = d * d;
  std::vector<std::size_t> by_z(s.position.size());
  for (std::size_t k = 0; k < by_z.size(); ++k) by_z[k] = k;
  std::sort(by_z.begin(), by_z.end(),
            [&](std::size_t a, std::size_t b) { return s.position[a].z() < s.position[b].z(); });
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < by_z.size(); ++a)
    for (std::size_t b = a + 1;
         b < by_z.size() && s.position[by_z[b]].z() - s.position[by_z[a]].z() < d; ++b)
      closest = std::min(closest, (s.position[by_z[a]] - s.position[by_z[b]]).squaredNorm());
  INFO("closest pair " << std::sqrt(closest) << ", minimum distance " << d);
  CHECK(closest >= d2);
}

// Morton key recomputed bit by bit (the header spreads bits with masks).
std::uint64_t morton_key(const Eigen::Vector3d& p, const Eigen::AlignedBox3d& box) {
  const double top = 2097151.0;  // 2^21 - 1
  const double scale = top / (box.max() - box.min()).maxCoeff();
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const auto q = static_cast<std::uint64_t>(
        std::clamp(std::floor((p[a] - box.min()[a]) * scale), 0.0, top));
    for (int bit = 0; bit < 21; ++bit) key |= ((q >> bit) & 1u) << (3 * bit + a);
  }
  return key;
}

// Invariants every specimen satisfies, checked against their definitions.
void check_common(const specimen& s, const specimen_options& o) {
  const int n = s.element_count();
  REQUIRE(n == o.elements);
  REQUIRE(s.volume.size() == s.position.size());
  REQUIRE(s.mass.size() == s.position.size());
  REQUIRE(s.radius.size() == s.position.size());
  REQUIRE(s.inertia.size() == s.position.size());
  CHECK(s.min_distance > 0);
  DBM_CHECK_CLOSE(s.mean_coordination(), 2.0 * s.beam_count() / n, 1e-15, 0);

  // Beams: i < j, sorted by (i, j) without repetition, A_voronoi > 0, length the
  // distance between the centres.
  bool sorted = true, ordered = true, positive = true, lengths = true;
  for (std::size_t k = 0; k < s.beams.size(); ++k) {
    const beam_site& b = s.beams[k];
    ordered = ordered && b.i >= 0 && b.i < b.j && b.j < n;
    positive = positive && b.A_voronoi > 0 && b.radius > 0 && b.length > 0;
    if (k > 0) {
      const beam_site& p = s.beams[k - 1];
      sorted = sorted && (p.i < b.i || (p.i == b.i && p.j < b.j));
    }
    lengths = lengths && b.length == (s.position[static_cast<std::size_t>(b.j)] -
                                      s.position[static_cast<std::size_t>(b.i)]).norm();
  }
  CHECK(ordered);
  CHECK(sorted);
  CHECK(positive);
  CHECK(lengths);

  // R_i = half the mean distance to the neighbours; every element has a beam.
  std::vector<double> sum(static_cast<std::size_t>(n), 0.0);
  std::vector<int> count(static_cast<std::size_t>(n), 0);
  for (const beam_site& b : s.beams) {
    for (int e : {b.i, b.j}) {
      sum[static_cast<std::size_t>(e)] += b.length;
      ++count[static_cast<std::size_t>(e)];
    }
  }
  CHECK(*std::min_element(count.begin(), count.end()) >= 1);
  double worst_radius = 0, worst_inertia = 0;
  bool masses = true, volumes = true;
  for (std::size_t e = 0; e < static_cast<std::size_t>(n); ++e) {
    const double R = 0.5 * sum[e] / std::max(1, count[e]);
    worst_radius = std::max(worst_radius, std::fabs(s.radius[e] - R) / R);
    volumes = volumes && s.volume[e] > 0;
    masses = masses && s.mass[e] == o.density * s.volume[e];
    const double R_eq = std::cbrt(3 * s.volume[e] / (4 * pi));
    const double I = 0.4 * s.mass[e] * R_eq * R_eq;
    worst_inertia = std::max(worst_inertia, std::fabs(s.inertia[e] - I) / I);
  }
  CHECK(volumes);
  CHECK(masses);
  CHECK(worst_radius <= 1e-12);
  CHECK(worst_inertia <= 1e-12);
  double worst_beam_radius = 0;
  for (const beam_site& b : s.beams) {
    const double r = o.r_mu * 0.5 *
                     (s.radius[static_cast<std::size_t>(b.i)] + s.radius[static_cast<std::size_t>(b.j)]);
    worst_beam_radius = std::max(worst_beam_radius, std::fabs(b.radius - r) / r);
  }
  CHECK(worst_beam_radius <= 1e-15);

  // Morton order: keys never decrease; consecutive elements are close. Measured
  // mean step: 2.10-2.12 d in 3D (cylinder at 1700-22000 elements, prism), 2.36-2.37 d
  // for the plates; a random order would give about a third of the specimen's size
  // (tens of d).
  bool morton = true;
  double step = 0;
  for (std::size_t e = 1; e < static_cast<std::size_t>(n); ++e) {
    morton = morton && morton_key(s.position[e - 1], s.bounds) <= morton_key(s.position[e], s.bounds);
    step += (s.position[e] - s.position[e - 1]).norm();
  }
  step /= (n - 1);
  CHECK(morton);
  INFO("mean distance between consecutive elements " << step / s.min_distance << " d");
  CHECK(step <= 3 * s.min_distance);
}

// Mean coordination of the elements at least `margin` from every wall.
template <class Inside>
double interior_coordination(const specimen& s, Inside&& deep) {
  std::vector<int> count(s.position.size(), 0);
  for (const beam_site& b : s.beams) {
    ++count[static_cast<std::size_t>(b.i)];
    ++count[static_cast<std::size_t>(b.j)];
  }
  double sum = 0;
  int m = 0;
  for (std::size_t e = 0; e < s.position.size(); ++e)
    if (deep(s.position[e])) {
      sum += count[e];
      ++m;
    }
  REQUIRE(m > 0);
  return sum / m;
}

void check_cylinder(int elements) {
  const specimen_options o = with(elements);
  const specimen s = build_specimen(paper_cylinder, o);
  check_common(s, o);
  const double R = paper_cylinder.radius, L = paper_cylinder.length;
  CHECK(s.shape == specimen::kind::cylinder);
  CHECK_FALSE(s.planar);
  DBM_CHECK_CLOSE(s.section_area, pi * R * R, 1e-15, 0);
  CHECK(s.bounds.min().isApprox(Eigen::Vector3d(-R, -R, 0)));
  CHECK(s.bounds.max().isApprox(Eigen::Vector3d(R, R, L)));
  DBM_CHECK_CLOSE(s.min_distance, o.min_distance_factor * std::cbrt(pi * R * R * L / elements), 1e-14, 0);

  // The cells fill the regular 1024-gon prism circumscribed to the cylinder
  // exactly (up to round-off), which is pi R^2 L (1 + 3.1e-6).
  const double V = total_volume(s);
  DBM_CHECK_CLOSE(V, 1024 * R * R * std::tan(pi / 1024) * L, 1e-10, 0);
  DBM_CHECK_CLOSE(V, pi * R * R * L, 3.2e-6, 0);

  bool inside = true;
  for (const Eigen::Vector3d& p : s.position)
    inside = inside && p.x() * p.x() + p.y() * p.y() < R * R && p.z() >= 0 && p.z() < L;
  CHECK(inside);

  // Coordination: a Poisson-Voronoi tessellation has 15.54 faces per cell in 3D;
  // the hard core of the points makes it a little more regular (measured 15.2-15.3
  // two spacings or more from the walls); cells at the walls have fewer, so the
  // mean over the specimen is lower and rises with N (measured 13.43, 14.06, 14.47
  // at 1700, 5700, 22000 elements).
  const double spacing = std::cbrt(pi * R * R * L / elements);
  const double deep = interior_coordination(s, [&](const Eigen::Vector3d& p) {
    return std::hypot(p.x(), p.y()) < R - 2 * spacing && p.z() > 2 * spacing && p.z() < L - 2 * spacing;
  });
  CAPTURE(s.beam_count());
  CAPTURE(deep);
  CHECK(s.mean_coordination() > 12.5);
  CHECK(s.mean_coordination() < 15.5);
  CHECK(deep > 14.5);
  CHECK(deep < 16.0);
  check_min_distance(s);
}

// Separating axes (y, z, the segment's normal): does the segment a-b meet the open
// rectangle of the notch? Written independently of the header's clipping test.
bool crosses(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const notch& n) {
  if (std::max(a.y(), b.y()) <= n.y_min || std::min(a.y(), b.y()) >= n.y_max) return false;
  if (std::max(a.z(), b.z()) <= n.z_min || std::min(a.z(), b.z()) >= n.z_max) return false;
  const double ny = -(b.z() - a.z()), nz = b.y() - a.y();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double y : {n.y_min, n.y_max})
    for (double z : {n.z_min, n.z_max}) {
      const double c = ny * (y - a.y()) + nz * (z - a.z());
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
  return lo < 0 && hi > 0;
}

bool in_closed_notch(const Eigen::Vector3d& p, const notch& n) {
  return p.y() >= n.y_min && p.y() <= n.y_max && p.z() >= n.z_min && p.z() <= n.z_max;
}

// A plate: elements in the mid-plane, inside the plate and outside the notches,
// no beam across a notch, cell volumes against the notched plate's volume.
void check_plate(const plate& p, const specimen_options& o) {
  CAPTURE(o.seed);
  CAPTURE(o.elements);
  const specimen s = build_specimen(p, o);
  check_common(s, o);
  CHECK(s.shape == specimen::kind::plate);
  CHECK(s.planar);
  DBM_CHECK_CLOSE(s.section_area, p.thickness * p.width, 1e-15, 0);
  bool mid_plane = true, inside = true, outside_notches = true, no_crossing = true;
  for (const Eigen::Vector3d& x : s.position) {
    mid_plane = mid_plane && x.x() == 0.5 * p.thickness;
    inside = inside && x.y() >= 0 && x.y() < p.width && x.z() >= 0 && x.z() < p.height;
    for (const notch& n : p.notches) outside_notches = outside_notches && !in_closed_notch(x, n);
  }
  for (const beam_site& b : s.beams)
    for (const notch& n : p.notches)
      no_crossing = no_crossing && !crosses(s.position[static_cast<std::size_t>(b.i)],
                                            s.position[static_cast<std::size_t>(b.j)], n);
  CHECK(mid_plane);
  CHECK(inside);
  CHECK(outside_notches);
  CHECK(no_crossing);
  check_min_distance(s);

  // Notches in these tests do not overlap.
  double notched = 0, perimeter = 0;
  for (const notch& n : p.notches) {
    notched += (n.y_max - n.y_min) * (n.z_max - n.z_min);
    perimeter += 2 * (n.y_max - n.y_min + n.z_max - n.z_min);
  }
  const double exact = (p.width * p.height - notched) * p.thickness;
  const double V = total_volume(s);
  if (p.notches.empty()) {
    DBM_CHECK_CLOSE(V, exact, 1e-12, 0);
  } else {
    // The cells' notch boundary is Voronoi faces with the void points: approximate
    // at the scale of d. Tolerance: as if it were off by d/2 along the whole
    // perimeter P. Measured over these notches, sizes and seeds: at most 0.38 P d t
    // (the 1 mm notch, 0.64 d at 2000 elements, where the seal row takes some
    // material), 0.25 P d t for the 2 mm notches, 0.13 P d t for the hole.
    DBM_CHECK_CLOSE(V, exact, 0, 0.5 * perimeter * s.min_distance * p.thickness);
  }
}

bool same_bits(const specimen& a, const specimen& b) {
  const auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() &&
           (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
  };
  bool beams = a.beams.size() == b.beams.size();
  for (std::size_t k = 0; beams && k < a.beams.size(); ++k) {
    const beam_site &x = a.beams[k], &y = b.beams[k];
    beams = x.i == y.i && x.j == y.j && std::memcmp(&x.A_voronoi, &y.A_voronoi, sizeof(double)) == 0 &&
            std::memcmp(&x.radius, &y.radius, sizeof(double)) == 0 &&
            std::memcmp(&x.length, &y.length, sizeof(double)) == 0;
  }
  return beams && same(a.position, b.position) && same(a.volume, b.volume) && same(a.mass, b.mass) &&
         same(a.radius, b.radius) && same(a.inertia, b.inertia) &&
         std::memcmp(&a.min_distance, &b.min_distance, sizeof(double)) == 0;
}

using dbm_test::rejected;

// Carpiuc-like plates (paper 4): 100 mm square, 15 mm thick.
plate square_plate(std::vector<notch> notches) { return plate{0.1, 0.1, 0.015, std::move(notches)}; }

}  // namespace

TEST_CASE("the builder's own cube root and polygon normals are the libm values to round-off") {
  namespace d = dbm::lattice::detail;
  std::int64_t worst = 0;
  for (double x : {1e-300, 3e-9, 0.001, 0.125, 0.5, 1.0, 2.0, 3.0, 7.9, 8.0, 1234.5, 2.7e13, 1e300})
    worst = std::max(worst, dbm_test::ulp_distance(d::cube_root(x), std::cbrt(x)));
  CHECK(worst <= 1);
  // Against long double cos and sin (the octant reduction keeps the angle small and
  // exact to within its rounding, so the error is that of the series on [0, pi/4]).
  const long double pi_l = 3.141592653589793238462643383279502884L;
  long double err = 0;
  for (int k = 0; k < 1024; ++k) {
    const Eigen::Vector2d n = d::polygon_normal(k, 1024);
    const long double a = 2 * pi_l * k / 1024;
    err = std::max({err, std::fabs(n.x() - std::cos(a)), std::fabs(n.y() - std::sin(a))});
  }
  INFO("largest error " << static_cast<double>(err));
  CHECK(err <= 2.3e-16L);
}

TEST_CASE("cylinder of paper 3.2 at about 1700 elements") { check_cylinder(1700); }
TEST_CASE("cylinder of paper 3.2 at about 5700 elements") { check_cylinder(5700); }
TEST_CASE("cylinder of paper 3.2 at about 22000 elements") { check_cylinder(22000); }

TEST_CASE("prism: the cells fill the box exactly") {
  const prism box{0.1, 0.05, 0.2};
  const specimen_options o = with(3000, 7);
  const specimen s = build_specimen(box, o);
  check_common(s, o);
  CHECK(s.shape == specimen::kind::prism);
  DBM_CHECK_CLOSE(total_volume(s), box.lx * box.ly * box.lz, 1e-12, 0);
  DBM_CHECK_CLOSE(s.section_area, box.lx * box.ly, 1e-15, 0);
  bool inside = true;
  for (const Eigen::Vector3d& p : s.position)
    inside = inside && (p.array() >= 0).all() && p.x() < box.lx && p.y() < box.ly && p.z() < box.lz;
  CHECK(inside);
  check_min_distance(s);
  // Sizes in any unit: the same lattice in millimetres, to round-off.
  const specimen mm = build_specimen(prism{100, 50, 200}, o);
  REQUIRE(mm.beam_count() == s.beam_count());
  DBM_CHECK_CLOSE(total_volume(mm), 1e6, 1e-12, 0);
}

TEST_CASE("plate without notches: 2D cells, coordination about 6") {
  const plate p = square_plate({});
  const specimen_options o = with(7800);
  check_plate(p, o);
  const specimen s = build_specimen(p, o);
  // Interior cells of a 2D tessellation have 6 neighbours on average (Euler).
  const double spacing = std::sqrt(p.width * p.height / o.elements);
  const double deep = interior_coordination(s, [&](const Eigen::Vector3d& x) {
    return std::min({x.y(), x.z(), p.width - x.y(), p.height - x.z()}) > 2 * spacing;
  });
  CAPTURE(deep);
  CHECK(deep > 5.9);
  CHECK(deep < 6.1);
  CHECK(s.mean_coordination() > 5.7);
  CHECK(s.mean_coordination() < 6.0);
}

TEST_CASE("notched plates: no element in a notch, no beam across one") {
  // d is 1.57 mm at 2000 elements, 0.79 mm at 7800.
  const std::vector<plate> plates = {
      square_plate({{0, 0.025, 0.049, 0.051}}),                              // single notch, 2 mm
      square_plate({{0, 0.025, 0.039, 0.041}, {0.075, 0.1, 0.059, 0.061}}),  // double notch
      square_plate({{0, 0.025, 0.0495, 0.0505}}),                            // thin: 1 mm
      square_plate({{0.04, 0.06, 0.04, 0.06}}),                              // central hole
  };
  for (const plate& p : plates)
    for (int n : {2000, 7800})
      for (std::uint64_t seed : {1u, 2u}) check_plate(p, with(n, seed));
}

TEST_CASE("the area the notches cover: their union, overlaps counted once") {
  using dbm::lattice::detail::notched_area;
  CHECK(notched_area(0, 1, 0, 2, {}) == 0.0);
  // Two overlapping squares of 0.4: 0.16 + 0.16 - 0.2^2 = 0.28; a third inside the first adds nothing.
  const std::vector<notch> two{{0.1, 0.5, 0.1, 0.5}, {0.3, 0.7, 0.3, 0.7}};
  CHECK(notched_area(0, 1, 0, 1, two) == doctest::Approx(0.28).epsilon(1e-14));
  std::vector<notch> three = two;
  three.push_back({0.2, 0.3, 0.2, 0.3});
  CHECK(notched_area(0, 1, 0, 1, three) == doctest::Approx(0.28).epsilon(1e-14));
  // Touching along an edge: the sum of the two.
  CHECK(notched_area(0, 1, 0, 1, {{0, 0.5, 0, 0.25}, {0.5, 1, 0, 0.25}}) == doctest::Approx(0.25).epsilon(1e-14));
}

TEST_CASE("same seed, same specimen bit for bit; another seed, another specimen") {
  const specimen a = build_specimen(paper_cylinder, with(1700, 1));
  const specimen b = build_specimen(paper_cylinder, with(1700, 1));
  const specimen c = build_specimen(paper_cylinder, with(1700, 2));
  CHECK(same_bits(a, b));
  CHECK_FALSE(same_bits(a, c));
  CHECK(a.position[0] != c.position[0]);
  const plate p = square_plate({{0, 0.025, 0.039, 0.041}, {0.075, 0.1, 0.059, 0.061}});
  CHECK(same_bits(build_specimen(p, with(2000, 3)), build_specimen(p, with(2000, 3))));
  CHECK_FALSE(same_bits(build_specimen(p, with(2000, 3)), build_specimen(p, with(2000, 4))));
}

TEST_CASE("bad input is rejected with the parameter named") {
  const specimen_options o = with(100);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  // Empty specimen, non-positive or non-finite sizes.
  CHECK(rejected([&] { build_specimen(cylinder{0, 1}, o); }) == "cylinder.radius");
  CHECK(rejected([&] { build_specimen(cylinder{-1, 1}, o); }) == "cylinder.radius");
  CHECK(rejected([&] { build_specimen(cylinder{nan, 1}, o); }) == "cylinder.radius");
  CHECK(rejected([&] { build_specimen(cylinder{1, 0}, o); }) == "cylinder.length");
  CHECK(rejected([&] { build_specimen(prism{1, 1, 0}, o); }) == "prism.lz");
  CHECK(rejected([&] { build_specimen(prism{inf, 1, 1}, o); }) == "prism.lx");
  CHECK(rejected([&] { build_specimen(plate{0, 1, 1, {}}, o); }) == "plate.width");
  CHECK(rejected([&] { build_specimen(plate{1, 1, -1, {}}, o); }) == "plate.thickness");
  CHECK(rejected([&] { build_specimen(plate{1, 1, 0.1, {{0, 1, 0, 1}}}, o); }) == "area");

  // Notches outside the plate or inverted.
  CHECK(rejected([&] { build_specimen(plate{1, 1, 0.1, {{0, 1.5, 0, 0.1}}}, o); }) ==
        "plate.notches[0].y_max");
  CHECK(rejected([&] { build_specimen(plate{1, 1, 0.1, {{0, 0.1, 0, 0.1}, {0.5, 0.4, 0, 0.1}}}, o); }) ==
        "plate.notches[1].y_max");
  CHECK(rejected([&] { build_specimen(plate{1, 1, 0.1, {{0, 0.1, -0.1, 0.1}}}, o); }) ==
        "plate.notches[0].z_min");

  // Options.
  for (int n : {1, 0, -5})
    CHECK(rejected([&] { build_specimen(paper_cylinder, with(n)); }) == "elements");
  for (double f : {0.0, -0.1, nan}) {
    specimen_options bad = o;
    bad.min_distance_factor = f;
    CHECK(rejected([&] { build_specimen(paper_cylinder, bad); }) == "min_distance_factor");
  }
  {
    specimen_options bad = o;
    bad.r_mu = 0;
    CHECK(rejected([&] { build_specimen(paper_cylinder, bad); }) == "r_mu");
    bad = o;
    bad.density = -2400;
    CHECK(rejected([&] { build_specimen(paper_cylinder, bad); }) == "density");
  }

  // Minimum distance larger than the specimen: 10 elements in a 10 mm thick slab
  // give d = 0.7 (0.01 / 10)^(1/3) = 70 mm.
  CHECK(rejected([&] { build_specimen(prism{1, 1, 0.01}, with(10)); }) == "min_distance");
  CHECK(rejected([&] { build_specimen(plate{1, 0.01, 0.01, {}}, with(2)); }) == "min_distance");

  // A notch far thinner than the lattice spacing (d = 0.065 here).
  CHECK(rejected([&] { build_specimen(plate{1, 1, 0.1, {{0, 0.5, 0.5, 0.5 + 1e-6}}}, o); }) ==
        "plate.notches[0] width");

  // Element count not reachable with the minimum distance: the message says how
  // many were placed.
  {
    specimen_options dense = with(2000);
    dense.min_distance_factor = 0.95;
    std::string message;
    CHECK(rejected([&] { build_specimen(square_plate({}), dense); }, &message) == "min_distance_factor");
    CAPTURE(message);
    CHECK(message.find("places only") != std::string::npos);
    CHECK(message.find("of the 2000 elements") != std::string::npos);
  }

  // An element with no beam: a pocket of material, too small for two elements,
  // walled in by four notches. Seeds that put one element in the pocket fail.
  {
    const double a = 0.48, b = 0.52;  // pocket (a, b)^2, diagonal 0.057 < d = 0.065
    const plate ring{1, 1, 0.1, {{0.3, 0.7, 0.3, a}, {0.3, 0.7, b, 0.7}, {0.3, a, a, b}, {b, 0.7, a, b}}};
    int failures = 0, builds = 0;
    std::string message;
    for (std::uint64_t seed = 1; seed <= 60 && failures == 0; ++seed) {
      const std::string name = rejected([&] { build_specimen(ring, with(100, seed)); }, &message);
      if (name.empty()) ++builds;
      else {
        CHECK(name == "elements");
        ++failures;
      }
    }
    CAPTURE(message);
    CHECK(failures == 1);
    CHECK(builds >= 1);
    CHECK(message.find("without any beam") != std::string::npos);
  }
}
#endif  // DBM_TEST_HAVE_SPECIMEN
