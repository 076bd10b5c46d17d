// dbm — the reference lattice integrator (docs/model.md section 8; paper 2.1).
//
// Velocity Verlet for translation and rotation of spherical-inertia elements
// bonded by damaging beams (update_beams over arrays, beam_arrays.hpp), with
// element groups under imposed velocities, reactions, energies, optional local
// numerical damping and a 2D (planar) scene.  Correct first: every example and
// benchmark of dbm runs on it, but a DEM code embedding dbm keeps its own
// integrator and calls update_beam (one beam) or update_beams (arrays of beams).
//
// One step (time t -> t + dt):
//   1. kick:  v += dt/2 F/m,  w += dt/2 T/I                (forces of time t)
//   2. imposed velocities v(t + dt/2) overwrite the prescribed degrees of freedom
//   3. drift: x += dt v,  q = exp(dt w / 2) q, renormalised  (exact exponential)
//   4. forces: every beam (update_beams over blocks of 512, parallel over blocks,
//      vectorised within one; each beam writes its own entries), then
//      per element the sum over its beam ends in a fixed order (parallel over
//      elements): bit-identical for any number of threads, no atomics
//   5. kick with the new forces; prescribed degrees of freedom again imposed
// External work: the supports' reactions times the imposed motion, integrated
// like the beams' own work (see support_work()); with it the energy balance
// holds to the integrator's accuracy (energies::balance()).
// Angular velocities and torques are in the world frame; with spherical
// inertia the rotational equation has no gyroscopic term.
//
// Units: any consistent system; velocities per time unit of that system.
#pragma once

#include <dbm/beam_arrays.hpp>
#include <dbm/beam_loads.hpp>
#include <dbm/beam_update.hpp>
#include <dbm/error.hpp>
#include <dbm/lattice/checkpoint.hpp>
#include <dbm/lattice/contact.hpp>
#include <dbm/lattice/time_step.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <sstream>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace dbm {
namespace lattice {

/// What to do with a beam whose damage law would snap back (docs/model.md section 6): its
/// fracture energy G_f,I* = (A / A_voronoi) G_f,I is below the elastic energy
/// at the peak, which happens to beams on large Voronoi faces and to long beams.
enum class snap_back_policy {
  reject,       ///< throw parameter_error naming the beam (default)
  raise_energy  ///< give that beam the smallest admissible G_f,I plus 1%, and count it
};

/// Material of the beams (one for the whole lattice).
struct material {
  double E0;  ///< micro Young modulus E_mu
  double nu;  ///< micro Poisson ratio nu_mu, in (-1, 0.5)
  damage_parameters<double> damage;
  shear_stiffness_form shear_form = shear_stiffness_form::euler_bernoulli;
  snap_back_policy snap_back = snap_back_policy::reject;
  /// Coulomb coefficient mu of every face (effect::friction, friction.hpp);
  /// != 0 needs a model with effect::friction.
  double friction = 0;
};

/// What may differ from the material for one beam (paper section 4: the
/// weakened beams at a notch corner, the corrective factor F_D near the loaded
/// edges).
struct beam_damage {
  damage_parameters<double> damage;  ///< G_f,I, eps_e,I, alpha of this beam
  double factor = 1;                 ///< F_D in [0, 1]; != 1 needs effect::damage_factor
};

/// Per-beam parameters: called once per beam of the specimen, in its order, at
/// set-up (beam index, the material's parameters) -> that beam's.
using beam_damage_map = std::function<beam_damage(int beam, const beam_damage& material_default)>;

/// Degrees of freedom of an element, world frame.
enum class dof : int { x = 0, y = 1, z = 2, rx = 3, ry = 4, rz = 5 };

/// Energies of the lattice (energy unit of the system).  balance() is zero for
/// an exact integration: what went in (external work) is kinetic, stored,
/// dissipated by damage or by numerical damping.
struct energies {
  double kinetic = 0, elastic = 0, dissipated = 0, damping = 0, external_work = 0;
  double initial = 0;  ///< kinetic + elastic at construction
  /// dissipated split by the deformation whose energy the damage released:
  /// the beams' dissipated_I (dD times the undamaged axial energy, mode I*'s
  /// elongation) and dissipated_II (dD times the bending, shear and torsion
  /// energy, the deformations of mode II*).
  double dissipated_mode_I = 0, dissipated_mode_II = 0;
  /// Dissipated by the faces' Coulomb friction (effect::friction), not by damage.
  double friction = 0;
  /// Stored by the contacts of unbonded elements (integrator::enable_contacts).
  double contact = 0;
  /// With integrator::set_dissipation_split(true) (split true): dissipated again,
  /// by what was released (axial; bending and shear; torsion) and by eq 12's
  /// weights (the mode I* and II* terms of G~_f at the mixity of each beam's
  /// step, G~_f,I / G~_f and G~_f,II / G~_f of its dD psi_0). Booked from the
  /// start of the split on; zero otherwise.
  struct split {
    bool on = false;
    double axial = 0, bending_shear = 0, torsion = 0;  ///< by what was released
    double eq12_mode_I = 0, eq12_mode_II = 0;         ///< by eq 12's weights
    double total() const { return axial + bending_shear + torsion; }
  } dissipation_split;
  double balance() const {
    return kinetic + elastic + contact + dissipated + friction + damping - external_work - initial;
  }
  /// |balance()| over the energy supplied so far (external work plus the
  /// initial energy), 0 before any: the measure every example reports (its
  /// largest value over a run; a run above 2% broke its balance).
  double balance_error() const {
    const double supplied = external_work + initial;
    return supplied > 0 ? std::abs(balance()) / supplied : 0.0;
  }
};

/// The largest energy-balance error a run may have for its results to count
/// (docs/verification.md, "Energy balance").
inline constexpr double balance_tolerance = 0.02;
/// Whether a run whose largest balance error was max_energy_error counts.
inline bool balance_holds(double max_energy_error) { return max_energy_error <= balance_tolerance; }

template <class T>
using vec3 = Eigen::Matrix<T, 3, 1>;

namespace detail {
/// Whether a specimen type has element radii (contacts need them).
template <class S, class = void>
struct has_radius : std::false_type {};
template <class S>
struct has_radius<S, std::void_t<decltype(double(std::declval<const S&>().radius[0]))>> : std::true_type {};
}  // namespace detail

/// The lattice and its integrator.  Model: the compile-time effects
/// (dbm::model<Effects, Rule>; effect::damping and effect::planar act here).
/// T: the scalar of the elements (positions, orientations, velocities, the
/// gathered loads) and of the energy accounts; B: the beams' (their
/// constants, state, kernel and per-beam loads), T by default.  integrator<
/// double, Model, float> is the mixed precision of docs/accuracy-cost.md: each
/// beam's chord is formed in double and rounded to float once, the kernel runs
/// in float, and the loads are summed per element in double.
template <class T, class Model = model<>, class B = T>
class integrator {
  static_assert(sizeof(B) <= sizeof(T), "integrator: the beams' scalar B is wider than the elements' T");

public:
  using scalar = T;
  using beam_scalar = B;
  using model_type = Model;

  /// Builds elements and beams from a specimen (anything with position, mass,
  /// inertia, radius and beams{i, j, A_voronoi, radius}, e.g.
  /// dbm::lattice::specimen).  dt = dt_ratio * dt_crit.  Throws parameter_error
  /// for an empty lattice, an element with no beam, dt_ratio outside (0, 1),
  /// bad masses or inertias, and any invalid beam (snap-back included).
  /// per_beam, when given, sets each beam's damage parameters and F_D
  /// (beam_damage_map); they are validated like the material's.
  template <class Specimen>
  integrator(const Specimen& s, const material& m, double dt_ratio = 0.1,
             const beam_damage_map& per_beam = {}) {
    const int n = static_cast<int>(s.position.size());
    if (n < 2) throw parameter_error("elements", n, ">= 2", "is too small a lattice");
    if (s.mass.size() != s.position.size() || s.inertia.size() != s.position.size())
      throw parameter_error("mass/inertia size", double(s.mass.size()),
                            "== number of elements (" + std::to_string(n) + ")");
    dbm::detail::require_open_interval("dt_ratio", dt_ratio, 0.0, 1.0);
    dt_ratio_ = dt_ratio;
    E0_ = m.E0;
    nu_ = m.nu;
    friction_mu_ = m.friction;
    require_friction_coefficient(m.friction);
    if (m.friction != 0.0 && !Model::friction)
      throw parameter_error("friction coefficient mu", m.friction,
                            "0 (the model has no effect::friction, which would ignore it)");
    position_.resize(n);
    velocity_.assign(n, vec3<T>::Zero());
    omega_.assign(n, vec3<T>::Zero());
    force_.assign(n, vec3<T>::Zero());
    torque_.assign(n, vec3<T>::Zero());
    orientation_.assign(n, Eigen::Quaternion<T>::Identity());
    inv_mass_.resize(n);
    inv_inertia_.resize(n);
    mass_.resize(n);
    inertia_.resize(n);
    fixed_mask_.assign(n, 0);
    for (int i = 0; i < n; ++i) {
      dbm::detail::require_positive("mass", s.mass[i]);
      dbm::detail::require_positive("inertia", s.inertia[i]);
      position_[i] = s.position[i].template cast<T>();
      mass_[i] = T(s.mass[i]);
      inertia_[i] = T(s.inertia[i]);
      inv_mass_[i] = T(1) / mass_[i];
      inv_inertia_[i] = T(1) / inertia_[i];
    }
    if constexpr (detail::has_radius<Specimen>::value)
      if (s.radius.size() == s.position.size())
        for (int i = 0; i < n; ++i) radius_.push_back(T(s.radius[i]));
    const auto params = make_damage_parameters(B(m.damage.G_f_I), B(m.damage.eps_e_I),
                                               B(m.damage.alpha));
    beams_.reserve(s.beams.size());
    std::vector<int> degree(n, 0);
    const beam_damage material_default{m.damage, 1.0};
    for (const auto& b : s.beams) {
      if (b.i < 0 || b.j < 0 || b.i >= n || b.j >= n || b.i == b.j)
        throw parameter_error("beam element index", double(b.i == b.j ? b.i : std::max(b.i, b.j)),
                              "distinct indices in [0, " + std::to_string(n - 1) + "]");
      damage_parameters<B> p = params;
      double factor = 1;
      if (per_beam) {
        const int k = beam_count();
        const beam_damage own = per_beam(k, material_default);
        const std::string who = "beam " + std::to_string(k) + " ";
        if (!(own.factor >= 0.0 && own.factor <= 1.0))
          throw parameter_error(who + "damage factor F_D", own.factor, "[0, 1]");
        if (own.factor != 1.0 && !Model::damage_factor)
          throw parameter_error(who + "damage factor F_D", own.factor,
                                "1 (the model has no effect::damage_factor, which would ignore it)");
        p = make_damage_parameters(B(own.damage.G_f_I), B(own.damage.eps_e_I), B(own.damage.alpha));
        factor = own.factor;
      }
      if (m.snap_back == snap_back_policy::raise_energy) {
        const beam_section<B> sec{B((s.position[b.j] - s.position[b.i]).norm()), B(b.radius),
                                  B(m.E0), B(m.nu), B(b.A_voronoi)};
        const double G_min = minimum_fracture_energy(sec, p, m.shear_form);
        if (!(double(p.G_f_I) > G_min)) {
          p.G_f_I = B(1.01 * G_min);
          ++raised_beams_;
        }
      }
      const auto e = pair_states(b.i, b.j);
      beams_.push_back(make_damaging_beam(b.i, b.j, e.first, e.second, B(m.E0), B(m.nu),
                                          B(b.radius), B(b.A_voronoi), p, m.shear_form));
      beams_.back().damage_factor = B(factor);
      set_friction_coefficient(beams_.back(), m.friction);
      ++degree[b.i];
      ++degree[b.j];
    }
    for (int i = 0; i < n; ++i)
      if (degree[i] == 0)
        throw parameter_error("element " + std::to_string(i) + " beams", 0.0, ">= 1",
                              "has no beam (a free element would fly away)");
    arrays_.reserve(beams_.size());
    for (const auto& b : beams_) arrays_.push_back(b);
    // Per element, its beam ends in increasing beam order: the fixed order of
    // the gather (determinism does not depend on the thread count).
    ends_ = make_element_ends(arrays_, n);
    out_.resize(beams_.size());
    dt_crit_ = T(critical_time_step(beams_, mass_, inertia_, m.E0, m.nu, Model::closure));
    dt_ = T(dt_ratio) * dt_crit_;
    compute_forces();
    const energies e0 = energy();
    initial_energy_ = e0.kinetic + e0.elastic;
  }

  // ---- boundary conditions ------------------------------------------------------

  /// A named group of elements; returns its id.  Throws for an empty group or
  /// an index out of range.
  int add_group(std::string name, std::vector<int> elements) {
    if (elements.empty())
      throw parameter_error("group '" + name + "' size", 0.0, ">= 1", "has no element");
    for (int e : elements)
      if (e < 0 || e >= element_count())
        throw parameter_error("group '" + name + "' element", e,
                              "[0, " + std::to_string(element_count() - 1) + "]");
    groups_.push_back(group{std::move(name), std::move(elements), {}, {}, {}});
    return static_cast<int>(groups_.size()) - 1;
  }

  /// Impose the velocity v(t) on one degree of freedom of every element of group
  /// g (evaluated once per step at mid-step).  A later call for the same
  /// degree of freedom of an element replaces the earlier one.
  void impose_velocity(int g, dof d, std::function<double(double)> v) {
    check_group(g);
    auto& gr = groups_[g];
    gr.velocity[static_cast<int>(d)] = std::move(v);
    for (int e : gr.elements) {
      prescribed_.erase(std::remove_if(prescribed_.begin(), prescribed_.end(),
                                       [&](const prescribed_dof& p) {
                                         return p.element == e && p.d == static_cast<int>(d);
                                       }),
                        prescribed_.end());
      prescribed_.push_back({e, static_cast<int>(d), g});
      fixed_mask_[e] |= static_cast<unsigned char>(1u << static_cast<int>(d));
    }
    std::sort(prescribed_.begin(), prescribed_.end(), [](const auto& a, const auto& b) {
      return a.element != b.element ? a.element < b.element : a.d < b.d;
    });
  }
  void impose_velocity(int g, dof d, double v) {
    impose_velocity(g, d, [v](double) { return v; });
  }
  /// Clamp: zero velocity on all six degrees of freedom.
  void clamp(int g) {
    for (int d = 0; d < 6; ++d) impose_velocity(g, static_cast<dof>(d), 0.0);
  }
  /// Local (Cundall) damping coefficient c in [0, 1): each free component of the
  /// force is reduced by c |F| in the direction of the velocity.  Only with
  /// effect::damping in the model.
  void set_damping(double c) {
    static_assert(Model::damping, "set_damping needs dbm::effect::damping in the model");
    if (!(c >= 0.0 && c < 1.0)) throw parameter_error("damping", c, "[0, 1)");
    damping_ = T(c);
  }

  // ---- contacts of unbonded elements (docs/model.md section 8.7) -------------------

  /// Switches on the contact of elements that share no beam (contact.hpp): a
  /// Verlet list over a cell grid, k_n = E_mu pi r_c^2 / (r_i + r_j);
  /// frictionless, or with effect::friction and mu > 0 the faces' Coulomb law
  /// at the contact point (k_t = k_n / (2 (1 + nu))).  Before the first step
  /// only (it changes dt: each element's rows of the time step's bound get
  /// o.neighbours less its beams contacts at the stiffest partner and the
  /// lightest mass and inertia, and dt = dt_ratio x the new dt_crit).  Needs the element radii
  /// (a specimen with `radius`).  Off, the step does not touch them.  A
  /// restart enables them on the new integrator, then calls load_checkpoint.
  void enable_contacts(const contact_options& o = {}) {
    if (steps_ != 0) throw parameter_error("contacts enabled at step", double(steps_), "0 (before the first step)");
    if (radius_.size() != position_.size())
      throw parameter_error("element radii", double(radius_.size()),
                            "one per element (contacts need the specimen's radius)");
    dbm::detail::require_positive("contact skin", o.skin);
    if (o.neighbours < 0) throw parameter_error("contact neighbours", double(o.neighbours), ">= 0");
    if (!std::isfinite(o.r_mu)) throw parameter_error("contact r_mu", o.r_mu, "finite");
    double r_mu = o.r_mu, r_mean = 0;
    for (T r : radius_) r_mean += double(r) / double(radius_.size());
    if (!(r_mu > 0)) {
      r_mu = 0;
      for (const auto& b : beams_)
        r_mu += double(b.bond.props.radius) / (0.5 * (double(radius_[b.bond.i]) + double(radius_[b.bond.j])));
      r_mu /= double(beams_.size());
    }
    const double k_factor = contact_stiffness_factor(E0_, r_mu);
    std::vector<std::pair<int, int>> bonds;
    bonds.reserve(beams_.size());
    for (const auto& b : beams_) bonds.emplace_back(b.bond.i, b.bond.j);
    // The initial energy loses the old contacts' springs, gains the new ones'.
    const double before = contacts_ ? contacts_->energy(position_) : 0.0;
    contacts_ = std::make_unique<contact_list<T>>(radius_, bonds, T(o.skin * r_mean), T(k_factor));
    contact_r_mu_ = r_mu;
    const bool friction = Model::friction && friction_mu_ > 0;
    const double kt_over_kn = 1 / (2 * (1 + nu_));
    if (friction) contacts_->set_friction(T(friction_mu_), T(kt_over_kn));
    double r_max = 0, m_min = std::numeric_limits<double>::infinity(), I_min = m_min;
    for (int i = 0; i < element_count(); ++i) {
      r_max = std::max(r_max, double(radius_[i])), m_min = std::min(m_min, double(mass_[i]));
      I_min = std::min(I_min, double(inertia_[i]));
    }
    // An element touches at most o.neighbours others; those it is bonded to
    // act through their beams, already in the bound (and at least as stiff:
    // the closure's face), so at most o.neighbours - (its beams) are contacts.
    // Gershgorin rows of one contact at the stiffest partner: the normal spring
    // on the translations; with friction the tangential one too, with its lever
    // arms (at most the radii) coupling translations and rotations.
    std::vector<double> rows(position_.size()), rows_r(friction ? position_.size() : 0);
    for (int i = 0; i < element_count(); ++i) {
      const double k = k_factor * (double(radius_[i]) + r_max), m = double(mass_[i]), I = double(inertia_[i]);
      const double kt = friction ? kt_over_kn * k : 0, a = double(radius_[i]);
      const int contacts = std::max(0, o.neighbours - (ends_.offset[i + 1] - ends_.offset[i]));
      rows[i] = contacts * ((k + kt) / m + (k + kt) / std::sqrt(m * m_min) + kt * a / std::sqrt(m * I) +
                            kt * r_max / std::sqrt(m * I_min));
      if (friction)
        rows_r[i] = contacts * (kt * a * a / I + kt * a * r_max / std::sqrt(I * I_min) + kt * a / std::sqrt(I * m) +
                                kt * a / std::sqrt(I * m_min));
    }
    dt_crit_ = T(critical_time_step(beams_, mass_, inertia_, E0_, nu_, Model::closure, rows, rows_r));
    dt_ = T(dt_ratio_) * dt_crit_;
    // The beams' gather again from their last loads (a call before may have
    // added other contacts), then the contacts (no sliding at set-up).
    gather_phase();
    contact_phase(T(0));
    initial_energy_ += contacts_->energy(position_) - before;
  }
  bool contacts_enabled() const { return bool(contacts_); }
  /// The contact list (null when off): its pairs, rebuild count, stiffness.
  const contact_list<T>* contacts() const { return contacts_.get(); }
  /// The contacts' r_mu (contact_options::r_mu, or the beams' own).
  double contact_r_mu() const { return contact_r_mu_; }
  /// The pairs in overlap now (0 when off).
  int contact_count() const { return contacts_ ? contacts_->stats(position_).count : 0; }
  /// The largest overlap now over the mean element radius (0 when off or none).
  double largest_contact_overlap() const { return contacts_ ? contacts_->stats(position_).largest_overlap : 0.0; }

  // ---- time stepping --------------------------------------------------------------

  void step() {
    const T h = T(0.5) * dt_;
    const double t_mid = time_ + 0.5 * double(dt_);
    evaluate_group_velocities(t_mid);
    support_work(true);
    kick(h);
    impose();
    drift();
    for (auto& gr : groups_)
      for (int d = 0; d < 6; ++d)
        if (gr.velocity[d]) gr.displacement[d] += double(dt_) * gr.current[d];
    compute_forces();
    kick(h);
    impose();
    support_work(false);
    time_ += double(dt_);
    ++steps_;
    if (checkpoint_every_ > 0 && steps_ % checkpoint_every_ == 0) {
      save_checkpoint(checkpoint_path_, checkpoint_extension_);
      checkpoint_step_ = steps_;
    }
  }

  // ---- checkpoint and restart -------------------------------------------------

  /// Format version of the checkpoint files this build writes and reads
  /// (checkpoint.hpp: the file's framing and checks).
  static constexpr std::uint32_t checkpoint_version = checkpoint::version;

  /// The caller's own state in a checkpoint (a driver's curve so far, its
  /// loading program's phase): appended to every file this integrator writes
  /// (set_checkpoint) and handed back by load_checkpoint, so that a driver
  /// restarts with the lattice at the same step.
  using checkpoint_writer = std::function<void(checkpoint::writer&)>;
  /// Reads what the checkpoint_writer wrote; gets a reader over exactly those
  /// bytes, whose reads past their end throw dbm::io_error naming the file; it
  /// throws dbm::io_error itself (checkpoint::about(path) + why) to refuse them.
  using checkpoint_reader = std::function<void(checkpoint::reader&, const std::string& path)>;

  /// Writes the state (elements, beams' damage, step, time, energies, the
  /// dissipation split's booking, group motions), then the caller's state
  /// (extension, may be empty) to path: to path + ".tmp", then renamed, so an
  /// interruption never leaves a truncated file.  The lattice itself (specimen,
  /// material, groups and their imposed velocities, dt) is not in the file:
  /// restart by building the same integrator and calling load_checkpoint; a
  /// fingerprint of the lattice and dt refuses a checkpoint of another one.  A
  /// 64-bit checksum covers it all.
  void save_checkpoint(const std::string& path, const checkpoint_writer& extension = {}) const {
    sync_beams();
    checkpoint::writer w;
    w.value(scalar_tag());
    w.value(std::uint64_t(element_count()));
    w.value(std::uint64_t(beam_count()));
    w.value(std::uint64_t(group_count()));
    w.value(fingerprint());
    w.value(std::int64_t(steps_));
    for (double v : {time_, external_work_, damping_work_, initial_energy_}) w.value(v);
    w.value(std::uint8_t(split_.on));
    for (double v : {split_.axial, split_.bending_shear, split_.torsion, split_.eq12_mode_I, split_.eq12_mode_II})
      w.value(v);
    for (const auto* a : {&position_, &velocity_, &omega_, &force_, &torque_})
      for (const auto& v : *a) w.raw(v.data(), 3 * sizeof(T));
    for (const auto& q : orientation_) w.raw(q.coeffs().data(), 4 * sizeof(T));
    // Each beam's state, field by field of the kernel's field list (beam_kernel.hpp).
    for (std::size_t k = 0; k < beams_.size(); ++k) {
      const beam_state<B> st = arrays_.state(k);
      for_each_field(st, [&](const char*, const B& v) { w.value(v); });
    }
    for (const auto& g : groups_) {
      w.raw(g.current.data(), sizeof g.current);
      w.raw(g.displacement.data(), sizeof g.displacement);
    }
    // The contacts' state that is not derived: their tangential springs (friction).
    const auto slips = contacts_ ? contacts_->slips() : decltype(contacts_->slips()){};
    w.value(std::uint64_t(slips.size()));
    for (const auto& e : slips) {
      w.value(std::int32_t(e.first.first)), w.value(std::int32_t(e.first.second));
      w.raw(e.second.data(), 3 * sizeof(T));
    }
    w.value(contacts_ ? contacts_->dissipated_friction() : 0.0);
    // The caller's part, framed by its size.
    checkpoint::writer ext;
    if (extension) extension(ext);
    w.value(std::uint64_t(ext.bytes.size()));
    w.bytes += ext.bytes;
    checkpoint::write_file(path, w.bytes);
  }

  /// Restores a state written by save_checkpoint into this integrator, which must
  /// be built like the one that wrote it (the dissipation split set alike).
  /// Refuses (dbm::io_error, naming the file and saying why) a file of another
  /// format version or scalar type, of another lattice, truncated, or corrupted
  /// (checksum), and, with a reader for the caller's part, a file without one;
  /// the integrator's state is unchanged then.  extension reads the caller's
  /// part before the integrator's state is restored, so that its refusal leaves
  /// the integrator as it was too.
  void load_checkpoint(const std::string& path, const checkpoint_reader& extension = {}) {
    // The file's own checks first (checkpoint.hpp), then whether it is this lattice's.
    const std::string payload = checkpoint::read_file(path);
    const std::string about = checkpoint::about(path);
    const std::size_t fixed = payload_size(), slip_size = 8 + 3 * sizeof(T);
    if (payload.size() < 4 + 4 * 8)
      throw dbm::io_error(about + "has a payload of " + std::to_string(payload.size()) +
                          " bytes, shorter than its header");
    checkpoint::reader r{payload};
    const auto scalar_size = r.value<std::uint32_t>();
    const auto ne = r.value<std::uint64_t>(), nb = r.value<std::uint64_t>(), ng = r.value<std::uint64_t>(),
               fp = r.value<std::uint64_t>();
    // The lattice's part, then the contacts' (a count, the springs, their
    // dissipation), then the caller's: at least fixed + 3 x 8 bytes.
    if (payload.size() < fixed + 24 || scalar_size != scalar_tag() || ne != std::uint64_t(element_count()) ||
        nb != std::uint64_t(beam_count()) || ng != std::uint64_t(group_count()) || fp != fingerprint())
      throw dbm::io_error(about + "is of another lattice, scalar type, time step or group set (" +
                          std::to_string(ne) + " elements, " + std::to_string(nb) + " beams, " +
                          std::to_string(ng) + " groups, " + std::to_string(scalar_size % 256) + "-byte scalars" +
                          (scalar_size >= 256 ? ", " + std::to_string(scalar_size / 256) + "-byte beams" : "") + ")");
    checkpoint::reader c{payload, fixed, about};
    const auto slip_count = c.value<std::uint64_t>();
    if (slip_count > (payload.size() - fixed - 24) / slip_size)
      throw dbm::io_error(about + "holds " + std::to_string(slip_count) + " contact springs in " +
                          std::to_string(payload.size()) + " bytes");
    std::vector<std::pair<std::pair<int, int>, vec3<T>>> slips(static_cast<std::size_t>(slip_count));
    for (auto& e : slips) {
      e.first.first = c.value<std::int32_t>(), e.first.second = c.value<std::int32_t>();
      c.raw(e.second.data(), 3 * sizeof(T));
    }
    const double contact_friction = c.value<double>();
    const std::size_t own = c.at;
    if ((!slips.empty() || contact_friction != 0) && !(contacts_ && contacts_->friction()))
      throw dbm::io_error(about + "holds the friction state of contacts (" + std::to_string(slips.size()) +
                          " springs), which this integrator has " + (contacts_ ? "without friction" : "off"));
    checkpoint::reader tail{payload, own};
    const auto ext_size = tail.value<std::uint64_t>();
    if (ext_size != payload.size() - own - 8)
      throw dbm::io_error(about + "has a caller's part of " + std::to_string(ext_size) + " bytes in " +
                          std::to_string(payload.size() - own - 8));
    if (extension) {
      if (ext_size == 0) throw dbm::io_error(about + "holds the lattice only, not the state of a run to continue");
      const std::string ext = payload.substr(own + 8);
      checkpoint::reader er{ext, 0, about};
      extension(er, path);
    }
    // Read in the order written; nothing is restored before the split's flag is checked.
    const auto steps = r.value<std::int64_t>();
    double clocks[4];  // time, external work, damping work, initial energy
    for (double& v : clocks) v = r.value<double>();
    if (bool(r.value<std::uint8_t>()) != split_.on)
      throw dbm::io_error(about + "was written with the dissipation split " + (split_.on ? "off" : "on") +
                          "; set_dissipation_split(" + (split_.on ? "false" : "true") + ") before loading it");
    steps_ = long(steps);
    time_ = clocks[0], external_work_ = clocks[1], damping_work_ = clocks[2], initial_energy_ = clocks[3];
    for (double* v : {&split_.axial, &split_.bending_shear, &split_.torsion, &split_.eq12_mode_I,
                      &split_.eq12_mode_II})
      *v = r.value<double>();
    for (auto* a : {&position_, &velocity_, &omega_, &force_, &torque_})
      for (auto& v : *a) r.raw(v.data(), 3 * sizeof(T));
    for (auto& q : orientation_) r.raw(q.coeffs().data(), 4 * sizeof(T));
    // Every beam's state is overwritten in both copies: nothing to synchronise.
    for (std::size_t k = 0; k < beams_.size(); ++k) {
      beam_state<B> st;
      for_each_field(st, [&](const char*, B& v) { v = r.value<B>(); });
      arrays_.set_state(k, st);
      set_kernel_state(beams_[k], st);
    }
    beams_stale_ = false;
    // The contact list is derived state: built anew at the restored positions
    // (the forces count only the pairs in overlap, so the bits do not depend on it).
    if (contacts_) contacts_->rebuild(position_);
    if (split_.on) omd_before_.assign(arrays_.one_minus_D.begin(), arrays_.one_minus_D.end());
    for (auto& g : groups_) {
      r.raw(g.current.data(), sizeof g.current);
      r.raw(g.displacement.data(), sizeof g.displacement);
    }
    if (contacts_ && !contacts_->set_slips(slips, contact_friction))
      throw dbm::io_error(about + "holds contact springs of pairs that are not within reach here");
    checkpoint_step_ = steps_;
  }

  /// Save a checkpoint to path every k steps (k = 0: never).  When a run then
  /// meets a NaN, the error names this file and its step: the last finite state.
  /// extension: the caller's state, in every file (save_checkpoint).
  void set_checkpoint(const std::string& path, long every, checkpoint_writer extension = {}) {
    if (every < 0) throw parameter_error("checkpoint every", double(every), ">= 0");
    checkpoint_path_ = path;
    checkpoint_every_ = every;
    checkpoint_extension_ = std::move(extension);
  }

  void run(long n) {
    for (long k = 0; k < n; ++k) step();
  }

  // ---- measurements --------------------------------------------------------------

  /// Force (first three) and moment about the origin (last three) that the
  /// supports apply to group g, i.e. minus the beams' loads on its elements.
  Eigen::Matrix<double, 6, 1> reaction(int g) const {
    check_group(g);
    Eigen::Matrix<double, 6, 1> r = Eigen::Matrix<double, 6, 1>::Zero();
    for (int e : groups_[g].elements) {
      const vec3<double> F = -force_[e].template cast<double>();
      r.template head<3>() += F;
      r.template tail<3>() +=
          -torque_[e].template cast<double>() + position_[e].template cast<double>().cross(F);
    }
    return r;
  }

  /// Imposed displacement (or rotation) of group g along d since the start.
  double imposed_displacement(int g, dof d) const {
    check_group(g);
    return groups_[g].displacement[static_cast<int>(d)];
  }

  energies energy() const {
    energies e;
    const int n = element_count(), nb = beam_count();
    double kin = 0, el = 0, dis_I = 0, dis_II = 0, fric = 0;
    sync_beams();
    for (int i = 0; i < n; ++i)
      kin += 0.5 * (double(mass_[i]) * velocity_[i].template cast<double>().squaredNorm() +
                    double(inertia_[i]) * omega_[i].template cast<double>().squaredNorm());
    for (int b = 0; b < nb; ++b) {
      const auto& beam = beams_[b];
      const auto st = pair_states(beam.bond.i, beam.bond.j);
      el += double(stored_energy<Model>(beam, st.first, st.second));
      dis_I += double(beam.dissipated_I);
      dis_II += double(beam.dissipated_II);
      fric += double(beam.dissipated_friction);
    }
    e.kinetic = kin;
    e.elastic = el;
    e.dissipated = dis_I + dis_II;
    e.dissipated_mode_I = dis_I;
    e.dissipated_mode_II = dis_II;
    e.friction = fric + (contacts_ ? contacts_->dissipated_friction() : 0.0);
    e.contact = contacts_ ? contacts_->energy(position_) : 0.0;
    e.dissipation_split = split_;
    e.damping = damping_work_;
    e.external_work = external_work_;
    e.initial = initial_energy_;
    return e;
  }

  int element_count() const { return static_cast<int>(position_.size()); }
  int beam_count() const { return static_cast<int>(beams_.size()); }
  int group_count() const { return static_cast<int>(groups_.size()); }
  const std::string& group_name(int g) const { return groups_.at(g).name; }
  const std::vector<int>& group_elements(int g) const { return groups_.at(g).elements; }
  double time() const { return time_; }
  long steps() const { return steps_; }
  T dt() const { return dt_; }
  T dt_crit() const { return dt_crit_; }
  /// Memory of the per-beam data, bytes per beam: the arrays the step works on
  /// (beam_arrays, beam_load_arrays), the set-up copy (damaging_beam) and the two
  /// gather entries.
  static constexpr std::size_t bytes_per_beam() {
    return step_bytes_per_beam() + sizeof(damaging_beam<B>);
  }
  /// The part of bytes_per_beam() a step reads and writes: state, constants,
  /// outputs and gather entries (the set-up copy is not touched by a step, nor
  /// the damage factors without effect::damage_factor, nor the closure's onset
  /// state without the default closure, nor friction's constants and state
  /// without effect::friction).
  static constexpr std::size_t step_bytes_per_beam() {
    return beam_arrays<B>::bytes_per_beam() - (Model::damage_factor ? 0 : sizeof(B)) -
           (Model::onset_closure ? 0 : beam_state<B>::onset_count * sizeof(B)) -
           (Model::friction ? 0 : (1 + beam_state<B>::friction_count) * sizeof(B)) +
           beam_load_arrays<B>::bytes_per_beam() + 2 * sizeof(int);
  }
  /// Memory of the per-element data, bytes per element: position, velocity,
  /// angular velocity, force, torque, orientation, mass, inertia and their
  /// inverses, the support mask and the gather offset.
  static constexpr std::size_t bytes_per_element() {
    return 5 * sizeof(vec3<T>) + sizeof(Eigen::Quaternion<T>) + 4 * sizeof(T) + 1 + sizeof(int);
  }

  /// Books, from now on and while on, the dissipated energy split by what was
  /// released and by eq 12's weights (energies::dissipation_split): after each
  /// beam loop, every beam whose D grew is evaluated once more (update_beam on
  /// a copy, the same element states) for its undamaged energy by part and its
  /// mixed mode. A diagnostic: serial, about one one-beam update per damaging
  /// beam and step; it changes no result (tested bit for bit); its booking is
  /// kept in checkpoints. Without effect::damage nothing is dissipated.
  void set_dissipation_split(bool on) {
    split_.on = on;
    if (on) omd_before_.assign(arrays_.one_minus_D.begin(), arrays_.one_minus_D.end());
  }

  /// Beams whose fracture energy was raised by snap_back_policy::raise_energy.
  int raised_beams() const { return raised_beams_; }
  int broken_count() const {
    int k = 0;
    for (B b : arrays_.broken) k += b != B(0);
    return k;
  }

  /// Share of the blocks of `block` consecutive beams (the beam loop's vector
  /// width: 8 doubles or 16 floats with AVX-512, 4 or 8 with AVX2) in which
  /// every beam is undamaged, unbroken and open to at most `fraction` of its
  /// mixed-mode elastic limit (eq 2): the blocks that a skip of the damage law
  /// and the closure could leave out in this state.  An upper bound of what a
  /// skip gets: it must decide before the opening is computed, from a cheaper
  /// bound.  A diagnostic: one update_beam per beam, on copies; the state is
  /// not changed.  Without effect::damage every block is elastic (1).
  double elastic_block_share(double fraction, int block) const {
    if (!(fraction >= 0)) throw parameter_error("elastic block fraction", fraction, ">= 0");
    if (block < 1) throw parameter_error("elastic block size", double(block), ">= 1");
    const int nb = beam_count();
    if (nb == 0) return 1.0;
    if constexpr (!Model::damage) return 1.0;
    sync_beams();
    int blocks = 0, elastic = 0;
    for (int first = 0; first < nb; first += block, ++blocks) {
      bool all = true;
      for (int k = first; k < std::min(nb, first + block) && all; ++k) {
        damaging_beam<B> copy = beams_[std::size_t(k)];
        all = copy.damage.one_minus_D == B(1) && !copy.damage.broken;
        if (!all) break;  // damaged: no need for its opening
        const auto st = pair_states(copy.bond.i, copy.bond.j);
        const auto r = update_beam<Model>(copy, st.first, st.second);
        all = double(r.mixed.opening) <= fraction * double(r.mixed.elastic_limit);
      }
      elastic += all;
    }
    return double(elastic) / double(blocks);
  }

  /// The beams with their current damage state (copied from the arrays the
  /// step works on when they changed since the last call).
  const std::vector<damaging_beam<B>>& beams() const {
    sync_beams();
    return beams_;
  }
  const std::vector<vec3<T>>& positions() const { return position_; }
  const std::vector<vec3<T>>& velocities() const { return velocity_; }
  const std::vector<Eigen::Quaternion<T>>& orientations() const { return orientation_; }
  const std::vector<vec3<T>>& forces() const { return force_; }
  const std::vector<vec3<T>>& torques() const { return torque_; }
  const std::vector<T>& masses() const { return mass_; }

  /// Rigidly move the whole lattice (tests, set-up): x -> R x + c, q -> R q,
  /// velocities rotated; forces recomputed (beam damage may change only if the
  /// motion is not rigid).
  void transform(const Eigen::Quaternion<T>& R, const vec3<T>& c) {
    for (int i = 0; i < element_count(); ++i) {
      position_[i] = R * position_[i] + c;
      orientation_[i] = R * orientation_[i];
      velocity_[i] = R * velocity_[i];
      omega_[i] = R * omega_[i];
    }
    compute_forces();
  }
  /// Loops shorter than this run on one thread: for small lattices the cost of
  /// waking the threads exceeds the work.  Results do not depend on it.
  void set_parallel_threshold(int n) { parallel_threshold_ = std::max(0, n); }

  /// Set an element's velocity and angular velocity (tests, initial conditions).
  /// The kinetic energy this injects counts as external work.
  void set_velocity(int i, const vec3<T>& v, const vec3<T>& w) {
    external_work_ += kinetic_change(i, v, w);
    velocity_.at(i) = v;
    omega_.at(i) = w;
  }

private:
  struct group {
    std::string name;
    std::vector<int> elements;
    std::array<std::function<double(double)>, 6> velocity;  ///< empty: not imposed
    std::array<double, 6> current{};       ///< velocity of the current step
    std::array<double, 6> displacement{};  ///< integral of the imposed velocity
  };
  /// One imposed degree of freedom of one element (the latest group wins).
  struct prescribed_dof {
    int element, d, group;
  };

  /// The element states of the pair (i, j) as the beams read them, in B:
  /// element i at the origin and j at the chord x_j - x_i formed in T and
  /// rounded to B once, as update_beams forms it (element_arrays; the kernel
  /// reads only the chord).  With B = T the same bits as the states themselves.
  std::pair<element_state<B>, element_state<B>> pair_states(int i, int j) const {
    return {element_state<B>{Eigen::Matrix<B, 3, 1>::Zero(), orientation_[i].template cast<B>()},
            element_state<B>{(position_[j] - position_[i]).template cast<B>(), orientation_[j].template cast<B>()}};
  }
  /// The checkpoint's scalar field: sizeof(T), plus 256 sizeof(B) when the
  /// beams' scalar differs (files of integrator<T> keep their format).
  static constexpr std::uint32_t scalar_tag() {
    return std::uint32_t(sizeof(T) + (std::is_same_v<B, T> ? 0 : 256 * sizeof(B)));
  }

  void check_group(int g) const {
    if (g < 0 || g >= group_count())
      throw parameter_error("group", g, "[0, " + std::to_string(group_count() - 1) + "]");
  }

  void evaluate_group_velocities(double t) {
    for (auto& gr : groups_)
      for (int d = 0; d < 6; ++d)
        if (gr.velocity[d]) gr.current[d] = gr.velocity[d](t);
  }

  /// exp(dt w / 2) (dbm::rotation_increment).
  Eigen::Quaternion<T> rotation_increment(const vec3<T>& w) const { return dbm::rotation_increment(w, dt_); }

  void kick(T h) {
    const int n = element_count();
    double damping_power = 0;
#pragma omp parallel for schedule(static) reduction(+ : damping_power) if (n >= parallel_threshold_)
    for (int i = 0; i < n; ++i) {
      vec3<T> F = force_[i], M = torque_[i];
      if constexpr (Model::damping) {
        // Cundall's local damping: F_k -= c |F_k| sign(v_k), per free component.
        const unsigned fixed = fixed_mask_[i];
        for (int k = 0; k < 3; ++k) {
          if (fixed & (1u << k)) F[k] = T(0);
          if (fixed & (8u << k)) M[k] = T(0);
          const T dF = damping_ * std::abs(F[k]) * sign(velocity_[i][k]);
          const T dM = damping_ * std::abs(M[k]) * sign(omega_[i][k]);
          F[k] -= dF;
          M[k] -= dM;
          damping_power += double(dF) * double(velocity_[i][k]) + double(dM) * double(omega_[i][k]);
        }
      }
      velocity_[i] += (h * inv_mass_[i]) * F;
      omega_[i] += (h * inv_inertia_[i]) * M;
      if constexpr (Model::planar) {
        // The plate lies in the y-z plane: no x motion, rotation about x only.
        velocity_[i].x() = T(0);
        omega_[i].y() = T(0);
        omega_[i].z() = T(0);
      }
    }
    damping_work_ += damping_power * double(h);
  }

  static T sign(T v) { return v > T(0) ? T(1) : (v < T(0) ? T(-1) : T(0)); }

  /// Overwrite the prescribed degrees of freedom with the imposed velocities.
  void impose() {
    for (const auto& p : prescribed_) velocity_of(p) = T(groups_[p.group].current[p.d]);
  }

  /// A prescribed degree of freedom's velocity (or angular velocity) component.
  T& velocity_of(const prescribed_dof& p) { return p.d < 3 ? velocity_[p.element][p.d] : omega_[p.element][p.d - 3]; }

  /// The supports' work, exact for the scheme.  A prescribed degree of freedom
  /// of mass m moves at v_{n+1/2} over step n; at time t_n the support applies
  /// R_n = m (v_{n+1/2} - v_{n-1/2}) / dt - F_n, F_n the beams' load on it, and
  /// its work over a step is the trapezoid dt (R_n + R_{n+1}) v_{n+1/2} / 2,
  /// the same rule by which the beams' work on the free elements enters the
  /// velocity Verlet energy.  Booked per time level t_n as
  ///   m (v_{n+1/2}^2 - v_{n-1/2}^2) / 2 - dt F_n v_{n+1/2} / 2  (start of step n)
  ///   - dt F_n v_{n-1/2} / 2                                     (end of step n - 1)
  /// so that between steps the work is complete up to the current time.  Not
  /// the kinetic energy of the velocity resets, which also counts the kicks'
  /// h^2 F^2 / (2 m) per reset and undercounts the supports' work
  /// (docs/verification.md, "Energy balance").
  void support_work(bool start) {
    const double h = 0.5 * double(dt_);
    double w = 0;
    for (const auto& p : prescribed_) {
      const double v = groups_[p.group].current[p.d];
      const double F = p.d < 3 ? double(force_[p.element][p.d]) : double(torque_[p.element][p.d - 3]);
      if (start) {
        const double v_old = double(velocity_of(p));
        const double m = p.d < 3 ? double(mass_[p.element]) : double(inertia_[p.element]);
        w += 0.5 * m * (v * v - v_old * v_old);
      }
      w -= h * F * v;
    }
    external_work_ += w;
  }

  double kinetic_change(int i, const vec3<T>& v, const vec3<T>& w) const {
    return 0.5 * (double(mass_.at(i)) * (v.template cast<double>().squaredNorm() -
                                        velocity_[i].template cast<double>().squaredNorm()) +
                  double(inertia_[i]) * (w.template cast<double>().squaredNorm() -
                                         omega_[i].template cast<double>().squaredNorm()));
  }

public:
  // ---- the phases of a step, public for benchmarks (bench/bench_lattice.cpp) --
  // step() is: kick, impose, drift, beam_phase, gather_phase, kick, impose.
  // Called on their own they do not advance the state consistently.

  /// The beam loop: every beam's loads and damage from the element states.
  void beam_phase() {
    const int nb = beam_count();
    // update_beams() over blocks, vectorised within a block.
    const T* X = position_.front().data();
    const T* Q = orientation_.front().coeffs().data();
    constexpr int block = 512;
    const int blocks = (nb + block - 1) / block;
#pragma omp parallel for schedule(static) if (nb >= parallel_threshold_)
    for (int k = 0; k < blocks; ++k)
      update_beams<Model>(arrays_, std::size_t(k) * block, std::min<std::size_t>(nb, std::size_t(k + 1) * block),
                          X, Q, out_);
    if constexpr (Model::damage) beams_stale_ = true;
  }

  /// The gather: each element sums its beam ends in a fixed order; a
  /// non-finite sum stops the run (numerical_error).
  void gather_phase() {
    const int n = element_count();
    bool finite = true;
#pragma omp parallel for schedule(static) reduction(&& : finite) if (n >= parallel_threshold_)
    for (int i = 0; i < n; ++i) {
      T F[3], M[3];  // the beams' loads (B) summed in T
      element_loads(ends_, i, out_, F, M);
      force_[i] = vec3<T>(F[0], F[1], F[2]);
      torque_[i] = vec3<T>(M[0], M[1], M[2]);
      // A NaN anywhere upstream (positions, orientations, a beam) reaches the
      // element sums: one check per element and step, no branch in the beam loop.
      finite = finite && force_[i].allFinite() && torque_[i].allFinite();
    }
    if (!finite) report_non_finite();
  }

  /// The element update of a step without the forces: both half kicks, the
  /// imposed velocities and the drift.
  void element_phase() {
    const T h = T(0.5) * dt_;
    kick(h);
    impose();
    drift();
    kick(h);
    impose();
  }

private:
  void compute_forces() {
    if constexpr (Model::damage)
      if (split_.on) std::copy(arrays_.one_minus_D.begin(), arrays_.one_minus_D.end(), omd_before_.begin());
    beam_phase();
    if constexpr (Model::damage)
      if (split_.on) book_dissipation_split();
    gather_phase();
    if (contacts_) contact_phase(dt_);
  }

  /// The contacts of unbonded elements, added to the beams' gather; dt: the
  /// step just taken (its sliding, with friction).
  void contact_phase(T dt) {
    contacts_->update(position_, parallel_threshold_);
    contacts_->compute(position_, velocity_, omega_, dt, parallel_threshold_);
    if (!contacts_->add_forces(force_, torque_, parallel_threshold_)) {
      int e = 0;
      while (e + 1 < element_count() && force_[e].allFinite() && torque_[e].allFinite()) ++e;
      std::ostringstream os;
      os.precision(17);
      os << "dbm: non-finite contact force at step " << steps_ + 1 << " (time " << time_ << "): element " << e
         << " (position " << position_[e].transpose() << ")";
      throw numerical_error(os.str(), steps_ + 1, e, -1);
    }
  }

  /// The split of this step's dissipation (set_dissipation_split): the kernel
  /// booked dD psi_0 per beam; here psi_0 by part and the mixed mode of the same
  /// kinematics, from the one-beam entry point of the same kernel.
  void book_dissipation_split() {
    const int nb = beam_count();
    for (int k = 0; k < nb; ++k) {
      const double dD = double(omd_before_[std::size_t(k)]) - double(arrays_.one_minus_D[std::size_t(k)]);
      if (!(dD > 0)) continue;
      damaging_beam<B> copy = beams_[std::size_t(k)];  // its constants; the state is not read for these
      const auto st = pair_states(copy.bond.i, copy.bond.j);
      const auto r = update_beam<Model>(copy, st.first, st.second);
      const double axial = double(r.undamaged_energy.axial), bending = double(r.undamaged_energy.bending),
                   torsion = double(r.undamaged_energy.torsion), G = double(r.mixed.fracture_energy);
      split_.axial += dD * axial;
      split_.bending_shear += dD * bending;
      split_.torsion += dD * torsion;
      // eq 12's weights applied to the whole undamaged energy released.
      const double released = dD * (axial + bending + torsion);
      const double w_I = G > 0 ? double(r.mixed.fracture_energy_I) / G : 1.0;
      split_.eq12_mode_I += released * w_I;
      split_.eq12_mode_II += released * (1 - w_I);
    }
  }

  void drift() {
    const int n = element_count();
#pragma omp parallel for schedule(static) if (n >= parallel_threshold_)
    for (int i = 0; i < n; ++i) {
      position_[i] += dt_ * velocity_[i];
      orientation_[i] = rotation_increment(omega_[i]) * orientation_[i];
      orientation_[i].normalize();
    }
  }

  /// Copies the damage state of the arrays into beams_ if it changed.
  void sync_beams() const {
    if (!beams_stale_) return;
    for (std::size_t k = 0; k < beams_.size(); ++k) arrays_.get_state(k, beams_[k]);
    beams_stale_ = false;
  }

  /// Finds where the first non-finite value is and throws numerical_error.
  [[noreturn]] void report_non_finite() const {
    int e = 0;
    while (e < element_count() && force_[e].allFinite() && torque_[e].allFinite()) ++e;
    int beam = -1;
    for (int k = ends_.offset[e]; k < ends_.offset[e + 1] && beam < 0; ++k) {
      const int b = ends_.ends[k] >> 1;
      const vec3<B> f(out_.fx[b], out_.fy[b], out_.fz[b]), m1(out_.m1x[b], out_.m1y[b], out_.m1z[b]),
          m2(out_.m2x[b], out_.m2y[b], out_.m2z[b]);
      if (!(f.allFinite() && m1.allFinite() && m2.allFinite())) beam = b;
    }
    std::ostringstream os;
    os.precision(17);
    os << "dbm: non-finite load at step " << steps_ + 1 << " (time " << time_ << "): element " << e
       << " (position " << position_[e].transpose() << ", velocity " << velocity_[e].transpose() << ")";
    if (beam >= 0)
      os << ", beam " << beam << " (elements " << beams_[beam].bond.i << "-" << beams_[beam].bond.j
         << ", 1 - D = " << arrays_.one_minus_D[beam] << ")";
    if (checkpoint_every_ > 0 && checkpoint_step_ >= 0)
      os << "; last finite state: checkpoint '" << checkpoint_path_ << "' at step " << checkpoint_step_;
    else
      os << "; no checkpoint was kept (set_checkpoint(path, every) keeps the last finite state)";
    throw numerical_error(os.str(), steps_ + 1, e, beam);
  }

  std::size_t payload_size() const {
    const std::size_t n = std::size_t(element_count()), nb = std::size_t(beam_count());
    return 4 + 4 * 8 + 8 + 4 * 8 + 1 + 5 * 8 + n * (15 + 4) * sizeof(T) + nb * beam_state<B>::count * sizeof(B) +
           std::size_t(group_count()) * 12 * sizeof(double);
  }
  /// The lattice a checkpoint belongs to: topology, rest geometry, moduli, masses, dt.
  std::uint64_t fingerprint() const {
    checkpoint::writer w;
    w.value(dt_);
    for (const auto& m : mass_) w.value(m);
    // Every beam's indices and every constant of the kernel's field list.
    for (const auto& x : beams_) {
      w.value(x.bond.i), w.value(x.bond.j);
      const beam_constants<B> c = kernel_constants(x);
      for_each_field(c, [&](const char*, const B& v) { w.value(v); });
    }
    return checkpoint::checksum(w.bytes.data(), w.bytes.size());
  }

  std::vector<vec3<T>> position_, velocity_, omega_, force_, torque_;
  std::vector<Eigen::Quaternion<T>> orientation_;
  std::vector<T> mass_, inertia_, inv_mass_, inv_inertia_;
  // Set-up data of every beam (rest geometry, constants) and, synchronised on
  // demand (sync_beams), its damage state; the step works on arrays_.
  mutable std::vector<damaging_beam<B>> beams_;
  beam_arrays<B> arrays_;
  mutable bool beams_stale_ = false;
  beam_load_arrays<B> out_;
  element_ends ends_;  ///< per element, its beam ends in a fixed order (the gather's)
  std::vector<group> groups_;
  std::vector<prescribed_dof> prescribed_;
  std::vector<unsigned char> fixed_mask_;  ///< per element, bit d: degree of freedom d imposed
  T dt_{0}, dt_crit_{0}, damping_{0};
  double time_ = 0, external_work_ = 0, damping_work_ = 0, initial_energy_ = 0;
  long steps_ = 0;
  std::string checkpoint_path_;
  long checkpoint_every_ = 0, checkpoint_step_ = -1;
  checkpoint_writer checkpoint_extension_;
  int parallel_threshold_ = 2048;
  int raised_beams_ = 0;
  double dt_ratio_ = 0.1, E0_ = 0, nu_ = 0, contact_r_mu_ = 0, friction_mu_ = 0;
  std::vector<T> radius_;                            ///< element radii, when the specimen has them
  std::unique_ptr<contact_list<T>> contacts_;        ///< null: contacts off
  energies::split split_;        ///< set_dissipation_split's booking
  std::vector<B> omd_before_;     ///< 1 - D before the beam loop, while the split is on
};

}  // namespace lattice
}  // namespace dbm
