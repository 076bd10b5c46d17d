// Single-beam mixed-mode check (paper 2.6, Fig. 5), float and double.
#include <dbm/verify/single_beam.hpp>

#include "support.hpp"

#include <limits>
#include <string>
#include <vector>

namespace {
std::vector<double> betas() {
  std::vector<double> b{0.0};
  for (int i = 0; i <= 30; ++i) b.push_back(std::pow(10.0, -3.0 + 6.0 * i / 30));
  b.push_back(std::numeric_limits<double>::infinity());
  return b;
}
}  // namespace

TEST_CASE_TEMPLATE("single beam: G~_f monotone, bounded, with the pure-mode limits", T, float,
                   double) {
  dbm::verify::single_beam_setup s;
  s.steps = 2000;
  const double G_I = s.G_f_I, G_II = s.alpha * s.G_f_I;  // A_voronoi = A: G_f,I* = G_f,I
  const double eps = std::numeric_limits<T>::epsilon();
  double previous = 0;
  for (double beta : betas()) {
    const auto r = dbm::verify::run_single_beam<T>(s, beta);
    CAPTURE(beta);
    CHECK(r.broke);
    CHECK(r.Gf_mixed >= previous);
    CHECK(r.Gf_mixed >= G_I * (1 - 4 * eps));
    CHECK(r.Gf_mixed <= G_II * (1 + 4 * eps));
    CHECK(r.Gf_I_part <= G_I * (1 + 4 * eps));
    CHECK(r.Gf_II_part <= G_II * (1 + 4 * eps));
    // Measured parts stay below their pure-mode values too.
    CHECK(r.W_I >= 0);
    CHECK(r.W_II >= -1e-9 * G_I);
    previous = r.Gf_mixed;
  }
  const auto I = dbm::verify::run_single_beam<T>(s, 0.0);
  const auto II = dbm::verify::run_single_beam<T>(s, std::numeric_limits<double>::infinity());
  DBM_CHECK_CLOSE(I.Gf_mixed, G_I, 4 * eps, 0);
  DBM_CHECK_CLOSE(II.Gf_mixed, G_II, 4 * eps, 0);
  CHECK(I.W_II == 0);
  CHECK(std::abs(II.W_I) <= 1e-9 * G_I);
  for (double beta : betas()) {
    const auto r = dbm::verify::run_single_beam<T>(s, beta);
    CHECK(r.W_I <= I.W_I * (1 + 1e-6));
    CHECK(r.W_II <= II.W_II * (1 + 1e-6));
  }
}

TEST_CASE_TEMPLATE("single beam: dissipated energy against the law's prediction", T, float,
                   double) {
  // The dissipated energy is rho(beta) (G~_f - K~ de~ lambda / 100): the cut-off
  // tail, and the ratio of the beam's stored energy to the law's secant energy
  // (docs/single-beam.md).  The remaining difference is the trapezoid rule over
  // the 2000 increments: measured max 2.0e-5 (double) and 4.6e-5 (float) over the
  // 33 mixities; the bound 1e-4 leaves a factor 2 for other compilers.
  dbm::verify::single_beam_setup s;
  s.steps = 2000;
  for (double beta : betas()) {
    const auto r = dbm::verify::run_single_beam<T>(s, beta);
    CAPTURE(beta);
    DBM_CHECK_CLOSE(r.W_dissipated, r.W_predicted, 1e-4, 0);
    // The kernel's own accounting (dD times the stored energy after the step) is
    // first order in the increment: measured 4.2e-3 at 2000 increments.
    DBM_CHECK_CLOSE(r.W_kernel_I + r.W_kernel_II, r.W_dissipated, 1e-2, 0);
  }
  // Independent hand evaluation of the two ends.  The cut-off drops a share
  // (G - K de^2 / 2) / (100 G) of the law's energy.
  const double K_I = s.E0 / s.L0, de_I = s.eps_e_I * s.L0, G_I = s.G_f_I;
  const double K_t = s.E0 / ((1 + s.nu) * s.L0), de_II = s.alpha * de_I, G_II = s.alpha * G_I;
  const double kept_I = 1 - (G_I - K_I * de_I * de_I / 2) / (100 * G_I);      // 0.99025
  const double kept_II = 1 - (G_II - K_t * de_II * de_II / 2) / (100 * G_II);  // 0.99104
  // Pure tension: the beam's stiffness is the law's.
  const auto I = dbm::verify::run_single_beam<T>(s, 0.0);
  DBM_CHECK_CLOSE(I.W_dissipated, kept_I * G_I, 1e-4, 0);
  // Pure torsion: the beam's torsional stiffness per area is K_torsion / 4
  // (docs/model.md section 5).
  const auto II = dbm::verify::run_single_beam<T>(s, std::numeric_limits<double>::infinity());
  DBM_CHECK_CLOSE(II.W_dissipated, 0.25 * kept_II * G_II, 1e-4, 0);
}

TEST_CASE("single beam: the dissipation converges with the number of increments") {
  dbm::verify::single_beam_setup coarse, fine;
  coarse.steps = 1000;
  fine.steps = 8000;
  for (double beta : {0.0, 1.0, 10.0}) {
    const auto c = dbm::verify::run_single_beam<double>(coarse, beta);
    const auto f = dbm::verify::run_single_beam<double>(fine, beta);
    CAPTURE(beta);
    // 8x the increments: measured error ratios 0.044, 0.062, 0.275 (the step in which
    // the beam breaks leaves a first-order term of 1% of the peak force).
    CHECK(std::abs(f.W_dissipated / f.W_predicted - 1) <
          0.5 * std::abs(c.W_dissipated / c.W_predicted - 1) + 1e-9);
  }
}

// ---- every mode: proportional paths, the published law and the energy-conjugate
// variant (docs/single-beam.md, "Every mode") ---------------------------------------

namespace {
namespace fx = dbm::effect;
using published = dbm::model<fx::damage | fx::mode_II | fx::torsion>;
using conjugate = dbm::model<fx::damage | fx::mode_II | fx::torsion | fx::energy_conjugate>;
using dbm::verify::path_family;
}  // namespace

TEST_CASE_TEMPLATE("single beam, every mode: the energy-conjugate variant dissipates its promise", T, float,
                   double) {
  dbm::verify::single_beam_setup s;
  s.steps = 2000;
  // Double: within 1e-3 of G~_f - K~ de~ lambda / 100 at every mixity of the
  // three families with a constant mixity (measured 1.5e-6 at 20000
  // increments); float: the same bound.
  double worst = 0;
  for (path_family f : {path_family::tension_torsion, path_family::tension_bending, path_family::tension_shear}) {
    for (int i = 0; i <= 12; ++i) {
      const double phi = 1.5707963267948966 * i / 12;
      const auto r = dbm::verify::run_single_beam_path<conjugate, T>(s, dbm::verify::family_path(f, s, phi));
      const std::string family = dbm::verify::path_family_name(f);
      CAPTURE(family);
      CAPTURE(phi);
      REQUIRE(r.broke);
      // The mixity is the family's tan(phi) and does not drift.
      if (i < 12) {
        // The elongation comes from positions: rounding of eps L0 against an
        // opening of de_I = eps_e_I L0 at onset.
        const double rounding = 4 * std::numeric_limits<T>::epsilon() / s.eps_e_I;
        DBM_CHECK_CLOSE(r.beta_onset, std::tan(phi), 1e-4 + rounding, 1e-6);
        DBM_CHECK_CLOSE(r.beta_break, r.beta_onset, 1e-4 + rounding, 1e-9);
      } else {
        CHECK(std::isinf(r.beta_onset));
        CHECK(std::isinf(r.beta_break));
      }
      worst = std::max(worst, std::abs(r.W_dissipated / r.promise - 1));
      DBM_CHECK_CLOSE(r.W_dissipated, r.promise, 1e-3, 0);
    }
  }
  MESSAGE("worst |W / promise - 1| = " << worst);
  // Random directions of all seven rates: up to 0.1 rad of rotation at rupture,
  // where the kinematics' angles leave proportionality at second order, so the
  // mixity drifts by up to 4% between onset and break.  The dissipation stays
  // within 1% of the promise at onset (measured 0.6%).
  for (unsigned seed = 0; seed < 8; ++seed) {
    const auto r = dbm::verify::run_single_beam_path<conjugate, T>(
        s, dbm::verify::family_path(path_family::random_direction, s, 0, seed));
    CAPTURE(seed);
    REQUIRE(r.broke);
    DBM_CHECK_CLOSE(r.W_dissipated, r.promise, 1e-2, 0);
  }
}

TEST_CASE("single beam, every mode: what the published law dissipates (measured, so that a change is seen)") {
  dbm::verify::single_beam_setup s;
  s.steps = 2000;
  auto ratio = [&](path_family f, double phi) {
    const auto r = dbm::verify::run_single_beam_path<published, double>(s, dbm::verify::family_path(f, s, phi));
    REQUIRE(r.broke);
    return r.W_dissipated / r.promise;
  };
  const double half_pi = 1.5707963267948966;
  // Pure tension: the promise.
  CHECK(std::abs(ratio(path_family::tension_torsion, 0) - 1) < 1e-3);
  // Pure torsion: a quarter (the beam's torsional traction stiffness is K_torsion / 4).
  CHECK(std::abs(ratio(path_family::tension_torsion, half_pi) - 0.25) < 1e-3);
  // Pure C-shaped bending and S-shaped shear of this beam (L0 / r = 10): the
  // mode II* opening is of second order in the rotations, the energy stored at
  // its elastic limit far above the law's (measured 33.8 and 227.6 times the
  // promise at 20000 increments).
  const double C = ratio(path_family::tension_bending, half_pi), S = ratio(path_family::tension_shear, half_pi);
  MESSAGE("published law, pure bending: " << C << " x the promise, pure shear: " << S);
  CHECK(std::abs(C / 33.84 - 1) < 0.02);
  CHECK(std::abs(S / 227.6 - 1) < 0.02);
}
