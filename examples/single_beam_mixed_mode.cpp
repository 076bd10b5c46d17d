// Single-beam mixed-mode check (paper 2.6, Fig. 5): one beam loaded to rupture
// by an imposed elongation and torsion rotation in a fixed ratio, for beta from
// 0 (pure tension) to infinity (pure torsion).
//
//   single_beam_mixed_mode [--out DIR] [--steps N] [--betas N] [--quick] [--float]
//
// Writes DIR/single_beam.csv (beta,Gf_mixed,Gf_I_part,Gf_II_part,W_dissipated,W_I,W_II;
// J/m^2 of beam section; beta = inf written as inf), DIR/single_beam_paths.csv
// (proportional paths in tension with torsion, C-shaped bending, S-shaped shear
// and random directions, for the published law and the energy-conjugate
// variant: family,phi,seed,law,beta_onset,beta_break,Gf_onset,promise,
// promise_break,W_dissipated,W_kernel,broke) and DIR/summary.json.  The
// common options --seed, --elements, --threads and --vtk-every are accepted and
// have no effect (one beam, no randomness): the summary lists them as unused.
// scripts/plot_single_beam.py turns the CSV into single_beam.png.  Exit status 0
// when the check ran (all_broke in summary.json says whether every beam broke), 1
// on an error.
#include <dbm/verify/single_beam.hpp>

#include "common/example_cli.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <vector>

int main(int argc, char** argv) {
  CLI::App app{"dbm single-beam mixed-mode check (paper 2.6, Fig. 5)"};
  dbm::examples::common_options opt;
  dbm::verify::single_beam_setup setup;
  int n_betas = 41;
  bool use_float = false;
  dbm::examples::add_common_options(app, opt, "results/single_beam",
                                    "fewer increments (2000) and betas (31): runs in well under a second");
  app.add_option("--steps", setup.steps, "load increments to rupture")
      ->capture_default_str()->check(CLI::Range(100, 100000000));
  app.add_option("--betas", n_betas, "log-spaced beta values in [1e-3, 1e3], plus 0 and inf")
      ->capture_default_str()->check(CLI::Range(2, 100000));
  app.add_flag("--float", use_float, "run the kernel in float instead of double");
  CLI11_PARSE(app, argc, argv);
  const std::string& out_dir = opt.out;
  if (opt.quick) setup.steps = 2000, n_betas = 31;

  std::vector<double> betas{0.0};
  for (int i = 0; i < n_betas; ++i) betas.push_back(std::pow(10.0, -3.0 + 6.0 * i / (n_betas - 1)));
  betas.push_back(std::numeric_limits<double>::infinity());

  const double area = 3.14159265358979323846 * setup.radius * setup.radius;
  std::printf("single beam: L0 = %g m, radius = %g m, E0 = %g Pa, nu = %g, A = A_voronoi = %g m^2\n",
              setup.L0, setup.radius, setup.E0, setup.nu, area);
  std::printf("damage law: G_f,I = %g J/m^2, eps_e,I = %g, alpha = %g; %d increments, %s\n",
              setup.G_f_I, setup.eps_e_I, setup.alpha, setup.steps, use_float ? "float" : "double");

  dbm::examples::summary summary;  // wall_s from here
  std::filesystem::create_directories(out_dir);
  const std::string csv_path = out_dir + "/single_beam.csv";
  std::ofstream csv(csv_path);
  csv << "beta,Gf_mixed,Gf_I_part,Gf_II_part,W_dissipated,W_I,W_II\n";
  csv.precision(10);
  double worst_vs_predicted = 0, worst_kernel = 0;
  bool all_broke = true;
  std::printf("%12s %10s %10s %10s %12s %10s %10s %9s\n", "beta", "Gf_mixed", "Gf_I", "Gf_II",
              "W_diss", "W_I", "W_II", "W/Gf");
  for (double beta : betas) {
    const auto r = use_float ? dbm::verify::run_single_beam<float>(setup, beta)
                             : dbm::verify::run_single_beam<double>(setup, beta);
    all_broke = all_broke && r.broke;
    worst_vs_predicted = std::max(worst_vs_predicted, std::abs(r.W_dissipated / r.W_predicted - 1));
    worst_kernel = std::max(worst_kernel,
                            std::abs((r.W_kernel_I + r.W_kernel_II) / r.W_dissipated - 1));
    if (std::isinf(beta)) csv << "inf";
    else csv << beta;
    csv << ',' << r.Gf_mixed << ',' << r.Gf_I_part << ',' << r.Gf_II_part << ',' << r.W_dissipated
        << ',' << r.W_I << ',' << r.W_II << '\n';
    std::printf("%12.4g %10.4f %10.4f %10.4f %12.4f %10.4f %10.4f %9.4f\n", beta, r.Gf_mixed,
                r.Gf_I_part, r.Gf_II_part, r.W_dissipated, r.W_I, r.W_II,
                r.W_dissipated / r.Gf_mixed);
  }
  csv.close();
  if (!csv) {
    std::fprintf(stderr, "writing %s failed\n", csv_path.c_str());
    return 1;
  }

  // Proportional paths in every mode, for the published law and the
  // energy-conjugate variant (docs/single-beam.md, "Every mode").
  namespace fx = dbm::effect;
  using published = dbm::model<fx::damage | fx::mode_II | fx::torsion>;
  using conjugate = dbm::model<fx::damage | fx::mode_II | fx::torsion | fx::energy_conjugate>;
  using dbm::verify::path_family;
  const std::string paths_path = out_dir + "/single_beam_paths.csv";
  std::ofstream paths(paths_path);
  paths << "family,phi,seed,law,beta_onset,beta_break,Gf_onset,promise,promise_break,W_dissipated,"
           "W_kernel,broke\n";
  paths.precision(10);
  double worst_conjugate = 0, worst_conjugate_random = 0;
  auto run_path = [&](path_family f, double phi, unsigned seed) {
    const auto path = dbm::verify::family_path(f, setup, phi, seed);
    auto run = [&](auto model) {
      using M = decltype(model);
      return use_float ? dbm::verify::run_single_beam_path<M, float>(setup, path)
                       : dbm::verify::run_single_beam_path<M, double>(setup, path);
    };
    for (int law = 0; law < 2; ++law) {
      const auto r = law == 0 ? run(published{}) : run(conjugate{});
      all_broke = all_broke && r.broke;
      if (law == 1) {
        // Constant mixity: the promise; a drifting one (random): between its ends.
        const double lo = std::min(r.promise, r.promise_break), hi = std::max(r.promise, r.promise_break);
        const double dev = r.W_dissipated < lo ? 1 - r.W_dissipated / lo
                                               : (r.W_dissipated > hi ? r.W_dissipated / hi - 1 : 0.0);
        double& worst = f == path_family::random_direction ? worst_conjugate_random : worst_conjugate;
        worst = std::max(worst, dev);
      }
      paths << dbm::verify::path_family_name(f) << ',';
      if (f == path_family::random_direction) paths << "nan";
      else paths << phi;
      paths << ',' << seed << ',' << (law == 0 ? "published" : "energy_conjugate") << ',' << r.beta_onset
            << ',' << r.beta_break << ',' << r.Gf_onset << ',' << r.promise << ',' << r.promise_break
            << ',' << r.W_dissipated << ',' << r.W_kernel << ',' << (r.broke ? 1 : 0) << '\n';
    }
  };
  const int n_phi = opt.quick ? 7 : 19, n_random = opt.quick ? 6 : 24;
  for (path_family f : {path_family::tension_torsion, path_family::tension_bending, path_family::tension_shear})
    for (int i = 0; i < n_phi; ++i) run_path(f, 1.5707963267948966 * i / (n_phi - 1), 0);
  for (int seed = 0; seed < n_random; ++seed) run_path(path_family::random_direction, 0.0, unsigned(seed));
  paths.close();
  if (!paths) {
    std::fprintf(stderr, "writing %s failed\n", paths_path.c_str());
    return 1;
  }
  std::printf("paths in every mode: energy-conjugate variant against its promise: max deviation %.3e "
              "(torsion, bending, shear), %.3e outside the promise range (random directions)\n",
              worst_conjugate, worst_conjugate_random);

  std::vector<std::string> unused;
  for (const char* o : {"--seed", "--elements", "--threads", "--vtk-every"}) {
    unused.push_back(o);
    if (app.count(o)) std::printf("note: %s has no effect on the single-beam check\n", o);
  }
  summary.set("elements", 2)
      .set("beams", 1)
      .set("steps", setup.steps)
      .set("dt", nullptr)  // quasi-static load increments: no time step
      .set("betas", betas.size())
      .set("scalar", use_float ? "float" : "double")
      .set("beam", nlohmann::json{{"L0_m", setup.L0}, {"radius_m", setup.radius}, {"E0_Pa", setup.E0},
                                  {"nu", setup.nu}, {"A_voronoi_m2", area}})
      .set("damage", nlohmann::json{{"G_f_I_J_m2", setup.G_f_I}, {"eps_e_I", setup.eps_e_I},
                                    {"alpha", setup.alpha}})
      .set("all_broke", all_broke)
      .set("max_rel_dev_W_vs_predicted", worst_vs_predicted)
      .set("max_rel_dev_kernel_vs_work", worst_kernel)
      .set("paths_phis", n_phi)
      .set("paths_random", n_random)
      .set("max_rel_dev_energy_conjugate_vs_promise", worst_conjugate)
      .set("max_rel_dev_energy_conjugate_random_vs_promise_range", worst_conjugate_random)
      .set_options(opt)
      .set("unused_options", unused);
  summary.write(out_dir);
  const double wall = summary.json()["wall_s"];
  std::printf("max |W / W_predicted - 1| = %.3e, max |kernel / work - 1| = %.3e, all broke: %s\n",
              worst_vs_predicted, worst_kernel, all_broke ? "yes" : "NO");
  std::printf("wrote %s, %s and %s/summary.json (%.2f s)\n", csv_path.c_str(), paths_path.c_str(),
              out_dir.c_str(), wall);
  return 0;
}
