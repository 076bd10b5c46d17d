// dbm — update_beam: the per-beam DBM update for one beam, what a DEM code calls
// once per beam per step (paper section 2.5, fig. 4).  It is the kernel of
// beam_kernel.hpp (beam_step) called for one beam, in the Eigen types of a
// host's loop; update_beams() (beam_arrays.hpp) is the same kernel over arrays
// of beams, with the same bits.
//
// The effects simulated are chosen at compile time with dbm::model<Effects, Rule>:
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
//
// A host that keeps each beam as the kernel's structs saves the conversions
// at every call (docs/performance.md, "update_beam on the kernel's own structs"):
//
//   const auto c = dbm::kernel_constants(beam);  auto s = dbm::kernel_state(beam);   // once
//   const auto out = dbm::update_beam(c, s, e[i], e[j]);                             // per step
#pragma once

#include <dbm/beam_kernel.hpp>

namespace dbm {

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

/// The per-beam DBM update of paper 2.5 (beam_step) on the kernel's own
/// structs: loads on both elements from their states, and the beam's state s
/// advanced.  For a host that keeps each beam as its kernel_constants(beam),
/// formed once at set-up, and its kernel_state(beam): the overload on
/// damaging_beam below forms both at every call (the section's stiffnesses and
/// their divisions among them) and writes the state back.  A broken beam
/// carries no beam load; with closure it is a frictionless contact pair
/// (normal force only).  Preconditions: unit quaternions, distinct positions.
/// No allocation, no exception.  It runs one_beam_step, which skips the
/// damage law's work for a beam below its elastic limit, undamaged, damaged or
/// broken (the same bits as update_beams); inlined into the host's loop, so that the intermediate
/// values a host does not read are not computed.
template <class Model = model<>, class T>
DBM_INLINE beam_update_result<T> update_beam(const beam_constants<T>& c, beam_state<T>& s,
                                             const element_state<T>& e1, const element_state<T>& e2) {
  const beam_step_result<T> k =
      one_beam_step<Model>(c, s, e1.position.data(), e1.orientation.coeffs().data(), e2.position.data(),
                           e2.orientation.coeffs().data());
  beam_update_result<T> r;
  for (int i = 0; i < 3; ++i)
    r.loads.force_1[i] = k.force_1[i], r.loads.moment_1[i] = k.moment_1[i], r.loads.moment_2[i] = k.moment_2[i];
  r.loads.force_2 = -r.loads.force_1;
  r.openings = k.openings;
  r.mixed = k.mixed;
  r.undamaged_energy = k.undamaged_energy;
  return r;
}

/// The same update on a damaging_beam (make_damaging_beam), its state
/// (damage, dissipated energies, the closure's onset, the friction slip)
/// advanced in place.
template <class Model = model<>, class T>
DBM_INLINE beam_update_result<T> update_beam(damaging_beam<T>& beam, const element_state<T>& e1,
                                             const element_state<T>& e2) {
  beam_state<T> s = kernel_state(beam);
  const beam_update_result<T> r = update_beam<Model>(kernel_constants(beam), s, e1, e2);
  store_kernel_state<Model>(beam, s);
  return r;
}

/// Elastic energy the beam stores in the state (e1, e2), consistent with the
/// loads update_beam<Model> returns for its current damage state
/// (beam_stored_energy).
template <class Model = model<>, class T>
T stored_energy(const damaging_beam<T>& beam, const element_state<T>& e1,
                const element_state<T>& e2) {
  return beam_stored_energy<Model>(kernel_constants(beam), kernel_state(beam), e1.position.data(),
                                   e1.orientation.coeffs().data(), e2.position.data(),
                                   e2.orientation.coeffs().data());
}

}  // namespace dbm
