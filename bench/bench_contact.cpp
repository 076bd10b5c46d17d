// One integrator step of the packed-sphere cylinder (5700 elements, docs/lattice.md:
// r_mu 0.6, E_mu 189.5 GPa), shortened at its ends, with the contacts of
// unbonded elements off and on (integrator::enable_contacts, default options);
// 1 and 2 threads, the full model in double.  Counters as bench_lattice's:
// ns_per_element and ns_per_beam, real time per step over the element or beam
// count; candidate pairs in the Verlet list and list rebuilds per step.
#include <dbm/lattice.hpp>
#include <dbm/lattice/specimen.hpp>

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace {

namespace lt = dbm::lattice;

const lt::specimen& packed_cylinder(int elements) {
  static std::map<int, std::unique_ptr<lt::specimen>> cache;
  auto& s = cache[elements];
  if (!s) {
    lt::specimen_options o;
    o.seed = 1;
    o.elements = elements;
    o.lattice = lt::lattice_kind::packed_spheres;
    o.r_mu = 0.6;
    s = std::make_unique<lt::specimen>(lt::build_specimen(lt::cylinder{0.035, 0.070}, o));
  }
  return *s;
}

void set_threads(int n) {
#if defined(_OPENMP)
  omp_set_num_threads(n);
#else
  (void)n;
#endif
}

template <bool Contacts>
void BM_step_contacts(benchmark::State& state) {
  const int elements = int(state.range(0)), threads = int(state.range(1));
  set_threads(threads);
  const lt::specimen& s = packed_cylinder(elements);
  lt::material m{189.5e9, 0.3, dbm::make_damage_parameters(50.0, 8e-5, 8.0)};
  m.snap_back = lt::snap_back_policy::raise_energy;
  lt::integrator<double> lat(s, m, 0.1);
  if constexpr (Contacts) lat.enable_contacts();
  std::vector<int> bottom, top;
  for (int i = 0; i < s.element_count(); ++i) {
    if (s.position[i].z() < s.min_distance) bottom.push_back(i);
    else if (s.position[i].z() > 0.070 - s.min_distance) top.push_back(i);
  }
  lat.impose_velocity(lat.add_group("bottom", bottom), lt::dof::z, +0.8e-3);
  lat.impose_velocity(lat.add_group("top", top), lt::dof::z, -0.8e-3);
  lat.run(10);
  const long rebuilds_before = Contacts ? lat.contacts()->rebuilds() : 0;
  for (auto _ : state) {
    lat.step();
    benchmark::ClobberMemory();
  }
  using C = benchmark::Counter;
  const double per = double(state.iterations()) * 1e-9;
  state.counters["ns_per_element"] = C(double(lat.element_count()) * per, C::kIsRate | C::kInvert);
  state.counters["ns_per_beam"] = C(double(lat.beam_count()) * per, C::kIsRate | C::kInvert);
  state.counters["elements"] = double(lat.element_count());
  state.counters["beams"] = double(lat.beam_count());
  state.counters["dt_crit"] = double(lat.dt_crit());
  if constexpr (Contacts) {
    state.counters["candidate_pairs"] = double(lat.contacts()->pairs().size());
    state.counters["rebuilds_per_step"] =
        double(lat.contacts()->rebuilds() - rebuilds_before) / double(std::max<long>(1, long(state.iterations())));
  }
  set_threads(2);
}

void sizes_threads(benchmark::internal::Benchmark* b) {
  for (int t : {1, 2}) b->Args({5700, t});
  b->ArgNames({"elements", "threads"})->UseRealTime()->Unit(benchmark::kMicrosecond);
}

}  // namespace

BENCHMARK_TEMPLATE(BM_step_contacts, false)->Name("BM_step_contacts<off>")->Apply(sizes_threads);
BENCHMARK_TEMPLATE(BM_step_contacts, true)->Name("BM_step_contacts<on>")->Apply(sizes_threads);

BENCHMARK_MAIN();
