// Builds a specimen lattice (dbm/lattice/specimen.hpp) and reports what it is:
// element and beam counts, mean coordination, minimum distance, Voronoi face
// areas, and the integrator's critical time step for a material; optionally a
// VTK snapshot of the lattice for ParaView.
//
//   specimen_info [--shape cylinder|prism|plate] [--elements N] [--seed S] [--r-mu R]
//                 [--E-mu PA] [--vtk] [--out DIR]
//
// Shapes: the cylinder of paper 3.2 (radius 35 mm, length 70 mm), a 70 mm cube,
// the 200 x 200 x 50 mm plate of paper 4 with its single notch.
#include <dbm/lattice/integrator.hpp>
#include <dbm/lattice/output.hpp>
#include <dbm/lattice/specimen.hpp>

#include "common/example_cli.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

int main(int argc, char** argv) {
  CLI::App app{"dbm specimen lattice: counts, coordination, time step, VTK"};
  dbm::examples::common_options opt;
  dbm::examples::add_common_options(app, opt, "results/specimen", "1700 elements");
  std::string shape = "cylinder";
  double r_mu = 0.6, E_mu = 100e9;
  bool vtk = false;
  app.add_option("--shape", shape, "cylinder, prism or plate")
      ->capture_default_str()->check(CLI::IsMember({"cylinder", "prism", "plate"}));
  app.add_option("--r-mu", r_mu, "beam radius / mean element radius")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--E-mu", E_mu, "micro Young modulus for the time step, Pa")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("--vtk", vtk, "write DIR/specimen_elements.vtp and DIR/specimen_beams.vtp");
  CLI11_PARSE(app, argc, argv);
  try {
    dbm::examples::summary sum;
    sum.set_options(opt);
    dbm::lattice::specimen_options so;
    so.seed = opt.seed;
    so.elements = opt.elements > 0 ? opt.elements : (opt.quick ? 1700 : 5700);
    so.r_mu = r_mu;
    const auto t0 = std::chrono::steady_clock::now();
    const auto s = shape == "cylinder" ? dbm::lattice::build_specimen(dbm::lattice::cylinder{0.035, 0.070}, so)
                   : shape == "prism"  ? dbm::lattice::build_specimen(dbm::lattice::prism{0.07, 0.07, 0.07}, so)
                                       : dbm::lattice::build_specimen(
                                             dbm::lattice::plate{0.2, 0.2, 0.05, {{0.0, 0.025, 0.0975, 0.1025}}}, so);
    const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double a_min = 1e300, a_max = 0, a_mean = 0;
    for (const auto& b : s.beams) {
      a_min = std::min(a_min, b.A_voronoi), a_max = std::max(a_max, b.A_voronoi);
      a_mean += b.A_voronoi / double(s.beams.size());
    }
    // The critical time step of the elastic lattice (the damage law does not change it).
    const dbm::lattice::material m{E_mu, 0.3, dbm::make_damage_parameters(1e3, 1e-5, 1.0)};
    const dbm::lattice::integrator<double, dbm::model<dbm::effect::none>> lat(s, m);
    std::printf("%s: %d elements, %d beams, mean coordination %.2f, min distance %.4g m\n",
                shape.c_str(), s.element_count(), s.beam_count(), s.mean_coordination(), s.min_distance);
    std::printf("Voronoi faces: mean %.4g m^2, min %.3g, max %.3g; built in %.2f s\n", a_mean, a_min, a_max,
                build_s);
    std::printf("dt_crit = %.4g s for E_mu = %.4g Pa, density 2400 kg/m^3\n", double(lat.dt_crit()), E_mu);
    sum.set("elements", s.element_count()).set("beams", s.beam_count()).set("steps", nullptr);
    sum.set("dt", nullptr).set("dt_crit_s", double(lat.dt_crit())).set("shape", shape);
    sum.set("mean_coordination", s.mean_coordination()).set("min_distance_m", s.min_distance);
    sum.set("A_voronoi_mean_m2", a_mean).set("A_voronoi_min_m2", a_min).set("A_voronoi_max_m2", a_max);
    sum.set("build_s", build_s).set("r_mu", r_mu).set("E_mu_Pa", E_mu);
    if (vtk) {
      std::filesystem::create_directories(opt.out);
      const auto f = dbm::lattice::write_vtk(opt.out + "/specimen", lat, s.radius);
      std::printf("wrote %s and %s\n", f.elements.c_str(), f.beams.c_str());
    }
    std::printf("wrote %s\n", sum.write(opt.out).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "specimen_info: %s\n", e.what());
    return 1;
  }
  return 0;
}
