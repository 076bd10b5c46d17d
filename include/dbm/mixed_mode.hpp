// dbm — projection of the two pseudo modes onto the mixed mode (paper eq 11-12;
// docs/model.md section 5).
//
// With a = <delta_I*> and b = delta_II* (both >= 0), beta = b / a:
//   delta~   = sqrt(a^2 + b^2)          (the printed eq 11 misprints this, docs/model.md section 5)
//   K~       = sqrt((K_I^2 a^2 + K_II^2 b^2) / (a^2 + b^2))
//              (the energy-conjugate variant: (K_I a^2 + K_II b^2) / (a^2 + b^2))
//   delta~_e = de_I de_II sqrt((a^2 + b^2) / (de_II^2 a^2 + de_I^2 b^2))
//   G~_f     = (de_II^2 a^2 G_I + de_I^2 b^2 G_II) / (de_II^2 a^2 + de_I^2 b^2)
// K~, delta~_e and G~_f are homogeneous of degree 0 in (a, b).  They are
// evaluated in the ratio t = min(a, b) / max(a, b) in [0, 1], normalised to the
// dominant mode: no squares of dimensional quantities (no overflow or underflow
// for tiny or huge magnitudes, float included), no beta (finite at beta = 0 and
// beta = infinity), and the pure-mode values come out exactly at both ends.
// a = b = 0 takes the pure mode I* values.
#pragma once

#include <dbm/error.hpp>
#include <dbm/pseudo_modes.hpp>

#include <algorithm>
#include <cmath>

namespace dbm {

/// The mixed-mode cohesive law at one instant (eq 11).
template <class T>
struct mixed_mode_state {
  T opening;             ///< delta~, same unit as the openings
  T stiffness;           ///< K~, stress per opening
  T elastic_limit;       ///< delta~_e; damage starts at opening >= elastic_limit (eq 2)
  T fracture_energy;     ///< G~_f = fracture_energy_I + fracture_energy_II
  T fracture_energy_I;   ///< mode I* term of G~_f (eq 11, used in paper 2.6)
  T fracture_energy_II;  ///< mode II* term of G~_f
};

/// Mixed-mode projection of eq 11 for openings a = <delta_I*> >= 0 and
/// b = delta_II* >= 0, pure-mode stiffnesses K_I, K_II > 0, limits and energies
/// from the beam's pseudo_mode_constants.  EnergyWeighted (the
/// energy-conjugate variant, docs/model.md section 5): K~ is the energy mean
/// (K_I a^2 + K_II b^2) / (a^2 + b^2) instead of eq 11's quadratic mean, so
/// that K~ delta~^2 / 2 is the energy the two modes store.
template <bool EnergyWeighted = false, class T>
DBM_INLINE mixed_mode_state<T> mixed_mode(const T& a, const T& b, const T& K_I, const T& K_II,
                               const T& delta_e_I, const T& delta_e_II, const T& G_f_I,
                               const T& G_f_II) {
  using std::sqrt;
  DBM_ASSERT(!(a < T(0)) && !(b < T(0)));
  const bool mode_I_dominant = !(b > a);  // also for a = b = 0
  const T big = mode_I_dominant ? a : b;
  const T small = mode_I_dominant ? b : a;
  // Selects between computed values (safe denominators): vectorises in loops.
  const T ratio = small / (big > T(0) ? big : T(1));
  const T t = big > T(0) ? ratio : T(0);
  const T t2 = t * t;
  const T n2 = T(1) + t2;  // (a^2 + b^2) / big^2, in [1, 2]

  // Dominant mode d, other mode o: every ratio below is "other over dominant".
  const T K_d = mode_I_dominant ? K_I : K_II;
  const T K_o = mode_I_dominant ? K_II : K_I;
  const T de_d = mode_I_dominant ? delta_e_I : delta_e_II;
  const T de_o = mode_I_dominant ? delta_e_II : delta_e_I;
  const T G_d = mode_I_dominant ? G_f_I : G_f_II;
  const T G_o = mode_I_dominant ? G_f_II : G_f_I;

  const T r = de_d / de_o;  // de_d^2 / de_o^2 weighs the other mode's energy
  const T x = r * r * t2;
  const T denom = T(1) + x;

  mixed_mode_state<T> m;
  m.opening = big * sqrt(n2);
  // K~ = sqrt(K_d^2 + (K_o t)^2) / sqrt(n2), scaled by the larger term: no square
  // of a stiffness and no stiffness ratio, which overflow in float for far
  // apart K_I, K_II (the ratio times t = 0 would give NaN).
  using std::max;
  using std::min;
  if constexpr (EnergyWeighted) {
    // K_o t^2 <= K_o: no overflow; exactly K_d at t = 0, the mean at t = 1.
    m.stiffness = (K_d + K_o * t2) / n2;
  } else {
    const T K_ot = K_o * t;
    const T K_hi = max(K_d, K_ot);
    const T q_ratio = min(K_d, K_ot) / (K_hi > T(0) ? K_hi : T(1));
    const T q = K_hi > T(0) ? q_ratio : T(0);
    m.stiffness = K_hi * sqrt((T(1) + q * q) / n2);
  }
  // One division for the three quotients by denom (in [1, 1 + r^2], never
  // small): a division is long and, in a vectorised beam loop, on the chain.
  const T inv_denom = T(1) / denom;
  m.elastic_limit = de_d * sqrt(n2 * inv_denom);
  const T G_dom = G_d * inv_denom;
  const T G_oth = G_o * x * inv_denom;
  m.fracture_energy_I = mode_I_dominant ? G_dom : G_oth;
  m.fracture_energy_II = mode_I_dominant ? G_oth : G_dom;
  m.fracture_energy = G_dom + G_oth;
  return m;
}

/// Convenience overload on a beam's constants and pseudo-mode openings.
template <bool EnergyWeighted = false, class T>
DBM_INLINE mixed_mode_state<T> mixed_mode(const pseudo_mode_constants<T>& c,
                               const pseudo_mode_openings<T>& o) {
  return mixed_mode<EnergyWeighted>(o.opening_I, o.opening_II, c.K_I, o.K_II, c.delta_e_I, c.delta_e_II, c.G_f_I,
                    c.G_f_II);
}

}  // namespace dbm
