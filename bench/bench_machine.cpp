// What the machine gives the beam loop: its clock and its floating-point
// multiply throughput, so that a loop's ns per beam can be read as cycles per
// beam and set against the multiplies the compiled loop issues
// (scripts/loop_mix.py, docs/performance.md "What bounds the beam loop, counted").
// Wall time, not CPU time: run it on an idle machine.
//
//   BM_clock: a chain of dependent 64-bit integer additions (one cycle each on
//             every x86-64 core of the last decade): `ghz` = additions per ns,
//             the clock the core ran at while the benchmark ran.
//   BM_throughput<W, op>: 12 independent chains of W-lane double FMAs,
//             divisions or square roots (more chains than latency x pipes on
//             current cores, so the pipes, not the chains, bound it):
//             `per_cycle` = vector operations per cycle, with the clock
//             measured just before.
// x86-64 only (inline assembly, intrinsics); elsewhere the program has no
// benchmarks.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>

#if defined(__x86_64__)
#include <immintrin.h>

namespace {

// Additions per nanosecond of a dependent chain, timed over `rounds` x 1e6 adds.
double adds_per_ns(int rounds) {
  std::uint64_t x = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < rounds; ++r) {
    for (int k = 0; k < 100000; ++k) {
      // ten dependent adds per iteration; the loop's own counter runs beside them
      asm volatile(
          "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
          "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0"
          : "+r"(x));
    }
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  benchmark::DoNotOptimize(x);
  return 1e6 * rounds / ns;
}

void BM_clock(benchmark::State& state) {
  double ghz = 0;
  for (auto _ : state) ghz = adds_per_ns(20);
  state.counters["ghz"] = ghz;
}
BENCHMARK(BM_clock)->Unit(benchmark::kMillisecond);

enum class op { fma, div, sqrt };

// One vector width's operations: V, set1 and apply<op>(a, b, c), the chain's step.
template <int Lanes>
struct lanes;
#if defined(__AVX512F__)
template <>
struct lanes<8> {
  using V = __m512d;
  static V set1(double v) { return _mm512_set1_pd(v); }
  template <op Op>
  static V apply(V a, V b, V c) {
    if constexpr (Op == op::fma) return _mm512_fmadd_pd(a, b, c);
    if constexpr (Op == op::div) return _mm512_div_pd(a, b);
    // sqrt of (a + c) keeps each chain dependent and its value near 1 (the masked
    // form with every lane set: GCC 12's _mm512_sqrt_pd warns on its own undefined source)
    if constexpr (Op == op::sqrt) return _mm512_mask_sqrt_pd(a, 0xFF, _mm512_add_pd(a, c));
  }
};
#endif
#if defined(__FMA__)
template <>
struct lanes<4> {
  using V = __m256d;
  static V set1(double v) { return _mm256_set1_pd(v); }
  template <op Op>
  static V apply(V a, V b, V c) {
    if constexpr (Op == op::fma) return _mm256_fmadd_pd(a, b, c);
    if constexpr (Op == op::div) return _mm256_div_pd(a, b);
    if constexpr (Op == op::sqrt) return _mm256_sqrt_pd(_mm256_add_pd(a, c));
  }
};
#endif

// Vector operations per ns of 12 independent chains a[i] = op(a[i], b, c): more
// chains than latency x pipes, so the pipes bound it.
template <int Lanes, op Op>
double ops_per_ns(int n) {
  using L = lanes<Lanes>;
  typename L::V a[12];
  for (int i = 0; i < 12; ++i) a[i] = L::set1(1.0 + 1e-9 * i);
  const auto b = L::set1(0.999999999), c = L::set1(1e-12);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < 12; ++i) a[i] = L::template apply<Op>(a[i], b, c);
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  for (int i = 0; i < 12; ++i) benchmark::DoNotOptimize(a[i]);
  return 12.0 * n / ns;
}

template <int Lanes, op Op>
void BM_throughput(benchmark::State& state) {
  double per_ns = 0;
  const double ghz = adds_per_ns(20);
  for (auto _ : state) per_ns = ops_per_ns<Lanes, Op>(Op == op::fma ? 2000000 : 200000);
  state.counters["ghz"] = ghz;
  state.counters["per_cycle"] = per_ns / ghz;
}
#if defined(__AVX512F__)
BENCHMARK_TEMPLATE(BM_throughput, 8, op::fma)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_throughput, 8, op::div)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_throughput, 8, op::sqrt)->Unit(benchmark::kMillisecond);
#endif
#if defined(__FMA__)
BENCHMARK_TEMPLATE(BM_throughput, 4, op::fma)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_throughput, 4, op::div)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_throughput, 4, op::sqrt)->Unit(benchmark::kMillisecond);
#endif

}  // namespace
#endif

BENCHMARK_MAIN();
