// The specimen tests of paper section 3 on the cylinder (70 mm long, radius
// 35 mm, axis z): set-up, end groups, stress and strain, loading programs and
// the quantities the paper reads off the curves.  The example programs
// (cylinder_tension, convergence, tension_compression, cylinder_compression)
// are command lines over it, and tests/unit/test_cylinder_tests.cpp runs the
// same code.  Needs the specimen builder (voro++, CMake target dbm::specimen)
// and nothing of the examples' command line.
//
// Set-up: the elements within one minimum distance (end_depth of them) of each
// end face form the end groups ("bottom", "top").  They move axially at -+ speed / 2, so that the
// elongation rate is `speed`.  Free ends (paper Fig. 14 left, frictionless
// plates): only the axial velocity is imposed.  Clamped ends (Fig. 14 right):
// the lateral velocities and the three rotations are held at zero as well.
//
// Measurements: stress = mean axial reaction of the two ends / section area
// (tension positive); strain = imposed elongation / distance between the mean
// heights of the two end groups; G_f = area under the stress-displacement curve
// of the tensile part (paper 3.2, Table 4), the work per unit section.
#pragma once

#include <dbm/lattice.hpp>
#include <dbm/lattice/specimen.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

namespace dbm {
namespace verify {

/// Damage, both pseudo modes, closure (the paper's model).
using with_closure = dbm::model<dbm::effect::all>;
/// The same without the unilateral effect (paper 3.3, Fig. 13 "without closure").
using without_closure = dbm::model<dbm::effect::damage | dbm::effect::mode_II | dbm::effect::torsion>;

enum class end_condition { free, clamped };

inline end_condition parse_end_condition(const std::string& s) {
  if (s == "free") return end_condition::free;
  if (s == "clamped") return end_condition::clamped;
  throw std::invalid_argument("--ends must be 'free' or 'clamped', not '" + s + "'");
}
inline const char* to_string(end_condition e) { return e == end_condition::free ? "free" : "clamped"; }

enum class loading_program {
  tension,                   ///< monotonic elongation to complete failure (Fig. 7)
  compression,               ///< monotonic shortening past the peak (Fig. 16)
  tension_unload_compression ///< tension past the peak, then reversed into compression (Fig. 13)
};
/// Why a run ended: its program's own end, or a limit that came first.
enum class stop_reason {
  complete_failure,    ///< tension: the stress below failure_fraction of the peak past twice its strain
  softening_reached,   ///< compression: |stress| down to compression_end_fraction of the peak
  compressive_target,  ///< tension-unload-compression: -compress_to x the tensile peak reached
  max_strain,          ///< |strain| reached max_strain first
  max_steps            ///< the step budget of the travel to max_strain ran out first
};
inline const char* to_string(stop_reason r) {
  switch (r) {
    case stop_reason::complete_failure: return "complete_failure";
    case stop_reason::softening_reached: return "softening_reached";
    case stop_reason::compressive_target: return "compressive_target";
    case stop_reason::max_strain: return "max_strain";
    default: return "max_steps";
  }
}

inline const char* to_string(loading_program p) {
  switch (p) {
    case loading_program::tension: return "tension";
    case loading_program::compression: return "compression";
    default: return "tension_unload_compression";
  }
}

struct cylinder_test_options {
  // Specimen (paper 3.2).
  int elements = 600;
  std::uint64_t seed = 1;
  double radius = 0.035, length = 0.070;
  // Micro parameters: elastic ones calibrated for this lattice (docs/calibration.md),
  // damage ones the paper's (3.2).
  double E_mu = 100.3e9, r_mu = 0.4286, nu_mu = 0.3;
  double G_f = 50, eps_e = 8e-5, alpha = 8;
  double dt_ratio = 0.1;
  double damping = 0;  ///< local numerical damping (only with effect::damping in the model)
  /// Coulomb coefficient mu of the closed faces (lattice::material::friction;
  /// != 0 needs a Model with effect::friction).
  double friction = 0;
  /// Keep the state on disk every checkpoint_every steps (0: never): the
  /// lattice's and the run's (the curve so far, the loading program's phase),
  /// so that restart_path can continue from it; a NaN's error names it.
  std::string checkpoint_path;
  long checkpoint_every = 0;
  /// Continue the run from this checkpoint (written with checkpoint_every > 0
  /// by a run of the same options and lattice; empty: start from rest).  The
  /// run then goes on bit for bit as the uninterrupted one (tested).
  std::string restart_path;
  // Loading.
  loading_program program = loading_program::tension;
  end_condition ends = end_condition::free;
  double speed = 1.6e-3;  ///< elongation (or shortening) rate of the specimen, m/s (paper: 1.6e-3)
  /// The end groups: the elements within this many minimum distances of each end
  /// face (1: one layer).  Thicker groups move where the driven part meets the
  /// free lattice (the localisation test of docs/verification.md, section 1).
  double end_depth = 1;
  double max_strain = 2e-3;  ///< |strain| at which the run stops if it has not ended otherwise
  /// Tension: complete failure when the stress is below this fraction of the peak,
  /// past twice the peak strain.
  double failure_fraction = 0.01;
  /// Compression: the run ends when |stress| is below this fraction of the compressive
  /// peak, past the peak (the paper's curves stop in the softening).  Going on would
  /// record the collapse of the broken specimen, whose impacts give spikes of stress
  /// above the real peak (measured: 70 MPa spikes after a 35 MPa peak).
  double compression_end_fraction = 0.3;
  /// Tension-unload-compression: the elongation reverses when the post-peak stress
  /// has fallen to this fraction of the peak ...
  double unload_fraction = 0.5;
  /// ... and the run ends when the compressive stress reaches this multiple of the
  /// tensile peak, or at a strain of -max_strain.
  double compress_to = 2.0;
  /// The reversal of the end velocity is a linear ramp over this time (s): an
  /// instantaneous jump would send a stress wave through the specimen.
  double reversal_ramp_s = 2e-5;
  /// Non-damageable end layers (docs/verification.md, "Where the band forms"): > 0
  /// gives each beam the damage factor F_D = 0 where its midpoint lies within the
  /// end groups' depth of an end face, rising as a smoothstep to 1 over this
  /// length (m) beyond; 0 (default): F_D = 1 everywhere.  Needs a Model with
  /// effect::damage_factor.
  double protected_ends = 0;
  /// Contact between elements that share no beam (integrator::enable_contacts,
  /// docs/model.md section 8.7).  Off, the overlaps of such pairs are still
  /// measured at every curve point (curve_point::contacts, contact_overlap).
  bool contacts = false;
  lattice::contact_options contact{};
  /// Book the dissipation split by what was released and by eq 12's weights
  /// (integrator::set_dissipation_split; in every curve point's energies).
  bool dissipation_split = false;
  /// > 0: at every curve point, the share of 8-beam blocks whose beams are all
  /// undamaged and open to at most this fraction of their elastic limit
  /// (integrator::elastic_block_share; a serial diagnostic, one update_beam
  /// per beam and point); 0: off.
  double elastic_block_fraction = 0;
  long samples = 2000;  ///< about this many points of the curve per max_strain
  /// Damage snapshots past the peak, at these fractions of the peak stress
  /// (paper Fig. 8 points a-c); one more at the end (point d).
  std::vector<double> snapshot_fractions{0.95, 0.6, 0.25};
};

/// One point of the measured curve.
struct curve_point {
  long step = 0;
  double time = 0, strain = 0, stress = 0, displacement = 0;
  int broken = 0;
  int leg = 0;  ///< 0: first loading, 1: after the reversal
  /// Mid-length extensometer: the change of the distance between the mean heights
  /// of the elements within one minimum distance of z = L/4 and of z = 3L/4, over
  /// that distance at the start (the strain of the middle half, away from the ends).
  double extensometer_strain = 0;
  /// integrator::elastic_block_share at this point (-1: not asked for,
  /// cylinder_test_options::elastic_block_fraction = 0).
  double elastic_block_share = -1;
  /// Pairs of elements sharing no beam that overlap, and the largest overlap
  /// over the mean element radius (with or without contacts).
  int contacts = 0;
  double contact_overlap = 0;
  lattice::energies energy;
};

/// Damage of every beam at one instant (beam order of the specimen).
struct damage_snapshot {
  std::string label;
  long step = 0;
  double strain = 0, stress = 0;
  std::vector<float> D;
  std::vector<unsigned char> broken;
};

/// A least-squares slope of stress against strain over part of the curve, and
/// how many points it used (0: not measured; the slope is 0 then).
struct slope_fit {
  double slope = 0;
  int points = 0;
};

struct cylinder_test_result {
  int elements = 0, beams = 0, raised_beams = 0;
  double coordination = 0, min_distance = 0, section_area = 0, gauge = 0;
  double dt = 0, dt_crit = 0, wall_s = 0;
  long steps = 0;
  double peak_stress = 0, peak_strain = 0;                          ///< tensile peak
  double peak_extensometer_strain = 0;  ///< the extensometer's strain at the tensile peak
  double peak_compressive_stress = 0, peak_compressive_strain = 0;  ///< magnitudes
  double Gf = 0;  ///< J/m^2: area under the tensile stress-displacement curve
  /// tension: complete failure reached; compression: the softening end reached;
  /// tension-unload-compression: the compressive target or -max_strain reached.
  bool completed = false;
  stop_reason stopped = stop_reason::max_steps;  ///< why the run ended
  double reversal_strain = 0, reversal_stress = 0;
  slope_fit E_initial, E_unloading, E_compression;  ///< Fig. 13 stiffnesses (Pa)
  /// Largest energy-balance error over the run's samples
  /// (lattice::energies::balance_error: kinetic + elastic + dissipated +
  /// damping against the supports' work): energy the run created or lost.  Above
  /// lattice::balance_tolerance the run's results do not count.
  double max_energy_error = 0;
  /// Tension-unload-compression: the strain where the stress first falls to
  /// zero after the reversal (linear between the two samples around it; NaN
  /// if it never does).  Without friction a damage model unloads towards the
  /// origin; a residual strain is what friction locks in (docs/model.md 7.1).
  double residual_strain = std::numeric_limits<double>::quiet_NaN();
  long restart_step = -1;  ///< the checkpoint's step this run continued from (-1: from rest)
  /// The largest overlap of an unbonded pair over the run, in mean element
  /// radii, and the overlapping pairs at the first leg's peak.
  double largest_contact_overlap = 0;
  int contacts_at_peak = 0;
  double contact_overlap_at_peak = 0;
  bool balance_holds() const { return lattice::balance_holds(max_energy_error); }
  std::vector<curve_point> curve;
  std::vector<damage_snapshot> snapshots;
  /// Reference midpoint of every beam (for plots of the damage pattern).
  std::vector<Eigen::Vector3d> beam_midpoint;
};

/// Observer of a run: does nothing.  An observer has start() called once,
/// sample() for each point of the curve and snapshot() for each damage
/// snapshot, with the lattice; discard_snapshots() voids the snapshots so far;
/// on a restart, resume() gets, after start(), the result so far (its curve
/// and snapshots), which the observer has not seen (an observer without
/// resume() cannot restart: refused).
/// (The Carpiuc runs, carpiuc_test.hpp, call the same three with their own
/// point and stage types.)
struct no_observer {
  template <class Lattice>
  void start(const Lattice&, const lattice::specimen&) {}
  template <class Lattice, class Point>
  void sample(const Lattice&, const Point&) {}
  template <class Lattice, class Snapshot>
  void snapshot(const Lattice&, const Snapshot&) {}
  /// The snapshots so far were not past the real peak: forget them.
  void discard_snapshots() {}
  template <class Lattice, class Result>
  void resume(const Lattice&, const Result&) {}
};

namespace detail {

inline slope_fit fit_slope(const std::vector<curve_point>& c, int leg, double s_lo, double s_hi,
                           bool before_peak_only, double peak_strain) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& p : c) {
    if (p.leg != leg || p.stress < s_lo || p.stress > s_hi) continue;
    if (before_peak_only && p.strain > peak_strain) continue;
    n += 1, sx += p.strain, sy += p.stress, sxx += p.strain * p.strain, sxy += p.strain * p.stress;
  }
  slope_fit f;
  const double den = n * sxx - sx * sx;
  if (n >= 3 && den > 0) f.slope = (n * sxy - sx * sy) / den, f.points = int(n);
  return f;
}

inline void validate(const cylinder_test_options& o) {
  using dbm::detail::require_positive;
  require_positive("elements", double(o.elements));
  require_positive("speed", o.speed);
  require_positive("max_strain", o.max_strain);
  require_positive("samples", double(o.samples));
  if (!(o.failure_fraction > 0 && o.failure_fraction < 1))
    throw parameter_error("failure_fraction", o.failure_fraction, "(0, 1)");
  if (!(o.compression_end_fraction > 0 && o.compression_end_fraction < 1))
    throw parameter_error("compression_end_fraction", o.compression_end_fraction, "(0, 1)");
  if (!(o.unload_fraction > 0 && o.unload_fraction <= 1))
    throw parameter_error("unload_fraction", o.unload_fraction, "(0, 1]");
  require_positive("compress_to", o.compress_to);
  if (!(o.reversal_ramp_s >= 0)) throw parameter_error("reversal_ramp_s", o.reversal_ramp_s, ">= 0");
  if (!(o.protected_ends >= 0)) throw parameter_error("protected_ends", o.protected_ends, ">= 0 (m)");
  if (!(o.elastic_block_fraction >= 0))
    throw parameter_error("elastic_block_fraction", o.elastic_block_fraction, ">= 0 (0: off)");
  for (double f : o.snapshot_fractions)
    if (!(f > 0 && f < 1)) throw parameter_error("snapshot fraction", f, "(0, 1)");
}

template <class O, class = void>
struct can_resume : std::false_type {};
template <class O>
struct can_resume<O, std::void_t<decltype(std::declval<O&>().resume(0, cylinder_test_result{}))>>
    : std::true_type {};

/// What a checkpoint must have been written with to continue this run: every
/// option that changes the run, and the model, as "name = value" lines (values
/// to 17 digits).  The lattice, dt and scalar type are the integrator's check.
template <class Model>
std::string run_identity(const cylinder_test_options& o) {
  std::string t;
  auto add = [&t](const char* name, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    t += std::string(name) + " = " + buf + "\n";
  };
  add("elements", o.elements), add("seed", double(o.seed)), add("radius", o.radius), add("length", o.length);
  add("E_mu", o.E_mu), add("r_mu", o.r_mu), add("nu_mu", o.nu_mu), add("G_f", o.G_f), add("eps_e", o.eps_e);
  add("alpha", o.alpha), add("dt_ratio", o.dt_ratio), add("damping", o.damping);
  t += std::string("program = ") + to_string(o.program) + "\nends = " + to_string(o.ends) + "\n";
  add("speed", o.speed);
  add("end_depth", o.end_depth), add("max_strain", o.max_strain), add("failure_fraction", o.failure_fraction);
  add("compression_end_fraction", o.compression_end_fraction), add("unload_fraction", o.unload_fraction);
  add("compress_to", o.compress_to), add("reversal_ramp_s", o.reversal_ramp_s);
  add("protected_ends", o.protected_ends), add("dissipation_split", o.dissipation_split);
  add("contacts", o.contacts), add("contact skin", o.contact.skin), add("contact r_mu", o.contact.r_mu);
  add("contact neighbours", o.contact.neighbours);
  add("elastic_block_fraction", o.elastic_block_fraction);
  add("samples", double(o.samples));
  for (double f : o.snapshot_fractions) add("snapshot_fraction", f);
  add("model effects", double(Model::effects));
  t += std::string("curvilinear rule = ") + typeid(typename Model::curvilinear_rule).name() + "\n";
  return t;
}

/// The first line where two identities differ, as "written with A; this run has B".
inline std::string identity_difference(const std::string& written, const std::string& now) {
  std::size_t a = 0, b = 0;
  while (a < written.size() || b < now.size()) {
    const std::size_t ea = std::min(written.find('\n', a), written.size());
    const std::size_t eb = std::min(now.find('\n', b), now.size());
    const std::string la = written.substr(a, ea - a), lb = now.substr(b, eb - b);
    if (la != lb)
      return "was written with " + (la.empty() ? std::string("nothing") : "'" + la + "'") + "; this run has " +
             (lb.empty() ? std::string("nothing") : "'" + lb + "'");
    a = ea + 1, b = eb + 1;
  }
  return {};
}

/// The run's own state between two samples, in a checkpoint: the result so far
/// (scalars, curve, snapshots), the loading program's phase.
struct run_state {
  cylinder_test_result* r;
  std::size_t* next_snapshot;
  int* leg;
  double *last_u, *last_stress, *rate, *rate_before, *t_reversal;
  double wall_before;  ///< wall time of the run before its restart (s)

  void write(lattice::checkpoint::writer& w, const std::string& identity, double wall_s) const {
    w.text(identity);
    w.value(std::uint64_t(*next_snapshot)), w.value(std::int32_t(*leg));
    for (double v : {*last_u, *last_stress, *rate, *rate_before, *t_reversal, wall_s})
      w.value(v);
    for (double v : {r->peak_stress, r->peak_strain, r->peak_extensometer_strain, r->peak_compressive_stress,
                     r->peak_compressive_strain, r->Gf, r->reversal_strain, r->reversal_stress,
                     r->max_energy_error, r->largest_contact_overlap, r->contact_overlap_at_peak})
      w.value(v);
    w.value(std::int32_t(r->contacts_at_peak));
    w.values(r->curve);
    w.value(std::uint64_t(r->snapshots.size()));
    for (const auto& d : r->snapshots) {
      w.text(d.label);
      w.value(std::int64_t(d.step)), w.value(d.strain), w.value(d.stress);
      w.values(d.D), w.values(d.broken);
    }
  }

  void read(lattice::checkpoint::reader& in, const std::string& path, const std::string& identity) {
    const std::string written = in.text();
    if (written != identity)
      throw dbm::io_error(lattice::checkpoint::about(path) + "is of another run: it " +
                          identity_difference(written, identity));
    *next_snapshot = std::size_t(in.value<std::uint64_t>());
    *leg = in.value<std::int32_t>();
    for (double* v : {last_u, last_stress, rate, rate_before, t_reversal, &wall_before}) *v = in.value<double>();
    for (double* v : {&r->peak_stress, &r->peak_strain, &r->peak_extensometer_strain, &r->peak_compressive_stress,
                      &r->peak_compressive_strain, &r->Gf, &r->reversal_strain, &r->reversal_stress,
                      &r->max_energy_error, &r->largest_contact_overlap, &r->contact_overlap_at_peak})
      *v = in.value<double>();
    r->contacts_at_peak = in.value<std::int32_t>();
    r->curve = in.values<curve_point>();
    const auto n = in.value<std::uint64_t>();
    r->snapshots.clear();
    for (std::uint64_t k = 0; k < n; ++k) {
      damage_snapshot d;
      d.label = in.text();
      d.step = long(in.value<std::int64_t>()), d.strain = in.value<double>(), d.stress = in.value<double>();
      d.D = in.values<float>(), d.broken = in.values<unsigned char>();
      r->snapshots.push_back(std::move(d));
    }
    if (!in.done()) throw dbm::io_error(lattice::checkpoint::about(path) + "has bytes after the run's state");
  }
};

}  // namespace detail

/// The specimen of a test (seeded Voronoi cylinder, paper 3.2).
inline lattice::specimen build_cylinder(const cylinder_test_options& o) {
  lattice::specimen_options so;
  so.seed = o.seed;
  so.elements = o.elements;
  so.r_mu = o.r_mu;
  return lattice::build_specimen(lattice::cylinder{o.radius, o.length}, so);
}

/// Runs one test on the lattice of specimen s (built from o by build_cylinder).
/// Beams whose damage law would snap back get the smallest admissible fracture
/// energy plus 1% (snap_back_policy::raise_energy; counted in raised_beams).
/// T: the integrator's scalar type (double; float for the accuracy-cost study);
/// B: the beams' (T; float with double elements: the mixed precision).
template <class Model, class Observer = no_observer, class T = double, class B = T>
cylinder_test_result run_cylinder_test(const cylinder_test_options& o, const lattice::specimen& s,
                                       Observer&& obs = Observer{}) {
  namespace lt = dbm::lattice;
  detail::validate(o);
  const auto start = std::chrono::steady_clock::now();
  lt::material m{o.E_mu, o.nu_mu, dbm::make_damage_parameters(o.G_f, o.eps_e, o.alpha)};
  m.snap_back = lt::snap_back_policy::raise_energy;
  m.friction = o.friction;
  // Per-beam energies and damage factors, when the specimen's fracture-energy
  // scaling is not eq 8 (lattice::fracture_energy_factor) or the end layers are
  // protected (F_D from the beam midpoint's distance to the nearer end face).
  if (o.protected_ends > 0 && !Model::damage_factor)
    throw parameter_error("protected_ends", o.protected_ends, "0 (the model has no effect::damage_factor)");
  const double layer = o.end_depth * s.min_distance;
  const lt::beam_damage_map per_beam = [&s, &o, layer](int k, const lt::beam_damage& d) {
    lt::beam_damage own = d;
    own.damage.G_f_I *= lt::fracture_energy_factor(s, k);
    if (o.protected_ends > 0) {
      const auto& b = s.beams[std::size_t(k)];
      const double z = 0.5 * (s.position[b.i].z() + s.position[b.j].z());
      const double t = std::clamp((std::min(z, o.length - z) - layer) / o.protected_ends, 0.0, 1.0);
      own.factor = t * t * (3 - 2 * t);
    }
    return own;
  };
  const bool own_beams = o.protected_ends > 0 || s.fracture_energy != lt::energy_scaling::eq8;
  lt::integrator<T, Model, B> lat(s, m, o.dt_ratio, own_beams ? per_beam : lt::beam_damage_map{});
  if constexpr (Model::damping) lat.set_damping(o.damping);
  else if (o.damping > 0) throw parameter_error("damping", o.damping, "0 (the model has no effect::damping)");
  lat.set_dissipation_split(o.dissipation_split);
  if (o.contacts) lat.enable_contacts(o.contact);
  // Without contacts, a list of the same pairs measures their overlaps only.
  std::unique_ptr<lt::contact_list<T>> probe;
  if (!o.contacts) {
    std::vector<std::pair<int, int>> bonds;
    bonds.reserve(s.beams.size());
    for (const auto& b : s.beams) bonds.emplace_back(b.i, b.j);
    std::vector<T> radius(s.radius.begin(), s.radius.end());
    double r_mean = 0;
    for (double x : s.radius) r_mean += x / double(s.radius.size());
    probe = std::make_unique<lt::contact_list<T>>(std::move(radius), bonds, T(o.contact.skin * r_mean), T(0));
  }

  std::vector<int> bottom, top;
  for (int i = 0; i < s.element_count(); ++i) {
    if (s.position[i].z() < o.end_depth * s.min_distance) bottom.push_back(i);
    else if (s.position[i].z() > o.length - o.end_depth * s.min_distance) top.push_back(i);
  }
  const int gb = lat.add_group("bottom", bottom), gt = lat.add_group("top", top);
  // The elongation rate of the current leg, changed at the reversal; the groups
  // read it through these functions at every step.
  const double sign0 = o.program == loading_program::compression ? -1.0 : 1.0;
  auto rate = std::make_shared<double>(sign0 * o.speed);
  auto rate_before = std::make_shared<double>(sign0 * o.speed);
  auto t_reversal = std::make_shared<double>(-1.0);
  const double ramp = o.reversal_ramp_s;
  auto elongation_rate = [rate, rate_before, t_reversal, ramp](double t) {
    if (*t_reversal < 0 || ramp <= 0 || t >= *t_reversal + ramp) return *rate;
    const double f = (t - *t_reversal) / ramp;
    return *rate_before + f * (*rate - *rate_before);
  };
  lat.impose_velocity(gb, lt::dof::z, [elongation_rate](double t) { return -0.5 * elongation_rate(t); });
  lat.impose_velocity(gt, lt::dof::z, [elongation_rate](double t) { return 0.5 * elongation_rate(t); });
  if (o.ends == end_condition::clamped)
    for (int g : {gb, gt})
      for (lt::dof d : {lt::dof::x, lt::dof::y, lt::dof::rx, lt::dof::ry, lt::dof::rz})
        lat.impose_velocity(g, d, 0.0);

  // Mean height of a group of elements, at rest (s.position) or now (lat.positions()).
  auto mean_z = [](const auto& position, const std::vector<int>& g) {
    double z = 0;
    for (int i : g) z += double(position[std::size_t(i)].z());
    return z / double(g.size());
  };
  // The extensometer's two slabs.
  std::vector<int> slab_low, slab_high;
  for (int i = 0; i < s.element_count(); ++i) {
    if (std::abs(s.position[i].z() - 0.25 * o.length) < s.min_distance) slab_low.push_back(i);
    if (std::abs(s.position[i].z() - 0.75 * o.length) < s.min_distance) slab_high.push_back(i);
  }
  if (slab_low.empty() || slab_high.empty())
    throw parameter_error("elements", s.element_count(), "enough elements for the extensometer's slabs");
  const double extensometer_base = mean_z(lat.positions(), slab_high) - mean_z(lat.positions(), slab_low);
  cylinder_test_result r;
  r.elements = s.element_count();
  r.beams = s.beam_count();
  r.raised_beams = lat.raised_beams();
  r.coordination = s.mean_coordination();
  r.min_distance = s.min_distance;
  r.section_area = s.section_area;
  r.gauge = mean_z(s.position, top) - mean_z(s.position, bottom);
  r.dt = double(lat.dt());
  r.dt_crit = double(lat.dt_crit());
  r.beam_midpoint.reserve(s.beams.size());
  for (const auto& b : s.beams) r.beam_midpoint.push_back(0.5 * (s.position[b.i] + s.position[b.j]));
  obs.start(lat, s);

  // The tension-unload-compression run goes further (there and back): a larger budget.
  const double travel = o.program == loading_program::tension_unload_compression ? 3 * o.max_strain : o.max_strain;
  const long max_steps = long(travel * r.gauge / o.speed / r.dt) + 1;
  const long every = std::max(1L, long(o.max_strain * r.gauge / o.speed / r.dt) / o.samples);
  auto take_snapshot = [&](const std::string& label, const curve_point& p) {
    damage_snapshot d;
    d.label = label, d.step = p.step, d.strain = p.strain, d.stress = p.stress;
    d.D.reserve(lat.beams().size());
    d.broken.reserve(lat.beams().size());
    for (const auto& b : lat.beams()) {
      d.D.push_back(float(b.damage.damage()));
      d.broken.push_back(b.damage.broken ? 1 : 0);
    }
    obs.snapshot(lat, d);
    r.snapshots.push_back(std::move(d));
  };

  std::size_t next_snapshot = 0;
  int leg = 0;
  double last_u = 0, last_stress = 0;
  // Checkpoints hold the run's state as of its last sample (a checkpoint's step
  // may fall between two samples: the run then goes on to the next sample).
  detail::run_state state{&r, &next_snapshot, &leg, &last_u, &last_stress, rate.get(), rate_before.get(),
                          t_reversal.get(), 0.0};
  const std::string identity = detail::run_identity<Model>(o);
  auto wall_now = [&start, &state] {
    return state.wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (o.checkpoint_every > 0)
    lat.set_checkpoint(o.checkpoint_path, o.checkpoint_every,
                       [&state, &identity, &wall_now](lattice::checkpoint::writer& w) {
                         state.write(w, identity, wall_now());
                       });
  if (!o.restart_path.empty()) {
    if constexpr (!detail::can_resume<std::decay_t<Observer>>::value)
      throw parameter_error("restart", 0.0, "a run whose observer has resume()");
    lat.load_checkpoint(o.restart_path, [&state, &identity](lattice::checkpoint::reader& in, const std::string& path) {
      state.read(in, path, identity);
    });
    r.restart_step = lat.steps();
    if constexpr (detail::can_resume<std::decay_t<Observer>>::value) obs.resume(lat, r);
  }
  while (lat.steps() < max_steps) {
    // Samples every `every` steps from the start: the next one after the last
    // (a restart's checkpoint may lie anywhere between two).
    lat.run((r.curve.empty() ? 0 : r.curve.back().step) + every - lat.steps());
    curve_point p;
    p.step = lat.steps();
    p.time = lat.time();
    p.displacement = lat.imposed_displacement(gt, lt::dof::z) - lat.imposed_displacement(gb, lt::dof::z);
    p.stress = 0.5 * (lat.reaction(gt)[2] - lat.reaction(gb)[2]) / s.section_area;
    p.strain = p.displacement / r.gauge;
    p.broken = lat.broken_count();
    p.leg = leg;
    p.extensometer_strain =
        (mean_z(lat.positions(), slab_high) - mean_z(lat.positions(), slab_low)) / extensometer_base - 1;
    p.energy = lat.energy();
    if (probe) {
      probe->update(lat.positions(), std::numeric_limits<int>::max());
      const auto st = probe->stats(lat.positions());
      p.contacts = st.count, p.contact_overlap = st.largest_overlap;
    } else {
      p.contacts = lat.contact_count(), p.contact_overlap = lat.largest_contact_overlap();
    }
    r.largest_contact_overlap = std::max(r.largest_contact_overlap, p.contact_overlap);
    if (o.elastic_block_fraction > 0) p.elastic_block_share = lat.elastic_block_share(o.elastic_block_fraction, 8);
    const double dW = 0.5 * (p.stress + last_stress) * (p.displacement - last_u);
    if (leg == 0 && o.program != loading_program::compression) r.Gf += dW;
    last_u = p.displacement, last_stress = p.stress;
    r.max_energy_error = std::max(r.max_energy_error, p.energy.balance_error());
    if (!std::isfinite(p.stress))
      throw numerical_error("cylinder test: non-finite stress at step " + std::to_string(p.step), p.step, -1, -1);
    const bool new_peak = o.program == loading_program::compression ? -p.stress > r.peak_compressive_stress
                                                                      : p.stress > r.peak_stress;
    if (p.stress > r.peak_stress)
      r.peak_stress = p.stress, r.peak_strain = p.strain, r.peak_extensometer_strain = p.extensometer_strain;
    if (-p.stress > r.peak_compressive_stress) r.peak_compressive_stress = -p.stress, r.peak_compressive_strain = -p.strain;
    if (leg == 0 && new_peak) r.contacts_at_peak = p.contacts, r.contact_overlap_at_peak = p.contact_overlap;
    // A dip before the real peak (the stress wave of the start) may have triggered
    // post-peak snapshots: a higher peak of the first leg makes them void.
    if (leg == 0 && new_peak && next_snapshot > 0) {
      r.snapshots.clear();
      next_snapshot = 0;
      obs.discard_snapshots();
    }
    r.curve.push_back(p);
    obs.sample(lat, p);

    // Past the peak of the first leg: snapshots and the end conditions.
    const bool compression = o.program == loading_program::compression;
    const double peak = compression ? r.peak_compressive_stress : r.peak_stress;
    const double peak_strain = compression ? r.peak_compressive_strain : r.peak_strain;
    const double s_now = compression ? -p.stress : p.stress, e_now = compression ? -p.strain : p.strain;
    if (leg == 0 && peak > 0 && e_now > peak_strain) {
      while (next_snapshot < o.snapshot_fractions.size() && s_now < o.snapshot_fractions[next_snapshot] * peak) {
        char label[48];
        std::snprintf(label, sizeof label, "post-peak %.0f%%", 100 * o.snapshot_fractions[next_snapshot]);
        take_snapshot(label, p);
        ++next_snapshot;
      }
    }
    if (o.program == loading_program::tension && p.strain > 2 * r.peak_strain &&
        p.stress < o.failure_fraction * r.peak_stress) {
      r.completed = true;
      r.stopped = stop_reason::complete_failure;
      break;
    }
    if (compression && e_now > peak_strain && s_now < o.compression_end_fraction * peak) {
      r.completed = true;
      r.stopped = stop_reason::softening_reached;
      break;
    }
    if (o.program == loading_program::tension_unload_compression) {
      if (leg == 0 && p.strain > r.peak_strain && p.stress < o.unload_fraction * r.peak_stress) {
        leg = 1;
        r.reversal_strain = p.strain, r.reversal_stress = p.stress;
        *rate_before = *rate;
        *rate = -o.speed;
        *t_reversal = lat.time();
      } else if (leg == 1 && -p.stress >= o.compress_to * r.peak_stress) {
        r.completed = true;
        r.stopped = stop_reason::compressive_target;
        break;
      }
    }
    if (std::abs(p.strain) > o.max_strain && (leg == 1 || o.program != loading_program::tension_unload_compression)) {
      // Without closure a cracked specimen may never reach the compressive target:
      // the compressive leg is complete at -max_strain too.
      r.completed = leg == 1;
      r.stopped = stop_reason::max_strain;
      break;
    }
  }
  if (!r.curve.empty()) take_snapshot("end", r.curve.back());
  r.steps = lat.steps();

  // Fig. 13 stiffnesses: the first loading between 10% and 50% of the peak; the
  // unloading between 80% and 20% of the stress at the reversal (leg 1, still in
  // tension); the compressive reloading between 20% and 90% of its end stress.
  r.E_initial = detail::fit_slope(r.curve, 0, 0.1 * r.peak_stress, 0.5 * r.peak_stress, true, r.peak_strain);
  if (o.program == loading_program::tension_unload_compression && r.reversal_stress > 0) {
    r.E_unloading = detail::fit_slope(r.curve, 1, 0.2 * r.reversal_stress, 0.8 * r.reversal_stress, false, 0);
    r.E_compression = detail::fit_slope(r.curve, 1, -0.9 * r.peak_compressive_stress,
                                        -0.2 * r.peak_compressive_stress, false, 0);
    for (std::size_t k = 1; k < r.curve.size(); ++k) {
      const curve_point &a = r.curve[k - 1], &b = r.curve[k];
      if (b.leg == 1 && a.leg == 1 && a.stress > 0 && b.stress <= 0) {
        r.residual_strain = a.strain + (b.strain - a.strain) * a.stress / (a.stress - b.stress);
        break;
      }
    }
  }
  r.wall_s = wall_now();
  return r;
}

/// Builds the specimen of o and runs the test.
template <class Model, class Observer = no_observer>
cylinder_test_result run_cylinder_test(const cylinder_test_options& o, Observer&& obs = Observer{}) {
  return run_cylinder_test<Model>(o, build_cylinder(o), std::forward<Observer>(obs));
}

/// Writes what the example programs write: DIR/stress_strain.csv (the curve and
/// energies), at each damage snapshot a VTK pair DIR/vtk/damage_<k>_*.vtp and
/// DIR/damage_<k>.csv (beam midpoints, D, broken: the damage pattern), and, with
/// vtk_every > 0, a VTK series DIR/vtk/lattice_*.vtp every vtk_every steps.
class file_observer {
public:
  file_observer(const std::string& dir, long vtk_every) : dir_(dir), vtk_every_(vtk_every) {
    std::filesystem::create_directories(dir);
    csv_ = std::make_unique<lattice::csv_writer>(
        dir + "/stress_strain.csv",
        std::vector<std::string>{"step", "time_s", "strain", "stress_Pa", "displacement_m", "leg",
                                 "broken_beams", "kinetic_J", "elastic_J", "dissipated_J", "damping_J",
                                 "external_work_J", "extensometer_strain", "friction_J", "contact_J",
                                 "unbonded_overlaps", "largest_overlap_mean_radii"},
        20);
  }

  template <class Lattice>
  void start(const Lattice& lat, const lattice::specimen& s) {
    radius_ = s.radius;
    for (const auto& b : s.beams) mid_.push_back(0.5 * (s.position[b.i] + s.position[b.j]));
    if (vtk_every_ > 0) series_ = std::make_unique<lattice::vtk_series>(dir_ + "/vtk");
    (void)lat;
  }

  template <class Lattice>
  void sample(const Lattice& lat, const curve_point& p) {
    write_row(p);
    if (series_ && p.step >= next_vtk_) {
      series_->write(lat, radius_);
      next_vtk_ = p.step + vtk_every_;
    }
  }

  template <class Lattice>
  void snapshot(const Lattice& lat, const damage_snapshot& d) {
    const std::string stem = "damage_" + std::to_string(count_++);
    std::filesystem::create_directories(dir_ + "/vtk");
    lattice::write_vtk(dir_ + "/vtk/" + stem, lat, radius_);
    write_damage_csv(stem, d);
    labels_.push_back({stem, d.label, d.step, d.strain, d.stress});
  }

  /// Later snapshots overwrite the files of the voided ones.
  void discard_snapshots() {
    count_ = 0;
    labels_.clear();
  }

  /// A restart: the curve so far is written again (stress_strain.csv is
  /// rewritten from the start), so are the snapshots' CSV files; their VTK
  /// files and the VTK series' frames before the checkpoint are those the
  /// interrupted run wrote into the same directory (the .pvd collections list
  /// them again).
  template <class Lattice>
  void resume(const Lattice& lat, const cylinder_test_result& r) {
    for (const auto& p : r.curve) {
      write_row(p);
      if (series_ && p.step >= next_vtk_) {
        series_->add_written(p.step, p.time);
        next_vtk_ = p.step + vtk_every_;
      }
    }
    for (const auto& d : r.snapshots) {
      const std::string stem = "damage_" + std::to_string(count_++);
      write_damage_csv(stem, d);
      labels_.push_back({stem, d.label, d.step, d.strain, d.stress});
    }
    (void)lat;
  }

  struct written {
    std::string stem, label;
    long step;
    double strain, stress;
  };
  const std::vector<written>& snapshots() const { return labels_; }
  void flush() { csv_->flush(); }

private:
  /// One point of the curve as a row of stress_strain.csv.
  void write_row(const curve_point& p) {
    const auto& e = p.energy;
    csv_->row({double(p.step), p.time, p.strain, p.stress, p.displacement, double(p.leg), double(p.broken),
               e.kinetic, e.elastic, e.dissipated, e.damping, e.external_work, p.extensometer_strain,
               e.friction, e.contact, double(p.contacts), p.contact_overlap});
  }
  void write_damage_csv(const std::string& stem, const damage_snapshot& d) const {
    lattice::csv_writer c(dir_ + "/" + stem + ".csv", {"x_m", "y_m", "z_m", "D", "broken"}, 4096);
    for (std::size_t b = 0; b < d.D.size(); ++b)
      c.row({mid_[b].x(), mid_[b].y(), mid_[b].z(), double(d.D[b]), double(d.broken[b])});
  }

  std::string dir_;
  long vtk_every_;
  long next_vtk_ = 0;
  int count_ = 0;
  std::vector<double> radius_;
  std::vector<Eigen::Vector3d> mid_;
  std::unique_ptr<lattice::csv_writer> csv_;
  std::unique_ptr<lattice::vtk_series> series_;
  std::vector<written> labels_;
};

}  // namespace verify
}  // namespace dbm
