// One integrator step of the paper's cylinder (5700 and 22000 elements) and its
// phases: the beam loop, the gather, the element update; 1 and 2 threads;
// the full DBM model and elastic beams; and, beside the elastic beam loop, a
// plain hand-written elastic loop over the same arrays (what the effects
// switched off must not cost more than).  Counters: ns_per_beam and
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

// The cylinder tension set-up of examples/cylinder_tension.cpp, a few steps in.
template <class T, class Model>
std::unique_ptr<lt::integrator<T, Model>> tension(int elements) {
  const lt::specimen& s = cylinder(elements);
  lt::material m{100.3e9, 0.3, dbm::make_damage_parameters(50.0, 8e-5, 8.0)};
  m.snap_back = lt::snap_back_policy::raise_energy;
  auto lat = std::make_unique<lt::integrator<T, Model>>(s, m, 0.1);
  std::vector<int> bottom, top;
  for (int i = 0; i < s.element_count(); ++i) {
    if (s.position[i].z() < s.min_distance) bottom.push_back(i);
    else if (s.position[i].z() > 0.070 - s.min_distance) top.push_back(i);
  }
  lat->impose_velocity(lat->add_group("bottom", bottom), lt::dof::z, -0.8e-3);
  lat->impose_velocity(lat->add_group("top", top), lt::dof::z, +0.8e-3);
  lat->run(10);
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

template <class T, class Model, phase P>
void BM_lattice(benchmark::State& state) {
  const int elements = int(state.range(0)), threads = int(state.range(1));
  set_threads(threads);
  auto lat = tension<T, Model>(elements);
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

// The baseline: elastic Euler-Bernoulli beams written out by hand over the
// same arrays (the frame helpers of beam_arrays.hpp, no model, no effects).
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
    const int e1 = bi[k], e2 = bj[k];
    T ex[3] = {X[3 * e2] - X[3 * e1], X[3 * e2 + 1] - X[3 * e1 + 1], X[3 * e2 + 2] - X[3 * e1 + 2]};
    const T L = std::sqrt(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]), inv_L = T(1) / L;
    for (int c = 0; c < 3; ++c) ex[c] *= inv_L;
    T a1[3], u1[3], a2[3], u2[3], v1[3], v2[3];
    d::frame_axes(Q[4 * e1 + 3], Q[4 * e1], Q[4 * e1 + 1], Q[4 * e1 + 2], r1w[k], r1x[k], r1y[k], r1z[k], a1, u1);
    d::frame_axes(Q[4 * e2 + 3], Q[4 * e2], Q[4 * e2 + 1], Q[4 * e2 + 2], r2w[k], r2x[k], r2y[k], r2z[k], a2, u2);
    const T n1 = std::sqrt(d::transport_select(a1, u1, ex, v1));  // |v1|, v1 not yet normalised
    const T n2 = std::sqrt(d::transport_select(a2, u2, ex, v2));
    const T inv_n12 = T(1) / (n1 * n2);
    for (int c = 0; c < 3; ++c) v1[c] *= n2 * inv_n12, v2[c] *= n1 * inv_n12;
    const T cos_t = v1[0] * v2[0] + v1[1] * v2[1] + v1[2] * v2[2];
    const T sin_t = ex[0] * (v1[1] * v2[2] - v1[2] * v2[1]) + ex[1] * (v1[2] * v2[0] - v1[0] * v2[2]) +
                    ex[2] * (v1[0] * v2[1] - v1[1] * v2[0]);
    const T th = d::branch_free_atan2(sin_t, cos_t);
    T ey[3] = {v1[0] + v2[0], v1[1] + v2[1], v1[2] + v2[2]};  // |theta_t| < pi/2 here
    const T iy = T(1) / std::sqrt(ey[0] * ey[0] + ey[1] * ey[1] + ey[2] * ey[2]);
    for (int c = 0; c < 3; ++c) ey[c] *= iy;
    const T ez[3] = {ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2], ex[0] * ey[1] - ex[1] * ey[0]};
    T ty1, tz1, sy1, sz1, ty2, tz2, sy2, sz2;
    d::tilt_select(a1[0], a1[1], a1[2], ex, ey, ez, ty1, tz1, sy1, sz1);
    d::tilt_select(a2[0], a2[1], a2[2], ex, ey, ez, ty2, tz2, sy2, sz2);
    const T N = EA[k] * (L - L0[k]);
    const T Mz1 = EI2[k] * (2 * tz1 + tz2), Mz2 = EI2[k] * (tz1 + 2 * tz2);
    const T My1 = EI2[k] * (2 * ty1 + ty2), My2 = EI2[k] * (ty1 + 2 * ty2);
    const T Fy = (Mz1 + Mz2) * inv_L, Fz = (My1 + My2) * inv_L, Mx = GJ[k] * th;
    fx[k] = N * ex[0] - Fy * ey[0] + Fz * ez[0];
    fy[k] = N * ex[1] - Fy * ey[1] + Fz * ez[1];
    fz[k] = N * ex[2] - Fy * ey[2] + Fz * ez[2];
    m1x[k] = Mx * ex[0] - My1 * ey[0] - Mz1 * ez[0];
    m1y[k] = Mx * ex[1] - My1 * ey[1] - Mz1 * ez[1];
    m1z[k] = Mx * ex[2] - My1 * ey[2] - Mz1 * ez[2];
    m2x[k] = -Mx * ex[0] - My2 * ey[0] - Mz2 * ez[0];
    m2y[k] = -Mx * ex[1] - My2 * ey[1] - Mz2 * ez[1];
    m2z[k] = -Mx * ex[2] - My2 * ey[2] - Mz2 * ez[2];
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

void sizes_threads(benchmark::internal::Benchmark* b) {
  for (int e : {5700, 22000})
    for (int t : {1, 2}) b->Args({e, t});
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
DBM_BENCH_PHASE(double, elastic, step)
DBM_BENCH_PHASE(double, elastic, beams)
DBM_BENCH_PHASE(float, full, step)
DBM_BENCH_PHASE(float, full, beams)
BENCHMARK_TEMPLATE(BM_plain_elastic_beam_loop, double)
    ->Name("BM_plain_elastic_beams<double>")
    ->Apply(sizes_one_thread);

BENCHMARK_MAIN();
