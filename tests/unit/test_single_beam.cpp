// Single-beam mixed-mode check (paper 2.6, Fig. 5), float and double.
#include <dbm/verify/single_beam.hpp>

#include "support.hpp"

#include <limits>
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
