// Tests of the Euler-Bernoulli beam bond kernel (include/dbm/beam.hpp,
// docs/model.md section 2): rigid-body invariance, equilibrium, the textbook 12x12
// stiffness at small deformation, conservativeness, end-slope conventions for
// the curvilinear length (docs/model.md section 3), degenerate geometry, input validation,
// and genericity (AutoDiffScalar).
#include <dbm/beam.hpp>
#include <dbm/curvilinear.hpp>
#include <dbm/error.hpp>

#include <unsupported/Eigen/AutoDiff>

#include "support.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using V3d = Eigen::Vector3d;
using Qd = Eigen::Quaterniond;
using V12d = Eigen::Matrix<double, 12, 1>;
using M12d = Eigen::Matrix<double, 12, 12>;
const double pi = 3.14159265358979323846;

// Reference beam used throughout: O(1) numbers so that forces, moments and
// stiffness entries are all of comparable size (EA/L0 ~ 0.2, 4EI/L0 ~ 8e-3).
const double L0_ref = 1.3, r_ref = 0.2, E_ref = 2.0, nu_ref = 0.25;

template <class T>
T eps() {
  return std::numeric_limits<T>::epsilon();
}

/// Exponential map of a rotation vector (world spin), double.
Qd expq(const V3d& w) {
  const double a = w.norm();
  if (a == 0.0) return Qd::Identity();
  return Qd(Eigen::AngleAxisd(a, w / a));
}

/// Logarithm of a unit quaternion: the rotation vector, angle in [0, pi].
V3d logq(Qd q) {
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  const double s = q.vec().norm();
  if (s == 0.0) return V3d::Zero();
  return 2.0 * std::atan2(s, q.w()) * q.vec() / s;
}

struct rng {
  std::mt19937 g;
  explicit rng(unsigned seed) : g(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g); }
  double normal() { return std::normal_distribution<double>()(g); }
  V3d unit() {
    V3d v(normal(), normal(), normal());
    return v / v.norm();
  }
  Qd rotation() { return expq(uniform(0.0, pi) * unit()); }
  V12d vec12() {
    V12d v;
    for (int k = 0; k < 12; ++k) v[k] = normal();
    return v;
  }
};

/// A pair of element states in double, the master copy of every test; the
/// kernel sees them cast to T.
struct pair_d {
  V3d x1, x2;
  Qd q1, q2;
};

template <class T>
dbm::element_state<T> cast_state(const V3d& x, const Qd& q) {
  return dbm::element_state<T>{x.cast<T>(), q.cast<T>()};
}

template <class T>
dbm::beam_bond<T> bond_of(const pair_d& p) {
  return dbm::make_beam_bond<T>(0, 1, cast_state<T>(p.x1, p.q1), cast_state<T>(p.x2, p.q2),
                                T(E_ref), T(nu_ref), T(r_ref));
}

/// Random rest pair: beam of length L0_ref along `dir`, random orientations.
pair_d random_pair(rng& r, const V3d& dir) {
  pair_d p;
  p.x1 = V3d(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1));
  p.x2 = p.x1 + L0_ref * dir;
  p.q1 = r.rotation();
  p.q2 = r.rotation();
  return p;
}

/// The 12 degrees of freedom applied to a rest pair: displacements of the
/// centres and world-frame rotation vectors (left multiplication) of the
/// orientations, ordered [u1, w1, u2, w2] as in the stiffness matrix.
pair_d perturbed(const pair_d& p, const V12d& q) {
  pair_d out;
  out.x1 = p.x1 + q.segment<3>(0);
  out.q1 = expq(q.segment<3>(3)) * p.q1;
  out.x2 = p.x2 + q.segment<3>(6);
  out.q2 = expq(q.segment<3>(9)) * p.q2;
  return out;
}

/// Rigid motion x -> R (x - c) + c + t, q -> R q.
pair_d rigid(const pair_d& p, const Qd& R, const V3d& c, const V3d& t) {
  return pair_d{R * (p.x1 - c) + c + t, R * (p.x2 - c) + c + t, R * p.q1, R * p.q2};
}

template <class T>
struct evaluation {
  dbm::beam_deformation<T> def;
  dbm::beam_local_forces<T> local;
  dbm::beam_end_loads<T> loads;
  V12d v;  // [force_1, moment_1, force_2, moment_2] in double
};

V3d seg(const V12d& v, int offset) { return v.segment<3>(offset); }

template <class T>
evaluation<T> evaluate(const dbm::beam_bond<T>& b, const pair_d& p) {
  evaluation<T> e;
  e.def = dbm::deformation(b, cast_state<T>(p.x1, p.q1), cast_state<T>(p.x2, p.q2));
  e.local = dbm::local_forces(b.props, e.def);
  e.loads = dbm::to_world(e.local, e.def);
  e.v << e.loads.force_1.template cast<double>(), e.loads.moment_1.template cast<double>(),
      e.loads.force_2.template cast<double>(), e.loads.moment_2.template cast<double>();
  return e;
}

template <class T>
double max_angle(const dbm::beam_deformation<T>& d) {
  return static_cast<double>(std::max({std::abs(d.theta_y1), std::abs(d.theta_z1),
                                       std::abs(d.theta_y2), std::abs(d.theta_z2),
                                       std::abs(d.theta_t)}));
}

template <class T>
double max_slope(const dbm::beam_deformation<T>& d) {
  return static_cast<double>(std::max({std::abs(d.slopes.a_y), std::abs(d.slopes.b_y),
                                       std::abs(d.slopes.a_z), std::abs(d.slopes.b_z)}));
}

/// Orthonormality and handedness defect of the beam frame.
template <class T>
double frame_defect(const dbm::beam_deformation<T>& d) {
  const Eigen::Matrix3d F = d.frame.template cast<double>();
  return std::max((F.transpose() * F - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
                  std::abs(F.determinant() - 1.0));
}

// Load scales of the reference beam: axial force per unit strain, moment per
// radian, used to express "zero to rounding" as a number of epsilons.
double force_scale() { return E_ref * pi * r_ref * r_ref; }
double moment_scale() { return E_ref * pi * std::pow(r_ref, 4) / 4.0 * 6.0 / L0_ref; }

/// Textbook 12x12 stiffness of the 3D Euler-Bernoulli frame element in its local
/// frame (x along the beam), dofs [u1 v1 w1 tx1 ty1 tz1 u2 v2 w2 tx2 ty2 tz2],
/// e.g. Przemieniecki, Theory of Matrix Structural Analysis, eq 5.116, with
/// Iy = Iz = I.  Written here independently of the kernel.
M12d frame_stiffness(double L, double E, double G, double A, double I, double J) {
  M12d K = M12d::Zero();
  const double a = E * A / L, t = G * J / L;
  const double b12 = 12 * E * I / (L * L * L), b6 = 6 * E * I / (L * L);
  const double b4 = 4 * E * I / L, b2 = 2 * E * I / L;
  auto set = [&](int i, int j, double v) { K(i, j) = v; K(j, i) = v; };
  // axial
  set(0, 0, a); set(6, 6, a); set(0, 6, -a);
  // torsion
  set(3, 3, t); set(9, 9, t); set(3, 9, -t);
  // bending in the x-y plane: v, theta_z
  set(1, 1, b12); set(7, 7, b12); set(1, 7, -b12);
  set(1, 5, b6); set(1, 11, b6); set(5, 7, -b6); set(7, 11, -b6);
  set(5, 5, b4); set(11, 11, b4); set(5, 11, b2);
  // bending in the x-z plane: w, theta_y (opposite coupling sign)
  set(2, 2, b12); set(8, 8, b12); set(2, 8, -b12);
  set(2, 4, -b6); set(2, 10, -b6); set(4, 8, b6); set(8, 10, b6);
  set(4, 4, b4); set(10, 10, b4); set(4, 10, b2);
  return K;
}

/// The textbook matrix in world coordinates for a beam whose local frame has
/// world columns R (first column along the beam).
M12d world_stiffness(const Eigen::Matrix3d& R) {
  const double A = pi * r_ref * r_ref, I = pi * std::pow(r_ref, 4) / 4, J = 2 * I;
  const double G = E_ref / (2 * (1 + nu_ref));
  M12d Tm = M12d::Zero();
  for (int k = 0; k < 4; ++k) Tm.block<3, 3>(3 * k, 3 * k) = R;
  return Tm * frame_stiffness(L0_ref, E_ref, G, A, I, J) * Tm.transpose();
}

/// Any right-handed frame with first column d.
Eigen::Matrix3d frame_along(const V3d& d) {
  const V3d helper = std::abs(d.x()) < 0.9 ? V3d::UnitX() : V3d::UnitY();
  const V3d y = d.cross(helper).normalized();
  Eigen::Matrix3d R;
  R << d, y, d.cross(y);
  return R;
}

/// Work done by the beam on the two elements along the discrete path
/// q(s_0), ..., q(s_n) (trapezoidal rule, rotations by their incremental
/// world rotation vectors), accumulated in double.
template <class T>
double path_work(const dbm::beam_bond<T>& b, const pair_d& rest, const std::vector<V12d>& path) {
  double W = 0.0;
  pair_d prev = perturbed(rest, path.front());
  V12d f_prev = evaluate(b, prev).v;
  for (std::size_t n = 1; n < path.size(); ++n) {
    const pair_d cur = perturbed(rest, path[n]);
    const V12d f = evaluate(b, cur).v;
    V12d dq;
    dq << cur.x1 - prev.x1, logq(cur.q1 * prev.q1.conjugate()), cur.x2 - prev.x2,
        logq(cur.q2 * prev.q2.conjugate());
    W += 0.5 * (f + f_prev).dot(dq);
    prev = cur;
    f_prev = f;
  }
  return W;
}

template <class T>
double energy_at(const dbm::beam_bond<T>& b, const pair_d& rest, const V12d& q) {
  return static_cast<double>(dbm::elastic_energy(b.props, evaluate(b, perturbed(rest, q)).def));
}

std::string what_of(const std::exception& e) { return e.what(); }

}  // namespace

// ---------------------------------------------------------------------------
TEST_CASE_TEMPLATE("beam_properties: section constants", T, float, double) {
  const auto p = dbm::make_beam_properties<T>(T(1.3), T(0.2), T(2.0), T(0.25));
  // Independent numbers (r = 0.2): pi r^2, pi r^4 / 4, pi r^4 / 2, E / 2.5.
  const double tol = 4 * static_cast<double>(eps<T>());
  DBM_CHECK_CLOSE(p.area(), 0.12566370614359174, tol, 0);
  DBM_CHECK_CLOSE(p.second_moment(), 0.0012566370614359174, tol, 0);
  DBM_CHECK_CLOSE(p.polar_moment(), 0.0025132741228718348, tol, 0);
  DBM_CHECK_CLOSE(p.shear_modulus(), 0.8, tol, 0);
}

TEST_CASE_TEMPLATE("beam: bad input is rejected naming the parameter", T, float, double) {
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  struct bad {
    const char* name;
    T L0, r, E, nu;
  };
  const bad cases[] = {
      {"L0", T(0), T(0.2), T(2), T(0.25)},     {"L0", T(-1), T(0.2), T(2), T(0.25)},
      {"L0", nan, T(0.2), T(2), T(0.25)},      {"L0", inf, T(0.2), T(2), T(0.25)},
      {"radius", T(1), T(0), T(2), T(0.25)},   {"radius", T(1), T(-0.2), T(2), T(0.25)},
      {"radius", T(1), nan, T(2), T(0.25)},    {"E0", T(1), T(0.2), T(0), T(0.25)},
      {"E0", T(1), T(0.2), -inf, T(0.25)},     {"E0", T(1), T(0.2), inf, T(0.25)},
      {"nu", T(1), T(0.2), T(2), T(-1)},       {"nu", T(1), T(0.2), T(2), T(0.5)},
      {"nu", T(1), T(0.2), T(2), T(0.7)},      {"nu", T(1), T(0.2), T(2), nan},
  };
  for (const bad& c : cases) {
    CAPTURE(c.name);
    bool thrown = false;
    try {
      (void)dbm::make_beam_properties<T>(c.L0, c.r, c.E, c.nu);
    } catch (const dbm::parameter_error& e) {
      thrown = true;
      CHECK(e.name() == c.name);
      CHECK(what_of(e).find(std::string("'") + c.name + "'") != std::string::npos);
    }
    CHECK(thrown);
  }
  // Admissible edge values pass.
  CHECK_NOTHROW((void)dbm::make_beam_properties<T>(T(1), T(0.2), T(2), T(-0.99)));
  CHECK_NOTHROW((void)dbm::make_beam_properties<T>(T(1), T(0.2), T(2), T(0.49)));

  // Coincident elements: L0 = 0.  Bad material through make_beam_bond too.
  const auto e = cast_state<T>(V3d(1, 2, 3), Qd::Identity());
  const auto e2 = cast_state<T>(V3d(1, 2, 4), Qd::Identity());
  try {
    (void)dbm::make_beam_bond<T>(0, 1, e, e, T(2), T(0.25), T(0.2));
    CHECK(false);
  } catch (const dbm::parameter_error& err) {
    CHECK(err.name() == "L0");
    CHECK(what_of(err).find("'L0'") != std::string::npos);
  }
  CHECK_THROWS_WITH_AS((void)dbm::make_beam_bond<T>(0, 1, e, e2, T(-2), T(0.25), T(0.2)),
                       doctest::Contains("'E0'"), dbm::parameter_error);
  CHECK_THROWS_WITH_AS((void)dbm::make_beam_bond<T>(0, 1, e, e2, T(2), T(0.5), T(0.2)),
                       doctest::Contains("'nu'"), dbm::parameter_error);
  CHECK_THROWS_WITH_AS((void)dbm::make_beam_bond<T>(0, 1, e, e2, T(2), T(0.25), T(0)),
                       doctest::Contains("'radius'"), dbm::parameter_error);
  const auto ok = dbm::make_beam_bond<T>(3, 7, e, e2, T(2), T(0.25), T(0.2));
  CHECK(ok.i == 3);
  CHECK(ok.j == 7);
  CHECK(ok.props.L0 == T(1));
}

// ---------------------------------------------------------------------------
// Rigid-body invariance.  Tolerance: the kernel's angles come from dot and
// cross products of unit vectors obtained through two quaternion products, so
// a rigid motion leaves a few epsilons of noise (measured: <= 6 eps in the
// angles, <= 3 eps of L0 in the elongation for translations up to 10 L0);
// allowed: 64 eps on the angles and on the strain, loads accordingly.

TEST_CASE_TEMPLATE("beam: the rest state has zero deformation", T, float, double) {
  rng r(11);
  const double tol = 64 * static_cast<double>(eps<T>());
  std::vector<V3d> dirs = {V3d::UnitX(), -V3d::UnitX(), V3d::UnitY(), -V3d::UnitY(),
                           V3d::UnitZ(), -V3d::UnitZ()};
  for (int k = 0; k < 20; ++k) dirs.push_back(r.unit());
  for (const V3d& dir : dirs) {
    CAPTURE(dir.transpose());
    const pair_d p = random_pair(r, dir);
    const auto b = bond_of<T>(p);
    DBM_CHECK_CLOSE(b.props.L0, L0_ref, tol, 0);
    const auto e = evaluate(b, p);
    CHECK(max_angle(e.def) <= tol);
    CHECK(max_slope(e.def) <= tol);
    CHECK(std::abs(static_cast<double>(e.def.elongation)) <= tol * L0_ref);
    CHECK(frame_defect(e.def) <= tol);
    CHECK((e.def.frame.col(0).template cast<double>() - dir).norm() <= tol);
    CHECK(e.v.cwiseAbs().maxCoeff() <= tol * force_scale());
  }
  // Axis-aligned with identity orientations: every quantity is exactly zero.
  const pair_d p{V3d::Zero(), V3d(L0_ref, 0, 0), Qd::Identity(), Qd::Identity()};
  const auto e = evaluate(bond_of<T>(p), p);
  CHECK(max_angle(e.def) == 0.0);
  CHECK(e.v.cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE_TEMPLATE("beam: rigid translation gives zero load", T, float, double) {
  rng r(12);
  const double tol = 64 * static_cast<double>(eps<T>());
  for (int k = 0; k < 50; ++k) {
    const pair_d p = random_pair(r, r.unit());
    const auto b = bond_of<T>(p);
    const V3d t = r.uniform(0, 10 * L0_ref) * r.unit();
    const auto e = evaluate(b, rigid(p, Qd::Identity(), V3d::Zero(), t));
    // Positions up to 10 L0 from the origin: the chord carries their rounding.
    CHECK(max_angle(e.def) <= tol);
    CHECK(std::abs(static_cast<double>(e.def.elongation)) <= 10 * tol * L0_ref);
    CHECK(seg(e.v, 0).norm() <= 10 * tol * force_scale());
    CHECK(seg(e.v, 3).norm() <= tol * moment_scale());
    CHECK(seg(e.v, 9).norm() <= tol * moment_scale());
  }
}

TEST_CASE_TEMPLATE("beam: rigid rotation by any angle gives zero load", T, float, double) {
  rng r(13);
  const double tol = 64 * static_cast<double>(eps<T>());
  const double angles[] = {1e-8, 1e-3, 0.5, 1.0, 2.0, 3.0, 3.1, pi - 1e-4, pi - 1e-7, pi};
  for (int k = 0; k < 30; ++k) {
    const V3d dir = k < 6 ? V3d::Unit(k % 3) * (k < 3 ? 1.0 : -1.0) : r.unit();
    const pair_d p = random_pair(r, dir);
    const auto b = bond_of<T>(p);
    // Random axes, the beam axis itself, and an axis normal to the beam.
    const V3d axes[] = {r.unit(), dir, dir.cross(r.unit()).normalized()};
    for (const V3d& axis : axes) {
      for (double angle : angles) {
        CAPTURE(angle);
        CAPTURE(axis.transpose());
        const pair_d moved = rigid(p, Qd(Eigen::AngleAxisd(angle, axis)), r.unit(), V3d::Zero());
        const auto e = evaluate(b, moved);
        CHECK(max_angle(e.def) <= tol);
        CHECK(max_slope(e.def) <= tol);
        CHECK(std::abs(static_cast<double>(e.def.elongation)) <= 4 * tol * L0_ref);
        CHECK(frame_defect(e.def) <= tol);
        CHECK(seg(e.v, 0).norm() <= 4 * tol * force_scale());
        CHECK(seg(e.v, 3).norm() <= tol * moment_scale());
        CHECK(seg(e.v, 9).norm() <= tol * moment_scale());
      }
    }
  }
  // A random angle-axis sample as well.
  for (int k = 0; k < 200; ++k) {
    const pair_d p = random_pair(r, r.unit());
    const auto e = evaluate(bond_of<T>(p), rigid(p, r.rotation(), r.unit(), r.unit()));
    CHECK(max_angle(e.def) <= tol);
    CHECK(seg(e.v, 3).norm() <= tol * moment_scale());
  }
}

TEST_CASE_TEMPLATE("beam: a rigid rotation of a deformed pair rotates its loads", T, float,
                   double) {
  // Objectivity: the deformation is unchanged and the loads turn with the pair.
  // Deformations of ~0.1 rad; noise as above, relative to the loads' size.
  rng r(14);
  const double tol = 64 * static_cast<double>(eps<T>());
  for (int k = 0; k < 50; ++k) {
    const pair_d p = random_pair(r, r.unit());
    const auto b = bond_of<T>(p);
    const pair_d d = perturbed(p, 0.1 * r.vec12());
    const Qd R = r.rotation();
    const auto e0 = evaluate(b, d);
    const auto e1 = evaluate(b, rigid(d, R, r.unit(), r.unit()));
    CHECK(std::abs(static_cast<double>(e1.def.theta_t - e0.def.theta_t)) <= tol);
    CHECK(std::abs(static_cast<double>(e1.def.theta_z1 - e0.def.theta_z1)) <= tol);
    CHECK(std::abs(static_cast<double>(e1.def.theta_y2 - e0.def.theta_y2)) <= tol);
    V12d rotated;
    for (int blk = 0; blk < 4; ++blk) rotated.segment<3>(3 * blk) = R * seg(e0.v, 3 * blk);
    CHECK((e1.v - rotated).cwiseAbs().maxCoeff() <= tol * force_scale());
  }
}

// ---------------------------------------------------------------------------
TEST_CASE_TEMPLATE("beam: forces sum to zero and moments balance about any point", T, float,
                   double) {
  // Large deformations (angles up to ~1 rad, strain up to ~10%) on purpose:
  // the balance is exact, not a small-deformation property.  Tolerance: a few
  // roundings of each term, relative to |F| (L + |p|) + |M|.
  rng r(15);
  const double tol = 32 * static_cast<double>(eps<T>());
  for (int k = 0; k < 200; ++k) {
    const pair_d p = random_pair(r, r.unit());
    const auto b = bond_of<T>(p);
    const double amp = k < 100 ? 0.05 : 0.4;
    const pair_d d = perturbed(p, amp * r.vec12());
    const auto e = evaluate(b, d);
    const V3d f1 = seg(e.v, 0), m1 = seg(e.v, 3);
    const V3d f2 = seg(e.v, 6), m2 = seg(e.v, 9);
    CHECK((f1 + f2).norm() <= tol * f1.norm());
    const V3d c = 3.0 * r.unit();
    const V3d total = m1 + m2 + (d.x1 - c).cross(f1) + (d.x2 - c).cross(f2);
    const double scale = f1.norm() * ((d.x1 - c).norm() + (d.x2 - c).norm()) + m1.norm() + m2.norm();
    CHECK(total.norm() <= tol * scale);
    // The balance is not vacuous: the shear pair carries real moment.
    if (k == 150) CHECK(f1.cross(d.x2 - d.x1).norm() > 1e-3 * scale);
  }
}

// ---------------------------------------------------------------------------
TEST_CASE_TEMPLATE("beam: sign conventions", T, float, double) {
  // Beam along +x, identity orientations: the local frame is the world frame
  // up to rounding, and every load component has a closed form.
  const pair_d p{V3d::Zero(), V3d(L0_ref, 0, 0), Qd::Identity(), Qd::Identity()};
  const auto b = bond_of<T>(p);
  const double t = 0.1;
  const double EI = E_ref * pi * std::pow(r_ref, 4) / 4, GJ = E_ref / 2.5 * pi * std::pow(r_ref, 4) / 2;
  const double EA = E_ref * pi * r_ref * r_ref;
  const double tol = 16 * static_cast<double>(eps<T>());

  SUBCASE("end 1 rotated about +z: theta_z1 = t, a_y = tan t, restoring moments -z") {
    const auto e = evaluate(b, perturbed(p, (V12d() << 0, 0, 0, 0, 0, t, 0, 0, 0, 0, 0, 0).finished()));
    DBM_CHECK_CLOSE(e.def.theta_z1, t, tol, tol);
    DBM_CHECK_CLOSE(e.def.theta_z2, 0, 0, tol);
    DBM_CHECK_CLOSE(e.def.slopes.a_y, std::tan(t), tol, tol);
    DBM_CHECK_CLOSE(e.def.slopes.b_y, 0, 0, tol);
    DBM_CHECK_CLOSE(e.v[5], -4 * EI * t / L0_ref, tol, 0);   // moment_1.z
    DBM_CHECK_CLOSE(e.v[11], -2 * EI * t / L0_ref, tol, 0);  // moment_2.z
    DBM_CHECK_CLOSE(e.v[1], -6 * EI * t / (L0_ref * L0_ref), tol, 0);  // force_1.y
    DBM_CHECK_CLOSE(e.v[7], 6 * EI * t / (L0_ref * L0_ref), tol, 0);   // force_2.y
  }
  SUBCASE("end 2 rotated about +y: theta_y2 = t, b_z = -tan t, restoring moments -y") {
    const auto e = evaluate(b, perturbed(p, (V12d() << 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, t, 0).finished()));
    DBM_CHECK_CLOSE(e.def.theta_y2, t, tol, tol);
    DBM_CHECK_CLOSE(e.def.slopes.b_z, -std::tan(t), tol, tol);
    DBM_CHECK_CLOSE(e.def.slopes.a_z, 0, 0, tol);
    DBM_CHECK_CLOSE(e.v[10], -4 * EI * t / L0_ref, tol, 0);  // moment_2.y
    DBM_CHECK_CLOSE(e.v[4], -2 * EI * t / L0_ref, tol, 0);   // moment_1.y
    DBM_CHECK_CLOSE(e.v[2], 6 * EI * t / (L0_ref * L0_ref), tol, 0);  // force_1.z
  }
  SUBCASE("end 2 twisted about +x: theta_t = t, M_x on end 1 along +x") {
    const auto e = evaluate(b, perturbed(p, (V12d() << 0, 0, 0, 0, 0, 0, 0, 0, 0, t, 0, 0).finished()));
    DBM_CHECK_CLOSE(e.def.theta_t, t, tol, tol);
    DBM_CHECK_CLOSE(e.v[3], GJ * t / L0_ref, tol, 0);
    DBM_CHECK_CLOSE(e.v[9], -GJ * t / L0_ref, tol, 0);
    CHECK(max_slope(e.def) <= tol);
  }
  SUBCASE("stretch: N > 0 pulls element 1 towards element 2") {
    const auto e = evaluate(b, perturbed(p, (V12d() << 0, 0, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0).finished()));
    DBM_CHECK_CLOSE(e.def.elongation, 0.01, 1e3 * tol, 0);  // L0 rounding / 0.01
    DBM_CHECK_CLOSE(e.local.N, EA * 0.01 / L0_ref, 1e3 * tol, 0);
    CHECK(e.v[0] > 0);
    CHECK(e.v[6] < 0);
  }
}

// ---------------------------------------------------------------------------
TEST_CASE_TEMPLATE("beam: S and C shapes give the right curvilinear excess", T, float, double) {
  // docs/model.md section 3: both ends tilted the same way (S, a = b = t) gives
  // L t^2 / 10 with the second-order rule, opposite tilts (C, a = -b) L t^2 / 6;
  // a sign flip at one end would swap them.  Checked in both bending planes,
  // for a beam along a random direction with random element orientations.
  // The slopes are tan(tilt), so the second-order excess is L tan^2 t / 10
  // (resp. / 6).  The slopes carry the absolute rounding noise of the unit
  // vectors they come from (a few eps); allowed: 64 eps absolute.
  rng r(16);
  const double atol = 64 * static_cast<double>(eps<T>());
  for (double t : {1e-3, 0.05, 0.3}) {
    for (int k = 0; k < 5; ++k) {
      CAPTURE(t);
      const V3d dir = r.unit();
      const pair_d p = random_pair(r, dir);
      const auto b = bond_of<T>(p);
      const Eigen::Matrix3d R = frame_along(dir);
      for (int plane = 0; plane < 2; ++plane) {
        // Rotate the elements about a world axis normal to the beam.
        const V3d n = R.col(1 + plane);
        const pair_d S{p.x1, p.x2, expq(t * n) * p.q1, expq(t * n) * p.q2};
        const pair_d C{p.x1, p.x2, expq(t * n) * p.q1, expq(-t * n) * p.q2};
        const auto eS = evaluate(b, S).def;
        const auto eC = evaluate(b, C).def;
        // Slopes: equal for S, opposite for C; magnitude tan t in the bending
        // plane, zero in the other.
        const double aS = std::hypot(static_cast<double>(eS.slopes.a_y), static_cast<double>(eS.slopes.a_z));
        DBM_CHECK_CLOSE(aS, std::tan(t), 0, atol);
        DBM_CHECK_CLOSE(eS.slopes.a_y, eS.slopes.b_y, 0, atol);
        DBM_CHECK_CLOSE(eS.slopes.a_z, eS.slopes.b_z, 0, atol);
        DBM_CHECK_CLOSE(eC.slopes.a_y, -eC.slopes.b_y, 0, atol);
        DBM_CHECK_CLOSE(eC.slopes.a_z, -eC.slopes.b_z, 0, atol);
        const double L = static_cast<double>(eS.L);
        const double tan2 = std::tan(t) * std::tan(t);
        const double xS = static_cast<double>(
            dbm::curvilinear_excess<dbm::curvilinear::second_order>(eS.L, eS.slopes));
        const double xC = static_cast<double>(
            dbm::curvilinear_excess<dbm::curvilinear::second_order>(eC.L, eC.slopes));
        // A slope error atol moves the excess by ~2 atol / t of itself.
        const double rtol = 4 * atol / t + 16 * static_cast<double>(eps<T>());
        DBM_CHECK_CLOSE(xS, L * tan2 / 10, rtol, 0);
        DBM_CHECK_CLOSE(xC, L * tan2 / 6, rtol, 0);
        // And the bending angles follow the same convention: S = equal.
        DBM_CHECK_CLOSE(eS.theta_z1, eS.theta_z2, 0, atol);
        DBM_CHECK_CLOSE(eC.theta_y1, -eC.theta_y2, 0, atol);
      }
    }
  }
}

// ---------------------------------------------------------------------------
TEST_CASE("beam: small-deformation response is the textbook 12x12 stiffness (finite differences)") {
  // Central differences of the loads around the rest state equal -K q: the
  // beam's load on the elements is minus the stiffness times the element
  // displacements and world rotation vectors.  Step h = 1e-5: truncation
  // O(h^2) ~ 1e-10 relative, rounding ~ 1e-16 / h ~ 1e-11 of the load scale;
  // allowed 1e-8 of max |K| (measured 5e-11).
  rng r(17);
  for (int k = 0; k < 12; ++k) {
    const V3d dir = k < 3 ? V3d::Unit(k) : r.unit();
    const pair_d p = random_pair(r, dir);
    const auto b = bond_of<double>(p);
    const M12d K = world_stiffness(frame_along(dir));
    const double h = 1e-5;
    M12d J;
    for (int j = 0; j < 12; ++j) {
      V12d q = V12d::Zero();
      q[j] = h;
      J.col(j) = (evaluate(b, perturbed(p, q)).v - evaluate(b, perturbed(p, -q)).v) / (2 * h);
    }
    const double err = (J + K).cwiseAbs().maxCoeff();
    CAPTURE(err);
    CHECK(err <= 1e-8 * K.cwiseAbs().maxCoeff());
  }
}

// ---------------------------------------------------------------------------
namespace {
using AD12 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 12, 1>>;
using AD1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
}  // namespace

TEST_CASE("beam: AutoDiffScalar compiles and its Jacobian is the 12x12 stiffness") {
  // Exact derivatives at the rest state: agreement to rounding (allowed 1e-12
  // of max |K| ~ 0.2; measured 6e-17 absolute).
  using V3 = Eigen::Matrix<AD12, 3, 1>;
  using Q = Eigen::Quaternion<AD12>;
  rng r(18);
  for (int k = 0; k < 6; ++k) {
    const V3d dir = k < 3 ? V3d::Unit(k) : r.unit();
    const pair_d p = random_pair(r, dir);
    const auto b = dbm::make_beam_bond<AD12>(0, 1, cast_state<AD12>(p.x1, p.q1),
                                             cast_state<AD12>(p.x2, p.q2), E_ref, nu_ref, r_ref);
    // Active variables: displacements and (first-order) world rotation vectors.
    auto active = [](int offset) {
      V3 v;
      for (int c = 0; c < 3; ++c) v[c] = AD12(0.0, 12, offset + c);
      return v;
    };
    auto spun = [](const V3& w, const Qd& q0) {
      Q dq(AD12(1.0), w.x() / AD12(2), w.y() / AD12(2), w.z() / AD12(2));
      const AD12 n = sqrt(dq.coeffs().squaredNorm());
      dq.coeffs() /= n;
      return Q(dq * q0.cast<AD12>());
    };
    const dbm::element_state<AD12> e1{V3(p.x1.cast<AD12>() + active(0)), spun(active(3), p.q1)};
    const dbm::element_state<AD12> e2{V3(p.x2.cast<AD12>() + active(6)), spun(active(9), p.q2)};
    const auto d = dbm::deformation(b, e1, e2);
    const auto l = dbm::to_world(dbm::local_forces(b.props, d), d);
    M12d J;
    for (int c = 0; c < 3; ++c) {
      J.row(c) = l.force_1[c].derivatives().transpose();
      J.row(3 + c) = l.moment_1[c].derivatives().transpose();
      J.row(6 + c) = l.force_2[c].derivatives().transpose();
      J.row(9 + c) = l.moment_2[c].derivatives().transpose();
    }
    const M12d K = world_stiffness(frame_along(dir));
    CHECK((J + K).cwiseAbs().maxCoeff() <= 1e-12 * K.cwiseAbs().maxCoeff());
    // Energy and curvilinear excess compile for the dual too; at rest both
    // are stationary (zero gradient).
    const AD12 U = dbm::elastic_energy(b.props, d);
    CHECK(U.derivatives().cwiseAbs().maxCoeff() <= 1e-15);
    const AD12 x = dbm::curvilinear_excess(d.L, d.slopes);
    CHECK(x.derivatives().cwiseAbs().maxCoeff() <= 1e-15);
  }
}

TEST_CASE("beam: AutoDiff derivative of N with respect to the elongation is E0 A / L0") {
  // One active variable s: x2 = x1 + (L0 + s) e, with a deformed, twisted and
  // bent pair so that the derivative is not taken at a special point.
  // Exact to rounding (N is linear in the elongation): relative 1e-14.
  rng r(19);
  const V3d dir = r.unit();
  const pair_d p = random_pair(r, dir);
  const auto b = dbm::make_beam_bond<AD1>(0, 1, cast_state<AD1>(p.x1, p.q1),
                                          cast_state<AD1>(p.x2, p.q2), E_ref, nu_ref, r_ref);
  const AD1 s(0.02, 1, 0);
  const Eigen::Matrix<AD1, 3, 1> x2 = p.x1.cast<AD1>() + (AD1(L0_ref) + s) * dir.cast<AD1>();
  const dbm::element_state<AD1> e1{p.x1.cast<AD1>(), (expq(0.1 * r.unit()) * p.q1).cast<AD1>()};
  const dbm::element_state<AD1> e2{x2, (expq(0.1 * r.unit()) * p.q2).cast<AD1>()};
  const auto d = dbm::deformation(b, e1, e2);
  const auto f = dbm::local_forces(b.props, d);
  DBM_CHECK_CLOSE(d.elongation.derivatives()[0], 1.0, 1e-14, 0);
  DBM_CHECK_CLOSE(f.N.derivatives()[0], E_ref * pi * r_ref * r_ref / L0_ref, 1e-14, 0);
  // Damage scaling passes the derivative through: d((1 - D) N)/ds.
  const auto g = dbm::scaled(f, AD1(0.25));
  DBM_CHECK_CLOSE(g.N.derivatives()[0], 0.25 * E_ref * pi * r_ref * r_ref / L0_ref, 1e-14, 0);
}

// ---------------------------------------------------------------------------
// Conservativeness.  beam.hpp states the textbook moments are the gradient of
// elastic_energy to leading order only: they lack two second-order terms
// (the holonomy of the twist and the torsion of non-coplanar bending, both
// products of a twist or bending angle with another), so the work along a path
// equals -Delta(elastic_energy) up to a relative O(theta), and a closed loop
// does work O(theta^2) of the energy (the missing terms are themselves a
// gradient to that order).  Measured, double, amplitude eps (angles up to
// ~3 eps): closed loops 0.08..0.8 eps^2 of the peak energy, paths from rest
// 0.03..0.06 eps of Delta U.

TEST_CASE_TEMPLATE("beam: work over a closed loop vanishes", T, float, double) {
  // Loop q(s) = eps (A cos 2 pi s + B sin 2 pi s), 12 random directions, all
  // degrees of freedom at once.  The trapezoidal rule is spectrally accurate
  // on a smooth periodic loop: the step error is invisible (the same W with
  // 100 or 1600 steps).  Allowed for double: 10 eps^2 of the peak energy at
  // eps = 1e-3 and 1e-4 (measured <= 0.8 eps^2: the model term, which must
  // shrink as eps^2).  float: rounding of the loads (~1e-7 relative) summed
  // over 400 steps dominates, measured 3e-5 of the peak energy at eps = 1e-3;
  // allowed 1e-4.
  rng r(20);
  const bool is_float = std::is_same_v<T, float>;
  for (int k = 0; k < 10; ++k) {
    const double eps_amp = (is_float || k % 2 == 0) ? 1e-3 : 1e-4;
    const double tol = is_float ? 1e-4 : 10 * eps_amp * eps_amp;
    const pair_d p = random_pair(r, r.unit());
    const auto b = bond_of<T>(p);
    const V12d A = r.vec12(), B = r.vec12();
    std::vector<V12d> path;
    const int N = 400;
    double Umax = 0;
    for (int n = 0; n <= N; ++n) {
      const double s = 2 * pi * n / N;
      path.push_back(eps_amp * (A * std::cos(s) + B * std::sin(s)));
      Umax = std::max(Umax, energy_at(b, p, path.back()));
    }
    const double W = path_work(b, p, path);
    CAPTURE(W);
    CAPTURE(Umax);
    CHECK(std::abs(W) <= tol * Umax);
  }
}

TEST_CASE_TEMPLATE("beam: work along a path equals minus the elastic energy change", T, float,
                   double) {
  // Open path q(s) = eps (A s + B s^2), s in [0, 1], N steps: trapezoidal error
  // O(1/N^2).  Planar bending + stretch is exactly conservative: the shear
  // uses the current lever arm L.  In 3D the relative mismatch is O(theta)
  // (see above); checked at two amplitudes.
  rng r(21);
  const pair_d p{V3d(0.1, -0.2, 0.3), V3d(0.1 + L0_ref, -0.2, 0.3), Qd::Identity(), Qd::Identity()};
  const auto b = bond_of<T>(p);
  auto mismatch = [&](const V12d& A, const V12d& B, double amp, int N) {
    std::vector<V12d> path;
    for (int n = 0; n <= N; ++n) {
      const double s = double(n) / N;
      path.push_back(amp * (A * s + B * s * s));
    }
    const double dU = energy_at(b, p, path.back()) - energy_at(b, p, path.front());
    return (path_work(b, p, path) + dU) / dU;
  };
  // float: the angles carry ~1e-7 absolute rounding, i.e. 1e-4 of themselves
  // at amplitude 1e-3, and so do the energy and the work (measured: 2e-5 more
  // mismatch than double); allowed 2e-4.
  const double tol_round = std::is_same_v<T, float> ? 2e-4 : 1e-9;
  SUBCASE("planar: exact up to the step error") {
    // dofs u1 v1 tz1 u2 v2 tz2: the x-y plane.
    V12d mask = V12d::Zero();
    for (int i : {0, 1, 5, 6, 7, 11}) mask[i] = 1;
    for (int k = 0; k < 5; ++k) {
      const V12d A = r.vec12().cwiseProduct(mask), B = r.vec12().cwiseProduct(mask);
      const double m = mismatch(A, B, 1e-2, 2000);
      CAPTURE(m);
      // Step error (1/2000)^2 * O(1) plus rounding (measured: 4e-9 double,
      // 8e-6 float).
      CHECK(std::abs(m) <= 1e-6 + tol_round);
    }
  }
  SUBCASE("3D: relative mismatch O(theta)") {
    for (int k = 0; k < 5; ++k) {
      const V12d A = r.vec12(), B = r.vec12();
      const double m2 = mismatch(A, B, 1e-2, 400);
      const double m3 = mismatch(A, B, 1e-3, 400);
      CAPTURE(m2);
      CAPTURE(m3);
      // Linear in the amplitude (measured 0.06 amp at most, and m2 / m3 ~ 10):
      // allowed 1 * amp, i.e. ~0.3 theta_max.
      CHECK(std::abs(m2) <= 1e-2 + tol_round);
      CHECK(std::abs(m3) <= 1e-3 + tol_round);
    }
  }
}

// ---------------------------------------------------------------------------
TEST_CASE_TEMPLATE("beam: energy split, and local forces are its derivatives", T, float, double) {
  // elastic_energy is a quadratic form in (elongation, angles); its partial
  // derivatives are N, M_y1, M_z1, M_y2, M_z2, M_x.  Central differences of a
  // quadratic are exact up to rounding: step 1e-3, tolerance 1e3 eps relative.
  rng r(22);
  const auto props = dbm::make_beam_properties<T>(T(L0_ref), T(r_ref), T(E_ref), T(nu_ref));
  const double tol = 1e3 * static_cast<double>(eps<T>());
  for (int k = 0; k < 20; ++k) {
    dbm::beam_deformation<T> d{};
    d.L = T(L0_ref * (1 + 0.01 * r.normal()));
    d.elongation = d.L - T(L0_ref);
    d.theta_y1 = T(0.05 * r.normal());
    d.theta_z1 = T(0.05 * r.normal());
    d.theta_y2 = T(0.05 * r.normal());
    d.theta_z2 = T(0.05 * r.normal());
    d.theta_t = T(0.05 * r.normal());
    d.frame.setIdentity();
    const auto f = dbm::local_forces(props, d);
    const auto split = dbm::elastic_energy_split(props, d);
    CHECK(split.axial >= T(0));
    CHECK(split.bending >= T(0));
    CHECK(split.torsion >= T(0));
    DBM_CHECK_CLOSE(dbm::elastic_energy(props, d), split.axial + split.bending + split.torsion, tol, 0);
    const T h = T(1e-3);
    auto dU = [&](T dbm::beam_deformation<T>::*field) {
      auto p = d, m = d;
      p.*field += h;
      m.*field -= h;
      return static_cast<double>((dbm::elastic_energy(props, p) - dbm::elastic_energy(props, m)) / (T(2) * h));
    };
    const double scale = static_cast<double>(std::abs(f.M_z1) + std::abs(f.M_y1) + std::abs(f.M_x));
    DBM_CHECK_CLOSE(dU(&dbm::beam_deformation<T>::elongation), f.N, 10 * tol, 0);
    DBM_CHECK_CLOSE(dU(&dbm::beam_deformation<T>::theta_y1), f.M_y1, 10 * tol, tol * scale);
    DBM_CHECK_CLOSE(dU(&dbm::beam_deformation<T>::theta_z1), f.M_z1, 10 * tol, tol * scale);
    DBM_CHECK_CLOSE(dU(&dbm::beam_deformation<T>::theta_y2), f.M_y2, 10 * tol, tol * scale);
    DBM_CHECK_CLOSE(dU(&dbm::beam_deformation<T>::theta_z2), f.M_z2, 10 * tol, tol * scale);
    DBM_CHECK_CLOSE(dU(&dbm::beam_deformation<T>::theta_t), f.M_x, 10 * tol, tol * scale);
    // Shear from the moment pair over the current chord.
    DBM_CHECK_CLOSE(f.F_y, (f.M_z1 + f.M_z2) / d.L, tol, 0);
    DBM_CHECK_CLOSE(f.F_z, (f.M_y1 + f.M_y2) / d.L, tol, 0);
  }
}

TEST_CASE_TEMPLATE("beam: damage scales every component", T, float, double) {
  rng r(23);
  const pair_d p = random_pair(r, r.unit());
  const auto b = bond_of<T>(p);
  const auto e = evaluate(b, perturbed(p, 0.05 * r.vec12()));
  const T k = T(0.3);
  const auto s = dbm::scaled(e.local, k);
  const auto s2 = k * e.local;
  using F = dbm::beam_local_forces<T>;
  for (T F::*c : {&F::N, &F::F_y, &F::F_z, &F::M_x, &F::M_y1, &F::M_z1, &F::M_y2, &F::M_z2}) {
    CHECK(s.*c == k * e.local.*c);
    CHECK(s2.*c == s.*c);
  }
  // to_world is linear: scaled loads are the scaled world loads.
  const auto w = dbm::to_world(s, e.def);
  const double tol = 4 * static_cast<double>(eps<T>());
  CHECK((w.force_1.template cast<double>() - 0.3 * seg(e.v, 0)).norm() <= tol * e.v.norm());
  CHECK((w.moment_2.template cast<double>() - 0.3 * seg(e.v, 9)).norm() <= tol * e.v.norm());
}

// ---------------------------------------------------------------------------
TEST_CASE_TEMPLATE("beam: degenerate geometry", T, float, double) {
  const double tol = 64 * static_cast<double>(eps<T>());
  rng r(24);
  auto finite = [](const auto& e) {
    return e.v.allFinite() && std::isfinite(max_angle(e.def)) && std::isfinite(max_slope(e.def)) &&
           std::isfinite(static_cast<double>(e.def.elongation)) && e.def.frame.allFinite();
  };

  SUBCASE("beam along each coordinate axis, axis parallel to the rest axis (pure stretch)") {
    for (int k = 0; k < 6; ++k) {
      const V3d dir = V3d::Unit(k % 3) * (k < 3 ? 1.0 : -1.0);
      CAPTURE(dir.transpose());
      const pair_d p = random_pair(r, dir);
      const auto b = bond_of<T>(p);
      // Stretched by 1% along its own axis: no bending, no torsion.
      const pair_d d{p.x1, p.x2 + 0.01 * L0_ref * dir, p.q1, p.q2};
      const auto e = evaluate(b, d);
      CHECK(finite(e));
      CHECK(max_angle(e.def) <= tol);
      DBM_CHECK_CLOSE(e.def.elongation, 0.01 * L0_ref, 100 * tol, 0);
      DBM_CHECK_CLOSE(e.local.N, force_scale() * 0.01, 100 * tol, 0);
      CHECK((seg(e.v, 0) - force_scale() * 0.01 * dir).norm() <=
            100 * tol * force_scale() * 0.01);
      CHECK(frame_defect(e.def) <= tol);
    }
  }
  SUBCASE("an element rotated by exactly pi about the beam axis") {
    for (int k = 0; k < 6; ++k) {
      const V3d dir = k < 3 ? V3d::Unit(k) : r.unit();
      const pair_d p = random_pair(r, dir);
      const auto b = bond_of<T>(p);
      const pair_d d{p.x1, p.x2, p.q1, Qd(Eigen::AngleAxisd(pi, dir)) * p.q2};
      const auto e = evaluate(b, d);
      CHECK(finite(e));
      DBM_CHECK_CLOSE(std::abs(e.def.theta_t), pi, tol, 0);
      CHECK(max_slope(e.def) <= tol);
      CHECK(frame_defect(e.def) <= tol);
      // Torsion moments +-G J pi / L0, along the axis; no bending, no shear.
      const double GJ = E_ref / 2.5 * pi * std::pow(r_ref, 4) / 2;
      DBM_CHECK_CLOSE(seg(e.v, 3).norm(), GJ * pi / L0_ref, tol, 0);
      CHECK(seg(e.v, 3).cross(dir).norm() <= tol * GJ * pi / L0_ref);
      CHECK(seg(e.v, 0).norm() <= tol * force_scale());
    }
  }
  SUBCASE("an element rotated by exactly pi about a transverse axis") {
    // The end axis points backwards: tilt pi, a beam broken long ago.  Only
    // finiteness and the saturation of the slopes are promised.
    for (int k = 0; k < 6; ++k) {
      const V3d dir = k < 3 ? V3d::Unit(k) : r.unit();
      const pair_d p = random_pair(r, dir);
      const auto b = bond_of<T>(p);
      const V3d n = frame_along(dir).col(1 + k % 2);
      const pair_d d{p.x1, p.x2, Qd(Eigen::AngleAxisd(pi, n)) * p.q1, p.q2};
      const auto e = evaluate(b, d);
      CHECK(finite(e));
      const double tilt = std::hypot(static_cast<double>(e.def.theta_y1), static_cast<double>(e.def.theta_z1));
      DBM_CHECK_CLOSE(tilt, pi, 1e-3, 0);  // the reversed axis is ill-conditioned: 1e-3
      CHECK(max_slope(e.def) <= dbm::max_end_slope);
      CHECK(max_slope(e.def) >= 0.5 * dbm::max_end_slope);
      CHECK(std::isfinite(static_cast<double>(dbm::curvilinear_excess(e.def.L, e.def.slopes))));
      CHECK(frame_defect(e.def) <= tol);
    }
    // Exactly reversed axis with the beam on x and a pure half turn about z:
    // the transverse components vanish exactly, the tilt direction is undefined.
    const pair_d p{V3d::Zero(), V3d(L0_ref, 0, 0), Qd::Identity(), Qd::Identity()};
    const auto e = evaluate(bond_of<T>(p), pair_d{p.x1, p.x2, Qd(0, 0, 0, 1), p.q2});
    CHECK(finite(e));
    DBM_CHECK_CLOSE(std::hypot(static_cast<double>(e.def.theta_y1), static_cast<double>(e.def.theta_z1)), pi, tol, 0);
  }
  SUBCASE("both elements rotated by pi about the beam axis: rigid, zero load") {
    const pair_d p = random_pair(r, r.unit());
    const auto b = bond_of<T>(p);
    const V3d dir = (p.x2 - p.x1).normalized();
    const Qd R(Eigen::AngleAxisd(pi, dir));
    const auto e = evaluate(b, rigid(p, R, p.x1, V3d::Zero()));
    CHECK(max_angle(e.def) <= tol);
    CHECK(e.v.cwiseAbs().maxCoeff() <= tol * force_scale());
  }
}

TEST_CASE_TEMPLATE("beam: end slopes saturate at max_end_slope, keeping the tilt direction", T,
                   float, double) {
  // Beam along x; element 1 tilted about a transverse axis n at angle phi.
  const pair_d p{V3d::Zero(), V3d(L0_ref, 0, 0), Qd::Identity(), Qd::Identity()};
  const auto b = bond_of<T>(p);
  const double tol = 64 * static_cast<double>(eps<T>());
  const V3d n = V3d(0, 0.6, 0.8);  // n cross e_x: tilt towards (0, 0.8, -0.6)
  for (double phi_deg : {45.0, 89.0, 89.9, 89.95, 90.0, 120.0, 179.0}) {
    CAPTURE(phi_deg);
    const double phi = phi_deg * pi / 180;
    const auto e = evaluate(b, pair_d{p.x1, p.x2, expq(phi * n), p.q2});
    const double ay = static_cast<double>(e.def.slopes.a_y), az = static_cast<double>(e.def.slopes.a_z);
    CHECK(std::abs(ay) <= dbm::max_end_slope);
    CHECK(std::abs(az) <= dbm::max_end_slope);
    // Direction kept: (a_y, a_z) parallel to (0.8, -0.6).
    DBM_CHECK_CLOSE(ay * 0.6 + az * 0.8, 0, 0, 1e3 * tol * std::hypot(ay, az));
    CHECK(ay > 0);
    CHECK(az < 0);
    const double mag = std::hypot(ay, az);
    if (std::tan(phi) > 0 && std::tan(phi) < dbm::max_end_slope)
      DBM_CHECK_CLOSE(mag, std::tan(phi), 1e3 * tol, 0);  // tan is ill-conditioned near 90 deg
    else
      DBM_CHECK_CLOSE(mag, dbm::max_end_slope, 1e3 * tol, 0);
    // The bending angle itself is not capped.
    DBM_CHECK_CLOSE(std::hypot(static_cast<double>(e.def.theta_y1), static_cast<double>(e.def.theta_z1)),
                    phi, 1e3 * tol, 0);
    const double x = static_cast<double>(dbm::curvilinear_excess(e.def.L, e.def.slopes));
    CHECK(std::isfinite(x));
    CHECK(x > 0);
  }
}

TEST_CASE("beam: tiny deformations are resolved (regime 1e-8, double)") {
  // The response stays linear down to 1e-8 with no loss of digits: loads at
  // amplitude 1e-8 divided by 1e-8 equal -K q to 1e-6: the few-eps residual
  // of the rest state, magnified by 1e8, gives ~1e-7 (measured 1.6e-7).
  rng r(25);
  const V3d dir = r.unit();
  const pair_d p = random_pair(r, dir);
  const auto b = bond_of<double>(p);
  const M12d K = world_stiffness(frame_along(dir));
  for (int k = 0; k < 10; ++k) {
    const V12d q = r.vec12();
    const V12d f = evaluate(b, perturbed(p, 1e-8 * q)).v / 1e-8;
    const V12d expected = -K * q;
    CHECK((f - expected).norm() <= 1e-6 * expected.norm());
  }
}
