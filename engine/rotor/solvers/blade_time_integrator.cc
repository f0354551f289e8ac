// RK4 or CVODE over the forward-flight revolutions; see blade_time_integrator.h.
#include "engine/rotor/solvers/blade_time_integrator.h"

#include <fmt/format.h>

#include "engine/core/option_check.h"
#include "engine/rotor/response/cvode_integrator.h"

namespace rotorstudy::rotor {

const char* ToString(TimeIntegratorMethod m) {
  switch (m) {
    case TimeIntegratorMethod::kRk4:
      return "rk4";
    case TimeIntegratorMethod::kCvodeAdams:
      return "cvode_adams";
    case TimeIntegratorMethod::kCvodeBdf:
      return "cvode_bdf";
  }
  return "unknown";
}

bool TimeIntegration::IsValid(std::string* why) const {
  const OptionCheck check("TimeIntegration", why);
  const int k = static_cast<int>(method);
  if (k < 0 || k > 2) return check.Fail("method", k, "must be 0 (RK4), 1 (CVODE Adams) or 2 (BDF)");
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1e-2)) {
    return check.Fail("relative_tolerance", relative_tolerance, "must be in (0, 0.01)");
  }
  if (!(absolute_tolerance > 0.0 && absolute_tolerance < 1e-2)) {
    return check.Fail("absolute_tolerance", absolute_tolerance, "must be in (0, 0.01)");
  }
  return true;
}

BladeTimeIntegrator::BladeTimeIntegrator(const BladeAeroelasticModel& model,
                                         const TimeIntegration& integration)
    : model_(model), integration_(integration), rk4_(model) {}

bool BladeTimeIntegrator::Integrate(double psi0, double dpsi, int steps,
                                    const BladeControls& controls, const FlightInputs& flight,
                                    double* state, StallSwitch* switches,
                                    const StepRecorder& record, std::string* why) {
  if (integration_.method == TimeIntegratorMethod::kRk4) {
    rk4_.Integrate(psi0, dpsi, steps, controls, flight, state, switches, record);
    return true;
  }
  CvodeIntegratorOptions o;
  o.relative_tolerance = integration_.relative_tolerance;
  o.absolute_tolerance = integration_.absolute_tolerance;
  o.stiff = integration_.method == TimeIntegratorMethod::kCvodeBdf;
  const CvodeIntegration r =
      IntegrateWithCvode(model_, o, psi0, dpsi, steps, controls, flight, state, switches, record);
  cvode_rhs_ += r.rhs_evaluations + r.snapshot_evaluations;
  if (!r.ok && why != nullptr) *why = r.message;
  return r.ok;
}

}  // namespace rotorstudy::rotor
