// CVODE integration of the coupled blade model; see cvode_integrator.h.
#include "engine/rotor/response/cvode_integrator.h"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <memory>

namespace rotorstudy::rotor {
namespace {

struct RhsData {
  const BladeAeroelasticModel* model;
  const BladeControls* controls;
  const FlightInputs* flight;
  const StallSwitch* switches;
};

int Rhs(sunrealtype psi, N_Vector y, N_Vector ydot, void* user_data) {
  const auto* d = static_cast<const RhsData*>(user_data);
  d->model->Derivative(psi, N_VGetArrayPointer(y), *d->controls, *d->flight, d->switches,
                       N_VGetArrayPointer(ydot));
  return 0;
}

// Owns the SUNDIALS objects of one integration.
struct Cvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear = nullptr;
  SUNNonlinearSolver nonlinear = nullptr;
  ~Cvode() {
    if (mem) CVodeFree(&mem);
    if (nonlinear) SUNNonlinSolFree(nonlinear);
    if (linear) SUNLinSolFree(linear);
    if (matrix) SUNMatDestroy(matrix);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

}  // namespace

CvodeIntegration IntegrateWithCvode(const BladeAeroelasticModel& model,
                                    const CvodeIntegratorOptions& options, double psi0, double dpsi,
                                    int steps, const BladeControls& controls,
                                    const FlightInputs& flight, double* state,
                                    StallSwitch* switches, const StepRecorder& record) {
  CvodeIntegration out;
  auto fail = [&](const std::string& what, int flag) {
    out.ok = false;
    out.message = fmt::format("CVODE: {} (flag {})", what, flag);
    return out;
  };
  const int n = model.StateSize();
  Cvode c;
  if (int f = SUNContext_Create(nullptr, &c.ctx); f != 0) return fail("SUNContext_Create", f);
  c.y = N_VNew_Serial(n, c.ctx);
  std::copy(state, state + n, N_VGetArrayPointer(c.y));
  c.mem = CVodeCreate(options.stiff ? CV_BDF : CV_ADAMS, c.ctx);
  if (c.mem == nullptr) return fail("CVodeCreate", -1);
  RhsData data{&model, &controls, &flight, switches};
  if (int f = CVodeInit(c.mem, Rhs, psi0, c.y); f != CV_SUCCESS) return fail("CVodeInit", f);
  CVodeSetUserData(c.mem, &data);
  CVodeSStolerances(c.mem, options.relative_tolerance, options.absolute_tolerance);
  CVodeSetMaxNumSteps(c.mem, options.max_steps_per_output);
  if (options.stiff) {
    c.matrix = SUNDenseMatrix(n, n, c.ctx);
    c.linear = SUNLinSol_Dense(c.y, c.matrix, c.ctx);
    if (int f = CVodeSetLinearSolver(c.mem, c.linear, c.matrix); f != CV_SUCCESS) {
      return fail("CVodeSetLinearSolver", f);
    }
  } else {
    c.nonlinear = SUNNonlinSol_FixedPoint(c.y, 0, c.ctx);
    if (int f = CVodeSetNonlinearSolver(c.mem, c.nonlinear); f != CV_SUCCESS) {
      return fail("CVodeSetNonlinearSolver", f);
    }
  }
  // Counters restart with every CVodeReInit: accumulate them before.
  auto accumulate = [&] {
    long nst = 0, nfe = 0, nfe_ls = 0;
    CVodeGetNumSteps(c.mem, &nst);
    CVodeGetNumRhsEvals(c.mem, &nfe);
    if (options.stiff) CVodeGetNumLinRhsEvals(c.mem, &nfe_ls);
    out.internal_steps += nst;
    out.rhs_evaluations += nfe + nfe_ls;
  };
  BladeSnapshot snapshot = model.MakeSnapshot();
  std::vector<double> derivative(static_cast<std::size_t>(n));
  std::vector<StallSwitch> before;
  for (int s = 0; s < steps; ++s) {
    const double psi = psi0 + s * dpsi;
    double* y = N_VGetArrayPointer(c.y);
    if (record) {
      model.Evaluate(psi, y, controls, flight, switches, derivative.data(), &snapshot);
      ++out.snapshot_evaluations;
      record(s, psi, y, snapshot);
    }
    sunrealtype reached = psi;
    const int f = CVode(c.mem, psi + dpsi, c.y, &reached, CV_NORMAL);
    if (f < 0) return fail(fmt::format("step to psi = {:.6g} rad", psi + dpsi), f);
    if (switches != nullptr) {
      before.assign(switches, switches + model.num_strips());
      model.UpdateStall(psi + dpsi, N_VGetArrayPointer(c.y), controls, flight, dpsi, switches);
      bool changed = false;
      for (int i = 0; i < model.num_strips(); ++i) {
        changed =
            changed || before[i].phase != switches[i].phase || before[i].sign != switches[i].sign;
      }
      if (changed) {  // the right-hand side jumps: restart from the interpolated state
        accumulate();
        ++out.restarts;
        if (int f = CVodeReInit(c.mem, psi + dpsi, c.y); f != CV_SUCCESS) {
          return fail("CVodeReInit", f);
        }
      }
    }
  }
  accumulate();
  std::copy(N_VGetArrayPointer(c.y), N_VGetArrayPointer(c.y) + n, state);
  return out;
}

}  // namespace rotorstudy::rotor
