// Contact between unbonded elements (contact.hpp, integrator::enable_contacts;
// docs/model.md section 8.7): the law on two spheres, the bounce's energy, the
// list (bonded pairs never in it, every unbonded pair within reach in it), the
// half-skin rebuild rule, restart and thread-count bit identity, a packed
// cylinder compressed past its peak with and without contacts, and the
// contacts' Coulomb friction with effect::friction.
#include <dbm/lattice/integrator.hpp>
#ifdef DBM_TEST_HAVE_SPECIMEN
#include <dbm/lattice/specimen.hpp>
#endif

#include "grid_lattice.hpp"
#include "support.hpp"

#include <filesystem>
#include <set>

namespace {

namespace lt = dbm::lattice;
namespace fx = dbm::effect;
using lt::dof;

constexpr double pi = 3.141592653589793238462643383279502884;

lt::material concrete() { return {30e9, 0.2, dbm::make_damage_parameters(60.0, 1e-4, 5.0)}; }

// Two dumbbells along x: 0-1 and 2-3 bonded, radius h / 2 (a bonded pair just
// touches), beam radius 0.6 h / 2; 1 and 2 unbonded, centres 2 h + gap apart.
struct dumbbells {
  using site = dbm_test::grid_lattice::site;
  std::vector<Eigen::Vector3d> position;
  std::vector<double> mass, inertia, radius;
  std::vector<site> beams;
  double h;
  explicit dumbbells(double gap, double h_ = 1e-3) : h(h_) {
    for (double x : {0.0, h, 2 * h + gap, 3 * h + gap}) {
      position.emplace_back(x, 0, 0);
      mass.push_back(2400 * h * h * h);
      inertia.push_back(0.4 * mass.back() * 0.62 * h * 0.62 * h);
      radius.push_back(0.5 * h);
    }
    beams = {{0, 1, h * h, 0.3 * h}, {2, 3, h * h, 0.3 * h}};
  }
};

double total(const lt::energies& e) { return e.kinetic + e.elastic + e.contact; }

// Every unbonded pair i < j closer than r_i + r_j + skin, by brute force.
template <class S, class X>
std::set<std::pair<int, int>> within_reach(const S& s, const X& x, double skin) {
  std::set<std::pair<int, int>> bonded, near;
  for (const auto& b : s.beams) bonded.emplace(std::min(b.i, b.j), std::max(b.i, b.j));
  for (int i = 0; i < int(x.size()); ++i)
    for (int j = i + 1; j < int(x.size()); ++j)
      if ((x[j] - x[i]).template cast<double>().norm() < s.radius[i] + s.radius[j] + skin && !bonded.count({i, j}))
        near.emplace(i, j);
  return near;
}

}  // namespace

TEST_CASE_TEMPLATE("contact: two overlapping unbonded spheres are pushed apart by k delta", T, float, double) {
  const dumbbells d(-0.01e-3);  // 1 and 2 overlap by delta = 1e-5 m
  lt::integrator<T, dbm::model<fx::none>> lat(d, concrete());
  const double dt_beams = double(lat.dt_crit());
  lat.enable_contacts();
  CHECK(lat.contacts_enabled());
  CHECK(double(lat.dt_crit()) < dt_beams);  // the contact stiffness enters the bound
  DBM_CHECK_CLOSE(lat.contact_r_mu(), 0.6, 1e-6, 0);
  // k_n = E pi r_c^2 / (r_1 + r_2), r_c = 0.6 (r_1 + r_2) / 2 = 0.3 h.
  const double h = d.h, k = 30e9 * pi * (0.3 * h) * (0.3 * h) / h;
  DBM_CHECK_CLOSE(double(lat.contacts()->stiffness(1, 2)), k, 1e-6, 0);
  const double delta = double(T(d.radius[1] + d.radius[2]) - (lat.positions()[2] - lat.positions()[1]).norm());
  const bool is_float = std::is_same_v<T, float>;
  DBM_CHECK_CLOSE(delta, 1e-5, is_float ? 1e-3 : 1e-9, 0);
  // The beams are at rest: the forces are the contact's alone.
  const double tol = is_float ? 1e-5 : 1e-12;
  DBM_CHECK_CLOSE(double(lat.forces()[2].x()), k * delta, tol, 0);
  DBM_CHECK_CLOSE(double(lat.forces()[1].x()), -k * delta, tol, 0);
  for (int i : {1, 2}) CHECK(lat.forces()[i].template tail<2>().norm() == 0);
  CHECK(lat.forces()[0].norm() == 0);
  CHECK(lat.forces()[3].norm() == 0);
  CHECK(lat.contact_count() == 1);
  DBM_CHECK_CLOSE(lat.largest_contact_overlap(), delta / (0.5 * h), 1e-6, 0);
  DBM_CHECK_CLOSE(lat.energy().contact, 0.5 * k * delta * delta, 1e-6, 0);
  // The energy the overlap stored at enable counts as initial: the balance is zero.
  CHECK(std::abs(lat.energy().balance()) <= 1e-6 * lat.energy().contact);
}

TEST_CASE_TEMPLATE("contact: a head-on bounce keeps the energy, no force once apart", T, float, double) {
  const dumbbells d(0.2e-3);  // apart by 0.2 h: outside the first list (skin 0.15 h)
  lt::integrator<T, dbm::model<fx::none>> lat(d, concrete());
  lat.enable_contacts();
  CHECK(lat.contacts()->pairs().empty());
  const T v(1.0);
  for (int i : {0, 1}) lat.set_velocity(i, lt::vec3<T>(v, 0, 0), lt::vec3<T>::Zero());
  for (int i : {2, 3}) lat.set_velocity(i, lt::vec3<T>(-v, 0, 0), lt::vec3<T>::Zero());
  const double E0 = total(lat.energy());
  int touched = 0;
  long steps_in_contact = 0;
  double worst = 0, deepest = 0;
  for (long s = 0; s < 20000; ++s) {
    lat.step();
    const int c = lat.contact_count();
    steps_in_contact += c;
    if (c) touched = 1;
    deepest = std::max(deepest, lat.largest_contact_overlap());
    worst = std::max(worst, std::abs(total(lat.energy()) - E0) / E0);
    if (touched && !c && lat.velocities()[1].x() < T(0) && s % 100 == 0 &&
        (lat.positions()[2] - lat.positions()[1]).norm() > T(1.05 * d.h))
      break;
  }
  REQUIRE(touched);
  CHECK(lat.contacts()->rebuilds() >= 2);  // the pair entered the list on the way
  // Apart: no contact force, no contact energy, the dumbbells fly away.
  CHECK(lat.contact_count() == 0);
  CHECK(lat.energy().contact == 0);
  CHECK(lat.velocities()[1].x() < T(0));
  CHECK(lat.velocities()[2].x() > T(0));
  const double E1 = total(lat.energy());
  const bool is_float = std::is_same_v<T, float>;
  MESSAGE("bounce (" << std::string(is_float ? "float" : "double") << "): " << steps_in_contact
          << " steps in contact, deepest overlap " << deepest << " mean radius, energy error "
          << worst << " at most, " << std::abs(E1 - E0) / E0 << " after");
  // Velocity Verlet keeps the energy of a smooth potential to O((w dt)^2)
  // without drift: at most about (w dt)^2 / 4 <= (2 x 0.1)^2 / 4 = 1e-2 for
  // dt = 0.1 dt_crit, dt_crit <= 2 / w_max.  The contact force is continuous
  // where it switches on (zero at delta = 0): no O(dt) jump at onset or exit,
  // but its kink there leaves, once apart, an error of the same order whose
  // size depends on where the steps fall against the onset: at most
  // (w_c dt)^2 / 4, w_c = sqrt(2 k_n / m) the contact's own frequency (about
  // 8e-4 here).  Measured through the bounce 3.7e-4 (double) and 1.4e-3
  // (float, whose positions round to 6e-11 m against a 7.8e-7 m overlap) at
  // most, 3.2e-4 and 1.3e-3 once apart (with 12 contacts in the time step's
  // bound instead of 11, a dt 4% shorter: 2.1e-5 and 9.1e-5 once apart).
  const double w_c = std::sqrt(2 * double(lat.contacts()->stiffness(1, 2)) / d.mass[1]);
  const double kink = 0.25 * std::pow(w_c * double(lat.dt()), 2);
  MESSAGE("(w_c dt)^2 / 4 = " << kink);
  CHECK(worst < (is_float ? 3e-3 : 1e-3));
  CHECK(std::abs(E1 - E0) / E0 < kink + (is_float ? 1e-3 : 0.0));
  CHECK(std::abs(lat.energy().balance()) / E0 < kink + (is_float ? 1e-3 : 0.0));
}

TEST_CASE("contact: bonded pairs never in the list, every unbonded pair within reach in it") {
  const dbm_test::grid_lattice g(5, 4, 6);
  lt::integrator<double> lat(g, concrete());
  lt::contact_options o;
  o.skin = 1.0;  // reach 1.5 h: the face diagonals (1.41 h) are in, the axis neighbours are bonded
  lat.enable_contacts(o);
  // A copy: the second enable_contacts below replaces the list.
  const std::vector<std::pair<int, int>> pairs = lat.contacts()->pairs();
  CHECK(std::is_sorted(pairs.begin(), pairs.end()));
  std::set<std::pair<int, int>> listed(pairs.begin(), pairs.end());
  CHECK(listed.size() == pairs.size());
  for (const auto& b : g.beams) CHECK_FALSE(listed.count({b.i, b.j}));
  const double skin = o.skin * 0.5 * g.h;
  CHECK(listed == within_reach(g, lat.positions(), skin));
  CHECK(!listed.empty());
  CHECK(lat.contact_count() == 0);  // nothing overlaps at rest
  // Refusals.
  CHECK(dbm_test::rejected([&] {
          lt::contact_options bad;
          bad.skin = 0;
          lat.enable_contacts(bad);
        }) == "contact skin");
  // Enabled twice: the second replaces the first (the forces are not added twice).
  const auto f_before = lat.forces();
  lat.enable_contacts(o);
  CHECK(lat.forces() == f_before);
  lat.step();
  CHECK(dbm_test::rejected([&] { lat.enable_contacts(); }) == "contacts enabled at step");
  // Contacts need the elements' radii.
  struct no_radii {
    std::vector<Eigen::Vector3d> position;
    std::vector<double> mass, inertia;
    std::vector<dbm_test::grid_lattice::site> beams;
  } bare{g.position, g.mass, g.inertia, g.beams};
  lt::integrator<double> without(bare, concrete());
  CHECK(dbm_test::rejected([&] { without.enable_contacts(); }) == "element radii");
  // Mixed precision: the contacts in the elements' scalar.
  lt::integrator<double, dbm::model<>, float> mixed(g, concrete());
  const double dt = double(mixed.dt());
  mixed.enable_contacts(o);
  CHECK(double(mixed.dt()) < dt);
  CHECK(mixed.contacts()->pairs() == pairs);
}

TEST_CASE("contact: the list is rebuilt when an element crosses half the skin, not before") {
  const dbm_test::grid_lattice g(4, 4, 4);
  lt::integrator<double> lat(g, concrete());
  lat.enable_contacts();  // skin 0.3 x 0.5 h: rebuilt past 0.075 h
  CHECK(lat.contacts()->rebuilds() == 1);
  const Eigen::Quaterniond I = Eigen::Quaterniond::Identity();
  lat.transform(I, Eigen::Vector3d(0.07 * g.h, 0, 0));
  CHECK(lat.contacts()->rebuilds() == 1);
  lat.transform(I, Eigen::Vector3d(0.01 * g.h, 0, 0));  // 0.08 h from the last build
  CHECK(lat.contacts()->rebuilds() == 2);
  lat.transform(I, Eigen::Vector3d(0, 0.07 * g.h, 0));  // 0.07 h from the new one
  CHECK(lat.contacts()->rebuilds() == 2);

  // One element alone, on the list itself.
  std::vector<std::pair<int, int>> bonds;
  for (const auto& b : g.beams) bonds.emplace_back(b.i, b.j);
  const double skin = 0.15 * g.h;
  lt::contact_list<double> list(g.radius, bonds, skin, 1.0);
  std::vector<Eigen::Vector3d> x = g.position;
  CHECK(list.update(x, 0));  // the first build
  x[21].z() += 0.499 * skin;
  CHECK_FALSE(list.update(x, 0));
  x[21].z() += 0.002 * skin;
  CHECK(list.update(x, 0));
  CHECK(list.rebuilds() == 2);
  CHECK_FALSE(list.update(x, 0));
}

TEST_CASE("contact: a restart from a checkpoint inside a contact is the uninterrupted run, bit for bit") {
  const dumbbells d(0.05e-3);
  using lattice = lt::integrator<double, dbm::model<fx::none>>;
  auto start = [&](lattice& lat) {
    lat.enable_contacts();
    for (int i : {0, 1}) lat.set_velocity(i, Eigen::Vector3d(1, 0.01, 0), Eigen::Vector3d::Zero());
    for (int i : {2, 3}) lat.set_velocity(i, Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d::Zero());
  };
  lattice a(d, concrete());
  start(a);
  long s = 0;
  while (a.contact_count() == 0 && s < 10000) a.step(), ++s;
  REQUIRE(a.contact_count() == 1);
  a.run(20);
  const std::string path = (std::filesystem::temp_directory_path() / "dbm_test_contact.ckpt").string();
  a.save_checkpoint(path);
  a.run(400);
  lattice b(d, concrete());
  start(b);
  b.load_checkpoint(path);
  b.run(400);
  for (int i = 0; i < a.element_count(); ++i) {
    REQUIRE(a.positions()[i] == b.positions()[i]);
    REQUIRE(a.velocities()[i] == b.velocities()[i]);
  }
  CHECK(a.energy().contact == b.energy().contact);
  CHECK(a.energy().external_work == b.energy().external_work);
  // A checkpoint of a run without contacts is another time step: refused.
  lattice c(d, concrete());
  c.save_checkpoint(path);
  CHECK_THROWS_AS(b.load_checkpoint(path), dbm::io_error);
  std::filesystem::remove(path);
}

namespace {

using friction_model = dbm::model<fx::damage | fx::closure | fx::friction>;

lt::material with_friction(double mu) {
  lt::material m = concrete();
  m.friction = mu;
  return m;
}

// The dumbbells pressed by `delta` (1 and 2 overlapping), then 2-3 slid along y
// at speed v, every dof of both dumbbells imposed: the contact alone loads them.
template <class T>
struct sliding_pair {
  dumbbells d;
  lt::integrator<T, friction_model> lat;
  int left = 0, right = 0;
  sliding_pair(double delta, double mu, double v) : d(-delta), lat(d, with_friction(mu)) {
    lat.enable_contacts();
    left = lat.add_group("left", {0, 1});
    right = lat.add_group("right", {2, 3});
    for (int k = 0; k < 6; ++k) {
      lat.impose_velocity(left, dof(k), 0.0);
      lat.impose_velocity(right, dof(k), k == 1 ? v : 0.0);
    }
  }
};

// The contact's force on element 1 split on the line of centres n: its
// normal part along -n and its tangential part, the overlap delta now, and n.
template <class L>
struct pair_force {
  Eigen::Vector3d n, tangential;
  double normal, delta;
  pair_force(const L& lat, const dumbbells& d) {
    const Eigen::Vector3d x = (lat.positions()[2] - lat.positions()[1]).template cast<double>();
    n = x.normalized();
    delta = d.radius[1] + d.radius[2] - x.norm();
    const Eigen::Vector3d F = lat.forces()[1].template cast<double>();
    normal = -F.dot(n);
    tangential = F - F.dot(n) * n;
  }
};

}  // namespace

TEST_CASE_TEMPLATE("contact friction: k_t u while it sticks, mu k_n delta once it slides, and the slide's energy",
                   T, float, double) {
  const double delta = 1e-5, mu = 0.5, v = 0.01;
  sliding_pair<T> p(delta, mu, v);
  auto& lat = p.lat;
  using L = decltype(p.lat);
  REQUIRE(lat.contacts()->friction());
  const double kn = double(lat.contacts()->stiffness(1, 2)), kt = double(lat.contacts()->tangential_stiffness(1, 2));
  DBM_CHECK_CLOSE(kt, kn / (2 * 1.2), 1e-6, 0);  // k_n / (2 (1 + nu)), nu = 0.2
  const bool is_float = std::is_same_v<T, float>;
  const double tol = is_float ? 2e-3 : 1e-7;
  // Sticking: the tangential force on element 1 (pair i) is +k_t u along the
  // slide, u = v t; the normal one k_n delta.
  lat.run(10);
  {
    const pair_force<L> f(lat, p.d);
    const double u = v * lat.time();
    REQUIRE(kt * u < mu * kn * f.delta);
    DBM_CHECK_CLOSE(f.normal, kn * f.delta, tol, 0);
    DBM_CHECK_CLOSE(f.tangential.y(), kt * u, tol, 0);
    DBM_CHECK_CLOSE(double((lat.forces()[1] + lat.forces()[2]).norm()), 0.0, 0, kt * u * (is_float ? 1e-6 : 1e-12));
    // Its torque: the force at the contact point, r - delta / 2 from each centre.
    const double arm = p.d.radius[1] - 0.5 * f.delta;
    DBM_CHECK_CLOSE(double(lat.torques()[1].z()), arm * f.tangential.y(), tol, 0);
    DBM_CHECK_CLOSE(double(lat.torques()[2].z()), arm * f.tangential.y(), tol, 0);
    CHECK(lat.energy().friction == 0);
  }
  // Sliding: the tangential force at the cap mu k_n delta, the slide
  // dissipating it along the slip, the balance kept.
  const double t_stick = mu * kn * delta / (kt * v);
  double worst = 0;
  while (lat.time() < 3 * t_stick) lat.run(100), worst = std::max(worst, lat.energy().balance_error());
  const pair_force<L> f(lat, p.d);
  const double cap = mu * kn * f.delta;
  DBM_CHECK_CLOSE(f.tangential.norm(), cap, tol, 0);
  CHECK(f.tangential.y() > 0);
  DBM_CHECK_CLOSE(lat.energy().contact, 0.5 * kn * f.delta * f.delta + 0.5 * cap * cap / kt, is_float ? 1e-2 : 1e-6, 0);
  // Slid about 2 t_stick at speed v, at a cap that fell with the overlap (by
  // (v t)^2 / (2 L), 6% here): between the end's cap and the start's.
  const double slid = v * (lat.time() - t_stick);
  CHECK(lat.energy().friction > 0.9 * cap * slid);
  CHECK(lat.energy().friction < 1.02 * mu * kn * delta * slid);
  MESSAGE("slid " << slid << " m: dissipated " << lat.energy().friction << " J, cap x slip " << cap * slid
          << " (end) to " << mu * kn * delta * slid << " (start); balance error " << worst << " at most");
  CHECK(worst < (is_float ? 1e-2 : 1e-4));
}

TEST_CASE("contact friction: none out of overlap, none without mu, and the time step shortened by it") {
  // Apart: no force, no slip, whatever the sliding.
  sliding_pair<double> apart(-0.05e-3, 0.5, 0.01);
  apart.lat.run(50);
  CHECK(apart.lat.forces()[1].norm() == 0);
  CHECK(apart.lat.energy().friction == 0);
  // mu = 0 with effect::friction: the frictionless contact, and its time step.
  sliding_pair<double> zero(1e-5, 0.0, 0.01);
  const dumbbells d(-1e-5);
  lt::integrator<double, dbm::model<fx::damage | fx::closure>> plain(d, concrete());
  plain.enable_contacts();
  CHECK_FALSE(zero.lat.contacts()->friction());
  CHECK(zero.lat.dt_crit() == plain.dt_crit());
  zero.lat.run(20);
  CHECK(pair_force<decltype(zero.lat)>(zero.lat, zero.d).tangential.norm() <
        1e-12 * pair_force<decltype(zero.lat)>(zero.lat, zero.d).normal);
  sliding_pair<double> rough(1e-5, 0.5, 0.01);
  CHECK(rough.lat.dt_crit() < zero.lat.dt_crit());  // the tangential spring enters the bound
}

TEST_CASE("contact friction: a restart while sliding is the uninterrupted run, bit for bit") {
  const std::string path = (std::filesystem::temp_directory_path() / "dbm_test_contact_friction.ckpt").string();
  sliding_pair<double> a(1e-5, 0.5, 0.01);
  while (a.lat.energy().friction == 0) a.lat.run(100);  // sliding
  a.lat.save_checkpoint(path);
  a.lat.run(300);
  sliding_pair<double> b(1e-5, 0.5, 0.01);
  b.lat.load_checkpoint(path);
  b.lat.run(300);
  CHECK(b.lat.energy().friction > 0);
  CHECK(a.lat.energy().friction == b.lat.energy().friction);
  CHECK(a.lat.energy().contact == b.lat.energy().contact);
  for (int i = 0; i < 4; ++i) REQUIRE(a.lat.forces()[i] == b.lat.forces()[i]);
  // A frictionless integrator refuses the friction state it cannot carry.
  sliding_pair<double> c(1e-5, 0.0, 0.01);
  CHECK_THROWS_AS(c.lat.load_checkpoint(path), dbm::io_error);
  std::filesystem::remove(path);
}

#ifdef DBM_TEST_HAVE_SPECIMEN
namespace {

const lt::specimen& packed_cylinder() {
  static const lt::specimen s = [] {
    lt::specimen_options o;
    o.seed = 1;
    o.elements = 300;
    o.lattice = lt::lattice_kind::packed_spheres;
    o.r_mu = 0.6;
    o.packing.solid_fraction = 0.53;  // 300 spheres reach 0.546 (0.58 needs 1700: the walls' looser layer)
    return lt::build_specimen(lt::cylinder{0.035, 0.070}, o);
  }();
  return s;
}

// The packed-sphere parameters of docs/lattice.md (r_mu 0.6, E_mu 189.5 GPa),
// the paper's damage parameters.
lt::material packed_material() {
  lt::material m{189.5e9, 0.3, dbm::make_damage_parameters(50.0, 8e-5, 8.0)};
  m.snap_back = lt::snap_back_policy::raise_energy;
  return m;
}

// The ends (one minimum distance deep) shortened at `speed`, free laterally;
// returns the groups.
template <class L>
std::pair<int, int> compress(L& lat, const lt::specimen& s, double speed) {
  std::vector<int> bottom, top;
  for (int i = 0; i < s.element_count(); ++i) {
    if (s.position[i].z() < s.min_distance) bottom.push_back(i);
    else if (s.position[i].z() > 0.070 - s.min_distance) top.push_back(i);
  }
  const int b = lat.add_group("bottom", bottom), t = lat.add_group("top", top);
  lat.impose_velocity(b, dof::z, 0.5 * speed);
  lat.impose_velocity(t, dof::z, -0.5 * speed);
  return {b, t};
}

// The largest overlap of unbonded elements over the mean radius, by brute force.
template <class L>
double unbonded_overlap(const L& lat, const lt::specimen& s) {
  std::set<std::pair<int, int>> bonded;
  for (const auto& b : s.beams) bonded.emplace(b.i, b.j);
  double r_mean = 0, worst = 0;
  for (double r : s.radius) r_mean += r / double(s.radius.size());
  const auto& x = lat.positions();
  for (int i = 0; i < s.element_count(); ++i)
    for (int j = i + 1; j < s.element_count(); ++j) {
      const double delta = s.radius[i] + s.radius[j] - (x[j] - x[i]).norm();
      if (delta > worst && !bonded.count({i, j})) worst = delta;
    }
  return worst / r_mean;
}

struct compression_run {
  double peak = 0, end_stress = 0, end_strain = 0, softened_at = 0, overlap = 0, reported_overlap = 0,
         worst_balance = 0;
  int most_contacts = 0;
  long steps = 0;
  double dt_crit = 0;
};

// Shortened at `speed` to final_strain, well past the peak (the softening
// reaches 0.3 of the peak at about 0.15%): the broken specimen collapses.
// The unbonded overlap is the largest over the samples.
compression_run run_compression(bool contacts, double speed, double final_strain) {
  const auto& s = packed_cylinder();
  lt::integrator<double> lat(s, packed_material());
  if (contacts) lat.enable_contacts();
  const auto groups = compress(lat, s, speed);
  compression_run r;
  double peak_strain = 0;
  const double gauge = 0.070 - s.min_distance;  // about the distance of the end groups
  for (;;) {
    lat.run(200);
    // Compression positive.
    const double stress = -0.5 * (lat.reaction(groups.second)[2] - lat.reaction(groups.first)[2]) / s.section_area;
    const double strain = (lat.imposed_displacement(groups.first, dof::z) -
                           lat.imposed_displacement(groups.second, dof::z)) / gauge;
    if (stress > r.peak) r.peak = stress, peak_strain = strain;
    r.worst_balance = std::max(r.worst_balance, lat.energy().balance_error());
    r.most_contacts = std::max(r.most_contacts, lat.contact_count());
    r.reported_overlap = std::max(r.reported_overlap, lat.largest_contact_overlap());
    r.end_stress = stress, r.end_strain = strain;
    if (strain > peak_strain && stress < 0.3 * r.peak && r.softened_at == 0) r.softened_at = strain;
    r.overlap = std::max(r.overlap, unbonded_overlap(lat, s));
    if (strain > final_strain) break;
  }
  r.steps = lat.steps();
  r.dt_crit = double(lat.dt_crit());
  return r;
}

}  // namespace

TEST_CASE("contact: a packed cylinder compressed past its peak: no interpenetration with contacts") {
  const double speed = 1.0, final_strain = 0.03;
  const compression_run off = run_compression(false, speed, final_strain),
                        on = run_compression(true, speed, final_strain);
  MESSAGE("packed cylinder, 300 elements, " << speed << " m/s to strain " << final_strain
          << ": without contacts peak " << off.peak << " Pa, 0.3 of it at strain " << off.softened_at << ", "
          << off.steps << " steps, unbonded overlap " << off.overlap << " mean radius; with contacts peak " << on.peak
          << " Pa, 0.3 at " << on.softened_at << ", " << on.steps << " steps, unbonded overlap " << on.overlap
          << " (largest reported " << on.reported_overlap << "), up to " << on.most_contacts
          << " contacts, balance error " << on.worst_balance << " at most (without: " << off.worst_balance
          << "); dt_crit " << off.dt_crit << " s without, " << on.dt_crit << " s with contacts");
  CHECK(off.softened_at > 0);  // past the peak, through the softening
  CHECK(on.softened_at > 0);
  CHECK(on.most_contacts > 0);
  CHECK(off.overlap > on.overlap);
  CHECK(on.overlap < 0.1);
  CHECK(on.reported_overlap < 0.1);
  CHECK(lt::balance_holds(on.worst_balance));
}

TEST_CASE_TEMPLATE("contact: the same bits for 1 and 2 threads on a packed lattice in compression", M,
                   dbm::model<>, dbm::model<fx::all | fx::friction>) {
  const auto& s = packed_cylinder();
  const double mu = M::friction ? 0.5 : 0.0;
  auto run = [&](int threads) {
    dbm_test::set_threads(threads);
    lt::material m = packed_material();
    m.friction = mu;
    lt::integrator<double, M> lat(s, m);
    lat.set_parallel_threshold(0);
    lt::contact_options o;
    o.skin = 0.05;  // a short skin: many rebuilds along the run
    lat.enable_contacts(o);
    compress(lat, s, 2.0);  // to a strain of 1%, past the peak (0.23%) into the collapse
    int contacts = 0;
    double worst = 0;
    for (int k = 0; k < 200; ++k) {
      lat.run(50), contacts = std::max(contacts, lat.contact_count());
      worst = std::max(worst, lat.energy().balance_error());
    }
    return std::make_tuple(lat.positions(), lat.energy().contact, contacts, lat.contacts()->rebuilds(),
                           lat.contacts()->dissipated_friction(), worst);
  };
  const auto a = run(1), b = run(2);
  dbm_test::set_threads(2);
  MESSAGE("mu " << mu << ": up to " << std::get<2>(a) << " contacts, " << std::get<3>(a) << " rebuilds, "
          << std::get<4>(a) << " J dissipated by the contacts' friction, balance error " << std::get<5>(a)
          << " at most");
  CHECK(std::get<2>(a) > 0);
  CHECK(std::get<3>(a) > 1);
  for (std::size_t i = 0; i < std::get<0>(a).size(); ++i) REQUIRE(std::get<0>(a)[i] == std::get<0>(b)[i]);
  CHECK(std::get<1>(a) == std::get<1>(b));
  CHECK(std::get<4>(a) == std::get<4>(b));
  CHECK((std::get<4>(a) > 0) == (mu > 0));  // the slides dissipate, across rebuilds
  CHECK(lt::balance_holds(std::get<5>(a)));
}
#endif
