// Builds a specimen lattice (dbm/lattice/specimen.hpp) and reports what it is:
// element and beam counts, minimum distance, Voronoi face areas, the
// integrator's critical time step for a material, the lattice diagnostics
// (dbm::lattice::diagnose: coordination, q = A / A_voronoi, L0 / d, small faces,
// the plane sums S of a flat mode-I crack) and how many beams snap back under
// each fracture-energy scaling; optionally a VTK snapshot of the lattice.
//
//   specimen_info [--shape cylinder|prism|plate] [--elements N] [--seed S] [--r-mu R]
//                 [--E-mu PA] [--nu-mu NU] [--Gf J/m2] [--eps-e E] [--alpha A]
//                 [--lattice packed|voronoi] [--solid-fraction F] [--radius-spread S]
//                 [--contact-gap G] [--drop-faces THETA] [--energy-scaling eq8|voronoi_face]
//                 [--vtk] [--out DIR]
//
// Shapes: the cylinder of paper 3.2 (radius 35 mm, length 70 mm), a 70 mm cube,
// the 200 x 200 x 50 mm plate of paper 4 with its single notch.  Writes
// DIR/summary.json and DIR/beams.csv (one row per beam: its two element
// centres, L0, r, A_voronoi, q, L0 / d, A_voronoi / mean face, and whether it
// snaps back under each scaling), which scripts/plot_lattice_diagnostics.py plots.
// --lattice packed builds the packed-sphere lattice (docs/lattice.md) and prints
// its packing: solid fraction, sweeps, rattlers.
//
// Snap-back: a beam snaps back when its material G_f,I (the scaling's factor
// times --Gf) is not above dbm::minimum_fracture_energy for that beam; the
// integrator built here for dt_crit uses the chosen scaling with
// snap_back_policy::raise_energy, and its count of raised beams is printed too,
// with the mode I* energy the raise adds: sum over the raised beams of
// A (G_f,I*(raised) - G_f,I*) over the sum of A G_f,I* of every beam.
#include <dbm/lattice/integrator.hpp>
#include <dbm/lattice/output.hpp>
#include <dbm/lattice/specimen.hpp>

#include "common/cylinder_cli.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace {

nlohmann::json to_json(const dbm::lattice::distribution& d) {
  return {{"count", d.count}, {"min", d.min}, {"mean", d.mean}, {"median", d.median},
          {"p90", d.p90}, {"p99", d.p99}, {"max", d.max}};
}

void print(const char* name, const dbm::lattice::distribution& d) {
  std::printf("  %-22s median %.3g, p90 %.3g, p99 %.3g, max %.3g (min %.3g, mean %.3g)\n", name, d.median,
              d.p90, d.p99, d.max, d.min, d.mean);
}

}  // namespace

int main(int argc, char** argv) {
  namespace lt = dbm::lattice;
  CLI::App app{"dbm specimen lattice: counts, diagnostics, time step, VTK"};
  dbm::examples::common_options opt;
  dbm::examples::add_common_options(app, opt, "results/specimen", "1700 elements");
  std::string shape = "cylinder";
  double r_mu = 0.6, E_mu = 100e9, nu_mu = 0.3, G_f = 50, eps_e = 8e-5, alpha = 8;
  dbm::examples::lattice_cli_options lattice;
  bool vtk = false;
  app.add_option("--shape", shape, "cylinder, prism or plate")
      ->capture_default_str()->check(CLI::IsMember({"cylinder", "prism", "plate"}));
  app.add_option("--r-mu", r_mu, "beam radius / mean element radius")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--E-mu", E_mu, "micro Young modulus for the time step and the snap-back count, Pa (packed "
                 "lattice: 1.993e11)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--nu-mu", nu_mu, "micro Poisson ratio (snap-back count)")->capture_default_str();
  app.add_option("--Gf", G_f, "material G_f,I, J/m^2 (snap-back count)")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--eps-e", eps_e, "eps_e,I (snap-back count)")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--alpha", alpha, "alpha (snap-back count)")->capture_default_str()->check(CLI::PositiveNumber);
  dbm::examples::add_lattice_options(app, lattice);
  app.add_flag("--vtk", vtk, "write DIR/specimen_elements.vtp and DIR/specimen_beams.vtp");
  CLI11_PARSE(app, argc, argv);
  // The packed lattice's E_mu at the paper's size (docs/lattice.md, "Calibration":
  // 5700 elements, three seeds); the programs that run a test calibrate each specimen.
  if (lattice.lattice == "packed" && app.count("--E-mu") == 0) E_mu = 1.993e11;
  const std::string& scaling = lattice.energy_scaling;
  try {
    dbm::examples::summary sum;
    sum.set_options(opt);
    const double drop = lattice.drop_faces;
    const lt::specimen_options so = dbm::examples::specimen_options_of(
        opt.seed, opt.elements > 0 ? opt.elements : (opt.quick ? 1700 : 5700), r_mu, lattice);
    const auto t0 = std::chrono::steady_clock::now();
    const auto s = shape == "cylinder" ? lt::build_specimen(lt::cylinder{0.035, 0.070}, so)
                   : shape == "prism"  ? lt::build_specimen(lt::prism{0.07, 0.07, 0.07}, so)
                                       : lt::build_specimen(
                                             lt::plate{0.2, 0.2, 0.05, {{0.0, 0.025, 0.0975, 0.1025}}}, so);
    const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double a_min = 1e300, a_max = 0, a_mean = 0;
    for (const auto& b : s.beams) {
      a_min = std::min(a_min, b.A_voronoi), a_max = std::max(a_max, b.A_voronoi);
      a_mean += b.A_voronoi / double(s.beams.size());
    }
    const lt::lattice_diagnostics g = lt::diagnose(s);

    // Snap-back under each scaling: the integrator's own test (raise_energy).
    const auto params = dbm::make_damage_parameters(G_f, eps_e, alpha);
    int snaps[2] = {0, 0};
    double raised_energy = 0, mode_I_energy = 0;  // A (G_raised - G), A G over the beams, chosen scaling
    std::vector<unsigned char> snap_eq8(s.beams.size()), snap_vf(s.beams.size());
    for (std::size_t k = 0; k < s.beams.size(); ++k) {
      const auto& b = s.beams[k];
      const dbm::beam_section<double> sec{(s.position[b.j] - s.position[b.i]).norm(), b.radius, E_mu, nu_mu,
                                          b.A_voronoi};
      const double G_min = dbm::minimum_fracture_energy(sec, params);
      snap_eq8[k] = !(G_f * lt::fracture_energy_factor(b, lt::energy_scaling::eq8) > G_min);
      snap_vf[k] = !(G_f * lt::fracture_energy_factor(b, lt::energy_scaling::voronoi_face) > G_min);
      snaps[0] += snap_eq8[k];
      snaps[1] += snap_vf[k];
      const double G_beam = G_f * lt::fracture_energy_factor(b, so.fracture_energy);
      const double A = dbm::detail::circular_section(b.radius).A, q = A / b.A_voronoi;
      mode_I_energy += A * q * G_beam;
      if (!(G_beam > G_min)) raised_energy += A * q * (1.01 * G_min - G_beam);
    }

    // The critical time step of the elastic lattice (the damage law does not change it).
    lt::material m{E_mu, nu_mu, params};
    m.snap_back = lt::snap_back_policy::raise_energy;
    const lt::beam_damage_map per_beam = [&](int k, const lt::beam_damage& def) {
      lt::beam_damage d = def;
      d.damage.G_f_I *= lt::fracture_energy_factor(s, k);
      return d;
    };
    const lt::integrator<double, dbm::model<dbm::effect::none>> lat(s, m, 0.1, per_beam);

    std::printf("%s: %d elements, %d beams, mean coordination %.2f (%d to %d), min distance d = %.4g m\n",
                shape.c_str(), s.element_count(), s.beam_count(), g.mean_coordination, g.min_coordination,
                g.max_coordination, s.min_distance);
    std::printf("Voronoi faces: mean %.4g m^2 (of every face: %.4g), min %.3g, max %.3g; built in %.2f s\n",
                a_mean, g.mean_face, a_min, a_max, build_s);
    if (drop > 0)
      std::printf("drop_faces %g: %d beams not made (faces below %.4g m^2)\n", drop, s.dropped_faces,
                  drop * s.mean_face);
    std::printf("distributions over the beams:\n");
    print("q = A / A_voronoi", g.q);
    print("L0 / d", g.length_ratio);
    print("A_voronoi / mean face", g.face_ratio);
    for (const auto& f : g.small)
      std::printf("  faces below %g x mean: %d (%.2f%%)\n", f.fraction, f.count, 100 * f.share);
    for (const auto& a : g.large_q)
      std::printf("  q above %g: %d (%.2f%%)\n", a.threshold, a.count, 100 * a.share);
    std::printf("flat mode-I crack through the middle (S = dissipated / (A_section G_f,I)):\n");
    for (const auto& p : g.planes)
      std::printf("  normal to %c, faces >= %g x mean: %5d beams, S eq8 %.4g (all planes %.4g), "
                  "S voronoi_face %.4g (all planes %.4g), projected faces %.4g, beam section %.4g\n",
                  "xyz"[p.axis], p.min_face_fraction, p.beams, p.S_eq8, p.S_eq8_averaged, p.S_voronoi_face,
                  p.S_voronoi_face_averaged, p.projected, p.beam_section);
    std::printf("snap-back (E_mu %.4g Pa, nu %.3g, G_f,I %g, eps_e,I %g, alpha %g, r_mu %g): %d beams with eq8, "
                "%d with voronoi_face; the integrator raised %d (%s)\n",
                E_mu, nu_mu, G_f, eps_e, alpha, r_mu, snaps[0], snaps[1], lat.raised_beams(), scaling.c_str());
    std::printf("the raise adds %.4g of the lattice's mode I* fracture energy (sum of A G_f,I*)\n",
                raised_energy / mode_I_energy);
    if (s.lattice == lt::lattice_kind::packed_spheres)
      std::printf("packed spheres: solid fraction %.4g (interior %.4g), %d sweeps, %d rattlers bonded to a "
                  "neighbour, %d contacts without a face\n",
                  s.solid_fraction, s.bulk_solid_fraction, s.packing_iterations, s.rattlers,
                  s.contacts_without_face);
    std::printf("dt_crit = %.4g s for E_mu = %.4g Pa, density 2400 kg/m^3\n", double(lat.dt_crit()), E_mu);

    sum.set("elements", s.element_count()).set("beams", s.beam_count()).set("steps", nullptr);
    sum.set("dt", nullptr).set("dt_crit_s", double(lat.dt_crit())).set("shape", shape);
    sum.set("mean_coordination", s.mean_coordination()).set("min_distance_m", s.min_distance);
    sum.set("A_voronoi_mean_m2", a_mean).set("A_voronoi_min_m2", a_min).set("A_voronoi_max_m2", a_max);
    sum.set("build_s", build_s).set("r_mu", r_mu).set("E_mu_Pa", E_mu).set("nu_mu", nu_mu);
    sum.set("G_f_I_J_m2", G_f).set("eps_e_I", eps_e).set("alpha", alpha);
    dbm::examples::set_lattice_summary(sum, s, lattice);
    nlohmann::json small = nlohmann::json::array(), large = nlohmann::json::array(),
                   planes = nlohmann::json::array();
    for (const auto& f : g.small) small.push_back({{"fraction", f.fraction}, {"count", f.count}, {"share", f.share}});
    for (const auto& a : g.large_q)
      large.push_back({{"threshold", a.threshold}, {"count", a.count}, {"share", a.share}});
    for (const auto& p : g.planes)
      planes.push_back({{"axis", std::string(1, "xyz"[p.axis])}, {"position_m", p.position},
                        {"A_section_m2", p.A_section}, {"min_face_fraction", p.min_face_fraction},
                        {"beams", p.beams}, {"S_eq8", p.S_eq8}, {"S_voronoi_face", p.S_voronoi_face},
                        {"projected", p.projected}, {"beam_section", p.beam_section},
                        {"S_eq8_averaged", p.S_eq8_averaged}, {"S_voronoi_face_averaged", p.S_voronoi_face_averaged}});
    sum.set("diagnostics",
            nlohmann::json{{"mean_coordination", g.mean_coordination}, {"min_coordination", g.min_coordination},
                           {"max_coordination", g.max_coordination}, {"min_distance_m", g.min_distance},
                           {"mean_face_m2", g.mean_face}, {"q", to_json(g.q)},
                           {"L0_over_d", to_json(g.length_ratio)}, {"face_over_mean", to_json(g.face_ratio)},
                           {"faces_below", small}, {"q_above", large}, {"planes", planes}});
    sum.set("snap_back", nlohmann::json{{"eq8", snaps[0]}, {"voronoi_face", snaps[1]},
                                        {"raised_by_integrator", lat.raised_beams()},
                                        {"raised_energy_share", raised_energy / mode_I_energy}});

    std::filesystem::create_directories(opt.out);
    {
      lt::csv_writer c(opt.out + "/beams.csv",
                       {"i", "j", "xi_m", "yi_m", "zi_m", "xj_m", "yj_m", "zj_m", "L0_m", "radius_m", "A_voronoi_m2", "q", "L0_over_d", "face_over_mean",
                        "snaps_back_eq8", "snaps_back_voronoi_face"},
                       100000);
      const double pi = 3.141592653589793238462643383279502884;
      for (std::size_t k = 0; k < s.beams.size(); ++k) {
        const auto& b = s.beams[k];
        const auto &pi_ = s.position[b.i], &pj = s.position[b.j];
        c.row({double(b.i), double(b.j), pi_.x(), pi_.y(), pi_.z(), pj.x(), pj.y(), pj.z(), b.length, b.radius, b.A_voronoi, pi * b.radius * b.radius / b.A_voronoi,
               b.length / s.min_distance, b.A_voronoi / g.mean_face, double(snap_eq8[k]), double(snap_vf[k])});
      }
      c.flush();
    }
    std::printf("wrote %s/beams.csv\n", opt.out.c_str());
    if (vtk) {
      const auto f = lt::write_vtk(opt.out + "/specimen", lat, s.radius);
      std::printf("wrote %s and %s\n", f.elements.c_str(), f.beams.c_str());
    }
    std::printf("wrote %s\n", sum.write(opt.out).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "specimen_info: %s\n", e.what());
    return 1;
  }
  return 0;
}
