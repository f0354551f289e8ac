// Pipeline stage: higher-harmonic control of the flaps where the [active] section applies
// (issue 17; seed §7.5, Eqs. 7.64–7.74; PHYSICS.md §2.16): the uncontrolled trimmed solution of
// ForwardFlightStage seeds the rotor plant, T is identified by finite differences in its frozen
// wake, the relaxed updates re-solve the full wake–trim fixed point warm-started, and the last
// update's solution replaces the forward flight, so that the stress, noise and output stages
// evaluate the passive objectives with the converged flap input. Every update is a typed row
// (hhc_update) and T a row per identified matrix (hhc_transfer); see rotor_evaluation_stages.h.
#include <fmt/format.h>

#include "engine/control/rotor_plant.h"
#include "engine/core/errors.h"
#include "engine/problem/rotor/rotor_evaluation_stages.h"

namespace rotorstudy::problem {

namespace {

std::string Numbers(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? "," : "") + fmt::format("{:.17g}", v[i]);
  return s + "]";
}

std::string Matrix(const Eigen::MatrixXd& m) {
  std::string s = "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) s += (r ? "," : "") + Numbers(m.row(r).transpose());
  return s + "]";
}

std::vector<double> Values(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// The plant call at index `at` (none when the run ended before it).
control::RotorPlantCall CallAt(const std::vector<control::RotorPlantCall>& calls, std::size_t at) {
  return at < calls.size() ? calls[at] : control::RotorPlantCall{};
}

// The six 4/rev hub-load magnitudes, nondimensional as the outputs f4x … m4z.
nlohmann::json LoadMagnitudes(const rotor::ForwardFlightResult& r) {
  nlohmann::json j = nlohmann::json::object();
  for (int c = 0; c < 3; ++c) {
    j[kHubLoadNames[c]] = r.vibratory_nd.force_magnitude[c];
    j[kHubLoadNames[3 + c]] = r.vibratory_nd.moment_magnitude[c];
  }
  return j;
}

// The hhc_update rows and the detail of a run (complete or ended by a failed plant call).
void RecordRun(const control::HhcResult& r, const control::RotorPlant& plant,
               const std::string& control_name, RotorEvaluationState& state) {
  // Plant calls in order: the seeded start, the identification (n_u, or 2 n_u with central
  // differences, then the wake probes), then the updates.
  const int identification_calls = r.identification_calls;
  const std::vector<control::RotorPlantCall>& calls = plant.calls();
  nlohmann::json updates = nlohmann::json::array();
  for (const control::HhcUpdate& h : r.history) {
    const std::size_t at =
        h.update == 0 ? 0 : static_cast<std::size_t>(identification_calls + h.update);
    const control::RotorPlantCall c = CallAt(calls, at);
    ResultRow row;
    row.table = "hhc_update";
    row.numbers = {{"update", h.update},
                   {"cost", h.cost},
                   {"c_wu", h.c_wu},
                   {"peak_deg", h.peak_deg},
                   {"j_v", c.j_v},
                   {"j_p", c.power_w},
                   {"wake_updates", c.wake_updates},
                   {"wake_residual", c.wake_residual},
                   {"trim_residual", c.trim_residual},
                   {"periodicity_residual", c.periodicity_residual},
                   {"revolutions", c.revolutions},
                   {"accepted", h.accepted ? 1.0 : 0.0},
                   {"step_factor", h.step_factor}};
    row.texts = {{"u_deg", Numbers(h.u)}, {"z", Numbers(h.z)}};
    if (h.predicted.size() > 0) row.texts.emplace_back("z_predicted", Numbers(h.predicted));
    state.rows.push_back(row);
    nlohmann::json u = nlohmann::json::object();
    for (const auto& [k, v] : row.numbers) u[k] = v;
    u["cold_retry"] = c.cold_retry;
    u["u_deg"] = Values(h.u);
    u["z"] = Values(h.z);
    if (h.predicted.size() > 0) u["z_predicted"] = Values(h.predicted);
    updates.push_back(u);
  }
  for (const auto& [kind, t] :
       {std::pair{"identified", &r.initial_transfer}, std::pair{"probed", &r.probed_transfer},
        std::pair{"final", &r.transfer}, std::pair{"curvature", &r.curvature}}) {
    if (t->size() == 0) continue;
    ResultRow row;
    row.table = "hhc_transfer";
    row.numbers = {{"rows", static_cast<double>(t->rows())},
                   {"cols", static_cast<double>(t->cols())}};
    row.texts = {{"kind", kind}, {"matrix", Matrix(*t)}};
    state.rows.push_back(row);
  }
  // The wake probes: the last plant calls of the identification.
  nlohmann::json probes = nlohmann::json::array();
  for (std::size_t i = 0; i < r.probes.size(); ++i) {
    const control::HhcProbe& p = r.probes[i];
    const std::size_t at = static_cast<std::size_t>(identification_calls) - r.probes.size() + i + 1;
    const control::RotorPlantCall c = CallAt(calls, at);
    probes.push_back({{"u_deg", Values(p.u)},
                      {"z", Values(p.z)},
                      {"z_predicted", Values(p.predicted)},
                      {"scale", p.scale},
                      {"j_v", c.j_v},
                      {"j_p", c.power_w},
                      {"wake_updates", c.wake_updates},
                      {"wake_residual", c.wake_residual},
                      {"revolutions", c.revolutions}});
  }
  int identification_revolutions = 0;
  for (std::size_t i = 1; i < calls.size() && i <= static_cast<std::size_t>(identification_calls);
       ++i) {
    identification_revolutions += calls[i].revolutions;
  }
  const RotorActiveSettings& a = state.options->active;
  state.detail["hhc"] = {
      {"control", control_name},
      {"w_alpha", a.w_alpha},
      {"relaxation", a.relaxation},
      {"flap_limit_deg", a.flap_limit_deg},
      {"identification_step_deg", a.identification_step_deg},
      {"identification", r.curvature.rows() > 0
                             ? "central differences in the frozen wake (power's curvature)"
                             : "finite differences in the frozen wake"},
      {"identification_revolutions", identification_revolutions},
      {"wake_probes", probes},
      {"plant_solves", plant.solves()},
      {"safeguard", a.safeguard},
      {"final_update", r.history.empty() ? 0 : r.history[r.final_index].update},
      {"ok", r.ok},
      {"reason", r.reason},
      {"updates", updates}};
  nlohmann::json failed = nlohmann::json::array();
  for (const control::HhcFailedUpdate& f : r.failed_updates) {
    failed.push_back({{"update", f.update}, {"u_deg", Values(f.u)}, {"reason", f.reason}});
  }
  state.detail["hhc"]["failed_updates"] = failed;
  if (!r.ok && !calls.empty() && !calls.back().ok) {
    // The input whose re-solve ended the run, for the user to try it (eval --flap) and see why.
    const Eigen::VectorXd& u = calls.back().u_deg;
    state.detail["hhc"]["failed_input_deg"] = Values(u);
  }
}

}  // namespace

StageResult HhcStage(const RotorDesignContext&, RotorEvaluationState& state) {
  const RotorActiveSettings& active = state.options->active;
  if (!active.AppliesTo(state.condition_name)) return std::nullopt;
  if (state.Cancelled()) return EvaluationResult::Failed("cancelled");
  const rotor::RotorParameters& rotor = state.problem->configuration().rotor();
  control::RotorPlantSetup setup;
  setup.num_blades = rotor.num_blades;
  setup.reference_mass_kg_m = rotor.reference_mass_kg_m;
  setup.flight = state.flight;
  setup.aircraft = state.options->aircraft;
  setup.options = state.fidelity.flight;
  setup.control = active.Control();
  // The carpet the noise stage computes (the plant listens by compact sources whatever the path).
  setup.noise = StageNoiseOptions(state, state.forward_flight.trim.shaft_angle);
  setup.thickness_ratio = state.options->noise.thickness_ratio;
  setup.noise_observers = active.NoiseObservers();
  setup.carpet_margin_db = active.carpet_margin_db;
  setup.cancel = state.cancel;
  // Under noise control, the noise stage's j_n of the uncontrolled response (the controlled one's
  // is the noise stage's own output), so that the run states its change.
  std::vector<std::pair<std::string, double>> noise0;
  if (active.Controls(control::ControlQuantity::kNoise) &&
      state.options->noise.AppliesTo(state.condition_name)) {
    try {
      const rotor::acoustics::RotorNoiseResult n = StageNoise(state, state.forward_flight);
      noise0 = {{"j_n_uncontrolled", n.j_n}, {"bvispl_max_db_uncontrolled", n.loudest.level_db}};
    } catch (const InputError& e) {
      return state.FailedWithDetail(fmt::format("acoustics: {}", e.what()));
    }
  }
  control::RotorPlant plant(*state.model, setup);
  const Eigen::VectorXd u0 = state.options->flaps.input_deg;
  Eigen::VectorXd z0;
  try {
    z0 = plant.Seed(u0, std::move(state.forward_flight));
  } catch (const InputError& e) {
    return state.FailedWithDetail(fmt::format("hhc: {}", e.what()));
  }
  const Eigen::MatrixXd q = plant.Weights(z0, active.w_alpha, active.vibration_weights);
  const control::Plant identify = plant.AsIdentificationPlant();
  // The response of the final input: the last accepted update's (a rejected one is not adopted).
  // The uncontrolled values are those of the plant's start.
  rotor::ForwardFlightResult kept;
  double j_v0 = 0.0, j_p0 = 0.0;
  nlohmann::json loads0;
  const control::UpdateObserver keep = [&](const control::HhcUpdate& h) {
    if (h.update == 0) {
      j_v0 = plant.last().j_v;
      j_p0 = plant.last().power_w;
      loads0 = LoadMagnitudes(plant.last());
    }
    if (h.accepted) kept = plant.last();
  };
  control::HhcSettings settings = active.Controller();
  // Without a free wake the identification is the plant itself: nothing for a probe to correct.
  if (setup.options.inflow != rotor::ForwardInflow::kFreeWake) settings.wake_probes = 0;
  if (active.Controls(control::ControlQuantity::kPower)) {
    // The power ratio's curvature is modelled (central differences in the identification).
    const std::vector<control::ControlQuantity> c = active.Control();
    const std::vector<int> sizes = plant.VectorSizes();
    int at = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (c[i] == control::ControlQuantity::kPower) settings.curvature_outputs.push_back(at);
      at += sizes[i];
    }
  }
  const control::HhcResult r =
      control::RunHhc(plant.AsPlant(), u0, q, settings, std::nullopt, &identify, keep);
  RecordRun(r, plant, active.control, state);
  state.detail["hhc"]["hub_loads_uncontrolled"] = loads0;
  if (active.Controls(control::ControlQuantity::kNoise)) {
    state.detail["hhc"]["noise_observers"] = control::ToString(setup.noise_observers);
    state.detail["hhc"]["carpet_points"] = plant.carpet_points();
  }
  if (!r.ok) {
    if (state.Cancelled()) return EvaluationResult::Failed("cancelled");
    return state.FailedWithDetail(fmt::format("hhc: {}", r.reason));
  }
  // The passive evaluation of the converged input: the final (last accepted) update's solution
  // and flap input.
  const control::HhcUpdate& final = r.history[r.final_index];
  plant.ApplyInput(final.u);
  state.forward_flight = std::move(kept);
  state.detail["hhc"]["hub_loads_controlled"] = LoadMagnitudes(state.forward_flight);
  state.detail["hhc"]["forward_flight"] = {{"message", state.forward_flight.message},
                                           {"revolutions", state.forward_flight.revolutions},
                                           {"wake_updates", state.forward_flight.wake_updates},
                                           {"wake_residual", state.forward_flight.wake_residual}};
  const control::HhcUpdate& first = r.history.front();
  const control::HhcUpdate& last = r.history.back();
  state.hhc_outputs = {{"hhc_updates", static_cast<double>(last.update)},
                       {"hhc_final_update", static_cast<double>(final.update)},
                       {"hhc_cost_initial", first.cost},
                       {"hhc_cost_final", final.cost},
                       {"hhc_c_wu", final.c_wu},
                       {"hhc_plant_solves", static_cast<double>(plant.solves())},
                       {"j_v_uncontrolled", j_v0},
                       {"j_p_uncontrolled", j_p0}};
  state.hhc_outputs.insert(state.hhc_outputs.end(), noise0.begin(), noise0.end());
  return std::nullopt;
}

void AppendHhcOutputSpecs(std::vector<OutputSpec>* specs) {
  specs->push_back({"hhc_updates", "-", "HHC controller updates run ([active] updates)"});
  specs->push_back({"hhc_cost_initial", "-",
                    "HHC cost J = z^T Q z + c_wu u^T u (Eq. 7.65) of the uncontrolled response, "
                    "each control vector's Q normalized to J = 1 there"});
  specs->push_back({"hhc_final_update", "-",
                    "the update whose input is final: the last one the safeguard accepted (0: "
                    "none, the prescribed input)"});
  specs->push_back({"hhc_cost_final", "-", "the same J at the final input"});
  specs->push_back({"hhc_c_wu", "-", "input weight c_wu of the final update (Eq. 7.72)"});
  specs->push_back(
      {"hhc_plant_solves", "-", "periodic re-solves of the HHC run (identification and updates)"});
  specs->push_back({"j_v_uncontrolled", "-", "j_v with the flaps at their prescribed input"});
  specs->push_back({"j_p_uncontrolled", "W", "j_p with the flaps at their prescribed input"});
  specs->push_back({"j_n_uncontrolled", "Pa",
                    "under noise control, j_n with the flaps at their prescribed input"});
  specs->push_back({"bvispl_max_db_uncontrolled", "dB",
                    "under noise control, bvispl_max_db with the flaps at their prescribed input"});
}

}  // namespace rotorstudy::problem
