// Elastic calibration of the micro parameters (paper 3.1, Table 3): r_mu for a
// target macro Poisson ratio and E_mu for a target macro Young modulus, on the
// cylinder of paper 3.2 (70 mm long, radius 35 mm), by static small-strain
// tension tests of the lattice (dbm/lattice/elastic.hpp).
//
//   calibrate [--elements N] [--seed S] [--seeds K] [--E-target PA] [--nu-target NU]
//             [--nu-mu NU] [--quick] [--out DIR]
//
// Writes DIR/calibration.csv (one row per seed) and DIR/summary.json with
// E_mu_Pa, r_mu, E_macro_Pa, nu_macro (means over the seeds) and their spread.
#include <dbm/lattice/elastic.hpp>
#include <dbm/lattice/specimen.hpp>

#include "common/cylinder_cli.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

int main(int argc, char** argv) {
  CLI::App app{"dbm elastic calibration of r_mu and E_mu on the paper's cylinder"};
  dbm::examples::common_options opt;
  dbm::examples::add_common_options(app, opt, "results/calibrate", "1700 elements, one seed");
  int seeds = 1;
  double E_target = 39.4e9, nu_target = 0.2, nu_mu = 0.3;
  app.add_option("--seeds", seeds, "number of lattices (seeds S, S+1, ...)")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  app.add_option("--E-target", E_target, "macro Young modulus to reach, Pa (paper: 39.4e9)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--nu-target", nu_target, "macro Poisson ratio to reach (paper: 0.2)")
      ->capture_default_str()->check(CLI::Range(-0.99, 0.49));
  app.add_option("--nu-mu", nu_mu, "micro Poisson ratio of the beams (paper: 0.3)")
      ->capture_default_str()->check(CLI::Range(-0.99, 0.49));
  dbm::examples::lattice_cli_options lattice;
  dbm::examples::add_lattice_options(app, lattice);
  CLI11_PARSE(app, argc, argv);
  const int elements = opt.elements > 0 ? opt.elements : (opt.quick ? 1700 : 5700);
  if (opt.quick && opt.elements == 0) seeds = 1;

  try {
    dbm::examples::summary sum;
    sum.set_options(opt);
    std::filesystem::create_directories(opt.out);
    dbm::lattice::csv_writer csv(opt.out + "/calibration.csv",
                                 {"seed", "elements", "beams", "mean_coordination", "r_mu", "E_mu_Pa",
                                  "E_macro_Pa", "nu_macro", "solves", "wall_s"});
    std::printf("calibrating on the cylinder (radius 35 mm, length 70 mm), ~%d elements, %d seed(s)\n"
                "targets: E_M = %.4g Pa, nu_M = %.4g; nu_mu = %.3g\n",
                elements, seeds, E_target, nu_target, nu_mu);
    std::vector<double> r_mu, E_mu, E_M, nu_M;
    int beams = 0, n_el = 0;
    for (int k = 0; k < seeds; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const dbm::lattice::specimen_options so =
          dbm::examples::specimen_options_of(opt.seed + std::uint64_t(k), elements,
                                             dbm::lattice::specimen_options{}.r_mu, lattice);
      const auto s = dbm::lattice::build_specimen(dbm::lattice::cylinder{0.035, 0.070}, so);
      const auto c = dbm::lattice::calibrate_elastic(s, E_target, nu_target, nu_mu);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      csv.row({double(so.seed), double(s.element_count()), double(s.beams.size()), s.mean_coordination(),
               c.r_mu, c.E_mu, c.E_macro, c.nu_macro, double(c.evaluations), wall});
      std::printf("seed %llu: %d elements, %zu beams (coordination %.2f): r_mu = %.4f, E_mu = %.4g Pa"
                  " -> E_M = %.4g Pa, nu_M = %.4f (%d solves, %.1f s)\n",
                  static_cast<unsigned long long>(so.seed), s.element_count(), s.beams.size(),
                  s.mean_coordination(), c.r_mu, c.E_mu, c.E_macro, c.nu_macro, c.evaluations, wall);
      r_mu.push_back(c.r_mu), E_mu.push_back(c.E_mu), E_M.push_back(c.E_macro), nu_M.push_back(c.nu_macro);
      beams = int(s.beams.size()), n_el = s.element_count();
    }
    using dbm::examples::mean;
    using dbm::examples::sample_stdev;
    sum.set("elements", n_el).set("beams", beams).set("steps", nullptr).set("dt", nullptr);
    sum.set("lattice", lattice.lattice).set("drop_faces", lattice.drop_faces);
    if (lattice.lattice == "packed")
      sum.set("packing", nlohmann::json{{"solid_fraction", lattice.packing.solid_fraction},
                                        {"radius_spread", lattice.packing.radius_spread},
                                        {"contact_gap", lattice.packing.contact_gap}});
    sum.set("seeds", seeds).set("E_target_Pa", E_target).set("nu_target", nu_target).set("nu_mu", nu_mu);
    sum.set("E_mu_Pa", mean(E_mu)).set("r_mu", mean(r_mu)).set("E_macro_Pa", mean(E_M)).set("nu_macro", mean(nu_M));
    sum.set("E_mu_Pa_std", sample_stdev(E_mu)).set("r_mu_std", sample_stdev(r_mu));
    sum.set("E_mu_Pa_range", std::vector<double>{*std::min_element(E_mu.begin(), E_mu.end()),
                                                 *std::max_element(E_mu.begin(), E_mu.end())});
    sum.set("r_mu_range", std::vector<double>{*std::min_element(r_mu.begin(), r_mu.end()),
                                              *std::max_element(r_mu.begin(), r_mu.end())});
    const std::string path = sum.write(opt.out);
    std::printf("mean over %d seed(s): r_mu = %.4f (std %.2g), E_mu = %.4g Pa (std %.2g)\n", seeds,
                mean(r_mu), sample_stdev(r_mu), mean(E_mu), sample_stdev(E_mu));
    std::printf("wrote %s/calibration.csv and %s\n", opt.out.c_str(), path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calibrate: %s\n", e.what());
    return 1;
  }
  return 0;
}
