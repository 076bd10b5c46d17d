// The mixed-mode notched plates of the Carpiuc benchmark (paper section 4,
// Fig. 22-27) in 2D on the reference lattice integrator.
//
//   carpiuc [--notch single|double] [--loading FILE.csv] [--time-scale S]
//           [--duration S] [--fd-band M] [--weak-radius M] [--E-M PA] [--Gf J/m2]
//           [--eps-e E] [--eps-e-weak E] [--alpha A] [--dt-ratio R] [--no-closure] [--effects E]
//           [common options]
//
// Set-up, parameters (Table 5, F_D, weakened corner beams) and measurements:
// include/dbm/verify/carpiuc_test.hpp.  Without --loading the built-in path of the
// chosen notch runs (the benchmark's sequence, qualitatively); --loading reads
// the edges' histories from CSV (columns time_s, bottom_uy_m, bottom_uz_m,
// bottom_rx_rad, top_uy_m, top_uz_m, top_rx_rad), times multiplied by
// --time-scale.  Writes DIR/loading.csv (the path run, in that format),
// DIR/forces.csv (F_y, F_z of the top edge for the 50 mm thickness, against
// time), at the end of each stage DIR/damage_<k>.csv (beam midpoints, D,
// broken, F_D) and DIR/vtk/damage_<k>_*.vtp, and DIR/summary.json.  Plots:
// scripts/plot_carpiuc.py OUT.png DIR... (forces), --damage OUT.png DIR (stages).  Exit status 0, or 1 on an error.
#include <dbm/verify/carpiuc_test.hpp>
#include "common/example_cli.hpp"

#include <cstdio>
#include <filesystem>

namespace {

namespace ex = dbm::examples;

class carpiuc_files {
public:
  explicit carpiuc_files(std::string dir) : dir_(std::move(dir)) {
    std::filesystem::create_directories(dir_ + "/vtk");
    csv_ = std::make_unique<dbm::lattice::csv_writer>(
        dir_ + "/forces.csv",
        std::vector<std::string>{"step", "time_s", "top_uy_m", "top_uz_m", "top_rx_rad", "bottom_uy_m",
                                 "bottom_uz_m", "bottom_rx_rad", "F_y_N", "F_z_N", "damaged_beams",
                                 "broken_beams", "kinetic_J", "elastic_J", "dissipated_J", "external_work_J"},
        50);
  }
  template <class Lattice>
  void start(const Lattice&, const dbm::lattice::specimen& s) {
    radius_ = s.radius;
    for (const auto& b : s.beams) mid_.push_back(0.5 * (s.position[b.i] + s.position[b.j]));
  }
  template <class Lattice>
  void sample(const Lattice&, const ex::carpiuc_point& p) {
    const auto& e = p.energy;
    csv_->row({double(p.step), p.time, p.top.uy, p.top.uz, p.top.rx, p.bottom.uy, p.bottom.uz, p.bottom.rx,
               p.F_y, p.F_z, double(p.damaged), double(p.broken), e.kinetic, e.elastic, e.dissipated,
               e.external_work});
  }
  template <class Lattice>
  void snapshot(const Lattice& lat, const ex::carpiuc_stage& st) {
    const std::string stem = "damage_" + std::to_string(count_++);
    dbm::lattice::write_vtk(dir_ + "/vtk/" + stem, lat, radius_);
    const auto& beams = lat.beams();
    dbm::lattice::csv_writer c(dir_ + "/" + stem + ".csv", {"y_m", "z_m", "D", "broken", "F_D"}, 4096);
    for (std::size_t b = 0; b < st.D.size(); ++b)
      c.row({mid_[b].y(), mid_[b].z(), double(st.D[b]), double(st.broken[b]), double(beams[b].damage_factor)});
  }
  void flush() { csv_->flush(); }

private:
  std::string dir_;
  int count_ = 0;
  std::vector<double> radius_;
  std::vector<Eigen::Vector3d> mid_;
  std::unique_ptr<dbm::lattice::csv_writer> csv_;
};

template <class Model>
int run(const ex::common_options& opt, ex::carpiuc_options o, const ex::loading_path& path, bool closure,
        const std::string& effects) {
  ex::summary sum;
  sum.set_options(opt);
  const auto plate = ex::build_carpiuc_plate(o);
  std::printf("%s-notch plate 200 x 200 mm: %d elements, %d beams (model thickness %.3g mm)\n",
              ex::to_string(o.notch), plate.s.element_count(), plate.s.beam_count(), 1e3 * plate.t_model);
  std::filesystem::create_directories(opt.out);
  ex::write_loading_csv(opt.out + "/loading.csv", path);
  carpiuc_files files(opt.out);
  const auto r = ex::run_carpiuc<Model>(o, plate, path, files);
  files.flush();
  std::printf("E_mu = %.4g Pa for E_M = %.4g Pa (nu_M %.3f); %d weakened beams, %d with F_D = 0, %d raised "
              "against snap-back; dt = %.3g s, %ld steps, %.1f s\n",
              r.E_mu, o.E_M, r.nu_M, r.weakened_beams, r.elastic_beams, r.raised_beams, r.dt, r.steps, r.wall_s);
  std::printf("peak F_z %.4g N, peak |F_y| %.4g N, min F_z %.4g N; first D > 0.5 at y = %.1f mm, z = %.1f mm "
              "(%.1f mm from the weakened corner)\n",
              r.peak_F_z, r.peak_F_y, r.min_F_z, 1e3 * r.initiation.y(), 1e3 * r.initiation.z(),
              1e3 * r.initiation_distance);
  nlohmann::json stages = nlohmann::json::array();
  for (std::size_t k = 0; k < r.stages.size(); ++k) {
    const auto& st = r.stages[k];
    std::printf("  stage %s: t = %.4g s, %d beams newly damaged, band %.0f deg, crack axial force %.4g N\n",
                st.label.c_str(), st.time, st.new_damaged, st.band_angle_deg, st.crack_axial_force);
    nlohmann::json j{{"file", "damage_" + std::to_string(k) + ".csv"}, {"label", st.label}, {"time_s", st.time},
                     {"step", st.step}, {"new_damaged_beams", st.new_damaged},
                     {"crack_axial_force_N", st.crack_axial_force}};
    j["band_angle_deg"] = std::isfinite(st.band_angle_deg) ? nlohmann::json(st.band_angle_deg) : nlohmann::json();
    stages.push_back(j);
  }
  sum.set("notch", ex::to_string(o.notch)).set("closure", closure).set("effects", effects);
  sum.set("elements", r.elements).set("beams", r.beams).set("steps", r.steps).set("dt", r.dt);
  sum.set("dt_crit", r.dt_crit).set("dt_ratio", o.dt_ratio).set("model_thickness_m", r.t_model);
  sum.set("E_M_Pa", o.E_M).set("E_mu_Pa", r.E_mu).set("nu_M", r.nu_M).set("r_mu", o.r_mu).set("nu_mu", o.nu_mu);
  sum.set("G_f_I_J_m2", o.G_f).set("eps_e_I", o.eps_e).set("eps_e_I_weak", o.eps_e_weak).set("alpha", o.alpha);
  sum.set("fd_band_m", o.fd_band).set("weakened_beams", r.weakened_beams).set("elastic_beams", r.elastic_beams);
  sum.set("raised_beams", r.raised_beams).set("path_duration_s", path.duration());
  sum.set("peak_F_z_N", r.peak_F_z).set("peak_abs_F_y_N", r.peak_F_y).set("min_F_z_N", r.min_F_z);
  if (r.initiation_time >= 0)
    sum.set("initiation", nlohmann::json{{"y_m", r.initiation.y()}, {"z_m", r.initiation.z()},
                                         {"time_s", r.initiation_time},
                                         {"distance_to_weak_corner_m", r.initiation_distance}});
  sum.set("stages", stages).set("run_wall_s", r.wall_s);
  if (o.friction > 0) sum.set("friction_mu", o.friction).set("friction_J", r.friction_J);
  const bool balanced = ex::report_energy_balance(r.max_energy_error);
  if (balanced) std::printf("energy balance holds: largest error %.3g of the supplied work\n", r.max_energy_error);
  sum.set("max_energy_error", r.max_energy_error).set("energy_balance_holds", balanced);
  std::printf("wrote %s/forces.csv, damage_*.csv and %s\n", opt.out.c_str(), sum.write(opt.out).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dbm Carpiuc mixed-mode notched plates in 2D (paper section 4)"};
  ex::common_options opt;
  ex::add_common_options(app, opt, "results/carpiuc", "1500 elements: about 30 s");
  ex::carpiuc_options o;
  std::string notch = "single", loading;
  double time_scale = 1;
  bool no_closure = false;
  app.add_option("--notch", notch, "single or double")->capture_default_str()
      ->check(CLI::IsMember({"single", "double"}));
  app.add_option("--loading", loading, "CSV of the edges' displacement histories (default: the built-in path)");
  app.add_option("--time-scale", time_scale, "multiply the CSV's times by this")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--duration", o.duration, "duration of the built-in path, s")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--fd-band", o.fd_band, "F_D = 0 within this distance of the loaded edges, m")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--weak-radius", o.weak_radius, "radius of the weakened zone at the notch corner, m (0: two "
                 "cell spacings)")->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--E-M", o.E_M, "macro Young modulus to calibrate E_mu for, Pa")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--r-mu", o.r_mu, "beam radius ratio")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--Gf", o.G_f, "G_f,I, J/m^2")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--eps-e", o.eps_e, "eps_e,I")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--eps-e-weak", o.eps_e_weak, "eps_e,I of the weakened corner beams")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--alpha", o.alpha, "alpha")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--dt-ratio", o.dt_ratio,
                 "dt / dt_crit, in (0, 1); 0.1 by default: the plates' cracks close (stage d), as in compression")
      ->capture_default_str();
  app.add_option("--thickness-factor", o.thickness_factor, "model thickness / cell spacing")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_flag("--no-closure", no_closure, "without the unilateral effect (paper 3.3; = --effects no_closure)");
  std::string effects = "all";
  ex::add_effects_option(app, effects);
  ex::add_friction_option(app, o.friction);
  CLI11_PARSE(app, argc, argv);
  if (no_closure) effects = "no_closure";
  try {
    effects = ex::effects_with_friction(effects, o.friction);
    o.notch = ex::parse_notch_kind(notch);
    o.seed = opt.seed;
    o.elements = opt.elements > 0 ? opt.elements : (opt.quick ? 1500 : 7800);
    const ex::loading_path path =
        loading.empty() ? ex::builtin_path(o.notch, o.eps_e * 0.2, o.duration) : ex::read_loading_csv(loading, time_scale);
    return ex::with_effects<dbm::effect::damage_factor | dbm::effect::planar>(effects, [&](auto model) {
      using M = decltype(model);
      return run<M>(opt, o, path, M::closure, effects);
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "carpiuc: %s\n", e.what());
    return 1;
  }
}
