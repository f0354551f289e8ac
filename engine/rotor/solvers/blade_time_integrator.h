// The revolutions of the forward-flight shooting advanced by the integrator a TimeIntegration
// names (solvers/time_integration.h): fixed-step RK4 (response/blade_integrator.h) or CVODE
// (response/cvode_integrator.h), behind the call of BladeIntegrator::Integrate (a record of the
// blade at the start of every output step, the ONERA switches advanced at its end).
#pragma once

#include <string>

#include "engine/rotor/aeroelastic/aeroelastic_model.h"
#include "engine/rotor/response/blade_integrator.h"
#include "engine/rotor/solvers/time_integration.h"

namespace rotorstudy::rotor {

class BladeTimeIntegrator {
 public:
  // The model must outlive the integrator.
  BladeTimeIntegrator(const BladeAeroelasticModel& model, const TimeIntegration& integration);

  // `steps` output steps of dpsi [rad] from psi0 (RK4: one step each), calling `record` (if set)
  // at the start of each. False (with *why) when CVODE stopped; the state is then not advanced
  // to the end.
  bool Integrate(double psi0, double dpsi, int steps, const BladeControls& controls,
                 const FlightInputs& flight, double* state, StallSwitch* switches,
                 const StepRecorder& record = {}, std::string* why = nullptr);
  // Right-hand sides so far, the snapshots of the records included (RK4 shares them with the
  // first stage; CVODE evaluates them besides its own).
  long long rhs_evaluations() const { return rk4_.rhs_evaluations() + cvode_rhs_; }

 private:
  const BladeAeroelasticModel& model_;
  TimeIntegration integration_;
  BladeIntegrator rk4_;
  long long cvode_rhs_ = 0;
};

}  // namespace rotorstudy::rotor
