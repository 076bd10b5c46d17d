// Convergence of the cylinder tension with the number of elements (paper Fig.
// 10-11): for each size and seed, the tension test of cylinder_tension, its
// peak stress, its G_f (area under the stress-displacement curve) and its wall
// time.  Each run is one line of DIR/convergence.csv as soon as it ends (a long
// sweep keeps what it has done); per size, the mean and the spread go to
// DIR/summary.json.  The stress-strain curve of each run is
// DIR/n<elements>_s<seed>/stress_strain.csv.
//
//   convergence [--sizes N,N,...] [--seeds K] [cylinder options] [common options]
//
// --elements N runs the single size N; --seed S is the first seed.  Exit status
// 0 when every run ran (all_failed in summary.json says whether each failed
// completely), 1 on an error.
#include "common/cylinder_cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  namespace ex = dbm::examples;
  CLI::App app{"dbm convergence of the cylinder tension with the element count (paper Fig. 10-11)"};
  ex::common_options opt;
  ex::add_common_options(app, opt, "results/convergence", "600 and 1700 elements, 2 seeds each, at 100 mm/s (the packed lattice needs 600 to reach its solid fraction)");
  ex::cylinder_test_options o;
  o.dt_ratio = ex::tension_dt_ratio;
  ex::add_cylinder_options(app, o);
  std::vector<int> sizes{1700, 5700, 13000, 22000};
  int seeds = 5;
  app.add_option("--sizes", sizes, "element counts")->delimiter(',')->check(CLI::Range(2, 100000000));
  app.add_option("--seeds", seeds, "seeds per size (from --seed on)")->capture_default_str()->check(CLI::Range(1, 1000));
  ex::lattice_cli_options lattice;
  ex::add_lattice_options(app, lattice);
  ex::add_lattice_run_options(app, lattice);
  CLI11_PARSE(app, argc, argv);
  ex::apply_lattice_defaults(app, lattice, o);
  if (opt.quick) {
    if (app.count("--sizes") == 0) sizes = {600, 1700};
    if (app.count("--seeds") == 0) seeds = 2;
    if (app.count("--speed") == 0) o.speed = 0.1;
  }
  if (opt.elements > 0) sizes = {opt.elements};
  o.program = ex::loading_program::tension;
  o.snapshot_fractions.clear();
  try {
    std::filesystem::create_directories(opt.out);
    dbm::lattice::csv_writer csv(opt.out + "/convergence.csv",
                                 {"elements", "seed", "beams", "raised_beams", "E_mu_Pa", "r_mu", "peak_stress_Pa",
                                  "peak_strain", "Gf_J_m2", "failed", "steps", "dt_s", "wall_s"});
    ex::summary sum;
    sum.set_options(opt);
    nlohmann::json per_size = nlohmann::json::array();
    bool all_failed = true, all_balanced = true;
    long steps = 0;
    for (int n : sizes) {
      std::vector<double> peaks, gfs, walls;
      double worst_balance = 0;
      for (int k = 0; k < seeds; ++k) {
        o.elements = n;
        o.seed = opt.seed + std::uint64_t(k);
        const auto s = ex::build_cylinder(o, lattice);
        const std::string dir = opt.out + "/n" + std::to_string(n) + "_s" + std::to_string(o.seed);
        ex::file_observer files(dir, 0);
        const auto t0 = std::chrono::steady_clock::now();
        const auto r = ex::run_cylinder_test<ex::with_closure_program>(o, s, files);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        csv.row({double(r.elements), double(o.seed), double(r.beams), double(r.raised_beams), o.E_mu, o.r_mu,
                 r.peak_stress,
                 r.peak_strain, r.Gf, double(r.completed), double(r.steps), r.dt, wall});
        csv.flush();
        std::printf("%6d elements, seed %llu: peak %.4g Pa, G_f %.4g J/m^2, %s, %ld steps, %.1f s\n", r.elements,
                    static_cast<unsigned long long>(o.seed), r.peak_stress, r.Gf, r.completed ? "failed" : "NOT failed",
                    r.steps, wall);
        std::fflush(stdout);
        all_failed = all_failed && r.completed;
        worst_balance = std::max(worst_balance, r.max_energy_error);
        all_balanced = ex::report_energy_balance(r.max_energy_error) && all_balanced;
        steps += r.steps;
        peaks.push_back(r.peak_stress), gfs.push_back(r.Gf), walls.push_back(wall);
      }
      using dbm::examples::mean;
      using dbm::examples::sample_stdev;
      per_size.push_back({{"elements", n}, {"seeds", seeds},
                          {"peak_stress_Pa", {{"mean", mean(peaks)}, {"std", sample_stdev(peaks)},
                                              {"min", *std::min_element(peaks.begin(), peaks.end())},
                                              {"max", *std::max_element(peaks.begin(), peaks.end())}}},
                          {"Gf_J_m2", {{"mean", mean(gfs)}, {"std", sample_stdev(gfs)},
                                       {"min", *std::min_element(gfs.begin(), gfs.end())},
                                       {"max", *std::max_element(gfs.begin(), gfs.end())}}},
                          {"wall_s_mean", mean(walls)}, {"max_energy_error", worst_balance}});
    }
    sum.set("elements", sizes).set("beams", nullptr).set("steps", steps).set("dt", nullptr);
    sum.set("lattice", lattice.lattice).set("protected_ends_m", o.protected_ends);
    sum.set("elastic_calibration_at_setup", lattice.calibrate);
    sum.set("speed_m_s", o.speed).set("dt_ratio", o.dt_ratio).set("E_mu_Pa", o.E_mu).set("r_mu", o.r_mu);
    sum.set("G_f_I_J_m2", o.G_f);
    sum.set("eps_e_I", o.eps_e).set("alpha", o.alpha).set("sizes", per_size).set("all_failed", all_failed);
    sum.set("energy_balance_holds", all_balanced);
    std::printf("wrote %s/convergence.csv and %s\n", opt.out.c_str(), sum.write(opt.out).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "convergence: %s\n", e.what());
    return 1;
  }
}
