// The rotor evaluator; see rotor_evaluator.h.
#include "engine/problem/rotor/rotor_evaluator.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <numbers>

#include "engine/core/constants.h"
#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/problem/rotor/rotor_design_context.h"
#include "engine/problem/rotor/rotor_evaluation_stages.h"

namespace rotorstudy::problem {

namespace {

// Bumped whenever the aeroelastic, stability, trim or stress models change their results.
// 2: the dual-peak wake switch is blended (WakeSettings::dual_peak_blend), the circulation
// under-relaxed between wake updates (ForwardFlightOptions::wake_circulation_relaxation) and up
// to 6 Jacobians per solve (ForwardFlightOptions::max_jacobians, was 3).
// 3: the wake–trim coupling is a fixed point iterated to a tolerance (KINSOL Anderson
// acceleration on the circulation the wake carries; ForwardFlightOptions::
// wake_circulation_tolerance) instead of 4 updates, with Squire/Bhagwat–Leishman core growth of
// the tip vortices (WakeSettings::core_growth); a solve that does not converge within its budget
// fails.
// 4: the carpet and skid-microphone acoustics (Farassat 1A; outputs j_n, j_n_smooth, bvispl_*,
// nh06…nh17) at the conditions of the [noise] section; loads and motion unchanged.
// 5: standard and high stop on the wake–trim fixed point: 4 relaxation sweeps per update, a
// 0.5 % circulation tolerance or a 2 % load band over 6 updates, and the near-reverse-flow
// stations (U_T < 0.2 ΩR) holding their wake circulation (rotor_fidelity.cc; the configuration 1
// baseline's standard BVI J_V 4.25·10⁻³ → 5.08·10⁻³); the Biot–Savart kernel with two divisions
// per point (vortex_kernels.h; ≤ 6·10⁻⁸ relative).
constexpr int kRotorModelVersion = 5;

}  // namespace

bool RotorEvaluatorOptions::IsValid(std::string* why) const {
  if (!(structure.IsValid(why) && aircraft.IsValid(why) && stability.IsValid(why) &&
        stress.IsValid(why) && noise.IsValid(why))) {
    return false;
  }
  // The layout's message names the flap's own field (TrailingEdgeFlap.*).
  const std::string f = rotor::CheckFlapLayout(BladeFlaps(flaps, 1.0), 0.0);
  if (!f.empty()) {
    if (why != nullptr) *why = f;
    return false;
  }
  if (active.enabled && !flaps.present()) {
    return OptionCheck("RotorActiveSettings", why)
        .Fail("enabled", true, "higher-harmonic control needs flaps ([flaps] layout)");
  }
  return !active.enabled || active.IsValid(why);
}

std::vector<OutputSpec> RotorOutputSpecs(bool flaps, bool noise_margin, bool active) {
  std::vector<OutputSpec> specs = StructuralOutputSpecs();
  specs.push_back({"stability_margin", "-",
                   "hover stability: max over modes f1..t2 of Re(s)/Omega + 0.01 (Eq. 7.9, <= 0 "
                   "feasible)"});
  for (const char* m : kRotorModes) {
    specs.push_back({fmt::format("stability_margin_{}", m), "-",
                     fmt::format("hover stability margin of mode {}: Re(s)/Omega + 0.01", m)});
  }
  for (const char* m : kRotorModes) {
    specs.push_back({fmt::format("stability_re_{}", m), "1/rev",
                     fmt::format("hover eigenvalue of mode {}: real part / Omega", m)});
  }
  for (const char* m : kRotorModes) {
    specs.push_back({fmt::format("stability_im_{}", m), "1/rev",
                     fmt::format("hover eigenvalue of mode {}: imaginary part / Omega", m)});
  }
  specs.push_back({"stability_collective_deg", "deg", "hover equilibrium collective at C_T"});
  specs.push_back({"forward_flight_evaluated", "-",
                   "1 when the forward flight ran, 0 when a cheap constraint failed"});
  const char* load_text[6] = {"longitudinal force F_X", "lateral force F_Y",   "vertical force F_Z",
                              "rolling moment M_X",     "pitching moment M_Y", "yawing moment M_Z"};
  for (int c = 0; c < 6; ++c) {
    specs.push_back({kHubLoadNames[c], "-",
                     fmt::format("4/rev hub {} magnitude / m0 Omega^2 R^{} (Eqs. 6.31-6.36)",
                                 load_text[c], c < 3 ? 2 : 3)});
  }
  for (const char* n : kHubLoadNames) {
    specs.push_back(
        {fmt::format("{}_cos", n), "-", fmt::format("4/rev cosine component of {}", n)});
    specs.push_back({fmt::format("{}_sin", n), "-", fmt::format("4/rev sine component of {}", n)});
  }
  specs.push_back({"j_v", "-", "vibration objective |F4| + |M4| (Eq. 7.1, K_S = K_M = 1)"});
  specs.push_back({"j_p", "W", "rotor power, mean of -Omega M_HZ (Eq. 7.3)"});
  specs.push_back({"cp", "-", "power coefficient j_p / (rho pi R^2 (Omega R)^3)"});
  specs.push_back({"ct", "-", "rotor thrust coefficient, mean F_HZ / (rho pi R^2 (Omega R)^2)"});
  specs.push_back({"stall_fraction", "-",
                   "share of the strip x azimuth-step samples of the trimmed revolution outside "
                   "reverse flow where the ONERA separated state (lift-delay or separated phase) "
                   "is active; at fidelity fast (no ONERA states) the onset test alpha_eff >= "
                   "alpha_cr(M)"});
  specs.push_back({"margin_stress", "-",
                   "max Von Mises stress / (sigma_Y/1.5) - 1 over FE nodes and 5 deg azimuths "
                   "(Eqs. 7.10-7.12, <= 0 feasible)"});
  specs.push_back({"stress_vm_max_pa", "Pa", "largest Von Mises stress"});
  specs.push_back({"stress_critical_station", "-", "x/L of the node where it occurs"});
  specs.push_back({"stress_critical_azimuth_deg", "deg", "azimuth where it occurs"});
  specs.push_back({"trim_alpha_deg", "deg", "rotor shaft angle alpha_R, nose down positive"});
  specs.push_back({"trim_collective_deg", "deg", "collective theta_0 at the root"});
  specs.push_back({"trim_cyclic_cos_deg", "deg", "lateral cyclic theta_1c"});
  specs.push_back({"trim_cyclic_sin_deg", "deg", "longitudinal cyclic theta_1s"});
  specs.push_back({"trim_tail_thrust_n", "N", "tail-rotor thrust"});
  specs.push_back({"trim_roll_deg", "deg", "roll angle phi_R"});
  specs.push_back({"trim_residual", "-", "largest trim residual (forces / W, moments / W R)"});
  specs.push_back({"periodicity_residual", "-", "largest |y(2 pi) - y(0)| of the modal states"});
  specs.push_back({"trim_iterations", "-", "Broyden iterations of the coupled trim"});
  specs.push_back(
      {"wake_updates", "-", "wake updates of the wake-trim fixed point (0 without a free wake)"});
  specs.push_back(
      {"wake_residual", "-",
       "RMS of Gamma_blade - Gamma_wake over the disk / Gamma_max after the last wake update"});
  specs.push_back({"f4z_ratio", "-", "f4z / max(f4x, f4y) of the converged solution"});
  specs.push_back({"j_n", "Pa",
                   "noise objective: sum of the carpet points' BVI-band rms pressures whose level "
                   "is >= threshold_db (Eq. 7.2)"});
  specs.push_back({"j_n_smooth", "Pa",
                   "j_n with a soft threshold: each point weighted by a logistic function of "
                   "(level - threshold_db) / smooth_width_db"});
  specs.push_back({"bvispl_max_db", "dB", "highest carpet BVI level (6th-40th BPF) re 20 uPa"});
  specs.push_back({"bvispl_max_x", "m", "its carpet position, x aft of the hub"});
  specs.push_back({"bvispl_max_y", "m", "its carpet position, y to starboard"});
  specs.push_back({"bvispl_mic_db", "dB", "BVI level (6th-40th BPF) at the skid microphone"});
  for (int h = 6; h <= 17; ++h) {
    specs.push_back(
        {fmt::format("nh{:02d}", h), "Pa",
         fmt::format("amplitude of BPF harmonic {} at the skid microphone (Eq. 7.67)", h)});
  }
  if (noise_margin) {
    specs.push_back({"margin_noise", "-", "j_n / j_n_limit - 1 (noise constraint, <= 0 feasible)"});
  }
  if (flaps) AppendFlapOutputSpecs(&specs);
  if (active) AppendHhcOutputSpecs(&specs);
  return specs;
}

RotorEvaluator::RotorEvaluator(int configuration, rotor::BaselineVariant variant,
                               RotorEvaluatorOptions options)
    : structure_(configuration, variant, options.structure), options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError(why);
  std::vector<DesignVariable> variables = problem().configuration().space().variables();
  if (options_.active.enabled && options_.active.w_alpha_variable) {
    variables.push_back({"w_alpha", options_.active.w_alpha_lower, options_.active.w_alpha_upper,
                         "-",
                         "HHC weight W_alpha of the first controlled quantity (vibration) in the "
                         "combined control of this evaluation (Eqs. 7.73-7.74)"});
  }
  space_ = DesignSpace(std::move(variables));
}

bool RotorEvaluator::HasWeightVariable() const {
  return space_.dimension() > problem().configuration().space().dimension();
}

DesignVector RotorEvaluator::Baseline() const {
  const DesignVector base = problem().configuration().Baseline();
  if (!HasWeightVariable()) return base;
  std::vector<double> values = base.values();
  values.push_back(options_.active.w_alpha);
  return space_.MakeVector(values);
}

DesignVector RotorEvaluator::PassiveDesign(const DesignVector& x) const {
  if (!HasWeightVariable() || x.size() != space_.dimension()) return x;
  const std::vector<double>& v = x.values();
  return DesignVector(std::vector<double>(v.begin(), v.end() - 1));
}

double RotorEvaluator::WeightOf(const DesignVector& x) const {
  if (!HasWeightVariable() || x.size() != space_.dimension()) return options_.active.w_alpha;
  return x.values().back();
}

std::vector<double> RotorEvaluator::DesignTolerances() const {
  std::vector<double> tolerances = structure_.DesignTolerances();
  if (HasWeightVariable()) tolerances.push_back(kWeightTolerance);
  return tolerances;
}

std::string RotorEvaluator::Identity() const {
  const rotor::AircraftParameters& a = options_.aircraft;
  const rotor::HoverStabilityOptions& s = options_.stability;
  std::string margin_modes;
  for (const std::string& m : s.margin_modes) margin_modes += m + ";";
  std::string damping;
  for (const auto& [m, z] : s.model.modal_damping) damping += m + ":" + FormatExact(z) + ";";
  std::string levels;  // every level with a forward flight: fast, standard, high
  for (const std::string& level : RotorFidelityLevels()) {
    const RotorFidelity f = ResolveRotorFidelity(Fidelity{level, {}});
    if (f.forward_flight) levels += " " + f.Canonical();
  }
  return fmt::format(
             "rotor/{} [{}] cw={} cdf={} xfa={} zfa={} xfc={} zfc={} xt={} zt={} ct_stability={} "
             "zeta_min={} margin_modes={} damping={} stability_model=({},{},{},{},{},{}) "
             "allowable={} "
             "skip_infeasible={}{} {}",
             kRotorModelVersion, structure_.Identity(), FormatExact(a.weight_coefficient),
             FormatExact(a.fuselage_drag_coefficient), FormatExact(a.xfa), FormatExact(a.zfa),
             FormatExact(a.xfc), FormatExact(a.zfc), FormatExact(a.tail_rotor_arm),
             FormatExact(a.tail_rotor_height), FormatExact(s.thrust_coefficient),
             FormatExact(s.min_damping), margin_modes, damping,
             FormatExact(s.model.lift_curve_slope), FormatExact(s.model.profile_drag),
             FormatExact(s.model.root_cutout), static_cast<int>(s.model.spacing),
             s.model.num_strips, static_cast<int>(s.aerodynamics),
             FormatExact(options_.stress.allowable_pa),
             options_.skip_forward_flight_when_infeasible, levels, options_.noise.Canonical()) +
         FlapIdentity(options_.flaps) + options_.active.Canonical();
}

const DesignSpace& RotorEvaluator::Space() const { return space_; }

std::vector<std::string> RotorEvaluator::CheapConstraintNames() const {
  std::vector<std::string> names = structure_.CheapConstraintNames();
  names.push_back("stability_margin");
  return names;
}

std::vector<double> RotorEvaluator::CheapConstraintValues(const DesignVector& x) {
  const std::vector<std::string> names = CheapConstraintNames();
  std::vector<double> values(names.size(), std::numeric_limits<double>::quiet_NaN());
  const RotorDesignContext design = BuildRotorDesignContext(problem(), PassiveDesign(x));
  if (!design.structure.ok) return values;
  const auto named = design.structure.Named();
  for (std::size_t i = 0; i + 1 < names.size(); ++i) {
    for (const auto& [name, value] : named) {
      if (name == names[i]) values[i] = value;
    }
  }
  const rotor::HoverStabilitySummary stab =
      AnalyzeDesignStability(problem(), options_.stability, design);
  if (stab.ok()) values.back() = stab.stability_margin;
  return values;
}

std::vector<double> RotorEvaluator::CheapConstraintValuesOf(const DesignVector& x,
                                                            const std::vector<std::string>& names) {
  if (std::find(names.begin(), names.end(), "stability_margin") != names.end())
    return Evaluator::CheapConstraintValuesOf(x, names);
  return structure_.CheapConstraintValuesOf(PassiveDesign(x), names);
}

std::vector<OutputSpec> RotorEvaluator::Outputs() const {
  return RotorOutputSpecs(options_.flaps.present(), options_.noise.j_n_limit_pa > 0.0,
                          options_.active.enabled);
}

// The pipeline (rotor_evaluation_stages.h): the condition and fidelity are checked first (they
// throw InputError), then the per-design context is built once and the stages run in order
// until one of them returns the result.
EvaluationResult RotorEvaluator::Evaluate(const DesignVector& x, const Condition& condition,
                                          const Fidelity& fidelity) {
  RotorEvaluationState state;
  state.problem = &problem();
  state.options = &options_;
  state.cancel = cancel_;
  state.fidelity = ResolveRotorFidelity(fidelity);
  for (const char* key : {"advance_ratio", "flight_path_angle_deg"}) {
    if (!condition.parameters.count(key)) {
      throw InputError(fmt::format("rotor condition '{}' needs parameter {}", condition.name, key));
    }
  }
  state.flight = rotor::FlightCondition{condition.parameters.at("advance_ratio"),
                                        condition.parameters.at("flight_path_angle_deg") * kDeg};
  state.detail["model"] = fmt::format("rotor/{}", kRotorModelVersion);
  state.detail["fidelity"] = state.fidelity.level;
  state.condition_name = condition.name;
  state.detail["condition"] = {{"name", condition.name},
                               {"advance_ratio", state.flight.speed_ratio},
                               {"flight_path_angle_deg", state.flight.flight_path_angle / kDeg}};

  // A design-variable W_α is this evaluation's: the stages read it from their options.
  RotorEvaluatorOptions weighted;
  if (HasWeightVariable()) {
    weighted = options_;
    weighted.active.w_alpha = WeightOf(x);
    state.options = &weighted;
  }
  const RotorDesignContext design = BuildRotorDesignContext(problem(), PassiveDesign(x));
  for (RotorEvaluationStage stage : kRotorEvaluationStages) {
    if (StageResult result = stage(design, state)) return std::move(*result);
  }
  return EvaluationResult::Failed("the rotor evaluation pipeline ended without a result");
}

}  // namespace rotorstudy::problem
