// Tension of the cylinder of paper 3.2 (70 mm long, radius 35 mm) to complete
// failure, on the reference lattice integrator (paper Fig. 7-9, 12, Table 4).
//
//   cylinder_tension [--speed V] [--E-mu PA] [--r-mu R] [--Gf J/m2] [--eps-e E] [--alpha A]
//                    [--dt-ratio R] [--damping C] [--max-strain S] [--checkpoint-every K]
//                    [--restart FILE] [--lattice packed|voronoi] [lattice options] [--effects E]
//                    [--precision double|mixed|float] [common options]
//
// Set-up and measurements: include/dbm/verify/cylinder_test.hpp (free ends moving at
// +-V/2); the lattice options (examples/common/cylinder_cli.hpp, docs/lattice.md):
// --lattice voronoi for the Voronoi lattice (the packed-sphere one is the default,
// with non-damageable end layers, --protected-ends L, and its elastic calibration
// at set-up), --contacts on|off, --drop-faces THETA (no beam on the faces below
// THETA x the mean face), --energy-scaling; --effects drops one of
// the model's effects (docs/accuracy-cost.md); --precision
// mixed runs the beams in float with the elements in double (docs/accuracy-cost.md). The
// curve has the mid-length extensometer's strain beside the imposed one.  The run stops when
// the stress has fallen below 1% of its peak past twice the peak strain (or at
// --max-strain).  Writes DIR/stress_strain.csv,
// DIR/summary.json (peak_stress_Pa, Gf_J_m2 = area under the stress-displacement
// curve), the damage of every beam at four instants past the peak (Fig. 8 a-d:
// DIR/damage_<k>.csv and DIR/vtk/damage_<k>_*.vtp), and with --vtk-every K a VTK
// series DIR/vtk/lattice_*.vtp with .pvd collections; with --checkpoint-every K
// the state every K steps in DIR/checkpoint.bin, from which --restart
// DIR/checkpoint.bin continues the run (docs/robustness.md, "Restart").  Exit status 0 when the
// scene ran, whatever its outcome (summary.json's failed and stop_reason say it), 1 on an error.
#include "common/cylinder_cli.hpp"

#include <cstdio>

namespace {

template <class Model, class T = double, class B = T>
int run(const dbm::examples::common_options& opt, dbm::examples::cylinder_test_options o,
        dbm::examples::lattice_cli_options l, const std::string& effects = "all") {
  namespace ex = dbm::examples;
  ex::summary sum;
  sum.set_options(opt);
  // --quick: 1700 elements at 50 mm/s, the smallest size whose peak and G_f are
  // within the seeds' scatter of the paper's (docs/verification.md, "The default
  // lattice"); 600 elements give G_f 54-87 J/m^2 over three seeds.
  o.elements = opt.elements > 0 ? opt.elements : (opt.quick ? 1700 : 5700);
  o.seed = opt.seed;
  o.program = ex::loading_program::tension;
  ex::set_checkpoint_path(o, opt);
  const auto s = ex::build_cylinder(o, l);
  ex::file_observer files(opt.out, opt.vtk_every);
  std::printf("cylinder R 35 mm x 70 mm: %d elements, %d beams (coordination %.2f)\n", s.element_count(),
              s.beam_count(), s.mean_coordination());
  if (s.dropped_faces > 0)
    std::printf("drop_faces %g: %d beams of faces below %.4g m^2 not made\n", s.drop_faces, s.dropped_faces,
                s.drop_faces * s.mean_face);
  std::printf("E_mu = %.4g Pa, r_mu = %.4g, nu_mu = %.3g; G_f,I = %g J/m^2, eps_e,I = %g, alpha = %g; "
              "speed %g m/s\n", o.E_mu, o.r_mu, o.nu_mu, o.G_f, o.eps_e, o.alpha, o.speed);
  const auto r = ex::run_cylinder_test<Model, ex::file_observer&, T, B>(o, s, files);
  files.flush();
  std::printf("%d beams raised to the snap-back bound; dt = %.4g s (%g dt_crit)\n", r.raised_beams, r.dt,
              o.dt_ratio);
  // With the energy-consistent closure the lattice keeps a tail of about a
  // fifth of the peak far past it (docs/verification.md): most runs end at
  // --max-strain, and G_f is then the area up to there.
  const double end_fraction = r.curve.empty() || r.peak_stress <= 0 ? 0 : r.curve.back().stress / r.peak_stress;
  std::printf("peak stress %.4g Pa at strain %.4g; G_f = %.4g J/m^2 up to strain %.3g; %s after %ld steps (%d "
              "beams broken), %.1f s\n", r.peak_stress, r.peak_strain, r.Gf,
              r.curve.empty() ? 0.0 : r.curve.back().strain,
              r.completed ? "complete failure" : ("stopped at the maximum strain, the stress at " +
                                                  std::to_string(end_fraction) + " of the peak").c_str(),
              r.steps, r.curve.empty() ? 0 : r.curve.back().broken, r.wall_s);
  ex::set_cylinder_summary(sum, o, r);
  ex::set_lattice_summary(sum, s, l);
  sum.set("failed", r.completed).set("damping", o.damping).set("effects", effects);
  sum.set("precision", std::is_same_v<T, B> ? (sizeof(T) == 4 ? "float" : "double") : "mixed");
  std::printf("wrote %s/stress_strain.csv and %s\n", opt.out.c_str(), sum.write(opt.out).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dbm cylinder tension to failure (paper 3.2)"};
  dbm::examples::common_options opt;
  dbm::examples::add_common_options(app, opt, "results/cylinder_tension",
                                    "1700 elements at 50 mm/s, dt 0.5 dt_crit: seconds");
  dbm::examples::cylinder_test_options o;
  o.dt_ratio = dbm::examples::tension_dt_ratio;
  dbm::examples::add_cylinder_options(app, o);
  dbm::examples::lattice_cli_options lattice;
  dbm::examples::add_lattice_options(app, lattice);
  dbm::examples::add_lattice_run_options(app, lattice);
  app.add_option("--damping", o.damping, "local numerical damping in [0, 1) (0: off)")->capture_default_str();
  dbm::examples::add_checkpoint_options(app, o);
  // The accuracy-cost knobs (docs/accuracy-cost.md): curvilinear rule and scalar type.
  std::string rule = "second_order", precision = "double";
  app.add_option("--rule", rule, "curvilinear rule: second_order (default), gl2, gl3, gl5")
      ->check(CLI::IsMember({"second_order", "gl2", "gl3", "gl5"}));
  app.add_option("--precision", precision,
                 "scalar types: double (default), float (everywhere), or mixed (elements, their "
                 "velocities and the load sums in double, the beams in float; docs/accuracy-cost.md)")
      ->check(CLI::IsMember({"double", "float", "mixed"}));
  std::string effects = "all";
  dbm::examples::add_effects_option(app, effects);
  dbm::examples::add_friction_option(app, o.friction);
  CLI11_PARSE(app, argc, argv);
  dbm::examples::apply_lattice_defaults(app, lattice, o);
  if (opt.quick && app.count("--speed") == 0) o.speed = 0.05;
  try {
    namespace fx = dbm::effect;
    namespace cv = dbm::curvilinear;
    effects = dbm::examples::effects_with_friction(effects, o.friction);
    // Every model carries effect::damage_factor (program_effects: the protected end layers).
    constexpr unsigned F = dbm::examples::program_effects;
    if (effects != "all") {
      if (o.damping > 0 || rule != "second_order" || precision != "double")
        throw dbm::parameter_error("effects", 0.0, "all with --damping, --rule or --precision");
      return dbm::examples::with_effects<F>(effects, [&](auto model) {
        return run<decltype(model)>(opt, o, lattice, effects);
      });
    }
    if (rule != "second_order" || precision != "double") {
      if (o.damping > 0) throw dbm::parameter_error("damping", o.damping, "0 with --rule or --precision");
      if (precision != "double" && rule != "second_order")
        throw dbm::parameter_error("precision", 0.0, "double with --rule (one knob at a time)");
      if (precision == "float") return run<dbm::model<fx::all | F>, float>(opt, o, lattice);
      if (precision == "mixed") return run<dbm::model<fx::all | F>, double, float>(opt, o, lattice);
      if (rule == "gl2") return run<dbm::model<fx::all | F, cv::gauss_legendre<2>>>(opt, o, lattice);
      if (rule == "gl3") return run<dbm::model<fx::all | F, cv::gauss_legendre<3>>>(opt, o, lattice);
      return run<dbm::model<fx::all | F, cv::gauss_legendre<5>>>(opt, o, lattice);
    }
    return o.damping > 0 ? run<dbm::model<fx::all | fx::damping | F>>(opt, o, lattice)
                         : run<dbm::model<fx::all | F>>(opt, o, lattice);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cylinder_tension: %s\n", e.what());
    return 1;
  }
}
