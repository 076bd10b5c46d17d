// libFuzzer target: pseudo modes (eq 8-10) and the mixed-mode projection
// (eq 11-12) for a drawn beam, in float and double.  docs/robustness.md,
// "Fuzzing", lists what is mapped and checked.
#include "fuzz_input.hpp"

#include <dbm/mixed_mode.hpp>
#include <dbm/pseudo_modes.hpp>

namespace {

using dbm_fuzz::between;
using dbm_fuzz::finite;

/// Reference of eq 11 (with delta~ the norm, docs/model.md section 5) in long double, whose
/// range holds the squares of any T: the printed formulas, no normalisation.
struct reference {
  long double opening, stiffness, elastic_limit, fracture_energy;
};

template <class T>
reference eq11(long double a, long double b, const dbm::pseudo_mode_constants<T>& c, T K_II) {
  const long double KI = c.K_I, KII = K_II, dI = c.delta_e_I, dII = c.delta_e_II;
  const long double n2 = a * a + b * b;
  const long double w = dII * dII * a * a + dI * dI * b * b;
  reference r;
  r.opening = std::sqrt(n2);
  r.stiffness = std::sqrt((KI * KI * a * a + KII * KII * b * b) / n2);
  r.elastic_limit = dI * dII * std::sqrt(n2 / w);
  r.fracture_energy =
      (dII * dII * a * a * (long double)c.G_f_I + dI * dI * b * b * (long double)c.G_f_II) / w;
  return r;
}

/// |x - ref| <= rel |ref| + abs.
bool close(long double x, long double ref, double rel, long double abs = 0) {
  return std::fabs(x - ref) <= rel * std::fabs(ref) + abs;
}

template <class T>
void check_mixed(const dbm::pseudo_mode_constants<T>& c, T K_II, T a, T b) {
  constexpr double eps = dbm_fuzz::eps<T>();
  dbm_fuzz::note("a", a);
  dbm_fuzz::note("b", b);
  dbm_fuzz::note("K_II", K_II);
  const dbm::mixed_mode_state<T> m =
      dbm::mixed_mode(a, b, c.K_I, K_II, c.delta_e_I, c.delta_e_II, c.G_f_I, c.G_f_II);
  DBM_FUZZ_REQUIRE(finite(m.opening) && finite(m.stiffness) && finite(m.elastic_limit) &&
                       finite(m.fracture_energy) && finite(m.fracture_energy_I) &&
                       finite(m.fracture_energy_II),
                   {"opening", m.opening}, {"stiffness", m.stiffness},
                   {"elastic_limit", m.elastic_limit}, {"fracture_energy", m.fracture_energy},
                   {"fracture_energy_I", m.fracture_energy_I},
                   {"fracture_energy_II", m.fracture_energy_II});

  // Bounds: each homogeneous quantity lies between its two pure-mode values.
  DBM_FUZZ_REQUIRE(between(m.stiffness, c.K_I, K_II, 8 * eps), {"stiffness", m.stiffness},
                   {"K_I", c.K_I}, {"K_II", K_II});
  DBM_FUZZ_REQUIRE(between(m.elastic_limit, c.delta_e_I, c.delta_e_II, 8 * eps),
                   {"elastic_limit", m.elastic_limit}, {"delta_e_I", c.delta_e_I},
                   {"delta_e_II", c.delta_e_II});
  DBM_FUZZ_REQUIRE(between(m.fracture_energy, c.G_f_I, c.G_f_II, 8 * eps),
                   {"fracture_energy", m.fracture_energy}, {"G_f_I*", c.G_f_I},
                   {"G_f_II*", c.G_f_II});
  DBM_FUZZ_REQUIRE(m.fracture_energy_I >= T(0) && m.fracture_energy_II >= T(0),
                   {"fracture_energy_I", m.fracture_energy_I},
                   {"fracture_energy_II", m.fracture_energy_II});
  DBM_FUZZ_REQUIRE(m.fracture_energy == m.fracture_energy_I + m.fracture_energy_II,
                   {"fracture_energy", m.fracture_energy},
                   {"I + II", m.fracture_energy_I + m.fracture_energy_II});
  DBM_FUZZ_REQUIRE(m.opening >= std::max(a, b) && m.opening >= T(0), {"opening", m.opening},
                   {"a", a}, {"b", b});

  // The law has no snap-back at any mixity of an accepted beam (docs/model.md section 6).
  const T lambda = dbm::softening_length(m);
  const T u = dbm::ultimate_opening(m);
  DBM_FUZZ_REQUIRE(finite(lambda) && lambda > T(0), {"softening_length", lambda},
                   {"stiffness", m.stiffness}, {"elastic_limit", m.elastic_limit},
                   {"fracture_energy", m.fracture_energy});
  DBM_FUZZ_REQUIRE(finite(u) && u > m.elastic_limit, {"ultimate_opening", u},
                   {"elastic_limit", m.elastic_limit});

  if (b == T(0)) {
    // beta = 0 (and a = b = 0): exactly the pure mode I* law.
    DBM_FUZZ_REQUIRE(m.stiffness == c.K_I && m.elastic_limit == c.delta_e_I &&
                         m.fracture_energy == c.G_f_I && m.fracture_energy_II == T(0) &&
                         m.opening == a,
                     {"stiffness", m.stiffness}, {"elastic_limit", m.elastic_limit},
                     {"fracture_energy", m.fracture_energy}, {"opening", m.opening});
    return;
  }
  if (a == T(0)) {
    // beta = infinity: exactly the pure mode II* law.
    DBM_FUZZ_REQUIRE(m.stiffness == K_II && m.elastic_limit == c.delta_e_II &&
                         m.fracture_energy == c.G_f_II && m.fracture_energy_I == T(0) &&
                         m.opening == b,
                     {"stiffness", m.stiffness}, {"elastic_limit", m.elastic_limit},
                     {"fracture_energy", m.fracture_energy}, {"opening", m.opening});
    return;
  }

  // Both modes open: against the formulas of eq 11 in long double.  Relative
  // accuracy is lost only where T's own inputs are subnormal (abs term).
  const reference r = eq11<T>(a, b, c, K_II);
  const long double sub = std::numeric_limits<T>::denorm_min();
  DBM_FUZZ_REQUIRE(close(m.opening, r.opening, 4 * eps, sub), {"opening", m.opening},
                   {"reference", r.opening});
  DBM_FUZZ_REQUIRE(close(m.stiffness, r.stiffness, 16 * eps), {"stiffness", m.stiffness},
                   {"reference", r.stiffness});
  DBM_FUZZ_REQUIRE(close(m.elastic_limit, r.elastic_limit, 16 * eps),
                   {"elastic_limit", m.elastic_limit}, {"reference", r.elastic_limit});
  DBM_FUZZ_REQUIRE(close(m.fracture_energy, r.fracture_energy, 16 * eps),
                   {"fracture_energy", m.fracture_energy}, {"reference", r.fracture_energy});

  // Homogeneous of degree 0: scaling (a, b) by 2 or 1/2 (exact in binary) gives
  // bit for bit the same law, and exactly twice or half the opening, as long
  // as nothing leaves T's normal range.
  const T lo = std::min(a, b), hi = std::max(a, b);
  const T normal = std::numeric_limits<T>::min();
  const T top = std::numeric_limits<T>::max();
  for (const T s : {T(2), T(0.5)}) {
    if (!(lo >= T(4) * normal && hi <= top / T(4))) break;
    const auto m2 =
        dbm::mixed_mode(T(s * a), T(s * b), c.K_I, K_II, c.delta_e_I, c.delta_e_II, c.G_f_I, c.G_f_II);
    DBM_FUZZ_REQUIRE(m2.stiffness == m.stiffness && m2.elastic_limit == m.elastic_limit &&
                         m2.fracture_energy_I == m.fracture_energy_I &&
                         m2.fracture_energy_II == m.fracture_energy_II &&
                         m2.opening == s * m.opening,
                     {"scale", s}, {"stiffness", m2.stiffness}, {"was", m.stiffness},
                     {"elastic_limit", m2.elastic_limit}, {"was", m.elastic_limit},
                     {"opening", m2.opening}, {"was", m.opening});
  }

  // Initiation (eq 2): the elastic limit lies on the ellipse
  // (a_e / de_I)^2 + (b_e / de_II)^2 = 1 along the direction of (a, b).
  const long double s = (long double)m.elastic_limit / (long double)r.opening;
  const long double ea = a * s / (long double)c.delta_e_I, eb = b * s / (long double)c.delta_e_II;
  DBM_FUZZ_REQUIRE(close(ea * ea + eb * eb, 1.0L, 32 * eps), {"criterion", ea * ea + eb * eb});
}

template <class T>
void run(dbm_fuzz::input& in) {
  dbm_fuzz::admissible_beam<T> beam;
  if (!dbm_fuzz::draw_constants(in, beam)) return;
  const dbm_fuzz::material<T>& mat = beam.mat;
  const dbm::pseudo_mode_constants<T>& c = beam.constants;
  DBM_FUZZ_REQUIRE(finite(c.K_I) && c.K_I > T(0) && finite(c.K_shear) && c.K_shear > T(0) &&
                       finite(c.K_bending) && c.K_bending > T(0) && finite(c.K_torsion) &&
                       c.K_torsion > T(0) && finite(c.delta_e_I) && c.delta_e_I > T(0) &&
                       finite(c.delta_e_II) && c.delta_e_II > T(0) && finite(c.G_f_I) &&
                       c.G_f_I > T(0) && finite(c.G_f_II) && c.G_f_II > T(0),
                   {"K_I", c.K_I}, {"K_shear", c.K_shear}, {"K_bending", c.K_bending},
                   {"K_torsion", c.K_torsion}, {"delta_e_I", c.delta_e_I},
                   {"delta_e_II", c.delta_e_II}, {"G_f_I*", c.G_f_I}, {"G_f_II*", c.G_f_II});

  // Pseudo modes (eq 8-10) from drawn kinematics and undamaged forces.
  const double de = double(c.delta_e_I);
  const T elongation = in.flag() ? T(-dbm_fuzz::opening<T>(in, de)) : dbm_fuzz::opening<T>(in, de);
  const T delta_sb = dbm_fuzz::opening<T>(in, de);
  const T theta_t = T((in.flag() ? -1 : 1) *
                      std::min(3.14159265358979323846, double(dbm_fuzz::opening<T>(in, de / double(c.radius)))));
  const double force_scale = double(mat.E0) * double(mat.radius) * double(mat.radius);
  const auto force = [&]() -> T {
    const unsigned k = in.choice(5);
    const double v = in.log_uniform(1e-12, 1e6) * force_scale;
    return k == 0 ? T(0) : k == 1 ? T(dbm_fuzz::tiny<T>()) : T(v);
  };
  const T shear_force = force();
  const T bending_force = force();
  dbm_fuzz::note("elongation", elongation);
  dbm_fuzz::note("delta_sb", delta_sb);
  dbm_fuzz::note("theta_t", theta_t);
  dbm_fuzz::note("shear_force", shear_force);
  dbm_fuzz::note("bending_force", bending_force);
  const dbm::pseudo_mode_openings<T> o =
      dbm::pseudo_modes(c, elongation, delta_sb, theta_t, shear_force, bending_force);
  const T K_lo = std::min({c.K_shear, c.K_bending, c.K_torsion});
  const T K_hi = std::max({c.K_shear, c.K_bending, c.K_torsion});
  DBM_FUZZ_REQUIRE(finite(o.K_II) && o.K_II > T(0) && between(o.K_II, K_lo, K_hi, 8 * dbm_fuzz::eps<T>()),
                   {"K_II", o.K_II}, {"min of K_shear, K_bending, K_torsion", K_lo},
                   {"max", K_hi});
  DBM_FUZZ_REQUIRE(o.opening_I == std::max(elongation, T(0)) && o.delta_sb == delta_sb &&
                       o.delta_t == c.radius * std::abs(theta_t) &&
                       o.opening_II == o.delta_sb + o.delta_t && finite(o.opening_II),
                   {"opening_I", o.opening_I}, {"delta_t", o.delta_t},
                   {"opening_II", o.opening_II});
  if (o.opening_II == T(0))
    DBM_FUZZ_REQUIRE(o.K_II == c.K_bending, {"K_II at b = 0", o.K_II}, {"K_bending", c.K_bending});

  // The beam's own openings, then drawn ones with the same K_II.
  check_mixed(c, o.K_II, o.opening_I, o.opening_II);
  T a = dbm_fuzz::opening<T>(in, de);
  T b = dbm_fuzz::opening<T>(in, double(c.delta_e_II));
  switch (in.choice(8)) {
    case 0: b = a; break;
    case 1: b = T(0); break;  // beta = 0
    case 2: a = T(0); break;  // beta = infinity
    case 3: b = T(1e-8) * a; break;
    case 4: a = T(1e-8) * b; break;
    default: break;
  }
  check_mixed(c, o.K_II, a, b);
  // And each pure stiffness as K_II (the ends of the convex combination).
  const T K_pure[] = {c.K_shear, c.K_bending, c.K_torsion};
  check_mixed(c, K_pure[in.choice(3)], a, b);
}

}  // namespace

DBM_FUZZ_ENTRY_FLOAT_DOUBLE(run)
