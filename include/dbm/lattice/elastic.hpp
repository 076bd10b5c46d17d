// dbm — static small-strain response of a lattice, and the elastic calibration
// of the micro parameters (docs/model.md section 8.5; paper 3.1, Table 3).
//
// The linear stiffness of every beam is the finite-difference derivative of the
// same per-beam kernel the dynamic runs use (update_beam with the elastic
// model), assembled into a sparse matrix and solved with Eigen's conjugate
// gradient (incomplete-Cholesky preconditioner): the macro modulus and Poisson
// ratio of a lattice come from one linear solve instead of a long quasi-static
// dynamic run.
//
// Macro tension test (along z): elements within one minimum distance of the
// bottom face have u_z = 0, those near the top face u_z = delta; two bottom
// elements also lose the in-plane rigid motions (x, y of one, y of another).
// Lateral faces are free.  A planar specimen (a plate) has its out-of-plane
// degrees of freedom held, as in its dynamic runs.  E_M = (top reaction / section area) / strain with
// strain = delta / (distance between the two layers' mean heights);
// nu_M = -(lateral strain) / strain, the lateral strain fitted (least squares of
// u_x x + u_y y over x^2 + y^2) on the elements of the middle half of the height.
#pragma once

#include <dbm/beam_update.hpp>
#include <dbm/error.hpp>

#include <Eigen/Sparse>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace dbm {
namespace lattice {

/// Result of the static small-strain tension test.
struct elastic_response {
  double E_macro;   ///< macro Young modulus along z
  double nu_macro;  ///< macro Poisson ratio
  double force;     ///< reaction on the top layer
  double strain;    ///< imposed strain
};

namespace detail {

template <class Specimen>
double beam_radius(const Specimen& s, const typename decltype(Specimen::beams)::value_type& b,
                   double r_mu) {
  return r_mu < 0 ? b.radius : r_mu * 0.5 * (s.radius[b.i] + s.radius[b.j]);
}

/// 12x12 stiffness of one beam at rest, K = -d(loads)/d(q), q = (u1, phi1, u2,
/// phi2) in the world frame, by central differences of update_beam.
inline Eigen::Matrix<double, 12, 12> beam_stiffness(const damaging_beam<double>& beam,
                                                    const element_state<double>& e1,
                                                    const element_state<double>& e2) {
  using V = Eigen::Vector3d;
  Eigen::Matrix<double, 12, 12> K;
  const double L0 = beam.bond.props.L0;
  auto loads = [&](int col, double s) {
    element_state<double> a = e1, b = e2;
    element_state<double>& e = col < 6 ? a : b;
    const int k = col % 3;
    // Relative steps 1e-6: truncation O(h^2) ~ 1e-12, rounding ~ eps / h ~ 2e-10.
    if (col % 6 < 3) e.position[k] += s * 1e-6 * L0;
    else e.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(s * 1e-6, V::Unit(k))) * e.orientation;
    damaging_beam<double> copy = beam;
    const auto l = update_beam<model<effect::none>>(copy, a, b).loads;
    Eigen::Matrix<double, 12, 1> f;
    f << l.force_1, l.moment_1, l.force_2, l.moment_2;
    return f;
  };
  for (int c = 0; c < 12; ++c) {
    const double h = c % 6 < 3 ? 1e-6 * L0 : 1e-6;
    K.col(c) = -(loads(c, 1) - loads(c, -1)) / (2 * h);
  }
  return K;
}

/// Refuses, naming the quantity, a lattice the static test cannot read: fewer
/// than two elements, element radii not one per element, non-finite centres,
/// a beam whose ends are out of range or coincide, a non-positive element or
/// beam radius where it is used, and a non-positive section or boundary layer.
template <class Specimen>
void require_lattice(const Specimen& s, double r_mu) {
  const int n = static_cast<int>(s.position.size());
  if (n < 2) throw parameter_error("elements", n, ">= 2", "is too small a lattice");
  const bool element_radii = !(r_mu < 0);  // as beam_radius: r_mu (R_i + R_j) / 2
  if (element_radii && s.radius.size() != s.position.size())
    throw parameter_error("element radii", double(s.radius.size()),
                          "one per element (" + std::to_string(n) + ")");
  for (int i = 0; i < n; ++i)
    if (!s.position[i].allFinite())
      throw parameter_error("position of element " + std::to_string(i), s.position[i].norm(), "finite");
  for (std::size_t k = 0; k < s.beams.size(); ++k) {
    const auto& b = s.beams[k];
    const std::string name = "beam " + std::to_string(k);
    if (b.i < 0 || b.i >= n || b.j < 0 || b.j >= n || b.i == b.j)
      throw parameter_error(name + " element index", double(b.i < 0 || b.i >= n ? b.i : b.j),
                            "two different elements in [0, " + std::to_string(n) + ")");
    const double r = beam_radius(s, b, r_mu);
    if (!(r > 0) || !std::isfinite(r))
      throw parameter_error(name + " radius", r,
                            element_radii ? "finite and > 0 (r_mu x the mean of its elements' radii)"
                                     : "finite and > 0");
  }
  dbm::detail::require_positive("section_area", s.section_area);
  dbm::detail::require_positive("min_distance (boundary layer)", s.min_distance);
}

/// Whether s is a 2D scene: its `planar` member when it has one.
template <class Specimen>
auto is_planar(const Specimen& s, int) -> decltype(bool(s.planar)) {
  return s.planar;
}
template <class Specimen>
bool is_planar(const Specimen&, long) {
  return false;
}

}  // namespace detail

/// A host's own lattice as the static test and the calibration read it: fill
/// it from the host's elements and bonds (the reference builder's specimen has
/// the same members, and any struct with them works). The test pulls along z:
/// a host turns its lattice so that the loading axis is z.
struct lattice_geometry {
  struct bond {
    int i, j;          ///< element indices, i != j
    double A_voronoi;  ///< the shared face's area (not used by the elastic response)
    double radius;     ///< the beam's radius, used when r_mu < 0
  };
  std::vector<Eigen::Vector3d> position;  ///< element centres (m)
  std::vector<double> radius;              ///< element radii R_i (m): beam radius r_mu (R_i + R_j) / 2
  std::vector<bond> beams;
  double min_distance = 0;  ///< thickness of the bottom and top layers the test holds (m)
  double section_area = 0;  ///< area of the section normal to z (m^2): E_M = reaction / area / strain
};

/// Static small-strain tension along z of the lattice of specimen s (a
/// lattice_geometry, the builder's specimen, or anything with position, radius
/// (element radii), beams{i, j, A_voronoi, radius}, min_distance, section_area),
/// beams of modulus E_mu and Poisson ratio nu_mu. Beam radius r_mu (R_i + R_j) / 2
/// when r_mu >= 0 (0 is refused as a zero radius), else each beam's own. Throws parameter_error for a lattice
/// detail::require_lattice refuses.
template <class Specimen>
elastic_response elastic_tension(const Specimen& s, double E_mu, double nu_mu, double r_mu = -1,
                                 double strain = 1e-6) {
  dbm::detail::require_positive("E_mu", E_mu);
  dbm::detail::require_open_interval("nu_mu", nu_mu, -1.0, 0.5);
  dbm::detail::require_positive("strain", strain);
  detail::require_lattice(s, r_mu);
  const int n = static_cast<int>(s.position.size());
  using Sp = Eigen::SparseMatrix<double>;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(s.beams.size() * 144);
  for (const auto& b : s.beams) {
    const element_state<double> e1{s.position[b.i], Eigen::Quaterniond::Identity()};
    const element_state<double> e2{s.position[b.j], Eigen::Quaterniond::Identity()};
    damaging_beam<double> beam{};  // elastic: the damage constants are not used
    beam.bond = make_beam_bond(b.i, b.j, e1, e2, E_mu, nu_mu, detail::beam_radius(s, b, r_mu));
    beam.A_voronoi = b.A_voronoi;
    const auto K = detail::beam_stiffness(beam, e1, e2);
    const int base[2] = {6 * b.i, 6 * b.j};
    for (int r = 0; r < 12; ++r)
      for (int c = 0; c < 12; ++c)
        triplets.emplace_back(base[r / 6] + r % 6, base[c / 6] + c % 6, K(r, c));
  }
  Sp K(6 * n, 6 * n);
  K.setFromTriplets(triplets.begin(), triplets.end());
  K = Sp(0.5 * (K + Sp(K.transpose())));  // symmetric to rounding; make it exact

  // Boundary layers and the rigid-motion constraints.
  double zmin = 1e300, zmax = -1e300;
  for (const auto& x : s.position) zmin = std::min(zmin, x.z()), zmax = std::max(zmax, x.z());
  const double layer = s.min_distance;
  std::vector<int> bottom, top;
  for (int i = 0; i < n; ++i) {
    if (s.position[i].z() < zmin + layer) bottom.push_back(i);
    else if (s.position[i].z() > zmax - layer) top.push_back(i);
  }
  if (bottom.size() < 2 || top.empty())
    throw parameter_error("boundary layer elements", double(std::min(bottom.size(), top.size())),
                          ">= 2 at the bottom and >= 1 at the top");
  auto z_mean = [&](const std::vector<int>& g) {
    double z = 0;
    for (int i : g) z += s.position[i].z();
    return z / double(g.size());
  };
  const double gauge = z_mean(top) - z_mean(bottom);
  const double delta = strain * gauge;
  std::vector<double> value(6 * n, 0.0);
  std::vector<char> fixed(6 * n, 0);
  for (int i : bottom) fixed[6 * i + 2] = 1;
  for (int i : top) fixed[6 * i + 2] = 1, value[6 * i + 2] = delta;
  // In-plane rigid motions: x, y of the bottom element nearest the axis (x = y =
  // 0 for a cylinder; the bottom layer's centroid in general) and y of the
  // bottom element farthest from it in x.
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int i : bottom) c += s.position[i].template head<2>();
  c /= double(bottom.size());
  int a = bottom[0], f = bottom[0];
  for (int i : bottom) {
    if ((s.position[i].template head<2>() - c).norm() < (s.position[a].template head<2>() - c).norm()) a = i;
    if (s.position[i].x() > s.position[f].x()) f = i;
  }
  if (detail::is_planar(s, 0)) {
    // A 2D scene (plate in the y-z plane): no x motion, rotation about x only,
    // as effect::planar in the dynamic runs; the in-plane rigid translation is
    // y of one bottom element (the bottom's u_z already stops the rotation).
    for (int i = 0; i < n; ++i) fixed[6 * i] = fixed[6 * i + 4] = fixed[6 * i + 5] = 1;
    fixed[6 * a + 1] = 1;
  } else {
    fixed[6 * a] = fixed[6 * a + 1] = fixed[6 * f + 1] = 1;
  }

  // Reduced system K_ff u_f = -K_fp u_p.
  std::vector<int> map(6 * n, -1);
  int nf = 0;
  for (int d = 0; d < 6 * n; ++d)
    if (!fixed[d]) map[d] = nf++;
  std::vector<Eigen::Triplet<double>> tf;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf);
  for (int col = 0; col < K.outerSize(); ++col)
    for (Sp::InnerIterator it(K, col); it; ++it) {
      const int r = int(it.row()), cidx = int(it.col());
      if (map[r] < 0) continue;
      if (map[cidx] >= 0) tf.emplace_back(map[r], map[cidx], it.value());
      else rhs[map[r]] -= it.value() * value[cidx];
    }
  Sp Kff(nf, nf);
  Kff.setFromTriplets(tf.begin(), tf.end());
  // Conjugate gradients with an incomplete Cholesky preconditioner: a direct
  // LDL^T of a 3D lattice with ~14 neighbours per element fills in too much
  // (seconds at 1700 elements, minutes at 5700).
  Eigen::ConjugateGradient<Sp, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>> solver;
  solver.setTolerance(1e-10);
  solver.setMaxIterations(20000);
  solver.compute(Kff);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("dbm::lattice::elastic_tension: preconditioner failed (a floating element?)");
  const Eigen::VectorXd uf = solver.solve(rhs);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("dbm::lattice::elastic_tension: no convergence after " +
                             std::to_string(solver.iterations()) + " iterations (error " +
                             dbm::detail::format_number(solver.error()) + ")");
  Eigen::VectorXd u(6 * n);
  for (int d = 0; d < 6 * n; ++d) u[d] = map[d] >= 0 ? uf[map[d]] : value[d];
  const Eigen::VectorXd F = K * u;  // external loads needed (reactions at fixed dofs)

  elastic_response r;
  r.strain = strain;
  r.force = 0;
  for (int i : top) r.force += F[6 * i + 2];
  r.E_macro = r.force / s.section_area / strain;
  // Lateral strain on the middle half of the height, about the band's centroid.
  double num = 0, den = 0;
  Eigen::Vector2d uc = Eigen::Vector2d::Zero(), xc = Eigen::Vector2d::Zero();
  std::vector<int> band;
  for (int i = 0; i < n; ++i)
    if (std::abs(s.position[i].z() - 0.5 * (zmin + zmax)) < 0.25 * (zmax - zmin)) band.push_back(i);
  for (int i : band) uc += u.template segment<2>(6 * i), xc += s.position[i].template head<2>();
  uc /= double(band.size());
  xc /= double(band.size());
  for (int i : band) {
    const Eigen::Vector2d x = s.position[i].template head<2>() - xc;
    num += x.dot(u.template segment<2>(6 * i) - uc);
    den += x.squaredNorm();
  }
  r.nu_macro = -(num / den) / strain;
  return r;
}

/// Calibrated micro parameters.
struct calibration {
  double E_mu, r_mu;         ///< found
  double E_macro, nu_macro;  ///< the lattice's response with them
  int evaluations;           ///< static solves used
};

/// Finds r_mu giving the target macro Poisson ratio (nu_M does not depend on
/// E_mu), then E_mu giving the target macro modulus (E_M is linear in E_mu),
/// on the lattice of specimen s (a host's lattice_geometry or the builder's
/// specimen) with micro Poisson ratio nu_mu (paper: 0.3).
/// r_mu is searched in [r_lo, r_hi] by bracketed secant steps (Illinois) to
/// |nu_M - target| <= nu_tolerance; throws parameter_error if the target is not
/// bracketed there (nu_M decreases as the beams thicken).
template <class Specimen>
calibration calibrate_elastic(const Specimen& s, double E_target, double nu_target, double nu_mu = 0.3,
                              double r_lo = 0.2, double r_hi = 1.2, double nu_tolerance = 2e-4) {
  dbm::detail::require_positive("E_target", E_target);
  dbm::detail::require_open_interval("nu_target", nu_target, -1.0, 0.5);
  const double E_trial = E_target;
  int evals = 0;
  auto nu_at = [&](double r) {
    ++evals;
    return elastic_tension(s, E_trial, nu_mu, r).nu_macro - nu_target;
  };
  double a = r_lo, b = r_hi, fa = nu_at(a), fb = nu_at(b);
  if (!(fa * fb <= 0))
    throw parameter_error("nu_target", nu_target,
                          "between the lattice's nu_M at r_mu = " + dbm::detail::format_number(r_lo) +
                              " and " + dbm::detail::format_number(r_hi) + " (" +
                              dbm::detail::format_number(fa + nu_target) + ", " +
                              dbm::detail::format_number(fb + nu_target) + ")");
  double r = a, fr = fa;
  int side = 0;
  for (int it = 0; it < 60 && std::abs(fr) > nu_tolerance; ++it) {
    r = (a * fb - b * fa) / (fb - fa);
    fr = nu_at(r);
    if (fr * fb > 0) {
      b = r, fb = fr;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = r, fa = fr;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
  }
  const elastic_response trial = elastic_tension(s, E_trial, nu_mu, r);
  calibration c;
  c.r_mu = r;
  c.E_mu = E_trial * E_target / trial.E_macro;
  // Check with the calibrated values rather than trusting the linearity.
  const elastic_response check = elastic_tension(s, c.E_mu, nu_mu, r);
  c.E_macro = check.E_macro;
  c.nu_macro = check.nu_macro;
  c.evaluations = evals + 2;
  return c;
}

}  // namespace lattice
}  // namespace dbm
