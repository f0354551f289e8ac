// Fidelity presets and settings of the rotor evaluator; see rotor_fidelity.h.
#include "engine/problem/rotor/rotor_fidelity.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/errors.h"

namespace rotorstudy::problem {

namespace {

// Tip-vortex core growth r_c² = r_c0² + 4 α_L δ ν t (Bhagwat & Leishman, J. AHS 47(2), 2002):
// α_L = 1.25643, ν = 1.5e-5 m²/s, δ = 1 + a1 Γ_v/ν with a1 = 2e-4 and Γ_v ≈ 11 m²/s (the
// baseline's peak bound circulation) gives 4 α_L δ ν ≈ 0.01 m²/s. Without it the relaxed wake
// does not settle at the BVI condition (docs/physics.md §4.4).
constexpr double kCoreGrowth = 0.01;
// Wake updates an evaluation may take to converge (standard needs 12–20 at the BVI condition).
constexpr int kWakeUpdateBudget = 30;
// Anderson damping β of the circulation and blend ω of the geometry relaxation: ω = 0.5 leaves
// the near-rotor geometry moving by 2–5 cm RMS per update and the 4/rev moments by 2–4 % after
// convergence, 0.3 by 1–2 cm and 1–2.6 % (docs/physics.md §4.4).
constexpr double kCirculationDamping = 0.5;
constexpr double kGeometryRelaxation = 0.3;
// The fixed point's stop (rotor model 5, docs/physics.md §4.4). With 2 sweeps per update and a
// 1 % circulation tolerance the configuration 1 baseline stopped at J_V 4.25·10⁻³, 16 % below
// the value every solver reaches in 40 updates (5.04–5.09·10⁻³): the wake geometry's slow mode
// needs more relaxation per circulation update. 4 sweeps and 0.5 % stop on it (5.08·10⁻³ in 17
// updates, 4 more −0.05 %).
constexpr int kSweepsPerUpdate = 4;
constexpr double kWakeTolerance = 0.005;
// Near-reverse-flow stations hold their wake circulation (ForwardFlightOptions).
constexpr double kHoldBelowTangential = 0.2;
// The second test, for a fixed point whose circulation stays noisy while the loads settle:
// J_V and every 4/rev component within 2 % over 6 fully trimmed updates whose residuals are at
// most 3 % (the 2 % on each load).
constexpr double kLoadBand = 0.02;
constexpr int kLoadBandUpdates = 6;
constexpr double kLoadBandResidual = 0.03;
// Explicit Euler along the wake paths (seed Eq. 4.45 as printed): with the trapezoidal rule the
// young tip vortices near the lateral disk edges kept moving 4–8 cm per sweep and the 4 demo EGO
// designs that failed did not converge in 30 updates; with Euler they converge in 14–21, and the
// baseline of configuration 1 in 10 updates instead of 16 (docs/physics.md §4.4).
constexpr rotor::DistortionIntegration kWakePathIntegration = rotor::DistortionIntegration::kEuler;

// The levels, one row each: whether the forward flight runs and what the level changes from the
// options' defaults. The error for an unknown level lists them from the same table.
using FidelityPresetSetter = void (*)(rotor::AeroelasticOptions& m, rotor::ForwardFlightOptions& f);
struct FidelityPresetRow {
  const char* level;
  bool forward_flight;
  FidelityPresetSetter set;
};

// The relaxed free wake of standard and high at a wake step [deg].
void RelaxedFreeWake(double wake_step_deg, rotor::ForwardFlightOptions& f) {
  f.inflow = rotor::ForwardInflow::kFreeWake;
  f.wake.azimuth_step_deg = wake_step_deg;
  f.wake.wake_revolutions = 3.0;
  f.wake.core_growth = kCoreGrowth;
  f.wake.relaxation_factor = kGeometryRelaxation;
  f.wake.integration = kWakePathIntegration;
  f.wake_updates = kWakeUpdateBudget;
  f.wake_circulation_relaxation = kCirculationDamping;
  f.relaxation_sweeps = kSweepsPerUpdate;
  f.wake_circulation_tolerance = kWakeTolerance;
  f.wake_hold_below_tangential = kHoldBelowTangential;
  f.wake_load_band = kLoadBand;
  f.wake_load_band_updates = kLoadBandUpdates;
  f.wake_load_band_residual = kLoadBandResidual;
}

constexpr FidelityPresetRow kFidelityPresets[] = {
    {"structure", false, [](rotor::AeroelasticOptions&, rotor::ForwardFlightOptions&) {}},
    {"fast", true,
     [](rotor::AeroelasticOptions& m, rotor::ForwardFlightOptions& f) {
       m.attached_flow = rotor::AttachedFlowModel::kQuasiSteady;
       m.dynamic_stall = false;
       m.num_strips = 12;
       f.azimuth_step_deg = 2.5;
       f.jacobian_azimuth_step_deg = 5.0;
       f.inflow = rotor::ForwardInflow::kDrees;
     }},
    {"standard", true,
     [](rotor::AeroelasticOptions& m, rotor::ForwardFlightOptions& f) {
       m.num_strips = 20;
       f.azimuth_step_deg = 1.0;
       f.jacobian_azimuth_step_deg = 5.0;
       RelaxedFreeWake(10.0, f);
     }},
    {"high", true,
     [](rotor::AeroelasticOptions& m, rotor::ForwardFlightOptions& f) {
       m.num_strips = 30;
       f.azimuth_step_deg = 0.5;
       f.jacobian_azimuth_step_deg = 5.0;
       RelaxedFreeWake(5.0, f);
     }},
};

const FidelityPresetRow& FindFidelityPreset(const std::string& level, const std::string& asked) {
  for (const FidelityPresetRow& row : kFidelityPresets) {
    if (level == row.level) return row;
  }
  throw InputError(fmt::format("rotor fidelity '{}' is not {}", asked, RotorFidelityLevelList()));
}

// The fidelity settings a study may override, one row each; the error for an unknown key lists
// them from the same table. Flags are on for a value >= 0.5.
using FidelitySetter = void (*)(double v, rotor::AeroelasticOptions& m,
                                rotor::ForwardFlightOptions& f);
struct FidelitySettingRow {
  const char* key;
  FidelitySetter set;
};
int Rounded(double v) { return static_cast<int>(std::lround(v)); }
constexpr FidelitySettingRow kFidelitySettings[] = {
    {"azimuth_step_deg",
     [](double v, rotor::AeroelasticOptions&, rotor::ForwardFlightOptions& f) {
       f.azimuth_step_deg = v;
       f.jacobian_azimuth_step_deg = std::max(f.jacobian_azimuth_step_deg, v);
     }},
    {"num_strips", [](double v, auto& m, auto&) { m.num_strips = Rounded(v); }},
    {"dynamic_stall", [](double v, auto& m, auto&) { m.dynamic_stall = v >= 0.5; }},
    {"wake_step_deg", [](double v, auto&, auto& f) { f.wake.azimuth_step_deg = v; }},
    {"wake_revolutions", [](double v, auto&, auto& f) { f.wake.wake_revolutions = v; }},
    {"wake_free_revolutions", [](double v, auto&, auto& f) { f.wake.free_wake_revolutions = v; }},
    {"wake_near_steps", [](double v, auto&, auto& f) { f.wake.near_wake_steps = Rounded(v); }},
    {"wake_free_near_tip", [](double v, auto&, auto& f) { f.wake.free_near_wake_tip = v >= 0.5; }},
    {"wake_updates", [](double v, auto&, auto& f) { f.wake_updates = Rounded(v); }},
    {"relaxation_sweeps", [](double v, auto&, auto& f) { f.relaxation_sweeps = Rounded(v); }},
    {"max_iterations", [](double v, auto&, auto& f) { f.max_iterations = Rounded(v); }},
    {"wake_tolerance", [](double v, auto&, auto& f) { f.wake_circulation_tolerance = v; }},
    {"wake_solver",  // 0 relaxation, 1 Anderson
     [](double v, auto&, auto& f) {
       f.wake_solver =
           v >= 0.5 ? rotor::FixedPointMethod::kAnderson : rotor::FixedPointMethod::kRelaxation;
     }},
    {"wake_anderson_depth", [](double v, auto&, auto& f) { f.wake_anderson_depth = Rounded(v); }},
    {"wake_anderson_geometry",
     [](double v, auto&, auto& f) { f.wake_anderson_geometry = v >= 0.5; }},
    {"wake_relaxation", [](double v, auto&, auto& f) { f.wake_circulation_relaxation = v; }},
    {"wake_core_growth", [](double v, auto&, auto& f) { f.wake.core_growth = v; }},
    {"wake_geometry_relaxation", [](double v, auto&, auto& f) { f.wake.relaxation_factor = v; }},
    {"wake_core_radius", [](double v, auto&, auto& f) { f.wake.tip_core_radius_chords = v; }},
    {"wake_distortion_core",
     [](double v, auto&, auto& f) { f.wake.distortion_core_radius_chords = v; }},
    {"wake_circulation_average",
     [](double v, auto&, auto& f) { f.wake_circulation_average = v >= 0.5; }},
    {"wake_bound_vortices",
     [](double v, auto&, auto& f) { f.wake.include_bound_vortices = v >= 0.5; }},
    {"wake_dual_peak", [](double v, auto&, auto& f) { f.wake.dual_peak_model = v >= 0.5; }},
    {"wake_euler",  // 1 Euler, 0 trapezoidal paths
     [](double v, auto&, auto& f) {
       f.wake.integration = v >= 0.5 ? rotor::DistortionIntegration::kEuler
                                     : rotor::DistortionIntegration::kTrapezoidal;
     }},
    {"extra_wake_updates", [](double v, auto&, auto& f) { f.extra_wake_updates = Rounded(v); }},
    {"wake_load_tolerance", [](double v, auto&, auto& f) { f.wake_load_tolerance = v; }},
    {"wake_load_band", [](double v, auto&, auto& f) { f.wake_load_band = v; }},
    {"wake_hold_ut", [](double v, auto&, auto& f) { f.wake_hold_below_tangential = v; }},
    {"wake_load_band_updates",
     [](double v, auto&, auto& f) { f.wake_load_band_updates = Rounded(v); }},
    {"wake_load_band_residual", [](double v, auto&, auto& f) { f.wake_load_band_residual = v; }},
    {"trim_solver",  // 0 Broyden, 1 KINSOL Newton with line search
     [](double v, auto&, auto& f) {
       f.trim_solver =
           v >= 0.5 ? rotor::TrimSolverMethod::kKinsolNewton : rotor::TrimSolverMethod::kBroyden;
     }},
    {"trim_tolerance", [](double v, auto&, auto& f) { f.trim_tolerance = v; }},
    {"integrator",  // 0 RK4, 1 CVODE Adams, 2 CVODE BDF (the revolutions at the step)
     [](double v, auto&, auto& f) {
       f.integration.method = static_cast<rotor::TimeIntegratorMethod>(Rounded(v));
     }},
    {"integrator_rtol", [](double v, auto&, auto& f) { f.integration.relative_tolerance = v; }},
    {"integrator_atol", [](double v, auto&, auto& f) { f.integration.absolute_tolerance = v; }},
    {"periodicity_tolerance", [](double v, auto&, auto& f) { f.periodicity_tolerance = v; }},
};

void ApplyFidelitySetting(const std::string& key, double value, rotor::AeroelasticOptions* m,
                          rotor::ForwardFlightOptions* f) {
  for (const FidelitySettingRow& row : kFidelitySettings) {
    if (key == row.key) return row.set(value, *m, *f);
  }
  std::string known;
  for (const FidelitySettingRow& row : kFidelitySettings) {
    known += fmt::format("{}{}", known.empty() ? "" : ", ", row.key);
  }
  throw InputError(fmt::format("fidelity setting '{}' is not one of {}", key, known));
}

}  // namespace

std::string RotorFidelity::Canonical() const {
  const rotor::AeroelasticOptions& m = model;
  const rotor::ForwardFlightOptions& f = flight;
  return fmt::format(
      "{}(aero={},stall={},pg={},a={},cd0={},strips={},cutout={},spacing={},step={},jstep={},"
      "inflow={},wake_step={},wake_revs={},updates={},sweeps={},core={},growth={},relax={},dual={}/"
      "{},"
      "gw={},gtol={},fp={}/{}/{},extra={},tol={},{},iters={},path={},free={},dcore={},gavg={},"
      "bound={}{}{}{}{}{}{}{})",
      level, static_cast<int>(m.attached_flow), m.dynamic_stall ? 1 : 0, m.prandtl_glauert ? 1 : 0,
      FormatExact(m.lift_curve_slope), FormatExact(m.profile_drag), m.num_strips,
      FormatExact(m.root_cutout), static_cast<int>(m.spacing), FormatExact(f.azimuth_step_deg),
      FormatExact(f.jacobian_azimuth_step_deg), static_cast<int>(f.inflow),
      FormatExact(f.wake.azimuth_step_deg), FormatExact(f.wake.wake_revolutions), f.wake_updates,
      f.relaxation_sweeps, FormatExact(f.wake.tip_core_radius_chords),
      FormatExact(f.wake.core_growth), FormatExact(f.wake.relaxation_factor),
      FormatExact(f.wake.dual_peak_model ? f.wake.dual_peak_fraction : -1.0),
      FormatExact(f.wake.dual_peak_blend), FormatExact(f.wake_circulation_relaxation),
      FormatExact(f.wake_circulation_tolerance), static_cast<int>(f.wake_solver),
      f.wake_anderson_depth, f.wake_anderson_geometry ? 1 : 0, f.extra_wake_updates,
      FormatExact(f.periodicity_tolerance), FormatExact(f.trim_tolerance), f.max_iterations,
      static_cast<int>(f.wake.integration), FormatExact(f.wake.free_wake_revolutions),
      FormatExact(f.wake.distortion_core_radius_chords), f.wake_circulation_average ? 1 : 0,
      f.wake.include_bound_vortices ? 1 : 0,
      // A setting added later names itself only away from its default, so that the identities
      // of existing specs stay what they were.
      f.trim_solver == rotor::TrimSolverMethod::kBroyden
          ? std::string()
          : fmt::format(",trim={}", rotor::ToString(f.trim_solver)),
      f.wake_load_tolerance == 0.0 ? std::string()
                                   : fmt::format(",ltol={}", FormatExact(f.wake_load_tolerance)),
      f.wake_hold_below_tangential == 0.0
          ? std::string()
          : fmt::format(",hold={}", FormatExact(f.wake_hold_below_tangential)),
      f.wake_load_band == 0.0
          ? std::string()
          : fmt::format(",band={}/{}/{}", FormatExact(f.wake_load_band), f.wake_load_band_updates,
                        FormatExact(f.wake_load_band_residual)),
      f.wake.near_wake_steps == rotor::WakeSettings{}.near_wake_steps
          ? std::string()
          : fmt::format(",nw={}", f.wake.near_wake_steps),
      f.wake.free_near_wake_tip ? std::string(",nwtip=1") : std::string(),
      // RK4 ignores the CVODE tolerances: they name themselves only with CVODE.
      f.integration.method == rotor::TimeIntegratorMethod::kRk4
          ? std::string()
          : fmt::format(",integrator={}/{}/{}", rotor::ToString(f.integration.method),
                        FormatExact(f.integration.relative_tolerance),
                        FormatExact(f.integration.absolute_tolerance)));
}

RotorFidelity ResolveRotorFidelity(const Fidelity& fidelity) {
  RotorFidelity r;
  r.level = fidelity.level == "default" ? "standard" : fidelity.level;
  const FidelityPresetRow& preset = FindFidelityPreset(r.level, fidelity.level);
  r.forward_flight = preset.forward_flight;
  rotor::AeroelasticOptions& m = r.model;
  rotor::ForwardFlightOptions& f = r.flight;
  preset.set(m, f);
  for (const auto& [key, value] : fidelity.settings) ApplyFidelitySetting(key, value, &m, &f);
  std::string why;
  if (!m.IsValid(&why) || !f.IsValid(&why)) {
    throw InputError(fmt::format("fidelity {}: {}", r.level, why));
  }
  return r;
}

std::vector<std::string> RotorFidelityLevels() {
  std::vector<std::string> levels;
  for (const FidelityPresetRow& row : kFidelityPresets) levels.emplace_back(row.level);
  return levels;
}

std::string RotorFidelityLevelList() {
  const std::vector<std::string> levels = RotorFidelityLevels();
  std::string text;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    text += fmt::format("{}{}", i == 0 ? "" : (i + 1 == levels.size() ? " or " : ", "), levels[i]);
  }
  return text;
}

}  // namespace rotorstudy::problem
