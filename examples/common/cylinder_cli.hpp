// Command-line options and summary.json keys the cylinder test programs share
// (cylinder_tension, convergence, tension_compression, cylinder_compression).
#pragma once

#include <dbm/verify/cylinder_test.hpp>
#include "example_cli.hpp"

#include <string>

namespace dbm {
namespace examples {

/// Default dt / dt_crit of the tension programs (cylinder_tension, convergence).
/// Measured (docs/accuracy-cost.md, (b) and (f), and "The time step of each
/// program"): in tension the peak is the same to 4 digits from 0.05 to 0.9
/// dt_crit at 600, 1700 and 5700 elements, G_f moves by the rounding
/// sensitivity of the post-peak cascade only, with no trend in dt; 0.5 costs a
/// fifth of the paper's 0.1.  Compression, tension-unload-compression and the
/// plates keep 0.1 (cylinder_test_options::dt_ratio): there beams cross their
/// rest length, and the free-ends compressive peak still moves by 1.3% between
/// 0.05 and 0.3 dt_crit (docs/verification.md, the closure's time step).
inline constexpr double tension_dt_ratio = 0.5;

/// The material, time step and loading-speed options of a cylinder test.
/// dt_ratio's default is the program's (o.dt_ratio as given): tension
/// tension_dt_ratio, the others the paper's 0.1.
inline void add_cylinder_options(CLI::App& app, cylinder_test_options& o) {
  app.add_option("--speed", o.speed, "elongation (shortening) rate, m/s (paper: 1.6e-3)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--E-mu", o.E_mu, "micro Young modulus, Pa")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--r-mu", o.r_mu, "beam radius ratio")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--nu-mu", o.nu_mu, "micro Poisson ratio")->capture_default_str();
  app.add_option("--Gf", o.G_f, "G_f,I, J/m^2")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--eps-e", o.eps_e, "eps_e,I")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--alpha", o.alpha, "alpha")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--dt-ratio", o.dt_ratio,
                 "dt / dt_crit, in (0, 1); the default is this program's: 0.5 in tension, 0.1 where beams close "
                 "(compression, tension-unload-compression; docs/accuracy-cost.md)")
      ->capture_default_str();
  app.add_option("--max-strain", o.max_strain, "|strain| at which the run stops if it has not ended")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--end-depth", o.end_depth,
                 "end groups: elements within this many minimum distances of the end faces")
      ->capture_default_str()->check(CLI::Range(0.5, 10.0));
  app.add_flag("--dissipation-split", o.dissipation_split,
               "book the dissipated energy by what was released (axial; bending and shear; torsion) and by "
               "eq 12's mode I*/II* weights, into summary.json (a serial diagnostic: slower)");
  app.add_option("--elastic-blocks", o.elastic_block_fraction,
                 "F > 0: the share of 8-beam blocks all undamaged and below F x their elastic limit, at every "
                 "curve point, into summary.json (what a skip of the damage law could leave out; a serial "
                 "diagnostic: slower)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
}

/// --checkpoint-every K and --restart FILE of the programs that run one test:
/// the state every K steps in DIR/checkpoint.bin, and a run continued from
/// such a file (cylinder_test_options::restart_path).
inline void add_checkpoint_options(CLI::App& app, cylinder_test_options& o) {
  app.add_option("--checkpoint-every", o.checkpoint_every,
                 "write the run's state to DIR/checkpoint.bin every K steps (0: never)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--restart", o.restart_path,
                 "continue the run from this checkpoint (written with --checkpoint-every by a run of the same "
                 "options; give it the same --out DIR: the curve is rewritten from the start, the VTK files of "
                 "earlier instants are the interrupted run's)");
}

/// DIR/checkpoint.bin when checkpoints are on (DIR created).
inline void set_checkpoint_path(cylinder_test_options& o, const common_options& opt) {
  if (o.checkpoint_every <= 0) return;
  std::filesystem::create_directories(opt.out);
  o.checkpoint_path = opt.out + "/checkpoint.bin";
}

/// The lattice's options beyond cylinder_test_options (dbm/lattice/specimen.hpp):
/// which builder, and its options.
struct lattice_cli_options {
  /// packed (default: the lattice that reproduces the paper's calibration and
  /// tension, docs/verification.md) or voronoi.
  std::string lattice = "packed";
  /// Non-damageable end layers (cylinder_test_options::protected_ends, m); < 0:
  /// the lattice's default, default_protected_ends for packed, 0 for voronoi.
  double protected_ends = -1;
  /// Contact between unbonded elements: on, off, or "default" (the program's:
  /// on where cracked parts close, compression and tension-unload-compression).
  std::string contacts = "default";
  /// Out: the elastic calibration build_cylinder made at set-up (calibrated false
  /// when E_mu and r_mu were given, or on the Voronoi lattice).
  bool calibrate = false, calibrated = false;
  lattice::calibration calibration{};
  double calibration_s = 0;
  double drop_faces = 0;  ///< no beam on faces below this fraction of the mean face, in [0, 1)
  std::string energy_scaling = "eq8";  ///< eq8 (paper) or voronoi_face
  lattice::packing_options packing;
};

inline void add_lattice_options(CLI::App& app, lattice_cli_options& l) {
  app.add_option("--lattice", l.lattice,
                 "packed (default: packed spheres, a beam per contact, non-damageable end layers, E_mu and r_mu "
                 "calibrated on the specimen at set-up unless given) or voronoi (RSA points, a beam per Voronoi "
                 "face, the 5700-element calibration 100.3 GPa and 0.4286, no protected ends)")
      ->capture_default_str()->check(CLI::IsMember({"voronoi", "packed"}));
  app.add_option("--drop-faces", l.drop_faces,
                 "no beam on faces below THETA x the mean face, THETA in [0, 1) (0: every face)")
      ->capture_default_str();
  app.add_option("--energy-scaling", l.energy_scaling,
                 "G_f,I* of a beam: eq8 (paper, (A / A_voronoi) G_f,I) or voronoi_face ((A_voronoi / A) G_f,I)")
      ->capture_default_str()->check(CLI::IsMember({"eq8", "voronoi_face"}));
  app.add_option("--solid-fraction", l.packing.solid_fraction, "packed: target solid fraction, walls included")
      ->capture_default_str();
  app.add_option("--radius-spread", l.packing.radius_spread, "packed: radii uniform in [1 - S, 1 + S] x the mean")
      ->capture_default_str();
  app.add_option("--contact-gap", l.packing.contact_gap, "packed: bond pairs whose gap is <= this x the mean radius")
      ->capture_default_str();
}

/// The options of a cylinder test's lattice beyond its builder's: protected end
/// layers and contacts (the programs that run a test; after add_lattice_options).
inline void add_lattice_run_options(CLI::App& app, lattice_cli_options& l) {
  app.add_option("--protected-ends", l.protected_ends,
                 "non-damageable end layers: F_D = 0 in the end groups' depth, a smoothstep to 1 over this length "
                 "beyond (m; 0: off; default 0.005 on the packed lattice, 0 on the Voronoi one)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--contacts", l.contacts,
                 "contact between elements that share no beam (docs/model.md section 8.7; frictionless, or with "
                 "--friction the faces' Coulomb law): on, off, or default (on on the packed lattice, in every "
                 "scene: in tension too, broken parts that turn meet; off on the Voronoi lattice, whose documented "
                 "results were computed without; the overlaps are measured either way)")
      ->capture_default_str()->check(CLI::IsMember({"default", "on", "off"}));
}

/// The packed lattice's non-damageable end layers (m): without them its crack
/// forms at an end layer in four seeds of five and G_f falls to 35.5 J/m^2
/// (docs/verification.md section 7, "Where the crack forms").
inline constexpr double default_protected_ends = 0.005;

/// The paper's macro elastic targets (Table 3), which the calibration at set-up reaches.
inline constexpr double E_M_target = 39.4e9, nu_M_target = 0.2;

/// The lattice's defaults after parsing: on the packed lattice, contacts
/// unless --contacts off, protected end layers unless --protected-ends was
/// given, and E_mu and r_mu calibrated on
/// each specimen at set-up unless one of them was given (E_mu changes by 10%
/// from 1700 to 13000 elements and by 5% between seeds at 5700: a constant
/// would miss E_M by that much; the calibration costs a few static solves,
/// seconds at 5700 elements, docs/lattice.md "Calibration"). The Voronoi
/// lattice keeps cylinder_test_options' constants, with which its documented
/// results were computed.
inline void apply_lattice_defaults(const CLI::App& app, lattice_cli_options& l, cylinder_test_options& o) {
  const bool packed = l.lattice == "packed";
  o.contacts = l.contacts == "on" || (l.contacts == "default" && packed);
  o.protected_ends = l.protected_ends >= 0 ? l.protected_ends : (packed ? default_protected_ends : 0.0);
  l.calibrate = packed && app.count("--E-mu") == 0 && app.count("--r-mu") == 0;
}

/// The builder's options for a seed, an element count and r_mu with the lattice options.
inline lattice::specimen_options specimen_options_of(std::uint64_t seed, int elements, double r_mu,
                                                     const lattice_cli_options& l) {
  lattice::specimen_options so;
  so.seed = seed;
  so.elements = elements;
  so.r_mu = r_mu;
  so.lattice = l.lattice == "packed" ? lattice::lattice_kind::packed_spheres : lattice::lattice_kind::voronoi;
  so.drop_faces = l.drop_faces;
  so.fracture_energy = l.energy_scaling == "voronoi_face" ? lattice::energy_scaling::voronoi_face
                                                          : lattice::energy_scaling::eq8;
  so.packing = l.packing;
  return so;
}

/// The programs' models carry effect::damage_factor, for the packed lattice's
/// protected end layers (F_D); where F_D = 1 everywhere it multiplies the law's
/// damage increment by 1, which changes no bit.
inline constexpr unsigned program_effects = effect::damage_factor;
using with_closure_program = dbm::model<with_closure::effects | program_effects>;
using without_closure_program = dbm::model<without_closure::effects | program_effects>;

// build_cylinder(o) of the harness beside the overload below (a using-directive
// would be hidden by it).
using verify::build_cylinder;

/// The specimen of a test (build_cylinder) with the lattice options; with
/// l.calibrate, E_mu and r_mu calibrated on it (lattice::calibrate_elastic to
/// E_M_target, nu_M_target with o.nu_mu), written into o and l.calibration, and
/// the beams' radii set to the r_mu found.
inline lattice::specimen build_cylinder(cylinder_test_options& o, lattice_cli_options& l) {
  auto s = lattice::build_specimen(lattice::cylinder{o.radius, o.length},
                                   specimen_options_of(o.seed, o.elements, o.r_mu, l));
  l.calibrated = false;
  if (l.calibrate) {
    const auto t0 = std::chrono::steady_clock::now();
    l.calibration = lattice::calibrate_elastic(s, E_M_target, nu_M_target, o.nu_mu);
    l.calibration_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    l.calibrated = true;
    o.E_mu = l.calibration.E_mu;
    o.r_mu = l.calibration.r_mu;
    lattice::set_beam_radius_ratio(s, o.r_mu);
    std::printf("elastic calibration at set-up: r_mu = %.4f, E_mu = %.4g Pa (E_M %.4g Pa, nu_M %.4f; %d solves, "
                "%.1f s)\n", o.r_mu, o.E_mu, l.calibration.E_macro, l.calibration.nu_macro,
                l.calibration.evaluations, l.calibration_s);
  }
  return s;
}

/// What the lattice options made of the specimen, in summary.json.
inline void set_lattice_summary(summary& sum, const lattice::specimen& s, const lattice_cli_options& l) {
  sum.set("lattice", lattice::to_string(s.lattice));
  if (l.calibrated)
    sum.set("elastic_calibration", nlohmann::json{{"at_setup", true}, {"E_macro_Pa", l.calibration.E_macro},
                                                  {"nu_macro", l.calibration.nu_macro},
                                                  {"solves", l.calibration.evaluations}, {"wall_s", l.calibration_s}});
  else
    sum.set("elastic_calibration", nlohmann::json{{"at_setup", false}});
  sum.set("drop_faces", s.drop_faces).set("dropped_faces", s.dropped_faces);
  sum.set("mean_face_m2", s.mean_face).set("energy_scaling", lattice::to_string(s.fracture_energy));
  if (s.lattice == lattice::lattice_kind::packed_spheres)
    sum.set("packing", nlohmann::json{{"solid_fraction", s.solid_fraction},
                                      {"bulk_solid_fraction", s.bulk_solid_fraction},
                                      {"sweeps", s.packing_iterations},
                                      {"rattlers_bonded", s.rattlers},
                                      {"contacts_without_face", s.contacts_without_face}});
}

/// What every cylinder test records in summary.json.
inline void set_cylinder_summary(summary& sum, const cylinder_test_options& o, const cylinder_test_result& r) {
  sum.set("elements", r.elements).set("beams", r.beams).set("steps", r.steps);
  sum.set("dt", r.dt).set("dt_crit", r.dt_crit).set("dt_ratio", o.dt_ratio);
  sum.set("coordination", r.coordination).set("raised_beams", r.raised_beams);
  sum.set("program", to_string(o.program)).set("ends", to_string(o.ends)).set("end_depth", o.end_depth);
  sum.set("speed_m_s", o.speed).set("E_mu_Pa", o.E_mu).set("r_mu", o.r_mu).set("nu_mu", o.nu_mu);
  sum.set("G_f_I_J_m2", o.G_f).set("eps_e_I", o.eps_e).set("alpha", o.alpha);
  sum.set("peak_stress_Pa", r.peak_stress).set("peak_strain", r.peak_strain);
  sum.set("peak_extensometer_strain", r.peak_extensometer_strain).set("protected_ends_m", o.protected_ends);
  sum.set("peak_compressive_stress_Pa", r.peak_compressive_stress)
      .set("peak_compressive_strain", r.peak_compressive_strain);
  sum.set("Gf_J_m2", r.Gf).set("completed", r.completed).set("stop_reason", to_string(r.stopped));
  sum.set("max_energy_error", r.max_energy_error);
  sum.set("energy_balance_holds", report_energy_balance(r.max_energy_error));
  sum.set("run_wall_s", r.wall_s);
  sum.set("contacts", nlohmann::json{{"on", o.contacts},
                                     {"friction", o.contacts && o.friction > 0},
                                     {"largest_overlap_mean_radii", r.largest_contact_overlap},
                                     {"at_peak", {{"pairs", r.contacts_at_peak},
                                                  {"largest_overlap_mean_radii", r.contact_overlap_at_peak}}},
                                     {"at_end", {{"pairs", r.curve.empty() ? 0 : r.curve.back().contacts},
                                                 {"largest_overlap_mean_radii",
                                                  r.curve.empty() ? 0.0 : r.curve.back().contact_overlap}}}});
  if (o.friction > 0) {
    sum.set("friction_mu", o.friction)
        .set("friction_J", r.curve.empty() ? 0.0 : r.curve.back().energy.friction);
    if (o.program == loading_program::tension_unload_compression)
      sum.set("residual_strain", std::isnan(r.residual_strain) ? nlohmann::json(nullptr)
                                                                : nlohmann::json(r.residual_strain));
  }
  if (r.restart_step >= 0)
    sum.set("restart", nlohmann::json{{"checkpoint", o.restart_path}, {"step", r.restart_step}});
  if (!r.curve.empty()) {
    const auto& e = r.curve.back().energy;
    sum.set("energy", nlohmann::json{{"kinetic_J", e.kinetic}, {"elastic_J", e.elastic},
                                     {"dissipated_J", e.dissipated}, {"damping_J", e.damping},
                                     {"dissipated_mode_I_J", e.dissipated_mode_I},
                                     {"dissipated_mode_II_J", e.dissipated_mode_II},
                                     {"external_work_J", e.external_work}, {"contact_J", e.contact}});
    if (e.dissipation_split.on) {
      const auto& d = e.dissipation_split;
      sum.set("dissipation_split", nlohmann::json{{"axial_J", d.axial}, {"bending_shear_J", d.bending_shear},
                                                  {"torsion_J", d.torsion}, {"eq12_mode_I_J", d.eq12_mode_I},
                                                  {"eq12_mode_II_J", d.eq12_mode_II}});
    }
  }
  if (o.elastic_block_fraction > 0 && !r.curve.empty()) {
    // Along the first loading: half the peak on the way up, the peak, half the
    // peak and a fifth of it on the way down, the end.
    const auto& c = r.curve;
    std::size_t peak = 0;
    for (std::size_t k = 0; k < c.size(); ++k)
      if (c[k].leg == 0 && c[k].stress > c[peak].stress) peak = k;
    auto first = [&](std::size_t from, std::size_t to, auto&& pred) {
      for (std::size_t k = from; k < to; ++k)
        if (pred(c[k])) return nlohmann::json{{"strain", c[k].strain}, {"stress_Pa", c[k].stress},
                                              {"share", c[k].elastic_block_share}};
      return nlohmann::json(nullptr);
    };
    const double top = c[peak].stress;
    sum.set("elastic_blocks",
            nlohmann::json{{"fraction", o.elastic_block_fraction}, {"block", 8},
                           {"half_peak_before", first(0, peak + 1, [&](const curve_point& p) { return p.stress >= 0.5 * top; })},
                           {"peak", first(peak, peak + 1, [](const curve_point&) { return true; })},
                           {"half_peak_after", first(peak, c.size(), [&](const curve_point& p) { return p.stress <= 0.5 * top; })},
                           {"fifth_peak_after", first(peak, c.size(), [&](const curve_point& p) { return p.stress <= 0.2 * top; })},
                           {"end", first(c.size() - 1, c.size(), [](const curve_point&) { return true; })}});
  }
  nlohmann::json snaps = nlohmann::json::array();
  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const auto& d = r.snapshots[k];
    snaps.push_back({{"file", "damage_" + std::to_string(k) + ".csv"}, {"label", d.label},
                     {"step", d.step}, {"strain", d.strain}, {"stress_Pa", d.stress}});
  }
  sum.set("damage_snapshots", snaps);
}

}  // namespace examples
}  // namespace dbm
