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

#include <cmath>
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

}  // namespace verify
}  // namespace dbm
