// The per-beam DBM update (paper 2.5): compile-time effects, rigid motions,
// balance, closure, breaking, dissipation, and set-up errors.
#include <dbm/beam_update.hpp>

#include "support.hpp"

#include <random>

namespace {

template <class T>
using V = Eigen::Matrix<T, 3, 1>;
template <class T>
using Q = Eigen::Quaternion<T>;

// A concrete-like lattice beam (paper 3.2 values, SI): L0 = 3.6 mm, r = 1.08 mm.
template <class T>
struct fixture {
  dbm::element_state<T> e1{V<T>(T(0.01), T(-0.02), T(0.005)), Q<T>::Identity()};
  dbm::element_state<T> e2;
  dbm::damaging_beam<T> beam;
  fixture() {
    const V<T> axis = V<T>(T(1), T(2), T(-0.5)).normalized();
    e2 = {e1.position + T(3.6e-3) * axis,
          Q<T>(Eigen::AngleAxis<T>(T(0.4), V<T>(T(0), T(1), T(1)).normalized()))};
    e1.orientation = Q<T>(Eigen::AngleAxis<T>(T(-1.1), V<T>(T(1), T(0), T(0))));
    beam = dbm::make_damaging_beam(3, 7, e1, e2, T(189.5e9), T(0.3), T(1.08e-3), T(9.5e-6),
                                   dbm::make_damage_parameters(T(50), T(8e-5), T(8)));
  }
  V<T> axis() const { return (e2.position - e1.position).normalized(); }
  // Element 2 moved along the initial axis by u and turned about it by twist,
  // and tilted by bend about a perpendicular axis.
  dbm::element_state<T> moved(T u, T twist = T(0), T bend = T(0)) const {
    const V<T> a = axis();
    const V<T> perp = a.unitOrthogonal();
    dbm::element_state<T> s = e2;
    s.position += u * a;
    s.orientation = Q<T>(Eigen::AngleAxis<T>(twist, a)) * Q<T>(Eigen::AngleAxis<T>(bend, perp)) *
                    e2.orientation;
    return s;
  }
};

template <class T>
T max_abs(const dbm::beam_end_loads<T>& l) {
  return std::max({l.force_1.cwiseAbs().maxCoeff(), l.force_2.cwiseAbs().maxCoeff(),
                   l.moment_1.cwiseAbs().maxCoeff(), l.moment_2.cwiseAbs().maxCoeff()});
}

}  // namespace

TEST_CASE_TEMPLATE("the elastic model is the plain Euler-Bernoulli beam", T, float, double) {
  fixture<T> f;
  const auto e2 = f.moved(T(1e-6), T(2e-3), T(1e-3));
  const auto d = dbm::deformation(f.beam.bond, f.e1, e2);
  const auto ref = dbm::to_world(dbm::local_forces(f.beam.bond.props, d), d);
  for (int i = 0; i < 3; ++i) {
    // Far past any elastic limit: the elastic model never damages.
    const auto big = f.moved(T(1e-3) * T(i + 1));
    dbm::update_beam<dbm::model<dbm::effect::none>>(f.beam, f.e1, big);
  }
  CHECK(f.beam.damage.one_minus_D == T(1));
  const auto r = dbm::update_beam<dbm::model<dbm::effect::none>>(f.beam, f.e1, e2);
  CHECK(r.loads.force_1 == ref.force_1);
  CHECK(r.loads.moment_1 == ref.moment_1);
  CHECK(r.loads.force_2 == ref.force_2);
  CHECK(r.loads.moment_2 == ref.moment_2);
}

TEST_CASE_TEMPLATE("rigid motions of the pair: no load, no damage", T, float, double) {
  fixture<T> f;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto& p = f.beam.bond.props;
  const T eps = std::numeric_limits<T>::epsilon();
  for (int k = 0; k < 200; ++k) {
    const V<T> axis = V<T>(T(u(rng)), T(u(rng)), T(u(rng))).normalized();
    const T angle = T(3.14159265358979 * (k < 190 ? u(rng) : 0.999999 * (k % 2 ? 1 : -1)));
    const Q<T> R(Eigen::AngleAxis<T>(angle, axis));
    const V<T> shift = T(0.05) * V<T>(T(u(rng)), T(u(rng)), T(u(rng)));  // specimen-sized
    const dbm::element_state<T> a{R * f.e1.position + shift, R * f.e1.orientation};
    const dbm::element_state<T> b{R * f.e2.position + shift, R * f.e2.orientation};
    const auto r = dbm::update_beam(f.beam, a, b);
    CAPTURE(k);
    // What is left is rounding: positions of magnitude |x| carry eps |x|, i.e. a
    // strain and chord-direction error eps |x| / L0; quaternions carry eps.
    const T rel = T(16) * eps * (T(1) + std::max(a.position.norm(), b.position.norm()) / p.L0);
    CHECK(std::max(r.loads.force_1.norm(), r.loads.force_2.norm()) <= rel * p.E0 * p.area());
    CHECK(std::max(r.loads.moment_1.norm(), r.loads.moment_2.norm()) <=
          rel * p.E0 * p.second_moment() / p.L0 * T(8));  // 2 (2 theta_1 + theta_2) <= 6 theta
    CHECK(f.beam.damage.one_minus_D == T(1));
  }
}

TEST_CASE_TEMPLATE("loads balance for damaged, closed and broken beams", T, float, double) {
  fixture<T> f;
  const T de = f.beam.modes.delta_e_I;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const T eps = std::numeric_limits<T>::epsilon();
  for (int k = 0; k < 400; ++k) {
    // Up to ~8x the elastic limit, tension and compression, with twist and bend.
    const auto e2 = f.moved(T(8 * u(rng)) * de, T(5e-3 * u(rng)), T(5e-3 * u(rng)));
    const auto r = dbm::update_beam(f.beam, f.e1, e2);
    const V<T> sumF = r.loads.force_1 + r.loads.force_2;
    const V<T> sumM = r.loads.moment_1 + r.loads.moment_2 + f.e1.position.cross(r.loads.force_1) +
                      e2.position.cross(r.loads.force_2);
    const T scale = max_abs(r.loads) + T(1e-30);
    CAPTURE(k);
    CHECK(sumF.norm() <= T(16) * eps * scale);
    CHECK(sumM.norm() <= T(64) * eps * scale);
  }
  CHECK(f.beam.damage.damage() > T(0));
}

TEST_CASE_TEMPLATE("mode II* and torsion effects switch their damage on and off", T, float,
                   double) {
  // Pure torsion damages only when torsion is in mode II*; pure bending only
  // when the curvilinear part is.
  const T big_twist = T(0.05), big_bend = T(0.2);
  {
    fixture<T> f;
    dbm::update_beam<dbm::model<dbm::effect::all & ~dbm::effect::torsion>>(f.beam, f.e1,
                                                                           f.moved(T(0), big_twist));
    CHECK(f.beam.damage.one_minus_D == T(1));
    dbm::update_beam<dbm::model<>>(f.beam, f.e1, f.moved(T(0), big_twist));
    CHECK(f.beam.damage.one_minus_D < T(1));
  }
  {
    fixture<T> f;
    dbm::update_beam<dbm::model<dbm::effect::damage | dbm::effect::torsion>>(
        f.beam, f.e1, f.moved(T(0), T(0), big_bend));
    CHECK(f.beam.damage.one_minus_D == T(1));
    dbm::update_beam<dbm::model<>>(f.beam, f.e1, f.moved(T(0), T(0), big_bend));
    CHECK(f.beam.damage.one_minus_D < T(1));
  }
}

TEST_CASE_TEMPLATE("closure restores the compressive stiffness of a damaged beam", T, float,
                   double) {
  const T eps = std::numeric_limits<T>::epsilon();
  auto damaged = [] {
    fixture<T> f;
    const T de = f.beam.modes.delta_e_I;
    dbm::update_beam(f.beam, f.e1, f.moved(T(3) * de));  // tension: D ~ 0.5, onset at rest rotations
    return f;
  };
  const T de = fixture<T>{}.beam.modes.delta_e_I;
  // The printed law restores at once (L < L0); the default one past its
  // closing ramp (2 delta_c here); both then give (eq 13-14) the normal
  // stiffness (1 - D) E0 A + D E0 A_voronoi and the undamaged moments (the
  // onset rotations are those at rest).
  auto check_restore = [&](auto model_tag, T c) {
    using Model = decltype(model_tag);
    fixture<T> with = damaged(), without = damaged(), intact;
    const T D = with.beam.damage.damage();
    REQUIRE(D > T(0.1));
    REQUIRE(D < T(0.99));
    const auto rw = dbm::update_beam<Model>(with.beam, with.e1, with.moved(c, T(1e-4), T(1e-4)));
    const auto rn = dbm::update_beam<dbm::model<dbm::effect::all & ~dbm::effect::closure>>(
        without.beam, without.e1, without.moved(c, T(1e-4), T(1e-4)));
    const auto r0 = dbm::update_beam<Model>(intact.beam, intact.e1, intact.moved(c, T(1e-4), T(1e-4)));
    CHECK(with.beam.damage.damage() == D);
    const auto& p = intact.beam.bond.props;
    const V<T> a = intact.axis();
    const T N0 = r0.loads.force_1.dot(a), Nw = rw.loads.force_1.dot(a), Nn = rn.loads.force_1.dot(a);
    DBM_CHECK_CLOSE(Nn, (T(1) - D) * N0, 1e3 * eps, 0);
    DBM_CHECK_CLOSE(Nw, N0 * ((T(1) - D) + D * with.beam.A_voronoi / p.area()), 1e3 * eps, 0);
    // Moments: undamaged with closure, degraded without.
    DBM_CHECK_CLOSE(rw.loads.moment_2.norm(), r0.loads.moment_2.norm(), 1e3 * eps, 0);
    DBM_CHECK_CLOSE(rn.loads.moment_2.norm(), (T(1) - D) * r0.loads.moment_2.norm(), 1e3 * eps, 0);
    return D;
  };
  const T D = check_restore(dbm::model<dbm::effect::all | dbm::effect::printed_closure>{}, T(-0.5) * de);
  check_restore(dbm::model<>{}, T(-2 * dbm::closure_depth_factor) * de);
  // Within the closing depth the restore is partial, g = depth / delta_c: for
  // the printed law with effect::smooth_closure, and for the default.
  auto check_ramp = [&](auto model_tag) {
    using Model = decltype(model_tag);
    fixture<T> half = damaged(), ref = fixture<T>{};
    const T ch = T(-0.25 * dbm::closure_depth_factor) * de;
    const auto rh = dbm::update_beam<Model>(half.beam, half.e1, half.moved(ch, T(1e-4), T(1e-4)));
    const auto rr = dbm::update_beam<Model>(ref.beam, ref.e1, ref.moved(ch, T(1e-4), T(1e-4)));
    DBM_CHECK_CLOSE(rh.loads.moment_2.norm(), ((T(1) - D) + T(0.25) * D) * rr.loads.moment_2.norm(), 1e4 * eps, 0);
  };
  check_ramp(dbm::model<dbm::effect::all | dbm::effect::printed_closure | dbm::effect::smooth_closure>{});
  check_ramp(dbm::model<>{});
  // In tension closure does nothing.
  fixture<T> t1 = damaged(), t2 = damaged();
  const auto a1 = dbm::update_beam<dbm::model<>>(t1.beam, t1.e1, t1.moved(T(1e-7)));
  const auto a2 = dbm::update_beam<dbm::model<dbm::effect::all & ~dbm::effect::closure>>(
      t2.beam, t2.e1, t2.moved(T(1e-7)));
  CHECK(a1.loads.force_1 == a2.loads.force_1);
}

TEST_CASE_TEMPLATE("default closure: onset state taken while open, frozen while closed", T, float, double) {
  // Bent while open, then compressed: the closed crack carries the moments of
  // the rotations since onset, not of those from the rest state; a beam broken
  // while closed keeps its restore until it reopens, then is a contact pair.
  fixture<T> f;
  const T de = f.beam.modes.delta_e_I;
  const T bend = T(2e-4);
  dbm::update_beam(f.beam, f.e1, f.moved(T(3) * de, T(0), bend));  // open, damaged, bent
  const T D = f.beam.damage.damage();
  REQUIRE(D > T(0.1));
  CHECK(f.beam.onset.D == D);
  CHECK(f.beam.onset.theta_y1 + f.beam.onset.theta_z1 + f.beam.onset.theta_y2 + f.beam.onset.theta_z2 != T(0));
  const dbm::closure_onset<T> taken = f.beam.onset;
  const T deep = T(-2 * dbm::closure_depth_factor) * de;
  auto bent_closed = dbm::update_beam(f.beam, f.e1, f.moved(deep, T(0), bend));
  // Same rotations as at onset: only the damaged beam's moments, (1 - D) M(theta).
  fixture<T> ref;
  const auto r0 = dbm::update_beam<dbm::model<dbm::effect::none>>(ref.beam, ref.e1, ref.moved(deep, T(0), bend));
  const T eps = std::numeric_limits<T>::epsilon();
  DBM_CHECK_CLOSE(bent_closed.loads.moment_2.norm(), (T(1) - D) * r0.loads.moment_2.norm(), 1e4 * eps, 0);
  CHECK(f.beam.onset.D == taken.D);
  CHECK(f.beam.onset.theta_y2 == taken.theta_y2);
  // Reopened: the onset state follows the beam again.
  dbm::update_beam(f.beam, f.e1, f.moved(T(0.5) * de, T(0), T(0)));
  CHECK(f.beam.onset.theta_y2 != taken.theta_y2);
}

TEST_CASE_TEMPLATE("a broken beam: nothing in tension, frictionless contact in compression", T,
                   float, double) {
  fixture<T> f;
  const T de = f.beam.modes.delta_e_I;
  dbm::update_beam(f.beam, f.e1, f.moved(T(100) * de));
  REQUIRE(f.beam.damage.broken);
  const T W = f.beam.dissipated_I + f.beam.dissipated_II;
  CHECK(W > T(0));
  CHECK(max_abs(dbm::update_beam(f.beam, f.e1, f.moved(T(2) * de, T(0.01))).loads) == T(0));
  const auto r = dbm::update_beam(f.beam, f.e1, f.moved(T(-1) * de, T(0.01), T(0.01)));
  const auto& p = f.beam.bond.props;
  const T expected = f.beam.A_voronoi * p.E0 * de / p.L0;  // |K_closure (L - L0)|, D = 1
  DBM_CHECK_CLOSE(r.loads.force_2.dot(f.axis()), expected, 1e-3, 0);  // pushes element 2 away
  CHECK(r.loads.moment_1.norm() == T(0));
  CHECK(r.loads.moment_2.norm() == T(0));
  const auto rn = dbm::update_beam<dbm::model<dbm::effect::all & ~dbm::effect::closure>>(
      f.beam, f.e1, f.moved(T(-1) * de));
  CHECK(max_abs(rn.loads) == T(0));
  CHECK(f.beam.dissipated_I + f.beam.dissipated_II == W);  // nothing more to dissipate
}

TEST_CASE_TEMPLATE("dissipated energies never decrease and stay finite", T, float, double) {
  fixture<T> f;
  const T de = f.beam.modes.delta_e_I;
  T last = T(0);
  for (int k = 0; k <= 2000; ++k) {
    const T s = T(k) / T(2000);
    // Loading with unloading cycles, mixing tension, twist and bend.
    const T wave = T(std::abs(std::sin(12.0 * double(s))));
    const auto r = dbm::update_beam(f.beam, f.e1,
                                    f.moved(T(30) * de * s * wave, T(2e-3) * s, T(2e-3) * s * wave));
    const T W = f.beam.dissipated_I + f.beam.dissipated_II;
    REQUIRE(std::isfinite(W));
    REQUIRE(f.beam.dissipated_I >= T(0));
    REQUIRE(f.beam.dissipated_II >= T(0));
    REQUIRE(W >= last);
    REQUIRE(std::isfinite(max_abs(r.loads)));
    last = W;
  }
  CHECK(f.beam.damage.broken);
}

TEST_CASE("set-up errors name the beam and the parameter") {
  fixture<double> f;
  try {
    dbm::make_damaging_beam(12, 34, f.e1, f.e2, 189.5e9, 0.3, 1.08e-3, 9.5e-6,
                            dbm::make_damage_parameters(1.0, 8e-5, 8.0));
    FAIL("snap-back accepted");
  } catch (const dbm::parameter_error& e) {
    const std::string w = e.what();
    CAPTURE(w);
    CHECK(e.name() == "G_f_I");
    CHECK(w.find("12-34") != std::string::npos);
  }
  CHECK_THROWS_AS(dbm::make_damaging_beam(0, 1, f.e1, f.e2, 189.5e9, 0.3, 1.08e-3, -1.0,
                                          dbm::make_damage_parameters(50.0, 8e-5, 8.0)),
                  dbm::parameter_error);
  CHECK_THROWS_AS(dbm::make_damaging_beam(0, 1, f.e1, f.e1, 189.5e9, 0.3, 1.08e-3, 9.5e-6,
                                          dbm::make_damage_parameters(50.0, 8e-5, 8.0)),
                  dbm::parameter_error);
}
