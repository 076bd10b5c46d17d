// The per-beam kernel (beam_kernel.hpp) through every entry point:
//  1. update_beam and update_beams give the same bits (loads, 1 - D, broken,
//     dissipated energies) for every effect combination, broken beams
//     included, along histories to rupture and at large twists and tilts.
//     This suite is built with -ffp-contract=off and the vectorising flags
//     (tests/CMakeLists.txt), so update_beams runs its vector loops, fused
//     and staged.
//  2. One contract suite over {update_beam, update_beams with n = 1 and
//     n = 4097 (both loop shapes), the LAMMPS slot path} x {float, double}: rigid-motion
//     invariance at any rotation, balance of forces and moments, zero work
//     over a closed elastic path, damage never decreasing, the energy
//     identity, no NaN from finite input.
#include <dbm/beam_arrays.hpp>
#include <dbm/beam_update.hpp>

#include "../../coupling/lammps/beam_slots.hpp"
#include "support.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <random>
#include <vector>

namespace {

namespace fx = dbm::effect;
template <class T>
using V = Eigen::Matrix<T, 3, 1>;
template <class T>
using Q = Eigen::Quaternion<T>;

template <class T>
bool same_bits(T a, T b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// Random beams between random element pairs and per-step motions that take
/// them from elastic through softening to rupture (and compression).
template <class T>
struct history {
  std::vector<dbm::damaging_beam<T>> beams;
  std::vector<dbm::element_state<T>> start;        // element 2k, 2k+1 at rest
  std::vector<V<T>> stretch;                       // per-step motion of element 2k+1
  std::vector<Q<T>> turn1, turn2;                  // per-step rotations of both

  /// scale: the per-step motions' size (1: rupture within a few steps; small:
  /// many beams stay far below their elastic limit for many steps).
  explicit history(int n, unsigned seed = 5, double scale = 1) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    const auto params = dbm::make_damage_parameters(T(50), T(8e-5), T(8));
    for (int k = 0; k < n; ++k) {
      const V<T> axis = V<T>(T(u(rng)), T(u(rng)), T(u(rng))).normalized();
      // Some pairs along -x exactly and along the axes: the frame's special cases.
      const V<T> dir = k % 17 == 0 ? V<T>(-1, 0, 0) : (k % 13 == 0 ? V<T>(0, 0, 1) : axis);
      const dbm::element_state<T> a{V<T>(T(u(rng)), T(u(rng)), T(u(rng))) * T(0.03),
                                    Q<T>(Eigen::AngleAxis<T>(T(3 * u(rng)), axis))};
      const dbm::element_state<T> b{a.position + T(3.6e-3) * dir,
                                    Q<T>(Eigen::AngleAxis<T>(T(3 * u(rng)), axis.unitOrthogonal()))};
      beams.push_back(dbm::make_damaging_beam(2 * k, 2 * k + 1, a, b, T(189.5e9), T(0.3),
                                              T(1.08e-3), T(9.5e-6), params));
      beams.back().damage_factor = k % 4 == 0 ? T(0) : (k % 4 == 1 ? T(0.5) : T(1));
      dbm::set_friction_coefficient(beams.back(), k % 3 == 0 ? 0.0 : 0.6);  // read with effect::friction only
      start.push_back(a);
      start.push_back(b);
      const T de = beams.back().modes.delta_e_I;
      const V<T> side = dir.unitOrthogonal();
      stretch.push_back((dir * T(u(rng) + 0.3) + side * T(0.5 * u(rng))) * T(scale * de));
      turn1.push_back(Q<T>(Eigen::AngleAxis<T>(T(scale * 2e-4 * u(rng)), V<T>(T(u(rng)), T(u(rng)), T(u(rng))).normalized())));
      turn2.push_back(Q<T>(Eigen::AngleAxis<T>(T(scale * 2e-4 * u(rng)), dir)) *
                      Q<T>(Eigen::AngleAxis<T>(T(scale * 2e-4 * u(rng)), side)));
    }
  }
  void advance(std::vector<dbm::element_state<T>>& e) const {
    for (std::size_t k = 0; k < beams.size(); ++k) {
      e[2 * k + 1].position += stretch[k];
      e[2 * k].orientation = (turn1[k] * e[2 * k].orientation).normalized();
      e[2 * k + 1].orientation = (turn2[k] * e[2 * k + 1].orientation).normalized();
    }
  }
};

template <class T>
void flatten(const std::vector<dbm::element_state<T>>& e, std::vector<T>& pos, std::vector<T>& quat) {
  pos.resize(3 * e.size()), quat.resize(4 * e.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    for (int c = 0; c < 3; ++c) pos[3 * i + c] = e[i].position[c];
    for (int c = 0; c < 4; ++c) quat[4 * i + c] = e[i].orientation.coeffs()[c];
  }
}

template <class T, class Model, class Loop = dbm::fused_loop>
void compare_bits(const history<T>& h, int* broken_seen, dbm::detail::skip_count* count = nullptr) {
  const int n = int(h.beams.size());
  std::vector<dbm::damaging_beam<T>> ref = h.beams;
  dbm::beam_arrays<T> arr;
  for (const auto& b : h.beams) arr.push_back(b);
  dbm::beam_load_arrays<T> out;
  out.resize(arr.size());
  std::vector<dbm::element_state<T>> e = h.start;
  std::vector<T> pos, quat;
  long mismatches = 0;
  for (int step = 0; step < 24; ++step) {
    h.advance(e);
    flatten(e, pos, quat);
    // update_beams' packed overload, with the skip count.
    dbm::detail::update_beams_over<Model, Loop, true>(arr, 0, arr.size(),
                                                      dbm::element_arrays<T>{pos.data(), quat.data()}, out, count);
    for (int k = 0; k < n; ++k) {
      const auto r = dbm::update_beam<Model>(ref[k], e[2 * k], e[2 * k + 1]);
      const T mine[] = {out.fx[k],  out.fy[k],  out.fz[k],  out.m1x[k], out.m1y[k], out.m1z[k],
                        out.m2x[k], out.m2y[k], out.m2z[k], arr.one_minus_D[k], arr.broken[k],
                        arr.dissipated_I[k], arr.dissipated_II[k], arr.slip_y[k], arr.slip_z[k],
                        arr.dissipated_friction[k]};
      const T theirs[] = {r.loads.force_1.x(),  r.loads.force_1.y(),  r.loads.force_1.z(),
                          r.loads.moment_1.x(), r.loads.moment_1.y(), r.loads.moment_1.z(),
                          r.loads.moment_2.x(), r.loads.moment_2.y(), r.loads.moment_2.z(),
                          ref[k].damage.one_minus_D, ref[k].damage.broken ? T(1) : T(0),
                          ref[k].dissipated_I, ref[k].dissipated_II, ref[k].slip_y, ref[k].slip_z,
                          ref[k].dissipated_friction};
      for (int c = 0; c < 16; ++c) mismatches += !same_bits(mine[c], theirs[c]);
    }
  }
  for (int k = 0; k < n; ++k) *broken_seen += ref[k].damage.broken;
  INFO("model effects " << Model::effects);
  CHECK(mismatches == 0);
}

template <class T>
void compare_all_bits() {
  const history<T> h(2000);
  int broken = 0;
  compare_bits<T, dbm::model<fx::none>>(h, &broken);
  compare_bits<T, dbm::model<fx::damage>>(h, &broken);
  compare_bits<T, dbm::model<fx::damage | fx::mode_II>>(h, &broken);
  compare_bits<T, dbm::model<fx::damage | fx::torsion>>(h, &broken);
  compare_bits<T, dbm::model<fx::damage | fx::closure>>(h, &broken);
  compare_bits<T, dbm::model<>>(h, &broken);
  compare_bits<T, dbm::model<fx::all, dbm::curvilinear::gauss_legendre<5>>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::damage_factor>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::printed_closure>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::printed_closure | fx::smooth_closure>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::printed_closure | fx::smooth_closure | fx::damage_factor>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::printed_closure | fx::host_contact>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::host_contact>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::energy_conjugate>>(h, &broken);
  compare_bits<T, dbm::model<fx::damage | fx::torsion | fx::energy_conjugate>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::friction>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::friction | fx::host_contact | fx::damage_factor>>(h, &broken);
  // The staged loop (one loop per stage over blocks; 7 leaves a partial block).
  compare_bits<T, dbm::model<fx::none>, dbm::staged_loop<128>>(h, &broken);
  compare_bits<T, dbm::model<>, dbm::staged_loop<128>>(h, &broken);
  compare_bits<T, dbm::model<>, dbm::staged_loop<7>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::damage_factor>, dbm::staged_loop<7>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::energy_conjugate>, dbm::staged_loop<7>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::friction>, dbm::staged_loop<7>>(h, &broken);
  compare_bits<T, dbm::model<fx::all | fx::printed_closure | fx::smooth_closure | fx::damage_factor>,
               dbm::staged_loop<128>>(h, &broken);
  // The histories do reach rupture (and then keep going: broken beams compared too).
  CHECK(broken > 2000);
}

/// The run-time skip of the damage stage (staged_loop<B, W>): the same bits as
/// update_beam, on gentle histories where runs of beams stay far below their
/// elastic limit for some steps and then pass it, for every model it applies
/// to (and a model it does not, which must ignore W).
template <class T>
void compare_skipping_bits() {
  const history<T> gentle(2000, 7, 0.1);
  int broken = 0;
  dbm::detail::skip_count all, none, no_closure, off;
  compare_bits<T, dbm::model<>, dbm::staged_loop<128, 4>>(gentle, &broken, &all);
  compare_bits<T, dbm::model<>, dbm::staged_loop<7, 2>>(gentle, &broken, &none);
  compare_bits<T, dbm::model<fx::damage | fx::mode_II | fx::torsion>, dbm::staged_loop<128, 8>>(gentle, &broken,
                                                                                                  &no_closure);
  compare_bits<T, dbm::model<fx::all | fx::friction>, dbm::staged_loop<128, 4>>(gentle, &broken, &off);
  // update_beam, which skips the law one beam at a time, against the loop that never skips.
  compare_bits<T, dbm::model<>>(gentle, &broken);
  compare_bits<T, dbm::model<fx::damage | fx::mode_II | fx::torsion>>(gentle, &broken);
  // Histories to rupture (broken beams are never skipped).
  const history<T> fast(2000);
  int fast_broken = 0;
  dbm::detail::skip_count fast_count;
  compare_bits<T, dbm::model<>, dbm::staged_loop<128, 4>>(fast, &fast_broken, &fast_count);
  CHECK(fast_broken > 100);
  for (const auto* c : {&all, &none, &no_closure}) {
    CAPTURE(c->skipped);
    CAPTURE(c->runs);
    CHECK(c->skipped > 0);          // the skip ran
    CHECK(c->skipped < c->runs);    // and so did the full stage
  }
  CHECK(off.runs == 0);  // friction: never looked at
}

/// one_beam_step (update_beam's, which branches past the law for an undamaged
/// beam far below its elastic limit, past the mixed mode for a damaged or
/// broken one within the same margin, past the law for an undamaged one below
/// its limit by its mixed mode, and inside the law for one at or below its
/// limit) against beam_step (branch-free) on the same beams:
/// every output bit, the intermediate values included, and the state.  Every
/// branch must have been taken and not taken.
struct one_beam_paths {
  long skipped = 0, idle = 0, idle_broken = 0;  // far below (margin); the law idle (margin), of those broken
  long below = 0, evaluated = 0, unloading = 0;  // below by eq 2; the law; of those at or below the limit
};
template <class T, class Model>
void compare_one_beam_step(const history<T>& h, one_beam_paths& paths) {
  const int n = int(h.beams.size());
  std::vector<dbm::beam_constants<T>> c;
  std::vector<dbm::beam_state<T>> a, b;
  for (const auto& beam : h.beams)
    c.push_back(dbm::kernel_constants(beam)), a.push_back(dbm::kernel_state(beam)), b.push_back(a.back());
  std::vector<dbm::element_state<T>> e = h.start;
  long mismatches = 0, unlisted_writes = 0;
  for (int step = 0; step < 24; ++step) {
    h.advance(e);
    for (int k = 0; k < n; ++k) {
      const T* x1 = e[2 * k].position.data();
      const T* q1 = e[2 * k].orientation.coeffs().data();
      const T* x2 = e[2 * k + 1].position.data();
      const T* q2 = e[2 * k + 1].orientation.coeffs().data();
      const auto kin = dbm::detail::kinematics_of(c[k], x1, q1, x2, q2);
      const bool far = dbm::detail::skippable_damage_stage<Model> &&
                       dbm::detail::far_below_elastic_limit<Model>(c[k], b[k], kin, dbm::detail::one_beam_margin<T>());
      const dbm::beam_state<T> before = a[k];
      const dbm::beam_step_result<T> ra = dbm::beam_step<Model>(c[k], a[k], x1, q1, x2, q2);
      // The second branch: damaged or broken, the openings within the margin.
      const bool idle = Model::damage && !far &&
                        dbm::detail::law_idle<Model>(c[k], before, kin, dbm::detail::one_beam_margin<T>());
      // The third: not within the margin, but the law leaves the beam undamaged.
      const bool near = dbm::detail::skippable_damage_stage<Model> && !far && !idle &&
                        dbm::detail::undamaged_below_elastic_limit<Model>(before, kin, ra.mixed);
      const bool law = !far && !idle && !near;
      paths.skipped += far, paths.idle += idle, paths.below += near, paths.evaluated += law;
      paths.idle_broken += idle && before.broken != T(0);
      // Inside the law: one at or below its limit skips the exponential.
      paths.unloading += law && !(ra.mixed.opening > ra.mixed.elastic_limit);
      const dbm::beam_step_result<T> rb = dbm::one_beam_step<Model>(c[k], b[k], x1, q1, x2, q2);
      // Every output of a step, in one order.
      auto outputs = [](const dbm::beam_step_result<T>& r) {
        const auto& o = r.openings;
        const auto& m = r.mixed;
        const auto& u = r.undamaged_energy;
        return std::array<T, 23>{r.force_1[0], r.force_1[1], r.force_1[2], r.moment_1[0], r.moment_1[1],
                                 r.moment_1[2], r.moment_2[0], r.moment_2[1], r.moment_2[2],
                                 o.opening_I, o.delta_sb, o.delta_t, o.opening_II, o.K_II,
                                 m.opening, m.stiffness, m.elastic_limit, m.fracture_energy,
                                 m.fracture_energy_I, m.fracture_energy_II, u.axial, u.bending, u.torsion};
      };
      const std::array<T, 23> got = outputs(rb), want = outputs(ra);
      for (std::size_t i = 0; i < std::size(got); ++i) mismatches += !same_bits(got[i], want[i]);
      std::array<T, 32> sa{}, sb{};
      std::size_t na = 0, nb = 0;
      dbm::for_each_field(a[k], [&](const char*, const T& v) { sa.at(na++) = v; });
      dbm::for_each_field(b[k], [&](const char*, const T& v) { sb.at(nb++) = v; });
      for (std::size_t i = 0; i < na; ++i) mismatches += !same_bits(sa[i], sb[i]);
      // The fields for_each_written_field leaves out keep their bits (a host
      // that copies only the written ones, the LAMMPS coupling, relies on it).
      std::array<bool, 32> written{};
      dbm::for_each_written_field<Model>(a[k], [&](const char*, const T&, std::size_t i) { written.at(i) = true; });
      std::array<T, 32> s0{};
      std::size_t n0 = 0;
      dbm::for_each_field(before, [&](const char*, const T& v) { s0.at(n0++) = v; });
      for (std::size_t i = 0; i < n0; ++i) unlisted_writes += !written[i] && !same_bits(s0[i], sa[i]);
    }
  }
  INFO("model effects " << Model::effects);
  CHECK(mismatches == 0);
  CHECK(unlisted_writes == 0);
}

template <class T>
void compare_one_beam_steps() {
  const history<T> gentle(1000, 7, 0.1), fast(1000);
  one_beam_paths p;
  for (const auto* h : {&gentle, &fast}) {
    compare_one_beam_step<T, dbm::model<>>(*h, p);
    compare_one_beam_step<T, dbm::model<fx::damage>>(*h, p);
    compare_one_beam_step<T, dbm::model<fx::damage | fx::mode_II | fx::torsion>>(*h, p);
    compare_one_beam_step<T, dbm::model<fx::damage | fx::closure>>(*h, p);
    compare_one_beam_step<T, dbm::model<fx::all, dbm::curvilinear::gauss_legendre<5>>>(*h, p);
    compare_one_beam_step<T, dbm::model<fx::all | fx::host_contact>>(*h, p);
    // Models whose law is never skipped: the branch-free stage, the same bits.
    compare_one_beam_step<T, dbm::model<fx::all | fx::friction>>(*h, p);
    compare_one_beam_step<T, dbm::model<fx::all | fx::damage_factor>>(*h, p);
    compare_one_beam_step<T, dbm::model<fx::all | fx::printed_closure>>(*h, p);
  }
  CAPTURE(p.skipped);
  CAPTURE(p.idle);
  CAPTURE(p.idle_broken);
  CAPTURE(p.below);
  CAPTURE(p.evaluated);
  CAPTURE(p.unloading);
  CHECK(p.skipped > 10000);                   // the branch past the law was taken, far below the limit
  CHECK(p.idle - p.idle_broken > 10000);      // damaged within the margin
  CHECK(p.idle_broken > 1000);                // broken
  CHECK(p.below > 1000);                      // nearer the limit, from the mixed mode
  CHECK(p.evaluated - p.unloading > 10000);   // the law, past its limit
  CHECK(p.unloading > 1000);                  // and at or below it
}

}  // namespace

TEST_CASE_TEMPLATE("update_beams and update_beam give the same bits along histories to rupture", T, float,
                   double) {
  compare_all_bits<T>();
}

TEST_CASE_TEMPLATE("the run-time skip of the damage stage changes no bit", T, float, double) {
  compare_skipping_bits<T>();
}

TEST_CASE_TEMPLATE("update_beam's branch past the law (one_beam_step) changes no bit of beam_step", T, float,
                   double) {
  compare_one_beam_steps<T>();
}

// Float beams on double element states (the mixed precision of
// lattice::integrator<double, Model, float>): the packed overload over double
// arrays, element_arrays<double> with run-time strides, and update_beam on the
// chord formed in double and rounded to float once (element 1 at the origin)
// give the same bits, in both loop shapes, along histories to rupture.
template <class Loop>
void compare_float_beams_on_double_states() {
  const history<double> h(64, 9);
  const auto params = dbm::make_damage_parameters(50.0f, 8e-5f, 8.0f);
  auto rounded = [](const dbm::element_state<double>& a, const dbm::element_state<double>& b) {
    return std::pair{dbm::element_state<float>{V<float>::Zero(), a.orientation.cast<float>()},
                     dbm::element_state<float>{(b.position - a.position).cast<float>(), b.orientation.cast<float>()}};
  };
  std::vector<dbm::damaging_beam<float>> ref;
  for (std::size_t k = 0; k < h.beams.size(); ++k) {
    const auto [a, b] = rounded(h.start[2 * k], h.start[2 * k + 1]);
    ref.push_back(dbm::make_damaging_beam(int(2 * k), int(2 * k + 1), a, b, 189.5e9f, 0.3f, 1.08e-3f, 9.5e-6f, params));
  }
  dbm::beam_arrays<float> packed, strided;
  for (const auto& b : ref) packed.push_back(b), strided.push_back(b);
  dbm::beam_load_arrays<float> out_p, out_s;
  out_p.resize(packed.size()), out_s.resize(strided.size());
  std::vector<dbm::element_state<double>> e = h.start;
  std::vector<double> pos, quat;
  long mismatches = 0;
  int damaged = 0;
  for (int step = 0; step < 24; ++step) {
    h.advance(e);
    flatten(e, pos, quat);
    dbm::update_beams<dbm::model<>, Loop>(packed, 0, packed.size(), pos.data(), quat.data(), out_p);
    dbm::update_beams<dbm::model<>, Loop>(strided, 0, strided.size(),
                                          dbm::element_arrays<double>{pos.data(), quat.data()}, out_s);
    for (std::size_t k = 0; k < ref.size(); ++k) {
      const auto [a, b] = rounded(e[2 * k], e[2 * k + 1]);
      const auto r = dbm::update_beam<dbm::model<>>(ref[k], a, b);
      const float want[] = {r.loads.force_1.x(),  r.loads.force_1.y(),  r.loads.force_1.z(),
                            r.loads.moment_1.x(), r.loads.moment_1.y(), r.loads.moment_1.z(),
                            r.loads.moment_2.x(), r.loads.moment_2.y(), r.loads.moment_2.z(),
                            ref[k].damage.one_minus_D};
      for (const auto* o : {&out_p, &out_s}) {
        const auto& arr = o == &out_p ? packed : strided;
        const float got[] = {o->fx[k], o->fy[k], o->fz[k], o->m1x[k], o->m1y[k], o->m1z[k],
                             o->m2x[k], o->m2y[k], o->m2z[k], arr.one_minus_D[k]};
        for (int c = 0; c < 10; ++c) mismatches += !same_bits(got[c], want[c]);
      }
    }
  }
  for (const auto& b : ref) damaged += b.damage.one_minus_D < 1.0f;
  CHECK(mismatches == 0);
  CHECK(damaged > 8);  // the histories reached the damage law
}

TEST_CASE("float beams on double element states: packed, strided and one-beam entry points agree bit for bit") {
  compare_float_beams_on_double_states<dbm::fused_loop>();
  compare_float_beams_on_double_states<dbm::staged_loop<16>>();
}

// The frame's special cases: twists beyond 90 degrees, tilts past the slope cap
// and end axes pointing backwards; beams flagged broken under every model,
// with and without damage (without effect::damage the state is not read: an
// elastic beam, in both entry points).
TEST_CASE_TEMPLATE("update_beams and update_beam give the same bits at large twists, tilts, broken beams", T,
                   float, double) {
  const auto params = dbm::make_damage_parameters(T(50), T(8e-5), T(8));
  const T L0 = T(3.6e-3);
  const dbm::element_state<T> a{V<T>(0, 0, 0), Q<T>::Identity()};
  const dbm::element_state<T> b{V<T>(L0, 0, 0), Q<T>::Identity()};
  const auto rest = dbm::make_damaging_beam(0, 1, a, b, T(189.5e9), T(0.3), T(1.08e-3), T(9.5e-6), params);
  const double pi = 3.14159265358979323846, deg = pi / 180;
  const double twists[] = {-179, -135, -91, -90.001, -89.999, -45, 0, 45, 89.999, 90.001, 91, 135, 179};
  const double tilts[] = {0, 0.3, 1.5, 2.5, 3.1, pi};
  long cases = 0, mismatches = 0;
  auto check_model = [&](auto model_tag, bool broken) {
    using Model = decltype(model_tag);
    for (double tw : twists)
      for (double ti : tilts)
        for (T stretch : {T(0.999), T(1.00001)}) {
          const dbm::element_state<T> a2{a.position, Q<T>(Eigen::AngleAxis<T>(T(ti), V<T>(0, 1, 0)))};
          const dbm::element_state<T> b2{V<T>(L0 * stretch, T(1e-6), 0),
                                         Q<T>(Eigen::AngleAxis<T>(T(tw * deg), V<T>(1, 0, 0)))};
          auto beam = rest;
          // Broken while open: the default closure's onset damage is 1.
          if (broken) beam.damage.broken = true, beam.damage.one_minus_D = 0, beam.onset.D = 1;
          dbm::beam_arrays<T> arr;
          arr.push_back(beam);
          dbm::beam_load_arrays<T> out;
          out.resize(1);
          std::vector<T> pos, quat;
          flatten(std::vector<dbm::element_state<T>>{a2, b2}, pos, quat);
          dbm::update_beams<Model>(arr, 0, 1, pos.data(), quat.data(), out);
          const auto r = dbm::update_beam<Model>(beam, a2, b2);
          const T mine[] = {out.fx[0], out.fy[0], out.fz[0], out.m1x[0], out.m1y[0], out.m1z[0],
                            out.m2x[0], out.m2y[0], out.m2z[0], arr.one_minus_D[0], arr.broken[0]};
          const T theirs[] = {r.loads.force_1.x(),  r.loads.force_1.y(),  r.loads.force_1.z(),
                              r.loads.moment_1.x(), r.loads.moment_1.y(), r.loads.moment_1.z(),
                              r.loads.moment_2.x(), r.loads.moment_2.y(), r.loads.moment_2.z(),
                              beam.damage.one_minus_D, beam.damage.broken ? T(1) : T(0)};
          for (int c = 0; c < 11; ++c) mismatches += !same_bits(mine[c], theirs[c]);
          REQUIRE(r.loads.force_1.allFinite());
          REQUIRE(r.loads.moment_1.allFinite());
          if (broken && Model::damage) {
            // A broken beam: no beam load; with closure a normal push when compressed.
            CHECK(r.loads.moment_1.norm() == 0);
            const bool pushes = Model::closure && stretch < 1;
            CHECK((r.loads.force_1.norm() > 0) == pushes);
          }
          if (broken && !Model::damage) CHECK(r.loads.force_1.norm() > 0);  // the elastic beam
          ++cases;
        }
  };
  for (bool broken : {false, true}) {
    check_model(dbm::model<fx::none>{}, broken);
    check_model(dbm::model<fx::damage>{}, broken);
    check_model(dbm::model<>{}, broken);
    check_model(dbm::model<fx::all | fx::damage_factor>{}, broken);
    check_model(dbm::model<fx::all | fx::energy_conjugate>{}, broken);
    check_model(dbm::model<fx::all | fx::printed_closure | fx::smooth_closure | fx::damage_factor>{}, broken);
  }
  MESSAGE(cases << " cases");
  CHECK(mismatches == 0);
}

// ---- the contract suite over every entry point -----------------------------------

namespace {

template <class T>
struct loads {
  V<T> f1, m1, m2;
};

/// update_beam, one beam at a time.
struct via_update_beam {
  static constexpr const char* name = "update_beam";
  template <class Model, class T>
  static void step(std::vector<dbm::damaging_beam<T>>& beams, const std::vector<dbm::element_state<T>>& e,
                   std::vector<loads<T>>& out) {
    out.resize(beams.size());
    for (std::size_t k = 0; k < beams.size(); ++k) {
      const auto& b = beams[k];
      const auto r = dbm::update_beam<Model>(beams[k], e[b.bond.i], e[b.bond.j]);
      out[k] = {r.loads.force_1, r.loads.moment_1, r.loads.moment_2};
    }
  }
};

/// update_beam on the kernel's own structs, as a host that keeps each beam's
/// kernel_constants and beam_state calls it.
struct via_kernel_structs {
  static constexpr const char* name = "update_beam on kernel structs";
  template <class Model, class T>
  static void step(std::vector<dbm::damaging_beam<T>>& beams, const std::vector<dbm::element_state<T>>& e,
                   std::vector<loads<T>>& out) {
    out.resize(beams.size());
    for (std::size_t k = 0; k < beams.size(); ++k) {
      auto& b = beams[k];
      const dbm::beam_constants<T> c = dbm::kernel_constants(b);
      dbm::beam_state<T> s = dbm::kernel_state(b);
      const auto r = dbm::update_beam<Model>(c, s, e[b.bond.i], e[b.bond.j]);
      dbm::set_kernel_state(b, s);
      out[k] = {r.loads.force_1, r.loads.moment_1, r.loads.moment_2};
    }
  }
};

/// update_beams over arrays of Pad beams (Pad = 1: one call per beam; else
/// the batch repeated up to Pad beams, one call, so that the vector loop and
/// its remainder both run).
template <int Pad, class Loop = dbm::default_loop>
struct via_update_beams {
  static constexpr bool fused = std::is_same_v<Loop, dbm::fused_loop>;
  static constexpr const char* name = Pad == 1    ? (fused ? "update_beams n = 1, fused" : "update_beams n = 1, staged")
                                      : Pad == 17 ? (fused ? "update_beams n = 17, fused" : "update_beams n = 17, staged")
                                                  : (fused ? "update_beams n = 4097, fused" : "update_beams n = 4097, staged");
  template <class Model, class T>
  static void step(std::vector<dbm::damaging_beam<T>>& beams, const std::vector<dbm::element_state<T>>& e,
                   std::vector<loads<T>>& out) {
    std::vector<T> pos, quat;
    flatten(e, pos, quat);
    out.resize(beams.size());
    const std::size_t n = beams.size();
    const std::size_t calls = Pad == 1 ? n : 1, per_call = Pad == 1 ? 1 : std::max<std::size_t>(Pad, n);
    for (std::size_t call = 0; call < calls; ++call) {
      dbm::beam_arrays<T> arr;
      for (std::size_t m = 0; m < per_call; ++m) arr.push_back(beams[(call + m) % n]);
      dbm::beam_load_arrays<T> lo;
      lo.resize(arr.size());
      dbm::update_beams<Model, Loop>(arr, 0, arr.size(), pos.data(), quat.data(), lo);
      for (std::size_t m = 0; m < std::min(per_call, n); ++m) {
        const std::size_t k = (call + m) % n;
        arr.get_state(m, beams[k]);
        out[k] = {V<T>(lo.fx[m], lo.fy[m], lo.fz[m]), V<T>(lo.m1x[m], lo.m1y[m], lo.m1z[m]),
                  V<T>(lo.m2x[m], lo.m2y[m], lo.m2z[m])};
      }
    }
  }
};

/// The LAMMPS coupling's path: the beam packed into its per-atom slot, the
/// kernel evaluated from the slot, the state read back from it.
struct via_slots {
  static constexpr const char* name = "LAMMPS slot";
  template <class Model, class T>
  static void step(std::vector<dbm::damaging_beam<T>>& beams, const std::vector<dbm::element_state<T>>& e,
                   std::vector<loads<T>>& out) {
    out.resize(beams.size());
    T slot[dbm::lammps::beam_slot_width];
    for (std::size_t k = 0; k < beams.size(); ++k) {
      auto& b = beams[k];
      dbm::lammps::pack_beam(b, slot);
      const auto& e1 = e[b.bond.i];
      const auto& e2 = e[b.bond.j];
      const auto r = dbm::lammps::evaluate_slot<Model>(slot, e1.position.data(), e1.orientation.coeffs().data(),
                                                       e2.position.data(), e2.orientation.coeffs().data());
      dbm::set_kernel_state(b, dbm::lammps::slot_state(slot));
      out[k] = {V<T>(r.force_1[0], r.force_1[1], r.force_1[2]), V<T>(r.moment_1[0], r.moment_1[1], r.moment_1[2]),
                V<T>(r.moment_2[0], r.moment_2[1], r.moment_2[2])};
    }
  }
};

template <class T>
double load_scale(const dbm::damaging_beam<T>& b) {
  const auto& p = b.bond.props;
  return double(p.E0 * p.area()) + double(p.E0 * p.second_moment() / (p.L0 * p.L0));
}

}  // namespace

#define DBM_CONTRACT_ENTRIES                                                                          \
  std::pair<float, via_update_beam>, std::pair<double, via_update_beam>,                              \
      std::pair<float, via_kernel_structs>, std::pair<double, via_kernel_structs>,                    \
      std::pair<float, via_update_beams<1>>, std::pair<double, via_update_beams<1>>,                  \
      std::pair<float, via_update_beams<4097>>, std::pair<double, via_update_beams<4097>>,            \
      std::pair<float, via_update_beams<4097, dbm::fused_loop>>,                                      \
      std::pair<double, via_update_beams<4097, dbm::staged_loop<128>>>,                               \
      std::pair<float, via_slots>, std::pair<double, via_slots>

TEST_CASE_TEMPLATE("contract: rigid motions at any rotation move the loads with the pair", P,
                   DBM_CONTRACT_ENTRIES) {
  using T = typename P::first_type;
  using E = typename P::second_type;
  using Model = dbm::model<>;
  INFO(std::string(E::name));
  // Beams near the origin (the rounding of a rotated position is then small
  // against the elongations), deformed, some damaged.
  history<T> h(64, 11);
  for (std::size_t k = 0; k < h.beams.size(); ++k) {
    const V<T> shift = h.start[2 * k].position;
    h.start[2 * k].position -= shift, h.start[2 * k + 1].position -= shift;
  }
  const std::vector<dbm::damaging_beam<T>> beams = h.beams;
  std::vector<dbm::element_state<T>> e = h.start;
  for (int s = 0; s < 3; ++s) h.advance(e);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const double eps = std::numeric_limits<T>::epsilon();
  double worst = 0;
  for (double angle : {0.3, 1.7, 3.1, 3.14159}) {
    const V<T> axis = V<T>(T(u(rng)), T(u(rng)), T(u(rng))).normalized();
    const Q<T> R(Eigen::AngleAxis<T>(T(angle), axis));
    const V<T> shift(T(1e-3), T(-2e-3), T(5e-4));
    std::vector<dbm::element_state<T>> moved = e;
    for (auto& s : moved) s.position = R * s.position + shift, s.orientation = (R * s.orientation).normalized();
    auto b1 = beams, b2 = beams;
    std::vector<loads<T>> l1, l2;
    E::template step<Model>(b1, e, l1);
    E::template step<Model>(b2, moved, l2);
    for (std::size_t k = 0; k < beams.size(); ++k) {
      const double unit = eps * load_scale(beams[k]) * 1e3;  // per 1e-3 of strain rounding
      worst = std::max(worst, double((R * l1[k].f1 - l2[k].f1).norm()) / unit);
      worst = std::max(worst, double((R * l1[k].m1 - l2[k].m1).norm()) / (unit * double(beams[k].bond.props.L0)));
      // 1 - D in rounding units of the opening: eps L0 / delta_e_I (the rounding
      // of a rotated position, eps L0, against the law's opening scale).
      const double D_unit = eps * double(beams[k].bond.props.L0 / beams[k].modes.delta_e_I);
      CHECK(std::fabs(double(b1[k].damage.one_minus_D - b2[k].damage.one_minus_D)) <= 16 * D_unit);
    }
  }
  MESSAGE(std::string(E::name) << ": worst rotated-load difference " << worst << " units");
  CHECK(worst <= 100);
}

TEST_CASE_TEMPLATE("contract: forces and moments balance, damage never decreases, no NaN", P,
                   DBM_CONTRACT_ENTRIES) {
  using T = typename P::first_type;
  using E = typename P::second_type;
  using Model = dbm::model<fx::all | fx::damage_factor>;
  INFO(std::string(E::name));
  const history<T> h(200, 7);
  std::vector<dbm::damaging_beam<T>> beams = h.beams;
  std::vector<dbm::element_state<T>> e = h.start;
  std::vector<loads<T>> l;
  const double eps = std::numeric_limits<T>::epsilon();
  long imbalanced = 0, decreased = 0, non_finite = 0;
  for (int step = 0; step < 30; ++step) {
    h.advance(e);
    const auto before = beams;
    E::template step<Model>(beams, e, l);
    for (std::size_t k = 0; k < beams.size(); ++k) {
      const auto& b = beams[k];
      const V<T> x12 = e[b.bond.j].position - e[b.bond.i].position;
      // Moments about element 1: M1 + M2 + x12 x F2 = 0, F2 = -F1.
      const V<T> residual = l[k].m1 + l[k].m2 - x12.cross(l[k].f1);
      const double scale = double(l[k].m1.norm() + l[k].m2.norm() + x12.norm() * l[k].f1.norm());
      imbalanced += double(residual.norm()) > 64 * eps * scale;
      decreased += b.damage.one_minus_D > before[k].damage.one_minus_D ||
                   (before[k].damage.broken && !b.damage.broken) ||
                   b.dissipated_I < before[k].dissipated_I || b.dissipated_II < before[k].dissipated_II;
      non_finite += !(l[k].f1.allFinite() && l[k].m1.allFinite() && l[k].m2.allFinite() &&
                      std::isfinite(double(b.damage.one_minus_D)) && std::isfinite(double(b.dissipated_I)) &&
                      std::isfinite(double(b.dissipated_II)));
    }
  }
  CHECK(imbalanced == 0);
  CHECK(decreased == 0);
  CHECK(non_finite == 0);
}

TEST_CASE_TEMPLATE("contract: finite extreme input gives finite loads and states", P, DBM_CONTRACT_ENTRIES) {
  using T = typename P::first_type;
  using E = typename P::second_type;
  INFO(std::string(E::name));
  // Any rotation of either element, chords from 1e-3 to 1e3 rest lengths, beams
  // damaged, broken or fresh.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  const T L0 = T(3.6e-3);
  const dbm::element_state<T> a{V<T>(0, 0, 0), Q<T>::Identity()}, b{V<T>(L0, 0, 0), Q<T>::Identity()};
  const auto rest = dbm::make_damaging_beam(0, 1, a, b, T(189.5e9), T(0.3), T(1.08e-3), T(9.5e-6),
                                            dbm::make_damage_parameters(T(50), T(8e-5), T(8)));
  long non_finite = 0, cases = 0;
  for (int trial = 0; trial < 300; ++trial) {
    auto beam = rest;
    if (trial % 3 == 1) beam.damage.one_minus_D = T(1e-6);
    if (trial % 3 == 2) beam.damage.broken = true, beam.damage.one_minus_D = 0;
    const Q<T> q1 = Q<T>(T(u(rng)), T(u(rng)), T(u(rng)), T(u(rng))).normalized();
    const Q<T> q2 = Q<T>(T(u(rng)), T(u(rng)), T(u(rng)), T(u(rng))).normalized();
    const T chord = L0 * T(std::pow(10.0, 3 * u(rng)));
    const V<T> dir = V<T>(T(u(rng)), T(u(rng)), T(u(rng))).normalized();
    std::vector<dbm::element_state<T>> e{{V<T>(0, 0, 0), q1}, {chord * dir, q2}};
    std::vector<dbm::damaging_beam<T>> beams{beam};
    std::vector<loads<T>> l;
    E::template step<dbm::model<>>(beams, e, l);
    non_finite += !(l[0].f1.allFinite() && l[0].m1.allFinite() && l[0].m2.allFinite() &&
                    std::isfinite(double(beams[0].damage.one_minus_D)) &&
                    std::isfinite(double(beams[0].dissipated_I + beams[0].dissipated_II)));
    ++cases;
  }
  CHECK(cases == 300);
  CHECK(non_finite == 0);
}

TEST_CASE_TEMPLATE("contract: zero work over a closed elastic path", P, DBM_CONTRACT_ENTRIES) {
  using T = typename P::first_type;
  using E = typename P::second_type;
  INFO(std::string(E::name));
  // Stretch, transverse motion and end rotation in one plane (where the loads
  // are the exact gradient of the energy) around a closed loop: the work of
  // the loads (midpoint rule) is zero up to the rule's O(h^2) error.
  const T L0 = T(3.6e-3);
  const dbm::element_state<T> a{V<T>(0, 0, 0), Q<T>::Identity()}, b{V<T>(L0, 0, 0), Q<T>::Identity()};
  std::vector<dbm::damaging_beam<T>> beams{dbm::make_damaging_beam(
      0, 1, a, b, T(189.5e9), T(0.3), T(1.08e-3), T(9.5e-6), dbm::make_damage_parameters(T(50), T(8e-5), T(8)))};
  const int n = 2000;
  const double two_pi = 6.283185307179586;
  auto config = [&](int s) {
    const double t = two_pi * s / n;
    const T du = T(2e-7 * std::sin(t)), dv = T(3e-7 * (1 - std::cos(t))), phi = T(2e-4 * std::sin(2 * t));
    return std::vector<dbm::element_state<T>>{
        a, {V<T>(L0 + du, dv, 0), Q<T>(Eigen::AngleAxis<T>(phi, V<T>(0, 0, 1)))}};
  };
  double work = 0, energy_max = 0;
  std::vector<loads<T>> l;
  for (int s = 0; s < n; ++s) {
    // Midpoint: the loads at s + 1/2 times the increment from s to s + 1.
    const double t0 = two_pi * s / n, t1 = two_pi * (s + 1) / n, tm = 0.5 * (t0 + t1);
    const double du = 2e-7 * (std::sin(t1) - std::sin(t0)), dv = 3e-7 * (std::cos(t0) - std::cos(t1));
    const double dphi = 2e-4 * (std::sin(2 * t1) - std::sin(2 * t0));
    const std::vector<dbm::element_state<T>> mid{
        a, {V<T>(L0 + T(2e-7 * std::sin(tm)), T(3e-7 * (1 - std::cos(tm))), 0),
            Q<T>(Eigen::AngleAxis<T>(T(2e-4 * std::sin(2 * tm)), V<T>(0, 0, 1)))}};
    E::template step<dbm::model<fx::none>>(beams, mid, l);
    // Element 2 moves: force on it is -f1, its moment m2.
    work += -double(l[0].f1.x()) * du - double(l[0].f1.y()) * dv + double(l[0].m2.z()) * dphi;
    energy_max = std::max(energy_max, double(dbm::stored_energy<dbm::model<fx::none>>(beams[0], mid[0], mid[1])));
  }
  (void)config;
  MESSAGE(std::string(E::name) << ": closed-loop work " << work << " J, max energy " << energy_max << " J");
  CHECK(energy_max > 0);
  CHECK(std::fabs(work) <= (sizeof(T) == 4 ? 1e-2 : 1e-4) * energy_max);
}

namespace {

template <class T, class E, class Model>
void check_energy_identity() {
  // Stretch with bending and twist, monotone, to rupture; the work of the
  // loads by the trapezoid rule against the stored energy plus the dissipated
  // energies (first order in the step while the damage grows).
  const T L0 = T(3.6e-3);
  const dbm::element_state<T> a{V<T>(0, 0, 0), Q<T>::Identity()}, b{V<T>(L0, 0, 0), Q<T>::Identity()};
  std::vector<dbm::damaging_beam<T>> beams{dbm::make_damaging_beam(
      0, 1, a, b, T(189.5e9), T(0.3), T(1.08e-3), T(9.5e-6), dbm::make_damage_parameters(T(50), T(8e-5), T(8)))};
  const double de = double(beams[0].modes.delta_e_I);
  const int n = 4000;
  const double u_max = 60 * de, phi_max = 40 * de / double(L0), twist_max = 40 * de / 1.08e-3;
  const V<T> axis = V<T>(T(0.3), T(0.2), T(1)).normalized();  // bending and twist together
  auto config = [&](int s) {
    const double f = double(s) / n;
    return std::vector<dbm::element_state<T>>{
        a, {V<T>(L0 + T(u_max * f), 0, 0),
            Q<T>(Eigen::AngleAxis<T>(T(twist_max * f), V<T>(1, 0, 0))) *
                Q<T>(Eigen::AngleAxis<T>(T(phi_max * f), axis))}};
  };
  std::vector<loads<T>> l;
  E::template step<Model>(beams, config(0), l);
  loads<T> prev = l[0];
  double work = 0;
  for (int s = 1; s <= n && !beams[0].damage.broken; ++s) {
    const auto c0 = config(s - 1), c1 = config(s);
    E::template step<Model>(beams, c1, l);
    const V<T> dx = c1[1].position - c0[1].position;
    const Eigen::AngleAxis<T> dq(c1[1].orientation * c0[1].orientation.conjugate());
    const V<T> dtheta = dq.angle() * dq.axis();
    const V<T> F2 = -T(0.5) * (prev.f1 + l[0].f1), M2 = T(0.5) * (prev.m2 + l[0].m2);
    work -= double(F2.dot(dx)) + double(M2.dot(dtheta));  // supplied: minus the work of the beam on element 2
    prev = l[0];
  }
  const auto end = config(n);
  REQUIRE(beams[0].damage.broken);
  const double stored = double(dbm::stored_energy<Model>(beams[0], end[0], end[1]));
  const double dissipated = double(beams[0].dissipated_I + beams[0].dissipated_II);
  MESSAGE(std::string(E::name) << std::string(Model::energy_conjugate ? ", energy-conjugate" : "") << ": work " << work
                               << ", stored " << stored << ", dissipated " << dissipated);
  CHECK(dissipated > 0);
  CHECK(std::fabs(work - (stored + dissipated)) <= 0.03 * dissipated);
}

}  // namespace

TEST_CASE_TEMPLATE("contract: the energy identity, work = stored + dissipated, to rupture", P,
                   DBM_CONTRACT_ENTRIES) {
  using T = typename P::first_type;
  using E = typename P::second_type;
  INFO(std::string(E::name));
  check_energy_identity<T, E, dbm::model<fx::damage | fx::mode_II | fx::torsion>>();
  check_energy_identity<T, E, dbm::model<fx::damage | fx::mode_II | fx::torsion | fx::energy_conjugate>>();
}

// ---- the closure's energy (docs/model.md section 7) --------------------------------

// Every entry point again, with batches of 17 beams (vector loop and its
// remainder; with staged_loop<7> several blocks and a partial one) instead of
// 4097: these walks take 10^5 steps.
#define DBM_ENERGY_ENTRIES                                                                            \
  std::pair<float, via_update_beam>, std::pair<double, via_update_beam>,                              \
      std::pair<float, via_update_beams<1>>, std::pair<double, via_update_beams<1>>,                  \
      std::pair<float, via_update_beams<17, dbm::fused_loop>>,                                        \
      std::pair<double, via_update_beams<17, dbm::fused_loop>>,                                       \
      std::pair<float, via_update_beams<17, dbm::staged_loop<7>>>,                                    \
      std::pair<double, via_update_beams<17, dbm::staged_loop<128>>>,                                 \
      std::pair<float, via_slots>, std::pair<double, via_slots>

namespace {

/// A path of one beam along x: element 1 at the origin turned by phi1 about
/// z, element 2 at (L0 + u, v, 0) turned by phi2 about z and twisted by tw
/// about x; q = (u, v, phi1, phi2, tw).  The walks vary phi2 or tw, not both
/// (the work below takes each increment about its fixed world axis).
template <class T>
struct planar_pair {
  T L0 = T(3.6e-3);
  std::vector<dbm::damaging_beam<T>> beams;
  planar_pair() {
    const dbm::element_state<T> a{V<T>(0, 0, 0), Q<T>::Identity()}, b{V<T>(L0, 0, 0), Q<T>::Identity()};
    // A_voronoi / A = 2.6: the closure's Voronoi-face stiffness K_v is 2.6 K_b.
    beams.push_back(dbm::make_damaging_beam(0, 1, a, b, T(189.5e9), T(0.3), T(1.08e-3), T(9.5e-6),
                                            dbm::make_damage_parameters(T(50), T(8e-5), T(8))));
  }
  std::vector<dbm::element_state<T>> at(const std::array<double, 5>& q) const {
    return {{V<T>(0, 0, 0), Q<T>(Eigen::AngleAxis<T>(T(q[2]), V<T>(0, 0, 1)))},
            {V<T>(L0 + T(q[0]), T(q[1]), 0),
             Q<T>(Eigen::AngleAxis<T>(T(q[4]), V<T>(1, 0, 0))) * Q<T>(Eigen::AngleAxis<T>(T(q[3]), V<T>(0, 0, 1)))}};
  }
  double dissipated() const { return double(beams[0].dissipated_I) + double(beams[0].dissipated_II); }
  double friction() const { return double(beams[0].dissipated_friction); }
  template <class Model>
  double stored(const std::array<double, 5>& q) const {
    const auto e = at(q);
    return double(dbm::stored_energy<Model>(beams[0], e[0], e[1]));
  }
  /// Walks q(s), s in [0, 1], in n steps, each evaluated at its midpoint
  /// (the kernel then advances the state there); returns the work supplied.
  template <class Model, class E, class Path>
  double walk(const Path& q, int n) {
    double work = 0;
    std::vector<loads<T>> l;
    for (int k = 0; k < n; ++k) {
      const std::array<double, 5> q0 = q(double(k) / n), q1 = q(double(k + 1) / n), qm = q((k + 0.5) / n);
      E::template step<Model>(beams, at(qm), l);
      // Supplied = minus the work of the beam's loads on the elements (F2 = -F1).
      work -= -double(l[0].f1.x()) * (q1[0] - q0[0]) - double(l[0].f1.y()) * (q1[1] - q0[1]) +
              double(l[0].m1.z()) * (q1[2] - q0[2]) + double(l[0].m2.z()) * (q1[3] - q0[3]) +
              double(l[0].m2.x()) * (q1[4] - q0[4]);
    }
    return work;
  }
};

std::array<double, 5> lerp(const std::array<double, 5>& a, const std::array<double, 5>& b, double s) {
  std::array<double, 5> q;
  for (int c = 0; c < 5; ++c) q[c] = a[c] + s * (b[c] - a[c]);
  return q;
}

}  // namespace

TEST_CASE_TEMPLATE("closure T1: compress, damage by twist while compressed, unload", P, DBM_ENERGY_ENTRIES) {
  using T = typename P::first_type;
  using E = typename P::second_type;
  INFO(std::string(E::name));
  // From D0 (a tension pre-damage, then back to rest): compress by a (past the
  // closing ramp), twist element 2 at fixed compression until D has grown to
  // D1 (torsion in mode II*), twist back, unload.  The printed law gives back a^2 (D1 - D0) (K_v - K_b)
  // / 2 more than it received (the closed pair's axial stiffness
  // (1 - D) K_b + D K_v rose with D); the default law gives back exactly what
  // it received minus what it dissipated.
  auto run = [&](auto model_tag, double& D0, double& D1, double& extra, double& dissipated) {
    using Model = decltype(model_tag);
    planar_pair<T> p;
    const double de = double(p.beams[0].modes.delta_e_I);
    const double a = 3 * dbm::closure_depth_factor * de, twist = 0.0028;  // D: 0.61 -> ~0.85
    const std::array<double, 5> rest{0, 0, 0, 0, 0}, pre{2 * de, 0, 0, 0, 0}, closed{-a, 0, 0, 0, 0},
        bent{-a, 0, 0, 0, twist};
    p.template walk<Model, E>([&](double s) { return lerp(rest, pre, s); }, 200);
    p.template walk<Model, E>([&](double s) { return lerp(pre, rest, s); }, 200);
    D0 = double(p.beams[0].damage.damage());
    const double W0 = p.dissipated();
    const int n = sizeof(T) == 4 ? 4000 : 20000;
    double W = p.template walk<Model, E>([&](double s) { return lerp(rest, closed, s); }, n);
    W += p.template walk<Model, E>([&](double s) { return lerp(closed, bent, s); }, n);
    D1 = double(p.beams[0].damage.damage());
    W += p.template walk<Model, E>([&](double s) { return lerp(bent, closed, s); }, n);
    W += p.template walk<Model, E>([&](double s) { return lerp(closed, rest, s); }, n);
    dissipated = p.dissipated() - W0;
    extra = -W;  // given back minus received over the closed path
    const double K_b = double(p.beams[0].bond.props.E0 * p.beams[0].bond.props.area() / p.L0);
    const double K_v = double(kernel_constants(p.beams[0]).K_closure);
    return 0.5 * a * a * (D1 - D0) * (K_v - K_b);
  };
  double D0, D1, extra, dissipated;
  const double predicted = run(dbm::model<fx::all | fx::printed_closure>{}, D0, D1, extra, dissipated);
  MESSAGE(std::string(E::name) << ": printed: D " << D0 << " -> " << D1 << ", given back - received " << extra
                               << " J, predicted " << predicted << " J");
  REQUIRE(D0 > 0.1);
  REQUIRE(D1 > D0 + 0.05);
  REQUIRE(D1 < 0.99);  // not broken: the printed law's restore still on
  CHECK(std::fabs(extra - predicted) <= 0.02 * predicted);
  double D0n, D1n, extra_n, dissipated_n;
  const double scale = run(dbm::model<>{}, D0n, D1n, extra_n, dissipated_n);
  MESSAGE(std::string(E::name) << ": default: D " << D0n << " -> " << D1n << ", given back - received " << extra_n
                               << " J, dissipated " << dissipated_n << " J");
  REQUIRE(D1n > D0n + 0.05);
  CHECK(dissipated_n > 0);
  // Received = given back + dissipated: nothing extra.
  CHECK(std::fabs(extra_n + dissipated_n) <= 0.02 * scale);
  CHECK(std::fabs(extra_n + dissipated_n) <= 0.01 * dissipated_n);
}

namespace {

/// Closed paths q(s) = q0 + A sin(2 pi s) + B (1 - cos(2 pi s)) in (elongation,
/// transverse motion, both end rotations), in one plane (where the undamaged
/// beam is exactly conservative, beam.hpp), crossing between tension and
/// compression, from a random pre-damage; small amplitudes (no damage growth:
/// the work is the change of psi, plus what friction dissipated) and large
/// ones (growth: the excess is the energy booked as dissipated, by the damage
/// and by friction).  mu: the face's friction coefficient (effect::friction).
template <class T, class E, class Model>
void check_random_closed_paths(double mu) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  const double two_pi = 6.283185307179586;
  int grew = 0, still = 0, slid = 0;
  for (int trial = 0; trial < 8; ++trial) {
    planar_pair<T> p;
    dbm::set_friction_coefficient(p.beams[0], mu);
    const double de = double(p.beams[0].modes.delta_e_I), L0 = double(p.L0);
    const double pre = (2.5 + u(rng)) * de, phi_e = de / L0;
    p.template walk<Model, E>([&](double s) { return lerp({0, 0, 0, 0, 0}, {pre, 0, 0, 0, 0}, s); }, 100);
    const bool large = trial % 2 == 1;
    const double amp = large ? 6 : 0.3;  // in units of the elastic limit (de, de / L0)
    const std::array<double, 5> q0{0.2 * de * u(rng), 0, phi_e * u(rng), phi_e * u(rng), 0};
    std::array<double, 5> A{}, B{};
    for (int c = 0; c < 4; ++c) {
      const double unit = c < 2 ? de * (c == 1 ? 3 : 1) : phi_e;
      A[c] = amp * unit * u(rng), B[c] = amp * unit * u(rng);
    }
    // Elongation: small paths stay below the pre-damage opening and go down
    // through the closing ramp to twice its depth; large ones go past it in
    // tension too.
    std::array<double, 5> start = q0;
    start[0] = large ? 0 : 0.3 * pre;
    A[0] = large ? 16 * de : 0.2 * pre * u(rng);
    B[0] = -dbm::closure_depth_factor * de;
    auto path = [&](double s) {
      std::array<double, 5> q = start;
      for (int c = 0; c < 4; ++c) q[c] = start[c] + A[c] * std::sin(two_pi * s) + B[c] * (1 - std::cos(two_pi * s));
      return q;
    };
    // Start on the path, in its state there.
    std::vector<loads<T>> l;
    E::template step<Model>(p.beams, p.at(start), l);
    const double psi0 = p.template stored<Model>(start), W0 = p.dissipated(), D0 = double(p.beams[0].damage.damage());
    const double F0 = p.friction();
    double psi_max = 0;
    for (int k = 0; k <= 64; ++k) psi_max = std::max(psi_max, p.template stored<Model>(path(k / 64.0)));
    // The growth term is first order in the step: 20000 steps keep it below
    // 0.4% of the dissipated energy (float measured 4% at 4000).
    const int n = 20000;
    const double W = p.template walk<Model, E>(path, n);
    const double psi1 = p.template stored<Model>(start), dissipated = p.dissipated() - W0;
    const double friction = p.friction() - F0;
    const double D1 = double(p.beams[0].damage.damage());
    const double excess = W - (psi1 - psi0);
    MESSAGE(std::string(E::name) << " mu " << mu << " trial " << trial << ": D " << D0 << " -> " << D1
                                 << ", work - dpsi " << excess << " J, dissipated " << dissipated
                                 << " J, by friction " << friction << " J, max psi " << psi_max << " J");
    REQUIRE(D0 > 0.05);
    CHECK(friction >= 0);
    slid += friction > 0;
    if (large) {
      REQUIRE(D1 > D0);
      ++grew;
      CHECK(dissipated > 0);
      CHECK(std::fabs(excess - dissipated - friction) <= 0.01 * (dissipated + friction));
    } else {
      REQUIRE(D1 == D0);
      ++still;
      CHECK(dissipated == 0);
      CHECK(std::fabs(excess - friction) <= (sizeof(T) == 4 ? 1e-3 : 1e-6) * psi_max + 0.01 * friction);
    }
  }
  CHECK(grew == 4);
  CHECK(still == 4);
  if (Model::friction && mu > 0) {
    CHECK(slid >= 4);  // the large paths slide
  } else {
    CHECK(slid == 0);
  }
}

}  // namespace

TEST_CASE_TEMPLATE("closure T2: random closed paths: work - change of psi = dissipated >= 0", P,
                   DBM_ENERGY_ENTRIES) {
  using E = typename P::second_type;
  INFO(std::string(E::name));
  check_random_closed_paths<typename P::first_type, E, dbm::model<>>(0.0);
}

TEST_CASE_TEMPLATE("friction F3: random closed paths: work - change of psi = damage + friction dissipation", P,
                   DBM_ENERGY_ENTRIES) {
  using E = typename P::second_type;
  INFO(std::string(E::name));
  check_random_closed_paths<typename P::first_type, E, dbm::model<fx::all | fx::friction>>(0.2);
}

// ---- friction on the closed face (effect::friction, friction.hpp) ------------------

namespace {

using friction_model = dbm::model<fx::all | fx::friction>;

/// A planar pair broken in tension and back at rest (open: the contact's
/// onset damage D_c is 1, the slip follows), mu set: a frictional contact pair.
template <class T, class E>
planar_pair<T> broken_pair(double mu) {
  planar_pair<T> p;
  dbm::set_friction_coefficient(p.beams[0], mu);
  const double de = double(p.beams[0].modes.delta_e_I);
  const std::array<double, 5> rest{0, 0, 0, 0, 0}, far{400 * de, 0, 0, 0, 0};
  p.template walk<friction_model, E>([&](double s) { return lerp(rest, far, s); }, 800);
  p.template walk<friction_model, E>([&](double s) { return lerp(far, rest, s); }, 800);
  REQUIRE(p.beams[0].damage.broken);
  REQUIRE(double(p.beams[0].onset.D) == 1.0);
  return p;
}

}  // namespace

TEST_CASE_TEMPLATE("friction F1: a pressed pair slid: the face force plateaus at mu N_c, a cycle dissipates "
                   "4 mu N (a - mu N / k)",
                   P, DBM_ENERGY_ENTRIES) {
  using T = typename P::first_type;
  using E = typename P::second_type;
  INFO(std::string(E::name));
  const double mu = 0.5;
  planar_pair<T> p = broken_pair<T, E>(mu);
  const auto c = kernel_constants(p.beams[0]);
  const double de = double(p.beams[0].modes.delta_e_I), L0 = double(p.L0);
  // Element 2 on the arc of radius Lc about element 1, orientations fixed: the
  // compression stays L0 - Lc, so N_c = K_v (L0 - Lc) (D_c = 1); the face
  // slides by u = L0 beta (the chord turns by beta, both ends by -beta from it).
  const double a = 3 * dbm::closure_depth_factor * de, Lc = L0 - a;
  auto arc = [&](double beta) { return std::array<double, 5>{Lc * std::cos(beta) - L0, Lc * std::sin(beta), 0, 0, 0}; };
  const double N = double(c.K_closure) * a, k = double(dbm::detail::friction_stiffness_of(c));
  // k_t = G0 A_voronoi / L0 (docs/model.md section 7.1), formed from K_v:
  const auto& pr = p.beams[0].bond.props;
  DBM_CHECK_CLOSE(k, double(dbm::friction_stiffness(pr.shear_modulus(), p.beams[0].A_voronoi, pr.L0)),
                  sizeof(T) == 4 ? 1e-6 : 1e-14, 0);
  const double u_stick = mu * N / k;  // the spring's elastic range
  const std::array<double, 5> rest{0, 0, 0, 0, 0};
  p.template walk<friction_model, E>([&](double s) { return lerp(rest, arc(0), s); }, 200);
  CHECK(p.friction() == 0);  // pressed without sliding
  // The face force at beta: its parts along and across the chord (on element 2).
  auto face_force = [&](double beta, double& along, double& across) {
    std::vector<loads<T>> l;
    E::template step<friction_model>(p.beams, p.at(arc(beta)), l);  // same state: no slip, no work
    const V<T> F2 = -l[0].f1;
    along = double(F2.x()) * std::cos(beta) + double(F2.y()) * std::sin(beta);
    across = -double(F2.x()) * std::sin(beta) + double(F2.y()) * std::cos(beta);
  };
  const double B = 4 * u_stick / L0;  // amplitude: 4 times the elastic range
  const int n = 4000;
  // Sticking: the force grows at k (times L0 / Lc: the shear pair balances the
  // moments of the lever arms L0 / 2 over the chord Lc).
  p.template walk<friction_model, E>([&](double s) { return arc(0.5 * B / 4 * s); }, n / 8);
  double along, across;
  face_force(0.5 * B / 4, along, across);
  DBM_CHECK_CLOSE(along, N, 1e-3, 0);
  DBM_CHECK_CLOSE(std::fabs(across), 0.5 * u_stick * k * L0 / Lc, sizeof(T) == 4 ? 1e-3 : 1e-6, 0);
  CHECK(p.friction() == 0);
  // Sliding: the plateau mu N_c.
  p.template walk<friction_model, E>([&](double s) { return arc(B * (0.125 + 0.875 * s)); }, n);
  face_force(B, along, across);
  DBM_CHECK_CLOSE(along, N, 1e-3, 0);
  DBM_CHECK_CLOSE(std::fabs(across), mu * N * L0 / Lc, sizeof(T) == 4 ? 1e-3 : 1e-6, 0);
  const double slid = p.friction();
  DBM_CHECK_CLOSE(slid, mu * N * (B * L0 - u_stick), sizeof(T) == 4 ? 1e-3 : 1e-5, 0);
  // One cycle B -> -B -> B: 4 mu N (a - mu N / k) with a = L0 B, and the work
  // supplied over it is what friction dissipated (the state is back).
  const double psi0 = p.template stored<friction_model>(arc(B));
  // (Each walk's state is at the midpoint of its last step: face_force takes
  // it to the turning point, else every turn would miss half a step of slide.)
  double W = p.template walk<friction_model, E>([&](double s) { return arc(B * (1 - 2 * s)); }, 2 * n);
  face_force(-B, along, across);
  W += p.template walk<friction_model, E>([&](double s) { return arc(B * (-1 + 2 * s)); }, 2 * n);
  face_force(B, along, across);
  const double cycle = p.friction() - slid, expected = 4 * mu * N * (L0 * B - u_stick);
  MESSAGE(std::string(E::name) << ": cycle dissipated " << cycle << " J, expected " << expected << " J, work " << W
                               << " J, stored change " << p.template stored<friction_model>(arc(B)) - psi0 << " J");
  DBM_CHECK_CLOSE(cycle, expected, sizeof(T) == 4 ? 2e-3 : 1e-5, 0);
  DBM_CHECK_CLOSE(W, cycle, sizeof(T) == 4 ? 1e-2 : 1e-4, 0);
  CHECK(p.beams[0].dissipated_II == 0);  // broken: no more damage dissipation
}

TEST_CASE_TEMPLATE("friction F2: the slip and the face loads are objective (rigid motions after set-up)", T, float,
                   double) {
  // A damaged pair compressed and slid in bending and shear, the same path
  // again with both elements turned by R: loads turned by R, the same slip,
  // damage and dissipation.
  planar_pair<T> ref;
  dbm::set_friction_coefficient(ref.beams[0], 0.3);
  const double de = double(ref.beams[0].modes.delta_e_I), L0 = double(ref.L0);
  auto path = [&](double s) {
    const double c = s < 0.2 ? s / 0.2 : 1;
    return std::array<double, 5>{s < 0.1 ? 30 * de * s : (3 - 30 * c) * de, 12 * de * std::sin(9 * s),
                                 2 * de / L0 * std::sin(5 * s), -6 * de / L0 * std::sin(7 * s), 0};
  };
  const Q<T> R(Eigen::AngleAxis<T>(T(2.4), V<T>(T(0.3), T(-0.5), T(0.8)).normalized()));
  planar_pair<T> turned = ref;
  std::vector<loads<T>> l1, l2;
  double worst_force = 0, scale = 0;
  const int n = 3000;
  for (int k = 1; k <= n; ++k) {
    const auto e = ref.at(path(double(k) / n));
    auto m = e;
    for (auto& st : m) st.position = R * st.position, st.orientation = (R * st.orientation).normalized();
    via_update_beam::step<friction_model>(ref.beams, e, l1);
    via_update_beam::step<friction_model>(turned.beams, m, l2);
    worst_force = std::max(worst_force, double((R * l1[0].f1 - l2[0].f1).norm()));
    scale = std::max(scale, double(l1[0].f1.norm()));
  }
  const auto& a = ref.beams[0];
  const auto& b = turned.beams[0];
  MESSAGE("D " << a.damage.damage() << ", slip " << a.slip_y << ", " << a.slip_z << " m, friction "
               << a.dissipated_friction << " J; worst force difference " << worst_force << " of " << scale << " N");
  REQUIRE(a.dissipated_friction > 0);
  REQUIRE(a.damage.damage() > 0.1);
  // Rounding of the turned positions (eps L0) against the openings (de).
  const double tol = std::numeric_limits<T>::epsilon() * L0 / de * 64;
  CHECK(worst_force <= tol * scale);
  DBM_CHECK_CLOSE(b.slip_y, a.slip_y, tol, tol * de);
  DBM_CHECK_CLOSE(b.slip_z, a.slip_z, tol, tol * de);
  DBM_CHECK_CLOSE(b.dissipated_friction, a.dissipated_friction, tol, 0);
  DBM_CHECK_CLOSE(b.damage.one_minus_D, a.damage.one_minus_D, tol, 0);
}

TEST_CASE_TEMPLATE("friction F4: mu = 0 changes nothing; mu is checked", T, float, double) {
  // Along histories to rupture (compression included), the friction model
  // with mu = 0 gives the loads and damage of the model without it.
  history<T> h(500, 7);
  for (auto& b : h.beams) dbm::set_friction_coefficient(b, 0.0);
  auto with = h.beams, without = h.beams;
  std::vector<dbm::element_state<T>> e = h.start;
  long differ = 0;
  for (int step = 0; step < 24; ++step) {
    h.advance(e);
    for (std::size_t k = 0; k < h.beams.size(); ++k) {
      const auto r1 = dbm::update_beam<friction_model>(with[k], e[2 * k], e[2 * k + 1]);
      const auto r2 = dbm::update_beam<dbm::model<>>(without[k], e[2 * k], e[2 * k + 1]);
      differ += r1.loads.force_1 != r2.loads.force_1 || r1.loads.moment_1 != r2.loads.moment_1 ||
                r1.loads.moment_2 != r2.loads.moment_2 || with[k].damage.one_minus_D != without[k].damage.one_minus_D;
      differ += with[k].dissipated_friction != T(0);
    }
  }
  CHECK(differ == 0);
  for (double bad : {-0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    CAPTURE(bad);
    CHECK(dbm_test::rejected([&] { dbm::set_friction_coefficient(with[0], bad); }) == "friction coefficient mu");
  }
}
