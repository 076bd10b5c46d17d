// libFuzzer target: the exponential damage law (eq 1-4) of a drawn beam along a
// drawn history of openings, mixities and K_II, from a drawn damage state, in
// float and double.  docs/robustness.md, "Fuzzing", lists what is mapped and
// checked.
#include "fuzz_input.hpp"

#include <dbm/damage_law.hpp>
#include <dbm/mixed_mode.hpp>
#include <dbm/pseudo_modes.hpp>

namespace {

using dbm_fuzz::finite;

template <class T>
void run(dbm_fuzz::input& in) {
  constexpr double eps = dbm_fuzz::eps<T>();
  dbm_fuzz::admissible_beam<T> beam;
  if (!dbm_fuzz::draw_constants(in, beam)) return;
  const dbm::pseudo_mode_constants<T>& c = beam.constants;

  dbm::damage_state<T> state = dbm_fuzz::draw_damage_state<T>(in);
  const int steps = 1 + int(in.choice(64));
  const double pi_2 = 1.57079632679489661923;
  for (int step = 0; step < steps; ++step) {
    dbm_fuzz::note("step", step);
    // Opening and mixity: pure I*, pure II*, zero, 1e-8 from either pure mode,
    // or any direction.
    const double d = double(dbm_fuzz::opening<T>(in, double(c.delta_e_I)));
    const unsigned mix = in.choice(8);
    const double theta = in.uniform(0, pi_2);
    T a, b;
    switch (mix) {
      case 0: a = T(d), b = T(0); break;
      case 1: a = T(0), b = T(d); break;
      case 2: a = b = T(0); break;
      case 3: a = T(d), b = T(1e-8 * d); break;
      case 4: a = T(1e-8 * d), b = T(d); break;
      default: a = T(d * std::cos(theta)), b = T(d * std::sin(theta)); break;
    }
    // K_II: one of the three stiffnesses, or a convex combination (eq 10).
    T K_II;
    {
      const unsigned k = in.choice(5);
      const double w1 = dbm_fuzz::fraction(in), w2 = dbm_fuzz::fraction(in),
                   w3 = dbm_fuzz::fraction(in);
      const T pure[] = {c.K_shear, c.K_bending, c.K_torsion};
      if (k < 3) K_II = pure[k];
      else if (!(w1 + w2 + w3 > 0)) K_II = c.K_bending;
      else
        K_II = T((w1 * double(c.K_shear) + w2 * double(c.K_bending) + w3 * double(c.K_torsion)) /
                 (w1 + w2 + w3));
      const T K_hi = std::max({c.K_shear, c.K_bending, c.K_torsion});
      K_II = std::min(K_II, K_hi);  // the combination rounded in double, then to T
    }
    dbm_fuzz::note("a", a);
    dbm_fuzz::note("b", b);
    dbm_fuzz::note("K_II", K_II);
    dbm_fuzz::note("1 - D before", state.one_minus_D);

    const dbm::mixed_mode_state<T> m =
        dbm::mixed_mode(a, b, c.K_I, K_II, c.delta_e_I, c.delta_e_II, c.G_f_I, c.G_f_II);
    DBM_FUZZ_REQUIRE(finite(m.opening) && finite(m.stiffness) && finite(m.elastic_limit) &&
                         finite(m.fracture_energy),
                     {"opening", m.opening}, {"stiffness", m.stiffness},
                     {"elastic_limit", m.elastic_limit}, {"fracture_energy", m.fracture_energy});
    const T lambda = dbm::softening_length(m);
    DBM_FUZZ_REQUIRE(finite(lambda) && lambda > T(0), {"softening_length", lambda},
                     {"stiffness", m.stiffness}, {"elastic_limit", m.elastic_limit},
                     {"fracture_energy", m.fracture_energy});
    const T du = dbm::ultimate_opening(m);
    DBM_FUZZ_REQUIRE(finite(du) && du > m.elastic_limit, {"ultimate_opening", du},
                     {"elastic_limit", m.elastic_limit});
    const T f = dbm::undamaged_fraction(m);
    DBM_FUZZ_REQUIRE(finite(f) && f >= T(0) && f <= T(1), {"undamaged_fraction", f});
    if (m.opening <= m.elastic_limit)
      DBM_FUZZ_REQUIRE(f == T(1), {"undamaged_fraction below the limit", f},
                       {"opening", m.opening}, {"elastic_limit", m.elastic_limit});

    const dbm::damage_state<T> next = dbm::update_damage(state, m);
    const T omd = next.one_minus_D;
    // 1 - D in [0, 1], finite; D never decreases; broken stays broken, at D = 1.
    DBM_FUZZ_REQUIRE(finite(omd) && omd >= T(0) && omd <= T(1), {"1 - D", omd});
    DBM_FUZZ_REQUIRE(omd <= state.one_minus_D, {"1 - D", omd}, {"before", state.one_minus_D});
    DBM_FUZZ_REQUIRE(!state.broken || next.broken, {"broken before", state.broken},
                     {"broken", next.broken});
    DBM_FUZZ_REQUIRE(!next.broken || omd == T(0), {"1 - D of a broken beam", omd});
    // An unbroken beam still carries load: eq 4 cuts it at 1% of the peak stress.
    DBM_FUZZ_REQUIRE(next.broken || omd > T(0), {"1 - D of an unbroken beam", omd});
    // Initiation (eq 2) and unloading: nothing changes at or below the elastic limit.
    if (m.opening <= m.elastic_limit)
      DBM_FUZZ_REQUIRE(omd == state.one_minus_D && next.broken == state.broken,
                       {"1 - D", omd}, {"before", state.one_minus_D},
                       {"opening", m.opening}, {"elastic_limit", m.elastic_limit});
    // Irreversibility: D_n = max(D_{n-1}, D(delta~_n)) while unbroken (eq 3).
    if (!next.broken)
      DBM_FUZZ_REQUIRE(omd == std::min(state.one_minus_D, f), {"1 - D", omd},
                       {"before", state.one_minus_D}, {"undamaged_fraction", f});
    // Cut-off (eq 4), away from the rounding of delta~_u.
    if (m.opening > du * T(1 + 16 * eps))
      DBM_FUZZ_REQUIRE(next.broken, {"opening", m.opening}, {"ultimate_opening", du});
    if (m.opening < du * T(1 - 16 * eps) && !state.broken)
      DBM_FUZZ_REQUIRE(!next.broken, {"opening", m.opening}, {"ultimate_opening", du});
    state = next;
    if (in.exhausted()) break;
  }
}

}  // namespace

DBM_FUZZ_ENTRY_FLOAT_DOUBLE(run)
