// dbm — single-beam mixed-mode check (paper 2.6, Table 2, Fig. 5).
//
// One beam between two elements; element 1 is held, element 2 is moved by an
// imposed elongation u and an imposed torsion rotation theta about the beam
// axis, in the fixed ratio beta = r theta / u (the pseudo-mode mixity, since a
// pure tension-torsion motion has no curvilinear excess), until the beam breaks.
// The energy really dissipated is the work of the imposed motion minus the
// elastic energy the beam still stores, per unit beam section, split into the
// tension (I*) and torsion (II*) parts.  It is compared with the law's G~_f and
// with what the law predicts a real beam dissipates (docs/single-beam.md):
//   W = rho (G~_f - K~ delta~_e lambda / 100),
//   rho = (K_I a^2 + k_t b^2) / (K~ (a^2 + b^2)),   k_t = K_torsion / 4:
// the work the law asks for up to its cut-off (eq 4 drops the last 1% of the
// softening tail), times the ratio of the beam's stored energy to the law's
// secant energy K~ delta~^2 / 2 along the path (both grow as delta~^2, and
// dissipation is dD times the stored energy).
#pragma once

#include <dbm/beam_update.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace dbm {
namespace verify {

/// The beam of the check (SI).  A_voronoi = beam section, so that G_f,I* = G_f,I.
struct single_beam_setup {
  double L0 = 10e-3;      ///< m
  double radius = 1e-3;   ///< m
  double E0 = 30e9;       ///< Pa
  double nu = 0.2;
  double G_f_I = 60;      ///< J/m^2 (Table 2)
  double eps_e_I = 1e-4;  ///< (Table 2)
  double alpha = 5;       ///< (Table 2)
  int steps = 20000;      ///< load increments from zero to 1.02 delta~_u
};

struct single_beam_result {
  double beta;                      ///< r theta / u (infinity for pure torsion)
  double Gf_mixed, Gf_I_part, Gf_II_part;  ///< the law's G~_f and its terms, J/m^2
  double W_dissipated, W_I, W_II;   ///< measured from the work, J/m^2 of beam section
  double W_kernel_I, W_kernel_II;   ///< the kernel's own dissipation accounting, J/m^2
  double W_predicted;               ///< rho (G~_f - K~ delta~_e lambda / 100), J/m^2
  bool broke;
};

/// Runs the check for one mixity beta in [0, infinity], with scalar T for the
/// kernel (the work is summed in long double).
template <class T>
single_beam_result run_single_beam(const single_beam_setup& s, double beta) {
  using V = Eigen::Matrix<T, 3, 1>;
  using Q = Eigen::Quaternion<T>;
  const double area = detail::circular_section(s.radius).A;
  element_state<T> e1{V::Zero(), Q::Identity()};
  element_state<T> e2{V(T(s.L0), T(0), T(0)), Q::Identity()};
  damaging_beam<T> beam = make_damaging_beam(
      0, 1, e1, e2, T(s.E0), T(s.nu), T(s.radius), T(area),
      make_damage_parameters(T(s.G_f_I), T(s.eps_e_I), T(s.alpha)));

  // Direction of the path in (a, b) = (u, r theta); delta~ = path parameter.
  const bool pure_torsion = std::isinf(beta);
  const double ca = pure_torsion ? 0.0 : 1.0 / std::sqrt(1.0 + beta * beta);
  const double cb = pure_torsion ? 1.0 : beta / std::sqrt(1.0 + beta * beta);
  const auto& c = beam.modes;
  const mixed_mode_state<T> law = mixed_mode(T(ca), T(cb), c.K_I, c.K_torsion, c.delta_e_I,
                                             c.delta_e_II, c.G_f_I, c.G_f_II);
  const double s_max = 1.02 * double(ultimate_opening(law));

  single_beam_result out{};
  out.beta = beta;
  out.Gf_mixed = double(law.fracture_energy);
  out.Gf_I_part = double(law.fracture_energy_I);
  out.Gf_II_part = double(law.fracture_energy_II);
  const double k_t = double(c.K_torsion) / 4;
  const double cut_tail = double(law.stiffness) * double(law.elastic_limit) *
                          double(softening_length(law)) / 100;
  out.W_predicted = (out.Gf_mixed - cut_tail) * (double(c.K_I) * ca * ca + k_t * cb * cb) /
                    (double(law.stiffness) * (ca * ca + cb * cb));

  long double work_I = 0, work_II = 0;
  double N_prev = 0, M_prev = 0, u_prev = 0, th_prev = 0;
  beam_update_result<T> r{};
  for (int k = 1; k <= s.steps; ++k) {
    const double p = s_max * k / s.steps;
    const double u = ca * p, th = cb * p / s.radius;
    e2.position = V(T(s.L0 + u), T(0), T(0));
    e2.orientation = Q(Eigen::AngleAxis<T>(T(th), V::UnitX()));
    r = update_beam(beam, e1, e2);
    // External agent's loads on element 2: minus the beam's.
    const double N = -double(r.loads.force_2.x());
    const double M = -double(r.loads.moment_2.x());
    work_I += 0.5L * (N + N_prev) * (u - u_prev);
    work_II += 0.5L * (M + M_prev) * (th - th_prev);
    N_prev = N, M_prev = M, u_prev = u, th_prev = th;
  }
  out.broke = beam.damage.broken;
  const double omd = double(beam.damage.one_minus_D);
  const double stored_I = omd * double(r.undamaged_energy.axial);
  const double stored_II = omd * double(r.undamaged_energy.torsion + r.undamaged_energy.bending);
  out.W_I = double(work_I - stored_I) / area;
  out.W_II = double(work_II - stored_II) / area;
  out.W_dissipated = out.W_I + out.W_II;
  out.W_kernel_I = double(beam.dissipated_I) / area;
  out.W_kernel_II = double(beam.dissipated_II) / area;
  return out;
}

// ---- proportional paths in every mode (tension with torsion, bending, shear,
// and random directions), for either law ------------------------------------------
//
// A path moves both elements in proportion to one parameter p: element 2 by
// an elongation u p along the beam, each element i by a rotation omega_i p
// about a fixed axis (world frame; the beam lies along x).  Element 1 stays
// at the origin.  The beam is loaded to 1.02 times the p at which it breaks
// (found first by bisection on fresh beams: the law has no history along a
// monotone path), and the dissipated energy is the work of both elements'
// loads (trapezoid rule) minus the energy still stored, per unit beam section.
// It is compared with the law's promise at the mixity where damage starts:
// G~_f - K~ de~ lambda / 100 (eq 11, less the cut-off tail of eq 4).  For the
// energy-conjugate variant the mixity is constant along these paths and the
// promise is what the beam must dissipate; for the published law the mode II*
// opening of bending is of second order in p, so its mixity drifts and its
// dissipation is measured against the promise at onset.

/// One proportional path: per unit of p, the elongation of element 2 (m) and
/// the rotation vectors of the two elements (rad).
struct beam_path {
  double u = 0;
  double omega_1[3] = {0, 0, 0}, omega_2[3] = {0, 0, 0};
};

/// The families of paths: phi in [0, pi/2] turns from pure tension (0) to the
/// pure mode (pi/2).  The units are those of the energy-conjugate opening
/// (docs/model.md section 4.1), so that its mixity b / a is tan(phi) for the
/// first three: torsion r theta / 2, C-shaped bending r theta, S-shaped shear
/// (both ends turned alike, no chord motion) L0 theta.  random_direction: a
/// random direction of the seven rates (u >= 0) for each seed, phi unused.
enum class path_family { tension_torsion, tension_bending, tension_shear, random_direction };

inline const char* path_family_name(path_family f) {
  switch (f) {
    case path_family::tension_torsion: return "tension-torsion";
    case path_family::tension_bending: return "tension-bending";
    case path_family::tension_shear: return "tension-shear";
    default: return "random";
  }
}

inline beam_path family_path(path_family f, const single_beam_setup& s, double phi, unsigned seed = 0) {
  beam_path p;
  const double ca = std::cos(phi), cb = std::sin(phi);
  p.u = ca;
  switch (f) {
    case path_family::tension_torsion: p.omega_2[0] = 2 * cb / s.radius; break;
    case path_family::tension_bending:
      p.omega_1[2] = -cb / s.radius, p.omega_2[2] = cb / s.radius;
      break;
    case path_family::tension_shear: p.omega_1[2] = p.omega_2[2] = cb / s.L0; break;
    default: {
      // A small deterministic generator: the paths are the same on every platform.
      std::uint64_t x = 0x9E3779B97F4A7C15ull * (seed + 1);
      auto next = [&x] {
        x ^= x >> 12, x ^= x << 25, x ^= x >> 27;
        return double((x * 0x2545F4914F6CDD1Dull) >> 11) / 9007199254740992.0 * 2 - 1;
      };
      p.u = std::fabs(next());
      for (int c = 0; c < 3; ++c) p.omega_1[c] = next() / s.radius, p.omega_2[c] = next() / s.radius;
    }
  }
  return p;
}

struct path_result {
  double beta_onset;    ///< b / a of the law where damage starts (infinity without a)
  double Gf_onset;      ///< the law's G~_f there, J/m^2
  double promise;       ///< G~_f - K~ de~ lambda / 100 there, J/m^2
  double beta_break;    ///< b / a just before the cut-off (= beta_onset where the mixity is constant)
  double promise_break; ///< the promise at that mixity, J/m^2
  double W_dissipated;  ///< work - stored at the end, J/m^2 of beam section
  double W_kernel;      ///< the kernel's dissipation accounting, J/m^2
  double p_onset, p_break;
  bool broke;
};

namespace detail {

template <class T>
void path_states(const single_beam_setup& s, const beam_path& path, double p, element_state<T>& e1,
                 element_state<T>& e2) {
  using V = Eigen::Matrix<T, 3, 1>;
  using Q = Eigen::Quaternion<T>;
  auto turn = [p](const double* w) {
    const double n = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (n == 0) return Q::Identity();
    return Q(Eigen::AngleAxis<T>(T(n * p), V(T(w[0] / n), T(w[1] / n), T(w[2] / n))));
  };
  e1 = element_state<T>{V::Zero(), turn(path.omega_1)};
  e2 = element_state<T>{V(T(s.L0 + path.u * p), T(0), T(0)), turn(path.omega_2)};
}

}  // namespace detail

/// Runs one path to rupture with the kernel of Model in scalar T (the work
/// summed in long double).
template <class Model, class T>
path_result run_single_beam_path(const single_beam_setup& s, const beam_path& path) {
  const double area = dbm::detail::circular_section(s.radius).A;
  element_state<T> e1, e2;
  detail::path_states<T>(s, path, 0.0, e1, e2);
  const damaging_beam<T> fresh = make_damaging_beam(
      0, 1, e1, e2, T(s.E0), T(s.nu), T(s.radius), T(area),
      make_damage_parameters(T(s.G_f_I), T(s.eps_e_I), T(s.alpha)));
  // One update of a fresh beam b at p (the law without history).
  auto fresh_at = [&](double p, damaging_beam<T>& b) {
    b = fresh;
    detail::path_states<T>(s, path, p, e1, e2);
    return update_beam<Model>(b, e1, e2);
  };
  // Damaged? broken?
  auto probe = [&](double p, bool want_broken) {
    damaging_beam<T> b;
    fresh_at(p, b);
    return want_broken ? b.damage.broken : b.damage.one_minus_D < T(1);
  };
  auto bisect = [&](bool want_broken) {
    double hi = 1e-9;
    while (!probe(hi, want_broken) && hi < 10) hi *= 2;
    double lo = hi / 2;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      (probe(mid, want_broken) ? hi : lo) = mid;
    }
    return hi;
  };
  path_result out{};
  out.p_onset = bisect(false);
  out.p_break = bisect(true);
  // The law's mixity and promise at a p on a fresh beam.
  auto law_at = [&](double p, double& beta, double& Gf, double& promise) {
    damaging_beam<T> b;
    const auto r = fresh_at(p, b);
    const double a = double(r.openings.opening_I), bb = double(r.openings.opening_II);
    beta = a > 0 ? bb / a : std::numeric_limits<double>::infinity();
    Gf = double(r.mixed.fracture_energy);
    const double tail = double(r.mixed.stiffness) * double(r.mixed.elastic_limit) *
                        double(softening_length(r.mixed)) / 100;
    promise = Gf - tail;
  };
  law_at(out.p_onset, out.beta_onset, out.Gf_onset, out.promise);
  double Gf_break;
  law_at(out.p_break * (1 - 1e-9), out.beta_break, Gf_break, out.promise_break);
  damaging_beam<T> beam = fresh;
  const double p_max = 1.02 * out.p_break;
  long double work = 0;
  double load_prev[12] = {0};
  double p_prev = 0;
  for (int k = 1; k <= s.steps; ++k) {
    const double p = p_max * k / s.steps;
    detail::path_states<T>(s, path, p, e1, e2);
    const auto r = update_beam<Model>(beam, e1, e2);
    // The agent's loads on the elements: minus the beam's.
    const double load[12] = {-double(r.loads.force_1.x()),  -double(r.loads.force_1.y()),
                             -double(r.loads.force_1.z()),  -double(r.loads.moment_1.x()),
                             -double(r.loads.moment_1.y()), -double(r.loads.moment_1.z()),
                             -double(r.loads.force_2.x()),  -double(r.loads.force_2.y()),
                             -double(r.loads.force_2.z()),  -double(r.loads.moment_2.x()),
                             -double(r.loads.moment_2.y()), -double(r.loads.moment_2.z())};
    const double rate[12] = {0, 0, 0, path.omega_1[0], path.omega_1[1], path.omega_1[2],
                             path.u, 0, 0, path.omega_2[0], path.omega_2[1], path.omega_2[2]};
    for (int c = 0; c < 12; ++c) work += 0.5L * (load[c] + load_prev[c]) * rate[c] * (p - p_prev);
    std::copy(load, load + 12, load_prev);
    p_prev = p;
  }
  out.broke = beam.damage.broken;
  const double stored = double(stored_energy<Model>(beam, e1, e2));
  out.W_dissipated = double(work - stored) / area;
  out.W_kernel = double(beam.dissipated_I + beam.dissipated_II) / area;
  return out;
}

}  // namespace verify
}  // namespace dbm
