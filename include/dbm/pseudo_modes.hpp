// dbm — pseudo modes I* and II* of a beam (paper eq 5-10; docs/model.md section 4).
//
// Mode I*  : first-order elongation, opening <L - L0> (Macaulay bracket: a
//            compressed beam does not open in mode I*).
// Mode II* : curvilinear excess delta_sb = L_curve - L (shear and bending) plus
//            the torsion opening r |theta_t|.
// Stiffnesses are per unit section area (stress per opening, Pa/m), limits are
// openings (m) and energies are per unit beam section area (J/m^2), so that
// the cohesive law relates stress to opening as the paper states (section 2.3.1).
#pragma once

#include <dbm/detail/branch_free_math.hpp>
#include <dbm/detail/constants.hpp>
#include <dbm/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace dbm {

/// Material parameters of the damage law (paper Tables 2, 5).
template <class T>
struct damage_parameters {
  T G_f_I;    ///< mode I fracture energy of the material, J/m^2 (energy / area)
  T eps_e_I;  ///< elastic limit strain in mode I, dimensionless
  T alpha;    ///< mode II* / mode I* ratio of limits and energies (eq 9), dimensionless
};

/// Validated damage parameters: all three finite and > 0.  T is G_f_I's type
/// (or given: make_damage_parameters<float>(60.0, 1e-4, 5.0)); the other two
/// may be of any arithmetic type and are converted to it.
template <class T>
damage_parameters<T> make_damage_parameters(const T& G_f_I, const detail::type_identity_t<T>& eps_e_I,
                                            const detail::type_identity_t<T>& alpha) {
  static_assert(!std::is_integral_v<T>, "make_damage_parameters: a floating-point G_f_I (60.0, not 60)");
  detail::require_positive("G_f_I", G_f_I);
  detail::require_positive("eps_e_I", eps_e_I);
  detail::require_positive("alpha", alpha);
  return {G_f_I, eps_e_I, alpha};
}

/// Which shear stiffness K_shear enters K_II* (eq 6, 10).
enum class shear_stiffness_form {
  /// 12 E0 I / (A L0^3): the Euler-Bernoulli transverse stiffness per unit section
  /// area, Pa/m like every other stiffness (default).
  euler_bernoulli,
  /// E0 I / (L0^2 r) as printed in eq 6: units Pa*m, so results depend on the
  /// unit system.  Kept to compare with the paper.
  printed
};

/// Geometry and elasticity of one beam as the pseudo modes need it.
template <class T>
struct beam_section {
  T L0;         ///< rest length
  T radius;     ///< beam radius r
  T E0;         ///< undamaged Young modulus
  T nu;         ///< Poisson ratio, in (-1, 0.5)
  T A_voronoi;  ///< Voronoi face shared by the two elements (fig. 3)
};

/// Per-beam constants of the two pseudo modes, computed once when the beam is
/// set up (eq 5-9).
template <class T>
struct pseudo_mode_constants {
  T K_I;         ///< E0 / L0                        (eq 5, 8)
  T K_shear;     ///< see shear_stiffness_form         (eq 6)
  T K_bending;   ///< E0 / L0                        (eq 6)
  T K_torsion;   ///< E0 / ((1 + nu) L0)             (eq 7)
  T delta_e_I;   ///< eps_e,I L0                      (eq 8)
  T delta_e_II;  ///< alpha delta_e,I                 (eq 9)
  T G_f_I;       ///< (A / A_voronoi) G_f,I, per unit beam area (eq 8)
  T G_f_II;      ///< alpha G_f,I*                    (eq 9)
  T radius;      ///< r, turns the torsion angle into an opening (eq 7)
};

namespace detail {

/// Smallest mode I* beam energy G_f,I* for which the damage law does not snap
/// back at any mixity (docs/model.md section 6): lambda = G~f / (K~ de~) - de~ / 2 > 0, i.e.
/// G~f > K~ de~^2 / 2 for every direction of (a, b) and every admissible K_II
/// (a convex combination of K_shear, K_bending, K_torsion, so K_II <= K_max).
///
/// With u = a^2 / (a^2 + b^2) the condition reads
///     G_f,I* (u + (1 - u) / alpha) / de_I^2 > sqrt(K_I^2 u + K_max^2 (1 - u)) / 2,
/// so the bound is max over u in [0, 1] of g(u) = de_I^2 sqrt(p + q u) / (2 (m + n u))
/// with p = K_max^2, q = K_I^2 - K_max^2, m = 1 / alpha, n = 1 - 1 / alpha.
/// g'(u) has the sign of the linear q (m + n u) - 2 n (p + q u): g is unimodal,
/// and its maximum is at u = 0, u = 1 or the stationary point.
inline double snap_back_energy_bound(double K_I, double K_max, double delta_e_I, double alpha) {
  // Stiffnesses enter as ratios to K_max, so that their squares cannot overflow.
  const double kI = K_I / K_max;
  const double p = 1.0, q = kI * kI - 1.0, m = 1.0 / alpha, n = 1.0 - 1.0 / alpha;
  auto g = [&](double u) { return std::sqrt(p + q * u) / (2.0 * (m + n * u)); };
  double worst = std::max(g(0.0), g(1.0));
  if (n != 0.0 && q != 0.0) {
    const double u_star = (q * m - 2.0 * n * p) / (n * q);
    if (u_star > 0.0 && u_star < 1.0) worst = std::max(worst, g(u_star));
  }
  return worst * K_max * delta_e_I * delta_e_I;
}

}  // namespace detail

namespace detail {

template <class T>
void validate(const beam_section<T>& s, const damage_parameters<T>& d) {
  require_positive("L0", s.L0);
  require_positive("radius", s.radius);
  require_positive("E0", s.E0);
  require_open_interval("nu", s.nu, -1.0, 0.5);
  require_positive("A_voronoi", s.A_voronoi);
  require_positive("G_f_I", d.G_f_I);
  require_positive("eps_e_I", d.eps_e_I);
  require_positive("alpha", d.alpha);
}

template <class T>
pseudo_mode_constants<T> constants_of(const beam_section<T>& s, const damage_parameters<T>& d,
                                      shear_stiffness_form form) {
  const section_moments<T> sec = circular_section(s.radius);
  const T A = sec.A;
  pseudo_mode_constants<T> c;
  c.K_I = s.E0 / s.L0;
  c.K_bending = s.E0 / s.L0;
  c.K_torsion = s.E0 / ((T(1) + s.nu) * s.L0);
  // 12 E0 I / (A L0^3) with I / A = r^2 / 4.
  c.K_shear = form == shear_stiffness_form::euler_bernoulli
                  ? T(T(3) * s.E0 * s.radius * s.radius / (s.L0 * s.L0 * s.L0))
                  : T(s.E0 * (pi<T>() * s.radius * s.radius * s.radius / T(4)) / (s.L0 * s.L0));
  c.delta_e_I = d.eps_e_I * s.L0;
  c.delta_e_II = d.alpha * c.delta_e_I;
  c.G_f_I = (A / s.A_voronoi) * d.G_f_I;
  c.G_f_II = d.alpha * c.G_f_I;
  c.radius = s.radius;
  return c;
}

/// Smallest admissible material G_f,I for the beam of constants c (in double),
/// with a margin of a few rounding errors of T so that lambda also comes out
/// > 0 in T's arithmetic (it is a difference).
template <class T>
double min_material_energy(const pseudo_mode_constants<T>& c, const beam_section<T>& s,
                           const T& alpha) {
  const double K_max = std::max({to_double(c.K_shear), to_double(c.K_bending),
                                 to_double(c.K_torsion), to_double(c.K_I)});
  const double beam_bound =
      snap_back_energy_bound(to_double(c.K_I), K_max, to_double(c.delta_e_I), to_double(alpha));
  const double margin = 1.0 + 64.0 * scalar_epsilon<T>();
  const double r = to_double(s.radius);
  const double area_ratio = circular_section(r).A / to_double(s.A_voronoi);
  return margin * beam_bound / area_ratio;
}

}  // namespace detail

/// The smallest material fracture energy G_f,I for which the damage law of this
/// beam does not snap back at any mixity (docs/model.md section 6).  Validates its input.
template <class T>
double minimum_fracture_energy(const beam_section<T>& s, const damage_parameters<T>& d,
                               shear_stiffness_form form = shear_stiffness_form::euler_bernoulli) {
  detail::validate(s, d);
  return detail::min_material_energy(detail::constants_of(s, d, form), s, d.alpha);
}

/// The constants of eq 5-9 for one beam, validated.
///
/// Throws parameter_error for non-positive or non-finite L0, radius, E0,
/// A_voronoi, for nu outside (-1, 0.5), and when the damage law would snap
/// back (docs/model.md section 6); that message gives the smallest admissible G_f_I.
template <class T>
pseudo_mode_constants<T> make_pseudo_mode_constants(
    const beam_section<T>& s, const damage_parameters<T>& d,
    shear_stiffness_form form = shear_stiffness_form::euler_bernoulli) {
  detail::validate(s, d);
  const pseudo_mode_constants<T> c = detail::constants_of(s, d, form);
  const double min_material = detail::min_material_energy(c, s, d.alpha);
  if (!(detail::to_double(d.G_f_I) > min_material))
    throw parameter_error(
        "G_f_I", detail::to_double(d.G_f_I), "> " + detail::format_number(min_material),
        "makes the damage law snap back for this beam (fracture energy below the elastic "
        "energy at the peak: L0 = " + detail::format_number(detail::to_double(s.L0)) +
            ", radius = " + detail::format_number(detail::to_double(s.radius)) +
            ", E0 = " + detail::format_number(detail::to_double(s.E0)) +
            ", eps_e_I = " + detail::format_number(detail::to_double(d.eps_e_I)) + ")");
  return c;
}

/// Pseudo-mode openings and the mode II* stiffness at one instant.
template <class T>
struct pseudo_mode_openings {
  T opening_I;   ///< a = <L - L0> >= 0                 (eq 8, docs/model.md section 4)
  T delta_sb;    ///< L_curve - L >= 0                  (eq 6)
  T delta_t;     ///< r |theta_t| >= 0                  (eq 7)
  T opening_II;  ///< b = delta_sb + delta_t >= 0        (eq 9)
  T K_II;        ///< weighted stiffness of eq 9-10
};

/// Pseudo modes of eq 8-10 from the beam's kinematics and its undamaged forces.
///
/// elongation = L - L0 (signed); delta_sb from curvilinear_excess(); theta_t the
/// torsion angle; shear_force the magnitude of the transverse force and
/// bending_force that of the bending moment (mean of the two ends) over L, both
/// >= 0 (the kernel uses Euclidean norms: docs/model.md section 4; damage
/// scales them alike, so the undamaged values give the same weights).
/// Guards (docs/model.md section 4): shear_force + bending_force = 0 splits delta_sb's share
/// evenly between K_shear and K_bending; opening_II = 0 gives K_II = K_bending.
template <class T>
DBM_INLINE pseudo_mode_openings<T> pseudo_modes(const pseudo_mode_constants<T>& c, const T& elongation,
                                     const T& delta_sb, const T& theta_t, const T& shear_force,
                                     const T& bending_force) {
  using std::abs;
  using std::max;
  DBM_ASSERT(!(delta_sb < T(0)) && !(shear_force < T(0)) && !(bending_force < T(0)));
  pseudo_mode_openings<T> o;
  o.opening_I = max(elongation, T(0));
  o.delta_sb = delta_sb;
  o.delta_t = c.radius * abs(theta_t);
  o.opening_II = o.delta_sb + o.delta_t;
  // Eq 10 as nested convex combinations of weight fractions in [0, 1]:
  //   k_sb = w_s K_shear + (1 - w_s) K_bending,   w_s = F_s / (F_s + F_b),
  //   K_II = f_sb k_sb + (1 - f_sb) K_torsion,     f_sb = delta_sb / delta_II.
  // No product of a force or an opening with a stiffness: nothing overflows or
  // underflows for huge or subnormal forces and openings, and the result stays
  // between the smallest and the largest of the three stiffnesses; a pure
  // mechanism (w_s or f_sb exactly 0 or 1) gives its stiffness exactly.
  const T w = shear_force + bending_force;
  // Written as selects between computed values (safe denominators), so that
  // a loop over beams vectorises (beam_arrays.hpp).
  const bool forces = w > T(0), opened = o.opening_II > T(0);
  const T ratio_s = shear_force / (forces ? w : T(1));
  const T w_s = forces ? ratio_s : T(0.5);
  const T k_sb = w_s * c.K_shear + (T(1) - w_s) * c.K_bending;
  const T ratio_sb = o.delta_sb / (opened ? o.opening_II : T(1));
  const T f_sb = opened ? ratio_sb : T(1);
  const T K_weighted = f_sb * k_sb + (T(1) - f_sb) * c.K_torsion;
  // b = 0 (no mode II* at all) takes K_bending (docs/model.md section 4).
  o.K_II = opened ? K_weighted : c.K_bending;
  return o;
}


/// The energy-conjugate pseudo modes of effect::energy_conjugate
/// (docs/model.md section 4.1): the mode II* opening and stiffness defined by
/// the beam's own transverse elastic energy, so that the law's energy
/// K~ delta~^2 / 2 per unit area is what the beam stores and a beam dissipates
/// the law's G~_f in every mode.  With s = (theta_1 + theta_2) / 2 (S shape:
/// shear) and c = (theta_1 - theta_2) / 2 (C shape: bending) in each bending
/// plane, the Euler-Bernoulli energy splits without cross term,
///   U_shear = 3 EI2_L0 |s|^2,  U_bending = EI2_L0 |c|^2,  U_torsion = GJ_L0 theta_t^2 / 2,
/// and, with U the sum of the parts the model has (ModeII: shear and bending;
/// Torsion: torsion) and A = EA_L0 / K_I the section the constants imply,
///   K_II = (K_shear U_shear + K_bending U_bending + K_torsion U_torsion) / U
///   b    = sqrt(2 U / (A K_II)),       so that U = A K_II b^2 / 2.
/// Eq 10's three stiffnesses stay, weighted by energy instead of force; a
/// pure mechanism gives its own: b = L0 |s| (the transverse offset of the
/// S shape), r |c| (C shape), r |theta_t| / 2 (torsion) for the default
/// K_shear.  b is first order in the rotations, like a.  No curvilinear
/// excess is formed.  delta_sb and delta_t hold b's energy shares of shear
/// plus bending and of torsion (they sum to b).  The rotations are scaled by
/// one power of two before squaring (b is of degree 1 in them): tiny
/// rotations neither underflow nor lose b.  theta_*: the end rotations
/// relative to the chord and the twist (beam kinematics).
template <bool ModeII, bool Torsion, class T>
DBM_INLINE pseudo_mode_openings<T> energy_conjugate_modes(
    const pseudo_mode_constants<T>& c, const T& EA_L0, const T& EI2_L0, const T& GJ_L0,
    const T& elongation, const T& theta_y1, const T& theta_z1, const T& theta_y2,
    const T& theta_z2, const T& theta_t) {
  using std::abs;
  using std::max;
  const T l1 = (ModeII ? T(abs(theta_y1) + abs(theta_y2) + abs(theta_z1) + abs(theta_z2)) : T(0)) +
               (Torsion ? T(abs(theta_t)) : T(0));
  const T sc = detail::inverse_exponent_scale(l1);
  // Scaled first (exact): halving a subnormal rotation would round.
  const T y1 = theta_y1 * sc, y2 = theta_y2 * sc, z1 = theta_z1 * sc, z2 = theta_z2 * sc;
  const T sy = T(0.5) * (y1 + y2), sz = T(0.5) * (z1 + z2);
  const T cy = T(0.5) * (y1 - y2), cz = T(0.5) * (z1 - z2);
  const T tt = theta_t * sc;
  const T U_s = ModeII ? T(T(3) * EI2_L0 * (sy * sy + sz * sz)) : T(0);
  const T U_b = ModeII ? T(EI2_L0 * (cy * cy + cz * cz)) : T(0);
  const T U_t = Torsion ? T(T(0.5) * GJ_L0 * (tt * tt)) : T(0);
  const T U = U_s + U_b + U_t;
  // Selects between computed values (safe denominators): vectorises in loops.
  const bool opened = U > T(0);
  const T inv_U = T(1) / (opened ? U : T(1));
  const T w_s = U_s * inv_U, w_b = U_b * inv_U, w_t = U_t * inv_U;
  const T K_weighted = w_s * c.K_shear + w_b * c.K_bending + w_t * c.K_torsion;
  pseudo_mode_openings<T> o;
  o.opening_I = max(elongation, T(0));
  // No mode II* energy takes K_bending, as eq 10's guard does.
  o.K_II = opened ? K_weighted : c.K_bending;
  const T b = detail::kernel_sqrt(T(T(2) * (U / EA_L0) * (c.K_I / o.K_II))) / sc;
  o.opening_II = b;
  o.delta_sb = b * (w_s + w_b);
  o.delta_t = b * w_t;
  return o;
}
}  // namespace dbm
