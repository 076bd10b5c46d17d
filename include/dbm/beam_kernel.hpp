// dbm — the per-beam DBM kernel, written once (paper section 2.5, fig. 4):
//
//   kinematics -> undamaged forces -> pseudo modes -> mixed mode -> damage
//   (initiation, evolution, cut-off) -> degraded forces (1 - D) -> closure
//   -> world loads
//
// as stages on plain structs of one scalar type (beam.hpp, pseudo_modes.hpp,
// mixed_mode.hpp, damage_law.hpp, closure.hpp), composed here by beam_step().
// Both entry points call it: update_beam() (beam_update.hpp) for one beam, in
// the Eigen types of a host's loop, and update_beams() (beam_arrays.hpp) over a
// structure of arrays, where the compiler vectorises it.  Same function, same
// arithmetic: the two give the same bits (tests/unit/test_beam_kernel.cpp).
//
// The stages contain no branch: every case is computed and chosen by
// detail::select, and atan2, exp, sqrt come from the scalar layer of
// detail/branch_free_math.hpp (branch-free for float and double, std:: for
// other scalars such as Eigen's AutoDiffScalar).  The one-beam composition,
// one_beam_step(), branches in two places where the selects would compute a
// case that is not taken (a small tilt's atan2, the law of an undamaged beam
// below its elastic limit), with the same bits.
//
// The effects simulated are chosen at compile time with dbm::model<Effects,
// Rule>: an effect that is off is not in the compiled kernel (if constexpr),
// and the constants it would read are never loaded, so a scene pays only for
// what it uses.
#pragma once

#include <dbm/beam.hpp>
#include <dbm/closure.hpp>
#include <dbm/curvilinear.hpp>
#include <dbm/damage_law.hpp>
#include <dbm/detail/branch_free_math.hpp>
#include <dbm/error.hpp>
#include <dbm/friction.hpp>
#include <dbm/mixed_mode.hpp>
#include <dbm/pseudo_modes.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

namespace dbm {

/// Effects of the model, combined with |.
namespace effect {
inline constexpr unsigned none = 0;
inline constexpr unsigned damage = 1u << 0;   ///< the damage law (else elastic beams)
inline constexpr unsigned mode_II = 1u << 1;  ///< curvilinear part of mode II* (shear, bending)
inline constexpr unsigned torsion = 1u << 2;  ///< torsion in mode II*
inline constexpr unsigned closure = 1u << 3;  ///< unilateral effect (eq 13-14)
inline constexpr unsigned all = damage | mode_II | torsion | closure;
// Scene effects, used by an integrator (dbm::lattice), ignored by the kernel:
inline constexpr unsigned damping = 1u << 4;  ///< local numerical damping of the element motion
inline constexpr unsigned planar = 1u << 5;   ///< 2D scene: out-of-plane motion locked
/// Per-beam corrective factor F_D in [0, 1] on the damage (paper section 4,
/// Fig. 23): D = F_D D_law.  Not part of `all` (the paper's model of section 2).
inline constexpr unsigned damage_factor = 1u << 6;
/// With printed_closure only: the printed law's transverse restore engages
/// over a closing depth (closure.hpp, closure_depth_factor) instead of the
/// switch at L = L0 (the default closure has this ramp already).
inline constexpr unsigned smooth_closure = 1u << 7;
/// For a host with a contact model of its own: a broken beam gives no load at
/// all (without it a broken, compressed pair is a frictionless contact over its
/// Voronoi face, which the host's contacts would count a second time).  A
/// damaged beam keeps its closure.  Not part of `all`.
inline constexpr unsigned host_contact = 1u << 8;
/// The closure of eq 13-14 as printed (current D, rotations from the rest
/// state, switched at L = L0), instead of the default energy-consistent one
/// (closure.hpp).  It creates energy (docs/model.md section 7): for
/// comparison with the paper only.  Not part of `all`.
inline constexpr unsigned printed_closure = 1u << 9;
/// The energy-conjugate variant of the mixed-mode law (docs/model.md sections
/// 4.1, 5): the mode II* opening and stiffness from the beam's own transverse
/// elastic energy (energy_conjugate_modes) and K~ their energy mean, so that a
/// beam dissipates the law's G~_f in every mode (the published law: about
/// 1/4 of it in torsion, tens of times it in bending).  No curvilinear excess
/// is formed (the curvilinear rule is unused).  Not part of `all`.
inline constexpr unsigned energy_conjugate = 1u << 10;
/// Coulomb friction on the closed part of the face (friction.hpp, docs/model.md
/// section 7.1): a tangential elastic-slip spring capped at mu N_c, with the
/// default closure's onset damage; its dissipation booked apart.  Needs the
/// default closure.  Not part of `all` (the paper's model has no friction).
inline constexpr unsigned friction = 1u << 11;
inline constexpr unsigned known = all | damping | planar | damage_factor | smooth_closure |
                                  host_contact | printed_closure | energy_conjugate | friction;
}  // namespace effect

/// Compile-time model: which effects, and which curvilinear rule.  Mode II*,
/// torsion and closure only act on damage, so they are off without it.
/// Without effect::damage the kernel neither reads nor writes the damage state
/// (1 - D, broken, dissipated energies): every beam is the elastic
/// Euler-Bernoulli beam of modulus E0, whatever its state says.
template <unsigned Effects = effect::all, class CurvilinearRule = curvilinear::default_rule>
struct model {
  static_assert((Effects & ~effect::known) == 0, "dbm::model: unknown effect bit");
  static_assert((Effects & effect::smooth_closure) == 0 || (Effects & effect::printed_closure) != 0,
                "dbm::model: effect::smooth_closure modifies effect::printed_closure only (the "
                "default closure has its closing ramp already)");
  static_assert((Effects & effect::friction) == 0 ||
                    ((Effects & effect::damage) != 0 && (Effects & effect::closure) != 0 &&
                     (Effects & effect::printed_closure) == 0),
                "dbm::model: effect::friction acts on the default closure's contact (it needs "
                "effect::damage and effect::closure, not effect::printed_closure)");
  static constexpr unsigned effects = Effects;
  static constexpr bool damage = (Effects & effect::damage) != 0;
  static constexpr bool mode_II = damage && (Effects & effect::mode_II) != 0;
  static constexpr bool torsion = damage && (Effects & effect::torsion) != 0;
  static constexpr bool closure = damage && (Effects & effect::closure) != 0;
  static constexpr bool damage_factor = damage && (Effects & effect::damage_factor) != 0;
  static constexpr bool printed_closure = closure && (Effects & effect::printed_closure) != 0;
  /// The default closure, which keeps its onset state (closure_onset).
  static constexpr bool onset_closure = closure && !printed_closure;
  static constexpr bool smooth_closure = printed_closure && (Effects & effect::smooth_closure) != 0;
  static constexpr bool host_contact = closure && (Effects & effect::host_contact) != 0;
  static constexpr bool energy_conjugate = damage && (Effects & effect::energy_conjugate) != 0;
  static constexpr bool friction = onset_closure && (Effects & effect::friction) != 0;
  /// Closing depth of the transverse restore, in units of delta_e,I (0: the switch).
  static constexpr double closure_depth = onset_closure || smooth_closure ? closure_depth_factor : 0.0;
  static constexpr bool damping = (Effects & effect::damping) != 0;
  static constexpr bool planar = (Effects & effect::planar) != 0;
  using curvilinear_rule = CurvilinearRule;
};

/// Everything a DEM code keeps per beam (the set-up record and the state).
template <class T>
struct damaging_beam {
  beam_bond<T> bond;                  ///< element indices, rest geometry, stored end frames
  T A_voronoi;                        ///< Voronoi face shared by the two elements
  pseudo_mode_constants<T> modes;     ///< eq 5-9 constants, fixed at set-up
  damage_state<T> damage;             ///< 1 - D and the broken flag
  T dissipated_I{0};                  ///< energy dissipated in mode I* so far (energy unit)
  T dissipated_II{0};                 ///< energy dissipated in mode II* so far
  /// F_D in [0, 1] (paper section 4): D = F_D D_law; read only with
  /// effect::damage_factor.  0 keeps the beam elastic (the loaded edges of
  /// the Carpiuc plates), 1 is the plain law.
  T damage_factor{1};
  /// The default closure's damage and rotations at contact onset
  /// (closure.hpp), read and written only with it.
  closure_onset<T> onset{};
  /// Coulomb coefficient mu of the face (effect::friction only; 0: none).
  /// Set it with set_friction_coefficient(), which checks it.
  T friction_coefficient{0};
  /// effect::friction's state: the slip of the face (m, beam frame; friction.hpp)
  /// and the energy its sliding dissipated so far (energy unit).
  T slip_y{0}, slip_z{0};
  T dissipated_friction{0};
};

/// Sets the beam's Coulomb friction coefficient mu (effect::friction), checked:
/// finite and >= 0 (parameter_error).
template <class T>
void set_friction_coefficient(damaging_beam<T>& b, double mu) {
  require_friction_coefficient(mu);
  b.friction_coefficient = T(mu);
}

// ---- the one field list ------------------------------------------------------------
// What the kernel reads per beam (constants) and reads and writes (state), one
// T each.  It drives beam_constants and beam_state below, the structure of
// arrays (beam_arrays.hpp: push, get, set, bytes per beam), the integrator's
// checkpoint payload and fingerprint, and the LAMMPS coupling's per-atom slots.
// Adding a field is one line here (and its value in kernel_constants()).
//   r1*, r2*          rest frames of the two ends (w, x, y, z; beam_bond)
//   L0                rest length
//   EA_L0, EI2_L0, GJ_L0   E0 A / L0, 2 E0 I / L0, G J / L0 (section_stiffness)
//   K_I ... radius    pseudo-mode constants of eq 5-9 (pseudo_mode_constants)
//   K_closure         E0 A_voronoi / L0: K_closure of eq 14 is D times this
//   damage_factor     F_D (paper section 4), read only with effect::damage_factor
//   one_minus_D, broken (0 or 1, a T so that it is selected like the rest),
//   dissipated_I, dissipated_II   the damage state
//   onset_D, onset_theta_*  the default closure's state at contact onset
//                     (closure_onset), stored only by a model with it
//   friction_coefficient  mu (read with effect::friction; its spring's k_t is
//                     formed from K_closure, friction_stiffness_of below)
//   slip_y, slip_z, dissipated_friction  effect::friction's state, stored
//                     only by a model with it
#define DBM_BEAM_CONSTANT_FIELDS(X)                                                        \
  X(r1w) X(r1x) X(r1y) X(r1z) X(r2w) X(r2x) X(r2y) X(r2z)                                  \
  X(L0)                                                                                    \
  X(EA_L0) X(EI2_L0) X(GJ_L0)                                                              \
  X(K_I) X(K_shear) X(K_bending) X(K_torsion) X(delta_e_I) X(delta_e_II) X(G_f_I) X(G_f_II) \
  X(radius)                                                                                \
  X(K_closure)                                                                             \
  X(damage_factor)                                                                         \
  X(friction_coefficient)
#define DBM_BEAM_DAMAGE_STATE_FIELDS(X) X(one_minus_D) X(broken) X(dissipated_I) X(dissipated_II)
#define DBM_BEAM_ONSET_STATE_FIELDS(X) \
  X(onset_D) X(onset_theta_y1) X(onset_theta_z1) X(onset_theta_y2) X(onset_theta_z2) X(onset_theta_t)
#define DBM_BEAM_FRICTION_STATE_FIELDS(X) X(slip_y) X(slip_z) X(dissipated_friction)
#define DBM_BEAM_STATE_FIELDS(X) \
  DBM_BEAM_DAMAGE_STATE_FIELDS(X) DBM_BEAM_ONSET_STATE_FIELDS(X) DBM_BEAM_FRICTION_STATE_FIELDS(X)
// X(name) for the state fields that Model's kernel can change: the damage
// state with effect::damage, the onset state with the default closure, the
// slip with effect::friction (the others keep the value they were given).  The
// one statement of which groups a model writes: for_each_written_field below
// and the loops' stores (beam_arrays.hpp) expand it.
#define DBM_BEAM_WRITTEN_STATE_FIELDS(Model, X)                           \
  if constexpr (Model::damage) { DBM_BEAM_DAMAGE_STATE_FIELDS(X) }        \
  if constexpr (Model::onset_closure) { DBM_BEAM_ONSET_STATE_FIELDS(X) }  \
  if constexpr (Model::friction) { DBM_BEAM_FRICTION_STATE_FIELDS(X) }

#define DBM_DETAIL_DECLARE_FIELD(name) T name;
#define DBM_DETAIL_COUNT_FIELD(name) +1
#define DBM_DETAIL_VISIT_FIELD(name) f(#name, s.name);

/// The per-beam constants the kernel reads (the field list above).
template <class T>
struct beam_constants {
  DBM_BEAM_CONSTANT_FIELDS(DBM_DETAIL_DECLARE_FIELD)
  static constexpr std::size_t count = 0 DBM_BEAM_CONSTANT_FIELDS(DBM_DETAIL_COUNT_FIELD);
};

/// The per-beam state the kernel reads and writes.
template <class T>
struct beam_state {
  DBM_BEAM_STATE_FIELDS(DBM_DETAIL_DECLARE_FIELD)
  static constexpr std::size_t count = 0 DBM_BEAM_STATE_FIELDS(DBM_DETAIL_COUNT_FIELD);
  /// Of which the damage state, first in the list.
  static constexpr std::size_t damage_count = 0 DBM_BEAM_DAMAGE_STATE_FIELDS(DBM_DETAIL_COUNT_FIELD);
  /// Of which the default closure's onset state.
  static constexpr std::size_t onset_count = 0 DBM_BEAM_ONSET_STATE_FIELDS(DBM_DETAIL_COUNT_FIELD);
  /// Of which effect::friction's.
  static constexpr std::size_t friction_count = 0 DBM_BEAM_FRICTION_STATE_FIELDS(DBM_DETAIL_COUNT_FIELD);
};

namespace detail {
/// A state field's place in the field list (state_index::one_minus_D = 0, ...).
struct state_index {
#define DBM_DETAIL_ENUM_FIELD(name) name,
  enum : std::size_t { DBM_BEAM_STATE_FIELDS(DBM_DETAIL_ENUM_FIELD) };
#undef DBM_DETAIL_ENUM_FIELD
};
}  // namespace detail

/// f(name, field) for every field of a beam_constants or beam_state, in the
/// list's order (const or not).
template <class T, class F>
void for_each_field(beam_constants<T>& s, F&& f) {
  DBM_BEAM_CONSTANT_FIELDS(DBM_DETAIL_VISIT_FIELD)
}
template <class T, class F>
void for_each_field(const beam_constants<T>& s, F&& f) {
  DBM_BEAM_CONSTANT_FIELDS(DBM_DETAIL_VISIT_FIELD)
}
template <class T, class F>
void for_each_field(beam_state<T>& s, F&& f) {
  DBM_BEAM_STATE_FIELDS(DBM_DETAIL_VISIT_FIELD)
}
template <class T, class F>
void for_each_field(const beam_state<T>& s, F&& f) {
  DBM_BEAM_STATE_FIELDS(DBM_DETAIL_VISIT_FIELD)
}

/// f(name, value, index in the state's list) for the state fields that Model's
/// kernel can change (DBM_BEAM_WRITTEN_STATE_FIELDS), in the list's order.  A
/// host that copies the state out of the kernel's arrays (the LAMMPS
/// coupling's slots) copies only these.
template <class Model, class T, class F>
void for_each_written_field(const beam_state<T>& s, F&& f) {
  using S = beam_state<T>;
  static_assert(S::damage_count + S::onset_count + S::friction_count == S::count,
                "a state field outside the three groups: say in DBM_BEAM_WRITTEN_STATE_FIELDS when the "
                "kernel writes it");
#define DBM_DETAIL_VISIT_AT(name) f(#name, s.name, std::size_t(detail::state_index::name));
  DBM_BEAM_WRITTEN_STATE_FIELDS(Model, DBM_DETAIL_VISIT_AT)
#undef DBM_DETAIL_VISIT_AT
  (void)s, (void)f;
}

#undef DBM_DETAIL_VISIT_FIELD
#undef DBM_DETAIL_COUNT_FIELD
#undef DBM_DETAIL_DECLARE_FIELD

/// The kernel's constants of a beam set up by make_damaging_beam().
template <class T>
DBM_INLINE beam_constants<T> kernel_constants(const damaging_beam<T>& b) {
  const beam_properties<T>& p = b.bond.props;
  const pseudo_mode_constants<T>& m = b.modes;
  const section_stiffness<T> s = stiffness_of(p);
  beam_constants<T> c;
  c.r1w = b.bond.rest_frame_1.w(), c.r1x = b.bond.rest_frame_1.x();
  c.r1y = b.bond.rest_frame_1.y(), c.r1z = b.bond.rest_frame_1.z();
  c.r2w = b.bond.rest_frame_2.w(), c.r2x = b.bond.rest_frame_2.x();
  c.r2y = b.bond.rest_frame_2.y(), c.r2z = b.bond.rest_frame_2.z();
  c.L0 = p.L0;
  c.EA_L0 = s.EA_L0, c.EI2_L0 = s.EI2_L0, c.GJ_L0 = s.GJ_L0;
  c.K_I = m.K_I, c.K_shear = m.K_shear, c.K_bending = m.K_bending, c.K_torsion = m.K_torsion;
  c.delta_e_I = m.delta_e_I, c.delta_e_II = m.delta_e_II, c.G_f_I = m.G_f_I, c.G_f_II = m.G_f_II;
  c.radius = m.radius;
  c.K_closure = closure_stiffness(T(1), p.E0, b.A_voronoi, p.L0);
  c.damage_factor = b.damage_factor;
  c.friction_coefficient = b.friction_coefficient;
  return c;
}

namespace detail {

/// Refuses at set-up a beam whose kernel constants the scalar type cannot hold
/// (parameter_error naming the constant): every one finite, the stiffnesses,
/// lengths and energies also normal (not 0 nor subnormal), and so are the
/// shear and coupling stiffnesses the local forces form from them
/// (6 E0 I / L0^2 = 3 EI2_L0 / L0, 12 E0 I / L0^3).  E.g. float E0 I overflows
/// for a beam of 1e8 m, double r^4 underflows for one of 1e-77 m.
template <class T>
void require_representable(const beam_constants<T>& c) {
  for_each_field(c, [&](const char* name, const T& v) {
    const std::string n(name);
    const bool frame = n.size() == 3 && n[0] == 'r' && (n[1] == '1' || n[1] == '2');
    require_representable(n, v, !frame && n != "damage_factor" && n != "friction_coefficient");
  });
  const T coupling = T(3) * c.EI2_L0 / c.L0, shear = T(2) * coupling / c.L0;
  require_representable("6 E0 I / L0^2", coupling);
  require_representable("12 E0 I / L0^3", shear);
}

}  // namespace detail

/// Set up a beam between elements i and j at their current states (rest
/// length = current distance).  Validates every parameter (parameter_error); a
/// snap-back law is reported with the element indices and the smallest
/// admissible G_f_I.  Scalars may be of any arithmetic type (converted to T:
/// make_damaging_beam(i, j, float_states..., 30e9, 0.2, ...) builds a float beam).
template <class T, class P>
damaging_beam<T> make_damaging_beam(int i, int j, const element_state<T>& e1,
                                    const element_state<T>& e2, const detail::type_identity_t<T>& E0,
                                    const detail::type_identity_t<T>& nu,
                                    const detail::type_identity_t<T>& radius,
                                    const detail::type_identity_t<T>& A_voronoi,
                                    const damage_parameters<P>& params,
                                    shear_stiffness_form form = shear_stiffness_form::euler_bernoulli) {
  const std::string which = "(beam " + std::to_string(i) + "-" + std::to_string(j) + ") ";
  damaging_beam<T> b;
  try {
    b.bond = make_beam_bond(i, j, e1, e2, E0, nu, radius);
    detail::require_positive("A_voronoi", A_voronoi);
    b.A_voronoi = A_voronoi;
    const beam_section<T> s{b.bond.props.L0, radius, E0, nu, A_voronoi};
    const damage_parameters<T> d{T(params.G_f_I), T(params.eps_e_I), T(params.alpha)};
    b.modes = make_pseudo_mode_constants(s, d, form);
    detail::require_representable(kernel_constants(b));
  } catch (const parameter_error& e) {
    throw parameter_error(e.name(), e.value(), e.admissible(),
                          which + (e.why().empty() ? "is outside its admissible range" : e.why()));
  }
  return b;
}

/// The kernel's state of a beam.
template <class T>
beam_state<T> kernel_state(const damaging_beam<T>& b) {
  const closure_onset<T>& o = b.onset;
  return beam_state<T>{b.damage.one_minus_D, b.damage.broken ? T(1) : T(0), b.dissipated_I,
                       b.dissipated_II, o.D, o.theta_y1, o.theta_z1, o.theta_y2, o.theta_z2,
                       o.theta_t, b.slip_y, b.slip_z, b.dissipated_friction};
}

namespace detail {
/// Writes the chosen groups of a kernel state into a beam (the damage state;
/// the closure's onset state; friction's): the one writer of both entry points below.
template <bool Damage, bool Onset, bool Friction, class T>
void write_kernel_state(damaging_beam<T>& b, const beam_state<T>& s) {
  if constexpr (Damage) {
    b.damage.one_minus_D = s.one_minus_D;
    b.damage.broken = s.broken != T(0);
    b.dissipated_I = s.dissipated_I;
    b.dissipated_II = s.dissipated_II;
  }
  if constexpr (Onset)
    b.onset = closure_onset<T>{s.onset_D, s.onset_theta_y1, s.onset_theta_z1,
                               s.onset_theta_y2, s.onset_theta_z2, s.onset_theta_t};
  if constexpr (Friction) {
    b.slip_y = s.slip_y, b.slip_z = s.slip_z;
    b.dissipated_friction = s.dissipated_friction;
  }
}
}  // namespace detail

/// Writes a kernel state back into a beam.
template <class T>
void set_kernel_state(damaging_beam<T>& b, const beam_state<T>& s) {
  detail::write_kernel_state<true, true, true>(b, s);
}

/// Writes back what a step of Model changes: the damage state, the onset state
/// with the default closure, friction's with effect::friction (the rest of the
/// beam is neither written nor, once inlined, read: a model pays no memory
/// traffic for the state of effects it does not have).
template <class Model, class T>
void store_kernel_state(damaging_beam<T>& b, const beam_state<T>& s) {
  detail::write_kernel_state<Model::damage, Model::onset_closure, Model::friction>(b, s);
}

/// What one step of the kernel computed: the loads (force on element 1, on
/// element 2 it is the opposite; moments on each end; world frame) and, with
/// effect::damage, the intermediate values (zero without it).
template <class T>
struct beam_step_result {
  T force_1[3], moment_1[3], moment_2[3];
  pseudo_mode_openings<T> openings{};
  mixed_mode_state<T> mixed{};
  beam_energy<T> undamaged_energy{};  ///< stored energy with modulus E0
};

namespace detail {

/// The first half of kinematics_of (kinematics_frame); kinematics_tilts completes it.
template <class T>
DBM_INLINE void kinematics_frame_of(const beam_constants<T>& c, const T* x1, const T* q1, const T* x2,
                                    const T* q2, beam_kinematics<T>& k, T* a1, T* a2) {
  const T r1[4] = {c.r1w, c.r1x, c.r1y, c.r1z}, r2[4] = {c.r2w, c.r2x, c.r2y, c.r2z};
  kinematics_frame(c.L0, r1, r2, x1, q1, x2, q2, k, a1, a2);
}

/// Stage 1 for beam c (Branching: tilt's, for one beam at a time).
template <bool Branching = false, class T>
DBM_INLINE beam_kinematics<T> kinematics_of(const beam_constants<T>& c, const T* x1, const T* q1,
                                            const T* x2, const T* q2) {
  beam_kinematics<T> k;
  T a1[3], a2[3];
  kinematics_frame_of(c, x1, q1, x2, q2, k, a1, a2);
  kinematics_tilts<Branching>(a1, a2, k);
  return k;
}

template <class T>
DBM_INLINE section_stiffness<T> stiffness_of(const beam_constants<T>& c) {
  return section_stiffness<T>{c.EA_L0, c.EI2_L0, c.GJ_L0};
}

template <class T>
DBM_INLINE pseudo_mode_constants<T> mode_constants_of(const beam_constants<T>& c) {
  pseudo_mode_constants<T> m;
  m.K_I = c.K_I, m.K_shear = c.K_shear, m.K_bending = c.K_bending, m.K_torsion = c.K_torsion;
  m.delta_e_I = c.delta_e_I, m.delta_e_II = c.delta_e_II, m.G_f_I = c.G_f_I, m.G_f_II = c.G_f_II;
  m.radius = c.radius;
  return m;
}

/// The default closure's onset state (closure_onset) while the beam is open:
/// D_c takes the beam's D (open), the rotations follow it (follow: open and not
/// broken); compressed, all of it stays frozen.  damage_stage and
/// undamaged_open_stage both write it through here.
template <class T>
DBM_INLINE void follow_contact_onset(beam_state<T>& s, const beam_kinematics<T>& k, bool open, bool follow, T D) {
  s.onset_D = select(open, D, s.onset_D);
  s.onset_theta_y1 = select(follow, k.theta_y1, s.onset_theta_y1);
  s.onset_theta_z1 = select(follow, k.theta_z1, s.onset_theta_z1);
  s.onset_theta_y2 = select(follow, k.theta_y2, s.onset_theta_y2);
  s.onset_theta_z2 = select(follow, k.theta_z2, s.onset_theta_z2);
  s.onset_theta_t = select(follow, k.theta_t, s.onset_theta_t);
}

/// The undamaged transverse loads of the rotations since contact onset,
/// theta - theta_c (stage 2 on the shifted angles, the current lever arm), and
/// their energy psi_t0(theta - theta_c).
template <class T>
struct onset_response {
  beam_local_forces<T> f;
  T energy;
};
template <class T>
DBM_INLINE onset_response<T> onset_response_of(const beam_constants<T>& c, const beam_state<T>& s,
                                               const beam_kinematics<T>& k) {
  beam_kinematics<T> d;
  d.inv_L = k.inv_L;
  d.elongation = T(0);
  d.theta_y1 = k.theta_y1 - s.onset_theta_y1, d.theta_z1 = k.theta_z1 - s.onset_theta_z1;
  d.theta_y2 = k.theta_y2 - s.onset_theta_y2, d.theta_z2 = k.theta_z2 - s.onset_theta_z2;
  d.theta_t = k.theta_t - s.onset_theta_t;
  const section_stiffness<T> st = stiffness_of(c);
  const beam_energy<T> e = energy_split(st, d);
  return onset_response<T>{undamaged_forces(st, d), T(e.bending + e.torsion)};
}

/// K_v = E0 A_voronoi / L0 of the default closure's face (K_closure = D_c K_v),
/// 0 with effect::host_contact for a pair broken at onset (no face contact).
template <class Model, class T>
DBM_INLINE T face_stiffness_of(const beam_constants<T>& c, const beam_state<T>& s) {
  return Model::host_contact ? select(s.onset_D < T(1), c.K_closure, T(0)) : c.K_closure;
}

/// k_t = G0 A_voronoi / L0 of the friction spring (friction.hpp): K_v times
/// G0 / E0, the ratio read from the section's GJ_L0 / EI2_L0 (J = 2 I).  Formed
/// in the friction stage, not stored: a constant more would cost every model
/// its copy and its division in kernel_constants (measured +5% on update_beam).
template <class T>
DBM_INLINE T friction_stiffness_of(const beam_constants<T>& c) {
  return c.K_closure * (c.GJ_L0 / c.EI2_L0);
}

/// The tangential displacement of the face (friction.hpp): the relative
/// transverse displacement of the face midpoints, lever arm L0 / 2 from each
/// element, beam frame: u_y = -L0 phi_z, u_z = L0 phi_y, phi = (theta_1 + theta_2) / 2.
template <class T>
struct face_displacement {
  T y, z;
};
template <class T>
DBM_INLINE face_displacement<T> face_displacement_of(const beam_constants<T>& c, const beam_kinematics<T>& k) {
  const T h = T(0.5) * c.L0;
  return face_displacement<T>{T(-h * (k.theta_z1 + k.theta_z2)), T(h * (k.theta_y1 + k.theta_y2))};
}

/// The closure stage for the model (zero without effect::closure): the
/// printed law (closure_step) on the current 1 - D and broken flag, or the
/// default one (closure_onset_step) on the onset state in s.  U_t: the
/// undamaged transverse energy (printed law only).
template <class Model, class T>
DBM_INLINE closure_terms<T> closure_of(const beam_constants<T>& c, const beam_state<T>& s,
                                       const beam_kinematics<T>& k, const T& U_t) {
  if constexpr (Model::onset_closure) {
    const T K0 = face_stiffness_of<Model>(c, s);
    const T inv_dc = T(1) / (T(closure_depth_factor) * c.delta_e_I);
    return closure_onset_step(s.onset_D, K0, k.elongation, onset_response_of(c, s, k).energy, inv_dc);
  } else if constexpr (Model::closure) {
    const T D = T(1) - s.one_minus_D;
    const bool broken = s.broken != T(0);
    // effect::host_contact: no Voronoi-face contact for a broken pair (its
    // transverse restore is 0 already), so neither force nor energy.
    const T K0 = Model::host_contact ? select(broken, T(0), c.K_closure) : c.K_closure;
    if constexpr (Model::smooth_closure) {
      const T inv_dc = T(1) / (T(closure_depth_factor) * c.delta_e_I);
      return closure_step<true>(D, broken, K0, k.elongation, U_t, inv_dc);
    } else {
      return closure_step<false>(D, broken, K0, k.elongation, U_t, T(0));
    }
  } else {
    (void)c, (void)s, (void)k, (void)U_t;
    return closure_terms<T>{T(0), T(0), T(0)};
  }
}

}  // namespace detail

/// The factors the damage and closure stages put on the undamaged forces:
/// N = s_N N0 + N_add, every other force and moment times s_t, plus (default
/// closure) w_c times the undamaged transverse loads of theta - theta_c, plus
/// (effect::friction) the face's friction force F_t (friction.hpp).
template <class T>
struct load_factors {
  T s_N{1}, s_t{1}, N_add{0}, w_c{0};
  T F_t_y{0}, F_t_z{0};
};

namespace detail {

/// Stages 3-4, damage and closure, for kinematics k: pseudo modes (eq 8-10),
/// mixed mode (eq 11-12), the law (eq 2-4) and the energy it dissipates (dD
/// times the undamaged stored energy, split into its axial (I*) and transverse
/// (II*) parts), then the degraded forces (eq 1) and the closure when
/// compressed (eq 13-14) as factors.  Advances s; the intermediate values into r.
/// Written as three parts, so that a loop over many beams may run them as
/// three loops with the same arithmetic (staged_loop, beam_arrays.hpp):
/// openings_stage (the pseudo-mode openings, into r), mixed_stage (their mixed
/// mode, into r) and law_stage (the rest, from r.mixed).
template <class Model, class T>
DBM_INLINE void openings_stage(const beam_constants<T>& c, const beam_kinematics<T>& k, beam_step_result<T>& r) {
  using std::abs;
  if constexpr (Model::damage) {
    const section_stiffness<T> stiff = stiffness_of(c);
    const pseudo_mode_constants<T> mc = mode_constants_of(c);
    if constexpr (Model::energy_conjugate) {
      r.openings = energy_conjugate_modes<Model::mode_II, Model::torsion>(
          mc, stiff.EA_L0, stiff.EI2_L0, stiff.GJ_L0, k.elongation, k.theta_y1, k.theta_z1,
          k.theta_y2, k.theta_z2, k.theta_t);
    } else {
      const beam_local_forces<T> f0 = undamaged_forces(stiff, k);
      T delta_sb(0), theta_t(0);
      if constexpr (Model::mode_II)
        delta_sb = curvilinear_excess<typename Model::curvilinear_rule>(k.L, k.slopes);
      if constexpr (Model::torsion) theta_t = k.theta_t;
      // Eq 10's weights from the magnitudes of the transverse force and of each
      // end's bending moment (Euclidean norms, not the printed |F_y| + |F_z|:
      // a circular section has no preferred transverse axes, and the response
      // must not depend on the pair set-up picked; docs/model.md section 4).
      // Only their ratio enters eq 10, so both are scaled by one power of two
      // (from the exponent of their sum of components): no square overflows.
      const T l1 = abs(f0.F_y) + abs(f0.F_z) +
                   (abs(f0.M_y1) + abs(f0.M_z1) + abs(f0.M_y2) + abs(f0.M_z2)) * k.inv_L;
      const T sc = inverse_exponent_scale(l1);
      const T fy = f0.F_y * sc, fz = f0.F_z * sc;
      const T my1 = f0.M_y1 * k.inv_L * sc, mz1 = f0.M_z1 * k.inv_L * sc;
      const T my2 = f0.M_y2 * k.inv_L * sc, mz2 = f0.M_z2 * k.inv_L * sc;
      const T shear_force = kernel_sqrt(T(fy * fy + fz * fz));
      const T bending_force =
          T(0.5) * (kernel_sqrt(T(my1 * my1 + mz1 * mz1)) + kernel_sqrt(T(my2 * my2 + mz2 * mz2)));
      r.openings = pseudo_modes(mc, k.elongation, delta_sb, theta_t, shear_force, bending_force);
    }
  } else {
    (void)c, (void)k, (void)r;
  }
}

/// The mixed mode of r.openings (eq 11-12), into r.mixed.
template <class Model, class T>
DBM_INLINE void mixed_stage(const beam_constants<T>& c, beam_step_result<T>& r) {
  if constexpr (Model::damage) {
    r.mixed = mixed_mode<Model::energy_conjugate>(mode_constants_of(c), r.openings);
  } else {
    (void)c, (void)r;
  }
}

/// The last part of damage_stage, from r.mixed (mixed_stage): the law (eq
/// 2-4) and its dissipation, the degraded factors, the closure.  Branching
/// (one_beam_step): the law's branches of damage_step (the same bits); Idle:
/// for a beam where law_idle holds, idle_damage_step, which needs no r.mixed.
template <class Model, bool Branching = false, bool Idle = false, class T>
DBM_INLINE load_factors<T> law_stage(const beam_constants<T>& c, beam_state<T>& s, const beam_kinematics<T>& k,
                                     beam_step_result<T>& r) {
  load_factors<T> out;
  if constexpr (Model::damage) {
    const section_stiffness<T> stiff = stiffness_of(c);
    const T omd_before = s.one_minus_D;
    T omd = omd_before;
    bool broken = s.broken != T(0);
    if constexpr (Idle)
      idle_damage_step<Model::damage_factor>(omd, broken, c.damage_factor);
    else
      damage_step<Model::damage_factor, Branching>(omd, broken, r.mixed, c.damage_factor);
    r.undamaged_energy = energy_split(stiff, k);
    const T transverse = r.undamaged_energy.bending + r.undamaged_energy.torsion;
    // A step from non-finite element states leaves the whole state as it was:
    // the law keeps 1 - D and the flag for a NaN opening (its comparisons are
    // false), and the dissipation is added only where D grew, so that 0 x NaN
    // never reaches it.  (A test of the energy's finiteness instead stopped the
    // loop's vectorisation.)
    const T dD = omd_before - omd;
    const bool grew = dD > T(0);
    s.dissipated_I += select(grew, T(dD * r.undamaged_energy.axial), T(0));
    s.dissipated_II += select(grew, T(dD * transverse), T(0));
    s.one_minus_D = omd;
    s.broken = select(broken, T(1), T(0));
    out.s_N = omd;
    out.s_t = omd;
    if constexpr (Model::onset_closure) {
      // Open (and finite): the onset state follows the beam, at no energy (the
      // closure term is 0 for L >= L0); compressed, it stays frozen.  A broken
      // open beam has D_c = 1, which gives no transverse restore, so its
      // rotations are not taken: its state stops changing once it is broken
      // and open (a host may then skip it, as the LAMMPS coupling does for a
      // partner beyond its ghosts).
      const T te = r.undamaged_energy.total();
      const bool finite = T(te - te) == T(0);
      const bool open = (k.elongation >= T(0)) & finite;
      follow_contact_onset(s, k, open, open & !broken, T(T(1) - omd));
      const closure_terms<T> cl = closure_of<Model>(c, s, k, transverse);
      out.N_add = cl.normal_force;
      out.w_c = cl.transverse_factor;
      if constexpr (Model::friction) {
        // The face's Coulomb contact: spring D_c k_t, cap mu N_c with
        // N_c = D_c K_v <-u>; open (or non-finite: compressed is then false
        // too), no force and the slip follows (friction.hpp).
        const bool compressed = (k.elongation < T(0)) & finite;
        const T N_c = select(compressed, T(-(s.onset_D * face_stiffness_of<Model>(c, s)) * k.elongation), T(0));
        const face_displacement<T> u = face_displacement_of(c, k);
        const friction_terms<T> fr = friction_step(T(s.onset_D * friction_stiffness_of(c)), T(c.friction_coefficient * N_c),
                                                   compressed, finite, u.y, u.z, s.slip_y, s.slip_z);
        s.slip_y = fr.slip_y, s.slip_z = fr.slip_z;
        s.dissipated_friction += fr.dissipated;
        out.F_t_y = fr.force_y, out.F_t_z = fr.force_z;
      }
    } else if constexpr (Model::closure) {
      const closure_terms<T> cl = closure_of<Model>(c, s, k, transverse);
      out.N_add = cl.normal_force;
      out.s_t = omd + cl.transverse_factor;
    }
  } else {
    (void)c, (void)s, (void)k, (void)r;
  }
  return out;
}

/// Stages 3-4 for a beam where law_idle holds (one_beam_step): the openings
/// and the mixed mode (for r; a caller that does not read them drops them),
/// and the law's stage with idle_damage_step.
template <class Model, class T>
DBM_INLINE load_factors<T> idle_damage_stage(const beam_constants<T>& c, beam_state<T>& s,
                                             const beam_kinematics<T>& k, beam_step_result<T>& r) {
  openings_stage<Model>(c, k, r);
  mixed_stage<Model>(c, r);
  return law_stage<Model, true, true>(c, s, k, r);
}

/// Stages 3-4 whole: its three parts.
template <class Model, bool Branching = false, class T>
DBM_INLINE load_factors<T> damage_stage(const beam_constants<T>& c, beam_state<T>& s,
                                        const beam_kinematics<T>& k, beam_step_result<T>& r) {
  openings_stage<Model>(c, k, r);
  mixed_stage<Model>(c, r);
  return law_stage<Model, Branching>(c, s, k, r);
}

/// The run-time skip of the damage stage (staged_loop<B, W>, beam_arrays.hpp):
/// models whose damage stage, for an undamaged open beam below its elastic
/// limit, reduces to constants and the closure onset's following the beam.
/// Not with effect::damage_factor ((1 - F) + F may round below 1), friction
/// (its slip follows the face), the energy-conjugate modes (other openings) or
/// the printed closure.
template <class Model>
inline constexpr bool skippable_damage_stage = Model::damage && !Model::damage_factor && !Model::friction &&
                                               !Model::energy_conjugate && !Model::printed_closure;

/// Both pseudo-mode openings (eq 8-9, the same arithmetic as openings_stage)
/// at most `margin` of their pure-mode elastic limits; NaN gives false.
template <class Model, class T>
DBM_INLINE bool openings_within(const beam_constants<T>& c, const beam_kinematics<T>& k, const T margin) {
  using std::abs;
  T b(0);
  if constexpr (Model::mode_II) b = curvilinear_excess<typename Model::curvilinear_rule>(k.L, k.slopes);
  if constexpr (Model::torsion) b = b + c.radius * abs(k.theta_t);
  return (k.elongation <= margin * c.delta_e_I) & (b <= margin * c.delta_e_II);
}

/// one_beam_step's margin of far_below_elastic_limit: as wide as rounding
/// allows (exact in binary), so that most beams below their limit take the
/// branch that forms no openings.
template <class T>
DBM_INLINE T one_beam_margin() {
  return T(0.6875);
}

/// Whether damage_stage<Model> would leave beam (c, s) with kinematics k
/// undamaged and give it the factors of undamaged_open_stage: 1 - D = 1, not
/// broken, both pseudo-mode openings (eq 8-9, the same functions as the stage)
/// at most `margin` of their pure-mode elastic limits, so that eq 2's
/// (a / de_I)^2 + (b / de_II)^2 is at most 2 margin^2 (0.28 for the run-time
/// skip's 3/8, 0.95 for one_beam_step's 11/16), which no rounding of the mixed
/// mode (a relative few ulp) brings to 1; with the default closure, open
/// (L >= L0) or compressed with D_c = 0 (a beam never damaged: no closure
/// force, no restore).  NaN openings give false.  Margins below 1/sqrt(2).
template <class Model, class T>
DBM_INLINE bool far_below_elastic_limit(const beam_constants<T>& c, const beam_state<T>& s,
                                        const beam_kinematics<T>& k, const T margin = T(0.375)) {
  bool contact_free = true;
  if constexpr (Model::onset_closure) contact_free = (k.elongation >= T(0)) | (s.onset_D == T(0));
  return (s.one_minus_D == T(1)) & (s.broken == T(0)) & contact_free & openings_within<Model>(c, k, margin);
}

/// Whether the law of beam (c, s) does nothing at kinematics k, at any damage
/// and in contact or not: broken (its law's value is discarded), or both
/// openings within `margin` of their limits (eq 2 not reached, as in
/// far_below_elastic_limit).  damage_step then gives what idle_damage_step
/// gives, without the mixed mode (law_stage<Model, true, true>).  The published
/// openings: not for effect::energy_conjugate.
template <class Model, class T>
DBM_INLINE bool law_idle(const beam_constants<T>& c, const beam_state<T>& s, const beam_kinematics<T>& k,
                         const T margin) {
  static_assert(!Model::energy_conjugate, "law_idle: the energy-conjugate modes have other openings");
  return (s.broken != T(0)) | openings_within<Model>(c, k, margin);
}

/// Whether the law leaves beam s undamaged for the mixed mode m of its
/// kinematics k: undamaged, not broken, contact-free as in
/// far_below_elastic_limit, and eq 2 not reached (opening <= limit: the law's
/// excess is 0, its fraction 1, no cut-off), so that the law's stage gives it
/// undamaged_open_stage's factors and state, bit for bit.
template <class Model, class T>
DBM_INLINE bool undamaged_below_elastic_limit(const beam_state<T>& s, const beam_kinematics<T>& k,
                                              const mixed_mode_state<T>& m) {
  bool contact_free = true;
  if constexpr (Model::onset_closure) contact_free = (k.elongation >= T(0)) | (s.onset_D == T(0));
  return (s.one_minus_D == T(1)) & (s.broken == T(0)) & contact_free & (m.opening <= m.elastic_limit);
}

/// damage_stage<Model> for a beam where far_below_elastic_limit holds, bit for
/// bit (tests/unit/test_beam_kernel.cpp): 1 - D, the flag and the dissipated
/// energies unchanged (D does not grow), factors 1 and no closure terms, and
/// with the default closure the onset state following the beam while it is
/// open (D_c = 1 - (1 - D) = 0) and frozen while it is compressed, where the
/// closure's normal force is D_c K0 (L - L0) = -0 (the sum's identity, as the
/// stage computes it).
template <class Model, class T>
DBM_INLINE load_factors<T> undamaged_open_stage(beam_state<T>& s, const beam_kinematics<T>& k) {
  static_assert(skippable_damage_stage<Model>, "undamaged_open_stage: a model whose damage stage is not skipped");
  load_factors<T> out;
  if constexpr (Model::onset_closure) {
    const bool open = k.elongation >= T(0);
    follow_contact_onset(s, k, open, open, T(0));
    out.N_add = select(open, T(0), T(-0.0));
  } else {
    (void)s, (void)k;
  }
  return out;
}

/// Stage 5, world loads: the undamaged forces times the factors (with the
/// default closure, plus w_c times the transverse loads since onset, from the
/// onset state in s), rotated to the world frame.
template <class Model, class T>
DBM_INLINE void loads_stage(const beam_constants<T>& c, const beam_state<T>& s, const beam_kinematics<T>& k,
                            const load_factors<T>& g, T* force_1, T* moment_1, T* moment_2) {
  const beam_local_forces<T> f0 = undamaged_forces(stiffness_of(c), k);
  beam_local_forces<T> f{g.s_N * f0.N + g.N_add, g.s_t * f0.F_y,  g.s_t * f0.F_z,
                         g.s_t * f0.M_x,         g.s_t * f0.M_y1, g.s_t * f0.M_z1,
                         g.s_t * f0.M_y2,        g.s_t * f0.M_z2};
  if constexpr (Model::onset_closure) {
    const beam_local_forces<T> fc = onset_response_of(c, s, k).f;
    f.F_y += g.w_c * fc.F_y, f.F_z += g.w_c * fc.F_z, f.M_x += g.w_c * fc.M_x;
    f.M_y1 += g.w_c * fc.M_y1, f.M_z1 += g.w_c * fc.M_z1;
    f.M_y2 += g.w_c * fc.M_y2, f.M_z2 += g.w_c * fc.M_z2;
  } else {
    (void)s;
  }
  if constexpr (Model::friction) {
    // The face force F_t at lever arm L0 / 2 from each element: the gradient of
    // the spring energy through u (face_displacement_of), as moments on each
    // end and the shear pair that balances them.
    const T h = T(0.5) * c.L0;
    const T mz = h * g.F_t_y, my = h * g.F_t_z;
    f.M_z1 -= mz, f.M_z2 -= mz, f.F_y -= T(2) * mz * k.inv_L;
    f.M_y1 += my, f.M_y2 += my, f.F_z += T(2) * my * k.inv_L;
  }
  world_loads(f, k, force_1, moment_1, moment_2);
}

}  // namespace detail

/// One step of one beam: loads from the two elements' positions x (3 values)
/// and unit quaternions q (x, y, z, w), and the state s advanced.  The single
/// source of the per-beam model: the stages kinematics, damage (with closure)
/// and loads in sequence.  update_beam() and update_beams() are load,
/// beam_step (or its stages), store.  Preconditions: unit quaternions,
/// distinct positions.
template <class Model, class T>
DBM_INLINE beam_step_result<T> beam_step(const beam_constants<T>& c, beam_state<T>& s, const T* x1,
                                         const T* q1, const T* x2, const T* q2) {
  beam_step_result<T> r;
  const detail::beam_kinematics<T> k = detail::kinematics_of(c, x1, q1, x2, q2);
  const load_factors<T> g = detail::damage_stage<Model>(c, s, k, r);
  detail::loads_stage<Model>(c, s, k, g, r.force_1, r.moment_1, r.moment_2);
  return r;
}

/// beam_step for one beam at a time (update_beam, beam_update.hpp): the same
/// stages, with branches where beam_step selects: tilt's small-tilt case
/// (detail::tilt), and the law's stage.  An undamaged beam below its elastic
/// limit gets from the law's stage only constants (undamaged_open_stage, the
/// same bits), so that stage is not evaluated: most beams of a lattice are
/// there most of the time.  Decided in two steps: by far_below_elastic_limit's
/// margin before the openings (which the skipping path then need not form),
/// else by the mixed mode itself (undamaged_below_elastic_limit).  A damaged
/// or broken beam within the same margin (law_idle: most damaged beams after
/// the peak, unloading) runs the law's stage without its law nor the mixed
/// mode, and the law itself branches at its limit and for a broken beam.  In a loop
/// over many beams a branch per beam would stop the vectoriser (there
/// staged_loop<B, W> skips whole blocks); for one beam it is the cheaper path.
/// The openings and the mixed mode are formed inside each branch: where the
/// caller reads only the loads, the skipping branch drops them.  Every
/// output, the intermediate values of r included, has the bits of beam_step's
/// (tests/unit/test_beam_kernel.cpp).
template <class Model, class T>
DBM_INLINE beam_step_result<T> one_beam_step(const beam_constants<T>& c, beam_state<T>& s, const T* x1,
                                             const T* q1, const T* x2, const T* q2) {
  beam_step_result<T> r;
  const detail::beam_kinematics<T> k = detail::kinematics_of<true>(c, x1, q1, x2, q2);
  load_factors<T> g;
  if constexpr (detail::skippable_damage_stage<Model>) {
    if (detail::far_below_elastic_limit<Model>(c, s, k, detail::one_beam_margin<T>())) {
      detail::openings_stage<Model>(c, k, r);
      detail::mixed_stage<Model>(c, r);
      r.undamaged_energy = detail::energy_split(detail::stiffness_of(c), k);  // as law_stage reports it
      g = detail::undamaged_open_stage<Model>(s, k);
    } else if (detail::law_idle<Model>(c, s, k, detail::one_beam_margin<T>())) {
      g = detail::idle_damage_stage<Model>(c, s, k, r);
    } else {
      detail::openings_stage<Model>(c, k, r);
      detail::mixed_stage<Model>(c, r);
      if (detail::undamaged_below_elastic_limit<Model>(s, k, r.mixed)) {
        r.undamaged_energy = detail::energy_split(detail::stiffness_of(c), k);
        g = detail::undamaged_open_stage<Model>(s, k);
      } else {
        g = detail::law_stage<Model, true>(c, s, k, r);
      }
    }
  } else if constexpr (Model::damage && !Model::energy_conjugate) {
    if (detail::law_idle<Model>(c, s, k, detail::one_beam_margin<T>()))
      g = detail::idle_damage_stage<Model>(c, s, k, r);
    else
      g = detail::damage_stage<Model, true>(c, s, k, r);
  } else {
    g = detail::damage_stage<Model, true>(c, s, k, r);
  }
  detail::loads_stage<Model>(c, s, k, g, r.force_1, r.moment_1, r.moment_2);
  return r;
}

/// Elastic energy the beam of constants c and state s stores in the state
/// (x, q) of its elements, consistent with the loads beam_step<Model> returns
/// for that state: (1 - D) times the undamaged energy plus the closure's part
/// when compressed (the Voronoi-face spring and the restored transverse share:
/// the psi of closure.hpp for the default closure), plus with effect::friction
/// the face's spring energy.  Without effect::damage: the undamaged energy.
template <class Model, class T>
T beam_stored_energy(const beam_constants<T>& c, const beam_state<T>& s, const T* x1, const T* q1,
                     const T* x2, const T* q2) {
  const detail::beam_kinematics<T> k = detail::kinematics_of(c, x1, q1, x2, q2);
  const beam_energy<T> e = detail::energy_split(detail::stiffness_of(c), k);
  if constexpr (!Model::damage) {
    return e.total();
  } else {
    const detail::closure_terms<T> cl = detail::closure_of<Model>(c, s, k, T(e.bending + e.torsion));
    T stored = s.one_minus_D * e.total() + cl.energy;
    if constexpr (Model::friction) {
      const detail::face_displacement<T> u = detail::face_displacement_of(c, k);
      stored += detail::friction_energy(T(s.onset_D * detail::friction_stiffness_of(c)), u.y, u.z, s.slip_y, s.slip_z);
    }
    return stored;
  }
}

}  // namespace dbm
