// Tension of the cylinder of paper 3.2 (70 mm long, radius 35 mm) to complete
// failure on LAMMPS's MPI engine (docs/lammps.md), or with --reference on dbm's
// reference integrator, with the same specimen, loading, sampling and output.
//
//   mpirun -np N lammps_tension [--elements N] [--seed S] [--speed V] [--samples K]
//                               [--skin M] [--cutoff R] [--drift W] [--out DIR] [--reference]
//
// The elements within one minimum distance of the end faces move axially at
// +-V/2 (LAMMPS: `velocity set` and `fix setforce NULL NULL 0.0`, lateral motion
// free); stress = mean axial beam reaction of the two ends / section area,
// strain = imposed elongation / distance between the two end layers; the run
// stops when the stress has fallen below 1% of its peak after twice the peak
// strain (or at --max-strain).  Rank 0 writes DIR/stress_strain.csv,
// DIR/summary.json and DIR/final_state.bin (per element x, v, omega, q, then per
// beam 1 - D, broken, dissipated I*, II*: raw doubles, for bit comparisons),
// and LAMMPS's log to DIR/log.lammps.  Exit status 0 when the run ended, failed
// or not (summary.json's failed and stop_reason say which), 1 on an error.
#include "dbm_lammps.hpp"

#include <dbm/lattice.hpp>
#include <dbm/lattice/specimen.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace {

namespace lt = dbm::lattice;

struct settings {
  int elements = 300;
  std::uint64_t seed = 1;
  double speed = 0.5;  // m/s: fast, for a test of seconds (paper: 1.6e-3)
  double E_mu = 100.3e9, r_mu = 0.4286, nu_mu = 0.3;  // calibrated: docs/calibration.md
  double G_f = 50, eps_e = 8e-5, alpha = 8;            // paper 3.2
  double dt_ratio = 0.1, max_strain = 2e-3;
  int samples = 400;         // points of the curve
  double skin_ratio = 1e-3;  // neighbour skin / minimum distance: re-neighbours often
  double cutoff_ratio = 1.5; // ghost cutoff / longest rest length (plus the skin)
  double drift = 0;          // m/s: rigid velocity along z superposed, so that atoms migrate
  // The beams' state written to the per-atom slots every K steps, LAMMPS
  // re-neighbouring every K steps (neigh_every 0: the same K); K = 10 costs one
  // step in ten of scattered writes (docs/lammps.md) and changes no bit.
  int write_every = 10;
  int neigh_every = 0;
  std::string out = "results/lammps_tension";
  bool reference = false;
};

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

/// What both engines share: specimen, beams, loading, sampling.
struct problem {
  lt::specimen s;
  std::vector<int> bottom, top;
  double gauge = 0;
};

problem make_problem(const settings& st) {
  problem p;
  lt::specimen_options so;
  so.seed = st.seed;
  so.elements = st.elements;
  so.r_mu = st.r_mu;
  p.s = lt::build_specimen(lt::cylinder{0.035, 0.070}, so);
  for (int i = 0; i < p.s.element_count(); ++i) {
    if (p.s.position[i].z() < p.s.min_distance) p.bottom.push_back(i);
    else if (p.s.position[i].z() > 0.070 - p.s.min_distance) p.top.push_back(i);
  }
  auto mean_z = [&](const std::vector<int>& g) {
    double z = 0;
    for (int i : g) z += p.s.position[i].z();
    return z / double(g.size());
  };
  p.gauge = mean_z(p.top) - mean_z(p.bottom);
  return p;
}

/// One point of the curve, and the stopping rule of cylinder_tension.
struct curve {
  explicit curve(const std::string& path)
      : csv(path, {"step", "time_s", "strain", "stress_Pa", "displacement_m", "broken_beams"}, 50) {}
  lt::csv_writer csv;
  double peak = 0, peak_strain = 0, work_per_area = 0, last_u = 0, last_stress = 0;
  bool failed = false;
  /// true: stop.
  bool add(long step, double time, double u, double stress, double strain, long broken) {
    work_per_area += 0.5 * (stress + last_stress) * (u - last_u);
    last_u = u, last_stress = stress;
    if (stress > peak) peak = stress, peak_strain = strain;
    csv.row({double(step), time, strain, stress, u, double(broken)});
    failed = peak > 0 && strain > 2 * peak_strain && stress < 0.01 * peak;
    return failed;
  }
};

lt::material make_material(const settings& st) {
  lt::material m{st.E_mu, st.nu_mu, dbm::make_damage_parameters(st.G_f, st.eps_e, st.alpha)};
  m.snap_back = lt::snap_back_policy::raise_energy;
  return m;
}

/// Time integration of the imposed displacement, as the reference integrator
/// does it (one addition per step), so that both engines report the same u.
struct imposed_motion {
  double top = 0, bottom = 0, time = 0;
  void step(double dt, double v_top, double v_bottom) {
    top += dt * v_top;
    bottom += dt * v_bottom;
    time += dt;
  }
  double elongation() const { return top - bottom; }
};

void write_final_state(const std::string& path, const std::vector<double>& elements,
                       const std::vector<double>& beams) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(elements.data()), std::streamsize(elements.size() * sizeof(double)));
  f.write(reinterpret_cast<const char*>(beams.data()), std::streamsize(beams.size() * sizeof(double)));
  if (!f) throw dbm::io_error("cannot write '" + path + "'");
}

nlohmann::json common_summary(const settings& st, const problem& p, long steps, const curve& c) {
  return {{"elements", p.s.element_count()}, {"beams", p.s.beam_count()}, {"steps", steps},
          {"seed", st.seed}, {"speed_m_s", st.speed}, {"drift_m_s", st.drift}, {"peak_stress_Pa", c.peak},
          {"peak_strain", c.peak_strain}, {"Gf_J_m2", c.work_per_area}, {"failed", c.failed},
          {"stop_reason", c.failed ? "complete_failure" : "max_strain"}};
}

void write_summary(const std::string& dir, const nlohmann::json& j) {
  std::ofstream f(dir + "/summary.json", std::ios::trunc);
  f << j.dump(2) << "\n";
  if (!f) throw dbm::io_error("cannot write '" + dir + "/summary.json'");
}

int run_reference(const settings& st) {
  const problem p = make_problem(st);
  lt::integrator<double> lat(p.s, make_material(st), st.dt_ratio);
  const int gb = lat.add_group("bottom", p.bottom), gt = lat.add_group("top", p.top);
  lat.impose_velocity(gb, lt::dof::z, st.drift - 0.5 * st.speed);
  lat.impose_velocity(gt, lt::dof::z, st.drift + 0.5 * st.speed);
  if (st.drift != 0)
    for (int i = 0; i < lat.element_count(); ++i)
      lat.set_velocity(i, Eigen::Vector3d(0, 0, st.drift), Eigen::Vector3d::Zero());
  const long max_steps = long(st.max_strain * p.gauge / st.speed / double(lat.dt())) + 1;
  const long every = std::max(1L, max_steps / st.samples);
  std::filesystem::create_directories(st.out);
  curve c(st.out + "/stress_strain.csv");
  std::printf("reference integrator: %d elements, %d beams, dt = %.4g s, at most %ld steps\n",
              p.s.element_count(), p.s.beam_count(), double(lat.dt()), max_steps);
  const double t0 = MPI_Wtime();
  const std::clock_t c0 = std::clock();
  while (lat.steps() < max_steps) {
    lat.run(every);
    const double u = lat.imposed_displacement(gt, lt::dof::z) - lat.imposed_displacement(gb, lt::dof::z);
    const double stress = 0.5 * (lat.reaction(gt)[2] - lat.reaction(gb)[2]) / p.s.section_area;
    if (c.add(lat.steps(), lat.time(), u, stress, u / p.gauge, lat.broken_count())) break;
  }
  const double wall = MPI_Wtime() - t0;
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  std::vector<double> elements(13 * std::size_t(lat.element_count())), beams;
  for (int i = 0; i < lat.element_count(); ++i) {
    double* o = &elements[13 * std::size_t(i)];
    const auto& q = lat.orientations()[i];
    for (int d = 0; d < 3; ++d)
      o[d] = lat.positions()[i][d], o[3 + d] = lat.velocities()[i][d], o[6 + d] = 0;
    o[9] = q.w(), o[10] = q.x(), o[11] = q.y(), o[12] = q.z();
  }
  for (const auto& b : lat.beams())
    beams.insert(beams.end(), {b.damage.one_minus_D, b.damage.broken ? 1.0 : 0.0, b.dissipated_I, b.dissipated_II});
  write_final_state(st.out + "/final_state.bin", elements, beams);
  nlohmann::json j = common_summary(st, p, lat.steps(), c);
  j["engine"] = "reference";
  j["ranks"] = 1;
  // At the end only: sampling energy() would enter the timing of the loop.
  j["energy_balance_error_at_end"] = lat.energy().balance_error();
  j["dt"] = double(lat.dt());
  j["broken_beams"] = lat.broken_count();
  j["wall_s"] = wall;
  j["ns_per_atom_step"] = 1e9 * wall / (double(p.s.element_count()) * double(lat.steps()));
  j["cpu_ns_per_atom_step"] = 1e9 * cpu / (double(p.s.element_count()) * double(lat.steps()));
  write_summary(st.out, j);
  std::printf("peak stress %.6g Pa at strain %.4g; G_f = %.4g J/m^2; %s after %ld steps (%d broken); %.3f s\n",
              c.peak, c.peak_strain, c.work_per_area, c.failed ? "complete failure" : "NOT failed",
              lat.steps(), lat.broken_count(), wall);
  // A finished run exits 0, failed or not (summary.json says which): with the
  // energy-consistent closure a tension specimen keeps a tail of a fifth of its
  // peak far past it (docs/verification.md), so complete failure is not reached
  // by every --max-strain.
  return 0;
}

int run_lammps(const settings& st, int rank, int ranks) {
  const problem p = make_problem(st);
  const lt::material m = make_material(st);
  // The reference integrator sets up the beams (snap-back policy included) and
  // the time step: the same numbers on both engines.
  const lt::integrator<double> setup(p.s, m, st.dt_ratio);
  const double dt = double(setup.dt());
  const int n = p.s.element_count();
  std::vector<int> degree(n, 0), type(n, 1);
  for (const auto& b : p.s.beams) ++degree[b.i], ++degree[b.j];
  for (int i : p.bottom) type[i] = 2;
  for (int i : p.top) type[i] = 3;
  const int max_degree = *std::max_element(degree.begin(), degree.end());

  if (rank == 0) std::filesystem::create_directories(st.out);
  MPI_Barrier(MPI_COMM_WORLD);
  const std::string log = st.out + "/log.lammps";
  // Debian's LAMMPS is built without exceptions: a failing command ends the
  // process, with LAMMPS's message in the log only (the screen is off).
  if (rank == 0) std::printf("LAMMPS log (and errors): %s\n", log.c_str());
  std::vector<std::string> args{"lammps_tension", "-screen", "none", "-log", log, "-nocite"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  void* lmp = lammps_open(int(argv.size()), argv.data(), MPI_COMM_WORLD, nullptr);
  if (lmp == nullptr) throw dbm::io_error("lammps_open failed (see " + log + ")");
  // lammps_close at every exit, error or not.
  std::unique_ptr<void, void (*)(void*)> guard(lmp, [](void* h) { lammps_close(h); });
  auto cmd = [&](const std::string& c) { dbm::lammps::command(lmp, c); };
  cmd("units si");
  cmd("atom_style sphere");
  cmd("dimension 3");
  // No periodic images: ghosts are exact copies.  Shrink-wrapped, except along z
  // with a drift: a fixed box that the specimen crosses, cut across z between
  // the ranks, so that atoms migrate.
  cmd(st.drift != 0 ? "boundary s s f" : "boundary s s s");
  if (st.drift != 0) cmd("processors 1 1 *");
  cmd("newton off");      // no reverse communication: ghosts carry no force
  cmd("atom_modify map array");

  dbm::lammps::beam_coupling<> coupling(lmp, MPI_COMM_WORLD);
  const auto& bx = p.s.bounds;
  const long max_steps = long(st.max_strain * p.gauge / st.speed / dt) + 1;
  const double margin = 0.1 * 0.070, travel = std::abs(st.drift) * double(max_steps) * dt;
  cmd("region box block " + num(bx.min().x() - margin) + " " + num(bx.max().x() + margin) + " " +
      num(bx.min().y() - margin) + " " + num(bx.max().y() + margin) + " " +
      num(bx.min().z() - margin - (st.drift < 0 ? travel : 0)) + " " +
      num(bx.max().z() + margin + (st.drift > 0 ? travel : 0)) + " units box");
  cmd("create_box 3 box");
  coupling.define_storage(max_degree);
  coupling.create_elements(p.s.position, p.s.mass, p.s.inertia, type);
  coupling.assign_beams(setup.beams());
  const double skin = st.skin_ratio * p.s.min_distance;
  // An intact beam breaks at a few 1e-4 of strain: ghosts out to 1.5 L0_max + skin.
  cmd("comm_modify mode single cutoff " + num(st.cutoff_ratio * coupling.max_beam_length() + skin) +
      " vel yes");
  cmd("neighbor " + num(skin) + " bin");
  // Atoms (and their beam slots) move only when LAMMPS re-neighbours: at
  // steps that are multiples of neigh_every, after which the coupling writes
  // the state (write_state_every refuses the mismatch at run time).
  const int neigh_every = st.neigh_every > 0 ? st.neigh_every : st.write_every;
  cmd("neigh_modify every " + std::to_string(neigh_every) + " delay 0 check yes");
  coupling.write_state_every(st.write_every);
  cmd("timestep " + num(dt));
  cmd("group bottom type 2");
  cmd("group top type 3");
  coupling.attach(dt);  // before the setforce fixes: they zero z after the beams wrote it
  cmd("fix integrate all nve/sphere");
  const double v_top = st.drift + 0.5 * st.speed, v_bottom = st.drift - 0.5 * st.speed;
  if (st.drift != 0) cmd("velocity all set NULL NULL " + num(st.drift) + " units box");
  cmd("velocity bottom set NULL NULL " + num(v_bottom) + " units box");
  cmd("velocity top set NULL NULL " + num(v_top) + " units box");
  cmd("fix hold_bottom bottom setforce NULL NULL 0.0");
  cmd("fix hold_top top setforce NULL NULL 0.0");
  cmd("thermo 0");
  std::vector<int> tracked = p.bottom;
  tracked.insert(tracked.end(), p.top.begin(), p.top.end());
  coupling.track(tracked);

  const long every = std::max(1L, max_steps / st.samples);
  std::unique_ptr<curve> c;
  if (rank == 0) {
    c = std::make_unique<curve>(st.out + "/stress_strain.csv");
    std::printf("LAMMPS, %d rank%s: %d elements, %d beams (at most %d per element), dt = %.4g s, "
                "at most %ld steps\n", ranks, ranks > 1 ? "s" : "", n, p.s.beam_count(), max_degree, dt,
                max_steps);
  }
  imposed_motion motion;
  long steps = 0;
  bool stop = false;
  MPI_Barrier(MPI_COMM_WORLD);
  const double t0 = MPI_Wtime();
  const std::clock_t c0 = std::clock();
  while (steps < max_steps && !stop) {
    cmd("run " + std::to_string(every) + (steps == 0 ? "" : " pre no post no"));
    for (long k = 0; k < every; ++k) motion.step(dt, v_top, v_bottom);
    steps += every;
    // The reaction as the reference integrator sums it: minus the beam forces,
    // element by element in group order.
    const std::vector<double> loads = coupling.tracked_loads();
    double r_bottom = 0, r_top = 0;
    for (std::size_t k = 0; k < p.bottom.size(); ++k) r_bottom += -loads[6 * k + 2];
    for (std::size_t k = 0; k < p.top.size(); ++k) r_top += -loads[6 * (p.bottom.size() + k) + 2];
    const double stress = 0.5 * (r_top - r_bottom) / p.s.section_area;
    const double u = motion.elongation();
    const long broken = coupling.broken_count();
    int s = 0;
    if (rank == 0) s = c->add(steps, motion.time, u, stress, u / p.gauge, broken);
    MPI_Bcast(&s, 1, MPI_INT, 0, MPI_COMM_WORLD);  // every rank stops together
    stop = s != 0;
  }
  const double wall = MPI_Wtime() - t0;
  // Processor time summed over the ranks: the cost, whatever else the machine runs.
  double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC, all_cpu = 0;
  MPI_Reduce(&cpu, &all_cpu, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
  double callback_cpu = coupling.callback_cpu_seconds(), all_callback_cpu = 0;
  MPI_Reduce(&callback_cpu, &all_callback_cpu, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
  long evaluations = coupling.evaluations(), all_evaluations = 0;
  MPI_Reduce(&evaluations, &all_evaluations, 1, MPI_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  long rebuilds = coupling.batch_rebuilds(), max_rebuilds = 0;
  MPI_Reduce(&rebuilds, &max_rebuilds, 1, MPI_LONG, MPI_MAX, 0, MPI_COMM_WORLD);
  double callback_s = coupling.callback_seconds(), max_callback_s = 0;
  MPI_Reduce(&callback_s, &max_callback_s, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
  const std::vector<double> elements = coupling.element_states();
  const std::vector<double> beams = coupling.beam_states();
  const long broken = coupling.broken_count();
  const long inconsistent = coupling.verify(setup.beams());
  const long migrated = coupling.migrated_count();
  if (rank == 0)
    std::printf("%ld elements migrated to another rank; %ld inconsistent beam slots at the end\n", migrated,
                inconsistent);
  if (rank == 0) {
    write_final_state(st.out + "/final_state.bin", elements, beams);
    nlohmann::json j = common_summary(st, p, steps, *c);
    j["engine"] = "lammps";
    j["ranks"] = ranks;
    j["dt"] = dt;
    j["broken_beams"] = broken;
    j["wall_s"] = wall;
    j["ns_per_atom_step"] = 1e9 * wall / (double(n) * double(steps));
    j["core_ns_per_atom_step"] = 1e9 * wall * ranks / (double(n) * double(steps));
    // Evaluations per beam and step: 1 on one rank; more when beams span ranks.
    j["evaluations_per_beam_step"] = double(all_evaluations) / (double(p.s.beam_count()) * double(steps));
    j["cpu_ns_per_atom_step"] = 1e9 * all_cpu / (double(n) * double(steps));
    j["callback_cpu_ns_per_atom_step"] = 1e9 * all_callback_cpu / (double(n) * double(steps));
    j["callback_s"] = max_callback_s;  // slowest rank
    j["callback_ns_per_atom_step"] = 1e9 * max_callback_s / (double(n) * double(steps));
    j["batch_rebuilds"] = max_rebuilds;  // most on any rank
    j["skin_m"] = skin;
    j["write_state_every"] = st.write_every;
    j["neigh_every"] = neigh_every;
    j["migrated_elements"] = migrated;
    j["inconsistent_slots"] = inconsistent;
    write_summary(st.out, j);
    std::printf("peak stress %.6g Pa at strain %.4g; G_f = %.4g J/m^2; %s after %ld steps (%ld broken); %.3f s\n",
                c->peak, c->peak_strain, c->work_per_area, c->failed ? "complete failure" : "NOT failed",
                steps, broken, wall);
  }
  return 0;  // finished, failed or not (see the reference run's return)
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  CLI::App app{"dbm cylinder tension to failure on LAMMPS (docs/lammps.md)"};
  settings st;
  app.add_option("--elements", st.elements, "target number of elements")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", st.seed, "seed of the specimen")->capture_default_str();
  app.add_option("--speed", st.speed, "elongation speed, m/s (paper: 1.6e-3)")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--dt-ratio", st.dt_ratio, "dt / dt_crit, in (0, 1)")->capture_default_str();
  app.add_option("--max-strain", st.max_strain, "stop there if not failed")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--samples", st.samples, "points of the stress-strain curve")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--skin", st.skin_ratio, "neighbour skin / minimum distance")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--cutoff", st.cutoff_ratio, "ghost cutoff / longest rest length (plus the skin)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--drift", st.drift, "rigid velocity along z superposed on the specimen, m/s (atoms "
                 "then cross the ranks' sub-domains)")->capture_default_str();
  app.add_option("--write-state-every", st.write_every,
                 "write the beams' state to the per-atom slots every K steps (LAMMPS re-neighbours every K "
                 "steps; the results do not depend on K)")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--neigh-every", st.neigh_every,
                 "LAMMPS's neigh_modify every (0: --write-state-every's; another value that is not a "
                 "multiple of it stops the run once atoms move between two writes)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--out", st.out, "output directory")->capture_default_str();
  app.add_flag("--reference", st.reference, "run dbm's reference integrator instead (one rank)");
  int status = 0;
  try {
    app.parse(argc, argv);
    if (st.reference && ranks != 1)
      throw dbm::parameter_error("MPI ranks with --reference", ranks, "1");
    status = st.reference ? run_reference(st) : run_lammps(st, rank, ranks);
  } catch (const CLI::ParseError& e) {
    status = rank == 0 ? app.exit(e) : (e.get_exit_code() != 0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lammps_tension (rank %d): %s\n", rank, e.what());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return status;
}
