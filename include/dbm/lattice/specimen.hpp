// dbm — specimen builder of the reference lattice (docs/model.md section 8.3; paper 2.1, 3.2, 4).
//
// Builds the discrete elements and beam sites of a cylinder, a prism or a 2D
// notched plate: seeded random points with a minimum distance, Voronoi cells
// from voro++ (element volume and mass, shared face area A_voronoi of each
// beam, paper 2.1 and fig 3), one beam per face shared by two elements, beam
// radius r = r_mu * mean(R_i, R_j) (paper Table 3).
//
// This header needs voro++ (0.4.6 API, `voro++/voro++.hh`) and its library:
// link the CMake target dbm::specimen, which exists when voro++ was found.
// It is set-up code: it allocates, validates its input and throws
// dbm::parameter_error naming the parameter, its value and the admissible range.
//
// Method, and the choices it makes:
//
// * Points: random sequential addition (RSA) with a minimum distance
//   d = min_distance_factor * (V / N)^(1/3) in 3D, * (A / N)^(1/2) in 2D, where V
//   (A) is the volume (area) of material, notches excluded. Candidates are drawn
//   uniformly in the shape and kept when no kept point is closer than d (a
//   uniform grid of cell >= d makes each test look at 27 cells, 9 in 2D). The
//   uniform numbers come from std::mt19937_64 (whose output sequence the
//   standard specifies) mapped to [0, 1) as (x >> 11) * 2^-53, coordinates drawn
//   in the order x, y, z, and every value that shapes the lattice is computed
//   with +, -, *, /, sqrt and the exact frexp/ldexp (own cube root, own cos/sin
//   of the cylinder's wall planes), none of <cmath>'s functions that differ in
//   the last bit between math libraries: the same seed gives the same specimen
//   bit for bit with any standard library (for one voro++ build and one
//   floating-point contraction setting). The number of candidates is bounded (1000 N + 10^5):
//   past it the build fails and says how many elements were placed. RSA jams near
//   min_distance_factor 0.90 in 3D and 0.83 in 2D (jamming coverages 0.384 and
//   0.547); measured with this bound at 1700 elements: 0.90 builds and 0.92 fails
//   for the cylinder, 0.84 fails for a square plate.
// * Order: the elements are sorted along a 3D Morton (Z-order) curve of their
//   centres (21 bits per axis, one common scale for the three axes), so that
//   elements close in memory are close in space; beams are then listed with
//   i < j, sorted by (i, j).
// * Voronoi cells: voro++ in coordinates scaled by 1/d (its tolerances are
//   absolute, 1e-11: the scaling makes them relative to the lattice spacing,
//   whatever the unit of length). Prism: the container box is the prism. Plate:
//   the container box is x in [0, thickness] with every point at x = thickness/2,
//   so the cells are prisms of the plate's thickness (a 2D Voronoi tessellation
//   in the y-z plane extruded through x). Cylinder: the cells are computed in the
//   bounding box and each cell is then clipped by the faces of the regular
//   1024-gon prism circumscribed to the cylinder that cut it. voro++'s
//   wall_cylinder cuts each cell by the single plane tangent to the cylinder at
//   the point nearest to that cell's element, so two cells sharing a face that
//   reaches the wall are cut by different planes: the two sides of the face
//   disagree on its area, and the cells overlap or leave gaps at the wall. With
//   one global set of planes the tessellation stays exact and consistent; the
//   cells fill the 1024-gon prism, whose volume is
//   pi R^2 L * (1024 / pi) tan(pi / 1024) = pi R^2 L * (1 + 3.1e-6).
// * Beams: one per face shared by two elements, A_voronoi = that face's area,
//   taken from both cells and checked to agree (to 1e-9 d^2 plus 1e-9 of the
//   area), the mean of the two kept. A face seen from one side only is a voro++
//   round-off artefact when its area is below 1e-9 d^2 and is dropped; a larger
//   one is an internal error (std::logic_error).
// * Notches (plate only), rectangles through the thickness, closed: no element
//   lies in one. The cells are built with void points in the notches, then the
//   void points and every face they share are dropped, so the notch boundary is
//   made of Voronoi faces between elements and void points. The void points are
//   (a) the RSA's own: it runs over the whole plate and a point that falls in a
//   notch becomes a void point (same minimum distance, same random sequence)
//   until N elements lie outside the notches, so the density is the same on both
//   sides of a notch edge and the cells' boundary is unbiased there; and (b) a
//   seal: a row of void points along each notch's centre line, end to end, spaced
//   at most half the notch's width w. A point of that line is nearer to a void
//   point (within w/4, or the row's end point) than to any element (at least w/2
//   away, or beyond that end), so no element's cell reaches the line: no cell
//   extends across a notch, however thin. The boundary is approximate at the
//   scale of d: measured on a 0.1 m square plate, 2000 and 7800 elements, 3
//   seeds, the cell volumes add up to the notched plate's to within 0.19 P d t
//   for notches 3 d wide or more, 0.26 P d t from 1.3 d, 0.39 P d t from 0.6 d and
//   0.5 P d t at 0.3 d (P the notches' perimeter, t the thickness; thin notches
//   lose material to the seal). Last, a beam whose segment crosses a notch's interior is
//   dropped: with the seal this only happens where the segment between two
//   cells that touch around a notch's corner cuts that corner.
// * Element radius R_i: half the mean distance to its Voronoi neighbours (the
//   elements it has a beam with). GranOO's elements are spheres that about
//   touch; this keeps r_mu comparable with the paper's 0.6.
// * Element inertia: that of the sphere of the cell's volume,
//   I = 2/5 m R_eq^2 with R_eq = (3 V / (4 pi))^(1/3) (same formula for the plate,
//   whose cells are prisms). Mass m = density * V.
// * Beam length: the distance between the two centres; beam radius
//   r_mu * (R_i + R_j) / 2.
// * Small faces (option drop_faces = theta, default 0): with theta > 0 the beams
//   of the faces below theta x the mean face (the mean over every face shared by
//   two elements) are not made. Everything else is the lattice of theta = 0: the
//   element radii still come from every Voronoi neighbour, so the kept beams and
//   the elements are bit-identical to the full lattice's. An element left with no
//   beam is refused (parameter_error naming drop_faces).
// * Fracture-energy scaling (option fracture_energy): recorded in the specimen,
//   applied by whoever turns the beams into damage parameters, with
//   fracture_energy_factor() (the kernel itself applies eq 8).
// * Diagnostics (diagnose()): coordination, distributions of
//   q = pi r^2 / A_voronoi, L0 / d and of the faces, the small faces, and the
//   plane sums S of a flat mode-I crack through the middle of the specimen under
//   both scalings (plane_sum); docs/lattice.md gives them for the cylinder.
#pragma once

#include <dbm/detail/constants.hpp>
#include <dbm/error.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <voro++/voro++.hh>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dbm::lattice {

/// Cylinder, axis along z: x^2 + y^2 < radius^2, z in [0, length).
struct cylinder {
  double radius, length;
};

/// Rectangular prism [0, lx) x [0, ly) x [0, lz).
struct prism {
  double lx, ly, lz;
};

/// Rectangular notch through the plate's thickness: [y_min, y_max] x [z_min, z_max].
struct notch {
  double y_min, y_max, z_min, z_max;
};

/// 2D plate in the y-z plane: y in [0, width), z in [0, height), x in [0, thickness];
/// one layer of elements at x = thickness / 2. Notches lie inside the plate (they may
/// touch its edges) and may overlap.
struct plate {
  double width /*y*/, height /*z*/, thickness /*x*/;
  std::vector<notch> notches;
};

/// How a beam's mode I* fracture energy G_f,I* follows from the material's G_f,I.
/// The beam kernel applies eq 8, G_f,I* = (A / A_voronoi) G_f,I with A = pi r^2
/// (dbm/pseudo_modes.hpp); the other scaling is obtained by giving each beam its
/// own material G_f,I, fracture_energy_factor() times the material's, through the
/// integrator's per-beam parameters (beam_damage_map).
enum class energy_scaling {
  /// Paper eq 8: G_f,I* = (A / A_voronoi) G_f,I, so that a beam broken in mode I*
  /// dissipates A G_f,I* = (A^2 / A_voronoi) G_f,I (factor 1).
  eq8,
  /// G_f,I* = (A_voronoi / A) G_f,I: a beam broken in mode I* dissipates
  /// A_voronoi G_f,I, the material's energy over its Voronoi face (factor
  /// (A_voronoi / A)^2).
  voronoi_face
};

inline const char* to_string(energy_scaling e) {
  return e == energy_scaling::eq8 ? "eq8" : "voronoi_face";
}

/// Which lattice the builder makes of a shape.
enum class lattice_kind {
  /// Random sequential addition with a minimum distance, one beam per Voronoi face
  /// (the default; every Voronoi neighbour is bonded, coordination about 14).
  voronoi,
  /// Polydisperse spheres packed to a solid fraction, one beam per pair in contact
  /// (GranOO's kind of domain, coordination about 6), A_voronoi from the radical
  /// (Laguerre) tessellation of the spheres. 3D shapes only.
  packed_spheres
};

inline const char* to_string(lattice_kind k) {
  return k == lattice_kind::voronoi ? "voronoi" : "packed_spheres";
}

/// The packed-sphere lattice's options (lattice_kind::packed_spheres).
struct packing_options {
  /// Target solid fraction: the spheres' volume over the shape's (walls' layer
  /// included), in (0, 0.66]. The packing stops as soon as no two spheres overlap
  /// at this fraction. 0.58 builds the cylinder of paper 3.2 from 1700 elements
  /// up (0.6 only from about 5700: the looser layer along the walls is a larger
  /// share of a coarse lattice); the interior is then denser
  /// (specimen::bulk_solid_fraction).
  double solid_fraction = 0.58;
  /// Radii drawn uniformly in [1 - spread, 1 + spread] x the mean, spread in [0, 0.9].
  double radius_spread = 0.25;
  /// Two spheres are in contact (and bonded) when their gap is at most
  /// contact_gap x the mean sphere radius, in [0, 1]. 0.1 gives a mean coordination
  /// of about 6.2-6.3 with the other defaults (GranOO's domains: 6 to 6.5).
  double contact_gap = 0.1;
  /// Overlap-removal sweeps before the packing gives up (and says the fraction it reached).
  int max_iterations = 20000;
};

struct specimen_options {
  std::uint64_t seed = 1;
  /// The kind of lattice: Voronoi (default) or packed spheres.
  lattice_kind lattice = lattice_kind::voronoi;
  /// The packed-sphere lattice's options (ignored by the Voronoi lattice).
  packing_options packing;
  /// Target element count, placed exactly (or the build fails).
  int elements = 5700;
  /// Minimum distance = factor * (V / N)^(1/3) in 3D, factor * (A / N)^(1/2) in 2D
  /// (Voronoi lattice).
  double min_distance_factor = 0.7;
  /// Beam radius = r_mu * mean(R_i, R_j) (paper Table 3).
  double r_mu = 0.6;
  /// kg/m^3 (mass = density * cell volume).
  double density = 2400;
  /// No beam on a Voronoi face smaller than drop_faces x the mean face (the mean
  /// over every face shared by two elements), in [0, 1); 0 (default) bonds every
  /// face. The element radii, masses and the kept beams are those of the full
  /// lattice: only the beams of the small faces go.
  double drop_faces = 0;
  /// The scaling the specimen's beams are meant to use; recorded in the specimen
  /// for fracture_energy_factor(), it does not change the lattice.
  energy_scaling fracture_energy = energy_scaling::eq8;
};

/// A beam between elements i < j: the shared Voronoi face's area, the beam's radius
/// and its length (the distance between the two centres).
struct beam_site {
  int i, j;
  double A_voronoi;
  double radius;
  double length;
};

struct specimen {
  enum class kind { cylinder, prism, plate } shape = kind::prism;
  bool planar = false;                       ///< true for the plate (2D scene)
  std::vector<Eigen::Vector3d> position;     ///< element centres, in Morton order
  std::vector<double> volume, mass, radius, inertia;  ///< cell volume, mass, R_i, inertia
  std::vector<beam_site> beams;              ///< i < j, sorted by (i, j)
  Eigen::AlignedBox3d bounds;                ///< the shape's bounding box
  /// Cylinder: pi R^2 (normal to z); prism: lx * ly; plate: thickness * width (normal
  /// to z, notches not subtracted).
  double section_area = 0;
  /// No two element centres are closer: the Voronoi lattice's RSA distance d, the
  /// packed spheres' closest pair of centres. The end groups and L0 / d use it.
  double min_distance = 0;
  lattice_kind lattice = lattice_kind::voronoi;  ///< the option it was built with
  /// Packed spheres: the solid fraction reached (spheres' volume / shape's), the
  /// overlap-removal sweeps it took, the spheres with no contact that were bonded
  /// to their nearest Laguerre neighbour instead, and the pairs within the contact
  /// gap that share no Laguerre face (not bonded). Zero for the Voronoi lattice.
  double solid_fraction = 0;
  /// Packed spheres: the solid fraction of the interior, the spheres whose centres
  /// are at least 3 mean radii from every wall over that region's volume (the
  /// walls' layer is looser).
  double bulk_solid_fraction = 0;
  int packing_iterations = 0, rattlers = 0, contacts_without_face = 0;
  /// Mean A_voronoi over every face shared by two elements (beams of dropped faces
  /// included; 0 when the specimen was not built here).
  double mean_face = 0;
  int dropped_faces = 0;     ///< beams not made: faces below drop_faces x mean_face
  double drop_faces = 0;     ///< the option it was built with
  energy_scaling fracture_energy = energy_scaling::eq8;  ///< the option it was built with
  std::vector<notch> notches;  ///< the plate's notches (empty otherwise)

  int element_count() const { return static_cast<int>(position.size()); }
  int beam_count() const { return static_cast<int>(beams.size()); }
  /// Mean number of beams per element, 2 * beams / elements.
  double mean_coordination() const {
    return position.empty() ? 0.0 : 2.0 * static_cast<double>(beams.size()) /
                                         static_cast<double>(position.size());
  }
};

/// Sets every beam's radius to r_mu times the mean radius of its two elements
/// (paper Table 3), as the builder does: for an r_mu found on the built
/// specimen (calibrate_elastic).
inline void set_beam_radius_ratio(specimen& s, double r_mu) {
  for (beam_site& bs : s.beams)
    bs.radius = r_mu * 0.5 * (s.radius[static_cast<std::size_t>(bs.i)] + s.radius[static_cast<std::size_t>(bs.j)]);
}

namespace detail {

using dbm::detail::format_number;
using dbm::detail::require_positive;

/// Uniform doubles in [0, 1) on the 2^-53 grid from std::mt19937_64, whose output
/// the standard specifies: the same on every standard library.
class unit_random {
public:
  explicit unit_random(std::uint64_t seed) : engine_(seed) {}
  double operator()() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

private:
  std::mt19937_64 engine_;
};

// Reproducibility across standard libraries: <cmath>'s cbrt, pow, sin and cos
// are not correctly rounded and differ in the last bit between math libraries,
// so whatever decides the lattice uses +, -, *, /, sqrt (IEEE, correctly rounded)
// and the exact frexp/ldexp only.

/// Cube root of a positive finite x by Newton's method on the mantissa.
inline double cube_root(double x) {
  int e = 0;
  double m = std::frexp(x, &e);  // x = m 2^e, m in [0.5, 1)
  const int r = ((e % 3) + 3) % 3;
  m = std::ldexp(m, r);  // m in [0.5, 4), e - r divisible by 3
  e -= r;
  double y = 1;
  for (int k = 0; k < 12; ++k) y -= (y * y * y - m) / (3 * y * y);
  return std::ldexp(y, e / 3);
}

/// x^(1/dim) for dim 2 or 3.
inline double dim_root(double x, int dim) { return dim == 2 ? std::sqrt(x) : cube_root(x); }

/// cos and sin of 2 pi k / sides (sides a multiple of 8), by octant symmetry and
/// Taylor series on [0, pi/4] (the first neglected term is below 1e-20).
inline Eigen::Vector2d polygon_normal(int k, int sides) {
  const double pi = dbm::detail::pi<double>();
  const int quarter = sides / 4, eighth = sides / 8;
  const int q = k / quarter, r = k % quarter;
  const auto cos_sin = [&](int j) {
    const double x = j * (2 * pi / sides), x2 = x * x;
    double c = 1, s = 1;  // Horner, down from x^20 / 20! and x^21 / 21!
    for (int n = 20; n >= 2; n -= 2) {
      c = 1 - c * x2 / (n * (n - 1));
      s = 1 - s * x2 / ((n + 1) * n);
    }
    return Eigen::Vector2d(c, s * x);
  };
  Eigen::Vector2d v = r <= eighth ? cos_sin(r) : cos_sin(quarter - r).reverse().eval();
  for (int t = 0; t < q; ++t) v = Eigen::Vector2d(-v.y(), v.x()).eval();  // + 90 degrees
  return v;
}

/// The shape as the builder sees it.
struct region {
  specimen::kind shape = specimen::kind::prism;
  int dim = 3;                     // 2 for the plate
  Eigen::Vector3d lo{0, 0, 0}, hi{0, 0, 0};
  double radius = 0;               // cylinder
  std::vector<notch> notches;      // plate
  double measure = 0;              // material volume (3D) or area (2D)
  double smallest = 0;             // smallest dimension of the shape

  /// A uniform point of the shape (notches included); coordinates drawn x, y, z.
  Eigen::Vector3d sample(unit_random& u) const {
    const Eigen::Vector3d e = hi - lo;
    Eigen::Vector3d p;
    if (dim == 2) {
      p.x() = lo.x() + 0.5 * e.x();
      p.y() = lo.y() + e.y() * u();
      p.z() = lo.z() + e.z() * u();
      return p;
    }
    for (;;) {
      p.x() = lo.x() + e.x() * u();
      p.y() = lo.y() + e.y() * u();
      p.z() = lo.z() + e.z() * u();
      if (shape != specimen::kind::cylinder || p.x() * p.x() + p.y() * p.y() < radius * radius)
        return p;
    }
  }

  bool in_notch(const Eigen::Vector3d& p) const {
    for (const notch& n : notches)
      if (p.y() >= n.y_min && p.y() <= n.y_max && p.z() >= n.z_min && p.z() <= n.z_max)
        return true;
    return false;
  }
};

/// Area of the rectangle [y0, y1] x [z0, z1] (y-z plane) inside the union of
/// the notches, which lie within it: exact, on the grid of the rectangle's and
/// the notches' edges, each of whose cells is inside a notch or outside all.
inline double notched_area(double y0, double y1, double z0, double z1, const std::vector<notch>& notches) {
  std::vector<double> ys{y0, y1}, zs{z0, z1};
  for (const notch& n : notches) {
    ys.insert(ys.end(), {n.y_min, n.y_max});
    zs.insert(zs.end(), {n.z_min, n.z_max});
  }
  std::sort(ys.begin(), ys.end());
  std::sort(zs.begin(), zs.end());
  double notched = 0;
  for (std::size_t a = 0; a + 1 < ys.size(); ++a)
    for (std::size_t b = 0; b + 1 < zs.size(); ++b) {
      const double ym = 0.5 * (ys[a] + ys[a + 1]), zm = 0.5 * (zs[b] + zs[b + 1]);
      for (const notch& n : notches)
        if (ym >= n.y_min && ym <= n.y_max && zm >= n.z_min && zm <= n.z_max) {
          notched += (ys[a + 1] - ys[a]) * (zs[b + 1] - zs[b]);
          break;
        }
    }
  return notched;
}

/// Does the segment a-b meet the open rectangle (y_min, y_max) x (z_min, z_max) of a
/// notch (y-z plane)? Liang-Barsky clipping of the segment's parameter interval.
inline bool segment_crosses_notch(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const notch& n) {
  double t0 = 0, t1 = 1;
  const double lo[2] = {n.y_min, n.z_min}, hi[2] = {n.y_max, n.z_max};
  const double pa[2] = {a.y(), a.z()}, pb[2] = {b.y(), b.z()};
  for (int k = 0; k < 2; ++k) {
    const double dk = pb[k] - pa[k];
    if (dk == 0) {
      if (!(pa[k] > lo[k] && pa[k] < hi[k])) return false;
      continue;
    }
    double ta = (lo[k] - pa[k]) / dk, tb = (hi[k] - pa[k]) / dk;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (!(t0 < t1)) return false;
  }
  return true;
}

/// Uniform cells over a box, at least `cell` wide (one layer along x in 2D):
/// what point_grid and sphere_cells share.  A point's cell is clamped into the
/// box; the points within `cell` of one are in the 3^dim cells around its own.
class cell_geometry {
public:
  cell_geometry(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cell, int dim) : lo_(lo) {
    for (int k = 0; k < 3; ++k) {
      const double e = hi[k] - lo[k];
      n_[k] = (dim == 2 && k == 0) ? 1 : std::max(1, static_cast<int>(std::floor(e / cell)));
      inv_[k] = static_cast<double>(n_[k]) / e;
    }
  }
  std::size_t cell_count() const { return static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]; }
  void locate(const Eigen::Vector3d& p, int c[3]) const {
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(static_cast<int>(std::floor((p[k] - lo_[k]) * inv_[k])), 0, n_[k] - 1);
  }
  std::size_t index(int i, int j, int k) const { return (static_cast<std::size_t>(i) * n_[1] + j) * n_[2] + k; }
  std::size_t index(const Eigen::Vector3d& p) const {
    int c[3];
    locate(p, c);
    return index(c[0], c[1], c[2]);
  }
  /// f(h) for the index h of every cell around cell (i, j, k) and itself, in
  /// ascending order; f returns false to stop (then so does this, with false).
  template <class F>
  bool for_each_neighbour(int i, int j, int k, F&& f) const {
    for (int a = std::max(0, i - 1); a <= std::min(n_[0] - 1, i + 1); ++a)
      for (int b = std::max(0, j - 1); b <= std::min(n_[1] - 1, j + 1); ++b)
        for (int e = std::max(0, k - 1); e <= std::min(n_[2] - 1, k + 1); ++e)
          if (!f(index(a, b, e))) return false;
    return true;
  }
  /// The cell (i, j, k) of index h.
  void cell_of(std::size_t h, int c[3]) const {
    c[0] = static_cast<int>(h / (static_cast<std::size_t>(n_[1]) * n_[2]));
    c[1] = static_cast<int>((h / n_[2]) % n_[1]), c[2] = static_cast<int>(h % n_[2]);
  }

private:
  Eigen::Vector3d lo_;
  int n_[3];
  double inv_[3];
};

/// Uniform grid over a box with cells at least `cell` wide: the points closer than
/// `cell` to a query are in the 3^dim cells around it.
class point_grid {
public:
  point_grid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cell, int dim)
      : cells_(lo, hi, cell, dim), head_(cells_.cell_count(), -1) {}

  /// True when no stored point is closer than sqrt(d2) to p.
  bool far_from_all(const Eigen::Vector3d& p, double d2,
                    const std::vector<Eigen::Vector3d>& pts) const {
    int c[3];
    cells_.locate(p, c);
    return cells_.for_each_neighbour(c[0], c[1], c[2], [&](std::size_t h) {
      for (int q = head_[h]; q >= 0; q = next_[static_cast<std::size_t>(q)])
        if ((pts[static_cast<std::size_t>(q)] - p).squaredNorm() < d2) return false;
      return true;
    });
  }

  void insert(int id, const Eigen::Vector3d& p) {
    const std::size_t h = cells_.index(p);
    if (next_.size() <= static_cast<std::size_t>(id)) next_.resize(static_cast<std::size_t>(id) + 1, -1);
    next_[static_cast<std::size_t>(id)] = head_[h];
    head_[h] = id;
  }

private:
  cell_geometry cells_;
  std::vector<int> head_, next_;
};

struct point_set {
  std::vector<Eigen::Vector3d> material, voids;
};

/// Random sequential addition: exactly n points outside the notches, none closer
/// than d to another (void points in the notches included).
inline point_set place_points(const region& r, const specimen_options& o, double d) {
  const int n = o.elements;
  unit_random u(o.seed);
  // Cell at least d, and not much finer than the mean spacing (memory bound when
  // the factor is small).
  const double spacing = dim_root(r.measure / n, r.dim);
  point_grid grid(r.lo, r.hi, std::max(d, 0.5 * spacing), r.dim);
  std::vector<Eigen::Vector3d> all;
  std::vector<char> is_void;
  all.reserve(static_cast<std::size_t>(n));
  const long long max_attempts = 1000LL * n + 100000;
  long long attempts = 0;
  int placed = 0;
  const double d2 = d * d;
  while (placed < n && attempts < max_attempts) {
    const Eigen::Vector3d p = r.sample(u);
    ++attempts;
    if (!grid.far_from_all(p, d2, all)) continue;
    grid.insert(static_cast<int>(all.size()), p);
    all.push_back(p);
    const bool v = r.in_notch(p);
    is_void.push_back(v ? 1 : 0);
    if (!v) ++placed;
  }
  if (placed < n) {
    std::ostringstream why;
    why << "places only " << placed << " of the " << n << " elements with the minimum distance "
        << format_number(d) << " after " << attempts << " random candidates (seed " << o.seed
        << ")";
    throw parameter_error("min_distance_factor", o.min_distance_factor,
                          r.dim == 3 ? "(0, about 0.9] in 3D (random sequential addition jams there)"
                                     : "(0, about 0.83] in 2D (random sequential addition jams there)",
                          why.str());
  }
  point_set s;
  s.material.reserve(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < all.size(); ++k) (is_void[k] ? s.voids : s.material).push_back(all[k]);
  // The seal: void points along each notch's centre line (in its long direction),
  // from end to end, spaced at most half the notch's width w: no element's cell
  // reaches the centre line, however thin the notch (see the header comment).
  for (const notch& nt : r.notches) {
    const double wy = nt.y_max - nt.y_min, wz = nt.z_max - nt.z_min;
    const bool along_y = wy >= wz;
    const double len = along_y ? wy : wz, w = along_y ? wz : wy;
    const int m = std::max(1, static_cast<int>(std::ceil(len / (0.5 * w))));
    const double x = r.lo.x() + 0.5 * (r.hi.x() - r.lo.x());
    for (int k = 0; k <= m; ++k) {
      const double t = static_cast<double>(k) / m;
      s.voids.push_back(along_y ? Eigen::Vector3d(x, nt.y_min + t * wy, 0.5 * (nt.z_min + nt.z_max))
                                : Eigen::Vector3d(x, 0.5 * (nt.y_min + nt.y_max), nt.z_min + t * wz));
    }
  }
  return s;
}

// ---- packed spheres (lattice_kind::packed_spheres) ------------------------------

/// The centres of a list of spheres in uniform cells at least `cell` wide, each
/// rebuilt from scratch (counting sort): the spheres within `cell` of one are in
/// the 27 cells around its own.
class sphere_cells {
public:
  sphere_cells(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cell)
      : cells_(lo, hi, cell, 3), start_(cells_.cell_count() + 1, 0) {}

  void fill(const std::vector<Eigen::Vector3d>& x) {
    cell_of_.resize(x.size());
    std::fill(start_.begin(), start_.end(), 0);
    for (std::size_t i = 0; i < x.size(); ++i) ++start_[(cell_of_[i] = cells_.index(x[i])) + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    item_.resize(x.size());
    std::vector<int> at(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < x.size(); ++i) item_[static_cast<std::size_t>(at[cell_of_[i]]++)] = static_cast<int>(i);
  }

  /// f(i, j) for every pair i < j in neighbouring cells, i ascending.
  template <class F>
  void for_each_pair(const std::vector<Eigen::Vector3d>& x, F&& f) const {
    for (std::size_t i = 0; i < x.size(); ++i) {
      int c[3];
      cells_.cell_of(cell_of_[i], c);
      cells_.for_each_neighbour(c[0], c[1], c[2], [&](std::size_t h) {
        for (int q = start_[h]; q < start_[h + 1]; ++q) {
          const int j = item_[static_cast<std::size_t>(q)];
          if (j > static_cast<int>(i)) f(static_cast<int>(i), j);
        }
        return true;
      });
    }
  }

private:
  cell_geometry cells_;
  std::vector<int> start_, item_;
  std::vector<std::size_t> cell_of_;
};

/// Moves a sphere of radius rad with centre p inside the shape (cylinder or prism).
inline void keep_inside(const region& r, double rad, Eigen::Vector3d& p) {
  if (r.shape == specimen::kind::cylinder) {
    const double reach = r.radius - rad, rho2 = p.x() * p.x() + p.y() * p.y();
    if (rho2 > reach * reach) {
      const double f = reach / std::sqrt(rho2);
      p.x() *= f;
      p.y() *= f;
    }
    p.z() = std::clamp(p.z(), r.lo.z() + rad, r.hi.z() - rad);
    return;
  }
  for (int k = 0; k < 3; ++k) p[k] = std::clamp(p[k], r.lo[k] + rad, r.hi[k] - rad);
}

struct sphere_packing {
  std::vector<Eigen::Vector3d> centre;
  std::vector<double> radius;
  double fraction = 0;  ///< the spheres' volume over the shape's
  int iterations = 0;
};

/// Polydisperse spheres packed without overlap to a solid fraction phi in the
/// shape, by iterative overlap removal, a simplified form of the force-biased
/// algorithm (Moscinski, Bargiel, Rycerz, Jacobs, Molecular Simulation 3 (1989)
/// 201-212; Bargiel, Moscinski, Comput. Phys. Commun. 64 (1991) 183-192):
/// the centres are drawn uniformly in the shape and the relative radii rho_i
/// uniformly in [1 - spread, 1 + spread]; the radius scale s_phi gives the target
/// fraction, and every sweep computes, for each pair overlapping at a larger
/// "outer" scale s_out (10% above s_phi at first, decaying to 0.1% above), the overlap, and moves the two centres
/// apart along their line by it, shared in inverse proportion to the spheres'
/// volumes (Jacobi: all moves from the same positions), then puts every sphere of
/// radius s_out rho_i back inside the shape. The "inner" scale s_in, the largest
/// at which no two spheres overlap, grows as the overlaps heal; the packing stops
/// at the first sweep that finds s_in >= s_phi: the spheres of radius s_phi rho_i
/// then neither overlap nor leave the shape. Arithmetic: +, -, *, /, sqrt only
/// (the builder's reproducibility rule). Past max_iterations the build fails,
/// naming the fraction reached (that of s_in).
inline sphere_packing pack_spheres(const region& r, const specimen_options& o) {
  const int n = o.elements;
  const packing_options& po = o.packing;
  const double pi = dbm::detail::pi<double>();
  unit_random u(o.seed);
  sphere_packing p;
  p.centre.resize(static_cast<std::size_t>(n));
  p.radius.resize(static_cast<std::size_t>(n));
  std::vector<double> rho(static_cast<std::size_t>(n)), weight(static_cast<std::size_t>(n));
  double rho3 = 0, rho_max = 0;
  for (std::size_t i = 0; i < rho.size(); ++i) {
    p.centre[i] = r.sample(u);
    rho[i] = 1 - po.radius_spread + 2 * po.radius_spread * u();
    rho3 += rho[i] * rho[i] * rho[i];
    weight[i] = rho[i] * rho[i] * rho[i];
    rho_max = std::max(rho_max, rho[i]);
  }
  const double s_phi = cube_root(po.solid_fraction * r.measure / (4.0 / 3.0 * pi * rho3));
  // The outer scale's excess over s_phi decays from 10% to 0.1% by 0.5% per sweep:
  // large early moves rearrange the random start, and near the end the gaps left
  // at s_out are small enough for the contacts of the gap tolerance.
  const double excess_start = 0.1, excess_end = 0.001, decay = 0.995;
  double excess = excess_start - excess_end;
  const double s_max = (1 + excess_start) * s_phi;
  if (!(2 * s_max * rho_max < r.smallest)) {
    std::ostringstream why;
    why << "gives the largest sphere a diameter " << format_number(2 * s_max * rho_max)
        << " m, not below the shape's smallest dimension " << format_number(r.smallest)
        << ": use more elements or a lower solid fraction";
    throw parameter_error("elements", n, "enough elements for the spheres to fit", why.str());
  }
  double s_out = s_max;
  for (std::size_t i = 0; i < rho.size(); ++i) keep_inside(r, s_out * rho[i], p.centre[i]);
  sphere_cells cells(r.lo, r.hi, 2 * s_max * rho_max);
  std::vector<Eigen::Vector3d> move(static_cast<std::size_t>(n));
  double best = 0;
  for (int it = 0;; ++it, excess *= decay) {
    s_out = s_phi * (1 + excess_end + excess);
    cells.fill(p.centre);
    std::fill(move.begin(), move.end(), Eigen::Vector3d::Zero());
    double s_in = s_out;
    cells.for_each_pair(p.centre, [&](int i, int j) {
      const std::size_t a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
      const Eigen::Vector3d dx = p.centre[b] - p.centre[a];
      const double sum = rho[a] + rho[b], reach = s_out * sum, d2 = dx.squaredNorm();
      if (!(d2 < reach * reach)) return;
      const double dist = std::sqrt(d2);
      s_in = std::min(s_in, dist / sum);
      // Coincident centres (probability 0, but finite): part along the index's axis.
      const Eigen::Vector3d e = dist > 0 ? Eigen::Vector3d(dx / dist) : Eigen::Vector3d::Unit(i % 3);
      const double overlap = reach - dist, share = weight[b] / (weight[a] + weight[b]);
      move[a] -= (overlap * share) * e;
      move[b] += (overlap * (1 - share)) * e;
    });
    best = std::max(best, s_in);
    if (s_in >= s_phi) {
      p.iterations = it;
      break;
    }
    if (it >= po.max_iterations) {
      const double reached = po.solid_fraction * (best / s_phi) * (best / s_phi) * (best / s_phi);
      std::ostringstream why;
      why << "is not reached after " << po.max_iterations << " sweeps (" << n << " spheres, radius spread "
          << format_number(po.radius_spread) << ", seed " << o.seed << "): the fraction reached without overlap is "
          << format_number(reached) << "; lower it or allow more sweeps (packing.max_iterations)";
      throw parameter_error("packing.solid_fraction", po.solid_fraction, "a fraction the packing reaches",
                            why.str());
    }
    for (std::size_t i = 0; i < rho.size(); ++i) {
      p.centre[i] += move[i];
      keep_inside(r, s_out * rho[i], p.centre[i]);
    }
  }
  double volume = 0;
  for (std::size_t i = 0; i < rho.size(); ++i) {
    p.radius[i] = s_phi * rho[i];
    volume += 4.0 / 3.0 * pi * p.radius[i] * p.radius[i] * p.radius[i];
  }
  p.fraction = volume / r.measure;
  return p;
}

/// The 21 low bits of x spread to every third bit.
inline std::uint64_t spread_bits_3(std::uint64_t x) {
  x &= 0x1fffffULL;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

/// The permutation that sorts the points along a 3D Morton curve of the box
/// lo-hi (one common scale for the three axes; ties broken by index).
inline std::vector<int> morton_order(const std::vector<Eigen::Vector3d>& p, const Eigen::Vector3d& lo,
                                     const Eigen::Vector3d& hi) {
  const double top = static_cast<double>((1u << 21) - 1);
  const double scale = top / (hi - lo).maxCoeff();
  std::vector<std::uint64_t> key(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      const double q = std::clamp(std::floor((p[k][a] - lo[a]) * scale), 0.0, top);
      code |= spread_bits_3(static_cast<std::uint64_t>(q)) << a;
    }
    key[k] = code;
  }
  std::vector<int> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const std::uint64_t ka = key[static_cast<std::size_t>(a)], kb = key[static_cast<std::size_t>(b)];
    return ka != kb ? ka < kb : a < b;
  });
  return order;
}

/// One side's view of a face between elements a < b.
struct half_face {
  int a, b;
  int side;  // 0: seen from a's cell, 1: from b's
  double area;
};

/// The cells of the material points (ids 0..n-1) of a filled voro++ container
/// (plain or radical), clipped by the cylinder's 1024-gon where the shape is one:
/// volumes and the faces between two material points, in the scaled coordinates
/// (x 1/d) of the container.
template <class Container>
void cells_of(const region& r, Container& con, int n, double d, std::vector<double>& volume,
              std::vector<half_face>& faces) {
  // Cylinder: the faces of the circumscribed regular 1024-gon, centre c, apothem R/d.
  const int sides = 1024;
  const double pi = dbm::detail::pi<double>();
  const double cR = r.radius / d;
  const Eigen::Vector3d c = (Eigen::Vector3d(0, 0, 0) - r.lo) / d;
  const double dphi = 2 * pi / sides;

  volume.assign(static_cast<std::size_t>(n), -1.0);
  faces.clear();
  voro::c_loop_all loop(con);
  voro::voronoicell_neighbor cell;
  std::vector<int> neighbours;
  std::vector<double> areas, verts;
  std::vector<int> planes;
  std::vector<unsigned char> marked(r.shape == specimen::kind::cylinder ? sides : 0, 0);
  std::vector<Eigen::Vector2d> normal(marked.size());
  for (std::size_t k = 0; k < normal.size(); ++k) normal[k] = polygon_normal(static_cast<int>(k), sides);
  if (loop.start()) do {
      const int id = loop.pid();
      if (id >= n) continue;  // void point
      if (!con.compute_cell(cell, loop))
        throw std::logic_error("dbm: voro++ could not compute the cell of element " +
                               std::to_string(id));
      if (r.shape == specimen::kind::cylinder) {
        double px, py, pz;
        loop.pos(px, py, pz);
        cell.vertices(px, py, pz, verts);
        planes.clear();
        for (std::size_t v = 0; v + 2 < verts.size(); v += 3) {
          const double vx = verts[v] - c.x(), vy = verts[v + 1] - c.y();
          const double rv = std::hypot(vx, vy);
          if (!(rv > cR)) continue;
          // Faces k with rv cos(theta_v - phi_k) > cR: |theta_v - phi_k| < acos(cR / rv).
          const double th = std::atan2(vy, vx), half = std::acos(cR / rv);
          const int k0 = static_cast<int>(std::floor((th - half) / dphi)) - 1;
          const int k1 = static_cast<int>(std::ceil((th + half) / dphi)) + 1;
          for (int k = k0; k <= k1; ++k) {
            const int m = ((k % sides) + sides) % sides;
            if (!marked[static_cast<std::size_t>(m)]) {
              marked[static_cast<std::size_t>(m)] = 1;
              planes.push_back(m);
            }
          }
        }
        // Cut in index order, whatever order the vertices found the faces in.
        std::sort(planes.begin(), planes.end());
        const double ox = px - c.x(), oy = py - c.y();
        for (int k : planes) {
          marked[static_cast<std::size_t>(k)] = 0;
          const Eigen::Vector2d& nk = normal[static_cast<std::size_t>(k)];
          const double nx = nk.x(), ny = nk.y();
          // Keep X . n < cR - n . (p - c), X relative to the element.
          if (!cell.nplane(nx, ny, 0.0, 2 * (cR - (nx * ox + ny * oy)), -7))
            throw std::logic_error("dbm: the cylinder wall removed the cell of element " +
                                   std::to_string(id));
        }
      }
      cell.neighbors(neighbours);
      cell.face_areas(areas);
      volume[static_cast<std::size_t>(id)] = cell.volume() * d * d * d;
      for (std::size_t f = 0; f < neighbours.size(); ++f) {
        const int j = neighbours[f];
        if (j < 0 || j >= n || j == id) continue;  // wall, void point
        faces.push_back(half_face{std::min(id, j), std::max(id, j), id < j ? 0 : 1, areas[f] * d * d});
      }
    } while (loop.inc());
  for (int k = 0; k < n; ++k)
    if (volume[static_cast<std::size_t>(k)] < 0)
      throw std::logic_error("dbm: voro++ computed no cell for element " + std::to_string(k));
}

/// Cells of the material points (ids 0..n-1) among all points (voids n..), in the
/// scaled coordinates of voro++: volumes and faces between two material points.
/// With radii (packed spheres), the radical (Laguerre) tessellation of the
/// spheres (voro++'s container_poly): the plane between two cells is where the
/// powers |x - c|^2 - R^2 are equal, and a sphere that overlaps no other lies in
/// its own cell, so two touching spheres share a face through their contact.
inline void voronoi_cells(const region& r, const std::vector<Eigen::Vector3d>& material,
                          const std::vector<Eigen::Vector3d>& voids, double d,
                          std::vector<double>& volume, std::vector<half_face>& faces,
                          const std::vector<double>* radii = nullptr) {
  const int n = static_cast<int>(material.size());
  const int total = n + static_cast<int>(voids.size());
  const Eigen::Vector3d ext = (r.hi - r.lo) / d;
  // Blocks of about voro::optimal_particles points each.
  int nb[3] = {1, 1, 1};
  if (r.dim == 3) {
    const double s = cube_root(ext.prod() * voro::optimal_particles / total);
    for (int k = 0; k < 3; ++k) nb[k] = std::max(1, static_cast<int>(std::lround(ext[k] / s)));
  } else {
    const double s = std::sqrt(ext.y() * ext.z() * voro::optimal_particles / total);
    for (int k = 1; k < 3; ++k) nb[k] = std::max(1, static_cast<int>(std::lround(ext[k] / s)));
  }
  const auto scaled = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3d q = (p - r.lo) / d;
    for (int k = 0; k < 3; ++k)  // voro++ drops a point on the upper face
      if (!(q[k] < ext[k])) q[k] = std::nextafter(ext[k], 0.0);
    return q;
  };
  const auto point = [&](int k) -> const Eigen::Vector3d& {
    return k < n ? material[static_cast<std::size_t>(k)] : voids[static_cast<std::size_t>(k - n)];
  };
  if (radii) {
    voro::container_poly con(0, ext.x(), 0, ext.y(), 0, ext.z(), nb[0], nb[1], nb[2], false, false,
                             false, 8);
    for (int k = 0; k < total; ++k) {
      const Eigen::Vector3d q = scaled(point(k));
      con.put(k, q.x(), q.y(), q.z(), k < n ? (*radii)[static_cast<std::size_t>(k)] / d : 0.0);
    }
    if (con.total_particles() != total)
      throw std::logic_error("dbm: voro++ did not store every point of the specimen");
    cells_of(r, con, n, d, volume, faces);
    return;
  }
  voro::container con(0, ext.x(), 0, ext.y(), 0, ext.z(), nb[0], nb[1], nb[2], false, false, false,
                      8);
  for (int k = 0; k < total; ++k) {
    const Eigen::Vector3d q = scaled(point(k));
    con.put(k, q.x(), q.y(), q.z());
  }
  if (con.total_particles() != total)
    throw std::logic_error("dbm: voro++ did not store every point of the specimen");
  cells_of(r, con, n, d, volume, faces);
}

inline void validate_options(const specimen_options& o) {
  if (o.elements < 2)
    throw parameter_error("elements", o.elements, "an integer >= 2", "is too few for a lattice");
  require_positive("min_distance_factor", o.min_distance_factor);
  require_positive("r_mu", o.r_mu);
  require_positive("density", o.density);
  if (!(o.drop_faces >= 0 && o.drop_faces < 1))
    throw parameter_error("drop_faces", o.drop_faces, "[0, 1)",
                          "is not a fraction of the mean Voronoi face below 1");
  if (o.lattice != lattice_kind::voronoi && o.lattice != lattice_kind::packed_spheres)
    throw parameter_error("lattice", static_cast<double>(static_cast<int>(o.lattice)),
                          "lattice_kind::voronoi or lattice_kind::packed_spheres");
  const packing_options& p = o.packing;
  if (!(p.solid_fraction > 0 && p.solid_fraction <= 0.66))
    throw parameter_error("packing.solid_fraction", p.solid_fraction, "(0, 0.66]",
                          "is not a fraction a random packing of spheres reaches (random close packing: about 0.64)");
  if (!(p.radius_spread >= 0 && p.radius_spread <= 0.9))
    throw parameter_error("packing.radius_spread", p.radius_spread, "[0, 0.9]");
  if (!(p.contact_gap >= 0 && p.contact_gap <= 1))
    throw parameter_error("packing.contact_gap", p.contact_gap, "[0, 1] (x the mean sphere radius)");
  if (p.max_iterations < 1)
    throw parameter_error("packing.max_iterations", p.max_iterations, ">= 1");
  if (o.fracture_energy != energy_scaling::eq8 && o.fracture_energy != energy_scaling::voronoi_face)
    throw parameter_error("fracture_energy", static_cast<double>(static_cast<int>(o.fracture_energy)),
                          "energy_scaling::eq8 or energy_scaling::voronoi_face");
}

/// A face shared by two material cells a < b, its area the mean of its two sides'.
struct face {
  int a, b;
  double area;
};

/// Pairs the two sides of each face (sorted by (a, b)): a face seen from one side
/// only is dropped when below `tiny` (a voro++ round-off artefact) and an internal
/// error otherwise, as are two sides that disagree on the area.
inline std::vector<face> paired_faces(std::vector<half_face>& faces, double tiny) {
  std::sort(faces.begin(), faces.end(), [](const half_face& x, const half_face& y) {
    if (x.a != y.a) return x.a < y.a;
    if (x.b != y.b) return x.b < y.b;
    return x.side < y.side;
  });
  std::vector<face> out;
  for (std::size_t f = 0; f < faces.size();) {
    const int a = faces[f].a, b = faces[f].b;
    double side_area[2] = {0, 0};
    bool seen[2] = {false, false};
    for (; f < faces.size() && faces[f].a == a && faces[f].b == b; ++f) {
      side_area[faces[f].side] += faces[f].area;
      seen[faces[f].side] = true;
    }
    if (!(seen[0] && seen[1])) {
      const double area = side_area[0] + side_area[1];
      if (area <= tiny) continue;
      std::ostringstream m;
      m << "dbm: the Voronoi face between elements " << a << " and " << b
        << " is seen from one cell only (area " << format_number(area) << ")";
      throw std::logic_error(m.str());
    }
    if (std::fabs(side_area[0] - side_area[1]) >
        tiny + 1e-9 * std::max(side_area[0], side_area[1])) {
      std::ostringstream m;
      m << "dbm: the two cells of elements " << a << " and " << b
        << " disagree on their face's area: " << format_number(side_area[0]) << " and "
        << format_number(side_area[1]);
      throw std::logic_error(m.str());
    }
    const double area = 0.5 * (side_area[0] + side_area[1]);
    if (area > 0) out.push_back(face{a, b, area});
  }
  return out;
}

/// Drops the beams of the faces below drop_faces x mean_face (the kept beams keep
/// their bits); count[k] is element k's number of beams before.
inline void drop_small_faces(specimen& s, const specimen_options& o, const std::vector<int>& count) {
  if (!(o.drop_faces > 0)) return;
  const int n = s.element_count();
  const double below = o.drop_faces * s.mean_face;
  std::vector<int> kept(static_cast<std::size_t>(n), 0);
  std::size_t w = 0;
  for (std::size_t k = 0; k < s.beams.size(); ++k) {
    const beam_site& bs = s.beams[k];
    if (bs.A_voronoi < below) continue;
    ++kept[static_cast<std::size_t>(bs.i)];
    ++kept[static_cast<std::size_t>(bs.j)];
    s.beams[w++] = bs;
  }
  s.dropped_faces = static_cast<int>(s.beams.size() - w);
  s.beams.resize(w);
  for (int k = 0; k < n; ++k)
    if (kept[static_cast<std::size_t>(k)] == 0) {
      std::ostringstream why;
      why << "leaves element " << k << " without any beam (all its "
          << count[static_cast<std::size_t>(k)] << " faces are below "
          << format_number(below) << " m^2)";
      throw parameter_error("drop_faces", o.drop_faces, "a fraction that leaves every element a beam",
                            why.str());
    }
}

/// Mass and inertia of every element from its cell: m = density V, I of the
/// sphere of volume V.
inline void set_mass_and_inertia(specimen& s, double density) {
  const double pi = dbm::detail::pi<double>();
  const std::size_t n = s.position.size();
  s.mass.resize(n);
  s.inertia.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    s.mass[q] = density * s.volume[q];
    const double R_eq = cube_root(3 * s.volume[q] / (4 * pi));
    s.inertia[q] = 0.4 * s.mass[q] * R_eq * R_eq;
  }
}

/// The packed-sphere lattice: pack_spheres, Morton order, contacts within the gap,
/// the spheres' radical tessellation, one beam per contact that shares a face.
inline specimen build_packed(const region& r, const specimen_options& o) {
  if (r.dim != 3)
    throw parameter_error("lattice", static_cast<double>(static_cast<int>(o.lattice)),
                          "lattice_kind::voronoi for the plate",
                          "packed spheres are built for the 3D shapes (cylinder, prism) only");
  sphere_packing p = pack_spheres(r, o);
  const std::vector<int> order = morton_order(p.centre, r.lo, r.hi);
  const int n = o.elements;
  specimen s;
  s.shape = r.shape;
  s.bounds = Eigen::AlignedBox3d(r.lo, r.hi);
  s.lattice = lattice_kind::packed_spheres;
  s.drop_faces = o.drop_faces;
  s.fracture_energy = o.fracture_energy;
  s.solid_fraction = p.fraction;
  s.packing_iterations = p.iterations;
  s.position.resize(static_cast<std::size_t>(n));
  s.radius.resize(static_cast<std::size_t>(n));
  double R_mean = 0, R_max = 0;
  for (int k = 0; k < n; ++k) {
    const std::size_t q = static_cast<std::size_t>(order[static_cast<std::size_t>(k)]);
    s.position[static_cast<std::size_t>(k)] = p.centre[q];
    s.radius[static_cast<std::size_t>(k)] = p.radius[q];
    R_mean += p.radius[q] / n;
    R_max = std::max(R_max, p.radius[q]);
  }
  {
    const double pi = dbm::detail::pi<double>(), w = 3 * R_mean;
    const bool cyl = r.shape == specimen::kind::cylinder;
    const Eigen::Vector3d lo = r.lo + Eigen::Vector3d::Constant(w), hi = r.hi - Eigen::Vector3d::Constant(w);
    const double inner = r.radius - w;
    double solid = 0;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d& c = s.position[static_cast<std::size_t>(k)];
      const bool inside = cyl ? (c.x() * c.x() + c.y() * c.y() < inner * inner && c.z() > lo.z() && c.z() < hi.z())
                              : ((c.array() > lo.array()).all() && (c.array() < hi.array()).all());
      const double R = s.radius[static_cast<std::size_t>(k)];
      if (inside) solid += 4.0 / 3.0 * pi * R * R * R;
    }
    const double volume = cyl ? pi * inner * inner * (hi.z() - lo.z()) : (hi - lo).prod();
    if (volume > 0 && (!cyl || inner > 0) && (hi - lo).minCoeff() > 0) s.bulk_solid_fraction = solid / volume;
  }

  // Contacts: gap = |c_i - c_j| - R_i - R_j <= contact_gap x the mean radius.
  const double gap_max = o.packing.contact_gap * R_mean;
  sphere_cells cells(r.lo, r.hi, 2 * R_max + gap_max);
  cells.fill(s.position);
  std::vector<std::pair<int, int>> contacts;
  double closest2 = std::numeric_limits<double>::infinity();
  cells.for_each_pair(s.position, [&](int i, int j) {
    const double d2 = (s.position[static_cast<std::size_t>(j)] - s.position[static_cast<std::size_t>(i)]).squaredNorm();
    closest2 = std::min(closest2, d2);
    const double reach = s.radius[static_cast<std::size_t>(i)] + s.radius[static_cast<std::size_t>(j)] + gap_max;
    if (d2 <= reach * reach) contacts.emplace_back(i, j);
  });
  std::sort(contacts.begin(), contacts.end());
  s.min_distance = std::sqrt(closest2);

  // The radical tessellation, in coordinates scaled by the mean diameter.
  const double scale = 2 * R_mean;
  std::vector<half_face> halves;
  voronoi_cells(r, s.position, {}, scale, s.volume, halves, &s.radius);
  const std::vector<face> faces = paired_faces(halves, 1e-9 * scale * scale);

  // Beams: the contacts that share a face (both lists sorted by (a, b)).
  std::vector<int> count(static_cast<std::size_t>(n), 0);
  std::size_t f = 0;
  for (const auto& c : contacts) {
    while (f < faces.size() && std::make_pair(faces[f].a, faces[f].b) < c) ++f;
    if (f < faces.size() && faces[f].a == c.first && faces[f].b == c.second) {
      const Eigen::Vector3d& pa = s.position[static_cast<std::size_t>(c.first)];
      const Eigen::Vector3d& pb = s.position[static_cast<std::size_t>(c.second)];
      s.beams.push_back(beam_site{c.first, c.second, faces[f].area, 0.0, (pb - pa).norm()});
      ++count[static_cast<std::size_t>(c.first)];
      ++count[static_cast<std::size_t>(c.second)];
    } else {
      ++s.contacts_without_face;
    }
  }
  // A sphere with no contact (a rattler of the packing) is bonded to the Laguerre
  // neighbour with the smallest gap: every element needs a beam.
  std::vector<int> nearest(static_cast<std::size_t>(n), -1);
  std::vector<double> nearest_gap(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<double> nearest_area(static_cast<std::size_t>(n), 0);
  for (const face& fc : faces) {
    const std::size_t a = static_cast<std::size_t>(fc.a), b = static_cast<std::size_t>(fc.b);
    const double g = (s.position[b] - s.position[a]).norm() - s.radius[a] - s.radius[b];
    for (const auto& [self, other] : {std::make_pair(a, b), std::make_pair(b, a)})
      if (count[self] == 0 && g < nearest_gap[self]) {
        nearest_gap[self] = g;
        nearest[self] = static_cast<int>(other);
        nearest_area[self] = fc.area;
      }
  }
  for (int k = 0; k < n; ++k) {
    const std::size_t q = static_cast<std::size_t>(k);
    if (count[q] > 0) continue;
    if (nearest[q] < 0) {
      std::ostringstream why;
      why << "leaves element " << k << " without any Laguerre neighbour";
      throw parameter_error("elements", n, "a count for which every element has a neighbour", why.str());
    }
    const int other = nearest[q];
    const int a = std::min(k, other), b = std::max(k, other);
    s.beams.push_back(beam_site{a, b, nearest_area[q], 0.0,
                                (s.position[static_cast<std::size_t>(b)] - s.position[static_cast<std::size_t>(a)]).norm()});
    ++count[q];
    ++count[static_cast<std::size_t>(other)];
    ++s.rattlers;
  }
  std::sort(s.beams.begin(), s.beams.end(),
            [](const beam_site& x, const beam_site& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });

  double face_sum = 0;
  for (const beam_site& bs : s.beams) face_sum += bs.A_voronoi;
  if (!s.beams.empty()) s.mean_face = face_sum / static_cast<double>(s.beams.size());
  set_mass_and_inertia(s, o.density);
  set_beam_radius_ratio(s, o.r_mu);
  drop_small_faces(s, o, count);
  return s;
}

/// Everything after the shape: points, order, cells, beams, element properties.
inline specimen build(const region& r, const specimen_options& o) {
  validate_options(o);
  const int n = o.elements;
  if (!(r.measure > 0))
    throw parameter_error(r.dim == 3 ? "volume" : "area", r.measure, "> 0",
                          "leaves an empty specimen");
  if (o.lattice == lattice_kind::packed_spheres) return build_packed(r, o);
  const double d = o.min_distance_factor * dim_root(r.measure / n, r.dim);
  if (!(d < r.smallest)) {
    std::ostringstream why;
    why << "exceeds the specimen's smallest dimension " << format_number(r.smallest)
        << " (min_distance_factor " << format_number(o.min_distance_factor) << ", " << n
        << " elements): use more elements or a smaller factor";
    throw parameter_error("min_distance", d, "< " + format_number(r.smallest), why.str());
  }

  for (std::size_t q = 0; q < r.notches.size(); ++q) {
    const notch& nt = r.notches[q];
    const double w = std::min(nt.y_max - nt.y_min, nt.z_max - nt.z_min);
    if (!(w >= 0.01 * d))
      throw parameter_error("plate.notches[" + std::to_string(q) + "] width", w,
                            ">= 0.01 min_distance = " + format_number(0.01 * d),
                            "is too thin for this lattice (its seal has a void point every "
                            "half width)");
  }

  point_set pts = place_points(r, o, d);
  const std::vector<int> order = morton_order(pts.material, r.lo, r.hi);

  specimen s;
  s.shape = r.shape;
  s.planar = r.dim == 2;
  s.bounds = Eigen::AlignedBox3d(r.lo, r.hi);
  s.min_distance = d;
  s.drop_faces = o.drop_faces;
  s.fracture_energy = o.fracture_energy;
  s.notches = r.notches;
  s.position.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    s.position[static_cast<std::size_t>(k)] = pts.material[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];

  std::vector<half_face> faces;
  voronoi_cells(r, s.position, pts.voids, d, s.volume, faces);

  const double tiny = 1e-9 * d * d;
  for (const face& f : paired_faces(faces, tiny)) {
    const Eigen::Vector3d& pa = s.position[static_cast<std::size_t>(f.a)];
    const Eigen::Vector3d& pb = s.position[static_cast<std::size_t>(f.b)];
    bool crosses = false;
    for (const notch& nt : r.notches) crosses = crosses || segment_crosses_notch(pa, pb, nt);
    if (crosses) continue;
    s.beams.push_back(beam_site{f.a, f.b, f.area, 0.0, (pb - pa).norm()});
  }

  // Element radius (from every Voronoi neighbour, dropped faces included), mass,
  // inertia.
  std::vector<double> sum(static_cast<std::size_t>(n), 0.0);
  std::vector<int> count(static_cast<std::size_t>(n), 0);
  double face_sum = 0;
  for (const beam_site& bs : s.beams) {
    sum[static_cast<std::size_t>(bs.i)] += bs.length;
    sum[static_cast<std::size_t>(bs.j)] += bs.length;
    ++count[static_cast<std::size_t>(bs.i)];
    ++count[static_cast<std::size_t>(bs.j)];
    face_sum += bs.A_voronoi;
  }
  if (!s.beams.empty()) s.mean_face = face_sum / static_cast<double>(s.beams.size());
  s.radius.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const std::size_t q = static_cast<std::size_t>(k);
    if (count[q] == 0) {
      std::ostringstream why;
      const Eigen::Vector3d& p = s.position[q];
      why << "leaves element " << k << " at (" << format_number(p.x()) << ", "
          << format_number(p.y()) << ", " << format_number(p.z()) << ") without any beam";
      throw parameter_error("elements", n,
                            "a count for which every element has a beam (isolated by notches?)",
                            why.str());
    }
    s.radius[q] = 0.5 * sum[q] / count[q];
  }
  set_mass_and_inertia(s, o.density);
  set_beam_radius_ratio(s, o.r_mu);

  drop_small_faces(s, o, count);
  return s;
}

}  // namespace detail

/// Cylinder of paper 3.2 (70 mm long, radius 35 mm, about 5700 elements there).
inline specimen build_specimen(const cylinder& c, const specimen_options& o) {
  dbm::detail::require_positive("cylinder.radius", c.radius);
  dbm::detail::require_positive("cylinder.length", c.length);
  detail::region r;
  r.shape = specimen::kind::cylinder;
  r.dim = 3;
  r.lo = Eigen::Vector3d(-c.radius, -c.radius, 0);
  r.hi = Eigen::Vector3d(c.radius, c.radius, c.length);
  r.radius = c.radius;
  r.measure = dbm::detail::circular_section(c.radius).A * c.length;
  r.smallest = std::min(2 * c.radius, c.length);
  specimen s = detail::build(r, o);
  s.section_area = dbm::detail::circular_section(c.radius).A;
  return s;
}

inline specimen build_specimen(const prism& p, const specimen_options& o) {
  dbm::detail::require_positive("prism.lx", p.lx);
  dbm::detail::require_positive("prism.ly", p.ly);
  dbm::detail::require_positive("prism.lz", p.lz);
  detail::region r;
  r.shape = specimen::kind::prism;
  r.dim = 3;
  r.lo = Eigen::Vector3d(0, 0, 0);
  r.hi = Eigen::Vector3d(p.lx, p.ly, p.lz);
  r.measure = p.lx * p.ly * p.lz;
  r.smallest = std::min({p.lx, p.ly, p.lz});
  specimen s = detail::build(r, o);
  s.section_area = p.lx * p.ly;
  return s;
}

/// 2D plate (paper 4): one layer of elements in the y-z plane at x = thickness / 2.
inline specimen build_specimen(const plate& p, const specimen_options& o) {
  dbm::detail::require_positive("plate.width", p.width);
  dbm::detail::require_positive("plate.height", p.height);
  dbm::detail::require_positive("plate.thickness", p.thickness);
  for (std::size_t k = 0; k < p.notches.size(); ++k) {
    const notch& n = p.notches[k];
    const std::string at = "plate.notches[" + std::to_string(k) + "].";
    const auto within = [&](const std::string& name, double v, double hi) {
      if (!(v >= 0 && v <= hi))
        throw parameter_error(at + name, v, "[0, " + dbm::detail::format_number(hi) + "]");
    };
    within("y_min", n.y_min, p.width);
    within("y_max", n.y_max, p.width);
    within("z_min", n.z_min, p.height);
    within("z_max", n.z_max, p.height);
    if (!(n.y_max > n.y_min))
      throw parameter_error(at + "y_max", n.y_max, "> y_min = " + dbm::detail::format_number(n.y_min));
    if (!(n.z_max > n.z_min))
      throw parameter_error(at + "z_max", n.z_max, "> z_min = " + dbm::detail::format_number(n.z_min));
  }
  detail::region r;
  r.shape = specimen::kind::plate;
  r.dim = 2;
  r.lo = Eigen::Vector3d(0, 0, 0);
  r.hi = Eigen::Vector3d(p.thickness, p.width, p.height);
  r.notches = p.notches;
  // Material area: the plate less the union of the notches.
  const double notched = detail::notched_area(0, p.width, 0, p.height, p.notches);
  r.measure = std::max(0.0, p.width * p.height - notched);
  r.smallest = std::min(p.width, p.height);
  specimen s = detail::build(r, o);
  s.section_area = p.thickness * p.width;
  return s;
}

// ---- fracture-energy scaling ---------------------------------------------------

/// The factor by which the material's G_f,I is multiplied for beam b so that the
/// kernel's eq 8, G_f,I* = (A / A_voronoi) x (factor G_f,I), gives the scaling e:
/// 1 for eq8, (A_voronoi / A)^2 for voronoi_face (A = pi r^2). Pass the product
/// as that beam's G_f,I (integrator's beam_damage_map); the snap-back check then
/// applies to the beam's own energy.
inline double fracture_energy_factor(const beam_site& b, energy_scaling e) {
  if (e == energy_scaling::eq8) return 1.0;
  const double A = dbm::detail::circular_section(b.radius).A;
  const double ratio = b.A_voronoi / A;
  return ratio * ratio;
}

/// The same with the scaling the specimen was built with.
inline double fracture_energy_factor(const specimen& s, int beam) {
  return fracture_energy_factor(s.beams.at(static_cast<std::size_t>(beam)), s.fracture_energy);
}

// ---- diagnostics ----------------------------------------------------------------

/// Summary of a distribution: quantiles by linear interpolation between the
/// sorted values (value at rank h = (n - 1) p, numpy's default).
struct distribution {
  std::size_t count = 0;
  double min = 0, mean = 0, median = 0, p90 = 0, p99 = 0, max = 0;
};

/// How many faces are smaller than fraction x the mean face, and their share of
/// the beams.
struct small_faces {
  double fraction = 0;
  int count = 0;
  double share = 0;
};

/// How many beams have q = A / A_voronoi above a threshold, and their share.
struct q_above {
  double threshold = 0;
  int count = 0;
  double share = 0;
};

/// The beams crossing a plane normal to one axis through the middle of the
/// specimen's bounds (element centres on either side), restricted to the faces
/// of at least min_face_fraction x the mean face. A_section is the material's
/// area on that plane. For a flat mode I* crack on the plane (each crossing beam
/// broken in mode I*, nothing else):
///   S_eq8          = sum A^2 / A_voronoi / A_section: dissipated / (A_section G_f,I)
///                    with eq 8 (each beam dissipates A G_f,I* = (A^2 / A_voronoi) G_f,I);
///   S_voronoi_face = sum A_voronoi / A_section: the same ratio with the
///                    voronoi_face scaling (each beam dissipates A_voronoi G_f,I);
///                    the area of the crossing faces over the section (>= 1 for a
///                    complete lattice: the faces separate the two sides).
///   projected      = sum A_voronoi |n . axis| / A_section, n the beam's direction
///                    (the faces' normal, which points to the far side for every
///                    crossing face): the crossing faces close the union of the
///                    cells on one side, so by the divergence theorem this is 1 for
///                    a complete lattice of a prism, the 1024-gon's area over the
///                    circle's (1 + 3.1e-6) for the cylinder normal to its axis, and
///                    below 1 by the faces dropped.
///   beam_section   = sum A / A_section: the beams' own section per unit area.
/// The sum over a single plane of S_eq8 with every face is set by the few
/// faces far below the mean that the plane happens to cut (q up to 1e9); the
/// averages over every plane normal to the axis do not depend on where it is:
///   S_eq8_averaged = sum over all beams of (A^2 / A_voronoi) |dx_axis| / V, V the
///                    cells' volume: the mean over the planes of the dissipated
///                    energy, per unit of the mean section and of G_f,I (for a
///                    prism, or the cylinder along z, the mean of S_eq8 over the
///                    planes from one end to the other);
///   S_voronoi_face_averaged = the same with A_voronoi.
struct plane_sum {
  int axis = 0;  ///< 0 x, 1 y, 2 z
  double position = 0, A_section = 0, min_face_fraction = 0;
  int beams = 0;
  double S_eq8 = 0, S_voronoi_face = 0, projected = 0, beam_section = 0;
  double S_eq8_averaged = 0, S_voronoi_face_averaged = 0;
};

struct diagnostics_options {
  std::vector<double> face_fractions{0.01, 0.05, 0.2};   ///< small_faces below these x mean face
  std::vector<double> q_thresholds{1, 10, 1e4};          ///< q_above these
  std::vector<double> plane_face_fractions{0, 0.05, 0.2};  ///< plane sums over faces >= these x mean
};

struct lattice_diagnostics {
  int elements = 0, beams = 0;
  double mean_coordination = 0;   ///< 2 beams / elements
  int min_coordination = 0, max_coordination = 0;
  double min_distance = 0;        ///< d, the builder's minimum distance
  /// The mean face the fractions refer to: specimen::mean_face (every face,
  /// dropped ones included) when set, else the mean A_voronoi of the beams.
  double mean_face = 0;
  distribution q;            ///< A / A_voronoi, A = pi r^2
  distribution length_ratio; ///< L0 / d
  distribution face_ratio;   ///< A_voronoi / mean_face
  std::vector<small_faces> small;
  std::vector<q_above> large_q;
  std::vector<plane_sum> planes;  ///< per axis x, y, z, per plane_face_fraction
};

namespace detail {

inline distribution summarise(std::vector<double> v) {
  distribution d;
  d.count = v.size();
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  const auto at = [&](double p) {
    const double h = (static_cast<double>(v.size()) - 1) * p;
    const std::size_t k = static_cast<std::size_t>(std::floor(h));
    if (k + 1 >= v.size()) return v.back();
    return v[k] + (h - static_cast<double>(k)) * (v[k + 1] - v[k]);
  };
  double sum = 0;
  for (double x : v) sum += x;
  d.min = v.front();
  d.max = v.back();
  d.mean = sum / static_cast<double>(v.size());
  d.median = at(0.5);
  d.p90 = at(0.9);
  d.p99 = at(0.99);
  return d;
}

/// Length of [lo, hi] covered by the union of the intervals.
inline double covered_length(std::vector<std::pair<double, double>> iv, double lo, double hi) {
  for (auto& x : iv) x = {std::max(x.first, lo), std::min(x.second, hi)};
  std::sort(iv.begin(), iv.end());
  double total = 0, end = lo;
  for (const auto& x : iv) {
    if (!(x.second > x.first)) continue;
    const double a = std::max(x.first, end);
    if (x.second > a) total += x.second - a;
    end = std::max(end, x.second);
  }
  return total;
}

}  // namespace detail

/// Area of material on the plane normal to axis (0 x, 1 y, 2 z) through the middle
/// of the specimen's bounds. Cylinder (axis z, radius and length from the
/// bounds): pi R^2 normal to z, 2 R L normal to x or y (the 1024-gon's 3e-6
/// neglected). Prism: the product of the two other extents. Plate: thickness x
/// the plate's extent on the plane less the notches the plane cuts (normal to x,
/// the plate's area less its notches: no beam crosses that plane).
inline double mid_plane_area(const specimen& s, int axis) {
  if (axis < 0 || axis > 2) throw parameter_error("axis", axis, "0, 1 or 2");
  const Eigen::Vector3d e = s.bounds.sizes(), c = s.bounds.center();
  const double pi = dbm::detail::pi<double>();
  switch (s.shape) {
    case specimen::kind::cylinder: {
      const double R = 0.5 * e.x();
      return axis == 2 ? pi * R * R : 2 * R * e.z();
    }
    case specimen::kind::prism:
      return axis == 0 ? e.y() * e.z() : axis == 1 ? e.x() * e.z() : e.x() * e.y();
    case specimen::kind::plate:
    default: {
      const Eigen::Vector3d lo = s.bounds.min(), hi = s.bounds.max();
      std::vector<std::pair<double, double>> cut;
      if (axis == 0) {
        // The plate's area in the y-z plane less the notches.
        return e.y() * e.z() - detail::notched_area(lo.y(), hi.y(), lo.z(), hi.z(), s.notches);
      }
      for (const notch& n : s.notches) {
        if (axis == 1 && c.y() >= n.y_min && c.y() <= n.y_max) cut.push_back({n.z_min, n.z_max});
        if (axis == 2 && c.z() >= n.z_min && c.z() <= n.z_max) cut.push_back({n.y_min, n.y_max});
      }
      const double along = axis == 1 ? e.z() : e.y();
      const double l0 = axis == 1 ? lo.z() : lo.y(), l1 = axis == 1 ? hi.z() : hi.y();
      return e.x() * (along - detail::covered_length(cut, l0, l1));
    }
  }
}

/// Diagnostics of a lattice: coordination, distributions of q = A / A_voronoi,
/// L0 / d and A_voronoi / mean face, the small faces, and the plane sums S
/// (plane_sum) through the middle of the specimen normal to each axis. Throws
/// parameter_error for a specimen without elements or beams, a non-positive
/// min_distance or total cell volume, or a beam of non-positive face, radius or length, and for
/// negative or non-finite fractions or thresholds.
inline lattice_diagnostics diagnose(const specimen& s, const diagnostics_options& o = {}) {
  const int n = s.element_count();
  if (n < 1) throw parameter_error("elements", n, ">= 1", "leaves nothing to diagnose");
  if (s.beams.empty()) throw parameter_error("beams", 0, ">= 1", "leaves nothing to diagnose");
  dbm::detail::require_positive("min_distance", s.min_distance);
  for (double f : o.face_fractions) dbm::detail::require_non_negative("face_fractions", f);
  for (double f : o.plane_face_fractions) dbm::detail::require_non_negative("plane_face_fractions", f);
  for (double t : o.q_thresholds) dbm::detail::require_positive("q_thresholds", t);
  const double pi = dbm::detail::pi<double>();

  lattice_diagnostics g;
  g.elements = n;
  g.beams = s.beam_count();
  g.mean_coordination = s.mean_coordination();
  g.min_distance = s.min_distance;
  std::vector<int> degree(static_cast<std::size_t>(n), 0);
  std::vector<double> q, lr, fr;
  q.reserve(s.beams.size());
  lr.reserve(s.beams.size());
  double face_sum = 0;
  for (const beam_site& b : s.beams) {
    if (b.i < 0 || b.j < 0 || b.i >= n || b.j >= n || b.i == b.j)
      throw parameter_error("beam element index", std::max(b.i, b.j),
                            "distinct indices in [0, " + std::to_string(n - 1) + "]");
    dbm::detail::require_positive("A_voronoi", b.A_voronoi);
    dbm::detail::require_positive("radius", b.radius);
    dbm::detail::require_positive("length", b.length);
    ++degree[static_cast<std::size_t>(b.i)];
    ++degree[static_cast<std::size_t>(b.j)];
    q.push_back(pi * b.radius * b.radius / b.A_voronoi);
    lr.push_back(b.length / s.min_distance);
    face_sum += b.A_voronoi;
  }
  g.min_coordination = *std::min_element(degree.begin(), degree.end());
  g.max_coordination = *std::max_element(degree.begin(), degree.end());
  g.mean_face = s.mean_face > 0 ? s.mean_face : face_sum / static_cast<double>(s.beams.size());
  fr.reserve(s.beams.size());
  for (const beam_site& b : s.beams) fr.push_back(b.A_voronoi / g.mean_face);
  const double nb = static_cast<double>(s.beams.size());
  for (double f : o.face_fractions) {
    small_faces sf;
    sf.fraction = f;
    for (double x : fr) sf.count += x < f ? 1 : 0;
    sf.share = sf.count / nb;
    g.small.push_back(sf);
  }
  for (double t : o.q_thresholds) {
    q_above a;
    a.threshold = t;
    for (double x : q) a.count += x > t ? 1 : 0;
    a.share = a.count / nb;
    g.large_q.push_back(a);
  }
  double volume = 0;
  for (double v : s.volume) volume += v;
  dbm::detail::require_positive("volume", volume);
  for (int axis = 0; axis < 3; ++axis) {
    const double c = s.bounds.center()[axis];
    const double A_section = mid_plane_area(s, axis);
    for (double f : o.plane_face_fractions) {
      plane_sum p;
      p.axis = axis;
      p.position = c;
      p.A_section = A_section;
      p.min_face_fraction = f;
      for (const beam_site& b : s.beams) {
        const double xi = s.position[static_cast<std::size_t>(b.i)][axis];
        const double xj = s.position[static_cast<std::size_t>(b.j)][axis];
        if (b.A_voronoi < f * g.mean_face) continue;
        const double A = pi * b.radius * b.radius;
        p.S_eq8_averaged += A * A / b.A_voronoi * std::fabs(xj - xi);
        p.S_voronoi_face_averaged += b.A_voronoi * std::fabs(xj - xi);
        if ((xi < c) == (xj < c)) continue;
        const double cosine = std::fabs(xj - xi) /
                              (s.position[static_cast<std::size_t>(b.j)] - s.position[static_cast<std::size_t>(b.i)]).norm();
        ++p.beams;
        p.S_eq8 += A * A / b.A_voronoi;
        p.S_voronoi_face += b.A_voronoi;
        p.projected += b.A_voronoi * cosine;
        p.beam_section += A;
      }
      p.S_eq8_averaged /= volume;
      p.S_voronoi_face_averaged /= volume;
      if (A_section > 0) {
        p.S_eq8 /= A_section;
        p.S_voronoi_face /= A_section;
        p.projected /= A_section;
        p.beam_section /= A_section;
      }
      g.planes.push_back(p);
    }
  }
  g.q = detail::summarise(std::move(q));
  g.length_ratio = detail::summarise(std::move(lr));
  g.face_ratio = detail::summarise(std::move(fr));
  return g;
}

}  // namespace dbm::lattice
