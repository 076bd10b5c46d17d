// dbm — adaptive reference rule for the curvilinear excess, on GNU GSL.
//
// Opt-in: GSL is GPL-licensed and compiled, so it stays out of the core.
// Link the CMake target dbm::gsl (which brings GSL::gsl) to use it.  This is a
// verification tool (tests, benchmarks, accuracy tables), not a hot-path rule:
// it allocates a workspace per call and evaluates in double whatever T is.
#pragma once

#include <dbm/curvilinear.hpp>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace dbm {
namespace curvilinear {

/// gsl_integration_qag, 61-point Gauss-Kronrod, relative tolerance 1e-13.
struct gsl_adaptive {
  static constexpr double relative_tolerance = 1e-13;
};

template <>
struct rule_traits<gsl_adaptive> {
  static constexpr const char* name = "gsl_adaptive";

  template <class T>
  static T excess(const T& L, const end_slopes<T>& s) {
    const double sl[4] = {double(s.a_y), double(s.b_y), double(s.a_z), double(s.b_z)};
    if (sl[0] == 0 && sl[1] == 0 && sl[2] == 0 && sl[3] == 0) return T(0);
    gsl_function f;
    f.function = &integrand;
    f.params = const_cast<double*>(sl);
    std::unique_ptr<gsl_integration_workspace, void (*)(gsl_integration_workspace*)> ws(
        gsl_integration_workspace_alloc(limit), &gsl_integration_workspace_free);
    double result = 0, abserr = 0;
    // GSL's default handler aborts the process; report through the status instead.
    gsl_error_handler_t* old = gsl_set_error_handler_off();
    const int status = gsl_integration_qag(&f, 0.0, 1.0, 0.0, gsl_adaptive::relative_tolerance,
                                           limit, GSL_INTEG_GAUSS61, ws.get(), &result, &abserr);
    gsl_set_error_handler(old);
    if (status != GSL_SUCCESS)
      throw std::runtime_error(std::string("dbm::curvilinear::gsl_adaptive: ") +
                               gsl_strerror(status));
    return L * T(result);
  }

private:
  static constexpr size_t limit = 200;
  static double integrand(double t, void* params) {
    const double* sl = static_cast<const double*>(params);
    const double p = detail::hermite_p(t), q = detail::hermite_q(t);
    const double yp = sl[0] * p + sl[1] * q, zp = sl[2] * p + sl[3] * q;
    return detail::curvilinear_integrand(yp * yp + zp * zp);
  }
};

}  // namespace curvilinear
}  // namespace dbm
