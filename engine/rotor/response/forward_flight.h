// Trimmed periodic forward-flight response of one blade (seed §6.4, Eqs. 6.21–6.50): RK4 in
// azimuth, periodicity of the structural states and propulsive trim solved together by Broyden's
// method from a finite-difference Jacobian, or by KINSOL's Newton iteration with line search
// (shooting over one revolution, PHYSICS.md §2.9 and §2.11 [REC]; solvers/trim_solver.h), Drees or
// free-wake inflow (the wake–trim coupling a fixed point in the bound circulation the wake carries,
// iterated to a tolerance by KINSOL's Anderson acceleration or by damped relaxation; the trim
// Jacobian is reused across wake updates), hub loads by force summation of identical blades
// (Eqs. 6.22–6.36), J_V (Eq. 7.1), J_P (Eq. 7.3), and the histories the evaluator stores.
// Non-convergence is an outcome in the result, never an exception.
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "engine/rotor/aeroelastic/aeroelastic_model.h"
#include "engine/rotor/hub_loads/hub_loads.h"
#include "engine/rotor/solvers/fixed_point.h"
#include "engine/rotor/solvers/time_integration.h"
#include "engine/rotor/solvers/trim_solver.h"
#include "engine/rotor/trim/propulsive_trim.h"
#include "engine/rotor/wake/rotor_wake.h"

namespace rotorstudy::rotor {

// The flight condition (seed Tables 8.1, 9.1): speed ratio V/ΩR and path angle, > 0 in descent.
struct FlightCondition {
  double speed_ratio = 0.15;       // µ_F = V/ΩR (the condition's advance_ratio)
  double flight_path_angle = 0.0;  // θFP [rad]
};

enum class ForwardInflow : int {
  kDrees = 0,     // Glauert λ0 from the required thrust, Drees' linear distribution
  kFreeWake = 1,  // tip-vortex wake relaxed between Broyden stages (seed §4.3)
};

// A converged wake (circulation and distortion) to start another solve from, e.g. the wake of a
// neighbouring design; it must have the same wake grid and number of strips.
struct WakeStart {
  int num_azimuths = 0, num_ages = 0, num_panels = 0;
  std::vector<double> circulation;              // J × M bound circulation the wake carries [m²/s]
  std::vector<Eigen::Vector3d> tip_distortion;  // J × (K+1) [m]
  std::vector<Eigen::Vector3d> inboard_distortion;
};

// The converged state of a solve, to start another solve of the same model and condition from:
// an HHC update with a changed flap input is a warm-started periodic re-solve instead of
// settling revolutions (PHYSICS.md §2.16 [REC]). Opaque to callers; the model must have the
// same modes, strips and (with a free wake) the same wake grid.
struct ForwardFlightStart {
  Eigen::VectorXd iterate;            // periodic modal states and the four trim angles [m, rad]
  std::vector<double> aero_state;     // the model's whole state at ψ = 0
  std::vector<StallSwitch> switches;  // ONERA stall switches at ψ = 0
  double roll = 0.0;                  // roll angle φR [rad]
  Eigen::MatrixXd trim_jacobian;      // the trim's last Jacobian (Broyden-updated)
  // Free wake only: the converged wake, and the blade's modal coordinates and pitch at the wake
  // azimuths that place its lifting line.
  std::shared_ptr<const WakeStart> wake;
  std::vector<std::vector<double>> wake_y;
  std::vector<double> wake_pitch;
  std::shared_ptr<const InflowTable> inflow;  // the inflow the final trim flew in
};

// One wake update of the wake–trim fixed point: the wake carried Γ_wake, was relaxed, and the
// trim converged on its inflow, giving Γ_blade.
struct WakeUpdateRecord {
  int update = 0;  // 1, 2, …
  // RMS over the J × M wake azimuths and strips of Γ_blade − Γ_wake, divided by max |Γ_blade|.
  double circulation_residual = 0.0;
  double circulation_max = 0.0;    // max |Γ_blade − Γ_wake| / max |Γ_blade|
  int residual_azimuth = 0;        // wake azimuth index j of the largest difference
  int residual_station = 0;        // strip index of the largest difference
  double geometry_rms_m = 0.0;     // RMS node displacement of the last sweep within 1.25R [m]
  double geometry_max_m = 0.0;     // largest node displacement of that sweep within 1.25R [m]
  int trim_iterations = 0;         // Broyden iterations of this update's trim
  bool full_tolerance = false;     // trimmed to the final tolerances (not the loose ones)
  VibratoryHubLoads vibratory_nd;  // 4/rev hub loads of the trimmed revolution, nondimensional
  double j_v = 0.0;                // Eq. 7.1 of those loads
  double power_w = 0.0;            // J_P of the trimmed revolution [W]
};

// The convergence test that ended the wake–trim fixed point (ForwardFlightOptions).
enum class WakeStopTest : int {
  kNone = 0,
  kCirculation = 1,  // wake_circulation_tolerance (and wake_load_tolerance when set)
  kLoadBand = 2,     // wake_load_band over wake_load_band_updates updates
  kFixedCount = 3,   // the legacy fixed count (wake_circulation_tolerance = 0)
};
const char* ToString(WakeStopTest t);

struct ForwardFlightOptions {
  // RK4 step, or CVODE's output step (loads, ONERA switches); 360 / step a multiple of Nb.
  double azimuth_step_deg = 1.0;
  // Integrator of the revolutions at azimuth_step_deg (time_integration.h); the Broyden
  // Jacobian's revolutions at jacobian_azimuth_step_deg stay RK4 (KINSOL's use this one).
  TimeIntegration integration;
  // Step of the revolutions that build the finite-difference Jacobian (Broyden corrects it).
  double jacobian_azimuth_step_deg = 5.0;
  ForwardInflow inflow = ForwardInflow::kDrees;
  WakeSettings wake;  // free wake (num_blades and chord are set from the rotor)
  // Budget of wake updates after the Drees stage. Each update sets the circulation the wake
  // carries, relaxes the geometry by relaxation_sweeps sweeps and re-trims on the new inflow.
  int wake_updates = 20;
  int relaxation_sweeps = 2;  // free-wake sweeps per update (0 = prescribed rigid wake)
  // Convergence of the wake–trim fixed point Γ_wake = G(Γ_wake): the RMS over the disk of the
  // difference between the trimmed blade's bound circulation at the wake azimuths and the one the
  // wake carries is at most this fraction of Γ_max (after an update trimmed to the final
  // tolerances). The largest local difference, at close blade–vortex encounters, stays several
  // times larger (WakeUpdateRecord::circulation_max; docs/physics.md §4.4). Not converged within
  // wake_updates is a kWakeNotConverged outcome. 0 = the legacy fixed count of wake_updates
  // updates without a convergence test (model version 2; for comparisons only).
  double wake_circulation_tolerance = 0.01;
  // Stationarity of the loads as a second convergence test (0 = off, the levels' default): the
  // fixed point converges only when, over the last update, J_V changed by at most this fraction
  // of J_V and each 4/rev hub force (moment) magnitude by at most this fraction of the largest
  // force (moment). The circulation test alone stops many designs while J_V still moves by
  // several per cent per update (docs/physics.md §4.4).
  double wake_load_tolerance = 0.0;
  // Stations whose U_T / ΩR = r/R + µ sin ψ is below this keep the circulation the wake
  // carried into the update (the Drees stage's, or the warm start's) and are left out of the
  // residual: at µ = 0.35 the stall and flow-direction switches of the inboard retreating
  // stations (ψ ≈ 310–340°) changed their Γ by up to 1.6 Γ_max from one trim to the next, kept
  // the residual at 1–7 % and the 4/rev loads wandering by ± 5 %; held below 0.2 (≤ 4 % of the
  // tip's dynamic pressure) the DS baselines converge in 4–7 updates, the BVI ones are unchanged
  // to 0.02 % (docs/physics.md §4.4). 0 = every station follows the trim.
  double wake_hold_below_tangential = 0.0;
  // A second way to converge, for conditions whose circulation stays noisy while the loads
  // settle (at µ = 0.35 the stall and reverse-flow switches keep the RMS residual at 0.7–3 %
  // with J_V steady to ± 2 %; docs/physics.md §4.4): the last wake_load_band_updates updates
  // were trimmed to the final tolerances, each left a circulation residual of at most
  // wake_load_band_residual, and over them J_V spans at most wake_load_band of its mean and
  // each 4/rev hub force (moment) magnitude at most that fraction of the largest force (moment).
  // 0 = off. ForwardFlightResult::wake_stop says which test ended the iteration.
  double wake_load_band = 0.0;
  int wake_load_band_updates = 6;
  double wake_load_band_residual = 0.03;
  // Fixed-point method: KINSOL Anderson acceleration (depth wake_anderson_depth) or damped
  // relaxation; both damped by wake_circulation_relaxation.
  FixedPointMethod wake_solver = FixedPointMethod::kAnderson;
  int wake_anderson_depth = 3;
  // kAnderson: the wake geometry (distortion / chord) is part of the accelerated iterate along
  // with Γ / Γ_ref, not only relaxed by the sweeps.
  bool wake_anderson_geometry = true;
  // Damping β of the circulation update, Γ_wake ← (1 − β) Γ_wake + β Γ_blade (mixed by Anderson
  // for kAnderson), in (0, 1]. The undamped outer iteration oscillates between distinct states
  // at the BVI condition (power 113 kW after one update, 156 kW after two; docs/physics.md §4.4).
  double wake_circulation_relaxation = 0.3;
  // The circulation a wake element carries is the blade's mean over its release interval
  // ψ_j ± Δψ_w/2 (true, an experiment of docs/physics.md §4.4) or the sample at ψ_j (false, the
  // levels).
  bool wake_circulation_average = false;
  // Updates of the same iteration (Anderson or relaxation) run after convergence (checks of the
  // converged state; 0 in production). They count in wake_updates of the result, not against
  // the budget.
  int extra_wake_updates = 0;
  // Start of the wake (null: the Drees stage's circulation and the undistorted wake).
  std::shared_ptr<const WakeStart> initial_wake;
  // Warm start from a converged solve (ForwardFlightResult::final_state): no initial trim
  // estimate, no time marching and no Drees stage; the wake (unless initial_wake is set) and
  // the trim's Jacobian are the start's, and every wake update is trimmed to the final
  // tolerances. Null: the cold start.
  std::shared_ptr<const ForwardFlightStart> initial_solution;
  // With initial_solution and a free wake: fly the start's wake inflow unchanged (no wake
  // update), trimmed to the final tolerances — the frozen-wake response the HHC identification
  // differences (PHYSICS.md §4: the cheap level as the provider of HHC's T).
  bool freeze_wake = false;
  int max_iterations = 40;  // Broyden (or KINSOL Newton) iterations per stage
  // Solver of the coupled periodicity + trim system of each stage (trim_solver.h): our Broyden
  // iteration or KINSOL's Newton with line search on the same Broyden-updated Jacobian
  // (docs/physics.md §4.2 says which is faster and why Broyden is the default).
  TrimSolverMethod trim_solver = TrimSolverMethod::kBroyden;
  // Finite-difference Jacobians per solve, refreshed after 4 stagnant Broyden steps: one for the
  // Drees stage and the rest for the 4 wake updates (3 left some ONERA-dominated DS designs
  // untrimmed whose neighbours trim; docs/physics.md §4.4).
  int max_jacobians = 6;
  double periodicity_tolerance = 1e-5;   // max |y(2π) − y(0)|, |y'(2π) − y'(0)| [m, rad]
  double trim_tolerance = 1e-4;          // max residual / W and / (W R)
  int initial_revolutions = 3;           // time marching at the initial trim before shooting
  double record_azimuth_step_deg = 5.0;  // disk samples and stress azimuths
  // Record every strip's acoustic source sample at every step of the trimmed revolution
  // (ForwardFlightResult::acoustic_sources), for the noise prediction.
  bool record_acoustic_sources = false;
  bool IsValid(std::string* why) const;
};

enum class ResponseTermination : int {
  kNotRun = 0,
  kConverged = 1,
  kMaxIterations = 2,  // trim or periodicity not reached within the iteration budget
  kDiverged = 3,       // iterates left the physical range (|angles| > 0.6 rad, |y| > 2)
  kNonFinite = 4,
  kCancelled = 5,
  // The wake–trim fixed point did not reach wake_circulation_tolerance within wake_updates.
  kWakeNotConverged = 6,
};
const char* ToString(ResponseTermination t);

struct ForwardFlightResult {
  ResponseTermination termination = ResponseTermination::kNotRun;
  std::string message = "forward flight was not solved";
  bool converged() const { return termination == ResponseTermination::kConverged; }
  int iterations = 0;   // Broyden iterations, all stages
  int revolutions = 0;  // integrated revolutions (all step sizes)
  int jacobians = 0;
  int wake_updates = 0;        // wake updates run (including extra_wake_updates)
  double wake_residual = 0.0;  // circulation residual of the last update (WakeUpdateRecord)
  // Which test ended the wake–trim fixed point (kNone without a free wake or when not converged).
  WakeStopTest wake_stop = WakeStopTest::kNone;
  double wake_geometry_rms_m = 0.0;  // geometry change of the last update's last sweep [m]
  std::vector<WakeUpdateRecord> wake_history;   // every update, in order
  std::shared_ptr<const WakeStart> final_wake;  // the wake of the solution (free wake only)
  // The converged state, to warm-start another solve (ForwardFlightOptions::initial_solution);
  // null unless converged.
  std::shared_ptr<const ForwardFlightStart> final_state;
  long long rhs_evaluations = 0;
  double periodicity_residual = 0.0;       // max over modes [m, rad]
  std::array<double, 6> trim_residuals{};  // TrimResidualName order, scaled
  TrimVariables trim;
  double rotor_advance_ratio = 0.0;  // µ = µ_F cos(αR − θFP)
  double climb_inflow = 0.0;         // λ_c = µ_F sin(αR − θFP)
  double mean_inflow = 0.0;          // disk-mean total λ over strips and azimuths
  double thrust_coefficient = 0.0;   // mean F_HZ / (ρπR²(ΩR)²)
  double power_w = 0.0;              // J_P (Eq. 7.3)
  double power_coefficient = 0.0;    // J_P / (ρπR²(ΩR)³)
  // Share of the recorded revolution's samples (strips × RK4 steps) outside reverse flow whose
  // ONERA separated state is active (StripSample::separated: lift-delay or separated phase).
  double stall_fraction = 0.0;

  // One revolution at the RK4 step, ψ_i = 2πi/N: loads of the reference blade (rotating) and the
  // rotor hub loads (fixed frame, Nb identical blades), tip deflection (u, v, w) [m] and twist.
  std::vector<double> psi;
  std::vector<BladeRootLoads> root_loads;
  std::vector<HubLoads> hub_loads;
  std::vector<Eigen::Vector3d> tip_deflection;
  std::vector<double> tip_twist;
  // Per step, one sample per flap (empty without flaps).
  std::vector<std::vector<FlapSample>> flaps;

  VibratoryHubLoads vibratory;     // Nb/rev, N and N·m
  VibratoryHubLoads vibratory_nd;  // by m0Ω²R², m0Ω²R³
  double j_v = 0.0;                // Eq. 7.1, K_S = K_M = 1

  // Every record_azimuth_step_deg: modal coordinates, pilot pitch and strip values over the disk.
  std::vector<double> record_psi;
  std::vector<std::vector<double>> record_y;
  std::vector<double> record_pitch;
  std::vector<std::vector<StripSample>> record_strips;
  std::vector<std::vector<BladeRootLoads>> record_section_loads;  // BladeSnapshot::section_loads
  std::vector<double> strip_radius_m;                             // strip midpoints from the shaft
  // With ForwardFlightOptions::record_acoustic_sources: at every ψ of `psi`, every strip's
  // source sample (rotating hub frame; aeroelastic_model.h).
  std::vector<std::vector<StripAcousticSample>> acoustic_sources;
};

// Solves the trimmed periodic response of `model` (which fixes the aerodynamic model and
// strips) on the rotor at the condition. `cancel` (may be null) is polled between revolutions.
// Throws InputError for invalid options; every numerical outcome is in the result.
ForwardFlightResult SolveForwardFlight(const BladeAeroelasticModel& model, int num_blades,
                                       double reference_mass_kg_m, const FlightCondition& flight,
                                       const AircraftParameters& aircraft,
                                       const ForwardFlightOptions& options,
                                       const std::atomic<bool>* cancel = nullptr);

}  // namespace rotorstudy::rotor
