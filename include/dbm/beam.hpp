// dbm — Euler-Bernoulli beam bond (paper section 2.1 and its reference [19];
// DESIGN.md section 2).
//
// A clamped-clamped 3D frame element between the centres of two elements.
// The kernel is co-rotational: the current beam frame is built from the two
// element states alone, the deformation (elongation, two bending angles per
// end, torsion) is measured in that frame, the textbook stiffness gives the
// forces and moments in that frame, and they are rotated back to the world.
//
//   element_state + element_state --deformation()--> beam_deformation
//   beam_deformation --local_forces()--> beam_local_forces   (modulus E0)
//   scaled(forces, 1 - D)                                     (eq 1, damage)
//   beam_local_forces --to_world()--> beam_end_loads          (on the elements)
//
// Sign conventions (beam frame e_x, e_y, e_z; e_x from element 1 to element 2):
//   theta_z,k > 0: end k's axis tilted from e_x towards +e_y (rotation about +e_z);
//   theta_y,k > 0: end k's axis tilted from e_x towards -e_z (rotation about +e_y);
//   theta_t   > 0: end 2 twisted about +e_x relative to end 1;
//   slopes a = dy/dx at end 1, b = dy/dx at end 2 (same convention at both ends:
//   a_y ~ theta_z,1, b_y ~ theta_z,2, a_z ~ -theta_y,1, b_z ~ -theta_y,2).
// These are the rotation degrees of freedom of the textbook 12x12 stiffness
// matrix, so the response linearises to it (tests/unit/test_beam.cpp).
//
// Hot path: no allocation, no validation (set-up functions validate and throw
// dbm::parameter_error; kernels state preconditions, DBM_ASSERT in debug).
#pragma once

#include <dbm/curvilinear.hpp>
#include <dbm/error.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace dbm {

namespace detail {

/// C++20's std::type_identity: keeps scalar arguments out of template argument
/// deduction, so that make_beam_bond(..., 30e9, 0.2, r) works for T = float
/// and for dual numbers.
template <class T>
struct type_identity {
  using type = T;
};
template <class T>
using type_identity_t = typename type_identity<T>::type;

template <class T>
DBM_INLINE T pi() {
  return T(3.14159265358979323846);
}

}  // namespace detail

/// Kinematic state of one element as the beam kernel sees it.
/// `orientation` maps the element's body frame to the world frame; it must be a
/// unit quaternion (integrators renormalise after each step).
template <class T>
struct element_state {
  Eigen::Matrix<T, 3, 1> position;
  Eigen::Quaternion<T> orientation;
};

/// Geometry and elasticity of a circular-section beam (DESIGN section 2).
/// Built by make_beam_properties(), which validates.
template <class T>
struct beam_properties {
  T L0;      ///< rest length (> 0)
  T radius;  ///< section radius r (> 0)
  T E0;      ///< undamaged Young modulus (> 0)
  T nu;      ///< Poisson ratio, in (-1, 0.5)

  T area() const { return detail::pi<T>() * radius * radius; }                      ///< A = pi r^2
  T second_moment() const { return detail::pi<T>() * radius * radius * radius * radius / T(4); }  ///< I = pi r^4 / 4
  T polar_moment() const { return detail::pi<T>() * radius * radius * radius * radius / T(2); }   ///< J = pi r^4 / 2
  T shear_modulus() const { return E0 / (T(2) * (T(1) + nu)); }                     ///< G = E0 / (2 (1 + nu))
};

/// Validated beam_properties.  Throws dbm::parameter_error unless L0, radius,
/// E0 are finite and > 0 and nu is in (-1, 0.5).
template <class T>
beam_properties<T> make_beam_properties(const T& L0, const detail::type_identity_t<T>& radius,
                                        const detail::type_identity_t<T>& E0,
                                        const detail::type_identity_t<T>& nu) {
  detail::require_positive("L0", L0);
  detail::require_positive("radius", radius);
  detail::require_positive("E0", E0);
  detail::require_open_interval("nu", nu, -1.0, 0.5);
  return beam_properties<T>{L0, radius, E0, nu};
}

/// A bonded pair: element indices, properties, and for each end the rotation
/// from that element's body frame to the rest beam frame (x along the initial
/// chord).  The current frame of end k is orientation_k * rest_frame_k.
template <class T>
struct beam_bond {
  int i, j;
  beam_properties<T> props;
  Eigen::Quaternion<T> rest_frame_1, rest_frame_2;
};

namespace detail {

/// Unit quaternion of a rotation taking the world x axis onto the unit vector n
/// (the rest beam frame; its y, z axes are some fixed perpendicular pair, which
/// is enough: a circular section has no preferred transverse direction).
/// Built as the minimal rotation from +x or, for n_x < 0, from -x after a half
/// turn about z, so that 1 +- n_x >= 1 and no direction is degenerate.
template <class T>
Eigen::Quaternion<T> frame_from_axis(const Eigen::Matrix<T, 3, 1>& n) {
  using std::sqrt;
  if (n.x() >= T(0)) {
    // (1 + x.n, x cross n), normalised: the minimal rotation x -> n.
    Eigen::Quaternion<T> q(T(1) + n.x(), T(0), -n.z(), n.y());
    return Eigen::Quaternion<T>(q.coeffs() / sqrt(q.coeffs().squaredNorm()));
  }
  // Minimal rotation -x -> n, after the half turn x -> -x about z.
  Eigen::Quaternion<T> m(T(1) - n.x(), T(0), n.z(), -n.y());
  m = Eigen::Quaternion<T>(m.coeffs() / sqrt(m.coeffs().squaredNorm()));
  const Eigen::Quaternion<T> half_turn_z(T(0), T(0), T(0), T(1));
  return m * half_turn_z;
}

}  // namespace detail

/// Creates the bond between elements i and j in their current (rest) states
/// (DESIGN section 2: the end frames relative to each element are stored now).
/// L0 is the current distance of the centres.  Throws dbm::parameter_error
/// naming "L0" if the elements coincide, and as make_beam_properties() for the
/// material.  Precondition: unit orientation quaternions.
template <class T>
beam_bond<T> make_beam_bond(int i, int j, const element_state<T>& e1, const element_state<T>& e2,
                            const detail::type_identity_t<T>& E0,
                            const detail::type_identity_t<T>& nu,
                            const detail::type_identity_t<T>& radius) {
  using std::sqrt;
  const Eigen::Matrix<T, 3, 1> d = e2.position - e1.position;
  const T L0 = sqrt(d.squaredNorm());
  detail::require_positive("L0", L0);
  const beam_properties<T> props = make_beam_properties<T>(L0, radius, E0, nu);
  const Eigen::Matrix<T, 3, 1> axis = d / L0;
  const Eigen::Quaternion<T> frame = detail::frame_from_axis<T>(axis);
  // For a unit quaternion the conjugate is the inverse.
  Eigen::Quaternion<T> r1 = e1.orientation.conjugate() * frame;
  Eigen::Quaternion<T> r2 = e2.orientation.conjugate() * frame;
  r1 = Eigen::Quaternion<T>(r1.coeffs() / sqrt(r1.coeffs().squaredNorm()));
  r2 = Eigen::Quaternion<T>(r2.coeffs() / sqrt(r2.coeffs().squaredNorm()));
  return beam_bond<T>{i, j, props, r1, r2};
}

/// Deformation of a bond in its current beam frame (DESIGN section 2).
/// Angles in radians; see the sign conventions at the top of this file.
template <class T>
struct beam_deformation {
  T L;           ///< current chord |x2 - x1|
  T elongation;  ///< L - L0, signed (> 0 in tension)
  T theta_y1, theta_z1, theta_y2, theta_z2;  ///< bending angles, in [-pi, pi]
  T theta_t;     ///< torsion theta_x,2 - theta_x,1, in [-pi, pi]
  end_slopes<T> slopes;          ///< geometric end slopes for curvilinear_excess (section 4)
  Eigen::Matrix<T, 3, 3> frame;  ///< columns e_x, e_y, e_z of the current beam frame (world)
};

/// |slope| cap of beam_deformation::slopes.  Reached at a tilt of
/// atan(1e3) = 89.94 deg: beyond ~90 deg an end slope has no meaning for the
/// Hermite deflection (the tangent turns back), and a beam bent that far broke
/// long before (its elastic limits are small rotations).  The cap keeps the
/// curvilinear integrand finite (its precondition is |slope| < 1e15); the
/// direction of the tilt is kept, only its magnitude is limited.
inline constexpr double max_end_slope = 1e3;

namespace detail {

/// The unit vector u (perpendicular to the unit axis a) carried by the minimal
/// rotation that takes a onto the unit vector e, i.e. R u with
/// R = I - (a + e)(a + e)^T / (1 + c) + 2 e a^T, c = a.e, which for u.a = 0
/// reduces to u - (e.u) / (1 + c) (a + e).  No trigonometry, exact for any
/// angle below pi.  At c -> -1 the minimal rotation is undefined (the end axis
/// points backwards, a beam broken long ago): take the half turn about the
/// end's third axis, which maps u to -u.  The switch is at 1 + c = 1e-6: the
/// rounding of 1 + c (absolute eps) costs the formula a relative eps / (1 + c),
/// 1e-10 in double there.
/// Result re-projected on the plane normal to e and normalised, so that later
/// atan2 / bisector computations see unit vectors.
template <class T>
Eigen::Matrix<T, 3, 1> transport(const Eigen::Matrix<T, 3, 1>& a, const Eigen::Matrix<T, 3, 1>& u,
                                 const Eigen::Matrix<T, 3, 1>& e) {
  using std::sqrt;
  const T one_plus_c = T(1) + a.dot(e);
  Eigen::Matrix<T, 3, 1> v;
  if (one_plus_c > T(1e-6)) v = u - (e.dot(u) / one_plus_c) * (a + e);
  else v = -u;
  v -= e.dot(v) * e;
  return v / sqrt(v.squaredNorm());
}

/// Tilt of a unit end axis a from e_x, as the rotation vector of the minimal
/// rotation e_x -> a resolved on e_y, e_z, plus the geometric slopes.
template <class T>
struct end_tilt {
  T theta_y, theta_z, slope_y, slope_z;
};

template <class T>
end_tilt<T> tilt(const Eigen::Matrix<T, 3, 1>& a, const Eigen::Matrix<T, 3, 3>& f) {
  using std::atan2;
  using std::sqrt;
  const T c = a.dot(f.col(0));
  const T y = a.dot(f.col(1));
  const T z = a.dot(f.col(2));
  const T s2 = y * y + z * z;  // sin^2 of the tilt angle phi
  // Rotation vector = phi / sin(phi) * (e_x cross a); e_x cross a has components
  // (-z, y) on (e_y, e_z), hence theta_y = -k z, theta_z = k y with k = phi / s.
  if (c > T(0) && s2 < T(1e-8)) {
    // k = asin(s)/s = 1 + s^2/6 + 3 s^4/40 + O(s^6); the omitted term is
    // < 5/112 * 1e-24: exact in double.  This branch avoids sqrt at s = 0
    // (infinite derivative for a dual number) and the 0/0 of atan2(s, c)/s.
    const T k = T(1) + s2 * (T(1) / T(6) + s2 * (T(3) / T(40)));
    // |slope| <= 1e-4 / c with c ~ 1 here: never near the cap.
    return end_tilt<T>{-k * z, k * y, y / c, z / c};
  }
  if (!(s2 > T(0))) {
    // Axis exactly reversed (c = -1): tilt pi, direction undefined; report it
    // about e_z, consistently with the saturated slope.
    return end_tilt<T>{T(0), detail::pi<T>(), T(max_end_slope), T(0)};
  }
  const T s = sqrt(s2);
  const T k = atan2(s, c) / s;
  if (s < T(max_end_slope) * c) return end_tilt<T>{-k * z, k * y, y / c, z / c};
  // Saturate along the tilt direction: continuous with y/c, z/c at s = cap c.
  const T sat = T(max_end_slope) / s;
  return end_tilt<T>{-k * z, k * y, sat * y, sat * z};
}

}  // namespace detail

/// Deformation of bond b for the current element states (DESIGN section 2).
///
/// Construction (exact for any finite rotation, no small-angle shortcut):
///  - e_x = (x2 - x1) / L;
///  - for each end k, the current end frame F_k = q_k * rest_frame_k; its
///    y axis is carried onto the plane normal to e_x by the minimal rotation
///    that takes F_k's x axis onto e_x (detail::transport);
///  - theta_t = signed angle from end 1's transported y axis to end 2's about
///    e_x (atan2); e_y is their bisector, e_z = e_x cross e_y;
///  - bending angles: the minimal-rotation vector from e_x to each end's axis,
///    resolved on e_y, e_z; slopes: its y and z components over its x
///    component, saturated at |slope| <= max_end_slope.
/// Every step is covariant under a global rotation, so a rigid motion of the
/// pair gives zero deformation to rounding.  The torsion and bending angles
/// wrap at +-pi (meaningless there anyway: the beam is broken long before).
///
/// Preconditions: b built by make_beam_bond(); unit quaternions; L > 0.
template <class T>
beam_deformation<T> deformation(const beam_bond<T>& b, const element_state<T>& e1,
                                const element_state<T>& e2) {
  using std::atan2;
  using std::sqrt;
  using V = Eigen::Matrix<T, 3, 1>;
  using M = Eigen::Matrix<T, 3, 3>;
  DBM_ASSERT(!(std::abs(detail::to_double(e1.orientation.squaredNorm()) - 1.0) >= 1e-4));
  DBM_ASSERT(!(std::abs(detail::to_double(e2.orientation.squaredNorm()) - 1.0) >= 1e-4));

  const V d = e2.position - e1.position;
  const T L = sqrt(d.squaredNorm());
  DBM_ASSERT(!(detail::to_double(L) <= 0.0));
  const V ex = d / L;

  const M f1 = (e1.orientation * b.rest_frame_1).toRotationMatrix();
  const M f2 = (e2.orientation * b.rest_frame_2).toRotationMatrix();
  const V a1 = f1.col(0), a2 = f2.col(0);
  const V v1 = detail::transport<T>(a1, f1.col(1), ex);
  const V v2 = detail::transport<T>(a2, f2.col(1), ex);

  const T cos_t = v1.dot(v2);
  const T sin_t = ex.dot(v1.cross(v2));
  const T theta_t = atan2(sin_t, cos_t);

  // Bisector of v1, v2 without trigonometry: v1 + v2 is well conditioned for
  // |theta_t| <= pi/2, e_x cross (v1 - v2) (perpendicular to v1 + v2 for unit
  // vectors) for |theta_t| >= pi/2; the sign follows theta_t, so that at
  // theta_t = +-pi e_y is v1 turned by theta_t / 2 as for every other angle.
  V ey;
  if (cos_t >= T(0)) {
    ey = v1 + v2;
  } else {
    ey = ex.cross(V(v1 - v2));
    if (theta_t < T(0)) ey = -ey;
  }
  ey /= sqrt(ey.squaredNorm());
  M frame;
  frame.col(0) = ex;
  frame.col(1) = ey;
  frame.col(2) = ex.cross(ey);

  const detail::end_tilt<T> t1 = detail::tilt<T>(a1, frame);
  const detail::end_tilt<T> t2 = detail::tilt<T>(a2, frame);

  beam_deformation<T> out;
  out.L = L;
  out.elongation = L - b.props.L0;
  out.theta_y1 = t1.theta_y;
  out.theta_z1 = t1.theta_z;
  out.theta_y2 = t2.theta_y;
  out.theta_z2 = t2.theta_z;
  out.theta_t = theta_t;
  out.slopes.a_y = t1.slope_y;
  out.slopes.b_y = t2.slope_y;
  out.slopes.a_z = t1.slope_z;
  out.slopes.b_z = t2.slope_z;
  out.frame = frame;
  return out;
}

/// Generalised forces of the clamped-clamped beam in the current beam frame
/// (DESIGN section 2), each the stiffness conjugate of one deformation
/// (positive = resisting a positive deformation):
///   N    = E A (L - L0) / L0                 axial, > 0 in tension
///   M_z1 = 2 E I (2 theta_z1 + theta_z2) / L0, M_z2 = 2 E I (theta_z1 + 2 theta_z2) / L0
///   M_y1 = 2 E I (2 theta_y1 + theta_y2) / L0, M_y2 = 2 E I (theta_y1 + 2 theta_y2) / L0
///   F_y  = (M_z1 + M_z2) / L = 6 E I (theta_z1 + theta_z2) / (L0 L)
///   F_z  = (M_y1 + M_y2) / L = 6 E I (theta_y1 + theta_y2) / (L0 L)
///   M_x  = G J theta_t / L0                  torsion
/// The shear uses the current chord L as the lever arm of the end moments
/// (textbook: L0^2): the pair of shear forces then balances M_1 + M_2 exactly,
/// so angular momentum is conserved, and planar bending is exactly
/// conservative.  L0 L = L0^2 (1 + strain): identical to first order, so the
/// small-deformation stiffness is the textbook 12x12 matrix.
/// How they act on the elements: see to_world().
template <class T>
struct beam_local_forces {
  T N, F_y, F_z, M_x, M_y1, M_z1, M_y2, M_z2;
};

/// Every component times factor, e.g. factor = 1 - D for E = (1 - D) E0 (eq 1).
template <class T>
beam_local_forces<T> scaled(const beam_local_forces<T>& f, const detail::type_identity_t<T>& factor) {
  return beam_local_forces<T>{factor * f.N,    factor * f.F_y,  factor * f.F_z,  factor * f.M_x,
                              factor * f.M_y1, factor * f.M_z1, factor * f.M_y2, factor * f.M_z2};
}

template <class T>
beam_local_forces<T> operator*(const detail::type_identity_t<T>& factor, const beam_local_forces<T>& f) {
  return scaled(f, factor);
}

/// Undamaged (modulus E0) forces for deformation d of a beam with properties p.
template <class T>
beam_local_forces<T> local_forces(const beam_properties<T>& p, const beam_deformation<T>& d) {
  const T EA = p.E0 * p.area();
  const T EI = p.E0 * p.second_moment();
  const T GJ = p.shear_modulus() * p.polar_moment();
  beam_local_forces<T> f;
  f.N = EA * d.elongation / p.L0;
  f.M_z1 = T(2) * EI * (T(2) * d.theta_z1 + d.theta_z2) / p.L0;
  f.M_z2 = T(2) * EI * (d.theta_z1 + T(2) * d.theta_z2) / p.L0;
  f.M_y1 = T(2) * EI * (T(2) * d.theta_y1 + d.theta_y2) / p.L0;
  f.M_y2 = T(2) * EI * (d.theta_y1 + T(2) * d.theta_y2) / p.L0;
  f.F_y = (f.M_z1 + f.M_z2) / d.L;
  f.F_z = (f.M_y1 + f.M_y2) / d.L;
  f.M_x = GJ * d.theta_t / p.L0;
  return f;
}

/// Forces and moments the beam exerts on its two elements, world frame,
/// applied at the element centres.
template <class T>
struct beam_end_loads {
  Eigen::Matrix<T, 3, 1> force_1, moment_1, force_2, moment_2;
};

/// World loads on the elements from the local forces f (DESIGN section 2):
///   force_1  = N e_x - F_y e_y + F_z e_z,      force_2 = -force_1
///   moment_1 =  M_x e_x - M_y1 e_y - M_z1 e_z
///   moment_2 = -M_x e_x - M_y2 e_y - M_z2 e_z
/// i.e. minus the textbook stiffness matrix times the end displacements and
/// rotations (the bending moment on end k opposes its rotation theta_k; the
/// shear pair, lever arm L, balances the two end moments; tension pulls the
/// elements together).  Sum of forces zero and moments balanced about any
/// point, to rounding.
///
/// Conservativeness: these are the textbook co-rotational loads, the exact
/// gradient of elastic_energy() (minus) for bending in one plane with
/// stretch, and to first order in general.  At finite rotation the exact
/// gradient has two more second-order terms, omitted here as in the textbook:
/// the torsion moment on end k acts along (a_k + e_x) / (1 + a_k . e_x)
/// (a_k: end k's axis) rather than e_x, with the matching shear, and
/// non-coplanar bending adds a torsion moment -+ 2 E I / L0 (theta_1 x theta_2) . e_x
/// on end 1 / end 2 (theta_k = theta_yk e_y + theta_zk e_z).  Consequences,
/// measured (tests/unit/test_beam.cpp): the work along a path from rest is
/// -Delta elastic_energy up to a relative O(theta) (~0.02 theta_max when
/// twist combines with bending in two planes, O(theta^2) otherwise), and the
/// work over a closed loop is O(theta^2) of the energy.
template <class T>
beam_end_loads<T> to_world(const beam_local_forces<T>& f, const beam_deformation<T>& d) {
  using V = Eigen::Matrix<T, 3, 1>;
  const V ex = d.frame.col(0), ey = d.frame.col(1), ez = d.frame.col(2);
  beam_end_loads<T> out;
  out.force_1 = f.N * ex - f.F_y * ey + f.F_z * ez;
  out.force_2 = -out.force_1;
  out.moment_1 = f.M_x * ex - f.M_y1 * ey - f.M_z1 * ez;
  out.moment_2 = -f.M_x * ex - f.M_y2 * ey - f.M_z2 * ez;
  return out;
}

/// Stored elastic energy of the undamaged beam, split by deformation mode
/// (the pseudo-mode weights of DESIGN section 5 need the split):
///   axial   = E A (L - L0)^2 / (2 L0)
///   bending = 2 E I / L0 * sum over y, z of (theta_1^2 + theta_1 theta_2 + theta_2^2)
///   torsion = G J theta_t^2 / (2 L0)
/// local_forces() are its derivatives with respect to L, the four bending
/// angles and theta_t.  For modulus (1 - D) E0 multiply by (1 - D).
template <class T>
struct beam_energy {
  T axial, bending, torsion;
  T total() const { return axial + bending + torsion; }
};

template <class T>
beam_energy<T> elastic_energy_split(const beam_properties<T>& p, const beam_deformation<T>& d) {
  const T EA = p.E0 * p.area();
  const T EI = p.E0 * p.second_moment();
  const T GJ = p.shear_modulus() * p.polar_moment();
  const T qz = d.theta_z1 * d.theta_z1 + d.theta_z1 * d.theta_z2 + d.theta_z2 * d.theta_z2;
  const T qy = d.theta_y1 * d.theta_y1 + d.theta_y1 * d.theta_y2 + d.theta_y2 * d.theta_y2;
  beam_energy<T> e;
  e.axial = EA * d.elongation * d.elongation / (T(2) * p.L0);
  e.bending = T(2) * EI * (qy + qz) / p.L0;
  e.torsion = GJ * d.theta_t * d.theta_t / (T(2) * p.L0);
  return e;
}

/// Total stored elastic energy (modulus E0): elastic_energy_split(p, d).total().
template <class T>
T elastic_energy(const beam_properties<T>& p, const beam_deformation<T>& d) {
  return elastic_energy_split(p, d).total();
}

}  // namespace dbm
