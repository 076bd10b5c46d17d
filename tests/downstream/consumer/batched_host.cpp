// A second foreign host, laid out as many DEM codes are: one array of element
// records (position x, y, z then quaternion w, x, y, z: w first), positions in
// double 1 km from the origin, beams in float, the batched loop and the
// thread-safe gather of its loads.  Run against the same lattice in double
// everywhere: the float beams must follow it to float's precision, which they
// could not with float positions (1e3 m is rounded to 6e-5 m, above the
// elongations that damage these beams).  Exit status 0 when they agree.
#include <dbm/beam_loads.hpp>
#include <dbm/dbm.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

struct record {
  double x[3];
  double q[4];  // w, x, y, z
};

template <class T>
struct host {
  std::vector<record> e;
  dbm::beam_arrays<T> beams;
  dbm::beam_load_arrays<T> loads;
  dbm::element_ends ends;
  std::vector<double> force, torque;

  explicit host(int n) {
    // A chain of n elements along x, 1 mm apart, at x = 1000 m.
    for (int k = 0; k < n; ++k) e.push_back(record{{1000.0 + 1e-3 * k, 0.5, -0.25}, {1, 0, 0, 0}});
    const auto params = dbm::make_damage_parameters<T>(60.0, 1e-4, 5.0);
    for (int k = 0; k + 1 < n; ++k) {
      auto state = [&](int i) {
        // Set-up in T, from the host's double positions relative to the first element.
        const Eigen::Matrix<T, 3, 1> x(T(e[i].x[0] - e[0].x[0]), T(e[i].x[1] - e[0].x[1]), T(e[i].x[2] - e[0].x[2]));
        return dbm::element_state<T>{x, Eigen::Quaternion<T>(T(e[i].q[0]), T(e[i].q[1]), T(e[i].q[2]), T(e[i].q[3]))};
      };
      beams.push_back(dbm::make_damaging_beam(k, k + 1, state(k), state(k + 1), 30e9, 0.2, 3e-4, 4e-7, params));
    }
    loads.resize(beams.size());
    ends = dbm::make_element_ends(beams, n);
    force.assign(3 * std::size_t(n), 0.0), torque.assign(3 * std::size_t(n), 0.0);
  }
  void step() {
    const dbm::element_arrays<double> view{&e[0].x[0], &e[0].q[0], 7, 7, dbm::quaternion_order::wxyz};
    dbm::update_beams(beams, 0, beams.size(), view, loads);
    for (auto& f : force) f = 0;
    for (auto& t : torque) t = 0;
    const int n = int(e.size());
    for (int i = 0; i < n; ++i) dbm::gather_loads(ends, i, i + 1, loads, force.data(), torque.data());
  }
};

int main() {
  const int n = 8;
  host<float> f(n);
  host<double> d(n);
  int bad = 0;
  for (int s = 0; s < 60; ++s) {
    for (auto* h : {&f.e, &d.e}) (*h)[n - 1].x[0] += 6e-9;  // the last element pulled: 6 nm per step, 3.6 x delta_e in all
    f.step(), d.step();
  }
  double sum = 0, scale = 0;
  for (int i = 0; i < n; ++i) sum += f.force[3 * std::size_t(i)], scale += std::abs(f.force[3 * std::size_t(i)]);
  if (!(std::abs(sum) <= 1e-5 * scale)) ++bad, std::printf("forces do not balance: %g of %g\n", sum, scale);
  double worst = 0;
  for (std::size_t b = 0; b < f.beams.size(); ++b)
    worst = std::fmax(worst, std::abs(double(f.beams.one_minus_D[b]) - d.beams.one_minus_D[b]));
  const double D_end = 1 - d.beams.one_minus_D[std::size_t(n - 2)];  // the stretched beam
  if (!(D_end > 0.01)) ++bad, std::printf("the chain did not damage: D = %g\n", D_end);
  if (!(worst < 1e-3)) ++bad, std::printf("float beams differ from double by %g in 1 - D\n", worst);
  std::printf("batched host: D = %.4f (double), largest float - double difference in 1 - D %.2e\n", D_end, worst);
  return bad == 0 ? 0 : 1;
}
