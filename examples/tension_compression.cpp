// Tension, unloading and compression of the cylinder of paper 3.3 (Fig. 13):
// the unilateral effect.  The specimen is stretched past its peak until the
// stress has fallen to --unload-at of the peak, then the end velocity reverses
// (a short ramp) and the specimen is compressed until the compressive stress
// reaches --compress-to times the tensile peak.  With closure (eq 13-14) the
// compressive reloading recovers the initial stiffness; without it, it keeps
// the damaged stiffness of the unloading.
//
// With --friction MU > 0 a third case runs the closure with Coulomb friction
// on the closed faces (effect::friction, docs/model.md section 7.1): what the
// paper's model cannot give, a residual strain at zero stress.
//
//   tension_compression [--closure on|off|both] [--friction MU] [--unload-at F]
//                       [--compress-to F] [cylinder options] [common options]
//
// Writes DIR/<closure|no_closure|friction>/stress_strain.csv, damage snapshots,
// and DIR/summary.json with, per case, the three stiffnesses (initial loading,
// unloading, compressive reloading; least-squares slopes, Pa), their ratios,
// the residual strain where the unloading reaches zero stress, and the energy
// friction dissipated.
// Exit status 0 when the cases ran (summary.json's completed and each case's
// stop_reason say how they ended), 1 on an error.
#include "common/cylinder_cli.hpp"

#include <cstdio>

namespace {

namespace ex = dbm::examples;

template <class Model>
nlohmann::json run_case(const ex::common_options& opt, const ex::cylinder_test_options& o,
                        const dbm::lattice::specimen& s, const std::string& name, bool& all_completed) {
  const std::string dir = opt.out + "/" + name;
  ex::file_observer files(dir, opt.vtk_every);
  const auto r = ex::run_cylinder_test<Model>(o, s, files);
  files.flush();
  const double friction_J = r.curve.empty() ? 0.0 : r.curve.back().energy.friction;
  ex::summary sum;
  sum.set_options(opt);
  ex::set_cylinder_summary(sum, o, r);
  sum.write(dir);
  all_completed = all_completed && r.completed;
  const double E0 = r.E_initial.slope;
  std::printf("%-10s peak %.4g Pa; reversal at strain %.4g (stress %.4g Pa); E initial %.4g, unloading %.4g, "
              "compression %.4g GPa (%.3f x initial); zero stress at strain %.4g; friction %.4g J; %s, %.1f s\n",
              name.c_str(), r.peak_stress, r.reversal_strain, r.reversal_stress, E0 / 1e9,
              r.E_unloading.slope / 1e9, r.E_compression.slope / 1e9, E0 > 0 ? r.E_compression.slope / E0 : 0.0,
              r.residual_strain, friction_J, r.completed ? "compressive leg done" : "NOT done", r.wall_s);
  return {{"peak_stress_Pa", r.peak_stress},
          {"Gf_J_m2", r.Gf},
          {"reversal_strain", r.reversal_strain},
          {"reversal_stress_Pa", r.reversal_stress},
          {"peak_compressive_stress_Pa", r.peak_compressive_stress},
          {"E_initial_Pa", E0},
          {"E_unloading_Pa", r.E_unloading.slope},
          {"E_compression_Pa", r.E_compression.slope},
          {"unloading_over_initial", E0 > 0 ? r.E_unloading.slope / E0 : 0.0},
          {"compression_over_initial", E0 > 0 ? r.E_compression.slope / E0 : 0.0},
          {"residual_strain", std::isnan(r.residual_strain) ? nlohmann::json(nullptr) : nlohmann::json(r.residual_strain)},
          {"friction_mu", o.friction},
          {"friction_J", friction_J},
          {"max_energy_error", r.max_energy_error},
          {"energy_balance_holds", r.balance_holds()},
          {"fit_points", {r.E_initial.points, r.E_unloading.points, r.E_compression.points}},
          {"completed", r.completed},
          {"stop_reason", to_string(r.stopped)},
          {"steps", r.steps},
          {"run_wall_s", r.wall_s}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dbm cylinder tension, unloading and compression (paper 3.3, Fig. 13)"};
  ex::common_options opt;
  ex::add_common_options(app, opt, "results/tension_compression",
                         "600 elements at 50 mm/s, both cases, compressed to -1.2e-3");
  ex::cylinder_test_options o;
  ex::add_cylinder_options(app, o);
  std::string closure = "both";
  app.add_option("--closure", closure, "closure model: on, off or both")->capture_default_str()
      ->check(CLI::IsMember({"on", "off", "both"}));
  app.add_option("--unload-at", o.unload_fraction, "reverse when the post-peak stress is this fraction of the peak")
      ->capture_default_str();
  app.add_option("--compress-to", o.compress_to, "end at this compressive stress, in tensile peaks")
      ->capture_default_str();
  double friction = 0;
  ex::add_friction_option(app, friction);
  ex::lattice_cli_options lattice;
  ex::add_lattice_options(app, lattice);
  ex::add_lattice_run_options(app, lattice);
  CLI11_PARSE(app, argc, argv);
  ex::apply_lattice_defaults(app, lattice, o);
  if (opt.quick && app.count("--speed") == 0) o.speed = 0.05;
  // Without closure the compressive leg runs to -max_strain: shorter in a quick run.
  if (opt.quick && app.count("--max-strain") == 0) o.max_strain = 1.2e-3;
  o.elements = opt.elements > 0 ? opt.elements : (opt.quick ? 600 : 5700);
  o.seed = opt.seed;
  o.program = ex::loading_program::tension_unload_compression;
  try {
    const auto s = ex::build_cylinder(o, lattice);
    std::printf("cylinder R 35 mm x 70 mm: %d elements, %d beams; speed %g m/s, alpha %g\n", s.element_count(),
                s.beam_count(), o.speed, o.alpha);
    ex::summary sum;
    sum.set_options(opt);
    bool completed = true;
    nlohmann::json cases = nlohmann::json::object();
    if (closure != "off") cases["closure"] = run_case<ex::with_closure_program>(opt, o, s, "closure", completed);
    if (closure != "on") cases["no_closure"] = run_case<ex::without_closure_program>(opt, o, s, "no_closure", completed);
    if (friction > 0) {
      ex::cylinder_test_options of = o;
      of.friction = friction;
      cases["friction"] = run_case<dbm::model<dbm::effect::all | dbm::effect::friction | ex::program_effects>>(
          opt, of, s, "friction", completed);
    }
    sum.set("elements", s.element_count()).set("beams", s.beam_count()).set("steps", nullptr).set("dt", nullptr);
    ex::set_lattice_summary(sum, s, lattice);
    sum.set("protected_ends_m", o.protected_ends).set("contacts", o.contacts);
    sum.set("speed_m_s", o.speed).set("alpha", o.alpha).set("unload_fraction", o.unload_fraction);
    sum.set("compress_to", o.compress_to).set("cases", cases).set("completed", completed);
    if (friction > 0) sum.set("friction_mu", friction);
    std::printf("wrote %s\n", sum.write(opt.out).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tension_compression: %s\n", e.what());
    return 1;
  }
}
