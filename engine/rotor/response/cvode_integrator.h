// The coupled blade model integrated in azimuth by SUNDIALS CVODE with adaptive error control
// (Adams–Moulton with fixed-point iteration, or BDF with a dense Newton solve), output at a fixed
// azimuth grid — the reference solution the fixed-step RK4 of blade_integrator.h is checked
// against (issue "SUNDIALS does real work", items 2–3), and the forward flight's integrator with
// `integrator` = cvode (solvers/blade_time_integrator.h). The ONERA case logic is advanced once
// per output step, as the RK4 path does per step, and the integrator is restarted there when a
// switch changed its phase or sign (the right-hand side then jumps).
#pragma once

#include <string>

#include "engine/rotor/aeroelastic/aeroelastic_model.h"
#include "engine/rotor/response/blade_integrator.h"

namespace rotorstudy::rotor {

struct CvodeIntegratorOptions {
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-10;  // on every state (modal coordinates ~1e-2, RFA states)
  bool stiff = false;                 // false: Adams + fixed point; true: BDF + dense Newton
  long max_steps_per_output = 100000;
};

// What an integration did, or why it stopped.
struct CvodeIntegration {
  bool ok = true;
  std::string message;
  long internal_steps = 0;
  long rhs_evaluations = 0;       // CVODE's own, including finite-difference Jacobians
  long snapshot_evaluations = 0;  // model evaluations of the records (one per output step)
  long restarts = 0;              // CVodeReInit after a switch changed
};

// Integrates `steps` output intervals of dpsi [rad] from psi0, calling `record` at the start of
// each interval (and never at the end), as BladeIntegrator::Integrate does. The state advances in
// place; `switches` may be null (attached flow).
CvodeIntegration IntegrateWithCvode(const BladeAeroelasticModel& model,
                                    const CvodeIntegratorOptions& options, double psi0, double dpsi,
                                    int steps, const BladeControls& controls,
                                    const FlightInputs& flight, double* state,
                                    StallSwitch* switches, const StepRecorder& record = {});

}  // namespace rotorstudy::rotor
