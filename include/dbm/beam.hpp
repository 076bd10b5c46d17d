// dbm — Euler-Bernoulli beam bond (paper section 2.1 and its reference [19];
// docs/model.md section 2).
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
#include <dbm/detail/constants.hpp>
#include <dbm/detail/branch_free_math.hpp>
#include <dbm/error.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace dbm {

/// Kinematic state of one element as the beam kernel sees it.
/// `orientation` maps the element's body frame to the world frame; it must be a
/// unit quaternion (integrators renormalise after each step).
template <class T>
struct element_state {
  Eigen::Matrix<T, 3, 1> position;
  Eigen::Quaternion<T> orientation;
};

/// Geometry and elasticity of a circular-section beam (docs/model.md section 2).
/// Built by make_beam_properties(), which validates.
template <class T>
struct beam_properties {
  T L0;      ///< rest length (> 0)
  T radius;  ///< section radius r (> 0)
  T E0;      ///< undamaged Young modulus (> 0)
  T nu;      ///< Poisson ratio, in (-1, 0.5)

  T area() const { return detail::circular_section(radius).A; }           ///< A = pi r^2
  T second_moment() const { return detail::circular_section(radius).I; }  ///< I = pi r^4 / 4
  T polar_moment() const { return detail::circular_section(radius).J; }   ///< J = pi r^4 / 2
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
  // The section's moments hold r^4: refused where T cannot (double r < ~1e-77 or
  // > ~1e77 m, float r < ~1e-10 or > ~1e9 m), rather than NaN or lost digits later.
  const detail::section_moments<T> sec = detail::circular_section(T(radius));
  detail::require_representable("pi r^2 (section area)", sec.A);
  detail::require_representable("pi r^4 / 4 (second moment of area)", sec.I);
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

namespace detail {

/// Set-up checks of the element states (parameter_error naming the quantity).
template <class T>
void require_finite_state(const char* name, const Eigen::Matrix<T, 3, 1>& x) {
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(to_double(x[c]))) throw parameter_error(name, to_double(x[c]), "finite coordinates");
}
/// An orientation must be a finite quaternion of norm in [1e-3, 1e3]: its
/// rotation is then well defined (a non-unit one is normalised at set-up); a
/// near-zero one is numerical noise, not a rotation.
template <class T>
void require_orientation(const char* name, const Eigen::Quaternion<T>& q) {
  double n2 = 0;
  for (int c = 0; c < 4; ++c) {
    const double v = to_double(q.coeffs()[c]);
    if (!std::isfinite(v)) throw parameter_error(name, v, "a quaternion of finite components");
    n2 += v * v;
  }
  const double n = std::sqrt(n2);
  if (!(n >= 1e-3 && n <= 1e3))
    throw parameter_error(name, n, "a quaternion of norm in [1e-3, 1e3] (normalised at set-up)",
                          "is the norm of a quaternion that is no rotation");
}
/// |d| without overflow or underflow of the squares: scaled by the power of
/// two of its largest component, which is exact, so that wherever the plain
/// sum of squares is finite this is its bits, the chord the kernel forms (the
/// rest state then has zero elongation).
template <class T>
T chord_length(const Eigen::Matrix<T, 3, 1>& d) {
  using std::sqrt;
  if constexpr (std::is_floating_point_v<T>) {
    const T m = std::max({std::abs(d.x()), std::abs(d.y()), std::abs(d.z())});
    if (!(m > T(0)) || !std::isfinite(m)) return m;
    const int e = std::ilogb(m);
    const Eigen::Matrix<T, 3, 1> s(std::scalbn(d.x(), -e), std::scalbn(d.y(), -e), std::scalbn(d.z(), -e));
    return std::scalbn(sqrt(s.x() * s.x() + s.y() * s.y() + s.z() * s.z()), e);
  } else {
    return sqrt(d.x() * d.x() + d.y() * d.y() + d.z() * d.z());
  }
}

}  // namespace detail

/// Creates the bond between elements i and j in their current (rest) states
/// (docs/model.md section 2: the end frames relative to each element are stored now).
/// L0 is the current distance of the centres.  Throws dbm::parameter_error
/// naming "L0" if the elements coincide, naming the position or orientation of
/// an element that is not finite (or whose quaternion is near zero: norms in
/// [1e-3, 1e3] are accepted and normalised), and as make_beam_properties() for
/// the material.  The per-step kernels then need unit quaternions.
template <class T>
beam_bond<T> make_beam_bond(int i, int j, const element_state<T>& e1, const element_state<T>& e2,
                            const detail::type_identity_t<T>& E0,
                            const detail::type_identity_t<T>& nu,
                            const detail::type_identity_t<T>& radius) {
  const Eigen::Matrix<T, 3, 1> d = e2.position - e1.position;
  detail::require_finite_state("position of element i", e1.position);
  detail::require_finite_state("position of element j", e2.position);
  detail::require_orientation("orientation of element i", e1.orientation);
  detail::require_orientation("orientation of element j", e2.orientation);
  const T L0 = detail::chord_length(d);
  detail::require_positive("L0", L0);
  const beam_properties<T> props = make_beam_properties<T>(L0, radius, E0, nu);
  const Eigen::Matrix<T, 3, 1> axis = d / L0;
  const Eigen::Quaternion<T> frame = detail::frame_from_axis<T>(axis);
  // For a unit quaternion the conjugate is the inverse; a non-unit one is the
  // rotation it represents (normalised below, through r1 and r2).
  Eigen::Quaternion<T> r1 = e1.orientation.conjugate() * frame;
  Eigen::Quaternion<T> r2 = e2.orientation.conjugate() * frame;
  r1 = Eigen::Quaternion<T>(r1.coeffs() / sqrt(r1.coeffs().squaredNorm()));
  r2 = Eigen::Quaternion<T>(r2.coeffs() / sqrt(r2.coeffs().squaredNorm()));
  return beam_bond<T>{i, j, props, r1, r2};
}

/// Deformation of a bond in its current beam frame (docs/model.md section 2).
/// Angles in radians; see the sign conventions at the top of this file.
template <class T>
struct beam_deformation {
  T L;           ///< current chord |x2 - x1|
  T elongation;  ///< L - L0, signed (> 0 in tension)
  T theta_y1, theta_z1, theta_y2, theta_z2;  ///< bending angles, in [-pi, pi]
  T theta_t;     ///< torsion theta_x,2 - theta_x,1, in [-pi, pi]
  end_slopes<T> slopes;          ///< geometric end slopes for curvilinear_excess (docs/model.md section 3)
  Eigen::Matrix<T, 3, 3> frame;  ///< columns e_x, e_y, e_z of the current beam frame (world)
};

/// |slope| cap of beam_deformation::slopes.  Reached at a tilt of
/// atan(1e3) = 89.94 deg: beyond ~90 deg an end slope has no meaning for the
/// Hermite deflection (the tangent turns back), and a beam bent that far broke
/// long before (its elastic limits are small rotations).  The cap keeps the
/// curvilinear integrand finite (its precondition is |slope| < 1e15); the
/// direction of the tilt is kept, only its magnitude is limited.
inline constexpr double max_end_slope = 1e3;

// ---- the beam's stages, on plain scalars -----------------------------------------
// Written once for every scalar (float, double, AutoDiffScalar) and for both
// entry points (update_beam, update_beams: beam_kernel.hpp): no branch, every
// case computed and then chosen by detail::select, so that a loop over beams
// vectorises (tilt's Branching, for one beam at a time, is the exception).
// The public functions below (deformation, local_forces, to_world,
// elastic_energy_split) are thin adapters to Eigen types over these stages.

/// Stiffness factors of a circular section, premultiplied once per beam.
template <class T>
struct section_stiffness {
  T EA_L0;   ///< E0 A / L0
  T EI2_L0;  ///< 2 E0 I / L0
  T GJ_L0;   ///< G J / L0
};

/// The section's stiffness factors from its properties (the one place they are formed).
template <class T>
section_stiffness<T> stiffness_of(const beam_properties<T>& p) {
  return section_stiffness<T>{p.E0 * p.area() / p.L0, T(2) * p.E0 * p.second_moment() / p.L0,
                              p.shear_modulus() * p.polar_moment() / p.L0};
}

namespace detail {

/// The beam's kinematics in its current frame (what deformation() reports).
template <class T>
struct beam_kinematics {
  T L, inv_L, elongation;      ///< chord, 1 / chord, L - L0
  T ex[3], ey[3], ez[3];       ///< current beam frame, world components
  T theta_y1, theta_z1, theta_y2, theta_z2, theta_t;  ///< bending angles, torsion
  end_slopes<T> slopes;        ///< for curvilinear_excess
};

/// Columns 0 and 1 (the end axis a and the carried transverse axis u) of the
/// rotation matrix of the unit quaternion q * r, q = (x, y, z, w) of an
/// element and r = (w, x, y, z) its rest frame.
template <class T>
DBM_INLINE void end_axes(const T* q, T w2, T x2, T y2, T z2, T* a, T* u) {
  const T w1 = q[3], x1 = q[0], y1 = q[1], z1 = q[2];
  const T w = w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2;
  const T x = w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2;
  const T y = w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2;
  const T z = w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2;
  a[0] = T(1) - T(2) * (y * y + z * z);
  a[1] = T(2) * (x * y + w * z);
  a[2] = T(2) * (x * z - w * y);
  u[0] = T(2) * (x * y - w * z);
  u[1] = T(1) - T(2) * (x * x + z * z);
  u[2] = T(2) * (y * z + w * x);
}

/// The unit vector u (perpendicular to the unit axis a) carried onto the plane
/// normal to the unit vector e by the minimal rotation a -> e:
/// R u = u - (e.u) / (1 + c) (a + e), c = a.e, exact for any angle below pi.
/// Formed times (1 + c), which the caller's normalisation removes (no division
/// here).  At 1 + c <= 1e-6 (the end axis points backwards, a beam broken long
/// ago) the minimal rotation is undefined: the half turn about the end's third
/// axis is taken, u -> -u; the rounding of 1 + c costs the formula a relative
/// eps / (1 + c), 1e-10 in double at the switch.  The result is re-projected on
/// the plane normal to e; returns its squared norm (never below ~1e-12).
template <class T>
DBM_INLINE T transport(const T* a, const T* u, const T* e, T* w) {
  const T one_plus_c = T(1) + a[0] * e[0] + a[1] * e[1] + a[2] * e[2];
  const bool regular = one_plus_c > T(1e-6);
  const T eu = e[0] * u[0] + e[1] * u[1] + e[2] * u[2];
  DBM_UNROLL for (int k = 0; k < 3; ++k) {
    const T carried = one_plus_c * u[k] - eu * (a[k] + e[k]), reversed = -u[k];
    w[k] = select(regular, carried, reversed);
  }
  const T ew = e[0] * w[0] + e[1] * w[1] + e[2] * w[2];
  DBM_UNROLL for (int k = 0; k < 3; ++k) w[k] -= ew * e[k];
  return w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
}

/// Tilt of the unit end axis a from e_x: the rotation vector of the minimal
/// rotation e_x -> a resolved on e_y, e_z (theta_y = -k z, theta_z = k y with
/// k = phi / sin(phi), y, z the axis' components), and the geometric slopes
/// y / c, z / c (c = cos(phi)) saturated at max_end_slope along the tilt.
/// Three cases, computed and selected:
///  - small tilt (c > 0, sin^2 < 1e-8): k by its series 1 + s^2/6 + 3 s^4/40
///    (the omitted term < 5/112 * 1e-24: exact in double; avoids the 0/0 of
///    atan2(s, c) / s and, for a dual number, the infinite derivative of sqrt
///    at 0, which the select discards);
///  - axis exactly reversed (sin = 0, c < 0): tilt pi about e_z, direction
///    undefined, slope saturated;
///  - otherwise k = atan2(s, c) / s.
/// 1/s (for k and the cap) and 1/c (for the slopes) come from one division;
/// 1/c is used only within the cap, s < cap c, which needs c > 1/cap roughly,
/// so c is replaced by 1 below 1e-4 and s c never underflows where 1/s would not.
/// Branching (the one-beam kernel, one_beam_step): the small-tilt case, where
/// most ends of a lattice are, branches past the atan2 instead of computing
/// both and selecting (the same bits).
template <bool Branching = false, class T>
DBM_INLINE void tilt(const T* a, const T* ex, const T* ey, const T* ez, T& theta_y, T& theta_z,
                     T& slope_y, T& slope_z) {
  const T c = a[0] * ex[0] + a[1] * ex[1] + a[2] * ex[2];
  const T y = a[0] * ey[0] + a[1] * ey[1] + a[2] * ey[2];
  const T z = a[0] * ez[0] + a[1] * ez[1] + a[2] * ez[2];
  const T s2 = y * y + z * z;
  const T s = kernel_sqrt(s2);
  // Bitwise & and | on the conditions (no short circuit: masks for the vectoriser).
  const bool small = (c > T(0)) & (s2 < T(1e-8));
  const bool reversed = !(s2 > T(0)) & !small;
  const T k_series = T(1) + s2 * (T(1) / T(6) + s2 * (T(3) / T(40)));
  const T s_safe = select(s > T(0), s, T(1));
  const T c_safe = select(c > T(1e-4), c, T(1));
  const T inv_sc = T(1) / (s_safe * c_safe);
  const T inv_s = c_safe * inv_sc, inv_c = s_safe * inv_sc;
  T k;
  if constexpr (Branching) {
    k = small ? k_series : T(kernel_atan2(s, c) * inv_s);
  } else {
    const T k_general = kernel_atan2(s, c) * inv_s;
    k = select(small, k_series, k_general);
  }
  const T cap = T(max_end_slope);
  const bool within = small | (s < cap * c);
  const T sat = cap * inv_s;
  const T ty = -k * z, tz = k * y, py = y * inv_c, pz = z * inv_c, qy = sat * y, qz = sat * z;
  theta_y = select(reversed, T(0), ty);
  theta_z = select(reversed, pi<T>(), tz);
  const T sy = select(within, py, qy), sz = select(within, pz, qz);
  slope_y = select(reversed, cap, sy);
  slope_z = select(reversed, T(0), sz);
}

/// Stage 1, kinematics (docs/model.md section 2): the current beam frame and the
/// deformation measured in it, from the two elements' positions x (3 values)
/// and unit quaternions q (x, y, z, w: Eigen's coefficient order) and the
/// beam's rest length and rest frames r = (w, x, y, z).
///  - e_x = (x2 - x1) / L;
///  - each end's transverse axis carried onto the plane normal to e_x by the
///    minimal rotation of its axis onto e_x (transport), both normalised with
///    one division;
///  - theta_t = signed angle between the two carried axes about e_x; e_y their
///    bisector (v1 + v2 for cos >= 0, +-e_x x (v1 - v2) otherwise, the sign
///    read from sin and cos so that the frame does not wait for the atan2),
///    e_z = e_x x e_y;
///  - bending angles and slopes: tilt() of each end axis.
/// Covariant under a global rotation at every step: a rigid motion gives zero
/// deformation to rounding.  Angles wrap at +-pi.
///
/// Written as two halves, so that a loop over many beams may run them as two
/// loops (fewer values live in each: staged_loop, beam_arrays.hpp) with the
/// same arithmetic: kinematics_frame (chord, frame, torsion, and the two end
/// axes) and kinematics_tilts (the ends' bending angles and slopes from them).
template <class T>
DBM_INLINE void kinematics_frame(const T& L0, const T* r1, const T* r2, const T* x1, const T* q1,
                                 const T* x2, const T* q2, beam_kinematics<T>& k, T* a1, T* a2) {
  T* ex = k.ex;
  DBM_UNROLL for (int c = 0; c < 3; ++c) ex[c] = x2[c] - x1[c];
  k.L = kernel_sqrt(T(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]));
  k.inv_L = T(1) / k.L;
  DBM_UNROLL for (int c = 0; c < 3; ++c) ex[c] *= k.inv_L;
  k.elongation = k.L - L0;
  T u1[3], u2[3];
  end_axes(q1, r1[0], r1[1], r1[2], r1[3], a1, u1);
  end_axes(q2, r2[0], r2[1], r2[2], r2[3], a2, u2);
  T v1[3], v2[3];
  const T n1 = kernel_sqrt(transport(a1, u1, ex, v1));
  const T n2 = kernel_sqrt(transport(a2, u2, ex, v2));
  const T inv_n12 = T(1) / (n1 * n2);  // 1/n1 and 1/n2 from one division
  const T inv_n1 = n2 * inv_n12, inv_n2 = n1 * inv_n12;
  DBM_UNROLL for (int c = 0; c < 3; ++c) v1[c] *= inv_n1, v2[c] *= inv_n2;
  const T cos_t = v1[0] * v2[0] + v1[1] * v2[1] + v1[2] * v2[2];
  const T cx = v1[1] * v2[2] - v1[2] * v2[1], cy = v1[2] * v2[0] - v1[0] * v2[2],
          cz = v1[0] * v2[1] - v1[1] * v2[0];
  const T sin_t = ex[0] * cx + ex[1] * cy + ex[2] * cz;
  k.theta_t = kernel_atan2(sin_t, cos_t);
  // theta_t < 0 exactly when sin_t < 0, or sin_t = -0 with cos_t < 0
  // (atan2(-0, x < 0) = -pi): at theta_t = +-pi e_y is v1 turned by theta_t / 2.
  const bool theta_negative = (sin_t < T(0)) | (sign_bit(sin_t) & (cos_t < T(0)));
  const T sg = select(theta_negative, T(-1), T(1));
  const bool near = cos_t >= T(0);
  const T dv[3] = {v1[0] - v2[0], v1[1] - v2[1], v1[2] - v2[2]};
  const T sum[3] = {v1[0] + v2[0], v1[1] + v2[1], v1[2] + v2[2]};
  const T turned[3] = {sg * (ex[1] * dv[2] - ex[2] * dv[1]), sg * (ex[2] * dv[0] - ex[0] * dv[2]),
                       sg * (ex[0] * dv[1] - ex[1] * dv[0])};
  T* ey = k.ey;
  DBM_UNROLL for (int c = 0; c < 3; ++c) ey[c] = select(near, sum[c], turned[c]);
  const T inv_y = T(1) / kernel_sqrt(T(ey[0] * ey[0] + ey[1] * ey[1] + ey[2] * ey[2]));
  DBM_UNROLL for (int c = 0; c < 3; ++c) ey[c] *= inv_y;
  k.ez[0] = ex[1] * ey[2] - ex[2] * ey[1];
  k.ez[1] = ex[2] * ey[0] - ex[0] * ey[2];
  k.ez[2] = ex[0] * ey[1] - ex[1] * ey[0];
}

/// The second half of stage 1: tilt() of each end axis in k's frame.
template <bool Branching = false, class T>
DBM_INLINE void kinematics_tilts(const T* a1, const T* a2, beam_kinematics<T>& k) {
  tilt<Branching>(a1, k.ex, k.ey, k.ez, k.theta_y1, k.theta_z1, k.slopes.a_y, k.slopes.a_z);
  tilt<Branching>(a2, k.ex, k.ey, k.ez, k.theta_y2, k.theta_z2, k.slopes.b_y, k.slopes.b_z);
}

/// Stage 1 whole: both halves.
template <class T>
DBM_INLINE beam_kinematics<T> kinematics(const T& L0, const T* r1, const T* r2, const T* x1,
                                         const T* q1, const T* x2, const T* q2) {
  beam_kinematics<T> k;
  T a1[3], a2[3];
  kinematics_frame(L0, r1, r2, x1, q1, x2, q2, k, a1, a2);
  kinematics_tilts(a1, a2, k);
  return k;
}

}  // namespace detail

/// Deformation of bond b for the current element states (docs/model.md
/// section 2): the kinematics stage (detail::kinematics, exact for any finite
/// rotation, no small-angle shortcut) with the frame as an Eigen matrix.
/// Angles in radians; see the sign conventions at the top of this file.
/// Preconditions: b built by make_beam_bond(); unit quaternions; L > 0.
template <class T>
beam_deformation<T> deformation(const beam_bond<T>& b, const element_state<T>& e1,
                                const element_state<T>& e2) {
  DBM_ASSERT(!(std::abs(detail::to_double(e1.orientation.squaredNorm()) - 1.0) >= 1e-4));
  DBM_ASSERT(!(std::abs(detail::to_double(e2.orientation.squaredNorm()) - 1.0) >= 1e-4));
  const T r1[4] = {b.rest_frame_1.w(), b.rest_frame_1.x(), b.rest_frame_1.y(), b.rest_frame_1.z()};
  const T r2[4] = {b.rest_frame_2.w(), b.rest_frame_2.x(), b.rest_frame_2.y(), b.rest_frame_2.z()};
  const detail::beam_kinematics<T> k =
      detail::kinematics(b.props.L0, r1, r2, e1.position.data(), e1.orientation.coeffs().data(),
                         e2.position.data(), e2.orientation.coeffs().data());
  DBM_ASSERT(!(detail::to_double(k.L) <= 0.0));
  beam_deformation<T> out;
  out.L = k.L;
  out.elongation = k.elongation;
  out.theta_y1 = k.theta_y1;
  out.theta_z1 = k.theta_z1;
  out.theta_y2 = k.theta_y2;
  out.theta_z2 = k.theta_z2;
  out.theta_t = k.theta_t;
  out.slopes = k.slopes;
  DBM_UNROLL for (int c = 0; c < 3; ++c) out.frame(c, 0) = k.ex[c], out.frame(c, 1) = k.ey[c], out.frame(c, 2) = k.ez[c];
  return out;
}

/// Generalised forces of the clamped-clamped beam in the current beam frame
/// (docs/model.md section 2), each the stiffness conjugate of one deformation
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

/// Stored elastic energy of the undamaged beam, split by deformation mode
/// (the pseudo-mode weights and the dissipation split need it):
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

namespace detail {

/// Stage 2, undamaged forces (modulus E0) for the kinematics k.
template <class T>
DBM_INLINE beam_local_forces<T> undamaged_forces(const section_stiffness<T>& s,
                                                 const beam_kinematics<T>& k) {
  beam_local_forces<T> f;
  f.N = s.EA_L0 * k.elongation;
  f.M_z1 = s.EI2_L0 * (T(2) * k.theta_z1 + k.theta_z2);
  f.M_z2 = s.EI2_L0 * (k.theta_z1 + T(2) * k.theta_z2);
  f.M_y1 = s.EI2_L0 * (T(2) * k.theta_y1 + k.theta_y2);
  f.M_y2 = s.EI2_L0 * (k.theta_y1 + T(2) * k.theta_y2);
  f.F_y = (f.M_z1 + f.M_z2) * k.inv_L;
  f.F_z = (f.M_y1 + f.M_y2) * k.inv_L;
  f.M_x = s.GJ_L0 * k.theta_t;
  return f;
}

/// The undamaged stored energy, split (beam_energy).
template <class T>
DBM_INLINE beam_energy<T> energy_split(const section_stiffness<T>& s, const beam_kinematics<T>& k) {
  const T qz = k.theta_z1 * k.theta_z1 + k.theta_z1 * k.theta_z2 + k.theta_z2 * k.theta_z2;
  const T qy = k.theta_y1 * k.theta_y1 + k.theta_y1 * k.theta_y2 + k.theta_y2 * k.theta_y2;
  beam_energy<T> e;
  e.axial = T(0.5) * s.EA_L0 * k.elongation * k.elongation;
  e.bending = s.EI2_L0 * (qy + qz);
  e.torsion = T(0.5) * s.GJ_L0 * k.theta_t * k.theta_t;
  return e;
}

/// Stage 5, world loads: force on element 1 (on element 2 it is the
/// opposite) and the moments on each end (to_world()).
template <class T>
DBM_INLINE void world_loads(const beam_local_forces<T>& f, const beam_kinematics<T>& k, T* force_1,
                            T* moment_1, T* moment_2) {
  DBM_UNROLL for (int c = 0; c < 3; ++c) {
    force_1[c] = f.N * k.ex[c] - f.F_y * k.ey[c] + f.F_z * k.ez[c];
    moment_1[c] = f.M_x * k.ex[c] - f.M_y1 * k.ey[c] - f.M_z1 * k.ez[c];
    moment_2[c] = -f.M_x * k.ex[c] - f.M_y2 * k.ey[c] - f.M_z2 * k.ez[c];
  }
}

/// The adapters' kinematics from a public beam_deformation (frame as columns).
template <class T>
beam_kinematics<T> kinematics_of(const beam_deformation<T>& d) {
  beam_kinematics<T> k;
  k.L = d.L;
  k.inv_L = T(1) / d.L;
  k.elongation = d.elongation;
  DBM_UNROLL for (int c = 0; c < 3; ++c) k.ex[c] = d.frame(c, 0), k.ey[c] = d.frame(c, 1), k.ez[c] = d.frame(c, 2);
  k.theta_y1 = d.theta_y1, k.theta_z1 = d.theta_z1, k.theta_y2 = d.theta_y2, k.theta_z2 = d.theta_z2;
  k.theta_t = d.theta_t;
  k.slopes = d.slopes;
  return k;
}

}  // namespace detail

/// Undamaged (modulus E0) forces for deformation d of a beam with properties p
/// (the stage detail::undamaged_forces).
template <class T>
beam_local_forces<T> local_forces(const beam_properties<T>& p, const beam_deformation<T>& d) {
  return detail::undamaged_forces(stiffness_of(p), detail::kinematics_of(d));
}

/// Forces and moments the beam exerts on its two elements, world frame,
/// applied at the element centres.
template <class T>
struct beam_end_loads {
  Eigen::Matrix<T, 3, 1> force_1, moment_1, force_2, moment_2;
};

/// World loads on the elements from the local forces f (docs/model.md section 2):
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
  beam_end_loads<T> out;
  detail::world_loads(f, detail::kinematics_of(d), out.force_1.data(), out.moment_1.data(),
                      out.moment_2.data());
  out.force_2 = -out.force_1;
  return out;
}

/// The undamaged stored energy of deformation d, split (the stage detail::energy_split).
template <class T>
beam_energy<T> elastic_energy_split(const beam_properties<T>& p, const beam_deformation<T>& d) {
  return detail::energy_split(stiffness_of(p), detail::kinematics_of(d));
}

/// The rotation of an element over a time step, exp(dt w / 2) as a unit
/// quaternion: rotation by |w| dt about the angular velocity w (world frame,
/// rad/s).  The one quaternion exponential of the project: the reference
/// integrator, the LAMMPS coupling and the tests use it, so that the same w
/// gives the same bits everywhere.  sin(half) / |w| = dt/2 sinc(half): below
/// half = 0.01 rad (a step turns an element by far less) the Taylor series to
/// half^8 are exact to rounding (next terms half^10 / 10! < 3e-27 and
/// half^10 / 11!) and avoid both 0/0 and the two libm calls.
template <class T>
Eigen::Quaternion<T> rotation_increment(const Eigen::Matrix<T, 3, 1>& w, const T& dt) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T n = sqrt(w.squaredNorm());
  const T half = T(0.5) * dt * n;
  if (half < T(1e-2)) {
    const T h2 = half * half;
    auto by = [h2](int k) { return h2 * (T(1) / T(k)); };  // folded: no division
    const T c = T(1) - by(2) * (T(1) - by(12) * (T(1) - by(30) * (T(1) - by(56))));
    const T sinc = T(1) - by(6) * (T(1) - by(20) * (T(1) - by(42) * (T(1) - by(72))));
    const T s = T(0.5) * dt * sinc;
    return Eigen::Quaternion<T>(c, s * w.x(), s * w.y(), s * w.z());
  }
  const T s = sin(half) / n;
  return Eigen::Quaternion<T>(cos(half), s * w.x(), s * w.y(), s * w.z());
}

/// Total stored elastic energy (modulus E0): elastic_energy_split(p, d).total().
template <class T>
T elastic_energy(const beam_properties<T>& p, const beam_deformation<T>& d) {
  return elastic_energy_split(p, d).total();
}

}  // namespace dbm
