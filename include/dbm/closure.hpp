// dbm — closure of damaged and broken beams: the unilateral effect (paper eq 13-14;
// docs/model.md section 7).
//
// While the pair is compressed (L < L0) the micro-cracks of the beam's
// Voronoi face close: a normal force of stiffness
//     K_closure = D E0 A_voronoi / L0        (eq 14, a force stiffness, N/m)
// pushes the elements apart, transmitted over the whole Voronoi face A_voronoi
// rather than the beam section.  While the beam still exists the closure also
// gives back D times its undamaged transverse response (eq 13), so the
// compressed beam carries its undamaged bending and torsion moments (engaged
// over a closing depth, see closure() below).  The paper
// names the moments; the shear forces that go with the bending moments are
// restored by the same factor, since without them the moments on the two
// elements would not balance.  A broken beam (D = 1) stays a frictionless
// contact pair: normal force only.  Friction is not part of the model.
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

/// The closing depth of effect::smooth_closure, in units of the beam's
/// delta_e,I (closure()); the default model keeps the paper's switch.
/// Why 10: the restore's axial reaction D U_t / delta_c couples the beam's
/// rotations to its length with a stiffness ~ D M / delta_c that grows with the
/// moment; with delta_c = delta_e,I it outgrew the time step's bound once
/// fragments rotated (the single-notch plate of paper 4, docs/model.md
/// section 7); 5 was marginal, 10 and 20 ran clean.  For the paper's eps_e,I
/// this is 1e-3 to 2e-3 in strain: a closed crack takes back its moments over
/// a shortening of that order, well below the compressive peak strain.
inline constexpr double closure_depth_factor = 10;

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

}  // namespace detail

/// Closure of a beam of rest length L0 and current chord L (eq 13-14; the
/// stage detail::closure_step).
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
/// The kernels use delta_c = closure_depth_factor delta_e,I with
/// effect::smooth_closure (delta_e,I = eps_e,I L0, the elongation scale of the
/// beam's elastic limit), else 0.  Not the default: the push -D U_t / delta_c
/// wedges the fragments of a crack apart (docs/model.md section 7).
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
