// One integrator step of the packed-sphere cylinder (5700 elements, docs/lattice.md:
// r_mu 0.6, E_mu 189.5 GPa), shortened at its ends, with the contacts of
// unbonded elements off and on (integrator::enable_contacts, default options);
// 1 and 2 threads, the full model in double.  Two states: rising (the first
// steps, no pair closed: what a tension lattice pays) and past the compressive
// peak (set up by shortening at 0.25 m/s until the stress has fallen to 0.8 of
// its peak: cracked parts moving, pairs closing, the list rebuilt).  Counters as
// bench_lattice's: ns_per_element and ns_per_beam, real time per step over the
// element or beam count; candidate pairs in the Verlet list, list rebuilds per
// step, the pairs in contact.
#include <dbm/lattice.hpp>
#include <dbm/lattice/specimen.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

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

struct compressed_cylinder {
  lt::integrator<double> lat;
  int top = 0, bottom = 0;
  compressed_cylinder(const lt::specimen& s, bool contacts, double end_speed)
      : lat(s, material(), 0.1) {
    if (contacts) lat.enable_contacts();
    std::vector<int> b, t;
    for (int i = 0; i < s.element_count(); ++i) {
      if (s.position[i].z() < s.min_distance) b.push_back(i);
      else if (s.position[i].z() > 0.070 - s.min_distance) t.push_back(i);
    }
    bottom = lat.add_group("bottom", b);
    top = lat.add_group("top", t);
    lat.impose_velocity(bottom, lt::dof::z, +end_speed);
    lat.impose_velocity(top, lt::dof::z, -end_speed);
  }
  static lt::material material() {
    lt::material m{189.5e9, 0.3, dbm::make_damage_parameters(50.0, 8e-5, 8.0)};
    m.snap_back = lt::snap_back_policy::raise_energy;
    return m;
  }
  double compressive_force() { return 0.5 * (lat.reaction(bottom)[2] - lat.reaction(top)[2]); }
  // Steps until the compressive force has fallen to `fraction` of its peak.
  void run_past_peak(double fraction) {
    double peak = 0;
    for (long k = 0; k < 2000000; k += 50) {
      lat.run(50);
      const double f = compressive_force();
      peak = std::max(peak, f);
      if (peak > 0 && f < fraction * peak) return;
    }
  }
};

template <bool Contacts, bool PastPeak>
compressed_cylinder& cylinder(int elements) {
  static std::map<int, std::unique_ptr<compressed_cylinder>> cache;
  auto& c = cache[elements];
  if (!c) {
    c = std::make_unique<compressed_cylinder>(packed_cylinder(elements), Contacts, PastPeak ? 0.125 : 0.8e-3);
    if (PastPeak) c->run_past_peak(0.8);
    else c->lat.run(10);
  }
  return *c;
}

template <bool Contacts, bool PastPeak>
void BM_step_contacts(benchmark::State& state) {
  const int elements = int(state.range(0)), threads = int(state.range(1));
  set_threads(2);
  compressed_cylinder& c = cylinder<Contacts, PastPeak>(elements);
  set_threads(threads);
  auto& lat = c.lat;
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
    state.counters["pairs_in_contact"] = double(lat.contacts()->stats(lat.positions()).count);
  }
  set_threads(2);
}

void sizes_threads(benchmark::internal::Benchmark* b) {
  for (int t : {1, 2}) b->Args({5700, t});
  b->ArgNames({"elements", "threads"})->UseRealTime()->Unit(benchmark::kMicrosecond);
}

}  // namespace

BENCHMARK_TEMPLATE(BM_step_contacts, false, false)->Name("BM_step_contacts<off>")->Apply(sizes_threads);
BENCHMARK_TEMPLATE(BM_step_contacts, true, false)->Name("BM_step_contacts<on>")->Apply(sizes_threads);
BENCHMARK_TEMPLATE(BM_step_contacts, false, true)->Name("BM_step_contacts_past_peak<off>")->Apply(sizes_threads);
BENCHMARK_TEMPLATE(BM_step_contacts, true, true)->Name("BM_step_contacts_past_peak<on>")->Apply(sizes_threads);

BENCHMARK_MAIN();
