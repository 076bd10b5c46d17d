// ns per evaluation of the per-beam damage kernels (pseudo modes, mixed mode,
// damage law, closure), float and double, over varied inputs.
//
// Each benchmark iteration runs the kernel over a batch of pre-generated inputs
// (random mixities, openings from zero to past the cut-off) so that neither
// constant folding nor a single well-predicted branch can flatter it.  The
// counter ns_per_eval is wall time per kernel evaluation.
#include <dbm/dbm.hpp>

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace {

constexpr int batch = 4096;

void set_ns_per_eval(benchmark::State& state) {
  // kIsRate|kInvert turns the value v into t / v: with v = evaluations * 1e-9
  // that is nanoseconds per evaluation.
  state.counters["ns_per_eval"] = benchmark::Counter(
      double(batch) * double(state.iterations()) * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <class T>
struct inputs {
  dbm::pseudo_mode_constants<T> c;
  std::vector<T> elongation, delta_sb, theta_t, shear_force, bending_force, L;
  std::vector<dbm::pseudo_mode_openings<T>> openings;
  std::vector<dbm::mixed_mode_state<T>> mixed;

  inputs() {
    const dbm::beam_section<T> s{T(3.6e-3), T(1.08e-3), T(189.5e9), T(0.3), T(9.5e-6)};
    c = dbm::make_pseudo_mode_constants(s, dbm::make_damage_parameters(T(50), T(8e-5), T(8)));
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0, 1);
    const double de = double(c.delta_e_I);
    for (int i = 0; i < batch; ++i) {
      elongation.push_back(T(de * (4 * u(rng) - 1)));  // compression to past the peak
      delta_sb.push_back(T(de * 4 * u(rng) * u(rng)));
      theta_t.push_back(T(de / double(c.radius) * (u(rng) - 0.5)));
      shear_force.push_back(T(u(rng)));
      bending_force.push_back(T(u(rng)));
      L.push_back(T(3.6e-3 + de * (2 * u(rng) - 1)));
      openings.push_back(dbm::pseudo_modes(c, elongation.back(), delta_sb.back(), theta_t.back(),
                                           shear_force.back(), bending_force.back()));
      mixed.push_back(dbm::mixed_mode(c, openings.back()));
    }
  }
};

template <class T>
const inputs<T>& data() {
  static const inputs<T> d;
  return d;
}

template <class T>
void BM_pseudo_modes(benchmark::State& state) {
  const auto& d = data<T>();
  for (auto _ : state) {
    for (int i = 0; i < batch; ++i) {
      auto o = dbm::pseudo_modes(d.c, d.elongation[i], d.delta_sb[i], d.theta_t[i],
                                 d.shear_force[i], d.bending_force[i]);
      benchmark::DoNotOptimize(o);
    }
  }
  set_ns_per_eval(state);
}

template <class T>
void BM_mixed_mode(benchmark::State& state) {
  const auto& d = data<T>();
  for (auto _ : state) {
    for (int i = 0; i < batch; ++i) {
      auto m = dbm::mixed_mode(d.c, d.openings[i]);
      benchmark::DoNotOptimize(m);
    }
  }
  set_ns_per_eval(state);
}

template <class T>
void BM_update_damage(benchmark::State& state) {
  const auto& d = data<T>();
  std::vector<dbm::damage_state<T>> st(batch);
  for (auto _ : state) {
    for (int i = 0; i < batch; ++i) st[i] = dbm::update_damage(st[i], d.mixed[i]);
    benchmark::DoNotOptimize(st.data());
    benchmark::ClobberMemory();
  }
  set_ns_per_eval(state);
}

template <class T>
void BM_closure(benchmark::State& state) {
  const auto& d = data<T>();
  dbm::damage_state<T> st;
  st.one_minus_D = T(0.4);
  for (auto _ : state) {
    for (int i = 0; i < batch; ++i) {
      auto c = dbm::closure(st, T(189.5e9), T(9.5e-6), T(3.6e-3), d.L[i]);
      benchmark::DoNotOptimize(c);
    }
  }
  set_ns_per_eval(state);
}

template <class T>
void BM_damage_chain(benchmark::State& state) {
  // pseudo modes -> mixed mode -> damage law, the per-beam damage part without
  // the beam kinematics.
  const auto& d = data<T>();
  std::vector<dbm::damage_state<T>> st(batch);
  for (auto _ : state) {
    for (int i = 0; i < batch; ++i) {
      const auto o = dbm::pseudo_modes(d.c, d.elongation[i], d.delta_sb[i], d.theta_t[i],
                                       d.shear_force[i], d.bending_force[i]);
      st[i] = dbm::update_damage(st[i], dbm::mixed_mode(d.c, o));
    }
    benchmark::DoNotOptimize(st.data());
    benchmark::ClobberMemory();
  }
  set_ns_per_eval(state);
}

}  // namespace

BENCHMARK_TEMPLATE(BM_pseudo_modes, float);
BENCHMARK_TEMPLATE(BM_pseudo_modes, double);
BENCHMARK_TEMPLATE(BM_mixed_mode, float);
BENCHMARK_TEMPLATE(BM_mixed_mode, double);
BENCHMARK_TEMPLATE(BM_update_damage, float);
BENCHMARK_TEMPLATE(BM_update_damage, double);
BENCHMARK_TEMPLATE(BM_closure, float);
BENCHMARK_TEMPLATE(BM_closure, double);
BENCHMARK_TEMPLATE(BM_damage_chain, float);
BENCHMARK_TEMPLATE(BM_damage_chain, double);

BENCHMARK_MAIN();
