// The mixed-mode notched plates of paper section 4 (the Carpiuc benchmark):
// set-up, loading paths, measurements.  The example program carpiuc is a
// command line over it and tests/unit/test_carpiuc.cpp runs the same code.
// Needs the specimen builder (voro++, CMake target dbm::specimen).
//
// Specimen (paper Fig. 22): a mortar plate 200 x 200 mm, 50 mm thick, in the
// y-z plane (y across, z up), one layer of Voronoi cells, out-of-plane motion
// locked (effect::planar).  Single notch: on the left side at mid-height, 25 mm
// long, 5 mm wide.  Double notch: one from each side at mid-height, 40 mm long,
// 5 mm wide.
//
// Thickness of the model: the lattice is one cell thick, t_model = sqrt(A / N)
// (the mean cell spacing), so that its beams and Voronoi faces have the
// proportions of a 3D lattice's (a 50 mm deep prism cell would make every face
// ~20 times a beam's section, and every beam's mode I* energy G_f,I* = (A /
// A_voronoi) G_f,I would fall below the snap-back bound).  E_mu is calibrated on
// that slice for E_M (plane stress, a static linear solve of each specimen), and
// forces are reported for the real thickness: F = (0.05 m / t_model) F_model.
//
// Paper Table 5 and its two corrections:
//  - F_D, the corrective factor on damage (Fig. 23): a top hat, 0 for beams
//    whose midpoint lies within fd_band of the top or bottom edge, 1 elsewhere
//    (effect::damage_factor: D = F_D D_law);
//  - weakened beams (eps_e,I 1.32e-4 instead of 2.2e-4) within weak_radius of the
//    notch corner that initiates the crack: the upper corner of the single notch;
//    the lower corner of the left notch and the upper corner of the right one.
//
// Loading (Fig. 21): the elements within one minimum distance of the bottom and
// top edges follow rigid motions of their edge, U_y, U_z and a rotation rx about
// the edge's centre (a bending gradient), given as piecewise-linear histories:
// the built-in paths below, or a CSV file (read_loading_csv).  Every edge
// element is a group of its own (its velocity depends on its place along the
// edge); F_y and F_z are the sums of the top groups' reactions (force the top
// support applies: F_z > 0 pulls the plate apart).
#pragma once

#include <dbm/lattice.hpp>
#include <dbm/lattice/elastic.hpp>
#include <dbm/lattice/specimen.hpp>

#include <dbm/verify/cylinder_test.hpp>  // with_closure, without_closure

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dbm {
namespace verify {

/// The paper's model of section 4 in 2D: damage, both pseudo modes, closure,
/// the corrective factor F_D, a planar scene.
/// The default closure (energy-consistent, its restore engaged over a closing
/// depth): with the printed switch these plates blew up (docs/model.md
/// section 7, "Closure").
using carpiuc_model = dbm::model<dbm::effect::all | dbm::effect::damage_factor | dbm::effect::planar>;
/// The same without the unilateral effect.
using carpiuc_model_without_closure =
    dbm::model<dbm::effect::damage | dbm::effect::mode_II | dbm::effect::torsion |
               dbm::effect::damage_factor | dbm::effect::planar>;

enum class notch_kind { single, double_notch };

inline notch_kind parse_notch_kind(const std::string& s) {
  if (s == "single") return notch_kind::single;
  if (s == "double") return notch_kind::double_notch;
  throw std::invalid_argument("--notch must be 'single' or 'double', not '" + s + "'");
}
inline const char* to_string(notch_kind n) { return n == notch_kind::single ? "single" : "double"; }

/// Rigid motion of one edge: translation (m) and rotation about x (rad).
struct edge_motion {
  double uy = 0, uz = 0, rx = 0;
};

/// Piecewise-linear histories of both edges, from time 0 (at rest) to the last
/// point; stage marks the ends of the phases (damage snapshots are taken there).
struct loading_path {
  std::vector<double> time;  ///< s, strictly increasing, time[0] = 0
  std::vector<edge_motion> bottom, top;
  std::vector<double> stage_times;
  std::vector<std::string> stage_labels;

  double duration() const { return time.empty() ? 0.0 : time.back(); }

  /// Index k of the segment [time[k], time[k+1]] that holds t (clamped).
  std::size_t segment(double t) const {
    const auto it = std::upper_bound(time.begin(), time.end(), t);
    const std::size_t k = it == time.begin() ? 0 : std::size_t(it - time.begin()) - 1;
    return std::min(k, time.size() - 2);
  }
  /// Motion of an edge (true: top) at t, linear interpolation.
  edge_motion at(bool top_edge, double t) const {
    const auto& m = top_edge ? top : bottom;
    const std::size_t k = segment(t);
    const double f = std::clamp((t - time[k]) / (time[k + 1] - time[k]), 0.0, 1.0);
    return {m[k].uy + f * (m[k + 1].uy - m[k].uy), m[k].uz + f * (m[k + 1].uz - m[k].uz),
            m[k].rx + f * (m[k + 1].rx - m[k].rx)};
  }
  /// Its rate at t (the slope of the segment holding t; 0 past the end).
  edge_motion rate(bool top_edge, double t) const {
    if (t >= duration()) return {};
    const auto& m = top_edge ? top : bottom;
    const std::size_t k = segment(t);
    const double h = time[k + 1] - time[k];
    return {(m[k + 1].uy - m[k].uy) / h, (m[k + 1].uz - m[k].uz) / h, (m[k + 1].rx - m[k].rx) / h};
  }
  /// Throws std::invalid_argument unless the path can be run.
  void validate() const {
    if (time.size() < 2) throw std::invalid_argument("loading path: needs at least two points");
    if (bottom.size() != time.size() || top.size() != time.size())
      throw std::invalid_argument("loading path: as many edge motions as times");
    if (time[0] != 0.0) throw std::invalid_argument("loading path: the first time must be 0");
    for (std::size_t k = 0; k < time.size(); ++k) {
      for (const edge_motion& e : {bottom[k], top[k]})
        if (!std::isfinite(e.uy) || !std::isfinite(e.uz) || !std::isfinite(e.rx))
          throw std::invalid_argument("loading path: non-finite value at point " + std::to_string(k));
      if (!std::isfinite(time[k]) || (k > 0 && !(time[k] > time[k - 1])))
        throw std::invalid_argument("loading path: times must increase strictly (point " +
                                    std::to_string(k) + ")");
    }
    if (bottom[0].uy != 0 || bottom[0].uz != 0 || bottom[0].rx != 0 || top[0].uy != 0 || top[0].uz != 0 ||
        top[0].rx != 0)
      throw std::invalid_argument("loading path: the motions must start from 0 (the lattice is built at rest)");
    if (stage_times.size() != stage_labels.size())
      throw std::invalid_argument("loading path: one label per stage");
  }
};

/// The columns of a loading-path CSV file (read_loading_csv, write_loading_csv).
inline const std::vector<std::string> loading_csv_columns{
    "time_s", "bottom_uy_m", "bottom_uz_m", "bottom_rx_rad", "top_uy_m", "top_uz_m", "top_rx_rad"};

/// Reads a loading path from CSV: a header line naming the seven columns
///   time_s, bottom_uy_m, bottom_uz_m, bottom_rx_rad, top_uy_m, top_uz_m, top_rx_rad
/// (in any order; other columns are ignored), then one row per instant.
/// Times are multiplied by time_scale (a measured quasi-static path lasts
/// minutes; the lattice is run on a shorter time, see docs/verification.md).
/// If the first row's time is not 0, a row of zeros at time 0 is put before it.
/// Stages: the quarters of the duration.  Throws std::runtime_error naming the
/// file and line for anything malformed.
inline loading_path read_loading_csv(const std::string& path, double time_scale = 1.0) {
  if (!(time_scale > 0) || !std::isfinite(time_scale))
    throw std::invalid_argument("loading path: time scale must be > 0");
  std::ifstream f(path);
  if (!f) throw std::runtime_error("loading path: cannot open '" + path + "'");
  const auto& names = loading_csv_columns;
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) {
      c.erase(0, c.find_first_not_of(" \t\r"));
      c.erase(c.find_last_not_of(" \t\r") + 1);
      cells.push_back(c);
    }
    return cells;
  };
  std::string line;
  int line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") != std::string::npos && line[line.find_first_not_of(" \t")] != '#') break;
  }
  const auto header = split(line);
  int column[7];
  for (int c = 0; c < 7; ++c) {
    const auto it = std::find(header.begin(), header.end(), names[c]);
    if (it == header.end())
      throw std::runtime_error("loading path '" + path + "': no column '" + names[c] + "' in the header (line " +
                               std::to_string(line_no) + ")");
    column[c] = int(it - header.begin());
  }
  loading_path p;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = split(line);
    double v[7];
    for (int c = 0; c < 7; ++c) {
      const std::string where = "loading path '" + path + "' line " + std::to_string(line_no) + ", " + names[c];
      if (column[c] >= int(cells.size())) throw std::runtime_error(where + ": missing");
      std::size_t used = 0;
      try {
        v[c] = std::stod(cells[column[c]], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cells[column[c]].size() || !std::isfinite(v[c]))
        throw std::runtime_error(where + ": '" + cells[column[c]] + "' is not a finite number");
    }
    p.time.push_back(v[0] * time_scale);
    p.bottom.push_back({v[1], v[2], v[3]});
    p.top.push_back({v[4], v[5], v[6]});
  }
  if (p.time.empty()) throw std::runtime_error("loading path '" + path + "': no data rows");
  if (p.time[0] != 0.0) {
    p.time.insert(p.time.begin(), 0.0);
    p.bottom.insert(p.bottom.begin(), edge_motion{});
    p.top.insert(p.top.begin(), edge_motion{});
  }
  for (int q = 1; q <= 4; ++q) {
    p.stage_times.push_back(0.25 * q * p.duration());
    p.stage_labels.push_back("t = " + std::to_string(25 * q) + "% of the path");
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("'" + path + "': " + e.what());
  }
  return p;
}

/// Writes p in the format read_loading_csv reads (times as they are).
inline void write_loading_csv(const std::string& file, const loading_path& p) {
  lattice::csv_writer c(file, loading_csv_columns);
  for (std::size_t k = 0; k < p.time.size(); ++k)
    c.row({p.time[k], p.bottom[k].uy, p.bottom[k].uz, p.bottom[k].rx, p.top[k].uy, p.top[k].uz, p.top[k].rx});
}

/// The built-in paths: the sequence of the benchmark's tests reproduced
/// qualitatively (not the measured histories; docs/verification.md).  The
/// bottom edge is held; the top edge moves.  u: the displacement unit, the
/// elastic limit of the mortar over the height (eps_e,I H = 44 um for the
/// paper's parameters); duration: total time of the path (s).
///
/// Single notch: (a) tension with shear to the right opens a crack at the
/// notch; (b) the shear reverses: the crack turns; (c) the shear turns right
/// again, with more tension and a rotation opening the right side: a second
/// change of direction, the branching stage; (d) further opening.
///
/// Double notch: (a) tension with a rotation opening the right side: the first
/// crack from the right notch; (b) unloading into compression: that crack
/// closes and carries compression (closure); (c) the opposite rotation with
/// tension: the second crack from the left notch, the first staying closed;
/// (d) large tension with shear: both reopen and coalesce.
inline loading_path builtin_path(notch_kind n, double u, double duration) {
  if (!(u > 0) || !(duration > 0)) throw std::invalid_argument("builtin_path: u and duration must be > 0");
  loading_path p;
  const double W = 0.2;  // plate width: rotations as end-displacement differences
  auto add = [&](double f, double uy, double uz, double rx_u) {
    p.time.push_back(f * duration);
    p.bottom.push_back({});
    p.top.push_back({uy * u, uz * u, rx_u * u / (0.5 * W)});
  };
  add(0, 0, 0, 0);
  if (n == notch_kind::single) {
    add(0.30, 0.4, 1.1, 0);
    add(0.55, -0.5, 1.2, 0);
    add(0.80, 0.4, 1.35, 0.3);
    add(1.00, 0.5, 1.8, 0.3);
    p.stage_times = {0.30, 0.55, 0.80, 1.00};
    p.stage_labels = {"a: tension + shear", "b: shear reversed", "c: shear changed again", "d: end"};
  } else {
    add(0.25, 0.2, 0.8, 0.6);
    add(0.40, 0.0, -0.8, 0.0);
    add(0.65, -0.2, 1.0, -0.9);
    add(1.00, 0.6, 4.0, 0.0);
    p.stage_times = {0.25, 0.40, 0.65, 1.00};
    p.stage_labels = {"a: first crack (right notch)", "b: unloaded, crack closed",
                      "c: second crack (left notch)", "d: reopened, coalescence"};
  }
  for (double& t : p.stage_times) t *= duration;
  p.validate();
  return p;
}

struct carpiuc_options {
  notch_kind notch = notch_kind::single;
  int elements = 7800;
  std::uint64_t seed = 1;
  // Paper Table 5 (E_mu calibrated per specimen for E_M; r_mu and nu_mu those of
  // our 3D calibration, docs/calibration.md).
  double E_M = 17.25e9, r_mu = 0.4286, nu_mu = 0.3;
  double G_f = 114.6, eps_e = 2.2e-4, alpha = 8;
  double eps_e_weak = 1.32e-4;
  double weak_radius = 0;  ///< m; 0: two cell spacings
  double fd_band = 0.03;   ///< m: F_D = 0 within this distance of the loaded edges
  double density = 2200;   ///< kg/m^3, mortar
  /// t_model = thickness_factor sqrt(A / N) (see the header comment).
  double thickness_factor = 0.5;
  double dt_ratio = 0.1;
  /// Coulomb coefficient mu of the closed faces (lattice::material::friction;
  /// != 0 needs a Model with effect::friction).
  double friction = 0;
  double duration = 0.006;  ///< s, of the built-in path (about 80 wave transits of the plate)
  long samples = 2000;     ///< points of the force curves over the path
};

/// One point of the force curves.
struct carpiuc_point {
  long step = 0;
  double time = 0;
  edge_motion top, bottom;
  double F_y = 0, F_z = 0;  ///< N, top edge, for the 50 mm thickness
  int damaged = 0, broken = 0;  ///< beams with D > 0.5, broken beams
  lattice::energies energy;
};

struct carpiuc_stage {
  std::string label;
  double time = 0;
  long step = 0;
  std::vector<float> D;
  std::vector<unsigned char> broken;
  /// Beams whose D first exceeded 0.5 during this stage: their count, and the
  /// principal direction of their midpoints (deg from the y axis, in (-90, 90];
  /// NaN with fewer than 5).
  int new_damaged = 0;
  double band_angle_deg = std::numeric_limits<double>::quiet_NaN();
  /// Axial force carried by the damaged beams (D > 0.5, including broken ones
  /// with closure) at this stage's end, N for the 50 mm thickness: < 0 when a
  /// closed crack carries compression.
  double crack_axial_force = 0;
};

struct carpiuc_result {
  int elements = 0, beams = 0, raised_beams = 0, weakened_beams = 0, elastic_beams = 0;
  double t_model = 0, thickness_scale = 0, E_mu = 0, nu_M = 0;
  double weak_radius = 0;  ///< m, of the weakened zones
  double dt = 0, dt_crit = 0, wall_s = 0;
  long steps = 0;
  double peak_F_z = 0, peak_F_y = 0, min_F_z = 0;
  /// Where the first beam reached D > 0.5 (initiation), and its distance from
  /// the nearest weakened corner.
  Eigen::Vector3d initiation = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double initiation_distance = std::numeric_limits<double>::quiet_NaN();
  double initiation_time = -1;
  /// Largest energy-balance error over the samples (lattice::energies::balance_error);
  /// above lattice::balance_tolerance the run's results do not count.
  double max_energy_error = 0;
  bool balance_holds() const { return lattice::balance_holds(max_energy_error); }
  double friction_J = 0;  ///< energy dissipated by friction (effect::friction), J of the model thickness
  std::vector<carpiuc_point> curve;
  std::vector<carpiuc_stage> stages;
  std::vector<Eigen::Vector3d> beam_midpoint;
};

/// The notched plate (model thickness t_model), where its weakened corners are,
/// and E_mu calibrated for E_M.
struct carpiuc_specimen {
  lattice::specimen s;
  double t_model = 0;
  std::vector<Eigen::Vector3d> weak_corners;
  double E_mu = 0, nu_M = 0;  ///< E_mu giving E_M, and the macro Poisson ratio with it
};

inline carpiuc_specimen build_carpiuc_plate(const carpiuc_options& o) {
  const double W = 0.2, H = 0.2, w = 0.005, zc = 0.1;
  carpiuc_specimen c;
  dbm::detail::require_positive("thickness_factor", o.thickness_factor);
  dbm::detail::require_positive("E_M", o.E_M);
  c.t_model = o.thickness_factor * std::sqrt(W * H / double(o.elements));
  lattice::plate p{W, H, c.t_model, {}};
  lattice::specimen_options so;
  so.seed = o.seed;
  so.elements = o.elements;
  so.r_mu = o.r_mu;
  so.density = o.density;
  so.min_distance_factor = 0.8;  // the 2D jamming limit is about 0.83 (specimen.hpp)
  // E_mu for E_M (linear in E_mu): one static solve on the plate without its
  // notches (same size, element count and seed), since E_M is the mortar's
  // modulus and the notches would lower the apparent one.
  const auto unit = lattice::elastic_tension(lattice::build_specimen(p, so), 1e9, o.nu_mu);
  c.E_mu = 1e9 * o.E_M / unit.E_macro;
  c.nu_M = unit.nu_macro;
  const double x = 0.5 * c.t_model;
  if (o.notch == notch_kind::single) {
    p.notches.push_back({0.0, 0.025, zc - 0.5 * w, zc + 0.5 * w});
    c.weak_corners.push_back({x, 0.025, zc + 0.5 * w});  // upper corner
  } else {
    p.notches.push_back({0.0, 0.040, zc - 0.5 * w, zc + 0.5 * w});
    p.notches.push_back({W - 0.040, W, zc - 0.5 * w, zc + 0.5 * w});
    c.weak_corners.push_back({x, 0.040, zc - 0.5 * w});      // lower corner of the left notch
    c.weak_corners.push_back({x, W - 0.040, zc + 0.5 * w});  // upper corner of the right notch
  }
  c.s = lattice::build_specimen(p, so);
  return c;
}

/// Axial force (N along the chord, tension > 0) of every beam in the current
/// state, from the same kernel the step uses.
template <class Model, class Lattice>
std::vector<double> beam_axial_forces(const Lattice& lat) {
  const auto& beams = lat.beams();
  std::vector<double> N(beams.size());
  const auto& x = lat.positions();
  const auto& q = lat.orientations();
  for (std::size_t b = 0; b < beams.size(); ++b) {
    auto copy = beams[b];
    const int i = copy.bond.i, j = copy.bond.j;
    const auto r = dbm::update_beam<Model>(copy, {x[i], q[i]}, {x[j], q[j]});
    const auto chord = (x[j] - x[i]).normalized();
    N[b] = double(r.loads.force_1.dot(chord));  // tension pulls element i towards j
  }
  return N;
}

namespace detail {

/// Principal direction (deg from y, in (-90, 90]) of points in the y-z plane.
inline double principal_angle_deg(const std::vector<Eigen::Vector3d>& p) {
  if (p.size() < 5) return std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const auto& x : p) m += x.tail<2>();
  m /= double(p.size());
  double syy = 0, szz = 0, syz = 0;
  for (const auto& x : p) {
    const Eigen::Vector2d d = x.tail<2>() - m;
    syy += d.x() * d.x(), szz += d.y() * d.y(), syz += d.x() * d.y();
  }
  double a = 0.5 * std::atan2(2 * syz, syy - szz) * 180.0 / 3.14159265358979323846;
  if (a <= -90) a += 180;
  return a;
}

}  // namespace detail

/// Runs the loading path on the plate c (from build_carpiuc_plate(o)).
template <class Model = carpiuc_model, class Observer = no_observer>
carpiuc_result run_carpiuc(const carpiuc_options& o, const carpiuc_specimen& c, const loading_path& path,
                           Observer&& obs = Observer{}) {
  namespace lt = dbm::lattice;
  static_assert(Model::planar && Model::damage_factor, "the Carpiuc plates are planar scenes with F_D");
  path.validate();
  dbm::detail::require_positive("samples", double(o.samples));
  if (!(o.fd_band >= 0)) throw parameter_error("fd_band", o.fd_band, ">= 0");
  const auto start = std::chrono::steady_clock::now();
  const lt::specimen& s = c.s;
  carpiuc_result r;
  r.t_model = c.t_model;
  r.thickness_scale = 0.05 / c.t_model;
  r.E_mu = c.E_mu;
  r.nu_M = c.nu_M;
  const double spacing = c.t_model / o.thickness_factor;
  r.weak_radius = o.weak_radius > 0 ? o.weak_radius : 2 * spacing;
  const double H = s.bounds.max().z() - s.bounds.min().z();
  r.beam_midpoint.reserve(s.beams.size());
  for (const auto& b : s.beams) r.beam_midpoint.push_back(0.5 * (s.position[b.i] + s.position[b.j]));
  const auto weak = dbm::make_damage_parameters(o.G_f, o.eps_e_weak, o.alpha);
  auto per_beam = [&](int k, const lt::beam_damage& def) {
    lt::beam_damage d = def;
    const Eigen::Vector3d& m = r.beam_midpoint[k];
    const double z = m.z() - s.bounds.min().z();
    if (z < o.fd_band || z > H - o.fd_band) {
      d.factor = 0;
      ++r.elastic_beams;
    }
    for (const auto& wc : c.weak_corners)
      if ((m - wc).tail<2>().norm() < r.weak_radius) {
        d.damage = weak;
        ++r.weakened_beams;
        break;
      }
    return d;
  };
  lt::material m{r.E_mu, o.nu_mu, dbm::make_damage_parameters(o.G_f, o.eps_e, o.alpha)};
  m.snap_back = lt::snap_back_policy::raise_energy;
  m.friction = o.friction;
  lt::integrator<double, Model> lat(s, m, o.dt_ratio, per_beam);
  r.raised_beams = lat.raised_beams();

  // One group per edge element; the rigid motion of its edge about the edge's centre.
  std::vector<int> top_groups;  // the reactions read: the top edge's
  for (int edge = 0; edge < 2; ++edge) {
    const bool top = edge == 1;
    std::vector<int> els;
    for (int i = 0; i < s.element_count(); ++i) {
      const double z = s.position[i].z();
      if (top ? z > s.bounds.max().z() - s.min_distance : z < s.bounds.min().z() + s.min_distance) els.push_back(i);
    }
    // The edge's centre: mid-width, at the mean height of its elements.
    const double yc = 0.5 * (s.bounds.min().y() + s.bounds.max().y());
    double zc = 0;
    for (int i : els) zc += s.position[i].z() / double(els.size());
    for (int i : els) {
      const int g = lat.add_group(std::string(top ? "top " : "bottom ") + std::to_string(i), {i});
      if (top) top_groups.push_back(g);
      const double dy = s.position[i].y() - yc, dz = s.position[i].z() - zc;
      const loading_path* P = &path;
      lat.impose_velocity(g, lt::dof::y, [P, top, dy, dz](double t) {
        const edge_motion e = P->at(top, t), v = P->rate(top, t);
        return v.uy - v.rx * (std::sin(e.rx) * dy + std::cos(e.rx) * dz);
      });
      lat.impose_velocity(g, lt::dof::z, [P, top, dy, dz](double t) {
        const edge_motion e = P->at(top, t), v = P->rate(top, t);
        return v.uz + v.rx * (std::cos(e.rx) * dy - std::sin(e.rx) * dz);
      });
      lat.impose_velocity(g, lt::dof::rx, [P, top](double t) { return P->rate(top, t).rx; });
    }
  }
  r.elements = s.element_count();
  r.beams = s.beam_count();
  r.dt = double(lat.dt());
  r.dt_crit = double(lat.dt_crit());
  obs.start(lat, s);

  const long total = long(std::ceil(path.duration() / r.dt));
  const long every = std::max(1L, total / o.samples);
  std::vector<unsigned char> was_damaged(s.beams.size(), 0);
  std::vector<Eigen::Vector3d> stage_new;
  std::size_t next_stage = 0;
  const double scale = r.thickness_scale;
  auto crack_force = [&](const std::vector<float>& D) {
    const auto N = beam_axial_forces<Model>(lat);
    double sum = 0;
    for (std::size_t b = 0; b < N.size(); ++b)
      if (D[b] > 0.5f) sum += N[b];
    return scale * sum;
  };
  while (lat.time() < path.duration() - 0.5 * r.dt) {
    const double t_stage = next_stage < path.stage_times.size() ? path.stage_times[next_stage] : path.duration();
    const long to_stage = std::max(1L, long(std::llround((t_stage - lat.time()) / r.dt)));
    lat.run(std::min(every, to_stage));
    carpiuc_point p;
    p.step = lat.steps();
    p.time = lat.time();
    p.top = path.at(true, p.time), p.bottom = path.at(false, p.time);
    for (int g : top_groups) {
      const auto R = lat.reaction(g);
      p.F_y += R[1], p.F_z += R[2];
    }
    p.F_y *= scale, p.F_z *= scale;
    if (!std::isfinite(p.F_y) || !std::isfinite(p.F_z))
      throw numerical_error("carpiuc: non-finite edge force at step " + std::to_string(p.step), p.step, -1, -1);
    const auto& beams = lat.beams();
    for (std::size_t b = 0; b < beams.size(); ++b) {
      const bool dmg = beams[b].damage.one_minus_D < 0.5;
      p.damaged += dmg;
      p.broken += beams[b].damage.broken;
      if (dmg && !was_damaged[b]) {
        was_damaged[b] = 1;
        stage_new.push_back(r.beam_midpoint[b]);
        if (r.initiation_time < 0) {
          r.initiation_time = p.time;
          r.initiation = r.beam_midpoint[b];
        }
      }
    }
    p.energy = lat.energy();
    r.max_energy_error = std::max(r.max_energy_error, p.energy.balance_error());
    r.friction_J = p.energy.friction;
    r.peak_F_z = std::max(r.peak_F_z, p.F_z);
    r.min_F_z = std::min(r.min_F_z, p.F_z);
    r.peak_F_y = std::max(r.peak_F_y, std::abs(p.F_y));
    r.curve.push_back(p);
    obs.sample(lat, p);
    if (next_stage < path.stage_times.size() && p.time >= path.stage_times[next_stage] - 0.5 * r.dt) {
      carpiuc_stage st;
      st.label = path.stage_labels[next_stage];
      st.time = p.time;
      st.step = p.step;
      for (const auto& b : beams) {
        st.D.push_back(float(b.damage.damage()));
        st.broken.push_back(b.damage.broken ? 1 : 0);
      }
      st.new_damaged = int(stage_new.size());
      st.band_angle_deg = detail::principal_angle_deg(stage_new);
      st.crack_axial_force = crack_force(st.D);
      stage_new.clear();
      obs.snapshot(lat, st);
      r.stages.push_back(std::move(st));
      ++next_stage;
    }
  }
  if (r.initiation_time >= 0) {
    r.initiation_distance = std::numeric_limits<double>::infinity();
    for (const auto& wc : c.weak_corners)
      r.initiation_distance = std::min(r.initiation_distance, (r.initiation - wc).tail<2>().norm());
  }
  r.steps = lat.steps();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace verify
}  // namespace dbm
