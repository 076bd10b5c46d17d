// Tension of the cylinder of paper 3.2 (70 mm long, radius 35 mm) to complete
// failure, on the reference lattice integrator.
//
//   cylinder_tension [--speed V] [--E-mu PA] [--r-mu R] [--Gf J/m2] [--eps-e E] [--alpha A]
//                    [--dt-ratio R] [--damping C] [common options]
//
// The elements within one minimum distance of the end faces move axially at
// +-V/2 (lateral motion free); stress = mean axial reaction of the two ends /
// section area, strain = imposed elongation / distance between the two end
// layers.  The run stops when the stress has fallen below 1% of its peak (or at
// --max-strain).  Writes DIR/stress_strain.csv, DIR/summary.json (peak_stress_Pa,
// Gf_J_m2 = area under the stress-displacement curve), and with --vtk-every K
// a VTK series DIR/vtk/lattice_*.vtp with .pvd collections; with
// --checkpoint-every K the state every K steps in DIR/checkpoint.bin.  Exit status 0 after
// complete failure, 2 if --max-strain came first, 1 on an error.
#include <dbm/lattice.hpp>
#include <dbm/lattice/specimen.hpp>

#include "common/example_cli.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

namespace {

struct settings {
  double speed = 1.6e-3;  // m/s (paper 3.2)
  double E_mu = 100.3e9, r_mu = 0.4286, nu_mu = 0.3;  // calibrated: docs/calibration.md
  double G_f = 50, eps_e = 8e-5, alpha = 8;            // paper 3.2
  double dt_ratio = 0.1, damping = 0, max_strain = 2e-3;
  long checkpoint_every = 0;  // steps; 0: none
};

template <class Model>
int run(const dbm::examples::common_options& opt, const settings& st) {
  namespace lt = dbm::lattice;
  dbm::examples::summary sum;
  sum.set_options(opt);
  lt::specimen_options so;
  so.seed = opt.seed;
  so.elements = opt.elements > 0 ? opt.elements : (opt.quick ? 600 : 5700);
  so.r_mu = st.r_mu;
  const auto s = lt::build_specimen(lt::cylinder{0.035, 0.070}, so);
  lt::material m{st.E_mu, st.nu_mu, dbm::make_damage_parameters(st.G_f, st.eps_e, st.alpha)};
  m.snap_back = lt::snap_back_policy::raise_energy;
  lt::integrator<double, Model> lat(s, m, st.dt_ratio);
  if constexpr (Model::damping) lat.set_damping(st.damping);

  std::vector<int> bottom, top;
  for (int i = 0; i < s.element_count(); ++i) {
    if (s.position[i].z() < s.min_distance) bottom.push_back(i);
    else if (s.position[i].z() > 0.070 - s.min_distance) top.push_back(i);
  }
  const int gb = lat.add_group("bottom", bottom), gt = lat.add_group("top", top);
  lat.impose_velocity(gb, lt::dof::z, -0.5 * st.speed);
  lat.impose_velocity(gt, lt::dof::z, +0.5 * st.speed);
  auto mean_z = [&](const std::vector<int>& g) {
    double z = 0;
    for (int i : g) z += s.position[i].z();
    return z / double(g.size());
  };
  const double gauge = mean_z(top) - mean_z(bottom);
  std::filesystem::create_directories(opt.out);
  // The last finite state on disk: a NaN's error message names this file.
  if (st.checkpoint_every > 0) lat.set_checkpoint(opt.out + "/checkpoint.bin", st.checkpoint_every);
  const double max_time = st.max_strain * gauge / st.speed;
  const long max_steps = long(max_time / double(lat.dt())) + 1;
  std::printf("cylinder R 35 mm x 70 mm: %d elements, %d beams (coordination %.2f), %d raised to the "
              "snap-back bound\n", s.element_count(), s.beam_count(), s.mean_coordination(),
              lat.raised_beams());
  std::printf("E_mu = %.4g Pa, r_mu = %.4g, nu_mu = %.3g; G_f,I = %g J/m^2, eps_e,I = %g, alpha = %g\n",
              st.E_mu, st.r_mu, st.nu_mu, st.G_f, st.eps_e, st.alpha);
  std::printf("dt_crit = %.4g s, dt = %.4g s (ratio %g); speed %g m/s; at most %ld steps\n",
              double(lat.dt_crit()), double(lat.dt()), st.dt_ratio, st.speed, max_steps);

  lt::csv_writer csv(opt.out + "/stress_strain.csv",
                     {"step", "time_s", "strain", "stress_Pa", "displacement_m", "broken_beams",
                      "kinetic_J", "elastic_J", "dissipated_J", "damping_J", "external_work_J"},
                     20);
  std::unique_ptr<lt::vtk_series> vtk;
  if (opt.vtk_every > 0) vtk = std::make_unique<lt::vtk_series>(opt.out + "/vtk");
  dbm::examples::progress prog(max_steps);
  // Sample about 2000 points of the curve, and every step near the end is not needed.
  const long every = std::max(1L, max_steps / 2000);
  double peak = 0, peak_strain = 0, work_per_area = 0, last_u = 0, last_stress = 0;
  bool failed = false;
  while (lat.steps() < max_steps) {
    lat.run(every);
    const double u = lat.imposed_displacement(gt, lt::dof::z) - lat.imposed_displacement(gb, lt::dof::z);
    const double stress = 0.5 * (lat.reaction(gt)[2] - lat.reaction(gb)[2]) / s.section_area;
    const double strain = u / gauge;
    work_per_area += 0.5 * (stress + last_stress) * (u - last_u);
    last_u = u, last_stress = stress;
    if (stress > peak) peak = stress, peak_strain = strain;
    const auto e = lat.energy();
    csv.row({double(lat.steps()), lat.time(), strain, stress, u, double(lat.broken_count()), e.kinetic,
             e.elastic, e.dissipated, e.damping, e.external_work});
    if (vtk && lat.steps() % opt.vtk_every < every) vtk->write(lat, s.radius);
    prog.update(lat.steps(), strain, peak);
    if (peak > 0 && strain > 2 * peak_strain && stress < 0.01 * peak) {
      failed = true;
      break;
    }
  }
  prog.done();
  const auto e = lat.energy();
  std::printf("peak stress %.4g Pa at strain %.4g; G_f = %.4g J/m^2; %s after %ld steps (%d beams broken)\n",
              peak, peak_strain, work_per_area, failed ? "complete failure" : "NOT failed", lat.steps(),
              lat.broken_count());
  sum.set("elements", s.element_count()).set("beams", s.beam_count()).set("steps", lat.steps());
  sum.set("dt", double(lat.dt())).set("dt_crit", double(lat.dt_crit())).set("dt_ratio", st.dt_ratio);
  sum.set("peak_stress_Pa", peak).set("peak_strain", peak_strain).set("Gf_J_m2", work_per_area);
  sum.set("failed", failed).set("broken_beams", lat.broken_count()).set("raised_beams", lat.raised_beams());
  sum.set("speed_m_s", st.speed).set("E_mu_Pa", st.E_mu).set("r_mu", st.r_mu).set("nu_mu", st.nu_mu);
  sum.set("G_f_I_J_m2", st.G_f).set("eps_e_I", st.eps_e).set("alpha", st.alpha).set("damping", st.damping);
  sum.set("energy", nlohmann::json{{"kinetic_J", e.kinetic}, {"elastic_J", e.elastic},
                                   {"dissipated_J", e.dissipated}, {"damping_J", e.damping},
                                   {"external_work_J", e.external_work}, {"balance_J", e.balance()}});
  std::printf("wrote %s/stress_strain.csv and %s\n", opt.out.c_str(), sum.write(opt.out).c_str());
  return failed ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dbm cylinder tension to failure (paper 3.2)"};
  dbm::examples::common_options opt;
  dbm::examples::add_common_options(app, opt, "results/cylinder_tension",
                                    "600 elements at 50 mm/s: about 20 s");
  settings st;
  app.add_option("--speed", st.speed, "elongation speed, m/s (paper: 1.6e-3)")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--E-mu", st.E_mu, "micro Young modulus, Pa")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--r-mu", st.r_mu, "beam radius ratio")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--nu-mu", st.nu_mu, "micro Poisson ratio")->capture_default_str();
  app.add_option("--Gf", st.G_f, "G_f,I, J/m^2")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--eps-e", st.eps_e, "eps_e,I")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--alpha", st.alpha, "alpha")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--dt-ratio", st.dt_ratio, "dt / dt_crit, in (0, 1)")->capture_default_str();
  app.add_option("--damping", st.damping, "local numerical damping in [0, 1) (0: off)")->capture_default_str();
  app.add_option("--max-strain", st.max_strain, "stop there if not failed")->capture_default_str();
  app.add_option("--checkpoint-every", st.checkpoint_every, "write DIR/checkpoint.bin every K steps")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  const bool speed_given = app.count("--speed") > 0;
  if (opt.quick && !speed_given) st.speed = 0.05;
  try {
    return st.damping > 0 ? run<dbm::model<dbm::effect::all | dbm::effect::damping>>(opt, st)
                          : run<dbm::model<>>(opt, st);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cylinder_tension: %s\n", e.what());
    return 1;
  }
}
