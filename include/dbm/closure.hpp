// dbm — closure of damaged and broken beams: the unilateral effect (paper eq 13-14;
// DESIGN.md section 8).
//
// While the pair is compressed (L < L0) the micro-cracks of the beam's
// Voronoi face close: a normal force of stiffness
//     K_closure = D E0 A_voronoi / L0        (eq 14, a force stiffness, N/m)
// pushes the elements apart, transmitted over the whole Voronoi face A_voronoi
// rather than the beam section.  While the beam still exists the closure also
// gives back D times its undamaged transverse response (eq 13), so the
// compressed beam carries its undamaged bending and torsion moments.  The paper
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

/// K_closure of eq 14 (N/m) for damage D.
template <class T>
T closure_stiffness(const T& D, const T& E0, const T& A_voronoi, const T& L0) {
  return D * E0 * A_voronoi / L0;
}

/// Closure of a beam of rest length L0 and current chord L (eq 13-14).
template <class T>
closure_response<T> closure(const damage_state<T>& d, const T& E0, const T& A_voronoi,
                            const T& L0, const T& L) {
  closure_response<T> c;
  const bool compressed = L < L0;
  const T D = d.damage();
  c.normal_force = compressed ? T(closure_stiffness(D, E0, A_voronoi, L0) * (L - L0)) : T(0);
  c.transverse_factor = compressed && !d.broken ? D : T(0);
  return c;
}

}  // namespace dbm
