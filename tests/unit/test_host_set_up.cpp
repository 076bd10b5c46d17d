// What a host embedding dbm relies on at set-up and at the limits of its input:
//  - orientations are checked at set-up (non-finite, near zero refused; a
//    non-unit one is the rotation it represents);
//  - a step from non-finite element states leaves the whole beam state as it was;
//  - the response does not depend on the transverse axes the set-up picked
//    (a rotation of the pair about its own axis);
//  - geometry the scalar type cannot hold is refused at set-up, naming the
//    quantity;
//  - float beams can be set up from double arguments;
//  - a refused beam's message says its prefix and its admissible range once;
//  - with effect::host_contact a broken beam gives no load (the host's contacts act).
// Each through update_beam and update_beams, float and double.
#include <dbm/beam_arrays.hpp>
#include <dbm/beam_update.hpp>

#include "support.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace {

template <class T>
using V = Eigen::Matrix<T, 3, 1>;
template <class T>
using Q = Eigen::Quaternion<T>;

template <class T>
dbm::damaging_beam<T> make_beam(const dbm::element_state<T>& a, const dbm::element_state<T>& b) {
  return dbm::make_damaging_beam(0, 1, a, b, T(189.5e9), T(0.3), T(1.08e-3), T(9.5e-6),
                                 dbm::make_damage_parameters(T(50), T(8e-5), T(8)));
}

template <class T>
dbm::element_state<T> at(const V<T>& x, const Q<T>& q = Q<T>::Identity()) {
  return dbm::element_state<T>{x, q};
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

/// One beam through update_beams (the arrays' loop, n = 1).
template <class T, class Model = dbm::model<>>
struct batched_one {
  dbm::beam_arrays<T> arr;
  dbm::beam_load_arrays<T> out;
  explicit batched_one(const dbm::damaging_beam<T>& b) {
    arr.push_back(b);
    out.resize(1);
  }
  void step(const dbm::element_state<T>& e1, const dbm::element_state<T>& e2) {
    const T pos[6] = {e1.position.x(), e1.position.y(), e1.position.z(),
                      e2.position.x(), e2.position.y(), e2.position.z()};
    T quat[8];
    for (int c = 0; c < 4; ++c) quat[c] = e1.orientation.coeffs()[c], quat[4 + c] = e2.orientation.coeffs()[c];
    dbm::update_beams<Model>(arr, 0, 1, pos, quat, out);
  }
};

}  // namespace

TEST_CASE_TEMPLATE("set-up refuses non-finite and near-zero orientations, normalises the others", T, float,
                   double) {
  const V<T> x1(0, 0, 0), x2(T(3.6e-3), 0, 0);
  const T nan = std::numeric_limits<T>::quiet_NaN();
  for (const Q<T>& bad : {Q<T>(nan, 0, 0, 0), Q<T>(1, T(std::numeric_limits<T>::infinity()), 0, 0),
                          Q<T>(0, 0, 0, 0), Q<T>(T(1e-6), 0, 0, 0)}) {
    bool thrown = false;
    try {
      make_beam<T>(at<T>(x1), at<T>(x2, bad));
    } catch (const dbm::parameter_error& e) {
      thrown = true;
      CHECK(e.name() == "orientation of element j");
      CHECK(std::string(e.what()).find("(beam 0-1)") != std::string::npos);
    }
    CHECK(thrown);
  }
  // A quaternion of norm 2 is the rotation it represents: the same beam.
  const Q<T> q(Eigen::AngleAxis<T>(T(0.7), V<T>(1, 2, 3).normalized()));
  const Q<T> q2(q.coeffs() * T(2));
  auto unit = make_beam<T>(at<T>(x1), at<T>(x2, q));
  auto scaled = make_beam<T>(at<T>(x1), at<T>(x2, q2));
  const auto e2 = at<T>(V<T>(T(3.6e-3 * (1 + 2e-4)), T(1e-7), 0), q);
  const auto r1 = dbm::update_beam(unit, at<T>(x1), e2);
  const auto r2 = dbm::update_beam(scaled, at<T>(x1), e2);
  const T tol = T(64) * std::numeric_limits<T>::epsilon();
  CHECK((r1.loads.force_1 - r2.loads.force_1).norm() <= tol * r1.loads.force_1.norm());
  CHECK((r1.loads.moment_2 - r2.loads.moment_2).norm() <= tol * r1.loads.force_1.norm() * T(3.6e-3));
}

TEST_CASE_TEMPLATE("a step from non-finite element states leaves the whole beam state as it was", T, float,
                   double) {
  const V<T> x1(0, 0, 0), x2(T(3.6e-3), 0, 0);
  auto b = make_beam<T>(at<T>(x1), at<T>(x2));
  batched_one<T> batch(b);
  // Soften the beam: D > 0 and energy dissipated.
  const T de = b.modes.delta_e_I;
  const auto stretched = at<T>(V<T>(x2.x() + T(3) * de, T(0.2) * de, 0));
  dbm::update_beam(b, at<T>(x1), stretched);
  batch.step(at<T>(x1), stretched);
  REQUIRE(b.damage.one_minus_D < T(1));
  REQUIRE(b.dissipated_I > T(0));
  const auto before = b;
  const T before_arr[4] = {batch.arr.one_minus_D[0], batch.arr.broken[0], batch.arr.dissipated_I[0],
                           batch.arr.dissipated_II[0]};
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  for (const V<T>& bad : {V<T>(nan, 0, 0), V<T>(0, inf, 0), V<T>(-inf, 0, 0)}) {
    const auto e2 = at<T>(bad);
    const auto r = dbm::update_beam(b, at<T>(x1), e2);
    CHECK(!std::isfinite(double(r.loads.force_1.x()) + double(r.loads.force_1.y()) + double(r.loads.force_1.z())));
    CHECK(b.damage.one_minus_D == before.damage.one_minus_D);
    CHECK(b.damage.broken == before.damage.broken);
    CHECK(b.dissipated_I == before.dissipated_I);
    CHECK(b.dissipated_II == before.dissipated_II);
    batch.step(at<T>(x1), e2);
    CHECK(batch.arr.one_minus_D[0] == before_arr[0]);
    CHECK(batch.arr.broken[0] == before_arr[1]);
    CHECK(batch.arr.dissipated_I[0] == before_arr[2]);
    CHECK(batch.arr.dissipated_II[0] == before_arr[3]);
    // Every field of the state, the closure's onset state included.
    const dbm::beam_state<T> s_before = dbm::kernel_state(before), s_now = dbm::kernel_state(b);
    const dbm::beam_state<T> s_arr = batch.arr.state(0);
    CHECK(std::memcmp(&s_before, &s_now, sizeof s_now) == 0);
    CHECK(std::memcmp(&s_before, &s_arr, sizeof s_arr) == 0);
  }
  // And the next finite step goes on from there.
  const auto further = at<T>(V<T>(x2.x() + T(4) * de, 0, 0));
  dbm::update_beam(b, at<T>(x1), further);
  CHECK(b.damage.one_minus_D < before.damage.one_minus_D);
  CHECK(std::isfinite(double(b.dissipated_I)));
  CHECK(b.dissipated_I > before.dissipated_I);
}

TEST_CASE_TEMPLATE("the response does not depend on the transverse axes the set-up picked", T, float, double) {
  // A pair along a skew axis, bent, sheared and twisted; the same pair (rest and
  // deformed states) turned about the beam's own axis: the set-up then picks the
  // same world frame, so the deformation is seen on other transverse axes.
  const V<T> axis = V<T>(1, 2, -1).normalized();
  const T L0 = T(3.6e-3);
  const V<T> c = V<T>(T(0.01), T(-0.02), T(0.005));
  const V<T> side = axis.unitOrthogonal(), up = axis.cross(side);
  auto history_of = [&](T phi, std::vector<T>& K_II, std::vector<T>& force, std::vector<T>& omd,
                        bool batched) {
    const Q<T> R(Eigen::AngleAxis<T>(phi, axis));
    const Q<T> q1(Eigen::AngleAxis<T>(T(0.4), V<T>(0, 1, 1).normalized()));
    const Q<T> q2(Eigen::AngleAxis<T>(T(-1.1), V<T>(1, 0, 1).normalized()));
    auto state = [&](const V<T>& x, const Q<T>& q) { return at<T>(V<T>(c + R * (x - c)), Q<T>(R * q)); };
    const V<T> x1 = c, x2 = c + L0 * axis;
    auto b = make_beam<T>(state(x1, q1), state(x2, q2));
    batched_one<T> batch(b);
    const T de = b.modes.delta_e_I;
    for (int s = 1; s <= 40; ++s) {
      const T t = T(s) / T(40);
      const V<T> y2 = x2 + axis * (T(1.5) * de * t) + side * (T(6) * de * t) + up * (T(2) * de * t);
      const Q<T> bend1(Eigen::AngleAxis<T>(T(0.02) * t, up));
      const Q<T> twist2(Eigen::AngleAxis<T>(T(0.015) * t, axis));
      const Q<T> bend2(Eigen::AngleAxis<T>(T(-0.01) * t, side));
      const auto e1 = state(x1, Q<T>(bend1 * q1));
      const auto e2 = state(y2, Q<T>(twist2 * bend2 * q2));
      const auto r = dbm::update_beam(b, e1, e2);
      K_II.push_back(r.openings.K_II);
      if (batched) {
        batch.step(e1, e2);
        force.push_back(V<T>(batch.out.fx[0], batch.out.fy[0], batch.out.fz[0]).norm());
        omd.push_back(batch.arr.one_minus_D[0]);
      } else {
        force.push_back(r.loads.force_1.norm());
        omd.push_back(b.damage.one_minus_D);
      }
    }
  };
  // float: the rotated element positions are rounded to eps x 0.01 m, which is
  // 1e-3 of the elastic-limit opening, so forces and damage agree only to that
  // (32 eps L0 / delta_e); K_II, whose printed weights spread by 9%, to 1e-5.
  const bool is_float = std::is_same<T, float>::value;
  const double tol = is_float ? 32 * 1.2e-7 / 8e-5 : 1e-9, tol_K = is_float ? 1e-5 : 1e-9;
  for (bool batched : {false, true}) {
    std::vector<T> K0, F0, D0;
    history_of(T(0), K0, F0, D0, batched);
    REQUIRE(D0.back() < T(0.999));  // the history damages the beam
    for (T phi : {T(0.3), T(0.7853981633974483), T(2.0), T(-2.9)}) {
      std::vector<T> K, F, D;
      history_of(phi, K, F, D, batched);
      double dK = 0, dF = 0, dD = 0;
      for (std::size_t s = 0; s < K.size(); ++s) {
        dK = std::max(dK, std::abs(double(K[s]) - double(K0[s])) / double(K0[s]));
        dF = std::max(dF, std::abs(double(F[s]) - double(F0[s])) / double(F0[s]));
        dD = std::max(dD, std::abs(double(D[s]) - double(D0[s])));
      }
      INFO("phi " << phi << ", batched " << batched << ": K_II " << dK << ", |F| " << dF << ", 1 - D " << dD);
      CHECK(dK <= tol_K);
      CHECK(dF <= tol);
      CHECK(dD <= tol);
    }
  }
}

TEST_CASE("geometry the scalar type cannot hold is refused at set-up, naming the quantity") {
  using T = float;
  // float: E0 I of a 1e8 m beam overflows.
  {
    bool thrown = false;
    try {
      dbm::make_damaging_beam(0, 1, at<T>(V<T>(0, 0, 0)), at<T>(V<T>(T(1e8), 0, 0)), T(30e9), T(0.2), T(3e7),
                              T(4e15), dbm::make_damage_parameters(T(1e20), T(1e-4), T(5)));
    } catch (const dbm::parameter_error& e) {
      thrown = true;
      INFO(e.what());
      CHECK(std::string(e.what()).find("not representable") != std::string::npos);
    }
    CHECK(thrown);
  }
  // double: r^4 of a 1e-77 m beam underflows.
  {
    bool thrown = false;
    try {
      dbm::make_damaging_beam(0, 1, at<double>(V<double>(0, 0, 0)), at<double>(V<double>(1e-77, 0, 0)), 30e9,
                              0.2, 3e-78, 4e-154, dbm::make_damage_parameters(60.0, 1e-4, 5.0));
    } catch (const dbm::parameter_error& e) {
      thrown = true;
      INFO(e.what());
      CHECK(std::string(e.what()).find("not representable") != std::string::npos);
    }
    CHECK(thrown);
  }
}

// The call a host writes: double literals for float beams. They compile (the
// point of this test); -Wfloat-conversion, on in this build, would report each.
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wfloat-conversion"
#endif
TEST_CASE("float beams are set up from double arguments") {
  const dbm::element_state<float> a{V<float>(0, 0, 0), Q<float>::Identity()};
  const dbm::element_state<float> b{V<float>(1e-3f, 0, 0), Q<float>::Identity()};
  const auto beam = dbm::make_damaging_beam(0, 1, a, b, 30e9, 0.2, 3e-4, 4e-7,
                                            dbm::make_damage_parameters(60.0, 1e-4, 5.0));
  CHECK(beam.bond.props.E0 == 30e9f);
  CHECK(beam.modes.delta_e_I == doctest::Approx(1e-7).epsilon(1e-6));
  const auto p = dbm::make_damage_parameters<float>(60.0, 1e-4, 5.0);
  CHECK(p.eps_e_I == 1e-4f);
}
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

TEST_CASE("a refused beam's message names its beam and says its prefix and admissible range once") {
  // A long beam on a small face: its mode I* energy is below the elastic energy at the peak.
  try {
    dbm::make_damaging_beam(3, 7, at<double>(V<double>(0, 0, 0)), at<double>(V<double>(1, 0, 0)), 30e9, 0.2, 0.01,
                            1e-2, dbm::make_damage_parameters(1e-3, 1e-4, 5.0));
    FAIL("not refused");
  } catch (const dbm::parameter_error& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(e.name() == "G_f_I");
    CHECK(count(m, "dbm: parameter") == 1);
    CHECK(count(m, "admissible") == 1);
    CHECK(count(m, "(beam 3-7)") == 1);
    CHECK(m.find("snap back") != std::string::npos);
  }
}

TEST_CASE_TEMPLATE("effect::host_contact: a broken, compressed pair gives no load; damaged ones keep their closure", T,
                   float, double) {
  using with_contact = dbm::model<>;
  using host = dbm::model<dbm::effect::all | dbm::effect::host_contact>;
  const V<T> x1(0, 0, 0), x2(T(3.6e-3), 0, 0);
  auto b = make_beam<T>(at<T>(x1), at<T>(x2));
  const T de = b.modes.delta_e_I;
  // Damaged, then compressed: both models close alike.
  dbm::update_beam<with_contact>(b, at<T>(x1), at<T>(V<T>(x2.x() + T(2) * de, 0, 0)));
  REQUIRE(b.damage.one_minus_D < T(1));
  REQUIRE(!b.damage.broken);
  const auto pressed = at<T>(V<T>(x2.x() - T(5) * de, 0, 0));
  auto b1 = b, b2 = b;
  const auto r1 = dbm::update_beam<with_contact>(b1, at<T>(x1), pressed);
  const auto r2 = dbm::update_beam<host>(b2, at<T>(x1), pressed);
  CHECK(r1.loads.force_1.x() == r2.loads.force_1.x());
  CHECK(dbm::stored_energy<with_contact>(b1, at<T>(x1), pressed) == dbm::stored_energy<host>(b2, at<T>(x1), pressed));
  // Broken, then compressed: the paper's contact pushes, the host's model gives nothing.
  dbm::update_beam<with_contact>(b, at<T>(x1), at<T>(V<T>(x2.x() + T(1000) * de, 0, 0)));
  REQUIRE(b.damage.broken);
  b1 = b, b2 = b;
  const auto q1 = dbm::update_beam<with_contact>(b1, at<T>(x1), pressed);
  const auto q2 = dbm::update_beam<host>(b2, at<T>(x1), pressed);
  CHECK(q1.loads.force_1.x() < T(0));  // pushes element 1 away from element 2
  CHECK(q2.loads.force_1.isZero(0));
  CHECK(q2.loads.moment_1.isZero(0));
  CHECK(dbm::stored_energy<host>(b2, at<T>(x1), pressed) == T(0));
  // The batched loop agrees.
  batched_one<T, host> batch(b);
  batch.step(at<T>(x1), pressed);
  CHECK(batch.out.fx[0] == T(0));
}
