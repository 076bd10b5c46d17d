// Cost of the curvilinear-excess rules (docs/model.md section 3): ns per
// evaluation of dbm::curvilinear_excess<Rule, T> for every rule, T = float and
// double.  The error half of the table is bench/curvilinear_accuracy.cpp; both
// are combined into docs/accuracy-cost.md by scripts/accuracy_cost_curvilinear.py.
//
// Each benchmark iteration evaluates a block of kInputs pre-generated beams
// (random chord lengths, random end slopes of random sign and log-uniform
// magnitude in the range where beams live and break), so neither constant
// folding nor the branch predictor sees a repeated input.  The evaluations are
// independent, as in a per-beam loop, so the figure is a throughput.
// `ns_per_eval` is CPU time divided by the number of evaluations.
//
// Names: curvilinear/<rule>/<scalar>, plus curvilinear/baseline_load/<scalar>
// (load the inputs and sum them, no rule) to show the harness overhead.
// Run with --benchmark_format=json for machine-readable output.

#include <dbm/curvilinear.hpp>
#if defined(DBM_BENCH_HAVE_GSL)
#include <dbm/gsl/curvilinear_adaptive.hpp>
#endif

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

constexpr std::size_t kInputs = 1024;

template <class T>
struct beam_input {
  T L;
  dbm::end_slopes<T> slopes;
};

/// kInputs beams: L in [0.5, 2] mm (SI), each slope of random sign and
/// magnitude log-uniform in [1e-4, 0.1] rad.  Fixed seed: every run and every
/// rule sees the same inputs.
template <class T>
const std::vector<beam_input<T>>& inputs() {
  static const std::vector<beam_input<T>> data = [] {
    std::mt19937_64 gen(0x5eed'c0de'2024ULL);
    std::uniform_real_distribution<double> length(0.5e-3, 2e-3);
    std::uniform_real_distribution<double> log_magnitude(-4.0, -1.0);
    std::bernoulli_distribution negative(0.5);
    auto slope = [&] {
      const double m = std::pow(10.0, log_magnitude(gen));
      return static_cast<T>(negative(gen) ? -m : m);
    };
    std::vector<beam_input<T>> v(kInputs);
    for (auto& b : v) {
      b.L = static_cast<T>(length(gen));
      b.slopes.a_y = slope();
      b.slopes.b_y = slope();
      b.slopes.a_z = slope();
      b.slopes.b_z = slope();
    }
    return v;
  }();
  return data;
}

void set_counters(benchmark::State& state) {
  const double evals = static_cast<double>(state.iterations()) * static_cast<double>(kInputs);
  // kIsRate divides by the CPU time in seconds, kInvert turns it into
  // seconds per unit: scale the unit to 1e-9 evaluations to read ns/eval.
  state.counters["ns_per_eval"] =
      benchmark::Counter(evals * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(static_cast<std::int64_t>(evals));
}

template <class Rule, class T>
void BM_curvilinear(benchmark::State& state) {
  const auto& in = inputs<T>();
  for (auto _ : state) {
    for (const auto& b : in) {
      T r = dbm::curvilinear_excess<Rule>(b.L, b.slopes);
      benchmark::DoNotOptimize(r);
    }
  }
  set_counters(state);
}

/// The loop above without the rule: loads, a few adds, DoNotOptimize.
template <class T>
void BM_baseline_load(benchmark::State& state) {
  const auto& in = inputs<T>();
  for (auto _ : state) {
    for (const auto& b : in) {
      T r = b.L + b.slopes.a_y + b.slopes.b_y + b.slopes.a_z + b.slopes.b_z;
      benchmark::DoNotOptimize(r);
    }
  }
  set_counters(state);
}

template <class T>
const char* scalar_name();
template <>
const char* scalar_name<float>() { return "float"; }
template <>
const char* scalar_name<double>() { return "double"; }

template <class Rule, class T>
void register_rule(const std::string& name) {
  benchmark::RegisterBenchmark(("curvilinear/" + name + "/" + scalar_name<T>()).c_str(),
                               &BM_curvilinear<Rule, T>);
}

template <class T, int... N>
void register_gauss_legendre(std::integer_sequence<int, N...>) {
  (register_rule<dbm::curvilinear::gauss_legendre<N + 1>, T>("gauss_legendre_" +
                                                             std::to_string(N + 1)),
   ...);
}

template <class T>
void register_all() {
  benchmark::RegisterBenchmark(
      (std::string("curvilinear/baseline_load/") + scalar_name<T>()).c_str(),
      &BM_baseline_load<T>);
  register_rule<dbm::curvilinear::second_order, T>("second_order");
  register_gauss_legendre<T>(std::make_integer_sequence<int, 8>{});
#if defined(DBM_BENCH_HAVE_GSL)
  register_rule<dbm::curvilinear::gsl_adaptive, T>("gsl_adaptive");
#endif
}

}  // namespace

int main(int argc, char** argv) {
  register_all<float>();
  register_all<double>();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
