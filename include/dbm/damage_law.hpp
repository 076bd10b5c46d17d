// dbm — exponential mixed-mode damage law (paper eq 1-4; DESIGN.md section 7).
//
//   lambda = G~_f / (K~ delta~_e) - delta~_e / 2        (> 0: no snap-back)
//   1 - D  = (delta~_e / delta~) exp(-(delta~ - delta~_e) / lambda)   for delta~ > delta~_e
//   D_n    = max(D_{n-1}, D(delta~_n))                   (irreversible)
//   broken when delta~ >= delta~_u = delta~_e + lambda ln(100)   (eq 4)
// The state keeps 1 - D, not D: the forces use it, and 1 - (1 - tiny) would
// lose it.  Energy identity (fixed mixity):
//   K~ delta~_e^2 / 2 + int_{delta~_e}^inf (1 - D) K~ delta~ d delta~ = G~_f.
// The cut-off drops the tail K~ delta~_e lambda / 100 of that integral: a beam
// breaks while it still carries 1% of the peak stress (eq 4), so the work a
// beam takes up to rupture is G~_f - K~ delta~_e lambda / 100 (about 0.99 G~_f).
#pragma once

#include <dbm/error.hpp>
#include <dbm/mixed_mode.hpp>

#include <algorithm>
#include <cmath>

namespace dbm {

/// History of one beam's damage.
template <class T>
struct damage_state {
  T one_minus_D{1};  ///< 1 - D in [0, 1], never increases
  bool broken{false};

  T damage() const { return T(1) - one_minus_D; }
};

namespace detail {
/// ln(100): the cut-off leaves 1% of the peak stress (eq 4).
template <class T>
DBM_INLINE T ln_100() {
  return T(4.60517018598809136804);
}
/// (delta~_e / max(delta~, delta~_e)) exp(-excess / lambda): 1 below the limit,
/// and delta~ = 0 needs no special case.
template <class T>
T exponential_fraction(const mixed_mode_state<T>& m, const T& lambda, const T& excess) {
  using std::exp;
  using std::max;
  return m.elastic_limit / max(m.opening, m.elastic_limit) * exp(-excess / lambda);
}
}  // namespace detail

/// lambda of eq 3: the softening length of the exponential law (opening unit).
/// Positive for beams accepted by make_pseudo_mode_constants().
template <class T>
DBM_INLINE T softening_length(const mixed_mode_state<T>& m) {
  return m.fracture_energy / (m.stiffness * m.elastic_limit) - T(0.5) * m.elastic_limit;
}

/// delta~_u of eq 4.
template <class T>
T ultimate_opening(const mixed_mode_state<T>& m) {
  return m.elastic_limit + softening_length(m) * detail::ln_100<T>();
}

/// 1 - D(delta~) of eq 3 for the current law, without history or cut-off.
template <class T>
T undamaged_fraction(const mixed_mode_state<T>& m) {
  using std::max;
  const T lambda = softening_length(m);
  DBM_ASSERT(!(lambda <= T(0)));
  return detail::exponential_fraction(m, lambda, T(max(T(m.opening - m.elastic_limit), T(0))));
}

/// One step of the law: initiation (eq 2), evolution (eq 3), irreversibility and
/// cut-off (eq 4).  A broken beam stays broken with 1 - D = 0.
template <class T>
damage_state<T> update_damage(const damage_state<T>& previous, const mixed_mode_state<T>& m) {
  using std::max;
  using std::min;
  const T lambda = softening_length(m);
  DBM_ASSERT(!(lambda <= T(0)));
  const T excess = max(T(m.opening - m.elastic_limit), T(0));
  // excess >= lambda ln(100)  <=>  delta~ >= delta~_u, without forming delta~_u.
  const bool cut = excess >= lambda * detail::ln_100<T>();
  damage_state<T> next;
  next.broken = previous.broken || cut;
  next.one_minus_D = next.broken
                         ? T(0)
                         : T(min(previous.one_minus_D, detail::exponential_fraction(m, lambda, excess)));
  return next;
}

/// The same step with a corrective factor F in [0, 1] on the damage (paper
/// section 4): D = F D_law, so 1 - D = 1 - F + F (1 - D_law).  The beam breaks
/// at the cut-off only when F = 1; with F < 1 it keeps 1 - F of its stiffness
/// for ever (F = 0: an elastic beam).  F = 1 gives update_damage() above.
template <class T>
damage_state<T> update_damage(const damage_state<T>& previous, const mixed_mode_state<T>& m,
                              const T& F) {
  using std::min;
  DBM_ASSERT(F >= T(0) && F <= T(1));
  // The plain law from an undamaged state: 1 - D_law at m, or broken (1 - D_law
  // = 0) at the cut-off.
  const damage_state<T> law = update_damage(damage_state<T>{}, m);
  damage_state<T> next;
  next.broken = previous.broken || (law.broken && F >= T(1));
  next.one_minus_D =
      next.broken ? T(0) : T(min(previous.one_minus_D, T((T(1) - F) + F * law.one_minus_D)));
  return next;
}

}  // namespace dbm
