// dbm — the stable time step of velocity Verlet on a beam lattice
// (docs/model.md section 8.2).
#pragma once

#include <dbm/beam_kernel.hpp>
#include <dbm/detail/constants.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace dbm {
namespace lattice {

/// dt_crit = 2 / omega_max, omega_max bounded from above by Gershgorin's
/// theorem on M^-1/2 K M^-1/2 of the linearised lattice: every beam's axial,
/// shear, bending, coupling and torsion stiffness is added to every row of its
/// two elements whatever its direction, so the bound is never optimistic.
/// Velocity Verlet is stable for dt < dt_crit.  With closure a contact pair
/// can be as stiff as E0 A_voronoi / L0, which then replaces E0 A.  Computed
/// in double for any scalar T of the lattice.  extra_rows and
/// extra_rotation_rows, when not empty, add to each element's translation and
/// rotation rows (the contacts of unbonded elements: integrator::enable_contacts).
template <class B, class T>
double critical_time_step(const std::vector<damaging_beam<B>>& beams, const std::vector<T>& mass,
                          const std::vector<T>& inertia, double E0, double nu, bool closure,
                          const std::vector<double>& extra_rows = {},
                          const std::vector<double>& extra_rotation_rows = {}) {
  const std::size_t n = mass.size();
  std::vector<double> row_t(n, 0.0), row_r(n, 0.0);
  const double G = E0 / (2 * (1 + nu));
  for (const auto& b : beams) {
    const auto& p = b.bond.props;
    const double L = double(p.L0);
    const dbm::detail::section_moments<double> sec = dbm::detail::circular_section(double(p.radius));
    const double A = sec.A, I = sec.I, J = sec.J;
    const double A_axial = closure ? std::max(A, double(b.A_voronoi)) : A;
    const double k_t = E0 * A_axial / L + 12 * E0 * I / (L * L * L);
    const double k_c = 6 * E0 * I / (L * L);
    const double k_rr = 4 * E0 * I / L + G * J / L, k_rr2 = 2 * E0 * I / L + G * J / L;
    const int i = b.bond.i, j = b.bond.j;
    const double mi = double(mass[i]), mj = double(mass[j]);
    const double Ii = double(inertia[i]), Ij = double(inertia[j]);
    row_t[i] += k_t / mi + k_t / std::sqrt(mi * mj) + k_c / std::sqrt(mi * Ii) + k_c / std::sqrt(mi * Ij);
    row_t[j] += k_t / mj + k_t / std::sqrt(mi * mj) + k_c / std::sqrt(mj * Ij) + k_c / std::sqrt(mj * Ii);
    row_r[i] += k_rr / Ii + k_rr2 / std::sqrt(Ii * Ij) + k_c / std::sqrt(Ii * mi) + k_c / std::sqrt(Ii * mj);
    row_r[j] += k_rr / Ij + k_rr2 / std::sqrt(Ii * Ij) + k_c / std::sqrt(Ij * mj) + k_c / std::sqrt(Ij * mi);
  }
  if (!extra_rows.empty())
    for (std::size_t i = 0; i < n; ++i) row_t[i] += extra_rows[i];
  if (!extra_rotation_rows.empty())
    for (std::size_t i = 0; i < n; ++i) row_r[i] += extra_rotation_rows[i];
  double lambda = 0;
  for (std::size_t i = 0; i < n; ++i) lambda = std::max({lambda, row_t[i], row_r[i]});
  return 2.0 / std::sqrt(lambda);
}

}  // namespace lattice
}  // namespace dbm
