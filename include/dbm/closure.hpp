// dbm — closure of damaged and broken beams: the unilateral effect (paper eq 13-14;
// docs/model.md section 7).
//
// While the pair is compressed (L < L0) the micro-cracks of the beam's
// Voronoi face close: a normal force over the whole Voronoi face A_voronoi
// rather than the beam section pushes the elements apart, and while the beam
// still exists the closed crack carries its undamaged bending and torsion
// moments again (eq 13; the shear forces that go with the bending moments are
// restored with them, else the moments on the two elements would not balance).
// A broken beam (D = 1) stays a frictionless contact pair: normal force only.
// Friction is not part of the paper's model; effect::friction adds it on the
// default closure's contact (friction.hpp).
//
// Two laws (docs/model.md section 7):
//  - the default, energy-consistent: the closure acts with the damage D_c and
//    the rotations theta_c the beam had at contact onset, taken while the pair
//    is open (where the closure term is zero, so taking them costs no energy)
//    and frozen while it stays compressed.  Free energy
//        psi = (1 - D) psi_0(u, theta)
//            + D_c [ K_v <-u>^2 / 2 + g(u) psi_t0(theta - theta_c) ],
//    u = L - L0, K_v = E0 A_voronoi / L0, psi_t0 the undamaged transverse
//    (bending + torsion) energy, g(u) = min(<-u> / delta_c, 1) the closing
//    ramp.  Every load is a derivative of psi, and the dissipation is
//    dD psi_0 >= 0: the closure creates no energy.
//  - effect::printed_closure, eq 13-14 as printed: the current D and the
//    rotations from the rest state, switched on at L = L0.  Compressed, its
//    axial stiffness (1 - D) K_b + D K_v grows with D wherever K_v > K_b
//    (K_b = E0 A / L0): compress by a, raise D by dD while compressed, unload,
//    and the pair gives back a^2 dD (K_v - K_b) / 2 more than it received.
#pragma once

#include <dbm/damage_law.hpp>

namespace dbm {

/// What the closure adds to the damaged beam's loads (eq 13).
template <class T>
struct closure_response {
  /// Added to the beam's normal force N (tension positive): <= 0, pushes apart.
  T normal_force{0};
  /// Added to the damage factor (1 - D) of the shear forces, bending and torsion moments.
  T transverse_factor{0};
};

/// K_closure of eq 14 (N/m) for damage D: D E0 A_voronoi / L0.
template <class T>
T closure_stiffness(const T& D, const T& E0, const T& A_voronoi, const T& L0) {
  return D * (E0 * A_voronoi / L0);
}

/// The closing depth delta_c of the ramp g, in units of the beam's delta_e,I:
/// the default closure's, and that of effect::smooth_closure on the printed law.
/// Why 10 (measured with the printed law's restore, whose moments are those
/// from the rest state; the default's, since contact onset, are smaller): the
/// restore's axial reaction D U_t / delta_c couples the beam's rotations to its
/// length with a stiffness ~ D M / delta_c that grows with the
/// moment; with delta_c = delta_e,I it outgrew the time step's bound once
/// fragments rotated (the single-notch plate of paper 4, docs/model.md
/// section 7); 5 was marginal, 10 and 20 ran clean.  For the paper's eps_e,I
/// this is 1e-3 to 2e-3 in strain: a closed crack takes back its moments over
/// a shortening of that order, well below the compressive peak strain.
inline constexpr double closure_depth_factor = 10;

/// The state the default closure keeps: the damage and the five rotations
/// (bending angles of both ends, twist; beam.hpp's beam_kinematics) at contact
/// onset.  Taken at every step while the pair is open, frozen while compressed.
template <class T>
struct closure_onset {
  T D{0};
  T theta_y1{0}, theta_z1{0}, theta_y2{0}, theta_z2{0}, theta_t{0};
};

namespace detail {

/// The closure stage of the per-beam kernel (beam_kernel.hpp), branch-free.
/// D the damage, K0 = E0 A_voronoi / L0 (K_closure = D K0), elongation L - L0,
/// U_t the undamaged transverse (bending + torsion) energy, inv_dc the
/// reciprocal of the closing depth (Smooth only).  Also returns the energy the
/// closure stores: D K0 (L - L0)^2 / 2 + (transverse factor) U_t.
template <class T>
struct closure_terms {
  T normal_force, transverse_factor, energy;
};
template <bool Smooth, class T>
DBM_INLINE closure_terms<T> closure_step(const T& D, bool broken, const T& K0, const T& elongation,
                                         const T& U_t, const T& inv_dc) {
  const bool compressed = elongation < T(0);
  const T pushed = D * K0 * elongation;
  const T spring = T(0.5) * pushed * elongation;
  closure_terms<T> c;
  if constexpr (Smooth) {
    const T g_raw = -elongation * inv_dc;
    const T g = select(compressed, select(g_raw < T(1), g_raw, T(1)), T(0));
    const bool ramp = compressed & (g_raw < T(1)) & !broken;
    const T engage = D * U_t * inv_dc;
    c.normal_force = select(compressed, pushed, T(0)) - select(ramp, engage, T(0));
    c.transverse_factor = select(broken, T(0), T(D * g));
  } else {
    c.normal_force = select(compressed, pushed, T(0));
    c.transverse_factor = select(compressed & !broken, D, T(0));
  }
  c.energy = select(compressed, spring, T(0)) + c.transverse_factor * U_t;
  return c;
}

/// The default closure stage (energy-consistent, see the top of this file),
/// branch-free.  D_c the damage at onset, K0 = E0 A_voronoi / L0, elongation
/// L - L0, U_c = psi_t0(theta - theta_c) the undamaged transverse energy of the
/// rotations since onset, inv_dc = 1 / delta_c.  Returns the axial force it
/// adds (<= 0: pushes apart; -D_c U_c / delta_c of it on the ramp), the weight
/// w = D_c g of the transverse restore (the loads add w times the undamaged
/// transverse loads of theta - theta_c), and its energy
/// D_c K0 <-u>^2 / 2 + w U_c.  A pair broken at onset (D_c = 1) gets no
/// transverse restore: a frictionless contact.  A beam that breaks while closed
/// keeps D_c < 1, and so its restore, until it reopens.
template <class T>
DBM_INLINE closure_terms<T> closure_onset_step(const T& D_c, const T& K0, const T& elongation,
                                               const T& U_c, const T& inv_dc) {
  const bool compressed = elongation < T(0);
  const T pushed = D_c * K0 * elongation;
  const T g_raw = -elongation * inv_dc;
  const bool ramp = compressed & (g_raw < T(1));
  const T g = select(compressed, select(ramp, g_raw, T(1)), T(0));
  const T D_t = select(D_c < T(1), D_c, T(0));
  closure_terms<T> c;
  c.transverse_factor = D_t * g;
  c.normal_force = select(compressed, pushed, T(0)) - select(ramp, T(D_t * U_c * inv_dc), T(0));
  c.energy = select(compressed, T(T(0.5) * pushed * elongation), T(0)) + c.transverse_factor * U_c;
  return c;
}

}  // namespace detail

/// The printed closure (effect::printed_closure) of a beam of rest length L0
/// and current chord L (eq 13-14; the stage detail::closure_step).  The
/// default closure keeps its onset state in the beam (damaging_beam::onset)
/// and is the stage detail::closure_onset_step.
///
/// The transverse restore engages over a closing depth delta_c: its factor is
/// D g with g = min((L0 - L) / delta_c, 1) for L < L0 (0 otherwise), and while
/// 0 < L0 - L < delta_c the closing costs the energy D g U_t, U_t the beam's
/// undamaged transverse (bending + torsion) energy, whose derivative is the
/// axial push -D U_t / delta_c added to normal_force.  Why: the printed switch
/// (restore D as soon as L < L0, delta_c = 0 here) makes the loads jump when L
/// crosses L0 at fixed rotations; the work over a closed path in (L, rotation)
/// is then not zero, and a vibrating lattice picks up energy cycle after cycle
/// (docs/model.md section 7).  With the ramp and its axial term the closure
/// derives from the energy D (K_closure0 (L - L0)^2 / 2 + g U_t) at fixed D.
/// With effect::printed_closure the kernels use delta_c = closure_depth_factor
/// delta_e,I with effect::smooth_closure (delta_e,I = eps_e,I L0, the
/// elongation scale of the beam's elastic limit), else 0.  On the printed law
/// the push -D U_t / delta_c, U_t from the rest state, wedges the fragments of
/// a crack apart (docs/model.md section 7).
template <class T>
closure_response<T> closure(const damage_state<T>& d, const T& E0, const T& A_voronoi,
                            const T& L0, const T& L, const T& delta_c = T(0),
                            const T& transverse_energy = T(0)) {
  const T K0 = closure_stiffness(T(1), E0, A_voronoi, L0);
  const T D = d.damage();
  const detail::closure_terms<T> c =
      delta_c > T(0)
          ? detail::closure_step<true>(D, d.broken, K0, T(L - L0), transverse_energy, T(T(1) / delta_c))
          : detail::closure_step<false>(D, d.broken, K0, T(L - L0), transverse_energy, T(0));
  return closure_response<T>{c.normal_force, c.transverse_factor};
}

}  // namespace dbm
