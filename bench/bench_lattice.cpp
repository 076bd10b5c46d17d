// One integrator step of the paper's cylinder (5700 and 22000 elements) and its
// phases: the beam loop, the gather, the element update; 1 and 2 threads;
// double, float and mixed (double elements, float beams); the full DBM model, its energy-conjugate variant, with friction, and elastic beams; and,
// beside the elastic beam loop, a plain hand-written elastic loop over the
// same arrays (what the effects switched off must not cost more than); and
// BM_skip: the loop shapes, the run-time skip of the damage stage among them
// (staged_loop<B, W>), on states along a tension run; BM_one_beam: update_beam
// one beam at a time on the same states.  Counters: ns_per_beam and
// ns_per_element, real time per step divided by the beam or element count.
#include <dbm/lattice.hpp>
#include <dbm/lattice/specimen.hpp>

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace {

namespace fx = dbm::effect;
namespace lt = dbm::lattice;

const lt::specimen& cylinder(int elements) {
  static std::map<int, std::unique_ptr<lt::specimen>> cache;
  auto& s = cache[elements];
  if (!s) {
    lt::specimen_options o;
    o.seed = 1;
    o.elements = elements;
    o.r_mu = 0.4286;  // calibrated, docs/calibration.md
    s = std::make_unique<lt::specimen>(lt::build_specimen(lt::cylinder{0.035, 0.070}, o));
  }
  return *s;
}

// The cylinder tension set-up of examples/cylinder_tension.cpp (groups 0 and 1:
// the bottom and the top end, moving at -+end_speed), `steps` steps in;
// B: the beams' scalar (float with T = double: the mixed precision).
template <class T, class Model, class B = T>
std::unique_ptr<lt::integrator<T, Model, B>> tension(int elements, double end_speed = 0.8e-3,
                                                     double dt_ratio = 0.1, long steps = 10) {
  const lt::specimen& s = cylinder(elements);
  lt::material m{100.3e9, 0.3, dbm::make_damage_parameters(50.0, 8e-5, 8.0)};
  m.snap_back = lt::snap_back_policy::raise_energy;
  if constexpr (Model::friction) m.friction = 0.6;
  auto lat = std::make_unique<lt::integrator<T, Model, B>>(s, m, dt_ratio);
  std::vector<int> bottom, top;
  for (int i = 0; i < s.element_count(); ++i) {
    if (s.position[i].z() < s.min_distance) bottom.push_back(i);
    else if (s.position[i].z() > 0.070 - s.min_distance) top.push_back(i);
  }
  lat->impose_velocity(lat->add_group("bottom", bottom), lt::dof::z, -end_speed);
  lat->impose_velocity(lat->add_group("top", top), lt::dof::z, +end_speed);
  lat->run(steps);
  return lat;
}

void set_threads(int n) {
#if defined(_OPENMP)
  omp_set_num_threads(n);
#else
  (void)n;
#endif
}

template <class Lat>
void counters(benchmark::State& state, const Lat& lat) {
  using C = benchmark::Counter;
  const double per = double(state.iterations()) * 1e-9;
  state.counters["ns_per_beam"] = C(double(lat.beam_count()) * per, C::kIsRate | C::kInvert);
  state.counters["ns_per_element"] = C(double(lat.element_count()) * per, C::kIsRate | C::kInvert);
  state.counters["beams"] = double(lat.beam_count());
  state.counters["elements"] = double(lat.element_count());
  state.counters["bytes_per_beam"] = double(Lat::bytes_per_beam());
  state.counters["step_bytes_per_beam"] = double(Lat::step_bytes_per_beam());
  state.counters["bytes_per_element"] = double(Lat::bytes_per_element());
}

enum class phase { step, beams, gather, elements };

template <class T, class Model, phase P, class B = T>
void BM_lattice(benchmark::State& state) {
  const int elements = int(state.range(0)), threads = int(state.range(1));
  set_threads(threads);
  auto lat = tension<T, Model, B>(elements);
  for (auto _ : state) {
    if constexpr (P == phase::step) lat->step();
    if constexpr (P == phase::beams) lat->beam_phase();
    if constexpr (P == phase::gather) lat->gather_phase();
    if constexpr (P == phase::elements) lat->element_phase();
    benchmark::ClobberMemory();
  }
  counters(state, *lat);
  set_threads(2);
}

// The baseline: elastic Euler-Bernoulli beams from the kernel's stages called
// directly over the same arrays (kinematics, undamaged forces, world loads;
// no beam_step, no model): what update_beams<model<none>> must cost at most.
template <class T>
void plain_elastic_loop(dbm::beam_arrays<T>& b, const T* X, const T* Q, dbm::beam_load_arrays<T>& out) {
  namespace d = dbm::detail;
  const std::size_t n = b.size();
  const int* __restrict bi = b.i.data();
  const int* __restrict bj = b.j.data();
  const T *__restrict L0 = b.L0.data(), *__restrict EA = b.EA_L0.data(), *__restrict EI2 = b.EI2_L0.data(),
          *__restrict GJ = b.GJ_L0.data();
  T *__restrict fx = out.fx.data(), *__restrict fy = out.fy.data(), *__restrict fz = out.fz.data();
  T *__restrict m1x = out.m1x.data(), *__restrict m1y = out.m1y.data(), *__restrict m1z = out.m1z.data();
  T *__restrict m2x = out.m2x.data(), *__restrict m2y = out.m2y.data(), *__restrict m2z = out.m2z.data();
  const T *__restrict r1w = b.r1w.data(), *__restrict r1x = b.r1x.data(), *__restrict r1y = b.r1y.data(),
          *__restrict r1z = b.r1z.data(), *__restrict r2w = b.r2w.data(), *__restrict r2x = b.r2x.data(),
          *__restrict r2y = b.r2y.data(), *__restrict r2z = b.r2z.data();
  // Vectorised like update_beams (same flags, same independence of iterations).
#if defined(__clang__)
#pragma clang loop vectorize(assume_safety)
#elif defined(__GNUC__)
#pragma GCC ivdep
#endif
  for (std::size_t k = 0; k < n; ++k) {
    const int p1 = 3 * bi[k], p2 = 3 * bj[k], o1 = 4 * bi[k], o2 = 4 * bj[k];
    const T x1[3] = {X[p1], X[p1 + 1], X[p1 + 2]}, x2[3] = {X[p2], X[p2 + 1], X[p2 + 2]};
    const T q1[4] = {Q[o1], Q[o1 + 1], Q[o1 + 2], Q[o1 + 3]}, q2[4] = {Q[o2], Q[o2 + 1], Q[o2 + 2], Q[o2 + 3]};
    const T r1[4] = {r1w[k], r1x[k], r1y[k], r1z[k]}, r2[4] = {r2w[k], r2x[k], r2y[k], r2z[k]};
    const d::beam_kinematics<T> kin = d::kinematics(L0[k], r1, r2, x1, q1, x2, q2);
    const dbm::beam_local_forces<T> f =
        d::undamaged_forces(dbm::section_stiffness<T>{EA[k], EI2[k], GJ[k]}, kin);
    T f1[3], mo1[3], mo2[3];
    d::world_loads(f, kin, f1, mo1, mo2);
    fx[k] = f1[0], fy[k] = f1[1], fz[k] = f1[2];
    m1x[k] = mo1[0], m1y[k] = mo1[1], m1z[k] = mo1[2];
    m2x[k] = mo2[0], m2y[k] = mo2[1], m2z[k] = mo2[2];
  }
}

template <class T>
void BM_plain_elastic_beam_loop(benchmark::State& state) {
  const int elements = int(state.range(0));
  auto lat = tension<T, dbm::model<fx::none>>(elements);
  dbm::beam_arrays<T> arrays;
  for (const auto& b : lat->beams()) arrays.push_back(b);
  dbm::beam_load_arrays<T> out;
  out.resize(arrays.size());
  const T* X = lat->positions().front().data();
  const T* Q = lat->orientations().front().coeffs().data();
  for (auto _ : state) {
    plain_elastic_loop(arrays, X, Q, out);
    benchmark::ClobberMemory();
  }
  counters(state, *lat);
}

using full = dbm::model<>;
using elastic = dbm::model<fx::none>;
/// The energy-conjugate law (docs/model.md section 4.1): no curvilinear excess.
using conjugate = dbm::model<fx::all | fx::energy_conjugate>;
/// Coulomb friction on the closed faces (docs/model.md section 7.1), mu 0.6.
using friction = dbm::model<fx::all | fx::friction>;

// update_beams over the lattice's arrays in each loop shape (beam_arrays.hpp),
// 1 thread: the fused loop against the staged one, in one binary.
template <class T, class Model, class Loop>
void BM_beam_loop(benchmark::State& state) {
  const int elements = int(state.range(0));
  auto lat = tension<T, Model>(elements);
  dbm::beam_arrays<T> arrays;
  for (const auto& b : lat->beams()) arrays.push_back(b);
  dbm::beam_load_arrays<T> out;
  out.resize(arrays.size());
  const T* X = lat->positions().front().data();
  const T* Q = lat->orientations().front().coeffs().data();
  for (auto _ : state) {
    dbm::update_beams<Model, Loop>(arrays, 0, arrays.size(), X, Q, out);
    benchmark::ClobberMemory();
  }
  counters(state, *lat);
}
using fused = dbm::fused_loop;
using staged = dbm::staged_loop<128>;
using staged_64 = dbm::staged_loop<64>;
using staged_256 = dbm::staged_loop<256>;
using staged_512 = dbm::staged_loop<512>;

// States along a tension run of the 5700-element cylinder, for the run-time
// skip of the damage stage (staged_loop<B, W>): the element states and the
// beams' state at a strain of 5e-5 (rising, about a third of the peak), at
// the peak, and past it at half and a fifth of the peak.  Loaded at 25 mm/s,
// dt 0.5 dt_crit, to reach them in a few ten thousand steps: the states, not
// the loading speed, are what the loop's cost depends on.
struct run_state {
  std::vector<double> X, Q;
  dbm::beam_arrays<double> beams;
  std::vector<dbm::damaging_beam<double>> one;  // the same beams, for update_beam
  std::vector<dbm::element_state<double>> elements;
  double strain = 0, stress_over_peak = 0;
};
const std::vector<run_state>& tension_states() {
  static std::vector<run_state> states;
  if (!states.empty()) return states;
  const auto run = tension<double, full>(5700, 12.5e-3, 0.5, 0);
  auto& lat = *run;
  const int gb = 0, gt = 1;
  const double gauge = 0.070, area = 3.141592653589793 * 0.035 * 0.035;
  double peak = 0;
  auto take = [&](double strain, double stress) {
    run_state r;
    for (const auto& x : lat.positions()) r.X.insert(r.X.end(), x.data(), x.data() + 3);
    for (const auto& q : lat.orientations()) r.Q.insert(r.Q.end(), q.coeffs().data(), q.coeffs().data() + 4);
    for (const auto& b : lat.beams()) r.beams.push_back(b), r.one.push_back(b);
    for (std::size_t e = 0; e < lat.positions().size(); ++e)
      r.elements.push_back({lat.positions()[e], lat.orientations()[e]});
    r.strain = strain, r.stress_over_peak = stress / peak;
    states.push_back(std::move(r));
  };
  int next = 0;  // 0: 5e-5; 1: the peak; 2: half the peak falling; 3: a fifth
  while (next < 4 && lat.steps() < 400000) {
    lat.run(20);
    const double strain = (lat.imposed_displacement(gt, lt::dof::z) - lat.imposed_displacement(gb, lt::dof::z)) / gauge;
    const double stress = -lat.reaction(gb)[2] / area;
    const bool past = stress < 0.98 * peak;  // past the peak, not a vibration below it
    peak = std::max(peak, stress);
    if ((next == 0 && strain >= 5e-5) || (next == 1 && past) || (next == 2 && stress <= 0.5 * peak) ||
        (next == 3 && stress <= 0.2 * peak)) {
      take(strain, stress);
      ++next;
    }
  }
  return states;
}

template <class Loop>
void BM_skip(benchmark::State& state) {
  const run_state& r = tension_states().at(std::size_t(state.range(0)));
  dbm::beam_arrays<double> arrays = r.beams;
  dbm::beam_load_arrays<double> out;
  out.resize(arrays.size());
  dbm::detail::skip_count count;
  dbm::detail::update_beams_over<full, Loop, true>(arrays, 0, arrays.size(),
                                                   dbm::element_arrays<double>{r.X.data(), r.Q.data()}, out, &count);
  for (auto _ : state) {
    dbm::update_beams<full, Loop>(arrays, 0, arrays.size(), r.X.data(), r.Q.data(), out);
    benchmark::ClobberMemory();
  }
  using C = benchmark::Counter;
  state.counters["ns_per_beam"] = C(double(arrays.size()) * double(state.iterations()) * 1e-9, C::kIsRate | C::kInvert);
  state.counters["skipped_share"] = count.runs ? double(count.skipped) / double(count.runs) : 0.0;
  state.counters["strain"] = r.strain;
  state.counters["stress_over_peak"] = r.stress_over_peak;
}
// One beam at a time, as a host's own force loop calls the kernel, over the
// lattice's beams at the same states, the loads added to per-element force
// and torque arrays as a host does: update_beam (one_beam_step, which
// branches past the law for a beam below its elastic limit) against the
// same wrapper over the branch-free beam_step (what update_beam ran before),
// and update_beam on the kernel's own structs, a host that keeps each beam's
// kernel_constants (formed once) and beam_state: what the overload on
// damaging_beam's conversions from and to the kernel's structs cost.
enum class one_beam_path { update_beam, beam_step, kernel_structs };
template <one_beam_path Path>
dbm::beam_end_loads<double> one_beam(dbm::damaging_beam<double>& b, const dbm::element_state<double>& e1,
                                     const dbm::element_state<double>& e2) {
  if constexpr (Path == one_beam_path::update_beam) {
    return dbm::update_beam<full>(b, e1, e2).loads;
  } else {
    const dbm::beam_constants<double> c = dbm::kernel_constants(b);
    dbm::beam_state<double> s = dbm::kernel_state(b);
    const dbm::beam_step_result<double> k =
        dbm::beam_step<full>(c, s, e1.position.data(), e1.orientation.coeffs().data(), e2.position.data(),
                             e2.orientation.coeffs().data());
    dbm::store_kernel_state<full>(b, s);
    dbm::beam_end_loads<double> l;
    for (int i = 0; i < 3; ++i) l.force_1[i] = k.force_1[i], l.moment_1[i] = k.moment_1[i], l.moment_2[i] = k.moment_2[i];
    l.force_2 = -l.force_1;
    return l;
  }
}
struct kernel_beam {
  int i, j;
  dbm::beam_constants<double> c;
  dbm::beam_state<double> s;
};
template <one_beam_path Path>
void BM_one_beam(benchmark::State& state) {
  const run_state& r = tension_states().at(std::size_t(state.range(0)));
  std::vector<dbm::damaging_beam<double>> beams = r.one;
  std::vector<kernel_beam> structs;
  for (const auto& b : beams) structs.push_back({b.bond.i, b.bond.j, dbm::kernel_constants(b), dbm::kernel_state(b)});
  const auto& e = r.elements;
  std::vector<Eigen::Vector3d> force(e.size()), torque(e.size());
  auto add = [&](std::size_t i, std::size_t j, const dbm::beam_end_loads<double>& l) {
    force[i] += l.force_1, torque[i] += l.moment_1;
    force[j] += l.force_2, torque[j] += l.moment_2;
  };
  auto pass = [&] {
    for (auto& f : force) f.setZero();
    for (auto& m : torque) m.setZero();
    if constexpr (Path == one_beam_path::kernel_structs) {
      for (auto& b : structs) {
        const auto i = std::size_t(b.i), j = std::size_t(b.j);
        add(i, j, dbm::update_beam<full>(b.c, b.s, e[i], e[j]).loads);
      }
    } else {
      for (auto& b : beams) {
        const auto i = std::size_t(b.bond.i), j = std::size_t(b.bond.j);
        add(i, j, one_beam<Path>(b, e[i], e[j]));
      }
    }
  };
  pass();
  // Beams whose law update_beam skips: far below the limit (undamaged), within
  // the same margin (damaged or broken: the law idle), below the limit.
  long far = 0, idle = 0, near = 0;
  for (const auto& b : beams) {
    const auto c = dbm::kernel_constants(b);
    const auto& e1 = e[std::size_t(b.bond.i)];
    const auto& e2 = e[std::size_t(b.bond.j)];
    const auto k = dbm::detail::kinematics_of(c, e1.position.data(), e1.orientation.coeffs().data(),
                                              e2.position.data(), e2.orientation.coeffs().data());
    const dbm::beam_state<double> s0 = dbm::kernel_state(b);
    const double margin = dbm::detail::one_beam_margin<double>();
    const bool f = dbm::detail::far_below_elastic_limit<full>(c, s0, k, margin);
    const bool i = !f && dbm::detail::law_idle<full>(c, s0, k, margin);
    dbm::beam_state<double> s1 = s0;
    const auto m = dbm::beam_step<full>(c, s1, e1.position.data(), e1.orientation.coeffs().data(),
                                        e2.position.data(), e2.orientation.coeffs().data()).mixed;
    far += f;
    idle += i;
    near += !f && !i && dbm::detail::undamaged_below_elastic_limit<full>(s0, k, m);
  }
  for (auto _ : state) {
    pass();
    benchmark::DoNotOptimize(force.data());
    benchmark::DoNotOptimize(torque.data());
    benchmark::ClobberMemory();
  }
  using C = benchmark::Counter;
  state.counters["ns_per_beam"] = C(double(beams.size()) * double(state.iterations()) * 1e-9, C::kIsRate | C::kInvert);
  state.counters["far_below_share"] = double(far) / double(beams.size());
  state.counters["law_idle_share"] = double(idle) / double(beams.size());
  state.counters["law_skipped_share"] = double(far + idle + near) / double(beams.size());
  state.counters["stress_over_peak"] = r.stress_over_peak;
}

using skip_4 = dbm::staged_loop<128, 4>;
using skip_8 = dbm::staged_loop<128, 8>;
using skip_16 = dbm::staged_loop<128, 16>;

void run_states(benchmark::internal::Benchmark* b) {
  for (int k = 0; k < 4; ++k) b->Args({k});
  b->ArgNames({"state"})->UseRealTime()->Unit(benchmark::kMicrosecond);
}

void sizes_threads(benchmark::internal::Benchmark* b) {
  for (int e : {5700, 22000})
    for (int t : {1, 2}) b->Args({e, t});
  b->ArgNames({"elements", "threads"})->UseRealTime()->Unit(benchmark::kMicrosecond);
}
// Lattices whose beam arrays fit in L2 (300 elements: 0.6 MB) or nearly (1700):
// against 5700 they tell whether the beam loop waits for memory.
void cache_sizes(benchmark::internal::Benchmark* b) {
  for (int e : {300, 1700}) b->Args({e, 1});
  b->ArgNames({"elements", "threads"})->UseRealTime()->Unit(benchmark::kMicrosecond);
}
void sizes_one_thread(benchmark::internal::Benchmark* b) {
  for (int e : {5700, 22000}) b->Args({e, 1});
  b->ArgNames({"elements", "threads"})->UseRealTime()->Unit(benchmark::kMicrosecond);
}

}  // namespace

#define DBM_BENCH_PHASE(T, M, P) \
  BENCHMARK_TEMPLATE(BM_lattice, T, M, phase::P)->Name("BM_" #P "<" #T ", " #M ">")->Apply(sizes_threads);
DBM_BENCH_PHASE(double, full, step)
DBM_BENCH_PHASE(double, full, beams)
DBM_BENCH_PHASE(double, full, gather)
DBM_BENCH_PHASE(double, full, elements)
DBM_BENCH_PHASE(double, conjugate, step)
DBM_BENCH_PHASE(double, conjugate, beams)
DBM_BENCH_PHASE(double, friction, step)
DBM_BENCH_PHASE(double, friction, beams)
DBM_BENCH_PHASE(double, elastic, step)
DBM_BENCH_PHASE(double, elastic, beams)
BENCHMARK_TEMPLATE(BM_lattice, double, full, phase::beams)->Name("BM_beams<double, full>")->Apply(cache_sizes);
BENCHMARK_TEMPLATE(BM_lattice, double, elastic, phase::beams)->Name("BM_beams<double, elastic>")->Apply(cache_sizes);
DBM_BENCH_PHASE(float, full, step)
DBM_BENCH_PHASE(float, full, beams)
// Mixed precision: double elements, float beams (lattice::integrator<double, Model, float>).
#define DBM_BENCH_MIXED(M, P)                                              \
  BENCHMARK_TEMPLATE(BM_lattice, double, M, phase::P, float)              \
      ->Name("BM_" #P "<mixed, " #M ">")                                    \
      ->Apply(sizes_threads);
DBM_BENCH_MIXED(full, step)
DBM_BENCH_MIXED(full, beams)
DBM_BENCH_MIXED(full, gather)
#define DBM_BENCH_LOOP(T, M, L) \
  BENCHMARK_TEMPLATE(BM_beam_loop, T, M, L)->Name("BM_beam_loop<" #T ", " #M ", " #L ">")->Apply(sizes_one_thread);
DBM_BENCH_LOOP(double, full, fused)
DBM_BENCH_LOOP(double, full, staged)
DBM_BENCH_LOOP(double, full, staged_64)
DBM_BENCH_LOOP(double, full, staged_256)
DBM_BENCH_LOOP(double, full, staged_512)
DBM_BENCH_LOOP(float, full, fused)
DBM_BENCH_LOOP(float, full, staged)
DBM_BENCH_LOOP(double, elastic, fused)
DBM_BENCH_LOOP(double, elastic, staged)
#define DBM_BENCH_SKIP(L) BENCHMARK_TEMPLATE(BM_skip, L)->Name("BM_skip<" #L ">")->Apply(run_states);
DBM_BENCH_SKIP(fused)
DBM_BENCH_SKIP(staged)
DBM_BENCH_SKIP(skip_4)
DBM_BENCH_SKIP(skip_8)
DBM_BENCH_SKIP(skip_16)
BENCHMARK_TEMPLATE(BM_one_beam, one_beam_path::update_beam)->Name("BM_one_beam<update_beam>")->Apply(run_states);
BENCHMARK_TEMPLATE(BM_one_beam, one_beam_path::beam_step)->Name("BM_one_beam<beam_step>")->Apply(run_states);
BENCHMARK_TEMPLATE(BM_one_beam, one_beam_path::kernel_structs)
    ->Name("BM_one_beam<kernel_structs>")
    ->Apply(run_states);
BENCHMARK_TEMPLATE(BM_plain_elastic_beam_loop, double)
    ->Name("BM_plain_elastic_beams<double>")
    ->Apply(sizes_one_thread);

BENCHMARK_MAIN();
