// Which integrator advances the blade over the revolutions of the forward-flight shooting, and
// its tolerances: the fixed-step RK4 of response/blade_integrator.h (PHYSICS.md §2.9 [REC], the
// production default) or SUNDIALS CVODE with adaptive error control (response/cvode_integrator.h)
// output at the same azimuth grid (issue "SUNDIALS does real work", item 2; docs/physics.md §4.2
// "Time integrator" says which is faster at equal accuracy). Kept apart from the integrators so
// that the options header of the forward flight needs no SUNDIALS.
#pragma once

#include <string>

namespace rotorstudy::rotor {

enum class TimeIntegratorMethod : int {
  kRk4 = 0,         // fixed-step RK4 at azimuth_step_deg (the production default)
  kCvodeAdams = 1,  // CVODE Adams–Moulton with fixed-point iteration (non-stiff)
  kCvodeBdf = 2,    // CVODE BDF with a dense Newton solve (stiff)
};
const char* ToString(TimeIntegratorMethod m);

struct TimeIntegration {
  TimeIntegratorMethod method = TimeIntegratorMethod::kRk4;
  // CVODE only: the local error test |e_i| <= rtol |y_i| + atol on every state (modal coordinates
  // [m] ~1e-2, rates [m] per rad, RFA aerodynamic states). The output grid (where the stall
  // switches advance and the loads are sampled) stays azimuth_step_deg.
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;
  bool IsValid(std::string* why) const;
};

}  // namespace rotorstudy::rotor
