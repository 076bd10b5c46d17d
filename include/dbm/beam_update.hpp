// dbm — the per-beam DBM update: what a DEM code calls once per beam per step
// (paper section 2.5, fig. 4).
//
//   deformation -> undamaged forces -> pseudo modes -> mixed mode -> initiation
//   -> damage -> cut-off -> degraded forces (1 - D) -> closure when compressed
//
// The effects simulated are chosen at compile time with dbm::model<Effects, Rule>:
// an effect that is off is not in the compiled kernel (if constexpr), so a scene
// pays only for what it uses:
//
//   dbm::model<>                                  everything (the paper's DBM)
//   dbm::model<dbm::effect::none>                 elastic Euler-Bernoulli beams
//   dbm::model<dbm::effect::damage>               damage driven by mode I* only
//   dbm::model<dbm::effect::all, dbm::curvilinear::second_order>   another rule
//
// Usage (inside the host code's force loop):
//
//   auto beam = dbm::make_damaging_beam(i, j, e[i], e[j], E0, nu, radius,
//                                       A_voronoi, dbm::make_damage_parameters(Gf, eps, alpha));
//   ...
//   const auto out = dbm::update_beam(beam, e[i], e[j]);   // updates beam.damage
//   force[i] += out.loads.force_1;  torque[i] += out.loads.moment_1;
//   force[j] += out.loads.force_2;  torque[j] += out.loads.moment_2;
#pragma once

#include <dbm/beam.hpp>
#include <dbm/closure.hpp>
#include <dbm/curvilinear.hpp>
#include <dbm/damage_law.hpp>
#include <dbm/error.hpp>
#include <dbm/mixed_mode.hpp>
#include <dbm/pseudo_modes.hpp>

#include <cmath>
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
// Scene effects, used by an integrator (dbm::lattice), ignored by update_beam:
inline constexpr unsigned damping = 1u << 4;  ///< local numerical damping of the element motion
inline constexpr unsigned planar = 1u << 5;   ///< 2D scene: out-of-plane motion locked
/// Per-beam corrective factor F_D in [0, 1] on the damage (paper section 4,
/// Fig. 23): D = F_D D_law.  Not part of `all` (the paper's model of section 2).
inline constexpr unsigned damage_factor = 1u << 6;
/// Closure whose transverse restore engages over a closing depth, from an
/// energy (closure.hpp, closure_depth_factor), instead of the paper's switch at
/// L = L0.  Not part of `all`: an extension, for scenes where the switch pumps
/// energy (docs/model.md, "Closure").
inline constexpr unsigned smooth_closure = 1u << 7;
inline constexpr unsigned known = all | damping | planar | damage_factor | smooth_closure;
}  // namespace effect

/// Compile-time model: which effects, and which curvilinear rule.  Mode II*,
/// torsion and closure only act on damage, so they are off without it.
template <unsigned Effects = effect::all, class CurvilinearRule = curvilinear::default_rule>
struct model {
  static_assert((Effects & ~effect::known) == 0, "dbm::model: unknown effect bit");
  static constexpr unsigned effects = Effects;
  static constexpr bool damage = (Effects & effect::damage) != 0;
  static constexpr bool mode_II = damage && (Effects & effect::mode_II) != 0;
  static constexpr bool torsion = damage && (Effects & effect::torsion) != 0;
  static constexpr bool closure = damage && (Effects & effect::closure) != 0;
  static constexpr bool damage_factor = damage && (Effects & effect::damage_factor) != 0;
  static constexpr bool smooth_closure = closure && (Effects & effect::smooth_closure) != 0;
  /// Closing depth of the transverse restore, in units of delta_e,I (0: the switch).
  static constexpr double closure_depth = smooth_closure ? closure_depth_factor : 0.0;
  static constexpr bool damping = (Effects & effect::damping) != 0;
  static constexpr bool planar = (Effects & effect::planar) != 0;
  using curvilinear_rule = CurvilinearRule;
};

/// Everything a DEM code keeps per beam.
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
};

/// Set up a beam between elements i and j at their current states (rest
/// length = current distance).  Validates every parameter (parameter_error); a
/// snap-back law is reported with the element indices and the smallest
/// admissible G_f_I.
template <class T>
damaging_beam<T> make_damaging_beam(int i, int j, const element_state<T>& e1,
                                    const element_state<T>& e2, const T& E0, const T& nu,
                                    const T& radius, const T& A_voronoi,
                                    const damage_parameters<T>& params,
                                    shear_stiffness_form form = shear_stiffness_form::euler_bernoulli) {
  damaging_beam<T> b;
  b.bond = make_beam_bond(i, j, e1, e2, E0, nu, radius);
  detail::require_positive("A_voronoi", A_voronoi);
  b.A_voronoi = A_voronoi;
  const beam_section<T> s{b.bond.props.L0, radius, E0, nu, A_voronoi};
  try {
    b.modes = make_pseudo_mode_constants(s, params, form);
  } catch (const parameter_error& e) {
    throw parameter_error(e.name(), e.value(), e.admissible(),
                          "(beam " + std::to_string(i) + "-" + std::to_string(j) +
                              "): " + std::string(e.what()));
  }
  return b;
}

/// What one update computed, beyond the loads (for diagnostics and the
/// single-beam check; a host that only needs the loads ignores the rest and the
/// compiler drops it).
template <class T>
struct beam_update_result {
  beam_end_loads<T> loads;             ///< on element 1 and element 2, world frame
  pseudo_mode_openings<T> openings{};  ///< zero when damage is off
  mixed_mode_state<T> mixed{};         ///< zero when damage is off
  beam_energy<T> undamaged_energy{};   ///< stored energy with modulus E0 (zero when damage is off)
};

/// The per-beam DBM update of paper 2.5: loads on both elements from their
/// states, and the beam's damage state advanced.  Preconditions: unit
/// quaternions, distinct positions.  No allocation, no exception.
template <class Model = model<>, class T>
beam_update_result<T> update_beam(damaging_beam<T>& beam, const element_state<T>& e1,
                                  const element_state<T>& e2) {
  using std::abs;
  using V = Eigen::Matrix<T, 3, 1>;
  beam_update_result<T> r;
  const beam_properties<T>& p = beam.bond.props;

  if (beam.damage.broken) {
    // A broken beam is a frictionless contact pair (closure) or nothing: only
    // the chord matters.
    r.loads.force_1 = r.loads.force_2 = r.loads.moment_1 = r.loads.moment_2 = V::Zero();
    if constexpr (Model::closure) {
      const V chord = e2.position - e1.position;
      const T L = chord.norm();
      const T N = closure(beam.damage, p.E0, beam.A_voronoi, p.L0, L).normal_force;
      r.loads.force_1 = (N / L) * chord;  // N < 0 pushes element 1 away from 2
      r.loads.force_2 = -r.loads.force_1;
    }
    return r;
  }

  const beam_deformation<T> d = deformation(beam.bond, e1, e2);
  const beam_local_forces<T> f0 = local_forces(p, d);
  if constexpr (!Model::damage) {
    r.loads = to_world(f0, d);
    return r;
  } else {
    // Pseudo modes (eq 8-10) from the kinematics and the undamaged forces.
    T delta_sb(0), theta_t(0);
    if constexpr (Model::mode_II)
      delta_sb = curvilinear_excess<typename Model::curvilinear_rule>(d.L, d.slopes);
    if constexpr (Model::torsion) theta_t = d.theta_t;
    const T shear_force = abs(f0.F_y) + abs(f0.F_z);
    const T bending_force =
        T(0.5) * (abs(f0.M_y1) + abs(f0.M_y2) + abs(f0.M_z1) + abs(f0.M_z2)) / d.L;
    r.openings = pseudo_modes(beam.modes, d.elongation, delta_sb, theta_t, shear_force, bending_force);
    r.mixed = mixed_mode(beam.modes, r.openings);

    // Damage (eq 2-4), and the energy it dissipates: dD times the undamaged
    // stored energy, split into its axial (I*) and transverse (II*) parts.
    const T omd_before = beam.damage.one_minus_D;
    if constexpr (Model::damage_factor)
      beam.damage = update_damage(beam.damage, r.mixed, beam.damage_factor);
    else
      beam.damage = update_damage(beam.damage, r.mixed);
    const T dD = omd_before - beam.damage.one_minus_D;
    r.undamaged_energy = elastic_energy_split(p, d);
    beam.dissipated_I += dD * r.undamaged_energy.axial;
    beam.dissipated_II += dD * (r.undamaged_energy.bending + r.undamaged_energy.torsion);

    // Degraded forces (eq 1) plus closure when compressed (eq 13-14).
    const T omd = beam.damage.one_minus_D;
    beam_local_forces<T> f = scaled(f0, omd);
    if constexpr (Model::closure) {
      const closure_response<T> c =
          closure(beam.damage, p.E0, beam.A_voronoi, p.L0, d.L,
                  T(Model::closure_depth * beam.modes.delta_e_I),
                  T(r.undamaged_energy.bending + r.undamaged_energy.torsion));
      const T restore = c.transverse_factor;
      f = scaled(f0, omd + restore);
      f.N = omd * f0.N + c.normal_force;
    }
    r.loads = to_world(f, d);
    return r;
  }
}

/// Elastic energy the beam stores in the state (e1, e2), consistent with the
/// loads update_beam<Model> returns for its current damage state: (1 - D) times
/// the undamaged energy, plus the closure's part when compressed (the restored
/// transverse share and the Voronoi-face spring K_closure (L - L0)^2 / 2).
template <class Model = model<>, class T>
T stored_energy(const damaging_beam<T>& beam, const element_state<T>& e1,
                const element_state<T>& e2) {
  const beam_properties<T>& p = beam.bond.props;
  const T omd = Model::damage ? beam.damage.one_minus_D : T(1);
  T closure_spring(0), restore(0);
  if constexpr (Model::closure) {
    const T L = (e2.position - e1.position).norm();
    if (L < p.L0) {
      const T K = closure_stiffness(beam.damage.damage(), p.E0, beam.A_voronoi, p.L0);
      closure_spring = T(0.5) * K * (L - p.L0) * (L - p.L0);
      restore = closure(beam.damage, p.E0, beam.A_voronoi, p.L0, L,
                        T(Model::closure_depth * beam.modes.delta_e_I)).transverse_factor;
    }
  }
  if (beam.damage.broken) return closure_spring;
  const beam_energy<T> e = elastic_energy_split(p, deformation(beam.bond, e1, e2));
  return omd * e.axial + (omd + restore) * (e.bending + e.torsion) + closure_spring;
}

}  // namespace dbm
