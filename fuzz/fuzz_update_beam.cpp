// libFuzzer target: the per-beam update (paper 2.5, beam_update.hpp) of a drawn
// beam between two drawn element states, along a drawn history of element
// motions, for several compile-time models, in float and double.
// Built twice: fuzz_update_beam calls update_beam; fuzz_update_beams
// (DBM_FUZZ_BATCHED) calls update_beams on the beam and drawn copies of it
// (the path every example runs) and requires the bits of update_beam on a
// copy: loads, 1 - D, broken, dissipated energies.
// docs/robustness.md, "Fuzzing", lists what is mapped and checked.
#include "fuzz_input.hpp"

#include <dbm/beam_arrays.hpp>
#include <dbm/beam_update.hpp>

#include <cstring>
#include <vector>

namespace {

using dbm_fuzz::finite;
using dbm_fuzz::vec3;

template <class T>
using quat = Eigen::Quaternion<T>;

template <class T>
void note_vec(const char* x, const char* y, const char* z, const vec3<T>& v) {
  dbm_fuzz::note(x, v.x());
  dbm_fuzz::note(y, v.y());
  dbm_fuzz::note(z, v.z());
}

template <class T>
bool finite_loads(const dbm::beam_end_loads<T>& l) {
  return finite(l.force_1) && finite(l.force_2) && finite(l.moment_1) && finite(l.moment_2);
}

template <class T>
bool same_loads(const dbm::beam_end_loads<T>& p, const dbm::beam_end_loads<T>& q) {
  return p.force_1 == q.force_1 && p.force_2 == q.force_2 && p.moment_1 == q.moment_1 &&
         p.moment_2 == q.moment_2;
}

/// The initial (rest) pair and what the history moves.
template <class T>
struct pair {
  dbm::element_state<T> e1, e2;
  vec3<T> axis;  // unit, from element 1 to element 2 at rest
  T L0;          // as the bond measured it
};

/// One step's element states: element 2 at L = s L0 (s in [1e-3, 10]) along a
/// rotated chord, both elements turned by drawn rotations; element 1 moved or
/// not; or a rigid motion of the rest pair.
template <class T>
void draw_states(dbm_fuzz::input& in, const pair<T>& rest, T eps_e, dbm::element_state<T>& e1,
                 dbm::element_state<T>& e2) {
  const unsigned motion = in.choice(4);
  double s;
  {
    const unsigned c = in.choice(8);
    const double strain = double(eps_e) * in.log_uniform(1e-3, 1e3);
    const double any = in.log_uniform(1e-3, 10.0);
    switch (c) {
      case 0: s = 1.0; break;
      case 1: s = 1.0 + 1e-8; break;
      case 2: s = 1.0 + strain; break;  // around the elastic limit in tension
      case 3: s = 1.0 - strain; break;  // and in compression
      case 4: s = 1e-3; break;
      case 5: s = 10.0; break;
      default: s = any; break;
    }
    s = std::clamp(s, 1e-3, 10.0);
  }
  const quat<T> R_chord = dbm_fuzz::rotation<T>(in);
  const quat<T> R1 = dbm_fuzz::rotation<T>(in);
  const quat<T> R2 = dbm_fuzz::rotation<T>(in);
  const vec3<T> shift = T(double(rest.L0) * in.log_uniform(1e-3, 1e2)) * dbm_fuzz::direction<T>(in);
  dbm_fuzz::note("motion", motion);
  dbm_fuzz::note("L / L0", s);
  if (motion == 3) {
    // Rigid motion of the rest pair: rotation R_chord about element 1, then a shift.
    e1.position = rest.e1.position + shift;
    e1.orientation = dbm_fuzz::normalised<T>(R_chord * rest.e1.orientation);
    e2.position = e1.position + R_chord * (rest.e2.position - rest.e1.position);
    e2.orientation = dbm_fuzz::normalised<T>(R_chord * rest.e2.orientation);
  } else {
    e1.position = motion == 0 ? rest.e1.position : vec3<T>(rest.e1.position + shift);
    e1.orientation = motion == 0 ? rest.e1.orientation
                                 : dbm_fuzz::normalised<T>(R1 * rest.e1.orientation);
    e2.position = e1.position + T(double(rest.L0) * s) * (R_chord * rest.axis);
    e2.orientation = dbm_fuzz::normalised<T>(R2 * rest.e2.orientation);
  }
  note_vec("x1", "y1", "z1", e1.position);
  note_vec("x2", "y2", "z2", e2.position);
  dbm_fuzz::note("q1.w", e1.orientation.w());
  note_vec("q1.x", "q1.y", "q1.z", vec3<T>(e1.orientation.vec()));
  dbm_fuzz::note("q2.w", e2.orientation.w());
  note_vec("q2.x", "q2.y", "q2.z", vec3<T>(e2.orientation.vec()));
}

/// Loads balance: forces sum to zero and moments about element 1 too, to
/// rounding relative to the largest load (moments, and forces times the chord).
template <class T>
void check_balance(const dbm::beam_end_loads<T>& l, const dbm::element_state<T>& e1,
                   const dbm::element_state<T>& e2) {
  constexpr double eps = dbm_fuzz::eps<T>();
  const vec3<T> d = e2.position - e1.position;
  const T f = std::max(l.force_1.norm(), l.force_2.norm());
  const T sum_f = (l.force_1 + l.force_2).norm();
  DBM_FUZZ_REQUIRE(sum_f <= T(8 * eps) * f, {"|force_1 + force_2|", sum_f}, {"|force|", f});
  const T scale = l.moment_1.norm() + l.moment_2.norm() + d.norm() * f;
  const T sum_m = (l.moment_1 + l.moment_2 + d.cross(l.force_2)).norm();
  DBM_FUZZ_REQUIRE(sum_m <= T(16 * eps) * scale, {"|moments about element 1|", sum_m},
                   {"|moment_1| + |moment_2| + L |force|", scale});
}

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// The update under test: update_beam, or (DBM_FUZZ_BATCHED) update_beams over
/// 1 to 20 copies of the beam (drawn), checked bit for bit against update_beam.
template <class Model, class T>
dbm::beam_update_result<T> update(dbm::damaging_beam<T>& beam, const dbm::element_state<T>& e1,
                                  const dbm::element_state<T>& e2, dbm_fuzz::input& in) {
#ifdef DBM_FUZZ_BATCHED
  const unsigned copies = 1 + in.choice(20);  // drawn only here: fuzz_update_beam's inputs keep their meaning
  dbm::damaging_beam<T> reference = beam;
  const dbm::beam_update_result<T> r = dbm::update_beam<Model>(reference, e1, e2);
  dbm::beam_arrays<T> arr;
  std::vector<T> pos(6), quat(8);
  for (int c = 0; c < 3; ++c) pos[c] = e1.position[c], pos[3 + c] = e2.position[c];
  for (int c = 0; c < 4; ++c) quat[c] = e1.orientation.coeffs()[c], quat[4 + c] = e2.orientation.coeffs()[c];
  for (unsigned k = 0; k < copies; ++k) {
    arr.push_back(beam);
    arr.i.back() = 0, arr.j.back() = 1;
  }
  dbm::beam_load_arrays<T> out;
  out.resize(arr.size());
  dbm::update_beams<Model>(arr, 0, arr.size(), pos.data(), quat.data(), out);
  for (unsigned k = 0; k < copies; ++k) {
    const T got[] = {out.fx[k], out.fy[k], out.fz[k], out.m1x[k], out.m1y[k], out.m1z[k], out.m2x[k],
                     out.m2y[k], out.m2z[k], arr.one_minus_D[k], arr.broken[k], arr.dissipated_I[k],
                     arr.dissipated_II[k]};
    const T want[] = {r.loads.force_1.x(), r.loads.force_1.y(), r.loads.force_1.z(), r.loads.moment_1.x(),
                      r.loads.moment_1.y(), r.loads.moment_1.z(), r.loads.moment_2.x(),
                      r.loads.moment_2.y(), r.loads.moment_2.z(), reference.damage.one_minus_D,
                      reference.damage.broken ? T(1) : T(0), reference.dissipated_I,
                      reference.dissipated_II};
    for (int c = 0; c < 13; ++c)
      DBM_FUZZ_REQUIRE(same_bits(got[c], want[c]), {"component", c}, {"update_beams", got[c]},
                       {"update_beam", want[c]}, {"copy", k});
  }
  arr.get_state(0, beam);
  return r;
#else
  (void)in;
  return dbm::update_beam<Model>(beam, e1, e2);
#endif
}

template <class T, class Model>
void history(dbm_fuzz::input& in, const pair<T>& rest, dbm::damaging_beam<T>& beam) {
  const int steps = 1 + int(in.choice(16));
  const dbm::damage_state<T> initial = beam.damage;
  dbm::element_state<T> e1 = rest.e1, e2 = rest.e2;
  for (int step = 0; step < steps; ++step) {
    dbm_fuzz::note("step", step);
    draw_states(in, rest, beam.modes.delta_e_I / rest.L0, e1, e2);
    const bool repeat = in.flag();
    const dbm::damage_state<T> before = beam.damage;
    const T W_I = beam.dissipated_I, W_II = beam.dissipated_II, W_f = beam.dissipated_friction;
    dbm_fuzz::note("1 - D before", before.one_minus_D);
    dbm_fuzz::note("broken before", before.broken);

    const dbm::beam_update_result<T> r = update<Model>(beam, e1, e2, in);
    const dbm::beam_end_loads<T>& l = r.loads;
    DBM_FUZZ_REQUIRE(finite_loads(l), {"force_1.x", l.force_1.x()}, {"moment_1.x", l.moment_1.x()},
                     {"force_2.x", l.force_2.x()}, {"moment_2.x", l.moment_2.x()});
    check_balance(l, e1, e2);

    // D in [0, 1], never decreasing; broken stays broken.
    const T omd = beam.damage.one_minus_D;
    DBM_FUZZ_REQUIRE(finite(omd) && omd >= T(0) && omd <= T(1), {"1 - D", omd});
    DBM_FUZZ_REQUIRE(omd <= before.one_minus_D, {"1 - D", omd}, {"before", before.one_minus_D});
    DBM_FUZZ_REQUIRE(!before.broken || beam.damage.broken, {"broken", beam.damage.broken});
    DBM_FUZZ_REQUIRE(!beam.damage.broken || omd == T(0), {"1 - D of a broken beam", omd});
    if constexpr (!Model::damage)
      DBM_FUZZ_REQUIRE(omd == initial.one_minus_D && beam.damage.broken == initial.broken,
                       {"1 - D without the damage effect", omd});

    // Dissipated energies finite, >= 0 and never decreasing.
    DBM_FUZZ_REQUIRE(finite(beam.dissipated_I) && finite(beam.dissipated_II) &&
                         beam.dissipated_I >= W_I && beam.dissipated_II >= W_II &&
                         beam.dissipated_I >= T(0) && beam.dissipated_II >= T(0),
                     {"dissipated_I", beam.dissipated_I}, {"before", W_I},
                     {"dissipated_II", beam.dissipated_II}, {"before", W_II});
    // Friction: its dissipation finite, >= 0 and never decreasing; the slip finite.
    DBM_FUZZ_REQUIRE(finite(beam.dissipated_friction) && beam.dissipated_friction >= W_f &&
                         finite(beam.slip_y) && finite(beam.slip_z),
                     {"dissipated_friction", beam.dissipated_friction}, {"before", W_f},
                     {"slip_y", beam.slip_y}, {"slip_z", beam.slip_z});
    if constexpr (!Model::friction)
      DBM_FUZZ_REQUIRE(beam.dissipated_friction == T(0), {"dissipated_friction", beam.dissipated_friction});

    // A broken beam transmits no moment, and no force unless closed (compressed);
    // with the default closure, one broken while closed (onset damage < 1)
    // keeps its restore until it reopens.  Without the damage effect the state
    // is not read: a flagged beam is elastic.
    const T L = (e2.position - e1.position).norm();
    // Closed: L < L0 to the rounding of the chord (the kernel forms it from the
    // positions in its own order, so at L = L0 it may see one ulp of closure).
    const bool closed = L < rest.L0 * T(1 + 4 * dbm_fuzz::eps<T>());
    // (Friction on a closed face acts at lever arms L0 / 2: moments too.)
    const bool restoring = Model::onset_closure && closed && (beam.onset.D < T(1) || Model::friction);
    if (Model::damage && before.broken) {
      if (!restoring)
        DBM_FUZZ_REQUIRE(l.moment_1.isZero(0) && l.moment_2.isZero(0), {"|moment_1|", l.moment_1.norm()},
                         {"onset D", beam.onset.D});
      if (!Model::closure || !closed)
        DBM_FUZZ_REQUIRE(l.force_1.isZero(0) && l.force_2.isZero(0), {"|force_1|", l.force_1.norm()},
                         {"L", L}, {"L0", rest.L0});
    }

    // What the update reports: openings and the mixed-mode law, finite, no snap-back.
    if constexpr (Model::damage) {
      if (!before.broken) {
        const auto& o = r.openings;
        DBM_FUZZ_REQUIRE(finite(o.opening_I) && o.opening_I >= T(0) && finite(o.delta_sb) &&
                             o.delta_sb >= T(0) && finite(o.delta_t) && o.delta_t >= T(0) &&
                             finite(o.opening_II) && finite(o.K_II) && o.K_II > T(0),
                         {"opening_I", o.opening_I}, {"delta_sb", o.delta_sb},
                         {"delta_t", o.delta_t}, {"K_II", o.K_II});
        if constexpr (!Model::mode_II) DBM_FUZZ_REQUIRE(o.delta_sb == T(0), {"delta_sb", o.delta_sb});
        if constexpr (!Model::torsion) DBM_FUZZ_REQUIRE(o.delta_t == T(0), {"delta_t", o.delta_t});
        const auto& m = r.mixed;
        const T lambda = dbm::softening_length(m);
        DBM_FUZZ_REQUIRE(finite(m.opening) && finite(m.stiffness) && finite(m.elastic_limit) &&
                             finite(m.fracture_energy) && finite(lambda) && lambda > T(0),
                         {"opening", m.opening}, {"stiffness", m.stiffness},
                         {"elastic_limit", m.elastic_limit}, {"softening_length", lambda});
        DBM_FUZZ_REQUIRE(finite(r.undamaged_energy.total()) && r.undamaged_energy.axial >= T(0) &&
                             r.undamaged_energy.bending >= T(0) && r.undamaged_energy.torsion >= T(0),
                         {"axial", r.undamaged_energy.axial}, {"bending", r.undamaged_energy.bending},
                         {"torsion", r.undamaged_energy.torsion});
      }
    }

    const T E = dbm::stored_energy<Model>(beam, e1, e2);
    DBM_FUZZ_REQUIRE(finite(E) && E >= T(0), {"stored_energy", E});

    // The same states again: no further damage or dissipation, the same loads
    // (bit for bit while the beam holds; to rounding across the breaking step,
    // where the broken beam's contact branch takes over).
    if (repeat) {
      const dbm::damage_state<T> d1 = beam.damage;
      const T W1_I = beam.dissipated_I, W1_II = beam.dissipated_II;
      const dbm::beam_update_result<T> r2 = update<Model>(beam, e1, e2, in);
      DBM_FUZZ_REQUIRE(beam.damage.one_minus_D == d1.one_minus_D &&
                           beam.damage.broken == d1.broken && beam.dissipated_I == W1_I &&
                           beam.dissipated_II == W1_II,
                       {"1 - D", beam.damage.one_minus_D}, {"was", d1.one_minus_D},
                       {"dissipated_I", beam.dissipated_I}, {"was", W1_I});
      if (!d1.broken || before.broken) {
        DBM_FUZZ_REQUIRE(same_loads(r2.loads, l), {"|force_1|", r2.loads.force_1.norm()},
                         {"was", l.force_1.norm()}, {"|moment_1|", r2.loads.moment_1.norm()},
                         {"was", l.moment_1.norm()});
      } else {
        constexpr double eps = dbm_fuzz::eps<T>();
        const T f = std::max(l.force_1.norm(), r2.loads.force_1.norm());
        const T df = (r2.loads.force_1 - l.force_1).norm() + (r2.loads.force_2 - l.force_2).norm();
        const T dm = (r2.loads.moment_1 - l.moment_1).norm() + (r2.loads.moment_2 - l.moment_2).norm();
        DBM_FUZZ_REQUIRE(df <= T(16 * eps) * f && dm <= T(16 * eps) * f * L,
                         {"force change", df}, {"moment change", dm}, {"|force|", f});
      }
    }
    if (in.exhausted()) break;
  }
}

template <class T>
void run(dbm_fuzz::input& in) {
  const unsigned model_choice = in.choice(8);
  dbm_fuzz::note("model", model_choice);
  const double L0 = in.log_uniform(1e-6, 1e3);
  const dbm_fuzz::material<T> mat = dbm_fuzz::draw_material<T>(in, L0);

  pair<T> rest;
  rest.axis = dbm_fuzz::direction<T>(in);
  const double offset = in.flag() ? 0.0 : L0 * in.log_uniform(1e-3, 1e3);
  rest.e1.position = T(offset) * dbm_fuzz::direction<T>(in);
  rest.e1.orientation = dbm_fuzz::rotation<T>(in);
  rest.e2.position = rest.e1.position + T(L0) * rest.axis;
  rest.e2.orientation = dbm_fuzz::rotation<T>(in);
  if (mat.poisoned == 7) rest.e2.position = rest.e1.position;  // coincident: L0 = 0
  const auto form = in.flag() ? dbm::shear_stiffness_form::printed
                              : dbm::shear_stiffness_form::euler_bernoulli;
  dbm_fuzz::note("printed K_shear", form == dbm::shear_stiffness_form::printed);
  note_vec("rest axis x", "rest axis y", "rest axis z", rest.axis);
  dbm_fuzz::note("rest offset", offset);
  note_vec("rest x1", "rest y1", "rest z1", rest.e1.position);
  dbm_fuzz::note("rest q1.w", rest.e1.orientation.w());
  note_vec("rest q1.x", "rest q1.y", "rest q1.z", vec3<T>(rest.e1.orientation.vec()));
  note_vec("rest x2", "rest y2", "rest z2", rest.e2.position);
  dbm_fuzz::note("rest q2.w", rest.e2.orientation.w());
  note_vec("rest q2.x", "rest q2.y", "rest q2.z", vec3<T>(rest.e2.orientation.vec()));

  dbm::damaging_beam<T> beam;
  try {
    beam = dbm::make_damaging_beam(3, 7, rest.e1, rest.e2, mat.E0, mat.nu, mat.radius,
                                   mat.A_voronoi,
                                   dbm::make_damage_parameters(mat.G_f_I, mat.eps_e_I, mat.alpha),
                                   form);
  } catch (const dbm::parameter_error&) {
    return;  // a correct rejection: inadmissible, or a law that would snap back
  }
  DBM_FUZZ_REQUIRE(mat.poisoned < 0, {"accepted inadmissible parameter", mat.poisoned});
  rest.L0 = beam.bond.props.L0;
  beam.damage = dbm_fuzz::draw_damage_state<T>(in);

  namespace fx = dbm::effect;
  switch (model_choice) {
    case 0: history<T, dbm::model<>>(in, rest, beam); break;
    case 1: history<T, dbm::model<fx::none>>(in, rest, beam); break;
    case 2: history<T, dbm::model<fx::damage>>(in, rest, beam); break;
    case 3: history<T, dbm::model<fx::damage | fx::closure>>(in, rest, beam); break;
    case 4: history<T, dbm::model<fx::all & ~fx::closure>>(in, rest, beam); break;
    case 5: history<T, dbm::model<fx::all | fx::energy_conjugate>>(in, rest, beam); break;
    case 6:
      dbm::set_friction_coefficient(beam, in.flag() ? 0.0 : in.log_uniform(1e-3, 10.0));
      dbm_fuzz::note("mu", double(beam.friction_coefficient));
      history<T, dbm::model<fx::all | fx::friction>>(in, rest, beam);
      break;
    default:
      history<T, dbm::model<fx::all, dbm::curvilinear::gauss_legendre<5>>>(in, rest, beam);
      break;
  }
}

}  // namespace

DBM_FUZZ_ENTRY_FLOAT_DOUBLE(run)
