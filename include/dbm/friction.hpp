// dbm — Coulomb friction on the closed part of a beam's Voronoi face
// (effect::friction, not in effect::all; docs/model.md section 7.1).
//
// The paper's model has none (its section 3.3 and conclusion): a closed crack
// slides freely, so a tension-unloading test leaves no residual strain at
// zero stress and a reclosed crack no hysteresis.  With effect::friction the
// default closure's contact (closure.hpp) also resists sliding:
//   - the tangential displacement u of the face: the relative transverse
//     displacement of the two elements' face midpoints, in the beam's own
//     frame (objective), from the symmetric part of the end rotations,
//     phi = (theta_1 + theta_2) / 2:  u_y = -L0 phi_z,  u_z = L0 phi_y  (the
//     face sits halfway along the beam; a pure bending, theta_1 = -theta_2,
//     moves the midpoints together and slides nothing);
//   - an elastic-slip spring F = D_c k_t (u - s), k_t = G0 A_voronoi / L0,
//     D_c the damage at contact onset (the closure's), s the slip;
//   - the Coulomb cap |F| <= mu N_c, N_c = D_c K_v <-(L - L0)> the face's
//     normal force (K_v = E0 A_voronoi / L0), by a return mapping: a trial
//     force above the cap slides s along it until |F| = mu N_c;
//   - while the pair is open there is no contact: s follows u, so a contact
//     starts unstretched (s is reset at contact onset).
// Energy: the spring stores D_c k_t |u - s|^2 / 2; a slide dissipates
// mu N_c |ds| (>= 0), booked apart from the damage's.  The loads are the
// derivatives of the spring energy: a force F on the face, lever arm L0 / 2
// from each element, i.e. generalised moments on the symmetric rotation.
// A small-sliding model, as the closure: u is linear in the rotations, valid
// while they stay small (a broken pair that slides by a sizeable part of L0 is
// no longer a face contact).  No rolling or twisting resistance.
#pragma once

#include <dbm/detail/branch_free_math.hpp>
#include <dbm/error.hpp>

namespace dbm {

/// k_t of the friction spring (N/m): G0 A_voronoi / L0 (the closure's face
/// stiffness K_v in shear, G0 = E0 / (2 (1 + nu))).
template <class T>
T friction_stiffness(const T& G0, const T& A_voronoi, const T& L0) {
  return G0 * A_voronoi / L0;
}

namespace detail {

/// One step of the return mapping, branch-free.  stiffness = D_c k_t, cap =
/// mu N_c (>= 0), contact: the pair is compressed, finite: the step's
/// kinematics are finite (else the slip is kept); u the face's tangential
/// displacement, s the slip before the step (both m, beam frame).  Returns the
/// face force (on element 2 it is -force, on element 1 +force: it resists u
/// growing), the slip after the step and the energy the slide dissipated.
template <class T>
struct friction_terms {
  T force_y, force_z;
  T slip_y, slip_z;
  T dissipated;
};
template <class T>
DBM_INLINE friction_terms<T> friction_step(const T& stiffness, const T& cap, bool contact, bool finite,
                                           const T& u_y, const T& u_z, const T& s_y, const T& s_z) {
  using std::abs;
  const T e_y = u_y - s_y, e_z = u_z - s_z;  // trial elastic displacement
  // |e| without overflow or underflow of its squares: scaled by a power of two.
  const T sc = inverse_exponent_scale(T(abs(e_y) + abs(e_z)));
  const T ey_s = e_y * sc, ez_s = e_z * sc;
  const T e_norm = kernel_sqrt(T(ey_s * ey_s + ez_s * ez_s)) / sc;
  const T trial = stiffness * e_norm;
  const bool sliding = trial > cap;
  // Fraction of the trial displacement kept elastic: 1 when sticking,
  // cap / trial when sliding, 0 without contact (s then follows u).
  const T kept = select(contact, select(sliding, T(cap / select(sliding, trial, T(1))), T(1)), T(0));
  friction_terms<T> f;
  f.force_y = stiffness * kept * e_y;
  f.force_z = stiffness * kept * e_z;
  f.slip_y = select(finite, T(u_y - kept * e_y), s_y);
  f.slip_z = select(finite, T(u_z - kept * e_z), s_z);
  f.dissipated = select(finite & contact & sliding, T(cap * (T(1) - kept) * e_norm), T(0));
  return f;
}

/// The energy the friction spring stores: D_c k_t |u - s|^2 / 2.
template <class T>
DBM_INLINE T friction_energy(const T& stiffness, const T& u_y, const T& u_z, const T& s_y, const T& s_z) {
  const T e_y = u_y - s_y, e_z = u_z - s_z;
  return T(0.5) * stiffness * (e_y * e_y + e_z * e_z);
}

}  // namespace detail

/// Checks a Coulomb friction coefficient mu (finite, >= 0; parameter_error).
inline void require_friction_coefficient(double mu) {
  detail::require_non_negative("friction coefficient mu", mu);
}

}  // namespace dbm
