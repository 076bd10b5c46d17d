// dbm on LAMMPS: damaging beams evaluated in a `fix external` callback through
// LAMMPS's C library API (lammps/library.h), on LAMMPS's MPI domain
// decomposition, atom migration, ghost exchange and `fix nve/sphere` time
// integration.  See docs/lammps.md.
//
// What lives where:
//   * each element is a LAMMPS atom (atom_style sphere: x, v, omega, torque,
//     rmass, radius); tag = element index + 1;
//   * its orientation quaternion (w, x, y, z) in `d2_dbm_q` (fix property/atom,
//     ghost yes), advanced here from omega: atom_style sphere has none;
//   * each of its beams in a slot: `i2_dbm_link` (partner tag, the beam's slot
//     in the partner, global beam id) and `d2_dbm_beam` (the damaging_beam:
//     rest geometry, rest frames, pseudo-mode constants, damage state), both
//     migrating with the atom.  A beam has one copy in each of its two atoms.
//
// One step, inside LAMMPS's velocity Verlet (fix nve/sphere has already done
// the first half kick and the drift of x):
//   1. q = exp(dt omega / 2) q for local and ghost atoms alike: ghost copies of
//      property/atom values are refreshed only when ghosts are rebuilt, and the
//      same arithmetic on the same omega (comm_modify vel yes) gives the owner's
//      bits;
//   2. every beam touching a local atom is evaluated by dbm::update_beams (the
//      kernel update_beam calls too, vectorised over the rank's beams), on the
//      slot's constants and state queued into one batch, in its
//      canonical orientation (lower tag = element 1), from the local atom and
//      the partner (local or ghost): the two ranks holding a beam do the same
//      arithmetic on the same bits and evolve the same damage;
//   3. each local atom sums its slots in slot order (independent of ranks and
//      atom order) into fexternal (overwritten) and torque (added);
//   4. the beams' new state (the fields the model's kernel writes:
//      for_each_written_field) goes to their slots at every step, or with
//      write_state_every(K) only before LAMMPS may next move atoms (the batch
//      keeps it in between: the same bits).
// Ghost forces are never sent to their owners: a beam between atoms on two
// ranks is evaluated on both, each keeping its own end.
#pragma once

#include <dbm/beam_arrays.hpp>
#include <dbm/beam_kernel.hpp>

#include "beam_slots.hpp"
#include <dbm/error.hpp>

#include <mpi.h>
#define LAMMPS_LIB_MPI
#include <lammps/library.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

namespace dbm {
namespace lammps {

/// Runs one LAMMPS command; a failure becomes a dbm::io_error with LAMMPS's
/// message when LAMMPS is built with exceptions (LAMMPS_EXCEPTIONS).  Debian's
/// is not: there LAMMPS itself prints the error (screen, log) and exits.
inline void command(void* lmp, const std::string& c) {
  lammps_command(lmp, c.c_str());
  if (lammps_has_error(lmp)) {
    char buf[1024] = {0};
    lammps_get_last_error_message(lmp, buf, sizeof buf);
    throw io_error("LAMMPS command '" + c + "' failed: " + buf);
  }
}

/// The coupling of one LAMMPS instance.  Use (every rank, same arguments):
///   beam_coupling c(lmp, comm);
///   ... units, atom_style sphere, boundary, create_box (any commands) ...
///   c.define_storage(max_beams_per_atom);          // before atoms exist
///   c.create_elements(position, mass, inertia, type);
///   c.assign_beams(beams);                           // bond.i, bond.j = tag - 1
///   c.attach(dt);                                    // fix external + callback
///   ... fix nve/sphere, boundary conditions, run ...
/// Model: the compile-time effects of dbm::update_beam (scene effects such as
/// damping and planar are LAMMPS's business here and are ignored).
template <class Model = model<>>
class beam_coupling {
public:
  beam_coupling(void* lmp, MPI_Comm comm) : lmp_(lmp), comm_(comm) {
    if (lmp_ == nullptr) throw parameter_error("LAMMPS handle", 0.0, "non-null");
    if (lammps_extract_setting(lmp_, "tagint") != 4)
      throw parameter_error("LAMMPS tagint size", double(lammps_extract_setting(lmp_, "tagint")),
                            "4 bytes (a -DLAMMPS_SMALLBIG build, Debian's)");
    if (lammps_extract_setting(lmp_, "sphere_flag") != 1)
      throw parameter_error("LAMMPS atom style", 0.0, "sphere (omega, torque, radius, rmass)",
                            ": run 'atom_style sphere' before making the coupling");
    MPI_Comm_rank(comm_, &rank_);
  }
  beam_coupling(const beam_coupling&) = delete;
  beam_coupling& operator=(const beam_coupling&) = delete;

  /// Any command may change the atoms or their slots: the state of the last
  /// step goes to the slots first, and the next step rebuilds its batch of
  /// beams from them.
  void command(const std::string& c) {
    commit_state();
    batch_valid_ = false;
    lammps::command(lmp_, c);
  }

  /// Writes the beams' state to the slots only at the steps after which LAMMPS
  /// may re-neighbour (and so move atoms with their slots): the steps n with
  /// (n + 1) a multiple of `steps`, and before any command().  The default, 1,
  /// writes it at every step.  steps > 1 needs LAMMPS to re-neighbour only at
  /// steps that are multiples of it: `neigh_modify every <steps> delay 0`
  /// (or a delay that is a multiple of it) and the first run's set-up at such
  /// a step.  The state stays exact either way (the batch keeps it between the
  /// writes); if the atoms change at a step whose state was not written, the
  /// run stops and says so.  Why: the state is scattered over the per-atom slots
  /// (two per beam), and writing it is most of what the callback costs beyond
  /// the kernel on a large lattice (docs/lammps.md).
  void write_state_every(int steps) {
    if (steps < 1) throw parameter_error("write_state_every", double(steps), ">= 1");
    write_every_ = steps;
  }

  /// Per-atom storage: the quaternion (ghost yes: the partner's orientation is
  /// read from ghosts) and max_beams slots (ghost no: only owners evaluate).
  void define_storage(int max_beams) {
    if (max_beams < 1) throw parameter_error("max_beams per atom", max_beams, ">= 1");
    slots_ = max_beams;
    command("fix dbm_q all property/atom d2_dbm_q 4 ghost yes");
    command("fix dbm_beams all property/atom i2_dbm_link " + std::to_string(link_width * slots_) +
            " d2_dbm_beam " + std::to_string(beam_slot_width * slots_) + " ghost no");
  }

  /// Creates element k as atom tag k + 1 of the given type, with its mass and
  /// its (spherical) inertia: LAMMPS's I = 0.4 m r^2, so r is set from I.
  /// The orientation starts at the identity.
  void create_elements(const std::vector<Eigen::Vector3d>& position, const std::vector<double>& mass,
                       const std::vector<double>& inertia, const std::vector<int>& type) {
    batch_valid_ = false;
    const std::size_t n = position.size();
    if (n < 2 || mass.size() != n || inertia.size() != n || type.size() != n)
      throw parameter_error("elements", double(n), ">= 2, with as many masses, inertias and types");
    std::vector<int> id(n);
    std::vector<double> x(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      detail::require_positive("mass", mass[k]);
      detail::require_positive("inertia", inertia[k]);
      id[k] = int(k) + 1;
      for (int d = 0; d < 3; ++d) x[3 * k + d] = position[k][d];
    }
    // Every rank passes the whole list; each keeps the atoms in its sub-domain.
    const int created = lammps_create_atoms(lmp_, int(n), id.data(), type.data(), x.data(), nullptr,
                                            nullptr, 1);
    if (lammps_has_error(lmp_) || lammps_get_natoms(lmp_) != double(n))
      throw io_error("LAMMPS created " + std::to_string(long(lammps_get_natoms(lmp_))) + " of " +
                     std::to_string(n) + " atoms (this rank: " + std::to_string(created) +
                     "): the box must contain every element");
    natoms_ = int(n);
    const int nlocal = lammps_extract_setting(lmp_, "nlocal");
    const int* tag = static_cast<int*>(lammps_extract_atom(lmp_, "id"));
    double* rmass = static_cast<double*>(lammps_extract_atom(lmp_, "rmass"));
    double* radius = static_cast<double*>(lammps_extract_atom(lmp_, "radius"));
    double** q = static_cast<double**>(lammps_extract_atom(lmp_, "d2_dbm_q"));
    if (q == nullptr) throw io_error("d2_dbm_q not found: call define_storage() first");
    std::vector<int> mine(n, 0);
    for (int a = 0; a < nlocal; ++a) {
      const int k = tag[a] - 1;
      rmass[a] = mass[k];
      radius[a] = std::sqrt(inertia[k] / (0.4 * mass[k]));
      q[a][0] = 1, q[a][1] = q[a][2] = q[a][3] = 0;
      mine[k] = rank_;
    }
    first_rank_.assign(n, 0);
    MPI_Allreduce(mine.data(), first_rank_.data(), int(n), MPI_INT, MPI_SUM, comm_);
  }

  /// Puts every beam into the slots of its two atoms (the local ones).  Every
  /// rank passes the whole list; bond.i < bond.j are element indices (tag - 1),
  /// and the beams were made in that orientation (make_damaging_beam(i, j, ...)
  /// with i < j): the canonical one, lower tag first.
  void assign_beams(const std::vector<damaging_beam<double>>& beams) {
    batch_valid_ = false;
    if (slots_ == 0) throw parameter_error("slots", 0.0, ">= 1", ": call define_storage() first");
    std::vector<int> degree(natoms_, 0);
    std::vector<int> slot_i(beams.size()), slot_j(beams.size());
    max_length_ = 0;
    for (std::size_t b = 0; b < beams.size(); ++b) {
      const int i = beams[b].bond.i, j = beams[b].bond.j;
      if (i < 0 || j >= natoms_ || !(i < j))
        throw parameter_error("beam " + std::to_string(b) + " elements", double(i),
                              "0 <= i < j < " + std::to_string(natoms_) + " (canonical: lower tag first)");
      slot_i[b] = degree[i]++;
      slot_j[b] = degree[j]++;
      max_length_ = std::max(max_length_, beams[b].bond.props.L0);
    }
    for (int k = 0; k < natoms_; ++k)
      if (degree[k] > slots_)
        throw parameter_error("beams of element " + std::to_string(k), degree[k],
                              "<= max_beams (" + std::to_string(slots_) + ") given to define_storage()");
    beam_count_ = int(beams.size());
    const int nlocal = lammps_extract_setting(lmp_, "nlocal");
    const int* tag = static_cast<int*>(lammps_extract_atom(lmp_, "id"));
    int** link = static_cast<int**>(lammps_extract_atom(lmp_, "i2_dbm_link"));
    double** slot = static_cast<double**>(lammps_extract_atom(lmp_, "d2_dbm_beam"));
    std::vector<int> local(natoms_, -1);
    for (int a = 0; a < nlocal; ++a) local[tag[a] - 1] = a;
    for (int a = 0; a < nlocal; ++a) {
      std::fill(link[a], link[a] + link_width * slots_, 0);
      std::fill(slot[a], slot[a] + beam_slot_width * slots_, 0.0);
    }
    for (std::size_t b = 0; b < beams.size(); ++b) {
      const int i = beams[b].bond.i, j = beams[b].bond.j;
      if (const int a = local[i]; a >= 0) {
        int* l = link[a] + link_width * slot_i[b];
        l[0] = j + 1, l[1] = slot_j[b], l[2] = int(b);
        pack_beam(beams[b], slot[a] + beam_slot_width * slot_i[b]);
      }
      if (const int a = local[j]; a >= 0) {
        int* l = link[a] + link_width * slot_j[b];
        l[0] = i + 1, l[1] = slot_i[b], l[2] = int(b);
        pack_beam(beams[b], slot[a] + beam_slot_width * slot_j[b]);
      }
    }
  }

  /// Longest rest length: `comm_modify cutoff` must exceed the longest current
  /// beam plus the neighbour skin, or a partner may be missing from the ghosts.
  double max_beam_length() const { return max_length_; }

  /// Defines `fix <id> all external pf/callback 1 1` and hooks the beam loop
  /// into it.  dt: LAMMPS's time step (the quaternion drift uses it).
  void attach(double dt, const std::string& fix_id = "dbm_beams_force") {
    detail::require_positive("dt", dt);
    dt_ = dt;
    command("fix " + fix_id + " all external pf/callback 1 1");
    lammps_set_fix_external_callback(lmp_, fix_id.c_str(), &beam_coupling::callback, this);
    last_step_ = long(*static_cast<int64_t*>(lammps_extract_global(lmp_, "ntimestep")));
  }

  /// Elements (tags - 1) whose beam force and moment are recorded at every
  /// evaluation (for reactions): tracked_loads() returns them.
  void track(std::vector<int> elements) {
    for (int e : elements)
      if (e < 0 || e >= natoms_)
        throw parameter_error("tracked element", e, "[0, " + std::to_string(natoms_ - 1) + "]");
    tracked_ = std::move(elements);
    tracked_slot_.assign(natoms_, -1);
    for (std::size_t k = 0; k < tracked_.size(); ++k) tracked_slot_[tracked_[k]] = int(k);
    tracked_local_.assign(6 * tracked_.size(), 0.0);
  }

  /// Collective.  Beam force (0-2) and moment (3-5) on each tracked element at
  /// the last evaluation, in track() order; exact whatever the rank count (one
  /// rank contributes each value, the others add zeros).
  std::vector<double> tracked_loads() const {
    std::vector<double> out(tracked_local_.size(), 0.0);
    MPI_Allreduce(tracked_local_.data(), out.data(), int(out.size()), MPI_DOUBLE, MPI_SUM, comm_);
    return out;
  }

  /// Collective.  Broken beams (each counted by the owner of its lower tag).
  long broken_count() const {
    commit_state();
    long here = 0;
    for_each_owned_beam([&](int, const double* s) { here += slot_state(s).broken != 0.0; });
    long all = 0;
    MPI_Allreduce(&here, &all, 1, MPI_LONG, MPI_SUM, comm_);
    return all;
  }

  /// Collective.  Per beam (global id): its kernel state, the fields of
  /// beam_state (1 - D, broken, dissipated I*, II*: state_width values per
  /// beam), identical on every rank.  Memory of the whole lattice on every
  /// rank: for tests and the end of modest runs.
  static constexpr int state_width = int(beam_state<double>::count);
  std::vector<double> beam_states() const {
    commit_state();
    std::vector<double> here(state_width * std::size_t(beam_count_), 0.0), all(here.size());
    for_each_owned_beam([&](int b, const double* s) {
      for (int k = 0; k < state_width; ++k) here[state_width * std::size_t(b) + k] = s[beam_constant_width + k];
    });
    MPI_Allreduce(here.data(), all.data(), int(all.size()), MPI_DOUBLE, MPI_SUM, comm_);
    // The sum with the other ranks' zeros turns a -0.0 (an onset rotation, say)
    // into +0.0; adding +0.0 does the same on one rank, so that the bytes
    // compare across rank counts.
    for (double& v : all) v += 0.0;
    return all;
  }

  /// Collective.  Per element (tag - 1): x (3), v (3), omega (3), q (4), on
  /// every rank (as beam_states(): whole-lattice memory).
  std::vector<double> element_states() const {
    const int nlocal = lammps_extract_setting(lmp_, "nlocal");
    const int* tag = static_cast<int*>(lammps_extract_atom(lmp_, "id"));
    double** x = static_cast<double**>(lammps_extract_atom(lmp_, "x"));
    double** v = static_cast<double**>(lammps_extract_atom(lmp_, "v"));
    double** w = static_cast<double**>(lammps_extract_atom(lmp_, "omega"));
    double** q = static_cast<double**>(lammps_extract_atom(lmp_, "d2_dbm_q"));
    std::vector<double> here(13 * std::size_t(natoms_), 0.0), all(here.size());
    for (int a = 0; a < nlocal; ++a) {
      double* o = here.data() + 13 * std::size_t(tag[a] - 1);
      for (int d = 0; d < 3; ++d) o[d] = x[a][d], o[3 + d] = v[a][d], o[6 + d] = w[a][d];
      for (int d = 0; d < 4; ++d) o[9 + d] = q[a][d];
    }
    MPI_Allreduce(here.data(), all.data(), int(all.size()), MPI_DOUBLE, MPI_SUM, comm_);
    return all;
  }

  /// Collective.  Checks the per-atom beam slots against the beams given to
  /// assign_beams() (topology, rest geometry and frames, constants) and the
  /// mirror slots of beams whose two atoms are on one rank; returns the number
  /// of inconsistent slots over all ranks (0: the storage survived migration).
  long verify(const std::vector<damaging_beam<double>>& beams) const {
    commit_state();
    const int nlocal = lammps_extract_setting(lmp_, "nlocal");
    const int* tag = static_cast<int*>(lammps_extract_atom(lmp_, "id"));
    int** link = static_cast<int**>(lammps_extract_atom(lmp_, "i2_dbm_link"));
    double** slot = static_cast<double**>(lammps_extract_atom(lmp_, "d2_dbm_beam"));
    std::vector<int> local(std::size_t(natoms_) + 1, -1);
    for (int a = 0; a < nlocal; ++a) local[tag[a]] = a;
    long bad = 0, used = 0;
    double ref[beam_slot_width];
    for (int a = 0; a < nlocal; ++a)
      for (int s = 0; s < slots_; ++s) {
        const int* l = link[a] + link_width * s;
        if (l[0] == 0) continue;
        ++used;
        const int b = l[2];
        if (b < 0 || b >= int(beams.size())) { ++bad; continue; }
        const int lo = std::min(tag[a], l[0]) - 1, hi = std::max(tag[a], l[0]) - 1;
        pack_beam(beams[b], ref);
        const double* own = slot[a] + beam_slot_width * s;
        if (beams[b].bond.i != lo || beams[b].bond.j != hi ||
            std::memcmp(own, ref, beam_constant_width * sizeof(double)) != 0) { ++bad; continue; }
        const int p = local[l[0]];
        if (p >= 0) {
          const int* m = link[p] + link_width * l[1];
          if (l[1] < 0 || l[1] >= slots_ || m[0] != tag[a] || m[2] != b) ++bad;
        }
      }
    long out[2] = {bad, used}, all[2] = {0, 0};
    MPI_Allreduce(out, all, 2, MPI_LONG, MPI_SUM, comm_);
    if (all[1] != 2L * long(beams.size())) all[0] += std::abs(all[1] - 2L * long(beams.size()));
    return all[0];
  }

  /// Collective.  Elements now owned by another rank than the one that created
  /// them (atoms that migrated, with their quaternion and beams).
  long migrated_count() const {
    const int nlocal = lammps_extract_setting(lmp_, "nlocal");
    const int* tag = static_cast<int*>(lammps_extract_atom(lmp_, "id"));
    long here = 0, all = 0;
    for (int a = 0; a < nlocal; ++a) here += first_rank_[tag[a] - 1] != rank_;
    MPI_Allreduce(&here, &all, 1, MPI_LONG, MPI_SUM, comm_);
    return all;
  }

  /// Beam evaluations done on this rank in time steps so far (not counting the
  /// set-up of each run): a beam with both atoms local counts once, one split
  /// between two ranks once on each.
  long evaluations() const { return evaluations_; }
  /// Callbacks on this rank that rebuilt the batch of beams from the slots
  /// (the others reused the last step's: the atoms had not changed).
  long batch_rebuilds() const { return batch_rebuilds_; }
  /// Wall time spent in the callback on this rank (quaternions, beams, sums).
  double callback_seconds() const { return callback_seconds_; }
  /// The same in processor time (what this rank computed, not the time it
  /// was waiting for a core on a shared machine).
  double callback_cpu_seconds() const { return callback_cpu_seconds_; }
  int beam_count() const { return beam_count_; }
  int element_count() const { return natoms_; }

private:
  template <class F>
  void for_each_owned_beam(F&& f) const {
    const int nlocal = lammps_extract_setting(lmp_, "nlocal");
    const int* tag = static_cast<int*>(lammps_extract_atom(lmp_, "id"));
    int** link = static_cast<int**>(lammps_extract_atom(lmp_, "i2_dbm_link"));
    double** slot = static_cast<double**>(lammps_extract_atom(lmp_, "d2_dbm_beam"));
    for (int a = 0; a < nlocal; ++a)
      for (int s = 0; s < slots_; ++s) {
        const int* l = link[a] + link_width * s;
        if (l[0] > tag[a]) f(l[2], slot[a] + beam_slot_width * s);
      }
  }

  [[noreturn]] void abort_run(const std::string& message) const {
    // Inside LAMMPS's time step: an exception cannot cross the C callback
    // safely, so say what happened and stop every rank.
    std::fprintf(stderr, "dbm::lammps (rank %d): %s\n", rank_, message.c_str());
    std::fflush(stderr);
    MPI_Abort(comm_, 1);
    std::abort();
  }

  static void callback(void* self, int64_t step, int nlocal, int* /*ids*/, double** /*x*/,
                       double** fexternal) {
    auto* c = static_cast<beam_coupling*>(self);
    const double t0 = MPI_Wtime();
    const std::clock_t c0 = std::clock();
    c->evaluate(long(step), nlocal, fexternal);
    c->callback_seconds_ += MPI_Wtime() - t0;
    c->callback_cpu_seconds_ += double(std::clock() - c0) / CLOCKS_PER_SEC;
  }

  void evaluate(long step, int nlocal, double** fext) {
    const int nall = nlocal + lammps_extract_setting(lmp_, "nghost");
    const int* tag = static_cast<int*>(lammps_extract_atom(lmp_, "id"));
    double** x = static_cast<double**>(lammps_extract_atom(lmp_, "x"));
    double** omega = static_cast<double**>(lammps_extract_atom(lmp_, "omega"));
    double** torque = static_cast<double**>(lammps_extract_atom(lmp_, "torque"));
    double** q = static_cast<double**>(lammps_extract_atom(lmp_, "d2_dbm_q"));
    int** link = static_cast<int**>(lammps_extract_atom(lmp_, "i2_dbm_link"));
    double** slot = static_cast<double**>(lammps_extract_atom(lmp_, "d2_dbm_beam"));

    // The callback also runs at each run's set-up with the last step's number:
    // the state is then already that step's, only the forces are needed again.
    const bool new_step = step > last_step_;
    // Element states in the kernel's layout, for update_beams below:
    // positions x, y, z; quaternions x, y, z, w (the slots store w first).
    positions_.resize(3 * std::size_t(nall));
    orientations_.resize(4 * std::size_t(nall));
    auto to_kernel_layout = [&](int a) {
      for (int d = 0; d < 3; ++d) positions_[3 * std::size_t(a) + d] = x[a][d];
      for (int d = 0; d < 3; ++d) orientations_[4 * std::size_t(a) + d] = q[a][d + 1];
      orientations_[4 * std::size_t(a) + 3] = q[a][0];
    };
    if (new_step) {
      last_step_ = step;
      for (int a = 0; a < nall; ++a) {
        const Eigen::Quaterniond dq =
            dbm::rotation_increment(Eigen::Vector3d(omega[a][0], omega[a][1], omega[a][2]), dt_);
        Eigen::Quaterniond qa = dq * Eigen::Quaterniond(q[a][0], q[a][1], q[a][2], q[a][3]);
        qa.normalize();
        q[a][0] = qa.w(), q[a][1] = qa.x(), q[a][2] = qa.y(), q[a][3] = qa.z();
        to_kernel_layout(a);
      }
    } else {
      for (int a = 0; a < nall; ++a) to_kernel_layout(a);
    }

    // Atoms that left this rank must not leave their old values behind.
    std::fill(tracked_local_.begin(), tracked_local_.end(), 0.0);

    // The batch of beams (which atoms, which slots, their constants and
    // state) changes only when the atoms do: kept from the last step while
    // every local and ghost atom has the tag it had then (no migration,
    // sorting or ghost rebuild since) and that step's state was committed;
    // rebuilt from the slots otherwise.  Either way the same beams, constants
    // and state, in the same order: the same bits.
    const bool same_atoms = batch_valid_ && nlocal == batch_nlocal_ && std::size_t(nall) == batch_tags_.size() &&
                            std::equal(tag, tag + nall, batch_tags_.begin());
    if (!same_atoms && pending_) {
      std::ostringstream os;
      os << "step " << step << ": LAMMPS moved atoms after step " << pending_step_
         << ", whose beam state was not written to the slots yet: write_state_every(" << write_every_
         << ") needs LAMMPS to re-neighbour only at steps that are multiples of " << write_every_
         << " (neigh_modify every " << write_every_ << " delay 0), and a command that moves atoms "
         << "(a run's set-up, balance) issued through beam_coupling::command()";
      abort_run(os.str());
    }
    // A set-up call (a run without pre, through lammps::command): the next step
    // starts from the slots, so the last step's state goes there first.
    if (!new_step) commit_state();
    if (!same_atoms) {
      // Tag -> index, local atoms first (no lammps_map_atom in this LAMMPS).
      index_.assign(std::size_t(natoms_) + 1, -1);
      for (int a = 0; a < nall; ++a)
        if (index_[tag[a]] < 0) index_[tag[a]] = a;

      // Per local atom and slot, where its load comes from (slot_load_):
      // empty until the loop below says.
      slot_load_.assign(std::size_t(nlocal) * slots_, empty_slot);
      batch_.clear();
      queued_.clear();
      for (int a = 0; a < nlocal; ++a) {
        for (int s = 0; s < slots_; ++s) {
          const int* l = link[a] + link_width * s;
          const int partner_tag = l[0];
          if (partner_tag == 0) continue;
          const int p = index_[partner_tag];
          // A broken beam acts only through closure, i.e. when its atoms are
          // closer than L0 (< the ghost cutoff): a partner beyond the ghosts is a
          // fragment that flew away, with no load (its slot keeps zeros).
          if (p < 0 && slot_state(slot[a] + beam_slot_width * s).broken != 0.0) {
            slot_load_[std::size_t(a) * slots_ + s] = zero_load;
            continue;
          }
          if (p < 0) {
            std::ostringstream os;
            os << "step " << step << ": beam " << l[2] << " (tags " << tag[a] << "-" << partner_tag
               << "): atom " << partner_tag << " is neither local nor a ghost here; comm_modify "
               << "cutoff must exceed the longest beam (rest length " << max_length_ << ") plus the skin";
            abort_run(os.str());
          }
          const bool a_first = tag[a] < partner_tag;
          const bool partner_local = p < nlocal;
          // Both ends here: the lower tag evaluates once for the two.
          if (partner_local && !a_first) continue;
          // Queued for the batched kernel below: the slot's constants and state.
          const double* own = slot[a] + beam_slot_width * s;
          const int e1 = a_first ? a : p, e2 = a_first ? p : a;
          const int k = int(batch_.size());
          batch_.push_back(e1, e2, slot_constants(own), slot_state(own));
          queued_.push_back(queued_beam{a, s, partner_local ? p : -1, partner_local ? l[1] : -1, a_first});
          // Element 1 takes (F, M1), element 2 (-F, M2).
          slot_load_[std::size_t(a) * slots_ + s] = 2 * k + (a_first ? 0 : 1);
          if (partner_local) slot_load_[std::size_t(p) * slots_ + l[1]] = 2 * k + 1;
        }
      }
      // Per local atom, its loaded slots in slot order (load_from_ between
      // load_begin_[a] and load_begin_[a + 1]); a flown-away broken beam's
      // zero load reads row batch_.size() of the loads, kept at zero.
      load_begin_.assign(std::size_t(nlocal) + 1, 0);
      load_from_.clear();
      for (int a = 0; a < nlocal; ++a) {
        for (int s = 0; s < slots_; ++s) {
          const int from = slot_load_[std::size_t(a) * slots_ + s];
          if (from == empty_slot) continue;
          load_from_.push_back(from == zero_load ? 2 * int(batch_.size()) : from);
        }
        load_begin_[std::size_t(a) + 1] = int(load_from_.size());
      }
      batch_tags_.assign(tag, tag + nall);
      batch_nlocal_ = nlocal;
      ++batch_rebuilds_;
    }

    // The queued beams through update_beams (beam_arrays.hpp): the kernel
    // update_beam and the reference integrator run, vectorised over the beams
    // of this rank.
    // One row more than the batch: the zero load of the sums below.
    batch_loads_.resize(batch_.size() + 1);
    batch_loads_.for_each_array([](std::vector<double>& v) { v.back() = 0.0; });
    update_beams<Model>(batch_, 0, batch_.size(), positions_.data(), orientations_.data(), batch_loads_);
    // A set-up call's state is not committed to the slots (below): the next
    // step starts again from them.  A step's is, at once or (write_state_every)
    // before LAMMPS may next move atoms; the batch keeps it meanwhile.
    batch_valid_ = new_step;
    if (new_step) {
      evaluations_ += long(queued_.size());
      pending_ = true, pending_step_ = step;
      if ((step + 1) % write_every_ == 0) commit_state();
    }
    // Per atom, its slots in slot order: the same sum on any number of ranks.
    bool finite = true;
    // Each slot's load read from the batch's (no per-slot buffer: it was
    // most of the callback's memory traffic after the state's write-back),
    // without a branch on the end: which end is random from slot to slot.
    // Element 2's force is -1 times element 1's: the same bits as its negation.
    const dbm::beam_load_arrays<double>& o = batch_loads_;
    const double* const mx[2] = {o.m1x.data(), o.m2x.data()};
    const double* const my[2] = {o.m1y.data(), o.m2y.data()};
    const double* const mz[2] = {o.m1z.data(), o.m2z.data()};
    for (int a = 0; a < nlocal; ++a) {
      double F[3] = {0.0, 0.0, 0.0}, M[3] = {0.0, 0.0, 0.0};
      for (int j = load_begin_[std::size_t(a)]; j < load_begin_[std::size_t(a) + 1]; ++j) {
        const int from = load_from_[std::size_t(j)];
        const std::size_t k = std::size_t(from >> 1);
        const int end = from & 1;
        const double sign = end ? -1.0 : 1.0;
        F[0] += sign * o.fx[k], F[1] += sign * o.fy[k], F[2] += sign * o.fz[k];
        M[0] += mx[end][k], M[1] += my[end][k], M[2] += mz[end][k];
      }
      if (!(std::isfinite(F[0]) && std::isfinite(F[1]) && std::isfinite(F[2]) && std::isfinite(M[0]) &&
            std::isfinite(M[1]) && std::isfinite(M[2])))
        finite = false;
      for (int d = 0; d < 3; ++d) {
        fext[a][d] = F[d];  // fix external keeps its old values otherwise
        torque[a][d] += M[d];
      }
      if (!tracked_.empty()) {
        const int k = tracked_slot_[tag[a] - 1];
        if (k >= 0)
          for (int d = 0; d < 3; ++d) tracked_local_[6 * k + d] = F[d], tracked_local_[6 * k + 3 + d] = M[d];
      }
    }
    if (!finite) {
      int a = 0;
      for (; a < nlocal; ++a)
        if (!(std::isfinite(fext[a][0]) && std::isfinite(fext[a][1]) && std::isfinite(fext[a][2]) &&
              std::isfinite(torque[a][0]) && std::isfinite(torque[a][1]) && std::isfinite(torque[a][2])))
          break;
      std::ostringstream os;
      os.precision(17);
      os << "non-finite load at step " << step << " on element " << tag[a] - 1 << " (position "
         << x[a][0] << " " << x[a][1] << " " << x[a][2] << ")";
      abort_run(os.str());
    }
  }

  /// The batch's state of the last step into the slots of its beams (both
  /// slots of a beam with its two atoms here), if not written yet.  The slots
  /// are LAMMPS's memory: const for the readers of the slots, which call it.
  void commit_state() const {
    if (!pending_) return;
    double** slot = static_cast<double**>(lammps_extract_atom(lmp_, "d2_dbm_beam"));
    for (std::size_t k = 0; k < queued_.size(); ++k) {
      const queued_beam& b = queued_[k];
      const beam_state<double> st = batch_.state(k);
      store_slot_state<Model>(st, slot[b.atom] + beam_slot_width * b.slot);
      if (b.partner >= 0) store_slot_state<Model>(st, slot[b.partner] + beam_slot_width * b.partner_slot);
    }
    pending_ = false;
  }

  /// A beam queued for the batched kernel: the atom and slot that evaluate it,
  /// and the partner's (when local: -1 otherwise).
  struct queued_beam {
    int atom, slot, partner, partner_slot;
    bool atom_first;
  };
  // The batch of the last callback (capacity kept from step to step: no
  // allocation once the largest batch was seen), the tags of the atoms it was
  // built for, and whether its state is that of the slots.
  beam_arrays<double> batch_;
  std::vector<int> batch_tags_;
  int batch_nlocal_ = -1;
  bool batch_valid_ = false;
  // The batch's state is newer than the slots' (since the step pending_step_).
  mutable bool pending_ = false;
  long pending_step_ = 0;
  int write_every_ = 1;
  beam_load_arrays<double> batch_loads_;
  std::vector<queued_beam> queued_;
  std::vector<double> positions_, orientations_;

  void* lmp_;
  MPI_Comm comm_;
  int rank_ = 0, slots_ = 0, natoms_ = 0, beam_count_ = 0;
  double dt_ = 0, max_length_ = 0, callback_seconds_ = 0, callback_cpu_seconds_ = 0;
  long last_step_ = 0, evaluations_ = 0, batch_rebuilds_ = 0;
  std::vector<int> index_, tracked_, tracked_slot_;
  // Per local atom and slot (rebuilt with the batch): 2 k for the load on
  // element 1 of batch beam k, 2 k + 1 for element 2, or one of these.
  static constexpr int empty_slot = -2, zero_load = -1;
  std::vector<int> slot_load_;
  // The same without the empty slots, per local atom (built with the batch).
  std::vector<int> load_begin_, load_from_;
  std::vector<double> tracked_local_;
  std::vector<int> first_rank_;  ///< per element, the rank that created it
};

}  // namespace lammps
}  // namespace dbm
