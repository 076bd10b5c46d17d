// dbm — contact between elements that share no beam, for the reference lattice
// integrator (docs/model.md section 8.7).
//
// The paper lets the DEM detect contact between discrete elements that are not
// bonded (frictionless); a bonded pair's contact is its beam's closure
// (closure.hpp), so bonded pairs are left out here.
//
// Detection: a uniform cell grid (cell size >= 2 max radius + skin) builds a
// Verlet list of the pairs i < j whose centres are closer than r_i + r_j + skin,
// sorted by (i, j).  It is rebuilt when an element has moved more than half the
// skin since the last build (LAMMPS's and LIGGGHTS's rule): until then no pair
// outside the list can have come closer than r_i + r_j.
//
// Law: a frictionless linear normal spring on overlap
// delta = r_i + r_j - |x_j - x_i| > 0: a force k_n delta along the line of
// centres, pushing apart, stored energy k_n delta^2 / 2.  Stiffness:
//     k_n = E_mu pi r_c^2 / (r_i + r_j),   r_c = r_mu (r_i + r_j) / 2,
// eq 14's K_closure = D E0 A / L0 at D = 1 on the section A = pi r_c^2 a beam
// between these two elements would get (the specimen builder's beam radius)
// and the length L0 = r_i + r_j of a pair that just touches.  Why not eq 14's
// own Voronoi face: an unbonded pair shares no face (its cells are not
// neighbours, or the face was dropped), so a face area would have to be
// invented; the beam section follows from the two radii alone and gives the
// stiffness a broken bond's contact would have on its own section.
//
// Friction (set_friction; the integrator's with effect::friction and mu > 0):
// the closed faces' Coulomb law (friction.hpp) at the contact point, an
// elastic-slip spring with a cap:
//   - the tangential displacement u of the contact point: its relative
//     velocity's tangential part, (v_j + w_j x a_j) - (v_i + w_i x a_i) minus
//     its normal component, a_i = (r_i - delta / 2) n, a_j = -(r_j - delta / 2) n,
//     integrated over the step (u is carried in the list: rotated onto the
//     new tangent plane at its length, so that rotation stores nothing);
//   - F_t = -k_t u on j (+k_t u on i), k_t = k_n / (2 (1 + nu)) (the faces'
//     G0 / E0), and the torques a x F_t on each element;
//   - the cap |F_t| <= mu k_n delta by a return mapping: above it u is shortened
//     to the cap, and the slide dissipates mu k_n delta |du|;
//   - a pair out of overlap has u = 0 (a contact starts unstretched).
// Energy stored: k_t |u|^2 / 2 per pair; dissipated: booked apart (friction).
// u is the only state of a pair that is not derived: it survives rebuilds
// (pairs merged by (i, j)) and checkpoints (slips / set_slips).
//
// Determinism: per-pair forces in the list's order, then per element the sum
// over its pair ends in increasing pair order (only the pairs in overlap
// count, so the result does not depend on when the list was rebuilt): the
// same bits for any number of OpenMP threads and after a restart.  No
// allocation between rebuilds.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace dbm {
namespace lattice {

/// How the integrator's contacts are set up (integrator::enable_contacts).
struct contact_options {
  /// Verlet skin, a fraction of the mean element radius.
  double skin = 0.3;
  /// r_mu of the contact section r_c = r_mu (r_i + r_j) / 2; <= 0: the mean
  /// over the lattice's beams of radius / ((R_i + R_j) / 2), i.e. the r_mu
  /// the specimen builder gave them.
  double r_mu = 0;
  /// The most neighbours an element touches, bonded or not (12, the kissing
  /// number of equal spheres): the stable time step's bound counts this many
  /// less the element's beams as contacts, each at the stiffest partner
  /// (largest radius) and the lightest mass of the lattice.
  int neighbours = 12;
};

/// What the contacts do now: the pairs in overlap and the largest overlap
/// over the mean element radius.
struct contact_stats {
  int count = 0;
  double largest_overlap = 0;
};

/// k_n / (r_i + r_j) for modulus E0 and radius factor r_mu:
/// E0 pi r_mu^2 / 4 (k_n = E0 pi (r_mu (r_i + r_j) / 2)^2 / (r_i + r_j)).
inline double contact_stiffness_factor(double E0, double r_mu) {
  return E0 * 3.141592653589793238462643383279502884 * r_mu * r_mu / 4;
}

/// The Verlet list and the per-pair forces (T: the elements' scalar).
template <class T>
class contact_list {
public:
  using vec = Eigen::Matrix<T, 3, 1>;

  contact_list() = default;
  /// radius: per element; bonds: the beams' pairs (i, j) in any order, never
  /// listed; skin in length units; stiffness_factor: k_n / (r_i + r_j).
  contact_list(std::vector<T> radius, const std::vector<std::pair<int, int>>& bonds, T skin, T stiffness_factor)
      : radius_(std::move(radius)), skin_(skin), k_factor_(stiffness_factor) {
    const int n = element_count();
    bond_offset_.assign(std::size_t(n) + 1, 0);
    for (const auto& b : bonds) ++bond_offset_[std::size_t(std::min(b.first, b.second)) + 1];
    for (int i = 0; i < n; ++i) bond_offset_[std::size_t(i) + 1] += bond_offset_[std::size_t(i)];
    bond_j_.assign(bonds.size(), 0);
    std::vector<int> fill(bond_offset_.begin(), bond_offset_.end() - 1);
    for (const auto& b : bonds)
      bond_j_[std::size_t(fill[std::size_t(std::min(b.first, b.second))]++)] = std::max(b.first, b.second);
    for (int i = 0; i < n; ++i)
      std::sort(bond_j_.begin() + bond_offset_[std::size_t(i)], bond_j_.begin() + bond_offset_[std::size_t(i) + 1]);
    r_max_ = T(0);
    double sum = 0;
    for (T r : radius_) r_max_ = std::max(r_max_, r), sum += double(r);
    r_mean_ = n > 0 ? sum / n : 0.0;
    reference_.resize(std::size_t(n));
    cell_of_.resize(std::size_t(n));
    cell_elements_.resize(std::size_t(n));
    end_offset_.resize(std::size_t(n) + 1);
  }

  int element_count() const { return int(radius_.size()); }
  bool bonded(int i, int j) const {
    if (i > j) std::swap(i, j);
    const auto b = bond_j_.begin() + bond_offset_[std::size_t(i)], e = bond_j_.begin() + bond_offset_[std::size_t(i) + 1];
    return std::binary_search(b, e, j);
  }
  /// The candidate pairs (i < j), sorted.
  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  long rebuilds() const { return rebuilds_; }
  double mean_radius() const { return r_mean_; }
  T skin() const { return skin_; }
  T stiffness(int i, int j) const { return k_factor_ * (radius_[std::size_t(i)] + radius_[std::size_t(j)]); }

  /// Coulomb friction at the contacts: coefficient mu (0: none) and k_t / k_n.
  void set_friction(T mu, T tangential_over_normal) {
    mu_ = mu;
    kt_over_kn_ = tangential_over_normal;
    slip_.assign(pairs_.size(), vec::Zero());
    step_dissipation_.assign(pairs_.size(), 0.0);
    torque_i_.assign(pairs_.size(), vec::Zero());
    torque_j_.assign(pairs_.size(), vec::Zero());
  }
  bool friction() const { return mu_ > T(0); }
  T tangential_stiffness(int i, int j) const { return kt_over_kn_ * stiffness(i, j); }
  /// The energy the slides have dissipated since the list was made (J).
  double dissipated_friction() const { return dissipated_; }
  /// The pairs with a stretched tangential spring, (i, j, u): a checkpoint's part.
  std::vector<std::pair<std::pair<int, int>, vec>> slips() const {
    std::vector<std::pair<std::pair<int, int>, vec>> out;
    if (friction())
      for (std::size_t k = 0; k < pairs_.size(); ++k)
        if (slip_[k] != vec::Zero()) out.emplace_back(pairs_[k], slip_[k]);
    return out;
  }
  /// Restores slips() and the dissipated energy after a rebuild at the same
  /// positions; false if a pair is not in the list.
  bool set_slips(const std::vector<std::pair<std::pair<int, int>, vec>>& s, double dissipated) {
    dissipated_ = dissipated;
    if (!friction()) return s.empty();
    std::fill(slip_.begin(), slip_.end(), vec::Zero());
    for (const auto& e : s) {
      const auto it = std::lower_bound(pairs_.begin(), pairs_.end(), e.first);
      if (it == pairs_.end() || *it != e.first) return false;
      slip_[std::size_t(it - pairs_.begin())] = e.second;
    }
    return true;
  }

  /// Rebuilds the list if an element moved more than half the skin since the
  /// last build (or there was none); true if it did.
  bool update(const std::vector<vec>& x, [[maybe_unused]] int parallel_threshold) {
    if (!built_) {
      rebuild(x);
      return true;
    }
    const int n = element_count();
    const T limit = T(0.25) * skin_ * skin_;
    bool moved = false;
#pragma omp parallel for schedule(static) reduction(|| : moved) if (n >= parallel_threshold)
    for (int i = 0; i < n; ++i) moved = moved || (x[std::size_t(i)] - reference_[std::size_t(i)]).squaredNorm() > limit;
    if (moved) rebuild(x);
    return moved;
  }

  /// Builds the list from the positions x (cell grid, then sorted by (i, j)).
  void rebuild(const std::vector<vec>& x) {
    const int n = element_count();
    ++rebuilds_;
    built_ = true;
    std::copy(x.begin(), x.end(), reference_.begin());
    if (friction()) old_pairs_.swap(pairs_);
    pairs_.clear();
    if (n == 0) return;
    vec lo = x[0], hi = x[0];
    for (const auto& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    // Fragments flying apart could make the grid huge: cells grow until there
    // are at most about 8 per element.
    double cell = double(T(2) * r_max_ + skin_);
    if (!(cell > 0) || !lo.allFinite() || !hi.allFinite()) return;  // the beams' gather reports non-finite
    const double most = 8.0 * n + 64;
    for (;;) {
      double cells = 1;
      for (int d = 0; d < 3; ++d) cells *= std::floor(double(hi[d] - lo[d]) / cell) + 1;
      if (cells <= most) break;
      cell *= std::cbrt(cells / most) * 1.001;
    }
    std::int64_t dim[3];
    for (int d = 0; d < 3; ++d) dim[d] = std::int64_t(double(hi[d] - lo[d]) / cell) + 1;
    const std::size_t ncells = std::size_t(dim[0] * dim[1] * dim[2]);
    cell_start_.assign(ncells + 1, 0);
    auto coord = [&](const vec& p, int d) {
      return std::min<std::int64_t>(dim[d] - 1, std::int64_t(double(p[d] - lo[d]) / cell));
    };
    for (int i = 0; i < n; ++i) {
      const auto& p = x[std::size_t(i)];
      const std::size_t c = std::size_t(coord(p, 0) + dim[0] * (coord(p, 1) + dim[1] * coord(p, 2)));
      cell_of_[std::size_t(i)] = c;
      ++cell_start_[c + 1];
    }
    for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
    {
      cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
      for (int i = 0; i < n; ++i) cell_elements_[std::size_t(cell_fill_[cell_of_[std::size_t(i)]]++)] = i;
    }
    for (int i = 0; i < n; ++i) {
      const auto& p = x[std::size_t(i)];
      const std::int64_t c[3] = {coord(p, 0), coord(p, 1), coord(p, 2)};
      for (std::int64_t dz = -1; dz <= 1; ++dz)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dx = -1; dx <= 1; ++dx) {
            const std::int64_t cx = c[0] + dx, cy = c[1] + dy, cz = c[2] + dz;
            if (cx < 0 || cy < 0 || cz < 0 || cx >= dim[0] || cy >= dim[1] || cz >= dim[2]) continue;
            const std::size_t k = std::size_t(cx + dim[0] * (cy + dim[1] * cz));
            for (int s = cell_start_[k]; s < cell_start_[k + 1]; ++s) {
              const int j = cell_elements_[std::size_t(s)];
              if (j <= i) continue;
              const T reach = radius_[std::size_t(i)] + radius_[std::size_t(j)] + skin_;
              if ((x[std::size_t(j)] - p).squaredNorm() < reach * reach && !bonded(i, j)) pairs_.emplace_back(i, j);
            }
          }
    }
    std::sort(pairs_.begin(), pairs_.end());
    if (friction()) carry_slips();
    // Per element, its pair ends in increasing pair order: the gather's fixed order.
    std::fill(end_offset_.begin(), end_offset_.end(), 0);
    for (const auto& pr : pairs_) ++end_offset_[std::size_t(pr.first) + 1], ++end_offset_[std::size_t(pr.second) + 1];
    for (int i = 0; i < n; ++i) end_offset_[std::size_t(i) + 1] += end_offset_[std::size_t(i)];
    ends_.resize(2 * pairs_.size());
    cell_fill_.assign(end_offset_.begin(), end_offset_.end() - 1);
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      ends_[std::size_t(cell_fill_[std::size_t(pairs_[k].first)]++)] = int(2 * k);
      ends_[std::size_t(cell_fill_[std::size_t(pairs_[k].second)]++)] = int(2 * k + 1);
    }
    force_.resize(pairs_.size());
    active_.resize(pairs_.size());
    if (friction()) {
      torque_i_.resize(pairs_.size());
      torque_j_.resize(pairs_.size());
      step_dissipation_.resize(pairs_.size());
    }
  }

  /// Every listed pair's force on its element j (element i gets minus it).
  /// With friction also its torques, from v, w the elements' velocities and
  /// angular velocities over the step just taken (the half-step ones of
  /// velocity Verlet) and dt its length (0: no sliding, as at set-up); the
  /// slides' dissipation is summed in pair order.  Without friction v, w and dt
  /// are not read.
  void compute(const std::vector<vec>& x, const std::vector<vec>& v, const std::vector<vec>& w, T dt,
               [[maybe_unused]] int parallel_threshold) {
    const int np = int(pairs_.size());
    const bool fr = friction();
#pragma omp parallel for schedule(static) if (np >= parallel_threshold)
    for (int k = 0; k < np; ++k) {
      const std::size_t kk = std::size_t(k);
      const int i = pairs_[kk].first, j = pairs_[kk].second;
      const vec d = x[std::size_t(j)] - x[std::size_t(i)];
      const T ri = radius_[std::size_t(i)], rj = radius_[std::size_t(j)], sum = ri + rj;
      const T dist2 = d.squaredNorm();
      const bool on = dist2 < sum * sum;
      active_[kk] = on;
      if (!fr) {
        if (on) {
          const T dist = std::sqrt(dist2);
          force_[kk] = (k_factor_ * sum * (sum - dist) / dist) * d;
        }
        continue;
      }
      step_dissipation_[kk] = 0;
      if (!on) {
        slip_[kk] = vec::Zero();
        continue;
      }
      const T dist = std::sqrt(dist2), delta = sum - dist, kn = k_factor_ * sum;
      const vec n = d / dist;
      const vec ai = (ri - T(0.5) * delta) * n, aj = -(rj - T(0.5) * delta) * n;
      const vec vr = (v[std::size_t(j)] + w[std::size_t(j)].cross(aj)) - (v[std::size_t(i)] + w[std::size_t(i)].cross(ai));
      // The spring kept from the last step, turned onto this step's tangent plane.
      vec u = slip_[kk];
      const T len = u.norm();
      u -= u.dot(n) * n;
      const T turned = u.norm();
      if (turned > T(0)) u *= len / turned;
      u += dt * (vr - vr.dot(n) * n);
      const T kt = kt_over_kn_ * kn, cap = mu_ * kn * delta, trial = kt * u.norm();
      if (trial > cap) {
        const vec shorter = (cap / trial) * u;
        step_dissipation_[kk] = double(cap) * double((u - shorter).norm());
        u = shorter;
      }
      slip_[kk] = u;
      const vec Ft = -kt * u;  // on j
      force_[kk] = (kn * delta) * n + Ft;
      torque_j_[kk] = aj.cross(Ft);
      torque_i_[kk] = ai.cross(-Ft);
    }
    if (!fr) return;
    double total = 0;
    for (int k = 0; k < np; ++k) total += step_dissipation_[std::size_t(k)];
    dissipated_ += total;
  }

  /// Adds to f[i] the sum of element i's pair forces in overlap, in its fixed
  /// order, and with friction to m[i] their torques.  Returns false if one of
  /// the sums is not finite.
  bool add_forces(std::vector<vec>& f, std::vector<vec>& m, [[maybe_unused]] int parallel_threshold) const {
    const int n = element_count();
    const bool fr = friction();
    bool finite = true;
#pragma omp parallel for schedule(static) reduction(&& : finite) if (n >= parallel_threshold)
    for (int i = 0; i < n; ++i) {
      vec F = vec::Zero(), M = vec::Zero();
      bool any = false;
      for (int s = end_offset_[std::size_t(i)]; s < end_offset_[std::size_t(i) + 1]; ++s) {
        const int e = ends_[std::size_t(s)], k = e >> 1;
        if (!active_[std::size_t(k)]) continue;
        any = true;
        if (e & 1) F += force_[std::size_t(k)];
        else F -= force_[std::size_t(k)];
        if (fr) M += (e & 1) ? torque_j_[std::size_t(k)] : torque_i_[std::size_t(k)];
      }
      if (any) {
        f[std::size_t(i)] += F;
        finite = finite && F.allFinite();
        if (fr) {
          m[std::size_t(i)] += M;
          finite = finite && M.allFinite();
        }
      }
    }
    return finite;
  }

  /// The overlap of pair k at the positions x (<= 0: no contact).
  T overlap(const std::vector<vec>& x, std::size_t k) const {
    const int i = pairs_[k].first, j = pairs_[k].second;
    return radius_[std::size_t(i)] + radius_[std::size_t(j)] - (x[std::size_t(j)] - x[std::size_t(i)]).norm();
  }
  /// The energy the springs store at x: sum of k_n delta^2 / 2, and with
  /// friction k_t |u|^2 / 2.
  double energy(const std::vector<vec>& x) const {
    double e = 0;
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      const T delta = overlap(x, k);
      if (delta > T(0)) e += 0.5 * double(stiffness(pairs_[k].first, pairs_[k].second)) * double(delta) * double(delta);
      if (friction())
        e += 0.5 * double(tangential_stiffness(pairs_[k].first, pairs_[k].second)) * double(slip_[k].squaredNorm());
    }
    return e;
  }
  contact_stats stats(const std::vector<vec>& x) const {
    contact_stats s;
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      const T delta = overlap(x, k);
      if (delta > T(0)) ++s.count, s.largest_overlap = std::max(s.largest_overlap, double(delta) / r_mean_);
    }
    return s;
  }

private:
  // After a rebuild: each pair of the new list gets its slip from the old one
  // (both sorted by (i, j)); a contact pair is always within reach, so none is lost.
  void carry_slips() {
    std::vector<vec> carried(pairs_.size(), vec::Zero());
    std::size_t o = 0;
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      while (o < old_pairs_.size() && old_pairs_[o] < pairs_[k]) ++o;
      if (o < old_pairs_.size() && old_pairs_[o] == pairs_[k]) carried[k] = slip_[o];
    }
    slip_.swap(carried);
  }

  std::vector<T> radius_;
  T skin_{0}, k_factor_{0}, r_max_{0};
  T mu_{0}, kt_over_kn_{0};
  std::vector<vec> slip_, torque_i_, torque_j_;  ///< friction only: pair k's u, its torques on i and j
  std::vector<double> step_dissipation_;
  std::vector<std::pair<int, int>> old_pairs_;  ///< friction only: the list before the rebuild
  double dissipated_ = 0;
  double r_mean_ = 0;
  std::vector<int> bond_offset_, bond_j_;  ///< per element i, its bonded j > i, sorted
  std::vector<vec> reference_;             ///< positions at the last build
  std::vector<std::size_t> cell_of_;
  std::vector<int> cell_start_, cell_elements_, cell_fill_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<int> end_offset_, ends_;  ///< per element, 2 k + (element is j) of its pairs k
  std::vector<vec> force_;              ///< pair k's force on its j
  std::vector<unsigned char> active_;   ///< pair k in overlap
  long rebuilds_ = 0;
  bool built_ = false;
};

}  // namespace lattice
}  // namespace dbm
