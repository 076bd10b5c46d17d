// update_beams() on arrays against update_beam() one beam at a time: the same
// loads, damage, broken flags and dissipated energies along loading histories
// that take beams from elastic through softening to rupture, for every effect
// combination and two curvilinear rules, in float and double.
#include <dbm/beam_arrays.hpp>

#include "support.hpp"

#include <algorithm>
#include <random>
#include <vector>

namespace {

namespace fx = dbm::effect;

template <class T>
struct history {
  std::vector<dbm::damaging_beam<T>> beams;
  std::vector<dbm::element_state<T>> start;           // element 2k, 2k+1 at rest
  std::vector<Eigen::Matrix<T, 3, 1>> stretch;        // per-step motion of element 2k+1
  std::vector<Eigen::Quaternion<T>> turn1, turn2;     // per-step rotations of both

  explicit history(int n) {
    using V = Eigen::Matrix<T, 3, 1>;
    using Q = Eigen::Quaternion<T>;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    const auto params = dbm::make_damage_parameters(T(50), T(8e-5), T(8));
    for (int k = 0; k < n; ++k) {
      const V axis = V(T(u(rng)), T(u(rng)), T(u(rng))).normalized();
      // Some pairs along -x exactly and along the axes: the frame's special cases.
      const V dir = k % 17 == 0 ? V(-1, 0, 0) : (k % 13 == 0 ? V(0, 0, 1) : axis);
      const dbm::element_state<T> a{V(T(u(rng)), T(u(rng)), T(u(rng))) * T(0.03),
                                    Q(Eigen::AngleAxis<T>(T(3 * u(rng)), axis))};
      const dbm::element_state<T> b{a.position + T(3.6e-3) * dir,
                                    Q(Eigen::AngleAxis<T>(T(3 * u(rng)), axis.unitOrthogonal()))};
      beams.push_back(dbm::make_damaging_beam(2 * k, 2 * k + 1, a, b, T(189.5e9), T(0.3),
                                              T(1.08e-3), T(9.5e-6), params));
      start.push_back(a);
      start.push_back(b);
      const T de = beams.back().modes.delta_e_I;
      // Tension or compression, with a transverse part, reaching ~20 elastic limits.
      const V side = dir.unitOrthogonal();
      stretch.push_back((dir * T(u(rng) + 0.3) + side * T(0.5 * u(rng))) * T(de));
      turn1.push_back(Q(Eigen::AngleAxis<T>(T(2e-4 * u(rng)), V(T(u(rng)), T(u(rng)), T(u(rng))).normalized())));
      turn2.push_back(Q(Eigen::AngleAxis<T>(T(2e-4 * u(rng)), dir)) *
                      Q(Eigen::AngleAxis<T>(T(2e-4 * u(rng)), side)));
    }
  }
};

template <class T, class Model>
void compare(const history<T>& h, double limit) {
  const int n = static_cast<int>(h.beams.size());
  std::vector<dbm::damaging_beam<T>> ref = h.beams;
  dbm::beam_arrays<T> arr;
  for (const auto& b : h.beams) arr.push_back(b);
  dbm::beam_load_arrays<T> out;
  out.resize(arr.size());
  std::vector<dbm::element_state<T>> e = h.start;
  std::vector<T> pos(3 * e.size()), quat(4 * e.size());
  int softening = 0, broken = 0, mismatched_breaks = 0;
  const double eps = std::numeric_limits<T>::epsilon();
  double worst[4] = {0, 0, 0, 0};
  std::vector<double> E_unit(n, 0.0);
  for (int step = 0; step < 24; ++step) {
    for (int k = 0; k < n; ++k) {
      e[2 * k + 1].position += h.stretch[k];
      e[2 * k].orientation = (h.turn1[k] * e[2 * k].orientation).normalized();
      e[2 * k + 1].orientation = (h.turn2[k] * e[2 * k + 1].orientation).normalized();
    }
    for (std::size_t i = 0; i < e.size(); ++i) {
      for (int c = 0; c < 3; ++c) pos[3 * i + c] = e[i].position[c];
      for (int c = 0; c < 4; ++c) quat[4 * i + c] = e[i].orientation.coeffs()[c];
    }
    dbm::update_beams<Model>(arr, 0, arr.size(), pos.data(), quat.data(), out);
    for (int k = 0; k < n; ++k) {
      const bool broke_before = ref[k].damage.broken;
      const auto r = dbm::update_beam<Model>(ref[k], e[2 * k], e[2 * k + 1]);
      if (ref[k].damage.broken != (arr.broken[k] != T(0))) {
        // A beam at the cut-off within rounding may break one step apart.
        ++mismatched_breaks;
        arr.set_state(k, ref[k]);
        continue;
      }
      if (broke_before) continue;  // compared while it holds (and at closure below)
      const Eigen::Matrix<T, 3, 1> F(out.fx[k], out.fy[k], out.fz[k]);
      const Eigen::Matrix<T, 3, 1> M1(out.m1x[k], out.m1y[k], out.m1z[k]);
      const Eigen::Matrix<T, 3, 1> M2(out.m2x[k], out.m2y[k], out.m2z[k]);
      // Units of the comparison: the loads of a rounding-size deformation
      // (elongation eps L0, rotations eps); for 1 - D the change a
      // rounding-size opening makes, eps L0 / delta_e_I (L - L0 cancels:
      // both kernels round L to eps L0, and 1 - D varies on the scale
      // delta_e); for the dissipated energies that change times the
      // undamaged energy, summed over the steps.
      const auto& p = ref[k].bond.props;
      const double EA_L0 = double(p.E0 * p.area() / p.L0), EI_L0 = double(p.E0 * p.second_moment() / p.L0);
      const double GJ_L0 = double(p.shear_modulus() * p.polar_moment() / p.L0);
      const double F_unit = eps * (EA_L0 * double(p.L0) + 12 * EI_L0 / double(p.L0)) +
                            eps * double(std::max(r.loads.force_1.norm(), T(0)));
      const double M_unit = eps * (6 * EI_L0 + GJ_L0) +
                            eps * double(std::max(r.loads.moment_1.norm(), r.loads.moment_2.norm()));
      const double D_unit = eps * double(p.L0 / ref[k].modes.delta_e_I);
      E_unit[k] += D_unit * double(r.undamaged_energy.total()) + eps * double(ref[k].dissipated_I + ref[k].dissipated_II);
      worst[0] = std::max(worst[0], double((F - r.loads.force_1).norm()) / F_unit);
      worst[1] = std::max(worst[1], double((M1 - r.loads.moment_1).norm()) / M_unit);
      worst[1] = std::max(worst[1], double((M2 - r.loads.moment_2).norm()) / M_unit);
      worst[2] = std::max(worst[2], std::fabs(double(arr.one_minus_D[k]) - double(ref[k].damage.one_minus_D)) / D_unit);
      worst[3] = std::max(worst[3], std::fabs(double(arr.dissipated_I[k]) - double(ref[k].dissipated_I)) / E_unit[k]);
      worst[3] = std::max(worst[3], std::fabs(double(arr.dissipated_II[k]) - double(ref[k].dissipated_II)) / E_unit[k]);
    }
  }
  for (int k = 0; k < n; ++k) {
    softening += ref[k].damage.one_minus_D < T(1) && !ref[k].damage.broken;
    broken += ref[k].damage.broken;
  }
  if constexpr (Model::damage) {
    CHECK(broken > n / 10);  // the histories do reach rupture...
    CHECK(softening + broken > n / 2);
  }
  CHECK(mismatched_breaks <= n / 1000);  // ...and break at the same step
  MESSAGE("worst differences in units: loads " << worst[0] << ", moments " << worst[1]
                                               << ", 1 - D " << worst[2] << ", dissipated " << worst[3]
                                               << "; breaks one step apart " << mismatched_breaks);
  CHECK(worst[0] <= limit);
  CHECK(worst[1] <= limit);
  CHECK(worst[2] <= limit);
  CHECK(worst[3] <= limit);
}

template <class T>
void compare_all() {
  const history<T> h(2000);
  // The limit, in the units above: 64 rounding units (a few ulp from atan2
  // and exp and the premultiplied stiffnesses, through a few dozen operations).
  const double limit = 64;
  compare<T, dbm::model<fx::none>>(h, limit);
  compare<T, dbm::model<fx::damage>>(h, limit);
  compare<T, dbm::model<fx::damage | fx::mode_II>>(h, limit);
  compare<T, dbm::model<fx::damage | fx::torsion>>(h, limit);
  compare<T, dbm::model<fx::damage | fx::closure>>(h, limit);
  compare<T, dbm::model<>>(h, limit);
  compare<T, dbm::model<fx::all, dbm::curvilinear::gauss_legendre<5>>>(h, limit);
  // Corrective factors F_D (paper section 4): elastic, half and plain beams.
  history<T> hf = h;
  for (std::size_t k = 0; k < hf.beams.size(); ++k)
    hf.beams[k].damage_factor = k % 4 == 0 ? T(0) : (k % 4 == 1 ? T(0.5) : T(1));
  compare<T, dbm::model<fx::all | fx::damage_factor>>(hf, limit);
  compare<T, dbm::model<fx::all | fx::smooth_closure>>(h, limit);
}

}  // namespace

TEST_CASE_TEMPLATE("update_beams agrees with update_beam along histories to rupture", T, float,
                   double) {
  compare_all<T>();
}

TEST_CASE("update_beams: broken beams with closure push apart only when compressed") {
  using T = double;
  using V = Eigen::Matrix<T, 3, 1>;
  const auto params = dbm::make_damage_parameters(T(50), T(8e-5), T(8));
  const dbm::element_state<T> a{V(0, 0, 0), Eigen::Quaternion<T>::Identity()};
  const dbm::element_state<T> b{V(3.6e-3, 0, 0), Eigen::Quaternion<T>::Identity()};
  auto beam = dbm::make_damaging_beam(0, 1, a, b, T(189.5e9), T(0.3), T(1.08e-3), T(9.5e-6), params);
  beam.damage.broken = true;
  beam.damage.one_minus_D = 0;
  for (T L : {T(3.5e-3), T(3.7e-3)}) {
    dbm::beam_arrays<T> arr;
    arr.push_back(beam);
    dbm::beam_load_arrays<T> out;
    out.resize(1);
    const T pos[6] = {0, 0, 0, L, 0, 0}, q[8] = {0, 0, 0, 1, 0, 0, 0, 1};
    dbm::update_beams<dbm::model<>>(arr, 0, 1, pos, q, out);
    auto ref = beam;
    const auto r = dbm::update_beam<dbm::model<>>(ref, a, dbm::element_state<T>{V(L, 0, 0), b.orientation});
    CHECK(out.fx[0] == doctest::Approx(r.loads.force_1.x()).epsilon(1e-12));
    CHECK((L < 3.6e-3 ? out.fx[0] < 0 : out.fx[0] == 0));
    CHECK(out.m1x[0] == 0);
    CHECK(out.m2z[0] == 0);
    CHECK(arr.broken[0] == 1);
  }
}

// The frame's special cases, which the histories above do not reach: twists
// beyond 90 degrees (the bisector of the end axes turned, its sign read from
// sin_t and cos_t), tilts past the slope cap and end axes pointing backwards.
// One update from the rest state, loads and 1 - D against update_beam().
TEST_CASE_TEMPLATE("update_beams agrees with update_beam at large twists and tilts", T, float, double) {
  using V = Eigen::Matrix<T, 3, 1>;
  using Q = Eigen::Quaternion<T>;
  const auto params = dbm::make_damage_parameters(T(50), T(8e-5), T(8));
  const T L0 = T(3.6e-3);
  const dbm::element_state<T> a{V(0, 0, 0), Q::Identity()};
  const dbm::element_state<T> b{V(L0, 0, 0), Q::Identity()};
  const auto rest = dbm::make_damaging_beam(0, 1, a, b, T(189.5e9), T(0.3), T(1.08e-3), T(9.5e-6), params);
  const double pi = 3.14159265358979323846, deg = pi / 180;
  const double twists[] = {-179, -135, -91, -90.001, -89.999, -45, 0, 45, 89.999, 90.001, 91, 135, 179};
  const double tilts[] = {0, 0.3, 1.5, 2.5, 3.1, pi};  // rad; from 2.5 on the axis points backwards
  const double eps = std::numeric_limits<T>::epsilon();
  double worst = 0;
  int cases = 0;
  auto check_model = [&](auto model_tag) {
    using Model = decltype(model_tag);
    for (double tw : twists)
      for (double ti : tilts) {
        const dbm::element_state<T> a2{a.position, Q(Eigen::AngleAxis<T>(T(ti), V(0, 1, 0)))};
        const dbm::element_state<T> b2{V(L0 * T(1.00001), T(1e-6), 0), Q(Eigen::AngleAxis<T>(T(tw * deg), V(1, 0, 0)))};
        dbm::beam_arrays<T> arr;
        arr.push_back(rest);
        dbm::beam_load_arrays<T> out;
        out.resize(1);
        T pos[6], q[8];
        for (int c = 0; c < 3; ++c) pos[c] = a2.position[c], pos[3 + c] = b2.position[c];
        for (int c = 0; c < 4; ++c) q[c] = a2.orientation.coeffs()[c], q[4 + c] = b2.orientation.coeffs()[c];
        dbm::update_beams<Model>(arr, 0, 1, pos, q, out);
        auto ref = rest;
        const auto r = dbm::update_beam<Model>(ref, a2, b2);
        const auto& p = rest.bond.props;
        const double EA_L0 = double(p.E0 * p.area() / p.L0), EI_L0 = double(p.E0 * p.second_moment() / p.L0);
        const double GJ_L0 = double(p.shear_modulus() * p.polar_moment() / p.L0);
        const double F_unit = eps * (EA_L0 * double(p.L0) + 12 * EI_L0 / double(p.L0) + double(r.loads.force_1.norm()));
        const double M_unit = eps * (6 * EI_L0 + GJ_L0 + double(std::max(r.loads.moment_1.norm(), r.loads.moment_2.norm())));
        const V F(out.fx[0], out.fy[0], out.fz[0]), M1(out.m1x[0], out.m1y[0], out.m1z[0]),
            M2(out.m2x[0], out.m2y[0], out.m2z[0]);
        REQUIRE(F.allFinite());
        REQUIRE(M1.allFinite());
        REQUIRE(M2.allFinite());
        // An end axis exactly backwards (tilt pi) makes the twist +-pi, a
        // discontinuity of the model where rounding picks the sign of the
        // torque (it does differ in float): there only the force is compared.
        const bool at_pi = ti == pi;
        worst = std::max(worst, double((F - r.loads.force_1).norm()) / F_unit);
        if (!at_pi) {
          worst = std::max(worst, double((M1 - r.loads.moment_1).norm()) / M_unit);
          worst = std::max(worst, double((M2 - r.loads.moment_2).norm()) / M_unit);
        }
        CHECK((arr.broken[0] != T(0)) == ref.damage.broken);
        CHECK(std::fabs(double(arr.one_minus_D[0] - ref.damage.one_minus_D)) <= 64 * eps);
        ++cases;
      }
  };
  check_model(dbm::model<fx::none>{});
  check_model(dbm::model<>{});
  MESSAGE("worst load difference over " << cases << " cases: " << worst << " rounding units");
  CHECK(worst <= 64);
}
