// Compression of the cylinder of paper 3.3 (Fig. 14-19) between frictionless
// plates (--ends free: only the axial velocity of the end layers is imposed) or
// clamped ones (--ends clamped: lateral motion and rotations of the end layers
// held), past the peak into the softening.  Compression needs the closure model
// (eq 13-14), which is on.
//
//   cylinder_compression [--ends free|clamped] [--end-at F] [cylinder options]
//                        [--checkpoint-every K] [--restart FILE]
//                        [--lattice packed|voronoi] [lattice options] [--effects E] [common options]
//
// The packed lattice (default) runs with contacts between unbonded elements
// (--contacts, docs/model.md section 8.7).
//
// Writes DIR/stress_strain.csv (stress tension positive), DIR/summary.json
// (peak_compressive_stress_Pa, and with --tensile-peak the compression/tension
// ratio), the damage of every beam at four instants past the peak
// (DIR/damage_<k>.csv, DIR/vtk/damage_<k>_*.vtp).  The run ends when |stress|
// has fallen to --end-at of the peak past the peak, or at --max-strain
// (summary.json's stop_reason); exit status 0 when the scene ran, 1 on an error.  With --checkpoint-every K the state every K steps
// in DIR/checkpoint.bin, from which --restart DIR/checkpoint.bin continues the
// run (docs/robustness.md, "Restart").
#include "common/cylinder_cli.hpp"

#include <cstdio>

int main(int argc, char** argv) {
  namespace ex = dbm::examples;
  CLI::App app{"dbm cylinder compression, free or clamped ends (paper 3.3)"};
  ex::common_options opt;
  ex::add_common_options(app, opt, "results/cylinder_compression", "1700 elements at 250 mm/s");
  ex::cylinder_test_options o;
  o.max_strain = 1e-2;
  ex::add_cylinder_options(app, o);
  ex::add_checkpoint_options(app, o);
  std::string ends = "free";
  double tensile_peak = 0;
  app.add_option("--ends", ends, "end plates: free (frictionless) or clamped")->capture_default_str()
      ->check(CLI::IsMember({"free", "clamped"}));
  app.add_option("--end-at", o.compression_end_fraction, "end when |stress| is this fraction of the peak")
      ->capture_default_str();
  app.add_option("--tensile-peak", tensile_peak, "tensile strength of the same lattice (Pa), for the ratio")
      ->check(CLI::PositiveNumber);
  ex::lattice_cli_options lattice;
  ex::add_lattice_options(app, lattice);
  ex::add_lattice_run_options(app, lattice);
  std::string effects = "all";
  ex::add_effects_option(app, effects);
  ex::add_friction_option(app, o.friction);
  CLI11_PARSE(app, argc, argv);
  ex::apply_lattice_defaults(app, lattice, o);
  if (opt.quick && app.count("--speed") == 0) o.speed = 0.25;
  // --quick: the quick tension's 1700 elements, so that the main job's ratio of
  // the two peaks compares one lattice (250 mm/s: seconds; the peak is higher at
  // that speed than at the paper's, docs/verification.md section 5).
  o.elements = opt.elements > 0 ? opt.elements : (opt.quick ? 1700 : 5700);
  o.seed = opt.seed;
  o.program = ex::loading_program::compression;
  try {
    effects = ex::effects_with_friction(effects, o.friction);
    ex::set_checkpoint_path(o, opt);
    o.ends = ex::parse_end_condition(ends);
    ex::summary sum;
    sum.set_options(opt);
    const auto s = ex::build_cylinder(o, lattice);
    std::printf("cylinder R 35 mm x 70 mm: %d elements, %d beams (%s lattice); %s ends; speed %g m/s, "
                "alpha %g; effects %s\n", s.element_count(), s.beam_count(), dbm::lattice::to_string(s.lattice),
                ends.c_str(), o.speed, o.alpha, effects.c_str());
    ex::file_observer files(opt.out, opt.vtk_every);
    const auto r = ex::with_effects<ex::program_effects>(effects, [&](auto model) {
      return ex::run_cylinder_test<decltype(model)>(o, s, files);
    });
    files.flush();
    std::printf("compressive peak %.4g Pa at strain %.4g; %s after %ld steps (%d beams broken), %.1f s\n",
                r.peak_compressive_stress, r.peak_compressive_strain,
                r.completed ? "softening reached" : "NOT past the peak", r.steps,
                r.curve.empty() ? 0 : r.curve.back().broken, r.wall_s);
    ex::set_cylinder_summary(sum, o, r);
    ex::set_lattice_summary(sum, s, lattice);
    sum.set("effects", effects);
    if (tensile_peak > 0) {
      sum.set("tensile_peak_Pa", tensile_peak).set("compression_tension_ratio", r.peak_compressive_stress / tensile_peak);
      std::printf("compression / tension = %.3g\n", r.peak_compressive_stress / tensile_peak);
    }
    std::printf("wrote %s/stress_strain.csv and %s\n", opt.out.c_str(), sum.write(opt.out).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cylinder_compression: %s\n", e.what());
    return 1;
  }
}
