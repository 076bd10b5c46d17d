// dbm — exponential mixed-mode damage law (paper eq 1-4; docs/model.md section 6).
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
//
// The law is written once, as the damage stage of the per-beam kernel
// (detail::damage_step, branch-free: beam_kernel.hpp); update_damage() and the
// functions below are adapters over it.
#pragma once

#include <dbm/detail/branch_free_math.hpp>
#include <dbm/error.hpp>
#include <dbm/mixed_mode.hpp>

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

/// lambda = N / P (eq 3) as its two terms: P = K~ de~ > 0, N = G~f - P de~ / 2
/// (> 0 for a beam accepted by make_pseudo_mode_constants: no snap-back).
template <class T>
struct softening_terms {
  T P, N;
};
template <class T>
DBM_INLINE softening_terms<T> softening_of(const mixed_mode_state<T>& m) {
  const T P = m.stiffness * m.elastic_limit;
  return softening_terms<T>{P, m.fracture_energy - T(0.5) * P * m.elastic_limit};
}

/// The law at m without history: 1 - D_law (eq 3, 1 below the elastic limit)
/// and whether m is past the cut-off (eq 4).  The cut-off test
/// excess >= lambda ln(100) and the fraction (de~ / open) exp(-excess / lambda)
/// are written with one division, R = 1 / (open N), instead of three (a
/// division is long, on the beam loop's dependent chain): N R = 1 / open and
/// P (open R) = 1 / lambda.  Grouped so for the limits: where open N overflows,
/// R = 0 and both products are 0 (fraction 0, the beam is then far past its
/// cut-off), never inf x 0; a huge excess / lambda gives exp(-inf) = 0.
/// Below the elastic limit the fraction is exactly 1 (de~ N R may round below 1).
/// N and P are first scaled by one power of two that brings N to [2, 4): exact,
/// so lambda and every result keep their bits, but open N no longer overflows
/// for a huge G~_f (float, G_f = 4e25 at an opening of 5e15: R was 0, and
/// 1 - D = 0 for a beam far from its cut-off; fuzz/regressions/damage_law).
/// (A bool beside a T in a returned struct kept it in memory, which stopped
/// the beam loop's vectorisation: the flag is an out-parameter.)
/// Branching (the one-beam kernel, one_beam_step): at or below the elastic
/// limit (excess 0, NaN openings included) returns the 1 the final select
/// gives, without the division and the exponential (the same bits).
template <bool Branching = false, class T>
DBM_INLINE T damage_law(const mixed_mode_state<T>& m, bool& cut) {
  const softening_terms<T> raw = softening_of(m);
  const T sc = inverse_exponent_scale(T(T(0.5) * raw.N));
  const softening_terms<T> s{T(raw.P * sc), T(raw.N * sc)};
  const T excess_raw = m.opening - m.elastic_limit;
  const T excess = select(excess_raw > T(0), excess_raw, T(0));
  cut = excess * s.P >= s.N * ln_100<T>();
  if constexpr (Branching) {
    if (!(excess > T(0))) return T(1);
  }
  const T open = select(m.opening > m.elastic_limit, m.opening, m.elastic_limit);
  const T R = T(1) / (open * s.N);
  const T softened = m.elastic_limit * (s.N * R) * kernel_exp(T(-excess * (s.P * (open * R))));
  // delta~_e / delta~ <= 1 and the exponential <= 1, but their rounded product can be
  // 1 + 1 ulp just past the limit: bound it (a NaN stays a NaN: the comparison is false).
  const T bounded = select(softened > T(1), T(1), softened);
  return select(excess > T(0), bounded, T(1));
}

/// The history part of a step of the law, for the law's value at this step
/// (law = 1 - D_law, cut: past the cut-off): irreversibility and cut-off (eq
/// 4).  With Factor, a corrective factor F in [0, 1] on the damage (paper
/// section 4): D = F D_law, so 1 - D = 1 - F + F (1 - D_law); the beam breaks at
/// the cut-off only when F = 1, with F < 1 it keeps 1 - F of its stiffness for
/// ever (F = 0: an elastic beam).  A broken beam stays broken with 1 - D = 0.
template <bool Factor, class T>
DBM_INLINE void apply_law(T& one_minus_D, bool& broken, const T& law, bool cut, const T& F) {
  bool now_broken;
  T fraction;
  if constexpr (Factor) {
    const T cut_law = select(cut, T(0), law);
    now_broken = broken | (cut & (F >= T(1)));
    fraction = (T(1) - F) + F * cut_law;
  } else {
    now_broken = broken | cut;
    fraction = law;
  }
  const T kept = select(fraction < one_minus_D, fraction, one_minus_D);
  one_minus_D = select(now_broken, T(0), kept);
  broken = now_broken;
}

/// damage_step for a beam known to be at or below its elastic limit, without
/// its mixed mode: the law's 1 and no cut-off (excess 0, and lambda > 0 for
/// every beam make_pseudo_mode_constants() accepts), or a broken beam, whose
/// law apply_law discards.  one_beam_step's path for such beams (the same bits).
template <bool Factor, class T>
DBM_INLINE void idle_damage_step(T& one_minus_D, bool& broken, const T& F) {
  apply_law<Factor>(one_minus_D, broken, T(1), false, F);
}

/// The damage stage: one step of the law from (1 - D, broken): initiation
/// (eq 2), evolution (eq 3), then apply_law.  Branching (one_beam_step): a
/// broken beam skips the law, whose value apply_law discards, and the law
/// branches at its limit (the same bits).
template <bool Factor, bool Branching = false, class T>
DBM_INLINE void damage_step(T& one_minus_D, bool& broken, const mixed_mode_state<T>& m, const T& F) {
  if constexpr (Branching) {
    if (broken) {
      idle_damage_step<Factor>(one_minus_D, broken, F);
      return;
    }
  }
  bool cut;
  const T law = damage_law<Branching>(m, cut);
  apply_law<Factor>(one_minus_D, broken, law, cut, F);
}

}  // namespace detail

/// lambda of eq 3: the softening length of the exponential law (opening unit).
/// Positive for beams accepted by make_pseudo_mode_constants().
template <class T>
T softening_length(const mixed_mode_state<T>& m) {
  const detail::softening_terms<T> s = detail::softening_of(m);
  return s.N / s.P;
}

/// delta~_u of eq 4.
template <class T>
T ultimate_opening(const mixed_mode_state<T>& m) {
  return m.elastic_limit + softening_length(m) * detail::ln_100<T>();
}

/// 1 - D(delta~) of eq 3 for the current law, without history or cut-off.
template <class T>
T undamaged_fraction(const mixed_mode_state<T>& m) {
  DBM_ASSERT(!(softening_length(m) <= T(0)));
  bool cut;
  return detail::damage_law(m, cut);
}

/// One step of the law (detail::damage_step).  A broken beam stays broken
/// with 1 - D = 0.
template <class T>
damage_state<T> update_damage(const damage_state<T>& previous, const mixed_mode_state<T>& m) {
  DBM_ASSERT(!(softening_length(m) <= T(0)));
  damage_state<T> next = previous;
  detail::damage_step<false>(next.one_minus_D, next.broken, m, T(1));
  return next;
}

/// The same step with a corrective factor F in [0, 1] on the damage (paper
/// section 4, detail::damage_step): F = 1 gives update_damage() above.
template <class T>
damage_state<T> update_damage(const damage_state<T>& previous, const mixed_mode_state<T>& m,
                              const T& F) {
  DBM_ASSERT(F >= T(0) && F <= T(1));
  damage_state<T> next = previous;
  detail::damage_step<true>(next.one_minus_D, next.broken, m, F);
  return next;
}

}  // namespace dbm
