// Pipeline stage: the trimmed periodic forward flight at the condition and fidelity (seed §6.4)
// and its detail (solver status, wake history, residuals, trim); see rotor_evaluation_stages.h.
#include <numbers>

#include "engine/core/constants.h"
#include "engine/problem/rotor/rotor_evaluation_stages.h"
#include "engine/rotor/trim/propulsive_trim.h"

namespace rotorstudy::problem {

StageResult ForwardFlightStage(const RotorDesignContext& design, RotorEvaluationState& state) {
  if (state.Cancelled()) return EvaluationResult::Failed("cancelled");
  const rotor::RotorParameters& rotor = state.problem->configuration().rotor();
  const RotorActiveSettings& active = state.options->active;
  const bool noise_control =
      active.AppliesTo(state.condition_name) && active.Controls(control::ControlQuantity::kNoise);
  state.fidelity.flight.record_acoustic_sources =
      state.options->noise.AppliesTo(state.condition_name) || noise_control;
  const RotorFidelity& fid = state.fidelity;
  rotor::AeroelasticOptions model_options = fid.model;
  model_options.flaps = BladeFlaps(state.options->flaps, rotor.reference_mass_kg_m);
  const rotor::BladeAeroelasticModel& model = state.model.emplace(
      design.structure.analysis, rotor.chord_m, model_options, design.reference_axis_offset);
  state.forward_flight =
      rotor::SolveForwardFlight(model, rotor.num_blades, rotor.reference_mass_kg_m, state.flight,
                                state.options->aircraft, fid.flight, state.cancel);
  const rotor::ForwardFlightResult& ff = state.forward_flight;
  nlohmann::json wake_history = nlohmann::json::array();
  for (const rotor::WakeUpdateRecord& w : ff.wake_history) {
    const rotor::VibratoryHubLoads& l = w.vibratory_nd;
    wake_history.push_back({{"update", w.update},
                            {"circulation_residual", w.circulation_residual},
                            {"circulation_max", w.circulation_max},
                            {"residual_at", {w.residual_azimuth, w.residual_station}},
                            {"geometry_rms_m", w.geometry_rms_m},
                            {"geometry_max_m", w.geometry_max_m},
                            {"trim_iterations", w.trim_iterations},
                            {"full_tolerance", w.full_tolerance},
                            {"f4x", l.force_magnitude[0]},
                            {"f4y", l.force_magnitude[1]},
                            {"f4z", l.force_magnitude[2]},
                            {"m4x", l.moment_magnitude[0]},
                            {"m4y", l.moment_magnitude[1]},
                            {"m4z", l.moment_magnitude[2]},
                            {"j_v", w.j_v},
                            {"j_p", w.power_w}});
  }
  nlohmann::json trim_residuals;
  for (int i = 0; i < 6; ++i) trim_residuals[rotor::TrimResidualName(i)] = ff.trim_residuals[i];
  state.detail["forward_flight"] = {{"status", rotor::ToString(ff.termination)},
                                    {"message", ff.message},
                                    {"iterations", ff.iterations},
                                    {"revolutions", ff.revolutions},
                                    {"jacobians", ff.jacobians},
                                    {"wake_updates", ff.wake_updates},
                                    {"wake_solver", rotor::ToString(fid.flight.wake_solver)},
                                    {"wake_residual", ff.wake_residual},
                                    {"wake_stop", rotor::ToString(ff.wake_stop)},
                                    {"wake_geometry_rms_m", ff.wake_geometry_rms_m},
                                    {"wake_history", wake_history},
                                    {"rhs_evaluations", ff.rhs_evaluations},
                                    {"periodicity_residual", ff.periodicity_residual},
                                    {"trim_residuals", trim_residuals},
                                    {"trim",
                                     {{"alpha_deg", ff.trim.shaft_angle / kDeg},
                                      {"collective_deg", ff.trim.collective / kDeg},
                                      {"cyclic_cos_deg", ff.trim.cyclic_cos / kDeg},
                                      {"cyclic_sin_deg", ff.trim.cyclic_sin / kDeg},
                                      {"tail_thrust_n", ff.trim.tail_thrust_n},
                                      {"roll_deg", ff.trim.roll / kDeg}}}};
  if (ff.termination == rotor::ResponseTermination::kCancelled) {
    return EvaluationResult::Failed("cancelled");
  }
  if (!ff.converged()) return state.FailedWithDetail(ff.message);
  return std::nullopt;
}

}  // namespace rotorstudy::problem
