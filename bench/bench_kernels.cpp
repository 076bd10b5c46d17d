// ns per evaluation of the per-beam damage kernels (pseudo modes, mixed mode,
// damage law, closure) and ns per beam of the whole per-beam update for every
// effect combination and curvilinear rule, float and double, over varied inputs.
//
// Each benchmark iteration runs the kernel over a batch of pre-generated inputs
// (random mixities, openings from zero to past the cut-off) so that neither
// constant folding nor a single well-predicted branch can flatter it.  The
// counter ns_per_eval is CPU time per kernel evaluation.
#include <dbm/beam_arrays.hpp>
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

// The whole per-beam update (paper 2.5) over a batch of beams in varied states:
// about half elastic, half softening, none broken, so that the work per update
// is the same at every iteration (the damage reached in the first pass is kept).
template <class T>
struct beam_batch {
  std::vector<dbm::damaging_beam<T>> beams;
  std::vector<dbm::element_state<T>> e1, e2;
  beam_batch() {
    using V = Eigen::Matrix<T, 3, 1>;
    using Q = Eigen::Quaternion<T>;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    const auto params = dbm::make_damage_parameters(T(50), T(8e-5), T(8));
    for (int i = 0; i < batch; ++i) {
      const V axis = V(T(u(rng)), T(u(rng)), T(u(rng))).normalized();
      const dbm::element_state<T> a{V(T(u(rng)), T(u(rng)), T(u(rng))) * T(0.03),
                                    Q(Eigen::AngleAxis<T>(T(3 * u(rng)), axis))};
      const dbm::element_state<T> b{a.position + T(3.6e-3) * axis,
                                    Q(Eigen::AngleAxis<T>(T(3 * u(rng)), axis.unitOrthogonal()))};
      beams.push_back(dbm::make_damaging_beam(0, 1, a, b, T(189.5e9), T(0.3), T(1.08e-3),
                                              T(9.5e-6), params));
      // Deform: elongation up to ~6 elastic limits (compression too), twist and bend.
      const T de = beams.back().modes.delta_e_I;
      dbm::element_state<T> bb = b;
      bb.position += axis * (de * T(6 * u(rng) + 1.5));
      bb.orientation = Q(Eigen::AngleAxis<T>(T(2e-4 * u(rng)), axis)) *
                       Q(Eigen::AngleAxis<T>(T(2e-3 * u(rng)), axis.unitOrthogonal())) * b.orientation;
      e1.push_back(a);
      e2.push_back(bb);
    }
  }
};

template <class T>
beam_batch<T>& beam_data() {
  static beam_batch<T> d;
  return d;
}

template <class T, class Model>
void BM_update_beam(benchmark::State& state) {
  auto& d = beam_data<T>();
  auto beams = d.beams;
  for (int i = 0; i < batch; ++i) dbm::update_beam<Model>(beams[i], d.e1[i], d.e2[i]);  // first pass
  for (auto _ : state) {
    for (int i = 0; i < batch; ++i) {
      const auto r = dbm::update_beam<Model>(beams[i], d.e1[i], d.e2[i]);
      benchmark::DoNotOptimize(r.loads);
    }
  }
  int broken = 0, softening = 0;
  for (const auto& b : beams) broken += b.damage.broken, softening += b.damage.one_minus_D < T(1);
  state.counters["softening_share"] = double(softening) / batch;
  state.counters["broken_share"] = double(broken) / batch;
  state.counters["ns_per_beam"] = benchmark::Counter(
      double(batch) * double(state.iterations()) * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The same batch through update_beams (beam_arrays.hpp): one call over the
// whole batch, element states as flat arrays (element 2k and 2k+1 per beam).
template <class T, class Model>
void BM_update_beams(benchmark::State& state) {
  auto& d = beam_data<T>();
  dbm::beam_arrays<T> arrays;
  std::vector<T> X(6 * batch), Q(8 * batch);
  for (int i = 0; i < batch; ++i) {
    auto b = d.beams[i];
    b.bond.i = 2 * i, b.bond.j = 2 * i + 1;
    arrays.push_back(b);
    for (int c = 0; c < 3; ++c) X[6 * i + c] = d.e1[i].position[c], X[6 * i + 3 + c] = d.e2[i].position[c];
    for (int c = 0; c < 4; ++c)
      Q[8 * i + c] = d.e1[i].orientation.coeffs()[c], Q[8 * i + 4 + c] = d.e2[i].orientation.coeffs()[c];
  }
  dbm::beam_load_arrays<T> out;
  out.resize(batch);
  dbm::update_beams<Model>(arrays, 0, batch, X.data(), Q.data(), out);  // first pass
  for (auto _ : state) {
    dbm::update_beams<Model>(arrays, 0, batch, X.data(), Q.data(), out);
    benchmark::DoNotOptimize(out.fx.data());
    benchmark::ClobberMemory();
  }
  int broken = 0, softening = 0;
  for (int i = 0; i < batch; ++i) broken += arrays.broken[i] != T(0), softening += arrays.one_minus_D[i] < T(1);
  state.counters["softening_share"] = double(softening) / batch;
  state.counters["broken_share"] = double(broken) / batch;
  state.counters["ns_per_beam"] = benchmark::Counter(
      double(batch) * double(state.iterations()) * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// update_beam's cheapest path, one beam at a time: every beam undamaged and far
// below its elastic limit (one_beam_step's first branch: no law, no openings
// once the caller reads only the loads), kept as the kernel's structs
// (kernel_constants, formed once), elements in an array and the loads added to
// per-element force and torque arrays as a host's loop does.  The floor of
// what one beam costs through update_beam; also the program to count its
// instructions (docs/performance.md, "update_beam: the floor of one beam").
template <class T>
struct kernel_beam {
  dbm::beam_constants<T> c;
  dbm::beam_state<T> s;
};
// One pass, in a function of its own so that a profiler can count it
// (callgrind: its inclusive instructions over its calls and the batch).
template <class T>
[[gnu::noinline]] void far_pass(std::vector<kernel_beam<T>>& beams, const std::vector<dbm::element_state<T>>& e,
                                std::vector<Eigen::Matrix<T, 3, 1>>& force, std::vector<Eigen::Matrix<T, 3, 1>>& torque) {
  for (std::size_t i = 0; i < beams.size(); ++i) {
    const auto l = dbm::update_beam<dbm::model<>>(beams[i].c, beams[i].s, e[2 * i], e[2 * i + 1]).loads;
    force[2 * i] += l.force_1, torque[2 * i] += l.moment_1;
    force[2 * i + 1] += l.force_2, torque[2 * i + 1] += l.moment_2;
  }
}
template <class T>
void BM_update_beam_far(benchmark::State& state) {
  using V = Eigen::Matrix<T, 3, 1>;
  using Q = Eigen::Quaternion<T>;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto params = dbm::make_damage_parameters(T(50), T(8e-5), T(8));
  std::vector<dbm::element_state<T>> e(2 * batch);
  std::vector<kernel_beam<T>> beams;
  for (int i = 0; i < batch; ++i) {
    const V axis = V(T(u(rng)), T(u(rng)), T(u(rng))).normalized();
    e[2 * i] = {V(T(u(rng)), T(u(rng)), T(u(rng))) * T(0.03), Q(Eigen::AngleAxis<T>(T(3 * u(rng)), axis))};
    e[2 * i + 1] = {e[2 * i].position + T(3.6e-3) * axis,
                    Q(Eigen::AngleAxis<T>(T(3 * u(rng)), axis.unitOrthogonal()))};
    const auto b = dbm::make_damaging_beam(2 * i, 2 * i + 1, e[2 * i], e[2 * i + 1], T(189.5e9), T(0.3),
                                           T(1.08e-3), T(9.5e-6), params);
    beams.push_back({dbm::kernel_constants(b), dbm::kernel_state(b)});
    // A tenth of the elastic limit in elongation, small bending and twist.
    const T de = b.modes.delta_e_I;
    e[2 * i + 1].position += axis * (de * T(0.1 * u(rng)));
    e[2 * i + 1].orientation = Q(Eigen::AngleAxis<T>(T(1e-6 * u(rng)), axis)) *
                               Q(Eigen::AngleAxis<T>(T(1e-5 * u(rng)), axis.unitOrthogonal())) *
                               e[2 * i + 1].orientation;
  }
  long far = 0;
  for (std::size_t i = 0; i < beams.size(); ++i) {
    const auto& b = beams[i];
    const auto& e1 = e[2 * i];
    const auto& e2 = e[2 * i + 1];
    const auto k = dbm::detail::kinematics_of(b.c, e1.position.data(), e1.orientation.coeffs().data(),
                                              e2.position.data(), e2.orientation.coeffs().data());
    far += dbm::detail::far_below_elastic_limit<dbm::model<>>(b.c, b.s, k, dbm::detail::one_beam_margin<T>());
  }
  std::vector<V> force(e.size(), V::Zero()), torque(e.size(), V::Zero());
  for (auto _ : state) {
    far_pass(beams, e, force, torque);
    benchmark::DoNotOptimize(force.data());
    benchmark::DoNotOptimize(torque.data());
    benchmark::ClobberMemory();
  }
  state.counters["far_below_share"] = double(far) / batch;
  state.counters["ns_per_beam"] = benchmark::Counter(
      double(batch) * double(state.iterations()) * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

namespace fx = dbm::effect;
template <unsigned E, class R = dbm::curvilinear::default_rule>
using M = dbm::model<E, R>;

}  // namespace

// Every effect combination (default curvilinear rule), float and double, and
// the full model with the energy-conjugate law (docs/model.md section 4.1) and
// with friction (section 7.1; mu 0 on these beams: the same work, branch-free).
#define DBM_BENCH_MODEL(T, E)                                                        \
  BENCHMARK_TEMPLATE(BM_update_beam, T, M<E>)->Name("BM_update_beam<" #T ", " #E ">"); \
  BENCHMARK_TEMPLATE(BM_update_beams, T, M<E>)->Name("BM_update_beams<" #T ", " #E ">");
#define DBM_BENCH_ALL_EFFECTS(T)                                                        \
  DBM_BENCH_MODEL(T, fx::none)                                                          \
  DBM_BENCH_MODEL(T, fx::damage)                                                        \
  DBM_BENCH_MODEL(T, fx::damage | fx::mode_II)                                          \
  DBM_BENCH_MODEL(T, fx::damage | fx::torsion)                                          \
  DBM_BENCH_MODEL(T, fx::damage | fx::closure)                                          \
  DBM_BENCH_MODEL(T, fx::damage | fx::mode_II | fx::torsion)                            \
  DBM_BENCH_MODEL(T, fx::damage | fx::mode_II | fx::closure)                            \
  DBM_BENCH_MODEL(T, fx::damage | fx::torsion | fx::closure)                            \
  DBM_BENCH_MODEL(T, fx::all)                                                           \
  DBM_BENCH_MODEL(T, fx::all | fx::energy_conjugate)                                    \
  DBM_BENCH_MODEL(T, fx::all | fx::friction)
DBM_BENCH_ALL_EFFECTS(float)
DBM_BENCH_ALL_EFFECTS(double)

// The full model with each curvilinear rule.
#define DBM_BENCH_RULE(T, R)                                          \
  BENCHMARK_TEMPLATE(BM_update_beam, T, M<fx::all, dbm::curvilinear::R>) \
      ->Name("BM_update_beam<" #T ", all, " #R ">");
#define DBM_BENCH_ALL_RULES(T)                                                           \
  DBM_BENCH_RULE(T, second_order) DBM_BENCH_RULE(T, gauss_legendre<2>)                   \
  DBM_BENCH_RULE(T, gauss_legendre<3>) DBM_BENCH_RULE(T, gauss_legendre<4>)              \
  DBM_BENCH_RULE(T, gauss_legendre<5>) DBM_BENCH_RULE(T, gauss_legendre<8>)
DBM_BENCH_ALL_RULES(float)
DBM_BENCH_ALL_RULES(double)

BENCHMARK_TEMPLATE(BM_pseudo_modes, float);
BENCHMARK_TEMPLATE(BM_pseudo_modes, double);
BENCHMARK_TEMPLATE(BM_update_beam_far, float);
BENCHMARK_TEMPLATE(BM_update_beam_far, double);
BENCHMARK_TEMPLATE(BM_mixed_mode, float);
BENCHMARK_TEMPLATE(BM_mixed_mode, double);
BENCHMARK_TEMPLATE(BM_update_damage, float);
BENCHMARK_TEMPLATE(BM_update_damage, double);
BENCHMARK_TEMPLATE(BM_closure, float);
BENCHMARK_TEMPLATE(BM_closure, double);
BENCHMARK_TEMPLATE(BM_damage_chain, float);
BENCHMARK_TEMPLATE(BM_damage_chain, double);

BENCHMARK_MAIN();
