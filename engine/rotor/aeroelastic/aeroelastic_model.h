// The coupled aeroelastic model of one blade (seed §6.4.1, Eqs. 6.10–6.21): the 8-mode modal
// structure with its moderate-deflection terms, strip aerodynamics (Roger RFA or quasi-steady,
// ONERA dynamic stall), an inflow model, the apparent mass assembled analytically, and blade-root
// loads by force summation (Eqs. 6.22–6.23), as a first-order system
//   d/dψ [y; y'; xa; qd; q̇d] = f(ψ, state, controls)
// with ψ = Ωt the azimuth and ' = d/dψ. The right-hand side does not allocate; the model owns
// scratch buffers, so one instance serves one thread.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "engine/rotor/aero/strip_aero.h"
#include "engine/rotor/aeroelastic/inflow_model.h"
#include "engine/rotor/aeroelastic/trailing_edge_flap.h"
#include "engine/rotor/hub_loads/hub_loads.h"
#include "engine/rotor/structure/blade_analysis.h"

namespace rotorstudy::rotor {

// Largest number of retained modes the fixed-size buffers hold.
inline constexpr int kMaxModes = 12;
using ModalVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxModes, 1>;
using ModalMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxModes, kMaxModes>;
using ModeFields = Eigen::Matrix<double, kFieldSize, Eigen::Dynamic, 0, kFieldSize, kMaxModes>;

// Pilot pitch of the blade frame B (seed Eq. 2.3, θp): θ(ψ) = θ0 + θ1c cosψ + θ1s sinψ [rad],
// nose up positive, applied at the root about the (preconed) feathering axis.
struct BladeControls {
  double collective = 0.0;  // θ0 [rad]
  double cyclic_cos = 0.0;  // θ1c [rad]
  double cyclic_sin = 0.0;  // θ1s [rad]
  double Pitch(double psi) const;
  double PitchPsi(double psi) const;   // dθ/dψ
  double PitchPsi2(double psi) const;  // d²θ/dψ²
};

// The flight seen by the blade: free stream µ along the hub X axis (aft) and the inflow.
struct FlightInputs {
  double advance_ratio = 0.0;  // µ = V cos(αR − θFP)/ΩR (seed Eq. 6.45)
  InflowModel inflow;          // λ_c + induced, see inflow_model.h
};

enum class StripSpacing : int {
  kUniform = 0,     // equal widths from the root cutout to the tip
  kTipRefined = 1,  // widths shrinking toward the tip (half-cosine in r/R)
};

struct AeroelasticOptions {
  // Attached flow: Roger/Jones RFA with lag states, or quasi-steady C0 + C1 (no states).
  AttachedFlowModel attached_flow = AttachedFlowModel::kUnsteadyRfa;
  bool dynamic_stall = true;    // ONERA states on every strip (seed §4.2)
  bool prandtl_glauert = true;  // circulatory terms / β (JonesRfaOptions)
  // With prandtl_glauert, lag poles γn β² (compressible indicial lift, JonesRfaOptions). Off in
  // forward flight (docs/physics.md §4.5: at µ = 0.35 the slower outboard lags move the stalled
  // trimmed solution between states from design to design); the hover stability turns it on.
  bool mach_scaled_lags = false;
  RfaLagSet rfa_lag_set = RfaLagSet::kJones1940;
  double lift_curve_slope = 6.283185307179586;
  double profile_drag = 0.01;  // Cd0 (PHYSICS.md §1.1)
  double air_density = 1.225;  // ISA sea level (PHYSICS.md §3 item 17)
  double speed_of_sound = 340.3;
  bool reverse_flow = true;  // seed Eq. 4.48
  OneraOptions onera;
  // Aerodynamic strips from the root cutout (r/R, PHYSICS.md §3 item 10: 0.22) to the tip.
  int num_strips = 20;
  double root_cutout = 0.22;
  StripSpacing spacing = StripSpacing::kUniform;
  // Viscous modal damping ratios by mode name ("l2"): c_k = 2ζ_k ω_k m_k. The seed adds 0.5 % to
  // the second lag mode (L7831–7837).
  std::vector<std::pair<std::string, double>> modal_damping = {{"l2", 0.005}};
  // Modes held at zero (e.g. {"l1", "t1"} to freeze lag and torsion).
  std::vector<std::string> frozen_modes;
  // Moderate-deflection elastic terms and the foreshortening Coriolis force (ModalModel).
  bool nonlinear_structure = true;
  // Inertial loads of the time-varying pilot pitch (θ̈, θ̇Ω terms on the sections).
  bool pitch_inertia = true;
  // Noncirculatory acceleration terms (apparent mass, seed Eqs. 6.11–6.13); false drops them.
  bool apparent_mass = true;
  // Trailing-edge flaps with their prescribed input (trailing_edge_flap.h). Their span edges
  // become strip boundaries; flapped strips get the flap columns, Eq. 4.56 drag, no ONERA states
  // (seed L1664–1669) and the flap's inertial loads (seed §3.5). Empty: no flaps.
  std::vector<TrailingEdgeFlap> flaps;
  // Extra strip boundaries (r/R, strictly inside the aerodynamic span) added to the spacing.
  std::vector<double> strip_breaks;

  bool IsValid(std::string* why) const;
};

// One aerodynamic strip: x along the blade from the root, r from the shaft, widths [m].
struct AeroStrip {
  double x_m = 0.0;
  double r_m = 0.0;
  double width_m = 0.0;
  double r_lower_m = 0.0;  // panel boundaries (for the wake's lifting line) [m from the shaft]
  double r_upper_m = 0.0;
  double twist_rad = 0.0;  // pretwist β at the strip
  int state_offset = 0;    // index of the strip's first aerodynamic state in the full state
  int num_states = 0;
  int flap = -1;  // index into AeroelasticOptions::flaps of the flap on this strip, -1: none
  // Flapped strips: hinge aft of the elastic axis, flap c.g. aft of the hinge [m], flap mass
  // [kg/m] and its moment of inertia about its c.g. [kg m²/m].
  double flap_hinge_aft_m = 0.0;
  double flap_cg_aft_of_hinge_m = 0.0;
  double flap_mass_kg_m = 0.0;
  double flap_inertia_kg_m = 0.0;
};

// One flap at one instant (BladeSnapshot::flaps), summed over the flap's strips.
struct FlapSample {
  double deflection_rad = 0.0;  // δ, trailing edge down positive
  double rate_rad_s = 0.0;      // dδ/dt
  // Moment about the hinge that the actuator applies to the flap, trailing edge down positive,
  // balancing the aerodynamic hinge moment (Eq. 4.55 with its apparent mass) and the flap's
  // inertial moment [N m].
  double actuator_moment_nm = 0.0;
  double aero_hinge_moment_nm = 0.0;  // aerodynamic part alone [N m]
  double actuator_power_w = 0.0;      // actuator_moment_nm · dδ/dt [W]
};

// Per-strip values at one instant, for histories and the disk plots.
struct StripSample {
  double alpha_eff_deg = 0.0;  // stall test angle W0/U_T [deg]
  double inflow_ratio = 0.0;   // total inflow through the disk λ (positive down, /ΩR)
  double u_t = 0.0;            // [m/s]
  double u_p = 0.0;            // [m/s]
  double mach = 0.0;
  double cl = 0.0;
  double lift_n_m = 0.0;     // [N/m]
  double circulation = 0.0;  // Γ [m²/s]
  bool reverse_flow = false;
  // ONERA separated state active: the strip's stall switch is in the lift-delay or separated
  // phase (ΔCM, ΔCD on; seed L3657–3671). Strips without ONERA states (quasi-steady level,
  // flapped strips) apply the same onset test α_eff >= αcr(M) to the attached-flow angle.
  bool separated = false;
};

// Everything the response records at one azimuth.
struct BladeSnapshot {
  // Loads BY the blade ON the hub about the hub centre, rotating-frame components (seed Eqs.
  // 6.22–6.23): aerodynamic + inertial by force summation, and the aerodynamic part alone.
  BladeRootLoads root;
  BladeRootLoads root_aero;
  // Sectional resultants at the FE nodes (ModalModel::node_x, root first): force and moment
  // exerted by the blade outboard of the node on the part inboard of it, in blade-frame (B)
  // components, the moment about the elastic-axis point of the node (force summation). The
  // root entry is the root load about the root in B.
  std::vector<BladeRootLoads> section_loads;
  ModalVector y_psi2;               // d²y/dψ²
  Eigen::Vector3d tip_deflection;   // (u, v, w) at the tip in B [m]
  double tip_twist_rad = 0.0;       // elastic twist φ at the tip
  std::vector<StripSample> strips;  // num_strips entries
  std::vector<FlapSample> flaps;    // one per flap (AeroelasticOptions::flaps)
};

// One strip as an acoustic source at one instant (issue 16): rotating hub frame components
// (î_r radial outward, ĵ_r toward the leading edge, k̂_r along Ω; hub_loads.h), from the hub
// centre, deformed blade.
struct StripAcousticSample {
  Eigen::Vector3d quarter_chord = Eigen::Vector3d::Zero();  // quarter-chord point [m]
  // Section axes as columns: chordwise ê_c (leading → trailing edge), normal ê_n (toward the
  // upper surface), spanwise ê_s (along the deformed elastic axis, outboard); orthonormal.
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  // Aerodynamic force on the blade per unit span, apparent mass included [N/m].
  Eigen::Vector3d force_per_span = Eigen::Vector3d::Zero();
};

class BladeAeroelasticModel {
 public:
  // `blade` must hold a modal model (BladeAnalysisOptions::build_modal_model) with at most
  // kMaxModes modes. chord [m]; `reference_axis_aft_of_quarter_chord(s)` [m] gives the distance
  // d from the quarter chord aft to the elastic axis at s = x/L (empty: 0). Throws InputError.
  BladeAeroelasticModel(const BladeAnalysis& blade, double chord_m,
                        const AeroelasticOptions& options,
                        std::function<double(double)> reference_axis_aft_of_quarter_chord = {});

  const AeroelasticOptions& options() const { return options_; }
  const ModalModel& modal() const { return blade_.modal; }
  int num_modes() const { return n_; }
  int num_strips() const { return static_cast<int>(strips_.size()); }
  const std::vector<AeroStrip>& strips() const { return strips_; }
  const StripAerodynamics& strip_aero(int i) const { return aero_[i]; }
  // State: [y (n) | dy/dψ (n) | strip states (RFA lags, then ONERA, per strip)].
  int StateSize() const { return state_size_; }
  int AeroStateOffset() const { return 2 * n_; }
  double omega() const { return omega_; }          // Ω [rad/s]
  double radius() const { return radius_; }        // R = e1 + L [m]
  double root_offset() const { return e1_; }       // e1 [m]
  double blade_length() const { return length_; }  // L [m]
  double precone() const { return precone_; }
  double chord() const { return chord_; }
  bool IsFrozen(int mode) const { return frozen_[mode]; }
  int ModeIndex(const std::string& name) const;  // -1 when absent

  // The flaps and their current input (AeroelasticOptions::flaps; SetFlapInput changes the
  // input, e.g. between the periodic re-solves of a controller).
  int num_flaps() const { return static_cast<int>(options_.flaps.size()); }
  const TrailingEdgeFlap& flap(int k) const { return options_.flaps[k]; }
  void SetFlapInput(int k, const FlapHarmonics& input) { options_.flaps[k].input = input; }

  // Stall switches all attached, one per strip.
  std::vector<StallSwitch> AttachedSwitches() const;

  // d(state)/dψ at azimuth ψ [rad]. `switches` (num_strips, may be null = attached) are the
  // ONERA case-logic states. No allocation.
  void Derivative(double psi, const double* state, const BladeControls& controls,
                  const FlightInputs& flight, const StallSwitch* switches, double* dstate) const;
  // The same, plus root loads, accelerations and strip values; `snapshot` from MakeSnapshot().
  void Evaluate(double psi, const double* state, const BladeControls& controls,
                const FlightInputs& flight, const StallSwitch* switches, double* dstate,
                BladeSnapshot* snapshot) const;
  BladeSnapshot MakeSnapshot() const;
  // Every strip's acoustic source sample at (ψ, state) (num_strips entries in *out).
  void AcousticSamples(double psi, const double* state, const BladeControls& controls,
                       const FlightInputs& flight, const StallSwitch* switches,
                       std::vector<StripAcousticSample>* out) const;
  // Advances the ONERA case logic over an accepted step of dpsi [rad] ending at (ψ, state).
  void UpdateStall(double psi, const double* state, const BladeControls& controls,
                   const FlightInputs& flight, double dpsi, StallSwitch* switches) const;

  // Pretwist β [rad] at s = x/L.
  double PretwistAt(double s) const { return blade_.fe->blade().twist.Value(s); }
  const BladeAnalysis& blade() const { return blade_; }
  // Modal field (u, u', v, v', v'', w, w', w'', φ, φ') at s = x/L for modal coordinates y.
  FieldVector FieldAt(double s, const double* y) const;

 private:
  struct GaussData {
    double x = 0.0, weight = 0.0;
    ModeFields phi;
    SectionStrainEnergy energy;
    std::array<double, 6> tension_basis{};
    double ea = 0.0;
    // Mass moments per length in B (pretwist applied): m, ∫ρy, ∫ρz, ∫ρy², ∫ρz², ∫ρyz.
    double m = 0.0, my = 0.0, mz = 0.0, iyy = 0.0, izz = 0.0, iyz = 0.0;
  };
  struct StripData {
    ModeFields phi;
  };
  struct Frame;
  struct StripScratch {
    StripMotion motion;
    Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxModes> accel_map;  // ∂(U̇T, U̇P, θ̈)/∂ÿ
    Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxModes, 3> force_map;  // Δx Jᵀ L (n × 3)
    double tde[9] = {};
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // EA point from the hub centre, B
    double inflow_ratio = 0.0;
    StripLoads loads;
    StripAccelerationSensitivity sens;
    // Flapped strips with inertia: the flap c.g. and hinge relative to the elastic axis (B), the
    // c.g. acceleration without the ÿ terms, its map from ÿ, and the flap's absolute rotational
    // acceleration about x without the ÿ terms.
    Eigen::Vector3d flap_rho = Eigen::Vector3d::Zero();
    Eigen::Vector3d flap_rho_hinge = Eigen::Vector3d::Zero();
    Eigen::Vector3d flap_accel_known = Eigen::Vector3d::Zero();
    Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxModes> flap_map;
    double flap_rot_accel_known = 0.0;
  };

  void MakeFrame(double psi, const BladeControls& controls, Frame* fr) const;
  void StripKinematics(const Frame& fr, int i, double psi, const ModalVector& y,
                       const ModalVector& ydot, const FlightInputs& flight) const;
  // Solves for ÿ (time units) and fills the state derivative; leaves the strip scratch filled.
  void Core(double psi, const double* state, const BladeControls& controls,
            const FlightInputs& flight, const StallSwitch* switches, double* dstate,
            ModalVector* yddot, Frame* frame) const;
  void RootLoads(const Frame& fr, const ModalVector& y, const ModalVector& ydot,
                 const ModalVector& yddot, BladeSnapshot* out) const;
  void FlapSamples(const ModalVector& yddot, BladeSnapshot* out) const;
  // Flap c.g. kinematics of flapped strip i (after StripKinematics filled its motion).
  void FlapKinematics(const Frame& fr, int i, const Eigen::Vector3d& v,
                      const Eigen::Vector3d& v_dot_known, const FieldVector& fd) const;
  // Inertial force on the blade at the flap c.g. and moment about x (per unit span) for ÿ.
  void FlapInertialLoad(int i, const ModalVector& yddot, Eigen::Vector3d* force,
                        double* moment_x) const;

  BladeAnalysis blade_;
  AeroelasticOptions options_;
  int n_ = 0;
  int state_size_ = 0;
  double omega_ = 0.0, radius_ = 0.0, e1_ = 0.0, length_ = 0.0, precone_ = 0.0, chord_ = 0.0;
  std::vector<bool> frozen_;
  std::vector<AeroStrip> strips_;
  std::vector<StripData> strip_data_;
  std::vector<StripAerodynamics> aero_;
  std::vector<GaussData> gauss_;
  Eigen::MatrixXd tail_;  // modal tail-integral matrix
  ModalMatrix mass_, k_el_, damping_;
  std::array<ModalMatrix, 6> k_rot_, k_prestress_;
  std::array<ModalVector, 6> f_static_, f_prestress_;
  std::array<ModalMatrix, 3> gyro_;
  Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxModes, 3> uniform_force_;  // per unit accel
  Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxModes, 3> euler_force_;    // per unit α
  Eigen::Vector3d root0_ = Eigen::Vector3d::Zero();  // root position in B at zero pitch
  ModeFields tip_phi_;
  std::vector<ModeFields> node_phi_;  // fields at the FE nodes

  // Scratch (mutable: the model is used by one thread at a time).
  mutable std::vector<StripScratch> scratch_;
  mutable Eigen::VectorXd ga_, gb_, gw_, gdot_, sdot_;
};

}  // namespace rotorstudy::rotor
