// The specimen tests of paper section 3 at a small size (300 elements, fast
// loading; include/dbm/verify/cylinder_test.hpp, the code of the example
// programs): tension to complete failure with localised damage, G_f in its
// measured band, compressive strength a multiple of the tensile one, clamped
// ends stronger than free ones, the unilateral stiffness recovery with closure
// and its absence without, alpha without influence on the tensile peak and with
// one on the compressive peak.  The bands are measured values with margins;
// docs/verification.md states them and the runs they come from.  Run with -s to
// print the measured values.
//
// The lattice runs take seconds each in an optimised build and minutes under
// AddressSanitizer at -O1: there (GCC and Clang define __SANITIZE_ADDRESS__ or
// report the feature) only the input checks and one tiny run are kept.
#ifdef DBM_TEST_HAVE_SPECIMEN
#include <dbm/verify/cylinder_test.hpp>

#include "support.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#define DBM_CYLINDER_TESTS_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DBM_CYLINDER_TESTS_SANITIZED 1
#endif
#endif

namespace {

namespace ex = dbm::verify;

// 300 elements: 1822 beams for seed 1.  Tension at 100 mm/s, compression at
// 250 mm/s (its peak strain is 10x larger): docs/verification.md, "Tests".
ex::cylinder_test_options small(ex::loading_program p, double alpha = 8) {
  ex::cylinder_test_options o;
  o.elements = 300;
  o.seed = 1;
  o.program = p;
  o.alpha = alpha;
  o.speed = p == ex::loading_program::compression ? 0.25 : 0.1;
  if (p == ex::loading_program::compression) o.max_strain = 1e-2;
  return o;
}

#ifndef DBM_CYLINDER_TESTS_SANITIZED
/// Fraction of the broken beams whose midpoint lies within +-length/10 of the
/// median height of the broken beams: near 0.2 for damage spread over the
/// height, near 1 for a crack in one plane normal to the axis.
double localisation(const ex::cylinder_test_result& r, double length) {
  const auto& d = r.snapshots.back();
  std::vector<double> z;
  for (std::size_t b = 0; b < d.broken.size(); ++b)
    if (d.broken[b]) z.push_back(r.beam_midpoint[b].z());
  if (z.empty()) return 0;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  const double median = z[z.size() / 2];
  const auto near = std::count_if(z.begin(), z.end(), [&](double v) { return std::abs(v - median) <= length / 10; });
  return double(near) / double(z.size());
}

const ex::cylinder_test_result& tension_seed_1() {
  // The post-peak tail is long at this size and its length changes with the last
  // bits of the kernels (it is a cascade of beam ruptures): room up to 4e-3.
  static const auto r = [] {
    auto o = small(ex::loading_program::tension);
    o.max_strain = 4e-3;
    return ex::run_cylinder_test<ex::with_closure>(o);
  }();
  return r;
}
const ex::cylinder_test_result& compression_free_seed_1() {
  static const auto r = ex::run_cylinder_test<ex::with_closure>(small(ex::loading_program::compression));
  return r;
}
#endif

// ---- restart ---------------------------------------------------------------

/// Keeps a copy of the run's checkpoint file as it is at the first sample where
/// keep(point) holds (the checkpoint then lies at or before that sample).
struct checkpoint_copier : ex::no_observer {
  std::string from, to;
  std::function<bool(const ex::curve_point&)> keep;
  bool copied = false;
  checkpoint_copier(std::string f, std::string t, std::function<bool(const ex::curve_point&)> k)
      : from(std::move(f)), to(std::move(t)), keep(std::move(k)) {}
  template <class L>
  void sample(const L&, const ex::curve_point& p) {
    if (copied || !keep(p) || !std::filesystem::exists(from)) return;
    std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing);
    copied = true;
  }
};

/// An observer without resume().
struct cannot_resume {
  template <class L, class S>
  void start(const L&, const S&) {}
  template <class L, class P>
  void sample(const L&, const P&) {}
  template <class L, class D>
  void snapshot(const L&, const D&) {}
  void discard_snapshots() {}
};

std::string restart_temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("dbm_test_restart_" + name)).string();
}

/// Every recorded quantity of two runs, bit for bit.
void require_same_run(const ex::cylinder_test_result& a, const ex::cylinder_test_result& b) {
  REQUIRE(a.curve.size() == b.curve.size());
  for (std::size_t k = 0; k < a.curve.size(); ++k) {
    const auto &p = a.curve[k], &q = b.curve[k];
    CAPTURE(k);
    REQUIRE(p.step == q.step);
    REQUIRE(p.leg == q.leg);
    REQUIRE(p.broken == q.broken);
    for (auto [x, y] : {std::pair{p.time, q.time}, {p.strain, q.strain}, {p.stress, q.stress},
                        {p.displacement, q.displacement}, {p.extensometer_strain, q.extensometer_strain},
                        {p.energy.kinetic, q.energy.kinetic}, {p.energy.elastic, q.energy.elastic},
                        {p.energy.dissipated, q.energy.dissipated}, {p.energy.external_work, q.energy.external_work},
                        {p.energy.dissipated_mode_I, q.energy.dissipated_mode_I},
                        {p.energy.dissipation_split.axial, q.energy.dissipation_split.axial},
                        {p.energy.dissipation_split.eq12_mode_II, q.energy.dissipation_split.eq12_mode_II}})
      REQUIRE(x == y);
  }
  REQUIRE(a.snapshots.size() == b.snapshots.size());
  for (std::size_t k = 0; k < a.snapshots.size(); ++k) {
    REQUIRE(a.snapshots[k].label == b.snapshots[k].label);
    REQUIRE(a.snapshots[k].step == b.snapshots[k].step);
    REQUIRE(a.snapshots[k].D == b.snapshots[k].D);
    REQUIRE(a.snapshots[k].broken == b.snapshots[k].broken);
  }
  CHECK(a.steps == b.steps);
  CHECK(a.completed == b.completed);
  CHECK(a.peak_stress == b.peak_stress);
  CHECK(a.peak_compressive_stress == b.peak_compressive_stress);
  CHECK(a.Gf == b.Gf);
  CHECK(a.reversal_strain == b.reversal_strain);
  CHECK(a.max_energy_error == b.max_energy_error);
  CHECK(a.E_initial.slope == b.E_initial.slope);
  CHECK(a.E_unloading.slope == b.E_unloading.slope);
  CHECK(a.E_compression.slope == b.E_compression.slope);
}

}  // namespace

TEST_SUITE("cylinder tests") {

TEST_CASE("cylinder test options: bad input is refused with its name") {
  CHECK_THROWS_WITH_AS(ex::parse_end_condition("sliding"), doctest::Contains("free"), std::invalid_argument);
  CHECK(ex::parse_end_condition("clamped") == ex::end_condition::clamped);
  auto o = small(ex::loading_program::tension);
  o.speed = 0;
  CHECK_THROWS_WITH_AS(ex::run_cylinder_test<ex::with_closure>(o), doctest::Contains("speed"), dbm::parameter_error);
  o = small(ex::loading_program::tension);
  o.unload_fraction = 1.5;
  CHECK_THROWS_WITH_AS(ex::run_cylinder_test<ex::with_closure>(o), doctest::Contains("unload_fraction"),
                       dbm::parameter_error);
  o = small(ex::loading_program::tension);
  o.snapshot_fractions = {0.5, 0};
  CHECK_THROWS_AS(ex::run_cylinder_test<ex::with_closure>(o), dbm::parameter_error);
  o = small(ex::loading_program::tension);
  o.damping = 0.1;  // the model has no damping effect
  CHECK_THROWS_WITH_AS(ex::run_cylinder_test<ex::with_closure>(o), doctest::Contains("damping"), dbm::parameter_error);
}

#ifndef DBM_CYLINDER_TESTS_SANITIZED
TEST_CASE("protected ends: no damage in the end layers; the extensometer reads the strain of the middle") {
  // 300 elements at 50 mm/s (slow enough for the middle to follow the ends: at
  // 400 mm/s the peak comes within one wave transit; 80 elements leave too few
  // in the extensometer's slabs), to 4 x the peak strain, with F_D = 0 in the end
  // groups' depth rising to 1 over 10 mm.
  auto o = small(ex::loading_program::tension, 1);
  o.speed = 0.05;
  o.max_strain = 4e-4;
  o.protected_ends = 0.01;
  CHECK_THROWS_WITH_AS(ex::run_cylinder_test<ex::with_closure>(o), doctest::Contains("protected_ends"),
                       dbm::parameter_error);
  const auto s = ex::build_cylinder(o);
  const auto r = ex::run_cylinder_test<dbm::model<dbm::effect::all | dbm::effect::damage_factor>>(o, s);
  REQUIRE(!r.snapshots.empty());
  const double layer = o.end_depth * s.min_distance;
  int in_layer = 0, damaged_in_layer = 0, damaged = 0;
  for (std::size_t b = 0; b < r.beam_midpoint.size(); ++b) {
    const double z = r.beam_midpoint[b].z(), from_end = std::min(z, o.length - z);
    const bool d = r.snapshots.back().D[b] > 0;
    damaged += d;
    if (from_end <= layer) {
      ++in_layer;
      damaged_in_layer += d;
    }
  }
  CHECK(in_layer > 0);
  CHECK(damaged > 0);
  CHECK(damaged_in_layer == 0);
  // Before any damage the lattice strains about uniformly: at 30% of the peak the
  // extensometer reads the imposed strain to within the lattice's disorder
  // (measured 0.96-0.99 of it on the 1700- and 5700-element packed lattices).
  std::size_t k = 0;
  while (k + 1 < r.curve.size() && r.curve[k].stress < 0.3 * r.peak_stress) ++k;
  const auto& early = r.curve[k];
  CHECK(early.extensometer_strain > 0.8 * early.strain);
  CHECK(early.extensometer_strain < 1.2 * early.strain);
  o.protected_ends = -1;
  CHECK_THROWS_WITH_AS(ex::run_cylinder_test<dbm::model<dbm::effect::all | dbm::effect::damage_factor>>(o, s),
                       doctest::Contains("protected_ends"), dbm::parameter_error);
}
#endif

TEST_CASE("tiny cylinder in tension: a peak, then softening, finite throughout") {
  // 80 elements at 400 mm/s: the smoke test that also runs under the sanitizers.
  auto o = small(ex::loading_program::tension, 1);
  o.elements = 80;
  o.speed = 0.4;
  const auto r = ex::run_cylinder_test<ex::with_closure>(o);
  MESSAGE("80 elements: peak " << r.peak_stress << " Pa, G_f " << r.Gf << " J/m^2, final stress "
          << r.curve.back().stress << " Pa, " << r.steps << " steps");
  CHECK(r.peak_stress > 0);
  CHECK(r.curve.back().stress < 0.5 * r.peak_stress);
  CHECK(std::isfinite(r.Gf));
  REQUIRE(r.snapshots.size() >= 1);
  CHECK(r.snapshots.back().label == "end");
}

#ifndef DBM_CYLINDER_TESTS_SANITIZED

TEST_CASE("tension: a peak, softening with the energy balance holding, damage gathered in a band") {
  const auto& r = tension_seed_1();
  const double loc = localisation(r, 0.070);
  MESSAGE("tension 300 elements, 100 mm/s, seed 1: peak " << r.peak_stress << " Pa at strain " << r.peak_strain
          << ", G_f " << r.Gf << " J/m^2, " << r.raised_beams << " raised beams, localisation " << loc
          << ", final stress " << r.curve.back().stress << ", " << r.snapshots.size() << " snapshots, balance error "
          << r.max_energy_error);
  // No energy created or lost through the end of the run (the printed closure
  // made 264% here, and the specimen then shattered: its "complete failure").
  CHECK(r.max_energy_error <= 0.02);
  // A peak, then softening; the lattice keeps a tail (measured 0.17 of the
  // peak at 4e-3, 30 x the peak strain; without closure the same): complete
  // failure is not reached (docs/verification.md, "Tension").
  CHECK(!r.completed);
  CHECK(r.curve.back().stress < 0.25 * r.peak_stress);
  CHECK(r.curve.back().strain > 2 * r.peak_strain);
  // Peak: measured 3.11 MPa (seeds 1-3 with the printed closure: 3.11, 3.90, 4.17 MPa).
  CHECK(r.peak_stress > 2.5e6);
  CHECK(r.peak_stress < 5.0e6);
  // G_f up to 4e-3: measured 259 J/m^2 (the tail's share; 165 with the printed
  // closure, whose run ended by shattering); band 0.8 to 1.2 x.
  CHECK(r.Gf > 207);
  CHECK(r.Gf < 311);
  // Before the peak the stress-displacement work is the energy the lattice holds.
  double work = 0, u0 = 0, s0 = 0;
  for (const auto& p : r.curve) {
    work += 0.5 * (p.stress + s0) * (p.displacement - u0);
    u0 = p.displacement, s0 = p.stress;
    if (p.strain >= r.peak_strain) {
      const auto& e = p.energy;
      const double held = (e.kinetic + e.elastic + e.dissipated - e.initial) / r.section_area;
      DBM_CHECK_CLOSE(held, work, 0.02, 0.0);
      break;
    }
  }
  // The broken beams gather in a band normal to the axis (paper Fig. 8-9): a
  // fifth of the height holds a third of them (measured 0.35; uniform damage:
  // about 0.2).
  CHECK(loc > 0.3);
  // The damage snapshots past the peak (Fig. 8 a-d) are in order.
  REQUIRE(r.snapshots.size() == 4);
  for (std::size_t k = 1; k < r.snapshots.size(); ++k) CHECK(r.snapshots[k].step >= r.snapshots[k - 1].step);
}

TEST_CASE("alpha: no influence on the tensile peak, an influence on the compressive one") {
  // alpha = 1 and 2: no beam of this lattice needs its fracture energy raised
  // against snap-back (at alpha = 8, 862 of 1822 do, which changes the tension
  // results; docs/verification.md).
  double t[2], c[2];
  const double alphas[2] = {1, 2};
  for (int k = 0; k < 2; ++k) {
    const auto rt = ex::run_cylinder_test<ex::with_closure>(small(ex::loading_program::tension, alphas[k]));
    const auto rc = ex::run_cylinder_test<ex::with_closure>(small(ex::loading_program::compression, alphas[k]));
    CHECK(rt.balance_holds());  // the tail: no complete failure (see above)
    CHECK(rc.completed);
    CHECK(rc.balance_holds());
    CHECK(rt.raised_beams <= 1);
    t[k] = rt.peak_stress, c[k] = rc.peak_compressive_stress;
  }
  const double dt = std::abs(t[1] - t[0]) / t[0], dc = std::abs(c[1] - c[0]) / c[0];
  MESSAGE("alpha 1 -> 2: tensile peak " << t[0] << " -> " << t[1] << " Pa (" << dt << "), compressive peak " << c[0]
          << " -> " << c[1] << " Pa (" << dc << ")");
  // Measured 0.3% in tension, 7% in compression.
  CHECK(dt < 0.02);
  CHECK(dc > 0.04);
  CHECK(c[1] > c[0]);  // more mode II* energy, a stronger specimen in compression (Fig. 19)
}

TEST_CASE("compression: strength a multiple of the tensile one; clamped ends stronger than free ones") {
  const auto& t = tension_seed_1();
  const auto& f = compression_free_seed_1();
  auto o = small(ex::loading_program::compression);
  o.ends = ex::end_condition::clamped;
  const auto c = ex::run_cylinder_test<ex::with_closure>(o);
  const double ratio = f.peak_compressive_stress / t.peak_stress;
  MESSAGE("compression 300 elements, 250 mm/s: free " << f.peak_compressive_stress << " Pa, clamped "
          << c.peak_compressive_stress << " Pa; compression / tension " << ratio << ", localisation (free) "
          << localisation(f, 0.070));
  MESSAGE("balance errors: free " << f.max_energy_error << ", clamped " << c.max_energy_error);
  REQUIRE(f.completed);
  REQUIRE(c.completed);
  CHECK(f.balance_holds());
  CHECK(c.balance_holds());
  // Past the peak into the softening.
  CHECK(-f.curve.back().stress < 0.3 * f.peak_compressive_stress);
  // Measured 11.6 (seeds 1-3: 11.6, 8.6, 10.0; paper about 10).
  CHECK(ratio > 7);
  CHECK(ratio < 15);
  // Measured 1.80.
  CHECK(c.peak_compressive_stress > 1.2 * f.peak_compressive_stress);
  // Compression damages the whole specimen rather than one plane (Fig. 15):
  // measured 0.24 against 0.35 in tension.
  CHECK(localisation(f, 0.070) < 0.8 * localisation(t, 0.070));
}

TEST_CASE("tension, unloading, compression: closure restores the initial stiffness, none does not") {
  auto o = small(ex::loading_program::tension_unload_compression);
  o.max_strain = 1.2e-3;
  const auto s = ex::build_cylinder(o);
  const auto with = ex::run_cylinder_test<ex::with_closure>(o, s);
  const auto without = ex::run_cylinder_test<ex::without_closure>(o, s);
  for (const auto* r : {&with, &without}) {
    REQUIRE(r->completed);
    CHECK(r->balance_holds());
    REQUIRE(r->E_initial.points >= 3);
    REQUIRE(r->E_unloading.points >= 3);
    REQUIRE(r->E_compression.points >= 3);
  }
  const double E0 = with.E_initial.slope;
  MESSAGE("initial " << E0 << " Pa; with closure: unloading " << with.E_unloading.slope / E0 << ", compression "
          << with.E_compression.slope / E0 << "; without: unloading " << without.E_unloading.slope / E0
          << ", compression " << without.E_compression.slope / E0 << " (x initial)");
  // Same lattice, same first loading: the closure acts only on the few damaged
  // beams that the lateral contraction compresses (measured 0.25%).
  DBM_CHECK_CLOSE(without.E_initial.slope, E0, 0.02, 0.0);
  // The tensile unloading is damaged in both.
  CHECK(with.E_unloading.slope < 0.3 * E0);
  // With closure the compressive reloading is as stiff as the first loading
  // (measured 1.08: the closed faces carry E0 A_voronoi / L0, more than the beam).
  CHECK(with.E_compression.slope > 0.85 * E0);
  CHECK(with.E_compression.slope < 1.5 * E0);
  // Without closure it keeps the damaged stiffness of the unloading (measured 0.042 and 0.042).
  CHECK(without.E_compression.slope < 0.3 * E0);
  DBM_CHECK_CLOSE(without.E_compression.slope, without.E_unloading.slope, 0.3, 0.0);
}

TEST_CASE("tension, unloading, compression with friction: booked balance, a stiffer reloading that grows with mu") {
  // What friction changes in Fig. 13's test (docs/friction.md): the closing
  // faces stick, so the compressive reloading is stiffer, more so with mu;
  // the residual strain at zero stress moves little (the faces are still open
  // there), so it is only checked to be there.
  auto o = small(ex::loading_program::tension_unload_compression);
  o.max_strain = 1.2e-3;
  const auto s = ex::build_cylinder(o);
  using friction_model = dbm::model<dbm::effect::all | dbm::effect::friction>;
  std::vector<double> stiffness, friction;
  for (double mu : {0.0, 0.5, 1.0}) {
    auto om = o;
    om.friction = mu;
    const auto r = mu > 0 ? ex::run_cylinder_test<friction_model>(om, s) : ex::run_cylinder_test<ex::with_closure>(om, s);
    REQUIRE(r.completed);
    CHECK(r.balance_holds());  // friction's dissipation booked: within 2% throughout
    REQUIRE(r.E_compression.points >= 3);
    CHECK(r.residual_strain > 0);
    CHECK(r.residual_strain < r.reversal_strain);
    stiffness.push_back(r.E_compression.slope / r.E_initial.slope);
    friction.push_back(r.curve.back().energy.friction);
    MESSAGE("mu " << mu << ": residual strain " << r.residual_strain << " (reversal at " << r.reversal_strain
                  << "), compression / initial E " << stiffness.back() << ", friction "
                  << r.curve.back().energy.friction << " J of " << r.curve.back().energy.external_work
                  << " J supplied, largest balance error " << r.max_energy_error);
  }
  CHECK(friction[0] == 0);
  CHECK(friction[1] > 0);
  CHECK(friction[2] > 0);
  CHECK(stiffness[1] > stiffness[0]);
  CHECK(stiffness[2] > stiffness[1]);
}

#endif  // DBM_CYLINDER_TESTS_SANITIZED

TEST_CASE("restart: a run continued from its checkpoint is the uninterrupted run, bit for bit") {
  // 80 elements at 400 mm/s (also under the sanitizers); a checkpoint every 50
  // steps, the copy kept past the peak: the curve, the snapshots and every
  // result of the continued run are the uninterrupted run's.
  auto o = small(ex::loading_program::tension, 1);
  o.elements = 80;
  o.speed = 0.4;
  o.checkpoint_every = 50;
  o.checkpoint_path = restart_temp("tiny.ckpt");
  const std::string kept = restart_temp("tiny_kept.ckpt");
  const auto s = ex::build_cylinder(o);
  double peak = 0;
  checkpoint_copier copy{o.checkpoint_path, kept, [&peak](const ex::curve_point& p) {
    peak = std::max(peak, p.stress);
    return p.stress < 0.8 * peak;
  }};
  const auto whole = ex::run_cylinder_test<ex::with_closure>(o, s, copy);
  REQUIRE(copy.copied);
  auto again = o;
  again.restart_path = kept;
  const auto continued = ex::run_cylinder_test<ex::with_closure>(again, s);
  MESSAGE("80 elements: continued from step " << continued.restart_step << " of " << whole.steps);
  CHECK(continued.restart_step > 0);
  CHECK(continued.restart_step < whole.steps);
  require_same_run(whole, continued);

  // Refused, naming the file: another run's options, a lattice-only file, an
  // observer that cannot resume.
  auto faster = again;
  faster.speed = 0.5;
  CHECK_THROWS_WITH_AS(ex::run_cylinder_test<ex::with_closure>(faster, s),
                       doctest::Contains(("checkpoint '" + kept + "' is of another run: it was written with 'speed").c_str()),
                       dbm::io_error);
  auto split = again;
  split.dissipation_split = true;
  CHECK_THROWS_WITH_AS(ex::run_cylinder_test<ex::with_closure>(split, s), doctest::Contains("dissipation_split = 0"),
                       dbm::io_error);
  CHECK_THROWS_WITH_AS(ex::run_cylinder_test<ex::without_closure>(again, s), doctest::Contains("another"),
                       dbm::io_error);
  CHECK_THROWS_WITH_AS(ex::run_cylinder_test<ex::with_closure>(again, s, cannot_resume{}),
                       doctest::Contains("resume"), dbm::parameter_error);
  std::filesystem::remove(o.checkpoint_path);
  std::filesystem::remove(kept);
}

#ifndef DBM_CYLINDER_TESTS_SANITIZED
TEST_CASE("restart inside the velocity reversal of tension-unload-compression, dissipation split on") {
  // The run's phase (leg, the reversal's ramp, the split's booking) is in the
  // checkpoint: continued from a step inside the 2e-5 s ramp, the run is the
  // uninterrupted one bit for bit.
  auto o = small(ex::loading_program::tension_unload_compression);
  o.max_strain = 1.2e-3;
  o.dissipation_split = true;
  o.checkpoint_every = 100;
  o.checkpoint_path = restart_temp("reversal.ckpt");
  const std::string kept = restart_temp("reversal_kept.ckpt");
  const auto s = ex::build_cylinder(o);
  long reversal_step = -1;
  checkpoint_copier copy{o.checkpoint_path, kept, [&reversal_step](const ex::curve_point& p) {
    if (p.leg == 1 && reversal_step < 0) reversal_step = p.step;
    return reversal_step >= 0 && p.step >= reversal_step + 150;
  }};
  const auto whole = ex::run_cylinder_test<ex::with_closure>(o, s, copy);
  REQUIRE(whole.completed);
  REQUIRE(copy.copied);
  auto again = o;
  again.restart_path = kept;
  const auto continued = ex::run_cylinder_test<ex::with_closure>(again, s);
  const double ramp_steps = o.reversal_ramp_s / whole.dt;
  MESSAGE("reversal at step " << reversal_step << ", ramp " << ramp_steps << " steps; continued from step "
          << continued.restart_step << " of " << whole.steps);
  CHECK(continued.restart_step >= reversal_step);
  CHECK(double(continued.restart_step) < double(reversal_step) + ramp_steps);
  require_same_run(whole, continued);
  CHECK(whole.curve.back().energy.dissipation_split.on);
  std::filesystem::remove(o.checkpoint_path);
  std::filesystem::remove(kept);
}
#endif

}  // TEST_SUITE

#endif  // DBM_TEST_HAVE_SPECIMEN
